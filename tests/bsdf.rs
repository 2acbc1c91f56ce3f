//! `verify_bsdf` on every BSDF of `pathmath::bsdf`, at the default checks: sampling
//! against pdf (χ²), normalisation, weights, reciprocity, energy, finiteness; the wrong
//! BSDFs it rejects; the constructors' ranges and errors at both ends; the rule for NaN
//! and out-of-range arguments; and the harness's own degenerate cases.

mod common;

use std::time::Instant;

use pathmath::bsdf::{
    ALPHA_MAX, ALPHA_MIN, Bsdf, BsdfError, Conductor, Dielectric, ETA_MAX, ETA_MIN, Lambertian,
    Mirror, RoughConductor, RoughDielectric, Scaled,
};
use pathmath::glam::{Vec2, Vec3};
use pathmath::testing::{BsdfChecks, verify_bsdf};

/// Gold's complex index at roughly 650, 550 and 450 nm (Johnson & Christy 1972).
fn gold() -> (Vec3, Vec3) {
    (Vec3::new(0.166, 0.433, 1.400), Vec3::new(3.15, 2.36, 1.87))
}

/// The BSDFs verified, with names; the Šidák correction spans all of them.
fn cases() -> Vec<(&'static str, Box<dyn Bsdf + Send + Sync>)> {
    let (eta, k) = gold();
    vec![
        (
            "lambertian",
            Box::new(Lambertian::new(Vec3::new(0.9, 0.5, 0.1))),
        ),
        ("lambertian white", Box::new(Lambertian::new(Vec3::ONE))),
        ("mirror", Box::new(Mirror::new(Vec3::new(0.95, 0.9, 0.8)))),
        ("gold, smooth", Box::new(Conductor::new(eta, k))),
        (
            "silver, smooth",
            Box::new(Conductor::new(
                Vec3::new(0.155, 0.117, 0.138),
                Vec3::new(4.83, 3.12, 2.15),
            )),
        ),
        ("glass", Box::new(Dielectric::new(1.5))),
        ("glass schlick", Box::new(Dielectric::schlick(1.5))),
        ("bubble", Box::new(Dielectric::new(1.0 / 1.33))),
        ("gold alpha 0.3", Box::new(RoughConductor::new(0.3, eta, k))),
        (
            "gold alpha 0.05",
            Box::new(RoughConductor::new(0.05, eta, k)),
        ),
        (
            "gold anisotropic",
            Box::new(RoughConductor::anisotropic(0.4, 0.08, eta, k)),
        ),
        ("gold alpha 1", Box::new(RoughConductor::new(1.0, eta, k))),
        (
            "frosted glass 0.3",
            Box::new(RoughDielectric::new(0.3, 1.5)),
        ),
        (
            "frosted glass 0.1",
            Box::new(RoughDielectric::new(0.1, 1.5)),
        ),
        (
            "frosted anisotropic",
            Box::new(RoughDielectric::anisotropic(0.5, 0.1, 1.33)),
        ),
        (
            "frosted bubble",
            Box::new(RoughDielectric::new(0.2, 1.0 / 1.5)),
        ),
        (
            "smallpt's glass, scaled",
            Box::new(Scaled::new(Dielectric::schlick(1.5), Vec3::splat(0.999))),
        ),
        (
            "gold scaled",
            Box::new(Scaled::new(
                RoughConductor::new(0.3, eta, k),
                Vec3::new(0.9, 0.5, 0.2),
            )),
        ),
    ]
}

#[test]
fn every_bsdf_of_the_crate_is_verified() {
    use rayon::prelude::*;
    let all = cases();
    let checks = BsdfChecks::default()
        .tests(all.len())
        .seed(common::stream_seed(280));
    // The BSDFs are verified side by side (each with the same checks and seed as alone).
    let failed: Vec<&str> = all
        .par_iter()
        .filter_map(|(name, b)| {
            let start = Instant::now();
            assert_is_delta_says_what_samples_say(name, b.as_ref());
            let report = verify_bsdf(b.as_ref(), &checks);
            println!("{name}: {:.2} s\n{report}\n", start.elapsed().as_secs_f64());
            (!report.passed()).then_some(*name)
        })
        .collect();
    assert!(failed.is_empty(), "not verified: {failed:?}");
}

/// The detection table (book, chapter 1.5): each wrong BSDF of `testing::wrong::bsdf` is
/// rejected, and among the checks that fail is the one its bug must break. The rows
/// print the whole list of failed checks.
#[test]
fn each_wrong_bsdf_fails_for_its_reason() {
    use pathmath::testing::wrong::bsdf::*;
    let (eta, k) = gold();
    let gold = RoughConductor::new(0.3, eta, k);
    let cases: Vec<(&str, Box<dyn Bsdf + Send + Sync>, &str)> = vec![
        (
            "half-vector Jacobian 1/(4|wo·h|) missing",
            Box::new(NoHalfVectorJacobian(gold)),
            "χ²",
        ),
        (
            "G1 used twice at wo",
            Box::new(G1TwiceAtWo(gold)),
            "reciprocity",
        ),
        (
            "Lambertian with reflectance 1.2",
            Box::new(bright_lambertian()),
            "energy",
        ),
        (
            "a non-reciprocal lobe",
            Box::new(NonReciprocal(Lambertian::new(Vec3::splat(0.8)))),
            "reciprocity",
        ),
        (
            "a weight that forgets the cosine",
            Box::new(WeightWithoutCosine(gold)),
            "weights",
        ),
        (
            "a refraction without η²",
            Box::new(RefractionWithoutEta2(Dielectric::new(1.5))),
            "delta reciprocity",
        ),
        (
            "Schlick with the wrong-side cosine inside glass",
            Box::new(SchlickWrongSide { eta: 1.5 }),
            "delta reciprocity",
        ),
    ];
    let checks = BsdfChecks::default()
        .tests(cases.len())
        .seed(common::stream_seed(281));
    // Side by side, each with the same checks and seed as alone.
    use rayon::prelude::*;
    cases.par_iter().for_each(|(name, b, reason)| {
        assert_is_delta_says_what_samples_say(name, b.as_ref());
        let report = verify_bsdf(b.as_ref(), &checks);
        let failed = report.failures();
        println!("| {name} | {} |", failed.join(", "));
        assert!(
            failed.contains(reason),
            "{name}: expected {reason} to fail, failed: {failed:?}\n{report}"
        );
    });
}

/// `is_delta` says what the samples say: every lobe a delta, or none (no BSDF here mixes
/// them), over 8 × 8 points `u` from one outgoing direction.
fn assert_is_delta_says_what_samples_say(name: &str, b: &dyn Bsdf) {
    for k in 0..64 {
        let u = Vec2::new((k % 8) as f32 + 0.5, (k / 8) as f32 + 0.5) / 8.0;
        if let Some(s) = b.sample(Vec3::new(0.3, 0.1, 0.9).normalize(), u, u.x) {
            assert_eq!(
                s.delta,
                b.is_delta(),
                "{name}: is_delta() is {} but a sample's delta is {}",
                b.is_delta(),
                s.delta
            );
        }
    }
}

/// Outgoing directions for the pointwise checks: the harness's cosines and two more
/// grazing ones (10⁻⁶, 10⁻²⁰), at three azimuths, above and below the surface.
fn pointwise_directions() -> Vec<Vec3> {
    let mut out = Vec::new();
    for c in [1.0f32, 0.7, 0.3, 0.05, 1e-3, 1e-6, 1e-20] {
        for phi in [0.7f32, 2.9, 4.4] {
            let s = (1.0 - c * c).max(0.0).sqrt();
            let w = Vec3::new(s * phi.cos(), s * phi.sin(), c).normalize();
            out.push(w);
            out.push(w * Vec3::new(1.0, 1.0, -1.0));
        }
    }
    out
}

/// Every sample of `b` on a 24 × 24 grid of `u` (with `u_lobe` swept) from every
/// direction of [`pointwise_directions`] is valid: `wi` finite and unit to 10⁻⁴, weight
/// finite and ≥ 0, pdf finite and ≥ 0; for a non-delta sample `eval` and `pdf` at `wi`
/// are finite and the weight is `eval · |cos θi| / pdf` to 10⁻⁴ relative, the pdf
/// `pdf(wo, wi)` to the same (both sides evaluate the same formulas at the same `wi` up to
/// a few dozen f32 roundings of 6·10⁻⁸: 10⁻⁴ leaves a factor 40; an overflow, a NaN or a
/// forgotten factor is off by far more). `eval` and `pdf` at uniform directions are
/// finite and ≥ 0. Returns the number of samples checked, or the first failure.
fn pointwise(b: &dyn Bsdf) -> Result<usize, String> {
    let mut n = 0;
    for wo in pointwise_directions() {
        for k in 0..576 {
            let u = Vec2::new((k % 24) as f32 + 0.5, (k / 24) as f32 + 0.5) / 24.0;
            let u_lobe = (k as f32 * 0.618_034).fract();
            let wu = pathmath::sampling::uniform_sphere(u);
            let (f, p) = (b.eval(wo, wu), b.pdf(wo, wu));
            if !(f.is_finite() && f.min_element() >= 0.0 && p.is_finite() && p >= 0.0) {
                return Err(format!("wo = {wo}, wi = {wu}: f = {f}, pdf = {p}"));
            }
            let Some(s) = b.sample(wo, u, u_lobe) else {
                continue;
            };
            n += 1;
            if !(s.wi.is_finite()
                && (s.wi.length() - 1.0).abs() <= 1e-4
                && s.weight.is_finite()
                && s.weight.min_element() >= 0.0
                && s.pdf.is_finite()
                && s.pdf >= 0.0)
            {
                return Err(format!("wo = {wo}, u = {u}, u_lobe = {u_lobe}: {s:?}"));
            }
            if s.delta {
                continue;
            }
            let (f, p) = (b.eval(wo, s.wi), b.pdf(wo, s.wi));
            let want = f * s.wi.z.abs() / p;
            let rel_w = (want - s.weight).abs().max_element()
                / want
                    .max_element()
                    .max(s.weight.max_element())
                    .max(f32::MIN_POSITIVE);
            let rel_p = (p - s.pdf).abs() / p.max(s.pdf);
            if !(f.is_finite() && p.is_finite() && rel_w <= 1e-4 && rel_p <= 1e-4) {
                return Err(format!(
                    "wo = {wo}, wi = {}: weight {} vs eval·cos/pdf {want} (f = {f}), pdf {} vs {p}",
                    s.wi, s.weight, s.pdf
                ));
            }
        }
    }
    Ok(n)
}

/// The message `build` panics with, if it panics.
fn panic_message<T>(build: impl FnOnce() -> T + std::panic::UnwindSafe) -> Option<String> {
    let payload = std::panic::catch_unwind(build).err()?;
    Some(match payload.downcast::<String>() {
        Ok(s) => *s,
        Err(p) => p
            .downcast::<&str>()
            .map_or_else(|_| String::new(), |s| s.to_string()),
    })
}

/// `try_*` refuses with an error whose message names the parameter and the value, and
/// the panicking constructor panics with that message.
fn refused<T: std::fmt::Debug>(
    what: &str,
    tried: Result<T, BsdfError>,
    built: impl FnOnce() -> T + std::panic::UnwindSafe,
    names: &str,
) -> BsdfError {
    let e = tried.expect_err(what);
    let message = e.to_string();
    assert!(message.contains(names), "{what}: {message}");
    assert_eq!(
        panic_message(built).as_deref(),
        Some(message.as_str()),
        "{what}"
    );
    e
}

/// Log-spaced values from `lo` to `hi`, both ends included exactly.
fn log_range(lo: f32, hi: f32, steps: usize) -> Vec<f32> {
    (0..=steps)
        .map(|i| lo * (hi / lo).powf(i as f32 / steps as f32))
        .map(|v| v.clamp(lo, hi))
        .collect()
}

/// The accepted GGX roughness is [`ALPHA_MIN`, `ALPHA_MAX`] = [10⁻⁴, 10⁴]: across it,
/// log-spaced by √10 and anisotropic at both ends, every sample and value is finite and
/// consistent ([`pointwise`]); outside it (0, below 10⁻⁴ where `D` reaches 1/(π α²) and
/// overflows f32 with the `1/cos` factors, above 10⁴, not finite) construction is refused,
/// and α = 0 is pointed to the smooth BSDF.
#[test]
fn roughness_is_refused_outside_its_range_and_finite_inside() {
    assert_eq!((ALPHA_MIN, ALPHA_MAX), (1e-4, 1e4));
    let (eta, k) = gold();
    let mut alphas: Vec<(f32, f32)> = log_range(ALPHA_MIN, ALPHA_MAX, 16)
        .into_iter()
        .map(|a| (a, a))
        .collect();
    alphas.extend([
        (ALPHA_MIN, ALPHA_MAX),
        (ALPHA_MAX, ALPHA_MIN),
        (ALPHA_MIN, 0.3),
    ]);
    for (ax, ay) in alphas {
        for (name, b) in [
            (
                "RoughConductor",
                Box::new(RoughConductor::anisotropic(ax, ay, eta, k)) as Box<dyn Bsdf>,
            ),
            (
                "RoughDielectric",
                Box::new(RoughDielectric::anisotropic(ax, ay, 1.5)),
            ),
        ] {
            let n =
                pointwise(b.as_ref()).unwrap_or_else(|e| panic!("{name} α = ({ax}, {ay}): {e}"));
            assert!(n > 1000, "{name} α = ({ax}, {ay}): only {n} samples");
        }
    }
    for a in [
        0.0f32,
        -0.0,
        -0.3,
        ALPHA_MIN * (1.0 - f32::EPSILON),
        1e-20,
        f32::MIN_POSITIVE,
        ALPHA_MAX * (1.0 + f32::EPSILON),
        1e20,
        f32::NAN,
        f32::INFINITY,
    ] {
        let names = format!("alpha = {a}");
        let e = refused(
            &format!("RoughConductor α = {a}"),
            RoughConductor::try_new(a, eta, k),
            || RoughConductor::new(a, eta, k),
            &names,
        );
        assert!(matches!(
            e,
            BsdfError::Roughness {
                bsdf: "RoughConductor",
                ..
            }
        ));
        refused(
            &format!("RoughDielectric α = {a}"),
            RoughDielectric::try_new(a, 1.5),
            || RoughDielectric::new(a, 1.5),
            &names,
        );
        refused(
            &format!("RoughConductor α_y = {a}"),
            RoughConductor::try_anisotropic(0.3, a, eta, k),
            || RoughConductor::anisotropic(0.3, a, eta, k),
            &format!("alpha_x = 0.3, alpha_y = {a}"),
        );
        refused(
            &format!("RoughDielectric α_x = {a}"),
            RoughDielectric::try_anisotropic(a, 0.3, 1.5),
            || RoughDielectric::anisotropic(a, 0.3, 1.5),
            &format!("alpha_x = {a}, alpha_y = 0.3"),
        );
    }
    // A smooth surface is the delta lobe: the message says which.
    let smooth = RoughConductor::try_new(0.0, eta, k)
        .unwrap_err()
        .to_string();
    assert!(smooth.contains("bsdf::Conductor"), "{smooth}");
    let smooth = RoughDielectric::try_new(0.0, 1.5).unwrap_err().to_string();
    assert!(smooth.contains("bsdf::Dielectric"), "{smooth}");
}

/// The accepted relative index of a dielectric is [`ETA_MIN`, `ETA_MAX`] = [10⁻², 10²],
/// without 1 for the rough interface: across it, log-spaced by 10^¼, every sample is
/// finite and consistent ([`pointwise`], at the roughness range's ends for the rough
/// interface); outside it (at 10²⁰ the `η²` of Snell's law overflows f32 and at normal
/// incidence `∞ · 0` made the smooth interface's pdf NaN) construction is refused.
#[test]
fn eta_is_refused_outside_its_range_and_finite_inside() {
    assert_eq!((ETA_MIN, ETA_MAX), (1e-2, 1e2));
    for e in log_range(ETA_MIN, ETA_MAX, 16) {
        for (name, b) in [
            ("Dielectric", Box::new(Dielectric::new(e)) as Box<dyn Bsdf>),
            ("Dielectric::schlick", Box::new(Dielectric::schlick(e))),
        ] {
            let n = pointwise(b.as_ref()).unwrap_or_else(|err| panic!("{name} η = {e}: {err}"));
            assert!(n > 1000, "{name} η = {e}: only {n} samples");
        }
        if e != 1.0 {
            for a in [ALPHA_MIN, 0.3, ALPHA_MAX] {
                let n = pointwise(&RoughDielectric::new(a, e))
                    .unwrap_or_else(|err| panic!("RoughDielectric α = {a}, η = {e}: {err}"));
                assert!(
                    n > 1000,
                    "RoughDielectric α = {a}, η = {e}: only {n} samples"
                );
            }
        }
    }
    for e in [
        0.0f32,
        -1.5,
        ETA_MIN * (1.0 - f32::EPSILON),
        ETA_MAX * (1.0 + f32::EPSILON),
        1e-20,
        1e20,
        f32::NAN,
        f32::INFINITY,
    ] {
        let names = format!("got {e}");
        let err = refused(
            &format!("Dielectric η = {e}"),
            Dielectric::try_new(e),
            || Dielectric::new(e),
            &names,
        );
        assert!(matches!(
            err,
            BsdfError::Eta {
                bsdf: "Dielectric",
                ..
            }
        ));
        refused(
            &format!("Dielectric::schlick η = {e}"),
            Dielectric::try_schlick(e),
            || Dielectric::schlick(e),
            &names,
        );
        refused(
            &format!("RoughDielectric η = {e}"),
            RoughDielectric::try_new(0.3, e),
            || RoughDielectric::new(0.3, e),
            &names,
        );
        refused(
            &format!("RoughDielectric::anisotropic η = {e}"),
            RoughDielectric::try_anisotropic(0.3, 0.1, e),
            || RoughDielectric::anisotropic(0.3, 0.1, e),
            &names,
        );
    }
    refused(
        "index-matched rough interface",
        RoughDielectric::try_new(0.3, 1.0),
        || RoughDielectric::new(0.3, 1.0),
        "eta = 1",
    );
    assert!(
        Dielectric::try_new(1.0).is_ok(),
        "smooth and index-matched: straight through"
    );
}

/// The colours and the complex index: a reflectance finite and ≥ 0 per channel, a scale
/// in [0, 1]³, a complex index with `eta > 0` and `k ≥ 0`, finite. Each bad channel is
/// refused with its value named; the edges of the ranges are accepted.
#[test]
fn colours_and_complex_indices_are_checked() {
    let (eta, k) = gold();
    let nan = f32::NAN;
    for bad in [
        Vec3::new(-0.1, 0.5, 0.5),
        Vec3::new(0.5, nan, 0.5),
        Vec3::new(0.5, 0.5, f32::INFINITY),
    ] {
        let names = format!("got {bad}");
        refused(
            "Lambertian",
            Lambertian::try_new(bad),
            || Lambertian::new(bad),
            &names,
        );
        refused("Mirror", Mirror::try_new(bad), || Mirror::new(bad), &names);
    }
    for bad in [
        Vec3::new(-0.1, 0.5, 0.5),
        Vec3::new(0.5, 1.0 + f32::EPSILON, 0.5),
        Vec3::new(0.5, 0.5, nan),
    ] {
        let e = refused(
            "Scaled",
            Scaled::try_new(Lambertian::new(Vec3::ONE), bad),
            || Scaled::new(Lambertian::new(Vec3::ONE), bad),
            &format!("got {bad}"),
        );
        assert!(matches!(e, BsdfError::Scale(v) if v.to_string() == bad.to_string()));
    }
    for (e, kk) in [
        (Vec3::new(0.0, 0.4, 1.4), k),
        (Vec3::new(0.2, -0.4, 1.4), k),
        (eta, Vec3::new(3.0, -1e-3, 1.0)),
        (eta, Vec3::new(3.0, nan, 1.0)),
        (Vec3::splat(f32::INFINITY), k),
    ] {
        let names = format!("got eta = {e}, k = {kk}");
        refused(
            "Conductor",
            Conductor::try_new(e, kk),
            || Conductor::new(e, kk),
            &names,
        );
        refused(
            "RoughConductor",
            RoughConductor::try_new(0.3, e, kk),
            || RoughConductor::new(0.3, e, kk),
            &names,
        );
    }
    assert!(Lambertian::try_new(Vec3::ZERO).is_ok() && Mirror::try_new(Vec3::ONE).is_ok());
    assert!(Scaled::try_new(Mirror::new(Vec3::ONE), Vec3::new(0.0, 1.0, 0.5)).is_ok());
    assert!(Conductor::try_new(Vec3::splat(1e-6), Vec3::ZERO).is_ok());
    let scaled = Scaled::new(Mirror::new(Vec3::ONE), Vec3::new(0.0, 1.0, 0.5));
    assert_eq!(scaled.scale(), Vec3::new(0.0, 1.0, 0.5));
    assert_eq!(scaled.bsdf().reflectance(), Vec3::ONE);
}

/// A smooth and a rough conductor are finite, and the reflectance in [0, 1] per channel,
/// across complex indices from 10⁻²⁰ to 10²⁰ by factors of 10⁴ and 1 (`k` from 0), at
/// every angle ([`pointwise`]). The reflectance is the weight and the BRDF's `F`: at the
/// index-matched `eta = 1, k = 0` it is 0 up to rounding, which must not go below 0.
#[test]
fn conductors_are_finite_and_bounded_across_indices() {
    let mut values = log_range(1e-20, 1e20, 10);
    values.push(1.0);
    for &e in &values {
        for kk in std::iter::once(0.0).chain(values.iter().copied()) {
            let (e3, k3) = (Vec3::splat(e), Vec3::splat(kk));
            for (name, b) in [
                (
                    "Conductor",
                    Box::new(Conductor::new(e3, k3)) as Box<dyn Bsdf>,
                ),
                ("RoughConductor", Box::new(RoughConductor::new(0.3, e3, k3))),
            ] {
                let n = pointwise(b.as_ref())
                    .unwrap_or_else(|err| panic!("{name} eta = {e}, k = {kk}: {err}"));
                assert!(n > 1000, "{name}: only {n} samples");
            }
            for c in [0.0f32, 1e-20, 1e-3, 0.5, 1.0] {
                let r = Conductor::new(e3, k3).fresnel(c);
                assert!(
                    r.is_finite() && r.min_element() >= 0.0 && r.max_element() <= 1.0,
                    "eta = {e}, k = {kk}, cos = {c}: {r}"
                );
            }
        }
    }
}

/// No finite-looking answer from NaN: `sample` returns `None` when `wo`, `u` or `u_lobe`
/// holds a NaN (or `wo` is infinite), and `eval` and `pdf` return 0 when a direction is
/// not finite, for every BSDF of the crate.
#[test]
fn nan_arguments_give_no_sample_and_no_value() {
    let nan = f32::NAN;
    let bad_dirs = [
        Vec3::new(nan, 0.0, 1.0),
        Vec3::new(0.0, nan, 1.0),
        Vec3::new(0.6, 0.0, nan),
        Vec3::splat(nan),
        Vec3::new(0.0, 0.0, f32::INFINITY),
        Vec3::new(f32::NEG_INFINITY, 0.0, 0.5),
    ];
    let wo = Vec3::new(0.6, 0.0, 0.8);
    for (name, b) in cases() {
        for bad in bad_dirs {
            assert_eq!(
                b.sample(bad, Vec2::splat(0.3), 0.5),
                None,
                "{name}: sample from wo = {bad}"
            );
            for (a, c) in [
                (bad, Vec3::Z),
                (Vec3::Z, bad),
                (bad, -Vec3::Z),
                (-Vec3::Z, bad),
            ] {
                assert_eq!(b.eval(a, c), Vec3::ZERO, "{name}: eval({a}, {c})");
                assert_eq!(b.pdf(a, c), 0.0, "{name}: pdf({a}, {c})");
            }
        }
        for u in [Vec2::new(nan, 0.5), Vec2::new(0.5, nan), Vec2::splat(nan)] {
            assert_eq!(b.sample(wo, u, 0.5), None, "{name}: sample with u = {u}");
        }
        assert_eq!(
            b.sample(wo, Vec2::splat(0.3), nan),
            None,
            "{name}: sample with u_lobe = NaN"
        );
    }
}

/// `u` outside [0, 1]² is clamped into it, `u_lobe` into [0, 1] (as `Light::sample`
/// does): the sample is the clamped argument's, and its `wi` is unit. (Unclamped, the
/// cosine warp lifts `u = (1.5, 0.5)` to the non-unit (2, 0, 6·10⁻⁸).)
#[test]
fn out_of_range_samples_are_clamped() {
    let inf = f32::INFINITY;
    for (name, b) in cases() {
        for wo in [
            Vec3::new(0.6, 0.0, 0.8),
            Vec3::new(0.3, -0.2, -0.93).normalize(),
        ] {
            for u in [
                Vec2::new(1.5, 0.5),
                Vec2::new(-0.5, 0.5),
                Vec2::new(0.5, 1.5),
                Vec2::new(0.3, -3.0),
                Vec2::new(inf, 0.2),
                Vec2::new(0.7, -inf),
            ] {
                for l in [0.3f32, -0.5, 1.5, inf, -inf] {
                    let got = b.sample(wo, u, l);
                    let want = b.sample(wo, u.clamp(Vec2::ZERO, Vec2::ONE), l.clamp(0.0, 1.0));
                    assert_eq!(got, want, "{name}: wo = {wo}, u = {u}, u_lobe = {l}");
                    if let Some(s) = got {
                        assert!(
                            (s.wi.length() - 1.0).abs() <= 1e-6,
                            "{name}: wi = {} from u = {u}",
                            s.wi
                        );
                    }
                }
            }
        }
    }
}

/// A verification that checks nothing fails, and says why.
#[test]
fn verifying_no_direction_fails() {
    let report = verify_bsdf(
        &Lambertian::new(Vec3::splat(0.5)),
        &BsdfChecks::default().directions(&[]),
    );
    assert!(!report.passed(), "{report}");
    assert!(
        report.to_string().contains("no outgoing direction"),
        "{report}"
    );
}

/// Cosine sampling scored by a pdf that is 0 everywhere: every sample falls where the
/// density integrates to 0. The χ² report counts each of them as impossible, and its
/// expected counts are 0 (not NaN).
#[test]
fn samples_where_the_pdf_is_zero_are_impossible() {
    struct ZeroPdf;
    impl Bsdf for ZeroPdf {
        fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
            Lambertian::new(Vec3::ONE).eval(wo, wi)
        }
        fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
            0.0
        }
        fn sample(&self, wo: Vec3, u: Vec2, l: f32) -> Option<pathmath::bsdf::BsdfSample> {
            Lambertian::new(Vec3::ONE).sample(wo, u, l)
        }
    }
    let report = verify_bsdf(
        &ZeroPdf,
        &BsdfChecks::default().directions(&[0.5]).samples(1 << 12),
    );
    assert!(!report.passed());
    let c = report.directions[0]
        .chi_square
        .as_ref()
        .expect("continuous samples were drawn");
    assert!(
        c.samples == 1 << 12 && c.impossible == c.samples,
        "{} of {} samples impossible: {c}",
        c.impossible,
        c.samples
    );
    assert!(
        c.expected.iter().all(|e| *e == 0.0),
        "expected counts {:?}",
        &c.expected[..4]
    );
    assert!(c.to_string().contains("4096 impossible"), "{c}");
}
