//! §1.4 — Bilinear densities: on the unit square from four corner values ([`Bilinear`],
//! pbrt-v4's `SampleBilinear`), and by area on a bilinear patch ([`BilinearPatch`]).
//! Each is a [`Linear`] marginal and a [`Linear`] conditional.

use glam::Vec2;

use super::one_dimensional::Linear;
use super::parameter::{Check, ParameterError};
use super::{Domain, Warp, unit_square};

/// The bilinear density on the unit square with corner values `w = [w₀₀, w₁₀, w₀₁, w₁₁]`
/// (at `(0,0)`, `(1,0)`, `(0,1)`, `(1,1)`), `p(x, y) = 4 b(x, y) / Σw` with `b` the
/// bilinear interpolation of the corners (pbrt-v4's `SampleBilinear`; a pixel of a
/// bilinearly filtered texture or environment map).
///
/// Marginal and conditional: integrating `b` over x gives `y`'s density, linear between
/// `(w₀₀ + w₁₀)/2` and `(w₀₁ + w₁₁)/2`, so `y` is a [`Linear`] sample of those; given `y`,
/// `x` is linear between `lerp(y, w₀₀, w₀₁)` and `lerp(y, w₁₀, w₁₁)`. The inverse runs
/// the two backwards.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bilinear {
    w: [f32; 4],
}

impl Bilinear {
    /// The density with corner values `w`.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] unless every `w[k]` is finite and ≥ 0 and their sum finite and
    /// > 0.
    pub fn new(w: [f32; 4]) -> Result<Bilinear, ParameterError> {
        Bilinear::checked(w, "Bilinear::new", ["w[0]", "w[1]", "w[2]", "w[3]"])
    }

    /// [`Bilinear::new`], its errors naming the corners `names` for `constructor`.
    fn checked(
        w: [f32; 4],
        constructor: &'static str,
        names: [&'static str; 4],
    ) -> Result<Bilinear, ParameterError> {
        let check = Check { constructor };
        for (&v, name) in w.iter().zip(names) {
            check.non_negative(name, v)?;
        }
        let sum: f32 = w.iter().sum();
        check.that(
            sum > 0.0 && sum.is_finite(),
            "the sum of the corners",
            sum,
            "finite and > 0 (not every corner 0)",
        )?;
        Ok(Bilinear { w })
    }

    /// The two linear densities: `y`'s marginal, and `x`'s given `y`.
    fn marginal(&self) -> Linear {
        Linear {
            a: self.w[0] + self.w[1],
            b: self.w[2] + self.w[3],
        }
    }

    fn conditional(&self, y: f32) -> Linear {
        let lerp = |a: f32, b: f32| (1.0 - y) * a + y * b;
        // A row of zero density (both ends 0) is never sampled; uniform there keeps the
        // map defined.
        let (a, b) = (lerp(self.w[0], self.w[2]), lerp(self.w[1], self.w[3]));
        if a + b > 0.0 {
            Linear { a, b }
        } else {
            Linear { a: 1.0, b: 1.0 }
        }
    }
}

impl Warp for Bilinear {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        let u = unit_square(u);
        let y = self.marginal().sample_1d(u.y);
        Vec2::new(self.conditional(y).sample_1d(u.x), y)
    }
    fn pdf(&self, p: Vec2) -> f32 {
        if !(p.cmpge(Vec2::ZERO).all() && p.cmple(Vec2::ONE).all()) {
            return 0.0;
        }
        let [w00, w10, w01, w11] = self.w;
        let b = (1.0 - p.x) * (1.0 - p.y) * w00
            + p.x * (1.0 - p.y) * w10
            + (1.0 - p.x) * p.y * w01
            + p.x * p.y * w11;
        4.0 * b / (w00 + w10 + w01 + w11)
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        Some(Vec2::new(
            self.conditional(p.y).invert_1d(p.x),
            self.marginal().invert_1d(p.y),
        ))
    }
    fn domain(&self) -> Domain {
        Domain::Square
    }
}

/// A bilinear patch `p(u, v) = lerp(v, lerp(u, p₀₀, p₁₀), lerp(u, p₀₁, p₁₁))` sampled by
/// area (pbrt-v4's `BilinearPatch::Sample` for patches that are not rectangles): its area
/// element `|∂p/∂u × ∂p/∂v|` is approximated by the bilinear interpolation of its values
/// at the four corners, `(u, v)` is drawn from that [`Bilinear`] density, and the density
/// per unit area is then exactly `p_uv(u, v) / |∂p/∂u × ∂p/∂v|(u, v)` — whatever the
/// approximation's error, which only makes the density less uniform. On a parallelogram
/// the area element is constant and the density `1/A` exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BilinearPatch {
    p: [glam::DVec3; 4],
    uv: Bilinear,
}

impl BilinearPatch {
    /// The patch with corners `p₀₀, p₁₀, p₀₁, p₁₁` (at `(u, v)` = (0,0), (1,0), (0,1),
    /// (1,1)).
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming the corner (`"p00"`, …) that is not finite (the value is
    /// its first coordinate that is not), or whose area element `|∂p/∂u × ∂p/∂v|` is
    /// not finite and > 0 (its two edges of zero length or parallel: a degenerate corner;
    /// the value is that area element).
    pub fn new(
        p00: glam::DVec3,
        p10: glam::DVec3,
        p01: glam::DVec3,
        p11: glam::DVec3,
    ) -> Result<BilinearPatch, ParameterError> {
        let p = [p00, p10, p01, p11];
        let corners = ["p00", "p10", "p01", "p11"];
        let check = Check {
            constructor: "BilinearPatch::new",
        };
        for (c, name) in p.iter().zip(corners) {
            let bad = c.to_array().into_iter().find(|v| !v.is_finite());
            check.that(bad.is_none(), name, bad.unwrap_or(0.0) as f32, "finite")?;
        }
        let mut patch = BilinearPatch {
            p,
            uv: Bilinear { w: [1.0; 4] },
        };
        let w = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
            .map(|(u, v)| patch.area_element(Vec2::new(u, v)) as f32);
        for (&a, name) in w.iter().zip(corners) {
            check.that(
                a > 0.0 && a.is_finite(),
                name,
                a,
                "of finite, non-zero area element (its edges neither of length 0 nor \
                 parallel)",
            )?;
        }
        patch.uv = Bilinear::checked(w, "BilinearPatch::new", corners)?;
        Ok(patch)
    }

    /// The point at `(u, v)`.
    #[must_use]
    pub fn point(&self, uv: Vec2) -> glam::DVec3 {
        let (u, v) = (uv.x as f64, uv.y as f64);
        let [p00, p10, p01, p11] = self.p;
        (p00 * (1.0 - u) + p10 * u) * (1.0 - v) + (p01 * (1.0 - u) + p11 * u) * v
    }

    /// `|∂p/∂u × ∂p/∂v|` at `(u, v)`: area per unit parameter area.
    #[must_use]
    pub fn area_element(&self, uv: Vec2) -> f64 {
        let (u, v) = (uv.x as f64, uv.y as f64);
        let [p00, p10, p01, p11] = self.p;
        let du = (p10 - p00) * (1.0 - v) + (p11 - p01) * v;
        let dv = (p01 - p00) * (1.0 - u) + (p11 - p10) * u;
        du.cross(dv).length()
    }

    /// A point of the patch for `u ∈ [0, 1]²`: `(point, (u, v), density per unit area)`.
    #[must_use]
    pub fn sample(&self, u: Vec2) -> (glam::DVec3, Vec2, f32) {
        let uv = self.uv.sample(u);
        (self.point(uv), uv, self.pdf_area(uv))
    }

    /// The density per unit area at the point of parameters `(u, v)`.
    #[must_use]
    pub fn pdf_area(&self, uv: Vec2) -> f32 {
        (self.uv.pdf(uv) as f64 / self.area_element(uv)) as f32
    }
}
