//! [`verify_integrator`]: a renderer's integrator checked in one call against twelve scenes
//! whose images are known in closed form (the scenes: `integrator/scenes.rs`; the
//! harness's own path tracer and the switches of the wrong ones: `integrator/reference.rs`).
//! The public docs are on [`verify_integrator`]; the book's chapter 1.5, "Verifying an
//! integrator", derives every closed form and says why each scene exposes which mistake.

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
///   (other verifications sharing the level). With the twelve analytic scenes that is 204
///   comparisons, each at `α_c = 1 − 0.99^(1/204) = 4.9·10⁻⁵`: `|z| ≤ 4.06`.
/// * **Standard errors** from the spread of the residuals `L − L_exact` of every path of
///   a region (8 × 8 pixels of 4 to 512 paths each: 256 to 32 768 paths), not of a
///   pixel's: a pixel's few paths can all take the same value (a roulette path is worth
///   0 or `L/q`) and understate its variance, and the region's residuals have the
///   region's variance, from as many paths as the normal approximation needs.
/// * **Resolution**: a scene whose whole-image comparison could miss a bias of
///   [`IntegratorChecks::resolution`] = 2 % of its mean (at 99 % power, a bias of
///   `(z_c + 2.33)` standard errors plus the allowance) fails as not resolved: a
///   verification too noisy to see that checks nothing. (An estimator without light
///   sampling is that noisy on the direct scenes; raise [`IntegratorChecks::effort`].)
/// * **Allowance**: a comparison also allows 0.05 % of the value compared (the region's
///   mean closed form, or the scene's if larger), a tenth of the smallest bias worth
///   catching (0.5 % of a mean). It covers the f32 arithmetic of a path and of the
///   closed forms' f32 parts (~10⁻⁶), and regions whose paths are nearly all exact: the
///   sky seen from inside the glass is 2.25 along all but a few paths in 10⁴ (those that
///   reflect inside twice and meet roulette), so the region's standard error is ~10⁻⁵ of
///   its value and its mean, made by a handful of rare paths, is far from normal; there a
///   deviation of 10⁻⁴ is many "standard errors" and no bias at all.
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

    /// At least two paths were compared (one has no spread), every number is finite, and
    /// `|bias| ≤ tolerance`.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.samples > 1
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
        self.image.samples > 1 && self.detectable <= self.resolution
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
            write!(f, "verified: {} scenes", self.scenes.len())?;
        } else {
            write!(
                f,
                "NOT verified: {failed} of {} scenes fail",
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

/// Verifies an integrator — yours — in one call: renders the ten [`analytic_scenes`],
/// whose images are known in closed form, with it, and compares every path with the
/// closed form along its camera ray, over each whole image and region by region, at a
/// family-wise level ([`IntegratorChecks`] derives the defaults).
/// [`wrong::integrators`](crate::testing::wrong::integrators) holds deliberately wrong
/// integrators that show what it catches; the book's chapter 1.5, "Verifying an
/// integrator", derives every closed form and says why each scene exposes which mistake.
///
/// An integrator is a function of the scene, the camera ray and two samplers that
/// returns the radiance along the ray:
///
/// ```no_run
/// use pathmath::camera::Ray;
/// use pathmath::glam::Vec3;
/// use pathmath::sequence::{Independent, Sampler};
/// use pathmath::testing::{IntegratorChecks, Scene, verify_integrator};
///
/// fn my_radiance(scene: &Scene, ray: Ray, sampler: &mut dyn Sampler, choices: &mut Independent) -> Vec3 {
///     // scene.shapes (with each shape's BSDF), scene.lights, sampler.next_2d(), …
/// # let _ = (scene, ray, sampler, choices); Vec3::ZERO
/// }
/// let report = verify_integrator(my_radiance, &IntegratorChecks::default());
/// assert!(report.passed(), "{report}"); // names each failing scene and its bias
/// ```
///
/// # The scenes
///
/// Built from the library's own types ([`Scene`]: [`Shapes`](crate::shape::Shapes) whose
/// payload is the [`Material`], [`Lights`](crate::light::Lights), a pinhole
/// [`Camera`]), each 32 × 32 pixels, with the radiance along every camera ray in closed
/// form ([`Scene::expected`]), computed in f64 from the scene's numbers — never by the
/// geometry code or an estimator:
///
/// | scene | what it is | the closed form along a camera ray |
/// |---|---|---|
/// | grey furnace: Lambertian | a sphere of albedo ½ under a constant sky of radiance 1 | ½ on the sphere (it is convex: every reflected ray escapes to the sky), 1 beside it |
/// | grey furnace: mirror | the same, a mirror of reflectance ½ | ½ |
/// | grey furnace: glass | smooth glass (η = 1.5) scaled by s = ½ | `s R + s² T² / (1 − s R)`, R the Fresnel reflectance at the ray's incidence (inside, every chord meets the surface at the angle of refraction) |
/// | grey furnace: rough gold | GGX, α = 0.3 | the directional albedo at the incidence, by quadrature of `eval · cos` |
/// | white furnace: glass and a mirror | a white floor, Lambertian sphere, mirror and glass under a sky of 1 | 1 (nothing absorbs) |
/// | white furnace seen from inside glass | the eye at the centre of a glass sphere, white objects outside | η² = 2.25 (radiance over η² is what is conserved) |
/// | closed furnace | the eye inside a sphere of albedo 0.8 that emits 1 | `1/(1 − ρ)` = 5 |
/// | direct: a quad light behind a screen | a floor (ρ = ½) under a quad light, a black screen hiding 18–82 % of its area from the floor the camera sees | `ρ E/π`, E by Lambert's formula of the light less the screen's shadow |
/// | direct: a quad light and a sphere light | a floor under both, each chosen with probability ½ | `ρ (E_quad + E_sphere)/π` |
/// | direct: a sky with a sun | a floor under a sky of ½ with a cap of 200 (0.030 sr) | `ρ (π L_sky + π L_sun sin² θs cos θsun)/π` |
///
/// # What the estimator gets
///
/// `estimator(scene, ray, sampler, choices)`: the [`Scene`], a camera ray through the
/// pixel (the film offset uniform in the pixel), and two [`Independent`] samplers
/// positioned at that pixel's sample — `sampler` past the four dimensions the camera
/// took (film offset and lens), `choices` for discrete decisions if the integrator keeps
/// them apart. Every number is independent of every other, which the standard errors
/// rely on. The estimator must be `Sync` (with the `parallel` feature the rows of a film
/// run on every core; the result does not depend on the threads).
///
/// # How it decides
///
/// For every path the harness keeps the residual `L − L_exact` (the mean of the three
/// channels) of the ray it traced — no quadrature over pixels, no reference image — and
/// compares the mean residual with 0 over each scene's whole image and over each of its
/// 4 × 4 regions, with standard errors from the spread of the residuals of all the paths
/// in it: 204 comparisons, each at the Šidák-corrected level of α = 1 % for the run
/// (`|z| ≤ 4.06`), plus an allowance of 0.05 % of the value ([`IntegratorChecks`]
/// derives each choice). A scene also fails if any path is NaN, infinite or negative, or
/// if its whole-image comparison could not see a bias of 2 % (at 99 % power): a
/// verification too noisy to see anything checks nothing. With the reference
/// integrator's variance the smallest whole-image biases the scenes detect at 99 % power
/// are 0.5–1.0 % of their means (0.05 %, the allowance, where every path is exact), and
/// 3–7 % of a region's:
///
/// | scene | paths | standard error | detects |
/// |---|---|---|---|
/// | grey furnace: Lambertian | 32 768 | 0.076 % | 0.53 % |
/// | grey furnace: mirror | 4 096 | 0 (every path is exact) | 0.05 % |
/// | grey furnace: glass | 32 768 | 0.090 % | 0.62 % |
/// | grey furnace: rough gold | 98 304 | 0.087 % | 0.61 % |
/// | white furnace: glass and a mirror | 49 152 | 0.092 % | 0.64 % |
/// | white furnace seen from inside glass | 65 536 | 0.091 % | 0.63 % |
/// | closed furnace | 524 288 | 0.109 % | 0.75 % |
/// | direct: a quad light behind a screen | 524 288 | 0.156 % | 1.04 % |
/// | direct: a quad light and a sphere light | 524 288 | 0.117 % | 0.80 % |
/// | lamp that reflects: a quad | 16 384 | 0 (every path is exact) | 0.05 % |
/// | lamp that reflects: a sphere | 16 384 | 0 (every path is exact) | 0.05 % |
/// | direct: a sky with a sun | 524 288 | 0.105 % | 0.72 % |
///
/// (A noisier integrator's are larger: the report prints its own.) That is 2.4 million
/// paths, and a run takes as long as the integrator takes to trace them (plus a
/// fraction of a second for the closed forms, and once for building the scenes): at
/// about a microsecond per path, as the reference ([`reference_radiance`]) takes, a few
/// seconds on one core. With the `parallel` feature the rows of each scene are traced
/// on rayon's global pool (all cores; `RAYON_NUM_THREADS=1` for one), each pixel from
/// its own sampler stream, so the report does not depend on the thread count.
///
/// # The detection table
///
/// Each of [`WrongIntegrator`](crate::testing::wrong::integrators::WrongIntegrator) is
/// the reference with one mistake; each fails with the defaults (`tests/integrator.rs`),
/// in the scene built to catch it:
///
/// | mistake | caught by | bias there (z) |
/// |---|---|---|
/// | the MIS weight without the light's selection probability | direct: a quad light and a sphere light | −9.9 % (−91) |
/// | emission counted by next-event estimation and again by the BSDF-sampled hit | direct: a quad light and a sphere light (and 7 others) | +100 % (+284) |
/// | roulette without 1/q | closed furnace (and the glass furnaces) | −42 % (−3023) |
/// | a refraction without η² (importance weights on the eye path) | white furnace seen from inside glass | −55 % (−1365) |
/// | a shadow ray that ignores occluders | direct: a quad light behind a screen (and the white furnaces, the lamps that reflect) | +98 % (+931) |
/// | a shadow ray blocked by the light it aims at | direct: a quad light behind a screen (and the other area lights) | −98 % (−1173) |
/// | a shadow ray that leaves the light out though the shading point is on it | lamp that reflects: a quad (and the sphere) | +20 % (+134) |
/// | the cosine forgotten in next-event estimation | direct: a sky with a sun (and 7 others) | +24 % (+195) |
/// | a path that stops at the first delta bounce | grey furnace: mirror (and the other delta scenes) | −42 % (−77; −100 % where the sphere fills a region) |
///
/// # A wrong integrator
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
