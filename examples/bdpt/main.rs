//! §1.5 — bidirectional path tracing (`bdpt.rs`, after Veach's thesis, chapter 10) on the
//! renderers' shared scenes (`../render/scenes.rs`) and film (`../render/film.rs`): the
//! library's shapes and lights (`pathmath::shape`, `pathmath::light::Lights`), its
//! emission sampling (`Light::sample_emission`), ray spawning (`pathmath::spawn`) and
//! pinhole (`Camera::film_of`, `Camera::pdf_direction`). Every scene but the sky ones (its
//! light subpaths start at the scene's lights), through a pinhole.
//!
//! `cargo run --release --example bdpt -- --help` lists the options.

#[path = "../render/film.rs"]
mod film;
#[path = "../common/image_io.rs"]
mod image_io;
#[path = "../render/scenes.rs"]
mod scenes;

mod bdpt;
#[cfg(test)]
mod tests;

use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::time::Instant;

use clap::Parser;

use film::{Sampling, progress_bar, render};

/// Bidirectional path tracing on pathmath.
#[derive(Clone, Debug, Parser)]
#[command(version, about)]
struct Args {
    /// The scene: cornell, cornell-gold, veach, smallpt, furnace, direct-quad or
    /// direct-sphere (the last three have closed forms).
    #[arg(long, default_value = "cornell")]
    scene: String,
    /// Samples per pixel (eye subpaths; as many light subpaths), the sampler and its seed.
    #[command(flatten)]
    sampling: Sampling,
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
    /// Render one family of strategies alone, its weighted share of the image: the four
    /// images of a seed add up to its whole render.
    #[arg(long, value_enum)]
    only: Option<bdpt::Family>,
}

impl Args {
    fn scene(&self) -> Result<scenes::Scene, String> {
        let size = self
            .width
            .or(self.height)
            .map(|w| (w, self.height.unwrap_or(w)));
        scenes::build(&self.scene, size, None)
    }

    /// What a render shares: the pinhole, the splats, the shadow rays' roulette threshold.
    fn bidir(&self, scene: &scenes::Scene) -> Result<bdpt::Bidir, String> {
        let bidir = bdpt::Bidir::new(scene, self.sampling.spp, self.max_depth, self.roulette)?;
        Ok(bdpt::Bidir {
            only: self.only,
            ..bidir
        })
    }
}

/// Renders `scene` bidirectionally: the eye subpaths' film, with light tracing's splats
/// added to its pixels.
fn render_bidir(
    scene: &scenes::Scene,
    bidir: &bdpt::Bidir,
    a: &Args,
    threads: usize,
    progress: &indicatif::ProgressBar,
) -> film::Film {
    let estimator = bdpt::Bdpt {
        scene,
        bidir,
        max_depth: a.max_depth,
        roulette: a.roulette,
    };
    let size = (scene.width, scene.height);
    let mut film = render(
        &scene.camera,
        size,
        &a.sampling,
        &estimator,
        threads,
        progress,
    );
    for (k, c) in film.pixels.iter_mut().enumerate() {
        *c += bidir.splats.get(k);
    }
    film.non_finite += bidir.non_finite.load(Ordering::Relaxed);
    film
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
    let bidir = a.bidir(&scene)?;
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
    let film = render_bidir(&scene, &bidir, a, threads, &progress);
    progress.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    image_io::write_image(&out, &film.pixels, w, h)?;
    let rate = (w * h) as f64 * a.sampling.spp as f64 / secs / 1e6;
    say!(
        "{} {w}×{h}, {} spp, {:?} sampler, {threads} threads: {secs:.2} s, {rate:.3} M samples/s",
        a.scene,
        a.sampling.spp,
        a.sampling.sampler
    );
    if film.non_finite > 0 {
        say!(
            "warning: {} contributions were NaN or infinite, dropped",
            film.non_finite
        );
    }
    // Light tracing's splats are in the image, not in any pixel's path statistics: no
    // standard error from them (render independent seeds and compare their means).
    let mean = film
        .pixels
        .iter()
        .map(|c| ((c.x + c.y + c.z) / 3.0) as f64)
        .sum::<f64>()
        / film.pixels.len() as f64;
    say!(
        "image mean {mean:.5} (no standard error: light tracing's splats are not per-pixel paths)"
    );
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
