//! §1.4 — Environment maps: a lat-long sky sampled in proportion to its luminance
//! (`sampling::EnvironmentMap`), every check of the harness run on it, and the lesson:
//! the irradiance `E = ∫ L cos θ dω` under the sky by cosine-weighted directions, by
//! directions from the map, and by both combined with MIS, against the closed form (a
//! sum over the pixels).
//!
//! `cargo run --release --example environment [OUT_DIR]` writes `environment` (PNG and
//! SVG): the map, 2048 of its samples, and where on the image they fall. With
//! `-- --map sky.hdr` (Radiance .hdr or OpenEXR, lat-long, any size) it does the same for
//! your sky: the map is built from its luminance (Rec. 709 weights), and the figure shows
//! it averaged down to at most 256 × 128.

mod common;

use std::f64::consts::PI;

use glam::{Vec2, Vec3};
use pathmath::mis::power_heuristic;
use pathmath::sampling::{EnvironmentMap, Warp, cosine_hemisphere, cosine_hemisphere_pdf};
use pathmath::testing::{self, Checks};
use plotters::coord::Shift;
use plotters::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// Map size (lat-long, 2:1) and the sun: radius (radians), brightness over the sky, and
/// its direction `(θ, φ)`.
const W: usize = 128;
const H: usize = 64;
const SUN_RADIUS: f64 = 0.06;
const SUN_GAIN: f32 = 300.0;
const SUN: (f64, f64) = (1.05, 2.2);

/// A sky: brighter towards the zenith, a dim ground, a sun. Its pixel values are what
/// the map samples by.
fn sky() -> Vec<f32> {
    let s = Vec3::new(
        (SUN.0.sin() * SUN.1.cos()) as f32,
        (SUN.0.sin() * SUN.1.sin()) as f32,
        SUN.0.cos() as f32,
    );
    (0..W * H)
        .map(|k| {
            let (x, y) = (k % W, k / W);
            let (phi, theta) = (
                2.0 * PI * (x as f64 + 0.5) / W as f64,
                PI * (y as f64 + 0.5) / H as f64,
            );
            let d = Vec3::new(
                (theta.sin() * phi.cos()) as f32,
                (theta.sin() * phi.sin()) as f32,
                theta.cos() as f32,
            );
            let base = if d.z > 0.0 { 0.3 + 0.7 * d.z } else { 0.08 };
            if (d.dot(s).clamp(-1.0, 1.0) as f64).acos() < SUN_RADIUS {
                base + SUN_GAIN
            } else {
                base
            }
        })
        .collect()
}

/// The luminance of a lat-long image file (`.hdr`, `.exr`, or anything `image` reads),
/// `0.2126 R + 0.7152 G + 0.0722 B` per pixel (`light::luminance`), and its size.
fn load_map(path: &std::path::Path) -> Result<(Vec<f32>, usize, usize), String> {
    let (rgb, w, h) = common::image_io::load_sky(path)?;
    Ok((
        rgb.into_iter().map(pathmath::light::luminance).collect(),
        w,
        h,
    ))
}

/// `--map FILE` from the command line, if given; the output directory is the first other
/// argument.
fn arguments() -> Result<(Option<std::path::PathBuf>, std::path::PathBuf), String> {
    let mut args = std::env::args().skip(1);
    let (mut map, mut dir) = (None, None);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--map" => map = Some(args.next().ok_or("--map needs a file")?.into()),
            _ if a.starts_with("--") => return Err(format!("unknown option {a} (--map FILE)")),
            _ => dir = Some(a.into()),
        }
    }
    Ok((map, dir.unwrap_or_else(|| "figures".into())))
}

/// `E(+z) = Σ L_xy ∫_pixel max(z, 0) dω = Σ L_xy (2π/w) (z_top⁺² − z_bottom⁺²)/2`: Archimedes
/// again (`dω = dφ dz`), exact for the piecewise-constant map.
fn irradiance_exact(l: &[f32], (w, h): (usize, usize)) -> f64 {
    (0..w * h)
        .map(|k| {
            let y = k / w;
            let top = (PI * y as f64 / h as f64).cos().max(0.0);
            let bottom = (PI * (y + 1) as f64 / h as f64).cos().max(0.0);
            l[k] as f64 * 2.0 * PI / w as f64 * (top * top - bottom * bottom) / 2.0
        })
        .sum()
}

struct Estimate {
    name: &'static str,
    mean: f64,
    /// Variance of one estimate times the directions it traces: comparable at equal cost.
    variance_per_direction: f64,
    directions: usize,
}

fn main() -> common::Result {
    common::register_font();
    let (file, dir) = arguments()?;
    std::fs::create_dir_all(&dir)
        .map_err(|e| format!("cannot create output directory {}: {e}", dir.display()))?;
    let (l, w, h) = match &file {
        Some(path) => load_map(path)?,
        None => (sky(), W, H),
    };
    let map = EnvironmentMap::new(&l, w, h)?;
    let radiance = |d: Vec3| -> f64 {
        let (x, y) = map.pixel(d);
        l[y * w + x] as f64
    };
    // The sun: the generated one, or a user sky's brightest pixels (above 100× its mean).
    let mean = l.iter().map(|&v| v as f64).sum::<f64>() / l.len() as f64;
    let sun_level = if file.is_some() {
        (100.0 * mean) as f32
    } else {
        SUN_GAIN
    };

    // The harness's pixel-exact quadrature costs time in proportion to the pixels: a
    // user's large sky is verified on the tests' block skies instead (tests/large_tables.rs).
    let report = (w * h <= 1 << 20).then(|| testing::verify(&map, &Checks::default()));
    match (&report, &file) {
        (Some(r), None) => println!(
            "{w} × {h} sky, sun {SUN_GAIN}× the sky over {:.1}° radius: {r}",
            SUN_RADIUS.to_degrees()
        ),
        (Some(r), Some(path)) => println!("{} ({w} × {h}): {r}", path.display()),
        (None, _) => println!(
            "{w} × {h} sky: above 2²⁰ pixels the harness is not run here (the tests verify 8K and 16K maps)"
        ),
    }
    let sun_share = {
        let sun: f64 = (0..w * h)
            .filter(|&k| l[k] > sun_level)
            .map(|k| l[k] as f64 * map.pixel_solid_angle(k / w))
            .sum();
        sun / map.integral()
    };
    // The generated sun's cap exactly; a user sky's bright pixels.
    let sun_area = if file.is_some() {
        (0..w * h)
            .filter(|&k| l[k] > sun_level)
            .map(|k| map.pixel_solid_angle(k / w))
            .sum::<f64>()
            / (4.0 * PI)
    } else {
        (1.0 - SUN_RADIUS.cos()) / 2.0
    };
    println!(
        "The sun covers {:.2} % of the sphere and sends {:.1} % of ∫ L dω: the map sends that share of its samples there.",
        100.0 * sun_area,
        100.0 * sun_share
    );

    // The lesson: E(+z) three ways, each from 10⁵ estimates of one (or, for MIS, two)
    // directions.
    let exact = irradiance_exact(&l, (w, h));
    let mut rng = Pcg64::seed_from_u64(1);
    let n = 100_000usize;
    let mut u2 = || Vec2::new(rng.random(), rng.random());
    let mut run = |name: &'static str,
                   directions: usize,
                   mut one: Box<dyn FnMut(Vec2, Vec2) -> f64>|
     -> Estimate {
        let (mut s, mut s2) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let f = one(u2(), u2());
            s += f;
            s2 += f * f;
        }
        let mean = s / n as f64;
        let var = (s2 / n as f64 - mean * mean).max(0.0) * n as f64 / (n - 1) as f64;
        Estimate {
            name,
            mean,
            variance_per_direction: var * directions as f64,
            directions,
        }
    };
    let cosine = |w: Vec3| cosine_hemisphere_pdf(w.z);
    let estimates = [
        run(
            "cosine-weighted",
            1,
            Box::new(|u, _| {
                let d = cosine_hemisphere(u);
                let p = cosine(d) as f64;
                if p > 0.0 {
                    radiance(d) * d.z as f64 / p
                } else {
                    0.0
                }
            }),
        ),
        run(
            "from the map",
            1,
            Box::new(|u, _| {
                let (d, p) = map.sample_with_pdf(u);
                if d.z > 0.0 && p > 0.0 {
                    radiance(d) * d.z as f64 / p as f64
                } else {
                    0.0
                }
            }),
        ),
        run(
            "MIS, one of each",
            2,
            Box::new(|u, v| {
                // Power heuristic; each sample weighted by the other strategy's density at it.
                let wc = cosine_hemisphere(u);
                let (pc, pe_c) = (cosine(wc), map.pdf(wc));
                let (we, pe) = map.sample_with_pdf(v);
                let pc_e = cosine(we);
                let mut f = 0.0;
                if pc > 0.0 {
                    f += power_heuristic(1, pc, 1, pe_c) as f64 * radiance(wc) * wc.z as f64
                        / pc as f64;
                }
                if we.z > 0.0 && pe > 0.0 {
                    f += power_heuristic(1, pe, 1, pc_e) as f64 * radiance(we) * we.z as f64
                        / pe as f64;
                }
                f
            }),
        ),
    ];
    println!(
        "E(+z) = ∫ L cos θ dω, closed form (a sum over the pixels): {exact:.4}; {n} estimates each:"
    );
    let mut ok = report.as_ref().is_none_or(|r| r.passed());
    for e in &estimates {
        let se = (e.variance_per_direction / e.directions as f64 / n as f64).sqrt();
        let z = (e.mean - exact) / se;
        // |z| ≤ 4.0: three estimators at a family-wise 0.02 %. A 1 % bias is ≥ 6.8 SE for
        // the map and MIS estimators (SE ≤ 0.15 %); the cosine-weighted one, whose SE is
        // 3 % (it finds the sun by chance), only sees a bias of ≥ 15 %.
        ok &= z.is_finite() && z.abs() <= 4.0;
        println!(
            "  {:<16} {:.4} ± {se:.4} ({z:+.1} SE), variance × directions per estimate {:.3e}{}",
            e.name,
            e.mean,
            e.variance_per_direction,
            if e.directions == 1 && e.name.starts_with("cosine") {
                String::new()
            } else {
                format!(
                    " ({:.0}× less than cosine-weighted)",
                    estimates[0].variance_per_direction / e.variance_per_direction
                )
            }
        );
    }

    let mut rng = Pcg64::seed_from_u64(2);
    let samples: Vec<Vec3> = (0..2048)
        .map(|_| map.sample(Vec2::new(rng.random(), rng.random())))
        .collect();
    let in_sun = samples
        .iter()
        .filter(|&&d| {
            let (x, y) = map.pixel(d);
            l[y * w + x] > sun_level
        })
        .count();
    println!(
        "Of 2048 samples drawn, {in_sun} ({:.0} %) are in the sun (binomial SE {:.1} %).",
        100.0 * in_sun as f64 / 2048.0,
        100.0 * (sun_share * (1.0 - sun_share) / 2048.0).sqrt()
    );
    let share = in_sun as f64 / samples.len() as f64;
    // The figure shows the map averaged down to at most 256 × 128 (block means).
    let f = (w / 256).max(h / 128).max(1);
    let (vw, vh) = (w / f, h / f);
    let view: Vec<f32> = (0..vw * vh)
        .map(|k| {
            let (x, y) = (k % vw * f, k / vw * f);
            (0..f * f)
                .map(|j| l[(y + j / f) * w + x + j % f])
                .sum::<f32>()
                / (f * f) as f32
        })
        .collect();
    let title = if file.is_some() {
        "the sky's brightest pixels saturate".to_string()
    } else {
        format!("the sun, {SUN_GAIN}× the sky at 30° elevation, saturates")
    };
    figure!(dir, "environment", (1000, 1140), |root| {
        draw(
            &root,
            &map,
            (&view, vw, vh),
            sun_level,
            &title,
            &samples,
            share,
        )
    });
    if !ok {
        return Err("a check or an estimate did not come out as expected (see above)".into());
    }
    Ok(())
}

/// `(azimuth°, elevation°)` of a direction: the lat-long image's own axes.
fn image_coords(w: Vec3) -> (f64, f64) {
    let phi = (w.y as f64).atan2(w.x as f64).rem_euclid(2.0 * PI);
    (
        phi.to_degrees(),
        (w.z as f64).clamp(-1.0, 1.0).asin().to_degrees(),
    )
}

/// The three panels, from `view`, the map's luminance at `vw × vh` (block means), pixels
/// above `sun_level` saturating.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &EnvironmentMap,
    (l, vw, vh): (&[f32], usize, usize),
    sun_level: f32,
    sun_title: &str,
    samples: &[Vec3],
    in_sun: f64,
) -> common::Result
where
    DB::ErrorType: 'static,
{
    let panels = root.split_evenly((3, 1));
    // Samples per unit of image area: pdf × dω/d(image area) = pdf · 2π² sin θ. It is
    // what the dots follow; the pdf itself is proportional to the map.
    let per_area: Vec<f64> = (0..vw * vh)
        .map(|k| {
            let y = k / vw;
            let sin = (PI * (y as f64 + 0.5) / vh as f64).sin();
            l[k] as f64 / map.integral() * 2.0 * PI * PI * sin
        })
        .collect();
    let lum: Vec<f64> = l.iter().map(|&v| v as f64).collect();
    let titles = [
        format!("The map: luminance L (row 0 is the +z pole; {sun_title})"),
        format!(
            "{} samples: density per solid angle L/Φ, constant on each pixel ({:.0} % in the sun)",
            samples.len(),
            100.0 * in_sun
        ),
        "Samples per unit of image area, L/Φ · 2π² sin θ: why the dots thin out towards the poles"
            .to_string(),
    ];
    for (p, panel) in panels.iter().enumerate() {
        let values = if p == 2 { &per_area } else { &lum };
        // A linear scale up to the brightest sky pixel: the sun saturates, the sky's
        // gradient (and in the last panel the sin θ) stays visible.
        let cap = (0..vw * vh)
            .filter(|&k| l[k] <= sun_level)
            .map(|k| values[k])
            .fold(0.0, f64::max)
            .max(1e-30);
        // The page shows this figure 750 px wide: every text 11.5 px or more there.
        let font = common::min_font(1000);
        let (w, _) = panel.dim_in_pixel();
        let (panel, bar) = panel.split_horizontally(w as i32 - 4 * font as i32);
        if p != 1 {
            common::colour_bar(&bar, 0.0, cap, &|t| common::sequential(t), font)?;
        }
        let mut chart = ChartBuilder::on(&panel)
            .caption(&titles[p], ("sans-serif", font))
            .margin(10)
            .x_label_area_size(2 * font + 14)
            .y_label_area_size(3 * font)
            .build_cartesian_2d(0.0..360.0, -90.0..90.0)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("azimuth φ (°)")
            .y_desc("elevation (°)")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .label_style(("sans-serif", font))
            .axis_desc_style(("sans-serif", font))
            .draw()?;
        chart.draw_series((0..vw * vh).map(|k| {
            let (x, y) = (k % vw, k / vw);
            let t = (values[k] / cap).min(1.0);
            // The samples' panel shows the map faintly, in grey, under the dots.
            let colour = if p == 1 {
                let g = (235.0 - 60.0 * t) as u8;
                RGBColor(g, g, g)
            } else {
                common::sequential(t)
            };
            let (x0, x1) = (
                360.0 * x as f64 / vw as f64,
                360.0 * (x + 1) as f64 / vw as f64,
            );
            let (e0, e1) = (
                90.0 - 180.0 * y as f64 / vh as f64,
                90.0 - 180.0 * (y + 1) as f64 / vh as f64,
            );
            Rectangle::new([(x0, e0), (x1, e1)], colour.filled())
        }))?;
        if p == 1 {
            chart.draw_series(
                samples
                    .iter()
                    .map(|&w| Circle::new(image_coords(w), 2, common::palette(1).filled())),
            )?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sky written as a Radiance .hdr by the `image` crate reads back as the map's
    /// luminance: RGBE keeps 8 bits of mantissa per channel, so each value within 2⁻⁷ of
    /// itself relatively (2⁻⁸ of rounding, for the channel that sets the shared exponent;
    /// the others lose at most as much in absolute terms, here ≤ 1/4 of that one).
    #[test]
    fn a_sky_file_loads_as_its_luminance() {
        let (w, h) = (64u32, 32u32);
        let rgb: Vec<[f32; 3]> = (0..w * h)
            .map(|k| {
                let (x, y) = (k % w, k / w);
                [
                    1.0 + x as f32 / 8.0,
                    0.5 + y as f32 / 16.0,
                    2.0 + ((x + y) % 5) as f32,
                ]
            })
            .collect();
        let img = image::Rgb32FImage::from_fn(w, h, |x, y| image::Rgb(rgb[(y * w + x) as usize]));
        let path = std::env::temp_dir().join(format!("pathmath-sky-{}.hdr", std::process::id()));
        image::DynamicImage::ImageRgb32F(img).save(&path).unwrap();
        let (l, lw, lh) = load_map(&path).unwrap();
        std::fs::remove_file(&path).ok();
        assert_eq!((lw, lh), (w as usize, h as usize));
        for (k, c) in rgb.iter().enumerate() {
            let want = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
            assert!(
                l[k].is_finite() && (l[k] - want).abs() <= want / 128.0,
                "pixel {k}: {} vs {want}",
                l[k]
            );
        }
        let map = EnvironmentMap::new(&l, lw, lh).unwrap();
        let report = testing::verify(&map, &Checks::default());
        assert!(report.passed(), "{report}");
        assert!(load_map(std::path::Path::new("/nonexistent/sky.hdr")).is_err());
    }
}
