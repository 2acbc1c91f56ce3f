//! A scene: shapes, each with a BSDF from `pathmath::bsdf` and the radiance it emits, a
//! camera, its lights (every emissive shape, sampled by `pathmath::light`) and, if it
//! has one, a sky (`pathmath::light::EnvironmentLight`) that rays escaping the scene see.
//!
//! Intersections are the library's (`pathmath::shape`, in f64: smallpt's walls are spheres
//! of radius 10⁵) and hand f32 points and normals to the shading code. With
//! ≤ 12 shapes, most of them walls around everything, a flat list is the acceleration
//! structure: a bounding-volume hierarchy would test about as many boxes.

use std::sync::Arc;

use glam::{DVec3, Vec2, Vec3};
use pathmath::bsdf::Bsdf;
use pathmath::camera::{Camera, Ray};
use pathmath::light::{EnvironmentLight, Light};
use pathmath::shape::{Shape, Shapes};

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
    /// The lights, and the object each one is.
    pub lights: Vec<(usize, Light)>,
    /// Light from infinitely far away, if any.
    pub sky: Option<EnvironmentLight>,
    pub camera: Camera,
    /// The objects' shapes, numbered as the objects are.
    pub shapes: Shapes,
    pub width: u32,
    pub height: u32,
}

/// A light sample from a shading point: the direction, its density (the choice of the
/// light included), the radiance arriving along it, and where its shadow ray ends: at a
/// point of the light that is object `k`, `Some((k, point))`, or nowhere (the sky).
pub struct Emitter {
    pub wi: Vec3,
    pub pdf: f32,
    pub radiance: Vec3,
    pub end: Option<(usize, DVec3)>,
}

impl Scene {
    /// The scene of `objects` under `sky`: every object that emits is a light.
    pub fn new(
        objects: Vec<Object>,
        sky: Option<EnvironmentLight>,
        camera: Camera,
        (width, height): (u32, u32),
    ) -> Scene {
        let lights = objects
            .iter()
            .enumerate()
            .filter(|(_, o)| o.emission.max_element() > 0.0)
            .map(|(k, o)| (k, o.shape.into()))
            .collect();
        Scene {
            shapes: Shapes::new(objects.iter().map(|o| o.shape)),
            objects,
            lights,
            sky,
            camera,
            width,
            height,
        }
    }

    /// The radiance a ray sees emitted: that of the object it hits, or the sky's.
    pub fn emitted(&self, hit: Option<&Hit>, direction: Vec3) -> Vec3 {
        match (hit, &self.sky) {
            (Some(h), _) => self.objects[h.object].emission,
            (None, Some(sky)) => sky.radiance_and_pdf(direction).0,
            (None, None) => Vec3::ZERO,
        }
    }

    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3().normalize());
        let (object, t) = self.shapes.nearest(o, d, f64::INFINITY)?;
        let at = self.objects[object].shape.surface_point(o, d, t);
        Some(Hit {
            point: at.point,
            error: at.error,
            normal: at.normal,
            object,
        })
    }

    /// Whether nothing blocks the shadow ray of `e` from `from` (a point already pushed off
    /// its surface): to the sky, or to the light's point. The light itself is not tested:
    /// the point is the first of it along the segment. The segment stops 10⁻⁶ of its
    /// length short of the light, for rounding: a blocker just before the light still
    /// blocks it.
    pub fn unoccluded(&self, from: Vec3, e: &Emitter) -> bool {
        let o = from.as_dvec3();
        let (d, t_max, light) = match e.end {
            Some((k, to)) => (
                (to - o).normalize(),
                (to - o).length() * (1.0 - 1e-6),
                Some(k),
            ),
            None => (e.wi.as_dvec3().normalize(), f64::INFINITY, None),
        };
        !self.shapes.any_hit(o, d, t_max, light)
    }

    /// The number of lights, the sky included: each is chosen with probability 1/n.
    fn light_count(&self) -> usize {
        self.lights.len() + self.sky.is_some() as usize
    }

    /// A light chosen with `pick ∈ [0, 1)` (1/n each, the sky last) and sampled from `p`.
    pub fn sample_light(&self, p: Vec3, pick: f32, u: Vec2) -> Option<Emitter> {
        let n = self.light_count();
        let mut e = match self
            .lights
            .get(((pick * n as f32) as usize).min(n.max(1) - 1))
        {
            Some(&(k, ref light)) => light.sample(p, u).map(|s| Emitter {
                wi: s.wi,
                pdf: s.pdf,
                radiance: self.objects[k].emission,
                end: Some((k, s.point)),
            }),
            None => self.sky.as_ref()?.sample(u).map(|s| Emitter {
                wi: s.wi,
                pdf: s.pdf,
                radiance: s.radiance,
                end: None,
            }),
        }?;
        e.pdf /= n as f32;
        Some(e)
    }

    /// The density with which [`Scene::sample_light`] from `p` returns the direction `wi`
    /// towards the light that is `object`, or the sky for `None` (0 if it is no light).
    pub fn light_pdf(&self, object: Option<usize>, p: Vec3, wi: Vec3) -> f32 {
        let pdf = match object {
            Some(object) => self
                .lights
                .iter()
                .find(|(k, _)| *k == object)
                .map(|(_, l)| l.pdf(p, wi)),
            None => self.sky.as_ref().map(|sky| sky.radiance_and_pdf(wi).1),
        };
        pdf.unwrap_or(0.0) / self.light_count().max(1) as f32
    }
}
