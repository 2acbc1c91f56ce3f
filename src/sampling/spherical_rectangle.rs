//! Uniform sampling of the solid angle a rectangle subtends (Ureña et al. 2013), with its
//! inverse.

use glam::{DVec3, Vec2, Vec3};

use super::{Domain, Warp};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

/// The rectangle `corner + s e0 + t e1` (`s, t ∈ [0, 1]`, `e0 ⟂ e1`) as seen from a point
/// `p`, sampled uniformly by solid angle: density `1/Ω` sr⁻¹ for the directions from `p`
/// that meet the rectangle, 0 for the others. For a quad light this is the measure the
/// rendering equation integrates over, so the estimate `L f cos θ Ω` is bounded where
/// area sampling's `L f cos θ cos θ_l A / d²` is not: a point a few millimetres from a
/// light, or on the ceiling beside it seeing it edge-on, gets no more variance than any
/// other.
///
/// # Derivation (C. Ureña, M. Fajardo, A. King, "An Area-Preserving Parametrization for
/// Spherical Rectangles", Computer Graphics Forum 32(4), 2013)
///
/// Put `p` at the origin of a frame with x along `e0`, y along `e1` and z normal to the
/// rectangle, pointing away from it, so that the rectangle is
/// `[x₀, x₁] × [y₀, y₁] × {z₀}` with `z₀ < 0`. Its image on the unit sphere is bounded by
/// four great circles, those of the planes through `p` and each edge, with unit normals
/// `n₀` (edge y = y₀), `n₁` (x = x₁), `n₂` (y = y₁) and `n₃` (x = x₀); its interior
/// angles are `γᵢ = ∠(−nᵢ, nᵢ₊₁)` and, by Girard's theorem for a spherical quadrilateral,
/// its area is `Ω = γ₀ + γ₁ + γ₂ + γ₃ − 2π`.
///
/// 1. **Choose x by area.** The part of the rectangle left of `x = xᵤ` is a spherical
///    rectangle too, with the same angles `γ₂, γ₃` at the edge `x = x₀` and new ones at
///    `xᵤ`: its area is `Ω(xᵤ) = γ₀(xᵤ) + γ₁(xᵤ) − k`, `k = 2π − γ₂ − γ₃`. Setting
///    `Ω(xᵤ) = u₀ Ω` and solving for the plane through `p` and the line `x = xᵤ` (the
///    paper's §3) gives, with `b₀ = n₀·z`, `b₁ = n₂·z` and `a = u₀ Ω + k`:
///    `f = (cos a · b₀ − b₁) / sin a`, `cᵤ = sign(f) / √(f² + b₀²)` (the cosine of that
///    plane's angle with the x axis), and `xᵤ = −cᵤ z₀ / √(1 − cᵤ²)`.
/// 2. **Choose y by area along the line.** On the segment `x = xᵤ`, at distance
///    `d = √(xᵤ² + z₀²)` from the y axis, the solid angle below height y is
///    proportional to `h(y) = y / √(d² + y²)` (the sine of the elevation: the sphere's
///    area is uniform in height, as for the uniform sphere). So
///    `h = lerp(h(y₀), h(y₁), u₁)` and `yᵥ = h d / √(1 − h²)`.
///
/// The map's Jacobian is `Ω` everywhere (the tests check it by finite differences).
///
/// # Precision
///
/// Computed in f64 (inputs and outputs stay f32). The corner angles lie in (π/2, π),
/// away from where `acos` loses digits except for points almost in the rectangle's plane
/// (see `corner`); Ω is good to ~10⁻¹⁵ sr absolute: for a rectangle subtending 10⁻⁸ sr
/// that is still 7 digits.
///
/// ```
/// use pathmath::glam::{Vec2, Vec3};
/// use pathmath::sampling::SphericalRectangle;
///
/// // A unit square 1 above the origin, facing it.
/// let r = SphericalRectangle::new(Vec3::ZERO, Vec3::new(-0.5, -0.5, 1.0), Vec3::X, Vec3::Y).unwrap();
/// let w = r.sample(Vec2::new(0.2, 0.9));
/// // pdf · Ω is 1 up to the f32 rounding of both (10⁻⁷); the inverse recovers u to the
/// // f32 direction's resolution through the map's Jacobian (10⁻⁴ leaves a margin).
/// assert!(r.contains(w) && (r.pdf(w) * r.solid_angle() - 1.0).abs() < 1e-5);
/// assert!((r.invert(w).unwrap() - Vec2::new(0.2, 0.9)).length() < 1e-4);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphericalRectangle {
    /// The frame at p: `x` along e0, `y` along e1, `z` away from the rectangle.
    x: DVec3,
    y: DVec3,
    z: DVec3,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    /// The plane of the rectangle is `z = z0 < 0` in the frame.
    z0: f64,
    /// `n₀·z` and `n₂·z`, and the normals of the planes through the edges y = y₀, y = y₁.
    b0: f64,
    b1: f64,
    n0: DVec3,
    n2: DVec3,
    k: f64,
    area: f64,
}

/// The unit normal of the plane through the origin and the points `a`, `b`.
fn plane_normal(a: DVec3, b: DVec3) -> DVec3 {
    a.cross(b).normalize_or_zero()
}

/// The angle between `−n` and `m` (unit vectors): a corner's interior angle, in
/// (π/2, π) for a rectangle seen from outside its plane. `acos` loses digits only near
/// ±1, where `dγ = dx / sin γ`: in f64, with the cosine good to ~2⁻⁵², the angle keeps
/// 10⁻¹² rad even where sin γ = 10⁻⁴ (a point 10⁻⁴ of the rectangle's size from its
/// plane). It is 2.5× cheaper than the `atan2` of the cross and dot products.
fn corner(n: DVec3, m: DVec3) -> f64 {
    (-n.dot(m)).clamp(-1.0, 1.0).acos()
}

impl SphericalRectangle {
    /// The rectangle with corner `corner` and edges `e0`, `e1` seen from `p`, each a `Vec3`
    /// or a `DVec3` (the computation is f64 either way: a caller that holds its geometry
    /// in f64 loses nothing). `None` when it is not a rectangle (`|ê₀ · ê₁| > 10⁻⁴`), is
    /// degenerate (a zero or non-finite edge), when `p` lies in its plane, or when its
    /// solid angle is not a positive finite number (too small to represent): callers then
    /// sample it by area.
    #[must_use]
    pub fn new(
        p: impl Into<DVec3>,
        corner: impl Into<DVec3>,
        e0: impl Into<DVec3>,
        e1: impl Into<DVec3>,
    ) -> Option<SphericalRectangle> {
        let (p, corner, e0, e1) = (p.into(), corner.into(), e0.into(), e1.into());
        let (l0, l1) = (e0.length(), e1.length());
        if !(l0 > 0.0 && l1 > 0.0 && l0.is_finite() && l1.is_finite())
            || (e0.dot(e1) / (l0 * l1)).abs() > 1e-4
        {
            return None;
        }
        let (x, y) = (e0 / l0, e1 / l1);
        let mut z = x.cross(y);
        let d = corner - p;
        let mut z0 = d.dot(z);
        if z0 > 0.0 {
            z = -z;
            z0 = -z0;
        }
        if z0.is_nan() || z0 >= 0.0 {
            return None;
        }
        let (x0, y0) = (d.dot(x), d.dot(y));
        let (x1, y1) = (x0 + l0, y0 + l1);
        let v = |a: f64, b: f64| DVec3::new(a, b, z0);
        let n0 = plane_normal(v(x0, y0), v(x1, y0));
        let n1 = plane_normal(v(x1, y0), v(x1, y1));
        let n2 = plane_normal(v(x1, y1), v(x0, y1));
        let n3 = plane_normal(v(x0, y1), v(x0, y0));
        let (g0, g1, g2, g3) = (
            self::corner(n0, n1),
            self::corner(n1, n2),
            self::corner(n2, n3),
            self::corner(n3, n0),
        );
        let k = 2.0 * core::f64::consts::PI - g2 - g3;
        let area = g0 + g1 - k;
        if !(area > 0.0 && area.is_finite()) {
            return None;
        }
        Some(SphericalRectangle {
            x,
            y,
            z,
            x0,
            x1,
            y0,
            y1,
            z0,
            b0: n0.z,
            b1: n2.z,
            n0,
            n2,
            k,
            area,
        })
    }

    /// The solid angle Ω (sr).
    #[must_use]
    pub fn solid_angle(&self) -> f32 {
        self.area as f32
    }

    /// The frame coordinates of the direction `w` where it meets the rectangle's plane,
    /// if it does (`None` for directions away from the plane).
    fn on_plane(&self, w: Vec3) -> Option<(f64, f64)> {
        let w = w.as_dvec3();
        let wz = w.dot(self.z);
        if wz.is_nan() || wz >= 0.0 {
            return None;
        }
        let t = self.z0 / wz;
        Some((t * w.dot(self.x), t * w.dot(self.y)))
    }

    /// Whether the direction `w` (any length > 0) meets the rectangle (edges included).
    #[must_use]
    pub fn contains(&self, w: Vec3) -> bool {
        self.on_plane(w).is_some_and(|(x, y)| {
            (self.x0..=self.x1).contains(&x) && (self.y0..=self.y1).contains(&y)
        })
    }

    /// The density `1/Ω` for directions that meet the rectangle, 0 for the others.
    #[must_use]
    pub fn pdf(&self, w: Vec3) -> f32 {
        if self.contains(w) {
            (1.0 / self.area) as f32
        } else {
            0.0
        }
    }

    /// `h(y) = y / √(d² + y²)`, the sine of the elevation of height y at distance d.
    fn h(y: f64, d: f64) -> f64 {
        y / (d * d + y * y).sqrt()
    }

    /// A direction uniform in solid angle on the rectangle (see the type's derivation).
    #[must_use]
    pub fn sample(&self, u: Vec2) -> Vec3 {
        let u = super::unit_square(u);
        let (u0, u1) = (u.x as f64, u.y as f64);
        // 1. x by area.
        let a = u0 * self.area + self.k;
        let (sin_a, cos_a) = a.sin_cos();
        let f = (cos_a * self.b0 - self.b1) / sin_a;
        // sin a = 0 makes f infinite, and cᵤ → 0 (xᵤ = 0) is the limit.
        let cu = (f.signum() / (f * f + self.b0 * self.b0).sqrt()).clamp(-1.0, 1.0);
        let cu = if cu.is_nan() { 0.0 } else { cu };
        let xu = if cu * cu < 1.0 {
            -cu * self.z0 / (1.0 - cu * cu).sqrt()
        } else if cu > 0.0 {
            self.x1
        } else {
            self.x0
        };
        let xu = if xu.is_finite() {
            xu.clamp(self.x0, self.x1)
        } else {
            self.x0
        };
        // 2. y by area along the line x = xu.
        let d = (xu * xu + self.z0 * self.z0).sqrt();
        let (h0, h1) = (Self::h(self.y0, d), Self::h(self.y1, d));
        let h = h0 + u1 * (h1 - h0);
        let yv = if h * h < 1.0 {
            (h * d / (1.0 - h * h).sqrt()).clamp(self.y0, self.y1)
        } else {
            self.y1
        };
        let point = |x: f64, y: f64| (self.x * x + self.y * y + self.z * self.z0).normalize();
        // A sample on an edge can round to a direction a hair outside: pull it back in.
        super::pull_inside(
            point(xu, yv),
            point(0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1)),
            |w| self.contains(w),
        )
    }

    /// The `u` that [`SphericalRectangle::sample`] maps to `w`; `None` for directions
    /// that miss the rectangle.
    ///
    /// `u₀ = Ω(xᵤ)/Ω` for the sub-rectangle left of where `w` meets the plane (its
    /// corners at `xᵤ` have the edge normals `n₀`, `n₂` and the new `n₁(xᵤ)`), and
    /// `u₁ = (h(y) − h(y₀)) / (h(y₁) − h(y₀))`.
    #[must_use]
    pub fn invert(&self, w: Vec3) -> Option<Vec2> {
        let (x, y) = self.on_plane(w)?;
        if !((self.x0..=self.x1).contains(&x) && (self.y0..=self.y1).contains(&y)) {
            return None;
        }
        let n1 = plane_normal(
            DVec3::new(x, self.y0, self.z0),
            DVec3::new(x, self.y1, self.z0),
        );
        let sub = if n1 == DVec3::ZERO {
            0.0
        } else {
            corner(self.n0, n1) + corner(n1, self.n2) - self.k
        };
        let u0 = sub / self.area;
        let d = (x * x + self.z0 * self.z0).sqrt();
        let (h0, h1) = (Self::h(self.y0, d), Self::h(self.y1, d));
        let u1 = if h1 > h0 {
            (Self::h(y, d) - h0) / (h1 - h0)
        } else {
            0.0
        };
        Some(Vec2::new(
            u0.clamp(0.0, 1.0) as f32,
            u1.clamp(0.0, 1.0) as f32,
        ))
    }
}

impl Warp for SphericalRectangle {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        SphericalRectangle::sample(self, u)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        SphericalRectangle::pdf(self, w)
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        SphericalRectangle::invert(self, w)
    }
    fn domain(&self) -> Domain {
        // The cap about the direction to the rectangle's centre that reaches its corners.
        let corners = [
            (self.x0, self.y0),
            (self.x1, self.y0),
            (self.x1, self.y1),
            (self.x0, self.y1),
        ]
        .map(|(a, b)| (self.x * a + self.y * b + self.z * self.z0).normalize());
        let axis = (corners[0] + corners[1] + corners[2] + corners[3]).normalize_or_zero();
        if axis == DVec3::ZERO {
            return Domain::Sphere;
        }
        let reach = corners
            .iter()
            .map(|c| 0.5 * (*c - axis).length_squared())
            .fold(0.0, f64::max);
        Domain::Cap {
            axis: axis.as_vec3(),
            one_minus_cos: ((reach * 1.01 + 1e-7) as f32).min(2.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_face_of_the_cube_is_a_sixth_of_the_sphere() {
        // From the centre of a cube, each face subtends 4π/6.
        let r = SphericalRectangle::new(
            Vec3::ZERO,
            Vec3::new(-1.0, -1.0, 1.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
        )
        .unwrap();
        assert!((r.solid_angle() as f64 - 4.0 * core::f64::consts::PI / 6.0).abs() < 1e-6);
        // The centre of the square of u is the centre of the face (up to f64 rounding).
        assert!((r.sample(Vec2::splat(0.5)) - Vec3::Z).length() < 1e-6);
        assert_eq!(r.pdf(Vec3::NEG_Z), 0.0);
        // Not a rectangle; the point in its plane; a zero edge.
        assert!(
            SphericalRectangle::new(Vec3::ZERO, Vec3::Z, Vec3::X, Vec3::new(1.0, 1.0, 0.0))
                .is_none()
        );
        assert!(
            SphericalRectangle::new(Vec3::ZERO, Vec3::new(1.0, 0.0, 0.0), Vec3::X, Vec3::Y)
                .is_none()
        );
        assert!(SphericalRectangle::new(Vec3::ZERO, Vec3::Z, Vec3::ZERO, Vec3::Y).is_none());
    }
}
