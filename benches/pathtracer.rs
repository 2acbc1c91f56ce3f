//! Time of small renders with the path tracer example's own render loop
//! (`render::render`, on one thread): the Cornell box at 32 × 32 × 8 spp per strategy
//! (bidirectional path tracing included), and smallpt's scene at 32 × 24 × 8 spp. `cargo bench --bench pathtracer`. Divide
//! 8192 (smallpt: 6144) by the time for camera samples per second.

#![allow(dead_code, unused_imports)] // the example's modules (and their test modules) carry more than this bench uses

#[path = "../examples/pathtracer/bdpt.rs"]
mod bdpt;
#[path = "../examples/pathtracer/geometry.rs"]
mod geometry;
#[path = "../examples/pathtracer/integrator.rs"]
mod integrator;
#[path = "../examples/pathtracer/lights.rs"]
mod lights;
#[path = "../examples/pathtracer/material.rs"]
mod material;
#[path = "../examples/pathtracer/render.rs"]
mod render;
#[path = "../examples/pathtracer/scene.rs"]
mod scene;
#[path = "../examples/pathtracer/scenes.rs"]
mod scenes;

use criterion::{Criterion, criterion_group, criterion_main};
use indicatif::ProgressBar;

use render::{Estimator, SamplerName, Settings};

fn settings(estimator: Estimator, sampler: SamplerName) -> Settings {
    Settings { spp: 8, sampler, estimator, seed: 1, max_depth: 64, roulette: true, clamp: true }
}

fn bench(c: &mut Criterion) {
    let hidden = ProgressBar::hidden();
    let scene = scenes::cornell((32, 32));
    let mut g = c.benchmark_group("cornell 32x32 x 8 spp, one thread");
    g.sample_size(20);
    for (name, estimator) in [("bsdf", Estimator::Bsdf), ("light", Estimator::Light), ("mis", Estimator::Mis)] {
        let s = settings(estimator, SamplerName::Sobol);
        g.bench_function(format!("{name}, sobol"), |b| b.iter(|| render::render(&scene, &s, 1, &hidden).0));
    }
    let s = settings(Estimator::Mis, SamplerName::Independent);
    g.bench_function("mis, independent", |b| b.iter(|| render::render(&scene, &s, 1, &hidden).0));
    let s = settings(Estimator::Bdpt, SamplerName::Sobol);
    g.bench_function("bdpt, sobol", |b| b.iter(|| render::render(&scene, &s, 1, &hidden).0));
    g.finish();
    // smallpt's nine spheres and its own image formation (2 × 2 subpixels, tent filter):
    // the throughput goal's scene, whose f64 spheres of radius 10⁵ are the hot loop.
    let scene = scenes::smallpt((32, 24));
    let mut g = c.benchmark_group("smallpt 32x24 x 8 spp, one thread");
    g.sample_size(20);
    for (name, estimator) in [("mis, sobol", Estimator::Mis), ("smallpt's estimator", Estimator::Smallpt), ("bdpt, sobol", Estimator::Bdpt)] {
        let s = settings(estimator, if estimator == Estimator::Smallpt { SamplerName::Independent } else { SamplerName::Sobol });
        // Light tracing adds to pixels after smallpt's clamp would see them: unclamped.
        let s = Settings { clamp: estimator != Estimator::Bdpt, ..s };
        g.bench_function(name, |b| b.iter(|| render::render(&scene, &s, 1, &hidden).0));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
