//! §1.3 — Solid angle: the measure of sets of directions.
//!
//! The solid angle of a set of directions is the area it covers on the unit sphere,
//! in steradians (sr). In spherical coordinates (θ from +z, φ from +x toward +y) a
//! small patch `dθ × dφ` at polar angle θ is a near-rectangle with sides `dθ` (along a
//! meridian of radius 1) and `sin θ dφ` (along a circle of latitude of radius
//! `sin θ`), so
//!
//! `dω = sin θ dθ dφ`.
//!
//! Integrating: the whole sphere is `∫₀²ᵖ ∫₀ᵖ sin θ dθ dφ = 4π` sr, the hemisphere
//! `2π` sr, and a cap of half-angle θmax `2π (1 − cos θmax)` sr. A surface patch `dA`
//! at distance `r` whose normal makes angle θ′ with the line of sight subtends
//! `dω = cos θ′ dA / r²`: this converts densities between area and solid angle
//! ([`pdf_area_to_solid_angle`]).
//!
//! ```
//! use std::f32::consts::PI;
//! use glam::Vec3;
//! use pathmath::solid_angle::{cap, spherical_triangle};
//!
//! assert!((cap(-1.0) - 4.0 * PI).abs() < 1e-6);   // sphere
//! assert!((cap(0.0) - 2.0 * PI).abs() < 1e-6);    // hemisphere
//! let octant = spherical_triangle(Vec3::X, Vec3::Y, Vec3::Z);
//! assert!((octant - PI / 2.0).abs() < 1e-6);
//! ```

use core::f32::consts::PI;

use glam::{DVec3, Vec3};

#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use crate::vector::is_unit;

/// Solid angle of a spherical cap of half-angle θmax, given `cos θmax`:
/// `2π (1 − cos θmax)` sr. `cap(1) = 0`, `cap(0) = 2π` (hemisphere), `cap(−1) = 4π`.
///
/// For tiny caps `1 − cos θmax` cancels in f32 (cos θ rounds to 1 for θ below 2⁻¹² ≈ 2.44·10⁻⁴);
/// use [`cap_from_angle`] when θmax is known, or [`cap_from_sin2`] when `sin² θmax` is.
///
/// # Preconditions
///
/// `cos_theta_max ∈ [−1, 1]` (`debug_assert!`ed; clamped in release). NaN gives NaN.
#[inline]
#[must_use]
pub fn cap(cos_theta_max: f32) -> f32 {
    debug_assert!(
        cos_theta_max.is_nan() || (-1.0..=1.0).contains(&cos_theta_max),
        "cap: cos_theta_max must be in [-1, 1], got {cos_theta_max}"
    );
    2.0 * PI * (1.0 - cos_theta_max.clamp(-1.0, 1.0))
}

/// Solid angle of a cap of half-angle `theta_max` ∈ [0, π]: `4π sin²(θmax / 2)`, the
/// same as [`cap`] by `1 − cos θ = 2 sin²(θ/2)`, without the cancellation.
#[inline]
#[must_use]
pub fn cap_from_angle(theta_max: f32) -> f32 {
    let s = (0.5 * theta_max.clamp(0.0, PI)).sin();
    4.0 * PI * s * s
}

/// Solid angle of a cap of half-angle θmax ≤ π/2 given `sin² θmax` ∈ [0, 1]:
/// `2π sin²θmax / (1 + √(1 − sin²θmax))`, which is `2π (1 − cos θmax)` multiplied out
/// by `(1 + cos θmax) / (1 + cos θmax)`: no subtraction of nearly equal numbers.
#[inline]
#[must_use]
pub fn cap_from_sin2(sin2_theta_max: f32) -> f32 {
    let s2 = sin2_theta_max.clamp(0.0, 1.0);
    2.0 * PI * s2 / (1.0 + (1.0 - s2).sqrt())
}

/// Solid angle subtended at `p` by the sphere (`center`, `radius`), in f64 (the crate's
/// rule: the point first; geometry a caller holds in f64 is taken in f64).
///
/// Outside the sphere the silhouette is a cap with `sin θmax = r / d` (d the distance
/// to the centre), so `Ω = 2π (1 − √(1 − r²/d²))`, evaluated as
/// `2π s² / (1 + √(1 − s²))` with `s = r/d`, so that small or far spheres keep their
/// digits: `Ω → π r² / d²` as `r/d → 0`, with no `1 − √(1 − x)` cancellation. On the
/// surface (`d = r`) the sphere fills the hemisphere above the tangent plane, `2π`;
/// inside it surrounds `p`, `4π`.
///
/// ```
/// use glam::DVec3;
/// use pathmath::solid_angle::sphere_seen_from;
///
/// // The Sun: 6.96·10⁸ m at 1.496·10¹¹ m, 6.8·10⁻⁵ sr (π (r/d)² to 6 digits).
/// let omega = sphere_seen_from(DVec3::ZERO, DVec3::new(1.496e11, 0.0, 0.0), 6.96e8);
/// let small_angle = std::f64::consts::PI * (6.96e8f64 / 1.496e11).powi(2);
/// assert!((omega / small_angle - 1.0).abs() < 1e-5);
/// ```
///
/// # Preconditions
///
/// `radius ≥ 0` and everything finite (`debug_assert!`ed). A zero radius gives 0.
#[must_use]
pub fn sphere_seen_from(p: DVec3, center: DVec3, radius: f64) -> f64 {
    debug_assert!(
        radius >= 0.0 && radius.is_finite() && center.is_finite() && p.is_finite(),
        "sphere_seen_from: needs finite inputs and radius >= 0, got p {p}, center {center}, radius {radius}"
    );
    core::f64::consts::TAU * sphere_cone_seen_from(p, center, radius)
}

/// `1 − cos θmax` of the cone of directions from `p` that meet the sphere (`center`,
/// `radius`), in f64: outside, `sin θmax = s = r/d` and `1 − cos θmax = s² / (1 + √(1 −
/// s²))` (multiplied out by `1 + cos θmax`, so that a distant sphere's tiny cone keeps its
/// digits); 1 on the sphere (a hemisphere) and 2 inside (every direction). The solid
/// angle is `2π` times it ([`sphere_seen_from`]); a sphere light's cone sampler is built
/// from it.
///
/// # Preconditions
///
/// As [`sphere_seen_from`].
#[must_use]
pub fn sphere_cone_seen_from(p: DVec3, center: DVec3, radius: f64) -> f64 {
    let d = (p - center).length();
    if d <= radius {
        return if d == radius { 1.0 } else { 2.0 };
    }
    // r/d first, then square: r² or d² alone could overflow or underflow.
    let s = radius / d;
    one_minus_cos_from_sin2(s * s)
}

/// `1 − cos θ` from `sin² θ` ∈ [0, 1] for θ ≤ π/2, in f64: `sin²θ / (1 + √(1 − sin²θ))`,
/// `1 − cos θ` multiplied out by `(1 + cos θ) / (1 + cos θ)`, so that a tiny cone keeps its
/// digits (`1 − √(1 − s²)` would cancel to 0 below s² ≈ 10⁻¹⁶). The cone of a sphere seen
/// from outside ([`sphere_cone_seen_from`]) and [`cap_from_sin2`]'s formula.
#[inline]
#[must_use]
pub fn one_minus_cos_from_sin2(sin2_theta: f64) -> f64 {
    let s2 = sin2_theta.clamp(0.0, 1.0);
    s2 / (1.0 + (1.0 - s2).sqrt())
}

/// Solid angle subtended at `p` by the planar triangle `v0 v1 v2`, in f64, by the general
/// form of Van Oosterom and Strackee's formula for unnormalised `a = v0 − p`, etc.:
///
/// `tan(Ω / 2) = |a · (b × c)| / (|a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|)`
///
/// (divide numerator and denominator by `|a||b||c|` to get [`spherical_triangle`]),
/// which saves normalising the three directions. The triple product is evaluated as
/// `a · ((v1 − v0) × (v2 − v0))`, equal to `a · (b × c)` (the terms `a · (a × …)`
/// vanish): for a small far triangle `b × c` of two almost parallel long vectors would
/// cancel to 10⁻⁵ relative at 10⁶ sizes away, the edges' cross product does not. A
/// triangle whose plane passes through `p` (seen edge-on) gives 0; so does a vertex at
/// `p`.
///
/// ```
/// use glam::DVec3;
/// use pathmath::solid_angle::triangle_seen_from;
///
/// // The octant's triangle seen from the origin: an eighth of the sphere.
/// let omega = triangle_seen_from(DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z);
/// assert!((omega - std::f64::consts::PI / 2.0).abs() < 1e-15);
/// ```
#[must_use]
pub fn triangle_seen_from(p: DVec3, v0: DVec3, v1: DVec3, v2: DVec3) -> f64 {
    let (a, b, c) = (v0 - p, v1 - p, v2 - p);
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let det = a.dot((v1 - v0).cross(v2 - v0)).abs();
    let denom = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    2.0 * det.atan2(denom)
}

/// Solid angle subtended at `p` by the planar parallelogram with corner `corner` and
/// edges `e0`, `e1` (a rectangle when `e0 ⟂ e1`, as a quad light), in f64: the sum of
/// the two triangles `(corner, corner + e0, corner + e0 + e1)` and
/// `(corner, corner + e0 + e1, corner + e1)`, each by [`triangle_seen_from`]. Both
/// triangles lie in one plane, so their solid angles add without overlap.
///
/// ```
/// use glam::DVec3;
/// use pathmath::solid_angle::parallelogram_seen_from;
///
/// // A unit square 10⁴ away, face on: Ω ≈ A / d² = 10⁻⁸ sr, with every digit f64 has.
/// let omega = parallelogram_seen_from(DVec3::new(0.5, 0.5, 1e4), DVec3::ZERO, DVec3::X, DVec3::Y);
/// assert!((omega / 1e-8 - 1.0).abs() < 1e-7);
/// ```
#[must_use]
pub fn parallelogram_seen_from(p: DVec3, corner: DVec3, e0: DVec3, e1: DVec3) -> f64 {
    let c2 = corner + e0 + e1;
    triangle_seen_from(p, corner, corner + e0, c2) + triangle_seen_from(p, corner, c2, corner + e1)
}

/// [`sphere_seen_from`] in f32, with the point last (the 0.1 spelling).
#[deprecated(
    since = "0.2.0",
    note = "use solid_angle::sphere_seen_from(p, center, radius): the point first, in f64"
)]
#[must_use]
pub fn sphere_from_point(center: Vec3, radius: f32, p: Vec3) -> f32 {
    sphere_seen_from(p.as_dvec3(), center.as_dvec3(), radius as f64) as f32
}

/// Solid angle of the spherical triangle with unit-vector vertices `a`, `b`, `c`, by
/// Van Oosterom and Strackee ("The Solid Angle of a Plane Triangle", IEEE Trans.
/// Biomed. Eng. 30(2), 1983):
///
/// `tan(Ω / 2) = |a · (b × c)| / (1 + a·b + b·c + c·a)`.
///
/// The result is `Ω = 2 atan2(|a · (b × c)|, 1 + a·b + b·c + c·a)` ∈ [0, 2π]: `atan2`
/// keeps the right quadrant when the denominator is ≤ 0 (triangles larger than a
/// hemisphere's quarter) where `atan` of the quotient would not, and it avoids the
/// `acos` of Girard's theorem (`Ω = α + β + γ − π`), which loses all precision for
/// small triangles. The orientation of the vertices does not matter; a degenerate
/// triangle (collinear or repeated vertices) gives 0.
///
/// # Preconditions
///
/// `a`, `b`, `c` unit length (`debug_assert!`ed). For vertices seen from a point,
/// unnormalised, use [`triangle_seen_from`].
#[must_use]
pub fn spherical_triangle(a: Vec3, b: Vec3, c: Vec3) -> f32 {
    debug_assert!(
        is_unit(a) && is_unit(b) && is_unit(c),
        "spherical_triangle: vertices must be unit vectors"
    );
    let det = a.dot(b.cross(c)).abs();
    let denom = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
    2.0 * det.atan2(denom)
}

/// [`triangle_seen_from`] in f32 (the 0.1 spelling).
#[deprecated(since = "0.2.0", note = "use solid_angle::triangle_seen_from, in f64")]
#[must_use]
pub fn triangle_from_point(p: Vec3, v0: Vec3, v1: Vec3, v2: Vec3) -> f32 {
    triangle_seen_from(p.as_dvec3(), v0.as_dvec3(), v1.as_dvec3(), v2.as_dvec3()) as f32
}

/// [`parallelogram_seen_from`] in f32 (the 0.1 spelling).
#[deprecated(
    since = "0.2.0",
    note = "use solid_angle::parallelogram_seen_from, in f64"
)]
#[must_use]
pub fn parallelogram_from_point(p: Vec3, corner: Vec3, e0: Vec3, e1: Vec3) -> f32 {
    parallelogram_seen_from(
        p.as_dvec3(),
        corner.as_dvec3(),
        e0.as_dvec3(),
        e1.as_dvec3(),
    ) as f32
}

/// Converts a density over **area** on a surface into a density over **solid angle**
/// at the point that sees it: `p_ω = p_A r² / |cos θ′|`, where `r` is the distance
/// between the two points and θ′ the angle between the surface normal and the line
/// joining them. From `dω = |cos θ′| dA / r²`: `p_ω dω = p_A dA`.
///
/// Returns 0 when `cos_at_surface == 0` or `pdf_area == 0`: a surface seen exactly
/// edge-on has zero projected area, a sample there carries no light, and a renderer
/// skips samples whose pdf is 0 (the true density, +∞, would poison MIS weights).
///
/// # Preconditions
///
/// `pdf_area ≥ 0` and `distance ≥ 0`, finite (`debug_assert!`ed).
#[inline]
#[must_use]
pub fn pdf_area_to_solid_angle(pdf_area: f32, distance: f32, cos_at_surface: f32) -> f32 {
    debug_assert!(
        pdf_area >= 0.0 && distance >= 0.0 && pdf_area.is_finite() && distance.is_finite(),
        "pdf_area_to_solid_angle: pdf_area and distance must be finite and >= 0, got {pdf_area}, {distance}"
    );
    let cos = cos_at_surface.abs();
    if cos == 0.0 || pdf_area == 0.0 {
        return 0.0;
    }
    pdf_area * distance * distance / cos
}

/// The inverse of [`pdf_area_to_solid_angle`]: `p_A = p_ω |cos θ′| / r²`. Returns 0 for
/// a zero density; a zero distance (the two points coincide) gives +∞ for a positive
/// density, which callers must treat as a degenerate sample.
#[inline]
#[must_use]
pub fn pdf_solid_angle_to_area(pdf_solid_angle: f32, distance: f32, cos_at_surface: f32) -> f32 {
    if pdf_solid_angle == 0.0 {
        return 0.0;
    }
    pdf_solid_angle * cos_at_surface.abs() / (distance * distance)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn caps_agree() {
        for theta in [0.0f32, 0.1, 1.0, 2.0, PI] {
            // f32 cos/sin within an ulp or two on [0, π]; values ≤ 4π: 4e-6 absolute.
            assert!((cap(theta.cos()) - cap_from_angle(theta)).abs() < 4e-6);
        }
        assert!((cap_from_sin2(1.0) - 2.0 * PI).abs() < 1e-6);
        assert_eq!(pdf_area_to_solid_angle(1.0, 2.0, 0.0), 0.0);
        assert_eq!(pdf_area_to_solid_angle(1.0, 2.0, -0.5), 8.0);
    }

    #[test]
    fn sphere_inside_and_on_surface() {
        let tau = core::f64::consts::TAU;
        assert_eq!(sphere_seen_from(DVec3::ZERO, DVec3::ZERO, 1.0), 2.0 * tau);
        assert_eq!(
            sphere_seen_from(DVec3::new(0.0, 2.0, 0.0), DVec3::ZERO, 2.0),
            tau
        );
        assert_eq!(sphere_seen_from(DVec3::X, DVec3::ZERO, 0.0), 0.0);
        // The deprecated f32 spelling is the same function, the point last.
        #[allow(deprecated)]
        let old = sphere_from_point(Vec3::ZERO, 2.0, Vec3::new(0.0, 2.0, 0.0));
        assert_eq!(old, 2.0 * PI);
    }
}
