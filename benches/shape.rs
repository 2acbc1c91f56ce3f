//! ns per ray–shape test (`pathmath::shape`): a quad and a sphere, 1024 rays from inside
//! a box around them in random directions, about half of which hit the quad's plane in
//! front of them.
//!
//! `cargo bench --bench shape`.

use criterion::{Criterion, criterion_group, criterion_main};
use pathmath::glam::DVec3;
use pathmath::shape::{Quad, Sphere};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg32;

fn bench(c: &mut Criterion) {
    let mut rng = Pcg32::seed_from_u64(7);
    let rays: Vec<(DVec3, DVec3)> = (0..1024)
        .map(|_| {
            let o = DVec3::new(rng.random(), rng.random::<f64>() + 0.5, rng.random()) - 0.5;
            let d = DVec3::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5).normalize();
            (o, d)
        })
        .collect();
    let quad = Quad::new(DVec3::new(-0.5, 0.0, -0.5), DVec3::X, DVec3::Z).unwrap();
    let sphere = Sphere::new(DVec3::new(0.0, 1.0, 0.0), 0.3).unwrap();
    let mut g = c.benchmark_group("ray tests (1024 rays)");
    g.bench_function("Quad", |b| b.iter(|| rays.iter().filter(|&&(o, d)| quad.intersect(o, d, f64::INFINITY).is_some()).count()));
    g.bench_function("Sphere", |b| b.iter(|| rays.iter().filter(|&&(o, d)| sphere.intersect(o, d, f64::INFINITY).is_some()).count()));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
