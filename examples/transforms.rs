//! §1.2 — Why normals use the inverse transpose: a circle squashed and sheared into an
//! ellipse, with its normals transformed correctly and transformed like vectors.
//!
//! `cargo run --release --example transforms [OUT_DIR]` writes `transforms.{png,svg}`.

mod common;

use glam::{Mat4, Vec3, Vec4};
use pathmath::transform::Transform;
use plotters::prelude::*;

fn main() -> common::Result {
    common::register_font();
    let dir = common::out_dir()?;
    // Scale x by 2.5 and y by 0.6, then shear x by 0.8 y: non-uniform, not orthogonal.
    let shear = Mat4::from_cols(Vec4::X, Vec4::new(0.8, 1.0, 0.0, 0.0), Vec4::Z, Vec4::W);
    let m = Transform::from_matrix(shear)? * Transform::scale(Vec3::new(2.5, 0.6, 1.0));

    // The unit circle in the xy-plane: point p(φ), tangent dp/dφ, normal = p.
    let count = 24;
    let mut rows = Vec::new();
    let (mut worst_good, mut worst_bad) = (0.0f32, 0.0f32);
    for i in 0..count {
        let phi = std::f32::consts::TAU * i as f32 / count as f32;
        let p = Vec3::new(phi.cos(), phi.sin(), 0.0);
        let t = Vec3::new(-phi.sin(), phi.cos(), 0.0);
        let (p2, t2) = (m.point(p), m.vector(t).normalize());
        let good = m.normal(p).normalize();
        let bad = m.vector(p).normalize();
        worst_good = worst_good.max(good.dot(t2).abs());
        worst_bad = worst_bad.max(bad.dot(t2).abs());
        rows.push((p2, good, bad));
    }
    println!("M = shear(x += 0.8 y) · scale(2.5, 0.6, 1); {count} points on the unit circle:");
    println!(
        "  max |cos(normal, tangent)| with (M⁻¹)ᵀ n: {worst_good:.2e}  (perpendicular to rounding)"
    );
    println!(
        "  max |cos(normal, tangent)| with M n:      {worst_bad:.3}  (= {:.1}° off perpendicular)",
        90.0 - worst_bad.acos().to_degrees()
    );

    figure!(dir, "transforms", (1000, 560), |root| {
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "normals under M = shear · scale(2.5, 0.6): (M⁻¹)ᵀn (green) vs M n (red)",
                common::caption_font(),
            )
            .margin(12)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(-4.0f32..4.0f32, -2.0f32..2.2f32)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .label_style(common::label_font())
            .draw()?;
        let ellipse: Vec<(f32, f32)> = (0..=200)
            .map(|i| {
                let phi = std::f32::consts::TAU * i as f32 / 200.0;
                let q = m.point(Vec3::new(phi.cos(), phi.sin(), 0.0));
                (q.x, q.y)
            })
            .collect();
        let circle: Vec<(f32, f32)> = (0..=200)
            .map(|i| {
                let phi = std::f32::consts::TAU * i as f32 / 200.0;
                (phi.cos(), phi.sin())
            })
            .collect();
        common::line(
            &mut chart,
            "unit circle",
            circle,
            BLACK.mix(0.3).stroke_width(1),
        )?;
        common::line(&mut chart, "M · circle", ellipse, BLACK.stroke_width(2))?;
        let len = 0.5;
        let segments = |pick: fn(&(Vec3, Vec3, Vec3)) -> Vec3| -> Vec<Vec<(f32, f32)>> {
            rows.iter()
                .map(|r| {
                    let (p, d) = (r.0, pick(r));
                    vec![(p.x, p.y), (p.x + len * d.x, p.y + len * d.y)]
                })
                .collect()
        };
        for (name, pick, color, width) in [
            (
                "(M⁻¹)ᵀ n: perpendicular",
                (|r: &(Vec3, Vec3, Vec3)| r.1) as fn(&(Vec3, Vec3, Vec3)) -> Vec3,
                common::palette(2),
                3,
            ),
            ("M n: not perpendicular", |r| r.2, common::palette(1), 2),
        ] {
            let style = color.stroke_width(width);
            chart
                .draw_series(
                    segments(pick)
                        .into_iter()
                        .map(|s| PathElement::new(s, style)),
                )?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        common::legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    });
    Ok(())
}
