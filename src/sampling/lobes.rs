//! Lobes about +z beside the power cosine and GGX: the von Mises–Fisher distribution
//! (Mitsuba 3's `square_to_von_mises_fisher`) and Beckmann's microfacet normals.

use glam::{DVec3, Vec2, Vec3};

use super::{Domain, Warp, azimuth_to_unit, sincos_turns};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

/// Below this κ the von Mises–Fisher density is the uniform sphere's to 10⁻¹² relative.
const VMF_UNIFORM: f64 = 1e-12;

/// The unit direction at polar `1 − cos θ = omc` and azimuth `2π t`, in f64 (`sin θ`
/// from `omc (2 − omc)`, accurate for lobes narrower than f32 resolves `1 − cos`).
fn polar(omc: f64, t: f32) -> Vec3 {
    let sin = (omc * (2.0 - omc)).max(0.0).sqrt();
    let (s, c) = sincos_turns(t);
    DVec3::new(sin * c as f64, sin * s as f64, 1.0 - omc).as_vec3()
}

/// `1 − cos θ` of a direction of any non-zero length, in f64, from `sin² θ/(1 + cos θ)`
/// where `cos θ > 0` (no cancellation at the pole); `None` for a zero or non-finite one.
fn one_minus_cos(w: Vec3) -> Option<f64> {
    let d = w.as_dvec3();
    let len = d.length();
    if !(len > 0.0 && len.is_finite()) {
        return None;
    }
    let (z, rho2) = (d.z / len, (d.x * d.x + d.y * d.y) / (len * len));
    Some(if z > 0.0 { rho2 / (1.0 + z) } else { 1.0 - z })
}

/// The von Mises–Fisher distribution on the sphere with concentration `κ ≥ 0`, about +z:
///
/// `p(ω) = κ e^{κ(μ − 1)} / (2π (1 − e^{−2κ}))`, `μ = ω · z`,
///
/// per solid angle (the sphere's Gaussian: for large κ its polar angle is about
/// Rayleigh-distributed with `σ = 1/√κ`; κ = 0 is the uniform sphere).
///
/// # Derivation
///
/// `φ` is uniform, and `μ` has the density `κ e^{κ(μ − 1)}/(1 − e^{−2κ})` on `[−1, 1]`
/// (the usual `κ e^{κμ}/(2 sinh κ)` times `e^{−κ}/e^{−κ}`, which cannot overflow), whose CDF
/// `(e^{κ(μ−1)} − e^{−2κ})/(1 − e^{−2κ}) = ξ` solves to
/// `1 − μ = −ln(1 + (1 − ξ)(e^{−2κ} − 1))/κ`, written with `ln_1p` and `exp_m1` so that
/// it holds its digits as κ → 0 (where it tends to `2(1 − ξ)`) and gives `1 − μ` itself
/// for sharp lobes (Jakob, *Numerically stable sampling of the von Mises–Fisher
/// distribution*, 2012). The inverse is the CDF, `ξ = (e^{κ(μ−1)} − 1 − (e^{−2κ} − 1)) /
/// (1 − e^{−2κ})`, again in `exp_m1`.
///
/// ```
/// use pathmath::glam::Vec2;
/// use pathmath::sampling::{VonMisesFisher, Warp};
///
/// let vmf = VonMisesFisher::new(50.0).unwrap();
/// // E[μ] = coth κ − 1/κ: 0.98 at κ = 50. Stratified in ξ, 10⁴ samples are plenty.
/// let n = 10_000;
/// let mean = (0..n).map(|k| vmf.sample(Vec2::new((k as f32 + 0.5) / n as f32, 0.4)).z as f64).sum::<f64>() / n as f64;
/// assert!((mean - (1.0 / 50f64.tanh() - 1.0 / 50.0)).abs() < 1e-4, "{mean}");
/// // The peak density is κ/(2π(1 − e^{−2κ})).
/// let peak = 50.0 / (2.0 * std::f32::consts::PI);
/// assert!((vmf.pdf(pathmath::glam::Vec3::Z) / peak - 1.0).abs() < 1e-6);
/// ```
///
/// Source: Fisher, *Dispersion on a sphere*, Proc. R. Soc. A 217 (1953); Jakob (2012).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VonMisesFisher {
    kappa: f64,
}

impl VonMisesFisher {
    /// The distribution of concentration `kappa`.
    ///
    /// # Errors
    ///
    /// [`ParameterError`](super::ParameterError) unless `kappa` is finite and ≥ 0.
    pub fn new(kappa: f32) -> Result<VonMisesFisher, super::ParameterError> {
        let kappa = super::parameter::Check {
            constructor: "VonMisesFisher::new",
        }
        .non_negative("kappa", kappa)?;
        Ok(VonMisesFisher {
            kappa: kappa as f64,
        })
    }

    /// The concentration κ.
    #[must_use]
    pub fn kappa(&self) -> f32 {
        self.kappa as f32
    }

    /// The density at `1 − μ = omc`, in f64.
    fn density(&self, omc: f64) -> f64 {
        let k = self.kappa;
        if k < VMF_UNIFORM {
            return 0.25 / core::f64::consts::PI;
        }
        k * (-k * omc).exp() / (core::f64::consts::TAU * -(-2.0 * k).exp_m1())
    }
}

impl Warp for VonMisesFisher {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        // ξ below the smallest positive f32 is taken as it: the density there, ≥ κξ/(2π),
        // stays a positive f32 (at ξ = 0 a sharp lobe's back pole, e^{−2κ}, underflows).
        let u = super::unit_square(u);
        let (k, xi) = (
            self.kappa,
            (u.x as f64).clamp(f32::from_bits(1) as f64, 1.0),
        );
        // ln(ξ + (1 − ξ) e^{−2κ}) = ln(1 + a): by ln_1p where 1 + a is not small, and
        // from its terms where it is (1 − ξ rounds to 1 for the smallest ξ).
        let a = (1.0 - xi) * (-2.0 * k).exp_m1();
        let ln = if a < -0.5 {
            (xi + (1.0 - xi) * (-2.0 * k).exp()).ln()
        } else {
            a.ln_1p()
        };
        let omc = if k < VMF_UNIFORM {
            2.0 * (1.0 - xi)
        } else {
            -ln / k
        };
        polar(omc.clamp(0.0, 2.0), u.y)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        one_minus_cos(w).map_or(0.0, |omc| self.density(omc) as f32)
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        let omc = one_minus_cos(w)?;
        let k = self.kappa;
        let xi = if k < VMF_UNIFORM {
            1.0 - omc / 2.0
        } else {
            ((-k * omc).exp_m1() - (-2.0 * k).exp_m1()) / -(-2.0 * k).exp_m1()
        };
        Some(Vec2::new(
            xi.clamp(0.0, 1.0) as f32,
            azimuth_to_unit(w.y.atan2(w.x)),
        ))
    }
    fn domain(&self) -> Domain {
        // Where the mass is: beyond 1 − μ = 16/κ lies e⁻¹⁶/(1 − e^{−2κ}) of it. The
        // harness still checks the rest.
        Domain::Cap {
            axis: Vec3::Z,
            one_minus_cos: (16.0 / self.kappa).min(2.0) as f32,
        }
    }
}

/// Beckmann's microfacet normals with roughness `α > 0`, about +z, drawn with the
/// density `D(h) cos θ_h` (which integrates to 1 over the hemisphere: the projected
/// microfacet area of a unit of surface is 1):
///
/// `D(h) = e^{−tan² θ/α²} / (π α² cos⁴ θ)`, so `p(h) = e^{−tan² θ/α²} / (π α² cos³ θ)`.
///
/// # Derivation
///
/// In the slope domain `m = −(h_x, h_y)/h_z` Beckmann's distribution is a Gaussian of
/// variance `α²/2` per axis, whose squared radius `tan² θ` is exponential:
/// `P(tan² θ ≤ t) = 1 − e^{−t/α²}`. So `tan² θ = −α² ln(1 − ξ)` (by `ln_1p`), φ uniform,
/// and the inverse is `ξ = −expm1(−tan² θ/α²)`. The density follows from
/// `dω = sin θ dθ dφ` and `d(tan² θ) = 2 tan θ/cos² θ dθ`. `ξ = 1` would send the normal
/// to the horizon, where the density is 0: it is kept at the largest f64 below 1
/// (`tan² θ = 36.7 α²`), a direction of positive density.
///
/// The same distribution as the GGX one of [`super::TrowbridgeReitz`], but with a
/// Gaussian's tail instead of a power law's: at the same α its highlights have less
/// glow. (Sampling only the normals visible from a direction, as `VisibleNormals` does
/// for GGX, needs Beckmann's slope CDF inverted numerically; not provided.)
///
/// ```
/// use pathmath::glam::Vec2;
/// use pathmath::sampling::{BeckmannNormals, Warp};
///
/// let beckmann = BeckmannNormals::new(0.3).unwrap();
/// // tan² θ is exponential with mean α²: E[tan² θ] = 0.09.
/// let n = 10_000;
/// let t2 = |k: u32| {
///     let h = beckmann.sample(Vec2::new((k as f32 + 0.5) / n as f32, 0.1));
///     ((h.x * h.x + h.y * h.y) / (h.z * h.z)) as f64
/// };
/// let mean = (0..n).map(t2).sum::<f64>() / n as f64;
/// assert!((mean - 0.09).abs() < 1e-3, "{mean}");
/// ```
///
/// Source: Beckmann and Spizzichino, *The scattering of electromagnetic waves from rough
/// surfaces* (1963); Walter et al., *Microfacet models for refraction through rough
/// surfaces*, EGSR 2007.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeckmannNormals {
    alpha: f64,
}

impl BeckmannNormals {
    /// The normals of roughness `alpha`.
    ///
    /// # Errors
    ///
    /// [`ParameterError`](super::ParameterError) unless `alpha` is finite and > 0.
    pub fn new(alpha: f32) -> Result<BeckmannNormals, super::ParameterError> {
        let alpha = super::parameter::Check {
            constructor: "BeckmannNormals::new",
        }
        .positive("alpha", alpha)?;
        Ok(BeckmannNormals {
            alpha: alpha as f64,
        })
    }

    /// The roughness α.
    #[must_use]
    pub fn alpha(&self) -> f32 {
        self.alpha as f32
    }

    /// Beckmann's `D(h)` for a unit `h` (0 below the horizon).
    #[must_use]
    pub fn d(&self, h: Vec3) -> f32 {
        let z = h.z as f64;
        if z.is_nan() || z <= 0.0 {
            return 0.0;
        }
        let (a2, c2) = (self.alpha * self.alpha, z * z);
        let tan2 = (1.0 - c2).max(0.0) / c2;
        ((-tan2 / a2).exp() / (core::f64::consts::PI * a2 * c2 * c2)) as f32
    }
}

impl Warp for BeckmannNormals {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        let u = super::unit_square(u);
        let xi = (u.x as f64).min(1.0 - f64::EPSILON / 2.0);
        let tan2 = -self.alpha * self.alpha * (-xi).ln_1p();
        // 1 − cos θ = 1 − 1/√(1 + t²) = t² / (√(1 + t²)(1 + √(1 + t²))).
        let sec = (1.0 + tan2).sqrt();
        polar(tan2 / (sec * (1.0 + sec)), u.y)
    }
    fn pdf(&self, h: Vec3) -> f32 {
        let len = h.length();
        if !(len > 0.0 && len.is_finite()) {
            return 0.0;
        }
        let h = h / len;
        self.d(h) * h.z.max(0.0)
    }
    fn invert(&self, h: Vec3) -> Option<Vec2> {
        let d = h.as_dvec3();
        if !(d.z > 0.0 && d.is_finite()) {
            return None;
        }
        let tan2 = (d.x * d.x + d.y * d.y) / (d.z * d.z);
        let xi = -(-tan2 / (self.alpha * self.alpha)).exp_m1();
        Some(Vec2::new(
            xi.clamp(0.0, 1.0) as f32,
            azimuth_to_unit(h.y.atan2(h.x)),
        ))
    }
    fn domain(&self) -> Domain {
        // Where the mass is: beyond tan² θ = 16 α² lies e⁻¹⁶ of it.
        let tan2 = 16.0 * self.alpha * self.alpha;
        let sec = (1.0 + tan2).sqrt();
        Domain::Cap {
            axis: Vec3::Z,
            one_minus_cos: (tan2 / (sec * (1.0 + sec))).min(1.0) as f32,
        }
    }
}

#[cfg(test)]
mod tests {
    use alloc::string::ToString;

    use super::*;

    #[test]
    fn parameters_out_of_range_are_refused() {
        assert!(
            VonMisesFisher::new(-1.0).is_err()
                && VonMisesFisher::new(f32::NAN).is_err()
                && VonMisesFisher::new(f32::INFINITY).is_err()
        );
        assert!(BeckmannNormals::new(0.0).is_err() && BeckmannNormals::new(f32::NAN).is_err());
        assert!(VonMisesFisher::new(0.0).is_ok() && BeckmannNormals::new(1e-3).is_ok());
        assert_eq!(
            VonMisesFisher::new(-1.0).unwrap_err().to_string(),
            "VonMisesFisher::new: kappa must be finite and >= 0, got -1"
        );
    }

    /// κ = 0 is the uniform sphere exactly; the density is continuous in κ there (the
    /// κ just above the switch gives 1/(4π) to 10⁻¹²); a very sharp lobe's samples keep
    /// their polar angle (σ = 1/√κ = 10⁻³ rad resolved in f64 before the f32 rounding).
    #[test]
    fn von_mises_fisher_at_its_limits() {
        let uniform = VonMisesFisher::new(0.0).unwrap();
        for xi in [0.0f32, 0.3, 1.0] {
            assert!((uniform.sample(Vec2::new(xi, 0.2)).z - (2.0 * xi - 1.0)).abs() < 1e-6);
        }
        let tiny = VonMisesFisher { kappa: 2e-12 };
        assert!((tiny.density(1.0) * 4.0 * core::f64::consts::PI - 1.0).abs() < 1e-11);
        let sharp = VonMisesFisher::new(1e6).unwrap();
        let w = sharp.sample(Vec2::new(0.5, 0.0));
        // 1 − μ = ln 2/κ at the median: θ = √(2 ln 2/κ).
        let theta = (w.x as f64).atan2(w.z as f64);
        assert!(
            (theta / (2.0 * 2f64.ln() / 1e6).sqrt() - 1.0).abs() < 1e-5,
            "{theta}"
        );
    }
}
