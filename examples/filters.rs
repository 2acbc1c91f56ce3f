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
//! and writes `filters.png`: per filter, a crop of the image magnified (the mirror sphere's
//! edge against the red wall and the floor: how sharp each filter keeps it) and the map of
//! each pixel's variance per sample on one logarithmic scale (what the sharpness costs).

mod common;
#[path = "render/scenes.rs"]
mod scenes;

use glam::{Vec2, Vec3};
use pathmath::camera::{Camera, Ray};
use pathmath::estimate::RunningStats;
use pathmath::frame::Frame;
use pathmath::sampling::{PixelFilter, TabulatedFilter, Warp, mitchell_netravali};
use pathmath::sequence::{Independent, Sampler};
use plotters::prelude::*;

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
    let mut variances = Vec::new();
    let mut box_var = 0.0;
    let mut ratios = Vec::new();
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
        ratios.push(var / box_var);
        images.push(image);
        variances.push(stats.iter().map(|s| s.variance()).collect::<Vec<f64>>());
    }
    common::register_font();
    let out = dir.join("filters.png");
    common::write_png(&out, (1000, 620), |root| {
        filter_figure(&root, size, &filters, &images, &variances, &ratios)
    })?;
    println!(
        "wrote {} (left to right: {})",
        out.display(),
        filters.iter().map(|f| f.0).collect::<Vec<_>>().join("; ")
    );
    Ok(())
}

/// The figure: per filter (a column), the crop `CROP` of its image magnified, and its
/// per-pixel variance per sample on one logarithmic colour scale, with a colour bar.
fn filter_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    size: (u32, u32),
    filters: &[Filter],
    images: &[Vec<Vec3>],
    variances: &[Vec<f64>],
    ratios: &[f64],
) -> common::Result
where
    DB::ErrorType: 'static,
{
    // The mirror sphere's left edge against the red wall and the floor, 28 × 28 pixels.
    const CROP: (u32, u32, u32) = (22, 74, 28);
    let font = common::min_font(1000);
    let w = size.0 as usize;
    // One colour scale for all four maps: log₁₀ of the variance, from the 1st to the 99th
    // percentile over all pixels of all filters.
    let mut logs: Vec<f64> = variances
        .iter()
        .flatten()
        .filter(|v| **v > 0.0)
        .map(|v| v.log10())
        .collect();
    logs.sort_by(f64::total_cmp);
    let (lo, hi) = (logs[logs.len() / 100], logs[logs.len() * 99 / 100]);
    let root = root.titled(
        "Top: a crop, magnified. Bottom: log₁₀ of each pixel's variance per sample",
        ("sans-serif", font + 2),
    )?;
    let (grid, bar) = root.split_horizontally(1000 - 5 * font as i32);
    common::colour_bar(
        &bar.margin(font, 0, 0, 0),
        lo,
        hi,
        &|t| common::sequential(t),
        font,
    )?;
    let columns = grid.split_evenly((1, filters.len()));
    let short = [
        "box",
        "tent, r = 1",
        "Gaussian, σ = 0.5",
        "Mitchell (signed)",
    ];
    for (k, column) in columns.iter().enumerate() {
        let column = column.titled(short[k.min(3)], ("sans-serif", font))?;
        let (top, bottom) = column.split_vertically(column.dim_in_pixel().1 / 2);
        // The crop, a rectangle per pixel, y down.
        let (x0, y0, n) = CROP;
        let mut c = ChartBuilder::on(&top.margin(4, 4, 4, 4))
            .build_cartesian_2d(0f32..n as f32, n as f32..0f32)?;
        c.draw_series((0..n * n).map(|i| {
            let (x, y) = (i % n, i / n);
            let p = images[k][(y0 + y) as usize * w + (x0 + x) as usize];
            let b = common::image_io::srgb_byte;
            Rectangle::new(
                [(x as f32, y as f32), (x as f32 + 1.0, y as f32 + 1.0)],
                RGBColor(b(p.x), b(p.y), b(p.z)).filled(),
            )
        }))?;
        // The variance map, the whole image.
        let mut c = ChartBuilder::on(&bottom.margin(4, font, 4, 4))
            .caption(format!("{:.2}× the box's", ratios[k]), ("sans-serif", font))
            .build_cartesian_2d(0f32..size.0 as f32, size.1 as f32..0f32)?;
        c.draw_series((0..size.0 * size.1).map(|i| {
            let (x, y) = (i % size.0, i / size.0);
            let v = variances[k][i as usize];
            let t = if v > 0.0 {
                (v.log10() - lo) / (hi - lo)
            } else {
                0.0
            };
            Rectangle::new(
                [(x as f32, y as f32), (x as f32 + 1.0, y as f32 + 1.0)],
                common::sequential(t).filled(),
            )
        }))?;
    }
    Ok(())
}
