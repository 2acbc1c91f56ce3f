//! §1.3 — solid angle: the numbers the notes leave blank (sphere 4π, hemisphere 2π),
//! spherical triangles against exact values and a Monte Carlo count, stable formulas for
//! far spheres, and dω = sin θ dθ dφ by quadrature.

mod common;

use std::f32::consts::PI;
use std::f64::consts::PI as PI64;

use common::EPS;
/// One f64 rounding's relative error bound is EPS64 / 2: EPS64 counts like EPS.
const EPS64: f64 = f64::EPSILON;
use glam::{DVec3, Vec3};
use pathmath::solid_angle::*;
use rand::RngExt;

#[test]
fn sphere_and_hemisphere() {
    // 4π and 2π: the blanks of the seed notes. cap is one multiply-subtract: ≤ 2 EPS
    // relative of values ≤ 4π.
    assert!((cap(-1.0) - 4.0 * PI).abs() <= 2.0 * EPS * 4.0 * PI);
    assert!((cap(0.0) - 2.0 * PI).abs() <= 2.0 * EPS * 2.0 * PI);
    assert_eq!(cap(1.0), 0.0);
    assert!((cap_from_angle(PI) - 4.0 * PI).abs() <= 4.0 * EPS * 4.0 * PI);
}

#[test]
fn octants_in_both_orientations_sum_to_the_sphere() {
    let mut total = 0.0f64;
    for sx in [-1.0f32, 1.0] {
        for sy in [-1.0f32, 1.0] {
            for sz in [-1.0f32, 1.0] {
                let (a, b, c) = (sx * Vec3::X, sy * Vec3::Y, sz * Vec3::Z);
                let o1 = spherical_triangle(a, b, c);
                let o2 = spherical_triangle(a, c, b); // the other winding
                assert!(o1.is_finite() && o2.is_finite());
                // Axis vectors make every dot 0 and |det| 1: Ω = 2 atan2(1, 1) = π/2,
                // off only by atan2's rounding (≤ 2 EPS relative).
                for o in [o1, o2] {
                    assert!((o - PI / 2.0).abs() <= 2.0 * EPS * PI, "octant {o}");
                }
                total += o1 as f64;
            }
        }
    }
    assert!(
        (total - 4.0 * PI64).abs() <= 16.0 * EPS as f64 * 4.0 * PI64,
        "eight octants: {total}"
    );
}

#[test]
fn cube_faces_seen_from_the_centre() {
    // Each face of a cube subtends a sixth of the sphere, by symmetry.
    let v = DVec3::new;
    let faces: [(DVec3, DVec3, DVec3); 6] = [
        (v(1.0, -1.0, -1.0), v(0.0, 2.0, 0.0), v(0.0, 0.0, 2.0)),
        (v(-1.0, -1.0, -1.0), v(0.0, 0.0, 2.0), v(0.0, 2.0, 0.0)),
        (v(-1.0, 1.0, -1.0), v(0.0, 0.0, 2.0), v(2.0, 0.0, 0.0)),
        (v(-1.0, -1.0, -1.0), v(2.0, 0.0, 0.0), v(0.0, 0.0, 2.0)),
        (v(-1.0, -1.0, 1.0), v(2.0, 0.0, 0.0), v(0.0, 2.0, 0.0)),
        (v(-1.0, -1.0, -1.0), v(0.0, 2.0, 0.0), v(2.0, 0.0, 0.0)),
    ];
    let mut total = 0.0f64;
    for (corner, e0, e1) in faces {
        let omega = parallelogram_seen_from(DVec3::ZERO, corner, e0, e1);
        // Two triangles, each ~20 roundings on values ≤ 8 feeding an atan2 ≤ 2π: 16 EPS64
        // relative to the face's 2π/3.
        assert!(
            (omega - 4.0 * PI64 / 6.0).abs() <= 16.0 * EPS64 * 4.0 * PI64 / 6.0,
            "face {omega}"
        );
        total += omega;
    }
    assert!((total - 4.0 * PI64).abs() <= 16.0 * EPS64 * 4.0 * PI64);
    // The deprecated f32 spelling is the same function rounded once at each end.
    #[allow(deprecated)]
    let old = parallelogram_from_point(
        Vec3::ZERO,
        faces[0].0.as_vec3(),
        faces[0].1.as_vec3(),
        faces[0].2.as_vec3(),
    );
    assert_eq!(old, (4.0 * PI64 / 6.0) as f32);
    // Seen from just inside the corner (−1, −1, −1), the three faces that do not touch
    // it (x = +1, y = +1, z = +1) fill the octant (+x, +y, +z): π/2 in the limit. At
    // 1e-3 from the corner each face's edges are seen 1e-3/2 rad off: O(1e-3) deficit.
    let p = DVec3::splat(-1.0 + 1e-3);
    let far: f64 = [faces[0], faces[2], faces[4]]
        .iter()
        .map(|&(c, e0, e1)| parallelogram_seen_from(p, c, e0, e1))
        .sum();
    assert!((far - PI64 / 2.0).abs() < 1e-2, "{far}");
}

/// Whether unit direction `d` lies in the spherical triangle `a b c` (same side of all
/// three great circles).
fn inside(d: DVec3, a: DVec3, b: DVec3, c: DVec3) -> bool {
    let s = a.dot(b.cross(c)).signum();
    s * d.dot(a.cross(b)) > 0.0 && s * d.dot(b.cross(c)) > 0.0 && s * d.dot(c.cross(a)) > 0.0
}

#[test]
fn random_triangles_against_a_monte_carlo_count() {
    // 20 random triangles (some large: Ω up to 2π), each against the fraction of N
    // uniform directions that fall inside. The count is binomial: σ_Ω = 4π √(p(1−p)/N).
    // 5σ is exceeded with probability 5.7e-7 per triangle, 1.1e-5 for all 20: a correct
    // formula passes with certainty. A wrong one (e.g. the plain atan of the quotient,
    // which loses the quadrant for Ω > π) is off by π on large triangles, ≫ 5σ ≈ 0.02.
    let mut rng = common::rng(31);
    const N: usize = 400_000;
    for _ in 0..20 {
        let v: Vec<Vec3> = (0..3)
            .map(|_| common::unit_from(rng.random(), rng.random()))
            .collect();
        let (a, b, c) = (v[0], v[1], v[2]);
        let omega = spherical_triangle(a, b, c);
        assert!(omega.is_finite());
        let (ad, bd, cd) = (a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
        let mut hits = 0usize;
        for _ in 0..N {
            let z = 1.0 - 2.0 * rng.random::<f64>();
            let phi = 2.0 * PI64 * rng.random::<f64>();
            let r = (1.0 - z * z).max(0.0).sqrt();
            if inside(DVec3::new(r * phi.cos(), r * phi.sin(), z), ad, bd, cd) {
                hits += 1;
            }
        }
        let p = hits as f64 / N as f64;
        let estimate = 4.0 * PI64 * p;
        let sigma = 4.0 * PI64 * (p * (1.0 - p) / N as f64).sqrt().max(1.0 / N as f64);
        assert!(
            (omega as f64 - estimate).abs() <= 5.0 * sigma,
            "Ω = {omega}, Monte Carlo {estimate} ± {sigma}"
        );
    }
}

#[test]
fn triangle_seen_from_agrees_with_unit_form_and_keeps_small_triangles() {
    let mut rng = common::rng(32);
    for _ in 0..10_000 {
        let p = Vec3::new(rng.random(), rng.random(), rng.random()) * 4.0 - 2.0;
        let v: Vec<Vec3> = (0..3)
            .map(|_| Vec3::new(rng.random(), rng.random(), rng.random()) * 4.0 - 2.0)
            .collect();
        let general = triangle_seen_from(
            p.as_dvec3(),
            v[0].as_dvec3(),
            v[1].as_dvec3(),
            v[2].as_dvec3(),
        );
        let unit = spherical_triangle(
            (v[0] - p).normalize(),
            (v[1] - p).normalize(),
            (v[2] - p).normalize(),
        );
        assert!(general.is_finite() && unit.is_finite());
        // The same formula up to normalisation, which moves each f32 vertex direction by
        // ≤ 2 EPS (the differences v − p round too: ≤ 1 EPS more): the numerator and
        // denominator of atan2(y, x) move by ≤ 18 EPS each, and atan2 has gradient
        // 1/√(x² + y²); Ω = 2 atan2. (x² + y² → 0 only for triangles that degenerate onto
        // a great circle, where Ω jumps from 0 to 2π.) The f64 side adds nothing at f32's
        // scale.
        let (a, b, c) = (
            (v[0] - p).normalize(),
            (v[1] - p).normalize(),
            (v[2] - p).normalize(),
        );
        let hyp = a
            .dot(b.cross(c))
            .hypot(1.0 + a.dot(b) + b.dot(c) + c.dot(a));
        let tol = (2.0 * 2.0 * 18.0 * EPS / hyp + 4.0 * EPS * 2.0 * PI) as f64;
        assert!((general - unit as f64).abs() <= tol, "{general} vs {unit}");
    }
    // A 1 mm triangle 1 km away on the z axis: Ω → A / d² = 5e-7 / 1e6 = 5e-13 sr, off by
    // O((size/d)²) = 10⁻¹². The f32 unit form's determinant does not cancel on the axis:
    // b × c = (−1, −1, 1e-6) up to one rounding per component and a · (b × c) = 1000 ·
    // 1e-6, a handful of roundings: 8 EPS relative. (Off-axis, the f32 coordinates
    // themselves — spaced 6e-5 at 1000 — could not place a 1 mm triangle to better than
    // a few per cent.)
    let (a, b, c) = (
        Vec3::new(0.0, 0.0, 1000.0),
        Vec3::new(1e-3, 0.0, 1000.0),
        Vec3::new(0.0, 1e-3, 1000.0),
    );
    let leg = 1e-3f32 as f64; // the f32 legs: 1e-3 · (1 + 4.7·10⁻⁸)
    let reference = 0.5 * leg * leg / 1e6;
    let general = triangle_seen_from(DVec3::ZERO, a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
    let unit = spherical_triangle(a.normalize(), b.normalize(), c.normalize()) as f64;
    // The f64 form: the f32 vertices are exact in f64, their edges too; a few roundings
    // of the edges' cross product and the dot with a (16 EPS64) besides the limit's 10⁻¹².
    assert!(
        ((general - reference) / reference).abs() <= 1e-12 + 16.0 * EPS64,
        "{general} vs {reference}"
    );
    assert!(
        ((unit - reference) / reference).abs() <= 8.0 * EPS as f64,
        "{unit} vs {reference}"
    );
    // Off-axis, where f32 coordinates could not place it, f64 does: the same 1 mm
    // triangle 1 km away in a direction (1, 1, 1)/√3, against the small-triangle limit
    // A / d² (face on). The limit is off by O((size/d)²) = 10⁻¹²; the f64 vertices,
    // spaced 1.1·10⁻¹³ at 577, place the 1 mm legs to 1.1·10⁻¹⁰ relative, which moves Ω
    // by a few 10⁻¹⁰: 10⁻⁸ leaves a factor 30. (In f32 the spacing is 6·10⁻⁵: 6 %. With
    // a · (b × c) formed from the long vectors, b × c cancels: 1.4·10⁻⁵ off, tried.)
    let (n, d) = (DVec3::ONE.normalize(), 1000.0);
    let (t, s) = (
        n.cross(DVec3::Z).normalize(),
        n.cross(n.cross(DVec3::Z)).normalize(),
    );
    let centre = n * d;
    let omega = triangle_seen_from(DVec3::ZERO, centre, centre + 1e-3 * t, centre + 1e-3 * s);
    let limit = 0.5e-6 / (d * d);
    assert!(((omega - limit) / limit).abs() < 1e-8, "{omega} vs {limit}");
}

#[test]
fn far_spheres_keep_their_digits() {
    // Reference: Ω = 2π (1 − √(1 − s²)) with s = r/d, by the series π s² (1 + s²/4 + s⁴/8)
    // in f64 (truncation ≤ 5π s⁸/64, relative ≤ s⁶ < 1e-18 for s ≤ 1e-3).
    for &(r, d) in &[
        (1.0f32, 1e3f32),
        (1.0, 1e4),
        (1.0, 1e6),
        (1e-3, 1.0),
        (1e-6, 10.0),
        (2.0, 3e5),
    ] {
        let omega = sphere_seen_from(DVec3::ZERO, DVec3::new(0.0, 0.0, d as f64), r as f64);
        let s = r as f64 / d as f64;
        let s2 = s * s;
        let reference = PI64 * s2 * (1.0 + s2 / 4.0 + s2 * s2 / 8.0);
        assert!(omega.is_finite() && omega > 0.0);
        // r/d, its square, a square root and a division: ≤ 8 roundings, 8 EPS64 relative;
        // 16 EPS64 leaves a factor 2.
        let rel = (omega - reference).abs() / reference;
        assert!(
            rel <= 16.0 * EPS64,
            "r {r}, d {d}: {omega} vs {reference} (rel {rel:e})"
        );
        // The naive f32 formula loses everything: f32 spacing below 1 is 2⁻²⁴, so 1 − s²
        // rounds to 1 for s² < 2⁻²⁵, i.e. s < 2^−12.5 = 1.726e-4 (the `solid_angle` example
        // finds that edge by walking the f32s). 1.7e-4 keeps clear of the rounding of s.
        let naive = 2.0 * PI * (1.0 - (1.0 - (r / d) * (r / d)).sqrt());
        if s < 1.7e-4 {
            assert_eq!(naive, 0.0, "the cancellation this formula avoids");
        }
    }
    // Near spheres against the direct f64 formula (no cancellation there).
    for &d in &[1.001f32, 1.5, 2.0, 10.0] {
        let omega = sphere_seen_from(DVec3::new(d as f64, 0.0, 0.0), DVec3::ZERO, 1.0);
        let s = 1.0 / d as f64;
        let reference = 2.0 * PI64 * (1.0 - (1.0 - s * s).sqrt());
        // The reference cancels: 1 − √(1 − s²) ≥ 0.005 for d ≤ 10, so the rounding of the
        // square root (½ EPS64 absolute) is ≤ 100 EPS64 of it: 1024 EPS64 covers that
        // and our 16.
        assert!((omega - reference).abs() / reference <= 1024.0 * EPS64);
    }
}

#[test]
fn d_omega_is_sin_theta_d_theta_d_phi() {
    // Midpoint rule for ∫₀²ᵖ ∫₀ᵖ sin θ dθ dφ. Error bound of the composite midpoint rule
    // in θ: (b − a) h² max|f''| / 24 = π h² / 24 (|sin''| ≤ 1), times 2π for φ (exact:
    // the integrand does not depend on φ).
    let n = 1000;
    let h = PI64 / n as f64;
    let integral: f64 = 2.0
        * PI64
        * (0..n)
            .map(|i| ((i as f64 + 0.5) * h).sin() * h)
            .sum::<f64>();
    let bound = 2.0 * PI64 * PI64 * h * h / 24.0;
    assert!(
        (integral - 4.0 * PI64).abs() <= bound,
        "{integral} vs 4π (bound {bound:e})"
    );
    // Without the Jacobian sin θ, the "area" of the sphere would be 2π² ≈ 19.7, not 4π.
    let wrong: f64 = 2.0 * PI64 * (0..n).map(|_| h).sum::<f64>();
    assert!((wrong - 2.0 * PI64 * PI64).abs() < 1e-9 && (wrong - 4.0 * PI64).abs() > 7.0);
    // A cap by quadrature against cap(): θ ∈ [0, θmax].
    for theta_max in [0.1f64, 1.0, 2.0] {
        let h = theta_max / n as f64;
        let q: f64 = 2.0
            * PI64
            * (0..n)
                .map(|i| ((i as f64 + 0.5) * h).sin() * h)
                .sum::<f64>();
        let bound = 2.0 * PI64 * theta_max * h * h / 24.0 + 8.0 * EPS as f64 * 4.0 * PI64;
        assert!((q - cap(theta_max.cos() as f32) as f64).abs() <= bound);
    }
}

#[test]
fn area_and_solid_angle_densities_convert() {
    // A uniform density over a small square light of area A = 1e-2 at distance 5 facing
    // the receiver: p_A = 1/A; in solid angle it is ≈ 1/Ω with Ω ≈ A cos/d².
    let (area, d, cos) = (1e-2f32, 5.0f32, 0.8f32);
    let p_omega = pdf_area_to_solid_angle(1.0 / area, d, cos);
    let omega = area * cos / (d * d);
    assert!((p_omega * omega - 1.0).abs() <= 8.0 * EPS);
    let back = pdf_solid_angle_to_area(p_omega, d, cos);
    assert!((back * area - 1.0).abs() <= 8.0 * EPS);
    // The exact solid angle of a 0.1 × 0.1 square at distance 5 on axis (cos = 1)
    // matches the small-patch approximation to O((side/d)²) = 4e-4 relative.
    let exact = parallelogram_seen_from(
        DVec3::ZERO,
        DVec3::new(-0.05, -0.05, 5.0),
        DVec3::new(0.1, 0.0, 0.0),
        DVec3::new(0.0, 0.1, 0.0),
    );
    let approx = 1e-2 / 25.0;
    assert!(
        ((exact - approx) / approx).abs() < 1e-3,
        "{exact} vs {approx}"
    );
}
