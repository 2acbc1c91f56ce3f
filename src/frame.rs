//! §1.2 — Orthonormal bases and the local shading frame (tangent space).
//!
//! A path tracer samples directions in a **local** frame where the normal is +z
//! (`cos θ = w.z`), then turns them into **world** directions. That needs, for any unit
//! normal `n`, two unit vectors `t`, `b` with `{t, b, n}` orthonormal and right-handed
//! (`t × b = n`). This module builds them two ways:
//!
//! * [`onb_duff`] — Duff, Burgess, Christensen, Hery, Kensler, Liani, Villemin,
//!   "Building an Orthonormal Basis, Revisited", JCGT 6(1), 2017. Branchless and
//!   accurate everywhere. This is what [`Frame::from_normal`] uses.
//! * [`onb_frisvad`] — Frisvad, "Building an Orthonormal Basis from a 3D Unit Vector
//!   Without Normalization", JGT 16(3), 2012. Kept to show its loss of precision near
//!   `n = −z`, which Duff et al. fixed.
//!
//! ```
//! use glam::Vec3;
//! use pathmath::frame::Frame;
//!
//! let n = Vec3::new(0.3, -0.4, 0.866).normalize();
//! let f = Frame::from_normal(n);
//! assert!(f.t.cross(f.b).distance(n) < 1e-6);          // right-handed
//! let w = Vec3::new(0.1, 0.2, 0.97).normalize();        // a local direction
//! assert!((f.to_world(w).dot(n) - w.z).abs() < 1e-6);   // cos θ is preserved
//! assert!(f.to_local(f.to_world(w)).distance(w) < 1e-6);
//! ```

use glam::Vec3;

use crate::vector::is_unit;

/// Orthonormal basis `(t, b)` for the unit normal `n`, by Duff et al. 2017.
///
/// # Derivation
///
/// Frisvad's construction (see [`onb_frisvad`]) is the rotation that takes +z to `n`
/// along the great circle between them, applied to +x and +y; its formulas divide by
/// `1 + n.z`, which vanishes at `n = −z`. Duff et al. reflect the construction for the
/// lower hemisphere: with `s = sign(n.z)` (as `copysign(1, n.z)`, so `±1` and never 0)
///
/// ```text
/// a = −1 / (s + n.z),   c = n.x n.y a,
/// t = (1 + s n.x² a,  s c,  −s n.x),
/// b = (c,  s + n.y² a,  −n.y).
/// ```
///
/// `s + n.z` has the magnitude `1 + |n.z| ≥ 1`, so nothing cancels and nothing divides
/// by a small number. Expanding `t · n`, `b · n`, `t · b` and `|t|²`, `|b|²` with
/// `n.x² + n.y² + n.z² = 1` gives exactly 0, 0, 0, 1, 1, and `t × b = n`.
///
/// The seed notes' GLSL listing computes `s = sign(N.z)`, which GLSL defines as 0 at
/// `N.z = 0`: then `a = −1/0 = −∞` and the basis is `NaN` or infinite for every normal
/// on the equator. `copysign` gives ±1 for `±0.0`, so both signed zeros are exact here.
///
/// # Preconditions
///
/// `n` is unit length (`debug_assert!`ed). A non-finite `n` gives non-finite vectors.
#[inline]
#[must_use]
pub fn onb_duff(n: Vec3) -> (Vec3, Vec3) {
    debug_assert!(
        is_unit(n),
        "onb_duff: n must be unit length, |n| = {}",
        n.length()
    );
    let s = 1.0f32.copysign(n.z);
    let a = -1.0 / (s + n.z);
    let c = n.x * n.y * a;
    let t = Vec3::new(1.0 + s * n.x * n.x * a, s * c, -s * n.x);
    let b = Vec3::new(c, s + n.y * n.y * a, -n.y);
    (t, b)
}

/// Orthonormal basis `(t, b)` for the unit normal `n`, by Frisvad 2012.
///
/// # Derivation
///
/// Rotate the standard basis so that +z goes to `n` about the axis `z × n`. Rodrigues'
/// formula, simplified with `|n| = 1`, gives, with `a = 1 / (1 + n.z)` and
/// `c = −n.x n.y a`,
///
/// ```text
/// t = (1 − n.x² a,  c,  −n.x),    b = (c,  1 − n.y² a,  −n.y).
/// ```
///
/// The rotation is undefined at `n = −z` (every axis works), and Frisvad special-cases
/// `n.z < −0.9999999` with `t = (0, −1, 0)`, `b = (−1, 0, 0)`. Just above that
/// threshold, `1 + n.z` is computed from an `n.z` that carries an absolute rounding
/// error of 2⁻²⁴, and `|n|` itself differs from 1 by as much after `normalize`, while
/// `1 + n.z` is ~10⁻⁷: `a` loses most of its digits and so do `t` and `b`. With normals
/// from `normalize`, the `frames` example measures Duff et al.'s error metric up to 1.3
/// at `1 + n.z ≈ 10⁻⁷` and above the 10⁻¹⁰ threshold for `1 + n.z` up to ~10⁻²; on
/// Duff et al.'s two bad vectors it is 8.5·10⁻² and 2.6·10⁻² (test
/// `frisvad_degrades_near_minus_z`). Prefer [`onb_duff`].
///
/// # Preconditions
///
/// `n` is unit length (`debug_assert!`ed).
#[inline]
#[must_use]
pub fn onb_frisvad(n: Vec3) -> (Vec3, Vec3) {
    debug_assert!(
        is_unit(n),
        "onb_frisvad: n must be unit length, |n| = {}",
        n.length()
    );
    if n.z < -0.999_999_9 {
        return (Vec3::new(0.0, -1.0, 0.0), Vec3::new(-1.0, 0.0, 0.0));
    }
    let a = 1.0 / (1.0 + n.z);
    let c = -n.x * n.y * a;
    (
        Vec3::new(1.0 - n.x * n.x * a, c, -n.x),
        Vec3::new(c, 1.0 - n.y * n.y * a, -n.y),
    )
}

/// Duff et al.'s error metric of a basis: the mean of the six squared deviations from
/// orthonormality, `((|t| − 1)² + (|b| − 1)² + (|n| − 1)² + (t·b)² + (b·n)² + (n·t)²) / 6`,
/// evaluated in f64 so the metric adds no error of its own. A perfectly rounded f32
/// basis scores ~10⁻¹⁵; Duff et al. (and pbrt-v4's test) accept < 10⁻¹⁰.
#[must_use]
pub fn basis_error(t: Vec3, b: Vec3, n: Vec3) -> f64 {
    let (t, b, n) = (t.as_dvec3(), b.as_dvec3(), n.as_dvec3());
    let sq = |x: f64| x * x;
    (sq(t.length() - 1.0)
        + sq(b.length() - 1.0)
        + sq(n.length() - 1.0)
        + sq(t.dot(b))
        + sq(b.dot(n))
        + sq(n.dot(t)))
        / 6.0
}

/// A right-handed orthonormal frame `{t, b, n}`: the local (tangent-space) shading
/// frame, z-up, with `t` the local +x and `b` the local +y.
///
/// [`to_local`](Frame::to_local) is multiplication by the matrix whose rows are
/// `t, b, n`; [`to_world`](Frame::to_world) by its transpose, which is its inverse
/// because the frame is orthonormal. Both keep lengths and angles.
///
/// ```
/// use pathmath::frame::Frame;
/// use pathmath::glam::Vec3;
///
/// // Tolerances: a handful of f32 roundings of unit vectors, ~10⁻⁷ each.
/// let n = Vec3::new(0.0, 0.6, 0.8);
/// let f = Frame::from_normal(n);
/// assert!((f.to_world(Vec3::Z) - n).length() < 1e-6); // local z is the normal
/// let v = Vec3::new(0.3, -0.2, 0.9).normalize();
/// assert!((f.to_local(v).z - v.dot(n)).abs() < 1e-6); // cos θ = w.z
/// assert!((f.to_world(f.to_local(v)) - v).length() < 1e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Tangent: local +x.
    pub t: Vec3,
    /// Bitangent: local +y, `b = n × t`.
    pub b: Vec3,
    /// Normal: local +z.
    pub n: Vec3,
}

impl Frame {
    /// The frame around the unit normal `n`, with `(t, b)` from [`onb_duff`].
    ///
    /// # Preconditions
    ///
    /// `n` is unit length (`debug_assert!`ed).
    #[inline]
    #[must_use]
    pub fn from_normal(n: Vec3) -> Frame {
        let (t, b) = onb_duff(n);
        Frame { t, b, n }
    }

    /// The frame around the unit normal `n` whose tangent points along `tangent`
    /// projected onto the plane ⟂ `n` (Gram–Schmidt), as a normal map's tangent space
    /// or an anisotropic BSDF needs. `tangent` need not be unit length or exactly
    /// perpendicular. If its projection is too short to give a direction (`tangent`
    /// parallel to `n`, zero, or non-finite), the frame falls back to
    /// [`Frame::from_normal`].
    ///
    /// # Preconditions
    ///
    /// `n` is unit length (`debug_assert!`ed).
    #[must_use]
    pub fn from_normal_tangent(n: Vec3, tangent: Vec3) -> Frame {
        debug_assert!(
            is_unit(n),
            "Frame::from_normal_tangent: n must be unit length, |n| = {}",
            n.length()
        );
        let projected = tangent - tangent.dot(n) * n;
        // Relative to |tangent|, a projection shorter than ~1e-3 has lost more than 3 of
        // f32's 7 significant digits to the subtraction: fall back.
        let len = projected.length();
        if !(len.is_finite() && len > 1e-3 * tangent.length()) {
            return Frame::from_normal(n);
        }
        // One projection leaves t · n ~ EPS / (len / |tangent|): the subtraction lost
        // that many digits. A second projection of the normalised result brings it to
        // ~EPS ("twice is enough", Kahan/Parlett), so the frame is orthonormal to f32
        // precision however close `tangent` came to `n`.
        let t = projected / len;
        let t = (t - t.dot(n) * n).normalize();
        Frame {
            t,
            b: n.cross(t),
            n,
        }
    }

    /// World → local: the coordinates `(v · t, v · b, v · n)`.
    #[inline]
    #[must_use]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.t), v.dot(self.b), v.dot(self.n))
    }

    /// Local → world: `v.x t + v.y b + v.z n`.
    #[inline]
    #[must_use]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        v.x * self.t + v.y * self.b + v.z * self.n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_listing_with_glsl_sign_breaks_on_the_equator() {
        // The seed's buildONB with GLSL sign(): sign(0) = 0.
        let glsl_sign = |x: f32| {
            if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                0.0
            }
        };
        let n = Vec3::X;
        let s: f32 = glsl_sign(n.z);
        let a = -1.0 / (s + n.z);
        let b = n.x * n.y * a;
        let t = Vec3::new(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
        assert!(
            !t.is_finite(),
            "the seed's listing should fail at n.z = 0, got t = {t}"
        );
        // ... and copysign does not.
        let (t, b) = onb_duff(n);
        assert!(t.is_finite() && b.is_finite());
        assert!(basis_error(t, b, n) < 1e-14);
    }

    #[test]
    fn tangent_frame_falls_back_when_tangent_is_parallel() {
        let f = Frame::from_normal_tangent(Vec3::Z, Vec3::new(0.0, 0.0, 3.0));
        assert_eq!(f, Frame::from_normal(Vec3::Z));
        let f = Frame::from_normal_tangent(Vec3::Z, Vec3::new(2.0, 0.0, 1.0));
        assert_eq!(f.t, Vec3::X);
        assert_eq!(f.b, Vec3::Y);
    }
}
