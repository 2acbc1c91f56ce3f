//! pathmath in a `#![no_std]` crate: what a GPU kernel (rust-gpu, Rust CUDA), a
//! WebAssembly module without std or an embedded target would call — a shading frame,
//! Sobol samples, a warp, a BSDF, a light, MIS weights and a table (which needs `alloc`).
//! `.ci/run` builds it and checks that nothing in its dependency graph has its `std`
//! feature on. It is built for the host (the only target installed): a library, since a
//! binary would need an allocator and a panic handler of its own target.
//!
//! Build it only (`cargo build`, `cargo clippy`): the panic handler below makes rustc
//! refuse any build in which a crate of the graph links std — two definitions of the
//! `panic_impl` lang item — and the test harness is one.

#![no_std]

extern crate alloc;

use alloc::vec::Vec;

use pathmath::bsdf::{Bsdf, RoughConductor};
use pathmath::frame::Frame;
use pathmath::glam::{DVec3, Vec2, Vec3};
use pathmath::light::{Light, QuadLight};
use pathmath::mis::power_heuristic;
use pathmath::sampling::{self, Distribution1D, UniformCone, Warp};
use pathmath::sequence::{Sampler, Sobol};

/// A kernel has no std to unwind into: stop. (With std anywhere in the graph this is a
/// duplicate lang item, and the build fails: the check.)
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

/// Direct light at `p` (normal `n`, viewed from `wo`) from a quad light of unit radiance,
/// sample `index` of pixel `pixel`: one light sample and one BSDF sample, each weighted
/// by the power heuristic — the estimator of a path tracer's next-event estimation.
pub fn direct_light(p: Vec3, n: Vec3, wo: Vec3, pixel: u32, index: u32) -> Vec3 {
    let frame = Frame::from_normal(n);
    let bsdf = RoughConductor::new(0.3, Vec3::new(0.2, 0.9, 1.1), Vec3::new(3.9, 2.4, 2.2));
    let Ok(quad) = QuadLight::new(DVec3::new(-0.5, 2.0, -0.5), DVec3::X, DVec3::Z) else {
        return Vec3::ZERO;
    };
    let light = Light::Quad(quad);
    let mut sobol = Sobol::new(7);
    sobol.start(pixel, index);
    let wo_local = frame.to_local(wo);
    let mut radiance = Vec3::ZERO;
    // The light's strategy.
    let u_light = sobol.next_2d();
    if let Some(s) = light.sample(p, u_light) {
        let wi = frame.to_local(s.wi);
        let f = bsdf.eval(wo_local, wi) * wi.z.abs();
        let w = power_heuristic(1, s.pdf, 1, bsdf.pdf(wo_local, wi));
        radiance += f * (w / s.pdf);
    }
    // The BSDF's strategy.
    let (u, u_lobe) = (sobol.next_2d(), sobol.next_1d());
    if let Some(s) = bsdf.sample(wo_local, u, u_lobe) {
        let wi = frame.to_world(s.wi);
        let light_pdf = light.pdf(p, wi);
        if light_pdf > 0.0 {
            radiance += s.weight * power_heuristic(1, s.pdf, 1, light_pdf);
        }
    }
    radiance
}

/// A warp through its trait and its free function, each with its density and inverse.
pub fn warps(u: Vec2) -> (Vec3, f32, Option<Vec2>, Vec3, f32) {
    let cone = UniformCone::from_cos(0.9);
    let w = cone.sample(u);
    let d = sampling::cosine_hemisphere(u);
    (
        w,
        cone.pdf(w),
        cone.invert(w),
        d,
        sampling::cosine_hemisphere_pdf(d.z),
    )
}

/// A table built on the heap (`alloc`): one of `powers.len()` lights chosen by power, and
/// the probability of that choice.
pub fn choose(powers: &[f32], u: f32) -> Option<(usize, f32)> {
    let weights: Vec<f32> = powers.iter().map(|p| p.max(0.0)).collect();
    let table = Distribution1D::new(&weights).ok()?;
    let s = table.sample_discrete(u);
    Some((s.index, s.pmf))
}
