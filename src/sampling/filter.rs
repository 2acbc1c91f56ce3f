//! §1.4, §1.6 — Pixel filters: the tent and the truncated Gaussian sampled exactly
//! ([`PixelFilter`]), the Mitchell–Netravali kernel ([`mitchell_netravali`]), and any
//! filter, negative lobes included, sampled through a table with signed weights
//! ([`TabulatedFilter`], pbrt-v4's `FilterSampler`).

use alloc::vec::Vec;
use core::f64::consts::TAU;

use glam::Vec2;

use super::one_dimensional::{Tent, U_MAX, U_MIN};
use super::parameter::{Check, ParameterError};
use super::special::{inverse_normal_cdf, normal_cdf};
use super::{Domain, Warp, unit_square};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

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
    /// The separable tent of half-widths `radius` (pixels).
    ///
    /// # Errors
    ///
    /// [`ParameterError`] unless both half-widths are finite and > 0.
    pub fn tent(radius: Vec2) -> Result<PixelFilter, ParameterError> {
        check_radius("PixelFilter::tent", radius)?;
        Ok(PixelFilter {
            kind: FilterKind::Tent,
            radius,
        })
    }

    /// The Gaussian of standard deviation `sigma` truncated to `[−r, r]²`.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] unless `sigma` and both half-widths are finite and > 0.
    pub fn gaussian(sigma: f32, radius: Vec2) -> Result<PixelFilter, ParameterError> {
        Check {
            constructor: "PixelFilter::gaussian",
        }
        .positive("sigma", sigma)?;
        check_radius("PixelFilter::gaussian", radius)?;
        let axis = |r: f32| {
            let lo = normal_cdf(-(r as f64) / sigma as f64);
            (lo, 1.0 - 2.0 * lo)
        };
        let (x, y) = (axis(radius.x), axis(radius.y));
        Ok(PixelFilter {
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

/// Both half-widths of a filter finite and > 0.
fn check_radius(constructor: &'static str, radius: Vec2) -> Result<(), ParameterError> {
    let check = Check { constructor };
    check.positive("radius.x", radius.x)?;
    check.positive("radius.y", radius.y)?;
    Ok(())
}

impl Warp for PixelFilter {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        let u = unit_square(u);
        let axis = |k: usize, u: f32, r: f32| match self.kind {
            FilterKind::Tent => Tent { radius: r }.sample_1d(u),
            FilterKind::Gaussian { sigma, lo, mass } => {
                let v = (lo[k] + u as f64 * mass[k]).clamp(U_MIN as f64, U_MAX as f64);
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
    /// [`DistributionError::Parameter`](super::DistributionError::Parameter) for a
    /// half-width that is not finite and > 0; the table's
    /// [`DistributionError`](super::DistributionError) for a non-finite value of `f`, a
    /// zero resolution, or `f` zero at every cell centre.
    pub fn new(
        f: F,
        radius: Vec2,
        (w, h): (usize, usize),
    ) -> Result<TabulatedFilter<F>, super::DistributionError> {
        check_radius("TabulatedFilter::new", radius)?;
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
        if abs_integral.is_nan() || abs_integral <= 0.0 {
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
