//! Estimators over a [`Sampler`] and convergence studies: how fast the error falls.

use alloc::{boxed::Box, vec, vec::Vec};

use glam::Vec2;

use super::{Estimate, RunningStats};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use crate::sampling::Warp;
use crate::sequence::Sampler;

/// The plain Monte Carlo estimate of `∫_{[0,1]²} f` from samples `0..n` of `stream`:
/// the mean of `f(uᵢ)`, with its statistics. (For a low-discrepancy sampler the samples
/// are not independent and the reported standard error is not the error of the mean;
/// repeat over seeds — [`ConvergenceStudy`] — to measure it.)
pub fn monte_carlo(
    sampler: &mut dyn Sampler,
    stream: u32,
    n: u32,
    f: impl Fn(Vec2) -> f64,
) -> Estimate {
    let mut s = RunningStats::new();
    for i in 0..n {
        sampler.start(stream, i);
        s.push(f(sampler.next_2d()));
    }
    s.estimate()
}

/// The importance-sampled estimate of `∫ f` over a warp's domain: the mean of
/// `f(x)/p(x)` for `x = warp.sample(u)`, `u` from the sampler. A sample where the pdf is
/// 0 (only possible on the support's boundary) contributes 0.
pub fn importance<P: Copy>(
    sampler: &mut dyn Sampler,
    stream: u32,
    n: u32,
    warp: &dyn Warp<Point = P>,
    f: impl Fn(P) -> f64,
) -> Estimate {
    let mut s = RunningStats::new();
    for i in 0..n {
        sampler.start(stream, i);
        let x = warp.sample(sampler.next_2d());
        let p = warp.pdf(x) as f64;
        s.push(if p > 0.0 { f(x) / p } else { 0.0 });
    }
    s.estimate()
}

/// A least-squares line `y = a + b x` with the standard error of its slope.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineFit {
    /// Intercept.
    pub intercept: f64,
    /// Slope.
    pub slope: f64,
    /// Standard error of the slope, from the residuals (n − 2 degrees of freedom).
    pub slope_error: f64,
}

/// Ordinary least squares through `(x, y)` points (at least 3, with distinct x).
///
/// # Panics
///
/// With fewer than 3 points.
#[must_use]
pub fn fit_line(points: &[(f64, f64)]) -> LineFit {
    assert!(points.len() >= 3, "fit_line: need at least 3 points");
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let rss: f64 = points
        .iter()
        .map(|p| (p.1 - intercept - slope * p.0).powi(2))
        .sum();
    LineFit {
        intercept,
        slope,
        slope_error: (rss / (n - 2.0) / sxx).sqrt(),
    }
}

/// A convergence study: for an integrand on `[0, 1]²` with a known integral, the RMSE of
/// a sampler's estimate at `N = 2^m` over `R` independent randomisations (seeds), and the
/// slope of `log RMSE` against `log N`.
///
/// The estimates for one seed at all N come from one run of `2^m_max` samples (the
/// prefix means), as a renderer progressively refining a pixel would see them.
#[derive(Clone, Debug)]
pub struct ConvergenceStudy {
    /// `(N, RMSE)` for `N = 2^m_min … 2^m_max`.
    pub rmse: Vec<(u32, f64)>,
    /// The fit of `log₂ RMSE = a + b log₂ N`: `b` is the convergence rate.
    pub fit: LineFit,
}

impl ConvergenceStudy {
    /// Runs the study: `make(seed)` builds the sampler of randomisation `seed`
    /// (`0..repetitions`), which is asked for samples `0..2^m_max` of stream 0.
    ///
    /// # Panics
    ///
    /// If `m_min > m_max`, fewer than 3 values of m, or no repetitions.
    pub fn run(
        make: &dyn Fn(u64) -> Box<dyn Sampler>,
        f: &dyn Fn(Vec2) -> f64,
        truth: f64,
        m_min: u32,
        m_max: u32,
        repetitions: u64,
    ) -> ConvergenceStudy {
        assert!(
            m_max >= m_min + 2 && repetitions > 0,
            "ConvergenceStudy: need ≥ 3 sizes and ≥ 1 repetition"
        );
        let sizes: Vec<u32> = (m_min..=m_max).map(|m| 1u32 << m).collect();
        let mut sq = vec![0.0f64; sizes.len()];
        for seed in 0..repetitions {
            let mut sampler = make(seed);
            let (mut sum, mut next) = (0.0f64, 0usize);
            for i in 0..*sizes.last().unwrap_or(&0) {
                sampler.start(0, i);
                sum += f(sampler.next_2d());
                if i + 1 == sizes[next] {
                    let err = sum / sizes[next] as f64 - truth;
                    sq[next] += err * err;
                    next += 1;
                }
            }
        }
        let rmse: Vec<(u32, f64)> = sizes
            .iter()
            .zip(&sq)
            .map(|(&n, &s)| (n, (s / repetitions as f64).sqrt()))
            .collect();
        let pts: Vec<(f64, f64)> = rmse
            .iter()
            .map(|&(n, e)| ((n as f64).log2(), e.max(1e-300).log2()))
            .collect();
        ConvergenceStudy {
            fit: fit_line(&pts),
            rmse,
        }
    }
}
