//! §1.4 / §1.5 — Area lights sampled from a shading point: a direction towards the
//! light, the point of the light it aims at, and the density of that direction per solid
//! angle.
//!
//! Next-event estimation integrates the light arriving at a point `p` over the directions
//! that see a light, `∫ f(ωi) L(ωi) cos θi dωi`, and estimates it by `f L cos θi / p(ωi)`
//! with `ωi` drawn from the light. Two things make that unbiased and MIS-ready:
//! `pdf(p, ωi)` must be *exactly* the density with which `sample(p, u)` returns `ωi`
//! (a BSDF-sampled ray that hits the light asks for it, for the MIS weight), and it must
//! be positive wherever the light is. Each light here is therefore a warp of the unit
//! square onto directions, `sample` and `pdf` side by side, and [`LightFromPoint`] is a
//! [`Warp`] that [`crate::testing::verify`] checks (tests/light.rs does, from points a
//! few millimetres away, edge-on, inside and far away).
//!
//! # The quad
//!
//! A parallelogram `corner + s e0 + t e1` (s, t ∈ [0, 1]) emitting from both faces.
//!
//! * **By solid angle** near a rectangle (within one diagonal of its centre):
//!   [`SphericalRectangle`] (Ureña et al. 2013), `p(ω) = 1/Ω`. A light sample's weight
//!   `f L cos θi Ω` is then bounded however close the point, or however edge-on the
//!   light; area sampling's `f L cos θi cos θl A / d²` is not (on the Cornell box's
//!   ceiling beside its light, area sampling's per-path σ was 20× the mean).
//! * **By area** farther away, and for parallelograms that are not rectangles: a point
//!   `q` uniform on the quad, `p_A = 1/A`, turned into a density per solid angle by
//!   `dω = |cos θl| dA / d²` (chapter 1.3): `p(ω) = d² / (A |cos θl|)`. Far from the
//!   light `d² / cos θl` hardly varies over it, and area sampling costs a tenth as much.
//!
//! Which one is used is a function of `p` alone, so `sample` and `pdf` always agree.
//!
//! # The sphere
//!
//! * **From outside**, uniform in the cone of directions it subtends:
//!   `sin² θmax = r²/d²`, `1 − cos θmax = sin² θmax / (1 + √(1 − sin² θmax))` (no
//!   cancellation for distant lights), `p(ω) = 1 / (2π (1 − cos θmax))`. Every direction
//!   of the cone meets the sphere, and its first point is where the light sample aims.
//! * **From inside** (a furnace), uniform over the sphere of directions, `1/(4π)`; the
//!   point is where the direction leaves the sphere.
//! * **With a visible cap** ([`SphereLight::with_visible_cap`]): a light mostly hidden
//!   inside a wall, as smallpt's (a sphere of radius 600 of which a cap of radius 18
//!   pokes through the ceiling), wastes most cone samples on the wall. A defensive
//!   mixture (Hesterberg 1995) samples a point of the cap by area with probability
//!   `1 − α` and the cone with probability `α = 0.1`:
//!   `p(ω) = α/Ω_cone + (1 − α) d² / (r² Ω_cap |cos θl|)` where the direction first
//!   meets the sphere on the cap, `α/Ω_cone` elsewhere in the cone. It is positive on
//!   the whole cone, so a cap that is too small costs variance, never bias. A cap point
//!   on the sphere's far side from `p` (its direction meets the sphere first elsewhere)
//!   is refused, `None`: the density above is then that of the directions returned,
//!   and integrates to the probability of not being refused, which next-event estimation
//!   needs no more than (a refused sample contributes 0, and `E[f/p]` is still `∫ f`).
//!
//! # Emission: where light paths start
//!
//! Bidirectional path tracing and light tracing start paths at the light:
//! [`Light::sample_emission`] draws a point of the light (uniform by area, `p_A = 1/A`;
//! on a visible cap, by area over the cap), a face (a quad's two, ½ each; a sphere's
//! the one the eye is on) and a direction cosine-distributed on that face,
//! `p_ω = P(face) |cos θ| / π` (pbrt-v4's `SampleLe` and `PDF_Le`). With the light's
//! radiance L, a path's starting weight is `L |cos θ| / (p_A p_ω) = L π A / P(face)`:
//! E of it is `π A L` per face, the power the light emits (`tests/light.rs` checks both
//! densities as warps and this power).
//!
//! # The environment
//!
//! [`EnvironmentLight`]: radiance from infinitely far away, an RGB lat-long image
//! sampled by its luminance through [`crate::sampling::EnvironmentMap`] and placed in the
//! world by a [`crate::frame::Frame`]. Its sample has no point (a shadow ray towards it
//! runs to infinity), and its radiance depends on the direction, so it is a type of its
//! own beside [`Light`], whose lights are shapes of constant radiance.
//!
//! # Precision and rounding
//!
//! Light geometry and the light point are f64 (`DVec3`), as a renderer's scene
//! description often is (smallpt's walls are spheres of radius 10⁵); the shading point,
//! directions and densities are f32, as every warp's. A direction rounded to f32 can land
//! a hair outside the light: `sample` then pulls it back inside (only such samples move),
//! so no sample has density 0, whatever `u` is, edges and corners of the square included.
//!
//! ```
//! use pathmath::glam::{DVec3, Vec2, Vec3};
//! use pathmath::light::{Light, QuadLight};
//!
//! // The Cornell box's light, 0.5 × 0.5, facing down from y = 1.98.
//! let quad = QuadLight::new(DVec3::new(-0.25, 1.98, -0.25), DVec3::new(0.5, 0.0, 0.0), DVec3::new(0.0, 0.0, 0.5)).unwrap();
//! let light = Light::Quad(quad);
//! let p = Vec3::new(0.1, 1.5, 0.0); // within one diagonal of the light: by solid angle
//! let s = light.sample(p, Vec2::new(0.3, 0.8)).unwrap();
//! // The density `pdf` gives is the sample's own, and the direction aims at the point.
//! assert_eq!(light.pdf(p, s.wi), s.pdf);
//! assert!((s.point - p.as_dvec3()).normalize().dot(s.wi.as_dvec3()) > 1.0 - 1e-6);
//! // By solid angle here: the density is 1 / Ω, Ω the solid angle the light subtends.
//! let omega = light.solid_angle(p);
//! assert!((s.pdf as f64 * omega - 1.0).abs() < 1e-5);
//! ```

mod environment;
mod lights;

pub use environment::{EnvironmentLight, EnvironmentSample, luminance};
pub use lights::{AreaLight, LiSample, LightChoice, Lights, bounding_sphere};

use glam::{DVec3, Vec2, Vec3};

#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use crate::sampling::{
    Domain, Oriented, SphericalRectangle, UniformCone, Warp, cosine_hemisphere, pull_inside,
    uniform_sphere,
};
use crate::shape::{Quad, Shape, ShapeError, Sphere};
use crate::solid_angle::{one_minus_cos_from_sin2, sphere_cone_seen_from};

/// The probability of drawing from the whole cone when a sphere light has a visible cap.
pub const DEFENSIVE: f64 = 0.1;

/// A light sample: the unit direction from the shading point, the point of the light it
/// aims at (the first point of the light along `wi`), and the solid-angle density of
/// `wi`, > 0 and finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// The unit direction towards the light.
    pub wi: Vec3,
    /// The light's point that `wi` first meets (where a shadow ray ends).
    pub point: DVec3,
    /// The density of `wi` per solid angle.
    pub pdf: f32,
}

/// Why a light could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightError {
    /// Its shape could not be built (a light is a [`crate::shape`] that emits).
    Shape(ShapeError),
    /// A visible cap's axis is not a unit vector, or its `1 − cos` is not in `(0, 2]`.
    Cap,
    /// A radiance with a negative, NaN or infinite channel (the light's index).
    Radiance(usize),
    /// Two lights claim one shape of the scene (the second light's index).
    ShapeIndex(usize),
    /// The choice by power found no light with power, or a scene radius not finite and
    /// > 0.
    Power,
}

impl core::fmt::Display for LightError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            LightError::Shape(e) => write!(f, "a light's shape: {e}"),
            LightError::Cap => write!(
                f,
                "a visible cap needs a unit axis and a 1 − cos in (0, 2]: the cap is empty or its axis is not a direction"
            ),
            LightError::Radiance(k) => {
                write!(
                    f,
                    "light {k}: a radiance must be finite and ≥ 0 in every channel"
                )
            }
            LightError::ShapeIndex(k) => {
                write!(f, "light {k}: its shape is already another light's")
            }
            LightError::Power => write!(
                f,
                "choosing lights by power needs a light with power and a finite scene radius > 0"
            ),
        }
    }
}

impl core::error::Error for LightError {}

impl From<ShapeError> for LightError {
    fn from(e: ShapeError) -> LightError {
        LightError::Shape(e)
    }
}

/// A parallelogram light emitting from both faces (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadLight {
    quad: Quad,
}

/// A sphere light, optionally with the cap of it that the scene can see.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereLight {
    sphere: Sphere,
    /// The visible cap: outward normals within `acos(1 − one_minus_cos)` of `axis`.
    cap: Option<(DVec3, f64)>,
}

/// A light of either shape.
///
/// ```
/// use pathmath::glam::{DVec3, Vec2, Vec3};
/// use pathmath::light::{Light, QuadLight};
///
/// // A 1 × 1 ceiling light 1 above a floor point, which samples it by solid angle.
/// let light = Light::Quad(QuadLight::new(DVec3::new(-0.5, 1.0, -0.5), DVec3::X, DVec3::Z).unwrap());
/// let p = Vec3::ZERO;
/// let s = light.sample(p, Vec2::new(0.3, 0.8)).unwrap();
/// // The point is on the light's plane to f64 rounding; pdf and the sample's pdf are the same
/// // f32 value up to the direction's rounding (10⁻⁴ is generous); 1/Ω to the f32 rounding
/// // of the pdf (10⁻⁷) against an f64 solid angle by another route.
/// assert!((s.point.y - 1.0).abs() < 1e-9); // the point the direction aims at
/// assert!((light.pdf(p, s.wi) / s.pdf - 1.0).abs() < 1e-4);
/// assert!((s.pdf as f64 * light.solid_angle(p) - 1.0).abs() < 1e-5); // pdf = 1/Ω
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// A parallelogram.
    Quad(QuadLight),
    /// A sphere.
    Sphere(SphereLight),
}

/// The quad as a light.
impl From<Quad> for QuadLight {
    fn from(quad: Quad) -> QuadLight {
        QuadLight { quad }
    }
}

/// The sphere as a light (no visible cap).
impl From<Sphere> for SphereLight {
    fn from(sphere: Sphere) -> SphereLight {
        SphereLight { sphere, cap: None }
    }
}

/// The shape as a light: a quad's [`QuadLight`], a sphere's [`SphereLight`].
impl From<Shape> for Light {
    fn from(shape: Shape) -> Light {
        match shape {
            Shape::Quad(q) => Light::Quad(q.into()),
            Shape::Sphere(s) => Light::Sphere(s.into()),
        }
    }
}

impl QuadLight {
    /// The parallelogram `corner + s e0 + t e1`, s, t ∈ [0, 1]; its normal is `e0 × e1`
    /// normalised (it emits from both faces).
    ///
    /// # Errors
    ///
    /// [`LightError::Shape`] with the reason [`Quad::new`] gives.
    pub fn new(corner: DVec3, e0: DVec3, e1: DVec3) -> Result<QuadLight, LightError> {
        Ok(Quad::new(corner, e0, e1)?.into())
    }

    /// The quad.
    #[must_use]
    pub fn quad(&self) -> &Quad {
        &self.quad
    }

    /// The area `|e0 × e1|`.
    #[must_use]
    pub fn area(&self) -> f64 {
        self.quad.area()
    }

    /// The unit normal `e0 × e1 / |e0 × e1|`.
    #[must_use]
    pub fn normal(&self) -> DVec3 {
        self.quad.normal()
    }

    /// The point `corner + u.x e0 + u.y e1`: uniform by area, density `1/A`.
    #[must_use]
    pub fn point(&self, u: Vec2) -> DVec3 {
        self.quad.point(u.x as f64, u.y as f64)
    }

    /// The distance `t > 0` along the unit direction `d` from `o` at which the ray meets
    /// the quad (edges included), if it does.
    #[must_use]
    pub fn intersect(&self, o: DVec3, d: DVec3) -> Option<f64> {
        self.quad.intersect(o, d, f64::INFINITY)
    }

    /// The spherical rectangle the quad subtends from `p`, when it is sampled by solid
    /// angle there: a rectangle within one diagonal of its centre.
    fn rectangle(&self, p: Vec3) -> Option<SphericalRectangle> {
        let (e0, e1) = self.quad.edges();
        let to_centre = self.quad.centre() - p.as_dvec3();
        if to_centre.length_squared() > e0.length_squared() + e1.length_squared() {
            return None;
        }
        SphericalRectangle::new(p, self.quad.corner(), e0, e1)
    }

    /// The point of the quad that the direction `w` from `o` meets, kept on the quad if
    /// rounding puts it a hair outside (for a `w` known to meet it).
    fn plane_point(&self, o: DVec3, w: Vec3) -> DVec3 {
        let d = w.as_dvec3();
        let (s, v) = self
            .quad
            .coordinates(o + d * self.quad.plane_distance(o, d));
        self.quad.point(s.clamp(0.0, 1.0), v.clamp(0.0, 1.0))
    }

    /// The area density at the first point `d` from `o` meets: `d² / (A |cos θl|)`.
    fn area_density(&self, t: f64, d: DVec3) -> f64 {
        t * t / (self.quad.area() * self.quad.normal().dot(d).abs())
    }
}

impl SphereLight {
    /// A sphere of radius `radius` about `centre`.
    ///
    /// # Errors
    ///
    /// [`LightError::Shape`] with the reason [`Sphere::new`] gives.
    pub fn new(centre: DVec3, radius: f64) -> Result<SphereLight, LightError> {
        Ok(Sphere::new(centre, radius)?.into())
    }

    /// The same sphere sampled, from outside, by the defensive mixture of its cone and the
    /// cap of outward normals within `acos(1 − one_minus_cos)` of the unit `axis` (module
    /// docs): for a light of which only that cap can be seen.
    ///
    /// # Errors
    ///
    /// [`LightError::Cap`] unless `axis` is unit length (within 10⁻⁶) and
    /// `one_minus_cos ∈ (0, 2]`.
    pub fn with_visible_cap(
        self,
        axis: DVec3,
        one_minus_cos: f64,
    ) -> Result<SphereLight, LightError> {
        if !((axis.length() - 1.0).abs() < 1e-6 && one_minus_cos > 0.0 && one_minus_cos <= 2.0) {
            return Err(LightError::Cap);
        }
        Ok(SphereLight {
            cap: Some((axis, one_minus_cos)),
            ..self
        })
    }

    /// The sphere.
    #[must_use]
    pub fn sphere(&self) -> &Sphere {
        &self.sphere
    }

    /// The centre.
    #[must_use]
    pub fn centre(&self) -> DVec3 {
        self.sphere.centre()
    }

    /// The radius.
    #[must_use]
    pub fn radius(&self) -> f64 {
        self.sphere.radius()
    }

    /// The visible cap, if it has one: its unit axis and `1 − cos` of its half-angle.
    #[must_use]
    pub fn visible_cap(&self) -> Option<(DVec3, f64)> {
        self.cap
    }

    /// The area lights emit from: the whole sphere's, or the visible cap's.
    #[must_use]
    pub fn area(&self) -> f64 {
        let r2 = self.radius() * self.radius();
        self.cap.map_or(2.0, |(_, omc)| omc) * core::f64::consts::TAU * r2
    }

    /// Whether `p` is outside the sphere (by a relative 10⁻⁶ of r²: a point on the surface
    /// counts as inside, where the cone would be a useless hemisphere).
    fn outside(&self, p: DVec3) -> bool {
        let r = self.radius();
        (self.centre() - p).length_squared() > r * r * (1.0 + 1e-6)
    }

    /// The cone subtended from `p` (outside): `1 − cos θmax` in f64
    /// ([`crate::solid_angle::sphere_cone_seen_from`]), at least the smallest normal f32,
    /// so that a sphere too far to resolve is still a cone.
    fn cone(&self, p: DVec3) -> Oriented<UniformCone> {
        let to = self.centre() - p;
        let d = to.length();
        // sin θmax = r/d: the sphere's cone (`solid_angle::sphere_cone_seen_from`, with the
        // distance it also needs for the axis).
        let omc = one_minus_cos_from_sin2((self.radius() / d).powi(2));
        let omc = omc.max(f32::MIN_POSITIVE as f64);
        Oriented::new(
            UniformCone::from_one_minus_cos(omc as f32),
            (to / d).as_vec3(),
        )
    }

    /// Where the unit direction `d` from `o` first meets the sphere: from outside the
    /// near root (written `k / (b + √disc)` so that a distant light keeps its digits), or,
    /// for a direction in the cone that misses by rounding, the point of closest approach
    /// put on the sphere; from inside, the far root.
    fn first_point(&self, o: DVec3, d: DVec3, outside: bool) -> DVec3 {
        let (c, r) = (self.centre(), self.radius());
        let to = c - o;
        let (b, k) = (d.dot(to), to.length_squared() - r * r);
        let disc = (b * b - k).max(0.0);
        let t = if outside {
            k / (b + disc.sqrt())
        } else {
            b + disc.sqrt()
        };
        let q = o + t * d;
        c + (q - c) * (r / (q - c).length())
    }

    /// A point of the visible cap uniform by area (uniform in `1 − cos` and azimuth about
    /// the axis, in f64 so that the cap's rim is where its membership test puts it).
    fn cap_point(&self, (axis, omc_max): (DVec3, f64), u: Vec2) -> DVec3 {
        let omc = u.x as f64 * omc_max;
        let sin = (omc * (2.0 - omc)).max(0.0).sqrt();
        let (s, c) = crate::sampling::sincos_turns(u.y);
        let (t, b) = axis.any_orthonormal_pair();
        let n = (t * (sin * c as f64) + b * (sin * s as f64) + axis * (1.0 - omc)).normalize();
        self.centre() + self.radius() * n
    }
}

/// How a light is sampled from one point: what [`Light::seen_from`] computes once.
#[derive(Clone, Copy, Debug)]
enum View {
    Rectangle(SphericalRectangle),
    Area,
    Cone(Oriented<UniformCone>),
    Inside,
}

/// A light as seen from a shading point `p`: [`Light::sample`] and [`Light::pdf`] from
/// there, with the sampler for that point computed once (a spherical rectangle, a cone).
/// It is a [`Warp`] onto directions, so that [`crate::testing::verify`] can check it; as a
/// warp, a refused sample (a visible cap's far side) returns the direction away from the
/// light, where the pdf is 0, for the χ² test to report.
#[derive(Clone, Copy, Debug)]
pub struct LightFromPoint<'a> {
    light: &'a Light,
    p: Vec3,
    view: View,
}

impl Light {
    /// The light as seen from `p` (see [`LightFromPoint`]).
    #[must_use]
    pub fn seen_from(&self, p: Vec3) -> LightFromPoint<'_> {
        let view = match self {
            Light::Quad(q) => q.rectangle(p).map_or(View::Area, View::Rectangle),
            Light::Sphere(s) if s.outside(p.as_dvec3()) => View::Cone(s.cone(p.as_dvec3())),
            Light::Sphere(_) => View::Inside,
        };
        LightFromPoint {
            light: self,
            p,
            view,
        }
    }

    /// A direction from `p` towards the light for `u ∈ [0, 1]²`, the light point it aims at
    /// and its density; `None` when `p` sees the quad edge-on, or for a visible cap's
    /// point on the sphere's far side.
    #[must_use]
    pub fn sample(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
        self.seen_from(p).sample_light(u)
    }

    /// The density per solid angle with which [`Light::sample`] from `p` returns the unit
    /// direction `wi`; 0 where `wi` misses the light.
    #[must_use]
    pub fn pdf(&self, p: Vec3, wi: Vec3) -> f32 {
        self.seen_from(p).pdf(wi)
    }

    /// The solid angle the light subtends from `p` (unoccluded), in f64: a quad's as two
    /// spherical triangles (Van Oosterom–Strackee, not the sampler's spherical rectangle);
    /// a sphere's cone, or 4π from inside.
    #[must_use]
    pub fn solid_angle(&self, p: Vec3) -> f64 {
        match self {
            Light::Quad(q) => {
                let (e0, e1) = q.quad.edges();
                crate::solid_angle::parallelogram_seen_from(p.as_dvec3(), q.quad.corner(), e0, e1)
            }
            Light::Sphere(s) if s.outside(p.as_dvec3()) => {
                core::f64::consts::TAU
                    * sphere_cone_seen_from(p.as_dvec3(), s.centre(), s.radius()).min(1.0)
            }
            Light::Sphere(_) => 4.0 * core::f64::consts::PI,
        }
    }
}

/// A light subpath's start (bidirectional path tracing, light tracing): a point of the
/// light, the light's unit outward normal there, a unit direction leaving it, and their
/// densities. See [`Light::sample_emission`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmissionSample {
    /// The point of the light's surface.
    pub point: DVec3,
    /// The unit outward normal of the light at `point` (a quad's `e0 × e1`, normalised),
    /// whichever face the direction leaves by.
    pub normal: Vec3,
    /// The unit direction the light leaves `point` in.
    pub direction: Vec3,
    /// The density of `point` per unit area, > 0 and finite.
    pub pdf_area: f32,
    /// The density of `direction` per solid angle (the choice of the face included),
    /// > 0 and finite.
    pub pdf_direction: f32,
}

impl Light {
    /// A point of the light and a direction leaving it, for a light subpath that is to
    /// reach `eye`: the point from `u_point ∈ [0, 1]²` — a quad's uniform by area, a
    /// sphere's uniform by area over the whole sphere, or over its visible cap when it
    /// has one; a face with `u_face ∈ [0, 1)`; and a cosine-distributed direction on that
    /// face from `u_direction`. A quad leaves by each face with probability ½; a sphere
    /// only by the face `eye` is on (outward from outside, inward from inside: light
    /// leaving by the other face meets the opaque sphere before it can reach the eye).
    ///
    /// The densities are `pdf_area = 1/A` (`1/(r² Ω_cap)` on a cap, 0 off it) and
    /// `pdf_direction = P(face) |cos θ| / π`, what [`Light::emission_pdf_area`] and
    /// [`Light::emission_pdf_direction`] return for the same point and direction. A cap,
    /// or one face of a sphere, leaves out light paths that could carry light (from the
    /// rest of the sphere): an estimator that weights each path by every strategy's true
    /// density (bidirectional path tracing's MIS) gives those paths to the strategies that
    /// can make them, so this is unbiased there; used alone it measures only the light
    /// that leaves the cap and the face. The radiance is the caller's (constant over the
    /// light: [`Light`]'s lights are diffuse emitters). `None` if a density rounds to 0.
    ///
    /// ```
    /// use pathmath::glam::{DVec3, Vec2, Vec3};
    /// use pathmath::light::{Light, QuadLight};
    ///
    /// let quad = Light::Quad(QuadLight::new(DVec3::new(-0.25, 1.98, -0.25), DVec3::new(0.5, 0.0, 0.0), DVec3::new(0.0, 0.0, 0.5)).unwrap());
    /// let eye = Vec3::new(0.0, 1.0, 3.4);
    /// let e = quad.sample_emission(eye, Vec2::new(0.3, 0.6), Vec2::new(0.2, 0.9), 0.7).unwrap();
    /// assert!((e.point.y - 1.98).abs() < 1e-12);
    /// assert!((e.pdf_area as f64 * 0.25 - 1.0).abs() < 1e-6); // 1/A, A = 0.25
    /// // Half the subpaths leave by each face: ½ |cos θ| / π.
    /// let cos = e.normal.dot(e.direction).abs();
    /// assert!((e.pdf_direction - 0.5 * cos / std::f32::consts::PI).abs() < 1e-6);
    /// assert_eq!(quad.emission_pdf_direction(eye, e.normal, e.direction), e.pdf_direction);
    /// assert_eq!(quad.emission_pdf_area(e.normal), e.pdf_area);
    /// ```
    #[must_use]
    pub fn sample_emission(
        &self,
        eye: Vec3,
        u_point: Vec2,
        u_direction: Vec2,
        u_face: f32,
    ) -> Option<EmissionSample> {
        let u = u_point.clamp(Vec2::ZERO, Vec2::ONE);
        let (point, normal) = match self {
            Light::Quad(q) => (q.point(u), q.normal()),
            Light::Sphere(s) => {
                let q = match s.cap {
                    Some(cap) => s.cap_point(cap, u),
                    None => s.centre() + s.radius() * uniform_sphere(u).as_dvec3().normalize(),
                };
                (q, (q - s.centre()) / s.radius())
            }
        };
        let normal = normal.as_vec3().normalize();
        let outward = u_face < self.face_probability(eye, true);
        let side = if outward { normal } else { -normal };
        let direction = crate::frame::Frame::from_normal(side)
            .to_world(cosine_hemisphere(u_direction))
            .normalize();
        let pdf_area = self.emission_pdf_area(normal);
        let pdf_direction = self.emission_pdf_direction(eye, normal, direction);
        let ok = |p: f32| p > 0.0 && p.is_finite();
        (ok(pdf_area) && ok(pdf_direction)).then_some(EmissionSample {
            point,
            normal,
            direction,
            pdf_area,
            pdf_direction,
        })
    }

    /// The density per unit area with which [`Light::sample_emission`] starts at the point
    /// of the light whose unit outward normal is `normal` (a quad's is the same
    /// everywhere; a sphere's names its point): `1/A`, or on a sphere with a visible cap
    /// `1/(r² Ω_cap)` on the cap and 0 off it.
    #[must_use]
    pub fn emission_pdf_area(&self, normal: Vec3) -> f32 {
        let pdf = match self {
            Light::Quad(q) => 1.0 / q.area(),
            Light::Sphere(s) => match s.cap {
                None => 1.0 / s.area(),
                Some((axis, omc)) => {
                    // `|n − axis|²/2 = 1 − cos` of the f32 normal, which rounding moves by
                    // up to |n − axis| · √3 · 2⁻²⁴ = √(2 omc) · √3 · 2⁻²⁴: the rim gets that
                    // slack (2⁻²² √(2 omc)), so a sample on it keeps its density.
                    let on_cap = (normal.as_dvec3() - axis).length_squared() / 2.0
                        <= omc + (2.0 * omc).sqrt() * 2f64.powi(-22);
                    if on_cap { 1.0 / s.area() } else { 0.0 }
                }
            },
        };
        pdf as f32
    }

    /// The density per solid angle with which [`Light::sample_emission`] for `eye` leaves
    /// a point of outward normal `normal` along the unit `direction`: `P(face) |cos θ| / π`.
    #[must_use]
    pub fn emission_pdf_direction(&self, eye: Vec3, normal: Vec3, direction: Vec3) -> f32 {
        let cos = normal.dot(direction);
        self.face_probability(eye, cos > 0.0) * cos.abs() * core::f32::consts::FRAC_1_PI
    }

    /// The probability that an emission sample leaves by the outer face (`outward`) or
    /// the inner one (see [`Light::sample_emission`]).
    fn face_probability(&self, eye: Vec3, outward: bool) -> f32 {
        match self {
            Light::Quad(_) => 0.5,
            Light::Sphere(s) => (outward == s.outside(eye.as_dvec3())) as u8 as f32,
        }
    }
}

impl LightFromPoint<'_> {
    /// [`Light::sample`] from the point.
    #[must_use]
    pub fn sample_light(&self, u: Vec2) -> Option<LightSample> {
        let u = u.clamp(Vec2::ZERO, Vec2::ONE);
        let pd = self.p.as_dvec3();
        let towards = |q: DVec3| (q - pd).normalize().as_vec3();
        let wi = match (self.light, self.view) {
            // Inside by construction: the point and density need no membership test.
            (Light::Quad(q), View::Rectangle(r)) => {
                let wi = r.sample(u);
                return Some(LightSample {
                    wi,
                    point: q.plane_point(pd, wi),
                    pdf: (1.0 / r.solid_angle() as f64) as f32,
                });
            }
            (Light::Quad(q), _) => {
                let wi = towards(q.point(u));
                let on = |w: Vec3| q.intersect(pd, w.as_dvec3().normalize());
                // A rounded direction a hair outside the quad is pulled back in.
                let wi = if on(wi).is_some() {
                    wi
                } else {
                    pull_inside(
                        wi.as_dvec3(),
                        (q.point(Vec2::splat(0.5)) - pd).normalize(),
                        |w| on(w).is_some(),
                    )
                };
                let (t, d) = (on(wi)?, wi.as_dvec3().normalize());
                let pdf = q.area_density(t, d) as f32;
                return (pdf > 0.0 && pdf.is_finite()).then_some(LightSample {
                    wi,
                    point: pd + t * d,
                    pdf,
                });
            }
            (_, View::Inside) => uniform_sphere(u),
            (Light::Sphere(s), View::Cone(cone)) => match s.cap {
                Some(cap) if u.x as f64 >= DEFENSIVE => {
                    let a = DEFENSIVE as f32;
                    let q = s.cap_point(cap, Vec2::new(((u.x - a) / (1.0 - a)).min(1.0), u.y));
                    if (q - s.centre()).dot(q - pd) >= 0.0 {
                        return None; // the far side: this direction meets the sphere elsewhere first
                    }
                    let wi = towards(q);
                    if cone.pdf(wi) > 0.0 {
                        wi
                    } else {
                        pull_inside(wi.as_dvec3(), cone.frame.n.as_dvec3(), |w| {
                            cone.pdf(w) > 0.0
                        })
                    }
                }
                // u.x chooses the mixture's component and is reused, rescaled, inside it.
                Some(_) => cone.sample(Vec2::new((u.x / DEFENSIVE as f32).min(1.0), u.y)),
                None => cone.sample(u),
            },
            (Light::Sphere(_), View::Area | View::Rectangle(_)) => {
                unreachable!("a sphere is not sampled as a quad")
            }
        };
        let (point, pdf) = self.point_and_density(wi)?;
        (pdf > 0.0 && pdf.is_finite()).then_some(LightSample { wi, point, pdf })
    }

    /// The light point the unit direction `wi` first meets and the density of `wi`, or
    /// `None` where `wi` misses the light (density 0).
    fn point_and_density(&self, wi: Vec3) -> Option<(DVec3, f32)> {
        let (o, d) = (self.p.as_dvec3(), wi.as_dvec3().normalize());
        let (point, pdf) = match (self.light, self.view) {
            (Light::Quad(q), View::Rectangle(r)) => {
                if !r.contains(wi) {
                    return None;
                }
                (q.plane_point(o, wi), 1.0 / r.solid_angle() as f64)
            }
            (Light::Quad(q), _) => {
                let t = q.intersect(o, d)?;
                (o + t * d, q.area_density(t, d))
            }
            (Light::Sphere(s), View::Inside) => (
                s.first_point(o, d, false),
                1.0 / (4.0 * core::f64::consts::PI),
            ),
            (Light::Sphere(s), View::Cone(cone)) => {
                let cone_pdf = cone.pdf(wi) as f64;
                if !(cone_pdf > 0.0) {
                    return None;
                }
                let q = s.first_point(o, d, true);
                let pdf = match s.cap {
                    None => cone_pdf,
                    Some((axis, omc)) => {
                        let n = (q - s.centre()) / s.radius();
                        let on_cap = (n - axis).length_squared() / 2.0 <= omc;
                        let dist2 = (q - o).length_squared();
                        let cap = if on_cap {
                            dist2 / (s.area() * n.dot(d).abs())
                        } else {
                            0.0
                        };
                        DEFENSIVE * cone_pdf + (1.0 - DEFENSIVE) * cap
                    }
                };
                (q, pdf)
            }
            (Light::Sphere(_), _) => unreachable!("a sphere is sampled by its cone or from inside"),
        };
        Some((point, if pdf.is_finite() { pdf as f32 } else { 0.0 }))
    }

    /// The cone of directions that holds the light as seen from the point (for binning
    /// its density): its axis and `1 − cos` of its half-angle.
    fn bounding_cone(&self) -> (Vec3, f32) {
        match (self.light, self.view) {
            (Light::Quad(q), _) => {
                let pd = self.p.as_dvec3();
                let axis = (q.point(Vec2::splat(0.5)) - pd).normalize();
                let corners = [Vec2::ZERO, Vec2::X, Vec2::Y, Vec2::ONE].map(|c| q.point(c));
                let omc = corners
                    .iter()
                    .map(|&c| 1.0 - (c - pd).normalize().dot(axis))
                    .fold(0.0, f64::max);
                (axis.as_vec3(), ((omc * 1.01 + 1e-6) as f32).min(2.0))
            }
            (_, View::Cone(cone)) => match cone.domain() {
                Domain::Cap {
                    axis,
                    one_minus_cos,
                } => (axis, one_minus_cos),
                _ => unreachable!("a cone's domain is a cap"),
            },
            _ => (Vec3::Z, 2.0),
        }
    }
}

impl Warp for LightFromPoint<'_> {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        self.sample_light(u)
            .map_or(-self.bounding_cone().0, |s| s.wi)
    }
    fn pdf(&self, wi: Vec3) -> f32 {
        self.point_and_density(wi).map_or(0.0, |(_, pdf)| pdf)
    }
    /// Not inverted: `None`.
    fn invert(&self, _: Vec3) -> Option<Vec2> {
        None
    }
    fn domain(&self) -> Domain {
        let (axis, one_minus_cos) = self.bounding_cone();
        Domain::Cap {
            axis,
            one_minus_cos,
        }
    }
}
