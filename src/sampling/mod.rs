//! §1.4 — Importance sampling: warps from the unit square to the domains a path tracer
//! samples, each as a **sample / pdf / invert** triple side by side.
//!
//! A warp `u ↦ x = T(u)` pushes the uniform density on `[0, 1]²` forward to a density on
//! its domain. By the change-of-variables theorem that density is
//! `p(x) = 1 / |det ∂T/∂u|`, with the determinant measured in the domain's own measure
//! (area for points on a disk or triangle, **solid angle** for directions, where the
//! "determinant" is the area `|∂w/∂u₀ × ∂w/∂u₁|` of the image of a `du₀ du₁` patch on
//! the unit sphere). Each warp's doc comment derives its `T`, from the inverse CDF of the
//! target density, and its pdf from the Jacobian; [`crate::testing`] checks both
//! numerically.
//!
//! Conventions:
//! * `u` has components in the **closed** unit square: `u = 1.0` is legal and gives a
//!   valid point. No warp returns NaN or a point outside its domain.
//! * A pdf returns 0 outside its support. Directions are in the local z-up frame
//!   ([`crate::frame::Frame`] turns them into world directions).
//! * `invert_*` maps a point of the domain back to the `u` that produces it.
//!
//! Every warp also exists as a small value implementing [`Warp`], so generic code (the
//! verification harness, a user's own tests) can loop over all of them.

mod disk;
mod distribution;
mod microfacet;
mod sphere;
mod spherical_triangle;
mod triangle;

pub use disk::*;
pub use distribution::*;
pub use microfacet::*;
pub use sphere::*;
pub use spherical_triangle::*;
pub use triangle::*;

use glam::{Vec2, Vec3};

/// Which set and which measure a warp's points and pdf live in, with a chart
/// `[0, 1]² → domain` that the verification harness uses to bin points and integrate
/// densities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Domain {
    /// The unit square `[0, 1]²`, area measure (points are `Vec2`).
    Square,
    /// The unit disk `|p| ≤ 1`, area measure (points are `Vec2`); total measure π.
    Disk,
    /// Barycentric coordinates `(b0, b1, b2)`, `bᵢ ≥ 0`, `Σ bᵢ = 1` (points are `Vec3`),
    /// with the area measure of the reference triangle `(b0, b1) ∈ {b0, b1 ≥ 0, b0 + b1 ≤ 1}`,
    /// total 1/2. (For a triangle of area A, divide a density here by 2A.)
    Triangle,
    /// Unit directions, solid-angle measure (points are `Vec3`); total 4π.
    Sphere,
    /// Unit directions, solid-angle measure, where the density lives in (or is
    /// concentrated in) the cap `1 − w · axis ≤ one_minus_cos` around a unit `axis`. The
    /// harness bins the cap finely and the rest of the sphere coarsely. Storing
    /// `1 − cos θmax` instead of `cos θmax` keeps tiny caps exact.
    Cap {
        /// The cap's axis (unit length).
        axis: Vec3,
        /// `1 − cos θmax` ∈ (0, 2].
        one_minus_cos: f32,
    },
}

/// A warp from the unit square to a domain, with its density and inverse.
///
/// Implement it for your own sampler and run the checks of [`crate::testing`] on it.
pub trait Warp {
    /// `Vec2` for planar domains, `Vec3` for directions and barycentrics.
    type Point: Copy;
    /// The point for the uniform sample `u ∈ [0, 1]²`.
    fn sample(&self, u: Vec2) -> Self::Point;
    /// The density at `p` with respect to [`Warp::domain`]'s measure; 0 outside the support.
    fn pdf(&self, p: Self::Point) -> f32;
    /// The `u` that [`Warp::sample`] maps to `p`, when the warp can be inverted.
    fn invert(&self, p: Self::Point) -> Option<Vec2>;
    /// Which set and measure the pdf is over.
    fn domain(&self) -> Domain;
}

/// Maps an angle from `atan2` (in `[−π, π]`) to `[0, 1)`, the `u` of a uniform azimuth.
#[inline]
pub(crate) fn azimuth_to_unit(phi: f32) -> f32 {
    let t = phi * (0.5 * std::f32::consts::FRAC_1_PI);
    let t = if t < 0.0 { t + 1.0 } else { t };
    // t + 1 can round to 1.0 for tiny negative t: keep the result in [0, 1).
    if t >= 1.0 { 0.0 } else { t }
}

/// `√max(0, x)`: the square root of a quantity that is ≥ 0 in exact arithmetic but may
/// round slightly negative (pbrt's `SafeSqrt`).
#[inline]
pub(crate) fn safe_sqrt(x: f32) -> f32 {
    x.max(0.0).sqrt()
}
