//! Deliberately wrong integrators: the harness's reference path tracer
//! ([`reference_radiance`](crate::testing::reference_radiance)) with one mistake put in,
//! each a mistake renderers have shipped. [`verify_integrator`] rejects every one with
//! its defaults; the table says which scenes catch it (`tests/integrator.rs` checks
//! that each fails, and fails there).
//!
//! | mistake | what it does | caught by (named by [`caught_by`](WrongIntegrator::caught_by)) | and by |
//! |---|---|---|---|
//! | [`MisWithoutSelectionProbability`](WrongIntegrator::MisWithoutSelectionProbability) | a BSDF-sampled hit's MIS weight uses the light's own density, without the probability of choosing the light | direct: a quad light and a sphere light (the only scene of two lights) | — |
//! | [`EmissionCountedTwice`](WrongIntegrator::EmissionCountedTwice) | next-event estimation and BSDF-sampled hits both count the light, neither weighted | direct: a quad light and a sphere light | every scene where a surface samples a light |
//! | [`RouletteWithoutOneOverQ`](WrongIntegrator::RouletteWithoutOneOverQ) | a path that survives roulette is not divided by its probability of surviving | closed furnace | the scenes with glass |
//! | [`RefractionWithoutEta2`](WrongIntegrator::RefractionWithoutEta2) | the eye path takes the importance weights of a refraction (no η²) | white furnace seen from inside glass | — (entering and leaving glass, the factors cancel) |
//! | [`ShadowRayIgnoresOccluders`](WrongIntegrator::ShadowRayIgnoresOccluders) | every light sample counts as visible | direct: a quad light behind a screen | the white furnaces, the lamps that reflect |
//! | [`ShadowRayBlockedByItsLight`](WrongIntegrator::ShadowRayBlockedByItsLight) | the shadow ray runs past the light's point and meets the light | direct: a quad light behind a screen | the other scenes of area lights |
//! | [`LampLightsItself`](WrongIntegrator::LampLightsItself) | the shadow ray leaves the light's shape out without asking whether the shading point lies on it | lamp that reflects: a quad | lamp that reflects: a sphere |
//! | [`NeeWithoutCosine`](WrongIntegrator::NeeWithoutCosine) | the light sample's cosine is left out | direct: a sky with a sun | every scene where a surface samples a light |
//! | [`StopsAtFirstDelta`](WrongIntegrator::StopsAtFirstDelta) | a path ends at a mirror or glass (no light sample can be taken there) | grey furnace: mirror | the scenes with glass |
//!
//! [`verify_integrator`]: crate::testing::verify_integrator

use glam::Vec3;

use crate::camera::Ray;
use crate::sequence::{Independent, Sampler};
use crate::testing::Scene;
use crate::testing::integrator::trace;

/// A mistake put into the reference path tracer (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WrongIntegrator {
    /// The MIS weight of a BSDF-sampled ray that finds a light uses the light's own
    /// density, `p_j(ωi)`, where the light sample's density is `P(j) p_j(ωi)`: the two
    /// weights no longer sum to 1, and light is lost wherever both strategies see it.
    /// With a single light `P(j) = 1` and it does no harm, so only a scene of several
    /// lights can see it.
    MisWithoutSelectionProbability,
    /// Emission is added at every hit, with weight 1, and next-event estimation adds the
    /// same light again, with weight 1: direct light counted twice where both can reach it.
    EmissionCountedTwice,
    /// Russian roulette ends a path with probability `1 − q`, and the survivors are not
    /// divided by `q`: every path that reaches the roulette depth loses its expected
    /// `1 − q`.
    RouletteWithoutOneOverQ,
    /// The eye path takes [`Bsdf::sample_importance`](crate::bsdf::Bsdf::sample_importance)'s
    /// weights: no `(η_o/η_i)²` through a refraction. A path that enters and leaves a
    /// glass object carries both factors, which cancel; one that starts inside glass (or
    /// ends on a light inside it) is off by η².
    RefractionWithoutEta2,
    /// The shadow ray of a light sample is never traced: every light sample counts as
    /// unoccluded.
    ShadowRayIgnoresOccluders,
    /// The shadow ray runs from the shading point along the light sample's direction to
    /// infinity (`any_hit` with no `t_max`), so it meets the light it aims at: an area
    /// light's samples are always blocked.
    ShadowRayBlockedByItsLight,
    /// The shadow ray of a light sample leaves the light's own shape out of the test
    /// (`Shapes::any_hit` with the light skipped: a convex light cannot block the way to
    /// its own first point) without asking whether the shading point lies on that shape.
    /// On a lamp that also reflects, the f32 hit point lies a hair off the surface, from
    /// where a quad fills a hemisphere and a sphere's near side surrounds it: the lamp
    /// lights itself. (`Shapes::unoccluded` did this before it knew.)
    LampLightsItself,
    /// The light sample's contribution `f L / p` without the `|cos θi|` of the rendering
    /// equation.
    NeeWithoutCosine,
    /// A path ends at its first delta vertex (a mirror or glass), where no light sample
    /// can be taken: delta surfaces look black.
    StopsAtFirstDelta,
}

impl WrongIntegrator {
    /// Every mistake, in the order of the table.
    pub const ALL: [WrongIntegrator; 9] = [
        WrongIntegrator::MisWithoutSelectionProbability,
        WrongIntegrator::EmissionCountedTwice,
        WrongIntegrator::RouletteWithoutOneOverQ,
        WrongIntegrator::RefractionWithoutEta2,
        WrongIntegrator::ShadowRayIgnoresOccluders,
        WrongIntegrator::ShadowRayBlockedByItsLight,
        WrongIntegrator::LampLightsItself,
        WrongIntegrator::NeeWithoutCosine,
        WrongIntegrator::StopsAtFirstDelta,
    ];

    /// The radiance along `ray` by the reference path tracer with this mistake in it: an
    /// estimator for [`verify_integrator`](crate::testing::verify_integrator).
    pub fn radiance(
        self,
        scene: &Scene,
        ray: Ray,
        sampler: &mut dyn Sampler,
        choices: &mut Independent,
    ) -> Vec3 {
        trace(scene, ray, sampler, choices, Some(self))
    }

    /// The scene that is built to catch it (one of [`analytic_scenes`]' names); others
    /// may catch it too.
    ///
    /// [`analytic_scenes`]: crate::testing::analytic_scenes
    #[must_use]
    pub fn caught_by(self) -> &'static str {
        match self {
            WrongIntegrator::MisWithoutSelectionProbability => {
                "direct: a quad light and a sphere light"
            }
            WrongIntegrator::EmissionCountedTwice => "direct: a quad light and a sphere light",
            WrongIntegrator::RouletteWithoutOneOverQ => "closed furnace",
            WrongIntegrator::RefractionWithoutEta2 => "white furnace seen from inside glass",
            WrongIntegrator::ShadowRayIgnoresOccluders => "direct: a quad light behind a screen",
            WrongIntegrator::ShadowRayBlockedByItsLight => "direct: a quad light behind a screen",
            WrongIntegrator::LampLightsItself => "lamp that reflects: a quad",
            WrongIntegrator::NeeWithoutCosine => "direct: a sky with a sun",
            WrongIntegrator::StopsAtFirstDelta => "grey furnace: mirror",
        }
    }
}
