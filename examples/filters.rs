//! §1.4 / §1.6 — Pixel filters on the Cornell box: the box, the tent and the truncated
//! Gaussian sampled exactly (`sampling::PixelFilter`), and the Mitchell–Netravali filter
//! through a table with signed weights (`sampling::TabulatedFilter`), each camera
//! sample's film offset drawn from the filter, and its radiance the direct light (one
//! light sample on the library's `Lights`) reflected by the first surface that is not a
//! mirror or glass, with independent samples.
//!
//! A filter sampled exactly gives every camera sample the same weight, so a pixel is the
//! plain mean of its samples' radiance and its variance per sample is the variance of the
//! radiance over the filter's footprint: a wider filter averages over more of the image,
//! so it smooths the image (less aliasing) at a higher variance per sample of each pixel's
//! estimate, and neighbouring pixels share samples' regions (their errors correlate). A
//! tabulated filter's weights vary and change sign, which adds variance of their own.
//!
//! `cargo run --release --example filters [OUT_DIR]` prints, per filter, the mean over
//! pixels of the variance per sample of the pixel's estimate and its ratio to the box's,
//! and writes `filters.png` (the four images, 64 samples per pixel).

mod common;
#[path = "render/scenes.rs"]
mod scenes;

use glam::{Vec2, Vec3};
use pathmath::camera::{Camera, Ray};
use pathmath::estimate::RunningStats;
use pathmath::frame::Frame;
use pathmath::sampling::{PixelFilter, TabulatedFilter, Warp, mitchell_netravali};
use pathmath::sequence::{Independent, Sampler};

/// The separable Mitchell–Netravali filter (B = C = 1/3) on [−2, 2]² (integral 1).
fn mitchell(p: Vec2) -> f32 {
    let k = |x: f32| mitchell_netravali(x, 1.0 / 3.0, 1.0 / 3.0);
    k(p.x) * k(p.y)
}

/// A camera sample's film offset (pixels from the pixel's centre) and weight
/// `f/(pdf · ∫f)` for `u`: 1 for the exactly sampled filters.
type Filter<'a> = (&'a str, Box<dyn Fn(Vec2) -> (Vec2, f32) + 'a>);

/// The radiance along `ray`: the emission it meets, and the direct light reflected by
/// the first surface that is not a delta — one light sample (`Lights::sample`) with its
/// shadow ray — after following the mirror and glass bounces on the way (up to 8).
fn direct<S: Sampler>(
    scene: &scenes::Scene,
    mut ray: Ray,
    sampler: &mut S,
    choices: &mut Independent,
) -> Vec3 {
    let (mut l, mut beta) = (Vec3::ZERO, Vec3::ONE);
    for _ in 0..8 {
        let Some(hit) = scene
            .shapes
            .intersect(ray.origin, ray.direction, f64::INFINITY)
        else {
            return l + beta * scene.lights.emitted(ray.direction, None);
        };
        l += beta * scene.lights.emitted(ray.direction, Some(hit.shape));
        let (at, bsdf) = (hit.surface, &**hit.payload);
        let frame = Frame::from_normal(at.normal);
        let wo = frame.to_local(-ray.direction);
        let (u, u_pick) = (sampler.next_2d(), choices.next_1d());
        if !bsdf.is_delta() {
            let Some(ls) = scene.lights.sample(at.point, u_pick, u) else {
                return l;
            };
            let wi = frame.to_local(ls.wi);
            let f = bsdf.eval(wo, wi) * ls.radiance * (wi.z.abs() / ls.pdf);
            return if ls.unoccluded(&at, &scene.shapes) {
                l + beta * f
            } else {
                l
            };
        }
        let Some(s) = bsdf.sample(wo, u, u_pick) else {
            return l;
        };
        beta *= s.weight;
        ray = at.spawn_ray(frame.to_world(s.wi));
    }
    l
}

/// Renders `scene` with `filter`: the image, and per pixel the statistics of its samples'
/// weighted radiance (the mean of the three channels).
fn render(
    scene: &scenes::Scene,
    filter: &dyn Fn(Vec2) -> (Vec2, f32),
    spp: u32,
) -> (Vec<Vec3>, Vec<RunningStats>) {
    let (w, h) = (scene.width, scene.height);
    let (mut sampler, mut choices) = (Independent::new(3), Independent::new(4));
    let mut image = Vec::new();
    let mut stats = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let (mut sum, mut st) = (Vec3::ZERO, RunningStats::new());
            for i in 0..spp {
                sampler.start(y * w + x, i);
                choices.start(y * w + x, i);
                let (offset, weight) = filter(sampler.next_2d());
                let lens = sampler.next_2d();
                let film = Camera::film((x, y), Vec2::splat(0.5) + offset, w, h);
                let ray = scene.camera.ray(film, lens);
                let l = direct(scene, ray, &mut sampler, &mut choices) * weight;
                let l = if l.is_finite() { l } else { Vec3::ZERO };
                sum += l;
                st.push(((l.x + l.y + l.z) / 3.0) as f64);
            }
            image.push(sum / spp as f32);
            stats.push(st);
        }
    }
    (image, stats)
}

fn main() -> common::Result {
    let dir = common::out_dir()?;
    let size = (128, 128);
    let scene = scenes::build("cornell", Some(size), None)?;
    let spp = 64;
    let tent = PixelFilter::tent(Vec2::splat(1.0))?;
    let gauss = PixelFilter::gaussian(0.5, Vec2::splat(1.5))?;
    let table = TabulatedFilter::new(mitchell, Vec2::splat(2.0), (64, 64))?;
    let filters: Vec<Filter> = vec![
        (
            "box, 1 pixel",
            Box::new(|u: Vec2| (u - Vec2::splat(0.5), 1.0)),
        ),
        ("tent, radius 1", Box::new(move |u| (tent.sample(u), 1.0))),
        (
            "Gaussian σ = 0.5, radius 1.5",
            Box::new(move |u| (gauss.sample(u), 1.0)),
        ),
        (
            "Mitchell (tabulated, signed)",
            Box::new(|u| {
                let s = table.sample(u);
                (s.offset, s.weight) // ∫f = 1: the weight is f/pdf
            }),
        ),
    ];
    println!(
        "Cornell box {}×{}, direct light, independent samples, {spp} per pixel:",
        size.0, size.1
    );
    let mut images = Vec::new();
    let mut box_var = 0.0;
    for (k, (name, f)) in filters.iter().enumerate() {
        let (image, stats) = render(&scene, f.as_ref(), spp);
        let var = stats.iter().map(|s| s.variance()).sum::<f64>() / stats.len() as f64;
        let mean = image
            .iter()
            .map(|c| ((c.x + c.y + c.z) / 3.0) as f64)
            .sum::<f64>()
            / image.len() as f64;
        if k == 0 {
            box_var = var;
        }
        println!(
            "  {name:<30} image mean {mean:.4}; variance per sample of a pixel {var:.4e} ({:.2}× the box's)",
            var / box_var
        );
        images.push(image);
    }
    // The four images side by side, 4 pixels of black between them.
    let (w, h, gap) = (size.0 as usize, size.1 as usize, 4usize);
    let width = 4 * w + 3 * gap;
    let mut strip = vec![Vec3::ZERO; width * h];
    for (k, image) in images.iter().enumerate() {
        for y in 0..h {
            strip[y * width + k * (w + gap)..][..w].copy_from_slice(&image[y * w..][..w]);
        }
    }
    let out = dir.join("filters.png");
    common::image_io::write_image(&out, &strip, width as u32, h as u32)?;
    println!(
        "wrote {} (left to right: {})",
        out.display(),
        filters.iter().map(|f| f.0).collect::<Vec<_>>().join("; ")
    );
    Ok(())
}
