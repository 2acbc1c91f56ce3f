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
    let source = chi_square(&Ris(1), &config(820));
    assert!(
        !source.passed(),
        "M = 1 is the source, not the target: {source}"
    );
    let small = chi_square(&Ris(m_fail), &config(821));
    let excess = small.statistic - small.dof as f64;
    let lambda = n as f64 * k / (m_fail * m_fail) as f64;
    println!("M = {m_fail}: {small}; excess over the dof {excess:.0}, λ derived {lambda:.0}");
    assert!(
        !small.passed() && excess > lambda / 1.5 && excess < lambda * 1.5,
        "M = {m_fail}: {small}; excess {excess:.0} against the derived λ = {lambda:.0}"
    );
    let large = chi_square(&Ris(m_pass), &config(822));
    println!("M = {m_pass}: {large}");
    assert!(large.passed(), "M = {m_pass}: {large}");
}

/// The message of the panic `f` raises, if it does.
fn panic_message(f: impl FnOnce()) -> Option<String> {
    let payload = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).err()?;
    Some(
        payload
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default(),
    )
}

/// One decision per candidate, or M is not what the caller thinks: `resample` with
/// fewer choices than candidates (or more) panics with the reason, in release builds
/// too. Before, the zip stopped at the shorter and M silently shrank.
#[test]
fn resample_refuses_candidates_and_choices_of_different_lengths() {
    for (m, k) in [(4usize, 3usize), (3, 4), (0, 1), (1, 0)] {
        let message = panic_message(|| {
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
