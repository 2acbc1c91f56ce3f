//! §1.5 — a compact path tracer built only on pathmath: pinhole camera (§1.6), spheres
//! and quads, Lambertian / mirror / glass / GGX materials, spherical and quad lights
//! sampled by solid angle, next-event estimation with MIS (power heuristic) and Russian
//! roulette, driven by any of the crate's samplers.
//!
//! ```text
//! cargo run --release --example pathtracer -- [--scene cornell|veach|smallpt|furnace]
//!     [--spp N] [--size WxH] [--strategy bsdf|light|mis] [--sampler independent|stratified|halton|sobol]
//!     [--albedo RHO] [--no-roulette] [--seed S] [--out DIR]
//! ```
//!
//! Writes `DIR/<scene>_<strategy>_<sampler>.png` (default `figures/`) and prints the
//! time, the paths per second and, for the furnace, the mean against 1/(1 − ρ).

#[path = "../common/mod.rs"]
#[allow(unused_macros)]
mod common;
mod geometry;
mod integrator;
mod material;
mod scene;
mod scenes;

use std::sync::Mutex;
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::Instant;

use glam::{DVec3, Vec3};
use image::ImageEncoder;
use pathmath::camera::Ray;
use pathmath::estimate::RunningStats;
use pathmath::sequence::{Halton, Independent, Sampler, Sobol, Stratified};

use integrator::{Strategy, camera_ray, radiance};
use scene::Scene;

#[derive(Clone, Debug)]
struct Options {
    scene: String,
    spp: u32,
    size: Option<(u32, u32)>,
    strategy: Strategy,
    sampler: String,
    albedo: f32,
    roulette: bool,
    seed: u64,
    out: String,
}

fn parse(args: &[String]) -> Result<Options, String> {
    let mut o = Options { scene: "cornell".into(), spp: 64, size: None, strategy: Strategy::Mis, sampler: "sobol".into(), albedo: 0.5, roulette: true, seed: 0, out: "figures".into() };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = || it.next().cloned().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--scene" => o.scene = value()?,
            "--spp" => o.spp = value()?.parse().map_err(|e| format!("--spp: {e}"))?,
            "--size" => {
                let v = value()?;
                let (w, h) = v.split_once('x').ok_or("--size is WxH")?;
                o.size = Some((w.parse().map_err(|e| format!("--size: {e}"))?, h.parse().map_err(|e| format!("--size: {e}"))?));
            }
            "--strategy" => {
                o.strategy = match value()?.as_str() {
                    "bsdf" => Strategy::Bsdf,
                    "light" => Strategy::Light,
                    "mis" => Strategy::Mis,
                    s => return Err(format!("unknown strategy {s:?} (bsdf, light, mis)")),
                }
            }
            "--sampler" => o.sampler = value()?,
            "--albedo" => o.albedo = value()?.parse().map_err(|e| format!("--albedo: {e}"))?,
            "--no-roulette" => o.roulette = false,
            "--seed" => o.seed = value()?.parse().map_err(|e| format!("--seed: {e}"))?,
            "--out" => o.out = value()?,
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    if o.spp == 0 {
        return Err("--spp must be at least 1".into());
    }
    if o.size.is_some_and(|(w, h)| w == 0 || h == 0) {
        return Err("--size must be positive".into());
    }
    make_sampler(&o.sampler, o.spp, 0)?;
    Ok(o)
}

fn make_sampler(name: &str, spp: u32, seed: u64) -> Result<Box<dyn Sampler + Send>, String> {
    Ok(match name {
        "independent" => Box::new(Independent::new(seed)),
        "stratified" => Box::new(Stratified::new((spp as f64).sqrt().ceil() as u32, seed)),
        "halton" => Box::new(Halton::new(seed)),
        "sobol" => {
            if spp > Sobol::MAX_SAMPLES {
                return Err(format!("the Sobol sampler supports at most {} samples per pixel", Sobol::MAX_SAMPLES));
            }
            Box::new(Sobol::new(seed as u32))
        }
        s => return Err(format!("unknown sampler {s:?} (independent, stratified, halton, sobol)")),
    })
}

/// One pixel's mean radiance and the statistics of its paths.
fn pixel(scene: &Scene, o: &Options, sampler: &mut dyn Sampler, x: u32, y: u32, stats: &mut RunningStats) -> Vec3 {
    let stream = y * scene.width + x;
    if o.scene == "smallpt" {
        return smallpt_pixel(scene, o, sampler, x, y, stats);
    }
    let mut sum = Vec3::ZERO;
    for i in 0..o.spp {
        sampler.start(stream, i);
        let ray = camera_ray(scene, (x, y), sampler);
        let l = radiance(scene, ray, sampler, o.strategy, o.roulette);
        stats.push(l.x as f64);
        sum += l;
    }
    sum / o.spp as f32
}

/// smallpt's image formation, exactly: pixel `(x, y)` with y up, 2 × 2 subpixels, a tent
/// filter of radius one subpixel, each subpixel's mean clamped to [0, 1], rays starting
/// 140 units along the unnormalised direction.
fn smallpt_pixel(scene: &Scene, o: &Options, sampler: &mut dyn Sampler, x: u32, y: u32, stats: &mut RunningStats) -> Vec3 {
    let (w, h) = (scene.width as f64, scene.height as f64);
    let samps = (o.spp / 4).max(1);
    let mut c = Vec3::ZERO;
    for sub in 0..4u32 {
        let (sx, sy) = ((sub % 2) as f64, (sub / 2) as f64);
        let mut r = Vec3::ZERO;
        for s in 0..samps {
            sampler.start(y * scene.width + x, sub * samps + s);
            let u = sampler.next_2d();
            let d = smallpt_direction(x as f64, y as f64, sx, sy, 2.0 * u.x as f64, 2.0 * u.y as f64, w, h);
            let ray = Ray { origin: (DVec3::new(50.0, 52.0, 295.6) + d * 140.0).as_vec3(), direction: d.normalize().as_vec3() };
            let _lens = sampler.next_2d(); // keep the dimension layout of the other scenes
            let l = radiance(scene, ray, sampler, o.strategy, o.roulette);
            stats.push(l.x as f64);
            r += l / samps as f32;
        }
        c += r.clamp(Vec3::ZERO, Vec3::ONE) * 0.25;
    }
    c
}

/// smallpt's camera: `d = cx ((sx + ½ + dx)/2 + x)/w − ½) + cy (((sy + ½ + dy)/2 + y)/h − ½) + dir`
/// with tent-distributed `dx, dy` from `r1, r2 ∈ [0, 2)`.
fn smallpt_direction(x: f64, y: f64, sx: f64, sy: f64, r1: f64, r2: f64, w: f64, h: f64) -> DVec3 {
    let dir = DVec3::new(0.0, -0.042612, -1.0).normalize();
    let cx = DVec3::new(w * 0.5135 / h, 0.0, 0.0);
    let cy = cx.cross(dir).normalize() * 0.5135;
    let tent = |r: f64| if r < 1.0 { r.sqrt() - 1.0 } else { 1.0 - (2.0 - r).sqrt() };
    let (dx, dy) = (tent(r1), tent(r2));
    cx * (((sx + 0.5 + dx) / 2.0 + x) / w - 0.5) + cy * (((sy + 0.5 + dy) / 2.0 + y) / h - 0.5) + dir
}

/// smallpt's 8-bit conversion: ⌊255 · clamp(x)^(1/2.2) + ½⌋.
fn to_byte(x: f32) -> u8 {
    (255.0 * x.clamp(0.0, 1.0).powf(1.0 / 2.2) + 0.5) as u8
}

/// Renders the image (rows top to bottom) with one sampler per thread.
fn render(scene: &Scene, o: &Options) -> (Vec<Vec3>, RunningStats) {
    let (w, h) = (scene.width, scene.height);
    let next_row = AtomicU32::new(0);
    let image = Mutex::new(vec![Vec3::ZERO; (w * h) as usize]);
    let total = Mutex::new(RunningStats::new());
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                let mut sampler = make_sampler(&o.sampler, o.spp, o.seed).expect("validated in parse");
                let mut stats = RunningStats::new();
                loop {
                    let y = next_row.fetch_add(1, Ordering::Relaxed);
                    if y >= h {
                        break;
                    }
                    let row: Vec<Vec3> = (0..w).map(|x| pixel(scene, o, sampler.as_mut(), x, y, &mut stats)).collect();
                    // smallpt's y runs up the image; everyone else's down.
                    let out_row = if o.scene == "smallpt" { h - 1 - y } else { y };
                    let mut img = image.lock().expect("no thread panics while holding the image");
                    img[(out_row * w) as usize..((out_row + 1) * w) as usize].copy_from_slice(&row);
                }
                let mut t = total.lock().expect("no thread panics while holding the stats");
                *t = t.merge(&stats);
            });
        }
    });
    (image.into_inner().expect("threads joined"), total.into_inner().expect("threads joined"))
}

fn main() -> common::Result {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let o = parse(&args).map_err(|e| format!("{e}\nusage: pathtracer [--scene cornell|veach|smallpt|furnace] [--spp N] [--size WxH] [--strategy bsdf|light|mis] [--sampler independent|stratified|halton|sobol] [--albedo RHO] [--no-roulette] [--seed S] [--out DIR]"))?;
    let scene = scenes::build(&o.scene, o.size, o.albedo)?;
    let dir = std::path::PathBuf::from(&o.out);
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let start = Instant::now();
    let (image, stats) = render(&scene, &o);
    let secs = start.elapsed().as_secs_f64();
    let paths = scene.width as f64 * scene.height as f64 * o.spp as f64;
    println!("{} {}×{} at {} spp ({:?}, {}): {secs:.2} s, {:.2} M paths/s", o.scene, scene.width, scene.height, o.spp, o.strategy, o.sampler, paths / secs / 1e6);
    let mean: f64 = image.iter().map(|c| c.x as f64).sum::<f64>() / image.len() as f64;
    if o.scene == "furnace" {
        let truth = 1.0 / (1.0 - o.albedo as f64);
        println!("furnace: mean radiance {mean:.5} ± {:.5} (standard error of {} paths); expected 1/(1 − ρ) = {truth:.5} ({:+.2}σ)", stats.standard_error(), stats.count(), (mean - truth) / stats.standard_error());
    }
    let rgb: Vec<u8> = image.iter().flat_map(|c| [to_byte(c.x), to_byte(c.y), to_byte(c.z)]).collect();
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png).write_image(&rgb, scene.width, scene.height, image::ExtendedColorType::Rgb8)?;
    let strategy = format!("{:?}", o.strategy).to_lowercase();
    let path = dir.join(format!("{}_{strategy}_{}.png", o.scene, o.sampler));
    common::write_atomic(&path, &png)?;
    println!("wrote {}", path.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options(scene: &str, strategy: Strategy, sampler: &str, spp: u32, roulette: bool) -> Options {
        Options { scene: scene.into(), spp, size: Some((12, 12)), strategy, sampler: sampler.into(), albedo: 0.5, roulette, seed: 11, out: String::new() }
    }

    /// The furnace: every path's expectation is 1/(1 − ρ) = 2, for every strategy and
    /// sampler, with and without roulette. The mean of 12·12·32 = 4608 paths is compared
    /// at 4.5 standard errors (from the same paths): two-sided 7e-6 per case, < 2e-4 for
    /// the 24 cases. The samples of different pixels are independent randomisations, so
    /// the standard error is honest for the QMC samplers too.
    #[test]
    fn furnace_is_two_for_every_strategy_and_sampler() {
        for strategy in [Strategy::Bsdf, Strategy::Light, Strategy::Mis] {
            for sampler in ["independent", "stratified", "halton", "sobol"] {
                for roulette in [true, false] {
                    let o = options("furnace", strategy, sampler, 32, roulette);
                    let scene = scenes::build("furnace", o.size, 0.5).unwrap();
                    let (image, stats) = render(&scene, &o);
                    assert!(image.iter().all(|c| c.is_finite()));
                    let mean = stats.mean();
                    // BSDF sampling without roulette is a zero-variance estimator here:
                    // cosine sampling cancels the Lambertian cos θ/π exactly and every
                    // surface emits 1, so every path returns Σ ρᵏ = 2 to rounding.
                    // Light sampling is nearly as good: from inside a sphere, NEE returns
                    // exactly ρ per bounce. What remains is f32 rounding of each path's
                    // terms (a few ulps of each of ~25 significant terms, ≲ 1e-5 of 2),
                    // which no standard error covers.
                    let se = stats.standard_error();
                    let ok = (mean - 2.0).abs() <= 4.5 * se + 1e-5;
                    assert!(mean.is_finite() && ok, "{strategy:?}, {sampler}, roulette {roulette}: mean {mean} ± {se}");
                }
            }
        }
    }

    #[test]
    fn smallpt_camera_is_smallpts() {
        // The centre of the image plane (dx = dy = 0 at sub-pixel centre, pixel centre
        // w/2, h/2 minus the half-subpixel) is smallpt's view direction.
        let (w, h) = (1024.0, 768.0);
        let d = smallpt_direction(w / 2.0 - 0.5, h / 2.0 - 0.5, 0.5, 0.5, 1.0, 1.0, w, h);
        let dir = DVec3::new(0.0, -0.042612, -1.0).normalize();
        assert!((d - dir).length() < 1e-12, "{d}");
        // The tent filter: r = 0 → −1, r = 1 → 0, r → 2 → +1.
        let a = smallpt_direction(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, w, h);
        let b = smallpt_direction(0.0, 0.0, 0.0, 0.0, 2.0, 2.0, w, h);
        let cx = DVec3::new(w * 0.5135 / h, 0.0, 0.0);
        assert!(((b - a).x - cx.x * (2.0 / 2.0) / w).abs() < 1e-12);
        assert_eq!(to_byte(1.0), 255);
        assert_eq!(to_byte(0.0), 0);
        assert_eq!(to_byte(0.5), (255.0 * 0.5f32.powf(1.0 / 2.2) + 0.5) as u8);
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
    fn bad_arguments_are_refused() {
        let a = |v: &[&str]| parse(&v.iter().map(|s| s.to_string()).collect::<Vec<_>>());
        assert!(a(&["--spp", "0"]).is_err());
        assert!(a(&["--strategy", "magic"]).is_err());
        assert!(a(&["--sampler", "nope"]).is_err());
        assert!(a(&["--size", "10"]).is_err());
        assert!(a(&["--bogus"]).is_err());
        assert!(scenes::build("furnace", None, 1.0).is_err());
        assert!(a(&["--scene", "veach", "--spp", "16", "--sampler", "halton"]).is_ok());
    }
}
