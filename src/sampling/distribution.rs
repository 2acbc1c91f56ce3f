//! Tabulated distributions: piecewise-constant densities in 1-D and 2-D (environment
//! maps, light selection by power) and Walker–Vose alias tables.

use alloc::{vec, vec::Vec};
use core::fmt;

use glam::Vec2;

use super::{Domain, Warp};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

/// Why a table of weights cannot be a distribution. Non-exhaustive: a `match` outside
/// the crate needs a `_` arm.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum DistributionError {
    /// No weights at all.
    Empty,
    /// The weight at this index is negative, NaN or infinite (a 1-D or 2-D table, whose
    /// 2-D index is row-major, `y · width + x`).
    InvalidWeight(usize),
    /// The pixel in column `x` and row `y` of an image (an environment map's sky) is
    /// negative, NaN or infinite (in any channel, for a colour image).
    InvalidPixel {
        /// The column.
        x: usize,
        /// The row (row 0 at the top, the +z pole of a lat-long map).
        y: usize,
    },
    /// A 2-D table whose length is not `width × height`.
    Shape {
        /// The table's length.
        len: usize,
        /// The stated width.
        width: usize,
        /// The stated height.
        height: usize,
    },
    /// Every weight is 0, where the table has no uniform fallback (an [`AliasTable`]
    /// chooses lights by power: with none, there is nothing to choose).
    AllZero,
    /// A parameter of the table's owner (a filter's radius) that is out of its range.
    Parameter(super::ParameterError),
    /// More entries along one dimension than one f32 sample can address: 2²⁴ (the
    /// values a uniform f32 takes in [½, 1)), since every bin or bucket must be
    /// reachable. A 1-D table or alias table has one dimension; a 2-D table has two, each
    /// sampled with its own coordinate, so its total is limited by memory only.
    TooLarge(usize),
}

impl fmt::Display for DistributionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            DistributionError::Empty => write!(f, "a distribution needs at least one weight"),
            DistributionError::InvalidWeight(i) => {
                write!(f, "weight {i} is negative or not finite")
            }
            DistributionError::InvalidPixel { x, y } => {
                write!(f, "the pixel at x = {x}, y = {y} is negative or not finite")
            }
            DistributionError::Shape { len, width, height } => {
                write!(
                    f,
                    "a {width} × {height} table needs {} weights, got {len}",
                    width * height
                )
            }
            DistributionError::AllZero => {
                write!(f, "every weight is 0: there is nothing to choose")
            }
            DistributionError::Parameter(e) => write!(f, "{e}"),
            DistributionError::TooLarge(n) => write!(
                f,
                "{n} entries along one dimension are too many (at most 2^24)"
            ),
        }
    }
}

impl core::error::Error for DistributionError {}

impl From<super::ParameterError> for DistributionError {
    fn from(e: super::ParameterError) -> DistributionError {
        DistributionError::Parameter(e)
    }
}

/// The entries one f32 coordinate can address along a dimension (see
/// [`DistributionError::TooLarge`]).
const MAX_ENTRIES: usize = 1 << 24;

/// Every weight finite and ≥ 0, and at least one.
pub(crate) fn check_weights(f: &[f32]) -> Result<(), DistributionError> {
    if f.is_empty() {
        return Err(DistributionError::Empty);
    }
    match f.iter().position(|&w| !(w >= 0.0 && w.is_finite())) {
        Some(i) => Err(DistributionError::InvalidWeight(i)),
        None => Ok(()),
    }
}

/// The weights with every entry whose probability `w / Σ w` is 0 in f32 (below 1.4e-45)
/// set to 0, and their sum (f64). Such an entry could otherwise be drawn — at `u = 0`,
/// or whenever rounding lands on it — with a pmf or pdf that reads 0 in f32, and a
/// renderer dividing by it would get ∞. Its true probability is below 10⁻⁴⁵: dropping
/// it changes nothing measurable.
fn drawable(f: &[f32]) -> (Vec<f32>, f64) {
    let total: f64 = f.iter().map(|&w| w as f64).sum();
    let kept: Vec<f32> = f
        .iter()
        .map(|&w| {
            if total > 0.0 && ((w as f64 / total) as f32) > 0.0 {
                w
            } else {
                0.0
            }
        })
        .collect();
    let sum = kept.iter().map(|&w| w as f64).sum();
    (kept, sum)
}

/// The largest f32 `x` with `⌊x n⌋ = i` (computed exactly in f64), and the smallest.
pub(crate) fn bin_bounds(i: usize, n: usize) -> (f32, f32) {
    let bin = |x: f32| (x as f64 * n as f64).floor() as i64;
    let mut lo = (i as f64 / n as f64) as f32;
    while bin(lo) < i as i64 {
        lo = lo.next_up();
    }
    while lo > 0.0 && bin(lo.next_down()) >= i as i64 {
        lo = lo.next_down();
    }
    let mut hi = ((i + 1) as f64 / n as f64) as f32;
    while bin(hi) > i as i64 {
        hi = hi.next_down();
    }
    (lo, hi.min(1.0))
}

/// A bin drawn from a discrete distribution ([`Distribution1D::sample_discrete`],
/// [`AliasTable::sample`]): its index and the probability of drawing it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteSample {
    /// The bin.
    pub index: usize,
    /// The probability that this bin is drawn.
    pub pmf: f32,
}

/// A bin drawn by [`Distribution1D::sample_discrete_remapped`], with the uniform number
/// that chose it stretched back over [0, 1) within the bin, for a second choice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RemappedSample {
    /// The bin.
    pub index: usize,
    /// The probability that this bin is drawn.
    pub pmf: f32,
    /// `u` remapped to [0, 1) within the bin: uniform, and independent of the choice.
    pub remapped: f32,
}

/// A point drawn by [`Distribution1D::sample_continuous`] from the piecewise-constant
/// density over [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuousSample {
    /// The point, in [0, 1], inside its bin.
    pub x: f32,
    /// The density at `x` ([`Distribution1D::pdf`]).
    pub pdf: f32,
    /// The bin that holds `x`.
    pub index: usize,
}

/// A piecewise-constant density on `[0, 1]` with `n` equal bins and weights `f`:
/// `p(x) = f[⌊x n⌋] / I` with `I = (1/n) Σ f` ([`Distribution1D::integral`]).
///
/// # Derivation
///
/// The CDF is piecewise linear through `F(i/n) = Σ_{j<i} f[j] / Σ f`. Inverting it: find
/// the bin `i` with `F(i/n) ≤ u < F((i+1)/n)` by binary search, then move linearly
/// inside it, `x = (i + (u − F_i)/(F_{i+1} − F_i)) / n`. The density of that `x` is the
/// slope of `F`, `f[i]/I`. Bins of zero weight have zero width in `u` and are never
/// chosen, even at `u = 0` or `u = 1`.
///
/// The CDF is kept in f64 and densities are computed from the weights themselves, so
/// weights spanning 10⁻³⁰ to 10³⁰ keep their exact densities (a bin whose probability is
/// below the CDF's 10⁻¹⁶ resolution next to a huge one is simply never drawn). A table of zeros
/// has integral 0 and samples uniformly (pbrt-v4's convention, so that a black
/// environment map can still be drawn from): its pdf is 1.
///
/// ```
/// use pathmath::sampling::Distribution1D;
///
/// // Bin 1 weighs three times bin 0: drawn with probability ¾, density 1.5 on [½, 1].
/// let d = Distribution1D::new(&[1.0, 3.0]).unwrap();
/// let s = d.sample_discrete(0.5);
/// assert_eq!((s.index, s.pmf), (1, 0.75));
/// let c = d.sample_continuous(0.625);
/// // Each a couple of f32 operations on values ≤ 1.5: ≤ 3·10⁻⁷.
/// assert!((c.x - 0.75).abs() < 1e-6 && (c.pdf - 1.5).abs() < 1e-6);
/// assert!((d.invert(c.x).unwrap() - 0.625).abs() < 1e-6);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution1D {
    func: Vec<f32>,
    /// `cdf[i] = F(i/n)`, `cdf[0] = 0`, `cdf[n] = 1`.
    cdf: Vec<f64>,
    /// `Σ f / n`.
    integral: f64,
}

impl Distribution1D {
    /// The distribution with bin weights `f` (each finite and ≥ 0).
    pub fn new(f: &[f32]) -> Result<Distribution1D, DistributionError> {
        check_weights(f)?;
        if f.len() > MAX_ENTRIES {
            return Err(DistributionError::TooLarge(f.len()));
        }
        let n = f.len();
        let (f, total) = drawable(f);
        let f = &f[..];
        let mut cdf = Vec::with_capacity(n + 1);
        cdf.push(0.0);
        let mut acc = 0.0f64;
        for (i, &w) in f.iter().enumerate() {
            acc += if total > 0.0 { w as f64 } else { 1.0 };
            cdf.push(if i + 1 == n {
                1.0
            } else {
                acc / if total > 0.0 { total } else { n as f64 }
            });
        }
        Ok(Distribution1D {
            func: f.to_vec(),
            cdf,
            integral: total / n as f64,
        })
    }

    /// Number of bins.
    #[must_use]
    pub fn len(&self) -> usize {
        self.func.len()
    }

    /// Never true: a distribution has at least one bin.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.func.is_empty()
    }

    /// The weights.
    #[must_use]
    pub fn func(&self) -> &[f32] {
        &self.func
    }

    /// `∫₀¹ f = Σ f / n` (in f64).
    #[must_use]
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// The probability of bin `i` (its weight over the sum; `1/n` for a table of zeros).
    #[must_use]
    pub fn pmf(&self, i: usize) -> f32 {
        self.pmf64(i) as f32
    }

    /// From the weight, not from the CDF: next to a weight of 10³⁰ the CDF cannot hold
    /// the width of a bin of weight 10⁻³⁰ (f64 keeps 16 digits), so such a bin is never
    /// drawn, but its density is still reported exactly.
    fn pmf64(&self, i: usize) -> f64 {
        match self.func.get(i) {
            Some(&w) if self.integral > 0.0 => w as f64 / (self.integral * self.len() as f64),
            Some(_) => 1.0 / self.len() as f64,
            None => 0.0,
        }
    }

    /// The density at `x ∈ [0, 1]` (0 outside).
    #[must_use]
    pub fn pdf(&self, x: f32) -> f32 {
        self.pdf64(x) as f32
    }

    /// The density in f64, so that a product of densities (a 2-D table's marginal times
    /// its conditional) does not underflow in between.
    fn pdf64(&self, x: f32) -> f64 {
        if !(0.0..=1.0).contains(&x) {
            return 0.0;
        }
        let n = self.len();
        let i = ((x as f64 * n as f64) as usize).min(n - 1);
        self.pmf64(i) * n as f64
    }

    /// The bin `i` with `F_i ≤ u < F_{i+1}` and non-zero width.
    fn find(&self, u: f64) -> usize {
        let n = self.len();
        // partition_point: the first k with cdf[k] > u; the bin is k − 1.
        let k = self.cdf.partition_point(|&c| c <= u);
        let mut i = k.saturating_sub(1).min(n - 1);
        // u = 1 (or rounding) can land on a trailing zero-width bin: step back to the
        // last bin with mass. u = F_i of a run of empty bins lands past them already.
        while i > 0 && self.cdf[i + 1] <= self.cdf[i] {
            i -= 1;
        }
        i
    }

    /// A bin chosen with probability [`Distribution1D::pmf`], and that probability.
    #[must_use]
    pub fn sample_discrete(&self, u: f32) -> DiscreteSample {
        let i = self.find(super::unit_interval(u) as f64);
        DiscreteSample {
            index: i,
            pmf: self.pmf(i),
        }
    }

    /// Like [`Distribution1D::sample_discrete`], also returning `u` remapped to [0, 1)
    /// within the chosen bin, so that one random number can drive a second choice.
    #[must_use]
    pub fn sample_discrete_remapped(&self, u: f32) -> RemappedSample {
        let u = super::unit_interval(u) as f64;
        let i = self.find(u);
        let (lo, hi) = (self.cdf[i], self.cdf[i + 1]);
        let r = (((u - lo) / (hi - lo)) as f32).clamp(0.0, 1.0f32.next_down());
        RemappedSample {
            index: i,
            pmf: self.pmf(i),
            remapped: r,
        }
    }

    /// A point `x ∈ [0, 1]` with density [`Distribution1D::pdf`], its density and its
    /// bin. `x` always lies in the bin it reports (rounding is moved back inside), so
    /// `pdf(x)` is the returned density.
    #[must_use]
    pub fn sample_continuous(&self, u: f32) -> ContinuousSample {
        let u = super::unit_interval(u) as f64;
        let i = self.find(u);
        let n = self.len();
        let (lo, hi) = (self.cdf[i], self.cdf[i + 1]);
        let t = ((u - lo) / (hi - lo)).clamp(0.0, 1.0);
        let x = ((i as f64 + t) / n as f64) as f32;
        let (bl, bh) = bin_bounds(i, n);
        ContinuousSample {
            x: x.clamp(bl, bh),
            pdf: (self.pmf64(i) * n as f64) as f32,
            index: i,
        }
    }

    /// The `u` that [`Distribution1D::sample_continuous`] maps to `x`; `None` outside
    /// [0, 1] or in a bin of zero weight (which no `u` reaches).
    #[must_use]
    pub fn invert(&self, x: f32) -> Option<f32> {
        if !(0.0..=1.0).contains(&x) {
            return None;
        }
        let n = self.len();
        let xs = x as f64 * n as f64;
        let i = (xs as usize).min(n - 1);
        let (lo, hi) = (self.cdf[i], self.cdf[i + 1]);
        if hi <= lo {
            return None;
        }
        Some((lo + (xs - i as f64).clamp(0.0, 1.0) * (hi - lo)) as f32)
    }
}

/// A piecewise-constant density on `[0, 1]²` from a `width × height` table (row-major,
/// `f[y * width + x]`): `p(u, v) = f[⌊v h⌋][⌊u w⌋] / I`, `I` the table's mean. An
/// environment map sampled by luminance (times `sin θ` for a lat-long map) is the usual
/// use.
///
/// # Derivation
///
/// Factor the density as the marginal of the row times the conditional within it:
/// `p(u, v) = p(v) p(u | v)`, `p(v) = ∫ p(u, v) du` — the row sums — and
/// `p(u | v) = p(u, v)/p(v)`, the row itself. Sampling `v` from the marginal with `u₁`
/// and then `u` from that row with `u₀` inverts both CDFs; the Jacobian is the product
/// of the two one-dimensional ones.
///
/// ```
/// use pathmath::glam::Vec2;
/// use pathmath::sampling::{Distribution2D, Warp};
///
/// // A 2 × 1 table whose right half weighs 3: density ½ on the left, 3/2 on the right.
/// let d = Distribution2D::new(&[1.0, 3.0], 2, 1).unwrap();
/// // Densities of a few f32 operations (≤ 10⁻⁶); the round trip through the inverse ≤ 10⁻⁵.
/// assert!((d.pdf(Vec2::new(0.25, 0.5)) - 0.5).abs() < 1e-6);
/// assert!((d.pdf(Vec2::new(0.75, 0.5)) - 1.5).abs() < 1e-6);
/// let p = Warp::sample(&d, Vec2::new(0.9, 0.5));
/// assert!(p.x > 0.5 && (d.invert(p).unwrap() - Vec2::new(0.9, 0.5)).length() < 1e-5);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution2D {
    rows: Vec<Distribution1D>,
    marginal: Distribution1D,
}

impl Distribution2D {
    /// The distribution of the `width × height` table `f` (row-major).
    pub fn new(
        f: &[f32],
        width: usize,
        height: usize,
    ) -> Result<Distribution2D, DistributionError> {
        if width == 0 || height == 0 || f.len() != width.saturating_mul(height) {
            return Err(if f.is_empty() {
                DistributionError::Empty
            } else {
                DistributionError::Shape {
                    len: f.len(),
                    width,
                    height,
                }
            });
        }
        check_weights(f)?;
        let (f, _) = drawable(f);
        let rows: Vec<Distribution1D> = f
            .chunks_exact(width)
            .map(Distribution1D::new)
            .collect::<Result<_, _>>()?;
        let marginal =
            Distribution1D::new(&rows.iter().map(|r| r.integral() as f32).collect::<Vec<_>>())?;
        Ok(Distribution2D { rows, marginal })
    }

    /// `(width, height)`.
    #[must_use]
    pub fn size(&self) -> (usize, usize) {
        (self.rows[0].len(), self.rows.len())
    }

    /// The table's mean, `∫∫ f`.
    #[must_use]
    pub fn integral(&self) -> f64 {
        self.marginal.integral()
    }

    /// The density at `p` (0 outside the unit square).
    #[must_use]
    pub fn pdf(&self, p: Vec2) -> f32 {
        if !((0.0..=1.0).contains(&p.x) && (0.0..=1.0).contains(&p.y)) {
            return 0.0;
        }
        let h = self.rows.len();
        let row = ((p.y as f64 * h as f64) as usize).min(h - 1);
        (self.marginal.pdf64(p.y) * self.rows[row].pdf64(p.x)) as f32
    }

    /// The density of cell `(column, row)` on `[0, 1]²` (f64), 0 outside the table.
    pub(crate) fn cell_density(&self, column: usize, row: usize) -> f64 {
        let (w, h) = self.size();
        match self.rows.get(row) {
            Some(r) => self.marginal.pmf64(row) * h as f64 * r.pmf64(column) * w as f64,
            None => 0.0,
        }
    }

    /// The `u` that [`Warp::sample`] maps to `p`; `None` where the density is 0.
    #[must_use]
    pub fn invert(&self, p: Vec2) -> Option<Vec2> {
        let uy = self.marginal.invert(p.y)?;
        let h = self.rows.len();
        let row = ((p.y as f64 * h as f64) as usize).min(h - 1);
        Some(Vec2::new(self.rows[row].invert(p.x)?, uy))
    }
}

impl Warp for Distribution2D {
    type Point = Vec2;
    /// The row from `u.y`, the column from `u.x`.
    fn sample(&self, u: Vec2) -> Vec2 {
        self.sample_with_pdf(u).0
    }
    /// The point and its density, from the two bins the walk chose.
    fn sample_with_pdf(&self, u: Vec2) -> (Vec2, f32) {
        let ContinuousSample {
            x: y, index: row, ..
        } = self.marginal.sample_continuous(u.y);
        let ContinuousSample {
            x, index: column, ..
        } = self.rows[row].sample_continuous(u.x);
        (Vec2::new(x, y), self.cell_density(column, row) as f32)
    }
    fn pdf(&self, p: Vec2) -> f32 {
        Distribution2D::pdf(self, p)
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        Distribution2D::invert(self, p)
    }
    fn domain(&self) -> Domain {
        Domain::Square
    }
}

/// Walker's alias method with Vose's construction: draws index `i` with probability
/// `wᵢ / Σ w` in O(1) from one random number, after O(n) set-up.
///
/// # Derivation
///
/// Scale the probabilities so that they average 1, `qᵢ = n wᵢ / Σ w`. Split them into
/// the "small" (`q < 1`) and the "large" (`q ≥ 1`). Repeatedly pair a small `s` with a
/// large `l`: bucket `s` keeps `q_s` of itself and gives the rest, `1 − q_s`, to `l`
/// (its alias), whose remaining `q_l − (1 − q_s)` goes back into a list. Each step
/// completes one bucket of total 1, so after n steps every bucket holds at most two
/// indices and the mass of `i` is `qᵢ`'s own part plus what it aliases in other buckets,
/// exactly `qᵢ`. Sampling: pick a bucket uniformly, then keep it with probability
/// `prob[bucket]` or take its alias. The set-up runs in f64; leftovers of rounding (a
/// bucket left at 1 − 10⁻¹⁶) are set to 1, but never for a weight of 0, which can
/// therefore never be drawn.
///
/// Source: Walker 1977; Vose 1991, "A Linear Algorithm for Generating Random Numbers with
/// a Given Distribution"; pbrt-v4 `AliasTable`.
///
/// ```
/// use pathmath::sampling::AliasTable;
///
/// let t = AliasTable::new(&[1.0, 2.0, 1.0]).unwrap();
/// assert_eq!(t.pmf(1), 0.5);
/// // The probabilities its columns and aliases imply are the weights' (f64 sums of f32
/// // thresholds: ~10⁻⁸).
/// let implied = t.implied_pmf();
/// assert!((implied[0] - 0.25).abs() < 1e-7 && (implied[1] - 0.5).abs() < 1e-7);
/// assert!(t.sample(0.3).index < 3);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct AliasTable {
    /// Probability of keeping bucket i.
    prob: Vec<f64>,
    alias: Vec<u32>,
    /// The normalised probabilities `wᵢ / Σ w`.
    pmf: Vec<f64>,
}

impl AliasTable {
    /// The table for weights `w` (finite, ≥ 0, not all zero).
    ///
    /// # Errors
    ///
    /// [`DistributionError::AllZero`] when every weight is 0; the errors of
    /// [`Distribution1D::new`] otherwise.
    pub fn new(w: &[f32]) -> Result<AliasTable, DistributionError> {
        check_weights(w)?;
        if w.len() > MAX_ENTRIES {
            return Err(DistributionError::TooLarge(w.len()));
        }
        let n = w.len();
        let (w, total) = drawable(w);
        if total <= 0.0 {
            // All zero: there is nothing to draw.
            return Err(DistributionError::AllZero);
        }
        let pmf: Vec<f64> = w.iter().map(|&x| x as f64 / total).collect();
        let mut q: Vec<f64> = pmf.iter().map(|&p| p * n as f64).collect();
        let mut prob = vec![0.0f64; n];
        let mut alias: Vec<u32> = (0..n as u32).collect();
        let (mut small, mut large): (Vec<usize>, Vec<usize>) = (0..n).partition(|&i| q[i] < 1.0);
        while let (Some(&s), Some(&l)) = (small.last(), large.last()) {
            small.pop();
            prob[s] = q[s];
            alias[s] = l as u32;
            q[l] -= 1.0 - q[s];
            if q[l] < 1.0 {
                large.pop();
                small.push(l);
            }
        }
        // Whatever is left holds 1 up to rounding; a zero weight keeps probability 0
        // and points at a bucket with mass.
        let some_positive = pmf.iter().position(|&p| p > 0.0).unwrap_or(0) as u32;
        for i in large.into_iter().chain(small) {
            if pmf[i] > 0.0 {
                prob[i] = 1.0;
            } else {
                prob[i] = 0.0;
                alias[i] = some_positive;
            }
        }
        Ok(AliasTable { prob, alias, pmf })
    }

    /// Number of entries.
    #[must_use]
    pub fn len(&self) -> usize {
        self.prob.len()
    }

    /// Never true: a table has at least one entry.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.prob.is_empty()
    }

    /// The probability of index `i` (0 out of range).
    #[must_use]
    pub fn pmf(&self, i: usize) -> f32 {
        self.pmf.get(i).map_or(0.0, |&p| p as f32)
    }

    /// An index with probability [`AliasTable::pmf`], from one `u ∈ [0, 1]`: the bucket
    /// is `⌊u n⌋` and the keep-or-alias decision uses the fraction `u n − ⌊u n⌋`, so with
    /// n buckets that decision has `24 − log₂ n` bits.
    #[must_use]
    pub fn sample(&self, u: f32) -> DiscreteSample {
        let n = self.len();
        let x = super::unit_interval(u) as f64 * n as f64;
        let bucket = (x as usize).min(n - 1);
        // u comes on a lattice (2⁻²⁴ for a uniform f32), so the fraction does too, with
        // step n·2⁻²⁴ — and lands exactly on 0 with that probability, where `frac < prob`
        // would keep even a bucket of probability 10⁻⁵⁰. Testing the middle of the
        // lattice step instead makes P(keep) = prob to within half a step.
        let frac = (x - bucket as f64 + 0.5 * n as f64 * f64::from(f32::EPSILON) * 0.5).min(1.0);
        let i = if frac < self.prob[bucket] {
            bucket
        } else {
            self.alias[bucket] as usize
        };
        DiscreteSample {
            index: i,
            pmf: self.pmf(i),
        }
    }

    /// The probability that [`AliasTable::sample`] returns `i`, recomputed from the
    /// buckets: `(prob[i] + Σ_{j: alias[j] = i} (1 − prob[j])) / n`. Equal to
    /// [`AliasTable::pmf`] up to rounding when the construction is right; the tests
    /// check that.
    #[must_use]
    pub fn implied_pmf(&self) -> Vec<f64> {
        let n = self.len();
        let mut p = vec![0.0f64; n];
        for j in 0..n {
            p[j] += self.prob[j] / n as f64;
            p[self.alias[j] as usize] += (1.0 - self.prob[j]) / n as f64;
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use alloc::string::ToString;

    use super::*;

    #[test]
    fn errors_and_edges() {
        assert_eq!(Distribution1D::new(&[]), Err(DistributionError::Empty));
        assert_eq!(
            Distribution1D::new(&[1.0, -1.0]),
            Err(DistributionError::InvalidWeight(1))
        );
        assert_eq!(
            Distribution1D::new(&[f32::NAN]),
            Err(DistributionError::InvalidWeight(0))
        );
        assert!(matches!(
            Distribution2D::new(&[1.0; 5], 2, 2),
            Err(DistributionError::Shape { .. })
        ));
        assert_eq!(
            AliasTable::new(&[0.0, 0.0]),
            Err(DistributionError::AllZero)
        );
        assert!(
            DistributionError::AllZero
                .to_string()
                .contains("every weight is 0")
        );
        // Zeros: uniform, integral 0.
        let z = Distribution1D::new(&[0.0; 4]).unwrap();
        assert_eq!(z.integral(), 0.0);
        assert_eq!(z.pdf(0.3), 1.0);
        // Zero-weight bins are never drawn, even at u = 0 and u = 1.
        let d = Distribution1D::new(&[0.0, 1.0, 0.0, 3.0, 0.0]).unwrap();
        assert_eq!(d.sample_discrete(0.0).index, 1);
        assert_eq!(d.sample_discrete(1.0).index, 3);
        assert_eq!(d.sample_discrete(0.25).index, 3);
        let ContinuousSample { x, pdf, index: i } = d.sample_continuous(1.0);
        assert_eq!((i, pdf), (3, d.pdf(x)));
        assert!(x < 0.8 && d.pdf(x) > 0.0);
        assert_eq!(d.invert(0.1), None);
        assert_eq!(d.pdf(1.5), 0.0);
    }

    #[test]
    fn bin_bounds_are_tight() {
        for n in [1usize, 3, 7, 10, 1000, 4097] {
            for i in [0, n / 2, n - 1] {
                let (lo, hi) = bin_bounds(i, n);
                let bin = |x: f32| (x as f64 * n as f64).floor() as usize;
                assert_eq!((bin(lo), bin(hi).min(n - 1)), (i, i), "n = {n}, i = {i}");
                if lo > 0.0 {
                    assert_eq!(bin(lo.next_down()), i - 1);
                }
            }
        }
    }
}
