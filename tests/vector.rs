//! §1.1 — reflect, refract and Fresnel: property tests over random unit vectors and
//! indices of refraction.
//!
//! Tolerances are in units of `EPS` = 2⁻²³ and derived case by case: a correctly
//! rounded f32 operation has relative error ≤ EPS/2; an input unit vector from
//! `normalize` has |length − 1| ≤ 2 EPS.

mod common;

use common::{EPS, proptest_config, unit_vector};
use glam::{DVec3, Vec3};
use pathmath::frame::Frame;
use pathmath::vector::{
    critical_sin, fresnel_dielectric, fresnel_f0, fresnel_schlick, reflect, refract,
};
use proptest::prelude::*;

/// An incident direction toward the surface with normal `n`: `v` flipped so `v · n < 0`.
fn toward(v: Vec3, n: Vec3) -> Vec3 {
    if v.dot(n) > 0.0 { -v } else { v }
}

/// The seed's total-internal-reflection discriminant, written exactly as in the notes.
fn discriminant(v: Vec3, n: Vec3, eta: f32) -> f32 {
    let d = n.dot(v);
    1.0 - eta * eta * (1.0 - d * d)
}

proptest! {
    #![proptest_config(proptest_config(4000))]

    #[test]
    fn reflect_is_an_isometry_and_an_involution(v in unit_vector(), n in unit_vector()) {
        let r = reflect(v, n);
        prop_assert!(r.is_finite());
        // |r| = |v|: v − 2(v·n)n rounds each component at most ~3 times (dot, scale,
        // subtract) on values ≤ 3 in size: ≤ 8 EPS; plus the 2 EPS length errors of v and
        // n (n enters squared): ≤ 16 EPS.
        prop_assert!((r.length() - v.length()).abs() <= 16.0 * EPS);
        // The angle with the normal is kept (reflected to the other side): r·n = −v·n.
        prop_assert!((r.dot(n) + v.dot(n)).abs() <= 16.0 * EPS);
        // Twice is the identity: exact algebra gives v + 4(v·n)(|n|² − 1)n, ≤ 8 EPS, plus
        // two rounding passes of ≤ 8 EPS each: 24 EPS; 32 EPS leaves a margin of a third.
        prop_assert!((reflect(r, n) - v).length() <= 32.0 * EPS);
    }

    #[test]
    fn refract_obeys_snell_in_the_plane_of_incidence(
        v in unit_vector(), n in unit_vector(), eta in 0.4f32..2.5,
    ) {
        let v = toward(v, n);
        let k = discriminant(v, n, eta);
        match refract(v, n, eta) {
            None => prop_assert!(k < 0.0, "None although k = {k}"),
            Some(t) => {
                prop_assert!(k >= 0.0, "Some although k = {k}");
                prop_assert!(t.is_finite());
                // Every bound below: t = eta v + c n with |c| ≤ eta + 1 carries ≤ 4(1 + eta)
                // EPS per component; cross products and dots of unit vectors add ≤ 4 EPS;
                // the inputs' length errors add ≤ 2 (1 + eta) EPS. 16 (1 + eta) EPS covers
                // the sum with a factor-of-~1.5 margin.
                let tol = 16.0 * (1.0 + eta) * EPS;
                // Unit length.
                prop_assert!((t.length() - 1.0).abs() <= tol);
                // Snell: n1 sin θ1 = n2 sin θ2  ⇔  eta sin θ1 = sin θ2.
                let sin1 = v.cross(n).length();
                let sin2 = t.cross(n).length() / t.length();
                prop_assert!((eta * sin1 - sin2).abs() <= tol, "eta sin1 = {}, sin2 = {sin2}", eta * sin1);
                // In the plane of v and n.
                prop_assert!(t.dot(v.cross(n)).abs() <= tol);
                // Crosses the surface with cos θ2 = √k: t · n = −√k ≤ 0.
                prop_assert!((t.dot(n) + k.sqrt()).abs() <= tol);
                prop_assert!(t.dot(n) <= tol);
                // The same as GLSL's refract, which glam implements.
                let g = v.refract(n, eta);
                prop_assert!((t - g).length() <= tol, "ours {t}, glam {g}");
            }
        }
        if k < 0.0 {
            // glam signals total internal reflection with the zero vector.
            prop_assert_eq!(v.refract(n, eta), Vec3::ZERO);
        }
    }

    #[test]
    fn total_internal_reflection_switches_at_the_critical_angle(
        n in unit_vector(), tangent in unit_vector(), eta in 1.05f32..2.5,
    ) {
        // Build v at θc ± δ in a random plane of incidence. δ = 1e-3 rad moves the
        // discriminant by 2 eta cos θc δ ≥ 6e-4 (cos θc ≥ 0.30 for eta ≥ 1.05), far
        // more than its rounding error (~10 eta² EPS ≈ 7e-6): the sign is certain.
        let f = Frame::from_normal_tangent(n, tangent);
        let theta_c = critical_sin(eta).unwrap().asin();
        let at = |theta: f32| f.to_world(Vec3::new(theta.sin(), 0.0, -theta.cos()));
        let before = at(theta_c - 1e-3);
        let after = at(theta_c + 1e-3);
        prop_assert!(refract(before, n, eta).is_some());
        prop_assert!(refract(after, n, eta).is_none());
        // Fresnel agrees: total reflection after, partial before.
        prop_assert_eq!(fresnel_dielectric(-after.dot(n), eta), 1.0);
        prop_assert!(fresnel_dielectric(-before.dot(n), eta) < 1.0);
    }

    #[test]
    fn fresnel_is_a_reflectance(cos_i in -1.0f32..=1.0, eta in 0.4f32..2.5) {
        let r = fresnel_dielectric(cos_i, eta);
        prop_assert!(r.is_finite());
        prop_assert!((0.0..=1.0).contains(&r), "R = {r}");
    }

    #[test]
    fn fresnel_is_total_beyond_the_critical_angle(f in 0.0f32..0.999, eta in 1.01f32..2.5) {
        // cos θi below cos θc = √(1 − 1/eta²) by a relative 1e-3 (so rounding of cos θc,
        // ~EPS, cannot put it on the other side): sin² θt > 1, R = 1 exactly.
        let cos_c = (1.0 - 1.0 / (eta * eta)).sqrt();
        prop_assert_eq!(fresnel_dielectric(f * cos_c, eta), 1.0);
    }

    #[test]
    fn fresnel_matches_the_angle_form_and_is_reciprocal(
        f in 0.0f64..=1.0, eta in 0.4f64..2.5,
    ) {
        // θi from 1e-3 (the angle form is 0/0 at normal incidence) up to whichever comes
        // first of grazing and the critical angle.
        let theta_max = if eta > 1.0 { (1.0 / eta).asin() } else { std::f64::consts::FRAC_PI_2 };
        let theta_i = 1e-3 + f * (theta_max - 1e-3);
        // Reference in f64 from Fresnel's angle form (an independent formula):
        // R_s = sin²(θi − θt) / sin²(θi + θt),  R_p = tan²(θi − θt) / tan²(θi + θt).
        let sin_t = (eta * theta_i.sin()).min(1.0);
        let theta_t = sin_t.asin();
        let (ci, ct) = (theta_i.cos(), theta_t.cos());
        // Stay 0.05 away from grazing on both sides, where dR/dcos diverges like 1/cos.
        prop_assume!(ci >= 0.05 && ct >= 0.05);
        let rs = ((theta_i - theta_t).sin() / (theta_i + theta_t).sin()).powi(2);
        let rp = ((theta_i - theta_t).tan() / (theta_i + theta_t).tan()).powi(2);
        let reference = 0.5 * (rs + rp);
        // Error bound of the f32 evaluation (m = the smaller cosine): the computed
        // cos θt = √(1 − sin² θt) has error ≤ 2.5 EPS / m (√ amplifies the absolute error
        // ≤ 5 EPS of its argument by 1/(2 cos θt)), the input cosine ≤ 0.5 EPS; each of r_s,
        // r_p has |∂r/∂cos| ≤ 2/m in both cosines, and |dR| ≤ |dr_s| + |dr_p|: so
        // |dR| ≤ (4/m)(3 EPS/m) = 12 EPS/m², plus ≤ 16 EPS of direct rounding.
        let m = ci.min(ct) as f32;
        let tol = EPS * (16.0 + 12.0 / (m * m));
        let forward = fresnel_dielectric(ci as f32, eta as f32);
        let backward = fresnel_dielectric(ct as f32, (1.0 / eta) as f32);
        prop_assert!(forward.is_finite() && backward.is_finite());
        prop_assert!((forward as f64 - reference).abs() <= tol as f64, "R = {forward}, reference {reference}");
        // Reciprocity: R(θi, eta) = R(θt, 1/eta), light run backwards.
        prop_assert!((forward - backward).abs() <= 2.0 * tol, "{forward} vs {backward}");
    }
}

#[test]
fn fresnel_at_normal_incidence_is_r0() {
    for i in 0..=200 {
        let eta = 0.4 + 2.1 * i as f32 / 200.0;
        let r = fresnel_dielectric(1.0, eta);
        let (n1, n2) = (eta, 1.0f32);
        let r0 = ((n1 - n2) / (n1 + n2)).powi(2);
        assert!(r.is_finite());
        // Both are a handful of correctly rounded operations on values ≤ 1: 8 EPS.
        assert!((r - r0).abs() <= 8.0 * EPS, "eta {eta}: {r} vs {r0}");
        assert!((fresnel_f0(eta) - r0).abs() <= 8.0 * EPS);
    }
    // Air to glass: 4 %.
    assert!((fresnel_dielectric(1.0, 1.0 / 1.5) - 0.04).abs() < 1e-6);
}

#[test]
fn fresnel_at_grazing_is_one() {
    for eta in [0.4f32, 1.0 / 1.5, 0.99, 1.0, 1.01, 1.5, 2.5] {
        assert_eq!(fresnel_dielectric(0.0, eta), 1.0, "eta {eta}");
    }
}

/// The largest |Schlick − exact| over a dense sweep of angles, and where it is.
fn schlick_max_error(eta: f32, use_cos_t: bool, theta_max_deg: f64) -> (f32, f64) {
    let (over, under) = schlick_signed_errors(eta, use_cos_t, theta_max_deg);
    if over.0 >= under.0 { over } else { under }
}

/// The largest overestimate and the largest underestimate of Schlick's approximation
/// against the exact reflectance, each with its angle in degrees (0 where there is none).
fn schlick_signed_errors(
    eta: f32,
    use_cos_t: bool,
    theta_max_deg: f64,
) -> ((f32, f64), (f32, f64)) {
    let f0 = fresnel_f0(eta);
    let (mut over, mut under) = ((0.0f32, 0.0f64), (0.0f32, 0.0f64));
    for i in 0..=100_000 {
        let theta = (theta_max_deg * i as f64 / 100_000.0).to_radians();
        let ci = theta.cos() as f32;
        let exact = fresnel_dielectric(ci, eta);
        let sin2_t = eta * eta * (1.0 - ci * ci);
        let approx = if !use_cos_t {
            fresnel_schlick(ci, f0)
        } else if sin2_t >= 1.0 {
            1.0
        } else {
            fresnel_schlick((1.0 - sin2_t).sqrt(), f0)
        };
        let e = approx - exact;
        assert!(e.is_finite());
        if e > over.0 {
            over = (e, theta.to_degrees());
        }
        if -e > under.0 {
            under = (-e, theta.to_degrees());
        }
    }
    (over, under)
}

#[test]
fn schlick_error_for_glass() {
    // The figures stated in `fresnel_schlick`'s documentation, measured here on a sweep
    // of 10⁵ + 1 angles (the printed numbers are rounded to the stated digits, so each
    // check has a margin of half a unit in the last stated digit). From air Schlick
    // overestimates near grazing and underestimates at middle angles; the largest error
    // is the overestimate.
    let ((over, at_over), (under, at_under)) = schlick_signed_errors(1.0 / 1.5, false, 90.0);
    println!(
        "air→glass: Schlick over by up to {over:.5} at {at_over:.2}°, under by up to {under:.5} at {at_under:.2}°"
    );
    assert!((over - 0.0357).abs() < 0.00005, "max overestimate {over}");
    assert!((at_over - 85.0).abs() < 0.05, "at {at_over}°");
    assert!(
        (under - 0.0196).abs() < 0.00005,
        "max underestimate {under}"
    );
    assert!((at_under - 62.3).abs() < 0.05, "at {at_under}°");
    let (e, at) = schlick_max_error(1.0 / 1.5, false, 90.0);
    assert!(e == over && at == at_over);
    let ((over60, _), (under60, at60)) = schlick_signed_errors(1.0 / 1.5, false, 60.0);
    // Below 60° the exact reflectance is the larger (Schlick's error there is of order
    // θ¹⁰ against the exact curve's θ²); 1e-6 leaves room for f32 rounding of values
    // near 0.04 (ulp 3.7e-9) at the smallest angles, where the two agree.
    assert!(over60 < 1e-6, "Schlick overestimates below 60°: {over60}");
    assert!(
        (under60 - 0.0192).abs() < 0.00005 && (at60 - 60.0).abs() < 0.05,
        "up to 60°: {under60} at {at60}°"
    );
    // Glass to air with cos θi, Schlick ignores total internal reflection: off by up to
    // 0.959 just past the critical angle; with cos θt (and 1 past θc) it is exactly as
    // good as the air→glass case, because the exact formula is reciprocal.
    let (e_inside, _) = schlick_max_error(1.5, false, 90.0);
    let (e_inside_t, _) = schlick_max_error(1.5, true, 90.0);
    println!("glass→air: with cos θi {e_inside:.3}, with cos θt {e_inside_t:.5}");
    assert!((e_inside - 0.959).abs() < 0.0005, "{e_inside}");
    assert!((e_inside_t - 0.0357).abs() < 0.00005, "{e_inside_t}");
}

#[test]
fn refract_round_trip_reverses_the_ray() {
    // Light paths are reversible: refracting the reversed transmitted ray back with
    // 1/eta gives the reversed incident ray. Checked in f64 against f32 to keep the
    // comparison itself exact; bound as in the Snell test, twice over.
    let mut rng = common::rng(11);
    use rand::RngExt;
    for _ in 0..100_000 {
        let n = common::unit_from(rng.random(), rng.random());
        let v = toward(common::unit_from(rng.random(), rng.random()), n);
        let eta: f32 = rng.random_range(0.4..2.5);
        let Some(t) = refract(v, n, eta) else {
            continue;
        };
        // The reversed ray t' = −t arrives from the other side: its normal is −n.
        let (k, k_back) = (discriminant(v, n, eta), discriminant(-t, -n, 1.0 / eta));
        if k.min(k_back) < 1e-3 {
            continue; // near grazing on either side: √k amplifies rounding without bound
        }
        let back = refract(-t, -n, 1.0 / eta).expect("the reverse of a refraction refracts");
        let err = (DVec3::from(back) + DVec3::from(v)).length();
        // Forward: k carries an absolute error ≤ 4 eta² EPS, so cos θ2 = √k carries
        // ≤ 2 eta² EPS / √k; the other components ≤ 8 (1 + eta) EPS. The back refraction
        // scales that by 1/eta and adds its own 2 EPS / (eta² √k_back) and
        // 8 (1 + 1/eta) EPS. A factor 2 covers the inputs' length errors.
        let forward = (2.0 * eta * eta / k.sqrt() + 8.0 * (1.0 + eta)) / eta;
        let backward = 2.0 / (eta * eta * k_back.sqrt()) + 8.0 * (1.0 + 1.0 / eta);
        let tol = (2.0 * (forward + backward) * EPS) as f64;
        assert!(err <= tol, "round trip error {err} > {tol}");
    }
}
