//! §1.3 — Radiometry: irradiance from radiance by integration, the factor of π, and a
//! spherical light sinking below the horizon (where the inverse-square law's clamped
//! cosine is wrong).
//!
//! `cargo run --release --example radiometry [OUT_DIR]` writes `radiometry.{png,svg}`.

mod common;

use std::f64::consts::PI;

use pathmath::radiometry::{
    flux_lambertian, irradiance_point, irradiance_sphere, irradiance_uniform_hemisphere,
    sphere_intensity,
};
use plotters::prelude::*;

/// E = ∫ L max(0, cos θ′) dω over the cone of half-angle α around +z, with the normal
/// tilted by θ: midpoint rule in the cone's own polar coordinates.
fn quadrature(l: f64, alpha: f64, theta: f64, steps: usize) -> f64 {
    let (hb, hp) = (alpha / steps as f64, 2.0 * PI / steps as f64);
    let (st, ct) = theta.sin_cos();
    let mut sum = 0.0;
    for i in 0..steps {
        let (sb, cb) = ((i as f64 + 0.5) * hb).sin_cos();
        for j in 0..steps {
            let psi = (j as f64 + 0.5) * hp;
            sum += l * (cb * ct + sb * psi.cos() * st).max(0.0) * sb;
        }
    }
    sum * hb * hp
}

fn main() -> common::Result {
    common::register_font();
    let dir = common::out_dir()?;
    let hemi = quadrature(1.0, PI / 2.0, 0.0, 1000);
    println!(
        "uniform L = 1 over the hemisphere: ∫ L cos θ dω = {hemi:.6} by quadrature; π L = {:.6}; (not 2π L = {:.4})",
        irradiance_uniform_hemisphere(1.0),
        2.0 * PI
    );
    println!(
        "Lambertian panel 1 m², L = 1 W/(m² sr): Φ = π A L = {:.4} W",
        flux_lambertian(1.0, 1.0)
    );
    for d in [2.0f32, 4.0, 8.0] {
        println!(
            "sphere r = 0.1, L = 1 at d = {d}: E = {:.6e} W/m², point source I/d² = {:.6e}",
            irradiance_sphere(1.0, 0.1, d, 1.0),
            irradiance_point(sphere_intensity(1.0, 0.1), d, 1.0)
        );
    }

    // E(θ) / (π L sin²α) for three sphere sizes, against the clamped cosine max(0, cos θ)
    // that a point-light model would use, and quadrature at a few angles.
    let sizes = [0.2f64, 0.6, 0.95];
    let mut curves = Vec::new();
    let mut dots = Vec::new();
    let mut worst = 0.0f64;
    for &sin_a in &sizes {
        let alpha = sin_a.asin();
        let norm = PI * sin_a * sin_a;
        curves.push(
            (0..=180)
                .map(|k| {
                    let theta = (k as f64).to_radians();
                    (
                        k as f64,
                        irradiance_sphere(1.0, sin_a as f32, 1.0, theta.cos() as f32) as f64 / norm,
                    )
                })
                .collect::<Vec<_>>(),
        );
        for k in (0..=180).step_by(10) {
            let theta = (k as f64).to_radians();
            let q = quadrature(1.0, alpha, theta, 400);
            let e = irradiance_sphere(1.0, sin_a as f32, 1.0, theta.cos() as f32) as f64;
            worst = worst.max((q - e).abs() / norm);
            dots.push((k as f64, q / norm));
        }
    }
    println!(
        "closed form vs quadrature over θ ∈ [0°, 180°], sin α ∈ {sizes:?}: worst |ΔE| / (π L sin²α) = {worst:.1e}"
    );

    figure!(dir, "radiometry", (900, 540), |root| {
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "irradiance from a spherical light tilted by θ from the normal",
                common::caption_font(),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0f64..180f64, 0f64..1.05f64)?;
        chart
            .configure_mesh()
            .x_desc("θ: angle between normal and light centre (degrees)")
            .y_desc("E / (π L sin²α)")
            .label_style(common::label_font())
            .draw()?;
        common::line(
            &mut chart,
            "max(0, cos θ): point-light model",
            (0..=180)
                .map(|k| (k as f64, (k as f64).to_radians().cos().max(0.0)))
                .collect(),
            BLACK.mix(0.6).stroke_width(1),
        )?;
        for (i, (curve, sin_a)) in curves.iter().zip(sizes).enumerate() {
            common::line(
                &mut chart,
                &format!(
                    "sphere, sin α = {sin_a} (α = {:.0}°)",
                    sin_a.asin().to_degrees()
                ),
                curve.clone(),
                common::palette(i).stroke_width(2),
            )?;
        }
        chart
            .draw_series(dots.iter().map(|&p| Circle::new(p, 3, BLACK.filled())))?
            .label("quadrature of L max(0, cos θ′) dω")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, BLACK.filled()));
        common::legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    });
    Ok(())
}
