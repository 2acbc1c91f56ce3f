//! §1.4 — every warp's checks as properties over its *parameters*: cone angles from 10⁻³
//! to π about any axis, lobe exponents, GGX roughness and incidence up to grazing,
//! spherical triangles and rectangles anywhere, tables and environment maps of any size
//! with zeros and a 10⁶⁰ range. A
//! failure shrinks to the smallest parameters that show it, and proptest prints them.
//!
//! Each case runs the crate's `testing::verify` with its defaults, but 2·10⁵ χ² samples
//! (the fixed-parameter tests in `sampling.rs` and friends run 10⁶): a property covers
//! many parameter sets, each less deeply. The χ² tests are Šidák-corrected over every
//! case of the file. Cases are drawn from the fixed seed (`PATHMATH_TEST_SEED` changes
//! it), so a run is deterministic.

mod common;

use glam::Vec3;
use pathmath::sampling::*;
use pathmath::testing::{self, Checks};
use proptest::prelude::*;

/// Cases per property, and the properties: 7 × 12 = 84 χ² tests in all.
const CASES: u32 = 12;
const PROPERTIES: usize = 7;

fn checks(seed: u64) -> Checks {
    Checks::default()
        .samples(200_000)
        .tests(CASES as usize * PROPERTIES)
        .seed(common::stream_seed(seed))
}

/// A log-uniform value in `[lo, hi]`.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f32> {
    (0.0f64..=1.0).prop_map(move |t| (lo * (hi / lo).powf(t)) as f32)
}

proptest! {
    #![proptest_config(common::proptest_config(CASES))]

    /// Uniform cones of half-angle 10⁻³ … π (log-uniform) about any axis.
    #[test]
    fn cones(theta in log_uniform(1e-3, std::f64::consts::PI), axis in common::unit_vector(), seed in any::<u64>()) {
        let v = testing::verify(&Oriented::new(UniformCone::from_angle(theta), axis), &checks(seed));
        prop_assert!(v.passed(), "θ = {theta}, axis {axis}: {v}");
    }

    /// Power-cosine lobes of exponent 0 … 10⁴ about any axis. Their density is truly 0 on
    /// the horizon, where the square's boundary goes (u₀ = 1), and below f32's range a
    /// little above it for large exponents (`cos^n θ` at cos θ = 2⁻²⁴ underflows for
    /// n ≥ 7): the positivity check is off for them, the one warp of the crate that needs
    /// it (`tests/boundary.rs` checks every other).
    #[test]
    fn power_cosine_lobes(n in prop_oneof![Just(0.0f32), log_uniform(1e-2, 1e4)], axis in common::unit_vector(), seed in any::<u64>()) {
        let v = testing::verify(&Oriented::new(PowerCosine::new(n), axis), &checks(seed).zero_density_allowed());
        prop_assert!(v.passed(), "n = {n}, axis {axis}: {v}");
    }

    /// GGX visible normals, roughness 0.01 … 1 (log-uniform, anisotropic too) and incidence
    /// from normal to 1 mrad above grazing. A strongly anisotropic lobe is a thin sheet:
    /// in the chart, a cap as wide as the wide direction, the sheet is `α_min/α_max` rad
    /// across in φ, and putting ≥ 4 of the χ² sub-cells (2π/(48 · sub) wide) across it
    /// needs sub ≥ 0.52 α_max/α_min (the property found this: α = (0.94, 0.01) failed
    /// χ² with the default 6 while its expected counts were 2.5 % off).
    #[test]
    fn ggx_visible_normals(ax in log_uniform(0.01, 1.0), ay in log_uniform(0.01, 1.0), theta in 0.0f32..(std::f32::consts::FRAC_PI_2 - 1e-3), phi in 0.0f32..std::f32::consts::TAU, seed in any::<u64>()) {
        let wo = Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
        let c = checks(seed);
        let sub = ((0.52 * ax.max(ay) / ax.min(ay)).ceil() as usize).max(c.chi_square.sub);
        let v = testing::verify(&VisibleNormals { distribution: TrowbridgeReitz::anisotropic(ax, ay), wo }, &c.sub(sub));
        prop_assert!(v.passed(), "α = ({ax}, {ay}), ωo = {wo}: {v}");
    }

    /// Spherical triangles with random vertices (skipping those thinner than 0.05 rad,
    /// whose χ² sub-grid `sampling_glossy.rs` derives).
    #[test]
    fn spherical_triangles(a in common::unit_vector(), b in common::unit_vector(), c in common::unit_vector(), seed in any::<u64>()) {
        let Some(t) = SphericalTriangle::new(a, b, c) else { return Ok(()) };
        let (a, b, c) = t.vertices();
        let h_min = [(a, b, c), (b, c, a), (c, a, b)].iter().map(|&(v, p, q)| v.dot(p.cross(q).normalize()).abs().asin()).fold(f32::INFINITY, f32::min);
        prop_assume!(h_min >= 0.05);
        let v = testing::verify(&t, &checks(seed));
        prop_assert!(v.passed(), "triangle {a}, {b}, {c}: {v}");
    }

    /// Spherical rectangles: a 1 × w rectangle at distance d in a random direction and
    /// orientation, seen from the origin.
    #[test]
    fn spherical_rectangles(dir in common::unit_vector(), spin in 0.0f32..std::f32::consts::TAU, d in log_uniform(0.02, 30.0), w in log_uniform(0.1, 3.0), seed in any::<u64>()) {
        let frame = pathmath::frame::Frame::from_normal(dir);
        let (e0, e1) = (frame.to_world(Vec3::new(spin.cos(), spin.sin(), 0.0)), frame.to_world(Vec3::new(-spin.sin(), spin.cos(), 0.0)) * w);
        let corner = dir * d - 0.5 * (e0 + e1);
        let Some(r) = SphericalRectangle::new(Vec3::ZERO, corner, e0, e1) else { return Ok(()) };
        let v = testing::verify(&r, &checks(seed));
        prop_assert!(v.passed(), "rectangle {corner} + {e0}, {e1}: {v}");
    }

    /// 2-D tables of 8 × 6 with zeros and values from 10⁻³⁰ to 10³⁰ (a size that divides
    /// the harness's 288 sub-cells per axis, so that the midpoint rule is exact on the
    /// piecewise-constant pdf).
    #[test]
    fn tables_2d(values in prop::collection::vec(prop_oneof![Just(0.0f32), (-30i32..=30, 1.0f32..10.0).prop_map(|(e, m)| m * 10f32.powi(e)), 0.0f32..1.0], 48), seed in any::<u64>()) {
        let Ok(d) = Distribution2D::new(&values, 8, 6) else { return Ok(()) };
        let v = testing::verify(&d, &checks(seed));
        prop_assert!(v.passed(), "table {values:?}: {v}");
    }

    /// Environment maps of 1…40 × 1…20 pixels (sizes that divide nothing: the harness
    /// cuts its cells at the pixel edges) with black pixels and values from 10⁻³⁰ to 10³⁰.
    #[test]
    fn environment_maps(
        (w, h, values) in (1usize..=40, 1usize..=20).prop_flat_map(|(w, h)| (Just(w), Just(h), prop::collection::vec(prop_oneof![Just(0.0f32), (-30i32..=30, 1.0f32..10.0).prop_map(|(e, m)| m * 10f32.powi(e)), 0.0f32..1.0], w * h))),
        seed in any::<u64>(),
    ) {
        let map = EnvironmentMap::new(&values, w, h).unwrap();
        let v = testing::verify(&map, &checks(seed));
        prop_assert!(v.passed(), "{w} × {h} map {values:?}: {v}");
    }
}
