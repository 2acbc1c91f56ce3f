//! [`verify_bsdf`]: every check of a [`Bsdf`] in one call — sampling against `pdf`, the
//! density's normalisation, the sample weights against `eval`, reciprocity, energy, and
//! finiteness — with defaults derived in [`BsdfChecks`].
//!
//! Per outgoing direction (`verify_direction`) the steps are functions of their own, in
//! the order they run: fit the grid to the lobe (`Grid::fitted`), draw and bin the
//! samples and check each weight (`draw`, `weight_error`), integrate per cell
//! (`integrate`), then `check_chi_square`, `check_integrals` (normalisation, albedo,
//! energy), `check_finiteness`, `check_reciprocity` and `check_delta_lobes`.

use std::collections::HashMap;
use std::fmt;

use glam::{DVec3, Vec2, Vec3};
use rand::SeedableRng;
use rand_pcg::Pcg64;
use statrs::distribution::{ContinuousCDF, Normal};

use super::charts::{Chart, charts};
use super::chi_square::{ChiSquareConfig, ChiSquareReport, open_unit, pooled_statistic, sidak};
use super::cubature::Cubature;
use crate::bsdf::{Bsdf, BsdfSample, importance_factor};
use crate::sampling::Domain;

/// What [`verify_bsdf`] runs, and how hard. The defaults, derived:
///
/// * **Outgoing directions**: `cos θo` ∈ {1, 0.7, 0.3, 0.05, 10⁻³} at the azimuth
///   `φo = 0.7` (off every axis, so that an anisotropic lobe is seen off its symmetry
///   planes), each above **and below** the surface (a dielectric's inside; a one-sided
///   reflector must then return nothing, consistently). Grazing `10⁻³` is where
///   `1/cos θo` factors and masking are extreme.
/// * **χ² per direction**: 2¹⁸ samples on 32 × 32 cells of a cap fitted to each side's
///   lobe (with coarse cells beyond), α = 1 % over every test of the run with Šidák's
///   correction. At 2¹⁸ samples a cell expecting `N/1024 ≈ 256` has σ ≈ 16, so a density
///   off by ~20 % over a tenth of the cells (100 cells at 3σ together) is far past the
///   critical value: a missing half-vector Jacobian, which is off by a factor `4 wo·h`
///   that runs over `(0, 4]`, or a doubled `G1`, which at `cos θo = 0.05` is off by
///   several times, fail by hundreds of σ.
/// * **Normalisation and energy**: the integrals of `pdf` and of `f |cos θi|` per channel
///   (in importance transport, the form whose albedo is bounded) by a global adaptive cubature on the same charts, to a
///   summed error estimate of 10⁻⁴ per side (within 2¹⁹ evaluations), refined further in
///   the cells where the samples disagree with it; its estimate plus the samples' own
///   standard error at the corrected level is the tolerance: `∫ pdf` must equal the
///   fraction of samples that were neither refused nor delta, `∫ f |cos| dω` the mean
///   weight of those samples, and the importance albedo must be ≤ 1.
/// * **Weights**: each non-delta sample's `weight` against `eval · |cos θi| / pdf` and its
///   `pdf` against `pdf(wo, wi)`, both to 10⁻³ relative, and on every 16th sample
///   `sample_importance` against `sample` times [`importance_factor`](crate::bsdf::importance_factor) (the same direction,
///   the weight to 10⁻³). The two sides see the same
///   direction through different f32 arithmetic (the sampled and the recomputed half
///   vector differ by ~10⁻⁷ rad, which moves GGX's `D` by at most `2·10⁻⁷/α` relative,
///   4·10⁻⁶ at α = 0.05); a weight that forgets the cosine is off by `1 − |cos θi|`.
/// * **Reciprocity**: `f(wo, wi)/η_o² = f(wi, wo)/η_i²` at every pair of a test direction
///   and 256 of its own samples plus 256 uniform directions, to 10⁻⁴ relative plus four
///   times the summed change of both sides under 3·10⁻⁷ rad turns of `wi` and of `wo`
///   about two axes each (the size of the f32 rounding of a half vector: what the two
///   orders of evaluation can differ by, which near grazing `wo` the `1/cos θo` and the
///   facets' `wo·h` magnify past 10⁻⁴; a non-reciprocal lobe is off by percents).
/// * **Delta lobes**: 2¹⁶ samples with `u_lobe` stratified find each delta direction and
///   the lobe's importance-transport mass; the reverse direction's mass back to `wo`
///   must be the same (reciprocity), to the corrected level of their standard errors
///   (each ≤ `w_max / (2 √M)`), and a refraction must obey Snell's law with
///   [`Bsdf::eta`] to 10⁻⁴ (f32 `refract` is good to ~10⁻⁶).
#[derive(Clone, Debug)]
pub struct BsdfChecks {
    /// The cosines of the outgoing directions (each used above and below the surface).
    pub cos_theta_o: Vec<f32>,
    /// Their azimuth (radians).
    pub phi_o: f32,
    /// The χ² test's settings (its `samples` are per outgoing direction).
    pub chi_square: ChiSquareConfig,
    /// Samples per direction whose `wi` also serve as reciprocity pairs, and as many
    /// uniform directions.
    pub reciprocity_pairs: usize,
    /// Strata of `u_lobe` for the delta lobes' masses.
    pub delta_strata: usize,
}

impl Default for BsdfChecks {
    fn default() -> BsdfChecks {
        BsdfChecks {
            cos_theta_o: vec![1.0, 0.7, 0.3, 0.05, 1e-3],
            phi_o: 0.7,
            chi_square: ChiSquareConfig {
                samples: 1 << 18,
                resolution: 32,
                ..ChiSquareConfig::default()
            },
            reciprocity_pairs: 256,
            delta_strata: 1 << 16,
        }
    }
}

impl BsdfChecks {
    /// The number of BSDFs verified in the run, for the Šidák correction.
    #[must_use]
    pub fn tests(mut self, tests: usize) -> BsdfChecks {
        self.chi_square.tests = tests;
        self
    }
    /// The seed of the uniform samples.
    #[must_use]
    pub fn seed(mut self, seed: u64) -> BsdfChecks {
        self.chi_square.seed = seed;
        self
    }
    /// Samples per outgoing direction.
    #[must_use]
    pub fn samples(mut self, samples: usize) -> BsdfChecks {
        self.chi_square.samples = samples;
        self
    }
    /// The outgoing directions' cosines.
    #[must_use]
    pub fn directions(mut self, cos_theta_o: &[f32]) -> BsdfChecks {
        self.cos_theta_o = cos_theta_o.to_vec();
        self
    }
}

/// A value with its error bound and what it is compared against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Agreement {
    /// What the quadrature gave.
    pub quadrature: f64,
    /// What the samples gave.
    pub samples: f64,
    /// The allowed difference: the quadrature's error bound plus the samples' standard
    /// error at the corrected level.
    pub tolerance: f64,
}

impl Agreement {
    /// `|quadrature − samples| ≤ tolerance`, both finite.
    #[must_use]
    pub fn passed(&self) -> bool {
        (self.quadrature - self.samples).abs() <= self.tolerance
    }
}

/// What [`verify_bsdf`] found for one outgoing direction.
#[derive(Clone, Debug)]
pub struct DirectionReport {
    /// The outgoing direction.
    pub wo: Vec3,
    /// The sampled directions' distribution against `pdf`; `None` when no sample is
    /// continuous and `pdf` integrates to 0 (a pure delta BSDF, or a reflector seen from
    /// below).
    pub chi_square: Option<ChiSquareReport>,
    /// `∫ pdf dω` against the fraction of samples neither refused nor delta.
    pub normalisation: Agreement,
    /// Fractions of the samples that were refused (`None`) and delta.
    pub refused: f64,
    /// The fraction of delta samples.
    pub delta: f64,
    /// Per channel: `∫ f |cos θi| dω` of the non-delta part against the mean weight of
    /// the non-delta samples, both in importance transport (for a BSDF that does not
    /// refract, the same as radiance; the radiance weights are checked sample by sample
    /// against `eval`).
    pub albedo: [Agreement; 3],
    /// Per channel: the importance-transport albedo (quadrature of the non-delta part plus
    /// the delta samples' mean weight) and its tolerance; must be ≤ 1 + tolerance.
    pub energy: [(f64, f64); 3],
    /// Samples whose `weight` or `pdf` disagrees with `eval` and `pdf`, and the worst:
    /// `(wi, sampled weight, eval·|cos|/pdf)`.
    pub weight_mismatches: usize,
    /// The worst weight mismatch.
    pub worst_weight: Option<(Vec3, Vec3, Vec3)>,
    /// Samples, `eval` or `pdf` values that were not finite, negative, or not unit, and the
    /// first such.
    pub invalid: usize,
    /// What the first invalid value was.
    pub first_invalid: Option<String>,
}

impl DirectionReport {
    /// Every check for this direction passed.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.chi_square.as_ref().is_none_or(ChiSquareReport::passed)
            && self.normalisation.passed()
            && self.albedo.iter().all(Agreement::passed)
            && self.energy.iter().all(|&(a, t)| a <= 1.0 + t)
            && self.weight_mismatches == 0
            && self.invalid == 0
    }
}

/// The pairs checked for reciprocity, and the worst.
#[derive(Clone, Debug, Default)]
pub struct ReciprocityReport {
    /// Pairs `(wo, wi)` of non-delta directions checked.
    pub pairs: usize,
    /// Pairs outside the tolerance.
    pub failures: usize,
    /// The worst, relative to its tolerance: `(wo, wi, f(wo, wi)/η_o², f(wi, wo)/η_i²)`.
    pub worst: Option<(Vec3, Vec3, Vec3, Vec3)>,
    /// Delta-lobe pairs checked (the lobe's mass from `wo` to `wi` against the mass back).
    pub delta_pairs: usize,
    /// Delta pairs whose masses differ, or whose refraction breaks Snell's law.
    pub delta_failures: usize,
    /// The worst delta pair: `(wo, wi, mass forward, mass back)` (importance transport).
    pub worst_delta: Option<(Vec3, Vec3, Vec3, Vec3)>,
}

impl ReciprocityReport {
    /// No failure.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.failures == 0 && self.delta_failures == 0
    }
}

/// The result of [`verify_bsdf`].
#[derive(Clone, Debug)]
#[must_use = "a verification that is not looked at verifies nothing"]
pub struct BsdfVerification {
    /// One report per outgoing direction.
    pub directions: Vec<DirectionReport>,
    /// Reciprocity over all of them.
    pub reciprocity: ReciprocityReport,
}

impl BsdfVerification {
    /// Every check passed, and at least one outgoing direction was checked (a
    /// verification that checks nothing fails: [`BsdfChecks::directions`] was empty).
    #[must_use]
    pub fn passed(&self) -> bool {
        !self.directions.is_empty()
            && self.directions.iter().all(DirectionReport::passed)
            && self.reciprocity.passed()
    }

    /// The names of the checks that failed, in a fixed order: `"nothing checked"` (no
    /// outgoing direction), `"χ²"`, `"normalisation"`, `"albedo"` (quadrature against the
    /// weights), `"energy"`, `"weights"`, `"finiteness"`, `"reciprocity"`, `"delta
    /// reciprocity"`. Empty when it passed.
    #[must_use]
    pub fn failures(&self) -> Vec<&'static str> {
        let d = &self.directions;
        let any = |f: &dyn Fn(&DirectionReport) -> bool| d.iter().any(f);
        let mut out = Vec::new();
        let checks: [(&'static str, bool); 9] = [
            ("nothing checked", d.is_empty()),
            (
                "χ²",
                any(&|r| r.chi_square.as_ref().is_some_and(|c| !c.passed())),
            ),
            ("normalisation", any(&|r| !r.normalisation.passed())),
            ("albedo", any(&|r| !r.albedo.iter().all(Agreement::passed))),
            (
                "energy",
                any(&|r| !r.energy.iter().all(|&(a, t)| a <= 1.0 + t)),
            ),
            ("weights", any(&|r| r.weight_mismatches > 0)),
            ("finiteness", any(&|r| r.invalid > 0)),
            ("reciprocity", self.reciprocity.failures > 0),
            ("delta reciprocity", self.reciprocity.delta_failures > 0),
        ];
        for (name, failed) in checks {
            if failed {
                out.push(name);
            }
        }
        out
    }
}

impl fmt::Display for BsdfVerification {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mark = |ok: bool| if ok { "ok  " } else { "FAIL" };
        writeln!(
            f,
            "{}",
            if self.passed() {
                "BSDF verified"
            } else {
                "BSDF NOT verified"
            }
        )?;
        if self.directions.is_empty() {
            writeln!(
                f,
                "  FAIL no outgoing direction was checked (BsdfChecks::directions is empty): \
                 a verification that checks nothing verifies nothing"
            )?;
        }
        for d in &self.directions {
            writeln!(
                f,
                "  {} wo = ({:.4}, {:.4}, {:.4}): refused {:.4}, delta {:.4}",
                mark(d.passed()),
                d.wo.x,
                d.wo.y,
                d.wo.z,
                d.refused,
                d.delta
            )?;
            match &d.chi_square {
                Some(c) => writeln!(f, "       {} χ²: {c}", mark(c.passed()))?,
                None => writeln!(f, "       -    χ²: no continuous part")?,
            }
            let n = &d.normalisation;
            writeln!(
                f,
                "       {} ∫ pdf = {:.6}, non-delta samples {:.6} (± {:.1e})",
                mark(n.passed()),
                n.quadrature,
                n.samples,
                n.tolerance
            )?;
            let a = &d.albedo;
            writeln!(
                f,
                "       {} ∫ f|cos| = ({:.5}, {:.5}, {:.5}), sample weights ({:.5}, {:.5}, {:.5})",
                mark(a.iter().all(Agreement::passed)),
                a[0].quadrature,
                a[1].quadrature,
                a[2].quadrature,
                a[0].samples,
                a[1].samples,
                a[2].samples
            )?;
            let e = &d.energy;
            writeln!(
                f,
                "       {} albedo (importance) ({:.5}, {:.5}, {:.5}) ≤ 1",
                mark(e.iter().all(|&(a, t)| a <= 1.0 + t)),
                e[0].0,
                e[1].0,
                e[2].0
            )?;
            write!(
                f,
                "       {} weight = eval·|cos|/pdf: {} mismatches",
                mark(d.weight_mismatches == 0),
                d.weight_mismatches
            )?;
            if let Some((wi, got, want)) = d.worst_weight {
                write!(f, " (worst at wi = {wi}: {got} vs {want})")?;
            }
            writeln!(f)?;
            if d.invalid > 0 {
                writeln!(
                    f,
                    "       FAIL {} invalid values; first: {}",
                    d.invalid,
                    d.first_invalid.as_deref().unwrap_or("")
                )?;
            }
        }
        let r = &self.reciprocity;
        write!(
            f,
            "  {} reciprocity: {} of {} pairs fail",
            mark(r.failures == 0),
            r.failures,
            r.pairs
        )?;
        if let (Some((wo, wi, a, b)), true) = (r.worst, r.failures > 0) {
            write!(f, " (worst wo = {wo}, wi = {wi}: {a} vs {b})")?;
        }
        writeln!(f)?;
        write!(
            f,
            "  {} delta lobes: {} of {} pairs fail",
            mark(r.delta_failures == 0),
            r.delta_failures,
            r.delta_pairs
        )?;
        if let (Some((wo, wi, a, b)), true) = (r.worst_delta, r.delta_failures > 0) {
            write!(
                f,
                " (worst wo = {wo}, wi = {wi}: mass {a} forward, {b} back)"
            )?;
        }
        Ok(())
    }
}

/// The summed error estimate the cubature aims at per side, as a fraction of the unit
/// mass: 10⁻⁴, a tenth of the samples' standard error of a fraction near ½ at 2¹⁸
/// samples (10⁻³), so that the tolerances are mostly the samples'.
const CUBATURE_TARGET: f64 = 1e-4;
/// Evaluations the cubature may spend per side and direction (each evaluates `pdf`,
/// `eval` and `eval_importance`), and again on the cells the samples point to. A lobe it
/// cannot resolve within them keeps a larger error estimate, which the tolerances
/// include and the report shows.
const CUBATURE_BUDGET: usize = 1 << 19;

/// The cap about which one side's samples gather: the direction of their mean and the
/// `1 − cos` that holds half of them (a hemisphere about the side's normal when there are
/// none); the other half falls in the geometric rows beyond it. Half, not 90 %: an
/// anisotropic lobe (α = 0.4 × 0.08) seen at normal incidence reaches far along one axis,
/// and a cap holding 90 % of it put the whole narrow direction inside the cap's first row,
/// where a 6 × 6 sub-grid misintegrated the pole's cells by percents (χ² p = 10⁻¹⁸ for a
/// correct BSDF; with half, the expected counts agree with a 12 × 12 sub-grid). The
/// samples choose where the grid is fine, never a value.
fn fitted_cap(points: &[Vec3], sign: f32) -> Domain {
    let mean: DVec3 = points.iter().map(|p| p.as_dvec3()).sum();
    let axis = if mean.length() > 1e-3 * points.len() as f64 {
        mean.normalize().as_vec3()
    } else {
        Vec3::Z * sign
    };
    if points.is_empty() {
        return Domain::Cap {
            axis,
            one_minus_cos: 1.0,
        };
    }
    let mut d: Vec<f32> = points.iter().map(|p| 1.0 - p.dot(axis)).collect();
    d.sort_by(f32::total_cmp);
    Domain::Cap {
        axis,
        one_minus_cos: d[d.len() / 2].clamp(1e-4, 2.0),
    }
}

fn invalid_value(what: &str, wo: Vec3, v: impl fmt::Display) -> String {
    format!("{what} from wo = {wo}: {v}")
}

/// The delta lobes from `wo`: each lobe's direction and its mass per channel in
/// importance transport (the mean, over `m` samples with `u_lobe` stratified, of the
/// weight of the samples that took it), and the largest weight seen.
fn delta_lobes<B: Bsdf + ?Sized>(
    bsdf: &B,
    wo: Vec3,
    m: usize,
    rng: &mut Pcg64,
) -> (Vec<(Vec3, DVec3)>, f64) {
    let mut lobes: HashMap<[i32; 3], (Vec3, DVec3)> = HashMap::new();
    let mut w_max = 0.0f64;
    for k in 0..m {
        let u = Vec2::new(open_unit(rng), open_unit(rng));
        let u_lobe = (k as f32 + open_unit(rng)) / m as f32;
        let Some(s) = bsdf.sample_importance(wo, u, u_lobe.min(1.0 - f32::EPSILON / 2.0)) else {
            continue;
        };
        if !s.delta || !s.wi.is_finite() || !s.weight.is_finite() {
            continue;
        }
        // Directions of one lobe agree to rounding (~10⁻⁷); a grid of 10⁻⁴ keys them.
        let key = (s.wi * 1e4).round().as_ivec3().to_array();
        let e = lobes.entry(key).or_insert((s.wi, DVec3::ZERO));
        e.1 += s.weight.as_dvec3() / m as f64;
        w_max = w_max.max(s.weight.max_element() as f64);
    }
    (lobes.into_values().collect(), w_max)
}

/// Runs every check of a BSDF (see [`BsdfChecks`] for what and how hard) and returns the
/// reports; print the result when it fails: it says what ran and the worst cases.
///
/// ```
/// use pathmath::bsdf::{Bsdf, BsdfSample, Lambertian};
/// use pathmath::glam::{Vec2, Vec3};
/// use pathmath::testing::{BsdfChecks, verify_bsdf};
///
/// assert!(verify_bsdf(&Lambertian::new(Vec3::splat(0.5)), &BsdfChecks::default()).passed());
///
/// /// A user's diffuse BSDF whose sample weight forgot that f already holds 1/π.
/// struct Dim;
/// impl Bsdf for Dim {
///     fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 { Lambertian::new(Vec3::ONE).eval(wo, wi) }
///     fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 { Lambertian::new(Vec3::ONE).pdf(wo, wi) }
///     fn sample(&self, wo: Vec3, u: Vec2, l: f32) -> Option<BsdfSample> {
///         let mut s = Lambertian::new(Vec3::ONE).sample(wo, u, l)?;
///         s.weight /= std::f32::consts::PI;
///         Some(s)
///     }
/// }
/// let report = verify_bsdf(&Dim, &BsdfChecks::default().directions(&[0.5]));
/// assert!(!report.passed());
/// assert!(report.directions[0].weight_mismatches > 0, "{report}");
/// ```
pub fn verify_bsdf<B: Bsdf + ?Sized>(bsdf: &B, checks: &BsdfChecks) -> BsdfVerification {
    let wos = outgoing_directions(checks);
    let run = Run::new(bsdf, checks, wos.len());
    let mut rng = Pcg64::seed_from_u64(checks.chi_square.seed);
    let mut tally = Tally::default();
    let directions = wos
        .iter()
        .map(|&wo| verify_direction(&run, wo, &mut rng, &mut tally))
        .collect();
    BsdfVerification {
        directions,
        reciprocity: tally.report,
    }
}

/// The outgoing directions: each cosine of [`BsdfChecks::cos_theta_o`] at the azimuth
/// `phi_o`, above the surface and mirrored below it.
fn outgoing_directions(checks: &BsdfChecks) -> Vec<Vec3> {
    let mut wos = Vec::new();
    for &c in &checks.cos_theta_o {
        let s = (1.0 - c * c).max(0.0).sqrt();
        let w = Vec3::new(s * checks.phi_o.cos(), s * checks.phi_o.sin(), c).normalize();
        wos.push(w);
        wos.push(w * Vec3::new(1.0, 1.0, -1.0));
    }
    wos
}

/// What every check of one run shares.
struct Run<'a, B: ?Sized> {
    bsdf: &'a B,
    checks: &'a BsdfChecks,
    /// Samples per direction.
    n: usize,
    /// The Šidák-corrected level of every comparison, and its two-sided normal quantile.
    alpha_c: f64,
    z: f64,
    /// [`Bsdf::eta`].
    eta: f32,
}

impl<'a, B: Bsdf + ?Sized> Run<'a, B> {
    fn new(bsdf: &'a B, checks: &'a BsdfChecks, directions: usize) -> Run<'a, B> {
        let config = &checks.chi_square;
        // Every statistical comparison of the run shares α: χ², normalisation, three
        // albedos, three energies per direction, and the delta pairs (at most two lobes
        // each way).
        let per_run = ChiSquareConfig {
            tests: config.tests.max(1) * directions * 10,
            ..*config
        };
        let alpha_c = sidak(&per_run);
        Run {
            bsdf,
            checks,
            n: config.samples.max(1),
            alpha_c,
            z: Normal::standard().inverse_cdf(1.0 - alpha_c / 2.0),
            eta: bsdf.eta(),
        }
    }

    /// The index of refraction on `w`'s side (1 above the surface).
    fn index(&self, w: Vec3) -> f32 {
        if w.z < 0.0 { self.eta } else { 1.0 }
    }
}

/// Reciprocity over all directions: the report and the worst cases so far, relative to
/// their tolerances.
#[derive(Default)]
struct Tally {
    report: ReciprocityReport,
    worst: f64,
    delta_worst: f64,
}

/// Invalid values (not finite, negative, not unit) and the first one.
#[derive(Default)]
struct Invalid {
    count: usize,
    first: Option<String>,
}

impl Invalid {
    fn note(&mut self, what: String) {
        self.count += 1;
        self.first.get_or_insert(what);
    }
}

/// Every check from one outgoing direction, in order: draw the samples, integrate, χ²,
/// normalisation and energy, finiteness, reciprocity (tallied over the run), delta lobes.
fn verify_direction<B: Bsdf + ?Sized>(
    run: &Run<'_, B>,
    wo: Vec3,
    rng: &mut Pcg64,
    tally: &mut Tally,
) -> DirectionReport {
    let grid = Grid::fitted(run, wo);
    let mut draw = draw(run, wo, &grid, rng);
    let mut cubatures = integrate(run.bsdf, wo, &grid);
    let chi_square = check_chi_square(run, wo, &grid, &mut cubatures, &draw);
    let (normalisation, albedo, energy) = check_integrals(run, &cubatures, &draw);
    check_finiteness(run, wo, &mut draw.invalid);
    check_reciprocity(run, wo, std::mem::take(&mut draw.pair_wi), rng, tally);
    check_delta_lobes(run, wo, draw.delta, rng, tally);
    let nf = run.n as f64;
    DirectionReport {
        wo,
        chi_square,
        normalisation,
        refused: draw.refused as f64 / nf,
        delta: draw.delta as f64 / nf,
        albedo,
        energy,
        weight_mismatches: draw.mismatches,
        worst_weight: draw.worst_weight,
        invalid: draw.invalid.count,
        first_invalid: draw.invalid.first,
    }
}

/// Where one direction's samples are binned and its integrals computed: per side of the
/// surface (0 above, 1 below), the charts of a cap fitted to that side's lobe
/// ([`fitted_cap`]) and their cells per axis (`res × res` on the cap, `res/4 × res` in the
/// rows beyond it).
struct Grid {
    charts: [Vec<Chart>; 2],
    dims: [Vec<(usize, usize)>; 2],
    res: usize,
}

impl Grid {
    /// A pilot of 4096 samples, with its own generator, fits a cap to each side's lobe.
    fn fitted<B: Bsdf + ?Sized>(run: &Run<'_, B>, wo: Vec3) -> Grid {
        let config = &run.checks.chi_square;
        let mut pilot_rng = Pcg64::seed_from_u64(config.seed ^ 0x9e37_79b9_7f4a_7c15);
        let mut pilot = [Vec::new(), Vec::new()];
        for _ in 0..4096 {
            let u = Vec2::new(open_unit(&mut pilot_rng), open_unit(&mut pilot_rng));
            if let Some(s) = run.bsdf.sample(wo, u, open_unit(&mut pilot_rng))
                && !s.delta
                && s.wi.is_finite()
            {
                pilot[(s.wi.z < 0.0) as usize].push(s.wi);
            }
        }
        let res = config.resolution.max(2);
        let dims = |k: usize| {
            if k == 0 {
                (res, res)
            } else {
                ((res / 4).max(2), res)
            }
        };
        let charts = [0, 1].map(|side| charts(fitted_cap(&pilot[side], sign(side))));
        let dims = charts
            .each_ref()
            .map(|cs| (0..cs.len()).map(dims).collect());
        Grid { charts, dims, res }
    }

    /// Zero counts for every cell of both sides.
    fn zeros(&self) -> [Vec<Vec<f64>>; 2] {
        self.dims
            .each_ref()
            .map(|d| d.iter().map(|&(n0, n1)| vec![0.0; n0 * n1]).collect())
    }

    /// The side of `w` and its (chart, cell) on that side; no cell outside every chart.
    fn cell(&self, w: Vec3) -> (usize, Option<(usize, usize)>) {
        let side = (w.z < 0.0) as usize;
        let cell = self.charts[side].iter().enumerate().find_map(|(k, c)| {
            let (s0, s1) = c.coords(w)?;
            let (n0, n1) = self.dims[side][k];
            Some((
                k,
                ((s0 * n0 as f64) as usize).min(n0 - 1) * n1
                    + ((s1 * n1 as f64) as usize).min(n1 - 1),
            ))
        });
        (side, cell)
    }
}

/// +1 for the side above the surface (0), −1 below (1).
fn sign(side: usize) -> f32 {
    if side == 0 { 1.0 } else { -1.0 }
}

/// What one direction's samples gave.
struct Draw {
    /// Continuous samples per side, chart and cell.
    observed: [Vec<Vec<f64>>; 2],
    /// Of those, the samples where `pdf` is 0 at the point.
    zero_density: [Vec<Vec<f64>>; 2],
    refused: usize,
    delta: usize,
    continuous: usize,
    /// Continuous samples in no cell.
    unbinned: usize,
    /// Sums of the continuous samples' importance weights and of their squares.
    sum_w: DVec3,
    sum_w2: DVec3,
    /// The same for the delta samples.
    sum_delta: DVec3,
    sum_delta2: DVec3,
    /// Samples whose weight or pdf disagrees with `eval` and `pdf`, and the worst.
    mismatches: usize,
    worst_weight: Option<(Vec3, Vec3, Vec3)>,
    /// The first continuous samples' directions, for reciprocity.
    pair_wi: Vec<Vec3>,
    invalid: Invalid,
}

/// Draws the samples: bins the continuous ones, counts the refused and delta ones, and
/// checks each sample's weight and pdf ([`weight_error`]).
fn draw<B: Bsdf + ?Sized>(run: &Run<'_, B>, wo: Vec3, grid: &Grid, rng: &mut Pcg64) -> Draw {
    let bsdf = run.bsdf;
    let mut d = Draw {
        observed: grid.zeros(),
        zero_density: grid.zeros(),
        refused: 0,
        delta: 0,
        continuous: 0,
        unbinned: 0,
        sum_w: DVec3::ZERO,
        sum_w2: DVec3::ZERO,
        sum_delta: DVec3::ZERO,
        sum_delta2: DVec3::ZERO,
        mismatches: 0,
        worst_weight: None,
        pair_wi: Vec::new(),
        invalid: Invalid::default(),
    };
    let mut worst_rel = 0.0f32;
    for _ in 0..run.n {
        let u = Vec2::new(open_unit(rng), open_unit(rng));
        let u_lobe = open_unit(rng);
        let Some(s) = bsdf.sample(wo, u, u_lobe) else {
            d.refused += 1;
            continue;
        };
        if !(s.wi.is_finite()
            && (s.wi.length() - 1.0).abs() <= 1e-4
            && s.weight.is_finite()
            && s.weight.min_element() >= 0.0
            && s.pdf.is_finite()
            && s.pdf >= 0.0)
        {
            d.invalid.note(invalid_value(
                "sample",
                wo,
                format!("wi = {}, weight = {}, pdf = {}", s.wi, s.weight, s.pdf),
            ));
            continue;
        }
        if s.delta {
            d.delta += 1;
            let w = bsdf
                .sample_importance(wo, u, u_lobe)
                .map_or(DVec3::ZERO, |s| s.weight.as_dvec3());
            d.sum_delta += w;
            d.sum_delta2 += w * w;
            continue;
        }
        d.continuous += 1;
        // The albedo is compared in importance transport (the form bounded by 1): the
        // radiance weight times the crate's factor, which every 16th sample checks
        // against the BSDF's own `sample_importance`.
        let imp = s.weight * importance_factor(run.eta, wo, s.wi);
        let w = imp.as_dvec3();
        d.sum_w += w;
        d.sum_w2 += w * w;
        let p = bsdf.pdf(wo, s.wi);
        let importance = d.continuous.is_multiple_of(16).then_some((u, u_lobe, imp));
        let (rel, want) = weight_error(bsdf, wo, &s, p, importance);
        if rel.is_nan() || rel > 1e-3 {
            d.mismatches += 1;
            if rel.is_nan() || rel > worst_rel {
                worst_rel = rel;
                d.worst_weight = Some((s.wi, s.weight, want));
            }
        }
        if d.pair_wi.len() < run.checks.reciprocity_pairs {
            d.pair_wi.push(s.wi);
        }
        match grid.cell(s.wi) {
            (side, Some((k, i))) => {
                d.observed[side][k][i] += 1.0;
                if p.is_nan() || p <= 0.0 {
                    d.zero_density[side][k][i] += 1.0;
                }
            }
            (_, None) => d.unbinned += 1,
        }
    }
    d
}

/// How far a continuous sample's `weight` is from `eval · |cos θi| / pdf` and its `pdf`
/// from `pdf(wo, wi)` (`p`), relative, the larger of the two; with `importance` = `(u,
/// u_lobe, the importance weight the crate's factor gives)`, also how far
/// `sample_importance` is from that weight (∞ if it returns another direction or none).
/// Returns it with `eval · |cos θi| / pdf`.
fn weight_error<B: Bsdf + ?Sized>(
    bsdf: &B,
    wo: Vec3,
    s: &BsdfSample,
    p: f32,
    importance: Option<(Vec2, f32, Vec3)>,
) -> (f32, Vec3) {
    let f = bsdf.eval(wo, s.wi);
    let want = f * s.wi.z.abs() / p;
    let mut rel = ((want - s.weight).abs().max_element()
        / want
            .max_element()
            .max(s.weight.max_element())
            .max(f32::MIN_POSITIVE))
    .max((p - s.pdf).abs() / p.max(s.pdf));
    if let Some((u, u_lobe, imp)) = importance {
        rel = rel.max(
            bsdf.sample_importance(wo, u, u_lobe)
                .map_or(f32::INFINITY, |t| {
                    if t.wi == s.wi {
                        (t.weight - imp).abs().max_element()
                            / imp.max_element().max(f32::MIN_POSITIVE)
                    } else {
                        f32::INFINITY
                    }
                }),
        );
    }
    (rel, want)
}

/// The integrand of one side (`sign` +1 above, −1 below): the pdf, and `f |cos θi|` per
/// channel in importance transport; 0 on the other side.
fn integrand<B: Bsdf + ?Sized>(bsdf: &B, wo: Vec3, sign: f32) -> impl Fn(Vec3) -> [f64; 4] + '_ {
    let eta = bsdf.eta();
    move |w: Vec3| {
        let c = w.z * sign;
        if c.is_nan() || c <= 0.0 {
            return [0.0; 4];
        }
        // (The importance form is the radiance form where nothing refracts.)
        let g = if eta == 1.0 {
            bsdf.eval(wo, w)
        } else {
            bsdf.eval_importance(wo, w)
        }
        .as_dvec3();
        let c = f64::from(w.z.abs());
        [f64::from(bsdf.pdf(wo, w)), g.x * c, g.y * c, g.z * c]
    }
}

/// The integrals per cell of both sides' charts ([`integrand`]), by the global adaptive
/// cubature to [`CUBATURE_TARGET`].
fn integrate<B: Bsdf + ?Sized>(bsdf: &B, wo: Vec3, grid: &Grid) -> [Cubature<4>; 2] {
    [0, 1].map(|side| {
        Cubature::new(
            &grid.charts[side],
            &grid.dims[side],
            &integrand(bsdf, wo, sign(side)),
            CUBATURE_TARGET,
            CUBATURE_BUDGET,
        )
    })
}

/// χ², conditional on the number of continuous samples: the expected counts are the
/// pdf's cell integrals scaled to that number (their total is the normalisation check's
/// business). Cells whose counts are more than 3σ off, or that have samples but expect
/// fewer than 5, are integrated again to a tighter target: the samples choose where to
/// look harder, never the value. `None` when there is nothing to test: no continuous
/// sample and `pdf` integrates to 0.
fn check_chi_square<B: Bsdf + ?Sized>(
    run: &Run<'_, B>,
    wo: Vec3,
    grid: &Grid,
    cubatures: &mut [Cubature<4>; 2],
    draw: &Draw,
) -> Option<ChiSquareReport> {
    let continuous = draw.continuous;
    let total = cubatures.iter().map(|c| c.total(0).0).sum::<f64>();
    let initial: Vec<f64> = cubatures
        .iter()
        .flat_map(|c| c.values.iter().map(|v| v[0]))
        .collect();
    if continuous == 0 && (total.is_nan() || total <= 0.0) {
        return None;
    }
    // (Nothing integrated anywhere: every cell with samples is refined, from 0.)
    let scale = if total > 0.0 {
        continuous as f64 / total
    } else {
        0.0
    };
    for (side, cub) in cubatures.iter_mut().enumerate() {
        let o: Vec<f64> = draw.observed[side].iter().flatten().copied().collect();
        let suspect: Vec<usize> = (0..o.len())
            .filter(|&i| {
                let e = cub.values[i][0] * scale;
                (o[i] - e).abs() > 3.0 * e.max(1.0).sqrt() || (o[i] > 0.0 && e < 5.0)
            })
            .collect();
        let f = integrand(run.bsdf, wo, sign(side));
        cub.refine_cells(
            &grid.charts[side],
            &suspect,
            &f,
            1e-3 * CUBATURE_TARGET * suspect.len() as f64,
            CUBATURE_BUDGET,
            3,
        );
        // Still nothing where samples landed: a sliver of the support thinner than the
        // 64 × 64 points per cell (a lobe at the horizon, cut by it). Once more, to
        // 256 × 256.
        let needles: Vec<usize> = suspect
            .into_iter()
            .filter(|&i| o[i] > 0.0 && cub.values[i][0] * scale < 1e-3 * o[i])
            .collect();
        cub.refine_cells(
            &grid.charts[side],
            &needles,
            &f,
            1e-3 * CUBATURE_TARGET * needles.len() as f64,
            CUBATURE_BUDGET,
            5,
        );
    }
    let mut e: Vec<f64> = cubatures
        .iter()
        .flat_map(|c| c.values.iter().map(|v| v[0]))
        .collect();
    let sum: f64 = e.iter().sum();
    // A sample where the density is 0, in a cell where it integrates to 0, cannot come
    // from that density (as in `chi_square`).
    let zero: Vec<f64> = draw
        .zero_density
        .iter()
        .flatten()
        .flatten()
        .copied()
        .collect();
    let impossible = draw.unbinned
        + (0..e.len())
            .filter(|&i| e[i].is_nan() || e[i] <= 0.0)
            .map(|i| zero[i] as usize)
            .sum::<usize>();
    if sum > 0.0 {
        e.iter_mut().for_each(|v| *v *= continuous as f64 / sum);
    }
    let o: Vec<f64> = draw.observed.iter().flatten().flatten().copied().collect();
    let (statistic, dof, p_value) = if sum > 0.0 {
        pooled_statistic(&e, &o, &initial)
    } else {
        (f64::INFINITY, 1, 0.0)
    };
    let main = grid.res * grid.res;
    Some(ChiSquareReport {
        statistic,
        dof,
        p_value,
        alpha_corrected: run.alpha_c,
        impossible,
        observed: o[..main].to_vec(),
        expected: e[..main].to_vec(),
        resolution: grid.res,
        samples: continuous,
    })
}

/// Normalisation, `∫ pdf` against the continuous fraction; per channel, the importance
/// albedo of the continuous part against the mean weight, and with the delta lobes' mean
/// weight the energy, which must be ≤ 1 (each with its tolerance: the samples' standard
/// error at the corrected level plus the cubature's error estimate).
fn check_integrals<B: Bsdf + ?Sized>(
    run: &Run<'_, B>,
    cubatures: &[Cubature<4>; 2],
    draw: &Draw,
) -> (Agreement, [Agreement; 3], [(f64, f64); 3]) {
    let (z, nf) = (run.z, run.n as f64);
    let total = |c: usize| {
        cubatures
            .iter()
            .map(|k| k.total(c))
            .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1))
    };
    let (int_pdf, err_pdf) = total(0);
    let frac = draw.continuous as f64 / nf;
    let normalisation = Agreement {
        quadrature: int_pdf,
        samples: frac,
        tolerance: z * (frac * (1.0 - frac) / nf).sqrt() + err_pdf + 1e-5,
    };
    let mean = draw.sum_w / nf;
    let var = (draw.sum_w2 / nf - mean * mean).max(DVec3::ZERO);
    let d_mean = draw.sum_delta / nf;
    let d_var = (draw.sum_delta2 / nf - d_mean * d_mean).max(DVec3::ZERO);
    let mut albedo = [Agreement {
        quadrature: 0.0,
        samples: 0.0,
        tolerance: 0.0,
    }; 3];
    let mut energy = [(0.0, 0.0); 3];
    for c in 0..3 {
        let (q, qe) = total(1 + c);
        albedo[c] = Agreement {
            quadrature: q,
            samples: mean[c],
            tolerance: z * (var[c] / nf).sqrt() + qe + 1e-5,
        };
        energy[c] = (q + d_mean[c], z * (d_var[c] / nf).sqrt() + qe + 1e-5);
    }
    (normalisation, albedo, energy)
}

/// `eval` and `pdf` on a 32 × 64 grid of directions: finite and not negative; and the
/// samples at the square's edges and corners valid too.
fn check_finiteness<B: Bsdf + ?Sized>(run: &Run<'_, B>, wo: Vec3, invalid: &mut Invalid) {
    let bsdf = run.bsdf;
    for i in 0..32 {
        for j in 0..64 {
            let zc = 1.0 - 2.0 * (i as f32 + 0.5) / 32.0;
            let phi = std::f32::consts::TAU * (j as f32 + 0.5) / 64.0;
            let r = (1.0 - zc * zc).max(0.0).sqrt();
            let w = Vec3::new(r * phi.cos(), r * phi.sin(), zc);
            let (f, p) = (bsdf.eval(wo, w), bsdf.pdf(wo, w));
            if !(f.is_finite() && f.min_element() >= 0.0 && p.is_finite() && p >= 0.0) {
                invalid.note(invalid_value(
                    "eval/pdf",
                    wo,
                    format!("wi = {w}: f = {f}, pdf = {p}"),
                ));
            }
        }
    }
    for &a in &[0.0f32, 1.0 - f32::EPSILON / 2.0, 1.0] {
        for &b in &[0.0f32, 0.5, 1.0] {
            for &l in &[0.0f32, 0.5, 1.0 - f32::EPSILON / 2.0] {
                for u in [Vec2::new(a, b), Vec2::new(b, a)] {
                    if let Some(s) = bsdf.sample(wo, u, l)
                        && !(s.wi.is_finite()
                            && s.weight.is_finite()
                            && s.weight.min_element() >= 0.0
                            && s.pdf.is_finite()
                            && s.pdf >= 0.0)
                    {
                        invalid.note(invalid_value(
                            "sample at the edge",
                            wo,
                            format!("u = {u}, u_lobe = {l}: {s:?}"),
                        ));
                    }
                }
            }
        }
    }
}

/// Reciprocity, `f(wo, wi)/η_o² = f(wi, wo)/η_i²`, at the samples' directions `pairs` and
/// at as many uniform ones.
fn check_reciprocity<B: Bsdf + ?Sized>(
    run: &Run<'_, B>,
    wo: Vec3,
    mut pairs: Vec<Vec3>,
    rng: &mut Pcg64,
    tally: &mut Tally,
) {
    for _ in 0..run.checks.reciprocity_pairs {
        let u = Vec2::new(open_unit(rng), open_unit(rng));
        pairs.push(crate::sampling::uniform_sphere(u));
    }
    let side = |a: Vec3, b: Vec3| run.bsdf.eval(a, b).as_dvec3() / (run.index(a) as f64).powi(2);
    let rec = &mut tally.report;
    for &wi in &pairs {
        let (x, y) = (side(wo, wi), side(wi, wo));
        // The change under turns of wi and of wo by 3·10⁻⁷ rad, each about two axes
        // across it: what the rounding of the two evaluation orders can move f by.
        let mut change = DVec3::ZERO;
        for (a, b) in [(wo, wi), (wi, wo)] {
            let (t, u) = b.any_orthonormal_pair();
            for d in [t, u] {
                let bt = (b + 3e-7 * d).normalize();
                change += (side(a, bt) - side(a, b)).abs() + (side(bt, a) - side(b, a)).abs();
            }
        }
        let tol = 1e-4 * x.max(y) + 4.0 * change;
        let excess = ((x - y).abs() - tol).max_element();
        rec.pairs += 1;
        if excess.is_nan() || excess > 0.0 {
            rec.failures += 1;
        }
        let rel = ((x - y).abs() / tol.max(DVec3::splat(1e-300))).max_element();
        if rel.is_nan() || rel > tally.worst || rec.worst.is_none() {
            tally.worst = rel;
            rec.worst = Some((wo, wi, x.as_vec3(), y.as_vec3()));
        }
    }
}

/// Delta lobes: the mass back from each lobe's direction (reciprocity), and Snell's law
/// for a refraction. Skipped where none of the `delta_samples` was delta: a lobe of mass
/// ≥ 10⁻³ would have been drawn ~262 times.
fn check_delta_lobes<B: Bsdf + ?Sized>(
    run: &Run<'_, B>,
    wo: Vec3,
    delta_samples: usize,
    rng: &mut Pcg64,
    tally: &mut Tally,
) {
    let bsdf = run.bsdf;
    let m = run.checks.delta_strata.max(1);
    let (lobes, w_max) = if delta_samples > 0 {
        delta_lobes(bsdf, wo, m, rng)
    } else {
        (Vec::new(), 0.0)
    };
    let rec = &mut tally.report;
    for (wi, mass) in lobes {
        if mass.max_element() < 1e-3 {
            continue;
        }
        let (back, w_back) = delta_lobes(bsdf, wi, m, rng);
        let to_wo = back
            .iter()
            .find(|(d, _)| d.dot(wo) > 1.0 - 1e-6)
            .map_or(DVec3::ZERO, |b| b.1);
        let sigma = (w_max.max(w_back) / (2.0 * (m as f64).sqrt())) * 2f64.sqrt();
        let mut bad = ((mass - to_wo).abs().max_element()) > run.z * sigma;
        if wo.z * wi.z < 0.0 {
            let sin = |w: Vec3| (w.x * w.x + w.y * w.y).sqrt() as f64;
            bad |= (run.index(wo) as f64 * sin(wo) - run.index(wi) as f64 * sin(wi)).abs() > 1e-4;
        }
        rec.delta_pairs += 1;
        let rel = (mass - to_wo).abs().max_element() / sigma;
        if bad {
            rec.delta_failures += 1;
        }
        if rel.is_nan() || rel > tally.delta_worst || rec.worst_delta.is_none() {
            tally.delta_worst = rel;
            rec.worst_delta = Some((wo, wi, mass.as_vec3(), to_wo.as_vec3()));
        }
    }
}
