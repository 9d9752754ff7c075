//! Running one simulation: road input, integration, recorded time histories, the indices
//! computed from them (docs/model.md §3 weighting applied to the spectra of the simulated
//! accelerations) and the energy balance.

use std::f64::consts::PI;

use hiirs_model::{CorneringParams, Suspension, SuspensionKind, VehicleParams};
use hiirs_spectra::synthesis::{synthesize, RoadInput, SynthesisOptions, Tracks};
use hiirs_spectra::{Band, RoadParams, RoadSpectrum};
use serde::Serialize;

use crate::integrate::{integrate, Quadrature, Settings, Stats};
use crate::model::{Excitation, LateralAcceleration, LateralLoad, System};
use crate::{NonlinearParams, SimError};

pub use crate::record::{
    cavitation_share, indices_of, iso_we, iso_wk, Record, SimIndices, Weighting,
};

/// The input driving a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "lowercase", tag = "kind")]
pub enum InputSpec {
    /// The seeded random two-track road of docs/model.md §2.
    Road,
    /// A harmonic input.
    Sine {
        /// Frequency, Hz.
        frequency: f64,
        /// Amplitude, m.
        amplitude: f64,
        /// Tracks.
        tracks: Tracks,
    },
    /// A step (raised-cosine rise over 10 ms) at t = 0.1 s.
    Step {
        /// Height, m.
        height: f64,
        /// Tracks.
        tracks: Tracks,
    },
    /// A half-cosine bump of height and length, driven over at the road speed, at t = 0.1 s.
    Bump {
        /// Height, m.
        height: f64,
        /// Length, m.
        length: f64,
        /// Tracks.
        tracks: Tracks,
    },
    /// The step steer on a flat road (docs/model.md §11): the lateral acceleration rises as a
    /// raised cosine from 0 at the start of the record (t = 0, not [`INPUT_START`]: the
    /// step's figures are timed from it) to its steady value and stays there; the record's
    /// length is the scenario's duration, not the step's own `duration`.
    Cornering(CorneringParams),
}

/// When the step and the bump begin, s from the start of the record.
pub const INPUT_START: f64 = 0.1;

/// Rise time of the step (a raised cosine), s.
pub const STEP_RISE_TIME: f64 = 0.01;

impl InputSpec {
    /// The shortest record that holds this input whole, s: one period of a sine; the step
    /// with its rise, or the bump driven over at `road`'s speed, after [`INPUT_START`]; for
    /// the random road one period of the band's lowest frequency, `1/f_min` (the synthesis
    /// needs a bin at or below `f_min`).
    pub fn minimum_duration(&self, road: &RoadParams, band: &Band) -> f64 {
        match *self {
            InputSpec::Road => 1.0 / band.f_min,
            InputSpec::Sine { frequency, .. } => 1.0 / frequency,
            InputSpec::Step { .. } => INPUT_START + STEP_RISE_TIME,
            InputSpec::Bump { length, .. } => INPUT_START + length / road.speed(),
            InputSpec::Cornering(step) => step.rise_time,
        }
    }
}

/// The highest sine the records resolve, Hz: their Nyquist frequency, half of
/// `simulation.output_rate` (the integrator's steps are at most one output interval, and a
/// sine above it would alias into the band of the indices).
pub fn sine_frequency_limit(nonlinear: &NonlinearParams) -> f64 {
    0.5 * nonlinear.output_rate
}

/// Everything one simulation needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The car.
    pub vehicle: VehicleParams,
    /// The suspension.
    pub suspension: Suspension,
    /// The road (spectrum and speed).
    pub road: RoadParams,
    /// The index band.
    pub band: Band,
    /// Nonlinear and integration parameters.
    pub nonlinear: NonlinearParams,
    /// The input.
    pub input: InputSpec,
    /// Seed of the road synthesis.
    pub seed: u64,
    /// Length of the analysed record, s (the random road's period).
    pub duration: f64,
    /// Acceleration weighting for `J1`.
    pub weighting: Weighting,
}

impl Scenario {
    /// A scenario with the defaults of the parameters and the duration of `nonlinear`.
    pub fn new(vehicle: VehicleParams, suspension: Suspension, input: InputSpec) -> Self {
        let nonlinear = NonlinearParams::default();
        Scenario {
            vehicle,
            suspension,
            road: RoadParams::default(),
            band: Band::default(),
            nonlinear,
            input,
            seed: 0,
            duration: nonlinear.duration,
            weighting: Weighting::Paper,
        }
    }
}

/// Energy balance over the whole run (warm-up included): `input = dissipated + harvested +
/// Δstored + residual`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct EnergyBalance {
    /// Work done by the road (or the rig), J.
    pub input: f64,
    /// Dissipated energy (tires, dampers, pipes, valves, motor, generator winding), J.
    pub dissipated: f64,
    /// Energy delivered to the external load, J.
    pub harvested: f64,
    /// Change of stored energy (kinetic, springs, tires, fluid, gas, rotor), J.
    pub stored_change: f64,
    /// `input − dissipated − harvested − stored_change`, J.
    pub residual: f64,
    /// `residual / input`.
    pub relative_residual: f64,
}

/// The result of one simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimResult {
    /// Suspension simulated.
    pub suspension: SuspensionKind,
    /// Seed of the road.
    pub seed: u64,
    /// Analysed record length, s.
    pub duration: f64,
    /// Warm-up before the record, s.
    pub warmup: f64,
    /// Output sample interval, s.
    pub dt: f64,
    /// Time histories.
    #[serde(skip)]
    pub record: Record,
    /// Indices.
    pub indices: SimIndices,
    /// Energy balance.
    pub energy: EnergyBalance,
    /// Integrator work.
    pub stats: Stats,
    /// The step steer's figures (docs/model.md §11), for the cornering input.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step_steer: Option<crate::cornering::StepSteer>,
}

/// The excitation and timing `(excitation, t_start, record length, periodic)` of a scenario.
fn excitation(s: &Scenario) -> Result<(RoadInput, f64, f64, bool), SimError> {
    let nl = &s.nonlinear;
    let start = INPUT_START;
    Ok(match s.input {
        InputSpec::Road => {
            let spectrum = RoadSpectrum::new(s.road)?;
            let profile = synthesize(
                &spectrum,
                &SynthesisOptions {
                    dt: 1.0 / nl.road_rate,
                    duration: s.duration,
                    band: s.band,
                    taper_start: None,
                    seed: s.seed,
                },
            )?;
            let period = profile.period();
            (RoadInput::Random(profile), -nl.warmup, period, true)
        }
        InputSpec::Sine {
            frequency,
            amplitude,
            tracks,
        } => (
            RoadInput::Harmonic {
                frequency,
                amplitude,
                tracks,
            },
            0.0,
            s.duration,
            false,
        ),
        InputSpec::Step { height, tracks } => (
            RoadInput::Step {
                height,
                start,
                rise_time: STEP_RISE_TIME,
                tracks,
            },
            0.0,
            s.duration,
            false,
        ),
        InputSpec::Bump {
            height,
            length,
            tracks,
        } => (
            RoadInput::Bump {
                height,
                length,
                speed: s.road.speed(),
                start,
                tracks,
            },
            0.0,
            s.duration,
            false,
        ),
        InputSpec::Cornering(_) => (flat_road(), 0.0, s.duration, false),
    })
}

/// A flat road (a sine of zero amplitude).
fn flat_road() -> RoadInput {
    RoadInput::Harmonic {
        frequency: 1.0,
        amplitude: 0.0,
        tracks: Tracks::InPhase,
    }
}

fn check_input(s: &Scenario) -> Result<(), SimError> {
    let bad = |name, value: f64, expected| SimError::InvalidParameter {
        name,
        value,
        expected,
    };
    if !(s.duration.is_finite() && s.duration > 0.0) {
        return Err(bad("duration", s.duration, "a finite duration > 0 s"));
    }
    match s.input {
        InputSpec::Road => {}
        InputSpec::Sine {
            frequency,
            amplitude,
            ..
        } => {
            if !(frequency.is_finite() && frequency > 0.0) {
                return Err(bad("frequency", frequency, "a finite frequency > 0 Hz"));
            }
            if frequency >= sine_frequency_limit(&s.nonlinear) {
                return Err(bad(
                    "frequency",
                    frequency,
                    "a frequency below the records' Nyquist frequency, simulation.output_rate / 2",
                ));
            }
            if !amplitude.is_finite() {
                return Err(bad("amplitude", amplitude, "a finite amplitude"));
            }
        }
        InputSpec::Step { height, .. } => {
            if !height.is_finite() {
                return Err(bad("height", height, "a finite height"));
            }
        }
        InputSpec::Bump { height, length, .. } => {
            if !height.is_finite() {
                return Err(bad("height", height, "a finite height"));
            }
            if !(length.is_finite() && length > 0.0) {
                return Err(bad("length", length, "a finite length > 0 m"));
            }
        }
        // The step's keys are the user's input: a bad one is an invalid parameter.
        InputSpec::Cornering(step) => CorneringParams {
            duration: s.duration,
            ..step
        }
        .validate()
        .map_err(|e| match e {
            hiirs_model::ModelError::InvalidParameter {
                name,
                value,
                expected,
            } => SimError::InvalidParameter {
                name,
                value,
                expected,
            },
            other => SimError::Model(other),
        })?,
    }
    if s.duration < s.input.minimum_duration(&s.road, &s.band) {
        return Err(bad(
            "duration",
            s.duration,
            "a record holding the whole input (one period of a sine, the step or bump after \
             0.1 s, the lateral acceleration's rise, 1/road.f_min for the road)",
        ));
    }
    Ok(())
}

/// The explicit method's mean step below which a simulation goes on with the BDF, s. On the
/// HIIRS road an explicit step costs about a third of a BDF step (5–6 µs against 15–17 µs
/// measured back to back: 3.1 right-hand sides and no factorisation, against 3.6 right-hand
/// sides, a third of a factorisation and three LU solves; `docs/nonlinear.md`, Speed), and the
/// BDF's steps there average 290 µs: below about 100 µs the explicit method would cost more.
/// (The paper's HIIRS road never reaches the floor: its explicit steps average 190 µs.)
pub const EXPLICIT_STEP_FLOOR: f64 = 1e-4;

/// Integrates `system` from `t0` over `[t0, t0 + n_warm·dt]` unrecorded, then records
/// `samples` outputs at `dt`, calling `record` with each `(t, state)` read off the
/// integrator's interpolant; returns the energy balance and the integrator statistics.
///
/// The integrator ([`crate::integrate`]) is the explicit Bogacki–Shampine 3(2) (SSPRK(4,3)
/// where its steps are held by stability and four stages cost less), which goes on
/// with diffsol's BDF where its steps fall below [`EXPLICIT_STEP_FLOOR`], with the relative
/// tolerance `simulation.relative_tolerance`, the absolute tolerances [`System::scales`] ×
/// that, and steps of at most the output interval `dt` (so that no input feature shorter than
/// the records resolve — a step's rise, a bump — can fall between two steps). The powers of
/// the energy balance (road input, dissipated, harvested) are integrated by the same method
/// as output equations of the solution.
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate_system(
    system: &System,
    nonlinear: &NonlinearParams,
    t0: f64,
    dt: f64,
    warm_steps: usize,
    samples: usize,
    mut record: impl FnMut(f64, &[f64]),
    progress: Option<&(dyn Fn(f64) + Sync)>,
) -> Result<(EnergyBalance, Stats), SimError> {
    let rtol = nonlinear.relative_tolerance;
    let settings = Settings {
        rtol,
        atol: system.scales().iter().map(|s| s * rtol).collect(),
        h0: 1e-4,
        h_max: dt,
        h_min: dt * 1e-9,
        explicit_step_floor: EXPLICIT_STEP_FLOOR,
    };
    let y0 = system.equilibrium();
    let stored0 = system.aux(t0, &y0).stored_energy;
    let total = warm_steps + samples;
    let t_end = t0 + total as f64 * dt;
    let powers = |t: f64, y: &[f64], dy: &mut [f64], q: &mut [f64]| {
        q.copy_from_slice(&system.powers(t, y, dy));
    };
    let mut state = vec![0.0; y0.len()];
    // The next output index; outputs are read off the steps' interpolants.
    let mut next = warm_steps;
    if next == 0 {
        record(t0, &y0);
        next = 1;
    }
    let outcome = integrate(
        system,
        t0,
        &y0,
        t_end,
        &settings,
        Some(Quadrature {
            dim: 3,
            integrand: &powers,
            with_derivatives: true,
        }),
        |step| {
            while next < total {
                let tau = t0 + next as f64 * dt;
                if tau > step.t + 1e-9 * dt {
                    break;
                }
                step.interpolate(tau, &mut state);
                record(tau, &state);
                next += 1;
                if let Some(p) = progress {
                    if next.is_multiple_of(64) {
                        p(next as f64 / total as f64);
                    }
                }
            }
        },
    )?;
    if let Some(p) = progress {
        p(1.0);
    }
    let [input, dissipated, harvested] = [0, 1, 2].map(|i| outcome.integrals[i]);
    let stored_change = system.aux(t_end, &outcome.y).stored_energy - stored0;
    let residual = input - dissipated - harvested - stored_change;
    Ok((
        EnergyBalance {
            input,
            dissipated,
            harvested,
            stored_change,
            residual,
            relative_residual: if input != 0.0 { residual / input } else { 0.0 },
        },
        outcome.stats,
    ))
}

/// The model of a scenario and the time grid `simulate` integrates it on: the warm-up of
/// `warm_steps` output intervals from `t0`, then `samples` recorded outputs at `dt`, all from
/// the static equilibrium [`System::equilibrium`]. For driving the same problem with another
/// integrator (the diffsol comparison, `docs/nonlinear.md`).
#[derive(Debug, Clone)]
pub struct Setup {
    /// The model with its excitation (the synthesised road, or the deterministic input).
    pub system: System,
    /// Start time of the integration (the warm-up's start), s.
    pub t0: f64,
    /// Output interval, s.
    pub dt: f64,
    /// Output intervals of warm-up before the record.
    pub warm_steps: usize,
    /// Recorded outputs.
    pub samples: usize,
    /// Analysed record length, s.
    pub length: f64,
}

/// Validates a scenario and builds its model and time grid, as [`simulate`] does.
pub fn setup(s: &Scenario) -> Result<Setup, SimError> {
    s.nonlinear.validate()?;
    s.band.validate_on(&s.road)?;
    check_input(s)?;
    crate::budget::check(s, 1, 1)?;
    let (input, t0, length, periodic) = excitation(s)?;
    let mut system = System::new(
        &s.vehicle,
        &s.suspension,
        &s.nonlinear,
        Excitation::Road(input),
    )?;
    if let InputSpec::Cornering(step) = s.input {
        let step = LateralAcceleration::Step { step, start: 0.0 };
        system = system.with_lateral(LateralLoad::new(&s.vehicle, step));
    }
    let samples = (length * s.nonlinear.output_rate).round().max(2.0) as usize;
    let dt = length / samples as f64;
    let warm_steps = (-t0 / dt).ceil() as usize;
    let t0 = -(warm_steps as f64) * dt;
    // Periodic record: exactly one period; otherwise include the end point.
    let samples = if periodic { samples } else { samples + 1 };
    Ok(Setup {
        system,
        t0,
        dt,
        warm_steps,
        samples,
        length,
    })
}

/// Runs one simulation. `progress`, when given, is called with the completed fraction.
pub fn simulate(
    s: &Scenario,
    progress: Option<&(dyn Fn(f64) + Sync)>,
) -> Result<SimResult, SimError> {
    let Setup {
        system,
        t0,
        dt,
        warm_steps,
        samples,
        length,
    } = setup(s)?;
    let mut rec = Record::default();
    let (energy, stats) = integrate_system(
        &system,
        &s.nonlinear,
        t0,
        dt,
        warm_steps,
        samples,
        |t, y| rec.push(&system, t, y),
        progress,
    )?;
    let mut indices = indices_of(&rec, 1.0 / dt, &s.band, s.weighting);
    indices.cavitation_threshold = s.nonlinear.atmospheric_pressure;
    indices.cavitation_share = cavitation_share(&rec, indices.cavitation_threshold);
    let step_steer = match s.input {
        InputSpec::Cornering(step) => {
            Some(crate::cornering::step_steer(&rec, dt, &step, &s.vehicle))
        }
        _ => None,
    };
    Ok(SimResult {
        suspension: system.kind(),
        seed: s.seed,
        duration: length,
        warmup: -t0,
        dt,
        record: rec,
        indices,
        energy,
        stats,
        step_steer,
    })
}

/// The HIIRS hydraulics alone on a rig with prescribed harmonic strut compression
/// `x_j = s_j a sin(2πft)`: simulates `periods` periods after `settle` periods and returns
/// the first-harmonic mechanical impedance `F̂_j / v̂_j` of each moving strut (N·s/m, complex
/// as `[re, im]`) and the energy balance. Used to compare with the linear strut impedance of
/// docs/model.md §4.
pub fn rig_impedance(
    hiirs: &hiirs_model::HiirsParams,
    nonlinear: &NonlinearParams,
    frequency: f64,
    amplitude: f64,
    sides: [f64; 2],
    settle: usize,
    periods: usize,
) -> Result<([[f64; 2]; 2], EnergyBalance), SimError> {
    let system = System::new(
        &VehicleParams::default(),
        &Suspension::Hiirs(*hiirs),
        nonlinear,
        Excitation::Rig {
            frequency,
            amplitude,
            sides,
        },
    )?;
    let per_period = 256usize;
    let dt = 1.0 / (frequency * per_period as f64);
    let mut acc = [[0.0f64; 2]; 2];
    let mut vel = [[0.0f64; 2]; 2];
    let w = 2.0 * PI * frequency;
    let (energy, _) = integrate_system(
        &system,
        nonlinear,
        0.0,
        dt,
        settle * per_period,
        periods * per_period,
        |t, y| {
            let a = system.aux(t, y);
            let (s, c) = (w * t).sin_cos();
            for j in 0..2 {
                // Fourier coefficient of e^{−iωt}.
                acc[j][0] += a.strut_force[j] * c;
                acc[j][1] -= a.strut_force[j] * s;
                vel[j][0] += a.compression_velocity[j] * c;
                vel[j][1] -= a.compression_velocity[j] * s;
            }
        },
        None,
    )?;
    let mut z = [[0.0; 2]; 2];
    for j in 0..2 {
        let f = num_complex::Complex64::new(acc[j][0], acc[j][1]);
        let v = num_complex::Complex64::new(vel[j][0], vel[j][1]);
        if v.norm() > 0.0 {
            let r = f / v;
            z[j] = [r.re, r.im];
        }
    }
    Ok((z, energy))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `setup` gives the grid and the model `simulate` integrates: the record of another
    /// integrator driven on it directly (`integrate_system`, stepping exactly as `simulate`
    /// does) lines up sample by sample.
    #[test]
    fn setup_is_the_grid_and_model_simulate_integrates() {
        let mut s = Scenario::new(
            VehicleParams::default(),
            Suspension::Traditional(hiirs_model::TraditionalParams::default()),
            InputSpec::Road,
        );
        s.duration = 2.0;
        s.nonlinear.warmup = 0.5;
        let r = simulate(&s, None).unwrap();
        let g = setup(&s).unwrap();
        // One road period at the output rate, recorded from t = 0 after a warm-up of at
        // least `nonlinear.warmup`.
        assert_eq!(
            g.samples,
            (g.length * s.nonlinear.output_rate).round() as usize
        );
        assert!((g.length - s.duration).abs() < 0.01 * s.duration);
        assert!((g.t0 + g.warm_steps as f64 * g.dt).abs() < 1e-12);
        assert!(-g.t0 >= s.nonlinear.warmup && -g.t0 < s.nonlinear.warmup + g.dt);
        assert_eq!(g.samples, r.record.time.len());
        let mut rec = Record::default();
        integrate_system(
            &g.system,
            &s.nonlinear,
            g.t0,
            g.dt,
            g.warm_steps,
            g.samples,
            |t, y| rec.push(&g.system, t, y),
            None,
        )
        .unwrap();
        assert_eq!(rec, r.record);
    }
}
