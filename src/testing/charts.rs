//! Charts of a warp's domain: maps `[0, 1]² → domain` with their measure density, by
//! which the harness bins samples and integrates densities. `(r², φ)` on the disk,
//! `(1 − cos θ, φ)` about the axis on a cap, where equal cells have equal measure;
//! beyond a [`Domain::Cap`], rows spaced geometrically in `1 − cos θ` (split at the
//! equator), which resolve a heavy tail where it falls fast; on a lat-long grid, the
//! pixels' own rows and columns.

use glam::{DVec3, Vec3};

use crate::frame::Frame;
use crate::sampling::environment::{latlong_direction, latlong_dz, latlong_pixel, latlong_z};
use crate::sampling::{Domain, equal_area_sphere_to_square, equal_area_square_to_sphere};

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
    Band {
        frame: Frame,
        lo: f64,
        hi: f64,
    },
    /// The same with `1 − cos θ = lo (hi/lo)^s₀` (`lo > 0`): rows spaced geometrically,
    /// fine near the cap and coarse far from it, so that a heavy tail (GGX) is resolved
    /// where it falls fast; measure `2π (1 − cos θ) ln(hi/lo)`.
    LogBand {
        frame: Frame,
        lo: f64,
        hi: f64,
    },
    /// A lat-long pixel grid: `(φ/2π, (row + t)/h)` with `t` the fraction of the row's
    /// band in `z`, so that the measure `2π h Δz_row` is constant on each row and pixel
    /// edges are chart lines ([`Domain::LatLong`]).
    LatLong {
        width: usize,
        height: usize,
    },
    /// The equal-area octahedral square itself, measure 4π everywhere, pixel edges of a
    /// `size × size` image as chart lines ([`Domain::EqualAreaSquare`]).
    EqualArea {
        size: usize,
    },
    /// A rectangle, `min + s (max − min)`; measure its area ([`Domain::Rectangle`]).
    Rectangle {
        min: (f64, f64),
        max: (f64, f64),
    },
}

/// What a chart point takes from its first coordinate alone (`s.0`): on the disk and the
/// bands that is the radius or the polar angle, and with it the measure density.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Along0 {
    s: f64,
    /// `1 − cos θ` on the bands, `r` on the disk, `b₀` on the triangle.
    a: f64,
    /// `sin θ` on the bands.
    sin: f64,
    /// The measure density on the disk, the triangle and the bands, where it depends on
    /// `s.0` only (the square's, the lat-long grid's and the equal-area square's come from
    /// [`Chart::join`]).
    jac: f64,
}

/// What a chart point takes from its second coordinate alone (`s.1`): the azimuth's sine
/// and cosine on the disk and the bands.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Along1 {
    s: f64,
    sin: f64,
    cos: f64,
}

impl Chart {
    /// The point of chart coordinates `s` and the measure density there:
    /// `join(along0(s.0), along1(s.1))`.
    pub(crate) fn point(&self, s: (f64, f64)) -> (Vec3, f64) {
        self.join(self.along0(s.0), self.along1(s.1))
    }

    /// The part of [`Chart::point`] that depends on `s.0` only. A grid of `m₀ × m₁` points
    /// needs `m₀` of these and `m₁` [`Chart::along1`] (the square roots, exponentials and
    /// sines and cosines) instead of `m₀ m₁` of each; [`Chart::join`] is a few products.
    pub(crate) fn along0(&self, s0: f64) -> Along0 {
        let mut r = Along0 {
            s: s0,
            a: 0.0,
            sin: 0.0,
            jac: 1.0,
        };
        match *self {
            Chart::Square | Chart::LatLong { .. } | Chart::EqualArea { .. } => {}
            Chart::Rectangle { min, max } => r.jac = (max.0 - min.0) * (max.1 - min.1),
            Chart::Disk => (r.a, r.jac) = (s0.sqrt(), std::f64::consts::PI),
            Chart::Triangle => (r.a, r.jac) = (s0, 1.0 - s0),
            Chart::Band { lo, hi, .. } => {
                r.a = lo + s0 * (hi - lo);
                r.sin = (r.a * (2.0 - r.a)).max(0.0).sqrt();
                r.jac = std::f64::consts::TAU * (hi - lo);
            }
            Chart::LogBand { lo, hi, .. } => {
                let ratio = (hi / lo).ln();
                let omc = lo * (s0 * ratio).exp();
                r.a = omc;
                r.sin = (r.a * (2.0 - r.a)).max(0.0).sqrt();
                r.jac = std::f64::consts::TAU * omc * ratio;
            }
        }
        r
    }

    /// The part of [`Chart::point`] that depends on `s.1` only.
    pub(crate) fn along1(&self, s1: f64) -> Along1 {
        match *self {
            Chart::Disk | Chart::Band { .. } | Chart::LogBand { .. } => {
                let (sin, cos) = (std::f64::consts::TAU * s1).sin_cos();
                Along1 { s: s1, sin, cos }
            }
            _ => Along1 {
                s: s1,
                sin: 0.0,
                cos: 0.0,
            },
        }
    }

    /// [`Chart::point`] from its two parts.
    #[inline]
    pub(crate) fn join(&self, a0: Along0, a1: Along1) -> (Vec3, f64) {
        use std::f64::consts::{PI, TAU};
        let s = (a0.s, a1.s);
        match *self {
            Chart::Square => (Vec3::new(s.0 as f32, s.1 as f32, 0.0), 1.0),
            Chart::Disk => (
                Vec3::new((a0.a * a1.cos) as f32, (a0.a * a1.sin) as f32, 0.0),
                a0.jac,
            ),
            Chart::Triangle => {
                let b1 = s.1 * (1.0 - s.0);
                (
                    Vec3::new(a0.a as f32, b1 as f32, (1.0 - a0.a - b1) as f32),
                    a0.jac,
                )
            }
            Chart::Band { frame, .. } | Chart::LogBand { frame, .. } => {
                let local = DVec3::new(a0.sin * a1.cos, a0.sin * a1.sin, 1.0 - a0.a);
                let w = frame.t.as_dvec3() * local.x
                    + frame.b.as_dvec3() * local.y
                    + frame.n.as_dvec3() * local.z;
                (w.as_vec3(), a0.jac)
            }
            Chart::LatLong { width, height } => {
                let ts = s.1 * height as f64;
                let row = (ts.max(0.0) as usize).min(height - 1);
                let t = (ts - row as f64).clamp(0.0, 1.0);
                let (z, dz) = (latlong_z(row, height), latlong_dz(row, height));
                let w = latlong_direction(0, (s.0 * width as f64, t), width, z, dz);
                (w.as_vec3(), TAU * height as f64 * dz)
            }
            Chart::EqualArea { .. } => (
                equal_area_square_to_sphere(glam::Vec2::new(s.0 as f32, s.1 as f32)),
                4.0 * PI,
            ),
            Chart::Rectangle { min, max } => {
                let (x, y) = (min.0 + s.0 * (max.0 - min.0), min.1 + s.1 * (max.1 - min.1));
                (Vec3::new(x as f32, y as f32, 0.0), a0.jac)
            }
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
                let s1 = if b0 < 1.0 {
                    (b1 / (1.0 - b0)).min(1.0)
                } else {
                    0.0
                };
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
                Some((
                    (x as f64 + t0) / width as f64,
                    (y as f64 + t1) / height as f64,
                ))
            }
            // The point `EqualAreaEnvironmentMap::pixel` looks the density up at.
            Chart::EqualArea { .. } => {
                let s = equal_area_sphere_to_square(p);
                Some((s.x as f64, s.y as f64))
            }
            Chart::Rectangle { min, max } => {
                let t = |v: f32, lo: f64, hi: f64| ((v as f64 - lo) / (hi - lo)).clamp(0.0, 1.0);
                Some((t(p.x, min.0, max.0), t(p.y, min.1, max.1)))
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
    let l = DVec3::new(
        w.dot(frame.t.as_dvec3()),
        w.dot(frame.b.as_dvec3()),
        w.dot(frame.n.as_dvec3()),
    ) / len;
    let sin2 = l.x * l.x + l.y * l.y;
    let omc = if l.z > 0.0 {
        sin2 / (1.0 + l.z)
    } else {
        1.0 - l.z
    };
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
        Domain::Sphere => vec![Chart::Band {
            frame: Frame::from_normal(Vec3::Z),
            lo: 0.0,
            hi: 2.0,
        }],
        Domain::LatLong { width, height } => vec![Chart::LatLong {
            width: width.max(1) as usize,
            height: height.max(1) as usize,
        }],
        Domain::EqualAreaSquare { size } => vec![Chart::EqualArea {
            size: size.max(1) as usize,
        }],
        Domain::Rectangle { min, max } => vec![Chart::Rectangle {
            min: (min.x as f64, min.y as f64),
            max: (max.x as f64, max.y as f64),
        }],
        Domain::Cap {
            axis,
            one_minus_cos,
        } => {
            let frame = Frame::from_normal(axis);
            let c = (one_minus_cos as f64).clamp(0.0, 2.0);
            let mut v = vec![Chart::Band {
                frame,
                lo: 0.0,
                hi: c,
            }];
            // Beyond the cap, geometric rows; split at the equator (1 − cos θ = 1), where
            // every hemisphere-supported density ends, so that no cell straddles it.
            if c < 1.0 {
                v.push(Chart::LogBand {
                    frame,
                    lo: c,
                    hi: 1.0,
                });
                v.push(Chart::Band {
                    frame,
                    lo: 1.0,
                    hi: 2.0,
                });
            } else if c < 2.0 {
                v.push(Chart::LogBand {
                    frame,
                    lo: c,
                    hi: 2.0,
                });
            }
            v
        }
    }
}

/// Membership with a few ulps of slack for rounding.
pub(crate) fn in_domain(domain: Domain, p: Vec3) -> bool {
    const SLACK: f32 = 8.0 * f32::EPSILON;
    match domain {
        Domain::Square => {
            (-SLACK..=1.0 + SLACK).contains(&p.x) && (-SLACK..=1.0 + SLACK).contains(&p.y)
        }
        Domain::Disk => p.truncate().length_squared() <= 1.0 + SLACK,
        Domain::Rectangle { min, max } => {
            // Slack relative to the bounds' magnitude (an f32 sample near a bound of 6 is
            // good to 6 ε).
            let inside = |v: f32, lo: f32, hi: f32| {
                let slack = SLACK * lo.abs().max(hi.abs()).max(1.0);
                (lo - slack..=hi + slack).contains(&v)
            };
            inside(p.x, min.x, max.x) && inside(p.y, min.y, max.y)
        }
        Domain::Triangle => p.min_element() >= -SLACK && (p.x + p.y + p.z - 1.0).abs() <= SLACK,
        Domain::Sphere
        | Domain::Cap { .. }
        | Domain::LatLong { .. }
        | Domain::EqualAreaSquare { .. } => (p.length_squared() - 1.0).abs() <= SLACK,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every chart that `point` evaluates directly (the lat-long and equal-area ones are
    /// tested through their maps), about a tilted axis where it has one.
    fn charts_under_test() -> Vec<Chart> {
        let frame = Frame::from_normal(Vec3::new(0.3, -0.5, 0.8).normalize());
        vec![
            Chart::Square,
            Chart::Disk,
            Chart::Triangle,
            Chart::Band {
                frame,
                lo: 0.1,
                hi: 0.7,
            },
            Chart::Band {
                frame,
                lo: 1.0,
                hi: 2.0,
            },
            Chart::LogBand {
                frame,
                lo: 0.01,
                hi: 1.0,
            },
            Chart::Rectangle {
                min: (-2.0, 0.5),
                max: (3.0, 1.25),
            },
        ]
    }

    /// `point` and `coords` are each other's inverse, and `point`'s measure density is
    /// the area (or solid angle) of a small cell over its chart area, by central
    /// differences with h = 10⁻³ on `s ∈ [0.1, 0.9]²`. Error budget, relative: the
    /// differences' truncation `h²/6 · |p'''/p'|` ≤ 1.3·10⁻⁵ (the worst is `√s₀` on the
    /// disk, `p'''/p' = ¾ s₀⁻²` ≤ 75); the f32 rounding of the points' coordinates (each
    /// ≤ 3·10⁻⁸, so ≤ 3·10⁻⁵ in a difference over `2h`) relative to the smallest
    /// derivative, the triangle's `∂b₁/∂s₁ = 1 − s₀` ≥ 0.1: ≤ 3·10⁻⁴, and ≤ 3·10⁻⁵ in the
    /// other factor. 5·10⁻⁴ allows 1.5× that sum (measured: 5.0·10⁻⁵); a wrong factor (π
    /// or 2π lost, `s₀` for `1 − s₀`) or the azimuth's sine and cosine swapped is off by
    /// O(1) (each checked: it fails). The round trip: the worst is the triangle's
    /// `s₁ = b₁/(1 − b₀)`, moved by `(δb₁ + s₁ δb₀)/(1 − b₀)` ≤ 5.7·10⁻⁷ by the f32
    /// rounding of `b₀` and `b₁`; 10⁻⁶ allows 1.75× (measured: 2.1·10⁻⁷).
    #[test]
    fn points_invert_their_coordinates_and_carry_their_measure() {
        let h = 1e-3;
        for chart in charts_under_test() {
            for a in 0..9 {
                for b in 0..9 {
                    let s = (0.1 + 0.1 * a as f64, 0.1 + 0.1 * b as f64);
                    let (p, jac) = chart.point(s);
                    assert!(
                        p.is_finite() && jac.is_finite() && jac > 0.0,
                        "{chart:?} at {s:?}: {p}, {jac}"
                    );
                    let back = chart.coords(p).expect("a chart's own point is in it");
                    assert!(
                        (back.0 - s.0).abs() < 1e-6 && (back.1 - s.1).abs() < 1e-6,
                        "{chart:?}: {s:?} -> {p} -> {back:?}"
                    );
                    let d = |e: (f64, f64)| {
                        (chart.point((s.0 + h * e.0, s.1 + h * e.1)).0.as_dvec3()
                            - chart.point((s.0 - h * e.0, s.1 - h * e.1)).0.as_dvec3())
                            / (2.0 * h)
                    };
                    let (d0, d1) = (d((1.0, 0.0)), d((0.0, 1.0)));
                    // Planar charts measure area in the (x, y) plane: the triangle's
                    // barycentrics (b₀, b₁, b₂) by (b₀, b₁).
                    let measure = match chart {
                        Chart::Band { .. } | Chart::LogBand { .. } => d0.cross(d1).length(),
                        _ => (d0.x * d1.y - d0.y * d1.x).abs(),
                    };
                    assert!(
                        (measure / jac - 1.0).abs() < 5e-4,
                        "{chart:?} at {s:?}: measure {measure} against the density {jac}"
                    );
                }
            }
        }
    }
}
