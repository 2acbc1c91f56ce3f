//! Deliberately wrong warps, for showing what the checks catch (the book, the
//! `sampling` example and the tests use them).

use glam::{Vec2, Vec3};

use crate::sampling::{
    Domain, UniformHemisphere, Warp, cosine_hemisphere, invert_cosine_hemisphere,
};

pub mod integrators;

/// Cosine-weighted samples scored with the uniform hemisphere's pdf: it still
/// integrates to 1, so only the chi-square and Jacobian checks can see it.
#[derive(Clone, Copy, Debug, Default)]
pub struct CosineWithUniformPdf;

impl Warp for CosineWithUniformPdf {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        cosine_hemisphere(u)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        UniformHemisphere.pdf(w)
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

/// `warp` fed a skewed square — `u₀ ↦ u₀^k` — but scored with `warp`'s own pdf: a
/// density error of known size, `|k − 1|` relative near `u₀ = 1` and growing like
/// `|(k − 1) ln u₀|` towards `u₀ = 0` (the true density of the samples is
/// `pdf / (k u₀^(k−1))`). With `k` close to 1 it measures what each check can detect
/// (the book's detection table, chapter 1.4).
#[derive(Clone, Copy, Debug)]
pub struct Skewed<W> {
    /// The warp being mis-driven.
    pub warp: W,
    /// The exponent `k` applied to `u₀`.
    pub exponent: f32,
}

impl<W: Warp> Warp for Skewed<W> {
    type Point = W::Point;
    fn sample(&self, u: Vec2) -> W::Point {
        self.warp.sample(Vec2::new(u.x.powf(self.exponent), u.y))
    }
    fn pdf(&self, p: W::Point) -> f32 {
        self.warp.pdf(p)
    }
    fn invert(&self, p: W::Point) -> Option<Vec2> {
        self.warp
            .invert(p)
            .map(|u| Vec2::new(u.x.powf(1.0 / self.exponent), u.y))
    }
    fn domain(&self) -> Domain {
        self.warp.domain()
    }
}

/// Deliberately wrong BSDFs: the bugs learners and renderer authors make most, each
/// wrapped around a correct BSDF of [`crate::bsdf`], for showing what
/// [`verify_bsdf`](crate::testing::verify_bsdf) catches and by which check (the book's
/// detection table, chapter 1.5, and `tests/bsdf.rs`).
pub mod bsdf {
    use glam::{Vec2, Vec3};

    use crate::bsdf::{Bsdf, BsdfSample, Dielectric, Lambertian, RoughConductor};
    use crate::vector::{fresnel_f0, fresnel_schlick};

    /// The rough conductor with its `pdf` the visible-normal density `D_wo(h)` itself: the
    /// half-vector Jacobian `1/(4 |wo·h|)` forgotten. The weight is computed from that pdf.
    #[derive(Clone, Copy, Debug)]
    pub struct NoHalfVectorJacobian(pub RoughConductor);

    impl Bsdf for NoHalfVectorJacobian {
        fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
            self.0.eval(wo, wi)
        }
        fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
            // 4 |wo·h| times the right density.
            let h = (wo + wi).normalize_or_zero();
            self.0.pdf(wo, wi) * 4.0 * wo.dot(h).abs()
        }
        fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
            let s = self.0.sample(wo, u, u_lobe)?;
            let pdf = self.pdf(wo, s.wi);
            Some(BsdfSample {
                pdf,
                weight: self.eval(wo, s.wi) * s.wi.z.abs() / pdf,
                ..s
            })
        }
    }

    /// The rough conductor with `G1(wo)²` in place of the masking-shadowing `G2(wo, wi)`:
    /// `G1` used twice at `wo`. Sampling and weights agree with it; it is not reciprocal.
    #[derive(Clone, Copy, Debug)]
    pub struct G1TwiceAtWo(pub RoughConductor);

    impl Bsdf for G1TwiceAtWo {
        fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
            if wo.z * wi.z <= 0.0 {
                return Vec3::ZERO;
            }
            let s = wo.z.signum();
            let (wo, wi) = (wo * s, wi * s);
            let Some(h) = (wo + wi).try_normalize() else {
                return Vec3::ZERO;
            };
            let d = self.0.distribution();
            self.0.fresnel(wo.dot(h)) * (d.d(h) * d.g1(wo) * d.g1(wo) / (4.0 * wo.z * wi.z))
        }
        fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
            self.0.pdf(wo, wi)
        }
        fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
            let s = self.0.sample(wo, u, u_lobe)?;
            Some(BsdfSample {
                weight: self.eval(wo, s.wi) * s.wi.z.abs() / s.pdf,
                ..s
            })
        }
    }

    /// A Lambertian reflector with reflectance 1.2: it makes energy.
    #[must_use]
    pub fn bright_lambertian() -> Lambertian {
        Lambertian::new(Vec3::splat(1.2))
    }

    /// A diffuse lobe whose value follows the viewer, `f = ρ (1 + |cos θo|) / (2π)`: it
    /// conserves energy, samples by the cosine and weights consistently, and is not
    /// reciprocal.
    #[derive(Clone, Copy, Debug)]
    pub struct NonReciprocal(pub Lambertian);

    impl Bsdf for NonReciprocal {
        fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
            self.0.eval(wo, wi) * (0.5 * (1.0 + wo.z.abs()))
        }
        fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
            self.0.pdf(wo, wi)
        }
        fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
            let s = self.0.sample(wo, u, u_lobe)?;
            Some(BsdfSample {
                weight: s.weight * (0.5 * (1.0 + wo.z.abs())),
                ..s
            })
        }
    }

    /// The rough conductor whose sample weight is `f / pdf`: the cosine forgotten.
    #[derive(Clone, Copy, Debug)]
    pub struct WeightWithoutCosine(pub RoughConductor);

    impl Bsdf for WeightWithoutCosine {
        fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
            self.0.eval(wo, wi)
        }
        fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
            self.0.pdf(wo, wi)
        }
        fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
            let s = self.0.sample(wo, u, u_lobe)?;
            Some(BsdfSample {
                weight: self.eval(wo, s.wi) / s.pdf,
                ..s
            })
        }
    }

    /// Smooth glass whose refraction carries the radiance weight 1: the `(η_o/η_i)²` of
    /// radiance forgotten (what importance transport carries).
    #[derive(Clone, Copy, Debug)]
    pub struct RefractionWithoutEta2(pub Dielectric);

    impl Bsdf for RefractionWithoutEta2 {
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
            let s = self.0.sample(wo, u, u_lobe)?;
            Some(BsdfSample {
                weight: Vec3::ONE,
                ..s
            })
        }
        fn eta(&self) -> f32 {
            self.0.eta()
        }
    }

    /// Smooth glass with Schlick's reflectance on the **incident** cosine on both sides:
    /// inside the glass that is the wrong side's (Schlick's approximation needs the
    /// air-side cosine, `cos θt` when leaving).
    #[derive(Clone, Copy, Debug)]
    pub struct SchlickWrongSide {
        /// `n_inside / n_outside`.
        pub eta: f32,
    }

    impl Bsdf for SchlickWrongSide {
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
            if wo.z == 0.0 || !wo.is_finite() || u_lobe.is_nan() {
                return None;
            }
            // The refracted direction and its radiance weight are the exact dielectric's;
            // only the probability of reflection is wrong inside.
            let (_, t, radiance) = Dielectric::new(self.eta).reflectance(wo);
            let r = if t.is_some() {
                fresnel_schlick(wo.z.abs(), fresnel_f0(self.eta))
            } else {
                1.0
            };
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
        fn eta(&self) -> f32 {
            self.eta
        }
    }
}
