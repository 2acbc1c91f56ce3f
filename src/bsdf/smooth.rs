//! Smooth surfaces: delta lobes (the mirror, the smooth conductor, the smooth dielectric).

use glam::{Vec2, Vec3};

use super::{
    Bsdf, BsdfError, BsdfSample, check_complex_index, check_eta, check_reflectance,
    sample_arguments, upper,
};
use crate::vector::{
    fresnel_conductor_rgb, fresnel_dielectric, fresnel_f0, fresnel_schlick, refract,
};

/// A perfect mirror: a delta lobe in the mirror direction `(−wo.x, −wo.y, wo.z)` with
/// reflectance ρ per channel (the weight).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mirror {
    reflectance: Vec3,
}

impl Mirror {
    /// A mirror with reflectance ρ, for a constant in code.
    ///
    /// # Panics
    ///
    /// As [`Mirror::try_new`] refuses, with its message.
    #[must_use]
    pub fn new(reflectance: Vec3) -> Mirror {
        Mirror::try_new(reflectance).unwrap_or_else(|e| panic!("{e}"))
    }

    /// A mirror with reflectance ρ, for data (a scene file).
    ///
    /// # Errors
    ///
    /// [`BsdfError::Reflectance`] if a channel is negative or not finite.
    pub fn try_new(reflectance: Vec3) -> Result<Mirror, BsdfError> {
        Ok(Mirror {
            reflectance: check_reflectance("Mirror", reflectance)?,
        })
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
    fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        sample_arguments(wo, u, u_lobe)?;
        Some(BsdfSample {
            wi: Vec3::new(-wo.x, -wo.y, wo.z),
            weight: self.reflectance,
            pdf: 1.0,
            delta: true,
        })
    }
}

/// A smooth conductor (polished metal): a delta reflection in the mirror direction
/// `(−wo.x, −wo.y, wo.z)` whose weight is the Fresnel reflectance of the complex index
/// `eta + i k` per channel at `cos θo`. A [`Mirror`] reflects a constant colour; a
/// conductor's colour follows the angle, towards white at grazing incidence. It is the
/// smooth limit of [`RoughConductor`](super::RoughConductor).
///
/// # Derivation
///
/// A perfectly smooth surface sends the light arriving from the mirror direction
/// `wr = (−wo.x, −wo.y, wo.z)` to `wo`, and nothing else. Of that light it reflects the
/// fraction `F(θo)` that Fresnel's equations give for the complex index `η̃ = eta + i k`
/// ([`fresnel_conductor_rgb`]; the metal absorbs the rest, `k` being its extinction
/// coefficient). The BRDF is therefore a delta per solid angle,
///
/// ```text
/// f(wo, wi) = F(θo) δ(wi − wr) / |cos θi|,    L_o(wo) = ∫ f L_i |cos θi| dωi = F(θo) L_i(wr),
/// ```
///
/// where the `1/|cos θi|` makes the reflected radiance `F` times the incident one.
/// Sampling the one direction `wr` with probability 1 gives the weight `f |cos θi| / pdf
/// → F(θo)`: the lobe's own weight. The albedo is `F ≤ 1`, and the lobe is reciprocal
/// (`θi = θo`, so `F(θo) = F(θi)`). Two-sided like the other reflectors: `wo` below the
/// surface reflects below it, at `|cos θo|`.
///
/// ```
/// use pathmath::bsdf::{Bsdf, Conductor};
/// use pathmath::glam::{Vec2, Vec3};
/// // Gold at about 650, 550 and 450 nm (Johnson & Christy 1972).
/// let (eta, k) = (Vec3::new(0.166, 0.433, 1.400), Vec3::new(3.15, 2.36, 1.87));
/// let gold = Conductor::new(eta, k);
/// let s = gold.sample(Vec3::Z, Vec2::splat(0.5), 0.5).unwrap();
/// // At normal incidence F = ((n − 1)² + k²) / ((n + 1)² + k²), per channel; f32 rounding
/// // of values ≤ 1 through a few dozen operations: 10⁻⁵.
/// let closed = ((eta - 1.0) * (eta - 1.0) + k * k) / ((eta + 1.0) * (eta + 1.0) + k * k);
/// assert!(s.delta && s.wi == Vec3::Z && s.pdf == 1.0);
/// assert!((s.weight - closed).abs().max_element() < 1e-5, "{} vs {closed}", s.weight);
/// // Gold is yellow: it reflects red more than blue ...
/// assert!(s.weight.x > 0.9 && s.weight.z < 0.5);
/// // ... and every colour near grazing incidence.
/// let wo = Vec3::new((1.0f32 - 1e-6).sqrt(), 0.0, 1e-3);
/// let g = gold.sample(wo, Vec2::ZERO, 0.0).unwrap();
/// assert!(g.weight.min_element() > 0.99 && g.wi == Vec3::new(-wo.x, -wo.y, wo.z));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conductor {
    eta: Vec3,
    k: Vec3,
}

impl Conductor {
    /// A smooth conductor of complex index `eta + i k` per channel (relative to the
    /// outside medium), for constants in code.
    ///
    /// # Panics
    ///
    /// As [`Conductor::try_new`] refuses, with its message.
    #[must_use]
    pub fn new(eta: Vec3, k: Vec3) -> Conductor {
        Conductor::try_new(eta, k).unwrap_or_else(|e| panic!("{e}"))
    }

    /// A smooth conductor of complex index `eta + i k`, for data (a scene file).
    ///
    /// # Errors
    ///
    /// [`BsdfError::ComplexIndex`] unless every channel has `eta > 0` and `k ≥ 0`, finite.
    pub fn try_new(eta: Vec3, k: Vec3) -> Result<Conductor, BsdfError> {
        check_complex_index("Conductor", eta, k)?;
        Ok(Conductor { eta, k })
    }

    /// The real part of the complex index, per channel.
    #[must_use]
    pub fn eta(&self) -> Vec3 {
        self.eta
    }

    /// The extinction coefficient, per channel.
    #[must_use]
    pub fn k(&self) -> Vec3 {
        self.k
    }

    /// The Fresnel reflectance per channel at the angle of incidence with cosine `cos`
    /// (clamped into [0, 1]): the lobe's weight, [`fresnel_conductor_rgb`].
    #[must_use]
    pub fn fresnel(&self, cos: f32) -> Vec3 {
        fresnel_conductor_rgb(cos, self.eta, self.k)
    }
}

impl Bsdf for Conductor {
    fn is_delta(&self) -> bool {
        true
    }
    fn eval(&self, _wo: Vec3, _wi: Vec3) -> Vec3 {
        Vec3::ZERO
    }
    fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
        0.0
    }
    fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        sample_arguments(wo, u, u_lobe)?;
        Some(BsdfSample {
            wi: Vec3::new(-wo.x, -wo.y, wo.z),
            weight: self.fresnel(wo.z.abs()),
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
/// [module](crate::bsdf) docs, and its importance weight is 1. Reciprocity holds because the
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
    /// reflectance, for a constant in code.
    ///
    /// # Panics
    ///
    /// As [`Dielectric::try_new`] refuses, with its message.
    #[must_use]
    pub fn new(eta: f32) -> Dielectric {
        Dielectric::try_new(eta).unwrap_or_else(|e| panic!("{e}"))
    }

    /// A smooth interface with `eta = n_inside / n_outside` and the exact Fresnel
    /// reflectance, for data (a scene file). `eta = 1` is accepted: it transmits
    /// everything straight through.
    ///
    /// # Errors
    ///
    /// [`BsdfError::Eta`] if `eta` is not in [[`ETA_MIN`](super::ETA_MIN),
    /// [`ETA_MAX`](super::ETA_MAX)] (NaN included).
    pub fn try_new(eta: f32) -> Result<Dielectric, BsdfError> {
        Ok(Dielectric {
            eta: check_eta("Dielectric", eta)?,
            fresnel: FresnelModel::Exact,
        })
    }

    /// The same interface with Schlick's reflectance on the air-side cosine
    /// ([`FresnelModel::Schlick`]), for a constant in code.
    ///
    /// # Panics
    ///
    /// As [`Dielectric::try_schlick`] refuses, with its message.
    #[must_use]
    pub fn schlick(eta: f32) -> Dielectric {
        Dielectric::try_schlick(eta).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`Dielectric::schlick`] for data.
    ///
    /// # Errors
    ///
    /// As [`Dielectric::try_new`].
    pub fn try_schlick(eta: f32) -> Result<Dielectric, BsdfError> {
        Ok(Dielectric {
            fresnel: FresnelModel::Schlick,
            ..Dielectric::try_new(eta)?
        })
    }

    /// The reflectance model.
    #[must_use]
    pub fn fresnel_model(&self) -> FresnelModel {
        self.fresnel
    }

    /// The reflectance for `wo` and the refracted direction (`None` under total internal
    /// reflection, where the reflectance is 1), and `(η_o/η_i)²` of that refraction.
    ///
    /// # Preconditions
    ///
    /// `wo` unit length and finite: [`Bsdf::sample`] checks that before calling it, this
    /// helper does not (a NaN in `wo` gives NaN in what it returns).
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
    /// `radiance` (what [`Dielectric::reflectance`] returns), by `u_lobe` ∈ [0, 1].
    fn choose(wo: Vec3, u_lobe: f32, (r, t, radiance): (f32, Option<Vec3>, f32)) -> BsdfSample {
        match t {
            // (`r < 1`: a refraction whose reflectance rounds to 1 has probability 0.)
            Some(wt) if u_lobe >= r && r < 1.0 => BsdfSample {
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
        }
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
    fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        let (_, u_lobe) = sample_arguments(wo, u, u_lobe)?;
        Some(Dielectric::choose(wo, u_lobe, self.reflectance(wo)))
    }
    fn eta(&self) -> f32 {
        self.eta
    }
}
