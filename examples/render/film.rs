//! The film the renderers share (`pathtracer`, `bdpt`, `filters`, the tracer's bench):
//! pixels in 8 × 8 tiles on a thread pool, each pixel's samples from its own stream of
//! the sampler — so the image does not depend on the thread count — a box filter over
//! each pixel, and per pixel the statistics of its samples (the mean of the three
//! channels), from which a render reports its standard error.
//!
//! An [`Estimator`] says what one camera sample is worth; the film positions the sampler
//! at the pixel's sample, draws the camera's four dimensions (film offset and lens) and
//! hands the ray on.
#![allow(dead_code)] // each renderer uses a different subset

use clap::ValueEnum;
use glam::Vec3;
use indicatif::{ProgressBar, ProgressStyle};
use pathmath::camera::{Camera, Ray};
use pathmath::estimate::RunningStats;
use pathmath::sequence::{Halton, Independent, Sampler, Sobol, Stratified};
use rayon::prelude::*;

/// Where the samples come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SamplerName {
    Independent,
    Stratified,
    Halton,
    Sobol,
}

/// How a film is sampled: the options that shape the estimate besides the estimator's.
#[derive(Clone, Copy, Debug, clap::Args)]
pub struct Sampling {
    /// Samples per pixel.
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..))]
    pub spp: u32,
    /// Where the samples come from.
    #[arg(long, value_enum, default_value_t = SamplerName::Sobol)]
    pub sampler: SamplerName,
    /// The sampler's randomisation.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// What one camera sample is worth. `radiance` gets the camera ray, the sampler already
/// past the camera's four dimensions, the path's own generator for discrete choices, and
/// per-tile scratch space.
pub trait Estimator: Sync {
    /// Reused from sample to sample within a tile.
    type Scratch: Default;
    /// The radiance arriving along `ray`.
    fn radiance<S: Sampler>(
        &self,
        ray: Ray,
        sampler: &mut S,
        choices: &mut Independent,
        scratch: &mut Self::Scratch,
    ) -> Vec3;
}

/// A rendered image, rows top to bottom, and what the render learnt besides.
#[derive(Clone, Debug, Default)]
pub struct Film {
    /// The pixels' means.
    pub pixels: Vec<Vec3>,
    /// Per pixel, the statistics of its samples' mean of the three channels.
    pub stats: Vec<RunningStats>,
    /// Samples whose radiance was NaN or infinite: counted, and dropped (as 0).
    pub non_finite: u64,
}

impl Film {
    /// The image's mean (over pixels and channels) and its standard error from each
    /// pixel's samples (honest for independent samples, an upper bound for QMC).
    pub fn mean(&self) -> (f64, f64) {
        let n = self.stats.len() as f64;
        let var: f64 = self.stats.iter().map(|p| p.standard_error().powi(2)).sum();
        let mean: f64 = self.stats.iter().map(|p| p.mean()).sum();
        (mean / n, var.sqrt() / n)
    }
}

/// The paths' own generators are seeded by the render's seed XOR this ("choices!").
const CHOICES_SEED: u64 = 0x6368_6f69_6365_7321;

const TILE: u32 = 8;

/// A progress bar for `samples` camera samples (hidden when `quiet`).
pub fn progress_bar(samples: u64, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(samples);
    let style = "{bar:40} {percent:>3}% {human_pos}/{human_len} samples, {per_sec}, ETA {eta}";
    bar.set_style(ProgressStyle::with_template(style).expect("a valid template"));
    bar
}

/// Renders `camera`'s `width × height` film with `estimator` on `threads` threads.
pub fn render<E: Estimator>(
    camera: &Camera,
    (width, height): (u32, u32),
    s: &Sampling,
    estimator: &E,
    threads: usize,
    progress: &ProgressBar,
) -> Film {
    let tile = |t| match s.sampler {
        SamplerName::Independent => tile(
            camera,
            (width, height),
            s,
            Independent::new(s.seed),
            estimator,
            t,
        ),
        SamplerName::Stratified => {
            let sampler = Stratified::for_samples(s.spp, s.seed);
            tile(camera, (width, height), s, sampler, estimator, t)
        }
        SamplerName::Halton => tile(
            camera,
            (width, height),
            s,
            Halton::new(s.seed),
            estimator,
            t,
        ),
        SamplerName::Sobol => tile(camera, (width, height), s, Sobol::new(s.seed), estimator, t),
    };
    let tiles: Vec<(u32, u32)> = (0..height.div_ceil(TILE))
        .flat_map(|ty| (0..width.div_ceil(TILE)).map(move |tx| (tx, ty)))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool of the requested size");
    let done: Vec<Vec<Pixel>> = pool.install(|| {
        tiles
            .par_iter()
            .map(|&t| {
                let pixels = tile(t);
                progress.inc(pixels.len() as u64 * s.spp as u64);
                pixels
            })
            .collect()
    });
    let n = (width * height) as usize;
    let mut film = Film {
        pixels: vec![Vec3::ZERO; n],
        stats: vec![RunningStats::new(); n],
        non_finite: 0,
    };
    for p in done.into_iter().flatten() {
        (film.pixels[p.index], film.stats[p.index]) = (p.colour, p.stats);
        film.non_finite += p.non_finite;
    }
    film
}

/// One pixel as its tile rendered it.
struct Pixel {
    index: usize,
    colour: Vec3,
    stats: RunningStats,
    non_finite: u64,
}

/// The pixels of tile `(tx, ty)`. Generic over the sampler, so that its calls inline into
/// the estimator.
fn tile<S: Sampler, E: Estimator>(
    camera: &Camera,
    (w, h): (u32, u32),
    s: &Sampling,
    mut sampler: S,
    estimator: &E,
    (tx, ty): (u32, u32),
) -> Vec<Pixel> {
    let mut choices = Independent::new(s.seed ^ CHOICES_SEED);
    let mut scratch = E::Scratch::default();
    let mut out = Vec::new();
    for y in ty * TILE..((ty + 1) * TILE).min(h) {
        for x in tx * TILE..((tx + 1) * TILE).min(w) {
            let stream = y * w + x;
            let mut pixel = Pixel {
                index: stream as usize,
                colour: Vec3::ZERO,
                stats: RunningStats::new(),
                non_finite: 0,
            };
            for i in 0..s.spp {
                // The camera takes the first four dimensions: film offset and lens.
                sampler.start(stream, i);
                choices.start(stream, i);
                let (offset, lens) = (sampler.next_2d(), sampler.next_2d());
                let ray = camera.ray(Camera::film((x, y), offset, w, h), lens);
                let mut l = estimator.radiance(ray, &mut sampler, &mut choices, &mut scratch);
                if !l.is_finite() {
                    (l, pixel.non_finite) = (Vec3::ZERO, pixel.non_finite + 1);
                }
                pixel.stats.push(((l.x + l.y + l.z) / 3.0) as f64);
                pixel.colour += l;
            }
            pixel.colour /= s.spp as f32;
            out.push(pixel);
        }
    }
    out
}
