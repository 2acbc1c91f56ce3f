//! The scenes the renderers share (`pathtracer`, `bdpt`, `filters`, the tracer's bench),
//! as data on the library's types: a scene is its shapes, each carrying its BSDF
//! (`pathmath::shape::Shapes`), its lights (`pathmath::light::Lights`: every emitting
//! shape, and a sky if it has one), a camera and a film size.
//!
//! The scenes: `cornell` (default), `cornell-gold`, `veach` (Veach's MIS plates, as in
//! Nori's `veach_mi`), `smallpt` (the nine spheres of Kevin Beason's smallpt), `sky`
//! (three spheres on a floor under an environment map), and four whose every pixel has a
//! closed form (the tests' `reference.rs`): `furnace` (1/(1 − ρ) everywhere),
//! `sky-furnace` (1 everywhere), and `direct-quad` and `direct-sphere`, a diffuse floor
//! under one light and nothing else.
#![allow(dead_code)] // each renderer uses a different subset

use std::f32::consts::{PI, TAU};
use std::sync::Arc;

use glam::{DVec3, Vec3};
use pathmath::bsdf::{Bsdf, Dielectric, Lambertian, Mirror, RoughConductor, Scaled};
use pathmath::camera::Camera;
use pathmath::frame::Frame;
use pathmath::light::{AreaLight, EnvironmentLight, Light, LightChoice, Lights, SphereLight};
use pathmath::shape::{Quad, Shape, Shapes, Sphere};

/// What a shape is made of.
pub type Material = Arc<dyn Bsdf + Send + Sync>;

/// A scene: its shapes with their materials, its lights, the camera and the film's size.
pub struct Scene {
    pub shapes: Shapes<Material>,
    pub lights: Lights,
    pub camera: Camera,
    pub width: u32,
    pub height: u32,
}

/// One shape of a scene description, its material, and the light it is if it emits.
struct Object {
    shape: Shape,
    bsdf: Material,
    light: Option<(Light, Vec3)>,
}

impl Scene {
    /// The scene of `objects` under `sky`: every object that emits is an area light, each
    /// light chosen with probability 1/n (the sky too).
    fn new(
        objects: Vec<Object>,
        sky: Option<EnvironmentLight>,
        camera: Camera,
        (width, height): (u32, u32),
    ) -> Scene {
        let area: Vec<AreaLight> = objects
            .iter()
            .enumerate()
            .filter_map(|(shape, o)| {
                o.light.map(|(light, radiance)| AreaLight {
                    light,
                    radiance,
                    shape,
                })
            })
            .collect();
        let lights = Lights::new(area, sky, LightChoice::Uniform).expect("valid lights");
        let shapes = Shapes::with_payloads(objects.into_iter().map(|o| (o.shape, o.bsdf)));
        Scene {
            shapes,
            lights,
            camera,
            width,
            height,
        }
    }
}

fn sphere(centre: [f64; 3], radius: f64) -> Shape {
    Sphere::new(DVec3::from_array(centre), radius)
        .expect("a positive radius")
        .into()
}

fn quad(corner: [f64; 3], e0: [f64; 3], e1: [f64; 3]) -> Shape {
    let [c, e0, e1] = [corner, e0, e1].map(DVec3::from_array);
    Quad::new(c, e0, e1)
        .expect("a quad has non-parallel edges")
        .into()
}

fn obj(shape: Shape, bsdf: impl Bsdf + Send + Sync + 'static) -> Object {
    Object {
        shape,
        bsdf: Arc::new(bsdf),
        light: None,
    }
}

fn diffuse(shape: Shape, rho: [f32; 3]) -> Object {
    obj(shape, Lambertian::new(Vec3::from_array(rho)))
}

/// A diffuse parallelogram `corner + s e0 + t e1`.
fn wall(corner: [f64; 3], e0: [f64; 3], e1: [f64; 3], rho: [f32; 3]) -> Object {
    diffuse(quad(corner, e0, e1), rho)
}

/// A black shape that emits `radiance` from every point and face.
fn light(shape: Shape, radiance: f32) -> Object {
    Object {
        light: Some((Light::from(shape), Vec3::splat(radiance))),
        ..obj(shape, Lambertian::new(Vec3::ZERO))
    }
}

/// A diffuse square floor of half-width `half` at height `y`, its normal (e0 × e1) up.
fn floor(y: f64, half: f64, rho: [f32; 3]) -> Object {
    wall(
        [-half, y, -half],
        [0.0, 0.0, 2.0 * half],
        [2.0 * half, 0.0, 0.0],
        rho,
    )
}

/// A sphere of `bsdf` that does not emit.
fn ball(centre: [f64; 3], radius: f64, bsdf: impl Bsdf + Send + Sync + 'static) -> Object {
    obj(sphere(centre, radius), bsdf)
}

/// Rough gold: GGX α = 0.2, gold's complex index at about 650, 550 and 450 nm.
fn gold() -> RoughConductor {
    RoughConductor::new(
        0.2,
        Vec3::new(0.166, 0.433, 1.4),
        Vec3::new(3.15, 2.36, 1.87),
    )
}

/// A lat-long RGB map and its size (`pathmath::light::EnvironmentLight::new`'s layout).
pub type SkyMap = (Vec<Vec3>, usize, usize);

/// The furnace's albedo when it is built by name.
pub const FURNACE_ALBEDO: f32 = 0.5;

/// The scene called `name` at `size` (or its default size); the `sky` scene's map is
/// `env` if given.
pub fn build(name: &str, size: Option<(u32, u32)>, env: Option<SkyMap>) -> Result<Scene, String> {
    let s = |default| size.unwrap_or(default);
    match name {
        "cornell" => Ok(cornell(s((512, 512)), false)),
        "cornell-gold" => Ok(cornell(s((512, 512)), true)),
        "veach" => Ok(veach(s((768, 512)))),
        "smallpt" => Ok(smallpt(s((1024, 768)))),
        "sky" => sky(s((640, 360)), env),
        "sky-furnace" => Ok(sky_furnace(s((64, 64)))),
        "direct-quad" => Ok(direct(s((256, 256)), DirectLight::Quad)),
        "direct-sphere" => Ok(direct(s((256, 256)), DirectLight::Sphere)),
        "furnace" => Ok(furnace(s((64, 64)), FURNACE_ALBEDO)),
        other => Err(format!(
            "unknown scene {other:?} (cornell, cornell-gold, veach, smallpt, sky, furnace, sky-furnace, direct-quad, direct-sphere)"
        )),
    }
}

/// A pinhole at `eye` looking at `target`, y up, with the vertical field of view `vfov`
/// in degrees, for a film of `(w, h)` pixels.
fn camera((eye, target, vfov): ([f32; 3], [f32; 3], f32), (w, h): (u32, u32)) -> Camera {
    let (eye, target) = (Vec3::from_array(eye), Vec3::from_array(target));
    Camera::pinhole(eye, target, Vec3::Y, vfov, w as f32 / h as f32)
        .expect("scene cameras are valid")
}

/// A box 2 × 2 × 2 with a square light in the ceiling, a mirror and a glass sphere; with
/// `rough_gold`, the mirror is rough gold ([`gold`]), so that the tracer exercises the
/// library's rough conductor.
pub fn cornell(size: (u32, u32), rough_gold: bool) -> Scene {
    let (white, red, green) = (
        [0.725, 0.71, 0.68],
        [0.63, 0.065, 0.05],
        [0.14, 0.45, 0.091],
    );
    let mut objects = vec![
        wall([-1.0, 0.0, -1.0], [2.0, 0.0, 0.0], [0.0, 0.0, 2.0], white), // floor
        wall([-1.0, 2.0, -1.0], [2.0, 0.0, 0.0], [0.0, 0.0, 2.0], white), // ceiling
        wall([-1.0, 0.0, -1.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0], white), // back
        wall([-1.0, 0.0, -1.0], [0.0, 0.0, 2.0], [0.0, 2.0, 0.0], red),   // left
        wall([1.0, 0.0, -1.0], [0.0, 0.0, 2.0], [0.0, 2.0, 0.0], green),  // right
        light(
            quad([-0.25, 1.98, -0.25], [0.5, 0.0, 0.0], [0.0, 0.0, 0.5]),
            17.0,
        ),
        ball([0.45, 0.4, 0.35], 0.4, Dielectric::new(1.5)),
    ];
    let (c, r) = ([-0.45, 0.4, -0.35], 0.4);
    objects.push(if rough_gold {
        ball(c, r, gold())
    } else {
        ball(c, r, Mirror::new(Vec3::splat(0.95)))
    });
    let view = ([0.0, 1.0, 3.9], [0.0, 1.0, 0.0], 40.0);
    Scene::new(objects, None, camera(view, size), size)
}

/// Veach's MIS scene: four plates of grey metal (complex index 0.25 + 2.35i) of GGX
/// roughness 0.005 … 0.1 and four spherical lights of equal power (radius × √L
/// constant), camera and geometry as in Nori.
pub fn veach(size: (u32, u32)) -> Scene {
    let plates = [
        ((-2.70651, 0.25609), (-2.08375, -0.526323), 0.005),
        ((-3.28825, 1.36972), (-2.83856, 0.476536), 0.02),
        ((-3.73096, 2.70046), (-3.43378, 1.74564), 0.05),
        ((-3.99615, 4.0667), (-3.82069, 3.08221), 0.1),
    ];
    let metal = |alpha| RoughConductor::new(alpha, Vec3::splat(0.25), Vec3::splat(2.35));
    let mut objects: Vec<Object> = plates
        .iter()
        .map(|&((y1, z1), (y2, z2), a)| {
            obj(
                quad([-4.0, y1, z1], [8.0, 0.0, 0.0], [0.0, y2 - y1, z2 - z1]),
                metal(a),
            )
        })
        .collect();
    for (x, r, l) in [
        (-3.75, 0.0333, 901.8),
        (-1.25, 0.1, 100.0),
        (1.25, 0.3, 11.11),
        (3.75, 0.9, 1.235),
    ] {
        objects.push(light(sphere([x, 0.0, 0.0], r), l));
    }
    objects.push(wall(
        [-20.0, -4.14615, -20.0],
        [40.0, 0.0, 0.0],
        [0.0, 0.0, 40.0],
        [0.1; 3],
    ));
    objects.push(wall(
        [-20.0, -4.14615, -2.0],
        [40.0, 0.0, 0.0],
        [0.0, 30.0, 0.0],
        [0.1; 3],
    ));
    let view = ([0.0, 6.0, 27.5], [0.0, -1.5, 2.5], 25.0);
    Scene::new(objects, None, camera(view, size), size)
}

/// smallpt's nine spheres, seen as smallpt sees them: from (50, 52, 295.6) along
/// (0, −0.042612, −1), a film `0.5135` high at depth 1, the rays starting 140 units in
/// front of the eye (inside the room; the eye is behind the front wall). Its glass is
/// Schlick's on the air-side cosine and, like its mirror, passes 0.999 of the light, as
/// smallpt's. The light is a sphere of radius 600 whose cap below the ceiling (y = 81.6)
/// is all the room sees: outward normals within `acos(1 − 0.27/600)` of −y.
pub fn smallpt(size: (u32, u32)) -> Scene {
    let d = |c: [f64; 3], r: f64, rho: [f32; 3]| diffuse(sphere(c, r), rho);
    let objects = vec![
        d([1e5 + 1.0, 40.8, 81.6], 1e5, [0.75, 0.25, 0.25]),
        d([-1e5 + 99.0, 40.8, 81.6], 1e5, [0.25, 0.25, 0.75]),
        d([50.0, 40.8, 1e5], 1e5, [0.75, 0.75, 0.75]),
        d([50.0, 40.8, -1e5 + 170.0], 1e5, [0.0, 0.0, 0.0]),
        d([50.0, 1e5, 81.6], 1e5, [0.75, 0.75, 0.75]),
        d([50.0, -1e5 + 81.6, 81.6], 1e5, [0.75, 0.75, 0.75]),
        ball([27.0, 16.5, 47.0], 16.5, Mirror::new(Vec3::splat(0.999))),
        ball(
            [73.0, 16.5, 78.0],
            16.5,
            Scaled::new(Dielectric::schlick(1.5), Vec3::splat(0.999)),
        ),
        smallpt_light(),
    ];
    let eye = Vec3::new(50.0, 52.0, 295.6);
    // The target far along the view: near the eye, f32's 3·10⁻⁵ at 295 would tilt it.
    let target = eye + 1000.0 * Vec3::new(0.0, -0.042612, -1.0);
    let vfov = 2.0 * (0.5f32 * 0.5135).atan().to_degrees();
    let cam = camera((eye.to_array(), target.to_array(), vfov), size);
    let cam = cam.with_near_clip(140.0).expect("a valid clip");
    Scene::new(objects, None, cam, size)
}

/// smallpt's light: a sphere of radius 600 emitting 12, of which the room sees only the
/// cap below its ceiling, sampled as that cap (`SphereLight::with_visible_cap`).
fn smallpt_light() -> Object {
    let shape = sphere([50.0, 681.6 - 0.27, 81.6], 600.0);
    let Shape::Sphere(s) = shape else {
        unreachable!("a sphere")
    };
    let cap = SphereLight::from(s)
        .with_visible_cap(DVec3::NEG_Y, 0.27 / 600.0)
        .expect("a valid cap");
    Object {
        light: Some((Light::Sphere(cap), Vec3::splat(12.0))),
        ..light(shape, 12.0)
    }
}

/// The camera inside a closed sphere whose inside is Lambertian with albedo ρ and emits
/// radiance 1: L = 1 + ρ L, so L = 1/(1 − ρ) in every direction.
pub fn furnace(size: (u32, u32), albedo: f32) -> Scene {
    let shape = sphere([0.0, 0.0, 0.0], 1.0);
    let objects = vec![Object {
        light: Some((Light::from(shape), Vec3::ONE)),
        ..obj(shape, Lambertian::new(Vec3::splat(albedo)))
    }];
    let view = ([0.1, 0.2, 0.05], [0.3, 0.1, -1.0], 70.0);
    Scene::new(objects, None, camera(view, size), size)
}

/// The sky's 256 × 128 lat-long map (z up, as the library's): blue brightening towards
/// the zenith, a brown ground, and a sun of radius 0.1 rad, 37° up, at 60× the sky's
/// zenith: a third of the light on the floor, so that BSDF sampling alone still converges.
fn procedural_sky() -> SkyMap {
    let (w, h) = (256, 128);
    let sun = Vec3::new(0.6, 0.3, 0.5).normalize();
    let pixel = |k: usize| {
        let phi = TAU * ((k % w) as f32 + 0.5) / w as f32;
        let theta = PI * ((k / w) as f32 + 0.5) / h as f32;
        let d = Vec3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            theta.cos(),
        );
        let sky = if d.z > 0.0 {
            Vec3::new(0.3, 0.5, 1.0) * (0.4 + 0.6 * d.z)
        } else {
            Vec3::new(0.2, 0.15, 0.1)
        };
        let in_sun = d.dot(sun) > 0.1f32.cos();
        sky + Vec3::new(60.0, 55.0, 45.0) * in_sun as u8 as f32
    };
    ((0..w * h).map(pixel).collect(), w, h)
}

/// Three spheres — glass, rough gold, white — on a grey floor under the procedural sky,
/// or under the lat-long image `env`; the map's zenith is the scene's +y.
fn sky(size: (u32, u32), env: Option<SkyMap>) -> Result<Scene, String> {
    let (pixels, w, h) = env.unwrap_or_else(procedural_sky);
    let frame = Frame::from_normal_tangent(Vec3::Y, Vec3::X);
    let sky = EnvironmentLight::new(pixels, w, h, frame).map_err(|e| format!("--env: {e}"))?;
    let objects = vec![
        floor(0.0, 20.0, [0.5; 3]),
        ball([-2.2, 1.0, 0.0], 1.0, Dielectric::new(1.5)),
        ball([0.0, 1.0, -0.5], 1.0, gold()),
        ball([2.2, 1.0, 0.0], 1.0, Lambertian::new(Vec3::splat(0.8))),
    ];
    let view = ([0.0, 2.5, 8.0], [0.0, 0.8, 0.0], 40.0);
    Ok(Scene::new(objects, Some(sky), camera(view, size), size))
}

/// The white furnace: a constant sky of radiance 1 over a white diffuse sphere and quad,
/// a perfect mirror and a glass sphere, none of which absorbs: every path ends in the sky
/// with its throughput's expectation 1, so every pixel is 1.
fn sky_furnace(size: (u32, u32)) -> Scene {
    let sky = EnvironmentLight::constant(Vec3::ONE).expect("a valid constant sky");
    let objects = vec![
        floor(-0.8, 1.5, [1.0; 3]),
        ball([-0.6, 0.0, 0.0], 0.5, Lambertian::new(Vec3::ONE)),
        ball([0.5, 0.0, -0.3], 0.5, Dielectric::new(1.5)),
        ball([0.2, 0.8, -0.8], 0.4, Mirror::new(Vec3::ONE)),
    ];
    let view = ([0.0, 0.8, 3.0], [0.0, 0.1, 0.0], 50.0);
    Scene::new(objects, Some(sky), camera(view, size), size)
}

/// The light of a direct-lighting scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DirectLight {
    /// [`DIRECT_QUAD`].
    Quad,
    /// [`DIRECT_SPHERE`].
    Sphere,
}

/// The direct scenes' floor: the square `[−12, 12]²` at y = 0, Lambertian with this albedo.
pub const DIRECT_ALBEDO: f32 = 0.5;
/// A 1 × 0.6 rectangle at height 1 of radiance 10, its normal (e0 × e1) facing *up*, away
/// from the floor: only a two-sided light lights the floor. `(corner, e0, e1, radiance)`.
pub const DIRECT_QUAD: ([f64; 3], [f64; 3], [f64; 3], f32) =
    ([-0.5, 1.0, -0.3], [0.0, 0.0, 0.6], [1.0, 0.0, 0.0], 10.0);
/// A sphere of radius 0.3 whose bottom is at height 1, radiance 20. `(centre, radius, radiance)`.
pub const DIRECT_SPHERE: ([f64; 3], f64, f32) = ([0.0, 1.3, 0.0], 0.3, 20.0);
/// The camera of the direct scenes: below the light (at height 0.95) and looking down
/// steeply, so that even its frustum's top corners point below the horizon — it never
/// sees the light — and every pixel sees the floor within ~2.5 of the light's foot.
/// `(eye, target, vertical fov in degrees)`.
pub const DIRECT_CAMERA: ([f32; 3], [f32; 3], f32) = ([0.0, 0.95, 0.6], [0.0, 0.0, -0.5], 50.0);

/// A diffuse floor under one light, and nothing else: every path is camera → floor →
/// light (the light reflects nothing, the floor cannot see itself), so the image is
/// direct light alone and each pixel's expectation is the floor's `ρ E / π`, averaged
/// over the pixel, with E in closed form (`reference::direct`).
pub fn direct(size: (u32, u32), which: DirectLight) -> Scene {
    let emitter = match which {
        DirectLight::Quad => light(
            quad(DIRECT_QUAD.0, DIRECT_QUAD.1, DIRECT_QUAD.2),
            DIRECT_QUAD.3,
        ),
        DirectLight::Sphere => light(sphere(DIRECT_SPHERE.0, DIRECT_SPHERE.1), DIRECT_SPHERE.2),
    };
    let objects = vec![floor(0.0, 12.0, [DIRECT_ALBEDO; 3]), emitter];
    Scene::new(objects, None, camera(DIRECT_CAMERA, size), size)
}
