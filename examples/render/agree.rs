//! The statistics the path tracers' tests compare renders with (the `pathtracer` and
//! `bdpt` examples' tests both include this file): regions of an image and their standard
//! errors, from per-pixel paths or from batch means; comparisons at a family-wise 1 %
//! (Šidák) with the resolution each must have, retried on an independent render when
//! flagged; and the stored region tables of long renders by other estimators.
#![allow(dead_code)] // each renderer uses a different subset

use crate::film::Film;

/// The seed of every test render: `PATHMATH_TEST_SEED` when set, as in the crate's
/// statistical tests, 11 otherwise.
pub fn seed() -> u64 {
    std::env::var("PATHMATH_TEST_SEED")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(11)
}

/// The render seed of `stream` (< 10⁶) under the test seed: distinct for every stream and
/// test seed, so that renders compared with each other, and the same render under two
/// test seeds of a sweep, are independent.
pub fn render_seed(stream: u64) -> u64 {
    seed() * 1_000_000 + stream
}

/// A region's mean over its pixels and the standard error of that mean (from each pixel's
/// paths: the pixels are independent).
pub fn region(
    film: &Film,
    w: u32,
    xs: std::ops::Range<u32>,
    ys: std::ops::Range<u32>,
) -> (f64, f64) {
    let (mut sum, mut var, mut n) = (0.0, 0.0, 0.0);
    for y in ys {
        for x in xs.clone() {
            let p = &film.stats[(y * w + x) as usize];
            sum += p.mean();
            var += p.standard_error().powi(2);
            n += 1.0;
        }
    }
    (sum / n, var.sqrt() / n)
}

/// One comparison of two estimates: the z-score of their difference, and the standard
/// error of the difference relative to the reference (the test's resolution).
#[derive(Clone, Debug)]
pub struct Comparison {
    pub what: String,
    pub z: f64,
    pub relative_se: f64,
    pub difference: f64,
    /// Degrees of freedom of the standard error when it comes from batch means (Student
    /// t), `None` when from per-path variances over many paths (normal).
    pub dof: Option<f64>,
}

/// The two-sided critical value of `z` for `tests` comparisons at a family-wise level of
/// 1 % (Šidák: each at `1 − 0.99^(1/tests)`), from the normal distribution.
pub fn z_critical(tests: usize) -> f64 {
    use statrs::distribution::{ContinuousCDF, Normal};
    let alpha = 1.0 - 0.99f64.powf(1.0 / tests as f64);
    Normal::new(0.0, 1.0)
        .unwrap()
        .inverse_cdf(1.0 - alpha / 2.0)
}

/// The same from Student's t with `dof` degrees of freedom.
pub fn t_critical(tests: usize, dof: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    let alpha = 1.0 - 0.99f64.powf(1.0 / tests as f64);
    StudentsT::new(0.0, 1.0, dof)
        .unwrap()
        .inverse_cdf(1.0 - alpha / 2.0)
}

/// The critical value of a comparison's |z| in a family of `family` at a family-wise 1 %:
/// Student t for batch means, the normal otherwise.
pub fn critical(c: &Comparison, family: usize) -> f64 {
    c.dof
        .map_or_else(|| z_critical(family), |dof| t_critical(family, dof))
}

/// Each render's comparisons whose |z| is beyond the family's critical value are tried
/// again on an independent render with more paths, whose result stands in their place:
/// `runs` holds each render's range in `all` and how to make its independent retry.
///
/// Why this keeps the test's level and its power. A correct estimator now fails only if
/// the independent retry fails too, which it does at the family's level or less. A bias
/// at a comparison's resolution is 5 standard errors of the first render, flagged as
/// often as the single-stage test would fail, and ≥ 7 of a retry with ≥ 2× the paths,
/// which then fails for certain: the power is the single-stage test's. Why it is needed:
/// light sampling's paths are bounded above with a tail towards small values, and at
/// |z| ≈ 4.8 the right tail of their z is about twice the normal one (Edgeworth:
/// `φ(z) γ (2z² + 1)/(6√n)` at skewness γ ≈ −1, n = 2048), which neither Student t nor
/// batch means change: batches keep the mean's skewness `γ/√n`. Caustic paths through
/// glass have heavy tails too.
pub fn retry_flagged(
    all: &mut [(Comparison, f64)],
    family: usize,
    runs: Vec<(
        std::ops::Range<usize>,
        Box<dyn Fn() -> Vec<(Comparison, f64)> + '_>,
    )>,
) {
    for (range, retry) in runs {
        let start = range.start;
        let flagged: Vec<usize> = range
            .filter(|&k| !(all[k].0.z.abs() <= critical(&all[k].0, family)))
            .collect();
        if flagged.is_empty() {
            continue;
        }
        let again = retry();
        for k in flagged {
            let (mut c, resolution) = again[k - start].clone();
            println!("retried: {} → {}", all[k].0.what, c.what);
            c.what = format!("{} (retried on an independent render)", c.what);
            all[k] = (c, resolution);
        }
    }
}

/// Checks comparisons at a family-wise level of 1 %, after checking that each has the
/// resolution it is meant to have: its standard error must be at most `resolution` / 5
/// of the reference (a difference of `resolution` is then 5 standard errors). A test
/// whose noise hides the bias it is for fails here instead of passing.
pub fn assert_agree(comparisons: &[(Comparison, f64)], family: usize) {
    let critical = |c: &Comparison| critical(c, family);
    // For the log: how close the worst comparison came to each limit.
    let worst = |f: &dyn Fn(&(Comparison, f64)) -> f64| {
        comparisons
            .iter()
            .max_by(|a, b| f(a).total_cmp(&f(b)))
            .map(|c| (f(c), c.0.what.clone()))
    };
    if let Some((r, what)) = worst(&|(c, res)| c.relative_se / (res / 5.0)) {
        println!("largest standard error: {:.2} of the allowed, {what}", r);
    }
    if let Some((r, what)) = worst(&|(c, _)| c.z.abs() / critical(c)) {
        println!("largest |z|: {:.2} of the allowed, {what}", r);
    }
    for (c, resolution) in comparisons {
        let z_max = critical(c);
        assert!(
            c.z.is_finite() && c.relative_se.is_finite(),
            "{}: not finite",
            c.what
        );
        assert!(
            c.relative_se <= resolution / 5.0,
            "{}: the standard error {:.3} % is above {:.3} %: this comparison could not see a {:.1} % bias",
            c.what,
            100.0 * c.relative_se,
            100.0 * resolution / 5.0,
            100.0 * resolution
        );
        assert!(
            c.z.abs() <= z_max,
            "{}: {:+.3} % = {:+.2} standard errors (family-wise 1 % allows {z_max:.2})",
            c.what,
            100.0 * c.difference,
            c.z
        );
    }
}

/// A stored reference: the region table of a long render by another estimator (written
/// by the tests' `write_region_reference`), `(k, rx, ry, mean, se)` per line.
pub fn stored_regions(text: &str) -> Vec<(u32, u32, u32, f64, f64)> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            (
                f[0].parse().unwrap(),
                f[1].parse().unwrap(),
                f[2].parse().unwrap(),
                f[3].parse().unwrap(),
                f[4].parse().unwrap(),
            )
        })
        .collect()
}

/// A region's mean over independent `batches` and its standard error from their spread
/// (`batches.len() − 1` degrees of freedom).
pub fn batch_mean(
    batches: &[Film],
    w: u32,
    xs: std::ops::Range<u32>,
    ys: std::ops::Range<u32>,
) -> (f64, f64) {
    let means: Vec<f64> = batches
        .iter()
        .map(|s| region(s, w, xs.clone(), ys.clone()).0)
        .collect();
    let k = means.len() as f64;
    let m = means.iter().sum::<f64>() / k;
    (
        m,
        (means.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (k - 1.0) / k).sqrt(),
    )
}

/// Compares `batches` of a render with a stored reference: over the whole image at
/// `resolution` (relative), over 2 × 2 regions at twice that (relative to each region's
/// mean), and over 4 × 4 regions at four times that, relative to the region's mean or the
/// image's, whichever is larger (a dark corner would otherwise need several times the
/// paths of the rest; a bias there of that size relative to the image is still caught).
pub fn compare_with_stored(
    what: &str,
    batches: &[Film],
    (w, h): (u32, u32),
    table: &[(u32, u32, u32, f64, f64)],
    resolution: f64,
) -> Vec<(Comparison, f64)> {
    assert_eq!(
        table.len(),
        1 + 4 + 16,
        "{what}: the stored reference has the wrong number of regions"
    );
    let image_mean = table[0].3;
    let k_b = batches.len() as f64;
    table
        .iter()
        .map(|&(k, rx, ry, mb, sb)| {
            let (ma, sa) = batch_mean(
                batches,
                w,
                rx * w / k..(rx + 1) * w / k,
                ry * h / k..(ry + 1) * h / k,
            );
            let se = (sa * sa + sb * sb).sqrt();
            let scale = if k == 4 { mb.max(image_mean) } else { mb };
            let c = Comparison {
                what: format!(
                    "{what}, {k}×{k} region ({rx}, {ry}): {ma:.5} ± {sa:.5} vs {mb:.5} ± {sb:.5}"
                ),
                z: (ma - mb) / se,
                relative_se: se / scale,
                difference: (ma - mb) / scale,
                // The reference's standard error (10⁹ paths, a few times smaller than the
                // batches') is treated as known: t with the batches' dof is conservative.
                dof: Some(k_b - 1.0),
            };
            (c, resolution * k as f64)
        })
        .collect()
}
