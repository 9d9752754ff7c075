//! Error types of the crate.

use thiserror::Error;

/// Everything that can go wrong when defining a parameter space, sampling or analysing.
///
/// Every message is one line and names the offending parameter, setting or sample index.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SensitivityError {
    /// The parameter space has no parameters.
    #[error("the parameter space has no parameters")]
    NoParameters,
    /// A parameter has an empty name.
    #[error("parameter #{index} has an empty name")]
    EmptyName {
        /// Position of the parameter in the space.
        index: usize,
    },
    /// Two parameters share a name.
    #[error("parameter `{name}` is defined more than once")]
    DuplicateParameter {
        /// The repeated name.
        name: String,
    },
    /// A bound is NaN or infinite.
    #[error("parameter `{name}`: bounds must be finite (lower = {lower}, upper = {upper})")]
    NonFiniteBounds {
        /// Parameter name.
        name: String,
        /// Lower bound as given.
        lower: f64,
        /// Upper bound as given.
        upper: f64,
    },
    /// The lower bound is not strictly below the upper bound.
    #[error("parameter `{name}`: lower bound {lower} must be less than upper bound {upper}")]
    InvertedBounds {
        /// Parameter name.
        name: String,
        /// Lower bound as given.
        lower: f64,
        /// Upper bound as given.
        upper: f64,
    },
    /// A log-scaled parameter has a lower bound that is not positive.
    #[error("parameter `{name}`: a log scale needs a positive lower bound (lower = {lower})")]
    NonPositiveLogBound {
        /// Parameter name.
        name: String,
        /// Lower bound as given.
        lower: f64,
    },
    /// A group name is empty.
    #[error("parameter `{name}` has an empty group name")]
    EmptyGroupName {
        /// Parameter name.
        name: String,
    },
    /// A group has the same name as an ungrouped parameter, so reports would be ambiguous.
    #[error("group `{group}` has the same name as an ungrouped parameter")]
    GroupNameClash {
        /// The clashing name.
        group: String,
    },
    /// A sampling or analysis setting is out of range.
    #[error("invalid setting `{setting}`: {reason}")]
    InvalidSetting {
        /// Name of the setting (e.g. `num_levels`).
        setting: &'static str,
        /// Why it is invalid.
        reason: String,
    },
    /// A point given to [`crate::ParameterSpace::to_physical`] has the wrong number of coordinates.
    #[error("point has {got} coordinates, the parameter space has {expected} parameters")]
    PointDimensionMismatch {
        /// Number of parameters.
        expected: usize,
        /// Number of coordinates given.
        got: usize,
    },
    /// The number of output rows differs from the number of sample points.
    #[error("expected outputs for {expected} sample points, got {got}")]
    SampleCountMismatch {
        /// Number of sample points.
        expected: usize,
        /// Number of output rows given.
        got: usize,
    },
    /// The model returned no outputs for a sample point.
    #[error("sample {index}: the model returned no outputs")]
    NoOutputs {
        /// Index of the sample point.
        index: usize,
    },
    /// The model returned a different number of outputs than for sample 0.
    #[error(
        "sample {index}: the model returned {got} outputs, expected {expected} (as for sample 0)"
    )]
    OutputLengthMismatch {
        /// Index of the sample point.
        index: usize,
        /// Number of outputs of sample 0.
        expected: usize,
        /// Number of outputs of this sample.
        got: usize,
    },
    /// An output is NaN or infinite.
    #[error("sample {index}: output {output} is not finite ({value})")]
    NonFiniteOutput {
        /// Index of the sample point.
        index: usize,
        /// Index of the output within the model's result.
        output: usize,
        /// The offending value.
        value: f64,
    },
    /// A (deserialised or edited) sample does not have the structure its method requires.
    #[error("the sample is inconsistent: {reason}")]
    InvalidSample {
        /// What is wrong.
        reason: String,
    },
}

/// Failure of [`crate::evaluate`]: either the model reported an error, or its outputs are unusable.
#[derive(Debug, Error)]
pub enum EvaluationError<E> {
    /// The model returned an error for the sample point `index` (the lowest failing index).
    #[error("model evaluation failed at sample {index}: {error}")]
    Model {
        /// Index of the failing sample point.
        index: usize,
        /// The model's error.
        error: E,
    },
    /// The model succeeded but its outputs are invalid (NaN, wrong length, ...).
    #[error(transparent)]
    Output(#[from] SensitivityError),
}
