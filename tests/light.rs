//! Lights sampled from a shading point (`pathmath::light`): each light, seen from each
//! of the points where sampling it is hardest, is a warp whose pdf is the density of its
//! samples, which `testing::verify` checks; and its samples measure the light's solid
//! angle, computed by another route.

mod common;

use pathmath::glam::{DVec3, Vec2, Vec3};
use pathmath::light::{Light, LightFromPoint, QuadLight, SphereLight};
use pathmath::sampling::{Domain, Warp};
use pathmath::sequence::{Independent, Sampler};
use pathmath::testing::{Checks, verify};

/// The Cornell box's light (0.5 × 0.5, 2 cm below the ceiling at y = 2).
fn cornell() -> Light {
    Light::Quad(
        QuadLight::new(
            DVec3::new(-0.25, 1.98, -0.25),
            DVec3::new(0.5, 0.0, 0.0),
            DVec3::new(0.0, 0.0, 0.5),
        )
        .unwrap(),
    )
}

/// smallpt's light: a sphere of radius 600 whose cap below its ceiling (y = 81.6) is all
/// the room sees: outward normals within acos(1 − 0.27/600) of −y.
fn smallpt() -> Light {
    let s = SphereLight::new(DVec3::new(50.0, 681.6 - 0.27, 81.6), 600.0).unwrap();
    Light::Sphere(s.with_visible_cap(DVec3::NEG_Y, 0.27 / 600.0).unwrap())
}

/// The light, the point, and whether every sample is a direction (no refusals).
fn cases() -> Vec<(&'static str, Light, Vec3, bool)> {
    let sphere = Light::Sphere(SphereLight::new(DVec3::new(0.0, 1.0, 0.0), 0.3).unwrap());
    let rhombus = Light::Quad(
        QuadLight::new(
            DVec3::new(-0.2, 1.0, 0.0),
            DVec3::new(0.6, 0.0, 0.0),
            DVec3::new(0.3, 0.0, 0.4),
        )
        .unwrap(),
    );
    let furnace = Light::Sphere(SphereLight::new(DVec3::ZERO, 1.0).unwrap());
    vec![
        (
            "cornell, room centre",
            cornell(),
            Vec3::new(0.0, 1.0, 0.0),
            true,
        ),
        (
            "cornell, 5 mm below the light",
            cornell(),
            Vec3::new(0.1, 1.975, 0.05),
            true,
        ),
        (
            "cornell, in the gap above the light",
            cornell(),
            Vec3::new(0.05, 1.995, -0.1),
            true,
        ),
        (
            "cornell, ceiling beside the light (edge-on)",
            cornell(),
            Vec3::new(0.32, 1.999_999, 0.0),
            true,
        ),
        (
            "cornell, floor (by area)",
            cornell(),
            Vec3::new(0.6, 0.0, 0.7),
            true,
        ),
        (
            "a rhombus, near (by area: not a rectangle)",
            rhombus,
            Vec3::new(0.1, 0.9, 0.2),
            true,
        ),
        (
            "a sphere, 2 mm from its surface",
            sphere,
            Vec3::new(0.0, 0.698, 0.0),
            true,
        ),
        (
            "a sphere, 10⁴ radii away",
            sphere,
            Vec3::new(3000.0, 1.0, 0.0),
            true,
        ),
        ("furnace, inside", furnace, Vec3::new(0.1, 0.2, 0.05), true),
        (
            "smallpt, floor",
            smallpt(),
            Vec3::new(50.0, 1.0, 80.0),
            true,
        ),
        (
            "smallpt, 6 below the light",
            smallpt(),
            Vec3::new(50.0, 75.0, 81.6),
            true,
        ),
        (
            "smallpt, left wall",
            smallpt(),
            Vec3::new(2.0, 40.0, 60.0),
            true,
        ),
        // Seen at 2.4° from the cap's plane, the cap is a sliver 3 cells of the χ² chart
        // tall with a density 8000× the cone's, whose cell integrals the harness's
        // quadrature overestimates (∫ pdf = 1.021 on its finest grid, where sampling the
        // sliver's own cone measures the cap's share as 0.892 ± 0.005 of the expected
        // 0.9): χ² failed under 6 of 20 seeds, here alone. Its density is checked by the
        // cap-share test below and by E[1/pdf].
        (
            "smallpt, mostly hidden",
            smallpt(),
            Vec3::new(95.0, 78.0, 10.0),
            false,
        ),
        (
            "smallpt, 0.33 below the light (refusals)",
            smallpt(),
            Vec3::new(50.0, 81.0, 81.6),
            false,
        ),
    ]
}

/// Each light from each point (but two, flagged in `cases`) through `testing::verify` (all its checks but the round
/// trip: a light sample is not inverted; a visible cap's mixture is not one-to-one, so
/// not the Jacobian either): the pdf integrates to 1, 10⁶ samples pass χ² against it
/// (α = 1 % for the run, Šidák over the cases), no sample is non-finite, and
/// `pdf(sample(u)) > 0` on the square's interior grid *and its edges and corners*. Where a
/// cap's far side refuses samples (0.33 below smallpt's light) the density integrates to
/// less than 1 and only the next test applies.
#[test]
fn each_light_is_a_warp_whose_pdf_is_its_density() {
    use rayon::prelude::*;
    let whole: Vec<_> = cases().into_iter().filter(|c| c.3).collect();
    // Side by side, each with the same checks and seed as alone.
    whole.par_iter().for_each(|&(what, light, p, _)| {
        let seen = light.seen_from(p);
        let mixture = matches!(light, Light::Sphere(_)) && what.starts_with("smallpt");
        let checks = if mixture {
            Checks::default().not_injective()
        } else {
            Checks::default().not_invertible()
        };
        let v = verify(
            &seen,
            &checks.tests(whole.len()).seed(common::stream_seed(500)),
        );
        assert!(v.passed(), "{what}: {v}");
    });
}

/// E[1/pdf] over light samples is the solid angle on which the pdf is positive, which
/// must be the solid angle the light subtends, computed by `Light::solid_angle` — by
/// another route for a quad (two spherical triangles, Van Oosterom–Strackee; the sampler
/// uses the spherical rectangle or area), by the same closed form for a sphere's cone
/// (there `verify` above carries the check; here the capped mixture's 1/pdf is not
/// constant and the test is not circular) — to within 5 standard errors plus 2·10⁻⁴ of it
/// (f32 directions: a direction rounds by ~6e-8, and the density's d² and cos θl inherit
/// a few ulps each). As many samples (2¹⁶ to 4·10⁶, `common::sized_mean`) as make 5
/// standard errors ≤ 1 % of Ω at every point (asserted), so a density off by 1 % anywhere
/// on the light is caught (a spherical rectangle's or a cone's 1/pdf is constant: 2¹⁶); a density
/// without the cos θl of area sampling is off by far more (see the next test). Every
/// sample's pdf is positive, finite, and `pdf` returns the same for its direction.
#[test]
fn light_samples_measure_the_solid_angle_the_light_subtends() {
    for (what, light, p, _) in cases() {
        let seen = light.seen_from(p);
        let mut rng = Independent::new(common::stream_seed(501));
        let omega = light.solid_angle(p);
        // 5 standard errors at 0.8 % of Ω: within the 1 % asserted below with room for
        // the pilot's estimate of σ to be off by 20 %.
        let (mean, se, _) = common::sized_mean(0.0016 * omega, 4_000_000, |i| {
            rng.start(0, i);
            let u = rng.next_2d();
            let Some(s) = seen.sample_light(u) else {
                return 0.0;
            };
            assert!(
                s.pdf.is_finite() && s.pdf > 0.0 && s.point.is_finite(),
                "{what}: sample {s:?}"
            );
            assert_eq!(
                seen.pdf(s.wi),
                s.pdf,
                "{what}: pdf(sample) is not the sample's pdf"
            );
            if i % 64 == 0 {
                assert_eq!(
                    light.sample(p, u),
                    Some(s),
                    "{what}: Light::sample and LightFromPoint disagree"
                );
                assert_eq!(
                    light.pdf(p, s.wi),
                    s.pdf,
                    "{what}: Light::pdf and LightFromPoint disagree"
                );
            }
            1.0 / s.pdf as f64
        });
        assert!(
            5.0 * se <= 0.01 * omega,
            "{what}: E[1/pdf] = {mean} ± {se}: too noisy to check"
        );
        assert!(
            mean.is_finite() && (mean - omega).abs() <= 5.0 * se + 2e-4 * omega,
            "{what}: E[1/pdf] = {mean} ± {se}, subtended {omega}"
        );
    }
}

/// The light sample aims at its point: the direction to `point` is `wi` (to f32
/// rounding, 10⁻⁶), and `point` is on the light (on the quad's plane within its edges; on
/// the sphere), for samples on the square's edges and corners too.
#[test]
fn a_light_sample_aims_at_a_point_of_the_light() {
    for (what, light, p, _) in cases() {
        let edge = [0.0, 2f32.powi(-24), 0.5, 1.0 - 2f32.powi(-24), 1.0];
        for &a in &edge {
            for &b in &edge {
                let Some(s) = light.sample(p, Vec2::new(a, b)) else {
                    continue;
                };
                let to = s.point - p.as_dvec3();
                assert!(
                    to.normalize().dot(s.wi.as_dvec3()) > 1.0 - 1e-6,
                    "{what}: u = ({a}, {b}): aims {:?}, wi {}",
                    to.normalize(),
                    s.wi
                );
                let on = match light {
                    Light::Quad(q) => {
                        (s.point - p.as_dvec3()).length() > 0.0
                            && q.normal().dot(s.point - q.point(Vec2::ZERO)).abs()
                                < 1e-9 * (1.0 + s.point.length())
                    }
                    Light::Sphere(sp) => {
                        ((s.point - sp.centre()).length() - sp.radius()).abs() < 1e-9 * sp.radius()
                    }
                };
                assert!(
                    on,
                    "{what}: u = ({a}, {b}): {:?} is not on the light",
                    s.point
                );
            }
        }
    }
}

/// The power to catch a wrong density: area sampling's pdf without the cos θl of
/// `dω = cos θl dA / d²` (a classic slip), seen from the Cornell floor, where the light
/// is sampled by area, fails `verify`'s χ² and normalisation (cos θl ranges 0.76–0.93
/// over the light from there: the wrong density is off by 7–30 % everywhere).
#[test]
fn a_density_without_the_light_cosine_is_caught() {
    struct NoCosine<'a>(LightFromPoint<'a>, DVec3);
    impl Warp for NoCosine<'_> {
        type Point = Vec3;
        fn sample(&self, u: Vec2) -> Vec3 {
            self.0.sample(u)
        }
        fn pdf(&self, w: Vec3) -> f32 {
            self.0.pdf(w) * (self.1.dot(w.as_dvec3()).abs() as f32)
        }
        fn invert(&self, _: Vec3) -> Option<Vec2> {
            None
        }
        fn domain(&self) -> Domain {
            self.0.domain()
        }
    }
    let light = cornell();
    let p = Vec3::new(0.6, 0.0, 0.7);
    let Light::Quad(q) = light else {
        unreachable!()
    };
    let v = verify(
        &NoCosine(light.seen_from(p), q.normal()),
        &Checks::default()
            .not_invertible()
            .seed(common::stream_seed(502)),
    );
    assert!(!v.passed(), "a density without cos θl passed: {v}");
}

/// Bad geometry is refused with a clear error, not sampled into NaN.
#[test]
fn degenerate_lights_are_refused() {
    use pathmath::light::LightError;
    use pathmath::shape::ShapeError;
    assert_eq!(
        QuadLight::new(DVec3::ZERO, DVec3::X, DVec3::X * 2.0),
        Err(LightError::Shape(ShapeError::Degenerate))
    );
    assert_eq!(
        QuadLight::new(DVec3::ZERO, DVec3::X, DVec3::new(f64::NAN, 0.0, 0.0)),
        Err(LightError::Shape(ShapeError::NotFinite))
    );
    assert_eq!(
        SphereLight::new(DVec3::ZERO, 0.0),
        Err(LightError::Shape(ShapeError::Degenerate))
    );
    assert_eq!(
        SphereLight::new(DVec3::ZERO, 1.0)
            .unwrap()
            .with_visible_cap(DVec3::new(0.0, 2.0, 0.0), 0.1),
        Err(LightError::Cap)
    );
}

/// The visible cap's share of the mixture: over the directions towards smallpt's cap (a
/// cone about it that holds its whole rim, sampled uniformly), `pdf − α · pdf_cone`
/// integrates to the cap branch's mass, `(1 − α)` times the fraction of cap samples that
/// are not refused (the far side). Monte Carlo with 4·10⁵ to 2·10⁷ directions per point
/// (the points that see the cap edge-on need the most); 5 standard errors are ≤ 1.5 % of
/// the mass at every point (asserted), so a cap density off by 2 %
/// — the size that a wrong area of the cap (`r² Ω` with the wrong Ω) or a missing
/// cos θl would far exceed — fails. From the point that sees the cap edge-on, the one
/// `verify` cannot resolve, this is its density's check.
#[test]
fn a_visible_caps_share_of_the_mixture_is_its_branchs_mass() {
    use pathmath::light::DEFENSIVE;
    use pathmath::sampling::{Oriented, UniformCone};
    let sphere = SphereLight::new(DVec3::new(50.0, 681.6 - 0.27, 81.6), 600.0).unwrap();
    let (plain, capped) = (Light::Sphere(sphere), smallpt());
    // Directions per point: enough that 5 standard errors are about 1 % of the mass or
    // less (the far points see the cap face-on and need a hundredth of the grazing ones).
    for (p, n) in [
        (Vec3::new(50.0, 1.0, 80.0), 400_000u32),
        (Vec3::new(50.0, 75.0, 81.6), 1_000_000),
        (Vec3::new(2.0, 40.0, 60.0), 1_000_000),
        (Vec3::new(95.0, 78.0, 10.0), 15_000_000),
        (Vec3::new(50.0, 81.0, 81.6), 20_000_000),
    ] {
        let (seen, cone) = (capped.seen_from(p), plain.seen_from(p));
        // The cap's rim: normals at 1 − cos β = 0.27/600 from −y, as points of the sphere.
        let beta = (1.0 - 0.27f64 / 600.0).acos();
        let rim = |phi: f64| {
            sphere.centre()
                + 600.0 * DVec3::new(beta.sin() * phi.cos(), -beta.cos(), beta.sin() * phi.sin())
        };
        let axis = (DVec3::new(50.0, 81.33, 81.6) - p.as_dvec3()).normalize();
        let widest = (0..256)
            .map(|k| {
                (rim(k as f64 * std::f64::consts::TAU / 256.0) - p.as_dvec3())
                    .normalize()
                    .dot(axis)
                    .acos()
            })
            .fold(0.0, f64::max);
        let around = Oriented::new(
            UniformCone::from_angle(((widest * 1.05 + 0.01) as f32).min(3.1)),
            axis.as_vec3(),
        );
        let omega = around.warp.solid_angle() as f64;
        let mut rng = Independent::new(common::stream_seed(503));
        let (mut sum, mut sum2, mut refused) = (0.0f64, 0.0f64, 0u32);
        for i in 0..n {
            rng.start(0, i);
            let w = around.sample(rng.next_2d());
            let x = (seen.pdf(w) as f64 - DEFENSIVE * cone.pdf(w) as f64) * omega;
            (sum, sum2) = (sum + x, sum2 + x * x);
            // A cap-branch sample (u.x ≥ α) refused as the far side.
            let u = rng.next_2d();
            let u = Vec2::new(DEFENSIVE as f32 + (1.0 - DEFENSIVE as f32) * u.x, u.y);
            refused += seen.sample_light(u).is_none() as u32;
        }
        let mean = sum / n as f64;
        let se = ((sum2 / n as f64 - mean * mean).max(0.0) / n as f64).sqrt();
        let mass = (1.0 - DEFENSIVE) * (1.0 - refused as f64 / n as f64);
        assert!(
            5.0 * se <= 0.015 * mass,
            "{p}: the cap's share {mean} ± {se} is too noisy to check"
        );
        assert!(
            mean.is_finite() && (mean - mass).abs() <= 5.0 * se,
            "{p}: the cap's share is {mean} ± {se}, its branch's mass {mass}"
        );
    }
}

/// A coloured sky, 64 × 32: a blue gradient above, a brown ground, a yellowish sun of
/// 0.1 rad at 300× the sky; placed in the world by a frame that is no axis permutation
/// (zenith (0.3, 0.8, 0.5)), so that a rotation applied the wrong way round fails.
fn coloured_sky() -> (Vec<Vec3>, usize, usize, pathmath::frame::Frame) {
    let (w, h) = (64, 32);
    let sun = Vec3::new(0.5, 0.3, 0.81).normalize();
    let sky = (0..w * h)
        .map(|k| {
            let (x, y) = (k % w, k / w);
            let (phi, theta) = (
                std::f32::consts::TAU * (x as f32 + 0.5) / w as f32,
                std::f32::consts::PI * (y as f32 + 0.5) / h as f32,
            );
            let d = Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            let base = if d.z > 0.0 {
                Vec3::new(0.2, 0.4, 0.9) * (0.3 + 0.7 * d.z)
            } else {
                Vec3::new(0.12, 0.08, 0.05)
            };
            if d.dot(sun) > 0.1f32.cos() {
                base + Vec3::new(300.0, 280.0, 200.0)
            } else {
                base
            }
        })
        .collect();
    let frame =
        pathmath::frame::Frame::from_normal_tangent(Vec3::new(0.3, 0.8, 0.5).normalize(), Vec3::X);
    (sky, w, h, frame)
}

/// The environment light as a warp in the world: `verify`'s normalisation, χ² (10⁶
/// samples binned on the sphere, where the pixel edges of the rotated map fall across its
/// cells: its quadrature is then first-order, which its tolerances allow for),
/// positivity and round trip. And the light and its map agree exactly: a sample is the
/// map's direction turned into the world, its radiance is its pixel's and its pdf the
/// map's pdf of the direction turned back, `radiance_and_pdf` gives both for an escaped ray.
#[test]
fn an_environment_light_is_its_map_turned_into_the_world() {
    use pathmath::light::EnvironmentLight;
    let (sky, w, h, frame) = coloured_sky();
    let light = EnvironmentLight::new(sky.clone(), w, h, frame).unwrap();
    let v = verify(&light, &Checks::default().seed(common::stream_seed(503)));
    assert!(v.passed(), "environment light: {v}");
    let map = light.map();
    for i in 0..=64 {
        for j in 0..=64 {
            let u = Vec2::new(i as f32 / 64.0, j as f32 / 64.0);
            let s = light
                .sample(u)
                .expect("a sky without black pixels always samples");
            assert!(
                (s.wi - frame.to_world(map.sample(u))).length() < 1e-6,
                "{u}: {s:?}"
            );
            let (x, y) = map.pixel(frame.to_local(s.wi));
            assert_eq!(s.radiance, sky[y * w + x], "{u}");
            assert_eq!(s.pdf, map.pdf(frame.to_local(s.wi)), "{u}");
            assert_eq!(light.radiance_and_pdf(s.wi), (s.radiance, s.pdf), "{u}");
        }
    }
}

/// Light sampling the sky measures what it must, against closed forms by Archimedes'
/// `dω = dφ dz` in the map's frame: `E[L/pdf] = ∫ L dω = Σ L_xy ΔΩ_y` per channel, and the
/// irradiance on a plane facing the zenith, `E[L cos⁺/pdf] = Σ L_xy (2π/w)(z_top⁺² −
/// z_bottom⁺²)/2`. 4·10⁵ samples; each channel's estimate must be within 5 standard
/// errors of its closed form, and 5 standard errors must be ≤ 1 % of it (asserted; they
/// are ~0.35 %), so a 1 % bias is caught. Put back by hand: a sampler turned by the
/// transpose of its frame (the red power −17 %) and a pdf 2 % high both fail.
#[test]
fn environment_samples_measure_the_skys_power_and_irradiance() {
    use pathmath::light::EnvironmentLight;
    let (sky, w, h, frame) = coloured_sky();
    let light = EnvironmentLight::new(sky.clone(), w, h, frame).unwrap();
    let pi = std::f64::consts::PI;
    let (mut power, mut irradiance) = (pathmath::glam::DVec3::ZERO, pathmath::glam::DVec3::ZERO);
    for (k, c) in sky.iter().enumerate() {
        let y = k / w;
        let (top, bottom) = (
            (pi * y as f64 / h as f64).cos(),
            (pi * (y + 1) as f64 / h as f64).cos(),
        );
        let c = c.as_dvec3() * (2.0 * pi / w as f64);
        power += c * (top - bottom);
        irradiance += c * (top.max(0.0).powi(2) - bottom.max(0.0).powi(2)) / 2.0;
    }
    let mut rng = Independent::new(common::stream_seed(504));
    let n = 400_000u32;
    let mut sums = [[pathmath::glam::DVec3::ZERO; 2]; 2];
    for i in 0..n {
        rng.start(0, i);
        let s = light.sample(rng.next_2d()).expect("no black pixels");
        let x = s.radiance.as_dvec3() / s.pdf as f64;
        let e = x * s.wi.dot(frame.n).max(0.0) as f64;
        for (sum, v) in sums.iter_mut().zip([x, e]) {
            sum[0] += v;
            sum[1] += v * v;
        }
    }
    for ((what, exact), [sum, sum2]) in [("power", power), ("irradiance", irradiance)]
        .into_iter()
        .zip(sums)
    {
        let mean = sum / n as f64;
        let se = ((sum2 / n as f64 - mean * mean).max(pathmath::glam::DVec3::ZERO)
            / (n - 1) as f64)
            .powf(0.5);
        for c in 0..3 {
            assert!(
                5.0 * se[c] <= 0.01 * exact[c],
                "{what}[{c}]: {} ± {}: too noisy to check",
                mean[c],
                se[c]
            );
            assert!(
                mean[c].is_finite() && (mean[c] - exact[c]).abs() <= 5.0 * se[c],
                "{what}[{c}]: {} ± {}, closed form {}",
                mean[c],
                se[c],
                exact[c]
            );
        }
    }
}

/// An emission sample's point as a warp onto the sphere's unit normals: its density per
/// solid angle of normals is `pdf_area · r²` (a patch of normals dΩ is the area r² dΩ).
struct EmissionPoints {
    light: Light,
    eye: Vec3,
    radius: f32,
    domain: Domain,
}

impl Warp for EmissionPoints {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        self.light
            .sample_emission(self.eye, u, Vec2::splat(0.5), 0.5)
            .map_or(Vec3::NAN, |e| e.normal)
    }
    fn pdf(&self, n: Vec3) -> f32 {
        self.light.emission_pdf_area(n) * self.radius * self.radius
    }
    fn invert(&self, _: Vec3) -> Option<Vec2> {
        None
    }
    fn domain(&self) -> Domain {
        self.domain
    }
}

/// An emission sample's direction from the point `u_point` picks, as a warp onto the
/// sphere of directions. For a light with two faces, `u.x < ½` and `u.x ≥ ½` are the two
/// halves of `u_face`, each rescaled to the direction's first dimension; with one face,
/// `u` is the direction's own. A refused sample (a direction that rounds into the face's
/// plane, density 0) is reported as a direction in that plane, where the pdf is 0, so
/// that the harness counts it.
struct EmissionDirections {
    light: Light,
    eye: Vec3,
    u_point: Vec2,
    two_faces: bool,
}

impl EmissionDirections {
    fn normal(&self) -> Vec3 {
        self.light
            .sample_emission(self.eye, self.u_point, Vec2::splat(0.5), 0.25)
            .unwrap()
            .normal
    }
}

impl Warp for EmissionDirections {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        let (u_dir, u_face) = match self.two_faces {
            true if u.x >= 1.0 => (Vec2::new(1.0, u.y), 0.999_999_9),
            true => (Vec2::new((2.0 * u.x).fract(), u.y), u.x),
            false => (u, 0.5),
        };
        self.light
            .sample_emission(self.eye, self.u_point, u_dir, u_face)
            .map_or_else(|| self.normal().any_orthonormal_vector(), |e| e.direction)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        self.light
            .emission_pdf_direction(self.eye, self.normal(), w)
    }
    fn invert(&self, _: Vec3) -> Option<Vec2> {
        None
    }
    fn domain(&self) -> Domain {
        Domain::Sphere
    }
}

/// `Light::sample_emission` (a light subpath's start) through `testing::verify`: its
/// points, as normals of a sphere (whole, and smallpt's cap of 0.045 % of it), and its
/// directions from a point of the Cornell box's quad (both faces, ½ each), of a sphere
/// seen from outside (the outer face only) and of the furnace seen from inside (the inner
/// face only). Each pdf must integrate to 1 over its domain and match 10⁶ samples (χ²,
/// α = 1 % over the five), so a density that forgets the face's ½ (∫ = 2), takes the
/// wrong face or the wrong cap area fails. The round trip does not apply (no inverse is
/// offered); for the quad the face split at `u.x = ½` makes the warp piecewise, and the
/// Jacobian check's finite differences across it are skipped with it (`not_injective`:
/// the cosine warp's own Jacobian is verified in `tests/sampling.rs`).
#[test]
fn emission_samples_are_warps_of_points_and_directions() {
    let sphere = Light::Sphere(SphereLight::new(DVec3::new(0.0, 1.0, 0.0), 0.3).unwrap());
    let furnace = Light::Sphere(SphereLight::new(DVec3::ZERO, 1.0).unwrap());
    let outside = Vec3::new(0.0, 1.0, 3.0);
    let seed = common::stream_seed(510);
    let points = [
        (
            "sphere",
            EmissionPoints {
                light: sphere,
                eye: outside,
                radius: 0.3,
                domain: Domain::Sphere,
            },
        ),
        (
            "smallpt's cap",
            EmissionPoints {
                light: smallpt(),
                eye: Vec3::new(50.0, 52.0, 295.6),
                radius: 600.0,
                domain: Domain::Cap {
                    axis: Vec3::NEG_Y,
                    one_minus_cos: 0.27 / 600.0 * 1.001,
                },
            },
        ),
    ];
    for (what, warp) in &points {
        let v = verify(
            warp,
            &Checks::default().not_invertible().tests(5).seed(seed),
        );
        assert!(v.passed(), "{what}: {v}");
    }
    let directions = [
        (
            "cornell quad",
            EmissionDirections {
                light: cornell(),
                eye: Vec3::new(0.0, 1.0, 3.4),
                u_point: Vec2::new(0.3, 0.7),
                two_faces: true,
            },
        ),
        (
            "sphere from outside",
            EmissionDirections {
                light: sphere,
                eye: outside,
                u_point: Vec2::new(0.6, 0.2),
                two_faces: false,
            },
        ),
        (
            "furnace from inside",
            EmissionDirections {
                light: furnace,
                eye: Vec3::new(0.1, 0.2, 0.0),
                u_point: Vec2::new(0.4, 0.9),
                two_faces: false,
            },
        ),
    ];
    for (what, warp) in &directions {
        // Zero densities are allowed: on the square's edge the cosine warp's direction
        // lies in the face's plane to f32 rounding, where the density is 0 and the light
        // refuses the sample (`None`); the χ² and normalisation checks still see any
        // density that is wrong on a set of positive measure.
        let checks = if warp.two_faces {
            Checks::default().not_injective()
        } else {
            Checks::default().not_invertible()
        };
        let checks = checks.zero_density_allowed();
        let v = verify(warp, &checks.tests(5).seed(seed));
        assert!(v.passed(), "{what}: {v}");
    }
    // The face each sphere leaves by: outward from outside, inward from inside.
    let n = directions[1].1.normal();
    assert!(directions[1].1.sample(Vec2::new(0.8, 0.3)).dot(n) > 0.0);
    let n = directions[2].1.normal();
    assert!(directions[2].1.sample(Vec2::new(0.2, 0.3)).dot(n) < 0.0);
}

/// E[|cos θ| / (pdf_area · pdf_direction)] over emission samples is the light's area
/// times π per face it can leave by — the power a unit radiance emits, Φ = π A per
/// face: 2π A for the quad, 4π² r² for a sphere seen from outside, π r² Ω_cap for
/// smallpt's cap. The estimator is constant for a correct sampler (`|cos θ|` cancels),
/// so the mean over 4096 samples must equal the closed form to f32 rounding (10⁻⁵);
/// points off a cap (density 0) or a density of the wrong face would show as a zero or
/// an infinite term, a missing ½ as a factor 2.
#[test]
fn emission_samples_measure_the_power_the_light_emits() {
    use std::f64::consts::PI;
    let sphere = Light::Sphere(SphereLight::new(DVec3::new(0.0, 1.0, 0.0), 0.3).unwrap());
    let cases = [
        (
            "cornell quad",
            cornell(),
            Vec3::new(0.0, 1.0, 3.4),
            2.0 * PI * 0.25,
        ),
        (
            "sphere",
            sphere,
            Vec3::new(0.0, 1.0, 3.0),
            PI * 4.0 * PI * 0.09,
        ),
        (
            "smallpt's cap",
            smallpt(),
            Vec3::new(50.0, 52.0, 295.6),
            PI * 600.0 * 600.0 * 2.0 * PI * (0.27 / 600.0),
        ),
    ];
    let mut rng = Independent::new(common::stream_seed(520));
    for (what, light, eye, power) in cases {
        let mut sum = 0.0f64;
        for i in 0..4096 {
            rng.start(0, i);
            let e = light
                .sample_emission(eye, rng.next_2d(), rng.next_2d(), rng.next_1d())
                .expect("an emission sample");
            assert!(
                e.point.is_finite() && e.direction.is_finite(),
                "{what}: {e:?}"
            );
            sum += e.normal.dot(e.direction).abs() as f64
                / (e.pdf_area as f64 * e.pdf_direction as f64);
        }
        let mean = sum / 4096.0;
        assert!(
            mean.is_finite() && (mean / power - 1.0).abs() < 1e-5,
            "{what}: {mean} against {power}"
        );
    }
}

/// Which coarse cell of the sphere of directions `w` is in: 16 bands of equal area in
/// `w.z` by 32 in azimuth.
fn cell(w: Vec3) -> usize {
    let band = (((w.z + 1.0) * 8.0) as usize).min(15);
    let phi = w.y.atan2(w.x).rem_euclid(std::f32::consts::TAU);
    band * 32 + ((phi / std::f32::consts::TAU * 32.0) as usize).min(31)
}

/// A scene's lights together (`Lights`): quads, spheres (one behind a quad as seen from
/// the point, one with a visible cap), a sky of uneven radiance, a floor and a dark ball
/// that hide parts of them. From a point in the middle, the density `Lights::pdf` gives a
/// ray for what it meets first (a light's shape, the sky, or nothing that emits) is the
/// density with which `Lights::sample` draws that direction *and* that light — the
/// selection included — against an estimate by counting: per cell of 16 × 32 of the
/// sphere, the fraction of 2·10⁶ light samples that land there on the light they aimed at
/// (met first along their direction) against the mean of `4π pdf` over 2·10⁶ uniform
/// directions in it. Each cell is a z-test with both estimates' variances, at the
/// family-wise α = 1 % over the 2 × 512 cells (Šidák); both choices, uniform and by power.
/// A density that forgets the selection probability is off by the number of lights (5)
/// or more and fails by hundreds of standard errors (checked below); the test's total
/// resolves 1 % of the light samples' share (asserted).
#[test]
fn the_lights_pdf_is_the_density_of_their_samples() {
    use pathmath::light::{AreaLight, EnvironmentLight, LightChoice, Lights};
    use pathmath::sampling::uniform_sphere;
    use pathmath::shape::{Quad, Shape, Shapes, Sphere};
    use statrs::distribution::{ContinuousCDF, Normal};
    let q = |c: [f64; 3], e0: [f64; 3], e1: [f64; 3]| {
        Shape::from(
            Quad::new(
                DVec3::from_array(c),
                DVec3::from_array(e0),
                DVec3::from_array(e1),
            )
            .unwrap(),
        )
    };
    let s = |c: [f64; 3], r: f64| Shape::from(Sphere::new(DVec3::from_array(c), r).unwrap());
    let shapes = Shapes::new([
        q([-0.5, 2.0, -0.5], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]), // 0: ceiling light
        s([2.0, 0.5, 0.0], 0.4),                                // 1: a sphere light
        s([0.0, 3.5, 0.2], 0.6),                                // 2: behind the ceiling light
        s([-2.0, 0.8, 0.5], 0.5),                               // 3: with a visible cap
        q([-3.0, 1.0, 2.0], [1.5, 0.0, 0.3], [0.0, 1.2, 0.4]),  // 4: a tilted quad light
        q([-9.0, 0.0, -9.0], [0.0, 0.0, 18.0], [18.0, 0.0, 0.0]), // 5: the floor
        s([0.8, 0.6, 1.5], 0.5),                                // 6: a dark ball
    ]);
    let light = |k: usize| Light::from(*shapes.get(k).unwrap().0);
    let capped = match light(3) {
        Light::Sphere(sl) => Light::Sphere(sl.with_visible_cap(DVec3::X, 0.5).unwrap()),
        _ => unreachable!(),
    };
    let area = [
        (light(0), 5.0, 0),
        (light(1), 2.0, 1),
        (light(2), 1.0, 2),
        (capped, 3.0, 3),
        (light(4), 0.5, 4),
    ]
    .map(|(light, l, shape)| AreaLight {
        light,
        radiance: Vec3::new(l, 0.5 * l, 0.2 * l),
        shape,
    });
    let sky_pixels: Vec<Vec3> = (0..32)
        .map(|k| Vec3::new(0.1 + (k % 5) as f32, 0.3, 0.1 + (k % 3) as f32 * 0.5))
        .collect();
    let sky = EnvironmentLight::new(
        sky_pixels,
        8,
        4,
        pathmath::frame::Frame::from_normal(Vec3::Y),
    )
    .unwrap();
    let p = Vec3::new(0.1, 0.5, -0.2);
    let first = |w: Vec3| shapes.nearest(p, w, f64::INFINITY).map(|(k, _)| k);
    let n = 2_000_000usize;
    let tests = 2 * 512;
    let z_crit =
        Normal::standard().inverse_cdf(1.0 - 0.5 * (1.0 - 0.99f64.powf(1.0 / tests as f64)));
    for (c, choice) in [
        LightChoice::Uniform,
        LightChoice::Power { scene_radius: 5.0 },
    ]
    .into_iter()
    .enumerate()
    {
        let lights = Lights::new(area, Some(sky.clone()), choice).unwrap();
        let mut rng = Independent::new(common::stream_seed(520 + c as u64));
        // The light samples that land on the light they aimed at, per cell.
        let mut counted = vec![0u64; 512];
        for i in 0..n as u32 {
            rng.start(0, i);
            let (u_choice, u) = (rng.next_1d(), rng.next_2d());
            let Some(ls) = lights.sample(p, u_choice, u) else {
                continue;
            };
            assert!(ls.pdf > 0.0 && ls.pdf.is_finite() && ls.wi.is_normalized());
            if first(ls.wi) == ls.shape {
                counted[cell(ls.wi)] += 1;
            }
        }
        // 4π pdf over uniform directions, per cell: its sum and sum of squares.
        let (mut sum, mut sum2) = (vec![0.0f64; 512], vec![0.0f64; 512]);
        let (mut total, mut wrong_total) = (0.0f64, 0.0f64);
        for i in 0..n as u32 {
            rng.start(1, i);
            let w = uniform_sphere(rng.next_2d());
            let hit = first(w);
            let pdf = lights.pdf(p, w, hit) as f64;
            assert!(pdf.is_finite() && pdf >= 0.0, "{w}: {pdf}");
            let x = 4.0 * std::f64::consts::PI * pdf;
            sum[cell(w)] += x;
            sum2[cell(w)] += x * x;
            total += x;
            // A density without the selection probability.
            let chosen = match hit {
                Some(k) => lights.light_of_shape(k),
                None => Some(lights.area_lights().len()),
            };
            wrong_total += chosen.map_or(0.0, |k| x / lights.probability(k) as f64);
        }
        let share = counted.iter().sum::<u64>() as f64 / n as f64;
        let (total, wrong_total) = (total / n as f64, wrong_total / n as f64);
        // Both totals are means of n draws; the counted share's se is binomial.
        let se_total = (share * (1.0 - share) / n as f64).sqrt() * 2.0;
        assert!(
            5.0 * se_total <= 0.01 * share,
            "{choice:?}: cannot resolve 1 % ({se_total})"
        );
        assert!(
            (wrong_total - share).abs() > 100.0 * se_total,
            "{choice:?}: a density without the selection passes ({wrong_total} vs {share})"
        );
        for k in 0..512 {
            let a = sum[k] / n as f64;
            let var_a = (sum2[k] / n as f64 - a * a).max(0.0) / n as f64;
            let b = counted[k] as f64 / n as f64;
            let var_b = b * (1.0 - b) / n as f64;
            let z = (a - b) / (var_a + var_b).sqrt().max(1e-300);
            assert!(
                a.is_finite() && (z.abs() <= z_crit || (a == 0.0 && b == 0.0)),
                "{choice:?}, cell {k}: pdf's share {a:.3e} ± {:.1e}, samples' {b:.3e} ± {:.1e} (z = {z:.2}, critical {z_crit:.2}); totals {total:.5} vs {share:.5}",
                var_a.sqrt(),
                var_b.sqrt()
            );
        }
    }
}
