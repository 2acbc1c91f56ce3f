//! §1.2 — orthonormal bases: Duff et al.'s error metric on the hard cases and on
//! random normals, Frisvad's loss of precision near −z, and the frame round trip.

mod common;

use common::{EPS, proptest_config, unit_vector};
use glam::Vec3;
use pathmath::frame::{Frame, basis_error, onb_duff, onb_frisvad};
use proptest::prelude::*;

/// Duff et al.'s threshold (also pbrt-v4's): a basis whose mean squared deviation from
/// orthonormality stays below 1e-10 is accurate to ~1e-5 in every component. A correct
/// f32 construction scores ~1e-14 (errors of a few EPS ≈ 1e-7, squared).
const ACCEPT: f64 = 1e-10;

fn check(n: Vec3) {
    let (t, b) = onb_duff(n);
    assert!(t.is_finite() && b.is_finite(), "non-finite basis for {n:?}");
    let e = basis_error(t, b, n);
    assert!(e < ACCEPT, "onb_duff({n:?}) error {e:e}");
    // Right-handed: t × b = n. Components of t, b carry a few EPS; the cross product
    // adds 2 rounding steps: 8 EPS per component.
    assert!(
        (t.cross(b) - n).abs().max_element() <= 8.0 * EPS,
        "t × b = {} for n = {n}",
        t.cross(b)
    );
}

#[test]
fn duff_on_the_axes_and_signed_zeros() {
    for n in [Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Y, -Vec3::Z] {
        check(n);
    }
    // z = ±0.0 on the whole equator: copysign gives ±1, never the 0 of GLSL's sign().
    for i in 0..3600 {
        let phi = (i as f32 / 3600.0) * std::f32::consts::TAU;
        for z in [0.0f32, -0.0] {
            check(Vec3::new(phi.cos(), phi.sin(), z).normalize());
        }
    }
}

#[test]
fn duff_near_minus_z() {
    // Duff et al.'s two "bad vectors" for Frisvad's method (as in pbrt-v4's tests).
    check(Vec3::new(
        0.000_385_273_16,
        0.000_384_600_16,
        -(1.0 - f32::EPSILON),
    ));
    check(Vec3::new(
        -0.000_198_135_81,
        -0.000_089_468_39,
        -(1.0 - f32::EPSILON),
    ));
    // Normals within 1e-7 of −z, in every direction of approach.
    for i in 0..1000 {
        let phi = (i as f32 / 1000.0) * std::f32::consts::TAU;
        for r in [1e-7f32, 3e-7, 1e-6, 1e-5, 1e-4] {
            check(Vec3::new(r * phi.cos(), r * phi.sin(), -1.0).normalize());
            check(Vec3::new(r * phi.cos(), r * phi.sin(), 1.0).normalize());
        }
    }
}

#[test]
fn duff_on_random_normals() {
    let mut rng = common::rng(21);
    use rand::RngExt;
    let mut worst = 0.0f64;
    for _ in 0..200_000 {
        let n = common::unit_from(rng.random(), rng.random());
        check(n);
        let (t, b) = onb_duff(n);
        worst = worst.max(basis_error(t, b, n));
    }
    println!("onb_duff worst error over 2e5 random normals: {worst:e}");
}

#[test]
fn frisvad_degrades_near_minus_z() {
    // The same metric shows what Duff et al. fixed: on the two bad vectors Frisvad's
    // basis is far outside the threshold that Duff's meets everywhere.
    for n in [
        Vec3::new(0.000_385_273_16, 0.000_384_600_16, -(1.0 - f32::EPSILON)),
        Vec3::new(-0.000_198_135_81, -0.000_089_468_39, -(1.0 - f32::EPSILON)),
    ] {
        let (t, b) = onb_frisvad(n);
        let e = basis_error(t, b, n);
        assert!(e.is_finite());
        assert!(
            e > 1e3 * ACCEPT,
            "Frisvad error {e:e} for {n:?} — expected a failure"
        );
    }
    // ... and it is fine away from −z.
    let (t, b) = onb_frisvad(Vec3::new(0.3, 0.4, 0.866).normalize());
    assert!(basis_error(t, b, Vec3::new(0.3, 0.4, 0.866).normalize()) < ACCEPT);
}

proptest! {
    #![proptest_config(proptest_config(2000))]

    #[test]
    fn frame_round_trip(n in unit_vector(), v in unit_vector()) {
        let f = Frame::from_normal(n);
        let local = f.to_local(v);
        let back = f.to_world(local);
        prop_assert!(back.is_finite());
        // Each map: 3 products and 2 sums per component on unit-size values, ≤ 3 EPS, and
        // the basis is orthonormal to ~2 EPS: ≤ 8 EPS per component for the round trip.
        prop_assert!((back - v).abs().max_element() <= 8.0 * EPS, "{back} vs {v}");
        // The local z is cos θ with respect to n, and lengths are kept.
        prop_assert!((local.z - v.dot(n)).abs() <= 4.0 * EPS);
        prop_assert!((local.length() - v.length()).abs() <= 8.0 * EPS);
    }

    #[test]
    fn tangent_frame_keeps_the_tangent_direction(n in unit_vector(), tangent in unit_vector()) {
        let f = Frame::from_normal_tangent(n, tangent);
        prop_assert!(basis_error(f.t, f.b, f.n) < ACCEPT);
        prop_assert!((f.t.cross(f.b) - n).abs().max_element() <= 8.0 * EPS);
        let projected = tangent - tangent.dot(n) * n;
        if projected.length() > 1e-2 {
            // t is the normalised projection: its angle to the projection is ~0.
            let c = f.t.dot(projected.normalize());
            prop_assert!(c >= 1.0 - 16.0 * EPS, "cos = {c}");
        }
    }
}
