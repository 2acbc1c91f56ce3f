//! §1.5 — BSDFs: every BSDF of `pathmath::bsdf` verified in one call each, and a figure
//! of what they do.
//!
//! `cargo run --release --example bsdfs [OUT_DIR]` prints, for each BSDF, whether
//! `testing::verify_bsdf` passed, how long it took and its directional albedo at three
//! angles (quadrature, checked against the sample weights), then the detection table of
//! `testing::wrong::bsdf`; and writes `bsdf_lobes.{png,svg}`: on the left `f |cos θi|` in
//! the plane of incidence for light arriving 60° from the normal, on the right the
//! directional albedo `∫ f |cos θi| dωi` against `cos θo`, from the sample weights
//! (energy conservation: every curve stays ≤ 1, and frosted glass's importance albedo
//! reaches 1 less what its microfacets mask).

mod common;

use std::time::Instant;

use glam::{Vec2, Vec3};
use pathmath::bsdf::{Bsdf, Conductor, Dielectric, Lambertian, RoughConductor, RoughDielectric};
use pathmath::testing::wrong::bsdf::{
    G1TwiceAtWo, NoHalfVectorJacobian, NonReciprocal, RefractionWithoutEta2, SchlickWrongSide,
    WeightWithoutCosine, bright_lambertian,
};
use pathmath::testing::{BsdfChecks, verify_bsdf};
use plotters::coord::Shift;
use plotters::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// Gold's complex index at about 650, 550 and 450 nm.
const GOLD: (Vec3, Vec3) = (Vec3::new(0.166, 0.433, 1.400), Vec3::new(3.15, 2.36, 1.87));

/// The directional albedo from `wo` by the mean of `n` sample weights (importance form,
/// the one bounded by 1), green channel.
fn albedo(b: &dyn Bsdf, cos_o: f32, n: usize, rng: &mut Pcg64) -> f64 {
    let wo = Vec3::new((1.0 - cos_o * cos_o).max(0.0).sqrt(), 0.0, cos_o);
    (0..n)
        .map(|_| {
            b.sample_importance(wo, Vec2::new(rng.random(), rng.random()), rng.random())
                .map_or(0.0, |s| s.weight.y as f64)
        })
        .sum::<f64>()
        / n as f64
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    lobes: &[(String, Vec<(f32, f32)>)],
    albedos: &[(String, Vec<(f32, f32)>)],
) -> common::Result
where
    DB::ErrorType: 'static,
{
    let (left, right) = root.split_horizontally(root.dim_in_pixel().0 / 2);
    let top = lobes
        .iter()
        .flat_map(|(_, p)| p.iter().map(|q| q.1))
        .fold(0.0f32, f32::max)
        * 1.05;
    let mut c = ChartBuilder::on(&left)
        .caption(
            "f |cos θi| in the plane of incidence, θo = 60°",
            common::caption_font(),
        )
        .margin(10)
        .x_label_area_size(56)
        .y_label_area_size(60)
        .build_cartesian_2d(-180f32..180f32, 0f32..top)?;
    c.configure_mesh()
        .x_desc("θi (degrees; 0 = normal, ±180 = through the surface)")
        .y_desc("f |cos θi|")
        .x_labels(5)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .label_style(common::label_font())
        .axis_desc_style(common::label_font())
        .draw()?;
    for (i, (name, pts)) in lobes.iter().enumerate() {
        common::line(
            &mut c,
            name,
            pts.clone(),
            common::palette(i).stroke_width(2),
        )?;
    }
    common::legend(&mut c, SeriesLabelPosition::UpperLeft)?;
    let mut c = ChartBuilder::on(&right)
        .caption(
            "directional albedo (importance form)",
            common::caption_font(),
        )
        .margin(10)
        .x_label_area_size(56)
        .y_label_area_size(60)
        .build_cartesian_2d(0f32..1f32, 0f32..1.05f32)?;
    c.configure_mesh()
        .x_desc("cos θo")
        .x_labels(6)
        .y_desc("∫ f |cos θi| dωi")
        .label_style(common::label_font())
        .axis_desc_style(common::label_font())
        .draw()?;
    for (i, (name, pts)) in albedos.iter().enumerate() {
        common::line(
            &mut c,
            name,
            pts.clone(),
            common::palette(i).stroke_width(2),
        )?;
    }
    common::legend(&mut c, SeriesLabelPosition::LowerLeft)?;
    Ok(())
}

fn main() -> common::Result {
    common::register_font();
    let dir = common::out_dir()?;
    let all: Vec<(&str, Box<dyn Bsdf>)> = vec![
        (
            "Lambertian ρ = 0.8",
            Box::new(Lambertian::new(Vec3::splat(0.8))),
        ),
        ("glass η = 1.5", Box::new(Dielectric::new(1.5))),
        (
            "gold α = 0.1",
            Box::new(RoughConductor::new(0.1, GOLD.0, GOLD.1)),
        ),
        (
            "gold α = 0.4",
            Box::new(RoughConductor::new(0.4, GOLD.0, GOLD.1)),
        ),
        (
            "gold α = 0.5 × 0.1",
            Box::new(RoughConductor::anisotropic(0.5, 0.1, GOLD.0, GOLD.1)),
        ),
        (
            "frosted glass α = 0.3",
            Box::new(RoughDielectric::new(0.3, 1.5)),
        ),
        ("gold, smooth", Box::new(Conductor::new(GOLD.0, GOLD.1))),
    ];
    let checks = BsdfChecks::default().tests(all.len());
    println!("verify_bsdf at the default checks (10 outgoing directions, 2^18 samples each):\n");
    println!(
        "{:<24} {:>8} {:>7}   {:>28}",
        "BSDF", "verified", "seconds", "albedo at cos θo = 1, 0.7, 0.3"
    );
    for (name, b) in &all {
        let start = Instant::now();
        let r = verify_bsdf(b.as_ref(), &checks);
        let t = start.elapsed().as_secs_f64();
        // The importance albedo of the green channel (quadrature of the non-delta part
        // plus the delta lobes' mean weight; directions 0, 2, 4 are cos θo = 1, 0.7, 0.3
        // above the surface).
        let a: Vec<String> = [0usize, 2, 4]
            .iter()
            .map(|&i| format!("{:.4}", r.directions[i].energy[1].0))
            .collect();
        println!(
            "{name:<24} {:>8} {t:>7.2}   {:>28}",
            if r.passed() { "yes" } else { "NO" },
            a.join(", ")
        );
        if !r.passed() {
            println!("{r}");
        }
    }
    println!();
    let (eta, k) = GOLD;
    let gold = RoughConductor::new(0.3, eta, k);
    let wrong: Vec<(&str, Box<dyn Bsdf>)> = vec![
        (
            "Jacobian 1/(4|wo·h|) missing",
            Box::new(NoHalfVectorJacobian(gold)),
        ),
        ("G1 twice at wo", Box::new(G1TwiceAtWo(gold))),
        ("reflectance 1.2", Box::new(bright_lambertian())),
        (
            "non-reciprocal lobe",
            Box::new(NonReciprocal(Lambertian::new(Vec3::splat(0.8)))),
        ),
        (
            "weight without the cosine",
            Box::new(WeightWithoutCosine(gold)),
        ),
        (
            "refraction without η²",
            Box::new(RefractionWithoutEta2(Dielectric::new(1.5))),
        ),
        (
            "Schlick, wrong-side cosine",
            Box::new(SchlickWrongSide { eta: 1.5 }),
        ),
    ];
    println!("The detection table: each wrong BSDF and the checks that reject it.\n");
    let checks = BsdfChecks::default().tests(wrong.len()).seed(2);
    for (name, b) in &wrong {
        let r = verify_bsdf(b.as_ref(), &checks);
        println!(
            "{name:<30} {}",
            if r.passed() {
                "PASSED (not caught!)".to_string()
            } else {
                r.failures().join(", ")
            }
        );
    }

    // The figure: lobes in the plane of incidence (φ = 0 and π), θo = 60°.
    let wo = Vec3::new(60f32.to_radians().sin(), 0.0, 60f32.to_radians().cos());
    let shown = [0usize, 2, 3, 5];
    let lobes: Vec<(String, Vec<(f32, f32)>)> = shown
        .iter()
        .map(|&i| {
            let (name, b) = &all[i];
            let pts = (0..=720)
                .map(|j| {
                    let t = -180.0 + j as f32 * 0.5;
                    let r = t.to_radians();
                    let wi = Vec3::new(r.sin(), 0.0, r.cos());
                    (t, b.eval(wo, wi).y * wi.z.abs())
                })
                .collect();
            (name.to_string(), pts)
        })
        .collect();
    let mut rng = Pcg64::seed_from_u64(1);
    let albedos: Vec<(String, Vec<(f32, f32)>)> = [0usize, 2, 3, 5]
        .iter()
        .map(|&i| {
            let (name, b) = &all[i];
            (
                name.to_string(),
                (1..=40)
                    .map(|j| j as f32 / 40.0)
                    .map(|c| (c, albedo(b.as_ref(), c, 1 << 14, &mut rng) as f32))
                    .collect(),
            )
        })
        .collect();
    let size = (1000, 460);
    common::write_png(&dir.join("bsdf_lobes.png"), size, |root| {
        draw(root, &lobes, &albedos)
    })?;
    common::write_svg(&dir.join("bsdf_lobes.svg"), size, |root| {
        draw(root, &lobes, &albedos)
    })?;
    println!("\nwrote {}/bsdf_lobes.{{png,svg}}", dir.display());
    Ok(())
}
