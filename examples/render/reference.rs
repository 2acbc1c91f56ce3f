//! Images known without rendering them: the closed-form expectations that the renderers'
//! tests compare renders with (included by their tests beside `scenes.rs`). A reference must not come from the estimator under
//! test, and these come from no estimator at all: the furnace's `1/(1 − ρ)`, the white
//! furnace's 1, and the direct scenes' `ρ E / π` with E from Lambert's polygon formula or
//! the sphere's irradiance (`pathmath::radiometry`), averaged over each pixel by quadrature.
#![allow(dead_code)] // each renderer uses a different subset

use glam::{DVec3, Vec2, Vec3};
use pathmath::camera::Camera;
use pathmath::radiometry::{irradiance_polygon, irradiance_sphere};

use crate::scenes::{DIRECT_ALBEDO, DIRECT_QUAD, DIRECT_SPHERE, DirectLight, Scene};

/// The expected value of every pixel of the scene called `name` (rows top to bottom, the
/// mean of the three channels), when it has a closed form.
pub fn expected(name: &str, scene: &Scene, albedo: f64) -> Option<Vec<f64>> {
    let (w, h) = (scene.width, scene.height);
    match name {
        "furnace" => Some(vec![furnace(albedo); (w * h) as usize]),
        "sky-furnace" => Some(vec![1.0; (w * h) as usize]),
        "direct-quad" => Some(direct(DirectLight::Quad, &scene.camera, w, h)),
        "direct-sphere" => Some(direct(DirectLight::Sphere, &scene.camera, w, h)),
        _ => None,
    }
}

/// The furnace's radiance in every direction: `L = 1 + ρ L`.
pub fn furnace(albedo: f64) -> f64 {
    1.0 / (1.0 - albedo)
}

/// Film positions per pixel axis of the quadrature: the midpoint rule on a 16 × 16 grid.
/// Across a pixel the floor's radiance changes smoothly (by ≲ 1 % at 32 × 32 pixels), so
/// the rule's error, ~(1/16)²/24 of the second difference across the pixel, is ≲ 10⁻⁶
/// of the value: far below what any test can resolve.
const QUADRATURE: u32 = 16;

/// The expected value of every pixel (rows top to bottom) of the direct scene with
/// `light`, seen by `camera` at `w × h`: the mean over the pixel (the box filter the film
/// uses) of the floor's reflected radiance `ρ E(x) / π` where the pixel's rays meet the
/// floor (0 where they miss it). The floor's point is found in closed form (the plane
/// y = 0), not by the renderer's geometry.
pub fn direct(light: DirectLight, camera: &Camera, w: u32, h: u32) -> Vec<f64> {
    let mut out = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let mut sum = 0.0;
            for i in 0..QUADRATURE {
                for j in 0..QUADRATURE {
                    let offset = Vec2::new(
                        (i as f32 + 0.5) / QUADRATURE as f32,
                        (j as f32 + 0.5) / QUADRATURE as f32,
                    );
                    let ray = camera.ray(Camera::film((x, y), offset, w, h), Vec2::splat(0.5));
                    sum += floor_radiance(light, ray.origin.as_dvec3(), ray.direction.as_dvec3());
                }
            }
            out.push(sum / (QUADRATURE * QUADRATURE) as f64);
        }
    }
    out
}

/// The radiance reflected by the floor towards the ray `(o, d)`, where it meets y = 0.
fn floor_radiance(light: DirectLight, o: DVec3, d: DVec3) -> f64 {
    if d.y >= 0.0 {
        return 0.0;
    }
    let p = o - d * (o.y / d.y);
    if p.x.abs() > 12.0 || p.z.abs() > 12.0 {
        return 0.0;
    }
    let p = p.as_vec3();
    let e = match light {
        DirectLight::Quad => {
            let (c, e0, e1, l) = DIRECT_QUAD;
            let (c, e0, e1) = (
                DVec3::from_array(c),
                DVec3::from_array(e0),
                DVec3::from_array(e1),
            );
            let verts = [c, c + e0, c + e0 + e1, c + e1].map(DVec3::as_vec3);
            irradiance_polygon(l, p, Vec3::Y, &verts)
        }
        DirectLight::Sphere => {
            let (c, r, l) = DIRECT_SPHERE;
            let to = DVec3::from_array(c) - p.as_dvec3();
            let dist = to.length();
            irradiance_sphere(l, r as f32, dist as f32, (to.y / dist) as f32)
        }
    };
    DIRECT_ALBEDO as f64 * e as f64 / std::f64::consts::PI
}
