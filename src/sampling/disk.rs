//! Uniform sampling of the unit disk: polar and concentric (Shirley–Chiu) maps.

use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use glam::Vec2;

use super::{COS_COEFFS, Domain, SIN_COEFFS, Warp, azimuth_to_unit, select, sincos_turns};

/// Slack of the disk's support test: a point of radius 1 computed as `(cos φ, sin φ)`
/// has `|p|²` within a few ulps of 1 (each of cos, sin within 1 ulp, squared and summed).
const RIM: f32 = 1.0 + 8.0 * f32::EPSILON;

/// The uniform density on the unit disk with respect to area, `1/π`: the value inside
/// the disk. This function takes no point, so it cannot say 0 outside; the warps'
/// [`Warp::pdf`](super::Warp::pdf) (on [`UniformDiskPolar`] and
/// [`UniformDiskConcentric`]) does, with a few ulps of slack at the rim for rounding.
#[inline]
#[must_use]
pub fn uniform_disk_pdf() -> f32 {
    1.0 / PI
}

#[inline]
fn disk_pdf_at(p: Vec2) -> f32 {
    if p.length_squared() <= RIM { uniform_disk_pdf() } else { 0.0 }
}

/// Uniform point on the unit disk by polar coordinates: `r = √u₀`, `φ = 2π u₁`.
///
/// # Derivation
///
/// A uniform density over the disk's area is `1/π`; in polar coordinates the area
/// element is `r dr dφ`, so the joint density of `(r, φ)` is `r / π`, which factors into
/// `p(r) = 2r` on [0, 1] and `p(φ) = 1/(2π)`. The CDF of `r` is `r²`; inverting it,
/// `r = √u₀`. (Taking `r = u₀` would crowd points at the centre: density `1/(2πr)`.)
/// The Jacobian of `u ↦ (r cos φ, r sin φ)` is `r · ∂r/∂u₀ · ∂φ/∂u₁ = r · 1/(2r) · 2π = π`,
/// and the pdf is its reciprocal. The map squashes strata near the centre and stretches
/// them around the rim; [`uniform_disk_concentric`] distorts less.
#[inline]
#[must_use]
pub fn uniform_disk_polar(u: Vec2) -> Vec2 {
    let r = u.x.max(0.0).sqrt();
    let (s, c) = sincos_turns(u.y);
    Vec2::new(r * c, r * s)
}

/// Inverse of [`uniform_disk_polar`]: `u = (r², φ / 2π)` with `φ ∈ [0, 2π)`.
#[inline]
#[must_use]
pub fn invert_uniform_disk_polar(p: Vec2) -> Vec2 {
    Vec2::new(p.length_squared().min(1.0), azimuth_to_unit(p.y.atan2(p.x)))
}

/// Uniform point on the unit disk by Shirley and Chiu's concentric map ("A Low
/// Distortion Map Between Disk and Square", JGT 2(3), 1997).
///
/// # Derivation
///
/// Map `u` to `(a, b) = 2u − 1 ∈ [−1, 1]²` and send each square of "radius"
/// `max(|a|, |b|)` to the circle of that radius: in the wedge `|a| > |b|` take `r = a`,
/// `φ = (π/4)(b/a)`; otherwise `r = b`, `φ = π/2 − (π/4)(a/b)`. Concentric squares go to
/// concentric circles and each wedge's rays to rays, so strata stay compact. In the first
/// wedge the Jacobian of `(a, b) ↦ (r, φ)` is `(π/4)/a`, and with the area element `r` and
/// `∂(a, b)/∂u = 4` it is `4 · a · (π/4)/a = π` everywhere: the map preserves area up to
/// the constant π, so the density is `1/π`.
///
/// # Evaluation
///
/// The map is symmetric under `a ↦ −a`, `b ↦ −b` and the swap of `a` and `b`, so it is
/// computed on `|a|`, `|b|`: with `big = max`, `small = min` and `t = small/big ∈ [0, 1]`
/// the point is `big·(cos(πt/4), sin(πt/4))` along the axis of the larger coordinate, and
/// the signs of `a` and `b` are put back at the end (pbrt-v4's `SampleUniformDiskConcentric`
/// computes the same point with branches and a general sine and cosine). The cosine and the
/// sine are polynomials in `t` (Cephes' `cosf`/`sinf` on `|x| ≤ π/4`, with π/4 folded into
/// the coefficients) evaluated by Estrin's scheme, and `big·sin(πt/4) = small·S(t²)`, so
/// `t` itself is never multiplied back: a sampler calls this once per bounce, and the
/// chain of dependent operations, not their number, is what it waits for (22 % faster
/// than the wedge-by-wedge form in one run, 6 % in another: `cargo bench --bench sampling`).
#[inline]
#[must_use]
pub fn uniform_disk_concentric(u: Vec2) -> Vec2 {
    concentric(u).0
}

/// [`uniform_disk_concentric`] and the point's radius `max(|a|, |b|)`, exact (the
/// cosine-weighted hemisphere lifts the point by `√(1 − r²)` without recomputing `r`).
#[inline]
pub(crate) fn concentric(u: Vec2) -> (Vec2, f32) {
    // sincos_octant's coefficients times (π/4)^k, so that sin(πt/4) = t·S(t²) and
    // cos(πt/4) = C(t²) for t ∈ [0, 1], accurate to f32 rounding (scaled in f64).
    const Q: f64 = std::f64::consts::FRAC_PI_4;
    const fn scaled(c: f32, k: i32) -> f32 {
        let mut q = 1.0f64;
        let mut i = 0;
        while i < k {
            q *= Q;
            i += 1;
        }
        (c as f64 * q) as f32
    }
    const S1: f32 = scaled(1.0, 1);
    const S3: f32 = scaled(SIN_COEFFS[0], 3);
    const S5: f32 = scaled(SIN_COEFFS[1], 5);
    const S7: f32 = scaled(SIN_COEFFS[2], 7);
    const C2: f32 = scaled(-0.5, 2);
    const C4: f32 = scaled(COS_COEFFS[0], 4);
    const C6: f32 = scaled(COS_COEFFS[1], 6);
    const C8: f32 = scaled(COS_COEFFS[2], 8);
    let a = 2.0 * u.x - 1.0;
    let b = 2.0 * u.y - 1.0;
    let (aa, ab) = (a.abs(), b.abs());
    // `if` rather than f32::max/min, whose NaN rules cost instructions (u is finite).
    let first = aa > ab;
    let big = if first { aa } else { ab };
    let small = if first { ab } else { aa };
    // At the centre both are 0: divide by the smallest normal number instead (t = 0).
    let t = small / if big > f32::MIN_POSITIVE { big } else { f32::MIN_POSITIVE };
    let t2 = t * t;
    let t4 = t2 * t2;
    let along = big * ((1.0 + C2 * t2) + t4 * ((C4 + C6 * t2) + t4 * C8));
    let across = small * ((S1 + S3 * t2) + t4 * (S5 + S7 * t2));
    // Both are ≥ 0: the signs of a and b are ORed in.
    let with_sign = |m: f32, s: f32| f32::from_bits(m.to_bits() | (s.to_bits() & 0x8000_0000));
    (Vec2::new(with_sign(select(first, along, across), a), with_sign(select(first, across, along), b)), big)
}

/// Inverse of [`uniform_disk_concentric`] (pbrt-v4's `InvertUniformDiskConcentricSample`):
/// find the wedge from the angle, then undo that wedge's map.
#[must_use]
pub fn invert_uniform_disk_concentric(p: Vec2) -> Vec2 {
    let r = p.length().min(1.0);
    let mut phi = p.y.atan2(p.x);
    if phi < -FRAC_PI_4 {
        phi += 2.0 * PI; // into [−π/4, 7π/4)
    }
    let (a, b) = if phi < FRAC_PI_4 {
        (r, phi * r / FRAC_PI_4)
    } else if phi < 3.0 * FRAC_PI_4 {
        (-(phi - FRAC_PI_2) * r / FRAC_PI_4, r)
    } else if phi < 5.0 * FRAC_PI_4 {
        (-r, (phi - PI) * -r / FRAC_PI_4)
    } else {
        ((phi - 3.0 * FRAC_PI_2) * r / FRAC_PI_4, -r)
    };
    Vec2::new(((a + 1.0) * 0.5).clamp(0.0, 1.0), ((b + 1.0) * 0.5).clamp(0.0, 1.0))
}

/// [`uniform_disk_polar`] as a [`Warp`].
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformDiskPolar;

impl Warp for UniformDiskPolar {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        uniform_disk_polar(u)
    }
    fn pdf(&self, p: Vec2) -> f32 {
        disk_pdf_at(p)
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        Some(invert_uniform_disk_polar(p))
    }
    fn domain(&self) -> Domain {
        Domain::Disk
    }
}

/// [`uniform_disk_concentric`] as a [`Warp`].
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformDiskConcentric;

impl Warp for UniformDiskConcentric {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        uniform_disk_concentric(u)
    }
    fn pdf(&self, p: Vec2) -> f32 {
        disk_pdf_at(p)
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        Some(invert_uniform_disk_concentric(p))
    }
    fn domain(&self) -> Domain {
        Domain::Disk
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_and_centre() {
        assert_eq!(uniform_disk_concentric(Vec2::splat(0.5)), Vec2::ZERO);
        for u in [Vec2::ZERO, Vec2::ONE, Vec2::X, Vec2::Y] {
            let p = uniform_disk_concentric(u);
            // Corners go to the rim: |p| = 1 within cos/sin rounding.
            assert!((p.length() - 1.0).abs() < 4.0 * f32::EPSILON, "{u} -> {p}");
            assert!(p.is_finite() && disk_pdf_at(p) > 0.0);
        }
        assert_eq!(disk_pdf_at(Vec2::new(1.0, 0.01)), 0.0);
        assert_eq!(invert_uniform_disk_polar(Vec2::ZERO).x, 0.0);
    }

    /// Against Shirley and Chiu's map written out in f64, wedge by wedge with atan-free
    /// angles, on a 1025² grid that includes the diagonals and the axes: the f32 map,
    /// whichever way it evaluates the angle, must agree to a few roundings of O(1)
    /// values (r, the ratio, the polynomial, the product: 4 ulps of 1, 4.8e-7).
    #[test]
    fn concentric_matches_shirley_chiu_in_f64() {
        let mut worst = 0.0f64;
        for i in 0..=1024 {
            for j in 0..=1024 {
                let u = Vec2::new(i as f32 / 1024.0, j as f32 / 1024.0);
                let (a, b) = (2.0 * u.x as f64 - 1.0, 2.0 * u.y as f64 - 1.0);
                let (r, phi) = if a == 0.0 && b == 0.0 {
                    (0.0, 0.0)
                } else if a.abs() > b.abs() {
                    (a, std::f64::consts::FRAC_PI_4 * (b / a))
                } else {
                    (b, std::f64::consts::FRAC_PI_2 - std::f64::consts::FRAC_PI_4 * (a / b))
                };
                let p = uniform_disk_concentric(u);
                let err = ((p.x as f64 - r * phi.cos()).abs()).max((p.y as f64 - r * phi.sin()).abs());
                worst = worst.max(err);
            }
        }
        assert!(worst <= 4.0 * f32::EPSILON as f64, "worst {worst:e}");
    }
}
