//! Checks 3, 5 and 6, point by point: the inverse round trip, finiteness on the closed
//! square, and positivity of the sample's own density. (Check 4, the Jacobian, is in
//! `jacobian.rs`.)

use std::fmt;

use glam::{DVec3, Vec2};

use super::DomainPoint;
use super::charts::in_domain;
use crate::sampling::{Domain, Warp};

/// The result of [`round_trip`], [`round_trip_derived`] and [`super::jacobian`]: the worst
/// deviation and where.
#[must_use = "a report that is not looked at checks nothing"]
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
    #[must_use]
    pub fn passed(&self) -> bool {
        self.checked > 0 && self.max_error.is_finite() && self.max_error <= self.tolerance
    }
}

impl fmt::Display for WorstCase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "max error {:.3e} at u = {} (tolerance {:.1e}, {} points)",
            self.max_error, self.at, self.tolerance, self.checked
        )
    }
}

/// Cell centres of an `n × n` grid on the unit square: interior points, away from the
/// seams where warps are not injective (`φ = 0 ≡ 2π`, the disk's centre).
pub(crate) fn grid(n: usize) -> impl Iterator<Item = Vec2> {
    (0..n).flat_map(move |i| {
        (0..n).map(move |j| Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32))
    })
}

/// Check 3: `max |invert(sample(u)) − u|` (component-wise) over an `n × n` grid of cell
/// centres. A warp whose `invert` returns `None` fails with an infinite error.
pub fn round_trip<W: Warp>(warp: &W, n: usize, tolerance: f64) -> WorstCase {
    let mut worst = WorstCase {
        max_error: 0.0,
        at: Vec2::ZERO,
        tolerance,
        checked: 0,
    };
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

/// The result of [`finiteness`].
#[must_use = "a report that is not looked at checks nothing"]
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
    #[must_use]
    pub fn passed(&self) -> bool {
        self.count == 0
    }
}

/// Check 5: every `u` on an `n × n` grid of the closed square, plus the edge values 0, 1,
/// 1 − 2⁻²⁴ and 2⁻²⁴ in every combination, gives a finite sample inside the domain with a
/// finite, non-negative pdf — and [`Warp::sample_with_pdf`] gives the same point and, to
/// 10⁻⁵ relative (two f32 computations of one density), the same pdf, so that a warp
/// that overrides it to save work cannot drift from its own `pdf`.
pub fn finiteness<W: Warp>(warp: &W, n: usize) -> FinitenessReport
where
    W::Point: DomainPoint,
{
    let domain = warp.domain();
    let edges = [
        0.0f32,
        1.0,
        1.0 - f32::EPSILON / 2.0,
        f32::EPSILON / 2.0,
        0.5,
    ];
    let mut us: Vec<Vec2> = (0..=n)
        .flat_map(|i| (0..=n).map(move |j| Vec2::new(i as f32 / n as f32, j as f32 / n as f32)))
        .collect();
    for &a in &edges {
        for &b in &edges {
            us.push(Vec2::new(a, b));
        }
    }
    let mut report = FinitenessReport {
        checked: 0,
        failures: Vec::new(),
        count: 0,
    };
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
            let (q, q_pdf) = warp.sample_with_pdf(u);
            let w = q.to_vec3();
            if w != v || !((q_pdf - pdf).abs() <= 1e-5 * pdf.max(q_pdf)) {
                Some(format!(
                    "sample_with_pdf gives {w} with pdf {q_pdf}, sample and pdf give {v} with {pdf}"
                ))
            } else {
                None
            }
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

/// The sample at `u` (clamped to the square) as a point in f64; barycentrics lose their
/// redundant third coordinate, so that displacements are measured in the plane.
pub(crate) fn point_at<W: Warp>(warp: &W, u: Vec2) -> DVec3
where
    W::Point: DomainPoint,
{
    let p = warp
        .sample(u.clamp(Vec2::ZERO, Vec2::ONE))
        .to_vec3()
        .as_dvec3();
    if warp.domain() == Domain::Triangle {
        DVec3::new(p.x, p.y, 0.0)
    } else {
        p
    }
}

/// Check 3 with the tolerance derived per point from the warp's conditioning:
/// `|invert(sample(u)) − u|` on an `n × n` grid of cell centres, against
/// `tolerance + 16 δ ‖J⁻¹‖`, where `δ = 2⁻²⁴ max(1, |p|)` is the rounding of the sample's
/// coordinates and `‖J⁻¹‖ = 1/σ_min(J)` is how much a displacement of the point moves u
/// (`J = ∂sample/∂u` by central differences of step 2⁻¹⁰; σ_min its smallest singular
/// value). Where the map is well conditioned (`‖J⁻¹‖ ~ 1`) that is `tolerance`; where a
/// small cap or a sliver triangle squeezes the square into a sliver of directions, the
/// rounding of the direction alone moves `u` by that much, and the check allows it. The
/// `WorstCase` is the point with the largest error relative to what it allowed, and its
/// `tolerance` is what was allowed there. A warp whose `invert` returns `None` fails.
pub fn round_trip_derived<W: Warp>(warp: &W, n: usize, tolerance: f64) -> WorstCase
where
    W::Point: DomainPoint,
{
    let mut worst = WorstCase {
        max_error: 0.0,
        at: Vec2::ZERO,
        tolerance,
        checked: 0,
    };
    let mut worst_ratio = -1.0f64;
    let h = 1.0f32 / 1024.0;
    for u in grid(n) {
        let p = warp.sample(u);
        let err = match warp.invert(p) {
            Some(v) => (v - u).abs().max_element() as f64,
            None => f64::INFINITY,
        };
        let du = |d: Vec2| {
            let (a, b) = (
                (u + d).clamp(Vec2::ZERO, Vec2::ONE),
                (u - d).clamp(Vec2::ZERO, Vec2::ONE),
            );
            (point_at(warp, a) - point_at(warp, b)) / ((a - b).length() as f64).max(1e-30)
        };
        let (j0, j1) = (du(Vec2::new(h, 0.0)), du(Vec2::new(0.0, h)));
        // σ_min² = the smaller eigenvalue of JᵀJ = [[a, b], [b, c]].
        let (a, b, c) = (j0.length_squared(), j0.dot(j1), j1.length_squared());
        let disc = ((a - c) * (a - c) / 4.0 + b * b).sqrt();
        let sigma_min = ((a + c) / 2.0 - disc).max(0.0).sqrt();
        let delta = 0.5 * f32::EPSILON as f64 * (p.to_vec3().length() as f64).max(1.0);
        let allowed = tolerance
            + if sigma_min > 0.0 {
                16.0 * delta / sigma_min
            } else {
                f64::INFINITY
            };
        worst.checked += 1;
        let ratio = err / allowed;
        if !(ratio <= worst_ratio) {
            worst_ratio = ratio;
            (worst.max_error, worst.at, worst.tolerance) = (err, u, allowed);
        }
    }
    worst
}

/// The result of [`positivity`].
#[must_use = "a report that is not looked at checks nothing"]
#[derive(Clone, Debug)]
pub struct PositivityReport {
    /// Points checked.
    pub checked: usize,
    /// `u` values whose sample has a pdf of 0, not finite, or not the one
    /// `sample_with_pdf` gives (at most 16 are kept).
    pub zeros: Vec<Vec2>,
    /// Total number of them.
    pub count: usize,
}

impl PositivityReport {
    /// No sample with a zero density.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.checked > 0 && self.count == 0
    }
}

impl fmt::Display for PositivityReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} of {} samples (the boundary of the square included) have a pdf that is 0, not finite, or not sample_with_pdf's",
            self.count, self.checked
        )?;
        if let Some(u) = self.zeros.first() {
            write!(f, " (first at u = {u})")?;
        }
        Ok(())
    }
}

/// Check 6: `pdf(sample(u)) > 0`, finite, and equal to the density
/// [`Warp::sample_with_pdf`] returns, at the centres of an `n × n` grid **and on the
/// square's boundary**: along each edge (`u₀` or `u₁` equal to 0, 2⁻²⁴, 1 − 2⁻²⁴ and 1,
/// the other coordinate on the grid's centres and at the corners). A renderer divides by
/// the pdf of the sample it drew — an MIS weight, a throughput — so a sample whose own
/// density is 0 is a NaN or a dropped path; rounding at a support's rim (a cone turned to
/// an arbitrary axis, a spherical rectangle's edge) is the usual cause, and it happens
/// where `u` is on or next to an edge of the square, which cell centres never are. The two
/// densities must agree to 10⁻⁴ relative (a few dozen f32 roundings apart, where a warp
/// computes them by different formulas). (Densities that are truly 0 on part of the
/// square's image, such as a cosine lobe at the horizon, are exempt through
/// [`super::Checks::zero_density_allowed`].)
pub fn positivity<W: Warp>(warp: &W, n: usize) -> PositivityReport
where
    W::Point: DomainPoint,
{
    let mut report = PositivityReport {
        checked: 0,
        zeros: Vec::new(),
        count: 0,
    };
    let edge = [0.0f32, f32::EPSILON / 2.0, 1.0 - f32::EPSILON / 2.0, 1.0];
    let along: Vec<f32> = (0..n)
        .map(|i| (i as f32 + 0.5) / n as f32)
        .chain(edge)
        .collect();
    let boundary = edge.iter().flat_map(|&a| {
        along
            .iter()
            .flat_map(move |&b| [Vec2::new(a, b), Vec2::new(b, a)])
    });
    for u in grid(n).chain(boundary) {
        report.checked += 1;
        let q = warp.sample_with_pdf(u).1;
        let own = warp.pdf(warp.sample(u));
        if !(own > 0.0 && own.is_finite() && (q - own).abs() <= 1e-4 * own) {
            report.count += 1;
            if report.zeros.len() < 16 {
                report.zeros.push(u);
            }
        }
    }
    report
}
