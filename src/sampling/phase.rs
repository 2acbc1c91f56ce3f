//! Phase functions: how a participating medium scatters light. A phase function is a
//! density on the sphere of directions, so each is a warp here, sampled exactly.

use glam::{DVec3, Vec2, Vec3};

use super::{Domain, Warp, azimuth_to_unit, sincos_turns};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

/// The Henyey–Greenstein phase function with asymmetry `g ∈ (−1, 1)`, as a warp about
/// +z, the direction in which the light travels before it scatters:
///
/// `p(ω) = (1 − g²) / (4π (1 + g² − 2g μ)^{3/2})`, `μ = ω · z = cos θ`,
///
/// per solid angle. `g` is the mean cosine of the scattering angle, `E[μ] = g`: `g > 0`
/// scatters forward (most light keeps going, as in fog and clouds), `g < 0` backward,
/// `g = 0` uniformly. It is normalised for every `g`, so it is sampled exactly: a phase
/// function's value is its own sampling density and a sample's weight is 1.
///
/// # Derivation
///
/// φ is uniform and `μ` has the density `½ (1 − g²) s^{−3/2}`, `s = 1 + g² − 2gμ`. With
/// `ds = −2g dμ`, its CDF is
/// `P(μ) = (1 − g²)/(2g) · (s(μ)^{−½} − (1 + g)^{−1})`, and `P = ξ` solves to
/// `s = ((1 − g²)/(1 − g + 2gξ))²`, the textbook `μ = (1 + g² − s)/(2g)`. That form
/// cancels as `g → 0` (pbrt-v3 switches to the uniform sphere below |g| = 10⁻³, which is
/// then not quite the density it reports; pbrt-v4 clamps g to ±0.99, where its f32 form
/// loses the lobe). Multiplying out over the common denominator
/// `d = 1 − g + 2gξ` removes the division by `g`:
///
/// `μ = (2ξ (1 + g²)(1 − g + gξ) − (1 − g)²) / d²`,
///
/// exact at `g = 0` (`μ = 2ξ − 1`), `μ(0) = −1`, `μ(1) = 1`. The inverse is, with
/// `r = √s`, `ξ = (1 − g)(1 + μ) / (r (1 + g + r))`, from
/// `(1 − g²)/r − (1 − g) = (1 − g)(1 + g − r)/r` and
/// `1 + g − r = 2g(1 + μ)/(1 + g + r)`: again no division by `g`. Both are computed in
/// f64, which keeps the lobe of `g = 0.999` (its width ~`1 − g`) resolved.
///
/// In a renderer's terms (pbrt-v4's `HGPhaseFunction`, both directions pointing away
/// from the scattering point as a BSDF's), light arriving from `wi` and leaving towards
/// `wo` has turned by `cos θ = −wo · wi`: [`HenyeyGreenstein::eval`] and
/// [`HenyeyGreenstein::sample_wi`] take that convention.
///
/// ```
/// use pathmath::glam::{Vec2, Vec3};
/// use pathmath::sampling::{HenyeyGreenstein, Warp};
///
/// let hg = HenyeyGreenstein::new(0.6).unwrap();
/// // ∫ p dω = 1, and p(+z) = (1 − g²)/(4π (1 − g)³) = (1 + g)/(4π (1 − g)²).
/// let peak = 1.6 / (4.0 * std::f32::consts::PI * 0.16);
/// assert!((hg.pdf(Vec3::Z) / peak - 1.0).abs() < 1e-6);
/// // The sample for u has the density pdf gives, and inverting it gives u back.
/// let w = hg.sample(Vec2::new(0.3, 0.7));
/// assert!((w.length() - 1.0).abs() < 1e-6);
/// assert!((hg.invert(w).unwrap() - Vec2::new(0.3, 0.7)).abs().max_element() < 1e-5);
/// // Light leaving towards wo = +z (a camera up there) scatters mostly forward: it came
/// // travelling along +z too, from wi near −z; its density is the warp's at −wi.
/// let wi = hg.sample_wi(Vec3::Z, Vec2::new(0.9, 0.2));
/// assert!(wi.z < -0.5 && (hg.eval(Vec3::Z, wi) / hg.pdf(-wi) - 1.0).abs() < 1e-5);
/// ```
///
/// Source: Henyey and Greenstein, *Diffuse radiation in the galaxy*, ApJ 93 (1941);
/// Pharr, Jakob and Humphreys, *Physically Based Rendering* (4th ed.), §11.3.1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HenyeyGreenstein {
    g: f64,
}

/// Why a phase function could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AsymmetryError(pub f32);

impl core::fmt::Display for AsymmetryError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "a Henyey–Greenstein asymmetry g must be finite and in (−1, 1), got {}",
            self.0
        )
    }
}

impl core::error::Error for AsymmetryError {}

impl HenyeyGreenstein {
    /// The phase function of asymmetry `g`.
    ///
    /// # Errors
    ///
    /// [`AsymmetryError`] unless `−1 < g < 1` (at ±1 it is a delta, no density).
    pub fn new(g: f32) -> Result<HenyeyGreenstein, AsymmetryError> {
        if g > -1.0 && g < 1.0 {
            Ok(HenyeyGreenstein { g: g as f64 })
        } else {
            Err(AsymmetryError(g))
        }
    }

    /// The asymmetry `g`, the mean cosine of the scattering angle.
    #[must_use]
    pub fn g(&self) -> f32 {
        self.g as f32
    }

    /// The density of `μ = cos θ`'s direction, per solid angle, in f64.
    fn density(&self, mu: f64) -> f64 {
        let g = self.g;
        let s = (1.0 + g * g - 2.0 * g * mu).max(0.0);
        (1.0 - g * g) / (4.0 * core::f64::consts::PI * s * s.sqrt())
    }

    /// The phase function for light arriving from `wi` and leaving towards `wo` (unit
    /// vectors pointing away from the scattering point): `p(−wo · wi)`, per solid angle;
    /// also the density with which [`HenyeyGreenstein::sample_wi`] draws `wi`.
    #[must_use]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> f32 {
        self.density((-wo.dot(wi)).clamp(-1.0, 1.0) as f64) as f32
    }

    /// A direction `wi` the light came from, for the unit `wo` it leaves along and
    /// `u ∈ [0, 1]²`, with density [`HenyeyGreenstein::eval`]`(wo, wi)`: the light's
    /// direction of travel before it scattered, `−wi`, is the warp's sample about the
    /// direction it travels after, `wo` (the density is symmetric in the two).
    #[must_use]
    pub fn sample_wi(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let local = self.sample(u);
        -crate::frame::Frame::from_normal(wo).to_world(local)
    }
}

impl Warp for HenyeyGreenstein {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        let u = super::unit_square(u);
        let (g, xi) = (self.g, u.x as f64);
        let d = 1.0 - g + 2.0 * g * xi;
        let mu = ((2.0 * xi * (1.0 + g * g) * (1.0 - g + g * xi) - (1.0 - g) * (1.0 - g))
            / (d * d))
            .clamp(-1.0, 1.0);
        let sin = ((1.0 - mu) * (1.0 + mu)).max(0.0).sqrt();
        let (s, c) = sincos_turns(u.y);
        DVec3::new(sin * c as f64, sin * s as f64, mu).as_vec3()
    }
    fn pdf(&self, w: Vec3) -> f32 {
        let len = w.length();
        if !(len > 0.0 && len.is_finite()) {
            return 0.0;
        }
        self.density((w.z / len).clamp(-1.0, 1.0) as f64) as f32
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        let len = w.as_dvec3().length();
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        let (g, mu) = (self.g, (w.z as f64 / len).clamp(-1.0, 1.0));
        let r = (1.0 + g * g - 2.0 * g * mu).max(0.0).sqrt();
        let xi = (1.0 - g) * (1.0 + mu) / (r * (1.0 + g + r));
        Some(Vec2::new(
            xi.clamp(0.0, 1.0) as f32,
            azimuth_to_unit(w.y.atan2(w.x)),
        ))
    }
    fn domain(&self) -> Domain {
        Domain::Sphere
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_asymmetries_are_refused() {
        for g in [1.0, -1.0, 1.5, f32::NAN, f32::INFINITY] {
            let e = HenyeyGreenstein::new(g).unwrap_err();
            assert!(e.0 == g || g.is_nan() && e.0.is_nan(), "g = {g}");
        }
        assert!(HenyeyGreenstein::new(0.999).is_ok() && HenyeyGreenstein::new(-0.999).is_ok());
    }

    /// The closed forms of the ends: u.x = 0 is straight back (μ = −1), 1 straight on,
    /// at any g, the cancellation-free form included; g = 0 is the uniform sphere's
    /// `μ = 2ξ − 1` exactly.
    #[test]
    fn the_sample_reaches_both_poles_and_is_uniform_at_g_zero() {
        for g in [-0.9, -1e-6, 0.0, 1e-6, 0.5, 0.999] {
            let hg = HenyeyGreenstein::new(g).unwrap();
            assert!(
                (hg.sample(Vec2::new(0.0, 0.3)).z + 1.0).abs() < 1e-6,
                "g = {g}"
            );
            assert!(
                (hg.sample(Vec2::new(1.0, 0.3)).z - 1.0).abs() < 1e-6,
                "g = {g}"
            );
        }
        let hg = HenyeyGreenstein::new(0.0).unwrap();
        for xi in [0.1f32, 0.25, 0.6, 0.9] {
            assert!((hg.sample(Vec2::new(xi, 0.0)).z - (2.0 * xi - 1.0)).abs() < 1e-6);
        }
    }
}
