//! ns per ray–shape test (`pathmath::shape`): a quad and a sphere, 1024 rays from inside
//! a box around them in random directions, about half of which hit the quad's plane in
//! front of them; and the nearest hit among the Cornell box's eight shapes, by
//! `Shapes::nearest` (spheres and quads in loops of their own) beside a loop over a
//! `[Shape]` that matches on each shape's kind.
//!
//! `cargo bench --bench shape`.

use criterion::{Criterion, criterion_group, criterion_main};
use pathmath::glam::DVec3;
use pathmath::shape::{Quad, Shape, Shapes, Sphere};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg32;

fn bench(c: &mut Criterion) {
    let mut rng = Pcg32::seed_from_u64(7);
    let rays: Vec<(DVec3, DVec3)> = (0..1024)
        .map(|_| {
            let o = DVec3::new(rng.random(), rng.random::<f64>() + 0.5, rng.random()) - 0.5;
            let d = DVec3::new(
                rng.random::<f64>() - 0.5,
                rng.random::<f64>() - 0.5,
                rng.random::<f64>() - 0.5,
            )
            .normalize();
            (o, d)
        })
        .collect();
    let quad = Quad::new(DVec3::new(-0.5, 0.0, -0.5), DVec3::X, DVec3::Z).unwrap();
    let sphere = Sphere::new(DVec3::new(0.0, 1.0, 0.0), 0.3).unwrap();
    let mut g = c.benchmark_group("ray tests (1024 rays)");
    g.bench_function("Quad", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|&&(o, d)| quad.intersect(o, d, f64::INFINITY).is_some())
                .count()
        })
    });
    g.bench_function("Sphere", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|&&(o, d)| sphere.intersect(o, d, f64::INFINITY).is_some())
                .count()
        })
    });
    g.finish();

    let q = |c: [f64; 3], e0: [f64; 3], e1: [f64; 3]| {
        Shape::from(Quad::new(c.into(), e0.into(), e1.into()).unwrap())
    };
    let cornell = [
        q([-1.0, 0.0, -1.0], [2.0, 0.0, 0.0], [0.0, 0.0, 2.0]),
        q([-1.0, 2.0, -1.0], [2.0, 0.0, 0.0], [0.0, 0.0, 2.0]),
        q([-1.0, 0.0, -1.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]),
        q([-1.0, 0.0, -1.0], [0.0, 0.0, 2.0], [0.0, 2.0, 0.0]),
        q([1.0, 0.0, -1.0], [0.0, 0.0, 2.0], [0.0, 2.0, 0.0]),
        q([-0.25, 1.98, -0.25], [0.5, 0.0, 0.0], [0.0, 0.0, 0.5]),
        Sphere::new(DVec3::new(0.45, 0.4, 0.35), 0.4)
            .unwrap()
            .into(),
        Sphere::new(DVec3::new(-0.45, 0.4, -0.35), 0.4)
            .unwrap()
            .into(),
    ];
    let list = Shapes::new(cornell);
    // The rays from inside the box (its centre ± 0.5).
    let inside: Vec<(DVec3, DVec3)> = rays
        .iter()
        .map(|&(o, d)| (o + DVec3::new(0.0, 0.5, 0.0), d))
        .collect();
    let mut g = c.benchmark_group("nearest hit, Cornell box (1024 rays)");
    g.bench_function("Shapes::nearest", |b| {
        b.iter(|| {
            inside
                .iter()
                .filter_map(|&(o, d)| list.nearest(o, d, f64::INFINITY))
                .map(|(k, _)| k)
                .sum::<usize>()
        })
    });
    g.bench_function("loop over [Shape]", |b| {
        b.iter(|| {
            let nearest = |o, d| {
                let (mut t_best, mut best) = (f64::INFINITY, None);
                for (k, s) in cornell.iter().enumerate() {
                    if let Some(t) = s.intersect(o, d, t_best) {
                        (t_best, best) = (t, Some(k));
                    }
                }
                best
            };
            inside
                .iter()
                .filter_map(|&(o, d)| nearest(o, d))
                .sum::<usize>()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
