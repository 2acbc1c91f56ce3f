//! Pieces that compose: a renderer wired from the library the way its docs show — each
//! value passed to the next function as it was returned, the f32 directions of
//! `Camera::ray`, `Frame::to_world` and `spawn_ray` straight into the f64 shapes (the
//! obvious `as_dvec3()`, no renormalisation) — gets the geometry and the light right.
//!
//! The rays here go through `Shapes::nearest` and `surface_point` with `as_dvec3()`, the
//! spelling that compiles against every version of the shapes, so that the same tests show
//! what they catch on code that assumed unit f64 directions.

mod common;

use pathmath::bsdf::{
    Bsdf, Conductor, Dielectric, Lambertian, Mirror, RoughConductor, RoughDielectric, Scaled,
};
use pathmath::camera::Camera;
use pathmath::frame::Frame;
use pathmath::glam::{DVec3, Vec2, Vec3};
use pathmath::light::{EnvironmentLight, LightChoice, Lights};
use pathmath::sampling::cosine_hemisphere;
use pathmath::shape::{Quad, Shape, Shapes, Sphere, SurfacePoint};
use pathmath::spawn::spawn_ray;
use pathmath::vector::{fresnel_conductor_rgb, fresnel_dielectric};
use rand::RngExt;

/// The nearest hit of the f32 ray `(o, d)` in `shapes` (whose shape `shape` it must be)
/// and its surface point, wired as a user would: `as_dvec3()` and nothing else.
fn hit(shapes: &Shapes, shape: &Shape, o: Vec3, d: Vec3) -> Option<SurfacePoint> {
    let (o, d) = (o.as_dvec3(), d.as_dvec3());
    let (_, t) = shapes.nearest(o, d, f64::INFINITY)?;
    Some(shape.surface_point(o, d, t))
}

/// A direction around the normal `n` (outward, or inward for `inward`) from the
/// cosine-weighted hemisphere, through `Frame::to_world`: f32 and unit to its rounding.
fn around(n: Vec3, u: Vec2, inward: bool) -> Vec3 {
    let w = Frame::from_normal(n).to_world(cosine_hemisphere(u));
    if inward { w - 2.0 * w.dot(n) * n } else { w }
}

/// Spheres of radius 10⁻² to 10⁵, seen from 3, 30 and 1000 radii through a pinhole that
/// the sphere fills: from each camera hit, four cosine rays spawned outwards never meet
/// the sphere again (a convex shape's outward rays cannot), and two spawned inwards meet
/// its far side (beyond half the chord `2r cos θ`; a ray spawned on the wrong side would
/// meet the near surface at about the offset's length, ~10⁻⁷ of the distance, far below
/// that for the cosines ≥ 0.05 checked). Exact counts: one re-hit fails it. Code whose
/// quadratic assumed `|d| = 1` in f64 had a quarter of the outward rays meet the sphere.
#[test]
fn rays_leaving_a_sphere_never_meet_it_again() {
    let mut rng = common::rng(1100);
    let mut u2 = || Vec2::new(rng.random(), rng.random());
    for radius in [1e-2f64, 1.0, 1e2, 1e5] {
        for distance in [3.0f64, 30.0, 1000.0] {
            let axis = DVec3::new(0.48, 0.6, 0.64).normalize();
            let centre = axis * distance * radius;
            let sphere = Sphere::new(centre, radius).unwrap();
            let shapes = Shapes::new([Shape::from(sphere)]);
            let vfov = 2.0 * (0.9 / distance).asin().to_degrees() as f32;
            let camera = Camera::pinhole(Vec3::ZERO, centre.as_vec3(), Vec3::Y, vfov, 1.0).unwrap();
            let (mut hits, mut outward, mut inward) = (0, 0, 0);
            for y in 0..48 {
                for x in 0..48 {
                    let ray =
                        camera.ray(Camera::film((x, y), Vec2::splat(0.5), 48, 48), Vec2::ZERO);
                    let Some(at) = hit(&shapes, &Shape::from(sphere), ray.origin, ray.direction)
                    else {
                        continue;
                    };
                    hits += 1;
                    for k in 0..6 {
                        let w = around(at.normal, u2(), k >= 4);
                        let out = spawn_ray(at.point, at.error, at.normal, w);
                        let (o, d) = (out.origin.as_dvec3(), out.direction.as_dvec3());
                        let again = shapes.nearest(o, d, f64::INFINITY);
                        if k < 4 {
                            assert!(
                                again.is_none(),
                                "r {radius}, {distance} radii: an outward ray from {} met the sphere again at t = {:?}",
                                at.point,
                                again
                            );
                            outward += 1;
                        } else {
                            let cos = -w.dot(at.normal) as f64;
                            let t = again.map(|(_, t)| t);
                            assert!(
                                t.is_some_and(|t| cos < 0.05 || t > radius * cos),
                                "r {radius}, {distance} radii: an inward ray (cos {cos}) met the sphere at {t:?}, chord {}",
                                2.0 * radius * cos
                            );
                            inward += 1;
                        }
                    }
                }
            }
            // The sphere fills the film's inscribed disk: most of the 48² rays hit it.
            assert!(
                hits > 1500,
                "r {radius}, {distance} radii: only {hits} camera rays hit"
            );
            assert!(outward == 4 * hits && inward == 2 * hits);
        }
    }
}

/// Quads seen at grazing angles (the eye 10⁻³, 10⁻² and 0.1 rad above the plane, 10 away
/// from the centre of a quad of edges ~1.4 and ~1.8, through a pinhole aimed at it): from every camera hit, cosine rays
/// spawned to either side never meet the quad again (a plane is met once). Exact counts.
#[test]
fn rays_leaving_a_quad_at_grazing_angles_never_meet_it_again() {
    let mut rng = common::rng(1101);
    let mut u2 = || Vec2::new(rng.random(), rng.random());
    let quad = Quad::new(
        DVec3::new(1.0, 2.0, 3.0),
        DVec3::new(1.3, 0.2, -0.4),
        DVec3::new(0.3, 0.5, 1.7),
    )
    .unwrap();
    let shapes = Shapes::new([Shape::from(quad)]);
    let (e0, e1) = quad.edges();
    let (centre, n) = (quad.corner() + 0.5 * (e0 + e1), quad.normal());
    for elevation in [1e-3f64, 1e-2, 0.1] {
        let along = e0.normalize();
        let eye = centre + 10.0 * (along * elevation.cos() + n * elevation.sin());
        // The quad's height as seen from there is ~1.7 sin(elevation)/10 rad: a field of
        // view of half the elevation keeps most of the film on it.
        let vfov = 0.5 * elevation.to_degrees() as f32;
        let camera =
            Camera::pinhole(eye.as_vec3(), centre.as_vec3(), n.as_vec3(), vfov, 1.0).unwrap();
        let mut hits = 0;
        for y in 0..64 {
            for x in 0..64 {
                let ray = camera.ray(Camera::film((x, y), Vec2::splat(0.5), 64, 64), Vec2::ZERO);
                let Some(at) = hit(&shapes, &Shape::from(quad), ray.origin, ray.direction) else {
                    continue;
                };
                hits += 1;
                for k in 0..4 {
                    let w = around(at.normal, u2(), k % 2 == 1);
                    let out = spawn_ray(at.point, at.error, at.normal, w);
                    let again = shapes.nearest(
                        out.origin.as_dvec3(),
                        out.direction.as_dvec3(),
                        f64::INFINITY,
                    );
                    assert!(
                        again.is_none(),
                        "elevation {elevation}: a ray from {} met the quad again at {again:?}",
                        at.point
                    );
                }
            }
        }
        assert!(
            hits > 100,
            "elevation {elevation}: only {hits} camera rays hit"
        );
    }
}

/// A sphere in a constant sky of radiance 1 (`EnvironmentLight::constant`), wired
/// naively: rays aimed at points of the sphere at the incidence `cos θ₀`, each path
/// continued by BSDF sampling from `spawn_ray`, its radiance the sky's once it escapes.
/// Returns per path the mean of the three channels, beside the same path traced with
/// exact geometry (see [`exact_path`]) from the same random numbers.
fn furnace(bsdf: &dyn Bsdf, cos0: f64, paths: usize, stream: u64) -> Vec<(f64, f64)> {
    let (centre, radius) = (DVec3::new(0.3, -0.2, 2.0), 1.5);
    let sphere = Sphere::new(centre, radius).unwrap();
    let shapes = Shapes::new([Shape::from(sphere)]);
    let sky = EnvironmentLight::constant(Vec3::ONE).unwrap();
    let mut rng = common::rng(stream);
    let mut out = Vec::with_capacity(paths);
    for _ in 0..paths {
        let n = common::unit_from(rng.random(), rng.random()).as_dvec3();
        let p = centre + radius * n;
        let sin0 = (1.0 - cos0 * cos0).sqrt();
        let (t, b) = n.any_orthonormal_pair();
        let phi = std::f64::consts::TAU * rng.random::<f64>();
        let towards_eye = n * cos0 + (t * phi.cos() + b * phi.sin()) * sin0;
        let o = (p + 4.0 * radius * towards_eye).as_vec3();
        let d = (p.as_vec3() - o).normalize();
        let us: Vec<(Vec2, f32)> = (0..64)
            .map(|_| (Vec2::new(rng.random(), rng.random()), rng.random()))
            .collect();
        let naive = {
            let (mut o, mut d, mut beta) = (o, d, Vec3::ONE);
            let mut l = Vec3::ZERO;
            for &(u, u_lobe) in &us {
                let Some(at) = hit(&shapes, &Shape::from(sphere), o, d) else {
                    l = beta * sky.radiance_and_pdf(d).0;
                    break;
                };
                let frame = Frame::from_normal(at.normal);
                let Some(s) = bsdf.sample(frame.to_local(-d), u, u_lobe) else {
                    break;
                };
                beta *= s.weight;
                let ray = spawn_ray(at.point, at.error, at.normal, frame.to_world(s.wi));
                (o, d) = (ray.origin, ray.direction);
            }
            l.element_sum() as f64 / 3.0
        };
        out.push((naive, exact_path(bsdf, centre, radius, p, d, &us)));
    }
    out
}

/// The furnace's path with exact geometry and no intersector: from the f64 point `p` on
/// the sphere, an outward direction escapes (the sphere is convex) and an inward one
/// meets the sphere again at the chord's end, `p + t w` with `t = −2 (p − c)·w / |w|²`,
/// in f64. The same BSDF samples from the same numbers: where the naive wiring is right,
/// the two paths are the same path.
fn exact_path(
    bsdf: &dyn Bsdf,
    c: DVec3,
    r: f64,
    mut p: DVec3,
    mut d: Vec3,
    us: &[(Vec2, f32)],
) -> f64 {
    let mut beta = Vec3::ONE;
    for &(u, u_lobe) in us {
        let n = ((p - c) / r).as_vec3();
        let frame = Frame::from_normal(n);
        let Some(s) = bsdf.sample(frame.to_local(-d), u, u_lobe) else {
            return 0.0;
        };
        beta *= s.weight;
        d = frame.to_world(s.wi);
        let w = d.as_dvec3();
        if w.dot(p - c) >= 0.0 {
            return beta.element_sum() as f64 / 3.0;
        }
        p += w * (-2.0 * (p - c).dot(w) / w.length_squared());
        // Back onto the sphere (the chord's end is on it to f64 rounding).
        p = c + (p - c) * (r / (p - c).length());
    }
    0.0
}

/// The mean and standard error of `xs`.
fn mean_se(xs: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = xs.clone().count() as f64;
    let mean = xs.clone().sum::<f64>() / n;
    let var = xs.map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// `E[f(wo, ·) cos]` for the rough conductor at `cos θo`: its albedo, by the midpoint rule
/// on 1024 × 1024 cells of `(cos θi, φ)` (where the measure is `dω = d cos θ dφ`): a
/// reference by quadrature of `eval`, not by the sampling the furnace uses. The GGX lobe
/// of α = 0.3 spans ~0.3 in cos θi, ~300 cells, so the rule's relative error,
/// ~(h²/24)·|f''|/f with h = 1/1024, is ≲ 10⁻⁵; the integrand's kink at the horizon sits on a
/// cell edge.
fn albedo(b: &RoughConductor, cos_o: f32) -> f64 {
    let wo = Vec3::new((1.0 - cos_o * cos_o).sqrt(), 0.0, cos_o);
    let n = 1024;
    let mut sum = 0.0f64;
    for i in 0..n {
        let z = (i as f64 + 0.5) / n as f64;
        let r = (1.0 - z * z).sqrt();
        for j in 0..n {
            let phi = std::f64::consts::TAU * (j as f64 + 0.5) / n as f64;
            let wi = Vec3::new((r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32);
            sum += b.eval(wo, wi).element_sum() as f64 / 3.0 * z;
        }
    }
    sum * std::f64::consts::TAU / (n * n) as f64
}

/// Grey furnaces of the library's BSDFs, wired naively, read their closed forms to 10⁻³:
/// Lambertian and mirror of ρ = ½ read ρ (every path carries exactly ρ: no variance, so
/// 10⁻⁶ is the tolerance); smooth glass scaled by s = ½ reads `s R + s² T² / (1 − s R)`
/// (R at the incidence θ₀; inside a sphere every chord meets the surface at the angle of
/// refraction, where the reflectance is R again and no total internal reflection can
/// occur: a geometric series); the rough conductor reads its albedo at θ₀ by quadrature
/// ([`albedo`]); the smooth conductor its Fresnel reflectance at θ₀ (no variance either).
/// The sampled means use enough paths that 5 standard errors are ≤ 10⁻³: a bias of 10⁻³
/// fails. Code that assumed unit f64 directions read 0.414 for the Lambertian's ½ here:
/// outward rays met the sphere again.
///
/// Every BSDF, the rough dielectric (no closed form) included, also agrees path by path
/// with the same paths traced on exact geometry ([`exact_path`]): their mean difference
/// within 5 standard errors of 0 plus 10⁻⁴ (the two see the normal through different
/// roundings, so a lobe choice at a Fresnel threshold can flip: rare, unbiased), with the
/// standard error of the difference ≤ 2·10⁻⁴ so that a bias of 10⁻³ fails.
#[test]
fn grey_furnaces_wired_naively_read_their_closed_forms() {
    let cos0 = 0.6f64;
    let s = 0.5f32;
    let glass = Dielectric::new(1.5);
    let (r, t) = {
        let r = fresnel_dielectric(cos0 as f32, 1.0 / 1.5) as f64;
        (r, 1.0 - r)
    };
    let sd = s as f64;
    let (gold_eta, gold_k) = (Vec3::new(0.166, 0.433, 1.4), Vec3::new(3.15, 2.36, 1.87));
    let gold = RoughConductor::new(0.3, gold_eta, gold_k);
    let cases: Vec<(&str, Box<dyn Bsdf>, Option<f64>, usize)> = vec![
        (
            "Lambertian ½",
            Box::new(Lambertian::new(Vec3::splat(s))),
            Some(sd),
            20_000,
        ),
        (
            "mirror ½",
            Box::new(Mirror::new(Vec3::splat(s))),
            Some(sd),
            20_000,
        ),
        (
            "glass scaled by ½",
            Box::new(Scaled::new(glass, Vec3::splat(s))),
            Some(sd * r + sd * sd * t * t / (1.0 - sd * r)),
            1_000_000,
        ),
        (
            "rough gold",
            Box::new(gold),
            Some(albedo(&gold, cos0 as f32)),
            1_200_000,
        ),
        (
            "rough glass",
            Box::new(RoughDielectric::new(0.3, 1.5)),
            None,
            400_000,
        ),
        (
            "smooth gold",
            Box::new(Conductor::new(gold_eta, gold_k)),
            Some(fresnel_conductor_rgb(cos0 as f32, gold_eta, gold_k).element_sum() as f64 / 3.0),
            20_000,
        ),
    ];
    for (k, (name, bsdf, closed, paths)) in cases.into_iter().enumerate() {
        let runs = furnace(&*bsdf, cos0, paths, 1110 + k as u64);
        let (mean, se) = mean_se(runs.iter().map(|r| r.0));
        let (diff, se_diff) = mean_se(runs.iter().map(|r| r.0 - r.1));
        assert!(
            mean.is_finite() && diff.is_finite(),
            "{name}: {mean}, {diff}"
        );
        assert!(
            se_diff <= 2e-4,
            "{name}: the path-by-path comparison cannot see 10⁻³ ({se_diff})"
        );
        assert!(
            diff.abs() <= 5.0 * se_diff + 1e-4,
            "{name}: naive wiring {mean:.5}, exact geometry {:.5} (difference {diff:.2e} ± {se_diff:.1e})",
            mean - diff
        );
        if let Some(want) = closed {
            assert!(5.0 * se <= 1e-3, "{name}: {se} cannot resolve 10⁻³");
            assert!(
                (mean - want).abs() <= 5.0 * se + 1e-6,
                "{name}: the grey furnace reads {mean:.5} ± {se:.1e}, closed form {want:.5}"
            );
        }
    }
}

/// Next-event estimation at `at` (the point where the ray along `d` met a Lambertian of
/// reflectance ρ) by `samples` light samples from `lights`: each sample's
/// `f · L · |cos θi| / p` if its shadow ray is unoccluded, else 0.
fn nee(
    (shapes, lights): (&Shapes, &Lights),
    at: &SurfacePoint,
    d: Vec3,
    rho: f32,
    mut u: impl FnMut() -> Vec2,
    samples: usize,
) -> Vec<f64> {
    let bsdf = Lambertian::new(Vec3::splat(rho));
    let frame = Frame::from_normal(at.normal);
    let wo = frame.to_local(-d);
    (0..samples)
        .map(|_| {
            let Some(ls) = lights.sample(at.point, u().x, u()) else {
                return 0.0;
            };
            let wi = frame.to_local(ls.wi);
            let f = bsdf.eval(wo, wi);
            if !ls.unoccluded(at, shapes) {
                return 0.0;
            }
            (f * ls.radiance * (wi.z.abs() / ls.pdf)).x as f64
        })
        .collect()
}

/// A lamp that also reflects (an emitting Lambertian quad or sphere) does not light itself
/// through next-event estimation: where a camera ray meets it, a light sample of that same
/// lamp contributes exactly 0 — a plane sees nothing of itself, a sphere nothing of itself
/// outwards — however the hit point rounds to f32. The rounded point lies up to its error
/// bound off the surface, and from there the quad fills a hemisphere and the sphere
/// surrounds it: with a shadow ray that leaves the lamp's own shape out, a new user's
/// tracer on the library read +20 % on a quad lamp at y = 1.6 (its hits all round to one
/// side of the plane) and +9 % on a sphere lamp seen from outside.
/// Exact: one non-zero contribution fails it (the quads at four heights, whose planes
/// round differently, and a sphere; 2·10⁴ hits × 4 samples each). From inside an emitting
/// sphere the rest of it is seen, and there the light samples must find ρ · Lₑ (Lambert:
/// the whole hemisphere emits Lₑ). From inside, the light's directions are uniform over
/// the sphere: a sample is `4ρ cos θ` along the half that points inwards, 0 along the
/// other, of variance `(8/3 − 1) ρ²`; 10⁶ samples put 5 standard errors at 0.65 % of ρ
/// (asserted ≤ 1 %), compared within |z| ≤ 4 — hiding the lamp from its inside too
/// would read 0, hiding the chords within the `δ` of `Shapes::unoccluded` ~10⁻⁶ less.
#[test]
fn a_lamp_that_reflects_does_not_light_itself() {
    let mut rng = common::rng(1140);
    let mut u2 = || Vec2::new(rng.random(), rng.random());
    let rho = 0.5;
    let lamps: Vec<(&str, Shape)> = [1.6, 1.98, 0.3, 1.0]
        .map(|y| {
            let q = Quad::new(DVec3::new(-0.5, y, -0.5), DVec3::X, DVec3::Z).unwrap();
            ("a quad lamp", Shape::from(q))
        })
        .into_iter()
        .chain([(
            "a sphere lamp",
            Shape::from(Sphere::new(DVec3::new(0.1, 2.0, -0.2), 0.5).unwrap()),
        )])
        .collect();
    let mut lit = 0;
    for (what, lamp) in lamps {
        let shapes = Shapes::new([lamp]);
        let lights =
            Lights::from_shapes(&shapes, |_| Vec3::ONE, None, LightChoice::Uniform).unwrap();
        for _ in 0..20_000 {
            let (a, b) = (u2(), u2());
            let o = Vec3::new(a.x - 0.5, -1.0, a.y - 0.5);
            let target = Vec3::new(0.8 * b.x - 0.4, 2.0, 0.8 * b.y - 0.4);
            let d = (target - o).normalize();
            let Some(hit) = shapes.intersect(o, d, f64::INFINITY) else {
                continue;
            };
            lit += 1;
            let c = nee((&shapes, &lights), &hit.surface, d, rho, &mut u2, 4);
            assert!(
                c.iter().all(|&c| c == 0.0),
                "{what}: light from itself at {:?}: {c:?}",
                hit.surface
            );
        }
    }
    assert!(lit > 50_000, "only {lit} camera rays met a lamp");

    // Inside an emitting sphere (the closed furnace's view): rays from near the centre.
    let shapes = Shapes::new([Shape::from(Sphere::new(DVec3::ZERO, 1.0).unwrap())]);
    let lights = Lights::from_shapes(&shapes, |_| Vec3::ONE, None, LightChoice::Uniform).unwrap();
    let mut all = Vec::new();
    for _ in 0..125_000 {
        let o = (u2().extend(0.5) - 0.5) * 0.2;
        let d = pathmath::sampling::uniform_sphere(u2());
        let hit = shapes
            .intersect(o, d, f64::INFINITY)
            .expect("inside the sphere");
        all.extend(nee((&shapes, &lights), &hit.surface, d, rho, &mut u2, 8));
    }
    let (mean, se) = mean_se(all.iter().copied());
    assert!(5.0 * se <= 0.01 * rho as f64, "standard error {se}");
    assert!(
        mean.is_finite() && (mean - rho as f64).abs() <= 4.0 * se,
        "inside the lamp: NEE {mean} ± {se} against ρ Lₑ = {rho}"
    );
}
