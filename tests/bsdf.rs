//! `verify_bsdf` on every BSDF of `pathmath::bsdf`, at the default checks: sampling
//! against pdf (χ²), normalisation, weights, reciprocity, energy, finiteness.

mod common;

use std::time::Instant;

use pathmath::bsdf::{
    Bsdf, Dielectric, Lambertian, Mirror, RoughConductor, RoughDielectric, Scaled,
};
use pathmath::glam::{Vec2, Vec3};
use pathmath::testing::{BsdfChecks, verify_bsdf};

/// Gold's complex index at roughly 650, 550 and 450 nm (Johnson & Christy 1972).
fn gold() -> (Vec3, Vec3) {
    (Vec3::new(0.166, 0.433, 1.400), Vec3::new(3.15, 2.36, 1.87))
}

/// The BSDFs verified, with names; the Šidák correction spans all of them.
fn cases() -> Vec<(&'static str, Box<dyn Bsdf>)> {
    let (eta, k) = gold();
    vec![
        (
            "lambertian",
            Box::new(Lambertian::new(Vec3::new(0.9, 0.5, 0.1))),
        ),
        ("lambertian white", Box::new(Lambertian::new(Vec3::ONE))),
        ("mirror", Box::new(Mirror::new(Vec3::new(0.95, 0.9, 0.8)))),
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
            Box::new(Scaled {
                bsdf: Dielectric::schlick(1.5),
                scale: Vec3::splat(0.999),
            }),
        ),
        (
            "gold scaled",
            Box::new(Scaled {
                bsdf: RoughConductor::new(0.3, eta, k),
                scale: Vec3::new(0.9, 0.5, 0.2),
            }),
        ),
    ]
}

#[test]
fn every_bsdf_of_the_crate_is_verified() {
    let all = cases();
    let checks = BsdfChecks::default()
        .tests(all.len())
        .seed(common::stream_seed(280));
    let mut failed = Vec::new();
    for (name, b) in &all {
        let start = Instant::now();
        // `is_delta` says what the samples say: every lobe a delta, or none (no BSDF here mixes them).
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
        let report = verify_bsdf(b.as_ref(), &checks);
        println!("{name}: {:.2} s\n{report}\n", start.elapsed().as_secs_f64());
        if !report.passed() {
            failed.push(*name);
        }
    }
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
    let cases: Vec<(&str, Box<dyn Bsdf>, &str)> = vec![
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
    for (name, b, reason) in &cases {
        // `is_delta` says what the samples say: every lobe a delta, or none (no BSDF here mixes them).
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
        let report = verify_bsdf(b.as_ref(), &checks);
        let failed = report.failures();
        println!("| {name} | {} |", failed.join(", "));
        assert!(
            failed.contains(reason),
            "{name}: expected {reason} to fail, failed: {failed:?}\n{report}"
        );
    }
}
