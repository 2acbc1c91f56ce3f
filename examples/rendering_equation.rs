//! §1.5 — The rendering equation's terms, drawn, and its Neumann series, summed: the
//! outgoing radiance at x towards the eye is what x emits plus the integral over the
//! hemisphere of the BRDF times the incoming radiance — the outgoing radiance of the
//! surface x′ seen in each direction — times the cosine.
//!
//! `cargo run --release --example rendering_equation [OUT_DIR]` prints the series
//! L = Lₑ + T Lₑ + T² Lₑ + … for the furnace (T multiplies by the albedo ρ), bounce by
//! bounce against its closed form 1/(1 − ρ), with the path tracer's `--max-depth`
//! that renders each partial sum; and writes `rendering_equation.{png,svg}`.

mod common;

use plotters::prelude::*;

fn main() -> common::Result {
    common::register_font();
    let dir = common::out_dir()?;

    // The furnace: every surface emits 1 and reflects a fraction ρ, so T L = ρ L and the
    // series is geometric. The partial sum after k bounces is what `--max-depth k
    // --no-roulette` converges to; its remainder ρ^(k+1)/(1 − ρ) is the energy of the
    // longer paths that a depth limit loses.
    for rho in [0.5f64, 0.8] {
        let limit = 1.0 / (1.0 - rho);
        println!("furnace, albedo ρ = {rho}: L = 1 + ρ + ρ² + … = 1/(1 − ρ) = {limit:.4}");
        let mut sum = 0.0;
        for k in 0..=12u32 {
            sum += rho.powi(k as i32);
            let remainder = limit - sum;
            // The closed form of the remainder, ρ^(k+1)/(1 − ρ), to rounding.
            assert!((remainder - rho.powi(k as i32 + 1) / (1.0 - rho)).abs() < 1e-12);
            if k <= 3 || k % 4 == 0 {
                println!(
                    "  {k:>2} bounces (--max-depth {k}): partial sum {sum:.6}, missing {remainder:.6} ({:.2} % of L)",
                    100.0 * remainder / limit
                );
            }
        }
    }

    figure!(dir, "rendering_equation", (1000, 560), |root| {
        diagram(&root)
    });
    Ok(())
}

/// x on a floor with its normal, the hemisphere of directions, ω_o to the eye, one
/// incoming direction ω_i from a point x′ of another surface (whose outgoing radiance is
/// x's incoming), the angle θ_i that the cosine weighs, a lamp that emits, and the BRDF
/// lobe.
fn diagram<DB: DrawingBackend>(root: &DrawingArea<DB, plotters::coord::Shift>) -> common::Result
where
    DB::ErrorType: 'static,
{
    // The equation itself is typeset in the book above the figure; the labels use its
    // notation (H² the hemisphere, subscripts as Unicode subscripts).
    let root = root.titled(
        "The terms of the rendering equation at one point x",
        common::caption_font(),
    )?;
    let mut chart = ChartBuilder::on(&root)
        .margin(20)
        .build_cartesian_2d(-5.0f64..5.0, -1.0f64..4.6)?;
    let text = |s: &str, at: (f64, f64), c: RGBColor| {
        Text::new(
            s.to_string(),
            at,
            ("sans-serif", common::min_font(1000)).into_font().color(&c),
        )
    };
    let (black, blue, red, green, purple) = (
        RGBColor(0, 0, 0),
        common::palette(0),
        common::palette(1),
        common::palette(2),
        common::palette(3),
    );

    // The surface at x and its hemisphere H².
    chart.draw_series(LineSeries::new(
        [(-4.5, 0.0), (4.5, 0.0)],
        black.stroke_width(3),
    ))?;
    let arc: Vec<(f64, f64)> = (0..=100)
        .map(|i| {
            let t = std::f64::consts::PI * i as f64 / 100.0;
            (1.6 * t.cos(), 1.6 * t.sin())
        })
        .collect();
    chart.draw_series(LineSeries::new(arc, black.mix(0.35).stroke_width(1)))?;
    chart.draw_series(std::iter::once(text(
        "H²: the hemisphere above x",
        (1.2, 1.55),
        black,
    )))?;
    chart.draw_series(std::iter::once(Circle::new((0.0, 0.0), 5, black.filled())))?;
    chart.draw_series(std::iter::once(text("x", (0.1, -0.15), black)))?;
    // The normal.
    chart.draw_series(LineSeries::new(
        [(0.0, 0.0), (0.0, 2.4)],
        black.stroke_width(2),
    ))?;
    chart.draw_series(std::iter::once(text("n", (0.08, 2.55), black)))?;

    // ω_o towards the eye, on the right.
    let wo = (0.8f64, 0.6f64);
    chart.draw_series(LineSeries::new(
        [(0.0, 0.0), (3.2 * wo.0, 3.2 * wo.1)],
        blue.stroke_width(3),
    ))?;
    chart.draw_series(std::iter::once(Circle::new(
        (3.4 * wo.0, 3.4 * wo.1),
        9,
        blue.filled(),
    )))?;
    chart.draw_series(std::iter::once(text(
        "eye: Lₒ(x, ωₒ), what we want",
        (1.3, 2.55),
        blue,
    )))?;
    chart.draw_series(std::iter::once(text("ωₒ", (1.9, 1.15), blue)))?;

    // ωᵢ towards x′ on a wall at the upper left: Lᵢ(x, ωᵢ) = Lₒ(x′, −ωᵢ).
    let wi = (-0.6f64, 0.8f64);
    let xp = (3.6 * wi.0, 3.6 * wi.1);
    chart.draw_series(LineSeries::new(
        [(xp.0 - 0.9, xp.1 + 0.45), (xp.0 + 0.9, xp.1 - 0.45)],
        black.stroke_width(3),
    ))?;
    chart.draw_series(LineSeries::new([(0.0, 0.0), xp], red.stroke_width(3)))?;
    chart.draw_series(std::iter::once(Circle::new(xp, 5, red.filled())))?;
    chart.draw_series(std::iter::once(text(
        "x′: Lᵢ(x, ωᵢ) = Lₒ(x′, −ωᵢ)",
        (xp.0 - 2.6, xp.1 + 1.0),
        red,
    )))?;
    chart.draw_series(std::iter::once(text(
        "(recursive: x′ has its own equation)",
        (xp.0 - 2.6, xp.1 + 0.7),
        red,
    )))?;
    chart.draw_series(std::iter::once(text("ωᵢ", (-1.35, 1.2), red)))?;
    // θ_i between n and ω_i: the cosine (n · ω_i) = cos θ_i.
    let theta_arc: Vec<(f64, f64)> = (0..=30)
        .map(|i| {
            let t = std::f64::consts::FRAC_PI_2
                + (wi.1.atan2(wi.0) - std::f64::consts::FRAC_PI_2) * i as f64 / 30.0;
            (0.7 * t.cos(), 0.7 * t.sin())
        })
        .collect();
    chart.draw_series(LineSeries::new(theta_arc, green.stroke_width(2)))?;
    chart.draw_series(std::iter::once(text(
        "θᵢ: (n · ωᵢ) = cos θᵢ, Lambert",
        (-3.9, 0.35),
        green,
    )))?;

    // The BRDF lobe f_r(x, ω_i, ω_o) about the mirror direction of ω_i (a glossy lobe).
    let mirror = (-wi.0, wi.1).1.atan2(-wi.0);
    let lobe: Vec<(f64, f64)> = (0..=120)
        .map(|i| {
            let t = std::f64::consts::PI * i as f64 / 120.0;
            let r = 1.3 * (t - mirror).cos().max(0.0).powi(8);
            (r * t.cos(), r * t.sin())
        })
        .collect();
    chart.draw_series(LineSeries::new(lobe, purple.stroke_width(2)))?;
    chart.draw_series(std::iter::once(text(
        "fᵣ: the BRDF lobe for this ωᵢ",
        (0.9, 0.35),
        purple,
    )))?;

    // A lamp: emission Lₑ, the only term that is not an integral.
    chart.draw_series(std::iter::once(Rectangle::new(
        [(2.6, 3.85), (4.2, 4.05)],
        RGBColor(240, 190, 0).filled(),
    )))?;
    chart.draw_series(std::iter::once(text(
        "lamp: Lₑ ≠ 0 (x itself emits Lₑ(x, ωₒ), here 0)",
        (-1.6, 4.35),
        RGBColor(170, 120, 0),
    )))?;
    chart.draw_series(std::iter::once(text(
        "∫ over H² … dωᵢ: every direction of H², not just ωᵢ",
        (-4.6, -0.6),
        black,
    )))?;
    Ok(())
}
