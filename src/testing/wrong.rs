//! Deliberately wrong warps, for showing what the checks catch (the book, the
//! `sampling` example and the tests use them).

use glam::{Vec2, Vec3};

use crate::sampling::{Domain, UniformHemisphere, Warp, cosine_hemisphere, invert_cosine_hemisphere};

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
        Domain::Cap { axis: Vec3::Z, one_minus_cos: 1.0 }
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
        self.warp.invert(p).map(|u| Vec2::new(u.x.powf(1.0 / self.exponent), u.y))
    }
    fn domain(&self) -> Domain {
        self.warp.domain()
    }
}
