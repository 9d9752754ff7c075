//! `hiirs sensitivity`: Morris screening (the paper's §4, Table 4 and Fig. 4) or Sobol'
//! indices of the objectives J1, J2, J3 over a box of config keys.
//!
//! The computation ([`screen`]) returns plain data ([`SensitivityReport`]) and is separate
//! from the rendering ([`render_table`], [`report_json`], [`write_outputs`]), so the
//! `reproduce` report can run a screening without the command line.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_sensitivity::{
    evaluate, morris, sobol, BootstrapOptions, EvaluationError, Parameter, ParameterSpace, Scale,
    SensitivityError,
};
use hiirs_spectra::Indices;
use serde_json::{json, Map, Value};

use crate::cli::GlobalArgs;
use crate::output::{atomic_write, create_dir, progress_bar, text_table, CliError};
use crate::paper;
use crate::plot::{bar_with_cumulative, BarChart};

use super::load_config;
use super::variables::{check_log_range, check_range, KeyRule};

/// Default number of Morris trajectories `r`.
pub const DEFAULT_TRAJECTORIES: usize = 100;
/// Default number of Morris grid levels `p`.
pub const DEFAULT_LEVELS: usize = 4;
/// Default Sobol' base sample count `N`.
pub const DEFAULT_SAMPLES: usize = 1024;
/// Default seed of every random draw (sampling and bootstrap).
pub const DEFAULT_SEED: u64 = 2023;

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
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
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

/// How the unit interval maps onto every range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ScaleChoice {
    /// Linear (as in the paper).
    Uniform,
    /// Uniform in `ln x`, for ranges spanning decades (bounds must be positive).
    Log,
}

/// The suspension whose parameters are screened.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SensitivitySuspension {
    /// Hydraulic integrated interconnected regenerative suspension.
    Hiirs,
    /// Traditional spring–damper suspension (J3 is 0 and skipped).
    Ts,
    /// Traditional suspension with an anti-roll bar (J3 is 0 and skipped).
    Arb,
}

impl SensitivitySuspension {
    /// The model's kind.
    pub fn kind(self) -> SuspensionKind {
        match self {
            SensitivitySuspension::Hiirs => SuspensionKind::Hiirs,
            SensitivitySuspension::Ts => SuspensionKind::Ts,
            SensitivitySuspension::Arb => SuspensionKind::Arb,
        }
    }
}

/// `hiirs sensitivity`.
#[derive(Debug, Args)]
pub struct SensitivityArgs {
    /// Sensitivity method.
    #[arg(long, value_enum, default_value = "morris")]
    pub method: Method,
    /// Config keys to vary, comma-separated [default: the nine keys of the paper's Table 3].
    #[arg(long, value_delimiter = ',', value_name = "KEY,KEY,...")]
    pub parameters: Vec<String>,
    /// Range of a key, `KEY=LO:HI` (repeatable); required for keys outside Table 3,
    /// overrides the Table 3 range otherwise.
    #[arg(long = "bounds", value_name = "KEY=LO:HI")]
    pub bounds: Vec<String>,
    /// Morris: number of trajectories r [default: 100].
    #[arg(long, value_name = "N")]
    pub trajectories: Option<usize>,
    /// Sobol: base sample count N (N·(k+2) evaluations; a power of two is best) [default: 1024].
    #[arg(long, value_name = "N")]
    pub samples: Option<usize>,
    /// Morris: number of grid levels p (even) [default: 4].
    #[arg(long, value_name = "P")]
    pub levels: Option<usize>,
    /// Morris: draw M trajectories and keep the r most spread (Campolongo et al. 2007).
    #[arg(long, value_name = "M")]
    pub pool: Option<usize>,
    /// Seed of the sampling and of the bootstrap confidence intervals.
    #[arg(long, default_value_t = DEFAULT_SEED)]
    pub seed: u64,
    /// Mapping of the unit interval onto the ranges.
    #[arg(long, value_enum, default_value = "uniform")]
    pub scale: ScaleChoice,
    /// Suspension whose indices are analysed.
    #[arg(long, value_enum, default_value = "hiirs")]
    pub suspension: SensitivitySuspension,
    /// Directory for CSV, JSON and SVG results (created if needed).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the results as JSON instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// An objective analysed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Objective {
    /// J1, weighted ride comfort.
    RideComfort,
    /// J2, road holding (RMS dynamic tire load).
    RoadHolding,
    /// J3, harvested power.
    HarvestedPower,
}

impl Objective {
    /// The objectives of a suspension: J1, J2, and J3 for HIIRS only (0 for TS and ARB).
    pub fn of(kind: SuspensionKind) -> Vec<Objective> {
        match kind {
            SuspensionKind::Hiirs => vec![
                Objective::RideComfort,
                Objective::RoadHolding,
                Objective::HarvestedPower,
            ],
            _ => vec![Objective::RideComfort, Objective::RoadHolding],
        }
    }

    /// The JSON/CSV name (the field of [`Indices`]).
    pub fn key(self) -> &'static str {
        match self {
            Objective::RideComfort => "ride_comfort",
            Objective::RoadHolding => "road_holding",
            Objective::HarvestedPower => "harvested_power",
        }
    }

    /// `J1`, `J2` or `J3`.
    pub fn symbol(self) -> &'static str {
        match self {
            Objective::RideComfort => "J1",
            Objective::RoadHolding => "J2",
            Objective::HarvestedPower => "J3",
        }
    }

    /// Readable name with unit.
    pub fn label(self) -> &'static str {
        match self {
            Objective::RideComfort => "ride comfort (m/s²)",
            Objective::RoadHolding => "road holding (N)",
            Objective::HarvestedPower => "harvested power (W)",
        }
    }

    /// Position in the paper's Table 4 rows (0, 1, 2).
    pub fn paper_row(self) -> usize {
        match self {
            Objective::RideComfort => 0,
            Objective::RoadHolding => 1,
            Objective::HarvestedPower => 2,
        }
    }

    /// The objective's value in a set of indices.
    pub fn value(self, indices: &Indices) -> f64 {
        match self {
            Objective::RideComfort => indices.ride_comfort,
            Objective::RoadHolding => indices.road_holding,
            Objective::HarvestedPower => indices.harvested_power,
        }
    }
}

/// Everything that defines a sensitivity run (besides the base config).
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
            seed: DEFAULT_SEED,
            suspension: SuspensionKind::Hiirs,
        }
    }
}

impl SensitivitySettings {
    /// Settings from the command line; every bad value is a one-line [`CliError::Input`].
    pub fn from_args(args: &SensitivityArgs) -> Result<Self, CliError> {
        let input = |m: String| Err(CliError::Input(m));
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
        let mut ranges: BTreeMap<String, (f64, f64)> = BTreeMap::new();
        for text in &args.bounds {
            let (key, lower, upper) = rule.parse_bounds(text)?;
            if !keys.contains(&key) {
                return input(format!(
                    "--bounds {text}: {key} is not among the varied parameters (add it to --parameters)"
                ));
            }
            ranges.insert(key, (lower, upper));
        }
        let scale = match args.scale {
            ScaleChoice::Uniform => Scale::Uniform,
            ScaleChoice::Log => Scale::Log,
        };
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
            suspension: args.suspension.kind(),
        };
        settings.check()?;
        Ok(settings)
    }

    /// Checks the method's settings and the parameters (one-line [`CliError::Input`]).
    pub fn check(&self) -> Result<(), CliError> {
        let input = |m: String| Err(CliError::Input(m));
        match self.method {
            Method::Morris => {
                if self.trajectories < 2 {
                    return input(format!(
                        "--trajectories {}: need at least 2 trajectories",
                        self.trajectories
                    ));
                }
                if self.levels < 2 || self.levels % 2 == 1 {
                    return input(format!(
                        "--levels {}: must be an even number of at least 2 (4 is customary)",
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
        for p in &self.parameters {
            KeyRule::PARAMETERS.check_key(&p.name)?;
            check_range(&p.name, p.lower, p.upper)?;
            if p.scale == Scale::Log {
                check_log_range(&p.name, p.lower, "--scale log")?;
            }
        }
        self.space().map(|_| ())
    }

    /// Checks the settings ([`SensitivitySettings::check`]), the base config, and that each
    /// bound is a valid value of its key on the base design (one-line [`CliError::Input`]).
    pub fn check_base(&self, config: &Config) -> Result<(), CliError> {
        self.check()?;
        config.validate()?;
        for p in &self.parameters {
            for value in [p.lower, p.upper] {
                let mut probe = config.clone();
                probe.set_value(&p.name, value)?;
                probe.validate().map_err(|e| {
                    CliError::Input(format!(
                        "range of {} [{}, {}] is not valid: {e}",
                        p.name, p.lower, p.upper
                    ))
                })?;
            }
        }
        Ok(())
    }

    /// The parameter space.
    pub fn space(&self) -> Result<ParameterSpace, CliError> {
        ParameterSpace::new(self.parameters.clone()).map_err(|e| CliError::Input(e.to_string()))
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

/// Result of [`screen`]: plain data, rendered by [`render_table`], [`report_json`] and
/// [`write_outputs`].
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityReport {
    /// The settings of the run.
    pub settings: SensitivitySettings,
    /// Objectives analysed, in output order.
    pub objectives: Vec<Objective>,
    /// Model outputs per design point (`[point][objective]`).
    pub outputs: Vec<Vec<f64>>,
    /// The design and its indices.
    pub analysis: Analysis,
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
        let row = self.objectives[o].paper_row();
        self.settings
            .parameters
            .iter()
            .map(|p| paper_parameter(&p.name).map(|pp| pp.paper_share[row]))
            .collect()
    }
}

/// Runs the sensitivity analysis of `config` (the base design) under `settings`.
///
/// Evaluations run in parallel; `progress`, if given, is called once per completed
/// evaluation with the count so far. A design whose evaluation fails is reported with its
/// index and parameter values; results are bit-identical for the same seed.
pub fn screen(
    config: &Config,
    settings: &SensitivitySettings,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<SensitivityReport, CliError> {
    settings.check_base(config)?;
    let keys = settings.keys();
    let space = settings.space()?;
    let kind = settings.suspension;
    let objectives = Objective::of(kind);
    let own_evaluator = keys
        .iter()
        .any(|k| k.starts_with("road.") || k.starts_with("integration."));
    let shared = config.evaluator()?;
    let model = |x: &[f64]| -> Result<Vec<f64>, CliError> {
        let mut design = config.clone();
        for (key, &value) in keys.iter().zip(x) {
            design.set_value(key, value)?;
        }
        design.validate()?;
        let car = design.half_car(kind)?;
        let indices = if own_evaluator {
            design.evaluator()?.evaluate(&car)?
        } else {
            shared.evaluate(&car)?
        };
        Ok(objectives.iter().map(|o| o.value(&indices)).collect())
    };
    let bootstrap = BootstrapOptions::with_seed(settings.seed);
    let sampling = |e: SensitivityError| CliError::Input(e.to_string());
    let analysing = |e: SensitivityError| CliError::Failure(format!("analysis failed: {e}"));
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
    Ok(SensitivityReport {
        settings: settings.clone(),
        objectives,
        outputs,
        analysis,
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
    e: EvaluationError<CliError>,
    points: &[Vec<f64>],
    keys: &[String],
) -> CliError {
    let design = |index: usize| match points.get(index) {
        Some(p) => format!("design {index} ({})", describe(p, keys)),
        None => format!("design {index}"),
    };
    match e {
        EvaluationError::Model { index, error } => {
            let message = format!("{} failed: {error}", design(index));
            match error {
                CliError::Input(_) => CliError::Input(message),
                CliError::Failure(_) => CliError::Failure(message),
            }
        }
        EvaluationError::Output(SensitivityError::NonFiniteOutput {
            index,
            output,
            value,
        }) => CliError::Failure(format!(
            "{} failed: objective #{output} is not finite ({value})",
            design(index)
        )),
        EvaluationError::Output(other) => CliError::Failure(format!("evaluation failed: {other}")),
    }
}

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &SensitivityArgs) -> Result<(), CliError> {
    let config = load_config(global)?;
    let settings = SensitivitySettings::from_args(args)?;
    settings.check_base(&config)?;
    if let Some(dir) = &args.out {
        create_dir(dir)?;
    }
    if !global.quiet {
        eprintln!("{}", run_summary(&settings, args));
    }
    let bar = progress_bar(
        settings.evaluations() as u64,
        &format!("{} evaluations", settings.method.name()),
        global.quiet,
    );
    let tick = |_: usize| bar.inc(1);
    let report = screen(&config, &settings, Some(&tick));
    bar.finish_and_clear();
    let report = report?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report_json(&report)).expect("serialisable")
        );
    } else {
        print!("{}", render_table(&report));
    }
    if let Some(dir) = &args.out {
        let written = write_outputs(&report, dir)?;
        if !global.quiet {
            for path in written {
                eprintln!("wrote {}", path.display());
            }
        }
    }
    Ok(())
}

/// The one-line summary printed before a run, naming defaults as such.
fn run_summary(settings: &SensitivitySettings, args: &SensitivityArgs) -> String {
    let default = |given: bool| if given { "" } else { " (default)" };
    let design = match settings.method {
        Method::Morris => format!(
            "r = {} trajectories{}, p = {} levels{}{}",
            settings.trajectories,
            default(args.trajectories.is_some()),
            settings.levels,
            default(args.levels.is_some()),
            settings
                .pool
                .map(|m| format!(", best-spread of {m}"))
                .unwrap_or_default()
        ),
        Method::Sobol => format!(
            "N = {} base samples{}",
            settings.samples,
            default(args.samples.is_some())
        ),
    };
    format!(
        "{} sensitivity of {}: {} parameters{}, {design}, {} scale, {} evaluations, seed {}{}",
        settings.method.name(),
        settings.suspension.label(),
        settings.parameters.len(),
        default(!args.parameters.is_empty()),
        scale_name(settings.scale),
        settings.evaluations(),
        settings.seed,
        default(args.seed != DEFAULT_SEED),
    )
}

fn scale_name(scale: Scale) -> &'static str {
    match scale {
        Scale::Uniform => "uniform",
        Scale::Log => "log",
    }
}

/// Short label of a key for tables and charts: the paper's symbol, else the last segment.
pub fn short_name(key: &str) -> String {
    match paper_parameter(key) {
        Some(p) => p.symbol.to_string(),
        None => key.rsplit('.').next().unwrap_or(key).to_string(),
    }
}

/// The readable tables: one per objective, parameters sorted by rank (Morris) or by ST
/// (Sobol'), with the paper's Table 4 share beside ours for the paper's screening.
pub fn render_table(report: &SensitivityReport) -> String {
    let s = &report.settings;
    let mut out = match s.method {
        Method::Morris => format!(
            "Morris screening of {}: r = {}, p = {}, {} scale, {} evaluations, seed {}\n",
            s.suspension.label(),
            s.trajectories,
            s.levels,
            scale_name(s.scale),
            s.evaluations(),
            s.seed
        ),
        Method::Sobol => format!(
            "Sobol' indices of {}: N = {}, {} scale, {} evaluations, seed {}\n",
            s.suspension.label(),
            s.samples,
            scale_name(s.scale),
            s.evaluations(),
            s.seed
        ),
    };
    for (o, objective) in report.objectives.iter().enumerate() {
        out.push('\n');
        out.push_str(&format!("{} {}\n", objective.symbol(), objective.label()));
        match &report.analysis {
            Analysis::Morris { .. } => {
                let rows = report.morris_rows(o).expect("morris");
                let paper = report.paper_shares(o);
                let mut order: Vec<usize> = (0..rows.len()).collect();
                order.sort_by_key(|&i| rows[i].rank);
                let mut header = vec![
                    "rank",
                    "parameter",
                    "key",
                    "mu*",
                    "±95%",
                    "sigma",
                    "mu",
                    "share",
                    "cumulative",
                ];
                if paper.is_some() {
                    header.push("paper share");
                }
                let table: Vec<Vec<String>> = order
                    .iter()
                    .map(|&i| {
                        let r = &rows[i];
                        let mut cells = vec![
                            r.rank.to_string(),
                            short_name(&r.key),
                            r.key.clone(),
                            format!("{:.4e}", r.mu_star),
                            format!("{:.2e}", r.mu_star_conf),
                            format!("{:.4e}", r.sigma),
                            format!("{:.4e}", r.mu),
                            format!("{:.4}", r.share),
                            format!("{:.4}", r.cumulative_share),
                        ];
                        if let Some(p) = &paper {
                            cells.push(format!("{:.4}", p[i]));
                        }
                        cells
                    })
                    .collect();
                out.push_str(&text_table(&header, &table));
            }
            Analysis::Sobol { analysis, .. } => {
                let idx = &analysis.outputs[o];
                let mut order: Vec<usize> = (0..idx.names.len()).collect();
                order.sort_by(|&a, &b| idx.total_order[b].total_cmp(&idx.total_order[a]));
                let header = ["parameter", "key", "S1", "±95%", "ST", "±95%"];
                let table: Vec<Vec<String>> = order
                    .iter()
                    .map(|&i| {
                        vec![
                            short_name(&idx.names[i]),
                            idx.names[i].clone(),
                            format!("{:.4}", idx.first_order[i]),
                            format!("{:.4}", idx.first_order_conf[i]),
                            format!("{:.4}", idx.total_order[i]),
                            format!("{:.4}", idx.total_order_conf[i]),
                        ]
                    })
                    .collect();
                out.push_str(&text_table(&header, &table));
            }
        }
    }
    out
}

/// Ranks by descending value (1 = largest; ties keep the parameter order).
fn ranks(values: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
    let mut rank = vec![0; values.len()];
    for (position, i) in order.into_iter().enumerate() {
        rank[i] = position + 1;
    }
    rank
}

/// The JSON of `hiirs sensitivity --json` (also written as `<method>.json` by
/// [`write_outputs`]). Arrays are in the order of `parameters`.
pub fn report_json(report: &SensitivityReport) -> Value {
    let s = &report.settings;
    let mut results = Map::new();
    for (o, objective) in report.objectives.iter().enumerate() {
        let value = match &report.analysis {
            Analysis::Morris { .. } => {
                let rows = report.morris_rows(o).expect("morris");
                let column = |f: fn(&MorrisRow) -> f64| rows.iter().map(f).collect::<Vec<_>>();
                let mut v = json!({
                    "mu_star": column(|r| r.mu_star),
                    "sigma": column(|r| r.sigma),
                    "share": column(|r| r.share),
                    "mu": column(|r| r.mu),
                    "mu_star_conf": column(|r| r.mu_star_conf),
                    "rank": rows.iter().map(|r| r.rank).collect::<Vec<_>>(),
                    "cumulative_share": column(|r| r.cumulative_share),
                });
                if let Some(paper) = report.paper_shares(o) {
                    v["paper_share"] = json!(paper);
                }
                v
            }
            Analysis::Sobol { analysis, .. } => {
                let idx = &analysis.outputs[o];
                json!({
                    "s1": idx.first_order,
                    "s1_conf": idx.first_order_conf,
                    "st": idx.total_order,
                    "st_conf": idx.total_order_conf,
                    "rank": ranks(&idx.total_order),
                })
            }
        };
        results.insert(objective.key().into(), value);
    }
    let mut v = json!({
        "method": s.method.name(),
        "seed": s.seed,
        "parameters": s.keys(),
        "bounds": s.parameters.iter().map(|p| [p.lower, p.upper]).collect::<Vec<_>>(),
        "scale": scale_name(s.scale),
        "suspension": s.suspension.name(),
        "evaluations": s.evaluations(),
        "results": Value::Object(results),
    });
    match s.method {
        Method::Morris => {
            v["trajectories"] = json!(s.trajectories);
            v["levels"] = json!(s.levels);
            v["pool"] = json!(s.pool);
        }
        Method::Sobol => v["samples"] = json!(s.samples),
    }
    v
}

fn csv_bytes(rows: &[Vec<String>]) -> Result<Vec<u8>, CliError> {
    let fail = |e: csv::Error| CliError::Failure(format!("cannot format CSV: {e}"));
    let mut writer = csv::Writer::from_writer(Vec::new());
    for row in rows {
        writer.write_record(row).map_err(fail)?;
    }
    writer
        .into_inner()
        .map_err(|e| CliError::Failure(format!("cannot format CSV: {e}")))
}

/// Writes the results into `dir` and returns the paths written:
/// * `samples.csv`: every design point and its objectives (with the trajectory or base row),
///   for re-analysis; `design.json`: the design itself (`hiirs_sensitivity` sample, serde);
/// * `<method>.csv` (one row per objective and parameter) and `<method>.json`
///   (as [`report_json`]);
/// * `<method>_<objective>.svg`: Morris shares with the cumulative line (Fig. 4), or Sobol'
///   ST and S1 bars.
///
/// Every file carries the seed.
pub fn write_outputs(report: &SensitivityReport, dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    create_dir(dir)?;
    let s = &report.settings;
    let method = s.method.name();
    let seed = s.seed.to_string();
    let keys = s.keys();
    let mut written = Vec::new();
    let mut write = |name: String, bytes: &[u8]| -> Result<(), CliError> {
        let path = dir.join(name);
        atomic_write(&path, bytes)?;
        written.push(path);
        Ok(())
    };

    // Raw design points and outputs.
    let (group_name, group_len) = match &report.analysis {
        Analysis::Morris { sample, .. } => ("trajectory", sample.trajectory_len()),
        Analysis::Sobol { sample, .. } => ("base_row", sample.block_len()),
    };
    let mut rows = vec![{
        let mut h = vec!["sample".to_string(), group_name.to_string(), "seed".into()];
        h.extend(keys.iter().cloned());
        h.extend(report.objectives.iter().map(|o| o.key().to_string()));
        h
    }];
    for (i, (point, output)) in report.points().iter().zip(&report.outputs).enumerate() {
        let mut row = vec![i.to_string(), (i / group_len).to_string(), seed.clone()];
        row.extend(point.iter().map(|v| v.to_string()));
        row.extend(output.iter().map(|v| v.to_string()));
        rows.push(row);
    }
    write("samples.csv".into(), &csv_bytes(&rows)?)?;
    let design = match &report.analysis {
        Analysis::Morris { sample, .. } => serde_json::to_value(sample),
        Analysis::Sobol { sample, .. } => serde_json::to_value(sample),
    }
    .map_err(|e| CliError::Failure(format!("cannot serialise the design: {e}")))?;
    write(
        "design.json".into(),
        serde_json::to_string_pretty(&design)
            .expect("serialisable")
            .as_bytes(),
    )?;

    // Indices.
    let paper = report.settings.is_paper_table();
    let mut rows: Vec<Vec<String>> = Vec::new();
    match &report.analysis {
        Analysis::Morris { .. } => {
            let mut header: Vec<String> = [
                "objective",
                "parameter",
                "symbol",
                "mu",
                "mu_star",
                "sigma",
                "mu_star_conf",
                "share",
                "rank",
                "cumulative_share",
                "seed",
            ]
            .map(String::from)
            .to_vec();
            if paper {
                header.push("paper_share".into());
            }
            rows.push(header);
            for (o, objective) in report.objectives.iter().enumerate() {
                let paper_shares = report.paper_shares(o);
                for (i, r) in report.morris_rows(o).expect("morris").iter().enumerate() {
                    let mut row = vec![
                        objective.key().to_string(),
                        r.key.clone(),
                        short_name(&r.key),
                        r.mu.to_string(),
                        r.mu_star.to_string(),
                        r.sigma.to_string(),
                        r.mu_star_conf.to_string(),
                        r.share.to_string(),
                        r.rank.to_string(),
                        r.cumulative_share.to_string(),
                        seed.clone(),
                    ];
                    if let Some(p) = &paper_shares {
                        row.push(p[i].to_string());
                    }
                    rows.push(row);
                }
            }
        }
        Analysis::Sobol { analysis, .. } => {
            rows.push(
                [
                    "objective",
                    "parameter",
                    "symbol",
                    "s1",
                    "s1_conf",
                    "st",
                    "st_conf",
                    "seed",
                ]
                .map(String::from)
                .to_vec(),
            );
            for (o, objective) in report.objectives.iter().enumerate() {
                let idx = &analysis.outputs[o];
                for (i, key) in idx.names.iter().enumerate() {
                    rows.push(vec![
                        objective.key().to_string(),
                        key.clone(),
                        short_name(key),
                        idx.first_order[i].to_string(),
                        idx.first_order_conf[i].to_string(),
                        idx.total_order[i].to_string(),
                        idx.total_order_conf[i].to_string(),
                        seed.clone(),
                    ]);
                }
            }
        }
    }
    write(format!("{method}.csv"), &csv_bytes(&rows)?)?;
    write(
        format!("{method}.json"),
        serde_json::to_string_pretty(&report_json(report))
            .expect("serialisable")
            .as_bytes(),
    )?;

    // Charts.
    for (o, objective) in report.objectives.iter().enumerate() {
        let svg = match &report.analysis {
            Analysis::Morris { .. } => {
                let mut rows = report.morris_rows(o).expect("morris");
                rows.sort_by_key(|r| r.rank);
                bar_with_cumulative(
                    &format!(
                        "Morris μ* shares of {} {} (r = {}, seed {})",
                        objective.symbol(),
                        objective.label(),
                        s.trajectories,
                        s.seed
                    ),
                    &rows.iter().map(|r| short_name(&r.key)).collect::<Vec<_>>(),
                    &rows.iter().map(|r| r.share).collect::<Vec<_>>(),
                    &rows.iter().map(|r| r.cumulative_share).collect::<Vec<_>>(),
                    "sensitivity μ*/Σμ*",
                )?
            }
            Analysis::Sobol { analysis, .. } => {
                let idx = &analysis.outputs[o];
                let mut order: Vec<usize> = (0..idx.names.len()).collect();
                order.sort_by(|&a, &b| idx.total_order[b].total_cmp(&idx.total_order[a]));
                let values = |v: &[f64]| order.iter().map(|&i| v[i]).collect::<Vec<_>>();
                BarChart::new(
                    &format!(
                        "Sobol' indices of {} {} (N = {}, seed {})",
                        objective.symbol(),
                        objective.label(),
                        s.samples,
                        s.seed
                    ),
                    &order
                        .iter()
                        .map(|&i| short_name(&idx.names[i]))
                        .collect::<Vec<_>>(),
                    "Sobol' index",
                )
                .bars("ST (total order)", &values(&idx.total_order))
                .bars("S1 (first order)", &values(&idx.first_order))
                .to_svg()?
            }
        };
        write(format!("{method}_{}.svg", objective.key()), svg.as_bytes())?;
    }
    Ok(written)
}
