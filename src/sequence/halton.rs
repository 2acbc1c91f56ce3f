//! The Halton sampler: dimension d is the radical inverse in the d-th prime, each
//! Owen-scrambled with its own seed.

use glam::Vec2;

use super::radical::{PRIMES, owen_radical_inverse};
use super::{Independent, Sampler, mix64};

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
    #[must_use]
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
    /// A jump over the dimensions that have a prime; past the last prime the numbers come
    /// from a generator in order, which draws the skipped ones.
    fn skip(&mut self, dimensions: u32) {
        let end = self.dimension.saturating_add(dimensions);
        let primes = PRIMES.len() as u32;
        for _ in self.dimension.max(primes)..end {
            let _ = self.fallback.next_1d();
        }
        self.dimension = end;
    }
    fn dimension(&self) -> Option<u32> {
        Some(self.dimension)
    }
}
