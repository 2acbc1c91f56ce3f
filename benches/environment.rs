//! Environment maps at the sizes renderers load, side by side with the two usual
//! alternatives, written here as a renderer would write them:
//!
//! - **row CDFs**: pbrt-v4's `PiecewiseConstant2D` layout — one f32 CDF per row and one
//!   over the rows, two binary searches per sample, the pdf from the weights (8 bytes per
//!   pixel with them);
//! - **alias**: one Walker–Vose alias table over all pixels, as pbrt-v4's `AliasTable`
//!   stores it (threshold, alias and pmf: 12 bytes per pixel) — O(1) per sample, but no
//!   inverse and no continuity (a stratified `u` is scattered);
//! - **compact**: pathmath's [`CompactDistribution2D`], the same two searches over
//!   32-bit fixed-point CDFs searched through two small indexes per row and no copy of
//!   the weights, 4.27 bytes per pixel;
//! - **pyramid**: pathmath's [`Hierarchical2D`], a pyramid of 4 × 4 sums walked from the
//!   root (hierarchical sample warping), 4.27 bytes per pixel;
//! - **map**: [`EnvironmentMap`] itself — the compact table and the direction.
//!
//! Each table builds from the same lat-long sky (its luminance times each row's `Δz`)
//! and returns a pixel and the fractions inside it; the map returns a direction. Per
//! size (width × width/2, and 512²): the build (criterion's elements/s is pixels/s) and
//! 1024 samples from random `u` (PCG32) and from one pixel's Owen-scrambled Sobol points.
//!
//! `cargo bench --bench environment` (about 5 minutes and 4 GB at 16384 × 8192);
//! `PATHMATH_BENCH_MAX=8192` stops at that width.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::{Vec2, Vec3};
use pathmath::sampling::{CompactDistribution2D, EnvironmentMap, Hierarchical2D, Warp};
use pathmath::sequence::{Sampler, Sobol};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg32;

/// A sky: brighter towards the zenith, a dark ground, and a sun 10⁴ times the sky.
fn sky(w: usize, h: usize) -> Vec<f32> {
    let mut out = vec![0.0f32; w * h];
    for (y, row) in out.chunks_exact_mut(w).enumerate() {
        let theta = std::f32::consts::PI * (y as f32 + 0.5) / h as f32;
        let base = if theta < std::f32::consts::FRAC_PI_2 {
            0.2 + theta.cos()
        } else {
            0.05
        };
        for (x, v) in row.iter_mut().enumerate() {
            let phi = std::f32::consts::TAU * (x as f32 + 0.5) / w as f32;
            let near_sun = (theta - 1.0).powi(2) + (phi - 2.0).powi(2) < 0.0004;
            *v = if near_sun { base + 1e4 } else { base };
        }
    }
    out
}

/// `cos θ_j − cos θ_{j+1}` of row j of h.
fn dz(j: usize, h: usize) -> f64 {
    let step = std::f64::consts::PI / h as f64;
    2.0 * ((j as f64 + 0.5) * step).sin() * (0.5 * step).sin()
}

/// pbrt-v4's layout: f32 weights and f32 CDFs per row, and the marginal over rows.
struct RowCdfs {
    w: usize,
    func: Vec<f32>,
    /// `w + 1` entries per row.
    cdf: Vec<f32>,
    marginal_func: Vec<f32>,
    marginal_cdf: Vec<f32>,
    total: f32,
}

/// The CDF of `f` (n + 1 entries, last 1) appended to `out`, and `f`'s sum.
fn push_cdf(f: &[f32], out: &mut Vec<f32>) -> f32 {
    let total: f64 = f.iter().map(|&v| v as f64).sum();
    let mut acc = 0.0f64;
    out.push(0.0);
    for &v in f {
        acc += v as f64;
        out.push(if total > 0.0 {
            (acc / total) as f32
        } else {
            1.0
        });
    }
    *out.last_mut().unwrap() = 1.0;
    total as f32
}

/// The bin of `u` in a CDF, and `u`'s fraction within it.
fn find(cdf: &[f32], u: f32) -> (usize, f32) {
    let i = (cdf.partition_point(|&c| c <= u) - 1).min(cdf.len() - 2);
    let (lo, hi) = (cdf[i], cdf[i + 1]);
    (i, if hi > lo { (u - lo) / (hi - lo) } else { 0.0 })
}

impl RowCdfs {
    fn new(l: &[f32], w: usize, h: usize) -> RowCdfs {
        let mut func = Vec::with_capacity(w * h);
        for (y, row) in l.chunks_exact(w).enumerate() {
            let d = dz(y, h);
            func.extend(row.iter().map(|&v| (v as f64 * d) as f32));
        }
        let mut cdf = Vec::with_capacity((w + 1) * h);
        let marginal_func: Vec<f32> = func
            .chunks_exact(w)
            .map(|row| push_cdf(row, &mut cdf))
            .collect();
        let mut marginal_cdf = Vec::with_capacity(h + 1);
        let total = push_cdf(&marginal_func, &mut marginal_cdf);
        RowCdfs {
            w,
            func,
            cdf,
            marginal_func,
            marginal_cdf,
            total,
        }
    }

    /// The pixel, the fractions inside it, and the density on [0, 1]².
    fn sample(&self, u: Vec2) -> (usize, usize, Vec2, f32) {
        let (y, ty) = find(&self.marginal_cdf, u.y);
        let row = &self.cdf[y * (self.w + 1)..(y + 1) * (self.w + 1)];
        let (x, tx) = find(row, u.x);
        let h = self.marginal_func.len();
        let pdf = self.func[y * self.w + x] / self.total * (self.w * h) as f32;
        (x, y, Vec2::new(tx, ty), pdf)
    }

    fn bytes(&self) -> usize {
        4 * (self.func.len() + self.cdf.len() + self.marginal_func.len() + self.marginal_cdf.len())
    }
}

/// Walker–Vose over all pixels: each bucket keeps itself with probability `prob`, else
/// gives its alias. The bucket comes from the high bits of a 32-bit `u`, the coin from
/// the rest, the fractions inside the pixel from a second pair of uniforms.
struct Alias {
    prob: Vec<f32>,
    alias: Vec<u32>,
    pmf: Vec<f32>,
}

impl Alias {
    fn new(l: &[f32], w: usize, h: usize) -> Alias {
        let n = w * h;
        let weight = |k: usize| l[k] as f64 * dz(k / w, h);
        let total: f64 = (0..n).map(weight).sum();
        let mut q: Vec<f64> = (0..n).map(|k| weight(k) * n as f64 / total).collect();
        let (mut small, mut large): (Vec<u32>, Vec<u32>) =
            (0..n as u32).partition(|&k| q[k as usize] < 1.0);
        let pmf = (0..n).map(|k| (weight(k) / total) as f32).collect();
        let (mut prob, mut alias) = (vec![1.0f32; n], (0..n as u32).collect::<Vec<_>>());
        while let (Some(s), Some(&g)) = (small.pop(), large.last()) {
            prob[s as usize] = q[s as usize] as f32;
            alias[s as usize] = g;
            q[g as usize] -= 1.0 - q[s as usize];
            if q[g as usize] < 1.0 {
                large.pop();
                small.push(g);
            }
        }
        Alias { prob, alias, pmf }
    }

    /// The pixel, the fractions inside it, and the density on [0, 1]².
    fn sample(&self, w: usize, bits: u64, t: Vec2) -> (usize, usize, Vec2, f32) {
        let n = self.prob.len() as u64;
        let bucket = (((bits >> 32) * n) >> 32) as usize;
        let coin = (bits & 0xffff_ffff) as f32 / 4_294_967_296.0;
        let k = if coin < self.prob[bucket] {
            bucket
        } else {
            self.alias[bucket] as usize
        };
        (k % w, k / w, t, self.pmf[k] * n as f32)
    }

    fn bytes(&self) -> usize {
        12 * self.prob.len()
    }
}

const N: usize = 1024;

fn bench(c: &mut Criterion) {
    let max: usize = std::env::var("PATHMATH_BENCH_MAX")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(16384);
    let sizes = [
        (512usize, 512usize),
        (2048, 1024),
        (4096, 2048),
        (8192, 4096),
        (16384, 8192),
    ];
    for &(w, h) in sizes.iter().filter(|s| s.0 <= max) {
        let l = sky(w, h);
        let label = format!("{w}x{h}");
        let mut g = c.benchmark_group(format!("environment build {label}"));
        g.sample_size(10)
            .throughput(Throughput::Elements((w * h) as u64));
        g.bench_function("map", |b| {
            b.iter(|| EnvironmentMap::new(black_box(&l), w, h).unwrap())
        });
        g.bench_function("pyramid", |b| {
            b.iter(|| {
                Hierarchical2D::from_fn(w, h, |x, y| {
                    (black_box(&l)[y * w + x] as f64 * dz(y, h)) as f32
                })
                .unwrap()
            })
        });
        g.bench_function("row CDFs", |b| b.iter(|| RowCdfs::new(black_box(&l), w, h)));
        g.bench_function("alias", |b| b.iter(|| Alias::new(black_box(&l), w, h)));
        g.finish();

        let map = EnvironmentMap::new(&l, w, h).unwrap();
        let pyramid =
            Hierarchical2D::from_fn(w, h, |x, y| (l[y * w + x] as f64 * dz(y, h)) as f32).unwrap();
        let compact =
            CompactDistribution2D::from_fn(w, h, |x, y| (l[y * w + x] as f64 * dz(y, h)) as f32)
                .unwrap();
        let rows = RowCdfs::new(&l, w, h);
        let alias = Alias::new(&l, w, h);
        let px = (w * h) as f64;
        eprintln!(
            "{label}: bytes per pixel beyond the luminance: map {:.2}, pyramid {:.2}, row CDFs {:.2}, alias {:.2}",
            map.bytes() as f64 / px,
            pyramid.bytes() as f64 / px,
            rows.bytes() as f64 / px,
            alias.bytes() as f64 / px
        );
        let mut rng = Pcg32::seed_from_u64(7);
        let mut g = c.benchmark_group(format!("environment sample {label} ({N} samples)"));
        g.throughput(Throughput::Elements(N as u64));
        let u = |r: &mut Pcg32| Vec2::new(r.random(), r.random());
        g.bench_function(BenchmarkId::new("map", "random u"), |b| {
            b.iter(|| {
                (0..N).fold(Vec3::ZERO, |s, _| {
                    let (d, pdf) = map.sample_with_pdf(u(&mut rng));
                    s + d * pdf
                })
            })
        });
        g.bench_function(BenchmarkId::new("compact", "random u"), |b| {
            b.iter(|| {
                (0..N).fold(Vec2::ZERO, |s, _| {
                    let (p, pdf) = compact.sample_with_pdf(u(&mut rng));
                    s + p * pdf
                })
            })
        });
        g.bench_function(BenchmarkId::new("pyramid", "random u"), |b| {
            b.iter(|| {
                (0..N).fold(Vec2::ZERO, |s, _| {
                    let (p, pdf) = pyramid.sample_with_pdf(u(&mut rng));
                    s + p * pdf
                })
            })
        });
        g.bench_function(BenchmarkId::new("row CDFs", "random u"), |b| {
            b.iter(|| {
                (0..N).fold(0usize, |s, _| {
                    let (x, y, t, pdf) = rows.sample(u(&mut rng));
                    s + x + y + (t.x > 0.5) as usize + (pdf > 1.0) as usize
                })
            })
        });
        g.bench_function(BenchmarkId::new("alias", "random u"), |b| {
            b.iter(|| {
                (0..N).fold(0usize, |s, _| {
                    let (x, y, t, pdf) = alias.sample(w, rng.random(), u(&mut rng));
                    s + x + y + (t.x > 0.5) as usize + (pdf > 1.0) as usize
                })
            })
        });
        // One pixel's Sobol points, as a renderer draws them.
        let mut sobol = Sobol::new(11);
        let mut next = 0u32;
        let mut qmc = move || {
            sobol.start(12_345, next);
            next = (next + 1) % 65_536;
            sobol.next_2d()
        };
        g.bench_function(BenchmarkId::new("map", "one pixel's Sobol u"), |b| {
            b.iter(|| {
                (0..N).fold(Vec3::ZERO, |s, _| {
                    let (d, pdf) = map.sample_with_pdf(qmc());
                    s + d * pdf
                })
            })
        });
        g.bench_function(BenchmarkId::new("compact", "one pixel's Sobol u"), |b| {
            b.iter(|| {
                (0..N).fold(Vec2::ZERO, |s, _| {
                    let (p, pdf) = compact.sample_with_pdf(qmc());
                    s + p * pdf
                })
            })
        });
        g.bench_function(BenchmarkId::new("pyramid", "one pixel's Sobol u"), |b| {
            b.iter(|| {
                (0..N).fold(Vec2::ZERO, |s, _| {
                    let (p, pdf) = pyramid.sample_with_pdf(qmc());
                    s + p * pdf
                })
            })
        });
        g.bench_function(BenchmarkId::new("row CDFs", "one pixel's Sobol u"), |b| {
            b.iter(|| {
                (0..N).fold(0usize, |s, _| {
                    let (x, y, t, pdf) = rows.sample(qmc());
                    s + x + y + (t.x > 0.5) as usize + (pdf > 1.0) as usize
                })
            })
        });
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
