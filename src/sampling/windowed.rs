//! §1.4 — A piecewise-constant 2-D density restricted to any axis-aligned window, by a
//! summed-area table (pbrt-v4's `WindowedPiecewiseConstant2D`).

use alloc::{vec, vec::Vec};

use glam::Vec2;

use super::{DistributionError, Domain, Warp};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

/// A piecewise-constant density on `[0, 1]²` (a `width × height` table, rows along y)
/// that can be sampled restricted to any box `[a, b] ⊂ [0, 1]²`, cells cut by the box
/// included, without building a table per box: the part of a sky seen through a portal
/// or a window, a texture's footprint.
///
/// # Derivation
///
/// The summed-area table `S[i][j] = Σ_{x < i, y < j} f` (in f64) gives the integral
/// `I(x, y) = ∫₀ˣ∫₀ʸ f` at every grid point, and because `f` is constant on each cell,
/// `I` is bilinear inside a cell: the bilinear interpolation of `S` at the cell's corners
/// *is* `I` there, exactly. A box's integral is then
/// `I(b.x, b.y) − I(a.x, b.y) − I(b.x, a.y) + I(a.x, a.y)`, four lookups whatever its
/// size.
///
/// Sampling the box by its marginal and conditional CDFs: `y` has the CDF
/// `F(y) = J(a.y, y)/J(a.y, b.y)` with `J(y₀, y₁)` the box's integral between rows
/// `y₀, y₁`. `F` is piecewise linear (linear inside each row of cells), so `F(y) = u₁` is
/// solved by a binary search over the rows' boundaries and a linear step inside one.
/// Given `y` (in row `j`), `x` has the density of row `j` restricted to `[a.x, b.x]`,
/// whose CDF is piecewise linear too, from the row's prefix sums `S[i][j+1] − S[i][j]`.
/// The density at a point of the box is `f(cell) / (cell area · J(a.y, b.y))`, with
/// `cell area = 1/(width · height)`; 0 outside the box.
///
/// Memory: the table of `(width + 1)(height + 1)` f64 sums, 8 bytes per cell (an 8192 ×
/// 4096 sky takes 268 MB); the sums are f64 because a box's integral is a difference of
/// four of them, which in f32 would cancel to nothing for a small box far into a large
/// table.
///
/// ```
/// use pathmath::glam::Vec2;
/// use pathmath::sampling::WindowedDistribution2D;
///
/// // A 4 × 2 table; the window x ∈ [0.625, 1] cuts column 2's cells in half.
/// let t = WindowedDistribution2D::new(&[1.0, 2.0, 3.0, 4.0, 1.0, 2.0, 3.0, 4.0], 4, 2).unwrap();
/// let (a, b) = (Vec2::new(0.625, 0.0), Vec2::new(1.0, 1.0));
/// let (p, pdf) = t.sample(Vec2::new(0.3, 0.7), a, b).unwrap();
/// assert!(p.x >= 0.625 && p.x <= 1.0 && pdf == t.pdf(p, a, b));
/// // The window's integral: 0.125 wide of column 2 at 3, all of column 3 (0.25) at 4
/// // (exact: every number here is a short binary fraction).
/// assert_eq!(t.integral(a, b), 3.0 * 0.125 + 4.0 * 0.25);
/// ```
#[derive(Clone, Debug)]
pub struct WindowedDistribution2D {
    width: usize,
    height: usize,
    /// `(width + 1) × (height + 1)`, row-major in y: `sat[j * (width + 1) + i]`.
    sat: Vec<f64>,
    f: Vec<f32>,
}

impl WindowedDistribution2D {
    /// The table `f` of `width × height` weights (row `y`, column `x` at `f[y * width + x]`),
    /// each ≥ 0 and finite.
    ///
    /// # Errors
    ///
    /// [`DistributionError::Shape`] for a length that is not `width × height`,
    /// [`DistributionError::Empty`] for no cells, [`DistributionError::InvalidWeight`] for a
    /// negative, NaN or infinite weight, and [`DistributionError::TooLarge`] for a side
    /// above 2²⁴ (a coordinate an f32 cannot address).
    pub fn new(
        f: &[f32],
        width: usize,
        height: usize,
    ) -> Result<WindowedDistribution2D, DistributionError> {
        if width == 0 || height == 0 {
            return Err(DistributionError::Empty);
        }
        if f.len() != width * height {
            return Err(DistributionError::Shape {
                len: f.len(),
                width,
                height,
            });
        }
        if width.max(height) > 1 << 24 {
            return Err(DistributionError::TooLarge(width.max(height)));
        }
        if let Some(i) = f.iter().position(|&v| !(v >= 0.0 && v.is_finite())) {
            return Err(DistributionError::InvalidWeight(i));
        }
        let w1 = width + 1;
        let mut sat = vec![0.0f64; w1 * (height + 1)];
        for j in 0..height {
            let mut row = 0.0f64;
            for i in 0..width {
                row += f[j * width + i] as f64;
                sat[(j + 1) * w1 + i + 1] = sat[j * w1 + i + 1] + row;
            }
        }
        Ok(WindowedDistribution2D {
            width,
            height,
            sat,
            f: f.to_vec(),
        })
    }

    fn s(&self, i: usize, j: usize) -> f64 {
        self.sat[j * (self.width + 1) + i]
    }

    /// The cell index and fraction of a coordinate `t ∈ [0, 1]` on `n` cells.
    fn split(t: f64, n: usize) -> (usize, f64) {
        let x = t.clamp(0.0, 1.0) * n as f64;
        let i = (x as usize).min(n - 1);
        (i, x - i as f64)
    }

    /// `I(x, y) = Σ f over [0, x] × [0, y]` in cell units (the integral times
    /// `width · height`), the bilinear interpolation of the table.
    fn sum_to(&self, x: f64, y: f64) -> f64 {
        let ((i, fx), (j, fy)) = (Self::split(x, self.width), Self::split(y, self.height));
        let (s00, s10, s01, s11) = (
            self.s(i, j),
            self.s(i + 1, j),
            self.s(i, j + 1),
            self.s(i + 1, j + 1),
        );
        s00 + fx * (s10 - s00) + fy * (s01 - s00) + fx * fy * (s11 - s10 - s01 + s00)
    }

    /// `Σ f` over the box `[a, b]`, in cell units.
    fn box_sum(&self, a: (f64, f64), b: (f64, f64)) -> f64 {
        self.sum_to(b.0, b.1) - self.sum_to(a.0, b.1) - self.sum_to(b.0, a.1)
            + self.sum_to(a.0, a.1)
    }

    /// `∫ f` over the box `[a, b]` (a table of ones has integral 1 over the square).
    #[must_use]
    pub fn integral(&self, a: Vec2, b: Vec2) -> f64 {
        let s = self.box_sum((a.x as f64, a.y as f64), (b.x as f64, b.y as f64));
        s.max(0.0) / (self.width * self.height) as f64
    }

    /// A point of the box `[a, b]` for `u ∈ [0, 1]²` with density ∝ `f` there, and that
    /// density; `None` when `f` integrates to 0 over the box (or the box is empty or not
    /// inside the square).
    #[must_use]
    pub fn sample(&self, u: Vec2, a: Vec2, b: Vec2) -> Option<(Vec2, f32)> {
        let u = super::unit_square(u);
        let (a, b) = ((a.x as f64, a.y as f64), (b.x as f64, b.y as f64));
        if !(0.0 <= a.0 && a.0 < b.0 && b.0 <= 1.0 && 0.0 <= a.1 && a.1 < b.1 && b.1 <= 1.0) {
            return None;
        }
        let total = self.box_sum(a, b);
        if total.is_nan() || total <= 0.0 {
            return None;
        }
        // u below 1, so that the target is below the total and falls in a piece of
        // positive slope.
        let u = u.min(Vec2::splat(1.0 - f32::EPSILON / 2.0)).as_dvec2();
        // y: the box's sum between a.y and y is piecewise linear in y.
        let y = invert_piecewise_linear(a.1, b.1, self.height, u.y * total, &|y| {
            self.box_sum(a, (b.0, y))
        });
        // x: row j's sum between a.x and x, piecewise linear in x; j is the row of the
        // f32 y returned, so that the density reported is the row's sampled.
        let y = ((y as f32).clamp(a.1 as f32, b.1 as f32)) as f64;
        let j = Self::split(y, self.height).0;
        let row_to = |x: f64| {
            let (i, fx) = Self::split(x, self.width);
            let (r0, r1) = (
                self.s(i, j + 1) - self.s(i, j),
                self.s(i + 1, j + 1) - self.s(i + 1, j),
            );
            r0 + fx * (r1 - r0)
        };
        let row_total = row_to(b.0) - row_to(a.0);
        if row_total.is_nan() || row_total <= 0.0 {
            return None; // rounding put y on a row with nothing in the box
        }
        let x = invert_piecewise_linear(a.0, b.0, self.width, u.x * row_total, &|x| {
            row_to(x) - row_to(a.0)
        });
        let p = Vec2::new(
            (x as f32).clamp(a.0 as f32, b.0 as f32),
            (y as f32).clamp(a.1 as f32, b.1 as f32),
        );
        let pdf = self.density(p, total);
        (pdf > 0.0).then_some((p, pdf))
    }

    /// The density with which [`WindowedDistribution2D::sample`] returns `p` for the box
    /// `[a, b]`: `f(cell)/(∫_box f)`; 0 outside the box.
    #[must_use]
    pub fn pdf(&self, p: Vec2, a: Vec2, b: Vec2) -> f32 {
        if !(p.cmpge(a).all() && p.cmple(b).all()) {
            return 0.0;
        }
        let total = self.box_sum((a.x as f64, a.y as f64), (b.x as f64, b.y as f64));
        if total.is_nan() || total <= 0.0 {
            return 0.0;
        }
        self.density(p, total)
    }

    fn density(&self, p: Vec2, total: f64) -> f32 {
        let (i, j) = (
            Self::split(p.x as f64, self.width).0,
            Self::split(p.y as f64, self.height).0,
        );
        (self.f[j * self.width + i] as f64 / total * (self.width * self.height) as f64) as f32
    }

    /// The table's bytes (the sums and the weights).
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.sat.len() * 8 + self.f.len() * 4
    }

    /// The table restricted to the box `[a, b]`, as a [`Warp`] for `testing::verify`.
    #[must_use]
    pub fn window(&self, a: Vec2, b: Vec2) -> Window<'_> {
        Window { table: self, a, b }
    }
}

/// The `t ∈ [lo, hi]` at which `g` — nondecreasing, linear between the grid lines `k/n`,
/// `g(lo) = 0` — reaches `target ∈ [0, g(hi))`: a binary search for the first piece
/// (between `lo`, the lines inside `(lo, hi)` and `hi`) whose right end exceeds `target`,
/// which has a positive slope, then the linear step inside it.
fn invert_piecewise_linear(lo: f64, hi: f64, n: usize, target: f64, g: &dyn Fn(f64) -> f64) -> f64 {
    let first = (lo * n as f64).floor() as usize + 1; // the first line above lo
    let lines = ((hi * n as f64).ceil() as usize).saturating_sub(first); // lines below hi
    // Boundary m: lo for 0, the m-th line inside for 1..=lines, hi for lines + 1.
    let at = |m: usize| match m {
        0 => lo,
        m if m <= lines => (first + m - 1) as f64 / n as f64,
        _ => hi,
    };
    // The smallest m ∈ [0, lines] with g(at(m + 1)) > target (m = lines if none).
    let (mut m, mut end) = (0, lines);
    while m < end {
        let mid = (m + end) / 2;
        if g(at(mid + 1)) > target {
            end = mid
        } else {
            m = mid + 1
        }
    }
    let (left, right) = (at(m), at(m + 1));
    let (g0, g1) = (g(left), g(right));
    if g1 > g0 {
        (left + (target - g0) / (g1 - g0) * (right - left)).clamp(left, right)
    } else {
        left
    }
}

/// A [`WindowedDistribution2D`] restricted to a box, as a warp onto
/// [`Domain::Rectangle`] (see [`WindowedDistribution2D::window`]). A `u` for which the
/// box has no density gives the box's lower corner.
#[derive(Clone, Copy, Debug)]
pub struct Window<'a> {
    table: &'a WindowedDistribution2D,
    a: Vec2,
    b: Vec2,
}

impl Warp for Window<'_> {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        self.table.sample(u, self.a, self.b).map_or(self.a, |s| s.0)
    }
    fn pdf(&self, p: Vec2) -> f32 {
        self.table.pdf(p, self.a, self.b)
    }
    /// Not inverted: `None`.
    fn invert(&self, _: Vec2) -> Option<Vec2> {
        None
    }
    fn domain(&self) -> Domain {
        Domain::Rectangle {
            min: self.a,
            max: self.b,
        }
    }
}
