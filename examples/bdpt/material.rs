//! Materials: the library's BSDFs (`pathmath::bsdf`), each verified there by
//! `testing::verify_bsdf`, in the tracer's shading frame. The tracer's frame has z on the
//! side of `wo` (the side the ray arrived from), and `entering` says whether that is the
//! outside; the library's dielectric wants z outwards, so its directions are mirrored
//! in the tangent plane when `wo` is inside (the interface is isotropic and symmetric
//! under that mirror). The reflectors are two-sided and take the tracer's frame as it is.

use glam::{Vec2, Vec3};
use pathmath::bsdf::{importance_factor, Bsdf, BsdfSample, Dielectric, Lambertian, Mirror, RoughConductor};

#[derive(Clone, Copy, Debug)]
pub enum Material {
    /// Lambertian, `f = ρ/π`.
    Diffuse(Lambertian),
    /// A perfect mirror (a delta BSDF) with reflectance ρ.
    Mirror(Mirror),
    /// A smooth dielectric; `tint` scales both lobes' weights (smallpt's glass is 0.999).
    /// smallpt's scene uses Schlick's reflectance on the air-side cosine, as smallpt
    /// computes it: every estimator must render the same material (exact Fresnel made our
    /// glass sphere 0.57 % brighter than smallpt's in the region test, more than 6
    /// standard errors over 11 renders: the material, not an estimator).
    Glass { bsdf: Dielectric, tint: Vec3 },
    /// A rough conductor: GGX, visible-normal sampling, Smith's height-correlated G2 and
    /// the Fresnel reflectance of a complex index.
    Glossy(RoughConductor),
}

/// The mirror image of `w` in the tangent plane, where the library's frame (z outwards)
/// is the tracer's frame flipped.
fn outward(w: Vec3, entering: bool) -> Vec3 {
    if entering { w } else { Vec3::new(w.x, w.y, -w.z) }
}

impl Material {
    /// A Lambertian of reflectance ρ.
    pub fn diffuse(rho: Vec3) -> Material {
        Material::Diffuse(Lambertian::new(rho))
    }

    /// Whether every lobe is a delta (no light sampling possible).
    pub fn is_delta(&self) -> bool {
        matches!(self, Material::Mirror(_) | Material::Glass { .. })
    }

    /// What smallpt's estimator multiplies a bounce by (and rolls its roulette with): the
    /// reflectance of a diffuse surface or mirror, the glass's tint.
    pub fn reflectance(&self) -> Vec3 {
        match self {
            Material::Diffuse(b) => b.reflectance(),
            Material::Mirror(b) => b.reflectance(),
            Material::Glass { tint, .. } => *tint,
            Material::Glossy(_) => Vec3::ONE,
        }
    }

    fn reflector(&self) -> Option<&dyn Bsdf> {
        match self {
            Material::Diffuse(b) => Some(b),
            Material::Mirror(b) => Some(b),
            Material::Glossy(b) => Some(b),
            Material::Glass { .. } => None,
        }
    }

    /// `f(wo, wi)` (0 for delta lobes).
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        self.reflector().map_or(Vec3::ZERO, |b| b.eval(wo, wi))
    }

    /// The pdf of sampling `wi` given `wo` (solid angle; 0 for delta lobes).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        self.reflector().map_or(0.0, |b| b.pdf(wo, wi))
    }

    /// A dielectric's reflectance for `wo` (on the frame's +z side) — 1 under total
    /// internal reflection — and the refracted direction (`None` under TIR); `entering`
    /// as in [`Material::sample`]. 0 and `None` for other materials.
    pub fn dielectric(&self, wo: Vec3, entering: bool) -> (f32, Option<Vec3>) {
        let Material::Glass { bsdf, .. } = self else { return (0.0, None) };
        let (r, t, _) = bsdf.reflectance(outward(wo, entering));
        (r, t.map(|t| outward(t, entering)))
    }

    /// What a radiance sample `wi` (in the frame of [`Material::sample`]) takes out of the
    /// path's throughput and Russian roulette must leave out: `importance_factor`, η² into
    /// glass and 1/η² out of it (pbrt-v4's `etaScale`); 1 for reflections.
    pub fn eta_scale(&self, wo: Vec3, wi: Vec3, entering: bool) -> f32 {
        let Material::Glass { bsdf, .. } = self else { return 1.0 };
        importance_factor(bsdf.eta(), outward(wo, entering), outward(wi, entering))
    }

    /// Samples `wi` from `wo` with two uniforms (`u`) and one more for choosing a lobe;
    /// `entering` is whether `wo` is on the outside of a dielectric (the geometric
    /// normal's side), and `importance` whether the path carries importance (a light
    /// subpath) rather than radiance (see `pathmath::bsdf`: they differ by η² through a
    /// refraction). `None` when the sample carries no energy.
    pub fn sample(&self, wo: Vec3, u: Vec2, choose: f32, entering: bool, importance: bool) -> Option<BsdfSample> {
        let pick = |b: &dyn Bsdf, wo: Vec3| if importance { b.sample_importance(wo, u, choose) } else { b.sample(wo, u, choose) };
        match self {
            Material::Glass { bsdf, tint } => {
                let s = pick(bsdf, outward(wo, entering))?;
                Some(BsdfSample { wi: outward(s.wi, entering), weight: s.weight * *tint, ..s })
            }
            _ => pick(self.reflector()?, wo),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Through the tracer's flipped frame, the glass refracts to the side opposite `wo`
    /// with Snell's law, reflects with the reflectance's probability (stratified lobe
    /// choices: within one sample of R·n), and carries (η_o/η_i)² for radiance and 1 for
    /// importance, from both sides.
    #[test]
    fn glass_in_the_tracers_frame() {
        let g = Material::Glass { bsdf: Dielectric::new(1.5), tint: Vec3::ONE };
        let wo = Vec3::new(0.3, 0.0, 0.954_0).normalize();
        for (entering, eta_o, eta_i) in [(true, 1.0f32, 1.5f32), (false, 1.5, 1.0)] {
            let (re, wt) = g.dielectric(wo, entering);
            let wt = wt.expect("no TIR at this angle");
            assert!(wt.z < 0.0 && (eta_o * wo.truncate().length() - eta_i * wt.truncate().length()).abs() < 1e-5);
            let n = 10_000;
            let mut reflected = 0;
            for k in 0..n {
                let s = g.sample(wo, Vec2::ZERO, (k as f32 + 0.5) / n as f32, entering, false).unwrap();
                if s.wi.z > 0.0 {
                    reflected += 1;
                    assert_eq!(s.weight, Vec3::ONE);
                } else {
                    assert!((s.weight - Vec3::splat((eta_o / eta_i).powi(2))).abs().max_element() < 1e-6, "{}", s.weight);
                    let imp = g.sample(wo, Vec2::ZERO, (k as f32 + 0.5) / n as f32, entering, true).unwrap();
                    assert!((imp.weight - Vec3::ONE).abs().max_element() < 1e-6);
                }
            }
            assert!((reflected as f32 - re * n as f32).abs() <= 1.0, "{reflected} of {n} vs {re}");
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
        let g = Material::Glass { bsdf: Dielectric::schlick(1.5), tint: Vec3::ONE };
        let f0 = ((1.5f32 - 1.0) / 2.5).powi(2);
        let schlick = |c: f32| f0 + (1.0 - f0) * (1.0 - c).powi(5);
        for cos_i in [1.0f32, 0.8, 0.3, 0.05] {
            let wo = Vec3::new((1.0 - cos_i * cos_i).sqrt(), 0.0, cos_i);
            let (re, wt) = g.dielectric(wo, true);
            assert!((re - schlick(cos_i)).abs() < 1e-6 && wt.is_some(), "entering at {cos_i}: {re}");
            // Leaving along the reversed refracted ray: the same air-side cosine.
            let inside = -wt.unwrap();
            let (re_out, wt_out) = g.dielectric(inside, false);
            let out = wt_out.expect("the reversed refracted ray leaves");
            assert!((-out.z - cos_i).abs() < 1e-5 && (re_out - schlick(cos_i)).abs() < 1e-5, "leaving at {cos_i}: {re_out} vs {}", schlick(cos_i));
        }
        // Past the critical angle inside: total internal reflection.
        let (re, wt) = g.dielectric(Vec3::new(0.9, 0.0, 0.19f32.sqrt()), false);
        assert!(re == 1.0 && wt.is_none());
        let scene = crate::scenes::build("smallpt", Some((8, 6)), 0.5).unwrap();
        let schlicks = |o: &crate::scene::Object| matches!(o.material, Material::Glass { bsdf, .. } if bsdf.fresnel_model() == pathmath::bsdf::FresnelModel::Schlick);
        assert!(scene.objects.iter().any(schlicks), "smallpt's scene has smallpt's glass");
    }
}
