//! Shared helpers for the integration tests: deterministic seeds, proptest settings
//! and the random unit vectors every test draws from.
#![allow(dead_code)] // each test binary uses a different subset

pub mod verify;

use glam::Vec3;
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};
use rand::SeedableRng;
use rand_pcg::Pcg64;

/// The base seed of every randomised test: `PATHMATH_TEST_SEED` when set (to re-run
/// the suite over many seeds and see that it is not tuned to a lucky one), a fixed
/// default otherwise, so that a plain `cargo test` is deterministic.
pub fn base_seed() -> u64 {
    match std::env::var("PATHMATH_TEST_SEED") {
        Ok(s) => s
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("PATHMATH_TEST_SEED must be an integer, got {s:?}")),
        Err(_) => 0x9e37_79b9_7f4a_7c15,
    }
}

/// The seed of one test's stream: the base seed mixed with a per-test stream id (times
/// an odd 64-bit constant), so that tests draw independent numbers and adding a test does
/// not change the others. Not `base ^ stream`: with small ids that made base seed 113's
/// stream 2 the same numbers as base seed 115's stream 0, so one chance event of two
/// equivalent warps showed up under several base seeds of a sweep.
pub fn stream_seed(stream: u64) -> u64 {
    base_seed() ^ stream.wrapping_mul(0xd1b5_4a32_d192_ed03)
}

/// A generator for one test's stream ([`stream_seed`]).
pub fn rng(stream: u64) -> Pcg64 {
    Pcg64::seed_from_u64(stream_seed(stream))
}

/// Proptest settings: `cases` cases from a fixed seed (derived from the base seed), so
/// property tests are as deterministic as the statistical ones.
pub fn proptest_config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(base_seed()),
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        ..Config::default()
    }
}

/// Uniform random unit vector from two uniforms (Archimedes: z uniform in [-1, 1]).
pub fn unit_from(u: f32, v: f32) -> Vec3 {
    let z = 1.0 - 2.0 * u;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = std::f32::consts::TAU * v;
    Vec3::new(r * phi.cos(), r * phi.sin(), z).normalize()
}

/// Proptest strategy: a uniformly distributed unit vector.
pub fn unit_vector() -> impl Strategy<Value = Vec3> {
    (0.0f32..=1.0, 0.0f32..1.0).prop_map(|(u, v)| unit_from(u, v))
}

/// f32 machine epsilon, 2⁻²³: the spacing of floats in [1, 2), twice the largest
/// relative rounding error of one correctly rounded operation.
pub const EPS: f32 = f32::EPSILON;

/// A lat-long environment map as users write it on a `Distribution2D` (pbrt-v3's
/// `InfiniteAreaLight`): `(u, v)` from the table, `θ = π v` from the +z pole,
/// `φ = 2π u`, and per solid angle the table's density over `[0, 1]²` divided by
/// `2π² sin θ` (the lat-long Jacobian). Correct for any table; `domain` is what the user
/// declares to the harness.
pub struct SinThetaMap {
    pub table: pathmath::sampling::Distribution2D,
    pub domain: pathmath::sampling::Domain,
}

impl SinThetaMap {
    /// `(u, v)` of a direction, in f64 (θ from atan2, accurate at the poles), and sin θ.
    fn uv(w: Vec3) -> (glam::Vec2, f64) {
        use std::f64::consts::PI;
        let d = w.as_dvec3();
        let theta = (d.x * d.x + d.y * d.y).sqrt().atan2(d.z);
        let phi = d.y.atan2(d.x).rem_euclid(2.0 * PI);
        (
            glam::Vec2::new((phi / (2.0 * PI)) as f32, (theta / PI) as f32),
            theta.sin(),
        )
    }
}

impl pathmath::sampling::Warp for SinThetaMap {
    type Point = Vec3;
    fn sample(&self, u: glam::Vec2) -> Vec3 {
        use std::f64::consts::PI;
        let (uv, _) = self.table.sample_with_pdf(u);
        let (theta, phi) = (PI * uv.y as f64, 2.0 * PI * uv.x as f64);
        Vec3::new(
            (theta.sin() * phi.cos()) as f32,
            (theta.sin() * phi.sin()) as f32,
            theta.cos() as f32,
        )
    }
    fn pdf(&self, w: Vec3) -> f32 {
        let (uv, sin) = Self::uv(w);
        let uv = uv.min(glam::Vec2::splat(1.0f32.next_down()));
        (self.table.pdf(uv) as f64 / (2.0 * std::f64::consts::PI.powi(2) * sin.max(1e-30))) as f32
    }
    fn invert(&self, w: Vec3) -> Option<glam::Vec2> {
        self.table.invert(Self::uv(w).0)
    }
    fn domain(&self) -> pathmath::sampling::Domain {
        self.domain
    }
}

/// A moment against its closed form: the mean of 10⁶ draws of `x` within 5 standard
/// errors of `exact` (plus 10⁻⁷ of it: an estimator with no variance, such as `1/p_A` of
/// a uniform density, still carries the f32 rounding of its densities), after asserting
/// that 5 standard errors are ≤ 1 % of `scale` (the size of difference the check is for:
/// a bias of 1 % of `scale` then fails).
#[allow(dead_code)] // not every test binary checks moments
pub fn check_moment(what: &str, exact: f64, scale: f64, x: &mut dyn FnMut() -> f64) {
    let n = 1_000_000;
    let (mut s, mut s2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let v = x();
        (s, s2) = (s + v, s2 + v * v);
    }
    let mean = s / n as f64;
    let se = ((s2 / n as f64 - mean * mean).max(0.0) / (n - 1) as f64).sqrt();
    assert!(
        5.0 * se <= 0.01 * scale,
        "{what}: {mean} ± {se} cannot resolve 1 % of {scale}"
    );
    assert!(
        mean.is_finite() && (mean - exact).abs() <= 5.0 * se + 1e-7 * exact.abs(),
        "{what}: {mean} ± {se}, closed form {exact}"
    );
}

/// A mean sized to a resolution (Stein's two-stage design): a pilot of `2¹⁶` draws
/// estimates the spread σ of `x`, then `n = (σ / se)²` fresh draws — at least `2¹⁶`, at
/// most `max` — give the mean and its standard error. The pilot's draws are not in the
/// mean, so the number of draws, chosen from them, does not bias it, and the z-test of the
/// mean against a closed form keeps its level. `x(i)` is draw `i` (the pilot's are
/// `i < 2¹⁶`, the mean's from there on). Returns the mean, its standard error and `n`.
#[allow(dead_code)] // not every test binary sizes its means
pub fn sized_mean(se: f64, max: u32, mut x: impl FnMut(u32) -> f64) -> (f64, f64, u32) {
    let pilot = 1u32 << 16;
    let moments = |range: std::ops::Range<u32>, x: &mut dyn FnMut(u32) -> f64| {
        let n = range.len() as f64;
        let (s, s2) = range.fold((0.0, 0.0), |(s, s2), i| {
            let v = x(i);
            (s + v, s2 + v * v)
        });
        let mean = s / n;
        (mean, (s2 / n - mean * mean).max(0.0) * n / (n - 1.0))
    };
    let (_, var) = moments(0..pilot, &mut x);
    let n = ((var / (se * se)).ceil() as u32).clamp(pilot, max);
    let (mean, var) = moments(pilot..pilot + n, &mut x);
    (mean, (var / n as f64).sqrt(), n)
}

/// The message of the panic `f` raises, if it does.
pub fn panic_message(f: impl FnOnce()) -> Option<String> {
    let payload = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).err()?;
    Some(
        payload
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default(),
    )
}
