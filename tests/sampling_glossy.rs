//! §1.4 — the glossy and geometric warps through all five checks: GGX visible normals
//! and their reflected directions over roughness 0.01–1 and incidence from normal to
//! grazing; spherical triangles (Arvo), random, small and sliver; spherical rectangles
//! (Ureña et al.), from above, the side, edge-on and afar.

mod common;

use std::f32::consts::FRAC_PI_2;

use common::verify::verify;
use glam::{Vec2, Vec3};
use pathmath::sampling::*;
use pathmath::testing::{self, Checks};
use rand::RngExt;
use rayon::prelude::*;

/// Chi-square tests in this file (Šidák): 16 + 1 visible-normal, 9 reflection,
/// 1 + 8 + 1 + 2 triangles, 1 wrong warp, 2 oriented lobes, 4 rectangles.
const CHI2_TESTS: usize = 45;
fn checks() -> Checks {
    common::verify::checks(CHI2_TESTS)
}

const ALPHAS: [f32; 4] = [0.01, 0.1, 0.5, 1.0];

/// The incident direction at polar angle θ (azimuth 0.3 rad, off every axis); θ = π/2
/// is exactly grazing (`z = 0`).
fn incident(theta: f32) -> Vec3 {
    let (s, c) = if theta == FRAC_PI_2 {
        (1.0, 0.0)
    } else {
        theta.sin_cos()
    };
    Vec3::new(s * 0.3f32.cos(), s * 0.3f32.sin(), c).normalize()
}

#[test]
fn ggx_visible_normals() {
    // Side by side on rayon, each with its own stream, as one by one.
    let cases: Vec<(f32, f32, u64)> = ALPHAS
        .iter()
        .enumerate()
        .flat_map(|(i, &alpha)| {
            [0.0, 0.8, 1.4, FRAC_PI_2]
                .into_iter()
                .enumerate()
                .map(move |(j, theta)| (alpha, theta, 100 + (4 * i + j) as u64))
        })
        .collect();
    cases.par_iter().for_each(|&(alpha, theta, stream)| {
        let warp = VisibleNormals {
            distribution: TrowbridgeReitz::new(alpha),
            wo: incident(theta),
        };
        verify(
            &format!("GGX visible normals α = {alpha}, θo = {theta}"),
            &warp,
            stream,
            &checks(),
        );
    });
    let warp = VisibleNormals {
        distribution: TrowbridgeReitz::anisotropic(0.05, 0.4),
        wo: incident(1.0),
    };
    verify(
        "GGX visible normals α = (0.05, 0.4), θo = 1",
        &warp,
        120,
        &checks(),
    );
}

/// Round trip of reflected directions: `ωi` has O(1) components rounded to δ ≈ 1.2e-7
/// (two roundings), and `h = (ωo + ωi)/|ωo + ωi|` divides that by `|ωo + ωi| = 2 ωo·h`,
/// which is small for silhouette normals at grazing incidence; the inverse's un-stretch
/// `h.x/α` then multiplies by 1/α. From there to u: `u₀ = t₁² + t₂²` changes by ≤ 4 per
/// unit (t₂ is divided by s ≥ 1/2) and `u₁ = φ/2π` by ≤ 2/(2π r) ≤ 3.6 for r ≥ √(1/128)
/// (the grid's innermost cell centre). So the error is ≤ 4δ/(2α (ωo·h)_min) on top of the
/// usual 1e-5, with `(ωo·h)_min` taken over the same grid.
///
/// The crate's default checks, with one setting a derivation asks for: at grazing
/// incidence the mirror direction is −ωo itself, and near it the density of ωi depends
/// only on the direction from −ωo (that direction *is* h's): a fan of angular width ~2α
/// about +z. The χ² cells' sub-grid must put ≥ 4 sub-cells across it:
/// 2π/(48 · sub) ≤ 2α/4, i.e. sub ≥ 0.26/α. (The round trip's and the Jacobian's
/// tolerances follow the map's conditioning by themselves: a step of u moves ωi by only
/// ~2(ωo·h) α h for a sharp lobe, which the derived checks allow for and report.)
fn reflection_checks(warp: &VisibleReflection) -> Checks {
    let alpha = warp.distribution.alpha().min_element() as f64;
    let c = checks();
    if (warp.wo.z as f64) < 2.0 * alpha {
        c.sub(((0.26 / alpha).ceil() as usize).max(c.chi_square.sub))
    } else {
        c
    }
}

#[test]
fn ggx_reflected_directions() {
    // Side by side on rayon, each with its own stream, as one by one.
    let cases: Vec<(f32, f32, u64)> = [0.01f32, 0.3, 1.0]
        .into_iter()
        .enumerate()
        .flat_map(|(i, alpha)| {
            [0.0, 1.2, FRAC_PI_2]
                .into_iter()
                .enumerate()
                .map(move |(j, theta)| (alpha, theta, 130 + (3 * i + j) as u64))
        })
        .collect();
    cases.par_iter().for_each(|&(alpha, theta, stream)| {
        let warp = VisibleReflection {
            distribution: TrowbridgeReitz::new(alpha),
            wo: incident(theta),
        };
        verify(
            &format!("GGX reflection α = {alpha}, θo = {theta}"),
            &warp,
            stream,
            &reflection_checks(&warp),
        );
    });
}

#[test]
fn ggx_normal_distribution_is_normalised() {
    // ∫ D(h) cos θh dωh = 1 and ∫ D_ωo(h) dωh = 1 (the latter is Smith's G1 at work):
    // both by the harness's quadrature, through a Warp whose pdf is the integrand.
    struct ProjectedD(TrowbridgeReitz);
    impl Warp for ProjectedD {
        type Point = Vec3;
        fn sample(&self, u: Vec2) -> Vec3 {
            cosine_hemisphere(u)
        }
        fn pdf(&self, h: Vec3) -> f32 {
            self.0.d(h) * h.z.max(0.0)
        }
        fn invert(&self, _: Vec3) -> Option<Vec2> {
            None
        }
        fn domain(&self) -> Domain {
            let a = self.0.alpha().max_element();
            Domain::Cap {
                axis: Vec3::Z,
                one_minus_cos: (8.0 * a * a).min(1.0),
            }
        }
    }
    for alpha in ALPHAS {
        let n = testing::normalisation(&ProjectedD(TrowbridgeReitz::new(alpha)), 256);
        assert!(
            n.passed(),
            "α = {alpha}: ∫ D cos = {} (coarse {})",
            n.integral,
            n.coarse
        );
    }
}

/// Masking is what makes the visible-normal density integrate to 1: with `G1 = 1` (no
/// masking) the same density integrates to `1/G1(ωo) > 1` at oblique incidence.
#[test]
fn visible_normals_without_masking_fail_normalisation() {
    struct NoMasking(VisibleNormals);
    impl Warp for NoMasking {
        type Point = Vec3;
        fn sample(&self, u: Vec2) -> Vec3 {
            self.0.sample(u)
        }
        fn pdf(&self, h: Vec3) -> f32 {
            let d = self.0.distribution;
            self.0.pdf(h) / d.g1(self.0.wo)
        }
        fn invert(&self, h: Vec3) -> Option<Vec2> {
            self.0.invert(h)
        }
        fn domain(&self) -> Domain {
            self.0.domain()
        }
    }
    let warp = NoMasking(VisibleNormals {
        distribution: TrowbridgeReitz::new(0.5),
        wo: incident(1.4),
    });
    let g1 = TrowbridgeReitz::new(0.5).g1(incident(1.4)) as f64;
    let n = testing::normalisation(&warp, 256);
    println!("no masking: ∫ = {} (1/G1 = {})", n.integral, 1.0 / g1);
    assert!(!n.passed() && (n.integral * g1 - 1.0).abs() < 1e-3);
    assert!(
        !testing::chi_square(&warp, &checks().seed(common::stream_seed(199)).chi_square).passed()
    );
}

/// The smallest altitude of a spherical triangle (rad): the angular distance from each
/// vertex to the great circle through the other two.
fn min_altitude(t: &SphericalTriangle) -> f32 {
    let (a, b, c) = t.vertices();
    [(a, b, c), (b, c, a), (c, a, b)]
        .iter()
        .map(|&(v, p, q)| v.dot(p.cross(q).normalize()).abs().asin())
        .fold(f32::INFINITY, f32::min)
}

/// The crate's default checks, with the χ² sub-grid a sliver needs: the chart is a cap
/// about the vertex centroid, as wide as the triangle is long, with sub-cells up to
/// 2π/(48 · sub) rad wide along φ at its rim; putting ≥ 8 sub-cells across the narrowest
/// part of the triangle (its smallest altitude `h_min`) needs sub ≥ 8 · 2π/(48 h_min)
/// ≈ 1/h_min. (The round trip's and the Jacobian's tolerances follow the map's
/// conditioning by themselves.)
fn triangle_checks(t: &SphericalTriangle) -> Checks {
    let h_min = min_altitude(t) as f64;
    let c = checks();
    c.sub(c.chi_square.sub.max((1.0 / h_min).ceil() as usize))
}

#[test]
fn spherical_triangles() {
    // Every triangle, its name and stream; then verified side by side on rayon.
    let mut cases: Vec<(String, SphericalTriangle, u64)> = Vec::new();
    let octant = SphericalTriangle::new(Vec3::X, Vec3::Y, Vec3::Z).unwrap();
    cases.push(("octant".into(), octant, 200));
    let mut rng = common::rng(201);
    let mut k = 0;
    while k < 8 {
        let v: Vec<Vec3> = (0..3)
            .map(|_| common::unit_from(rng.random(), rng.random()))
            .collect();
        // Random triangles, skipping the near-degenerate (tested below on purpose).
        let Some(t) = SphericalTriangle::new(v[0], v[1], v[2]) else {
            continue;
        };
        if min_altitude(&t) < 0.05 {
            continue;
        }
        cases.push((
            format!("random triangle {k}: Ω = {}", t.solid_angle()),
            t,
            210 + k,
        ));
        k += 1;
    }
    // A small triangle, 0.01 rad across, seen from a point (a distant triangle light).
    let small = SphericalTriangle::from_point(
        Vec3::ZERO,
        Vec3::new(100.0, 0.3, 0.2),
        Vec3::new(100.0, 1.3, 0.2),
        Vec3::new(100.0, 0.5, 1.1),
    )
    .unwrap();
    cases.push((
        format!("small triangle: Ω = {:.3e}", small.solid_angle()),
        small,
        220,
    ));
    // Slivers: aspect ratio 30, in both orientations of the vertex order.
    let (a, b, c) = (
        Vec3::new(1.0, -0.5, 0.0),
        Vec3::new(1.0, 0.5, 0.0),
        Vec3::new(1.0, 0.0, 0.035),
    );
    for (k, t) in [
        SphericalTriangle::new(a, b, c),
        SphericalTriangle::new(c, b, a),
    ]
    .into_iter()
    .enumerate()
    {
        let t = t.unwrap();
        let name = format!(
            "sliver {k}: Ω = {:.3e}, h_min = {:.3}",
            t.solid_angle(),
            min_altitude(&t)
        );
        cases.push((name, t, 230 + k as u64));
    }
    cases
        .par_iter()
        .for_each(|(name, t, stream)| verify(name, t, *stream, &triangle_checks(t)));
}

#[test]
fn spherical_triangle_solid_angle_matches_the_crate() {
    let mut rng = common::rng(240);
    for _ in 0..1000 {
        let v: Vec<Vec3> = (0..3)
            .map(|_| common::unit_from(rng.random(), rng.random()))
            .collect();
        if let Some(t) = SphericalTriangle::new(v[0], v[1], v[2]) {
            let omega = pathmath::solid_angle::spherical_triangle(v[0], v[1], v[2]);
            // Both are the atan2 form `2 atan2(N, D)`, `N = |a·(b×c)|`, `D = 1 + a·b + b·c
            // + c·a`; the f64 one (on the same f32 vertices) is the reference. In f32, N and
            // D each carry an absolute error of at most a few ulps of the unit-size terms
            // they sum (≤ 8 ε, with ε = 2⁻²³: five products and four sums), and atan2 turns
            // that into `δΩ ≤ 2 (δN + δD) / √(N² + D²)`, which grows where both are small
            // (large triangles whose vertices are nearly on a great circle); plus the f32
            // result's own rounding (2 ε Ω). A fixed 1e-5 failed for such a triangle under
            // one seed in ten.
            let (a, b, c) = (v[0].as_dvec3(), v[1].as_dvec3(), v[2].as_dvec3());
            let (n, d) = (
                a.dot(b.cross(c)).abs(),
                1.0 + a.dot(b) + b.dot(c) + c.dot(a),
            );
            let eps = f32::EPSILON as f64;
            let tol =
                2.0 * (8.0 * eps + 8.0 * eps) / (n * n + d * d).sqrt() + 2.0 * eps * omega as f64;
            let err = (t.solid_angle() as f64 - omega as f64).abs();
            assert!(
                err.is_finite() && err <= tol,
                "{} vs {omega}: error {err:.3e} > {tol:.3e}",
                t.solid_angle()
            );
        }
    }
}

#[test]
fn oriented_warps() {
    // A lobe about a mirror direction and a cone towards a light: rotation preserves
    // solid angle, so every check must still pass.
    let axis = Vec3::new(-0.5, 0.3, 0.81).normalize();
    // (A power-cosine lobe's density is truly 0 at its rim: no positivity check.)
    verify(
        "PowerCosine n = 50 about a tilted axis",
        &Oriented::new(PowerCosine::new(50.0), axis),
        250,
        &checks().zero_density_allowed(),
    );
    // Turned away from +z, a direction's components are all O(1) and round to ~6e-8: the
    // derived checks allow for the finite differences' larger rounding there.
    let theta = 1.0f32;
    verify(
        "UniformCone 1 rad about a tilted axis",
        &Oriented::new(UniformCone::from_angle(theta), -axis),
        251,
        &checks(),
    );
}

/// A sharp lobe turned by a frame must integrate as it does unturned: rotation preserves
/// solid angle, so the two quadratures of the same grid differ only by rounding. The
/// pdf once took `cos θ` from the turned f32 direction's `z`, and a frame axis 5e-8
/// longer than 1 made `n = 5452` integrate to 1.00054 against 0.99996 unturned (the
/// quadrature converging from below): `n` times the axis' rounding. A precision test,
/// independent of the seed: 10⁻⁵ is the f32 rounding of ~10⁶ pdf values summed in f64
/// (≤ 16 ε relative each), with a margin of 5; it fails at a tenth of the old error.
#[test]
fn sharp_lobes_integrate_the_same_about_any_axis() {
    let axes = [
        Vec3::new(0.0152591, 0.9778637, 0.20868587),
        Vec3::new(-0.5, 0.3, 0.81),
        Vec3::new(0.577, -0.577, -0.577),
        Vec3::new(1e-4, -1e-4, -1.0),
    ];
    for n in [100.0f32, 5452.0, 10_000.0] {
        let flat = testing::normalisation(&PowerCosine::new(n), 64).integral;
        for axis in axes {
            let turned =
                testing::normalisation(&Oriented::new(PowerCosine::new(n), axis.normalize()), 64)
                    .integral;
            assert!(
                flat.is_finite() && turned.is_finite() && (turned - flat).abs() < 1e-5,
                "n = {n}, axis {axis}: {turned} turned vs {flat}"
            );
        }
    }
}

/// Spherical rectangles (Ureña et al. 2013) seen from: straight above (a cube's face),
/// off to the side, 2 cm from a 0.5 m light as the Cornell ceiling sees it edge-on, and
/// far away (Ω ~ 10⁻³), with the crate's default tolerances: a rectangle's map is smooth
/// and, in f64, its directions carry only their final f32 rounding. Its solid angle
/// agrees with `solid_angle::parallelogram_seen_from` (two triangles, in f64) to two f32
/// roundings, 2.4·10⁻⁷ relative: both are f64 (the rectangle's corner angles good to
/// 10⁻¹² rad) and the rectangle's is rounded to f32 once, the comparison once more.
#[test]
fn spherical_rectangles() {
    let cases = [
        (
            "cube face",
            Vec3::ZERO,
            Vec3::new(-1.0, -1.0, 1.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
        ),
        (
            "off to the side",
            Vec3::new(0.3, -0.2, 0.1),
            Vec3::new(1.0, 0.5, 2.0),
            Vec3::new(0.0, 1.5, 0.0),
            Vec3::new(-0.4, 0.0, 0.0),
        ),
        (
            "edge-on from the ceiling",
            Vec3::new(0.32, 2.0, 0.0),
            Vec3::new(-0.25, 1.98, -0.25),
            Vec3::new(0.5, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 0.5),
        ),
        (
            "distant",
            Vec3::ZERO,
            Vec3::new(30.0, -0.5, 10.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(-0.3, 0.0, 0.9),
        ),
    ];
    for (k, (what, p, corner, e0, e1)) in cases.into_iter().enumerate() {
        let r = SphericalRectangle::new(p, corner, e0, e1).unwrap();
        let omega = pathmath::solid_angle::parallelogram_seen_from(
            p.as_dvec3(),
            corner.as_dvec3(),
            e0.as_dvec3(),
            e1.as_dvec3(),
        );
        let rel = (r.solid_angle() as f64 - omega) / omega;
        assert!(
            rel.abs() < 2.4e-7,
            "{what}: Ω = {} vs {omega}",
            r.solid_angle()
        );
        verify(
            &format!("spherical rectangle, {what}: Ω = {:.3e}", r.solid_angle()),
            &r,
            260 + k as u64,
            &checks(),
        );
    }
}
