use super::{check_population_size, make_offspring, Algorithm};
use crate::dominance::feasibility_order;
use crate::operators::{
    binary_tournament, random_designs, PolynomialMutation, SimulatedBinaryCrossover,
};
use crate::{
    evaluate_designs, Bounds, GenerationSummary, Individual, OptimError, OptimRng, Problem,
};
use serde::{Deserialize, Serialize};

/// Parameters of [`GeneticAlgorithm`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaSettings {
    /// Population size `N` (at least 2; odd sizes are fine).
    pub population_size: usize,
    /// Number `k` of best parents that compete with the `N` offspring for the `N` places of the
    /// next generation (`0` = generational replacement, `N` = (μ+λ) truncation).
    pub elites: usize,
    /// SBX crossover.
    pub crossover: SimulatedBinaryCrossover,
    /// Polynomial mutation.
    pub mutation: PolynomialMutation,
}

impl Default for GaSettings {
    fn default() -> Self {
        Self {
            population_size: 100,
            elites: 2,
            crossover: SimulatedBinaryCrossover::default(),
            mutation: PolynomialMutation::default(),
        }
    }
}

/// A real-coded genetic algorithm for one objective (Deb 2000, "An efficient constraint
/// handling method for genetic algorithms", CMAME 186):
///
/// * binary tournament selection with Deb's feasibility rules ([`feasibility_order`]);
/// * SBX crossover (Deb & Agrawal 1995) and polynomial mutation (Deb & Goyal 1996), bounded;
/// * elitism: the `elites` best parents compete with the offspring for the next population,
///   which is the best `N` of both by the feasibility rules.
///
/// The population in the state is kept sorted best first.
#[derive(Debug, Clone)]
pub struct GeneticAlgorithm {
    settings: GaSettings,
}

/// State of a [`GeneticAlgorithm`] run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GaState {
    /// Population, best first by the feasibility rules.
    pub population: Vec<Individual>,
}

impl GeneticAlgorithm {
    /// A GA with validated settings.
    pub fn new(settings: GaSettings) -> Result<Self, OptimError> {
        check_population_size(settings.population_size)?;
        if settings.elites > settings.population_size {
            return Err(OptimError::InvalidParameter {
                name: "elites",
                reason: format!(
                    "{} exceeds the population size {}",
                    settings.elites, settings.population_size
                ),
            });
        }
        settings.crossover.validate()?;
        settings.mutation.validate()?;
        Ok(Self { settings })
    }
}

fn sort_best_first(population: &mut [Individual]) {
    population.sort_by(feasibility_order);
}

impl Algorithm for GeneticAlgorithm {
    type Settings = GaSettings;
    type State = GaState;

    fn name(&self) -> &'static str {
        "ga"
    }

    fn settings(&self) -> &GaSettings {
        &self.settings
    }

    fn initialize<P: Problem>(
        &self,
        problem: &P,
        bounds: &Bounds,
        rng: &mut OptimRng,
    ) -> Result<(GaState, usize), OptimError> {
        if problem.num_objectives() != 1 {
            return Err(OptimError::InvalidInput(format!(
                "the GA minimises one objective, the problem has {}",
                problem.num_objectives()
            )));
        }
        let n = self.settings.population_size;
        let mut population = evaluate_designs(problem, random_designs(bounds, n, rng))?;
        sort_best_first(&mut population);
        Ok((GaState { population }, n))
    }

    fn step<P: Problem>(
        &self,
        problem: &P,
        bounds: &Bounds,
        state: &mut GaState,
        rng: &mut OptimRng,
    ) -> Result<usize, OptimError> {
        let n = self.settings.population_size;
        let pop = &state.population;
        let winners = binary_tournament(pop.len(), n + n % 2, rng, |a, b| {
            feasibility_order(&pop[a], &pop[b])
        });
        let designs = make_offspring(
            pop,
            &winners,
            n,
            &self.settings.crossover,
            &self.settings.mutation,
            bounds,
            rng,
        );
        let offspring = evaluate_designs(problem, designs)?;
        let mut next: Vec<Individual> = state.population[..self.settings.elites].to_vec();
        next.extend(offspring);
        // Stable sort: at equal fitness elites (first) are preferred.
        sort_best_first(&mut next);
        next.truncate(n);
        state.population = next;
        Ok(n)
    }

    fn population<'s>(&self, state: &'s GaState) -> &'s [Individual] {
        &state.population
    }

    fn best(&self, state: &GaState) -> Vec<Individual> {
        state.population.first().cloned().into_iter().collect()
    }

    fn summarize(&self, state: &GaState) -> GenerationSummary {
        let pop = &state.population;
        let best = pop.first().filter(|b| b.is_feasible());
        GenerationSummary {
            generation: 0,
            evaluations: 0,
            population_size: pop.len(),
            feasible_count: pop.iter().filter(|i| i.is_feasible()).count(),
            front_size: usize::from(best.is_some()),
            best_objectives: best.map(|b| b.objectives.clone()),
            min_violation: pop
                .iter()
                .map(|i| i.violation)
                .fold(f64::INFINITY, f64::min),
            hypervolume: None,
            progress: best.map(|b| b.objectives[0]),
        }
    }

    fn population_size(&self) -> Option<usize> {
        Some(self.settings.population_size)
    }

    fn evaluations_after(&self, generation: usize) -> Option<usize> {
        super::generational_evaluations(self.settings.population_size, generation)
    }
}
