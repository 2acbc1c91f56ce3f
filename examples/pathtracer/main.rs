//! §1.5 — a compact path tracer built on pathmath: a pinhole or thin-lens camera (§1.6),
//! spheres and quads with the library's BSDFs, its quad and sphere lights sampled by
//! solid angle and its environment light, next-event estimation with MIS (power heuristic) and Russian roulette,
//! driven by any of the crate's samplers.
//!
//! `cargo run --release --example pathtracer -- --help` lists the options. The output is
//! `<scene>.png` by default; `.png` is tonemapped sRGB, `.pfm` and `.exr` are linear
//! radiance. The image is the same for a given seed whatever the number of threads: each
//! pixel's samples come from its own stream of the sampler.
//!
//! Files, in the order a camera sample meets them: `render.rs` (tiles, the camera ray,
//! the film), `integrator.rs` (the path), `scene.rs` (intersection, visibility, lights);
//! the scenes are data in `scenes.rs`, and `reference.rs` holds closed forms.

#[path = "../common/mod.rs"]
#[allow(unused_macros)]
mod common;
mod integrator;
mod reference;
mod render;
mod scene;
mod scenes;
#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Parser;
use glam::{Vec2, Vec3};
use indicatif::{ProgressBar, ProgressStyle};

use render::{Settings, render};

/// A compact path tracer built on pathmath.
#[derive(Clone, Debug, Parser)]
#[command(version, about)]
struct Args {
    /// The scene: cornell, cornell-gold, veach, smallpt, sky, furnace, sky-furnace,
    /// direct-quad or direct-sphere (the last four have closed forms).
    #[arg(long, default_value = "cornell")]
    scene: String,
    #[command(flatten)]
    settings: Settings,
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
    /// The furnace's albedo ρ ∈ [0, 1).
    #[arg(long, default_value_t = 0.5)]
    albedo: f32,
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
    fn scene(&self) -> Result<scene::Scene, String> {
        let size = self
            .width
            .or(self.height)
            .map(|w| (w, self.height.unwrap_or(w)));
        let mut scene = scenes::build(&self.scene, size, self.albedo, self.env.as_deref())?;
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
}

/// The distance, along the view direction, from the eye to the surface seen through the
/// centre of the film.
fn autofocus(scene: &scene::Scene) -> Option<f32> {
    let ray = scene.camera.ray(Vec2::splat(0.5), Vec2::splat(0.5));
    let hit = scene.intersect(&ray)?;
    Some((hit.point - scene.camera.eye()).dot(scene.camera.forward()))
}

/// `println!` that does not panic when stdout is gone (`pathtracer | head -1`).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

fn run(a: &Args) -> Result<(), String> {
    let scene = a.scene()?;
    let (w, h) = (scene.width, scene.height);
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.png", a.scene)));
    // Refuse an unusable output before rendering: the extension, and a directory we can
    // write to (probed with a temporary file, removed at once).
    common::encode_image(&out, &[Vec3::ZERO], 1, 1, common::srgb_byte)?;
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let probe = dir.join(format!(".pathtracer-probe-{}", std::process::id()));
    let written = std::fs::write(&probe, b"").and_then(|()| std::fs::remove_file(&probe));
    written.map_err(|e| format!("cannot write to {}: {e}", dir.display()))?;

    let threads = match a.threads {
        Some(t) => t as usize,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let progress = ProgressBar::new(w as u64 * h as u64 * a.settings.spp as u64);
    let style = "{bar:40} {percent:>3}% {human_pos}/{human_len} samples, {per_sec}, ETA {eta}";
    progress.set_style(ProgressStyle::with_template(style).map_err(|e| e.to_string())?);
    let start = Instant::now();
    let (image, summary) = render(&scene, &a.settings, threads, &progress);
    progress.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    let bytes = common::encode_image(&out, &image, w, h, common::srgb_byte)?;
    common::write_atomic(&out, &bytes).map_err(|e| e.to_string())?;
    let rate = (w * h) as f64 * a.settings.spp as f64 / secs / 1e6;
    let what = format!(
        "{:?} strategy, {:?} sampler",
        a.settings.strategy, a.settings.sampler
    );
    say!(
        "{} {w}×{h}, {} spp, {what}, {threads} threads: {secs:.2} s, {rate:.3} M samples/s",
        a.scene,
        a.settings.spp
    );
    if summary.non_finite > 0 {
        say!(
            "warning: {} path contributions were NaN or infinite, dropped",
            summary.non_finite
        );
    }
    // The image's mean and its standard error from each pixel's paths (honest for the
    // independent sampler, an upper bound for the others): 1/(se² · CPU-seconds)
    // compares the efficiency of unbiased estimators.
    let (mean, se) = summary.mean();
    let efficiency = 1.0 / (se * se * secs * threads as f64);
    say!(
        "image mean {mean:.5} ± {se:.1e} (paths' standard error); 1/(se² · CPU-s) = {efficiency:.4e}"
    );
    if let Some(expected) = reference::expected(&a.scene, &scene, a.albedo as f64) {
        let truth = expected.iter().sum::<f64>() / expected.len() as f64;
        let (z, percent) = ((mean - truth) / se, 100.0 * (mean / truth - 1.0));
        say!("closed form: image mean {truth:.5}, rendered {mean:.5} ({z:+.2}σ, {percent:+.3} %)");
    }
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
