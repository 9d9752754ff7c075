//! Observers: called by the [`Executor`](crate::Executor) after every generation, for progress
//! bars and history recording.

use crate::Individual;
use serde::{Deserialize, Serialize};

/// What happened in one generation; recorded in the run history and the checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenerationSummary {
    /// Generation number; 0 is the evaluated initial population.
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: usize,
    /// Population size.
    pub population_size: usize,
    /// Number of feasible individuals in the population.
    pub feasible_count: usize,
    /// Size of the best (first, feasible) front; 1 for a single-objective GA with a feasible
    /// solution, 0 when nothing is feasible.
    pub front_size: usize,
    /// Best objective values: the best feasible solution's objectives (GA) or the ideal point
    /// of the feasible first front (NSGA-II); `None` when nothing is feasible.
    pub best_objectives: Option<Vec<f64>>,
    /// Smallest total constraint violation in the population.
    pub min_violation: f64,
    /// Hypervolume of the feasible first front (NSGA-II with at most 4 objectives).
    pub hypervolume: Option<f64>,
    /// The scalar the stall termination watches, smaller is better: the best objective (GA)
    /// or minus the hypervolume (NSGA-II). `None` when unavailable.
    pub progress: Option<f64>,
}

/// Called after every generation (including generation 0, the initial population).
pub trait Observer {
    /// Receives the generation's summary and the current population.
    fn observe(&mut self, summary: &GenerationSummary, population: &[Individual]);
}

impl<F: FnMut(&GenerationSummary, &[Individual])> Observer for F {
    fn observe(&mut self, summary: &GenerationSummary, population: &[Individual]) {
        self(summary, population)
    }
}

/// Built-in observer that records every generation's summary.
#[derive(Debug, Clone, Default)]
pub struct HistoryRecorder {
    /// Summaries in the order received.
    pub history: Vec<GenerationSummary>,
}

impl HistoryRecorder {
    /// An empty recorder.
    pub fn new() -> Self {
        Self::default()
    }
}

impl Observer for HistoryRecorder {
    fn observe(&mut self, summary: &GenerationSummary, _population: &[Individual]) {
        self.history.push(summary.clone());
    }
}
