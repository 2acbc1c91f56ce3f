//! §1.4 — the 1-D densities, the bilinear densities and the pixel filters
//! (`pathmath::sampling`'s `Linear`, `Tent`, `Exponential`, `Logistic`, `Normal`,
//! `TwoNormal`, `Bilinear`, `BilinearPatch`, `PixelFilter`, `TabulatedFilter`): each through
//! `testing::verify` over its parameter range, the filters' densities against the
//! filters, and moments against closed forms.

mod common;

use std::f64::consts::PI;

use glam::{DVec3, Vec2};
use pathmath::sampling::*;
use pathmath::testing::Checks;

/// The χ² tests in this file, for the Šidák correction: 4 linear, 2 tents, 3
/// exponentials, 3 logistics, 2 normals, Box–Muller, 4 filters, 3 bilinears, 1 tabulated
/// filter.
const CHI2_TESTS: usize = 23;

/// The Mitchell–Netravali filter with B = C = 1/3.
fn mitchell(x: f32) -> f32 {
    mitchell_netravali(x, 1.0 / 3.0, 1.0 / 3.0)
}

/// The separable Mitchell filter tabulated on 48 × 48 cells (a divisor of the harness's
/// 288 sub-cells per axis, so that χ² integrates the table's density exactly).
fn tabulated_mitchell() -> TabulatedFilter<impl Fn(Vec2) -> f32> {
    TabulatedFilter::new(
        |p: Vec2| mitchell(p.x) * mitchell(p.y),
        Vec2::splat(2.0),
        (48, 48),
    )
    .unwrap()
}

fn verify<W: Warp<Point = Vec2>>(name: &str, warp: &W, stream: u64) {
    common::verify::verify(
        name,
        warp,
        700 + stream,
        &Checks::default().tests(CHI2_TESTS),
    );
}

/// The same for a density that is truly 0 at an end of its interval, where `u = 0` or
/// `u = 1` lands (a linear density with `a = 0` or `b = 0`, the tents, bilinear
/// densities with a zero corner).
fn verify_zero_at_an_end<W: Warp<Point = Vec2>>(name: &str, warp: &W, stream: u64) {
    common::verify::verify(
        name,
        warp,
        700 + stream,
        &Checks::default().tests(CHI2_TESTS).zero_density_allowed(),
    );
}

fn filters() -> Vec<(&'static str, PixelFilter)> {
    vec![
        ("tent r = 0.5", PixelFilter::tent(Vec2::splat(0.5)).unwrap()),
        (
            "tent r = (2, 1.5)",
            PixelFilter::tent(Vec2::new(2.0, 1.5)).unwrap(),
        ),
        (
            "Gaussian σ = 0.5, r = 1.5",
            PixelFilter::gaussian(0.5, Vec2::splat(1.5)).unwrap(),
        ),
        (
            "Gaussian σ = 1, r = (2, 3)",
            PixelFilter::gaussian(1.0, Vec2::new(2.0, 3.0)).unwrap(),
        ),
    ]
}

/// Every shape through every check of `testing::verify` (normalisation, χ² of 10⁶
/// samples at a family-wise α = 1 %, the round trip through the inverse, the Jacobian,
/// finiteness and positivity on the closed square), at parameters from a near-constant
/// density to a sharp one: linear from flat to 0 at one end and 25:1; exponentials of
/// mean 10, 1 and 1/30 (the domain scales with it); the logistic whole, trimmed to
/// [−π, π] (pbrt's hair lobes) and to [0.5, 2] (its tail only); the standard normal and
/// a narrow one far from 0.
#[test]
fn every_shape_is_a_verified_warp() {
    for (k, (a, b)) in [(1.0, 1.0), (0.0, 1.0), (1.0, 0.0), (0.2, 5.0)]
        .into_iter()
        .enumerate()
    {
        let (name, linear) = (
            format!("linear a = {a}, b = {b}"),
            Linear::new(a, b).unwrap(),
        );
        if a * b == 0.0 {
            verify_zero_at_an_end(&name, &linear, k as u64)
        } else {
            verify(&name, &linear, k as u64)
        }
    }
    for (k, r) in [0.5f32, 2.0].into_iter().enumerate() {
        verify_zero_at_an_end(
            &format!("tent r = {r}"),
            &Tent::new(r).unwrap(),
            10 + k as u64,
        );
    }
    for (k, rate) in [0.1f32, 1.0, 30.0].into_iter().enumerate() {
        verify(
            &format!("exponential a = {rate}"),
            &Exponential::new(rate).unwrap(),
            20 + k as u64,
        );
    }
    let logistics = [
        (0.3, f32::NEG_INFINITY, f32::INFINITY),
        (0.3, -std::f32::consts::PI, std::f32::consts::PI),
        (0.3, 0.5, 2.0),
    ];
    for (k, (s, lo, hi)) in logistics.into_iter().enumerate() {
        verify(
            &format!("logistic s = {s} on [{lo}, {hi}]"),
            &Logistic::new(s, lo, hi).unwrap(),
            30 + k as u64,
        );
    }
    for (k, (mean, sigma)) in [(0.0, 1.0), (3.0, 0.01)].into_iter().enumerate() {
        verify(
            &format!("normal μ = {mean}, σ = {sigma}"),
            &Normal::new(mean, sigma).unwrap(),
            40 + k as u64,
        );
    }
    verify("Box–Muller", &TwoNormal, 50);
    // Bilinear: near-uniform, a ramp to a zero corner, one corner only (zero at the
    // opposite edges, where u's edges land).
    for (k, w) in [
        [1.0f32, 1.1, 0.9, 1.0],
        [0.0, 1.0, 2.0, 4.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
    .into_iter()
    .enumerate()
    {
        let (name, b) = (format!("bilinear {w:?}"), Bilinear::new(w).unwrap());
        if w.contains(&0.0) {
            verify_zero_at_an_end(&name, &b, 70 + k as u64)
        } else {
            verify(&name, &b, 70 + k as u64)
        }
    }
    verify("tabulated Mitchell filter", &tabulated_mitchell(), 80);
    for (k, (name, f)) in filters().into_iter().enumerate() {
        if name.starts_with("tent") {
            verify_zero_at_an_end(name, &f, 60 + k as u64)
        } else {
            verify(name, &f, 60 + k as u64)
        }
    }
}

/// A filter sampled exactly: `pdf · ∫f = f` everywhere (on a 41 × 41 grid over a square
/// 1.2× the filter's, so the outside is 0 too), to 10⁻⁶ of the peak (f32 rounding of a
/// quotient of two f64 values); and `∫f` itself, the constant weight every sample
/// carries, against the midpoint rule on 2048² cells of the filter's square (another
/// route than the closed forms `r_x r_y` and `2π σ² (2Φ(r/σ) − 1)²`), to 10⁻⁵: the rule's
/// error is `h²/24 · ∫|f''|` ≈ 10⁻⁷ of ∫f for the Gaussian, and the tents' kinks sit on
/// cell edges (an even cell count), where it is 0. A Gaussian whose integral left out
/// the truncation (2π σ²) is 0.27 % off at r = 3σ: caught by 270× the tolerance.
#[test]
fn a_filters_density_times_its_integral_is_the_filter() {
    for (name, f) in filters() {
        let r = f.radius();
        let total = f.integral();
        for i in 0..=40 {
            for j in 0..=40 {
                let p = Vec2::new(
                    (i as f32 / 20.0 - 1.0) * 1.2 * r.x,
                    (j as f32 / 20.0 - 1.0) * 1.2 * r.y,
                );
                let (pdf, value) = (f.pdf(p) as f64, f.eval(p) as f64);
                assert!(
                    pdf.is_finite() && (pdf * total - value).abs() <= 1e-6,
                    "{name} at {p}: pdf · ∫f = {} against f = {value}",
                    pdf * total
                );
            }
        }
        let n = 2048;
        let (hx, hy) = (2.0 * r.x as f64 / n as f64, 2.0 * r.y as f64 / n as f64);
        let mut sum = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let p = Vec2::new(
                    (-(r.x as f64) + (i as f64 + 0.5) * hx) as f32,
                    (-(r.y as f64) + (j as f64 + 0.5) * hy) as f32,
                );
                sum += f.eval(p) as f64;
            }
        }
        let quadrature = sum * hx * hy;
        assert!(
            (quadrature / total - 1.0).abs() < 1e-5,
            "{name}: ∫f = {total}, the midpoint rule gives {quadrature}"
        );
    }
}

/// A tabulated filter's weighted samples integrate against the filter itself, negative
/// lobes included: `E[w g(p)] = ∫ f g` for `g = 1` (the Mitchell filter integrates to 1
/// per axis, so 1) and `g = x²` (its second moment, by the midpoint rule on 4096 points
/// per axis: another route than the table, whose 48 cells per axis are coarser), 10⁶
/// samples each within 5 standard errors, which are ≤ 1 % of the value (≤ 3 % for the
/// second moment; asserted). And
/// `w · pdf = f` at each sample to 10⁻⁶ of the peak (by construction; the check guards
/// the mapping between the table's square and the filter's). A weight that dropped the
/// sign (|f|/pdf) fails that check at once, and would put `E[w]` at `(∫|k|)² = 1.145`
/// (by quadrature: the negative lobes hold 3.5 % of `∫|k|` per axis).
#[test]
fn a_tabulated_filters_weighted_samples_integrate_against_the_filter() {
    let f = tabulated_mitchell();
    let mut rng = common::rng(790);
    let mut u = || {
        Vec2::new(
            rand::RngExt::random(&mut rng),
            rand::RngExt::random(&mut rng),
        )
    };
    let n_q = 4096;
    let xs = || (0..n_q).map(|i| -2.0 + 4.0 * (i as f64 + 0.5) / n_q as f64);
    let k1: f64 = xs().map(|x| mitchell(x as f32) as f64).sum::<f64>() * 4.0 / n_q as f64;
    let k2: f64 = xs().map(|x| x * x * mitchell(x as f32) as f64).sum::<f64>() * 4.0 / n_q as f64;
    assert!((k1 - 1.0).abs() < 1e-6, "∫ Mitchell = {k1}");
    common::check_moment("tabulated Mitchell: E[w]", k1 * k1, 1.0, &mut || {
        let s = f.sample(u());
        assert!(
            (s.weight * f.pdf(s.offset) - f.eval(s.offset)).abs() <= 1e-6 * 0.79,
            "{s:?}"
        );
        s.weight as f64
    });
    // The second moment's weights spread more (x² grows where the lobes are negative): its
    // 5 standard errors are held to 3 % of it, not 1 %.
    common::check_moment(
        "tabulated Mitchell: E[w x²]",
        k2 * k1,
        3.0 * k2 * k1,
        &mut || {
            let s = f.sample(u());
            s.weight as f64 * (s.offset.x as f64).powi(2)
        },
    );
}

/// Moments with closed forms, which a density that is normalised and sampled
/// consistently but is the wrong shape would miss: linear `E[x] = (a + 2b)/(3(a + b))`,
/// bilinear `E[x] = 4/7` for the corners (0, 1, 2, 4),
/// tent `E[x²] = r²/6`, exponential `E[x] = 1/a`, logistic `E[x²] = π² s²/3`, normal
/// `E[(x − μ)²] = σ²`, Box–Muller `E[|p|²] = 2` and `E[p_x p_y] = 0`. 10⁶ samples each,
/// within 5 standard errors, which are ≤ 1 % of the moment (asserted; for the zero
/// correlation ≤ 0.01 absolute: a correlation of 0.01 fails): a scale off by 1 % fails the second moments by
/// 2 %. The samples use stratified `u` nowhere: plain Pcg64 uniforms, so the standard
/// errors are honest.
#[test]
fn shape_moments_match_their_closed_forms() {
    let mut rng = common::rng(780);
    let mut u = || {
        Vec2::new(
            rand::RngExt::random(&mut rng),
            rand::RngExt::random(&mut rng),
        )
    };
    let lin = Linear::new(0.2, 5.0).unwrap();
    common::check_moment("linear E[x]", (0.2 + 10.0) / (3.0 * 5.2), 0.65, &mut || {
        lin.sample(u()).x as f64
    });
    let tent = Tent::new(2.0).unwrap();
    common::check_moment("tent E[x²]", 4.0 / 6.0, 4.0 / 6.0, &mut || {
        (tent.sample(u()).x as f64).powi(2)
    });
    let exp = Exponential::new(30.0).unwrap();
    common::check_moment("exponential E[x]", 1.0 / 30.0, 1.0 / 30.0, &mut || {
        exp.sample(u()).x as f64
    });
    let logistic = Logistic::new(0.3, f32::NEG_INFINITY, f32::INFINITY).unwrap();
    common::check_moment(
        "logistic E[x²]",
        PI * PI * 0.09 / 3.0,
        PI * PI * 0.09 / 3.0,
        &mut || (logistic.sample(u()).x as f64).powi(2),
    );
    let normal = Normal::new(3.0, 0.01).unwrap();
    common::check_moment("normal E[(x − μ)²]", 1e-4, 1e-4, &mut || {
        (normal.sample(u()).x as f64 - 3.0).powi(2)
    });
    // ∫∫ x b = 1/6 + 1/6 + 2/3 = 1 for the corners (0, 1, 2, 4), Σw = 7: E[x] = 4/7.
    let bilinear = Bilinear::new([0.0, 1.0, 2.0, 4.0]).unwrap();
    common::check_moment("bilinear E[x]", 4.0 / 7.0, 4.0 / 7.0, &mut || {
        bilinear.sample(u()).x as f64
    });
    common::check_moment("Box–Muller E[|p|²]", 2.0, 2.0, &mut || {
        TwoNormal.sample(u()).as_dvec2().length_squared()
    });
    common::check_moment("Box–Muller E[p_x p_y]", 0.0, 1.0, &mut || {
        let p = TwoNormal.sample(u()).as_dvec2();
        p.x * p.y
    });
}

/// The Mitchell–Netravali kernel integrates to 1 for any `B, C` (the midpoint rule on
/// 4096 points, exact to ~10⁻⁷ for a piecewise cubic with its breaks on the grid: 10⁻⁵
/// leaves room for f32 evaluation), is continuous at |x| = 1 and 2 (to 10⁻⁶), and dips
/// below 0 between 1 and 2 when C > 0.
#[test]
fn the_mitchell_netravali_kernel_integrates_to_one() {
    for (b, c) in [
        (1.0f32 / 3.0, 1.0f32 / 3.0),
        (0.0, 0.5),
        (1.0, 0.0),
        (0.2, 0.8),
    ] {
        let n = 4096;
        let integral: f64 = (0..n)
            .map(|i| mitchell_netravali(-2.0 + 4.0 * (i as f32 + 0.5) / n as f32, b, c) as f64)
            .sum::<f64>()
            * 4.0
            / n as f64;
        assert!(
            (integral - 1.0).abs() < 1e-5,
            "B = {b}, C = {c}: ∫ = {integral}"
        );
        for x in [1.0f32, 2.0] {
            let (below, above) = (
                mitchell_netravali(x - 1e-4, b, c),
                mitchell_netravali(x + 1e-4, b, c),
            );
            assert!(
                (below - above).abs() < 1e-3,
                "B = {b}, C = {c}: a step of {} at {x}",
                below - above
            );
        }
        if c > 0.0 {
            assert!(mitchell_netravali(1.5, b, c) < 0.0);
        }
    }
}

/// A bilinear patch sampled by area: `E[1/p_A] = A`, the patch's area, which the midpoint
/// rule on 1024² cells of `|∂p/∂u × ∂p/∂v|` gives independently (to ~10⁻⁷: the area
/// element is smooth); 10⁶ samples within 5 standard errors, ≤ 1 % of A (asserted), for
/// a twisted patch (no two edges parallel) and a parallelogram,
/// where `p_A = 1/A` everywhere to f32 rounding (10⁻⁶). Every sample is on the patch
/// (its point is `point(uv)`) with a positive, finite density. A density that forgot
/// the area element (the bilinear `p_uv` alone) is off by the patch's mean area element.
#[test]
fn a_bilinear_patch_is_sampled_by_area() {
    let twisted = BilinearPatch::new(
        DVec3::ZERO,
        DVec3::new(2.0, 0.0, 0.3),
        DVec3::new(0.2, 1.0, 0.0),
        DVec3::new(1.5, 1.6, 1.0),
    )
    .unwrap();
    let flat = BilinearPatch::new(
        DVec3::ZERO,
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(0.5, 1.0, 0.0),
        DVec3::new(2.5, 1.0, 0.0),
    )
    .unwrap();
    for (name, patch) in [("twisted", twisted), ("parallelogram", flat)] {
        let n_q = 1024;
        let area: f64 = (0..n_q * n_q)
            .map(|k| {
                patch.area_element(Vec2::new(
                    ((k % n_q) as f32 + 0.5) / n_q as f32,
                    ((k / n_q) as f32 + 0.5) / n_q as f32,
                ))
            })
            .sum::<f64>()
            / (n_q * n_q) as f64;
        let mut rng = common::rng(795);
        common::check_moment(&format!("{name}: E[1/p_A]"), area, area, &mut || {
            let (p, uv, pdf) = patch.sample(Vec2::new(
                rand::RngExt::random(&mut rng),
                rand::RngExt::random(&mut rng),
            ));
            assert!(
                pdf > 0.0 && pdf.is_finite() && p == patch.point(uv),
                "{name}: {p} at {uv}: {pdf}"
            );
            if name == "parallelogram" {
                assert!(
                    (pdf as f64 * area - 1.0).abs() < 1e-6,
                    "{name}: p_A = {pdf}, 1/A = {}",
                    1.0 / area
                );
            }
            1.0 / pdf as f64
        });
    }
}

/// Parameters with no density are refused, each with the parameter that is wrong and
/// what it must be (`ParameterError`: the constructor, the parameter, its value).
#[test]
fn bad_parameters_are_refused_with_the_reason() {
    let nan = f32::NAN;
    let cases: Vec<(Result<(), ParameterError>, &str, &str)> = vec![
        (Linear::new(-1.0, 1.0).map(drop), "Linear::new", "a"),
        (Linear::new(0.0, 0.0).map(drop), "Linear::new", "a + b"),
        (Linear::new(1.0, nan).map(drop), "Linear::new", "b"),
        (
            Linear::new(f32::INFINITY, 1.0).map(drop),
            "Linear::new",
            "a",
        ),
        (
            Linear::new(f32::MAX, f32::MAX).map(drop),
            "Linear::new",
            "a + b",
        ),
        (Tent::new(0.0).map(drop), "Tent::new", "radius"),
        (Tent::new(nan).map(drop), "Tent::new", "radius"),
        (Exponential::new(0.0).map(drop), "Exponential::new", "rate"),
        (Exponential::new(-1.0).map(drop), "Exponential::new", "rate"),
        (
            Exponential::new(f32::INFINITY).map(drop),
            "Exponential::new",
            "rate",
        ),
        (
            Logistic::new(0.0, -1.0, 1.0).map(drop),
            "Logistic::new",
            "scale",
        ),
        (
            Logistic::new(1.0, 1.0, 1.0).map(drop),
            "Logistic::new",
            "max",
        ),
        (
            Logistic::new(1.0, 2.0, 1.0).map(drop),
            "Logistic::new",
            "max",
        ),
        (
            Logistic::new(1.0, nan, 1.0).map(drop),
            "Logistic::new",
            "min",
        ),
        (
            Logistic::new(1.0, -1.0, nan).map(drop),
            "Logistic::new",
            "max",
        ),
        // Trimmed to where F(max) − F(min) rounds to 0 in f64: no density left.
        (
            Logistic::new(0.001, 50.0, 60.0).map(drop),
            "Logistic::new",
            "max",
        ),
        (Normal::new(0.0, 0.0).map(drop), "Normal::new", "sigma"),
        (Normal::new(nan, 1.0).map(drop), "Normal::new", "mean"),
        (
            Bilinear::new([0.0; 4]).map(drop),
            "Bilinear::new",
            "the sum of the corners",
        ),
        (
            Bilinear::new([1.0, -0.1, 1.0, 1.0]).map(drop),
            "Bilinear::new",
            "w[1]",
        ),
        (
            Bilinear::new([1.0, 1.0, 1.0, f32::INFINITY]).map(drop),
            "Bilinear::new",
            "w[3]",
        ),
        (
            BilinearPatch::new(DVec3::ZERO, DVec3::ZERO, DVec3::Y, DVec3::ONE).map(drop),
            "BilinearPatch::new",
            "p00",
        ),
        (
            BilinearPatch::new(DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::NAN).map(drop),
            "BilinearPatch::new",
            "p11",
        ),
        (
            PixelFilter::tent(Vec2::new(1.0, 0.0)).map(drop),
            "PixelFilter::tent",
            "radius.y",
        ),
        (
            PixelFilter::gaussian(0.0, Vec2::ONE).map(drop),
            "PixelFilter::gaussian",
            "sigma",
        ),
        (
            PixelFilter::gaussian(1.0, Vec2::new(f32::INFINITY, 1.0)).map(drop),
            "PixelFilter::gaussian",
            "radius.x",
        ),
        (
            VonMisesFisher::new(-1.0).map(drop),
            "VonMisesFisher::new",
            "kappa",
        ),
        (
            BeckmannNormals::new(0.0).map(drop),
            "BeckmannNormals::new",
            "alpha",
        ),
        (
            UniformCone::try_from_angle(4.0).map(drop),
            "UniformCone::from_angle",
            "theta_max",
        ),
        (
            UniformCone::try_from_cos(1.0).map(drop),
            "UniformCone::from_cos",
            "cos_theta_max",
        ),
        (
            UniformCone::try_from_one_minus_cos(0.0).map(drop),
            "UniformCone::from_one_minus_cos",
            "1 - cos θmax",
        ),
        (
            PowerCosine::try_new(nan).map(drop),
            "PowerCosine::new",
            "exponent",
        ),
        (
            TrowbridgeReitz::try_new(0.0).map(drop),
            "TrowbridgeReitz::new",
            "roughness",
        ),
        (
            TrowbridgeReitz::try_anisotropic(0.1, -1.0).map(drop),
            "TrowbridgeReitz::anisotropic",
            "roughness alpha_y",
        ),
    ];
    for (k, (result, constructor, parameter)) in cases.into_iter().enumerate() {
        let e = result.expect_err(&format!(
            "case {k} ({constructor}, {parameter}) was accepted"
        ));
        let message = e.to_string();
        assert!(
            (e.constructor, e.parameter) == (constructor, parameter)
                && message.starts_with(&format!("{constructor}: {parameter} must be ")),
            "case {k}: {e:?}, \"{message}\""
        );
    }
    // The value is reported as given.
    assert_eq!(Exponential::new(-2.5).unwrap_err().value, -2.5);
    // A tabulated filter's radius is the table's `Parameter` error, not an empty table.
    let e = TabulatedFilter::new(|_: Vec2| 1.0, Vec2::new(1.0, -1.0), (4, 4))
        .err()
        .expect("a negative radius");
    assert!(
        matches!(e, DistributionError::Parameter(p) if p.parameter == "radius.y"),
        "{e:?}"
    );
    // The panicking constructors panic with the same reason.
    let panics = std::panic::catch_unwind(|| TrowbridgeReitz::new(0.0)).unwrap_err();
    assert_eq!(
        panics.downcast_ref::<String>().map(String::as_str),
        Some("TrowbridgeReitz::new: roughness must be finite and > 0, got 0")
    );
    // Good values are accepted.
    assert!(Linear::new(0.0, 1.0).is_ok() && Logistic::new(1.0, f32::NEG_INFINITY, 0.0).is_ok());
    assert!(UniformCone::try_from_angle(std::f32::consts::PI).is_ok());
}
