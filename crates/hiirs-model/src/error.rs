//! Errors of the physical model.

use thiserror::Error;

/// A physical model could not be built or solved.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A parameter is outside its physical range (zero mass, negative stiffness, NaN…).
    #[error("parameter {name} = {} is invalid: expected {expected}", echo_number(*value))]
    InvalidParameter {
        /// Parameter name, as the config key.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What a valid value is.
        expected: &'static str,
    },
    /// The dynamic-stiffness matrix is singular at a frequency.
    #[error("the equations of motion are singular at {} Hz", approximate(*frequency_hz))]
    Singular {
        /// Frequency at which the solve failed.
        frequency_hz: f64,
    },
    /// A computed quantity is not finite (overflow or an ill-conditioned chain).
    #[error("non-finite {what} at {} Hz", approximate(*frequency_hz))]
    NonFinite {
        /// What was computed.
        what: &'static str,
        /// Frequency of the failure.
        frequency_hz: f64,
    },
    /// A strut meant to be passive has `Re z(jω) < 0` (or a non-finite `z`) at a frequency.
    #[error("the strut is not passive at {} Hz: Re z = {} N·s/m", approximate(*frequency_hz), approximate(*real_part))]
    NotPassive {
        /// Frequency of the failure.
        frequency_hz: f64,
        /// The real part found.
        real_part: f64,
    },
}

/// A number as a message echoes it: in plain decimal where that is short (`0.05`, `3800`),
/// else in Rust's shortest round-trip form with an exponent (`1e-300`, not three hundred
/// zeros cut to an ellipsis), so that the value a user gave can always be read back from the
/// message.
///
/// ```
/// use hiirs_model::echo_number;
/// assert_eq!(echo_number(0.05), "0.05");
/// assert_eq!(echo_number(3800.0), "3800");
/// assert_eq!(echo_number(-1e-300), "-1e-300");
/// assert_eq!(echo_number(2.5e300), "2.5e300");
/// assert_eq!(echo_number(f64::NAN), "NaN");
/// ```
pub fn echo_number(x: f64) -> String {
    let plain = x.to_string();
    if plain.len() <= MAX_PLAIN_NUMBER {
        plain
    } else {
        format!("{x:?}")
    }
}

/// Longest plain decimal text [`echo_number`] keeps: room for the 17 significant digits of
/// any shortest round-trip value with its sign and point, so ordinary values keep the plain
/// form.
const MAX_PLAIN_NUMBER: usize = 20;

/// A computed number (a time, a frequency) as a message gives it: four significant digits,
/// trailing zeros dropped (`1.5`, `0.5015`, `79.99`), with an exponent outside `1e-4..1e6`
/// (`1.235e-7`). Values the user gave are echoed exactly instead, by [`echo_number`].
///
/// ```
/// use hiirs_model::approximate;
/// assert_eq!(approximate(1.5), "1.5");
/// assert_eq!(approximate(0.5014828659075341), "0.5015");
/// assert_eq!(approximate(79.99), "79.99");
/// assert_eq!(approximate(1234.5678), "1235");
/// assert_eq!(approximate(1.2346e-7), "1.235e-7");
/// assert_eq!(approximate(0.0), "0");
/// ```
pub fn approximate(x: f64) -> String {
    const DIGITS: i32 = 4;
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let magnitude = x.abs().log10().floor() as i32;
    if !(-4..6).contains(&magnitude) {
        return format!("{:.*e}", (DIGITS - 1) as usize, x);
    }
    let decimals = (DIGITS - 1 - magnitude).max(0) as usize;
    let text = format!("{x:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}
