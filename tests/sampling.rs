//! §1.4 — every warp through all five checks of `pathmath::testing`, over its parameter
//! range; and deliberately wrong warps, each rejected by the check meant to catch it.

mod common;

use std::f32::consts::PI;

use glam::{Vec2, Vec3};
use pathmath::sampling::*;
use pathmath::testing::wrong::CosineWithUniformPdf;
use pathmath::testing::{self, Checks, ChiSquareConfig, DomainPoint};

/// Number of chi-square tests in this file (for the Šidák correction): 3 planar + 3
/// spherical + 6 cones + 5 lobes + 7 phase functions + 5 von Mises–Fisher + 4 Beckmann,
/// plus the 6 wrong warps, which are tested at the same corrected level so that their
/// rejection is as strict as the acceptance of the others.
const CHI2_TESTS: usize = 39;

fn checks() -> Checks {
    common::verify::checks(CHI2_TESTS)
}

fn chi2_config(stream: u64) -> ChiSquareConfig {
    checks().seed(common::stream_seed(stream)).chi_square
}

/// The crate's default Jacobian check (`Checks::default()`), for the wrong warps.
fn jacobian<W: Warp>(warp: &W) -> testing::JacobianReport
where
    W::Point: DomainPoint,
{
    let (n, tolerance) = checks().jacobian;
    testing::jacobian_adaptive(warp, n, tolerance)
}

fn verify<W: Warp>(name: &str, warp: &W, stream: u64)
where
    W::Point: DomainPoint,
{
    common::verify::verify(name, warp, stream, &checks());
}

#[test]
fn planar_warps() {
    verify("uniform_disk_polar", &UniformDiskPolar, 1);
    verify("uniform_disk_concentric", &UniformDiskConcentric, 2);
    verify("uniform_triangle", &UniformTriangle, 3);
}

#[test]
fn spherical_warps() {
    verify("uniform_sphere", &UniformSphere, 4);
    verify("uniform_hemisphere", &UniformHemisphere, 5);
    verify("cosine_hemisphere", &CosineHemisphere, 6);
}

#[test]
fn cones_from_tiny_to_the_whole_sphere() {
    for (k, theta) in [1e-3f32, 0.1, 1.0, PI / 2.0, 2.5, PI]
        .into_iter()
        .enumerate()
    {
        verify(
            &format!("uniform cone θmax = {theta}"),
            &UniformCone::from_angle(theta),
            10 + k as u64,
        );
    }
}

/// Without the positivity check: a power-cosine lobe's density is truly 0 at the horizon,
/// where the square's edge u₀ = 1 goes, and below f32's range just above it for n ≥ 7
/// (the one warp of the crate exempt; `tests/boundary.rs` checks every other).
#[test]
fn power_cosine_lobes() {
    for (k, n) in [1.0f32, 10.0, 100.0, 1e3, 1e4].into_iter().enumerate() {
        common::verify::verify(
            &format!("power cosine n = {n}"),
            &PowerCosine::new(n),
            20 + k as u64,
            &checks().zero_density_allowed(),
        );
    }
}

/// Henyey–Greenstein from strong back scattering to a lobe of width ~0.05 rad (g = 0.95),
/// through every check; and `sample_wi` with `eval` as a warp about a tilted `wo`.
#[test]
fn henyey_greenstein_phase_functions() {
    for (k, g) in [-0.8f32, -0.3, 0.0, 0.3, 0.8, 0.95].into_iter().enumerate() {
        verify(
            &format!("Henyey–Greenstein g = {g}"),
            &HenyeyGreenstein::new(g).unwrap(),
            40 + k as u64,
        );
    }
    struct Incoming(HenyeyGreenstein, Vec3);
    impl Warp for Incoming {
        type Point = Vec3;
        fn sample(&self, u: Vec2) -> Vec3 {
            self.0.sample_wi(self.1, u)
        }
        fn pdf(&self, wi: Vec3) -> f32 {
            self.0.eval(self.1, wi)
        }
        fn invert(&self, _: Vec3) -> Option<Vec2> {
            None
        }
        fn domain(&self) -> Domain {
            Domain::Sphere
        }
    }
    let incoming = Incoming(
        HenyeyGreenstein::new(0.7).unwrap(),
        Vec3::new(0.3, -0.5, 0.81).normalize(),
    );
    common::verify::verify(
        "Henyey–Greenstein sample_wi about a tilted wo",
        &incoming,
        46,
        &checks().not_invertible(),
    );
}

/// von Mises–Fisher from the uniform sphere (κ = 0) to a lobe of σ ≈ 0.03 rad (κ = 1000),
/// and Beckmann's normals from a near-mirror (α = 0.05) to α = 1, through every check.
#[test]
fn von_mises_fisher_and_beckmann_lobes() {
    // Side by side on rayon, each with its own seed, as one by one.
    use rayon::prelude::*;
    let kappas = [0.0f32, 0.5, 5.0, 50.0, 1000.0];
    let alphas = [0.05f32, 0.2, 0.5, 1.0];
    rayon::join(
        || {
            kappas.into_par_iter().enumerate().for_each(|(k, kappa)| {
                verify(
                    &format!("von Mises–Fisher κ = {kappa}"),
                    &VonMisesFisher::new(kappa).unwrap(),
                    50 + k as u64,
                )
            })
        },
        || {
            alphas.into_par_iter().enumerate().for_each(|(k, alpha)| {
                verify(
                    &format!("Beckmann normals α = {alpha}"),
                    &BeckmannNormals::new(alpha).unwrap(),
                    60 + k as u64,
                )
            })
        },
    );
}

/// Moments with closed forms, which a density that is normalised and sampled
/// consistently but is the wrong distribution would miss: von Mises–Fisher's
/// `E[μ] = coth κ − 1/κ`, Beckmann's `E[tan² θ] = α²` (exponential, σ = α²). 10⁶ samples
/// each, within 5 standard errors, which are ≤ 1 % of the moment (asserted; 0.5 % for
/// both): a κ off by 2 % (the moment ≈ 1/κ) or an α off by 1 % (the moment ∝ α²) fails.
#[test]
fn lobe_moments_match_their_closed_forms() {
    let mut rng = common::rng(65);
    let mut u = || {
        Vec2::new(
            rand::RngExt::random(&mut rng),
            rand::RngExt::random(&mut rng),
        )
    };
    for kappa in [5.0f32, 50.0, 1000.0] {
        let vmf = VonMisesFisher::new(kappa).unwrap();
        let k = kappa as f64;
        let exact = 1.0 - (1.0 / k.tanh() - 1.0 / k);
        common::check_moment(
            &format!("vMF κ = {kappa}: E[1 − μ]"),
            exact,
            exact,
            &mut || 1.0 - vmf.sample(u()).z as f64,
        );
    }
    for alpha in [0.05f32, 0.3, 1.0] {
        let b = BeckmannNormals::new(alpha).unwrap();
        common::check_moment(
            &format!("Beckmann α = {alpha}: E[tan² θ]"),
            (alpha as f64).powi(2),
            (alpha as f64).powi(2),
            &mut || {
                let h = b.sample(u()).as_dvec3();
                (h.x * h.x + h.y * h.y) / (h.z * h.z)
            },
        );
    }
}

/// `g` is the mean cosine: `E[μ] = ∫ μ p dω = g`, by 10⁶ samples for each g, within 5
/// standard errors (the σ of μ is ≤ 1, so 5 σ/√n ≤ 0.005: a g off by 0.01 fails; the
/// sign convention reversed fails by 2|g|).
#[test]
fn henyey_greenstein_mean_cosine_is_g() {
    let mut rng = common::rng(47);
    for g in [-0.8f32, -0.3, 0.0, 0.3, 0.8, 0.95] {
        let hg = HenyeyGreenstein::new(g).unwrap();
        let n = 1_000_000;
        let (mut s, mut s2) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let mu = hg
                .sample(Vec2::new(
                    rand::RngExt::random(&mut rng),
                    rand::RngExt::random(&mut rng),
                ))
                .z as f64;
            (s, s2) = (s + mu, s2 + mu * mu);
        }
        let mean = s / n as f64;
        let se = ((s2 / n as f64 - mean * mean).max(0.0) / (n - 1) as f64).sqrt();
        assert!(
            mean.is_finite() && (mean - g as f64).abs() <= 5.0 * se,
            "g = {g}: E[μ] = {mean} ± {se}"
        );
    }
}

#[test]
fn free_functions_match_the_warps() {
    // The contract's free functions are the same maps as the Warp impls.
    let mut rng = common::rng(41);
    use rand::RngExt;
    for _ in 0..10_000 {
        let u = Vec2::new(rng.random(), rng.random());
        let c = rng.random_range(-1.0f32..0.999);
        assert_eq!(uniform_cone(u, c), UniformCone::from_cos(c).sample(u));
        let w = uniform_cone(u, c);
        assert_eq!(
            invert_uniform_cone(w, c),
            UniformCone::from_cos(c).invert(w).unwrap()
        );
        assert_eq!(
            CosineHemisphere.pdf(cosine_hemisphere(u)),
            cosine_hemisphere_pdf(cosine_hemisphere(u).z)
        );
        let b = uniform_triangle(u);
        // b sums to 1 up to one rounding.
        assert!((b.x + b.y + b.z - 1.0).abs() <= f32::EPSILON);
    }
}

// ---- the harness must be shown to fail ------------------------------------------------

/// Uniform sphere samples with a pdf off by a factor of π.
struct PdfOffByPi;
impl Warp for PdfOffByPi {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        uniform_sphere(u)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        PI * UniformSphere.pdf(w)
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        Some(invert_uniform_sphere(w))
    }
    fn domain(&self) -> Domain {
        Domain::Sphere
    }
}

/// A concentric disk whose inverse is off by one stratum of a 64 × 64 grid in u₀.
struct InverseOffByOneStratum;
impl Warp for InverseOffByOneStratum {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        uniform_disk_concentric(u)
    }
    fn pdf(&self, p: Vec2) -> f32 {
        UniformDiskConcentric.pdf(p)
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        let u = invert_uniform_disk_concentric(p);
        Some(Vec2::new((u.x + 1.0 / 64.0).fract(), u.y))
    }
    fn domain(&self) -> Domain {
        Domain::Disk
    }
}

/// A sampler of the disk scored with the (correct) polar disk's pdf and inverse: only
/// its `sample` differs, so each check sees just the mistake put there.
struct PolarDiskPdf(fn(Vec2) -> Vec2);
impl Warp for PolarDiskPdf {
    type Point = Vec2;
    fn sample(&self, u: Vec2) -> Vec2 {
        (self.0)(u)
    }
    fn pdf(&self, p: Vec2) -> f32 {
        UniformDiskPolar.pdf(p)
    }
    fn invert(&self, p: Vec2) -> Option<Vec2> {
        UniformDiskPolar.invert(p)
    }
    fn domain(&self) -> Domain {
        Domain::Disk
    }
}

/// Polar disk with r = u₀^0.55 instead of √u₀: a 5 % error in the exponent.
const SLIGHTLY_WRONG_DISK: PolarDiskPdf = PolarDiskPdf(|u| {
    let r = u.x.powf(0.55);
    let (s, c) = (2.0 * PI * u.y).sin_cos();
    Vec2::new(r * c, r * s)
});

#[test]
fn wrong_pdf_for_the_samples_fails_chi_square() {
    let chi2 = testing::chi_square(&CosineWithUniformPdf, &chi2_config(100));
    println!("cosine samples, uniform pdf: {chi2}");
    assert!(!chi2.passed());
    // It integrates to 1 — normalisation alone cannot see this mistake — but the Jacobian can.
    assert!(testing::normalisation(&CosineWithUniformPdf, 128).passed());
    assert!(!jacobian(&CosineWithUniformPdf).passed());
}

#[test]
fn pdf_off_by_pi_fails_normalisation_and_jacobian() {
    let norm = testing::normalisation(&PdfOffByPi, 128);
    println!("pdf × π: ∫ pdf = {}", norm.integral);
    assert!(!norm.passed());
    assert!((norm.integral - std::f64::consts::PI).abs() < 1e-3);
    let jac = jacobian(&PdfOffByPi);
    assert!(
        !jac.passed() && (jac.max_error - (std::f64::consts::PI - 1.0)).abs() < 0.05,
        "{jac}"
    );
    // The chi-square test integrates the same wrong pdf into expected counts π times too
    // large: it fails too.
    assert!(!testing::chi_square(&PdfOffByPi, &chi2_config(101)).passed());
}

#[test]
fn inverse_off_by_one_stratum_fails_round_trip() {
    let (n, tolerance) = checks().round_trip;
    let rt = testing::round_trip_derived(&InverseOffByOneStratum, n, tolerance);
    println!("inverse off by a stratum: {rt}");
    assert!(!rt.passed());
    // The forward warp itself is fine.
    assert!(testing::chi_square(&InverseOffByOneStratum, &chi2_config(102)).passed());
}

#[test]
fn a_five_percent_error_in_the_warp_fails_chi_square() {
    let chi2 = testing::chi_square(&SLIGHTLY_WRONG_DISK, &chi2_config(103));
    println!("r = u^0.55: {chi2}");
    assert!(!chi2.passed());
    assert!(!jacobian(&SLIGHTLY_WRONG_DISK).passed());
}

/// A correct polar disk, except that the last 10⁻⁴ of u₀ lands outside the disk: ~100 of
/// 10⁶ samples, too few to move the counts of the rim cells (~440 expected each, σ ≈ 21)
/// noticeably, but each one impossible.
const LEAKS_OUTSIDE_THE_DISK: PolarDiskPdf = PolarDiskPdf(|u| {
    let p = uniform_disk_polar(u);
    if u.x > 0.9999 { 1.5 * p } else { p }
});

#[test]
fn samples_outside_the_domain_are_impossible_however_few() {
    let chi2 = testing::chi_square(&LEAKS_OUTSIDE_THE_DISK, &chi2_config(104));
    println!("leaks outside the disk: {chi2}");
    // u₀ > 0.9999 has probability 1e-4: 100 expected of 10⁶, binomial σ ≈ 10.
    assert!(chi2.impossible > 50 && !chi2.passed(), "{chi2}");
}

/// A warp whose pdf is 0 everywhere: every check that evaluates the pdf must fail, none
/// may pass by having nothing to compare.
struct ZeroPdf;
impl Warp for ZeroPdf {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        uniform_sphere(u)
    }
    fn pdf(&self, _: Vec3) -> f32 {
        0.0
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        Some(invert_uniform_sphere(w))
    }
    fn domain(&self) -> Domain {
        Domain::Sphere
    }
}

#[test]
fn a_zero_pdf_fails_every_density_check() {
    assert!(!testing::normalisation(&ZeroPdf, 64).passed());
    assert!(!jacobian(&ZeroPdf).passed());
    let chi2 = testing::chi_square(
        &ZeroPdf,
        &ChiSquareConfig {
            samples: 10_000,
            ..chi2_config(105)
        },
    );
    assert!(!chi2.passed(), "{chi2}");
}
