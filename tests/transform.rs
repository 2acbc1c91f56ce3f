//! §1.2 — homogeneous transforms: points move, vectors don't translate, normals use the
//! inverse transpose — and would break if they were transformed like vectors.

mod common;

use common::{EPS, proptest_config, unit_vector};
use glam::{Mat4, Vec3, Vec4};
use pathmath::transform::Transform;
use proptest::prelude::*;
use proptest::strategy::ValueTree;

/// A random invertible affine transform: rotation · shear · non-uniform scale ·
/// rotation, then a translation, built by composition so its inverse is exact up to
/// rounding. Scales in [0.2, 5] and shears in [−1, 1] keep the condition number
/// below ~100.
fn affine() -> impl Strategy<Value = Transform> {
    (
        unit_vector(),
        -3.2f32..3.2,
        (0.2f32..5.0, 0.2f32..5.0, 0.2f32..5.0),
        (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0),
        unit_vector(),
        -3.2f32..3.2,
        (-10.0f32..10.0, -10.0f32..10.0, -10.0f32..10.0),
    )
        .prop_map(|(a1, r1, s, sh, a2, r2, d)| {
            let shear = Mat4::from_cols(
                Vec4::new(1.0, sh.0, sh.1, 0.0),
                Vec4::new(0.0, 1.0, sh.2, 0.0),
                Vec4::new(0.0, 0.0, 1.0, 0.0),
                Vec4::W,
            );
            Transform::translate(Vec3::new(d.0, d.1, d.2))
                * Transform::rotate(a1, r1)
                * Transform::from_matrix(shear).unwrap()
                * Transform::scale(Vec3::new(s.0, s.1, s.2))
                * Transform::rotate(a2, r2)
        })
}

/// Frobenius-norm condition number ‖M‖ ‖M⁻¹‖ of the linear (3×3) part, ≥ the 2-norm one.
fn condition(t: &Transform) -> f32 {
    let norm = |m: Mat4| {
        glam::Mat3::from_mat4(m)
            .to_cols_array()
            .iter()
            .map(|x| x * x)
            .sum::<f32>()
            .sqrt()
    };
    norm(t.matrix()) * norm(t.inverse_matrix())
}

/// A unit tangent perpendicular to `n` (any direction in the tangent plane).
fn tangent_of(n: Vec3, helper: Vec3) -> Option<Vec3> {
    let t = n.cross(helper);
    (t.length() > 1e-2).then(|| t.normalize())
}

/// |cos| of the angle between the transformed normal and the transformed tangent, in f64.
fn cos_angle(a: Vec3, b: Vec3) -> f64 {
    let (a, b) = (a.as_dvec3(), b.as_dvec3());
    (a.dot(b) / (a.length() * b.length())).abs()
}

proptest! {
    #![proptest_config(proptest_config(4000))]

    #[test]
    fn normals_stay_perpendicular_under_scale_and_shear(
        m in affine(), n in unit_vector(), helper in unit_vector(),
    ) {
        let Some(t) = tangent_of(n, helper) else { return Ok(()) };
        let (n2, t2) = (m.normal(n), m.vector(t));
        prop_assert!(n2.is_finite() && t2.is_finite());
        // n'·t' = nᵀ M⁻¹ M t = 0 exactly. In f32 each product M t, M⁻ᵀ n rounds with
        // relative error ≤ 3 EPS of ‖M‖|t| resp. ‖M⁻¹‖|n|; relative to |n'||t'| (each ≥
        // its input over the other matrix's norm) that is ≤ 6 EPS κ; the composed inverse
        // adds a few EPS κ more. 16 EPS κ bounds the cosine.
        let tol = 16.0 * EPS * condition(&m);
        let c = cos_angle(n2, t2);
        prop_assert!(c <= tol as f64, "cos = {c}, tol = {tol}");
    }

    #[test]
    fn rotations_move_normals_like_vectors(axis in unit_vector(), angle in -7.0f32..7.0, n in unit_vector()) {
        // For a rotation R, (R⁻¹)ᵀ = R: both ways agree to rounding (a few EPS of a unit
        // vector through the rotation matrix and its transpose): 8 EPS per component.
        let r = Transform::rotate(axis, angle);
        prop_assert!((r.normal(n) - r.vector(n)).abs().max_element() <= 8.0 * EPS);
    }

    #[test]
    fn composition_and_inverse(a in affine(), b in affine(), p in unit_vector(), s in 0.0f32..10.0) {
        let p = p * s;
        let ab = a * b;
        let direct = ab.point(p);
        let nested = a.point(b.point(p));
        let back = ab.inverse().point(direct);
        prop_assert!(direct.is_finite() && back.is_finite());
        // Points reach |p| ≲ 10 + 10 + 5·5·10 (translations and scales): rounding is
        // relative to the magnitudes that pass through, ‖M‖ (|p| + 1) for each matrix
        // applied, times the condition numbers for the round trip.
        let scale = (1.0 + p.length()) * (1.0 + a.matrix().abs().to_cols_array().iter().sum::<f32>())
            * (1.0 + b.matrix().abs().to_cols_array().iter().sum::<f32>());
        prop_assert!((direct - nested).length() <= 16.0 * EPS * scale);
        prop_assert!((back - p).length() <= 16.0 * EPS * scale * condition(&ab), "{back} vs {p}");
    }
}

#[test]
fn translation_moves_points_only() {
    let t = Transform::translate(Vec3::new(1.0, -2.0, 3.0));
    let v = Vec3::new(0.3, 0.4, 0.5);
    assert_eq!(t.point(v), Vec3::new(1.3, -1.6, 3.5));
    assert_eq!(t.vector(v), v);
    assert_eq!(t.normal(v), v);
    assert_eq!(t.inverse().point(t.point(Vec3::ZERO)), Vec3::ZERO);
}

#[test]
fn normals_transformed_as_vectors_break() {
    // The same check as the property test above, with the normal moved like a vector:
    // for most transforms and tangents the result is visibly not perpendicular. Over
    // 10⁴ random cases count those off by more than 100× the inverse-transpose's bound.
    let mut runner = proptest::test_runner::TestRunner::new(proptest_config(1));
    let strategy = (affine(), unit_vector(), unit_vector());
    let (mut broken, mut total) = (0, 0);
    for _ in 0..10_000 {
        let (m, n, helper) = strategy.new_tree(&mut runner).unwrap().current();
        let Some(t) = tangent_of(n, helper) else {
            continue;
        };
        total += 1;
        let tol = 16.0 * EPS * condition(&m);
        let good = cos_angle(m.normal(n), m.vector(t));
        let bad = cos_angle(m.vector(n), m.vector(t));
        assert!(good <= tol as f64);
        if bad > 100.0 * tol as f64 {
            broken += 1;
        }
    }
    // With scales spread over [0.2, 5] and shears up to 1, only tangents along special
    // directions escape; measured: ~99 % are broken. Require the large majority.
    println!("normal-as-vector broken in {broken} of {total} cases");
    assert!(broken as f64 > 0.9 * total as f64, "{broken} of {total}");

    // The concrete case of the docs: a sphere squashed into an ellipsoid.
    let m = Transform::scale(Vec3::new(1.0, 0.25, 1.0));
    let n = Vec3::new(1.0, 1.0, 0.0).normalize();
    let t = Vec3::new(-1.0, 1.0, 0.0).normalize();
    assert!(cos_angle(m.normal(n), m.vector(t)) < 1e-6);
    assert!(cos_angle(m.vector(n), m.vector(t)) > 0.8);
}

#[test]
fn projective_points_divide_by_w() {
    // A perspective projection sends points on a ray from the origin to one image point.
    // OpenGL-style perspective (near 0.1, far 100): w' = −z.
    let (near, far) = (0.1f32, 100.0f32);
    let persp = Mat4::from_cols(
        Vec4::X,
        Vec4::Y,
        Vec4::new(0.0, 0.0, -(far + near) / (far - near), -1.0),
        Vec4::new(0.0, 0.0, -2.0 * far * near / (far - near), 0.0),
    );
    let proj = Transform::from_matrix(persp).unwrap();
    let a = proj.point(Vec3::new(1.0, 2.0, -5.0));
    let b = proj.point(Vec3::new(2.0, 4.0, -10.0));
    assert!(a.is_finite() && b.is_finite());
    // x/w and y/w agree; |x| ≤ 2, so a few EPS of rounding each: 8 EPS.
    assert!((a.x - b.x).abs() <= 8.0 * EPS && (a.y - b.y).abs() <= 8.0 * EPS);
}
