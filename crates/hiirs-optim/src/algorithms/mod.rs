//! Algorithms: each is a bundle of operators behind the [`Algorithm`] trait, driven by the
//! [`Executor`](crate::Executor).

mod ga;
mod nsga2;

pub use ga::{GaSettings, GaState, GeneticAlgorithm};
pub use nsga2::{Nsga2, Nsga2Settings, Nsga2State};

use crate::{
    Bounds, GenerationSummary, Individual, OptimError, OptimRng, Problem, ProblemSignature,
};
use serde::de::DeserializeOwned;
use serde::Serialize;

/// A population-based algorithm. The [`Executor`](crate::Executor) calls
/// [`initialize`](Algorithm::initialize) once, then [`step`](Algorithm::step) per generation;
/// the algorithm keeps everything it needs in its serialisable `State` so that a run can be
/// checkpointed and resumed bit-identically. All random numbers must come from `rng` on the
/// calling thread (evaluation may run in parallel).
pub trait Algorithm {
    /// Parameters; a checkpoint refuses to resume with different ones.
    type Settings: Serialize + DeserializeOwned + Clone + PartialEq + std::fmt::Debug;
    /// Everything that changes during a run, apart from RNG, counters and history.
    type State: Serialize + DeserializeOwned + Clone + std::fmt::Debug;

    /// Short name recorded in checkpoints (e.g. `"nsga2"`).
    fn name(&self) -> &'static str;

    /// The parameters.
    fn settings(&self) -> &Self::Settings;

    /// Creates and evaluates the initial population. Returns the state and the number of
    /// evaluations made.
    fn initialize<P: Problem>(
        &self,
        problem: &P,
        bounds: &Bounds,
        rng: &mut OptimRng,
    ) -> Result<(Self::State, usize), OptimError>;

    /// Makes one generation. Returns the number of evaluations made.
    fn step<P: Problem>(
        &self,
        problem: &P,
        bounds: &Bounds,
        state: &mut Self::State,
        rng: &mut OptimRng,
    ) -> Result<usize, OptimError>;

    /// The current population.
    fn population<'s>(&self, state: &'s Self::State) -> &'s [Individual];

    /// The best solutions: the best individual (GA) or the first front (NSGA-II).
    fn best(&self, state: &Self::State) -> Vec<Individual>;

    /// Summary of the current generation (the executor fills `generation` and `evaluations`).
    fn summarize(&self, state: &Self::State) -> GenerationSummary;

    /// The population size the settings ask for, when fixed: a resumed checkpoint must hold
    /// exactly this many members, and the executor estimates memory from it.
    fn population_size(&self) -> Option<usize> {
        None
    }

    /// The evaluations made once `generation` generations follow the initial population,
    /// when that is a fixed count (`None` skips the check of a checkpoint's counters).
    fn evaluations_after(&self, generation: usize) -> Option<usize> {
        let _ = generation;
        None
    }

    /// Checks a state read from a checkpoint against the problem: by default the shapes of
    /// the population ([`check_population`](crate::verify::check_population)); algorithms
    /// with more state (ranks, crowding) check it too. Runs before any generation, so that a
    /// malformed checkpoint is an error and never a panic.
    fn check_state(
        &self,
        state: &Self::State,
        problem: &ProblemSignature,
    ) -> Result<(), OptimError> {
        crate::verify::check_population(self.population(state), self.population_size(), problem)
    }
}

/// `N` initial evaluations plus `N` per generation, as both GA and NSGA-II make.
pub(crate) fn generational_evaluations(n: usize, generation: usize) -> Option<usize> {
    generation.checked_add(1)?.checked_mul(n)
}

/// Offspring by tournament selection, SBX and polynomial mutation. `winners` holds selected
/// parent indices, consumed in pairs; the result has exactly `count` designs.
pub(crate) fn make_offspring(
    population: &[Individual],
    winners: &[usize],
    count: usize,
    crossover: &crate::operators::SimulatedBinaryCrossover,
    mutation: &crate::operators::PolynomialMutation,
    bounds: &Bounds,
    rng: &mut OptimRng,
) -> Vec<Vec<f64>> {
    let mut designs = Vec::with_capacity(count + 1);
    for pair in winners.chunks(2) {
        if designs.len() >= count {
            break;
        }
        let p1 = &population[pair[0]].x;
        let p2 = &population[*pair.get(1).unwrap_or(&pair[0])].x;
        let (mut c1, mut c2) = crossover.cross(p1, p2, bounds, rng);
        mutation.mutate(&mut c1, bounds, rng);
        mutation.mutate(&mut c2, bounds, rng);
        designs.push(c1);
        designs.push(c2);
    }
    designs.truncate(count);
    designs
}

pub(crate) fn check_population_size(n: usize) -> Result<(), OptimError> {
    if n < 2 {
        return Err(OptimError::InvalidParameter {
            name: "population_size",
            reason: format!("must be at least 2, got {n}"),
        });
    }
    Ok(())
}
