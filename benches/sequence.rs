//! ns per 2-D sample of each `Sampler`, side by side with calling `sobol_burley::sample`
//! and `Pcg32` directly: the cost of the wrapper (stream hashing, dimension bookkeeping).
//!
//! `cargo bench --bench sequence`. Each iteration asks for 1024 samples (start + one
//! 2-D draw, as a renderer's first camera dimension) and folds them into a sum.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::Vec2;
use pathmath::sequence::*;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg32;

const N: u32 = 1024;

/// Through `dyn Sampler`: one indirect call per `start` and per draw.
fn draw(s: &mut dyn Sampler) -> Vec2 {
    (0..N).fold(Vec2::ZERO, |acc, i| {
        s.start(7, i);
        acc + s.next_2d()
    })
}

/// Monomorphised, as the path tracer calls its sampler (`render_tile<S: Sampler>`).
fn draw_generic<S: Sampler>(s: &mut S) -> Vec2 {
    (0..N).fold(Vec2::ZERO, |acc, i| {
        s.start(7, i);
        acc + s.next_2d()
    })
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("2-D samples (1024)");
    let mut sobol = Sobol::new(3);
    g.bench_function("pathmath Sobol", |b| b.iter(|| draw(black_box(&mut sobol))));
    g.bench_function("pathmath Sobol (generic)", |b| {
        b.iter(|| draw_generic(black_box(&mut sobol)))
    });
    g.bench_function("sobol_burley::sample directly", |b| {
        b.iter(|| {
            (0..N).fold(Vec2::ZERO, |acc, i| {
                acc + Vec2::new(
                    sobol_burley::sample(i, 0, black_box(3)),
                    sobol_burley::sample(i, 1, 3),
                )
            })
        })
    });
    let mut ind = Independent::new(3);
    g.bench_function("pathmath Independent (new stream per sample)", |b| {
        b.iter(|| draw(black_box(&mut ind)))
    });
    g.bench_function("pathmath Independent (generic)", |b| {
        b.iter(|| draw_generic(black_box(&mut ind)))
    });
    g.bench_function("Pcg32 directly (new generator per sample)", |b| {
        b.iter(|| {
            (0..N).fold(Vec2::ZERO, |acc, i| {
                let mut r = Pcg32::new(black_box(3) ^ i as u64, 7);
                acc + Vec2::new(r.random(), r.random())
            })
        })
    });
    let mut one = Pcg32::seed_from_u64(3);
    g.bench_function("Pcg32 directly (one generator)", |b| {
        b.iter(|| {
            (0..N).fold(Vec2::ZERO, |acc, _| {
                acc + Vec2::new(one.random(), one.random())
            })
        })
    });
    let mut strat = Stratified::new(32, 3);
    g.bench_function("pathmath Stratified 32²", |b| {
        b.iter(|| draw(black_box(&mut strat)))
    });
    let mut halton = Halton::new(3);
    g.bench_function("pathmath Halton (Owen)", |b| {
        b.iter(|| draw(black_box(&mut halton)))
    });
    g.bench_function("pathmath Halton (Owen, generic)", |b| {
        b.iter(|| draw_generic(black_box(&mut halton)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
