//! `hiirs calibrate`: fit the model's unmeasured parameters (MODEL.md §6) to measured or
//! published indices by least squares on log errors, and show how well the targets determine
//! each parameter.
//!
//! The fit minimises `½ Σ r²` with `r = √w · ln(model / measured) / σ` over every measured
//! index of every case (`σ` a relative uncertainty, 5 % unless given; `w` a weight, 1 unless
//! given).
//! Parameters whose range spans at least a decade are searched in log space. A global stage
//! (the [`GeneticAlgorithm`] of `hiirs-optim` on the sum of squares) is followed by
//! Levenberg–Marquardt refinement ([`levenberg_marquardt`]) from the GA's best point and from
//! the configuration's own values; the better of the two is reported.
//!
//! The file format is documented in `docs/calibration.md`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use hiirs_config::{flatten_toml, key_spec, nearest, Config, ParamValue};
use hiirs_model::SuspensionKind;
use hiirs_optim::least_squares::symmetric_eigen;
use hiirs_optim::{
    levenberg_marquardt, Bounds, Evaluation, Executor, GaSettings, GenerationSummary,
    GeneticAlgorithm, Individual, LeastSquaresResult, LeastSquaresSettings, Problem, Termination,
};
use hiirs_spectra::{Evaluator, Indices};
use indicatif::ProgressBar;
use serde::Serialize;

use crate::cli::GlobalArgs;
use crate::output::{atomic_write, create_dir, progress_bar, text_table, CliError};

use super::load_config;
use super::variables::{check_range, KeyRule};

/// Default seed of the global stage.
pub const DEFAULT_SEED: u64 = 2023;

/// Relative uncertainty `σ` of a measured value when the targets file gives none (5 %).
pub const DEFAULT_UNCERTAINTY: f64 = 0.05;

/// Singular values below this fraction of the largest mark a near-zero direction.
pub const WEAK_DIRECTION: f64 = 1e-3;

/// A parameter whose squared loading on a near-zero direction is at least this is flagged.
const WEAK_LOADING_SQUARED: f64 = 0.25;

/// Relative standard errors above this are flagged (100 %).
pub const MAX_RELATIVE_STANDARD_ERROR: f64 = 1.0;

/// `hiirs calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Targets file (TOML): `[[case]]` tables with a `design` and `measured` indices
    /// (docs/calibration.md).
    #[arg(long, value_name = "FILE")]
    pub targets: PathBuf,
    /// Config keys to fit, comma-separated (default: the identifiable MODEL.md §6
    /// assumptions for the suspension).
    #[arg(long, value_delimiter = ',', value_name = "KEY,...")]
    pub parameters: Vec<String>,
    /// Search range of a fitted key, e.g. `--bounds hiirs.pipe_length=1:8` (repeatable).
    #[arg(long = "bounds", value_name = "KEY=LO:HI")]
    pub bounds: Vec<String>,
    /// Suspension whose model is fitted.
    #[arg(long, value_enum, default_value = "hiirs")]
    pub suspension: CalibrationSuspension,
    /// Seed of the global (GA) stage.
    #[arg(long, default_value_t = DEFAULT_SEED)]
    pub seed: u64,
    /// GA generations of the global stage (0: refine from the config's values only).
    #[arg(long, default_value_t = 30)]
    pub generations: usize,
    /// Directory for `calibrated.toml` (loadable with --config) and `calibration.json`.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
}

/// The suspension a calibration fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CalibrationSuspension {
    /// Hydraulic integrated interconnected regenerative suspension.
    Hiirs,
    /// Traditional spring–damper suspension.
    Ts,
    /// Traditional suspension with an anti-roll bar.
    Arb,
}

impl CalibrationSuspension {
    /// The model kind.
    pub fn kind(self) -> SuspensionKind {
        match self {
            CalibrationSuspension::Hiirs => SuspensionKind::Hiirs,
            CalibrationSuspension::Ts => SuspensionKind::Ts,
            CalibrationSuspension::Arb => SuspensionKind::Arb,
        }
    }
}

// ---------------------------------------------------------------------------------------
// Targets
// ---------------------------------------------------------------------------------------

/// An index that can be measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TargetIndex {
    /// `J1`, weighted RMS acceleration, m/s².
    RideComfort,
    /// `J2`, RMS dynamic tire load, N.
    RoadHolding,
    /// `J3`, harvested power, W.
    HarvestedPower,
    /// Weighted RMS bounce acceleration, m/s².
    BounceAcceleration,
    /// Weighted RMS roll acceleration, rad/s².
    RollAcceleration,
}

impl TargetIndex {
    /// Every index, in the order of reports.
    pub const ALL: [TargetIndex; 5] = [
        TargetIndex::RideComfort,
        TargetIndex::RoadHolding,
        TargetIndex::HarvestedPower,
        TargetIndex::BounceAcceleration,
        TargetIndex::RollAcceleration,
    ];

    /// The name used in targets files and outputs.
    pub fn name(self) -> &'static str {
        match self {
            TargetIndex::RideComfort => "ride_comfort",
            TargetIndex::RoadHolding => "road_holding",
            TargetIndex::HarvestedPower => "harvested_power",
            TargetIndex::BounceAcceleration => "bounce_acceleration",
            TargetIndex::RollAcceleration => "roll_acceleration",
        }
    }

    /// Parses a name.
    pub fn parse(name: &str) -> Option<TargetIndex> {
        TargetIndex::ALL.into_iter().find(|i| i.name() == name)
    }

    /// The value of this index.
    pub fn of(self, i: &Indices) -> f64 {
        match self {
            TargetIndex::RideComfort => i.ride_comfort,
            TargetIndex::RoadHolding => i.road_holding,
            TargetIndex::HarvestedPower => i.harvested_power,
            TargetIndex::BounceAcceleration => i.bounce_acceleration,
            TargetIndex::RollAcceleration => i.roll_acceleration,
        }
    }
}

/// One measured index of a case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Measurement {
    /// The index.
    pub index: TargetIndex,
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
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TargetCase {
    /// Unique name.
    pub name: String,
    /// Config overrides `(key, value as text)`, applied on top of the base config.
    pub design: Vec<(String, String)>,
    /// Measured indices.
    pub measured: Vec<Measurement>,
}

/// A validated targets file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Targets {
    /// Where it came from (the path), for messages.
    pub origin: String,
    /// Optional description.
    pub description: Option<String>,
    /// The cases, in file order.
    pub cases: Vec<TargetCase>,
}

impl Targets {
    /// Reads and validates a targets file; errors are one line naming the file.
    pub fn load(path: &Path) -> Result<Targets, CliError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::Input(format!("cannot read {}: {e}", path.display())))?;
        Targets::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates targets from TOML text (`origin` names it in errors).
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Targets, CliError> {
        let bad = |m: String| CliError::Input(format!("{origin}: {m}"));
        let table: toml::Table = toml::from_str(text).map_err(|e| {
            bad(format!(
                "malformed TOML: {}",
                e.to_string()
                    .lines()
                    .map(str::trim)
                    .filter(
                        |l| !l.is_empty() && !l.chars().all(|c| c == '|' || c == '^' || c == ' ')
                    )
                    .collect::<Vec<_>>()
                    .join("; ")
            ))
        })?;
        for key in table.keys() {
            if !["case", "defaults", "description"].contains(&key.as_str()) {
                return Err(bad(format!(
                    "unknown top-level key '{key}'{} (expected [[case]], [defaults] or description)",
                    hint(key, &["case", "defaults", "description"])
                )));
            }
        }
        let description = match table.get("description") {
            None => None,
            Some(toml::Value::String(s)) => Some(s.clone()),
            Some(other) => return Err(bad(format!("description = {other}: expected a string"))),
        };
        let (mut default_sigma, mut default_weight) = (DEFAULT_UNCERTAINTY, 1.0);
        if let Some(defaults) = table.get("defaults") {
            let t = defaults
                .as_table()
                .ok_or_else(|| bad("defaults must be a table".into()))?;
            for (k, v) in t {
                match k.as_str() {
                    "uncertainty" => {
                        default_sigma = positive_number(v, "defaults.uncertainty").map_err(bad)?
                    }
                    "weight" => {
                        default_weight = positive_number(v, "defaults.weight").map_err(bad)?
                    }
                    other => {
                        return Err(bad(format!(
                            "unknown key 'defaults.{other}'{} (expected uncertainty or weight)",
                            hint(other, &["uncertainty", "weight"])
                        )))
                    }
                }
            }
        }
        let cases = match table.get("case") {
            None => return Err(bad("no cases: add at least one [[case]]".into())),
            Some(toml::Value::Array(a)) => a,
            Some(_) => {
                return Err(bad(
                    "'case' must be an array of tables: write [[case]]".into()
                ))
            }
        };
        if cases.is_empty() {
            return Err(bad("no cases: add at least one [[case]]".into()));
        }
        let mut out: Vec<TargetCase> = Vec::new();
        for (k, case) in cases.iter().enumerate() {
            let t = case
                .as_table()
                .ok_or_else(|| bad(format!("case {}: expected a table", k + 1)))?;
            let name = match t.get("name") {
                Some(toml::Value::String(s)) if !s.trim().is_empty() => s.trim().to_string(),
                Some(_) => {
                    return Err(bad(format!(
                        "case {}: name must be a non-empty string",
                        k + 1
                    )))
                }
                None => return Err(bad(format!("case {}: missing name", k + 1))),
            };
            if out.iter().any(|c| c.name == name) {
                return Err(bad(format!(
                    "case '{name}' appears twice: names must be unique"
                )));
            }
            let at = |m: String| bad(format!("case '{name}': {m}"));
            const CASE_KEYS: [&str; 5] = ["name", "design", "measured", "uncertainty", "weight"];
            for key in t.keys() {
                if !CASE_KEYS.contains(&key.as_str()) {
                    return Err(at(format!(
                        "unknown key '{key}'{} (expected {})",
                        hint(key, &CASE_KEYS),
                        CASE_KEYS.join(", ")
                    )));
                }
            }
            // Design: nested or dotted keys, flattened.
            let mut design = Vec::new();
            if let Some(d) = t.get("design") {
                let d = d
                    .as_table()
                    .ok_or_else(|| at("design must be a table".into()))?;
                let mut flat = Vec::new();
                flatten_toml("", d, &mut flat);
                let mut probe = Config::default();
                for (key, value) in flat {
                    let text = match &value {
                        toml::Value::Integer(i) => format!("{i}"),
                        toml::Value::Float(x) => format!("{x:?}"),
                        toml::Value::String(s) if key == "road.class" => s.clone(),
                        other => {
                            return Err(at(format!("design {key} = {other}: expected a number")))
                        }
                    };
                    probe
                        .set(&key, &text)
                        .map_err(|e| at(format!("design: {e}")))?;
                    design.push((key, text));
                }
                if design.iter().any(|(k, _)| k == "road.class")
                    && design.iter().any(|(k, _)| k == "road.roughness")
                {
                    return Err(at(
                        "design: road.class and road.roughness are alternatives: give one".into(),
                    ));
                }
            }
            // Measured indices.
            let measured_table = match t.get("measured") {
                Some(toml::Value::Table(m)) => m,
                Some(_) => return Err(at("measured must be a table of index = value".into())),
                None => return Err(at("missing measured table".into())),
            };
            if measured_table.is_empty() {
                return Err(at("measured is empty: give at least one index".into()));
            }
            let mut measured = Vec::new();
            for (key, value) in measured_table {
                let index = parse_index(key).map_err(|m| at(format!("measured: {m}")))?;
                let v = positive_number(value, &format!("measured.{key}")).map_err(at)?;
                measured.push(Measurement {
                    index,
                    value: v,
                    uncertainty: default_sigma,
                    weight: default_weight,
                });
            }
            // Per-index (table) or per-case (number) uncertainty and weight.
            for field in ["uncertainty", "weight"] {
                let Some(value) = t.get(field) else { continue };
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
                            let index =
                                parse_index(key).map_err(|m| at(format!("{field}: {m}")))?;
                            let v = positive_number(v, &format!("{field}.{key}")).map_err(at)?;
                            let m = measured.iter_mut().find(|m| m.index == index).ok_or_else(
                                || at(format!("{field}.{key}: the case does not measure {key}")),
                            )?;
                            assign(m, v);
                        }
                    }
                    other => {
                        let v = positive_number(other, field).map_err(at)?;
                        for m in measured.iter_mut() {
                            assign(m, v);
                        }
                    }
                }
            }
            measured.sort_by_key(|m| TargetIndex::ALL.iter().position(|i| *i == m.index));
            out.push(TargetCase {
                name,
                design,
                measured,
            });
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

fn parse_index(name: &str) -> Result<TargetIndex, String> {
    TargetIndex::parse(name).ok_or_else(|| {
        let names: Vec<&str> = TargetIndex::ALL.iter().map(|i| i.name()).collect();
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

/// A fitted config key and its search range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitParameter {
    /// The config key.
    pub key: String,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Searched as `ln(value)` (the range is positive and spans at least a decade).
    pub log_scale: bool,
}

impl FitParameter {
    /// A parameter on `[lower, upper]`; log scale when `lower > 0` and `upper/lower ≥ 10`.
    /// Errors on an unknown key or an empty or non-finite range.
    pub fn new(key: &str, lower: f64, upper: f64) -> Result<FitParameter, CliError> {
        KeyRule::PARAMETERS.check_key(key)?;
        check_range(key, lower, upper)?;
        Ok(FitParameter {
            key: key.to_string(),
            lower,
            upper,
            log_scale: lower > 0.0 && upper / lower >= 10.0,
        })
    }

    fn to_search(&self, value: f64) -> f64 {
        if self.log_scale {
            value.ln()
        } else {
            value
        }
    }

    fn value_at(&self, u: f64) -> f64 {
        if self.log_scale {
            u.exp().clamp(self.lower, self.upper)
        } else {
            u
        }
    }
}

/// The default fitted parameters of a suspension with their bounds (docs/calibration.md).
///
/// HIIRS: the §6 assumptions that act on the indices strongly enough to be fitted —
/// `check_valve_resistance` and `accumulator_valve_resistance` on `[1e8, 1e11]` Pa·s/m³,
/// `pipe_length` on `[0.5, 10]` m, `bulk_modulus` on `[5e7, 1.5e9]` Pa and
/// `rod_diameter_ratio` on `[0.2, 0.7]`. TS: `traditional.damping` on `[500, 20000]`
/// N·s/m; ARB: that and `anti_roll_bar.stiffness` on `[1e3, 2e5]` N·m/rad.
pub fn default_parameters(kind: SuspensionKind) -> Vec<FitParameter> {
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
        .map(|&(k, lo, hi)| FitParameter::new(k, lo, hi).expect("valid default parameter"))
        .collect()
}

/// Builds the fitted parameters from `--parameters` and `--bounds` strings: the defaults
/// of `kind` when `keys` is empty; a key without `--bounds` and without a default range
/// gets `[v/10, 10 v]` around its value `v` in `base` (which must be positive, and the
/// config valid at both ends).
pub fn parameters_from_args(
    base: &Config,
    kind: SuspensionKind,
    keys: &[String],
    bounds: &[String],
) -> Result<Vec<FitParameter>, CliError> {
    let defaults = default_parameters(kind);
    let all_defaults: Vec<FitParameter> = SuspensionKind::ALL
        .iter()
        .flat_map(|&k| default_parameters(k))
        .collect();
    let rule = KeyRule::PARAMETERS;
    let mut params: Vec<FitParameter> = if keys.is_empty() {
        defaults
    } else {
        // Empty entries of the list are skipped.
        let given: Vec<String> = keys
            .iter()
            .map(|k| k.trim().to_string())
            .filter(|k| !k.is_empty())
            .collect();
        if given.is_empty() {
            return Err(CliError::Input("--parameters is empty".into()));
        }
        let mut out: Vec<FitParameter> = Vec::new();
        for key in rule.parse_key_list(&given, Vec::new)? {
            let key = key.as_str();
            match all_defaults.iter().find(|p| p.key == key) {
                Some(p) => out.push(p.clone()),
                None => {
                    let v = base.get(key)?;
                    if v.is_nan() || v <= 0.0 {
                        return Err(CliError::Input(format!(
                            "{key} = {v} has no default range: give --bounds {key}=LO:HI"
                        )));
                    }
                    out.push(FitParameter::new(key, v / 10.0, v * 10.0)?);
                }
            }
        }
        out
    };
    let mut explicit = vec![false; params.len()];
    for b in bounds {
        // The order of the bounds is checked by `FitParameter::new`.
        let (key, lo, hi) = rule.split_bounds(b)?;
        let Some(k) = params.iter().position(|p| p.key == key) else {
            return Err(CliError::Input(format!(
                "--bounds {key}: the key is not fitted (add it to --parameters)"
            )));
        };
        params[k] = FitParameter::new(&key, lo, hi)?;
        explicit[k] = true;
    }
    // Every range must give a valid config at both ends.
    for (p, explicit) in params.iter().zip(explicit) {
        for end in [p.lower, p.upper] {
            let mut probe = base.clone();
            probe.set_value(&p.key, end)?;
            if let Err(e) = probe.validate() {
                let advice = if explicit {
                    "narrow --bounds"
                } else {
                    "give --bounds"
                };
                return Err(CliError::Input(format!(
                    "range [{}, {}] of {} is not valid at {end}: {e}; {advice} {}=LO:HI",
                    p.lower, p.upper, p.key, p.key
                )));
            }
        }
    }
    Ok(params)
}

/// Settings of [`calibrate`].
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationSettings {
    /// The suspension model fitted.
    pub suspension: SuspensionKind,
    /// The fitted parameters.
    pub parameters: Vec<FitParameter>,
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
    /// The defaults for a suspension: its [`default_parameters`], seed 2023, a GA of
    /// `max(20, 8 n)` individuals over 30 generations, and LM with central differences
    /// (step 1e-5 in the search coordinates) to a gradient cosine of 1e-8.
    pub fn new(suspension: SuspensionKind) -> CalibrationSettings {
        let parameters = default_parameters(suspension);
        let population = (8 * parameters.len()).max(20);
        CalibrationSettings {
            suspension,
            parameters,
            seed: DEFAULT_SEED,
            population,
            generations: 30,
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
    }
}

// ---------------------------------------------------------------------------------------
// The model of a fit
// ---------------------------------------------------------------------------------------

struct PreparedCase {
    name: String,
    config: Config,
    evaluator: Evaluator,
    measured: Vec<Measurement>,
}

struct FitModel<'a> {
    cases: Vec<PreparedCase>,
    params: &'a [FitParameter],
    kind: SuspensionKind,
    rebuild_evaluator: bool,
}

impl FitModel<'_> {
    fn values(&self, u: &[f64]) -> Vec<f64> {
        self.params
            .iter()
            .zip(u)
            .map(|(p, &u)| p.value_at(u))
            .collect()
    }

    fn case_config(&self, case: &PreparedCase, values: &[f64]) -> Result<Config, CliError> {
        let mut config = case.config.clone();
        for (p, &v) in self.params.iter().zip(values) {
            config.set_value(&p.key, v)?;
        }
        config
            .validate()
            .map_err(|e| CliError::Failure(format!("case '{}': {e}", case.name)))?;
        Ok(config)
    }

    /// The indices of every case at search point `u`.
    fn indices(&self, u: &[f64]) -> Result<Vec<Indices>, CliError> {
        let values = self.values(u);
        self.cases
            .iter()
            .map(|case| {
                let config = self.case_config(case, &values)?;
                let car = config.half_car(self.kind)?;
                let own;
                let evaluator = if self.rebuild_evaluator {
                    own = config.evaluator()?;
                    &own
                } else {
                    &case.evaluator
                };
                evaluator
                    .evaluate(&car)
                    .map_err(|e| CliError::Failure(format!("case '{}': {e}", case.name)))
            })
            .collect()
    }

    fn residuals_of(&self, indices: &[Indices]) -> Result<Vec<f64>, CliError> {
        let mut r = Vec::new();
        for (case, i) in self.cases.iter().zip(indices) {
            for m in &case.measured {
                let model = m.index.of(i);
                if !(model > 0.0 && model.is_finite()) {
                    return Err(CliError::Failure(format!(
                        "case '{}': model {} = {model} is not positive, so its log error is undefined",
                        case.name,
                        m.index.name()
                    )));
                }
                r.push((model / m.value).ln() * m.scale());
            }
        }
        Ok(r)
    }

    fn residuals(&self, u: &[f64]) -> Result<Vec<f64>, CliError> {
        self.residuals_of(&self.indices(u)?)
    }
}

struct SumOfSquares<'a, 'b> {
    model: &'b FitModel<'a>,
    bounds: Bounds,
}

impl Problem for SumOfSquares<'_, '_> {
    type Error = CliError;

    fn bounds(&self) -> Bounds {
        self.bounds.clone()
    }

    fn num_objectives(&self) -> usize {
        1
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, CliError> {
        // A design where the model fails is worse than any other, not fatal to the search.
        let cost = match self.model.residuals(x) {
            Ok(r) => 0.5 * r.iter().map(|v| v * v).sum::<f64>(),
            Err(_) => 1e300,
        };
        Ok(Evaluation::unconstrained(vec![cost]))
    }
}

// ---------------------------------------------------------------------------------------
// The report
// ---------------------------------------------------------------------------------------

/// One fitted parameter in a [`CalibrationReport`].
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    /// Searched in log space.
    pub log_scale: bool,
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
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResidual {
    /// The case.
    pub case: String,
    /// The index.
    pub index: TargetIndex,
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
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SingularDirection {
    /// Singular value.
    pub value: f64,
    /// Singular value over the largest one.
    pub relative: f64,
    /// Components on the parameters, in parameter order (unit vector).
    pub loadings: Vec<f64>,
}

/// Everything `hiirs calibrate` reports.
#[derive(Debug, Clone, Serialize)]
pub struct CalibrationReport {
    /// The targets file.
    pub targets: String,
    /// The suspension fitted.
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
    /// The fitted configuration.
    #[serde(skip)]
    pub config: Config,
}

impl CalibrationReport {
    /// The fitted value of a key.
    pub fn value(&self, key: &str) -> Option<f64> {
        self.parameters
            .iter()
            .find(|p| p.key == key)
            .map(|p| p.value)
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
/// by a design. `progress` advances once per GA generation (pass
/// [`ProgressBar::hidden`] for none). Errors: bad input (a design invalid on `base`, an
/// index that is zero for the suspension, a fitted key set by a design) as
/// [`CliError::Input`]; a model failure during the fit as [`CliError::Failure`].
pub fn calibrate(
    base: &Config,
    targets: &Targets,
    settings: &CalibrationSettings,
    progress: &ProgressBar,
) -> Result<CalibrationReport, CliError> {
    let kind = settings.suspension;
    let params = &settings.parameters;
    if params.is_empty() {
        return Err(CliError::Input("no parameters to fit".into()));
    }
    let origin = &targets.origin;
    let rebuild_evaluator = params
        .iter()
        .any(|p| p.key.starts_with("road.") || p.key.starts_with("integration."));
    let mut cases = Vec::new();
    for case in &targets.cases {
        let at = |m: String| CliError::Input(format!("{origin}: case '{}': {m}", case.name));
        let mut config = base.clone();
        for (key, value) in &case.design {
            if params.iter().any(|p| &p.key == key) {
                return Err(at(format!(
                    "design sets {key}, which is being fitted: remove one of them"
                )));
            }
            if key == "road.roughness" {
                config.road_class = None;
            }
            config.set(key, value).map_err(|e| at(e.to_string()))?;
        }
        config.validate().map_err(|e| at(e.to_string()))?;
        if kind != SuspensionKind::Hiirs
            && case
                .measured
                .iter()
                .any(|m| m.index == TargetIndex::HarvestedPower)
        {
            return Err(at(format!(
                "measures harvested_power, which is zero for {}",
                kind.label()
            )));
        }
        let evaluator = config.evaluator().map_err(|e| at(e.to_string()))?;
        cases.push(PreparedCase {
            name: case.name.clone(),
            config,
            evaluator,
            measured: case.measured.clone(),
        });
    }
    let model = FitModel {
        cases,
        params,
        kind,
        rebuild_evaluator,
    };
    let lower: Vec<f64> = params.iter().map(|p| p.to_search(p.lower)).collect();
    let upper: Vec<f64> = params.iter().map(|p| p.to_search(p.upper)).collect();
    let bounds = Bounds::new(lower.clone(), upper.clone())
        .map_err(|e| CliError::Input(format!("bounds: {e}")))?;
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
    let start_residuals = model.residuals_of(&start_indices)?;
    let start_cost = half_sum_squares(&start_residuals);
    let mut evaluations = 1usize;

    // Global stage.
    let mut starts: Vec<(&'static str, Vec<f64>)> = Vec::new();
    let mut global_cost = None;
    if settings.generations > 0 {
        let problem = SumOfSquares {
            model: &model,
            bounds: bounds.clone(),
        };
        let ga = GeneticAlgorithm::new(GaSettings {
            population_size: settings.population.max(4),
            ..GaSettings::default()
        })
        .map_err(|e| CliError::Input(format!("global stage: {e}")))?;
        let mut observe = |_: &GenerationSummary, _: &[Individual]| progress.inc(1);
        let run = Executor::new(&problem, ga, settings.seed)
            .termination(Termination::MaxGenerations(settings.generations))
            .observer(&mut observe)
            .run()
            .map_err(|e| CliError::Failure(format!("global stage: {e}")))?;
        evaluations += run.evaluations;
        if let Some(best) = run.best.first() {
            if best.objectives[0] < 1e300 {
                global_cost = Some(best.objectives[0]);
                starts.push(("global", best.x.clone()));
            }
        }
    }
    starts.push(("config", start_u.clone()));

    // Refinement from each start; keep the best.
    progress.set_message("refining (Levenberg–Marquardt)");
    let mut best: Option<(&'static str, LeastSquaresResult)> = None;
    for (label, x0) in starts {
        let fit = levenberg_marquardt(
            |u: &[f64]| model.residuals(u),
            &x0,
            Some(&bounds),
            &settings.least_squares,
        )
        .map_err(|e| CliError::Failure(format!("refinement: {e}")))?;
        evaluations += fit.evaluations;
        if best.as_ref().is_none_or(|(_, b)| fit.cost < b.cost) {
            best = Some((label, fit));
        }
    }
    let (refined_from, fit) = best.expect("at least one start");
    let fitted_values = model.values(&fit.x);
    let fitted_indices = model.indices(&fit.x)?;
    evaluations += 1;

    // Residual table.
    let mut residuals = Vec::new();
    let mut k = 0;
    for ((case, start), end) in model.cases.iter().zip(&start_indices).zip(&fitted_indices) {
        for m in &case.measured {
            let (s, e) = (m.index.of(start), m.index.of(end));
            residuals.push(CaseResidual {
                case: case.name.clone(),
                index: m.index,
                measured: m.value,
                model_start: s,
                model: e,
                relative_error: e / m.value - 1.0,
                relative_error_start: s / m.value - 1.0,
                residual: fit.residuals[k],
            });
            k += 1;
        }
    }
    let rms = |f: &dyn Fn(&CaseResidual) -> f64| {
        (residuals.iter().map(|r| f(r).powi(2)).sum::<f64>() / residuals.len() as f64).sqrt()
    };
    let rms_log_error_start = rms(&|r| (r.model_start / r.measured).ln());
    let rms_log_error = rms(&|r| (r.model / r.measured).ln());

    // Identifiability.
    let n = params.len();
    let m = fit.residuals.len();
    let identifiability = identifiability(&fit.jacobian, fit.cost, m, n);
    let mut parameters = Vec::new();
    for (j, p) in params.iter().enumerate() {
        let value = fitted_values[j];
        let se_u = identifiability.standard_errors[j];
        let (standard_error, relative) = match se_u {
            Some(se) if p.log_scale => (Some(se * value.abs()), Some(se)),
            Some(se) => (
                Some(se),
                Some(if value != 0.0 {
                    se / value.abs()
                } else {
                    f64::INFINITY
                }),
            ),
            None => (None, None),
        };
        let mut flags = Vec::new();
        if fit.at_bound[j] {
            flags.push("at a bound of its range".to_string());
        }
        if identifiability.weak[j] {
            flags.push(format!(
                "in a near-zero singular direction (below {WEAK_DIRECTION} of the largest)"
            ));
        }
        if relative.is_none_or(|r| r > MAX_RELATIVE_STANDARD_ERROR) {
            flags.push("relative standard error above 100 %".to_string());
        }
        flags.dedup();
        parameters.push(FittedParameter {
            key: p.key.clone(),
            unit: key_spec(&p.key).map(|s| s.unit).unwrap_or("").to_string(),
            start: start_values[j],
            value,
            lower: p.lower,
            upper: p.upper,
            log_scale: p.log_scale,
            standard_error,
            relative_standard_error: relative,
            at_bound: fit.at_bound[j],
            flags,
        });
    }

    let mut config = base.clone();
    for (p, &v) in params.iter().zip(&fitted_values) {
        config.set_value(&p.key, v)?;
    }
    config.validate()?;
    let header = format!(
        "hiirs calibrate: {} fitted to {} ({} cases, {} values), seed {}\n\
         fitted: {}\n\
         RMS log error {:.4} -> {:.4}",
        kind.label(),
        targets.origin,
        targets.cases.len(),
        m,
        settings.seed,
        parameters
            .iter()
            .map(|p| format!(
                "{} = {}{}",
                p.key,
                toml_number(p.value),
                if p.identifiable() {
                    ""
                } else {
                    " (not determined)"
                }
            ))
            .collect::<Vec<_>>()
            .join(", "),
        rms_log_error_start,
        rms_log_error
    );
    let config_toml = config_toml(&config, &header);
    Ok(CalibrationReport {
        targets: targets.origin.clone(),
        suspension: kind.name().to_string(),
        seed: settings.seed,
        cases: targets.cases.len(),
        measurements: m,
        parameters,
        residuals,
        start_cost,
        global_cost,
        cost: fit.cost,
        rms_log_error_start,
        rms_log_error,
        degrees_of_freedom: m as i64 - n as i64,
        residual_variance: identifiability.residual_variance,
        singular_directions: identifiability.directions,
        correlation: identifiability.correlation,
        refined_from: refined_from.to_string(),
        convergence: fit.reason.describe().to_string(),
        converged: fit.reason.converged(),
        iterations: fit.iterations,
        evaluations,
        config_toml,
        config,
    })
}

fn half_sum_squares(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|v| v * v).sum::<f64>()
}

struct Identifiability {
    standard_errors: Vec<Option<f64>>,
    weak: Vec<bool>,
    residual_variance: Option<f64>,
    directions: Vec<SingularDirection>,
    correlation: Vec<Vec<Option<f64>>>,
}

/// Standard errors from `max(s², 1) (JᵀJ)⁺` (the residual variance, floored at the stated
/// uncertainties), singular directions and correlations, in search coordinates. Directions with singular value below `1e-7` of the largest are treated as
/// undetermined (excluded from the pseudo-inverse; their parameters get no standard error).
fn identifiability(jacobian: &[Vec<f64>], cost: f64, m: usize, n: usize) -> Identifiability {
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
                if v[j] * v[j] >= WEAK_LOADING_SQUARED {
                    weak[j] = true;
                }
            }
        }
        if rel <= 1e-7 || eigen[k] <= 0.0 {
            for j in 0..n {
                if v[j] * v[j] >= 1e-6 {
                    undetermined[j] = true;
                }
            }
            continue;
        }
        for a in 0..n {
            for b in 0..n {
                covariance[a][b] += s2 * v[a] * v[b] / eigen[k];
            }
        }
    }
    let standard_errors: Vec<Option<f64>> = (0..n)
        .map(|j| (!undetermined[j]).then(|| covariance[j][j].max(0.0).sqrt()))
        .collect();
    let correlation = (0..n)
        .map(|a| {
            (0..n)
                .map(|b| {
                    let d = (covariance[a][a] * covariance[b][b]).sqrt();
                    (!undetermined[a] && !undetermined[b] && d > 0.0)
                        .then(|| (covariance[a][b] / d).clamp(-1.0, 1.0))
                })
                .collect()
        })
        .collect();
    let directions = singular
        .iter()
        .zip(&vectors)
        .map(|(&value, v)| {
            // Sign convention: the largest loading positive.
            let big = v
                .iter()
                .cloned()
                .fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
            let sign = if big < 0.0 { -1.0 } else { 1.0 };
            SingularDirection {
                value,
                relative: relative(value),
                loadings: v.iter().map(|x| x * sign).collect(),
            }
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

/// A config as TOML tables (loadable with `--config`), after a `#` comment header.
pub fn config_toml(config: &Config, header: &str) -> String {
    let values = config.values();
    let has_class = values.contains_key("road.class");
    let mut tables: BTreeMap<&str, Vec<(&str, String)>> = BTreeMap::new();
    for (key, value) in &values {
        if has_class && key == "road.roughness" {
            continue;
        }
        let (table, name) = key.rsplit_once('.').expect("dotted key");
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
fn toml_number(v: f64) -> String {
    let t = format!("{v:?}");
    if t.contains('.') || t.contains('e') || t.contains("inf") || t.contains("NaN") {
        t
    } else {
        format!("{t}.0")
    }
}

// ---------------------------------------------------------------------------------------
// The command
// ---------------------------------------------------------------------------------------

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &CalibrateArgs) -> Result<(), CliError> {
    let base = load_config(global)?;
    let targets = Targets::load(&args.targets)?;
    let kind = args.suspension.kind();
    let mut settings = CalibrationSettings::new(kind);
    settings.parameters = parameters_from_args(&base, kind, &args.parameters, &args.bounds)?;
    settings.population = (8 * settings.parameters.len()).max(20);
    settings.seed = args.seed;
    settings.generations = args.generations;
    if let Some(out) = &args.out {
        create_dir(out)?;
    }
    let bar = progress_bar(
        args.generations as u64,
        "calibrating (global GA)",
        global.quiet,
    );
    let report = calibrate(&base, &targets, &settings, &bar);
    bar.finish_and_clear();
    let report = report?;
    let mut written = Vec::new();
    if let Some(out) = &args.out {
        let config_path = out.join("calibrated.toml");
        atomic_write(&config_path, report.config_toml.as_bytes())?;
        let json_path = out.join("calibration.json");
        let json = serde_json::to_string_pretty(&report).expect("serialisable");
        atomic_write(&json_path, format!("{json}\n").as_bytes())?;
        written.push(config_path);
        written.push(json_path);
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).expect("serialisable")
        );
    } else {
        print!("{}", render(&report));
        for path in &written {
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// A number with four significant digits, scientific outside `[1e-3, 1e5)`.
fn num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    }
}

fn percent(v: f64) -> String {
    format!("{:+.1} %", 100.0 * v)
}

/// The readable report of `hiirs calibrate`.
pub fn render(r: &CalibrationReport) -> String {
    let mut out = String::new();
    out.push_str(&format!(
        "Calibration of the {} model to {}: {} case(s), {} measured values, {} parameter(s), seed {}\n",
        r.suspension.to_uppercase(),
        r.targets,
        r.cases,
        r.measurements,
        r.parameters.len(),
        r.seed
    ));
    out.push_str(&format!(
        "cost {} -> {}{} (refined from the {} start: {} after {} iterations; {} evaluations)\n",
        num(r.start_cost),
        num(r.cost),
        r.global_cost
            .map(|g| format!(" (global stage {})", num(g)))
            .unwrap_or_default(),
        r.refined_from,
        r.convergence,
        r.iterations,
        r.evaluations
    ));
    out.push_str(&format!(
        "RMS relative (log) error {:.2} % -> {:.2} %\n\n",
        100.0 * r.rms_log_error_start,
        100.0 * r.rms_log_error
    ));
    let header = [
        "parameter",
        "unit",
        "start",
        "fitted",
        "lower",
        "upper",
        "scale",
        "rel. SE",
        "status",
    ];
    let rows: Vec<Vec<String>> = r
        .parameters
        .iter()
        .map(|p| {
            vec![
                p.key.clone(),
                p.unit.clone(),
                num(p.start),
                num(p.value),
                num(p.lower),
                num(p.upper),
                if p.log_scale { "log" } else { "linear" }.into(),
                p.relative_standard_error
                    .map(|s| format!("{:.1} %", 100.0 * s))
                    .unwrap_or_else(|| "undetermined".into()),
                if p.identifiable() {
                    "ok".into()
                } else {
                    "FLAGGED".into()
                },
            ]
        })
        .collect();
    out.push_str(&text_table(&header, &rows));
    for p in r.parameters.iter().filter(|p| !p.identifiable()) {
        out.push_str(&format!(
            "  FLAGGED {}: {} — the targets do not determine it; treat the value as an assumption\n",
            p.key,
            p.flags.join("; ")
        ));
    }
    out.push('\n');
    let header = [
        "case",
        "index",
        "measured",
        "model (start)",
        "error (start)",
        "model (fit)",
        "error (fit)",
    ];
    let rows: Vec<Vec<String>> = r
        .residuals
        .iter()
        .map(|c| {
            vec![
                c.case.clone(),
                c.index.name().into(),
                num(c.measured),
                num(c.model_start),
                percent(c.relative_error_start),
                num(c.model),
                percent(c.relative_error),
            ]
        })
        .collect();
    out.push_str(&text_table(&header, &rows));
    out.push('\n');
    out.push_str(&format!(
        "Identifiability (Jacobian in search coordinates; residual variance s² {}, {} degrees of \
         freedom; standard errors from max(s², 1)·(JᵀJ)⁻¹)\n",
        r.residual_variance
            .map(num)
            .unwrap_or_else(|| "n/a (m ≤ n)".into()),
        r.degrees_of_freedom
    ));
    let mut header: Vec<String> = vec!["singular value".into(), "relative".into()];
    header.extend(r.parameters.iter().map(|p| short(&p.key)));
    let rows: Vec<Vec<String>> = r
        .singular_directions
        .iter()
        .map(|d| {
            let mut row = vec![
                num(d.value),
                format!(
                    "{:.2e}{}",
                    d.relative,
                    if d.relative < WEAK_DIRECTION {
                        " WEAK"
                    } else {
                        ""
                    }
                ),
            ];
            row.extend(d.loadings.iter().map(|l| format!("{l:+.2}")));
            row
        })
        .collect();
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    out.push_str(&text_table(&header_refs, &rows));
    out.push('\n');
    let mut header: Vec<String> = vec!["correlation".into()];
    header.extend(r.parameters.iter().map(|p| short(&p.key)));
    let rows: Vec<Vec<String>> = r
        .parameters
        .iter()
        .zip(&r.correlation)
        .map(|(p, row)| {
            let mut cells = vec![short(&p.key)];
            cells.extend(row.iter().map(|c| match c {
                Some(v) => format!("{v:+.2}"),
                None => "–".into(),
            }));
            cells
        })
        .collect();
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    out.push_str(&text_table(&header_refs, &rows));
    out
}

fn short(key: &str) -> String {
    key.rsplit('.').next().unwrap_or(key).to_string()
}
