//! The float functions `core` does not have, for the `no_std` build: `sqrt`, `sin`,
//! `exp`, … as methods of `f32` and `f64`, computed by `libm`.
//!
//! With the `std` feature this trait is imported nowhere: `x.sqrt()` is std's inherent
//! method, so the std build runs exactly the code it ran before there was a `no_std`
//! build. Without `std` the files that need it import it (`#[cfg(not(feature = "std"))]
//! use crate::math::Float;`) and the same source calls libm. An inherent method wins
//! over a trait's of the same name, and std's inherent float methods are there whenever
//! std is linked at all — by a dependency built with std, or the test harness — so in
//! those builds std's methods are called even without the feature, and the imports and
//! this trait are unused (allowed, where they are). What the `no_std` build computes
//! differently is only libm's last bits against the platform's: the tests below hold
//! every function here to std's within 2 ulps (0 for the correctly rounded `sqrt`,
//! `floor`, `ceil`, and the exact `powi`).

/// `f32`'s and `f64`'s float methods that live in std, not in core, through `libm`.
pub(crate) trait Float: Sized {
    fn sqrt(self) -> Self;
    fn exp(self) -> Self;
    fn exp_m1(self) -> Self;
    fn ln(self) -> Self;
    fn ln_1p(self) -> Self;
    fn log2(self) -> Self;
    fn powf(self, n: Self) -> Self;
    fn powi(self, n: i32) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn tan(self) -> Self;
    fn acos(self) -> Self;
    fn atan(self) -> Self;
    fn atan2(self, other: Self) -> Self;
    fn sin_cos(self) -> (Self, Self);
    fn hypot(self, other: Self) -> Self;
    fn floor(self) -> Self;
    fn ceil(self) -> Self;
}

/// The trait for one type: each method is the libm function named after it.
macro_rules! float {
    ($t:ty: $($method:ident($($arg:ident),*) -> $ret:ty = $libm:ident;)*) => {
        impl Float for $t {
            $(
                #[inline]
                fn $method(self $(, $arg: $t)*) -> $ret {
                    libm::$libm(self $(, $arg)*)
                }
            )*
            /// Repeated squaring, as std's `powi` does it (LLVM's `powi`, compiler-rt's
            /// `__powisf2`/`__powidf2`): `x.powi(2)` is `x * x` exactly.
            #[inline]
            fn powi(self, n: i32) -> $t {
                let (mut base, mut e, mut r) = (self, n.unsigned_abs(), 1.0);
                loop {
                    if e & 1 == 1 {
                        r *= base;
                    }
                    e >>= 1;
                    if e == 0 {
                        break;
                    }
                    base *= base;
                }
                if n < 0 { 1.0 / r } else { r }
            }
        }
    };
}

float!(f32:
    sqrt() -> f32 = sqrtf;
    exp() -> f32 = expf;
    exp_m1() -> f32 = expm1f;
    ln() -> f32 = logf;
    ln_1p() -> f32 = log1pf;
    log2() -> f32 = log2f;
    powf(n) -> f32 = powf;
    sin() -> f32 = sinf;
    cos() -> f32 = cosf;
    tan() -> f32 = tanf;
    acos() -> f32 = acosf;
    atan() -> f32 = atanf;
    atan2(other) -> f32 = atan2f;
    sin_cos() -> (f32, f32) = sincosf;
    hypot(other) -> f32 = hypotf;
    floor() -> f32 = floorf;
    ceil() -> f32 = ceilf;
);
float!(f64:
    sqrt() -> f64 = sqrt;
    exp() -> f64 = exp;
    exp_m1() -> f64 = expm1;
    ln() -> f64 = log;
    ln_1p() -> f64 = log1p;
    log2() -> f64 = log2;
    powf(n) -> f64 = pow;
    sin() -> f64 = sin;
    cos() -> f64 = cos;
    tan() -> f64 = tan;
    acos() -> f64 = acos;
    atan() -> f64 = atan;
    atan2(other) -> f64 = atan2;
    sin_cos() -> (f64, f64) = sincos;
    hypot(other) -> f64 = hypot;
    floor() -> f64 = floor;
    ceil() -> f64 = ceil;
);

#[cfg(test)]
mod tests {
    use super::Float;

    /// Each function against std's (the inherent method: std is linked in every test
    /// build), on 4000 arguments spread over its domain, and at its special values.
    /// Both libm (musl's algorithms) and the platform's libm are within 1 ulp of the true
    /// value for these functions, so they agree within 2 ulps; sqrt, floor and ceil are
    /// exact in both (correctly rounded), and powi is the same sequence of products.
    macro_rules! agree {
        ($t:ident) => {{
            /// The distance in units in the last place; 0 for two NaNs, two equal
            /// values (0.0 and -0.0 too) and two equal infinities.
            fn ulps(a: $t, b: $t) -> u64 {
                if a.is_nan() && b.is_nan() || a == b {
                    return 0;
                }
                if !a.is_finite() || !b.is_finite() || a.signum() != b.signum() {
                    return u64::MAX;
                }
                (a.abs().to_bits() as i64 - b.abs().to_bits() as i64).unsigned_abs()
            }
            // A fixed sequence of uniforms in [0, 1) (a 64-bit LCG's top bits).
            let mut state = 0x9e37_79b9_7f4a_7c15u64;
            let mut uniform = move || {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            let mut check =
                |name: &str, lo: f64, hi: f64, most: u64, f: &dyn Fn($t) -> ($t, $t)| {
                    let specials = [
                        0.0,
                        -0.0,
                        1.0,
                        -1.0,
                        0.5,
                        $t::INFINITY,
                        $t::NEG_INFINITY,
                        $t::NAN,
                    ];
                    let spread = (0..4000).map(|_| (lo + (hi - lo) * uniform()) as $t);
                    for x in specials.into_iter().chain(spread) {
                        let (ours, std) = f(x);
                        assert!(
                            ulps(ours, std) <= most,
                            "{}::{name}({x:e}): libm {ours:e}, std {std:e}",
                            stringify!($t)
                        );
                    }
                };
            check("sqrt", 0.0, 1e6, 0, &|x| (Float::sqrt(x), x.sqrt()));
            check("exp", -80.0, 80.0, 2, &|x| (Float::exp(x), x.exp()));
            check("exp_m1", -2.0, 2.0, 2, &|x| (Float::exp_m1(x), x.exp_m1()));
            check("ln", 0.0, 1e4, 2, &|x| (Float::ln(x), x.ln()));
            check("ln_1p", -1.0, 4.0, 2, &|x| (Float::ln_1p(x), x.ln_1p()));
            check("log2", 0.0, 1e4, 2, &|x| (Float::log2(x), x.log2()));
            check("powf", 0.0, 8.0, 2, &|x| (Float::powf(x, 2.4), x.powf(2.4)));
            check("powf", -20.0, 20.0, 2, &|y| {
                (Float::powf(1.7, y), (1.7 as $t).powf(y))
            });
            check("sin", -100.0, 100.0, 2, &|x| (Float::sin(x), x.sin()));
            check("cos", -100.0, 100.0, 2, &|x| (Float::cos(x), x.cos()));
            check("tan", -3.0, 3.0, 2, &|x| (Float::tan(x), x.tan()));
            check("acos", -1.0, 1.0, 2, &|x| (Float::acos(x), x.acos()));
            check("atan", -50.0, 50.0, 2, &|x| (Float::atan(x), x.atan()));
            check("atan2", -2.0, 2.0, 2, &|y| {
                (Float::atan2(y, -0.3), y.atan2(-0.3))
            });
            check("atan2", -2.0, 2.0, 2, &|x| {
                (Float::atan2(0.7, x), (0.7 as $t).atan2(x))
            });
            check("sin_cos", -100.0, 100.0, 2, &|x| {
                (Float::sin_cos(x).0, x.sin_cos().0)
            });
            check("sin_cos", -100.0, 100.0, 2, &|x| {
                (Float::sin_cos(x).1, x.sin_cos().1)
            });
            check("hypot", -1e3, 1e3, 2, &|x| {
                (Float::hypot(x, 3.5), x.hypot(3.5))
            });
            check("floor", -1e3, 1e3, 0, &|x| (Float::floor(x), x.floor()));
            check("ceil", -1e3, 1e3, 0, &|x| (Float::ceil(x), x.ceil()));
            for n in [-7, -2, -1, 0, 1, 2, 3, 5, 8] {
                check("powi", -3.0, 3.0, 0, &|x| (Float::powi(x, n), x.powi(n)));
            }
        }};
    }

    #[test]
    fn libm_functions_agree_with_std() {
        agree!(f32);
        agree!(f64);
    }
}
