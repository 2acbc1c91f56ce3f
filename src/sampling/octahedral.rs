//! The equal-area octahedral map of the square onto the sphere (Clarberg 2008), and the
//! environment map on it that pbrt-v4 uses: every pixel of a square image covers the
//! same solid angle, so sampling a pixel by its value is sampling by radiance.

use glam::{DVec2, Vec2, Vec3};

use super::compact::CompactDistribution2D;
use super::distribution::DistributionError;
use super::environment::pulled_into_pixel;
use super::{Domain, Warp, sincos_turns, unit_square};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

/// The point of the sphere that the equal-area octahedral map sends `u ∈ [0, 1]²` to.
///
/// # Derivation
///
/// Centre the square, `(a, b) = 2u − 1 ∈ [−1, 1]²`, and measure its points by their
/// L1 distance from the diamond `|a| + |b| = 1`: `r = 1 − |1 − |a| − |b||`, so that
/// `r = 0` at the centre and at the corners and `r = 1` on the diamond. Inside the
/// diamond (`|a| + |b| < 1`) is the upper hemisphere, outside it the lower, and
/// `z = ±(1 − r²)`.
///
/// *Equal area in z.* Inside the diamond the points with L1 radius below `r` fill a
/// smaller diamond of area `2r²`, a fraction `r²/2` of the square's 4; they go to the cap
/// `z ≥ 1 − r²`, of solid angle `2π r²` (chapter 1.3), the same fraction `r²/2` of 4π.
/// Outside the diamond the same holds corner by corner. *Equal area in φ.* Along one
/// quadrant's edge of the diamond of radius `r` the position `(|b| − |a|)/r ∈ [−1, 1]`
/// is uniform in length, and `φ = (π/4)((|b| − |a|)/r + 1) ∈ [0, π/2]` is linear in it;
/// the signs of `a` and `b` pick the quadrant. So the map sends equal areas of the square
/// to equal solid angles: its density is `1/(4π)` per steradian for uniform `u`, which
/// the tests check through the Jacobian. The direction is
/// `(cos φ · r√(2 − r²), sin φ · r√(2 − r²), z)`, since `sin θ = √(1 − z²) = r√(2 − r²)`.
///
/// The centre of the square is +z, its four corners −z, the midpoints of its edges the
/// equator (`u = (1, ½)` is +x). Source: P. Clarberg, "Fast equal-area mapping of the
/// (hemi)sphere using SIMD", JGT 13(3), 2008; pbrt-v4 §3.8.3.
///
/// ```
/// use glam::{Vec2, Vec3};
/// use pathmath::sampling::{equal_area_sphere_to_square, equal_area_square_to_sphere};
/// assert!((equal_area_square_to_sphere(Vec2::splat(0.5)) - Vec3::Z).length() < 1e-6);
/// assert!((equal_area_square_to_sphere(Vec2::ZERO) + Vec3::Z).length() < 1e-6);
/// assert!((equal_area_square_to_sphere(Vec2::new(1.0, 0.5)) - Vec3::X).length() < 1e-6);
/// let u = Vec2::new(0.3, 0.8);
/// assert!((equal_area_sphere_to_square(equal_area_square_to_sphere(u)) - u).length() < 1e-6);
/// ```
#[must_use]
pub fn equal_area_square_to_sphere(u: Vec2) -> Vec3 {
    let u = unit_square(u);
    let (a, b) = (2.0 * u.x - 1.0, 2.0 * u.y - 1.0);
    let (ap, bp) = (a.abs(), b.abs());
    let signed = 1.0 - (ap + bp);
    let r = 1.0 - signed.abs();
    // φ in turns, in [0, 1/4] within the quadrant; at r = 0 (a pole) any φ will do.
    let turns = if r > 0.0 {
        0.125 * ((bp - ap) / r + 1.0)
    } else {
        0.0
    };
    let (s, c) = sincos_turns(turns.clamp(0.0, 0.25));
    let z = (1.0 - r * r).copysign(signed);
    let sin_theta = r * (2.0 - r * r).max(0.0).sqrt();
    Vec3::new((c * sin_theta).copysign(a), (s * sin_theta).copysign(b), z)
}

/// The inverse of [`equal_area_square_to_sphere`]: the point of `[0, 1]²` whose image is
/// the direction of `w` (any non-zero length; zero or NaN gives the centre).
///
/// With `|z|` of the unit direction, `r = √(1 − |z|)`, and in the quadrant of
/// `(|x|, |y|)` the fraction `φ/(π/2)` along the diamond's edge: `|b| = r φ/(π/2)`,
/// `|a| = r − |b|`; below the equator the point is reflected into the corner,
/// `(|a|, |b|) ↦ (1 − |b|, 1 − |a|)`; the signs of `x` and `y` give those of `a` and `b`.
/// `r` is computed as `√(x² + y²)/√(1 + |z|)`, the same number without the cancellation
/// of `1 − |z|` near the poles.
#[must_use]
pub fn equal_area_sphere_to_square(w: Vec3) -> Vec2 {
    let len = w.length();
    if !(len > 0.0 && len.is_finite()) {
        return Vec2::splat(0.5);
    }
    let d = w.as_dvec3() / len as f64;
    let (x, y, z) = (d.x.abs(), d.y.abs(), d.z.abs());
    let r = ((x * x + y * y).sqrt() / (1.0 + z).sqrt()).min(1.0);
    let phi = y.atan2(x) / core::f64::consts::FRAC_PI_2; // ∈ [0, 1]
    let bp = phi * r;
    let mut ap = r - bp;
    let mut bp = bp;
    if d.z < 0.0 {
        (ap, bp) = (1.0 - bp, 1.0 - ap);
    }
    let a = ap.copysign(d.x);
    let b = bp.copysign(d.y);
    Vec2::new(
        (0.5 * (a + 1.0)).clamp(0.0, 1.0) as f32,
        (0.5 * (b + 1.0)).clamp(0.0, 1.0) as f32,
    )
}

/// Uniform directions on the sphere through the equal-area octahedral map: density
/// `1/(4π)`, as [`super::UniformSphere`], but with the square's neighbourhoods kept
/// (nearby `u` give nearby directions across the whole square but its boundary, which
/// wraps around the lower hemisphere) — what an environment map on that square needs.
#[derive(Clone, Copy, Debug, Default)]
pub struct EqualAreaSphere;

impl Warp for EqualAreaSphere {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        equal_area_square_to_sphere(u)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        if w.is_finite() && w.length_squared() > 0.0 {
            0.25 * core::f32::consts::FRAC_1_PI
        } else {
            0.0
        }
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        Some(equal_area_sphere_to_square(w))
    }
    fn domain(&self) -> Domain {
        Domain::Sphere
    }
}

/// An environment map on the equal-area octahedral square (pbrt-v4's image infinite
/// light): a `size × size` image whose pixel `(x, y)` covers the square
/// `[x/n, (x + 1)/n] × [y/n, (y + 1)/n]` of [`equal_area_square_to_sphere`]'s domain.
/// Directions are drawn with a density per solid angle proportional to the pixel's
/// value and constant over each pixel; its [`Domain::EqualAreaSquare`] lets the harness
/// integrate that density exactly, pixel by pixel.
///
/// # Derivation
///
/// The map is equal-area, so every pixel covers the same solid angle, `4π/n²`, and
/// inside a pixel uniform in the square is uniform in solid angle. A [`CompactDistribution2D`]
/// over the pixel values therefore draws square points with density
/// `p_□ = L_xy / L̄` (`L̄` their mean), and the direction's density is
/// `p_ω = p_□ / 4π = L_xy / Φ` with `Φ = ∫ L dω = 4π L̄`: no `sin θ`, no correction per
/// row, unlike a lat-long map. The inverse is the map's inverse followed by the table's.
///
/// ```
/// use glam::{Vec2, Vec3};
/// use pathmath::sampling::{EqualAreaEnvironmentMap, Warp};
/// // 2 × 2: the pixel holding +x (right half of the square's middle row) is brightest.
/// let map = EqualAreaEnvironmentMap::new(&[1.0, 1.0, 1.0, 5.0], 2).unwrap();
/// let (w, pdf) = map.sample_with_pdf(Vec2::new(0.9, 0.9));
/// assert_eq!(map.pixel(w), (1, 1));
/// // Φ = 4π · mean(L) = 4π · 2, so that pixel's density is 5/(8π).
/// assert!((pdf - 5.0 / (8.0 * std::f32::consts::PI)).abs() < 1e-6 && map.pdf(w) == pdf);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct EqualAreaEnvironmentMap {
    table: CompactDistribution2D,
    size: usize,
    integral: f64,
}

impl EqualAreaEnvironmentMap {
    /// The map of the `size × size` image `luminance` (row-major, `luminance[y * size + x]`,
    /// each finite and ≥ 0). A map of zeros samples the sphere uniformly.
    ///
    /// # Errors
    ///
    /// [`DistributionError::Empty`], [`DistributionError::Shape`] when the length is not
    /// `size²`, [`DistributionError::InvalidPixel`] for a negative, NaN or infinite
    /// value (its column and row), [`DistributionError::TooLarge`] for a side above 2²³
    /// pixels.
    pub fn new(
        luminance: &[f32],
        size: usize,
    ) -> Result<EqualAreaEnvironmentMap, DistributionError> {
        // A table of zeros samples its square uniformly: here, the sphere.
        let table = CompactDistribution2D::new(luminance, size, size)
            .map_err(|e| super::environment::pixel_error(e, size))?;
        let integral = 4.0 * core::f64::consts::PI * table.integral();
        Ok(EqualAreaEnvironmentMap {
            table,
            size,
            integral,
        })
    }

    /// Bytes held by the map ([`CompactDistribution2D::bytes`]).
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.table.bytes()
    }

    /// The side of the square image, in pixels.
    #[must_use]
    pub fn size(&self) -> usize {
        self.size
    }

    /// `Φ = ∫ L dω` (in f64): `4π` times the mean pixel value.
    #[must_use]
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// The solid angle of every pixel, `4π/n²`.
    #[must_use]
    pub fn pixel_solid_angle(&self) -> f64 {
        4.0 * core::f64::consts::PI / (self.size * self.size) as f64
    }

    /// The pixel `(x, y)` that the direction `w` (any non-zero length) falls in: the one
    /// whose radiance a ray escaping along `w` sees.
    #[must_use]
    pub fn pixel(&self, w: Vec3) -> (usize, usize) {
        self.pixel_of(equal_area_sphere_to_square(w))
    }

    fn pixel_of(&self, p: Vec2) -> (usize, usize) {
        let n = self.size as f32;
        (
            ((p.x * n) as usize).min(self.size - 1),
            ((p.y * n) as usize).min(self.size - 1),
        )
    }
}

impl Warp for EqualAreaEnvironmentMap {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        self.sample_with_pdf(u).0
    }
    /// A direction and its density per solid angle, from one table walk.
    fn sample_with_pdf(&self, u: Vec2) -> (Vec3, f32) {
        let (p, pdf) = self.table.sample_with_pdf(u);
        let pixel = self.pixel_of(p);
        // As in `EnvironmentMap`: a direction that rounding carried into the neighbouring
        // pixel is pulled back towards this pixel's centre.
        let centre = (DVec2::new(pixel.0 as f64, pixel.1 as f64) + 0.5) / self.size as f64;
        let at = |q: DVec2| equal_area_square_to_sphere(q.as_vec2());
        let w = pulled_into_pixel(p.as_dvec2(), centre, at, |w| self.pixel(w) == pixel);
        (w, pdf * 0.25 * core::f32::consts::FRAC_1_PI)
    }
    /// `L_xy / Φ` on the pixel of `w`; 0 on black pixels and for a zero or NaN `w`.
    fn pdf(&self, w: Vec3) -> f32 {
        if !(w.is_finite() && w.length_squared() > 0.0) {
            return 0.0;
        }
        let (x, y) = self.pixel(w);
        let n = self.size as f32;
        self.table.pdf((Vec2::new(x as f32, y as f32) + 0.5) / n)
            * 0.25
            * core::f32::consts::FRAC_1_PI
    }
    /// `None` for a direction on a black pixel (which no `u` reaches).
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        if !(w.is_finite() && w.length_squared() > 0.0) {
            return None;
        }
        let p = equal_area_sphere_to_square(w);
        // The table's inverse needs the point in the pixel that `pdf` sees.
        let (x, y) = self.pixel_of(p);
        let n = self.size as f32;
        let inside = p.clamp(
            Vec2::new(x as f32, y as f32) / n,
            (Vec2::new(x as f32 + 1.0, y as f32 + 1.0) / n).map(f32::next_down),
        );
        self.table.invert(inside)
    }
    fn domain(&self) -> Domain {
        Domain::EqualAreaSquare {
            size: self.size as u32,
        }
    }
}
