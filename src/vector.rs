//! §1.1 — Vector algebra: reflection, refraction (Snell's law, total internal
//! reflection) and Fresnel reflectance.
//!
//! The dot and cross products themselves are glam's (`Vec3::dot`, `Vec3::cross`);
//! their derivations (law of cosines, orientation of the cross product) are in the
//! book's chapter 1.1. This module holds what a path tracer builds on them.
//!
//! # Conventions
//!
//! Every function follows the seed notes and GLSL:
//!
//! * `v` is the **incident** direction and points **toward** the surface;
//! * `n` is the unit normal on the side `v` comes from, so `v · n ≤ 0`;
//! * `eta = n1 / n2`, the index of refraction of the side `v` travels in over the
//!   index of the side it enters;
//! * directions that must be unit length are checked with `debug_assert!`.
//!
//! ```
//! use glam::Vec3;
//! use pathmath::vector::{reflect, refract, fresnel_dielectric};
//!
//! let n = Vec3::Z;
//! let v = Vec3::new(1.0, 0.0, -1.0).normalize(); // 45° toward the surface
//! let r = reflect(v, n);
//! assert!((r - Vec3::new(v.x, v.y, -v.z)).length() < 1e-6);
//!
//! // Air to glass bends toward the normal; glass to air at 45° is past the critical angle.
//! let t = refract(v, n, 1.0 / 1.5).unwrap();
//! assert!(t.z < 0.0 && t.x < v.x);
//! assert!(refract(v, n, 1.5).is_none());
//! assert_eq!(fresnel_dielectric(v.dot(-n), 1.5), 1.0);
//! ```

#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use glam::Vec3;

/// Tolerance for the unit-length preconditions of this module's `debug_assert!`s.
///
/// `Vec3::normalize` in f32 returns a vector whose length is 1 within a few ulps
/// (2⁻²³ ≈ 1.2e-7 each), and a unit vector that went through a rotation or a
/// frame change keeps its length within ~10 ulps. 1e-4 admits all of those and
/// still rejects a vector that was never normalised.
pub(crate) const UNIT_TOLERANCE: f32 = 1e-4;

pub(crate) fn is_unit(v: Vec3) -> bool {
    (v.length_squared() - 1.0).abs() <= 2.0 * UNIT_TOLERANCE
}

/// Mirror reflection of `v` about the plane with unit normal `n`:
/// `r = v − 2 (v · n) n`.
///
/// # Derivation
///
/// Split `v` into its part along the normal, `(v · n) n`, and the tangential rest,
/// `v − (v · n) n`. A mirror keeps the tangential part and flips the normal part:
/// `r = [v − (v · n) n] − (v · n) n = v − 2 (v · n) n`. The map is a Householder
/// reflection `I − 2 n nᵀ`: orthogonal (it keeps lengths and angles), symmetric, and
/// its own inverse, so `reflect(reflect(v, n), n) == v`. It needs `|n| = 1`; with
/// `|n|² = s` it would subtract `2s` times the normal part instead of twice.
///
/// `v` may point toward or away from the surface and need not be unit length; `r`
/// has the same length as `v` and makes the same angle with the plane.
///
/// # Preconditions
///
/// `n` is unit length (`debug_assert!`ed). A non-finite input gives a non-finite output.
#[inline]
#[must_use]
pub fn reflect(v: Vec3, n: Vec3) -> Vec3 {
    debug_assert!(
        is_unit(n),
        "reflect: n must be unit length, |n| = {}",
        n.length()
    );
    v - 2.0 * v.dot(n) * n
}

/// Refraction of the unit direction `v` through a surface with unit normal `n`, by
/// Snell's law `n1 sin θ1 = n2 sin θ2`; `None` on total internal reflection.
///
/// Conventions as in GLSL's `refract`: `v` points **toward** the surface, `n` faces
/// against it (`v · n ≤ 0`), and `eta = n1 / n2`.
///
/// # Derivation
///
/// Write `cos θ1 = −v · n`. The tangential part of `v` is `v + cos θ1 n`, of length
/// `sin θ1`. Snell's law scales the tangential part by `eta`:
/// `t∥ = eta (v + cos θ1 n)`, of length `sin θ2 = eta sin θ1`. The refracted ray goes
/// on through the surface, so its normal part is `t⊥ = −cos θ2 n` with
/// `cos θ2 = √(1 − sin² θ2) = √k`, where
///
/// `k = 1 − eta² (1 − (n · v)²)`.
///
/// Hence `t = eta v + (eta cos θ1 − √k) n`, which is GLSL's
/// `eta v − (eta (n · v) + √k) n`. When `k < 0`, `sin θ2` would exceed 1: no
/// transmitted ray exists and all light is reflected (total internal reflection).
/// That can only happen when `eta > 1` (from the denser medium), beyond the critical
/// angle `sin θc = 1 / eta`. `t` lies in the plane of `v` and `n`, and is unit
/// length because `|t∥|² + |t⊥|² = sin² θ2 + cos² θ2`.
///
/// The test for total internal reflection is exactly `k < 0` in f32, the same
/// expression as the seed notes; at `k = 0` (the critical angle) the result is the
/// grazing direction along the surface.
///
/// # Preconditions
///
/// `v` and `n` unit length and `eta > 0` finite (`debug_assert!`ed). `v · n > 0` (the
/// normal on the wrong side) is outside the domain: GLSL returns a meaningless
/// vector there, and so does this function; flip `n` (and invert `eta`) first.
#[inline]
#[must_use]
pub fn refract(v: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    debug_assert!(
        is_unit(v),
        "refract: v must be unit length, |v| = {}",
        v.length()
    );
    debug_assert!(
        is_unit(n),
        "refract: n must be unit length, |n| = {}",
        n.length()
    );
    debug_assert!(
        eta > 0.0 && eta.is_finite(),
        "refract: eta must be positive and finite, got {eta}"
    );
    let n_dot_v = n.dot(v);
    let k = 1.0 - eta * eta * (1.0 - n_dot_v * n_dot_v);
    if k < 0.0 {
        return None;
    }
    Some(eta * v - (eta * n_dot_v + k.sqrt()) * n)
}

/// Unpolarised Fresnel reflectance of a smooth dielectric interface: the fraction of
/// light reflected for an angle of incidence with cosine `cos_theta_i`, with
/// `eta = n1 / n2` as in [`refract`]. Returns 1 under total internal reflection.
///
/// # Derivation
///
/// Maxwell's equations at the interface give the amplitude reflection coefficients
/// for light polarised perpendicular (s) and parallel (p) to the plane of incidence:
///
/// `r_s = (n1 cos θi − n2 cos θt) / (n1 cos θi + n2 cos θt)`,
/// `r_p = (n2 cos θi − n1 cos θt) / (n2 cos θi + n1 cos θt)`.
///
/// Dividing by `n2`: `r_s = (eta cos θi − cos θt) / (eta cos θi + cos θt)` and
/// `r_p = (cos θi − eta cos θt) / (cos θi + eta cos θt)`, with `cos θt` from Snell's
/// law, `sin² θt = eta² (1 − cos² θi)`. Unpolarised light carries equal power in
/// both, so `R = (r_s² + r_p²) / 2`. At normal incidence both reduce to
/// `R0 = ((n1 − n2) / (n1 + n2))²`; at grazing incidence (`cos θi = 0`) `r_s = r_p = −1`
/// and `R = 1`. The transmittance is `1 − R` (energy conservation).
///
/// `cos_theta_i` is clamped to `[−1, 1]`. A negative cosine means the light arrives
/// from the other side of the interface: the function then uses `|cos θi|` and
/// `1 / eta`, so `fresnel_dielectric(−c, eta) == fresnel_dielectric(c, 1 / eta)`.
///
/// # Preconditions
///
/// `eta > 0` finite (`debug_assert!`ed). A NaN cosine gives NaN.
#[inline]
#[must_use]
pub fn fresnel_dielectric(cos_theta_i: f32, eta: f32) -> f32 {
    let (r_s, r_p) = fresnel_dielectric_polarized(cos_theta_i, eta);
    0.5 * (r_s + r_p)
}

/// The s- and p-polarised reflectances `(R_s, R_p) = (r_s², r_p²)` of
/// [`fresnel_dielectric`], which returns their mean. Same conventions; both are 1 under
/// total internal reflection. `R_p` vanishes at Brewster's angle ([`brewster_angle`]).
#[inline]
#[must_use]
pub fn fresnel_dielectric_polarized(cos_theta_i: f32, eta: f32) -> (f32, f32) {
    debug_assert!(
        eta > 0.0 && eta.is_finite(),
        "fresnel_dielectric: eta must be positive and finite, got {eta}"
    );
    let mut cos_i = cos_theta_i.clamp(-1.0, 1.0);
    let mut eta = eta;
    if cos_i < 0.0 {
        cos_i = -cos_i;
        eta = 1.0 / eta;
    }
    // Snell's law for cos θt; sin² θt ≥ 1 is total internal reflection (and, for
    // eta = 1 at exactly grazing incidence, the limit R = 1).
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    if sin2_t >= 1.0 {
        return (1.0, 1.0);
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    // Both denominators are > 0 here: cos_t > 0 because sin2_t < 1.
    let r_s = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    let r_p = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    (r_s * r_s, r_p * r_p)
}

/// Schlick's approximation of the Fresnel reflectance,
/// `R(θ) ≈ f0 + (1 − f0)(1 − cos θ)⁵`, with `f0` the reflectance at normal incidence
/// (Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering").
///
/// For a dielectric `f0 = ((n1 − n2) / (n1 + n2))²` ([`fresnel_f0`]). The
/// approximation is symmetric in `n1, n2` and so knows nothing of total internal
/// reflection: inside the denser medium, pass `cos θt` (the cosine on the rarer
/// side) instead of `cos θi`, and use 1 beyond the critical angle.
///
/// Measured against [`fresnel_dielectric`] for glass (`f0 = 0.04`; the test
/// `schlick_error_for_glass` and the `vectors` example sweep 10⁵ angles):
/// from air (`eta = 1/1.5`) Schlick underestimates at middle angles (by 0.0192 at 60°,
/// at most 0.0196 at 62.3°) and overestimates towards grazing, by at most 0.0357 at
/// θ ≈ 85.0°, its largest error; from inside the glass with `cos θi` it is off by up to 0.959
/// just past the critical angle (41.8°), and with `cos θt` it is exactly as close as
/// from air (the exact reflectance is reciprocal).
///
/// `cos_theta` is clamped to `[0, 1]`.
#[inline]
#[must_use]
pub fn fresnel_schlick(cos_theta: f32, f0: f32) -> f32 {
    let m = (1.0 - cos_theta.clamp(0.0, 1.0)).clamp(0.0, 1.0);
    let m2 = m * m;
    f0 + (1.0 - f0) * m2 * m2 * m
}

/// Unpolarised Fresnel reflectance of a conductor (a metal) of complex index of
/// refraction `eta + i k` relative to the medium the light arrives from, for an angle
/// of incidence with cosine `cos_theta_i`.
///
/// # Derivation
///
/// The dielectric formulas of [`fresnel_dielectric`] hold unchanged for a complex
/// index `η̃ = eta + i k` (the metal absorbs: `k` is its extinction coefficient). With
/// the index on the incident side over the metal's written as `1/η̃`, Snell's law gives a
/// complex `cos θt = √(1 − sin²θi / η̃²)`, and
///
/// ```text
/// r_s = (cos θi − η̃ cos θt) / (cos θi + η̃ cos θt),
/// r_p = (η̃ cos θi − cos θt) / (η̃ cos θi + cos θt),     R = (|r_s|² + |r_p|²) / 2.
/// ```
///
/// At grazing incidence both are −1 and `R = 1`; at normal incidence
/// `R = ((eta − 1)² + k²) / ((eta + 1)² + k²)`. With `k = 0` and `eta > 1` it is the
/// dielectric reflectance entering the denser side. Evaluated in f64 complex arithmetic
/// (pbrt-v4's `FrComplex`, §9.3.6), where the real-valued "a², b²" form of the textbooks
/// divides by `cos θi` and loses digits at grazing incidence.
///
/// `cos_theta_i` is clamped to `[0, 1]` (a conductor is entered from one side only); the
/// result is in [0, 1].
///
/// ```
/// use pathmath::vector::{fresnel_conductor, fresnel_dielectric};
/// // Gold at 650 nm (eta ≈ 0.166, k ≈ 3.15) reflects ~95 % at normal incidence.
/// let r0 = fresnel_conductor(1.0, 0.166, 3.15);
/// assert!((r0 - ((0.834f32.powi(2) + 3.15f32.powi(2)) / (1.166f32.powi(2) + 3.15f32.powi(2)))).abs() < 1e-6);
/// assert_eq!(fresnel_conductor(0.0, 0.166, 3.15), 1.0);
/// // k = 0 is a dielectric seen from the rarer side.
/// assert!((fresnel_conductor(0.6, 1.5, 0.0) - fresnel_dielectric(0.6, 1.0 / 1.5)).abs() < 1e-6);
/// ```
///
/// # Preconditions
///
/// `eta > 0`, `k ≥ 0`, both finite (`debug_assert!`ed).
#[must_use]
pub fn fresnel_conductor(cos_theta_i: f32, eta: f32, k: f32) -> f32 {
    debug_assert!(
        eta > 0.0 && eta.is_finite() && k >= 0.0 && k.is_finite(),
        "fresnel_conductor: needs eta > 0 and k >= 0 finite, got ({eta}, {k})"
    );
    let c = f64::from(cos_theta_i.clamp(0.0, 1.0));
    let n = (f64::from(eta), f64::from(k));
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let div = |a: (f64, f64), b: (f64, f64)| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    // cos θt = √(1 − sin²θi / η̃²), the principal square root of a complex number.
    let n2 = mul(n, n);
    let s = div((1.0 - c * c, 0.0), n2);
    let z = (1.0 - s.0, -s.1);
    let r = z.0.hypot(z.1);
    let cos_t = (
        ((r + z.0) * 0.5).max(0.0).sqrt(),
        (((r - z.0) * 0.5).max(0.0).sqrt()).copysign(z.1),
    );
    let n_ct = mul(n, cos_t);
    let n_ci = (n.0 * c, n.1 * c);
    let norm2 = |a: (f64, f64)| a.0 * a.0 + a.1 * a.1;
    let r_s = div((c - n_ct.0, -n_ct.1), (c + n_ct.0, n_ct.1));
    let r_p = div(
        (n_ci.0 - cos_t.0, n_ci.1 - cos_t.1),
        (n_ci.0 + cos_t.0, n_ci.1 + cos_t.1),
    );
    // 0/0 only where cos θi = cos θt = 0: grazing incidence on an index-matched
    // `eta = 1, k = 0`, mapped to the grazing limit 1 as in the real form.
    let r = 0.5 * (norm2(r_s) + norm2(r_p));
    if r.is_nan() {
        1.0
    } else {
        r.clamp(0.0, 1.0) as f32
    }
}

/// [`fresnel_conductor`] for three channels at once, in f32: what a renderer's
/// conductor evaluates per shading point. It uses the real form of the same reflectance
/// (pbrt-v3's `FrConductor`; Born & Wolf): with `t₀ = η² − k² − sin²θ`,
/// `a² + b² = √(t₀² + 4η²k²)` and `a = √((a² + b² + t₀)/2)`,
///
/// ```text
/// R_s = (a² + b² + cos²θ − 2a cos θ) / (a² + b² + cos²θ + 2a cos θ),
/// R_p = R_s (cos²θ (a² + b²) + sin⁴θ − 2a cos θ sin²θ) / (cos²θ (a² + b²) + sin⁴θ + 2a cos θ sin²θ),
/// ```
///
/// two square roots and two divisions per channel, and no `tan θ` (whose textbook form
/// divides by `cos θ`). Within 10⁻⁵ of the complex f64 form for metals (tested over
/// angles and the indices of gold, silver, copper and aluminium).
///
/// ```
/// use pathmath::glam::Vec3;
/// use pathmath::vector::{fresnel_conductor, fresnel_conductor_rgb};
/// let (eta, k) = (Vec3::new(0.166, 0.433, 1.400), Vec3::new(3.15, 2.36, 1.87));
/// let r = fresnel_conductor_rgb(0.4, eta, k);
/// assert!((r.x - fresnel_conductor(0.4, eta.x, k.x)).abs() < 1e-5);
/// ```
#[must_use]
pub fn fresnel_conductor_rgb(cos_theta_i: f32, eta: Vec3, k: Vec3) -> Vec3 {
    let c = cos_theta_i.clamp(0.0, 1.0);
    let (c2, s2) = (c * c, (1.0 - c * c).max(0.0));
    let t0 = eta * eta - k * k - Vec3::splat(s2);
    let ab = (t0 * t0 + 4.0 * eta * eta * k * k)
        .max(Vec3::ZERO)
        .powf(0.5);
    let a = (0.5 * (ab + t0)).max(Vec3::ZERO).powf(0.5);
    let (t1, t2) = (ab + Vec3::splat(c2), 2.0 * c * a);
    let rs = (t1 - t2) / (t1 + t2);
    let (t3, t4) = (c2 * ab + Vec3::splat(s2 * s2), t2 * s2);
    let rp = rs * (t3 - t4) / (t3 + t4);
    // At grazing incidence both are 1 in the limit; 0/0 where a = b = 0 is excluded by
    // k > 0 or η ≠ sin θ (a metal), and mapped to 1 otherwise. Where the reflectance is
    // 0 up to rounding (η = 1, k = 0: `t1 − t2` cancels) the rounding is kept ≥ 0.
    let r = 0.5 * (rs + rp);
    Vec3::select(r.is_nan_mask(), Vec3::ONE, r.clamp(Vec3::ZERO, Vec3::ONE))
}

/// Reflectance at normal incidence, `((n1 − n2) / (n1 + n2))² = ((eta − 1) / (eta + 1))²`,
/// for `eta = n1 / n2` (symmetric under `eta → 1 / eta`).
#[inline]
#[must_use]
pub fn fresnel_f0(eta: f32) -> f32 {
    let r = (eta - 1.0) / (eta + 1.0);
    r * r
}

/// Sine of the critical angle, `1 / eta`, for `eta = n1 / n2 > 1`; `None` when
/// `eta ≤ 1` (from the rarer medium every angle transmits).
#[inline]
#[must_use]
pub fn critical_sin(eta: f32) -> Option<f32> {
    (eta > 1.0).then(|| 1.0 / eta)
}

/// Brewster's angle `atan(n2 / n1) = atan(1 / eta)`, where `r_p = 0` and the reflected
/// light is fully s-polarised.
#[inline]
#[must_use]
pub fn brewster_angle(eta: f32) -> f32 {
    (1.0 / eta).atan()
}

#[cfg(test)]
mod tests {
    use alloc::vec::Vec;

    use super::*;

    /// The f32 real form against the f64 complex form over 1001 angles (grazing and
    /// normal included) for gold, silver, copper and aluminium at three wavelengths each
    /// (Johnson & Christy; Rakić). 10⁻⁵: the real form's f32 rounding (a few ulps of
    /// values ≤ 1 through ~20 operations, two square roots) is ~2·10⁻⁶; a lost factor (the
    /// 4η²k² term, R_p's sin⁴) is off by > 10⁻² somewhere on the range.
    #[test]
    fn fresnel_conductor_rgb_matches_the_complex_form() {
        let metals = [
            (Vec3::new(0.166, 0.433, 1.400), Vec3::new(3.15, 2.36, 1.87)),
            (Vec3::new(0.155, 0.117, 0.138), Vec3::new(4.83, 3.12, 2.15)),
            (Vec3::new(0.214, 0.955, 1.120), Vec3::new(3.67, 2.58, 2.40)),
            (Vec3::new(1.503, 0.960, 0.486), Vec3::new(7.64, 6.34, 4.71)),
        ];
        let mut worst = 0.0f32;
        for (eta, k) in metals {
            for i in 0..=1000 {
                let c = i as f32 / 1000.0;
                let r = fresnel_conductor_rgb(c, eta, k);
                for ch in 0..3 {
                    let want = fresnel_conductor(c, eta[ch], k[ch]);
                    assert!(r[ch].is_finite(), "{c}: {r}");
                    worst = worst.max((r[ch] - want).abs());
                }
            }
        }
        assert!(worst <= 1e-5, "worst difference {worst}");
    }

    /// Both conductor forms are finite and in [0, 1] for complex indices from 10⁻²⁰ to
    /// 10²⁰ by factors of 10⁴ (`k` from 0), with the index-matched `eta = 1, k = 0`, where
    /// the reflectance is 0 up to rounding (which must not go below 0) and grazing
    /// incidence is 0/0 in the complex form, at 1001 cosines from 0 to 1 and three more
    /// at the ends.
    #[test]
    fn fresnel_conductor_stays_in_the_unit_interval() {
        let mut values: Vec<f32> = (-5..=5).map(|e| 10f32.powi(4 * e)).collect();
        values.push(1.0);
        for &eta in &values {
            for k in core::iter::once(0.0).chain(values.iter().copied()) {
                let grid = (0..=1000).map(|i| i as f32 / 1000.0);
                for c in grid.chain([1e-30, 1e-7, 1.0 - 1e-7]) {
                    let r = fresnel_conductor(c, eta, k);
                    let rgb = fresnel_conductor_rgb(c, Vec3::splat(eta), Vec3::splat(k));
                    assert!(
                        (0.0..=1.0).contains(&r)
                            && rgb.is_finite()
                            && rgb.min_element() >= 0.0
                            && rgb.max_element() <= 1.0,
                        "eta = {eta}, k = {k}, cos = {c}: {r}, {rgb}"
                    );
                }
            }
        }
    }

    #[test]
    fn fresnel_small_identities() {
        // Equal media reflect nothing except exactly at grazing incidence.
        assert_eq!(fresnel_dielectric(0.5, 1.0), 0.0);
        assert_eq!(fresnel_dielectric(0.0, 1.0), 1.0);
        // Grazing incidence reflects everything from either side.
        assert_eq!(fresnel_dielectric(0.0, 1.0 / 1.5), 1.0);
        assert_eq!(fresnel_dielectric(0.0, 1.5), 1.0);
        // Negative cosine is the other side: eta is inverted.
        assert_eq!(
            fresnel_dielectric(-0.7, 1.5),
            fresnel_dielectric(0.7, 1.0 / 1.5)
        );
        // Schlick is exact at the ends.
        assert_eq!(fresnel_schlick(1.0, 0.04), 0.04);
        assert_eq!(fresnel_schlick(0.0, 0.04), 1.0);
        assert_eq!(critical_sin(0.9), None);
    }

    #[test]
    fn brewster_angle_zeroes_p_polarisation() {
        for eta in [1.0 / 1.5, 1.5] {
            let (r_s, r_p) = fresnel_dielectric_polarized(brewster_angle(eta).cos(), eta);
            // r_p ∝ (cos θi − eta cos θt), which cancels to ~EPS at Brewster: r_p² ~ 1e-13.
            assert!(r_p < 1e-10 && r_s > 0.01, "R_s {r_s}, R_p {r_p}");
        }
        // At Brewster's angle r_p = 0, so R = r_s² / 2 and the transmitted and
        // reflected rays are perpendicular: θi + θt = 90°.
        for eta in [1.0 / 1.5, 1.0 / 1.33, 1.5] {
            let theta_b = brewster_angle(eta);
            let sin_t = eta * theta_b.sin();
            let theta_t = sin_t.asin();
            // f32 atan/asin/sin each within a few ulps of angles ≤ π/2: 1e-6 rad.
            assert!((theta_b + theta_t - core::f32::consts::FRAC_PI_2).abs() < 1e-6);
        }
    }

    #[cfg(debug_assertions)]
    #[test]
    #[should_panic(expected = "n must be unit length")]
    fn reflect_rejects_unnormalised_normal() {
        let _ = reflect(Vec3::X, Vec3::new(0.0, 0.0, 2.0));
    }

    #[cfg(debug_assertions)]
    #[test]
    #[should_panic(expected = "eta must be positive")]
    fn refract_rejects_bad_eta() {
        let _ = refract(-Vec3::Z, Vec3::Z, f32::NAN);
    }
}
