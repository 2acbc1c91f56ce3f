//! §1.6 — The camera model: pinhole and thin-lens cameras, the raster → camera → world
//! mapping, and primary rays from film samples.
//!
//! # The mapping
//!
//! A film position `s ∈ [0, 1]²` (raster position divided by the resolution, `(0, 0)`
//! the top-left corner, y down as in images) becomes normalised device coordinates
//! `x = 2s₀ − 1`, `y = 1 − 2s₁` (y up), then a point on the image plane one unit in front
//! of the eye, `(x · a · tan(θv/2), y · tan(θv/2), 1)` in the camera's (right, up,
//! forward) frame, with `a` the aspect ratio width/height and `θv` the vertical field of
//! view. The world direction is that point in the look-at frame:
//! `forward = normalize(target − eye)`, `right = normalize(forward × up)`,
//! `up' = right × forward`. (Right-handed world, camera looking down its forward axis;
//! `right` points to the image's +x.)
//!
//! # The thin lens
//!
//! A lens of radius `r` focused at distance `d` sends every ray through the lens that
//! leaves one film point to one point on the plane of focus: the point the pinhole ray
//! reaches at depth `d`, `P = eye + d · dir / (dir · forward)`. A ray starts at a uniform
//! point of the lens disk, `eye + r (ρ₀ right + ρ₁ up')` with ρ from
//! [`crate::sampling::uniform_disk_concentric`], and heads for `P`. Points off the focus
//! plane blur into a circle of confusion of diameter `2r |z − d| / z` at depth z.

use core::fmt;

use glam::{Vec2, Vec3};

use crate::sampling::uniform_disk_concentric;

#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
/// A ray: origin and unit direction (the type of [`crate::spawn`], where rays leaving
/// surfaces are made).
pub use crate::spawn::Ray;

/// Why a camera cannot be built. Non-exhaustive: a `match` outside the crate needs a
/// `_` arm.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum CameraError {
    /// A position or direction (`"eye"`, `"target"`, `"up"`, or `"target − eye"` when the
    /// difference of two finite points overflows) has a NaN or infinite coordinate.
    NotFinite {
        /// Which argument.
        argument: &'static str,
        /// Its value.
        value: Vec3,
    },
    /// The eye and the target coincide: no view direction.
    NoViewDirection,
    /// The up vector is zero or parallel to the view direction.
    UpParallelToView,
    /// The vertical field of view is not in (0°, 180°).
    FieldOfView(f32),
    /// The aspect ratio is not finite and > 0.
    Aspect(f32),
    /// The aperture radius is negative or not finite.
    Aperture(f32),
    /// The focus distance is not finite and > 0.
    FocusDistance(f32),
    /// The near clipping distance is negative or not finite.
    NearClip(f32),
}

impl fmt::Display for CameraError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            CameraError::NotFinite { argument, value } => {
                write!(f, "the {argument} must be finite, got {value}")
            }
            CameraError::NoViewDirection => write!(f, "the eye and the target are the same point"),
            CameraError::UpParallelToView => {
                write!(f, "the up vector is zero or parallel to the view direction")
            }
            CameraError::FieldOfView(v) => write!(
                f,
                "vertical field of view must be in (0, 180) degrees, got {v}"
            ),
            CameraError::Aspect(a) => write!(f, "aspect ratio must be finite and > 0, got {a}"),
            CameraError::Aperture(r) => {
                write!(f, "aperture radius must be finite and >= 0, got {r}")
            }
            CameraError::FocusDistance(d) => {
                write!(f, "focus distance must be finite and > 0, got {d}")
            }
            CameraError::NearClip(d) => {
                write!(f, "near clipping distance must be finite and >= 0, got {d}")
            }
        }
    }
}

impl core::error::Error for CameraError {}

/// A pinhole or thin-lens camera (a pinhole is a thin lens of radius 0).
///
/// ```
/// use pathmath::camera::Camera;
/// use pathmath::glam::{Vec2, Vec3};
///
/// let cam = Camera::pinhole(Vec3::new(0.0, 1.0, 3.0), Vec3::new(0.0, 1.0, 0.0), Vec3::Y, 40.0, 1.0).unwrap();
/// // The film's centre looks at the target; a ray through a film point maps back to it
/// // (f32 rounding of a unit direction and its projection: a few 10⁻⁷; 10⁻⁶ and 10⁻⁵ leave room).
/// let centre = cam.ray(Vec2::splat(0.5), Vec2::ZERO);
/// assert!((centre.direction - -Vec3::Z).length() < 1e-6);
/// let d = cam.ray(Vec2::new(0.1, 0.9), Vec2::ZERO).direction;
/// assert!((cam.film_of(d).unwrap() - Vec2::new(0.1, 0.9)).length() < 1e-5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    eye: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    /// `tan(θv/2)` and `aspect · tan(θv/2)`: the image plane's half-extent at depth 1.
    half_height: f32,
    half_width: f32,
    lens_radius: f32,
    focus_distance: f32,
    /// Rays start this far along their direction (0: at the lens).
    near: f32,
}

impl Camera {
    /// A pinhole camera at `eye` looking at `target`, with `up` (any vector not parallel
    /// to the view) giving the image's vertical, a vertical field of view in degrees and
    /// an aspect ratio width/height.
    ///
    /// # Errors
    ///
    /// The first of: [`CameraError::NotFinite`] for a NaN or infinite eye, target or up
    /// vector (naming it), [`CameraError::NoViewDirection`],
    /// [`CameraError::UpParallelToView`], [`CameraError::FieldOfView`],
    /// [`CameraError::Aspect`].
    pub fn pinhole(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        vfov_degrees: f32,
        aspect: f32,
    ) -> Result<Camera, CameraError> {
        Camera::thin_lens(eye, target, up, vfov_degrees, aspect, 0.0, 1.0)
    }

    /// A thin-lens camera: as [`Camera::pinhole`], with a lens of `aperture_radius` (world
    /// units; 0 is a pinhole) focused at `focus_distance` along the view direction.
    ///
    /// # Errors
    ///
    /// Those of [`Camera::pinhole`], then [`CameraError::Aperture`] and
    /// [`CameraError::FocusDistance`].
    pub fn thin_lens(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        vfov_degrees: f32,
        aspect: f32,
        aperture_radius: f32,
        focus_distance: f32,
    ) -> Result<Camera, CameraError> {
        for (argument, value) in [
            ("eye", eye),
            ("target", target),
            ("up", up),
            ("target − eye", target - eye),
        ] {
            if !value.is_finite() {
                return Err(CameraError::NotFinite { argument, value });
            }
        }
        let forward = (target - eye)
            .try_normalize()
            .ok_or(CameraError::NoViewDirection)?;
        let right = forward
            .cross(up)
            .try_normalize()
            .ok_or(CameraError::UpParallelToView)?;
        // Parallel within rounding: the cross product is tiny and its direction noise.
        if forward.cross(up).length() < 1e-6 * up.length() {
            return Err(CameraError::UpParallelToView);
        }
        if !(vfov_degrees > 0.0 && vfov_degrees < 180.0) {
            return Err(CameraError::FieldOfView(vfov_degrees));
        }
        if !(aspect > 0.0 && aspect.is_finite()) {
            return Err(CameraError::Aspect(aspect));
        }
        if !(aperture_radius >= 0.0 && aperture_radius.is_finite()) {
            return Err(CameraError::Aperture(aperture_radius));
        }
        if !(focus_distance > 0.0 && focus_distance.is_finite()) {
            return Err(CameraError::FocusDistance(focus_distance));
        }
        let half_height = (0.5 * vfov_degrees.to_radians()).tan();
        Ok(Camera {
            eye,
            forward,
            right,
            up: right.cross(forward),
            half_height,
            half_width: aspect * half_height,
            lens_radius: aperture_radius,
            focus_distance,
            near: 0.0,
        })
    }

    /// The same camera — eye, view, field of view and aspect — with another lens: a thin
    /// lens of `aperture_radius` focused at `focus_distance` along the view (radius 0 is
    /// a pinhole, and the focus distance then changes no ray). Refuses what
    /// [`Camera::thin_lens`] refuses.
    pub fn with_lens(
        &self,
        aperture_radius: f32,
        focus_distance: f32,
    ) -> Result<Camera, CameraError> {
        if !(aperture_radius >= 0.0 && aperture_radius.is_finite()) {
            return Err(CameraError::Aperture(aperture_radius));
        }
        if !(focus_distance > 0.0 && focus_distance.is_finite()) {
            return Err(CameraError::FocusDistance(focus_distance));
        }
        Ok(Camera {
            lens_radius: aperture_radius,
            focus_distance,
            ..*self
        })
    }

    /// The same camera with its rays starting `distance` along their direction from the
    /// lens (a near clipping sphere about the lens point): what a camera standing outside
    /// a room's wall needs to see into the room, as smallpt's does (its rays start 140
    /// units in front of the eye). 0 is no clipping.
    pub fn with_near_clip(&self, distance: f32) -> Result<Camera, CameraError> {
        if !(distance >= 0.0 && distance.is_finite()) {
            return Err(CameraError::NearClip(distance));
        }
        Ok(Camera {
            near: distance,
            ..*self
        })
    }

    /// The near clipping distance (see [`Camera::with_near_clip`]).
    #[must_use]
    pub fn near_clip(&self) -> f32 {
        self.near
    }

    /// The solid-angle density of the pinhole's ray directions when the film position is
    /// uniform on `[0, 1]²`, which is also the raster Jacobian `|ds/dω|`: the film at
    /// depth 1 has area `A = 4 · half_width · half_height`, and a film area `dA` there is
    /// seen under `dω = cos³θ dA` (θ off `forward`: the distance is `1/cos θ` and the
    /// area is tilted by θ), so `p(ω) = 1 / (A cos³θ)` inside the film's frustum and 0
    /// outside it (to within 2⁻²⁰ of the film's half-extent, so that a ray through the
    /// film's edge, whose direction rounds, keeps its density). The pinhole's: for a thin
    /// lens, the density of the rays through the lens centre.
    ///
    /// ```
    /// # use pathmath::camera::Camera;
    /// # use pathmath::glam::{Vec2, Vec3};
    /// let cam = Camera::pinhole(Vec3::ZERO, Vec3::Z, Vec3::Y, 90.0, 1.0).unwrap();
    /// // The film at depth 1 is 2 × 2: at the centre the density is 1/4.
    /// assert!((cam.pdf_direction(Vec3::Z) - 0.25).abs() < 1e-6);
    /// ```
    #[must_use]
    pub fn pdf_direction(&self, direction: Vec3) -> f32 {
        let cos = direction.dot(self.forward) / direction.length();
        if cos.is_nan() || cos <= 0.0 {
            return 0.0;
        }
        // The film position, with 2⁻²⁰ of slack: the direction of a ray through the film's
        // edge rounds, and can land a few ulps outside it (its density must stay > 0).
        let x = direction.dot(self.right) / (direction.dot(self.forward) * self.half_width);
        let y = direction.dot(self.up) / (direction.dot(self.forward) * self.half_height);
        if x.abs().max(y.abs()) > 1.0 + 2f32.powi(-20) {
            return 0.0;
        }
        1.0 / (4.0 * self.half_width * self.half_height * cos * cos * cos)
    }

    /// The pinhole's importance `W(ω) = 1 / (A cos⁴θ)` towards `direction` (pbrt-v4's
    /// `PerspectiveCamera::We` with a lens of unit area): the response per unit radiance
    /// arriving along `−direction` that, integrated over the film's frustum with the
    /// `cos θ` of the film, `∫ W cos θ dω = ∫ p(ω) dω = 1`, gives the image's mean. It is
    /// [`Camera::pdf_direction`] over `cos θ`, 0 outside the frustum: a light path that
    /// reaches the eye along `−direction` adds `W(ω) · cos θ`-weighted radiance to the
    /// pixel at [`Camera::film_of`].
    #[must_use]
    pub fn importance(&self, direction: Vec3) -> f32 {
        let cos = direction.dot(self.forward) / direction.length();
        if cos > 0.0 {
            self.pdf_direction(direction) / cos
        } else {
            0.0
        }
    }

    /// The lens radius (0 for a pinhole).
    #[must_use]
    pub fn aperture_radius(&self) -> f32 {
        self.lens_radius
    }

    /// The distance of the plane of focus along the view direction.
    #[must_use]
    pub fn focus_distance(&self) -> f32 {
        self.focus_distance
    }

    /// The eye (the lens centre).
    #[must_use]
    pub fn eye(&self) -> Vec3 {
        self.eye
    }

    /// The unit view direction.
    #[must_use]
    pub fn forward(&self) -> Vec3 {
        self.forward
    }

    /// The camera frame `(right, up, forward)`, orthonormal.
    #[must_use]
    pub fn frame(&self) -> (Vec3, Vec3, Vec3) {
        (self.right, self.up, self.forward)
    }

    /// The image plane's half-extent at depth 1 along `forward`: `(aspect · tan(θv/2),
    /// tan(θv/2))`. A film area `dA` at depth 1 subtends `dω = cos³θ dA` at the eye (θ
    /// off `forward`), which is what a light path splatted onto the film needs (the
    /// pinhole's importance, pbrt-v4's `PerspectiveCamera::We`).
    #[must_use]
    pub fn half_extent(&self) -> Vec2 {
        Vec2::new(self.half_width, self.half_height)
    }

    /// The film position of raster pixel `(x, y)` plus an offset within it (`0.5, 0.5`
    /// is the pixel centre), for an image of `width × height` pixels.
    #[must_use]
    pub fn film(pixel: (u32, u32), offset: Vec2, width: u32, height: u32) -> Vec2 {
        Vec2::new(
            (pixel.0 as f32 + offset.x) / width as f32,
            (pixel.1 as f32 + offset.y) / height as f32,
        )
    }

    /// The unnormalised pinhole direction through film position `s` (depth 1 along
    /// `forward`).
    fn through(&self, s: Vec2) -> Vec3 {
        let x = (2.0 * s.x - 1.0) * self.half_width;
        let y = (1.0 - 2.0 * s.y) * self.half_height;
        x * self.right + y * self.up + self.forward
    }

    /// The primary ray through film position `s ∈ [0, 1]²` (see the module docs), with
    /// `lens ∈ [0, 1]²` choosing the point on the lens (ignored by a pinhole).
    #[must_use]
    pub fn ray(&self, s: Vec2, lens: Vec2) -> Ray {
        let d = self.through(s);
        let (origin, direction) = if self.lens_radius == 0.0 {
            (self.eye, d.normalize())
        } else {
            // d · forward = 1, so the focus point is eye + focus_distance · d.
            let focus = self.eye + self.focus_distance * d;
            let p = uniform_disk_concentric(lens) * self.lens_radius;
            let origin = self.eye + p.x * self.right + p.y * self.up;
            (origin, (focus - origin).normalize())
        };
        Ray {
            origin: origin + self.near * direction,
            direction,
        }
    }

    /// The film position whose pinhole ray points along `direction` (the inverse
    /// mapping, for splatting light paths onto the film); `None` behind the camera or
    /// outside the film.
    #[must_use]
    pub fn film_of(&self, direction: Vec3) -> Option<Vec2> {
        let z = direction.dot(self.forward);
        if z.is_nan() || z <= 0.0 {
            return None;
        }
        let x = direction.dot(self.right) / (z * self.half_width);
        let y = direction.dot(self.up) / (z * self.half_height);
        let s = Vec2::new(0.5 * (x + 1.0), 0.5 * (1.0 - y));
        (s.min_element() >= 0.0 && s.max_element() <= 1.0).then_some(s)
    }
}
