//! A scene: shapes with materials and emission, a camera, and the lights (every emissive
//! shape), sampled by solid angle — cone sampling towards spheres seen from outside, area
//! sampling converted with `pdf_area_to_solid_angle` otherwise.
//!
//! A sphere light may be mostly hidden: smallpt's is a sphere of radius 600 of which only
//! a cap of radius 18 pokes through the ceiling, so from the floor 96 % of the cone it
//! subtends is blocked and cone sampling is no better than BSDF sampling. `focus_lights`
//! learns, from a few thousand shadow rays cast at scene points the camera reaches, the
//! cap of each sphere light that is ever seen, and light sampling then draws a point on
//! that cap by area with probability 1 − α (its solid-angle pdf from
//! `pdf_area_to_solid_angle`) and a direction in the whole sphere's cone with probability
//! α: a defensive mixture whose pdf is positive wherever the light is, so light sampling
//! stays unbiased even where the learned cap is too small.

use glam::{DVec3, Vec2, Vec3};
use pathmath::camera::{Camera, Ray};
use pathmath::sampling::{Oriented, UniformCone, Warp, uniform_sphere};
use pathmath::solid_angle::{cap_from_sin2, pdf_area_to_solid_angle};

use crate::geometry::{Hit, Shape, Shapes};
use crate::material::Material;

pub struct Object {
    pub shape: Shape,
    pub material: Material,
    /// Emitted radiance (both sides of the surface).
    pub emission: Vec3,
}

pub struct Scene {
    pub objects: Vec<Object>,
    pub shapes: Shapes,
    pub lights: Vec<usize>,
    /// Per light: the bounding sphere of the part of a sphere light the scene sees (see
    /// the module docs), when `focus_lights` found one worth using.
    pub focus: Vec<Option<Focus>>,
    pub camera: Camera,
    /// Image size.
    pub width: u32,
    pub height: u32,
}

/// A cap of a sphere light: the points whose outward normal lies in the cone `normals`
/// (an oriented `UniformCone`, whose directions are uniform over its solid angle, so the
/// points `centre + r · normal` are uniform over the cap's area, `r² · solid_angle`).
#[derive(Clone, Copy, Debug)]
pub struct Focus {
    pub normals: Oriented<UniformCone>,
    pub solid_angle: f32,
}

/// The probability of drawing from the whole sphere's cone when a light has a focus.
pub const DEFENSIVE: f32 = 0.1;

/// A light sample: direction, distance to the light point, emitted radiance, solid-angle
/// pdf (including the choice of the light).
pub struct LightSample {
    pub wi: Vec3,
    pub distance: f64,
    pub radiance: Vec3,
    pub pdf: f32,
}

impl Scene {
    pub fn new(objects: Vec<Object>, camera: Camera, width: u32, height: u32) -> Scene {
        let shapes = Shapes::new(&objects.iter().map(|o| o.shape).collect::<Vec<_>>());
        let lights: Vec<usize> = (0..objects.len()).filter(|&k| objects[k].emission.max_element() > 0.0).collect();
        let focus = vec![None; lights.len()];
        Scene { objects, shapes, lights, focus, camera, width, height }
    }

    /// Learns each sphere light's focus (module docs) from the scene points that paths
    /// from `primary` (a film position in [0, 1]² → a camera ray) reach: 32 × 32 camera
    /// rays, up to 4 bounces each by BSDF sampling, 8 cone samples per light at every
    /// non-delta vertex. The cap is around the mean normal of the light points that were
    /// visible, out to their widest angle and a little more (finite sampling misses the
    /// cap's edge; the defensive mixture covers what it still misses). No focus when
    /// fewer than 16 shadow rays arrived or the cap would exceed 60° (a hemisphere's
    /// worth of light is seen: the cone serves). Deterministic.
    pub fn focus_lights(&mut self, primary: impl Fn(Vec2) -> Ray) {
        use pathmath::sequence::{Independent, Sampler};
        let mut rng = Independent::new(0x0066_6f63_7573);
        let mut seen: Vec<Vec<DVec3>> = vec![Vec::new(); self.lights.len()];
        for i in 0..32 * 32u32 {
            rng.start(0, i);
            let mut ray = primary(Vec2::new(((i % 32) as f32 + 0.5) / 32.0, ((i / 32) as f32 + 0.5) / 32.0));
            for _ in 0..4 {
                let Some(hit) = self.intersect(&ray) else { break };
                if self.objects[hit.shape].emission.max_element() > 0.0 {
                    break;
                }
                let m = self.objects[hit.shape].material;
                let entering = ray.direction.dot(hit.normal) < 0.0;
                let n = if entering { hit.normal } else { -hit.normal };
                if !m.is_delta() {
                    for (li, &k) in self.lights.iter().enumerate() {
                        let Shape::Sphere { centre, radius } = self.objects[k].shape else { continue };
                        if (centre - hit.point.as_dvec3()).length_squared() <= radius * radius * (1.0 + 1e-6) {
                            continue; // inside the light: area sampling, no cone
                        }
                        let cone = cone_towards(hit.point, centre, radius).0;
                        for _ in 0..8 {
                            let wi = cone.sample(rng.next_2d());
                            if let Some(distance) = sphere_distance(hit.point, wi, centre, radius)
                                && wi.dot(n) > 0.0
                                && self.visible(&crate::geometry::spawn(hit.point, n, wi), distance)
                            {
                                seen[li].push((hit.point.as_dvec3() + wi.as_dvec3() * distance - centre) / radius);
                            }
                        }
                    }
                }
                let frame = pathmath::frame::Frame::from_normal(n);
                let Some(s) = m.sample(frame.to_local(-ray.direction), rng.next_2d(), rng.next_1d(), entering) else { break };
                ray = crate::geometry::spawn(hit.point, hit.normal, frame.to_world(s.wi));
            }
        }
        for (li, normals) in seen.iter().enumerate() {
            if normals.len() < 16 {
                continue;
            }
            let axis = normals.iter().sum::<DVec3>().normalize();
            let widest = normals.iter().map(|n| n.dot(axis).clamp(-1.0, 1.0).acos()).fold(0.0, f64::max);
            // The widest of n angles falls short of the cap's edge by about β/(2n) for
            // points uniform over the cap's area; widening by 4/n (and 0.01°) leaves
            // very little of the seen cap out — and whatever is left out the defensive
            // mixture still covers.
            let beta = widest * (1.0 + 4.0 / normals.len() as f64) + 0.01f64.to_radians();
            if beta < 60f64.to_radians() {
                let cap = UniformCone::from_one_minus_cos((1.0 - beta.cos()) as f32);
                self.focus[li] = Some(Focus { normals: Oriented::new(cap, axis.as_vec3()), solid_angle: cap.solid_angle() });
            }
        }
    }

    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.shapes.nearest(ray, f64::INFINITY)
    }

    /// Whether nothing blocks the segment from `ray.origin` to the light point at
    /// `distance`. The segment stops short of its end by a few surface offsets: the
    /// light's own surface lies there (the origin itself was pushed off its surface).
    pub fn visible(&self, ray: &Ray, distance: f64) -> bool {
        !self.shapes.occluded(ray, distance * (1.0 - 1e-5) - 3.0 * crate::geometry::offset(ray.origin))
    }

    /// Samples a light as seen from `p`, choosing a light uniformly with `pick`.
    pub fn sample_light(&self, p: Vec3, pick: f32, u: Vec2) -> Option<LightSample> {
        if self.lights.is_empty() {
            return None;
        }
        let n = self.lights.len();
        let k = self.lights[((pick * n as f32) as usize).min(n - 1)];
        let choose = 1.0 / n as f32;
        let obj = &self.objects[k];
        match obj.shape {
            Shape::Sphere { centre, radius } => {
                if (centre - p.as_dvec3()).length_squared() > radius * radius * (1.0 + 1e-6) {
                    // Outside: a point of the focus cap with probability 1 − α, else a
                    // direction in the sphere's cone (`which` is the part of `pick` left
                    // after choosing the light). The pdf is the mixture's at the point
                    // where the direction first meets the sphere.
                    let li = ((pick * n as f32) as usize).min(n - 1);
                    let which = pick * n as f32 - li as f32;
                    let (whole, whole_sr) = cone_towards(p, centre, radius);
                    let (wi, distance, pdf) = match self.focus[li] {
                        Some(f) if which >= DEFENSIVE => {
                            let normal = f.normals.sample(u).as_dvec3();
                            let d = centre + radius * normal - p.as_dvec3();
                            // A point on the far side is not where its direction meets the
                            // sphere first: no sample.
                            if normal.dot(d) >= 0.0 {
                                return None;
                            }
                            let distance = d.length();
                            let wi = (d / distance).as_vec3();
                            let cap = f.density(radius, normal.as_vec3(), wi, distance);
                            (wi, distance, DEFENSIVE * whole.pdf(wi) + (1.0 - DEFENSIVE) * cap)
                        }
                        focus => {
                            let wi = whole.sample(u);
                            // In the cone, so the ray meets the sphere up to rounding (a
                            // grazing one: the tangent point).
                            let distance = sphere_distance(p, wi, centre, radius).unwrap_or_else(|| ((centre - p.as_dvec3()).length_squared() - radius * radius).max(0.0).sqrt());
                            let pdf = match focus {
                                None => 1.0 / whole_sr,
                                Some(f) => {
                                    let normal = ((p.as_dvec3() + wi.as_dvec3() * distance - centre) / radius).as_vec3();
                                    let cap = f.density_if_on_cap(radius, normal, wi, distance);
                                    DEFENSIVE / whole_sr + (1.0 - DEFENSIVE) * cap
                                }
                            };
                            (wi, distance, pdf)
                        }
                    };
                    // The sampled component's density is exact (1/Ω, or the cap's by
                    // construction); the other's needs a membership test.
                    let pdf = choose * pdf;
                    (pdf > 0.0 && pdf.is_finite()).then_some(LightSample { wi, distance, radiance: obj.emission, pdf })
                } else {
                    // Inside (the furnace): uniform by area.
                    let n_l = uniform_sphere(u).as_dvec3();
                    self.area_sample(p, centre + radius * n_l, n_l, obj, choose)
                }
            }
            Shape::Quad { corner, e0, e1 } => {
                let q = corner + u.x as f64 * e0 + u.y as f64 * e1;
                self.area_sample(p, q, e0.cross(e1).normalize(), obj, choose)
            }
        }
    }

    fn area_sample(&self, p: Vec3, q: DVec3, n_l: DVec3, obj: &Object, choose: f32) -> Option<LightSample> {
        let d = q - p.as_dvec3();
        let distance = d.length();
        let wi = (d / distance).as_vec3();
        let cos_l = n_l.dot(d / distance).abs() as f32;
        let pdf = pdf_area_to_solid_angle((1.0 / obj.shape.area()) as f32, distance as f32, cos_l) * choose;
        (pdf > 0.0 && pdf.is_finite()).then_some(LightSample { wi, distance, radiance: obj.emission, pdf })
    }

    /// The solid-angle pdf with which `sample_light` from `p` produces the direction `wi`
    /// that hits light shape `k` at `hit`.
    pub fn light_pdf(&self, p: Vec3, wi: Vec3, hit: &Hit) -> f32 {
        let choose = 1.0 / self.lights.len() as f32;
        // The distance from p itself, as `sample_light` measures it (the ray that found
        // the hit started a surface offset away from p).
        let dist = (hit.point - p).length();
        match self.objects[hit.shape].shape {
            Shape::Sphere { centre, radius } => {
                if (centre - p.as_dvec3()).length_squared() > radius * radius * (1.0 + 1e-6) {
                    let li = self.lights.iter().position(|&k| k == hit.shape).expect("an emitter is a light");
                    self.sphere_light_pdf(li, p, wi, centre, radius, hit.point.as_dvec3(), dist as f64) * choose
                } else {
                    let cos_l = hit.normal.dot(wi).abs();
                    pdf_area_to_solid_angle((1.0 / self.objects[hit.shape].shape.area()) as f32, dist, cos_l) * choose
                }
            }
            Shape::Quad { e0, e1, .. } => {
                let cos_l = hit.normal.dot(wi).abs();
                pdf_area_to_solid_angle((1.0 / e0.cross(e1).length()) as f32, dist, cos_l) * choose
            }
        }
    }
}

impl Scene {
    /// The solid-angle pdf with which light `li`, a sphere seen from outside, is sampled
    /// in direction `wi`, which meets it first at `q` (at `distance`): uniform in its
    /// cone, or the defensive mixture with the focus cap's area density converted to
    /// solid angle. A cap point on the far side is no sample (`sample_light` returns
    /// `None`), so this is the density of the directions that are samples.
    #[allow(clippy::too_many_arguments)]
    fn sphere_light_pdf(&self, li: usize, p: Vec3, wi: Vec3, centre: DVec3, radius: f64, q: DVec3, distance: f64) -> f32 {
        let whole = cone_towards(p, centre, radius).0.pdf(wi);
        let Some(f) = self.focus[li] else { return whole };
        let normal = ((q - centre) / radius).as_vec3();
        let cap = f.density_if_on_cap(radius, normal, wi, distance);
        DEFENSIVE * whole + (1.0 - DEFENSIVE) * cap
    }
}

impl Focus {
    /// [`Focus::density`] if the light point with unit `normal` is on the cap, else 0 (the
    /// mixture's cap part for a direction the cap did not sample).
    fn density_if_on_cap(&self, radius: f64, normal: Vec3, wi: Vec3, distance: f64) -> f32 {
        if self.normals.pdf(normal) > 0.0 { self.density(radius, normal, wi, distance) } else { 0.0 }
    }

    /// The solid-angle density, seen from `distance` along `wi`, of the cap point with
    /// `normal` on a light of `radius`: uniform over the cap's area r²Ω, so
    /// p_A = 1/(r²Ω), converted by d²/|cos θ_l| (0 at grazing, never ∞ or NaN).
    fn density(&self, radius: f64, normal: Vec3, wi: Vec3, distance: f64) -> f32 {
        let p_area = 1.0 / ((radius * radius) as f32 * self.solid_angle);
        let pdf = pdf_area_to_solid_angle(p_area, distance as f32, (-normal.dot(wi)).max(0.0));
        if pdf.is_finite() { pdf } else { 0.0 }
    }
}

/// The cone of directions from `p` towards the sphere `(centre, radius)` (`p` outside),
/// oriented, and its solid angle.
fn cone_towards(p: Vec3, centre: DVec3, radius: f64) -> (Oriented<UniformCone>, f32) {
    let to = centre - p.as_dvec3();
    let d2 = to.length_squared();
    let cone = subtended_cone(radius * radius / d2);
    (Oriented::new(cone, (to / d2.sqrt()).as_vec3()), cone.solid_angle())
}

/// The distance from `p` (outside) along unit `wi` to the sphere, if the ray meets it: the
/// near root of |p + t wi − c|² = r², t = b − √(b² − k) with b = wi·(c − p), k = d² − r² > 0,
/// written k / (b + √(b² − k)) so that a distant light loses no digits.
fn sphere_distance(p: Vec3, wi: Vec3, centre: DVec3, radius: f64) -> Option<f64> {
    let to = centre - p.as_dvec3();
    let (b, k) = (wi.as_dvec3().dot(to), to.length_squared() - radius * radius);
    let disc = b * b - k;
    (b > 0.0 && disc >= 0.0).then(|| k / (b + disc.sqrt()))
}

/// The cone subtended by a sphere with `sin²θmax = s2`, its `1 − cos θmax` from
/// [`cap_from_sin2`] (exact for distant lights, where `1 − √(1 − s2)` is all rounding).
fn subtended_cone(s2: f64) -> UniformCone {
    // At least the smallest f32, so that a sphere too far to resolve is still a cone.
    UniformCone::from_one_minus_cos((cap_from_sin2(s2 as f32) / std::f32::consts::TAU).max(f32::MIN_POSITIVE))
}

#[cfg(test)]
mod tests {
    use super::*;
    use pathmath::sequence::{Independent, Sampler};

    /// The light sampler is unbiased exactly when its pdf is the density of the
    /// directions it returns: then E[1/pdf] over the samples it returns (counting a
    /// `None` as 0) is the measure of the directions where the pdf is positive — here the
    /// whole cone the light subtends, whose solid angle is known. The same samples check
    /// that `light_pdf` (what MIS uses for BSDF-sampled hits) gives the same pdf. From
    /// five points of smallpt's room, whose light has a learned focus, 2·10⁵ samples
    /// each: the mean is within 5 standard errors (two-sided 6e-7) of the cone's solid
    /// angle, plus 1e-4 of it for f32 (the cone's Ω and each pdf carry relative rounding
    /// of a few 1e-7, and the membership tests' slack is 8 ulps), and the two pdfs agree to 1e-3 (f32 cones and distances) plus what f32
    /// directions cost at grazing angles.
    #[test]
    fn sphere_light_sampling_covers_the_cone_with_its_own_density() {
        let scene = crate::scenes::smallpt((64, 48));
        assert!(scene.focus[0].is_some(), "smallpt's light should have a focus");
        let k = scene.lights[0];
        let Shape::Sphere { centre, radius } = scene.objects[k].shape else { unreachable!() };
        let mut rng = Independent::new(3);
        for (i, p) in [Vec3::new(50.0, 1.0, 80.0), Vec3::new(2.0, 40.0, 60.0), Vec3::new(50.0, 81.0, 81.6), Vec3::new(73.0, 40.0, 78.0), Vec3::new(95.0, 78.0, 10.0)].into_iter().enumerate() {
            rng.start(i as u32, 0);
            let n = 200_000;
            let (mut sum, mut sum2) = (0.0f64, 0.0f64);
            for _ in 0..n {
                let Some(ls) = scene.sample_light(p, rng.next_1d(), rng.next_2d()) else { continue };
                assert!(ls.pdf.is_finite() && ls.pdf > 0.0 && ls.distance.is_finite());
                let q = p.as_dvec3() + ls.wi.as_dvec3() * ls.distance;
                let hit = Hit { point: q.as_vec3(), normal: ((q - centre) / radius).as_vec3(), shape: k };
                let again = scene.light_pdf(p, ls.wi, &hit);
                // The cap part is p_A d²/cos θ_l; wi and the normal in f32 make cos θ_l
                // uncertain by ~1e-7 absolute, which matters at grazing angles.
                let cos_l = (-hit.normal.dot(ls.wi)).max(1e-9);
                assert!((again - ls.pdf).abs() <= (1e-3 + 2e-7 / cos_l) * ls.pdf, "from {p}: light_pdf {again} vs sample pdf {} (cos θ_l {cos_l})", ls.pdf);
                let x = 1.0 / ls.pdf as f64;
                (sum, sum2) = (sum + x, sum2 + x * x);
            }
            let mean = sum / n as f64;
            let se = ((sum2 / n as f64 - mean * mean) / (n - 1) as f64).sqrt();
            let omega = cone_towards(p, centre, radius).1 as f64;
            assert!(mean.is_finite() && (mean - omega).abs() <= 5.0 * se + 1e-4 * omega, "from {p}: E[1/pdf] = {mean} ± {se}, cone {omega}");
        }
    }
}
