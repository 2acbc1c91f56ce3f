//! §1.4 — the harness itself: what `testing::verify` can detect, measured with wrong
//! warps of known error sizes (the detection table of chapter 1.4), and no false verdicts
//! on the cases that used to give them (tiny cones about arbitrary axes, 10⁷ samples).

mod common;

use glam::Vec3;
use pathmath::sampling::*;
use pathmath::testing::wrong::Skewed;
use pathmath::testing::{self, Checks, Verification};

/// The χ² tests of this file, for the Šidák correction: 2 warps × 6 skews in the table,
/// and 5 cones × 3 axes + 1 at 10⁷ samples for the verdicts.
const CHI2_TESTS: usize = 12 + 16;

fn checks(stream: u64) -> Checks {
    common::verify::checks(CHI2_TESTS).seed(common::stream_seed(stream))
}

/// A direction warp whose pdf is `self.1` times the true density: an error of known size
/// that only normalisation (and, where large enough, χ²) can see.
struct Scaled<W>(W, f32);

impl<W: Warp<Point = Vec3>> Warp for Scaled<W> {
    type Point = Vec3;
    fn sample(&self, u: glam::Vec2) -> Vec3 {
        self.0.sample(u)
    }
    fn pdf(&self, w: Vec3) -> f32 {
        self.1 * self.0.pdf(w)
    }
    fn invert(&self, w: Vec3) -> Option<glam::Vec2> {
        self.0.invert(w)
    }
    fn domain(&self) -> Domain {
        self.0.domain()
    }
}

/// Which checks reject a warp: normalisation, χ², round trip, Jacobian.
fn rejected_by(v: &Verification) -> [bool; 4] {
    [
        !v.normalisation.passed(),
        !v.chi_square.passed(),
        !v.round_trip.as_ref().is_some_and(|r| r.passed()),
        !v.jacobian.as_ref().is_some_and(|j| j.passed()),
    ]
}

/// The detection table: correct warps driven by a skewed square, `u₀ ↦ u₀^k`, and scored
/// with their own pdf (`testing::wrong::Skewed`) — a density error of `|k − 1|` relative
/// near `u₀ = 1`, more towards 0. Normalisation and the round trip cannot see such an
/// error by construction (the pdf is the correct warp's, and the skew is inverted); the
/// χ² test sees it once it is large enough for 10⁶ samples, and the Jacobian check at
/// any size above its finite differences' resolution. Printed as the table in the book.
///
/// Asserted: every k ≥ 1.05 is caught by χ², and every k ≥ 1.01 by the Jacobian; k = 1
/// (the correct warp) by nothing. (The Jacobian catches 1.005 on the cosine hemisphere
/// and not on the polar disk, whose error there, 3·10⁻³, is within twice its finite
/// differences' error bound.) (χ² at 10⁶ samples does not reliably see 1.01 — it is
/// *not* asserted that it misses it, which would be asserting a lack of power.)
#[test]
fn the_detection_table() {
    let exponents = [1.0f32, 1.005, 1.01, 1.02, 1.05, 1.1];
    println!("| warp | k | normalisation | χ² (10⁶) | round trip | Jacobian |");
    println!("|---|---|---|---|---|---|");
    let mut stream = 0;
    let mut rows = Vec::new();
    for name in ["uniform_disk_polar", "cosine_hemisphere"] {
        for &k in &exponents {
            stream += 1;
            let v = match name {
                "uniform_disk_polar" => testing::verify(
                    &Skewed {
                        warp: UniformDiskPolar,
                        exponent: k,
                    },
                    &checks(stream),
                ),
                _ => testing::verify(
                    &Skewed {
                        warp: CosineHemisphere,
                        exponent: k,
                    },
                    &checks(stream),
                ),
            };
            let r = rejected_by(&v);
            let cell = |caught: bool| if caught { "caught" } else { "passes" };
            println!(
                "| {name} | {k} | {} | {} (p = {:.1e}) | {} | {} ({:.1e}) |",
                cell(r[0]),
                cell(r[1]),
                v.chi_square.p_value,
                cell(r[2]),
                cell(r[3]),
                v.jacobian.as_ref().map_or(f64::NAN, |j| j.max_error)
            );
            rows.push((name, k, r, v));
        }
    }
    for (name, k, r, v) in &rows {
        if *k == 1.0 {
            assert!(v.passed(), "{name}, the correct warp: {v}");
            continue;
        }
        assert!(
            !r[0] && !r[2],
            "{name}, k = {k}: normalisation and the round trip cannot see a skew: {v}"
        );
        if *k >= 1.01 {
            assert!(
                r[3],
                "{name}, k = {k}: the Jacobian check must catch it: {v}"
            );
        }
        if *k >= 1.05 {
            assert!(r[1], "{name}, k = {k}: χ² must catch it: {v}");
        }
    }
}

/// No false verdicts: uniform cones from 0.4 rad down to 0.001 rad (the sun is 0.00465),
/// in their own frame and about arbitrary axes, pass every check with the defaults —
/// where a fixed finite-difference step failed the Jacobian check of every small cap
/// about a tilted axis (its rounding error is ~10⁻³/θ), and rim samples pushed out by the
/// rotation had pdf 0 or χ² = ∞. And the default checks still reject a cone whose pdf is
/// 0.5 % off, at every size: normalisation sees it.
#[test]
fn cones_of_every_size_about_any_axis() {
    let axes = [
        Vec3::Z,
        Vec3::new(0.3, -0.5, 0.81).normalize(),
        Vec3::new(-0.7, 0.1, -0.7).normalize(),
        Vec3::new(0.01, 0.99, 0.1).normalize(),
    ];
    let mut stream = 100;
    for theta in [0.4f32, 0.05, 0.01, 0.00465, 0.001] {
        for (k, &axis) in axes.iter().enumerate() {
            if k == 0 && theta < 0.4 {
                continue; // their own frame: `tests/sampling.rs`
            }
            stream += 1;
            let cone = Oriented::new(UniformCone::from_angle(theta), axis);
            let v = testing::verify(&cone, &checks(stream));
            assert!(v.passed(), "cone θ = {theta} about {axis}: {v}");
            println!(
                "cone θ = {theta} about {axis}: Jacobian resolution {:.1e}",
                v.jacobian.as_ref().map_or(f64::NAN, |j| j.noise)
            );
        }
    }
}

/// A pdf 0.5 % too large, on the smallest cone about a tilted axis: caught.
#[test]
fn a_half_percent_pdf_error_is_caught_on_a_tiny_tilted_cone() {
    let v = testing::verify(
        &Scaled(
            Oriented::new(
                UniformCone::from_angle(0.001),
                Vec3::new(0.3, -0.5, 0.81).normalize(),
            ),
            1.005,
        ),
        &checks(200),
    );
    assert!(!v.normalisation.passed(), "{v}");
}

/// 10⁷ samples: the χ² test resolves the expected counts' quadrature error ~3× better than
/// at 10⁶, and a correct warp must still pass (it once got χ² = ∞ from rim samples binned
/// past the rim).
#[test]
fn ten_million_samples_of_a_cone() {
    let config = checks(300).samples(10_000_000).chi_square;
    let r = testing::chi_square(&UniformCone::from_angle(0.4), &config);
    assert!(r.passed(), "{r}");
}

/// A user's lat-long environment map built on `Distribution2D` (row 0 at the +z pole,
/// `θ = π v`, `φ = 2π u`; per solid angle the table's density over `[0, 1]²` divided by
/// `2π² sin θ`): a density that jumps at every pixel edge and grows like 1/sin θ at the
/// poles, which the sphere's chart (uniform in cos θ) integrates slowly: 0.978, 0.981,
/// 0.988 on the finest grids 128, 256, 512. Its normalisation verdict must not depend on
/// the grid: with the old two-grid rule this map passed at n = 32 and 128 and failed at
/// 64 (the two grids of n = 64 happened to agree better than their error). With three
/// grids it passes at every n, and the integral is seen to converge towards 1. The
/// check's resolution here is that of its quadrature, ~1 %: a chart cut at the pixel
/// edges does better — `Domain::LatLong` integrates this very warp to 3·10⁻⁵ and the
/// crate's `EnvironmentMap` exactly (`tests/environment.rs`).
#[test]
fn an_environment_map_normalises_at_every_resolution() {
    // A sky: a smooth gradient and a sun 20 pixels wide, 37 × 23 pixels (sizes that do not
    // divide the chart's grid, so pixel edges fall inside cells).
    let (w, h) = (37usize, 23usize);
    let sky: Vec<f32> = (0..w * h)
        .map(|k| {
            let (x, y) = ((k % w) as f32 / w as f32, (k / w) as f32 / h as f32);
            0.3 + (1.0 - y) + 20.0 * (-((x - 0.3).powi(2) + (y - 0.3).powi(2)) * 300.0).exp()
        })
        .collect();
    let map = common::SinThetaMap {
        table: Distribution2D::new(&sky, w, h).unwrap(),
        domain: Domain::Sphere,
    };
    let mut errors = Vec::new();
    for n in [32, 64, 128] {
        let r = testing::normalisation(&map, n);
        assert!(
            r.passed(),
            "n = {n}: ∫ pdf = {} (coarser grids {}, {})",
            r.integral,
            r.coarse,
            r.coarser
        );
        errors.push((r.integral - 1.0).abs());
    }
    assert!(
        errors[2] < errors[1] && errors[1] < errors[0],
        "the quadrature must converge: {errors:?}"
    );
}

/// The χ² test's own calibration: run on a correct sampler again and again, it must reject
/// at no more than its level. A pmf whose small cells expect 0.3 samples between them
/// (10⁴ draws of 0.9, 0.09, 0.00997, 2·10⁻⁵, 10⁻⁵) is the hard case for pooling: those
/// cells grouped on their own made a Poisson(0.3) term that χ² misreads (2 samples there,
/// probability 3.7 %, add 9.6 to the statistic), and the test rejected far more often
/// than α. 4000 runs at α = 1 % and 0.1 %: a correct test rejects ~40 and ~4 (binomial σ
/// 6.3 and 2); the bounds are 4σ above (Poisson(4) exceeds 12 with probability 0.1 %).
/// Measured: 43 and 4 at the default seed, 34–51 and 2–9 under seeds 101–108; the old
/// pooling rejected 100 and 23.
#[test]
fn the_chi_square_test_rejects_a_correct_sampler_at_its_level() {
    let pmf = [0.9, 0.09, 0.00997, 2e-5, 1e-5];
    let cdf: Vec<f64> = pmf
        .iter()
        .scan(0.0, |acc, p| {
            *acc += p;
            Some(*acc)
        })
        .collect();
    let runs = 4000;
    let (mut at1, mut at01) = (0, 0);
    for r in 0..runs {
        let config = testing::ChiSquareConfig {
            samples: 10_000,
            seed: common::stream_seed(7000 + r as u64),
            ..Default::default()
        };
        let rep = testing::chi_square_discrete(
            |u| {
                cdf.iter()
                    .position(|&c| (u as f64) < c)
                    .unwrap_or(pmf.len() - 1)
            },
            &pmf,
            &config,
        );
        assert!(rep.p_value.is_finite());
        at1 += (rep.p_value < 0.01) as usize;
        at01 += (rep.p_value < 0.001) as usize;
    }
    println!("rejections at 1 %: {at1}, at 0.1 %: {at01} of {runs}");
    assert!(
        at1 <= 40 + 4 * 7 && at01 <= 4 + 4 * 2,
        "rejections at 1 %: {at1}, at 0.1 %: {at01} of {runs}"
    );
}

/// A warp that overrides `sample_with_pdf` to save work must return what `sample` and
/// `pdf` return: the finiteness check compares them at every point it visits. A 1 %
/// drift of the returned pdf (the kind of error a hand-fused fast path makes) fails it.
#[test]
fn sample_with_pdf_must_agree_with_sample_and_pdf() {
    struct FastPath(f32);
    impl Warp for FastPath {
        type Point = Vec3;
        fn sample(&self, u: glam::Vec2) -> Vec3 {
            CosineHemisphere.sample(u)
        }
        fn sample_with_pdf(&self, u: glam::Vec2) -> (Vec3, f32) {
            let w = CosineHemisphere.sample(u);
            (w, CosineHemisphere.pdf(w) * self.0)
        }
        fn pdf(&self, w: Vec3) -> f32 {
            CosineHemisphere.pdf(w)
        }
        fn invert(&self, w: Vec3) -> Option<glam::Vec2> {
            CosineHemisphere.invert(w)
        }
        fn domain(&self) -> Domain {
            CosineHemisphere.domain()
        }
    }
    assert!(testing::finiteness(&FastPath(1.0), 64).passed());
    let r = testing::finiteness(&FastPath(1.01), 64);
    // Caught at every point: the square's boundary goes to z = 2⁻²⁴ (not the rim's
    // z = 0, where the pdf was 0 and a factor could not change it), so the 1 % drift
    // shows at all 65² grid points and the 25 edge combinations.
    assert_eq!(r.checked, 65 * 65 + 25);
    assert!(
        !r.passed() && r.count == r.checked,
        "{} of {}",
        r.count,
        r.checked
    );
}

/// The false verdict a 20-seed sweep found (`PATHMATH_TEST_SEED=117`, the GGX property):
/// anisotropic visible normals, α = (0.315, 0.027), ωo 88° from the normal. On the
/// default grids (128², 256², 512² per chart) the integral is 0.999908, 0.999934,
/// 0.999912: the grids agree with each other to 2·10⁻⁵ and with 1 only to 9·10⁻⁵, so the
/// three-grid rule failed a correct density. `normalisation` now halves the cells (up to
/// twice) before it reports a failure, and this density passes (on 1024² cells, at
/// 0.999977; 2048² gives 0.999994). The same density 2·10⁻⁴ too large must still fail
/// after refinement: on 2048² cells its integral is 1.000194 where the rule allows
/// 7.5·10⁻⁵ — refinement cannot pass a density whose integral is not 1. (At 10⁻⁴ too
/// large the 512² grid's −9·10⁻⁵ midpoint error hides the error and it passes: for a lobe
/// this thin that is the check's resolution, which the book's detection table states.)
#[test]
fn a_lobe_thinner_than_the_grid_is_refined_not_failed() {
    let warp = VisibleNormals {
        distribution: TrowbridgeReitz::anisotropic(0.31499556, 0.027221786),
        wo: Vec3::new(0.99933684, 0.0, 0.036413323),
    };
    let n = testing::normalisation(&warp, 128);
    println!(
        "α = (0.315, 0.027) at grazing: ∫ pdf = {:.6} on {}² cells (coarser {:.6}, {:.6})",
        n.integral, n.resolution, n.coarse, n.coarser
    );
    assert!(n.passed() && n.resolution > 512, "{n:?}");
    let wrong = testing::normalisation(&Scaled(warp, 1.0002), 128);
    println!(
        "the same, 2·10⁻⁴ too large: ∫ pdf = {:.6} on {}² cells",
        wrong.integral, wrong.resolution
    );
    assert!(!wrong.passed() && wrong.resolution == 2048, "{wrong:?}");
}
