//! §1.5 — a compact path tracer built only on pathmath: pinhole camera (§1.6), spheres
//! and quads, Lambertian / mirror / glass / GGX materials, spherical and quad lights
//! sampled by solid angle, next-event estimation with MIS (power heuristic) and Russian
//! roulette, driven by any of the crate's samplers.
//!
//! `cargo run --release --example pathtracer -- --help` lists the options. The output is
//! `<scene>.png` by default; `.png` is tonemapped sRGB, `.pfm` and `.exr` are linear
//! radiance. The image is the same for a given seed whatever the number of threads: each
//! pixel's samples come from its own stream of the sampler.

#[path = "../common/mod.rs"]
#[allow(unused_macros)]
mod common;
mod geometry;
mod integrator;
mod material;
mod scene;
mod scenes;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use clap::{Parser, ValueEnum};
use glam::Vec3;
use image::ImageEncoder;
use indicatif::{ProgressBar, ProgressStyle};
use pathmath::camera::Ray;
use pathmath::estimate::RunningStats;
use pathmath::sequence::{Halton, Independent, Sampler, Sobol, Stratified};
use rayon::prelude::*;

use integrator::{Strategy, camera_ray, radiance};
use scene::Scene;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum SceneName {
    Cornell,
    Veach,
    Smallpt,
    Furnace,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum SamplerName {
    Independent,
    Stratified,
    Halton,
    Sobol,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum StrategyName {
    Bsdf,
    Light,
    Mis,
    /// smallpt's own estimator (no light sampling, Schlick, glass split at the first two
    /// bounces, its roulette; independent random numbers after the camera sample): the
    /// baseline of the efficiency comparison.
    Smallpt,
}

/// A compact path tracer built on pathmath.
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
    /// How direct light is found: BSDF sampling only, light sampling only, or both with MIS.
    #[arg(long, value_enum, default_value_t = StrategyName::Mis)]
    strategy: StrategyName,
    /// The most bounces of a path.
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..))]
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
    /// A .pfm image of the same size to compare with (a long render of the same scene):
    /// prints the mean squared error over pixels and channels and the efficiency
    /// 1/(MSE · CPU-seconds).
    #[arg(long)]
    reference: Option<PathBuf>,
}

impl Args {
    fn strategy(&self) -> Strategy {
        match self.strategy {
            StrategyName::Bsdf => Strategy::Bsdf,
            StrategyName::Light => Strategy::Light,
            StrategyName::Mis => Strategy::Mis,
            // Not used: `path` calls smallpt's estimator instead of `radiance`.
            StrategyName::Smallpt => Strategy::Bsdf,
        }
    }

    fn scene_name(&self) -> &'static str {
        match self.scene {
            SceneName::Cornell => "cornell",
            SceneName::Veach => "veach",
            SceneName::Smallpt => "smallpt",
            SceneName::Furnace => "furnace",
        }
    }
}

/// Renders tile `(tx, ty)` with `sampler`: its pixels' colours and statistics (row by row)
/// and the number of non-finite path contributions dropped. Generic over the sampler, so
/// that each sampler's calls inline into the integrator (no virtual call per dimension).
fn render_tile<S: Sampler>(scene: &Scene, a: &Args, mut sampler: S, (tx, ty): (u32, u32)) -> (Vec<Vec3>, Vec<RunningStats>, u64) {
    let (x1, y1) = (((tx + 1) * TILE).min(scene.width), ((ty + 1) * TILE).min(scene.height));
    let (mut colours, mut stats, mut bad) = (Vec::new(), Vec::new(), 0u64);
    for y in ty * TILE..y1 {
        for x in tx * TILE..x1 {
            let mut s = RunningStats::new();
            colours.push(pixel(scene, a, &mut sampler, x, y, &mut s, &mut bad));
            stats.push(s);
        }
    }
    (colours, stats, bad)
}

/// [`render_tile`] with the sampler `a` names.
fn render_tile_with(scene: &Scene, a: &Args, tile: (u32, u32)) -> (Vec<Vec3>, Vec<RunningStats>, u64) {
    match a.sampler {
        SamplerName::Independent => render_tile(scene, a, Independent::new(a.seed), tile),
        SamplerName::Stratified => render_tile(scene, a, Stratified::new((a.spp as f64).sqrt().ceil() as u32, a.seed), tile),
        SamplerName::Halton => render_tile(scene, a, Halton::new(a.seed), tile),
        SamplerName::Sobol => render_tile(scene, a, Sobol::new(a.seed as u32), tile),
    }
}

/// What a render produced besides the image.
#[derive(Clone, Debug, Default)]
struct Summary {
    /// Statistics of every path's luminance-free red channel (for the furnace and tests).
    paths: RunningStats,
    /// Per-pixel statistics of the red channel (tests look at each pixel's error).
    pixels: Vec<RunningStats>,
    /// Path contributions that were NaN or infinite: counted, dropped from the image.
    non_finite: u64,
    /// Rays traced (nearest-hit and shadow).
    rays: u64,
}

/// Radiance of one path, with non-finite results dropped and counted.
fn path<S: Sampler + ?Sized>(scene: &Scene, a: &Args, sampler: &mut S, ray: Ray, (stream, index): (u32, u32), non_finite: &mut u64) -> Vec3 {
    let mut choices = Independent::new(a.seed ^ 0x6368_6f69_6365_7321);
    choices.start(stream, index);
    let l = if a.strategy == StrategyName::Smallpt {
        let mut rays = 0;
        let l = integrator::smallpt_radiance(scene, ray, &mut choices, 0, a.max_depth, &mut rays);
        geometry::count_rays(rays);
        l
    } else {
        radiance(scene, ray, sampler, &mut choices, a.strategy(), !a.no_roulette, a.max_depth)
    };
    if l.is_finite() {
        l
    } else {
        *non_finite += 1;
        Vec3::ZERO
    }
}

/// One pixel's estimate.
fn pixel<S: Sampler + ?Sized>(scene: &Scene, a: &Args, sampler: &mut S, x: u32, y: u32, stats: &mut RunningStats, non_finite: &mut u64) -> Vec3 {
    let stream = y * scene.width + x;
    if a.scene == SceneName::Smallpt {
        return smallpt_pixel(scene, a, sampler, x, y, stats, non_finite);
    }
    let mut sum = Vec3::ZERO;
    for i in 0..a.spp {
        sampler.start(stream, i);
        let ray = camera_ray(scene, (x, y), sampler);
        let l = path(scene, a, sampler, ray, (stream, i), non_finite);
        stats.push(l.x as f64);
        sum += l;
    }
    sum / a.spp as f32
}

/// smallpt's image formation, exactly: pixel `(x, y)` with y up, 2 × 2 subpixels, a tent
/// filter of radius one subpixel, each subpixel's mean clamped to [0, 1] (unless
/// `--no-clamp`), rays starting 140 units along the unnormalised direction. `a.spp` is a
/// multiple of 4 (checked in `run`).
fn smallpt_pixel<S: Sampler + ?Sized>(scene: &Scene, a: &Args, sampler: &mut S, x: u32, y: u32, stats: &mut RunningStats, non_finite: &mut u64) -> Vec3 {
    let (w, h) = (scene.width as f64, scene.height as f64);
    let samps = a.spp / 4;
    let clamp = !a.no_clamp;
    let mut c = Vec3::ZERO;
    for sub in 0..4u32 {
        let (sx, sy) = ((sub % 2) as f64, (sub / 2) as f64);
        let mut r = Vec3::ZERO;
        for s in 0..samps {
            sampler.start(y * scene.width + x, sub * samps + s);
            let ray = scenes::smallpt_ray((x, y), (sx, sy), sampler.next_2d(), (w, h));
            let _lens = sampler.next_2d(); // keep the dimension layout of the other scenes
            let l = path(scene, a, sampler, ray, (y * scene.width + x, sub * samps + s), non_finite);
            stats.push(l.x as f64);
            r += l / samps as f32;
        }
        c += if clamp { r.clamp(Vec3::ZERO, Vec3::ONE) } else { r } * 0.25;
    }
    c
}

/// smallpt's 8-bit conversion: ⌊255 · clamp(x)^(1/2.2) + ½⌋.
fn smallpt_byte(x: f32) -> u8 {
    (255.0 * x.clamp(0.0, 1.0).powf(1.0 / 2.2) + 0.5) as u8
}

/// Linear radiance to an 8-bit sRGB value (the sRGB transfer curve, clamped).
fn srgb_byte(x: f32) -> u8 {
    let x = x.clamp(0.0, 1.0);
    let v = if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 };
    (255.0 * v + 0.5) as u8
}

const TILE: u32 = 16;

/// Renders the image (rows top to bottom) in 16 × 16 tiles on `threads` threads.
fn render(scene: &Scene, a: &Args, threads: usize, progress: &ProgressBar) -> (Vec<Vec3>, Summary) {
    let (w, h) = (scene.width, scene.height);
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
                let rays_before = geometry::rays_traced();
                let (colours, stats, bad) = render_tile_with(scene, a, (tx, ty));
                non_finite.fetch_add(bad, Ordering::Relaxed);
                rays.fetch_add(geometry::rays_traced() - rays_before, Ordering::Relaxed);
                progress.inc(stats.len() as u64 * a.spp as u64);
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
            // smallpt's y runs up the image; everyone else's down.
            let row = if a.scene == SceneName::Smallpt { h - 1 - y } else { y };
            for x in tx * TILE..x1 {
                image[(row * w + x) as usize] = colours[k];
                summary.pixels[(row * w + x) as usize] = stats[k];
                k += 1;
            }
        }
    }
    // Merged in a fixed order, so the statistics do not depend on scheduling either.
    summary.paths = summary.pixels.iter().fold(RunningStats::new(), |acc, s| acc.merge(s));
    summary.non_finite = non_finite.into_inner();
    summary.rays = rays.into_inner();
    (image, summary)
}

/// Encodes the image for `path`'s extension.
fn encode(path: &Path, image: &[Vec3], w: u32, h: u32, smallpt: bool) -> Result<Vec<u8>, String> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let mut out = Vec::new();
    match ext.as_deref() {
        Some("png") => {
            let byte = if smallpt { smallpt_byte } else { srgb_byte };
            let rgb: Vec<u8> = image.iter().flat_map(|c| [byte(c.x), byte(c.y), byte(c.z)]).collect();
            image::codecs::png::PngEncoder::new(&mut out).write_image(&rgb, w, h, image::ExtendedColorType::Rgb8).map_err(|e| e.to_string())?;
        }
        Some("pfm") => {
            // Portable float map: header, then little-endian f32 RGB rows, bottom row first.
            out.extend_from_slice(format!("PF\n{w} {h}\n-1.0\n").as_bytes());
            for y in (0..h).rev() {
                for c in &image[(y * w) as usize..((y + 1) * w) as usize] {
                    for v in c.to_array() {
                        out.extend_from_slice(&v.to_le_bytes());
                    }
                }
            }
        }
        Some("exr") => {
            // Rgb32F data as bytes in native order, as `image` expects.
            let data: Vec<u8> = image.iter().flat_map(|c| c.to_array()).flat_map(f32::to_ne_bytes).collect();
            let mut cursor = std::io::Cursor::new(&mut out);
            image::codecs::openexr::OpenExrEncoder::new(&mut cursor)
                .write_image(&data, w, h, image::ExtendedColorType::Rgb32F)
                .map_err(|e| e.to_string())?;
        }
        _ => return Err(format!("{}: the output must end in .png, .pfm or .exr", path.display())),
    }
    Ok(out)
}

/// Reads a `w × h` portable float map (3 channels, either byte order) as rows top to
/// bottom, like the rendered image.
fn read_pfm(path: &Path, w: u32, h: u32) -> Result<Vec<Vec3>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read the reference {}: {e}", path.display()))?;
    let bad = |why: &str| format!("{}: not a colour PFM of {w}×{h} ({why})", path.display());
    // Three whitespace-separated header lines: "PF", "width height", "scale".
    let mut fields = Vec::new();
    let mut at = 0;
    while fields.len() < 4 {
        let start = at + bytes[at..].iter().position(|b| !b.is_ascii_whitespace()).ok_or_else(|| bad("short header"))?;
        let end = start + bytes[start..].iter().position(|b| b.is_ascii_whitespace()).ok_or_else(|| bad("short header"))?;
        fields.push(std::str::from_utf8(&bytes[start..end]).map_err(|_| bad("header"))?.to_string());
        at = end + 1; // one whitespace byte ends the header
    }
    let (size, scale) = ((fields[1].parse::<u32>(), fields[2].parse::<u32>()), fields[3].parse::<f32>());
    if fields[0] != "PF" || size != (Ok(w), Ok(h)) {
        return Err(bad(&format!("header {} {} {}", fields[0], fields[1], fields[2])));
    }
    let little = scale.map_err(|_| bad("scale"))? < 0.0;
    let data = &bytes[at..];
    if data.len() != 12 * (w * h) as usize {
        return Err(bad(&format!("{} bytes of pixels", data.len())));
    }
    let value = |k: usize| {
        let b = [data[4 * k], data[4 * k + 1], data[4 * k + 2], data[4 * k + 3]];
        if little { f32::from_le_bytes(b) } else { f32::from_be_bytes(b) }
    };
    let mut image = vec![Vec3::ZERO; (w * h) as usize];
    for (k, c) in image.iter_mut().enumerate() {
        // PFM rows run bottom to top.
        let (x, y) = (k % w as usize, k / w as usize);
        let src = (h as usize - 1 - y) * w as usize + x;
        *c = Vec3::new(value(3 * src), value(3 * src + 1), value(3 * src + 2));
    }
    if image.iter().any(|c| !c.is_finite()) {
        return Err(bad("a non-finite pixel"));
    }
    Ok(image)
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
    if a.sampler == SamplerName::Sobol && a.spp > Sobol::MAX_SAMPLES {
        return Err(format!("the Sobol sampler supports at most {} samples per pixel", Sobol::MAX_SAMPLES));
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
    let scene = scenes::build(a.scene_name(), size, a.albedo)?;
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from(format!("{}.png", a.scene_name())));
    // Refuse an unusable output before rendering: the extension, and a directory we can
    // write to (probed with a temporary file, removed at once).
    encode(&out, &[Vec3::ZERO], 1, 1, false)?;
    let dir = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let probe = dir.join(format!(".pathtracer-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| format!("cannot write to {}: {e}", dir.display()))?;
    let _ = std::fs::remove_file(&probe);

    let reference = a.reference.as_deref().map(|p| read_pfm(p, scene.width, scene.height)).transpose()?;

    let threads = a.threads.map_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()), |t| t as usize);
    let total = scene.width as u64 * scene.height as u64 * a.spp as u64;
    let progress = ProgressBar::new(total);
    progress.set_style(
        ProgressStyle::with_template("{bar:40} {percent:>3}% {human_pos}/{human_len} samples, {per_sec}, ETA {eta}")
            .map_err(|e| e.to_string())?,
    );
    let start = Instant::now();
    let (image, summary) = render(&scene, a, threads, &progress);
    progress.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    let bytes = encode(&out, &image, scene.width, scene.height, a.scene == SceneName::Smallpt)?;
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
    if a.scene == SceneName::Furnace {
        let truth = 1.0 / (1.0 - a.albedo as f64);
        let (m, se) = (summary.paths.mean(), summary.paths.standard_error());
        say!("furnace: mean radiance {m:.5} ± {se:.5} ({} paths); expected 1/(1 − ρ) = {truth:.5} ({:+.2}σ)", summary.paths.count(), (m - truth) / se);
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

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// The seed of every test render: `PATHMATH_TEST_SEED` when set, as in the crate's
    /// statistical tests, 11 otherwise.
    fn seed() -> u64 {
        std::env::var("PATHMATH_TEST_SEED").ok().and_then(|s| s.trim().parse().ok()).unwrap_or(11)
    }

    fn args(scene: &str, strategy: &str, sampler: &str, spp: u32, size: u32, roulette: bool) -> Args {
        let mut v = vec!["pathtracer".to_string(), "--scene".into(), scene.into(), "--strategy".into(), strategy.into(), "--sampler".into(), sampler.into()];
        v.extend(["--spp".into(), spp.to_string(), "--width".into(), size.to_string(), "--height".into(), size.to_string(), "--seed".into(), seed().to_string()]);
        if !roulette {
            v.push("--no-roulette".into());
        }
        Args::parse_from(v)
    }

    fn render_quiet(a: &Args, threads: usize) -> (Scene, Vec<Vec3>, Summary) {
        let scene = scenes::build(a.scene_name(), Some((a.width.unwrap(), a.height.unwrap())), a.albedo).unwrap();
        let (image, summary) = render(&scene, a, threads, &ProgressBar::hidden());
        (scene, image, summary)
    }

    /// The furnace: every pixel's expectation is 1/(1 − ρ) = 2, for every strategy
    /// (smallpt's baseline estimator included) and sampler, with and without roulette. The whole image's mean (12²·64 paths) must be
    /// within 1 % (its standard error is ≲ 0.3 %). Each pixel of a 4 × 4 render at 1024
    /// spp must be within 5 of its own standard errors (two-sided 6e-7 per pixel for a
    /// normal mean, 512 pixels in all) plus the f32 rounding that zero-variance
    /// estimators show (a few ulps of each of ~25 terms, ≲ 1e-5 of 2). Why 1024: with
    /// roulette a path's value is nearly two-valued (it survives with q ≈ 1/8 or not), and
    /// at 64 samples a pixel with one or no survivor has a small mean *and* a small
    /// sample variance — a 0.2 % event per pixel that no z-test survives; at 1024 the
    /// survivor count is ~128 ± 11 and the mean is close to normal.
    #[test]
    fn furnace_is_two_for_every_strategy_and_sampler() {
        for strategy in ["bsdf", "light", "mis", "smallpt"] {
            for sampler in ["independent", "stratified", "halton", "sobol"] {
                for roulette in [true, false] {
                    let a = args("furnace", strategy, sampler, 64, 12, roulette);
                    let (_, image, summary) = render_quiet(&a, 2);
                    assert_eq!(summary.non_finite, 0);
                    assert!(image.iter().all(|c| c.is_finite()));
                    let mean = summary.paths.mean();
                    assert!(mean.is_finite() && (mean / 2.0 - 1.0).abs() < 0.01, "{strategy}, {sampler}, roulette {roulette}: mean {mean}");
                    let a = args("furnace", strategy, sampler, 1024, 4, roulette);
                    let (_, image, summary) = render_quiet(&a, 2);
                    for (k, p) in summary.pixels.iter().enumerate() {
                        let err = (p.mean() - 2.0).abs();
                        assert!(image[k].is_finite() && err <= 5.0 * p.standard_error() + 1e-5, "{strategy}, {sampler}, roulette {roulette}, pixel {k}: {} ± {}", p.mean(), p.standard_error());
                    }
                }
            }
        }
    }

    /// bsdf, light and mis estimate the same integral: their mean radiance over a small
    /// Cornell box, and over smallpt's room (whose light is sampled through its learned
    /// focus cap), agrees within 4 combined standard errors (independent sampler, so the
    /// standard errors are honest; 6 comparisons, two-sided 6e-5 each).
    #[test]
    fn strategies_agree_on_the_cornell_box_and_smallpt() {
        for (scene, spp) in [("cornell", 128), ("smallpt", 256)] {
            let means: Vec<(String, f64, f64)> = ["bsdf", "light", "mis"]
                .iter()
                .map(|s| {
                    let (_, image, summary) = render_quiet(&args(scene, s, "independent", spp, 16, true), 2);
                    assert!(image.iter().all(|c| c.is_finite()) && summary.non_finite == 0, "{scene}, {s}: non-finite pixels");
                    (s.to_string(), summary.paths.mean(), summary.paths.standard_error())
                })
                .collect();
            for i in 0..3 {
                for j in i + 1..3 {
                    let (a, b) = (&means[i], &means[j]);
                    let z = (a.1 - b.1) / (a.2 * a.2 + b.2 * b.2).sqrt();
                    assert!(z.abs() < 4.0, "{scene}: {} {:.4} ± {:.4} vs {} {:.4} ± {:.4}", a.0, a.1, a.2, b.0, b.1, b.2);
                }
            }
        }
    }

    #[test]
    fn the_image_does_not_depend_on_the_thread_count() {
        for sampler in ["independent", "sobol"] {
            let a = args("cornell", "mis", sampler, 4, 20, true);
            let (_, one, s1) = render_quiet(&a, 1);
            let (_, three, s3) = render_quiet(&a, 3);
            assert!(one == three, "{sampler}: images differ between 1 and 3 threads");
            assert_eq!(s1.paths, s3.paths);
        }
    }

    #[test]
    fn every_scene_renders_under_every_strategy_and_sampler_without_nan() {
        for scene in ["cornell", "veach", "smallpt", "furnace"] {
            for strategy in ["bsdf", "light", "mis", "smallpt"] {
                for sampler in ["independent", "stratified", "halton", "sobol"] {
                    let (_, image, summary) = render_quiet(&args(scene, strategy, sampler, 4, 8, true), 2);
                    assert!(image.iter().all(|c| c.is_finite() && c.min_element() >= 0.0), "{scene}, {strategy}, {sampler}");
                    assert_eq!(summary.non_finite, 0, "{scene}, {strategy}, {sampler}");
                }
            }
        }
    }

    #[test]
    fn pfm_round_trips_and_a_wrong_reference_is_refused() {
        let (w, h) = (5u32, 3u32);
        let image: Vec<Vec3> = (0..w * h).map(|k| Vec3::new(k as f32, 0.5 / (k + 1) as f32, -(k as f32) * 1e-3)).collect();
        let dir = std::env::temp_dir().join(format!("pathtracer-pfm-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.pfm");
        std::fs::write(&path, encode(&path, &image, w, h, false).unwrap()).unwrap();
        assert_eq!(read_pfm(&path, w, h).unwrap(), image);
        assert!(read_pfm(&path, h, w).unwrap_err().contains("not a colour PFM"));
        std::fs::write(&path, b"PF\n5 3\n-1.0\n\0\0").unwrap();
        assert!(read_pfm(&path, w, h).unwrap_err().contains("bytes of pixels"));
        assert!(read_pfm(&dir.join("missing.pfm"), w, h).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn smallpt_camera_is_smallpts() {
        // The centre of the image plane is smallpt's view direction.
        let (w, h) = (1024.0, 768.0);
        let d = scenes::smallpt_direction(w / 2.0 - 0.5, h / 2.0 - 0.5, 0.5, 0.5, 1.0, 1.0, w, h);
        let dir = DVec3::new(0.0, -0.042612, -1.0).normalize();
        assert!((d - dir).length() < 1e-12, "{d}");
        // The tent filter spans one subpixel each side: r = 0 → −1, r → 2 → +1.
        let a = scenes::smallpt_direction(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, w, h);
        let b = scenes::smallpt_direction(0.0, 0.0, 0.0, 0.0, 2.0, 2.0, w, h);
        let cx = DVec3::new(w * 0.5135 / h, 0.0, 0.0);
        assert!(((b - a).x - cx.x / w).abs() < 1e-12);
        assert_eq!(smallpt_byte(1.0), 255);
        assert_eq!(smallpt_byte(0.0), 0);
        assert_eq!(smallpt_byte(0.5), (255.0 * 0.5f32.powf(1.0 / 2.2) + 0.5) as u8);
    }

    #[test]
    fn veach_lights_have_equal_power() {
        // Power of a spherical light of radius r and radiance L: Φ = π L · 4π r².
        let scene = scenes::veach((96, 64));
        let powers: Vec<f64> = scene
            .lights
            .iter()
            .map(|&k| match scene.objects[k].shape {
                geometry::Shape::Sphere { radius, .. } => scene.objects[k].emission.x as f64 * radius * radius,
                _ => 0.0,
            })
            .collect();
        assert_eq!(powers.len(), 4);
        for p in &powers {
            assert!((p / powers[0] - 1.0).abs() < 0.01, "{powers:?}");
        }
    }

    #[test]
    fn bad_arguments_are_refused_and_outputs_encode() {
        let parse = |v: &[&str]| Args::try_parse_from(std::iter::once("pathtracer").chain(v.iter().copied()));
        for bad in [&["--spp", "0"][..], &["--scene", "nowhere"], &["--width", "0"], &["--spp", "many"], &["--strategy", "magic"], &["--bogus"]] {
            assert!(parse(bad).is_err(), "{bad:?} was accepted");
        }
        let a = parse(&["--out", "/nonexistent-dir/x.png", "--spp", "1", "--width", "4", "--height", "4"]).unwrap();
        assert!(run(&a).is_err(), "an unwritable output must be refused");
        let a = parse(&["--out", "x.tiff"]).unwrap();
        assert!(run(&a).is_err(), "an unknown extension must be refused");
        let a = parse(&["--scene", "furnace", "--albedo", "1.0"]).unwrap();
        assert!(run(&a).is_err());
        let a = parse(&["--scene", "smallpt", "--spp", "6", "--width", "4", "--height", "4"]).unwrap();
        assert!(run(&a).unwrap_err().contains("multiple of 4"));
        let a = parse(&["--reference", "/nonexistent-dir/r.pfm", "--spp", "1", "--width", "4", "--height", "4", "--out", "/tmp/pathtracer-unused.pfm"]).unwrap();
        assert!(run(&a).unwrap_err().contains("cannot read the reference"));
        // PFM: header and 3 floats per pixel.
        let img = vec![Vec3::new(1.0, 2.0, 3.0); 6];
        let pfm = encode(Path::new("a.pfm"), &img, 3, 2, false).unwrap();
        assert!(pfm.starts_with(b"PF\n3 2\n-1.0\n") && pfm.len() == 12 + 6 * 12);
        assert!(encode(Path::new("a.exr"), &img, 3, 2, false).unwrap().starts_with(&[0x76, 0x2f, 0x31, 0x01]));
        assert_eq!(srgb_byte(1.0), 255);
        assert_eq!(srgb_byte(0.0), 0);
    }
}
