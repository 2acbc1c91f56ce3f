//! Every check of `pathmath::testing::verify` on one warp, the way a user runs it: one
//! call, the crate's derived defaults, the report printed.

use pathmath::sampling::Warp;
use pathmath::testing::{self, Checks, DomainPoint};

/// The crate's default checks for a test binary that runs `tests` χ² tests (Šidák).
pub fn checks(tests: usize) -> Checks {
    Checks::default().tests(tests)
}

/// Runs [`testing::verify`] on `warp` with the χ² seed derived from the base seed and
/// `stream`, prints the report, and panics with it if anything failed.
pub fn verify<W: Warp>(name: &str, warp: &W, stream: u64, checks: &Checks)
where
    W::Point: DomainPoint,
{
    let report = testing::verify(warp, &checks.seed(super::stream_seed(stream)));
    println!("{name}: {report}");
    assert!(report.passed(), "{name}: {report}");
}
