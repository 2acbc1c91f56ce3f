//! ns per sample of every warp, each drawing its uniforms from the same PCG32 generator,
//! side by side with what a user would pick instead: `rand_distr`'s `UnitSphere` and
//! `UnitDisc` (rejection methods, which need a variable number of uniforms and so cannot
//! be driven by a low-discrepancy sequence), and its `Exp1` and `StandardNormal`
//! (ziggurats).
//!
//! `cargo bench --bench sampling`. Each iteration draws 1024 samples and folds them into
//! a sum, so that nothing is optimised away.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{Vec2, Vec3};
use pathmath::sampling::*;
use rand::{Rng, RngExt, SeedableRng};
use rand_distr::{Distribution, UnitDisc, UnitSphere};
use rand_pcg::Pcg32;

const N: usize = 1024;

fn u2(rng: &mut Pcg32) -> Vec2 {
    Vec2::new(rng.random(), rng.random())
}

fn sum3(rng: &mut Pcg32, f: impl Fn(&mut Pcg32) -> Vec3) -> Vec3 {
    (0..N).fold(Vec3::ZERO, |s, _| s + f(rng))
}

fn sum1(rng: &mut Pcg32, f: impl Fn(&mut Pcg32) -> f32) -> f32 {
    (0..N).fold(0.0f32, |s, _| s + f(rng))
}

fn sum2(rng: &mut Pcg32, f: impl Fn(&mut Pcg32) -> Vec2) -> Vec2 {
    (0..N).fold(Vec2::ZERO, |s, _| s + f(rng))
}

fn bench(c: &mut Criterion) {
    let mut rng = Pcg32::seed_from_u64(3);

    let mut g = c.benchmark_group("baseline (1024 samples)");
    g.bench_function("two uniforms from Pcg32", |b| b.iter(|| sum2(&mut rng, u2)));
    g.finish();

    let mut g = c.benchmark_group("sphere (1024 samples)");
    g.bench_function("pathmath::uniform_sphere", |b| {
        b.iter(|| sum3(&mut rng, |r| uniform_sphere(u2(r))))
    });
    g.bench_function("rand_distr::UnitSphere", |b| {
        b.iter(|| sum3(&mut rng, |r| Vec3::from_array(UnitSphere.sample(r))))
    });
    g.finish();

    let mut g = c.benchmark_group("disk (1024 samples)");
    g.bench_function("pathmath::uniform_disk_concentric", |b| {
        b.iter(|| sum2(&mut rng, |r| uniform_disk_concentric(u2(r))))
    });
    g.bench_function("pathmath::uniform_disk_polar", |b| {
        b.iter(|| sum2(&mut rng, |r| uniform_disk_polar(u2(r))))
    });
    g.bench_function("rand_distr::UnitDisc", |b| {
        b.iter(|| sum2(&mut rng, |r| Vec2::from_array(UnitDisc.sample(r))))
    });
    g.finish();

    let wo = Vec3::new(0.6, 0.0, 0.8);
    let ggx = TrowbridgeReitz::new(0.3);
    let tri = SphericalTriangle::new(
        Vec3::new(0.9, -0.2, 0.4),
        Vec3::new(-0.1, 0.8, 0.5),
        Vec3::new(-0.4, -0.5, 0.8),
    )
    .unwrap();
    let cone = UniformCone::from_angle(0.3);
    let lobe = PowerCosine::new(50.0);
    let mut g = c.benchmark_group("directions (1024 samples)");
    g.bench_function("uniform_hemisphere", |b| {
        b.iter(|| sum3(&mut rng, |r| uniform_hemisphere(u2(r))))
    });
    g.bench_function("cosine_hemisphere", |b| {
        b.iter(|| sum3(&mut rng, |r| cosine_hemisphere(u2(r))))
    });
    // What the goal compares cosine_hemisphere with: rand_distr's rejection disk
    // lifted onto the hemisphere (Malley's method, as cosine_hemisphere does).
    g.bench_function("rand_distr::UnitDisc lifted (Malley)", |b| {
        b.iter(|| {
            sum3(&mut rng, |r| {
                let [x, y]: [f32; 2] = UnitDisc.sample(r);
                Vec3::new(x, y, (1.0 - x * x - y * y).max(0.0).sqrt())
            })
        })
    });
    g.bench_function("UniformCone", |b| {
        b.iter(|| sum3(&mut rng, |r| cone.sample(u2(r))))
    });
    g.bench_function("PowerCosine", |b| {
        b.iter(|| sum3(&mut rng, |r| lobe.sample(u2(r))))
    });
    g.bench_function("GGX sample_visible_normal", |b| {
        b.iter(|| sum3(&mut rng, |r| ggx.sample_visible_normal(wo, u2(r))))
    });
    g.bench_function("SphericalTriangle (f64)", |b| {
        b.iter(|| sum3(&mut rng, |r| tri.sample(u2(r))))
    });
    // A light sample by solid angle, as a path tracer draws it: the rectangle seen from a
    // new point each time (set-up included), then one direction.
    let (corner, e0, e1) = (
        Vec3::new(-0.25, 1.98, -0.25),
        Vec3::new(0.5, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.5),
    );
    g.bench_function("SphericalRectangle::new + sample (f64)", |b| {
        b.iter(|| {
            sum3(&mut rng, |r| {
                let p = Vec3::new(
                    r.random::<f32>() - 0.5,
                    r.random::<f32>(),
                    r.random::<f32>() - 0.5,
                );
                SphericalRectangle::new(p, corner, e0, e1).map_or(Vec3::ZERO, |s| s.sample(u2(r)))
            })
        })
    });
    g.bench_function("SphericalRectangle::new (f64)", |b| {
        b.iter(|| {
            (0..N)
                .map(|_| {
                    let p = Vec3::new(
                        rng.random::<f32>() - 0.5,
                        rng.random::<f32>(),
                        rng.random::<f32>() - 0.5,
                    );
                    SphericalRectangle::new(p, corner, e0, e1).map_or(0.0, |s| s.solid_angle())
                })
                .sum::<f32>()
        })
    });
    g.finish();

    let mut w = Pcg32::seed_from_u64(5);
    let weights: Vec<f32> = (0..4096).map(|_| w.random::<f32>().powi(4)).collect();
    let d1 = Distribution1D::new(&weights).unwrap();
    let alias = AliasTable::new(&weights).unwrap();
    let d2 = Distribution2D::new(&weights, 64, 64).unwrap();
    let mut g = c.benchmark_group("tables of 4096 (1024 samples)");
    g.bench_function("Distribution1D::sample_discrete", |b| {
        b.iter(|| {
            (0..N)
                .map(|_| d1.sample_discrete(rng.random()).index)
                .sum::<usize>()
        })
    });
    g.bench_function("AliasTable::sample", |b| {
        b.iter(|| {
            (0..N)
                .map(|_| alias.sample(rng.random()).index)
                .sum::<usize>()
        })
    });
    g.bench_function("Distribution2D::sample (64×64)", |b| {
        b.iter(|| sum2(&mut rng, |r| d2.sample(u2(r))))
    });
    g.finish();

    // 1-D shapes by their inverse CDF (one uniform each, so a stratified or Sobol u
    // stays stratified) against rand_distr's ziggurat samplers, which draw as many
    // uniforms as their rejection needs.
    let (exp, normal) = (
        Exponential::new(1.0).unwrap(),
        Normal::new(0.0, 1.0).unwrap(),
    );
    let mut g = c.benchmark_group("1-D shapes (1024 samples)");
    g.bench_function("pathmath::Exponential", |b| {
        b.iter(|| sum1(&mut rng, |r| exp.sample_1d(r.random())))
    });
    g.bench_function("rand_distr::Exp1", |b| {
        b.iter(|| sum1(&mut rng, |r| rand_distr::Exp1.sample(r)))
    });
    // −ln(u) by the standard library's f32 logarithm (libm), for the crate's own.
    g.bench_function("-ln(u), std", |b| {
        b.iter(|| {
            sum1(&mut rng, |r| {
                -r.random::<f32>().max(1.0 / 33_554_432.0).ln()
            })
        })
    });
    g.bench_function("pathmath::Normal (inverse CDF)", |b| {
        b.iter(|| sum1(&mut rng, |r| normal.sample_1d(r.random())))
    });
    // 512 pairs: 1024 deviates.
    g.bench_function("pathmath::TwoNormal (Box–Muller, 512 pairs)", |b| {
        b.iter(|| (0..N / 2).fold(Vec2::ZERO, |s, _| s + TwoNormal.sample(u2(&mut rng))))
    });
    g.bench_function("rand_distr::StandardNormal", |b| {
        b.iter(|| sum1(&mut rng, |r| rand_distr::StandardNormal.sample(r)))
    });
    g.finish();
    black_box(rng.next_u32());
}

criterion_group!(benches, bench);
criterion_main!(benches);
