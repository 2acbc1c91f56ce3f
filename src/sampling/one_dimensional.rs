//! §1.4 — One-dimensional shapes and the pixel filters built from them: linear, tent,
//! exponential, logistic (whole and trimmed to an interval), the standard normal (by its
//! inverse CDF, and as a pair by Box–Muller), and the tent and truncated Gaussian pixel
//! filters (pbrt-v4's `SampleLinear`, `SampleTent`, `SampleExponential`,
//! `SampleLogistic`, `SampleTrimmedLogistic`, `SampleNormal`, `SampleTwoNormal`).
//!
//! The conventions are in the `sampling` module docs ("One-dimensional shapes").
//!
//! ```
//! use pathmath::glam::Vec2;
//! use pathmath::sampling::{Exponential, Warp};
//!
//! let e = Exponential::new(2.0).unwrap();
//! let p = e.sample(Vec2::new(0.5, 0.3));
//! // The median of an exponential of rate a is ln 2 / a; the density there is a/2.
//! assert!((p.x - std::f32::consts::LN_2 / 2.0).abs() < 1e-6 && p.y == 0.3);
//! assert!((e.pdf(p) - 1.0).abs() < 1e-6);
//! assert!((e.invert(p).unwrap() - Vec2::new(0.5, 0.3)).length() < 1e-6);
//! ```

use std::f64::consts::TAU;

use glam::Vec2;

use super::{Domain, Warp};

/// The smallest and largest `u` the unbounded samplers use (see the module docs).
const U_MIN: f32 = 1.0 / 33_554_432.0; // 2⁻²⁵
const U_MAX: f32 = 1.0 - 1.0 / 16_777_216.0; // 1 − 2⁻²⁴, the largest f32 below 1

fn rectangle(lo: f32, hi: f32) -> Domain {
    Domain::Rectangle {
        min: Vec2::new(lo, 0.0),
        max: Vec2::new(hi, 1.0),
    }
}

/// The density `∝ (1 − x) a + x b` on `[0, 1]`, for `a, b ≥ 0`, `a + b > 0` (pbrt-v4's
/// `SampleLinear`).
///
/// `p(x) = 2 ((1 − x) a + x b) / (a + b)`, `F(x) = x ((2 − x) a + x b) / (a + b)`.
/// `F(x) = u` is the quadratic `(b − a) x²/2 + a x − u (a + b)/2 = 0`, whose root in
/// `[0, 1]`, rationalised so that it neither divides by `b − a` nor cancels when `a ≈ b`,
/// is `x = u (a + b) / (a + √((1 − u) a² + u b²))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linear {
    a: f32,
    b: f32,
}

impl Linear {
    /// The density with values proportional to `a` at 0 and `b` at 1; `None` unless both
    /// are finite, ≥ 0 and not both 0.
    #[must_use]
    pub fn new(a: f32, b: f32) -> Option<Linear> {
        (a >= 0.0 && b >= 0.0 && a + b > 0.0 && (a + b).is_finite()).then_some(Linear { a, b })
    }

    /// The point for `u ∈ [0, 1]`.
    #[must_use]
    pub fn sample_1d(&self, u: f32) -> f32 {
        let (a, b, u) = (self.a as f64, self.b as f64, u.clamp(0.0, 1.0) as f64);
        let d = a + ((1.0 - u) * a * a + u * b * b).sqrt();
        if d == 0.0 {
            0.0
        } else {
            ((u * (a + b) / d) as f32).min(1.0)
        }
    }

    /// The density at `x` (0 outside `[0, 1]`).
    #[must_use]
    pub fn pdf_1d(&self, x: f32) -> f32 {
        if (0.0..=1.0).contains(&x) {
            2.0 * ((1.0 - x) * self.a + x * self.b) / (self.a + self.b)
        } else {
            0.0
        }
    }

    /// `F(x)`, the `u` that gives `x`.
    #[must_use]
    pub fn invert_1d(&self, x: f32) -> f32 {
        let (a, b, x) = (self.a as f64, self.b as f64, x.clamp(0.0, 1.0) as f64);
        (x * ((2.0 - x) * a + x * b) / (a + b)) as f32
    }
}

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
    /// The density with corner values `w`; `None` unless all are finite, ≥ 0, and not all 0.
    #[must_use]
    pub fn new(w: [f32; 4]) -> Option<Bilinear> {
        let sum: f32 = w.iter().sum();
        (w.iter().all(|&v| v >= 0.0) && sum > 0.0 && sum.is_finite()).then_some(Bilinear { w })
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
    /// (1,1)); `None` if a corner's area element is 0 (a degenerate corner) or not
    /// finite.
    #[must_use]
    pub fn new(
        p00: glam::DVec3,
        p10: glam::DVec3,
        p01: glam::DVec3,
        p11: glam::DVec3,
    ) -> Option<BilinearPatch> {
        let p = [p00, p10, p01, p11];
        let mut patch = BilinearPatch {
            p,
            uv: Bilinear { w: [1.0; 4] },
        };
        let w = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
            .map(|(u, v)| patch.area_element(Vec2::new(u, v)) as f32);
        patch.uv = Bilinear::new(w)?;
        w.iter().all(|&x| x > 0.0).then_some(patch)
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

/// The tent `(r − |x|)/r²` on `[−r, r]`.
///
/// `F(x) = (r + x)²/(2r²)` for `x ≤ 0` and `1 − (r − x)²/(2r²)` after, so
/// `x = −r (1 − √(2u))` for `u < ½` and `x = r (1 − √(2 (1 − u)))` after: each half is
/// the linear density of [`Linear`] on its side, written out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tent {
    radius: f32,
}

impl Tent {
    /// The tent of half-width `radius`; `None` unless it is positive and finite.
    #[must_use]
    pub fn new(radius: f32) -> Option<Tent> {
        (radius > 0.0 && radius.is_finite()).then_some(Tent { radius })
    }

    /// The point for `u ∈ [0, 1]`.
    #[must_use]
    pub fn sample_1d(&self, u: f32) -> f32 {
        let u = u.clamp(0.0, 1.0);
        if u < 0.5 {
            -self.radius * (1.0 - (2.0 * u).sqrt())
        } else {
            self.radius * (1.0 - (2.0 * (1.0 - u)).sqrt())
        }
    }

    /// The density at `x` (0 outside `[−r, r]`).
    #[must_use]
    pub fn pdf_1d(&self, x: f32) -> f32 {
        let r = self.radius;
        if x.abs() <= r {
            (r - x.abs()) / (r * r)
        } else {
            0.0
        }
    }

    /// `F(x)`.
    #[must_use]
    pub fn invert_1d(&self, x: f32) -> f32 {
        let t = 1.0 - x.abs().min(self.radius) / self.radius;
        if x <= 0.0 {
            0.5 * t * t
        } else {
            1.0 - 0.5 * t * t
        }
    }
}

/// The exponential density `a e^{−a x}` on `[0, ∞)` (free-flight distances in a
/// homogeneous medium of extinction `a`).
///
/// `F(x) = 1 − e^{−a x}`, so `x = −ln(1 − u)/a`, or, with `1 − u` as uniform as `u`,
/// `x = −ln(u)/a`, which needs no `1 − u` (that would round, and `x ≈ u/a` lose its
/// digits for small `u`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exponential {
    rate: f32,
    /// `1/rate`: a product per sample instead of a division.
    mean: f32,
}

impl Exponential {
    /// The density of rate `rate`; `None` unless it is positive and finite.
    #[must_use]
    pub fn new(rate: f32) -> Option<Exponential> {
        (rate > 0.0 && rate.is_finite()).then_some(Exponential {
            rate,
            mean: 1.0 / rate,
        })
    }

    /// The point for `u ∈ [0, 1]`: `x = −ln(u)/a`, the mirror image of `−ln(1 − u)/a` (the
    /// same density, `u` decreasing in `x`), so that no `1 − u` rounds away the digits of
    /// a small `u`; at most `17.4/a` (`u ≥ 2⁻²⁵`).
    #[must_use]
    #[inline]
    pub fn sample_1d(&self, u: f32) -> f32 {
        -ln(u.clamp(U_MIN, 1.0)) * self.mean
    }

    /// The density at `x` (0 for `x < 0`).
    #[must_use]
    pub fn pdf_1d(&self, x: f32) -> f32 {
        if x >= 0.0 {
            self.rate * (-self.rate * x).exp()
        } else {
            0.0
        }
    }

    /// The `u` that gives `x`: `e^{−a x}` (`1 − F(x)`, see [`Exponential::sample_1d`]).
    #[must_use]
    pub fn invert_1d(&self, x: f32) -> f32 {
        (-(self.rate as f64) * x.max(0.0) as f64).exp() as f32
    }
}

/// The logistic density `e^{−|x|/s} / (s (1 + e^{−|x|/s})²)` on ℝ, trimmed to
/// `[min, max]` (possibly infinite: the whole logistic). Its CDF is
/// `F(x) = 1/(1 + e^{−x/s})`, so `x = s ln(u/(1 − u))`; trimmed, `u` is first mapped to
/// `F(min) + u (F(max) − F(min))` and the density divided by `F(max) − F(min)` (pbrt-v4's
/// `SampleTrimmedLogistic`, which its hair BSDF uses for the azimuthal lobes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Logistic {
    scale: f32,
    min: f32,
    max: f32,
    /// `F(min)` and `F(max) − F(min)`, in f64.
    f_min: f64,
    mass: f64,
}

impl Logistic {
    /// The logistic of scale `scale` on `[min, max]` (`f32::NEG_INFINITY` and
    /// `f32::INFINITY` for the whole line); `None` unless the scale is positive and
    /// finite and `min < max`.
    #[must_use]
    pub fn new(scale: f32, min: f32, max: f32) -> Option<Logistic> {
        if !(scale > 0.0 && scale.is_finite() && min < max) {
            return None;
        }
        let cdf = |x: f32| 1.0 / (1.0 + (-(x as f64) / scale as f64).exp());
        let (f_min, f_max) = (cdf(min), cdf(max));
        (f_max > f_min).then_some(Logistic {
            scale,
            min,
            max,
            f_min,
            mass: f_max - f_min,
        })
    }

    /// The point for `u ∈ [0, 1]` (the whole logistic's within `17.4 s` of 0).
    #[must_use]
    pub fn sample_1d(&self, u: f32) -> f32 {
        let v =
            (self.f_min + u.clamp(0.0, 1.0) as f64 * self.mass).clamp(U_MIN as f64, U_MAX as f64);
        ((self.scale as f64 * (v / (1.0 - v)).ln()) as f32).clamp(self.min, self.max)
    }

    /// The density at `x` (0 outside `[min, max]`).
    #[must_use]
    pub fn pdf_1d(&self, x: f32) -> f32 {
        if !(self.min..=self.max).contains(&x) {
            return 0.0;
        }
        let e = (-(x.abs() as f64) / self.scale as f64).exp();
        (e / (self.scale as f64 * (1.0 + e) * (1.0 + e)) / self.mass) as f32
    }

    /// `(F(x) − F(min)) / (F(max) − F(min))`.
    #[must_use]
    pub fn invert_1d(&self, x: f32) -> f32 {
        let f = 1.0 / (1.0 + (-(x as f64) / self.scale as f64).exp());
        (((f - self.f_min) / self.mass).clamp(0.0, 1.0)) as f32
    }

    fn bounds(&self) -> (f32, f32) {
        (
            self.min.max(-18.0 * self.scale),
            self.max.min(18.0 * self.scale),
        )
    }
}

/// The normal density `e^{−(x − μ)²/(2σ²)} / (σ √(2π))`, by its inverse CDF
/// `x = μ + σ Φ⁻¹(u)` (Acklam's rational approximation in f64, relative error below
/// 1.2·10⁻⁹: far below f32's), so that stratified and low-discrepancy `u` stay
/// stratified. `Φ` itself, for the inverse, is `erfc` by a Chebyshev fit of relative
/// error below 1.2·10⁻⁷ (Numerical Recipes' `erfcc`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Normal {
    mean: f32,
    sigma: f32,
}

impl Normal {
    /// The normal of mean `mean` and standard deviation `sigma`; `None` unless `sigma` is
    /// positive and both are finite.
    #[must_use]
    pub fn new(mean: f32, sigma: f32) -> Option<Normal> {
        (sigma > 0.0 && sigma.is_finite() && mean.is_finite()).then_some(Normal { mean, sigma })
    }

    /// The point for `u ∈ [0, 1]` (within 5.5σ of the mean: `u ∈ [2⁻²⁵, 1 − 2⁻²⁴]`).
    #[must_use]
    #[inline]
    pub fn sample_1d(&self, u: f32) -> f32 {
        (self.mean as f64 + self.sigma as f64 * inverse_normal_cdf(u.clamp(U_MIN, U_MAX) as f64))
            as f32
    }

    /// The density at `x`.
    #[must_use]
    pub fn pdf_1d(&self, x: f32) -> f32 {
        let z = (x as f64 - self.mean as f64) / self.sigma as f64;
        ((-0.5 * z * z).exp() / (self.sigma as f64 * TAU.sqrt())) as f32
    }

    /// `Φ((x − μ)/σ)`.
    #[must_use]
    pub fn invert_1d(&self, x: f32) -> f32 {
        normal_cdf((x as f64 - self.mean as f64) / self.sigma as f64) as f32
    }
}

/// `ln x` for a positive normal f32, by a table and a short series (the shape of the
/// logarithms in libm's newer `logf`, derived here on its own): write `x = z 2^k` with
/// `z ∈ [√½, √2)`, split that range into 32 pieces by the top five bits of `z`'s mantissa
/// (counted from `√½`), and take for piece `i` a centre `c_i`; then
/// `ln x = k ln 2 + ln c_i + ln(1 + r)`, `r = z/c_i − 1`, and `|r| ≤ 0.0153` on every
/// piece, so `ln(1 + r) ≈ r − r²/2 + r³/3 − r⁴/4` leaves at most `|r|⁵/5 < 1.7·10⁻¹⁰`.
/// The piece holding 1 takes `c = 1` exactly, so that near 1, where `ln x ≈ x − 1` is
/// small, the result is `ln(1 + r)` itself, good relative to its own size (`r⁴/5`). In
/// f64 the rest rounds far below f32's half ulp, `2⁻²⁴ ≈ 6·10⁻⁸`, which sets the error:
/// relative error below 10⁻⁷ (the tests compare it with f64 over [2⁻²⁶, 2²⁰] and on every
/// f32 near 1). It stands in for the standard library's `ln`, which calls into libm
/// (the book's appendix has the side-by-side figures; `cargo bench --bench sampling`).
#[inline]
fn ln(x: f32) -> f32 {
    // Subtracting the bits of √½ carries into the exponent field exactly when z ≥ √½ (no
    // compare, no branch); k taken back out of the bits leaves z.
    let bits = x.to_bits() as i32;
    let t = bits - LN_OFFSET as i32;
    let k = t >> 23;
    let (inv_c, ln_c) = LN_TABLE[((t >> 18) & 31) as usize];
    let r = f32::from_bits((bits - (k << 23)) as u32) as f64 * inv_c - 1.0;
    let r2 = r * r;
    let series = r + r2 * ((-0.5 + r * (1.0 / 3.0)) + r2 * -0.25);
    (series + ln_c + k as f64 * std::f64::consts::LN_2) as f32
}

/// The bits of `√½`, where `z`'s range starts.
const LN_OFFSET: u32 = std::f32::consts::FRAC_1_SQRT_2.to_bits();

/// `(1/c_i, ln c_i)` for the 32 pieces of [`ln`]: `c_i` the middle of piece `i` (`1` for
/// the piece that holds 1). Written out (a static computed on first use costs an atomic
/// load per call); the tests compute it again from this definition.
#[rustfmt::skip]
const LN_TABLE: [(f64, f64); 32] = [
    (1.398759333036249, -0.33558565303371185),
    (1.3688424402433355, -0.31396544855304265),
    (1.3401784842015225, -0.2928028022581805),
    (1.3126903687542872, -0.2720787478263524),
    (1.286307195828913, -0.2517754742942342),
    (1.2609636548459893, -0.23187623408206903),
    (1.2365994829154008, -0.21236525999199377),
    (1.2131589864262005, -0.19322769014990374),
    (1.1905906160356021, -0.17444949999569553),
    (1.168846588230409, -0.1560174405422489),
    (1.1478825476137289, -0.13791898222230176),
    (1.1276572648940153, -0.12014226372711144),
    (1.108132366249247, -0.10267604531369112),
    (1.0892720903282362, -0.08550966612029393),
    (1.071043069651504, -0.06863300508420796),
    (1.053414133600477, -0.052036445103094235),
    (1.0363561305479347, -0.03571084012210544),
    (1.019841766994596, -0.01964748486476008),
    (1.0, 0.0),
    (0.9769550583166589, 0.02331462767325837),
    (0.9480123865544338, 0.05338771082678482),
    (0.9207352484218954, 0.08258274504851856),
    (0.8949838977521934, 0.11094955220745913),
    (0.8706337968454578, 0.1385338304411567),
    (0.847573602360182, 0.16537759705577312),
    (0.8257034630276926, 0.19151957351681329),
    (0.8049335742841404, 0.2169955213854575),
    (0.7851829456921732, 0.2418385365149263),
    (0.7663783454791112, 0.2660793075796842),
    (0.7484533931933687, 0.2897463440038478),
    (0.7313477767828209, 0.312866177534947),
    (0.7150065746345681, 0.3354635410373037),
];

/// `Φ(z) = erfc(−z/√2)/2`.
fn normal_cdf(z: f64) -> f64 {
    0.5 * erfc(-z / std::f64::consts::SQRT_2)
}

/// `erfc(x)` with relative error below 1.2·10⁻⁷ everywhere (Numerical Recipes, `erfcc`).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

/// `Φ⁻¹(p)` for `p ∈ (0, 1)` (Acklam 2003: rational fits in the centre and the tails).
#[inline]
fn inverse_normal_cdf(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let tail = |q: f64| {
        let q = (-2.0 * q.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < 0.024_25 {
        tail(p)
    } else if p > 1.0 - 0.024_25 {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// A pair of independent standard normal deviates by Box and Muller's transform: a
/// radius with `r²/2` exponential, `r = √(−2 ln u₀)` ([`Exponential`]'s), and a uniform
/// angle `φ = 2π u₁`. Its density on the plane is `e^{−|p|²/2}/(2π)`: polar coordinates
/// give `dA = r dr dφ`, and `|du₀| = r e^{−r²/2} dr`, `du₁ = dφ/(2π)`. It has an inverse,
/// `u₀ = e^{−|p|²/2}`, `u₁ = atan2(p_y, p_x)/2π` (pbrt-v4's `SampleTwoNormal` offers
/// none). `u₀` is clamped at `2⁻²⁵`, so `|p| ≤ 5.9`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TwoNormal;

impl Warp for TwoNormal {
    type Point = Vec2;
    #[inline]
    fn sample(&self, u: Vec2) -> Vec2 {
        let r = (2.0
            * Exponential {
                rate: 1.0,
                mean: 1.0,
            }
            .sample_1d(u.x))
        .sqrt();
        let (s, c) = super::sincos_turns(u.y.clamp(0.0, 1.0));
        Vec2::new(r * c, r * s)
    }
    fn pdf(&self, p: Vec2) -> f32 {
        ((-0.5 * p.as_dvec2().length_squared()).exp() / TAU) as f32
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        let q = p.as_dvec2();
        let phi = q.y.atan2(q.x) / TAU;
        let u1 = if phi < 0.0 { phi + 1.0 } else { phi };
        Some(Vec2::new(
            (-0.5 * q.length_squared()).exp() as f32,
            (u1 as f32).min(1.0),
        ))
    }
    fn domain(&self) -> Domain {
        Domain::Rectangle {
            min: Vec2::splat(-6.0),
            max: Vec2::splat(6.0),
        }
    }
}

/// The 1-D samplers as warps lifted to the plane: the point `(x, u.y)`.
macro_rules! lifted {
    ($t:ty, |$s:ident| $bounds:expr) => {
        impl Warp for $t {
            type Point = Vec2;
            fn sample(&self, u: Vec2) -> Vec2 {
                Vec2::new(self.sample_1d(u.x), u.y)
            }
            fn pdf(&self, p: Vec2) -> f32 {
                if (0.0..=1.0).contains(&p.y) {
                    self.pdf_1d(p.x)
                } else {
                    0.0
                }
            }
            fn invert(&self, p: Vec2) -> Option<Vec2> {
                Some(Vec2::new(self.invert_1d(p.x), p.y))
            }
            fn domain(&self) -> Domain {
                let $s = self;
                let (lo, hi) = $bounds;
                rectangle(lo, hi)
            }
        }
    };
}

lifted!(Linear, |_s| (0.0, 1.0));
lifted!(Tent, |s| (-s.radius, s.radius));
lifted!(Exponential, |s| (0.0, 17.5 / s.rate));
lifted!(Logistic, |s| s.bounds());
lifted!(Normal, |s| (s.mean - 6.0 * s.sigma, s.mean + 6.0 * s.sigma));

/// A pixel filter that is sampled exactly: `sample` gives an offset from the pixel's
/// centre with density `pdf = f / ∫f`, so a camera sample's filter weight `f/pdf` is the
/// constant `∫f` and the pixel's estimate is a plain mean (chapter 1.6). Offsets are in
/// pixels, on [`Domain::Rectangle`] `[−r, r]²`.
///
/// * [`PixelFilter::tent`]: `f = (1 − |x|/r_x)(1 − |y|/r_y)`, the separable tent, each
///   axis by [`Tent`]; `∫f = r_x r_y`.
/// * [`PixelFilter::gaussian`]: `f = e^{−(x² + y²)/(2σ²)}` truncated to the square of
///   half-width r, each axis a normal trimmed to `[−r, r]` by its inverse CDF:
///   `x = σ Φ⁻¹(Φ(−r/σ) + u (Φ(r/σ) − Φ(−r/σ)))`; `∫f = 2π σ² (2Φ(r/σ) − 1)²`. (pbrt-v4's
///   Gaussian subtracts `e^{−r²/(2σ²)}` so that it reaches 0 at the radius; this one is
///   the truncated Gaussian itself, whose step at the radius is 1.1 % of its peak at
///   r = 3σ.)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelFilter {
    kind: FilterKind,
    radius: Vec2,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum FilterKind {
    Tent,
    /// σ, and `Φ(−r/σ)`, `Φ(r/σ) − Φ(−r/σ)` per axis.
    Gaussian {
        sigma: f32,
        lo: [f64; 2],
        mass: [f64; 2],
    },
}

impl PixelFilter {
    /// The separable tent of half-widths `radius` (pixels); `None` unless both are
    /// positive and finite.
    #[must_use]
    pub fn tent(radius: Vec2) -> Option<PixelFilter> {
        (radius.min_element() > 0.0 && radius.is_finite()).then_some(PixelFilter {
            kind: FilterKind::Tent,
            radius,
        })
    }

    /// The Gaussian of standard deviation `sigma` truncated to `[−r, r]²`; `None` unless
    /// both are positive and finite.
    #[must_use]
    pub fn gaussian(sigma: f32, radius: Vec2) -> Option<PixelFilter> {
        if !(sigma > 0.0 && sigma.is_finite() && radius.min_element() > 0.0 && radius.is_finite()) {
            return None;
        }
        let axis = |r: f32| {
            let lo = normal_cdf(-(r as f64) / sigma as f64);
            (lo, 1.0 - 2.0 * lo)
        };
        let (x, y) = (axis(radius.x), axis(radius.y));
        Some(PixelFilter {
            kind: FilterKind::Gaussian {
                sigma,
                lo: [x.0, y.0],
                mass: [x.1, y.1],
            },
            radius,
        })
    }

    /// The filter's value at the offset `p` (1 at the centre, 0 outside its square).
    #[must_use]
    pub fn eval(&self, p: Vec2) -> f32 {
        if p.x.abs() > self.radius.x || p.y.abs() > self.radius.y {
            return 0.0;
        }
        match self.kind {
            FilterKind::Tent => {
                (1.0 - p.x.abs() / self.radius.x) * (1.0 - p.y.abs() / self.radius.y)
            }
            FilterKind::Gaussian { sigma, .. } => {
                (-(p.length_squared() as f64) / (2.0 * sigma as f64 * sigma as f64)).exp() as f32
            }
        }
    }

    /// `∫f` over the plane: what `f/pdf` is for every sample.
    #[must_use]
    pub fn integral(&self) -> f64 {
        match self.kind {
            FilterKind::Tent => self.radius.x as f64 * self.radius.y as f64,
            FilterKind::Gaussian { sigma, mass, .. } => {
                TAU * (sigma as f64).powi(2) * mass[0] * mass[1]
            }
        }
    }

    /// The radius (half-widths) in pixels.
    #[must_use]
    pub fn radius(&self) -> Vec2 {
        self.radius
    }
}

impl Warp for PixelFilter {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        let axis = |k: usize, u: f32, r: f32| match self.kind {
            FilterKind::Tent => Tent { radius: r }.sample_1d(u),
            FilterKind::Gaussian { sigma, lo, mass } => {
                let v =
                    (lo[k] + u.clamp(0.0, 1.0) as f64 * mass[k]).clamp(U_MIN as f64, U_MAX as f64);
                ((sigma as f64 * inverse_normal_cdf(v)) as f32).clamp(-r, r)
            }
        };
        Vec2::new(axis(0, u.x, self.radius.x), axis(1, u.y, self.radius.y))
    }
    fn pdf(&self, p: Vec2) -> f32 {
        (self.eval(p) as f64 / self.integral()) as f32
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        let axis = |k: usize, x: f32, r: f32| match self.kind {
            FilterKind::Tent => Tent { radius: r }.invert_1d(x),
            FilterKind::Gaussian { sigma, lo, mass } => {
                (((normal_cdf(x as f64 / sigma as f64) - lo[k]) / mass[k]).clamp(0.0, 1.0)) as f32
            }
        };
        Some(Vec2::new(
            axis(0, p.x, self.radius.x),
            axis(1, p.y, self.radius.y),
        ))
    }
    fn domain(&self) -> Domain {
        Domain::Rectangle {
            min: -self.radius,
            max: self.radius,
        }
    }
}

/// The Mitchell–Netravali cubic (1988) at `x`, a 1-D pixel-filter kernel on `[−2, 2]`
/// with parameters `B`, `C` (`B = C = 1/3` is their recommendation): piecewise cubic,
/// `C¹`, integrating to 1 for every `B, C`, with negative lobes for `1 < |x| < 2` when
/// `C > 0`. Not a density: sample it with [`TabulatedFilter`].
#[must_use]
pub fn mitchell_netravali(x: f32, b: f32, c: f32) -> f32 {
    let x = x.abs();
    let k = if x < 1.0 {
        (12.0 - 9.0 * b - 6.0 * c) * x * x * x
            + (-18.0 + 12.0 * b + 6.0 * c) * x * x
            + (6.0 - 2.0 * b)
    } else if x < 2.0 {
        (-b - 6.0 * c) * x * x * x
            + (6.0 * b + 30.0 * c) * x * x
            + (-12.0 * b - 48.0 * c) * x
            + (8.0 * b + 24.0 * c)
    } else {
        0.0
    };
    k / 6.0
}

/// Any pixel filter, negative lobes included, sampled through a table of `|f|` (pbrt-v4's
/// `FilterSampler`): offsets on `[−r, r]²` with the piecewise-constant density of `|f|` at
/// the cells' centres ([`Distribution2D`](super::Distribution2D)), each with the weight
/// `f(p)/pdf(p)`, so that `E[weight · g(p)] = ∫ f g` for any `g` — the camera sample's
/// contribution to its pixel is its radiance times the weight. Unlike [`PixelFilter`]'s
/// exact sampling the weights vary (and change sign in a negative lobe), by as much as
/// `f` varies inside a cell of the table.
///
/// ```
/// use pathmath::glam::Vec2;
/// use pathmath::sampling::{TabulatedFilter, mitchell_netravali};
///
/// // A separable Mitchell–Netravali filter (B = C = 1/3), radius 2, which dips below 0.
/// let mitchell = |x: f32| mitchell_netravali(x, 1.0 / 3.0, 1.0 / 3.0);
/// let f = TabulatedFilter::new(move |p: Vec2| mitchell(p.x) * mitchell(p.y), Vec2::splat(2.0), (64, 64)).unwrap();
/// let s = f.sample(Vec2::new(0.3, 0.8));
/// assert!(s.weight.is_finite() && s.offset.abs().max_element() <= 2.0);
/// ```
pub struct TabulatedFilter<F> {
    f: F,
    radius: Vec2,
    table: super::Distribution2D,
    /// `∫|f|` over the table, by the midpoint rule.
    abs_integral: f64,
}

/// An offset drawn from a [`TabulatedFilter`] and its weight `f/pdf`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterSample {
    /// The offset from the pixel's centre, in pixels.
    pub offset: Vec2,
    /// `f(offset)/pdf(offset)`.
    pub weight: f32,
}

impl<F: Fn(Vec2) -> f32> TabulatedFilter<F> {
    /// The filter `f` on `[−radius, radius]²`, tabulated at the centres of
    /// `resolution = (columns, rows)` cells.
    ///
    /// # Errors
    ///
    /// [`DistributionError`](super::DistributionError) from the table: a non-finite
    /// value of `f`, a zero resolution, or `f` zero at every cell centre.
    pub fn new(
        f: F,
        radius: Vec2,
        (w, h): (usize, usize),
    ) -> Result<TabulatedFilter<F>, super::DistributionError> {
        if !(radius.min_element() > 0.0 && radius.is_finite()) {
            return Err(super::DistributionError::Empty);
        }
        let centre = |i: usize, n: usize, r: f32| ((i as f32 + 0.5) / n as f32 * 2.0 - 1.0) * r;
        let values: Vec<f32> = (0..w * h)
            .map(|k| {
                f(Vec2::new(
                    centre(k % w, w, radius.x),
                    centre(k / w, h, radius.y),
                ))
                .abs()
            })
            .collect();
        let table = super::Distribution2D::new(&values, w, h)?;
        let abs_integral =
            values.iter().map(|&v| v as f64).sum::<f64>() * 4.0 * radius.x as f64 * radius.y as f64
                / (w * h) as f64;
        if !(abs_integral > 0.0) {
            return Err(super::DistributionError::AllZero);
        }
        Ok(TabulatedFilter {
            f,
            radius,
            table,
            abs_integral,
        })
    }

    /// An offset for `u ∈ [0, 1]²` and its weight `f/pdf`.
    #[must_use]
    pub fn sample(&self, u: Vec2) -> FilterSample {
        let (s, pdf) = self.table.sample_with_pdf(u);
        let offset = (s * 2.0 - Vec2::ONE) * self.radius;
        let pdf = pdf / (4.0 * self.radius.x * self.radius.y);
        FilterSample {
            offset,
            weight: if pdf > 0.0 {
                (self.f)(offset) / pdf
            } else {
                0.0
            },
        }
    }

    /// The filter's value at `p` (0 outside its square).
    #[must_use]
    pub fn eval(&self, p: Vec2) -> f32 {
        if p.abs().cmple(self.radius).all() {
            (self.f)(p)
        } else {
            0.0
        }
    }

    /// `∫|f|` of the tabulated `|f|` (the midpoint rule on the table's cells).
    #[must_use]
    pub fn abs_integral(&self) -> f64 {
        self.abs_integral
    }
}

impl<F: Fn(Vec2) -> f32> Warp for TabulatedFilter<F> {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        TabulatedFilter::sample(self, u).offset
    }
    fn pdf(&self, p: Vec2) -> f32 {
        if !p.abs().cmple(self.radius).all() {
            return 0.0;
        }
        self.table.pdf((p / self.radius + Vec2::ONE) * 0.5) / (4.0 * self.radius.x * self.radius.y)
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        self.table.invert((p / self.radius + Vec2::ONE) * 0.5)
    }
    fn domain(&self) -> Domain {
        Domain::Rectangle {
            min: -self.radius,
            max: self.radius,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table of [`ln`] is its definition: piece `i` spans the f32s from `√½`'s bits
    /// plus `i·2¹⁸` to plus `(i + 1)·2¹⁸`, its centre is their midpoint (1 for the piece
    /// that holds 1), and the entries are `1/c` and `ln c` to 2 f64 ulps (another
    /// platform's `ln` may round the last bit the other way).
    #[test]
    fn the_logarithms_table_is_its_definition() {
        for (i, &(inv_c, ln_c)) in LN_TABLE.iter().enumerate() {
            let edge = |i: u32| f32::from_bits(LN_OFFSET + (i << 18)) as f64;
            let (lo, hi) = (edge(i as u32), edge(i as u32 + 1));
            let c = if (lo..hi).contains(&1.0) {
                1.0
            } else {
                0.5 * (lo + hi)
            };
            let ulps =
                |a: f64, b: f64| (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE));
            assert!(
                ulps(inv_c, 1.0 / c) <= 2.0
                    && (ln_c - c.ln()).abs() <= 2.0 * f64::EPSILON * c.ln().abs(),
                "piece {i}"
            );
        }
    }

    /// `ln` against f64's on 2²⁰ points spread geometrically over [2⁻²⁶, 2²⁰] and on every
    /// f32 in [1 − 2⁻¹⁰, 1 + 2⁻⁹] (where `ln x ≈ x − 1` is small): relative error ≤ 10⁻⁷,
    /// the f32 rounding of the result (≤ 2⁻²⁴ ≈ 6·10⁻⁸) plus the series' remainder
    /// (≤ 1.7·10⁻¹⁰ absolute, at most 2.2·10⁻⁸ of a result ≥ 0.0079 off the piece of 1, and
    /// `r⁴/5 ≤ 3.7·10⁻⁹` of it on that piece). A dropped `r⁴` term fails (by up to 1.7·10⁻⁶).
    #[test]
    fn the_fast_logarithm_is_good_to_a_few_ulps() {
        let check = |x: f32| {
            let (got, want) = (ln(x) as f64, (x as f64).ln());
            let err = if want == 0.0 {
                got.abs()
            } else {
                (got / want - 1.0).abs()
            };
            assert!(
                err.is_finite() && err <= 1e-7,
                "ln({x:e}) = {got:e}, f64 gives {want:e}"
            );
        };
        for k in 0..1 << 20 {
            check(2f32.powf(-26.0 + 46.0 * k as f32 / (1 << 20) as f32));
        }
        let (mut x, hi) = (1.0 - 2f32.powi(-10), 1.0 + 2f32.powi(-9));
        while x <= hi {
            check(x);
            x = f32::from_bits(x.to_bits() + 1);
        }
    }

    /// `erfc` against values of `erfc` to 10 digits (Abramowitz and Stegun, table 7.1, and
    /// `erfc(3) = 2.209049700·10⁻⁵`), relative error ≤ 1.2·10⁻⁷ as its fit promises; and
    /// `Φ⁻¹(Φ(z)) = z` over [−5, 5] to 10⁻⁶ (`Φ⁻¹` is good to 10⁻⁹, so this checks the two
    /// against each other where either is wrong by more than the fit).
    #[test]
    fn the_normal_cdf_and_its_inverse_agree_with_tables_and_each_other() {
        for (x, want) in [
            (0.0, 1.0),
            (0.5, 0.479_500_122_2),
            (1.0, 0.157_299_207_1),
            (2.0, 4.677_734_981e-3),
            (3.0, 2.209_049_700e-5),
            (-1.0, 1.842_700_792_9),
        ] {
            let got = erfc(x);
            assert!(
                (got / want - 1.0).abs() <= 1.2e-7,
                "erfc({x}) = {got}, want {want}"
            );
        }
        for k in -50..=50 {
            let z = k as f64 / 10.0;
            let back = inverse_normal_cdf(normal_cdf(z));
            assert!((back - z).abs() < 1e-6 * z.abs().max(1.0), "{z} -> {back}");
        }
    }
}
