//! §1.4 — what every warp does with a `u` outside the unit square (a caller's bug: a
//! jitter added past 1, a NaN from a division). The rule (`sampling` module docs): the
//! warp takes the nearest point of `[0, 1]²`, each coordinate clamped and a NaN taken
//! as 0, so that release builds return a point of the domain with a finite density;
//! debug builds stop at a `debug_assert!`. These tests check the release behaviour
//! exactly — `sample(u)` is `sample(clamp(u))`, bit for bit — for every warp type, the
//! free functions and the methods that take a `u`, at every pair of special values and
//! at random values far outside the square; so they run in release builds only
//! (`cargo test --release`), and one debug-only test checks the assertion.

mod common;

use glam::{DVec3, Vec2, Vec3};
use pathmath::sampling::*;
use pathmath::testing::DomainPoint;
use proptest::prelude::*;

/// The documented clamp: each coordinate into [0, 1], NaN to 0 (and −0 to +0).
fn clamp1(x: f32) -> f32 {
    if x > 0.0 { x.min(1.0) } else { 0.0 }
}

fn clamp(u: Vec2) -> Vec2 {
    Vec2::new(clamp1(u.x), clamp1(u.y))
}

/// Coordinates to pair up: NaN, the infinities, far and just outside, the ends of the
/// square and a point inside it.
const SPECIAL: [f32; 14] = [
    f32::NAN,
    f32::NEG_INFINITY,
    -1e30,
    -1.0,
    -1e-30,
    -0.0,
    0.0,
    0.5,
    1.0,
    1.0 + f32::EPSILON,
    1.5,
    2.0,
    1e30,
    f32::INFINITY,
];

fn special_pairs() -> impl Iterator<Item = Vec2> {
    SPECIAL
        .into_iter()
        .flat_map(|a| SPECIAL.into_iter().map(move |b| Vec2::new(a, b)))
}

/// Membership of the domain with the slack of `testing`'s own check (8 ε: a point or
/// direction is a few roundings of O(1) values; relative to the bounds for a
/// rectangle).
fn in_domain(domain: Domain, p: Vec3) -> bool {
    const SLACK: f32 = 8.0 * f32::EPSILON;
    match domain {
        Domain::Square => {
            p.x >= -SLACK && p.x <= 1.0 + SLACK && p.y >= -SLACK && p.y <= 1.0 + SLACK
        }
        Domain::Disk => p.truncate().length_squared() <= 1.0 + SLACK,
        Domain::Rectangle { min, max } => {
            let inside = |v: f32, lo: f32, hi: f32| {
                let slack = SLACK * lo.abs().max(hi.abs()).max(1.0);
                v >= lo - slack && v <= hi + slack
            };
            inside(p.x, min.x, max.x) && inside(p.y, min.y, max.y)
        }
        Domain::Triangle => p.min_element() >= -SLACK && (p.x + p.y + p.z - 1.0).abs() <= SLACK,
        _ => (p.length_squared() - 1.0).abs() <= SLACK,
    }
}

/// Bitwise equality of two points (a NaN equals nothing, so it fails too).
fn same(a: Vec3, b: Vec3) -> bool {
    a.to_array().map(f32::to_bits) == b.to_array().map(f32::to_bits) && a.is_finite()
}

/// One warp at one `u`: `Err` with the reason when it breaks the rule.
fn check<W: Warp + ?Sized>(name: &str, w: &W, u: Vec2) -> Result<(), String>
where
    W::Point: DomainPoint,
{
    let p = w.sample(u).to_vec3();
    let q = w.sample(clamp(u)).to_vec3();
    let (r, pdf) = w.sample_with_pdf(u);
    let fail = |why: String| Err(format!("{name} at u = {u:?}: {why}"));
    if !same(p, q) {
        return fail(format!("sample(u) = {p}, sample(clamp(u)) = {q}"));
    }
    if !in_domain(w.domain(), p) {
        return fail(format!("{p} is outside {:?}", w.domain()));
    }
    if !same(r.to_vec3(), p) {
        return fail(format!("sample_with_pdf gives {}, sample {p}", r.to_vec3()));
    }
    let own = w.pdf(w.sample(u));
    if !(pdf.is_finite() && pdf >= 0.0 && own.is_finite() && own >= 0.0) {
        return fail(format!("pdf {own}, sample_with_pdf's {pdf}"));
    }
    Ok(())
}

/// A point-valued function of `u` (a free function or a method) on a domain.
fn check_fn<P: DomainPoint>(
    name: &str,
    domain: Domain,
    f: &dyn Fn(Vec2) -> P,
    u: Vec2,
) -> Result<(), String> {
    let (p, q) = (f(u).to_vec3(), f(clamp(u)).to_vec3());
    if !same(p, q) {
        return Err(format!("{name} at u = {u:?}: {p}, at the clamped u {q}"));
    }
    if !in_domain(domain, p) {
        return Err(format!("{name} at u = {u:?}: {p} is outside {domain:?}"));
    }
    Ok(())
}

/// A 1-D sampler at `x`: the same as at the clamped `x`, and inside `[lo, hi]`.
fn check_1d(
    name: &str,
    f: &dyn Fn(f32) -> f32,
    (lo, hi): (f32, f32),
    x: f32,
) -> Result<(), String> {
    let (p, q) = (f(x), f(clamp1(x)));
    if p.to_bits() != q.to_bits() || !(p >= lo && p <= hi) {
        return Err(format!(
            "{name} at u = {x}: {p}, at the clamped u {q}, support [{lo}, {hi}]"
        ));
    }
    Ok(())
}

type Check = Box<dyn Fn(Vec2) -> Result<(), String>>;

/// A named 1-D sampler and its support.
type OneD = (&'static str, Box<dyn Fn(f32) -> f32>, (f32, f32));

/// Every warp type of `sampling`, a few parameters each, and the free functions and
/// methods that take a `u`.
fn checks() -> Vec<Check> {
    let mut c: Vec<Check> = Vec::new();
    macro_rules! warp {
        ($name:expr, $w:expr) => {{
            let w = $w;
            let name = $name.to_string();
            c.push(Box::new(move |u| check(&name, &w, u)));
        }};
    }
    macro_rules! func {
        ($name:expr, $domain:expr, $f:expr) => {{
            let f = $f;
            let name = $name.to_string();
            c.push(Box::new(move |u| check_fn(&name, $domain, &f, u)));
        }};
    }
    // Planar and spherical warps.
    warp!("UniformDiskPolar", UniformDiskPolar);
    warp!("UniformDiskConcentric", UniformDiskConcentric);
    warp!("UniformTriangle", UniformTriangle);
    warp!("UniformSphere", UniformSphere);
    warp!("UniformHemisphere", UniformHemisphere);
    warp!("CosineHemisphere", CosineHemisphere);
    warp!("EqualAreaSphere", EqualAreaSphere);
    for theta in [1e-3f32, 0.3, 2.5] {
        warp!(
            format!("UniformCone {theta}"),
            UniformCone::from_angle(theta)
        );
    }
    for n in [0.0f32, 1.0, 50.0] {
        warp!(format!("PowerCosine {n}"), PowerCosine::new(n));
    }
    warp!(
        "Oriented CosineHemisphere",
        Oriented::new(CosineHemisphere, Vec3::new(0.3, -0.5, 0.81).normalize())
    );
    for g in [-0.9f32, 0.0, 0.7] {
        warp!(
            format!("HenyeyGreenstein {g}"),
            HenyeyGreenstein::new(g).unwrap()
        );
    }
    warp!("VonMisesFisher", VonMisesFisher::new(20.0).unwrap());
    warp!("BeckmannNormals", BeckmannNormals::new(0.3).unwrap());
    let rect =
        SphericalRectangle::new(Vec3::ZERO, Vec3::new(-0.5, -0.5, 1.0), Vec3::X, Vec3::Y).unwrap();
    warp!("SphericalRectangle", rect);
    let tri = SphericalTriangle::new(
        Vec3::new(0.9, -0.2, 0.4),
        Vec3::new(-0.1, 0.8, 0.5),
        Vec3::new(-0.4, -0.5, 0.8),
    )
    .unwrap();
    warp!("SphericalTriangle", tri);
    // Tables.
    let weights: Vec<f32> = (0..32).map(|k| ((k * 7) % 5) as f32).collect();
    warp!(
        "Distribution2D",
        Distribution2D::new(&weights, 8, 4).unwrap()
    );
    warp!(
        "CompactDistribution2D",
        CompactDistribution2D::new(&weights, 8, 4).unwrap()
    );
    warp!(
        "Hierarchical2D",
        Hierarchical2D::new(&weights, 8, 4).unwrap()
    );
    warp!(
        "EnvironmentMap",
        EnvironmentMap::new(&weights, 8, 4).unwrap()
    );
    warp!(
        "EqualAreaEnvironmentMap",
        EqualAreaEnvironmentMap::new(&weights[..16], 4).unwrap()
    );
    let windowed: &'static WindowedDistribution2D = Box::leak(Box::new(
        WindowedDistribution2D::new(&weights, 8, 4).unwrap(),
    ));
    warp!(
        "Window",
        windowed.window(Vec2::new(0.1, 0.2), Vec2::new(0.7, 0.9))
    );
    // 1-D densities lifted to the plane, bilinear densities, filters.
    warp!("Linear", Linear::new(0.2, 5.0).unwrap());
    warp!("Tent", Tent::new(2.0).unwrap());
    warp!("Exponential", Exponential::new(3.0).unwrap());
    warp!(
        "Logistic",
        Logistic::new(0.3, f32::NEG_INFINITY, f32::INFINITY).unwrap()
    );
    warp!("Logistic trimmed", Logistic::new(0.3, -1.0, 2.0).unwrap());
    warp!("Normal", Normal::new(3.0, 0.5).unwrap());
    warp!("TwoNormal", TwoNormal);
    warp!("Bilinear", Bilinear::new([0.0, 1.0, 2.0, 4.0]).unwrap());
    warp!(
        "PixelFilter tent",
        PixelFilter::tent(Vec2::new(2.0, 1.5)).unwrap()
    );
    warp!(
        "PixelFilter gaussian",
        PixelFilter::gaussian(0.5, Vec2::splat(1.5)).unwrap()
    );
    let mitchell = |x: f32| mitchell_netravali(x, 1.0 / 3.0, 1.0 / 3.0);
    let tabulated = TabulatedFilter::new(
        move |p: Vec2| mitchell(p.x) * mitchell(p.y),
        Vec2::splat(2.0),
        (16, 16),
    )
    .unwrap();
    let square2 = Domain::Rectangle {
        min: Vec2::splat(-2.0),
        max: Vec2::splat(2.0),
    };
    func!("TabulatedFilter::sample", square2, move |u| tabulated
        .sample(u)
        .offset);
    warp!(
        "TabulatedFilter",
        TabulatedFilter::new(
            move |p: Vec2| mitchell(p.x) * mitchell(p.y),
            Vec2::splat(2.0),
            (16, 16),
        )
        .unwrap()
    );
    let patch = BilinearPatch::new(
        DVec3::ZERO,
        DVec3::X,
        DVec3::new(0.0, 1.0, 0.3),
        DVec3::new(1.2, 1.1, -0.4),
    )
    .unwrap();
    func!("BilinearPatch::sample", Domain::Square, move |u| patch
        .sample(u)
        .1);
    // The free functions of the hot loop.
    func!("uniform_disk_polar", Domain::Disk, uniform_disk_polar);
    func!(
        "uniform_disk_concentric",
        Domain::Disk,
        uniform_disk_concentric
    );
    func!("uniform_sphere", Domain::Sphere, uniform_sphere);
    func!("uniform_hemisphere", Domain::Sphere, uniform_hemisphere);
    func!("cosine_hemisphere", Domain::Sphere, cosine_hemisphere);
    func!("uniform_cone", Domain::Sphere, |u| uniform_cone(u, 0.3));
    func!("uniform_triangle", Domain::Triangle, uniform_triangle);
    func!(
        "equal_area_square_to_sphere",
        Domain::Sphere,
        equal_area_square_to_sphere
    );
    // 1-D samplers, each coordinate of u in turn.
    let d1 = Distribution1D::new(&weights).unwrap();
    let (d1b, d1c) = (d1.clone(), d1.clone());
    let alias = AliasTable::new(&weights).unwrap();
    let linear = Linear::new(0.2, 5.0).unwrap();
    let tent = Tent::new(2.0).unwrap();
    let exponential = Exponential::new(3.0).unwrap();
    let logistic = Logistic::new(0.3, -1.0, 2.0).unwrap();
    let normal = Normal::new(3.0, 0.5).unwrap();
    // Supports: the exponential's samples are below 17.4/3, the normal's within 5.5σ.
    let ones: Vec<OneD> = vec![
        (
            "Linear::sample_1d",
            Box::new(move |x| linear.sample_1d(x)),
            (0.0, 1.0),
        ),
        (
            "Tent::sample_1d",
            Box::new(move |x| tent.sample_1d(x)),
            (-2.0, 2.0),
        ),
        (
            "Exponential::sample_1d",
            Box::new(move |x| exponential.sample_1d(x)),
            (0.0, 6.0),
        ),
        (
            "Logistic::sample_1d",
            Box::new(move |x| logistic.sample_1d(x)),
            (-1.0, 2.0),
        ),
        (
            "Normal::sample_1d",
            Box::new(move |x| normal.sample_1d(x)),
            (0.0, 6.0),
        ),
        (
            "Distribution1D::sample_continuous",
            Box::new(move |x| d1.sample_continuous(x).x),
            (0.0, 1.0),
        ),
        (
            "Distribution1D::sample_discrete_remapped",
            Box::new(move |x| {
                let s = d1b.sample_discrete_remapped(x);
                s.index as f32 + s.remapped
            }),
            (0.0, 32.0),
        ),
        (
            "Distribution1D::sample_discrete",
            Box::new(move |x| d1c.sample_discrete(x).index as f32),
            (0.0, 31.0),
        ),
        (
            "AliasTable::sample",
            Box::new(move |x| alias.sample(x).index as f32),
            (0.0, 31.0),
        ),
    ];
    for (name, f, support) in ones {
        c.push(Box::new(move |u| {
            check_1d(name, &f, support, u.x)?;
            check_1d(name, &f, support, u.y)
        }));
    }
    c
}

/// The GGX visible-normal warps: `TrowbridgeReitz::sample_visible_normal` takes
/// `r = √min(u₀, 1 − 2⁻²⁴)`, a NaN for `u₀ < 0`, and has no clamp of its own yet
/// (`microfacet.rs` is outside this change; a `let u = super::unit_square(u);` at the
/// top of that method makes this test pass).
fn ggx_checks() -> Vec<Check> {
    let mut c: Vec<Check> = Vec::new();
    macro_rules! warp {
        ($name:expr, $w:expr) => {{
            let w = $w;
            let name = $name.to_string();
            c.push(Box::new(move |u| check(&name, &w, u)));
        }};
    }
    macro_rules! func {
        ($name:expr, $domain:expr, $f:expr) => {{
            let f = $f;
            let name = $name.to_string();
            c.push(Box::new(move |u| check_fn(&name, $domain, &f, u)));
        }};
    }
    let wo = Vec3::new(0.6, 0.0, 0.8);
    for alpha in [0.05f32, 0.5] {
        let distribution = TrowbridgeReitz::new(alpha);
        warp!(
            format!("VisibleNormals {alpha}"),
            VisibleNormals { distribution, wo }
        );
        warp!(
            format!("VisibleReflection {alpha}"),
            VisibleReflection { distribution, wo }
        );
        func!(
            format!("TrowbridgeReitz {alpha} sample_visible_normal"),
            Domain::Sphere,
            move |u| distribution.sample_visible_normal(wo, u)
        );
    }
    c
}

/// The reported case: `cosine_hemisphere((1.5, 0.5))` gave `(2, 0, 6·10⁻⁸)`, not a unit
/// vector. Now it is the direction of the clamped `u = (1, 0.5)`, on the rim.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "debug builds stop at the debug_assert! on u"
)]
fn cosine_hemisphere_of_a_u_past_the_square_is_a_unit_direction() {
    let w = cosine_hemisphere(Vec2::new(1.5, 0.5));
    // A unit direction to the module's rounding (|w|² − 1 of a few ulps; 8 ε allowed).
    assert!(
        w.is_finite() && (w.length_squared() - 1.0).abs() <= 8.0 * f32::EPSILON && w.z > 0.0,
        "{w}"
    );
    assert_eq!(w, cosine_hemisphere(Vec2::new(1.0, 0.5)));
}

/// Every pair of special coordinates (196 `u`) through every warp.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "debug builds stop at the debug_assert! on u"
)]
fn no_warp_leaves_its_domain_at_special_values_of_u() {
    let checks = checks();
    let failures: Vec<String> = special_pairs()
        .flat_map(|u| checks.iter().filter_map(move |c| c(u).err()))
        .collect();
    assert!(
        failures.is_empty(),
        "{} failures, the first 40:\n{}",
        failures.len(),
        failures[..failures.len().min(40)].join("\n")
    );
}

/// The same for the GGX warps (see [`ggx_checks`]).
#[test]
fn no_ggx_warp_leaves_its_domain_at_special_values_of_u() {
    let checks = ggx_checks();
    let failures: Vec<String> = special_pairs()
        .flat_map(|u| checks.iter().filter_map(move |c| c(u).err()))
        .collect();
    assert!(
        failures.is_empty(),
        "{} failures, the first 40:\n{}",
        failures.len(),
        failures[..failures.len().min(40)].join("\n")
    );
}

/// A coordinate far outside the square, just outside it, or inside (so that pairs mix).
fn coordinate() -> impl Strategy<Value = f32> {
    prop_oneof![
        2 => -1e6f32..0.0,
        2 => 1.0f32..1e6,
        1 => -1e-3f32..0.0,
        1 => 1.0f32..1.001,
        1 => 0.0f32..=1.0,
    ]
}

proptest! {
    #![proptest_config(common::proptest_config(512))]

    /// Random `u` outside the square (512 cases × every warp).
    #[test]
    #[cfg_attr(debug_assertions, ignore = "debug builds stop at the debug_assert! on u")]
    fn no_warp_leaves_its_domain_for_u_outside_the_square(x in coordinate(), y in coordinate()) {
        let u = Vec2::new(x, y);
        for c in checks() {
            if let Err(why) = c(u) {
                return Err(TestCaseError::fail(why));
            }
        }
    }
}

/// Debug builds assert the precondition instead of clamping.
#[test]
#[cfg(debug_assertions)]
#[should_panic(expected = "u must be in [0, 1]²")]
fn debug_builds_assert_that_u_is_in_the_square() {
    let _ = cosine_hemisphere(Vec2::new(1.5, 0.5));
}
