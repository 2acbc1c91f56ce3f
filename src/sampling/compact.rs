//! A piecewise-constant density on the unit square in 4.27 bytes per cell: row CDFs in
//! 32-bit fixed point, for tables of the size renderers load (16384 × 8192 skies).

use alloc::{vec, vec::Vec};

use glam::Vec2;

use super::cells::{self, Cell, CellTable, check_shape};
use super::distribution::DistributionError;
use super::hierarchical::MAX_SIDE;
use super::{Domain, Warp};

/// The fixed-point total of every CDF: `u32::MAX`, so that `C_n` needs no storage.
const UNIT: f64 = u32::MAX as f64;

/// The fewest units a cell of positive weight gets: a uniform f32 in [½, 1) steps by
/// 2⁻²⁴, which is 256 units, so every such cell holds a value that some f32 reaches (257:
/// flooring the cumulative sums can take one unit off a bin).
const MIN_UNITS: f64 = 257.0;

/// Writes the fixed-point CDF of `w` (`C_0 … C_{n−1}`; `C_n = UNIT` implied) to `out`
/// (as long as `w`), given `total = Σ w`.
/// Bin i is given `q_i = max(λ w_i, 257)` units for a positive weight and 0 for a zero
/// one, with λ such that the q sum to UNIT, and `C_i = ⌊UNIT Σ_{j<i} q_j / Σ q⌋`. Only
/// bins below the floor are lifted, and the rest pay for it in proportion. `w` must
/// have a positive weight and at most [`MAX_SIDE`] entries.
fn write_cdf(w: &[f64], total: f64, out: &mut [u32]) {
    // λ from the bins above the floor. Lifting bins lowers λ, which can push more below
    // it, so this repeats until the count of lifted bins stops growing (it only grows;
    // none, or one or two rounds, in practice). Some bin stays above: 257 units for each
    // of at most 2²³ bins is half of UNIT.
    let mut lambda = UNIT / total;
    let mut lifted_before = 0usize;
    loop {
        let (mut lifted, mut rest) = (0usize, 0.0f64);
        for &v in w {
            if v > 0.0 && v * lambda < MIN_UNITS {
                lifted += 1;
            } else {
                rest += v;
            }
        }
        if lifted == lifted_before || rest <= 0.0 {
            break;
        }
        lifted_before = lifted;
        lambda = (UNIT - MIN_UNITS * lifted as f64) / rest;
    }
    let q = |v: f64| {
        if v > 0.0 {
            (v * lambda).max(MIN_UNITS)
        } else {
            0.0
        }
    };
    let scale = if lifted_before == 0 {
        1.0
    } else {
        UNIT / w.iter().map(|&v| q(v)).sum::<f64>()
    };
    let mut cum = 0.0f64;
    for (c, &v) in out.iter_mut().zip(w) {
        *c = (cum * scale).min(UNIT) as u32;
        cum += q(v);
    }
    // Bins of weight 0 after the last positive one start at UNIT itself, so that no
    // target (below UNIT) reaches them whatever the rounding of the sums.
    let trailing = w.iter().rev().take_while(|&&v| v == 0.0).count();
    debug_assert!(trailing < w.len(), "write_cdf needs a positive weight");
    let n = out.len();
    out[n - trailing..].fill(u32::MAX);
}

/// The CDF of equal weights.
fn uniform_cdf(out: &mut [u32]) {
    let n = out.len() as f64;
    for (i, c) in out.iter_mut().enumerate() {
        *c = (i as f64 / n * UNIT) as u32;
    }
}

/// `u U` and the integer the bins' starts are compared with, `⌊u U⌋ < U`: the last bin
/// whose start is ≤ it is never a trailing empty bin (those start at U), and an empty bin
/// in the middle shares its start with the next, which is then the last.
#[inline]
fn target(u: f32) -> (f64, u32) {
    let t = u.clamp(0.0, 1.0) as f64 * UNIT;
    (t, (t as u32).min(u32::MAX - 1))
}

/// The last index in `lo..hi` of `c` whose value is ≤ `floor` (`c[lo]` is).
#[inline]
fn last_at_most(c: &[u32], lo: usize, hi: usize, floor: u32) -> usize {
    lo + c[lo..hi].partition_point(|&s| s <= floor) - 1
}

/// `u`'s fraction within bin i of `c`.
#[inline]
fn fraction(c: &[u32], i: usize, t: f64) -> f64 {
    let (lo, hi) = (c[i] as f64, upper(c, i));
    ((t - lo) / (hi - lo)).clamp(0.0, 1.0 - f64::EPSILON / 2.0)
}

/// The bin of `u` in the CDF `c` (`C_n = UNIT` implied), and `u`'s fraction within it.
#[inline]
fn find(c: &[u32], u: f32) -> (usize, f64) {
    let (t, floor) = target(u);
    let i = last_at_most(c, 0, c.len(), floor);
    (i, fraction(c, i, t))
}

/// [`find`] through a row's two indexes, `coarse` (every 16th start of `c`) and
/// `coarser` (every 16th of those): three searches of at most 16 starts each, one or two
/// cache lines apiece, where one search over a long row touches a new line at most of
/// its steps. The same bin: the last start ≤ the target among every 256th, then among
/// the 16 after it, then among the 16 after that.
#[inline]
fn find_indexed(c: &[u32], coarse: &[u32], coarser: &[u32], u: f32) -> (usize, f64) {
    let (t, floor) = target(u);
    let k = last_at_most(coarser, 0, coarser.len(), floor);
    let j = last_at_most(
        coarse,
        GROUP * k,
        (GROUP * (k + 1)).min(coarse.len()),
        floor,
    );
    let i = last_at_most(c, GROUP * j, (GROUP * (j + 1)).min(c.len()), floor);
    (i, fraction(c, i, t))
}

/// The fan-out of a row's indexes.
const GROUP: usize = 16;

/// `C_{i+1}`.
#[inline]
fn upper(c: &[u32], i: usize) -> f64 {
    c.get(i + 1).map_or(UNIT, |&v| v as f64)
}

/// A piecewise-constant density on `[0, 1]²` from a `width × height` table of weights,
/// sampled like [`Distribution2D`](super::Distribution2D) — a row from the marginal CDF
/// with `u₁`, then a column from that row's CDF with `u₀`, each by binary search and
/// inverse-CDF interpolation — with every CDF in 32-bit fixed point and no copy of the
/// weights: 4.27 bytes per cell, for tables of 10⁸ cells. The environment maps use it.
///
/// # Derivation
///
/// A CDF in fixed point is a probability in units of `U = 2³² − 1`: bin i gets
/// `C_{i+1} − C_i` units, and the density the sampler has is exactly that over `U` —
/// which is what [`CompactDistribution2D::pdf`] reports, so pdf and sampling agree to the
/// last unit whatever the rounding. The rounding is made harmless by a floor: bin i
/// gets `q_i = max(λ w_i, 257)` units (0 for a zero weight), λ chosen so that the `q`
/// fill U, and `C_i = ⌊U Σ_{j<i} q_j / Σ q⌋`. Then:
///
/// - a bin of weight 0 is empty (`C_{i+1} = C_i`) and is never drawn, and its density is
///   0 (so a black pixel is never sampled towards);
/// - a bin of positive weight spans at least 256 units, the step of a uniform f32 in
///   [½, 1) times `U`: some f32 `u` reaches every such bin, so none has a density that no
///   sample realises (where an f64 CDF driven by an f32 `u` can skip a bin of probability
///   below 2⁻²⁴);
/// - a bin above the floor, of share `s = w_i/Σ w`, gets `s U (1 − ε)` units up to one of
///   rounding, where `ε ≤ 257 m / U` is the share the m lifted bins took: relatively off
///   by at most `257 m / U + 1/(s U)`. With no bin below 257 units (every bin of share
///   above 6·10⁻⁸), that is the rounding alone: 2·10⁻⁴ for a dark pixel of share 10⁻⁶
///   beside a sun, 10⁻⁷ for a typical one. Lifted bins are oversampled, harmlessly: their
///   density is still exactly the one they are sampled with.
///
/// Sampling inverts each CDF: the bin with `C_i ≤ u U < C_{i+1}`, then the fraction
/// `(u U − C_i)/(C_{i+1} − C_i)` inside it, which is uniform there; the point is the
/// bin's corner plus the fractions. The map is continuous inside each row and invertible
/// (`u = (C_i + t (C_{i+1} − C_i))/U`).
///
/// **Limits.** Each side at most [`MAX_SIDE`] = 2²³ cells (257 units for each of them fill
/// half of U); the total is limited by memory only. **Memory:** 4 bytes per cell for the CDFs, and 1/16 + 1/256 of that for each
/// row's two indexes: 4.27 bytes per cell, plus 4 per row.
///
/// **Speed.** A long row's binary search touches a new cache line at most of its steps,
/// and on a large sky the rows are not in cache. Each row therefore keeps every 16th
/// start, and every 16th of those: a sample searches at most 16 of every 256th start,
/// then 16 of every 16th, then 16 starts, one or two cache lines each, and finds the
/// same bin (the book's appendix measures it against one plain search).
///
/// A table of zeros has integral 0 and samples uniformly.
///
/// ```
/// use pathmath::glam::Vec2;
/// use pathmath::sampling::{CompactDistribution2D, Warp};
///
/// // A 2 × 1 table whose right half weighs 3: density ½ on the left, 3/2 on the right,
/// // up to one unit of rounding in 2³² − 1 (no bin is near the floor): ≤ 10⁻⁶.
/// let d = CompactDistribution2D::new(&[1.0, 3.0], 2, 1).unwrap();
/// assert!((d.pdf(Vec2::new(0.25, 0.5)) - 0.5).abs() < 1e-6);
/// let (p, pdf) = d.sample_with_pdf(Vec2::new(0.9, 0.5));
/// // u₀ = 0.9 is 13/15 of the way through the right bin's [¼, 1): x = ½ + 13/30.
/// assert!((p.x - 14.0 / 15.0).abs() < 1e-6 && (pdf - 1.5).abs() < 1e-6);
/// assert!((d.invert(p).unwrap() - Vec2::new(0.9, 0.5)).length() < 1e-6);
/// ```
///
/// Source: the row-and-marginal factoring is pbrt-v4's `PiecewiseConstant2D` (Pharr,
/// Jakob and Humphreys, *Physically Based Rendering*, 4th ed., §A.5).
#[derive(Clone, Debug, PartialEq)]
pub struct CompactDistribution2D {
    width: usize,
    height: usize,
    /// Row y's CDF is `rows[y w .. (y + 1) w]`.
    rows: Vec<u32>,
    /// Every 16th start of each row (`⌈w/16⌉` a row), and every 16th of those.
    coarse: Vec<u32>,
    coarser: Vec<u32>,
    marginal: Vec<u32>,
    integral: f64,
}

impl CompactDistribution2D {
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
    ) -> Result<CompactDistribution2D, DistributionError> {
        check_shape(f, width, height)?;
        CompactDistribution2D::from_fn(width, height, |x, y| f[y * width + x])
    }

    /// The distribution of the weights `weight(x, y)` of a `width × height` table, called
    /// once per cell (rows in any order, on two or more threads with the `parallel`
    /// feature), so that a caller with weights derived from an image (a sky's luminance
    /// times `Δz`) needs no copy of them.
    ///
    /// # Errors
    ///
    /// As [`CompactDistribution2D::new`]; [`DistributionError::InvalidWeight`] gives the
    /// row-major index `y · width + x` of the first weight that is negative or not finite.
    pub fn from_fn(
        width: usize,
        height: usize,
        weight: impl Fn(usize, usize) -> f32 + Sync,
    ) -> Result<CompactDistribution2D, DistributionError> {
        if width == 0 || height == 0 {
            return Err(DistributionError::Empty);
        }
        if width > MAX_SIDE || height > MAX_SIDE {
            return Err(DistributionError::TooLarge(width.max(height)));
        }
        let valid = |w: f32| w >= 0.0 && w.is_finite();
        // One row: its weights into `scratch`, its CDF into `out`, and its sum; or the
        // index of an invalid weight.
        let fill = |y: usize, out: &mut [u32], scratch: &mut Vec<f64>| -> Result<f64, usize> {
            for (x, v) in scratch.iter_mut().enumerate() {
                let w = weight(x, y);
                if !valid(w) {
                    return Err(y * width + x);
                }
                *v = w as f64;
            }
            let sum: f64 = scratch.iter().sum();
            if sum > 0.0 {
                write_cdf(scratch, sum, out);
            } else {
                // Never drawn while another row has weight; uniform for a table of zeros.
                uniform_cdf(out);
            }
            Ok(sum)
        };
        let mut rows = vec![0u32; width * height];
        #[cfg(feature = "parallel")]
        let sums: Result<Vec<f64>, usize> = {
            use rayon::prelude::*;
            rows.par_chunks_mut(width)
                .enumerate()
                .map_init(
                    || vec![0.0f64; width],
                    |scratch, (y, out)| fill(y, out, scratch),
                )
                .collect()
        };
        #[cfg(not(feature = "parallel"))]
        let sums: Result<Vec<f64>, usize> = {
            let mut scratch = vec![0.0f64; width];
            rows.chunks_mut(width)
                .enumerate()
                .map(|(y, out)| fill(y, out, &mut scratch))
                .collect()
        };
        // Rows run in any order: the error names the first invalid weight of all.
        let sums = sums.map_err(|_| {
            let first = (0..width * height).find(|&k| !valid(weight(k % width, k / width)));
            DistributionError::InvalidWeight(first.expect("an invalid weight was seen"))
        })?;
        let total: f64 = sums.iter().sum();
        let mut marginal = vec![0u32; height];
        if total > 0.0 {
            write_cdf(&sums, total, &mut marginal);
        } else {
            uniform_cdf(&mut marginal);
        }
        // Every 16th start of each row of n (allocated at its size: no growth to peak).
        let every = |c: &[u32], n: usize| -> Vec<u32> {
            let mut out = Vec::with_capacity(c.len() / n * n.div_ceil(GROUP));
            out.extend(
                c.chunks(n)
                    .flat_map(|row| row.iter().step_by(GROUP).copied()),
            );
            out
        };
        let coarse = every(&rows, width);
        let coarser = every(&coarse, width.div_ceil(GROUP));
        Ok(CompactDistribution2D {
            width,
            height,
            rows,
            coarse,
            coarser,
            marginal,
            integral: total / (width * height) as f64,
        })
    }

    /// Bytes held, for the memory budget a renderer plans with.
    #[must_use]
    pub fn bytes(&self) -> usize {
        (self.rows.capacity()
            + self.coarse.capacity()
            + self.coarser.capacity()
            + self.marginal.capacity())
            * 4
            + core::mem::size_of::<Self>()
    }

    fn row(&self, y: usize) -> &[u32] {
        &self.rows[y * self.width..(y + 1) * self.width]
    }
}

impl CellTable for CompactDistribution2D {
    fn cells(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// The density on `[0, 1]²` of cell `(x, y)` (f64): exactly the sampler's, 0
    /// outside the table.
    fn cell_density(&self, x: usize, y: usize) -> f64 {
        if x >= self.width || y >= self.height {
            return 0.0;
        }
        let row = self.row(y);
        let (py, px) = (
            upper(&self.marginal, y) - self.marginal[y] as f64,
            upper(row, x) - row[x] as f64,
        );
        py * px / (UNIT * UNIT) * (self.width * self.height) as f64
    }

    /// The cell `u` falls in and its fractions there.
    fn walk(&self, u: Vec2) -> Cell {
        let (y, t1) = find(&self.marginal, u.y);
        let (cw, cww) = (
            self.width.div_ceil(GROUP),
            self.width.div_ceil(GROUP * GROUP),
        );
        let (coarse, coarser) = (
            &self.coarse[y * cw..(y + 1) * cw],
            &self.coarser[y * cww..(y + 1) * cww],
        );
        let (x, t0) = find_indexed(self.row(y), coarse, coarser, u.x);
        Cell { x, y, t: (t0, t1) }
    }

    /// The `u` that [`CompactDistribution2D::walk`] maps to cell `(x, y)` at fractions
    /// `t`; `None` for a cell of density 0 (which no `u` reaches) or outside the table.
    fn unwalk(&self, x: usize, y: usize, t: (f64, f64)) -> Option<Vec2> {
        if self.cell_density(x, y) <= 0.0 {
            return None;
        }
        let at = |c: &[u32], i: usize, t: f64| {
            ((c[i] as f64 + t.clamp(0.0, 1.0) * (upper(c, i) - c[i] as f64)) / UNIT) as f32
        };
        Some(Vec2::new(
            at(self.row(y), x, t.0),
            at(&self.marginal, y, t.1),
        ))
    }
}

cells::cell_table_warp!(CompactDistribution2D);

#[cfg(test)]
mod tests {
    use super::*;

    /// The fixed-point CDF: zero weights get empty bins, positive ones at least 256
    /// units, and the bins fill all of U.
    #[test]
    fn fixed_point_cdfs_keep_every_positive_bin_reachable() {
        let w = [0.0, 1e-30, 1.0, 0.0, 0.0, 3.0, 1e-30, 0.0];
        let mut c = vec![0u32; w.len()];
        write_cdf(&w, w.iter().sum(), &mut c);
        for i in 0..w.len() {
            let width = upper(&c, i) - c[i] as f64;
            if w[i] > 0.0 {
                assert!(width >= MIN_UNITS, "bin {i}: {width} units");
            } else {
                assert_eq!(width, 0.0, "bin {i}");
            }
        }
        // The share of the large bins: 1/4 and 3/4 of what the floor leaves.
        let share = |i: usize| (upper(&c, i) - c[i] as f64) / UNIT;
        assert!((share(2) - 0.25).abs() < 1e-6 && (share(5) - 0.75).abs() < 1e-6);
        // u = 0 and u = 1 land in positive bins.
        assert!(w[find(&c, 0.0).0] > 0.0 && w[find(&c, 1.0).0] > 0.0);
        // Every positive bin is reached by some f32: here, the tiny ones.
        for i in [1usize, 6] {
            let u = (c[i] as f64 / UNIT) as f32;
            let hits = (0..512)
                .map(|k| f32::from_bits(u.to_bits() + k))
                .filter(|&v| find(&c, v).0 == i)
                .count();
            assert!(hits > 0, "bin {i} is reached by no f32 near its start");
        }
    }

    /// The indexed search finds the bin the plain one does: rows of lengths around the
    /// indexes' groups (15 to 4097 cells), with runs of zero weights (also at either end,
    /// and across a group's boundary), at every f32 `u` near each bin's start and on a
    /// grid.
    #[test]
    fn the_indexed_search_finds_the_plain_searchs_bin() {
        for n in [1usize, 15, 16, 17, 255, 256, 257, 1000, 4097] {
            let w: Vec<f64> = (0..n)
                .map(|i| {
                    if (i / 7) % 3 == 1 || i < 3 || i + 20 > n && n > 40 {
                        0.0
                    } else {
                        1.0 + (i % 11) as f64
                    }
                })
                .collect();
            let w = if w.iter().all(|&v| v == 0.0) {
                vec![1.0; n]
            } else {
                w
            };
            let mut c = vec![0u32; n];
            write_cdf(&w, w.iter().sum(), &mut c);
            let coarse: Vec<u32> = c.iter().step_by(GROUP).copied().collect();
            let coarser: Vec<u32> = coarse.iter().step_by(GROUP).copied().collect();
            let mut us: Vec<f32> = (0..=4096).map(|k| k as f32 / 4096.0).collect();
            for &s in &c {
                let u = (s as f64 / UNIT) as f32;
                us.extend([u.next_down().max(0.0), u, u.next_up().min(1.0)]);
            }
            for u in us {
                let (i, t) = find_indexed(&c, &coarse, &coarser, u);
                assert_eq!((i, t), find(&c, u), "n = {n}, u = {u}");
                assert!(w[i] > 0.0, "n = {n}, u = {u}: bin {i} has weight 0");
            }
        }
    }

    /// `unwalk` undoes `walk` on a grid of u, through rows and cells of weight 0.
    #[test]
    fn unwalk_inverts_walk() {
        let (w, h) = (12usize, 5usize);
        let t = CompactDistribution2D::from_fn(w, h, |x, y| {
            if (x + y) % 4 == 0 || y == 2 {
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
                    "a cell of weight 0 was drawn at {u}"
                );
                let back = t.unwalk(c.x, c.y, c.t).unwrap();
                // Two f64 interpolations and their inverses, rounded to f32.
                assert!((back - u).abs().max_element() < 1e-6, "{u} → {back}");
            }
        }
    }
}
