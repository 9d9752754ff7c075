//! Morris screening (the paper's §4, Table 4 and Fig. 4) or Sobol' indices of the
//! objectives J1, J2, J3 over a box of config keys: [`run`] returns plain data
//! ([`SensitivityReport`]).

use std::collections::BTreeMap;

use hiirs_config::Config;
use hiirs_model::{HiirsModel, SuspensionKind};
use hiirs_sensitivity::{
    evaluate, morris, sobol, BootstrapOptions, EvaluationError, Parameter, ParameterSpace, Scale,
    SensitivityError,
};

use crate::budget::{self, SizeOption};
use crate::design::DesignEvaluator;
use crate::paper;
use crate::progress::Progress;
use crate::variable::{check_log_range, check_range, KeyRange, KeyRule};
use crate::{Index, StudyError};

mod empty_accumulators;
mod json;
pub use empty_accumulators::EmptyAccumulators;
pub use json::design_json;

/// Default number of Morris trajectories `r`.
pub const DEFAULT_TRAJECTORIES: usize = 100;
/// Default number of Morris grid levels `p`.
pub const DEFAULT_LEVELS: usize = 4;
/// Default Sobol' base sample count `N`.
pub const DEFAULT_SAMPLES: usize = 1024;
/// Most Morris grid levels `p`: the grid's spacing `1/(p−1)` is then 0.1 % of each range and
/// the step `Δ = p/(2(p−1))` within 0.05 % of its limit ½, so finer grids change nothing
/// but the digits (Saltelli et al. 2008, *The Primer*, §3.3, advise `p = 4`).
pub const MAX_LEVELS: usize = 1000;

/// Bytes held per point of a design with `k` parameters, an upper bound: the point in the
/// unit cube and in physical units (two vectors of `k` values), the evaluated indices and
/// the objectives, and the elementary effects or Sobol' matrices built from them.
fn point_bytes(k: usize) -> f64 {
    400.0 + 32.0 * k as f64
}

/// One parameter of the paper's Table 3, with its Table 4 sensitivities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperParameter {
    /// Config key.
    pub key: &'static str,
    /// The paper's symbol.
    pub symbol: &'static str,
    /// Lower bound of the Table 3 range (SI units).
    pub lower: f64,
    /// Upper bound of the Table 3 range (SI units).
    pub upper: f64,
    /// Table 4 "sensitivity" (share μ*/Σμ*) for J1, J2, J3.
    pub paper_share: [f64; 3],
}

/// The nine parameters of Table 3, in Table 3 order (the default `--parameters`): the
/// ranges of [`paper::TABLE3`] with the symbols and shares of [`paper::TABLE4`].
pub const PAPER_PARAMETERS: [PaperParameter; 9] = {
    let mut out = [PaperParameter {
        key: "",
        symbol: "",
        lower: 0.0,
        upper: 0.0,
        paper_share: [0.0; 3],
    }; 9];
    let mut i = 0;
    while i < out.len() {
        let (key, lower, upper) = paper::TABLE3[i];
        let (_, symbol, paper_share) = paper::table4_row(key);
        out[i] = PaperParameter {
            key,
            symbol,
            lower,
            upper,
            paper_share,
        };
        i += 1;
    }
    out
};

/// The Table 3 entry of a config key, if it has one.
pub fn paper_parameter(key: &str) -> Option<&'static PaperParameter> {
    PAPER_PARAMETERS.iter().find(|p| p.key == key)
}

/// The sensitivity method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Morris elementary-effects screening (μ*, σ; the paper's method).
    Morris,
    /// Sobol' first- and total-order indices on a Saltelli design.
    Sobol,
}

impl Method {
    /// Lower-case name, as in the JSON and file names.
    pub fn name(self) -> &'static str {
        match self {
            Method::Morris => "morris",
            Method::Sobol => "sobol",
        }
    }
}

impl std::str::FromStr for Method {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "morris" => Ok(Method::Morris),
            "sobol" => Ok(Method::Sobol),
            other => Err(format!(
                "unknown method '{other}' (expected morris or sobol)"
            )),
        }
    }
}

/// What a user asks of a sensitivity run, before defaults and checks: the fields of
/// `hiirs sensitivity`'s options (`None`/empty: the default).
///
/// ```
/// use hiirs_study::sensitivity::{Method, SensitivityRequest, SensitivitySettings};
/// let request = SensitivityRequest {
///     parameters: vec!["hiirs.cylinder_bore".into()],
///     trajectories: Some(10),
///     ..SensitivityRequest::default()
/// };
/// let settings = SensitivitySettings::from_request(&request).unwrap();
/// assert_eq!(settings.keys(), ["hiirs.cylinder_bore"]);
/// assert_eq!(settings.evaluations(), 10 * 2); // r (k + 1)
/// let sobol_with_trajectories = SensitivityRequest { method: Method::Sobol, ..request };
/// let e = SensitivitySettings::from_request(&sobol_with_trajectories).unwrap_err();
/// assert!(e.is_input() && e.to_string().contains("--trajectories"), "{e}");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityRequest {
    /// Morris or Sobol'.
    pub method: Method,
    /// Config keys to vary (empty: the nine of Table 3).
    pub parameters: Vec<String>,
    /// Ranges of the varied keys (required for keys outside Table 3).
    pub bounds: Vec<KeyRange>,
    /// Morris trajectories `r`.
    pub trajectories: Option<usize>,
    /// Sobol' base samples `N`.
    pub samples: Option<usize>,
    /// Morris grid levels `p`.
    pub levels: Option<usize>,
    /// Morris trajectory pool (Campolongo et al. 2007).
    pub pool: Option<usize>,
    /// Seed of the sampling and of the bootstrap.
    pub seed: u64,
    /// Mapping of the unit interval onto the ranges.
    pub scale: Scale,
    /// The suspension analysed.
    pub suspension: SuspensionKind,
}

impl Default for SensitivityRequest {
    fn default() -> Self {
        Self {
            method: Method::Morris,
            parameters: Vec::new(),
            bounds: Vec::new(),
            trajectories: None,
            samples: None,
            levels: None,
            pool: None,
            seed: crate::DEFAULT_SEED,
            scale: Scale::Uniform,
            suspension: SuspensionKind::Hiirs,
        }
    }
}

/// Everything that defines a sensitivity run (besides the base config).
///
/// ```
/// use hiirs_study::sensitivity::{Method, SensitivitySettings};
/// let paper = SensitivitySettings::default();
/// assert!(paper.is_paper_table());
/// assert_eq!(paper.evaluations(), 100 * (9 + 1)); // Morris, r = 100, nine parameters
/// let sobol = SensitivitySettings { method: Method::Sobol, samples: 64, ..paper };
/// assert_eq!(sobol.evaluations(), 64 * (9 + 2));
/// assert!(sobol.check().is_ok());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivitySettings {
    /// Morris or Sobol'.
    pub method: Method,
    /// The varied config keys with their ranges and scale (names are config keys).
    pub parameters: Vec<Parameter>,
    /// Scale of every parameter.
    pub scale: Scale,
    /// Morris trajectories `r`.
    pub trajectories: usize,
    /// Morris grid levels `p`.
    pub levels: usize,
    /// Morris trajectory pool for the Campolongo optimisation.
    pub pool: Option<usize>,
    /// Sobol' base samples `N`.
    pub samples: usize,
    /// Seed of the sampling and the bootstrap.
    pub seed: u64,
    /// The suspension analysed.
    pub suspension: SuspensionKind,
}

impl Default for SensitivitySettings {
    /// The paper's screening: Morris, the nine Table 3 parameters on their ranges (uniform),
    /// r = 100, p = 4, HIIRS, seed 2023.
    fn default() -> Self {
        Self {
            method: Method::Morris,
            parameters: PAPER_PARAMETERS
                .iter()
                .map(|p| Parameter::uniform(p.key, p.lower, p.upper))
                .collect(),
            scale: Scale::Uniform,
            trajectories: DEFAULT_TRAJECTORIES,
            levels: DEFAULT_LEVELS,
            pool: None,
            samples: DEFAULT_SAMPLES,
            seed: crate::DEFAULT_SEED,
            suspension: SuspensionKind::Hiirs,
        }
    }
}

impl SensitivitySettings {
    /// Settings from the command line; every bad value is a one-line input error
    /// ([`StudyError::is_input`]).
    pub fn from_request(args: &SensitivityRequest) -> Result<Self, StudyError> {
        let input = |m: String| Err(StudyError::Input(m));
        let morris = args.method == Method::Morris;
        if morris && args.samples.is_some() {
            return input("--samples applies to --method sobol; use --trajectories".into());
        }
        if !morris {
            for (flag, given) in [
                ("--trajectories", args.trajectories.is_some()),
                ("--levels", args.levels.is_some()),
                ("--pool", args.pool.is_some()),
            ] {
                if given {
                    return input(format!(
                        "{flag} applies to --method morris; use --samples for sobol"
                    ));
                }
            }
        }
        let rule = KeyRule::PARAMETERS;
        let keys = rule.parse_key_list(&args.parameters, || {
            PAPER_PARAMETERS.iter().map(|p| p.key.to_string()).collect()
        })?;
        rule.check_one_range_a_key(&args.bounds)?;
        let mut ranges: BTreeMap<String, (f64, f64)> = BTreeMap::new();
        for range in &args.bounds {
            rule.check_bounds(range)?;
            let KeyRange { key, lower, upper } = range.clone();
            if !keys.contains(&key) {
                return input(format!(
                    "--bounds {range}: {key} is not among the varied parameters (add it to --parameters)"
                ));
            }
            ranges.insert(key, (lower, upper));
        }
        let scale = args.scale;
        let mut parameters = Vec::with_capacity(keys.len());
        for key in &keys {
            let (lower, upper) = match (ranges.get(key), paper_parameter(key)) {
                (Some(&range), _) => range,
                (None, Some(p)) => (p.lower, p.upper),
                (None, None) => {
                    return input(format!(
                        "{key} has no default range (Table 3 covers nine hiirs.* keys): \
                         give one with --bounds {key}=LO:HI"
                    ))
                }
            };
            parameters.push(Parameter {
                scale,
                ..Parameter::uniform(key.clone(), lower, upper)
            });
        }
        let settings = Self {
            method: args.method,
            parameters,
            scale,
            trajectories: args.trajectories.unwrap_or(DEFAULT_TRAJECTORIES),
            levels: args.levels.unwrap_or(DEFAULT_LEVELS),
            pool: args.pool,
            samples: args.samples.unwrap_or(DEFAULT_SAMPLES),
            seed: args.seed,
            suspension: args.suspension,
        };
        settings.check()?;
        Ok(settings)
    }

    /// Checks the method's settings and the parameters (one-line input errors,
    /// [`StudyError::is_input`]).
    pub fn check(&self) -> Result<(), StudyError> {
        let input = |m: String| Err(StudyError::Input(m));
        match self.method {
            Method::Morris => {
                if self.trajectories < 2 {
                    return input(format!(
                        "--trajectories {}: need at least 2 trajectories",
                        self.trajectories
                    ));
                }
                if self.levels < 2 || self.levels % 2 == 1 || self.levels > MAX_LEVELS {
                    return input(format!(
                        "--levels {}: must be an even number from 2 to {MAX_LEVELS} (4 is \
                         customary; at {MAX_LEVELS} the grid's spacing is 0.1 % of each range \
                         and finer grids change nothing but the digits)",
                        self.levels
                    ));
                }
                if let Some(pool) = self.pool {
                    if pool < self.trajectories || pool > morris::MAX_OPTIMISATION_POOL {
                        return input(format!(
                            "--pool {pool}: must lie between --trajectories ({}) and {}",
                            self.trajectories,
                            morris::MAX_OPTIMISATION_POOL
                        ));
                    }
                }
            }
            Method::Sobol => {
                if !(2..=sobol::MAX_BASE_SAMPLES).contains(&self.samples) {
                    return input(format!(
                        "--samples {}: must lie in 2..={} (a power of two is best)",
                        self.samples,
                        sobol::MAX_BASE_SAMPLES
                    ));
                }
            }
        }
        self.check_budget()?;
        for p in &self.parameters {
            KeyRule::PARAMETERS.check_key(&p.name)?;
            check_range(&p.name, p.lower, p.upper)?;
            if p.scale == Scale::Log {
                check_log_range(&p.name, p.lower, "--scale log")?;
            }
        }
        self.space().map(|_| ())
    }

    /// Refuses a design whose evaluations or points exceed the budget of [`crate::budget`],
    /// naming `--trajectories`, `--pool` or `--samples`.
    fn check_budget(&self) -> Result<(), StudyError> {
        let k = self.parameters.len() as f64;
        let (options, points, what) = match self.method {
            Method::Morris => {
                let drawn = self.pool.unwrap_or(self.trajectories);
                let mut options = vec![SizeOption::new(
                    "--trajectories",
                    self.trajectories,
                    DEFAULT_TRAJECTORIES,
                )];
                if let Some(pool) = self.pool {
                    options.push(SizeOption::new("--pool", pool, DEFAULT_TRAJECTORIES));
                }
                (options, drawn as f64 * (k + 1.0), "the Morris design")
            }
            Method::Sobol => (
                vec![SizeOption::new("--samples", self.samples, DEFAULT_SAMPLES)],
                self.samples as f64 * (k + 2.0),
                "the Sobol' design",
            ),
        };
        let evaluated = match (self.method, self.pool) {
            (Method::Morris, Some(_)) => self.trajectories as f64 * (k + 1.0),
            _ => points,
        };
        budget::check_evaluations(&options, evaluated, what)?;
        budget::check_memory(&options, points * point_bytes(self.parameters.len()), what)
    }

    /// Checks the settings ([`SensitivitySettings::check`]), the base config, and that each
    /// bound is a valid value of its key on the base design (one-line input errors,
    /// [`StudyError::is_input`]).
    pub fn check_base(&self, config: &Config) -> Result<(), StudyError> {
        self.check()?;
        config.validate()?;
        for p in &self.parameters {
            crate::variable::check_acts_on(&p.name, self.suspension)?;
            for value in [p.lower, p.upper] {
                let mut probe = config.clone();
                probe.set_value(&p.name, value)?;
                probe.validate().map_err(|e| {
                    StudyError::Input(format!(
                        "range of {} [{}, {}] is not valid: {e}",
                        p.name, p.lower, p.upper
                    ))
                })?;
            }
        }
        Ok(())
    }

    /// The parameter space.
    pub fn space(&self) -> Result<ParameterSpace, StudyError> {
        Ok(ParameterSpace::new(self.parameters.clone())?)
    }

    /// Config keys varied, in order.
    pub fn keys(&self) -> Vec<String> {
        self.parameters.iter().map(|p| p.name.clone()).collect()
    }

    /// Number of model evaluations: `r (k + 1)` for Morris, `N (k + 2)` for Sobol'.
    pub fn evaluations(&self) -> usize {
        let k = self.parameters.len();
        match self.method {
            Method::Morris => self.trajectories * (k + 1),
            Method::Sobol => self.samples * (k + 2),
        }
    }

    /// Whether the parameters are exactly the nine of Table 3 on their ranges, so that the
    /// paper's Table 4 is a meaningful comparison.
    pub fn is_paper_table(&self) -> bool {
        self.suspension == SuspensionKind::Hiirs
            && self.parameters.len() == PAPER_PARAMETERS.len()
            && PAPER_PARAMETERS.iter().all(|pp| {
                self.parameters
                    .iter()
                    .any(|p| p.name == pp.key && p.lower == pp.lower && p.upper == pp.upper)
            })
    }
}

/// The design and analysis of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Analysis {
    /// Morris screening.
    Morris {
        /// The design (trajectories).
        sample: morris::MorrisSample,
        /// μ, μ*, σ per objective.
        analysis: morris::MorrisAnalysis,
    },
    /// Sobol' indices.
    Sobol {
        /// The Saltelli design.
        sample: sobol::SobolSample,
        /// S1, ST per objective.
        analysis: sobol::SobolAnalysis,
    },
}

/// Result of [`run`]: plain data, rendered by `hiirs_report::sensitivity` (its table,
/// JSON and files).
///
/// ```
/// use hiirs_study::sensitivity::{self, Method, SensitivitySettings};
/// use hiirs_sensitivity::Parameter;
/// let settings = SensitivitySettings {
///     parameters: vec![
///         Parameter::uniform("hiirs.cylinder_bore", 0.03, 0.05),
///         Parameter::uniform("hiirs.external_resistance", 1.0, 20.0),
///     ],
///     trajectories: 2,
///     ..SensitivitySettings::default()
/// };
/// let report = sensitivity::run(&hiirs_config::Config::default(), &settings, &hiirs_study::Silent).unwrap();
/// assert_eq!(report.points().len(), settings.evaluations());
/// assert_eq!(report.outputs.len(), settings.evaluations());
/// let rows = report.morris_rows(0).unwrap();
/// let shares: f64 = rows.iter().map(|r| r.share).sum();
/// assert!((shares - 1.0).abs() < 1e-12);
/// assert!(report.paper_shares(0).is_none()); // not the nine of Table 3
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityReport {
    /// The settings of the run.
    pub settings: SensitivitySettings,
    /// Objectives analysed, in output order.
    pub objectives: Vec<Index>,
    /// Model outputs per design point (`[point][objective]`).
    pub outputs: Vec<Vec<f64>>,
    /// The design and its indices.
    pub analysis: Analysis,
    /// How many designs had an empty accumulator (HIIRS runs; `None` for TS and ARB).
    pub empty_accumulators: Option<EmptyAccumulators>,
    /// The model that evaluated the designs ([`crate::optimize::model_of`]).
    pub model: HiirsModel,
}

/// One row of a Morris table: a parameter's indices for one objective.
#[derive(Debug, Clone, PartialEq)]
pub struct MorrisRow {
    /// Config key.
    pub key: String,
    /// Mean elementary effect μ.
    pub mu: f64,
    /// Mean absolute elementary effect μ*.
    pub mu_star: f64,
    /// Standard deviation σ of the elementary effects.
    pub sigma: f64,
    /// Bootstrap 95 % half-width of μ*.
    pub mu_star_conf: f64,
    /// μ*/Σμ* (the paper's Table 4 "sensitivity").
    pub share: f64,
    /// Rank by descending μ* (1 = most influential).
    pub rank: usize,
    /// Share of this and all higher-ranked parameters.
    pub cumulative_share: f64,
}

impl SensitivityReport {
    /// The design points (physical values, one row per evaluation).
    pub fn points(&self) -> &[Vec<f64>] {
        match &self.analysis {
            Analysis::Morris { sample, .. } => sample.points(),
            Analysis::Sobol { sample, .. } => sample.points(),
        }
    }

    /// Morris rows of objective `o` in parameter order (`None` for Sobol').
    pub fn morris_rows(&self, o: usize) -> Option<Vec<MorrisRow>> {
        let Analysis::Morris { analysis, .. } = &self.analysis else {
            return None;
        };
        let indices = &analysis.outputs[o];
        let ranking = indices.ranking();
        Some(
            indices
                .names
                .iter()
                .enumerate()
                .map(|(f, name)| {
                    let r = ranking
                        .iter()
                        .find(|r| &r.name == name)
                        .expect("every factor is ranked");
                    MorrisRow {
                        key: name.clone(),
                        mu: indices.mu[f],
                        mu_star: indices.mu_star[f],
                        sigma: indices.sigma[f],
                        mu_star_conf: indices.mu_star_conf[f],
                        share: r.share,
                        rank: r.rank,
                        cumulative_share: r.cumulative_share,
                    }
                })
                .collect(),
        )
    }

    /// The paper's Table 4 share of each parameter for objective `o`, when the run is the
    /// paper's screening ([`SensitivitySettings::is_paper_table`]).
    pub fn paper_shares(&self, o: usize) -> Option<Vec<f64>> {
        if !self.settings.is_paper_table() {
            return None;
        }
        let row = self.objectives[o].paper_row()?;
        self.settings
            .parameters
            .iter()
            .map(|p| paper_parameter(&p.name).map(|pp| pp.paper_share[row]))
            .collect()
    }
}

/// Runs the sensitivity analysis of `config` (the base design) under `settings`.
///
/// Evaluations run in parallel; `progress` advances once per completed evaluation. A
/// design whose evaluation fails is reported with its index and parameter values; results
/// are bit-identical for the same seed.
pub fn run(
    config: &Config,
    settings: &SensitivitySettings,
    progress: &dyn Progress,
) -> Result<SensitivityReport, StudyError> {
    settings.check_base(config)?;
    let keys = settings.keys();
    let space = settings.space()?;
    let kind = settings.suspension;
    let objectives = Index::of(kind);
    let designs = DesignEvaluator::new(config, &keys)?;
    let model = |x: &[f64]| -> Result<Vec<f64>, StudyError> {
        let design: Vec<(String, f64)> = keys.iter().cloned().zip(x.iter().copied()).collect();
        let config = designs.config_of(&design)?;
        let indices = designs.evaluate(&config, kind)?;
        Ok(objectives.iter().map(|o| o.value(&indices)).collect())
    };
    progress.stage("sensitivity", settings.evaluations() as u64);
    let tick = |_: usize| progress.advance(1);
    let progress = Some(&tick as &(dyn Fn(usize) + Sync));
    let bootstrap = BootstrapOptions::with_seed(settings.seed);
    let sampling = StudyError::Sensitivity;
    let analysing = |e: SensitivityError| StudyError::Numerical(format!("analysis failed: {e}"));
    let (outputs, analysis) = match settings.method {
        Method::Morris => {
            let options = morris::MorrisOptions {
                trajectories: settings.trajectories,
                num_levels: settings.levels,
                optimisation_pool: settings.pool,
                seed: settings.seed,
            };
            let sample = morris::sample(&space, &options).map_err(sampling)?;
            let outputs = evaluate(sample.points(), model, progress)
                .map_err(|e| evaluation_error(e, sample.points(), &keys))?;
            let analysis = morris::analyze(&sample, &outputs, &bootstrap).map_err(analysing)?;
            (outputs, Analysis::Morris { sample, analysis })
        }
        Method::Sobol => {
            let options = sobol::SobolOptions::new(settings.samples, settings.seed);
            let sample = sobol::sample(&space, &options).map_err(sampling)?;
            let outputs = evaluate(sample.points(), model, progress)
                .map_err(|e| evaluation_error(e, sample.points(), &keys))?;
            let analysis = sobol::analyze(&sample, &outputs, &bootstrap).map_err(analysing)?;
            (outputs, Analysis::Sobol { sample, analysis })
        }
    };
    let points = match &analysis {
        Analysis::Morris { sample, .. } => sample.points(),
        Analysis::Sobol { sample, .. } => sample.points(),
    };
    let empty_accumulators = match kind {
        SuspensionKind::Hiirs => Some(EmptyAccumulators::count(&designs, &keys, points)?),
        _ => None,
    };
    Ok(SensitivityReport {
        settings: settings.clone(),
        objectives,
        outputs,
        analysis,
        empty_accumulators,
        model: crate::optimize::model_of(config, kind),
    })
}

/// `key=value, ...` of a design point.
fn describe(point: &[f64], keys: &[String]) -> String {
    keys.iter()
        .zip(point)
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn evaluation_error(
    e: EvaluationError<StudyError>,
    points: &[Vec<f64>],
    keys: &[String],
) -> StudyError {
    let design = |index: usize| match points.get(index) {
        Some(p) => format!("design {index} ({})", describe(p, keys)),
        None => format!("design {index}"),
    };
    match e {
        EvaluationError::Model { index, error } => {
            error.context(&format!("{} failed", design(index)))
        }
        EvaluationError::Output(SensitivityError::NonFiniteOutput {
            index,
            output,
            value,
        }) => StudyError::Numerical(format!(
            "{} failed: objective #{output} is not finite ({value})",
            design(index)
        )),
        EvaluationError::Output(other) => {
            StudyError::Numerical(format!("evaluation failed: {other}"))
        }
    }
}

/// The name of a scale in outputs.
pub fn scale_name(scale: Scale) -> &'static str {
    match scale {
        Scale::Uniform => "uniform",
        Scale::Log => "log",
    }
}

/// Ranks by descending value (1 = largest; ties keep the parameter order).
pub fn ranks(values: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
    let mut rank = vec![0; values.len()];
    for (position, i) in order.into_iter().enumerate() {
        rank[i] = position + 1;
    }
    rank
}

/// Short label of a key for tables and charts: the paper's symbol, else the last segment.
pub fn short_name(key: &str) -> String {
    match paper_parameter(key) {
        Some(p) => p.symbol.to_string(),
        None => key.rsplit('.').next().unwrap_or(key).to_string(),
    }
}
