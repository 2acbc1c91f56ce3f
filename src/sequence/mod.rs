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
//!
//! One file per part: `independent.rs`, `stratified.rs`, `halton.rs` and `sobol.rs` hold
//! the samplers, `radical.rs` the radical inverses they and the book build on.

use glam::Vec2;

mod halton;
mod independent;
mod radical;
mod sobol;
mod stratified;
#[cfg(test)]
mod tests;

pub use halton::*;
pub use independent::*;
pub use radical::{owen_radical_inverse, radical_inverse, sobol_2d, van_der_corput};
pub use sobol::*;
pub use stratified::*;

/// A source of sample points, dimension by dimension. See the module docs.
///
/// Seeds are `u64` for every sampler. The trait has no `Send` bound, so that a sampler
/// may hold a non-`Send` generator ([`RngSampler`] over a thread-local one); every
/// sampler of the crate is `Send` (and `Sync`), so a renderer that hands samplers to
/// threads writes `Box<dyn Sampler + Send>`:
///
/// ```
/// use pathmath::sequence::{Independent, Sampler, Sobol};
/// let samplers: Vec<Box<dyn Sampler + Send>> = vec![Box::new(Sobol::new(1)), Box::new(Independent::new(1))];
/// std::thread::spawn(move || samplers.len()).join().unwrap();
/// ```
///
/// A dimension is one number: `next_1d` consumes one, `next_2d` two. A renderer that
/// gives each use its own dimensions (pbrt-v4's `StartPixelSample(p, index, dim)`) starts
/// there with [`Sampler::start_at`], or jumps with [`Sampler::skip`], and asks where it is
/// with [`Sampler::dimension`]:
///
/// ```
/// use pathmath::sequence::{Sampler, Sobol};
/// let (mut a, mut b) = (Sobol::new(3), Sobol::new(3));
/// a.start(0, 5);
/// let _lens = a.next_2d();
/// let time = a.next_1d();
/// b.start_at(0, 5, 2);                       // straight to dimension 2
/// assert_eq!((b.next_1d(), b.dimension()), (time, Some(3)));
/// ```
pub trait Sampler {
    /// Position at sample `index` of stream `stream`, dimension 0.
    fn start(&mut self, stream: u32, index: u32);
    /// The next dimension, in [0, 1).
    fn next_1d(&mut self) -> f32;
    /// The next two dimensions, in [0, 1)².
    fn next_2d(&mut self) -> Vec2;
    /// Skips `dimensions` dimensions: afterwards the sampler returns what it would have
    /// after `dimensions` calls of [`Sampler::next_1d`]. The default makes those calls;
    /// the crate's Sobol and Halton samplers jump.
    fn skip(&mut self, dimensions: u32) {
        for _ in 0..dimensions {
            let _ = self.next_1d();
        }
    }
    /// [`Sampler::start`], then [`Sampler::skip`] to `dimension`.
    fn start_at(&mut self, stream: u32, index: u32, dimension: u32) {
        self.start(stream, index);
        self.skip(dimension);
    }
    /// The dimension the next number comes from, counted from the last `start`; `None`
    /// for a sampler that does not count (the default; [`RngSampler`], whose `start` does
    /// nothing). Every other sampler of the crate counts.
    ///
    /// The count is a `u32`: [`Sobol`] and [`Halton`] give a sample the dimensions
    /// `0 ..= 2³² − 2` and stop the count at `u32::MAX`, one past the last (a `skip` past
    /// it stops there too); a draw there panics with the reason, in release builds too,
    /// rather than wrap around to dimension 0 and repeat the sample's first numbers.
    fn dimension(&self) -> Option<u32> {
        None
    }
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
pub(crate) fn mix64(a: u64, b: u64, c: u64) -> u64 {
    splitmix64(a ^ b.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ c.wrapping_mul(0xc2b2_ae3d_27d4_eb4f))
}

/// SplitMix64's finaliser (Steele, Lea and Flood 2014; the constants of Stafford's
/// "Mix13"): a bijection of `u64` in which every input bit affects every output bit.
/// Applied to `key + k·φ·2⁶⁴` for `k = 0, 1, 2, …` it is the SplitMix64 generator.
#[inline]
pub(crate) fn splitmix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The dimension after `d`, for the samplers whose count of dimensions stops at
/// `u32::MAX` (see [`Sampler::dimension`]): panics when `d` is that end. One predicted
/// comparison per draw.
#[inline(always)]
pub(crate) fn next_dimension(d: u32, sampler: &'static str) -> u32 {
    if d == u32::MAX {
        past_the_last_dimension(sampler);
    }
    d + 1
}

#[cold]
#[inline(never)]
fn past_the_last_dimension(sampler: &'static str) -> ! {
    panic!(
        "{sampler}: a draw past the last dimension of a sample: dimensions are counted in a \
         u32, 0 ..= 2^32 - 2, and the count stops at u32::MAX (start_at or skip went there)"
    )
}

/// The largest f32 below 1.
pub(crate) const ONE_MINUS_EPS: f32 = 1.0 - f32::EPSILON / 2.0;
