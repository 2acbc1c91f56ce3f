//! Time of small renders with the path tracer's own integrator and the renderers' film,
//! on one thread: the Cornell box at 32 × 32 × 8 spp per strategy, and smallpt's scene at
//! 32 × 24 × 8 spp. `cargo bench --bench pathtracer`. Divide 8192 (smallpt: 6144) by the
//! time for camera samples per second.

#[path = "../render/film.rs"]
mod film;
mod integrator;
#[path = "../render/scenes.rs"]
mod scenes;

use criterion::{Criterion, criterion_group, criterion_main};
use indicatif::ProgressBar;

use film::{SamplerName, Sampling, render};
use integrator::{Integrator, PathTracer, Strategy};

fn bench(c: &mut Criterion) {
    let hidden = ProgressBar::hidden();
    let sampling = |sampler| Sampling {
        spp: 8,
        sampler,
        seed: 1,
    };
    let tracer = |scene, strategy| PathTracer {
        scene,
        integrator: Integrator {
            strategy,
            max_depth: 64,
            roulette: true,
        },
    };
    let scene = scenes::cornell((32, 32), false);
    let mut g = c.benchmark_group("cornell 32x32 x 8 spp, one thread");
    g.sample_size(20);
    let cases = [
        ("bsdf, sobol", Strategy::Bsdf, SamplerName::Sobol),
        ("light, sobol", Strategy::Light, SamplerName::Sobol),
        ("mis, sobol", Strategy::Mis, SamplerName::Sobol),
        ("mis, independent", Strategy::Mis, SamplerName::Independent),
    ];
    for (name, strategy, sampler) in cases {
        let (t, s) = (tracer(&scene, strategy), sampling(sampler));
        g.bench_function(name, |b| {
            b.iter(|| render(&scene.camera, (32, 32), &s, &t, 1, &hidden))
        });
    }
    g.finish();
    // smallpt's nine spheres: f64 spheres of radius 10⁵ are the hot loop.
    let scene = scenes::smallpt((32, 24));
    let mut g = c.benchmark_group("smallpt 32x24 x 8 spp, one thread");
    g.sample_size(20);
    let (t, s) = (tracer(&scene, Strategy::Mis), sampling(SamplerName::Sobol));
    g.bench_function("mis, sobol", |b| {
        b.iter(|| render(&scene.camera, (32, 24), &s, &t, 1, &hidden))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
