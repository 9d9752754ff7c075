use crate::{OptimError, Problem};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// An evaluated design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Individual {
    /// Decision variables.
    pub x: Vec<f64>,
    /// Objective values (minimised).
    pub objectives: Vec<f64>,
    /// Inequality constraint values (`g <= 0` feasible).
    pub constraints: Vec<f64>,
    /// Total constraint violation `sum(max(g_i, 0))` (Deb 2000); zero when feasible.
    pub violation: f64,
}

impl Individual {
    /// An individual from its parts; the violation is computed from the constraints.
    pub fn new(x: Vec<f64>, objectives: Vec<f64>, constraints: Vec<f64>) -> Self {
        let violation = constraints.iter().map(|g| g.max(0.0)).sum();
        Self {
            x,
            objectives,
            constraints,
            violation,
        }
    }

    /// An unconstrained individual holding only objective values (handy for indicators and
    /// tests of sorting routines).
    pub fn from_objectives(objectives: Vec<f64>) -> Self {
        Self::new(Vec::new(), objectives, Vec::new())
    }

    /// Whether every constraint is satisfied.
    pub fn is_feasible(&self) -> bool {
        self.violation <= 0.0
    }
}

/// Evaluates designs in parallel with rayon and checks every evaluation.
///
/// The result is in the order of `designs`, whatever the number of threads. The first failing
/// design (in that order) is reported: an [`OptimError::EvaluationFailed`] carrying the
/// design, or [`OptimError::InvalidEvaluation`] for a wrong number of values or a non-finite
/// value.
pub fn evaluate_designs<P: Problem>(
    problem: &P,
    designs: Vec<Vec<f64>>,
) -> Result<Vec<Individual>, OptimError> {
    let n_obj = problem.num_objectives();
    let n_con = problem.num_constraints();
    let results: Vec<Result<Individual, OptimError>> = designs
        .into_par_iter()
        .map(|x| match problem.evaluate(&x) {
            Err(e) => Err(OptimError::EvaluationFailed {
                design: x,
                source: Box::new(e),
            }),
            Ok(ev) => {
                let reason = if ev.objectives.len() != n_obj {
                    Some(format!(
                        "{} objectives returned, {n_obj} expected",
                        ev.objectives.len()
                    ))
                } else if ev.constraints.len() != n_con {
                    Some(format!(
                        "{} constraints returned, {n_con} expected",
                        ev.constraints.len()
                    ))
                } else if ev.objectives.iter().any(|v| !v.is_finite()) {
                    Some(format!("non-finite objective in {:?}", ev.objectives))
                } else if ev.constraints.iter().any(|v| !v.is_finite()) {
                    Some(format!("non-finite constraint in {:?}", ev.constraints))
                } else {
                    None
                };
                match reason {
                    Some(reason) => Err(OptimError::InvalidEvaluation { design: x, reason }),
                    None => Ok(Individual::new(x, ev.objectives, ev.constraints)),
                }
            }
        })
        .collect();
    results.into_iter().collect()
}
