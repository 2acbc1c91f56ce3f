//! Time of small renders with the path tracer example's own render loop
//! (`render::render`, on one thread): the Cornell box at 32 × 32 × 8 spp per strategy,
//! and smallpt's scene at 32 × 24 × 8 spp. `cargo bench --bench pathtracer`. Divide
//! 8192 (smallpt: 6144) by the time for camera samples per second.

#![allow(dead_code, unused_imports)] // the example's modules carry more than this bench uses

#[path = "../examples/common/mod.rs"]
#[allow(unused_macros)]
mod common;
#[path = "../examples/pathtracer/integrator.rs"]
mod integrator;
#[path = "../examples/pathtracer/render.rs"]
mod render;
#[path = "../examples/pathtracer/scene.rs"]
mod scene;
#[path = "../examples/pathtracer/scenes.rs"]
mod scenes;

use criterion::{Criterion, criterion_group, criterion_main};
use indicatif::ProgressBar;

use integrator::Strategy;
use render::{SamplerName, Settings};

fn settings(strategy: Strategy, sampler: SamplerName) -> Settings {
    Settings {
        spp: 8,
        sampler,
        strategy,
        seed: 1,
        max_depth: 64,
        roulette: true,
    }
}

fn bench(c: &mut Criterion) {
    let hidden = ProgressBar::hidden();
    let scene = scenes::cornell((32, 32), false);
    let mut g = c.benchmark_group("cornell 32x32 x 8 spp, one thread");
    g.sample_size(20);
    for (name, strategy) in [
        ("bsdf", Strategy::Bsdf),
        ("light", Strategy::Light),
        ("mis", Strategy::Mis),
    ] {
        let s = settings(strategy, SamplerName::Sobol);
        g.bench_function(format!("{name}, sobol"), |b| {
            b.iter(|| render::render(&scene, &s, 1, &hidden).0)
        });
    }
    let s = settings(Strategy::Mis, SamplerName::Independent);
    g.bench_function("mis, independent", |b| {
        b.iter(|| render::render(&scene, &s, 1, &hidden).0)
    });
    g.finish();
    // smallpt's nine spheres: f64 spheres of radius 10⁵ are the hot loop.
    let scene = scenes::smallpt((32, 24));
    let mut g = c.benchmark_group("smallpt 32x24 x 8 spp, one thread");
    g.sample_size(20);
    let s = settings(Strategy::Mis, SamplerName::Sobol);
    g.bench_function("mis, sobol", |b| {
        b.iter(|| render::render(&scene, &s, 1, &hidden).0)
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
