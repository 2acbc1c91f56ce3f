//! The Lambertian reflector.

use core::f32::consts::FRAC_1_PI;

use glam::{Vec2, Vec3};

use super::{Bsdf, BsdfError, BsdfSample, check_reflectance, finite, sample_arguments, upper};
use crate::sampling::cosine_hemisphere;

/// The Lambertian (perfectly diffuse) reflector: `f = ρ/π` on `wo`'s side, sampled by
/// the cosine-weighted hemisphere.
///
/// # Derivation
///
/// Radiance reflected equally in every direction is `L_o = f E` for irradiance
/// `E = ∫ L_i cos θi dωi`; the albedo `∫ f cos θi dωi = f π` is the fraction of the
/// incident power reflected, so `f = ρ/π` for a reflectance ρ ≤ 1. Cosine sampling
/// (`pdf = cos θi/π`, [`cosine_hemisphere`]) makes the weight `f cos θi / pdf = ρ`
/// exactly: every sample carries the same energy. Reciprocal trivially (`f` is constant).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lambertian {
    reflectance: Vec3,
}

impl Lambertian {
    /// A Lambertian reflector with reflectance ρ per channel, for a constant in code.
    ///
    /// # Panics
    ///
    /// As [`Lambertian::try_new`] refuses, with its message.
    #[must_use]
    pub fn new(reflectance: Vec3) -> Lambertian {
        Lambertian::try_new(reflectance).unwrap_or_else(|e| panic!("{e}"))
    }

    /// A Lambertian reflector with reflectance ρ per channel, for data (a scene file).
    ///
    /// # Errors
    ///
    /// [`BsdfError::Reflectance`] if a channel is negative or not finite. (ρ > 1 is
    /// accepted — it makes energy — and
    /// [`testing::verify_bsdf`](crate::testing::verify_bsdf) rejects it.)
    pub fn try_new(reflectance: Vec3) -> Result<Lambertian, BsdfError> {
        Ok(Lambertian {
            reflectance: check_reflectance("Lambertian", reflectance)?,
        })
    }

    /// ρ.
    #[must_use]
    pub fn reflectance(&self) -> Vec3 {
        self.reflectance
    }
}

impl Bsdf for Lambertian {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if finite(wo, wi) && wo.z * wi.z > 0.0 {
            self.reflectance * FRAC_1_PI
        } else {
            Vec3::ZERO
        }
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if finite(wo, wi) && wo.z * wi.z > 0.0 {
            wi.z.abs() * FRAC_1_PI
        } else {
            0.0
        }
    }
    fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        let (u, _) = sample_arguments(wo, u, u_lobe)?;
        let (_, sign) = upper(wo);
        let w = cosine_hemisphere(u);
        // The disk's rim lifts to z = 0: a direction in the tangent plane carries nothing.
        (w.z > 0.0).then(|| BsdfSample {
            wi: w * Vec3::new(1.0, 1.0, sign),
            weight: self.reflectance,
            pdf: w.z * FRAC_1_PI,
            delta: false,
        })
    }
}
