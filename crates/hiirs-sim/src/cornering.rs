//! The nonlinear model in a corner (docs/model.md §11): the step steer's figures from a
//! simulated record, and the roll gradient at a lateral acceleration, read from a step held
//! until the roll settles.
//!
//! The lateral acceleration itself acts in the model ([`crate::model::LateralLoad`]); the
//! figures are those of `hiirs_model::StepSteerIndices::of`, the same reduction as the
//! linear model's.

use hiirs_model::{CorneringParams, StepSteerHistory, StepSteerIndices, VehicleParams};
use hiirs_model::{GRADIENT_LEVELS_G, STANDARD_GRAVITY};
use rayon::prelude::*;
use serde::Serialize;

use crate::{simulate, InputSpec, Record, Scenario, SimError};

/// The largest drift of the roll over the end of a held step ([`drift`]), as a fraction of
/// the steady roll, for the roll to count as settled: 0.1 %, so that the gradient is read to
/// three figures.
pub const SETTLED_DRIFT: f64 = 1e-3;

/// How many times the hold is doubled, from `cornering.duration`, before a roll that keeps
/// drifting is reported unsettled (4 s → 64 s at the defaults).
pub const HOLD_DOUBLINGS: u32 = 4;

/// The longest hold, s: the longest step-steer record `cornering.duration` admits.
pub const LONGEST_HOLD: f64 = 600.0;

/// The step steer's history in a record sampled at `dt` from the start of the step.
pub fn history(rec: &Record, dt: f64) -> StepSteerHistory {
    StepSteerHistory {
        interval: dt,
        roll: rec.roll.clone(),
        roll_rate: rec.roll_rate.clone(),
        load_transfer: rec.load_transfer.clone(),
    }
}

/// One side's share of the car's weight, `(M/2 + m_l) g`, N: the static load of the outside
/// (left) wheel, against which the load transfer ratio is read (docs/model.md §11).
pub fn static_wheel_load(vehicle: &VehicleParams) -> f64 {
    (0.5 * vehicle.sprung_mass + vehicle.left.unsprung_mass) * STANDARD_GRAVITY
}

/// The step steer's figures of a nonlinear record, with whether its roll settled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepSteer {
    /// The figures (docs/model.md §11).
    #[serde(flatten)]
    pub indices: StepSteerIndices,
    /// How far the roll still moves at the end of the record ([`drift`]).
    pub drift: f64,
    /// Whether the roll settled within the record: its drift is at most [`SETTLED_DRIFT`].
    /// A record that ends before is too short for its steady roll to be the steady state.
    pub settled: bool,
}

/// The step steer's figures of a cornering record sampled at `dt` (docs/model.md §11).
pub fn step_steer(
    rec: &Record,
    dt: f64,
    step: &CorneringParams,
    vehicle: &VehicleParams,
) -> StepSteer {
    let indices = StepSteerIndices::of(&history(rec, dt), step, static_wheel_load(vehicle));
    let drift = drift(&rec.roll);
    StepSteer {
        indices,
        drift,
        settled: drift <= SETTLED_DRIFT,
    }
}

/// The nonlinear roll gradient at one lateral acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RollGradient {
    /// The lateral acceleration of the step, g.
    pub level: f64,
    /// The steady roll per lateral acceleration, deg/g.
    pub gradient: f64,
    /// The steady roll, deg: the mean of the held record's last tenth.
    pub steady_roll: f64,
    /// Whether the roll settled: its [`drift`] is at most [`SETTLED_DRIFT`].
    pub settled: bool,
    /// That drift, as a fraction of the steady roll.
    pub drift: f64,
    /// How long the step was held, s.
    pub hold: f64,
}

/// How far `roll` still moves at the end of its record, relative to its steady value `m₁₀`
/// (the mean of the last tenth): the larger of the last tenth's largest departure from
/// `m₁₀` (an oscillation not yet died out) and the change of the mean from the tenth before,
/// `|m₁₀ − m₉|` (a slow creep). Zero for a roll that does not move at all, infinite for a
/// record too short to have two tenths.
pub fn drift(roll: &[f64]) -> f64 {
    let n = roll.len();
    let tail = n / 10;
    if tail == 0 {
        return f64::INFINITY;
    }
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    let last = mean(&roll[n - tail..]);
    let before = mean(&roll[n - 2 * tail..n - tail]);
    let swing = roll[n - tail..]
        .iter()
        .fold(0.0f64, |m, r| m.max((r - last).abs()));
    let moved = swing.max((last - before).abs());
    if moved == 0.0 {
        // At rest (no roll moment: the centre of gravity on the roll axis).
        return 0.0;
    }
    moved / last.abs()
}

/// The roll gradient of `base`'s car at `level_g` (g): the step of `step` to that lateral
/// acceleration held for `base.duration`, doubled up to [`HOLD_DOUBLINGS`] times (and to at
/// most [`LONGEST_HOLD`]) while the roll still drifts; a roll that drifts after the longest hold is returned with
/// `settled: false`, never as a settled number.
pub fn roll_gradient(
    base: &Scenario,
    step: &CorneringParams,
    level_g: f64,
) -> Result<RollGradient, SimError> {
    let step = CorneringParams {
        lateral_acceleration: level_g * STANDARD_GRAVITY,
        ..*step
    };
    let mut s = base.clone();
    s.input = InputSpec::Cornering(step);
    let mut last = None;
    for _ in 0..=HOLD_DOUBLINGS {
        let r = simulate(&s, None)?;
        let figures = r
            .step_steer
            .expect("a cornering run has step-steer figures");
        let steady_roll = figures.indices.steady_roll;
        let g = RollGradient {
            level: level_g,
            gradient: steady_roll / level_g,
            steady_roll,
            settled: figures.settled,
            drift: figures.drift,
            hold: r.duration,
        };
        if g.settled {
            return Ok(g);
        }
        last = Some(g);
        if 2.0 * s.duration > LONGEST_HOLD {
            break;
        }
        s.duration *= 2.0;
    }
    Ok(last.expect("at least one hold"))
}

/// The roll gradients at [`GRADIENT_LEVELS_G`] (0.3 g and 0.6 g), run in parallel.
pub fn roll_gradients(
    base: &Scenario,
    step: &CorneringParams,
) -> Result<Vec<RollGradient>, SimError> {
    GRADIENT_LEVELS_G
        .par_iter()
        .map(|&g| roll_gradient(base, step, g))
        .collect()
}
