//! §1.4 — Importance sampling: a gallery of every warp (1024 points each), all five
//! checks of `pathmath::testing` run on each and printed, an observed-vs-pdf heatmap for
//! a correct warp and for a wrong one (the harness's failure picture), and the notes'
//! lesson: estimating E = ∫ L cos θ dω with uniform vs cosine-weighted directions.
//!
//! `cargo run --release --example sampling [OUT_DIR]` writes `sampling_gallery`,
//! `sampling_heatmap` and `sampling_variance` (PNG and SVG).

mod common;

use std::f64::consts::PI;

use glam::{Vec2, Vec3};
use pathmath::sampling::*;
use pathmath::testing::wrong::CosineWithUniformPdf;
use pathmath::testing::{self, Checks, ChiSquareConfig, ChiSquareReport, DomainPoint};
use plotters::coord::Shift;
use plotters::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// How a gallery panel shows a point: planar points as they are, directions by the
/// Lambert azimuthal equal-area projection about +z (`(x, y) √(2/(1 + z))`, the whole
/// sphere onto the disk of radius 2), which keeps equal solid angles equal in area: a
/// uniform density looks uniform.
fn project(p: Vec3, planar: bool) -> (f64, f64) {
    if planar {
        return (p.x as f64, p.y as f64);
    }
    let k = (2.0 / (1.0 + p.z as f64).max(1e-12)).sqrt();
    (p.x as f64 * k, p.y as f64 * k)
}

struct Panel {
    name: String,
    points: Vec<(f64, f64)>,
    /// Plot range (square, centred for directions).
    range: (f64, f64),
    /// A reference outline: the domain's boundary.
    outline: Vec<Vec<(f64, f64)>>,
}

fn circle(r: f64) -> Vec<(f64, f64)> {
    (0..=128)
        .map(|i| (i as f64 / 128.0 * 2.0 * PI).sin_cos())
        .map(|(s, c)| (r * c, r * s))
        .collect()
}

/// 1024 points of `warp` from a 32 × 32 jittered grid (stratified, so that structure in
/// the picture is the warp's, not the generator's clumping).
fn panel<W: Warp>(name: &str, warp: &W, planar: bool, rng: &mut Pcg64) -> Panel
where
    W::Point: DomainPoint,
{
    let points = (0..1024)
        .map(|k| {
            Vec2::new(
                ((k / 32) as f32 + rng.random::<f32>()) / 32.0,
                ((k % 32) as f32 + rng.random::<f32>()) / 32.0,
            )
        })
        .map(|u| project(warp.sample(u).to_vec3(), planar))
        .collect();
    let (range, outline) = match warp.domain() {
        Domain::Square => (
            (0.0, 1.0),
            vec![vec![
                (0.0, 0.0),
                (1.0, 0.0),
                (1.0, 1.0),
                (0.0, 1.0),
                (0.0, 0.0),
            ]],
        ),
        Domain::Disk => ((-1.05, 1.05), vec![circle(1.0)]),
        Domain::Triangle => (
            (0.0, 1.0),
            vec![vec![(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.0, 0.0)]],
        ),
        // A rectangle inside the unit square (a window of a table) is drawn in the square.
        Domain::Rectangle { min, max } => {
            let (a, b) = ((min.x as f64, min.y as f64), (max.x as f64, max.y as f64));
            let inside = a.0.min(a.1) >= 0.0 && b.0.max(b.1) <= 1.0;
            let range = if inside {
                (0.0, 1.0)
            } else {
                (a.0.min(a.1), b.0.max(b.1))
            };
            (range, vec![vec![a, (b.0, a.1), b, (a.0, b.1), a]])
        }
        // The equator projects to radius √2, the far pole to 2.
        // Directions (the sphere, caps, lat-long maps; `Domain` is non-exhaustive, and a
        // domain added later is most likely one of directions too).
        _ => ((-2.05, 2.05), vec![circle(2.0), circle(2f64.sqrt())]),
    };
    Panel {
        name: name.into(),
        points,
        range,
        outline,
    }
}

/// A 1-D shape lifted to the plane, `(x, u₁)`, drawn with its interval squeezed onto
/// [0, 1] so that the panel is square (the picture only).
struct Squeezed<W>(W);
impl<W: Warp<Point = Vec2>> Warp for Squeezed<W> {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        let (lo, hi) = self.bounds();
        let p = self.0.sample(u);
        Vec2::new((p.x - lo) / (hi - lo), p.y)
    }
    fn pdf(&self, _: Vec2) -> f32 {
        unreachable!("drawn only")
    }
    fn invert(&self, _: Vec2) -> Option<Vec2> {
        None
    }
    fn domain(&self) -> Domain {
        Domain::Square
    }
}
impl<W: Warp<Point = Vec2>> Squeezed<W> {
    /// The interval the panel shows: the domain's, cut to where the samples of the
    /// gallery's 1024 points fall (the domain holds every f32 sample, far into the tails).
    fn bounds(&self) -> (f32, f32) {
        match self.0.domain() {
            Domain::Rectangle { min, max } => {
                let (lo, hi) = (
                    self.0.sample(Vec2::new(0.0005, 0.5)).x,
                    self.0.sample(Vec2::new(0.9995, 0.5)).x,
                );
                (lo.min(hi).max(min.x), lo.max(hi).min(max.x))
            }
            _ => (0.0, 1.0),
        }
    }
}

/// Resampled importance sampling from M uniform candidates towards `p̂ = 0.05 + x²` on
/// the square (tests/reservoir.rs's), drawn only: its candidates come from a generator
/// seeded by `u`. M = 1 is the source; by 32 the points follow p̂.
struct Ris(usize);
impl Warp for Ris {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        let mut rng = Pcg64::seed_from_u64(((u.x.to_bits() as u64) << 32) | u.y.to_bits() as u64);
        let draws: Vec<(Vec2, f32)> = (0..self.0)
            .map(|_| (Vec2::new(rng.random(), rng.random()), rng.random()))
            .collect();
        resample(
            &UnitSquare,
            |p: Vec2| 0.05 + p.x * p.x,
            draws.iter().map(|d| d.0),
            draws.iter().map(|d| d.1),
        )
        .map_or(u, |s| s.point)
    }
    fn pdf(&self, _: Vec2) -> f32 {
        unreachable!("drawn only")
    }
    fn invert(&self, _: Vec2) -> Option<Vec2> {
        None
    }
    fn domain(&self) -> Domain {
        Domain::Square
    }
}

/// The uniform source of [`Ris`].
struct UnitSquare;
impl Warp for UnitSquare {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        u
    }
    fn pdf(&self, _: Vec2) -> f32 {
        1.0
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        Some(p)
    }
    fn domain(&self) -> Domain {
        Domain::Square
    }
}

/// Barycentrics drawn as the point `b0 (1, 0) + b1 (0, 1)` of the reference triangle.
struct TriangleInPlane;
impl Warp for TriangleInPlane {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        let b = uniform_triangle(u);
        Vec2::new(b.x, b.y)
    }
    fn pdf(&self, p: Vec2) -> f32 {
        if p.min_element() >= 0.0 && p.x + p.y <= 1.0 {
            2.0
        } else {
            0.0
        }
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        Some(invert_uniform_triangle(Vec3::new(
            p.x,
            p.y,
            1.0 - p.x - p.y,
        )))
    }
    fn domain(&self) -> Domain {
        Domain::Triangle
    }
}

/// Every check of `testing::verify` with the crate's defaults, one line (the whole
/// report when something fails).
fn check<W: Warp>(name: &str, warp: &W, seed: u64, tests: usize) -> bool
where
    W::Point: DomainPoint,
{
    check_with(name, warp, Checks::default().seed(seed).tests(tests))
}

/// [`check`] with the given checks.
fn check_with<W: Warp>(name: &str, warp: &W, checks: Checks) -> bool
where
    W::Point: DomainPoint,
{
    let v = testing::verify(warp, &checks);
    println!(
        "{name:<28} ∫pdf {:.5}  χ² p = {:<9.3e} round trip {:.1e}  |J|·pdf−1 {:.1e}  {}",
        v.normalisation.integral,
        v.chi_square.p_value,
        v.round_trip.as_ref().map_or(0.0, |r| r.max_error),
        v.jacobian.as_ref().map_or(0.0, |j| j.max_error),
        if v.passed() { "PASS" } else { "FAIL" }
    );
    if !v.passed() {
        println!("{v}");
    }
    v.passed()
}

fn sky() -> Vec<f32> {
    (0..32 * 16)
        .map(|k| {
            let (x, y) = ((k % 32) as f32 / 32.0, (k / 32) as f32 / 16.0);
            0.1 + (1.0 - y) * 0.5 + 8.0 * (-((x - 0.7).powi(2) + (y - 0.25).powi(2)) * 150.0).exp()
        })
        .collect()
}

fn main() -> common::Result {
    common::register_font();
    let dir = common::out_dir()?;
    let mut rng = Pcg64::seed_from_u64(14);

    let wo = Vec3::new(1.2f32.sin(), 0.0, 1.2f32.cos());
    let ggx = TrowbridgeReitz::new(0.3);
    let tri = SphericalTriangle::new(
        Vec3::new(0.9, -0.2, 0.4),
        Vec3::new(-0.1, 0.8, 0.5),
        Vec3::new(-0.4, -0.5, 0.8),
    )
    .ok_or("degenerate triangle")?;
    let env = Distribution2D::new(&sky(), 32, 16)?;

    // The gallery, and every check on every warp shown in it.
    println!(
        "Every check per warp (testing::verify, defaults: 10⁶-sample chi-square, Šidák over 27 tests):"
    );
    let t = 27;
    let mut all = true;
    all &= check("disk, polar", &UniformDiskPolar, 1, t);
    all &= check("disk, concentric", &UniformDiskConcentric, 2, t);
    all &= check("triangle (barycentric)", &UniformTriangle, 3, t);
    all &= check("environment map (2-D table)", &env, 4, t);
    all &= check("sphere", &UniformSphere, 5, t);
    all &= check("hemisphere", &UniformHemisphere, 6, t);
    all &= check("cosine hemisphere", &CosineHemisphere, 7, t);
    all &= check("cone θmax = 0.5", &UniformCone::from_angle(0.5), 8, t);
    // A power-cosine lobe is truly 0 at its rim, where the square's edge goes: no positivity check.
    all &= check_with(
        "power cosine n = 20",
        &PowerCosine::new(20.0),
        Checks::default().seed(9).tests(t).zero_density_allowed(),
    );
    all &= check(
        "GGX visible normals",
        &VisibleNormals {
            distribution: ggx,
            wo,
        },
        10,
        t,
    );
    all &= check(
        "GGX reflection",
        &VisibleReflection {
            distribution: ggx,
            wo,
        },
        11,
        t,
    );
    all &= check("spherical triangle (Arvo)", &tri, 12, t);
    all &= check(
        "Henyey–Greenstein g = 0.6",
        &HenyeyGreenstein::new(0.6)?,
        14,
        t,
    );
    all &= check(
        "Henyey–Greenstein g = −0.3",
        &HenyeyGreenstein::new(-0.3)?,
        15,
        t,
    );
    all &= check(
        "von Mises–Fisher κ = 20",
        &VonMisesFisher::new(20.0)?,
        16,
        t,
    );
    all &= check(
        "Beckmann normals α = 0.3",
        &BeckmannNormals::new(0.3)?,
        17,
        t,
    );
    let (tent, gauss) = (
        PixelFilter::tent(Vec2::splat(1.5))?,
        PixelFilter::gaussian(0.5, Vec2::splat(1.5))?,
    );
    let linear = Linear::new(0.2, 5.0)?;
    all &= check("Box–Muller pair", &TwoNormal, 18, t);
    // The tent is truly 0 at its edges, where the square's edge goes: no positivity check.
    all &= check_with(
        "tent filter r = 1.5",
        &tent,
        Checks::default().seed(19).tests(t).zero_density_allowed(),
    );
    all &= check("Gaussian filter σ = 0.5, r = 1.5", &gauss, 20, t);
    all &= check("linear a = 0.2, b = 5", &linear, 21, t);
    let bilinear = Bilinear::new([0.0, 1.0, 2.0, 4.0])?;
    let (exponential, normal) = (Exponential::new(0.5)?, Normal::new(0.0, 1.0)?);
    let logistic = Logistic::new(0.3, -std::f32::consts::PI, std::f32::consts::PI)?;
    // The bilinear density is truly 0 at its zero corner's edges: no positivity check.
    all &= check_with(
        "bilinear (0, 1, 2, 4)",
        &bilinear,
        Checks::default().seed(22).tests(t).zero_density_allowed(),
    );
    all &= check("exponential a = 0.5", &exponential, 23, t);
    all &= check("logistic s = 0.3 on [−π, π]", &logistic, 24, t);
    all &= check("normal (inverse CDF)", &normal, 25, t);
    let windowed = WindowedDistribution2D::new(&sky(), 32, 16)?;
    let (wa, wb) = (Vec2::new(0.5, 0.1), Vec2::new(0.9, 0.6));
    let mitchell = TabulatedFilter::new(
        |p: Vec2| {
            mitchell_netravali(p.x, 1.0 / 3.0, 1.0 / 3.0)
                * mitchell_netravali(p.y, 1.0 / 3.0, 1.0 / 3.0)
        },
        Vec2::splat(2.0),
        (48, 48),
    )?;
    // A window of the sky table: its cells' edges are not on the harness's grid, so each
    // χ² cell's expected count is integrated on 48 sub-cells per axis (see tests/windowed.rs).
    all &= check_with(
        "sky table, window [0.5, 0.9] × [0.1, 0.6]",
        &windowed.window(wa, wb),
        Checks::default()
            .seed(26)
            .tests(t)
            .not_invertible()
            .zero_density_allowed()
            .sub(48),
    );
    all &= check("tabulated Mitchell filter", &mitchell, 27, t);
    let wrong = check("cosine samples, uniform pdf", &CosineWithUniformPdf, 13, t);
    println!(
        "→ every warp passes: {all}; the deliberately wrong one fails: {}",
        !wrong
    );

    // The first gallery: the warps of the chapter's table, in its order.
    let panels = vec![
        panel("disk, polar", &UniformDiskPolar, true, &mut rng),
        panel("disk, concentric", &UniformDiskConcentric, true, &mut rng),
        panel("triangle", &TriangleInPlane, true, &mut rng),
        panel("2-D table (sky)", &env, true, &mut rng),
        panel("sphere", &UniformSphere, false, &mut rng),
        panel("hemisphere", &UniformHemisphere, false, &mut rng),
        panel("cosine hemisphere", &CosineHemisphere, false, &mut rng),
        panel(
            "cone θmax = 0.5",
            &UniformCone::from_angle(0.5),
            false,
            &mut rng,
        ),
        panel(
            "power cosine n = 20",
            &PowerCosine::new(20.0),
            false,
            &mut rng,
        ),
        panel("spherical triangle", &tri, false, &mut rng),
    ];
    figure!(dir, "sampling_gallery", (1200, 960), |root| {
        gallery(
            &root,
            "1024 points of each warp (directions: equal-area projection about +z)",
            (3, 4),
            &panels,
        )
    });
    // The second: the warps of the chapter's "Going deeper", in the caption's order.
    let more = vec![
        panel(
            "GGX normals α = 0.3",
            &VisibleNormals {
                distribution: ggx,
                wo,
            },
            false,
            &mut rng,
        ),
        panel(
            "GGX reflection α = 0.3",
            &VisibleReflection {
                distribution: ggx,
                wo,
            },
            false,
            &mut rng,
        ),
        panel(
            "Beckmann α = 0.3",
            &BeckmannNormals::new(0.3)?,
            false,
            &mut rng,
        ),
        panel("vMF κ = 20", &VonMisesFisher::new(20.0)?, false, &mut rng),
        panel("HG g = 0.6", &HenyeyGreenstein::new(0.6)?, false, &mut rng),
        panel(
            "HG g = −0.3",
            &HenyeyGreenstein::new(-0.3)?,
            false,
            &mut rng,
        ),
        panel("Box–Muller pair", &TwoNormal, true, &mut rng),
        panel("tent r = 1.5", &tent, true, &mut rng),
        panel("Gaussian σ = 0.5", &gauss, true, &mut rng),
        panel("Mitchell (table)", &mitchell, true, &mut rng),
        panel("bilinear", &bilinear, true, &mut rng),
        panel("linear (x, u₁)", &linear, true, &mut rng),
        panel(
            "exponential (x, u₁)",
            &Squeezed(exponential),
            true,
            &mut rng,
        ),
        panel("logistic (x, u₁)", &Squeezed(logistic), true, &mut rng),
        panel("normal (x, u₁)", &Squeezed(normal), true, &mut rng),
        panel("sky in a window", &windowed.window(wa, wb), true, &mut rng),
        panel("RIS, M = 1", &Ris(1), true, &mut rng),
        panel("RIS, M = 32", &Ris(32), true, &mut rng),
    ];
    figure!(dir, "sampling_gallery_more", (1200, 1560), |root| {
        gallery(
            &root,
            "1024 points of each warp of \"Going deeper\"",
            (5, 4),
            &more,
        )
    });

    // Heatmaps: observed vs expected counts in the harness's own cells.
    let good = testing::chi_square(
        &CosineHemisphere,
        &ChiSquareConfig {
            resolution: 24,
            ..ChiSquareConfig::default()
        },
    );
    let bad = testing::chi_square(
        &CosineWithUniformPdf,
        &ChiSquareConfig {
            resolution: 24,
            ..ChiSquareConfig::default()
        },
    );
    println!("heatmap: cosine hemisphere {good}\n         cosine samples, uniform pdf {bad}");
    figure!(dir, "sampling_heatmap", (1200, 900), |root| {
        heatmaps(
            &root,
            &[
                ("cosine hemisphere", &good),
                ("cosine samples, uniform pdf", &bad),
            ],
        )
    });

    // The notes' lesson: E = ∫ L cos θ dω with L = 1 (E = π), and with a sky L(ω) = 1 + 2 z²
    // (E = π + 2·2π∫z³dz = π + π = 2π).
    let n = 100_000;
    let lights: [(&str, fn(Vec3) -> f64, f64); 2] = [
        ("L = 1", |_| 1.0, PI),
        (
            "L = 1 + 2cos²θ",
            |w| 1.0 + 2.0 * (w.z as f64).powi(2),
            2.0 * PI,
        ),
    ];
    let mut bars = Vec::new();
    // Its own generator: the picture does not move when the gallery grows.
    let mut rng = Pcg64::seed_from_u64(15);
    println!("E = ∫ L cos θ dω from {n} directions:");
    for (name, l, exact) in lights {
        for (strategy, cosine) in [("uniform", false), ("cosine", true)] {
            let (mut s, mut s2) = (0.0f64, 0.0f64);
            for _ in 0..n {
                let u = Vec2::new(rng.random(), rng.random());
                let (w, p) = if cosine {
                    let w = cosine_hemisphere(u);
                    (w, cosine_hemisphere_pdf(w.z) as f64)
                } else {
                    (uniform_hemisphere(u), uniform_hemisphere_pdf() as f64)
                };
                let f = if p > 0.0 { l(w) * w.z as f64 / p } else { 0.0 };
                s += f;
                s2 += f * f;
            }
            let mean = s / n as f64;
            let var = (s2 / n as f64 - mean * mean).max(0.0) * n as f64 / (n - 1) as f64;
            println!(
                "  {name:<16} {strategy:<8} mean {mean:.5} (exact {exact:.5}), variance per sample {var:.5}, std error {:.1e}",
                (var / n as f64).sqrt()
            );
            bars.push((format!("{name}, {strategy}"), var));
        }
    }
    // Uniform, L = 1: f/p = 2π cos θ with cos θ uniform on [0, 1]: variance 4π²/12 = π²/3.
    println!(
        "  exact variance, uniform, L = 1: π²/3 = {:.5}; cosine, L = 1: 0 (f/p = π for every direction)",
        PI * PI / 3.0
    );
    figure!(dir, "sampling_variance", (900, 500), |root| {
        variance_bars(&root, &bars)
    });
    if !all || wrong {
        return Err("a check did not come out as expected (see above)".into());
    }
    Ok(())
}

/// Panels on a grid of `(rows, columns)`; a 1200-px-wide figure shown at the book's
/// 750 px needs fonts of ≥ 18 px for 11 px on the page.
fn gallery<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    grid: (usize, usize),
    panels: &[Panel],
) -> common::Result
where
    DB::ErrorType: 'static,
{
    let root = root.titled(title, ("sans-serif", common::min_font(1200) + 4))?;
    for (area, p) in root.split_evenly(grid).iter().zip(panels) {
        let mut chart = ChartBuilder::on(area)
            .caption(&p.name, ("sans-serif", common::min_font(1200) + 1))
            .margin(6)
            .build_cartesian_2d(p.range.0..p.range.1, p.range.0..p.range.1)?;
        for o in &p.outline {
            chart.draw_series(LineSeries::new(o.clone(), BLACK.mix(0.35)))?;
        }
        chart.draw_series(
            p.points
                .iter()
                .map(|&q| Circle::new(q, 1, common::palette(0).filled())),
        )?;
    }
    Ok(())
}

/// A blue–white–red colour for a signed value in [−1, 1].
fn diverging(t: f64) -> RGBColor {
    let t = t.clamp(-1.0, 1.0);
    let w = |c: f64| (255.0 * c) as u8;
    if t >= 0.0 {
        RGBColor(255, w(1.0 - t), w(1.0 - t))
    } else {
        RGBColor(w(1.0 + t), w(1.0 + t), 255)
    }
}

fn heatmaps<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    reports: &[(&str, &ChiSquareReport)],
) -> common::Result
where
    DB::ErrorType: 'static,
{
    // Shown 750 px wide in the book: every text 11.5 px or more there.
    let font = common::min_font(1200);
    let root = root.titled(
        "χ² cells: observed and expected samples per cell, and (obs − exp)/√exp",
        ("sans-serif", font + 4),
    )?;
    let bands = root.split_evenly((reports.len(), 1));
    for (r, (name, rep)) in reports.iter().enumerate() {
        let band = bands[r].titled(name, ("sans-serif", font + 4))?;
        let cells = band.split_evenly((1, 3));
        let n = rep.resolution;
        let max = rep
            .observed
            .iter()
            .chain(&rep.expected)
            .cloned()
            .fold(0.0, f64::max)
            .max(1.0);
        for (c, kind) in ["observed", "expected", "residual"].iter().enumerate() {
            let title = format!(
                "{kind}{}",
                if c == 2 {
                    format!(", p = {:.0e}", rep.p_value)
                } else {
                    String::new()
                }
            );
            // The panel, and at its right a colour bar: counts per cell, or the residual
            // in standard deviations (±5 saturates).
            let (w, _) = cells[c].dim_in_pixel();
            let (panel, bar) = cells[c].split_horizontally(w as i32 - 4 * font as i32);
            if c < 2 {
                common::colour_bar(&bar, 0.0, max, &|t| common::sequential(t), font)?;
            } else {
                common::colour_bar(&bar, -5.0, 5.0, &|t| diverging(2.0 * t - 1.0), font)?;
            }
            let mut chart = ChartBuilder::on(&panel)
                .caption(title, ("sans-serif", font + 2))
                .margin(8)
                .x_label_area_size(2 * font + 14)
                .y_label_area_size(3 * font)
                .build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("φ / 2π")
                .y_desc("1 − cos θ")
                .label_style(("sans-serif", font))
                .axis_desc_style(("sans-serif", font))
                .x_labels(3)
                .y_labels(3)
                .draw()?;
            chart.draw_series((0..n * n).map(|k| {
                let (i, j) = (k / n, k % n);
                let (o, e) = (rep.observed[k], rep.expected[k]);
                let colour = match c {
                    0 => common::sequential(o / max),
                    1 => common::sequential(e / max),
                    // ±5σ saturates.
                    _ => diverging(if e > 0.0 {
                        (o - e) / e.sqrt() / 5.0
                    } else {
                        0.0
                    }),
                };
                let (x0, y0) = (j as f64 / n as f64, i as f64 / n as f64);
                Rectangle::new(
                    [(x0, y0), (x0 + 1.0 / n as f64, y0 + 1.0 / n as f64)],
                    colour.filled(),
                )
            }))?;
        }
    }
    Ok(())
}

fn variance_bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    bars: &[(String, f64)],
) -> common::Result
where
    DB::ErrorType: 'static,
{
    let top = bars.iter().map(|b| b.1).fold(0.0, f64::max) * 1.15;
    let mut chart = ChartBuilder::on(root)
        .caption(
            "Variance per sample of f/p, E = ∫ L cos θ dω (blue: uniform, green: cosine)",
            ("sans-serif", common::min_font(900) + 2),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((0..bars.len() - 1).into_segmented(), 0.0..top)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(bars.len())
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) => bars.get(*i).map_or(String::new(), |b| b.0.clone()),
            _ => String::new(),
        })
        .y_desc("variance")
        .label_style(("sans-serif", common::min_font(900)))
        .draw()?;
    for cosine in [false, true] {
        let style = common::palette(if cosine { 2 } else { 0 }).filled();
        let data = bars
            .iter()
            .enumerate()
            .filter(|(_, b)| b.0.ends_with("cosine") == cosine)
            .map(|(i, b)| (i, b.1));
        chart.draw_series(
            Histogram::vertical(&chart)
                .margin(30)
                .style(style)
                .data(data),
        )?;
    }
    chart.draw_series(bars.iter().enumerate().map(|(i, b)| {
        Text::new(
            format!("{:.3}", b.1),
            (SegmentValue::CenterOf(i), b.1 + top * 0.04),
            ("sans-serif", common::min_font(900)),
        )
    }))?;
    Ok(())
}
