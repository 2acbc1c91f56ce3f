//! Rendering an image: pixels in 16 × 16 tiles on a thread pool, each pixel's samples from
//! its own stream of the sampler (so the image does not depend on the thread count), and
//! the scene's film turning paths into pixels.

use std::sync::atomic::{AtomicU64, Ordering};

use clap::ValueEnum;
use glam::Vec3;
use indicatif::ProgressBar;
use pathmath::camera::Ray;
use pathmath::estimate::RunningStats;
use pathmath::sequence::{Halton, Independent, Sampler, Sobol, Stratified};
use rayon::prelude::*;

use crate::bdpt::Bidir;
use crate::integrator::{Strategy, camera_ray, radiance, smallpt_radiance};
use crate::scene::Scene;

/// Where the samples come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SamplerName {
    Independent,
    Stratified,
    Halton,
    Sobol,
}

/// How a path finds light.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Estimator {
    /// BSDF sampling only: light is found where a path happens to hit it.
    Bsdf,
    /// Light sampling (next-event estimation) only, except after delta bounces.
    Light,
    /// Both, weighted by multiple importance sampling (power heuristic).
    Mis,
    /// smallpt's own estimator (no light sampling, Schlick, glass split at the first two
    /// bounces, its roulette; independent random numbers after the camera sample): the
    /// baseline of the efficiency comparison.
    Smallpt,
    /// Bidirectional path tracing, MIS (power heuristic) over every strategy of each path
    /// length, light tracing splatted onto the film (`bdpt.rs`). Needs a pinhole and, on
    /// smallpt's film, `--no-clamp`.
    Bdpt,
}

/// How the scene's paths become pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Film {
    /// The scene's camera, a box filter over the pixel, rows top to bottom; PNG in sRGB.
    Camera,
    /// smallpt's image formation: 2 × 2 subpixels with a tent filter, each subpixel's mean
    /// clamped to [0, 1] (unless the settings say not to), y up; PNG with smallpt's
    /// gamma 2.2.
    Smallpt,
}

/// What to render with.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    pub spp: u32,
    pub sampler: SamplerName,
    pub estimator: Estimator,
    pub seed: u64,
    /// The most bounces of a path.
    pub max_depth: u32,
    pub roulette: bool,
    /// smallpt's film: clamp each subpixel's mean to [0, 1], as smallpt does.
    pub clamp: bool,
}

/// What a render produced besides the image.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    /// Statistics of every path's red channel (for the furnace and tests).
    pub paths: RunningStats,
    /// Per-pixel statistics of the red channel, rows top to bottom like the image (tests
    /// look at each pixel's and each region's error).
    pub pixels: Vec<RunningStats>,
    /// Path contributions that were NaN or infinite: counted, dropped from the image.
    pub non_finite: u64,
    /// Rays traced (nearest-hit and shadow).
    pub rays: u64,
}

pub const TILE: u32 = 16;

/// Renders the image (rows top to bottom) in tiles on `threads` threads.
///
/// For [`Estimator::Bdpt`] the per-pixel statistics hold the eye subpaths' part of each
/// sample only (light tracing's splats land in other pixels' sums), so their standard
/// errors are not the image's; the image is complete. Panics if the scene cannot be
/// rendered bidirectionally (a thin lens; smallpt's film with its clamp on; both checked
/// by the program first).
pub fn render(scene: &Scene, s: &Settings, threads: usize, progress: &ProgressBar) -> (Vec<Vec3>, Summary) {
    let (w, h) = (scene.width, scene.height);
    assert!(!(s.estimator == Estimator::Bdpt && scene.film == Film::Smallpt && s.clamp), "bidirectional path tracing on smallpt's film needs the clamp off");
    let bidir = (s.estimator == Estimator::Bdpt).then(|| crate::bdpt::Bidir {
        eye: crate::bdpt::Eye::new(scene).expect("a scene bidirectional path tracing can render"),
        splats: crate::bdpt::Splats::new((w * h) as usize),
        light_paths: w as f64 * h as f64 * s.spp as f64,
        threshold: crate::bdpt::roulette_threshold(scene),
    });
    let bidir = bidir.as_ref();
    let tiles: Vec<(u32, u32)> = (0..h.div_ceil(TILE)).flat_map(|ty| (0..w.div_ceil(TILE)).map(move |tx| (tx, ty))).collect();
    let non_finite = AtomicU64::new(0);
    let rays = AtomicU64::new(0);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool of the requested size");
    let done: Vec<(u32, u32, Vec<Vec3>, Vec<RunningStats>)> = pool.install(|| {
        tiles
            .par_iter()
            .map(|&(tx, ty)| {
                // A tile runs on one thread from start to end: its rays are the
                // difference of that thread's count.
                let rays_before = crate::geometry::rays_traced();
                let (colours, stats, bad) = render_tile_with(scene, s, (tx, ty), bidir);
                non_finite.fetch_add(bad, Ordering::Relaxed);
                rays.fetch_add(crate::geometry::rays_traced() - rays_before, Ordering::Relaxed);
                progress.inc(stats.len() as u64 * s.spp as u64);
                (tx, ty, colours, stats)
            })
            .collect()
    });
    let mut image = vec![Vec3::ZERO; (w * h) as usize];
    let mut summary = Summary { pixels: vec![RunningStats::new(); (w * h) as usize], ..Summary::default() };
    for (tx, ty, colours, stats) in done {
        let (x1, y1) = (((tx + 1) * TILE).min(w), ((ty + 1) * TILE).min(h));
        let mut k = 0;
        for y in ty * TILE..y1 {
            // smallpt's y runs up the image; the camera's down.
            let row = if scene.film == Film::Smallpt { h - 1 - y } else { y };
            for x in tx * TILE..x1 {
                image[(row * w + x) as usize] = colours[k];
                summary.pixels[(row * w + x) as usize] = stats[k];
                k += 1;
            }
        }
    }
    if let Some(b) = bidir {
        for (k, c) in image.iter_mut().enumerate() {
            *c += b.splats.get(k);
        }
    }
    // Merged in a fixed order, so the statistics do not depend on scheduling either.
    summary.paths = summary.pixels.iter().fold(RunningStats::new(), |acc, s| acc.merge(s));
    summary.non_finite = non_finite.into_inner();
    summary.rays = rays.into_inner();
    (image, summary)
}

/// [`render_tile`] with the sampler the settings name.
fn render_tile_with(scene: &Scene, s: &Settings, tile: (u32, u32), bidir: Option<&Bidir>) -> (Vec<Vec3>, Vec<RunningStats>, u64) {
    match s.sampler {
        SamplerName::Independent => render_tile(scene, s, Independent::new(s.seed), tile, bidir),
        SamplerName::Stratified => render_tile(scene, s, Stratified::for_samples(s.spp, s.seed), tile, bidir),
        SamplerName::Halton => render_tile(scene, s, Halton::new(s.seed), tile, bidir),
        SamplerName::Sobol => render_tile(scene, s, Sobol::new(s.seed), tile, bidir),
    }
}

/// What a pixel's paths need besides the scene and settings: bidirectional path tracing's
/// shared state and scratch space, and the paths' own generator.
struct Ctx<'a> {
    bidir: Option<&'a Bidir>,
    scratch: crate::bdpt::Scratch,
    non_finite: u64,
    /// The paths' own generator (discrete choices), started at each path's `(stream,
    /// index)`: one per tile rather than one per path, so that a pixel's next path is
    /// one step of its stream's jump instead of a new stream's hash and a Brown jump
    /// (3.9 % of a Cornell render's time in a profile). The numbers are the same.
    choices: Independent,
}

/// Renders tile `(tx, ty)` with `sampler`: its pixels' colours and statistics (row by row)
/// and the number of non-finite path contributions dropped. Generic over the sampler, so
/// that each sampler's calls inline into the integrator (no virtual call per dimension).
fn render_tile<S: Sampler>(scene: &Scene, s: &Settings, mut sampler: S, (tx, ty): (u32, u32), bidir: Option<&Bidir>) -> (Vec<Vec3>, Vec<RunningStats>, u64) {
    let (x1, y1) = (((tx + 1) * TILE).min(scene.width), ((ty + 1) * TILE).min(scene.height));
    let (mut colours, mut stats) = (Vec::new(), Vec::new());
    let mut ctx = Ctx { bidir, scratch: crate::bdpt::Scratch::default(), non_finite: 0, choices: Independent::new(s.seed ^ CHOICES_SEED) };
    for y in ty * TILE..y1 {
        for x in tx * TILE..x1 {
            let mut st = RunningStats::new();
            let c = match scene.film {
                Film::Camera => camera_pixel(scene, s, &mut sampler, (x, y), &mut st, &mut ctx),
                Film::Smallpt => smallpt_pixel(scene, s, &mut sampler, (x, y), &mut st, &mut ctx),
            };
            colours.push(c);
            stats.push(st);
        }
    }
    (colours, stats, ctx.non_finite)
}

/// The seed of the paths' own generators is the render's seed XOR this ("choices!").
const CHOICES_SEED: u64 = 0x6368_6f69_6365_7321;

/// Radiance of one path, with non-finite results dropped and counted; `filter` is the
/// weight of the pixel's filter where the ray left the film (bidirectional weights need it).
fn path<S: Sampler + ?Sized>(scene: &Scene, s: &Settings, sampler: &mut S, ray: Ray, filter: f32, (stream, index): (u32, u32), ctx: &mut Ctx) -> Vec3 {
    let (non_finite, choices) = (&mut ctx.non_finite, &mut ctx.choices);
    choices.start(stream, index);
    let strategy = match s.estimator {
        Estimator::Bsdf => Strategy::Bsdf,
        Estimator::Light => Strategy::Light,
        Estimator::Mis => Strategy::Mis,
        Estimator::Smallpt => {
            let mut rays = 0;
            let l = smallpt_radiance(scene, ray, choices, 0, s.max_depth, &mut rays);
            crate::geometry::count_rays(rays);
            return finite_or_counted(l, non_finite);
        }
        Estimator::Bdpt => {
            let bidir = ctx.bidir.expect("a bidirectional render has its shared state");
            let l = crate::bdpt::radiance(scene, bidir, ray, filter, sampler, choices, s.max_depth, s.roulette, &mut ctx.scratch, non_finite);
            return finite_or_counted(l, non_finite);
        }
    };
    finite_or_counted(radiance(scene, ray, sampler, choices, strategy, s.roulette, s.max_depth), non_finite)
}

fn finite_or_counted(l: Vec3, non_finite: &mut u64) -> Vec3 {
    if l.is_finite() {
        l
    } else {
        *non_finite += 1;
        Vec3::ZERO
    }
}

/// One pixel through the scene's camera: the mean of `spp` paths (a box filter).
fn camera_pixel<S: Sampler + ?Sized>(scene: &Scene, s: &Settings, sampler: &mut S, (x, y): (u32, u32), stats: &mut RunningStats, ctx: &mut Ctx) -> Vec3 {
    let stream = y * scene.width + x;
    let mut sum = Vec3::ZERO;
    for i in 0..s.spp {
        sampler.start(stream, i);
        let ray = camera_ray(scene, (x, y), sampler);
        let l = path(scene, s, sampler, ray, 1.0, (stream, i), ctx);
        stats.push(((l.x + l.y + l.z) / 3.0) as f64);
        sum += l;
    }
    sum / s.spp as f32
}

/// smallpt's image formation, exactly: pixel `(x, y)` with y up, 2 × 2 subpixels, a tent
/// filter of radius one subpixel, each subpixel's mean clamped to [0, 1] (unless
/// `clamp` is off), rays from `scenes::smallpt_ray`. `spp` is a multiple of 4 (checked
/// by the caller).
fn smallpt_pixel<S: Sampler + ?Sized>(scene: &Scene, s: &Settings, sampler: &mut S, (x, y): (u32, u32), stats: &mut RunningStats, ctx: &mut Ctx) -> Vec3 {
    let (w, h) = (scene.width as f64, scene.height as f64);
    let stream = y * scene.width + x;
    let samps = s.spp / 4;
    let mut c = Vec3::ZERO;
    for sub in 0..4u32 {
        let (sx, sy) = ((sub % 2) as f64, (sub / 2) as f64);
        let mut r = Vec3::ZERO;
        for i in 0..samps {
            let index = sub * samps + i;
            sampler.start(stream, index);
            let u = sampler.next_2d();
            let ray = crate::scenes::smallpt_ray((x, y), (sx, sy), u, (w, h));
            let _lens = sampler.next_2d(); // keep the dimension layout of the camera film
            // The tent's weight (peak 1) where the ray left the subpixel.
            let tent = |u: f32| 1.0 - crate::scenes::smallpt_tent(2.0 * u as f64).abs() as f32;
            let l = path(scene, s, sampler, ray, tent(u.x) * tent(u.y), (stream, index), ctx);
            stats.push(((l.x + l.y + l.z) / 3.0) as f64);
            r += l / samps as f32;
        }
        c += if s.clamp { r.clamp(Vec3::ZERO, Vec3::ONE) } else { r } * 0.25;
    }
    c
}
