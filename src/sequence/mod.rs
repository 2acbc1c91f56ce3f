//! §1.4 — Sample sequences behind one [`Sampler`] interface: independent random numbers,
//! jittered strata, and the low-discrepancy Halton and Sobol sequences, randomised so
//! that every seed is an independent, unbiased estimate (randomised quasi-Monte Carlo).
//!
//! A sampler hands out sample `index` of stream `stream` (a pixel), dimension after
//! dimension: [`Sampler::start`] then [`Sampler::next_1d`] / [`Sampler::next_2d`]. The
//! same `(seed, stream, index)` always gives the same numbers, whatever the order in
//! which pixels or threads ask for them, so renders are reproducible.
//!
//! For teaching, the unscrambled sequences are here too: [`radical_inverse`],
//! [`van_der_corput`] and [`sobol_2d`]. Unscrambled QMC is deterministic (no error
//! estimate, and aliasing when many pixels share one sequence); the samplers scramble.

use glam::Vec2;
use rand::RngExt;
use rand_pcg::Pcg32;

/// A source of sample points, dimension by dimension. See the module docs.
pub trait Sampler {
    /// Position at sample `index` of stream `stream`, dimension 0.
    fn start(&mut self, stream: u32, index: u32);
    /// The next dimension, in [0, 1).
    fn next_1d(&mut self) -> f32;
    /// The next two dimensions, in [0, 1)².
    fn next_2d(&mut self) -> Vec2;
}

/// A 32-bit mix (the "lowbias32" finaliser of Wellons' hash prospector): every input bit
/// affects every output bit.
#[inline]
pub(crate) fn mix32(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x21f0_aaad);
    x ^= x >> 15;
    x = x.wrapping_mul(0x735a_2d97);
    x ^= x >> 15;
    x
}

/// A 64-bit mix of three values (SplitMix64's finaliser applied to a combination).
#[inline]
fn mix64(a: u64, b: u64, c: u64) -> u64 {
    let mut z = a ^ b.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ c.wrapping_mul(0xc2b2_ae3d_27d4_eb4f);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The largest f32 below 1.
const ONE_MINUS_EPS: f32 = 1.0 - f32::EPSILON / 2.0;

// ---- independent -------------------------------------------------------------------

/// Independent uniform numbers from PCG32, one generator per `(seed, stream, index)`:
/// reproducible sample by sample, whatever the scheduling. Error falls as N^−½.
#[derive(Clone, Debug)]
pub struct Independent {
    seed: u64,
    rng: Pcg32,
}

impl Independent {
    /// A sampler whose randomisation is `seed`.
    pub fn new(seed: u64) -> Independent {
        Independent { seed, rng: Pcg32::new(seed, 0) }
    }
}

impl Sampler for Independent {
    fn start(&mut self, stream: u32, index: u32) {
        // PCG's increment selects one of 2⁶³ streams; the state is hashed so that
        // neighbouring indices do not start on nearby states.
        self.rng = Pcg32::new(mix64(self.seed, stream as u64, index as u64), ((stream as u64) << 32) | index as u64);
    }
    fn next_1d(&mut self) -> f32 {
        self.rng.random()
    }
    fn next_2d(&mut self) -> Vec2 {
        Vec2::new(self.rng.random(), self.rng.random())
    }
}

// ---- stratified --------------------------------------------------------------------

/// Jittered sampling: `per_axis²` samples per stream; sample `index` of each 2-D pair of
/// dimensions falls uniformly in its own cell of a `per_axis × per_axis` grid (and in its
/// own of `per_axis²` intervals in 1-D), with the cell order shuffled per dimension so
/// that dimensions are not correlated. Error falls as N^−1 for smooth integrands and
/// N^−3/4 with an edge in 2-D.
///
/// Past `per_axis²` samples the strata are used up: indices `k·per_axis² + i` reuse the
/// strata of `i` with fresh jitter and a fresh shuffle, so each further block of
/// `per_axis²` samples is stratified on its own (the union is not).
#[derive(Clone, Debug)]
pub struct Stratified {
    per_axis: u32,
    seed: u64,
    stream: u32,
    index: u32,
    dimension: u32,
    rng: Pcg32,
}

impl Stratified {
    /// `per_axis²` strata per pair of dimensions.
    ///
    /// # Panics
    ///
    /// If `per_axis` is 0 or `per_axis²` exceeds 2³².
    pub fn new(per_axis: u32, seed: u64) -> Stratified {
        assert!(per_axis > 0 && (per_axis as u64).pow(2) <= u32::MAX as u64, "Stratified: per_axis must be in 1..=65535, got {per_axis}");
        Stratified { per_axis, seed, stream: 0, index: 0, dimension: 0, rng: Pcg32::new(seed, 1) }
    }

    /// The number of strata, `per_axis²`.
    pub fn count(&self) -> u32 {
        self.per_axis * self.per_axis
    }

    /// The stratum of this sample in the current dimension: a permutation of
    /// `0..count`, different per (stream, dimension, block of `count`), by a keyed
    /// bijection (a 4-round Feistel-like cycle-walk on the index).
    fn stratum(&self) -> u32 {
        let n = self.count();
        let block = self.index / n;
        let key = mix64(self.seed, ((self.stream as u64) << 32) | self.dimension as u64, block as u64);
        permute(self.index % n, n, key)
    }
}

/// A pseudo-random permutation of `0..n` applied to `i`, keyed by `key`: Kensler's
/// hash-based permutation ("Correlated Multi-Jittered Sampling", 2013), which
/// cycle-walks a bijection on the next power of two until it lands below `n`.
fn permute(mut i: u32, n: u32, key: u64) -> u32 {
    if n <= 1 {
        return 0;
    }
    let p = key as u32;
    let mut w = n - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | p >> 27);
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < n {
            break;
        }
    }
    (i.wrapping_add(p)) % n
}

impl Sampler for Stratified {
    fn start(&mut self, stream: u32, index: u32) {
        self.stream = stream;
        self.index = index;
        self.dimension = 0;
        self.rng = Pcg32::new(mix64(self.seed ^ 0x5354_5241, stream as u64, index as u64), ((stream as u64) << 32) | index as u64);
    }
    fn next_1d(&mut self) -> f32 {
        let s = self.stratum();
        self.dimension += 1;
        let jitter: f32 = self.rng.random();
        (((s as f64 + jitter as f64) / self.count() as f64) as f32).min(ONE_MINUS_EPS)
    }
    fn next_2d(&mut self) -> Vec2 {
        let s = self.stratum();
        self.dimension += 2;
        let (x, y) = (s % self.per_axis, s / self.per_axis);
        let j: Vec2 = Vec2::new(self.rng.random(), self.rng.random());
        let n = self.per_axis as f64;
        Vec2::new((((x as f64 + j.x as f64) / n) as f32).min(ONE_MINUS_EPS), (((y as f64 + j.y as f64) / n) as f32).min(ONE_MINUS_EPS))
    }
}

// ---- radical inverses and Halton ----------------------------------------------------

/// The first 256 primes: Halton's bases, one per dimension.
const PRIMES: [u32; 256] = primes();

const fn primes() -> [u32; 256] {
    let mut out = [0u32; 256];
    let (mut count, mut n) = (0, 2u32);
    while count < 256 {
        let mut d = 2;
        let mut prime = true;
        while d * d <= n {
            if n % d == 0 {
                prime = false;
                break;
            }
            d += 1;
        }
        if prime {
            out[count] = n;
            count += 1;
        }
        n += 1;
    }
    out
}

/// The radical inverse of `i` in `base`: its base-`b` digits mirrored about the radix
/// point, `Σ dₖ b^−(k+1)` for `i = Σ dₖ bᵏ` — the van der Corput sequence in base `b`.
/// Computed in f64 and rounded down below 1.
///
/// # Panics
///
/// If `base < 2`.
pub fn radical_inverse(base: u32, mut i: u64) -> f64 {
    assert!(base >= 2, "radical_inverse: base must be >= 2");
    let inv = 1.0 / base as f64;
    let (mut reversed, mut scale) = (0u64, 1.0f64);
    while i > 0 {
        let next = i / base as u64;
        reversed = reversed * base as u64 + (i - next * base as u64);
        scale *= inv;
        i = next;
    }
    (reversed as f64 * scale).min(1.0 - f64::EPSILON / 2.0)
}

/// The base-2 radical inverse by bit reversal: `i = 1, 2, 3, …` gives ½, ¼, ¾, ….
#[inline]
pub fn van_der_corput(i: u32) -> f32 {
    (i.reverse_bits() as f64 * (1.0 / 4_294_967_296.0)) as f32
}

/// The first two dimensions of the unscrambled Sobol sequence: van der Corput, and the
/// dimension generated by the polynomial `x + 1` (direction numbers `mₖ = 2mₖ₋₁ ⊕ mₖ₋₁`,
/// `m₁ = 1`: the rows of Pascal's triangle mod 2). Their first `2^m` points form a
/// (0, m, 2)-net: exactly one point in every elementary interval of area `2^−m`.
pub fn sobol_2d(i: u32) -> Vec2 {
    let mut v = 1u32 << 31;
    let (mut x, mut y, mut bits) = (0u32, 0u32, i);
    let mut k = 0;
    while bits != 0 {
        if bits & 1 == 1 {
            x ^= 1 << (31 - k);
            y ^= v;
        }
        v ^= v >> 1;
        bits >>= 1;
        k += 1;
    }
    let f = |a: u32| (a as f64 * (1.0 / 4_294_967_296.0)) as f32;
    Vec2::new(f(x), f(y))
}

/// The radical inverse of `i` in `base` with **Owen scrambling**: each digit is permuted
/// by a random permutation that depends on the digits before it (through a hash of
/// `seed` and the prefix), including the infinitely many leading zero digits, down to
/// f32 precision. The scrambled sequence keeps the Halton stratification and gives each
/// seed an independent randomisation; unlike a random shift (Cranley–Patterson), it does
/// not break the strata apart.
pub fn owen_radical_inverse(base: u32, mut i: u64, seed: u32) -> f32 {
    let inv = 1.0 / base as f64;
    let (mut reversed, mut scale) = (0.0f64, 1.0f64);
    let mut prefix = seed as u64;
    // Digits until base^−k is below f32's resolution of [0, 1).
    while scale > 1.0 / 16_777_216.0 {
        let next = i / base as u64;
        let digit = (i - next * base as u64) as u32;
        let h = mix64(prefix, base as u64, 0x4f57_454e) as u32;
        let d = permute(digit, base, h as u64 | ((h as u64) << 32));
        scale *= inv;
        reversed += d as f64 * scale;
        prefix = mix64(prefix, digit as u64 + 1, base as u64);
        i = next;
    }
    (reversed as f32).min(ONE_MINUS_EPS)
}

/// The Halton sequence, Owen-scrambled per stream: dimension `d` is the radical inverse
/// in the `d`-th prime. Its first `2^a 3^b` points put exactly as many points in every
/// box `[i/2^a, (i+1)/2^a) × [j/3^b, (j+1)/3^b)` (checked in the tests). Dimensions past
/// the 256th fall back to independent numbers (high primes are poorly distributed for
/// small N anyway).
#[derive(Clone, Debug)]
pub struct Halton {
    seed: u64,
    stream: u32,
    index: u32,
    dimension: u32,
    fallback: Independent,
}

impl Halton {
    /// A sampler whose randomisation is `seed`.
    pub fn new(seed: u64) -> Halton {
        Halton { seed, stream: 0, index: 0, dimension: 0, fallback: Independent::new(seed ^ 0x4841_4c54) }
    }

    fn dim(&mut self) -> f32 {
        let d = self.dimension;
        self.dimension += 1;
        if d as usize >= PRIMES.len() {
            return self.fallback.next_1d();
        }
        let seed = mix64(self.seed, self.stream as u64, d as u64) as u32;
        owen_radical_inverse(PRIMES[d as usize], self.index as u64, seed)
    }
}

impl Sampler for Halton {
    fn start(&mut self, stream: u32, index: u32) {
        self.stream = stream;
        self.index = index;
        self.dimension = 0;
        self.fallback.start(stream, index);
    }
    fn next_1d(&mut self) -> f32 {
        self.dim()
    }
    fn next_2d(&mut self) -> Vec2 {
        let x = self.dim();
        Vec2::new(x, self.dim())
    }
}

// ---- Sobol ------------------------------------------------------------------------

/// The Sobol sequence with Burley's (2020) hash-based Owen scrambling and shuffling, built
/// from `sobol_burley`'s parts (its direction numbers, its Laine–Karras-style scramble and
/// hash). The seed (mixed with the stream) selects an independent randomisation; the
/// first point is not dropped (scrambling moves it off the origin).
///
/// Limits, from `sobol_burley`: indices below 2¹⁶ (a larger index is a caller's error:
/// `debug_assert!`ed; in release it is wrapped, which repeats points) and 256 dimensions,
/// beyond which dimensions are **padded** by changing the seed: dimension `d` is
/// dimension `d mod 256` under a seed derived from `d / 256`, so each block of 256
/// dimensions is stratified within itself and randomly decorrelated from the others.
///
/// Cost: the index shuffle (a nested uniform scramble of the sample index, the same for
/// every dimension of a block) is computed once per `start`, not once per dimension; the
/// Sobol matrices of the first 64 dimensions are tabulated a byte of the index at a time
/// (128 KiB, built on first use); dimensions are computed four at a time (SIMD on
/// x86-64) and handed out from a small cache. A `start` and one 2-D draw take 26 ns,
/// two `sobol_burley::sample` calls 44 (`cargo bench --bench sequence`, one run).
#[derive(Clone, Debug)]
pub struct Sobol {
    seed: u32,
    stream_seed: u32,
    index: u32,
    /// The shuffled, bit-reversed index under the seed of 256-dimension block
    /// `shuffled_block`.
    shuffled: u32,
    shuffled_block: u32,
    dimension: u32,
    /// The 4-D set holding `dimension`, valid when `cached == set + 1`.
    cache: [f32; 4],
    cached: u32,
}

impl Sobol {
    /// The most samples per stream.
    pub const MAX_SAMPLES: u32 = 1 << 16;

    /// A sampler whose randomisation is `seed`.
    pub fn new(seed: u32) -> Sobol {
        let mut s = Sobol { seed, stream_seed: seed, index: 0, shuffled: 0, shuffled_block: 0, dimension: 0, cache: [0.0; 4], cached: 0 };
        s.start(0, 0);
        s
    }

    /// The seed of 256-dimension block `block`.
    fn block_seed(&self, block: u32) -> u32 {
        if block == 0 { self.stream_seed } else { mix32(self.stream_seed ^ mix32(block)) }
    }

    /// Owen-scrambles the index's bits (reversed, so that the scramble's carries run from
    /// high digits of the point to low ones): the first 2^m samples stay the first 2^m
    /// points of the sequence, in a random order.
    fn shuffle(index: u32, seed: u32) -> u32 {
        use sobol_burley::parts::{hash, owen_scramble_rev};
        owen_scramble_rev(index.reverse_bits(), hash(mix32(seed ^ 0x5851_f42d)))
    }

    fn dim(&mut self) -> f32 {
        use sobol_burley::parts::{Int4, hash_int4, owen_scramble_int4_rev, sobol_int4_rev};
        let d = self.dimension;
        self.dimension += 1;
        let set = d / 4;
        if self.cached != set + 1 {
            let block = d / sobol_burley::NUM_DIMENSIONS;
            let seed = self.block_seed(block);
            if block != self.shuffled_block {
                (self.shuffled, self.shuffled_block) = (Sobol::shuffle(self.index, seed), block);
            }
            let set_in_block = set % sobol_burley::NUM_DIMENSION_SETS_4D;
            let sobol = match sobol_tables().get(set_in_block as usize) {
                // The 16 index bits a byte at a time: two lookups instead of a loop over
                // the set bits (the matrices are linear over GF(2) in the index).
                Some(t) => Int4::from(t[0][(self.shuffled >> 24) as usize]) ^ Int4::from(t[1][((self.shuffled >> 16) & 0xff) as usize]),
                None => sobol_int4_rev(self.shuffled, set_in_block),
            };
            // One scramble per dimension: the seed and the dimension, hashed.
            let lane = |k: u32| seed ^ (4 * set_in_block + k).wrapping_mul(0x9e37_79b9);
            let scramble = hash_int4(Int4::from([lane(0), lane(1), lane(2), lane(3)]));
            self.cache = owen_scramble_int4_rev(sobol, scramble).reverse_bits().to_f32_norm();
            self.cached = set + 1;
        }
        self.cache[(d % 4) as usize]
    }
}

/// The first `SOBOL_TABLE_SETS` 4-D sets of Sobol matrices, tabulated by index byte: entry
/// `[set][half][b]` is `sobol_int4_rev` of the reversed index whose top bits `8·half..8·half + 8`
/// are `b` (and whose others are 0). 16 sets (64 dimensions: a camera sample and 15
/// bounces at 4 per bounce) take 128 KiB; dimensions past them use the loop.
const SOBOL_TABLE_SETS: u32 = 16;

type SobolTable = [[[u32; 4]; 256]; 2];

fn sobol_tables() -> &'static [SobolTable] {
    static TABLES: std::sync::OnceLock<Vec<SobolTable>> = std::sync::OnceLock::new();
    TABLES.get_or_init(|| {
        (0..SOBOL_TABLE_SETS)
            .map(|set| {
                let mut t = [[[0u32; 4]; 256]; 2];
                for (half, row) in t.iter_mut().enumerate() {
                    for (b, entry) in row.iter_mut().enumerate() {
                        *entry = sobol_burley::parts::sobol_int4_rev((b as u32) << (24 - 8 * half), set).into();
                    }
                }
                t
            })
            .collect()
    })
}

impl Sampler for Sobol {
    fn start(&mut self, stream: u32, index: u32) {
        debug_assert!(index < Sobol::MAX_SAMPLES, "Sobol: at most 2^16 samples per stream (index {index})");
        self.stream_seed = mix32(self.seed ^ mix32(stream.wrapping_add(0x9e37_79b9)));
        self.index = index % Sobol::MAX_SAMPLES;
        (self.shuffled, self.shuffled_block) = (Sobol::shuffle(self.index, self.stream_seed), 0);
        self.dimension = 0;
        self.cached = 0;
    }
    fn next_1d(&mut self) -> f32 {
        self.dim()
    }
    fn next_2d(&mut self) -> Vec2 {
        let x = self.dim();
        Vec2::new(x, self.dim())
    }
}

#[cfg(test)]
mod tests {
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
                        assert!(x.is_finite() && (0.0..1.0).contains(&x), "stream {stream} dimension {d}: {x}");
                        let k = (x as f64 * n as f64) as usize;
                        assert!(!seen[k], "stream {stream} dimension {d}: two of the first 2^{m} samples in interval {k}");
                        seen[k] = true;
                    }
                }
            }
            // Padding: dimension 256 is dimension 0 under another seed, not a repeat.
            assert_ne!(values[1][0], values[1][256], "stream {stream}: block 1 repeats block 0");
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
                    assert!(most <= 8, "stream {stream}, dimensions {a} and {b}: {most} of 256 points in one 16 × 16 cell");
                }
            }
        }
    }
    #[test]
    fn sobol_tables_equal_the_matrices() {
        // Every 16-bit reversed index, for each tabulated set and one past them: the two
        // lookups give what `sobol_int4_rev` gives.
        use sobol_burley::parts::{Int4, sobol_int4_rev};
        let t = sobol_tables();
        assert_eq!(t.len() as u32, SOBOL_TABLE_SETS);
        for set in 0..SOBOL_TABLE_SETS {
            for i in 0..=0xffffu32 {
                let rev = i << 16;
                let table: [u32; 4] = (Int4::from(t[set as usize][0][(rev >> 24) as usize]) ^ Int4::from(t[set as usize][1][((rev >> 16) & 0xff) as usize])).into();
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
}
