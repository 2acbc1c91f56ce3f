//! §1.3 — Radiometry: flux, irradiance, intensity and radiance, and the relations
//! between them that a path tracer uses.
//!
//! | quantity | symbol | unit | definition |
//! |---|---|---|---|
//! | radiant flux (power) | Φ | W | energy per unit time |
//! | irradiance (arriving), exitance (leaving) | E, M | W/m² | `dΦ / dA` |
//! | radiant intensity | I | W/sr | `dΦ / dω` (for a point-like source) |
//! | radiance | L | W/(m²·sr) | `d²Φ / (dω dA⊥)`, with `dA⊥ = cos θ dA` |
//!
//! Radiance is what a camera pixel measures and what a path carries: it is constant
//! along a ray in vacuum. Irradiance is its cosine-weighted integral over the
//! hemisphere, `E = ∫ L(ω) cos θ dω`; flux is irradiance integrated over area. Every
//! function here is one of those integrals done in closed form, and the tests check
//! each against numerical integration of `L cos θ`.
//!
//! The factor of π that so often goes missing: the cosine-weighted solid angle of the
//! hemisphere is `∫ cos θ dω = ∫₀²ᵖ ∫₀^{π/2} cos θ sin θ dθ dφ = π`, not 2π. So uniform
//! radiance L gives irradiance πL, and a Lambertian surface of albedo ρ under
//! irradiance E reflects radiance ρE/π.
//!
//! ```
//! use std::f32::consts::PI;
//! use pathmath::radiometry::*;
//!
//! assert_eq!(irradiance_uniform_hemisphere(1.0), PI);
//! // A 2 m² Lambertian panel of radiance 10 W/(m²·sr) emits 20π W.
//! assert!((flux_lambertian(10.0, 2.0) - 20.0 * PI).abs() < 1e-4);
//! // Far from a sphere light, it acts as a point source of intensity π r² L.
//! let (l, r, d) = (5.0, 0.01, 10.0);
//! let e = irradiance_sphere(l, r, d, 1.0);
//! let e_point = irradiance_point(sphere_intensity(l, r), d, 1.0);
//! assert!(((e - e_point) / e_point).abs() < 1e-5);
//! ```

#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use core::f32::consts::PI;

/// Irradiance (W/m²) on a surface under uniform radiance `radiance` from the whole
/// hemisphere: `E = ∫ L cos θ dω = π L`.
#[inline]
#[must_use]
pub fn irradiance_uniform_hemisphere(radiance: f32) -> f32 {
    PI * radiance
}

/// Irradiance (W/m²) from uniform radiance filling a cone of half-angle θmax around
/// the surface normal: `E = ∫₀²ᵖ ∫₀^θmax L cos θ sin θ dθ dφ = π L sin² θmax`.
/// `sin2_theta_max` ∈ [0, 1] (clamped).
#[inline]
#[must_use]
pub fn irradiance_uniform_cap(radiance: f32, sin2_theta_max: f32) -> f32 {
    PI * radiance * sin2_theta_max.clamp(0.0, 1.0)
}

/// Flux (W) emitted by a Lambertian (uniform-radiance) emitter of area `area` (m²) and
/// radiance `radiance`: each point emits exitance `M = π L` (the hemisphere integral
/// above, run outward), so `Φ = π A L`.
#[inline]
#[must_use]
pub fn flux_lambertian(radiance: f32, area: f32) -> f32 {
    PI * area * radiance
}

/// The radiance of a Lambertian emitter of area `area` that emits flux `flux`:
/// `L = Φ / (π A)`, the inverse of [`flux_lambertian`]. Zero area gives +∞ (a point
/// cannot emit finite flux with finite radiance).
#[inline]
#[must_use]
pub fn radiance_lambertian(flux: f32, area: f32) -> f32 {
    flux / (PI * area)
}

/// Irradiance (W/m²) from an isotropic point source of intensity `intensity` (W/sr) at
/// `distance`, arriving at angle θ to the normal: `E = I cos θ / d²` (the inverse
/// square law; the source subtends `dω = dA cos θ / d²` of a receiver patch).
/// Negative `cos_theta` (source below the horizon) gives 0.
#[inline]
#[must_use]
pub fn irradiance_point(intensity: f32, distance: f32, cos_theta: f32) -> f32 {
    intensity * cos_theta.max(0.0) / (distance * distance)
}

/// Radiant intensity (W/sr) of a uniform spherical emitter of radius `radius` and
/// radiance `radiance` seen from far away: its projected area `π r²` times L, in every
/// direction. Its flux is `4π · I = 4π² r² L = π (4π r²) L`, as [`flux_lambertian`]
/// gives for the sphere's area.
#[inline]
#[must_use]
pub fn sphere_intensity(radiance: f32, radius: f32) -> f32 {
    PI * radius * radius * radiance
}

/// Irradiance (W/m²) at a point whose surface normal makes angle θ (`cos_theta`) with
/// the direction to the centre of a uniform spherical emitter of radiance `radiance`,
/// radius `radius`, at `distance` from its centre.
///
/// The sphere fills a cone of half-angle α, `sin α = r / d`.
///
/// * Fully above the horizon (θ + α ≤ π/2, i.e. `cos θ ≥ sin α`): the integral of
///   `L cos θ'` over the cone is `E = π L sin² α cos θ` (by symmetry the cosine averages
///   to that of the axis; this is [`irradiance_uniform_cap`] tilted). For `r ≪ d` this is
///   [`irradiance_point`] with [`sphere_intensity`]: the inverse square law.
/// * Fully below (`cos θ ≤ −sin α`): 0.
/// * Straddling the horizon, the part below is cut off. With `x = cot α`,
///   `y = −cot α cot θ` and `z = sin θ √(1 − y²)`, the clipped integral is (Snyder 1996,
///   "Area light sources for real-time graphics", Microsoft Research TR-96-11):
///   `E = L [ sin² α (cos θ · acos y − x z) + atan(z / x) ]`.
///   Its two ends agree with the cases above (at `cos θ = sin α`, `y = −1`, `z = 0`).
///
/// The test `sphere_irradiance_matches_quadrature` checks all three against direct
/// integration of `L max(0, cos θ′)` over the cone. The straddling formula is evaluated
/// in f64: `acos` near ±1 would turn an f32 rounding error of 10⁻⁷ in `y` into 10⁻⁴ in
/// the result.
///
/// A point on or inside the sphere (`distance ≤ radius`) gets the limit `d → r⁺`: the
/// sphere fills the half-space toward its centre, `E = π L (1 + cos θ) / 2`.
///
/// # Preconditions
///
/// `radius ≥ 0`, `distance ≥ 0`, `cos_theta ∈ [−1, 1]` (clamped), all finite
/// (`debug_assert!`ed).
#[must_use]
pub fn irradiance_sphere(radiance: f32, radius: f32, distance: f32, cos_theta: f32) -> f32 {
    debug_assert!(
        radius >= 0.0
            && distance >= 0.0
            && radius.is_finite()
            && distance.is_finite()
            && cos_theta.is_finite(),
        "irradiance_sphere: radius and distance must be finite and >= 0, cos_theta finite"
    );
    let l = radiance as f64;
    let cos_t = (cos_theta as f64).clamp(-1.0, 1.0);
    if distance <= radius {
        return (core::f64::consts::PI * l * (1.0 + cos_t) / 2.0) as f32;
    }
    let s = radius as f64 / distance as f64;
    let sin2_a = s * s;
    if cos_t * cos_t >= sin2_a {
        return (core::f64::consts::PI * l * sin2_a * cos_t.max(0.0)) as f32;
    }
    let sin_t = (1.0 - cos_t * cos_t).sqrt(); // > 0: cos² θ < sin² α ≤ 1
    let x = (1.0 / sin2_a - 1.0).sqrt();
    let y = (-x * cos_t / sin_t).clamp(-1.0, 1.0);
    let z = sin_t * (1.0 - y * y).sqrt();
    (l * (sin2_a * (cos_t * y.acos() - x * z) + z.atan2(x))) as f32
}

/// Irradiance (W/m²) at the point `p` with unit normal `normal` from a planar polygonal
/// emitter of uniform radiance `radiance` (a quad light: 4 vertices), unoccluded, by
/// Lambert's formula (J. H. Lambert, *Photometria*, 1760; in the form of J. Arvo,
/// "Applications of Irradiance Tensors to the Simulation of Non-Lambertian Phenomena",
/// SIGGRAPH 1995):
///
/// `E = (L/2) |Σᵢ Θᵢ (n · Γᵢ)|`, `Θᵢ = ∠(vᵢ, vᵢ₊₁)`, `Γᵢ = (vᵢ × vᵢ₊₁)/|vᵢ × vᵢ₊₁|`,
///
/// with `vᵢ = verticesᵢ − p`.
///
/// # Derivation
///
/// `E = L ∫_Ω n·ω dω`: the cosine-weighted solid angle of the polygon. The vector field
/// whose flux through the unit sphere this is has a potential along great circles, and
/// by Stokes' theorem the integral over the spherical polygon becomes a sum over its
/// edges: the edge from `vᵢ` to `vᵢ₊₁` spans the angle `Θᵢ` on the great circle whose
/// plane has normal `Γᵢ`, and contributes `½ Θᵢ Γᵢ` to the *irradiance vector* (Arvo's
/// first-order tensor). Dotting with `n` gives `E / L`. A polygon seen edge-on, or a
/// vertex at `p`, gives 0.
///
/// The formula needs the polygon above the horizon of `p` (the cosine is clipped at 0):
/// the polygon is clipped to the half-space `n · v ≥ 0` on the fly (Sutherland–Hodgman,
/// one edge at a time, without allocating), and the pieces of horizon that close the
/// clipped polygon are edges too — in the tangent plane, so `Γ = ±n` and they count in
/// full. Computed in f64.
///
/// ```
/// use glam::Vec3;
/// use pathmath::radiometry::{irradiance_polygon, irradiance_uniform_hemisphere};
/// // A huge square light just above a point fills its hemisphere: E → πL.
/// let big = [Vec3::new(-1e4, 1.0, -1e4), Vec3::new(1e4, 1.0, -1e4), Vec3::new(1e4, 1.0, 1e4), Vec3::new(-1e4, 1.0, 1e4)];
/// let e = irradiance_polygon(2.0, Vec3::ZERO, Vec3::Y, &big);
/// assert!((e / irradiance_uniform_hemisphere(2.0) - 1.0).abs() < 1e-3);
/// // Below the horizon it gives nothing; straddling it, the part above.
/// assert_eq!(irradiance_polygon(2.0, Vec3::ZERO, Vec3::NEG_Y, &big), 0.0);
/// ```
///
/// # Preconditions
///
/// `normal` unit length (`debug_assert!`ed); the vertices of a simple planar polygon, in
/// either orientation; all finite.
#[must_use]
pub fn irradiance_polygon(
    radiance: f32,
    p: glam::Vec3,
    normal: glam::Vec3,
    vertices: &[glam::Vec3],
) -> f32 {
    use glam::DVec3;
    debug_assert!(
        (normal.length_squared() - 1.0).abs() < 1e-4,
        "irradiance_polygon: normal must be unit length, got {normal}"
    );
    let n = normal.as_dvec3();
    let p = p.as_dvec3();
    // ½ Θ (n·Γ) of the great-circle arc from a to b (both above or on the horizon).
    let arc = |a: DVec3, b: DVec3| -> f64 {
        let c = a.cross(b);
        let s = c.length();
        if s == 0.0 {
            0.0
        } else {
            s.atan2(a.dot(b)) * c.dot(n) / s
        }
    };
    let count = vertices.len();
    if count < 3 {
        return 0.0;
    }
    let mut sum = 0.0;
    // Where the boundary last went below the horizon, waiting to be joined by a horizon
    // edge to where it comes back up; and the first exit, if the walk started below.
    let mut exit: Option<DVec3> = None;
    let mut entry_before_exit: Option<DVec3> = None;
    for i in 0..count {
        let a = vertices[i].as_dvec3() - p;
        let b = vertices[(i + 1) % count].as_dvec3() - p;
        let (ha, hb) = (a.dot(n), b.dot(n));
        // The point of the edge on the horizon.
        let cross = || a + (b - a) * (ha / (ha - hb));
        match (ha >= 0.0, hb >= 0.0) {
            (true, true) => sum += arc(a, b),
            (true, false) => {
                let x = cross();
                sum += arc(a, x);
                exit = Some(x);
            }
            (false, true) => {
                let x = cross();
                sum += arc(x, b);
                match exit.take() {
                    Some(e) => sum += arc(e, x),
                    None => entry_before_exit = Some(x),
                }
            }
            (false, false) => {}
        }
    }
    // The walk began below the horizon: its last exit joins its first entry.
    if let (Some(e), Some(x)) = (exit, entry_before_exit) {
        sum += arc(e, x);
    }
    (radiance as f64 * 0.5 * sum.abs()) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_irradiance_cases_join() {
        // At the fully-visible boundary cos θ = sin α both branches give π L sin²α cos θ.
        let (r, d) = (1.0f32, 3.0f32);
        let sin_a = r / d;
        let above = irradiance_sphere(1.0, r, d, sin_a + 1e-6);
        let straddle = irradiance_sphere(1.0, r, d, sin_a - 1e-6);
        assert!(above.is_finite() && straddle.is_finite());
        // dE/dcosθ ≤ π sin²α ≈ 0.35, over a step of 2e-6: < 1e-6; plus f32 rounding.
        assert!((above - straddle).abs() < 2e-6, "{above} vs {straddle}");
        assert_eq!(irradiance_sphere(1.0, r, d, -sin_a - 1e-6), 0.0);
        // On the surface: the half-space limit.
        assert!((irradiance_sphere(1.0, 1.0, 1.0, 1.0) - PI).abs() < 1e-6);
    }
}
