//! # pathmath — the mathematics a path tracer needs, each piece proven numerically
//!
//! pathmath is a crate, a book (`docs/`) and a set of runnable examples. Every concept
//! of the seed notes "Phase 1 — Math for Graphics" has a module here, a derivation in
//! the book, an example that writes a picture and prints what it proves, and tests
//! that fail if the concept is implemented wrongly.
//!
//! ## Concept map
//!
//! | seed section | concept | module | example | tests |
//! |---|---|---|---|---|
//! | 1.1 | dot, cross, reflect, refract (Snell, TIR), Fresnel | [`vector`] | `vectors` | `tests/vector.rs` |
//! | 1.2 | orthonormal bases, local/tangent frame | [`frame`] | `frames` | `tests/frame.rs` |
//! | 1.2 | homogeneous coordinates, inverse-transpose normals | [`transform`] | `transforms` | `tests/transform.rs` |
//! | 1.3 | flux, irradiance, intensity, radiance | [`radiometry`] | `radiometry` | `tests/radiometry.rs` |
//! | 1.3 | solid angle, dω = sin θ dθ dφ, area ↔ solid angle | [`solid_angle`] | `solid_angle` | `tests/solid_angle.rs` |
//! | 1.4 | PDFs, warps, importance sampling, GGX, tables | [`sampling`] | `sampling` | `tests/sampling*.rs`, `tests/distributions.rs` |
//! | 1.4, 1.5 | phase functions of participating media: Henyey–Greenstein | [`sampling::HenyeyGreenstein`] | `sampling` | `tests/sampling.rs` |
//! | 1.4 | lobes: von Mises–Fisher, Beckmann's microfacet normals | [`sampling::VonMisesFisher`], [`sampling::BeckmannNormals`] | `sampling` | `tests/sampling.rs` |
//! | 1.4, 1.6 | 1-D shapes (linear, tent, exponential, logistic, normal, Box–Muller) and pixel filters (tent, Gaussian) | [`sampling::Exponential`], [`sampling::PixelFilter`], … | `sampling` | `tests/sampling_densities.rs` |
//! | 1.4 | many lights: weighted reservoir sampling, resampled importance sampling and its contribution weight | [`sampling::Reservoir`], [`sampling::resample`] | — | `tests/reservoir.rs` |
//! | 1.4 | a table restricted to any window: summed-area table | [`sampling::WindowedDistribution2D`] | — | `tests/windowed.rs` |
//! | 1.4 | verifying any warp in one call ([`testing::verify`]): normalisation, χ², inverse, Jacobian, finiteness, positivity | [`testing`] | `sampling` | `tests/harness.rs`, `tests/properties.rs` |
//! | 1.4 | Monte Carlo estimators, Welford, intervals, convergence studies | [`estimate`] | `convergence` | `tests/sequence.rs` |
//! | 1.4 | independent, stratified, Halton and Sobol samplers (Owen-scrambled) | [`sequence`] | `convergence` | `tests/sequence.rs` |
//! | 1.4 | multiple importance sampling | [`mis`] | `mis` | `tests/mis.rs` |
//! | 1.5 | the rendering equation, path tracing, NEE + MIS, Russian roulette; smallpt ported; bidirectional path tracing | (examples) | `rendering_equation`, `pathtracer`, `smallpt`, `bdpt` | their own (closed forms, region tests, g++ smallpt's image) |
//! | 1.5 | BSDFs: Lambertian, mirror, smooth and rough dielectric, rough conductor (GGX); radiance and importance | [`bsdf`] | `bsdfs`, `pathtracer` | `tests/bsdf.rs` |
//! | 1.5 | verifying any BSDF in one call ([`testing::verify_bsdf`]): χ², normalisation, weights, energy, reciprocity, finiteness | [`testing`] | `bsdfs` | `tests/bsdf.rs` |
//! | 1.4, 1.5 | area lights sampled from a shading point: quads (spherical rectangle or area), spheres (cone, visible cap) | [`light`] | `pathtracer` | `tests/light.rs` |
//! | 1.4, 1.5 | a scene's lights together: the choice of a light (uniform or by power), one sample with its radiance, density and shadow ray, the density MIS needs for a ray that found a light | [`light::Lights`] | `pathtracer`, `bdpt` | `tests/light.rs` |
//! | 1.5 | where light subpaths start: emission sampling (a point by area, a face, a cosine direction) | [`light::Light::sample_emission`] | `bdpt` | `tests/light.rs`, the `bdpt` example's closed forms |
//! | 1.4, 1.5 | an environment light: an RGB sky sampled by luminance, for light sampling and escaped rays | [`light::EnvironmentLight`] | `pathtracer --scene sky` | `tests/light.rs`, the `pathtracer` example's white furnace and sky tests |
//! | 1.5 | where a ray meets a sphere or a quad, and the hit point's error bound; a flat list of shapes with payloads | [`shape`] | `pathtracer` | `tests/shape.rs` |
//! | 1.2, 1.5 | pieces that compose: f32 rays into f64 shapes, spawned rays, grey furnaces of every BSDF wired as a renderer wires them | [`shape`], [`spawn`], [`bsdf`] | `pathtracer` | `tests/compose.rs` |
//! | 1.2, 1.5 | rays leaving surfaces: origins offset by the hit point's error bound, shadow segments | [`spawn`] | `pathtracer` | `tests/spawn.rs` |
//! | 1.6 | camera model: pinhole and thin lens | [`camera`] | `camera`, `pathtracer` | `tests/camera.rs` |
//!
//! Run an example with `cargo run --release --example <name>`; each writes its
//! pictures to `figures/` (or the directory given as its first argument).
//!
//! ## Conventions
//!
//! - Geometry is `f32` with `glam::Vec2` / `glam::Vec3`; sums over many samples
//!   accumulate in `f64`. f32 because a renderer's directions and points are f32 (half
//!   the memory and twice the SIMD width of f64), and its rounding is what a renderer's
//!   warps must survive; where f32 would lose the answer (spherical triangles and
//!   rectangles, the sphere's irradiance near the horizon), the computation runs in f64
//!   inside and says so. The crate re-exports the glam it is written against
//!   (`pathmath::glam`), so that a user's `Vec3` is the crate's.
//! - The local shading frame is **z-up**: θ is measured from +z, φ from +x toward +y,
//!   and `cos θ = w.z`. [`frame::Frame`] maps between it and world space.
//! - [`vector::refract`] follows the seed and GLSL: `v` points **toward** the surface,
//!   `n` faces against `v`, `eta = n1 / n2`; it returns `None` on total internal
//!   reflection. [`vector::fresnel_dielectric`] takes the same `eta = n1 / n2`.
//! - A PDF is with respect to the measure named in its doc comment: area for points,
//!   **solid angle** for directions. A PDF returns 0 outside its support.
//! - **Arguments** follow one rule per kind, in every public function:
//!
//!   | kind | rule | for example |
//!   |---|---|---|
//!   | order | the point something is seen from first, then the geometry, then the sample `u ∈ [0, 1]²`, then the uniform for a discrete choice (`u_lobe`) | `Light::sample(p, u)`, `solid_angle::sphere_seen_from(p, center, radius)`, `SphericalRectangle::new(p, corner, e0, e1)`, `Bsdf::sample(wo, u, u_lobe)` |
//!   | a cone | `cos θmax`, or `1 − cos θmax` where a tiny cone needs the digits (the constructor says which) | `UniformCone::from_cos`, `UniformCone::from_one_minus_cos`, `SphereLight::with_visible_cap(axis, 1 − cos)` |
//!   | a solid angle | returned in steradians, never as a cone's cosine | `solid_angle::cap(cos)`, `Light::solid_angle(p)` |
//!   | a density | named by its measure (area, solid angle, the square); 0 outside the support; a pdf function takes what it depends on and nothing else | `cosine_hemisphere_pdf(cos θ)`, `uniform_sphere_pdf()`, `Warp::pdf(point)` |
//!   | precision | directions, shading points, samples, densities and colours are f32; geometry a caller holds in f64 (scene points, lights, solid angles seen from a point) is `DVec3`/f64; functions that compute in f64 inside take either (`impl Into<DVec3>`), and a direction they take may have any length — an f32 direction the library hands out goes in as it is (see below) | `QuadLight::new(corner, e0, e1)` (f64), `SphericalTriangle::from_point(p, …)`, `Shapes::intersect(origin, direction, t_max)` (either) |
//!   | bad input | a constructor of what comes from data (a scene, a table) returns `Result` or `Option` and says why; one whose bad input is a programming error panics with the reason; where both forms exist the fallible one is `try_new` (`try_<name>` beside a named constructor) and the panicking one panics with the same message; a hot-loop function `debug_assert!`s its preconditions or rejects them, and documents what release builds return | `QuadLight::new` (`LightError`), `UniformCone::from_cos` (panics), `RoughConductor::try_new` (`BsdfError`) beside `RoughConductor::new` (panics), `cap(cos)`, `Bsdf::sample` (`None` for NaN) |
//!
//!   **Which constructor to call.** A value read from a scene file or typed by a user
//!   goes through `try_*`: its error names the parameter and the value, for the message
//!   the user sees, and the program decides what to do (report it, fall back to another
//!   material). A constant written in code goes through `new` (or `<name>`): bad data
//!   there is a bug, and the panic says which parameter. `new` is
//!   `try_new(..).unwrap_or_else(|e| panic!("{e}"))`, so the two accept exactly the same
//!   values; the [`bsdf`] module docs give the BSDFs' ranges.
//!
//!   **What one function returns, the next accepts.** A direction the library hands out
//!   — [`camera::Camera::ray`], [`spawn::spawn_ray`], [`frame::Frame::to_world`], a warp —
//!   is f32 and unit only to f32's rounding, ~10⁻⁷: in f64 it is not unit. Whatever takes
//!   it in f64 takes it as it is (`impl Into<DVec3>`: an f32 converts to f64 exactly)
//!   and does not assume `|d| = 1`: the shapes keep `a = d·d` in their quadratic, so the
//!   ray intersected is the caller's ray, and the hit point is inside the error bound it
//!   reports. Renormalising in f64 would silently change the ray instead; assuming unit
//!   length puts the point 10⁻⁷ t off the surface, where a spawned ray starts on the wrong
//!   side (`tests/compose.rs` wires the pieces as a renderer would and checks it). Shadow
//!   rays follow the same rule end to end: two f32 surface points, their exact f64
//!   difference, f64 intersections up to [`spawn::SEGMENT_T_MAX`].
//!
//!   Each warp has one free function for the hot loop (`cosine_hemisphere(u)` with
//!   `cosine_hemisphere_pdf(cos θ)`, the names of the 0.1 contract) and a type that
//!   implements [`sampling::Warp`] for code that takes any warp (the harness, MIS
//!   estimators); the two are the same code. The names this rule changed in 0.2 stay one
//!   release as deprecated aliases: `solid_angle::sphere_from_point(center, radius, p)`
//!   (the point last, f32), `triangle_from_point` and `parallelogram_from_point` (f32)
//!   became `*_seen_from` in f64; `mis::power_heuristic_beta`, `maximum_heuristic` and
//!   `cutoff_heuristic` became `mis::Heuristic` (see [`mis`] for which spelling to use).
//! - Inputs that must be unit length are checked with `debug_assert!`; every function
//!   documents its preconditions and what it returns for input outside them. No legal
//!   input produces NaN.
//!
//! ## Features and `no_std`
//!
//! | feature | default | what it adds |
//! |---|---|---|
//! | `std` | on | the standard library: std's float functions (`f32::sqrt`, `sin`, `exp`, …) |
//! | `testing` | on, needs `std` | [`testing`]: verify a warp, a BSDF or an integrator in one call |
//! | `parallel` | on, needs `std` | large tables (`CompactDistribution2D`, the skies) build their rows on every core (rayon) |
//!
//! With `default-features = false` the crate is `#![no_std]`: it needs `core`, `alloc`
//! (tables, environment maps and a scene's lights allocate once, when built) and `libm`,
//! as glam, rand_core, rand_pcg and sobol_burley do, so that the same warps, frames,
//! BSDFs, MIS weights, samplers, lights and shapes run where std does not — a GPU kernel
//! (rust-gpu, Rust CUDA), a WebAssembly module without std, an embedded target:
//!
//! ```toml
//! pathmath = { version = "0.2", default-features = false }
//! ```
//!
//! - Every module but [`testing`] is there, with the same API. `.ci/no_std_check` in the
//!   repository is such a crate: a `#![no_std]` library that builds with nothing in its
//!   dependency graph on std.
//! - The float functions core lacks (`sqrt`, `sin`, `atan2`, `ln`, `exp`, `powf`, …) are
//!   libm's, in glam and here: results may differ from the std build's in the last bits
//!   (libm's against the platform's, within 2 ulps: the tests compare every function),
//!   so a picture may differ by rounding, not more. The std build calls std's, as before.
//! - The error types implement `core::error::Error`, which std re-exports as
//!   `std::error::Error`: the same trait, so `?` into a `Box<dyn std::error::Error>` works
//!   as before.
//! - [`sampling::AsDistribution`] and [`sequence::RngSampler`] take any `rand::Rng`
//!   (rand without its std feature; a seeded `rand_pcg::Pcg32` works anywhere).
//! - The tables of Sobol's first 64 dimensions are a `static` computed when the crate is
//!   built (`build.rs`): outside `testing` the crate has no global state to initialise
//!   or lock.
//! - Not available: `testing`, whose statistics come from statrs (std only) and which keeps
//!   hash maps of lobes and its analytic scenes built once (a `std::sync::OnceLock`);
//!   `parallel`, which needs threads. Without it the large tables build on one thread,
//!   to the same table.
//!
//! ## Math in these docs
//!
//! Formulas are written in plain Unicode so that they read the same in the source and
//! in rustdoc. The book's chapters (`docs/src/`) carry the full derivations; their code
//! blocks are compiled and run as doctests of this crate (a `book` module visible only
//! to `cargo test`), so the book cannot drift from the code. To read the book with its
//! formulas typeset, offline, run `scripts/book.sh` in the repository and open
//! `docs/book/index.html` (the script installs mdBook and mdbook-katex at pinned
//! versions; the math is rendered at build time, with no JavaScript or CDN).

#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

extern crate alloc;
// The unit tests of the `no_std` build (`cargo test --lib --no-default-features`) use
// std's test harness, `println!` and collections (std linked, its float methods are the
// ones they call: see `math`).
#[cfg(all(test, not(feature = "std")))]
#[macro_use]
extern crate std;

/// The exact `glam` the API is written in: `use pathmath::glam::Vec3;` gives the `Vec3`
/// that every function here takes (another glam version's `Vec3` is another type).
pub use glam;

pub mod bsdf;
pub mod camera;
pub mod estimate;
pub mod frame;
pub mod light;
// Unused wherever std is linked (std's inherent float methods win): see its docs.
#[allow(dead_code)]
mod math;
pub mod mis;
pub mod radiometry;
pub mod sampling;
pub mod sequence;
pub mod shape;
pub mod solid_angle;
pub mod spawn;
#[cfg(feature = "testing")]
pub mod testing;
pub mod transform;
pub mod vector;

/// The book's chapters, included so that `cargo test` compiles and runs their code.
#[cfg(doctest)]
pub mod book {
    #[doc = include_str!("../docs/src/introduction.md")]
    pub struct Introduction;
    #[doc = include_str!("../docs/src/ch1-1-vector-algebra.md")]
    pub struct Ch1_1VectorAlgebra;
    #[doc = include_str!("../docs/src/ch1-2-coordinate-systems.md")]
    pub struct Ch1_2CoordinateSystems;
    #[doc = include_str!("../docs/src/ch1-3-radiometry.md")]
    pub struct Ch1_3Radiometry;
    #[doc = include_str!("../docs/src/ch1-4-probability.md")]
    pub struct Ch1_4Probability;
    #[doc = include_str!("../docs/src/ch1-4-qmc-mis.md")]
    pub struct Ch1_4QmcMis;
    #[doc = include_str!("../docs/src/ch1-5-rendering-equation.md")]
    pub struct Ch1_5RenderingEquation;
    #[doc = include_str!("../docs/src/ch1-5-verifying-an-integrator.md")]
    pub struct Ch1_5VerifyingAnIntegrator;
    #[doc = include_str!("../docs/src/ch1-5-bsdfs.md")]
    pub struct Ch1_5Bsdfs;
    #[doc = include_str!("../docs/src/ch1-5-bdpt.md")]
    pub struct Ch1_5Bdpt;
    #[doc = include_str!("../docs/src/appendix-measurements.md")]
    pub struct AppendixMeasurements;
    #[doc = include_str!("../docs/src/ch1-6-camera.md")]
    pub struct Ch1_6Camera;
    #[doc = include_str!("../README.md")]
    pub struct Readme;
}
