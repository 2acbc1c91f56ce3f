//! §1.5 — Where a ray meets a shape: spheres and parallelograms ("quads"), the shapes of
//! the Cornell box and of smallpt's scene, intersected in f64, and the bound on the error
//! of the point found, which a ray leaving it needs ([`crate::spawn`]).
//!
//! Rays are `o + t d` with `|d| = 1`, and a hit is the nearest `t ∈ (0, t_max)`. Nothing
//! here offsets `t` by an epsilon: rays leave surfaces from origins pushed off them by
//! their error bound ([`crate::spawn::offset_ray_origin`]), so `t > 0` is enough.
//!
//! # Sphere
//!
//! `|o + t d − c|² = r²` is `t² − 2 b t + k = 0` with `b = d·(c − o)` and
//! `k = |c − o|² − r²`, so `t = b ∓ √(b² − k)`: no real root if `b² < k` (the ray passes
//! by), else the nearer root if it is in front of the origin and the farther one if not
//! (from inside, `k < 0`, only `b + √(b² − k)` is positive). f64 keeps what a renderer
//! needs even for smallpt's walls, spheres of radius 10⁵ seen from ~50 units inside
//! them: `|c − o|²` and `r²` are ~10¹⁰ and differ by ~10⁷ (3 digits cancel in `k`), and
//! the root, ~50, is the sum of two numbers of size ~10⁵ and opposite sign (3–4 more). Of
//! f64's 16 digits that leaves about 9; of f32's 7 it would leave an error of ~10⁻² in
//! `t` (smallpt itself intersects in double for that reason).
//!
//! # Quad
//!
//! The parallelogram `corner + s e₀ + v e₁`, `s, v ∈ [0, 1]`, with `n = e₀ × e₁`. The ray
//! meets its plane at `t = n·(corner − o) / n·d` (NaN or ±∞ for a ray in or parallel to
//! the plane, which the comparisons `0 < t < t_max` then refuse). There
//! `q = o + t d − corner = s e₀ + v e₁`, and the dual vectors `d₀ = e₁ × n/|n|²` and
//! `d₁ = n × e₀/|n|²` pick out the coordinates: `q·d₀ = s e₀·(e₁ × n)/|n|² = s` since
//! `e₀·(e₁ × n) = (e₀ × e₁)·n = |n|²` and `e₁·(e₁ × n) = 0` (and so for `v`).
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

use glam::{DVec3, Vec3};

use crate::spawn::rounding_error;

/// Why a shape could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeError {
    /// A coordinate or size is NaN or infinite.
    NotFinite,
    /// The quad's edges are parallel or zero, the sphere's radius is not positive, or (for
    /// a [`crate::light::SphereLight`]) its visible cap is empty or its axis not a unit vector.
    Degenerate,
}

impl std::fmt::Display for ShapeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ShapeError::NotFinite => write!(f, "a shape's geometry must be finite"),
            ShapeError::Degenerate => write!(
                f,
                "a degenerate shape or light: parallel or zero edges, a radius ≤ 0, or an empty visible cap"
            ),
        }
    }
}

impl std::error::Error for ShapeError {}

/// A hit point: rounded to f32, the bound on its error per coordinate (what
/// [`crate::spawn::offset_ray_origin`] takes), and the shape's unit outward normal there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The point, rounded to f32.
    pub point: Vec3,
    /// A bound on its error in each coordinate.
    pub error: Vec3,
    /// The unit normal there.
    pub normal: Vec3,
}

/// The point `o + t d` of a hit, its error bound (module docs) for a shape whose
/// coordinates are at most `size`, and the f64 unit `normal`.
fn surface_point(o: DVec3, d: DVec3, t: f64, size: f64, normal: DVec3) -> SurfacePoint {
    let p = o + t * d;
    let computed = ((o.abs().max_element() + t.abs() + size) * 2f64.powi(-44)) as f32;
    let point = p.as_vec3();
    // A unit f64 vector rounded to f32 is unit to f32's rounding, as a normalisation in
    // f32 would leave it: there is nothing left to normalise.
    SurfacePoint {
        point,
        error: rounding_error(point) + computed,
        normal: normal.as_vec3(),
    }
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
    /// [`ShapeError::Degenerate`] for a radius ≤ 0.
    pub fn new(centre: DVec3, radius: f64) -> Result<Sphere, ShapeError> {
        if !(centre.is_finite() && radius.is_finite()) {
            return Err(ShapeError::NotFinite);
        }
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

    /// The nearest `t ∈ (0, t_max)` at which the ray from `origin` along the unit
    /// `direction` meets the sphere, if any.
    #[inline(always)]
    #[must_use]
    pub fn intersect(&self, origin: DVec3, direction: DVec3, t_max: f64) -> Option<f64> {
        debug_assert!(
            (direction.length_squared() - 1.0).abs() < 1e-6,
            "the direction must be a unit vector"
        );
        let oc = self.centre - origin;
        let b = direction.dot(oc);
        let disc = b * b - (oc.length_squared() - self.radius * self.radius);
        if disc < 0.0 {
            return None;
        }
        let s = disc.sqrt();
        let t = if b - s > 0.0 { b - s } else { b + s };
        (t > 0.0 && t < t_max).then_some(t)
    }

    /// The point at `t` along the ray (from [`Sphere::intersect`]), with its error bound and
    /// the outward normal.
    #[must_use]
    pub fn surface_point(&self, origin: DVec3, direction: DVec3, t: f64) -> SurfacePoint {
        let normal = (origin + t * direction - self.centre) / self.radius;
        surface_point(
            origin,
            direction,
            t,
            self.centre.abs().max_element() + self.radius,
            normal,
        )
    }
}

/// A parallelogram (module docs), one-sided in nothing: it is hit from both faces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quad {
    pub(crate) corner: DVec3,
    pub(crate) e0: DVec3,
    pub(crate) e1: DVec3,
    /// The unit normal, along `e₀ × e₁`.
    pub(crate) normal: DVec3,
    /// `q − corner = s e₀ + v e₁` gives `s = (q − corner)·duals.0`, `v = (q − corner)·duals.1`.
    pub(crate) duals: (DVec3, DVec3),
}

impl Quad {
    /// The parallelogram `corner + s e0 + v e1`, `s, v ∈ [0, 1]`; its normal is `e0 × e1`
    /// normalised.
    ///
    /// # Errors
    ///
    /// [`ShapeError::NotFinite`] for a non-finite coordinate, [`ShapeError::Degenerate`]
    /// when the edges are parallel or zero.
    pub fn new(corner: DVec3, e0: DVec3, e1: DVec3) -> Result<Quad, ShapeError> {
        if !(corner.is_finite() && e0.is_finite() && e1.is_finite()) {
            return Err(ShapeError::NotFinite);
        }
        let n = e0.cross(e1);
        let nn = n.length_squared();
        if !(nn > 0.0 && nn.is_finite()) {
            return Err(ShapeError::Degenerate);
        }
        Ok(Quad {
            corner,
            e0,
            e1,
            normal: n / nn.sqrt(),
            duals: (e1.cross(n) / nn, n.cross(e0) / nn),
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

    /// The nearest `t ∈ (0, t_max)` at which the ray from `origin` along the unit
    /// `direction` meets the quad, if any (edges included).
    #[inline(always)]
    #[must_use]
    pub fn intersect(&self, origin: DVec3, direction: DVec3, t_max: f64) -> Option<f64> {
        // Also false for a ray parallel to the plane (t = ±∞ or NaN).
        let t = self.normal.dot(self.corner - origin) / self.normal.dot(direction);
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        let q = origin + t * direction - self.corner;
        let (s, v) = (q.dot(self.duals.0), q.dot(self.duals.1));
        ((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&v)).then_some(t)
    }

    /// The point at `t` along the ray (from [`Quad::intersect`]), with its error bound and
    /// the normal (along `e0 × e1`, whichever face the ray meets).
    #[must_use]
    pub fn surface_point(&self, origin: DVec3, direction: DVec3, t: f64) -> SurfacePoint {
        let size = self.corner.abs().max_element()
            + self.e0.abs().max_element()
            + self.e1.abs().max_element();
        surface_point(origin, direction, t, size, self.normal)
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
    /// [`Sphere::intersect`] or [`Quad::intersect`].
    #[inline(always)]
    #[must_use]
    pub fn intersect(&self, origin: DVec3, direction: DVec3, t_max: f64) -> Option<f64> {
        match self {
            Shape::Sphere(s) => s.intersect(origin, direction, t_max),
            Shape::Quad(q) => q.intersect(origin, direction, t_max),
        }
    }

    /// [`Sphere::surface_point`] or [`Quad::surface_point`].
    #[must_use]
    pub fn surface_point(&self, origin: DVec3, direction: DVec3, t: f64) -> SurfacePoint {
        match self {
            Shape::Sphere(s) => s.surface_point(origin, direction, t),
            Shape::Quad(q) => q.surface_point(origin, direction, t),
        }
    }
}

/// A flat list of shapes, the acceleration structure of a scene of a few dozen (a
/// bounding-volume hierarchy over the Cornell box's eight would test about as many boxes
/// as this tests shapes). Shapes are known by their place in the list they were built
/// from; inside, the spheres and the quads are kept apart, so that each kind's loop has no
/// branch on the kind (`cargo bench --bench shape` times it beside a loop that matches).
///
/// ```
/// use pathmath::glam::DVec3;
/// use pathmath::shape::{Quad, Shape, Shapes, Sphere};
///
/// // A floor at y = 0 and a unit ball resting on it.
/// let floor = Quad::new(DVec3::new(-5.0, 0.0, -5.0), DVec3::new(10.0, 0.0, 0.0), DVec3::new(0.0, 0.0, 10.0)).unwrap();
/// let ball = Sphere::new(DVec3::new(0.0, 1.0, 0.0), 1.0).unwrap();
/// let shapes = Shapes::new([Shape::from(floor), Shape::from(ball)]);
/// // Straight down from y = 3 the ball (shape 1) comes first, at t = 1; beside it, the floor.
/// assert_eq!(shapes.nearest(DVec3::new(0.0, 3.0, 0.0), -DVec3::Y, f64::INFINITY), Some((1, 1.0)));
/// assert_eq!(shapes.nearest(DVec3::new(3.0, 3.0, 0.0), -DVec3::Y, f64::INFINITY), Some((0, 3.0)));
/// // The ball blocks the way down to the floor below it, unless it is the shape skipped.
/// let (o, down) = (DVec3::new(0.0, 3.0, 0.0), -DVec3::Y);
/// assert!(shapes.any_hit(o, down, 2.9, None));
/// assert!(!shapes.any_hit(o, down, 2.9, Some(1)));
/// ```
#[derive(Clone, Debug, Default)]
pub struct Shapes {
    spheres: Vec<(usize, Sphere)>,
    quads: Vec<(usize, Quad)>,
}

impl Shapes {
    /// The shapes of `shapes`, numbered from 0 in their order.
    #[must_use]
    pub fn new(shapes: impl IntoIterator<Item = Shape>) -> Shapes {
        let mut all = Shapes::default();
        for (k, shape) in shapes.into_iter().enumerate() {
            match shape {
                Shape::Sphere(s) => all.spheres.push((k, s)),
                Shape::Quad(q) => all.quads.push((k, q)),
            }
        }
        all
    }

    /// How many shapes there are.
    #[must_use]
    pub fn len(&self) -> usize {
        self.spheres.len() + self.quads.len()
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The nearest hit along the ray from `origin` along the unit `direction` with
    /// `t ∈ (0, t_max)`: which shape, and `t` (as that shape's `intersect` gives it). Of
    /// shapes hit at the very same `t` (where two walls meet), any one.
    #[inline]
    #[must_use]
    pub fn nearest(&self, origin: DVec3, direction: DVec3, t_max: f64) -> Option<(usize, f64)> {
        let (mut t_best, mut best) = (t_max, None);
        for &(k, ref s) in &self.spheres {
            if let Some(t) = s.intersect(origin, direction, t_best) {
                (t_best, best) = (t, Some(k));
            }
        }
        for &(k, ref q) in &self.quads {
            if let Some(t) = q.intersect(origin, direction, t_best) {
                (t_best, best) = (t, Some(k));
            }
        }
        best.map(|k| (k, t_best))
    }

    /// Whether any shape but `skip` meets the ray at a `t ∈ (0, t_max)`: a shadow ray's
    /// test, which stops at the first hit found.
    #[inline]
    #[must_use]
    pub fn any_hit(
        &self,
        origin: DVec3,
        direction: DVec3,
        t_max: f64,
        skip: Option<usize>,
    ) -> bool {
        let other = |k: usize| Some(k) != skip;
        self.spheres
            .iter()
            .any(|&(k, ref s)| other(k) && s.intersect(origin, direction, t_max).is_some())
            || self
                .quads
                .iter()
                .any(|&(k, ref q)| other(k) && q.intersect(origin, direction, t_max).is_some())
    }
}
