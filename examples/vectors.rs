//! §1.1 — Vector algebra: Fresnel reflectance of glass (exact s, p, unpolarised and
//! Schlick) and a fan of rays refracting out of glass, with total internal reflection.
//!
//! `cargo run --release --example vectors [OUT_DIR]` writes `fresnel.{png,svg}` and
//! `refraction.{png,svg}` and prints what they show.

mod common;

use glam::Vec3;
use pathmath::vector::{
    brewster_angle, critical_sin, fresnel_dielectric, fresnel_dielectric_polarized, fresnel_f0,
    fresnel_schlick, reflect, refract,
};
use plotters::prelude::*;

const GLASS: f32 = 1.5;

/// Schlick evaluated the right way from inside: with cos θt, and 1 past the critical angle.
fn schlick_inside(cos_i: f32, eta: f32) -> f32 {
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    if sin2_t >= 1.0 {
        1.0
    } else {
        fresnel_schlick((1.0 - sin2_t).sqrt(), fresnel_f0(eta))
    }
}

fn main() -> common::Result {
    common::register_font();
    let dir = common::out_dir()?;
    let f0 = fresnel_f0(GLASS);
    let degrees: Vec<f32> = (0..=900).map(|i| i as f32 / 10.0).collect();
    let curve = |f: &dyn Fn(f32) -> f32| -> Vec<(f32, f32)> {
        degrees
            .iter()
            .map(|&d| (d, f(d.to_radians().cos())))
            .collect()
    };

    // Numbers first: what the pictures prove.
    let theta_c = critical_sin(GLASS).unwrap().asin().to_degrees();
    println!(
        "glass n = {GLASS}: R0 = {:.4} (((n1 − n2)/(n1 + n2))² = {:.4})",
        fresnel_dielectric(1.0, 1.0 / GLASS),
        f0
    );
    println!(
        "critical angle glass→air: {theta_c:.2}°; Brewster: air→glass {:.2}°, glass→air {:.2}°",
        brewster_angle(1.0 / GLASS).to_degrees(),
        brewster_angle(GLASS).to_degrees()
    );
    let max_err = |f: &dyn Fn(f32) -> f32, g: &dyn Fn(f32) -> f32| {
        degrees
            .iter()
            .map(|&d| {
                let c = d.to_radians().cos();
                ((f(c) - g(c)).abs(), d)
            })
            .fold((0.0f32, 0.0f32), |a, b| if b.0 > a.0 { b } else { a })
    };
    let (e, at) = max_err(&|c| fresnel_schlick(c, f0), &|c| {
        fresnel_dielectric(c, 1.0 / GLASS)
    });
    println!("Schlick, air→glass: max error {e:.4} at {at:.1}°");
    let (e, at) = max_err(&|c| fresnel_schlick(c, f0), &|c| {
        fresnel_dielectric(c, GLASS)
    });
    println!(
        "Schlick with cos θi, glass→air: max error {e:.3} at {at:.1}° (ignores total internal reflection)"
    );
    let (e, _) = max_err(&|c| schlick_inside(c, GLASS), &|c| {
        fresnel_dielectric(c, GLASS)
    });
    println!(
        "Schlick with cos θt, glass→air: max error {e:.4} (the same as from air: R is reciprocal)"
    );

    figure!(dir, "fresnel", (1000, 460), |root| {
        let panels = root.split_evenly((1, 2));
        for (panel, (eta, title)) in panels.iter().zip([
            (1.0 / GLASS, "air → glass (η = 1/1.5)"),
            (GLASS, "glass → air (η = 1.5)"),
        ]) {
            let mut chart = ChartBuilder::on(panel)
                .caption(title, common::caption_font())
                .margin(12)
                .margin_right(24)
                .x_label_area_size(50)
                .y_label_area_size(60)
                .build_cartesian_2d(0f32..90f32, 0f32..1.02f32)?;
            chart
                .configure_mesh()
                .x_desc("angle of incidence θi (degrees)")
                .y_desc("reflectance")
                .x_labels(7)
                .x_label_formatter(&|v| format!("{v:.0}"))
                .label_style(common::label_font())
                .draw()?;
            common::line(
                &mut chart,
                "R_s",
                curve(&|c| fresnel_dielectric_polarized(c, eta).0),
                common::palette(0).stroke_width(2),
            )?;
            common::line(
                &mut chart,
                "R_p",
                curve(&|c| fresnel_dielectric_polarized(c, eta).1),
                common::palette(2).stroke_width(2),
            )?;
            common::line(
                &mut chart,
                "R (unpolarised)",
                curve(&|c| fresnel_dielectric(c, eta)),
                BLACK.stroke_width(3),
            )?;
            common::line(
                &mut chart,
                "Schlick, cos θi",
                curve(&|c| fresnel_schlick(c, f0)),
                common::palette(1).stroke_width(2),
            )?;
            if eta > 1.0 {
                common::line(
                    &mut chart,
                    "Schlick, cos θt",
                    curve(&|c| schlick_inside(c, eta)),
                    common::palette(4).stroke_width(2),
                )?;
            }
            common::legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
        Ok(())
    });

    // A fan of rays from a point inside the glass (below y = 0) hitting the interface.
    // Each ray hits the surface at x = tan θ; we draw the incident ray, the reflected
    // ray (opacity = R) and the refracted one (opacity = 1 − R) when it exists.
    let n = Vec3::Y; // the normal on the glass side faces the ray: the ray travels up, n points down
    let angles: Vec<f32> = (0..=15).map(|i| i as f32 * 5.0).collect();
    let mut tir = 0;
    figure!(dir, "refraction", (900, 520), |root| {
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("refraction out of glass: rays past {theta_c:.1}° reflect totally"),
                common::caption_font(),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(-4.0f32..4.0f32, -2.0f32..2.0f32)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .label_style(common::label_font())
            .draw()?;
        chart.draw_series(std::iter::once(Rectangle::new(
            [(-4.0, -2.0), (4.0, 0.0)],
            RGBColor(200, 225, 245).filled(),
        )))?;
        chart.draw_series(LineSeries::new(
            [(-4.0, 0.0), (4.0, 0.0)],
            BLACK.stroke_width(2),
        ))?;
        let origin = (0.0f32, -1.0f32);
        tir = 0;
        for &deg in &angles {
            let theta = deg.to_radians();
            let v = Vec3::new(theta.sin(), theta.cos(), 0.0); // upward, toward the interface
            let hit = (origin.0 + theta.tan(), 0.0);
            if hit.0 > 4.0 {
                continue;
            }
            let normal = -n; // against v
            let r_frac = fresnel_dielectric(-v.dot(normal), GLASS);
            chart.draw_series(LineSeries::new(
                [origin, hit],
                BLACK.mix(0.8).stroke_width(1),
            ))?;
            let r = reflect(v, normal);
            chart.draw_series(LineSeries::new(
                [hit, (hit.0 + 3.0 * r.x, 3.0 * r.y)],
                common::palette(1)
                    .mix(r_frac.max(0.08) as f64)
                    .stroke_width(2),
            ))?;
            match refract(v, normal, GLASS) {
                Some(t) => {
                    chart.draw_series(LineSeries::new(
                        [hit, (hit.0 + 3.0 * t.x, 3.0 * t.y)],
                        common::palette(0)
                            .mix((1.0 - r_frac) as f64)
                            .stroke_width(2),
                    ))?;
                }
                None => tir += 1,
            }
        }
        chart.draw_series(std::iter::once(Text::new(
            "air (n = 1)",
            (-3.8, 1.7),
            common::label_font(),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            "glass (n = 1.5)",
            (-3.8, -1.7),
            common::label_font(),
        )))?;
        // The key, on the left, where no ray goes (they all leave to the right).
        chart.draw_series(std::iter::once(Text::new(
            "blue: refracted (opacity 1 − R)",
            (-3.8, 1.3),
            common::label_font().color(&common::palette(0)),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            "red: reflected (opacity R)",
            (-3.8, 0.9),
            common::label_font().color(&common::palette(1)),
        )))?;
        Ok(())
    });
    println!(
        "fan of {} rays at 0°..75°: {tir} totally reflected (those at ≥ 45° > {theta_c:.1}°)",
        angles.len()
    );
    Ok(())
}
