//! §1.4 — multiple importance sampling: the heuristics' partition of unity at every input
//! a renderer produces, unbiasedness (by exact quadrature and by Monte Carlo), Veach's
//! Theorem 9.2, one-sample vs multi-sample variance.

mod common;

use glam::{Vec2, Vec3};
use pathmath::mis::*;
use pathmath::sampling::*;
use proptest::prelude::*;
use rand::RngExt;

const HEURISTICS: [Heuristic; 5] = [
    Heuristic::Balance,
    Heuristic::Power(2.0),
    Heuristic::Power(5.0),
    Heuristic::Maximum,
    Heuristic::Cutoff(0.1),
];

/// A pdf a renderer can hand over: 0, +∞ (a delta), or a magnitude from 10⁻³⁰ to 10³⁰.
fn pdf_value() -> impl Strategy<Value = f32> {
    prop_oneof![
        1 => Just(0.0f32),
        1 => Just(f32::INFINITY),
        6 => (-30i32..=30, 1.0f32..10.0).prop_map(|(e, m)| m * 10f32.powi(e)),
    ]
}

proptest! {
    #![proptest_config(common::proptest_config(4096))]

    #[test]
    fn weights_are_a_partition_of_unity(strategies in prop::collection::vec((1u32..=8, pdf_value()), 1..=6)) {
        for h in HEURISTICS {
            let w: Vec<f32> = (0..strategies.len()).map(|i| h.weight(i, &strategies)).collect();
            let any = strategies.iter().any(|&(_, p)| p > 0.0);
            for (i, &wi) in w.iter().enumerate() {
                prop_assert!(wi.is_finite() && (0.0..=1.0).contains(&wi), "{h:?}: w{i} = {wi} for {strategies:?}");
                if strategies[i].1 == 0.0 {
                    prop_assert_eq!(wi, 0.0, "{:?}: a strategy with pdf 0 got weight", h);
                }
            }
            // The sum is computed from n ≤ 6 weights, each within a few f64 ulps of its
            // exact value before one rounding to f32: |Σ − 1| ≤ 6 · 2⁻²⁴ ≈ 4e-7.
            let sum: f32 = w.iter().sum();
            if any {
                prop_assert!((sum - 1.0).abs() <= 6.0 * f32::EPSILON, "{h:?}: Σw = {sum} for {strategies:?}");
            } else {
                prop_assert_eq!(sum, 0.0);
            }
        }
    }

    #[test]
    fn two_strategy_forms_agree_with_the_general_one(nf in 1u32..=8, f in pdf_value(), ng in 1u32..=8, g in pdf_value()) {
        let s = [(nf, f), (ng, g)];
        prop_assert_eq!(balance_heuristic(nf, f, ng, g), Heuristic::Balance.weight(0, &s));
        prop_assert_eq!(power_heuristic(nf, f, ng, g), Heuristic::Power(2.0).weight(0, &s));
        prop_assert_eq!(Heuristic::Maximum.weight2(nf, f, ng, g), Heuristic::Maximum.weight(0, &s));
        // Symmetry: swapping the strategies swaps the weights.
        let (a, b) = (power_heuristic(nf, f, ng, g), power_heuristic(ng, g, nf, f));
        if f > 0.0 || g > 0.0 {
            prop_assert!((a + b - 1.0).abs() <= 2.0 * f32::EPSILON, "{a} + {b}");
        }
    }
}

/// A pdf that is not a number ≥ 0 (NaN, negative, −∞) is a caller's bug; release builds
/// give that strategy the weight 0 — as for a pdf of 0, the strategy "cannot produce the
/// point" — and the valid strategies share 1 among themselves, so that no NaN and no
/// weight outside [0, 1] reaches the estimator. Before, `power_heuristic(1, NaN, 1, 1)`
/// was NaN and `power_heuristic(1, −1, 1, 1)` was ½ (the square hid the sign).
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "debug builds stop at the debug_assert! on the pdf"
)]
fn an_invalid_pdf_gets_no_weight_in_release_builds() {
    for bad in [f32::NAN, -1.0, -1e-30, f32::NEG_INFINITY] {
        let two = [
            (
                "balance_heuristic",
                balance_heuristic(1, bad, 1, 1.0),
                balance_heuristic(1, 1.0, 1, bad),
            ),
            (
                "power_heuristic",
                power_heuristic(1, bad, 1, 1.0),
                power_heuristic(1, 1.0, 1, bad),
            ),
        ];
        for (name, invalid, valid) in two {
            assert_eq!((invalid, valid), (0.0, 1.0), "{name} with a pdf of {bad}");
        }
        for h in HEURISTICS {
            // The invalid strategy among valid ones, in every position, and alone.
            for s in [
                vec![(1, bad), (1, 1.0), (2, 3.0)],
                vec![(1, 1.0), (3, bad), (2, 3.0)],
                vec![(1, 1.0), (2, 3.0), (1, bad)],
                vec![(2, f32::INFINITY), (1, bad)],
            ] {
                let w: Vec<f32> = (0..s.len()).map(|i| h.weight(i, &s)).collect();
                let sum: f32 = w.iter().sum();
                let k = s
                    .iter()
                    .position(|&(_, p)| p.to_bits() == bad.to_bits())
                    .unwrap();
                // Three f64 weights each rounded once to f32: |Σ − 1| ≤ 3 · 2⁻²⁴.
                assert!(
                    w[k] == 0.0
                        && w.iter().all(|&x| x.is_finite() && (0.0..=1.0).contains(&x))
                        && (sum - 1.0).abs() <= 3.0 * f32::EPSILON,
                    "{h:?} with {s:?}: weights {w:?}"
                );
                assert_eq!(
                    h.weight64(
                        k,
                        &s.iter().map(|&(n, p)| (n, p as f64)).collect::<Vec<_>>()
                    ),
                    0.0
                );
            }
            assert_eq!(
                h.weight(0, &[(1, bad)]),
                0.0,
                "{h:?}: only an invalid strategy"
            );
            assert_eq!(h.weight2(1, bad, 1, 0.0), 0.0, "{h:?}: an invalid and a 0");
        }
    }
}

/// Debug builds stop at the caller's bug instead.
#[test]
#[cfg(debug_assertions)]
#[should_panic(expected = "a pdf must be >= 0")]
fn debug_builds_assert_that_a_pdf_is_a_number_at_least_0() {
    let _ = power_heuristic(1, f32::NAN, 1, 1.0);
}

// ---- exact quadrature on [0, 1] ---------------------------------------------------

/// Midpoints of a uniform grid on [0, 1]: the quadrature every identity below uses.
const M: usize = 20_000;
fn grid() -> impl Iterator<Item = f64> {
    (0..M).map(|k| (k as f64 + 0.5) / M as f64)
}
fn integrate(f: impl Fn(f64) -> f64) -> f64 {
    grid().map(f).sum::<f64>() / M as f64
}

/// A 1-D sampling strategy: its pdf on [0, 1].
type Pdf = fn(f64) -> f64;

fn uniform(_: f64) -> f64 {
    1.0
}
fn linear(x: f64) -> f64 {
    2.0 * x
}
/// A narrow bump at 0.3 (σ = 0.02), normalised on the quadrature grid.
fn bump(x: f64) -> f64 {
    let g = |x: f64| (-(x - 0.3) * (x - 0.3) / (2.0 * 0.02 * 0.02)).exp();
    thread_local!(static NORM: f64 = integrate(|x| (-(x - 0.3) * (x - 0.3) / (2.0 * 0.02 * 0.02)).exp()));
    NORM.with(|n| g(x) / n)
}
/// Covers only [0, ½).
fn left_half(x: f64) -> f64 {
    if x < 0.5 { 2.0 } else { 0.0 }
}

/// An integrand on [0, 1] and its name.
type Integrand = (&'static str, fn(f64) -> f64);

/// Integrands with their names.
fn integrands() -> Vec<Integrand> {
    vec![
        ("1 + x²", |x| 1.0 + x * x),
        ("bump·(1 + x) + 0.05", |x| bump(x) * (1.0 + x) + 0.05),
        ("step at 0.7", |x| if x < 0.7 { 1.0 } else { 0.2 }),
    ]
}

/// Per-strategy (n, pdf) at x, for the weights.
fn at(strategies: &[(u32, Pdf)], x: f64) -> Vec<(u32, f64)> {
    strategies.iter().map(|&(n, p)| (n, p(x))).collect()
}

/// `E[F] = Σᵢ ∫ wᵢ f` and `Var F = Σᵢ (1/nᵢ) (∫ wᵢ² f²/pᵢ − (∫ wᵢ f)²)` of the
/// multi-sample estimator, by quadrature, for any weighting `w(i, x)`.
fn moments(
    strategies: &[(u32, Pdf)],
    f: fn(f64) -> f64,
    w: &dyn Fn(usize, f64) -> f64,
) -> (f64, f64) {
    let (mut mean, mut var) = (0.0, 0.0);
    for (i, &(n, p)) in strategies.iter().enumerate() {
        let m1 = integrate(|x| w(i, x) * f(x));
        let m2 = integrate(|x| {
            if p(x) > 0.0 {
                (w(i, x) * f(x)).powi(2) / p(x)
            } else {
                0.0
            }
        });
        mean += m1;
        var += (m2 - m1 * m1) / n as f64;
    }
    (mean, var)
}

fn heuristic_weight(h: Heuristic, strategies: &[(u32, Pdf)]) -> impl Fn(usize, f64) -> f64 + '_ {
    move |i, x| h.weight64(i, &at(strategies, x))
}

#[test]
fn mis_is_unbiased_exactly_when_the_strategies_cover_the_integrand() {
    let sets: Vec<Vec<(u32, Pdf)>> = vec![
        vec![(1, uniform), (1, bump)],
        vec![(2, linear), (3, bump), (1, left_half)],
        vec![(1, left_half), (4, uniform)],
    ];
    for (name, f) in integrands() {
        let truth = integrate(f);
        for s in &sets {
            for h in HEURISTICS {
                let (mean, _) = moments(s, f, &heuristic_weight(h, s));
                // Σᵢ wᵢ = 1 to a few f64 ulps at each of M points; the two sums of M
                // terms then differ by ≤ M · 4ε₆₄ · max f ≈ 2e-11 (max f ≤ 25).
                assert!(
                    (mean - truth).abs() <= 1e-9,
                    "{name}, {h:?}: E[F] = {mean} vs ∫f = {truth}"
                );
            }
        }
        // `linear` has pdf 0 at x = 0 only (measure zero); `left_half` alone misses
        // [½, 1]: there no weight can be 1, and the estimator loses exactly ∫_{½}^{1} f.
        let s: Vec<(u32, Pdf)> = vec![(1, left_half), (2, left_half)];
        let (mean, _) = moments(&s, f, &heuristic_weight(Heuristic::Balance, &s));
        let missing = integrate(|x| if x >= 0.5 { f(x) } else { 0.0 });
        assert!(
            (truth - mean - missing).abs() <= 1e-9,
            "{name}: bias {} vs uncovered ∫ {missing}",
            truth - mean
        );
    }
}

#[test]
fn veach_theorem_9_2_the_balance_heuristic_is_nearly_optimal() {
    // Other weightings tried: the other heuristics, constant ½–½, and x-dependent
    // linear blends; all are valid (≥ 0, summing to 1, zero where a pdf is zero) for
    // these full-support strategies.
    type W = Box<dyn Fn(usize, f64) -> f64>;
    let blends: Vec<(&str, W)> = vec![
        ("½–½", Box::new(|_, _| 0.5)),
        (
            "x, 1 − x",
            Box::new(|i, x| if i == 0 { x } else { 1.0 - x }),
        ),
        ("0.9, 0.1", Box::new(|i, _| if i == 0 { 0.9 } else { 0.1 })),
    ];
    for counts in [(1u32, 1u32), (1, 3), (4, 2)] {
        let s: Vec<(u32, Pdf)> = vec![(counts.0, uniform), (counts.1, bump)];
        let n_min = counts.0.min(counts.1) as f64;
        let n_sum = (counts.0 + counts.1) as f64;
        for (name, f) in integrands() {
            let mu = integrate(f);
            let (_, balance) = moments(&s, f, &heuristic_weight(Heuristic::Balance, &s));
            let bound = (1.0 / n_min - 1.0 / n_sum) * mu * mu;
            let mut others: Vec<(String, f64)> = HEURISTICS[1..]
                .iter()
                .map(|&h| (format!("{h:?}"), moments(&s, f, &heuristic_weight(h, &s)).1))
                .collect();
            others.extend(
                blends
                    .iter()
                    .map(|(n, w)| (n.to_string(), moments(&s, f, w.as_ref()).1)),
            );
            for (other, var) in others {
                // Both variances are quadratures of the same grid: exact to ~1e-12
                // relative; the theorem leaves no slack to tune.
                assert!(
                    balance <= var + bound + 1e-12 * var.abs(),
                    "n = {counts:?}, {name}: balance {balance} > {other} {var} + {bound}"
                );
            }
        }
    }
}

#[test]
fn the_power_heuristic_wins_when_one_pdf_dominates_and_loses_elsewhere() {
    // A narrow bump on a low floor: where f is large, the bump strategy's pdf is ~20×
    // the uniform one. The balance heuristic still gives the uniform strategy a 1/20
    // share there, with f/p_uniform large; the power heuristic suppresses it (Veach §9.2.3).
    let s: Vec<(u32, Pdf)> = vec![(1, uniform), (1, bump)];
    let peaked: fn(f64) -> f64 = |x| bump(x) + 0.02;
    let (_, bal) = moments(&s, peaked, &heuristic_weight(Heuristic::Balance, &s));
    let (_, pow) = moments(&s, peaked, &heuristic_weight(Heuristic::Power(2.0), &s));
    println!("bump + 0.02: variance balance {bal:.5}, power {pow:.5}");
    assert!(pow < 0.9 * bal, "power {pow} vs balance {bal}");
    // A smooth integrand that both strategies sample comparably: the power heuristic's
    // sharper switching costs more than it saves, and balance wins.
    let smooth: fn(f64) -> f64 = |x| 1.0 + x;
    let s: Vec<(u32, Pdf)> = vec![(1, uniform), (1, linear)];
    let (_, bal) = moments(&s, smooth, &heuristic_weight(Heuristic::Balance, &s));
    let (_, pow) = moments(&s, smooth, &heuristic_weight(Heuristic::Power(2.0), &s));
    println!("1 + x with uniform and linear: variance balance {bal:.5}, power {pow:.5}");
    assert!(bal < pow, "balance {bal} vs power {pow}");
}

#[test]
fn one_sample_mis_has_at_least_the_variance_of_multi_sample() {
    // N samples split as nᵢ = cᵢ N (multi-sample, balance) against N one-sample draws
    // with selection probabilities cᵢ: Var₁/N = (∫ f²/Σ cⱼpⱼ − μ²)/N.
    let n_total = 4u32;
    for (c0, pdfs) in [
        (0.5, [uniform as Pdf, bump as Pdf]),
        (0.25, [uniform as Pdf, linear as Pdf]),
    ] {
        let c = [c0, 1.0 - c0];
        let counts = [
            (c[0] * n_total as f64) as u32,
            (c[1] * n_total as f64) as u32,
        ];
        let s: Vec<(u32, Pdf)> = vec![(counts[0], pdfs[0]), (counts[1], pdfs[1])];
        for (name, f) in integrands() {
            let mu = integrate(f);
            let one = (integrate(|x| f(x) * f(x) / (c[0] * pdfs[0](x) + c[1] * pdfs[1](x)))
                - mu * mu)
                / n_total as f64;
            let (_, multi) = moments(&s, f, &heuristic_weight(Heuristic::Balance, &s));
            assert!(
                one >= multi * (1.0 - 1e-12),
                "{name}: one-sample {one} < multi-sample {multi}"
            );
            println!("{name}, c = {c:?}: one-sample {one:.5e} ≥ multi-sample {multi:.5e}");
        }
    }
}

// ---- Monte Carlo through Warps -------------------------------------------------------

/// Uniform on the unit square, as a Warp.
struct UniformSquare;
impl Warp for UniformSquare {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        u
    }
    fn pdf(&self, p: Vec2) -> f32 {
        if (0.0..=1.0).contains(&p.x) && (0.0..=1.0).contains(&p.y) {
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

/// Each Monte Carlo mean below is compared with the truth at 4σ: two-sided 6.3e-5 per
/// comparison, 2.5e-3 for the 40 comparisons of this test — rare, and its standard
/// error comes from the same samples (10⁴ repetitions, so the Student-t and normal
/// quantiles agree to 10⁻⁴).
const SIGMAS: f64 = 4.0;

#[test]
fn mis_estimators_are_unbiased_by_monte_carlo() {
    // A table that roughly follows the integrand's bump, and the uniform square.
    let bump2 = |p: Vec2| (-((p.x - 0.7).powi(2) + (p.y - 0.4).powi(2)) / 0.01).exp();
    let table: Vec<f32> = (0..32 * 32)
        .map(|k| {
            0.05 + bump2(Vec2::new(
                ((k % 32) as f32 + 0.5) / 32.0,
                ((k / 32) as f32 + 0.5) / 32.0,
            ))
        })
        .collect();
    let env = Distribution2D::new(&table, 32, 32).unwrap();
    let f = |p: Vec2| (p.x * p.y + 5.0 * bump2(p)) as f64;
    // ∫∫ xy = 1/4; the bump's integral on the square by fine quadrature (it is ~π·0.01,
    // truncated a little by the square's edges).
    let n = 2000;
    let bump_integral: f64 = (0..n * n)
        .map(|k| {
            bump2(Vec2::new(
                ((k % n) as f32 + 0.5) / n as f32,
                ((k / n) as f32 + 0.5) / n as f32,
            )) as f64
        })
        .sum::<f64>()
        / (n * n) as f64;
    let truth = 0.25 + 5.0 * bump_integral;
    let strategies: [&dyn Warp<Point = Vec2>; 2] = [&UniformSquare, &env];
    let mut rng = common::rng(500);
    for h in HEURISTICS {
        for counts in [[1, 1], [3, 1], [1, 4], [2, 0]] {
            let e = multi_sample(&strategies, &counts, h, f, 10_000, || {
                Vec2::new(rng.random(), rng.random())
            });
            assert!(
                e.mean.is_finite() && e.sigmas_from(truth).abs() < SIGMAS,
                "{h:?}, n = {counts:?}: {e} vs {truth}"
            );
        }
        let c = [0.3, 0.7];
        let e = one_sample(&strategies, &c, h, f, 40_000, || {
            (rng.random(), Vec2::new(rng.random(), rng.random()))
        });
        assert!(
            e.sigmas_from(truth).abs() < SIGMAS,
            "one-sample {h:?}: {e} vs {truth}"
        );
        println!("∫ f = {truth:.6}; one-sample {h:?}: {e}");
    }
    // Directions: a cosine lobe and a power-cosine lobe for ∫ cos⁴θ dω = 2π/5.
    let lobes: [&dyn Warp<Point = Vec3>; 2] = [&CosineHemisphere, &PowerCosine::new(8.0)];
    let g = |w: Vec3| (w.z.max(0.0) as f64).powi(4);
    let truth = 2.0 * std::f64::consts::PI / 5.0;
    for h in HEURISTICS {
        let e = multi_sample(&lobes, &[1, 1], h, g, 10_000, || {
            Vec2::new(rng.random(), rng.random())
        });
        assert!(
            e.sigmas_from(truth).abs() < SIGMAS,
            "lobes {h:?}: {e} vs {truth}"
        );
    }
}
