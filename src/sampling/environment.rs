//! Environment maps: directions drawn in proportion to a lat-long image's luminance.

use alloc::vec::Vec;

use glam::{DVec2, DVec3, Vec2, Vec3};

use super::cells::{Cell, CellTable};
use super::compact::CompactDistribution2D;
use super::distribution::DistributionError;
use super::{Domain, Warp};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

/// An equirectangular (lat-long) environment map as a warp: directions drawn with a
/// density per solid angle **proportional to the pixel's value** and constant over each
/// pixel, with its pdf, its inverse and a [`Domain::LatLong`] the harness bins
/// pixel-exactly.
///
/// Conventions (z up, as everywhere in the crate): row `y` of a `width × height` map covers
/// the polar angles `θ ∈ [π y/h, π (y + 1)/h]` from the +z pole (row 0 at the top),
/// column `x` the azimuths `φ ∈ [2π x/w, 2π (x + 1)/w]` from +x towards +y, so its centre
/// is at `φ = 2π (x + ½)/w`. [`EnvironmentMap::pixel`] finds the pixel of a direction,
/// for looking up the radiance that a BSDF-sampled ray escapes into.
///
/// # Derivation
///
/// A pixel is a piece of a band of the sphere. Archimedes' hat-box theorem says that the
/// solid angle between two heights is `dΩ = dφ dz` (`z = cos θ`): uniform in `z` is
/// uniform on the sphere. So pixel `(x, y)` subtends
/// `ΔΩ_y = (2π/w) Δz_y`, `Δz_y = cos θ_y − cos θ_{y+1}`, the same for every column.
///
/// We want `p(ω) = L_xy / Φ` on the pixel, with `Φ = Σ L_xy ΔΩ_y = ∫ L dω`. Choose the
/// pixel with probability `L_xy ΔΩ_y / Φ` — a [`CompactDistribution2D`] over the weights
/// `L_xy Δz_y` (the constant `2π/w` cancels) — and then a point **uniform in solid
/// angle** inside it: `φ` uniform over the column and `z` uniform over the row's band
/// (the fractions `t₀, t₁ ∈ [0, 1)` inside the pixel that the table's walk leaves):
///
/// `φ = 2π (x + t₀)/w`, `z = cos θ_y − t₁ Δz_y`.
///
/// The density per solid angle is then `(L_xy ΔΩ_y / Φ) / ΔΩ_y = L_xy / Φ`: constant on the
/// pixel, as promised, and finite at the poles. The textbook alternative — sample `(u, v)`
/// from the table `L sin θ_centre` and set `θ = π v` — has the density
/// `p(u, v) / (2π² sin θ)`, which varies inside each pixel and grows without bound at the
/// poles (pbrt-v3's `InfiniteAreaLight`); the hat-box form costs the same.
///
/// The inverse runs the same steps backwards: the pixel and the fractions `t₀, t₁` of
/// the direction, then the table's walk backwards from them.
///
/// **Size.** Each side may be up to 2²³ pixels ([`MAX_SIDE`](super::MAX_SIDE)); the
/// total is limited by memory only: a 16384 × 8192 sky (134 M pixels) takes its table's
/// 4.27 bytes per pixel ([`CompactDistribution2D`]) and no copy of the luminance. The book's
/// appendix has the measured build and sample times at each size.
///
/// ```
/// use glam::{Vec2, Vec3};
/// use pathmath::sampling::{EnvironmentMap, Warp};
///
/// // A 4 × 2 map: the upper hemisphere (row 0) three times as bright as the lower.
/// let map = EnvironmentMap::new(&[3.0, 3.0, 3.0, 3.0, 1.0, 1.0, 1.0, 1.0], 4, 2).unwrap();
/// // Φ = ∫ L dω = 3 · 2π + 1 · 2π = 8π, so the density is 3/(8π) above and 1/(8π) below.
/// let (w, pdf) = map.sample_with_pdf(Vec2::new(0.3, 0.5));
/// assert!((w.length() - 1.0).abs() < 1e-6);
/// let expected = if w.z > 0.0 { 3.0 } else { 1.0 } / (8.0 * std::f32::consts::PI);
/// assert!((pdf - expected).abs() < 1e-6 * expected && map.pdf(w) == pdf);
/// // Three quarters of the samples go up: the row is chosen with u.y.
/// assert!(map.sample(Vec2::new(0.5, 0.74)).z > 0.0 && map.sample(Vec2::new(0.5, 0.76)).z < 0.0);
/// // The pixel of a direction: +z is in row 0, −z in the last row.
/// assert_eq!(map.pixel(Vec3::Z).1, 0);
/// assert_eq!(map.pixel(-Vec3::Z).1, 1);
/// ```
///
/// Source: Archimedes, *On the Sphere and Cylinder* I.33–34; Pharr, Jakob and Humphreys,
/// *Physically Based Rendering* (4th ed.), §12.5 (image infinite lights).
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentMap {
    table: CompactDistribution2D,
    width: usize,
    height: usize,
    /// `cos θ` at the row edges, `z[0] = 1` … `z[h] = −1`.
    z: Vec<f64>,
    /// `Δz` of each row, computed without cancellation near the poles.
    dz: Vec<f64>,
    /// `∫ L dω`.
    integral: f64,
}

/// `cos θ` at the top edge of row `j` of `h` rows.
pub(crate) fn latlong_z(j: usize, h: usize) -> f64 {
    if j == 0 {
        1.0
    } else if j == h {
        -1.0
    } else {
        (core::f64::consts::PI * j as f64 / h as f64).cos()
    }
}

/// `cos θ_j − cos θ_{j+1} = 2 sin((θ_j + θ_{j+1})/2) sin((θ_{j+1} − θ_j)/2)`: no
/// cancellation in the polar rows, where both cosines are ≈ 1.
pub(crate) fn latlong_dz(j: usize, h: usize) -> f64 {
    let step = core::f64::consts::PI / h as f64;
    2.0 * ((j as f64 + 0.5) * step).sin() * (0.5 * step).sin()
}

/// The lat-long pixel `(column, row)` of a direction and its fractions `(t₀, t₁) ∈ [0, 1)`
/// within it (azimuth, and height within the row's band from its top edge). The row
/// comes from `θ = atan2(√(x² + y²), z)` in f64, accurate at the poles; both fractions are
/// kept below 1 so that `(x + t₀)/w` stays in the pixel's column for any binning.
pub(crate) fn latlong_pixel(w: Vec3, width: usize, height: usize) -> (usize, usize, f64, f64) {
    const BELOW_ONE: f64 = 1.0 - 1.0 / (1u64 << 40) as f64;
    let d = w.as_dvec3();
    let rho = (d.x * d.x + d.y * d.y).sqrt();
    let theta = rho.atan2(d.z);
    let ty = theta / core::f64::consts::PI * height as f64;
    let row = (ty.max(0.0) as usize).min(height - 1);
    let len = d.length();
    let z = if len > 0.0 { d.z / len } else { 1.0 };
    let t1 = ((latlong_z(row, height) - z) / latlong_dz(row, height)).clamp(0.0, BELOW_ONE);
    let mut phi = d.y.atan2(d.x) / core::f64::consts::TAU;
    if phi < 0.0 {
        phi += 1.0;
    }
    let tx = phi * width as f64;
    let column = (tx.max(0.0) as usize).min(width - 1);
    let t0 = (tx - column as f64).clamp(0.0, BELOW_ONE);
    (column, row, t0, t1)
}

/// The direction at fractions `(t₀, t₁)` of a pixel in `column` and the row whose band
/// starts at `z_top` and is `dz` high, in f64.
pub(crate) fn latlong_direction(
    column: usize,
    t: (f64, f64),
    width: usize,
    z_top: f64,
    dz: f64,
) -> DVec3 {
    let phi = core::f64::consts::TAU * (column as f64 + t.0) / width as f64;
    let z = (z_top - t.1 * dz).clamp(-1.0, 1.0);
    let sin = ((1.0 - z) * (1.0 + z)).max(0.0).sqrt();
    DVec3::new(sin * phi.cos(), sin * phi.sin(), z)
}

/// The direction `at(start)`, pulled back into its pixel if it left it. Rounding a
/// direction to f32 can carry a sample within ~1e-7 of a pixel's edge into the next
/// pixel, where the density differs (or is 0: a sample whose own pdf is 0). The point
/// moves from `start` towards `centre` (the pixel's centre in the same coordinates,
/// whose direction `inside` accepts) by the smallest step — 10⁻⁶ of the way, growing 4×
/// at a time — that lands inside; the centre itself if none does.
pub(crate) fn pulled_into_pixel(
    start: DVec2,
    centre: DVec2,
    at: impl Fn(DVec2) -> Vec3,
    inside: impl Fn(Vec3) -> bool,
) -> Vec3 {
    let mut w = at(start);
    let mut step = 1e-6;
    while !inside(w) && step < 1.0 {
        w = at(start + step * (centre - start));
        step *= 4.0;
    }
    if inside(w) { w } else { at(centre) }
}

/// A table's error for an image of `width` columns: the index of an invalid weight
/// becomes the pixel's column and row.
pub(crate) fn pixel_error(e: DistributionError, width: usize) -> DistributionError {
    match e {
        DistributionError::InvalidWeight(k) => DistributionError::InvalidPixel {
            x: k % width,
            y: k / width,
        },
        e => e,
    }
}

impl EnvironmentMap {
    /// The map of the `width × height` table of luminance values `luminance` (row-major,
    /// `luminance[y * width + x]`, each finite and ≥ 0). A map of zeros samples the
    /// sphere uniformly (density `1/(4π)`), so that a black sky can still be drawn from.
    ///
    /// # Errors
    ///
    /// [`DistributionError::Empty`], [`DistributionError::Shape`] when the length is not
    /// `width × height`, [`DistributionError::InvalidPixel`] for a negative, NaN or
    /// infinite value (its column and row; the first in row-major order),
    /// [`DistributionError::TooLarge`] for a side above 2²³ pixels
    /// ([`MAX_SIDE`](super::MAX_SIDE)).
    pub fn new(
        luminance: &[f32],
        width: usize,
        height: usize,
    ) -> Result<EnvironmentMap, DistributionError> {
        if luminance.is_empty() {
            return Err(DistributionError::Empty);
        }
        if width == 0 || height == 0 || luminance.len() != width.saturating_mul(height) {
            return Err(DistributionError::Shape {
                len: luminance.len(),
                width,
                height,
            });
        }
        EnvironmentMap::from_fn(width, height, |x, y| luminance[y * width + x])
    }

    /// The map of the `width × height` luminance values `luminance(x, y)`, computed where
    /// they are needed (a renderer's RGB sky needs no luminance copy); the errors of
    /// [`EnvironmentMap::new`].
    /// `luminance` is called twice per pixel, from several threads with the `parallel`
    /// feature.
    pub fn from_fn(
        width: usize,
        height: usize,
        luminance: impl Fn(usize, usize) -> f32 + Sync,
    ) -> Result<EnvironmentMap, DistributionError> {
        if width == 0 || height == 0 {
            return Err(DistributionError::Empty);
        }
        if width > super::MAX_SIDE || height > super::MAX_SIDE {
            return Err(DistributionError::TooLarge(width.max(height)));
        }
        let z: Vec<f64> = (0..=height).map(|j| latlong_z(j, height)).collect();
        let dz: Vec<f64> = (0..height).map(|j| latlong_dz(j, height)).collect();
        let black = (0..height).all(|y| (0..width).all(|x| luminance(x, y) == 0.0));
        // Weights L Δz / 2 (≤ L, so finite for every finite L): the constant cancels.
        let table = CompactDistribution2D::from_fn(width, height, |x, y| {
            let l = luminance(x, y);
            if black {
                (0.5 * dz[y]) as f32
            } else if l >= 0.0 && l.is_finite() {
                (l as f64 * 0.5 * dz[y]) as f32
            } else {
                f32::NAN
            }
        })
        .map_err(|e| pixel_error(e, width))?;
        // Φ = Σ L Δz 2π/w = (mean weight) · w h · 2 · 2π/w.
        let integral = if black {
            0.0
        } else {
            table.integral() * height as f64 * 4.0 * core::f64::consts::PI
        };
        Ok(EnvironmentMap {
            table,
            width,
            height,
            z,
            dz,
            integral,
        })
    }

    /// Bytes held by the map (its table, [`CompactDistribution2D::bytes`], and the rows' heights).
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.table.bytes() + (self.z.capacity() + self.dz.capacity()) * 8
    }

    /// `(width, height)`.
    #[must_use]
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// `Φ = ∫ L dω` over the sphere (in f64): the normalisation of the density, and the
    /// map's radiance integrated over all directions (`4π L` for a constant map).
    #[must_use]
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// The pixel `(x, y)` that the direction `w` (any non-zero length) falls in: the one
    /// whose radiance a ray escaping along `w` sees, and whose value [`Warp::pdf`] is
    /// proportional to. (A zero or NaN `w` has no direction; it gets pixel `(0, 0)`.)
    #[must_use]
    pub fn pixel(&self, w: Vec3) -> (usize, usize) {
        let (x, y, _, _) = latlong_pixel(w, self.width, self.height);
        (x, y)
    }

    /// The solid angle of a pixel of row `y`: `(2π/w)(cos θ_y − cos θ_{y+1})`.
    #[must_use]
    pub fn pixel_solid_angle(&self, y: usize) -> f64 {
        self.dz
            .get(y)
            .map_or(0.0, |dz| core::f64::consts::TAU / self.width as f64 * dz)
    }

    /// The density per solid angle on pixel `(x, y)` (0 outside the map): what
    /// [`Warp::pdf`] gives every direction in it, without finding the pixel first.
    #[must_use]
    pub fn pixel_pdf(&self, x: usize, y: usize) -> f32 {
        if x < self.width && y < self.height {
            self.density(x, y) as f32
        } else {
            0.0
        }
    }

    /// The density per solid angle on pixel `(x, y)`, in f64.
    fn density(&self, x: usize, y: usize) -> f64 {
        // The table's density on [0, 1]² over the chart's measure 2π h Δz_y.
        self.table.cell_density(x, y) / (core::f64::consts::TAU * self.height as f64 * self.dz[y])
    }
}

impl Warp for EnvironmentMap {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        self.sample_with_pdf(u).0
    }
    /// A direction and its density per solid angle (the value [`Warp::pdf`] gives it),
    /// from one table walk.
    fn sample_with_pdf(&self, u: Vec2) -> (Vec3, f32) {
        let Cell { x, y, t: (t0, t1) } = self.table.walk(super::unit_square(u));
        let at = |t: DVec2| {
            latlong_direction(x, (t.x, t.y), self.width, self.z[y], self.dz[y]).as_vec3()
        };
        // Rounding the unit f64 direction to f32 moves it by at most 2⁻²⁴ (each component
        // by 2⁻²⁴ of itself), so z by as much and φ by 2⁻²⁴/sin θ. A point farther than
        // four times that from its pixel's edges stays inside: no need to look up its
        // pixel again (two f64 atan2) to pull it back.
        let margin = 4.0 * (f32::EPSILON as f64 / 2.0);
        let dz = self.dz[y];
        let z = self.z[y] - t1 * dz;
        let sin = ((1.0 - z) * (1.0 + z)).max(0.0).sqrt();
        let column = core::f64::consts::TAU / self.width as f64 * sin;
        let clear = t1.min(1.0 - t1) * dz > margin && t0.min(1.0 - t0) * column > margin;
        let w = if clear {
            at(DVec2::new(t0, t1))
        } else {
            pulled_into_pixel(DVec2::new(t0, t1), DVec2::splat(0.5), at, |w| {
                self.pixel(w) == (x, y)
            })
        };
        (w, self.density(x, y) as f32)
    }
    /// `L_xy / Φ` on the pixel of `w` (any non-zero length); 0 on black pixels.
    fn pdf(&self, w: Vec3) -> f32 {
        if !(w.is_finite() && w.length_squared() > 0.0) {
            return 0.0;
        }
        let (x, y) = self.pixel(w);
        self.density(x, y) as f32
    }
    /// `None` for a direction on a black pixel (which no `u` reaches).
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        if !(w.is_finite() && w.length_squared() > 0.0) {
            return None;
        }
        let (x, y, t0, t1) = latlong_pixel(w, self.width, self.height);
        self.table.unwalk(x, y, (t0, t1))
    }
    fn domain(&self) -> Domain {
        Domain::LatLong {
            width: self.width as u32,
            height: self.height as u32,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_and_black_maps() {
        assert_eq!(
            EnvironmentMap::new(&[], 0, 0),
            Err(DistributionError::Empty)
        );
        assert_eq!(
            EnvironmentMap::new(&[1.0; 5], 2, 2),
            Err(DistributionError::Shape {
                len: 5,
                width: 2,
                height: 2
            })
        );
        assert_eq!(
            EnvironmentMap::new(&[1.0, -1.0], 2, 1),
            Err(DistributionError::InvalidPixel { x: 1, y: 0 })
        );
        assert_eq!(
            EnvironmentMap::new(&[1.0, f32::NAN], 1, 2),
            Err(DistributionError::InvalidPixel { x: 0, y: 1 })
        );
        assert_eq!(
            EnvironmentMap::new(&[f32::INFINITY], 1, 1),
            Err(DistributionError::InvalidPixel { x: 0, y: 0 })
        );
        // Black: uniform on the sphere, every direction reachable.
        let black = EnvironmentMap::new(&[0.0; 12], 4, 3).unwrap();
        let uniform = 0.25 / core::f32::consts::PI;
        for u in [Vec2::ZERO, Vec2::ONE, Vec2::new(0.3, 0.9)] {
            let (w, pdf) = black.sample_with_pdf(u);
            assert!((pdf - uniform).abs() < 1e-6 * uniform, "{pdf}");
            assert!((w.length() - 1.0).abs() < 1e-6);
        }
        assert_eq!(black.integral(), 0.0);
        // Degenerate directions have no pixel to be in.
        assert_eq!(black.pdf(Vec3::ZERO), 0.0);
        assert_eq!(black.pdf(Vec3::NAN), 0.0);
        assert_eq!(black.invert(Vec3::ZERO), None);
    }

    /// The conventions of `DESIGN.md`: row 0 at +z, column x centred at φ = 2π(x + ½)/w.
    #[test]
    fn pixel_centres_are_where_the_convention_says() {
        let (w, h) = (7usize, 5usize);
        for y in 0..h {
            for x in 0..w {
                let phi = core::f64::consts::TAU * (x as f64 + 0.5) / w as f64;
                let theta = core::f64::consts::PI * (y as f64 + 0.5) / h as f64;
                let d = DVec3::new(
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    theta.cos(),
                )
                .as_vec3();
                assert_eq!(latlong_pixel(d, w, h).0, x);
                assert_eq!(latlong_pixel(d, w, h).1, y);
            }
        }
        let dz: f64 = (0..h).map(|j| latlong_dz(j, h)).sum();
        assert!(
            (dz - 2.0).abs() < 1e-15 && (latlong_dz(0, h) - (1.0 - latlong_z(1, h))).abs() < 1e-16
        );
    }
}
