//! The nonlinear time-domain model (`docs/nonlinear.md`) on a seeded random road (docs/model.md
//! §2) or a deterministic input, and the linear-vs-nonlinear comparison over several seeds
//! with 95 % confidence intervals: the settings of a run as plain data, turned into the
//! simulator's [`Scenario`].

use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_sim::cornering::{roll_gradients, RollGradient, StepSteer};
use hiirs_sim::{compare, CompareOptions, Comparison, InputSpec, Scenario, SimResult, Weighting};
use hiirs_spectra::synthesis::Tracks;
use serde::{Deserialize, Serialize};

use crate::progress::Progress;
use crate::StudyError;

/// The input of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InputKind {
    /// Seeded random two-track road of the config's class and speed.
    Road,
    /// Harmonic input (frequency, amplitude, tracks).
    Sine,
    /// Smoothed step (height, tracks).
    Step,
    /// Half-cosine bump (height, length, tracks; default left side only).
    Bump,
    /// The step steer of `[cornering]` on a flat road (docs/model.md §11).
    Cornering,
}

impl std::str::FromStr for InputKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "road" => Ok(InputKind::Road),
            "sine" => Ok(InputKind::Sine),
            "step" => Ok(InputKind::Step),
            "bump" => Ok(InputKind::Bump),
            "cornering" => Ok(InputKind::Cornering),
            other => Err(format!(
                "unknown input '{other}' (expected road, sine, step, bump or cornering)"
            )),
        }
    }
}

/// Parses the tracks a deterministic input excites: `in-phase`, `anti-phase` or `left`.
pub fn parse_tracks(s: &str) -> Result<Tracks, String> {
    match s.trim() {
        "in-phase" => Ok(Tracks::InPhase),
        "anti-phase" => Ok(Tracks::AntiPhase),
        "left" => Ok(Tracks::Left),
        other => Err(format!(
            "unknown tracks '{other}' (expected in-phase, anti-phase or left)"
        )),
    }
}

/// Parses the acceleration weighting of J1: `paper` (the piecewise w_k, w_e of the linear
/// indices) or `iso` (the exact ISO 2631-1 filters).
pub fn parse_weighting(s: &str) -> Result<Weighting, String> {
    match s.trim() {
        "paper" => Ok(Weighting::Paper),
        "iso" => Ok(Weighting::Iso),
        other => Err(format!(
            "unknown weighting '{other}' (expected paper or iso)"
        )),
    }
}

/// What a user asks of one simulation (the options of `hiirs simulate`).
///
/// ```
/// use hiirs_sim::InputSpec;
/// use hiirs_study::simulate::{scenario, InputKind, SimulationRequest};
/// let config = hiirs_config::Config::default();
/// let request = SimulationRequest { input: InputKind::Sine, frequency: 1.5, ..Default::default() };
/// let sine = scenario(&config, &request).unwrap();
/// assert!(matches!(sine.input, InputSpec::Sine { frequency, .. } if frequency == 1.5));
/// assert_eq!(sine.duration, 5.0); // a deterministic input's default
/// let road = scenario(&config, &SimulationRequest::default()).unwrap();
/// assert_eq!(road.duration, config.simulation.duration);
/// let bad = SimulationRequest { frequency: -1.0, ..request };
/// assert!(scenario(&config, &bad).unwrap_err().is_input());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationRequest {
    /// Suspension simulated.
    pub suspension: SuspensionKind,
    /// Input.
    pub input: InputKind,
    /// Analysed duration, s (default: `simulation.duration` for the road,
    /// `cornering.duration` for cornering, 5 s otherwise).
    pub duration: Option<f64>,
    /// Seed of the road synthesis.
    pub seed: u64,
    /// Frequency of the sine, Hz.
    pub frequency: f64,
    /// Amplitude of the sine, m.
    pub amplitude: f64,
    /// Height of the step or bump, m (default 0.02 step, 0.05 bump).
    pub height: Option<f64>,
    /// Length of the bump along the road, m.
    pub length: f64,
    /// Tracks excited by a deterministic input (default in phase; left for the bump).
    pub tracks: Option<Tracks>,
    /// Acceleration weighting of J1.
    pub weighting: Weighting,
}

impl Default for SimulationRequest {
    /// The HIIRS on the seeded road (seed 2023), paper weighting.
    fn default() -> Self {
        Self {
            suspension: SuspensionKind::Hiirs,
            input: InputKind::Road,
            duration: None,
            seed: crate::DEFAULT_SEED,
            frequency: 3.0,
            amplitude: 0.007,
            height: None,
            length: 0.5,
            tracks: None,
            weighting: Weighting::Paper,
        }
    }
}

/// Runs one simulation; `progress` gets the simulated fraction in thousandths.
pub fn run(scenario: &Scenario, progress: &dyn Progress) -> Result<SimResult, StudyError> {
    progress.stage("simulating", 1000);
    let done = std::sync::atomic::AtomicU64::new(0);
    let report = |fraction: f64| {
        let now = (fraction.clamp(0.0, 1.0) * 1000.0) as u64;
        let before = done.fetch_max(now, std::sync::atomic::Ordering::Relaxed);
        if now > before {
            progress.advance(now - before);
        }
    };
    Ok(hiirs_sim::simulate(scenario, Some(&report))?)
}

/// How far the random-road record of `scenario` can measure its car's stationary indices, by
/// the linear frequency-domain model at `config`'s quadrature tolerance
/// (`hiirs_spectra::record`); `None` for a deterministic input.
pub fn record_resolution(
    scenario: &Scenario,
    config: &Config,
) -> Result<Option<hiirs_spectra::RecordResolution>, StudyError> {
    Ok(hiirs_sim::record_resolution(scenario, config.tolerance)?)
}

fn check_finite(name: &str, v: f64, positive: bool) -> Result<(), StudyError> {
    if !v.is_finite() || (positive && v <= 0.0) {
        let what = if positive {
            "a finite value > 0"
        } else {
            "a finite value"
        };
        return Err(StudyError::Input(format!(
            "--{name} {}: expected {what}",
            hiirs_config::echo_number(v)
        )));
    }
    Ok(())
}

/// A sine must lie below the Nyquist frequency of the records
/// ([`hiirs_sim::simulate::sine_frequency_limit`]): above it the records alias it into the
/// band of the indices.
fn check_sine_frequency(config: &Config, frequency: f64) -> Result<(), StudyError> {
    let limit = hiirs_sim::simulate::sine_frequency_limit(&config.simulation);
    if frequency >= limit {
        return Err(StudyError::Input(format!(
            "--frequency {frequency}: expected below {limit} Hz, the Nyquist frequency of the \
             records at simulation.output_rate = {} Hz (raise it to simulate a faster sine)",
            config.simulation.output_rate
        )));
    }
    Ok(())
}

/// A record must hold its whole input ([`InputSpec::minimum_duration`]); a shorter one
/// gives indices of nothing.
pub(crate) fn check_duration(
    duration: f64,
    input: &InputSpec,
    config: &Config,
) -> Result<(), StudyError> {
    if !(duration.is_finite() && duration > 0.0) {
        return Err(StudyError::Input(format!(
            "--duration {}: expected a finite duration > 0 s",
            hiirs_config::echo_number(duration)
        )));
    }
    let minimum = input.minimum_duration(&config.road, &config.band);
    if duration < minimum {
        let what = match input {
            InputSpec::Road => format!(
                "one period of the band's lowest frequency, road.f_min = {} Hz",
                config.band.f_min
            ),
            InputSpec::Sine { frequency, .. } => format!(
                "one period of the {} Hz sine",
                hiirs_config::echo_number(*frequency)
            ),
            InputSpec::Step { .. } => "the step, which starts at 0.1 s and rises over 10 ms".into(),
            InputSpec::Bump { .. } => format!(
                "the bump, which starts at 0.1 s and is driven over at road.speed = {} km/h",
                config.road.speed_kmh
            ),
            InputSpec::Cornering(step) => format!(
                "the lateral acceleration's rise, cornering.rise_time = {} s",
                step.rise_time
            ),
        };
        return Err(StudyError::Input(format!(
            "--duration {}: expected at least {} s, {what}",
            hiirs_config::echo_number(duration),
            rounded(minimum)
        )));
    }
    Ok(())
}

/// A minimum duration for a message: rounded up to four decimals (so that the value shown
/// is accepted), without trailing zeros.
fn rounded(x: f64) -> String {
    let up = (x * 1e4 - 1e-6).ceil() / 1e4;
    let text = format!("{up:.4}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The scenario of the arguments on a config.
pub fn scenario(config: &Config, args: &SimulationRequest) -> Result<Scenario, StudyError> {
    let tracks = |default: Tracks| args.tracks.unwrap_or(default);
    check_finite("frequency", args.frequency, true)?;
    check_finite("amplitude", args.amplitude, false)?;
    check_finite("length", args.length, true)?;
    if let Some(h) = args.height {
        check_finite("height", h, false)?;
    }
    let mut input = match args.input {
        InputKind::Road => InputSpec::Road,
        InputKind::Sine => InputSpec::Sine {
            frequency: args.frequency,
            amplitude: args.amplitude,
            tracks: tracks(Tracks::InPhase),
        },
        InputKind::Step => InputSpec::Step {
            height: args.height.unwrap_or(0.02),
            tracks: tracks(Tracks::InPhase),
        },
        InputKind::Bump => InputSpec::Bump {
            height: args.height.unwrap_or(0.05),
            length: args.length,
            tracks: tracks(Tracks::Left),
        },
        InputKind::Cornering => InputSpec::Cornering(config.cornering),
    };
    if args.input == InputKind::Sine {
        check_sine_frequency(config, args.frequency)?;
    }
    let duration = match (args.duration, args.input) {
        (Some(d), _) => d,
        (None, InputKind::Road) => config.simulation.duration,
        (None, InputKind::Cornering) => config.cornering.duration,
        (None, _) => 5.0,
    };
    if let InputSpec::Cornering(step) = &mut input {
        // The record is the step's: its length is the step's duration.
        step.duration = duration;
        if let (Some(d), Err(_)) = (args.duration, step.validate()) {
            return Err(StudyError::Input(format!(
                "--duration {d}: expected a step steer's record in (0, 600] s, longer than \
                 cornering.rise_time = {} s",
                step.rise_time
            )));
        }
    }
    check_duration(duration, &input, config)?;
    Ok(Scenario {
        vehicle: config.vehicle,
        suspension: config.suspension(args.suspension),
        road: config.road,
        band: config.band,
        nonlinear: config.simulation,
        input,
        seed: args.seed,
        duration,
        weighting: args.weighting,
    })
}

/// The linear-vs-nonlinear comparison of TS and HIIRS for a config (for `reproduce` too).
pub fn compare_config(
    config: &Config,
    seeds: usize,
    first_seed: u64,
    duration: f64,
    progress: &dyn Progress,
) -> Result<Comparison, StudyError> {
    check_duration(duration, &InputSpec::Road, config)?;
    progress.stage("simulating seeds", 2 * seeds as u64);
    let tick = |n: usize| progress.advance(n as u64);
    Ok(compare(
        &config.vehicle,
        &config.suspension(SuspensionKind::Ts),
        &config.suspension(SuspensionKind::Hiirs),
        &config.road,
        &config.band,
        &config.simulation,
        &CompareOptions {
            seeds,
            first_seed,
            duration,
            tolerance: config.tolerance,
        },
        Some(&tick),
    )?)
}

/// The summary of one simulation (`hiirs simulate --json`, `summary.json`).
///
/// ```
/// use hiirs_study::simulate::{self, scenario, InputKind, SimulationRequest, SimulationSummary};
/// let config = hiirs_config::Config::default();
/// let request = SimulationRequest {
///     suspension: hiirs_study::SuspensionKind::Ts,
///     input: InputKind::Sine,
///     duration: Some(0.5),
///     ..Default::default()
/// };
/// let s = scenario(&config, &request).unwrap();
/// let result = simulate::run(&s, &hiirs_study::Silent).unwrap();
/// let summary = SimulationSummary::new(&result, &s, &config);
/// assert_eq!(summary.duration, 0.5);
/// assert!(summary.indices.ride_comfort > 0.0);
/// assert_eq!(summary.parameters.len(), config.values().len());
/// ```
#[derive(Debug, Clone, Serialize)]
pub struct SimulationSummary<'a> {
    /// Suspension simulated.
    pub suspension: SuspensionKind,
    /// Seed of the road.
    pub seed: u64,
    /// The input.
    pub input: &'a InputSpec,
    /// Acceleration weighting of J1.
    pub weighting: Weighting,
    /// Analysed duration, s.
    pub duration: f64,
    /// Warm-up before the analysed record, s.
    pub warmup: f64,
    /// Output step, s.
    pub dt: f64,
    /// The indices of the record.
    pub indices: &'a hiirs_sim::SimIndices,
    /// The energy balance.
    pub energy: &'a hiirs_sim::EnergyBalance,
    /// Integrator statistics.
    pub stats: serde_json::Value,
    /// The step steer's figures and the roll gradients, for the cornering input.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cornering: Option<&'a CorneringSummary>,
    /// How far the random road's record can measure the car's stationary indices
    /// ([`record_resolution`]), for the road input.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub record_resolution: Option<hiirs_spectra::RecordResolution>,
    /// Every config value of the run.
    pub parameters: std::collections::BTreeMap<String, hiirs_config::ParamValue>,
}

impl<'a> SimulationSummary<'a> {
    /// The summary of a result of `scenario` on `config`.
    pub fn new(r: &'a SimResult, s: &'a Scenario, config: &Config) -> Self {
        Self {
            suspension: r.suspension,
            seed: r.seed,
            input: &s.input,
            weighting: s.weighting,
            duration: r.duration,
            warmup: r.warmup,
            dt: r.dt,
            indices: &r.indices,
            energy: &r.energy,
            stats: serde_json::to_value(r.stats).unwrap_or_default(),
            cornering: None,
            record_resolution: None,
            parameters: config.values(),
        }
    }
}

/// A comparison with the config it ran on (`hiirs simulate --compare --json`).
///
/// ```
/// use hiirs_study::simulate::{compare_config, ComparisonSummary};
/// let config = hiirs_config::Config::default();
/// let duration = 1.0 / config.band.f_min; // the shortest record the band allows
/// let comparison = compare_config(&config, 2, 7, duration, &hiirs_study::Silent).unwrap();
/// let summary = ComparisonSummary::new(&comparison, &config);
/// assert_eq!((summary.seeds, summary.duration), (&[7, 8][..], duration));
/// assert!(summary.hiirs.nonlinear.ride_comfort > 0.0);
/// ```
#[derive(Debug, Clone, Serialize)]
pub struct ComparisonSummary<'a> {
    /// TS: linear, nonlinear mean, intervals.
    pub ts: &'a hiirs_sim::KindComparison,
    /// HIIRS.
    pub hiirs: &'a hiirs_sim::KindComparison,
    /// Seeds used.
    pub seeds: &'a [u64],
    /// Record length per seed, s.
    pub duration: f64,
    /// Confidence level of the intervals.
    pub confidence: f64,
    /// Every config value of the run.
    pub parameters: std::collections::BTreeMap<String, hiirs_config::ParamValue>,
}

impl<'a> ComparisonSummary<'a> {
    /// The summary of a comparison on `config`.
    pub fn new(c: &'a Comparison, config: &Config) -> Self {
        Self {
            ts: &c.ts,
            hiirs: &c.hiirs,
            seeds: &c.seeds,
            duration: c.duration,
            confidence: c.confidence,
            parameters: config.values(),
        }
    }
}

/// The nonlinear model in a corner (docs/model.md §11): the step steer's figures and the roll
/// gradients at 0.3 g and 0.6 g (`hiirs simulate --input cornering`).
#[derive(Debug, Clone, Serialize)]
pub struct CorneringSummary {
    /// The step steer's figures (steady_roll, peak_roll, overshoot, settling_time,
    /// peak_roll_rate, peak_load_transfer, load_transfer_ratio) and whether it settled.
    #[serde(flatten)]
    pub step_steer: StepSteer,
    /// Roll gradient at 0.3 g, deg/g; `None` (JSON null) when the roll did not settle
    /// ([`Self::roll_gradients`] has the figure and its drift).
    pub roll_gradient_0_3g: Option<f64>,
    /// Roll gradient at 0.6 g, deg/g; `None` when the roll did not settle.
    pub roll_gradient_0_6g: Option<f64>,
    /// Both gradients with their steady roll, drift and hold.
    pub roll_gradients: Vec<RollGradient>,
}

/// The cornering figures of a cornering run `r` of `scenario` (the roll gradients from two
/// more runs, each a step held until the roll settles); `None` for the other inputs.
///
/// ```
/// use hiirs_study::simulate::{self, cornering_summary, scenario, InputKind, SimulationRequest};
/// let config = hiirs_config::Config::default();
/// let request = SimulationRequest {
///     suspension: hiirs_study::SuspensionKind::Ts,
///     input: InputKind::Cornering,
///     ..Default::default()
/// };
/// let s = scenario(&config, &request).unwrap();
/// let r = simulate::run(&s, &hiirs_study::Silent).unwrap();
/// let c = cornering_summary(&s, &r).unwrap().unwrap();
/// assert!(c.step_steer.settled && c.step_steer.indices.steady_roll > 0.0);
/// let g = c.roll_gradient_0_3g.unwrap();
/// assert!((g / c.roll_gradient_0_6g.unwrap() - 1.0).abs() < 1e-3); // the TS is linear
/// ```
pub fn cornering_summary(
    scenario: &Scenario,
    r: &SimResult,
) -> Result<Option<CorneringSummary>, StudyError> {
    let (InputSpec::Cornering(step), Some(step_steer)) = (scenario.input, r.step_steer) else {
        return Ok(None);
    };
    let gradients = roll_gradients(scenario, &step)?;
    let settled = |k: usize| gradients[k].settled.then_some(gradients[k].gradient);
    Ok(Some(CorneringSummary {
        step_steer,
        roll_gradient_0_3g: settled(0),
        roll_gradient_0_6g: settled(1),
        roll_gradients: gradients,
    }))
}
