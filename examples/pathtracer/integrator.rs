//! Unidirectional path tracing with next-event estimation, MIS (power heuristic) between
//! BSDF and light sampling, and Russian roulette: the rendering equation, one bounce per
//! loop iteration (book, chapter 1.5).
//!
//! At every non-delta vertex the path gathers light twice: a light sample (next-event
//! estimation, [`sample_ld`]) weighted by `w_light`, and, one bounce later, the emission
//! its BSDF sample happens to hit, weighted by `w_bsdf`; the two weights sum to 1 for
//! every direction, so the sum is unbiased (chapter 1.4). `Strategy::Bsdf` keeps only the
//! second (`w_bsdf = 1`), `Strategy::Light` only the first, except after delta bounces
//! and at the camera, where light sampling cannot help.
//!
//! Russian roulette: after `RR_DEPTH` bounces a path survives with probability
//! `q = min(0.95, max component of its throughput)` and is divided by q if it does:
//! `E[X'] = q · X/q + (1 − q) · 0 = E[X]`, unbiased, and paths that carry little are cut
//! short. The throughput roulette looks at leaves out the η² that radiance gains and loses
//! across a refraction (pbrt-v4's `etaScale`): inside glass a path carries 1/η² of what it
//! will carry out, and roulette on that kills it too often (book, chapter 1.5).

use glam::{Vec2, Vec3};
use pathmath::bsdf::{Bsdf, importance_factor};
use pathmath::camera::Ray;
use pathmath::frame::Frame;
use pathmath::light::Lights;
use pathmath::mis::power_heuristic;
use pathmath::sequence::{Independent, Sampler};
use pathmath::shape::{Shapes, SurfacePoint};

use crate::film::Estimator;
use crate::scenes::{Material, Scene};

/// How a path finds light.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Strategy {
    /// BSDF sampling only: light is found where a path happens to hit it.
    Bsdf,
    /// Light sampling (next-event estimation) only, except after delta bounces.
    Light,
    /// Both, weighted by multiple importance sampling (power heuristic).
    Mis,
}

/// Bounces after which Russian roulette starts.
const RR_DEPTH: u32 = 3;

/// The path tracer's own settings.
#[derive(Clone, Copy, Debug)]
pub struct Integrator {
    pub strategy: Strategy,
    /// The most bounces of a path: 0 sees only emission, 1 is direct light.
    pub max_depth: u32,
    pub roulette: bool,
}

/// The path tracer on a scene: what one camera sample is worth to the film.
pub struct PathTracer<'a> {
    pub scene: &'a Scene,
    pub integrator: Integrator,
}

impl Estimator for PathTracer<'_> {
    type Scratch = ();
    fn radiance<S: Sampler>(&self, ray: Ray, s: &mut S, c: &mut Independent, _: &mut ()) -> Vec3 {
        let scene = (&self.scene.shapes, &self.scene.lights);
        radiance(scene, &self.integrator, ray, s, c)
    }
}

/// The radiance arriving along `ray` in the scene of `shapes` (each carrying its BSDF) and
/// `lights`, one path of at most `max_depth` bounces, found by `strategy`. Each bounce takes four dimensions from `sampler`, already positioned at
/// this pixel sample after the camera's four: the light sample's and the BSDF sample's
/// 2-D points. The discrete choices — which light, which lobe, whether roulette ends the
/// path — come from `choices`, the path's own generator; a delta vertex, which takes no
/// light sample, chooses its lobe with its light sample's first dimension instead.
pub fn radiance<S: Sampler + ?Sized>(
    (shapes, lights): (&Shapes<Material>, &Lights),
    settings: &Integrator,
    mut ray: Ray,
    sampler: &mut S,
    choices: &mut Independent,
) -> Vec3 {
    let Integrator {
        strategy,
        max_depth,
        roulette,
    } = *settings;
    let (mut l, mut beta) = (Vec3::ZERO, Vec3::ONE);
    // Whether the previous bounce was a delta (or the camera), its BSDF pdf, and the
    // point it was at (where its light sample was drawn from, for the MIS weight).
    let (mut delta, mut prev_pdf, mut prev_point) = (true, 0.0f32, ray.origin);
    // The (η_i/η_o)² that refractions took out of `beta` (radiance carries it), which
    // roulette must not see: inside glass `beta` is 1/η² of what the path will carry out.
    let mut eta_scale = 1.0f32;
    for depth in 0..=max_depth {
        let hit = shapes.intersect(ray.origin, ray.direction, f64::INFINITY);
        let found = hit.map(|h| h.shape);
        let emitted = lights.emitted(ray.direction, found);
        if emitted.max_element() > 0.0 {
            let w = match strategy {
                _ if delta => 1.0,
                Strategy::Bsdf => 1.0,
                Strategy::Light => 0.0,
                Strategy::Mis => {
                    let light_pdf = lights.pdf(prev_point, ray.direction, found);
                    power_heuristic(1, prev_pdf, 1, light_pdf)
                }
            };
            l += beta * emitted * w;
        }
        // The last vertex only adds what it emits: a path has at most `max_depth` bounces
        // whichever strategy found its light.
        let Some(hit) = hit.filter(|_| depth < max_depth) else {
            break;
        };
        // The shading frame: z along the outward normal (the library's BSDFs reflect on
        // either side, and its dielectrics take z outwards).
        let at = hit.surface;
        let frame = Frame::from_normal(at.normal);
        let wo = frame.to_local(-ray.direction);
        let bsdf = &**hit.payload;

        // Next-event estimation.
        let u_light = sampler.next_2d();
        let u_pick = choices.next_1d();
        if !bsdf.is_delta() && strategy != Strategy::Bsdf {
            let mis = strategy == Strategy::Mis;
            l += beta
                * sample_ld(
                    (shapes, lights),
                    &at,
                    &frame,
                    bsdf,
                    wo,
                    (u_pick, u_light),
                    mis,
                );
        }

        // Continue the path by sampling the BSDF.
        let u_bsdf = sampler.next_2d();
        let u_lobe = if bsdf.is_delta() {
            u_light.x
        } else {
            choices.next_1d()
        };
        let Some(s) = bsdf.sample(wo, u_bsdf, u_lobe) else {
            break;
        };
        beta *= s.weight;
        eta_scale *= importance_factor(bsdf.eta(), wo, s.wi);
        (delta, prev_pdf, prev_point) = (s.delta, s.pdf, at.point);
        ray = at.spawn_ray(frame.to_world(s.wi));

        if roulette && depth + 1 >= RR_DEPTH {
            let q = (beta * eta_scale).max_element().min(0.95);
            if !(choices.next_1d() < q) {
                break;
            }
            beta /= q;
        }
        if beta.max_element() <= 0.0 {
            break;
        }
    }
    l
}

/// Next-event estimation at the surface point `at` (pbrt-v4's `SampleLd`): a light
/// sample, `f · L · |cos θi| / p` if nothing blocks its shadow ray, weighted by the power
/// heuristic against the BSDF's density when `mis`. `wo` and the result are in `frame`.
fn sample_ld(
    (shapes, lights): (&Shapes<Material>, &Lights),
    at: &SurfacePoint,
    frame: &Frame,
    bsdf: &dyn Bsdf,
    wo: Vec3,
    (u_pick, u): (f32, Vec2),
    mis: bool,
) -> Vec3 {
    let Some(ls) = lights.sample(at.point, u_pick, u) else {
        return Vec3::ZERO;
    };
    let wi = frame.to_local(ls.wi);
    let f = bsdf.eval(wo, wi);
    if !(f.max_element() > 0.0) || !ls.unoccluded(at, shapes) {
        return Vec3::ZERO;
    }
    let w = if mis {
        power_heuristic(1, ls.pdf, 1, bsdf.pdf(wo, wi))
    } else {
        1.0
    };
    f * ls.radiance * (wi.z.abs() * w / ls.pdf)
}
