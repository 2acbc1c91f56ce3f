//! The environment: light from infinitely far away, an RGB lat-long image.

use alloc::{vec, vec::Vec};

use glam::{Vec2, Vec3};

use crate::frame::Frame;
use crate::sampling::{DistributionError, Domain, EnvironmentMap, Warp};

/// Rec. 709 (sRGB primaries) luminance `0.2126 R + 0.7152 G + 0.0722 B`: the weight by
/// which [`EnvironmentLight`] samples a colour. Every coefficient is positive, so a colour
/// of non-negative channels has luminance 0 only if it is black.
#[must_use]
pub fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// A direction towards the environment, the radiance arriving along it, and its density
/// per solid angle (> 0 and finite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvironmentSample {
    /// The unit direction, in the world.
    pub wi: Vec3,
    /// The RGB radiance arriving from `wi` (its pixel's value).
    pub radiance: Vec3,
    /// The density of `wi` per solid angle.
    pub pdf: f32,
}

/// An environment light: RGB radiance arriving from every direction, a lat-long image
/// (the conventions of [`EnvironmentMap`]: z up, row 0 at the zenith) placed in the world
/// by a [`Frame`] whose normal is the map's zenith and whose tangent is its `φ = 0`.
///
/// A renderer asks it two things. **Light sampling** ([`EnvironmentLight::sample`]): a
/// direction drawn with density proportional to the pixel's luminance ([`luminance`]), by
/// the map's table in the map's frame, turned into the world. **An escaped ray**
/// ([`EnvironmentLight::radiance_and_pdf`]): the radiance of the pixel it points at, and
/// the density with which light sampling would have drawn it, for the MIS weight. The two
/// agree because both are computed from the world direction by one inverse rotation:
/// `pdf(wi) = p_map(F⁻¹ wi)`, and a rotation keeps solid angle, so that is the density
/// of `wi = F ω` when ω has the map's density `p_map`.
///
/// The density is positive wherever the radiance is (a colour of non-negative channels
/// with luminance 0 is black), so light sampling alone is unbiased; it is proportional to
/// the luminance, not to each channel, so a saturated colour costs variance, never bias.
///
/// ```
/// use pathmath::frame::Frame;
/// use pathmath::glam::{Vec2, Vec3};
/// use pathmath::light::EnvironmentLight;
///
/// // A 2 × 1 sky: the half φ ∈ [0, π) is red, the other half grey; the map's zenith is
/// // the world's +y.
/// let sky = vec![Vec3::new(1.0, 0.0, 0.0), Vec3::splat(0.5)];
/// let light = EnvironmentLight::new(sky, 2, 1, Frame::from_normal_tangent(Vec3::Y, Vec3::Z)).unwrap();
/// let s = light.sample(Vec2::new(0.25, 0.5)).unwrap();
/// // The sample's density and radiance are what an escaped ray along it would see.
/// assert_eq!(light.radiance_and_pdf(s.wi), (s.radiance, s.pdf));
/// // Φ = Σ luminance · ΔΩ: 0.2126 · 2π + 0.5 · 2π; each half has density luminance / Φ.
/// let phi = (0.2126 + 0.5) * std::f32::consts::TAU;
/// // The map's φ = 0 is the world's +z and its φ = π/2 the world's +x (y × z): red.
/// let red = light.radiance_and_pdf(Vec3::new(1.0, 0.2, 0.3));
/// assert!(red.0 == Vec3::new(1.0, 0.0, 0.0) && (red.1 * phi / 0.2126 - 1.0).abs() < 1e-5);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentLight {
    map: EnvironmentMap,
    radiance: Vec<Vec3>,
    frame: Frame,
}

impl EnvironmentLight {
    /// The light of the `width × height` RGB image `radiance` (row-major,
    /// `radiance[y * width + x]`, every channel finite and ≥ 0), its zenith and `φ = 0`
    /// the normal and tangent of `frame`.
    ///
    /// # Errors
    ///
    /// Those of [`EnvironmentMap::new`]: [`DistributionError::Empty`],
    /// [`DistributionError::Shape`], [`DistributionError::InvalidPixel`] for a pixel
    /// with a negative, NaN or infinite channel (its column and row),
    /// [`DistributionError::TooLarge`].
    pub fn new(
        radiance: Vec<Vec3>,
        width: usize,
        height: usize,
        frame: Frame,
    ) -> Result<EnvironmentLight, DistributionError> {
        if radiance.is_empty() {
            return Err(DistributionError::Empty);
        }
        if width == 0 || height == 0 || radiance.len() != width.saturating_mul(height) {
            return Err(DistributionError::Shape {
                len: radiance.len(),
                width,
                height,
            });
        }
        if let Some(k) = radiance
            .iter()
            .position(|c| !(c.is_finite() && c.min_element() >= 0.0))
        {
            return Err(DistributionError::InvalidPixel {
                x: k % width,
                y: k / width,
            });
        }
        let map =
            EnvironmentMap::from_fn(width, height, |x, y| luminance(radiance[y * width + x]))?;
        Ok(EnvironmentLight {
            map,
            radiance,
            frame,
        })
    }

    /// A constant environment, `radiance` from every direction: the white furnace's light.
    ///
    /// # Errors
    ///
    /// [`DistributionError::InvalidPixel`] `{ x: 0, y: 0 }` for a negative, NaN or
    /// infinite channel (the constant sky is a map of one pixel).
    pub fn constant(radiance: Vec3) -> Result<EnvironmentLight, DistributionError> {
        EnvironmentLight::new(vec![radiance], 1, 1, Frame::from_normal(Vec3::Z))
    }

    /// The map behind the light, in its own frame.
    #[must_use]
    pub fn map(&self) -> &EnvironmentMap {
        &self.map
    }

    /// The frame that places the map in the world.
    #[must_use]
    pub fn frame(&self) -> Frame {
        self.frame
    }

    /// Bytes held: the RGB image and the map's table.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.radiance.capacity() * core::mem::size_of::<Vec3>() + self.map.bytes()
    }

    /// A direction for `u ∈ [0, 1]²`, its radiance and its density; `None` only if its
    /// density is 0 (a rounded direction on a black pixel's edge; no `u` of a map with a
    /// bright pixel gives one in practice).
    #[must_use]
    pub fn sample(&self, u: Vec2) -> Option<EnvironmentSample> {
        let wi = self.frame.to_world(self.map.sample(u)).normalize();
        let (radiance, pdf) = self.radiance_and_pdf(wi);
        (pdf > 0.0).then_some(EnvironmentSample { wi, radiance, pdf })
    }

    /// The radiance arriving from the world direction `wi` (any non-zero length) and the
    /// density with which [`EnvironmentLight::sample`] returns it: what a ray that escapes
    /// the scene along `wi` sees, and its light-sampling density for MIS. `(0, 0)` for a
    /// zero or non-finite `wi`.
    #[must_use]
    pub fn radiance_and_pdf(&self, wi: Vec3) -> (Vec3, f32) {
        if !(wi.is_finite() && wi.length_squared() > 0.0) {
            return (Vec3::ZERO, 0.0);
        }
        let (x, y) = self.map.pixel(self.frame.to_local(wi));
        (
            self.radiance[y * self.map.size().0 + x],
            self.map.pixel_pdf(x, y),
        )
    }
}

impl Warp for EnvironmentLight {
    type Point = Vec3;
    /// The direction of [`EnvironmentLight::sample`] (the density-0 case included).
    fn sample(&self, u: Vec2) -> Vec3 {
        self.frame.to_world(self.map.sample(u)).normalize()
    }
    fn pdf(&self, wi: Vec3) -> f32 {
        self.radiance_and_pdf(wi).1
    }
    fn invert(&self, wi: Vec3) -> Option<Vec2> {
        self.map.invert(self.frame.to_local(wi))
    }
    fn domain(&self) -> Domain {
        Domain::Sphere
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_skies_are_refused() {
        let f = Frame::from_normal(Vec3::Z);
        assert_eq!(
            EnvironmentLight::new(vec![], 0, 0, f),
            Err(DistributionError::Empty)
        );
        assert_eq!(
            EnvironmentLight::new(vec![Vec3::ONE; 3], 2, 2, f),
            Err(DistributionError::Shape {
                len: 3,
                width: 2,
                height: 2
            })
        );
        // A negative red channel whose luminance is still positive is refused too.
        let bad = vec![Vec3::ONE, Vec3::new(-0.1, 1.0, 1.0)];
        assert_eq!(
            EnvironmentLight::new(bad, 2, 1, f),
            Err(DistributionError::InvalidPixel { x: 1, y: 0 })
        );
        assert_eq!(
            EnvironmentLight::constant(Vec3::new(0.0, f32::NAN, 0.0)),
            Err(DistributionError::InvalidPixel { x: 0, y: 0 })
        );
        let c = EnvironmentLight::constant(Vec3::splat(2.0)).unwrap();
        assert_eq!(c.radiance_and_pdf(Vec3::ZERO), (Vec3::ZERO, 0.0));
        assert_eq!(c.radiance_and_pdf(Vec3::NAN), (Vec3::ZERO, 0.0));
        // A constant sky is sampled uniformly: 1/(4π) to the table's fixed point (10⁻⁶).
        let (l, pdf) = c.radiance_and_pdf(Vec3::new(0.3, -2.0, 0.1));
        assert!(
            l == Vec3::splat(2.0) && (pdf * 4.0 * core::f32::consts::PI - 1.0).abs() < 1e-6,
            "{pdf}"
        );
    }
}
