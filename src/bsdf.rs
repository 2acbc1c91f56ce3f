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
//! [`Frame::to_local`]: crate::frame::Frame::to_local
//! [`testing::verify_bsdf`]: crate::testing::verify_bsdf

use std::f32::consts::FRAC_1_PI;

use glam::{Vec2, Vec3};

use crate::sampling::{TrowbridgeReitz, cosine_hemisphere};
use crate::vector::{
    fresnel_conductor_rgb, fresnel_dielectric, fresnel_f0, fresnel_schlick, refract,
};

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
    /// (a reflection that went below the surface, `wo` exactly in the tangent plane).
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

/// The Lambertian (perfectly diffuse) reflector: `f = ρ/π` on `wo`'s side, sampled by
/// the cosine-weighted hemisphere.
///
/// # Derivation
///
/// Radiance reflected equally in every direction is `L_o = f E` for irradiance
/// `E = ∫ L_i cos θi dωi`; the albedo `∫ f cos θi dωi = f π` is the fraction of the
/// incident power reflected, so `f = ρ/π` for a reflectance ρ ≤ 1. Cosine sampling
/// (`pdf = cos θi/π`, [`cosine_hemisphere`]) makes the weight `f cos θi / pdf = ρ`
/// exactly: every sample carries the same energy. Reciprocal trivially (`f` is constant).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lambertian {
    reflectance: Vec3,
}

impl Lambertian {
    /// A Lambertian reflector with reflectance ρ per channel.
    ///
    /// # Panics
    ///
    /// If a channel is negative or not finite. (ρ > 1 is accepted — it makes energy — and
    /// [`testing::verify_bsdf`](crate::testing::verify_bsdf) rejects it.)
    #[must_use]
    pub fn new(reflectance: Vec3) -> Lambertian {
        assert!(
            reflectance.is_finite() && reflectance.min_element() >= 0.0,
            "Lambertian: reflectance must be finite and >= 0, got {reflectance}"
        );
        Lambertian { reflectance }
    }

    /// ρ.
    #[must_use]
    pub fn reflectance(&self) -> Vec3 {
        self.reflectance
    }
}

impl Bsdf for Lambertian {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if wo.z * wi.z > 0.0 {
            self.reflectance * FRAC_1_PI
        } else {
            Vec3::ZERO
        }
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z * wi.z > 0.0 {
            wi.z.abs() * FRAC_1_PI
        } else {
            0.0
        }
    }
    fn sample(&self, wo: Vec3, u: Vec2, _u_lobe: f32) -> Option<BsdfSample> {
        let (_, sign) = upper(wo);
        let w = cosine_hemisphere(u);
        // The disk's rim lifts to z = 0: a direction in the tangent plane carries nothing.
        (wo.z != 0.0 && w.z > 0.0).then(|| BsdfSample {
            wi: w * Vec3::new(1.0, 1.0, sign),
            weight: self.reflectance,
            pdf: w.z * FRAC_1_PI,
            delta: false,
        })
    }
}

/// A perfect mirror: a delta lobe in the mirror direction `(−wo.x, −wo.y, wo.z)` with
/// reflectance ρ per channel (the weight).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mirror {
    reflectance: Vec3,
}

impl Mirror {
    /// A mirror with reflectance ρ.
    ///
    /// # Panics
    ///
    /// If a channel is negative or not finite.
    #[must_use]
    pub fn new(reflectance: Vec3) -> Mirror {
        assert!(
            reflectance.is_finite() && reflectance.min_element() >= 0.0,
            "Mirror: reflectance must be finite and >= 0, got {reflectance}"
        );
        Mirror { reflectance }
    }

    /// ρ.
    #[must_use]
    pub fn reflectance(&self) -> Vec3 {
        self.reflectance
    }
}

impl Bsdf for Mirror {
    fn is_delta(&self) -> bool {
        true
    }
    fn eval(&self, _wo: Vec3, _wi: Vec3) -> Vec3 {
        Vec3::ZERO
    }
    fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
        0.0
    }
    fn sample(&self, wo: Vec3, _u: Vec2, _u_lobe: f32) -> Option<BsdfSample> {
        (wo.z != 0.0).then(|| BsdfSample {
            wi: Vec3::new(-wo.x, -wo.y, wo.z),
            weight: self.reflectance,
            pdf: 1.0,
            delta: true,
        })
    }
}

/// Which reflectance a dielectric uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FresnelModel {
    /// The exact unpolarised reflectance ([`fresnel_dielectric`]).
    Exact,
    /// Schlick's approximation `F0 + (1 − F0)(1 − c)⁵` with `c` the cosine on the side of
    /// the **smaller** index (the air side: `cos θi` entering glass, `cos θt` leaving it),
    /// as smallpt computes it; total internal reflection reflects all. With the
    /// air-side cosine it is reciprocal like the exact one; with the incident cosine inside
    /// glass it is not (`vector::fresnel_schlick` documents the error).
    Schlick,
}

/// A smooth dielectric interface (glass, water): Fresnel reflection and refraction by
/// Snell's law, each a delta lobe, chosen with probability `R` and `1 − R`.
///
/// `eta` is the index **inside** (below the surface, `z < 0`) over the index outside.
///
/// # Derivation
///
/// The reflected lobe carries `R`, the transmitted `T = 1 − R` of the power. Choosing
/// reflection with probability `R` makes the reflection's weight `R / R = 1`; the
/// transmission's radiance weight is `T / T · (η_o/η_i)² = (η_o/η_i)²`, the η² of the
/// [module](self) docs, and its importance weight is 1. Reciprocity holds because the
/// exact Fresnel transmittance is the same from both sides of a refraction pair
/// (`T(θ) = T(θ')` with `η_o sin θ = η_i sin θ'`).
///
/// ```
/// use pathmath::bsdf::{Bsdf, Dielectric};
/// use pathmath::glam::{Vec2, Vec3};
///
/// let glass = Dielectric::new(1.5);
/// let (r, refracted, _) = glass.reflectance(Vec3::Z); // normal incidence from outside
/// assert!((r - 0.04).abs() < 1e-6 && refracted.is_some());
/// // Both lobes are deltas; u_lobe chooses between them with the reflectance's probability.
/// let a = glass.sample(Vec3::Z, Vec2::ZERO, 0.01).unwrap();
/// let b = glass.sample(Vec3::Z, Vec2::ZERO, 0.5).unwrap();
/// assert!(a.delta && b.delta && a.wi.z * b.wi.z < 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dielectric {
    eta: f32,
    fresnel: FresnelModel,
}

impl Dielectric {
    /// A smooth interface with `eta = n_inside / n_outside` and the exact Fresnel
    /// reflectance.
    ///
    /// # Panics
    ///
    /// If `eta` is not finite and > 0.
    #[must_use]
    pub fn new(eta: f32) -> Dielectric {
        assert!(
            eta.is_finite() && eta > 0.0,
            "Dielectric: eta must be finite and > 0, got {eta}"
        );
        Dielectric {
            eta,
            fresnel: FresnelModel::Exact,
        }
    }

    /// The same interface with Schlick's reflectance on the air-side cosine
    /// ([`FresnelModel::Schlick`]).
    #[must_use]
    pub fn schlick(eta: f32) -> Dielectric {
        Dielectric {
            fresnel: FresnelModel::Schlick,
            ..Dielectric::new(eta)
        }
    }

    /// The reflectance model.
    #[must_use]
    pub fn fresnel_model(&self) -> FresnelModel {
        self.fresnel
    }

    /// The reflectance for `wo` and the refracted direction (`None` under total internal
    /// reflection, where the reflectance is 1), and `(η_o/η_i)²` of that refraction.
    #[must_use]
    pub fn reflectance(&self, wo: Vec3) -> (f32, Option<Vec3>, f32) {
        let (up, sign) = upper(wo);
        // η_i / η_o: the index on the side light refracts into over wo's.
        let etap = if sign > 0.0 { self.eta } else { 1.0 / self.eta };
        // vector::refract: the incident direction towards the surface, the normal against it.
        let Some(t) = refract(-up, Vec3::Z, 1.0 / etap) else {
            return (1.0, None, 1.0);
        };
        let r = match self.fresnel {
            FresnelModel::Exact => fresnel_dielectric(up.z, 1.0 / etap),
            FresnelModel::Schlick => {
                fresnel_schlick(if etap >= 1.0 { up.z } else { -t.z }, fresnel_f0(self.eta))
            }
        };
        (r, Some(t * sign), 1.0 / (etap * etap))
    }

    /// Reflection with probability `r`, else the refraction `t` with the radiance weight
    /// `radiance` (what [`Dielectric::reflectance`] returns); `None` for `wo` in the
    /// tangent plane.
    pub(crate) fn choose(
        wo: Vec3,
        u_lobe: f32,
        (r, t, radiance): (f32, Option<Vec3>, f32),
    ) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        Some(match t {
            Some(wt) if u_lobe >= r => BsdfSample {
                wi: wt,
                weight: Vec3::splat(radiance),
                pdf: 1.0 - r,
                delta: true,
            },
            _ => BsdfSample {
                wi: Vec3::new(-wo.x, -wo.y, wo.z),
                weight: Vec3::ONE,
                pdf: r,
                delta: true,
            },
        })
    }
}

impl Bsdf for Dielectric {
    fn is_delta(&self) -> bool {
        true
    }
    fn eval(&self, _wo: Vec3, _wi: Vec3) -> Vec3 {
        Vec3::ZERO
    }
    fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
        0.0
    }
    fn sample(&self, wo: Vec3, _u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        Dielectric::choose(wo, u_lobe, self.reflectance(wo))
    }
    fn eta(&self) -> f32 {
        self.eta
    }
}

/// A rough conductor: the Cook–Torrance microfacet BRDF with the GGX (Trowbridge–Reitz)
/// distribution, Smith's height-correlated masking-shadowing, and the Fresnel
/// reflectance of a metal of complex index `eta + i k` per channel; sampled by visible
/// normals.
///
/// # Derivation
///
/// A microsurface of perfect mirrors with normals distributed by `D(h)`. Light from `wi`
/// reaches `wo` only by the facets with `h = (wo + wi)/|wo + wi|`. Counting the power
/// those facets reflect (Walter et al. 2007, eq. 20):
///
/// ```text
/// f(wo, wi) = F(wo·h) G2(wo, wi) D(h) / (4 cos θo cos θi)
/// ```
///
/// where `1/(4 cos θo cos θi)` comes from the half-vector Jacobian `dωh/dωi =
/// 1/(4 |wi·h|)` and the projections of the facet and macro areas. **G2** is Smith's
/// *height-correlated* form `1/(1 + Λ(wo) + Λ(wi))` (Heitz 2014, eq. 99): a facet high
/// on the surface is both less masked and less shadowed, and the separable product
/// `G1(wo) G1(wi)` ignores that and darkens rough surfaces too much (by up to ~20 % at
/// α = 1 near grazing). It is symmetric in `wo, wi`, so `f` is reciprocal.
///
/// Sampling `h` from the visible normals `D_wo(h) = G1(wo) max(0, wo·h) D(h) / cos θo`
/// ([`TrowbridgeReitz::sample_visible_normal`]) and reflecting gives the density
/// `D_wo(h) / (4 wo·h)`, and the weight
///
/// ```text
/// f cos θi / pdf = F(wo·h) G2(wo, wi) / G1(wo)  ≤ F,
/// ```
///
/// bounded by 1 for every sample: no fireflies from the sampling itself. A reflection
/// that lands below the surface is refused (`None`): its density is excluded from
/// [`Bsdf::pdf`], which is the density of the samples returned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughConductor {
    distribution: TrowbridgeReitz,
    eta: Vec3,
    k: Vec3,
}

impl RoughConductor {
    /// An isotropic rough conductor of GGX roughness `alpha` and complex index
    /// `eta + i k` per channel (relative to the outside medium).
    ///
    /// # Panics
    ///
    /// If `alpha` is not finite and > 0 (a smooth metal is a [`Mirror`] with the Fresnel
    /// reflectance), or `eta` is not > 0 or `k` not ≥ 0 and finite.
    #[must_use]
    pub fn new(alpha: f32, eta: Vec3, k: Vec3) -> RoughConductor {
        RoughConductor::anisotropic(alpha, alpha, eta, k)
    }

    /// The anisotropic form: roughness `alpha_x` along the shading frame's x (its
    /// tangent), `alpha_y` along y.
    ///
    /// # Panics
    ///
    /// As [`RoughConductor::new`].
    #[must_use]
    pub fn anisotropic(alpha_x: f32, alpha_y: f32, eta: Vec3, k: Vec3) -> RoughConductor {
        assert!(
            eta.is_finite() && k.is_finite() && eta.min_element() > 0.0 && k.min_element() >= 0.0,
            "RoughConductor: needs eta > 0 and k >= 0 finite, got {eta}, {k}"
        );
        RoughConductor {
            distribution: TrowbridgeReitz::anisotropic(alpha_x, alpha_y),
            eta,
            k,
        }
    }

    /// The microfacet distribution.
    #[must_use]
    pub fn distribution(&self) -> TrowbridgeReitz {
        self.distribution
    }

    pub(crate) fn fresnel(&self, cos: f32) -> Vec3 {
        fresnel_conductor_rgb(cos, self.eta, self.k)
    }
}

impl Bsdf for RoughConductor {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if wo.z * wi.z <= 0.0 {
            return Vec3::ZERO;
        }
        let (wo, s) = upper(wo);
        let wi = wi * s;
        let Some(h) = (wo + wi).try_normalize() else {
            return Vec3::ZERO;
        };
        let d = &self.distribution;
        self.fresnel(wo.dot(h)) * (d.d(h) * d.g2(wo, wi) / (4.0 * wo.z * wi.z))
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z * wi.z <= 0.0 {
            return 0.0;
        }
        let s = upper(wo).1;
        self.distribution.reflection_pdf(wo * s, wi * s)
    }
    fn sample(&self, wo: Vec3, u: Vec2, _u_lobe: f32) -> Option<BsdfSample> {
        let (up, s) = upper(wo);
        if up.z == 0.0 {
            return None;
        }
        let d = &self.distribution;
        let h = d.sample_visible_normal(up, u);
        let wi = (2.0 * up.dot(h) * h - up).normalize();
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = d.reflection_pdf(up, wi);
        // F G2 / G1, with F at the facet that reflected (wo·h of the recomputed half
        // vector, which is the sampled one to rounding).
        let hh = (up + wi).normalize();
        (pdf > 0.0).then(|| BsdfSample {
            wi: wi * s,
            weight: self.fresnel(up.dot(hh)) * (d.g2(up, wi) / d.g1(up)),
            pdf,
            delta: false,
        })
    }
}

/// A rough dielectric interface (frosted glass): microfacet reflection and refraction
/// (Walter et al. 2007) with the GGX distribution, Smith's height-correlated
/// masking-shadowing and the exact Fresnel reflectance at each facet. `eta` is the index
/// inside (below, `z < 0`) over the index outside.
///
/// # Derivation
///
/// A facet of normal `h` reflects `F(wo·h)` and refracts `1 − F` of what it receives.
/// For refraction the facet normal is the **generalised half vector**
/// `h ∝ −(η_o wo + η_i wi)` (Snell's law in vector form: the tangential parts of `η_o wo`
/// and `η_i wi` cancel), turned to +z. Its Jacobian (Walter et al. 2007, eq. 17):
///
/// ```text
/// dωh/dωi = η_i² |wi·h| / (η_o wo·h + η_i wi·h)²  =  |wi·h| / (wi·h + wo·h/η)²,   η = η_i/η_o,
/// ```
///
/// which replaces the reflection's `1/(4|wo·h|)`. The BTDF for radiance is
///
/// ```text
/// f_t(wo, wi) = (1 − F) D(h) G2(wo, wi) |wi·h| |wo·h| / (|cos θi cos θo| (wi·h + wo·h/η)²) / η²
/// ```
///
/// (the last `1/η²` is the radiance factor; see the [module](self) docs), and the BRDF is
/// [`RoughConductor`]'s with the dielectric `F`. Sampling: a visible normal `h` from
/// `wo`'s side, reflection with probability `F`, refraction with `1 − F` (all of it under
/// total internal reflection at that facet goes to reflection). The densities are
/// `F D_wo(h)/(4|wo·h|)` and `(1 − F) D_wo(h) dωh/dωi`, and the weights `G2/G1(wo)` and
/// `G2/(G1(wo) η²)`: bounded, with the η² of radiance the only factor above 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughDielectric {
    distribution: TrowbridgeReitz,
    eta: f32,
}

impl RoughDielectric {
    /// An isotropic rough interface of GGX roughness `alpha` and `eta = n_inside / n_outside`.
    ///
    /// # Panics
    ///
    /// If `alpha` is not finite and > 0, or `eta` is not finite, > 0 and ≠ 1 (an index-
    /// matched interface transmits straight through: a delta lobe, which is [`Dielectric`]).
    #[must_use]
    pub fn new(alpha: f32, eta: f32) -> RoughDielectric {
        RoughDielectric::anisotropic(alpha, alpha, eta)
    }

    /// The anisotropic form (roughness along the frame's x and y).
    ///
    /// # Panics
    ///
    /// As [`RoughDielectric::new`].
    #[must_use]
    pub fn anisotropic(alpha_x: f32, alpha_y: f32, eta: f32) -> RoughDielectric {
        assert!(
            eta.is_finite() && eta > 0.0 && eta != 1.0,
            "RoughDielectric: eta must be finite, > 0 and != 1 (use Dielectric for eta = 1), got {eta}"
        );
        RoughDielectric {
            distribution: TrowbridgeReitz::anisotropic(alpha_x, alpha_y),
            eta,
        }
    }

    /// The facet normal (turned to +z) that scatters `wo` into `wi`, `η_i/η_o`, and
    /// whether it is a reflection; `None` where no facet does (a back-facing facet, a
    /// direction in the tangent plane).
    fn facet(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, f32, bool)> {
        if wo.z == 0.0 || wi.z == 0.0 {
            return None;
        }
        let reflect = wo.z * wi.z > 0.0;
        let etap = if reflect {
            1.0
        } else if wo.z > 0.0 {
            self.eta
        } else {
            1.0 / self.eta
        };
        let h = (wo + etap * wi).try_normalize()?;
        let h = if h.z < 0.0 { -h } else { h };
        // The facet must face both directions from their own sides.
        (h.dot(wi) * wi.z > 0.0 && h.dot(wo) * wo.z > 0.0).then_some((h, etap, reflect))
    }

    /// The facet's Fresnel reflectance for `wo` (1 under total internal reflection).
    fn fresnel(&self, wo: Vec3, h: Vec3) -> f32 {
        // fresnel_dielectric takes n_incident / n_transmitted and flips it for cos < 0.
        fresnel_dielectric(wo.dot(h), 1.0 / self.eta)
    }

    /// The facet's Fresnel reflectance for a refraction pair `wo`, `wi` (`etap` = η_i/η_o),
    /// computed from the side of the smaller index. The exact reflectance is the same
    /// from both sides of a Snell pair, but from the denser side near the critical angle
    /// `1 − sin²θt` cancels in f32: with the reflectance computed from `wo` on either
    /// side, `f(wo, wi)` and `f(wi, wo)` disagreed by 1.9× at a facet 0.03° from grazing
    /// on the air side (a pair `verify_bsdf` found). From the rarer side nothing cancels.
    fn fresnel_pair(&self, wo: Vec3, wi: Vec3, h: Vec3, etap: f32) -> f32 {
        if etap >= 1.0 {
            fresnel_dielectric(wo.dot(h).abs(), 1.0 / etap)
        } else {
            fresnel_dielectric(wi.dot(h).abs(), etap)
        }
    }

    /// `D_wo(h)`, the visible-normal density from `wo`'s side.
    fn visible(&self, wo: Vec3, h: Vec3) -> f32 {
        self.distribution.visible_normal_pdf(upper(wo).0, h)
    }
}

impl Bsdf for RoughDielectric {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        let Some((h, etap, reflect)) = self.facet(wo, wi) else {
            return Vec3::ZERO;
        };
        let d = &self.distribution;
        let f = if reflect {
            self.fresnel(wo, h)
        } else {
            self.fresnel_pair(wo, wi, h, etap)
        };
        let dg = d.d(h) * d.g2(wo, wi);
        Vec3::splat(if reflect {
            f * dg / (4.0 * (wo.z * wi.z).abs())
        } else {
            let denom = (wi.dot(h) + wo.dot(h) / etap).powi(2) * (wi.z * wo.z).abs();
            (1.0 - f) * dg * (wi.dot(h) * wo.dot(h)).abs() / denom / (etap * etap)
        })
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let Some((h, etap, reflect)) = self.facet(wo, wi) else {
            return 0.0;
        };
        let f = if reflect {
            self.fresnel(wo, h)
        } else {
            self.fresnel_pair(wo, wi, h, etap)
        };
        if reflect {
            f * self.visible(wo, h) / (4.0 * wo.dot(h).abs())
        } else {
            (1.0 - f) * self.visible(wo, h) * wi.dot(h).abs()
                / (wi.dot(h) + wo.dot(h) / etap).powi(2)
        }
    }
    fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        let (up, s) = upper(wo);
        if up.z == 0.0 {
            return None;
        }
        let d = &self.distribution;
        let h = d.sample_visible_normal(up, u);
        let f = self.fresnel(wo, h);
        let wi = if u_lobe < f {
            (2.0 * wo.dot(h) * h - wo).normalize()
        } else {
            // Refraction through the facet: the normal on wo's side, n_o / n_i.
            let etap = if s > 0.0 { self.eta } else { 1.0 / self.eta };
            refract(-wo, h * s, 1.0 / etap)?.normalize()
        };
        // Density and weight from the direction itself, so that they are exactly what
        // eval and pdf give (the refused cases: below the surface, a back-facing facet).
        let pdf = self.pdf(wo, wi);
        let (_, etap, reflect) = self.facet(wo, wi)?;
        if !(pdf > 0.0) || reflect != (u_lobe < f) {
            return None;
        }
        let g = d.g2(wo, wi) / d.g1(wo);
        Some(BsdfSample {
            wi,
            weight: Vec3::splat(if reflect { g } else { g / (etap * etap) }),
            pdf,
            delta: false,
        })
    }
    fn eta(&self) -> f32 {
        self.eta
    }
}

/// A BSDF written for a **y-up** shading frame (the normal along +y, as in many
/// real-time codebases), adapted to this crate's z-up frame, so that
/// [`testing::verify_bsdf`](crate::testing::verify_bsdf) and a z-up renderer can use it
/// as it is. Directions are turned by the proper rotation `(x, y, z) ↦ (x, z, −y)` on the
/// way in and back on the way out; densities and values are unchanged by a rotation.
///
/// ```
/// use pathmath::bsdf::{Bsdf, BsdfSample, Lambertian, YUp};
/// use pathmath::glam::{Vec2, Vec3};
/// /// A user's Lambertian with its normal along +y.
/// struct Diffuse;
/// impl Bsdf for Diffuse {
///     fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 { if wo.y * wi.y > 0.0 { Vec3::splat(0.5 / std::f32::consts::PI) } else { Vec3::ZERO } }
///     fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 { if wo.y * wi.y > 0.0 { wi.y.abs() / std::f32::consts::PI } else { 0.0 } }
///     fn sample(&self, wo: Vec3, u: Vec2, _: f32) -> Option<BsdfSample> {
///         let w = pathmath::sampling::cosine_hemisphere(u);
///         let wi = Vec3::new(w.x, w.z * wo.y.signum(), -w.y);
///         (wo.y != 0.0 && w.z > 0.0).then(|| BsdfSample { wi, weight: Vec3::splat(0.5), pdf: w.z / std::f32::consts::PI, delta: false })
///     }
/// }
/// let z_up = YUp(Diffuse);
/// let (wo, wi) = (Vec3::new(0.6, 0.0, 0.8), Vec3::new(0.0, 0.6, 0.8));
/// assert_eq!(z_up.eval(wo, wi), Lambertian::new(Vec3::splat(0.5)).eval(wo, wi));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YUp<B>(pub B);

/// z-up to y-up: `(x, y, z) ↦ (x, z, −y)`.
#[inline]
fn to_y_up(w: Vec3) -> Vec3 {
    Vec3::new(w.x, w.z, -w.y)
}

/// y-up to z-up, the inverse rotation: `(x, y, z) ↦ (x, −z, y)`.
#[inline]
fn from_y_up(w: Vec3) -> Vec3 {
    Vec3::new(w.x, -w.z, w.y)
}

impl<B: Bsdf> Bsdf for YUp<B> {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        self.0.eval(to_y_up(wo), to_y_up(wi))
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        self.0.pdf(to_y_up(wo), to_y_up(wi))
    }
    fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        self.0.sample(to_y_up(wo), u, u_lobe).map(|s| BsdfSample {
            wi: from_y_up(s.wi),
            ..s
        })
    }
    fn eta(&self) -> f32 {
        self.0.eta()
    }
    fn is_delta(&self) -> bool {
        self.0.is_delta()
    }
    fn eval_importance(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        self.0.eval_importance(to_y_up(wo), to_y_up(wi))
    }
    fn sample_importance(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        self.0
            .sample_importance(to_y_up(wo), u, u_lobe)
            .map(|s| BsdfSample {
                wi: from_y_up(s.wi),
                ..s
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rough dielectric's sample weight is its eval · |cos| / pdf (the closed form
    /// `G2/(G1 η²)` against the three functions), on both sides: 10⁻⁴ relative covers the
    /// f32 evaluation (a few dozen roundings of 6·10⁻⁸, and the facet's F from the
    /// sampled and the recomputed normal, which differ by rounding: |dF/dθ| ≤ 2 away from
    /// grazing facets); forgetting the η² is a factor 2.25 off.
    #[test]
    fn rough_dielectric_weights_are_eval_cos_over_pdf() {
        let b = RoughDielectric::new(0.3, 1.5);
        let mut checked = [0usize; 2];
        for wo in [
            Vec3::new(0.6, 0.0, 0.8),
            Vec3::new(0.3, -0.2, -0.93).normalize(),
        ] {
            for k in 0..400 {
                let u = Vec2::new((k as f32 + 0.5) / 400.0, (k as f32 * 0.618_034).fract());
                let Some(s) = b.sample(wo, u, (k as f32 * 0.414_213).fract()) else {
                    continue;
                };
                let direct = b.eval(wo, s.wi) * s.wi.z.abs() / b.pdf(wo, s.wi);
                assert!(
                    direct.is_finite()
                        && (direct - s.weight).abs().max_element() <= 1e-4 * s.weight.max_element(),
                    "{wo} -> {}: {direct} vs {}",
                    s.wi,
                    s.weight
                );
                checked[(wo.z * s.wi.z < 0.0) as usize] += 1;
            }
        }
        assert!(
            checked[0] > 20 && checked[1] > 100,
            "both lobes sampled: {checked:?}"
        );
    }

    /// The adapter's two rotations are inverse to each other and keep the normal's
    /// meaning: y-up's +y is z-up's +z. A rotation that swapped two axes (an improper
    /// one) would fail the handedness check.
    #[test]
    fn y_up_turns_the_normal_and_back() {
        assert_eq!(to_y_up(Vec3::Z), Vec3::Y);
        for w in [Vec3::new(0.3, -0.5, 0.81), Vec3::X, Vec3::NEG_Z] {
            assert_eq!(from_y_up(to_y_up(w)), w);
        }
        assert_eq!(
            to_y_up(Vec3::X).cross(to_y_up(Vec3::Y)),
            to_y_up(Vec3::Z),
            "right-handed"
        );
    }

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

/// A BSDF with every lobe scaled by a constant colour `scale` ∈ [0, 1]³: Mitsuba 3's
/// `specular_reflectance` / `specular_transmittance` factors, both at once (smallpt's
/// glass transmits and reflects 0.999 of the light). `eval` and every sample's weight are
/// multiplied by `scale`; the directions and densities are the BSDF's own.
///
/// ```
/// use pathmath::bsdf::{Bsdf, Dielectric, Scaled};
/// use pathmath::glam::{Vec2, Vec3};
/// let glass = Scaled { bsdf: Dielectric::new(1.5), scale: Vec3::splat(0.999) };
/// let s = glass.sample(Vec3::Z, Vec2::splat(0.5), 0.01).unwrap(); // the reflection
/// assert_eq!(s.weight, Vec3::splat(0.999));
/// assert!(glass.is_delta());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scaled<B> {
    /// The BSDF.
    pub bsdf: B,
    /// What every lobe is multiplied by.
    pub scale: Vec3,
}

impl<B: Bsdf> Bsdf for Scaled<B> {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        self.bsdf.eval(wo, wi) * self.scale
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        self.bsdf.pdf(wo, wi)
    }
    fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        self.bsdf.sample(wo, u, u_lobe).map(|s| BsdfSample {
            weight: s.weight * self.scale,
            ..s
        })
    }
    fn eta(&self) -> f32 {
        self.bsdf.eta()
    }
    fn is_delta(&self) -> bool {
        self.bsdf.is_delta()
    }
    fn eval_importance(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        self.bsdf.eval_importance(wo, wi) * self.scale
    }
    fn sample_importance(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        self.bsdf
            .sample_importance(wo, u, u_lobe)
            .map(|s| BsdfSample {
                weight: s.weight * self.scale,
                ..s
            })
    }
}
