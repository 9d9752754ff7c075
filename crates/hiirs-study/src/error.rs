//! The one error of a study: bad input (a key, a value, a file, a setting) or a failure
//! during the run (numerical, or reading/writing a file).

use hiirs_config::ConfigError;
use hiirs_optim::OptimError;
use hiirs_sensitivity::SensitivityError;
use hiirs_sim::SimError;
use hiirs_spectra::SpectraError;
use thiserror::Error;

/// A study's failure; renders as one line.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum StudyError {
    /// Bad user input: a key, a value, a setting, a file's content (exit code 2).
    #[error("{0}")]
    Input(String),
    /// A numerical failure during the run: the model, the integration, an optimiser (exit 1).
    #[error("{0}")]
    Numerical(String),
    /// A file could not be read or written (exit code 1).
    #[error("{0}")]
    Io(String),
}

impl StudyError {
    /// The process exit code of a command that fails with this error: 2 for input, 1 else.
    pub fn exit_code(&self) -> i32 {
        match self {
            StudyError::Input(_) => 2,
            StudyError::Numerical(_) | StudyError::Io(_) => 1,
        }
    }

    /// Whether this is bad input (as opposed to a failure during the run).
    pub fn is_input(&self) -> bool {
        matches!(self, StudyError::Input(_))
    }

    /// The same error with `context: ` before its message.
    pub fn context(self, context: &str) -> Self {
        match self {
            StudyError::Input(m) => StudyError::Input(format!("{context}: {m}")),
            StudyError::Numerical(m) => StudyError::Numerical(format!("{context}: {m}")),
            StudyError::Io(m) => StudyError::Io(format!("{context}: {m}")),
        }
    }
}

impl From<ConfigError> for StudyError {
    fn from(e: ConfigError) -> Self {
        StudyError::Input(e.to_string())
    }
}

impl From<SpectraError> for StudyError {
    fn from(e: SpectraError) -> Self {
        match e {
            SpectraError::InvalidParameter { .. } => StudyError::Input(e.to_string()),
            other => StudyError::Numerical(other.to_string()),
        }
    }
}

impl From<SimError> for StudyError {
    fn from(e: SimError) -> Self {
        match e {
            SimError::InvalidParameter { .. } | SimError::TooLarge { .. } => {
                StudyError::Input(e.to_string())
            }
            SimError::Spectra(s) => s.into(),
            other => StudyError::Numerical(other.to_string()),
        }
    }
}

impl From<SensitivityError> for StudyError {
    fn from(e: SensitivityError) -> Self {
        StudyError::Input(e.to_string())
    }
}

/// An optimiser error: bad settings and unusable checkpoints are input; failed evaluations
/// (whose message names the design) are numerical failures.
impl From<OptimError> for StudyError {
    fn from(e: OptimError) -> Self {
        match e {
            OptimError::CheckpointIo { .. }
            | OptimError::CheckpointFormat { .. }
            | OptimError::CheckpointMismatch(_)
            | OptimError::InvalidParameter { .. }
            | OptimError::InvalidBounds(_) => StudyError::Input(e.to_string()),
            other => StudyError::Numerical(other.to_string()),
        }
    }
}

/// The result of a study step.
pub type Result<T, E = StudyError> = std::result::Result<T, E>;
