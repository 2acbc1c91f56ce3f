//! Integrals of a density over chart cells by the midpoint rule, refined at the edges of
//! the support, and check 1: normalisation.

use glam::Vec3;

use super::DomainPoint;
use super::charts::{Chart, charts};
use crate::sampling::Warp;

pub(crate) fn pdf_at<W: Warp>(warp: &W, p: Vec3) -> f64
where
    W::Point: DomainPoint,
{
    warp.pdf(W::Point::from_vec3(p)) as f64
}

/// Sub-cells on an edge of the support are re-integrated on a grid this much finer.
const EDGE_REFINE: usize = 16;
/// A sub-cell is on an edge when a sub-cell within this many of its (longer) sides, in
/// either axis and diagonally, differs from it in being zero. Two, not one: the tip of a
/// wedge (a triangle's vertex) can pass between the midpoints next to it and first
/// cover a midpoint two cells on.
const EDGE_REACH: usize = 2;

/// `min(EDGE_REACH ⌈q⌉, m)` for a ratio `q ≥ 1` of sub-cell sides: the window's reach
/// along an axis of `m` sub-cells. (Without `f32::ceil`, which x86-64's baseline has no
/// instruction for: a library call per sub-cell was 3.5 % of a sliver's check.)
#[inline]
fn reach(q: f32, m: usize) -> usize {
    let q = q.min(m as f32);
    // Through u32, whose conversion is one instruction (`m` is far below 2³²).
    let r = q as u32;
    (EDGE_REACH * (r as usize + ((r as f32) < q) as usize)).min(m)
}

/// Midpoint-rule integral of `pdf · |J|` over chart cells `[i/n, (i+1)/n] × [j/n, (j+1)/n]`
/// with an `sub × sub` grid per cell: one value per cell, row-major.
///
/// Where the pdf jumps from 0 to non-zero — the edge of a triangle, a cone, the
/// hemisphere — the midpoint rule is only first-order accurate, with an error of up to
/// half a sub-cell's mass per cut sub-cell. Sub-cells whose midpoint value is 0 while a
/// nearby one's is not (or the reverse) are therefore re-integrated on an
/// `EDGE_REFINE²` grid, which divides that error by `EDGE_REFINE`.
pub(crate) fn cell_integrals<W: Warp>(
    warp: &W,
    chart: &Chart,
    n: (usize, usize),
    sub: usize,
) -> Vec<f64>
where
    W::Point: DomainPoint,
{
    rect_integrals(warp, chart, (0.0, 0.0), (1.0, 1.0), n, sub)
}

/// [`cell_integrals`] over the chart rectangle `[lo, hi]` split into `n` cells.
pub(crate) fn rect_integrals<W: Warp>(
    warp: &W,
    chart: &Chart,
    lo: (f64, f64),
    hi: (f64, f64),
    n: (usize, usize),
    sub: usize,
) -> Vec<f64>
where
    W::Point: DomainPoint,
{
    match *chart {
        Chart::LatLong { width, height } => {
            return pixel_aligned_integrals(warp, chart, lo, hi, n, sub, (width, height));
        }
        Chart::EqualArea { size } => {
            return pixel_aligned_integrals(warp, chart, lo, hi, n, sub, (size, size));
        }
        _ => {}
    }
    let (m0, m1) = (n.0 * sub, n.1 * sub);
    let (h0, h1) = ((hi.0 - lo.0) / m0 as f64, (hi.1 - lo.1) / m1 as f64);
    // The chart's rows and columns are computed once each (`Chart::along0`/`along1`: the
    // transcendental functions) and joined per point.
    let rows: Vec<_> = (0..m0)
        .map(|i| chart.along0(lo.0 + (i as f64 + 0.5) * h0))
        .collect();
    let cols: Vec<_> = (0..m1)
        .map(|j| chart.along1(lo.1 + (j as f64 + 0.5) * h1))
        .collect();
    let mut grid = vec![0.0f64; m0 * m1];
    let mut pos = vec![Vec3::ZERO; m0 * m1];
    for i in 0..m0 {
        for j in 0..m1 {
            let (p, jac) = chart.join(rows[i], cols[j]);
            grid[i * m1 + j] = pdf_at(warp, p) * jac;
            pos[i * m1 + j] = p;
        }
    }
    let (mut fine_rows, mut fine_cols) = (
        Vec::with_capacity(EDGE_REFINE),
        Vec::with_capacity(EDGE_REFINE),
    );
    // Summed-area table of the non-zero indicator: the number of non-zero sub-cells in
    // any window in O(1).
    let mut sat = vec![0u32; (m0 + 1) * (m1 + 1)];
    for i in 0..m0 {
        for j in 0..m1 {
            sat[(i + 1) * (m1 + 1) + j + 1] = (grid[i * m1 + j] > 0.0) as u32
                + sat[i * (m1 + 1) + j + 1]
                + sat[(i + 1) * (m1 + 1) + j]
                - sat[i * (m1 + 1) + j];
        }
    }
    let count = |i0: usize, i1: usize, j0: usize, j1: usize| -> u32 {
        sat[i1 * (m1 + 1) + j1] + sat[i0 * (m1 + 1) + j0]
            - sat[i0 * (m1 + 1) + j1]
            - sat[i1 * (m1 + 1) + j0]
    };
    // A grid whose sub-cells are all non-zero, or all zero, has no edge to look for.
    let mixed = (1..m0 * m1).contains(&(count(0, m0, 0, m1) as usize));
    let mut out = vec![0.0; n.0 * n.1];
    for i in 0..m0 {
        for j in 0..m1 {
            let v = grid[i * m1 + j];
            if !mixed {
                out[(i / sub) * n.1 + j / sub] += v * h0 * h1;
                continue;
            }
            // The sub-cell's extent along each chart axis (in the domain's own length):
            // cells can be long and thin (rows of 1 − cos θ near a cap's rim), so the
            // window reaches EDGE_REACH times the longer side in both directions.
            let len = |a: usize, b: usize| -> f32 { (pos[a] - pos[b]).length().max(1e-30) };
            let l0 = if i + 1 < m0 {
                len((i + 1) * m1 + j, i * m1 + j)
            } else if i > 0 {
                len(i * m1 + j, (i - 1) * m1 + j)
            } else {
                1.0
            };
            let l1 = if j + 1 < m1 {
                len(i * m1 + j + 1, i * m1 + j)
            } else if j > 0 {
                len(i * m1 + j, i * m1 + j - 1)
            } else {
                1.0
            };
            let longest = l0.max(l1);
            let (r0, r1) = (reach(longest / l0, m0), reach(longest / l1, m1));
            let (i0, i1, j0, j1) = (
                i.saturating_sub(r0),
                (i + r0 + 1).min(m0),
                j.saturating_sub(r1),
                (j + r1 + 1).min(m1),
            );
            let nonzero = count(i0, i1, j0, j1);
            let on_edge = if v > 0.0 {
                (nonzero as usize) < (i1 - i0) * (j1 - j0)
            } else {
                nonzero > 0
            };
            let integral = if on_edge {
                let r = EDGE_REFINE as f64;
                fine_rows.clear();
                fine_rows.extend(
                    (0..EDGE_REFINE)
                        .map(|a| chart.along0(lo.0 + (i as f64 + (a as f64 + 0.5) / r) * h0)),
                );
                fine_cols.clear();
                fine_cols.extend(
                    (0..EDGE_REFINE)
                        .map(|b| chart.along1(lo.1 + (j as f64 + (b as f64 + 0.5) / r) * h1)),
                );
                let mut sum = 0.0;
                for &row in &fine_rows {
                    for &col in &fine_cols {
                        let (p, jac) = chart.join(row, col);
                        sum += pdf_at(warp, p) * jac;
                    }
                }
                sum / (r * r)
            } else {
                v
            };
            out[(i / sub) * n.1 + j / sub] += integral * h0 * h1;
        }
    }
    out
}

/// [`rect_integrals`] on a chart whose density may jump only on the lines of a
/// `grid.0 × grid.1` grid (a lat-long map's pixel edges): each cell is cut at those lines
/// and each piece integrated by an `sub × sub` midpoint rule. Where the density is
/// constant on the pieces, as it is on an environment map's pixels, that is exact (up to
/// the pdf's own rounding) whatever the resolution; the cost is one evaluation per piece,
/// about `(n₀ + grid₀)(n₁ + grid₁) sub²`.
fn pixel_aligned_integrals<W: Warp>(
    warp: &W,
    chart: &Chart,
    lo: (f64, f64),
    hi: (f64, f64),
    n: (usize, usize),
    sub: usize,
    grid: (usize, usize),
) -> Vec<f64>
where
    W::Point: DomainPoint,
{
    // The cell edge a, the grid lines strictly inside (a, b), and b.
    let cuts = |a: f64, b: f64, k: usize| -> Vec<f64> {
        let mut v = vec![a];
        let mut m = (a * k as f64).floor() as usize + 1;
        while (m as f64) / (k as f64) < b {
            v.push(m as f64 / k as f64);
            m += 1;
        }
        v.push(b);
        v
    };
    let sub = sub.max(1);
    let mut out = vec![0.0; n.0 * n.1];
    for i in 0..n.0 {
        let (a0, b0) = (
            lo.0 + (hi.0 - lo.0) * i as f64 / n.0 as f64,
            lo.0 + (hi.0 - lo.0) * (i + 1) as f64 / n.0 as f64,
        );
        let c0 = cuts(a0, b0, grid.0);
        for j in 0..n.1 {
            let (a1, b1) = (
                lo.1 + (hi.1 - lo.1) * j as f64 / n.1 as f64,
                lo.1 + (hi.1 - lo.1) * (j + 1) as f64 / n.1 as f64,
            );
            let c1 = cuts(a1, b1, grid.1);
            let mut sum = 0.0;
            for x in c0.windows(2) {
                for y in c1.windows(2) {
                    let (h0, len1) = ((x[1] - x[0]) / sub as f64, y[1] - y[0]);
                    for a in 0..sub {
                        for b in 0..sub {
                            // Next to a pole (a piece starting at s₁ = 0 or ending at 1)
                            // the chart coordinate is graded, s₁ = pole ± len τ², with
                            // weight 2 len τ: a density constant on the piece stays exact
                            // (the integrand in τ is linear), and one growing like
                            // 1/sin θ ∝ 1/√(distance to the pole) — pbrt-v3's lat-long
                            // density — becomes bounded.
                            let tau = (b as f64 + 0.5) / sub as f64;
                            let (s1, w1) = if y[0] == 0.0 {
                                (len1 * tau * tau, 2.0 * len1 * tau)
                            } else if y[1] == 1.0 {
                                (1.0 - len1 * tau * tau, 2.0 * len1 * tau)
                            } else {
                                (y[0] + tau * len1, len1)
                            };
                            let (p, jac) = chart.point((x[0] + (a as f64 + 0.5) * h0, s1));
                            sum += pdf_at(warp, p) * jac * h0 * w1 / sub as f64;
                        }
                    }
                }
            }
            out[i * n.1 + j] = sum;
        }
    }
    out
}

/// The result of [`normalisation`].
#[must_use = "a report that is not looked at checks nothing"]
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct NormalisationReport {
    /// ∫ pdf over the whole domain, by the midpoint rule on the finest grid,
    /// `resolution × resolution` per chart.
    pub integral: f64,
    /// The same on the grid half as fine.
    pub coarse: f64,
    /// The same on the grid a quarter as fine.
    pub coarser: f64,
    /// The finest grid's cells per chart axis: `4n` for [`normalisation`]`(warp, n)`, or
    /// `8n` or `16n` where the rule needed finer grids to decide (see there).
    pub resolution: usize,
}

impl NormalisationReport {
    /// `|I₄ₙ − 1| ≤ 2 max(|I₄ₙ − I₂ₙ|, |I₂ₙ − Iₙ| / 2) + 10⁻⁵`.
    ///
    /// The midpoint rule's error falls as h² for a smooth density — then the last change
    /// is 3× the finest grid's error — and as h where the density jumps inside cells (a
    /// cone's rim, a table's pixel edges) — then the last change *is* that error. Either
    /// way twice the last change bounds it. Why three grids: with a jump, the error of a
    /// grid depends on where the jump falls in its cells and is not monotone, and two grids
    /// can agree by chance while both are off (a correct environment map passed at one
    /// resolution and failed at another with two); the change from the coarsest grid,
    /// halved as first-order convergence would halve it, guards against that. 10⁻⁵ covers
    /// the f32 rounding of the pdf values (≤ 10⁻⁶ relative each, accumulated in f64).
    #[must_use]
    pub fn passed(&self) -> bool {
        let change = (self.integral - self.coarse)
            .abs()
            .max(0.5 * (self.coarse - self.coarser).abs());
        self.integral.is_finite() && (self.integral - 1.0).abs() <= 2.0 * change + 1e-5
    }
}

/// Check 1: integrates the pdf over its domain (every chart of its [`Domain`](crate::sampling::Domain))
/// by the midpoint rule at resolutions `n`, `2n` and `4n` per axis of each chart, refined
/// where the support ends inside a cell, and judges the result by
/// [`NormalisationReport::passed`].
///
/// Where that rule fails, the grids may simply be too coarse to show how the error
/// falls: a lobe thinner than a cell (anisotropic GGX seen at grazing, α = (0.315,
/// 0.027), ωo 88° from the normal) has a midpoint error that stays near 8·10⁻⁵ from 128²
/// to 512² — the three grids then agree with each other better than with 1 and a
/// correct density fails — and only falls once the cells resolve the lobe (10⁻⁶ at
/// 2048²). So before it reports a failure the check halves the cells, up to twice (to
/// `16n`), and applies the same rule to the three finest grids. A density that is wrong
/// by a constant stays wrong on every grid, so refinement cannot pass it (the tests of the
/// wrong warps, which fail normalisation, fail at `16n` too); it only spends time on
/// failing or borderline densities, up to 15× the first three grids' cost.
pub fn normalisation<W: Warp>(warp: &W, n: usize) -> NormalisationReport
where
    W::Point: DomainPoint,
{
    let integrate = |m: usize| -> f64 {
        charts(warp.domain())
            .iter()
            .map(|c| cell_integrals(warp, c, (m, m), 1).iter().sum::<f64>())
            .sum()
    };
    let mut report = NormalisationReport {
        integral: integrate(4 * n),
        coarse: integrate(2 * n),
        coarser: integrate(n),
        resolution: 4 * n,
    };
    for _ in 0..2 {
        if report.passed() || !report.integral.is_finite() {
            break;
        }
        let finer = 2 * report.resolution;
        report = NormalisationReport {
            integral: integrate(finer),
            coarse: report.integral,
            coarser: report.coarse,
            resolution: finer,
        };
    }
    report
}
