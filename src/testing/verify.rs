//! All the checks in one call, with derived defaults: [`verify`].

use std::fmt;

use super::DomainPoint;
use super::chi_square::{ChiSquareConfig, ChiSquareReport, chi_square};
use super::jacobian::{JacobianReport, jacobian_adaptive};
use super::pointwise::{
    FinitenessReport, PositivityReport, WorstCase, finiteness, positivity, round_trip_derived,
};
use super::quadrature::{NormalisationReport, normalisation};
use crate::sampling::Warp;

/// What [`verify`] runs, and how hard. Every number has a default derived below; the
/// builder methods change one at a time:
///
/// ```
/// use pathmath::sampling::CosineHemisphere;
/// use pathmath::testing::{Checks, verify};
/// // Five warps checked in one test binary: correct the χ² level for all five.
/// let checks = Checks::default().tests(5).seed(7);
/// assert!(verify(&CosineHemisphere, &checks).passed());
/// ```
///
/// # The defaults, derived
///
/// * **Normalisation** on a 128 × 128 grid per chart, refined to 256 and 512: the midpoint
///   rule's error falls as h² for a smooth density and as h where the density jumps (a
///   cone's rim, a table's pixel edges), and the change between the two finest grids
///   bounds it (see [`NormalisationReport::passed`]).
/// * **χ²**: 10⁶ samples on 48 × 48 cells of the main chart (`ChiSquareConfig::default`),
///   at α = 1 % for the whole run with a Šidák correction over [`Checks::tests`]. At that
///   size the test sees a density error of a few percent over a tenth of the domain
///   (the book's detection table, chapter 1.4, measures what it catches); 10⁷ samples
///   resolve ~3× smaller errors at 10× the time.
/// * **Round trip** on a 64 × 64 grid against 10⁻⁵ plus the rounding of the sample
///   magnified by the map's conditioning ([`round_trip_derived`]): an f32 direction
///   rounds by ~6e-8 per component through maps whose inverse derivatives are ≤ 2π for
///   the well-conditioned warps, ≤ 4e-6 after ~10 roundings; 10⁻⁵ leaves a factor 2.5.
///   A one-stratum error (1/64) is 1600× that.
/// * **Jacobian** on a 32 × 32 grid against 10⁻³ plus four times the finite differences'
///   own error, with the step chosen per point ([`jacobian_adaptive`]): the base
///   tolerance is what f32 densities and samples allow where the finite difference is
///   exact, and the report's `noise` says how small an error the check could see.
/// * **Finiteness** on a 256 × 256 grid of the closed square plus its edge values.
/// * **Positivity**: `pdf(sample(u)) > 0`, finite and equal to `sample_with_pdf`'s, on a
///   256 × 256 grid of cell centres and along the square's four edges at u = 0, 2⁻²⁴,
///   1 − 2⁻²⁴ and 1 — a sample whose own density is 0 poisons every MIS weight that
///   divides by it, and rounding makes them where `u` is on or next to an edge.
#[derive(Clone, Copy, Debug)]
pub struct Checks {
    /// Grid per chart axis of the coarsest normalisation quadrature.
    pub normalisation: usize,
    /// The χ² test's settings.
    pub chi_square: ChiSquareConfig,
    /// Grid per axis of the round trip, and its base tolerance.
    pub round_trip: (usize, f64),
    /// Grid per axis of the Jacobian check, and its base tolerance.
    pub jacobian: (usize, f64),
    /// Grid per axis of the finiteness check.
    pub finiteness: usize,
    /// Grid per axis of the positivity check.
    pub positivity: usize,
    /// Whether to run the round trip (off for warps that cannot be inverted).
    pub invertible: bool,
    /// Whether the warp is one-to-one, so that its density is `1/|det J|` (off for a
    /// mixture of samplers, whose density at a point sums every branch that reaches it:
    /// then neither the Jacobian check nor the round trip applies).
    pub injective: bool,
    /// Whether `pdf(sample(u)) > 0` is required everywhere (off for a density that is
    /// truly 0 on part of the square's image, such as a power-cosine lobe's rim).
    pub positive: bool,
}

impl Default for Checks {
    fn default() -> Checks {
        Checks {
            normalisation: 128,
            chi_square: ChiSquareConfig::default(),
            round_trip: (64, 1e-5),
            jacobian: (32, 1e-3),
            finiteness: 256,
            positivity: 256,
            invertible: true,
            injective: true,
            positive: true,
        }
    }
}

impl Checks {
    /// The number of χ² tests in the run, for the Šidák correction.
    #[must_use]
    pub fn tests(mut self, tests: usize) -> Checks {
        self.chi_square.tests = tests;
        self
    }

    /// The seed of the χ² test's uniform samples.
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Checks {
        self.chi_square.seed = seed;
        self
    }

    /// The χ² test's sample count.
    #[must_use]
    pub fn samples(mut self, samples: usize) -> Checks {
        self.chi_square.samples = samples;
        self
    }

    /// The χ² test's sub-grid per cell axis for integrating expected counts (raise it for
    /// densities with features thinner than a cell: see [`ChiSquareConfig::sub`]).
    #[must_use]
    #[allow(clippy::should_implement_trait)] // a builder's name for the config's `sub`
    pub fn sub(mut self, sub: usize) -> Checks {
        self.chi_square.sub = sub;
        self
    }

    /// The family-wise significance level of the χ² tests.
    #[must_use]
    pub fn alpha(mut self, alpha: f64) -> Checks {
        self.chi_square.alpha = alpha;
        self
    }

    /// The round trip's base tolerance.
    #[must_use]
    pub fn round_trip_tolerance(mut self, tolerance: f64) -> Checks {
        self.round_trip.1 = tolerance;
        self
    }

    /// The Jacobian check's base tolerance.
    #[must_use]
    pub fn jacobian_tolerance(mut self, tolerance: f64) -> Checks {
        self.jacobian.1 = tolerance;
        self
    }

    /// No round trip: for a warp whose `invert` returns `None`.
    #[must_use]
    pub fn not_invertible(mut self) -> Checks {
        self.invertible = false;
        self
    }

    /// Not one-to-one: a mixture (a defensive light sampler drawing from a cap or its whole
    /// cone) has at a point the density of every branch that reaches it, which no single
    /// branch's Jacobian gives. Skips the Jacobian check and the round trip.
    #[must_use]
    pub fn not_injective(mut self) -> Checks {
        self.injective = false;
        self.invertible = false;
        self
    }

    /// No positivity requirement: for a density that is truly 0 on part of the square's
    /// image (say why where you use it).
    #[must_use]
    pub fn zero_density_allowed(mut self) -> Checks {
        self.positive = false;
        self
    }
}

/// The reports of every check [`verify`] ran.
#[derive(Clone, Debug)]
#[must_use = "a verification that is not looked at verifies nothing"]
pub struct Verification {
    /// Check 1: ∫ pdf = 1.
    pub normalisation: NormalisationReport,
    /// Check 2: the samples' distribution is the pdf's.
    pub chi_square: ChiSquareReport,
    /// Check 3: `invert(sample(u)) = u`; `None` when the checks said the warp is not
    /// invertible.
    pub round_trip: Option<WorstCase>,
    /// Check 4: `pdf · |det J| = 1`; `None` for a warp that is not one-to-one.
    pub jacobian: Option<JacobianReport>,
    /// Check 5: finite samples in the domain, finite non-negative pdfs, on the closed
    /// square.
    pub finiteness: FinitenessReport,
    /// Check 6: `pdf(sample(u)) > 0`; `None` when the checks allowed a zero density.
    pub positivity: Option<PositivityReport>,
}

impl Verification {
    /// Every check that ran passed.
    pub fn passed(&self) -> bool {
        self.normalisation.passed()
            && self.chi_square.passed()
            && self.round_trip.as_ref().is_none_or(WorstCase::passed)
            && self.jacobian.as_ref().is_none_or(JacobianReport::passed)
            && self.finiteness.passed()
            && self
                .positivity
                .as_ref()
                .is_none_or(PositivityReport::passed)
    }
}

impl fmt::Display for Verification {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mark = |ok: bool| if ok { "ok  " } else { "FAIL" };
        writeln!(
            f,
            "{}",
            if self.passed() {
                "verified"
            } else {
                "NOT verified"
            }
        )?;
        let n = &self.normalisation;
        writeln!(
            f,
            "  {} normalisation: ∫ pdf = {:.6} on {}² cells per chart (on the coarser grids {:.6}, {:.6})",
            mark(n.passed()),
            n.integral,
            n.resolution,
            n.coarse,
            n.coarser
        )?;
        writeln!(
            f,
            "  {} χ²: {} ({} samples)",
            mark(self.chi_square.passed()),
            self.chi_square,
            self.chi_square.samples
        )?;
        match &self.round_trip {
            Some(r) => writeln!(f, "  {} round trip: {r}", mark(r.passed()))?,
            None => writeln!(f, "  -    round trip: not run (not invertible)")?,
        }
        match &self.jacobian {
            Some(j) => writeln!(f, "  {} Jacobian: {j}", mark(j.passed()))?,
            None => writeln!(f, "  -    Jacobian: not run (not one-to-one)")?,
        }
        let fin = &self.finiteness;
        write!(
            f,
            "  {} finiteness: {} of {} points fail",
            mark(fin.passed()),
            fin.count,
            fin.checked
        )?;
        for (u, why) in fin.failures.iter().take(4) {
            write!(f, "; u = {u}: {why}")?;
        }
        writeln!(f)?;
        match &self.positivity {
            Some(p) => write!(f, "  {} pdf(sample(u)) > 0: {p}", mark(p.passed())),
            None => write!(f, "  -    pdf(sample(u)) > 0: not required"),
        }
    }
}

/// Runs every check on `warp` — normalisation, χ², round trip, Jacobian, finiteness and
/// positivity — with `checks` (use `Checks::default()`), and returns all the reports.
/// Print it when it fails: it says what ran, with what parameters, and the worst cases.
///
/// ```
/// use glam::{Vec2, Vec3};
/// use pathmath::sampling::{Domain, Warp, uniform_hemisphere, invert_uniform_hemisphere};
/// use pathmath::testing::{Checks, verify};
///
/// /// A user's warp: uniform directions on the upper hemisphere.
/// struct MyHemisphere;
/// impl Warp for MyHemisphere {
///     type Point = Vec3;
///     fn sample(&self, u: Vec2) -> Vec3 { uniform_hemisphere(u) }
///     fn pdf(&self, w: Vec3) -> f32 { if w.z >= 0.0 { 0.5 * std::f32::consts::FRAC_1_PI } else { 0.0 } }
///     fn invert(&self, w: Vec3) -> Option<Vec2> { Some(invert_uniform_hemisphere(w)) }
///     fn domain(&self) -> Domain { Domain::Cap { axis: Vec3::Z, one_minus_cos: 1.0 } }
/// }
/// let report = verify(&MyHemisphere, &Checks::default());
/// assert!(report.passed(), "{report}");
/// ```
pub fn verify<W: Warp>(warp: &W, checks: &Checks) -> Verification
where
    W::Point: DomainPoint,
{
    Verification {
        normalisation: normalisation(warp, checks.normalisation),
        chi_square: chi_square(warp, &checks.chi_square),
        round_trip: checks
            .invertible
            .then(|| round_trip_derived(warp, checks.round_trip.0, checks.round_trip.1)),
        jacobian: checks
            .injective
            .then(|| jacobian_adaptive(warp, checks.jacobian.0, checks.jacobian.1)),
        finiteness: finiteness(warp, checks.finiteness),
        positivity: checks.positive.then(|| positivity(warp, checks.positivity)),
    }
}
