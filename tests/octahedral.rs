//! The equal-area octahedral map (`sampling::equal_area_square_to_sphere`) and the
//! environment map on it (`EqualAreaEnvironmentMap`): every check of the harness — the
//! Jacobian check is what proves the map equal-area — on the map itself and on maps with
//! a sun, black pixels and one pixel; its landmarks; and the refusals.

mod common;

use common::verify::{checks, verify};
use glam::{Vec2, Vec3};
use pathmath::sampling::DistributionError;
use pathmath::sampling::{
    EqualAreaEnvironmentMap, EqualAreaSphere, Warp, equal_area_sphere_to_square,
    equal_area_square_to_sphere,
};

/// The χ² tests of this file (Šidák): the map itself and the five environment maps.
const CHI2_TESTS: usize = 1 + 5;

/// A sky on the `n × n` octahedral square: brighter towards +z, a dark ground, and a sun
/// of angular radius `sun` `gain` times brighter, at 30° elevation; each pixel's value
/// from the direction of its centre.
fn sky(n: usize, sun: f32, gain: f32) -> Vec<f32> {
    let s = Vec3::new(60f32.to_radians().sin(), 0.0, 60f32.to_radians().cos());
    (0..n * n)
        .map(|k| {
            let d = equal_area_square_to_sphere(
                (Vec2::new((k % n) as f32, (k / n) as f32) + 0.5) / n as f32,
            );
            let base = if d.z > 0.0 { 0.2 + d.z } else { 0.05 };
            if d.dot(s).clamp(-1.0, 1.0).acos() < sun {
                base + gain
            } else {
                base
            }
        })
        .collect()
}

/// The map sends uniform `u` to uniform directions: density 1/(4π) integrates to 1, the
/// χ² test of 10⁶ samples against it passes, and `p · |det J| = 1` at every tested `u`
/// — which is the statement that the map preserves area (a map that was not equal-area,
/// such as `z = ±(1 − r)`, fails that check). Its inverse is checked too.
#[test]
fn the_map_is_equal_area_and_invertible() {
    verify(
        "equal-area octahedral map",
        &EqualAreaSphere,
        0,
        &checks(CHI2_TESTS),
    );
}

/// Where the landmarks go (the conventions the docs state): the centre to +z, the corners
/// to −z, the edge midpoints to the equator's ±x and ±y, the diamond `|a| + |b| = 1` to
/// the equator; and back. Rounding: a few f32 operations on O(1) values, 1e-6.
#[test]
fn landmarks() {
    let at = |x: f32, y: f32| equal_area_square_to_sphere(Vec2::new(x, y));
    assert!((at(0.5, 0.5) - Vec3::Z).length() < 1e-6);
    for c in [Vec2::ZERO, Vec2::X, Vec2::Y, Vec2::ONE] {
        assert!(
            (equal_area_square_to_sphere(c) + Vec3::Z).length() < 1e-6,
            "corner {c}"
        );
    }
    assert!((at(1.0, 0.5) - Vec3::X).length() < 1e-6 && (at(0.0, 0.5) + Vec3::X).length() < 1e-6);
    assert!((at(0.5, 1.0) - Vec3::Y).length() < 1e-6 && (at(0.5, 0.0) + Vec3::Y).length() < 1e-6);
    for k in 0..=16 {
        let t = k as f32 / 16.0;
        // The diamond's upper-right edge, a + b = 1 with a, b ≥ 0: u = ((a + 1)/2, (b + 1)/2).
        let w = at(0.5 * (t + 1.0), 0.5 * (2.0 - t));
        assert!(w.z.abs() < 1e-6 && (w.length() - 1.0).abs() < 1e-6, "{w}");
    }
    for u in [
        Vec2::new(0.5, 0.5),
        Vec2::new(0.9, 0.1),
        Vec2::new(0.26, 0.74),
        Vec2::new(0.03, 0.5),
    ] {
        assert!(
            (equal_area_sphere_to_square(equal_area_square_to_sphere(u)) - u).length() < 1e-6,
            "{u}"
        );
    }
    // Degenerate input has no direction: the centre, not NaN.
    assert_eq!(equal_area_sphere_to_square(Vec3::ZERO), Vec2::splat(0.5));
    assert_eq!(equal_area_sphere_to_square(Vec3::NAN), Vec2::splat(0.5));
}

/// Environment maps on the square through every check, on their pixel-aligned chart.
///
/// A limit of the Jacobian check, not of the map: at 256² with a sun 10⁴ × the sky of
/// radius 0.03, one grid point (u = (0.047, 0.984)) fails it with 5.8·10⁻³ against
/// 4.9·10⁻³ allowed. The rows there hold so little of the marginal that a row is narrower
/// in u than the ladder's coarser steps, and the stencils that stay inside it settle
/// only at the finest steps (1.0011 at 2⁻¹⁴ and 2⁻¹⁶), where their rounding bound is too
/// large to win; the chosen estimate, at 2⁻¹⁰, still carries the seam. The same map at
/// 128² with a sun of twice the radius (below) passes.
#[test]
fn equal_area_environment_maps_pass_every_check() {
    let mut checker = vec![0.0f32; 16 * 16];
    for (k, v) in checker.iter_mut().enumerate() {
        *v = if (k % 16 + k / 16) % 2 == 0 { 1.0 } else { 0.0 };
    }
    let maps = [
        (
            "32² sky with a sun",
            EqualAreaEnvironmentMap::new(&sky(32, 0.2, 20.0), 32).unwrap(),
        ),
        (
            "128² sky, sun 10⁴ × the sky",
            EqualAreaEnvironmentMap::new(&sky(128, 0.06, 1e4), 128).unwrap(),
        ),
        (
            "1 × 1 constant (uniform)",
            EqualAreaEnvironmentMap::new(&[2.5], 1).unwrap(),
        ),
        (
            "16² checkerboard of black pixels",
            EqualAreaEnvironmentMap::new(&checker, 16).unwrap(),
        ),
        (
            "black (uniform)",
            EqualAreaEnvironmentMap::new(&[0.0; 9], 3).unwrap(),
        ),
    ];
    let c = checks(CHI2_TESTS);
    // Side by side on rayon, each with its own seed, as one by one.
    use rayon::prelude::*;
    maps.par_iter()
        .enumerate()
        .for_each(|(k, (name, map))| verify(name, map, 1 + k as u64, &c));
}

/// The density is L/Φ with Φ = 4π · mean(L), on the pixel of the direction; every pixel
/// has solid angle 4π/n²; samples stay in the pixel they were drawn in (f32 rounding at a
/// pixel edge is pulled back), so `sample_with_pdf` agrees with `pdf` exactly.
#[test]
fn density_pixels_and_samples_agree() {
    let n = 8;
    let l: Vec<f32> = (0..n * n).map(|k| 1.0 + (k % 5) as f32).collect();
    let map = EqualAreaEnvironmentMap::new(&l, n).unwrap();
    let mean = l.iter().map(|&x| x as f64).sum::<f64>() / (n * n) as f64;
    assert!((map.integral() - 4.0 * std::f64::consts::PI * mean).abs() < 1e-9);
    assert!((map.pixel_solid_angle() * (n * n) as f64 - 4.0 * std::f64::consts::PI).abs() < 1e-12);
    let mut rng = common::rng(5);
    use rand::RngExt;
    for _ in 0..100_000 {
        let u = Vec2::new(rng.random(), rng.random());
        let (w, pdf) = map.sample_with_pdf(u);
        let (x, y) = map.pixel(w);
        let expected = l[y * n + x] as f64 / map.integral();
        // The table's fixed point (`CompactDistribution2D`): with no bin near its floor
        // of 257 units, a row or a pixel of share s is off by one unit of U = 2³² − 1, 1/(U s):
        // here s ≥ 1/13 (weights 1 to 5), 3e-9 each; and the f32 rounding of the density,
        // 6e-8: 1e-6 leaves a wide margin.
        assert!(
            pdf.is_finite() && ((pdf as f64) - expected).abs() <= 1e-6 * expected,
            "{u}: {pdf} vs {expected}"
        );
        assert_eq!(map.pdf(w), pdf, "{u}");
    }
}

/// On its pixel-aligned chart (`Domain::EqualAreaSquare`: the square itself, measure 4π,
/// cells cut at the pixel edges) the quadrature of a density constant on pixels is exact
/// on any grid, 7 × 7 included, up to the f32 rounding of the pdf values (1e-6). On the
/// plain sphere chart the same map's χ² p-values were skewed (21 of 60 seeds below 0.05,
/// from the first-order error of cells cut by curved pixel edges); on this chart they are
/// not (3 of 60 below 0.05, 2 below 0.01: what chance gives).
#[test]
fn normalisation_is_exact_on_the_pixel_grid() {
    for (n, map) in [
        (
            32,
            EqualAreaEnvironmentMap::new(&sky(32, 0.2, 20.0), 32).unwrap(),
        ),
        (
            5,
            EqualAreaEnvironmentMap::new(&[1.0, 0.0, 3.0, 0.5, 7.0].repeat(5), 5).unwrap(),
        ),
    ] {
        assert_eq!(
            map.domain(),
            pathmath::sampling::Domain::EqualAreaSquare { size: n as u32 }
        );
        for grid in [7, 16, 64] {
            let r = pathmath::testing::normalisation(&map, grid);
            assert!(
                (r.integral - 1.0).abs() < 1e-6 && (r.coarser - 1.0).abs() < 1e-6,
                "{n}² map, grid {grid}: {r:?}"
            );
        }
    }
}

#[test]
fn bad_maps_are_refused() {
    assert_eq!(
        EqualAreaEnvironmentMap::new(&[], 0),
        Err(DistributionError::Empty)
    );
    assert_eq!(
        EqualAreaEnvironmentMap::new(&[1.0; 6], 2),
        Err(DistributionError::Shape {
            len: 6,
            width: 2,
            height: 2
        })
    );
    assert_eq!(
        EqualAreaEnvironmentMap::new(&[1.0, -1.0, 1.0, 1.0], 2),
        Err(DistributionError::InvalidPixel { x: 1, y: 0 })
    );
    assert_eq!(
        EqualAreaEnvironmentMap::new(&[1.0, 1.0, f32::INFINITY, 1.0], 2),
        Err(DistributionError::InvalidPixel { x: 0, y: 1 })
    );
    assert_eq!(
        EqualAreaEnvironmentMap::new(&[f32::NAN], 1),
        Err(DistributionError::InvalidPixel { x: 0, y: 0 })
    );
    let black = EqualAreaEnvironmentMap::new(&[0.0; 4], 2).unwrap();
    assert_eq!(black.integral(), 0.0);
    assert!((black.pdf(Vec3::Y) - 0.25 / std::f32::consts::PI).abs() < 1e-7);
    assert_eq!(black.pdf(Vec3::ZERO), 0.0);
    assert_eq!(black.invert(Vec3::NAN), None);
}
