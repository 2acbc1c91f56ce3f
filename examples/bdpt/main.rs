//! §1.5 — bidirectional path tracing (`bdpt.rs`, after Veach's thesis, chapter 10) on the
//! `pathtracer` example's scenes: its shapes, intersection, light sampling and
//! unidirectional estimator, the library's emission sampling (`Light::sample_emission`),
//! ray spawning (`pathmath::spawn`) and pinhole (`Camera::film_of`,
//! `Camera::pdf_direction`). Every scene but the sky ones (its light subpaths start at the
//! scene's lights), through a pinhole.
//!
//! `cargo run --release --example bdpt -- --help` lists the options.

#[path = "../common/mod.rs"]
#[allow(unused_macros, dead_code)]
mod common;
// The pathtracer's pieces: the scenes, their closed forms, and its unidirectional
// estimator (which picks the threshold of the shadow rays' roulette).
#[path = "../pathtracer/integrator.rs"]
mod integrator;
#[path = "../pathtracer/reference.rs"]
mod reference;
#[path = "../pathtracer/render.rs"]
#[allow(dead_code)]
mod render;
#[path = "../pathtracer/scene.rs"]
mod scene;
#[path = "../pathtracer/scenes.rs"]
mod scenes;

mod bdpt;
#[cfg(test)]
mod tests;
mod tiles;

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Parser;
use glam::Vec3;
use indicatif::{ProgressBar, ProgressStyle};

use render::{SamplerName, Settings};

/// Bidirectional path tracing on pathmath.
#[derive(Clone, Debug, Parser)]
#[command(version, about)]
struct Args {
    /// The scene: cornell, cornell-gold, veach, smallpt, furnace, direct-quad or
    /// direct-sphere (the last three have closed forms).
    #[arg(long, default_value = "cornell")]
    scene: String,
    /// Samples per pixel (eye subpaths; as many light subpaths).
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..))]
    spp: u32,
    /// Where the samples come from.
    #[arg(long, value_enum, default_value_t = SamplerName::Sobol)]
    sampler: SamplerName,
    /// The sampler's randomisation.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The most bounces of a path, whichever strategy made it: 0 shows only emission, 1
    /// is direct light. At most 256: the joints of two subpaths draw about D²/2 numbers
    /// from a path's own generator, which has 2¹⁶.
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(0..=bdpt::MAX_DEPTH as i64))]
    max_depth: u32,
    /// Disable Russian roulette (subpaths then end only at --max-depth or on a miss).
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
    /// The furnace's albedo ρ ∈ [0, 1).
    #[arg(long, default_value_t = 0.5)]
    albedo: f32,
}

impl Args {
    fn settings(&self) -> Settings {
        let strategy = integrator::Strategy::Mis; // not used: bdpt weighs every strategy
        let (spp, sampler, seed, max_depth, roulette) = (
            self.spp,
            self.sampler,
            self.seed,
            self.max_depth,
            self.roulette,
        );
        Settings {
            spp,
            sampler,
            strategy,
            seed,
            max_depth,
            roulette,
        }
    }

    fn scene(&self) -> Result<scene::Scene, String> {
        let size = self
            .width
            .or(self.height)
            .map(|w| (w, self.height.unwrap_or(w)));
        scenes::build(&self.scene, size, self.albedo, None)
    }
}

/// `println!` that does not panic when stdout is gone (`bdpt | head -1`).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

fn run(a: &Args) -> Result<(), String> {
    let scene = a.scene()?;
    let bidir = bdpt::Bidir::new(&scene, a.spp)?;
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
    let probe = dir.join(format!(".bdpt-probe-{}", std::process::id()));
    let written = std::fs::write(&probe, b"").and_then(|()| std::fs::remove_file(&probe));
    written.map_err(|e| format!("cannot write to {}: {e}", dir.display()))?;

    let threads = match a.threads {
        Some(t) => t as usize,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let progress = ProgressBar::new(w as u64 * h as u64 * a.spp as u64);
    let style = "{bar:40} {percent:>3}% {human_pos}/{human_len} samples, {per_sec}, ETA {eta}";
    progress.set_style(ProgressStyle::with_template(style).map_err(|e| e.to_string())?);
    let start = Instant::now();
    let (image, summary) = tiles::render(&scene, &bidir, &a.settings(), threads, &progress);
    progress.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    let bytes = common::encode_image(&out, &image, w, h, common::srgb_byte)?;
    common::write_atomic(&out, &bytes).map_err(|e| e.to_string())?;
    let rate = (w * h) as f64 * a.spp as f64 / secs / 1e6;
    say!(
        "{} {w}×{h}, {} spp, {:?} sampler, {threads} threads: {secs:.2} s, {rate:.3} M samples/s",
        a.scene,
        a.spp,
        a.sampler
    );
    if summary.non_finite > 0 {
        say!(
            "warning: {} contributions were NaN or infinite, dropped",
            summary.non_finite
        );
    }
    // Light tracing's splats are in the image, not in any pixel's path statistics: no
    // standard error from them (render independent seeds and compare their means).
    let mean = image
        .iter()
        .map(|c| ((c.x + c.y + c.z) / 3.0) as f64)
        .sum::<f64>()
        / image.len() as f64;
    say!(
        "image mean {mean:.5} (no standard error: light tracing's splats are not per-pixel paths)"
    );
    if let Some(expected) = reference::expected(&a.scene, &scene, a.albedo as f64) {
        let truth = expected.iter().sum::<f64>() / expected.len() as f64;
        say!(
            "closed form: image mean {truth:.5}, rendered {mean:.5} ({:+.3} %)",
            100.0 * (mean / truth - 1.0)
        );
    }
    say!("wrote {}", out.display());
    Ok(())
}

fn main() {
    let args = Args::parse();
    if let Err(e) = run(&args) {
        eprintln!("bdpt: {e}");
        std::process::exit(1);
    }
}
