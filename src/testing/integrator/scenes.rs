//! The analytic scenes: each built from the library's shapes, BSDFs, lights and camera,
//! with the radiance every camera ray must see written out in closed form (f64, from the
//! scene's numbers, never from the geometry code or the estimator under test).

use std::f64::consts::PI;
use std::fmt;
use std::sync::{Arc, OnceLock};

use glam::{DVec3, Vec2, Vec3};

use crate::bsdf::{Bsdf, Dielectric, Lambertian, Mirror, RoughConductor, Scaled};
use crate::camera::{Camera, Ray};
use crate::frame::Frame;
use crate::light::{AreaLight, EnvironmentLight, Light, LightChoice, Lights};
use crate::radiometry::{irradiance_polygon, irradiance_sphere};
use crate::shape::{Quad, Shape, Shapes, Sphere};

/// What a shape of a [`Scene`] is made of: any BSDF, shared (the path tracer's
/// `Material`).
pub type Material = Arc<dyn Bsdf + Send + Sync>;

/// The radiance a camera ray must see, per channel: a scene's closed form.
pub type ClosedForm = dyn Fn(&Ray) -> DVec3 + Send + Sync;

/// A scene whose image is known without rendering it: shapes with their materials, the
/// lights, a pinhole camera and a film, and the **closed form** of the radiance along
/// every camera ray ([`Scene::expected`]). The public fields are the ones a path tracer's
/// own scene has (`shapes`, `lights`, `camera`, `width`, `height`), so that an
/// integrator written against those runs on it unchanged.
///
/// [`analytic_scenes`] are the harness's; [`Scene::new`] builds one of your own.
#[derive(Clone)]
pub struct Scene {
    /// What the reports call it.
    pub name: String,
    /// The shapes, each with its material.
    pub shapes: Shapes<Material>,
    /// The lights: the emitting shapes and the sky.
    pub lights: Lights,
    /// The camera (rays through the film by [`Camera::ray`]).
    pub camera: Camera,
    /// The film's width in pixels.
    pub width: u32,
    /// The film's height in pixels.
    pub height: u32,
    /// Paths per pixel that [`super::verify_integrator`] traces by default (the scene's
    /// docs derive it from the standard error it gives).
    pub spp: u32,
    closed_form: Arc<ClosedForm>,
}

impl fmt::Debug for Scene {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Scene")
            .field("name", &self.name)
            .field("shapes", &self.shapes.len())
            .field("lights", &self.lights.len())
            .field("camera", &self.camera)
            .field("film", &(self.width, self.height))
            .field("spp", &self.spp)
            .finish_non_exhaustive()
    }
}

impl Scene {
    /// A scene of your own: its parts, `spp` paths per pixel for the harness, and
    /// `closed_form`, the radiance per channel along a camera ray (computed from the
    /// scene's numbers, never by the estimator that is being verified).
    #[must_use]
    pub fn new(
        name: impl Into<String>,
        shapes: Shapes<Material>,
        lights: Lights,
        camera: Camera,
        (width, height): (u32, u32),
        spp: u32,
        closed_form: impl Fn(&Ray) -> DVec3 + Send + Sync + 'static,
    ) -> Scene {
        Scene {
            name: name.into(),
            shapes,
            lights,
            camera,
            width,
            height,
            spp,
            closed_form: Arc::new(closed_form),
        }
    }

    /// The radiance per channel that arrives along the camera ray `ray`: the scene's
    /// closed form.
    #[must_use]
    pub fn expected(&self, ray: &Ray) -> DVec3 {
        (self.closed_form)(ray)
    }

    /// The expected value of pixel `(x, y)` under a box filter: the closed form averaged
    /// over the pixel's footprint by the midpoint rule on `n × n` camera rays (for
    /// comparing a rendered image; the harness itself compares ray by ray, which needs no
    /// quadrature). Where the radiance is smooth across the pixel the rule's error is
    /// `~(1/n)²/24` of its second difference there; a pixel cut by a silhouette is off by
    /// up to `~1/n` of the jump.
    #[must_use]
    pub fn expected_pixel(&self, (x, y): (u32, u32), n: u32) -> DVec3 {
        let n = n.max(1);
        let mut sum = DVec3::ZERO;
        for i in 0..n {
            for j in 0..n {
                let offset = Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
                let s = Camera::film((x, y), offset, self.width, self.height);
                sum += self.expected(&self.camera.ray(s, Vec2::splat(0.5)));
            }
        }
        sum / f64::from(n * n)
    }
}

/// The harness's analytic scenes, built on first use (the rough conductor's albedo table
/// is the only part that takes time, a fraction of a second). See
/// [`verify_integrator`](crate::testing::verify_integrator)'s module docs and the book's
/// chapter 1.5, "Verifying an integrator", for each scene's closed form and what it
/// exposes.
#[must_use]
pub fn analytic_scenes() -> &'static [Scene] {
    static SCENES: OnceLock<Vec<Scene>> = OnceLock::new();
    SCENES.get_or_init(|| {
        vec![
            furnace_sphere(
                "grey furnace: Lambertian",
                32,
                Lambertian::new(GREY),
                |_| f64::from(GREY.x),
            ),
            furnace_sphere("grey furnace: mirror", 4, Mirror::new(GREY), |_| {
                f64::from(GREY.x)
            }),
            grey_glass(),
            rough_gold(),
            white_furnace(),
            inside_glass(),
            closed_furnace(),
            quad_behind_screen(),
            quad_and_sphere(),
            reflecting_lamp(
                "lamp that reflects: a quad",
                rect_y(LAMP_HEIGHT, LAMP, LAMP),
            ),
            reflecting_lamp(
                "lamp that reflects: a sphere",
                sphere(DVec3::new(0.0, LAMP_HEIGHT, 0.0), LAMP[1]),
            ),
            sky_with_sun(),
        ]
    })
}

// ---------------------------------------------------------------------------------------
// Building blocks.

/// The grey of the grey furnaces.
const GREY: Vec3 = Vec3::splat(0.5);
/// The film of every scene: 32 × 32 pixels.
const FILM: (u32, u32) = (32, 32);
/// The index of refraction of every glass: inside over outside.
const ETA: f64 = 1.5;

fn material(b: impl Bsdf + Send + Sync + 'static) -> Material {
    Arc::new(b)
}

fn sphere(centre: DVec3, radius: f64) -> Shape {
    Sphere::new(centre, radius)
        .expect("a positive radius")
        .into()
}

/// The horizontal rectangle `x ∈ [x0, x1]`, `z ∈ [z0, z1]` at height `y`; its normal
/// (`e0 × e1`) is `+y`.
fn rect_y(y: f64, [x0, x1]: [f64; 2], [z0, z1]: [f64; 2]) -> Shape {
    Quad::new(
        DVec3::new(x0, y, z0),
        DVec3::new(0.0, 0.0, z1 - z0),
        DVec3::new(x1 - x0, 0.0, 0.0),
    )
    .expect("a rectangle")
    .into()
}

/// A pinhole at `eye` looking at `target`, y up, square film, vertical field of view in
/// degrees.
fn pinhole(eye: Vec3, target: Vec3, vfov: f32) -> Camera {
    Camera::pinhole(eye, target, Vec3::Y, vfov, 1.0).expect("a valid camera")
}

/// The lights: `area` (the shape's index and its radiance, grey) and a sky, each chosen
/// with probability `1/n`.
fn lights(
    shapes: &Shapes<Material>,
    area: &[(usize, f32)],
    sky: Option<EnvironmentLight>,
) -> Lights {
    let area = area.iter().map(|&(k, radiance)| AreaLight {
        light: Light::from(*shapes.get(k).expect("a shape of the scene").0),
        radiance: Vec3::splat(radiance),
        shape: k,
    });
    Lights::new(area, sky, LightChoice::Uniform).expect("valid lights")
}

/// The constant sky of radiance `l`.
fn constant_sky(l: f32) -> EnvironmentLight {
    EnvironmentLight::constant(Vec3::splat(l)).expect("a valid constant sky")
}

/// A camera ray in f64, its direction unit in f64.
fn ray64(ray: &Ray) -> (DVec3, DVec3) {
    (ray.origin.as_dvec3(), ray.direction.as_dvec3().normalize())
}

/// The nearest `t > 0` at which `o + t d` (`d` unit) meets the sphere `(c, r)`: the
/// quadratic `t² − 2 b t + k = 0`, `b = d·(c − o)`, `k = |c − o|² − r²`.
fn hit_sphere(o: DVec3, d: DVec3, c: DVec3, r: f64) -> Option<f64> {
    let oc = c - o;
    let (b, k) = (d.dot(oc), oc.length_squared() - r * r);
    let disc = b * b - k;
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    [b - s, b + s].into_iter().find(|&t| t > 0.0)
}

/// The `t > 0` at which `o + t d` meets the horizontal rectangle of [`rect_y`].
fn hit_rect_y(o: DVec3, d: DVec3, y: f64, [x0, x1]: [f64; 2], [z0, z1]: [f64; 2]) -> Option<f64> {
    let t = (y - o.y) / d.y;
    let p = o + t * d;
    (t > 0.0 && (x0..=x1).contains(&p.x) && (z0..=z1).contains(&p.z)).then_some(t)
}

/// The vertices of the horizontal rectangle at height `y`, for Lambert's formula.
fn rect_vertices(y: f64, [x0, x1]: [f64; 2], [z0, z1]: [f64; 2]) -> [Vec3; 4] {
    [[x0, z0], [x1, z0], [x1, z1], [x0, z1]].map(|[x, z]| DVec3::new(x, y, z).as_vec3())
}

/// The unpolarised Fresnel reflectance of a smooth interface into index `eta` (relative)
/// at the incidence `cos θi` from outside, in f64 (Fresnel's equations written out: an
/// independent route from the library's f32 `vector::fresnel_dielectric`).
fn fresnel(cos_i: f64, eta: f64) -> f64 {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    0.5 * (rs * rs + rp * rp)
}

// ---------------------------------------------------------------------------------------
// The furnaces of one sphere.

/// The furnaces' sphere: radius 1 at the origin.
const BALL: (DVec3, f64) = (DVec3::ZERO, 1.0);

/// A sphere of `bsdf` under a constant sky of radiance 1, seen from 3.5 away with a
/// field of view of 38° (the sphere fills 87 % of the film's height; the corners see the
/// sky). Rays that hit the sphere at the incidence `cos θ` see `on_sphere(cos θ)`, the
/// others the sky.
fn furnace_sphere(
    name: &str,
    spp: u32,
    bsdf: impl Bsdf + Send + Sync + 'static,
    on_sphere: impl Fn(f64) -> f64 + Send + Sync + 'static,
) -> Scene {
    let shapes = Shapes::with_payloads([(sphere(BALL.0, BALL.1), material(bsdf))]);
    let lights = lights(&shapes, &[], Some(constant_sky(1.0)));
    let camera = pinhole(Vec3::new(0.0, 0.0, 3.5), Vec3::ZERO, 38.0);
    Scene::new(name, shapes, lights, camera, FILM, spp, move |ray| {
        let (o, d) = ray64(ray);
        let l = match hit_sphere(o, d, BALL.0, BALL.1) {
            Some(t) => on_sphere(-d.dot((o + t * d - BALL.0) / BALL.1)),
            None => 1.0,
        };
        DVec3::splat(l)
    })
}

/// Smooth glass (η = 1.5) scaled by ½ in the furnace: `s R + s² T² / (1 − s R)` at the
/// camera ray's incidence.
fn grey_glass() -> Scene {
    let s = f64::from(GREY.x);
    let glass = Scaled::new(Dielectric::new(ETA as f32), GREY);
    furnace_sphere("grey furnace: glass", 32, glass, move |cos| {
        let r = fresnel(cos, ETA);
        let t = 1.0 - r;
        s * r + s * s * t * t / (1.0 - s * r)
    })
}

/// Rough gold (GGX α = 0.3) in the furnace: its directional albedo at the camera ray's
/// incidence, from a table of quadratures of `eval · cos` ([`AlbedoTable`]).
fn rough_gold() -> Scene {
    let gold = RoughConductor::new(
        0.3,
        Vec3::new(0.166, 0.433, 1.4),
        Vec3::new(3.15, 2.36, 1.87),
    );
    let table = AlbedoTable::new(&gold);
    furnace_sphere("grey furnace: rough gold", 96, gold, move |cos| {
        table.at(cos)
    })
}

/// The directional albedo `A(cos θo) = ∫ f(wo, wi) cos θi dωi` of a reflector (the mean
/// of its channels), tabulated at `√cos θo = (k + ½)/N`, `k = 0 … N − 1`, `N = 32`
/// (nodes crowd towards grazing, where the albedo bends), each by [`albedo`]; in between,
/// the cubic through the four nearest nodes in `√cos θo`. The unit test checks the
/// table against a quadrature twice as fine in both variables at cosines between the
/// nodes and at grazing.
#[derive(Clone, Debug)]
pub(crate) struct AlbedoTable {
    values: Vec<f64>,
}

impl AlbedoTable {
    const NODES: usize = 32;

    /// The table of `bsdf` (its nodes on every core with the `parallel` feature).
    pub(crate) fn new(bsdf: &(dyn Bsdf + Sync)) -> AlbedoTable {
        let node = |k: usize| albedo(bsdf, ((k as f64 + 0.5) / Self::NODES as f64).powi(2), 1);
        #[cfg(feature = "parallel")]
        let values = {
            use rayon::prelude::*;
            (0..Self::NODES).into_par_iter().map(node).collect()
        };
        #[cfg(not(feature = "parallel"))]
        let values = (0..Self::NODES).map(node).collect();
        AlbedoTable { values }
    }

    /// The albedo at `cos θo ∈ [0, 1]`.
    pub(crate) fn at(&self, cos: f64) -> f64 {
        let n = Self::NODES;
        let x = cos.clamp(0.0, 1.0).sqrt() * n as f64 - 0.5;
        let i = (x.floor() as isize - 1).clamp(0, n as isize - 4) as usize;
        let xs: [f64; 4] = std::array::from_fn(|k| (i + k) as f64);
        (0..4)
            .map(|k| {
                let basis: f64 = (0..4)
                    .filter(|&m| m != k)
                    .map(|m| (x - xs[m]) / (xs[k] - xs[m]))
                    .product();
                basis * self.values[i + k]
            })
            .sum()
    }
}

/// `∫ f(wo, wi) cos θi dωi` over the upper hemisphere (the mean of the channels) at
/// `cos θo`, by the midpoint rule on `(cos θi, φ)`, where `dω = d cos θ dφ`: `256 · fine`
/// cells in `cos θi` and `clamp(16/cos θo, 64, 1024) · fine` in `φ ∈ [0, π]` (the lobe
/// is symmetric about `wo`'s plane; the rule is doubled). The midpoint rule of a smooth
/// periodic function converges faster than any power once its cells resolve the lobe,
/// and towards grazing the lobe narrows in `φ` as `~cos θo`, hence the finer `φ`.
pub(crate) fn albedo(bsdf: &dyn Bsdf, cos_o: f64, fine: usize) -> f64 {
    let n_cos = 256 * fine;
    let n_phi = (16.0 / cos_o).clamp(64.0, 1024.0) as usize * fine;
    let wo = Vec3::new((1.0 - cos_o * cos_o).sqrt() as f32, 0.0, cos_o as f32);
    let mut sum = 0.0;
    for i in 0..n_cos {
        let z = (i as f64 + 0.5) / n_cos as f64;
        let r = (1.0 - z * z).sqrt();
        for j in 0..n_phi {
            let phi = PI * (j as f64 + 0.5) / n_phi as f64;
            let wi = DVec3::new(r * phi.cos(), r * phi.sin(), z).as_vec3();
            sum += bsdf.eval(wo, wi).as_dvec3().element_sum() / 3.0 * z;
        }
    }
    2.0 * sum * PI / (n_cos * n_phi) as f64
}

// ---------------------------------------------------------------------------------------
// White furnaces and the closed one.

/// The white furnace with delta lobes: a white floor, a white Lambertian sphere, a
/// glass sphere and a white mirror sphere under a constant sky of radiance 1. Nothing
/// absorbs, so the radiance is 1 along every ray.
fn white_furnace() -> Scene {
    let shapes = Shapes::with_payloads([
        (
            rect_y(-0.8, [-1.5, 1.5], [-1.5, 1.5]),
            material(Lambertian::new(Vec3::ONE)),
        ),
        (
            sphere(DVec3::new(-0.6, 0.0, 0.0), 0.5),
            material(Lambertian::new(Vec3::ONE)),
        ),
        (
            sphere(DVec3::new(0.5, 0.0, -0.3), 0.5),
            material(Dielectric::new(ETA as f32)),
        ),
        (
            sphere(DVec3::new(0.2, 0.8, -0.8), 0.4),
            material(Mirror::new(Vec3::ONE)),
        ),
    ]);
    let lights = lights(&shapes, &[], Some(constant_sky(1.0)));
    let camera = pinhole(Vec3::new(0.0, 0.8, 3.0), Vec3::new(0.0, 0.1, 0.0), 50.0);
    Scene::new(
        "white furnace: glass and a mirror",
        shapes,
        lights,
        camera,
        FILM,
        48,
        |_| DVec3::ONE,
    )
}

/// The eye at the centre of a glass sphere (radius ½) in a white furnace (a white floor,
/// a white Lambertian and a white mirror sphere outside it, a constant sky of radiance
/// 1): every camera ray meets the glass at normal incidence, and so does every ray it
/// reflects, so the radiance is `T η² Σ Rᵏ = η²` = 2.25 along every ray.
fn inside_glass() -> Scene {
    let centre = DVec3::new(0.0, 0.5, 0.0);
    let shapes = Shapes::with_payloads([
        (sphere(centre, 0.5), material(Dielectric::new(ETA as f32))),
        (
            rect_y(-0.25, [-2.0, 2.0], [-2.0, 2.0]),
            material(Lambertian::new(Vec3::ONE)),
        ),
        (
            sphere(DVec3::new(1.0, 0.25, -1.1), 0.45),
            material(Lambertian::new(Vec3::ONE)),
        ),
        (
            sphere(DVec3::new(-1.0, 0.4, -1.0), 0.4),
            material(Mirror::new(Vec3::ONE)),
        ),
    ]);
    let lights = lights(&shapes, &[], Some(constant_sky(1.0)));
    let eye = centre.as_vec3();
    let camera = pinhole(eye, Vec3::new(0.0, 0.1, -1.5), 70.0);
    Scene::new(
        "white furnace seen from inside glass",
        shapes,
        lights,
        camera,
        FILM,
        64,
        |_| DVec3::splat(ETA * ETA),
    )
}

/// The albedo of the closed furnace.
const CLOSED_ALBEDO: f64 = 0.8;

/// The camera inside a sphere (radius 1) whose inside is Lambertian of albedo ρ = 0.8
/// and emits radiance 1: `L = 1 + ρ L`, so `L = 1/(1 − ρ)` = 5 along every ray.
fn closed_furnace() -> Scene {
    let shapes = Shapes::with_payloads([(
        sphere(DVec3::ZERO, 1.0),
        material(Lambertian::new(Vec3::splat(CLOSED_ALBEDO as f32))),
    )]);
    let lights = lights(&shapes, &[(0, 1.0)], None);
    let camera = pinhole(Vec3::new(0.1, 0.2, 0.05), Vec3::new(0.3, 0.1, -1.0), 70.0);
    Scene::new("closed furnace", shapes, lights, camera, FILM, 512, |_| {
        DVec3::splat(1.0 / (1.0 - CLOSED_ALBEDO))
    })
}

// ---------------------------------------------------------------------------------------
// Direct light.

/// The albedo of the direct scenes' floors.
const FLOOR: f64 = 0.5;
/// The extent of the screen and two-light scenes' floors (past all the camera sees).
const FLOOR_X: [f64; 2] = [-8.0, 8.0];
const FLOOR_Z: [f64; 2] = [-8.0, 8.0];

/// The floor of the screen and two-light scenes: Lambertian of albedo [`FLOOR`], past all
/// the camera sees.
fn floor() -> (Shape, Material) {
    (
        rect_y(0.0, FLOOR_X, FLOOR_Z),
        material(Lambertian::new(Vec3::splat(FLOOR as f32))),
    )
}

/// The radiance a Lambertian floor of albedo [`FLOOR`] reflects under irradiance `e`.
fn floor_radiance(e: f64) -> f64 {
    FLOOR * e / PI
}

/// The camera of the direct scenes: 0.9 above the floor, pitched down so steeply that
/// its whole frustum is below the horizon (it sees the floor only, from 0.6 to 4.6
/// ahead). `x` shifts it sideways.
fn floor_camera(x: f32) -> Camera {
    pinhole(Vec3::new(x, 0.9, 1.3), Vec3::new(x, 0.0, -0.2), 40.0)
}

/// The screen scene's light: a rectangle at height 1.2, radiance 10, facing up (only a
/// two-sided light lights the floor).
const SCREENED_LIGHT: (f64, [f64; 2], [f64; 2], f32) = (1.2, [-0.5, 0.5], [-0.4, 0.4], 10.0);
/// The black screen between it and the floor, at height 1.
const SCREEN: (f64, [f64; 2], [f64; 2]) = (1.0, [0.0, 2.0], [-2.0, 2.0]);

/// A Lambertian floor (ρ = ½) under a quad light, part of which a black screen hides
/// from every point of the floor the camera sees (from 18 % to 82 % of its area, across
/// the image): the visible part of the light is the light less the screen's shadow on the
/// light's plane seen from the floor point — both rectangles, so Lambert's formula
/// gives `E = E(light) − E(light ∩ shadow)`.
fn quad_behind_screen() -> Scene {
    let (hl, lx, lz, le) = SCREENED_LIGHT;
    let (hs, sx, sz) = SCREEN;
    let black = || material(Lambertian::new(Vec3::ZERO));
    let shapes = Shapes::with_payloads([
        floor(),
        (rect_y(hl, lx, lz), black()),
        (rect_y(hs, sx, sz), black()),
    ]);
    let lights = lights(&shapes, &[(1, le)], None);
    Scene::new(
        "direct: a quad light behind a screen",
        shapes,
        lights,
        floor_camera(0.0),
        FILM,
        512,
        move |ray| {
            let (o, d) = ray64(ray);
            let floor = hit_rect_y(o, d, 0.0, FLOOR_X, FLOOR_Z);
            let light = hit_rect_y(o, d, hl, lx, lz);
            let screen = hit_rect_y(o, d, hs, sx, sz);
            let first = [(floor, 0), (light, 1), (screen, 2)]
                .into_iter()
                .filter_map(|(t, k)| t.map(|t| (t, k)))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let l = match first {
                Some((t, 0)) => {
                    let p = o + t * d;
                    // The screen's shadow on the light's plane seen from p: the screen
                    // scaled about p by hl/hs, intersected with the light.
                    let k = hl / hs;
                    let shadow = |[a0, a1]: [f64; 2], pc: f64, [l0, l1]: [f64; 2]| {
                        [(pc + (a0 - pc) * k).max(l0), (pc + (a1 - pc) * k).min(l1)]
                    };
                    let (bx, bz) = (shadow(sx, p.x, lx), shadow(sz, p.z, lz));
                    let pf = p.as_vec3();
                    let full = irradiance_polygon(le, pf, Vec3::Y, &rect_vertices(hl, lx, lz));
                    let hidden = if bx[0] < bx[1] && bz[0] < bz[1] {
                        irradiance_polygon(le, pf, Vec3::Y, &rect_vertices(hl, bx, bz))
                    } else {
                        0.0
                    };
                    floor_radiance((f64::from(full) - f64::from(hidden)).max(0.0))
                }
                Some((_, 1)) => f64::from(le),
                _ => 0.0,
            };
            DVec3::splat(l)
        },
    )
}

/// The two-light scene's quad: a rectangle at height 0.9, radiance 4.
const QUAD_LIGHT: (f64, [f64; 2], [f64; 2], f32) = (0.9, [-0.2, 0.8], [-0.5, 0.5], 4.0);
/// Its sphere light: centre, radius (wholly below the quad's plane, so the quad cannot
/// hide it), radiance.
const SPHERE_LIGHT: (DVec3, f64, f32) = (DVec3::new(-0.9, 0.35, 0.0), 0.25, 8.0);

/// A Lambertian floor (ρ = ½) under a quad light and a sphere light, each chosen with
/// probability ½: `E = E_quad + E_sphere`, Lambert's formula and the sphere's
/// irradiance (`radiometry`). Neither light hides the other from any floor point the
/// camera sees (`tests/integrator.rs` checks it segment by segment).
fn quad_and_sphere() -> Scene {
    let (hq, qx, qz, lq) = QUAD_LIGHT;
    let (c, r, ls) = SPHERE_LIGHT;
    let black = || material(Lambertian::new(Vec3::ZERO));
    let shapes = Shapes::with_payloads([
        floor(),
        (rect_y(hq, qx, qz), black()),
        (sphere(c, r), black()),
    ]);
    let lights = lights(&shapes, &[(1, lq), (2, ls)], None);
    Scene::new(
        "direct: a quad light and a sphere light",
        shapes,
        lights,
        floor_camera(0.4),
        FILM,
        512,
        move |ray| {
            let (o, d) = ray64(ray);
            let floor = hit_rect_y(o, d, 0.0, FLOOR_X, FLOOR_Z);
            let quad = hit_rect_y(o, d, hq, qx, qz);
            let ball = hit_sphere(o, d, c, r);
            let first = [(floor, 0), (quad, 1), (ball, 2)]
                .into_iter()
                .filter_map(|(t, k)| t.map(|t| (t, k)))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let l = match first {
                Some((t, 0)) => {
                    let p = o + t * d;
                    let pf = p.as_vec3();
                    let e_quad = irradiance_polygon(lq, pf, Vec3::Y, &rect_vertices(hq, qx, qz));
                    let to = c - p;
                    let dist = to.length();
                    let e_ball = irradiance_sphere(ls, r as f32, dist as f32, (to.y / dist) as f32);
                    floor_radiance(f64::from(e_quad) + f64::from(e_ball))
                }
                Some((_, 1)) => f64::from(lq),
                Some((_, _)) => f64::from(ls),
                None => 0.0,
            };
            DVec3::splat(l)
        },
    )
}

/// The height of the reflecting lamps (their f32 hit points round to one side of the
/// quad's plane there, which a light sample from the lamp itself sees as a hemisphere)
/// and their extent, `x, z ∈ [−½, ½]` (the sphere's radius is ½).
const LAMP_HEIGHT: f64 = 1.6;
const LAMP: [f64; 2] = [-0.5, 0.5];

/// A Lambertian lamp (ρ = ½, radiance 1) alone in the dark, seen from below: nothing
/// lights it but itself, and a plane sees nothing of itself, a sphere nothing of itself
/// from outside, so every camera ray that meets it sees exactly its radiance, 1, and
/// every other ray 0 — along every path (zero variance). A next-event estimation that
/// lets the lamp light the point it stands on reads more (+20 % on the quad, +9 % on the
/// sphere, measured with a tracer on the library before `Shapes::unoccluded` knew it).
fn reflecting_lamp(name: &str, lamp: Shape) -> Scene {
    let shapes = Shapes::with_payloads([(lamp, material(Lambertian::new(GREY)))]);
    let lights = lights(&shapes, &[(0, 1.0)], None);
    let eye = Vec3::new(0.1, 0.0, 0.05);
    let camera = Camera::pinhole(eye, eye + Vec3::Y, Vec3::Z, 45.0, 1.0).expect("a valid camera");
    Scene::new(name, shapes, lights, camera, FILM, 16, move |ray| {
        let (o, d) = ray64(ray);
        let hit = match lamp {
            Shape::Quad(_) => hit_rect_y(o, d, LAMP_HEIGHT, LAMP, LAMP),
            Shape::Sphere(_) => hit_sphere(o, d, DVec3::new(0.0, LAMP_HEIGHT, 0.0), LAMP[1]),
        };
        DVec3::splat(if hit.is_some() { 1.0 } else { 0.0 })
    })
}

/// The sky of [`sky_with_sun`]: its radiance, the sun's radiance above it, the rows of
/// the lat-long map (the sun is its first [`SUN_ROWS`] rows) and the sun's direction.
const SKY: f32 = 0.5;
const SUN: f32 = 200.0;
const SKY_ROWS: usize = 64;
const SUN_ROWS: usize = 2;

/// The sun's direction: 35° from the zenith.
fn sun_direction() -> DVec3 {
    let a = 35f64.to_radians();
    DVec3::new(0.6 * a.sin(), a.cos(), -0.8 * a.sin())
}

/// A Lambertian floor (ρ = ½) under a constant sky of radiance ½ with a sun: a cap of
/// half-angle `θs = π · 2/64` (5.6°, solid angle 0.030 sr) of radiance 200.5, 35° from
/// the zenith. The sky is a lat-long map of one column and 64 rows whose pole is the
/// sun, so the cap is exactly its first two rows. The floor sees the whole sky above
/// its horizon and the whole cap, so `E = π L_sky + π L_sun sin² θs cos 35°`.
fn sky_with_sun() -> Scene {
    let sun = sun_direction();
    let rows: Vec<Vec3> = (0..SKY_ROWS)
        .map(|y| Vec3::splat(SKY + if y < SUN_ROWS { SUN } else { 0.0 }))
        .collect();
    let sky = EnvironmentLight::new(rows, 1, SKY_ROWS, Frame::from_normal(sun.as_vec3()))
        .expect("a valid sky");
    let shapes = Shapes::with_payloads([(
        rect_y(0.0, [-20.0, 20.0], [-20.0, 20.0]),
        material(Lambertian::new(Vec3::splat(FLOOR as f32))),
    )]);
    let lights = lights(&shapes, &[], Some(sky));
    let theta_s = PI * SUN_ROWS as f64 / SKY_ROWS as f64;
    // The cap's irradiance is the sphere's of the same cone: sin α = sin θs.
    let e_sun = f64::from(irradiance_sphere(
        SUN,
        theta_s.sin() as f32,
        1.0,
        sun.y as f32,
    ));
    let e = PI * f64::from(SKY) + e_sun;
    Scene::new(
        "direct: a sky with a sun",
        shapes,
        lights,
        floor_camera(0.0),
        FILM,
        512,
        move |ray| {
            let (o, d) = ray64(ray);
            let l = if hit_rect_y(o, d, 0.0, [-20.0, 20.0], [-20.0, 20.0]).is_some() {
                floor_radiance(e)
            } else {
                f64::from(SKY)
                    + if d.dot(sun) >= theta_s.cos() {
                        f64::from(SUN)
                    } else {
                        0.0
                    }
            };
            DVec3::splat(l)
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rough gold's albedo table against a quadrature twice as fine in both
    /// variables, at cosines between its nodes (where interpolation is worst), at grazing
    /// and at normal incidence (where the quadrature's cells are coarsest for the lobe):
    /// within 5·10⁻⁵, a sixth of the allowance of the comparisons (5·10⁻⁴ of the value,
    /// the albedo being > 0.5).
    #[test]
    fn the_albedo_table_is_its_quadrature() {
        let gold = RoughConductor::new(
            0.3,
            Vec3::new(0.166, 0.433, 1.4),
            Vec3::new(3.15, 2.36, 1.87),
        );
        let table = AlbedoTable::new(&gold);
        let mut worst = (0.0f64, 0.0);
        // Halfway between nodes (in √cos θo), from grazing to normal incidence, and the ends.
        let between = [0, 1, 2, 4, 8, 16, 24, 30].map(|k| ((k as f64 + 1.0) / 32.0).powi(2));
        for k in between.into_iter().chain([0.0005, 0.999, 1.0]) {
            let fine = albedo(&gold, k, 2);
            let err = (table.at(k) - fine).abs();
            assert!(fine.is_finite() && fine > 0.5, "albedo {fine} at {k}");
            if err > worst.0 {
                worst = (err, k);
            }
        }
        assert!(
            worst.0 <= 5e-5,
            "the table is off by {:e} at cos θo = {}",
            worst.0,
            worst.1
        );
    }
}
