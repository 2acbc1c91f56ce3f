//! §1.5 — BSDFs: the `f_r` of the rendering equation, with the sampling, density and
//! transport rules an integrator needs, each checked by [`testing::verify_bsdf`].
//!
//! # The shading frame
//!
//! Every function here works in the local shading frame that [`Frame::to_local`] gives:
//! **z is the surface normal**, and `wo` (towards the viewer, or the previous vertex)
//! and `wi` (towards the light, or the next vertex) both point **away** from the
//! surface. `cos θ = w.z`. A direction with `w.z < 0` is below the surface: for a
//! reflector that is the back side (the reflectors here are two-sided, like pbrt-v4's:
//! they reflect on whichever side `wo` is), for a [`Dielectric`] or [`RoughDielectric`]
//! it is inside the material, whose index over the outside's is [`Bsdf::eta`].
//!
//! # What an integrator gets
//!
//! * [`Bsdf::eval`]`(wo, wi)`: `f(wo, wi)`, per RGB channel, **without** the cosine; 0
//!   for delta lobes (their directions have measure zero).
//! * [`Bsdf::pdf`]`(wo, wi)`: the solid-angle density with which [`Bsdf::sample`] returns
//!   `wi` from a non-delta lobe. It integrates to `1 − P(None) − P(delta)` over the
//!   sphere: a sample that is refused (`None`) or that takes a delta lobe is not part of
//!   the density.
//! * [`Bsdf::sample`]`(wo, u, u_lobe)`: a direction with its weight `f |cos θi| / pdf`.
//!   For a delta lobe `delta` is set, the weight is the lobe's own (what `f |cos θi| /
//!   pdf` is in the limit: the Fresnel reflectance over the probability of choosing the
//!   lobe, for instance), and `pdf` is the probability with which that lobe was chosen
//!   (a probability, not a density; pbrt-v4's convention).
//!
//! # Radiance and importance through refraction
//!
//! Radiance crossing a smooth interface into a medium of index η is compressed into a
//! narrower cone (Snell's law) and grows by η² (`L/η²` is invariant along a ray,
//! Veach 1997 §5.2). A BTDF that carries **radiance** therefore holds a factor
//! `(η_o/η_i)²`, the index on `wo`'s side over the index on `wi`'s; one that carries
//! **importance** (light paths in bidirectional methods, which run the other way) does
//! not. The two differ by exactly that factor, so this module keeps one rule:
//!
//! * [`Bsdf::eval`] and [`Bsdf::sample`] are the **radiance** forms (what a path tracer
//!   calls);
//! * [`Bsdf::eval_importance`] and [`Bsdf::sample_importance`] multiply by
//!   [`importance_factor`]`(eta, wo, wi) = (η_i/η_o)²` for a transmission (1 for a
//!   reflection). Their default bodies do it for every BSDF that reports its
//!   [`Bsdf::eta`].
//!
//! With that rule the generalised reciprocity of a BTDF (Veach 1997, eq. 5.12) reads
//! `f(wo, wi) / η_o² = f(wi, wo) / η_i²`, and `f_importance(wo, wi) = f(wi, wo)`: the
//! importance form from `wo` is the radiance form seen from `wi`. Energy conservation is
//! a statement about light leaving the surface: `∫ f_importance(wo, wi) |cos θi| dωi ≤ 1`.
//! The radiance form's integral can exceed 1 inside glass (`F + (1 − F) η²` at normal
//! incidence from inside: light from outside is concentrated into a smaller cone), and
//! [`testing::verify_bsdf`] checks the bound on the importance form.
//!
//! ```
//! use pathmath::bsdf::{Bsdf, Dielectric, Lambertian, RoughConductor};
//! use pathmath::glam::{Vec2, Vec3};
//! let wo = Vec3::new(0.6, 0.0, 0.8);
//! // A Lambertian's sample weight is its reflectance: f cos / pdf = (ρ/π) cos / (cos/π).
//! let white = Lambertian::new(Vec3::splat(0.8));
//! let s = white.sample(wo, Vec2::new(0.3, 0.7), 0.5).unwrap();
//! assert!((s.weight - Vec3::splat(0.8)).abs().max_element() < 1e-6 && !s.delta);
//! assert!((s.pdf - white.pdf(wo, s.wi)).abs() < 1e-6);
//! // Glass from outside: reflection or refraction, each a delta lobe.
//! let glass = Dielectric::new(1.5);
//! let t = glass.sample(wo, Vec2::ZERO, 0.99).unwrap();
//! assert!(t.delta && t.wi.z < 0.0);
//! // Rough gold: the weight is F G2/G1, at most F.
//! let gold = RoughConductor::new(0.3, Vec3::new(0.143, 0.374, 1.442), Vec3::new(3.983, 2.385, 1.603));
//! if let Some(s) = gold.sample(wo, Vec2::new(0.2, 0.4), 0.0) {
//!     let f = gold.eval(wo, s.wi) * s.wi.z / gold.pdf(wo, s.wi);
//!     assert!((f - s.weight).abs().max_element() < 1e-4 && s.weight.max_element() <= 1.0);
//! }
//! ```
//!
//! # Building a BSDF
//!
//! Every BSDF here has two constructors that check the same rule: `try_new` (and
//! `try_<name>` beside each other named constructor: [`Dielectric::try_schlick`],
//! [`RoughConductor::try_anisotropic`], ...) returns a [`BsdfError`] that names the
//! parameter and its value, for what a scene file or a user supplies; `new` (and
//! `<name>`) panics with that message, for constants written in code. `new` is
//! `try_new(..).unwrap_or_else(|e| panic!("{e}"))`, so the two cannot disagree.
//!
//! The ranges, each where every value, sample and density stays finite and consistent
//! (`tests/bsdf.rs` checks both ends): a reflectance is finite and ≥ 0 per channel (above
//! 1 it makes energy, which is accepted and which [`testing::verify_bsdf`] rejects); a
//! [`Scaled`] scale is in [0, 1]³; a GGX roughness is in [[`ALPHA_MIN`], [`ALPHA_MAX`]]; a
//! dielectric's relative index is in [[`ETA_MIN`], [`ETA_MAX`]] (and ≠ 1 for
//! [`RoughDielectric`]); a conductor's complex index has `eta > 0` and `k ≥ 0`, finite.
//!
//! # Arguments outside the domain
//!
//! The hot-loop methods never turn bad arguments into a finite-looking answer, in
//! release builds too:
//!
//! * [`Bsdf::sample`] returns `None` for a `wo` that is not finite or lies in the tangent
//!   plane (`wo.z = 0`), and for a NaN in `u` or `u_lobe`. Otherwise `u` is clamped into
//!   [0, 1]² and `u_lobe` into [0, 1] (as [`Light::sample`] clamps its `u`): the sample is
//!   the clamped argument's, and its `wi` is unit.
//! * [`Bsdf::eval`] and [`Bsdf::pdf`] return 0 when `wo` or `wi` is not finite.
//!
//! [`Frame::to_local`]: crate::frame::Frame::to_local
//! [`testing::verify_bsdf`]: crate::testing::verify_bsdf
//! [`Light::sample`]: crate::light::Light::sample

use core::fmt;

use glam::{Vec2, Vec3};

/// A direction sampled by [`Bsdf::sample`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    /// The sampled direction, unit length, pointing away from the surface.
    pub wi: Vec3,
    /// `f(wo, wi) |cos θi| / pdf` per channel; for a delta lobe, the lobe's own weight.
    pub weight: Vec3,
    /// The solid-angle density of `wi`; for a delta lobe, the probability with which the
    /// lobe was chosen.
    pub pdf: f32,
    /// Whether `wi` came from a delta lobe (a mirror, smooth glass): no light sampling
    /// or MIS can reach it.
    pub delta: bool,
}

/// A bidirectional scattering distribution function in the shading frame (see the
/// [module](self) docs for the conventions). Implement the three required methods; the
/// others have default bodies that are right for every BSDF that does not refract, and
/// for one that does once it reports its [`Bsdf::eta`].
///
/// ```
/// use pathmath::bsdf::{Bsdf, Lambertian};
/// use pathmath::glam::{Vec2, Vec3};
///
/// let white = Lambertian::new(Vec3::splat(0.8));
/// let wo = Vec3::new(0.0, 0.6, 0.8);
/// let s = white.sample(wo, Vec2::new(0.3, 0.7), 0.5).unwrap();
/// // Cosine sampling: the weight f cos θ / pdf is the albedo; pdf agrees with sample's
/// // (f32 rounding of a unit direction and a division: ≤ 10⁻⁶).
/// assert!((s.weight - Vec3::splat(0.8)).length() < 1e-6);
/// assert!((white.pdf(wo, s.wi) - s.pdf).abs() < 1e-6);
/// assert!((white.eval(wo, s.wi) * s.wi.z / s.pdf - s.weight).length() < 1e-5);
/// ```
pub trait Bsdf {
    /// `f(wo, wi)` (radiance transport), without the cosine; 0 for delta lobes.
    fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3;
    /// The solid-angle density of [`Bsdf::sample`] returning `wi` from a non-delta lobe;
    /// 0 for directions only delta lobes reach.
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32;
    /// A direction `wi` for `wo`, from two uniforms for the direction and one for the
    /// choice of lobe (radiance transport). `None` when the sample carries nothing
    /// (a reflection that went below the surface, `wo` exactly in the tangent plane; for
    /// the crate's BSDFs also a NaN argument: see the [module](self) docs).
    fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample>;
    /// The index of refraction below the surface (`z < 0`) over the index above it: 1
    /// for a BSDF that does not refract (the default).
    fn eta(&self) -> f32 {
        1.0
    }
    /// Whether every lobe is a delta (a mirror, smooth glass): `eval` and `pdf` are then 0
    /// everywhere and light sampling cannot help, so a renderer skips it. `false` by
    /// default.
    fn is_delta(&self) -> bool {
        false
    }
    /// `f` for importance transport: [`Bsdf::eval`] times [`importance_factor`].
    fn eval_importance(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        self.eval(wo, wi) * importance_factor(self.eta(), wo, wi)
    }
    /// [`Bsdf::sample`] for importance transport: the same direction and density, the
    /// weight times [`importance_factor`].
    fn sample_importance(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        let mut s = self.sample(wo, u, u_lobe)?;
        s.weight *= importance_factor(self.eta(), wo, s.wi);
        Some(s)
    }
}

/// `(η_i / η_o)²` for a transmission from `wo`'s side to `wi`'s, 1 for a reflection:
/// what turns a BTDF for radiance into one for importance (see the [module](self) docs).
/// `eta` is the index below the surface over the index above.
#[inline]
#[must_use]
pub fn importance_factor(eta: f32, wo: Vec3, wi: Vec3) -> f32 {
    if wo.z * wi.z >= 0.0 {
        1.0
    } else if wo.z > 0.0 {
        eta * eta
    } else {
        1.0 / (eta * eta)
    }
}

/// `w` mirrored into the upper hemisphere, and the sign that does it (+1 or −1).
#[inline]
fn upper(w: Vec3) -> (Vec3, f32) {
    if w.z < 0.0 { (-w, -1.0) } else { (w, 1.0) }
}

/// The arguments of [`Bsdf::sample`] as every BSDF here takes them (module docs): `None`
/// for a `wo` that is not finite or lies in the tangent plane and for a NaN in `u` or
/// `u_lobe`; otherwise `u` clamped into [0, 1]² and `u_lobe` into [0, 1].
#[inline]
fn sample_arguments(wo: Vec3, u: Vec2, u_lobe: f32) -> Option<(Vec2, f32)> {
    if !wo.is_finite() || wo.z == 0.0 || u.is_nan() || u_lobe.is_nan() {
        return None;
    }
    Some((u.clamp(Vec2::ZERO, Vec2::ONE), u_lobe.clamp(0.0, 1.0)))
}

/// Both directions finite: [`Bsdf::eval`] and [`Bsdf::pdf`] are 0 otherwise (module docs).
#[inline]
fn finite(wo: Vec3, wi: Vec3) -> bool {
    wo.is_finite() && wi.is_finite()
}

/// The smallest GGX roughness α a [`RoughConductor`] or [`RoughDielectric`] accepts:
/// 10⁻⁴. `D(h)` peaks at `1/(π αx αy)` and the BRDF adds `1/(4 cos θo cos θi)`: at
/// α = 10⁻²⁰ the peak alone overflows f32, at 10⁻¹⁰ the BRDF does a grazing `wo`
/// (cos θo = 10⁻²⁰), while at 10⁻⁴ the peak is 3·10⁷ and the density at most
/// `1/(2π α³)` = 2·10¹¹. A lobe 10⁻⁴ rad wide (0.006°) is a mirror to any image: a
/// smoother surface is a delta lobe, [`Conductor`] or [`Dielectric`] (pbrt-v4 makes the
/// same switch at 10⁻³, for sampling's sake).
pub const ALPHA_MIN: f32 = 1e-4;

/// The largest GGX roughness α accepted: 10⁴, far rougher than any measured surface
/// (α = 1 is already a matte one) and far from where `α²` overflows f32 in Smith's Λ
/// (α ≈ 1.8·10¹⁹).
pub const ALPHA_MAX: f32 = 1e4;

/// The smallest relative index `eta = n_inside / n_outside` of a [`Dielectric`] or
/// [`RoughDielectric`]: 10⁻². Real interfaces lie within [1/4, 4] (germanium in the
/// infrared over air is about 4); outside [10⁻², 10²] only f32 suffers: at 10²⁰ the
/// `η²` of Snell's law overflows and gives `∞ · 0` = NaN at normal incidence.
pub const ETA_MIN: f32 = 1e-2;

/// The largest relative index of a dielectric: 10² (see [`ETA_MIN`]).
pub const ETA_MAX: f32 = 1e2;

/// Why a BSDF could not be built: which parameter of which BSDF, and its value (the
/// rules are in the [module](self) docs). Returned by every `try_*` constructor; the
/// panicking constructors panic with its `Display`.
///
/// ```
/// use pathmath::bsdf::{BsdfError, RoughConductor};
/// use pathmath::glam::Vec3;
/// // A roughness read from a scene file: 0 is a smooth metal, which is a delta lobe.
/// let e = RoughConductor::try_new(0.0, Vec3::splat(0.2), Vec3::splat(3.0)).unwrap_err();
/// assert!(matches!(e, BsdfError::Roughness { alpha_x: 0.0, .. }));
/// assert!(e.to_string().contains("alpha = 0") && e.to_string().contains("Conductor"), "{e}");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum BsdfError {
    /// A reflectance (a [`Lambertian`]'s or a [`Mirror`]'s) with a channel that is
    /// negative or not finite.
    Reflectance {
        /// The BSDF being built.
        bsdf: &'static str,
        /// The reflectance given.
        value: Vec3,
    },
    /// A [`Scaled`] BSDF's scale with a channel outside [0, 1] (or NaN).
    Scale(Vec3),
    /// A GGX roughness outside [[`ALPHA_MIN`], [`ALPHA_MAX`]] or NaN (0, a smooth
    /// surface, among them).
    Roughness {
        /// The BSDF being built.
        bsdf: &'static str,
        /// The roughness along the frame's x.
        alpha_x: f32,
        /// The roughness along the frame's y.
        alpha_y: f32,
    },
    /// A dielectric's `eta = n_inside / n_outside` outside [[`ETA_MIN`], [`ETA_MAX`]] or
    /// NaN, or 1 for a [`RoughDielectric`] (an index-matched interface transmits
    /// straight through: a delta lobe).
    Eta {
        /// The BSDF being built.
        bsdf: &'static str,
        /// The index given.
        eta: f32,
    },
    /// A conductor's complex index `eta + i k` with a channel of `eta` not > 0 or of `k`
    /// not ≥ 0, or one not finite.
    ComplexIndex {
        /// The BSDF being built.
        bsdf: &'static str,
        /// The real part given.
        eta: Vec3,
        /// The extinction coefficient given.
        k: Vec3,
    },
}

impl fmt::Display for BsdfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            BsdfError::Reflectance { bsdf, value } => write!(
                f,
                "{bsdf}: the reflectance must be finite and >= 0 in every channel, got {value}"
            ),
            BsdfError::Scale(v) => write!(
                f,
                "Scaled: the scale must be in [0, 1] in every channel, got {v}"
            ),
            BsdfError::Roughness {
                bsdf,
                alpha_x,
                alpha_y,
            } => {
                write!(
                    f,
                    "{bsdf}: the roughness must be finite and in [{ALPHA_MIN}, {ALPHA_MAX}], got "
                )?;
                if alpha_x == alpha_y || (alpha_x.is_nan() && alpha_y.is_nan()) {
                    write!(f, "alpha = {alpha_x}")?;
                } else {
                    write!(f, "alpha_x = {alpha_x}, alpha_y = {alpha_y}")?;
                }
                if alpha_x.min(alpha_y) >= 0.0 && alpha_x.min(alpha_y) < ALPHA_MIN {
                    let smooth = if bsdf == "RoughDielectric" {
                        "bsdf::Dielectric"
                    } else {
                        "bsdf::Conductor"
                    };
                    write!(f, " (a smoother surface is a delta lobe: {smooth})")?;
                }
                Ok(())
            }
            BsdfError::Eta { bsdf, eta: 1.0 } => write!(
                f,
                "{bsdf}: eta = 1 is an index-matched interface, which transmits straight \
                 through: a delta lobe, bsdf::Dielectric"
            ),
            BsdfError::Eta { bsdf, eta } => write!(
                f,
                "{bsdf}: eta (the index inside over the index outside) must be finite and in \
                 [{ETA_MIN}, {ETA_MAX}], got {eta}"
            ),
            BsdfError::ComplexIndex { bsdf, eta, k } => write!(
                f,
                "{bsdf}: the complex index needs eta > 0 and k >= 0 in every channel, finite, \
                 got eta = {eta}, k = {k}"
            ),
        }
    }
}

impl core::error::Error for BsdfError {}

/// `Ok` for a reflectance finite and ≥ 0 in every channel.
fn check_reflectance(bsdf: &'static str, value: Vec3) -> Result<Vec3, BsdfError> {
    if value.is_finite() && value.min_element() >= 0.0 {
        Ok(value)
    } else {
        Err(BsdfError::Reflectance { bsdf, value })
    }
}

/// `Ok` for a GGX roughness in [`ALPHA_MIN`, `ALPHA_MAX`] along both axes.
fn check_roughness(bsdf: &'static str, alpha_x: f32, alpha_y: f32) -> Result<(), BsdfError> {
    let ok = |a: f32| (ALPHA_MIN..=ALPHA_MAX).contains(&a);
    if ok(alpha_x) && ok(alpha_y) {
        Ok(())
    } else {
        Err(BsdfError::Roughness {
            bsdf,
            alpha_x,
            alpha_y,
        })
    }
}

/// `Ok` for a dielectric's relative index in [`ETA_MIN`, `ETA_MAX`].
fn check_eta(bsdf: &'static str, eta: f32) -> Result<f32, BsdfError> {
    if (ETA_MIN..=ETA_MAX).contains(&eta) {
        Ok(eta)
    } else {
        Err(BsdfError::Eta { bsdf, eta })
    }
}

/// `Ok` for a conductor's complex index: `eta > 0` and `k ≥ 0`, finite, per channel.
fn check_complex_index(bsdf: &'static str, eta: Vec3, k: Vec3) -> Result<(), BsdfError> {
    if eta.is_finite() && k.is_finite() && eta.min_element() > 0.0 && k.min_element() >= 0.0 {
        Ok(())
    } else {
        Err(BsdfError::ComplexIndex { bsdf, eta, k })
    }
}

mod adapters;
mod lambertian;
mod rough;
mod smooth;

pub use adapters::{Scaled, YUp};
pub use lambertian::Lambertian;
pub use rough::{RoughConductor, RoughDielectric};
pub use smooth::{Conductor, Dielectric, FresnelModel, Mirror};

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    #[test]
    fn importance_factor_is_the_index_ratio_squared_across() {
        let (up, down) = (Vec3::new(0.0, 0.6, 0.8), Vec3::new(0.0, 0.6, -0.8));
        assert_eq!(importance_factor(1.5, up, up), 1.0);
        assert_eq!(importance_factor(1.5, up, down), 2.25);
        assert_eq!(importance_factor(1.5, down, up), 1.0 / 2.25);
        let g = Dielectric::new(1.5);
        let s = g.sample_importance(up, Vec2::ZERO, 0.999).unwrap();
        assert!(
            s.wi.z < 0.0 && (s.weight - Vec3::ONE).abs().max_element() < 1e-6,
            "importance through glass carries 1: {}",
            s.weight
        );
    }
}
