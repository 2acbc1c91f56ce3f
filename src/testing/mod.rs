//! The public verification harness: the five checks of "verified" for any [`Warp`],
//! yours included.
//!
//! 1. [`normalisation`] — ∫ pdf over the domain = 1, by deterministic quadrature;
//! 2. [`chi_square`] — goodness of fit of 10⁶ samples against the pdf integrated per cell;
//! 3. [`round_trip`] — `invert(sample(u)) == u`;
//! 4. [`jacobian`] — `pdf(sample(u)) · |det ∂sample/∂u| == 1` by finite differences;
//! 5. [`finiteness`] — no NaN, no point outside the domain, for `u` on a grid that
//!    includes 0, 1 and 1 − 2⁻²⁴.
//!
//! Each returns a report holding the numbers, with a `passed` method; print the report
//! when it fails. Binning and integration use charts of the warp's [`Domain`]: `(r², φ)`
//! on the disk and `(1 − cos θ, φ)` about the axis on a cap, where equal cells have equal
//! measure; beyond a [`Domain::Cap`], rows spaced geometrically in `1 − cos θ` (split at
//! the equator), which resolve a heavy tail where it falls fast. Expected counts are
//! integrated by the midpoint rule, refined next to the edges of the support and in cells
//! whose counts disagree (the samples choose where to look harder, never the value).
//! Densities with features thinner than a sub-cell need a larger
//! [`ChiSquareConfig::sub`].
//!
//! ```
//! use glam::{Vec2, Vec3};
//! use pathmath::sampling::{Domain, Warp};
//! use pathmath::testing;
//!
//! /// A user's warp: uniform directions on the hemisphere by z = u₀ (correct) ...
//! struct MyHemisphere;
//! impl Warp for MyHemisphere {
//!     type Point = Vec3;
//!     fn sample(&self, u: Vec2) -> Vec3 { pathmath::sampling::uniform_hemisphere(u) }
//!     // ... with a density that forgot the 1/(2π):
//!     fn pdf(&self, w: Vec3) -> f32 { if w.z >= 0.0 { 1.0 } else { 0.0 } }
//!     fn invert(&self, w: Vec3) -> Option<Vec2> { Some(pathmath::sampling::invert_uniform_hemisphere(w)) }
//!     fn domain(&self) -> Domain { Domain::Cap { axis: Vec3::Z, one_minus_cos: 1.0 } }
//! }
//! let norm = testing::normalisation(&MyHemisphere, 128);
//! assert!(!norm.passed(), "the harness catches the missing 1/(2π): ∫ pdf = {}", norm.integral);
//! assert!((norm.integral - std::f64::consts::TAU).abs() < 1e-3);
//! ```

use std::fmt;

use glam::{DVec3, Vec2, Vec3};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use statrs::distribution::{ChiSquared, ContinuousCDF};

use crate::frame::Frame;
use crate::sampling::{Domain, Warp};

/// Deliberately wrong warps, for showing what the checks catch (the book, the
/// `sampling` example and the tests use them).
pub mod wrong {
    use glam::{Vec2, Vec3};

    use crate::sampling::{Domain, UniformHemisphere, Warp, cosine_hemisphere, invert_cosine_hemisphere};

    /// Cosine-weighted samples scored with the uniform hemisphere's pdf: it still
    /// integrates to 1, so only the chi-square and Jacobian checks can see it.
    #[derive(Clone, Copy, Debug, Default)]
    pub struct CosineWithUniformPdf;

    impl Warp for CosineWithUniformPdf {
        type Point = Vec3;
        fn sample(&self, u: Vec2) -> Vec3 {
            cosine_hemisphere(u)
        }
        fn pdf(&self, w: Vec3) -> f32 {
            UniformHemisphere.pdf(w)
        }
        fn invert(&self, w: Vec3) -> Option<Vec2> {
            Some(invert_cosine_hemisphere(w))
        }
        fn domain(&self) -> Domain {
            Domain::Cap { axis: Vec3::Z, one_minus_cos: 1.0 }
        }
    }
}

/// A point type a [`Warp`] may produce: `Vec2` (planar domains) or `Vec3` (directions,
/// barycentrics). The harness works on `Vec3`.
pub trait DomainPoint: Copy {
    /// As a `Vec3` (`z = 0` for planar points).
    fn to_vec3(self) -> Vec3;
    /// From a `Vec3` (dropping z for planar points).
    fn from_vec3(v: Vec3) -> Self;
}

impl DomainPoint for Vec2 {
    fn to_vec3(self) -> Vec3 {
        self.extend(0.0)
    }
    fn from_vec3(v: Vec3) -> Self {
        v.truncate()
    }
}

impl DomainPoint for Vec3 {
    fn to_vec3(self) -> Vec3 {
        self
    }
    fn from_vec3(v: Vec3) -> Self {
        v
    }
}

/// One chart `s ∈ [0, 1]² → domain` with its measure density `|J(s)|`.
#[derive(Clone, Copy, Debug)]
enum Chart {
    Square,
    /// `(r², φ/2π)`, measure π per unit chart area.
    Disk,
    /// `(b0, b1 / (1 − b0))`, measure `1 − s₀`.
    Triangle,
    /// Directions with `1 − cos θ ∈ [lo, hi]` about `frame.n`, `(… , φ/2π)`; measure
    /// `2π (hi − lo)`.
    Band { frame: Frame, lo: f64, hi: f64 },
    /// The same with `1 − cos θ = lo (hi/lo)^s₀` (`lo > 0`): rows spaced geometrically,
    /// fine near the cap and coarse far from it, so that a heavy tail (GGX) is resolved
    /// where it falls fast; measure `2π (1 − cos θ) ln(hi/lo)`.
    LogBand { frame: Frame, lo: f64, hi: f64 },
}

impl Chart {
    fn point(&self, s: (f64, f64)) -> (Vec3, f64) {
        use std::f64::consts::{PI, TAU};
        match *self {
            Chart::Square => (Vec3::new(s.0 as f32, s.1 as f32, 0.0), 1.0),
            Chart::Disk => {
                let r = s.0.sqrt();
                let (sp, cp) = (TAU * s.1).sin_cos();
                (Vec3::new((r * cp) as f32, (r * sp) as f32, 0.0), PI)
            }
            Chart::Triangle => {
                let b0 = s.0;
                let b1 = s.1 * (1.0 - s.0);
                (Vec3::new(b0 as f32, b1 as f32, (1.0 - b0 - b1) as f32), 1.0 - s.0)
            }
            Chart::Band { frame, lo, hi } => {
                let omc = lo + s.0 * (hi - lo);
                let sin = (omc * (2.0 - omc)).max(0.0).sqrt();
                let (sp, cp) = (TAU * s.1).sin_cos();
                let local = DVec3::new(sin * cp, sin * sp, 1.0 - omc);
                let w = frame.t.as_dvec3() * local.x + frame.b.as_dvec3() * local.y + frame.n.as_dvec3() * local.z;
                (w.as_vec3(), TAU * (hi - lo))
            }
            Chart::LogBand { frame, lo, hi } => {
                let ratio = (hi / lo).ln();
                let omc = lo * (s.0 * ratio).exp();
                let (w, _) = Chart::Band { frame, lo: 0.0, hi: 2.0 }.point((omc / 2.0, s.1));
                (w, TAU * omc * ratio)
            }
        }
    }

    /// Chart coordinates of `p`, or `None` when `p` belongs to another chart of the
    /// domain. `p` must have passed [`in_domain`]; clamping only moves the few ulps of
    /// rounding slack that it allows into the boundary cells.
    fn coords(&self, p: Vec3) -> Option<(f64, f64)> {
        match *self {
            Chart::Square => Some(((p.x as f64).clamp(0.0, 1.0), (p.y as f64).clamp(0.0, 1.0))),
            Chart::Disk => {
                let (x, y) = (p.x as f64, p.y as f64);
                Some(((x * x + y * y).min(1.0), azimuth(y, x)))
            }
            Chart::Triangle => {
                let (b0, b1) = ((p.x as f64).clamp(0.0, 1.0), (p.y as f64).max(0.0));
                let s1 = if b0 < 1.0 { (b1 / (1.0 - b0)).min(1.0) } else { 0.0 };
                Some((b0, s1))
            }
            Chart::Band { frame, lo, hi } => {
                let (omc, phi) = band_coords(frame, p)?;
                // The first band takes everything below its top, the last everything above
                // its bottom: rounding cannot lose a point between bands.
                let first = lo == 0.0;
                let last = hi == 2.0;
                if (omc < lo && !first) || (omc > hi && !last) {
                    return None;
                }
                Some((((omc - lo) / (hi - lo)).clamp(0.0, 1.0), phi))
            }
            Chart::LogBand { frame, lo, hi } => {
                // Charts are tried in order, so everything below `lo` went to the cap;
                // above `hi`, the next band takes it unless this band is the last.
                let (omc, phi) = band_coords(frame, p)?;
                if omc < lo || (omc > hi && hi < 2.0) {
                    return None;
                }
                Some((((omc / lo).ln() / (hi / lo).ln()).clamp(0.0, 1.0), phi))
            }
        }
    }
}

/// `(1 − cos θ, φ/2π)` of a direction about `frame.n`, normalised in f64, with `1 − cos θ`
/// from `sin² θ` where `cos θ > 0` (no cancellation near the axis, where caps can be tiny).
fn band_coords(frame: Frame, p: Vec3) -> Option<(f64, f64)> {
    let w = p.as_dvec3();
    let len = w.length();
    if !(len.is_finite() && len > 0.0) {
        return None;
    }
    let l = DVec3::new(w.dot(frame.t.as_dvec3()), w.dot(frame.b.as_dvec3()), w.dot(frame.n.as_dvec3())) / len;
    let sin2 = l.x * l.x + l.y * l.y;
    let omc = if l.z > 0.0 { sin2 / (1.0 + l.z) } else { 1.0 - l.z };
    Some((omc, azimuth(l.y, l.x)))
}

/// `atan2(y, x) / 2π` mapped to [0, 1].
fn azimuth(y: f64, x: f64) -> f64 {
    let t = y.atan2(x) / std::f64::consts::TAU;
    if t < 0.0 { (t + 1.0).min(1.0) } else { t }
}

/// The charts covering a domain; the first is where the density is expected to live and
/// gets the finer grid.
fn charts(domain: Domain) -> Vec<Chart> {
    match domain {
        Domain::Square => vec![Chart::Square],
        Domain::Disk => vec![Chart::Disk],
        Domain::Triangle => vec![Chart::Triangle],
        Domain::Sphere => vec![Chart::Band { frame: Frame::from_normal(Vec3::Z), lo: 0.0, hi: 2.0 }],
        Domain::Cap { axis, one_minus_cos } => {
            let frame = Frame::from_normal(axis);
            let c = (one_minus_cos as f64).clamp(0.0, 2.0);
            let mut v = vec![Chart::Band { frame, lo: 0.0, hi: c }];
            // Beyond the cap, geometric rows; split at the equator (1 − cos θ = 1), where
            // every hemisphere-supported density ends, so that no cell straddles it.
            if c < 1.0 {
                v.push(Chart::LogBand { frame, lo: c, hi: 1.0 });
                v.push(Chart::Band { frame, lo: 1.0, hi: 2.0 });
            } else if c < 2.0 {
                v.push(Chart::LogBand { frame, lo: c, hi: 2.0 });
            }
            v
        }
    }
}

fn pdf_at<W: Warp>(warp: &W, p: Vec3) -> f64
where
    W::Point: DomainPoint,
{
    warp.pdf(W::Point::from_vec3(p)) as f64
}

/// Chi-square cells whose count is more than 3σ off (or that have samples but expect
/// fewer than 5) are re-integrated with this many times more sub-cells per axis.
const REFINE_SPARSE: usize = 16;

/// At most this many chi-square cells are re-integrated, and this many a second time
/// (each of those costs (256 · sub)² pdf evaluations).
const REFINE_BUDGET: usize = 512;
const REFINE_BUDGET_FINE: usize = 8;

/// Sub-cells on an edge of the support are re-integrated on a grid this much finer.
const EDGE_REFINE: usize = 16;
/// A sub-cell is on an edge when a sub-cell within this many of its (longer) sides, in
/// either axis and diagonally, differs from it in being zero. Two, not one: the tip of a
/// wedge (a triangle's vertex) can pass between the midpoints next to it and first
/// cover a midpoint two cells on.
const EDGE_REACH: usize = 2;

/// Midpoint-rule integral of `pdf · |J|` over chart cells `[i/n, (i+1)/n] × [j/n, (j+1)/n]`
/// with an `sub × sub` grid per cell: one value per cell, row-major.
///
/// Where the pdf jumps from 0 to non-zero — the edge of a triangle, a cone, the
/// hemisphere — the midpoint rule is only first-order accurate, with an error of up to
/// half a sub-cell's mass per cut sub-cell. Sub-cells whose midpoint value is 0 while a
/// nearby one's is not (or the reverse) are therefore re-integrated on an
/// `EDGE_REFINE²` grid, which divides that error by `EDGE_REFINE`.
fn cell_integrals<W: Warp>(warp: &W, chart: &Chart, n: (usize, usize), sub: usize) -> Vec<f64>
where
    W::Point: DomainPoint,
{
    rect_integrals(warp, chart, (0.0, 0.0), (1.0, 1.0), n, sub)
}

/// [`cell_integrals`] over the chart rectangle `[lo, hi]` split into `n` cells.
fn rect_integrals<W: Warp>(warp: &W, chart: &Chart, lo: (f64, f64), hi: (f64, f64), n: (usize, usize), sub: usize) -> Vec<f64>
where
    W::Point: DomainPoint,
{
    let (m0, m1) = (n.0 * sub, n.1 * sub);
    let (h0, h1) = ((hi.0 - lo.0) / m0 as f64, (hi.1 - lo.1) / m1 as f64);
    let value = |s: (f64, f64)| -> f64 {
        let (p, jac) = chart.point((lo.0 + s.0, lo.1 + s.1));
        pdf_at(warp, p) * jac
    };
    let mut grid = vec![0.0f64; m0 * m1];
    let mut pos = vec![Vec3::ZERO; m0 * m1];
    for i in 0..m0 {
        for j in 0..m1 {
            let (p, jac) = chart.point((lo.0 + (i as f64 + 0.5) * h0, lo.1 + (j as f64 + 0.5) * h1));
            grid[i * m1 + j] = pdf_at(warp, p) * jac;
            pos[i * m1 + j] = p;
        }
    }
    // Summed-area table of the non-zero indicator: the number of non-zero sub-cells in
    // any window in O(1).
    let mut sat = vec![0u32; (m0 + 1) * (m1 + 1)];
    for i in 0..m0 {
        for j in 0..m1 {
            sat[(i + 1) * (m1 + 1) + j + 1] = (grid[i * m1 + j] > 0.0) as u32 + sat[i * (m1 + 1) + j + 1] + sat[(i + 1) * (m1 + 1) + j] - sat[i * (m1 + 1) + j];
        }
    }
    let count = |i0: usize, i1: usize, j0: usize, j1: usize| -> u32 {
        sat[i1 * (m1 + 1) + j1] + sat[i0 * (m1 + 1) + j0] - sat[i0 * (m1 + 1) + j1] - sat[i1 * (m1 + 1) + j0]
    };
    let mut out = vec![0.0; n.0 * n.1];
    for i in 0..m0 {
        for j in 0..m1 {
            let v = grid[i * m1 + j];
            // The sub-cell's extent along each chart axis (in the domain's own length):
            // cells can be long and thin (rows of 1 − cos θ near a cap's rim), so the
            // window reaches EDGE_REACH times the longer side in both directions.
            let len = |a: usize, b: usize| -> f32 { (pos[a] - pos[b]).length().max(1e-30) };
            let l0 = if i + 1 < m0 { len((i + 1) * m1 + j, i * m1 + j) } else if i > 0 { len(i * m1 + j, (i - 1) * m1 + j) } else { 1.0 };
            let l1 = if j + 1 < m1 { len(i * m1 + j + 1, i * m1 + j) } else if j > 0 { len(i * m1 + j, i * m1 + j - 1) } else { 1.0 };
            let longest = l0.max(l1);
            let r0 = (EDGE_REACH as f32 * (longest / l0).ceil()).min(m0 as f32) as usize;
            let r1 = (EDGE_REACH as f32 * (longest / l1).ceil()).min(m1 as f32) as usize;
            let (i0, i1, j0, j1) = (i.saturating_sub(r0), (i + r0 + 1).min(m0), j.saturating_sub(r1), (j + r1 + 1).min(m1));
            let nonzero = count(i0, i1, j0, j1);
            let on_edge = if v > 0.0 { (nonzero as usize) < (i1 - i0) * (j1 - j0) } else { nonzero > 0 };
            let integral = if on_edge {
                let r = EDGE_REFINE as f64;
                let mut sum = 0.0;
                for a in 0..EDGE_REFINE {
                    for b in 0..EDGE_REFINE {
                        sum += value(((i as f64 + (a as f64 + 0.5) / r) * h0, (j as f64 + (b as f64 + 0.5) / r) * h1));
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

/// The result of [`normalisation`].
#[derive(Clone, Debug)]
pub struct NormalisationReport {
    /// ∫ pdf over the whole domain, by the midpoint rule on a `2n × 2n` grid per chart.
    pub integral: f64,
    /// The same on an `n × n` grid: their difference estimates the quadrature error.
    pub coarse: f64,
}

impl NormalisationReport {
    /// `|∫ pdf − 1| ≤ 2 |I₂ₙ − Iₙ| + 10⁻⁵`. The midpoint rule's error on the fine grid is
    /// ≈ |I₂ₙ − Iₙ| / 3 for a smooth pdf and ≤ |I₂ₙ − Iₙ| where the pdf has an edge inside
    /// cells (first order); 2× covers both. 10⁻⁵ covers the f32 rounding of the pdf values
    /// (≤ 10⁻⁶ relative each, accumulated in f64).
    pub fn passed(&self) -> bool {
        self.integral.is_finite() && (self.integral - 1.0).abs() <= 2.0 * (self.integral - self.coarse).abs() + 1e-5
    }
}

/// Check 1: integrates the pdf over its domain (both regions of a [`Domain::Cap`]) by the
/// midpoint rule at resolutions `n` and `2n` per axis of each chart.
pub fn normalisation<W: Warp>(warp: &W, n: usize) -> NormalisationReport
where
    W::Point: DomainPoint,
{
    let integrate = |m: usize| -> f64 {
        charts(warp.domain()).iter().map(|c| cell_integrals(warp, c, (m, m), 1).iter().sum::<f64>()).sum()
    };
    NormalisationReport { integral: integrate(2 * n), coarse: integrate(n) }
}

/// Settings of [`chi_square`].
#[derive(Clone, Copy, Debug)]
pub struct ChiSquareConfig {
    /// Number of samples (10⁶ by default).
    pub samples: usize,
    /// Cells per axis of the main chart (a second, coarser chart covers the rest of a
    /// [`Domain::Cap`] with a quarter of the rows).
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
        ChiSquareConfig { samples: 1_000_000, resolution: 48, sub: 6, seed: 1, alpha: 0.01, tests: 1 }
    }
}

/// The result of [`chi_square`].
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
}

impl ChiSquareReport {
    /// No impossible sample and `p ≥ α` corrected.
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
    let dims: Vec<(usize, usize)> = charts.iter().enumerate().map(|(k, _)| if k == 0 { (res, res) } else { ((res / 4).max(2), res) }).collect();
    let mut expected = Vec::new();
    let mut offsets = Vec::new();
    for (c, &d) in charts.iter().zip(&dims) {
        offsets.push(expected.len());
        expected.extend(cell_integrals(warp, c, d, config.sub.max(1)).into_iter().map(|m| m * config.samples as f64));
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
        let cell = charts.iter().zip(&dims).zip(&offsets).find_map(|((c, &(n0, n1)), &off)| {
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
    let (mut budget, mut budget_fine) = (REFINE_BUDGET, REFINE_BUDGET_FINE);
    for ((c, &(n0, n1)), &off) in charts.iter().zip(&dims).zip(&offsets) {
        for i in 0..n0 {
            for j in 0..n1 {
                let k = off + i * n1 + j;
                let off = (observed[k] - expected[k]).abs() > 3.0 * expected[k].max(1.0).sqrt();
                if (off || (observed[k] > 0.0 && expected[k] < 5.0)) && budget > 0 {
                    budget -= 1;
                    let lo = (i as f64 / n0 as f64, j as f64 / n1 as f64);
                    let hi = ((i + 1) as f64 / n0 as f64, (j + 1) as f64 / n1 as f64);
                    expected[k] = rect_integrals(warp, c, lo, hi, (1, 1), config.sub.max(1) * REFINE_SPARSE)[0] * config.samples as f64;
                    if observed[k] > 0.0 && expected[k] == 0.0 && budget_fine > 0 {
                        budget_fine -= 1;
                        // Still nothing where samples landed: a needle's tip. Once more,
                        // REFINE_SPARSE times finer again.
                        expected[k] = rect_integrals(warp, c, lo, hi, (1, 1), config.sub.max(1) * REFINE_SPARSE * REFINE_SPARSE)[0] * config.samples as f64;
                    }
                }
            }
        }
    }
    // A sample where the warp's own density is 0, in a cell where the density integrates
    // to 0, cannot come from that density. (At the boundary of the support — the rim of a
    // cosine lobe, hit when u₀ rounds to an edge — the density is 0 at the point but not
    // over its cell: that sample is legitimate.)
    impossible += (0..expected.len()).filter(|&k| expected[k] <= 0.0).map(|k| zero_density_hits[k]).sum::<usize>();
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
    }
}

/// The Šidák-corrected level `1 − (1 − α)^(1/tests)`.
fn sidak(config: &ChiSquareConfig) -> f64 {
    1.0 - (1.0 - config.alpha).powf(1.0 / config.tests.max(1) as f64)
}

/// Pearson's statistic over cells pooled until each expects ≥ 5 (smallest `key` first),
/// its degrees of freedom and p-value. The pooling order must not depend on the
/// observations: `key` is the expected count before any sample-guided refinement
/// (sorting by refined values would pool exactly the cells that were refined because
/// they held samples, and inflate the statistic).
fn pooled_statistic(expected: &[f64], observed: &[f64], key: &[f64]) -> (f64, usize, f64) {
    let mut order: Vec<usize> = (0..expected.len()).collect();
    order.sort_by(|&a, &b| key[a].total_cmp(&key[b]));
    let (mut stat, mut cells) = (0.0f64, 0usize);
    let (mut pool_e, mut pool_o) = (0.0f64, 0.0f64);
    for &k in &order {
        let (e, o) = (expected[k], observed[k]);
        // Cells whose integrated expectation is 0 (or underflowed: a lobe's far tail on a
        // coarse sub-grid) join the pool like any small cell; a sample in a region of zero
        // density is counted as impossible by the caller.
        if e < 5.0 {
            pool_e += e;
            pool_o += o;
            if pool_e >= 5.0 {
                stat += (pool_o - pool_e).powi(2) / pool_e;
                cells += 1;
                pool_e = 0.0;
                pool_o = 0.0;
            }
        } else {
            stat += (o - e).powi(2) / e;
            cells += 1;
        }
    }
    if pool_e > 0.0 {
        stat += (pool_o - pool_e).powi(2) / pool_e;
        cells += 1;
    } else if pool_o > 0.0 {
        // Samples where nothing was expected at all.
        stat = f64::INFINITY;
    }
    let dof = cells.saturating_sub(1).max(1);
    let p_value = if stat.is_finite() { ChiSquared::new(dof as f64).map(|d| d.sf(stat)).unwrap_or(0.0) } else { 0.0 };
    (stat, dof, p_value)
}

/// Check 2 for a discrete distribution (light selection, an [`crate::sampling::AliasTable`]):
/// `config.samples` draws of `sample(u)` for uniform `u ∈ (0, 1)`, counted per index and
/// compared with `pmf` by the same pooled chi-square test. An index outside `pmf`, or one
/// whose pmf is 0, is impossible. `observed` and `expected` hold the counts per index.
pub fn chi_square_discrete(mut sample: impl FnMut(f32) -> usize, pmf: &[f64], config: &ChiSquareConfig) -> ChiSquareReport {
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
    ChiSquareReport { statistic, dof, p_value, alpha_corrected: sidak(config), impossible, observed, expected, resolution: pmf.len() }
}

/// A uniform f32 in (0, 1). A float generator returns exactly 0 with probability 2⁻²⁴,
/// but in the continuum `u₀ = 0` has measure zero, and warps legitimately put it where
/// the density vanishes (a lobe's rim, where its cell integrates to ~0): drawing it would
/// report an impossible sample that a correct warp produces. 0 is replaced by 2⁻²⁴,
/// which changes each coordinate's distribution by less than 2⁻²⁴.
fn open_unit(rng: &mut Pcg64) -> f32 {
    let v = rng.random::<f32>();
    if v == 0.0 { f32::EPSILON / 2.0 } else { v }
}

/// The result of [`round_trip`] and [`jacobian`]: the worst deviation and where.
#[derive(Clone, Debug)]
pub struct WorstCase {
    /// The largest deviation found (`max |invert(sample(u)) − u|`, or `max |pdf·|J| − 1|`).
    pub max_error: f64,
    /// The `u` where it occurred.
    pub at: Vec2,
    /// The tolerance it is compared with.
    pub tolerance: f64,
    /// Points checked.
    pub checked: usize,
}

impl WorstCase {
    /// At least one point checked and `max_error ≤ tolerance` (and finite).
    pub fn passed(&self) -> bool {
        self.checked > 0 && self.max_error.is_finite() && self.max_error <= self.tolerance
    }
}

impl fmt::Display for WorstCase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "max error {:.3e} at u = {} (tolerance {:.1e}, {} points)", self.max_error, self.at, self.tolerance, self.checked)
    }
}

/// Cell centres of an `n × n` grid on the unit square: interior points, away from the
/// seams where warps are not injective (`φ = 0 ≡ 2π`, the disk's centre).
fn grid(n: usize) -> impl Iterator<Item = Vec2> {
    (0..n).flat_map(move |i| (0..n).map(move |j| Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32)))
}

/// Check 3: `max |invert(sample(u)) − u|` (component-wise) over an `n × n` grid of cell
/// centres. A warp whose `invert` returns `None` fails with an infinite error.
pub fn round_trip<W: Warp>(warp: &W, n: usize, tolerance: f64) -> WorstCase {
    let mut worst = WorstCase { max_error: 0.0, at: Vec2::ZERO, tolerance, checked: 0 };
    for u in grid(n) {
        let err = match warp.invert(warp.sample(u)) {
            Some(v) => (v - u).abs().max_element() as f64,
            None => f64::INFINITY,
        };
        worst.checked += 1;
        if !(err <= worst.max_error) {
            worst.max_error = err;
            worst.at = u;
        }
    }
    worst
}

/// The measure of the parallelogram spanned by two small displacements `a`, `b` of a
/// point `p` of the domain: area for planar points, solid angle for directions. For
/// directions the cross product is taken after projecting onto the coordinate plane
/// most perpendicular to `p` (and dividing by that cosine): small coordinates keep their
/// digits where the third one is ~1.
fn measure(domain: Domain, p: DVec3, a: DVec3, b: DVec3) -> f64 {
    match domain {
        Domain::Square | Domain::Disk | Domain::Triangle => (a.x * b.y - a.y * b.x).abs(),
        Domain::Sphere | Domain::Cap { .. } => {
            let ap = p.abs();
            let (k, c) = if ap.z >= ap.x && ap.z >= ap.y { (2, ap.z) } else if ap.x >= ap.y { (0, ap.x) } else { (1, ap.y) };
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            (a[i] * b[j] - a[j] * b[i]).abs() / (c / p.length())
        }
    }
}

/// Check 4: `|pdf(sample(u)) · |det ∂sample/∂u| − 1|` over an `n × n` grid, the
/// determinant in the domain's measure by one-sided finite differences of step `h`.
/// All four forward/backward combinations are tried and the best kept, so a stencil that
/// straddles a seam of a piecewise map (the concentric disk's diagonals) still finds a
/// smooth side. The grid holds cell centres only, where a correct warp's density is
/// `1/|det J| > 0`; a pdf of 0 there is an error of 1.
pub fn jacobian<W: Warp>(warp: &W, n: usize, h: f32, tolerance: f64) -> WorstCase
where
    W::Point: DomainPoint,
{
    let domain = warp.domain();
    let at = |u: Vec2| -> DVec3 {
        let p = warp.sample(u.clamp(Vec2::ZERO, Vec2::ONE)).to_vec3().as_dvec3();
        if domain == Domain::Triangle { DVec3::new(p.x, p.y, 0.0) } else { p }
    };
    let mut worst = WorstCase { max_error: 0.0, at: Vec2::ZERO, tolerance, checked: 0 };
    for u in grid(n) {
        let pdf = warp.pdf(warp.sample(u)) as f64;
        let p = at(u);
        let mut best = f64::INFINITY;
        for s0 in [h, -h] {
            for s1 in [h, -h] {
                let d0 = (at(u + Vec2::new(s0, 0.0)) - p) / s0 as f64;
                let d1 = (at(u + Vec2::new(0.0, s1)) - p) / s1 as f64;
                let det = measure(domain, p, d0, d1);
                best = best.min((pdf * det - 1.0).abs());
            }
        }
        worst.checked += 1;
        if !(best <= worst.max_error) {
            worst.max_error = best;
            worst.at = u;
        }
    }
    worst
}

/// The result of [`finiteness`].
#[derive(Clone, Debug)]
pub struct FinitenessReport {
    /// Points checked.
    pub checked: usize,
    /// `u` values whose sample was non-finite, outside the domain, or whose pdf was
    /// negative or non-finite (at most 16 are kept).
    pub failures: Vec<(Vec2, String)>,
    /// Total number of failures.
    pub count: usize,
}

impl FinitenessReport {
    /// No failure.
    pub fn passed(&self) -> bool {
        self.count == 0
    }
}

/// Check 5: every `u` on an `n × n` grid of the closed square, plus the edge values 0, 1,
/// 1 − 2⁻²⁴ and 2⁻²⁴ in every combination, gives a finite sample inside the domain with a
/// finite, non-negative pdf.
pub fn finiteness<W: Warp>(warp: &W, n: usize) -> FinitenessReport
where
    W::Point: DomainPoint,
{
    let domain = warp.domain();
    let edges = [0.0f32, 1.0, 1.0 - f32::EPSILON / 2.0, f32::EPSILON / 2.0, 0.5];
    let mut us: Vec<Vec2> = (0..=n).flat_map(|i| (0..=n).map(move |j| Vec2::new(i as f32 / n as f32, j as f32 / n as f32))).collect();
    for &a in &edges {
        for &b in &edges {
            us.push(Vec2::new(a, b));
        }
    }
    let mut report = FinitenessReport { checked: 0, failures: Vec::new(), count: 0 };
    for u in us {
        report.checked += 1;
        let p = warp.sample(u);
        let v = p.to_vec3();
        let pdf = warp.pdf(p);
        let problem = if !v.is_finite() {
            Some(format!("sample {v} is not finite"))
        } else if !in_domain(domain, v) {
            Some(format!("sample {v} is outside {domain:?}"))
        } else if !(pdf.is_finite() && pdf >= 0.0) {
            Some(format!("pdf {pdf} at {v}"))
        } else {
            None
        };
        if let Some(why) = problem {
            report.count += 1;
            if report.failures.len() < 16 {
                report.failures.push((u, why));
            }
        }
    }
    report
}

/// Membership with a few ulps of slack for rounding.
fn in_domain(domain: Domain, p: Vec3) -> bool {
    const SLACK: f32 = 8.0 * f32::EPSILON;
    match domain {
        Domain::Square => (-SLACK..=1.0 + SLACK).contains(&p.x) && (-SLACK..=1.0 + SLACK).contains(&p.y),
        Domain::Disk => p.truncate().length_squared() <= 1.0 + SLACK,
        Domain::Triangle => p.min_element() >= -SLACK && (p.x + p.y + p.z - 1.0).abs() <= SLACK,
        Domain::Sphere | Domain::Cap { .. } => (p.length_squared() - 1.0).abs() <= SLACK,
    }
}
