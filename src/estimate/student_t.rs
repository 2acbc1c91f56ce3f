//! The Student-t quantile for confidence intervals, written here so that the estimators
//! need no statistics crate (statrs comes only with the `testing` feature).
//!
//! # Derivation
//!
//! For `ν` degrees of freedom and `t > 0` the upper tail of Student's t is
//! `P(T > t) = ½ I_x(ν/2, ½)` with `x = ν / (ν + t²)` and `I` the regularised
//! incomplete beta function (Abramowitz & Stegun 26.7.1 and 26.5.27). It rises from 0
//! to ½ as `x` goes from 0 (`t = ∞`) to 1 (`t = 0`), so the quantile `t_p` for `p > ½`
//! solves `I_x(ν/2, ½) = 2 (1 − p)`, by bisection to the last bit, and
//! `t = √(ν (1 − x) / x)`. Where the root has `x > ½` (small t) the bisection runs on
//! `y = 1 − x` instead, by the symmetry `I_x(a, b) = 1 − I_y(b, a)`:
//! `I_y(½, ν/2) = 2p − 1` and `t = √(ν y / (1 − y))`, so that `1 − x` is never formed
//! by a subtraction that would cancel.
//!
//! `I_x(a, b)` is the continued fraction of Numerical Recipes' `betacf` (modified Lentz),
//! after the symmetry `I_x(a, b) = 1 − I_{1−x}(b, a)` where `x > (a + 1)/(a + b + 2)`,
//! so that the fraction converges in `O(√max(a, b))` terms; its prefactor
//! `xᵃ (1 − x)ᵇ / (a B(a, b))` is formed in logarithms with Lanczos's `ln Γ` (g = 7,
//! 9 terms, relative error ~10⁻¹⁵). The tests check the quantile against the closed
//! forms at `ν = 1` (Cauchy: `tan(π(p − ½))`) and `ν = 2` (`(2p − 1)/√(2p(1 − p))`),
//! and against statrs elsewhere.

#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // std's own methods win where std is linked anyway: see `math`
use crate::math::Float;
use core::f64::consts::PI;

/// `ln Γ(x)` for `x > 0` (Lanczos, g = 7).
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 − x) = π / sin(πx).
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut sum = C[0];
    for (k, c) in C.iter().enumerate().skip(1) {
        sum += c / (x + k as f64);
    }
    let t = x + G + 0.5;
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

/// The continued fraction of `I_x(a, b)` (Numerical Recipes §6.4, modified Lentz), for
/// `x < (a + 1)/(a + b + 2)` where it converges fast.
fn beta_fraction(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    d = 1.0 / if d.abs() < TINY { TINY } else { d };
    let mut h = d;
    for m in 1..10_000 {
        let m = m as f64;
        let m2 = 2.0 * m;
        for aa in [
            m * (b - m) * x / ((qam + m2) * (a + m2)),
            -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)),
        ] {
            d = 1.0 + aa * d;
            d = 1.0 / if d.abs() < TINY { TINY } else { d };
            c = 1.0 + aa / c;
            c = if c.abs() < TINY { TINY } else { c };
            h *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-16 {
            break;
        }
    }
    h
}

/// The regularised incomplete beta function `I_x(a, b)`, with `y = 1 − x` passed
/// exactly.
fn incomplete_beta(a: f64, b: f64, x: f64, y: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if y <= 0.0 {
        return 1.0;
    }
    let ln_front = a * x.ln() + b * y.ln() - (ln_gamma(a) + ln_gamma(b) - ln_gamma(a + b));
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * beta_fraction(a, b, x) / a
    } else {
        1.0 - ln_front.exp() * beta_fraction(b, a, y) / b
    }
}

/// The root in `(0, ½]` of the increasing `f(z) = target`, bisected to the last bit.
fn bisect(f: impl Fn(f64) -> f64, target: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 0.5f64);
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return mid;
        }
        if f(mid) < target { lo = mid } else { hi = mid }
    }
}

/// The quantile `t_p` of Student's t with `nu > 0` degrees of freedom, for `p ∈ (0, 1)`:
/// `P(T ≤ t_p) = p`.
pub(crate) fn quantile(p: f64, nu: f64) -> f64 {
    debug_assert!(
        p > 0.0 && p < 1.0 && nu > 0.0,
        "student_t::quantile: p in (0, 1) and nu > 0, got {p}, {nu}"
    );
    if p < 0.5 {
        return -quantile(1.0 - p, nu);
    }
    let (a, b) = (0.5 * nu, 0.5);
    let tail = 2.0 * (1.0 - p); // exact for p ≥ ½ (Sterbenz)
    if incomplete_beta(a, b, 0.5, 0.5) >= tail {
        let x = bisect(|x| incomplete_beta(a, b, x, 1.0 - x), tail);
        (nu * (1.0 - x) / x).sqrt()
    } else {
        let y = bisect(|y| incomplete_beta(b, a, y, 1.0 - y), 2.0 * p - 1.0);
        (nu * y / (1.0 - y)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_forms_at_one_and_two_degrees_of_freedom() {
        for p in [0.5000001, 0.6, 0.75, 0.9, 0.975, 0.995, 0.9995, 0.999_999] {
            // tan(π(p − ½)) = 1/tan(π(1 − p)), each where its argument is far from π/2
            // (p − ½ and 1 − p are exact; tan near its pole multiplies their rounding).
            let cauchy = if p < 0.75 {
                (PI * (p - 0.5)).tan()
            } else {
                1.0 / (PI * (1.0 - p)).tan()
            };
            let two = (2.0 * p - 1.0) / (2.0 * p * (1.0 - p)).sqrt();
            // Bisection to the last bit of y; the tail's evaluation carries ~10⁻¹⁴
            // relative (ln Γ, the fraction's 10⁻¹⁶ stopping rule, a dozen roundings),
            // and dt/t = dy / (2y(1 − y)) · … is of that order again away from p = ½:
            // 10⁻¹¹ leaves a factor of ~100. The largest t (636 at p = 0.9995, 3·10⁵ at
            // 1 − 10⁻⁶) needs 1 − y to its relative digits: the second bisection.
            for (nu, exact) in [(1.0, cauchy), (2.0, two)] {
                let t = quantile(p, nu);
                assert!(
                    t.is_finite() && ((t - exact) / exact).abs() < 1e-11,
                    "ν = {nu}, p = {p}: {t} vs {exact}"
                );
                assert_eq!(quantile(1.0 - p, nu), -t);
            }
        }
        // ln Γ at its known values: Γ(½) = √π, Γ(5) = 24, Γ(10.5) by the recurrence.
        assert!((ln_gamma(0.5) - PI.sqrt().ln()).abs() < 1e-14);
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-14);
        let g = (0..10).fold(PI.sqrt(), |acc, k| acc * (k as f64 + 0.5));
        assert!((ln_gamma(10.5) - g.ln()).abs() < 1e-13);
    }
}
