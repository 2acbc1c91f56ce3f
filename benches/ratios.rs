//! Issue 15's ratios by the **minimum** of many alternating runs: each round times one
//! batch of 1024 samples of every function in turn, and each function keeps its fastest
//! batch. On a shared 2-core machine criterion's estimates of the same code move by
//! ±30 % between runs (a neighbour's load lands on one bench and not the next); the
//! minimum over thousands of interleaved batches is what the code costs when nothing
//! interferes, and repeats to a few per cent. Criterion's figures (`--bench sampling`,
//! `--bench sequence`) measure the same closures. Three warps are timed on stored points
//! too: the warp alone, apart from the generator that feeds it in the other batches.
//!
//! `cargo bench --bench ratios` (a few seconds): three repeats of 3000 rounds, each
//! printing every ratio against its goal.

use std::hint::black_box;
use std::time::Instant;

use glam::{Vec2, Vec3};
use pathmath::sampling::*;
use pathmath::sequence::*;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, UnitDisc, UnitSphere};
use rand_pcg::Pcg32;

const N: u32 = 1024;

fn u2(rng: &mut Pcg32) -> Vec2 {
    Vec2::new(rng.random(), rng.random())
}

/// 1024 samples of `f`, summed (every component, so that none is optimised away).
#[inline(never)]
fn batch<T: std::ops::Add<Output = T> + Default>(
    rng: &mut Pcg32,
    f: impl Fn(&mut Pcg32) -> T,
) -> T {
    black_box((0..N).fold(T::default(), |s, _| s + f(rng)))
}

/// A start and one 2-D draw per sample, monomorphised (as the path tracer calls its sampler).
#[inline(never)]
fn draws<S: Sampler>(s: &mut S) -> Vec2 {
    black_box((0..N).fold(Vec2::ZERO, |acc, i| {
        s.start(7, i);
        acc + s.next_2d()
    }))
}

/// What `Independent` is measured against: a new `Pcg32` per sample and two draws.
#[inline(never)]
fn fresh_generators() -> Vec2 {
    black_box((0..N).fold(Vec2::ZERO, |acc, i| {
        let mut r = Pcg32::new(black_box(3) ^ i as u64, 7);
        acc + Vec2::new(r.random(), r.random())
    }))
}

/// 1024 samples of `f` on stored points: the warp alone, without the generator that
/// feeds the batches above (whose code the compiler can interleave with the warp's).
#[inline(never)]
fn stored<T: std::ops::Add<Output = T> + Default>(us: &[Vec2], f: impl Fn(Vec2) -> T) -> T {
    black_box(us.iter().fold(T::default(), |s, &u| s + f(u)))
}

fn main() {
    let mut rng = Pcg32::seed_from_u64(3);
    let us: Vec<Vec2> = (0..N).map(|_| u2(&mut rng)).collect();
    let (mut sobol, mut halton, mut independent) =
        (Sobol::new(3), Halton::new(3), Independent::new(3));
    let lifted = |r: &mut Pcg32| {
        let [x, y]: [f32; 2] = UnitDisc.sample(r);
        Vec3::new(x, y, (1.0 - x * x - y * y).max(0.0).sqrt())
    };
    let names = [
        "uniform_sphere",
        "rand_distr UnitSphere",
        "uniform_disk_polar",
        "uniform_disk_concentric",
        "rand_distr UnitDisc",
        "cosine_hemisphere",
        "UnitDisc lifted (Malley)",
        "Independent (generic)",
        "Pcg32::new + two draws",
        "Halton (generic)",
        "Sobol (generic)",
        "polar, stored points",
        "concentric, stored points",
        "cosine, stored points",
    ];
    // (numerator, denominator, goal): the table of issue 15.
    let ratios = [
        (0, 1, 1.0),
        (2, 4, 1.0),
        (3, 4, 1.0),
        (5, 6, 1.0),
        (7, 8, 1.1),
        (9, 10, 2.0),
    ];
    for repeat in 1..=3 {
        let mut best = [f64::INFINITY; 14];
        for _round in 0..3000 {
            for (k, b) in best.iter_mut().enumerate() {
                let t = Instant::now();
                match k {
                    0 => drop(batch(&mut rng, |r| uniform_sphere(u2(r)))),
                    1 => drop(batch(&mut rng, |r| Vec3::from_array(UnitSphere.sample(r)))),
                    2 => drop(batch(&mut rng, |r| uniform_disk_polar(u2(r)))),
                    3 => drop(batch(&mut rng, |r| uniform_disk_concentric(u2(r)))),
                    4 => drop(batch(&mut rng, |r| Vec2::from_array(UnitDisc.sample(r)))),
                    5 => drop(batch(&mut rng, |r| cosine_hemisphere(u2(r)))),
                    6 => drop(batch(&mut rng, lifted)),
                    7 => drop(draws(&mut independent)),
                    8 => drop(fresh_generators()),
                    9 => drop(draws(&mut halton)),
                    10 => drop(draws(&mut sobol)),
                    11 => drop(stored(&us, uniform_disk_polar)),
                    12 => drop(stored(&us, uniform_disk_concentric)),
                    _ => drop(stored(&us, cosine_hemisphere)),
                }
                *b = b.min(t.elapsed().as_secs_f64() * 1e6);
            }
        }
        println!("repeat {repeat}: µs per 1024 (minimum of 3000 alternating batches)");
        for (name, b) in names.iter().zip(best) {
            println!("  {name:26} {b:8.2}");
        }
        for (a, b, goal) in ratios {
            let r = best[a] / best[b];
            let met = if r <= goal { "met" } else { "NOT met" };
            println!(
                "  {:>26} / {:<26} {r:5.2}×  (goal ≤ {goal}×: {met})",
                names[a], names[b]
            );
        }
    }
}
