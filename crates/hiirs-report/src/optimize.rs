//! `hiirs optimize`: single-objective optimisation of TS, ARB or HIIRS design parameters with
//! the real-coded genetic algorithm of `hiirs-optim` (the paper's §5.1, Tables 5–7).
//!
//! The pieces are usable without the command line:
//!
//! * [`DesignProblem`] binds config keys (the design variables, each with bounds) and named
//!   indices ([`Objective`], all minimised, `harvested_power` negated internally) to the
//!   [`hiirs_optim::Problem`] trait; it is shared by `hiirs pareto`.
//! * [`optimize`] runs the GA and returns plain data ([`OptimizeReport`]); [`render_table`]
//!   and [`report_json`] render it.
//!
//! **Log space.** A variable whose range spans at least two decades (`upper / lower ≥ 100`,
//! `lower > 0`) may be searched in `ln x` ([`Variable::log`], `--log-space`); the GA then
//! samples, crosses and mutates `ln x` uniformly. Off by default, to match the paper (which
//! searches `R ∈ [0.5, 300]` linearly).

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_optim::{
    Bounds, Checkpoint, Evaluation, Executor, GaSettings, GenerationSummary, GeneticAlgorithm,
    Individual, Observer, OptimError, Problem, Termination,
};
use hiirs_spectra::{Evaluator, Indices};
use serde_json::{json, Map, Value};

use crate::cli::GlobalArgs;
use crate::output::{indices_only_json, progress_bar, text_table, CliError};
use crate::paper;

use super::load_config;
use super::variables::{check_log_range, check_range, KeyRule};

/// Default seed of every run.
pub const DEFAULT_SEED: u64 = 2023;
/// Default GA population size.
pub const DEFAULT_POPULATION: usize = 40;
/// Default number of GA generations after the initial population.
pub const DEFAULT_GENERATIONS: usize = 60;
/// Smallest population accepted.
pub const MIN_POPULATION: usize = 4;

/// A named index used as an objective. All are minimised except `harvested_power`, which is
/// maximised (negated inside the [`Problem`], reported positive).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Objective {
    /// J1, ISO 2631 weighted ride comfort, m/s² (minimised).
    #[value(name = "ride_comfort")]
    RideComfort,
    /// J2, RMS dynamic tire load, N (minimised).
    #[value(name = "road_holding")]
    RoadHolding,
    /// J3, harvested power, W (maximised; HIIRS only).
    #[value(name = "harvested_power")]
    HarvestedPower,
    /// Weighted RMS roll acceleration, rad/s² (minimised).
    #[value(name = "roll_acceleration")]
    RollAcceleration,
    /// Weighted RMS bounce acceleration, m/s² (minimised).
    #[value(name = "bounce_acceleration")]
    BounceAcceleration,
}

impl Objective {
    /// Every objective, in the order above.
    pub const ALL: [Objective; 5] = [
        Objective::RideComfort,
        Objective::RoadHolding,
        Objective::HarvestedPower,
        Objective::RollAcceleration,
        Objective::BounceAcceleration,
    ];

    /// The name (the field of [`Indices`], as in every JSON output).
    pub fn key(self) -> &'static str {
        match self {
            Objective::RideComfort => "ride_comfort",
            Objective::RoadHolding => "road_holding",
            Objective::HarvestedPower => "harvested_power",
            Objective::RollAcceleration => "roll_acceleration",
            Objective::BounceAcceleration => "bounce_acceleration",
        }
    }

    /// Readable label with the paper's symbol and the unit.
    pub fn label(self) -> &'static str {
        match self {
            Objective::RideComfort => "J1 ride comfort m/s²",
            Objective::RoadHolding => "J2 road holding N",
            Objective::HarvestedPower => "J3 harvested power W",
            Objective::RollAcceleration => "roll acceleration rad/s²",
            Objective::BounceAcceleration => "bounce acceleration m/s²",
        }
    }

    /// Whether the objective is maximised.
    pub fn maximised(self) -> bool {
        self == Objective::HarvestedPower
    }

    /// The index value (positive for the harvested power).
    pub fn value(self, i: &Indices) -> f64 {
        match self {
            Objective::RideComfort => i.ride_comfort,
            Objective::RoadHolding => i.road_holding,
            Objective::HarvestedPower => i.harvested_power,
            Objective::RollAcceleration => i.roll_acceleration,
            Objective::BounceAcceleration => i.bounce_acceleration,
        }
    }

    /// The value minimised by the optimiser: the index, negated when maximised.
    pub fn minimised(self, i: &Indices) -> f64 {
        if self.maximised() {
            -self.value(i)
        } else {
            self.value(i)
        }
    }
}

/// The suspension optimised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OptimizeSuspension {
    /// Traditional spring–damper suspension.
    Ts,
    /// Traditional suspension with an anti-roll bar.
    Arb,
    /// Hydraulic integrated interconnected regenerative suspension.
    Hiirs,
}

impl OptimizeSuspension {
    /// The model's kind.
    pub fn kind(self) -> SuspensionKind {
        match self {
            OptimizeSuspension::Ts => SuspensionKind::Ts,
            OptimizeSuspension::Arb => SuspensionKind::Arb,
            OptimizeSuspension::Hiirs => SuspensionKind::Hiirs,
        }
    }
}

/// One design variable: a numeric config key searched on `[lower, upper]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Config key, e.g. `hiirs.cylinder_bore`.
    pub key: String,
    /// Lower bound (the key's unit).
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Search `ln x` instead of `x` (needs `lower > 0`).
    pub log: bool,
}

impl Variable {
    /// A variable searched linearly.
    pub fn linear(key: impl Into<String>, lower: f64, upper: f64) -> Self {
        Self {
            key: key.into(),
            lower,
            upper,
            log: false,
        }
    }

    /// Whether the range spans at least two decades (`lower > 0`, `upper / lower ≥ 100`): the
    /// variables `--log-space` searches in `ln x`.
    pub fn spans_decades(&self) -> bool {
        self.lower > 0.0 && self.upper / self.lower >= 100.0
    }

    /// The search-space bounds (`ln` of the bounds in log space).
    pub fn search_bounds(&self) -> (f64, f64) {
        if self.log {
            (self.lower.ln(), self.upper.ln())
        } else {
            (self.lower, self.upper)
        }
    }

    /// The config value of a search-space coordinate (clamped to the bounds).
    pub fn value(&self, s: f64) -> f64 {
        let v = if self.log { s.exp() } else { s };
        v.clamp(self.lower, self.upper)
    }

    /// The paper's symbol of the key, or the key itself.
    pub fn symbol(&self) -> &str {
        symbol(&self.key)
    }

    fn check(&self) -> Result<(), CliError> {
        KeyRule::VARIABLES.check_key(&self.key)?;
        check_range(&self.key, self.lower, self.upper)?;
        if self.log {
            check_log_range(&self.key, self.lower, "a log-space search")?;
        }
        Ok(())
    }
}

/// The paper's symbol of a config key, or the key itself.
pub fn symbol(key: &str) -> &str {
    match key {
        "hiirs.external_resistance" => "R",
        "hiirs.cylinder_bore" => "D_c",
        "hiirs.motor_displacement" => "q_m",
        "traditional.damping" => "C_e",
        "anti_roll_bar.stiffness" => "k_a",
        other => other,
    }
}

/// The paper's design variables and ranges of a suspension (Tables 5 and 6): TS `C_e` ∈
/// [1000, 10000]; ARB `C_e` and `k_a` ∈ [1e4, 5e4]; HIIRS `R` ∈ [0.5, 300], `D_c` ∈
/// [0.01, 0.07], `q_m` ∈ [5e-6, 1e-4] ([`paper::DAMPING_RANGE`],
/// [`paper::ARB_STIFFNESS_RANGE`], [`paper::HIIRS_RANGES`]). All linear.
pub fn default_variables(kind: SuspensionKind) -> Vec<Variable> {
    let linear = |key: &str, (lower, upper): (f64, f64)| Variable::linear(key, lower, upper);
    match kind {
        SuspensionKind::Ts => vec![linear(TS_DAMPING, paper::DAMPING_RANGE)],
        SuspensionKind::Arb => vec![
            linear(TS_DAMPING, paper::DAMPING_RANGE),
            linear(ARB_STIFFNESS, paper::ARB_STIFFNESS_RANGE),
        ],
        SuspensionKind::Hiirs => paper::HIIRS_KEYS
            .iter()
            .zip(paper::HIIRS_RANGES)
            .map(|(key, range)| linear(key, range))
            .collect(),
    }
}

/// Config key of the TS and ARB damping coefficient `C_e`.
const TS_DAMPING: &str = "traditional.damping";
/// Config key of the anti-roll bar stiffness `k_a`.
const ARB_STIFFNESS: &str = "anti_roll_bar.stiffness";

/// The variables of a command line: `--variables` (default: the paper's for the suspension),
/// each on its `--bounds` range or its default range, then `--log-space`.
pub fn variables_from_args(
    kind: SuspensionKind,
    variables: &[String],
    bounds: &[String],
    log_space: bool,
) -> Result<Vec<Variable>, CliError> {
    let defaults = default_variables(kind);
    let rule = KeyRule::VARIABLES;
    let keys = rule.parse_key_list(variables, || {
        defaults.iter().map(|v| v.key.clone()).collect()
    })?;
    let mut ranges: Vec<(String, f64, f64)> = Vec::new();
    for text in bounds {
        let (key, lo, hi) = rule.parse_bounds(text)?;
        if !keys.contains(&key) {
            return Err(CliError::Input(format!(
                "--bounds {text}: {key} is not among the design variables (add it to --variables)"
            )));
        }
        ranges.retain(|r| r.0 != key);
        ranges.push((key, lo, hi));
    }
    let mut out = Vec::with_capacity(keys.len());
    for key in keys {
        let (lower, upper) = match (
            ranges.iter().find(|r| r.0 == key),
            defaults.iter().find(|v| v.key == key),
        ) {
            (Some(r), _) => (r.1, r.2),
            (None, Some(v)) => (v.lower, v.upper),
            (None, None) => {
                return Err(CliError::Input(format!(
                    "{key} has no default range for this suspension: give one with --bounds {key}=LO:HI"
                )))
            }
        };
        let mut v = Variable::linear(key, lower, upper);
        v.log = log_space && v.spans_decades();
        out.push(v);
    }
    Ok(out)
}

/// A design: each variable's config key with its value, in variable order.
pub type Design = Vec<(String, f64)>;

/// The error of one failed evaluation; its message names the design.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignError(pub String);

impl std::fmt::Display for DesignError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for DesignError {}

/// `key=value, key=value` of a design.
pub fn design_text(design: &Design) -> String {
    design
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Config keys as design variables and named indices as objectives, as a
/// [`hiirs_optim::Problem`]. The evaluator (road, band, tolerance of the base config) is built
/// once and shared by every evaluation.
#[derive(Debug, Clone)]
pub struct DesignProblem {
    base: Config,
    kind: SuspensionKind,
    evaluator: Evaluator,
    variables: Vec<Variable>,
    objectives: Vec<Objective>,
}

impl DesignProblem {
    /// Binds `variables` and `objectives` of a suspension on a base config. Errors (input) on
    /// an unknown key, bad bounds, no variables or objectives, or a base config that does
    /// not validate.
    pub fn new(
        base: &Config,
        kind: SuspensionKind,
        variables: Vec<Variable>,
        objectives: Vec<Objective>,
    ) -> Result<Self, CliError> {
        if variables.is_empty() {
            return Err(CliError::Input("no design variables".into()));
        }
        if objectives.is_empty() {
            return Err(CliError::Input("no objectives".into()));
        }
        for v in &variables {
            v.check()?;
        }
        if kind != SuspensionKind::Hiirs && objectives.contains(&Objective::HarvestedPower) {
            return Err(CliError::Input(format!(
                "harvested_power is 0 for {}; optimise it with --suspension hiirs",
                kind.label()
            )));
        }
        base.validate()?;
        let evaluator = base.evaluator()?;
        Ok(Self {
            base: base.clone(),
            kind,
            evaluator,
            variables,
            objectives,
        })
    }

    /// The design variables.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// The objectives.
    pub fn objectives(&self) -> &[Objective] {
        &self.objectives
    }

    /// The suspension.
    pub fn kind(&self) -> SuspensionKind {
        self.kind
    }

    /// The shared evaluator.
    pub fn evaluator(&self) -> &Evaluator {
        &self.evaluator
    }

    /// The base config.
    pub fn base(&self) -> &Config {
        &self.base
    }

    /// The design of a search-space point.
    pub fn design(&self, x: &[f64]) -> Design {
        self.variables
            .iter()
            .zip(x)
            .map(|(v, &s)| (v.key.clone(), v.value(s)))
            .collect()
    }

    /// The base config's values of the variables (the "initial" design).
    pub fn initial_design(&self) -> Design {
        self.variables
            .iter()
            .map(|v| (v.key.clone(), self.base.get(&v.key).expect("checked key")))
            .collect()
    }

    /// The base config with a design applied, validated.
    pub fn config_of(&self, design: &Design) -> Result<Config, DesignError> {
        let fail = |e: &dyn std::fmt::Display| {
            DesignError(format!(
                "{} design {}: {e}",
                self.kind.label(),
                design_text(design)
            ))
        };
        let mut config = self.base.clone();
        for (k, v) in design {
            config.set_value(k, *v).map_err(|e| fail(&e))?;
        }
        config.validate().map_err(|e| fail(&e))?;
        Ok(config)
    }

    /// All indices of a design.
    pub fn indices(&self, design: &Design) -> Result<Indices, DesignError> {
        let config = self.config_of(design)?;
        let fail = |e: &dyn std::fmt::Display| {
            DesignError(format!(
                "{} design {}: {e}",
                self.kind.label(),
                design_text(design)
            ))
        };
        let car = config.half_car(self.kind).map_err(|e| fail(&e))?;
        self.evaluator.evaluate(&car).map_err(|e| fail(&e))
    }
}

impl Problem for DesignProblem {
    type Error = DesignError;

    fn bounds(&self) -> Bounds {
        let (lower, upper): (Vec<f64>, Vec<f64>) =
            self.variables.iter().map(|v| v.search_bounds()).unzip();
        Bounds::new(lower, upper).expect("bounds checked at construction")
    }

    fn num_objectives(&self) -> usize {
        self.objectives.len()
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, DesignError> {
        let indices = self.indices(&self.design(x))?;
        Ok(Evaluation::unconstrained(
            self.objectives
                .iter()
                .map(|o| o.minimised(&indices))
                .collect(),
        ))
    }
}

/// An optimiser error as a command error: bad settings and unusable checkpoints are input
/// (exit 2); failed evaluations (whose message names the design) are failures (exit 1).
pub fn optim_error(e: OptimError) -> CliError {
    match e {
        OptimError::CheckpointIo { .. }
        | OptimError::CheckpointFormat { .. }
        | OptimError::CheckpointMismatch(_)
        | OptimError::InvalidParameter { .. }
        | OptimError::InvalidBounds(_) => CliError::Input(e.to_string()),
        other => CliError::Failure(other.to_string()),
    }
}

/// Checks a checkpoint before resuming: it exists and parses, and its first stored
/// individual evaluates to the same objectives on `problem` (the executor checks sizes,
/// bounds and algorithm settings; this catches another objective, suspension or base
/// config with the same shape).
pub fn check_resume<P: Problem>(problem: &P, path: &Path) -> Result<(), CliError> {
    if !path.exists() {
        return Err(CliError::Input(format!(
            "--resume {}: no such file",
            path.display()
        )));
    }
    let checkpoint: Checkpoint<Value> = Checkpoint::load(path).map_err(optim_error)?;
    let population: Vec<Individual> = checkpoint
        .state
        .get("population")
        .cloned()
        .and_then(|p| serde_json::from_value(p).ok())
        .ok_or_else(|| {
            CliError::Input(format!(
                "--resume {}: the checkpoint holds no population",
                path.display()
            ))
        })?;
    let Some(first) = population.first() else {
        return Err(CliError::Input(format!(
            "--resume {}: the checkpoint's population is empty",
            path.display()
        )));
    };
    let bounds = problem.bounds();
    if first.x.len() != bounds.len() || first.objectives.len() != problem.num_objectives() {
        return Err(CliError::Input(format!(
            "--resume {}: the checkpoint is for a problem with {} variables and {} objectives, \
             this run has {} and {}",
            path.display(),
            first.x.len(),
            first.objectives.len(),
            bounds.len(),
            problem.num_objectives()
        )));
    }
    let now = problem.evaluate(&first.x).map_err(|e| {
        CliError::Input(format!(
            "--resume {}: a stored design no longer evaluates: {e}",
            path.display()
        ))
    })?;
    let same = now
        .objectives
        .iter()
        .zip(&first.objectives)
        .all(|(a, b)| a.to_bits() == b.to_bits());
    if !same {
        return Err(CliError::Input(format!(
            "--resume {}: the checkpoint was made with another objective, suspension or config \
             (a stored design evaluates to {:?}, the checkpoint says {:?})",
            path.display(),
            now.objectives,
            first.objectives
        )));
    }
    Ok(())
}

/// An evaluated design.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignPoint {
    /// Config keys and values.
    pub design: Design,
    /// All indices.
    pub indices: Indices,
}

impl DesignPoint {
    /// `{"design": {key: value…}, "indices": {…}}`.
    pub fn to_json(&self) -> Value {
        json!({
            "design": design_json(&self.design),
            "indices": indices_only_json(&self.indices),
        })
    }
}

/// A design as a JSON object keyed by config keys.
pub fn design_json(design: &Design) -> Value {
    Value::Object(
        design
            .iter()
            .map(|(k, v)| (k.clone(), json!(v)))
            .collect::<Map<String, Value>>(),
    )
}

/// Everything that defines a single-objective run besides the base config.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeSettings {
    /// The suspension.
    pub suspension: SuspensionKind,
    /// The objective.
    pub objective: Objective,
    /// The design variables.
    pub variables: Vec<Variable>,
    /// GA population size (at least 4).
    pub population: usize,
    /// Generations after the initial population (at least 1); with `resume`, the total.
    pub generations: usize,
    /// Seed (ignored when resuming: the checkpoint's seed is used).
    pub seed: u64,
    /// Save a checkpoint here after every generation.
    pub checkpoint: Option<PathBuf>,
    /// Continue the run saved here (and checkpoint to `checkpoint`, or to this file).
    pub resume: Option<PathBuf>,
}

impl OptimizeSettings {
    /// The paper's case: its variables and ranges, the default population, generations and
    /// seed, no checkpoint.
    pub fn paper(suspension: SuspensionKind, objective: Objective) -> Self {
        Self {
            suspension,
            objective,
            variables: default_variables(suspension),
            population: DEFAULT_POPULATION,
            generations: DEFAULT_GENERATIONS,
            seed: DEFAULT_SEED,
            checkpoint: None,
            resume: None,
        }
    }

    /// Checks the sizes and variables (one-line input errors).
    pub fn check(&self) -> Result<(), CliError> {
        check_sizes(self.population, self.generations)?;
        for v in &self.variables {
            v.check()?;
        }
        Ok(())
    }

    /// The GA settings: SBX (p_c 0.9, η_c 15), polynomial mutation (p_m 1/n, η_m 20), two
    /// elites, as `hiirs_optim`'s defaults.
    pub fn ga_settings(&self) -> GaSettings {
        GaSettings {
            population_size: self.population,
            ..GaSettings::default()
        }
    }

    /// Whether the variables are the paper's for the suspension (so that the paper's values
    /// are a meaningful comparison).
    pub fn is_paper_case(&self) -> bool {
        same_ranges(&self.variables, &default_variables(self.suspension))
    }
}

/// Whether two variable lists have the same keys and bounds (in log space or not).
pub fn same_ranges(a: &[Variable], b: &[Variable]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.key == y.key && x.lower == y.lower && x.upper == y.upper)
}

/// Checks a population size and a generation count.
pub fn check_sizes(population: usize, generations: usize) -> Result<(), CliError> {
    if population < MIN_POPULATION {
        return Err(CliError::Input(format!(
            "--population {population}: need at least {MIN_POPULATION}"
        )));
    }
    if generations == 0 {
        return Err(CliError::Input(
            "--generations 0: need at least one generation".into(),
        ));
    }
    Ok(())
}

/// The result of [`optimize`].
#[derive(Debug, Clone)]
pub struct OptimizeReport {
    /// The settings of the run (with the seed actually used).
    pub settings: OptimizeSettings,
    /// The base config's design and its indices.
    pub initial: DesignPoint,
    /// The best design found and its indices.
    pub best: DesignPoint,
    /// Generations made (after the initial population, including those before a resume).
    pub generations: usize,
    /// Model evaluations made by the GA (including those before a resume).
    pub evaluations: usize,
    /// One summary per generation, generation 0 first (`best_objectives` are minimised
    /// values: the harvested power is negative there).
    pub history: Vec<GenerationSummary>,
    /// The paper's values for this case, when the variables are the paper's.
    pub paper: Option<PaperCase>,
}

/// Runs the GA on one objective of one suspension; `observer` (e.g. a progress bar) is
/// called after every generation. Checkpoints after every generation when
/// `settings.checkpoint` is set; continues `settings.resume` when set.
pub fn optimize(
    config: &Config,
    settings: &OptimizeSettings,
    observer: Option<&mut dyn Observer>,
) -> Result<OptimizeReport, CliError> {
    settings.check()?;
    let problem = DesignProblem::new(
        config,
        settings.suspension,
        settings.variables.clone(),
        vec![settings.objective],
    )?;
    let initial_design = problem.initial_design();
    let initial = DesignPoint {
        indices: problem
            .indices(&initial_design)
            .map_err(|e| CliError::Input(format!("the initial design: {e}")))?,
        design: initial_design,
    };
    let ga = GeneticAlgorithm::new(settings.ga_settings()).map_err(optim_error)?;
    let mut executor = match &settings.resume {
        Some(path) => {
            check_resume(&problem, path)?;
            Executor::resume(&problem, ga, path).map_err(optim_error)?
        }
        None => Executor::new(&problem, ga, settings.seed),
    };
    if let Some(path) = &settings.checkpoint {
        executor = executor.checkpoint(path);
    }
    executor = executor.termination(Termination::MaxGenerations(settings.generations));
    if let Some(o) = observer {
        executor = executor.observer(o);
    }
    let result = executor.run().map_err(optim_error)?;
    let best = result
        .best
        .first()
        .ok_or_else(|| CliError::Failure("the GA returned no solution".into()))?;
    let best_design = problem.design(&best.x);
    let best = DesignPoint {
        indices: problem
            .indices(&best_design)
            .map_err(|e| CliError::Failure(e.to_string()))?,
        design: best_design,
    };
    let mut used = settings.clone();
    used.seed = result.seed;
    Ok(OptimizeReport {
        paper: if settings.is_paper_case() {
            paper_case(settings.suspension, settings.objective)
        } else {
            None
        },
        settings: used,
        initial,
        best,
        generations: result.generations,
        evaluations: result.evaluations,
        history: result.history,
    })
}

/// The paper's values of one optimisation case (Tables 5, 6, 7 and §5.1.1).
#[derive(Debug, Clone, PartialEq)]
pub struct PaperCase {
    /// Where the values come from.
    pub source: &'static str,
    /// The paper's initial design (config keys).
    pub initial_design: &'static [(&'static str, f64)],
    /// The paper's optimised design (empty when not printed).
    pub design: &'static [(&'static str, f64)],
    /// The paper's initial indices (field names of [`Indices`]).
    pub initial: &'static [(&'static str, f64)],
    /// The paper's optimised indices.
    pub best: &'static [(&'static str, f64)],
}

impl PaperCase {
    /// The paper's optimised value of a design key or index, if printed.
    pub fn best_value(&self, key: &str) -> Option<f64> {
        self.design
            .iter()
            .chain(self.best)
            .find(|(k, _)| *k == key)
            .map(|(_, v)| *v)
    }

    /// The paper's initial value of a design key or index, if printed.
    pub fn initial_value(&self, key: &str) -> Option<f64> {
        self.initial_design
            .iter()
            .chain(self.initial)
            .find(|(k, _)| *k == key)
            .map(|(_, v)| *v)
    }
}

/// Named values.
type Pairs = &'static [(&'static str, f64)];

/// R, D_c, q_m of a HIIRS design of the paper, with their config keys.
const fn hiirs_design(p: [f64; 3]) -> [(&'static str, f64); 3] {
    let k = paper::HIIRS_KEYS;
    [(k[0], p[0]), (k[1], p[1]), (k[2], p[2])]
}

/// `C_e` and `k_a` of an ARB design of the paper (stored `[k_a, C_e]`), in variable order.
const fn arb_design(p: [f64; 2]) -> [(&'static str, f64); 2] {
    [(TS_DAMPING, p[1]), (ARB_STIFFNESS, p[0])]
}

/// J1, J2, bounce and roll of a Table 5 row (`j` 0: initial, 1: optimised) with J2.
const fn ride_values(r: paper::RideRow, j: usize, j2: f64) -> [(&'static str, f64); 4] {
    [
        ("ride_comfort", r.j1[j]),
        ("road_holding", j2),
        ("bounce_acceleration", r.bounce[j]),
        ("roll_acceleration", r.roll[j]),
    ]
}

/// J1, bounce and roll of an optimised Table 5 row.
const fn optimised_ride(r: paper::RideRow) -> [(&'static str, f64); 3] {
    [
        ("ride_comfort", r.j1[1]),
        ("bounce_acceleration", r.bounce[1]),
        ("roll_acceleration", r.roll[1]),
    ]
}

const HIIRS_INITIAL_DESIGN: Pairs = &hiirs_design(paper::INITIAL_HIIRS_PARAMS);
const HIIRS_INITIAL: Pairs = &ride_values(paper::T5_HIIRS, 0, paper::T6_HIIRS_J2[0]);
const TS_INITIAL_DESIGN: Pairs = &[(TS_DAMPING, paper::INITIAL_DAMPING)];
const TS_INITIAL: Pairs = &ride_values(paper::T5_TS, 0, paper::T6_TS_J2[0]);
const ARB_INITIAL_DESIGN: Pairs =
    &arb_design([paper::INITIAL_ARB_STIFFNESS, paper::INITIAL_DAMPING]);
const ARB_INITIAL: Pairs = &ride_values(paper::T5_ARB, 0, paper::T6_ARB_J2[0]);

// Tables 5 and 7: optimised for ride comfort.
const HIIRS_RIDE_DESIGN: Pairs = &hiirs_design(paper::T5_HIIRS_PARAMS);
const HIIRS_RIDE: Pairs = &ride_values(paper::T5_HIIRS, 1, paper::T7_J2[0]);
const TS_RIDE_DESIGN: Pairs = &[(TS_DAMPING, paper::T5_TS_DAMPING)];
const TS_RIDE: Pairs = &optimised_ride(paper::T5_TS);
const ARB_RIDE_DESIGN: Pairs = &arb_design(paper::T5_ARB_PARAMS);
const ARB_RIDE: Pairs = &optimised_ride(paper::T5_ARB);

// Tables 6 and 7: optimised for road holding.
const HIIRS_ROAD_DESIGN: Pairs = &hiirs_design(paper::T6_HIIRS_PARAMS);
const HIIRS_ROAD: Pairs = &[
    ("road_holding", paper::T6_HIIRS_J2[1]),
    ("ride_comfort", paper::T7_J1[1]),
];
const TS_ROAD_DESIGN: Pairs = &[(TS_DAMPING, paper::T6_TS_DAMPING)];
const TS_ROAD: Pairs = &[("road_holding", paper::T6_TS_J2[1])];
const ARB_ROAD_DESIGN: Pairs = &arb_design(paper::T6_ARB_PARAMS);
const ARB_ROAD: Pairs = &[("road_holding", paper::T6_ARB_J2[1])];

// §5.1.1: optimised for roll.
const HIIRS_ROLL: Pairs = &[("roll_acceleration", paper::ROLL_OPTIMUM[0])];
const ARB_ROLL: Pairs = &[("roll_acceleration", paper::ROLL_OPTIMUM[1])];

/// The paper's values for a suspension and objective, where it reports that case.
pub fn paper_case(kind: SuspensionKind, objective: Objective) -> Option<PaperCase> {
    use Objective::*;
    use SuspensionKind::*;
    let (initial_design, initial) = match kind {
        Hiirs => (HIIRS_INITIAL_DESIGN, HIIRS_INITIAL),
        Ts => (TS_INITIAL_DESIGN, TS_INITIAL),
        Arb => (ARB_INITIAL_DESIGN, ARB_INITIAL),
    };
    let (source, design, best): (&str, Pairs, Pairs) = match (kind, objective) {
        (Hiirs, RideComfort) => ("Tables 5 and 7", HIIRS_RIDE_DESIGN, HIIRS_RIDE),
        (Ts, RideComfort) => ("Table 5", TS_RIDE_DESIGN, TS_RIDE),
        (Arb, RideComfort) => ("Table 5", ARB_RIDE_DESIGN, ARB_RIDE),
        (Hiirs, RoadHolding) => ("Tables 6 and 7", HIIRS_ROAD_DESIGN, HIIRS_ROAD),
        (Ts, RoadHolding) => ("Table 6", TS_ROAD_DESIGN, TS_ROAD),
        (Arb, RoadHolding) => (
            "Table 6 (its k_a 7.5898e4 lies outside its own range)",
            ARB_ROAD_DESIGN,
            ARB_ROAD,
        ),
        (Hiirs, RollAcceleration) => ("§5.1.1", &[], HIIRS_ROLL),
        (Arb, RollAcceleration) => ("§5.1.1", &[], ARB_ROLL),
        _ => return None,
    };
    Some(PaperCase {
        source,
        initial_design,
        design,
        initial,
        best,
    })
}

/// Formats a number with 4 significant digits (scientific when small or large).
pub fn fmt_value(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-2..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.3e}")
    }
}

/// Shortest form of a bound: `0.5`, `300`, `5e-6`.
fn fmt_bound(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// The readable report of `hiirs optimize`: the initial and the optimised design with their
/// indices, as in the paper's Tables 5 and 6, with the paper's values beside ours when the
/// run is one of its cases.
pub fn render_table(report: &OptimizeReport) -> String {
    let s = &report.settings;
    let mut out = format!(
        "{} minimising {}{} — GA population {}, {} generations, {} evaluations, seed {}\n",
        s.suspension.label(),
        if s.objective.maximised() { "−" } else { "" },
        s.objective.label(),
        s.population,
        report.generations,
        report.evaluations,
        s.seed
    );
    let paper = report.paper.as_ref();
    let mut header = vec!["quantity", "range", "initial", "optimised"];
    if paper.is_some() {
        header.extend(["paper initial", "paper optimised"]);
    }
    let cell = |v: Option<f64>| v.map(fmt_value).unwrap_or_else(|| "—".into());
    let mut rows: Vec<Vec<String>> = Vec::new();
    for (k, v) in s.variables.iter().enumerate() {
        let mut row = vec![
            format!("{} ({})", v.symbol(), v.key),
            format!(
                "[{}, {}]{}",
                fmt_bound(v.lower),
                fmt_bound(v.upper),
                if v.log { " log" } else { "" }
            ),
            fmt_value(report.initial.design[k].1),
            fmt_value(report.best.design[k].1),
        ];
        if let Some(p) = paper {
            row.push(cell(p.initial_value(&v.key)));
            row.push(cell(p.best_value(&v.key)));
        }
        rows.push(row);
    }
    let shown: Vec<Objective> = Objective::ALL
        .into_iter()
        .filter(|o| s.suspension == SuspensionKind::Hiirs || !o.maximised())
        .collect();
    for o in shown {
        let mut row = vec![
            format!("{}{}", o.label(), if o == s.objective { " *" } else { "" }),
            String::new(),
            fmt_value(o.value(&report.initial.indices)),
            fmt_value(o.value(&report.best.indices)),
        ];
        if let Some(p) = paper {
            row.push(cell(p.initial_value(o.key())));
            row.push(cell(p.best_value(o.key())));
        }
        rows.push(row);
    }
    out.push_str(&text_table(&header, &rows));
    if let Some(p) = paper {
        out.push_str(&format!(
            "paper: Guo et al. 2023, {}; MODEL.md §7 lists the expected gaps (the paper's \
             initial column is not reproducible)\n",
            p.source
        ));
    }
    out
}

/// The JSON of `hiirs optimize --json`: `suspension`, `objective`, `seed`, `evaluations`,
/// `generations`, `population`, `variables` (key, lower, upper, log), `initial` and `best`
/// (`{"design": {key: value}, "indices": {…}}`) and, for a paper case, `paper` (`source`,
/// `design`, `indices`).
pub fn report_json(report: &OptimizeReport) -> Value {
    let s = &report.settings;
    let mut v = json!({
        "suspension": s.suspension.name(),
        "objective": s.objective.key(),
        "seed": s.seed,
        "evaluations": report.evaluations,
        "generations": report.generations,
        "population": s.population,
        "variables": s.variables.iter().map(|v| json!({
            "key": v.key, "lower": v.lower, "upper": v.upper, "log": v.log,
        })).collect::<Vec<_>>(),
        "initial": report.initial.to_json(),
        "best": report.best.to_json(),
    });
    if let Some(p) = &report.paper {
        let obj = |pairs: &[(&str, f64)]| {
            Value::Object(
                pairs
                    .iter()
                    .map(|(k, v)| (k.to_string(), json!(v)))
                    .collect(),
            )
        };
        v["paper"] = json!({
            "source": p.source,
            "design": obj(p.design),
            "indices": obj(p.best),
        });
    }
    v
}

/// `hiirs optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// Suspension whose parameters are optimised.
    #[arg(long, value_enum)]
    pub suspension: OptimizeSuspension,
    /// Index to optimise (minimised; harvested_power is maximised).
    #[arg(long, value_enum)]
    pub objective: Objective,
    /// Design variables, comma-separated config keys [default: the paper's: TS
    /// traditional.damping; ARB traditional.damping, anti_roll_bar.stiffness; HIIRS
    /// hiirs.external_resistance, hiirs.cylinder_bore, hiirs.motor_displacement].
    #[arg(long, value_delimiter = ',', value_name = "KEY,KEY,...")]
    pub variables: Vec<String>,
    /// Range of a variable, `KEY=LO:HI` (repeatable) [default: the paper's ranges; required
    /// for other keys].
    #[arg(long = "bounds", value_name = "KEY=LO:HI")]
    pub bounds: Vec<String>,
    /// Search variables whose range spans ≥ 2 decades in ln x (off, as in the paper).
    #[arg(long)]
    pub log_space: bool,
    /// GA population size (≥ 4). The defaults (40 × 60 = 2440 evaluations, ≈ 0.2–0.5 s for
    /// HIIRS on one core) converge robustly on the paper's cases.
    #[arg(long, default_value_t = DEFAULT_POPULATION, value_name = "N")]
    pub population: usize,
    /// Generations after the initial population (≥ 1); with --resume, the total to reach.
    #[arg(long, default_value_t = DEFAULT_GENERATIONS, value_name = "G")]
    pub generations: usize,
    /// Seed of the GA (printed and written in outputs).
    #[arg(long, default_value_t = DEFAULT_SEED, value_name = "S")]
    pub seed: u64,
    /// Continue the run checkpointed in FILE (its seed is used; checkpoints go on to FILE
    /// unless --checkpoint is given).
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Save a checkpoint to FILE after every generation (atomically).
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

impl OptimizeSettings {
    /// Settings from the command line.
    pub fn from_args(args: &OptimizeArgs) -> Result<Self, CliError> {
        let suspension = args.suspension.kind();
        let settings = Self {
            suspension,
            objective: args.objective,
            variables: variables_from_args(
                suspension,
                &args.variables,
                &args.bounds,
                args.log_space,
            )?,
            population: args.population,
            generations: args.generations,
            seed: args.seed,
            checkpoint: args.checkpoint.clone(),
            resume: args.resume.clone(),
        };
        settings.check()?;
        Ok(settings)
    }
}

/// A progress bar over the generations showing the evaluations and a value of the summary.
pub struct ProgressObserver {
    bar: indicatif::ProgressBar,
    describe: Box<dyn Fn(&GenerationSummary) -> String>,
}

impl ProgressObserver {
    /// A bar for `generations` generations (hidden when `quiet` or not on a terminal);
    /// `describe` renders the message of a generation.
    pub fn new(
        generations: usize,
        quiet: bool,
        describe: Box<dyn Fn(&GenerationSummary) -> String>,
    ) -> Self {
        Self {
            bar: progress_bar(generations as u64, "", quiet),
            describe,
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Observer for ProgressObserver {
    fn observe(&mut self, summary: &GenerationSummary, _population: &[Individual]) {
        self.bar.set_position(summary.generation as u64);
        self.bar.set_message((self.describe)(summary));
    }
}

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &OptimizeArgs) -> Result<(), CliError> {
    let config = load_config(global)?;
    let settings = OptimizeSettings::from_args(args)?;
    let objective = settings.objective;
    let mut progress = ProgressObserver::new(
        settings.generations,
        global.quiet,
        Box::new(move |s| {
            let best = s
                .best_objectives
                .as_ref()
                .and_then(|b| b.first())
                .map(|&v| if objective.maximised() { -v } else { v });
            format!(
                "gen {} · {} evals · best {}",
                s.generation,
                s.evaluations,
                best.map(fmt_value).unwrap_or_else(|| "—".into())
            )
        }),
    );
    let report = optimize(&config, &settings, Some(&mut progress));
    progress.finish();
    let report = report?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report_json(&report)).expect("serialisable")
        );
    } else {
        print!("{}", render_table(&report));
    }
    Ok(())
}
