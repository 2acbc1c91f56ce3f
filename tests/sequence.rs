//! §1.4 — sequences and estimators: the stratification each sequence promises, the
//! statistics of the running estimator, and the notes' convergence claims measured as
//! slopes of log RMSE against log N.

mod common;

use glam::Vec2;
use pathmath::estimate::{ConvergenceStudy, RunningStats, fit_line};
use pathmath::sequence::*;
use rand::RngExt;

// ---- structure ----------------------------------------------------------------------

/// Counts of points per box of a `cols × rows` grid.
fn box_counts(points: &[Vec2], cols: u32, rows: u32) -> Vec<u32> {
    let mut c = vec![0u32; (cols * rows) as usize];
    for p in points {
        let (i, j) = (
            ((p.x * cols as f32) as u32).min(cols - 1),
            ((p.y * rows as f32) as u32).min(rows - 1),
        );
        c[(j * cols + i) as usize] += 1;
    }
    c
}

fn first_points(sampler: &mut dyn Sampler, n: u32) -> Vec<Vec2> {
    (0..n)
        .map(|i| {
            sampler.start(0, i);
            sampler.next_2d()
        })
        .collect()
}

#[test]
fn sobol_first_2_to_the_m_points_are_a_0_m_2_net() {
    let base = common::base_seed() as u32;
    for m in 0..=10u32 {
        let n = 1u32 << m;
        let sets: Vec<(String, Vec<Vec2>)> = [0u32, 1, 7, 1234]
            .iter()
            .map(|&s| {
                (
                    format!("Owen-Sobol seed {s}"),
                    first_points(&mut Sobol::new(u64::from(base ^ s)), n),
                )
            })
            .chain(std::iter::once((
                "unscrambled".to_string(),
                (0..n).map(sobol_2d).collect(),
            )))
            .collect();
        for (name, pts) in sets {
            for i in 0..=m {
                let counts = box_counts(&pts, 1 << i, 1 << (m - i));
                assert!(
                    counts.iter().all(|&c| c == 1),
                    "{name}: 2^{m} points, boxes 2^{i} × 2^{}: counts {:?}",
                    m - i,
                    &counts[..counts.len().min(16)]
                );
            }
        }
    }
}

#[test]
fn halton_first_2a_3b_points_fill_every_box_once() {
    for seed in [0u64, 3, 99] {
        let mut h = Halton::new(common::stream_seed(seed));
        for (a, b) in [(1u32, 1u32), (3, 2), (5, 3), (2, 4)] {
            let (cols, rows) = (2u32.pow(a), 3u32.pow(b));
            let pts = first_points(&mut h, cols * rows);
            let counts = box_counts(&pts, cols, rows);
            assert!(
                counts.iter().all(|&c| c == 1),
                "seed {seed}: 2^{a}·3^{b} points in {cols} × {rows} boxes"
            );
        }
    }
}

#[test]
fn stratified_puts_one_point_per_stratum() {
    for per_axis in [1u32, 2, 5, 16] {
        let mut s = Stratified::new(per_axis, common::base_seed());
        let n = per_axis * per_axis;
        for stream in [0u32, 7] {
            let mut pts2 = Vec::new();
            let mut pts1 = Vec::new();
            let mut next = Vec::new();
            for i in 0..n {
                s.start(stream, i);
                pts2.push(s.next_2d());
                pts1.push(s.next_1d());
                next.push(s.next_2d());
            }
            assert!(
                box_counts(&pts2, per_axis, per_axis)
                    .iter()
                    .all(|&c| c == 1),
                "2-D strata, {per_axis}²"
            );
            assert!(
                box_counts(&next, per_axis, per_axis)
                    .iter()
                    .all(|&c| c == 1),
                "second 2-D pair, {per_axis}²"
            );
            let xs: Vec<Vec2> = pts1.iter().map(|&x| Vec2::new(x, 0.5)).collect();
            assert!(
                box_counts(&xs, n, 1).iter().all(|&c| c == 1),
                "1-D strata, {n}"
            );
            // The shuffle decorrelates dimensions: the two 2-D pairs do not reuse one
            // order of strata (for more than a handful of strata).
            if n >= 16 {
                let same = pts2
                    .iter()
                    .zip(&next)
                    .filter(|(a, b)| {
                        (**a * per_axis as f32).floor() == (**b * per_axis as f32).floor()
                    })
                    .count();
                assert!(
                    same < n as usize / 2,
                    "dimensions share their strata order: {same} of {n}"
                );
            }
        }
    }
}

#[test]
fn samplers_are_reproducible_and_in_range() {
    type Make = fn() -> Box<dyn Sampler>;
    let samplers: Vec<(&str, Make)> = vec![
        ("independent", || Box::new(Independent::new(5))),
        ("stratified", || Box::new(Stratified::new(8, 5))),
        ("halton", || Box::new(Halton::new(5))),
        ("sobol", || Box::new(Sobol::new(5))),
    ];
    for (name, make) in samplers {
        // Sample (3, 17), dimensions 0..600 (past Halton's 256 primes and Sobol's 256
        // dimensions), twice, with other samples drawn in between; and sample (4, 2) after
        // it and from a fresh sampler. Samplers keep what depends on the stream alone
        // while it stays the same: a cache not cleared when the stream changes gives the
        // second stream the first one's numbers.
        let draw = |s: &mut Box<dyn Sampler>, stream: u32, index: u32| -> Vec<f32> {
            s.start(stream, index);
            (0..300).flat_map(|_| s.next_2d().to_array()).collect()
        };
        let mut s = make();
        let a = draw(&mut s, 3, 17);
        let other = draw(&mut s, 4, 2);
        let b = draw(&mut s, 3, 17);
        assert_eq!(a, b, "{name}: not reproducible");
        assert_eq!(
            other,
            draw(&mut make(), 4, 2),
            "{name}: a stream's numbers depend on the stream drawn before"
        );
        assert!(
            a.iter().chain(&other).all(|x| (0.0..1.0).contains(x)),
            "{name}: a value outside [0, 1)"
        );
    }
}

/// A sample's dimensions are counted in a u32: Sobol's and Halton's are `0 ..= 2³² − 2`,
/// and the counter stops at `u32::MAX`, one past the last. Drawing there panics with
/// the reason, in release builds too, however the sampler got there (`start_at`, `skip`,
/// draws). Before, `Sobol::start_at(0, 5, u32::MAX)` and a draw returned dimension
/// `u32::MAX` and wrapped the counter to 0 in release, so that the next draws repeated
/// the sample's first dimensions; debug builds overflowed.
#[test]
fn sobol_and_halton_refuse_to_draw_past_their_last_dimension() {
    type Make = fn() -> Box<dyn Sampler>;
    type Walk = fn(&mut dyn Sampler);
    let samplers: [(&str, Make); 2] = [
        ("sobol", || Box::new(Sobol::new(5))),
        ("halton", || Box::new(Halton::new(5))),
    ];
    for (name, make) in samplers {
        let past: [(&str, Walk); 4] = [
            ("start_at(0, 5, u32::MAX), next_1d", |s| {
                s.start_at(0, 5, u32::MAX);
                let _ = s.next_1d();
            }),
            ("start_at(0, 5, u32::MAX - 1), next_2d", |s| {
                s.start_at(0, 5, u32::MAX - 1);
                let _ = s.next_2d();
            }),
            ("start_at(0, 5, 10), skip(u32::MAX), next_1d", |s| {
                s.start_at(0, 5, 10);
                s.skip(u32::MAX);
                let _ = s.next_1d();
            }),
            ("start_at(0, 5, u32::MAX - 2), next_1d × 3", |s| {
                s.start_at(0, 5, u32::MAX - 2);
                for _ in 0..3 {
                    let _ = s.next_1d();
                }
            }),
        ];
        for (k, (what, f)) in past.into_iter().enumerate() {
            // Halton's dimensions past 256 come from an `Independent` sampler, whose window
            // of 2¹⁶ numbers per sample debug builds assert before a far dimension is
            // drawn: for Halton, only the cases that draw nothing before the end.
            if name == "halton" && cfg!(debug_assertions) && (k == 1 || k == 3) {
                continue;
            }
            let mut s = make();
            let message = common::panic_message(|| f(&mut *s));
            assert!(
                message
                    .as_deref()
                    .is_some_and(|m| m.contains("past the last dimension")),
                "{name}: {what} gave {message:?}"
            );
        }
    }
    // Sobol's last dimension itself is a number in [0, 1), and the counter stops at the end.
    let mut s = Sobol::new(5);
    s.start_at(0, 5, u32::MAX - 1);
    let x = s.next_1d();
    assert!(
        (0.0..1.0).contains(&x) && s.dimension() == Some(u32::MAX),
        "{x}"
    );
}

/// A sample count from a settings file goes through `Stratified::try_new` /
/// `try_for_samples`, which say why they refuse; `new` and `for_samples` panic with the
/// same reason.
#[test]
fn stratified_sample_counts_are_checked_with_the_reason() {
    assert_eq!(
        Stratified::try_new(0, 1).err(),
        Some(StratifiedError::PerAxis(0))
    );
    assert_eq!(
        Stratified::try_new(65_536, 1).err(),
        Some(StratifiedError::PerAxis(65_536))
    );
    assert_eq!(
        Stratified::try_new(65_535, 1).unwrap().count(),
        65_535 * 65_535
    );
    assert_eq!(
        Stratified::try_for_samples(0, 1).err(),
        Some(StratifiedError::NoSamples)
    );
    assert_eq!(
        Stratified::try_for_samples(u32::MAX, 1).err(),
        Some(StratifiedError::TooManySamples(u32::MAX))
    );
    assert_eq!(Stratified::try_for_samples(65, 1).unwrap().count(), 81);
    let message = common::panic_message(|| {
        let _ = Stratified::new(0, 1);
    });
    assert_eq!(
        message.as_deref(),
        Some("Stratified: per_axis must be in 1..=65535, got 0")
    );
}

/// The first numbers of neighbouring samples, and of neighbouring streams, are
/// independent: χ² of the pairs (first number of sample i, of sample i + 1) in one stream,
/// (stream s, stream s + 1) at one index, and (x, y) of one 2-D draw, on a 32 × 32 grid
/// with 2²⁰ pairs (1024 expected per cell, 1023 degrees of freedom), for two seeds.
/// Two-sided — too even a spread is a lattice, not chance — six tests at α = 10⁻³ in all
/// (Šidák: 1.67·10⁻⁴ each, half in each tail), so a correct generator fails once in a
/// thousand seeds. Power: the upper threshold is χ² ≈ 1200, 3.9 standard deviations
/// (√(2·1023) = 45) above the mean; a noncentrality λ = N·Σ(p − q)²/q of 400 puts the
/// statistic's mean 5 standard deviations past it, i.e. cell probabilities off by
/// √(400/2²⁰) = 2 % (rms, relative). Two seedings that fail, as controls: the state
/// `key + index` (neighbouring samples start on neighbouring states: χ² ≈ 10⁹), and the
/// states `key + index·φ·2⁶⁴` without SplitMix64's finaliser (a Weyl sequence: the pairs
/// are spread too evenly, χ² 670–780 over five keys, below the lower threshold ≈ 850).
#[test]
fn independent_samples_and_streams_are_independent() {
    use statrs::distribution::{ChiSquared, ContinuousCDF};
    const CELLS: usize = 32;
    const PAIRS: u32 = 1 << 20;
    let alpha_each = 1.0 - (1.0f64 - 1e-3).powf(1.0 / 6.0);
    let dist = ChiSquared::new((CELLS * CELLS - 1) as f64).unwrap();
    let (low, high) = (
        dist.inverse_cdf(alpha_each / 2.0),
        dist.inverse_cdf(1.0 - alpha_each / 2.0),
    );
    assert!(
        low.is_finite()
            && high.is_finite()
            && (800.0..900.0).contains(&low)
            && (1150.0..1250.0).contains(&high),
        "thresholds {low}, {high}"
    );
    let chi2 = |pairs: &mut dyn FnMut(u32) -> (f32, f32)| -> f64 {
        let mut counts = vec![0u32; CELLS * CELLS];
        for i in 0..PAIRS {
            let (a, b) = pairs(i);
            assert!(
                (0.0..1.0).contains(&a) && (0.0..1.0).contains(&b),
                "{a}, {b}"
            );
            counts[(a * CELLS as f32) as usize * CELLS + (b * CELLS as f32) as usize] += 1;
        }
        let expected = PAIRS as f64 / (CELLS * CELLS) as f64;
        counts
            .iter()
            .map(|&c| (c as f64 - expected).powi(2) / expected)
            .sum()
    };
    let first = |s: &mut Independent, stream: u32, index: u32| {
        s.start(stream, index);
        s.next_1d()
    };
    for k in 0..2u64 {
        let seed = common::stream_seed(700 + k);
        let mut s = Independent::new(seed);
        let samples = chi2(&mut |i| (first(&mut s, 3, 2 * i), first(&mut s, 3, 2 * i + 1)));
        let streams = chi2(&mut |i| (first(&mut s, 2 * i, 9), first(&mut s, 2 * i + 1, 9)));
        let within = chi2(&mut |i| {
            s.start(5, i);
            let p = s.next_2d();
            (p.x, p.y)
        });
        println!(
            "seed {seed}: χ² neighbouring samples {samples:.1}, streams {streams:.1}, x and y {within:.1}"
        );
        for (what, x) in [
            ("neighbouring samples", samples),
            ("neighbouring streams", streams),
            ("x and y of a draw", within),
        ] {
            assert!(
                x.is_finite() && (low..high).contains(&x),
                "seed {seed}: {what}: χ² = {x:.1} outside [{low:.1}, {high:.1}]"
            );
        }
    }
    // The controls: PCG32's first number from a given state (XSH-RR of the state itself).
    let pcg = |state: u64| {
        let x = ((((state >> 18) ^ state) >> 27) as u32).rotate_right((state >> 59) as u32);
        (x >> 8) as f32 / 16_777_216.0
    };
    let key = 0x1234_5678_9abc_def1u64;
    let consecutive = chi2(&mut |i| (pcg(key + 2 * i as u64), pcg(key + 2 * i as u64 + 1)));
    let weyl = |i: u32| pcg(key.wrapping_add((i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)));
    let unfinalised = chi2(&mut |i| (weyl(2 * i), weyl(2 * i + 1)));
    println!(
        "χ² band [{low:.0}, {high:.0}]; state key + index: {consecutive:.3e}; Weyl states unfinalised: {unfinalised:.1}"
    );
    assert!(
        consecutive > 1e3 * high && unfinalised < low,
        "a control passes: {consecutive}, {unfinalised}"
    );
}

// ---- statistics -----------------------------------------------------------------------

#[test]
fn welford_matches_two_pass_and_merges_exactly() {
    let mut rng = common::rng(600);
    for n in [2usize, 3, 10, 1000, 100_000] {
        let offset = rng.random_range(-1e6..1e6);
        let xs: Vec<f64> = (0..n).map(|_| offset + rng.random::<f64>() * 3.0).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let s: RunningStats = xs.iter().copied().collect();
        // Two-pass is the reference (error ~ n ε |x|²/var relative, here ≤ 1e-6);
        // Welford is as accurate.
        assert!(
            (s.mean() - mean).abs() <= 1e-9 * offset.abs().max(1.0),
            "n = {n}: mean"
        );
        assert!(
            (s.variance() - var).abs() <= 1e-6 * var,
            "n = {n}: variance {} vs {var}",
            s.variance()
        );
        let k = n / 3;
        let merged = xs[..k]
            .iter()
            .copied()
            .collect::<RunningStats>()
            .merge(&xs[k..].iter().copied().collect());
        assert_eq!(merged.count(), n as u64);
        assert!(
            (merged.variance() - s.variance()).abs() <= 1e-9 * var,
            "n = {n}: merge"
        );
        assert!((merged.mean() - s.mean()).abs() <= 1e-12 * offset.abs().max(1.0));
    }
}

#[test]
fn the_95_percent_interval_covers_the_mean_95_percent_of_the_time() {
    // 2000 experiments of 30 uniform values (symmetric, light-tailed: the t interval is
    // accurate to ~0.1 % at n = 30). Covered count ~ Binomial(2000, 0.95): mean 1900,
    // σ = √(2000 · 0.95 · 0.05) = 9.75; 3σ both ways.
    let mut rng = common::rng(601);
    let covered = (0..2000)
        .filter(|_| {
            let s: RunningStats = (0..30).map(|_| rng.random::<f64>()).collect();
            let (lo, hi) = s.confidence_interval(0.95);
            lo <= 0.5 && 0.5 <= hi
        })
        .count() as f64;
    let sigma = (2000.0f64 * 0.95 * 0.05).sqrt();
    assert!(
        (covered - 1900.0).abs() <= 3.0 * sigma,
        "covered {covered} of 2000"
    );
}

#[test]
fn the_intervals_t_quantile_is_students() {
    // The crate computes the Student-t quantile itself (estimate/student_t.rs, so that a
    // renderer without the `testing` feature needs no statrs). References: statrs for
    // ν ≤ 100; from ν = 1000 on the Cornish–Fisher series in 1/ν (Abramowitz & Stegun
    // 26.7.5, four terms: the next is ~z¹¹/ν⁵ < 10⁻¹⁰ relative), because statrs's inverse
    // CDF loses its digits there (0.67238 at ν = 10⁶, level 0.5, where the quantile is
    // 0.67449). The half width of the interval over the standard error is the quantile.
    // Ours bisects to the last bit (its unit test: 10⁻¹¹ against the closed forms at
    // ν = 1, 2); statrs's iteration stops near 10⁻¹⁰: 10⁻⁸ leaves both a margin. A
    // normal quantile instead (the large-n limit) is 12.7 vs 1.96 at ν = 1, 0.5 % off at
    // ν = 100 and 2·10⁻⁶ at 10⁶: far outside.
    use statrs::distribution::{ContinuousCDF, StudentsT};
    // The standard normal's quantiles at 0.75, 0.95, 0.975, 0.995, 0.9995.
    let levels: [(f64, f64); 5] = [
        (0.5, 0.674_489_750_196_081_7),
        (0.9, 1.644_853_626_951_472_2),
        (0.95, 1.959_963_984_540_054),
        (0.99, 2.575_829_303_548_900_4),
        (0.999, 3.290_526_731_491_894_5),
    ];
    for n in [2u64, 3, 4, 6, 11, 31, 101, 1001, 10_001, 1_000_001] {
        let s: RunningStats = (0..n).map(|k| (k % 2) as f64).collect();
        let nu = (n - 1) as f64;
        for (level, z) in levels {
            let (lo, hi) = s.confidence_interval(level);
            let t = (hi - lo) / 2.0 / s.standard_error();
            let reference = if nu <= 100.0 {
                StudentsT::new(0.0, 1.0, nu)
                    .unwrap()
                    .inverse_cdf(0.5 + 0.5 * level)
            } else {
                let g1 = (z.powi(3) + z) / 4.0;
                let g2 = (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / 96.0;
                let g3 = (3.0 * z.powi(7) + 19.0 * z.powi(5) + 17.0 * z.powi(3) - 15.0 * z) / 384.0;
                let g4 = (79.0 * z.powi(9) + 776.0 * z.powi(7) + 1482.0 * z.powi(5)
                    - 1920.0 * z.powi(3)
                    - 945.0 * z)
                    / 92160.0;
                z + g1 / nu + g2 / nu.powi(2) + g3 / nu.powi(3) + g4 / nu.powi(4)
            };
            assert!(
                t.is_finite() && ((t - reference) / reference).abs() < 1e-8,
                "n = {n}, level {level}: t = {t}, reference {reference}"
            );
        }
    }
}

// ---- rates ----------------------------------------------------------------------------

/// A 2-D test integrand: its name, the function, its integral, and whether it has an
/// edge.
type Integrand = (&'static str, fn(Vec2) -> f64, f64, bool);

/// The five standard 2-D test integrands and their integrals.
fn integrands() -> Vec<Integrand> {
    use std::f64::consts::PI;
    let erf1 = 0.842_700_792_949_714_9_f64; // erf(1)
    vec![
        (
            "disk",
            |p| {
                if (p.x as f64).powi(2) + (p.y as f64).powi(2) < 2.0 / PI {
                    1.0
                } else {
                    0.0
                }
            },
            0.5,
            false,
        ),
        (
            "triangle",
            |p| if p.y < p.x { 1.0 } else { 0.0 },
            0.5,
            false,
        ),
        (
            "step",
            |p| if (p.x as f64) < 1.0 / PI { 1.0 } else { 0.0 },
            1.0 / PI,
            false,
        ),
        (
            "gaussian",
            |p| (-((p.x as f64).powi(2) + (p.y as f64).powi(2))).exp(),
            (PI.sqrt() / 2.0 * erf1).powi(2),
            true,
        ),
        ("bilinear", |p| p.x as f64 * p.y as f64, 0.25, true),
    ]
}

/// R = 64 randomisations, N = 2⁴ … 2¹⁴.
const R: u64 = 64;
const M_MIN: u32 = 4;
const M_MAX: u32 = 14;

fn study(
    make: &dyn Fn(u64) -> Box<dyn Sampler>,
    f: fn(Vec2) -> f64,
    truth: f64,
) -> ConvergenceStudy {
    ConvergenceStudy::run(make, &f, truth, M_MIN, M_MAX, R)
}

/// Jittered sampling needs N = per_axis², fixed in advance: one run per N = 4ᵏ.
fn stratified_study(f: fn(Vec2) -> f64, truth: f64) -> Vec<(f64, f64)> {
    (2..=7u32)
        .map(|k| {
            let per_axis = 1u32 << k;
            let n = per_axis * per_axis;
            let mse: f64 = (0..R)
                .map(|seed| {
                    let mut s = Stratified::new(per_axis, common::stream_seed(seed));
                    let mean = (0..n)
                        .map(|i| {
                            s.start(0, i);
                            f(s.next_2d())
                        })
                        .sum::<f64>()
                        / n as f64;
                    (mean - truth).powi(2)
                })
                .sum::<f64>()
                / R as f64;
            ((n as f64).log2(), mse.sqrt().log2())
        })
        .collect()
}

/// The bands, from the asymptotic rates: independent −½; jittered −1 smooth and −¾ with
/// an edge in 2-D; Owen-scrambled Sobol −3/2 smooth (observed near −1.45, the
/// (log N)^{1/2} factor), −¾ with an edge; Owen-scrambled Halton (bases 2 and 3, not a
/// net in one base) −1 smooth (Koksma–Hlawka with its O((log N)²/N) discrepancy; observed
/// −1.00), −¾ with an edge. For Halton the bands also guard the speed-up of its scramble
/// (affine digit maps, Lemire division): the slopes before it, at the default seed, were
/// −0.746, −0.762 (edges), −1.04 (step), −0.997, −0.996 (smooth); after, −0.777, −0.729,
/// −1.02, −1.005, −1.002, and the RMSEs at N = 2¹⁴ within 27 % of each other (two
/// samples of 64 randomisations each differ by ~13 % rms). And of the next one (the
/// shifts of a run of zero digits from one hash): −0.748, −0.765, −1.016, −1.005, −0.999
/// before, −0.741, −0.732, −1.016, −0.997, −0.993 after, the RMSEs at N = 2¹⁴ within
/// 16 % (1.05, 1.13, 1.00, 1.04 and 0.86 times those before). With R = 64 the RMSE at each N has ~9 %
/// relative spread (1/√(2R)), which over 11 sizes (a decade and a half of log₂ N) moves a
/// fitted slope by ~0.02; the bands are ±0.1 (or one-sided at a margin of ≥ 0.1 from the
/// asymptote): 5× that, and each fit's own standard error is printed (and asserted
/// below 0.05 where a power law is expected to fit).
#[test]
fn convergence_rates_are_the_claimed_slopes() {
    let base = common::base_seed();
    let independent = |seed: u64| -> Box<dyn Sampler> { Box::new(Independent::new(base ^ seed)) };
    let sobol = |seed: u64| -> Box<dyn Sampler> {
        Box::new(Sobol::new(u64::from(
            (base ^ seed.wrapping_mul(0x9e37_79b9)) as u32,
        )))
    };
    let halton = |seed: u64| -> Box<dyn Sampler> {
        Box::new(Halton::new(base ^ seed.wrapping_mul(0x9e37_79b9_7f4a_7c15)))
    };
    println!(
        "{:<10} {:>12} {:>12} {:>12} {:>12}",
        "integrand", "independent", "jittered", "Owen-Sobol", "Owen-Halton"
    );
    for (name, f, truth, smooth) in integrands() {
        let ind = study(&independent, f, truth);
        let sob = study(&sobol, f, truth);
        let hal = study(&halton, f, truth);
        let jit = fit_line(&stratified_study(f, truth));
        println!(
            "{name:<10} {:>12.3} {:>12.3} {:>12.3} {:>12.3}   (± {:.3}, {:.3}, {:.3}, {:.3})",
            ind.fit.slope,
            jit.slope,
            sob.fit.slope,
            hal.fit.slope,
            ind.fit.slope_error,
            jit.slope_error,
            sob.fit.slope_error,
            hal.fit.slope_error
        );
        println!(
            "  Halton RMSE at N = 2⁴ … 2¹⁴: {:?}",
            hal.rmse
                .iter()
                .map(|&(_, e)| format!("{e:.3e}"))
                .collect::<Vec<_>>()
        );
        // A power law fits these curves closely (standard error < 0.05), except the
        // step's stratified ones: 1/π falls at a different place in each level of
        // dyadic strata, so their RMSE zigzags about its trend (see the figure).
        for fit in [&ind.fit, &jit, &sob.fit, &hal.fit] {
            assert!(fit.slope.is_finite(), "{name}: {fit:?}");
        }
        if name != "step" {
            for fit in [&ind.fit, &jit, &sob.fit, &hal.fit] {
                assert!(fit.slope_error < 0.05, "{name}: unsteady fit {fit:?}");
            }
        }
        assert!(
            (-0.6..=-0.4).contains(&ind.fit.slope),
            "{name}: independent slope {}",
            ind.fit.slope
        );
        if smooth {
            assert!(jit.slope <= -0.9, "{name}: jittered slope {}", jit.slope);
            assert!(
                sob.fit.slope <= -1.3,
                "{name}: Owen-Sobol slope {}",
                sob.fit.slope
            );
            assert!(
                hal.fit.slope <= -0.9,
                "{name}: Owen-Halton slope {}",
                hal.fit.slope
            );
        } else {
            assert!(
                (-0.85..=-0.65).contains(&jit.slope),
                "{name}: jittered slope {}",
                jit.slope
            );
            if name != "step" {
                assert!(
                    (-0.85..=-0.65).contains(&hal.fit.slope),
                    "{name}: Owen-Halton slope {}",
                    hal.fit.slope
                );
            }
            if name != "step" {
                // The step x < 1/π depends on x alone, where Sobol's first dimension is a
                // 1-D net: its rate is −1, not −¾ (printed, not banded).
                assert!(
                    (-0.85..=-0.65).contains(&sob.fit.slope),
                    "{name}: Owen-Sobol slope {}",
                    sob.fit.slope
                );
            }
        }
        // Owen (1997): a scrambled (0, m, 2)-net in base 2 has at most (b/(b−1))^{s−1} = 2
        // times the Monte Carlo variance, so RMSE ≤ √2 · independent; each RMSE from R
        // repetitions has relative error ~1/√(2R), hence the factor (1 + 3/√(2R)).
        let slack = 2f64.sqrt() * (1.0 + 3.0 / (2.0 * R as f64).sqrt());
        for (&(n, s), &(_, i)) in sob.rmse.iter().zip(&ind.rmse) {
            assert!(
                s <= slack * i,
                "{name}, N = {n}: Owen-Sobol RMSE {s:.3e} > √2 × independent {i:.3e} × (1 + 3/√(2R))"
            );
        }
    }
}

/// Past 2¹⁶ samples a Sobol stream continues in independent Owen-scrambled blocks of 2¹⁶
/// (see `Sobol`'s docs): the estimate over 4 whole blocks is the mean of 4 independent
/// randomised-QMC estimates, so its RMSE is half the first block's (the rate −½ from
/// 2¹⁶ to 2¹⁸), where the old wrap-around (`index % 2¹⁶`) repeated the first block's
/// points and kept its error (ratio 1). Integrand: the disk, whose per-block error
/// (~10⁻⁴ at 2¹⁶, rate −¾) is far above the f32 rounding of the points. With R = 256
/// randomisations each RMSE has a relative spread of ~1/√(2R) = 4.4 %, a ratio of two
/// ~6.3 %; the band 0.5 ± 0.125 is 4 of those. A continuation that repeats or merely
/// reorders the first block fails it (ratio 1), and so would one whose blocks shared
/// half their randomness (ratio ≈ 0.79).
#[test]
fn sobol_keeps_converging_past_2_to_the_16() {
    let (name, f, truth, _) = integrands()[0];
    let rmse = |n: u32| -> f64 {
        let mse: f64 = (0..256u64)
            .map(|r| {
                let mut s = Sobol::new(common::stream_seed(300 + r));
                let mean = (0..n)
                    .map(|i| {
                        s.start(7, i);
                        f(s.next_2d())
                    })
                    .sum::<f64>()
                    / n as f64;
                (mean - truth).powi(2)
            })
            .sum::<f64>()
            / 256.0;
        mse.sqrt()
    };
    let (e16, e17, e18) = (rmse(1 << 16), rmse(1 << 17), rmse(1 << 18));
    println!(
        "{name}: RMSE at 2¹⁶, 2¹⁷, 2¹⁸: {e16:.3e}, {e17:.3e}, {e18:.3e}; ratios {:.3}, {:.3}",
        e17 / e16,
        e18 / e16
    );
    assert!(e16.is_finite() && e18.is_finite() && e16 > 0.0);
    assert!(
        (0.375..=0.625).contains(&(e18 / e16)),
        "RMSE 2¹⁸ / 2¹⁶ = {:.3}, not the ½ of independent blocks",
        e18 / e16
    );
}
