//! The harness's own integrator: a unidirectional path tracer with next-event
//! estimation, MIS (power heuristic) and Russian roulette on the library's pieces, and
//! the one-line mistakes of [`crate::testing::wrong::integrators`], each behind its
//! switch where it would be made.

use glam::{Vec2, Vec3};

use super::scenes::Scene;
use crate::bsdf::{Bsdf, importance_factor};
use crate::camera::Ray;
use crate::frame::Frame;
use crate::mis::power_heuristic;
use crate::sequence::{Independent, Sampler};
use crate::shape::SurfacePoint;
use crate::spawn::SEGMENT_T_MAX;
use crate::testing::wrong::integrators::WrongIntegrator;

/// Bounces after which Russian roulette starts.
const RR_DEPTH: u32 = 3;
/// A bound on the bounces of a path, far beyond where roulette ends them (a path of the
/// closed furnace survives a bounce with probability ρ = 0.8: 1000 bounces, 0.8⁹⁹⁷ ≈
/// 10⁻⁹⁷). Each bounce draws 4 numbers from the sampler and at most 3 from `choices`,
/// well inside an [`Independent`] sample's 2¹⁶.
const MAX_DEPTH: u32 = 1000;

/// The radiance arriving along the camera ray `ray` of `scene`: a correct path tracer,
/// the harness's example of an integrator that passes
/// [`verify_integrator`](crate::testing::verify_integrator).
///
/// At every vertex that is not a delta, the path gathers light twice: a light sample
/// (next-event estimation) weighted by the power heuristic, and, one bounce later, the
/// emission its BSDF sample hits, weighted by the complementary heuristic; the two
/// weights sum to 1 for every direction. After a delta bounce (and at the camera) only
/// the second can see light, with weight 1. After three bounces a path survives
/// with probability `q = min(0.95, max of its throughput)` and is divided by `q`; the
/// throughput roulette looks at leaves out the η² that radiance gains and loses across
/// refractions (pbrt-v4's `etaScale`).
///
/// Each bounce takes four dimensions from `sampler` (the light sample's and the BSDF
/// sample's 2-D points); the discrete choices (which light, which lobe, roulette) come
/// from `choices`.
///
/// ```
/// use pathmath::testing::{IntegratorChecks, reference_radiance, verify_integrator};
/// let report = verify_integrator(reference_radiance, &IntegratorChecks::default());
/// assert!(report.passed(), "{report}");
/// ```
pub fn reference_radiance(
    scene: &Scene,
    ray: Ray,
    sampler: &mut dyn Sampler,
    choices: &mut Independent,
) -> Vec3 {
    trace(scene, ray, sampler, choices, None)
}

/// [`reference_radiance`] with `bug` put in.
pub(crate) fn trace(
    scene: &Scene,
    mut ray: Ray,
    sampler: &mut dyn Sampler,
    choices: &mut Independent,
    bug: Option<WrongIntegrator>,
) -> Vec3 {
    use WrongIntegrator as W;
    let is = |b: WrongIntegrator| bug == Some(b);
    let (mut l, mut beta) = (Vec3::ZERO, Vec3::ONE);
    // Whether the previous bounce was a delta (or the camera), its BSDF density, and the
    // point it was at (where its light sample was drawn from, for the MIS weight).
    let (mut delta, mut prev_pdf, mut prev_point) = (true, 0.0f32, ray.origin);
    // The (η_i/η_o)² that refractions took out of `beta`, which roulette must not see.
    let mut eta_scale = 1.0f32;
    for depth in 0..MAX_DEPTH {
        let hit = scene
            .shapes
            .intersect(ray.origin, ray.direction, f64::INFINITY);
        let found = hit.map(|h| h.shape);
        // Emission found by the path: a light hit, or the sky on escaping.
        let emitted = scene.lights.emitted(ray.direction, found);
        if emitted.max_element() > 0.0 {
            let w = if delta || is(W::EmissionCountedTwice) {
                1.0
            } else {
                let mut light_pdf = scene.lights.pdf(prev_point, ray.direction, found);
                if is(W::MisWithoutSelectionProbability) {
                    // The light's own density, without the probability of choosing it.
                    let k = found.map_or(Some(scene.lights.area_lights().len()), |s| {
                        scene.lights.light_of_shape(s)
                    });
                    light_pdf /= k.map_or(1.0, |k| scene.lights.probability(k));
                }
                power_heuristic(1, prev_pdf, 1, light_pdf)
            };
            l += beta * emitted * w;
        }
        let Some(hit) = hit else {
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
        if !bsdf.is_delta() {
            l += beta * sample_ld(scene, &at, &frame, bsdf, wo, (u_pick, u_light), bug);
        } else if is(W::StopsAtFirstDelta) {
            break;
        }

        // Continue the path by sampling the BSDF.
        let u_bsdf = sampler.next_2d();
        let u_lobe = choices.next_1d();
        let s = if is(W::RefractionWithoutEta2) {
            // The importance form: no η² across a refraction.
            bsdf.sample_importance(wo, u_bsdf, u_lobe)
        } else {
            bsdf.sample(wo, u_bsdf, u_lobe)
        };
        let Some(s) = s else {
            break;
        };
        beta *= s.weight;
        if !is(W::RefractionWithoutEta2) {
            eta_scale *= importance_factor(bsdf.eta(), wo, s.wi);
        }
        (delta, prev_pdf, prev_point) = (s.delta, s.pdf, at.point);
        ray = at.spawn_ray(frame.to_world(s.wi));

        if depth + 1 >= RR_DEPTH {
            let q = (beta * eta_scale).max_element().min(0.95);
            if choices.next_1d() >= q {
                break;
            }
            if !is(W::RouletteWithoutOneOverQ) {
                beta /= q;
            }
        }
        if beta.is_nan() || beta.max_element() <= 0.0 {
            break;
        }
    }
    l
}

/// Next-event estimation at the surface point `at` (pbrt-v4's `SampleLd`): a light
/// sample, `f · L · |cos θi| / p` if nothing blocks its shadow ray, weighted by the power
/// heuristic against the BSDF's density. `wo` and the result are in `frame`.
fn sample_ld(
    scene: &Scene,
    at: &SurfacePoint,
    frame: &Frame,
    bsdf: &dyn Bsdf,
    wo: Vec3,
    (u_pick, u): (f32, Vec2),
    bug: Option<WrongIntegrator>,
) -> Vec3 {
    use WrongIntegrator as W;
    let is = |b: WrongIntegrator| bug == Some(b);
    let Some(ls) = scene.lights.sample(at.point, u_pick, u) else {
        return Vec3::ZERO;
    };
    let wi = frame.to_local(ls.wi);
    let f = bsdf.eval(wo, wi);
    if f.is_nan() || f.max_element() <= 0.0 {
        return Vec3::ZERO;
    }
    let visible = if is(W::ShadowRayIgnoresOccluders) {
        true
    } else if is(W::ShadowRayBlockedByItsLight) {
        // A ray towards the light with no end: it meets the light itself.
        let r = at.spawn_ray(ls.wi);
        !scene
            .shapes
            .any_hit(r.origin, r.direction, f64::INFINITY, None)
    } else if let (true, Some(end)) = (is(W::LampLightsItself), &ls.end) {
        // The light's shape left out, whatever the shading point lies on.
        let origin = at.spawn_ray(end.point - at.point).origin;
        let d = end.point.as_dvec3() - origin.as_dvec3();
        !scene.shapes.any_hit(origin, d, SEGMENT_T_MAX, ls.shape)
    } else {
        ls.unoccluded(at, &scene.shapes)
    };
    if !visible {
        return Vec3::ZERO;
    }
    let w = if is(W::EmissionCountedTwice) {
        1.0
    } else {
        power_heuristic(1, ls.pdf, 1, bsdf.pdf(wo, wi))
    };
    let cos = if is(W::NeeWithoutCosine) {
        1.0
    } else {
        wi.z.abs()
    };
    f * ls.radiance * (cos * w / ls.pdf)
}
