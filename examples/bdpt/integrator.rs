//! Unidirectional path tracing with next-event estimation, MIS (power heuristic) between
//! BSDF and light sampling, and Russian roulette.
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
//! short.

use glam::{Vec2, Vec3};
use pathmath::camera::Ray;
use pathmath::frame::Frame;
use pathmath::mis::power_heuristic;
use pathmath::sequence::{Independent, Sampler};

use crate::geometry::spawn;
use crate::material::Material;
use crate::scene::Scene;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strategy {
    Bsdf,
    Light,
    Mis,
}

/// Bounces after which Russian roulette starts.
pub const RR_DEPTH: u32 = 3;

/// The radiance arriving along `ray`, one path. Each bounce takes four dimensions from
/// `sampler` (already positioned at this pixel sample; the camera used the first four):
/// the light sample's and the BSDF sample's 2-D points, which is one `sample_4d` block of
/// Sobol (a sphere light with a focus cap also takes its mixture's choice from the light
/// sample's first dimension, rescaled). The discrete choices — which light, which lobe
/// of a non-delta BSDF, whether roulette ends the path — come from `choices`, an
/// [`Independent`] sampler started at the same (stream, index), so every path has its own
/// reproducible generator; a delta vertex (mirror, glass), which takes no light sample,
/// chooses its lobe with its light sample's first dimension instead. `max_depth` bounds the
/// number of bounces (scattering events; roulette usually ends paths long before), as
/// pbrt's `maxDepth` and [`smallpt_radiance`] do: 0 sees only emission, 1 is direct
/// lighting, for every strategy.
pub fn radiance<S: Sampler + ?Sized>(scene: &Scene, mut ray: Ray, sampler: &mut S, choices: &mut Independent, strategy: Strategy, roulette: bool, max_depth: u32) -> Vec3 {
    let mut l = Vec3::ZERO;
    let mut beta = Vec3::ONE;
    // Whether the previous bounce was a delta (or the camera), and its BSDF pdf.
    let (mut delta, mut prev_pdf) = (true, 0.0f32);
    let mut rays = 0;
    for depth in 0..=max_depth {
        rays += 1;
        let Some(hit) = scene.intersect(&ray) else { break };
        let obj = &scene.objects[hit.shape];
        if obj.emission.max_element() > 0.0 {
            let w = if delta {
                1.0
            } else {
                match strategy {
                    Strategy::Bsdf => 1.0,
                    Strategy::Light => 0.0,
                    // The light's density as seen from where this ray started, which is
                    // where the previous vertex drew its light sample (see below).
                    Strategy::Mis => power_heuristic(1, prev_pdf, 1, scene.lights.pdf(ray.origin, ray.direction, hit.shape)),
                }
            };
            l += beta * obj.emission * w;
        }
        // `depth` bounces so far: the last vertex only adds what it emits, so that a path
        // has at most `max_depth` bounces whichever strategy found its light (NEE here
        // would add a path of max_depth + 1; stopping before this vertex, one of
        // max_depth − 1 for BSDF sampling).
        if depth == max_depth {
            break;
        }
        // Shading frame: z is the geometric normal on the side the ray came from.
        let entering = ray.direction.dot(hit.normal) < 0.0;
        let n = if entering { hit.normal } else { -hit.normal };
        let frame = Frame::from_normal(n);
        let wo = frame.to_local(-ray.direction);
        let m = obj.material;

        // Next-event estimation. Four sampler dimensions per bounce (one `sample_4d` of
        // Sobol): the light's and the BSDF's 2-D samples; the discrete choices (which
        // light, which lobe, roulette) come from the path's own generator. The light is
        // sampled from `from`, the point pushed off the surface where the BSDF sample's
        // ray will start too (every non-delta material here reflects only): both
        // strategies then integrate over the same directions of the same point, and their
        // MIS weights sum to 1 for every direction. Sampled from the surface point itself,
        // the two cones of directions towards a light differ by a sliver at its rim
        // (where the BSDF ray, starting higher, still meets the light and the light
        // sample from below does not), where the weights do not sum to 1: 0.009 % of the
        // direct-sphere scene's image (of the +0.024 % it was off; the rest was the ray
        // offset, `geometry::offset`), measured.
        let u_light = sampler.next_2d();
        let u_pick = choices.next_1d();
        if !m.is_delta() && strategy != Strategy::Bsdf {
            let from = crate::geometry::lift(hit.point, n);
            if let Some((light, ls)) = scene.lights.sample(from, u_pick, u_light) {
                let wi_local = frame.to_local(ls.wi);
                let f = m.eval(wo, wi_local);
                if f.max_element() > 0.0 {
                    rays += 1;
                    if scene.unoccluded(from, light, &ls) {
                        let w = if strategy == Strategy::Mis { power_heuristic(1, ls.pdf, 1, m.pdf(wo, wi_local)) } else { 1.0 };
                        l += beta * f * scene.objects[light].emission * (wi_local.z * w / ls.pdf);
                    }
                }
            }
        }

        // Continue the path by sampling the BSDF.
        let u_bsdf = sampler.next_2d();
        // A delta vertex draws no light sample: its light dimensions choose the lobe
        // (reflection or refraction), so that choice is stratified too.
        let u_lobe = if m.is_delta() { u_light.x } else { choices.next_1d() };
        let Some(s) = m.sample(wo, u_bsdf, u_lobe, entering, false) else { break };
        beta *= s.weight;
        delta = s.delta;
        prev_pdf = s.pdf;
        let wi = frame.to_world(s.wi);
        ray = spawn(hit.point, hit.normal, wi);

        if roulette && depth + 1 >= RR_DEPTH {
            let q = beta.max_element().min(0.95);
            if !(choices.next_1d() < q) {
                break;
            }
            beta /= q;
        }
        if beta.max_element() <= 0.0 {
            break;
        }
    }
    crate::geometry::count_rays(rays);
    l
}

/// The sample of the camera for pixel sample: film offset and lens, drawn first.
pub fn camera_ray<S: Sampler + ?Sized>(scene: &Scene, pixel: (u32, u32), sampler: &mut S) -> Ray {
    let offset = sampler.next_2d();
    let lens: Vec2 = sampler.next_2d();
    let film = pathmath::camera::Camera::film(pixel, offset, scene.width, scene.height);
    scene.camera.ray(film, lens)
}

/// smallpt's own estimator, the baseline of the efficiency comparison (chapter 1.5): no
/// light sampling — emission is added wherever a path hits it; cosine-sampled diffuse
/// bounces; the glass's own Fresnel reflectance (Schlick's, on smallpt's scene), with *both* the reflected and the refracted
/// branch traced at the first two bounces and one of them chosen with probability
/// `P = ¼ + ½ Re` afterwards; after five bounces Russian roulette with the surface's
/// largest reflectance. Every random number comes from `rng` (independent, as smallpt's
/// `erand48`). Recursive, as smallpt is; `depth` counts bounces so far, `rays` the rays
/// traced. Glossy surfaces (not in smallpt's scene) are sampled by their own BSDF.
pub fn smallpt_radiance(scene: &Scene, ray: Ray, rng: &mut Independent, depth: u32, max_depth: u32, rays: &mut u64) -> Vec3 {
    *rays += 1;
    let Some(hit) = scene.intersect(&ray) else { return Vec3::ZERO };
    let obj = &scene.objects[hit.shape];
    let e = obj.emission;
    let entering = ray.direction.dot(hit.normal) < 0.0;
    let nl = if entering { hit.normal } else { -hit.normal };
    let (mut f, m) = (obj.material.reflectance(), obj.material);
    let depth = depth + 1;
    if depth > max_depth {
        return e;
    }
    if depth > 5 {
        let p = f.max_element();
        if rng.next_1d() < p {
            f /= p;
        } else {
            return e;
        }
    }
    let mut trace = |d: Vec3, rng: &mut Independent| smallpt_radiance(scene, spawn(hit.point, hit.normal, d), rng, depth, max_depth, rays);
    match m {
        Material::Diffuse(_) => {
            let frame = Frame::from_normal(nl);
            let d = frame.to_world(pathmath::sampling::cosine_hemisphere(rng.next_2d()));
            e + f * trace(d, rng)
        }
        Material::Mirror(_) => e + f * trace(pathmath::vector::reflect(ray.direction, hit.normal), rng),
        Material::Glass { .. } => {
            let refl = pathmath::vector::reflect(ray.direction, nl);
            // The material's own reflectance (Schlick on smallpt's scene, as smallpt).
            let frame = Frame::from_normal(nl);
            let (re, wt) = m.dielectric(frame.to_local(-ray.direction), entering);
            let Some(wt) = wt else {
                return e + f * trace(refl, rng); // total internal reflection
            };
            let tdir = frame.to_world(wt);
            let tr = 1.0 - re;
            if depth > 2 {
                let p = 0.25 + 0.5 * re;
                if rng.next_1d() < p { e + f * trace(refl, rng) * (re / p) } else { e + f * trace(tdir, rng) * (tr / (1.0 - p)) }
            } else {
                e + f * (trace(refl, rng) * re + trace(tdir, rng) * tr)
            }
        }
        Material::Glossy(_) => {
            let frame = Frame::from_normal(nl);
            match m.sample(frame.to_local(-ray.direction), rng.next_2d(), rng.next_1d(), entering, false) {
                Some(s) => e + s.weight * trace(frame.to_world(s.wi), rng),
                None => e,
            }
        }
    }
}
