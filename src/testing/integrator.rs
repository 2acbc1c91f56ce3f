//! [`verify_integrator`]: a user's integrator against scenes whose images are known in
//! closed form, ray by ray, region by region, at a family-wise level.
//!
//! (The full account — the scenes, why each exposes which bug, and the detection table —
//! is in the docs below and in the book, chapter 1.5, "Verifying an integrator".)

use std::fmt;

use glam::Vec3;
use statrs::distribution::{ContinuousCDF, Normal};

use crate::camera::{Camera, Ray};
use crate::sequence::{Independent, Sampler, mix64};

mod reference;
mod scenes;

pub use reference::reference_radiance;
pub(crate) use reference::trace;
pub use scenes::{ClosedForm, Material, Scene, analytic_scenes};

/// What [`verify_integrator`] runs, and how hard. The defaults, derived:
///
/// * **α = 1 %** for the whole run, Šidák-corrected over every comparison: each scene's
///   whole image and its `regions × regions` regions (4 × 4), times [`IntegratorChecks::tests`]
///   (other verifications sharing the level). With the ten analytic scenes that is 170
///   comparisons, each at `α_c = 1 − 0.99^(1/170) = 5.9·10⁻⁵`: `|z| ≤ 4.02`.
/// * **Standard errors** from the spread of the residuals `L − L_exact` of every path of
///   a region (a region holds 8 × 8 pixels of 4 to 32 paths each: 256 to 2048 paths), not
///   of a pixel's: a pixel's few paths can all take the same value (a roulette path is
///   worth 0 or `L/q`) and understate its variance, and there the residual's variance
///   is that of the whole region, by as many paths as the normal approximation needs.
/// * **Resolution**: a scene whose whole-image comparison could miss a bias of
///   [`IntegratorChecks::resolution`] = 2 % of its mean (at 99 % power, a bias of
///   `(z_c + 2.33)` standard errors) fails as not resolved: a verification too noisy to
///   see that checks nothing. Raise [`IntegratorChecks::effort`] for a noisier
///   integrator.
/// * **Rounding**: the residual may also be off by 10⁻⁵ of the value compared, for the
///   f32 arithmetic of a path and of the closed form's f32 parts (Lambert's formula, the
///   sphere's irradiance: their f64 results rounded once; a path of a few dozen f32
///   products: ~10⁻⁶). It is below every scene's resolution by a factor of ≥ 100.
/// * **Seeds**: [`IntegratorChecks::seed`] randomises every scene's samplers; the
///   default is fixed, so that a run is deterministic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntegratorChecks {
    /// The randomisation of the samplers.
    pub seed: u64,
    /// The family-wise significance level.
    pub alpha: f64,
    /// How many verifications share `alpha` (Šidák's correction multiplies the run's
    /// comparisons by it).
    pub tests: usize,
    /// Regions per film axis: each scene is compared over the whole image and over
    /// `regions × regions` blocks of it.
    pub regions: u32,
    /// The factor on every scene's paths per pixel.
    pub effort: u32,
    /// The largest bias (a fraction of a scene's mean) its whole-image comparison may fail
    /// to see at 99 % power before the scene fails as not resolved.
    pub resolution: f64,
}

impl Default for IntegratorChecks {
    fn default() -> IntegratorChecks {
        IntegratorChecks {
            seed: 0x5eed_1ab5_0f1e_5555,
            alpha: 0.01,
            tests: 1,
            regions: 4,
            effort: 1,
            resolution: 0.02,
        }
    }
}

impl IntegratorChecks {
    /// Another randomisation of the samplers.
    #[must_use]
    pub fn seed(mut self, seed: u64) -> IntegratorChecks {
        self.seed = seed;
        self
    }

    /// The family-wise significance level.
    #[must_use]
    pub fn alpha(mut self, alpha: f64) -> IntegratorChecks {
        self.alpha = alpha;
        self
    }

    /// How many verifications share the level.
    #[must_use]
    pub fn tests(mut self, tests: usize) -> IntegratorChecks {
        self.tests = tests;
        self
    }

    /// `effort` times the paths of every scene (standard errors fall as `1/√effort`).
    #[must_use]
    pub fn effort(mut self, effort: u32) -> IntegratorChecks {
        self.effort = effort;
        self
    }

    /// The largest bias a resolved scene may fail to see, as a fraction of its mean.
    #[must_use]
    pub fn resolution(mut self, resolution: f64) -> IntegratorChecks {
        self.resolution = resolution;
        self
    }
}

/// One comparison: an estimate's mean over a set of camera rays against the mean of the
/// closed form over the same rays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegionReport {
    /// The region `(column, row)` of the scene's grid; `None` for the whole image.
    pub region: Option<(u32, u32)>,
    /// Paths compared.
    pub samples: u64,
    /// The mean of the closed form over the paths' camera rays (the mean of the channels).
    pub expected: f64,
    /// The mean estimate.
    pub mean: f64,
    /// The standard error of `mean − expected`.
    pub se: f64,
    /// The allowed `|mean − expected|`: `z_c · se` plus the rounding allowance.
    pub tolerance: f64,
}

impl RegionReport {
    /// `mean − expected`.
    #[must_use]
    pub fn bias(&self) -> f64 {
        self.mean - self.expected
    }

    /// The bias as a fraction of what was expected.
    #[must_use]
    pub fn relative_bias(&self) -> f64 {
        self.bias() / self.expected.abs()
    }

    /// The bias in standard errors (0 for no bias, even with no spread).
    #[must_use]
    pub fn z(&self) -> f64 {
        if self.bias() == 0.0 {
            0.0
        } else {
            self.bias() / self.se
        }
    }

    /// Paths were compared, every number is finite, and `|bias| ≤ tolerance`.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.samples > 0
            && self.mean.is_finite()
            && self.expected.is_finite()
            && self.se.is_finite()
            && self.bias().abs() <= self.tolerance
    }
}

/// What [`verify_integrator`] found on one scene.
#[derive(Clone, Debug)]
pub struct SceneReport {
    /// The scene's name.
    pub name: String,
    /// Film size.
    pub film: (u32, u32),
    /// Paths per pixel.
    pub spp: u32,
    /// The whole image.
    pub image: RegionReport,
    /// The regions, row by row.
    pub regions: Vec<RegionReport>,
    /// Paths whose radiance had a NaN or infinite channel (left out of the means).
    pub non_finite: u64,
    /// Paths whose radiance had a negative channel.
    pub negative: u64,
    /// The first such radiance, and the camera ray it came from.
    pub first_invalid: Option<(Vec3, Ray)>,
    /// The smallest bias the whole-image comparison detects at 99 % power,
    /// `(z_c + 2.33) · se`, as a fraction of the scene's mean.
    pub detectable: f64,
    /// The largest `detectable` allowed ([`IntegratorChecks::resolution`]).
    pub resolution: f64,
}

impl SceneReport {
    /// The scene was resolved, every path was finite and ≥ 0, and every comparison passed.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.resolved() && self.non_finite == 0 && self.negative == 0 && !self.biased()
    }

    /// The whole-image comparison can see a bias of [`SceneReport::resolution`].
    #[must_use]
    pub fn resolved(&self) -> bool {
        self.image.samples > 0 && self.detectable <= self.resolution
    }

    /// A comparison failed: the estimate is off its closed form (over the whole image or
    /// in a region) by more than its tolerance. (A biased estimator may also be too noisy
    /// to resolve the scene; its bias is what fails it.)
    #[must_use]
    pub fn biased(&self) -> bool {
        !self.image.passed() || !self.regions.iter().all(RegionReport::passed)
    }

    /// The region that is farthest from its closed form, in standard errors (beyond its
    /// tolerance, for one that fails).
    #[must_use]
    pub fn worst_region(&self) -> Option<&RegionReport> {
        let excess = |r: &RegionReport| {
            let e = (r.bias().abs() - r.tolerance) / r.se;
            if e.is_nan() { f64::INFINITY } else { e }
        };
        self.regions
            .iter()
            .max_by(|a, b| excess(a).total_cmp(&excess(b)))
    }
}

/// The result of [`verify_integrator`]: a report per scene.
#[derive(Clone, Debug)]
#[must_use = "a verification that is not looked at verifies nothing"]
pub struct IntegratorVerification {
    /// One report per scene.
    pub scenes: Vec<SceneReport>,
    /// The family-wise level.
    pub alpha: f64,
    /// The comparisons the level was shared among.
    pub comparisons: usize,
    /// The critical `|z|` of each comparison (Šidák).
    pub z_critical: f64,
}

impl IntegratorVerification {
    /// At least one scene was checked, and every scene passed.
    #[must_use]
    pub fn passed(&self) -> bool {
        !self.scenes.is_empty() && self.scenes.iter().all(SceneReport::passed)
    }

    /// The names of the scenes that failed, in the order they ran (empty when it passed;
    /// `["no scene"]` when nothing was checked).
    #[must_use]
    pub fn failures(&self) -> Vec<&str> {
        if self.scenes.is_empty() {
            return vec!["no scene"];
        }
        self.scenes
            .iter()
            .filter(|s| !s.passed())
            .map(|s| s.name.as_str())
            .collect()
    }

    /// The report of the scene called `name`.
    #[must_use]
    pub fn scene(&self, name: &str) -> Option<&SceneReport> {
        self.scenes.iter().find(|s| s.name == name)
    }
}

impl fmt::Display for RegionReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{:.5} against {:.5}: bias {:+.3} % ± {:.3} % (z = {:+.1})",
            self.mean,
            self.expected,
            100.0 * self.relative_bias(),
            100.0 * self.se / self.expected.abs(),
            self.z()
        )
    }
}

impl fmt::Display for SceneReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mark = if self.passed() { "ok  " } else { "FAIL" };
        write!(
            f,
            "{mark} {} ({}×{}, {} spp): {}",
            self.name, self.film.0, self.film.1, self.spp, self.image
        )?;
        let failing = self.regions.iter().filter(|r| !r.passed()).count();
        if let Some(w) = self.worst_region()
            && let Some((x, y)) = w.region
        {
            if failing > 0 {
                write!(
                    f,
                    "; {failing} of {} regions fail, the worst ({x}, {y}): {w}",
                    self.regions.len()
                )?;
            } else {
                write!(f, "; worst region ({x}, {y}): z = {:+.1}", w.z())?;
            }
        }
        write!(f, "; detects {:.2} %", 100.0 * self.detectable)?;
        if !self.resolved() && !self.biased() {
            write!(
                f,
                " — NOT RESOLVED (must detect {:.1} %: raise the effort)",
                100.0 * self.resolution
            )?;
        }
        if self.non_finite + self.negative > 0 {
            write!(
                f,
                "; {} paths NaN or infinite, {} negative",
                self.non_finite, self.negative
            )?;
            if let Some((l, ray)) = self.first_invalid {
                write!(
                    f,
                    " (the first: {l} along {} from {})",
                    ray.direction, ray.origin
                )?;
            }
        }
        Ok(())
    }
}

impl fmt::Display for IntegratorVerification {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let failed = self.scenes.iter().filter(|s| !s.passed()).count();
        if self.scenes.is_empty() {
            return write!(f, "NOT verified: no scene was checked");
        }
        if failed == 0 {
            write!(f, "verified: {} analytic scenes", self.scenes.len())?;
        } else {
            write!(
                f,
                "NOT verified: {failed} of {} analytic scenes fail",
                self.scenes.len()
            )?;
        }
        write!(
            f,
            " ({} comparisons at α = {} % with Šidák's correction: |z| ≤ {:.2} each)",
            self.comparisons,
            100.0 * self.alpha,
            self.z_critical
        )?;
        for s in &self.scenes {
            write!(f, "\n  {s}")?;
        }
        Ok(())
    }
}

/// The sums of one set of paths.
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    n: u64,
    residual: f64,
    residual2: f64,
    expected: f64,
}

impl Sums {
    fn add(&mut self, o: &Sums) {
        self.n += o.n;
        self.residual += o.residual;
        self.residual2 += o.residual2;
        self.expected += o.expected;
    }
}

/// One row of a film's paths: the sums per region column, and the invalid paths.
#[derive(Clone, Debug, Default)]
struct Row {
    sums: Vec<Sums>,
    non_finite: u64,
    negative: u64,
    first_invalid: Option<(Vec3, Ray)>,
}

/// The critical value of [`RegionReport::passed`] at 99 % power: Φ⁻¹(0.99).
const POWER_Z: f64 = 2.326_347_874_040_841;
/// The allowance, as a fraction of the value compared (see [`IntegratorChecks`]).
const ALLOWANCE: f64 = 5e-4;

/// Verifies an integrator on the [`analytic_scenes`]: renders each at its size and paths
/// per pixel (times [`IntegratorChecks::effort`]), and compares the estimate with the
/// scene's closed form over the whole image and region by region (see
/// [`IntegratorChecks`] for the statistics).
///
/// `estimator(scene, ray, sampler, choices)` returns the radiance arriving along the
/// camera ray `ray` of `scene`. `sampler` is positioned at the pixel's sample, past the
/// four dimensions the camera took (film offset and lens); `choices` is positioned at
/// the same sample, for the discrete choices of a path (which light, which lobe,
/// roulette) if the integrator keeps them apart from the sampler's dimensions. Both are
/// [`Independent`]s: every number is independent of every other, which the standard
/// errors rely on.
///
/// ```
/// use pathmath::testing::{IntegratorChecks, verify_integrator, wrong::integrators::WrongIntegrator};
/// let wrong = WrongIntegrator::RouletteWithoutOneOverQ;
/// let report = verify_integrator(|s, r, x, c| wrong.radiance(s, r, x, c), &IntegratorChecks::default());
/// assert!(report.failures().contains(&"closed furnace"), "{report}");
/// ```
pub fn verify_integrator<E>(estimator: E, checks: &IntegratorChecks) -> IntegratorVerification
where
    E: Fn(&Scene, Ray, &mut dyn Sampler, &mut Independent) -> Vec3 + Sync,
{
    verify_integrator_on(estimator, analytic_scenes(), checks)
}

/// [`verify_integrator`] on `scenes` (yours, or some of [`analytic_scenes`]).
pub fn verify_integrator_on<E>(
    estimator: E,
    scenes: &[Scene],
    checks: &IntegratorChecks,
) -> IntegratorVerification
where
    E: Fn(&Scene, Ray, &mut dyn Sampler, &mut Independent) -> Vec3 + Sync,
{
    let regions = checks.regions.max(1);
    let comparisons = scenes.len() * (regions * regions + 1) as usize * checks.tests.max(1);
    let alpha_c = 1.0 - (1.0 - checks.alpha).powf(1.0 / comparisons.max(1) as f64);
    let z_critical = Normal::standard().inverse_cdf(1.0 - alpha_c / 2.0);
    let reports = scenes
        .iter()
        .enumerate()
        .map(|(k, scene)| render_and_compare(&estimator, scene, k as u64, checks, z_critical))
        .collect();
    IntegratorVerification {
        scenes: reports,
        alpha: checks.alpha,
        comparisons,
        z_critical,
    }
}

/// One scene: its paths, summed per region, and the comparisons.
fn render_and_compare<E>(
    estimator: &E,
    scene: &Scene,
    index: u64,
    checks: &IntegratorChecks,
    z_critical: f64,
) -> SceneReport
where
    E: Fn(&Scene, Ray, &mut dyn Sampler, &mut Independent) -> Vec3 + Sync,
{
    let (w, h) = (scene.width, scene.height);
    let regions = checks.regions.max(1);
    let spp = scene.spp.saturating_mul(checks.effort);
    let seed = mix64(checks.seed, index, 0x696e_7465_6772_6174);
    let row = |y: u32| {
        let mut sampler = Independent::new(seed);
        let mut choices = Independent::new(seed ^ 0x6368_6f69_6365_7321);
        let mut out = Row {
            sums: vec![Sums::default(); regions as usize],
            ..Row::default()
        };
        for x in 0..w {
            let stream = y * w + x;
            let sums = &mut out.sums[(x * regions / w.max(1)) as usize];
            for i in 0..spp {
                sampler.start(stream, i);
                choices.start(stream, i);
                let (offset, lens) = (sampler.next_2d(), sampler.next_2d());
                let ray = scene.camera.ray(Camera::film((x, y), offset, w, h), lens);
                let l = estimator(scene, ray, &mut sampler, &mut choices);
                let bad = if !l.is_finite() {
                    out.non_finite += 1;
                    true
                } else if l.min_element() < 0.0 {
                    out.negative += 1;
                    true
                } else {
                    false
                };
                if bad && out.first_invalid.is_none() {
                    out.first_invalid = Some((l, ray));
                }
                if !l.is_finite() {
                    continue;
                }
                let expected = scene.expected(&ray).element_sum() / 3.0;
                let r = l.as_dvec3().element_sum() / 3.0 - expected;
                sums.n += 1;
                sums.residual += r;
                sums.residual2 += r * r;
                sums.expected += expected;
            }
        }
        out
    };
    #[cfg(feature = "parallel")]
    let rows: Vec<Row> = {
        use rayon::prelude::*;
        (0..h).into_par_iter().map(row).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let rows: Vec<Row> = (0..h).map(row).collect();

    // Region sums in row order, so that the result does not depend on the threads.
    let mut grid = vec![Sums::default(); (regions * regions) as usize];
    let (mut non_finite, mut negative, mut first_invalid) = (0, 0, None);
    for (y, r) in rows.iter().enumerate() {
        let ry = (y as u32 * regions / h.max(1)) as usize;
        for (rx, s) in r.sums.iter().enumerate() {
            grid[ry * regions as usize + rx].add(s);
        }
        non_finite += r.non_finite;
        negative += r.negative;
        first_invalid = first_invalid.or(r.first_invalid);
    }
    let mut all = Sums::default();
    grid.iter().for_each(|s| all.add(s));
    let scale = (all.expected / all.n.max(1) as f64).abs();
    let compare = |s: &Sums, region| {
        let n = s.n as f64;
        let bias = s.residual / n;
        let var = ((s.residual2 - n * bias * bias) / (n - 1.0)).max(0.0);
        let se = (var / n).sqrt();
        let expected = s.expected / n;
        RegionReport {
            region,
            samples: s.n,
            expected,
            mean: expected + bias,
            se,
            tolerance: z_critical * se + ALLOWANCE * expected.abs().max(scale),
        }
    };
    let image = compare(&all, None);
    let regions_out = (0..regions * regions)
        .map(|k| compare(&grid[k as usize], Some((k % regions, k / regions))))
        .collect();
    SceneReport {
        name: scene.name.clone(),
        film: (w, h),
        spp,
        image,
        regions: regions_out,
        non_finite,
        negative,
        first_invalid,
        detectable: (z_critical + POWER_Z) * image.se / image.expected.abs() + ALLOWANCE,
        resolution: checks.resolution,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An estimator that returns the closed form exactly passes (its residuals are 0:
    /// the rounding allowance must not be needed) and one that returns it 1 % high fails
    /// every scene; one that returns NaN fails every scene for its NaNs; no scene at all
    /// is no verification.
    #[test]
    fn exact_passes_biased_and_nan_fail_and_nothing_checks_nothing() {
        let checks = IntegratorChecks::default();
        let scenes = &analytic_scenes()[..2];
        let exact =
            |s: &Scene, r: Ray, _: &mut dyn Sampler, _: &mut Independent| s.expected(&r).as_vec3();
        let report = verify_integrator_on(exact, scenes, &checks);
        assert!(report.passed(), "{report}");
        let high = |s: &Scene, r: Ray, _: &mut dyn Sampler, _: &mut Independent| {
            (s.expected(&r) * 1.01).as_vec3()
        };
        let report = verify_integrator_on(high, scenes, &checks);
        assert_eq!(report.failures().len(), 2, "{report}");
        let nan = |_: &Scene, _: Ray, _: &mut dyn Sampler, _: &mut Independent| Vec3::NAN;
        let report = verify_integrator_on(nan, scenes, &checks);
        assert!(
            report
                .scenes
                .iter()
                .all(|s| s.non_finite > 0 && !s.passed())
        );
        let none = verify_integrator_on(exact, &[], &checks);
        assert!(!none.passed() && none.failures() == ["no scene"], "{none}");
    }
}
