//! §1.2 — Orthonormal bases: the error of Frisvad's and Duff et al.'s constructions as
//! the normal approaches −z, on a log axis of 1 + z.
//!
//! `cargo run --release --example frames [OUT_DIR]` writes `frames.{png,svg}`.

mod common;

use glam::Vec3;
use pathmath::frame::{basis_error, onb_duff, onb_frisvad};
use plotters::prelude::*;

/// Errors at or below this are drawn on the floor of the log axis (an exactly
/// orthonormal f32 basis scores 0).
const FLOOR: f64 = 1e-17;

fn main() -> common::Result {
    common::register_font();
    let dir = common::out_dir()?;
    // Normals as a renderer makes them: `normalize` of an unnormalised vector, here
    // (ρ cos φ, ρ sin φ, −1) with ρ = √(2δ), so 1 + z ≈ δ, for δ log-spaced from 1e-7 to 1,
    // 256 azimuths each. normalize leaves |n| − 1 ~ 1e-7, which is what breaks Frisvad
    // when 1 + z is that small. Points are binned by the 1 + z actually obtained.
    let steps = 400;
    let (mut frisvad, mut duff) = (Vec::new(), Vec::new());
    let (mut worst_f, mut worst_d) = ((0.0f64, 0.0f64), (0.0f64, 0.0f64));
    for i in 0..=steps {
        let delta = 10f64.powf(-7.0 + 7.0 * i as f64 / steps as f64);
        let rho = (2.0 * delta).sqrt();
        let (mut ef, mut ed, mut x) = (0.0f64, 0.0f64, 0.0f64);
        for k in 0..256 {
            let phi = (k as f64 + 0.5) / 256.0 * std::f64::consts::TAU;
            let n = Vec3::new((rho * phi.cos()) as f32, (rho * phi.sin()) as f32, -1.0).normalize();
            x += (1.0 + n.z as f64) / 256.0;
            let (t, b) = onb_frisvad(n);
            ef = ef.max(basis_error(t, b, n));
            let (t, b) = onb_duff(n);
            ed = ed.max(basis_error(t, b, n));
        }
        if x <= 0.0 {
            continue;
        }
        frisvad.push((x, ef.max(FLOOR)));
        duff.push((x, ed.max(FLOOR)));
        if ef > worst_f.0 {
            worst_f = (ef, x);
        }
        if ed > worst_d.0 {
            worst_d = (ed, x);
        }
    }
    println!(
        "basis error (Duff et al.'s metric; accept < 1e-10), worst over the sweep of 1 + z ∈ [1e-7, 1]:"
    );
    println!(
        "  Frisvad 2012:   {:.2e} at 1 + z = {:.2e}",
        worst_f.0, worst_f.1
    );
    println!(
        "  Duff et al. 2017: {:.2e} at 1 + z = {:.2e}",
        worst_d.0, worst_d.1
    );
    for n in [
        Vec3::new(0.000_385_273_16, 0.000_384_600_16, -(1.0 - f32::EPSILON)),
        Vec3::new(-0.000_198_135_81, -0.000_089_468_39, -(1.0 - f32::EPSILON)),
    ] {
        let (tf, bf) = onb_frisvad(n);
        let (td, bd) = onb_duff(n);
        println!(
            "  Duff et al.'s bad vector {n}: Frisvad {:.2e}, Duff {:.2e}",
            basis_error(tf, bf, n),
            basis_error(td, bd, n)
        );
    }
    // The seed's listing with GLSL's sign(0) = 0, on the equator.
    let n = Vec3::X;
    let s = 0.0f32; // sign(n.z) in GLSL
    let a = -1.0 / (s + n.z);
    let t = Vec3::new(1.0 + s * n.x * n.x * a, s * n.x * n.y * a, -s * n.x);
    println!(
        "  the seed's GLSL listing (sign(0) = 0) at n = +x: T = {t} — broken; onb_duff: {:?}",
        onb_duff(n)
    );

    figure!(dir, "frames", (900, 560), |root| {
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "orthonormal basis error as the normal approaches −z",
                common::caption_font(),
            )
            .margin(14)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d((5e-8f64..1.0f64).log_scale(), (FLOOR..1.0f64).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("1 + z")
            .y_desc("mean squared deviation from orthonormality")
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .label_style(common::label_font())
            .draw()?;
        common::line(
            &mut chart,
            "Frisvad 2012",
            frisvad.clone(),
            common::palette(1).stroke_width(2),
        )?;
        common::line(
            &mut chart,
            "Duff et al. 2017",
            duff.clone(),
            common::palette(0).stroke_width(2),
        )?;
        common::line(
            &mut chart,
            "acceptance threshold 1e-10",
            vec![(5e-8, 1e-10), (1.0, 1e-10)],
            BLACK.mix(0.6).stroke_width(1),
        )?;
        common::legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    });
    Ok(())
}
