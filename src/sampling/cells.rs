//! What the 2-D tables share: a table of cells on `[0, 1]²` that a walk from `u` reaches,
//! and the pdf, inverse and sample that follow from it.

use glam::Vec2;

use super::distribution::{DistributionError, bin_bounds};

/// Where a sample lands: its cell and its fractions inside it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cell {
    pub x: usize,
    pub y: usize,
    pub t: (f64, f64),
}

/// A piecewise-constant table on `[0, 1]²` sampled by a walk from `u` to a cell.
pub(crate) trait CellTable {
    /// `(width, height)` in cells.
    fn cells(&self) -> (usize, usize);
    /// The density on `[0, 1]²` of cell `(x, y)` (f64): exactly the walk's; 0 outside.
    fn cell_density(&self, x: usize, y: usize) -> f64;
    /// The cell `u` falls in and its fractions there.
    fn walk(&self, u: Vec2) -> Cell;
    /// The `u` that the walk maps to cell `(x, y)` at fractions `t`; `None` for a cell
    /// of density 0 (which no `u` reaches) or outside the table.
    fn unwalk(&self, x: usize, y: usize, t: (f64, f64)) -> Option<Vec2>;
}

/// The cell of `p ∈ [0, 1]²` and its fractions there; `None` outside the square.
fn locate(table: &impl CellTable, p: Vec2) -> Option<(usize, usize, (f64, f64))> {
    if !((0.0..=1.0).contains(&p.x) && (0.0..=1.0).contains(&p.y)) {
        return None;
    }
    let (w, h) = table.cells();
    let (sx, sy) = (p.x as f64 * w as f64, p.y as f64 * h as f64);
    let (x, y) = ((sx as usize).min(w - 1), (sy as usize).min(h - 1));
    Some((x, y, (sx - x as f64, sy - y as f64)))
}

/// The density at `p` (0 outside the unit square).
pub(crate) fn pdf(table: &impl CellTable, p: Vec2) -> f32 {
    locate(table, p).map_or(0.0, |(x, y, _)| table.cell_density(x, y) as f32)
}

/// The `u` that [`sample`] maps to `p`; `None` where the density is 0.
pub(crate) fn invert(table: &impl CellTable, p: Vec2) -> Option<Vec2> {
    let (x, y, t) = locate(table, p)?;
    table.unwalk(x, y, t)
}

/// The point at fractions `t` of cell `i` of `n`, in f32 and inside the cell (rounding
/// is moved back), so that the pdf of the point is the cell's.
fn inside_cell(i: usize, t: f64, n: usize) -> f32 {
    let p = ((i as f64 + t) / n as f64) as f32;
    if (p as f64 * n as f64) as usize == i {
        p
    } else {
        let (lo, hi) = bin_bounds(i, n);
        p.clamp(lo, hi)
    }
}

/// The point that `u` walks to and the density of its cell.
pub(crate) fn sample(table: &impl CellTable, u: Vec2) -> (Vec2, f32) {
    let Cell { x, y, t } = table.walk(super::unit_square(u));
    let (w, h) = table.cells();
    (
        Vec2::new(inside_cell(x, t.0, w), inside_cell(y, t.1, h)),
        table.cell_density(x, y) as f32,
    )
}

/// A `width × height` table's weights `f` are there and of the right number.
pub(crate) fn check_shape(f: &[f32], width: usize, height: usize) -> Result<(), DistributionError> {
    if f.is_empty() {
        return Err(DistributionError::Empty);
    }
    if width == 0 || height == 0 || f.len() != width.saturating_mul(height) {
        return Err(DistributionError::Shape {
            len: f.len(),
            width,
            height,
        });
    }
    Ok(())
}

/// The `Warp` of a [`CellTable`] on the unit square, and its inherent `size`,
/// `integral`, `pdf` and `invert` (the type has `width`, `height` and `integral` fields).
macro_rules! cell_table_warp {
    ($t:ty) => {
        impl $t {
            /// `(width, height)`.
            #[must_use]
            pub fn size(&self) -> (usize, usize) {
                (self.width, self.height)
            }

            /// The table's mean, `∫∫ f` (0 for a table of zeros).
            #[must_use]
            pub fn integral(&self) -> f64 {
                self.integral
            }

            /// The density at `p` (0 outside the unit square).
            #[must_use]
            pub fn pdf(&self, p: Vec2) -> f32 {
                cells::pdf(self, p)
            }

            /// The `u` that [`Warp::sample`] maps to `p`; `None` where the density is 0.
            #[must_use]
            pub fn invert(&self, p: Vec2) -> Option<Vec2> {
                cells::invert(self, p)
            }
        }

        impl Warp for $t {
            type Point = Vec2;
            fn sample(&self, u: Vec2) -> Vec2 {
                cells::sample(self, u).0
            }
            /// The point and the density of its cell, from one walk. The point is kept
            /// inside the cell it was drawn in (rounding to f32 is moved back), so `pdf`
            /// of it agrees.
            fn sample_with_pdf(&self, u: Vec2) -> (Vec2, f32) {
                cells::sample(self, u)
            }
            fn pdf(&self, p: Vec2) -> f32 {
                cells::pdf(self, p)
            }
            fn invert(&self, p: Vec2) -> Option<Vec2> {
                cells::invert(self, p)
            }
            fn domain(&self) -> Domain {
                Domain::Square
            }
        }
    };
}
pub(crate) use cell_table_warp;
