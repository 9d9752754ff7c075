//! Calibration: fit the model's unmeasured parameters (docs/model.md §6) to measured or published
//! indices by least squares on log errors, and tell how well the targets determine each
//! parameter.
//!
//! The fit minimises `½ Σ r²` with `r = √w · ln(model / measured) / σ` over every measured
//! index of every case (`σ` a relative uncertainty, 5 % unless given; `w` a weight, 1 unless
//! given). Parameters are [`DesignVariable`]s; those whose range spans more than a decade
//! are searched in log space (the one rule, [`DesignVariable::spans_decades`]). A global
//! stage (the [`GeneticAlgorithm`] of `hiirs-optim` on the sum of squares) is followed by
//! Levenberg–Marquardt refinement ([`levenberg_marquardt`]) from the GA's best point and from
//! the configuration's own values; the better of the two is reported.
//!
//! The targets format is documented in `docs/calibration.md`.

use std::collections::BTreeMap;
use std::path::Path;

use hiirs_config::{flatten_toml, key_spec, nearest, Config, ParamValue};
use hiirs_model::SuspensionKind;
use hiirs_optim::least_squares::symmetric_eigen;
use hiirs_optim::{
    levenberg_marquardt, Bounds, Evaluation, Executor, GaSettings, GeneticAlgorithm,
    LeastSquaresResult, LeastSquaresSettings, Problem, Termination,
};
use hiirs_spectra::Indices;
use serde::{Deserialize, Serialize};

use crate::design::DesignEvaluator;
use crate::progress::{GenerationProgress, Progress};
use crate::variable::{DesignVariable, KeyRule};
use crate::{Index, StudyError};

/// Relative uncertainty `σ` of a measured value when the targets file gives none (5 %).
pub const DEFAULT_UNCERTAINTY: f64 = 0.05;

/// Singular values below this fraction of the largest mark a near-zero direction.
pub const WEAK_DIRECTION: f64 = 1e-3;

/// A parameter whose squared loading on a near-zero direction is at least this is flagged.
const WEAK_LOADING_SQUARED: f64 = 0.25;

/// Relative standard errors above this are flagged (100 %).
pub const MAX_RELATIVE_STANDARD_ERROR: f64 = 1.0;

/// Default GA generations of the global stage.
pub const DEFAULT_GENERATIONS: usize = 30;

/// The order of the indices in a case's measurements (and so in the residual table): the
/// order calibration outputs have always used, which lists bounce before roll.
pub const MEASUREMENT_ORDER: [Index; 5] = [
    Index::RideComfort,
    Index::RoadHolding,
    Index::HarvestedPower,
    Index::BounceAcceleration,
    Index::RollAcceleration,
];

// ---------------------------------------------------------------------------------------
// Targets
// ---------------------------------------------------------------------------------------

/// One measured index of a case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// The index.
    pub index: Index,
    /// The measured (or published) value, positive.
    pub value: f64,
    /// Relative uncertainty `σ` (the residual is divided by it; [`DEFAULT_UNCERTAINTY`] when
    /// not given).
    pub uncertainty: f64,
    /// Weight `w` (the residual is multiplied by `√w`).
    pub weight: f64,
}

impl Measurement {
    /// The factor `√w / σ` applied to `ln(model / measured)`.
    pub fn scale(&self) -> f64 {
        self.weight.sqrt() / self.uncertainty
    }
}

/// One case: a design (config overrides) and what was measured on it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetCase {
    /// Unique name.
    pub name: String,
    /// Config overrides `(key, value as text)`, applied on top of the base config.
    pub design: Vec<(String, String)>,
    /// Measured indices, in [`MEASUREMENT_ORDER`] when parsed.
    pub measured: Vec<Measurement>,
}

/// A validated targets file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Targets {
    /// Where it came from (the path), for messages.
    pub origin: String,
    /// Optional description.
    pub description: Option<String>,
    /// The cases, in file order.
    pub cases: Vec<TargetCase>,
}

/// The top-level keys of a targets file.
const TOP_KEYS: [&str; 3] = ["case", "defaults", "description"];
/// The keys of a `[[case]]`.
const CASE_KEYS: [&str; 5] = ["name", "design", "measured", "uncertainty", "weight"];

impl Targets {
    /// Reads and validates a targets file; errors are one line naming the file (a file that
    /// cannot be read is an input error: the user named it).
    pub fn load(path: &Path) -> Result<Targets, StudyError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| StudyError::Input(format!("cannot read {}: {e}", path.display())))?;
        Targets::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates targets from TOML text (`origin` names it in errors).
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Targets, StudyError> {
        Self::parse(text, origin).map_err(|m| StudyError::Input(format!("{origin}: {m}")))
    }

    fn parse(text: &str, origin: &str) -> Result<Targets, String> {
        let table: toml::Table =
            toml::from_str(text).map_err(|e| format!("malformed TOML: {}", one_line(&e)))?;
        for key in table.keys() {
            if !TOP_KEYS.contains(&key.as_str()) {
                return Err(format!(
                    "unknown top-level key '{key}'{} (expected [[case]], [defaults] or description)",
                    hint(key, &TOP_KEYS)
                ));
            }
        }
        let description = match table.get("description") {
            None => None,
            Some(toml::Value::String(s)) => Some(s.clone()),
            Some(other) => return Err(format!("description = {other}: expected a string")),
        };
        let defaults = parse_defaults(table.get("defaults"))?;
        let cases = match table.get("case") {
            None => return Err("no cases: add at least one [[case]]".into()),
            Some(toml::Value::Array(a)) if a.is_empty() => {
                return Err("no cases: add at least one [[case]]".into())
            }
            Some(toml::Value::Array(a)) => a,
            Some(_) => return Err("'case' must be an array of tables: write [[case]]".into()),
        };
        let mut out: Vec<TargetCase> = Vec::new();
        for (k, case) in cases.iter().enumerate() {
            let case = parse_case(k, case, defaults)?;
            if out.iter().any(|c| c.name == case.name) {
                return Err(format!(
                    "case '{}' appears twice: names must be unique",
                    case.name
                ));
            }
            out.push(case);
        }
        Ok(Targets {
            origin: origin.to_string(),
            description,
            cases: out,
        })
    }

    /// Number of measured values over all cases.
    pub fn num_measurements(&self) -> usize {
        self.cases.iter().map(|c| c.measured.len()).sum()
    }
}

/// A TOML parse error on one line: its message lines without the caret drawing.
fn one_line(e: &toml::de::Error) -> String {
    e.to_string()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.chars().all(|c| c == '|' || c == '^' || c == ' '))
        .collect::<Vec<_>>()
        .join("; ")
}

/// `[defaults]`: the uncertainty and weight of every value not given its own.
fn parse_defaults(defaults: Option<&toml::Value>) -> Result<(f64, f64), String> {
    let (mut sigma, mut weight) = (DEFAULT_UNCERTAINTY, 1.0);
    let Some(defaults) = defaults else {
        return Ok((sigma, weight));
    };
    let t = defaults.as_table().ok_or("defaults must be a table")?;
    for (k, v) in t {
        match k.as_str() {
            "uncertainty" => sigma = positive_number(v, "defaults.uncertainty")?,
            "weight" => weight = positive_number(v, "defaults.weight")?,
            other => {
                return Err(format!(
                    "unknown key 'defaults.{other}'{} (expected uncertainty or weight)",
                    hint(other, &["uncertainty", "weight"])
                ))
            }
        }
    }
    Ok((sigma, weight))
}

/// The `k`-th `[[case]]` (0-based), with `defaults` = (uncertainty, weight).
fn parse_case(k: usize, case: &toml::Value, defaults: (f64, f64)) -> Result<TargetCase, String> {
    let t = case
        .as_table()
        .ok_or_else(|| format!("case {}: expected a table", k + 1))?;
    let name = match t.get("name") {
        Some(toml::Value::String(s)) if !s.trim().is_empty() => s.trim().to_string(),
        Some(_) => return Err(format!("case {}: name must be a non-empty string", k + 1)),
        None => return Err(format!("case {}: missing name", k + 1)),
    };
    let at = |m: String| format!("case '{name}': {m}");
    for key in t.keys() {
        if !CASE_KEYS.contains(&key.as_str()) {
            return Err(at(format!(
                "unknown key '{key}'{} (expected {})",
                hint(key, &CASE_KEYS),
                CASE_KEYS.join(", ")
            )));
        }
    }
    let design = match t.get("design") {
        Some(d) => parse_design(d).map_err(at)?,
        None => Vec::new(),
    };
    let mut measured = parse_measured(t.get("measured"), defaults).map_err(at)?;
    for field in ["uncertainty", "weight"] {
        if let Some(value) = t.get(field) {
            assign_per_index(&mut measured, field, value).map_err(at)?;
        }
    }
    measured.sort_by_key(|m| MEASUREMENT_ORDER.iter().position(|i| *i == m.index));
    Ok(TargetCase {
        name,
        design,
        measured,
    })
}

/// A case's design: nested or dotted keys, flattened, each checked on the default config.
fn parse_design(d: &toml::Value) -> Result<Vec<(String, String)>, String> {
    let d = d.as_table().ok_or("design must be a table")?;
    let mut flat = Vec::new();
    flatten_toml("", d, &mut flat);
    let mut probe = Config::default();
    let mut design = Vec::new();
    for (key, value) in flat {
        let text = match &value {
            toml::Value::Integer(i) => format!("{i}"),
            toml::Value::Float(x) => format!("{x:?}"),
            toml::Value::String(s) if key == "road.class" => s.clone(),
            other => return Err(format!("design {key} = {other}: expected a number")),
        };
        probe.set(&key, &text).map_err(|e| format!("design: {e}"))?;
        design.push((key, text));
    }
    let has = |k: &str| design.iter().any(|(key, _)| key == k);
    if has("road.class") && has("road.roughness") {
        return Err("design: road.class and road.roughness are alternatives: give one".into());
    }
    Ok(design)
}

/// A case's `measured` table of `index = value`, with the default uncertainty and weight.
fn parse_measured(
    measured: Option<&toml::Value>,
    (sigma, weight): (f64, f64),
) -> Result<Vec<Measurement>, String> {
    let table = match measured {
        Some(toml::Value::Table(m)) => m,
        Some(_) => return Err("measured must be a table of index = value".into()),
        None => return Err("missing measured table".into()),
    };
    if table.is_empty() {
        return Err("measured is empty: give at least one index".into());
    }
    table
        .iter()
        .map(|(key, value)| {
            Ok(Measurement {
                index: parse_index(key).map_err(|m| format!("measured: {m}"))?,
                value: positive_number(value, &format!("measured.{key}"))?,
                uncertainty: sigma,
                weight,
            })
        })
        .collect()
}

/// A case's `uncertainty` or `weight` (`field`): one number for every value, or a table per
/// index.
fn assign_per_index(
    measured: &mut [Measurement],
    field: &str,
    value: &toml::Value,
) -> Result<(), String> {
    let assign = |m: &mut Measurement, v: f64| {
        if field == "uncertainty" {
            m.uncertainty = v;
        } else {
            m.weight = v;
        }
    };
    match value {
        toml::Value::Table(per) => {
            for (key, v) in per {
                let index = parse_index(key).map_err(|m| format!("{field}: {m}"))?;
                let v = positive_number(v, &format!("{field}.{key}"))?;
                let m = measured
                    .iter_mut()
                    .find(|m| m.index == index)
                    .ok_or_else(|| format!("{field}.{key}: the case does not measure {key}"))?;
                assign(m, v);
            }
        }
        other => {
            let v = positive_number(other, field)?;
            measured.iter_mut().for_each(|m| assign(m, v));
        }
    }
    Ok(())
}

fn positive_number(v: &toml::Value, what: &str) -> Result<f64, String> {
    let x = match v {
        toml::Value::Integer(i) => *i as f64,
        toml::Value::Float(x) => *x,
        other => return Err(format!("{what} = {other}: expected a positive number")),
    };
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{what} = {x}: expected a positive number"))
    }
}

/// An index by its key (targets files name indices by key only).
fn parse_index(name: &str) -> Result<Index, String> {
    MEASUREMENT_ORDER
        .into_iter()
        .find(|i| i.key() == name)
        .ok_or_else(|| {
            let names: Vec<&str> = MEASUREMENT_ORDER.iter().map(|i| i.key()).collect();
            format!(
                "unknown index '{name}'{} (valid: {})",
                hint(name, &names),
                names.join(", ")
            )
        })
}

/// ` (did you mean 'x'?)` for a close candidate, else empty.
fn hint(word: &str, candidates: &[&str]) -> String {
    nearest(word, candidates)
        .map(|c| format!(" (did you mean '{c}'?)"))
        .unwrap_or_default()
}

// ---------------------------------------------------------------------------------------
// Parameters and settings
// ---------------------------------------------------------------------------------------

/// The default fitted parameters of a suspension with their bounds (docs/calibration.md).
///
/// HIIRS: the §6 assumptions that act on the indices strongly enough to be fitted —
/// `check_valve_resistance` and `accumulator_valve_resistance` on `[1e8, 1e11]` Pa·s/m³,
/// `pipe_length` on `[0.5, 10]` m, `bulk_modulus` on `[5e7, 1.5e9]` Pa and
/// `rod_diameter_ratio` on `[0.2, 0.7]`. TS: `traditional.damping` on `[500, 20000]`
/// N·s/m; ARB: that and `anti_roll_bar.stiffness` on `[1e3, 2e5]` N·m/rad. Every range but
/// the rod ratio's spans more than a decade and is searched in log space.
pub fn default_parameters(kind: SuspensionKind) -> Vec<DesignVariable> {
    let list: &[(&str, f64, f64)] = match kind {
        SuspensionKind::Hiirs => &[
            ("hiirs.check_valve_resistance", 1e8, 1e11),
            ("hiirs.accumulator_valve_resistance", 1e8, 1e11),
            ("hiirs.pipe_length", 0.5, 10.0),
            ("hiirs.bulk_modulus", 5e7, 1.5e9),
            ("hiirs.rod_diameter_ratio", 0.2, 0.7),
        ],
        SuspensionKind::Ts => &[("traditional.damping", 500.0, 20000.0)],
        SuspensionKind::Arb => &[
            ("traditional.damping", 500.0, 20000.0),
            ("anti_roll_bar.stiffness", 1e3, 2e5),
        ],
    };
    list.iter()
        .map(|&(k, lo, hi)| DesignVariable::scaled(k, lo, hi))
        .collect()
}

/// The fitted parameters of a command line: `keys` (`--parameters`; the defaults of `kind`
/// when empty), each on its `bounds` (`--bounds KEY=LO:HI`) range, else its default range of
/// any suspension, else `[v/10, 10 v]` around its value `v` in `base` (which must be
/// positive). Every range must give a valid `base` at both ends.
pub fn parameters_from_args(
    base: &Config,
    kind: SuspensionKind,
    keys: &[String],
    bounds: &[String],
) -> Result<Vec<DesignVariable>, StudyError> {
    let mut params = if keys.is_empty() {
        default_parameters(kind)
    } else {
        listed_parameters(base, keys)?
    };
    let rule = KeyRule::PARAMETERS;
    let mut explicit = vec![false; params.len()];
    for b in bounds {
        let (key, lo, hi) = rule.split_bounds(b)?;
        let Some(k) = params.iter().position(|p| p.key == key) else {
            return Err(StudyError::Input(format!(
                "--bounds {key}: the key is not fitted (add it to --parameters)"
            )));
        };
        params[k] = DesignVariable::scaled(key, lo, hi);
        params[k].check(rule)?;
        explicit[k] = true;
    }
    for (p, explicit) in params.iter().zip(explicit) {
        let advice = if explicit {
            "narrow --bounds"
        } else {
            "give --bounds"
        };
        crate::variable::check_acts_on(&p.key, kind)?;
        p.check_ends(base, advice)?;
    }
    Ok(params)
}

/// The parameters of a `--parameters` list (empty entries skipped) on their default ranges.
fn listed_parameters(base: &Config, keys: &[String]) -> Result<Vec<DesignVariable>, StudyError> {
    let given: Vec<String> = keys
        .iter()
        .map(|k| k.trim().to_string())
        .filter(|k| !k.is_empty())
        .collect();
    if given.is_empty() {
        return Err(StudyError::Input("--parameters is empty".into()));
    }
    let all_defaults: Vec<DesignVariable> = SuspensionKind::ALL
        .iter()
        .flat_map(|&k| default_parameters(k))
        .collect();
    let rule = KeyRule::PARAMETERS;
    let mut out = Vec::new();
    for key in rule.parse_key_list(&given, Vec::new)? {
        if let Some(p) = all_defaults.iter().find(|p| p.key == key) {
            out.push(p.clone());
            continue;
        }
        let v = base.get(&key)?;
        if v.is_nan() || v <= 0.0 {
            return Err(StudyError::Input(format!(
                "{key} = {v} has no default range: give --bounds {key}=LO:HI"
            )));
        }
        let p = DesignVariable::scaled(key, v / 10.0, v * 10.0);
        p.check(rule)?;
        out.push(p);
    }
    Ok(out)
}

/// Settings of [`calibrate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibrationSettings {
    /// The suspension model fitted.
    pub suspension: SuspensionKind,
    /// The fitted parameters.
    pub parameters: Vec<DesignVariable>,
    /// Seed of the global stage.
    pub seed: u64,
    /// GA population size of the global stage.
    pub population: usize,
    /// GA generations (0 skips the global stage: refinement from the base config only).
    pub generations: usize,
    /// The Levenberg–Marquardt settings of the refinement.
    pub least_squares: LeastSquaresSettings,
}

impl CalibrationSettings {
    /// The defaults for a suspension: its [`default_parameters`], seed
    /// [`crate::DEFAULT_SEED`], a GA of `max(20, 8 n)` individuals over 30 generations, and
    /// LM with central differences (step 1e-5 in the search coordinates) to a gradient cosine
    /// of 1e-8.
    pub fn new(suspension: SuspensionKind) -> CalibrationSettings {
        CalibrationSettings {
            suspension,
            parameters: Vec::new(),
            seed: crate::DEFAULT_SEED,
            population: 0,
            generations: DEFAULT_GENERATIONS,
            least_squares: LeastSquaresSettings {
                max_iterations: 100,
                gradient_tolerance: 1e-8,
                step_tolerance: 1e-9,
                cost_tolerance: 1e-12,
                fd_step: 1e-5,
                central_differences: true,
                ..LeastSquaresSettings::default()
            },
        }
        .with_parameters(default_parameters(suspension))
    }

    /// These settings fitting `parameters`, with the population sized for them
    /// (`max(20, 8 n)`).
    pub fn with_parameters(mut self, parameters: Vec<DesignVariable>) -> CalibrationSettings {
        self.population = (8 * parameters.len()).max(20);
        self.parameters = parameters;
        self
    }
}

// ---------------------------------------------------------------------------------------
// The model of a fit
// ---------------------------------------------------------------------------------------

/// A case ready to evaluate: its config (base + design) in an evaluator varying the fitted
/// keys (its own road per evaluation when a fitted key changes the road).
struct PreparedCase {
    name: String,
    evaluator: DesignEvaluator,
    measured: Vec<Measurement>,
}

struct FitModel<'a> {
    cases: Vec<PreparedCase>,
    params: &'a [DesignVariable],
    kind: SuspensionKind,
}

impl FitModel<'_> {
    /// The config values of a search point.
    fn values(&self, u: &[f64]) -> Vec<f64> {
        self.params
            .iter()
            .zip(u)
            .map(|(p, &u)| p.value(u))
            .collect()
    }

    /// The indices of every case at search point `u`. Inside validated ranges, a failure is
    /// numerical, and named by its case.
    fn indices(&self, u: &[f64]) -> Result<Vec<Indices>, StudyError> {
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

    fn residuals_of(&self, indices: &[Indices]) -> Result<Vec<f64>, StudyError> {
        let mut r = Vec::new();
        for (case, i) in self.cases.iter().zip(indices) {
            for m in &case.measured {
                let model = m.index.value(i);
                if !(model > 0.0 && model.is_finite()) {
                    return Err(StudyError::Numerical(format!(
                        "case '{}': model {} = {model} is not positive, so its log error is undefined",
                        case.name,
                        m.index.key()
                    )));
                }
                r.push((model / m.value).ln() * m.scale());
            }
        }
        Ok(r)
    }

    fn residuals(&self, u: &[f64]) -> Result<Vec<f64>, StudyError> {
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

// ---------------------------------------------------------------------------------------
// The report
// ---------------------------------------------------------------------------------------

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

/// A right singular vector of the Jacobian (in search coordinates).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SingularDirection {
    /// Singular value.
    pub value: f64,
    /// Singular value over the largest one.
    pub relative: f64,
    /// Components on the parameters, in parameter order (unit vector).
    pub loadings: Vec<f64>,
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

// ---------------------------------------------------------------------------------------
// The calibration
// ---------------------------------------------------------------------------------------

/// Fits `settings.parameters` of `base` to `targets` (see the [module docs](self)).
///
/// Each case's config is `base` with the case's design applied; a fitted key may not be set
/// by a design. `progress` gets a stage of one step per GA generation, then one of a step
/// per refinement. Errors: bad input (a bad parameter range, a design invalid on `base`, an
/// index that is zero for the suspension, a fitted key set by a design) as
/// [`StudyError::Input`]; a model failure during the fit as [`StudyError::Numerical`].
pub fn calibrate(
    base: &Config,
    targets: &Targets,
    settings: &CalibrationSettings,
    progress: &dyn Progress,
) -> Result<CalibrationReport, StudyError> {
    let params = &settings.parameters;
    check_parameters(params)?;
    let model = FitModel {
        cases: prepare_cases(base, targets, settings)?,
        params,
        kind: settings.suspension,
    };
    let lower: Vec<f64> = params.iter().map(|p| p.search_bounds().0).collect();
    let upper: Vec<f64> = params.iter().map(|p| p.search_bounds().1).collect();
    let bounds =
        Bounds::new(lower, upper).map_err(|e| StudyError::Input(format!("bounds: {e}")))?;
    let start_values: Vec<f64> = params
        .iter()
        .map(|p| base.get(&p.key).map(|v| v.clamp(p.lower, p.upper)))
        .collect::<Result<_, _>>()?;
    let start_u: Vec<f64> = params
        .iter()
        .zip(&start_values)
        .map(|(p, &v)| p.to_search(v))
        .collect();
    let start_indices = model.indices(&start_u)?;
    let start_cost = half_sum_squares(&model.residuals_of(&start_indices)?);

    let global = global_stage(&model, &bounds, settings, progress)?;
    let mut evaluations = 1 + global.as_ref().map_or(0, |g| g.evaluations);
    let mut starts = Vec::new();
    if let Some(g) = &global {
        if let Some(x) = &g.best {
            starts.push(("global", x.clone()));
        }
    }
    starts.push(("config", start_u));
    let (refined_from, fit, refine_evaluations) =
        refine(&model, &bounds, starts, settings, progress)?;
    evaluations += refine_evaluations + 1;
    let fitted_values = model.values(&fit.x);
    let fitted_indices = model.indices(&fit.x)?;

    let residuals = residual_table(&model, &start_indices, &fitted_indices, &fit.residuals);
    let m = fit.residuals.len();
    let n = params.len();
    let id = identifiability(&fit.jacobian, fit.cost, m, n);
    let parameters = fitted_parameters(params, &start_values, &fitted_values, &fit, &id);
    let mut config = base.clone();
    for (p, &v) in params.iter().zip(&fitted_values) {
        config.set_value(&p.key, v)?;
    }
    config.validate()?;
    let mut report = CalibrationReport {
        targets: targets.origin.clone(),
        suspension: settings.suspension.name().to_string(),
        seed: settings.seed,
        cases: targets.cases.len(),
        measurements: m,
        parameters,
        rms_log_error_start: rms_log_error(&residuals, |r| r.model_start),
        rms_log_error: rms_log_error(&residuals, |r| r.model),
        residuals,
        start_cost,
        global_cost: global.and_then(|g| g.best_cost),
        cost: fit.cost,
        degrees_of_freedom: m as i64 - n as i64,
        residual_variance: id.residual_variance,
        singular_directions: id.directions,
        correlation: id.correlation,
        refined_from: refined_from.to_string(),
        convergence: fit.reason.describe().to_string(),
        converged: fit.reason.converged(),
        iterations: fit.iterations,
        evaluations,
        config_toml: String::new(),
        config,
    };
    report.config_toml = config_toml(&report.config, &config_header(&report, settings));
    Ok(report)
}

/// Checks the fitted parameters: at least one, each a known numeric key with a valid range,
/// each once.
fn check_parameters(params: &[DesignVariable]) -> Result<(), StudyError> {
    if params.is_empty() {
        return Err(StudyError::Input("no parameters to fit".into()));
    }
    for (i, p) in params.iter().enumerate() {
        p.check(KeyRule::PARAMETERS)?;
        if params[..i].iter().any(|q| q.key == p.key) {
            return Err(StudyError::Input(format!("{} is fitted twice", p.key)));
        }
    }
    Ok(())
}

/// Every case's config (base + design), validated, in an evaluator varying the fitted keys.
fn prepare_cases(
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
struct GlobalStage {
    /// The best point (search coordinates), when the model worked anywhere.
    best: Option<Vec<f64>>,
    /// Its cost.
    best_cost: Option<f64>,
    /// Model evaluations.
    evaluations: usize,
}

/// The GA on the sum of squares (`None` when `settings.generations` is 0).
fn global_stage(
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
fn refine(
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

/// Every measured value against the model at the start and at the fit.
fn residual_table(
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
fn rms_log_error(rows: &[CaseResidual], model: impl Fn(&CaseResidual) -> f64) -> f64 {
    let sum: f64 = rows
        .iter()
        .map(|r| (model(r) / r.measured).ln().powi(2))
        .sum();
    (sum / rows.len() as f64).sqrt()
}

/// The fitted parameters with their standard errors and flags.
fn fitted_parameters(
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
fn config_header(r: &CalibrationReport, settings: &CalibrationSettings) -> String {
    let fitted: Vec<String> = r
        .parameters
        .iter()
        .map(|p| {
            let note = if p.identifiable() {
                ""
            } else {
                " (not determined)"
            };
            format!("{} = {}{note}", p.key, toml_number(p.value))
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

fn half_sum_squares(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|v| v * v).sum::<f64>()
}

// ---------------------------------------------------------------------------------------
// Identifiability
// ---------------------------------------------------------------------------------------

/// How well the targets determine the parameters, from the Jacobian at the fit (search
/// coordinates).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Identifiability {
    /// Standard error of each search coordinate (`None`: undetermined).
    pub standard_errors: Vec<Option<f64>>,
    /// Whether each parameter loads on a near-zero singular direction
    /// (below [`WEAK_DIRECTION`] of the largest).
    pub weak: Vec<bool>,
    /// `2·cost / (m − n)` (`None` when `m ≤ n`).
    pub residual_variance: Option<f64>,
    /// The right singular vectors, largest singular value first.
    pub directions: Vec<SingularDirection>,
    /// Correlations of the estimates (`None` where undefined).
    pub correlation: Vec<Vec<Option<f64>>>,
}

/// Standard errors from `max(s², 1) (JᵀJ)⁺` (the residual variance, floored at the stated
/// uncertainties), singular directions and correlations, for a `m × n` Jacobian of the
/// weighted residuals at a fit of cost `cost`. Directions with singular value below `1e-7`
/// of the largest are treated as undetermined (excluded from the pseudo-inverse; their
/// parameters get no standard error).
pub fn identifiability(jacobian: &[Vec<f64>], cost: f64, m: usize, n: usize) -> Identifiability {
    let mut jtj = vec![vec![0.0; n]; n];
    for row in jacobian {
        for a in 0..n {
            for b in 0..n {
                jtj[a][b] += row[a] * row[b];
            }
        }
    }
    let (eigen, vectors) = symmetric_eigen(&jtj);
    let singular: Vec<f64> = eigen.iter().map(|l| l.max(0.0).sqrt()).collect();
    let largest = singular.first().copied().unwrap_or(0.0);
    let residual_variance = (m > n).then(|| 2.0 * cost / (m - n) as f64);
    // Never below the stated uncertainties: a perfect fit does not make a parameter precise.
    let s2 = residual_variance.unwrap_or(1.0).max(1.0);
    let relative = |s: f64| if largest > 0.0 { s / largest } else { 0.0 };
    let mut covariance = vec![vec![0.0; n]; n];
    let mut undetermined = vec![false; n];
    let mut weak = vec![false; n];
    for (k, v) in vectors.iter().enumerate() {
        let rel = relative(singular[k]);
        if rel < WEAK_DIRECTION {
            for j in 0..n {
                weak[j] |= v[j] * v[j] >= WEAK_LOADING_SQUARED;
            }
        }
        if rel <= 1e-7 || eigen[k] <= 0.0 {
            for j in 0..n {
                undetermined[j] |= v[j] * v[j] >= 1e-6;
            }
            continue;
        }
        for a in 0..n {
            for b in 0..n {
                covariance[a][b] += s2 * v[a] * v[b] / eigen[k];
            }
        }
    }
    let standard_errors = (0..n)
        .map(|j| (!undetermined[j]).then(|| covariance[j][j].max(0.0).sqrt()))
        .collect();
    let correlation = correlation(&covariance, &undetermined);
    let directions = singular
        .iter()
        .zip(&vectors)
        .map(|(&value, v)| SingularDirection {
            value,
            relative: relative(value),
            loadings: largest_positive(v),
        })
        .collect();
    Identifiability {
        standard_errors,
        weak,
        residual_variance,
        directions,
        correlation,
    }
}

/// The correlation matrix of a covariance, undefined where a parameter is undetermined.
fn correlation(covariance: &[Vec<f64>], undetermined: &[bool]) -> Vec<Vec<Option<f64>>> {
    let n = covariance.len();
    (0..n)
        .map(|a| {
            (0..n)
                .map(|b| {
                    let d = (covariance[a][a] * covariance[b][b]).sqrt();
                    (!undetermined[a] && !undetermined[b] && d > 0.0)
                        .then(|| (covariance[a][b] / d).clamp(-1.0, 1.0))
                })
                .collect()
        })
        .collect()
}

/// A singular vector with the sign convention of the reports: its largest loading positive.
fn largest_positive(v: &[f64]) -> Vec<f64> {
    let big = v
        .iter()
        .copied()
        .fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
    let sign = if big < 0.0 { -1.0 } else { 1.0 };
    v.iter().map(|x| x * sign).collect()
}

// ---------------------------------------------------------------------------------------
// The fitted config as TOML
// ---------------------------------------------------------------------------------------

/// A config as TOML tables (loadable with `--config`), after a `#` comment header.
pub fn config_toml(config: &Config, header: &str) -> String {
    let values = config.values();
    let has_class = values.contains_key("road.class");
    let mut tables: BTreeMap<&str, Vec<(&str, String)>> = BTreeMap::new();
    for (key, value) in &values {
        if has_class && key == "road.roughness" {
            continue;
        }
        let (table, name) = key.rsplit_once('.').expect("config keys are dotted");
        let text = match value {
            ParamValue::Number(x) => toml_number(*x),
            ParamValue::Text(s) => format!("{s:?}"),
        };
        tables.entry(table).or_default().push((name, text));
    }
    let mut out = String::new();
    for line in header.lines() {
        out.push_str(&format!("# {line}\n"));
    }
    for (table, entries) in tables {
        out.push_str(&format!("\n[{table}]\n"));
        for (name, text) in entries {
            out.push_str(&format!("{name} = {text}\n"));
        }
    }
    out
}

/// A float as TOML writes it (shortest round-trip, always a float).
pub fn toml_number(v: f64) -> String {
    let t = format!("{v:?}");
    if t.contains('.') || t.contains('e') || t.contains("inf") || t.contains("NaN") {
        t
    } else {
        format!("{t}.0")
    }
}
