//! The Sobol sampler: Owen-scrambled and shuffled (Burley 2020), from `sobol_burley`'s
//! parts, with its matrices tabulated for speed.

use glam::Vec2;

use super::{Sampler, mix32, next_dimension};

/// The Sobol sequence with Burley's (2020) hash-based Owen scrambling and shuffling, built
/// from `sobol_burley`'s parts (its direction numbers, its Laine–Karras-style scramble and
/// hash). The seed (mixed with the stream) selects an independent randomisation; the
/// first point is not dropped (scrambling moves it off the origin).
///
/// Limits, from `sobol_burley`: 2¹⁶ samples and 256 dimensions in one randomisation. Both
/// are **continued**, not refused or repeated:
///
/// * past 2¹⁶ samples ([`Sobol::BLOCK`]), sample `i` of a stream is sample `i mod 2¹⁶`
///   of an independent randomisation chosen by the block `i / 2¹⁶`, so that a stream of
///   any `u32` length is a sequence of independent Owen-scrambled Sobol sets of 2¹⁶
///   points (in each, the first 2ᵐ points of dimensions 0 and 1 are a (0, m, 2)-net). The estimate
///   over `B` whole blocks is the mean of `B` independent randomised-QMC estimates: it
///   stays unbiased, and its error falls from the one block's error as `B^(−1/2)` — the
///   Monte Carlo rate from the level QMC reached at 2¹⁶, not QMC's `N^(−3/2)` any more
///   (`tests/sequence.rs` measures the −½ slope from 2¹⁶ to 2¹⁸);
/// * past 256 dimensions they are **padded** by changing the seed: dimension `d` is
///   dimension `d mod 256` under a seed derived from `d / 256`, so each block of 256
///   dimensions is stratified within itself and randomly decorrelated from the others,
///   up to the last dimension the `u32` count holds, `2³² − 2`: a draw past it panics
///   with the reason (see [`Sampler::dimension`]).
///
/// Cost: the index shuffle (a nested uniform scramble of the sample index, the same for
/// every dimension of a block) is computed once per `start`, not once per dimension; the
/// Sobol matrices of the first 64 dimensions are tabulated a byte of the index at a time
/// (128 KiB, computed at compile time); dimensions are computed four at a time (SIMD on
/// x86-64) and handed out from a small cache; what depends on the stream alone (its
/// seed, the shuffle's key, the scramble seeds of those 64 dimensions) is kept while the
/// stream stays the same, as when a renderer draws a pixel's samples in turn (−23 % for a
/// `start` and one 2-D draw, −19 % with three: minima of 3000 alternating runs of the old
/// and the new code). A `start` and one 2-D draw took 26 ns,
/// two `sobol_burley::sample` calls 44, before that cache (`cargo bench --bench
/// sequence`, one run).
///
/// ```
/// use pathmath::sequence::{Sampler, Sobol};
///
/// // 16 samples of one pixel (stream 3): one in each of the 4 × 4 strata of the square.
/// let mut sobol = Sobol::new(7);
/// let mut strata = [0u32; 16];
/// for i in 0..16 {
///     sobol.start(3, i);
///     let u = sobol.next_2d();
///     strata[(u.x * 4.0) as usize * 4 + (u.y * 4.0) as usize] += 1;
/// }
/// assert!(strata.iter().all(|&c| c == 1));
/// ```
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
    /// What depends on the stream (and the block of 2¹⁶ samples) alone, kept while it
    /// stays the same (a renderer draws a pixel's samples one after another): its stream
    /// and block, the key of its index shuffle, and the scramble seeds of the tabulated
    /// sets of block 0 (`scrambles[k]` valid when bit k of `scrambled` is set).
    stream: Option<(u32, u32)>,
    shuffle_key: u32,
    scrambles: [[u32; 4]; SOBOL_TABLE_SETS as usize],
    scrambled: u32,
}

impl Sobol {
    /// The samples of one randomisation: a stream's samples come in independent blocks
    /// of this many (see the type's docs).
    pub const BLOCK: u32 = 1 << 16;

    /// The samples of one randomisation (the old name of [`Sobol::BLOCK`]: a stream is
    /// no longer limited to it).
    #[deprecated(
        since = "0.2.0",
        note = "use Sobol::BLOCK: indices past it continue in independent blocks"
    )]
    pub const MAX_SAMPLES: u32 = Sobol::BLOCK;

    /// A sampler whose randomisation is `seed` (a `u64`, like every sampler's seed; the
    /// scrambles take 32 bits: a seed below 2³² is used as it is, higher bits are mixed
    /// into it, so that seeds differing only there still differ).
    #[must_use]
    pub fn new(seed: u64) -> Sobol {
        let seed = seed as u32 ^ mix32((seed >> 32) as u32);
        let mut s = Sobol {
            seed,
            stream_seed: seed,
            index: 0,
            shuffled: 0,
            shuffled_block: 0,
            dimension: 0,
            cache: [0.0; 4],
            cached: 0,
            stream: None,
            shuffle_key: 0,
            scrambles: [[0; 4]; SOBOL_TABLE_SETS as usize],
            scrambled: 0,
        };
        s.start(0, 0);
        s
    }

    /// The seed of 256-dimension block `block`.
    fn block_seed(&self, block: u32) -> u32 {
        if block == 0 {
            self.stream_seed
        } else {
            mix32(self.stream_seed ^ mix32(block))
        }
    }

    /// Owen-scrambles the index's bits (reversed, so that the scramble's carries run from
    /// high digits of the point to low ones): the first 2^m samples stay the first 2^m
    /// points of the sequence, in a random order.
    fn shuffle(index: u32, seed: u32) -> u32 {
        Sobol::shuffle_with(index, Sobol::shuffle_key(seed))
    }

    fn shuffle_key(seed: u32) -> u32 {
        sobol_burley::parts::hash(mix32(seed ^ 0x5851_f42d))
    }

    fn shuffle_with(index: u32, key: u32) -> u32 {
        sobol_burley::parts::owen_scramble_rev(index.reverse_bits(), key)
    }

    /// The scramble seeds of the four dimensions of `set_in_block` under `seed`.
    fn scramble(seed: u32, set_in_block: u32) -> sobol_burley::parts::Int4 {
        use sobol_burley::parts::{Int4, hash_int4};
        let lane = |k: u32| seed ^ (4 * set_in_block + k).wrapping_mul(0x9e37_79b9);
        hash_int4(Int4::from([lane(0), lane(1), lane(2), lane(3)]))
    }

    fn dim(&mut self) -> f32 {
        use sobol_burley::parts::{Int4, owen_scramble_int4_rev, sobol_int4_rev};
        let d = self.dimension;
        self.dimension = next_dimension(d, "Sobol");
        let set = d / 4;
        if self.cached != set + 1 {
            let block = d / sobol_burley::NUM_DIMENSIONS;
            let seed = self.block_seed(block);
            if block != self.shuffled_block {
                (self.shuffled, self.shuffled_block) = (Sobol::shuffle(self.index, seed), block);
            }
            let set_in_block = set % sobol_burley::NUM_DIMENSION_SETS_4D;
            let sobol = match SOBOL_TABLES.get(set_in_block as usize) {
                // The 16 index bits a byte at a time: two lookups instead of a loop over
                // the set bits (the matrices are linear over GF(2) in the index).
                Some(t) => {
                    Int4::from(t[0][(self.shuffled >> 24) as usize])
                        ^ Int4::from(t[1][((self.shuffled >> 16) & 0xff) as usize])
                }
                None => sobol_int4_rev(self.shuffled, set_in_block),
            };
            // One scramble per dimension: the seed and the dimension, hashed (block 0's
            // tabulated sets once per stream).
            let scramble = if block == 0 && set_in_block < SOBOL_TABLE_SETS {
                let bit = 1 << set_in_block;
                if self.scrambled & bit == 0 {
                    self.scrambles[set_in_block as usize] =
                        Sobol::scramble(seed, set_in_block).into();
                    self.scrambled |= bit;
                }
                Int4::from(self.scrambles[set_in_block as usize])
            } else {
                Sobol::scramble(seed, set_in_block)
            };
            self.cache = owen_scramble_int4_rev(sobol, scramble)
                .reverse_bits()
                .to_f32_norm();
            self.cached = set + 1;
        }
        self.cache[(d % 4) as usize]
    }
}

/// The first `SOBOL_TABLE_SETS` 4-D sets of Sobol matrices, tabulated by index byte: entry
/// `[set][half][b]` is `sobol_int4_rev` of the reversed index whose top bits `8·half..8·half + 8`
/// are `b` (and whose others are 0). 16 sets (64 dimensions: a camera sample and 15
/// bounces at 4 per bounce) take 128 KiB; dimensions past them use the loop.
pub(super) const SOBOL_TABLE_SETS: u32 = 16;

pub(super) type SobolTable = [[[u32; 4]; 256]; 2];

/// The tables, computed at compile time by the build script (`build.rs`, from
/// `sobol_burley::parts::sobol_int4_rev`): a `static` of 128 KiB in the binary.
pub(super) static SOBOL_TABLES: [SobolTable; SOBOL_TABLE_SETS as usize] =
    include!(concat!(env!("OUT_DIR"), "/sobol_tables.rs"));

impl Sampler for Sobol {
    fn start(&mut self, stream: u32, index: u32) {
        let block = index / Sobol::BLOCK;
        if self.stream != Some((stream, block)) {
            self.stream = Some((stream, block));
            let first = mix32(self.seed ^ mix32(stream.wrapping_add(0x9e37_79b9)));
            // Block 0 keeps the seed it always had, so that the first 2¹⁶ samples are
            // what they were; every later block is an independent randomisation.
            self.stream_seed = if block == 0 {
                first
            } else {
                mix32(first ^ mix32(block ^ 0x632b_e5ab))
            };
            self.shuffle_key = Sobol::shuffle_key(self.stream_seed);
            self.scrambled = 0;
        }
        self.index = index % Sobol::BLOCK;
        (self.shuffled, self.shuffled_block) =
            (Sobol::shuffle_with(self.index, self.shuffle_key), 0);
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
    /// A jump: each dimension is computed from the index and its own number alone. The
    /// count stops at `u32::MAX` (see [`Sampler::dimension`]).
    fn skip(&mut self, dimensions: u32) {
        self.dimension = self.dimension.saturating_add(dimensions);
    }
    fn dimension(&self) -> Option<u32> {
        Some(self.dimension)
    }
}
