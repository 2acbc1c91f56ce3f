//! Materials, each with the three things an integrator needs: evaluate f, sample a
//! direction with its pdf, and the pdf of a given direction. Directions are in the local
//! shading frame (z = the normal on the side of `wo`); radiance is RGB in a `Vec3`.

use glam::{Vec2, Vec3};
use pathmath::sampling::{TrowbridgeReitz, cosine_hemisphere, cosine_hemisphere_pdf};
use pathmath::vector::{fresnel_dielectric, fresnel_f0, fresnel_schlick, reflect, refract};

#[derive(Clone, Copy, Debug)]
pub enum Material {
    /// Lambertian, `f = ρ/π`.
    Diffuse(Vec3),
    /// A perfect mirror (a delta BSDF) with reflectance ρ.
    Mirror(Vec3),
    /// A smooth dielectric of index `ior` (outside 1): Fresnel reflection, refraction by
    /// Snell's law, total internal reflection; `tint` scales both. `schlick` replaces the
    /// exact Fresnel reflectance by Schlick's approximation with the cosine on the air side,
    /// as smallpt computes it: its scene is that material, and every estimator must render
    /// the same one (exact Fresnel made our glass sphere 0.57 % brighter than smallpt's in
    /// the region test, more than 6 standard errors over 11 renders: the material, not an
    /// estimator).
    Glass { ior: f32, tint: Vec3, schlick: bool },
    /// A rough conductor with GGX roughness `alpha` and constant reflectance ρ:
    /// `f = ρ D G₂ / (4 cos θo cos θi)`.
    Glossy { reflectance: Vec3, alpha: f32 },
}

/// A sampled direction: `wi`, the weight `f cos θi / pdf`, the pdf (solid angle; 0 for a
/// delta), and whether it was a delta lobe.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    pub wi: Vec3,
    pub weight: Vec3,
    pub pdf: f32,
    pub delta: bool,
}

impl Material {
    /// Whether every lobe is a delta (no light sampling possible).
    pub fn is_delta(&self) -> bool {
        matches!(self, Material::Mirror(_) | Material::Glass { .. })
    }

    /// `f(wo, wi)` (0 for delta lobes and across the surface for reflective ones).
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Vec3::ZERO;
        }
        match *self {
            Material::Diffuse(rho) => rho * std::f32::consts::FRAC_1_PI,
            Material::Glossy { reflectance, alpha } => {
                let d = TrowbridgeReitz::new(alpha);
                let h = (wo + wi).normalize();
                reflectance * (d.d(h) * d.g2(wo, wi) / (4.0 * wo.z * wi.z))
            }
            _ => Vec3::ZERO,
        }
    }

    /// The pdf of sampling `wi` given `wo` (solid angle; 0 for delta lobes).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 {
            return 0.0;
        }
        match *self {
            Material::Diffuse(_) => cosine_hemisphere_pdf(wi.z),
            Material::Glossy { alpha, .. } => TrowbridgeReitz::new(alpha).reflection_pdf(wo, wi),
            _ => 0.0,
        }
    }

    /// A dielectric's reflectance for `cos_o = wo.z` (> 0, on `wo`'s side) — 1 under total
    /// internal reflection — and the refracted direction (`None` under TIR); `entering` as
    /// in [`Material::sample`]. 0 and `None` for other materials.
    pub fn dielectric(&self, wo: Vec3, entering: bool) -> (f32, Option<Vec3>) {
        let Material::Glass { ior, schlick, .. } = *self else { return (0.0, None) };
        // eta = n_incident / n_transmitted for the side wo is on. pathmath's refract
        // follows GLSL: the incident direction −wo points toward the surface and the
        // normal (+z, on wo's side) against it.
        let eta = if entering { 1.0 / ior } else { ior };
        let Some(wt) = refract(-wo, Vec3::Z, eta) else { return (1.0, None) };
        let re = if schlick {
            // The cosine on the air side: wo's entering, the transmitted one's leaving.
            let c = if entering { wo.z } else { -wt.z };
            fresnel_schlick(c, fresnel_f0(ior))
        } else {
            fresnel_dielectric(wo.z, eta)
        };
        (re, Some(wt))
    }

    /// Samples `wi` from `wo` with two uniforms (`u`) and one more for choosing a lobe.
    /// `entering` is whether `wo` is on the outside of a dielectric (the geometric
    /// normal's side). `None` when the sample carries no energy.
    pub fn sample(&self, wo: Vec3, u: Vec2, choose: f32, entering: bool) -> Option<Sample> {
        match *self {
            Material::Diffuse(rho) => {
                let wi = cosine_hemisphere(u);
                // f cos/pdf = (ρ/π) cos / (cos/π) = ρ.
                (wi.z > 0.0).then_some(Sample { wi, weight: rho, pdf: cosine_hemisphere_pdf(wi.z), delta: false })
            }
            Material::Mirror(rho) => Some(Sample { wi: Vec3::new(-wo.x, -wo.y, wo.z), weight: rho, pdf: 0.0, delta: true }),
            Material::Glass { tint, .. } => {
                let (re, wt) = self.dielectric(wo, entering);
                let wi = match wt {
                    Some(wt) if choose >= re => wt,
                    _ => reflect(-wo, Vec3::Z),
                };
                Some(Sample { wi, weight: tint, pdf: 0.0, delta: true })
            }
            Material::Glossy { reflectance, alpha } => {
                let d = TrowbridgeReitz::new(alpha);
                let wi = d.sample_reflection(wo, u);
                if wi.z <= 0.0 {
                    return None;
                }
                let pdf = d.reflection_pdf(wo, wi);
                // f cos θi / p = ρ G₂/G₁ (see the book, 1.4): bounded by ρ.
                (pdf > 0.0).then(|| Sample { wi, weight: reflectance * (d.g2(wo, wi) / d.g1(wo)), pdf, delta: false })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glass_conserves_energy_and_sampling_matches_eval() {
        // Smooth glass: every sample has weight = tint (reflection or refraction).
        let g = Material::Glass { ior: 1.5, tint: Vec3::ONE, schlick: false };
        let wo = Vec3::new(0.6, 0.0, 0.8);
        for k in 0..100 {
            let s = g.sample(wo, Vec2::ZERO, k as f32 / 100.0, true).unwrap();
            assert_eq!(s.weight, Vec3::ONE);
            assert!((s.wi.length() - 1.0).abs() < 1e-5);
        }
        // The fraction of reflected samples is the reflectance, for both Fresnel models.
        for schlick in [false, true] {
            let g = Material::Glass { ior: 1.5, tint: Vec3::ONE, schlick };
            let (re, _) = g.dielectric(wo, true);
            let n = 10_000;
            let reflected = (0..n).filter(|&k| g.sample(wo, Vec2::ZERO, (k as f32 + 0.5) / n as f32, true).unwrap().wi.z > 0.0).count();
            // Stratified choices: the count is within 1 of re · n.
            assert!((reflected as f32 - re * n as f32).abs() <= 1.0, "schlick {schlick}: {reflected} of {n} vs {re}");
        }
        // Glossy: the sampling weight is f cos / pdf computed from eval and pdf.
        let m = Material::Glossy { reflectance: Vec3::splat(0.9), alpha: 0.2 };
        for k in 0..200 {
            let u = Vec2::new((k as f32 + 0.5) / 200.0, (k as f32 * 0.618).fract());
            if let Some(s) = m.sample(wo, u, 0.0, true) {
                let direct = m.eval(wo, s.wi) * s.wi.z / m.pdf(wo, s.wi);
                assert!((direct - s.weight).abs().max_element() < 1e-3 * s.weight.max_element().max(1e-3), "{direct} vs {}", s.weight);
            }
        }
    }

    /// smallpt's glass is Schlick's approximation with the cosine on the air side
    /// (`c = cos θ_i` entering, `cos θ_t` leaving: smallpt's `1 − (into ? −ddn : tdir·n)`),
    /// and smallpt's scene uses it: with the exact Fresnel reflectance every estimator
    /// rendered a glass sphere 0.57 % brighter than smallpt's, a difference below the
    /// region test's resolution that 11 renders side by side found. Checked here
    /// structurally, against the formula, for both sides and at grazing.
    #[test]
    fn smallpts_glass_is_schlicks_with_the_air_side_cosine() {
        let g = Material::Glass { ior: 1.5, tint: Vec3::ONE, schlick: true };
        let f0 = ((1.5f32 - 1.0) / 2.5).powi(2);
        let schlick = |c: f32| f0 + (1.0 - f0) * (1.0 - c).powi(5);
        for cos_i in [1.0f32, 0.8, 0.3, 0.05] {
            let wo = Vec3::new((1.0 - cos_i * cos_i).sqrt(), 0.0, cos_i);
            // Entering: the incident cosine is on the air side.
            let (re, wt) = g.dielectric(wo, true);
            assert!((re - schlick(cos_i)).abs() < 1e-6 && wt.is_some(), "entering at {cos_i}: {re}");
            // Leaving along the reversed refracted ray: the same air-side cosine, the same
            // reflectance (Schlick's is symmetric by construction), unless beyond the
            // critical angle.
            let inside = -wt.unwrap();
            let (re_out, wt_out) = g.dielectric(inside, false);
            let out = wt_out.expect("the reversed refracted ray leaves");
            assert!((-out.z - cos_i).abs() < 1e-5 && (re_out - schlick(cos_i)).abs() < 1e-5, "leaving at {cos_i}: {re_out} vs {}", schlick(cos_i));
        }
        // Past the critical angle inside: total internal reflection.
        let (re, wt) = g.dielectric(Vec3::new(0.9, 0.0, 0.19f32.sqrt()), false);
        assert!(re == 1.0 && wt.is_none());
        let scene = crate::scenes::build("smallpt", Some((8, 6)), 0.5).unwrap();
        assert!(scene.objects.iter().any(|o| matches!(o.material, Material::Glass { schlick: true, .. })), "smallpt's scene has smallpt's glass");
    }
}
