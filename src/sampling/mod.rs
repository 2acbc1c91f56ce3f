//! §1.4 — Importance sampling: warps from the unit square to the domains a path tracer
//! samples, each as a **sample / pdf / invert** triple side by side.
//!
//! A warp `u ↦ x = T(u)` pushes the uniform density on `[0, 1]²` forward to a density on
//! its domain. By the change-of-variables theorem that density is
//! `p(x) = 1 / |det ∂T/∂u|`, with the determinant measured in the domain's own measure
//! (area for points on a disk or triangle, **solid angle** for directions, where the
//! "determinant" is the area `|∂w/∂u₀ × ∂w/∂u₁|` of the image of a `du₀ du₁` patch on
//! the unit sphere). Each warp's doc comment derives its `T`, from the inverse CDF of the
//! target density, and its pdf from the Jacobian; [`crate::testing`] checks both
//! numerically.
//!
//! Conventions:
//! * `u` has components in the **closed** unit square: `u = 1.0` is legal and gives a
//!   valid point. No warp returns NaN or a point outside its domain.
//! * A `u` outside `[0, 1]²` is a caller's bug (a jitter added past 1, a NaN from a
//!   division). Debug builds stop at a `debug_assert!`; release builds take the nearest
//!   point of the square — each coordinate clamped into `[0, 1]`, a NaN taken as 0 — so
//!   that the point is still in the domain, with a finite density: every warp, free
//!   function and method here that takes a `u` (or a 1-D `u`) returns exactly what it
//!   returns for the clamped `u` (`tests/sampling_out_of_range.rs`). The clamp is two
//!   comparisons per coordinate, in the same function as the warp.
//! * A pdf returns 0 outside its support. Directions are in the local z-up frame
//!   ([`crate::frame::Frame`] turns them into world directions).
//! * `invert_*` maps a point of the domain back to the `u` that produces it.
//!
//! Every warp also exists as a small value implementing [`Warp`], so generic code (the
//! verification harness, a user's own tests) can loop over all of them.
//!
//! **Constructors** of what a scene file supplies (a roughness, a rate, a filter's
//! radius, a sky) return a `Result` whose error says why: [`ParameterError`] (the
//! constructor, the parameter, its value and its range), [`DistributionError`] for
//! tables and images, [`AsymmetryError`]. The few that panic, because their bad input
//! is usually a constant in code ([`TrowbridgeReitz::new`], [`UniformCone::from_angle`],
//! [`PowerCosine::new`]), have a `try_` sibling that returns the same reason. Geometry
//! seen from a point ([`SphericalRectangle::new`], [`SphericalTriangle::new`]) returns
//! `None` when there is nothing to sample from there, an everyday outcome rather than
//! bad data.
//!
//! **One-dimensional shapes** ([`Linear`], [`Tent`], [`Exponential`], [`Logistic`],
//! [`Normal`]) and the pixel filters built from them ([`PixelFilter`]): each is the
//! inverse CDF of its density, `F(x) = u` solved; the derivations are on each type. As
//! [`Warp`]s the 1-D ones are lifted to the plane: the point is `(x, u.y)` on
//! [`Domain::Rectangle`] `[lo, hi] × [0, 1]`, whose density is the 1-D density (`u.y`
//! passes through with density 1), so that the harness checks them as it checks every
//! other warp. A density on an unbounded line is checked on an interval that holds every
//! f32 sample: `u` is clamped to `[2⁻²⁵, 1 − 2⁻²⁴]` where the inverse CDF would be
//! infinite at 0 or 1, which bounds the samples (|x| ≤ 5.5σ for the normal, 17.4 scale
//! lengths for the others) and moves a set of `u` of measure 2⁻²⁴ at most.
//!

mod bilinear;
mod cells;
mod compact;
mod disk;
mod distribution;
pub(crate) mod environment;
mod filter;
mod hierarchical;
mod lobes;
mod microfacet;
mod octahedral;
mod one_dimensional;
mod parameter;
mod phase;
mod reservoir;
mod special;
mod sphere;
mod spherical_rectangle;
mod spherical_triangle;
mod triangle;
mod windowed;

// Every public item by name: a new item in a submodule is exported only when listed here.
pub use bilinear::{Bilinear, BilinearPatch};
pub use compact::CompactDistribution2D;
pub use disk::{
    UniformDiskConcentric, UniformDiskPolar, invert_uniform_disk_concentric,
    invert_uniform_disk_polar, uniform_disk_concentric, uniform_disk_pdf, uniform_disk_polar,
};
pub use distribution::{
    AliasTable, ContinuousSample, DiscreteSample, Distribution1D, Distribution2D,
    DistributionError, RemappedSample,
};
pub use environment::EnvironmentMap;
pub use filter::{FilterSample, PixelFilter, TabulatedFilter, mitchell_netravali};
pub use hierarchical::{Hierarchical2D, MAX_SIDE};
pub use lobes::{BeckmannNormals, VonMisesFisher};
pub use microfacet::{TrowbridgeReitz, VisibleNormals, VisibleReflection};
pub use octahedral::{
    EqualAreaEnvironmentMap, EqualAreaSphere, equal_area_sphere_to_square,
    equal_area_square_to_sphere,
};
pub use one_dimensional::{Exponential, Linear, Logistic, Normal, Tent, TwoNormal};
pub use parameter::ParameterError;
pub use phase::{AsymmetryError, HenyeyGreenstein};
pub use reservoir::{Reservoir, RisSample, resample};
pub use sphere::{
    CosineHemisphere, PowerCosine, UniformCone, UniformHemisphere, UniformSphere,
    cosine_hemisphere, cosine_hemisphere_pdf, invert_cosine_hemisphere, invert_uniform_cone,
    invert_uniform_hemisphere, invert_uniform_sphere, uniform_cone, uniform_cone_pdf,
    uniform_hemisphere, uniform_hemisphere_pdf, uniform_sphere, uniform_sphere_pdf,
};
pub use spherical_rectangle::SphericalRectangle;
pub use spherical_triangle::SphericalTriangle;
pub use triangle::{UniformTriangle, invert_uniform_triangle, uniform_triangle};
pub use windowed::{Window, WindowedDistribution2D};

#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use glam::{Vec2, Vec3, Vec4};

/// Which set and which measure a warp's points and pdf live in, with a chart
/// `[0, 1]² → domain` that the verification harness uses to bin points and integrate
/// densities.
///
/// Non-exhaustive: domains are added as warps need them (`LatLong` was), so a `match` on
/// a domain outside the crate needs a `_` arm.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Domain {
    /// The unit square `[0, 1]²`, area measure (points are `Vec2`).
    Square,
    /// The unit disk `|p| ≤ 1`, area measure (points are `Vec2`); total measure π.
    Disk,
    /// Barycentric coordinates `(b0, b1, b2)`, `bᵢ ≥ 0`, `Σ bᵢ = 1` (points are `Vec3`),
    /// with the area measure of the reference triangle `(b0, b1) ∈ {b0, b1 ≥ 0, b0 + b1 ≤ 1}`,
    /// total 1/2. (For a triangle of area A, divide a density here by 2A.)
    Triangle,
    /// Unit directions, solid-angle measure (points are `Vec3`); total 4π.
    Sphere,
    /// Unit directions, solid-angle measure, where the density lives in (or is
    /// concentrated in) the cap `1 − w · axis ≤ one_minus_cos` around a unit `axis`. The
    /// harness bins the cap finely and the rest of the sphere coarsely. Storing
    /// `1 − cos θmax` instead of `cos θmax` keeps tiny caps exact.
    Cap {
        /// The cap's axis (unit length).
        axis: Vec3,
        /// `1 − cos θmax` ∈ (0, 2].
        one_minus_cos: f32,
    },
    /// Unit directions, solid-angle measure, for a density that is **constant on each
    /// pixel** of a `width × height` lat-long grid ([`EnvironmentMap`]'s conventions: row 0
    /// at the +z pole, rows equal in θ, columns equal in φ from +x). The harness's chart is
    /// `(φ/2π, row + fraction of the row's band in z)`, and it cuts its cells at the pixel
    /// edges, where such a density may jump: its integrals are then exact, not first-order.
    /// (A density that varies inside the pixels is still integrated correctly, to the
    /// midpoint rule's accuracy; one that jumps elsewhere belongs to [`Domain::Sphere`].)
    LatLong {
        /// Columns (φ).
        width: u32,
        /// Rows (θ).
        height: u32,
    },
    /// Unit directions, solid-angle measure, for a density that is **constant on each
    /// pixel** of a `size × size` image on the equal-area octahedral square
    /// ([`EqualAreaEnvironmentMap`], [`equal_area_square_to_sphere`]). The harness's chart
    /// is that square, whose measure is the constant 4π, and it cuts its cells at the
    /// pixel edges: exact integrals, as for [`Domain::LatLong`].
    EqualAreaSquare {
        /// Pixels per side.
        size: u32,
    },
    /// The rectangle `[min.x, max.x] × [min.y, max.y]`, area measure (points are
    /// `Vec2`); total measure its area. For pixel-filter offsets, pairs of normal
    /// deviates, and 1-D densities lifted to the plane (the sample in x, `u.y` passed
    /// through in y on `[0, 1]`, so that the density in the plane is the 1-D one: see
    /// [`Exponential`]). A density on an unbounded line is checked
    /// on an interval that holds every f32 sample (say why where you use it).
    Rectangle {
        /// The lower corner.
        min: Vec2,
        /// The upper corner (`max > min` in both coordinates).
        max: Vec2,
    },
}

/// A warp from the unit square to a domain, with its density and inverse.
///
/// Implement it for your own sampler and run the checks of [`crate::testing`] on it.
///
/// ```
/// use pathmath::glam::Vec2;
/// use pathmath::sampling::{UniformDiskConcentric, Warp};
///
/// let disk = UniformDiskConcentric;
/// let p = disk.sample(Vec2::new(0.25, 0.75));
/// // The density 1/π exactly; the inverse recovers u to f32 rounding through atan2 (10⁻⁶).
/// assert!(p.length() <= 1.0 && (disk.pdf(p) - std::f32::consts::FRAC_1_PI).abs() < 1e-6);
/// assert!((disk.invert(p).unwrap() - Vec2::new(0.25, 0.75)).length() < 1e-5);
/// ```
pub trait Warp {
    /// `Vec2` for planar domains, `Vec3` for directions and barycentrics.
    type Point: Copy;
    /// The point for the uniform sample `u ∈ [0, 1]²`.
    fn sample(&self, u: Vec2) -> Self::Point;
    /// The point for `u` and its density, `(sample(u), pdf(sample(u)))`. Warps that know
    /// the density on the way (a table's bin, an environment map's pixel) override it to
    /// save the second lookup, as pbrt-v4's samplers return their pdf.
    fn sample_with_pdf(&self, u: Vec2) -> (Self::Point, f32) {
        let p = self.sample(u);
        (p, self.pdf(p))
    }
    /// The density at `p` with respect to [`Warp::domain`]'s measure; 0 outside the support.
    fn pdf(&self, p: Self::Point) -> f32;
    /// The `u` that [`Warp::sample`] maps to `p`, when the warp can be inverted.
    fn invert(&self, p: Self::Point) -> Option<Vec2>;
    /// Which set and measure the pdf is over.
    fn domain(&self) -> Domain;
}

/// Any warp as a `rand::distr::Distribution` of its points: it draws `u` uniform in
/// `[0, 1)²` from the generator and warps it, so that `rand` users sample a warp without
/// an adapter of their own.
///
/// ```
/// use pathmath::sampling::{AsDistribution, UniformSphere};
/// use rand::{SeedableRng, distr::Distribution};
///
/// let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
/// let n = 100_000;
/// let mean = (0..n).map(|_| AsDistribution(UniformSphere).sample(&mut rng)).sum::<glam::Vec3>() / n as f32;
/// // Uniform on the sphere: each coordinate has mean 0 and variance 1/3, so the mean of
/// // 10⁵ has a standard error of 0.0018 per coordinate; 0.01 is 5.5 of them.
/// assert!(mean.abs().max_element() < 0.01, "{mean}");
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AsDistribution<W>(pub W);

impl<W: Warp> rand::distr::Distribution<W::Point> for AsDistribution<W> {
    fn sample<R: rand::Rng + ?Sized>(&self, rng: &mut R) -> W::Point {
        use rand::RngExt;
        self.0.sample(Vec2::new(rng.random(), rng.random()))
    }
}

/// A direction warp turned to a new axis: the warp's +z becomes `frame.n` (a lobe about a
/// mirror direction, a cone towards a light). Densities are per solid angle and rotations
/// preserve solid angle, so the pdf is the original one at the direction brought back to
/// the local frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oriented<W> {
    /// The warp in its own z-up frame.
    pub warp: W,
    /// The frame whose `n` is the warp's +z.
    pub frame: crate::frame::Frame,
}

impl<W: Warp<Point = Vec3>> Oriented<W> {
    /// `warp` with its +z turned onto the unit vector `axis`.
    ///
    /// # Panics
    ///
    /// If the warp's domain is not a set of directions ([`Domain::Sphere`],
    /// [`Domain::Cap`], [`Domain::LatLong`] or [`Domain::EqualAreaSquare`]): barycentrics
    /// cannot be rotated.
    pub fn new(warp: W, axis: Vec3) -> Oriented<W> {
        assert!(
            matches!(
                warp.domain(),
                Domain::Sphere
                    | Domain::Cap { .. }
                    | Domain::LatLong { .. }
                    | Domain::EqualAreaSquare { .. }
            ),
            "Oriented: only direction warps can be rotated"
        );
        Oriented {
            warp,
            frame: crate::frame::Frame::from_normal(axis),
        }
    }
}

impl<W: Warp<Point = Vec3>> Warp for Oriented<W> {
    type Point = Vec3;
    fn sample(&self, u: Vec2) -> Vec3 {
        let local = self.warp.sample(u);
        let w = self.frame.to_world(local);
        // The turn rounds: a sample on the support's rim can land a hair outside, where
        // its own pdf is 0. Pull it back towards the axis (only such samples move).
        if self.pdf(w) > 0.0 || {
            let own = self.warp.pdf(local);
            own.is_nan() || own <= 0.0
        } {
            return w;
        }
        pull_inside(w.as_dvec3().normalize(), self.frame.n.as_dvec3(), |v| {
            self.pdf(v) > 0.0
        })
    }
    fn pdf(&self, w: Vec3) -> f32 {
        self.warp.pdf(self.frame.to_local(w))
    }
    fn invert(&self, w: Vec3) -> Option<Vec2> {
        self.warp.invert(self.frame.to_local(w))
    }
    fn domain(&self) -> Domain {
        match self.warp.domain() {
            Domain::Cap {
                axis,
                one_minus_cos,
            } => Domain::Cap {
                axis: self.frame.to_world(axis),
                one_minus_cos,
            },
            // A turned grid's pixel edges are no longer the chart's.
            Domain::LatLong { .. } | Domain::EqualAreaSquare { .. } => Domain::Sphere,
            other => other,
        }
    }
}

/// `(sin 2πt, cos 2πt)` for an angle given in turns, by a table of 256 angles and a
/// short correction. Every azimuth of every warp pays for it: the polar disk built on it
/// takes 0.40× the time of the same disk built on `f32::sin_cos`, draws included.
///
/// # Derivation
///
/// Split `t = k/256 + r` exactly, with `k/256` the multiple of 1/256 nearest to `t` and
/// `|r| ≤ 1/512`. With `a = 2πk/256` (a table row holds `sin a`, `cos a`, correctly
/// rounded) and `b = 2πr`, `|b| ≤ π/256 ≈ 0.0123`, the angle-sum formulas give
///
/// `sin(a + b) = sin a + (cos a · sin b − sin a · (1 − cos b))`,
/// `cos(a + b) = cos a − (sin a · sin b + cos a · (1 − cos b))`.
///
/// On so short an interval two Taylor terms suffice: `sin b ≈ b − b³/6` is off by at most
/// `b⁵/120 ≤ 2.4·10⁻¹²` and `1 − cos b ≈ b²/2` by at most `b⁴/24 ≤ 9.5·10⁻¹⁰`. The
/// correction in parentheses is at most ~0.0123, so its own rounding is ~10⁻⁹; what is
/// left is the table's rounding and the final addition's, half an ulp each. The absolute
/// error is therefore below 1.2e-7 (2⁻²³, one ulp of values near 1) for `|t| < 2²⁰` —
/// measured against f64 in the tests, over that whole range — like a correctly rounded
/// `sin_cos` of the f32 angle `2πt` (which itself rounds) to within an ulp.
///
/// Before this, the pair came from degree-7 and degree-8 polynomials on an octant and a
/// quadrant turn; the table takes fewer operations and a shorter chain of dependent ones
/// (the polar disk, per 1024 samples with their PCG32 draws: 14.5 µs before, 9.0 µs
/// with the table, minima of 2000 alternating runs of both in one program; 9.5 µs for
/// this function as it stands, with its out-of-line branch for large t, in a later run).
/// The table is 4 KiB, built at compile time from Taylor series in f64.
#[inline]
#[must_use]
pub fn sincos_turns(t: f32) -> (f32, f32) {
    // Past 2¹⁴ turns the split below would lose k's bits: take the whole turns off first
    // (exact). Out of line and cold, so that the common case pays a predicted branch and
    // no select on its chain of dependent operations (a select cost 15 %).
    #[cold]
    #[inline(never)]
    fn whole_turns_off(t: f32) -> f32 {
        const MAGIC: f32 = 12_582_912.0; // 1.5·2²³: t + MAGIC rounds t to an integer
        t - ((t + MAGIC) - MAGIC)
    }
    let t = if t.abs() < 16_384.0 {
        t
    } else {
        whole_turns_off(t)
    };
    // Round t to a multiple of 1/256 by adding 1.5·2¹⁵, where the f32 spacing is 2⁻⁸
    // (`f32::round` is a library call on baseline x86-64): the sum's low 8 mantissa bits
    // are then k mod 256, and `m − M` is k/256 exactly, so `r` is exact too.
    const M: f32 = 49_152.0;
    let m = t + M;
    let r = t - (m - M);
    let row = Vec4::from_array(SINCOS_TABLE.0[(m.to_bits() & 255) as usize]);
    let b = r * core::f32::consts::TAU;
    let b2 = b * b;
    let one_minus_cos = 0.5 * b2;
    let sin = b - b * b2 * (1.0 / 6.0);
    // The row is (sin a, cos a, cos a, −sin a): one product of four lanes gives the four
    // terms of the two corrections, with no branch and no shuffle of the table's values.
    let v = row * Vec4::new(-one_minus_cos, -one_minus_cos, sin, sin);
    (row.x + (v.x + v.z), row.y + (v.y + v.w))
}

/// `(sin a, cos a, cos a, −sin a)` for `a = 2πk/256`, `k = 0..256`, correctly rounded to
/// f32 (checked against `f64::sin_cos` in the tests); aligned for one 16-byte load.
#[repr(C, align(16))]
struct SincosTable([[f32; 4]; 256]);

static SINCOS_TABLE: SincosTable = SincosTable::new();

impl SincosTable {
    /// Taylor series in f64 on the first octant (|x| ≤ π/4, where 15 terms leave
    /// less than 10⁻²⁰), and the exact symmetries of sine and cosine for the rest.
    const fn new() -> SincosTable {
        const fn series(x: f64, first: f64, n0: u32) -> f64 {
            let (mut term, mut sum, mut n) = (first, first, n0);
            while n < n0 + 30 {
                term = -term * x * x / ((n + 1) * (n + 2)) as f64;
                sum += term;
                n += 2;
            }
            sum
        }
        let step = core::f64::consts::TAU / 256.0;
        let mut rows = [[0.0f32; 4]; 256];
        let mut k = 0;
        while k < 256 {
            // Within the quadrant k/64, the angle j·step from its start, or from its end.
            let j = k % 64;
            let (s, c) = if j <= 32 {
                let x = j as f64 * step;
                (series(x, x, 1), series(x, 1.0, 0))
            } else {
                let x = (64 - j) as f64 * step;
                (series(x, 1.0, 0), series(x, x, 1))
            };
            let (s, c) = match k / 64 {
                0 => (s, c),
                1 => (c, 0.0 - s),
                2 => (0.0 - s, 0.0 - c),
                _ => (0.0 - c, s),
            };
            // `0.0 − x`, not `−x`: a zero stays +0.
            rows[k] = [s as f32, c as f32, c as f32, 0.0 - s as f32];
            k += 1;
        }
        SincosTable(rows)
    }
}

/// Cephes `sinf`'s coefficients of x³, x⁵, x⁷ (that of x is 1), accurate to f32 rounding
/// on `|x| ≤ π/4`; the concentric disk evaluates this polynomial, scaled to its angle.
pub(crate) const SIN_COEFFS: [f32; 3] = [-1.666_665_5e-1, 8.332_161e-3, -1.951_529_6e-4];

/// Maps an angle from `atan2` (in `[−π, π]`) to `[0, 1)`, the `u` of a uniform azimuth.
#[inline]
pub(crate) fn azimuth_to_unit(phi: f32) -> f32 {
    let t = phi * (0.5 * core::f32::consts::FRAC_1_PI);
    let t = if t < 0.0 { t + 1.0 } else { t };
    // t + 1 can round to 1.0 for tiny negative t: keep the result in [0, 1).
    if t >= 1.0 { 0.0 } else { t }
}

/// `w` (unit, f64) rounded to f32, pulled towards `inside` (a unit direction well
/// inside the support) until `contains` accepts it. Rounding a direction to f32 moves it
/// by up to ~6·10⁻⁸ rad, which can put a sample drawn on a support's edge (the image of
/// `u` on the square's boundary, or next to it) a hair outside, where its own pdf is 0: a
/// renderer dividing by that pdf gets ∞, one that guards against 0 drops the sample.
/// Only such samples move, by a fraction 10⁻⁷, 4·10⁻⁷, … of the way towards `inside`
/// (at most 12 tries; the first that rounds inside is kept), so the density changes
/// only on a band of that width along the edge, far below f32's resolution of the
/// directions themselves.
pub(crate) fn pull_inside(
    w: glam::DVec3,
    inside: glam::DVec3,
    contains: impl Fn(Vec3) -> bool,
) -> Vec3 {
    let mut v = w.as_vec3().normalize();
    let mut t = 1e-7;
    while !contains(v) && t < 1.0 {
        v = (w + (inside - w) * t).normalize().as_vec3();
        t *= 4.0;
    }
    v
}

/// `u` clamped into the closed unit square, each coordinate by [`unit_interval`]: what
/// every warp does first with its `u` (see the module docs). Debug builds assert that `u`
/// was in the square.
#[inline(always)]
#[track_caller]
pub(crate) fn unit_square(u: Vec2) -> Vec2 {
    debug_assert!(
        (0.0..=1.0).contains(&u.x) && (0.0..=1.0).contains(&u.y),
        "u must be in [0, 1]², got {u}"
    );
    Vec2::new(clamp_unit(u.x), clamp_unit(u.y))
}

/// A 1-D `u` clamped into `[0, 1]`, NaN to 0 (and −0 to +0); debug builds assert that
/// it was in `[0, 1]`.
#[inline(always)]
#[track_caller]
pub(crate) fn unit_interval(u: f32) -> f32 {
    debug_assert!((0.0..=1.0).contains(&u), "u must be in [0, 1], got {u}");
    clamp_unit(u)
}

/// `x` clamped into `[0, 1]` with a NaN taken as 0, written as two comparisons (a NaN
/// fails the first) that x86-64 does in one `maxss`/`maxps` and one `minss`/`minps`:
/// `f32::clamp` passes a NaN through, and `f32::max(0.0)`, vectorised over the two
/// coordinates, takes its operands in the order that needs a NaN fix-up after it.
#[inline(always)]
fn clamp_unit(x: f32) -> f32 {
    let x = if x > 0.0 { x } else { 0.0 };
    if x < 1.0 { x } else { 1.0 }
}

/// `√max(0, x)`: the square root of a quantity that is ≥ 0 in exact arithmetic but may
/// round slightly negative (pbrt's `SafeSqrt`).
#[inline]
pub(crate) fn safe_sqrt(x: f32) -> f32 {
    x.max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sincos_table_is_correctly_rounded() {
        // Each row against std's f64 sine and cosine (within an f64 ulp), rounded to f32:
        // the compile-time series and symmetries must give the same f32 (a wrong sign,
        // quadrant or series term changes it by far more than an f32 ulp). Where the exact
        // value is 0 (quarter turns), f64 gives ~6·10⁻¹⁷ and the table must hold +0.
        let rounded = |x: f64| if x.abs() < 1e-15 { 0.0 } else { x as f32 };
        for (k, row) in SINCOS_TABLE.0.iter().enumerate() {
            let (s, c) = (core::f64::consts::TAU * k as f64 / 256.0).sin_cos();
            let want = [rounded(s), rounded(c), rounded(c), rounded(-s)];
            assert_eq!(
                row.map(f32::to_bits),
                want.map(f32::to_bits),
                "row {k}: {row:?}, want {want:?}"
            );
        }
    }

    #[test]
    fn sincos_turns_is_accurate() {
        // Every 2⁻¹⁸ of a turn over [−2, 2], plus the quadrant boundaries, against f64.
        let mut worst = 0.0f64;
        for k in -(1i32 << 19)..=(1 << 19) {
            let t = k as f32 / (1 << 18) as f32;
            let (s, c) = sincos_turns(t);
            let x = core::f64::consts::TAU * t as f64;
            worst = worst
                .max((s as f64 - x.sin()).abs())
                .max((c as f64 - x.cos()).abs());
        }
        // And over the whole documented range |t| < 2²⁰, where the f32 t keeps fewer
        // fraction bits (at 2¹⁹ only 4): 2·10⁵ values from an LCG, against f64 of the same
        // f32 t.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..200_000 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let t = ((state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) as f32
                * ((1 << 20) as f32).next_down();
            let (s, c) = sincos_turns(t);
            let x = core::f64::consts::TAU * (t as f64).rem_euclid(1.0);
            worst = worst
                .max((s as f64 - x.sin()).abs())
                .max((c as f64 - x.cos()).abs());
        }
        println!("sincos_turns: max abs error {worst:e}");
        // 2⁻²³: one ulp of values near 1 (documented bound).
        assert!(worst <= 1.2e-7, "max error {worst:e}");
        assert_eq!(sincos_turns(0.0), (0.0, 1.0));
        assert_eq!(sincos_turns(0.25), (1.0, 0.0));
        assert_eq!(sincos_turns(1.0), (0.0, 1.0));
        assert_eq!(sincos_turns(-0.25), (-1.0, 0.0));
        assert!(sincos_turns(f32::NAN).0.is_nan() && sincos_turns(f32::INFINITY).1.is_nan());
        // Unit length within 2 ulps, so directions built from it stay on the sphere.
        for k in 0..10_000 {
            let (s, c) = sincos_turns(k as f32 / 10_000.0);
            assert!((s * s + c * c - 1.0).abs() <= 2.0 * f32::EPSILON);
        }
    }
}
