//! Unit tests of the samplers' internals (the statistical tests are in `tests/sequence.rs`).

use alloc::{boxed::Box, vec::Vec};

use super::radical::PRIMES;
use super::sobol::SOBOL_TABLES;
use super::*;

#[test]
fn every_sobol_dimension_is_stratified_in_1d() {
    // Each Sobol dimension is a (0, 1)-sequence in base 2, and a nested scramble keeps
    // that: the first 2^m samples fall one in each interval [k/2^m, (k+1)/2^m), for
    // every m, every dimension (here 0..600, past two 256-dimension blocks) and every
    // stream. A scramble that let low digits change high ones, or a shuffle that mixed
    // samples across blocks of 2^m, would break it. (It cannot tell the 4-D sets
    // apart — every Sobol dimension is stratified — which is what
    // `sobol_dimension_pairs_are_nets` checks.)
    let mut s = Sobol::new(9);
    for stream in [0u32, 5, 123_456] {
        let values: Vec<Vec<f32>> = (0..1024u32)
            .map(|i| {
                s.start(stream, i);
                (0..600).map(|_| s.next_1d()).collect()
            })
            .collect();
        for d in 0..600 {
            for m in 0..=10u32 {
                let n = 1usize << m;
                let mut seen = vec![false; n];
                for v in &values[..n] {
                    let x = v[d];
                    assert!(
                        x.is_finite() && (0.0..1.0).contains(&x),
                        "stream {stream} dimension {d}: {x}"
                    );
                    let k = (x as f64 * n as f64) as usize;
                    assert!(
                        !seen[k],
                        "stream {stream} dimension {d}: two of the first 2^{m} samples in interval {k}"
                    );
                    seen[k] = true;
                }
            }
        }
        // Padding: dimension 256 is dimension 0 under another seed, not a repeat.
        assert_ne!(
            values[1][0], values[1][256],
            "stream {stream}: block 1 repeats block 0"
        );
    }
}

#[test]
fn sobol_dimension_pairs_are_nets() {
    // Every pair of the first 64 dimensions is a (t, m, 2)-net of Sobol's matrices
    // (Owen scrambling keeps t): the first 2^8 samples put exactly 2^t points in each
    // elementary box of volume 2^(t−8), so at most 2^t in a 16 × 16 cell, and t ≤ 3
    // for these pairs (measured once: max 8, three pairs). Two dimensions drawn from
    // the same matrix — a wrong 4-D set, a table indexed by the wrong set — have
    // t = 8 and put 16 points in a cell; this is what the 1-D test cannot see.
    let mut s = Sobol::new(9);
    for stream in [3u32, 77] {
        let pts: Vec<Vec<f32>> = (0..256u32)
            .map(|i| {
                s.start(stream, i);
                (0..64).map(|_| s.next_1d()).collect()
            })
            .collect();
        for a in 0..64 {
            for b in a + 1..64 {
                let mut cells = [[0u32; 16]; 16];
                for p in &pts {
                    cells[(p[a] * 16.0) as usize][(p[b] * 16.0) as usize] += 1;
                }
                let most = cells.iter().flatten().copied().max().unwrap();
                assert!(
                    most <= 8,
                    "stream {stream}, dimensions {a} and {b}: {most} of 256 points in one 16 × 16 cell"
                );
            }
        }
    }
}
#[test]
fn sobol_tables_equal_the_matrices() {
    // Every 16-bit reversed index, for each tabulated set and one past them: the two
    // lookups give what `sobol_int4_rev` gives.
    use sobol_burley::parts::{Int4, sobol_int4_rev};
    let t = &SOBOL_TABLES;
    for set in 0..SOBOL_TABLE_SETS {
        for i in 0..=0xffffu32 {
            let rev = i << 16;
            let table: [u32; 4] = (Int4::from(t[set as usize][0][(rev >> 24) as usize])
                ^ Int4::from(t[set as usize][1][((rev >> 16) & 0xff) as usize]))
            .into();
            let direct: [u32; 4] = sobol_int4_rev(rev, set).into();
            assert_eq!(table, direct, "set {set}, reversed index {rev:#x}");
        }
    }
}

#[test]
fn sobol_dimensions_read_in_any_grouping_agree() {
    // 1-D and 2-D reads through the 4-D cache, and a restart, give the same values.
    let mut s = Sobol::new(3);
    s.start(7, 41);
    let ones: Vec<f32> = (0..520).map(|_| s.next_1d()).collect();
    s.start(7, 41);
    let twos: Vec<f32> = (0..260).flat_map(|_| s.next_2d().to_array()).collect();
    assert_eq!(ones, twos);
}

#[test]
fn primes_and_radical_inverses() {
    assert_eq!(&PRIMES[..6], &[2, 3, 5, 7, 11, 13]);
    assert_eq!(PRIMES[255], 1619);
    assert_eq!(radical_inverse(2, 1), 0.5);
    assert!((radical_inverse(3, 5) - 7.0 / 9.0).abs() < 1e-15); // 5 = 12₃ → 0.21₃
    assert_eq!(van_der_corput(3), 0.75);
    assert_eq!(sobol_2d(0), Vec2::ZERO);
    assert_eq!(sobol_2d(1), Vec2::new(0.5, 0.5));
    assert_eq!(sobol_2d(2), Vec2::new(0.25, 0.75));
    assert_eq!(sobol_2d(3), Vec2::new(0.75, 0.25));
    for n in [1u32, 2, 7, 100, 4096] {
        let mut seen = vec![false; n as usize];
        for i in 0..n {
            let p = permute(i, n, 12345) as usize;
            assert!(!seen[p], "permute is not a bijection on 0..{n}");
            seen[p] = true;
        }
    }
}

/// Every sampler of the crate can move to another thread and be shared (the trait's docs
/// promise it; a field that is not `Send` would break renderers at compile time, here).
#[test]
fn every_sampler_is_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<Independent>();
    check::<Stratified>();
    check::<Halton>();
    check::<Sobol>();
    check::<RngSampler<rand_pcg::Pcg64>>();
}

/// `start_at(stream, index, k)` (and `skip`) lands exactly where `start` and `k` calls of
/// `next_1d` land, bit for bit, for every sampler of the crate — across Sobol's
/// 256-dimension blocks and past Halton's last prime (dimension 256), where its numbers
/// come from a generator in order — and `dimension` counts what was consumed.
#[test]
fn start_at_and_skip_agree_with_drawing() {
    type Two = (&'static str, Box<dyn Sampler>, Box<dyn Sampler>);
    let mut samplers: Vec<Two> = vec![
        (
            "independent",
            Box::new(Independent::new(4)),
            Box::new(Independent::new(4)),
        ),
        (
            "stratified",
            Box::new(Stratified::new(4, 4)),
            Box::new(Stratified::new(4, 4)),
        ),
        ("halton", Box::new(Halton::new(4)), Box::new(Halton::new(4))),
        ("sobol", Box::new(Sobol::new(4)), Box::new(Sobol::new(4))),
    ];
    assert_eq!(PRIMES.len(), 256);
    for (name, drawn, jumped) in samplers.iter_mut() {
        for (stream, index) in [(0u32, 0u32), (3, 17), (77, 1000)] {
            for k in [0u32, 1, 2, 3, 7, 64, 255, 256, 300, 513] {
                drawn.start(stream, index);
                for _ in 0..k {
                    let _ = drawn.next_1d();
                }
                jumped.start_at(stream, index, k);
                assert_eq!(jumped.dimension(), Some(k), "{name}");
                let (a, b) = (
                    (drawn.next_1d(), drawn.next_2d()),
                    (jumped.next_1d(), jumped.next_2d()),
                );
                assert_eq!(
                    a, b,
                    "{name}: stream {stream}, index {index}, dimension {k}"
                );
                assert_eq!(
                    (drawn.dimension(), jumped.dimension()),
                    (Some(k + 3), Some(k + 3)),
                    "{name}"
                );
                // A skip in the middle of a sample, too.
                jumped.skip(5);
                for _ in 0..5 {
                    let _ = drawn.next_1d();
                }
                assert_eq!(
                    drawn.next_1d(),
                    jumped.next_1d(),
                    "{name}: skip after dimension {}",
                    k + 3
                );
            }
        }
    }
}

/// Every Halton dimension is stratified in 1-D and is the Owen-scrambled radical inverse
/// of its prime (the digit-by-digit definition) under its own root state: for each of
/// the 256 dimensions (base b), the first b^m ≤ 4096 samples (m ≥ 1) of two streams, sorted, put the k-th in the k-th interval of length
/// b^−m — a digit map that is not a bijection, or a permutation that depended on later
/// digits, puts two in one — and equal the definition's values bit for bit. The
/// edges k/b^m are not f32 numbers, and the value rounded to the nearest f32 may cross
/// one by half an ulp (≤ 2⁻²⁵ in [0, 1); in base 7 it happens among the first 7⁴), so an
/// interval is widened by 2⁻²⁴ each side: a misplaced point is off by a whole interval,
/// ≥ 1/4096.
#[test]
fn every_halton_dimension_is_stratified_and_is_the_scrambled_radical_inverse() {
    let mut h = Halton::new(11);
    let slack = 1.0 / 16_777_216.0;
    for stream in [0u32, 9] {
        let values: Vec<Vec<f32>> = (0..4096u32)
            .map(|i| {
                h.start(stream, i);
                (0..256).map(|_| h.next_1d()).collect()
            })
            .collect();
        for (d, &b) in PRIMES.iter().enumerate() {
            let n = (1..)
                .map(|m| b.pow(m))
                .take_while(|&n| n <= 4096)
                .last()
                .unwrap_or(b) as usize;
            let mut column: Vec<f64> = values[..n].iter().map(|v| v[d] as f64).collect();
            for (i, &x) in column.iter().enumerate() {
                assert!(
                    x.is_finite() && (0.0..1.0).contains(&x),
                    "dimension {d}: {x}"
                );
                let root = mix64(11, stream as u64, d as u64);
                let definition = if b == 2 {
                    super::radical::owen_base_2(i as u32, root as u32)
                } else {
                    super::radical::owen_digits_general(b, i as u64, root)
                };
                assert_eq!(x as f32, definition, "dimension {d}, sample {i}");
            }
            column.sort_by(f64::total_cmp);
            for (k, &x) in column.iter().enumerate() {
                let (lo, hi) = (
                    k as f64 / n as f64 - slack,
                    (k + 1) as f64 / n as f64 + slack,
                );
                assert!(
                    (lo..hi).contains(&x),
                    "stream {stream}, dimension {d} (base {b}): the {k}-th smallest of the first {n} samples is {x}, outside interval {k}"
                );
            }
        }
    }
}
