//! §1.3 — Solid angle: the measure dω = sin θ dθ dφ, the numbers the seed notes leave
//! blank, spherical triangles against a Monte Carlo count, and why the far-sphere formula
//! must avoid 1 − √(1 − x).
//!
//! `cargo run --release --example solid_angle [OUT_DIR]` writes `solid_angle.{png,svg}`
//! and `sphere_error.{png,svg}`.

mod common;

use std::f32::consts::PI;

use glam::{DVec3, Vec3};
use pathmath::solid_angle::{
    cap, cap_from_sin2, parallelogram_seen_from, sphere_seen_from, spherical_triangle,
};
use plotters::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

fn main() -> common::Result {
    common::register_font();
    let dir = common::out_dir()?;

    // dω = sin θ dθ dφ, integrated by the midpoint rule.
    let n = 1000;
    let h = std::f64::consts::PI / n as f64;
    let sphere: f64 = 2.0
        * std::f64::consts::PI
        * (0..n)
            .map(|i| ((i as f64 + 0.5) * h).sin() * h)
            .sum::<f64>();
    let no_jacobian = 2.0 * std::f64::consts::PI * std::f64::consts::PI;
    println!(
        "∫∫ sin θ dθ dφ over the sphere = {sphere:.6} (4π = {:.6}); without sin θ: {no_jacobian:.4}",
        4.0 * std::f64::consts::PI
    );
    println!(
        "sphere cap(−1) = {:.6} sr = 4π, hemisphere cap(0) = {:.6} sr = 2π",
        cap(-1.0),
        cap(0.0)
    );
    println!(
        "octant (x, y, z) = {:.6}, (x, z, y) = {:.6}, π/2 = {:.6}",
        spherical_triangle(Vec3::X, Vec3::Y, Vec3::Z),
        spherical_triangle(Vec3::X, Vec3::Z, Vec3::Y),
        PI / 2.0
    );
    let face = parallelogram_seen_from(
        DVec3::ZERO,
        DVec3::new(1.0, -1.0, -1.0),
        2.0 * DVec3::Y,
        2.0 * DVec3::Z,
    );
    println!(
        "one face of a cube from its centre = {face:.6} sr, 4π/6 = {:.6}",
        4.0 * std::f64::consts::PI / 6.0
    );

    // A spherical triangle against the fraction of uniform directions that fall in it.
    let (a, b, c) = (
        Vec3::new(1.0, 0.2, 0.1).normalize(),
        Vec3::new(-0.3, 1.0, 0.2).normalize(),
        Vec3::new(0.1, 0.3, 1.0).normalize(),
    );
    let omega = spherical_triangle(a, b, c);
    let mut rng = Pcg64::seed_from_u64(1);
    let samples = 1_000_000;
    let (ad, bd, cd) = (a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
    let s = ad.dot(bd.cross(cd)).signum();
    let hits = (0..samples)
        .filter(|_| {
            let z = 1.0 - 2.0 * rng.random::<f64>();
            let phi = std::f64::consts::TAU * rng.random::<f64>();
            let r = (1.0 - z * z).sqrt();
            let d = DVec3::new(r * phi.cos(), r * phi.sin(), z);
            s * d.dot(ad.cross(bd)) > 0.0
                && s * d.dot(bd.cross(cd)) > 0.0
                && s * d.dot(cd.cross(ad)) > 0.0
        })
        .count();
    let p = hits as f64 / samples as f64;
    let (est, sigma) = (
        4.0 * std::f64::consts::PI * p,
        4.0 * std::f64::consts::PI * (p * (1.0 - p) / samples as f64).sqrt(),
    );
    println!(
        "triangle: Van Oosterom–Strackee {omega:.5} sr; Monte Carlo 10⁶ directions {est:.5} ± {sigma:.5} ({:.2}σ)",
        (omega as f64 - est) / sigma
    );

    // Far spheres, in f32: naive 2π(1 − √(1 − s²)) vs the stable form (`cap_from_sin2`,
    // which `sphere_seen_from` evaluates in f64), against an f64 series.
    let mut naive = Vec::new();
    let mut stable = Vec::new();
    for i in 0..=120 {
        let s = 10f64.powf(-6.0 + 6.0 * i as f64 / 120.0) * 0.999;
        let s32 = s as f32;
        let s2 = (s32 as f64).powi(2);
        let reference = if s < 1e-3 {
            std::f64::consts::PI * s2 * (1.0 + s2 / 4.0 + s2 * s2 / 8.0)
        } else {
            2.0 * std::f64::consts::PI * (1.0 - (1.0 - s2).sqrt())
        };
        let nv = 2.0 * PI * (1.0 - (1.0 - s32 * s32).sqrt());
        let st = cap_from_sin2(s32 * s32);
        naive.push((
            s,
            (((nv as f64) - reference).abs() / reference).clamp(1e-9, 1.0),
        ));
        stable.push((
            s,
            (((st as f64) - reference).abs() / reference).clamp(1e-9, 1.0),
        ));
    }
    let worst = stable.iter().map(|p| p.1).fold(0.0, f64::max);
    // Where the naive forms lose every digit: the largest f32 input whose naive result
    // is exactly 0 (both results are monotone in it, so a walk up the f32s from 1e-5
    // finds the edge; about 5·10⁶ steps).
    let last_zero = |naive: &dyn Fn(f32) -> f32| {
        let mut x = 1e-5f32;
        while naive(f32::from_bits(x.to_bits() + 1)) == 0.0 {
            x = f32::from_bits(x.to_bits() + 1);
        }
        x
    };
    let r0 = last_zero(&|r| 1.0 - (1.0 - r * r).sqrt());
    let theta0 = last_zero(&|t| 1.0 - t.cos());
    println!(
        "sphere of radius r at distance 1, r from 1e-6 to 1: stable form worst relative error {worst:.1e}; naive form is exactly 0 (100 % error) for r ≤ {r0:.3e}"
    );
    println!(
        "cap of half-angle θ: 1 − cos θ is exactly 0 in f32 for θ ≤ {theta0:.3e} rad (cos θ rounds to 1)"
    );
    let sun = sphere_seen_from(DVec3::ZERO, DVec3::new(1.496e11, 0.0, 0.0), 6.96e8);
    println!(
        "the Sun from the Earth: {sun:.4e} sr (naive f32: {:.4e})",
        2.0 * PI * (1.0 - (1.0 - (6.96e8f32 / 1.496e11).powi(2)).sqrt())
    );

    figure!(dir, "solid_angle", (900, 520), |root| {
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "a cap of half-angle θ: Ω = 2π(1 − cos θ), dΩ/dθ = 2π sin θ",
                common::caption_font(),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0f32..180f32, 0f32..13f32)?;
        chart
            .configure_mesh()
            .x_desc("θ (degrees)")
            .y_desc("sr (curves in θ: sr per radian)")
            .label_style(common::label_font())
            .draw()?;
        let deg: Vec<f32> = (0..=180).map(|d| d as f32).collect();
        common::line(
            &mut chart,
            "Ω(θ) = 2π(1 − cos θ): 2π at 90°, 4π at 180°",
            deg.iter()
                .map(|&d| (d, cap(d.to_radians().cos())))
                .collect(),
            common::palette(0).stroke_width(3),
        )?;
        common::line(
            &mut chart,
            "dΩ/dθ = 2π sin θ: the band of width dθ",
            deg.iter()
                .map(|&d| (d, 2.0 * PI * d.to_radians().sin()))
                .collect(),
            common::palette(1).stroke_width(2),
        )?;
        common::line(
            &mut chart,
            "with no sin θ (dθ dφ): 2π θ — wrong",
            deg.iter()
                .map(|&d| (d, 2.0 * PI * d.to_radians()))
                .collect(),
            common::palette(7).stroke_width(1),
        )?;
        common::legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    });
    figure!(dir, "sphere_error", (900, 520), |root| {
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "solid angle of a sphere in f32: relative error against an f64 reference",
                common::caption_font(),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((1e-6f64..1.0f64).log_scale(), (1e-9f64..2.0f64).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("r / d")
            .y_desc("relative error")
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .label_style(common::label_font())
            .draw()?;
        common::line(
            &mut chart,
            "naive 2π(1 − √(1 − r²/d²))",
            naive.clone(),
            common::palette(1).stroke_width(2),
        )?;
        common::line(
            &mut chart,
            "stable 2π s² / (1 + √(1 − s²))",
            stable.clone(),
            common::palette(0).stroke_width(2),
        )?;
        common::legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    });
    Ok(())
}
