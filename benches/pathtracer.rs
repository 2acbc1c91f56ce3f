//! Time of a small Cornell-box render (32 × 32 pixels, 8 samples each, one thread) with
//! the path tracer example's own code, per strategy: `cargo bench --bench pathtracer`.
//! Divide 8192 (smallpt: 6144) by the time for paths per second.

#![allow(dead_code, unused_imports)] // the example's modules (and their test modules) carry more than this bench uses

#[path = "../examples/pathtracer/geometry.rs"]
mod geometry;
#[path = "../examples/pathtracer/integrator.rs"]
mod integrator;
#[path = "../examples/pathtracer/material.rs"]
mod material;
#[path = "../examples/pathtracer/scene.rs"]
mod scene;
#[path = "../examples/pathtracer/scenes.rs"]
mod scenes;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::Vec3;
use pathmath::sequence::{Independent, Sampler, Sobol};

use integrator::{Strategy, camera_ray, radiance};

fn render(scene: &scene::Scene, sampler: &mut dyn Sampler, strategy: Strategy, smallpt: bool) -> Vec3 {
    let mut sum = Vec3::ZERO;
    for y in 0..scene.height {
        for x in 0..scene.width {
            for i in 0..8 {
                sampler.start(y * scene.width + x, i);
                let ray = if smallpt {
                    let (w, h) = (scene.width as f64, scene.height as f64);
                    let r = scenes::smallpt_ray((x, y), ((i % 2) as f64, (i / 2 % 2) as f64), sampler.next_2d(), (w, h));
                    sampler.next_2d(); // the lens dimensions, as in the example
                    r
                } else {
                    camera_ray(scene, (x, y), sampler)
                };
                let mut choices = Independent::new(2);
                choices.start(y * scene.width + x, i);
                sum += radiance(scene, ray, sampler, &mut choices, strategy, true, 64);
            }
        }
    }
    sum
}

fn bench(c: &mut Criterion) {
    let scene = scenes::cornell((32, 32));
    let mut g = c.benchmark_group("cornell 32x32 x 8 spp, one thread");
    g.sample_size(20);
    for (name, strategy) in [("bsdf", Strategy::Bsdf), ("light", Strategy::Light), ("mis", Strategy::Mis)] {
        let mut sobol = Sobol::new(1);
        g.bench_function(format!("{name}, sobol"), |b| b.iter(|| render(&scene, &mut sobol, strategy, false)));
    }
    let mut ind = Independent::new(1);
    g.bench_function("mis, independent", |b| b.iter(|| render(&scene, &mut ind, Strategy::Mis, false)));
    g.finish();
    // smallpt's nine spheres and its own primary rays (2 × 2 subpixels, tent filter):
    // the throughput goal's scene, whose f64 spheres of radius 10⁵ are the hot loop.
    let scene = scenes::smallpt((32, 24));
    let mut g = c.benchmark_group("smallpt 32x24 x 8 spp, one thread");
    g.sample_size(20);
    let mut sobol = Sobol::new(1);
    g.bench_function("mis, sobol", |b| b.iter(|| render(&scene, &mut sobol, Strategy::Mis, true)));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
