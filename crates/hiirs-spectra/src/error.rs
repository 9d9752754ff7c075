//! Errors of the road, spectra and indices.

use hiirs_model::{approximate, echo_number, ModelError};
use thiserror::Error;

/// A road, band or evaluation could not be set up or did not succeed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SpectraError {
    /// A road or band parameter is outside its range.
    #[error("parameter {name} = {} is invalid: expected {expected}", echo_number(*value))]
    InvalidParameter {
        /// Config key.
        name: &'static str,
        /// Value given.
        value: f64,
        /// What a valid value is.
        expected: &'static str,
    },
    /// The band reaches road wavelengths shorter than a tyre passes on to the car
    /// ([`crate::road::TYRE_ENVELOPE_SPATIAL_FREQUENCY`], docs/model.md §2).
    #[error(
        "road.f_max = {} Hz is above {} Hz, the tyre's envelope limit of 10 cycles/m \
         (ISO 8608:2016) at road.speed = {} km/h",
        echo_number(*f_max),
        approximate(*limit),
        echo_number(*speed_kmh)
    )]
    AboveTyreEnvelope {
        /// The band's upper limit, Hz.
        f_max: f64,
        /// The highest admissible upper limit at this speed, Hz.
        limit: f64,
        /// The speed, km/h.
        speed_kmh: f64,
    },
    /// The model failed at some frequency.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The active limit's Riccati or Lyapunov equation has no usable solution
    /// (docs/model.md §12).
    #[error(transparent)]
    Riccati(#[from] hiirs_model::riccati::RiccatiError),
    /// The adaptive quadrature did not reach its tolerance within its budget.
    #[error("the frequency integration did not converge to {tolerance:e} within {evaluations} evaluations")]
    NotConverged {
        /// Requested relative tolerance.
        tolerance: f64,
        /// Evaluations spent.
        evaluations: usize,
    },
    /// The equivalent-linear model asked of a car whose two sides differ (docs/model.md §10).
    #[error(
        "the equivalent-linear HIIRS model needs a left/right symmetric car: the vehicle.left.* \
         and vehicle.right.* values differ (use hiirs.model = \"linear\" for this car)"
    )]
    AsymmetricCar,
    /// The equivalent-linear model's fixed point did not converge (docs/model.md §10).
    #[error(
        "the equivalent-linear model did not converge: after {iterations} iterations the strut \
         velocity statistics still change by {change:e}"
    )]
    FixedPointNotConverged {
        /// Iterations spent.
        iterations: usize,
        /// Relative change of the last iteration.
        change: f64,
    },
    /// The equivalent-linear model's fixed point reached statistics it cannot linearise for
    /// (docs/model.md §10): the model's breakdown on this design, not bad input.
    #[error(
        "the equivalent-linear model cannot linearise this design: its {quantity} came out {} \
         (the linear model, hiirs.model = \"linear\", needs no linearisation)",
        echo_number(*value)
    )]
    NotLinearisable {
        /// What came out unusable.
        quantity: &'static str,
        /// Its value.
        value: f64,
    },
    /// A step steer's transient had not died out within the longest window the linear
    /// model's transform takes (docs/model.md §11).
    #[error(
        "the step steer's roll has not settled within {window} s: the car's roll mode is too \
         slow or not damped"
    )]
    StepNotSettled {
        /// The longest window, s.
        window: f64,
    },
    /// An index came out non-finite.
    #[error("the index {what} is not finite")]
    NonFinite {
        /// Which index.
        what: &'static str,
    },
}

/// `Ok` when `value` is finite and `in_range` (the caller's test of its range) holds, else
/// [`SpectraError::InvalidParameter`] naming the key `name`, the value and what a valid value
/// is (the road's, the band's and the synthesis' checks share it).
pub(crate) fn finite_in_range(
    name: &'static str,
    value: f64,
    in_range: bool,
    expected: &'static str,
) -> Result<(), SpectraError> {
    if value.is_finite() && in_range {
        Ok(())
    } else {
        Err(SpectraError::InvalidParameter {
            name,
            value,
            expected,
        })
    }
}
