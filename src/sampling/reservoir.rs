//! §1.4 — Weighted reservoir sampling and resampled importance sampling (RIS; Talbot,
//! Cline and Egbert 2005), the core of ReSTIR's many-light sampling. The derivations are
//! on [`Reservoir`].

use glam::Vec2;

use super::Warp;

/// A weighted reservoir of one sample: the kept candidate, the sum of the weights offered
/// and how many were.
///
/// # The reservoir
///
/// A stream of candidates `x₁, x₂, …` with weights `w_i ≥ 0` arrives one at a time; keep
/// one. [`Reservoir::update`] replaces the kept candidate by `x_i` with probability
/// `w_i / Σ_{j ≤ i} w_j`. By induction the kept one is `x_i` with probability
/// `w_i / Σ_j w_j` after the whole stream: if that holds after `i − 1`, candidate `k < i`
/// survives step `i` with probability `1 − w_i/W_i`, and
/// `(w_k/W_{i−1})(W_{i−1}/W_i) = w_k/W_i`. One number per candidate, no storage.
///
/// # Resampled importance sampling
///
/// To sample a target `p̂` that can be evaluated but not sampled (the unshadowed light
/// a shading point receives from each of a thousand lights) and need not be normalised,
/// draw `M` candidates from a source density `p` that can be sampled, weight each by
/// `w = p̂(x)/p(x)`, and keep one by the reservoir. The kept `y` is *not* distributed as
/// `p̂/∫p̂`; its density tends to it as M grows, with a relative error of
/// `δ(y) ≈ (c² + 1 − w(y)/Z)/M` to first order, where `Z = ∫p̂ = E_p[w]` and
/// `c² = Var_p[w]/Z²` (`E[1/R]` for the ratio `R = (w(y) + Σ_{M−1} w_j)/(M Z)`, expanded
/// about its mean: `1/E[R] + Var R/E[R]³`). So the target's pdf must not be used as the
/// sample's density. What makes RIS exact is the **unbiased contribution weight**
///
/// `W = (1/p̂(y)) · (1/M) Σ_j w_j`,
///
/// for which `E[f(y) W] = ∫ f` for every `f` that is 0 where `p̂` is (Talbot's proof:
/// `E[f(y)W | x₁…x_M] = Σ_k (w_k/Σw) f(x_k) Σw/(M p̂(x_k)) = (1/M) Σ_k f(x_k)/p(x_k)`,
/// an average of M importance-sampling estimates). `W` is what a renderer multiplies a
/// light sample's contribution by, in place of `1/pdf`.
///
/// ```
/// use pathmath::sampling::Reservoir;
///
/// // Keep one of three candidates in proportion to its weight.
/// let mut r = Reservoir::new();
/// for (k, (x, w)) in [(10u32, 1.0f32), (20, 3.0), (30, 0.0)].into_iter().enumerate() {
///     r.update(x, w, [0.9, 0.5, 0.1][k]);
/// }
/// // 10 is kept (u = 0.9 ≥ 1/1), then replaced by 20 (u = 0.5 < 3/4); 30 has no weight.
/// assert_eq!(r.sample(), Some(20));
/// assert_eq!((r.weight_sum(), r.count()), (4.0, 3));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reservoir<T> {
    sample: Option<T>,
    weight_sum: f64,
    count: u32,
}

impl<T: Copy> Default for Reservoir<T> {
    fn default() -> Reservoir<T> {
        Reservoir::new()
    }
}

impl<T: Copy> Reservoir<T> {
    /// An empty reservoir.
    #[must_use]
    pub fn new() -> Reservoir<T> {
        Reservoir {
            sample: None,
            weight_sum: 0.0,
            count: 0,
        }
    }

    /// Offers `x` with weight `w` (≥ 0 and finite; anything else counts as 0), with
    /// `u ∈ [0, 1)` deciding: `x` replaces the kept candidate if `u < w / Σw`, the sum
    /// including `w`. Returns whether it did.
    pub fn update(&mut self, x: T, w: f32, u: f32) -> bool {
        self.count += 1;
        let w = if w > 0.0 && w.is_finite() {
            w as f64
        } else {
            return false;
        };
        self.weight_sum += w;
        let keep = (u as f64) < w / self.weight_sum;
        if keep {
            self.sample = Some(x);
        }
        keep
    }

    /// The kept candidate (`None` while every weight offered was 0).
    #[must_use]
    pub fn sample(&self) -> Option<T> {
        self.sample
    }

    /// `Σ w` over the candidates offered.
    #[must_use]
    pub fn weight_sum(&self) -> f64 {
        self.weight_sum
    }

    /// How many candidates were offered (M), zero weights included.
    #[must_use]
    pub fn count(&self) -> u32 {
        self.count
    }

    /// Merges `other` into this reservoir, with `u ∈ [0, 1)` deciding: afterwards it holds
    /// one candidate of the union of both streams, each with probability
    /// `w_k / (Σw + Σw')`, and `Σw + Σw'` and `M + M'` — as if every candidate of
    /// `other` had been offered here. Both reservoirs must weight their candidates for the
    /// same target `p̂` (temporal reuse at one pixel, streams split across threads);
    /// [`Reservoir::merge_retargeted`] takes a reservoir built for another target (a
    /// neighbouring pixel's). Returns whether `other`'s candidate was kept.
    ///
    /// # Derivation
    ///
    /// `other` enters as **one candidate**, its kept `y'`, with the weight `Σw'` of its
    /// whole stream: kept if `u < Σw' / (Σw + Σw')`. A candidate `x_k` of this stream was
    /// held with probability `w_k/Σw` and survives with `1 − Σw'/(Σw + Σw') =
    /// Σw/(Σw + Σw')`, so it ends up kept with probability `w_k/(Σw + Σw')`; a candidate
    /// `x'_j` of `other` was held there with probability `w'_j/Σw'` and is taken with
    /// `Σw'/(Σw + Σw')`: `w'_j/(Σw + Σw')`. Every candidate of the union is kept in
    /// proportion to its weight, exactly as by one reservoir over both streams — so
    /// merges compose in any order and grouping, and the contribution weight
    /// `W = (Σw + Σw')/((M + M') p̂(y))` is RIS's over all `M + M'` candidates (Bitterli
    /// et al. 2020, Algorithm 4, where each reservoir's weight is `p̂(y') W' M'`, which is
    /// `Σw'` when the targets agree; Wyman et al. 2023, *A Gentle Introduction to
    /// ReSTIR*, §3). Weighting `other` by its count `M'` instead, or keeping its sample
    /// half the time, breaks the proportion unless the streams' mean weights happen to be
    /// equal (`tests/reservoir.rs` shows both fail).
    ///
    /// # Panics
    ///
    /// If `M + M'` overflows a `u32`. Temporal reuse that merges each frame's reservoir
    /// into the last one's doubles M every frame; ReSTIR caps the history (M ≤ 20 times a
    /// frame's candidates, scaling `Σw` by the same factor) long before that.
    pub fn merge(&mut self, other: &Reservoir<T>, u: f32) -> bool {
        self.merge_weighted(other, other.weight_sum, u)
    }

    /// [`Reservoir::merge`] for a reservoir `other` whose weights were computed for
    /// another target `p̂'` (a neighbour's in ReSTIR's spatial reuse): its candidate `y'`
    /// enters with the weight `p̂(y') W' M' = Σw' · p̂(y')/p̂'(y')`, where `target_here` is
    /// `p̂(y')`, this reservoir's target at `other`'s sample, and `target_there` is
    /// `p̂'(y')`, the one `other`'s weights used (Bitterli et al. 2020, Algorithm 4). With
    /// equal targets it is [`Reservoir::merge`]. A `target_there` that is not > 0 (or a
    /// ratio that is not finite) counts `other`'s candidates but gives them no weight.
    ///
    /// Reusing a neighbour's sample this way is unbiased only where `p̂' > 0` wherever
    /// `p̂ > 0` (the neighbour could have produced every sample this pixel can use);
    /// otherwise the merged `W` is biased low, and ReSTIR's MIS or pairwise weights are
    /// needed (Wyman et al. 2023, §5). Returns whether `other`'s candidate was kept.
    ///
    /// # Panics
    ///
    /// As [`Reservoir::merge`].
    pub fn merge_retargeted(
        &mut self,
        other: &Reservoir<T>,
        target_here: f32,
        target_there: f32,
        u: f32,
    ) -> bool {
        let ratio = target_here as f64 / target_there as f64;
        let w = if target_there > 0.0 && ratio >= 0.0 && ratio.is_finite() {
            other.weight_sum * ratio
        } else {
            0.0
        };
        self.merge_weighted(other, w, u)
    }

    /// `other`'s candidate offered with weight `w` (its stream's weight, reweighted) and
    /// its count added.
    fn merge_weighted(&mut self, other: &Reservoir<T>, w: f64, u: f32) -> bool {
        self.count = self.count.checked_add(other.count).unwrap_or_else(|| {
            panic!(
                "Reservoir::merge: M = {} + {} overflows a u32; cap the history (see merge)",
                self.count, other.count
            )
        });
        let Some(y) = other.sample else {
            return false;
        };
        if !(w > 0.0 && w.is_finite()) {
            return false;
        }
        self.weight_sum += w;
        let keep = (u as f64) < w / self.weight_sum;
        if keep {
            self.sample = Some(y);
        }
        keep
    }

    /// RIS's unbiased contribution weight for a kept sample whose target value is
    /// `target` (`p̂(y)`): `W = Σw / (M p̂(y))`; 0 when nothing is kept.
    #[must_use]
    pub fn contribution_weight(&self, target: f32) -> f32 {
        if self.sample.is_none() || target.is_nan() || target <= 0.0 {
            return 0.0;
        }
        (self.weight_sum / (self.count as f64 * target as f64)) as f32
    }
}

/// A sample by resampled importance sampling and its unbiased contribution weight `W`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RisSample<P> {
    /// The kept candidate.
    pub point: P,
    /// `p̂(point)`.
    pub target: f32,
    /// The unbiased contribution weight `Σw / (M p̂)`: use `f(point) · weight` as the
    /// estimate of `∫ f`, never `f / (p̂/∫p̂)`.
    pub weight: f32,
}

/// RIS (see [`Reservoir`]): one candidate per `u` of `candidates`, drawn from
/// `source`, weighted by `target(x) / source.pdf(x)`, and kept by a [`Reservoir`] whose
/// decisions come from `choices` (one per candidate). `None` when every candidate has
/// target 0.
///
/// # Panics
///
/// If `choices` runs out before `candidates` or goes on after it: M is the number of
/// candidates, and a missing decision would silently make it smaller.
///
/// ```
/// use pathmath::glam::Vec2;
/// use pathmath::sampling::{UniformDiskConcentric, resample};
///
/// // On the unit disk, resample uniform candidates towards p̂ = x² (unnormalised).
/// let target = |p: Vec2| p.x * p.x;
/// let us = (0..32).map(|k| Vec2::new((k as f32 + 0.5) / 32.0, 0.37));
/// let choices = (0..32).map(|k| ((k * 7 + 3) % 32) as f32 / 32.0);
/// let s = resample(&UniformDiskConcentric, target, us, choices).unwrap();
/// // The contribution weight is Σw / (M p̂(y)): positive, finite.
/// assert!(s.weight > 0.0 && s.weight.is_finite() && s.target == target(s.point));
/// ```
pub fn resample<W: Warp>(
    source: &W,
    target: impl Fn(W::Point) -> f32,
    candidates: impl IntoIterator<Item = Vec2>,
    choices: impl IntoIterator<Item = f32>,
) -> Option<RisSample<W::Point>> {
    let mut r = Reservoir::new();
    let mut kept_target = 0.0;
    let (mut candidates, mut choices) = (candidates.into_iter(), choices.into_iter());
    loop {
        let (u, c) = match (candidates.next(), choices.next()) {
            (Some(u), Some(c)) => (u, c),
            (None, None) => break,
            (u, _) => panic!(
                "resample: one choice per candidate, but the {} ran out after {} of them",
                if u.is_none() { "candidates" } else { "choices" },
                r.count()
            ),
        };
        let x = source.sample(u);
        let (t, p) = (target(x), source.pdf(x));
        let w = if p > 0.0 { t / p } else { 0.0 };
        if r.update(x, w, c) {
            kept_target = t;
        }
    }
    let point = r.sample()?;
    Some(RisSample {
        point,
        target: kept_target,
        weight: r.contribution_weight(kept_target),
    })
}
