//! §1.6 — The camera model, drawn and checked: a pixel's film position → normalised
//! device coordinates → a direction in the camera's frame → a world ray, and the thin
//! lens that focuses every ray from one film point on one point of the plane of focus.
//!
//! `cargo run --release --example camera [OUT_DIR]` prints the chain for the corners and
//! the centre of a small image, the field of view measured from the corner rays, and the
//! thin lens's focus and blur measured from its rays, each against its closed form; and
//! writes `camera_model.{png,svg}` (the chain, and the thin lens seen from the side).

mod common;

use glam::{Vec2, Vec3};
use pathmath::camera::Camera;
use plotters::prelude::*;

/// The Cornell box's camera (as in the path tracer), with an aspect ratio of 3:2 so that
/// the horizontal and vertical fields of view differ.
const EYE: Vec3 = Vec3::new(0.0, 1.0, 3.9);
const TARGET: Vec3 = Vec3::new(0.0, 1.0, 0.0);
const VFOV: f32 = 40.0;
const W: u32 = 6;
const H: u32 = 4;
/// The thin lens of chapter 1.6's figure.
const RADIUS: f32 = 0.1;
const FOCUS: f32 = 3.3;

fn main() -> common::Result {
    common::register_font();
    let dir = common::out_dir()?;
    let aspect = W as f32 / H as f32;
    let cam = Camera::pinhole(EYE, TARGET, Vec3::Y, VFOV, aspect)?;
    let (right, up, forward) = cam.frame();

    println!(
        "raster → film s ∈ [0,1]² → NDC → camera (right, up, forward) → world direction, {W}×{H} image, vfov {VFOV}°:"
    );
    let half_h = (0.5 * VFOV).to_radians().tan();
    for (name, px, off) in [
        ("top-left corner", (0, 0), Vec2::ZERO),
        ("bottom-right corner", (W - 1, H - 1), Vec2::ONE),
        ("centre", (W / 2, H / 2), Vec2::ZERO),
    ] {
        let s = Camera::film(px, off, W, H);
        let ndc = Vec2::new(2.0 * s.x - 1.0, 1.0 - 2.0 * s.y);
        let local = Vec3::new(ndc.x * aspect * half_h, ndc.y * half_h, 1.0);
        let world = cam.ray(s, Vec2::ZERO).direction;
        // The chain by hand must give the camera's own ray.
        let by_hand = (local.x * right + local.y * up + local.z * forward).normalize();
        assert!(
            (by_hand - world).length() < 1e-6,
            "{name}: {by_hand} vs {world}"
        );
        println!(
            "  {name:<20} pixel {px:?} + {off}: s = {s}, ndc = {ndc}, camera {local}, world {world}"
        );
    }

    // The fields of view, measured between opposite edge rays.
    let edge = |x: f32, y: f32| cam.ray(Vec2::new(x, y), Vec2::ZERO).direction;
    let v = edge(0.5, 0.0).angle_between(edge(0.5, 1.0)).to_degrees();
    let h = edge(0.0, 0.5).angle_between(edge(1.0, 0.5)).to_degrees();
    let h_closed = 2.0 * (aspect * half_h).atan().to_degrees();
    println!(
        "fields of view from the edge rays: vertical {v:.4}° (asked {VFOV}°), horizontal {h:.4}° (2 atan(a tan(θv/2)) = {h_closed:.4}°)"
    );
    assert!((v - VFOV).abs() < 1e-3 && (h - h_closed).abs() < 1e-3);

    // The thin lens: rays from one film point through 4096 lens points meet on the plane
    // of focus; at depth z they fill a disk of diameter 2R|z − d|/d (similar triangles),
    // which the lens centre's ray projects onto the plane of focus as 2R|z − d|/z.
    let lens = cam.with_lens(RADIUS, FOCUS)?;
    let film = Vec2::new(0.3, 0.6);
    let at_depth = |r: pathmath::camera::Ray, z: f32| {
        r.at((z - forward.dot(r.origin - EYE)) / forward.dot(r.direction))
    };
    let centre = lens.ray(film, Vec2::splat(0.5));
    let mut rays = Vec::new();
    for i in 0..64 {
        for j in 0..64 {
            rays.push(lens.ray(
                film,
                Vec2::new((i as f32 + 0.5) / 64.0, (j as f32 + 0.5) / 64.0),
            ));
        }
    }
    let focus_point = at_depth(centre, FOCUS);
    let miss = rays
        .iter()
        .map(|&r| (at_depth(r, FOCUS) - focus_point).length())
        .fold(0.0f32, f32::max);
    println!(
        "thin lens R = {RADIUS}, focus {FOCUS}: 4096 rays from film point {film} meet on the plane of focus within {miss:.1e}"
    );
    assert!(miss < 1e-5);
    for z in [2.0f32, 4.25, 4.9] {
        let c = at_depth(centre, z);
        let spread = 2.0
            * rays
                .iter()
                .map(|&r| (at_depth(r, z) - c).length())
                .fold(0.0f32, f32::max);
        let closed = 2.0 * RADIUS * (z - FOCUS).abs() / FOCUS;
        // The grid's outermost lens points are at radius (63/64) R (the concentric map's
        // radius is max(|2u₀ − 1|, |2u₁ − 1|), and the cell centres reach 63/64), so the
        // disk the 4096 rays fill is 63/64 of the lens's: compared to f32 rounding
        // (1e-4 relative, and 1e-5 at the focus, where the disk shrinks to a point).
        let expected = closed * 63.0 / 64.0;
        println!(
            "  at depth {z}: the rays fill a disk of diameter {spread:.5} (2R|z − d|/d · 63/64 for the grid's outer ring = {expected:.5}); blur on the plane of focus 2R|z − d|/z = {:.5}",
            2.0 * RADIUS * (z - FOCUS).abs() / z
        );
        assert!(
            (spread - expected).abs() <= 1e-4 * expected + 1e-5,
            "depth {z}: {spread} vs {expected}"
        );
    }

    figure!(dir, "camera_model", (1200, 640), |root| {
        let root = root.titled(
            "raster → NDC → camera → world, and the thin lens",
            ("sans-serif", common::min_font(1200) + 4),
        )?;
        let (left, rest) = root.split_horizontally(450);
        let (middle, right_area) = rest.split_horizontally(350);
        raster_panel(&left)?;
        pinhole_panel(&middle, half_h)?;
        lens_panel(&right_area)?;
        Ok(())
    });
    Ok(())
}

/// The raster: pixels (i, j) from the top-left, one film sample s, and the NDC axes.
fn raster_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
) -> common::Result
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("1. film, {W}×{H} pixels"),
            ("sans-serif", common::min_font(1200) + 2),
        )
        .margin(14)
        .x_label_area_size(56)
        .y_label_area_size(64)
        .build_cartesian_2d(-0.15f32..(W as f32 + 0.15), (H as f32 + 0.15)..-0.15f32)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("i (columns)")
        .y_desc("j (rows, down)")
        .label_style(("sans-serif", common::min_font(1200)))
        .axis_desc_style(("sans-serif", common::min_font(1200)))
        .x_labels(6)
        .draw()?;
    for i in 0..=W {
        chart.draw_series(LineSeries::new(
            [(i as f32, 0.0), (i as f32, H as f32)],
            BLACK.mix(0.35),
        ))?;
    }
    for j in 0..=H {
        chart.draw_series(LineSeries::new(
            [(0.0, j as f32), (W as f32, j as f32)],
            BLACK.mix(0.35),
        ))?;
    }
    // Pixel (4, 1) with offset ξ = (0.3, 0.7).
    chart.draw_series(std::iter::once(Rectangle::new(
        [(4.0, 1.0), (5.0, 2.0)],
        common::palette(0).mix(0.25).filled(),
    )))?;
    chart.draw_series(std::iter::once(Circle::new(
        (4.3, 1.7),
        4,
        common::palette(1).filled(),
    )))?;
    chart.draw_series(std::iter::once(Text::new(
        "pixel (4, 1) + ξ",
        (3.2, 0.62),
        ("sans-serif", common::min_font(1200)),
    )))?;
    // NDC axes through the centre, y up.
    let (cx, cy) = (W as f32 / 2.0, H as f32 / 2.0);
    let axis = common::palette(2).stroke_width(2);
    chart.draw_series(LineSeries::new([(0.0, cy), (W as f32, cy)], axis))?;
    chart.draw_series(LineSeries::new([(cx, H as f32), (cx, 0.0)], axis))?;
    chart.draw_series(std::iter::once(Text::new(
        "x_ndc = 2s₀ − 1",
        (cx + 0.15, cy + 0.3),
        ("sans-serif", common::min_font(1200))
            .into_font()
            .color(&common::palette(2)),
    )))?;
    chart.draw_series(std::iter::once(Text::new(
        "y_ndc = 1 − 2s₁",
        (cx + 0.15, 0.12),
        ("sans-serif", common::min_font(1200))
            .into_font()
            .color(&common::palette(2)),
    )))?;
    chart.draw_series(std::iter::once(Text::new(
        "(0, 0)",
        (0.05, 0.3),
        ("sans-serif", common::min_font(1200)),
    )))?;
    Ok(())
}

/// The pinhole from the side (the up–forward plane): the eye, the image plane at depth 1
/// with half-height tan(θv/2), rays through the film rows, and the world frame.
fn pinhole_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    half_h: f32,
) -> common::Result
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .caption(
            "2. camera space",
            ("sans-serif", common::min_font(1200) + 2),
        )
        .margin(14)
        .x_label_area_size(56)
        .y_label_area_size(64)
        .build_cartesian_2d(-0.2f32..2.2, -0.9f32..0.9)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("forward")
        .y_desc("up")
        .label_style(("sans-serif", common::min_font(1200)))
        .axis_desc_style(("sans-serif", common::min_font(1200)))
        .x_labels(6)
        .draw()?;
    chart.draw_series(LineSeries::new(
        [(1.0, -half_h), (1.0, half_h)],
        BLACK.stroke_width(3),
    ))?;
    for j in 0..=H {
        let y = half_h * (1.0 - 2.0 * j as f32 / H as f32);
        chart.draw_series(LineSeries::new(
            [(0.0, 0.0), (2.1, 2.1 * y)],
            common::palette(0).mix(if j == 0 || j == H { 0.9 } else { 0.4 }),
        ))?;
    }
    chart.draw_series(std::iter::once(Circle::new((0.0, 0.0), 5, BLACK.filled())))?;
    chart.draw_series(std::iter::once(Text::new(
        "eye e",
        (0.02, -0.12),
        ("sans-serif", common::min_font(1200)),
    )))?;
    chart.draw_series(std::iter::once(Text::new(
        format!("tan(θv/2) = {half_h:.3}"),
        (0.05, 0.86),
        ("sans-serif", common::min_font(1200)),
    )))?;
    chart.draw_series(std::iter::once(Text::new(
        format!("θv = {VFOV}°"),
        (0.08, 0.13),
        ("sans-serif", common::min_font(1200)),
    )))?;
    chart.draw_series(std::iter::once(Text::new(
        "d = x r + y u′ + z f",
        (-0.15, -0.76),
        ("sans-serif", common::min_font(1200)),
    )))?;
    Ok(())
}

/// The thin lens from the side: rays from one film point leave the whole lens and meet
/// at P on the plane of focus; at another depth they fill a disk (the blur).
fn lens_panel<DB: DrawingBackend>(area: &DrawingArea<DB, plotters::coord::Shift>) -> common::Result
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("3. thin lens, R = {RADIUS}, d = {FOCUS}"),
            ("sans-serif", common::min_font(1200) + 2),
        )
        .margin(14)
        .x_label_area_size(56)
        .y_label_area_size(64)
        .build_cartesian_2d(-0.2f32..5.2, -0.45f32..0.45)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("depth along forward")
        .y_desc("up")
        .label_style(("sans-serif", common::min_font(1200)))
        .axis_desc_style(("sans-serif", common::min_font(1200)))
        .x_labels(6)
        .draw()?;
    // The pinhole direction of one film point, slope 0.05 in the side view.
    let slope = 0.05f32;
    let p = (FOCUS, FOCUS * slope);
    for k in 0..=8 {
        let y0 = RADIUS * (2.0 * k as f32 / 8.0 - 1.0);
        let t = 5.0 / FOCUS;
        chart.draw_series(LineSeries::new(
            [(0.0, y0), (5.0, y0 + t * (p.1 - y0))],
            common::palette(0).mix(0.6),
        ))?;
    }
    chart.draw_series(LineSeries::new(
        [(0.0, -RADIUS), (0.0, RADIUS)],
        BLACK.stroke_width(4),
    ))?;
    chart.draw_series(LineSeries::new(
        [(FOCUS, -0.4), (FOCUS, 0.4)],
        common::palette(2).stroke_width(2),
    ))?;
    chart.draw_series(std::iter::once(Circle::new(
        p,
        4,
        common::palette(1).filled(),
    )))?;
    chart.draw_series(std::iter::once(Text::new(
        "plane of focus",
        (FOCUS - 2.75, -0.36),
        ("sans-serif", common::min_font(1200))
            .into_font()
            .color(&common::palette(2)),
    )))?;
    chart.draw_series(std::iter::once(Text::new(
        "P = e + d v",
        (1.2, 0.33),
        ("sans-serif", common::min_font(1200)),
    )))?;
    chart.draw_series(std::iter::once(Text::new(
        "lens, radius R",
        (0.05, -RADIUS - 0.04),
        ("sans-serif", common::min_font(1200)),
    )))?;
    // The blur at depth 4.9 (the back wall): the disk the rays fill there.
    let z = 4.9f32;
    let half = RADIUS * (z - FOCUS) / FOCUS;
    let cy = z * slope;
    chart.draw_series(LineSeries::new(
        [(z, cy - half), (z, cy + half)],
        common::palette(1).stroke_width(3),
    ))?;
    chart.draw_series(std::iter::once(Text::new(
        "2R|z − d|/d",
        (3.1, 0.44),
        ("sans-serif", common::min_font(1200))
            .into_font()
            .color(&common::palette(1)),
    )))?;
    Ok(())
}
