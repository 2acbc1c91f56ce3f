//! No warp returns a sample whose own density is 0 or not finite, at any `u` of the
//! closed square: `testing::positivity` checks the centres of a 64 × 64 grid and every
//! edge at u = 0, 2⁻²⁴, 1 − 2⁻²⁴ and 1 (the other coordinate on the grid and at the
//! corners), and that `sample_with_pdf` gives the same density. (The power-cosine lobe
//! is the one exception: its density is truly 0 at the horizon, where u₀ = 1 goes, and
//! underflows f32 just above it for large exponents; `tests/properties.rs` says so.)
//! The light warps are seen
//! from points millimetres from their plane and far away. (Before the fixes this test
//! goes with, the spherical rectangle and triangle failed it at 86–239 of those 4640 u,
//! the cosine hemisphere at 280, visible normals at 48: rounding put the sample a hair
//! outside the support, or the square's boundary mapped to where the density is 0.)

use pathmath::glam::Vec3;
use pathmath::sampling::*;
use pathmath::testing::{PositivityReport, positivity};

fn assert_positive(name: &str, r: PositivityReport) {
    assert!(r.passed(), "{name}: {r}");
}

#[test]
fn every_warp_has_a_positive_density_at_every_sample_of_the_closed_square() {
    let axes = [
        Vec3::Z,
        Vec3::new(0.3, -0.5, 0.81).normalize(),
        Vec3::new(-0.7, 0.1, -0.7).normalize(),
    ];
    assert_positive("UniformDiskPolar", positivity(&UniformDiskPolar, 64));
    assert_positive(
        "UniformDiskConcentric",
        positivity(&UniformDiskConcentric, 64),
    );
    assert_positive("UniformTriangle", positivity(&UniformTriangle, 64));
    assert_positive("UniformSphere", positivity(&UniformSphere, 64));
    assert_positive("EqualAreaSphere", positivity(&EqualAreaSphere, 64));
    for axis in axes {
        assert_positive(
            &format!("UniformHemisphere about {axis}"),
            positivity(&Oriented::new(UniformHemisphere, axis), 64),
        );
        assert_positive(
            &format!("CosineHemisphere about {axis}"),
            positivity(&Oriented::new(CosineHemisphere, axis), 64),
        );
        for angle in [1.0f32, 0.3, 0.01, 0.001] {
            assert_positive(
                &format!("UniformCone {angle} about {axis}"),
                positivity(&Oriented::new(UniformCone::from_angle(angle), axis), 64),
            );
        }
    }
    for alpha in [0.05f32, 0.3, 1.0] {
        let d = TrowbridgeReitz::new(alpha);
        for cos in [1.0f32, 0.5, 0.05, 1e-3] {
            let wo = Vec3::new((1.0 - cos * cos).sqrt(), 0.0, cos);
            assert_positive(
                &format!("VisibleNormals α {alpha}, cos θo {cos}"),
                positivity(
                    &VisibleNormals {
                        distribution: d,
                        wo,
                    },
                    64,
                ),
            );
            assert_positive(
                &format!("VisibleReflection α {alpha}, cos θo {cos}"),
                positivity(
                    &VisibleReflection {
                        distribution: d,
                        wo,
                    },
                    64,
                ),
            );
        }
    }
    // Lights: a unit square and a triangle in the plane z = 0, from 3 mm above it (over
    // the light, and beside it seeing it edge-on) and from 40 units away.
    for p in [
        Vec3::new(0.1, 0.2, 0.003),
        Vec3::new(0.9, 0.0, 0.003),
        Vec3::new(3.0, -2.0, 40.0),
    ] {
        let r = SphericalRectangle::new(p, Vec3::new(-0.5, -0.5, 0.0), Vec3::X, Vec3::Y)
            .expect("a rectangle");
        assert_positive(&format!("SphericalRectangle from {p}"), positivity(&r, 64));
        let t = SphericalTriangle::from_point(
            p,
            Vec3::new(-0.5, -0.5, 0.0),
            Vec3::new(0.7, -0.2, 0.0),
            Vec3::new(0.0, 0.6, 0.0),
        )
        .expect("a triangle");
        assert_positive(&format!("SphericalTriangle from {p}"), positivity(&t, 64));
    }
    let lum: Vec<f32> = (0..64 * 32).map(|i| 1.0 + (i % 7) as f32).collect();
    assert_positive(
        "EnvironmentMap",
        positivity(&EnvironmentMap::new(&lum, 64, 32).expect("a map"), 64),
    );
    let square: Vec<f32> = (0..32 * 32).map(|i| 1.0 + (i % 5) as f32).collect();
    assert_positive(
        "EqualAreaEnvironmentMap",
        positivity(
            &EqualAreaEnvironmentMap::new(&square, 32).expect("a map"),
            64,
        ),
    );
    assert_positive(
        "Distribution2D",
        positivity(&Distribution2D::new(&square, 32, 32).expect("a table"), 64),
    );
}
