//! §1.4 — Monte Carlo and quasi-Monte Carlo convergence, measured: the RMSE of each
//! sampler on the five standard 2-D integrands over N = 2⁴ … 2¹⁶ and 64 randomisations,
//! the fitted slopes, and the point sets themselves.
//!
//! `cargo run --release --example convergence [OUT_DIR]` prints the table of slopes and
//! writes `convergence.{png,svg}` (log–log RMSE vs N with reference slopes) and
//! `point_sets.{png,svg}` (256 points of each sampler).

mod common;

use std::io::Write;

use glam::Vec2;
use pathmath::estimate::{ConvergenceStudy, LineFit, fit_line};
use pathmath::sequence::*;
use plotters::coord::Shift;
use plotters::prelude::*;

const R: u64 = 64;
const M_MIN: u32 = 4;
const M_MAX: u32 = 16;

type Integrand = (&'static str, fn(Vec2) -> f64, f64);

fn integrands() -> [Integrand; 5] {
    use std::f64::consts::PI;
    let g = (PI.sqrt() / 2.0 * 0.842_700_792_949_714_9_f64).powi(2);
    [
        (
            "disk x²+y² < 2/π",
            |p| {
                if (p.x as f64).powi(2) + (p.y as f64).powi(2) < 2.0 / PI {
                    1.0
                } else {
                    0.0
                }
            },
            0.5,
        ),
        ("triangle y < x", |p| if p.y < p.x { 1.0 } else { 0.0 }, 0.5),
        (
            "step x < 1/π",
            |p| if (p.x as f64) < 1.0 / PI { 1.0 } else { 0.0 },
            1.0 / PI,
        ),
        (
            "Gaussian e^−(x²+y²)",
            |p| (-((p.x as f64).powi(2) + (p.y as f64).powi(2))).exp(),
            g,
        ),
        ("bilinear xy", |p| p.x as f64 * p.y as f64, 0.25),
    ]
}

const SAMPLERS: [&str; 4] = ["independent", "jittered", "Halton (Owen)", "Sobol (Owen)"];

/// RMSE per N for one sampler on one integrand: prefix means for the progressive
/// samplers, one run per N = 4ᵏ for jittered sampling (its count is fixed in advance).
fn rmse(sampler: usize, f: fn(Vec2) -> f64, truth: f64) -> Vec<(f64, f64)> {
    let make: Box<dyn Fn(u64) -> Box<dyn Sampler>> = match sampler {
        0 => Box::new(|s| Box::new(Independent::new(s)) as Box<dyn Sampler>),
        2 => Box::new(|s| Box::new(Halton::new(s)) as Box<dyn Sampler>),
        3 => Box::new(|s| Box::new(Sobol::new(s)) as Box<dyn Sampler>),
        _ => {
            return (M_MIN / 2..=M_MAX / 2)
                .map(|k| {
                    let per_axis = 1u32 << k;
                    let n = per_axis * per_axis;
                    let mse = (0..R)
                        .map(|seed| {
                            let mut s = Stratified::new(per_axis, seed);
                            let mean = (0..n)
                                .map(|i| {
                                    s.start(0, i);
                                    f(s.next_2d())
                                })
                                .sum::<f64>()
                                / n as f64;
                            (mean - truth).powi(2)
                        })
                        .sum::<f64>()
                        / R as f64;
                    (n as f64, mse.sqrt())
                })
                .collect();
        }
    };
    ConvergenceStudy::run(make.as_ref(), &f, truth, M_MIN, M_MAX, R)
        .rmse
        .into_iter()
        .map(|(n, e)| (n as f64, e))
        .collect()
}

fn main() -> common::Result {
    common::register_font();
    let dir = common::out_dir()?;
    let total = integrands().len() * SAMPLERS.len();
    let mut results: Vec<Vec<(Vec<(f64, f64)>, LineFit)>> = Vec::new();
    let mut done = 0;
    for (_, f, truth) in integrands() {
        let mut row = Vec::new();
        for s in 0..SAMPLERS.len() {
            let pts = rmse(s, f, truth);
            let fit = fit_line(
                &pts.iter()
                    .map(|&(n, e)| (n.log2(), e.log2()))
                    .collect::<Vec<_>>(),
            );
            row.push((pts, fit));
            done += 1;
            // A progress bar on stderr: the whole study takes a few seconds.
            eprint!(
                "\r[{:<20}] {done}/{total} studies",
                "#".repeat(20 * done / total)
            );
            let _ = std::io::stderr().flush();
        }
        results.push(row);
    }
    eprintln!();

    println!(
        "Slopes of log RMSE against log N (N = 2^{M_MIN}…2^{M_MAX}, {R} randomisations; ± standard error of the fit):\n"
    );
    print!("{:<22}", "integrand");
    for s in SAMPLERS {
        print!("{s:>20}");
    }
    println!();
    for ((name, _, _), row) in integrands().iter().zip(&results) {
        print!("{name:<22}");
        for (_, fit) in row {
            print!("{:>13.3} ± {:.3}", fit.slope, fit.slope_error);
        }
        println!();
    }
    println!(
        "\nThe notes' claims, answered: Monte Carlo error O(N^−½) — every independent slope is ≈ −0.5. QMC O(N^−1) for \
         smooth integrands — jittered and Owen-scrambled Halton reach −1; Owen-scrambled Sobol, a (0, m, 2)-net at \
         every N = 2^m, does better, ≈ −1.4 here (−3/2 times a (log N)^½ factor, and f32's 6e-8 floor at N = 2^16). \
         Any edge not aligned with an axis (disk, triangle) drags every stratified method down to ≈ −0.75; the step \
         x < 1/π is one-dimensional, where the nets are 1-D nets again (≈ −1)."
    );

    figure!(dir, "convergence", (1200, 1000), |root| {
        plot_rates(&root, &results)
    });
    figure!(dir, "point_sets", (1200, 330), |root| {
        plot_points(&root)
    });
    Ok(())
}

fn plot_rates<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    results: &[Vec<(Vec<(f64, f64)>, LineFit)>],
) -> common::Result
where
    DB::ErrorType: 'static,
{
    let root = root.titled(
        "RMSE against N (log–log), 64 randomisations",
        ("sans-serif", common::min_font(1200) + 3),
    )?;
    let areas = root.split_evenly((2, 3));
    // The sixth cell says how to read the other five (the page shows this figure 750 px wide:
    // every text is at least 18 px here, 11 px there).
    let key = [
        "Each panel: one integrand,",
        "four samplers, RMSE over",
        "64 randomisations against N.",
        "The legend gives each fitted",
        "slope; grey lines: N^−½,",
        "N^−1 and N^−3/2 through the",
        "independent sampler's first point.",
    ];
    for (k, line) in key.iter().enumerate() {
        areas[5].draw(&Text::new(
            *line,
            (20, 60 + 34 * k as i32),
            ("sans-serif", 26).into_font(),
        ))?;
    }
    for (area, ((name, _, _), row)) in areas.iter().zip(integrands().iter().zip(results)) {
        let (lo, hi) = row
            .iter()
            .flat_map(|r| r.0.iter().map(|p| p.1))
            .fold((f64::INFINITY, 0.0f64), |(a, b), e| (a.min(e), b.max(e)));
        let mut chart = ChartBuilder::on(area)
            .caption(*name, ("sans-serif", 25))
            .margin(8)
            .x_label_area_size(56)
            .y_label_area_size(84)
            .build_cartesian_2d(
                (10f64..1e5f64).log_scale(),
                ((lo * 0.5).max(1e-12)..hi * 2.0).log_scale(),
            )?;
        chart
            .configure_mesh()
            .x_desc("N")
            .y_desc("RMSE")
            .light_line_style(WHITE)
            .label_style(("sans-serif", common::min_font(1200)))
            .axis_desc_style(("sans-serif", common::min_font(1200)))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .draw()?;
        for (k, (pts, fit)) in row.iter().enumerate() {
            let style = common::palette(k).stroke_width(2);
            chart.draw_series(PointSeries::of_element(
                pts.clone(),
                3,
                style,
                &|c, s, st| Circle::new(c, s, st.filled()),
            ))?;
            common::line(
                &mut chart,
                &format!(
                    "{} {:.2}",
                    SAMPLERS[k].split(' ').next().unwrap_or(""),
                    fit.slope
                ),
                pts.clone(),
                style,
            )?;
        }
        // Reference slopes −½, −1, −3/2 through the independent sampler's first point.
        let (n0, e0) = row[0].0[0];
        for (k, (slope, label)) in [(-0.5f64, "N^−½"), (-1.0, "N^−1"), (-1.5, "N^−3/2")]
            .into_iter()
            .enumerate()
        {
            let pts = vec![(n0, e0), (1e5, e0 * (1e5 / n0).powf(slope))];
            chart.draw_series(LineSeries::new(
                pts,
                ShapeStyle::from(&BLACK.mix(0.25 + 0.15 * k as f64)).stroke_width(1),
            ))?;
            // The label sits on its line, a decade and a half to the right of its start.
            let x = n0 * 10f64.powf(1.5);
            chart.draw_series(std::iter::once(Text::new(
                label,
                (x, e0 * (x / n0).powf(slope)),
                ("sans-serif", common::min_font(1200))
                    .into_font()
                    .color(&BLACK.mix(0.8)),
            )))?;
        }
        common::legend_sized(
            &mut chart,
            SeriesLabelPosition::LowerLeft,
            common::min_font(1200),
        )?;
    }
    Ok(())
}

fn plot_points<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>) -> common::Result
where
    DB::ErrorType: 'static,
{
    let root = root.titled(
        "256 points of each sampler",
        ("sans-serif", common::min_font(1200) + 3),
    )?;
    let mut samplers: Vec<Box<dyn Sampler>> = vec![
        Box::new(Independent::new(1)),
        Box::new(Stratified::new(16, 1)),
        Box::new(Halton::new(1)),
        Box::new(Sobol::new(1)),
    ];
    for (k, (area, s)) in root
        .split_evenly((1, 4))
        .iter()
        .zip(samplers.iter_mut())
        .enumerate()
    {
        let mut chart = ChartBuilder::on(area)
            .caption(SAMPLERS[k], ("sans-serif", common::min_font(1200)))
            .margin(8)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
        chart.draw_series(LineSeries::new(
            vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.0, 0.0)],
            BLACK.mix(0.4),
        ))?;
        let pts: Vec<(f64, f64)> = (0..256)
            .map(|i| {
                s.start(0, i);
                let p = s.next_2d();
                (p.x as f64, p.y as f64)
            })
            .collect();
        chart.draw_series(
            pts.into_iter()
                .map(|p| Circle::new(p, 2, common::palette(k).filled())),
        )?;
    }
    Ok(())
}
