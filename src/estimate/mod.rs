//! §1.4 — Monte Carlo estimators and their statistics: Welford's running mean and
//! variance, estimates with standard errors and Student-t confidence intervals.
//!
//! A Monte Carlo estimate of `I = ∫ f` from N independent samples `Xᵢ ~ p` is the mean
//! of `Yᵢ = f(Xᵢ)/p(Xᵢ)`; it is unbiased wherever `p > 0` covers `f ≠ 0`, its variance
//! is `Var Y / N`, and its standard error `σ/√N` is what every reported figure carries.

mod convergence;
mod student_t;

pub use convergence::*;

#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use core::fmt;

/// Welford's online mean and variance, in f64, mergeable (Chan et al.'s parallel update),
/// so that per-thread or per-tile statistics combine exactly as if accumulated in one
/// pass.
///
/// # Derivation
///
/// With `M₂ = Σ (xᵢ − x̄)²`, adding `x` to `n` values moves the mean by `δ/(n+1)`,
/// `δ = x − x̄`, and adds `δ (x − x̄_new)` to `M₂`: no catastrophic cancellation, unlike
/// `Σx² − (Σx)²/n`, which loses every digit when the mean is large against the spread.
/// Two sets `(n_a, x̄_a, M₂a)`, `(n_b, x̄_b, M₂b)` merge into
/// `M₂ = M₂a + M₂b + δ² n_a n_b / n` with `δ = x̄_b − x̄_a`.
///
/// ```
/// use pathmath::estimate::RunningStats;
///
/// let s: RunningStats = [1.0, 2.0, 3.0, 4.0].into_iter().collect();
/// assert_eq!((s.count(), s.mean()), (4, 2.5));
/// assert!((s.variance() - 5.0 / 3.0).abs() < 1e-12); // the unbiased sample variance
/// let (lo, hi) = s.confidence_interval(0.95);
/// assert!(lo < 2.5 && 2.5 < hi);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunningStats {
    n: u64,
    mean: f64,
    m2: f64,
}

impl RunningStats {
    /// No values yet.
    #[must_use]
    pub fn new() -> RunningStats {
        RunningStats::default()
    }

    /// Adds one value. A NaN is the caller's bug and is `debug_assert!`ed; it would
    /// poison every later figure.
    #[inline]
    pub fn push(&mut self, x: f64) {
        debug_assert!(!x.is_nan(), "RunningStats::push: NaN");
        self.n += 1;
        let delta = x - self.mean;
        self.mean += delta / self.n as f64;
        self.m2 += delta * (x - self.mean);
    }

    /// The statistics of both sets together.
    #[must_use]
    pub fn merge(&self, other: &RunningStats) -> RunningStats {
        if self.n == 0 {
            return *other;
        }
        if other.n == 0 {
            return *self;
        }
        let n = self.n + other.n;
        let delta = other.mean - self.mean;
        let mean = self.mean + delta * (other.n as f64 / n as f64);
        let m2 = self.m2 + other.m2 + delta * delta * (self.n as f64 * other.n as f64 / n as f64);
        RunningStats { n, mean, m2 }
    }

    /// Number of values.
    #[must_use]
    pub fn count(&self) -> u64 {
        self.n
    }

    /// The mean (0 for no values).
    #[must_use]
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// The unbiased sample variance `M₂/(n − 1)` (0 for fewer than two values).
    #[must_use]
    pub fn variance(&self) -> f64 {
        if self.n < 2 {
            0.0
        } else {
            self.m2 / (self.n - 1) as f64
        }
    }

    /// The standard error of the mean, `√(variance/n)`.
    #[must_use]
    pub fn standard_error(&self) -> f64 {
        if self.n < 2 {
            f64::INFINITY
        } else {
            (self.variance() / self.n as f64).sqrt()
        }
    }

    /// The two-sided confidence interval for the mean at `level` (e.g. 0.95), from the
    /// Student-t quantile with `n − 1` degrees of freedom: `x̄ ± t · SE`. Infinite for
    /// fewer than two values.
    ///
    /// # Panics
    ///
    /// If `level` is not in (0, 1).
    #[must_use]
    pub fn confidence_interval(&self, level: f64) -> (f64, f64) {
        assert!(
            level > 0.0 && level < 1.0,
            "confidence level must be in (0, 1), got {level}"
        );
        if self.n < 2 {
            return (f64::NEG_INFINITY, f64::INFINITY);
        }
        let t = student_t::quantile(0.5 + 0.5 * level, (self.n - 1) as f64);
        let half = t * self.standard_error();
        (self.mean - half, self.mean + half)
    }

    /// The summary of these statistics.
    #[must_use]
    pub fn estimate(&self) -> Estimate {
        Estimate {
            mean: self.mean(),
            variance: self.variance(),
            standard_error: self.standard_error(),
            interval: self.confidence_interval(0.95),
            count: self.n,
        }
    }
}

impl FromIterator<f64> for RunningStats {
    fn from_iter<I: IntoIterator<Item = f64>>(iter: I) -> RunningStats {
        let mut s = RunningStats::new();
        for x in iter {
            s.push(x);
        }
        s
    }
}

/// A Monte Carlo estimate: the mean of N per-sample estimates, their variance, the
/// standard error of the mean and its 95 % Student-t interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The estimate (mean of the per-sample values).
    pub mean: f64,
    /// Variance of one per-sample value (unbiased).
    pub variance: f64,
    /// `√(variance / count)`.
    pub standard_error: f64,
    /// The 95 % confidence interval of the mean.
    pub interval: (f64, f64),
    /// Number of per-sample values.
    pub count: u64,
}

impl Estimate {
    /// How many standard errors the estimate lies from `truth` (signed).
    #[must_use]
    pub fn sigmas_from(&self, truth: f64) -> f64 {
        (self.mean - truth) / self.standard_error
    }
}

impl fmt::Display for Estimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{:.6} ± {:.2e} (variance {:.4e}, n = {})",
            self.mean, self.standard_error, self.variance, self.count
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welford_beats_the_textbook_formula_at_a_large_offset() {
        // Values 1e9 + {0, 1, 2, 3}: variance 5/3. The one-pass Σx² formula in f64 has
        // 1e18-sized terms whose difference is ~5: every digit is gone.
        let xs = [0.0, 1.0, 2.0, 3.0].map(|d| 1e9 + d);
        let s: RunningStats = xs.iter().copied().collect();
        assert!((s.variance() - 5.0 / 3.0).abs() < 1e-6, "{}", s.variance());
        let n = xs.len() as f64;
        let naive = (xs.iter().map(|x| x * x).sum::<f64>() - xs.iter().sum::<f64>().powi(2) / n)
            / (n - 1.0);
        assert!(
            (naive - 5.0 / 3.0).abs() > 1e-3,
            "the naive formula was expected to fail here: {naive}"
        );
        assert_eq!(RunningStats::new().standard_error(), f64::INFINITY);
    }
}
