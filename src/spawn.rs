//! §1.2 / §1.5 — Rays leaving surfaces: where a new ray starts so that it does not hit the
//! surface it leaves, and the shadow segment between two surface points (pbrt-v4's
//! `OffsetRayOrigin`, `SpawnRay` and `SpawnRayTo`, §6.8.6).
//!
//! # The problem
//!
//! A hit point is computed in floating point, so it is not on the surface: it is the true
//! point `p*` plus an error. A ray started at the computed point can find the surface
//! again at a tiny `t` ("shadow acne", "self-intersection"), and an epsilon on `t` fixes it
//! only for scenes of one scale. The error itself can be bounded instead, and the origin
//! moved just far enough.
//!
//! # Derivation of the offset
//!
//! Let the computed point `p` be within `e = (e_x, e_y, e_z)` of the true point in each
//! component: `p* ∈ [p − e, p + e]`. Seen along the unit normal `n`, that box reaches
//! `d = |n_x| e_x + |n_y| e_y + |n_z| e_z` from its centre (the largest `|(q − p)·n|` over
//! the box: a linear function is largest at a corner, and the corner with the signs of
//! `n` gives the sum). So the point `p + d n` is on the outer side of the plane through
//! the true point with normal `n`, whichever point of the box that is, and `p − d n` on the
//! inner side: `(p + d n − p*)·n = d + (p − p*)·n ≥ d − d = 0`.
//!
//! Adding `d n` to `p` in f32 rounds each component to nearest, which can take back part
//! of the offset. Rounding each component **away from `p`** instead (the next float up
//! where the offset is positive, down where negative) can only lengthen it: the origin
//! is then strictly on the side the ray leaves by. The new ray goes towards the side of
//! `w`: the offset is `+d n` if `w·n > 0`, `−d n` otherwise.
//!
//! What it assumes: `n` is the true surface's normal at `p*` (its own f32 rounding, ~10⁻⁷
//! rad, tilts the plane by that much, which over a distance `d` is `10⁻⁷ d`: far inside
//! the margin that rounding away adds), and the surface is flat on the scale of `d`
//! (curvature `1/r` adds `d²/(2r)`, ~10⁻¹⁴ of the scene for a sphere of radius r at
//! `d ≈ 10⁻⁷ r`). The error bound `e` is the caller's: [`rounding_error`] gives it for a
//! point computed exactly (in f64, say) and rounded to f32, the usual case when a
//! renderer intersects in f64; an f32 intersector has its own, larger bounds (pbrt-v4
//! derives them per shape).
//!
//! ```
//! use pathmath::spawn::{offset_ray_origin, rounding_error};
//! use pathmath::glam::{DVec3, Vec3};
//! // A point of the plane z = 0.3 far from the origin, computed exactly and rounded.
//! let exact = DVec3::new(1234.5678, -987.654321, 0.3);
//! let p = exact.as_vec3();
//! let o = offset_ray_origin(p, rounding_error(p), Vec3::Z, Vec3::new(0.0, 0.6, 0.8));
//! // The new origin is strictly above the true plane (checked in f64), by a hair.
//! let above = o.as_dvec3().z - 0.3;
//! assert!(above > 0.0 && above < 1e-4, "{above}");
//! // Going down, strictly below.
//! let o = offset_ray_origin(p, rounding_error(p), Vec3::Z, Vec3::new(0.0, 0.6, -0.8));
//! assert!(o.as_dvec3().z < 0.3);
//! ```

#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use glam::{DVec3, Vec3};

/// A ray: origin and direction (unit, as every function here hands it out).
/// [`crate::camera::Ray`] is this type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: Vec3,
    /// Unit direction.
    pub direction: Vec3,
}

impl Ray {
    /// The point at parameter `t`.
    #[must_use]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.direction
    }
}

/// A point of a surface as an intersector found it: rounded to f32, the bound on its
/// error per coordinate (what [`offset_ray_origin`] takes), the surface's unit outward
/// normal there, and which face the ray that found it met. [`crate::shape`]'s shapes
/// return it, and so do the lights' samples ([`crate::light::LiSample`]), so that a ray or
/// a shadow segment leaves either end by the same rule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The point, rounded to f32.
    pub point: Vec3,
    /// A bound on its error in each coordinate (finite, ≥ 0).
    pub error: Vec3,
    /// The unit normal there: a sphere's outward one, a quad's along `e0 × e1`.
    pub normal: Vec3,
    /// Whether the ray that found the point came from the side the normal points to
    /// (`direction · normal < 0`): the outside of a sphere, the `e0 × e1` side of a quad.
    pub front: bool,
}

impl SurfacePoint {
    /// The point `p`, computed in f64 to within a few ulps of `magnitude` (the largest
    /// coordinate magnitude it was computed from: the ray's origin and `t d`, the shape's
    /// coordinates), rounded to f32: its error is [`rounding_error`] plus `2⁻⁴⁴`
    /// (a margin of ~500 over f64's `2⁻⁵³`) of `magnitude`. `normal` is the f64 unit normal
    /// (rounded to f32, unit to its rounding) and `front` the face met.
    #[must_use]
    pub fn from_f64(p: DVec3, magnitude: f64, normal: DVec3, front: bool) -> SurfacePoint {
        let point = p.as_vec3();
        let computed = (magnitude * 2f64.powi(-44)) as f32;
        SurfacePoint {
            point,
            error: rounding_error(point) + computed,
            normal: normal.as_vec3(),
            front,
        }
    }

    /// The ray leaving the point in the unit direction `w`: [`spawn_ray`].
    #[inline]
    #[must_use]
    pub fn spawn_ray(&self, w: Vec3) -> Ray {
        spawn_ray(self.point, self.error, self.normal, w)
    }

    /// The shadow segment from this point to `to`, each end pushed off its own surface
    /// towards the other ([`offset_ray_origin`]): the origin, and the vector to the far
    /// end in f64 (the difference of two f32 points, exact), along which an f64
    /// intersector tests `t ∈ (0, SEGMENT_T_MAX)` ([`SEGMENT_T_MAX`]).
    #[inline]
    #[must_use]
    pub fn segment_to(&self, to: &SurfacePoint) -> (Vec3, DVec3) {
        let d = to.point - self.point;
        let from = offset_ray_origin(self.point, self.error, self.normal, d);
        let end = offset_ray_origin(to.point, to.error, to.normal, -d);
        (from, end.as_dvec3() - from.as_dvec3())
    }
}

/// How far along a shadow segment from [`SurfacePoint::segment_to`] an f64 intersector
/// looks for occluders: `1 − 2⁻³⁰` of the vector between the two pushed-off ends. Both
/// ends are off their surfaces, so a surface at an end is met at `t ≥ 1` in exact
/// arithmetic; [`crate::shape`]'s f64 intersections are good to `2⁻⁴⁰` of `t` (its tests
/// derive the bound), so `2⁻³⁰` keeps every such surface out with a margin of 1000 and
/// misses only an occluder within a billionth of the segment's length of its end.
pub const SEGMENT_T_MAX: f64 = 1.0 - 1.0 / (1u64 << 30) as f64;

/// The largest error of a point computed exactly and rounded to f32: half an ulp of each
/// component, `|p_i| · 2⁻²⁴` (and the smallest subnormal step near 0).
///
/// Only the rounding: a point computed in floating point first (an intersection in f64,
/// then rounded) also carries that computation's error, which the caller adds. Near a
/// coordinate plane it is all of it — a floor point at y = 0 rounds to f32 with no error
/// in y, but the f64 `o + t d` that found it is off by ~10⁻¹⁶ · |o|, and an origin
/// offset by this bound alone can stay below the floor (the path tracer's direct scenes
/// lost 15 % of their light that way).
#[inline]
#[must_use]
pub fn rounding_error(p: Vec3) -> Vec3 {
    (p.abs() * (f32::EPSILON / 2.0)).max(Vec3::splat(f32::MIN_POSITIVE))
}

/// `q` moved to the next f32 in the direction of `o`'s sign: up for `o > 0`, down for
/// `o < 0`, not at all for `o = ±0` (`q` finite). In the bits of a float, the next one
/// away from zero is `+1` and the next one towards it `−1`; from ±0 it is the smallest
/// subnormal of `o`'s sign. Selects rather than branches: the signs of a normal's
/// components are data, which a branch mispredicts.
#[inline]
fn step_towards(q: f32, o: f32) -> f32 {
    let (b, sign) = (q.to_bits(), o.to_bits() & 0x8000_0000);
    let away_from_zero = b & 0x8000_0000 == sign;
    let moved = if q == 0.0 {
        sign | 1
    } else if away_from_zero {
        b + 1
    } else {
        b - 1
    };
    if o == 0.0 { q } else { f32::from_bits(moved) }
}

/// The origin of a ray leaving the surface point `p` (within `error` of the true point in
/// each component) with unit normal `n` towards `w`: `p` moved along `±n` by
/// `|n|·error` to the side of `w`, each component rounded away from `p` (see the
/// [module](self) docs for the derivation). The origin is strictly on `w`'s side of the
/// plane through the true point with normal `n`.
///
/// # Preconditions
///
/// `n` unit length (`debug_assert!`ed); `error` finite (its components are taken as
/// magnitudes: a negative bound counts as its absolute value).
#[inline]
#[must_use]
pub fn offset_ray_origin(p: Vec3, error: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    debug_assert!(
        crate::vector::is_unit(n),
        "offset_ray_origin: n must be unit length, |n| = {}",
        n.length()
    );
    // |error|: a bound is a magnitude, and a negative one must not move the origin back
    // below the surface it leaves.
    let d = n.abs().dot(error.abs());
    let offset = if w.dot(n) < 0.0 { -d * n } else { d * n };
    let q = p + offset;
    Vec3::new(
        step_towards(q.x, offset.x),
        step_towards(q.y, offset.y),
        step_towards(q.z, offset.z),
    )
}

/// A ray leaving the surface point `p` (within `error`, normal `n`) in the unit direction
/// `w`, from [`offset_ray_origin`].
#[inline]
#[must_use]
pub fn spawn_ray(p: Vec3, error: Vec3, n: Vec3, w: Vec3) -> Ray {
    Ray {
        origin: offset_ray_origin(p, error, n, w),
        direction: w,
    }
}

/// The fraction of a shadow segment's length that a visibility test should stop short
/// of: the far end is itself pushed off its surface towards the near one, so an
/// intersector only has to tell hits at the segment's end from hits before it, and 10⁻⁴
/// of the length covers the relative rounding of its `t` (pbrt-v4's `ShadowEpsilon`).
pub const SHADOW_EPSILON: f32 = 1e-4;

/// The shadow segment between two surface points, each pushed off its own surface
/// towards the other: a ray from the first with a unit direction, and the distance
/// `t_max` to test for occluders up to (the segment's length less [`SHADOW_EPSILON`] of
/// it). Neither end's surface can then occlude the segment. `None` when the two pushed-off
/// points coincide.
///
/// ```
/// use pathmath::spawn::{rounding_error, spawn_segment};
/// use pathmath::glam::Vec3;
/// // From the floor to a point of a ceiling light.
/// let (floor, light) = (Vec3::new(0.3, 0.0, 0.2), Vec3::new(0.1, 2.0, -0.1));
/// let (ray, t_max) = spawn_segment(floor, rounding_error(floor), Vec3::Y, light, rounding_error(light), Vec3::NEG_Y).unwrap();
/// assert!(ray.origin.y > 0.0 && ray.at(t_max).y < 2.0 && t_max < (light - floor).length());
/// ```
#[must_use]
pub fn spawn_segment(
    p0: Vec3,
    error0: Vec3,
    n0: Vec3,
    p1: Vec3,
    error1: Vec3,
    n1: Vec3,
) -> Option<(Ray, f32)> {
    let d = p1 - p0;
    let from = offset_ray_origin(p0, error0, n0, d);
    let to = offset_ray_origin(p1, error1, n1, -d);
    let seg = to - from;
    let len = seg.length();
    (len > 0.0 && len.is_finite()).then(|| {
        (
            Ray {
                origin: from,
                direction: seg / len,
            },
            len * (1.0 - SHADOW_EPSILON),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::step_towards;

    /// `step_towards` is the standard library's `next_up` for `o > 0` and `next_down` for
    /// `o < 0`, and the identity for `o = ±0`, on ±0, the subnormals' ends, ±1, the
    /// largest finite floats' neighbours, and 10⁵ floats of every exponent from random
    /// bits. Exact: a step of the wrong sign or size differs by an ulp at least.
    #[test]
    fn a_step_towards_a_sign_is_the_next_float_that_way() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let special = [
            0.0,
            -0.0,
            f32::from_bits(1),
            -f32::from_bits(1),
            f32::MIN_POSITIVE,
            1.0,
            -1.0,
            f32::MAX.next_down(),
            f32::MIN.next_up(),
        ];
        let random = (0..100_000).map(|_| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            f32::from_bits((state >> 32) as u32)
        });
        for q in special
            .into_iter()
            .chain(random)
            .filter(|q| q.is_finite() && q.abs() < f32::MAX)
        {
            for o in [2.5f32, f32::from_bits(1), -3.0, -f32::from_bits(1)] {
                let want = if o > 0.0 { q.next_up() } else { q.next_down() };
                assert_eq!(
                    step_towards(q, o).to_bits(),
                    want.to_bits(),
                    "{q:e} towards {o:e}"
                );
            }
            assert_eq!(step_towards(q, 0.0).to_bits(), q.to_bits());
            assert_eq!(step_towards(q, -0.0).to_bits(), q.to_bits());
        }
    }
}
