//! Rendering a bidirectional image: pixels in 16 × 16 tiles on a thread pool, each
//! pixel's samples from its own stream of the sampler (as the `pathtracer` example's
//! `render.rs`), the eye subpaths' estimates averaged per pixel, and light tracing's
//! splats, summed exactly, added at the end; so the image does not depend on the thread
//! count.

use glam::{Vec2, Vec3};
use indicatif::ProgressBar;
use pathmath::camera::Camera;
use pathmath::estimate::RunningStats;
use pathmath::sequence::{Halton, Independent, Sampler, Sobol, Stratified};

use crate::bdpt::{Bidir, Scratch, radiance};
use crate::render::{CHOICES_SEED, SamplerName, Settings, Summary, TILE, in_tiles};
use crate::scene::Scene;

/// Renders the image (rows top to bottom) in tiles on `threads` threads. `Summary`'s
/// per-pixel statistics are the eye subpaths' alone (light tracing's splats are no
/// pixel's paths).
pub fn render(
    scene: &Scene,
    bidir: &Bidir,
    s: &Settings,
    threads: usize,
    progress: &ProgressBar,
) -> (Vec<Vec3>, Summary) {
    let tile = |t| match s.sampler {
        SamplerName::Independent => render_tile(scene, bidir, s, Independent::new(s.seed), t),
        SamplerName::Stratified => {
            render_tile(scene, bidir, s, Stratified::for_samples(s.spp, s.seed), t)
        }
        SamplerName::Halton => render_tile(scene, bidir, s, Halton::new(s.seed), t),
        SamplerName::Sobol => render_tile(scene, bidir, s, Sobol::new(s.seed), t),
    };
    let (mut image, summary) = in_tiles((scene.width, scene.height), s, threads, progress, tile);
    for (k, c) in image.iter_mut().enumerate() {
        *c += bidir.splats.get(k);
    }
    (image, summary)
}

/// The pixels of tile `(tx, ty)`: index, the eye subpaths' colour, their statistics, and
/// non-finite estimates dropped.
fn render_tile<S: Sampler>(
    scene: &Scene,
    bidir: &Bidir,
    s: &Settings,
    mut sampler: S,
    (tx, ty): (u32, u32),
) -> Vec<(u32, Vec3, RunningStats, u64)> {
    let (w, h) = (scene.width, scene.height);
    let mut choices = Independent::new(s.seed ^ CHOICES_SEED);
    let mut scratch = Scratch::default();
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
                let (depth, roulette) = (s.max_depth, s.roulette);
                let mut l = radiance(
                    scene,
                    bidir,
                    ray,
                    &mut sampler,
                    &mut choices,
                    depth,
                    roulette,
                    &mut scratch,
                    &mut bad,
                );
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
