//! Environment maps (`sampling::EnvironmentMap`): every check of the harness on maps
//! that stress the lat-long grid (poles, black pixels and rows, a sun 10⁴ times the sky,
//! sizes that divide nothing), exact normalisation on the pixel-aligned chart, and wrong
//! maps that the harness must reject.

mod common;

use std::f64::consts::PI;

use common::verify::{checks, verify};
use glam::{Vec2, Vec3};
use pathmath::frame::Frame;
use pathmath::light::EnvironmentLight;
use pathmath::sampling::{Distribution2D, DistributionError, Domain, EnvironmentMap, Warp};
use pathmath::testing;

/// A sky of `w × h`: a gradient from the horizon up, a dark ground, and a sun of radius
/// `sun` (radians) `sun_gain` times brighter, at 30° elevation.
fn sky(w: usize, h: usize, sun: f64, sun_gain: f32, ground: f32) -> Vec<f32> {
    let sun_dir = (PI / 3.0, 1.0f64);
    (0..w * h)
        .map(|k| {
            let (x, y) = (k % w, k / w);
            let (phi, theta) = (
                2.0 * PI * (x as f64 + 0.5) / w as f64,
                PI * (y as f64 + 0.5) / h as f64,
            );
            let d = [
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ];
            let s = [
                sun_dir.0.sin() * sun_dir.1.cos(),
                sun_dir.0.sin() * sun_dir.1.sin(),
                sun_dir.0.cos(),
            ];
            let angle = (d[0] * s[0] + d[1] * s[1] + d[2] * s[2])
                .clamp(-1.0, 1.0)
                .acos();
            let base = if d[2] > 0.0 {
                0.2 + d[2] as f32
            } else {
                ground
            };
            if angle < sun { base + sun_gain } else { base }
        })
        .collect()
}

/// The maps every test below runs on.
fn maps() -> Vec<(&'static str, EnvironmentMap)> {
    let (w, h) = (37, 23);
    let mut checker = vec![0.0f32; 16 * 8];
    for (k, v) in checker.iter_mut().enumerate() {
        *v = if (k % 16 + k / 16) % 2 == 0 { 1.0 } else { 0.0 };
    }
    vec![
        (
            "37 × 23 sky with a sun",
            EnvironmentMap::new(&sky(w, h, 0.2, 20.0, 0.05), w, h).unwrap(),
        ),
        (
            "512 × 256 sky, sun 10⁴ × the sky, black ground",
            EnvironmentMap::new(&sky(512, 256, 0.02, 1e4, 0.0), 512, 256).unwrap(),
        ),
        (
            "1 × 1 constant (uniform)",
            EnvironmentMap::new(&[2.5], 1, 1).unwrap(),
        ),
        (
            "1 × 64 rows only",
            EnvironmentMap::new(
                &(0..64)
                    .map(|y| (y as f32 * 0.37).sin().abs())
                    .collect::<Vec<_>>(),
                1,
                64,
            )
            .unwrap(),
        ),
        (
            "16 × 8 checkerboard of black pixels",
            EnvironmentMap::new(&checker, 16, 8).unwrap(),
        ),
        (
            "black (uniform)",
            EnvironmentMap::new(&[0.0; 6], 3, 2).unwrap(),
        ),
    ]
}

/// Every map through `testing::verify` with the defaults (χ² at 10⁶ samples, Šidák over
/// the maps here; what that resolves is the book's detection table, chapter 1.4).
#[test]
fn environment_maps_pass_every_check() {
    let maps = maps();
    let c = checks(maps.len());
    for (k, (name, map)) in maps.iter().enumerate() {
        verify(name, map, k as u64, &c);
    }
}

/// On the pixel-aligned chart the quadrature is exact for a density constant on pixels,
/// whatever the grid: ∫ pdf = 1 to the pdf's f32 rounding (≤ 6e-8 relative per value,
/// summed in f64: 10⁻⁶ is 16 of them) even on a 7 × 7 grid, whose cells cut every pixel
/// of the 37 × 23 map. The midpoint rule on [`Domain::Sphere`]'s chart is off by ~1 % on
/// such a map (`tests/harness.rs`, `an_environment_map_normalises_at_every_resolution`),
/// so this asserts the alignment, not luck: a chart cut off the pixel edges fails it.
#[test]
fn normalisation_is_exact_on_the_pixel_grid() {
    for (name, map) in maps() {
        for n in [7, 32, 128] {
            let r = testing::normalisation(&map, n);
            for i in [r.integral, r.coarse, r.coarser] {
                assert!(
                    i.is_finite() && (i - 1.0).abs() < 1e-6,
                    "{name}, n = {n}: ∫ pdf = {i:.9}"
                );
            }
        }
        // The map's own total is the sum of its pixels' radiance × solid angle.
        let (w, h) = map.size();
        let solid: f64 = (0..h).map(|y| map.pixel_solid_angle(y) * w as f64).sum();
        assert!(
            (solid - 4.0 * PI).abs() < 1e-12,
            "{name}: the pixels cover {solid}"
        );
    }
}

/// Samples from one warp, scored with another's pdf: a user's bug of known kind.
struct Mixed<S, P> {
    sampler: S,
    scorer: P,
}

impl<S: Warp<Point = Vec3>, P: Warp<Point = Vec3>> Warp for Mixed<S, P> {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        self.sampler.sample(u)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        self.scorer.pdf(w)
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        self.sampler.invert(w)
    }
    fn domain(&self) -> Domain {
        self.scorer.domain()
    }
}

/// `map`'s density looked up half a pixel off in φ (pixel centres taken at `2π x/w`).
struct HalfPixelOff<'a>(&'a EnvironmentMap);

impl Warp for HalfPixelOff<'_> {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        self.0.sample(u)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        let a = -PI as f32 / self.0.size().0 as f32;
        self.0.pdf(Vec3::new(
            w.x * a.cos() - w.y * a.sin(),
            w.x * a.sin() + w.y * a.cos(),
            w.z,
        ))
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        self.0.invert(w)
    }
    fn domain(&self) -> Domain {
        self.0.domain()
    }
}

/// pbrt-v3's lat-long light: `(u, v)` from the table `L sin θ_centre`, then
/// `common::SinThetaMap` (`θ = π v`, `φ = 2π u`, density `p(u, v) / (2π² sin θ)`) —
/// correct, but not constant on a pixel (it varies as `sin θ_centre / sin θ` within a
/// row, without bound at the poles). Declared on the pixel-aligned domain.
fn sin_theta_map(l: &[f32], w: usize, h: usize) -> common::SinThetaMap {
    let f: Vec<f32> = l
        .iter()
        .enumerate()
        .map(|(k, &v)| v * (PI * ((k / w) as f64 + 0.5) / h as f64).sin() as f32)
        .collect();
    common::SinThetaMap {
        table: pathmath::sampling::Distribution2D::new(&f, w, h).unwrap(),
        domain: Domain::LatLong {
            width: w as u32,
            height: h as u32,
        },
    }
}

/// The bugs a user makes writing an environment map, each rejected, by the checks that
/// can see it, on the 37 × 23 sky (sun 20 × the sky, 0.2 rad):
/// * the pixel chosen in proportion to `L` alone, forgetting its solid angle `ΔΩ ∝ Δz`:
///   the polar rows get up to 1/sin θ ≈ 7× their share; χ² and the Jacobian (the pdf is
///   off by that factor) must see it;
/// * the density looked up half a pixel off in φ: at the sun's edge the neighbouring
///   pixel is 20× brighter, so the Jacobian sees the wrong pixel's pdf and χ² the mass
///   moved by half a pixel (the sun has 34 pixels, its edge about half of them);
/// * pbrt-v3's sampling (`θ = π v` from a `sin θ_centre` table) scored with the exact
///   map's density: up to 1/sin θ off inside polar pixels, a few % in mid rows.
///
/// And the correct pbrt-v3 form (its own density) passes on the same pixel-aligned chart,
/// where its density varies inside pixels: graded next to the poles, where that density
/// grows like 1/sin θ, the chart's midpoint rule integrates it to 3·10⁻⁵ at the default
/// grids (on [`Domain::Sphere`]'s chart, to ~2·10⁻²; ungraded, to 7·10⁻⁴, which failed).
#[test]
fn the_harness_rejects_wrong_environment_maps() {
    let (w, h) = (37, 23);
    let l = sky(w, h, 0.2, 20.0, 0.05);
    let right = EnvironmentMap::new(&l, w, h).unwrap();
    // Weights L/Δz: the map then draws pixels in proportion to L.
    let dz = |y: usize| (PI * y as f64 / h as f64).cos() - (PI * (y + 1) as f64 / h as f64).cos();
    let no_solid_angle = EnvironmentMap::new(
        &l.iter()
            .enumerate()
            .map(|(k, &v)| (v as f64 / dz(k / w)) as f32)
            .collect::<Vec<_>>(),
        w,
        h,
    )
    .unwrap();
    let c = checks(4).seed(common::stream_seed(0xe4));
    let rejected = |v: &testing::Verification| {
        [
            v.chi_square.passed(),
            v.jacobian.as_ref().is_some_and(|j| j.passed()),
        ]
        .map(|p| !p)
    };

    let v = testing::verify(
        &Mixed {
            sampler: no_solid_angle.clone(),
            scorer: right.clone(),
        },
        &c,
    );
    println!("forgot ΔΩ: {v}");
    assert_eq!(rejected(&v), [true, true], "forgot ΔΩ:\n{v}");
    let v = testing::verify(&HalfPixelOff(&right), &c);
    println!("half a pixel off: {v}");
    assert_eq!(rejected(&v), [true, true], "half a pixel off:\n{v}");
    let v = testing::verify(
        &Mixed {
            sampler: sin_theta_map(&l, w, h),
            scorer: right.clone(),
        },
        &c.not_invertible(),
    );
    println!("sin θ sampling, hat-box density: {v}");
    assert_eq!(
        rejected(&v),
        [true, true],
        "sin θ sampling, hat-box density:\n{v}"
    );
    let v = testing::verify(&sin_theta_map(&l, w, h), &c);
    println!("pbrt-v3: {v}");
    assert!(v.passed(), "pbrt-v3's form is correct:\n{v}");
}

/// A bad sky pixel is named by its column and row `(x, y)`, as an image editor shows it,
/// not by its index in the table; the tables themselves (`Distribution2D`, …) keep the
/// index of the weight. Before, every one of these was `InvalidWeight(y · width + x)`.
#[test]
fn a_bad_sky_pixel_is_named_by_its_column_and_row() {
    // 3 × 2 maps with one bad value at (x, y) = (1, 1), index 4.
    for bad in [f32::NAN, -1.0, f32::INFINITY] {
        let mut l = vec![1.0f32; 6];
        l[4] = bad;
        let from_fn =
            EnvironmentMap::from_fn(3, 2, |x, y| if (x, y) == (1, 1) { bad } else { 1.0 });
        let mut rgb = vec![Vec3::ONE; 6];
        rgb[4] = Vec3::new(1.0, bad, 1.0);
        let light = EnvironmentLight::new(rgb, 3, 2, Frame::from_normal(Vec3::Z));
        for (name, e) in [
            (
                "EnvironmentMap::new",
                EnvironmentMap::new(&l, 3, 2).unwrap_err(),
            ),
            ("EnvironmentMap::from_fn", from_fn.unwrap_err()),
            ("EnvironmentLight::new", light.unwrap_err()),
        ] {
            let message = e.to_string();
            assert!(
                e == DistributionError::InvalidPixel { x: 1, y: 1 }
                    && message.contains("x = 1, y = 1"),
                "{name} with {bad}: {e:?}, \"{message}\""
            );
        }
        assert_eq!(
            Distribution2D::new(&l, 3, 2).unwrap_err(),
            DistributionError::InvalidWeight(4)
        );
    }
}
