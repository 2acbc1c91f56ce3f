//! A scene: shapes with materials and emission, a camera, and the lights (every emissive
//! shape), sampled by solid angle — cone sampling towards spheres seen from outside, area
//! sampling converted with `pdf_area_to_solid_angle` otherwise.

use glam::{DVec3, Vec2, Vec3};
use pathmath::camera::{Camera, Ray};
use pathmath::sampling::{Oriented, UniformCone, Warp, uniform_sphere};
use pathmath::solid_angle::{cap_from_sin2, pdf_area_to_solid_angle};

use crate::geometry::{Hit, Shape, Shapes};
use crate::material::Material;

pub struct Object {
    pub shape: Shape,
    pub material: Material,
    /// Emitted radiance (both sides of the surface).
    pub emission: Vec3,
}

pub struct Scene {
    pub objects: Vec<Object>,
    pub shapes: Shapes,
    pub lights: Vec<usize>,
    pub camera: Camera,
    /// Image size.
    pub width: u32,
    pub height: u32,
}

/// A light sample: direction, distance to the light point, emitted radiance, solid-angle
/// pdf (including the choice of the light).
pub struct LightSample {
    pub wi: Vec3,
    pub distance: f64,
    pub radiance: Vec3,
    pub pdf: f32,
}

impl Scene {
    pub fn new(objects: Vec<Object>, camera: Camera, width: u32, height: u32) -> Scene {
        let shapes = Shapes::new(&objects.iter().map(|o| o.shape).collect::<Vec<_>>());
        let lights = (0..objects.len()).filter(|&k| objects[k].emission.max_element() > 0.0).collect();
        Scene { objects, shapes, lights, camera, width, height }
    }

    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.shapes.nearest(ray, f64::INFINITY)
    }

    /// Whether nothing blocks the segment from `ray.origin` to the light point at
    /// `distance`. The segment stops short of its end by a few surface offsets: the
    /// light's own surface lies there (the origin itself was pushed off its surface).
    pub fn visible(&self, ray: &Ray, distance: f64) -> bool {
        !self.shapes.occluded(ray, distance * (1.0 - 1e-5) - 3.0 * crate::geometry::offset(ray.origin))
    }

    /// Samples a light as seen from `p`, choosing a light uniformly with `pick`.
    pub fn sample_light(&self, p: Vec3, pick: f32, u: Vec2) -> Option<LightSample> {
        if self.lights.is_empty() {
            return None;
        }
        let n = self.lights.len();
        let k = self.lights[((pick * n as f32) as usize).min(n - 1)];
        let choose = 1.0 / n as f32;
        let obj = &self.objects[k];
        match obj.shape {
            Shape::Sphere { centre, radius } => {
                let to = centre - p.as_dvec3();
                let d2 = to.length_squared();
                if d2 > radius * radius * (1.0 + 1e-6) {
                    // Outside: the sphere subtends a cone with sin²θmax = r²/d².
                    let cone = subtended_cone(radius * radius / d2);
                    let warp = Oriented::new(cone, (to / d2.sqrt()).as_vec3());
                    let wi = warp.sample(u);
                    // Uniform in the cone by construction: the pdf is 1/(2π(1 − cos θmax))
                    // (warp.pdf(wi) gives the same, with a membership test on top).
                    let pdf = choose / cone.solid_angle();
                    // The near root of |p + t wi − c|² = r²: t = b − √(b² − k) with
                    // b = wi·(c − p) > 0, k = d² − r² > 0, written k / (b + √(b² − k)) so
                    // that a distant light loses no digits. wi lies in the cone, so the
                    // discriminant is ≥ 0 up to rounding (clamped: the tangent point).
                    let (b, k) = (wi.as_dvec3().dot(to), d2 - radius * radius);
                    let distance = k / (b + (b * b - k).max(0.0).sqrt());
                    (pdf > 0.0).then_some(LightSample { wi, distance, radiance: obj.emission, pdf })
                } else {
                    // Inside (the furnace): uniform by area.
                    let n_l = uniform_sphere(u).as_dvec3();
                    self.area_sample(p, centre + radius * n_l, n_l, obj, choose)
                }
            }
            Shape::Quad { corner, e0, e1 } => {
                let q = corner + u.x as f64 * e0 + u.y as f64 * e1;
                self.area_sample(p, q, e0.cross(e1).normalize(), obj, choose)
            }
        }
    }

    fn area_sample(&self, p: Vec3, q: DVec3, n_l: DVec3, obj: &Object, choose: f32) -> Option<LightSample> {
        let d = q - p.as_dvec3();
        let distance = d.length();
        let wi = (d / distance).as_vec3();
        let cos_l = n_l.dot(d / distance).abs() as f32;
        let pdf = pdf_area_to_solid_angle((1.0 / obj.shape.area()) as f32, distance as f32, cos_l) * choose;
        (pdf > 0.0 && pdf.is_finite()).then_some(LightSample { wi, distance, radiance: obj.emission, pdf })
    }

    /// The solid-angle pdf with which `sample_light` from `p` produces the direction `wi`
    /// that hits light shape `k` at `hit`.
    pub fn light_pdf(&self, p: Vec3, wi: Vec3, hit: &Hit) -> f32 {
        let choose = 1.0 / self.lights.len() as f32;
        // The distance from p itself, as `sample_light` measures it (the ray that found
        // the hit started a surface offset away from p).
        let dist = (hit.point - p).length();
        match self.objects[hit.shape].shape {
            Shape::Sphere { centre, radius } => {
                let to = centre - p.as_dvec3();
                let d2 = to.length_squared();
                if d2 > radius * radius * (1.0 + 1e-6) {
                    let cone = subtended_cone(radius * radius / d2);
                    Oriented::new(cone, (to / d2.sqrt()).as_vec3()).pdf(wi) * choose
                } else {
                    let cos_l = hit.normal.dot(wi).abs();
                    pdf_area_to_solid_angle((1.0 / self.objects[hit.shape].shape.area()) as f32, dist, cos_l) * choose
                }
            }
            Shape::Quad { e0, e1, .. } => {
                let cos_l = hit.normal.dot(wi).abs();
                pdf_area_to_solid_angle((1.0 / e0.cross(e1).length()) as f32, dist, cos_l) * choose
            }
        }
    }
}

/// The cone subtended by a sphere with `sin²θmax = s2`, its `1 − cos θmax` from
/// [`cap_from_sin2`] (exact for distant lights, where `1 − √(1 − s2)` is all rounding).
fn subtended_cone(s2: f64) -> UniformCone {
    // At least the smallest f32, so that a sphere too far to resolve is still a cone.
    UniformCone::from_one_minus_cos((cap_from_sin2(s2 as f32) / std::f32::consts::TAU).max(f32::MIN_POSITIVE))
}
