//! Uniform sampling of a triangle by barycentric coordinates.

use glam::{Vec2, Vec3};

use super::{Domain, Warp, unit_square};

/// Uniform barycentrics `(b0, b1, b2)` on a triangle, by the area-preserving map of
/// pbrt-v4 (Heitz 2019, "A Low-Distortion Map Between Triangle and Square"): a point
/// is `b0 p0 + b1 p1 + b2 p2`.
///
/// # Derivation
///
/// Split the square along its diagonal. Below it (`u₀ < u₁`) set `b0 = u₀/2` and
/// `b1 = u₁ − b0`; above it set `b1 = u₁/2` and `b0 = u₀ − b1`. Each half is an affine
/// map with determinant 1/2 onto the reference triangle `{b0, b1 ≥ 0, b0 + b1 ≤ 1}`,
/// so area is scaled by exactly 1/2 everywhere (density 2 per unit reference area, i.e.
/// `1/A` on a triangle of area A), and nearby `u` stay nearby: strata keep their shape
/// better than with the classic `b0 = 1 − √u₀` map.
#[inline]
#[must_use]
pub fn uniform_triangle(u: Vec2) -> Vec3 {
    let u = unit_square(u);
    let (b0, b1) = if u.x < u.y {
        let b0 = 0.5 * u.x;
        (b0, u.y - b0)
    } else {
        let b1 = 0.5 * u.y;
        (u.x - b1, b1)
    };
    Vec3::new(b0, b1, (1.0 - b0 - b1).max(0.0))
}

/// Inverse of [`uniform_triangle`], half by half (pbrt-v4's `InvertUniformTriangleSample`):
/// `u = (b0 + b1, 2 b1)` where `b0 > b1`, else `u = (2 b0, b0 + b1)`.
#[inline]
#[must_use]
pub fn invert_uniform_triangle(b: Vec3) -> Vec2 {
    if b.x > b.y {
        // b0 = u₀ − u₁/2, b1 = u₁/2
        Vec2::new((b.x + b.y).min(1.0), (2.0 * b.y).min(1.0))
    } else {
        // b0 = u₀/2, b1 = u₁ − u₀/2
        Vec2::new((2.0 * b.x).min(1.0), (b.y + b.x).min(1.0))
    }
}

/// [`uniform_triangle`] as a [`Warp`] over [`Domain::Triangle`].
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformTriangle;

impl Warp for UniformTriangle {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        uniform_triangle(u)
    }
    fn pdf(&self, b: Vec3) -> f32 {
        // Inside: all coordinates ≥ 0 and b0 + b1 ≤ 1 (b2 is derived), a few ulps of slack.
        if b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0 + 4.0 * f32::EPSILON {
            2.0
        } else {
            0.0
        }
    }
    fn invert(&self, b: Vec3) -> Option<Vec2> {
        Some(invert_uniform_triangle(b))
    }
    fn domain(&self) -> Domain {
        Domain::Triangle
    }
}
