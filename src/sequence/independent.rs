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
