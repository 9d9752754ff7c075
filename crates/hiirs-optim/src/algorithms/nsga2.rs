use super::{check_population_size, make_offspring, Algorithm};
use crate::indicators::hypervolume;
use crate::operators::{
    binary_tournament, random_designs, PolynomialMutation, SimulatedBinaryCrossover,
};
use crate::survival::{fast_non_dominated_sort, rank_and_crowding_survival, ranks_from_fronts};
use crate::{
    evaluate_designs, Bounds, GenerationSummary, Individual, OptimError, OptimRng, Problem,
    ProblemSignature,
};
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// Largest number of objectives for which the per-generation hypervolume is computed.
const MAX_HYPERVOLUME_OBJECTIVES: usize = 4;

/// Parameters of [`Nsga2`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Nsga2Settings {
    /// Population size `N` (at least 2; odd sizes are fine).
    pub population_size: usize,
    /// SBX crossover (`p_c = 0.9`, `eta_c = 20` in Deb et al. 2002).
    pub crossover: SimulatedBinaryCrossover,
    /// Polynomial mutation (`p_m = 1/n`, `eta_m = 20` in Deb et al. 2002).
    pub mutation: PolynomialMutation,
    /// Reference point of the hypervolume reported each generation (and watched by the stall
    /// termination). `None`: the nadir of the initial population plus 10 % of its range.
    pub hypervolume_reference: Option<Vec<f64>>,
}

impl Default for Nsga2Settings {
    fn default() -> Self {
        Self {
            population_size: 100,
            crossover: SimulatedBinaryCrossover::default(),
            mutation: PolynomialMutation::default(),
            hypervolume_reference: None,
        }
    }
}

/// NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002, "A fast and elitist multiobjective genetic
/// algorithm: NSGA-II", IEEE TEC 6(2)):
///
/// * fast non-dominated sorting under constrained domination and crowding distance
///   ([`crate::survival`]);
/// * parents chosen by binary tournament with the crowded-comparison operator `≺_n` (lower
///   rank wins, then larger crowding distance);
/// * SBX crossover and polynomial mutation;
/// * (μ+λ) survival of the merged parents and offspring by rank and crowding.
#[derive(Debug, Clone)]
pub struct Nsga2 {
    settings: Nsga2Settings,
}

/// State of an [`Nsga2`] run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Nsga2State {
    /// Current population.
    pub population: Vec<Individual>,
    /// Non-domination rank of each member (0 = first front).
    pub rank: Vec<usize>,
    /// Crowding distance of each member, computed on its front of the merged population.
    #[serde(with = "crate::serde_f64::vec_ext")]
    pub crowding: Vec<f64>,
    /// Reference point of the reported hypervolume.
    pub hypervolume_reference: Option<Vec<f64>>,
}

impl Nsga2 {
    /// NSGA-II with validated settings.
    pub fn new(settings: Nsga2Settings) -> Result<Self, OptimError> {
        check_population_size(settings.population_size)?;
        settings.crossover.validate()?;
        settings.mutation.validate()?;
        if let Some(r) = &settings.hypervolume_reference {
            if r.is_empty() || r.iter().any(|v| !v.is_finite()) {
                return Err(OptimError::InvalidParameter {
                    name: "hypervolume_reference",
                    reason: format!("must be non-empty and finite, got {r:?}"),
                });
            }
        }
        Ok(Self { settings })
    }

    fn survive(merged: Vec<Individual>, n: usize, state_reference: Option<Vec<f64>>) -> Nsga2State {
        let sel = rank_and_crowding_survival(&merged, n);
        let mut slots: Vec<Option<Individual>> = merged.into_iter().map(Some).collect();
        let population = sel
            .indices
            .iter()
            .map(|&i| slots[i].take().expect("survivor chosen once"))
            .collect();
        Nsga2State {
            population,
            rank: sel.rank,
            crowding: sel.crowding,
            hypervolume_reference: state_reference,
        }
    }
}

/// First-front feasible members of a state.
fn front(state: &Nsga2State) -> Vec<&Individual> {
    state
        .population
        .iter()
        .zip(&state.rank)
        .filter(|(i, &r)| r == 0 && i.is_feasible())
        .map(|(i, _)| i)
        .collect()
}

impl Algorithm for Nsga2 {
    type Settings = Nsga2Settings;
    type State = Nsga2State;

    fn name(&self) -> &'static str {
        "nsga2"
    }

    fn settings(&self) -> &Nsga2Settings {
        &self.settings
    }

    fn initialize<P: Problem>(
        &self,
        problem: &P,
        bounds: &Bounds,
        rng: &mut OptimRng,
    ) -> Result<(Nsga2State, usize), OptimError> {
        let m = problem.num_objectives();
        if m == 0 {
            return Err(OptimError::InvalidInput(
                "the problem has no objectives".into(),
            ));
        }
        if let Some(r) = &self.settings.hypervolume_reference {
            if r.len() != m {
                return Err(OptimError::InvalidParameter {
                    name: "hypervolume_reference",
                    reason: format!("has {} values, the problem has {m} objectives", r.len()),
                });
            }
        }
        let n = self.settings.population_size;
        let population = evaluate_designs(problem, random_designs(bounds, n, rng))?;
        let reference = match &self.settings.hypervolume_reference {
            Some(r) => Some(r.clone()),
            None if m <= MAX_HYPERVOLUME_OBJECTIVES => Some(
                (0..m)
                    .map(|j| {
                        let (lo, hi) = population
                            .iter()
                            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| {
                                (lo.min(i.objectives[j]), hi.max(i.objectives[j]))
                            });
                        hi + 0.1 * (hi - lo).max(1e-12 * hi.abs().max(1.0))
                    })
                    .collect(),
            ),
            None => None,
        };
        Ok((Self::survive(population, n, reference), n))
    }

    fn step<P: Problem>(
        &self,
        problem: &P,
        bounds: &Bounds,
        state: &mut Nsga2State,
        rng: &mut OptimRng,
    ) -> Result<usize, OptimError> {
        let n = self.settings.population_size;
        let (rank, crowding) = (&state.rank, &state.crowding);
        // Crowded-comparison operator (Deb et al. 2002, §III-B).
        let winners = binary_tournament(state.population.len(), n + n % 2, rng, |a, b| {
            rank[a].cmp(&rank[b]).then_with(|| {
                crowding[b]
                    .partial_cmp(&crowding[a])
                    .unwrap_or(Ordering::Equal)
            })
        });
        let designs = make_offspring(
            &state.population,
            &winners,
            n,
            &self.settings.crossover,
            &self.settings.mutation,
            bounds,
            rng,
        );
        let offspring = evaluate_designs(problem, designs)?;
        let mut merged = std::mem::take(&mut state.population);
        merged.extend(offspring);
        let reference = state.hypervolume_reference.take();
        *state = Self::survive(merged, n, reference);
        Ok(n)
    }

    fn population<'s>(&self, state: &'s Nsga2State) -> &'s [Individual] {
        &state.population
    }

    fn best(&self, state: &Nsga2State) -> Vec<Individual> {
        let f = front(state);
        if !f.is_empty() {
            return f.into_iter().cloned().collect();
        }
        // Nothing feasible: the first front under constrained domination (least violation).
        state
            .population
            .iter()
            .zip(&state.rank)
            .filter(|(_, &r)| r == 0)
            .map(|(i, _)| i.clone())
            .collect()
    }

    fn summarize(&self, state: &Nsga2State) -> GenerationSummary {
        let pop = &state.population;
        let f = front(state);
        let best_objectives = (!f.is_empty()).then(|| {
            let m = f[0].objectives.len();
            (0..m)
                .map(|j| {
                    f.iter()
                        .map(|i| i.objectives[j])
                        .fold(f64::INFINITY, f64::min)
                })
                .collect()
        });
        let hv = state.hypervolume_reference.as_ref().and_then(|r| {
            if f.is_empty() {
                return None;
            }
            let pts: Vec<Vec<f64>> = f.iter().map(|i| i.objectives.clone()).collect();
            hypervolume(&pts, r).ok()
        });
        GenerationSummary {
            generation: 0,
            evaluations: 0,
            population_size: pop.len(),
            feasible_count: pop.iter().filter(|i| i.is_feasible()).count(),
            front_size: f.len(),
            best_objectives,
            min_violation: pop
                .iter()
                .map(|i| i.violation)
                .fold(f64::INFINITY, f64::min),
            hypervolume: hv,
            progress: hv.map(|h| -h),
        }
    }

    fn population_size(&self) -> Option<usize> {
        Some(self.settings.population_size)
    }

    fn evaluations_after(&self, generation: usize) -> Option<usize> {
        super::generational_evaluations(self.settings.population_size, generation)
    }

    fn check_state(
        &self,
        state: &Nsga2State,
        problem: &ProblemSignature,
    ) -> Result<(), OptimError> {
        crate::verify::check_population(&state.population, self.population_size(), problem)?;
        let n = state.population.len();
        let bad = |what: String| Err(OptimError::CheckpointMismatch(what));
        if state.rank.len() != n || state.crowding.len() != n {
            return bad(format!(
                "the stored population has {n} members but {} ranks and {} crowding distances",
                state.rank.len(),
                state.crowding.len()
            ));
        }
        if state.crowding.iter().any(|c| c.is_nan() || *c < 0.0) {
            return bad("a stored crowding distance is negative or not a number".into());
        }
        // The survivors' ranks are their ranks among themselves: every member of front k > 0
        // is dominated by a member of front k − 1, and whole fronts survive before a partial one.
        if ranks_from_fronts(&fast_non_dominated_sort(&state.population), n) != state.rank {
            return bad("the stored ranks do not follow from the stored objectives".into());
        }
        if let Some(r) = &state.hypervolume_reference {
            if r.len() != problem.num_objectives || r.iter().any(|v| !v.is_finite()) {
                return bad(format!(
                    "the stored hypervolume reference has {} values, the problem has {} objectives",
                    r.len(),
                    problem.num_objectives
                ));
            }
        }
        if self.settings.hypervolume_reference.is_some()
            && self.settings.hypervolume_reference != state.hypervolume_reference
        {
            return bad("the stored hypervolume reference differs from the settings".into());
        }
        Ok(())
    }
}
