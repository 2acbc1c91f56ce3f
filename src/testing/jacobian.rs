//! Check 4: `pdf(sample(u)) · |det ∂sample/∂u| = 1` by finite differences, with a fixed
//! step ([`jacobian`]) or with the step and an error bound chosen per point
//! ([`jacobian_adaptive`], the default of `verify`).

use std::fmt;

use glam::{DVec3, Vec2};

use super::DomainPoint;
use super::pointwise::{WorstCase, grid, point_at};
use crate::sampling::{Domain, Warp};

/// The measure of the parallelogram spanned by two small displacements `a`, `b` of a
/// point `p` of the domain: area for planar points, solid angle for directions. For
/// directions the cross product is taken after projecting onto the coordinate plane
/// most perpendicular to `p` (and dividing by that cosine): small coordinates keep their
/// digits where the third one is ~1.
fn measure(domain: Domain, p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let (i, j) = projection(domain, p);
    let cross = (a[i] * b[j] - a[j] * b[i]).abs();
    match domain {
        Domain::Square | Domain::Disk | Domain::Triangle | Domain::Rectangle { .. } => cross,
        Domain::Sphere
        | Domain::Cap { .. }
        | Domain::LatLong { .. }
        | Domain::EqualAreaSquare { .. } => {
            let k = 3 - i - j;
            cross / (p[k].abs() / p.length())
        }
    }
}

/// The two coordinates [`measure`] takes its cross product in: x and y for planar
/// points; for a direction, the two other than its largest.
fn projection(domain: Domain, p: DVec3) -> (usize, usize) {
    match domain {
        Domain::Square | Domain::Disk | Domain::Triangle | Domain::Rectangle { .. } => (0, 1),
        Domain::Sphere
        | Domain::Cap { .. }
        | Domain::LatLong { .. }
        | Domain::EqualAreaSquare { .. } => {
            let ap = p.abs();
            let k = if ap.z >= ap.x && ap.z >= ap.y {
                2
            } else if ap.x >= ap.y {
                0
            } else {
                1
            };
            ((k + 1) % 3, (k + 2) % 3)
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
        let p = warp
            .sample(u.clamp(Vec2::ZERO, Vec2::ONE))
            .to_vec3()
            .as_dvec3();
        if domain == Domain::Triangle {
            DVec3::new(p.x, p.y, 0.0)
        } else {
            p
        }
    };
    let mut worst = WorstCase {
        max_error: 0.0,
        at: Vec2::ZERO,
        tolerance,
        checked: 0,
    };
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

/// The steps of [`jacobian_adaptive`]'s ladder: 2⁻⁶ down to 2⁻¹⁸, a factor 4 apart.
const LADDER: [f32; 7] = [
    1.0 / 64.0,
    1.0 / 256.0,
    1.0 / 1024.0,
    1.0 / 4096.0,
    1.0 / 16384.0,
    1.0 / 65536.0,
    1.0 / 262144.0,
];

/// The determinant of `∂sample/∂u` at `u` in the domain's measure, by finite differences
/// of step `h` with each of five stencils — central (`NaN` where `u ± h` leaves the
/// square) and the four one-sided combinations — each with a bound on the relative error
/// that the rounding of the samples causes. A piecewise map (the concentric disk's
/// diagonals) has seams where some stencils straddle a kink; those give estimates that do
/// not settle as `h` shrinks, and [`jacobian_adaptive`] does not choose them.
///
/// The rounding bound: each coordinate `c` of a sample is off by up to `δ = 4 ε |c|`
/// (ε = 2⁻²³: a few roundings of the warp's own f32 arithmetic), so a difference quotient
/// over a step `s` (h one-sided, 2h central) is off by `2δ/s` per coordinate, and the
/// determinant `|aᵢbⱼ − aⱼbᵢ|` of the projected derivatives by the sum of those errors
/// times the other factors, relative to the determinant itself. It is large exactly where
/// rounding is: small displacements of large coordinates (a tiny cap about an arbitrary
/// axis), or nearly parallel derivatives.
///
/// Each estimate also carries the largest relative difference between the density at
/// its stencil's ends and at `u` (see [`jacobian_adaptive`]: a stencil that straddles a
/// jump of the density measures a blend of both sides).
fn determinants<W: Warp>(warp: &W, u: Vec2, h: f32) -> [(f64, f64, f64); 5]
where
    W::Point: DomainPoint,
{
    let domain = warp.domain();
    let p = point_at(warp, u);
    let at = |du: Vec2| point_at(warp, u + du);
    let density = |du: Vec2| warp.pdf(warp.sample((u + du).clamp(Vec2::ZERO, Vec2::ONE))) as f64;
    let centre = density(Vec2::ZERO);
    let jump = |ends: &[Vec2]| {
        ends.iter()
            .map(|&du| (density(du) / centre - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let (x, y) = (Vec2::new(h, 0.0), Vec2::new(0.0, h));
    let h64 = h as f64;
    let delta = |q: DVec3| q.abs() * (4.0 * f32::EPSILON as f64);
    // (det, relative rounding bound) of the quotients a = (pa1 − pa0)/sa, b likewise.
    let estimate = |pa: (DVec3, DVec3), sa: f64, pb: (DVec3, DVec3), sb: f64| -> (f64, f64) {
        let (a, b) = ((pa.1 - pa.0) / sa, (pb.1 - pb.0) / sb);
        let (na, nb) = (
            (delta(pa.0) + delta(pa.1)) / sa.abs(),
            (delta(pb.0) + delta(pb.1)) / sb.abs(),
        );
        let det = measure(domain, p, a, b);
        let (i, j) = projection(domain, p);
        let cross = (a[i] * b[j] - a[j] * b[i]).abs();
        let err =
            (na[i] * b[j].abs() + a[i].abs() * nb[j] + na[j] * b[i].abs() + a[j].abs() * nb[i])
                / cross;
        (det, if err.is_finite() { err } else { f64::INFINITY })
    };
    let mut out = [(f64::NAN, f64::INFINITY, f64::INFINITY); 5];
    if u.x - h >= 0.0 && u.x + h <= 1.0 && u.y - h >= 0.0 && u.y + h <= 1.0 {
        let (det, err) = estimate((at(-x), at(x)), 2.0 * h64, (at(-y), at(y)), 2.0 * h64);
        out[0] = (det, err, jump(&[-x, x, -y, y]));
    }
    let inside = |v: f32| (0.0..=1.0).contains(&v);
    for (k, (s0, s1)) in [(1.0f32, 1.0f32), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
        .into_iter()
        .enumerate()
    {
        if inside(u.x + s0 * h) && inside(u.y + s1 * h) {
            let (det, err) = estimate(
                (p, at(x * s0)),
                s0 as f64 * h64,
                (p, at(y * s1)),
                s1 as f64 * h64,
            );
            out[k + 1] = (det, err, jump(&[x * s0, y * s1]));
        }
    }
    out
}

/// The result of [`jacobian_adaptive`]: the worst point, by its error relative to what
/// is allowed there, and the finite differences' own error estimates.
#[must_use = "a report that is not looked at checks nothing"]
#[derive(Clone, Debug)]
pub struct JacobianReport {
    /// `|pdf · |det J| − 1|` at the worst point.
    pub max_error: f64,
    /// The `u` of the worst point.
    pub at: Vec2,
    /// What was allowed there: the base tolerance plus twice the bound on the finite
    /// difference's error at that point.
    pub allowed: f64,
    /// The largest bound on the finite differences' error over the grid (relative): an
    /// error of the warp below this may pass somewhere.
    pub noise: f64,
    /// The base tolerance.
    pub tolerance: f64,
    /// Points checked.
    pub checked: usize,
}

impl JacobianReport {
    /// At least one point checked, and at every point the error within what is allowed.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.checked > 0 && self.max_error.is_finite() && self.max_error <= self.allowed
    }
}

impl fmt::Display for JacobianReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "max |pdf·|det J| − 1| {:.3e} at u = {} (allowed there {:.2e}: {:.0e} + 2 × the finite difference's error bound; the largest bound {:.2e}; {} points)",
            self.max_error, self.at, self.allowed, self.tolerance, self.noise, self.checked
        )
    }
}

/// Check 4 with the step chosen per point: `|pdf(sample(u)) · |det ∂sample/∂u| − 1|` on an
/// `n × n` grid of cell centres, each determinant by finite differences on a ladder of
/// steps `h = 2⁻⁶ … 2⁻¹⁸`.
///
/// # Why a ladder
///
/// A finite difference errs by truncation, growing like `h` (one-sided) or `h²`
/// (central), and by the f32 rounding of the two samples, growing like `δ/(h |∂p/∂u|)`:
/// an f32 direction rounds by δ ≈ 6e-8 in each component, so for a cap of radius θ about
/// an arbitrary axis, where `|∂p/∂u| ~ θ`, the rounding term at a fixed `h = 2⁻¹⁴` is
/// `10⁻³/θ` — 10 % for θ = 0.01, more than the bugs the check is for. No single step
/// serves every warp. Going down the ladder (a factor 4 per step), each estimate gets a
/// bound on its error: `e = |D(h) − D(h/4)| / D(h)` (the truncation error, while the finer
/// step's is smaller) plus the rounding bounds of both (computed from the samples'
/// coordinates, see `determinants`: an estimate of the noise from the data alone would
/// be fooled by two noisy values that agree by chance). Of the estimates (five stencils:
/// central and one-sided, so that a seam of a piecewise map is stepped around), the one
/// with the smallest max(error, bound) judges the point, and its bound is added to the
/// base `tolerance` there: the check adapts to
/// the warp's own conditioning, and the report says (`noise`) how small an error it could
/// see. A correct warp passes whatever its size; a pdf off by a constant fails wherever
/// its error exceeds the noise — everywhere, for every warp of the crate.
///
/// A pdf of 0 at a cell centre (where a correct warp's density is `1/|det J| > 0`) is an
/// error of 1.
pub fn jacobian_adaptive<W: Warp>(warp: &W, n: usize, tolerance: f64) -> JacobianReport
where
    W::Point: DomainPoint,
{
    let mut report = JacobianReport {
        max_error: 0.0,
        at: Vec2::ZERO,
        allowed: tolerance,
        noise: 0.0,
        tolerance,
        checked: 0,
    };
    let mut worst_ratio = -1.0f64;
    for u in grid(n) {
        let pdf = warp.pdf(warp.sample(u)) as f64;
        let ladder: Vec<[(f64, f64, f64); 5]> =
            LADDER.iter().map(|&h| determinants(warp, u, h)).collect();
        // Each stencil and step gives an estimate and a bound on its error: its change to
        // the next finer step (its truncation error, while the finer one's is smaller)
        // plus both rounding bounds (which no coincidence can shrink). The point is judged
        // by the estimate with the smallest max(error, bound): an estimate across a seam
        // is far off and never wins; a noisy one has a large bound and wins only if no
        // settled estimate exists — then its bound is what the check can resolve there.
        //
        // A stencil whose ends see a density more than `tolerance` away from the centre's
        // may straddle a jump of the density (the edge of an environment map's pixel,
        // which a bright sun can make narrower in u than the finest step): its estimate
        // blends both sides and can settle on the wrong value with a small bound. Such
        // estimates are used only where no other exists (a density that changes faster
        // than that over every step: then the bound, as before, says what is resolved).
        let (mut det, mut e, mut score) = (f64::NAN, 0.0, f64::INFINITY);
        for smooth_only in [true, false] {
            for s in 0..5 {
                for k in 0..ladder.len() - 1 {
                    let ((a, ra, ja), (b, rb, jb)) = (ladder[k][s], ladder[k + 1][s]);
                    if smooth_only && !(ja.max(jb) <= tolerance) {
                        continue;
                    }
                    let bound = ((b - a) / a).abs() + ra + rb;
                    let err = (pdf * a - 1.0).abs();
                    if bound.is_finite() && err.is_finite() && err.max(bound) < score {
                        (det, e, score) = (a, bound, err.max(bound));
                    }
                }
            }
            if score.is_finite() {
                break;
            }
        }
        let err = if pdf > 0.0 && det.is_finite() {
            (pdf * det - 1.0).abs()
        } else {
            1.0
        };
        // Twice the bound: it takes the truncation error of a step from its change to the
        // next, which misses it by up to its own size where the error changes sign between
        // the two (found by the spherical-rectangle property near a corner: 4.1e-3
        // against a bound of 2.7e-3).
        let allowed = tolerance + 2.0 * e;
        report.checked += 1;
        report.noise = report.noise.max(e);
        let ratio = err / allowed;
        if !(ratio <= worst_ratio) {
            worst_ratio = ratio;
            (report.max_error, report.at, report.allowed) = (err, u, allowed);
        }
    }
    report
}
