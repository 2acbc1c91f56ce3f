//! §1.5 — bidirectional path tracing (`bdpt.rs`, after Veach's thesis, chapter 10), and
//! smallpt's own estimator beside it (`--strategy smallpt`), on the path tracer's
//! previous form: its own shapes, lights and materials around the library's BSDFs. The
//! `pathtracer` example is the compact unidirectional tracer built on the library's
//! lights, ray spawning and camera; this one keeps the bidirectional estimator and its
//! tests (closed forms, and stored references by other estimators, region by region)
//! until it is rebuilt on those pieces too.
//!
//! `cargo run --release --example bdpt -- --help` lists the options (the default
//! strategy is `bdpt`; `--strategy smallpt` renders the stored smallpt references).

#[path = "../common/mod.rs"]
#[allow(unused_macros)]
mod common;
mod bdpt;
mod geometry;
mod image_io;
mod integrator;
mod lights;
mod material;
// The closed forms are the pathtracer's: the same scenes, cameras and films.
#[path = "../pathtracer/reference.rs"]
mod reference;
mod render;
mod scene;
mod scenes;
#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Parser, ValueEnum};
use glam::Vec3;
use indicatif::{ProgressBar, ProgressStyle};

use image_io::{encode, read_pfm};
use render::{Estimator, Film, SamplerName, Settings, render};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum SceneName {
    Cornell,
    /// The Cornell box with a rough gold sphere in place of the mirror.
    CornellGold,
    Veach,
    Smallpt,
    /// smallpt's scene through a pinhole with smallpt's view (the pathtracer example's).
    SmallptView,
    Furnace,
    /// A diffuse floor under a two-sided quad light: direct light only, closed form.
    DirectQuad,
    /// A diffuse floor under a sphere light: direct light only, closed form.
    DirectSphere,
}

/// Bidirectional path tracing (and smallpt's estimator) on pathmath.
#[derive(Clone, Debug, Parser)]
#[command(version, about)]
struct Args {
    /// The scene.
    #[arg(long, value_enum, default_value_t = SceneName::Cornell)]
    scene: SceneName,
    /// Samples per pixel.
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..))]
    spp: u32,
    /// Image width (default: the scene's).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: Option<u32>,
    /// Image height (default: the scene's).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: Option<u32>,
    /// Where the samples come from.
    #[arg(long, value_enum, default_value_t = SamplerName::Sobol)]
    sampler: SamplerName,
    /// How light is found: BSDF sampling only, light sampling only, both with MIS,
    /// smallpt's own estimator, or bidirectional path tracing (a pinhole only; on smallpt's
    /// scene with --no-clamp).
    #[arg(long, value_enum, default_value_t = Estimator::Bdpt)]
    strategy: Estimator,
    /// The most bounces (scattering events) of a path: 0 shows only the emission that
    /// camera rays see, 1 is direct lighting. At most 4096: a path's own generator has 2¹⁶
    /// numbers (`Independent::DRAWS_PER_SAMPLE`), and smallpt's estimator, which splits
    /// at the glass, draws up to 3 per vertex of 4 subpaths. At most 256 for bdpt (its
    /// joints of two subpaths draw about D²/2).
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(0..=4096))]
    max_depth: u32,
    /// The sampler's randomisation.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    /// Output file: .png (tonemapped sRGB), .pfm or .exr (linear). Default `<scene>.png`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// The furnace's albedo ρ ∈ [0, 1).
    #[arg(long, default_value_t = 0.5)]
    albedo: f32,
    /// Disable Russian roulette (paths then end only at --max-depth or on a miss).
    #[arg(long)]
    no_roulette: bool,
    /// smallpt scene: do not clamp each subpixel's mean to [0, 1] (smallpt's image
    /// formation does), so that .pfm and .exr hold the unclamped mean radiance.
    #[arg(long)]
    no_clamp: bool,
    /// Depth of field: the radius of a thin lens (world units; the Cornell box is 2
    /// wide). 0, the default, is the pinhole.
    #[arg(long)]
    aperture: Option<f32>,
    /// The distance of the plane of focus along the view direction (default: the
    /// distance to the surface at the centre of the image, as an autofocus would find it).
    #[arg(long)]
    focus_distance: Option<f32>,
    /// A .pfm image of the same size to compare with (a long render of the same scene):
    /// prints the mean squared error over pixels and channels and the efficiency
    /// 1/(MSE · CPU-seconds).
    #[arg(long)]
    reference: Option<PathBuf>,
}

impl Args {
    fn settings(&self) -> Settings {
        Settings {
            spp: self.spp,
            sampler: self.sampler,
            estimator: self.strategy,
            seed: self.seed,
            max_depth: self.max_depth,
            roulette: !self.no_roulette,
            clamp: !self.no_clamp,
        }
    }

    fn scene_name(&self) -> &'static str {
        match self.scene {
            SceneName::Cornell => "cornell",
            SceneName::CornellGold => "cornell-gold",
            SceneName::Veach => "veach",
            SceneName::Smallpt => "smallpt",
            SceneName::SmallptView => "smallpt-view",
            SceneName::Furnace => "furnace",
            SceneName::DirectQuad => "direct-quad",
            SceneName::DirectSphere => "direct-sphere",
        }
    }
}

/// Gives the scene's camera the thin lens that `--aperture` and `--focus-distance` ask
/// for (nothing when neither is given).
fn apply_lens(scene: &mut scene::Scene, a: &Args) -> Result<(), String> {
    if a.aperture.is_none() && a.focus_distance.is_none() {
        return Ok(());
    }
    if scene.film != Film::Camera {
        return Err("--aperture and --focus-distance need a scene seen through the camera; smallpt's scene forms its image as smallpt does".into());
    }
    let focus = match a.focus_distance {
        Some(d) => d,
        None => autofocus(scene).ok_or("autofocus: the centre of the image sees no surface; give --focus-distance")?,
    };
    // The sphere lights' caps stay those learned through the pinhole: the lights sample
    // them in a defensive mixture with the whole cone, so any lens is unbiased.
    scene.camera = scene.camera.with_lens(a.aperture.unwrap_or(0.0), focus).map_err(|e| format!("--aperture/--focus-distance: {e}"))?;
    Ok(())
}

/// The distance, along the view direction, from the eye to the surface seen through the
/// centre of the film.
fn autofocus(scene: &scene::Scene) -> Option<f32> {
    let ray = scene.camera.ray(glam::Vec2::splat(0.5), glam::Vec2::splat(0.5));
    let hit = scene.intersect(&ray)?;
    Some((hit.point - ray.origin).dot(scene.camera.forward()))
}

/// `println!` that does not panic when stdout is gone (`pathtracer | head -1`): the
/// image is already written by then, and a closed pipe is not worth a crash.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

fn run(a: &Args) -> Result<(), String> {
    if !(0.0..1.0).contains(&a.albedo) {
        return Err(format!("--albedo must be in [0, 1), got {}", a.albedo));
    }
    if a.scene == SceneName::Smallpt && a.spp % 4 != 0 {
        return Err(format!("smallpt's pixels are 2 × 2 subpixels: --spp must be a multiple of 4, got {}", a.spp));
    }
    let size = match (a.width, a.height) {
        (None, None) => None,
        (Some(w), Some(h)) => Some((w, h)),
        (Some(w), None) => Some((w, w)),
        (None, Some(h)) => Some((h, h)),
    };
    let mut scene = scenes::build(a.scene_name(), size, a.albedo)?;
    apply_lens(&mut scene, a)?;
    if a.strategy == Estimator::Bdpt {
        bdpt::Eye::new(&scene)?;
        if a.max_depth > bdpt::MAX_DEPTH {
            return Err(format!("--strategy bdpt supports --max-depth up to {} (a sample's own generator has 2¹⁶ numbers, and the joints of two subpaths of that length take about D²/2 of them)", bdpt::MAX_DEPTH));
        }
        if scene.film == Film::Smallpt && !a.no_clamp {
            return Err("--strategy bdpt on smallpt's scene needs --no-clamp: light tracing adds to pixels after their subpixels' means, which smallpt's clamp would have to see first".into());
        }
    }
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from(format!("{}.png", a.scene_name())));
    // Refuse an unusable output before rendering: the extension, and a directory we can
    // write to (probed with a temporary file, removed at once).
    encode(&out, &[Vec3::ZERO], 1, 1, Film::Camera)?;
    let dir = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let probe = dir.join(format!(".pathtracer-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| format!("cannot write to {}: {e}", dir.display()))?;
    let _ = std::fs::remove_file(&probe);

    if scene.camera.aperture_radius() > 0.0 {
        say!("thin lens: aperture radius {}, focus distance {:.4}", scene.camera.aperture_radius(), scene.camera.focus_distance());
    }
    let reference = a.reference.as_deref().map(|p| read_pfm(p, scene.width, scene.height)).transpose()?;

    let threads = a.threads.map_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()), |t| t as usize);
    let total = scene.width as u64 * scene.height as u64 * a.spp as u64;
    let progress = ProgressBar::new(total);
    progress.set_style(
        ProgressStyle::with_template("{bar:40} {percent:>3}% {human_pos}/{human_len} samples, {per_sec}, ETA {eta}")
            .map_err(|e| e.to_string())?,
    );
    let start = Instant::now();
    let (image, summary) = render(&scene, &a.settings(), threads, &progress);
    progress.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    let bytes = encode(&out, &image, scene.width, scene.height, scene.film)?;
    common::write_atomic(&out, &bytes).map_err(|e| e.to_string())?;
    say!(
        "{} {}×{}, {} spp, {:?} strategy, {:?} sampler, {threads} threads: {secs:.2} s, {:.3} M samples/s ({:.3} M per thread-second)",
        a.scene_name(),
        scene.width,
        scene.height,
        a.spp,
        a.strategy,
        a.sampler,
        total as f64 / secs / 1e6,
        total as f64 / secs / threads as f64 / 1e6
    );
    say!(
        "{:.1} rays per sample (camera, bounce and shadow rays): {:.2} M rays/s ({:.2} M per thread-second)",
        summary.rays as f64 / total as f64,
        summary.rays as f64 / secs / 1e6,
        summary.rays as f64 / secs / threads as f64 / 1e6
    );
    if let Some(reference) = reference {
        // Over pixels and the three channels, in f64.
        let mse = image.iter().zip(&reference).map(|(c, r)| (*c - *r).as_dvec3().length_squared()).sum::<f64>() / (3 * image.len()) as f64;
        let cpu = secs * threads as f64;
        say!("MSE against the reference: {mse:.4e}; efficiency 1/(MSE · {cpu:.2} CPU-seconds) = {:.4e}", 1.0 / (mse * cpu));
    }
    if summary.non_finite > 0 {
        say!("warning: {} path contributions were NaN or infinite and were dropped", summary.non_finite);
    }
    // The image's mean (over pixels and channels, unclamped) and its standard error from
    // each pixel's paths: honest for the independent sampler, an upper bound for the
    // others. Its square is the mean per-pixel variance over the pixel count, so
    // 1/(se² · CPU-seconds) compares the efficiency of unbiased estimators.
    let n = summary.pixels.len() as f64;
    if a.strategy == Estimator::Bdpt {
        // Light tracing's splats are in the image, not in any pixel's path statistics: no
        // standard error from them (render independent seeds and compare their means).
        let mean = image.iter().map(|c| ((c.x + c.y + c.z) / 3.0) as f64).sum::<f64>() / n;
        say!("image mean {mean:.5} (no standard error: light tracing's splats are not per-pixel paths)");
        if let Some(expected) = reference::expected(a.scene_name(), &scene, a.albedo as f64) {
            let truth = expected.iter().sum::<f64>() / n;
            say!("closed form: image mean {truth:.5}, rendered {mean:.5} ({:+.3} %)", 100.0 * (mean / truth - 1.0));
        }
        say!("wrote {}", out.display());
        return Ok(());
    }
    let mean = summary.pixels.iter().map(|p| p.mean()).sum::<f64>() / n;
    let se = summary.pixels.iter().map(|p| p.standard_error().powi(2)).sum::<f64>().sqrt() / n;
    say!("image mean {mean:.5} ± {se:.1e} (paths' standard error); 1/(se² · CPU-s) = {:.4e}", 1.0 / (se * se * secs * threads as f64));
    if let Some(expected) = reference::expected(a.scene_name(), &scene, a.albedo as f64) {
        // The scene's closed form against the image mean. (Pixel by pixel the tests
        // compare it too, with enough paths per pixel for each mean to be near normal.)
        let truth = expected.iter().sum::<f64>() / n;
        say!("closed form: image mean {truth:.5}, rendered {mean:.5} ± {se:.1e} ({:+.2}σ, {:+.3} %)", (mean - truth) / se, 100.0 * (mean / truth - 1.0));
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

