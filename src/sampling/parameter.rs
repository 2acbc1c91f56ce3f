//! Why a sampler refuses a parameter: the error of the constructors whose input is data
//! (a roughness, a rate, a filter radius from a scene file).

use core::fmt;

/// A parameter a sampler's constructor refused, with the reason: which constructor,
/// which parameter, the value it was given and what it must be. Returned by the
/// constructors of what a scene file supplies ([`Exponential::new`](super::Exponential::new),
/// [`PixelFilter::gaussian`](super::PixelFilter::gaussian),
/// [`TrowbridgeReitz::try_new`](super::TrowbridgeReitz::try_new), …); the panicking
/// constructors beside the `try_` ones panic with its message.
///
/// ```
/// use pathmath::sampling::Exponential;
///
/// let e = Exponential::new(-2.0).unwrap_err();
/// assert_eq!((e.parameter, e.value), ("rate", -2.0));
/// assert_eq!(e.to_string(), "Exponential::new: rate must be finite and > 0, got -2");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct ParameterError {
    /// The constructor, as it is called: `"Exponential::new"`.
    pub constructor: &'static str,
    /// The parameter, as the constructor names it: `"rate"`, `"radius.x"`, `"w[2]"`.
    pub parameter: &'static str,
    /// The value it was given (for a condition on two parameters, the second one's).
    pub value: f32,
    /// What it must be: `"finite and > 0"`.
    pub requirement: &'static str,
}

impl ParameterError {
    pub(crate) fn new(
        constructor: &'static str,
        parameter: &'static str,
        value: f32,
        requirement: &'static str,
    ) -> ParameterError {
        ParameterError {
            constructor,
            parameter,
            value,
            requirement,
        }
    }
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {} must be {}, got {}",
            self.constructor, self.parameter, self.requirement, self.value
        )
    }
}

impl core::error::Error for ParameterError {}

/// Checks of one parameter, for the constructors: `Ok(value)` or the error naming it.
pub(crate) struct Check {
    pub(crate) constructor: &'static str,
}

impl Check {
    /// `value` if `ok`, else the error.
    pub(crate) fn that(
        &self,
        ok: bool,
        parameter: &'static str,
        value: f32,
        requirement: &'static str,
    ) -> Result<f32, ParameterError> {
        if ok {
            Ok(value)
        } else {
            Err(ParameterError::new(
                self.constructor,
                parameter,
                value,
                requirement,
            ))
        }
    }

    /// Finite and > 0.
    pub(crate) fn positive(&self, parameter: &'static str, v: f32) -> Result<f32, ParameterError> {
        self.that(v > 0.0 && v.is_finite(), parameter, v, "finite and > 0")
    }

    /// Finite and ≥ 0.
    pub(crate) fn non_negative(
        &self,
        parameter: &'static str,
        v: f32,
    ) -> Result<f32, ParameterError> {
        self.that(v >= 0.0 && v.is_finite(), parameter, v, "finite and >= 0")
    }

    /// Finite.
    pub(crate) fn finite(&self, parameter: &'static str, v: f32) -> Result<f32, ParameterError> {
        self.that(v.is_finite(), parameter, v, "finite")
    }
}
