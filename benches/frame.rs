//! ns per call of the §1.1–1.2 building blocks, side by side with glam's own.
//!
//! `cargo bench --bench frame`. Inputs are a fixed table of random unit vectors, so
//! every function sees the same data and branch pattern.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::Vec3;
use pathmath::frame::{Frame, onb_duff, onb_frisvad};
use pathmath::vector::{fresnel_dielectric, reflect, refract};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

fn unit_vectors(count: usize) -> Vec<Vec3> {
    let mut rng = Pcg64::seed_from_u64(7);
    (0..count)
        .map(|_| {
            // Uniform on the sphere: z uniform in [-1, 1], φ uniform (Archimedes).
            let z: f32 = rng.random_range(-1.0..=1.0);
            let phi: f32 = rng.random_range(0.0..std::f32::consts::TAU);
            let r = (1.0 - z * z).max(0.0).sqrt();
            Vec3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let ns = unit_vectors(1024);
    let mut g = c.benchmark_group("onb (1024 normals)");
    g.bench_function("pathmath::onb_duff", |b| {
        b.iter(|| {
            ns.iter()
                .map(|&n| onb_duff(black_box(n)))
                .fold(Vec3::ZERO, |s, (t, b)| s + t + b)
        })
    });
    g.bench_function("pathmath::onb_frisvad", |b| {
        b.iter(|| {
            ns.iter()
                .map(|&n| onb_frisvad(black_box(n)))
                .fold(Vec3::ZERO, |s, (t, b)| s + t + b)
        })
    });
    g.bench_function("glam::Vec3::any_orthonormal_pair", |b| {
        b.iter(|| {
            ns.iter()
                .map(|&n| black_box(n).any_orthonormal_pair())
                .fold(Vec3::ZERO, |s, (t, b)| s + t + b)
        })
    });
    g.bench_function("Frame::from_normal + to_world", |b| {
        b.iter(|| {
            ns.iter()
                .map(|&n| Frame::from_normal(black_box(n)).to_world(Vec3::Z))
                .fold(Vec3::ZERO, |s, w| s + w)
        })
    });
    g.finish();

    // Incident directions toward a surface with normal +z.
    let vs: Vec<Vec3> = ns.iter().map(|n| Vec3::new(n.x, n.y, -n.z.abs())).collect();
    let mut g = c.benchmark_group("scatter (1024 directions)");
    g.bench_function("pathmath::reflect", |b| {
        b.iter(|| {
            vs.iter()
                .map(|&v| reflect(black_box(v), Vec3::Z))
                .fold(Vec3::ZERO, |s, w| s + w)
        })
    });
    for eta in [1.0 / 1.5, 1.5] {
        g.bench_function(format!("pathmath::refract eta={eta:.3}"), |b| {
            b.iter(|| {
                vs.iter()
                    .map(|&v| refract(black_box(v), Vec3::Z, eta).unwrap_or(Vec3::ZERO))
                    .fold(Vec3::ZERO, |s, w| s + w)
            })
        });
        g.bench_function(format!("glam::Vec3::refract eta={eta:.3}"), |b| {
            b.iter(|| {
                vs.iter()
                    .map(|&v| black_box(v).refract(Vec3::Z, eta))
                    .fold(Vec3::ZERO, |s, w| s + w)
            })
        });
    }
    g.bench_function("pathmath::fresnel_dielectric", |b| {
        b.iter(|| {
            vs.iter()
                .map(|&v| fresnel_dielectric(black_box(-v.z), 1.0 / 1.5))
                .sum::<f32>()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
