//! §1.5 — Where a ray meets a shape: spheres and parallelograms ("quads"), the shapes of
//! the Cornell box and of smallpt's scene, intersected in f64, and the bound on the error
//! of the point found, which a ray leaving it needs ([`crate::spawn`]).
//!
//! Rays are `o + t d`, and a hit is the nearest `t ∈ (0, t_max)`. Nothing here offsets
//! `t` by an epsilon: rays leave surfaces from origins pushed off them by their error
//! bound ([`crate::spawn::offset_ray_origin`]), so `t > 0` is enough.
//!
//! # The precision rule: f32 or f64 in, directions of any length
//!
//! The shapes compute in f64 and take origins and directions as `impl Into<DVec3>`: the
//! f32 `Vec3` that [`crate::camera::Camera::ray`], [`crate::spawn::spawn_ray`] and
//! [`crate::frame::Frame::to_world`] hand out, or a caller's f64 `DVec3`. An f32 number
//! converts to f64 exactly, so the ray intersected is the very ray the caller holds, and
//! its direction may have any length (as pbrt-v4's): `t` is in units of `|d|`, and the
//! quadratic keeps `a = d·d`. That matters. A direction that is unit *in f32* is off unit
//! by up to ~10⁻⁷ in f64; an intersector that assumed `a = 1` would put the hit ~10⁻⁷ t
//! along the ray from where it is — far outside the error bound below, so that a ray
//! spawned from it can start inside the sphere and meet it again (a convex shape's
//! reflected rays never should), which takes a factor of the albedo from every such path.
//! Renormalising in f64 would fix the length but change the ray; keeping `a = d·d`
//! fixes it for every length at the cost of one dot product.
//!
//! # Sphere
//!
//! `|o + t d − c|² = r²` is `a t² − 2 b t + k = 0` with `a = d·d`, `b = d·(c − o)` and
//! `k = |c − o|² − r²`, so `t = (b ∓ √(b² − a k)) / a`: no real root if `b² < a k` (the
//! ray passes by), else the nearer root if it is in front of the origin and the farther
//! one if not (from inside, `k < 0`, only `b + √(b² − a k)` is positive). f64 keeps what a
//! renderer needs even for smallpt's walls, spheres of radius 10⁵ seen from ~50 units
//! inside them: `|c − o|²` and `r²` are ~10¹⁰ and differ by ~10⁷ (3 digits cancel in
//! `k`), and the root, ~50, is the sum of two numbers of size ~10⁵ and opposite sign (3–4
//! more). Of f64's 16 digits that leaves about 9; of f32's 7 it would leave an error of
//! ~10⁻² in `t` (smallpt itself intersects in double for that reason). Radii and
//! coordinates are at most [`MAX_MAGNITUDE`], so that `r²` cannot overflow.
//!
//! # Quad
//!
//! The parallelogram `corner + s e₀ + v e₁`, `s, v ∈ [0, 1]`, with `n = e₀ × e₁`. The ray
//! meets its plane at `t = n·(corner − o) / n·d` (NaN or ±∞ for a ray in or parallel to
//! the plane, which the comparisons `0 < t < t_max` then refuse). There
//! `q = o + t d − corner = s e₀ + v e₁`, and the dual vectors `d₀ = e₁ × n/|n|²` and
//! `d₁ = n × e₀/|n|²` pick out the coordinates: `q·d₀ = s e₀·(e₁ × n)/|n|² = s` since
//! `e₀·(e₁ × n) = (e₀ × e₁)·n = |n|²` and `e₁·(e₁ × n) = 0` (and so for `v`). The
//! constructor computes them in units of the longer edge, so that the cross product of
//! edges of 10⁻²⁰⁰ does not underflow to a "parallel" 0.
//!
//! An axis-aligned rectangle could skip the dot products (`t = (a − o_k)/d_k`, two
//! coordinates compared). In the path tracer, whose Cornell box is all such rectangles,
//! that shorter test measured no faster per sample (the book's appendix), so there is
//! one test for every quad.
//!
//! # The error of the point
//!
//! The f64 point `o + t d` is good to a few f64 ulps of the magnitudes it was computed
//! from — the origin, the distance and the shape's coordinates (the sphere's `b − √(b² − k)`
//! cancels them) — and `2⁻⁴⁴` of their sum leaves a margin of ~100 over f64's `2⁻⁵³`.
//! Rounded to f32 it gains [`crate::spawn::rounding_error`]. A point on the plane `y = 0`
//! shows why the first term is needed: its f32 rounding error in `y` is ~0, its f64 error
//! is not, and a ray spawned from the wrong side of the floor finds the floor again.
//!
//! ```
//! use pathmath::glam::DVec3;
//! use pathmath::shape::{Quad, Sphere};
//!
//! // A unit sphere 3 in front of the origin: the ray meets it at t = 2, and from its
//! // centre (inside it) at t = 1.
//! let sphere = Sphere::new(DVec3::new(0.0, 0.0, 3.0), 1.0).unwrap();
//! assert_eq!(sphere.intersect(DVec3::ZERO, DVec3::Z, f64::INFINITY), Some(2.0));
//! assert_eq!(sphere.intersect(DVec3::new(0.0, 0.0, 3.0), DVec3::Z, f64::INFINITY), Some(1.0));
//! // Not beyond t_max, and not behind the origin.
//! assert_eq!(sphere.intersect(DVec3::ZERO, DVec3::Z, 1.5), None);
//! assert_eq!(sphere.intersect(DVec3::ZERO, -DVec3::Z, f64::INFINITY), None);
//!
//! // A 2 × 2 floor at y = 0 and the same floor turned by 30° about y: a ray down from
//! // (0.5, 1, 0.5) meets both at t = 1 (the turned one to its rounding, a few 10⁻¹⁶).
//! let floor = Quad::new(DVec3::new(-1.0, 0.0, -1.0), DVec3::new(2.0, 0.0, 0.0), DVec3::new(0.0, 0.0, 2.0)).unwrap();
//! let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
//! let turned = Quad::new(DVec3::new(-c - s, 0.0, s - c), DVec3::new(2.0 * c, 0.0, -2.0 * s), DVec3::new(2.0 * s, 0.0, 2.0 * c)).unwrap();
//! let o = DVec3::new(0.5, 1.0, 0.5);
//! assert_eq!(floor.intersect(o, -DVec3::Y, f64::INFINITY), Some(1.0));
//! assert!((turned.intersect(o, -DVec3::Y, f64::INFINITY).unwrap() - 1.0).abs() < 1e-15);
//! // A ray beside the floor misses it; the hit point's error bound contains the point.
//! assert_eq!(floor.intersect(DVec3::new(1.5, 1.0, 0.0), -DVec3::Y, f64::INFINITY), None);
//! let hit = floor.surface_point(o, -DVec3::Y, 1.0);
//! assert!(hit.point.y.abs() <= hit.error.y && hit.error.y > 0.0);
//! assert_eq!(hit.normal.y.abs(), 1.0);
//! ```

use alloc::vec::Vec;

use glam::{DVec3, Vec3};

#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use crate::spawn::SEGMENT_T_MAX;
pub use crate::spawn::SurfacePoint;

/// The largest magnitude of a coordinate, radius or edge a shape accepts, 10¹⁰⁰ (and the
/// range ray origins must keep to): squares and cross products of such numbers, and of
/// their sums, stay far inside f64's range (10³⁰⁸). Beyond it `r²` or `|e₀ × e₁|`
/// overflows, and a sphere seen from inside would be missed.
pub const MAX_MAGNITUDE: f64 = 1e100;

/// Why a shape could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeError {
    /// A coordinate or size is NaN or infinite.
    NotFinite,
    /// A coordinate or size is beyond [`MAX_MAGNITUDE`].
    TooLarge,
    /// The quad's edges are parallel or one is zero, or the sphere's radius is ≤ 0.
    Degenerate,
}

impl core::fmt::Display for ShapeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ShapeError::NotFinite => write!(f, "a shape's geometry must be finite"),
            ShapeError::TooLarge => write!(
                f,
                "a shape's coordinates and sizes must be at most {MAX_MAGNITUDE:e} in magnitude"
            ),
            ShapeError::Degenerate => write!(
                f,
                "a degenerate shape: a quad's edges parallel or zero, or a sphere's radius ≤ 0"
            ),
        }
    }
}

impl core::error::Error for ShapeError {}

/// Refuses what is not finite or beyond [`MAX_MAGNITUDE`].
fn in_range(values: &[f64]) -> Result<(), ShapeError> {
    if !values.iter().all(|v| v.is_finite()) {
        return Err(ShapeError::NotFinite);
    }
    if values.iter().any(|v| v.abs() > MAX_MAGNITUDE) {
        return Err(ShapeError::TooLarge);
    }
    Ok(())
}

/// The point `o + t d` of a hit, its error bound (module docs) for a shape whose
/// coordinates are at most `size`, the f64 unit `normal`, and the face met.
#[inline]
fn surface_point(o: DVec3, d: DVec3, t: f64, size: f64, normal: DVec3) -> SurfacePoint {
    let magnitude = o.abs().max_element() + (t * d).abs().max_element() + size;
    SurfacePoint::from_f64(o + t * d, magnitude, normal, d.dot(normal) < 0.0)
}

/// A sphere (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    centre: DVec3,
    radius: f64,
}

impl Sphere {
    /// The sphere of radius `radius` about `centre`.
    ///
    /// # Errors
    ///
    /// [`ShapeError::NotFinite`] for a non-finite coordinate or radius,
    /// [`ShapeError::TooLarge`] for one beyond [`MAX_MAGNITUDE`],
    /// [`ShapeError::Degenerate`] for a radius ≤ 0.
    pub fn new(centre: DVec3, radius: f64) -> Result<Sphere, ShapeError> {
        in_range(&[centre.x, centre.y, centre.z, radius])?;
        if !(radius > 0.0) {
            return Err(ShapeError::Degenerate);
        }
        Ok(Sphere { centre, radius })
    }

    /// The centre.
    #[must_use]
    pub fn centre(&self) -> DVec3 {
        self.centre
    }

    /// The radius.
    #[must_use]
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The nearest `t ∈ (0, t_max)` at which the ray `origin + t direction` meets the
    /// sphere, if any: `t` in units of the direction's length, which may be any (a zero
    /// direction meets nothing). f32 or f64 (module docs: the precision rule).
    #[inline(always)]
    #[must_use]
    pub fn intersect(
        &self,
        origin: impl Into<DVec3>,
        direction: impl Into<DVec3>,
        t_max: f64,
    ) -> Option<f64> {
        let (origin, d) = (origin.into(), direction.into());
        let a = d.length_squared();
        self.root_times_a(origin, d, a, t_max * a).map(|ta| ta / a)
    }

    /// `a t` for the nearest root `t` of the ray's quadratic with `a t ∈ (0, ta_max)`, `a =
    /// d·d` given: what [`Sphere::intersect`] divides by `a` — and a list of spheres, whose
    /// rays share `a`, compares without dividing. A zero direction (`a = 0`) has the root
    /// 0, which is refused.
    #[inline(always)]
    fn root_times_a(&self, origin: DVec3, d: DVec3, a: f64, ta_max: f64) -> Option<f64> {
        let oc = self.centre - origin;
        let b = d.dot(oc);
        let disc = b * b - a * (oc.length_squared() - self.radius * self.radius);
        if !(disc >= 0.0) {
            return None;
        }
        let s = disc.sqrt();
        let ta = if b - s > 0.0 { b - s } else { b + s };
        (ta > 0.0 && ta < ta_max).then_some(ta)
    }

    /// The point at `t` along the ray (from [`Sphere::intersect`]), with its error bound,
    /// the outward normal and the face met.
    #[must_use]
    #[inline]
    pub fn surface_point(
        &self,
        origin: impl Into<DVec3>,
        direction: impl Into<DVec3>,
        t: f64,
    ) -> SurfacePoint {
        let (origin, direction) = (origin.into(), direction.into());
        let normal = (origin + t * direction - self.centre) / self.radius;
        let size = self.centre.abs().max_element() + self.radius;
        surface_point(origin, direction, t, size, normal)
    }
}

/// A parallelogram (module docs), one-sided in nothing: it is hit from both faces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quad {
    corner: DVec3,
    e0: DVec3,
    e1: DVec3,
    /// The unit normal, along `e₀ × e₁`.
    normal: DVec3,
    /// `q − corner = s e₀ + v e₁` gives `s = (q − corner)·duals.0`, `v = (q − corner)·duals.1`.
    duals: (DVec3, DVec3),
    /// `|e₀ × e₁|`.
    area: f64,
    /// The largest coordinate magnitude of its corner and edges (for the error bound).
    size: f64,
}

impl Quad {
    /// The parallelogram `corner + s e0 + v e1`, `s, v ∈ [0, 1]`; its normal is `e0 × e1`
    /// normalised.
    ///
    /// # Errors
    ///
    /// [`ShapeError::NotFinite`] for a non-finite coordinate, [`ShapeError::TooLarge`] for
    /// one beyond [`MAX_MAGNITUDE`], [`ShapeError::Degenerate`] when the edges are
    /// parallel or one is zero.
    pub fn new(corner: DVec3, e0: DVec3, e1: DVec3) -> Result<Quad, ShapeError> {
        in_range(&[corner, e0, e1].map(|v| v.to_array()).concat())?;
        // In units of the longer edge's largest coordinate, so that edges of 10⁻²⁰⁰ (whose
        // cross product would underflow) or 10¹⁰⁰ give the same unit normal and duals.
        let scale = e0.abs().max_element().max(e1.abs().max_element());
        if !(scale > 0.0) {
            return Err(ShapeError::Degenerate);
        }
        let (a, b) = (e0 / scale, e1 / scale);
        let n = a.cross(b);
        let nn = n.length_squared();
        if !(nn > 0.0) {
            return Err(ShapeError::Degenerate);
        }
        // d₀ = e₁ × n / |n|² with n = e₀ × e₁ = scale² (a × b): scale³/scale⁴ = 1/scale.
        let duals = (b.cross(n) / (nn * scale), n.cross(a) / (nn * scale));
        let size = corner.abs().max_element() + scale;
        Ok(Quad {
            corner,
            e0,
            e1,
            normal: n / nn.sqrt(),
            duals,
            area: nn.sqrt() * scale * scale,
            size,
        })
    }

    /// The corner.
    #[must_use]
    pub fn corner(&self) -> DVec3 {
        self.corner
    }

    /// The edges `e0`, `e1`.
    #[must_use]
    pub fn edges(&self) -> (DVec3, DVec3) {
        (self.e0, self.e1)
    }

    /// The unit normal, along `e0 × e1`.
    #[must_use]
    pub fn normal(&self) -> DVec3 {
        self.normal
    }

    /// The area `|e0 × e1|`.
    #[must_use]
    pub fn area(&self) -> f64 {
        self.area
    }

    /// The point `corner + s e0 + v e1`.
    #[must_use]
    pub fn point(&self, s: f64, v: f64) -> DVec3 {
        self.corner + s * self.e0 + v * self.e1
    }

    /// The centre, `corner + (e0 + e1)/2`.
    #[must_use]
    pub fn centre(&self) -> DVec3 {
        self.point(0.5, 0.5)
    }

    /// The coordinates `(s, v)` of the point `q` of the quad's plane: `q = corner + s e0 +
    /// v e1` (for a point off the plane, those of its projection along the normal).
    #[must_use]
    pub fn coordinates(&self, q: DVec3) -> (f64, f64) {
        let q = q - self.corner;
        (q.dot(self.duals.0), q.dot(self.duals.1))
    }

    /// The `t` at which the line `origin + t direction` meets the quad's plane: ±∞ or NaN
    /// for a line parallel to it or in it.
    #[inline(always)]
    #[must_use]
    pub fn plane_distance(&self, origin: DVec3, direction: DVec3) -> f64 {
        self.normal.dot(self.corner - origin) / self.normal.dot(direction)
    }

    /// The nearest `t ∈ (0, t_max)` at which the ray `origin + t direction` meets the quad,
    /// if any (edges included): `t` in units of the direction's length, which may be any.
    /// f32 or f64 (module docs: the precision rule).
    #[inline(always)]
    #[must_use]
    pub fn intersect(
        &self,
        origin: impl Into<DVec3>,
        direction: impl Into<DVec3>,
        t_max: f64,
    ) -> Option<f64> {
        let (origin, direction) = (origin.into(), direction.into());
        // Also false for a ray parallel to the plane (t = ±∞ or NaN).
        let t = self.plane_distance(origin, direction);
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        let (s, v) = self.coordinates(origin + t * direction);
        ((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&v)).then_some(t)
    }

    /// The point at `t` along the ray (from [`Quad::intersect`]), with its error bound,
    /// the normal (along `e0 × e1`, whichever face the ray meets) and the face met.
    #[must_use]
    #[inline]
    pub fn surface_point(
        &self,
        origin: impl Into<DVec3>,
        direction: impl Into<DVec3>,
        t: f64,
    ) -> SurfacePoint {
        surface_point(origin.into(), direction.into(), t, self.size, self.normal)
    }
}

/// A sphere or a quad: what a scene of this module's shapes holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A sphere.
    Sphere(Sphere),
    /// A parallelogram.
    Quad(Quad),
}

impl From<Sphere> for Shape {
    fn from(s: Sphere) -> Shape {
        Shape::Sphere(s)
    }
}

impl From<Quad> for Shape {
    fn from(q: Quad) -> Shape {
        Shape::Quad(q)
    }
}

impl Shape {
    /// Whether this shape hides its own point `to` from `from` because `from` lies on the
    /// shape too (within `from`'s error bound and the f64 margin of
    /// [`SurfacePoint::from_f64`]): a plane sees nothing of itself, and a sphere nothing of
    /// itself but along a chord through its inside. A chord counts only where it dips
    /// below the tangent plane at `from` by more than 16 times the two points' error
    /// bounds, `δ` (its depth `−(to − from)·(from − centre)/r`, `|to − from|²/2r` for
    /// points on the sphere): nearer the tangent plane its direction is rounding, and the
    /// light along such chords is a fraction `δ/2r` (~10⁻⁶) of what the inside sees.
    /// The f32 point a hit rounds to lies up to its error bound off the surface, and from
    /// there a quad fills a hemisphere and a sphere's near side surrounds it: without this
    /// test a lamp that also reflects lit itself.
    #[inline]
    fn hides_itself(&self, from: &SurfacePoint, to: &SurfacePoint) -> bool {
        let (p, error) = (from.point.as_dvec3(), from.error.as_dvec3());
        let margin = |size: f64| (p.abs().max_element() + size) * 2f64.powi(-44);
        match self {
            Shape::Quad(q) => {
                q.normal.dot(p - q.corner).abs() <= q.normal.abs().dot(error) + margin(q.size)
            }
            Shape::Sphere(s) => {
                // Bounds by the 1-norm of the error (≥ its length), without square roots:
                // `||oc| − r| ≤ e` is `||oc|² − r²| ≤ e (2r + e)`.
                let (oc, r) = (p - s.centre, s.radius);
                let e = error.element_sum() + margin(s.centre.abs().max_element() + r);
                let on = (oc.length_squared() - r * r).abs() <= e * (2.0 * r + e);
                let resolved = 16.0 * (e + to.error.as_dvec3().element_sum());
                on && !(-oc.dot(to.point.as_dvec3() - p) > r * resolved)
            }
        }
    }

    /// [`Sphere::intersect`] or [`Quad::intersect`].
    #[inline(always)]
    #[must_use]
    pub fn intersect(
        &self,
        origin: impl Into<DVec3>,
        direction: impl Into<DVec3>,
        t_max: f64,
    ) -> Option<f64> {
        match self {
            Shape::Sphere(s) => s.intersect(origin, direction, t_max),
            Shape::Quad(q) => q.intersect(origin, direction, t_max),
        }
    }

    /// [`Sphere::surface_point`] or [`Quad::surface_point`].
    #[must_use]
    #[inline]
    pub fn surface_point(
        &self,
        origin: impl Into<DVec3>,
        direction: impl Into<DVec3>,
        t: f64,
    ) -> SurfacePoint {
        match self {
            Shape::Sphere(s) => s.surface_point(origin, direction, t),
            Shape::Quad(q) => q.surface_point(origin, direction, t),
        }
    }
}

/// The nearest hit of a ray in [`Shapes`]: which shape, the ray's `t`, the surface point
/// (with its error bound, normal and face), and the shape's payload (its material, say).
#[derive(Debug, PartialEq)]
pub struct Hit<'a, T> {
    /// The shape's index: its place in the list [`Shapes`] was built from.
    pub shape: usize,
    /// The ray's parameter at the hit, in units of its direction's length.
    pub t: f64,
    /// The point, its error bound, the normal and the face met.
    pub surface: SurfacePoint,
    /// What the shape was given to carry.
    pub payload: &'a T,
}

// By hand: a derive would ask `T: Copy`, where only the reference is copied.
impl<T> Clone for Hit<'_, T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for Hit<'_, T> {}

/// A flat list of shapes, each with a payload of the caller's (a material, an emitter:
/// `()` for none), the acceleration structure of a scene of a few dozen (a
/// bounding-volume hierarchy over the Cornell box's eight would test about as many boxes
/// as this tests shapes). Shapes are known by their place in the list they were built
/// from; inside, the spheres and the quads are kept apart, so that each kind's loop has no
/// branch on the kind (`cargo bench --bench shape` times it beside a loop that matches).
///
/// Rays are taken as the library hands them out, f32 or f64, their directions of any
/// length (module docs: the precision rule).
///
/// ```
/// use pathmath::glam::{DVec3, Vec3};
/// use pathmath::shape::{Quad, Shape, Shapes, Sphere};
///
/// // A floor at y = 0 and a unit ball resting on it, each with its colour as payload.
/// let floor = Quad::new(DVec3::new(-5.0, 0.0, -5.0), DVec3::new(10.0, 0.0, 0.0), DVec3::new(0.0, 0.0, 10.0)).unwrap();
/// let ball = Sphere::new(DVec3::new(0.0, 1.0, 0.0), 1.0).unwrap();
/// let shapes = Shapes::with_payloads([(Shape::from(floor), "grey"), (Shape::from(ball), "red")]);
/// // Straight down from y = 3 the ball (shape 1) comes first, at t = 1, from outside;
/// // beside it, the floor. An f32 ray is taken as it is.
/// let hit = shapes.intersect(Vec3::new(0.0, 3.0, 0.0), Vec3::NEG_Y, f64::INFINITY).unwrap();
/// assert_eq!((hit.shape, hit.t, *hit.payload, hit.surface.front), (1, 1.0, "red", true));
/// assert_eq!(shapes.nearest(DVec3::new(3.0, 3.0, 0.0), -DVec3::Y, f64::INFINITY), Some((0, 3.0)));
/// // A direction of any length: twice as long, half the t.
/// assert_eq!(shapes.nearest(DVec3::new(0.0, 3.0, 0.0), -2.0 * DVec3::Y, f64::INFINITY), Some((1, 0.5)));
/// // The ball blocks the way down to the floor below it, unless it is the shape skipped.
/// let (o, down) = (DVec3::new(0.0, 3.0, 0.0), -DVec3::Y);
/// assert!(shapes.any_hit(o, down, 2.9, None));
/// assert!(!shapes.any_hit(o, down, 2.9, Some(1)));
/// assert_eq!(shapes.get(1).map(|(_, colour)| *colour), Some("red"));
/// ```
#[derive(Clone, Debug)]
pub struct Shapes<T = ()> {
    list: Vec<(Shape, T)>,
    spheres: Vec<(usize, Sphere)>,
    quads: Vec<(usize, Quad)>,
}

impl<T> Default for Shapes<T> {
    fn default() -> Shapes<T> {
        Shapes {
            list: Vec::new(),
            spheres: Vec::new(),
            quads: Vec::new(),
        }
    }
}

impl Shapes {
    /// The shapes of `shapes`, numbered from 0 in their order, with no payload.
    #[must_use]
    pub fn new(shapes: impl IntoIterator<Item = Shape>) -> Shapes {
        Shapes::with_payloads(shapes.into_iter().map(|s| (s, ())))
    }
}

impl<T> Shapes<T> {
    /// The shapes of `shapes` with their payloads, numbered from 0 in their order.
    #[must_use]
    pub fn with_payloads(shapes: impl IntoIterator<Item = (Shape, T)>) -> Shapes<T> {
        let mut all = Shapes::default();
        for (k, (shape, payload)) in shapes.into_iter().enumerate() {
            match shape {
                Shape::Sphere(s) => all.spheres.push((k, s)),
                Shape::Quad(q) => all.quads.push((k, q)),
            }
            all.list.push((shape, payload));
        }
        all
    }

    /// How many shapes there are.
    #[must_use]
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Shape `k` and its payload.
    #[must_use]
    pub fn get(&self, k: usize) -> Option<(&Shape, &T)> {
        self.list.get(k).map(|(s, p)| (s, p))
    }

    /// The shapes and their payloads, in order.
    pub fn iter(&self) -> impl Iterator<Item = (&Shape, &T)> {
        self.list.iter().map(|(s, p)| (s, p))
    }

    /// The nearest hit along the ray `origin + t direction` with `t ∈ (0, t_max)`: which
    /// shape, and `t` (as that shape's `intersect` gives it). Of shapes hit at the very
    /// same `t` (where two walls meet), any one.
    #[inline]
    #[must_use]
    pub fn nearest(
        &self,
        origin: impl Into<DVec3>,
        direction: impl Into<DVec3>,
        t_max: f64,
    ) -> Option<(usize, f64)> {
        let (origin, direction) = (origin.into(), direction.into());
        // The spheres compare their roots times a = d·d, which they share: one division.
        let a = direction.length_squared();
        let (mut ta_best, mut best) = (t_max * a, None);
        for &(k, ref s) in &self.spheres {
            if let Some(ta) = s.root_times_a(origin, direction, a, ta_best) {
                (ta_best, best) = (ta, Some(k));
            }
        }
        let mut t_best = if best.is_some() { ta_best / a } else { t_max };
        for &(k, ref q) in &self.quads {
            if let Some(t) = q.intersect(origin, direction, t_best) {
                (t_best, best) = (t, Some(k));
            }
        }
        best.map(|k| (k, t_best))
    }

    /// The nearest hit ([`Shapes::nearest`]) with its surface point and payload.
    #[inline]
    #[must_use]
    pub fn intersect(
        &self,
        origin: impl Into<DVec3>,
        direction: impl Into<DVec3>,
        t_max: f64,
    ) -> Option<Hit<'_, T>> {
        let (origin, direction) = (origin.into(), direction.into());
        let (k, t) = self.nearest(origin, direction, t_max)?;
        let (shape, payload) = &self.list[k];
        Some(Hit {
            shape: k,
            t,
            surface: shape.surface_point(origin, direction, t),
            payload,
        })
    }

    /// Whether any shape but `skip` meets the ray at a `t ∈ (0, t_max)`: a shadow ray's
    /// test, which stops at the first hit found.
    #[inline]
    #[must_use]
    pub fn any_hit(
        &self,
        origin: impl Into<DVec3>,
        direction: impl Into<DVec3>,
        t_max: f64,
        skip: Option<usize>,
    ) -> bool {
        let (o, d) = (origin.into(), direction.into());
        let other = |k: usize| Some(k) != skip;
        let a = d.length_squared();
        self.spheres
            .iter()
            .any(|&(k, ref s)| other(k) && s.root_times_a(o, d, a, t_max * a).is_some())
            || self
                .quads
                .iter()
                .any(|&(k, ref q)| other(k) && q.intersect(o, d, t_max).is_some())
    }

    /// Whether nothing blocks the segment between two surface points: the shadow ray of
    /// next-event estimation or of a connection between two path vertices. `from` is
    /// pushed off its surface towards `to` ([`crate::spawn::offset_ray_origin`]); `to`
    /// lies on the shape `to_shape` if the caller knows which (a light sample's shape),
    /// and that shape is then left out of the test — a convex shape cannot block the way
    /// to its own first point — and `to` kept where it is; otherwise (`None`) `to` is
    /// pushed off its own surface towards `from` too ([`SurfacePoint::segment_to`]). Either
    /// way the segment is tested in f64 up to [`crate::spawn::SEGMENT_T_MAX`] of its length.
    /// A `from` on `to_shape` itself (a lamp that also reflects, sampling its own light)
    /// sees none of a quad and nothing of a sphere outwards: `false` then, whatever the
    /// rounding of `from` (a point a hair off a quad's plane would see it fill a hemisphere).
    #[inline]
    #[must_use]
    pub fn unoccluded(
        &self,
        from: &SurfacePoint,
        to: &SurfacePoint,
        to_shape: Option<usize>,
    ) -> bool {
        let (origin, d) = match to_shape {
            Some(k)
                if self
                    .list
                    .get(k)
                    .is_some_and(|(s, _)| s.hides_itself(from, to)) =>
            {
                return false;
            }
            Some(_) => {
                let origin = from.spawn_ray(to.point - from.point).origin;
                (origin, to.point.as_dvec3() - origin.as_dvec3())
            }
            None => from.segment_to(to),
        };
        !self.any_hit(origin, d, SEGMENT_T_MAX, to_shape)
    }

    /// Whether the ray leaving `from` in the unit direction `w` (pushed off by
    /// [`SurfacePoint::spawn_ray`]'s rule) meets no shape at all: a shadow ray towards a
    /// light at infinity (the sky).
    #[inline]
    #[must_use]
    pub fn escapes(&self, from: &SurfacePoint, w: Vec3) -> bool {
        let ray = from.spawn_ray(w);
        !self.any_hit(ray.origin, ray.direction, f64::INFINITY, None)
    }
}
