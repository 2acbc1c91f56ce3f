//! §1.6 — the camera: the centre ray, the field of view at the film's edges, the thin
//! lens's plane of focus, and the pinhole as its zero-aperture limit.

mod common;

use glam::{Vec2, Vec3};
use pathmath::camera::{Camera, CameraError};
use pathmath::estimate::RunningStats;
use rand::RngExt;

fn angle(a: Vec3, b: Vec3) -> f32 {
    a.cross(b).length().atan2(a.dot(b))
}

/// Each direction is a few roundings of O(1) values, and an angle from atan2 of them is
/// good to ~4 ulps: 1e-6 rad is ≥ 8× that.
const ANGLE_TOL: f32 = 1e-6;

#[test]
fn centre_ray_and_field_of_view() {
    for (eye, target, up, vfov, aspect) in [
        (Vec3::ZERO, Vec3::NEG_Z, Vec3::Y, 60.0f32, 1.5f32),
        (
            Vec3::new(50.0, 52.0, 295.6),
            Vec3::new(50.0, 52.0 - 0.042612, 294.6),
            Vec3::Y,
            30.0,
            4.0 / 3.0,
        ),
        (
            Vec3::new(0.0, 6.0, 27.5),
            Vec3::new(0.0, -1.5, 2.5),
            Vec3::Y,
            25.0,
            1.5,
        ),
        (
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(-2.0, 0.5, 1.0),
            Vec3::new(0.1, 0.0, 1.0),
            120.0,
            0.5,
        ),
    ] {
        let cam = Camera::pinhole(eye, target, up, vfov, aspect).unwrap();
        let c = cam.ray(Vec2::splat(0.5), Vec2::ZERO);
        assert_eq!(c.origin, eye);
        assert!(
            angle(c.direction, (target - eye).normalize()) <= ANGLE_TOL,
            "centre ray off by {}",
            angle(c.direction, (target - eye).normalize())
        );
        let dir = |x: f32, y: f32| cam.ray(Vec2::new(x, y), Vec2::ZERO).direction;
        let v = angle(dir(0.5, 0.0), dir(0.5, 1.0));
        assert!(
            (v - vfov.to_radians()).abs() <= 2.0 * ANGLE_TOL,
            "vertical fov {} vs {vfov}",
            v.to_degrees()
        );
        let h = angle(dir(0.0, 0.5), dir(1.0, 0.5));
        let expect = 2.0 * (aspect * (0.5 * vfov.to_radians()).tan()).atan();
        assert!(
            (h - expect).abs() <= 2.0 * ANGLE_TOL,
            "horizontal fov {} vs {}",
            h.to_degrees(),
            expect.to_degrees()
        );
        // Corners: the top-left ray points up and to the left of the view.
        let (right, upv, _) = cam.frame();
        assert!(dir(0.0, 0.0).dot(right) < 0.0 && dir(0.0, 0.0).dot(upv) > 0.0);
        // film_of inverts the pinhole mapping.
        let s = Vec2::new(0.3, 0.8);
        let back = cam.film_of(dir(s.x, s.y)).unwrap();
        assert!((back - s).abs().max_element() < 1e-5, "{back} vs {s}");
    }
}

#[test]
fn every_thin_lens_ray_from_one_film_point_meets_the_same_point_of_focus() {
    let mut rng = common::rng(700);
    let (eye, target) = (Vec3::new(0.0, 1.0, 5.0), Vec3::new(0.2, 0.5, -1.0));
    for &(radius, focus) in &[(0.05f32, 3.0f32), (0.5, 6.0), (2.0, 20.0)] {
        let mut lens_spread = RunningStats::new();
        let cam = Camera::thin_lens(eye, target, Vec3::Y, 40.0, 1.5, radius, focus).unwrap();
        let forward = cam.forward();
        for _ in 0..50 {
            let s = Vec2::new(rng.random(), rng.random());
            let pinhole = cam.ray(s, Vec2::splat(0.5)); // the lens centre
            let focus_point = |r: pathmath::camera::Ray| {
                // Intersect with the plane forward · (x − eye) = focus.
                let t = (focus - forward.dot(r.origin - eye)) / forward.dot(r.direction);
                r.at(t)
            };
            let p0 = focus_point(pinhole);
            let mut spread = RunningStats::new();
            for _ in 0..20 {
                let r = cam.ray(s, Vec2::new(rng.random(), rng.random()));
                assert!((r.direction.length() - 1.0).abs() < 1e-6);
                assert!(
                    (r.origin - eye).length() <= radius * (1.0 + 1e-5),
                    "ray leaves from outside the lens"
                );
                // Rounding of points at distance ~focus: a few ulps of focus·(1 + tan).
                let tol = 8.0 * f32::EPSILON * focus * 4.0;
                assert!(
                    (focus_point(r) - p0).length() <= tol,
                    "r = {radius}, d = {focus}: {} apart",
                    (focus_point(r) - p0).length()
                );
                spread.push(((r.origin - eye).length() / radius) as f64);
            }
            lens_spread = lens_spread.merge(&spread);
        }
        // Rays that meet at the focus could still all leave from the eye (a lens that
        // ignores its sample passes everything above): the origins must fill the lens.
        // For a uniform disk of radius R, |p|/R has mean 2/3 and variance 1/18, so over
        // 1000 rays the mean is 2/3 ± 0.0075; 5 standard errors is 0.037. A lens that
        // used only its centre (|p| = 0) or its rim (|p| = R) is 9 and 45 SE away.
        let n = lens_spread.count() as f64;
        assert_eq!(n, 1000.0);
        let se = (1.0f64 / 18.0 / n).sqrt();
        assert!(
            lens_spread.mean().is_finite() && (lens_spread.mean() - 2.0 / 3.0).abs() <= 5.0 * se,
            "r = {radius}: mean |origin − eye| / r = {}",
            lens_spread.mean()
        );
    }
}

#[test]
fn a_zero_aperture_is_the_pinhole() {
    let pin = Camera::pinhole(Vec3::ONE, Vec3::ZERO, Vec3::Z, 45.0, 2.0).unwrap();
    let lens = Camera::thin_lens(Vec3::ONE, Vec3::ZERO, Vec3::Z, 45.0, 2.0, 0.0, 7.0).unwrap();
    let mut rng = common::rng(701);
    for _ in 0..1000 {
        let (s, u) = (
            Vec2::new(rng.random(), rng.random()),
            Vec2::new(rng.random(), rng.random()),
        );
        assert_eq!(pin.ray(s, u), lens.ray(s, u));
    }
}

#[test]
fn bad_cameras_are_refused_clearly() {
    let ok = |r: Result<Camera, CameraError>| r.map(|_| ());
    assert_eq!(
        ok(Camera::pinhole(Vec3::ONE, Vec3::ONE, Vec3::Y, 45.0, 1.0)),
        Err(CameraError::NoViewDirection)
    );
    assert_eq!(
        ok(Camera::pinhole(Vec3::ZERO, Vec3::Y, Vec3::Y, 45.0, 1.0)),
        Err(CameraError::UpParallelToView)
    );
    assert_eq!(
        ok(Camera::pinhole(Vec3::ZERO, Vec3::Z, Vec3::ZERO, 45.0, 1.0)),
        Err(CameraError::UpParallelToView)
    );
    assert_eq!(
        ok(Camera::pinhole(Vec3::ZERO, Vec3::Z, Vec3::Y, 180.0, 1.0)),
        Err(CameraError::FieldOfView(180.0))
    );
    assert_eq!(
        ok(Camera::pinhole(Vec3::ZERO, Vec3::Z, Vec3::Y, 45.0, 0.0)),
        Err(CameraError::Aspect(0.0))
    );
    assert_eq!(
        ok(Camera::thin_lens(
            Vec3::ZERO,
            Vec3::Z,
            Vec3::Y,
            45.0,
            1.0,
            -1.0,
            1.0
        )),
        Err(CameraError::Aperture(-1.0))
    );
    assert_eq!(
        ok(Camera::thin_lens(
            Vec3::ZERO,
            Vec3::Z,
            Vec3::Y,
            45.0,
            1.0,
            0.1,
            0.0
        )),
        Err(CameraError::FocusDistance(0.0))
    );
    assert!(Camera::pinhole(Vec3::ZERO, Vec3::Z, Vec3::Y, f32::NAN, 1.0).is_err());
}

/// A NaN or infinite eye, target or up vector has its own reason, naming the argument.
/// Before, a NaN eye was "the eye and the target are the same point" (the NaN view
/// vector has no direction) and a NaN up vector "parallel to the view direction".
#[test]
fn non_finite_positions_and_directions_are_named() {
    let inf = f32::INFINITY;
    for (eye, target, up, argument) in [
        (Vec3::NAN, Vec3::Z, Vec3::Y, "eye"),
        (Vec3::new(inf, 0.0, 0.0), Vec3::Z, Vec3::Y, "eye"),
        (Vec3::ZERO, Vec3::new(0.0, f32::NAN, 1.0), Vec3::Y, "target"),
        (Vec3::ZERO, Vec3::new(0.0, 0.0, -inf), Vec3::Y, "target"),
        (Vec3::ZERO, Vec3::Z, Vec3::new(f32::NAN, 1.0, 0.0), "up"),
    ] {
        for e in [
            Camera::pinhole(eye, target, up, 45.0, 1.0).unwrap_err(),
            Camera::thin_lens(eye, target, up, 45.0, 1.0, 0.1, 2.0).unwrap_err(),
        ] {
            let message = e.to_string();
            assert!(
                matches!(e, CameraError::NotFinite { argument: a, .. } if a == argument)
                    && message.contains(argument)
                    && message.contains("finite"),
                "eye {eye}, target {target}, up {up}: {e:?}, \"{message}\""
            );
        }
    }
}

#[test]
fn with_lens_keeps_the_view_and_changes_only_the_lens() {
    // The camera rebuilt with another lens is, bit for bit, the camera built with that
    // lens from the start (so the path tracer's --aperture changes nothing else), and the
    // lens is refused exactly as thin_lens refuses it.
    let (eye, target) = (Vec3::new(0.0, 1.0, 3.9), Vec3::new(0.0, 1.0, 0.0));
    let pin = Camera::pinhole(eye, target, Vec3::Y, 40.0, 1.5).unwrap();
    let lens = pin.with_lens(0.15, 3.2).unwrap();
    assert_eq!(
        lens,
        Camera::thin_lens(eye, target, Vec3::Y, 40.0, 1.5, 0.15, 3.2).unwrap()
    );
    assert_eq!((lens.aperture_radius(), lens.focus_distance()), (0.15, 3.2));
    assert_eq!(lens.with_lens(0.0, 1.0).unwrap(), pin);
    assert_eq!(pin.with_lens(-0.1, 1.0), Err(CameraError::Aperture(-0.1)));
    assert_eq!(
        pin.with_lens(0.1, f32::INFINITY),
        Err(CameraError::FocusDistance(f32::INFINITY))
    );
    assert!(pin.with_lens(f32::NAN, 1.0).is_err());
}

/// The pinhole's ray directions, with the film position uniform on [0, 1]², are a warp
/// whose density is `Camera::pdf_direction` (the raster Jacobian): `testing::verify`
/// checks it — normalisation over the sphere, χ² of 10⁶ directions, the Jacobian of the
/// map against 1/pdf by finite differences, the round trip through `film_of` — for a
/// square and a wide, tilted camera. A density without one of its three cosines (the
/// classic `1/(A cos²θ)` of a film seen at distance 1/cos θ but not tilted) fails it.
/// The importance integrates with the film's cosine to 1 (the same check, as the
/// density it is divided by cos θ from, at 64² film points).
#[test]
fn the_pinhole_is_a_warp_whose_density_is_its_raster_jacobian() {
    use pathmath::sampling::{Domain, Warp};
    use pathmath::testing::{Checks, verify};
    struct Film(Camera, bool);
    impl Warp for Film {
        type Point = Vec3;
        fn sample(&self, u: Vec2) -> Vec3 {
            self.0.ray(u, Vec2::splat(0.5)).direction
        }
        fn pdf(&self, w: Vec3) -> f32 {
            let p = self.0.pdf_direction(w);
            if self.1 {
                p * w.dot(self.0.forward())
            } else {
                p
            }
        }
        fn invert(&self, w: Vec3) -> Option<Vec2> {
            self.0.film_of(w)
        }
        fn domain(&self) -> Domain {
            Domain::Sphere
        }
    }
    let square = Camera::pinhole(Vec3::ZERO, Vec3::Z, Vec3::Y, 60.0, 1.0).unwrap();
    let wide = Camera::pinhole(
        Vec3::new(1.0, 2.0, 3.0),
        Vec3::new(0.0, 1.5, 0.0),
        Vec3::Y,
        100.0,
        16.0 / 9.0,
    )
    .unwrap();
    // Side by side on rayon, each with its own seeds, as one by one.
    use rayon::prelude::*;
    [("square", square), ("wide", wide)]
        .into_par_iter()
        .for_each(|(what, cam)| {
            let v = verify(
                &Film(cam, false),
                &Checks::default().tests(2).seed(common::stream_seed(600)),
            );
            assert!(v.passed(), "{what}: {v}");
            let wrong = verify(
                &Film(cam, true),
                &Checks::default().seed(common::stream_seed(601)),
            );
            assert!(
                !wrong.passed(),
                "{what}: a density with a cosine too few passed"
            );
            // ∫ W cos θ dω over the frustum, with dω = cos³θ dA on the image plane at depth 1
            // written out here (not the camera's pdf): the midpoint rule on 256² cells of that
            // plane, (x, y) ∈ [−a tan, a tan] × [−tan, tan], cos θ = 1/√(1 + x² + y²). The
            // integrand W cos⁴θ is 1/A if W is right, so the rule is exact but for f32 rounding
            // (1e-4 leaves a factor of 100 over ~10⁻⁶ per term); a W with cos³θ instead of cos⁴θ
            // (the pdf itself) gives 0.909 on the square camera (tried).
            let (right, up, forward) = cam.frame();
            let half = cam.half_extent();
            let n = 256;
            let cell = (2.0 * half.x as f64 / n as f64) * (2.0 * half.y as f64 / n as f64);
            let mut sum = 0.0f64;
            for i in 0..n * n {
                let x = (((i % n) as f64 + 0.5) / n as f64 * 2.0 - 1.0) * half.x as f64;
                let y = (((i / n) as f64 + 0.5) / n as f64 * 2.0 - 1.0) * half.y as f64;
                let cos = 1.0 / (1.0 + x * x + y * y).sqrt();
                let w = (x as f32 * right + y as f32 * up + forward).normalize();
                sum += cam.importance(w) as f64 * cos * cos.powi(3) * cell;
            }
            assert!(
                sum.is_finite() && (sum - 1.0).abs() < 1e-4,
                "{what}: ∫ W cos θ dω = {sum}"
            );
        });
}

/// A near clip starts each ray that far along its own direction from where it would
/// have started (the eye, or the lens point), and keeps the direction; a negative or
/// non-finite distance is refused.
#[test]
fn a_near_clip_moves_the_origin_along_the_ray() {
    let cam = Camera::pinhole(
        Vec3::new(50.0, 52.0, 295.6),
        Vec3::new(50.0, 50.0, 200.0),
        Vec3::Y,
        40.0,
        1.5,
    )
    .unwrap();
    let clipped = cam.with_near_clip(140.0).unwrap();
    for s in [Vec2::ZERO, Vec2::new(0.3, 0.9), Vec2::ONE] {
        let (a, b) = (
            cam.ray(s, Vec2::splat(0.5)),
            clipped.ray(s, Vec2::splat(0.5)),
        );
        assert_eq!(a.direction, b.direction);
        assert!(
            ((b.origin - a.origin).length() - 140.0).abs() < 1e-3
                && (b.origin - a.origin).normalize().dot(a.direction) > 1.0 - 1e-6
        );
    }
    assert!(cam.with_near_clip(-1.0).is_err() && cam.with_near_clip(f32::NAN).is_err());
    assert_eq!(clipped.near_clip(), 140.0);
}
