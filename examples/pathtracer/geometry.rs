//! Shapes: spheres and parallelograms ("quads"). Intersections run in f64 — smallpt's
//! walls are spheres of radius 10⁵, whose quadratic has no digits left in f32 — and hand
//! f32 points and normals to the shading code.

use glam::{DVec3, Vec3};
use pathmath::camera::Ray;

/// A hit: point, unit geometric normal (outward), and the shape's index.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    pub point: Vec3,
    pub normal: Vec3,
    pub shape: usize,
}

#[derive(Clone, Copy, Debug)]
pub enum Shape {
    Sphere { centre: DVec3, radius: f64 },
    /// The parallelogram `corner + s·e0 + t·e1`, s, t ∈ [0, 1]; its normal is e0 × e1.
    Quad { corner: DVec3, e0: DVec3, e1: DVec3 },
}

impl Shape {
    pub fn sphere(centre: [f64; 3], radius: f64) -> Shape {
        Shape::Sphere { centre: DVec3::from_array(centre), radius }
    }

    pub fn quad(corner: [f64; 3], e0: [f64; 3], e1: [f64; 3]) -> Shape {
        Shape::Quad { corner: DVec3::from_array(corner), e0: DVec3::from_array(e0), e1: DVec3::from_array(e1) }
    }

    /// The nearest intersection with `t ∈ (t_min, t_max)`.
    pub fn intersect(&self, origin: DVec3, dir: DVec3, t_min: f64, t_max: f64) -> Option<(f64, DVec3)> {
        match *self {
            Shape::Sphere { centre, radius } => {
                // |o + t d − c|² = r², |d| = 1: t = b ± √(b² − |o − c|² + r²), b = d·(c − o).
                let oc = centre - origin;
                let b = dir.dot(oc);
                let disc = b * b - oc.length_squared() + radius * radius;
                if disc < 0.0 {
                    return None;
                }
                let s = disc.sqrt();
                let t = if b - s > t_min { b - s } else if b + s > t_min { b + s } else { return None };
                if t >= t_max {
                    return None;
                }
                let p = origin + t * dir;
                Some((t, (p - centre) / radius))
            }
            Shape::Quad { corner, e0, e1 } => {
                let n = e0.cross(e1);
                let denom = n.dot(dir);
                if denom.abs() < 1e-12 * n.length() {
                    return None;
                }
                let t = n.dot(corner - origin) / denom;
                if !(t > t_min && t < t_max) {
                    return None;
                }
                let p = origin + t * dir - corner;
                // Coordinates in the (e0, e1) basis via the dual vectors.
                let nn = n.length_squared();
                let s = p.cross(e1).dot(n) / nn;
                let u = e0.cross(p).dot(n) / nn;
                ((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&u)).then(|| (t, n / nn.sqrt()))
            }
        }
    }

    /// Surface area.
    pub fn area(&self) -> f64 {
        match *self {
            Shape::Sphere { radius, .. } => 4.0 * std::f64::consts::PI * radius * radius,
            Shape::Quad { e0, e1, .. } => e0.cross(e1).length(),
        }
    }
}

/// The nearest hit among `shapes` along `ray`, with `t < t_max`.
pub fn nearest(shapes: &[Shape], ray: &Ray, t_max: f64) -> Option<Hit> {
    // Directions are unit length in f32; renormalised in f64 for the quadratic's b² − c.
    let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3().normalize());
    // Ray origins are offset from their surface by `offset(p)` (see `spawn`); a tenth of
    // that keeps the surface they left out of reach.
    let t_min = 0.1 * offset(ray.origin);
    let mut best: Option<Hit> = None;
    let mut t_best = t_max;
    for (k, s) in shapes.iter().enumerate() {
        if let Some((t, n)) = s.intersect(o, d, t_min, t_best) {
            t_best = t;
            best = Some(Hit { point: (o + t * d).as_vec3(), normal: n.as_vec3().normalize(), shape: k });
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spheres_and_quads_are_hit_where_expected() {
        let s = Shape::sphere([0.0, 0.0, -5.0], 1.0);
        let (t, n) = s.intersect(DVec3::ZERO, DVec3::NEG_Z, 1e-9, f64::INFINITY).unwrap();
        assert!((t - 4.0).abs() < 1e-12 && (n - DVec3::Z).length() < 1e-12);
        // From inside: the far side.
        let (t, _) = s.intersect(DVec3::new(0.0, 0.0, -5.0), DVec3::X, 1e-9, f64::INFINITY).unwrap();
        assert!((t - 1.0).abs() < 1e-12);
        // smallpt's wall: radius 1e5, the room inside it; from x = 50 the wall is at
        // x = 1 behind and x = 2·10⁵ + 1 ahead — exact in f64.
        let wall = Shape::sphere([1e5 + 1.0, 40.8, 81.6], 1e5);
        let (t, _) = wall.intersect(DVec3::new(50.0, 40.8, 81.6), DVec3::X, 1e-9, f64::INFINITY).unwrap();
        assert!((t - (2e5 + 1.0 - 50.0)).abs() < 1e-6, "{t}");
        let (t, _) = wall.intersect(DVec3::new(50.0, 40.8, 81.6), DVec3::NEG_X, 1e-9, f64::INFINITY).unwrap();
        assert!((t - 49.0).abs() < 1e-6, "{t}");
        let q = Shape::quad([-1.0, -1.0, -2.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]);
        assert!(q.intersect(DVec3::ZERO, DVec3::NEG_Z, 1e-9, f64::INFINITY).is_some());
        assert!(q.intersect(DVec3::new(1.5, 0.0, 0.0), DVec3::NEG_Z, 1e-9, f64::INFINITY).is_none());
        assert!((q.area() - 4.0).abs() < 1e-12);
    }
}

/// Whether any shape is hit along `ray` before `t_max` (a shadow ray: the first hit
/// decides, the nearest is not needed).
pub fn occluded(shapes: &[Shape], ray: &Ray, t_max: f64) -> bool {
    let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3().normalize());
    let t_min = 0.1 * offset(ray.origin);
    shapes.iter().any(|s| s.intersect(o, d, t_min, t_max).is_some())
}

/// How far a new ray's origin is pushed off the surface it leaves: above the f32
/// rounding of a point (≈ 6e-8 |p|) by a wide margin, and 10⁻⁴ at the unit scale, like
/// smallpt's ε.
pub fn offset(p: Vec3) -> f64 {
    1e-4 * (1.0 + p.abs().max_element() as f64)
}

/// A ray leaving `p` in direction `d`, pushed off the surface with normal `n` to the side
/// `d` goes.
pub fn spawn(p: Vec3, n: Vec3, d: Vec3) -> Ray {
    let side = if d.dot(n) >= 0.0 { n } else { -n };
    Ray { origin: p + side * offset(p) as f32, direction: d }
}
