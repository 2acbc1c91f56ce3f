//! The stratified (jittered) sampler: one stratum per sample, in a random order per
//! dimension pair, jittered inside it.

use glam::Vec2;
use rand::RngExt;
use rand_pcg::Pcg32;

use super::{ONE_MINUS_EPS, Sampler, mix64};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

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

/// Why a [`Stratified`] sampler cannot be built (a sample count from a settings file).
/// Non-exhaustive: a `match` outside the crate needs a `_` arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum StratifiedError {
    /// `per_axis` is 0, or `per_axis²` strata do not fit the u32 that counts them
    /// (`per_axis` ≤ 65535).
    PerAxis(u32),
    /// No samples asked for.
    NoSamples,
    /// More samples than the largest grid holds, 65535² (the count asked for).
    TooManySamples(u32),
}

impl core::fmt::Display for StratifiedError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            StratifiedError::PerAxis(n) => {
                write!(f, "Stratified: per_axis must be in 1..=65535, got {n}")
            }
            StratifiedError::NoSamples => {
                write!(f, "Stratified::for_samples: needs at least one sample")
            }
            StratifiedError::TooManySamples(n) => write!(
                f,
                "Stratified::for_samples: at most 65535² = 4294836225 samples, got {n}"
            ),
        }
    }
}

impl core::error::Error for StratifiedError {}

impl Stratified {
    /// `per_axis²` strata per pair of dimensions.
    ///
    /// # Panics
    ///
    /// If `per_axis` is 0 or `per_axis²` exceeds 2³² − 1 ([`Stratified::try_new`]
    /// returns the reason instead).
    #[must_use]
    #[track_caller]
    pub fn new(per_axis: u32, seed: u64) -> Stratified {
        Stratified::try_new(per_axis, seed).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`Stratified::new`] for a count that comes from data (a renderer's settings).
    ///
    /// # Errors
    ///
    /// [`StratifiedError::PerAxis`] unless `per_axis` is in `1..=65535`.
    pub fn try_new(per_axis: u32, seed: u64) -> Result<Stratified, StratifiedError> {
        if !(per_axis > 0 && (per_axis as u64).pow(2) <= u32::MAX as u64) {
            return Err(StratifiedError::PerAxis(per_axis));
        }
        Ok(Stratified {
            per_axis,
            seed,
            stream: 0,
            index: 0,
            dimension: 0,
            rng: Pcg32::new(seed, 1),
        })
    }

    /// A sampler for `samples` samples per stream: `per_axis = ⌈√samples⌉`, so that every
    /// sample has a stratum of its own. For a square count every stratum is used once;
    /// otherwise `per_axis² − samples` strata stay empty (the estimate is still unbiased:
    /// each sample is uniform over the square, the strata just do not tile it).
    ///
    /// ```
    /// use pathmath::sequence::Stratified;
    /// assert_eq!(Stratified::for_samples(64, 1).count(), 64);
    /// assert_eq!(Stratified::for_samples(65, 1).count(), 81);
    /// ```
    ///
    /// # Panics
    ///
    /// If `samples` is 0 or above 65535² ([`Stratified::try_for_samples`] returns the
    /// reason instead).
    #[must_use]
    #[track_caller]
    pub fn for_samples(samples: u32, seed: u64) -> Stratified {
        Stratified::try_for_samples(samples, seed).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`Stratified::for_samples`] for a count that comes from data.
    ///
    /// # Errors
    ///
    /// [`StratifiedError::NoSamples`] for 0, [`StratifiedError::TooManySamples`] above
    /// 65535².
    pub fn try_for_samples(samples: u32, seed: u64) -> Result<Stratified, StratifiedError> {
        if samples == 0 {
            return Err(StratifiedError::NoSamples);
        }
        let mut per_axis = (samples as f64).sqrt() as u32;
        while (per_axis as u64).pow(2) < samples as u64 {
            per_axis += 1;
        }
        Stratified::try_new(per_axis, seed).map_err(|_| StratifiedError::TooManySamples(samples))
    }

    /// The number of strata, `per_axis²`.
    #[must_use]
    pub fn count(&self) -> u32 {
        self.per_axis * self.per_axis
    }

    /// The stratum of this sample in the current dimension: a permutation of
    /// `0..count`, different per (stream, dimension, block of `count`), by a keyed
    /// bijection (a 4-round Feistel-like cycle-walk on the index).
    fn stratum(&self) -> u32 {
        let n = self.count();
        let block = self.index / n;
        let key = mix64(
            self.seed,
            ((self.stream as u64) << 32) | self.dimension as u64,
            block as u64,
        );
        permute(self.index % n, n, key)
    }
}

/// A pseudo-random permutation of `0..n` applied to `i`, keyed by `key`: Kensler's
/// hash-based permutation ("Correlated Multi-Jittered Sampling", 2013), which
/// cycle-walks a bijection on the next power of two until it lands below `n`.
pub(super) fn permute(mut i: u32, n: u32, key: u64) -> u32 {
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
        self.rng = Pcg32::new(
            mix64(self.seed ^ 0x5354_5241, stream as u64, index as u64),
            ((stream as u64) << 32) | index as u64,
        );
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
        Vec2::new(
            (((x as f64 + j.x as f64) / n) as f32).min(ONE_MINUS_EPS),
            (((y as f64 + j.y as f64) / n) as f32).min(ONE_MINUS_EPS),
        )
    }
    fn dimension(&self) -> Option<u32> {
        Some(self.dimension)
    }
}
