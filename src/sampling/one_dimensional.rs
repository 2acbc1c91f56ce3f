//! §1.4 — One-dimensional densities, each by its inverse CDF: linear, tent, exponential,
//! logistic (whole and trimmed to an interval), and the normal (by its inverse CDF, and
//! as a pair by Box–Muller) (pbrt-v4's `SampleLinear`, `SampleTent`, `SampleExponential`,
//! `SampleLogistic`, `SampleTrimmedLogistic`, `SampleNormal`, `SampleTwoNormal`). The
//! pixel filters built from them are in `filter.rs`, the bilinear densities built from
//! [`Linear`] in `bilinear.rs`.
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

use core::f64::consts::TAU;

use glam::Vec2;

use super::parameter::{Check, ParameterError};
use super::special::{inverse_normal_cdf, ln, normal_cdf};
use super::{Domain, Warp, unit_interval, unit_square};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

/// The smallest and largest `u` the unbounded samplers use (see the module docs).
pub(super) const U_MIN: f32 = 1.0 / 33_554_432.0; // 2⁻²⁵
pub(super) const U_MAX: f32 = 1.0 - 1.0 / 16_777_216.0; // 1 − 2⁻²⁴, the largest f32 below 1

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
    pub(super) a: f32,
    pub(super) b: f32,
}

impl Linear {
    /// The density with values proportional to `a` at 0 and `b` at 1.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] unless both are finite and ≥ 0, and their sum finite and > 0.
    pub fn new(a: f32, b: f32) -> Result<Linear, ParameterError> {
        let check = Check {
            constructor: "Linear::new",
        };
        check.non_negative("a", a)?;
        check.non_negative("b", b)?;
        check.that(
            a + b > 0.0 && (a + b).is_finite(),
            "a + b",
            a + b,
            "finite and > 0 (a and b not both 0)",
        )?;
        Ok(Linear { a, b })
    }

    /// The point for `u ∈ [0, 1]`.
    #[must_use]
    pub fn sample_1d(&self, u: f32) -> f32 {
        let (a, b, u) = (self.a as f64, self.b as f64, unit_interval(u) as f64);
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

/// The tent `(r − |x|)/r²` on `[−r, r]`.
///
/// `F(x) = (r + x)²/(2r²)` for `x ≤ 0` and `1 − (r − x)²/(2r²)` after, so
/// `x = −r (1 − √(2u))` for `u < ½` and `x = r (1 − √(2 (1 − u)))` after: each half is
/// the linear density of [`Linear`] on its side, written out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tent {
    pub(super) radius: f32,
}

impl Tent {
    /// The tent of half-width `radius`.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] unless `radius` is finite and > 0.
    pub fn new(radius: f32) -> Result<Tent, ParameterError> {
        let radius = Check {
            constructor: "Tent::new",
        }
        .positive("radius", radius)?;
        Ok(Tent { radius })
    }

    /// The point for `u ∈ [0, 1]`.
    #[must_use]
    pub fn sample_1d(&self, u: f32) -> f32 {
        let u = unit_interval(u);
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
    /// The density of rate `rate`.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] unless `rate` is finite and > 0.
    pub fn new(rate: f32) -> Result<Exponential, ParameterError> {
        let rate = Check {
            constructor: "Exponential::new",
        }
        .positive("rate", rate)?;
        Ok(Exponential {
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
        -ln(unit_interval(u).max(U_MIN)) * self.mean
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
    /// `f32::INFINITY` for the whole line).
    ///
    /// # Errors
    ///
    /// [`ParameterError`] unless the scale is finite and > 0, neither end is NaN,
    /// `min < max`, and the interval holds a probability that f64 can tell from 0
    /// (`F(max) > F(min)`: not an interval far out in one tail).
    pub fn new(scale: f32, min: f32, max: f32) -> Result<Logistic, ParameterError> {
        let check = Check {
            constructor: "Logistic::new",
        };
        check.positive("scale", scale)?;
        check.that(!min.is_nan(), "min", min, "a number (±∞ for no bound)")?;
        check.that(!max.is_nan(), "max", max, "a number (±∞ for no bound)")?;
        check.that(min < max, "max", max, "greater than min")?;
        let cdf = |x: f32| 1.0 / (1.0 + (-(x as f64) / scale as f64).exp());
        let (f_min, f_max) = (cdf(min), cdf(max));
        check.that(
            f_max > f_min,
            "max",
            max,
            "far enough from min that F(max) − F(min) > 0 in f64 (the interval is too far \
             in a tail for its scale)",
        )?;
        Ok(Logistic {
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
            (self.f_min + unit_interval(u) as f64 * self.mass).clamp(U_MIN as f64, U_MAX as f64);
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
    /// The normal of mean `mean` and standard deviation `sigma`.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] unless `mean` is finite and `sigma` finite and > 0.
    pub fn new(mean: f32, sigma: f32) -> Result<Normal, ParameterError> {
        let check = Check {
            constructor: "Normal::new",
        };
        check.finite("mean", mean)?;
        check.positive("sigma", sigma)?;
        Ok(Normal { mean, sigma })
    }

    /// The point for `u ∈ [0, 1]` (within 5.5σ of the mean: `u ∈ [2⁻²⁵, 1 − 2⁻²⁴]`).
    #[must_use]
    #[inline]
    pub fn sample_1d(&self, u: f32) -> f32 {
        (self.mean as f64
            + self.sigma as f64 * inverse_normal_cdf(unit_interval(u).clamp(U_MIN, U_MAX) as f64))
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
        let u = unit_square(u);
        let r = (2.0
            * Exponential {
                rate: 1.0,
                mean: 1.0,
            }
            .sample_1d(u.x))
        .sqrt();
        let (s, c) = super::sincos_turns(u.y);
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
                let u = unit_square(u);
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
