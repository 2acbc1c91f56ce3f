//! The independent sampler: PCG32 seeded per `(seed, stream, index)`.

use glam::Vec2;
use rand::RngExt;
use rand_pcg::Pcg32;

use super::{Sampler, mix64};

/// Independent uniform numbers from PCG32, one generator per `(seed, stream, index)`:
/// reproducible sample by sample, whatever the scheduling. Error falls as N^−½.
#[derive(Clone, Debug)]
pub struct Independent {
    seed: u64,
    rng: Pcg32,
    dimension: u32,
}

impl Independent {
    /// A sampler whose randomisation is `seed`.
    #[must_use]
    pub fn new(seed: u64) -> Independent {
        Independent { seed, rng: Pcg32::new(seed, 0), dimension: 0 }
    }
}

impl Sampler for Independent {
    fn start(&mut self, stream: u32, index: u32) {
        // PCG's increment selects one of 2⁶³ streams; the state is hashed so that
        // neighbouring indices do not start on nearby states.
        self.rng = Pcg32::new(mix64(self.seed, stream as u64, index as u64), ((stream as u64) << 32) | index as u64);
        self.dimension = 0;
    }
    fn next_1d(&mut self) -> f32 {
        self.dimension += 1;
        self.rng.random()
    }
    fn next_2d(&mut self) -> Vec2 {
        self.dimension += 2;
        Vec2::new(self.rng.random(), self.rng.random())
    }
    /// PCG32 jumps ahead in O(log n) (`advance`); each dimension is one 32-bit draw.
    fn skip(&mut self, dimensions: u32) {
        self.rng.advance(dimensions as u64);
        self.dimension += dimensions;
    }
    fn dimension(&self) -> Option<u32> {
        Some(self.dimension)
    }
}

/// A [`Sampler`] made from any `rand::Rng`: independent uniform numbers in `[0, 1)` from
/// the generator, so that `rand` users drive the crate's samplers' callers without an
/// adapter. `start` does nothing — the generator's own state decides what comes next —
/// so unlike [`Independent`] a render with it depends on the order in which pixels ask
/// (threads, tiles); give each thread its own.
///
/// ```
/// use pathmath::sequence::{RngSampler, Sampler};
/// use rand::SeedableRng;
///
/// let mut s = RngSampler::new(rand_pcg::Pcg32::seed_from_u64(7));
/// s.start(0, 0);
/// let u = s.next_2d();
/// assert!((0.0..1.0).contains(&u.x) && (0.0..1.0).contains(&u.y) && (0.0..1.0).contains(&s.next_1d()));
/// ```
#[derive(Clone, Debug)]
pub struct RngSampler<R> {
    rng: R,
}

impl<R: rand::Rng> RngSampler<R> {
    /// The sampler drawing from `rng`.
    pub fn new(rng: R) -> RngSampler<R> {
        RngSampler { rng }
    }

    /// The generator back.
    pub fn into_inner(self) -> R {
        self.rng
    }
}

impl<R: rand::Rng> Sampler for RngSampler<R> {
    fn start(&mut self, _stream: u32, _index: u32) {}

    fn next_1d(&mut self) -> f32 {
        self.rng.random()
    }

    fn next_2d(&mut self) -> Vec2 {
        Vec2::new(self.rng.random(), self.rng.random())
    }
}
