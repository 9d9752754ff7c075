//! Errors of the physical model.

use thiserror::Error;

/// A physical model could not be built or solved.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A parameter is outside its physical range (zero mass, negative stiffness, NaN…).
    #[error("parameter {name} = {value} is invalid: expected {expected}")]
    InvalidParameter {
        /// Parameter name, as the config key.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What a valid value is.
        expected: &'static str,
    },
    /// The dynamic-stiffness matrix is singular at a frequency.
    #[error("the equations of motion are singular at {frequency_hz} Hz")]
    Singular {
        /// Frequency at which the solve failed.
        frequency_hz: f64,
    },
    /// A computed quantity is not finite (overflow or an ill-conditioned chain).
    #[error("non-finite {what} at {frequency_hz} Hz")]
    NonFinite {
        /// What was computed.
        what: &'static str,
        /// Frequency of the failure.
        frequency_hz: f64,
    },
    /// A strut meant to be passive has `Re z(jω) < 0` (or a non-finite `z`) at a frequency.
    #[error("the strut is not passive at {frequency_hz} Hz: Re z = {real_part} N·s/m")]
    NotPassive {
        /// Frequency of the failure.
        frequency_hz: f64,
        /// The real part found.
        real_part: f64,
    },
}
