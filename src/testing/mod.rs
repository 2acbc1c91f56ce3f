//! The public verification harness: the checks of "verified" for any
//! [`Warp`](crate::sampling::Warp), yours included — in one call, [`verify`], with
//! defaults derived in [`Checks`]:
//!
//! 1. [`normalisation`] — ∫ pdf over the domain = 1, by deterministic quadrature on three
//!    grids;
//! 2. [`chi_square`] — goodness of fit of 10⁶ samples against the pdf integrated per cell;
//! 3. [`round_trip_derived`] — `invert(sample(u)) == u`, to within the rounding the map's
//!    conditioning allows;
//! 4. [`jacobian_adaptive`] — `pdf(sample(u)) · |det ∂sample/∂u| == 1` by finite
//!    differences whose step and error bound are chosen per point;
//! 5. [`finiteness`] — no NaN, no point outside the domain, for `u` on a grid that
//!    includes 0, 1 and 1 − 2⁻²⁴;
//! 6. [`positivity`] — `pdf(sample(u)) > 0`: no sample whose own density is 0, the
//!    square's edges and corners included.
//!
//! Each check is also a function of its own returning a report with a `passed` method
//! (and the fixed-step forms [`round_trip`] and [`jacobian`] for those who want them);
//! [`verify`] returns them all in a [`Verification`], whose `Display` says what ran, with
//! what parameters, and the worst cases. Binning and integration use charts of the warp's
//! [`Domain`](crate::sampling::Domain): `(r², φ)` on the disk and `(1 − cos θ, φ)` about
//! the axis on a cap, where equal cells have equal measure; beyond a
//! [`Domain::Cap`](crate::sampling::Domain::Cap), rows spaced geometrically in
//! `1 − cos θ` (split at the equator), which resolve a heavy tail where it falls fast.
//! Expected counts are integrated by the midpoint rule, refined next to the edges of the
//! support and in cells whose counts disagree (the samples choose where to look harder,
//! never the value). Densities with features thinner than a sub-cell need a larger
//! [`ChiSquareConfig::sub`] ([`Checks::sub`]).
//!
//! ```
//! use glam::{Vec2, Vec3};
//! use pathmath::sampling::{Domain, Warp};
//! use pathmath::testing;
//!
//! /// A user's warp: uniform directions on the hemisphere by z = u₀ (correct) ...
//! struct MyHemisphere;
//! impl Warp for MyHemisphere {
//!     type Point = Vec3;
//!     fn sample(&self, u: Vec2) -> Vec3 { pathmath::sampling::uniform_hemisphere(u) }
//!     // ... with a density that forgot the 1/(2π):
//!     fn pdf(&self, w: Vec3) -> f32 { if w.z >= 0.0 { 1.0 } else { 0.0 } }
//!     fn invert(&self, w: Vec3) -> Option<Vec2> { Some(pathmath::sampling::invert_uniform_hemisphere(w)) }
//!     fn domain(&self) -> Domain { Domain::Cap { axis: Vec3::Z, one_minus_cos: 1.0 } }
//! }
//! let norm = testing::normalisation(&MyHemisphere, 128);
//! assert!(!norm.passed(), "the harness catches the missing 1/(2π): ∫ pdf = {}", norm.integral);
//! assert!((norm.integral - std::f64::consts::TAU).abs() < 1e-3);
//! ```
//!
//! The parts, one file each: `verify.rs` ([`verify`], [`Checks`]), `charts.rs` (how a
//! domain is binned and integrated over), `quadrature.rs` (cell integrals;
//! [`normalisation`]), `chi_square.rs` ([`chi_square`], [`chi_square_discrete`]),
//! `pointwise.rs` (the round trip, [`finiteness`], [`positivity`]), `jacobian.rs` (the
//! Jacobian check),
//! `wrong.rs` (deliberately wrong warps).

use glam::{Vec2, Vec3};

mod bsdf;
mod charts;
mod chi_square;
mod cubature;
mod integrator;
mod jacobian;
mod pointwise;
mod quadrature;
mod verify;
pub mod wrong;

pub use bsdf::{
    Agreement, BsdfChecks, BsdfVerification, DirectionReport, ReciprocityReport, verify_bsdf,
};
pub use chi_square::{ChiSquareConfig, ChiSquareReport, chi_square, chi_square_discrete};
pub use integrator::{
    ClosedForm, IntegratorChecks, IntegratorVerification, Material, RegionReport, Scene,
    SceneReport, analytic_scenes, reference_radiance, verify_integrator, verify_integrator_on,
};
pub use jacobian::{JacobianReport, jacobian, jacobian_adaptive};
pub use pointwise::{
    FinitenessReport, PositivityReport, WorstCase, finiteness, positivity, round_trip,
    round_trip_derived,
};
pub use quadrature::{NormalisationReport, normalisation};
pub use verify::{Checks, Verification, verify};

/// A point type a [`Warp`](crate::sampling::Warp) may produce: `Vec2` (planar domains) or `Vec3` (directions,
/// barycentrics). The harness works on `Vec3`.
pub trait DomainPoint: Copy {
    /// As a `Vec3` (`z = 0` for planar points).
    fn to_vec3(self) -> Vec3;
    /// From a `Vec3` (dropping z for planar points).
    fn from_vec3(v: Vec3) -> Self;
}

impl DomainPoint for Vec2 {
    fn to_vec3(self) -> Vec3 {
        self.extend(0.0)
    }
    fn from_vec3(v: Vec3) -> Self {
        v.truncate()
    }
}

impl DomainPoint for Vec3 {
    fn to_vec3(self) -> Vec3 {
        self
    }
    fn from_vec3(v: Vec3) -> Self {
        v
    }
}
