//! Uniform sampling of a spherical triangle by solid angle (Arvo 1995), with its inverse.

use glam::{DVec3, Vec2, Vec3};

use super::{Domain, Warp};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

/// A spherical triangle with unit vertices `a`, `b`, `c`, sampled uniformly by solid
/// angle: density `1/Ω` sr⁻¹ inside, 0 outside. Seen from a shading point, this samples a
/// triangle light exactly in the measure the rendering equation integrates over.
///
/// # Derivation (Arvo 1995, "Stratified Sampling of Spherical Triangles")
///
/// 1. **Choose the sub-triangle area.** Every point `ω` of the triangle lies on the arc
///    from `b` through `ω` to a point `c'` of the edge `ac`, and the sub-triangle
///    `a b c'` grows from 0 to Ω as `c'` runs from `a` to `c`. Drawing its area
///    `Ω' = u₀ Ω` uniformly makes the arc's position uniform in area.
/// 2. **Find `c'`.** By Girard, `Ω' = α + β' + γ' − π` for the angles of `a b c'`; with
///    the spherical laws of cosines and sines, the arc length `b' = |ac'|` satisfies
///    `cos b' = (k₂ + (k₂ cos φ − k₁ sin φ) cos α) / ((k₂ sin φ + k₁ cos φ) sin α)`
///    with `φ = π + Ω' − α`, `k₁ = cos φ + cos α` and `k₂ = sin φ − sin α cos c`
///    (`c = |ab|`); then `c' = cos b' a + sin b' ĉ⊥`, `ĉ⊥` the unit part of `c`
///    orthogonal to `a`.
/// 3. **Place `ω` on the arc `b c'`.** The sub-triangle `a b c'` and `a b c''` differ
///    by a sliver whose area, for a point at angle θ from `b`, grows like `1 − cos θ`
///    (the area of a lune's cap), so `1 − cos θ = u₁ (1 − c'·b)` is uniform in area.
///
/// The map's Jacobian is `Ω` everywhere (checked numerically in the tests).
///
/// # Precision
///
/// The algorithm recovers an arc from its cosine (`sin b' = √(1 − cos² b')`), which loses
/// relative precision like `ε / b'²` on short arcs: in f32, a triangle 10⁻³ rad across
/// would keep about one digit. It is therefore computed in f64 throughout (inputs and
/// outputs stay f32); `1 − cos` is taken as `|p − q|²/2` and sub-areas by the atan2 form
/// of [`crate::solid_angle::spherical_triangle`], which are exact for small triangles.
/// pbrt-v4's inverse returns `u₀ = 0` whenever `c'` lies within 0.1° of `a`, which for a
/// triangle smaller than that is every point; this one computes the sub-area instead.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphericalTriangle {
    a: DVec3,
    b: DVec3,
    c: DVec3,
    /// Inward edge normals (`a × b` etc., oriented so that the interior is positive).
    n_ab: DVec3,
    n_bc: DVec3,
    n_ca: DVec3,
    /// The angle at `a`, its sine and cosine, and `cos |ab|`.
    alpha: f64,
    cos_c: f64,
    /// The unit part of `c` orthogonal to `a`.
    c_perp: DVec3,
    area: f64,
}

/// The solid angle of the spherical triangle with unit vertices, by Van Oosterom and
/// Strackee's atan2 form, in f64.
fn area(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    2.0 * a
        .dot(b.cross(c))
        .abs()
        .atan2(1.0 + a.dot(b) + b.dot(c) + c.dot(a))
}

/// The unit part of `v` orthogonal to the unit `n`.
fn orthogonal_part(v: DVec3, n: DVec3) -> DVec3 {
    (v - v.dot(n) * n).normalize_or_zero()
}

impl SphericalTriangle {
    /// The triangle with vertices in the directions `a`, `b`, `c`, each a `Vec3` or a
    /// `DVec3` (normalised here, in f64). `None` when the triangle is degenerate: a zero or non-finite vertex, two
    /// equal or antipodal vertices, or zero solid angle (the three on one great circle).
    #[must_use]
    pub fn new(
        a: impl Into<DVec3>,
        b: impl Into<DVec3>,
        c: impl Into<DVec3>,
    ) -> Option<SphericalTriangle> {
        let (a, b, c) = (
            a.into().try_normalize()?,
            b.into().try_normalize()?,
            c.into().try_normalize()?,
        );
        let det = a.dot(b.cross(c));
        let sign = if det < 0.0 { -1.0 } else { 1.0 };
        let (n_ab, n_bc, n_ca) = (
            (a.cross(b) * sign).try_normalize()?,
            (b.cross(c) * sign).try_normalize()?,
            (c.cross(a) * sign).try_normalize()?,
        );
        let area = area(a, b, c);
        if !(area > 0.0 && area.is_finite()) || det == 0.0 {
            return None;
        }
        // The angle at a, between the planes through (a, b) and (a, c): the inward
        // normals of edges ab and ca make the angle π − α.
        let alpha = n_ab.cross(n_ca).length().atan2(-n_ab.dot(n_ca));
        let c_perp = orthogonal_part(c, a);
        if c_perp == DVec3::ZERO {
            return None;
        }
        Some(SphericalTriangle {
            a,
            b,
            c,
            n_ab,
            n_bc,
            n_ca,
            alpha,
            cos_c: a.dot(b),
            c_perp,
            area,
        })
    }

    /// The triangle `v0 v1 v2` as seen from the point `p` (the directions `vᵢ − p`,
    /// formed in f64), each a `Vec3` or a `DVec3`.
    #[must_use]
    pub fn from_point(
        p: impl Into<DVec3>,
        v0: impl Into<DVec3>,
        v1: impl Into<DVec3>,
        v2: impl Into<DVec3>,
    ) -> Option<SphericalTriangle> {
        let p = p.into();
        SphericalTriangle::new(v0.into() - p, v1.into() - p, v2.into() - p)
    }

    /// The solid angle Ω (sr).
    #[must_use]
    pub fn solid_angle(&self) -> f32 {
        self.area as f32
    }

    /// The unit vertices `(a, b, c)`.
    #[must_use]
    pub fn vertices(&self) -> (Vec3, Vec3, Vec3) {
        (self.a.as_vec3(), self.b.as_vec3(), self.c.as_vec3())
    }

    /// Whether the direction `w` (any length > 0) lies inside or on the triangle.
    #[must_use]
    pub fn contains(&self, w: Vec3) -> bool {
        let w = w.as_dvec3();
        w.dot(self.n_ab) >= 0.0
            && w.dot(self.n_bc) >= 0.0
            && w.dot(self.n_ca) >= 0.0
            && w != DVec3::ZERO
    }

    /// The density `1/Ω` inside the triangle, 0 outside.
    #[must_use]
    pub fn pdf(&self, w: Vec3) -> f32 {
        if self.contains(w) {
            (1.0 / self.area) as f32
        } else {
            0.0
        }
    }

    /// A direction uniform in solid angle on the triangle (see the type's derivation).
    #[must_use]
    pub fn sample(&self, u: Vec2) -> Vec3 {
        let u = super::unit_square(u);
        let (u0, u1) = (u.x as f64, u.y as f64);
        let sub = u0 * self.area;
        let (sin_a, cos_a) = self.alpha.sin_cos();
        // φ = π + Ω' − α.
        let (sin_phi, cos_phi) = (self.alpha - sub).sin_cos();
        let cos_phi = -cos_phi;
        let k1 = cos_phi + cos_a;
        let k2 = sin_phi - sin_a * self.cos_c;
        let cos_bp =
            (k2 + (k2 * cos_phi - k1 * sin_phi) * cos_a) / ((k2 * sin_phi + k1 * cos_phi) * sin_a);
        let cos_bp = if cos_bp.is_finite() {
            cos_bp.clamp(-1.0, 1.0)
        } else {
            1.0
        };
        let sin_bp = (1.0 - cos_bp * cos_bp).max(0.0).sqrt();
        let cp = (cos_bp * self.a + sin_bp * self.c_perp).normalize();
        // 1 − cos θ = u₁ (1 − c'·b), with 1 − c'·b = |c' − b|²/2.
        let omc = u1 * 0.5 * (cp - self.b).length_squared();
        let sin_theta = (omc * (2.0 - omc)).max(0.0).sqrt();
        let w = (1.0 - omc) * self.b + sin_theta * orthogonal_part(cp, self.b);
        // A sample on an edge can round to a direction a hair outside: pull it back in.
        super::pull_inside(w.normalize(), (self.a + self.b + self.c).normalize(), |v| {
            self.contains(v)
        })
    }

    /// The `u` that [`SphericalTriangle::sample`] maps to `w`; `None` outside the
    /// triangle.
    ///
    /// `c'` is where the great circle through `b` and `w` meets the edge `ac`:
    /// `c' ∥ (b × w) × (c × a)`. Then `u₀ = Ω(a, b, c')/Ω` and
    /// `u₁ = (1 − w·b)/(1 − c'·b) = |w − b|²/|c' − b|²`.
    #[must_use]
    pub fn invert(&self, w: Vec3) -> Option<Vec2> {
        if !self.contains(w) {
            return None;
        }
        let w = w.as_dvec3().normalize();
        let plane = self.b.cross(w);
        let mut cp = plane.cross(self.c.cross(self.a)).normalize_or_zero();
        if cp == DVec3::ZERO {
            // w = b: every u₀ gives it; u₁ = 0.
            return Some(Vec2::new(0.5, 0.0));
        }
        if cp.dot(self.a + self.c) < 0.0 {
            cp = -cp;
        }
        let u0 = area(self.a, self.b, cp) / self.area;
        let d2 = (cp - self.b).length_squared();
        let u1 = if d2 > 0.0 {
            (w - self.b).length_squared() / d2
        } else {
            0.0
        };
        Some(Vec2::new(
            u0.clamp(0.0, 1.0) as f32,
            u1.clamp(0.0, 1.0) as f32,
        ))
    }
}

impl Warp for SphericalTriangle {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        SphericalTriangle::sample(self, u)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        SphericalTriangle::pdf(self, w)
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        SphericalTriangle::invert(self, w)
    }
    fn domain(&self) -> Domain {
        // The cap about the vertex centroid that reaches the farthest vertex.
        let m = self.a + self.b + self.c;
        match m.try_normalize() {
            Some(m) => {
                let reach = [self.a, self.b, self.c]
                    .iter()
                    .map(|v| 0.5 * (*v - m).length_squared())
                    .fold(0.0, f64::max);
                Domain::Cap {
                    axis: m.as_vec3(),
                    one_minus_cos: ((reach * 1.01) as f32).min(2.0),
                }
            }
            None => Domain::Sphere,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn octant_and_degenerate_triangles() {
        let t = SphericalTriangle::new(Vec3::X, Vec3::Y, Vec3::Z).unwrap();
        // The octant: Ω = 4π/8, α = π/2.
        assert!((t.solid_angle() - core::f32::consts::FRAC_PI_2).abs() < 1e-6);
        assert!((t.alpha - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(t.sample(Vec2::new(0.3, 0.0)), Vec3::Y);
        assert_eq!(t.pdf(Vec3::new(-0.6, 0.8, 0.0)), 0.0);
        assert!(SphericalTriangle::new(Vec3::X, Vec3::X, Vec3::Z).is_none());
        assert!(SphericalTriangle::new(Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)).is_none());
        assert!(SphericalTriangle::new(Vec3::ZERO, Vec3::Y, Vec3::Z).is_none());
    }
}
