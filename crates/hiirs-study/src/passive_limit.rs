//! The passive limit (issue 16): the best ride comfort `J1` any passive linear strut network
//! could give this car at a given road holding `J2`, found by NSGA-II over the parameters of a
//! network that is positive real by construction ([`hiirs_model::passive`]), on the same road,
//! spectra and indices as the TS, ARB and HIIRS; and where a design sits against it.
//!
//! The network parameters are searched in `log10` over ranges wide enough to hold every
//! practical strut and, at their lower ends, to reduce to a plain damper (the TS): the other
//! elements then add less than 0.1 % of the car's spring, wheel mass or damping.
//!
//! ```no_run
//! use hiirs_study::passive_limit::{self, PassiveLimitSettings};
//! let config = hiirs_config::Config::default();
//! let settings = PassiveLimitSettings::default();
//! let limit = passive_limit::run(&config, &settings, &hiirs_study::Silent).unwrap();
//! let place = limit.place(0.7938, 2935.3); // the paper's Table 5 HIIRS point
//! println!("{:?} {:?}", place.position, place.distance);
//! ```

use hiirs_config::Config;
use hiirs_model::{
    InerterDamper, MaxwellBranch, PassiveFamily, PassiveNetwork, PassiveStrut, VehicleParams,
    MAX_MAXWELL_BRANCHES,
};
use hiirs_optim::{
    evaluate_designs, Bounds, Evaluation, Executor, Individual, Nsga2, Nsga2Settings, OptimError,
    Problem, Termination,
};
use hiirs_spectra::{Evaluator, Indices, SpectraError};
use serde::{Deserialize, Serialize};

use crate::budget::{SearchSize, SizeOption};
use crate::progress::{GenerationProgress, Progress};
use crate::StudyError;

/// Damping range of every damper, N·s/m (the paper's TS optima are 2438 and 8541).
pub const DAMPING_RANGE: [f64; 2] = [10.0, 1e5];
/// Stiffness range of a Maxwell spring, N/m (the car's spring is 1.12e5, its tire 1.2e6).
pub const STIFFNESS_RANGE: [f64; 2] = [1e2, 1e7];
/// Inertance range of an inerter, kg (the wheel is 105 kg).
pub const INERTANCE_RANGE: [f64; 2] = [0.1, 1e3];
/// Range of the modal family's roll spring, N/m per strut.
pub const ROLL_STIFFNESS_RANGE: [f64; 2] = [10.0, 1e6];
/// The J2 of the paper's Table 5 HIIRS optimum, N: the road holding at which the issue
/// quotes the best passive ride comfort.
pub const PAPER_TABLE5_ROAD_HOLDING: f64 = 2935.3;
/// Frequencies per decade at which every front network is checked to be passive.
const PASSIVITY_POINTS: usize = 400;
/// First and last step of the polishing compass search, decades.
const POLISH_STEPS: [f64; 2] = [0.2, 0.005];
/// Weight of the relative road-holding excess over a cap in the polishing objective: 1 %
/// over the cap costs as much as 0.2 m/s² of ride comfort, so the polished design keeps to it.
const CAP_PENALTY: f64 = 20.0;

/// How the limit is computed.
///
/// ```
/// use hiirs_study::passive_limit::PassiveLimitSettings;
/// assert!(PassiveLimitSettings::default().validate().is_ok());
/// let settings = PassiveLimitSettings { branches: 4, ..Default::default() };
/// let e = settings.validate().unwrap_err();
/// assert!(e.is_input());
/// assert_eq!(
///     e.to_string(),
///     "passive limit: branches = 4 is invalid: expected 1, 2 or 3 Maxwell branches"
/// );
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PassiveLimitSettings {
    /// Per-side or modal networks.
    pub family: PassiveFamily,
    /// Maxwell branches per network, 1 to 3.
    pub branches: usize,
    /// NSGA-II population size.
    pub population: usize,
    /// NSGA-II generations.
    pub generations: usize,
    /// Seed of the first run; restart `k` uses `seed + k`.
    pub seed: u64,
    /// Independent NSGA-II runs whose fronts are merged: the landscape has several basins
    /// (a damper-led and an inerter-led bounce network reach J1 a few % apart), and one run
    /// settles in one of them.
    pub restarts: usize,
    /// Road-holding caps of `best_ride_comfort_at`, N; `None`: the paper's Table 5 J2 and nine
    /// caps spread over the front.
    pub road_holding_caps: Option<Vec<f64>>,
    /// Evaluations of the compass search that polishes the front at each cap and at its
    /// least-`J2` end after NSGA-II (0: no polishing).
    pub polish_evaluations: usize,
}

impl Default for PassiveLimitSettings {
    fn default() -> Self {
        PassiveLimitSettings {
            family: PassiveFamily::Modal,
            branches: 2,
            population: 100,
            generations: 200,
            seed: crate::DEFAULT_SEED,
            restarts: 4,
            road_holding_caps: None,
            polish_evaluations: 1500,
        }
    }
}

impl PassiveLimitSettings {
    /// Checks every setting; the error names the setting and what is expected.
    pub fn validate(&self) -> Result<(), StudyError> {
        let bad = |name: &str, value: usize, expected: &str| {
            Err(invalid(name, &value.to_string(), expected))
        };
        if !(1..=MAX_MAXWELL_BRANCHES).contains(&self.branches) {
            return bad("branches", self.branches, "1, 2 or 3 Maxwell branches");
        }
        if self.population < 4 {
            return bad("population", self.population, "a population of at least 4");
        }
        if self.restarts == 0 {
            return bad("restarts", self.restarts, "at least 1 run");
        }
        if self.generations == 0 {
            return bad("generations", self.generations, "at least 1 generation");
        }
        self.search_size().check()?;
        if let Some(caps) = &self.road_holding_caps {
            if let Some(c) = caps.iter().find(|c| !(c.is_finite() && **c > 0.0)) {
                return Err(invalid(
                    "road_holding_caps",
                    &hiirs_config::echo_number(*c),
                    "finite road-holding caps > 0 N",
                ));
            }
        }
        Ok(())
    }
}

/// Design variables of a network, an upper bound: a spring and, per Maxwell branch, a
/// spring, a damper and an inerter, for each of three networks.
const MAX_NETWORK_VARIABLES: usize = 3 * (1 + 3 * MAX_MAXWELL_BRANCHES);

impl PassiveLimitSettings {
    /// The size of the search for the budget of [`crate::budget`]: `restarts` NSGA-II
    /// runs, set by `--population` and `--generations`.
    fn search_size(&self) -> SearchSize {
        let default = PassiveLimitSettings::default();
        SearchSize {
            population: self.population,
            generations: self.generations,
            runs: self.restarts,
            variables: MAX_NETWORK_VARIABLES,
            non_dominated_sort: true,
            options: vec![
                SizeOption::new("--population", self.population, default.population),
                SizeOption::new("--generations", self.generations, default.generations),
            ],
        }
    }
}

/// The one-line input error of a setting.
fn invalid(name: &str, value: &str, expected: &str) -> StudyError {
    StudyError::Input(format!(
        "passive limit: {name} = {value} is invalid: expected {expected}"
    ))
}

/// One network of the front with its indices.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrontPoint {
    /// The strut network.
    pub network: PassiveStrut,
    /// Its indices on the road (`harvested_power` is 0).
    pub indices: Indices,
}

/// The best passive ride comfort within a road-holding cap.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CapPoint {
    /// The cap on `J2`, N.
    pub road_holding_max: f64,
    /// The limit's `J1` at `J2 ≤` the cap, m/s²; `None` when no network reaches the cap.
    pub ride_comfort: Option<f64>,
}

/// The passive-limit front of a family on one car and road.
///
/// A small search (one short NSGA-II run, no polishing), and a design placed against it:
///
/// ```
/// use hiirs_study::passive_limit::{self, LimitPosition, PassiveLimitSettings};
/// let settings = PassiveLimitSettings {
///     population: 8,
///     generations: 2,
///     restarts: 1,
///     polish_evaluations: 0,
///     road_holding_caps: Some(vec![3000.0]),
///     ..Default::default()
/// };
/// let config = hiirs_config::Config::default();
/// let limit = passive_limit::run(&config, &settings, &hiirs_study::Silent).unwrap();
/// assert!(limit.front.windows(2).all(|w| w[0].indices.road_holding <= w[1].indices.road_holding));
/// assert_eq!(limit.best_ride_comfort_at.len(), 1);
/// let place = limit.place(0.5, 1.0); // a road holding no passive strut reaches
/// assert_eq!(place.position, LimitPosition::OutOfReach);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PassiveLimit {
    /// The family searched.
    pub family: PassiveFamily,
    /// Maxwell branches per network.
    pub branches: usize,
    /// The non-dominated networks in the J1–J2 plane, by increasing `J2`.
    pub front: Vec<FrontPoint>,
    /// The best ride comfort within each road-holding cap.
    pub best_ride_comfort_at: Vec<CapPoint>,
    /// The least `J2` any network of the front reaches, N.
    pub least_road_holding: f64,
}

/// Where a design sits against the limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LimitPosition {
    /// No better than the best passive network at its road holding.
    Within,
    /// Better ride comfort than any passive network at its road holding.
    Beyond,
    /// A road holding no passive network reaches at all.
    OutOfReach,
}

/// A design placed against the limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    /// The design's `J1`, m/s².
    pub ride_comfort: f64,
    /// The design's `J2`, N.
    pub road_holding: f64,
    /// The limit's `J1` at the design's `J2`; `None` when its `J2` is below the least reached.
    pub limit_ride_comfort: Option<f64>,
    /// `J1 / J1_limit − 1`: ≥ 0 within the limit (how much worse than the best passive
    /// strut), < 0 beyond it.
    pub distance: Option<f64>,
    /// `J1_limit / J1 − 1` when beyond the limit (how much better than any passive strut,
    /// the issue's "26 % beyond"), else 0.
    pub beyond_by: Option<f64>,
    /// `J2_least / J2 − 1` when the design's `J2` is below every passive network's, else 0.
    pub road_holding_beyond_by: f64,
    /// The verdict.
    pub position: LimitPosition,
}

/// Number of decision variables of one network with `branches` Maxwell branches:
/// `[c, (k_i, c_i)…, b, b_s, c_s]`.
pub fn network_variables(branches: usize) -> usize {
    4 + 2 * branches
}

/// Number of decision variables of a family (modal: two networks and the roll spring).
pub fn family_variables(family: PassiveFamily, branches: usize) -> usize {
    match family {
        PassiveFamily::PerSide => network_variables(branches),
        PassiveFamily::Modal => 2 * network_variables(branches) + 1,
    }
}

/// The `log10` bounds of the decision variables, in [`decode`]'s order.
pub fn bounds(family: PassiveFamily, branches: usize) -> Result<Bounds, OptimError> {
    let mut ranges = Vec::new();
    let copies = if family == PassiveFamily::Modal { 2 } else { 1 };
    for _ in 0..copies {
        ranges.push(DAMPING_RANGE);
        for _ in 0..branches {
            ranges.push(STIFFNESS_RANGE);
            ranges.push(DAMPING_RANGE);
        }
        ranges.extend([INERTANCE_RANGE, INERTANCE_RANGE, DAMPING_RANGE]);
    }
    if family == PassiveFamily::Modal {
        ranges.push(ROLL_STIFFNESS_RANGE);
    }
    Bounds::new(
        ranges.iter().map(|r| r[0].log10()).collect(),
        ranges.iter().map(|r| r[1].log10()).collect(),
    )
}

fn decode_network(x: &[f64], branches: usize) -> PassiveNetwork {
    let p = |i: usize| 10f64.powf(x[i]);
    PassiveNetwork {
        damping: p(0),
        maxwell: (0..branches)
            .map(|i| MaxwellBranch {
                stiffness: p(1 + 2 * i),
                damping: p(2 + 2 * i),
            })
            .collect(),
        inertance: p(1 + 2 * branches),
        series: InerterDamper {
            inertance: p(2 + 2 * branches),
            damping: p(3 + 2 * branches),
        },
    }
}

/// The strut of the decision vector `x` (`log10` of the parameters, [`bounds`]' order).
pub fn decode(family: PassiveFamily, branches: usize, x: &[f64]) -> PassiveStrut {
    let n = network_variables(branches);
    match family {
        PassiveFamily::PerSide => PassiveStrut::per_side(decode_network(&x[..n], branches)),
        PassiveFamily::Modal => PassiveStrut::modal(
            decode_network(&x[..n], branches),
            decode_network(&x[n..2 * n], branches),
            10f64.powf(x[2 * n]),
        ),
    }
}

/// NSGA-II's view of the search: minimise `[J1, J2]` of the decoded network.
struct LimitProblem<'a> {
    evaluator: &'a Evaluator,
    vehicle: VehicleParams,
    family: PassiveFamily,
    branches: usize,
    bounds: Bounds,
}

impl Problem for LimitProblem<'_> {
    type Error = SpectraError;

    fn bounds(&self) -> Bounds {
        self.bounds.clone()
    }

    fn num_objectives(&self) -> usize {
        2
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, SpectraError> {
        let strut = decode(self.family, self.branches, x);
        let i = self.evaluator.evaluate_passive(&self.vehicle, &strut)?;
        Ok(Evaluation::unconstrained(vec![
            i.ride_comfort,
            i.road_holding,
        ]))
    }
}

/// The passive-limit front of `settings.family` for the vehicle and road of `config`.
/// Every network on the front is checked passive over the config's band. `progress` gets a
/// stage per NSGA-II run (a step per generation) and one for the polishing (a step per
/// target).
pub fn run(
    config: &Config,
    settings: &PassiveLimitSettings,
    progress: &dyn Progress,
) -> Result<PassiveLimit, StudyError> {
    settings.validate()?;
    config.validate()?;
    let evaluator = config.evaluator()?;
    let problem = LimitProblem {
        evaluator: &evaluator,
        vehicle: config.vehicle,
        family: settings.family,
        branches: settings.branches,
        bounds: bounds(settings.family, settings.branches)?,
    };
    let best = search(&problem, settings, progress)?;
    let mut designs: Vec<Vec<f64>> = best.iter().map(|i| i.x.clone()).collect();
    if settings.polish_evaluations > 0 {
        let least = best
            .iter()
            .map(|i| i.objectives[1])
            .fold(f64::INFINITY, f64::min);
        let most = best.iter().map(|i| i.objectives[1]).fold(least, f64::max);
        let targets = polish_targets(settings, least, most);
        progress.stage("polishing the passive limit", targets.len() as u64);
        for target in targets {
            designs.push(polish(
                &problem,
                &best,
                target,
                settings.polish_evaluations,
            )?);
            progress.advance(1);
        }
    }
    designs.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    designs.dedup();
    let mut front = Vec::with_capacity(designs.len());
    for x in designs {
        front.push(front_point(config, &evaluator, settings, &x)?);
    }
    Ok(assemble(settings, front))
}

/// The merged best individuals of the independent NSGA-II runs.
fn search(
    problem: &LimitProblem<'_>,
    settings: &PassiveLimitSettings,
    progress: &dyn Progress,
) -> Result<Vec<Individual>, StudyError> {
    let mut best: Vec<Individual> = Vec::new();
    for k in 0..settings.restarts {
        let algorithm = Nsga2::new(Nsga2Settings {
            population_size: settings.population,
            ..Nsga2Settings::default()
        })?;
        let name = format!(
            "passive limit ({}) run {}/{}",
            settings.family.name(),
            k + 1,
            settings.restarts
        );
        let mut observer = GenerationProgress::new(progress, &name, settings.generations, |s| {
            format!("gen {} · front {}", s.generation, s.front_size)
        });
        let run = Executor::new(problem, algorithm, settings.seed.wrapping_add(k as u64))
            .termination(Termination::MaxGenerations(settings.generations))
            .observer(&mut observer)
            .run()?;
        best.extend(run.best);
    }
    Ok(best)
}

/// A front network decoded from `x`, checked passive over the band, with its indices.
fn front_point(
    config: &Config,
    evaluator: &Evaluator,
    settings: &PassiveLimitSettings,
    x: &[f64],
) -> Result<FrontPoint, StudyError> {
    let band = config.band;
    let decades = (band.f_max / band.f_min).log10().max(1.0);
    let network = decode(settings.family, settings.branches, x);
    network
        .check_passive(
            band.f_min,
            band.f_max,
            (decades * PASSIVITY_POINTS as f64) as usize,
        )
        .map_err(|e| {
            StudyError::Numerical(format!(
                "a network on the passive-limit front failed the passivity check: {e}"
            ))
        })?;
    let indices = evaluator.evaluate_passive(&config.vehicle, &network)?;
    Ok(FrontPoint { network, indices })
}

/// What a polishing run aims at: the least `J2`, or the least `J1` within a `J2` cap.
#[derive(Debug, Clone, Copy)]
enum Target {
    LeastRoadHolding,
    RideComfortWithin(f64),
}

impl Target {
    fn cost(&self, objectives: &[f64]) -> f64 {
        match *self {
            Target::LeastRoadHolding => objectives[1],
            Target::RideComfortWithin(cap) => {
                objectives[0] + CAP_PENALTY * (objectives[1] / cap - 1.0).max(0.0)
            }
        }
    }
}

/// The least-`J2` end and the caps (the ones given, or the Table 5 J2 and nine spread over
/// `[least, most]`).
fn polish_targets(settings: &PassiveLimitSettings, least: f64, most: f64) -> Vec<Target> {
    let mut targets = vec![Target::LeastRoadHolding];
    targets.extend(
        caps(settings, least, most)
            .into_iter()
            .map(Target::RideComfortWithin),
    );
    targets
}

fn caps(settings: &PassiveLimitSettings, least: f64, most: f64) -> Vec<f64> {
    settings.road_holding_caps.clone().unwrap_or_else(|| {
        let mut caps = vec![PAPER_TABLE5_ROAD_HOLDING];
        caps.extend((1..=9).map(|k| least + (most - least) * k as f64 / 9.0));
        caps
    })
}

/// A compass search in `log10` parameter space from the best front member for `target`:
/// all `±h` moves along each axis are evaluated in parallel, the best improving one is taken,
/// and `h` halves when none improves (Kolda, Lewis & Torczon 2003, SIAM Review 45(3), §3).
fn polish(
    problem: &LimitProblem<'_>,
    front: &[Individual],
    target: Target,
    budget: usize,
) -> Result<Vec<f64>, OptimError> {
    let start = front
        .iter()
        .min_by(|a, b| {
            target
                .cost(&a.objectives)
                .total_cmp(&target.cost(&b.objectives))
        })
        .expect("NSGA-II returns a non-empty front");
    let (mut x, mut cost) = (start.x.clone(), target.cost(&start.objectives));
    let (lower, upper) = (problem.bounds.lower(), problem.bounds.upper());
    let mut step = POLISH_STEPS[0];
    let mut spent = 0;
    while step >= POLISH_STEPS[1] && spent + 2 * x.len() <= budget {
        let mut moves = Vec::with_capacity(2 * x.len());
        for i in 0..x.len() {
            for sign in [-1.0, 1.0] {
                let mut y = x.clone();
                y[i] = (y[i] + sign * step).clamp(lower[i], upper[i]);
                if y[i] != x[i] {
                    moves.push(y);
                }
            }
        }
        spent += moves.len();
        let best = evaluate_designs(problem, moves)?
            .into_iter()
            .map(|i| (target.cost(&i.objectives), i.x))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match best {
            Some((c, y)) if c < cost => (x, cost) = (y, c),
            _ => step *= 0.5,
        }
    }
    Ok(x)
}

/// Sorts the front, keeps its non-dominated points and fills the caps.
fn assemble(settings: &PassiveLimitSettings, mut front: Vec<FrontPoint>) -> PassiveLimit {
    front.sort_by(|a, b| a.indices.road_holding.total_cmp(&b.indices.road_holding));
    let mut kept: Vec<FrontPoint> = Vec::with_capacity(front.len());
    for p in front {
        let improves = match kept.last() {
            None => true,
            Some(q) => p.indices.ride_comfort < q.indices.ride_comfort,
        };
        if improves {
            kept.push(p);
        }
    }
    let least = kept
        .first()
        .map_or(f64::INFINITY, |p| p.indices.road_holding);
    let most = kept.last().map_or(least, |p| p.indices.road_holding);
    let caps = caps(settings, least, most);
    let mut limit = PassiveLimit {
        family: settings.family,
        branches: settings.branches,
        front: kept,
        best_ride_comfort_at: Vec::new(),
        least_road_holding: least,
    };
    limit.best_ride_comfort_at = caps
        .into_iter()
        .map(|cap| CapPoint {
            road_holding_max: cap,
            ride_comfort: limit.ride_comfort_limit(cap),
        })
        .collect();
    limit
}

impl PassiveLimit {
    /// The limit's `J1` at `J2 ≤ road_holding`: the front interpolated linearly between its
    /// networks (sorted by `J2`, `J1` falling), flat past its last one; `None` below the least
    /// `J2` reached.
    pub fn ride_comfort_limit(&self, road_holding: f64) -> Option<f64> {
        let points: Vec<(f64, f64)> = self
            .front
            .iter()
            .map(|p| (p.indices.road_holding, p.indices.ride_comfort))
            .collect();
        let first = points.first()?;
        if road_holding < first.0 {
            return None;
        }
        for w in points.windows(2) {
            let ((x0, y0), (x1, y1)) = (w[0], w[1]);
            if road_holding <= x1 {
                let t = if x1 > x0 {
                    (road_holding - x0) / (x1 - x0)
                } else {
                    1.0
                };
                return Some(y0 + t * (y1 - y0));
            }
        }
        points.last().map(|p| p.1)
    }

    /// Places a design of indices `(ride_comfort, road_holding)` against the limit.
    pub fn place(&self, ride_comfort: f64, road_holding: f64) -> Placement {
        let limit = self.ride_comfort_limit(road_holding);
        let distance = limit.map(|l| ride_comfort / l - 1.0);
        let position = match distance {
            None => LimitPosition::OutOfReach,
            Some(d) if d < 0.0 => LimitPosition::Beyond,
            Some(_) => LimitPosition::Within,
        };
        Placement {
            ride_comfort,
            road_holding,
            limit_ride_comfort: limit,
            distance,
            beyond_by: limit.map(|l| (l / ride_comfort - 1.0).max(0.0)),
            road_holding_beyond_by: (self.least_road_holding / road_holding - 1.0).max(0.0),
            position,
        }
    }
}

/// A design placed against the limit (`hiirs bound --designs`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlacedDesign {
    /// Its position among the designs, from 1 (the row of a designs file).
    pub row: usize,
    /// Its suspension.
    pub suspension: hiirs_model::SuspensionKind,
    /// The config values it sets, as given.
    pub parameters: std::collections::BTreeMap<String, String>,
    /// Its indices and where they sit against the limit.
    pub placement: Placement,
}

/// What `hiirs bound` reports: the limit (its keys at the top level) and the designs placed
/// against it (left out when there are none).
///
/// ```
/// use hiirs_study::passive_limit::{self, BoundReport, PassiveLimitSettings};
/// let settings = PassiveLimitSettings {
///     population: 4,
///     generations: 1,
///     restarts: 1,
///     polish_evaluations: 0,
///     ..Default::default()
/// };
/// let config = hiirs_config::Config::default();
/// let limit = passive_limit::run(&config, &settings, &hiirs_study::Silent).unwrap();
/// let report = BoundReport { limit, designs: Vec::new() };
/// let json = serde_json::to_value(&report).unwrap();
/// assert!(json["front"].is_array() && json.get("designs").is_none());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundReport {
    /// The limit.
    #[serde(flatten)]
    pub limit: PassiveLimit,
    /// The designs placed against it.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub designs: Vec<PlacedDesign>,
}

/// Config sections a design placed against the limit may set: its strut. The limit holds
/// for the configuration's car and road; a design with another vehicle, road, band or
/// integration would be compared with a limit it was not measured against.
pub const DESIGN_SECTIONS: [&str; 3] = ["traditional.", "anti_roll_bar.", "hiirs."];

/// Checks that the keys of designs to be placed against the limit set only their strut
/// ([`DESIGN_SECTIONS`]).
pub fn check_design_keys(keys: &[String]) -> Result<(), StudyError> {
    match keys
        .iter()
        .find(|k| !DESIGN_SECTIONS.iter().any(|s| k.starts_with(s)))
    {
        Some(key) => Err(StudyError::Input(format!(
            "column '{key}': a design placed against the passive limit sets only traditional.*, \
             anti_roll_bar.* or hiirs.* keys (the limit holds for the configuration's car and \
             road; change those with --set or --config)"
        ))),
        None => Ok(()),
    }
}
