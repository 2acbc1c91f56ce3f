//! Check 2: Pearson's chi-square test of a warp's samples against its integrated pdf,
//! and its discrete form for light selection and alias tables.

use std::fmt;

use glam::Vec2;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use statrs::distribution::{ChiSquared, ContinuousCDF};

use super::DomainPoint;
use super::charts::{Chart, charts, in_domain};
use super::quadrature::{cell_integrals, rect_integrals};
use crate::sampling::Warp;

/// Chi-square cells whose count is more than 3σ off (or that have samples but expect
/// fewer than 5) are re-integrated with this many times more sub-cells per axis.
const REFINE_SPARSE: usize = 16;

/// At most this many chi-square cells are re-integrated, and this many a second time
/// (each of those costs (256 · sub)² pdf evaluations).
const REFINE_BUDGET: usize = 512;
const REFINE_BUDGET_FINE: usize = 8;

/// Settings of [`chi_square`].
#[derive(Clone, Copy, Debug)]
pub struct ChiSquareConfig {
    /// Number of samples (10⁶ by default).
    pub samples: usize,
    /// Cells per axis of the main chart (a second, coarser chart covers the rest of a
    /// [`Domain::Cap`](crate::sampling::Domain::Cap) with a quarter of the rows).
    pub resolution: usize,
    /// Sub-grid per cell axis for integrating the expected counts (6 by default). The
    /// sub-cells must resolve the narrowest feature of the density — a few across a GGX
    /// lobe's fan at grazing incidence, a sliver triangle's width — or the expected counts
    /// are wrong and a correct warp fails at large sample counts.
    pub sub: usize,
    /// Seed of the generator of `u`.
    pub seed: u64,
    /// Significance level of the whole run, before the Šidák correction.
    pub alpha: f64,
    /// Number of tests in the run, for the Šidák correction `1 − (1 − α)^(1/tests)`.
    pub tests: usize,
}

impl Default for ChiSquareConfig {
    fn default() -> Self {
        ChiSquareConfig {
            samples: 1_000_000,
            resolution: 48,
            sub: 6,
            seed: 1,
            alpha: 0.01,
            tests: 1,
        }
    }
}

/// The result of [`chi_square`].
#[must_use = "a report that is not looked at checks nothing"]
#[derive(Clone, Debug)]
pub struct ChiSquareReport {
    /// Pearson's statistic Σ (observed − expected)² / expected over the pooled cells.
    pub statistic: f64,
    /// Degrees of freedom: pooled cells − 1.
    pub dof: usize,
    /// P(χ² ≥ statistic) under the null hypothesis.
    pub p_value: f64,
    /// The Šidák-corrected significance level the p-value is compared with.
    pub alpha_corrected: f64,
    /// Samples that were not finite, fell outside the domain, or fell where the warp's
    /// own pdf is 0 in a cell where it integrates to 0: any one is a failure on its own.
    pub impossible: usize,
    /// Observed counts per cell of the main chart (row-major, `resolution²`), for plots.
    pub observed: Vec<f64>,
    /// Expected counts per cell of the main chart.
    pub expected: Vec<f64>,
    /// Cells per axis of the main chart.
    pub resolution: usize,
    /// Samples drawn.
    pub samples: usize,
}

impl ChiSquareReport {
    /// No impossible sample and `p ≥ α` corrected.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.impossible == 0 && self.p_value >= self.alpha_corrected
    }
}

impl fmt::Display for ChiSquareReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "chi² = {:.1} on {} dof, p = {:.3e} (α = {:.3e}), {} impossible samples",
            self.statistic, self.dof, self.p_value, self.alpha_corrected, self.impossible
        )
    }
}

/// Check 2: Pearson's chi-square test of `samples` warped uniform points against the
/// pdf integrated over each chart cell. Cells with expected count below 5 are pooled
/// (smallest first, until the pool reaches 5), as in Mitsuba's `chi2.py`.
pub fn chi_square<W: Warp>(warp: &W, config: &ChiSquareConfig) -> ChiSquareReport
where
    W::Point: DomainPoint,
{
    let domain = warp.domain();
    let charts = charts(domain);
    let res = config.resolution.max(2);
    let dims: Vec<(usize, usize)> = charts
        .iter()
        .enumerate()
        .map(|(k, _)| {
            if k == 0 {
                (res, res)
            } else {
                ((res / 4).max(2), res)
            }
        })
        .collect();
    let mut expected = Vec::new();
    let mut offsets = Vec::new();
    for (c, &d) in charts.iter().zip(&dims) {
        offsets.push(expected.len());
        expected.extend(
            cell_integrals(warp, c, d, config.sub.max(1))
                .into_iter()
                .map(|m| m * config.samples as f64),
        );
    }
    let mut observed = vec![0.0f64; expected.len()];
    let mut zero_density_hits = vec![0usize; expected.len()];
    let mut impossible = 0usize;
    let mut rng = Pcg64::seed_from_u64(config.seed);
    for _ in 0..config.samples {
        let u = Vec2::new(open_unit(&mut rng), open_unit(&mut rng));
        let sample = warp.sample(u);
        let p = sample.to_vec3();
        if !(p.is_finite() && in_domain(domain, p)) {
            impossible += 1;
            continue;
        }
        let zero_density = warp.pdf(sample) <= 0.0;
        let cell = charts
            .iter()
            .zip(&dims)
            .zip(&offsets)
            .find_map(|((c, &(n0, n1)), &off)| {
                let (s0, s1) = c.coords(p)?;
                let i = ((s0 * n0 as f64) as usize).min(n0 - 1);
                let j = ((s1 * n1 as f64) as usize).min(n1 - 1);
                Some(off + i * n1 + j)
            });
        match cell {
            Some(k) => {
                observed[k] += 1.0;
                if zero_density {
                    zero_density_hits[k] += 1;
                }
            }
            None => impossible += 1,
        }
    }
    // A density can have support thinner than the sub-grid (the tips of a sliver
    // triangle), which the quadrature then misses in part or entirely. Cells whose count
    // is more than 3σ off the expectation, and cells with samples but fewer than 5
    // expected, are integrated again on a grid REFINE_SPARSE times finer per axis. The
    // samples only choose where to look harder; the expected count still comes from the
    // pdf alone (more accurately), so a wrong warp cannot pass by it: its deviations
    // survive an exact integral.
    let initial = expected.clone();
    // A budget of cells, so that a grossly wrong warp (every cell off) costs seconds, not
    // hours: a correct one needs a few dozen.
    let mut budget = (REFINE_BUDGET, REFINE_BUDGET_FINE);
    for ((c, &d), &off) in charts.iter().zip(&dims).zip(&offsets) {
        refine_cells(
            warp,
            c,
            d,
            &observed[off..],
            &mut expected[off..],
            config.samples as f64,
            config.sub,
            &mut budget,
        );
    }
    // A sample where the warp's own density is 0, in a cell where the density integrates
    // to 0, cannot come from that density. (At the boundary of the support — the rim of a
    // cosine lobe, hit when u₀ rounds to an edge — the density is 0 at the point but not
    // over its cell: that sample is legitimate.)
    impossible += (0..expected.len())
        .filter(|&k| expected[k] <= 0.0)
        .map(|k| zero_density_hits[k])
        .sum::<usize>();
    let (stat, dof, p_value) = pooled_statistic(&expected, &observed, &initial);
    let alpha_corrected = sidak(config);
    let n0 = res * res;
    ChiSquareReport {
        statistic: stat,
        dof,
        p_value,
        alpha_corrected,
        impossible,
        observed: observed[..n0].to_vec(),
        expected: expected[..n0].to_vec(),
        resolution: res,
        samples: config.samples,
    }
}

/// Re-integrates, on a grid `REFINE_SPARSE` times finer per axis, the cells of one chart
/// (`n` cells, row-major, from the start of `observed` and `expected`) whose count is
/// more than 3σ off the expectation, and cells with samples but fewer than 5 expected;
/// `scale` turns a cell's integral into its expected count. A density can have support
/// thinner than the sub-grid (the tips of a sliver triangle), which the quadrature then
/// misses in part or entirely. The samples only choose where to look harder; the
/// expected count still comes from the pdf alone (more accurately), so a wrong warp
/// cannot pass by it: its deviations survive an exact integral. `budget` counts the
/// cells that may still be refined, and refined a second time.
#[allow(clippy::too_many_arguments)]
pub(crate) fn refine_cells<W: Warp>(
    warp: &W,
    chart: &Chart,
    (n0, n1): (usize, usize),
    observed: &[f64],
    expected: &mut [f64],
    scale: f64,
    sub: usize,
    budget: &mut (usize, usize),
) where
    W::Point: DomainPoint,
{
    for i in 0..n0 {
        for j in 0..n1 {
            let k = i * n1 + j;
            let off = (observed[k] - expected[k]).abs() > 3.0 * expected[k].max(1.0).sqrt();
            if (off || (observed[k] > 0.0 && expected[k] < 5.0)) && budget.0 > 0 {
                budget.0 -= 1;
                let lo = (i as f64 / n0 as f64, j as f64 / n1 as f64);
                let hi = ((i + 1) as f64 / n0 as f64, (j + 1) as f64 / n1 as f64);
                expected[k] =
                    rect_integrals(warp, chart, lo, hi, (1, 1), sub.max(1) * REFINE_SPARSE)[0]
                        * scale;
                if observed[k] > 0.0 && expected[k] == 0.0 && budget.1 > 0 {
                    budget.1 -= 1;
                    // Still nothing where samples landed: a needle's tip. Once more,
                    // REFINE_SPARSE times finer again.
                    expected[k] = rect_integrals(
                        warp,
                        chart,
                        lo,
                        hi,
                        (1, 1),
                        sub.max(1) * REFINE_SPARSE * REFINE_SPARSE,
                    )[0] * scale;
                }
            }
        }
    }
}

/// The Šidák-corrected level `1 − (1 − α)^(1/tests)`.
pub(crate) fn sidak(config: &ChiSquareConfig) -> f64 {
    1.0 - (1.0 - config.alpha).powf(1.0 / config.tests.max(1) as f64)
}

/// Pearson's statistic over cells pooled until each expects ≥ 5 (smallest `key` first),
/// its degrees of freedom and p-value. The pooling order must not depend on the
/// observations: `key` is the expected count before any sample-guided refinement
/// (sorting by refined values would pool exactly the cells that were refined because
/// they held samples, and inflate the statistic).
///
/// Cells are taken in that order and added to the pool until it expects ≥ 5, then the pool
/// is one term of the statistic. The small cells, which come first, therefore join the
/// smallest large one when they do not reach 5 between them; whatever is left at the end
/// joins the last term. (Small cells once formed a group of their own even when they
/// expected less than 5 together: a group expecting 0.88 that received 5 samples, a
/// Poisson event of probability 0.2 %, added 19 to the statistic, which χ² reads as
/// 10⁻⁵; a table with a 10⁶⁰ range failed twice in 20 seeds at α = 7.7·10⁻⁴.)
pub(crate) fn pooled_statistic(
    expected: &[f64],
    observed: &[f64],
    key: &[f64],
) -> (f64, usize, f64) {
    let mut order: Vec<usize> = (0..expected.len()).collect();
    order.sort_by(|&a, &b| key[a].total_cmp(&key[b]));
    // Cells whose integrated expectation is 0 (or underflowed: a lobe's far tail on a
    // coarse sub-grid) join the pool like any small cell; a sample in a region of zero
    // density is counted as impossible by the caller.
    let mut groups: Vec<(f64, f64)> = Vec::new();
    let (mut pool_e, mut pool_o) = (0.0f64, 0.0f64);
    for &k in &order {
        pool_e += expected[k];
        pool_o += observed[k];
        if pool_e >= 5.0 {
            groups.push((pool_e, pool_o));
            pool_e = 0.0;
            pool_o = 0.0;
        }
    }
    if pool_e > 0.0 || pool_o > 0.0 {
        match groups.last_mut() {
            Some(last) => {
                last.0 += pool_e;
                last.1 += pool_o;
            }
            None => groups.push((pool_e, pool_o)),
        }
    }
    // Samples where nothing at all was expected.
    let stat = if groups.iter().any(|&(e, o)| e <= 0.0 && o > 0.0) {
        f64::INFINITY
    } else {
        groups
            .iter()
            .filter(|g| g.0 > 0.0)
            .map(|&(e, o)| (o - e).powi(2) / e)
            .sum()
    };
    let dof = groups.len().saturating_sub(1).max(1);
    let p_value = if stat.is_finite() {
        ChiSquared::new(dof as f64)
            .map(|d| d.sf(stat))
            .unwrap_or(0.0)
    } else {
        0.0
    };
    (stat, dof, p_value)
}

/// Check 2 for a discrete distribution (light selection, an [`crate::sampling::AliasTable`]):
/// `config.samples` draws of `sample(u)` for uniform `u ∈ (0, 1)`, counted per index and
/// compared with `pmf` by the same pooled chi-square test. An index outside `pmf`, or one
/// whose pmf is 0, is impossible. `observed` and `expected` hold the counts per index.
pub fn chi_square_discrete(
    mut sample: impl FnMut(f32) -> usize,
    pmf: &[f64],
    config: &ChiSquareConfig,
) -> ChiSquareReport {
    let expected: Vec<f64> = pmf.iter().map(|&p| p * config.samples as f64).collect();
    let mut observed = vec![0.0f64; pmf.len()];
    let mut impossible = 0usize;
    let mut rng = Pcg64::seed_from_u64(config.seed);
    for _ in 0..config.samples {
        match sample(open_unit(&mut rng)) {
            i if i < pmf.len() && pmf[i] > 0.0 => observed[i] += 1.0,
            _ => impossible += 1,
        }
    }
    let (statistic, dof, p_value) = pooled_statistic(&expected, &observed, &expected);
    ChiSquareReport {
        statistic,
        dof,
        p_value,
        alpha_corrected: sidak(config),
        impossible,
        observed,
        expected,
        resolution: pmf.len(),
        samples: config.samples,
    }
}

/// A uniform f32 in (0, 1). A float generator returns exactly 0 with probability 2⁻²⁴,
/// but in the continuum `u₀ = 0` has measure zero, and warps legitimately put it where
/// the density vanishes (a lobe's rim, where its cell integrates to ~0): drawing it would
/// report an impossible sample that a correct warp produces. 0 is replaced by 2⁻²⁴,
/// which changes each coordinate's distribution by less than 2⁻²⁴.
pub(crate) fn open_unit(rng: &mut Pcg64) -> f32 {
    let v = rng.random::<f32>();
    if v == 0.0 { f32::EPSILON / 2.0 } else { v }
}
