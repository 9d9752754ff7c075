//! Errors of the time-domain simulation.

use hiirs_model::{approximate, echo_number, ModelError};
use hiirs_spectra::SpectraError;
use thiserror::Error;

/// A simulation could not be set up or did not finish.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// A parameter is outside its range.
    #[error("parameter {name} = {} is invalid: expected {expected}", echo_number(*value))]
    InvalidParameter {
        /// Config key or option name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// What a valid value is.
        expected: &'static str,
    },
    /// The simulation asked for would not fit in memory or would take far too long
    /// (estimated before anything is allocated; see [`crate::budget`]).
    #[error("{name} = {}: {estimate}, above the limit of {limit}", echo_number(*value))]
    TooLarge {
        /// The key or option that makes it too large.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it would need.
        estimate: String,
        /// The limit.
        limit: String,
    },
    /// The mechanical or hydraulic parameters are invalid.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The road or band is invalid, or the linear evaluation failed.
    #[error(transparent)]
    Spectra(#[from] SpectraError),
    /// The integrator could not take a step of at least the minimum size.
    #[error("the integrator failed at t = {} s: step size fell below {step:e} s", approximate(*time))]
    StepTooSmall {
        /// Simulated time, s.
        time: f64,
        /// Step size, s.
        step: f64,
    },
    /// The integrator could not continue for another reason: the implicit solve of a step
    /// kept failing, or every shorter step failed the error test.
    #[error("the integrator failed at t = {} s: {reason}", approximate(*time))]
    NoConvergence {
        /// Simulated time, s.
        time: f64,
        /// What failed.
        reason: String,
    },
    /// The state became non-finite.
    #[error("the state became non-finite at t = {} s", approximate(*time))]
    NonFinite {
        /// Simulated time, s.
        time: f64,
    },
}
