//! The fit: every case's model in search coordinates, the residuals `√w · ln(model /
//! measured) / σ`, the global stage (the GA on their sum of squares) and the
//! Levenberg–Marquardt refinement from its best point and from the config's values.

use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_optim::{
    levenberg_marquardt, Bounds, Evaluation, Executor, GaSettings, GeneticAlgorithm,
    LeastSquaresResult, Problem, Termination,
};
use hiirs_spectra::Indices;

use super::{CalibrationSettings, Measurement, Targets};
use crate::design::DesignEvaluator;
use crate::progress::{GenerationProgress, Progress};
use crate::variable::DesignVariable;
use crate::{Index, StudyError};

/// A case ready to evaluate: its config (base + design) in an evaluator varying the fitted
/// keys (its own road per evaluation when a fitted key changes the road).
pub(super) struct PreparedCase {
    pub(super) name: String,
    evaluator: DesignEvaluator,
    pub(super) measured: Vec<Measurement>,
}

/// The model of a fit: every case, evaluated at a point of the fitted parameters' search
/// coordinates.
pub(super) struct FitModel<'a> {
    pub(super) cases: Vec<PreparedCase>,
    pub(super) params: &'a [DesignVariable],
    pub(super) kind: SuspensionKind,
}

impl FitModel<'_> {
    /// The config values of a search point.
    pub(super) fn values(&self, u: &[f64]) -> Vec<f64> {
        self.params
            .iter()
            .zip(u)
            .map(|(p, &u)| p.value(u))
            .collect()
    }

    /// The indices of every case at search point `u`. Inside validated ranges, a failure is
    /// numerical, and named by its case.
    pub(super) fn indices(&self, u: &[f64]) -> Result<Vec<Indices>, StudyError> {
        let design: Vec<(String, f64)> = self
            .params
            .iter()
            .map(|p| p.key.clone())
            .zip(self.values(u))
            .collect();
        self.cases
            .iter()
            .map(|case| {
                case.evaluator
                    .config_of(&design)
                    .and_then(|config| case.evaluator.evaluate(&config, self.kind))
                    .map_err(|e| StudyError::Numerical(format!("case '{}': {e}", case.name)))
            })
            .collect()
    }

    pub(super) fn residuals_of(&self, indices: &[Indices]) -> Result<Vec<f64>, StudyError> {
        let mut r = Vec::new();
        for (case, i) in self.cases.iter().zip(indices) {
            for m in &case.measured {
                let model = m.index.value(i);
                if !(model > 0.0 && model.is_finite()) {
                    return Err(StudyError::Numerical(format!(
                        "case '{}': model {} = {} is not positive, so its log error is undefined",
                        case.name,
                        m.index.key(),
                        hiirs_config::echo_number(model)
                    )));
                }
                r.push((model / m.value).ln() * m.scale());
            }
        }
        Ok(r)
    }

    pub(super) fn residuals(&self, u: &[f64]) -> Result<Vec<f64>, StudyError> {
        self.residuals_of(&self.indices(u)?)
    }
}

/// The sum of squares as a single-objective problem for the global stage.
struct SumOfSquares<'a, 'b> {
    model: &'b FitModel<'a>,
    bounds: Bounds,
}

impl Problem for SumOfSquares<'_, '_> {
    type Error = StudyError;

    fn bounds(&self) -> Bounds {
        self.bounds.clone()
    }

    fn num_objectives(&self) -> usize {
        1
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, StudyError> {
        // A design where the model fails is worse than any other, not fatal to the search.
        let cost = match self.model.residuals(x) {
            Ok(r) => half_sum_squares(&r),
            Err(_) => FAILED_COST,
        };
        Ok(Evaluation::unconstrained(vec![cost]))
    }
}

/// The cost of a point where the model fails in the global stage.
const FAILED_COST: f64 = 1e300;

/// Every case's config (base + design), validated, in an evaluator varying the fitted keys.
pub(super) fn prepare_cases(
    base: &Config,
    targets: &Targets,
    settings: &CalibrationSettings,
) -> Result<Vec<PreparedCase>, StudyError> {
    let kind = settings.suspension;
    let keys: Vec<String> = settings.parameters.iter().map(|p| p.key.clone()).collect();
    let origin = &targets.origin;
    targets
        .cases
        .iter()
        .map(|case| {
            let at = |m: String| StudyError::Input(format!("{origin}: case '{}': {m}", case.name));
            let mut config = base.clone();
            for (key, value) in &case.design {
                if keys.contains(key) {
                    return Err(at(format!(
                        "design sets {key}, which is being fitted: remove one of them"
                    )));
                }
                if key == "road.roughness" {
                    // The design's roughness replaces the base config's road class.
                    config.road_class = None;
                }
                config.set(key, value).map_err(|e| at(e.to_string()))?;
            }
            let evaluator = DesignEvaluator::new(&config, &keys).map_err(|e| at(e.to_string()))?;
            if kind != SuspensionKind::Hiirs
                && case
                    .measured
                    .iter()
                    .any(|m| m.index == Index::HarvestedPower)
            {
                return Err(at(format!(
                    "measures harvested_power, which is zero for {}",
                    kind.label()
                )));
            }
            Ok(PreparedCase {
                name: case.name.clone(),
                evaluator,
                measured: case.measured.clone(),
            })
        })
        .collect()
}

/// What the global stage found.
pub(super) struct GlobalStage {
    /// The best point (search coordinates), when the model worked anywhere.
    pub(super) best: Option<Vec<f64>>,
    /// Its cost.
    pub(super) best_cost: Option<f64>,
    /// Model evaluations.
    pub(super) evaluations: usize,
}

/// The GA on the sum of squares (`None` when `settings.generations` is 0).
pub(super) fn global_stage(
    model: &FitModel<'_>,
    bounds: &Bounds,
    settings: &CalibrationSettings,
    progress: &dyn Progress,
) -> Result<Option<GlobalStage>, StudyError> {
    if settings.generations == 0 {
        return Ok(None);
    }
    let problem = SumOfSquares {
        model,
        bounds: bounds.clone(),
    };
    let ga = GeneticAlgorithm::new(GaSettings {
        population_size: settings.population.max(4),
        ..GaSettings::default()
    })
    .map_err(|e| StudyError::Input(format!("global stage: {e}")))?;
    let mut observer = GenerationProgress::new(
        progress,
        "calibrating (global GA)",
        settings.generations,
        |s| {
            let best = s.best_objectives.as_ref().and_then(|b| b.first());
            format!(
                "gen {} · best cost {}",
                s.generation,
                best.map(|v| format!("{v:.4e}"))
                    .unwrap_or_else(|| "—".into())
            )
        },
    );
    let run = Executor::new(&problem, ga, settings.seed)
        .termination(Termination::MaxGenerations(settings.generations))
        .observer(&mut observer)
        .run()
        .map_err(|e| StudyError::Numerical(format!("global stage: {e}")))?;
    let best = run.best.first().filter(|b| b.objectives[0] < FAILED_COST);
    Ok(Some(GlobalStage {
        best: best.map(|b| b.x.clone()),
        best_cost: best.map(|b| b.objectives[0]),
        evaluations: run.evaluations,
    }))
}

/// Levenberg–Marquardt from each start; the best fit, its start's label and the evaluations
/// of all refinements.
pub(super) fn refine(
    model: &FitModel<'_>,
    bounds: &Bounds,
    starts: Vec<(&'static str, Vec<f64>)>,
    settings: &CalibrationSettings,
    progress: &dyn Progress,
) -> Result<(&'static str, LeastSquaresResult, usize), StudyError> {
    progress.stage("refining (Levenberg–Marquardt)", starts.len() as u64);
    let mut best: Option<(&'static str, LeastSquaresResult)> = None;
    let mut evaluations = 0;
    for (label, x0) in starts {
        let fit = levenberg_marquardt(
            |u: &[f64]| model.residuals(u),
            &x0,
            Some(bounds),
            &settings.least_squares,
        )
        .map_err(|e| StudyError::Numerical(format!("refinement: {e}")))?;
        progress.advance(1);
        evaluations += fit.evaluations;
        if best.as_ref().is_none_or(|(_, b)| fit.cost < b.cost) {
            best = Some((label, fit));
        }
    }
    let (label, fit) = best.expect("the config's start is always refined");
    Ok((label, fit, evaluations))
}

/// `½ Σ r²`, the cost of the residuals `r`.
pub(super) fn half_sum_squares(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|v| v * v).sum::<f64>()
}
