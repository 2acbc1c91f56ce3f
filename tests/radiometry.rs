//! §1.3 — radiometry: every closed form against direct numerical integration of
//! radiance × cos θ over solid angle, E = ∫ L cos θ dω.

mod common;

use std::f64::consts::PI;

use pathmath::radiometry::*;

/// ∫ L max(0, ω · n) dω over the cone of half-angle α around +z, with the normal n
/// tilted by θ from +z in the xz-plane: composite midpoint rule in (β, ψ), the cone's own
/// polar coordinates, with dω = sin β dβ dψ. Returns the integral and its error bound.
fn cone_irradiance_quadrature(l: f64, alpha: f64, cos_theta: f64, steps: usize) -> (f64, f64) {
    let sin_theta = (1.0 - cos_theta * cos_theta).sqrt();
    let (hb, hp) = (alpha / steps as f64, 2.0 * PI / steps as f64);
    let mut sum = 0.0;
    for i in 0..steps {
        let beta = (i as f64 + 0.5) * hb;
        let (sb, cb) = beta.sin_cos();
        for j in 0..steps {
            let psi = (j as f64 + 0.5) * hp;
            let cos_n = cb * cos_theta + sb * psi.cos() * sin_theta;
            sum += l * cos_n.max(0.0) * sb;
        }
    }
    let integral = sum * hb * hp;
    // Error bound. Where the integrand f = L max(0, cos_n) sin β is smooth, the midpoint
    // rule errs by ≤ area · (hb² max|f_ββ| + hp² max|f_ψψ|) / 24, with |f_ββ| ≤ 4L
    // (second derivative of a product of sines and cosines) and |f_ψψ| ≤ L sin²α (ψ enters
    // only through sin β cos ψ sin θ, times sin β). Across the horizon f has a kink: its
    // derivative jumps by J ≤ L sin α in β and in ψ. A cell of widths (h, h_o) crossed by
    // the kink errs by ≤ J h² h_o / 8 (the 1-D midpoint error of a kink, integrated over
    // the other width), and the horizon crosses at most 2·steps cells.
    // Doubled for safety against the constants.
    let area = alpha * 2.0 * PI;
    let sin_a = alpha.sin();
    let smooth = area * (hb * hb * 4.0 * l + hp * hp * l * sin_a * sin_a) / 24.0;
    let kink = l * sin_a * (hb * hb * hp + hp * hp * hb) / 8.0 * 2.0 * steps as f64;
    (integral, 2.0 * (smooth + kink))
}

#[test]
fn uniform_hemisphere_and_cap() {
    // Uniform L over the hemisphere: α = π/2 around the normal itself.
    let (q, bound) = cone_irradiance_quadrature(1.0, PI / 2.0, 1.0, 800);
    let e = irradiance_uniform_hemisphere(1.0) as f64;
    assert!(
        (q - e).abs() <= bound + 1e-6,
        "πL: {e} vs quadrature {q} ± {bound:e}"
    );
    assert!(
        (q - 2.0 * PI).abs() > 1.0,
        "the missing factor: ∫cos dω is π, not 2π"
    );
    for alpha in [0.05f64, 0.5, 1.2] {
        let (q, bound) = cone_irradiance_quadrature(2.5, alpha, 1.0, 800);
        let e = irradiance_uniform_cap(2.5, (alpha.sin() * alpha.sin()) as f32) as f64;
        // + the f32 result's rounding, ≤ 4 EPS relative.
        let tol = bound + 4.0 * f32::EPSILON as f64 * e;
        assert!((q - e).abs() <= tol, "cap α={alpha}: {e} vs {q} ± {tol:e}");
    }
}

#[test]
fn sphere_irradiance_matches_quadrature() {
    // Every regime: fully above the horizon, straddling it, and fully below; small,
    // medium and large spheres (sin α = r/d from 0.05 to 0.95).
    for &(r, d) in &[(1.0f32, 20.0f32), (1.0, 3.0), (1.0, 1.5), (0.95, 1.0)] {
        let alpha = (r as f64 / d as f64).asin();
        for k in 0..=36 {
            let theta = PI * k as f64 / 36.0;
            let cos_t = theta.cos();
            let e = irradiance_sphere(3.0, r, d, cos_t as f32) as f64;
            assert!(e.is_finite() && e >= 0.0, "E = {e}");
            let (q, bound) = cone_irradiance_quadrature(3.0, alpha, (cos_t as f32) as f64, 600);
            // + f32 rounding of the result (the formula runs in f64): 2 EPS relative,
            // + the input cos θ rounded to f32 (≤ EPS/2) times |dE/dcos θ| ≤ π L.
            let tol = bound + 2.0 * f32::EPSILON as f64 * e + f32::EPSILON as f64 * PI * 3.0;
            assert!(
                (q - e).abs() <= tol,
                "r {r}, d {d}, θ {:.1}°: closed form {e}, quadrature {q} ± {tol:e}",
                theta.to_degrees()
            );
        }
    }
}

#[test]
fn small_spheres_obey_the_inverse_square_law() {
    // E = π r² L cos θ / d² (1 + O(r²/d²)): for r/d = 1e-3 the relative difference is
    // ~1e-6, below f32 resolution of the two results (~4 EPS = 5e-7) plus that term.
    // From cos θ = 1/8 up: at cos θ = 0 half the sphere is above the horizon and E > 0,
    // which a point source cannot reproduce.
    for k in 1..=8 {
        let cos_t = k as f32 / 8.0;
        let e = irradiance_sphere(2.0, 0.01, 10.0, cos_t);
        let e_point = irradiance_point(sphere_intensity(2.0, 0.01), 10.0, cos_t);
        let tol = (1e-6 + 8.0 * f32::EPSILON) * e_point + f32::MIN_POSITIVE;
        assert!((e - e_point).abs() <= tol, "cos {cos_t}: {e} vs {e_point}");
    }
    // Doubling the distance quarters the irradiance.
    let e1 = irradiance_point(1.0, 1.0, 1.0);
    let e2 = irradiance_point(1.0, 2.0, 1.0);
    assert_eq!(e1, 4.0 * e2);
}

#[test]
fn lambertian_flux_by_integration() {
    // Φ = ∫_A ∫_hemisphere L cos θ dω dA = π A L: the hemisphere integral is the quadrature
    // above; the area integral of a constant is exact.
    let (q, bound) = cone_irradiance_quadrature(4.0, PI / 2.0, 1.0, 800);
    let area = 0.5f32;
    let flux = flux_lambertian(4.0, area) as f64;
    assert!(
        (q * area as f64 - flux).abs() <= bound * area as f64 + 4.0 * f32::EPSILON as f64 * flux
    );
    let l = radiance_lambertian(flux as f32, area);
    assert!((l - 4.0).abs() <= 8.0 * f32::EPSILON * 4.0);
    // A sphere's flux: 4π × its intensity = π × (4π r²) × L.
    let (rad, r) = (2.0f32, 0.3f32);
    let by_intensity = 4.0 * std::f32::consts::PI * sphere_intensity(rad, r);
    let by_area = flux_lambertian(rad, 4.0 * std::f32::consts::PI * r * r);
    assert!((by_intensity - by_area).abs() <= 8.0 * f32::EPSILON * by_area);
}

/// E = L ∫_A max(0, n·ω) |cos θ_l| / d² dA over the parallelogram `corner + s e0 + t e1`,
/// by the midpoint rule on an `m × m` grid in f64.
fn polygon_irradiance_quadrature(
    l: f64,
    p: [f64; 3],
    n: [f64; 3],
    corner: [f64; 3],
    e0: [f64; 3],
    e1: [f64; 3],
    m: usize,
) -> f64 {
    let v = |a: [f64; 3]| glam::DVec3::from_array(a);
    let (p, n, corner, e0, e1) = (v(p), v(n), v(corner), v(e0), v(e1));
    let normal = e0.cross(e1);
    let area = normal.length();
    let nl = normal / area;
    let mut sum = 0.0;
    for i in 0..m {
        for j in 0..m {
            let q =
                corner + e0 * ((i as f64 + 0.5) / m as f64) + e1 * ((j as f64 + 0.5) / m as f64);
            let d = q - p;
            let d2 = d.length_squared();
            let w = d / d2.sqrt();
            sum += n.dot(w).max(0.0) * nl.dot(w).abs() / d2;
        }
    }
    l * sum * area / (m * m) as f64
}

/// Lambert's polygon formula against direct integration over the light's area, for quads
/// above, straddling and below the receiver's horizon, near and far, tilted both ways.
/// The midpoint rule is second order here (the integrand is smooth on the quad, and the
/// horizon, where it has a kink, crosses O(m) cells each erring by O(h³)): the error of
/// the fine grid is ≈ |I₂ₘ − Iₘ| / 3, so 2 |I₂ₘ − Iₘ| bounds it with room; plus the f32
/// result's rounding (4 EPS relative) and the inputs' (vertices rounded to f32: 1e-6
/// relative in each distance, ×2 for d², ×4 with margin). A version that forgets the
/// horizon edges of a clipped quad is off by far more (checked below).
#[test]
fn polygon_irradiance_matches_quadrature() {
    let cases: [([f64; 3], [f64; 3], [f64; 3], [f64; 3]); 7] = [
        // (receiver normal, corner, e0, e1), receiver at the origin
        (
            [0.0, 1.0, 0.0],
            [-0.5, 1.0, -0.3],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 0.6],
        ), // overhead
        (
            [0.0, 1.0, 0.0],
            [2.0, 0.3, -0.5],
            [0.5, 0.0, 0.0],
            [0.0, 0.4, 1.0],
        ), // low, tilted
        (
            [0.0, 1.0, 0.0],
            [0.5, -0.5, -0.5],
            [0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0],
        ), // straddling, wall (walk starts below)
        (
            [0.0, 1.0, 0.0],
            [0.5, 0.5, -0.5],
            [0.0, 0.0, 1.0],
            [0.0, -1.0, 0.0],
        ), // the same wall, walk starts above
        (
            [0.6, 0.8, 0.0],
            [-1.0, -0.2, 0.3],
            [0.7, 0.5, 0.0],
            [0.0, 0.3, 0.8],
        ), // straddling, tilted receiver
        (
            [0.0, 1.0, 0.0],
            [-0.1, 0.02, -0.1],
            [0.2, 0.0, 0.0],
            [0.0, 0.0, 0.2],
        ), // 2 cm above: nearly a hemisphere's worth
        (
            [0.0, -1.0, 0.0],
            [-0.5, 1.0, -0.3],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 0.6],
        ), // below the horizon: 0
    ];
    let mut clipped_seen = 0;
    for (k, &(n, corner, e0, e1)) in cases.iter().enumerate() {
        let f = |a: [f64; 3]| glam::Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32);
        let c = f(corner);
        let (a, b) = (f(e0), f(e1));
        let verts = [c, c + a, c + a + b, c + b];
        let e = irradiance_polygon(3.0, glam::Vec3::ZERO, f(n), &verts) as f64;
        assert!(e.is_finite() && e >= 0.0, "case {k}: E = {e}");
        let coarse = polygon_irradiance_quadrature(3.0, [0.0; 3], n, corner, e0, e1, 1000);
        let fine = polygon_irradiance_quadrature(3.0, [0.0; 3], n, corner, e0, e1, 2000);
        let tol = 2.0 * (fine - coarse).abs() + (4.0 * f32::EPSILON as f64 + 4e-6) * fine + 1e-12;
        assert!(
            (e - fine).abs() <= tol,
            "case {k}: Lambert {e}, quadrature {fine} ± {tol:e}"
        );
        // The three straddling quads: Lambert's sum over the unclipped edges (the formula
        // used without clipping) is far off — the horizon handling is what the test sees.
        if (2..=4).contains(&k) {
            let nd = glam::DVec3::from_array(n);
            let naive: f64 = (0..4)
                .map(|i| {
                    let (a, b) = (verts[i].as_dvec3(), verts[(i + 1) % 4].as_dvec3());
                    let c = a.cross(b);
                    c.length().atan2(a.dot(b)) * c.dot(nd) / c.length()
                })
                .sum::<f64>()
                .abs()
                * 1.5;
            assert!(
                (naive - fine).abs() > 10.0 * tol,
                "case {k}: unclipped {naive} vs {fine}: the case does not test clipping"
            );
            clipped_seen += 1;
        }
    }
    assert_eq!(clipped_seen, 3);
}
