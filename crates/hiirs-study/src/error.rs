//! The one error of a study: bad input (a key, a value, a file, a setting) or a failure
//! during the run (numerical, or reading/writing a file). The errors of the crates below
//! (config, spectra, simulation, sensitivity, optimiser) are carried as they are, so that
//! their fields stay readable; [`StudyError::kind`] says which of the three a failure is.

use std::sync::Arc;

use hiirs_config::ConfigError;
use hiirs_files::FileError;
use hiirs_model::UnknownSuspension;
use hiirs_optim::OptimError;
use hiirs_sensitivity::SensitivityError;
use hiirs_sim::SimError;
use hiirs_spectra::SpectraError;
use thiserror::Error;

/// A study's failure; renders as one line.
#[derive(Debug, Clone, Error)]
pub enum StudyError {
    /// Bad user input the study itself finds: a key, a value, a setting, a file's content.
    #[error("{0}")]
    Input(String),
    /// A failure during the run the study itself reports: a design that does not evaluate,
    /// an analysis that fails, a missing result, an empty front.
    #[error("{0}")]
    Numerical(String),
    /// A file could not be read or written.
    #[error("{0}")]
    Io(String),
    /// A file that is not usable as given (input) or failed while read or written (I/O).
    #[error(transparent)]
    File(#[from] FileError),
    /// A text that names none of the three suspensions (always bad input).
    #[error(transparent)]
    UnknownSuspension(#[from] UnknownSuspension),
    /// A configuration that cannot be read or is not valid (always bad input).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A road, band or linear evaluation that could not be set up or did not succeed.
    #[error(transparent)]
    Spectra(#[from] SpectraError),
    /// A time-domain simulation that could not be set up or did not finish.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A parameter space or sampling plan that is not valid (always bad input).
    #[error(transparent)]
    Sensitivity(#[from] SensitivityError),
    /// An optimiser's failure (shared, so that the error stays cheap to clone).
    #[error(transparent)]
    Optim(Arc<OptimError>),
    /// Another study error with what was being done when it happened.
    #[error("{context}: {source}")]
    Context {
        /// What was being done (`column 'suspension'`, `design 3`).
        context: String,
        /// The error itself.
        source: Box<StudyError>,
    },
}

/// The three kinds of study failure a front end tells apart: an exit code, an HTTP status
/// or a Python exception class is chosen by the kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// Bad user input: a key, a value, a setting, a file's content, an unusable checkpoint.
    Input,
    /// A numerical failure during the run: the model, the integration, an optimiser.
    Numerical,
    /// A file could not be read or written.
    Io,
}

impl StudyError {
    /// Which kind of failure this is. Among the errors of the crates below, invalid
    /// parameters, simulations too large to run, bad optimiser settings and unusable
    /// checkpoints are input; everything else that fails during the run is numerical.
    pub fn kind(&self) -> ErrorKind {
        match self {
            StudyError::Input(_)
            | StudyError::UnknownSuspension(_)
            | StudyError::Config(_)
            | StudyError::Sensitivity(_) => ErrorKind::Input,
            StudyError::Numerical(_) => ErrorKind::Numerical,
            StudyError::Io(_) => ErrorKind::Io,
            StudyError::File(e) if e.is_input() => ErrorKind::Input,
            StudyError::File(_) => ErrorKind::Io,
            StudyError::Spectra(e) => spectra_kind(e),
            StudyError::Sim(e) => sim_kind(e),
            StudyError::Optim(e) => optim_kind(e),
            StudyError::Context { source, .. } => source.kind(),
        }
    }

    /// Whether this is bad input (as opposed to a failure during the run).
    pub fn is_input(&self) -> bool {
        self.kind() == ErrorKind::Input
    }

    /// The same error with `context: ` before its message.
    pub fn context(self, context: &str) -> Self {
        StudyError::Context {
            context: context.to_string(),
            source: Box::new(self),
        }
    }
}

fn spectra_kind(e: &SpectraError) -> ErrorKind {
    match e {
        SpectraError::InvalidParameter { .. }
        | SpectraError::AboveTyreEnvelope { .. }
        | SpectraError::AsymmetricCar => ErrorKind::Input,
        _ => ErrorKind::Numerical,
    }
}

fn sim_kind(e: &SimError) -> ErrorKind {
    match e {
        SimError::InvalidParameter { .. } | SimError::TooLarge { .. } => ErrorKind::Input,
        SimError::Spectra(s) => spectra_kind(s),
        _ => ErrorKind::Numerical,
    }
}

/// Bad settings, unusable checkpoints and checkpoint paths that are no place to write are
/// input; a checkpoint write that fails part way (a full disk) is I/O; failed evaluations
/// (whose message names the design) are numerical failures.
fn optim_kind(e: &OptimError) -> ErrorKind {
    match e {
        OptimError::CheckpointWrite(f) if f.is_input() => ErrorKind::Input,
        OptimError::CheckpointWrite(_) => ErrorKind::Io,
        OptimError::CheckpointIo { .. }
        | OptimError::CheckpointFormat { .. }
        | OptimError::CheckpointMismatch(_)
        | OptimError::InvalidParameter { .. }
        | OptimError::InvalidBounds(_) => ErrorKind::Input,
        _ => ErrorKind::Numerical,
    }
}

impl From<OptimError> for StudyError {
    fn from(e: OptimError) -> Self {
        StudyError::Optim(Arc::new(e))
    }
}

/// The result of a study step.
pub type Result<T, E = StudyError> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn context_keeps_the_kind_and_prefixes_the_message() {
        let e = StudyError::from(SimError::NonFinite { time: 1.5 }).context("design 3");
        assert_eq!(e.kind(), ErrorKind::Numerical);
        assert_eq!(
            e.to_string(),
            "design 3: the state became non-finite at t = 1.5 s"
        );
        let e = StudyError::Io("cannot write x".into())
            .context("a")
            .context("b");
        assert_eq!(
            (e.kind(), e.to_string()),
            (ErrorKind::Io, "b: a: cannot write x".into())
        );
    }

    #[test]
    fn invalid_parameters_below_are_input() {
        let spectra = SpectraError::InvalidParameter {
            name: "road.speed",
            value: -1.0,
            expected: "> 0",
        };
        assert!(StudyError::from(SimError::Spectra(spectra.clone())).is_input());
        assert!(StudyError::from(spectra).is_input());
        assert!(StudyError::from(OptimError::CheckpointMismatch("x".into())).is_input());
        assert!(!StudyError::from(OptimError::InvalidInput("x".into())).is_input());
        assert!(!StudyError::from(SpectraError::NonFinite { what: "J1" }).is_input());
    }

    #[test]
    fn a_checkpoint_refused_is_input_and_one_that_fails_while_written_is_io() {
        let refused = OptimError::CheckpointWrite(FileError::Input("cannot write x".into()));
        assert_eq!(StudyError::from(refused).kind(), ErrorKind::Input);
        let full = OptimError::CheckpointWrite(FileError::Io("cannot write x: full".into()));
        assert_eq!(StudyError::from(full).kind(), ErrorKind::Io);
    }
}
