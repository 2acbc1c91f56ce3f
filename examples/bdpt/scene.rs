//! A scene: shapes with materials and emission, a camera, and its lights (every emissive
//! shape; `lights.rs` samples them). Besides building the scene, two things live here
//! because they need the whole scene: the shadow-ray test, and `focus_lights`, which
//! learns the part of each sphere light that the scene can see.
//!
//! A sphere light may be mostly hidden: smallpt's is a sphere of radius 600 of which only
//! a cap of radius 18 pokes through the ceiling, so from the floor 96 % of the cone it
//! subtends is blocked and cone sampling is no better than BSDF sampling. `focus_lights`
//! finds the cap of the light that shadow rays from scene points reach, and the light
//! then samples that cap by area in a defensive mixture with its cone (`lights.rs`).

use glam::{DVec3, Vec2, Vec3};
use pathmath::camera::{Camera, Ray};

use crate::geometry::{Hit, Shape, Shapes};
use crate::lights::{Cap, Light, LightSample, Lights};
use crate::material::Material;
use crate::render::Film;

pub struct Object {
    pub shape: Shape,
    pub material: Material,
    /// Emitted radiance (both sides of the surface).
    pub emission: Vec3,
}

pub struct Scene {
    pub objects: Vec<Object>,
    pub shapes: Shapes,
    pub lights: Lights,
    /// For each shape, the shapes that may block a shadow ray aimed at it (all the
    /// others), for the shapes that are lights.
    pub occluders: Vec<Option<Shapes>>,
    pub camera: Camera,
    /// How paths become pixels (the camera's box filter, or smallpt's image formation).
    pub film: Film,
    /// Image size.
    pub width: u32,
    pub height: u32,
}

impl Scene {
    pub fn new(objects: Vec<Object>, camera: Camera, width: u32, height: u32) -> Scene {
        let shapes: Vec<Shape> = objects.iter().map(|o| o.shape).collect();
        let lights = Lights::new(&shapes, |k| objects[k].emission.max_element() > 0.0);
        let all = Shapes::new(&shapes);
        let occluders = (0..shapes.len()).map(|k| lights.shapes.contains(&k).then(|| all.without(k))).collect();
        Scene { shapes: all, objects, lights, occluders, camera, film: Film::Camera, width, height }
    }

    /// The unit outward normal of shape `shape` at its point `p`.
    pub fn shape_normal(&self, shape: usize, p: DVec3) -> Vec3 {
        match self.objects[shape].shape {
            Shape::Quad { e0, e1, .. } => e0.cross(e1).normalize().as_vec3(),
            Shape::Sphere { centre, .. } => (p - centre).normalize().as_vec3(),
        }
    }

    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.shapes.nearest(ray, f64::INFINITY)
    }

    /// Whether nothing blocks the segment from `from` — a shading point already pushed off
    /// its surface, where the light sample was drawn — to the point of light `shape` that
    /// the sample `ls` aims at. The ray is aimed at the light point itself, in f64, and the
    /// light is not tested against (its point is its first along the ray, by construction
    /// of the sample; its occluder list leaves it out): every other shape is tested up to
    /// the light point, less 10⁻⁶ of the distance for rounding. Stopping short by a fixed
    /// offset instead lets rays through a blocker that lies just before the light (the
    /// part of smallpt's light above its ceiling: +3.3 % on its image); a ray parallel to
    /// the sample's direction instead of aimed at its point can meet the light before its
    /// end (grazing rays from the Cornell ceiling: −2 %). Both measured, chapter 1.5.
    pub fn unoccluded(&self, from: Vec3, shape: usize, ls: &LightSample) -> bool {
        let o = from.as_dvec3();
        let d = ls.point - o;
        let length = d.length();
        let blockers = self.occluders[shape].as_ref().expect("a light sample aims at a light");
        !blockers.occluded(o, d / length, length * (1.0 - 1e-6))
    }

    /// Learns each sphere light's [`Cap`] (module docs) from the scene points that paths
    /// from `primary` (a film position in [0, 1]² → a camera ray) reach: 32 × 32 camera
    /// rays, up to 4 bounces each by BSDF sampling, 8 cone samples per light at every
    /// non-delta vertex. The cap is around the mean normal of the light points that were
    /// visible, out to their widest angle and a little more (finite sampling misses the
    /// cap's edge; the defensive mixture covers what it still misses). No cap when
    /// fewer than 16 shadow rays arrived or the cap would exceed 60° (a hemisphere's
    /// worth of light is seen: the cone serves). Deterministic.
    pub fn focus_lights(&mut self, primary: impl Fn(Vec2) -> Ray) {
        use pathmath::sequence::{Independent, Sampler};
        let mut rng = Independent::new(0x0066_6f63_7573);
        let mut seen: Vec<Vec<DVec3>> = vec![Vec::new(); self.lights.lights.len()];
        for i in 0..32 * 32u32 {
            rng.start(0, i);
            let mut ray = primary(Vec2::new(((i % 32) as f32 + 0.5) / 32.0, ((i / 32) as f32 + 0.5) / 32.0));
            for _ in 0..4 {
                let Some(hit) = self.intersect(&ray) else { break };
                if self.objects[hit.shape].emission.max_element() > 0.0 {
                    break;
                }
                let m = self.objects[hit.shape].material;
                let entering = ray.direction.dot(hit.normal) < 0.0;
                let n = if entering { hit.normal } else { -hit.normal };
                if !m.is_delta() {
                    for (li, light) in self.lights.lights.iter().enumerate() {
                        let Light::Sphere { centre, radius, .. } = *light else { continue };
                        if (centre - hit.point.as_dvec3()).length_squared() <= radius * radius * (1.0 + 1e-6) {
                            continue; // inside the light: uniform directions, no cone
                        }
                        // The plain cone (no cap yet), from where light samples are drawn.
                        let plain = Light::Sphere { centre, radius, cap: None };
                        let from = crate::geometry::lift(hit.point, n);
                        for _ in 0..8 {
                            let Some(ls) = plain.sample(from, rng.next_2d()) else { continue };
                            if ls.wi.dot(n) > 0.0 && self.unoccluded(from, self.lights.shapes[li], &ls) {
                                seen[li].push((ls.point - centre) / radius);
                            }
                        }
                    }
                }
                let frame = pathmath::frame::Frame::from_normal(n);
                let Some(s) = m.sample(frame.to_local(-ray.direction), rng.next_2d(), rng.next_1d(), entering, false) else { break };
                ray = crate::geometry::spawn(hit.point, hit.normal, frame.to_world(s.wi));
            }
        }
        for (li, normals) in seen.iter().enumerate() {
            if normals.len() < 16 {
                continue;
            }
            let axis = normals.iter().sum::<DVec3>().normalize();
            let widest = normals.iter().map(|n| n.dot(axis).clamp(-1.0, 1.0).acos()).fold(0.0, f64::max);
            // The widest of n angles falls short of the cap's edge by about β/(2n) for
            // points uniform over the cap's area; widening by 4/n (and 0.01°) leaves
            // very little of the seen cap out — and whatever is left out the defensive
            // mixture still covers.
            let beta = widest * (1.0 + 4.0 / normals.len() as f64) + 0.01f64.to_radians();
            if beta < 60f64.to_radians() {
                if let Light::Sphere { cap, .. } = &mut self.lights.lights[li] {
                    *cap = Some(Cap::new(axis, 2.0 * (0.5 * beta).sin().powi(2)));
                }
            }
        }
    }
}
