//! Ray–shape intersection (`pathmath::shape`): rays aimed at points of a sphere or a quad
//! hit them at their distance, with an error bound that contains the point; rays aimed
//! beside them miss. The points are made in f64 from the shape's own parameters (a
//! direction from the centre, the quad's `s` and `v`), not by the code under test.

mod common;

use pathmath::glam::DVec3;
use pathmath::shape::{Quad, Shape, ShapeError, Shapes, Sphere, SurfacePoint};
use rand::RngExt;

/// A unit vector from two uniforms, in f64.
fn unit(u: f64, v: f64) -> DVec3 {
    let z = 1.0 - 2.0 * u;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = (std::f64::consts::TAU * v).sin_cos();
    DVec3::new(r * c, r * s, z)
}

/// The surface point contains `target` within its error bound, in every coordinate.
fn contains(at: &SurfacePoint, target: DVec3) -> bool {
    (at.point.as_dvec3() - target)
        .abs()
        .cmple(at.error.as_dvec3())
        .all()
}

/// The hit's normal is `want` (a unit f64 vector) to `2⁻²²` in each component: the f32
/// rounding of a unit vector moves a component by at most `2⁻²⁴`, and the f64 normal it
/// rounds is off by the point's error over the radius (at most `2⁻⁴⁰ · 3 / 0.01 ≈ 3·10⁻¹⁰`
/// for the smallest sphere here). So the normal is unit to `√3 · 2⁻²²` without a
/// normalisation in f32; a normal not divided by the radius, or of the wrong face, is off
/// by far more.
fn normal_is(at: &SurfacePoint, want: DVec3) -> bool {
    (at.normal.as_dvec3() - want).abs().max_element() <= 2f64.powi(-22)
}

/// What a hit may be off by: `2⁻⁴⁰` (8192 f64 ulps) of the magnitudes it is computed
/// from. The largest error these tests meet is a sphere's root 3° from grazing, seen from
/// up to 10 radii: `k = |c − o|² − r²` rounds by `ε·100 r²` (`ε = 2⁻⁵³`), and the root
/// moves by that over `2√(b² − k) ≥ 0.1 r`, about `1000 ε r`, an eighth of `2⁻⁴⁰ r`; the
/// quads' `t` is a few ulps. A wrong root, a wrong plane or a hit of the wrong shape is
/// off by a fraction of the shape's size (the far root by at least `2 r sin 3° ≈ 0.1 r`).
fn close(t: f64, want: f64, magnitude: f64) -> bool {
    (t - want).abs() <= magnitude * 2f64.powi(-40)
}

/// Spheres from radius 10⁻² to smallpt's walls (10⁵, seen from 50 inside), 10⁴ rays
/// each aimed from outside at a point of the near half (the hemisphere facing the
/// origin, at least 3° from grazing, where the root's error grows as 1/cos) and from
/// inside at any point: each hits at the point's distance (to `2⁻⁴⁰` of the magnitudes,
/// [`close`]) with the point within its error bound, and not before `t_max` = 0.999
/// of it. Rays aimed at the sphere's silhouette widened by 10⁻⁶ miss. A sphere returning
/// its far root from outside fails by the chord (at least `2 r sin 3°`).
#[test]
fn rays_aimed_at_a_sphere_hit_it_where_aimed() {
    let mut rng = common::rng(700);
    let spheres = [
        (DVec3::new(0.3, -0.2, 2.0), 0.01),
        (DVec3::new(1.0, 2.0, 3.0), 1.5),
        (DVec3::new(1e5 + 1.0, 40.8, 81.6), 1e5),
    ];
    for (centre, radius) in spheres {
        let sphere = Sphere::new(centre, radius).unwrap();
        for k in 0..10_000 {
            let inside = k % 2 == 1;
            // An origin outside at up to 10 radii, or inside at up to 0.99 of the radius
            // (for the wall: 50 inside it, where smallpt's camera is).
            let o = if radius > 1e4 {
                DVec3::new(50.0, 40.8, 81.6) + unit(rng.random(), rng.random()) * 10.0
            } else if inside {
                centre + unit(rng.random(), rng.random()) * radius * 0.99 * rng.random::<f64>()
            } else {
                centre
                    + unit(rng.random(), rng.random()) * radius * (1.1 + 9.0 * rng.random::<f64>())
            };
            let outside = (o - centre).length() > radius;
            let n = unit(rng.random(), rng.random());
            let target = centre + n * radius;
            let (d, dist) = ((target - o).normalize(), (target - o).length());
            // From outside only the near half is the first hit; skip grazing directions.
            if outside && d.dot(n) > -0.05 {
                continue;
            }
            let magnitude = o.abs().max_element() + centre.abs().max_element() + radius;
            let t = sphere.intersect(o, d, f64::INFINITY);
            assert!(
                t.is_some_and(|t| close(t, dist, magnitude)),
                "{centre} r {radius}: from {o} to {target}: {t:?}, want {dist}"
            );
            let at = sphere.surface_point(o, d, t.unwrap());
            assert!(
                contains(&at, target),
                "{centre} r {radius}: {target} outside its bound"
            );
            assert!(
                normal_is(&at, n),
                "{centre} r {radius}: normal {} at {target}, want {n}",
                at.normal
            );
            assert_eq!(sphere.intersect(o, d, dist * 0.999), None);
            if outside {
                // Aimed at a point beyond the silhouette: closest approach 1 + 10⁻⁶ radii.
                let c = centre - o;
                let side = c.cross(unit(rng.random(), rng.random())).normalize();
                let miss = (c.length_squared() - radius * radius).sqrt();
                let aim = (c.normalize() * miss + side * radius * (1.0 + 1e-6)).normalize();
                assert_eq!(
                    sphere.intersect(o, aim, f64::INFINITY),
                    None,
                    "{centre} r {radius}: from {o} along {aim}"
                );
            }
        }
    }
}

/// Quads: the Cornell box's floor and light, one tilted by an arbitrary rotation and one
/// in the plane z = 1 with its edges turned within it. 10⁴ rays each from origins up to 3 sizes away, aimed at
/// `corner + s e₀ + v e₁`: for `s, v ∈ [0, 1]` they hit at the distance (to
/// [`close`]'s `2⁻⁴⁰`) with the point in its error bound, and not before 0.999 of it; for
/// `s` or `v` outside `[−10⁻⁶, 1 + 10⁻⁶]` they miss. A dual vector of the other edge
/// fails at once; so
/// does an error bound without its f64 term (on the floor, `y = 0`, where rounding to
/// f32 has no error to bound).
#[test]
fn rays_aimed_at_a_quad_hit_it_inside_and_miss_it_outside() {
    let mut rng = common::rng(701);
    let turn = unit(0.3, 0.7);
    let (a, b) = (turn.any_orthonormal_pair().0, turn.any_orthonormal_pair().1);
    let quads = [
        Quad::new(
            DVec3::new(-1.0, 0.0, -1.0),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(0.0, 0.0, 2.0),
        )
        .unwrap(),
        Quad::new(
            DVec3::new(-0.25, 1.98, -0.25),
            DVec3::new(0.5, 0.0, 0.0),
            DVec3::new(0.0, 0.0, 0.5),
        )
        .unwrap(),
        Quad::new(DVec3::new(0.3, 0.1, -0.4), a * 1.3, (b + 0.4 * a) * 0.7).unwrap(),
        Quad::new(
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(0.6, 0.8, 0.0),
            DVec3::new(-0.8, 0.6, 0.0) * 2.0,
        )
        .unwrap(),
    ];
    for quad in quads {
        let (e0, e1) = quad.edges();
        let size = e0.length() + e1.length();
        let centre = quad.corner() + 0.5 * (e0 + e1);
        for _ in 0..10_000 {
            // An origin off the plane (at least 1 % of the size from it).
            let mut o =
                centre + unit(rng.random(), rng.random()) * size * 3.0 * rng.random::<f64>();
            let h = (o - centre).dot(quad.normal());
            if h.abs() < 0.01 * size {
                o += quad.normal() * 0.01 * size * h.signum();
            }
            let magnitude = o.abs().max_element() + quad.corner().abs().max_element() + size;
            let (s, v) = (rng.random::<f64>(), rng.random::<f64>());
            let target = quad.corner() + s * e0 + v * e1;
            let (d, dist) = ((target - o).normalize(), (target - o).length());
            let t = quad.intersect(o, d, f64::INFINITY);
            assert!(
                t.is_some_and(|t| close(t, dist, magnitude)),
                "from {o} to ({s}, {v}): {t:?}, want {dist}"
            );
            let at = quad.surface_point(o, d, t.unwrap());
            assert!(contains(&at, target), "{target} outside its bound");
            assert!(
                normal_is(&at, quad.normal()),
                "normal {} at {target}, want {}",
                at.normal,
                quad.normal()
            );
            assert_eq!(quad.intersect(o, d, dist * 0.999), None);
            // Outside in s or in v, by 10⁻⁶ of an edge to half an edge.
            let out = 1e-6 + 0.5 * rng.random::<f64>();
            let (s, v) = if rng.random::<bool>() {
                (if s < 0.5 { -out } else { 1.0 + out }, v)
            } else {
                (s, if v < 0.5 { -out } else { 1.0 + out })
            };
            let beside = quad.corner() + s * e0 + v * e1;
            assert_eq!(
                quad.intersect(o, (beside - o).normalize(), f64::INFINITY),
                None,
                "from {o} to ({s}, {v})"
            );
        }
    }
}

/// Rays in the quad's plane or parallel to it, and rays away from a shape, miss (no NaN
/// `t` slips through); bad shapes are refused.
#[test]
fn parallel_rays_miss_and_bad_shapes_are_refused() {
    let floor = Quad::new(
        DVec3::new(-1.0, 0.0, -1.0),
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, 2.0),
    )
    .unwrap();
    let tilted = Quad::new(
        DVec3::ZERO,
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(0.0, 1.0, 1.0),
    )
    .unwrap();
    for q in [floor, tilted] {
        let (e0, e1) = q.edges();
        let along = e0.normalize();
        assert_eq!(
            q.intersect(q.corner() + 0.5 * e1, along, f64::INFINITY),
            None,
            "in the plane"
        );
        assert_eq!(
            q.intersect(q.corner() + q.normal() - along, along, f64::INFINITY),
            None,
            "parallel"
        );
        assert_eq!(
            q.intersect(q.corner() + q.normal(), q.normal(), f64::INFINITY),
            None,
            "away"
        );
    }
    assert_eq!(
        Quad::new(DVec3::ZERO, DVec3::X, DVec3::X * 2.0),
        Err(ShapeError::Degenerate)
    );
    assert_eq!(
        Quad::new(DVec3::ZERO, DVec3::X, DVec3::ZERO),
        Err(ShapeError::Degenerate)
    );
    assert_eq!(
        Quad::new(DVec3::NAN, DVec3::X, DVec3::Y),
        Err(ShapeError::NotFinite)
    );
    assert_eq!(Sphere::new(DVec3::ZERO, 0.0), Err(ShapeError::Degenerate));
    assert_eq!(
        Sphere::new(DVec3::ZERO, f64::INFINITY),
        Err(ShapeError::NotFinite)
    );
    assert_eq!(
        Sphere::new(DVec3::ZERO, 1.0).unwrap().intersect(
            DVec3::new(0.0, 0.0, 2.0),
            DVec3::Z,
            f64::INFINITY
        ),
        None
    );
}

/// `Shapes`, the flat list: its nearest hit is the nearest of its shapes' own hits, and
/// its shadow test is whether any of them but the one skipped is hit before `t_max`,
/// against a loop over every shape in list order. Scenes of 24 random spheres and quads
/// (overlapping, inside and around each other) and the Cornell box's eight, 2·10⁴ rays
/// each from random origins, with `t_max` ∞ or random and a random shape skipped. The
/// answers must be equal, not close: both come from the same shape's `intersect`, whose
/// `t` does not depend on `t_max`. Put back by hand, each fails: a list that tested its
/// quads against `t_max` rather than the best `t` so far (so a farther quad replaced a
/// nearer sphere), and one that ignored `skip`.
#[test]
fn a_list_of_shapes_finds_the_nearest_hit_and_any_blocker() {
    let mut rng = common::rng(703);
    let mut r = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
    let mut scenes: Vec<Vec<Shape>> = (0..3)
        .map(|_| {
            (0..24)
                .map(|k| {
                    let c = DVec3::new(r(-2.0, 2.0), r(-2.0, 2.0), r(-2.0, 2.0));
                    if k % 2 == 0 {
                        Sphere::new(c, r(0.05, 1.0)).unwrap().into()
                    } else {
                        let e0 = DVec3::new(r(-2.0, 2.0), r(-2.0, 2.0), r(-2.0, 2.0));
                        let e1 = DVec3::new(r(-2.0, 2.0), r(-2.0, 2.0), r(-2.0, 2.0));
                        Quad::new(c, e0, e1).unwrap().into()
                    }
                })
                .collect()
        })
        .collect();
    let q = |c: [f64; 3], e0: [f64; 3], e1: [f64; 3]| {
        Shape::from(Quad::new(c.into(), e0.into(), e1.into()).unwrap())
    };
    scenes.push(vec![
        q([-1.0, 0.0, -1.0], [2.0, 0.0, 0.0], [0.0, 0.0, 2.0]),
        q([-1.0, 2.0, -1.0], [2.0, 0.0, 0.0], [0.0, 0.0, 2.0]),
        q([-1.0, 0.0, -1.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]),
        q([-1.0, 0.0, -1.0], [0.0, 0.0, 2.0], [0.0, 2.0, 0.0]),
        q([1.0, 0.0, -1.0], [0.0, 0.0, 2.0], [0.0, 2.0, 0.0]),
        q([-0.25, 1.98, -0.25], [0.5, 0.0, 0.0], [0.0, 0.0, 0.5]),
        Sphere::new(DVec3::new(0.45, 0.4, 0.35), 0.4)
            .unwrap()
            .into(),
        Sphere::new(DVec3::new(-0.45, 0.4, -0.35), 0.4)
            .unwrap()
            .into(),
    ]);
    let (mut hits, mut blocked) = (0, 0);
    for shapes in &scenes {
        let list = Shapes::new(shapes.iter().copied());
        assert_eq!(list.len(), shapes.len());
        for k in 0..20_000 {
            let o = DVec3::new(r(-3.0, 3.0), r(-3.0, 3.0), r(-3.0, 3.0));
            let d = unit(r(0.0, 1.0), r(0.0, 1.0));
            let t_max = if k % 2 == 0 {
                f64::INFINITY
            } else {
                r(0.0, 6.0)
            };
            let own: Vec<Option<f64>> = shapes
                .iter()
                .map(|s| s.intersect(o, d, f64::INFINITY))
                .collect();
            let nearest = own
                .iter()
                .filter_map(|&t| t)
                .filter(|&t| t < t_max)
                .fold(f64::INFINITY, f64::min);
            match list.nearest(o, d, t_max) {
                Some((j, t)) => {
                    assert!(
                        t.is_finite() && t == nearest && own[j] == Some(t),
                        "ray {k}: shape {j} at {t}, nearest {nearest}"
                    );
                    hits += 1;
                }
                None => assert!(
                    nearest == f64::INFINITY,
                    "ray {k}: no hit found, nearest {nearest}"
                ),
            }
            let skip = (k % 3 != 0).then(|| k % shapes.len());
            let any = (0..shapes.len())
                .any(|j| Some(j) != skip && shapes[j].intersect(o, d, t_max).is_some());
            assert_eq!(
                list.any_hit(o, d, t_max, skip),
                any,
                "ray {k}, skipping {skip:?}"
            );
            blocked += any as u32;
        }
    }
    // Both answers occur often, so both branches were tested (more than a tenth of rays).
    assert!(
        hits > 8000 && blocked > 8000,
        "{hits} hits, {blocked} blocked of 80 000"
    );
}

/// Sizes at the ends of f64's range get a reason that says so, or work: a sphere of radius
/// 10¹⁶⁰ (whose `r²` overflows, so that a ray from its centre would miss it) and a quad of
/// 10²⁰⁰ edges are [`ShapeError::TooLarge`], not "degenerate"; a quad of 10⁻²⁰⁰ edges,
/// whose cross product underflows, is a quad, hit at its centre with the exact `t`.
#[test]
fn the_ends_of_the_range_are_refused_by_name_or_work() {
    assert_eq!(Sphere::new(DVec3::ZERO, 1e160), Err(ShapeError::TooLarge));
    assert_eq!(
        Sphere::new(DVec3::splat(1e101), 1.0),
        Err(ShapeError::TooLarge)
    );
    assert_eq!(
        Quad::new(DVec3::ZERO, DVec3::X * 1e200, DVec3::Y * 1e200),
        Err(ShapeError::TooLarge)
    );
    // The largest allowed: a sphere of radius 10¹⁰⁰ is met from its centre at t = r.
    let big = Sphere::new(DVec3::ZERO, 1e100).unwrap();
    assert_eq!(
        big.intersect(DVec3::ZERO, DVec3::Z, f64::INFINITY),
        Some(1e100)
    );
    let tiny = Quad::new(DVec3::ZERO, DVec3::X * 1e-200, DVec3::Y * 1e-200).unwrap();
    assert_eq!(tiny.normal(), DVec3::Z);
    let o = DVec3::new(0.5e-200, 0.5e-200, 1.0);
    assert_eq!(tiny.intersect(o, -DVec3::Z, f64::INFINITY), Some(1.0));
    // Beside it by a tenth of its size: missed.
    assert_eq!(
        tiny.intersect(o + DVec3::X * 0.6e-200, -DVec3::Z, f64::INFINITY),
        None
    );
}

/// A direction of any length: `t` is in its units. For 10⁴ random rays at a unit sphere
/// and at a quad, the direction rounded to f32 (unit only to f32's rounding: what the
/// library hands out), 8 times it and 2⁻¹⁰ of it (exact scalings in f32) meet the same point, within
/// the error bounds the hits report, and that point is on the true surface within its
/// bound (its distance from the sphere or the plane, in f64, at most the bound's length).
/// A quadratic that assumed `a = 1` puts the f32 direction's point ~10⁻⁷ t off the
/// sphere (the bound is ~10⁻⁸ here) and the scaled ones at 8 and 2⁻¹⁰ times the distance.
#[test]
fn directions_of_any_length_meet_the_same_point() {
    let mut rng = common::rng(702);
    let (c, r) = (DVec3::new(0.3, -0.2, 3.0), 1.0);
    let sphere = Sphere::new(c, r).unwrap();
    let quad = Quad::new(DVec3::new(-1.0, -1.0, 4.0), DVec3::X * 2.0, DVec3::Y * 2.0).unwrap();
    for shape in [Shape::from(sphere), Shape::from(quad)] {
        let shapes = Shapes::new([shape]);
        let off_surface = |p: DVec3| match shape {
            Shape::Sphere(_) => ((p - c).length() - r).abs(),
            Shape::Quad(q) => (p - q.corner()).dot(q.normal()).abs(),
        };
        let mut hits = 0;
        for _ in 0..10_000 {
            let o = unit(rng.random(), rng.random()) * 0.5;
            let aim = c + unit(rng.random(), rng.random()) * 0.9;
            let d = (aim - o).normalize().as_vec3();
            let points: Vec<Option<SurfacePoint>> = [d, 8.0 * d, d / 1024.0]
                .iter()
                .map(|&dir| {
                    shapes
                        .intersect(o.as_vec3(), dir, f64::INFINITY)
                        .map(|h| h.surface)
                })
                .collect();
            let Some(first) = points[0] else {
                assert!(points.iter().all(Option::is_none), "from {o} along {d}");
                continue;
            };
            hits += 1;
            for p in &points {
                let p = p.expect("the same ray, only scaled");
                let gap = (p.point - first.point).abs();
                assert!(
                    gap.cmple(p.error + first.error).all() && p.front == first.front,
                    "{} vs {}: gap {gap} beyond the bounds {} + {}",
                    p.point,
                    first.point,
                    p.error,
                    first.error
                );
                let off = off_surface(p.point.as_dvec3());
                assert!(
                    off <= p.error.as_dvec3().length(),
                    "{}: {off:e} off the surface, bound {}",
                    p.point,
                    p.error
                );
            }
        }
        assert!(hits > 1000, "{hits} hits");
    }
}

/// `Shapes` keeps a payload per shape, in the order given, and the hit says which face it
/// met: a sphere from outside and from inside, a quad from the side its normal points to
/// and from the other.
#[test]
fn a_hit_carries_its_payload_and_face() {
    let ball = Sphere::new(DVec3::new(0.0, 0.0, 3.0), 1.0).unwrap();
    let wall = Quad::new(
        DVec3::new(-5.0, -5.0, 10.0),
        DVec3::X * 10.0,
        DVec3::Y * 10.0,
    )
    .unwrap();
    let shapes = Shapes::with_payloads([(Shape::from(wall), 'w'), (Shape::from(ball), 'b')]);
    assert_eq!(shapes.len(), 2);
    assert_eq!(
        shapes.get(0).map(|(s, p)| (*s, *p)),
        Some((Shape::from(wall), 'w'))
    );
    assert!(shapes.get(2).is_none());
    let outside = shapes
        .intersect(DVec3::ZERO, DVec3::Z, f64::INFINITY)
        .unwrap();
    assert_eq!(
        (outside.shape, *outside.payload, outside.surface.front),
        (1, 'b', true)
    );
    let inside = shapes
        .intersect(DVec3::new(0.0, 0.0, 3.0), DVec3::Z, f64::INFINITY)
        .unwrap();
    assert_eq!((inside.shape, inside.surface.front), (1, false));
    // The wall's normal is X × Y = +Z: met from z < 10 going +z, its back face.
    let back = shapes
        .intersect(DVec3::new(3.0, 0.0, 0.0), DVec3::Z, f64::INFINITY)
        .unwrap();
    assert_eq!((*back.payload, back.surface.front), ('w', false));
    let front = shapes
        .intersect(DVec3::new(3.0, 0.0, 20.0), -DVec3::Z, f64::INFINITY)
        .unwrap();
    assert_eq!((*front.payload, front.surface.front), ('w', true));
}
