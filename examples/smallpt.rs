//! §1.5 — smallpt, Kevin Beason's 99-line path tracer, ported line for line: the
//! baseline the path tracer's efficiency is measured against (book, chapter 1.5).
//!
//! Nine spheres (the walls are spheres of radius 10⁵), diffuse, mirror and glass; no
//! light sampling (emission counts where a path hits it), cosine-weighted diffuse
//! bounces, the glass's Schlick reflectance with *both* branches traced at the first two
//! bounces and one chosen with probability `P = ¼ + ½ Re` after, Russian roulette by the
//! largest reflectance after five bounces; 2 × 2 subpixels per pixel with a tent filter,
//! each subpixel's mean clamped to [0, 1], gamma 2.2. Its random numbers are `erand48`'s
//! (the 48-bit linear congruential generator of POSIX, seeded per row with `y³` as
//! smallpt seeds it), so the image is smallpt's own, whatever the thread count.
//!
//! Where C++ leaves the order of evaluation to the compiler, the port does what g++ does:
//! the ray starts 140 units along the *normalised* direction (smallpt's
//! `Ray(cam.o+d*140, d.norm())`, whose `d.norm()` normalises `d` in place, is evaluated
//! argument last to first), and at the glass's first two bounces the transmitted branch
//! is traced before the reflected one (the right operand of `A*Re + B*Tr` first: the two
//! branches draw from one generator, so the order changes the image). One departure: a
//! path ends after 4096 bounces (smallpt recurses without a bound; its roulette ends
//! paths long before, but a deep enough recursion would overflow a thread's stack).
//!
//! `cargo run --release --example smallpt -- --spp 64` writes `smallpt.png` (or
//! `--out image.ppm`, smallpt's own P3 format); `--threads 1` for timings.

use std::path::PathBuf;

use clap::Parser;
use glam::DVec3;
use rayon::prelude::*;

#[path = "common/mod.rs"]
#[allow(unused_macros)]
mod common;

/// smallpt, ported.
#[derive(Parser, Debug)]
#[command(about)]
struct Args {
    /// Samples per pixel (a multiple of 4: smallpt takes spp/4 per subpixel).
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(4..))]
    spp: u32,
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: u32,
    #[arg(long, default_value_t = 768, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: u32,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    /// Output: .png or .ppm (smallpt's P3).
    #[arg(long, default_value = "smallpt.png")]
    out: PathBuf,
    /// Instead of smallpt's image, print the region table that the path tracer's tests
    /// compare with (`examples/render/references/smallpt-32x24-smallpt.txt`): smallpt's
    /// estimator, unclamped, through a box filter of one pixel, `--spp` paths per pixel.
    #[arg(long)]
    regions: bool,
}

/// POSIX `erand48`: `X ← (0x5DEECE66D · X + 0xB) mod 2⁴⁸`, returned as `X / 2⁴⁸`.
struct Erand48(u64);

impl Erand48 {
    /// The state of smallpt's `unsigned short Xi[3] = {0, 0, y*y*y}` (`Xi[2]` the high bits).
    fn for_row(y: u32) -> Erand48 {
        Erand48(((y.wrapping_mul(y).wrapping_mul(y) as u16) as u64) << 32)
    }
    fn next(&mut self) -> f64 {
        self.0 = (0x5_DEEC_E66D_u64.wrapping_mul(self.0).wrapping_add(0xB)) & ((1 << 48) - 1);
        self.0 as f64 / (1u64 << 48) as f64
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Refl {
    Diff,
    Spec,
    Refr,
}

struct Sphere {
    rad: f64,
    p: DVec3,
    e: DVec3,
    c: DVec3,
    refl: Refl,
}

impl Sphere {
    /// The distance to the nearest hit beyond smallpt's ε = 10⁻⁴, or 0 for none.
    fn intersect(&self, o: DVec3, d: DVec3) -> f64 {
        let op = self.p - o;
        let (eps, b) = (1e-4, op.dot(d));
        let det = b * b - op.dot(op) + self.rad * self.rad;
        if det < 0.0 {
            return 0.0;
        }
        let det = det.sqrt();
        if b - det > eps {
            b - det
        } else if b + det > eps {
            b + det
        } else {
            0.0
        }
    }
}

fn spheres() -> [Sphere; 9] {
    let s = |rad, p: [f64; 3], e: f64, c: [f64; 3], refl| Sphere {
        rad,
        p: DVec3::from(p),
        e: DVec3::splat(e),
        c: DVec3::from(c),
        refl,
    };
    [
        s(
            1e5,
            [1e5 + 1.0, 40.8, 81.6],
            0.0,
            [0.75, 0.25, 0.25],
            Refl::Diff,
        ), // left
        s(
            1e5,
            [-1e5 + 99.0, 40.8, 81.6],
            0.0,
            [0.25, 0.25, 0.75],
            Refl::Diff,
        ), // right
        s(1e5, [50.0, 40.8, 1e5], 0.0, [0.75, 0.75, 0.75], Refl::Diff), // back
        s(
            1e5,
            [50.0, 40.8, -1e5 + 170.0],
            0.0,
            [0.0, 0.0, 0.0],
            Refl::Diff,
        ), // front
        s(1e5, [50.0, 1e5, 81.6], 0.0, [0.75, 0.75, 0.75], Refl::Diff), // bottom
        s(
            1e5,
            [50.0, -1e5 + 81.6, 81.6],
            0.0,
            [0.75, 0.75, 0.75],
            Refl::Diff,
        ), // top
        s(16.5, [27.0, 16.5, 47.0], 0.0, [0.999; 3], Refl::Spec),       // mirror
        s(16.5, [73.0, 16.5, 78.0], 0.0, [0.999; 3], Refl::Refr),       // glass
        s(
            600.0,
            [50.0, 681.6 - 0.27, 81.6],
            12.0,
            [0.0; 3],
            Refl::Diff,
        ), // light
    ]
}

/// The nearest sphere and distance, testing from the last sphere down as smallpt does.
fn intersect(scene: &[Sphere], o: DVec3, d: DVec3) -> Option<(f64, usize)> {
    let mut best: Option<(f64, usize)> = None;
    for (i, s) in scene.iter().enumerate().rev() {
        let t = s.intersect(o, d);
        if t != 0.0 && best.is_none_or(|(b, _)| t < b) {
            best = Some((t, i));
        }
    }
    best.filter(|&(t, _)| t < 1e20)
}

fn radiance(scene: &[Sphere], o: DVec3, d: DVec3, depth: u32, xi: &mut Erand48) -> DVec3 {
    let Some((t, id)) = intersect(scene, o, d) else {
        return DVec3::ZERO;
    };
    let obj = &scene[id];
    let x = o + d * t;
    let n = (x - obj.p).normalize();
    let nl = if n.dot(d) < 0.0 { n } else { -n };
    let mut f = obj.c;
    let p = f.max_element();
    let depth = depth + 1;
    if depth > 4096 {
        return obj.e;
    }
    if depth > 5 {
        if xi.next() < p {
            f *= 1.0 / p;
        } else {
            return obj.e;
        }
    }
    let refl = d - n * 2.0 * n.dot(d);
    match obj.refl {
        Refl::Diff => {
            let (r1, r2) = (2.0 * std::f64::consts::PI * xi.next(), xi.next());
            let r2s = r2.sqrt();
            let w = nl;
            let u = (if w.x.abs() > 0.1 { DVec3::Y } else { DVec3::X })
                .cross(w)
                .normalize();
            let v = w.cross(u);
            let dir = (u * r1.cos() * r2s + v * r1.sin() * r2s + w * (1.0 - r2).sqrt()).normalize();
            obj.e + f * radiance(scene, x, dir, depth, xi)
        }
        Refl::Spec => obj.e + f * radiance(scene, x, refl, depth, xi),
        Refl::Refr => {
            let into = n.dot(nl) > 0.0;
            let (nc, nt) = (1.0, 1.5);
            let nnt = if into { nc / nt } else { nt / nc };
            let ddn = d.dot(nl);
            let cos2t = 1.0 - nnt * nnt * (1.0 - ddn * ddn);
            if cos2t < 0.0 {
                return obj.e + f * radiance(scene, x, refl, depth, xi); // total internal reflection
            }
            let tdir = (d * nnt
                - n * ((if into { 1.0 } else { -1.0 }) * (ddn * nnt + cos2t.sqrt())))
            .normalize();
            let (a, b) = (nt - nc, nt + nc);
            let r0 = a * a / (b * b);
            let c = 1.0 - if into { -ddn } else { tdir.dot(n) };
            let re = r0 + (1.0 - r0) * c * c * c * c * c;
            let tr = 1.0 - re;
            let pr = 0.25 + 0.5 * re;
            let (rp, tp) = (re / pr, tr / (1.0 - pr));
            obj.e
                + f * if depth > 2 {
                    if xi.next() < pr {
                        radiance(scene, x, refl, depth, xi) * rp
                    } else {
                        radiance(scene, x, tdir, depth, xi) * tp
                    }
                } else {
                    // g++ evaluates the right operand of smallpt's `A*Re + B*Tr` first.
                    let transmitted = radiance(scene, x, tdir, depth, xi) * tr;
                    radiance(scene, x, refl, depth, xi) * re + transmitted
                }
        }
    }
}

/// smallpt's 8-bit value: `⌊255 · clamp(x)^(1/2.2) + ½⌋`.
fn to_int(x: f64) -> u8 {
    (x.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0 + 0.5) as u8
}

/// Row `y` (counted from the bottom, as smallpt counts) of a `w × h` image.
fn row(scene: &[Sphere], y: u32, (w, h): (u32, u32), samps: u32) -> Vec<DVec3> {
    let (eye, dir) = (
        DVec3::new(50.0, 52.0, 295.6),
        DVec3::new(0.0, -0.042612, -1.0).normalize(),
    );
    let cx = DVec3::new(w as f64 * 0.5135 / h as f64, 0.0, 0.0);
    let cy = cx.cross(dir).normalize() * 0.5135;
    let mut xi = Erand48::for_row(y);
    let tent = |r: f64| {
        if r < 1.0 {
            r.sqrt() - 1.0
        } else {
            1.0 - (2.0 - r).sqrt()
        }
    };
    (0..w)
        .map(|x| {
            let mut c = DVec3::ZERO;
            for sy in 0..2 {
                for sx in 0..2 {
                    let mut r = DVec3::ZERO;
                    for _ in 0..samps {
                        let (dx, dy) = (tent(2.0 * xi.next()), tent(2.0 * xi.next()));
                        let d = cx * (((sx as f64 + 0.5 + dx) / 2.0 + x as f64) / w as f64 - 0.5)
                            + cy * (((sy as f64 + 0.5 + dy) / 2.0 + y as f64) / h as f64 - 0.5)
                            + dir;
                        let d = d.normalize();
                        r += radiance(scene, eye + d * 140.0, d, 0, &mut xi) * (1.0 / samps as f64);
                    }
                    c += r.clamp(DVec3::ZERO, DVec3::ONE) * 0.25;
                }
            }
            c
        })
        .collect()
}

/// The mean and standard error, over `spp` paths, of smallpt's estimator (no clamp) for
/// each pixel of a `w × h` film through a box filter of one pixel (the path tracer's
/// film: rows top to bottom, the mean of the three channels), the paths' numbers from
/// `erand48` seeded per row as smallpt seeds it, offset by `seed`.
fn unclamped_pixels(w: u32, h: u32, spp: u32, seed: u32) -> Vec<(f64, f64)> {
    let scene = spheres();
    let (eye, dir) = (
        DVec3::new(50.0, 52.0, 295.6),
        DVec3::new(0.0, -0.042612, -1.0).normalize(),
    );
    let cx = DVec3::new(w as f64 * 0.5135 / h as f64, 0.0, 0.0);
    let cy = cx.cross(dir).normalize() * 0.5135;
    let rows: Vec<Vec<(f64, f64)>> = (0..h)
        .into_par_iter()
        .map(|r| {
            let y = h - 1 - r;
            let mut xi = Erand48::for_row(y + seed * h);
            (0..w)
                .map(|x| {
                    let (mut s, mut s2) = (0.0, 0.0);
                    for _ in 0..spp {
                        let (u, v) = (xi.next(), xi.next());
                        let d = cx * ((x as f64 + u) / w as f64 - 0.5)
                            + cy * ((y as f64 + v) / h as f64 - 0.5)
                            + dir;
                        let d = d.normalize();
                        let l =
                            radiance(&scene, eye + d * 140.0, d, 0, &mut xi).element_sum() / 3.0;
                        (s, s2) = (s + l, s2 + l * l);
                    }
                    let n = spp as f64;
                    let mean = s / n;
                    (mean, ((s2 / n - mean * mean).max(0.0) / (n - 1.0)).sqrt())
                })
                .collect()
        })
        .collect();
    rows.concat()
}

/// The region table of `pixels` (`k rx ry mean se` for the whole image, k = 1, and its
/// k × k regions, k = 2, 4), as the path tracer's tests read it.
fn region_table(pixels: &[(f64, f64)], w: u32, h: u32) -> String {
    let mut out = String::new();
    for k in [1u32, 2, 4] {
        for ry in 0..k {
            for rx in 0..k {
                let (mut m, mut var, mut n) = (0.0, 0.0, 0.0);
                for y in ry * h / k..(ry + 1) * h / k {
                    for x in rx * w / k..(rx + 1) * w / k {
                        let (pm, pse) = pixels[(y * w + x) as usize];
                        (m, var, n) = (m + pm, var + pse * pse, n + 1.0);
                    }
                }
                out.push_str(&format!(
                    "{k} {rx} {ry} {:.9} {:.9}\n",
                    m / n,
                    var.sqrt() / n
                ));
            }
        }
    }
    out
}

/// smallpt's image of `w × h` pixels at `spp` samples per pixel, as 8-bit RGB rows top to
/// bottom (as smallpt writes them).
fn render(w: u32, h: u32, spp: u32) -> Vec<u8> {
    let scene = spheres();
    // smallpt's row y counts from the bottom: image row r is its row h − 1 − r.
    let rows: Vec<Vec<DVec3>> = (0..h)
        .into_par_iter()
        .map(|r| row(&scene, h - 1 - r, (w, h), spp / 4))
        .collect();
    rows.iter()
        .flatten()
        .flat_map(|c| [to_int(c.x), to_int(c.y), to_int(c.z)])
        .collect()
}

/// smallpt's output file: a plain PPM, `P3`, every value followed by a space.
fn ppm(bytes: &[u8], w: u32, h: u32) -> Vec<u8> {
    let mut s = format!("P3\n{w} {h}\n255\n");
    bytes.iter().for_each(|b| s.push_str(&format!("{b} ")));
    s.into_bytes()
}

fn main() {
    let a = Args::parse();
    if a.spp % 4 != 0 {
        eprintln!(
            "smallpt: --spp must be a multiple of 4 (2 × 2 subpixels), got {}",
            a.spp
        );
        std::process::exit(1);
    }
    let (w, h) = (a.width, a.height);
    let threads = a.threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |t| t as usize,
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    if a.regions {
        let pixels = pool.install(|| unclamped_pixels(w, h, a.spp, 1));
        print!(
            "# smallpt's estimator, unclamped, box filter, {w}x{h}, {} spp: `cargo run --release --example smallpt -- --regions --width {w} --height {h} --spp {}`; k rx ry mean se\n{}",
            a.spp,
            a.spp,
            region_table(&pixels, w, h)
        );
        return;
    }
    let start = std::time::Instant::now();
    let bytes = pool.install(|| render(w, h, a.spp));
    let secs = start.elapsed().as_secs_f64();
    let file = match a.out.extension().and_then(|e| e.to_str()) {
        Some("ppm") => Ok(ppm(&bytes, w, h)),
        Some("png") => {
            let mut out = Vec::new();
            use image::ImageEncoder;
            image::codecs::png::PngEncoder::new(&mut out)
                .write_image(&bytes, w, h, image::ExtendedColorType::Rgb8)
                .map(|_| out)
                .map_err(|e| e.to_string())
        }
        _ => Err(format!(
            "{}: the output must end in .png or .ppm",
            a.out.display()
        )),
    };
    match file.and_then(|f| common::write_atomic(&a.out, &f).map_err(|e| e.to_string())) {
        Ok(()) => println!(
            "smallpt {w}×{h}, {} spp, {threads} threads: {secs:.2} s; wrote {}",
            a.spp,
            a.out.display()
        ),
        Err(e) => {
            eprintln!("smallpt: {e}");
            std::process::exit(1);
        }
    }
}

#[cfg(test)]
mod tests {
    /// The port is smallpt: its PPM at 64 × 48 pixels and 8 samples per pixel is, byte for
    /// byte, the `image.ppm` that smallpt compiled by g++ 12.2 (`g++ -O3`, smallpt's
    /// published source with the image size taken from the command line) writes, whose
    /// 25 667 bytes have the FNV-1a hash below. (Also compared whole, outside the tests, at
    /// 256 × 192 × 8 and at smallpt's 1024 × 768 × 64: identical.) A change of one random
    /// number's use, one operation's rounding or the glass's branch order changes
    /// thousands of bytes (the branch order, tried: 1 % of the values at 256 × 192).
    #[test]
    fn the_port_writes_smallpts_image_byte_for_byte() {
        let file = super::ppm(&super::render(64, 48, 8), 64, 48);
        let fnv = file.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
            (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
        });
        assert_eq!(
            (file.len(), fnv),
            (25_667, 0x93c7_093e_8ee7_8af2),
            "not smallpt's image"
        );
    }

    /// The region table of `--regions` is what the path tracer's tests read (21 rows of
    /// `k rx ry mean se`), its regions the means of their pixels' means: each k × k level
    /// averages to the whole image's mean (to the 9 printed decimals, 10⁻⁸). The
    /// estimator is smallpt's `radiance`, which the test above holds to g++'s image.
    #[test]
    fn the_region_table_is_the_pixels_means() {
        let (w, h) = (16, 12);
        let pixels = super::unclamped_pixels(w, h, 64, 1);
        let table = super::region_table(&pixels, w, h);
        let rows: Vec<Vec<f64>> = table
            .lines()
            .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 21);
        let whole = rows[0][3];
        assert!(whole.is_finite() && whole > 0.0 && rows[0][4] > 0.0);
        for (k, level) in [(2.0, &rows[1..5]), (4.0, &rows[5..21])] {
            let mean = level.iter().map(|r| r[3]).sum::<f64>() / (k * k);
            assert!((mean - whole).abs() < 1e-8, "level {k}: {mean} vs {whole}");
        }
    }
}
