//! A piecewise-constant density on the unit square sampled by walking a pyramid of sums
//! (hierarchical sample warping): continuous in both coordinates of `u`, for the skies
//! renderers load (16384 × 8192 and beyond).

use alloc::{vec, vec::Vec};

use glam::Vec2;

use super::cells::{self, Cell, CellTable, check_shape};
use super::distribution::DistributionError;
use super::{Domain, Warp};

/// The largest width or height of a 2-D table ([`CompactDistribution2D`](super::CompactDistribution2D),
/// [`Hierarchical2D`], the environment maps): 2²³. One f32 coordinate in [0, 1) has 2²⁴
/// values in [½, 1); a side of 2²³ leaves every cell room for two of them (the fixed
/// point gives each positive cell 257 of its 2³² − 1 units, which 2²³ cells fill to half),
/// so that every cell of positive weight is reached by some `u`.
pub const MAX_SIDE: usize = 1 << 23;

/// A uniform in [0, 1) carried down the levels as a fraction `n/d`, so that each choice
/// costs multiplications and no division (a division's latency, once per level and
/// coordinate, is on the walk's critical path).
/// The largest a carried uniform may be: `1 − 2⁻⁵⁰` leaves room for the rounding of a
/// few products below 1.
const BELOW_ONE: f64 = 1.0 - 1.0 / (1u64 << 50) as f64;

#[derive(Clone, Copy)]
struct Uniform {
    n: f64,
    d: f64,
}

impl Uniform {
    fn new(u: f32) -> Uniform {
        Uniform {
            n: (u as f64).clamp(0.0, BELOW_ONE),
            d: 1.0,
        }
    }

    /// Chooses among up to four children of weights `w` (unused ones 0; not all 0):
    /// child j takes `[P_j, P_{j+1})` of `[0, Σ w)`, `P_j = w₀ + … + w_{j−1}`, for the
    /// target `u Σ w`, and `u` is stretched back over [0, 1) inside it,
    /// `(u Σ w − P_j)/w_j`. A child of weight 0 has an empty interval and is never taken:
    /// `u` is kept in `[0, 1 − 2⁻⁵⁰]` (rounding could otherwise carry it to either end,
    /// where a trailing or leading child of weight 0 waits), and the target is compared
    /// with every `P_j` (a zero weight between two positive ones repeats a `P`, so the
    /// count passes it). Branch-free, as a coin flip would mispredict a branch.
    #[inline(always)]
    fn choose(&mut self, w: [f64; 4]) -> usize {
        let (p1, p2, p3) = (w[0], w[0] + w[1], w[0] + w[1] + w[2]);
        let target = self.n * (p3 + w[3]);
        let past = |p: f64| if p * self.d <= target { 1.0 } else { 0.0 };
        let (c1, c2, c3) = (past(p1), past(p2), past(p3));
        let start = c1 * w[0] + c2 * w[1] + c3 * w[2];
        let width = w[0] + c1 * (w[1] - w[0]) + c2 * (w[2] - w[1]) + c3 * (w[3] - w[2]);
        let n = target - start * self.d;
        self.d *= width;
        self.n = n.clamp(0.0, self.d * BELOW_ONE);
        // d is a product of weights in units of their mean (≤ 2⁴⁸ each, ≥ 10⁻⁴⁵ but
        // rarely small): rescaled by an exact power of two in the rare walk that takes it
        // far from 1, so that it can neither overflow nor underflow. The branch is almost
        // never taken, so it costs nothing on the walk's critical path.
        if !(1e-100..=1e100).contains(&self.d) {
            let exponent = (self.d.to_bits() >> 52) & 0x7ff;
            let scale = f64::from_bits((2046 - exponent) << 52);
            (self.n, self.d) = (self.n * scale, self.d * scale);
        }
        (c1 + c2 + c3) as usize
    }

    /// `n/d` in [0, 1).
    fn value(self) -> f64 {
        (self.n / self.d).clamp(0.0, BELOW_ONE)
    }
}

/// The inverse of [`Uniform::choose`]: the `u` that took child `j` of weights `w` and was
/// stretched to `t`.
fn unchoose(t: f64, w: [f64; 4], j: usize) -> f64 {
    (w[..j].iter().sum::<f64>() + t * w[j]) / w.iter().sum::<f64>()
}

/// A piecewise-constant density on `[0, 1]²` from a `width × height` table of weights,
/// `p(u, v) = f[⌊v h⌋][⌊u w⌋] / I` with `I` the table's mean — the density of
/// [`Distribution2D`](super::Distribution2D) — sampled by descending a pyramid of sums
/// instead of by two CDF inversions, so that the map from `u` is continuous in both
/// coordinates (row CDFs are continuous only within a row: neighbouring `u` on either
/// side of a row's edge in `u₁` land in rows whose columns differ). Where a renderer wants
/// speed, [`CompactDistribution2D`](super::CompactDistribution2D) is the better table:
/// the benchmark `cargo bench --bench environment` measures both side by side, and the
/// book's appendix keeps the figures.
///
/// # Derivation
///
/// Pad the table with zeros to powers of two. Above it build coarser levels, each cell
/// the sum of the (up to) 4 × 4 cells under it, up to a single root holding the whole
/// sum. A cell's probability is the product, down the levels, of the fraction of its
/// parent's sum that it holds: the product telescopes to `f_cell / Σ f`.
///
/// Sampling descends from the root. At a node whose children have row sums `R_j`, `u₁`
/// chooses row j with probability `R_j / Σ R`: the row whose interval `[P_j, P_j + R_j)`
/// of `[0, Σ R)` holds `u₁ Σ R`, and then `u₁ ← (u₁ Σ R − P_j)/R_j`, which leaves `u₁`
/// uniform on [0, 1) and independent of the choice. Then `u₀` chooses the cell within
/// that row the same way. After the finest level the two stretched uniforms are the
/// point's fractions inside its cell, so the point is uniform there. The density on the
/// cell is therefore its probability over its area, `(f_cell/Σ f) · w h = f_cell / I`,
/// and the map is continuous wherever the weights are positive (each choice is monotone
/// in its `u`). The inverse runs the choices backwards from the cell's fractions,
/// `u = (P_j + t R_j)/Σ R`. Each uniform is carried as a fraction `n/d`, so that a level
/// costs multiplications and no division.
///
/// **Precision.** The weights are stored as f32 in units of their mean (so a table of
/// weights near `f32::MAX` does not overflow its sums), and every coarser level as the
/// f32 rounding of the f64 sum of its children. The walk reads the children's sums, so
/// the probability it gives a cell differs from `f_cell/Σ f` (what
/// [`Hierarchical2D::pdf`] reports, from the stored weight and the f64 total) only
/// through the rounding of each level's sums, 2⁻²⁴ relatively per level: ≤ 10⁻⁶ for the
/// 12 levels of 2²³ × 2²³ cells. A weight below `10⁻⁴⁵` of the mean rounds to 0 and is
/// then neither drawn nor given a density.
///
/// **Memory.** 4 bytes per padded cell for the weights and 1/15 more for the coarser
/// levels: 4.27 bytes per cell when the sides are powers of two (most skies), up to 4×
/// that when both sides are just above one.
///
/// **Limits.** Each side is at most [`MAX_SIDE`] = 2²³ cells, half the values a uniform f32
/// can tell apart in [½, 1). The total is limited by memory only. As with any table driven by
/// an f32 `u`, a cell whose share of its parent is below 2⁻²⁴ may be reached by no f32
/// value; its density is still reported, and what it can lose is below 2⁻²⁴ of the
/// parent's weight.
///
/// A table of zeros has integral 0 and samples uniformly (as [`Distribution2D`](super::Distribution2D)
/// does).
///
/// ```
/// use pathmath::glam::Vec2;
/// use pathmath::sampling::{Hierarchical2D, Warp};
///
/// // A 2 × 1 table whose right half weighs 3: density ½ on the left, 3/2 on the right.
/// let d = Hierarchical2D::new(&[1.0, 3.0], 2, 1).unwrap();
/// assert!((d.pdf(Vec2::new(0.25, 0.5)) - 0.5).abs() < 1e-6);
/// // The root splits at ¼: u₀ < ¼ goes left.
/// let (p, pdf) = d.sample_with_pdf(Vec2::new(0.9, 0.5));
/// assert!(p.x > 0.5 && (pdf - 1.5).abs() < 1e-6);
/// // u₀ = 0.9 is 13/15 of the way through [¼, 1): x = ½ + 13/30. A few f64 steps: ≤ 10⁻⁶.
/// assert!((p.x - 14.0 / 15.0).abs() < 1e-6);
/// assert!((d.invert(p).unwrap() - Vec2::new(0.9, 0.5)).length() < 1e-6);
/// ```
///
/// Source: Clarberg, Jarosz, Akenine-Möller and Jensen, "Wavelet Importance Sampling"
/// (2005), §4 (hierarchical sample warping); McCool and Harwood, "Probability Trees"
/// (1997); Mitsuba 3's `Hierarchical2D` is a relative.
#[derive(Clone, Debug, PartialEq)]
pub struct Hierarchical2D {
    width: usize,
    height: usize,
    /// `levels[0]`: the weights over their mean, padded, in the pyramid's order;
    /// `levels[k + 1][i]` the sum of group `i` of `levels[k]` (its children); the last
    /// level is the root alone.
    levels: Vec<Vec<f32>>,
    /// The children of a cell of `levels[k + 1]` in `levels[k]`: columns and rows.
    groups: Vec<(usize, usize)>,
    /// The index of cell `(x, y)` of `levels[0]` is `column[x] + row[y]`.
    column: Vec<usize>,
    row: Vec<usize>,
    /// The f64 sum of `levels[0]`.
    total: f64,
    /// The weights' mean (0 for a table of zeros).
    integral: f64,
}

/// The group sides of each level of a side of `n` cells, finest first: 4 while 4 fit in
/// what is left, then 2 or 1 (1 once the side is done, while the other side goes on).
fn group_sides(n: usize, levels: usize) -> Vec<usize> {
    let mut left = n.next_power_of_two();
    (0..levels)
        .map(|_| {
            let g = left.min(4);
            left /= g;
            g
        })
        .collect()
}

/// The number of levels above the finest that a side of `n` cells needs.
fn depth(n: usize) -> usize {
    (n.next_power_of_two().trailing_zeros() as usize).div_ceil(2)
}

impl Hierarchical2D {
    /// The distribution of the `width × height` table `f` (row-major, `f[y * width + x]`;
    /// each weight finite and ≥ 0).
    ///
    /// # Errors
    ///
    /// [`DistributionError::Empty`], [`DistributionError::Shape`] when the length is not
    /// `width × height`, [`DistributionError::InvalidWeight`] (its index),
    /// [`DistributionError::TooLarge`] for a side above [`MAX_SIDE`] (that side).
    pub fn new(
        f: &[f32],
        width: usize,
        height: usize,
    ) -> Result<Hierarchical2D, DistributionError> {
        check_shape(f, width, height)?;
        Hierarchical2D::from_fn(width, height, |x, y| f[y * width + x])
    }

    /// The distribution of the weights `weight(x, y)` of a `width × height` table, called
    /// once per cell in row-major order, so that a caller with weights derived from an
    /// image (a sky's luminance times `Δz`) needs no copy of them.
    ///
    /// # Errors
    ///
    /// As [`Hierarchical2D::new`]: [`DistributionError::InvalidWeight`] gives the
    /// row-major index `y · width + x` of the first weight that is negative or not finite.
    pub fn from_fn(
        width: usize,
        height: usize,
        mut weight: impl FnMut(usize, usize) -> f32,
    ) -> Result<Hierarchical2D, DistributionError> {
        if width == 0 || height == 0 {
            return Err(DistributionError::Empty);
        }
        if width > MAX_SIDE || height > MAX_SIDE {
            return Err(DistributionError::TooLarge(width.max(height)));
        }
        let levels_above = depth(width).max(depth(height));
        let (gx, gy) = (
            group_sides(width, levels_above),
            group_sides(height, levels_above),
        );
        let groups: Vec<(usize, usize)> = gx.iter().copied().zip(gy.iter().copied()).collect();
        let cells = width
            .next_power_of_two()
            .checked_mul(height.next_power_of_two())
            .filter(|&n| n.checked_mul(8).is_some())
            .ok_or(DistributionError::TooLarge(width.max(height)))?;
        // A cell's index is the sum over levels of its position in its group times the
        // group's size at that level (the stride): a group's children are consecutive,
        // and so is every coarser level's group. It separates into a column part and a
        // row part.
        let part = |n: usize, along_x: bool| -> Vec<usize> {
            (0..n)
                .map(|mut c| {
                    let (mut index, mut stride) = (0, 1);
                    for &(fx, fy) in &groups {
                        let g = if along_x { fx } else { fy };
                        let digit = c % g;
                        c /= g;
                        index += stride * if along_x { digit } else { digit * fx };
                        stride *= fx * fy;
                    }
                    index
                })
                .collect()
        };
        let (column, row) = (part(width, true), part(height, false));

        let mut finest = vec![0.0f32; cells];
        let mut sum = 0.0f64;
        for (y, &ry) in row.iter().enumerate() {
            for (x, &cx) in column.iter().enumerate() {
                let w = weight(x, y);
                if !(w >= 0.0 && w.is_finite()) {
                    return Err(DistributionError::InvalidWeight(y * width + x));
                }
                finest[ry + cx] = w;
                sum += w as f64;
            }
        }
        let n = (width * height) as f64;
        let integral = sum / n;
        if sum > 0.0 {
            // In units of the mean: sums of up to 2⁴⁸ of them stay far from f32's range.
            let scale = n / sum;
            for v in &mut finest {
                *v = (*v as f64 * scale) as f32;
            }
        } else {
            // A table of zeros: uniform over its own cells (not the padding).
            for &ry in &row {
                for &cx in &column {
                    finest[ry + cx] = 1.0;
                }
            }
        }
        let total = finest.iter().map(|&v| v as f64).sum();
        let mut levels = vec![finest];
        for &(fx, fy) in &groups {
            let coarser = levels
                .last()
                .unwrap()
                .chunks_exact(fx * fy)
                .map(|c| c.iter().map(|&v| v as f64).sum::<f64>() as f32)
                .collect();
            levels.push(coarser);
        }
        Ok(Hierarchical2D {
            width,
            height,
            levels,
            groups,
            column,
            row,
            total,
            integral,
        })
    }

    /// Bytes held, for the memory budget a renderer plans with.
    #[must_use]
    pub fn bytes(&self) -> usize {
        let levels: usize = self.levels.iter().map(|l| l.capacity() * 4).sum();
        levels + (self.column.capacity() + self.row.capacity()) * 8 + core::mem::size_of::<Self>()
    }
}

/// Row `jy` of the group `cells`, `fx` wide, padded with zeros to four.
#[inline(always)]
fn group_row(cells: &[f32], fx: usize, jy: usize) -> [f64; 4] {
    let mut r = [0.0; 4];
    for (jx, v) in r
        .iter_mut()
        .enumerate()
        .take(fx.min(cells.len().saturating_sub(jy * fx)))
    {
        *v = cells[jy * fx + jx] as f64;
    }
    r
}

/// The sums of the rows of the group `cells`, `fx × fy`, padded with zeros to four.
#[inline(always)]
fn group_rows(cells: &[f32], (fx, fy): (usize, usize)) -> [f64; 4] {
    let mut r = [0.0; 4];
    for (jy, v) in r.iter_mut().enumerate().take(fy) {
        *v = cells[jy * fx..(jy + 1) * fx]
            .iter()
            .map(|&c| c as f64)
            .sum();
    }
    r
}

impl CellTable for Hierarchical2D {
    fn cells(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// The density on `[0, 1]²` of cell `(x, y)` (f64), 0 outside the table.
    fn cell_density(&self, x: usize, y: usize) -> f64 {
        if x >= self.width || y >= self.height {
            return 0.0;
        }
        self.levels[0][self.column[x] + self.row[y]] as f64 / self.total
            * (self.width * self.height) as f64
    }

    /// The cell `u` falls in and its fractions there: the walk down the levels, choosing
    /// a row of each group with `u₁` and a cell of that row with `u₀`.
    fn walk(&self, u: Vec2) -> Cell {
        let (mut u0, mut u1) = (Uniform::new(u.x), Uniform::new(u.y));
        let (mut x, mut y, mut i) = (0usize, 0usize, 0usize);
        for k in (0..self.groups.len()).rev() {
            let (fx, fy) = self.groups[k];
            let base = i * fx * fy;
            let cells = &self.levels[k][base..base + fx * fy];
            let (jy, jx) = if let Ok(c) = <&[f32; 16]>::try_from(cells) {
                // The usual group, 4 × 4: one 64-byte line, read with fixed indices.
                // (Array literals, not `array::map`, which is not always inlined.)
                let sum =
                    |r: usize| c[r] as f64 + c[r + 1] as f64 + c[r + 2] as f64 + c[r + 3] as f64;
                let jy = u1.choose([sum(0), sum(4), sum(8), sum(12)]);
                let row = &c[4 * jy..4 * jy + 4];
                (
                    jy,
                    u0.choose([row[0] as f64, row[1] as f64, row[2] as f64, row[3] as f64]),
                )
            } else {
                let jy = u1.choose(group_rows(cells, (fx, fy)));
                (jy, u0.choose(group_row(cells, fx, jy)))
            };
            (x, y, i) = (x * fx + jx, y * fy + jy, base + jy * fx + jx);
        }
        Cell {
            x,
            y,
            t: (u0.value(), u1.value()),
        }
    }

    /// The `u` that [`Hierarchical2D::walk`] maps to cell `(x, y)` at fractions `t`;
    /// `None` for a cell of weight 0 (which no `u` reaches) or outside the table.
    fn unwalk(&self, x: usize, y: usize, t: (f64, f64)) -> Option<Vec2> {
        if self.cell_density(x, y) <= 0.0 {
            return None;
        }
        let (mut u0, mut u1) = (t.0.clamp(0.0, 1.0), t.1.clamp(0.0, 1.0));
        let (mut i, mut cx, mut cy) = (self.column[x] + self.row[y], x, y);
        for (k, &(fx, fy)) in self.groups.iter().enumerate() {
            // The ancestor at level k is child (jx, jy) of the group at `base`.
            let (jx, jy) = (cx % fx, cy % fy);
            let base = i - (jy * fx + jx);
            let cells = &self.levels[k][base..base + fx * fy];
            u0 = unchoose(u0, group_row(cells, fx, jy), jx);
            u1 = unchoose(u1, group_rows(cells, (fx, fy)), jy);
            (i, cx, cy) = (base / (fx * fy), cx / fx, cy / fy);
        }
        Some(Vec2::new(u0 as f32, u1 as f32))
    }
}

cells::cell_table_warp!(Hierarchical2D);

#[cfg(test)]
mod tests {
    use super::*;

    /// Every cell has its own index, the children of every coarser cell are one
    /// consecutive group, and the root holds the whole sum.
    #[test]
    fn the_pyramid_indexes_every_cell_once() {
        for (w, h) in [
            (8usize, 8usize),
            (16, 4),
            (4, 16),
            (5, 3),
            (1, 7),
            (9, 1),
            (32, 2),
            (64, 64),
        ] {
            let weight = |x: usize, y: usize| (1 + x + 10 * y) as f64;
            let t = Hierarchical2D::from_fn(w, h, |x, y| weight(x, y) as f32).unwrap();
            let mean = (0..w * h).map(|k| weight(k % w, k / w)).sum::<f64>() / (w * h) as f64;
            let mut seen = std::collections::HashSet::new();
            for y in 0..h {
                for x in 0..w {
                    let i = t.column[x] + t.row[y];
                    assert!(
                        i < t.levels[0].len() && seen.insert(i),
                        "{w}×{h}: ({x}, {y})"
                    );
                    // The stored weight is this cell's, in units of the mean.
                    assert!(
                        (t.levels[0][i] as f64 - weight(x, y) / mean).abs()
                            < 1e-6 * weight(x, y) / mean
                    );
                }
            }
            for (k, &(fx, fy)) in t.groups.iter().enumerate() {
                assert_eq!(
                    t.levels[k].len(),
                    t.levels[k + 1].len() * fx * fy,
                    "{w}×{h}: level {k}"
                );
            }
            assert_eq!(t.levels.last().unwrap().len(), 1);
            assert!(
                (t.levels.last().unwrap()[0] as f64 - (w * h) as f64).abs() < 1e-5 * (w * h) as f64
            );
        }
    }

    /// `unwalk` undoes `walk` for every cell and a grid of fractions, through zeros.
    #[test]
    fn unwalk_inverts_walk() {
        for (w, h) in [(12usize, 5usize), (3, 17), (64, 32)] {
            let t = Hierarchical2D::from_fn(w, h, |x, y| {
                if (x + y) % 4 == 0 {
                    0.0
                } else {
                    (1 + x * y) as f32
                }
            })
            .unwrap();
            for i in 0..=64 {
                for j in 0..=64 {
                    let u = Vec2::new(i as f32 / 64.0, j as f32 / 64.0);
                    let c = t.walk(u);
                    assert!(
                        t.cell_density(c.x, c.y) > 0.0,
                        "{w}×{h}: a cell of weight 0 was drawn at {u}"
                    );
                    let back = t.unwalk(c.x, c.y, c.t).unwrap();
                    // A dozen f64 choices and their inverses, rounded to f32 at the end.
                    assert!(
                        (back - u).abs().max_element() < 1e-6,
                        "{w}×{h}: {u} → {back}"
                    );
                }
            }
        }
    }
}
