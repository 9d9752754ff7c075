//! What a calibration reports: the fitted parameters with their standard errors and flags,
//! every measured value against the model at the start and at the fit, and the comment
//! header of the fitted config.

use hiirs_config::{format_value, key_spec, Config};
use hiirs_optim::LeastSquaresResult;
use hiirs_spectra::Indices;
use serde::{Deserialize, Serialize};

use super::fit::FitModel;
use super::{CalibrationSettings, Identifiability, SingularDirection, WEAK_DIRECTION};
use crate::variable::DesignVariable;
use crate::Index;

/// Relative standard errors above this are flagged (100 %).
pub const MAX_RELATIVE_STANDARD_ERROR: f64 = 1.0;

/// One fitted parameter in a [`CalibrationReport`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FittedParameter {
    /// The config key.
    pub key: String,
    /// Its unit.
    pub unit: String,
    /// Value in the base config (the refinement's second start).
    pub start: f64,
    /// Fitted value.
    pub value: f64,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Searched in log space (the [`DesignVariable`] field).
    pub log: bool,
    /// Approximate standard error (first order, in the key's unit); `None` when the
    /// parameter lies in a direction the targets do not determine at all.
    pub standard_error: Option<f64>,
    /// Standard error relative to the value (for a log-scale parameter, the standard error
    /// of `ln value`).
    pub relative_standard_error: Option<f64>,
    /// The fitted value lies on a bound.
    pub at_bound: bool,
    /// Why the targets do not determine it (empty when they do).
    pub flags: Vec<String>,
}

impl FittedParameter {
    /// Whether the targets determine this parameter (no flag raised).
    pub fn identifiable(&self) -> bool {
        self.flags.is_empty()
    }
}

/// One measured value against the model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResidual {
    /// The case.
    pub case: String,
    /// The index.
    pub index: Index,
    /// Measured value.
    pub measured: f64,
    /// Model at the start (base config values).
    pub model_start: f64,
    /// Model at the fit.
    pub model: f64,
    /// `model / measured − 1` at the fit.
    pub relative_error: f64,
    /// `model_start / measured − 1`.
    pub relative_error_start: f64,
    /// The weighted residual `√w ln(model/measured) / σ` at the fit.
    pub residual: f64,
}

/// Everything a calibration reports (`hiirs calibrate --json` prints it).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CalibrationReport {
    /// The targets file.
    pub targets: String,
    /// The suspension fitted (`hiirs`, `ts` or `arb`).
    pub suspension: String,
    /// Seed of the global stage.
    pub seed: u64,
    /// Number of cases.
    pub cases: usize,
    /// Number of measured values `m`.
    pub measurements: usize,
    /// The parameters.
    pub parameters: Vec<FittedParameter>,
    /// Per-case, per-index comparison.
    pub residuals: Vec<CaseResidual>,
    /// Cost `½ Σ r²` at the base config's values.
    pub start_cost: f64,
    /// Best cost of the global stage (`None` when it was skipped).
    pub global_cost: Option<f64>,
    /// Cost at the fit.
    pub cost: f64,
    /// RMS of `ln(model/measured)` over all values, at the start.
    pub rms_log_error_start: f64,
    /// RMS of `ln(model/measured)` at the fit.
    pub rms_log_error: f64,
    /// `m − n`.
    pub degrees_of_freedom: i64,
    /// `2·cost / (m − n)`, the residual variance (`None` when `m ≤ n`). Standard errors scale
    /// `(JᵀJ)⁻¹` by `max(s², 1)`: by the scatter of the fit, but never below what the stated
    /// uncertainties imply.
    pub residual_variance: Option<f64>,
    /// Singular values of the Jacobian at the fit, largest first.
    pub singular_directions: Vec<SingularDirection>,
    /// Correlation matrix of the parameter estimates (`None` entries where undefined).
    pub correlation: Vec<Vec<Option<f64>>>,
    /// Which start won the refinement: `"global"` or `"config"`.
    pub refined_from: String,
    /// LM stop reason.
    pub convergence: String,
    /// Whether LM converged (any reason but the iteration limit).
    pub converged: bool,
    /// LM iterations of the winning refinement.
    pub iterations: usize,
    /// Model evaluations of the whole calibration (each one evaluates every case).
    pub evaluations: usize,
    /// The fitted configuration, TOML loadable with `--config`.
    pub config_toml: String,
    /// The fitted configuration (not serialised: `config_toml` holds it).
    #[serde(skip)]
    pub config: Config,
}

impl CalibrationReport {
    /// The fitted value of a key.
    pub fn value(&self, key: &str) -> Option<f64> {
        self.parameter(key).map(|p| p.value)
    }

    /// The fitted parameter of a key.
    pub fn parameter(&self, key: &str) -> Option<&FittedParameter> {
        self.parameters.iter().find(|p| p.key == key)
    }
}

/// Every measured value against the model at the start and at the fit.
pub(super) fn residual_table(
    model: &FitModel<'_>,
    start: &[Indices],
    fitted: &[Indices],
    weighted: &[f64],
) -> Vec<CaseResidual> {
    let rows = model
        .cases
        .iter()
        .zip(start.iter().zip(fitted))
        .flat_map(|(case, (s, e))| case.measured.iter().map(move |m| (case, m, s, e)));
    rows.zip(weighted)
        .map(|((case, m, start, end), &residual)| {
            let (s, e) = (m.index.value(start), m.index.value(end));
            CaseResidual {
                case: case.name.clone(),
                index: m.index,
                measured: m.value,
                model_start: s,
                model: e,
                relative_error: e / m.value - 1.0,
                relative_error_start: s / m.value - 1.0,
                residual,
            }
        })
        .collect()
}

/// RMS of `ln(model/measured)` with the model value `model` of each row.
pub(super) fn rms_log_error(rows: &[CaseResidual], model: impl Fn(&CaseResidual) -> f64) -> f64 {
    let sum: f64 = rows
        .iter()
        .map(|r| (model(r) / r.measured).ln().powi(2))
        .sum();
    (sum / rows.len() as f64).sqrt()
}

/// The fitted parameters with their standard errors and flags.
pub(super) fn fitted_parameters(
    params: &[DesignVariable],
    start_values: &[f64],
    fitted_values: &[f64],
    fit: &LeastSquaresResult,
    id: &Identifiability,
) -> Vec<FittedParameter> {
    params
        .iter()
        .enumerate()
        .map(|(j, p)| {
            let value = fitted_values[j];
            // In log space the search coordinate's standard error is already relative.
            let (standard_error, relative) = match id.standard_errors[j] {
                Some(se) if p.log => (Some(se * value.abs()), Some(se)),
                Some(se) if value != 0.0 => (Some(se), Some(se / value.abs())),
                Some(se) => (Some(se), Some(f64::INFINITY)),
                None => (None, None),
            };
            let mut flags = Vec::new();
            if fit.at_bound[j] {
                flags.push("at a bound of its range".to_string());
            }
            if id.weak[j] {
                flags.push(format!(
                    "in a near-zero singular direction (below {WEAK_DIRECTION} of the largest)"
                ));
            }
            if relative.is_none_or(|r| r > MAX_RELATIVE_STANDARD_ERROR) {
                flags.push("relative standard error above 100 %".to_string());
            }
            FittedParameter {
                key: p.key.clone(),
                unit: key_spec(&p.key).map(|s| s.unit).unwrap_or("").to_string(),
                start: start_values[j],
                value,
                lower: p.lower,
                upper: p.upper,
                log: p.log,
                standard_error,
                relative_standard_error: relative,
                at_bound: fit.at_bound[j],
                flags,
            }
        })
        .collect()
}

/// The comment header of the fitted config: what was fitted to what, and how well.
pub(super) fn config_header(r: &CalibrationReport, settings: &CalibrationSettings) -> String {
    let fitted: Vec<String> = r
        .parameters
        .iter()
        .map(|p| {
            let note = if p.identifiable() {
                ""
            } else {
                " (not determined)"
            };
            format!("{} = {}{note}", p.key, format_value(p.value))
        })
        .collect();
    format!(
        "hiirs calibrate: {} fitted to {} ({} cases, {} values), seed {}\n\
         fitted: {}\n\
         RMS log error {:.4} -> {:.4}",
        settings.suspension.label(),
        r.targets,
        r.cases,
        r.measurements,
        settings.seed,
        fitted.join(", "),
        r.rms_log_error_start,
        r.rms_log_error
    )
}
