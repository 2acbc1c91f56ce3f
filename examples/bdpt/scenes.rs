//! The scenes: `cornell` (default), `veach` (Veach's MIS plates, as in Nori's
//! `veach_mi`), `smallpt` (the nine spheres of Kevin Beason's smallpt), and three whose
//! every pixel has a closed form (`reference.rs`): `furnace` (1/(1 − ρ) everywhere), and
//! `direct-quad` and `direct-sphere`, a diffuse floor under one light and nothing else.

use glam::{DVec3, Vec2, Vec3};
use pathmath::bsdf::{Dielectric, Mirror, RoughConductor};
use pathmath::camera::{Camera, Ray};

use crate::geometry::Shape;
use crate::material::Material;
use crate::render::Film;
use crate::scene::{Object, Scene};

fn obj(shape: Shape, material: Material, emission: Vec3) -> Object {
    Object { shape, material, emission }
}

fn diffuse(shape: Shape, rho: [f32; 3]) -> Object {
    obj(shape, Material::diffuse(Vec3::from_array(rho)), Vec3::ZERO)
}

/// Image size: `(w, h)` or the scene's default.
pub fn build(name: &str, size: Option<(u32, u32)>, albedo: f32) -> Result<Scene, String> {
    match name {
        "cornell" => Ok(cornell(size.unwrap_or((512, 512)))),
        "cornell-gold" => Ok(cornell_gold(size.unwrap_or((512, 512)))),
        "veach" => Ok(veach(size.unwrap_or((768, 512)))),
        "smallpt" => Ok(smallpt(size.unwrap_or((1024, 768)))),
        "smallpt-view" => Ok(smallpt_view(size.unwrap_or((1024, 768)))),
        "direct-quad" => Ok(direct(size.unwrap_or((256, 256)), DirectLight::Quad)),
        "direct-sphere" => Ok(direct(size.unwrap_or((256, 256)), DirectLight::Sphere)),
        "furnace" => {
            if !(0.0..1.0).contains(&albedo) {
                return Err(format!("--albedo must be in [0, 1) for the furnace, got {albedo}"));
            }
            Ok(furnace(size.unwrap_or((64, 64)), albedo))
        }
        other => Err(format!("unknown scene {other:?} (cornell, cornell-gold, veach, smallpt, furnace, direct-quad, direct-sphere)")),
    }
}

fn camera(eye: Vec3, target: Vec3, vfov: f32, (w, h): (u32, u32)) -> Camera {
    Camera::pinhole(eye, target, Vec3::Y, vfov, w as f32 / h as f32).expect("scene cameras are valid")
}

/// A box 2 × 2 × 2 with a square light in the ceiling, a mirror and a glass sphere.
pub fn cornell(size: (u32, u32)) -> Scene {
    let white = [0.725, 0.71, 0.68];
    let objects = vec![
        diffuse(Shape::quad([-1.0, 0.0, -1.0], [2.0, 0.0, 0.0], [0.0, 0.0, 2.0]), white), // floor
        diffuse(Shape::quad([-1.0, 2.0, -1.0], [2.0, 0.0, 0.0], [0.0, 0.0, 2.0]), white), // ceiling
        diffuse(Shape::quad([-1.0, 0.0, -1.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]), white), // back
        diffuse(Shape::quad([-1.0, 0.0, -1.0], [0.0, 0.0, 2.0], [0.0, 2.0, 0.0]), [0.63, 0.065, 0.05]), // left
        diffuse(Shape::quad([1.0, 0.0, -1.0], [0.0, 0.0, 2.0], [0.0, 2.0, 0.0]), [0.14, 0.45, 0.091]), // right
        obj(Shape::quad([-0.25, 1.98, -0.25], [0.5, 0.0, 0.0], [0.0, 0.0, 0.5]), Material::diffuse(Vec3::ZERO), Vec3::splat(17.0)),
        obj(Shape::sphere([-0.45, 0.4, -0.35], 0.4), Material::Mirror(Mirror::new(Vec3::splat(0.95))), Vec3::ZERO),
        obj(Shape::sphere([0.45, 0.4, 0.35], 0.4), Material::Glass { bsdf: Dielectric::new(1.5), tint: Vec3::ONE }, Vec3::ZERO),
    ];
    focused(Scene::new(objects, camera(Vec3::new(0.0, 1.0, 3.9), Vec3::new(0.0, 1.0, 0.0), 40.0, size), size.0, size.1))
}

/// The Cornell box with the mirror sphere made of rough gold (GGX α = 0.2; gold's complex
/// index at about 650, 550 and 450 nm): the scene on which the tracer exercises the
/// library's rough conductor, light sampling and MIS included, against a reference by
/// BSDF sampling (`references/cornell-gold-32x32-bsdf.txt`).
pub fn cornell_gold(size: (u32, u32)) -> Scene {
    let mut scene = cornell(size);
    let gold = RoughConductor::new(0.2, Vec3::new(0.166, 0.433, 1.400), Vec3::new(3.15, 2.36, 1.87));
    for o in &mut scene.objects {
        if matches!(o.material, Material::Mirror(_)) {
            o.material = Material::Glossy(gold);
        }
    }
    scene
}

/// The scene with its sphere lights' foci learned from its own camera's rays.
fn focused(mut scene: Scene) -> Scene {
    let camera = scene.camera.clone();
    scene.focus_lights(|s| camera.ray(s, Vec2::splat(0.5)));
    scene
}

/// The grey metal of Veach's plates: complex index `0.25 + 2.35 i`, which reflects 86 %
/// at normal incidence (the plates were a constant 0.85 before they took the library's
/// conductor Fresnel).
const GREY_METAL: (f32, f32) = (0.25, 2.35);

/// Veach's MIS scene: four glossy plates of roughness 0.005 … 0.1 and four spherical
/// lights of equal power (radius × √L constant), camera and geometry as in Nori.
pub fn veach(size: (u32, u32)) -> Scene {
    let plates = [
        ((-2.70651, 0.25609), (-2.08375, -0.526323), 0.005),
        ((-3.28825, 1.36972), (-2.83856, 0.476536), 0.02),
        ((-3.73096, 2.70046), (-3.43378, 1.74564), 0.05),
        ((-3.99615, 4.0667), (-3.82069, 3.08221), 0.1),
    ];
    let mut objects: Vec<Object> = plates
        .iter()
        .map(|&((y1, z1), (y2, z2), alpha)| {
            obj(Shape::quad([-4.0, y1, z1], [8.0, 0.0, 0.0], [0.0, y2 - y1, z2 - z1]), Material::Glossy(RoughConductor::new(alpha, Vec3::splat(GREY_METAL.0), Vec3::splat(GREY_METAL.1))), Vec3::ZERO)
        })
        .collect();
    for (x, r, l) in [(-3.75, 0.0333, 901.8), (-1.25, 0.1, 100.0), (1.25, 0.3, 11.11), (3.75, 0.9, 1.235)] {
        objects.push(obj(Shape::sphere([x, 0.0, 0.0], r), Material::diffuse(Vec3::ZERO), Vec3::splat(l)));
    }
    objects.push(diffuse(Shape::quad([-20.0, -4.14615, -20.0], [40.0, 0.0, 0.0], [0.0, 0.0, 40.0]), [0.1, 0.1, 0.1]));
    objects.push(diffuse(Shape::quad([-20.0, -4.14615, -2.0], [40.0, 0.0, 0.0], [0.0, 30.0, 0.0]), [0.1, 0.1, 0.1]));
    focused(Scene::new(objects, camera(Vec3::new(0.0, 6.0, 27.5), Vec3::new(0.0, -1.5, 2.5), 25.0, size), size.0, size.1))
}

/// smallpt's nine spheres (its camera and pixel filter are reproduced in `main.rs`).
pub fn smallpt(size: (u32, u32)) -> Scene {
    let d = |c: [f64; 3], r: f64, rho: [f32; 3]| diffuse(Shape::sphere(c, r), rho);
    let objects = vec![
        d([1e5 + 1.0, 40.8, 81.6], 1e5, [0.75, 0.25, 0.25]),
        d([-1e5 + 99.0, 40.8, 81.6], 1e5, [0.25, 0.25, 0.75]),
        d([50.0, 40.8, 1e5], 1e5, [0.75, 0.75, 0.75]),
        d([50.0, 40.8, -1e5 + 170.0], 1e5, [0.0, 0.0, 0.0]),
        d([50.0, 1e5, 81.6], 1e5, [0.75, 0.75, 0.75]),
        d([50.0, -1e5 + 81.6, 81.6], 1e5, [0.75, 0.75, 0.75]),
        obj(Shape::sphere([27.0, 16.5, 47.0], 16.5), Material::Mirror(Mirror::new(Vec3::splat(0.999))), Vec3::ZERO),
        obj(Shape::sphere([73.0, 16.5, 78.0], 16.5), Material::Glass { bsdf: Dielectric::schlick(1.5), tint: Vec3::splat(0.999) }, Vec3::ZERO),
        obj(Shape::sphere([50.0, 681.6 - 0.27, 81.6], 600.0), Material::diffuse(Vec3::ZERO), Vec3::splat(12.0)),
    ];
    // smallpt's rays come from `smallpt_ray` (they start 140 units in front of the eye,
    // inside the box); this pinhole looks the same way for completeness.
    let eye = Vec3::new(50.0, 52.0, 295.6);
    let dir = Vec3::new(0.0, -0.042612, -1.0).normalize();
    let vfov = 2.0 * 0.5135f32.atan().to_degrees();
    let mut scene = Scene::new(objects, camera(eye, eye + dir, vfov, size), size.0, size.1);
    scene.film = Film::Smallpt;
    let (w, h) = (size.0 as f64, size.1 as f64);
    scene.focus_lights(|s| smallpt_ray(((s.x as f64 * w) as u32, (s.y as f64 * h) as u32), (0.5, 0.5), Vec2::ONE, (w, h)));
    scene
}

/// smallpt's scene through the pinhole the `pathtracer` example sees it with: smallpt's
/// view (its field of view, rays starting 140 units in front of the eye) with a box
/// filter over each pixel, rows top to bottom, no clamp: the scene of the pathtracer's
/// stored smallpt reference, rendered here by smallpt's estimator.
pub fn smallpt_view(size: (u32, u32)) -> Scene {
    let mut scene = smallpt(size);
    let eye = Vec3::new(50.0, 52.0, 295.6);
    let vfov = 2.0 * (0.5f32 * 0.5135).atan().to_degrees();
    scene.camera = // The target far along the view: near the eye, f32's 3·10⁻⁵ at 295 would tilt it.
    camera(eye, eye + 1000.0 * Vec3::new(0.0, -0.042612, -1.0), vfov, size).with_near_clip(140.0).expect("a valid clip");
    scene.film = Film::Camera;
    scene
}

/// smallpt's camera: `d = cx (((sx + ½ + dx)/2 + x)/w − ½) + cy (((sy + ½ + dy)/2 + y)/h − ½) + dir`
/// with tent-distributed `dx, dy` from `r1, r2 ∈ [0, 2)`.
#[allow(clippy::too_many_arguments)]
pub fn smallpt_direction(x: f64, y: f64, sx: f64, sy: f64, r1: f64, r2: f64, w: f64, h: f64) -> DVec3 {
    let (dir, cx, cy) = smallpt_axes(w, h);
    let (dx, dy) = (smallpt_tent(r1), smallpt_tent(r2));
    cx * (((sx + 0.5 + dx) / 2.0 + x) / w - 0.5) + cy * (((sy + 0.5 + dy) / 2.0 + y) / h - 0.5) + dir
}

/// smallpt's eye.
pub const SMALLPT_EYE: DVec3 = DVec3::new(50.0, 52.0, 295.6);
/// The distance from the eye at which smallpt's rays start (see [`smallpt_ray`]).
pub const SMALLPT_NEAR: f64 = 140.0;

/// smallpt's view direction `dir` (unit) and its film axes `cx`, `cy` for a `w × h` image:
/// both perpendicular to `dir`, `|cx| = 0.5135 w/h`, `|cy| = 0.5135`, so a pixel is
/// `0.5135/h` wide at depth 1 in both directions.
pub fn smallpt_axes(w: f64, h: f64) -> (DVec3, DVec3, DVec3) {
    let dir = DVec3::new(0.0, -0.042612, -1.0).normalize();
    let cx = DVec3::new(w * 0.5135 / h, 0.0, 0.0);
    let cy = cx.cross(dir).normalize() * 0.5135;
    (dir, cx, cy)
}

/// smallpt's tent: `r ∈ [0, 2)` to an offset in [−1, 1) of density `1 − |dx|`.
pub fn smallpt_tent(r: f64) -> f64 {
    if r < 1.0 { r.sqrt() - 1.0 } else { 1.0 - (2.0 - r).sqrt() }
}

/// smallpt's primary ray for subpixel `(sx, sy)` of pixel `(x, y)` (y up) of a `w × h`
/// image: tent-filtered offsets from `u`, the origin 140 units along the *normalised*
/// direction from the eye at (50, 52, 295.6).
///
/// smallpt's source reads `radiance(Ray(cam.o + d*140, d.norm()), 0, Xi)`, which looks
/// like 140 units along the unnormalised `d`. But `norm()` normalises `d` in place, and
/// C++ leaves the order in which a call's arguments are evaluated unspecified: g++
/// evaluates `d.norm()` first, so by the time `cam.o + d*140` is computed, `d` is unit
/// length. The program everyone compares with is g++'s, so this is what we reproduce.
/// (The difference shows in the top rows: along the unnormalised direction, those rays
/// start above the ceiling and see the light from outside the room.)
pub fn smallpt_ray((x, y): (u32, u32), (sx, sy): (f64, f64), u: Vec2, (w, h): (f64, f64)) -> Ray {
    let d = smallpt_direction(x as f64, y as f64, sx, sy, 2.0 * u.x as f64, 2.0 * u.y as f64, w, h).normalize();
    Ray { origin: (SMALLPT_EYE + d * SMALLPT_NEAR).as_vec3(), direction: d.as_vec3() }
}

/// The camera inside a closed sphere whose inside is Lambertian with albedo ρ and emits
/// radiance 1: L = 1 + ρ L, so L = 1/(1 − ρ) in every direction.
pub fn furnace(size: (u32, u32), albedo: f32) -> Scene {
    let objects = vec![obj(Shape::sphere([0.0, 0.0, 0.0], 1.0), Material::diffuse(Vec3::splat(albedo)), Vec3::ONE)];
    focused(Scene::new(objects, camera(Vec3::new(0.1, 0.2, 0.05), Vec3::new(0.3, 0.1, -1.0), 70.0, size), size.0, size.1))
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
pub const DIRECT_QUAD: ([f64; 3], [f64; 3], [f64; 3], f32) = ([-0.5, 1.0, -0.3], [0.0, 0.0, 0.6], [1.0, 0.0, 0.0], 10.0);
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
pub fn direct(size: (u32, u32), light: DirectLight) -> Scene {
    let floor = diffuse(Shape::quad([-12.0, 0.0, -12.0], [0.0, 0.0, 24.0], [24.0, 0.0, 0.0]), [DIRECT_ALBEDO; 3]);
    let emitter = match light {
        DirectLight::Quad => {
            let (corner, e0, e1, l) = DIRECT_QUAD;
            obj(Shape::quad(corner, e0, e1), Material::diffuse(Vec3::ZERO), Vec3::splat(l))
        }
        DirectLight::Sphere => {
            let (centre, radius, l) = DIRECT_SPHERE;
            obj(Shape::sphere(centre, radius), Material::diffuse(Vec3::ZERO), Vec3::splat(l))
        }
    };
    let (eye, target, vfov) = DIRECT_CAMERA;
    focused(Scene::new(vec![floor, emitter], camera(Vec3::from_array(eye), Vec3::from_array(target), vfov, size), size.0, size.1))
}
