//! §1.4 — weighted reservoir sampling and resampled importance sampling
//! (`pathmath::sampling::{Reservoir, resample}`): the reservoir keeps each candidate in
//! proportion to its weight; RIS with its unbiased contribution weight is unbiased for a
//! target that is not normalised; the density of its samples approaches the target as
//! the number of candidates M grows, at the rate the module docs derive; and an
//! estimator that takes the target for the samples' density is caught.

mod common;

use glam::Vec2;
use pathmath::sampling::{Domain, Reservoir, Warp, resample};
use pathmath::testing::{ChiSquareConfig, chi_square, chi_square_discrete};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg32;

/// The source: uniform on the unit square.
struct Uniform;

impl Warp for Uniform {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        u
    }
    fn pdf(&self, p: Vec2) -> f32 {
        if p.cmpge(Vec2::ZERO).all() && p.cmple(Vec2::ONE).all() {
            1.0
        } else {
            0.0
        }
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        Some(p)
    }
    fn domain(&self) -> Domain {
        Domain::Square
    }
}

/// The target, not normalised: `p̂(x, y) = 0.05 + x²`, `Z = ∫p̂ = 0.05 + 1/3`.
fn target(p: Vec2) -> f32 {
    0.05 + p.x * p.x
}
const Z: f64 = 0.05 + 1.0 / 3.0;

/// M uniform candidates and their M reservoir decisions from a generator seeded by `u`
/// (so that the harness's samples, each a `u`, stay independent and reproducible).
fn ris(m: usize, u: Vec2) -> Option<pathmath::sampling::RisSample<Vec2>> {
    let mut rng = Pcg32::seed_from_u64(((u.x.to_bits() as u64) << 32) | u.y.to_bits() as u64);
    let candidates: Vec<(Vec2, f32)> = (0..m)
        .map(|_| (Vec2::new(rng.random(), rng.random()), rng.random()))
        .collect();
    resample(
        &Uniform,
        target,
        candidates.iter().map(|c| c.0),
        candidates.iter().map(|c| c.1),
    )
}

/// RIS with M candidates as a warp whose pdf is the *normalised target*: χ² then measures
/// how far the samples' density is from the target.
struct Ris(usize);

impl Warp for Ris {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        ris(self.0, u).map_or(Vec2::splat(-1.0), |s| s.point)
    }
    fn pdf(&self, p: Vec2) -> f32 {
        (target(p) as f64 / Z) as f32
    }
    fn invert(&self, _: Vec2) -> Option<Vec2> {
        None
    }
    fn domain(&self) -> Domain {
        Domain::Square
    }
}

/// The reservoir keeps candidate k of a stream with probability `w_k / Σw`: a discrete χ²
/// over 10⁶ streams of seven weights spanning 10⁻³ to 7 (one of them 0, which must never
/// be kept), at α = 1 %. A reservoir that compared `u` with `w / Σ` of the weights
/// *before* this one (a common slip) keeps the late candidates far too often: χ² p = 0
/// (checked by hand).
#[test]
fn the_reservoir_keeps_each_candidate_in_proportion_to_its_weight() {
    let weights = [0.5f32, 0.0, 3.0, 1.0, 1e-3, 2.0, 7.0];
    let total: f64 = weights.iter().map(|&w| w as f64).sum();
    let pmf: Vec<f64> = weights.iter().map(|&w| w as f64 / total).collect();
    let config = ChiSquareConfig {
        seed: common::stream_seed(800),
        ..ChiSquareConfig::default()
    };
    // Each stream's generator is seeded by the harness's uniform and the stream's index:
    // an f32 uniform alone takes ~2²⁴ values, so 10⁶ streams seeded by it would repeat
    // ~3 % of their streams (birthdays) and the counts would not be independent.
    let mut stream = 0u64;
    let report = chi_square_discrete(
        |u| {
            stream += 1;
            let mut rng = Pcg32::seed_from_u64((stream << 32) | u.to_bits() as u64);
            let mut r = Reservoir::new();
            for (k, &w) in weights.iter().enumerate() {
                r.update(k, w, rng.random());
            }
            assert_eq!(r.count(), 7);
            r.sample().expect("a positive weight was offered")
        },
        &pmf,
        &config,
    );
    assert!(report.passed(), "{report}");
}

/// `E[f(y) W] = ∫ f` for RIS with its contribution weight `W = Σw/(M p̂(y))`, at M = 1,
/// 2, 4 and 16, for a target that integrates to 0.383 (not 1) and `f(x, y) = x`
/// (∫f = ½): 10⁶ samples each, within 5 standard errors, which are ≤ 1 % of ∫f
/// (asserted). And the detection case: `f(y) / (p̂(y)/Z)`, the target's normalised pdf
/// taken as the samples' density, is off by the first-order `∫ f δ`, with
/// `δ = (c² + 1 − w/Z)/M` (module docs): at M = 2 and 4 it must be more than 10
/// standard errors from ½. (It is: +10.7 % and +5.2 %; taking the unnormalised p̂ as
/// the density is off by the factor Z besides.)
#[test]
fn ris_with_its_contribution_weight_is_unbiased_and_the_target_pdf_is_not() {
    let f = |p: Vec2| p.x as f64;
    let exact = 0.5;
    let mut rng = common::rng(810);
    let estimate = |m: usize, rng: &mut rand_pcg::Pcg64, wrong: bool| {
        let n = 1_000_000;
        let (mut s, mut s2) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let u = Vec2::new(rng.random(), rng.random());
            let v = match ris(m, u) {
                Some(r) if wrong => f(r.point) / (r.target as f64 / Z),
                Some(r) => f(r.point) * r.weight as f64,
                None => 0.0,
            };
            (s, s2) = (s + v, s2 + v * v);
        }
        let mean = s / n as f64;
        (
            mean,
            ((s2 / n as f64 - mean * mean).max(0.0) / (n - 1) as f64).sqrt(),
        )
    };
    for m in [1usize, 2, 4, 16] {
        let (mean, se) = estimate(m, &mut rng, false);
        println!("M = {m}: E[f W] = {mean:.5} ± {se:.5} (∫f = {exact})");
        assert!(
            5.0 * se <= 0.01 * exact,
            "M = {m}: {mean} ± {se} cannot resolve 1 %"
        );
        assert!(
            mean.is_finite() && (mean - exact).abs() <= 5.0 * se,
            "M = {m}: E[f W] = {mean} ± {se}, ∫f = {exact}"
        );
    }
    for m in [2usize, 4] {
        let (mean, se) = estimate(m, &mut rng, true);
        println!(
            "M = {m}: E[f / p_target] = {mean:.5} ± {se:.5} ({:+.2} %)",
            100.0 * (mean / exact - 1.0)
        );
        assert!(
            mean.is_finite() && (mean - exact).abs() > 10.0 * se,
            "M = {m}: the target pdf as the density gave {mean} ± {se}: the detection case is not detected"
        );
    }
}

/// How fast the density of RIS samples approaches the normalised target. To first order
/// its relative error is `δ(y) = (c² + 1 − w(y)/Z)/M` (module docs), so a χ² test of N
/// samples against the target has the noncentrality `λ(M) = N E_t[δ²] = N K / M²`,
/// `K = E_t[(c² + 1 − w/Z)²]` under the target, which quadrature gives here (c² = 0.605,
/// K = 0.540 for this target). Then, on 16 × 16 cells (255 degrees of freedom), at
/// N = 10⁶:
/// - at `M_fail`, where `λ = 400`, the statistic is about `dof + λ = 655 ± 46`, far above
///   the 1 % critical value (≈ 310): it must fail, and its excess over the dof must be
///   within a factor 1.5 of the λ derived (so the rate is checked, not just its sign);
/// - at `M_pass = ⌈√(N K)⌉`, where `λ ≤ 1`, the samples are as good as exact for this
///   test, and it must pass at α = 1 %.
///
/// M = 1 (the source itself) fails far more.
#[test]
fn ris_approaches_the_target_at_the_derived_rate() {
    // K by the midpoint rule on 4096 columns (p̂ depends on x alone).
    let n_q = 4096;
    let xs = (0..n_q).map(|i| (i as f64 + 0.5) / n_q as f64);
    let w = |x: f64| 0.05 + x * x;
    let c2 = xs.clone().map(|x| (w(x) / Z - 1.0).powi(2)).sum::<f64>() / n_q as f64;
    let k = xs
        .map(|x| w(x) / Z * (c2 + 1.0 - w(x) / Z).powi(2))
        .sum::<f64>()
        / n_q as f64;
    let n = 1_000_000usize;
    let m_fail = ((n as f64 * k / 400.0).sqrt()).floor() as usize;
    let m_pass = ((n as f64 * k).sqrt()).ceil() as usize;
    println!("c² = {c2:.4}, K = {k:.4}: λ = 400 at M = {m_fail}, λ = 1 at M = {m_pass}");
    let config = |stream: u64| ChiSquareConfig {
        samples: n,
        resolution: 16,
        seed: common::stream_seed(stream),
        tests: 1,
        ..ChiSquareConfig::default()
    };
    // The three tests side by side on rayon, each with its own stream, as one by one.
    let (source, (small, large)) = rayon::join(
        || chi_square(&Ris(1), &config(820)),
        || {
            rayon::join(
                || chi_square(&Ris(m_fail), &config(821)),
                || chi_square(&Ris(m_pass), &config(822)),
            )
        },
    );
    assert!(
        !source.passed(),
        "M = 1 is the source, not the target: {source}"
    );
    let excess = small.statistic - small.dof as f64;
    let lambda = n as f64 * k / (m_fail * m_fail) as f64;
    println!("M = {m_fail}: {small}; excess over the dof {excess:.0}, λ derived {lambda:.0}");
    assert!(
        !small.passed() && excess > lambda / 1.5 && excess < lambda * 1.5,
        "M = {m_fail}: {small}; excess {excess:.0} against the derived λ = {lambda:.0}"
    );
    println!("M = {m_pass}: {large}");
    assert!(large.passed(), "M = {m_pass}: {large}");
}

/// One decision per candidate, or M is not what the caller thinks: `resample` with
/// fewer choices than candidates (or more) panics with the reason, in release builds
/// too. Before, the zip stopped at the shorter and M silently shrank.
#[test]
fn resample_refuses_candidates_and_choices_of_different_lengths() {
    for (m, k) in [(4usize, 3usize), (3, 4), (0, 1), (1, 0)] {
        let message = common::panic_message(|| {
            let _ = resample(
                &Uniform,
                target,
                (0..m).map(|i| Vec2::splat((i as f32 + 0.5) / 4.0)),
                (0..k).map(|_| 0.5),
            );
        });
        assert!(
            message
                .as_deref()
                .is_some_and(|s| s.contains("one choice per candidate")),
            "{m} candidates, {k} choices: {message:?}"
        );
    }
    // Equal lengths are fine, 0 of each too (nothing to keep).
    assert!(resample(&Uniform, target, [Vec2::splat(0.5)], [0.5]).is_some());
    assert!(resample(&Uniform, target, [], []).is_none());
}

/// Candidates `0..9` and their weights, split into three streams of different mean
/// weight (so that a merge that weights by counts is visibly wrong): A = {0, 1, 2}
/// (Σw = 3.5, M = 3), B = {3, 4, 5, 6} (Σw = 10.001, M = 4), C = {7, 8} (Σw = 4.25, M = 2).
const MERGE_WEIGHTS: [f32; 9] = [0.5, 0.0, 3.0, 1.0, 1e-3, 2.0, 7.0, 0.25, 4.0];
const STREAMS: [std::ops::Range<usize>; 3] = [0..3, 3..7, 7..9];

/// The three streams' reservoirs, each from its own decisions.
fn stream_reservoirs(rng: &mut Pcg32) -> [Reservoir<usize>; 3] {
    STREAMS.map(|s| {
        let mut r = Reservoir::new();
        for k in s {
            r.update(k, MERGE_WEIGHTS[k], rng.random());
        }
        r
    })
}

/// What a merge keeps, for the wrong merges built from the reservoirs' public state.
#[derive(Clone, Copy)]
struct Held {
    sample: Option<usize>,
    weight: f64,
    count: u32,
}

fn held(r: &Reservoir<usize>) -> Held {
    Held {
        sample: r.sample(),
        weight: r.weight_sum(),
        count: r.count(),
    }
}

/// Two wrong merges: `other`'s sample kept with probability `M'/(M + M')` (counts added,
/// weights ignored in the choice), and kept half the time.
fn merge_by_counts(a: Held, b: Held, u: f32) -> Held {
    let take = (u as f64) < b.count as f64 / (a.count + b.count) as f64;
    Held {
        sample: if take { b.sample } else { a.sample },
        weight: a.weight + b.weight,
        count: a.count + b.count,
    }
}

fn merge_half(a: Held, b: Held, u: f32) -> Held {
    Held {
        sample: if u < 0.5 { b.sample } else { a.sample },
        weight: a.weight + b.weight,
        count: a.count + b.count,
    }
}

/// Merged reservoirs keep each candidate of the union in proportion to its weight (the
/// derivation on `Reservoir::merge`): a discrete χ² of 10⁶ merges against
/// `w_k / Σw` over all nine candidates (one of weight 0, which must never be kept),
/// grouped `(A ⊕ B) ⊕ C` and `A ⊕ (B ⊕ C)` — two tests at α = 1 % with a Šidák
/// correction between them (0.5 % each). Each trial's generator is seeded by the
/// harness's uniform and the trial's index, as in the reservoir's own test above.
///
/// The wrong merges must fail at the same level. Only the streams' totals matter to
/// them (within a stream every merge keeps the proportions): the right probabilities of
/// A, B, C are (0.197, 0.563, 0.239); by counts `(A ⊕ B) ⊕ C` gives (0.333, 0.444,
/// 0.222), a noncentrality `λ = N Σ (q − p)²/p = 0.120 N = 1.2·10⁵` against a critical
/// value near 20 for 7 degrees of freedom; half-and-half gives (0.25, 0.25, 0.5),
/// `λ = 0.47 N`. Neither can pass by chance.
#[test]
fn merged_reservoirs_keep_each_candidate_in_proportion_to_its_weight() {
    let total: f64 = MERGE_WEIGHTS.iter().map(|&w| w as f64).sum();
    let pmf: Vec<f64> = MERGE_WEIGHTS.iter().map(|&w| w as f64 / total).collect();
    let config = |stream: u64| ChiSquareConfig {
        seed: common::stream_seed(stream),
        tests: 2,
        ..ChiSquareConfig::default()
    };
    let mut trial = 0u64;
    let mut rng_of = |u: f32| {
        trial += 1;
        Pcg32::seed_from_u64((trial << 32) | u.to_bits() as u64)
    };
    let mut right = |left_first: bool, stream: u64| {
        chi_square_discrete(
            |u| {
                let mut rng = rng_of(u);
                let [mut a, mut b, c] = stream_reservoirs(&mut rng);
                let merged = if left_first {
                    a.merge(&b, rng.random());
                    a.merge(&c, rng.random());
                    a
                } else {
                    b.merge(&c, rng.random());
                    a.merge(&b, rng.random());
                    a
                };
                assert!(merged.count() == 9 && (merged.weight_sum() - total).abs() < 1e-12);
                merged.sample().expect("a positive weight was offered")
            },
            &pmf,
            &config(stream),
        )
    };
    for (left_first, stream) in [(true, 830), (false, 831)] {
        let report = right(left_first, stream);
        println!("merge, (A ⊕ B) ⊕ C first: {left_first}: {report}");
        assert!(report.passed(), "left first: {left_first}: {report}");
    }
    let wrong = |merge: fn(Held, Held, f32) -> Held, name: &str, stream: u64| {
        let mut trial = 0u64;
        let report = chi_square_discrete(
            |u| {
                trial += 1;
                let mut rng = Pcg32::seed_from_u64((trial << 32) | u.to_bits() as u64);
                let [a, b, c] = stream_reservoirs(&mut rng);
                let ab = merge(held(&a), held(&b), rng.random());
                merge(ab, held(&c), rng.random()).sample.unwrap()
            },
            &pmf,
            &config(stream),
        );
        println!("{name}: {report}");
        assert!(!report.passed(), "the wrong merge {name} passed: {report}");
    };
    wrong(merge_by_counts, "by counts", 832);
    wrong(merge_half, "half and half", 833);
}

/// The merge's edge cases and its retargeted form, decision by decision.
#[test]
fn merging_empty_reservoirs_and_other_targets() {
    let mut a = Reservoir::new();
    a.update(1u32, 3.5, 0.0);
    let mut b = Reservoir::new();
    b.update(2u32, 10.0, 0.0);
    b.update(3u32, 0.0, 0.0);
    // An empty reservoir takes the other's sample whatever u is (u < w/w = 1).
    let mut empty = Reservoir::new();
    assert!(empty.merge(&b, 0.999_999));
    assert_eq!(
        (empty.sample(), empty.weight_sum(), empty.count()),
        (Some(2), 10.0, 2)
    );
    // Merging an empty one (or one of zero weights) keeps the sample and adds M.
    let mut zeros = Reservoir::new();
    zeros.update(9u32, 0.0, 0.0);
    let mut a2 = a;
    assert!(!a2.merge(&Reservoir::new(), 0.0) && !a2.merge(&zeros, 0.0));
    assert_eq!(
        (a2.sample(), a2.weight_sum(), a2.count()),
        (Some(1), 3.5, 2)
    );
    // The threshold: b kept when u < 10 / 13.5.
    let threshold = (10.0f64 / 13.5) as f32;
    let (mut below, mut above) = (a, a);
    assert!(below.merge(&b, threshold.next_down()) && below.sample() == Some(2));
    assert!(!above.merge(&b, threshold.next_up()) && above.sample() == Some(1));
    assert_eq!((below.weight_sum(), below.count()), (13.5, 3));
    // Retargeted: equal targets are the plain merge; p̂ = ½ p̂' halves b's weight (kept
    // when u < 5 / 8.5); a target of 0 there gives b no weight but counts its M.
    for u in [0.1f32, 0.6, 0.75] {
        let (mut m, mut r) = (a, a);
        assert_eq!(m.merge(&b, u), r.merge_retargeted(&b, 0.7, 0.7, u));
        assert_eq!(m, r);
    }
    let half = (5.0f64 / 8.5) as f32;
    let (mut below, mut above) = (a, a);
    assert!(below.merge_retargeted(&b, 0.5, 1.0, half.next_down()));
    assert!(!above.merge_retargeted(&b, 0.5, 1.0, half.next_up()));
    assert_eq!((below.weight_sum(), below.count()), (8.5, 3));
    let mut none = a;
    assert!(!none.merge_retargeted(&b, 1.0, 0.0, 0.0));
    assert_eq!(
        (none.sample(), none.weight_sum(), none.count()),
        (Some(1), 3.5, 3)
    );
    // M + M' past u32::MAX is refused with the reason.
    let mut big = Reservoir::new();
    for _ in 0..2 {
        big.update(0u32, 1.0, 0.5);
    }
    let mut full = big;
    let message = common::panic_message(|| {
        for _ in 0..40 {
            let copy = full;
            full.merge(&copy, 0.5);
        }
    });
    assert!(
        message
            .as_deref()
            .is_some_and(|m| m.contains("overflows a u32")),
        "{message:?}"
    );
}
