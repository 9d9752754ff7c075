//! The run loop: initialisation, generations, terminations, observers and atomic JSON
//! checkpoints with bit-identical resume.

use crate::{
    Algorithm, GenerationSummary, Individual, Observer, OptimError, OptimRng, Problem,
    ProblemSignature, Termination, TerminationReason,
};
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const CHECKPOINT_FORMAT: &str = "hiirs-optim-checkpoint";
const CHECKPOINT_VERSION: u32 = 1;

/// The exact state of a ChaCha8 generator: key (seed), stream and word position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RngState {
    /// The 32-byte key.
    pub seed: [u8; 32],
    /// The stream number.
    pub stream: u64,
    /// The word position within the stream, as a decimal string (it is a `u128`).
    pub word_pos: String,
}

impl RngState {
    /// Captures a generator's state.
    pub fn capture(rng: &OptimRng) -> Self {
        Self {
            seed: rng.get_seed(),
            stream: rng.get_stream(),
            word_pos: rng.get_word_pos().to_string(),
        }
    }

    /// Rebuilds the generator.
    pub fn restore(&self) -> Result<OptimRng, OptimError> {
        let pos: u128 = self.word_pos.parse().map_err(|_| {
            OptimError::CheckpointMismatch(format!("bad RNG word position {}", self.word_pos))
        })?;
        let mut rng = OptimRng::from_seed(self.seed);
        rng.set_stream(self.stream);
        rng.set_word_pos(pos);
        Ok(rng)
    }
}

/// Everything a checkpoint holds: enough to continue a run bit-identically.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint<S> {
    /// Always `"hiirs-optim-checkpoint"`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// Algorithm name ([`Algorithm::name`]).
    pub algorithm: String,
    /// Algorithm settings as JSON.
    pub settings: serde_json::Value,
    /// The problem's signature.
    pub problem: ProblemSignature,
    /// The run's seed.
    pub seed: u64,
    /// The generator's state after the last completed generation.
    pub rng: RngState,
    /// Last completed generation.
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: usize,
    /// Wall time used so far, in seconds.
    pub elapsed_seconds: f64,
    /// Algorithm state (population etc.).
    pub state: S,
    /// One summary per generation so far.
    pub history: Vec<GenerationSummary>,
}

impl<S: serde::de::DeserializeOwned> Checkpoint<S> {
    /// Reads a checkpoint file.
    pub fn load(path: &Path) -> Result<Self, OptimError> {
        let text = fs::read_to_string(path).map_err(|source| OptimError::CheckpointIo {
            path: path.to_path_buf(),
            source,
        })?;
        serde_json::from_str(&text).map_err(|source| OptimError::CheckpointFormat {
            path: path.to_path_buf(),
            source,
        })
    }
}

impl<S: Serialize> Checkpoint<S> {
    /// Writes the checkpoint atomically: a temporary file in the same directory is written,
    /// flushed to disk (`fsync`) and renamed over `path`, so a crash leaves either the old or
    /// the new checkpoint, never a torn one.
    pub fn save(&self, path: &Path) -> Result<(), OptimError> {
        let io = |source| OptimError::CheckpointIo {
            path: path.to_path_buf(),
            source,
        };
        let text = serde_json::to_vec(self).map_err(|source| OptimError::CheckpointFormat {
            path: path.to_path_buf(),
            source,
        })?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "checkpoint".into());
        let tmp = dir.join(format!(".{name}.tmp"));
        {
            let mut file = fs::File::create(&tmp).map_err(io)?;
            file.write_all(&text).map_err(io)?;
            file.sync_all().map_err(io)?;
        }
        fs::rename(&tmp, path).map_err(io)?;
        // Make the rename durable; not every platform can open a directory, so ignore failure.
        if let Ok(d) = fs::File::open(&dir) {
            let _ = d.sync_all();
        }
        Ok(())
    }
}

/// The outcome of a run.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Final population.
    pub population: Vec<Individual>,
    /// Best solutions: the best individual (GA) or the first front (NSGA-II).
    pub best: Vec<Individual>,
    /// Generations made after the initial population.
    pub generations: usize,
    /// Evaluations made.
    pub evaluations: usize,
    /// One summary per generation, generation 0 first (including those before a resume).
    pub history: Vec<GenerationSummary>,
    /// Why the run stopped.
    pub reason: TerminationReason,
    /// The seed.
    pub seed: u64,
}

struct Progress<S> {
    state: S,
    rng: OptimRng,
    generation: usize,
    evaluations: usize,
    elapsed_before: Duration,
    history: Vec<GenerationSummary>,
}

/// Drives an [`Algorithm`] on a [`Problem`] (the argmin "executor" pattern): checks the
/// termination, calls observers after every generation and, when a checkpoint path is set,
/// saves the whole state after every generation.
///
/// ```
/// use hiirs_optim::{Executor, GaSettings, GeneticAlgorithm, Termination};
/// use hiirs_optim::test_problems::Rastrigin;
/// let problem = Rastrigin::new(2);
/// let ga = GeneticAlgorithm::new(GaSettings::default()).unwrap();
/// let result = Executor::new(&problem, ga, 1)
///     .termination(Termination::MaxGenerations(50))
///     .run()
///     .unwrap();
/// assert!(result.best[0].objectives[0] < 1.0);
/// ```
pub struct Executor<'a, P: Problem, A: Algorithm> {
    problem: &'a P,
    algorithm: A,
    seed: u64,
    termination: Termination,
    observers: Vec<&'a mut dyn Observer>,
    checkpoint_path: Option<PathBuf>,
    resumed: Option<Progress<A::State>>,
}

impl<'a, P: Problem, A: Algorithm> Executor<'a, P, A> {
    /// A fresh run with a seed. The default termination is 100 generations.
    pub fn new(problem: &'a P, algorithm: A, seed: u64) -> Self {
        Self {
            problem,
            algorithm,
            seed,
            termination: Termination::MaxGenerations(100),
            observers: Vec::new(),
            checkpoint_path: None,
            resumed: None,
        }
    }

    /// Continues the run saved at `path`, checkpointing to the same path.
    ///
    /// Refuses (with [`OptimError::CheckpointMismatch`]) a checkpoint of another algorithm,
    /// with other algorithm settings, or of a problem with another signature (numbers of
    /// variables, objectives and constraints, bounds compared bitwise). The termination is
    /// not part of the match: set it as for a fresh run; the history, counters and RNG carry
    /// on, so the run ends bit-identically to an uninterrupted one with the same seed.
    pub fn resume(
        problem: &'a P,
        algorithm: A,
        path: impl AsRef<Path>,
    ) -> Result<Self, OptimError> {
        let path = path.as_ref();
        let value: Checkpoint<serde_json::Value> = Checkpoint::load(path)?;
        if value.format != CHECKPOINT_FORMAT || value.version != CHECKPOINT_VERSION {
            return Err(OptimError::CheckpointMismatch(format!(
                "{} is format {:?} version {}, expected {CHECKPOINT_FORMAT:?} version {CHECKPOINT_VERSION}",
                path.display(),
                value.format,
                value.version
            )));
        }
        if value.algorithm != algorithm.name() {
            return Err(OptimError::CheckpointMismatch(format!(
                "checkpoint is for algorithm {:?}, resuming with {:?}",
                value.algorithm,
                algorithm.name()
            )));
        }
        let settings = settings_json(&algorithm)?;
        if value.settings != settings {
            return Err(OptimError::CheckpointMismatch(format!(
                "algorithm settings differ: checkpoint {}, now {}",
                value.settings, settings
            )));
        }
        if let Some(diff) = value.problem.difference(&problem.signature()) {
            return Err(OptimError::CheckpointMismatch(format!(
                "problem signature differs (checkpoint vs now): {diff}"
            )));
        }
        let state: A::State =
            serde_json::from_value(value.state).map_err(|source| OptimError::CheckpointFormat {
                path: path.to_path_buf(),
                source,
            })?;
        let rng = value.rng.restore()?;
        Ok(Self {
            problem,
            algorithm,
            seed: value.seed,
            termination: Termination::MaxGenerations(100),
            observers: Vec::new(),
            checkpoint_path: Some(path.to_path_buf()),
            resumed: Some(Progress {
                state,
                rng,
                generation: value.generation,
                evaluations: value.evaluations,
                elapsed_before: Duration::from_secs_f64(value.elapsed_seconds.max(0.0)),
                history: value.history,
            }),
        })
    }

    /// Sets the termination criterion.
    pub fn termination(mut self, termination: Termination) -> Self {
        self.termination = termination;
        self
    }

    /// Saves a checkpoint to `path` after every generation.
    pub fn checkpoint(mut self, path: impl Into<PathBuf>) -> Self {
        self.checkpoint_path = Some(path.into());
        self
    }

    /// Adds an observer, called after every generation.
    pub fn observer(mut self, observer: &'a mut dyn Observer) -> Self {
        self.observers.push(observer);
        self
    }

    /// Runs until the termination holds.
    pub fn run(mut self) -> Result<RunResult, OptimError> {
        self.termination.validate()?;
        let bounds = self.problem.bounds();
        check_bounds(&bounds)?;
        let start = Instant::now();
        let mut progress = match self.resumed.take() {
            Some(p) => p,
            None => {
                let mut rng = OptimRng::seed_from_u64(self.seed);
                let (state, evaluations) =
                    self.algorithm.initialize(self.problem, &bounds, &mut rng)?;
                let mut p = Progress {
                    state,
                    rng,
                    generation: 0,
                    evaluations,
                    elapsed_before: Duration::ZERO,
                    history: Vec::new(),
                };
                self.record(&mut p, start)?;
                p
            }
        };
        let reason = loop {
            let elapsed = progress.elapsed_before + start.elapsed();
            if let Some(reason) = self.termination.check(
                progress.generation,
                progress.evaluations,
                elapsed,
                &progress.history,
            ) {
                break reason;
            }
            let evaluations = self.algorithm.step(
                self.problem,
                &bounds,
                &mut progress.state,
                &mut progress.rng,
            )?;
            progress.generation += 1;
            progress.evaluations += evaluations;
            self.record(&mut progress, start)?;
        };
        Ok(RunResult {
            population: self.algorithm.population(&progress.state).to_vec(),
            best: self.algorithm.best(&progress.state),
            generations: progress.generation,
            evaluations: progress.evaluations,
            history: progress.history,
            reason,
            seed: self.seed,
        })
    }

    fn record(&mut self, p: &mut Progress<A::State>, start: Instant) -> Result<(), OptimError> {
        let mut summary = self.algorithm.summarize(&p.state);
        summary.generation = p.generation;
        summary.evaluations = p.evaluations;
        p.history.push(summary.clone());
        let population = self.algorithm.population(&p.state);
        for o in self.observers.iter_mut() {
            o.observe(&summary, population);
        }
        if let Some(path) = &self.checkpoint_path {
            let checkpoint = Checkpoint {
                format: CHECKPOINT_FORMAT.to_string(),
                version: CHECKPOINT_VERSION,
                algorithm: self.algorithm.name().to_string(),
                settings: settings_json(&self.algorithm)?,
                problem: self.problem.signature(),
                seed: self.seed,
                rng: RngState::capture(&p.rng),
                generation: p.generation,
                evaluations: p.evaluations,
                elapsed_seconds: (p.elapsed_before + start.elapsed()).as_secs_f64(),
                state: &p.state,
                history: p.history.clone(),
            };
            checkpoint.save(path)?;
        }
        Ok(())
    }
}

fn check_bounds(bounds: &crate::Bounds) -> Result<(), OptimError> {
    // Bounds are validated at construction; re-check in case a problem built them by hand.
    crate::Bounds::new(bounds.lower().to_vec(), bounds.upper().to_vec()).map(|_| ())
}

fn settings_json<A: Algorithm>(algorithm: &A) -> Result<serde_json::Value, OptimError> {
    serde_json::to_value(algorithm.settings()).map_err(|source| OptimError::CheckpointFormat {
        path: PathBuf::new(),
        source,
    })
}
