//! A scene's lights together: area lights on the scene's shapes and an environment, the
//! choice of one, and the sample a renderer's next-event estimation needs in one value.

use alloc::vec::Vec;

use glam::{DVec3, Vec2, Vec3};

use super::{EnvironmentLight, Light, LightError, luminance};
use crate::sampling::AliasTable;
use crate::shape::Shapes;
use crate::spawn::SurfacePoint;

/// An area light: the [`Light`] (its geometry, sampled from a shading point), the
/// radiance it emits from every point and face, and which shape of the scene's
/// [`Shapes`] it is — the shape a BSDF-sampled ray hits when it finds the light, and the
/// one a shadow ray towards it may ignore.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaLight {
    /// The geometry, sampled from a shading point.
    pub light: Light,
    /// The emitted radiance (finite, ≥ 0).
    pub radiance: Vec3,
    /// Its index in the scene's [`Shapes`]: the same geometry.
    pub shape: usize,
}

/// How [`Lights`] chooses the light a sample comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightChoice {
    /// Each light with probability `1/n`.
    Uniform,
    /// In proportion to each light's power by an alias table: an area light's
    /// `π A L` per face it emits from (A its emitting area, L the luminance of its
    /// radiance), the sky's `π R² ∫ L dω` as it falls on a disk of the scene's radius
    /// `scene_radius` (pbrt-v4's `PowerLightSampler`). A light's probability is positive
    /// whenever its power is, so the choice costs variance, never bias.
    Power {
        /// The radius of a sphere that holds the scene (for the sky's power).
        scene_radius: f64,
    },
}

/// One light sample from a shading point, everything next-event estimation needs: the
/// direction, the radiance arriving along it (were nothing in the way), its density per
/// solid angle **with the choice of the light folded in**, and the point of the light it
/// ends at (with that light's normal and error bound) or `None` for the sky, so that the
/// shadow ray is one call ([`LiSample::unoccluded`]). pbrt-v4's `LightLiSample` with the
/// `LightSampler`'s probability multiplied in; Mitsuba 3's `DirectionSample3f`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LiSample {
    /// The unit direction from the shading point towards the light.
    pub wi: Vec3,
    /// The radiance arriving along `wi` from the light, unoccluded.
    pub radiance: Vec3,
    /// The density of `wi` per solid angle, the light's choice included (> 0, finite).
    pub pdf: f32,
    /// The light's point the direction ends at, its outward normal, its error bound and
    /// the face seen; `None` for the sky, at infinity.
    pub end: Option<SurfacePoint>,
    /// Which light: its index in [`Lights`] (the sky's is the number of area lights).
    pub light: usize,
    /// The light's shape in the scene's [`Shapes`]; `None` for the sky.
    pub shape: Option<usize>,
}

impl LiSample {
    /// Whether nothing in `shapes` blocks the shadow ray from the shading point `from` (the
    /// surface point the sample was drawn from) to the sample's end: the segment between
    /// the two surface points, each pushed off its surface by the spawn rule
    /// ([`Shapes::unoccluded`]), or the ray to the sky ([`Shapes::escapes`]). All in the
    /// crate's precision rule: the f32 ends, their f64 difference, f64 intersections.
    #[must_use]
    pub fn unoccluded<T>(&self, from: &SurfacePoint, shapes: &Shapes<T>) -> bool {
        match &self.end {
            Some(end) => shapes.unoccluded(from, end, self.shape),
            None => shapes.escapes(from, self.wi),
        }
    }
}

/// A scene's lights: its area lights and, if it has one, its environment; the choice of
/// a light ([`LightChoice`]); a sample from a shading point ([`Lights::sample`]); and the
/// density with which that sample would have drawn a direction that a BSDF-sampled ray
/// found a light along ([`Lights::pdf`]), for the MIS weight.
///
/// # The density MIS needs
///
/// A light sample's direction has the density `P(light) · p_light(ωi | p)`: the chosen
/// light's solid-angle density from `p` times the probability of choosing it. A
/// BSDF-sampled ray from `p` that hits light `j` (or escapes to the sky) would have been
/// drawn by light sampling with exactly `P(j) · p_j(ωi | p)` — lights do not overlap as
/// seen from `p` along one ray, since only the first surface a ray meets is the one
/// it finds — and [`Lights::pdf`] returns that, so that the power heuristic's two weights
/// sum to 1 for every direction. (tests/light.rs checks it against the density of
/// samples counted in cells, for a scene of quads, spheres and a sky.)
///
/// ```
/// use pathmath::glam::{DVec3, Vec2, Vec3};
/// use pathmath::light::{EnvironmentLight, LightChoice, Lights};
/// use pathmath::shape::{Quad, Shape, Shapes};
///
/// // A floor and a ceiling light 0.5 × 0.5 at y = 1.98, under a dim constant sky; the
/// // payload of each shape is the radiance it emits.
/// let floor = Quad::new(DVec3::new(-1.0, 0.0, -1.0), DVec3::new(0.0, 0.0, 2.0), DVec3::new(2.0, 0.0, 0.0)).unwrap();
/// let lamp = Quad::new(DVec3::new(-0.25, 1.98, -0.25), DVec3::new(0.5, 0.0, 0.0), DVec3::new(0.0, 0.0, 0.5)).unwrap();
/// let shapes = Shapes::with_payloads([(Shape::from(floor), Vec3::ZERO), (Shape::from(lamp), Vec3::splat(10.0))]);
/// let sky = EnvironmentLight::constant(Vec3::splat(0.1)).unwrap();
/// let lights = Lights::from_shapes(&shapes, |&l| l, Some(sky), LightChoice::Uniform).unwrap();
/// assert_eq!(lights.len(), 2); // the lamp and the sky
///
/// // Next-event estimation at a floor point: a sample, its shadow ray, its density.
/// let hit = shapes.intersect(Vec3::new(0.1, 1.0, 0.2), Vec3::NEG_Y, f64::INFINITY).unwrap();
/// let s = lights.sample(hit.surface.point, 0.2, Vec2::new(0.3, 0.6)).unwrap(); // 0.2 < ½: the lamp
/// assert_eq!((s.shape, s.radiance), (Some(1), Vec3::splat(10.0)));
/// assert!(s.unoccluded(&hit.surface, &shapes));
/// // A BSDF-sampled ray along the same direction hits the lamp: the same density.
/// let found = shapes.intersect(hit.surface.spawn_ray(s.wi).origin, s.wi, f64::INFINITY).unwrap();
/// assert_eq!(found.shape, 1);
/// let pdf = lights.pdf(hit.surface.point, s.wi, Some(found.shape));
/// assert!((pdf / s.pdf - 1.0).abs() < 1e-5, "{pdf} vs {}", s.pdf);
/// // The sky's samples: the other half of the choice; an escaped ray asks `pdf(.., None)`.
/// let up = lights.sample(hit.surface.point, 0.7, Vec2::new(0.3, 0.6)).unwrap();
/// assert!(up.end.is_none() && up.radiance == Vec3::splat(0.1));
/// assert!((lights.pdf(hit.surface.point, up.wi, None) / up.pdf - 1.0).abs() < 1e-6);
/// ```
#[derive(Clone, Debug)]
pub struct Lights {
    area: Vec<AreaLight>,
    sky: Option<EnvironmentLight>,
    /// For each shape index, its light's index plus one (0: the shape emits nothing).
    by_shape: Vec<u32>,
    /// `None`: uniform choice.
    table: Option<AliasTable>,
    /// Per area light, the largest coordinate magnitude of its geometry (for the error
    /// bound of a sampled point).
    sizes: Vec<f64>,
}

impl Lights {
    /// The lights `area` and `sky`, chosen by `choice`.
    ///
    /// # Errors
    ///
    /// [`LightError::Radiance`] for a light whose radiance has a negative, NaN or infinite
    /// channel; [`LightError::ShapeIndex`] when two lights claim one shape;
    /// [`LightError::Power`] when [`LightChoice::Power`] finds no light with power, or a
    /// scene radius that is not finite and > 0.
    pub fn new(
        area: impl IntoIterator<Item = AreaLight>,
        sky: Option<EnvironmentLight>,
        choice: LightChoice,
    ) -> Result<Lights, LightError> {
        let area: Vec<AreaLight> = area.into_iter().collect();
        let mut by_shape = Vec::new();
        for (k, a) in area.iter().enumerate() {
            if !(a.radiance.is_finite() && a.radiance.min_element() >= 0.0) {
                return Err(LightError::Radiance(k));
            }
            if by_shape.len() <= a.shape {
                by_shape.resize(a.shape + 1, 0);
            }
            if by_shape[a.shape] != 0 {
                return Err(LightError::ShapeIndex(k));
            }
            by_shape[a.shape] = k as u32 + 1;
        }
        let table = match choice {
            LightChoice::Uniform => None,
            LightChoice::Power { scene_radius } => {
                if !(scene_radius.is_finite() && scene_radius > 0.0) {
                    return Err(LightError::Power);
                }
                let disk = core::f64::consts::PI * scene_radius * scene_radius;
                let sky_power = sky.as_ref().map(|s| disk * s.map().integral());
                let powers: Vec<f32> = area
                    .iter()
                    .map(|a| power(a) as f32)
                    .chain(sky_power.map(|p| p as f32))
                    .collect();
                Some(AliasTable::new(&powers).map_err(|_| LightError::Power)?)
            }
        };
        let sizes = area.iter().map(|a| size(&a.light)).collect();
        Ok(Lights {
            area,
            sky,
            by_shape,
            table,
            sizes,
        })
    }

    /// The lights of a scene's shapes: every shape whose payload `radiance` gives a
    /// positive radiance becomes an area light (a [`Light`] from its [`crate::shape::Shape`]),
    /// with `sky` beside them.
    ///
    /// # Errors
    ///
    /// As [`Lights::new`].
    pub fn from_shapes<T>(
        shapes: &Shapes<T>,
        radiance: impl Fn(&T) -> Vec3,
        sky: Option<EnvironmentLight>,
        choice: LightChoice,
    ) -> Result<Lights, LightError> {
        let area = shapes
            .iter()
            .enumerate()
            .filter_map(|(k, (shape, payload))| {
                let radiance = radiance(payload);
                // A NaN radiance is kept, for `new` to refuse.
                (!(radiance.max_element() <= 0.0)).then(|| AreaLight {
                    light: Light::from(*shape),
                    radiance,
                    shape: k,
                })
            });
        Lights::new(area, sky, choice)
    }

    /// How many lights there are, the sky included.
    #[must_use]
    pub fn len(&self) -> usize {
        self.area.len() + self.sky.is_some() as usize
    }

    /// Whether there is none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The area lights, by index.
    #[must_use]
    pub fn area_lights(&self) -> &[AreaLight] {
        &self.area
    }

    /// The sky, if there is one (its index is `area_lights().len()`).
    #[must_use]
    pub fn sky(&self) -> Option<&EnvironmentLight> {
        self.sky.as_ref()
    }

    /// The index of the light that is shape `shape`, if it emits.
    #[must_use]
    #[inline]
    pub fn light_of_shape(&self, shape: usize) -> Option<usize> {
        self.by_shape
            .get(shape)
            .and_then(|&k| k.checked_sub(1))
            .map(|k| k as usize)
    }

    /// The probability of choosing light `k` (0 out of range).
    #[must_use]
    #[inline]
    pub fn probability(&self, k: usize) -> f32 {
        if k >= self.len() {
            return 0.0;
        }
        match &self.table {
            None => 1.0 / self.len() as f32,
            Some(t) => t.pmf(k),
        }
    }

    /// A light chosen with `u ∈ [0, 1)` and the probability of that choice; `None` with no
    /// lights.
    #[must_use]
    #[inline]
    pub fn choose(&self, u: f32) -> Option<(usize, f32)> {
        let n = self.len();
        if n == 0 {
            return None;
        }
        Some(match &self.table {
            None => (
                ((u.clamp(0.0, 1.0) * n as f32) as usize).min(n - 1),
                1.0 / n as f32,
            ),
            Some(t) => {
                let s = t.sample(u);
                (s.index, s.pmf)
            }
        })
    }

    /// A light sample from the shading point `p`: a light chosen with `u_choice ∈ [0, 1)`
    /// ([`Lights::choose`]), then a direction towards it from `u ∈ [0, 1]²`
    /// ([`Light::sample`], [`EnvironmentLight::sample`]). `None` with no lights, or when
    /// the chosen light has no direction to give (a quad seen edge-on, a visible cap's far
    /// side: such a sample contributes 0, and the densities account for it).
    #[must_use]
    #[inline]
    pub fn sample(&self, p: Vec3, u_choice: f32, u: Vec2) -> Option<LiSample> {
        let (k, probability) = self.choose(u_choice)?;
        let Some(a) = self.area.get(k) else {
            let s = self.sky.as_ref()?.sample(u)?;
            let pdf = s.pdf * probability;
            return (pdf > 0.0 && pdf.is_finite()).then_some(LiSample {
                wi: s.wi,
                radiance: s.radiance,
                pdf,
                end: None,
                light: k,
                shape: None,
            });
        };
        let s = a.light.sample(p, u)?;
        let pdf = s.pdf * probability;
        let normal = match &a.light {
            Light::Quad(q) => q.normal(),
            Light::Sphere(sphere) => (s.point - sphere.centre()) / sphere.radius(),
        };
        let front = s.wi.as_dvec3().dot(normal) < 0.0;
        let magnitude = s.point.abs().max_element() + self.sizes[k];
        let end = SurfacePoint::from_f64(s.point, magnitude, normal, front);
        (pdf > 0.0 && pdf.is_finite()).then_some(LiSample {
            wi: s.wi,
            radiance: a.radiance,
            pdf,
            end: Some(end),
            light: k,
            shape: Some(a.shape),
        })
    }

    /// The density per solid angle with which [`Lights::sample`] from `p` returns the
    /// direction `wi`, given what a ray from `p` along `wi` found first: `Some(shape)` for
    /// the scene's shape it hit, `None` if it escaped to the sky. 0 if that is no light.
    /// This is what a BSDF-sampled ray's MIS weight needs (see the type's docs). `p` is
    /// the point a light sample would have been drawn from: the previous vertex's
    /// [`SurfacePoint::point`], as passed to [`Lights::sample`] there (not the offset
    /// origin of the ray spawned from it).
    #[must_use]
    pub fn pdf(&self, p: Vec3, wi: Vec3, hit: Option<usize>) -> f32 {
        match hit {
            Some(shape) => self
                .light_of_shape(shape)
                .map_or(0.0, |k| self.probability(k) * self.area[k].light.pdf(p, wi)),
            None => self.sky.as_ref().map_or(0.0, |sky| {
                self.probability(self.area.len()) * sky.radiance_and_pdf(wi).1
            }),
        }
    }

    /// The radiance a ray sees emitted along `wi` where it found `hit` (as for
    /// [`Lights::pdf`]): the area light's of the shape, the sky's, or 0.
    #[must_use]
    #[inline]
    pub fn emitted(&self, wi: Vec3, hit: Option<usize>) -> Vec3 {
        match hit {
            Some(shape) => self
                .light_of_shape(shape)
                .map_or(Vec3::ZERO, |k| self.area[k].radiance),
            None => self
                .sky
                .as_ref()
                .map_or(Vec3::ZERO, |sky| sky.radiance_and_pdf(wi).0),
        }
    }
}

/// The largest coordinate magnitude of a light's geometry: a quad's corner and edges, a
/// sphere's centre and radius.
fn size(light: &Light) -> f64 {
    match light {
        Light::Quad(q) => {
            let (e0, e1) = q.quad().edges();
            q.quad().corner().abs().max_element() + e0.abs().max_element() + e1.abs().max_element()
        }
        Light::Sphere(s) => s.centre().abs().max_element() + s.radius(),
    }
}

/// An area light's power for the choice by power, `π A L` per face it emits from (a quad
/// both, a sphere its outside).
fn power(a: &AreaLight) -> f64 {
    let (area, faces) = match &a.light {
        Light::Quad(q) => (q.area(), 2.0),
        Light::Sphere(s) => (s.area(), 1.0),
    };
    core::f64::consts::PI * area * faces * luminance(a.radiance) as f64
}

/// The centre and radius of a sphere that holds every shape: the bounding box's centre
/// and half-diagonal (for [`LightChoice::Power`]'s `scene_radius`). `None` for no shapes.
#[must_use]
pub fn bounding_sphere<T>(shapes: &Shapes<T>) -> Option<(DVec3, f64)> {
    let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for (shape, _) in shapes.iter() {
        let (a, b) = match shape {
            crate::shape::Shape::Sphere(s) => (
                s.centre() - DVec3::splat(s.radius()),
                s.centre() + DVec3::splat(s.radius()),
            ),
            crate::shape::Shape::Quad(q) => {
                let (e0, e1) = q.edges();
                let c = [
                    q.corner(),
                    q.corner() + e0,
                    q.corner() + e1,
                    q.corner() + e0 + e1,
                ];
                (
                    c.iter().fold(DVec3::INFINITY, |m, &p| m.min(p)),
                    c.iter().fold(DVec3::NEG_INFINITY, |m, &p| m.max(p)),
                )
            }
        };
        (lo, hi) = (lo.min(a), hi.max(b));
    }
    (lo.x <= hi.x).then(|| (0.5 * (lo + hi), 0.5 * (hi - lo).length()))
}
