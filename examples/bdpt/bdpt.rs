//! Bidirectional path tracing (Veach's thesis, chapter 10; pbrt-v3, section 16.3), with
//! multiple importance sampling over every strategy of each path length.
//!
//! Each pixel sample traces two subpaths: one from the eye, `z₀ z₁ … z_{t−1}` (z₀ the
//! pinhole), and one from a light, `y₀ y₁ … y_{s−1}` (y₀ a point of a light's surface,
//! leaving it in a cosine-distributed direction). Every pair of prefixes is joined into a
//! path of `n = s + t` vertices by one more segment, `y_{s−1} ↔ z_{t−1}`, and each path of
//! n vertices can be made by n strategies: `s = 0` (the eye subpath hits the light, as BSDF
//! sampling), `s = 1` (a light sample from `z_{t−1}`, next-event estimation), `s ≥ 2,
//! t ≥ 2` (a shadow ray between two subpaths), and `t = 1` (the light subpath's vertex
//! seen by the eye directly: *light tracing*, which is splatted onto whichever pixel it
//! lands in). `t = 0` (a light subpath entering the pinhole) is impossible, and `s = 1,
//! t = 1` is left out (the eye seeing a light is found by `s = 0`, at no variance).
//!
//! Light tracing is what a unidirectional path tracer lacks: the caustic under smallpt's
//! glass sphere is a path eye → floor → glass → glass → light, whose only strategies are
//! `s = 0` (a BSDF sample from the floor that happens to go through the glass to the light)
//! and `t = 1` (light through the glass onto the floor, seen by the eye); a connection next
//! to a glass vertex is impossible (its BSDF is a delta).
//!
//! **The weights.** Write a path from its light end, `x₀ = y₀ … x_{n−1} = z₀`, and let
//! `p_L(x_i)` be the density (per unit area) with which the light subpath makes x_i from
//! the vertices before it, `p_E(x_i)` the density with which the eye subpath makes it from
//! the vertices after it. Strategy k makes `x₀ … x_{k−1}` from the light and the rest from
//! the eye, so its density is `p_k = o_k · Π_{0<i<k} p_L(x_i) · Π_{i≥k} p_E(x_i)` for k ≥ 1
//! and `p_0 = Π p_E(x_i)`, where `o_k` is the density of x₀: the light sample's (converted
//! to area) for k = 1, the emission sampler's for k ≥ 2 — two different samplers, each
//! weighted by its own density, as MIS requires. The power heuristic gives strategy s the
//! weight `w_s = p_s² / Σ_k p_k²`; computed as `1 / Σ_k (p_k/p_s)²`, every ratio is a
//! product of a few `p_E/p_L` near the connection (recomputed for it) and far from it
//! (stored as the subpaths were traced). The sum runs over the strategies that can make the
//! path: not one that connects at a delta vertex (mirror, glass). A density *through* a
//! delta vertex — `p_E(x_{i−1})` and `p_L(x_{i+1})` for a delta `x_i` — is a Dirac delta,
//! the same one in both directions: it appears in a ratio of two admissible strategies
//! either not at all or once above and once below, and is set to 1 (pbrt's `remap0`, here
//! applied only to deltas: a density that is 0 because a sampler cannot make the vertex
//! stays 0, so that strategy's weight is 0 and the others sum to 1 without it).
//!
//! **Specular chains.** A run of delta vertices `x_a … x_b` between the non-delta
//! `x_{a−1}` and `x_{b+1}` is made whole by every strategy that can make the path: from
//! the light's side, by the direction sampled at `x_{a−1}`, or from the eye's, by the one
//! at `x_{b+1}`. Through the chain, a direction's density `p_ω` at `x_{a−1}` becomes a
//! density per unit area at `x_{b+1}` of `p_ω G_c / |cos θ_{a−1}|`, and the eye's at
//! `x_{b+1}` one at `x_{a−1}` of `p_ω' G_c / |cos θ_{b+1}|`, where `G_c` is the chain's
//! generalized geometry term, the same both ways (reciprocity; with both ends in one
//! medium — across a change of medium the two differ by η², and the weights, still a
//! partition of unity, are a little off their best). So the two compare as
//! their densities per projected solid angle, `p_ω / |cos θ_{a−1}|` against
//! `p_ω' / |cos θ_{b+1}|`, and `G_c` cancels: [`density`] stores the chain's two ends so
//! (as Mitsuba 0.6's `Path::miWeight` converts them). Per unit area at `x_a` and `x_b`
//! instead — pbrt's choice — the ratio picks up `(d(x_b, x_{b+1}) / d(x_{a−1}, x_a))²`
//! (times cosines): for the caustic under a glass ball resting on the floor, a short hop
//! below the ball against a long one to the light, which handed the caustic to BSDF
//! sampling and its rare, bright samples.
//!
//! Every strategy's estimate, `f(path) / p_s`, is divided by the density with which the
//! path was actually made — Russian roulette's survival probabilities included — while the
//! weights leave roulette out: the weights are any partition of unity over the strategies,
//! and each term is unbiased, so the sum is. Across a refraction the eye subpaths carry
//! radiance (the BSDFs' `sample`, with its η²) and the light subpaths importance
//! (`sample_importance`, without it); roulette on the eye side looks at the throughput
//! with the η² left out (`Material::eta_scale`, pbrt-v4's `etaScale`), and a connection
//! inside glass is impossible (a delta vertex).
//!
//! **The eye's importance.** Pixel j measures `I_j = ∫ K_j(p) L(p) dp` over raster
//! positions p, with the filter `K_j` the camera samples (a box of one pixel). A direction ω from the pinhole meets the film at p(ω), and
//! `dp = J(ω) dω` with `J = (pixels per unit at depth 1)² / cos³θ`, so a light subpath's
//! vertex y adds to pixel j
//! `β_y f(y) |cos θ_y| / d² · K_j(p) J(ω)` — the pinhole's importance `W_j = K_j J`
//! (pbrt-v4's `We`, 1/(A cos⁴θ) over a film of area A at depth 1, times the cos θ at the
//! eye of its measurement) — averaged over all `M = pixels × spp` light subpaths of the image. For
//! the weights, the eye strategies of pixel j take `spp` samples with film density `K_j`
//! and light tracing M with its own, so the eye's density of z₁ enters as `K_j J / pixels`
//! in the same units: `Camera::pdf_direction` for the box filter.
//!
//! **The pieces.** The scenes are the renderers' shared ones (`../render/scenes.rs`), their
//! shapes, intersections, shadow rays and light samples the library's (`pathmath::shape`,
//! `pathmath::light::Lights`); light subpaths start at `Light::sample_emission`,
//! rays leave surfaces by `pathmath::spawn`, and the eye is `pathmath::camera::Camera`
//! (`film_of`, and `pdf_direction`, its raster Jacobian over the pixel count).
//!
//! **Cost.** Sphere lights with a visible cap emit from the cap only (`Light::sample_emission`
//! says why that is unbiased: paths from outside the cap get emission density 0, and the
//! weights give them to `s = 0` and `s = 1`); splats from both threads are summed exactly
//! in fixed point, 2⁻³² units in 128 bits per channel ([`Splats`]), so that the image is
//! the same for any thread count; shadow rays whose weighted contribution c is below a
//! threshold τ (a tenth of the image's mean, from 1024 of its own samples) are traced
//! with probability c/τ and count τ if unblocked ([`shadow_roulette`],
//! [`roulette_threshold`]). A sample still costs about four times a unidirectional one
//! (the book's appendix has the measurements).

use std::sync::atomic::{AtomicU64, Ordering};

use glam::{Vec2, Vec3};
use pathmath::bsdf::{Bsdf, importance_factor};
use pathmath::camera::{Camera, Ray};
use pathmath::frame::Frame;
use pathmath::light::AreaLight;
use pathmath::sequence::{Independent, Sampler};
use pathmath::shape::SurfacePoint;

use crate::film::Estimator;
use crate::scenes::Scene;

/// Bounces after which Russian roulette starts.
const RR_DEPTH: u32 = 3;

/// Light tracing's contributions to the image, summed exactly (fixed point, 2⁻³² units,
/// 128 bits per channel as two atomic words) so that the sum does not depend on the order
/// in which threads add, and the image not on the thread count.
pub struct Splats {
    lo: Vec<AtomicU64>,
    hi: Vec<AtomicU64>,
}

const SPLAT_SCALE: f64 = 4_294_967_296.0;

impl Splats {
    pub fn new(pixels: usize) -> Splats {
        let words = || (0..3 * pixels).map(|_| AtomicU64::new(0)).collect();
        Splats {
            lo: words(),
            hi: words(),
        }
    }

    /// Adds `c` (finite, ≥ 0, below 2⁶⁰: the caller checks) to pixel `index`.
    fn add(&self, index: usize, c: Vec3) {
        for (k, v) in c.to_array().into_iter().enumerate() {
            let x = (v as f64 * SPLAT_SCALE).round() as u128;
            if x == 0 {
                continue;
            }
            let (lo, hi) = (x as u64, (x >> 64) as u64);
            let i = 3 * index + k;
            let prev = self.lo[i].fetch_add(lo, Ordering::Relaxed);
            let carry = prev.overflowing_add(lo).1 as u64;
            if hi + carry > 0 {
                self.hi[i].fetch_add(hi + carry, Ordering::Relaxed);
            }
        }
    }

    /// The sum added to pixel `index`.
    pub fn get(&self, index: usize) -> Vec3 {
        let channel = |i: usize| {
            let hi = (self.hi[i].load(Ordering::Relaxed) as u128) << 64;
            ((hi | self.lo[i].load(Ordering::Relaxed) as u128) as f64 / SPLAT_SCALE) as f32
        };
        Vec3::new(
            channel(3 * index),
            channel(3 * index + 1),
            channel(3 * index + 2),
        )
    }
}

/// What a bidirectional render shares: the pinhole, the splats, and the number of light
/// subpaths the image will have traced (M, by which splats are divided).
pub struct Bidir {
    pub camera: Camera,
    pub width: u32,
    pub height: u32,
    pub splats: Splats,
    pub light_paths: f64,
    /// Shadow rays carrying less than this are traced by Russian roulette
    /// ([`shadow_roulette`]).
    pub threshold: f32,
    /// Splats that were NaN or infinite: counted, dropped.
    pub non_finite: AtomicU64,
    /// Render only this family's weighted share (`--only`; `None`: all of them).
    pub only: Option<Family>,
}

/// The four families of strategies (module docs), by what makes a path's last joint. The
/// weights are a partition of unity over all of them, so the images of the four, each
/// rendered alone with the same seed, add up to the whole render (its random numbers are
/// drawn whichever family is kept): a picture of which strategy carries which light
/// (pbrt-v4's `visualizestrategies`, by family).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Family {
    /// `s = 0`: the eye subpath meets a light (BSDF sampling).
    Emission,
    /// `s = 1`: a light sample from an eye vertex (next-event estimation).
    Nee,
    /// `s ≥ 2, t ≥ 2`: a shadow ray between the two subpaths.
    Connection,
    /// `t = 1`: a light subpath's vertex seen by the eye, splatted.
    LightTracing,
}

impl Bidir {
    /// Whether the render adds `family`'s contributions.
    fn adds(&self, family: Family) -> bool {
        self.only.is_none_or(|f| f == family)
    }
}

impl Bidir {
    /// What a render of `scene` with `spp` samples per pixel shares; an error for a thin
    /// lens (light subpaths would have to be joined to points of the lens: not
    /// implemented) and for a sky (light subpaths do not start at it).
    pub fn new(scene: &Scene, spp: u32, max_depth: u32, roulette: bool) -> Result<Bidir, String> {
        if scene.camera.aperture_radius() > 0.0 {
            return Err("bdpt needs a pinhole camera: light paths are joined to the eye at the pinhole (no --aperture)".into());
        }
        if scene.lights.sky().is_some() {
            return Err(
                "bdpt does not render skies: its light subpaths start at the scene's lights".into(),
            );
        }
        let (width, height) = (scene.width, scene.height);
        let mut bidir = Bidir {
            camera: scene.camera,
            width,
            height,
            splats: Splats::new((width * height) as usize),
            light_paths: width as f64 * height as f64 * spp as f64,
            threshold: 0.0,
            non_finite: AtomicU64::new(0),
            only: None,
        };
        bidir.threshold = roulette_threshold(scene, &bidir, max_depth, roulette);
        Ok(bidir)
    }

    /// The eye as the first vertex of a subpath.
    fn eye(&self) -> Vertex {
        Vertex::eye(&self.camera)
    }

    /// `|dp/dω|` at the unit direction `w` from the eye: raster area per solid angle (0
    /// outside the film).
    fn jacobian(&self, w: Vec3) -> f32 {
        self.camera.pdf_direction(w) * (self.width * self.height) as f32
    }

    /// The pixel (rows top to bottom) whose box the direction `w` from the eye lands in.
    fn pixel(&self, w: Vec3) -> Option<usize> {
        let s = self.camera.film_of(w)?;
        let x = ((s.x * self.width as f32) as u32).min(self.width - 1);
        let y = ((s.y * self.height as f32) as u32).min(self.height - 1);
        Some((y * self.width + x) as usize)
    }
}

#[derive(Clone, Copy, Debug)]
struct Vertex {
    p: Vec3,
    /// A bound on the error of `p` per coordinate (for spawning rays from it).
    error: Vec3,
    /// Unit outward geometric normal (the eye's: its view direction).
    n: Vec3,
    /// The object it lies on (`usize::MAX` for the eye).
    object: usize,
    /// The subpath's throughput up to this vertex (its BSDF not included).
    beta: Vec3,
    /// Unit direction towards the previous vertex of its subpath (zero at its start).
    back: Vec3,
    /// Whether its BSDF is a delta (no connection here).
    delta: bool,
    /// Area densities of this vertex: from its own subpath, and from the other side
    /// (stored once the next vertex is sampled; recomputed at connections).
    pdf_fwd: f32,
    pdf_rev: f32,
}

impl Vertex {
    /// The pinhole `camera`'s eye as the first vertex of a subpath (`object` =
    /// `usize::MAX` marks it).
    fn eye(camera: &Camera) -> Vertex {
        Vertex {
            p: camera.eye(),
            error: Vec3::ZERO,
            n: camera.forward(),
            object: usize::MAX,
            beta: Vec3::ONE,
            back: Vec3::ZERO,
            delta: false,
            pdf_fwd: 1.0,
            pdf_rev: 0.0,
        }
    }

    /// The vertex as a surface point: where rays and shadow segments leave it.
    fn surface(&self) -> SurfacePoint {
        SurfacePoint {
            point: self.p,
            error: self.error,
            normal: self.n,
            front: true,
        }
    }
}

/// One vertex of a whole path for the weights: `p_E`, `p_L` and whether it is a delta.
#[derive(Clone, Copy, Debug, Default)]
struct Dens {
    pe: f32,
    pl: f32,
    delta: bool,
}

/// The power-heuristic weight of strategy `s` for the path `x` (light end first), with
/// `o1`, `o2` the densities of `x₀` under light sampling and emission sampling (module
/// docs).
fn weight(x: &[Dens], s: usize, o1: f32, o2: f32) -> f32 {
    let n = x.len();
    // Densities through a delta vertex are the same Dirac delta both ways: 1.
    let pe = |i: usize| {
        if i + 2 < n && x[i + 1].delta {
            1.0
        } else {
            x[i].pe as f64
        }
    };
    let pl = |i: usize| {
        if i >= 1 && x[i - 1].delta {
            1.0
        } else {
            x[i].pl as f64
        }
    };
    // Strategy k joins x_{k−1} and x_k; k = 1 needs t ≥ 2 (no s = t = 1).
    let valid =
        |k: usize| k == 0 || (k < n && !x[k - 1].delta && !x[k].delta && (k != 1 || n >= 3));
    let (o1, o2) = (o1 as f64, o2 as f64);
    let mut sum = 1.0f64;
    let mut add = |k: usize, r: f64| {
        // An infinite ratio (a strategy infinitely likelier) makes the weight 0; a NaN
        // comes only from 0 · ∞, a strategy that cannot make the path.
        if k != s && valid(k) && !r.is_nan() {
            sum += r * r;
        }
    };
    // Fewer light vertices: r_k = p_k / p_s.
    if s >= 2 {
        let mut r = 1.0;
        for k in (2..s).rev() {
            r *= pe(k) / pl(k);
            add(k, r);
        }
        // r now holds p_2/p_s; p_1/p_2 and p_0/p_2 bring in the two samplers of x₀.
        let common = r * pe(1) / (o2 * pl(1));
        add(1, common * o1);
        add(0, common * pe(0));
    } else if s == 1 {
        add(0, pe(0) / o1);
    }
    // More light vertices.
    if s == 0 {
        add(1, o1 / pe(0));
    }
    let mut r = match s {
        0 => o2 / pe(0),
        1 => o2 / o1,
        _ => 1.0,
    };
    for k in s.max(1) + 1..n {
        let i = k - 1;
        r *= pl(i) / pe(i);
        add(k, r);
    }
    (1.0 / sum) as f32
}

/// Solid-angle density with which the BSDF at `v` samples `to` after arriving from `from`
/// (unit directions leaving `v`); 0 at a delta vertex and at the eye. (The library's BSDFs
/// sample importance with the same density as radiance.)
fn pdf_dir(scene: &Scene, v: &Vertex, from: Vec3, to: Vec3) -> f32 {
    if v.delta || v.object == usize::MAX {
        return 0.0;
    }
    let frame = Frame::from_normal(v.n);
    material(scene, v.object).pdf(frame.to_local(from), frame.to_local(to))
}

/// The BSDF of shape `k`.
fn material(scene: &Scene, k: usize) -> &dyn Bsdf {
    &**scene
        .shapes
        .get(k)
        .expect("a vertex's shape is the scene's")
        .1
}

/// The BSDF at `v` between the unit directions `from` (its subpath's side) and `to`:
/// for radiance on the eye's subpath, for importance on the light's (0 at a delta vertex).
fn bsdf(scene: &Scene, v: &Vertex, from: Vec3, to: Vec3, light_side: bool) -> Vec3 {
    let frame = Frame::from_normal(v.n);
    let (wo, wi) = (frame.to_local(from), frame.to_local(to));
    let b = material(scene, v.object);
    if light_side {
        b.eval_importance(wo, wi)
    } else {
        b.eval(wo, wi)
    }
}

/// The density with which a subpath at `from` makes `to` by sampling the direction to it
/// with solid-angle density `pdf`, in the measure the weights compare it in: per unit area
/// at `to` (`pdf · |cos θ_to| / d²`), but per unit projected solid angle at `from`
/// (`pdf / |cos θ_from|`) where `to` is a delta vertex and `from` is not — an end of a
/// specular chain (module docs: specular chains).
fn density(pdf: f32, from: &Vertex, to: &Vertex) -> f32 {
    let d = to.p - from.p;
    let d2 = d.length_squared();
    let w = d / d2.sqrt();
    if to.delta && !from.delta {
        pdf / from.n.dot(w).abs()
    } else {
        pdf * to.n.dot(w).abs() / d2
    }
}

/// The light-sampling density (per unit area) of light vertex `light` from vertex `v`, as
/// next-event estimation from `v` draws it (`Lights::sample` from `v`'s point).
fn nee_density(scene: &Scene, v: &Vertex, light: &Vertex) -> f32 {
    let dist = light.p - v.p;
    let pdf = scene.lights.pdf(v.p, dist.normalize(), Some(light.object));
    pdf * light.n.dot(dist).abs() / (dist.length_squared() * dist.length())
}

/// Whether nothing blocks the segment between two vertices, each pushed off its surface
/// towards the other (`Shapes::unoccluded`).
fn visible(scene: &Scene, a: &SurfacePoint, b: &Vertex) -> bool {
    scene.shapes.unoccluded(a, &b.surface(), None)
}

/// The area light that shape `k` is, if it emits, and the probability of choosing it.
fn light_of(scene: &Scene, k: usize) -> Option<(&AreaLight, f32)> {
    let j = scene.lights.light_of_shape(k)?;
    Some((&scene.lights.area_lights()[j], scene.lights.probability(j)))
}

/// The area density with which a light subpath starts at the point of shape `k` whose
/// outward normal is `n` (the choice of the light included; 0 if `k` is no light).
fn emission_pdf_area(scene: &Scene, k: usize, n: Vec3) -> f32 {
    light_of(scene, k).map_or(0.0, |(a, p)| a.light.emission_pdf_area(n) * p)
}

/// The solid-angle density with which a light subpath leaves that point along `dir`.
fn emission_pdf_dir(scene: &Scene, k: usize, n: Vec3, dir: Vec3, eye: Vec3) -> f32 {
    light_of(scene, k).map_or(0.0, |(a, _)| a.light.emission_pdf_direction(eye, n, dir))
}

/// Extends a subpath whose last vertex is where `ray` starts: up to `max` vertices in all,
/// a BSDF sample at each (two sampler dimensions; lobe choices and roulette from
/// `choices`), storing each vertex's forward density and its predecessor's reverse one;
/// `importance` for a light subpath (the BSDFs' importance form: see `pathmath::bsdf`).
#[allow(clippy::too_many_arguments)]
fn walk<S: Sampler + ?Sized>(
    scene: &Scene,
    mut ray: Ray,
    mut beta: Vec3,
    mut pdf_w: f32,
    sampler: &mut S,
    choices: &mut Independent,
    max: usize,
    roulette: bool,
    importance: bool,
    path: &mut Vec<Vertex>,
) {
    let start = beta.max_element();
    let (mut bounces, mut eta_scale) = (0, 1.0f32);
    while path.len() < max {
        let Some(found) = scene
            .shapes
            .intersect(ray.origin, ray.direction, f64::INFINITY)
        else {
            break;
        };
        let (b, hit) = (&**found.payload, found.surface);
        let prev = path.len() - 1;
        let back = -ray.direction;
        let mut v = Vertex {
            p: hit.point,
            error: hit.error,
            n: hit.normal,
            object: found.shape,
            beta,
            back,
            delta: b.is_delta(),
            pdf_fwd: 0.0,
            pdf_rev: 0.0,
        };
        v.pdf_fwd = density(pdf_w, &path[prev], &v);
        path.push(v);
        if path.len() >= max {
            break;
        }
        let frame = Frame::from_normal(hit.normal);
        let wo = frame.to_local(back);
        let u = sampler.next_2d();
        let lobe = if b.is_delta() { u.x } else { choices.next_1d() };
        let s = if importance {
            b.sample_importance(wo, u, lobe)
        } else {
            b.sample(wo, u, lobe)
        };
        let Some(s) = s else { break };
        // The density of the previous vertex seen from here, arriving along the sample.
        let rev = if s.delta { 0.0 } else { b.pdf(s.wi, wo) };
        if path[prev].object != usize::MAX {
            path[prev].pdf_rev = density(rev, &path[prev + 1], &path[prev]);
        }
        beta *= s.weight;
        if !importance {
            eta_scale *= importance_factor(b.eta(), wo, s.wi);
        }
        pdf_w = if s.delta { 0.0 } else { s.pdf };
        ray = hit.spawn_ray(frame.to_world(s.wi));
        bounces += 1;
        if roulette && bounces >= RR_DEPTH {
            // Roulette leaves out the η² radiance carries through glass (see pathtracer).
            let q = ((beta * eta_scale).max_element() / start).min(0.95);
            if !(choices.next_1d() < q) {
                break;
            }
            beta /= q;
        }
        if !(beta.max_element() > 0.0) {
            break;
        }
    }
}

/// The threshold of [`shadow_roulette`]: a tenth of the image's mean radiance (the
/// largest channel), estimated from 32 × 32 of `bidir`'s own samples through the film
/// with every shadow ray traced (deterministic, a few milliseconds). 0 — every shadow ray
/// traced — if the image is black. A shadow ray below it adds at most `threshold · size`
/// to the variance of its sample, a tenth of `L · size`: small beside a path's own
/// variance, typically ≳ L² (the book's appendix has the measurements).
fn roulette_threshold(scene: &Scene, bidir: &Bidir, max_depth: u32, roulette: bool) -> f32 {
    let (mut sampler, mut choices) = (
        Independent::new(0x7468_7265_7368),
        Independent::new(0x6f6c_6473),
    );
    let (n, mut scratch) = (32 * 32u32, Scratch::default());
    // The estimate's splats go to a film of their own: `n` light subpaths, whose splats'
    // mean over the pixels is light tracing's share of the image's mean.
    let probe = Bidir {
        camera: bidir.camera,
        width: bidir.width,
        height: bidir.height,
        splats: Splats::new((bidir.width * bidir.height) as usize),
        light_paths: n as f64,
        threshold: 0.0,
        non_finite: AtomicU64::new(0),
        only: None,
    };
    let mut sum = 0.0f64;
    for i in 0..n {
        sampler.start(0, i);
        choices.start(1, i);
        let s = Vec2::new(
            ((i % 32) as f32 + 0.5) / 32.0,
            ((i / 32) as f32 + 0.5) / 32.0,
        );
        let ray = scene.camera.ray(s, Vec2::splat(0.5));
        let l = radiance(
            scene,
            &probe,
            ray,
            &mut sampler,
            &mut choices,
            max_depth,
            roulette,
            &mut scratch,
        );
        if l.is_finite() {
            sum += l.max_element() as f64;
        }
    }
    let pixels = (bidir.width * bidir.height) as usize;
    let splats: f64 = (0..pixels)
        .map(|k| probe.splats.get(k).max_element() as f64)
        .sum();
    let t = (0.1 * (sum / n as f64 + splats / pixels as f64)) as f32;
    if t.is_finite() { t } else { 0.0 }
}

/// Scratch space reused from sample to sample.
#[derive(Default)]
pub struct Scratch {
    eye: Vec<Vertex>,
    light: Vec<Vertex>,
    path: Vec<Dens>,
}

/// The path for strategy `(s, t)` as `Dens`, light end first, with the stored densities
/// (the caller overrides those the connection changes).
fn assemble(out: &mut Vec<Dens>, light: &[Vertex], eye: &[Vertex], s: usize, t: usize) {
    out.clear();
    out.extend(light[..s].iter().map(|v| Dens {
        pe: v.pdf_rev,
        pl: v.pdf_fwd,
        delta: v.delta,
    }));
    out.extend(eye[..t].iter().rev().map(|v| Dens {
        pe: v.pdf_fwd,
        pl: v.pdf_rev,
        delta: v.delta,
    }));
    let n = out.len();
    out[n - 1] = Dens {
        pe: 1.0,
        pl: 0.0,
        delta: false,
    }; // the pinhole
}

/// The largest `max_depth` [`radiance`] takes. A sample's discrete choices come from its
/// own generator, whose window holds `Independent::DRAWS_PER_SAMPLE` = 2¹⁶ numbers: two
/// per subpath vertex (lobe, roulette), two per eye vertex for its light sample, and one
/// for the shadow-ray roulette of each of the ≈ D²/2 joints of two subpaths whose
/// lengths add up to at most D + 2: about D²/2 + 8D, 35 000 at D = 256.
pub const MAX_DEPTH: u32 = 256;

/// Bidirectional path tracing on a scene: what one camera sample is worth to the film
/// (light tracing's part goes to `bidir`'s splats).
pub struct Bdpt<'a> {
    pub scene: &'a Scene,
    pub bidir: &'a Bidir,
    pub max_depth: u32,
    pub roulette: bool,
}

impl Estimator for Bdpt<'_> {
    type Scratch = Scratch;
    fn radiance<S: Sampler>(
        &self,
        ray: Ray,
        s: &mut S,
        c: &mut Independent,
        scratch: &mut Scratch,
    ) -> Vec3 {
        radiance(
            self.scene,
            self.bidir,
            ray,
            s,
            c,
            self.max_depth,
            self.roulette,
            scratch,
        )
    }
}

/// One pixel sample of bidirectional path tracing: the radiance of the eye subpath's
/// strategies (`t ≥ 2`) along the camera ray `ray`; light tracing's (`t = 1`) is added
/// to `bidir.splats` (dropped splats counted in `bidir.non_finite`). Precondition:
/// `max_depth ≤` [`MAX_DEPTH`].
#[allow(clippy::too_many_arguments)]
pub fn radiance<S: Sampler + ?Sized>(
    scene: &Scene,
    bidir: &Bidir,
    ray: Ray,
    sampler: &mut S,
    choices: &mut Independent,
    max_depth: u32,
    roulette: bool,
    scratch: &mut Scratch,
) -> Vec3 {
    debug_assert!(
        max_depth <= MAX_DEPTH,
        "bdpt::radiance takes max_depth ≤ {MAX_DEPTH}, got {max_depth}"
    );
    let eye = bidir.camera.eye();
    let max_depth = max_depth as usize;
    let Scratch {
        eye: zs,
        light: ys,
        path,
    } = scratch;
    zs.clear();
    ys.clear();
    zs.push(bidir.eye());
    walk(
        scene,
        ray,
        Vec3::ONE,
        bidir.camera.pdf_direction(ray.direction),
        sampler,
        choices,
        max_depth + 2,
        roulette,
        false,
        zs,
    );
    let (pick, face, u_pos, u_dir) = (
        choices.next_1d(),
        choices.next_1d(),
        sampler.next_2d(),
        sampler.next_2d(),
    );
    if let Some((j, probability)) = scene.lights.choose(pick) {
        let AreaLight {
            light,
            radiance: le,
            shape,
        } = scene.lights.area_lights()[j];
        if let Some(e) = light.sample_emission(eye, u_pos, u_dir, face) {
            let pdf_area = e.pdf_area * probability;
            // The f64 point's own error (a few ulps of its magnitude) besides its rounding.
            let magnitude = e.point.abs().max_element();
            let at = SurfacePoint::from_f64(e.point, magnitude, e.normal.as_dvec3(), true);
            let (p, error) = (at.point, at.error);
            ys.push(Vertex {
                p,
                error,
                n: e.normal,
                object: shape,
                beta: le / pdf_area,
                back: Vec3::ZERO,
                delta: false,
                pdf_fwd: pdf_area,
                pdf_rev: 0.0,
            });
            let beta = le * (e.normal.dot(e.direction).abs() / (pdf_area * e.pdf_direction));
            walk(
                scene,
                at.spawn_ray(e.direction),
                beta,
                e.pdf_direction,
                sampler,
                choices,
                max_depth + 1,
                roulette,
                true,
                ys,
            );
        }
    }
    let (zs, ys) = (&zs[..], &ys[..]);
    // x₀'s light-sampling density from x₁ for every path through the light subpath's
    // first two vertices (strategies s ≥ 2).
    let light_o1 = if ys.len() >= 2 && !ys[1].delta {
        nee_density(scene, &ys[1], &ys[0])
    } else {
        0.0
    };
    let mut l = Vec3::ZERO;
    for t in 1..=zs.len() {
        for s in 0..=ys.len() {
            let n = s + t;
            if n < 2 || n - 2 > max_depth || (t == 1 && s < 2) {
                continue;
            }
            if t == 1 {
                light_tracing(scene, bidir, ys, s, light_o1, path, choices);
                continue;
            }
            let z = &zs[t - 1];
            if s == 0 {
                // The eye subpath found a light.
                let le = scene.lights.emitted(-z.back, Some(z.object));
                if le.max_element() <= 0.0 {
                    continue;
                }
                assemble(path, ys, zs, 0, t);
                let o2 = emission_pdf_area(scene, z.object, z.n);
                let mut o1 = 0.0;
                if t >= 3 {
                    let zp = &zs[t - 2];
                    path[1].pl =
                        density(emission_pdf_dir(scene, z.object, z.n, z.back, eye), z, zp);
                    if !zp.delta {
                        o1 = nee_density(scene, zp, z);
                    }
                }
                if bidir.adds(Family::Emission) {
                    l += z.beta * le * weight(path, 0, o1, o2);
                }
                continue;
            }
            if z.delta {
                continue;
            }
            if s == 1 {
                // Next-event estimation from z.
                let u_light = sampler.next_2d();
                let Some(e) = scene.lights.sample(z.p, choices.next_1d(), u_light) else {
                    continue;
                };
                let (Some(k), Some(end)) = (e.shape, e.end) else {
                    continue;
                };
                let f = bsdf(scene, z, z.back, e.wi, false);
                if f.max_element() <= 0.0 {
                    continue;
                }
                let light = Vertex {
                    p: end.point,
                    error: end.error,
                    n: end.normal,
                    object: k,
                    beta: Vec3::ZERO,
                    back: Vec3::ZERO,
                    delta: false,
                    pdf_fwd: 0.0,
                    pdf_rev: 0.0,
                };
                assemble(path, ys, zs, 0, t);
                path.insert(
                    0,
                    Dens {
                        pe: density(pdf_dir(scene, z, z.back, e.wi), z, &light),
                        pl: 0.0,
                        delta: false,
                    },
                );
                path[1].pl = density(emission_pdf_dir(scene, k, light.n, -e.wi, eye), &light, z);
                if t >= 3 {
                    path[2].pl = density(pdf_dir(scene, z, e.wi, z.back), z, &zs[t - 2]);
                }
                let cos = light.n.dot(e.wi).abs();
                let o1 = e.pdf * cos / (end.point - z.p).length_squared();
                let o2 = emission_pdf_area(scene, k, light.n);
                let c = z.beta
                    * f
                    * e.radiance
                    * (z.n.dot(e.wi).abs() / e.pdf)
                    * weight(path, 1, o1, o2);
                let Some(keep) = shadow_roulette(c.max_element(), bidir.threshold, choices) else {
                    continue;
                };
                if e.unoccluded(&z.surface(), &scene.shapes) && bidir.adds(Family::Nee) {
                    l += c / keep;
                }
                continue;
            }
            // A shadow ray between the subpaths.
            let y = &ys[s - 1];
            if y.delta {
                continue;
            }
            let d = z.p - y.p;
            let dist2 = d.length_squared();
            let w = d / dist2.sqrt();
            let fy = bsdf(scene, y, y.back, w, true);
            let fz = bsdf(scene, z, z.back, -w, false);
            let g = y.n.dot(w).abs() * z.n.dot(w).abs() / dist2;
            let c = y.beta * fy * g * fz * z.beta;
            if !(c.max_element() > 0.0) {
                continue;
            }
            assemble(path, ys, zs, s, t);
            path[s - 1].pe = density(pdf_dir(scene, z, z.back, -w), z, y);
            path[s - 2].pe = density(pdf_dir(scene, y, w, y.back), y, &ys[s - 2]);
            path[s].pl = density(pdf_dir(scene, y, y.back, w), y, z);
            if t >= 3 {
                path[s + 1].pl = density(pdf_dir(scene, z, -w, z.back), z, &zs[t - 2]);
            }
            let c = c * weight(path, s, light_o1, ys[0].pdf_fwd);
            let Some(keep) = shadow_roulette(c.max_element(), bidir.threshold, choices) else {
                continue;
            };
            if visible(scene, &y.surface(), z) && bidir.adds(Family::Connection) {
                l += c / keep;
            }
        }
    }
    l
}

/// Strategy `(s, 1)`: the light subpath's vertex `y_{s−1}` seen through the pinhole,
/// splatted onto the pixel whose box it lands in.
#[allow(clippy::too_many_arguments)]
fn light_tracing(
    scene: &Scene,
    bidir: &Bidir,
    ys: &[Vertex],
    s: usize,
    o1: f32,
    path: &mut Vec<Dens>,
    choices: &mut Independent,
) {
    let y = &ys[s - 1];
    let eye = bidir.camera.eye();
    let d = y.p - eye;
    let dist = d.length();
    let w = d / dist;
    let near = bidir.camera.near_clip();
    if y.delta || dist <= near * (1.0 + 1e-6) {
        return; // no connection at a delta; before the start of the eye's rays
    }
    let Some(pixel) = bidir.pixel(w) else { return };
    let f = bsdf(scene, y, y.back, -w, true);
    let cos = y.n.dot(w).abs();
    let c = y.beta * f * (cos / (dist * dist) * bidir.jacobian(w));
    if !(c.max_element() > 0.0) {
        return;
    }
    assemble(path, ys, &[bidir.eye()], s, 1);
    let n = path.len();
    path[n - 3].pe = density(pdf_dir(scene, y, -w, y.back), y, &ys[s - 2]);
    path[n - 2].pe = bidir.camera.pdf_direction(w) * cos / (dist * dist);
    let splat = c * weight(path, s, o1, ys[0].pdf_fwd);
    // The splat as one eye sample would carry it: a splat of c reaches its pixel as c / M,
    // an eye sample's L as L / spp, so c ↔ L at c = L · pixels.
    let size = splat.max_element() / (bidir.width * bidir.height) as f32;
    let Some(keep) = shadow_roulette(size, bidir.threshold, choices) else {
        return;
    };
    // From the start of the eye's ray (a point in space: no error to push it off by) to
    // y pushed off towards the eye.
    let start = SurfacePoint {
        point: eye + w * near,
        error: Vec3::ZERO,
        normal: w,
        front: true,
    };
    if !visible(scene, &start, y) {
        return;
    }
    let splat = splat / (keep * bidir.light_paths as f32);
    if !bidir.adds(Family::LightTracing) {
        return;
    }
    if splat.is_finite() && splat.min_element() >= 0.0 && splat.max_element() < 1e18 {
        bidir.splats.add(pixel, splat);
    } else {
        bidir.non_finite.fetch_add(1, Ordering::Relaxed);
    }
}

/// Russian roulette on a shadow ray whose weighted contribution, if unblocked, is `size`
/// (radiance as one eye sample carries it): below `threshold` the ray is traced with
/// probability `size / threshold` and its contribution divided by that; `None` when it is
/// not traced. Unbiased (`E = q · c/q`); the variance it adds is at most
/// `threshold · size` per ray, and it saves the rays that carry almost nothing — most of
/// a bidirectional path tracer's, whose weights put each path's light on one or two
/// strategies.
fn shadow_roulette(size: f32, threshold: f32, choices: &mut Independent) -> Option<f32> {
    if !(size < threshold) {
        return Some(1.0);
    }
    let q = size / threshold;
    (choices.next_1d() < q).then_some(q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::PI;

    /// The density of strategy k written out as the module docs define it, a product over
    /// all n vertices with deltas kept as a symbol: `(value, number of deltas)`. Only
    /// ratios of equal delta counts are numbers.
    fn strategy_density(x: &[Dens], k: usize, o1: f64, o2: f64) -> (f64, i32) {
        let n = x.len();
        let (mut p, mut deltas) = (1.0, 0);
        let mut factor = |v: f64, delta: bool| {
            if delta {
                deltas += 1;
            } else {
                p *= v;
            }
        };
        for i in 0..n {
            if i < k {
                if i == 0 {
                    factor(if k == 1 { o1 } else { o2 }, false);
                } else {
                    factor(x[i].pl as f64, x[i - 1].delta);
                }
            } else if i + 1 < n {
                factor(x[i].pe as f64, i + 2 < n && x[i + 1].delta);
            }
        }
        (p, deltas)
    }

    /// `weight` against the power heuristic computed from the strategies' densities written
    /// out in full (`strategy_density`), on 20 000 random paths of 2–9 vertices with random delta
    /// vertices and densities (some exactly 0: a sampler that cannot make a vertex), for
    /// every strategy that can make each path: the weights agree to 1e-4 relative and
    /// sum to 1 within 1e-4 (f32 weights of products of up to 9 factors spanning 10¹²:
    /// ~10 ulps). Delta densities are the same symbol on both sides and must cancel: a
    /// strategy whose delta count differs from the others' would make an infinite or zero
    /// ratio, and the check asserts every admissible strategy has the same count. A weight
    /// that left out the light sample's own density of x₀ (using the emission sampler's
    /// for k = 1, as pbrt-v3 does), or remapped a 0 density to 1, fails.
    #[test]
    fn weights_are_the_power_heuristic_and_sum_to_one() {
        let mut rng = Independent::new(5);
        let mut checked = 0;
        for i in 0..20_000u32 {
            rng.start(0, i);
            let n = 2 + (rng.next_1d() * 8.0) as usize;
            let mut x: Vec<Dens> = (0..n)
                .map(|_| {
                    let r = rng.next_2d();
                    let z = rng.next_1d() < 0.05;
                    let d = |u: f32| if z { 0.0 } else { 10f32.powf(6.0 * u - 3.0) };
                    Dens {
                        pe: d(r.x),
                        pl: d(r.y),
                        delta: rng.next_1d() < 0.25,
                    }
                })
                .collect();
            // x₀ is a light, x_{n−1} the pinhole: neither is a delta.
            x[0].delta = false;
            x[n - 1] = Dens {
                pe: 1.0,
                pl: 0.0,
                delta: false,
            };
            let (o1, o2) = (
                10f32.powf(4.0 * rng.next_1d() - 2.0),
                10f32.powf(4.0 * rng.next_1d() - 2.0),
            );
            let valid = |k: usize| {
                k == 0 || (k < n && !x[k - 1].delta && !x[k].delta && (k != 1 || n >= 3))
            };
            let ks: Vec<usize> = (0..n).filter(|&k| valid(k)).collect();
            let ps: Vec<(f64, i32)> = ks
                .iter()
                .map(|&k| strategy_density(&x, k, o1 as f64, o2 as f64))
                .collect();
            if ps.iter().any(|p| p.1 != ps[0].1) {
                panic!("path {i}: admissible strategies differ in their number of deltas: {ps:?}");
            }
            let total: f64 = ps.iter().map(|p| p.0 * p.0).sum();
            let mut sum = 0.0f64;
            for (&k, p) in ks.iter().zip(&ps) {
                // A strategy that cannot make the path is never the one that made it.
                if p.0 == 0.0 {
                    continue;
                }
                let w = weight(&x, k, o1, o2) as f64;
                let want = p.0 * p.0 / total;
                assert!(
                    w.is_finite() && (w - want).abs() <= 1e-4 * want.max(1e-3),
                    "path {i} {x:?}, s = {k}: weight {w}, power heuristic {want}"
                );
                sum += w;
                checked += 1;
            }
            if ps.iter().any(|p| p.0 > 0.0) {
                assert!((sum - 1.0).abs() <= 1e-4, "path {i}: weights sum to {sum}");
            }
        }
        assert!(checked > 30_000, "{checked}");
    }

    /// A caustic, eye → floor → glass → glass → light, its chain at normal incidence along
    /// one vertical line (the light at height 2 facing down, the floor at 0 facing up, the
    /// two delta vertices between): its weights must depend on the densities at the
    /// chain's ends alone, not on where the chain's vertices lie (module docs: the
    /// chain's generalized geometry term is common to every strategy that can make the
    /// path). The strategies are s = 0 and light tracing, whose density over BSDF
    /// sampling's is r = o₂ (π/π) / p_E(floor) for a cosine emitter of area density o₂ and a
    /// Lambertian floor (projected-solid-angle densities 1/π each): w₀ = 1/(1 + r²) to
    /// f32's precision, checked to 10⁻⁵ relative. Densities per unit area at the delta
    /// vertices (a remap to 1 alone, as pbrt's) would multiply r by
    /// `(d(floor, glass) / d(light, glass))²`, which these heights move from 1/49 to 169:
    /// w₀ from ≈ 1 to ≈ 0. The normal at the chain's top is tilted too (0° to 60°, the
    /// bottom's not): it must not matter either, which a conversion by the cosine at the
    /// delta vertex instead of the one at the chain's end would miss by `1/cos` in r, up
    /// to 2 (w₀ by up to 4).
    #[test]
    fn weights_through_a_specular_chain_depend_on_its_ends_alone() {
        let tilt = |deg: f32| Vec3::new(deg.to_radians().sin(), deg.to_radians().cos(), 0.0);
        let vertex = |y: f32, n: Vec3, delta: bool| Vertex {
            p: Vec3::new(0.0, y, 0.0),
            error: Vec3::ZERO,
            n,
            object: 0,
            beta: Vec3::ONE,
            back: Vec3::ZERO,
            delta,
            pdf_fwd: 0.0,
            pdf_rev: 0.0,
        };
        let (o2, floor_pe) = (4.0f32, 0.03f32);
        let cosine =
            |from: &Vertex, to: &Vertex| from.n.dot((to.p - from.p).normalize()).abs() / PI;
        for ((low, high), deg) in [(0.1, 1.3), (0.4, 1.2), (1.0, 1.5), (1.3, 1.9)]
            .into_iter()
            .zip([0.0, 20.0, 45.0, 60.0])
        {
            let (light, top, bottom, floor) = (
                vertex(2.0, Vec3::NEG_Y, false),
                vertex(high, tilt(deg), true),
                vertex(low, Vec3::NEG_Y, true),
                vertex(0.0, Vec3::Y, false),
            );
            let path = [
                Dens {
                    pe: 0.0,
                    pl: 0.0,
                    delta: false,
                },
                // The emitter's direction to the chain, and the floor's: projected at their
                // ends; inside the chain, densities through a delta (remapped to 1).
                Dens {
                    pe: 0.0,
                    pl: density(cosine(&light, &top), &light, &top),
                    delta: true,
                },
                Dens {
                    pe: density(cosine(&floor, &bottom), &floor, &bottom),
                    pl: 0.0,
                    delta: true,
                },
                Dens {
                    pe: floor_pe,
                    pl: 0.0,
                    delta: false,
                },
                Dens {
                    pe: 1.0,
                    pl: 0.0,
                    delta: false,
                },
            ];
            let r = o2 / floor_pe;
            let (w, want) = (weight(&path, 0, 0.0, o2), 1.0 / (1.0 + r * r));
            assert!(
                w.is_finite() && (w / want - 1.0).abs() < 1e-5,
                "chain at heights {low}..{high}, tilted {deg}°: w₀ = {w}, its ends say {want}"
            );
        }
    }

    /// What `walk` stores for the weights, on smallpt's scene (a mirror ball and a glass
    /// ball behind diffuse walls: chains of delta vertices between diffuse ones), written
    /// out here from the BSDFs' solid-angle densities: a vertex's density from each
    /// neighbour is per unit area at it, but per unit projected solid angle at the
    /// neighbour where the vertex is a delta and the neighbour is not (a chain's end:
    /// module docs, specular chains). The weights test checks `weight` on random
    /// densities, the specular-chain test `density` and `weight` on vertices built by
    /// hand; this one checks that the walk
    /// applies the rule at every vertex it stores, forward and reverse, in both forms of
    /// the walk (radiance and importance), over 4000 camera paths of up to 12 vertices.
    /// Tolerance 10⁻³ relative: the test's directions come from the stored f32 points,
    /// the walk's from its samples, which differ by the points' rounding (~10⁻⁵ absolute:
    /// f32's ulps at coordinates up to ~170), over segments of ≥ 1 kept here: ≤ 10⁻⁵ rad,
    /// and a cosine's relative error is that times tan θ ≤ 20 (pairs more grazing than
    /// |cos θ| = 0.05 are left out): ≤ 2·10⁻⁴. A walk that stored a chain end per unit
    /// area instead would be off by `cos θ_a cos θ_b / d²` — orders of magnitude over
    /// smallpt's distances of 10–100 — and fails at the first one (a walk mutated so, at
    /// its forward and at its reverse densities in turn, failed it). At least 500 chain
    /// ends must be checked; seeds 11 and 901–905 gave 3952–4131 of ~46 500 densities,
    /// the worst within 1.8·10⁻⁴ of the rule.
    #[test]
    fn walks_store_chain_ends_per_projected_solid_angle() {
        let scene = crate::scenes::smallpt((64, 48));
        // The test seed (`PATHMATH_TEST_SEED`, as the renders' tests take it; 11 if unset).
        let seed =
            std::env::var("PATHMATH_TEST_SEED").map_or(11, |s| s.trim().parse().unwrap_or(11));
        let (mut sampler, mut choices) = (Independent::new(seed), Independent::new(!seed));
        let eye = Vertex::eye(&scene.camera);
        let (mut ends, mut checked, mut path) = (0, 0, Vec::new());
        let mut check = |got: f32, want: f32, (i, j, side): (u32, usize, &str), end: bool| {
            assert!(
                got.is_finite() && (got - want).abs() <= 1e-3 * want.abs(),
                "path {i}, vertex {j}, {side}: stored {got}, the rule says {want}"
            );
            checked += 1;
            ends += end as u32;
        };
        for i in 0..4000u32 {
            sampler.start(0, i);
            choices.start(1, i);
            let ray = scene.camera.ray(sampler.next_2d(), sampler.next_2d());
            path.clear();
            path.push(eye);
            let pdf = scene.camera.pdf_direction(ray.direction);
            let (s, c) = (&mut sampler, &mut choices);
            walk(
                &scene,
                ray,
                Vec3::ONE,
                pdf,
                s,
                c,
                12,
                false,
                i % 2 == 1,
                &mut path,
            );
            for j in 2..path.len() {
                let (a, b) = (&path[j - 1], &path[j]);
                let d = b.p - a.p;
                let (d2, w) = (d.length_squared(), d.normalize());
                let (ca, cb) = (a.n.dot(w).abs(), b.n.dot(w).abs());
                if d2 < 1.0 || ca < 0.05 || cb < 0.05 {
                    continue;
                }
                // b's density from a (0 after a delta a: nothing to compare).
                let fwd = pdf_dir(&scene, a, a.back, w);
                let chain_end = b.delta && !a.delta;
                let want = if chain_end { fwd / ca } else { fwd * cb / d2 };
                check(b.pdf_fwd, want, (i, j, "forward"), chain_end);
                // a's density from b, arriving from b's next vertex (stored once b sampled).
                if let Some(next) = path.get(j + 1) {
                    let rev = pdf_dir(&scene, b, -next.back, b.back);
                    let chain_end = a.delta && !b.delta;
                    let want = if chain_end { rev / cb } else { rev * ca / d2 };
                    check(a.pdf_rev, want, (i, j, "reverse"), chain_end);
                }
            }
        }
        assert!(
            ends >= 500 && checked > 5 * ends,
            "{ends} chain ends of {checked} densities"
        );
    }

    /// Fixed-point splats are exact: the same numbers added in two orders give the same
    /// bits, and a sum past 2⁶⁴ units (2³² in radiance) carries into the high word.
    #[test]
    fn splats_sum_exactly_in_any_order() {
        let values: Vec<Vec3> = (0..1000)
            .map(|i| Vec3::new(i as f32 * 0.37, 1e-3 / (i + 1) as f32, (i % 7) as f32 * 1e7))
            .collect();
        let (a, b) = (Splats::new(1), Splats::new(1));
        values.iter().for_each(|&v| a.add(0, v));
        values.iter().rev().for_each(|&v| b.add(0, v));
        assert_eq!(a.get(0), b.get(0));
        let exact: f64 = values
            .iter()
            .map(|v| (v.z as f64 * SPLAT_SCALE).round() / SPLAT_SCALE)
            .sum();
        assert!(
            exact > 2f64.powi(32) && (a.get(0).z as f64 / exact - 1.0).abs() < 1e-7,
            "{} vs {exact}",
            a.get(0).z
        );
    }
}
