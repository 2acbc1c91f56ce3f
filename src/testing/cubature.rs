//! Global adaptive cubature of a vector of integrands over the cells of a set of charts:
//! the quadrature behind [`super::verify_bsdf`], whose lobes (a GGX fan at grazing
//! incidence, a refraction near the critical angle, the horizon where a side's density
//! stops) are thinner than any fixed grid that is affordable everywhere.
//!
//! Each leaf rectangle is integrated by the midpoint rule on 4 × 4 and on 8 × 8 points;
//! the difference bounds the finer value's error (by a factor ~3 where the integrand is
//! smooth, and about equal to it where it jumps inside the leaf). The leaf with the
//! largest difference is split in four until the sum of the differences is below the
//! target or the budget of evaluations is spent; the sum is reported as the error bound.
//! A feature thinner than an eighth of a leaf can hide from both rules: the caller
//! refines the cells where the samples disagree with the integral ([`Cubature::refine`]),
//! so that the samples choose where to look harder, never the value.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use glam::Vec3;

use super::charts::Chart;

/// A leaf: which cell it belongs to, its chart rectangle, its value and error.
struct Leaf<const K: usize> {
    cell: usize,
    depth: u32,
    lo: (f64, f64),
    hi: (f64, f64),
    value: [f64; K],
    err: f64,
}

/// Heap entry: a leaf's error and index.
struct ByError(f64, usize);
impl PartialEq for ByError {
    fn eq(&self, o: &Self) -> bool {
        self.0.total_cmp(&o.0) == Ordering::Equal
    }
}
impl Eq for ByError {}
impl PartialOrd for ByError {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for ByError {
    fn cmp(&self, o: &Self) -> Ordering {
        self.0.total_cmp(&o.0)
    }
}

/// The integrals per cell of `charts[k]`'s `dims[k]` grid (cells numbered chart by chart,
/// row-major), with their error bounds.
pub(crate) struct Cubature<const K: usize> {
    /// Per cell: the integral of each component.
    pub values: Vec<[f64; K]>,
    /// Per cell: the error bound (of the largest component).
    pub errors: Vec<f64>,
    /// Evaluations of the integrand spent.
    pub evaluations: usize,
    cells: Vec<(usize, (f64, f64), (f64, f64))>,
}

/// 4 × 4 and 8 × 8 midpoint rules on `[lo, hi]` of `chart`: the finer value and its
/// error estimate, the largest over the components of
///
/// * `|I₈ − I₄|` — about 3× the finer rule's error where the integrand is smooth;
/// * where a component is 0 at some of the 64 points and not at others (the edge of its
///   support: the horizon of one side, a cone's rim), also `max |v| · A / 8`, for the
///   leaf's measure `A`: a straight edge crosses at most 15 of the 8 × 8 sub-cells, and
///   the midpoint rule errs by at most half of each one's share, `max |v| A / 64`.
///   Without it, two rules that both misplace an edge can agree by chance: a thin cone's
///   integral came out 1.9·10⁻⁴ high with an estimate of 10⁻⁵.
fn estimate<const K: usize>(
    chart: &Chart,
    lo: (f64, f64),
    hi: (f64, f64),
    f: &impl Fn(Vec3) -> [f64; K],
) -> ([f64; K], f64) {
    let mut coarse = [0.0; K];
    let mut fine = [0.0; K];
    let (mut big, mut zeros, mut area) = ([0.0f64; K], [0u32; K], 0.0);
    let (h0, h1) = ((hi.0 - lo.0) / 8.0, (hi.1 - lo.1) / 8.0);
    for i in 0..8 {
        let a0 = chart.along0(lo.0 + (i as f64 + 0.5) * h0);
        for j in 0..8 {
            let (p, jac) = chart.join(a0, chart.along1(lo.1 + (j as f64 + 0.5) * h1));
            let v = f(p);
            area += jac * h0 * h1;
            for c in 0..K {
                fine[c] += v[c] * jac * h0 * h1;
                big[c] = big[c].max((v[c] * jac).abs());
                zeros[c] += (v[c] == 0.0) as u32;
            }
        }
    }
    let (g0, g1) = ((hi.0 - lo.0) / 4.0, (hi.1 - lo.1) / 4.0);
    for i in 0..4 {
        let a0 = chart.along0(lo.0 + (i as f64 + 0.5) * g0);
        for j in 0..4 {
            let (p, jac) = chart.join(a0, chart.along1(lo.1 + (j as f64 + 0.5) * g1));
            for (a, v) in coarse.iter_mut().zip(f(p)) {
                *a += v * jac * g0 * g1;
            }
        }
    }
    let mean_jac = area / ((hi.0 - lo.0) * (hi.1 - lo.1));
    let err = (0..K)
        .map(|c| {
            let rules = (fine[c] - coarse[c]).abs();
            let edge = if (1..64).contains(&zeros[c]) {
                big[c] / mean_jac * area / 8.0
            } else {
                0.0
            };
            rules.max(edge)
        })
        .fold(0.0, f64::max);
    (fine, if err.is_finite() { err } else { f64::INFINITY })
}

impl<const K: usize> Cubature<K> {
    /// Integrates `f` over every cell, refining until the summed error bound is ≤ `target`
    /// or about `budget` evaluations are spent.
    pub(crate) fn new(
        charts: &[Chart],
        dims: &[(usize, usize)],
        f: &impl Fn(Vec3) -> [f64; K],
        target: f64,
        budget: usize,
    ) -> Cubature<K> {
        let mut cells = Vec::new();
        for (k, &(n0, n1)) in dims.iter().enumerate() {
            for i in 0..n0 {
                for j in 0..n1 {
                    cells.push((
                        k,
                        (i as f64 / n0 as f64, j as f64 / n1 as f64),
                        ((i + 1) as f64 / n0 as f64, (j + 1) as f64 / n1 as f64),
                    ));
                }
            }
        }
        let mut c = Cubature {
            values: vec![[0.0; K]; cells.len()],
            errors: vec![0.0; cells.len()],
            evaluations: 0,
            cells,
        };
        let roots: Vec<usize> = (0..c.cells.len()).collect();
        c.refine_cells(charts, &roots, f, target, budget, 0);
        c
    }

    /// Integrates the `cells` afresh, adaptively, to a summed error ≤ `target` within
    /// about `budget` evaluations, and stores their values and errors. Every leaf is split
    /// at least down to `min_depth` (each level halves a cell's sides) whatever its error
    /// estimate: a feature that both rules of a cell miss shows no error to refine by, and
    /// a cell that holds samples where it integrates to nothing is such a case.
    pub(crate) fn refine_cells(
        &mut self,
        charts: &[Chart],
        cells: &[usize],
        f: &impl Fn(Vec3) -> [f64; K],
        target: f64,
        budget: usize,
        min_depth: u32,
    ) {
        let key = |err: f64, depth: u32| {
            if depth < min_depth {
                f64::INFINITY
            } else {
                err
            }
        };
        let mut leaves: Vec<Leaf<K>> = Vec::new();
        let mut heap = BinaryHeap::new();
        let mut total = 0.0;
        let mut spent = 0usize;
        for &cell in cells {
            let (k, lo, hi) = self.cells[cell];
            let (value, err) = estimate(&charts[k], lo, hi, f);
            spent += 80;
            total += err;
            heap.push(ByError(key(err, 0), leaves.len()));
            leaves.push(Leaf {
                cell,
                depth: 0,
                lo,
                hi,
                value,
                err,
            });
        }
        let mut dead = vec![false; leaves.len()];
        let mut forced = if min_depth > 0 { cells.len() } else { 0 };
        while (total > target || forced > 0) && spent < budget {
            let Some(ByError(priority, i)) = heap.pop() else {
                break;
            };
            if !(priority > 0.0) {
                break;
            }
            let (err, depth) = (leaves[i].err, leaves[i].depth);
            if depth < min_depth {
                forced -= 1;
            }
            dead[i] = true;
            total -= err;
            let (cell, lo, hi) = (leaves[i].cell, leaves[i].lo, leaves[i].hi);
            let mid = (0.5 * (lo.0 + hi.0), 0.5 * (lo.1 + hi.1));
            let k = self.cells[cell].0;
            for (a, b) in [
                (lo, mid),
                ((mid.0, lo.1), (hi.0, mid.1)),
                ((lo.0, mid.1), (mid.0, hi.1)),
                (mid, hi),
            ] {
                let (value, err) = estimate(&charts[k], a, b, f);
                spent += 80;
                total += err;
                heap.push(ByError(key(err, depth + 1), leaves.len()));
                leaves.push(Leaf {
                    cell,
                    depth: depth + 1,
                    lo: a,
                    hi: b,
                    value,
                    err,
                });
                dead.push(false);
                forced += (depth + 1 < min_depth) as usize;
            }
        }
        self.evaluations += spent;
        for &cell in cells {
            self.values[cell] = [0.0; K];
            self.errors[cell] = 0.0;
        }
        for (leaf, _) in leaves.iter().zip(&dead).filter(|(_, d)| !**d) {
            for (a, v) in self.values[leaf.cell].iter_mut().zip(leaf.value) {
                *a += v;
            }
            self.errors[leaf.cell] += leaf.err;
        }
    }

    /// The sum over all cells of component `c`, and the summed error bound.
    pub(crate) fn total(&self, c: usize) -> (f64, f64) {
        (
            self.values.iter().map(|v| v[c]).sum(),
            self.errors.iter().sum(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Frame;

    /// A normalised cone of half-angle 0.05 rad tilted 60° from the chart's axis, with a
    /// jump at its rim, on 16 × 16 initial cells (each 8² points, ~0.02 × 0.04 rad apart
    /// there: the cone is hit, its rim is not resolved). The value must be within its own
    /// error estimate of the exact 1, and the estimate ≤ 10⁻³, a thousandth of the mass,
    /// where the initial cells alone misplace the rim by up to a cell's share of the cone:
    /// the adaptive rule found the rim and refined along it. Without the edge term of
    /// `estimate` the value was 1.9·10⁻⁴ off with an estimate of 10⁻⁵ (it fails).
    #[test]
    fn a_thin_tilted_cone_integrates_to_one_within_the_bound() {
        let axis = Vec3::new(60f32.to_radians().sin(), 0.0, 60f32.to_radians().cos());
        let cos_max = 0.05f64.cos();
        let pdf = move |w: Vec3| {
            [if (w.dot(axis) as f64) >= cos_max {
                1.0 / (std::f64::consts::TAU * (1.0 - cos_max))
            } else {
                0.0
            }]
        };
        let charts = [Chart::Band {
            frame: Frame::from_normal(Vec3::Z),
            lo: 0.0,
            hi: 2.0,
        }];
        let c = Cubature::new(&charts, &[(16, 16)], &pdf, 1e-5, 4_000_000);
        let (v, e) = c.total(0);
        assert!(
            v.is_finite() && (v - 1.0).abs() <= e && e <= 1e-3,
            "∫ = {v} ± {e} after {} evaluations",
            c.evaluations
        );
    }
}
