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
        Ok(s) => s.trim().parse().unwrap_or_else(|_| panic!("PATHMATH_TEST_SEED must be an integer, got {s:?}")),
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
