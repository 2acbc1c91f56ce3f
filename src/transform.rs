//! §1.2 — Homogeneous coordinates and transforms: points, vectors and normals.
//!
//! A 4×4 matrix `M` acts on homogeneous coordinates `(x, y, z, w)`: `w = 1` for
//! points, which translation moves, and `w = 0` for vectors (directions, offsets),
//! which it does not. Normals are not vectors in this sense: they are defined by being
//! perpendicular to every tangent, and keeping `n · t = 0` for all `t` under
//! `t' = M t` requires `n' = (M⁻¹)ᵀ n`, the **inverse transpose**. (Derivation:
//! `n'ᵀ t' = nᵀ M⁻¹ M t = nᵀ t = 0`.) For a rotation, `M⁻¹ = Mᵀ`, so `(M⁻¹)ᵀ = M` and
//! normals may be transformed like vectors; under non-uniform scale or shear they may
//! not.
//!
//! [`Transform`] stores `M` together with `M⁻¹`, so that normals and inverses cost a
//! matrix product, never an inversion.
//!
//! ```
//! use glam::Vec3;
//! use pathmath::transform::Transform;
//!
//! // Squash a unit sphere into an ellipsoid: scale y by 1/4.
//! let m = Transform::scale(Vec3::new(1.0, 0.25, 1.0));
//! let p = Vec3::new(1.0, 1.0, 0.0).normalize();        // on the sphere
//! let n = p;                                            // its normal
//! let tangent = Vec3::new(-1.0, 1.0, 0.0).normalize();  // ⟂ n, in the surface
//! let (n_good, n_bad, t) = (m.normal(n), m.vector(n), m.vector(tangent));
//! assert!(n_good.dot(t).abs() < 1e-6);                  // still perpendicular
//! assert!(n_bad.dot(t).abs() > 0.4);                    // a normal moved like a vector is not
//! ```

use core::fmt;
use core::ops::Mul;

#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use glam::{Mat3, Mat4, Vec3, Vec4};

/// An invertible affine or projective transform: the matrix `M` and its inverse.
///
/// ```
/// use pathmath::glam::Vec3;
/// use pathmath::transform::Transform;
///
/// // Under a non-uniform scale a tangent stays perpendicular to the normal only if the
/// // normal takes the inverse transpose.
/// let t = Transform::scale(Vec3::new(2.0, 1.0, 1.0));
/// let (tangent, normal) = (Vec3::new(1.0, 1.0, 0.0), Vec3::new(1.0, -1.0, 0.0));
/// // Exactly 0 in exact arithmetic; f32 rounding of the inverse transpose is ~10⁻⁷.
/// assert!(t.vector(tangent).dot(t.normal(normal)).abs() < 1e-6);
/// assert!(t.vector(tangent).dot(t.vector(normal)).abs() > 1.0); // the wrong rule
/// assert_eq!(t.point(Vec3::ONE), Vec3::new(2.0, 1.0, 1.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    m: Mat4,
    m_inv: Mat4,
}

/// The error of [`Transform::from_matrix`]: the matrix has no usable inverse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularMatrix {
    /// The determinant that was found (0, tiny, or non-finite).
    pub determinant: f32,
}

impl fmt::Display for SingularMatrix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "matrix is not invertible (determinant {})",
            self.determinant
        )
    }
}

impl core::error::Error for SingularMatrix {}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform {
        m: Mat4::IDENTITY,
        m_inv: Mat4::IDENTITY,
    };

    /// The transform with matrix `m`; its inverse is computed once here.
    ///
    /// # Errors
    ///
    /// [`SingularMatrix`] when `m` has a non-finite entry, or its determinant is zero,
    /// non-finite, or so small relative to its entries that the inverse is meaningless
    /// (`|det| ≤ 1e-12 · max|mᵢⱼ|⁴`: with f32's 7 digits an inverse of a matrix that
    /// close to singular has no correct digits).
    pub fn from_matrix(m: Mat4) -> Result<Transform, SingularMatrix> {
        let determinant = m.determinant();
        let scale = m.to_cols_array().iter().fold(0.0f32, |s, x| s.max(x.abs()));
        let tiny = 1e-12 * scale.powi(4);
        if !(m.is_finite() && determinant.is_finite() && determinant.abs() > tiny) {
            return Err(SingularMatrix { determinant });
        }
        let m_inv = m.inverse();
        if !m_inv.is_finite() {
            return Err(SingularMatrix { determinant });
        }
        Ok(Transform { m, m_inv })
    }

    /// Translation by `d`: moves points, leaves vectors and normals alone.
    #[must_use]
    pub fn translate(d: Vec3) -> Transform {
        Transform {
            m: Mat4::from_translation(d),
            m_inv: Mat4::from_translation(-d),
        }
    }

    /// Scale by `s` along the axes.
    ///
    /// # Panics
    ///
    /// If a component of `s` is zero or non-finite (the transform would not be
    /// invertible). Use [`Transform::from_matrix`] to get an error instead.
    #[must_use]
    pub fn scale(s: Vec3) -> Transform {
        assert!(
            s.is_finite() && s.x != 0.0 && s.y != 0.0 && s.z != 0.0,
            "Transform::scale: every factor must be finite and non-zero, got {s}"
        );
        Transform {
            m: Mat4::from_scale(s),
            m_inv: Mat4::from_scale(s.recip()),
        }
    }

    /// Rotation by `angle` radians about the unit `axis` (right-handed).
    ///
    /// # Preconditions
    ///
    /// `axis` is unit length (`debug_assert!`ed by glam in tests).
    #[must_use]
    pub fn rotate(axis: Vec3, angle: f32) -> Transform {
        let r = Mat4::from_axis_angle(axis, angle);
        Transform {
            m: r,
            m_inv: r.transpose(),
        }
    }

    /// The matrix `M`.
    #[must_use]
    pub fn matrix(&self) -> Mat4 {
        self.m
    }

    /// The matrix `M⁻¹`.
    #[must_use]
    pub fn inverse_matrix(&self) -> Mat4 {
        self.m_inv
    }

    /// The inverse transform: `M` and `M⁻¹` swapped, no arithmetic.
    #[must_use]
    pub fn inverse(&self) -> Transform {
        Transform {
            m: self.m_inv,
            m_inv: self.m,
        }
    }

    /// A point, `w = 1`: `M (p, 1)`, divided by the resulting `w` when it is not 1
    /// (projective transforms). A point that a projective transform sends to infinity
    /// (`w = 0`) comes back non-finite.
    #[must_use]
    pub fn point(&self, p: Vec3) -> Vec3 {
        let h = self.m * p.extend(1.0);
        if h.w == 1.0 {
            h.truncate()
        } else {
            h.truncate() / h.w
        }
    }

    /// A vector, `w = 0`: `M (v, 0)`; translation does not apply. Meaningful for affine
    /// transforms.
    #[must_use]
    pub fn vector(&self, v: Vec3) -> Vec3 {
        (self.m * Vec4::new(v.x, v.y, v.z, 0.0)).truncate()
    }

    /// A surface normal: `(M⁻¹)ᵀ n`, so that it stays perpendicular to every transformed
    /// tangent. The result is **not** normalised (non-uniform scale changes its
    /// length); normalise it when a unit normal is needed.
    #[must_use]
    pub fn normal(&self, n: Vec3) -> Vec3 {
        // (M⁻¹)ᵀ n using the upper-left 3×3 block: the normal has w = 0, and the
        // translation column of M⁻¹ becomes a row of (M⁻¹)ᵀ that meets w = 0.
        Mat3::from_mat4(self.m_inv).transpose() * n
    }

    /// Whether the transform swaps handedness (negative determinant of the 3×3 part):
    /// then cross products, triangle windings and the `t × b = n` of a frame flip.
    #[must_use]
    pub fn swaps_handedness(&self) -> bool {
        Mat3::from_mat4(self.m).determinant() < 0.0
    }
}

/// Composition: `(a * b).point(p) == a.point(b.point(p))` — `b` applies first.
impl Mul for Transform {
    type Output = Transform;
    fn mul(self, rhs: Transform) -> Transform {
        Transform {
            m: self.m * rhs.m,
            m_inv: rhs.m_inv * self.m_inv,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn singular_matrices_are_refused() {
        assert!(Transform::from_matrix(Mat4::ZERO).is_err());
        assert!(Transform::from_matrix(Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0))).is_err());
        let mut nan = Mat4::IDENTITY;
        nan.x_axis.x = f32::NAN;
        assert!(Transform::from_matrix(nan).is_err());
        assert!(Transform::from_matrix(Mat4::from_scale(Vec3::splat(1e-3))).is_ok());
    }

    #[test]
    #[should_panic(expected = "every factor must be finite and non-zero")]
    fn zero_scale_panics_clearly() {
        let _ = Transform::scale(Vec3::new(1.0, 0.0, 1.0));
    }

    #[test]
    fn mirror_swaps_handedness() {
        assert!(Transform::scale(Vec3::new(-1.0, 1.0, 1.0)).swaps_handedness());
        assert!(!Transform::rotate(Vec3::Z, 1.0).swaps_handedness());
    }
}
