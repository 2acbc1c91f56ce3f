//! The Trowbridge–Reitz (GGX) microfacet distribution and its visible-normal sampling
//! (Heitz 2018), in the local z-up frame; densities per unit **solid angle**.

use core::f32::consts::FRAC_1_PI;

use glam::{Vec2, Vec3};

use super::{Domain, Warp, azimuth_to_unit, safe_sqrt, sincos_turns};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use crate::vector::reflect;

/// The anisotropic Trowbridge–Reitz (GGX) distribution of microfacet normals, with
/// roughness `αx`, `αy` along the local x and y axes (the macro-normal is +z).
///
/// ```text
/// D(h) = 1 / (π αx αy (hx²/αx² + hy²/αy² + hz²)²)        (hz > 0; 0 otherwise)
/// ```
///
/// which is the familiar `1 / (π αx αy cos⁴θ (1 + tan²θ (cos²φ/αx² + sin²φ/αy²))²)`
/// multiplied out, with no `tan θ` to overflow at grazing normals. `D` is normalised so
/// that the projected microfacet area equals the macro-surface: `∫ D(h) cos θh dωh = 1`.
///
/// # Derivation of the visible-normal density
///
/// Seen from a direction `ωo`, a facet of normal `h` shows the projected area
/// `max(0, ωo · h)`, and only the fraction `G1(ωo)` of it is not hidden by other facets
/// (Smith's masking). Normalised by the macro-surface's projected area `cos θo`:
///
/// ```text
/// D_ωo(h) = G1(ωo) max(0, ωo · h) D(h) / cos θo,          ∫ D_ωo(h) dωh = 1.
/// ```
///
/// For GGX, `Λ(ω) = (√(1 + α²tan²θ) − 1)/2` with `α² tan² θ = (αx² ωx² + αy² ωy²)/ωz²`,
/// and `G1 = 1/(1 + Λ)`, so that
/// `G1(ω)/cos θ = 2 / (cos θ + √(cos²θ + αx² ωx² + αy² ωy²))`: finite at grazing
/// incidence, where `G1` and `cos θ` both vanish. [`TrowbridgeReitz::visible_normal_pdf`]
/// evaluates it in this form.
///
/// Source: Trowbridge & Reitz 1975; Walter et al. 2007 (GGX); Heitz 2014 ("Understanding
/// the Masking-Shadowing Function"); Heitz 2018 ("Sampling the GGX Distribution of
/// Visible Normals", JCGT 7(4)); pbrt-v4 §9.6.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrowbridgeReitz {
    alpha_x: f32,
    alpha_y: f32,
}

impl TrowbridgeReitz {
    /// The isotropic distribution with roughness `α` (`αx = αy = α`).
    ///
    /// # Panics
    ///
    /// If `α` is not finite or not > 0 (a perfectly smooth surface is a mirror: a delta
    /// distribution, not a density); [`TrowbridgeReitz::try_new`] returns the reason
    /// instead.
    #[must_use]
    #[track_caller]
    pub fn new(alpha: f32) -> TrowbridgeReitz {
        TrowbridgeReitz::try_new(alpha).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`TrowbridgeReitz::new`] for a roughness that comes from data (a scene file's).
    ///
    /// # Errors
    ///
    /// [`ParameterError`](super::ParameterError) unless `alpha` is finite and > 0.
    pub fn try_new(alpha: f32) -> Result<TrowbridgeReitz, super::ParameterError> {
        let alpha = super::parameter::Check {
            constructor: "TrowbridgeReitz::new",
        }
        .positive("roughness", alpha)?;
        Ok(TrowbridgeReitz {
            alpha_x: alpha,
            alpha_y: alpha,
        })
    }

    /// The anisotropic distribution with roughness `αx`, `αy`.
    ///
    /// # Panics
    ///
    /// If either is not finite or not > 0 ([`TrowbridgeReitz::try_anisotropic`] returns
    /// the reason instead).
    #[must_use]
    #[track_caller]
    pub fn anisotropic(alpha_x: f32, alpha_y: f32) -> TrowbridgeReitz {
        TrowbridgeReitz::try_anisotropic(alpha_x, alpha_y).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`TrowbridgeReitz::anisotropic`] for roughnesses that come from data.
    ///
    /// # Errors
    ///
    /// [`ParameterError`](super::ParameterError) naming `alpha_x` or `alpha_y` unless both
    /// are finite and > 0.
    pub fn try_anisotropic(
        alpha_x: f32,
        alpha_y: f32,
    ) -> Result<TrowbridgeReitz, super::ParameterError> {
        let check = super::parameter::Check {
            constructor: "TrowbridgeReitz::anisotropic",
        };
        check.positive("roughness alpha_x", alpha_x)?;
        check.positive("roughness alpha_y", alpha_y)?;
        Ok(TrowbridgeReitz { alpha_x, alpha_y })
    }

    /// `(αx, αy)`.
    #[must_use]
    pub fn alpha(&self) -> Vec2 {
        Vec2::new(self.alpha_x, self.alpha_y)
    }

    /// The normal distribution `D(h)` (per unit solid angle of `h`; not a pdf: it is
    /// `D(h) cos θh` that integrates to 1).
    #[inline]
    #[must_use]
    pub fn d(&self, h: Vec3) -> f32 {
        if h.z <= 0.0 {
            return 0.0;
        }
        let (x, y) = (h.x / self.alpha_x, h.y / self.alpha_y);
        let s = x * x + y * y + h.z * h.z;
        FRAC_1_PI / (self.alpha_x * self.alpha_y * s * s)
    }

    /// `√(αx² ωx² + αy² ωy²)`: `α tan θ · cos θ` of the direction `w`.
    #[inline]
    fn alpha_sin(&self, w: Vec3) -> f32 {
        Vec2::new(self.alpha_x * w.x, self.alpha_y * w.y).length()
    }

    /// Smith's auxiliary function `Λ(ω) = (√(1 + α²tan²θ) − 1)/2`, evaluated as
    /// `a² / (2 |cos θ| (|cos θ| + √(cos²θ + a²)))`, `a² = αx² ωx² + αy² ωy²`, which
    /// has no cancellation near the normal. `+∞` at `cos θ = 0`.
    #[inline]
    #[must_use]
    pub fn lambda(&self, w: Vec3) -> f32 {
        let a = self.alpha_sin(w);
        let c = w.z.abs();
        let r = Vec2::new(c, a).length();
        if c == 0.0 {
            return f32::INFINITY;
        }
        a * a / (2.0 * c * (c + r))
    }

    /// Smith's masking function `G1(ω) = 1/(1 + Λ(ω))` ∈ [0, 1].
    #[inline]
    #[must_use]
    pub fn g1(&self, w: Vec3) -> f32 {
        let c = w.z.abs();
        let r = Vec2::new(c, self.alpha_sin(w)).length();
        if r == 0.0 { 0.0 } else { 2.0 * c / (c + r) }
    }

    /// `G1(ω) / |cos θ|` = `2 / (|cos θ| + √(cos²θ + αx² ωx² + αy² ωy²))`, finite for
    /// every unit `ω` (`2/α` at grazing incidence, isotropic case).
    #[inline]
    #[must_use]
    pub fn g1_over_cos(&self, w: Vec3) -> f32 {
        let c = w.z.abs();
        2.0 / (c + Vec2::new(c, self.alpha_sin(w)).length())
    }

    /// The height-correlated masking-shadowing function
    /// `G2(ωo, ωi) = 1/(1 + Λ(ωo) + Λ(ωi))` (Heitz 2014, eq. 99).
    #[inline]
    #[must_use]
    pub fn g2(&self, wo: Vec3, wi: Vec3) -> f32 {
        1.0 / (1.0 + self.lambda(wo) + self.lambda(wi))
    }

    /// A microfacet normal `h` distributed by the visible-normal density `D_ωo(h)`, by
    /// Heitz's (2018) construction.
    ///
    /// # Derivation
    ///
    /// Stretching the surface by `(1/αx, 1/αy, 1)` turns the GGX microsurface into the
    /// hemisphere of radius 1 (GGX *is* the distribution of normals of a stretched
    /// ellipsoid). On a hemisphere the visible normals seen from `ωh` (the stretched
    /// `ωo`) are distributed like the orthographic projection: uniform on the disk
    /// perpendicular to `ωh` — over the full disk for the front half, and over a half
    /// disk scaled by `(1 + ωh.z)/2` for the part of the back facing `ωh`. So: sample
    /// the unit disk uniformly (polar map, `r = √u₀`), squeeze its second coordinate
    /// `t₂ ← (1 − s)√(1 − t₁²) + s t₂` with `s = (1 + ωh.z)/2`, lift it onto the
    /// hemisphere around `ωh`, and un-stretch the normal by `(αx, αy, 1)`. Every step
    /// is a bijection, so [`TrowbridgeReitz::invert_visible_normal`] runs them backwards.
    ///
    /// # Preconditions
    ///
    /// `wo` unit length with `wo.z ≥ 0` (flip the frame for directions below the
    /// macro-surface); `debug_assert!`ed. Grazing `wo.z = 0` is legal. A `u` outside
    /// `[0, 1]²` is clamped into it (NaN to 0), as every warp's.
    #[must_use]
    pub fn sample_visible_normal(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let u = super::unit_square(u);
        let (wh, t1v, t2v) = self.visible_frame(wo);
        // The disk's rim (u₀ = 1) lifts to the silhouette, where wo·h = 0 and the density
        // is 0: r < 1 keeps the sample off it (only u₀ within 2⁻²⁴ of 1 moves).
        let r = u.x.min(1.0 - f32::EPSILON / 2.0).sqrt();
        let (sp, cp) = sincos_turns(u.y);
        let t1 = r * cp;
        let s = 0.5 * (1.0 + wh.z);
        let t2 = (1.0 - s) * safe_sqrt(1.0 - t1 * t1) + s * (r * sp);
        let nh = t1 * t1v + t2 * t2v + safe_sqrt(1.0 - t1 * t1 - t2 * t2) * wh;
        let h = Vec3::new(self.alpha_x * nh.x, self.alpha_y * nh.y, nh.z.max(0.0)).normalize();
        // Un-stretching rounds: at grazing `wo` and small α a normal next to the
        // silhouette can come out with wo·h ≤ 0 or h.z = 0, where the density is 0. Pull
        // such a normal towards (wo + z)/|wo + z|, which is visible (two comparisons for
        // every sample; only these move).
        if wo.dot(h) > 0.0 && h.z > 0.0 {
            return h;
        }
        let inside = (wo + Vec3::Z).normalize().as_dvec3();
        super::pull_inside(h.as_dvec3(), inside, |v| {
            self.visible_normal_pdf(wo, v) > 0.0
        })
    }

    /// The stretched view direction `ωh` and the orthonormal pair `(T1, T2)` spanning the
    /// disk perpendicular to it, `T1` horizontal.
    #[inline]
    fn visible_frame(&self, wo: Vec3) -> (Vec3, Vec3, Vec3) {
        debug_assert!(
            crate::vector::is_unit(wo),
            "TrowbridgeReitz: wo must be unit length, |wo| = {}",
            wo.length()
        );
        debug_assert!(
            wo.z >= 0.0,
            "TrowbridgeReitz: wo must be above the macro-surface (wo.z = {} < 0)",
            wo.z
        );
        let wh = Vec3::new(self.alpha_x * wo.x, self.alpha_y * wo.y, wo.z.max(0.0)).normalize();
        let len2 = wh.x * wh.x + wh.y * wh.y;
        let t1 = if len2 > 0.0 {
            Vec3::new(-wh.y, wh.x, 0.0) / len2.sqrt()
        } else {
            Vec3::X
        };
        (wh, t1, wh.cross(t1))
    }

    /// The visible-normal density `D_ωo(h) = G1(ωo)/cos θo · max(0, ωo · h) · D(h)`
    /// per unit solid angle of `h`; 0 for back-facing or below-surface normals.
    #[inline]
    #[must_use]
    pub fn visible_normal_pdf(&self, wo: Vec3, h: Vec3) -> f32 {
        let cos = wo.dot(h);
        if cos <= 0.0 || h.z <= 0.0 {
            return 0.0;
        }
        self.g1_over_cos(wo) * cos * self.d(h)
    }

    /// Inverse of [`TrowbridgeReitz::sample_visible_normal`]; `None` for a normal that is
    /// not visible from `wo` (`ωo · h ≤ 0` or `h.z ≤ 0`), where the density is 0.
    #[must_use]
    pub fn invert_visible_normal(&self, wo: Vec3, h: Vec3) -> Option<Vec2> {
        if wo.dot(h) <= 0.0 || h.z <= 0.0 {
            return None;
        }
        let (wh, t1v, t2v) = self.visible_frame(wo);
        let nh = Vec3::new(h.x / self.alpha_x, h.y / self.alpha_y, h.z).normalize();
        let t1 = nh.dot(t1v);
        let s = 0.5 * (1.0 + wh.z);
        let t2 = (nh.dot(t2v) - (1.0 - s) * safe_sqrt(1.0 - t1 * t1)) / s;
        let r2 = (t1 * t1 + t2 * t2).min(1.0);
        Some(Vec2::new(r2, azimuth_to_unit(t2.atan2(t1))))
    }

    /// A reflected direction `ωi = 2(ωo·h)h − ωo` for a visible normal `h` sampled from
    /// `D_ωo`. Its density per unit solid angle of `ωi` is
    /// [`TrowbridgeReitz::reflection_pdf`]. `ωi` may point below the surface (the
    /// renderer then has no contribution); the density still integrates to 1 over the
    /// whole sphere.
    #[inline]
    #[must_use]
    pub fn sample_reflection(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let h = self.sample_visible_normal(wo, u);
        let wi = reflect(-wo, h).normalize();
        // At grazing `wo` a facet on the edge of visibility can reflect to a direction
        // whose recomputed half vector rounds to invisible (density 0): pull it towards
        // +z until its density is positive (only such samples move). +z is the
        // reflection of `wo` about (wo + z)/|wo + z|, a visible normal for every `wo`
        // above the surface, grazing included (where the mirror direction is not).
        if self.reflection_pdf(wo, wi) > 0.0 {
            return wi;
        }
        super::pull_inside(wi.as_dvec3(), glam::DVec3::Z, |v| {
            self.reflection_pdf(wo, v) > 0.0
        })
    }

    /// `p(ωi) = D_ωo(h) / (4 ωo·h)` with `h = (ωo + ωi)/|ωo + ωi|`.
    ///
    /// # Derivation
    ///
    /// Reflection maps `h` to `ωi` doubling its angle from `ωo`: a cone of half-angle
    /// `dθ` around `h` becomes one of `2dθ`, and the azimuthal circle of radius
    /// `sin θh'` (θh' measured from `ωo`) becomes one of radius `sin 2θh'`, so
    /// `dωi/dωh = 2 sin 2θh' / sin θh' = 4 cos θh' = 4 ωo·h` (Walter et al. 2007, eq. 14).
    /// Since `D_ωo` holds the factor `ωo·h`, `p(ωi) = G1(ωo)/cos θo · D(h)/4`.
    #[inline]
    #[must_use]
    pub fn reflection_pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let h = wo + wi;
        let len = h.length();
        if !(len > 0.0) {
            return 0.0;
        }
        let h = h / len;
        if wo.dot(h) <= 0.0 || h.z <= 0.0 {
            return 0.0;
        }
        0.25 * self.g1_over_cos(wo) * self.d(h)
    }

    /// Inverse of [`TrowbridgeReitz::sample_reflection`]: the `u` of the half vector.
    #[must_use]
    pub fn invert_reflection(&self, wo: Vec3, wi: Vec3) -> Option<Vec2> {
        let h = (wo + wi).try_normalize()?;
        self.invert_visible_normal(wo, h)
    }

    /// Where the harness should look: a cap about +z holding most of `D`'s mass.
    /// `D(h) cos θh dωh` has the CDF `t/(1 + t)` in `t = tan²θh/α²`, so the cap
    /// `1 − cos θ ≤ 8α²` (`t ≈ 16`) holds ≈ 94 % of it; the heavy tail goes to the
    /// coarse bins. (Visible normals tilt towards `ωo` by at most the lobe's width.) For
    /// anisotropic roughness `α² = αx αy`: the cap must stay small enough for its rows of
    /// equal `1 − cos θ` to resolve the narrow direction near the pole.
    fn cap(&self, scale: f32, limit: f32) -> f32 {
        (scale * self.alpha_x * self.alpha_y).min(limit)
    }
}

/// Visible-normal sampling of a [`TrowbridgeReitz`] distribution from a fixed `ωo`, as
/// a [`Warp`]: points are microfacet normals `h`, density `D_ωo(h)` per solid angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VisibleNormals {
    /// The distribution.
    pub distribution: TrowbridgeReitz,
    /// The direction towards the viewer (unit, `wo.z ≥ 0`).
    pub wo: Vec3,
}

impl Warp for VisibleNormals {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        self.distribution.sample_visible_normal(self.wo, u)
    }
    fn pdf(&self, h: Vec3) -> f32 {
        self.distribution.visible_normal_pdf(self.wo, h)
    }
    fn invert(&self, h: Vec3) -> Option<Vec2> {
        self.distribution.invert_visible_normal(self.wo, h)
    }
    fn domain(&self) -> Domain {
        Domain::Cap {
            axis: Vec3::Z,
            one_minus_cos: self.distribution.cap(8.0, 1.0),
        }
    }
}

/// Reflected directions `ωi` from visible-normal sampling, as a [`Warp`]: the glossy
/// BRDF's importance sampling, density [`TrowbridgeReitz::reflection_pdf`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VisibleReflection {
    /// The distribution.
    pub distribution: TrowbridgeReitz,
    /// The direction towards the viewer (unit, `wo.z ≥ 0`).
    pub wo: Vec3,
}

impl Warp for VisibleReflection {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        self.distribution.sample_reflection(self.wo, u)
    }
    fn pdf(&self, wi: Vec3) -> f32 {
        self.distribution.reflection_pdf(self.wo, wi)
    }
    fn invert(&self, wi: Vec3) -> Option<Vec2> {
        self.distribution.invert_reflection(self.wo, wi)
    }
    fn domain(&self) -> Domain {
        // About the mirror direction; reflection doubles angles, so 4× the normals' cap.
        let mirror = Vec3::new(-self.wo.x, -self.wo.y, self.wo.z);
        Domain::Cap {
            axis: mirror,
            one_minus_cos: self.distribution.cap(32.0, 2.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::PI;

    #[test]
    fn small_identities() {
        let d = TrowbridgeReitz::new(0.3);
        // D(z) = 1/(π α²); G1(z) = 1; Λ(z) = 0; grazing: G1/cos = 2/α.
        assert!((d.d(Vec3::Z) - 1.0 / (PI * 0.09)).abs() < 1e-5);
        assert_eq!(d.g1(Vec3::Z), 1.0);
        assert_eq!(d.lambda(Vec3::Z), 0.0);
        assert!((d.g1_over_cos(Vec3::X) - 2.0 / 0.3).abs() < 1e-5);
        assert_eq!(d.g1(Vec3::X), 0.0);
        assert_eq!(d.d(Vec3::new(0.6, 0.0, -0.8)), 0.0);
        // Normal incidence, u = 0: the disk's centre lifts to the macro-normal.
        assert_eq!(d.sample_visible_normal(Vec3::Z, Vec2::ZERO), Vec3::Z);
        // G1 against its textbook form 1/(1 + Λ), away from the axis.
        let w = Vec3::new(0.6, 0.0, 0.8);
        assert!((d.g1(w) - 1.0 / (1.0 + d.lambda(w))).abs() < 1e-6);
        let tan2 = (0.6f32 / 0.8).powi(2);
        assert!((d.lambda(w) - 0.5 * ((1.0 + 0.09 * tan2).sqrt() - 1.0)).abs() < 1e-6);
    }

    #[test]
    #[should_panic(expected = "roughness must be finite and > 0")]
    fn zero_roughness_is_rejected() {
        let _ = TrowbridgeReitz::new(0.0);
    }
}
