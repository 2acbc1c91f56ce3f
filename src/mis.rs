//! §1.4 — Multiple importance sampling (Veach & Guibas 1995; Veach's thesis, ch. 9):
//! weighting heuristics for any number of strategies, and the one- and multi-sample MIS
//! estimators.
//!
//! # Which spelling
//!
//! | weights of … | call | |
//! |---|---|---|
//! | two strategies, balance or power (β = 2), in a renderer's hot loop | [`balance_heuristic`], [`power_heuristic`] | f32 pdfs |
//! | any strategies, any heuristic | [`Heuristic::weight`]`(i, &[(n, pdf), …])` | f32 pdfs |
//! | the same, two strategies | [`Heuristic::weight2`] | f32 pdfs |
//! | an estimator that keeps its densities in f64 | [`Heuristic::weight64`] | f64 pdfs |
//!
//! All compute in f64 and agree to rounding (`tests/mis.rs`); `power_heuristic` is the
//! one written out for speed.
//!
//! With strategies `pᵢ` taking `nᵢ` samples each, the **multi-sample estimator**
//!
//! ```text
//! F = Σᵢ (1/nᵢ) Σⱼ wᵢ(Xᵢⱼ) f(Xᵢⱼ) / pᵢ(Xᵢⱼ),      Xᵢⱼ ~ pᵢ
//! ```
//!
//! has expectation `Σᵢ ∫ wᵢ f = ∫ f Σᵢ wᵢ`: it is unbiased whenever the weights sum to 1
//! wherever `f ≠ 0`, and `wᵢ = 0` wherever `pᵢ = 0` (a strategy cannot be trusted where
//! it never samples). The heuristics below all satisfy both at every input, and write
//! `qᵢ = nᵢ pᵢ` for a strategy's sample density.
//!
//! # Robustness
//!
//! Renderers feed these functions pdfs of 0 (a light behind the surface), of `+∞` (a
//! delta lobe, which must take all the weight) and of extreme magnitude (10⁻³⁰ … 10³⁰
//! in f32, where `q²` under- or overflows). Every heuristic here works with ratios
//! `qⱼ/qᵢ` in f64, so it never forms `0/0` or `∞/∞`: it returns a weight in `[0, 1]`,
//! never NaN. (pbrt-v4's `PowerHeuristic` returns 1 when `f²` overflows, even if `g` is
//! as large; here both get ½ when they are equal.)
//!
//! A pdf that is not a number ≥ 0 — NaN, negative, −∞ — is a caller's bug: debug builds
//! stop at a `debug_assert!`; release builds count it as a density of 0, as if that
//! strategy could not produce the point, so it gets the weight 0 and the valid strategies
//! share 1 among themselves (`tests/mis.rs` checks every heuristic in release). The
//! estimate is then that of the valid strategies alone: no NaN reaches the image, and no
//! weight outside [0, 1].

use alloc::{vec, vec::Vec};

use glam::Vec2;

use crate::estimate::{Estimate, RunningStats};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use crate::sampling::Warp;

/// A weighting rule for MIS (Veach 1997, §9.2).
///
/// ```
/// use pathmath::mis::Heuristic;
///
/// // Three strategies, one sample each, with densities 1, 2 and 0 at a point.
/// let s = [(1, 1.0), (1, 2.0), (1, 0.0)];
/// let w: Vec<f32> = (0..3).map(|i| Heuristic::Power(2.0).weight(i, &s)).collect();
/// // 1/5 and 4/5, computed in f64 and rounded to f32 (6·10⁻⁸).
/// assert!((w[0] - 0.2).abs() < 1e-6 && (w[1] - 0.8).abs() < 1e-6 && w[2] == 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Heuristic {
    /// `wᵢ = qᵢ / Σ qⱼ`: within `(1/minᵢ nᵢ − 1/Σ nᵢ) μ²` of the best possible variance
    /// among non-negative weightings (Veach's Theorem 9.2).
    Balance,
    /// `wᵢ = qᵢ^β / Σ qⱼ^β` (β = 2 is Veach's choice): sharpens the balance heuristic
    /// towards the strategy that dominates, which helps when one pdf is much larger
    /// where the integrand is large (a glossy lobe against a small light).
    Power(f64),
    /// `wᵢ = 1` for the strategy with the largest `qᵢ`, else 0 (ties share equally).
    Maximum,
    /// `wᵢ = qᵢ / Σ_{q ≥ α q_max} q` for `qᵢ ≥ α q_max`, else 0 (α ∈ [0, 1]).
    Cutoff(f64),
}

/// Strategy `i`'s sample density `n p` as an f64, checked: a NaN or negative pdf is
/// asserted in debug builds and counts as 0 in release builds (see the module docs).
#[inline]
fn density(n: u32, pdf: f64) -> f64 {
    debug_assert!(pdf >= 0.0, "MIS: a pdf must be >= 0 (got {pdf})");
    if n == 0 || pdf.is_nan() || pdf < 0.0 {
        0.0
    } else {
        n as f64 * pdf
    }
}

impl Heuristic {
    /// The weight of strategy `i` among `strategies = [(nⱼ, pⱼ)]`, in f64: in `[0, 1]`,
    /// 0 where `pᵢ = 0`, and summing to 1 over `i` wherever some `qⱼ > 0` (to rounding).
    /// All `qⱼ = 0`: every weight is 0 (no strategy can produce the point). A NaN or
    /// negative `pⱼ` counts as 0 in release builds (module docs).
    pub fn weight64(&self, i: usize, strategies: &[(u32, f64)]) -> f64 {
        let qi = density(strategies[i].0, strategies[i].1);
        if qi == 0.0 {
            return 0.0;
        }
        let q = |j: usize| density(strategies[j].0, strategies[j].1);
        // Infinite densities (deltas) take everything, shared equally among themselves.
        let infinite = (0..strategies.len())
            .filter(|&j| q(j) == f64::INFINITY)
            .count();
        if infinite > 0 {
            return if qi == f64::INFINITY {
                1.0 / infinite as f64
            } else {
                0.0
            };
        }
        match *self {
            Heuristic::Balance => 1.0 / (0..strategies.len()).map(|j| q(j) / qi).sum::<f64>(),
            Heuristic::Power(beta) => {
                debug_assert!(beta > 0.0, "power heuristic: beta must be > 0");
                // Σⱼ (qⱼ/qᵢ)^β ≥ 1 (the j = i term); powf of a huge ratio gives ∞ and a
                // weight of 0, of a tiny one 0: no overflow can produce NaN.
                // β = 2 (Veach's choice, `power_heuristic`) squares: `powf` costs a libm
                // call, 5 % of a path tracer's time.
                let pow = |r: f64| if beta == 2.0 { r * r } else { r.powf(beta) };
                1.0 / (0..strategies.len()).map(|j| pow(q(j) / qi)).sum::<f64>()
            }
            Heuristic::Maximum => {
                let max = (0..strategies.len()).map(q).fold(0.0, f64::max);
                if qi < max {
                    0.0
                } else {
                    1.0 / (0..strategies.len()).filter(|&j| q(j) == max).count() as f64
                }
            }
            Heuristic::Cutoff(alpha) => {
                debug_assert!(
                    (0.0..=1.0).contains(&alpha),
                    "cutoff heuristic: alpha must be in [0, 1]"
                );
                let max = (0..strategies.len()).map(q).fold(0.0, f64::max);
                let threshold = alpha * max;
                if qi < threshold {
                    return 0.0;
                }
                1.0 / (0..strategies.len())
                    .map(q)
                    .filter(|&qj| qj >= threshold)
                    .map(|qj| qj / qi)
                    .sum::<f64>()
            }
        }
    }

    /// [`Heuristic::weight64`] for f32 pdfs, as f32. Up to 8 strategies are converted on
    /// the stack; more (rare) in a temporary vector.
    #[must_use]
    pub fn weight(&self, i: usize, strategies: &[(u32, f32)]) -> f32 {
        let mut buf = [(0u32, 0.0f64); 8];
        if strategies.len() <= buf.len() {
            for (b, &(n, p)) in buf.iter_mut().zip(strategies) {
                *b = (n, p as f64);
            }
            return self.weight64(i, &buf[..strategies.len()]) as f32;
        }
        let s: Vec<(u32, f64)> = strategies.iter().map(|&(n, p)| (n, p as f64)).collect();
        self.weight64(i, &s) as f32
    }

    /// The weight of the first of two strategies, `f` against `g`.
    #[inline]
    #[must_use]
    pub fn weight2(&self, nf: u32, f_pdf: f32, ng: u32, g_pdf: f32) -> f32 {
        self.weight64(0, &[(nf, f_pdf as f64), (ng, g_pdf as f64)]) as f32
    }
}

/// Balance heuristic for two strategies: `nf·f / (nf·f + ng·g)`, robust at 0, ∞ and
/// extreme magnitudes; a NaN or negative pdf is asserted in debug builds and counts as 0
/// in release builds (see the module docs).
#[inline]
#[must_use]
pub fn balance_heuristic(nf: u32, f_pdf: f32, ng: u32, g_pdf: f32) -> f32 {
    Heuristic::Balance.weight2(nf, f_pdf, ng, g_pdf)
}

/// Power heuristic with β = 2 for two strategies: `(nf f)² / ((nf f)² + (ng g)²)`.
///
/// The path tracer's hot path (every light sample and every BSDF hit on a light): written
/// out for two strategies as `1 / (1 + r²)` with `r = ng g / (nf f)`, in f64, with the
/// general form's cases — 0 where `f` is 0, an infinite density (a delta) taking
/// everything or sharing a tie, a NaN or negative pdf counting as 0 in release builds —
/// so that it equals `Heuristic::Power(2.0).weight2` (`tests/mis.rs` checks it), at a
/// tenth of its instructions.
#[inline]
#[must_use]
pub fn power_heuristic(nf: u32, f_pdf: f32, ng: u32, g_pdf: f32) -> f32 {
    let (f, g) = (density(nf, f_pdf as f64), density(ng, g_pdf as f64));
    if f == 0.0 {
        return 0.0;
    }
    if f == f64::INFINITY || g == f64::INFINITY {
        return if f < g {
            0.0
        } else if f > g {
            1.0
        } else {
            0.5
        };
    }
    let r = g / f;
    (1.0 / (1.0 + r * r)) as f32
}

/// Power heuristic with exponent `beta > 0` (β = 1 is the balance heuristic, β → ∞ the
/// maximum heuristic).
#[deprecated(
    since = "0.2.0",
    note = "use mis::Heuristic::Power(beta).weight2(nf, f_pdf, ng, g_pdf)"
)]
#[inline]
#[must_use]
pub fn power_heuristic_beta(nf: u32, f_pdf: f32, ng: u32, g_pdf: f32, beta: f32) -> f32 {
    Heuristic::Power(beta as f64).weight2(nf, f_pdf, ng, g_pdf)
}

/// Maximum heuristic for two strategies: 1 if `nf f > ng g`, 0 if less, ½ on a tie.
#[deprecated(
    since = "0.2.0",
    note = "use mis::Heuristic::Maximum.weight2(nf, f_pdf, ng, g_pdf)"
)]
#[inline]
#[must_use]
pub fn maximum_heuristic(nf: u32, f_pdf: f32, ng: u32, g_pdf: f32) -> f32 {
    Heuristic::Maximum.weight2(nf, f_pdf, ng, g_pdf)
}

/// Cutoff heuristic for two strategies with threshold `alpha ∈ [0, 1]`.
#[deprecated(
    since = "0.2.0",
    note = "use mis::Heuristic::Cutoff(alpha).weight2(nf, f_pdf, ng, g_pdf)"
)]
#[inline]
#[must_use]
pub fn cutoff_heuristic(nf: u32, f_pdf: f32, ng: u32, g_pdf: f32, alpha: f32) -> f32 {
    Heuristic::Cutoff(alpha as f64).weight2(nf, f_pdf, ng, g_pdf)
}

/// The multi-sample MIS estimate of `∫ f` over a common domain: strategy `i` is a
/// [`Warp`] drawing `counts[i]` samples per repetition; each repetition's estimate
/// `F = Σᵢ (1/nᵢ) Σⱼ wᵢ f / pᵢ` becomes one value of the returned statistics, over
/// `repetitions` repetitions. `uniforms` supplies the `u` of every sample (an RNG, a
/// sequence). Every warp's pdf must be over the same measure.
///
/// A sample whose own pdf is 0 (possible on a support's boundary) contributes 0.
pub fn multi_sample<P: Copy>(
    strategies: &[&dyn Warp<Point = P>],
    counts: &[u32],
    heuristic: Heuristic,
    f: impl Fn(P) -> f64,
    repetitions: u64,
    mut uniforms: impl FnMut() -> Vec2,
) -> Estimate {
    assert_eq!(
        strategies.len(),
        counts.len(),
        "multi_sample: one count per strategy"
    );
    let mut stats = RunningStats::new();
    let mut pdfs = vec![(0u32, 0.0f64); strategies.len()];
    for _ in 0..repetitions {
        let mut total = 0.0f64;
        for (i, s) in strategies.iter().enumerate() {
            let mut sum = 0.0f64;
            for _ in 0..counts[i] {
                let x = s.sample(uniforms());
                for (k, t) in strategies.iter().enumerate() {
                    pdfs[k] = (counts[k], t.pdf(x) as f64);
                }
                let pi = pdfs[i].1;
                if pi > 0.0 {
                    sum += heuristic.weight64(i, &pdfs) * f(x) / pi;
                }
            }
            if counts[i] > 0 {
                total += sum / counts[i] as f64;
            }
        }
        stats.push(total);
    }
    stats.estimate()
}

/// The one-sample MIS estimate (Veach §9.2.4): each sample first picks strategy `i` with
/// probability `cᵢ` (using `pick ∈ [0, 1)`), draws `X ~ pᵢ`, and scores
/// `wᵢ(X) f(X) / (cᵢ pᵢ(X))`; with the balance heuristic over `cᵢ pᵢ` that is
/// `f / Σⱼ cⱼ pⱼ`, the estimator of sampling from the mixture. `samples` values.
///
/// # Panics
///
/// If `probabilities` does not match `strategies`, or is not a distribution (each
/// ≥ 0, summing to 1 within 1e-6).
pub fn one_sample<P: Copy>(
    strategies: &[&dyn Warp<Point = P>],
    probabilities: &[f64],
    heuristic: Heuristic,
    f: impl Fn(P) -> f64,
    samples: u64,
    mut uniforms: impl FnMut() -> (f64, Vec2),
) -> Estimate {
    assert_eq!(
        strategies.len(),
        probabilities.len(),
        "one_sample: one probability per strategy"
    );
    assert!(
        probabilities.iter().all(|&c| c >= 0.0)
            && (probabilities.iter().sum::<f64>() - 1.0).abs() <= 1e-6,
        "one_sample: probabilities must be >= 0 and sum to 1"
    );
    let mut stats = RunningStats::new();
    // Weights over cᵢ pᵢ: the "counts" are the selection probabilities, passed as
    // densities of one sample each.
    let mut dens = vec![(1u32, 0.0f64); strategies.len()];
    for _ in 0..samples {
        let (pick, u) = uniforms();
        let mut acc = 0.0;
        let mut i = strategies.len() - 1;
        for (k, &c) in probabilities.iter().enumerate() {
            acc += c;
            if pick < acc && c > 0.0 {
                i = k;
                break;
            }
        }
        let x = strategies[i].sample(u);
        for (k, t) in strategies.iter().enumerate() {
            dens[k] = (1, probabilities[k] * t.pdf(x) as f64);
        }
        let v = if dens[i].1 > 0.0 {
            heuristic.weight64(i, &dens) * f(x) / dens[i].1
        } else {
            0.0
        };
        stats.push(v);
    }
    stats.estimate()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_of_the_two_strategy_forms() {
        assert_eq!(balance_heuristic(1, 0.0, 1, 0.0), 0.0);
        assert_eq!(balance_heuristic(1, 0.0, 1, 2.0), 0.0);
        assert_eq!(balance_heuristic(1, 2.0, 1, 0.0), 1.0);
        assert_eq!(power_heuristic(1, f32::INFINITY, 1, 5.0), 1.0);
        assert_eq!(power_heuristic(1, 5.0, 1, f32::INFINITY), 0.0);
        assert_eq!(power_heuristic(1, f32::INFINITY, 1, f32::INFINITY), 0.5);
        // (1e30)² overflows f32: pbrt-v4 returns 1 here; the true weight is ½.
        assert_eq!(power_heuristic(1, 1e30, 1, 1e30), 0.5);
        assert_eq!(power_heuristic(1, 1e-30, 1, 1e-30), 0.5);
        assert_eq!(balance_heuristic(3, 1.0, 1, 1.0), 0.75);
        assert_eq!(power_heuristic(3, 1.0, 1, 1.0), 0.9);
        assert_eq!(Heuristic::Maximum.weight2(1, 2.0, 1, 2.0), 0.5);
        assert_eq!(Heuristic::Cutoff(0.1).weight2(1, 1.0, 1, 0.05), 1.0);
        assert_eq!(
            Heuristic::Power(1.0).weight2(1, 2.0, 1, 1.0),
            balance_heuristic(1, 2.0, 1, 1.0)
        );
        // The deprecated spellings are the same functions.
        #[allow(deprecated)]
        let old = (
            maximum_heuristic(1, 2.0, 1, 2.0),
            cutoff_heuristic(1, 1.0, 1, 0.05, 0.1),
            power_heuristic_beta(1, 2.0, 1, 1.0, 1.0),
        );
        assert_eq!(old, (0.5, 1.0, balance_heuristic(1, 2.0, 1, 1.0)));
        // Zero samples from a strategy: it has no weight.
        assert_eq!(balance_heuristic(0, 1.0, 1, 1.0), 0.0);
    }
}
