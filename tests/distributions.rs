//! §1.4 — tabulated distributions: `Distribution1D` (continuous and discrete),
//! `Distribution2D` through all five checks, and the alias table, over tables with zeros
//! and a huge dynamic range.

mod common;

use common::verify::verify;
use glam::Vec2;
use pathmath::sampling::*;
use pathmath::testing::{self, Checks, ChiSquareConfig};
use rand::RngExt;

/// Chi-square tests in this file (Šidák): 3 tables × 4 (Distribution2D, Hierarchical2D,
/// CompactDistribution2D, 1-D continuous), 3 × 2 discrete (Distribution1D, AliasTable), 1
/// wrong table.
const CHI2_TESTS: usize = 19;
fn checks() -> Checks {
    common::verify::checks(CHI2_TESTS)
}

/// Test tables. Sizes divide the harness's grid (48 cells × 6 sub-cells = 288 per axis),
/// so that every chi-square cell is a union of whole table cells or lies inside one and
/// the midpoint rule integrates the piecewise-constant pdf exactly.
fn tables() -> Vec<(&'static str, Vec<f32>, usize, usize)> {
    let mut rng = common::rng(300);
    // Smooth, like a sky: 48 × 24.
    let sky: Vec<f32> = (0..48 * 24)
        .map(|k| {
            let (x, y) = ((k % 48) as f32 / 48.0, (k / 48) as f32 / 24.0);
            0.2 + (6.0 * x).sin().powi(2) * (1.0 - y)
                + 5.0 * (-((x - 0.7).powi(2) + (y - 0.2).powi(2)) * 200.0).exp()
        })
        .collect();
    // Zeros: a sparse 16 × 16 table with three quarters of the cells exactly 0.
    let sparse: Vec<f32> = (0..256)
        .map(|_| {
            if rng.random::<f32>() < 0.75 {
                0.0
            } else {
                rng.random::<f32>()
            }
        })
        .collect();
    // Dynamic range 10⁻³⁰ to 10³⁰ (and zeros): 12 × 8. Only the large cells get samples;
    // the tiny ones must neither vanish from the CDF nor be drawn.
    let wild: Vec<f32> = (0..96)
        .map(|k| {
            if k % 7 == 0 {
                0.0
            } else {
                10f32.powi(rng.random_range(-30..=30))
            }
        })
        .collect();
    vec![
        ("sky 48×24", sky, 48, 24),
        ("sparse 16×16", sparse, 16, 16),
        ("dynamic range 12×8", wild, 12, 8),
    ]
}

#[test]
fn distribution_2d_passes_every_check() {
    for (k, (name, f, w, h)) in tables().into_iter().enumerate() {
        check_table(
            name,
            &Distribution2D::new(&f, w, h).unwrap(),
            &f,
            w,
            h,
            310 + k as u64,
        );
    }
}

/// The pyramid's walk is another map from the square with the same density: the same
/// tables, the same checks.
#[test]
fn hierarchical_2d_passes_every_check() {
    for (k, (name, f, w, h)) in tables().into_iter().enumerate() {
        check_table(
            name,
            &Hierarchical2D::new(&f, w, h).unwrap(),
            &f,
            w,
            h,
            320 + k as u64,
        );
    }
}

/// The fixed-point table: the same tables through `verify`, and its pdf is the table over
/// its mean up to what the fixed point allows (`CompactDistribution2D`): for a row, and
/// for a cell in its row, of share s, one unit of rounding in U = 2³² − 1 and what the m
/// bins lifted to the floor of 257 units took, `1/(U s) + 257 m/U`; m is at most the k
/// positive bins. A bin that was lifted itself only needs a positive density.
#[test]
fn compact_2d_passes_every_check() {
    for (k, (name, f, w, h)) in tables().into_iter().enumerate() {
        let d = CompactDistribution2D::new(&f, w, h).unwrap();
        verify(name, &d, 330 + k as u64, &checks());
        let total: f64 = f.iter().map(|&x| x as f64).sum();
        let row_sum = |y: usize| f[y * w..(y + 1) * w].iter().map(|&x| x as f64).sum::<f64>();
        let positive = |v: &[f64]| v.iter().filter(|&&x| x > 0.0).count() as f64;
        let rows: Vec<f64> = (0..h).map(row_sum).collect();
        for (i, &v) in f.iter().enumerate() {
            let (x, y) = (i % w, i / w);
            let p = Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
            let got = d.pdf(p) as f64;
            if v == 0.0 {
                assert_eq!(got, 0.0, "{name}: cell {i} has weight 0");
                continue;
            }
            let row: Vec<f64> = f[y * w..(y + 1) * w].iter().map(|&x| x as f64).collect();
            let slack =
                |share: f64, k: f64| 1.0 / (u32::MAX as f64 * share) + 257.0 * k / u32::MAX as f64;
            let (s_row, s_cell) = (rows[y] / total, v as f64 / rows[y]);
            // Plus the f32 rounding of the density, 6e-8 of it: 1e-7.
            let allowed = slack(s_row, positive(&rows)) + slack(s_cell, positive(&row)) + 1e-7;
            let expect = v as f64 / (total / f.len() as f64);
            assert!(got > 0.0, "{name}: cell {i} has weight {v} but density 0");
            // A lifted bin (a weight 10⁻³⁰ beside 10³⁰: share below 257/U) has a density
            // of its own, and only its positivity is asserted.
            if s_row * (u32::MAX as f64) > 257.0 && s_cell * (u32::MAX as f64) > 257.0 {
                assert!(
                    ((got - expect) / expect).abs() <= allowed,
                    "{name}: cell {i}: {got} vs {expect}, allowed {allowed:.2e}"
                );
            }
        }
    }
}

/// `verify`, and the pdf is the table over its mean, cell by cell.
fn check_table(name: &str, d: &impl Warp<Point = Vec2>, f: &[f32], w: usize, h: usize, seed: u64) {
    verify(name, d, seed, &checks());
    let mean = f.iter().map(|&x| x as f64).sum::<f64>() / f.len() as f64;
    for (i, &v) in f.iter().enumerate() {
        let p = Vec2::new(
            ((i % w) as f32 + 0.5) / w as f32,
            ((i / w) as f32 + 0.5) / h as f32,
        );
        // f32 rounding of a value computed in f64 (1e-5 relative leaves a wide margin
        // over 2⁻²⁴), except below f32's normal range, where it may flush to 0.
        let expect = v as f64 / mean;
        assert!(
            ((d.pdf(p) as f64) - expect).abs() <= 1e-5 * expect + f32::MIN_POSITIVE as f64,
            "{name}: cell {i}: {} vs {expect}",
            d.pdf(p)
        );
    }
}

/// A 1-D distribution as a warp of the square: x from the table, y = u₁.
struct OneD(Distribution1D);
impl Warp for OneD {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        Vec2::new(self.0.sample_continuous(u.x).x, u.y)
    }
    fn pdf(&self, p: Vec2) -> f32 {
        if (0.0..=1.0).contains(&p.y) {
            self.0.pdf(p.x)
        } else {
            0.0
        }
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        Some(Vec2::new(self.0.invert(p.x)?, p.y))
    }
    fn domain(&self) -> Domain {
        Domain::Square
    }
}

#[test]
fn distribution_1d_continuous_passes_every_check() {
    for (k, (name, f, _, _)) in tables().into_iter().enumerate() {
        // The first 96 weights of each table: 96 divides the chi-square grid's 288
        // sub-cells, so the expected counts are exact.
        let f: Vec<f32> = f.into_iter().take(96).collect();
        verify(
            &format!("1-D {name} (96 bins)"),
            &OneD(Distribution1D::new(&f).unwrap()),
            320 + k as u64,
            &checks(),
        );
    }
}

/// Sampling an index: the discrete chi-square of the harness against the normalised
/// weights, for `Distribution1D::sample_discrete` and for the alias table.
#[test]
fn discrete_sampling_matches_the_weights() {
    for (k, (name, f, _, _)) in tables().into_iter().enumerate() {
        let total: f64 = f.iter().map(|&x| x as f64).sum();
        let pmf: Vec<f64> = f.iter().map(|&x| x as f64 / total).collect();
        let d = Distribution1D::new(&f).unwrap();
        let alias = AliasTable::new(&f).unwrap();
        for (i, &p) in pmf.iter().enumerate() {
            // pmf = weight / sum in f64, rounded once to f32 (relative 6e-8; 1e-6 leaves
            // room). Entries whose probability is below f32's smallest value (1.4e-45)
            // are dropped by design, hence the absolute 3e-45.
            assert!(
                ((d.pmf(i) as f64) - p).abs() <= 1e-6 * p + 3e-45,
                "{name} bin {i}: {} vs {p}",
                d.pmf(i),
            );
            assert!(
                ((alias.pmf(i) as f64) - p).abs() <= 1e-6 * p + 3e-45,
                "{name} alias {i}"
            );
        }
        let config = checks()
            .seed(common::stream_seed(330 + k as u64))
            .chi_square;
        let r = testing::chi_square_discrete(|u| d.sample_discrete(u).index, &pmf, &config);
        assert!(r.passed(), "{name}: Distribution1D discrete: {r}");
        let r = testing::chi_square_discrete(
            |u| alias.sample(u).index,
            &pmf,
            &ChiSquareConfig {
                seed: config.seed ^ 1,
                ..config
            },
        );
        assert!(r.passed(), "{name}: alias table: {r}");
        println!("{name}: discrete and alias pass");
    }
}

#[test]
fn the_alias_table_holds_exactly_the_weights() {
    // Structure, not statistics: the probability that each index is drawn, recomputed
    // from the buckets, equals its weight over the sum to f64 rounding (each bucket's
    // split is one subtraction; ≤ n of them accumulate into one index: n ε₆₄ ≈ 1e-13).
    for (name, f, _, _) in tables() {
        let alias = AliasTable::new(&f).unwrap();
        let total: f64 = f.iter().map(|&x| x as f64).sum();
        for (i, p) in alias.implied_pmf().into_iter().enumerate() {
            let want = f[i] as f64 / total;
            assert!(
                (p - want).abs() <= 1e-13,
                "{name}: index {i}: {p} vs {want}"
            );
            if f[i] == 0.0 {
                assert_eq!(p, 0.0, "{name}: zero weight {i} can be drawn");
            }
        }
    }
    let mut rng = common::rng(340);
    for n in [1usize, 2, 3, 17, 1000] {
        let w: Vec<f32> = (0..n)
            .map(|_| rng.random::<f32>() * 10f32.powi(rng.random_range(-5..5)))
            .collect();
        let alias = AliasTable::new(&w).unwrap();
        let total: f64 = w.iter().map(|&x| x as f64).sum();
        let err = alias
            .implied_pmf()
            .iter()
            .zip(&w)
            .map(|(p, &x)| (p - x as f64 / total).abs())
            .fold(0.0, f64::max);
        assert!(err <= 1e-13, "n = {n}: {err}");
    }
}

#[test]
fn zero_weight_bins_are_never_drawn_even_at_the_ends() {
    for (name, f, w, h) in tables() {
        let d1 = Distribution1D::new(&f).unwrap();
        let d2 = Distribution2D::new(&f, w, h).unwrap();
        let alias = AliasTable::new(&f).unwrap();
        let edges = [
            0.0f32,
            f32::EPSILON / 2.0,
            0.5,
            1.0 - f32::EPSILON / 2.0,
            1.0,
        ];
        for &a in &edges {
            let DiscreteSample { index: i, pmf } = d1.sample_discrete(a);
            assert!(f[i] > 0.0 && pmf > 0.0, "{name}: u = {a} drew bin {i}");
            let ContinuousSample { x, pdf, index: i } = d1.sample_continuous(a);
            assert!(
                f[i] > 0.0 && d1.pdf(x) == pdf && (0.0..=1.0).contains(&x),
                "{name}: u = {a}: x = {x} in bin {i}"
            );
            assert!(f[alias.sample(a).index] > 0.0, "{name}: alias at u = {a}");
            for &b in &edges {
                // The drawn cell has weight (its density may still be below f32's
                // range in the dynamic-range table: 10⁻³⁰/10³⁰).
                let (p, pdf) = d2.sample_with_pdf(Vec2::new(a, b));
                // In f64, as the table bins: p.x · w in f32 may round up onto the next cell.
                let cell = ((p.y as f64 * h as f64) as usize).min(h - 1) * w
                    + ((p.x as f64 * w as f64) as usize).min(w - 1);
                assert!(
                    f[cell] > 0.0 && d2.pdf(p) == pdf,
                    "{name}: u = ({a}, {b}) → {p}, pdf {pdf} vs {}",
                    d2.pdf(p)
                );
            }
        }
    }
}

/// A table sampled correctly but whose pdf forgets the normalisation by the mean.
struct Unnormalised(Distribution2D, f32);
impl Warp for Unnormalised {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        self.0.sample_with_pdf(u).0
    }
    fn pdf(&self, p: Vec2) -> f32 {
        self.0.pdf(p) * self.1
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        self.0.invert(p)
    }
    fn domain(&self) -> Domain {
        Domain::Square
    }
}

#[test]
fn an_unnormalised_table_fails() {
    let (_, f, w, h) = tables().swap_remove(0);
    let mean = f.iter().sum::<f32>() / f.len() as f32;
    let warp = Unnormalised(Distribution2D::new(&f, w, h).unwrap(), mean);
    assert!(!testing::normalisation(&warp, 256).passed());
    assert!(
        !testing::chi_square(&warp, &checks().seed(common::stream_seed(350)).chi_square).passed()
    );
}
