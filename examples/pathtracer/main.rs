//! §1.5 — a compact path tracer built on pathmath: a pinhole or thin-lens camera (§1.6),
//! spheres and quads with the library's BSDFs, its quad and sphere lights sampled by
//! solid angle and its environment light, next-event estimation with MIS (power
//! heuristic) and Russian roulette, driven by any of the crate's samplers.
//!
//! `cargo run --release --example pathtracer -- --help` lists the options. The output is
//! `<scene>.png` by default; `.png` is tonemapped sRGB, `.pfm` and `.exr` are linear
//! radiance. The image is the same for a given seed whatever the number of threads: each
//! pixel's samples come from its own stream of the sampler.
//!
//! Files, in the order a camera sample meets them: `../render/film.rs` (tiles, the
//! camera ray, the film: shared with the other renderers) and `integrator.rs` (the path,
//! on the library's shapes and lights); the scenes are data in `../render/scenes.rs`.

#[path = "../render/film.rs"]
mod film;
#[path = "../common/image_io.rs"]
mod image_io;
mod integrator;
#[path = "../render/scenes.rs"]
mod scenes;
#[cfg(test)]
mod tests;

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use glam::Vec2;

use film::{Sampling, progress_bar, render};

/// `println!` that does not panic when stdout is gone (`pathtracer | head -1`).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}
use integrator::{Integrator, PathTracer, Strategy};

/// A compact path tracer built on pathmath.
#[derive(Clone, Debug, Parser)]
#[command(version, about)]
struct Args {
    /// The scene: cornell, cornell-gold, veach, smallpt, sky, furnace, sky-furnace,
    /// direct-quad or direct-sphere (the last four have closed forms).
    #[arg(long, default_value = "cornell")]
    scene: String,
    #[command(flatten)]
    sampling: Sampling,
    /// How light is found: BSDF sampling only, light sampling only, or both with MIS.
    #[arg(long, value_enum, default_value_t = Strategy::Mis)]
    strategy: Strategy,
    /// The most bounces of a path: 0 shows only the emission camera rays see, 1 is direct
    /// light. At most 4096: a path's own generator has 2¹⁶ numbers.
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(0..=4096))]
    max_depth: u32,
    /// Disable Russian roulette (paths then end only at --max-depth or on a miss).
    #[arg(long = "no-roulette", action = clap::ArgAction::SetFalse)]
    roulette: bool,
    /// Image width (default: the scene's).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: Option<u32>,
    /// Image height (default: the scene's, or the width).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: Option<u32>,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    /// Output file: .png (tonemapped sRGB), .pfm or .exr (linear). Default `<scene>.png`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// The sky scene's environment: a lat-long image (.hdr, .exr), z up (default: a
    /// procedural sky).
    #[arg(long)]
    env: Option<PathBuf>,
    /// Depth of field: the radius of a thin lens (world units; the Cornell box is 2 wide).
    #[arg(long)]
    aperture: Option<f32>,
    /// The distance of the plane of focus along the view (default: the distance to the
    /// surface at the centre of the image, as an autofocus would find it).
    #[arg(long)]
    focus_distance: Option<f32>,
}

impl Args {
    /// The scene, at the size asked for, with the lens asked for.
    fn scene(&self) -> Result<scenes::Scene, String> {
        let size = self
            .width
            .or(self.height)
            .map(|w| (w, self.height.unwrap_or(w)));
        let env = self.env.as_deref().map(image_io::load_sky).transpose()?;
        let mut scene = scenes::build(&self.scene, size, env)?;
        if self.aperture.is_some() || self.focus_distance.is_some() {
            let focus = match self.focus_distance {
                Some(d) => d,
                None => autofocus(&scene).ok_or(
                    "autofocus: the centre of the image sees no surface; give --focus-distance",
                )?,
            };
            scene.camera = scene
                .camera
                .with_lens(self.aperture.unwrap_or(0.0), focus)
                .map_err(|e| format!("--aperture/--focus-distance: {e}"))?;
        }
        Ok(scene)
    }

    fn integrator(&self) -> Integrator {
        Integrator {
            strategy: self.strategy,
            max_depth: self.max_depth,
            roulette: self.roulette,
        }
    }
}

/// The distance, along the view direction, from the eye to the surface seen through the
/// centre of the film.
fn autofocus(scene: &scenes::Scene) -> Option<f32> {
    let ray = scene.camera.ray(Vec2::splat(0.5), Vec2::splat(0.5));
    let hit = scene
        .shapes
        .intersect(ray.origin, ray.direction, f64::INFINITY)?;
    Some((hit.surface.point - scene.camera.eye()).dot(scene.camera.forward()))
}

fn run(a: &Args) -> Result<(), String> {
    let scene = a.scene()?;
    let (w, h) = (scene.width, scene.height);
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.png", a.scene)));
    image_io::check_output(&out)?;
    let cores = || std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = a.threads.map_or_else(cores, |t| t as usize);
    let progress = progress_bar(w as u64 * h as u64 * a.sampling.spp as u64, false);
    let start = Instant::now();
    let tracer = PathTracer {
        scene: &scene,
        integrator: a.integrator(),
    };
    let film = render(
        &scene.camera,
        (w, h),
        &a.sampling,
        &tracer,
        threads,
        &progress,
    );
    progress.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    image_io::write_image(&out, &film.pixels, w, h)?;
    let rate = (w * h) as f64 * a.sampling.spp as f64 / secs / 1e6;
    let what = format!(
        "{:?} strategy, {:?} sampler",
        a.strategy, a.sampling.sampler
    );
    say!(
        "{} {w}×{h}, {} spp, {what}, {threads} threads: {secs:.2} s, {rate:.3} M samples/s",
        a.scene,
        a.sampling.spp
    );
    if film.non_finite > 0 {
        say!(
            "warning: {} path contributions were NaN or infinite, dropped",
            film.non_finite
        );
    }
    // The image's mean and its standard error from each pixel's paths (honest for the
    // independent sampler, an upper bound for the others): 1/(se² · CPU-seconds)
    // compares the efficiency of unbiased estimators.
    let (mean, se) = film.mean();
    let efficiency = 1.0 / (se * se * secs * threads as f64);
    say!(
        "image mean {mean:.5} ± {se:.1e} (paths' standard error); 1/(se² · CPU-s) = {efficiency:.4e}"
    );
    say!("wrote {}", out.display());
    Ok(())
}

fn main() {
    let args = Args::parse();
    if let Err(e) = run(&args) {
        eprintln!("pathtracer: {e}");
        std::process::exit(1);
    }
}
