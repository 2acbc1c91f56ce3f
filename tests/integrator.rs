//! `testing::verify_integrator`: the reference path tracer passes it, every wrong
//! integrator of `testing::wrong::integrators` fails it in the scene the table names, an
//! unbiased estimator too noisy to resolve anything fails it, and the closed forms'
//! assumptions about the scenes hold (checked on the library's own geometry).

mod common;

use std::time::Instant;

use pathmath::camera::{Camera, Ray};
use pathmath::glam::{DVec3, Vec2, Vec3};
use pathmath::light::Light;
use pathmath::sequence::{Independent, Sampler};
use pathmath::shape::Shape;
use pathmath::testing::wrong::integrators::WrongIntegrator;
use pathmath::testing::{
    IntegratorChecks, Scene, analytic_scenes, reference_radiance, verify_integrator,
    verify_integrator_on,
};

fn scene(name: &str) -> &'static Scene {
    analytic_scenes()
        .iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("no scene {name:?}"))
}

/// The reference path tracer passes, under the seed of this test's stream (fixed for a
/// plain `cargo test`, another for each `PATHMATH_TEST_SEED`). It can fail: the
/// wrong integrators below are this tracer with one line changed, and each fails.
#[test]
fn the_reference_integrator_passes() {
    let checks = IntegratorChecks::default().seed(common::stream_seed(4501));
    let start = Instant::now();
    let report = verify_integrator(reference_radiance, &checks);
    let secs = start.elapsed().as_secs_f64();
    assert!(report.passed(), "{report}");
    assert_eq!(report.scenes.len(), 12);
    assert!(report.failures().is_empty());
    println!("{report}\n({secs:.2} s on this run's threads)");
}

/// Every wrong integrator fails, with the defaults, in the scene the table names, by a
/// bias (its comparisons fail, not only its resolution). Each is run on that scene alone:
/// a tenth of the work, and the scene's comparisons are held to a level shared by fewer
/// of them, so a bias that fails the whole table fails here. The smallest whole-image
/// bias in a named scene is 9.9 % (the MIS weight without the selection probability, 91
/// standard errors): no mistake of the table is near the edge.
#[test]
fn every_wrong_integrator_fails_where_the_table_says() {
    let checks = IntegratorChecks::default();
    let all = analytic_scenes();
    for wrong in WrongIntegrator::ALL {
        let named = wrong.caught_by();
        let k = all
            .iter()
            .position(|s| s.name == named)
            .unwrap_or_else(|| panic!("{wrong:?}: no scene {named:?}"));
        let report = verify_integrator_on(
            |s, r, x, c| wrong.radiance(s, r, x, c),
            &all[k..=k],
            &checks,
        );
        let scene = report.scene(named).expect("the scene it ran on");
        assert!(
            !report.passed() && report.failures().contains(&named) && scene.biased(),
            "{wrong:?} is not caught by a bias in {named:?}:\n{report}"
        );
        let worst = scene.worst_region().expect("regions");
        println!(
            "{wrong:?}: {named}: bias {:+.2} % (z = {:+.0}), worst region {:+.2} % (z = {:+.0})",
            100.0 * scene.image.relative_bias(),
            scene.image.z(),
            100.0 * worst.relative_bias(),
            worst.z(),
        );
    }
}

/// Twenty randomisations besides the default (`IntegratorChecks::default().seed(k)`,
/// k = 1 … 20): the reference fails at most 2 of them. Each run is at α = 1 %, so
/// failures are Binomial(20, ≤ 0.01): P(≥ 3) ≤ 0.1 %. About a minute of CPU time; run
/// with `--ignored`.
#[test]
#[ignore = "twenty runs of the harness: cargo test --release --test integrator -- --ignored"]
fn the_reference_passes_twenty_seeds() {
    let mut failed = Vec::new();
    for k in 1..=20u64 {
        let report = verify_integrator(reference_radiance, &IntegratorChecks::default().seed(k));
        let worst = report
            .scenes
            .iter()
            .flat_map(|s| s.regions.iter().chain([&s.image]))
            .map(|c| c.z().abs())
            .filter(|z| z.is_finite())
            .fold(0.0, f64::max);
        println!(
            "seed {k}: passed {}, largest finite |z| {worst:.2}",
            report.passed()
        );
        if !report.passed() {
            println!("{report}");
            failed.push(k);
        }
    }
    println!("{} of 20 seeds failed: {failed:?}", failed.len());
    assert!(failed.len() <= 2, "seeds {failed:?} fail");
}

/// A verification too noisy to see a bias checks nothing, and fails: the closed form
/// itself, times `K` with probability `1/K` and 0 otherwise (unbiased, with a relative
/// σ of `√(K − 1)` per path), fails every scene as not resolved at `K = 10⁴` (its
/// standard errors are ~100× the reference's: a 2 % bias is ~1 standard error), and
/// passes with the exact closed form (`K = 1`).
#[test]
fn an_estimator_too_noisy_to_resolve_fails() {
    let scenes = &analytic_scenes()[..3];
    let lottery = |k: f32| {
        move |s: &Scene, r: Ray, x: &mut dyn Sampler, _: &mut Independent| {
            let win = x.next_1d() < 1.0 / k;
            s.expected(&r).as_vec3() * if win { k } else { 0.0 }
        }
    };
    let checks = IntegratorChecks::default();
    let report = verify_integrator_on(lottery(1e4), scenes, &checks);
    assert!(
        report.scenes.iter().all(|s| !s.resolved() && !s.passed()),
        "{report}"
    );
    let report = verify_integrator_on(lottery(1.0), scenes, &checks);
    assert!(report.passed(), "{report}");
}

/// The same seed gives the same report, comparison for comparison, whatever the
/// threads did.
#[test]
fn the_harness_is_deterministic() {
    let scenes = &analytic_scenes()[..2];
    let checks = IntegratorChecks::default().seed(3);
    let a = verify_integrator_on(reference_radiance, scenes, &checks);
    let b = verify_integrator_on(reference_radiance, scenes, &checks);
    for (x, y) in a.scenes.iter().zip(&b.scenes) {
        assert_eq!(x.image, y.image);
        assert_eq!(x.regions, y.regions);
    }
}

/// The first point the camera ray through film position `s` meets in `scene`, if it is
/// on shape `k`.
fn hit_on(scene: &Scene, s: Vec2, k: usize) -> Option<DVec3> {
    let ray = scene.camera.ray(s, Vec2::splat(0.5));
    let hit = scene
        .shapes
        .intersect(ray.origin, ray.direction, f64::INFINITY)?;
    (hit.shape == k).then(|| ray.origin.as_dvec3() + hit.t * ray.direction.as_dvec3())
}

/// Film positions: the pixel corners and centres of a 32 × 32 film.
fn film_points() -> impl Iterator<Item = Vec2> {
    (0..=64u32).flat_map(|i| (0..=64u32).map(move |j| Vec2::new(i as f32, j as f32) / 64.0))
}

/// The direct scenes' cameras see only their floors (shape 0): every ray through a
/// pixel's corner or centre meets the floor first, so the closed forms' other branches
/// (a light, the screen, the sky seen directly) are never what a pixel is compared with.
#[test]
fn the_direct_cameras_see_only_the_floor() {
    for name in [
        "direct: a quad light behind a screen",
        "direct: a quad light and a sphere light",
        "direct: a sky with a sun",
    ] {
        let s = scene(name);
        for p in film_points() {
            assert!(
                hit_on(s, p, 0).is_some(),
                "{name}: the ray through {p} misses the floor"
            );
        }
    }
}

/// The two-light scene's closed form adds both lights' unoccluded irradiances: from
/// every floor point a pixel corner or centre sees, the segments to 16 × 16 points of
/// the quad light (a grid) and to 16 × 16 points of the sphere light that face the
/// point (the light's own samples) meet neither the other light nor anything else, by
/// the library's intersection.
#[test]
fn the_two_lights_never_hide_each_other() {
    let s = scene("direct: a quad light and a sphere light");
    let (Shape::Quad(quad), Shape::Sphere(ball)) =
        (*s.shapes.get(1).unwrap().0, *s.shapes.get(2).unwrap().0)
    else {
        panic!("shape 1 is the quad light, shape 2 the sphere light");
    };
    let ball_light = Light::from(Shape::Sphere(ball));
    let grid = |n: u32| {
        (0..n).flat_map(move |i| {
            (0..n).map(move |j| ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64))
        })
    };
    let mut checked = 0;
    for f in film_points() {
        let p = hit_on(s, f, 0).expect("the floor") + DVec3::new(0.0, 1e-9, 0.0);
        for (a, b) in grid(16) {
            let q = quad.point(a, b);
            assert!(
                ball.intersect(p, q - p, 1.0).is_none(),
                "the sphere hides the quad at {q} from {p}"
            );
            let ls = ball_light
                .sample(p.as_vec3(), Vec2::new(a as f32, b as f32))
                .expect("a sample of the sphere light");
            let d = ls.point - p;
            assert!(
                quad.intersect(p, d, 1.0).is_none(),
                "the quad hides the sphere at {} from {p}",
                ls.point
            );
            checked += 2;
        }
    }
    assert!(checked > 2_000_000);
}

/// The screen scene's closed form (the light less the screen's shadow on its plane, by
/// Lambert's formula) against the irradiance integrated over the light by brute force:
/// the midpoint rule on 512 × 512 cells of the light, each cell's visibility from the
/// floor point by the library's intersection with the screen. The shadow's edge crosses
/// cells, each of which the rule counts wholly in or out: at most 512 cells of 512²,
/// half of each wrong on average, bound `512 · ½ / 512² ≈ 10⁻³` of the light's
/// irradiance; the tolerance is 2·10⁻³ of it. A screen's shadow scaled by the wrong
/// ratio of heights (the floor's distance over the screen's, say) is off by 10 % and
/// more.
#[test]
fn the_screened_light_is_the_light_less_the_screens_shadow() {
    let s = scene("direct: a quad light behind a screen");
    let (Shape::Quad(light), Shape::Quad(screen)) =
        (*s.shapes.get(1).unwrap().0, *s.shapes.get(2).unwrap().0)
    else {
        panic!("shape 1 is the light, shape 2 the screen");
    };
    let radiance = s.lights.area_lights()[0].radiance.x as f64;
    let n = 512;
    for (i, j) in [(2u32, 3u32), (8, 16), (16, 16), (24, 8), (30, 29), (16, 30)] {
        let f = Camera::film((i, j), Vec2::splat(0.5), 32, 32);
        let ray = s.camera.ray(f, Vec2::splat(0.5));
        let p = hit_on(s, f, 0).expect("the floor");
        let (mut e, mut full) = (0.0, 0.0);
        for a in 0..n {
            for b in 0..n {
                let q = light.point((a as f64 + 0.5) / n as f64, (b as f64 + 0.5) / n as f64);
                let d = q - p;
                let r2 = d.length_squared();
                // cos at the floor (normal +y) times cos at the light (normal ±y), over r².
                let g = d.y * d.y / (r2 * r2);
                let de = radiance * g * light.area() / (n * n) as f64;
                full += de;
                if screen.intersect(p, d, 1.0).is_none() {
                    e += de;
                }
            }
        }
        let closed = s.expected(&ray).x * std::f64::consts::PI / 0.5;
        assert!(
            closed.is_finite() && e > 0.0 && e < full,
            "pixel ({i}, {j}): E = {e}, unscreened {full}"
        );
        assert!(
            (closed - e).abs() <= 2e-3 * full,
            "pixel ({i}, {j}): closed form {closed:.6}, brute force {e:.6} (unscreened {full:.6})"
        );
    }
}

/// The glass the eye of the inside-glass scene sits in: the eye is its centre exactly,
/// so every camera ray meets it at normal incidence (the normal at the hit is the ray's
/// direction to f32 rounding), as its closed form `η²` needs; and the sun of the sky
/// scene is its map's first two rows, 35° from the zenith, wholly above the floor's
/// horizon (the closed form's cap).
#[test]
fn the_inside_glass_eye_is_at_the_centre_and_the_sun_is_above_the_horizon() {
    let s = scene("white furnace seen from inside glass");
    let Shape::Sphere(glass) = *s.shapes.get(0).unwrap().0 else {
        panic!("shape 0 is the glass");
    };
    assert_eq!(s.camera.eye().as_dvec3(), glass.centre());
    for f in film_points() {
        let ray = s.camera.ray(f, Vec2::splat(0.5));
        let hit = s
            .shapes
            .intersect(ray.origin, ray.direction, f64::INFINITY)
            .unwrap();
        assert_eq!(hit.shape, 0);
        assert!(
            hit.surface.normal.dot(ray.direction) > 1.0 - 1e-6,
            "not normal incidence at {f}"
        );
    }
    let sky = scene("direct: a sky with a sun")
        .lights
        .sky()
        .expect("a sky");
    let (w, h) = sky.map().size();
    assert_eq!((w, h), (1, 64));
    let sun = sky.frame().n;
    let half_angle = std::f32::consts::PI * 2.0 / 64.0;
    assert!(sun.y > half_angle.sin() && (sun.y - 35f32.to_radians().cos()).abs() < 1e-6);
    let (bright, dim) = (sky.radiance_and_pdf(sun).0, sky.radiance_and_pdf(Vec3::Y).0);
    assert!(bright.x > 200.0 && dim.x == 0.5, "{bright} {dim}");
}
