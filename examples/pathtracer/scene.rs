//! A scene: shapes, each with a BSDF from `pathmath::bsdf` and the radiance it emits, a
//! camera, and its lights (every emissive shape, sampled by `pathmath::light`).
//!
//! Intersections run in f64 — smallpt's walls are spheres of radius 10⁵, whose quadratic
//! has no digits left in f32 — and hand f32 points and normals to the shading code. With
//! ≤ 12 shapes, most of them walls around everything, a flat list is the acceleration
//! structure: a bounding-volume hierarchy would test about as many boxes.

use std::sync::Arc;

use glam::{DVec3, Vec2, Vec3};
use pathmath::bsdf::Bsdf;
use pathmath::camera::{Camera, Ray};
use pathmath::light::{Light, LightSample, QuadLight, SphereLight};
use pathmath::spawn::rounding_error;

/// A sphere, or the parallelogram `corner + s e0 + t e1` (s, t ∈ [0, 1]) with its unit
/// normal `e0 × e1 / |e0 × e1|` and the dual vectors of its edges (`q − corner = s e0 +
/// t e1` gives `s = (q − corner)·duals.0`, `t = (q − corner)·duals.1`).
#[derive(Clone, Copy, Debug)]
pub enum Shape {
    Sphere {
        centre: DVec3,
        radius: f64,
    },
    Quad {
        corner: DVec3,
        e0: DVec3,
        e1: DVec3,
        normal: DVec3,
        duals: (DVec3, DVec3),
    },
}

impl Shape {
    pub fn sphere(centre: [f64; 3], radius: f64) -> Shape {
        Shape::Sphere {
            centre: DVec3::from_array(centre),
            radius,
        }
    }

    pub fn quad(corner: [f64; 3], e0: [f64; 3], e1: [f64; 3]) -> Shape {
        let (e0, e1) = (DVec3::from_array(e0), DVec3::from_array(e1));
        let n = e0.cross(e1);
        let nn = n.length_squared();
        Shape::Quad {
            corner: DVec3::from_array(corner),
            e0,
            e1,
            normal: n / nn.sqrt(),
            duals: (e1.cross(n) / nn, n.cross(e0) / nn),
        }
    }

    /// The nearest `t ∈ (0, t_max)` where the ray from `o` along the unit `d` meets the
    /// shape. Rays start off their surface (`pathmath::spawn`), so `t > 0` is enough.
    #[inline(always)] // a speed trick that pays ≥ 10 % (book 1.5, "The compact rewrite")
    pub fn hit(&self, o: DVec3, d: DVec3, t_max: f64) -> Option<f64> {
        match *self {
            Shape::Sphere { centre, radius } => {
                // |o + t d − c|² = r²: t = b ∓ √(b² − k), b = d·(c − o), k = |c − o|² − r².
                let oc = centre - o;
                let b = d.dot(oc);
                let disc = b * b - (oc.length_squared() - radius * radius);
                if disc < 0.0 {
                    return None;
                }
                let s = disc.sqrt();
                let t = if b - s > 0.0 { b - s } else { b + s };
                (t > 0.0 && t < t_max).then_some(t)
            }
            Shape::Quad {
                corner,
                normal,
                duals,
                ..
            } => {
                // Also false for a ray parallel to the plane (t = ±∞ or NaN).
                let t = normal.dot(corner - o) / normal.dot(d);
                if !(t > 0.0 && t < t_max) {
                    return None;
                }
                let q = o + t * d - corner;
                let (s, v) = (q.dot(duals.0), q.dot(duals.1));
                ((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&v)).then_some(t)
            }
        }
    }

    /// The light that this shape is when it emits.
    fn light(&self) -> Light {
        match *self {
            Shape::Sphere { centre, radius } => Light::Sphere(
                SphereLight::new(centre, radius).expect("a sphere light has a positive radius"),
            ),
            Shape::Quad { corner, e0, e1, .. } => Light::Quad(
                QuadLight::new(corner, e0, e1).expect("a quad light has non-parallel edges"),
            ),
        }
    }
}

/// A hit: the point, a bound on its error per coordinate, the unit outward normal of the
/// shape there, and which object.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    pub point: Vec3,
    pub error: Vec3,
    pub normal: Vec3,
    pub object: usize,
}

pub struct Object {
    pub shape: Shape,
    pub bsdf: Arc<dyn Bsdf + Send + Sync>,
    /// Emitted radiance, from both faces.
    pub emission: Vec3,
}

pub struct Scene {
    pub objects: Vec<Object>,
    /// The lights, chosen uniformly, and the object each one is.
    pub lights: Vec<(usize, Light)>,
    pub camera: Camera,
    pub width: u32,
    pub height: u32,
}

impl Scene {
    /// The scene of `objects`: every object that emits is a light.
    pub fn new(objects: Vec<Object>, camera: Camera, (width, height): (u32, u32)) -> Scene {
        let lights = objects
            .iter()
            .enumerate()
            .filter(|(_, o)| o.emission.max_element() > 0.0)
            .map(|(k, o)| (k, o.shape.light()))
            .collect();
        Scene {
            objects,
            lights,
            camera,
            width,
            height,
        }
    }

    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3().normalize());
        let (mut t_best, mut best) = (f64::INFINITY, None);
        for (k, obj) in self.objects.iter().enumerate() {
            if let Some(t) = obj.shape.hit(o, d, t_best) {
                (t_best, best) = (t, Some(k));
            }
        }
        let object = best?;
        let p = o + t_best * d;
        let (normal, size) = match self.objects[object].shape {
            Shape::Sphere { centre, radius } => {
                ((p - centre) / radius, centre.abs().max_element() + radius)
            }
            Shape::Quad {
                corner,
                e0,
                e1,
                normal,
                ..
            } => (
                normal,
                corner.abs().max_element() + e0.abs().max_element() + e1.abs().max_element(),
            ),
        };
        // The f64 point is good to a few f64 ulps of the magnitudes it was computed from
        // (the origin, the distance, the shape's coordinates; the sphere's b − √disc
        // cancels them): 2⁻⁴⁴ of their sum leaves a factor of ~100. Rounding it to f32
        // adds `rounding_error`. A point on y = 0 shows why the first term is needed: its
        // f32 rounding error is ~0, its f64 one is not, and a ray spawned on the wrong side
        // of the floor finds the floor again (−15 % on the direct scenes, tried).
        let computed = ((o.abs().max_element() + t_best + size) * 2f64.powi(-44)) as f32;
        let point = p.as_vec3();
        Some(Hit {
            point,
            error: rounding_error(point) + computed,
            normal: normal.as_vec3().normalize(),
            object,
        })
    }

    /// Whether nothing blocks the segment from `from` (a point already pushed off its
    /// surface) to the point `to` of the light that is object `light`. The light itself is
    /// not tested: `to` is the first point of it along the segment. The segment stops 10⁻⁶
    /// of its length short of the light, for rounding: a blocker just before the light
    /// still blocks it.
    pub fn unoccluded(&self, from: Vec3, light: usize, to: DVec3) -> bool {
        let (o, d) = (from.as_dvec3(), to - from.as_dvec3());
        let length = d.length();
        let blocks = |(k, obj): (usize, &Object)| {
            k != light
                && obj
                    .shape
                    .hit(o, d / length, length * (1.0 - 1e-6))
                    .is_some()
        };
        !self.objects.iter().enumerate().any(blocks)
    }

    /// A light chosen with `pick ∈ [0, 1)` (1/n each) and sampled from `p`: its object
    /// and the sample, whose pdf includes the choice.
    pub fn sample_light(&self, p: Vec3, pick: f32, u: Vec2) -> Option<(usize, LightSample)> {
        let n = self.lights.len();
        let (object, light) = self
            .lights
            .get(((pick * n as f32) as usize).min(n.max(1) - 1))?;
        let s = light.sample(p, u)?;
        Some((
            *object,
            LightSample {
                pdf: s.pdf / n as f32,
                ..s
            },
        ))
    }

    /// The density with which [`Scene::sample_light`] from `p` returns the direction `wi`
    /// towards `object`'s light (0 if it is no light).
    pub fn light_pdf(&self, object: usize, p: Vec3, wi: Vec3) -> f32 {
        let light = self.lights.iter().find(|(k, _)| *k == object);
        light.map_or(0.0, |(_, l)| l.pdf(p, wi) / self.lights.len() as f32)
    }
}
