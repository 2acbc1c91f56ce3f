//! Directions: uniform sphere and hemisphere, cosine-weighted hemisphere, uniform cone,
//! and the power-cosine (Phong) lobe. All in the local z-up frame; densities are per
//! unit **solid angle**.

use core::f32::consts::{FRAC_1_PI, PI};

use glam::{Vec2, Vec3};

use super::disk::concentric;
use super::{
    Domain, Warp, azimuth_to_unit, invert_uniform_disk_concentric, safe_sqrt, sincos_turns,
    unit_square,
};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

/// The direction with `cos θ = z`, `sin² θ = sin2`, azimuth `2π u`.
#[inline]
fn spherical(cos_theta: f32, sin2_theta: f32, u: f32) -> Vec3 {
    let sin_theta = safe_sqrt(sin2_theta);
    let (s, c) = sincos_turns(u);
    Vec3::new(sin_theta * c, sin_theta * s, cos_theta)
}

/// Unit length within rounding: directions from this module have `|w|² − 1` of a few
/// ulps; a density evaluated far off the sphere is a caller's error, but it is not 0.
#[inline]
fn on_sphere(w: Vec3) -> bool {
    (w.length_squared() - 1.0).abs() <= 1e-3
}

/// Uniform density on the sphere: `1/(4π)` sr⁻¹.
#[inline]
#[must_use]
pub fn uniform_sphere_pdf() -> f32 {
    0.25 * FRAC_1_PI
}

/// Uniform direction on the unit sphere: `z = 1 − 2u₀`, `φ = 2π u₁`.
///
/// # Derivation
///
/// With `dω = sin θ dθ dφ = d(−cos θ) dφ`, a uniform density `1/(4π)` over solid angle
/// is uniform in `z = cos θ ∈ [−1, 1]` and in φ (Archimedes' hat-box theorem: equal
/// slabs of z cut equal areas from the sphere). Inverting the CDFs,
/// `z = 1 − 2u₀`, `φ = 2π u₁`; the Jacobian is `|dz/du₀| |dφ/du₁| = 4π`.
#[inline]
#[must_use]
pub fn uniform_sphere(u: Vec2) -> Vec3 {
    let u = unit_square(u);
    let z = 1.0 - 2.0 * u.x;
    spherical(z, 1.0 - z * z, u.y)
}

/// Inverse of [`uniform_sphere`]: `u = ((1 − z)/2, φ/2π)`.
#[inline]
#[must_use]
pub fn invert_uniform_sphere(w: Vec3) -> Vec2 {
    Vec2::new(
        ((1.0 - w.z) * 0.5).clamp(0.0, 1.0),
        azimuth_to_unit(w.y.atan2(w.x)),
    )
}

/// The uniform density on the upper hemisphere, `1/(2π)` sr⁻¹ — the seed notes'
/// `p(ω) = 1/(2π)` — for directions with `z ≥ 0`. This function takes no direction, so
/// the caller is the one to give 0 below the horizon; [`UniformHemisphere`]'s
/// [`Warp::pdf`](super::Warp::pdf) does.
#[inline]
#[must_use]
pub fn uniform_hemisphere_pdf() -> f32 {
    0.5 * FRAC_1_PI
}

/// Uniform direction on the upper hemisphere (`z ≥ 0`): `z = u₀`, `φ = 2π u₁`; the
/// hemisphere half of [`uniform_sphere`], Jacobian `2π`.
#[inline]
#[must_use]
pub fn uniform_hemisphere(u: Vec2) -> Vec3 {
    let u = unit_square(u);
    let z = u.x;
    spherical(z, 1.0 - z * z, u.y)
}

/// Inverse of [`uniform_hemisphere`]: `u = (z, φ/2π)`.
#[inline]
#[must_use]
pub fn invert_uniform_hemisphere(w: Vec3) -> Vec2 {
    Vec2::new(w.z.clamp(0.0, 1.0), azimuth_to_unit(w.y.atan2(w.x)))
}

/// Cosine-weighted density on the upper hemisphere: `cos θ / π` sr⁻¹ for `cos θ ≥ 0`,
/// else 0 — the seed notes' `p(ω) = cos θ / π`.
#[inline]
#[must_use]
pub fn cosine_hemisphere_pdf(cos_theta: f32) -> f32 {
    if cos_theta > 0.0 {
        cos_theta * FRAC_1_PI
    } else {
        0.0
    }
}

/// Cosine-weighted direction on the upper hemisphere, by Malley's method: a uniform point
/// on the unit disk ([`uniform_disk_concentric`](super::uniform_disk_concentric)) lifted vertically onto the hemisphere.
///
/// # Derivation
///
/// Projecting the hemisphere straight down onto the disk maps a solid angle `dω` at
/// polar angle θ to the area `dA = cos θ dω` (the patch is tilted by θ from the disk's
/// plane). A uniform density `1/π` on the disk therefore becomes `cos θ / π` per unit
/// solid angle on the hemisphere: exactly the density that cancels the cosine of the
/// rendering equation. `z = √(1 − x² − y²)`.
///
/// The concentric map sends `u` to the circle of radius `r = max(|a|, |b|)` with
/// `(a, b) = 2u − 1`, so `1 − r² = min(1 − a², 1 − b²)`, and `1 − a² = (1 + a)(1 − a) =
/// 2u₀ · (2 − 2u₀)`: the first factor is exact and the second within half an ulp, so
/// `z²` is within about an ulp *relative* to itself, near the rim too, where `1 − |d|²`
/// or even `1 − |a|` (the rounded `a` near ±1) would cancel. It is computed from `u`,
/// beside the disk point rather than after it.
///
/// On the square's boundary the disk's rim would lift to `z = 0`, where the density
/// `cos θ/π` is 0 and a renderer's `f cos θ / pdf` is 0/0; `z` is kept ≥ 2⁻²⁴ instead
/// (`|w|` then differs from 1 by 2⁻⁴⁹), so that every sample has a positive density. Only
/// `u` within ~2⁻⁴⁹ of the boundary is affected.
#[inline]
#[must_use]
pub fn cosine_hemisphere(u: Vec2) -> Vec3 {
    let u = unit_square(u);
    let d = concentric(u);
    let one_minus_r2 = (2.0 * u) * (2.0 - 2.0 * u);
    Vec3::new(
        d.x,
        d.y,
        safe_sqrt(one_minus_r2.min_element()).max(f32::EPSILON / 2.0),
    )
}

/// Inverse of [`cosine_hemisphere`]: drop z and invert the concentric map.
#[inline]
#[must_use]
pub fn invert_cosine_hemisphere(w: Vec3) -> Vec2 {
    invert_uniform_disk_concentric(Vec2::new(w.x, w.y))
}

/// Uniform density on the cone `θ ≤ θmax` around +z: `1 / (2π (1 − cos θmax))` sr⁻¹
/// inside, 0 outside.
#[inline]
#[must_use]
pub fn uniform_cone_pdf(cos_theta_max: f32) -> f32 {
    1.0 / (2.0 * PI * (1.0 - cos_theta_max))
}

/// Uniform direction in the cone `θ ≤ θmax` around +z, given `cos θmax`:
/// `cos θ = 1 − u₀ (1 − cos θmax)`, `φ = 2π u₁`. See [`UniformCone`] for tiny cones.
///
/// # Derivation
///
/// Uniform over the cap's solid angle `2π (1 − cos θmax)` means uniform in `cos θ` over
/// `[cos θmax, 1]` (as for the sphere) and in φ. The sample is written with `1 − cos θ`,
/// so `u₀ = 0` gives the axis exactly and `sin² θ = (1 − cos θ)(1 + cos θ)` keeps its
/// digits near the axis. When θmax is tiny, `1 − cos θmax` itself cancels in f32 (for
/// θmax = 10⁻³, cos θmax is 0.9999995 and `1 − cos θmax` is off by ~10 %):
/// construct the cone from the angle with [`UniformCone::from_angle`] instead.
#[inline]
#[must_use]
pub fn uniform_cone(u: Vec2, cos_theta_max: f32) -> Vec3 {
    UniformCone::from_cos(cos_theta_max).sample(u)
}

/// Inverse of [`uniform_cone`].
#[inline]
#[must_use]
pub fn invert_uniform_cone(w: Vec3, cos_theta_max: f32) -> Vec2 {
    UniformCone::from_cos(cos_theta_max).invert_direction(w)
}

/// The uniform cone as a [`Warp`], stored by `1 − cos θmax` so that tiny cones keep
/// their digits.
///
/// ```
/// use pathmath::glam::Vec2;
/// use pathmath::sampling::{UniformCone, Warp};
///
/// // A cone of half-angle 10° about +z: samples inside it, with density 1/Ω.
/// let cone = UniformCone::from_angle(10f32.to_radians());
/// let w = cone.sample(Vec2::new(0.4, 0.6));
/// // Inside the cone up to an f32 ulp of cos θmax; pdf · Ω = 1 to f32 rounding (10⁻⁷).
/// assert!(w.z >= 10f32.to_radians().cos() - 1e-6);
/// assert!((cone.pdf(w) * cone.solid_angle() - 1.0).abs() < 1e-5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UniformCone {
    one_minus_cos_max: f32,
}

impl UniformCone {
    /// The cone of half-angle `theta_max` ∈ (0, π]: `1 − cos θmax = 2 sin²(θmax/2)`,
    /// exact to f32 precision for any angle.
    ///
    /// # Panics
    ///
    /// If `theta_max` is not in (0, π] ([`UniformCone::try_from_angle`] returns the
    /// reason instead).
    #[must_use]
    #[track_caller]
    pub fn from_angle(theta_max: f32) -> UniformCone {
        UniformCone::try_from_angle(theta_max).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`UniformCone::from_angle`] for an angle that comes from data.
    ///
    /// # Errors
    ///
    /// [`ParameterError`](super::ParameterError) unless `theta_max` is in (0, π].
    pub fn try_from_angle(theta_max: f32) -> Result<UniformCone, super::ParameterError> {
        super::parameter::Check {
            constructor: "UniformCone::from_angle",
        }
        .that(
            theta_max > 0.0 && theta_max <= PI,
            "theta_max",
            theta_max,
            "in (0, π]",
        )?;
        let s = (0.5 * theta_max).sin();
        Ok(UniformCone {
            one_minus_cos_max: 2.0 * s * s,
        })
    }

    /// The cone with `cos θmax` = `cos_theta_max` ∈ [−1, 1).
    ///
    /// # Panics
    ///
    /// If `cos_theta_max` is not in [−1, 1) (a cone of zero solid angle has no density;
    /// [`UniformCone::try_from_cos`] returns the reason instead).
    #[must_use]
    #[track_caller]
    pub fn from_cos(cos_theta_max: f32) -> UniformCone {
        UniformCone::try_from_cos(cos_theta_max).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`UniformCone::from_cos`] for a cosine that comes from data.
    ///
    /// # Errors
    ///
    /// [`ParameterError`](super::ParameterError) unless `cos_theta_max` is in [−1, 1).
    pub fn try_from_cos(cos_theta_max: f32) -> Result<UniformCone, super::ParameterError> {
        super::parameter::Check {
            constructor: "UniformCone::from_cos",
        }
        .that(
            (-1.0..1.0).contains(&cos_theta_max),
            "cos_theta_max",
            cos_theta_max,
            "in [-1, 1)",
        )?;
        Ok(UniformCone {
            one_minus_cos_max: 1.0 - cos_theta_max,
        })
    }

    /// The cone with `1 − cos θmax = one_minus_cos` ∈ (0, 2], the form that keeps tiny
    /// cones exact (a sphere of radius r at distance d subtends
    /// `1 − cos θmax = (r/d)² / (1 + √(1 − (r/d)²))`).
    ///
    /// # Panics
    ///
    /// If `one_minus_cos` is not in (0, 2] ([`UniformCone::try_from_one_minus_cos`]
    /// returns the reason instead).
    #[must_use]
    #[track_caller]
    pub fn from_one_minus_cos(one_minus_cos: f32) -> UniformCone {
        UniformCone::try_from_one_minus_cos(one_minus_cos).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`UniformCone::from_one_minus_cos`] for a value that comes from data.
    ///
    /// # Errors
    ///
    /// [`ParameterError`](super::ParameterError) unless `one_minus_cos` is in (0, 2].
    pub fn try_from_one_minus_cos(
        one_minus_cos: f32,
    ) -> Result<UniformCone, super::ParameterError> {
        super::parameter::Check {
            constructor: "UniformCone::from_one_minus_cos",
        }
        .that(
            one_minus_cos > 0.0 && one_minus_cos <= 2.0,
            "1 - cos θmax",
            one_minus_cos,
            "in (0, 2]",
        )?;
        Ok(UniformCone {
            one_minus_cos_max: one_minus_cos,
        })
    }

    /// `1 − cos θmax`.
    #[must_use]
    pub fn one_minus_cos_max(&self) -> f32 {
        self.one_minus_cos_max
    }

    /// The cone's solid angle, `2π (1 − cos θmax)`.
    #[must_use]
    pub fn solid_angle(&self) -> f32 {
        2.0 * PI * self.one_minus_cos_max
    }

    /// `1 − cos θ` of a unit direction, without cancellation near the axis:
    /// `(x² + y²) / (1 + z)` for `z > 0`.
    #[inline]
    fn one_minus_cos(w: Vec3) -> f32 {
        if w.z > 0.0 {
            (w.x * w.x + w.y * w.y) / (1.0 + w.z)
        } else {
            1.0 - w.z
        }
    }

    fn invert_direction(&self, w: Vec3) -> Vec2 {
        let t = (Self::one_minus_cos(w) / self.one_minus_cos_max).clamp(0.0, 1.0);
        Vec2::new(t, azimuth_to_unit(w.y.atan2(w.x)))
    }
}

impl Warp for UniformCone {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        let u = unit_square(u);
        let omc = u.x * self.one_minus_cos_max;
        spherical(1.0 - omc, omc * (2.0 - omc), u.y)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        // Inside when 1 − cos θ ≤ 1 − cos θmax, with a slack for rounding so that the rim
        // (u₀ = 1) is inside: a few ulps relatively, plus 4 ε sin θmax for the angle
        // (≈ 4 ε rad) by which a direction turned to an arbitrary axis and back is off
        // (`Oriented`: without it, 13 of 2·10⁶ samples of a sun-sized cone about random
        // axes had pdf 0). The slack is a band of relative measure ≲ 10⁻⁶ / θmax.
        let omc = self.one_minus_cos_max;
        let sin = (omc * (2.0 - omc)).max(0.0).sqrt();
        if on_sphere(w)
            && Self::one_minus_cos(w) <= omc * (1.0 + 8.0 * f32::EPSILON) + 4.0 * f32::EPSILON * sin
        {
            1.0 / self.solid_angle()
        } else {
            0.0
        }
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        Some(self.invert_direction(w))
    }
    fn domain(&self) -> Domain {
        Domain::Cap {
            axis: Vec3::Z,
            one_minus_cos: self.one_minus_cos_max,
        }
    }
}

/// The normalised power-cosine (Phong) lobe around +z with exponent `n ≥ 0`:
/// `p(ω) = (n + 1)/(2π) cosⁿ θ` sr⁻¹ for `cos θ > 0`, else 0.
///
/// # Derivation
///
/// Normalisation: `∫ cosⁿθ dω = 2π ∫₀¹ zⁿ dz = 2π/(n + 1)`. The marginal density of
/// `z = cos θ` is `(n + 1) zⁿ` on [0, 1], with CDF `z^(n+1)`; inverting,
/// `z = u₀^(1/(n+1))`, and φ is uniform. For large n, z is within ~1/n of 1, so the
/// sample is computed as `1 − z = −expm1(ln u₀ / (n + 1))` and
/// `sin² θ = (1 − z)(1 + z)` without cancellation. `n = 0` is the uniform hemisphere and
/// `n = 1` the cosine-weighted one. Glossy BRDFs (Phong, Blinn–Phong) importance-sample
/// their lobe this way, after rotating +z onto the lobe's axis with a
/// [`crate::frame::Frame`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerCosine {
    exponent: f32,
}

impl PowerCosine {
    /// The lobe with exponent `n`.
    ///
    /// # Panics
    ///
    /// If `n` is negative or not finite ([`PowerCosine::try_new`] returns the reason
    /// instead).
    #[must_use]
    #[track_caller]
    pub fn new(n: f32) -> PowerCosine {
        PowerCosine::try_new(n).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`PowerCosine::new`] for an exponent that comes from data (a Phong material's).
    ///
    /// # Errors
    ///
    /// [`ParameterError`](super::ParameterError) unless `n` is finite and ≥ 0.
    pub fn try_new(n: f32) -> Result<PowerCosine, super::ParameterError> {
        let n = super::parameter::Check {
            constructor: "PowerCosine::new",
        }
        .non_negative("exponent", n)?;
        Ok(PowerCosine { exponent: n })
    }

    /// The exponent n.
    #[must_use]
    pub fn exponent(&self) -> f32 {
        self.exponent
    }

    /// The density at a direction with `cos θ = cos_theta`.
    #[inline]
    #[must_use]
    pub fn pdf_cos(&self, cos_theta: f32) -> f32 {
        if cos_theta > 0.0 {
            (self.exponent + 1.0) * (0.5 * FRAC_1_PI) * cos_theta.min(1.0).powf(self.exponent)
        } else {
            0.0
        }
    }
}

impl Warp for PowerCosine {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        // u₀ = 0 would be z = 0 (ln 0 = −∞, expm1 → −1): the rim, legal.
        let u = unit_square(u);
        let omc = -((u.x.ln() / (self.exponent + 1.0)).exp_m1());
        spherical(1.0 - omc, omc * (2.0 - omc), u.y)
    }
    /// From the direction itself rather than `pdf_cos(w.z)`: `cosⁿ θ = exp(n ln(1 − (1 − cos θ)))`
    /// with `1 − cos θ = (x² + y²)/(|w| (|w| + z))`, which neither cancels near the axis nor
    /// depends on `|w|`. Through `w.z` the density's relative error is `n` times that of
    /// `z`: an f32 direction turned by a frame whose axis is 5e-8 longer than 1 (rounding)
    /// made a lobe of `n = 5452` integrate to 1.00054 (found by `tests/properties.rs`); this
    /// form is within ~16 ε of the true density wherever the lobe has its mass.
    fn pdf(&self, w: Vec3) -> f32 {
        if !on_sphere(w) || w.z <= 0.0 {
            return 0.0;
        }
        let len = w.length();
        let omc = ((w.x * w.x + w.y * w.y) / (len * (len + w.z))).min(1.0);
        // n = 0 is exactly uniform (and 0 · ln 0 at the rim would be NaN).
        let cos_n = if self.exponent == 0.0 {
            1.0
        } else {
            (self.exponent * (-omc).ln_1p()).exp()
        };
        (self.exponent + 1.0) * (0.5 * FRAC_1_PI) * cos_n
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        // u₀ = z^(n+1) = exp((n+1) ln z) with ln z = ln1p(−(1 − z)).
        let omc = UniformCone::one_minus_cos(w).min(1.0);
        let u0 = ((self.exponent + 1.0) * (-omc).ln_1p()).exp();
        Some(Vec2::new(
            u0.clamp(0.0, 1.0),
            azimuth_to_unit(w.y.atan2(w.x)),
        ))
    }
    fn domain(&self) -> Domain {
        // Where the mass is: 1 − z has mean 1/(n + 2); beyond 16/(n + 1) lies a fraction
        // (1 − 16/(n+1))^(n+1) ≤ e⁻¹⁶ of it. The harness still checks the rest.
        Domain::Cap {
            axis: Vec3::Z,
            one_minus_cos: (16.0 / (self.exponent + 1.0)).min(1.0),
        }
    }
}

/// [`uniform_sphere`] as a [`Warp`].
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformSphere;

impl Warp for UniformSphere {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        uniform_sphere(u)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        if on_sphere(w) {
            uniform_sphere_pdf()
        } else {
            0.0
        }
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        Some(invert_uniform_sphere(w))
    }
    fn domain(&self) -> Domain {
        Domain::Sphere
    }
}

/// [`uniform_hemisphere`] as a [`Warp`].
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformHemisphere;

impl Warp for UniformHemisphere {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        uniform_hemisphere(u)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        if on_sphere(w) && w.z >= 0.0 {
            uniform_hemisphere_pdf()
        } else {
            0.0
        }
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        Some(invert_uniform_hemisphere(w))
    }
    fn domain(&self) -> Domain {
        Domain::Cap {
            axis: Vec3::Z,
            one_minus_cos: 1.0,
        }
    }
}

/// [`cosine_hemisphere`] as a [`Warp`].
#[derive(Clone, Copy, Debug, Default)]
pub struct CosineHemisphere;

impl Warp for CosineHemisphere {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        cosine_hemisphere(u)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        if on_sphere(w) {
            cosine_hemisphere_pdf(w.z)
        } else {
            0.0
        }
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        Some(invert_cosine_hemisphere(w))
    }
    fn domain(&self) -> Domain {
        Domain::Cap {
            axis: Vec3::Z,
            one_minus_cos: 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_identities() {
        assert_eq!(cosine_hemisphere_pdf(-0.1), 0.0);
        assert_eq!(cosine_hemisphere_pdf(0.0), 0.0);
        assert_eq!(
            PowerCosine::new(1.0).pdf_cos(0.5),
            cosine_hemisphere_pdf(0.5)
        );
        assert_eq!(PowerCosine::new(0.0).pdf_cos(0.5), uniform_hemisphere_pdf());
        assert_eq!(uniform_sphere(Vec2::ZERO), Vec3::Z);
        assert_eq!(UniformCone::from_angle(1e-3).sample(Vec2::ZERO), Vec3::Z);
        // θmax = 1e-3: 1 − cos θmax = 5e-7 exactly to f32 precision from the angle.
        let c = UniformCone::from_angle(1e-3);
        assert!((c.one_minus_cos_max() / 5e-7 - 1.0).abs() < 1e-6);
        assert_eq!(UniformHemisphere.pdf(Vec3::new(0.0, 0.6, -0.8)), 0.0);
        assert_eq!(
            UniformCone::from_one_minus_cos(0.5),
            UniformCone::from_cos(0.5)
        );
    }

    /// Near the rim, z of `cosine_hemisphere` against `√(1 − r²)` in f64 from the same
    /// f32 `u`, relative to z: `2u₀` is exact, `2 − 2u₀` and the product round by half an
    /// ulp each, and the square root halves that and rounds once more, so z is within
    /// 1 ulp (2⁻²³) relative; the bound allows 2 (measured: 8.6·10⁻⁸, 0.72 ulp).
    ///
    /// The reference takes `1 − r` as `g = 2 min(u, 1 − u)`, the distance of `2u − 1`
    /// from ±1, the smaller of the two coordinates', and `1 − r² = g (2 − g)`: each f64
    /// step rounds by 2⁻⁵³ relative, so it is good to ~10⁻¹⁶ relative at the rim too.
    /// (`1 − a²` from the f64 `a = 2u₀ − 1` is not: at `u₀ = 2.5·10⁻¹¹`, `a` needs 58
    /// bits, and the rounding is up to 10⁻⁶ of `1 − a²`, more than the bound.)
    ///
    /// `u₀` runs over f32s that are not multiples of 2⁻²⁴ (as a Sobol point's can be).
    /// Computing `(1 − r)(1 + r)` from the rounded `a = 2u₀ − 1` instead, as this did
    /// before, fails it: at `u₀ = 2.5·10⁻¹¹`, `a` rounds to −1 and z to 0 (relative
    /// error 1).
    #[test]
    fn cosine_hemisphere_keeps_grazing_z_accurate() {
        let mut worst = 0.0f64;
        for k in 1..=4096 {
            for u0 in [k as f32 * 2.5e-11, 1.0 - k as f32 * 6e-8] {
                for u1 in [0.5f32, 0.37, 0.62] {
                    let w = cosine_hemisphere(Vec2::new(u0, u1));
                    let gap = |x: f32| 2.0 * (x as f64).min(1.0 - x as f64);
                    let g = gap(u0).min(gap(u1));
                    let want = (g * (2.0 - g)).sqrt();
                    assert!(w.is_finite() && want > 0.0, "u = ({u0}, {u1}) -> {w}");
                    worst = worst.max((w.z as f64 - want).abs() / want);
                }
            }
        }
        println!("cosine_hemisphere: worst relative error of z near the rim {worst:e}");
        assert!(
            worst <= 2.0 * f32::EPSILON as f64,
            "relative error of z {worst:e}"
        );
    }
}
