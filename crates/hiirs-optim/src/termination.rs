//! Termination criteria, combinable with [`Termination::AnyOf`].

use crate::{GenerationSummary, OptimError};
use serde::{Deserialize, Serialize};
use std::time::Duration;

/// When a run stops. Criteria are checked after every generation (and before the first
/// offspring generation); a run stops as soon as one holds.
#[derive(Debug, Clone, PartialEq)]
pub enum Termination {
    /// Stop once this many generations after the initial population have been made.
    MaxGenerations(usize),
    /// Stop once at least this many evaluations have been made (checked between generations,
    /// so the count may exceed it by less than one generation).
    MaxEvaluations(usize),
    /// Stop once this much wall time has elapsed, including time before a resume.
    WallTime(Duration),
    /// Stop when the progress value (best objective for the GA, minus the hypervolume for
    /// NSGA-II, see [`GenerationSummary::progress`]) has not improved by more than `tolerance`
    /// over the last `generations` generations, compared with the best value before them.
    Stall {
        /// Window length `k` in generations (at least 1).
        generations: usize,
        /// Improvement that counts (absolute, at least 0).
        tolerance: f64,
    },
    /// Stop when any of these holds.
    AnyOf(Vec<Termination>),
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum TerminationReason {
    /// The generation limit was reached.
    MaxGenerations,
    /// The evaluation budget was used.
    MaxEvaluations,
    /// The wall-time limit passed.
    WallTime,
    /// Progress stalled.
    Stall,
}

impl Termination {
    /// Both criteria combined: stop when either holds.
    pub fn or(self, other: Termination) -> Termination {
        match self {
            Termination::AnyOf(mut v) => {
                v.push(other);
                Termination::AnyOf(v)
            }
            t => Termination::AnyOf(vec![t, other]),
        }
    }

    /// The generation limit this criterion implies, if any: the smallest
    /// [`MaxGenerations`](Termination::MaxGenerations) of an [`AnyOf`](Termination::AnyOf).
    pub fn max_generations(&self) -> Option<usize> {
        match self {
            Termination::MaxGenerations(g) => Some(*g),
            Termination::AnyOf(v) => v.iter().filter_map(Termination::max_generations).min(),
            _ => None,
        }
    }

    /// Checks parameter ranges.
    pub fn validate(&self) -> Result<(), OptimError> {
        match self {
            Termination::Stall {
                generations,
                tolerance,
            } => {
                if *generations == 0 {
                    return Err(OptimError::InvalidParameter {
                        name: "stall.generations",
                        reason: "must be at least 1".into(),
                    });
                }
                if tolerance.is_nan() || *tolerance < 0.0 {
                    return Err(OptimError::InvalidParameter {
                        name: "stall.tolerance",
                        reason: format!("must be >= 0, got {tolerance}"),
                    });
                }
                Ok(())
            }
            Termination::AnyOf(v) => v.iter().try_for_each(Termination::validate),
            _ => Ok(()),
        }
    }

    /// Whether the run should stop given the generation, evaluation count, elapsed time and
    /// history so far (one summary per generation, generation 0 first).
    pub fn check(
        &self,
        generation: usize,
        evaluations: usize,
        elapsed: Duration,
        history: &[GenerationSummary],
    ) -> Option<TerminationReason> {
        match self {
            Termination::MaxGenerations(n) => {
                (generation >= *n).then_some(TerminationReason::MaxGenerations)
            }
            Termination::MaxEvaluations(n) => {
                (evaluations >= *n).then_some(TerminationReason::MaxEvaluations)
            }
            Termination::WallTime(t) => (elapsed >= *t).then_some(TerminationReason::WallTime),
            Termination::Stall {
                generations,
                tolerance,
            } => stalled(history, *generations, *tolerance).then_some(TerminationReason::Stall),
            Termination::AnyOf(v) => v
                .iter()
                .find_map(|t| t.check(generation, evaluations, elapsed, history)),
        }
    }
}

fn stalled(history: &[GenerationSummary], window: usize, tolerance: f64) -> bool {
    if window == 0 || history.len() <= window {
        return false;
    }
    let split = history.len() - window;
    let best = |s: &[GenerationSummary]| {
        s.iter()
            .filter_map(|h| h.progress)
            .fold(f64::INFINITY, f64::min)
    };
    let before = best(&history[..split]);
    if !before.is_finite() {
        return false;
    }
    let recent = best(&history[split..]);
    recent >= before - tolerance
}
