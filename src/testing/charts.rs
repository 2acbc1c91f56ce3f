//! Charts of a warp's domain: maps `[0, 1]² → domain` with their measure density, by
//! which the harness bins samples and integrates densities. `(r², φ)` on the disk,
//! `(1 − cos θ, φ)` about the axis on a cap, where equal cells have equal measure;
//! beyond a [`Domain::Cap`], rows spaced geometrically in `1 − cos θ` (split at the
//! equator), which resolve a heavy tail where it falls fast; on a lat-long grid, the
//! pixels' own rows and columns.

use glam::{DVec3, Vec3};

use crate::frame::Frame;
use crate::sampling::{Domain, equal_area_sphere_to_square, equal_area_square_to_sphere};
use crate::sampling::environment::{latlong_direction, latlong_dz, latlong_pixel, latlong_z};

/// One chart `s ∈ [0, 1]² → domain` with its measure density `|J(s)|`.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Chart {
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
    /// A lat-long pixel grid: `(φ/2π, (row + t)/h)` with `t` the fraction of the row's
    /// band in `z`, so that the measure `2π h Δz_row` is constant on each row and pixel
    /// edges are chart lines ([`Domain::LatLong`]).
    LatLong { width: usize, height: usize },
    /// The equal-area octahedral square itself, measure 4π everywhere, pixel edges of a
    /// `size × size` image as chart lines ([`Domain::EqualAreaSquare`]).
    EqualArea { size: usize },
}

impl Chart {
    pub(crate) fn point(&self, s: (f64, f64)) -> (Vec3, f64) {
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
            Chart::LatLong { width, height } => {
                let ts = s.1 * height as f64;
                let row = (ts.max(0.0) as usize).min(height - 1);
                let t = (ts - row as f64).clamp(0.0, 1.0);
                let (z, dz) = (latlong_z(row, height), latlong_dz(row, height));
                let w = latlong_direction(0, (s.0 * width as f64, t), width, z, dz);
                (w.as_vec3(), TAU * height as f64 * dz)
            }
            Chart::EqualArea { .. } => (equal_area_square_to_sphere(glam::Vec2::new(s.0 as f32, s.1 as f32)), 4.0 * PI),
        }
    }

    /// Chart coordinates of `p`, or `None` when `p` belongs to another chart of the
    /// domain. `p` must have passed [`in_domain`]; clamping only moves the few ulps of
    /// rounding slack that it allows into the boundary cells.
    pub(crate) fn coords(&self, p: Vec3) -> Option<(f64, f64)> {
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
                // its bottom: rounding cannot lose a point between bands. The first (a
                // cap, whose rim is usually where a density ends) also takes what rounding
                // pushed just past its rim: [`rim_slack`].
                let first = lo == 0.0;
                let last = hi == 2.0;
                let top = if first { hi + rim_slack(hi) } else { hi };
                if (omc < lo && !first) || (omc > top && !last) {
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
            Chart::LatLong { width, height } => {
                // The pixel and fractions that `EnvironmentMap::pixel` gives: a sample is
                // binned in the pixel whose density the warp reports for it.
                let (x, y, t0, t1) = latlong_pixel(p, width, height);
                Some(((x as f64 + t0) / width as f64, (y as f64 + t1) / height as f64))
            }
            // The point `EqualAreaEnvironmentMap::pixel` looks the density up at.
            Chart::EqualArea { .. } => {
                let s = equal_area_sphere_to_square(p);
                Some((s.x as f64, s.y as f64))
            }
        }
    }
}

/// How far past a cap's rim, in `1 − cos θ`, rounding can push a direction that a warp
/// placed on the rim: `64 ε` of the cap relatively (a few roundings of the sample's own
/// arithmetic), plus `8 ε sin θmax` for the angle by which an f32 direction turned to an
/// arbitrary axis is off (`≈ 4 ε` rad, twice over). Such a sample belongs to the cap's
/// last row, where its density is; binned past the rim, in a cell whose density
/// integrates to 0, it would make χ² infinite (a cone of 0.001 rad about a tilted axis
/// put 30 of 10⁶ samples there).
pub(crate) fn rim_slack(one_minus_cos: f64) -> f64 {
    let eps = f32::EPSILON as f64;
    let sin = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
    64.0 * eps * one_minus_cos + 8.0 * eps * sin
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
pub(crate) fn charts(domain: Domain) -> Vec<Chart> {
    match domain {
        Domain::Square => vec![Chart::Square],
        Domain::Disk => vec![Chart::Disk],
        Domain::Triangle => vec![Chart::Triangle],
        Domain::Sphere => vec![Chart::Band { frame: Frame::from_normal(Vec3::Z), lo: 0.0, hi: 2.0 }],
        Domain::LatLong { width, height } => vec![Chart::LatLong { width: width.max(1) as usize, height: height.max(1) as usize }],
        Domain::EqualAreaSquare { size } => vec![Chart::EqualArea { size: size.max(1) as usize }],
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

/// Membership with a few ulps of slack for rounding.
pub(crate) fn in_domain(domain: Domain, p: Vec3) -> bool {
    const SLACK: f32 = 8.0 * f32::EPSILON;
    match domain {
        Domain::Square => (-SLACK..=1.0 + SLACK).contains(&p.x) && (-SLACK..=1.0 + SLACK).contains(&p.y),
        Domain::Disk => p.truncate().length_squared() <= 1.0 + SLACK,
        Domain::Triangle => p.min_element() >= -SLACK && (p.x + p.y + p.z - 1.0).abs() <= SLACK,
        Domain::Sphere | Domain::Cap { .. } | Domain::LatLong { .. } | Domain::EqualAreaSquare { .. } => (p.length_squared() - 1.0).abs() <= SLACK,
    }
}
