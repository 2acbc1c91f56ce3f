//! Rendering an image: pixels in 16 × 16 tiles on a thread pool, each pixel's samples from
//! its own stream of the sampler (so the image does not depend on the thread count), and
//! a box filter over each pixel.

use clap::ValueEnum;
use glam::{Vec2, Vec3};
use indicatif::ProgressBar;
use pathmath::camera::Camera;
use pathmath::estimate::RunningStats;
use pathmath::sequence::{Halton, Independent, Sampler, Sobol, Stratified};
use rayon::prelude::*;

use crate::integrator::{Strategy, radiance};
use crate::scene::Scene;

/// Where the samples come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SamplerName {
    Independent,
    Stratified,
    Halton,
    Sobol,
}

/// What to render with: the options that shape the estimate.
#[derive(Clone, Copy, Debug, clap::Args)]
pub struct Settings {
    /// Samples per pixel.
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..))]
    pub spp: u32,
    /// Where the samples come from.
    #[arg(long, value_enum, default_value_t = SamplerName::Sobol)]
    pub sampler: SamplerName,
    /// How light is found: BSDF sampling only, light sampling only, or both with MIS.
    #[arg(long, value_enum, default_value_t = Strategy::Mis)]
    pub strategy: Strategy,
    /// The sampler's randomisation.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The most bounces of a path: 0 shows only the emission camera rays see, 1 is direct
    /// light. At most 4096: a path's own generator has 2¹⁶ numbers.
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(0..=4096))]
    pub max_depth: u32,
    /// Disable Russian roulette (`roulette` is then false, and paths end only at
    /// --max-depth or on a miss).
    #[arg(long = "no-roulette", action = clap::ArgAction::SetFalse)]
    pub roulette: bool,
}

/// What a render produced besides the image.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    /// Per-pixel statistics of the mean of the three channels, rows top to bottom like
    /// the image (tests look at each pixel's and each region's error).
    pub pixels: Vec<RunningStats>,
    /// Path contributions that were NaN or infinite: counted, dropped from the image.
    pub non_finite: u64,
}

impl Summary {
    /// The image's mean (over pixels and channels) and its standard error.
    pub fn mean(&self) -> (f64, f64) {
        let n = self.pixels.len() as f64;
        let var = self
            .pixels
            .iter()
            .map(|p| p.standard_error().powi(2))
            .sum::<f64>();
        (
            self.pixels.iter().map(|p| p.mean()).sum::<f64>() / n,
            var.sqrt() / n,
        )
    }
}

pub const TILE: u32 = 16;

/// The seed of the paths' own generators is the render's seed XOR this ("choices!").
pub const CHOICES_SEED: u64 = 0x6368_6f69_6365_7321;

/// Renders the image (rows top to bottom) in tiles on `threads` threads.
pub fn render(
    scene: &Scene,
    s: &Settings,
    threads: usize,
    progress: &ProgressBar,
) -> (Vec<Vec3>, Summary) {
    let tile = |t| match s.sampler {
        SamplerName::Independent => render_tile(scene, s, Independent::new(s.seed), t),
        SamplerName::Stratified => render_tile(scene, s, Stratified::for_samples(s.spp, s.seed), t),
        SamplerName::Halton => render_tile(scene, s, Halton::new(s.seed), t),
        SamplerName::Sobol => render_tile(scene, s, Sobol::new(s.seed), t),
    };
    in_tiles((scene.width, scene.height), s, threads, progress, tile)
}

/// The image of `w × h` pixels whose tiles `tile` renders (each pixel's index, colour,
/// statistics and non-finite paths dropped), on `threads` threads.
pub fn in_tiles(
    (w, h): (u32, u32),
    s: &Settings,
    threads: usize,
    progress: &ProgressBar,
    tile: impl Fn((u32, u32)) -> Vec<(u32, Vec3, RunningStats, u64)> + Sync,
) -> (Vec<Vec3>, Summary) {
    let tiles: Vec<(u32, u32)> = (0..h.div_ceil(TILE))
        .flat_map(|ty| (0..w.div_ceil(TILE)).map(move |tx| (tx, ty)))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool of the requested size");
    let done: Vec<Vec<(u32, Vec3, RunningStats, u64)>> = pool.install(|| {
        tiles
            .par_iter()
            .map(|&t| {
                let pixels = tile(t);
                progress.inc(pixels.len() as u64 * s.spp as u64);
                pixels
            })
            .collect()
    });
    let mut image = vec![Vec3::ZERO; (w * h) as usize];
    let mut summary = Summary {
        pixels: vec![RunningStats::new(); (w * h) as usize],
        non_finite: 0,
    };
    for (k, c, stats, bad) in done.into_iter().flatten() {
        (image[k as usize], summary.pixels[k as usize]) = (c, stats);
        summary.non_finite += bad;
    }
    (image, summary)
}

/// The pixels of tile `(tx, ty)`: index, colour, statistics and non-finite paths dropped.
/// Generic over the sampler, so that its calls inline into the integrator.
fn render_tile<S: Sampler>(
    scene: &Scene,
    s: &Settings,
    mut sampler: S,
    (tx, ty): (u32, u32),
) -> Vec<(u32, Vec3, RunningStats, u64)> {
    let (w, h) = (scene.width, scene.height);
    let mut choices = Independent::new(s.seed ^ CHOICES_SEED);
    let mut out = Vec::new();
    for y in ty * TILE..((ty + 1) * TILE).min(h) {
        for x in tx * TILE..((tx + 1) * TILE).min(w) {
            let stream = y * w + x;
            let (mut sum, mut stats, mut bad) = (Vec3::ZERO, RunningStats::new(), 0);
            for i in 0..s.spp {
                // The camera takes the first four dimensions: film offset and lens.
                sampler.start(stream, i);
                choices.start(stream, i);
                let (offset, lens): (Vec2, Vec2) = (sampler.next_2d(), sampler.next_2d());
                let ray = scene.camera.ray(Camera::film((x, y), offset, w, h), lens);
                let mut l = radiance(scene, ray, &mut sampler, &mut choices, s);
                if !l.is_finite() {
                    (l, bad) = (Vec3::ZERO, bad + 1);
                }
                stats.push(((l.x + l.y + l.z) / 3.0) as f64);
                sum += l;
            }
            out.push((stream, sum / s.spp as f32, stats, bad));
        }
    }
    out
}
