//! Smooth surfaces: delta lobes (the mirror, the smooth dielectric).

use glam::{Vec2, Vec3};

use super::{Bsdf, BsdfSample, upper};
use crate::vector::{fresnel_dielectric, fresnel_f0, fresnel_schlick, refract};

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
