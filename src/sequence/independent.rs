//! The independent sampler: a PCG32 generator per `(seed, stream, index)`.

use glam::Vec2;
use rand::RngExt;

use super::{Sampler, mix64, splitmix64};

/// Independent uniform numbers from PCG32, one generator per `(seed, stream, index)`:
/// reproducible sample by sample, whatever the scheduling. Error falls as N^−½.
///
/// Seeding, as pbrt-v4's `IndependentSampler` does it: each stream is one of PCG's 2⁶³
/// sequences (its increment) from a starting state, both hashed from `(seed, stream)`
/// when the stream changes, and sample `index` of the stream is the window of
/// [`Independent::DRAWS_PER_SAMPLE`] = 2¹⁶ numbers that starts `index · 2¹⁶` numbers into it. The
/// samples of a stream are then disjoint stretches of one PCG32 sequence — as independent
/// as its numbers are of each other — not generators seeded from nearby states (with
/// the state `key + index`, neighbouring samples start almost alike; the test
/// `independent_samples_and_streams_are_independent` shows that seeding fail its χ²).
///
/// Cost: reaching a window is a jump ahead, O(log n) in general (Brown's `advance`),
/// but `start(stream, index + 1)` after `start(stream, index)` — the next sample of a
/// pixel, as renderers ask for them — is one step of the jump's own affine map
/// `s ↦ A s + C`: a multiplication and an addition, what `rand_pcg::Pcg32::new` costs.
///
/// Precondition: at most 2¹⁶ numbers per sample (a path of a thousand bounces draws a
/// few thousand); more would run into the next sample's window (a `debug_assert!`).
/// The numbers are those of `rand_pcg::Pcg32` (checked in the tests), whose constructor
/// could not be used: it steps the generator once more, and the state cannot be set
/// otherwise.
#[derive(Clone, Debug)]
pub struct Independent {
    seed: u64,
    /// The stream whose sequence `stream_start` and `jump` belong to.
    stream: u32,
    /// The stream's state at sample 0, and the affine map from the start of one sample's
    /// window to the next one's.
    stream_start: Pcg32State,
    jump: (u64, u64),
    /// The last sample started, and its starting state.
    index: u32,
    sample_start: u64,
    rng: Pcg32State,
    dimension: u32,
}

/// The sequence (increment) and starting state of stream `stream` under `seed`.
fn stream_start(seed: u64, stream: u32) -> Pcg32State {
    let key = mix64(seed, stream as u64, 0x494e_4445_5045_4e44);
    Pcg32State {
        state: splitmix64(key),
        increment: (key << 1) | 1,
    }
}

impl Independent {
    /// The numbers each sample may draw: the stride between the starts of neighbouring
    /// samples in their stream's sequence (pbrt-v4's 65 536).
    pub const DRAWS_PER_SAMPLE: u32 = 1 << 16;

    /// A sampler whose randomisation is `seed`.
    #[must_use]
    pub fn new(seed: u64) -> Independent {
        let first = stream_start(seed, 0);
        let jump = first.jump(Self::DRAWS_PER_SAMPLE as u64);
        let mut s = Independent {
            seed,
            stream: 0,
            stream_start: first.clone(),
            jump,
            index: 0,
            sample_start: first.state,
            rng: first,
            dimension: 0,
        };
        s.start(0, 0);
        s
    }
}

impl Independent {
    /// The precondition: this sample has drawn no more than its window.
    #[inline]
    fn check_window(&self) {
        debug_assert!(
            self.dimension <= Self::DRAWS_PER_SAMPLE,
            "more than {} numbers in one sample of Independent",
            Self::DRAWS_PER_SAMPLE
        );
    }
}

impl Sampler for Independent {
    #[inline]
    fn start(&mut self, stream: u32, index: u32) {
        if stream != self.stream {
            self.stream = stream;
            self.stream_start = stream_start(self.seed, stream);
            self.jump = self.stream_start.jump(Self::DRAWS_PER_SAMPLE as u64);
            (self.index, self.sample_start) = (0, self.stream_start.state);
        }
        if self.index.checked_add(1) == Some(index) {
            // The next window: one step of the jump.
            self.sample_start = self
                .jump
                .0
                .wrapping_mul(self.sample_start)
                .wrapping_add(self.jump.1);
        } else if index != self.index {
            let mut at = self.stream_start.clone();
            at.advance(index as u64 * Self::DRAWS_PER_SAMPLE as u64);
            self.sample_start = at.state;
        }
        self.index = index;
        self.rng = Pcg32State {
            state: self.sample_start,
            increment: self.stream_start.increment,
        };
        self.dimension = 0;
    }
    #[inline]
    fn next_1d(&mut self) -> f32 {
        self.dimension += 1;
        self.check_window();
        self.rng.next_f32()
    }
    #[inline]
    fn next_2d(&mut self) -> Vec2 {
        self.dimension += 2;
        self.check_window();
        let x = self.rng.next_f32();
        Vec2::new(x, self.rng.next_f32())
    }
    /// PCG32 jumps ahead in O(log n); each dimension is one 32-bit draw.
    fn skip(&mut self, dimensions: u32) {
        self.rng.advance(dimensions as u64);
        self.dimension = self.dimension.saturating_add(dimensions);
        self.check_window();
    }
    fn dimension(&self) -> Option<u32> {
        Some(self.dimension)
    }
}

/// PCG32 (O'Neill 2014: a 64-bit LCG whose output is the XSH-RR permutation of the state
/// before the step), with its state and increment set directly.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Pcg32State {
    pub(crate) state: u64,
    /// Odd.
    pub(crate) increment: u64,
}

impl Pcg32State {
    const MULTIPLIER: u64 = 6_364_136_223_846_793_005;

    #[inline]
    pub(crate) fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old
            .wrapping_mul(Self::MULTIPLIER)
            .wrapping_add(self.increment);
        ((((old >> 18) ^ old) >> 27) as u32).rotate_right((old >> 59) as u32)
    }

    /// A uniform number in [0, 1): the top 24 bits, as `rand` converts a `u32` to `f32`.
    #[inline]
    pub(crate) fn next_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }

    /// `delta` steps at once (Brown 1994, "Random number generation with arbitrary
    /// strides"): the LCG's `delta`-th power `s ↦ A s + C` by squaring.
    pub(crate) fn advance(&mut self, delta: u64) {
        let (a, c) = self.jump(delta);
        self.state = a.wrapping_mul(self.state).wrapping_add(c);
    }

    /// The affine map `(A, C)` of `delta` steps of this generator's sequence.
    pub(crate) fn jump(&self, mut delta: u64) -> (u64, u64) {
        let (mut a, mut c) = (1u64, 0u64);
        let (mut m, mut p) = (Self::MULTIPLIER, self.increment);
        while delta > 0 {
            if delta & 1 == 1 {
                a = a.wrapping_mul(m);
                c = c.wrapping_mul(m).wrapping_add(p);
            }
            p = m.wrapping_add(1).wrapping_mul(p);
            m = m.wrapping_mul(m);
            delta >>= 1;
        }
        (a, c)
    }
}

#[cfg(test)]
mod tests {
    use alloc::vec::Vec;

    use super::{Independent, Pcg32State, stream_start};
    use crate::sequence::Sampler;
    use rand::{Rng, RngExt};

    /// Sample `i` of a stream is the window of the stream's sequence that starts at
    /// `i · 2¹⁶`, however it is reached: by the one-step jump from sample `i − 1`, by a
    /// jump from another sample of the stream, or after other streams. A wrong jump
    /// constant, a window off by one, or a stale cache after a stream change differs at
    /// the first number.
    #[test]
    fn samples_are_windows_of_their_streams_sequence() {
        let seed = 0x5eed;
        let window = |stream: u32, index: u32| -> Vec<u32> {
            let mut g = stream_start(seed, stream);
            g.advance(index as u64 * Independent::DRAWS_PER_SAMPLE as u64);
            (0..8).map(|_| g.next_u32() >> 8).collect()
        };
        let draws = |s: &mut Independent| -> Vec<u32> {
            (0..8)
                .map(|_| (s.next_1d() * 16_777_216.0) as u32)
                .collect()
        };
        let mut sequential = Independent::new(seed);
        for index in 0..300 {
            sequential.start(7, index);
            assert_eq!(
                draws(&mut sequential),
                window(7, index),
                "sample {index}, in order"
            );
        }
        let mut jumping = Independent::new(seed);
        for &(stream, index) in &[
            (7, 299),
            (7, 3),
            (7, 4),
            (2, 4),
            (7, 5),
            (7, 5),
            (0, 0),
            (0, 1),
            (9, u32::MAX),
            (9, 0),
        ] {
            jumping.start(stream, index);
            assert_eq!(
                draws(&mut jumping),
                window(stream, index),
                "stream {stream}, sample {index}"
            );
        }
        // A sample may draw its whole window (in a debug build the next number panics:
        // `a_sample_that_draws_past_its_window_is_refused`).
        let mut full = Independent::new(seed);
        full.start(7, 1);
        for _ in 0..Independent::DRAWS_PER_SAMPLE / 2 {
            let _ = full.next_2d();
        }
        assert_eq!(full.dimension, Independent::DRAWS_PER_SAMPLE);
        full.start(7, 2);
        assert_eq!(draws(&mut full), window(7, 2));
        // Two streams are different sequences from different states.
        let (a, b) = (stream_start(seed, 7), stream_start(seed, 8));
        assert!(a.increment != b.increment && a.state != b.state);
    }

    #[test]
    #[cfg(debug_assertions)]
    #[should_panic(expected = "numbers in one sample of Independent")]
    fn a_sample_that_draws_past_its_window_is_refused() {
        let mut s = Independent::new(1);
        s.start(0, 0);
        for _ in 0..=Independent::DRAWS_PER_SAMPLE {
            let _ = s.next_1d();
        }
    }

    /// The generator is `rand_pcg::Pcg32`: `Pcg32::new(s, k)` adds the increment
    /// `2k + 1` to `s` and steps once, after which both give the same numbers, as
    /// integers and as f32; and `advance` lands where drawing does (both ways, against
    /// `rand_pcg`'s own `advance`). A wrong multiplier, output rotation or stride
    /// formula differs at the first number.
    #[test]
    fn the_generator_is_rand_pcg_pcg32() {
        for (s, k) in [
            (0u64, 0u64),
            (0x853c_49e6_748f_ea9b, 0xda3e_39cb_94b9_5bdb),
            (u64::MAX, 12_345),
        ] {
            let increment = (k << 1) | 1;
            let state = s
                .wrapping_add(increment)
                .wrapping_mul(Pcg32State::MULTIPLIER)
                .wrapping_add(increment);
            let (mut ours, mut theirs) =
                (Pcg32State { state, increment }, rand_pcg::Pcg32::new(s, k));
            for _ in 0..100 {
                assert_eq!(ours.next_u32(), theirs.next_u32());
                assert_eq!(ours.next_f32(), theirs.random::<f32>());
            }
            for delta in [0u64, 1, 2, 7, 1000, 1 << 40, u64::MAX] {
                let mut jumped = ours.clone();
                jumped.advance(delta);
                let mut reference = theirs.clone();
                reference.advance(delta);
                assert_eq!(jumped.next_u32(), reference.next_u32(), "advance({delta})");
            }
            let mut jumped = ours.clone();
            jumped.advance(5);
            for _ in 0..5 {
                let _ = ours.next_u32();
            }
            assert_eq!(jumped, ours);
        }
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
