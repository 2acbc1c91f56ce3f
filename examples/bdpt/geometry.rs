//! Shapes: spheres and parallelograms ("quads"). Intersections run in f64 — smallpt's
//! walls are spheres of radius 10⁵, whose quadratic has no digits left in f32 — and hand
//! f32 points and normals to the shading code.

use glam::{DVec3, Vec3};
use pathmath::camera::Ray;

/// A hit: point, unit geometric normal (outward), and the shape's index.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    pub point: Vec3,
    pub normal: Vec3,
    pub shape: usize,
}

#[derive(Clone, Copy, Debug)]
pub enum Shape {
    Sphere { centre: DVec3, radius: f64 },
    /// The parallelogram `corner + s·e0 + t·e1`, s, t ∈ [0, 1]; its normal is e0 × e1.
    Quad { corner: DVec3, e0: DVec3, e1: DVec3 },
}

impl Shape {
    pub fn sphere(centre: [f64; 3], radius: f64) -> Shape {
        Shape::Sphere { centre: DVec3::from_array(centre), radius }
    }

    pub fn quad(corner: [f64; 3], e0: [f64; 3], e1: [f64; 3]) -> Shape {
        Shape::Quad { corner: DVec3::from_array(corner), e0: DVec3::from_array(e0), e1: DVec3::from_array(e1) }
    }

    /// The nearest intersection with `t ∈ (t_min, t_max)` and the unit normal there
    /// (`dir` unit length): one shape alone, for tests (rendering uses [`Shapes`]).
    #[cfg(test)]
    pub fn intersect(&self, origin: DVec3, dir: DVec3, t_min: f64, t_max: f64) -> Option<(f64, DVec3)> {
        match *self {
            Shape::Sphere { centre, radius } => {
                let s = SphereData::new(centre, radius, 0);
                s.hit(origin, dir, t_min).filter(|&t| t < t_max).map(|t| (t, (origin + t * dir - centre) * s.inv_r))
            }
            Shape::Quad { corner, e0, e1 } => {
                let q = QuadData::new(corner, e0, e1, 0);
                let t = q.hit(origin, dir, t_min);
                (t < t_max).then_some((t, q.normal))
            }
        }
    }
}

/// The shapes prepared for intersection: spheres and quads in separate arrays, each with
/// the constants its test needs precomputed (r², 1/r; the unit normal, n·corner and the
/// dual vectors of the quad's edges), so the hot loop has no `match` and no per-test setup.
/// With ≤ 12 shapes, most of them walls around everything, this flat list is the
/// acceleration structure: a bounding-volume hierarchy would test about as many boxes as
/// there are shapes (smallpt's walls are spheres of radius 10⁵, whose boxes hold the
/// whole room). Not measured: argued.
///
/// Quads in a coordinate plane with edges along the other two axes — every quad of the
/// Cornell box — take a shorter test ([`AlignedQuad`]) in `nearest`, with the same result.
#[derive(Clone, Debug, Default)]
pub struct Shapes {
    spheres: Vec<SphereData>,
    /// The quads: first the aligned ones, those whose normal is ±x (`..ends[0]`), ±y
    /// (`ends[0]..ends[1]`) and ±z (`ends[1]..ends[2]`), then the others.
    quads: Vec<QuadData>,
    /// The aligned quads' short forms, `aligned[k]` for `quads[k]`.
    aligned: Vec<AlignedQuad>,
    ends: [usize; 3],
}

#[derive(Clone, Copy, Debug)]
struct SphereData {
    centre: DVec3,
    r2: f64,
    inv_r: f64,
    shape: usize,
}

#[derive(Clone, Copy, Debug)]
struct QuadData {
    corner: DVec3,
    /// Unit normal and its offset `n̂·corner`.
    normal: DVec3,
    plane: f64,
    /// `s = (p − corner)·dual0`, `t = (p − corner)·dual1`: the coordinates in the
    /// (e0, e1) basis, from `(p × e1)·n / |n|² = p·(e1 × n)/|n|²` and likewise.
    dual0: DVec3,
    dual1: DVec3,
    shape: usize,
    /// `Some(σ)` if every shape of the scene lies on the side `σ (n̂·x − plane) ≥ 0` of the
    /// quad's plane (σ = ±1): a wall of a convex room. Such a quad cannot block a segment
    /// between a point on that side and a point of the scene (both ends in one closed
    /// half-space: the segment meets the plane at most at an end), which a shadow ray
    /// checks with one dot product instead of the intersection (`Shapes::occluded`).
    bounds_scene: Option<f64>,
}

thread_local! {
    /// Rays traced by this thread (nearest-hit and shadow), for the summary's rays/s.
    static RAYS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// Rays traced so far by the calling thread.
pub fn rays_traced() -> u64 {
    RAYS.with(|r| r.get())
}

/// Adds `n` rays to the calling thread's count (the integrator counts a path's rays
/// locally and adds them once: a thread-local access per ray costs 2 % of the time).
pub fn count_rays(n: u64) {
    RAYS.with(|r| r.set(r.get() + n));
}

impl Shapes {
    pub fn new(shapes: &[Shape]) -> Shapes {
        let (mut spheres, mut quads) = (Vec::new(), Vec::new());
        for (k, s) in shapes.iter().enumerate() {
            match *s {
                Shape::Sphere { centre, radius } => spheres.push(SphereData::new(centre, radius, k)),
                Shape::Quad { corner, e0, e1 } => {
                    let mut q = QuadData::new(corner, e0, e1, k);
                    q.bounds_scene = scene_side(q.normal, q.plane, shapes);
                    quads.push(q);
                }
            }
        }
        Shapes::sorted(spheres, quads)
    }

    /// The quads ordered as `Shapes::quads` says, with their aligned forms.
    fn sorted(spheres: Vec<SphereData>, quads: Vec<QuadData>) -> Shapes {
        let mut keyed: Vec<(usize, QuadData, Option<AlignedQuad>)> = quads
            .into_iter()
            .map(|q| match AlignedQuad::new(&q) {
                Some((axis, a)) => (axis, q, Some(a)),
                None => (3, q, None),
            })
            .collect();
        keyed.sort_by_key(|&(axis, ..)| axis); // stable: the scene's order within a group
        let ends = [0, 1, 2].map(|axis| keyed.iter().filter(|&&(a, ..)| a <= axis).count());
        let aligned = keyed.iter().filter_map(|&(.., a)| a).collect();
        Shapes { spheres, quads: keyed.into_iter().map(|(_, q, _)| q).collect(), aligned, ends }
    }

    /// The nearest hit along `ray` with `t < t_max`.
    pub fn nearest(&self, ray: &Ray, t_max: f64) -> Option<Hit> {
        // Directions are unit length in f32; renormalised in f64 for the quadratic's b² − c.
        let (o, d) = (ray.origin.as_dvec3(), unit_f64(ray.direction));
        // Ray origins are offset from their surface by `offset(p)` (see `spawn`); a tenth
        // of that keeps the surface they left out of reach.
        let t_min = 0.1 * offset(ray.origin);
        // Which array and index won: normals are computed once, for the winner.
        let (mut t_best, mut best) = (t_max, None);
        for (k, s) in self.spheres.iter().enumerate() {
            if let Some(t) = s.hit(o, d, t_min)
                && t < t_best
            {
                (t_best, best) = (t, Some((true, k)));
            }
        }
        let (oa, da) = (o.to_array(), d.to_array());
        let mut nearer = |k: usize, t: f64| {
            if t < t_best {
                (t_best, best) = (t, Some((false, k)));
            }
        };
        let [x, y, z] = self.ends;
        for (k, q) in self.aligned[..x].iter().enumerate() {
            nearer(k, q.hit::<0>(oa, da, t_min));
        }
        for (k, q) in self.aligned[x..y].iter().enumerate() {
            nearer(x + k, q.hit::<1>(oa, da, t_min));
        }
        for (k, q) in self.aligned[y..z].iter().enumerate() {
            nearer(y + k, q.hit::<2>(oa, da, t_min));
        }
        for (k, q) in self.quads[z..].iter().enumerate() {
            nearer(z + k, q.hit(o, d, t_min));
        }
        let (is_sphere, k) = best?;
        let p = o + t_best * d;
        let (normal, shape) = if is_sphere {
            let s = &self.spheres[k];
            ((p - s.centre) * s.inv_r, s.shape)
        } else {
            (self.quads[k].normal, self.quads[k].shape)
        };
        Some(Hit { point: p.as_vec3(), normal: normal.as_vec3().normalize(), shape })
    }

    /// The same shapes without `shape`: what may block a shadow ray aimed at that light.
    pub fn without(&self, shape: usize) -> Shapes {
        Shapes::sorted(self.spheres.iter().copied().filter(|s| s.shape != shape).collect(), self.quads.iter().copied().filter(|q| q.shape != shape).collect())
    }

    /// Whether anything is hit on the segment from `o` along the unit `d` before `t_max`
    /// (a shadow ray: the first hit decides, the nearest is not needed), ignoring hits
    /// closer than a tenth of the surface offset at `o` (the surface the ray left).
    /// Precondition: the segment's end `o + t_max d` is in the scene's convex hull (a point
    /// of a shape, as a light sample is), or at least on the scene's side of every quad
    /// whose plane has the whole scene on one side: those walls are not intersected when
    /// `o` is on that side too (`QuadData::bounds_scene`).
    pub fn occluded(&self, o: DVec3, d: DVec3, t_max: f64) -> bool {
        let t_min = 0.1 * offset(o.as_vec3());
        self.spheres.iter().any(|s| s.hit(o, d, t_min).is_some_and(|t| t < t_max))
            || self.quads.iter().any(|q| {
                // A wall of the room cannot block a ray from inside it to a light.
                let inside = q.bounds_scene.is_some_and(|side| side * (q.normal.dot(o) - q.plane) >= 0.0);
                !inside && q.hit(o, d, t_min) < t_max
            })
    }
}

/// The dual vectors of a parallelogram's edges `e0`, `e1` in its plane: `q = s e0 + t e1`
/// gives `s = q·dual0`, `t = q·dual1` (Cramer's rule: with `n = e0 × e1`, `e1 × n / |n|²`
/// and `n × e0 / |n|²` are orthogonal to `e1` and `e0` and have unit dot products with
/// `e0` and `e1`).
pub fn edge_duals(e0: DVec3, e1: DVec3) -> (DVec3, DVec3) {
    let n = e0.cross(e1);
    let nn = n.length_squared();
    (e1.cross(n) / nn, n.cross(e0) / nn)
}

/// A unit f32 direction in f64, normalised there (its length is 1 only to f32 rounding,
/// and distances along it are measured in f64). The f32 directions the integrators pass
/// are unit to a few ulps, `|w|² = 1 + ε` with `|ε| < 10⁻⁶`, where `1/√(1 + ε) =
/// 1 − ε/2 + 3ε²/8` up to `5ε³/16 < 10⁻¹⁸`: a polynomial in place of the square root and
/// the division that every intersection and `Light::first_point` waited for (a fifth of
/// the latter's time in a profile). Any other vector is normalised the usual way.
#[inline]
pub fn unit_f64(w: Vec3) -> DVec3 {
    let d = w.as_dvec3();
    let e = d.length_squared() - 1.0;
    if e.abs() < 1e-6 { d * (1.0 - e * (0.5 - 0.375 * e)) } else { d.normalize() }
}

impl SphereData {
    /// The nearest `t > t_min` on the sphere: `|o + t d − c|² = r²` with `|d| = 1` gives
    /// `t = b ∓ √(b² − c)`, `b = d·(c − o)`, `c = |c − o|² − r²`. With early exits, as
    /// smallpt has them: 12 % faster on smallpt's scene than a branch-free form that gave
    /// t or ∞ (criterion, `cargo bench --bench pathtracer`, one run each).
    #[inline(always)]
    fn hit(&self, o: DVec3, d: DVec3, t_min: f64) -> Option<f64> {
        let oc = self.centre - o;
        let b = d.dot(oc);
        let disc = b * b - (oc.length_squared() - self.r2);
        if disc < 0.0 {
            return None;
        }
        let s = disc.sqrt();
        if b - s > t_min {
            Some(b - s)
        } else if b + s > t_min {
            Some(b + s)
        } else {
            None
        }
    }

    fn new(centre: DVec3, radius: f64, shape: usize) -> SphereData {
        SphereData { centre, r2: radius * radius, inv_r: 1.0 / radius, shape }
    }
}

impl QuadData {
    fn new(corner: DVec3, e0: DVec3, e1: DVec3, shape: usize) -> QuadData {
        let n = e0.cross(e1);
        let normal = n / n.length_squared().sqrt();
        let (dual0, dual1) = edge_duals(e0, e1);
        QuadData { corner, normal, plane: normal.dot(corner), dual0, dual1, shape, bounds_scene: None }
    }

    /// The `t > t_min` where the ray meets the parallelogram, or ∞ (also for a ray
    /// parallel to its plane: t is then ±∞ or NaN, and `t > t_min` or the coordinate
    /// tests fail).
    #[inline(always)]
    fn hit(&self, o: DVec3, d: DVec3, t_min: f64) -> f64 {
        let t = (self.plane - self.normal.dot(o)) / self.normal.dot(d);
        if !(t > t_min) {
            return f64::INFINITY;
        }
        let p = o + t * d - self.corner;
        let (s, u) = (p.dot(self.dual0), p.dot(self.dual1));
        if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&u) { t } else { f64::INFINITY }
    }
}

/// A quad in the plane `x_A = at` of a coordinate axis A whose edges run along the other
/// two axes (a rectangle of the Cornell box), with its coordinates
/// `s = (p_U − corner[0]) · scale[0]` and `t = (p_V − corner[1]) · scale[1]` along those
/// axes `U, V = A + 1, A + 2 (mod 3)`.
///
/// Its `hit` gives the same `t` as `QuadData::hit`, bit for bit: that test's normal is
/// `n̂ = ±e_A` (exactly: `AlignedQuad::new` checks), so `n̂·o = ±o_A`, `n̂·d = ±d_A` and
/// `plane = n̂·corner` with the products by 0 exact, and `(plane − n̂·o)/(n̂·d)` is
/// `(at − o_A)/d_A` with `at = ±plane`, rounding being symmetric under negation; each of
/// `(p − corner)·dualᵢ` has one non-zero term, the same product. (Signed zeros and
/// infinities may differ, where both tests return ∞.) It leaves out the two dot products
/// of the plane's t, the point's component along the normal, and the terms by 0 of each
/// coordinate: 10 of the general test's 31 floating-point operations remain. Only the
/// order in which `nearest` visits quads changes, and with it which of two quads wins at
/// exactly equal `t` (a ray through their common edge, where either answer is right).
#[derive(Clone, Copy, Debug)]
pub struct AlignedQuad {
    at: f64,
    corner: [f64; 2],
    scale: [f64; 2],
}

impl AlignedQuad {
    /// The aligned form of `q` and its axis A, if `q`'s normal is exactly ±e_A and each of
    /// its duals lies along one of the other axes.
    fn new(q: &QuadData) -> Option<(usize, AlignedQuad)> {
        AlignedQuad::from_parts(q.corner, q.normal, (q.dual0, q.dual1))
    }

    /// The same from a quad's corner, unit normal and edge duals (a quad light's, whose
    /// first point along a direction is the same test, `Light::first_point`).
    pub fn from_parts(corner: DVec3, normal: DVec3, (dual0, dual1): (DVec3, DVec3)) -> Option<(usize, AlignedQuad)> {
        let n = normal.to_array();
        let axis = (0..3).find(|&a| n[a].abs() == 1.0)?;
        // |n̂_A| = 1 after rounding does not make the others 0 (a tilt of 10⁻⁹ leaves them
        // ~10⁻⁹); the argument needs them exactly 0.
        if (0..3).any(|i| i != axis && n[i] != 0.0) {
            return None;
        }
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        let (k0, k1) = (dual0.to_array(), dual1.to_array());
        // The axis a dual lies along: its one non-zero component, if it has one.
        let along = |k: [f64; 3]| {
            let mut nonzero = (0..3).filter(|&i| k[i] != 0.0);
            nonzero.next().filter(|_| nonzero.next().is_none())
        };
        let scale = match (along(k0)?, along(k1)?) {
            (i, j) if (i, j) == (u, v) => [k0[u], k1[v]],
            (i, j) if (i, j) == (v, u) => [k1[u], k0[v]],
            _ => return None,
        };
        let c = corner.to_array();
        Some((axis, AlignedQuad { at: n[axis] * normal.dot(corner), corner: [c[u], c[v]], scale }))
    }

    /// `hit` for a run-time axis.
    #[inline]
    pub fn hit_on(&self, axis: usize, o: [f64; 3], d: [f64; 3], t_min: f64) -> f64 {
        match axis {
            0 => self.hit::<0>(o, d, t_min),
            1 => self.hit::<1>(o, d, t_min),
            _ => self.hit::<2>(o, d, t_min),
        }
    }

    /// `QuadData::hit` of the quad this was made from, for a quad of axis `A`.
    #[inline(always)]
    fn hit<const A: usize>(&self, o: [f64; 3], d: [f64; 3], t_min: f64) -> f64 {
        let (u, v) = ((A + 1) % 3, (A + 2) % 3);
        let t = (self.at - o[A]) / d[A];
        if !(t > t_min) {
            return f64::INFINITY;
        }
        let s = (o[u] + t * d[u] - self.corner[0]) * self.scale[0];
        let w = (o[v] + t * d[v] - self.corner[1]) * self.scale[1];
        if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&w) { t } else { f64::INFINITY }
    }
}

/// The side σ = ±1 of the plane `n̂·x = plane` on which every one of `shapes` lies
/// (`σ (n̂·x − plane) ≥ 0` for all their points: a quad's four corners, a sphere's
/// nearest and farthest points), if there is one. Shapes that touch the plane (walls
/// meeting at an edge) lie on both sides; a shape that pokes through by more than
/// rounding (10⁻¹² of the scene's coordinates) makes it `None`.
fn scene_side(n: DVec3, plane: f64, shapes: &[Shape]) -> Option<f64> {
    let (mut lo, mut hi, mut scale) = (f64::INFINITY, f64::NEG_INFINITY, plane.abs());
    let mut extend = |distance: f64, size: f64| {
        lo = lo.min(distance);
        hi = hi.max(distance);
        scale = scale.max(size);
    };
    for s in shapes {
        match *s {
            Shape::Sphere { centre, radius } => {
                let d = n.dot(centre) - plane;
                extend(d - radius, centre.abs().max_element() + radius);
                extend(d + radius, 0.0);
            }
            Shape::Quad { corner, e0, e1 } => {
                for p in [corner, corner + e0, corner + e1, corner + e0 + e1] {
                    extend(n.dot(p) - plane, p.abs().max_element());
                }
            }
        }
    }
    let slack = 1e-12 * scale;
    if lo >= -slack {
        Some(1.0)
    } else if hi <= slack {
        Some(-1.0)
    } else {
        None
    }
}

/// How far a new ray's origin is pushed off the surface it leaves: 10⁻⁶ (1 + max |pᵢ|).
///
/// Large enough: a hit point is computed in f64 and rounded to f32, which moves it off
/// the true surface by at most √3 · 2⁻²⁴ max |pᵢ| ≈ 1.0e-7 max |pᵢ|, and its f32 normal
/// is off by ~1e-7 rad; the offset is ten times that, so the new origin is on the right
/// side of the surface, and the next intersection ignores hits closer than a tenth of it.
///
/// Small enough: every ray of a vertex starts from the pushed-off point, so the renderer
/// estimates the light arriving *there*, not at the surface. Light falls off with
/// distance, so the offset is a bias of about 2 · offset / d relative for a light at
/// distance d: smallpt's ε of 10⁻⁴, used before, brightened the direct-sphere scene by
/// 0.015 % (10 standard errors at 16 384 spp, measured); 10⁻⁶ leaves ≲ 10⁻⁶.
pub fn offset(p: Vec3) -> f64 {
    1e-6 * (1.0 + p.abs().max_element() as f64)
}

/// The point `p` of a surface pushed off it along `n` (the side a ray leaves by), where
/// rays leaving `p` start.
pub fn lift(p: Vec3, n: Vec3) -> Vec3 {
    p + n * offset(p) as f32
}

/// A ray leaving `p` in direction `d`, from `p` pushed off the surface with normal `n` to
/// the side `d` goes.
pub fn spawn(p: Vec3, n: Vec3, d: Vec3) -> Ray {
    let side = if d.dot(n) >= 0.0 { n } else { -n };
    Ray { origin: lift(p, side), direction: d }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `unit_f64` against f64 normalisation: f32 unit vectors (from `uniform_sphere`, and
    /// normalised sums of them, unit to a few f32 ulps) within 4 f64 ulps of the
    /// normalised vector (the series' error is below 10⁻¹⁸, the rest is the rounding of
    /// a handful of f64 operations), and vectors far from unit normalised the usual way.
    /// Without the ε² term it fails (checked: ε reaches a few 10⁻⁷ here, so the term is
    /// up to ~10⁻¹³); a wrong ε term is off by ~10⁻⁷.
    #[test]
    fn unit_f64_is_the_normalised_vector() {
        use pathmath::sequence::{Independent, Sampler};
        let mut rng = Independent::new(29);
        let mut worst = 0.0f64;
        for i in 0..20_000u32 {
            rng.start(0, i);
            let (a, b) = (pathmath::sampling::uniform_sphere(rng.next_2d()), pathmath::sampling::uniform_sphere(rng.next_2d()));
            for w in [a, (a + b).normalize_or(a), a * 3.0, a * 0.25] {
                let (got, want) = (unit_f64(w), w.as_dvec3().normalize());
                let err = (got - want).abs().max_element();
                assert!(err.is_finite(), "{w}: {got}");
                worst = worst.max(err);
            }
        }
        assert!(worst <= 4.0 * f64::EPSILON, "worst {worst:e}");
    }

    #[test]
    fn spheres_and_quads_are_hit_where_expected() {
        let s = Shape::sphere([0.0, 0.0, -5.0], 1.0);
        let (t, n) = s.intersect(DVec3::ZERO, DVec3::NEG_Z, 1e-9, f64::INFINITY).unwrap();
        assert!((t - 4.0).abs() < 1e-12 && (n - DVec3::Z).length() < 1e-12);
        // From inside: the far side.
        let (t, _) = s.intersect(DVec3::new(0.0, 0.0, -5.0), DVec3::X, 1e-9, f64::INFINITY).unwrap();
        assert!((t - 1.0).abs() < 1e-12);
        // smallpt's wall: radius 1e5, the room inside it; from x = 50 the wall is at
        // x = 1 behind and x = 2·10⁵ + 1 ahead — exact in f64.
        let wall = Shape::sphere([1e5 + 1.0, 40.8, 81.6], 1e5);
        let (t, _) = wall.intersect(DVec3::new(50.0, 40.8, 81.6), DVec3::X, 1e-9, f64::INFINITY).unwrap();
        assert!((t - (2e5 + 1.0 - 50.0)).abs() < 1e-6, "{t}");
        let (t, _) = wall.intersect(DVec3::new(50.0, 40.8, 81.6), DVec3::NEG_X, 1e-9, f64::INFINITY).unwrap();
        assert!((t - 49.0).abs() < 1e-6, "{t}");
        let q = Shape::quad([-1.0, -1.0, -2.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]);
        assert!(q.intersect(DVec3::ZERO, DVec3::NEG_Z, 1e-9, f64::INFINITY).is_some());
        assert!(q.intersect(DVec3::new(1.5, 0.0, 0.0), DVec3::NEG_Z, 1e-9, f64::INFINITY).is_none());
    }

    /// The textbook intersections, written independently of `SphereData`/`QuadData`:
    /// the quadratic's two roots in turn, and the plane's t with the hit point's
    /// coordinates from Cramer's rule in the (e0, e1) basis.
    fn reference(s: &Shape, o: DVec3, d: DVec3, t_min: f64) -> Option<(f64, DVec3)> {
        match *s {
            Shape::Sphere { centre, radius } => {
                let oc = o - centre;
                let (b, c) = (oc.dot(d), oc.length_squared() - radius * radius);
                let disc = b * b - c;
                if disc < 0.0 {
                    return None;
                }
                let t = [-b - disc.sqrt(), -b + disc.sqrt()].into_iter().find(|&t| t > t_min)?;
                Some((t, (o + t * d - centre) / radius))
            }
            Shape::Quad { corner, e0, e1 } => {
                let n = e0.cross(e1);
                let t = (corner - o).dot(n) / d.dot(n);
                if !(t > t_min && t.is_finite()) {
                    return None;
                }
                let p = o + t * d - corner;
                let nn = n.length_squared();
                let (a, b) = (p.cross(e1).dot(n) / nn, e0.cross(p).dot(n) / nn);
                ((0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b)).then(|| (t, n / nn.sqrt()))
            }
        }
    }

    #[test]
    fn the_prepared_list_agrees_with_each_shape_alone() {
        // `Shapes` (precomputed constants, branch-free tests, spheres before quads) must
        // find the same nearest hit as the textbook test of each shape on its own, and
        // `occluded` must agree with it. Rays: 30 000 from points inside smallpt's room, inside a box of quads and around it
        // (the Cornell walls plus two spheres), in directions from a fixed-seed `Independent` sampler.
        use pathmath::sequence::{Independent, Sampler};
        let smallpt = [
            Shape::sphere([1e5 + 1.0, 40.8, 81.6], 1e5),
            Shape::sphere([-1e5 + 99.0, 40.8, 81.6], 1e5),
            Shape::sphere([50.0, 40.8, 1e5], 1e5),
            Shape::sphere([50.0, 40.8, -1e5 + 170.0], 1e5),
            Shape::sphere([50.0, 1e5, 81.6], 1e5),
            Shape::sphere([50.0, -1e5 + 81.6, 81.6], 1e5),
            Shape::sphere([27.0, 16.5, 47.0], 16.5),
            Shape::sphere([73.0, 16.5, 78.0], 16.5),
            Shape::sphere([50.0, 681.6 - 0.27, 81.6], 600.0),
        ];
        let boxed = [
            Shape::quad([-1.0, 0.0, -1.0], [2.0, 0.0, 0.0], [0.0, 0.0, 2.0]),
            Shape::quad([-1.0, 2.0, -1.0], [2.0, 0.0, 0.0], [0.0, 0.0, 2.0]),
            Shape::quad([-1.0, 0.0, -1.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]),
            Shape::quad([-1.0, 0.0, -1.0], [0.0, 0.0, 2.0], [0.0, 2.0, 0.0]),
            Shape::quad([1.0, 0.0, -1.0], [0.0, 0.0, 2.0], [0.0, 2.0, 0.0]),
            Shape::sphere([-0.45, 0.4, -0.35], 0.4),
            Shape::sphere([0.45, 0.4, 0.35], 0.4),
        ];
        let mut rng = Independent::new(17);
        let mut ray_index = 0;
        // The box's origins: 10 000 in it or below its floor (y from −0.99: a third of them
        // under the floor), and 10 000 in a box twice its size around it (7/8 of them
        // outside its walls). From outside, a wall blocks rays into the box.
        for (shapes, lo, hi) in [(&smallpt[..], Vec3::new(2.0, 1.0, 1.0), Vec3::new(98.0, 80.0, 169.0)), (&boxed[..], Vec3::splat(-0.99), Vec3::new(0.99, 1.99, 0.99)), (&boxed[..], Vec3::new(-2.0, -1.0, -2.0), Vec3::new(2.0, 3.0, 2.0))] {
            let prepared = Shapes::new(shapes);
            // Blocked segments checked, and among them those blocked by a wall of the room
            // seen from outside it (the case the culling must not skip).
            let (mut blocked, mut by_a_wall_from_outside) = (0, 0);
            for _ in 0..10_000 {
                rng.start(0, ray_index);
                ray_index += 1;
                let o = lo + (hi - lo) * Vec3::new(rng.next_1d(), rng.next_1d(), rng.next_1d());
                let d = pathmath::sampling::uniform_sphere(rng.next_2d());
                let ray = Ray { origin: o, direction: d };
                let (od, dd) = (o.as_dvec3(), d.as_dvec3().normalize());
                let t_min = 0.1 * offset(o);
                let alone = shapes.iter().enumerate().filter_map(|(k, s)| reference(s, od, dd, t_min).map(|(t, n)| (t, n, k))).min_by(|a, b| a.0.total_cmp(&b.0));
                let hit = prepared.nearest(&ray, f64::INFINITY);
                match (alone, hit) {
                    (None, None) => {}
                    (Some((t, n, k)), Some(h)) => {
                        assert_eq!(h.shape, k, "ray {o} {d}");
                        // Both in f64 from the same t; the point and normal are rounded to
                        // f32 (relative 6e-8 of |p| ≤ 10⁵ in smallpt's walls' hits).
                        let p = (od + t * dd).as_vec3();
                        assert!((h.point - p).length() <= 1e-6 * (1.0 + p.length()), "{} vs {p}", h.point);
                        assert!((h.normal - n.as_vec3()).length() < 1e-5, "{} vs {n}", h.normal);
                        // Shadow rays: not blocked before the hit or half of it; blocked by it
                        // on the way to the next point of the scene along the ray, if there
                        // is one (`occluded` needs its segment to end in the scene: the walls
                        // of a room are not tested from inside; origins outside the box test
                        // that they still block from outside).
                        assert!(!prepared.occluded(od, dd, t * (1.0 - 1e-6)) && !prepared.occluded(od, dd, 0.5 * t), "ray {o} {d}, t = {t}");
                        let next = shapes.iter().filter_map(|s| reference(s, od, dd, t * (1.0 + 1e-6)).map(|(t, _)| t)).min_by(f64::total_cmp);
                        if let Some(t2) = next {
                            assert!(prepared.occluded(od, dd, t2 * (1.0 - 1e-6)), "ray {o} {d}, t = {t}, next {t2}");
                            blocked += 1;
                            let wall = prepared.quads.iter().find(|q| q.shape == k).and_then(|q| q.bounds_scene.map(|side| side * (q.normal.dot(od) - q.plane) < 0.0));
                            by_a_wall_from_outside += (wall == Some(true)) as usize;
                        }
                        // Without the shape that is hit first, only what lies beyond it.
                        assert!(!prepared.without(k).occluded(od, dd, t * 0.999), "ray {o} {d}, t = {t}");
                    }
                    (a, b) => panic!("ray {o} {d}: alone {a:?}, prepared {b:?}"),
                }
            }
            println!("blocked segments checked: {blocked}, by a wall seen from outside: {by_a_wall_from_outside}");
            // Not tolerances: floors that keep the blocked branch, and in the box the
            // culling's hard case, exercised (at this seed 10 000, 1700 and 1172 blocked
            // segments, 731 and 979 of the box's by a wall seen from outside): an origin
            // region that stopped reaching them would drop these to 0, and the checks above
            // would pass vacuously.
            assert!(blocked > 1000, "only {blocked} blocked segments checked");
            if lo.x < 0.0 {
                assert!(by_a_wall_from_outside > 100, "only {by_a_wall_from_outside} segments blocked by a wall seen from outside");
            }
        }
        // The five walls of the box bound it. A quad poking through the floor does not,
        // and the floor then no longer does; the other four still do.
        assert!(Shapes::new(&boxed).quads.iter().all(|q| q.bounds_scene.is_some()));
        let mut poked = boxed.to_vec();
        poked.push(Shape::quad([0.0, -0.5, -0.5], [0.0, 1.5, 0.0], [0.0, 0.0, 1.0]));
        let mut bounding: Vec<usize> = Shapes::new(&poked).quads.iter().filter(|q| q.bounds_scene.is_some()).map(|q| q.shape).collect();
        bounding.sort_unstable();
        assert_eq!(bounding, [1, 2, 3, 4], "ceiling, back, left and right");
    }

    /// `AlignedQuad::hit` must return what `QuadData::hit` returns, bit for bit (the
    /// module's argument: same operations on the non-zero terms), for quads of every axis,
    /// both orientations of the normal and both orders of the edges, random sizes and
    /// corners; from random origins, half of the rays in random directions with one or
    /// two components set to exactly 0 (parallel to the plane, or along an edge: the
    /// cases of ±0 and ∞), half aimed at the quad or just beside it (a quarter of those at
    /// an edge). No tolerance: any other operation order shows as a different last bit
    /// somewhere in 200 000 tests, or at the edges as a different verdict (mutants that
    /// swap the two scales, take `(at − o)·(1/d)` or add `o − corner` before `t d` fail;
    /// checked. `(o − at)/(−d)` passes: it is the same number). Also: `new` refuses what
    /// is not aligned, and every quad of the Cornell box is aligned, so this is the test
    /// its renders use.
    #[test]
    fn aligned_quads_hit_exactly_where_the_general_test_does() {
        use pathmath::sequence::{Independent, Sampler};
        let mut rng = Independent::new(43);
        let (mut hits, mut index) = (0, 0);
        for trial in 0..2000u32 {
            rng.start(1, trial);
            let axis = (trial % 3) as usize;
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let unit = |i: usize| DVec3::from_array(std::array::from_fn(|j| f64::from(u8::from(i == j))));
            let (a, b) = (0.1 + 3.0 * rng.next_1d() as f64, 0.1 + 3.0 * rng.next_1d() as f64);
            let (mut e0, mut e1) = (unit(u) * a, unit(v) * b);
            if trial % 2 == 1 {
                (e0, e1) = (e1, e0); // the normal flips
            }
            if trial % 4 >= 2 {
                e0 = -e0; // flips again, and the corner is at the other end of that edge
            }
            let corner = (DVec3::new(rng.next_1d() as f64, rng.next_1d() as f64, rng.next_1d() as f64) - 0.5) * 4.0;
            let q = QuadData::new(corner, e0, e1, 0);
            let (got_axis, aligned) = AlignedQuad::new(&q).expect("an axis-aligned rectangle");
            assert_eq!(got_axis, axis);
            for _ in 0..100 {
                rng.start(2, index);
                index += 1;
                let o = (DVec3::new(rng.next_1d() as f64, rng.next_1d() as f64, rng.next_1d() as f64) - 0.5) * 8.0;
                let mut d = pathmath::sampling::uniform_sphere(rng.next_2d()).as_dvec3().to_array();
                match index % 8 {
                    0 => d[axis] = 0.0,
                    1 => (d[axis], d[u]) = (0.0, 0.0),
                    2 => d[u] = 0.0,
                    3 => (d[u], d[v]) = (0.0, 0.0),
                    // Aimed at the quad's plane, at a point of the quad grown by a fifth
                    // of each edge on every side (hits and misses), or at one of its
                    // edges, where a coordinate is 0 or 1 up to rounding and a rounding
                    // that differs shows as a different verdict.
                    k => {
                        let (mut s, w) = (rng.next_1d() as f64 * 1.4 - 0.2, rng.next_1d() as f64 * 1.4 - 0.2);
                        if k == 4 {
                            s = (s > 0.5) as u8 as f64;
                        }
                        d = (corner + s * e0 + w * e1 - o).to_array();
                    }
                }
                let d = DVec3::from_array(d).normalize();
                let t_min = 0.1 * offset(o.as_vec3());
                let (general, short) = (q.hit(o, d, t_min), aligned.hit_on(axis, o.to_array(), d.to_array(), t_min));
                assert_eq!(general.to_bits(), short.to_bits(), "axis {axis}, e0 {e0}, e1 {e1}, corner {corner}: ray {o} {d}");
                hits += general.is_finite() as usize;
            }
        }
        // A floor, not a tolerance: about a quarter of the rays hit (half are aimed, and
        // (1/1.4)² of those at the quad); a ray set that stopped reaching the quads would
        // leave only ∞ = ∞ to compare.
        assert!(hits > 20_000, "only {hits} hits");
        // Not aligned: tilted (Veach's plates), tilted by 10⁻⁹ (its normal's y is −1
        // exactly and its z is not 0; its second dual is off the axes too), or in a
        // coordinate plane but rotated in it.
        let tilted = QuadData::new(DVec3::ZERO, DVec3::X, DVec3::new(0.0, 0.6, 0.8), 0);
        let barely = QuadData::new(DVec3::ZERO, DVec3::new(2.0, 0.0, 0.0), DVec3::new(0.0, 1e-9, 2.0), 0);
        assert!(barely.normal.y == -1.0 && barely.normal.z != 0.0, "{}", barely.normal);
        let rotated = QuadData::new(DVec3::ZERO, DVec3::new(0.6, 0.8, 0.0), DVec3::new(-0.8, 0.6, 0.0), 0);
        assert!([tilted, barely, rotated].iter().all(|q| AlignedQuad::new(q).is_none()));
        let cornell = crate::scenes::cornell((8, 8));
        assert_eq!(cornell.shapes.aligned.len(), cornell.shapes.quads.len(), "every Cornell quad is aligned");
    }
}
