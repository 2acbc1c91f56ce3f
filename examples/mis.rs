//! §1.4 — Multiple importance sampling on direct lighting: a glossy lobe times a small
//! bright light, estimated by sampling the lobe, the light, and both with the balance and
//! power heuristics, over lobes from rough to sharp and lights from large to tiny (the
//! hemispherical version of Veach's four plates and four lights).
//!
//! `cargo run --release --example mis [OUT_DIR]` prints the variance table and writes
//! `mis_slice.{png,svg}` (integrand, pdfs and weights along the great circle through the
//! lobe and the light) and `mis_variance.{png,svg}`.

mod common;

use glam::{Vec2, Vec3};
use pathmath::estimate::Estimate;
use pathmath::mis::{Heuristic, multi_sample};
use pathmath::sampling::{Oriented, PowerCosine, UniformCone, Warp};
use plotters::coord::Shift;
use plotters::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// One direct-lighting integral: a Phong-like lobe `(n + 1)/(2π) cosⁿα` about `lobe_axis`
/// times a spherical light of angular radius `light_angle` about `light_axis` whose
/// radiance is chosen so that its power is 1 (`L = 1/Ω`), times cos θ at the surface.
struct Scene {
    lobe: Oriented<PowerCosine>,
    light: Oriented<UniformCone>,
    radiance: f64,
}

impl Scene {
    fn new(exponent: f32, light_angle: f32) -> Scene {
        // Lobe about the mirror direction of a view at 40°, the light 1° away from it, so
        // that the two overlap for every lobe and light size below.
        let lobe_axis = Vec3::new(40f32.to_radians().sin(), 0.0, 40f32.to_radians().cos());
        let light_axis = Vec3::new(41f32.to_radians().sin(), 0.0, 41f32.to_radians().cos());
        let light = UniformCone::from_angle(light_angle);
        Scene {
            lobe: Oriented::new(PowerCosine::new(exponent), lobe_axis),
            radiance: 1.0 / light.solid_angle() as f64,
            light: Oriented::new(light, light_axis),
        }
    }

    /// `f(ω) = L(ω) · lobe(ω) · max(0, cos θ)`.
    fn f(&self, w: Vec3) -> f64 {
        if self.light.pdf(w) > 0.0 {
            self.radiance * self.lobe.pdf(w) as f64 * w.z.max(0.0) as f64
        } else {
            0.0
        }
    }
}

const STRATEGIES: [(&str, Heuristic, [u32; 2]); 4] = [
    ("lobe only", Heuristic::Balance, [2, 0]),
    ("light only", Heuristic::Balance, [0, 2]),
    ("balance", Heuristic::Balance, [1, 1]),
    ("power", Heuristic::Power(2.0), [1, 1]),
];

fn estimate(scene: &Scene, h: Heuristic, counts: [u32; 2], rng: &mut Pcg64) -> Estimate {
    let strategies: [&dyn Warp<Point = Vec3>; 2] = [&scene.lobe, &scene.light];
    multi_sample(
        &strategies,
        &counts,
        h,
        |w| scene.f(w),
        200_000,
        || Vec2::new(rng.random(), rng.random()),
    )
}

fn main() -> common::Result {
    common::register_font();
    let dir = common::out_dir()?;
    let mut rng = Pcg64::seed_from_u64(95);

    let exponents = [10.0f32, 100.0, 1000.0, 10000.0];
    let lights = [0.3f32, 0.1, 0.03, 0.01];
    println!(
        "Variance of one estimate (2 samples: 2 from one strategy, or 1 + 1 with MIS), 2·10⁵ estimates each;"
    );
    println!(
        "the light has power 1, so every mean is the lobe's average over the light's cone times cos θ.\n"
    );
    println!(
        "{:>8} {:>7} | {:>12} {:>12} {:>12} {:>12} | {:<10} {:>6}",
        "lobe n", "light", "lobe only", "light only", "balance", "power", "best", "pow/bal"
    );
    let mut rows = Vec::new();
    let (mut power_wins, mut dominant_ratios, mut bound_holds) = (0, Vec::new(), true);
    for &n in &exponents {
        for &a in &lights {
            let scene = Scene::new(n, a);
            let e: Vec<Estimate> = STRATEGIES
                .iter()
                .map(|(_, h, c)| estimate(&scene, *h, *c, &mut rng))
                .collect();
            // Every strategy is unbiased: the four means agree within their errors.
            let worst = e
                .iter()
                .map(|x| {
                    ((x.mean - e[2].mean)
                        / (x.standard_error.powi(2) + e[2].standard_error.powi(2)).sqrt())
                    .abs()
                })
                .fold(0.0, f64::max);
            let best = (0..4)
                .min_by(|&i, &j| e[i].variance.total_cmp(&e[j].variance))
                .unwrap_or(0);
            let ratio = e[3].variance / e[2].variance;
            let single = (e[0].variance / e[1].variance).max(e[1].variance / e[0].variance);
            if ratio < 1.0 {
                power_wins += 1;
            }
            if single >= 100.0 {
                dominant_ratios.push(ratio);
            }
            // Veach's Theorem 9.2 with counts (1, 1): balance ≤ any weighting + μ²/2; the
            // weighting "trust only strategy k" has the variance of ONE sample of k, twice
            // the 2-sample variance in the table.
            let mu = e[2].mean;
            let bound = 2.0 * e[0].variance.min(e[1].variance) + 0.5 * mu * mu;
            bound_holds &= e[2].variance <= bound;
            println!(
                "{n:>8} {a:>7} | {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e} | {:<10} {ratio:>6.3}   single-strategy ratio {single:>8.1}, means agree within {worst:.1}σ",
                e[0].variance, e[1].variance, e[2].variance, e[3].variance, STRATEGIES[best].0
            );
            rows.push((n, a, e));
        }
    }
    dominant_ratios.sort_by(f64::total_cmp);
    println!(
        "\nBalance heuristic within Veach's bound (≤ 2·min single + μ²/2) in every row: {bound_holds}"
    );
    println!(
        "Power beats balance in {power_wins} of {} configurations.",
        rows.len()
    );
    if let (Some(lo), Some(hi)) = (dominant_ratios.first(), dominant_ratios.last()) {
        println!(
            "Where one strategy is ≥ 100× better than the other ({} rows), power/balance ranges {lo:.3}…{hi:.3} (median {:.3}): \
             the power heuristic trusts the dominant pdf almost completely, the balance heuristic still hands the other a share.",
            dominant_ratios.len(),
            dominant_ratios[dominant_ratios.len() / 2]
        );
    }

    let slice_scene = Scene::new(1000.0, 0.03);
    figure!(dir, "mis_slice", (1000, 760), |root| {
        slice(&root, &slice_scene)
    });
    figure!(dir, "mis_variance", (1000, 900), |root| {
        variance_plot(&root, &rows, &lights)
    });
    Ok(())
}

/// Directions along the great circle through +z and +x (the plane holding the lobe and
/// the light axes), at polar angle t (signed: negative toward −x).
fn along(t: f64) -> Vec3 {
    Vec3::new(t.sin() as f32, 0.0, t.cos() as f32)
}

fn slice<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, s: &Scene) -> common::Result
where
    DB::ErrorType: 'static,
{
    let (lo, hi) = (36f64.to_radians(), 45f64.to_radians());
    let ts: Vec<f64> = (0..=1200)
        .map(|i| lo + (hi - lo) * i as f64 / 1200.0)
        .collect();
    let (top, bottom) = root.split_vertically(430);
    let mut chart = ChartBuilder::on(&top)
        .caption(
            "Lobe n = 1000 times a light of radius 0.03 rad, along the plane of both axes",
            common::caption_font(),
        )
        .margin(10)
        .margin_right(24)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(
            lo.to_degrees()..hi.to_degrees(),
            (1e-2f64..1e5f64).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("θ (degrees)")
        .y_desc("per steradian")
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style(common::label_font())
        .draw()?;
    let series: [(&str, Box<dyn Fn(Vec3) -> f64>); 3] = [
        ("integrand f", Box::new(|w| s.f(w))),
        ("lobe pdf", Box::new(|w| s.lobe.pdf(w) as f64)),
        ("light pdf", Box::new(|w| s.light.pdf(w) as f64)),
    ];
    for (k, (name, g)) in series.iter().enumerate() {
        let pts: Vec<(f64, f64)> = ts
            .iter()
            .map(|&t| (t.to_degrees(), g(along(t)).max(1e-2)))
            .collect();
        common::line(&mut chart, name, pts, common::palette(k).stroke_width(2))?;
    }
    common::legend(&mut chart, SeriesLabelPosition::UpperRight)?;

    let mut chart = ChartBuilder::on(&bottom)
        .caption("weight of the light strategy", common::caption_font())
        .margin(10)
        .margin_right(24)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(lo.to_degrees()..hi.to_degrees(), 0.0..1.05)?;
    chart
        .configure_mesh()
        .x_desc("θ (degrees)")
        .y_desc("w_light")
        .label_style(common::label_font())
        .draw()?;
    for (k, (name, h)) in [
        ("balance", Heuristic::Balance),
        ("power (β = 2)", Heuristic::Power(2.0)),
    ]
    .iter()
    .enumerate()
    {
        let pts: Vec<(f64, f64)> = ts
            .iter()
            .map(|&t| {
                let w = along(t);
                (
                    t.to_degrees(),
                    h.weight(1, &[(1, s.lobe.pdf(w)), (1, s.light.pdf(w))]) as f64,
                )
            })
            .collect();
        common::line(
            &mut chart,
            name,
            pts,
            common::palette(3 + k).stroke_width(2),
        )?;
    }
    common::legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    Ok(())
}

fn variance_plot<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    rows: &[(f32, f32, Vec<Estimate>)],
    lights: &[f32],
) -> common::Result
where
    DB::ErrorType: 'static,
{
    // Two by two: at the page's 750 px every text is ≥ 12 px.
    let areas = root
        .titled(
            "Variance per estimate vs light radius, for four lobes (log scale)",
            common::caption_font(),
        )?
        .split_evenly((2, 2));
    for (area, chunk) in areas.iter().zip(rows.chunks(lights.len())) {
        let (vmin, vmax) = chunk
            .iter()
            .flat_map(|r| r.2.iter().map(|e| e.variance))
            .filter(|v| *v > 0.0)
            .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("lobe n = {}", chunk[0].0),
                ("sans-serif", common::min_font(1000) + 2),
            )
            .margin(10)
            .x_label_area_size(48)
            .y_label_area_size(84)
            .build_cartesian_2d(
                (0.008f64..0.4f64).log_scale(),
                ((vmin * 0.5).max(1e-12)..vmax * 2.0).log_scale(),
            )?;
        chart
            .configure_mesh()
            .x_desc("light radius (rad)")
            .y_desc("variance of one estimate")
            .x_labels(4)
            .x_label_formatter(&|v| format!("{v:.2}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .light_line_style(WHITE)
            .label_style(("sans-serif", common::min_font(1000)))
            .axis_desc_style(("sans-serif", common::min_font(1000)))
            .draw()?;
        for (k, (name, _, _)) in STRATEGIES.iter().enumerate() {
            let pts: Vec<(f64, f64)> = chunk
                .iter()
                .map(|r| (r.1 as f64, r.2[k].variance.max(1e-12)))
                .collect();
            let style = common::palette(k).stroke_width(2);
            chart.draw_series(PointSeries::of_element(
                pts.clone(),
                4,
                style,
                &|c, s, st| Circle::new(c, s, st.filled()),
            ))?;
            common::line(&mut chart, name, pts, style)?;
        }
        if chunk[0].0 == 1000.0 {
            common::legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
        }
    }
    Ok(())
}
