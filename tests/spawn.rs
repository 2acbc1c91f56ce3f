//! Ray origins offset by the hit point's error bound (`pathmath::spawn`): on the right
//! side of the true surface, always, at every scale — checked in f64 against the exact
//! surface — where the hit point itself, or the offset rounded to nearest, is not.

mod common;

use pathmath::glam::{DVec3, Vec3};
use pathmath::sequence::Sampler;
use pathmath::spawn::{offset_ray_origin, rounding_error, spawn_segment};

/// A unit vector from two uniforms, in f64.
fn unit(u: f64, v: f64) -> DVec3 {
    let z = 1.0 - 2.0 * u;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = (std::f64::consts::TAU * v).sin_cos();
    DVec3::new(r * c, r * s, z)
}

/// 10⁵ planes at scales 10⁻³ … 10⁴ (log-uniform) and distances from the origin up to
/// 10³ times that, a true point on each computed in f64 and rounded to f32, and rays
/// leaving to both sides: the offset origin is strictly on the ray's side of the true
/// plane (its signed distance computed in f64, whose own rounding, ~10⁻¹⁶ of the
/// coordinates, is 10⁹ times smaller than the offset), every time. The same check on
/// the hit point itself, and on the offset rounded to nearest, fails (asserted, so that
/// the test is shown able to fail: the first thousands of times, the second at least
/// once).
#[test]
fn offset_origins_are_on_the_rays_side_of_the_true_plane() {
    let mut rng = pathmath::sequence::Independent::new(common::stream_seed(400));
    let (mut naive_wrong, mut nearest_wrong, mut checked) = (0, 0, 0);
    for k in 0..100_000u32 {
        rng.start(0, k);
        let scale = 10f64.powf(-3.0 + 7.0 * rng.next_1d() as f64);
        let n_true = unit(rng.next_1d() as f64, rng.next_1d() as f64);
        let origin =
            unit(rng.next_1d() as f64, rng.next_1d() as f64) * scale * 1e3 * rng.next_1d() as f64;
        let q = origin + unit(rng.next_1d() as f64, rng.next_1d() as f64) * scale;
        let exact = q - n_true * (q - origin).dot(n_true);
        let p = exact.as_vec3();
        let n = n_true.as_vec3().normalize();
        for side in [1.0f32, -1.0] {
            let w = (n * side
                + Vec3::new(
                    rng.next_1d() - 0.5,
                    rng.next_1d() - 0.5,
                    rng.next_1d() - 0.5,
                ) * 0.9)
                .normalize();
            let sign = f64::from(w.dot(n).signum());
            let dist = |o: Vec3| (o.as_dvec3() - exact).dot(n_true) * sign;
            let o = offset_ray_origin(p, rounding_error(p), n, w);
            assert!(
                o.is_finite() && dist(o) > 0.0,
                "plane {n_true} through {exact}: origin {o} is {} on the wrong side for w = {w}",
                dist(o)
            );
            naive_wrong += (dist(p) <= 0.0) as u32;
            let d = n.abs().dot(rounding_error(p));
            nearest_wrong += (dist(p + n * (d * w.dot(n).signum())) <= 0.0) as u32;
            checked += 1;
        }
    }
    println!(
        "{checked} rays: the hit point itself on the wrong side {naive_wrong} times, the offset rounded to nearest {nearest_wrong} times"
    );
    assert!(
        naive_wrong > 1000 && nearest_wrong > 0,
        "the check must be able to fail: {naive_wrong}, {nearest_wrong}"
    );
}

/// Spheres of radius 10⁻² … 10³ centred up to 10³ away: true points on them in f64,
/// rounded; rays leaving outwards start strictly outside the true sphere and rays going
/// in strictly inside (distance from the centre in f64). Curvature moves the surface by
/// `d²/(2r)` over the offset `d ≈ 10⁻⁷ |p|`, far below the margin. The rounded hit point
/// itself is on the wrong side for about half of the rays (asserted above 10⁴ of 2·10⁵,
/// so that the check is shown able to fail).
#[test]
fn offset_origins_leave_true_spheres_on_the_right_side() {
    let mut rng = pathmath::sequence::Independent::new(common::stream_seed(401));
    let mut naive_wrong = 0u32;
    for k in 0..100_000u32 {
        rng.start(1, k);
        let r = 10f64.powf(-2.0 + 5.0 * rng.next_1d() as f64);
        let c = unit(rng.next_1d() as f64, rng.next_1d() as f64) * 1e3 * rng.next_1d() as f64;
        let exact = c + unit(rng.next_1d() as f64, rng.next_1d() as f64) * r;
        let p = exact.as_vec3();
        let n = (exact - c).normalize().as_vec3().normalize();
        for side in [1.0f32, -1.0] {
            let o = offset_ray_origin(p, rounding_error(p), n, n * side);
            let out = (o.as_dvec3() - c).length() - r;
            assert!(
                out * f64::from(side) > 0.0,
                "sphere r = {r} at {c}: origin {o} at {out} from the surface, side {side}"
            );
            naive_wrong += (((p.as_dvec3() - c).length() - r) * f64::from(side) <= 0.0) as u32;
        }
    }
    println!("the hit point itself on the wrong side {naive_wrong} of 200000 times");
    assert!(
        naive_wrong > 10_000,
        "the check must be able to fail: {naive_wrong}"
    );
}

/// Shadow segments between a floor point and a point of a light above it, at scales
/// 10⁻² … 10⁴: the segment starts strictly above the true floor and ends strictly below
/// the true light plane, so neither end's surface can occlude it.
#[test]
fn shadow_segments_stop_short_of_both_surfaces() {
    let mut rng = pathmath::sequence::Independent::new(common::stream_seed(402));
    for k in 0..100_000u32 {
        rng.start(2, k);
        let scale = 10f64.powf(-2.0 + 6.0 * rng.next_1d() as f64);
        let (h0, h1) = (
            scale * (rng.next_1d() as f64 - 0.5),
            scale * (1.0 + rng.next_1d() as f64),
        );
        let a = DVec3::new(
            scale * (rng.next_1d() as f64 - 0.5) * 10.0,
            h0,
            scale * (rng.next_1d() as f64 - 0.5) * 10.0,
        );
        let b = DVec3::new(
            scale * (rng.next_1d() as f64 - 0.5) * 10.0,
            h1,
            scale * (rng.next_1d() as f64 - 0.5) * 10.0,
        );
        let (pa, pb) = (a.as_vec3(), b.as_vec3());
        let (ray, t_max) = spawn_segment(
            pa,
            rounding_error(pa),
            Vec3::Y,
            pb,
            rounding_error(pb),
            Vec3::NEG_Y,
        )
        .expect("distinct points");
        let end = ray.origin.as_dvec3() + ray.direction.as_dvec3() * f64::from(t_max);
        assert!(
            ray.origin.as_dvec3().y > h0 && end.y < h1,
            "segment {a} → {b}: starts {} above the floor, ends {} below the light",
            ray.origin.as_dvec3().y - h0,
            h1 - end.y
        );
        assert!(t_max > 0.0 && f64::from(t_max) < (b - a).length());
    }
}

/// An error bound is a magnitude: a negative one (a caller's sign slip) must not move the
/// origin back below the surface it leaves. From y = 0 upwards with the "bound" −10⁻³ in
/// every coordinate, the origin is above the floor by at least 10⁻³ (the bound's size).
#[test]
fn a_negative_error_bound_still_lifts_the_origin() {
    let up = offset_ray_origin(Vec3::ZERO, Vec3::splat(-1e-3), Vec3::Y, Vec3::Y);
    assert!(up.is_finite() && up.y >= 1e-3, "{up}");
    let down = offset_ray_origin(Vec3::ZERO, Vec3::splat(-1e-3), Vec3::Y, Vec3::NEG_Y);
    assert!(down.is_finite() && down.y <= -1e-3, "{down}");
}

/// The shadow segment between two surface points as `Shapes::unoccluded` tests it: from
/// a floor point to points of a ceiling light and of a sphere light, the light's own
/// shape and the floor never block it (at every one of 10⁴ pairs, with the light's shape
/// *not* skipped), and a blocker between them always does.
#[test]
fn shadow_segments_between_surface_points_see_only_what_is_between() {
    use pathmath::shape::{Quad, Shape, Shapes, Sphere};
    let floor = Quad::new(DVec3::new(-1.0, 0.0, -1.0), DVec3::Z * 2.0, DVec3::X * 2.0).unwrap();
    let lamp = Quad::new(
        DVec3::new(-0.25, 1.98, -0.25),
        DVec3::X * 0.5,
        DVec3::Z * 0.5,
    )
    .unwrap();
    let bulb = Sphere::new(DVec3::new(0.7, 1.5, 0.2), 0.1).unwrap();
    let shapes = Shapes::new([Shape::from(floor), Shape::from(lamp), Shape::from(bulb)]);
    let blocker = Sphere::new(DVec3::new(0.0, 1.0, 0.0), 0.3).unwrap();
    let blocked = Shapes::new([
        Shape::from(floor),
        Shape::from(lamp),
        Shape::from(bulb),
        Shape::from(blocker),
    ]);
    let mut rng = pathmath::sequence::Independent::new(common::stream_seed(401));
    let (mut open, mut shut) = (0, 0);
    for k in 0..10_000u32 {
        rng.start(1, k);
        let from_o = Vec3::new(rng.next_1d() * 1.6 - 0.8, 1.0, rng.next_1d() * 1.6 - 0.8);
        let from = shapes
            .intersect(from_o, Vec3::NEG_Y, f64::INFINITY)
            .unwrap()
            .surface;
        for target in [1usize, 2] {
            let aim = match target {
                1 => Vec3::new(rng.next_1d() * 0.5 - 0.25, 1.98, rng.next_1d() * 0.5 - 0.25),
                _ => {
                    let n = Vec3::new(rng.next_1d() - 0.5, -1.0, rng.next_1d() - 0.5).normalize();
                    Vec3::new(0.7, 1.5, 0.2) + 0.1 * n
                }
            };
            let d = (aim - from.point).normalize();
            let Some(to) = shapes.intersect(from.point + d * 1e-3, d, f64::INFINITY) else {
                continue;
            };
            if to.shape != target {
                continue;
            }
            assert!(
                shapes.unoccluded(&from, &to.surface, None),
                "from {} to {} (shape {target}) blocked",
                from.point,
                to.surface.point
            );
            open += 1;
            // Whether the blocker is between, by a ray of its own (from 10⁻³ above the
            // floor to 2·10⁻³ before the light: the blocker is 0.4 from both).
            if blocked.any_hit(from.point + d * 1e-3, d, (to.t - 2e-3).max(0.0), None) {
                assert!(
                    !blocked.unoccluded(&from, &to.surface, None),
                    "a blocker was missed"
                );
                shut += 1;
            }
        }
    }
    assert!(
        open > 15_000 && shut > 1000,
        "{open} segments checked, {shut} blocked"
    );
}
