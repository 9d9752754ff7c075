use crate::OptimError;
use serde::{Deserialize, Serialize};

/// Box bounds `lower[i] <= x[i] <= upper[i]` of the decision variables.
///
/// Every bound is finite and `lower[i] <= upper[i]`; a variable with `lower == upper` is fixed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl Bounds {
    /// Bounds from explicit lower and upper vectors.
    ///
    /// Errors if the vectors are empty, differ in length, hold a non-finite value or a lower
    /// bound above its upper bound.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self, OptimError> {
        if lower.is_empty() {
            return Err(OptimError::InvalidBounds("no decision variables".into()));
        }
        if lower.len() != upper.len() {
            return Err(OptimError::InvalidBounds(format!(
                "{} lower bounds but {} upper bounds",
                lower.len(),
                upper.len()
            )));
        }
        for (i, (&lo, &hi)) in lower.iter().zip(&upper).enumerate() {
            if !lo.is_finite() || !hi.is_finite() {
                return Err(OptimError::InvalidBounds(format!(
                    "variable {i} has a non-finite bound [{lo}, {hi}]"
                )));
            }
            if lo > hi {
                return Err(OptimError::InvalidBounds(format!(
                    "variable {i} has lower bound {lo} above upper bound {hi}"
                )));
            }
        }
        Ok(Self { lower, upper })
    }

    /// The same interval `[lower, upper]` for `n` variables.
    pub fn uniform(n: usize, lower: f64, upper: f64) -> Result<Self, OptimError> {
        Self::new(vec![lower; n], vec![upper; n])
    }

    /// Lower bounds.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper bounds.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Number of decision variables.
    pub fn len(&self) -> usize {
        self.lower.len()
    }

    /// Always false: validated bounds hold at least one variable.
    pub fn is_empty(&self) -> bool {
        self.lower.is_empty()
    }

    /// Whether `x` lies inside the box (and has the right length).
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.len()
            && x.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(&v, (&lo, &hi))| v >= lo && v <= hi)
    }
}

/// The result of evaluating one design: objective values (all minimised) and inequality
/// constraint values (`g <= 0` feasible).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Objective values, each minimised.
    pub objectives: Vec<f64>,
    /// Inequality constraint values; `g <= 0` is satisfied.
    pub constraints: Vec<f64>,
}

impl Evaluation {
    /// An evaluation without constraints.
    pub fn unconstrained(objectives: Vec<f64>) -> Self {
        Self {
            objectives,
            constraints: Vec::new(),
        }
    }

    /// An evaluation with inequality constraints (`g <= 0` feasible).
    pub fn constrained(objectives: Vec<f64>, constraints: Vec<f64>) -> Self {
        Self {
            objectives,
            constraints,
        }
    }
}

/// An optimisation problem: box-bounded variables, one or more objectives to **minimise**
/// and optional inequality constraints `g(x) <= 0`.
///
/// An objective to maximise is negated by the implementer. A failed evaluation is returned as
/// an error; the run stops and reports it together with the design, never as a silent number.
/// Evaluations must be deterministic functions of `x`. The trait requires `Sync` because
/// populations are evaluated in parallel with rayon.
pub trait Problem: Sync {
    /// The error `evaluate` may return.
    type Error: std::error::Error + Send + Sync + 'static;

    /// Box bounds of the decision variables.
    fn bounds(&self) -> Bounds;

    /// Number of objectives (all minimised).
    fn num_objectives(&self) -> usize;

    /// Number of inequality constraints `g(x) <= 0`; zero by default.
    fn num_constraints(&self) -> usize {
        0
    }

    /// Evaluates a design `x` (of length `bounds().len()`, inside the bounds).
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Self::Error>;

    /// The signature a checkpoint records to refuse resuming on a different problem.
    fn signature(&self) -> ProblemSignature {
        let bounds = self.bounds();
        ProblemSignature {
            num_variables: bounds.len(),
            num_objectives: self.num_objectives(),
            num_constraints: self.num_constraints(),
            lower: bounds.lower().to_vec(),
            upper: bounds.upper().to_vec(),
        }
    }
}

/// The shape of a problem as recorded in a checkpoint: sizes and bounds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProblemSignature {
    /// Number of decision variables.
    pub num_variables: usize,
    /// Number of objectives.
    pub num_objectives: usize,
    /// Number of inequality constraints.
    pub num_constraints: usize,
    /// Lower bounds.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
}

impl ProblemSignature {
    /// Describes the first difference from `other`, bitwise on the bounds, or `None`.
    pub fn difference(&self, other: &ProblemSignature) -> Option<String> {
        if self.num_variables != other.num_variables {
            return Some(format!(
                "number of variables {} vs {}",
                self.num_variables, other.num_variables
            ));
        }
        if self.num_objectives != other.num_objectives {
            return Some(format!(
                "number of objectives {} vs {}",
                self.num_objectives, other.num_objectives
            ));
        }
        if self.num_constraints != other.num_constraints {
            return Some(format!(
                "number of constraints {} vs {}",
                self.num_constraints, other.num_constraints
            ));
        }
        for (name, a, b) in [
            ("lower", &self.lower, &other.lower),
            ("upper", &self.upper, &other.upper),
        ] {
            if a.len() != b.len() {
                return Some(format!("{name} bound count {} vs {}", a.len(), b.len()));
            }
            for (i, (x, y)) in a.iter().zip(b.iter()).enumerate() {
                if x.to_bits() != y.to_bits() {
                    return Some(format!("{name} bound of variable {i}: {x} vs {y}"));
                }
            }
        }
        None
    }
}
