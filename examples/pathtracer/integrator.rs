//! Unidirectional path tracing with next-event estimation, MIS (power heuristic) between
//! BSDF and light sampling, and Russian roulette: the rendering equation, one bounce per
//! loop iteration (book, chapter 1.5).
//!
//! At every non-delta vertex the path gathers light twice: a light sample (next-event
//! estimation) weighted by `w_light`, and, one bounce later, the emission its BSDF sample
//! happens to hit, weighted by `w_bsdf`; the two weights sum to 1 for every direction,
//! so the sum is unbiased (chapter 1.4). `Strategy::Bsdf` keeps only the second
//! (`w_bsdf = 1`), `Strategy::Light` only the first, except after delta bounces and at
//! the camera, where light sampling cannot help.
//!
//! Russian roulette: after `RR_DEPTH` bounces a path survives with probability
//! `q = min(0.95, max component of its throughput)` and is divided by q if it does:
//! `E[X'] = q · X/q + (1 − q) · 0 = E[X]`, unbiased, and paths that carry little are cut
//! short. The throughput roulette looks at leaves out the η² that radiance gains and loses
//! across a refraction (pbrt-v4's `etaScale`): inside glass a path carries 1/η² of what it
//! will carry out, and roulette on that kills it too often (book, chapter 1.5).

use clap::ValueEnum;
use glam::Vec3;
use pathmath::bsdf::importance_factor;
use pathmath::camera::Ray;
use pathmath::frame::Frame;
use pathmath::mis::power_heuristic;
use pathmath::sequence::{Independent, Sampler};
use pathmath::spawn::{offset_ray_origin, spawn_ray};

use crate::render::Settings;
use crate::scene::Scene;

/// How a path finds light.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Strategy {
    /// BSDF sampling only: light is found where a path happens to hit it.
    Bsdf,
    /// Light sampling (next-event estimation) only, except after delta bounces.
    Light,
    /// Both, weighted by multiple importance sampling (power heuristic).
    Mis,
}

/// Bounces after which Russian roulette starts.
pub const RR_DEPTH: u32 = 3;

/// The radiance arriving along `ray`, one path of at most `settings.max_depth` bounces
/// (0 sees only emission, 1 is direct light, for every strategy), found by
/// `settings.strategy`. Each bounce takes four dimensions from `sampler`, already
/// positioned at this pixel sample after the camera's four: the light sample's and the
/// BSDF sample's 2-D points (one `sample_4d` block of Sobol). The discrete choices —
/// which light, which lobe, whether roulette ends the path — come from `choices`, the
/// path's own generator; a delta vertex, which takes no light sample, chooses its lobe
/// with its light sample's first dimension instead.
pub fn radiance<S: Sampler + ?Sized>(
    scene: &Scene,
    mut ray: Ray,
    sampler: &mut S,
    choices: &mut Independent,
    settings: &Settings,
) -> Vec3 {
    let (strategy, max_depth) = (settings.strategy, settings.max_depth);
    let (mut l, mut beta) = (Vec3::ZERO, Vec3::ONE);
    // Whether the previous bounce was a delta (or the camera), and its BSDF pdf.
    let (mut delta, mut prev_pdf) = (true, 0.0f32);
    // The (η_i/η_o)² that refractions took out of `beta` (radiance carries it), which
    // roulette must not see: inside glass `beta` is 1/η² of what the path will carry out.
    let mut eta_scale = 1.0f32;
    for depth in 0..=max_depth {
        let hit = scene.intersect(&ray);
        let emitted = scene.emitted(hit.as_ref(), ray.direction);
        if emitted.max_element() > 0.0 {
            let w = match strategy {
                _ if delta => 1.0,
                Strategy::Bsdf => 1.0,
                Strategy::Light => 0.0,
                // The light's density from where this ray started, which is where the
                // previous vertex drew its light sample (below).
                Strategy::Mis => power_heuristic(
                    1,
                    prev_pdf,
                    1,
                    scene.light_pdf(hit.map(|h| h.object), ray.origin, ray.direction),
                ),
            };
            l += beta * emitted * w;
        }
        let Some(hit) = hit else {
            break;
        };
        let obj = &scene.objects[hit.object];
        // The last vertex only adds what it emits: a path has at most `max_depth` bounces
        // whichever strategy found its light.
        if depth == max_depth {
            break;
        }
        // The shading frame: z along the outward normal (the library's BSDFs reflect on
        // either side, and its dielectrics take z outwards).
        let frame = Frame::from_normal(hit.normal);
        let wo = frame.to_local(-ray.direction);
        let (bsdf, delta_bsdf) = (&*obj.bsdf, obj.bsdf.is_delta());
        // The point pushed off the surface on `wo`'s side by its error bound: the light is
        // sampled from where a reflected BSDF ray will start too, so both strategies
        // integrate over the directions of the same point and their MIS weights sum to 1.
        let error = hit.error;
        let side = if wo.z >= 0.0 { hit.normal } else { -hit.normal };
        let from = offset_ray_origin(hit.point, error, hit.normal, side);

        // Next-event estimation.
        let u_light = sampler.next_2d();
        let u_pick = choices.next_1d();
        if !delta_bsdf && strategy != Strategy::Bsdf {
            if let Some(e) = scene.sample_light(from, u_pick, u_light) {
                let wi = frame.to_local(e.wi);
                let f = bsdf.eval(wo, wi);
                if f.max_element() > 0.0 && scene.unoccluded(from, &e) {
                    let w = if strategy == Strategy::Mis {
                        power_heuristic(1, e.pdf, 1, bsdf.pdf(wo, wi))
                    } else {
                        1.0
                    };
                    l += beta * f * e.radiance * (wi.z.abs() * w / e.pdf);
                }
            }
        }

        // Continue the path by sampling the BSDF.
        let u_bsdf = sampler.next_2d();
        let u_lobe = if delta_bsdf {
            u_light.x
        } else {
            choices.next_1d()
        };
        let Some(s) = bsdf.sample(wo, u_bsdf, u_lobe) else {
            break;
        };
        beta *= s.weight;
        eta_scale *= importance_factor(bsdf.eta(), wo, s.wi);
        (delta, prev_pdf) = (s.delta, s.pdf);
        ray = spawn_ray(hit.point, error, hit.normal, frame.to_world(s.wi));

        if settings.roulette && depth + 1 >= RR_DEPTH {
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
