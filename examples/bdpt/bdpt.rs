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
//! positions p, with the filter `K_j` the camera samples (a box of one pixel; smallpt's
//! tents, ¼ per subpixel). A direction ω from the pinhole meets the film at p(ω), and
//! `dp = J(ω) dω` with `J = (pixels per unit at depth 1)² / cos³θ`, so a light subpath's
//! vertex y adds to pixel j
//! `β_y f(y) |cos θ_y| / d² · K_j(p) J(ω)` — the pinhole's importance `W_j = K_j J`
//! (pbrt-v4's `We`, 1/(A cos⁴θ) over a film of area A at depth 1, times the cos θ at the
//! eye of its measurement) — averaged over all `M = pixels × spp` light subpaths of the image. For
//! the weights, the eye strategies of pixel j take `spp` samples with film density `K_j`
//! and light tracing M with its own, so the eye's density of z₁ enters as `K_j J / pixels`
//! in the same units (`Eye::density`).
//!
//! **Cost.** Sphere lights with a learned cap emit from the cap only (`Light::sample_point`
//! says why that is unbiased: paths from outside the cap get emission density 0, and the
//! weights give them to `s = 0` and `s = 1`); splats from both threads are summed exactly
//! in fixed point, 2⁻³² units in 128 bits per channel ([`Splats`]), so that the image is
//! the same for any thread count; shadow rays whose weighted contribution c is below a
//! threshold τ (a tenth of the image's mean, from 1024 unidirectional paths) are traced
//! with probability c/τ and count τ if unblocked ([`shadow_roulette`],
//! [`roulette_threshold`]). A sample still costs about four times a unidirectional one
//! (the book's appendix has the measurements).

use std::sync::atomic::{AtomicU64, Ordering};

use glam::{Vec2, Vec3};
use pathmath::camera::Ray;
use pathmath::frame::Frame;
use pathmath::sequence::{Independent, Sampler};

use crate::geometry::{lift, spawn};
use crate::integrator::RR_DEPTH;
use crate::material::Material;
use crate::render::Film;
use crate::scene::Scene;

/// The pinhole through which the image is formed, as light tracing needs it: where a
/// direction meets the film, the film's Jacobian, and which pixels' filters cover a film
/// position.
#[derive(Clone, Copy, Debug)]
pub struct Eye {
    pub position: Vec3,
    forward: Vec3,
    /// Unit film axes at depth 1 (x to the right, y as the raster's rows run).
    right: Vec3,
    up: Vec3,
    /// Pixels per unit of the image plane at depth 1 along `right` and `up` (signed: the
    /// camera's rows run down), and the raster position of the axis.
    scale: Vec2,
    centre: Vec2,
    /// Rays start this far from the eye (smallpt's 140; 0 for the camera).
    near: f32,
    film: Film,
    width: u32,
    height: u32,
}

impl Eye {
    /// The scene's eye; an error for a thin lens (light subpaths would have to be joined
    /// to points of the lens: not implemented).
    pub fn new(scene: &Scene) -> Result<Eye, String> {
        let (w, h) = (scene.width as f32, scene.height as f32);
        match scene.film {
            Film::Camera => {
                if scene.camera.aperture_radius() > 0.0 {
                    return Err("--strategy bdpt needs a pinhole camera: light paths are joined to the eye at the pinhole (no --aperture)".into());
                }
                let (right, up, forward) = scene.camera.frame();
                let half = scene.camera.half_extent();
                // film s = (½ (1 + a/hw), ½ (1 − b/hh)) for a = ω·right/z, b = ω·up/z.
                Ok(Eye { position: scene.camera.eye(), forward, right, up, scale: Vec2::new(w / (2.0 * half.x), -h / (2.0 * half.y)), centre: Vec2::new(w / 2.0, h / 2.0), near: 0.0, film: Film::Camera, width: scene.width, height: scene.height })
            }
            Film::Smallpt => {
                let (dir, cx, cy) = crate::scenes::smallpt_axes(w as f64, h as f64);
                // d = cx (p_x/w − ½) + cy (p_y/h − ½) + dir, p_y counted upwards.
                Ok(Eye {
                    position: crate::scenes::SMALLPT_EYE.as_vec3(),
                    forward: dir.as_vec3(),
                    right: cx.normalize().as_vec3(),
                    up: cy.normalize().as_vec3(),
                    scale: Vec2::new(w / cx.length() as f32, h / cy.length() as f32),
                    centre: Vec2::new(w / 2.0, h / 2.0),
                    near: crate::scenes::SMALLPT_NEAR as f32,
                    film: Film::Smallpt,
                    width: scene.width,
                    height: scene.height,
                })
            }
        }
    }

    /// The eye as the first vertex of a subpath (`shape` = `usize::MAX` marks it).
    fn vertex(&self) -> Vertex {
        Vertex { p: self.position, n: self.forward, shape: usize::MAX, beta: Vec3::ONE, back: Vec3::ZERO, delta: false, pdf_fwd: 1.0, pdf_rev: 0.0 }
    }

    /// The raster position where the unit direction `w` from the eye meets the film.
    fn raster(&self, w: Vec3) -> Option<Vec2> {
        let z = w.dot(self.forward);
        (z > 0.0).then(|| self.centre + self.scale * Vec2::new(w.dot(self.right), w.dot(self.up)) / z)
    }

    /// `|dp/dω|` at the unit direction `w`: raster area per solid angle.
    fn jacobian(&self, w: Vec3) -> f32 {
        let z = w.dot(self.forward);
        (self.scale.x * self.scale.y).abs() / (z * z * z)
    }

    /// The eye strategies' density of direction `w` for a sample whose filter weight is
    /// `filter` (see the module docs): `filter · J(w) / pixels`, per solid angle.
    fn density(&self, w: Vec3, filter: f32) -> f32 {
        filter * self.jacobian(w) / (self.width * self.height) as f32
    }

    /// The pixels (image indices, rows top to bottom) whose filters cover raster position
    /// `p`, with the filter's weight there, `K_j(p)` for the box and `¼ K_sub(p)` — smallpt's
    /// tent of peak 1 — for each of smallpt's subpixels (at most 4).
    fn targets(&self, p: Vec2) -> ([(usize, f32); 4], usize) {
        let mut out = [(0, 0.0); 4];
        let (w, h) = (self.width as i64, self.height as i64);
        match self.film {
            Film::Camera => {
                let (x, y) = (p.x.floor() as i64, p.y.floor() as i64);
                if (0..w).contains(&x) && (0..h).contains(&y) {
                    out[0] = ((y * w + x) as usize, 1.0);
                    return (out, 1);
                }
                (out, 0)
            }
            Film::Smallpt => {
                // Subpixel k of an axis is centred at (k + ½)/2 with a tent of radius ½.
                let axis = |c: f32| {
                    let k0 = (2.0 * c - 0.5).floor() as i64;
                    [k0, k0 + 1].map(|k| (k, 1.0 - 2.0 * (c - (k as f32 + 0.5) / 2.0).abs()))
                };
                let mut n = 0;
                for (ky, wy) in axis(p.y) {
                    for (kx, wx) in axis(p.x) {
                        let (x, y) = (kx.div_euclid(2), ky.div_euclid(2));
                        if wx > 0.0 && wy > 0.0 && kx >= 0 && ky >= 0 && x < w && y < h {
                            // smallpt's y runs up the image.
                            out[n] = (((h - 1 - y) * w + x) as usize, wx * wy);
                            n += 1;
                        }
                    }
                }
                (out, n)
            }
        }
    }
}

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
        Splats { lo: (0..3 * pixels).map(|_| AtomicU64::new(0)).collect(), hi: (0..3 * pixels).map(|_| AtomicU64::new(0)).collect() }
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
        let channel = |i: usize| ((self.hi[i].load(Ordering::Relaxed) as u128) << 64 | self.lo[i].load(Ordering::Relaxed) as u128) as f64 / SPLAT_SCALE;
        Vec3::new(channel(3 * index) as f32, channel(3 * index + 1) as f32, channel(3 * index + 2) as f32)
    }
}

/// What a bidirectional render shares: the eye, the splats, and the number of light
/// subpaths the image will have traced (M, by which splats are divided).
pub struct Bidir {
    pub eye: Eye,
    pub splats: Splats,
    pub light_paths: f64,
    /// Shadow rays carrying less than this are traced by Russian roulette
    /// ([`shadow_roulette`]).
    pub threshold: f32,
}

#[derive(Clone, Copy, Debug)]
struct Vertex {
    p: Vec3,
    /// Unit outward geometric normal (the eye's: its view direction).
    n: Vec3,
    /// The shape it lies on (`usize::MAX` for the eye).
    shape: usize,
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
    let pe = |i: usize| if i + 2 < n && x[i + 1].delta { 1.0 } else { x[i].pe as f64 };
    let pl = |i: usize| if i >= 1 && x[i - 1].delta { 1.0 } else { x[i].pl as f64 };
    // Strategy k joins x_{k−1} and x_k; k = 1 needs t ≥ 2 (no s = t = 1).
    let valid = |k: usize| k == 0 || (k < n && !x[k - 1].delta && !x[k].delta && (k != 1 || n >= 3));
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
/// (unit directions leaving `v`); 0 at a delta vertex and at the eye.
fn pdf_dir(scene: &Scene, v: &Vertex, from: Vec3, to: Vec3) -> f32 {
    if v.delta || v.shape == usize::MAX {
        return 0.0;
    }
    let m = &scene.objects[v.shape].material;
    if let Material::Diffuse(_) = m {
        // cos θ / π on the side of `from` (the frame's `pdf`, without building the frame).
        let (a, b) = (from.dot(v.n), to.dot(v.n));
        return if a * b > 0.0 { b.abs() * std::f32::consts::FRAC_1_PI } else { 0.0 };
    }
    let frame = Frame::from_normal(if from.dot(v.n) > 0.0 { v.n } else { -v.n });
    scene.objects[v.shape].material.pdf(frame.to_local(from), frame.to_local(to))
}

/// The BSDF at `v` between the unit directions `from` and `to` (0 at a delta vertex).
fn bsdf(scene: &Scene, v: &Vertex, from: Vec3, to: Vec3) -> Vec3 {
    if let Material::Diffuse(l) = scene.objects[v.shape].material {
        let rho = l.reflectance();
        return if from.dot(v.n) * to.dot(v.n) > 0.0 { rho * std::f32::consts::FRAC_1_PI } else { Vec3::ZERO };
    }
    let frame = Frame::from_normal(if from.dot(v.n) > 0.0 { v.n } else { -v.n });
    scene.objects[v.shape].material.eval(frame.to_local(from), frame.to_local(to))
}

/// A solid-angle density at `from` converted to area at the vertex `to`.
fn to_area(pdf: f32, from: Vec3, to: &Vertex) -> f32 {
    let d = to.p - from;
    let d2 = d.length_squared();
    pdf * to.n.dot(d).abs() / (d2 * d2.sqrt())
}

/// The light-sampling density (per unit area) of light vertex `light` from vertex `v`, as
/// next-event estimation from `v` draws it (from `v` pushed off towards the light).
fn nee_density(scene: &Scene, v: &Vertex, light: &Vertex) -> f32 {
    let d = (light.p - v.p).normalize();
    let from = lift(v.p, if d.dot(v.n) > 0.0 { v.n } else { -v.n });
    let pdf = scene.lights.pdf(from, d, light.shape);
    let dist = light.p - from;
    pdf * light.n.dot(dist).abs() / (dist.length_squared() * dist.length())
}

/// Whether nothing blocks the segment between two scene points, each pushed off its
/// surface towards the other.
fn visible(scene: &Scene, a: &Vertex, b: &Vertex) -> bool {
    let d = b.p - a.p;
    let pa = lift(a.p, if d.dot(a.n) > 0.0 { a.n } else { -a.n });
    let pb = lift(b.p, if d.dot(b.n) > 0.0 { -b.n } else { b.n });
    let seg = (pb - pa).as_dvec3();
    let len = seg.length();
    !scene.shapes.occluded(pa.as_dvec3(), seg / len, len * (1.0 - 1e-6))
}

/// Extends a subpath whose last vertex is where `ray` starts: up to `max` vertices in all,
/// a BSDF sample at each (two sampler dimensions; lobe choices and roulette from
/// `choices`), storing each vertex's forward density and its predecessor's reverse one;
/// `importance` for a light subpath (the BSDFs' importance form: see `pathmath::bsdf`).
#[allow(clippy::too_many_arguments)]
fn walk<S: Sampler + ?Sized>(scene: &Scene, mut ray: Ray, mut beta: Vec3, mut pdf_w: f32, sampler: &mut S, choices: &mut Independent, max: usize, roulette: bool, importance: bool, path: &mut Vec<Vertex>, rays: &mut u64) {
    let start = beta.max_element();
    let (mut bounces, mut eta_scale) = (0, 1.0f32);
    while path.len() < max {
        *rays += 1;
        let Some(hit) = scene.intersect(&ray) else { break };
        let m = scene.objects[hit.shape].material;
        let prev = path.len() - 1;
        let d2 = (hit.point - path[prev].p).length_squared();
        let back = -ray.direction;
        path.push(Vertex { p: hit.point, n: hit.normal, shape: hit.shape, beta, back, delta: m.is_delta(), pdf_fwd: pdf_w * hit.normal.dot(back).abs() / d2, pdf_rev: 0.0 });
        if path.len() >= max {
            break;
        }
        let entering = ray.direction.dot(hit.normal) < 0.0;
        let frame = Frame::from_normal(if entering { hit.normal } else { -hit.normal });
        let wo = frame.to_local(back);
        let u = sampler.next_2d();
        let lobe = if m.is_delta() { u.x } else { choices.next_1d() };
        let Some(s) = m.sample(wo, u, lobe, entering, importance) else { break };
        // The density of the previous vertex seen from here, arriving along the sample.
        let rev = if s.delta { 0.0 } else { m.pdf(s.wi, wo) };
        if path[prev].shape != usize::MAX {
            path[prev].pdf_rev = rev * path[prev].n.dot(back).abs() / d2;
        }
        beta *= s.weight;
        if !importance {
            eta_scale *= m.eta_scale(wo, s.wi, entering);
        }
        pdf_w = if s.delta { 0.0 } else { s.pdf };
        ray = spawn(hit.point, hit.normal, frame.to_world(s.wi));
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
/// largest channel), estimated from 32 × 32 unidirectional MIS paths through the film
/// (deterministic; about a millisecond). 0 — every shadow ray traced — if the image is
/// black. A shadow ray below it adds at most `threshold · size` to the variance of its
/// sample, a tenth of `L · size`: small beside a path's own variance, typically ≳ L².
/// Measured on smallpt's scene (128 × 96, 64 spp, Sobol): rays per sample (all of them)
/// 20.5 → 12.1, MSE against a reference +0.9 % (1.385·10⁻³ → 1.397·10⁻³).
pub fn roulette_threshold(scene: &Scene) -> f32 {
    let (w, h) = (scene.width as f64, scene.height as f64);
    let (mut sampler, mut choices) = (Independent::new(0x7468_7265_7368), Independent::new(0x6f6c_6473));
    let mut sum = 0.0f64;
    for i in 0..32 * 32u32 {
        sampler.start(0, i);
        choices.start(1, i);
        let s = Vec2::new(((i % 32) as f32 + 0.5) / 32.0, ((i / 32) as f32 + 0.5) / 32.0);
        let ray = match scene.film {
            Film::Camera => scene.camera.ray(s, Vec2::splat(0.5)),
            Film::Smallpt => crate::scenes::smallpt_ray(((s.x as f64 * w) as u32, (s.y as f64 * h) as u32), (0.5, 0.5), Vec2::splat(0.5), (w, h)),
        };
        let l = crate::integrator::radiance(scene, ray, &mut sampler, &mut choices, crate::integrator::Strategy::Mis, true, 64);
        if l.is_finite() {
            sum += l.max_element() as f64;
        }
    }
    let t = (0.1 * sum / 1024.0) as f32;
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
    out.extend(light[..s].iter().map(|v| Dens { pe: v.pdf_rev, pl: v.pdf_fwd, delta: v.delta }));
    out.extend(eye[..t].iter().rev().map(|v| Dens { pe: v.pdf_fwd, pl: v.pdf_rev, delta: v.delta }));
    let n = out.len();
    out[n - 1] = Dens { pe: 1.0, pl: 0.0, delta: false }; // the pinhole
}

/// The largest `max_depth` [`radiance`] takes. A sample's discrete choices come from its
/// own generator, whose window holds `Independent::DRAWS_PER_SAMPLE` = 2¹⁶ numbers: two
/// per subpath vertex (lobe, roulette), two per eye vertex for its light sample, and one
/// for the shadow-ray roulette of each of the ≈ D²/2 joints of two subpaths whose
/// lengths add up to at most D + 2: about D²/2 + 8D, 35 000 at D = 256.
pub const MAX_DEPTH: u32 = 256;

/// One pixel sample of bidirectional path tracing: the radiance of the eye subpath's
/// strategies (`t ≥ 2`) along `ray`, whose film position has filter weight `filter`;
/// light tracing's (`t = 1`) is added to `bidir.splats`. `non_finite` counts dropped
/// splats. Precondition: `max_depth ≤` [`MAX_DEPTH`].
#[allow(clippy::too_many_arguments)]
pub fn radiance<S: Sampler + ?Sized>(scene: &Scene, bidir: &Bidir, ray: Ray, filter: f32, sampler: &mut S, choices: &mut Independent, max_depth: u32, roulette: bool, scratch: &mut Scratch, non_finite: &mut u64) -> Vec3 {
    debug_assert!(max_depth <= MAX_DEPTH, "bdpt::radiance takes max_depth ≤ {MAX_DEPTH}, got {max_depth}");
    let eye = &bidir.eye;
    let max_depth = max_depth as usize;
    let mut rays = 0u64;
    let Scratch { eye: zs, light: ys, path } = scratch;
    zs.clear();
    ys.clear();
    zs.push(eye.vertex());
    walk(scene, ray, Vec3::ONE, eye.density(ray.direction, filter), sampler, choices, max_depth + 2, roulette, false, zs, &mut rays);
    let (pick, face, u_pos, u_dir) = (choices.next_1d(), choices.next_1d(), sampler.next_2d(), sampler.next_2d());
    if let Some(e) = scene.lights.sample_emission(pick, face, u_pos, u_dir, eye.position) {
        let le = scene.objects[e.shape].emission;
        ys.push(Vertex { p: e.point, n: e.normal, shape: e.shape, beta: le / e.pdf_area, back: Vec3::ZERO, delta: false, pdf_fwd: e.pdf_area, pdf_rev: 0.0 });
        let beta = le * (e.normal.dot(e.dir).abs() / (e.pdf_area * e.pdf_dir));
        walk(scene, spawn(e.point, e.normal, e.dir), beta, e.pdf_dir, sampler, choices, max_depth + 1, roulette, true, ys, &mut rays);
    }
    let (zs, ys) = (&zs[..], &ys[..]);
    // x₀'s light-sampling density from x₁ for every path through the light subpath's
    // first two vertices (strategies s ≥ 2).
    let light_o1 = if ys.len() >= 2 && !ys[1].delta { nee_density(scene, &ys[1], &ys[0]) } else { 0.0 };
    let mut l = Vec3::ZERO;
    for t in 1..=zs.len() {
        for s in 0..=ys.len() {
            let n = s + t;
            if n < 2 || n - 2 > max_depth || (t == 1 && s < 2) {
                continue;
            }
            if t == 1 {
                rays += light_tracing(scene, bidir, ys, s, light_o1, path, choices, non_finite);
                continue;
            }
            let z = &zs[t - 1];
            if s == 0 {
                // The eye subpath found a light.
                let le = scene.objects[z.shape].emission;
                if le.max_element() <= 0.0 {
                    continue;
                }
                assemble(path, ys, zs, 0, t);
                let o2 = scene.lights.emission_pdf_area(z.shape, z.n);
                let mut o1 = 0.0;
                if t >= 3 {
                    let zp = &zs[t - 2];
                    path[1].pl = to_area(scene.lights.emission_pdf_dir(z.shape, z.n, z.back, eye.position), z.p, zp);
                    if !zp.delta {
                        o1 = nee_density(scene, zp, z);
                    }
                }
                l += z.beta * le * weight(path, 0, o1, o2);
                continue;
            }
            if z.delta {
                continue;
            }
            if s == 1 {
                // Next-event estimation from z.
                let u_light = sampler.next_2d();
                let from = lift(z.p, if z.back.dot(z.n) > 0.0 { z.n } else { -z.n });
                let Some((shape, ls)) = scene.lights.sample(from, choices.next_1d(), u_light) else { continue };
                let f = bsdf(scene, z, z.back, ls.wi);
                if f.max_element() <= 0.0 {
                    continue;
                }
                let point = ls.point.as_vec3();
                let light = Vertex { p: point, n: scene.shape_normal(shape, ls.point), shape, beta: Vec3::ZERO, back: Vec3::ZERO, delta: false, pdf_fwd: 0.0, pdf_rev: 0.0 };
                assemble(path, ys, zs, 0, t);
                path.insert(0, Dens { pe: to_area(pdf_dir(scene, z, z.back, ls.wi), z.p, &light), pl: 0.0, delta: false });
                path[1].pl = to_area(scene.lights.emission_pdf_dir(shape, light.n, -ls.wi, eye.position), point, z);
                if t >= 3 {
                    path[2].pl = to_area(pdf_dir(scene, z, ls.wi, z.back), z.p, &zs[t - 2]);
                }
                let cos = light.n.dot(ls.wi).abs();
                let dist2 = (ls.point - from.as_dvec3()).length_squared() as f32;
                let o1 = ls.pdf * cos / dist2;
                let o2 = scene.lights.emission_pdf_area(shape, light.n);
                let c = z.beta * f * scene.objects[shape].emission * (z.n.dot(ls.wi).abs() / ls.pdf) * weight(path, 1, o1, o2);
                let Some(keep) = shadow_roulette(c.max_element(), bidir.threshold, choices) else { continue };
                rays += 1;
                if scene.unoccluded(from, shape, &ls) {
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
            let fy = bsdf(scene, y, y.back, w);
            let fz = bsdf(scene, z, z.back, -w);
            let g = y.n.dot(w).abs() * z.n.dot(w).abs() / dist2;
            let c = y.beta * fy * g * fz * z.beta;
            if !(c.max_element() > 0.0) {
                continue;
            }
            assemble(path, ys, zs, s, t);
            path[s - 1].pe = to_area(pdf_dir(scene, z, z.back, -w), z.p, y);
            path[s - 2].pe = to_area(pdf_dir(scene, y, w, y.back), y.p, &ys[s - 2]);
            path[s].pl = to_area(pdf_dir(scene, y, y.back, w), y.p, z);
            if t >= 3 {
                path[s + 1].pl = to_area(pdf_dir(scene, z, -w, z.back), z.p, &zs[t - 2]);
            }
            let c = c * weight(path, s, light_o1, ys[0].pdf_fwd);
            let Some(keep) = shadow_roulette(c.max_element(), bidir.threshold, choices) else { continue };
            rays += 1;
            if visible(scene, y, z) {
                l += c / keep;
            }
        }
    }
    crate::geometry::count_rays(rays);
    l
}

/// Strategy `(s, 1)`: the light subpath's vertex `y_{s−1}` seen through the pinhole,
/// splatted onto the pixels whose filters cover where it lands. Returns the rays traced.
#[allow(clippy::too_many_arguments)]
fn light_tracing(scene: &Scene, bidir: &Bidir, ys: &[Vertex], s: usize, o1: f32, path: &mut Vec<Dens>, choices: &mut Independent, non_finite: &mut u64) -> u64 {
    let eye = &bidir.eye;
    let y = &ys[s - 1];
    if y.delta {
        return 0;
    }
    let d = y.p - eye.position;
    let dist = d.length();
    let w = d / dist;
    if dist <= eye.near * (1.0 + 1e-6) {
        return 0; // before the start of the eye's rays
    }
    let Some(raster) = eye.raster(w) else { return 0 };
    let (targets, count) = eye.targets(raster);
    if count == 0 {
        return 0;
    }
    let f = bsdf(scene, y, y.back, -w);
    let cos = y.n.dot(w).abs();
    let c = y.beta * f * (cos / (dist * dist) * eye.jacobian(w));
    if !(c.max_element() > 0.0) {
        return 0;
    }
    let zs = [eye.vertex()];
    assemble(path, ys, &zs, s, 1);
    let n = path.len();
    path[n - 3].pe = to_area(pdf_dir(scene, y, -w, y.back), y.p, &ys[s - 2]);
    let mut splats = [(0, Vec3::ZERO); 4];
    // Every other strategy's density has the eye's density of y as a factor, which is
    // proportional to the filter's weight T: the sum of squared ratios in the weight is
    // T² S, with S computed once at T = 1.
    path[n - 2].pe = eye.density(w, 1.0) * cos / (dist * dist);
    let others = 1.0 / weight(path, s, o1, ys[0].pdf_fwd) - 1.0;
    // The splats' weighted sum as one eye sample would carry it: a splat of c reaches its
    // pixel as c / M, an eye sample's L as L / spp, so c ↔ L at c = L · pixels.
    let mut size = 0.0;
    for (k, &(index, filter)) in targets[..count].iter().enumerate() {
        let splat = c * (filter / (1.0 + filter * filter * others));
        size += splat.max_element() / (eye.width * eye.height) as f32;
        splats[k] = (index, splat);
    }
    let Some(keep) = shadow_roulette(size, bidir.threshold, choices) else { return 0 };
    // From the start of the eye's ray to y pushed off towards the eye.
    let origin = eye.position + w * eye.near;
    let end = lift(y.p, if w.dot(y.n) > 0.0 { -y.n } else { y.n });
    let seg = (end - origin).as_dvec3();
    let len = seg.length();
    if scene.shapes.occluded(origin.as_dvec3(), seg / len, len * (1.0 - 1e-6)) {
        return 1;
    }
    for &(index, splat) in &splats[..count] {
        let splat = splat / (keep * bidir.light_paths as f32);
        if splat.is_finite() && splat.min_element() >= 0.0 && splat.max_element() < 1e18 {
            bidir.splats.add(index, splat);
        } else {
            *non_finite += 1;
        }
    }
    1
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
    use crate::scenes;

    /// The density of strategy k written out as the module docs define it, a product over
    /// all n vertices with deltas kept as a symbol: `(value, number of deltas)`. Only
    /// ratios of equal delta counts are numbers.
    fn density(x: &[Dens], k: usize, o1: f64, o2: f64) -> (f64, i32) {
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
    /// out in full (`density`), on 20 000 random paths of 2–9 vertices with random delta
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
                    Dens { pe: d(r.x), pl: d(r.y), delta: rng.next_1d() < 0.25 }
                })
                .collect();
            // x₀ is a light, x_{n−1} the pinhole: neither is a delta.
            x[0].delta = false;
            x[n - 1] = Dens { pe: 1.0, pl: 0.0, delta: false };
            let (o1, o2) = (10f32.powf(4.0 * rng.next_1d() - 2.0), 10f32.powf(4.0 * rng.next_1d() - 2.0));
            let valid = |k: usize| k == 0 || (k < n && !x[k - 1].delta && !x[k].delta && (k != 1 || n >= 3));
            let ks: Vec<usize> = (0..n).filter(|&k| valid(k)).collect();
            let ps: Vec<(f64, i32)> = ks.iter().map(|&k| density(&x, k, o1 as f64, o2 as f64)).collect();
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
                assert!(w.is_finite() && (w - want).abs() <= 1e-4 * want.max(1e-3), "path {i} {x:?}, s = {k}: weight {w}, power heuristic {want}");
                sum += w;
                checked += 1;
            }
            if ps.iter().any(|p| p.0 > 0.0) {
                assert!((sum - 1.0).abs() <= 1e-4, "path {i}: weights sum to {sum}");
            }
        }
        assert!(checked > 30_000, "{checked}");
    }

    /// The eye: a camera ray through raster position p meets the film at p again
    /// (`raster` inverts the camera to 10⁻⁵ pixel: about 3 ulps of a coordinate below 64,
    /// whose ulp is 3.8·10⁻⁶; measured 4.7·10⁻⁶), `jacobian` is the raster area per solid
    /// angle (against central differences of `raster`, to 2·10⁻³), and the filters' weights at any position sum to 1
    /// inside the film (a partition of unity: the box; smallpt's four tents) — so light
    /// tracing hands the image exactly the light that lands on it — and smallpt's tent
    /// weight of a camera sample equals the weight `targets` gives its pixel there.
    #[test]
    fn the_eye_inverts_the_camera_and_its_filters_partition_the_film() {
        for name in ["cornell", "smallpt"] {
            let scene = scenes::build(name, Some((40, 30)), 0.5).unwrap();
            let eye = Eye::new(&scene).unwrap();
            let mut rng = Independent::new(9);
            for i in 0..2000u32 {
                rng.start(0, i);
                let (px, py) = ((rng.next_1d() * 40.0) as u32, (rng.next_1d() * 30.0) as u32);
                let u = rng.next_2d();
                let (ray, p_expected, index) = match scene.film {
                    Film::Camera => {
                        let film = pathmath::camera::Camera::film((px, py), u, 40, 30);
                        (scene.camera.ray(film, Vec2::splat(0.5)), film * Vec2::new(40.0, 30.0), (py * 40 + px) as usize)
                    }
                    Film::Smallpt => {
                        let ray = scenes::smallpt_ray((px, py), (0.0, 0.0), u, (40.0, 30.0));
                        let t = |u: f32| scenes::smallpt_tent(2.0 * u as f64) as f32;
                        (ray, Vec2::new(px as f32 + (0.5 + t(u.x)) / 2.0, py as f32 + (0.5 + t(u.y)) / 2.0), ((29 - py) * 40 + px) as usize)
                    }
                };
                let p = eye.raster(ray.direction).unwrap();
                assert!((p - p_expected).abs().max_element() < 1e-5, "{name}: ray through {p_expected} meets the film at {p}");
                let (targets, count) = eye.targets(p);
                let total: f32 = targets[..count].iter().map(|t| t.1).sum();
                let inside = p.x >= 0.25 && p.y >= 0.25 && p.x <= 39.75 && p.y <= 29.75;
                if inside {
                    assert!((total - 1.0).abs() < 1e-5, "{name}: filters at {p} sum to {total}");
                }
                if scene.film == Film::Smallpt {
                    let tent = |u: f32| 1.0 - scenes::smallpt_tent(2.0 * u as f64).abs() as f32;
                    let own: f32 = targets[..count].iter().filter(|t| t.0 == index).map(|t| t.1).sum();
                    // The sample's own subpixel (0, 0) of pixel (px, py); its other
                    // subpixels' tents may cover p too: at least the sample's weight, less
                    // what the raster's 10⁻⁵ px moves a product of two tents of slope 2:
                    // 4·10⁻⁵ (measured 8.6·10⁻⁶), and 10⁻⁵ more for rounding.
                    assert!(own >= tent(u.x) * tent(u.y) - 5e-5, "{name}: sample weight {} but its pixel gets {own}", tent(u.x) * tent(u.y));
                }
                // The Jacobian by central differences: directions turned by ±δ about two
                // orthonormal tangents of the ray map to raster steps whose parallelogram
                // has area J (2δ)² (to O(δ²) = 10⁻⁴ and the f32 raster's 10⁻⁵ px).
                let d = 1e-2f32;
                let (t1, t2) = ray.direction.any_orthonormal_pair();
                let step = |t: Vec3| (eye.raster((ray.direction + d * t).normalize()).unwrap() - eye.raster((ray.direction - d * t).normalize()).unwrap()) / (2.0 * d);
                let (a, b) = (step(t1), step(t2));
                let fd = (a.x * b.y - a.y * b.x).abs();
                let j = eye.jacobian(ray.direction);
                assert!((fd / j - 1.0).abs() < 2e-3, "{name}: J = {j}, by differences {fd}");
            }
        }
    }

    /// `pdf_dir` and `bsdf` — a shortcut for Lambertian surfaces that builds no frame —
    /// agree with the material's own `pdf` and `eval` in the frame oriented by the
    /// direction arrived from, for every material of the Cornell box and Veach's scene
    /// (diffuse, mirror, glass, glossy), directions on both sides: to 10⁻⁶ relative (f32
    /// rounding of a few products; a side test that differs, or a missing cos θ, is a
    /// difference of order 1).
    #[test]
    fn the_lambertian_shortcut_is_the_materials_density_and_bsdf() {
        let mut rng = Independent::new(21);
        let mut diffuse = 0;
        for name in ["cornell", "veach"] {
            let scene = scenes::build(name, Some((8, 8)), 0.5).unwrap();
            for shape in 0..scene.objects.len() {
                let m = scene.objects[shape].material;
                for i in 0..500u32 {
                    rng.start(shape as u32, i);
                    let n = pathmath::sampling::uniform_sphere(rng.next_2d());
                    let (from, to) = (pathmath::sampling::uniform_sphere(rng.next_2d()), pathmath::sampling::uniform_sphere(rng.next_2d()));
                    let v = Vertex { p: Vec3::ZERO, n, shape, beta: Vec3::ONE, back: from, delta: m.is_delta(), pdf_fwd: 0.0, pdf_rev: 0.0 };
                    let frame = Frame::from_normal(if from.dot(n) > 0.0 { n } else { -n });
                    let (want_pdf, want_f) = if m.is_delta() { (0.0, Vec3::ZERO) } else { (m.pdf(frame.to_local(from), frame.to_local(to)), m.eval(frame.to_local(from), frame.to_local(to))) };
                    let (got_pdf, got_f) = (pdf_dir(&scene, &v, from, to), if m.is_delta() { Vec3::ZERO } else { bsdf(&scene, &v, from, to) });
                    assert!(got_pdf.is_finite() && (got_pdf - want_pdf).abs() <= 1e-6 * want_pdf.max(1.0), "{name} shape {shape}: pdf {got_pdf} vs {want_pdf}");
                    assert!(got_f.is_finite() && (got_f - want_f).abs().max_element() <= 1e-6 * want_f.max_element().max(1.0), "{name} shape {shape}: f {got_f} vs {want_f}");
                    diffuse += (matches!(m, Material::Diffuse(_)) && want_pdf > 0.0) as u32;
                }
            }
        }
        // Lambertian pairs compared with a nonzero density: 3007 at this seed (about half
        // of each diffuse shape's 500 pairs are on one side); the floor, a third of that,
        // guards that the shortcut's branch is what was tested.
        assert!(diffuse > 1000, "{diffuse}");
    }

    /// Fixed-point splats are exact: the same numbers added in two orders give the same
    /// bits, and a sum past 2⁶⁴ units (2³² in radiance) carries into the high word.
    #[test]
    fn splats_sum_exactly_in_any_order() {
        let values: Vec<Vec3> = (0..1000).map(|i| Vec3::new(i as f32 * 0.37, 1e-3 / (i + 1) as f32, (i % 7) as f32 * 1e7)).collect();
        let (a, b) = (Splats::new(1), Splats::new(1));
        values.iter().for_each(|&v| a.add(0, v));
        values.iter().rev().for_each(|&v| b.add(0, v));
        assert_eq!(a.get(0), b.get(0));
        let exact: f64 = values.iter().map(|v| (v.z as f64 * SPLAT_SCALE).round() / SPLAT_SCALE).sum();
        assert!(exact > 2f64.powi(32) && (a.get(0).z as f64 / exact - 1.0).abs() < 1e-7, "{} vs {exact}", a.get(0).z);
    }
}
