//! The Halton sampler: dimension d is the radical inverse in the d-th prime, each
//! Owen-scrambled with its own seed.

use glam::Vec2;

use super::radical::{BASES, PRIMES, base_2_key, owen_base_2_keyed, owen_digits};
use super::{Independent, Sampler, mix64, next_dimension};

/// The Halton sequence, Owen-scrambled per stream: dimension `d` is the radical inverse
/// in the `d`-th prime. Its first `2^a 3^b` points put exactly as many points in every
/// box `[i/2^a, (i+1)/2^a) × [j/3^b, (j+1)/3^b)` (checked in the tests). Dimensions past
/// the 256th fall back to independent numbers (high primes are poorly distributed for
/// small N anyway); the count of dimensions stops at `u32::MAX` (see
/// [`Sampler::dimension`]).
#[derive(Clone, Debug)]
pub struct Halton {
    seed: u64,
    stream: u32,
    index: u32,
    dimension: u32,
    /// Dimensions past the last prime; started at the first of them that is drawn.
    fallback: Independent,
    fallback_started: bool,
    /// The digit trees' root states of the first `ROOTS` dimensions under `stream` (for
    /// dimension 0, the key of its base-2 scramble), kept while the stream stays the same
    /// (a renderer draws a pixel's samples one after another): `roots[d]` is valid when
    /// bit d of `rooted` is set.
    roots: [u64; ROOTS],
    rooted: u32,
}

/// How many dimensions' root states [`Halton`] keeps per stream.
const ROOTS: usize = 32;

impl Halton {
    /// A sampler whose randomisation is `seed`.
    #[must_use]
    pub fn new(seed: u64) -> Halton {
        Halton {
            seed,
            stream: 0,
            index: 0,
            dimension: 0,
            fallback: Independent::new(seed ^ 0x4841_4c54),
            fallback_started: false,
            roots: [0; ROOTS],
            rooted: 0,
        }
    }

    fn dim(&mut self) -> f32 {
        let d = self.dimension;
        self.dimension = next_dimension(d, "Halton");
        let primes = PRIMES.len() as u32;
        if d >= primes {
            if !self.fallback_started {
                self.fallback.start_at(self.stream, self.index, d - primes);
                self.fallback_started = true;
            }
            return self.fallback.next_1d();
        }
        // The digit tree's root state: the seed, the stream and the dimension, hashed
        // (for dimension 0 hashed once more into its scramble's key).
        let root = |d: u32| {
            let root = mix64(self.seed, self.stream as u64, d as u64);
            if d == 0 {
                base_2_key(root as u32) as u64
            } else {
                root
            }
        };
        let root = if (d as usize) < ROOTS {
            if self.rooted & (1 << d) == 0 {
                self.roots[d as usize] = root(d);
                self.rooted |= 1 << d;
            }
            self.roots[d as usize]
        } else {
            root(d)
        };
        if d == 0 {
            owen_base_2_keyed(self.index, root as u32)
        } else {
            owen_digits(&BASES[d as usize], self.index, root)
        }
    }
}

impl Sampler for Halton {
    fn start(&mut self, stream: u32, index: u32) {
        if stream != self.stream {
            self.rooted = 0;
        }
        self.stream = stream;
        self.index = index;
        self.dimension = 0;
        self.fallback_started = false;
    }
    fn next_1d(&mut self) -> f32 {
        self.dim()
    }
    fn next_2d(&mut self) -> Vec2 {
        let x = self.dim();
        Vec2::new(x, self.dim())
    }
    /// A jump: each prime's dimension is computed from the index alone, and the
    /// generator past the last prime jumps too.
    fn skip(&mut self, dimensions: u32) {
        let end = self.dimension.saturating_add(dimensions);
        if self.fallback_started {
            self.fallback.skip(end - self.dimension);
        }
        self.dimension = end;
    }
    fn dimension(&self) -> Option<u32> {
        Some(self.dimension)
    }
}
