//! Uniform sampling of the unit disk: polar and concentric (Shirley–Chiu) maps.

use core::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use glam::{Vec2, Vec4, Vec4Swizzles};

use super::{Domain, SIN_COEFFS, Warp, azimuth_to_unit, sincos_turns, unit_square};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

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
    if p.length_squared() <= RIM {
        uniform_disk_pdf()
    } else {
        0.0
    }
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
    let u = unit_square(u);
    let r = u.x.sqrt();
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
/// Write `C(t²) = cos(πt/4)` and `S(t²) = sin(πt/4)/t`, smooth on `t ∈ [0, 1]`. In the
/// first wedge, with `t = b/a`, the point is `r(cos φ, sin φ) = (a·C(t²), b·S(t²))`, and in
/// the second, with `t = a/b`, it is `(a·S(t²), b·C(t²))`: the signs of `a` and `b` come
/// out right by themselves, and `t² = min(a², b²)/max(a², b²)` needs one division and no
/// absolute values (pbrt-v4's `SampleUniformDiskConcentric` computes the same point with
/// branches and a general sine and cosine). `S` is Cephes' `sinf` polynomial with π/4
/// folded into it; `C` is a minimax cubic in `t²` (`DISK_COS`, error `4.7·10⁻⁸`), one
/// degree below Cephes' `cosf`, so that both are cubics, evaluated together in SIMD
/// lanes by Estrin's scheme: lane 0 is `a`'s factor and lane 1 `b`'s, so the wedge only
/// decides which cubic's coefficients each lane starts with (a row of a small table),
/// looked up while the division runs instead of sorted out after it. A sampler calls
/// this once per bounce, and the chain of dependent operations, not their number, is what
/// it waits for; which wedge a sample falls in is unpredictable, so nothing here
/// branches. Within 1.2 ulps of the map computed in f64 (a test checks 4).
#[inline]
#[must_use]
pub fn uniform_disk_concentric(u: Vec2) -> Vec2 {
    concentric(unit_square(u))
}

/// [`uniform_disk_concentric`] of a `u` already in the square (the cosine-weighted
/// hemisphere clamps its `u` once for both of its uses).
#[inline(always)]
pub(super) fn concentric(u: Vec2) -> Vec2 {
    let a = 2.0 * u.x - 1.0;
    let b = 2.0 * u.y - 1.0;
    // The wedge and t² = (small/big)² from the squares: one division, and no signs to
    // take off and put back (see the doc comment).
    let (a2, b2) = (a * a, b * b);
    // Free of branches: an `if x > y { x } else { y }` is one maxss, and a table row
    // indexed by a comparison is a setcc and a load (a select of two f32 by a `bool` is
    // lowered to a branch on x86-64).
    let big2 = if a2 > b2 { a2 } else { b2 };
    let small2 = if a2 > b2 { b2 } else { a2 };
    // At the centre both are 0: divide by the smallest normal number instead (t = 0).
    let t2 = small2
        / if big2 > f32::MIN_POSITIVE {
            big2
        } else {
            f32::MIN_POSITIVE
        };
    let [even, odd] = WEDGE_CUBICS.0[usize::from(a2 > b2)];
    // (k₀ + k₁t², k₂ + k₃t²) for both lanes at once, then (k₀ + k₁t²) + t⁴(k₂ + k₃t²).
    let halves = even + odd * t2;
    Vec2::new(a, b) * (halves.xy() + halves.zw() * (t2 * t2))
}

/// Coefficients of the concentric map's two cubics in `t²`, `C` for `cos(πt/4)`
/// ([`DISK_COS`]) and `S` for `sin(πt/4)/t` (Cephes' sine, [`SIN_COEFFS`], times
/// `(π/4)^k`, scaled in f64). Row `w` is the wedge `w = [|a| > |b|]`; in each row the first
/// vector holds `(k₀, k₂)` and the second `(k₁, k₃)` of `a`'s cubic in lanes 0 and 2 and
/// of `b`'s in lanes 1 and 3: `a` takes `C` in the first wedge and `S` in the second.
#[repr(C, align(16))]
struct WedgeCubics([[Vec4; 2]; 2]);

static WEDGE_CUBICS: WedgeCubics = {
    const fn scaled(c: f32, k: i32) -> f32 {
        let mut q = 1.0f64;
        let mut i = 0;
        while i < k {
            q *= core::f64::consts::FRAC_PI_4;
            i += 1;
        }
        (c as f64 * q) as f32
    }
    let c = [1.0, DISK_COS[0], DISK_COS[1], DISK_COS[2]];
    let s = [
        scaled(1.0, 1),
        scaled(SIN_COEFFS[0], 3),
        scaled(SIN_COEFFS[1], 5),
        scaled(SIN_COEFFS[2], 7),
    ];
    WedgeCubics([
        [
            Vec4::new(s[0], c[0], s[2], c[2]),
            Vec4::new(s[1], c[1], s[3], c[3]),
        ],
        [
            Vec4::new(c[0], s[0], c[2], s[2]),
            Vec4::new(c[1], s[1], c[3], s[3]),
        ],
    ])
};

/// `cos(πt/4) ≈ 1 + c₁t² + c₂t⁴ + c₃t⁶` for `t ∈ [0, 1]`: the minimax cubic in `t²` with
/// constant term 1 (a Remez exchange in f64 equioscillates at `3.2·10⁻⁸`; rounded to f32,
/// the coefficients are within `4.7·10⁻⁸`, 0.4 ulp of 1, which a test checks).
pub(crate) const DISK_COS: [f32; 3] = [-0.308_424_5, 0.015_850_397, -3.191_601_7e-4];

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
    Vec2::new(
        ((a + 1.0) * 0.5).clamp(0.0, 1.0),
        ((b + 1.0) * 0.5).clamp(0.0, 1.0),
    )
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

    /// The cubic for cos(πt/4), in f64 with its f32 coefficients, on 10⁵ + 1 points of
    /// [0, 1]: the Remez fit's 3.2·10⁻⁸ plus what rounding the coefficients to f32 can add
    /// at t = 1 (half an ulp of each: 1.5·10⁻⁸, 4.7·10⁻¹⁰, 1.5·10⁻¹¹), 4.8·10⁻⁸. Cephes'
    /// truncated to this degree is off by 3.5·10⁻⁶, and a coefficient one digit off fails.
    #[test]
    fn the_disk_cosine_is_its_minimax_cubic() {
        let worst = (0..=100_000)
            .map(|k| {
                let y = k as f64 / 100_000.0;
                let c = DISK_COS.map(f64::from);
                let poly = 1.0 + y * (c[0] + y * (c[1] + y * c[2]));
                (poly - (core::f64::consts::FRAC_PI_4 * y.sqrt()).cos()).abs()
            })
            .fold(0.0f64, f64::max);
        assert!(worst.is_finite() && worst <= 4.8e-8, "max error {worst:e}");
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
                    (a, core::f64::consts::FRAC_PI_4 * (b / a))
                } else {
                    (
                        b,
                        core::f64::consts::FRAC_PI_2 - core::f64::consts::FRAC_PI_4 * (a / b),
                    )
                };
                let p = uniform_disk_concentric(u);
                let err =
                    ((p.x as f64 - r * phi.cos()).abs()).max((p.y as f64 - r * phi.sin()).abs());
                worst = worst.max(err);
            }
        }
        assert!(worst <= 4.0 * f32::EPSILON as f64, "worst {worst:e}");
    }
}
