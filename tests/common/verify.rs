//! All five checks of `pathmath::testing` on one warp, with the tolerances derived once.

use pathmath::sampling::Warp;
use pathmath::testing::{self, ChiSquareConfig, DomainPoint};

/// `invert(sample(u))` against u: each direction rounds ~10 times on values of size ≤ 1,
/// through maps whose derivatives are ≤ 2π (an azimuth), so ≤ 10 · 2π · EPS/2 ≈ 4e-6;
/// 1e-5 leaves a factor 2.5. (A one-stratum error on a 64-grid is 1/64 ≈ 0.016.)
pub const ROUND_TRIP_TOL: f64 = 1e-5;

/// Finite-difference step and tolerance of the Jacobian check. With h = 2⁻¹⁴ ≈ 6e-5:
/// the one-sided truncation error is ≤ h · max|p''|/|p'|, and on the 64-grid's cell
/// centres (u ≥ 1/128) the worst curvature is that of √u₀, 1/(2u₀) ≤ 64, giving 4e-3;
/// f32 rounding of the samples (≤ 6e-8) over h adds ≤ 1e-3 per derivative. The
/// determinant combines two derivatives: ≤ 1e-2.
pub const JACOBIAN_H: f32 = 1.0 / 16384.0;
pub const JACOBIAN_TOL: f64 = 1e-2;

/// How strictly to check one warp.
#[derive(Clone, Copy, Debug)]
pub struct Checks {
    /// Chi-square tests in the test binary, for the Šidák correction.
    pub chi2_tests: usize,
    pub round_trip_tol: f64,
    pub jacobian_h: f32,
    pub jacobian_tol: f64,
    /// Whether to run the Jacobian check (see the test for why one would not).
    pub jacobian: bool,
    /// Sub-cells per chi-square cell axis (finer for densities with thin features).
    pub chi2_sub: usize,
}

impl Checks {
    pub const fn new(chi2_tests: usize) -> Checks {
        Checks { chi2_tests, round_trip_tol: ROUND_TRIP_TOL, jacobian_h: JACOBIAN_H, jacobian_tol: JACOBIAN_TOL, jacobian: true, chi2_sub: 6 }
    }

    pub fn chi2_config(&self, stream: u64) -> ChiSquareConfig {
        ChiSquareConfig { seed: super::base_seed() ^ stream, tests: self.chi2_tests, sub: self.chi2_sub, ..ChiSquareConfig::default() }
    }
}

/// Runs normalisation, chi-square, round trip, Jacobian and finiteness on `warp`, and
/// panics with the failing report.
pub fn verify<W: Warp>(name: &str, warp: &W, stream: u64, checks: &Checks)
where
    W::Point: DomainPoint,
{
    let norm = testing::normalisation(warp, 256);
    assert!(norm.passed(), "{name}: ∫ pdf = {} (coarse {})", norm.integral, norm.coarse);
    let chi2 = testing::chi_square(warp, &checks.chi2_config(stream));
    assert!(chi2.passed(), "{name}: {chi2}");
    let rt = testing::round_trip(warp, 64, checks.round_trip_tol);
    assert!(rt.passed(), "{name}: round trip {rt}");
    let jac = testing::jacobian(warp, 64, checks.jacobian_h, checks.jacobian_tol);
    assert!(jac.passed() || !checks.jacobian, "{name}: Jacobian {jac}");
    let fin = testing::finiteness(warp, 256);
    assert!(fin.passed(), "{name}: {} of {} points fail: {:?}", fin.count, fin.checked, fin.failures);
    println!("{name}: ∫pdf = {:.6}, {chi2}, round trip {:.1e}, Jacobian {:.1e}", norm.integral, rt.max_error, jac.max_error);
}
