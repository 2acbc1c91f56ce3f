//! Special functions the samplers are built on: a fast f32 logarithm (the exponential
//! and Box–Muller radii), and the normal CDF `Φ`, `erfc` and `Φ⁻¹` (the normal density
//! and the truncated Gaussian filter). Private to `sampling`; each is tested against
//! f64 or tables below.

#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;

/// `ln x` for a positive normal f32, by a table and a short series (the shape of the
/// logarithms in libm's newer `logf`, derived here on its own): write `x = z 2^k` with
/// `z ∈ [√½, √2)`, split that range into 32 pieces by the top five bits of `z`'s mantissa
/// (counted from `√½`), and take for piece `i` a centre `c_i`; then
/// `ln x = k ln 2 + ln c_i + ln(1 + r)`, `r = z/c_i − 1`, and `|r| ≤ 0.0153` on every
/// piece, so `ln(1 + r) ≈ r − r²/2 + r³/3 − r⁴/4` leaves at most `|r|⁵/5 < 1.7·10⁻¹⁰`.
/// The piece holding 1 takes `c = 1` exactly, so that near 1, where `ln x ≈ x − 1` is
/// small, the result is `ln(1 + r)` itself, good relative to its own size (`r⁴/5`). In
/// f64 the rest rounds far below f32's half ulp, `2⁻²⁴ ≈ 6·10⁻⁸`, which sets the error:
/// relative error below 10⁻⁷ (the tests compare it with f64 over [2⁻²⁶, 2²⁰] and on every
/// f32 near 1). It stands in for the standard library's `ln`, which calls into libm
/// (the book's appendix has the side-by-side figures; `cargo bench --bench sampling`).
#[inline]
pub(super) fn ln(x: f32) -> f32 {
    // Subtracting the bits of √½ carries into the exponent field exactly when z ≥ √½ (no
    // compare, no branch); k taken back out of the bits leaves z.
    let bits = x.to_bits() as i32;
    let t = bits - LN_OFFSET as i32;
    let k = t >> 23;
    let (inv_c, ln_c) = LN_TABLE[((t >> 18) & 31) as usize];
    let r = f32::from_bits((bits - (k << 23)) as u32) as f64 * inv_c - 1.0;
    let r2 = r * r;
    let series = r + r2 * ((-0.5 + r * (1.0 / 3.0)) + r2 * -0.25);
    (series + ln_c + k as f64 * core::f64::consts::LN_2) as f32
}

/// The bits of `√½`, where `z`'s range starts.
const LN_OFFSET: u32 = core::f32::consts::FRAC_1_SQRT_2.to_bits();

/// `(1/c_i, ln c_i)` for the 32 pieces of [`ln`]: `c_i` the middle of piece `i` (`1` for
/// the piece that holds 1). Written out (a static computed on first use costs an atomic
/// load per call); the tests compute it again from this definition.
#[rustfmt::skip]
const LN_TABLE: [(f64, f64); 32] = [
    (1.398759333036249, -0.33558565303371185),
    (1.3688424402433355, -0.31396544855304265),
    (1.3401784842015225, -0.2928028022581805),
    (1.3126903687542872, -0.2720787478263524),
    (1.286307195828913, -0.2517754742942342),
    (1.2609636548459893, -0.23187623408206903),
    (1.2365994829154008, -0.21236525999199377),
    (1.2131589864262005, -0.19322769014990374),
    (1.1905906160356021, -0.17444949999569553),
    (1.168846588230409, -0.1560174405422489),
    (1.1478825476137289, -0.13791898222230176),
    (1.1276572648940153, -0.12014226372711144),
    (1.108132366249247, -0.10267604531369112),
    (1.0892720903282362, -0.08550966612029393),
    (1.071043069651504, -0.06863300508420796),
    (1.053414133600477, -0.052036445103094235),
    (1.0363561305479347, -0.03571084012210544),
    (1.019841766994596, -0.01964748486476008),
    (1.0, 0.0),
    (0.9769550583166589, 0.02331462767325837),
    (0.9480123865544338, 0.05338771082678482),
    (0.9207352484218954, 0.08258274504851856),
    (0.8949838977521934, 0.11094955220745913),
    (0.8706337968454578, 0.1385338304411567),
    (0.847573602360182, 0.16537759705577312),
    (0.8257034630276926, 0.19151957351681329),
    (0.8049335742841404, 0.2169955213854575),
    (0.7851829456921732, 0.2418385365149263),
    (0.7663783454791112, 0.2660793075796842),
    (0.7484533931933687, 0.2897463440038478),
    (0.7313477767828209, 0.312866177534947),
    (0.7150065746345681, 0.3354635410373037),
];

/// `Φ(z) = erfc(−z/√2)/2`.
pub(super) fn normal_cdf(z: f64) -> f64 {
    0.5 * erfc(-z / core::f64::consts::SQRT_2)
}

/// `erfc(x)` with relative error below 1.2·10⁻⁷ everywhere (Numerical Recipes, `erfcc`).
pub(super) fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

/// `Φ⁻¹(p)` for `p ∈ (0, 1)` (Acklam 2003: rational fits in the centre and the tails).
#[inline]
pub(super) fn inverse_normal_cdf(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let tail = |q: f64| {
        let q = (-2.0 * q.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < 0.024_25 {
        tail(p)
    } else if p > 1.0 - 0.024_25 {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table of [`ln`] is its definition: piece `i` spans the f32s from `√½`'s bits
    /// plus `i·2¹⁸` to plus `(i + 1)·2¹⁸`, its centre is their midpoint (1 for the piece
    /// that holds 1), and the entries are `1/c` and `ln c` to 2 f64 ulps (another
    /// platform's `ln` may round the last bit the other way).
    #[test]
    fn the_logarithms_table_is_its_definition() {
        for (i, &(inv_c, ln_c)) in LN_TABLE.iter().enumerate() {
            let edge = |i: u32| f32::from_bits(LN_OFFSET + (i << 18)) as f64;
            let (lo, hi) = (edge(i as u32), edge(i as u32 + 1));
            let c = if (lo..hi).contains(&1.0) {
                1.0
            } else {
                0.5 * (lo + hi)
            };
            let ulps =
                |a: f64, b: f64| (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE));
            assert!(
                ulps(inv_c, 1.0 / c) <= 2.0
                    && (ln_c - c.ln()).abs() <= 2.0 * f64::EPSILON * c.ln().abs(),
                "piece {i}"
            );
        }
    }

    /// `ln` against f64's on 2²⁰ points spread geometrically over [2⁻²⁶, 2²⁰] and on every
    /// f32 in [1 − 2⁻¹⁰, 1 + 2⁻⁹] (where `ln x ≈ x − 1` is small): relative error ≤ 10⁻⁷,
    /// the f32 rounding of the result (≤ 2⁻²⁴ ≈ 6·10⁻⁸) plus the series' remainder
    /// (≤ 1.7·10⁻¹⁰ absolute, at most 2.2·10⁻⁸ of a result ≥ 0.0079 off the piece of 1, and
    /// `r⁴/5 ≤ 3.7·10⁻⁹` of it on that piece). A dropped `r⁴` term fails (by up to 1.7·10⁻⁶).
    #[test]
    fn the_fast_logarithm_is_good_to_a_few_ulps() {
        let check = |x: f32| {
            let (got, want) = (ln(x) as f64, (x as f64).ln());
            let err = if want == 0.0 {
                got.abs()
            } else {
                (got / want - 1.0).abs()
            };
            assert!(
                err.is_finite() && err <= 1e-7,
                "ln({x:e}) = {got:e}, f64 gives {want:e}"
            );
        };
        for k in 0..1 << 20 {
            check(2f32.powf(-26.0 + 46.0 * k as f32 / (1 << 20) as f32));
        }
        let (mut x, hi) = (1.0 - 2f32.powi(-10), 1.0 + 2f32.powi(-9));
        while x <= hi {
            check(x);
            x = f32::from_bits(x.to_bits() + 1);
        }
    }

    /// `erfc` against values of `erfc` to 10 digits (Abramowitz and Stegun, table 7.1, and
    /// `erfc(3) = 2.209049700·10⁻⁵`), relative error ≤ 1.2·10⁻⁷ as its fit promises; and
    /// `Φ⁻¹(Φ(z)) = z` over [−5, 5] to 10⁻⁶ (`Φ⁻¹` is good to 10⁻⁹, so this checks the two
    /// against each other where either is wrong by more than the fit).
    #[test]
    fn the_normal_cdf_and_its_inverse_agree_with_tables_and_each_other() {
        for (x, want) in [
            (0.0, 1.0),
            (0.5, 0.479_500_122_2),
            (1.0, 0.157_299_207_1),
            (2.0, 4.677_734_981e-3),
            (3.0, 2.209_049_700e-5),
            (-1.0, 1.842_700_792_9),
        ] {
            let got = erfc(x);
            assert!(
                (got / want - 1.0).abs() <= 1.2e-7,
                "erfc({x}) = {got}, want {want}"
            );
        }
        for k in -50..=50 {
            let z = k as f64 / 10.0;
            let back = inverse_normal_cdf(normal_cdf(z));
            assert!((back - z).abs() < 1e-6 * z.abs().max(1.0), "{z} -> {back}");
        }
    }
}
