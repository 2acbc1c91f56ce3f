//! Rough surfaces: GGX microfacet models of a conductor and a dielectric interface.

use glam::{Vec2, Vec3};

use super::{
    Bsdf, BsdfError, BsdfSample, check_complex_index, check_eta, check_roughness, finite,
    sample_arguments, upper,
};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use crate::sampling::TrowbridgeReitz;
use crate::vector::{fresnel_conductor_rgb, fresnel_dielectric, refract};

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
    /// `eta + i k` per channel (relative to the outside medium), for constants in code.
    ///
    /// # Panics
    ///
    /// As [`RoughConductor::try_new`] refuses, with its message.
    #[must_use]
    pub fn new(alpha: f32, eta: Vec3, k: Vec3) -> RoughConductor {
        RoughConductor::try_new(alpha, eta, k).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`RoughConductor::new`] for data (a scene file).
    ///
    /// # Errors
    ///
    /// [`BsdfError::Roughness`] if `alpha` is not in [[`ALPHA_MIN`](super::ALPHA_MIN),
    /// [`ALPHA_MAX`](super::ALPHA_MAX)] (a smoother metal, `alpha = 0` among them, is
    /// the delta lobe [`Conductor`](super::Conductor)); [`BsdfError::ComplexIndex`] unless
    /// every channel has `eta > 0` and `k ≥ 0`, finite.
    pub fn try_new(alpha: f32, eta: Vec3, k: Vec3) -> Result<RoughConductor, BsdfError> {
        RoughConductor::try_anisotropic(alpha, alpha, eta, k)
    }

    /// The anisotropic form: roughness `alpha_x` along the shading frame's x (its
    /// tangent), `alpha_y` along y.
    ///
    /// # Panics
    ///
    /// As [`RoughConductor::try_anisotropic`] refuses, with its message.
    #[must_use]
    pub fn anisotropic(alpha_x: f32, alpha_y: f32, eta: Vec3, k: Vec3) -> RoughConductor {
        RoughConductor::try_anisotropic(alpha_x, alpha_y, eta, k).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`RoughConductor::anisotropic`] for data.
    ///
    /// # Errors
    ///
    /// As [`RoughConductor::try_new`], for either roughness.
    pub fn try_anisotropic(
        alpha_x: f32,
        alpha_y: f32,
        eta: Vec3,
        k: Vec3,
    ) -> Result<RoughConductor, BsdfError> {
        check_roughness("RoughConductor", alpha_x, alpha_y)?;
        check_complex_index("RoughConductor", eta, k)?;
        Ok(RoughConductor {
            distribution: TrowbridgeReitz::anisotropic(alpha_x, alpha_y),
            eta,
            k,
        })
    }

    /// The microfacet distribution.
    #[must_use]
    pub fn distribution(&self) -> TrowbridgeReitz {
        self.distribution
    }

    /// The Fresnel reflectance per channel of a facet seen at the cosine `cos` (`wo·h`,
    /// clamped into [0, 1]): the `F` of the BRDF, [`fresnel_conductor_rgb`] of the
    /// complex index.
    #[must_use]
    pub fn fresnel(&self, cos: f32) -> Vec3 {
        fresnel_conductor_rgb(cos, self.eta, self.k)
    }
}

impl Bsdf for RoughConductor {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if !finite(wo, wi) || wo.z * wi.z <= 0.0 {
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
        if !finite(wo, wi) || wo.z * wi.z <= 0.0 {
            return 0.0;
        }
        let s = upper(wo).1;
        self.distribution.reflection_pdf(wo * s, wi * s)
    }
    fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        let (u, _) = sample_arguments(wo, u, u_lobe)?;
        let (up, s) = upper(wo);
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
/// (the last `1/η²` is the radiance factor; see the [module](crate::bsdf) docs), and the BRDF is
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
    /// An isotropic rough interface of GGX roughness `alpha` and `eta = n_inside /
    /// n_outside`, for constants in code.
    ///
    /// # Panics
    ///
    /// As [`RoughDielectric::try_new`] refuses, with its message.
    #[must_use]
    pub fn new(alpha: f32, eta: f32) -> RoughDielectric {
        RoughDielectric::try_new(alpha, eta).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`RoughDielectric::new`] for data (a scene file).
    ///
    /// # Errors
    ///
    /// [`BsdfError::Roughness`] if `alpha` is not in [[`ALPHA_MIN`](super::ALPHA_MIN),
    /// [`ALPHA_MAX`](super::ALPHA_MAX)] (a smoother interface is the delta lobes of
    /// [`Dielectric`](super::Dielectric)); [`BsdfError::Eta`] if `eta` is not in
    /// [[`ETA_MIN`](super::ETA_MIN), [`ETA_MAX`](super::ETA_MAX)] or is 1 (an
    /// index-matched interface transmits straight through: a delta lobe, which is
    /// [`Dielectric`](super::Dielectric)).
    pub fn try_new(alpha: f32, eta: f32) -> Result<RoughDielectric, BsdfError> {
        RoughDielectric::try_anisotropic(alpha, alpha, eta)
    }

    /// The anisotropic form (roughness along the frame's x and y).
    ///
    /// # Panics
    ///
    /// As [`RoughDielectric::try_anisotropic`] refuses, with its message.
    #[must_use]
    pub fn anisotropic(alpha_x: f32, alpha_y: f32, eta: f32) -> RoughDielectric {
        RoughDielectric::try_anisotropic(alpha_x, alpha_y, eta).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`RoughDielectric::anisotropic`] for data.
    ///
    /// # Errors
    ///
    /// As [`RoughDielectric::try_new`], for either roughness.
    pub fn try_anisotropic(
        alpha_x: f32,
        alpha_y: f32,
        eta: f32,
    ) -> Result<RoughDielectric, BsdfError> {
        check_roughness("RoughDielectric", alpha_x, alpha_y)?;
        let eta = check_eta("RoughDielectric", eta)?;
        if eta == 1.0 {
            return Err(BsdfError::Eta {
                bsdf: "RoughDielectric",
                eta,
            });
        }
        Ok(RoughDielectric {
            distribution: TrowbridgeReitz::anisotropic(alpha_x, alpha_y),
            eta,
        })
    }

    /// The facet normal (turned to +z) that scatters `wo` into `wi`, `η_i/η_o`, and
    /// whether it is a reflection; `None` where no facet does (a back-facing facet, a
    /// direction in the tangent plane).
    fn facet(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, f32, bool)> {
        if !finite(wo, wi) || wo.z == 0.0 || wi.z == 0.0 {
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
        let (u, u_lobe) = sample_arguments(wo, u, u_lobe)?;
        let (up, s) = upper(wo);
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
        if pdf.is_nan() || pdf <= 0.0 || reflect != (u_lobe < f) {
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
}
