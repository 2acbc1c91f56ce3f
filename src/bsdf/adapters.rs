//! BSDFs built from other BSDFs: a y-up frame adapted to z-up, a scaled BSDF.

use glam::{Vec2, Vec3};

use super::{Bsdf, BsdfError, BsdfSample};

/// A BSDF written for a **y-up** shading frame (the normal along +y, as in many
/// real-time codebases), adapted to this crate's z-up frame, so that
/// [`testing::verify_bsdf`](crate::testing::verify_bsdf) and a z-up renderer can use it
/// as it is. Directions are turned by the proper rotation `(x, y, z) ↦ (x, z, −y)` on the
/// way in and back on the way out; densities and values are unchanged by a rotation.
///
/// ```
/// use pathmath::bsdf::{Bsdf, BsdfSample, Lambertian, YUp};
/// use pathmath::glam::{Vec2, Vec3};
/// /// A user's Lambertian with its normal along +y.
/// struct Diffuse;
/// impl Bsdf for Diffuse {
///     fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 { if wo.y * wi.y > 0.0 { Vec3::splat(0.5 / std::f32::consts::PI) } else { Vec3::ZERO } }
///     fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 { if wo.y * wi.y > 0.0 { wi.y.abs() / std::f32::consts::PI } else { 0.0 } }
///     fn sample(&self, wo: Vec3, u: Vec2, _: f32) -> Option<BsdfSample> {
///         let w = pathmath::sampling::cosine_hemisphere(u);
///         let wi = Vec3::new(w.x, w.z * wo.y.signum(), -w.y);
///         (wo.y != 0.0 && w.z > 0.0).then(|| BsdfSample { wi, weight: Vec3::splat(0.5), pdf: w.z / std::f32::consts::PI, delta: false })
///     }
/// }
/// let z_up = YUp(Diffuse);
/// let (wo, wi) = (Vec3::new(0.6, 0.0, 0.8), Vec3::new(0.0, 0.6, 0.8));
/// assert_eq!(z_up.eval(wo, wi), Lambertian::new(Vec3::splat(0.5)).eval(wo, wi));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YUp<B>(pub B);

/// z-up to y-up: `(x, y, z) ↦ (x, z, −y)`.
#[inline]
fn to_y_up(w: Vec3) -> Vec3 {
    Vec3::new(w.x, w.z, -w.y)
}

/// y-up to z-up, the inverse rotation: `(x, y, z) ↦ (x, −z, y)`.
#[inline]
fn from_y_up(w: Vec3) -> Vec3 {
    Vec3::new(w.x, -w.z, w.y)
}

impl<B: Bsdf> Bsdf for YUp<B> {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        self.0.eval(to_y_up(wo), to_y_up(wi))
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        self.0.pdf(to_y_up(wo), to_y_up(wi))
    }
    fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        self.0.sample(to_y_up(wo), u, u_lobe).map(|s| BsdfSample {
            wi: from_y_up(s.wi),
            ..s
        })
    }
    fn eta(&self) -> f32 {
        self.0.eta()
    }
    fn is_delta(&self) -> bool {
        self.0.is_delta()
    }
    fn eval_importance(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        self.0.eval_importance(to_y_up(wo), to_y_up(wi))
    }
    fn sample_importance(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        self.0
            .sample_importance(to_y_up(wo), u, u_lobe)
            .map(|s| BsdfSample {
                wi: from_y_up(s.wi),
                ..s
            })
    }
}

/// A BSDF with every lobe scaled by a constant colour `scale` ∈ [0, 1]³: Mitsuba 3's
/// `specular_reflectance` / `specular_transmittance` factors, both at once (smallpt's
/// glass transmits and reflects 0.999 of the light). `eval` and every sample's weight are
/// multiplied by `scale`; the directions and densities are the BSDF's own.
///
/// ```
/// use pathmath::bsdf::{Bsdf, Dielectric, Scaled};
/// use pathmath::glam::{Vec2, Vec3};
/// let glass = Scaled::new(Dielectric::new(1.5), Vec3::splat(0.999));
/// let s = glass.sample(Vec3::Z, Vec2::splat(0.5), 0.01).unwrap(); // the reflection
/// assert_eq!(s.weight, Vec3::splat(0.999));
/// assert!(glass.is_delta());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scaled<B> {
    bsdf: B,
    scale: Vec3,
}

impl<B> Scaled<B> {
    /// `bsdf` with every lobe multiplied by `scale`, for a constant in code.
    ///
    /// # Panics
    ///
    /// As [`Scaled::try_new`] refuses, with its message.
    #[must_use]
    pub fn new(bsdf: B, scale: Vec3) -> Scaled<B> {
        Scaled::try_new(bsdf, scale).unwrap_or_else(|e| panic!("{e}"))
    }

    /// `bsdf` with every lobe multiplied by `scale`, for data (a scene file).
    ///
    /// # Errors
    ///
    /// [`BsdfError::Scale`] if a channel of `scale` is not in [0, 1] (NaN included): a
    /// scale above 1 would make energy.
    pub fn try_new(bsdf: B, scale: Vec3) -> Result<Scaled<B>, BsdfError> {
        if scale.cmpge(Vec3::ZERO).all() && scale.cmple(Vec3::ONE).all() {
            Ok(Scaled { bsdf, scale })
        } else {
            Err(BsdfError::Scale(scale))
        }
    }

    /// The BSDF that is scaled.
    #[must_use]
    pub fn bsdf(&self) -> &B {
        &self.bsdf
    }

    /// What every lobe is multiplied by.
    #[must_use]
    pub fn scale(&self) -> Vec3 {
        self.scale
    }
}

impl<B: Bsdf> Bsdf for Scaled<B> {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        self.bsdf.eval(wo, wi) * self.scale
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        self.bsdf.pdf(wo, wi)
    }
    fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        self.bsdf.sample(wo, u, u_lobe).map(|s| BsdfSample {
            weight: s.weight * self.scale,
            ..s
        })
    }
    fn eta(&self) -> f32 {
        self.bsdf.eta()
    }
    fn is_delta(&self) -> bool {
        self.bsdf.is_delta()
    }
    fn eval_importance(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        self.bsdf.eval_importance(wo, wi) * self.scale
    }
    fn sample_importance(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        self.bsdf
            .sample_importance(wo, u, u_lobe)
            .map(|s| BsdfSample {
                weight: s.weight * self.scale,
                ..s
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The adapter's two rotations are inverse to each other and keep the normal's
    /// meaning: y-up's +y is z-up's +z. A rotation that swapped two axes (an improper
    /// one) would fail the handedness check.
    #[test]
    fn y_up_turns_the_normal_and_back() {
        assert_eq!(to_y_up(Vec3::Z), Vec3::Y);
        for w in [Vec3::new(0.3, -0.5, 0.81), Vec3::X, Vec3::NEG_Z] {
            assert_eq!(from_y_up(to_y_up(w)), w);
        }
        assert_eq!(
            to_y_up(Vec3::X).cross(to_y_up(Vec3::Y)),
            to_y_up(Vec3::Z),
            "right-handed"
        );
    }
}
