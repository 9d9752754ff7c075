//! The linear model's cornering manoeuvres (docs/model.md §11): the step steer of ISO 7401
//! (the time history of roll, roll rate and load transfer under the raised-cosine step of
//! [`CorneringParams`], reduced by [`StepSteerIndices::of`]) and the sine steer (the roll
//! angle per lateral acceleration over frequency).
//!
//! The step steer is exact up to the record's sampling. With `H(ω)` the lateral response
//! ([`HalfCar::lateral_response`]) and `a(t)` the step, the response is split as
//! `y(t) = H(0) a(t) + r(t)`: the steady part follows the input, and the transient `r` is
//! the response to the step's rate `ȧ` (a half-sine pulse of area `a_y` over the rise time,
//! whose spectrum `A(ω)` is known in closed form) through `G(ω) = (H(ω) − H(0))/(jω)`.
//! `r` is causal and dies out, so its periodic image over a window `T_w` is the inverse DFT
//! of `G(ω_n) A(ω_n)/T_w` at `ω_n = 2πn/T_w`; the window doubles until the transient has
//! died out to [`TAIL_TOLERANCE`] of the steady value over its third quarter, so that its
//! wrap onto the record's start is smaller still. The rates follow from `H(ω) A(ω)` the same way.

use std::f64::consts::PI;

use hiirs_model::{
    CorneringParams, HalfCar, LateralResponse, ModelError, StepSteerHistory, StepSteerIndices,
    STANDARD_GRAVITY,
};
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

use crate::SpectraError;
use hiirs_model::C64;

/// Sample interval of the step steer's record, s: 60 samples per period of the wheel hop
/// (about 17 Hz at the defaults), 150 over ISO 7401's 0.15 s rise.
pub const STEP_SAMPLE_INTERVAL: f64 = 1e-3;
/// The smallest FFT window, samples (16.4 s at [`STEP_SAMPLE_INTERVAL`]).
const MIN_WINDOW: usize = 1 << 14;
/// The largest FFT window, samples (70 min): memory is checked before it is taken.
const MAX_WINDOW: usize = 1 << 22;
/// How far the transient may still be from zero over the window's third quarter, relative to
/// the steady value, before the window is long enough.
pub const TAIL_TOLERANCE: f64 = 1e-7;

/// A step steer of the linear model: its sampled history and its figures.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSteer {
    /// Roll, roll rate and load transfer from the start of the step over
    /// `cornering.duration`.
    pub history: StepSteerHistory,
    /// The figures of [`StepSteerIndices::of`].
    pub indices: StepSteerIndices,
}

/// The spectrum `A(ω)` of the step's rate `ȧ(t)`: a half-sine pulse of area `a_y` over the
/// rise time `T` (`ȧ = (a_y α/2) sin(αt)`, `α = π/T`), whose transform is
/// `(a_y α²/2)(1 + e^{−jωT})/(α² − ω²)`, `−j a_y α T/4` at `ω = α`; `a_y` for a jump (`T = 0`).
fn step_rate_spectrum(params: &CorneringParams, omega: f64) -> C64 {
    let (a, t) = (params.lateral_acceleration, params.rise_time);
    if t == 0.0 {
        return C64::new(a, 0.0);
    }
    let alpha = PI / t;
    let denominator = alpha * alpha - omega * omega;
    if denominator.abs() <= 1e-9 * alpha * alpha {
        return C64::new(0.0, -a * alpha * t / 4.0);
    }
    let phase = C64::from_polar(1.0, -omega * t);
    (C64::new(1.0, 0.0) + phase) * (0.5 * a * alpha * alpha / denominator)
}

/// The two outputs the step steer follows per unit `a_y`: the roll angle and the load
/// transfer.
fn outputs(r: &LateralResponse) -> [C64; 2] {
    [r.roll, r.load_transfer]
}

/// The unscaled real inverse DFT of the Hermitian spectrum `half` (`N/2 + 1` bins, the end
/// bins' imaginary parts zero): `x_k = Σ_n X_n e^{+2πink/N}` over all `N` bins.
fn real_ifft_unscaled(half: &mut [C64], n: usize) -> Result<Vec<f64>, SpectraError> {
    let plan = RealFftPlanner::<f64>::new().plan_fft_inverse(n);
    let mut out = plan.make_output_vec();
    plan.process(half, &mut out)
        .map_err(|_| SpectraError::NonFinite {
            what: "step steer (inverse transform)",
        })?;
    Ok(out)
}

/// The decay time of the exponential that carries a jump's discontinuity, s.
const JUMP_DECAY: f64 = 0.1;

/// The transients' jumps at `t = 0` for a step without a ramp, `[roll, load transfer]`:
/// `(H(∞) − H(0)) a_y` (the roll has no feedthrough; the load transfer's geometric part
/// follows the input at once); zero for a ramp, whose transients are continuous.
fn jumps(params: &CorneringParams, steady: &LateralResponse) -> [f64; 2] {
    if params.rise_time > 0.0 {
        return [0.0; 2];
    }
    let a = params.lateral_acceleration;
    [
        -steady.roll.re * a,
        (steady.geometric_load_transfer - steady.load_transfer.re) * a,
    ]
}

/// The transients over one window of `n` samples: `[roll, load transfer]` from `G A` and
/// the roll rate from `H A`, each of `n` samples. A jump `J` in a transient is carried by
/// `q(t) = J (1 + t/τ) e^{−t/τ}` (added in time, its transform
/// `J (1/(jω + 1/τ) + 1/(τ (jω + 1/τ)²))` taken from the spectrum), so that the inverse
/// transform sums a function continuous with its slope (the transients start flat), free of
/// the band limit's ringing; `q(0)` is its value just before the jump, 0, as the input's is.
fn transients(
    car: &HalfCar,
    params: &CorneringParams,
    steady: &LateralResponse,
    n: usize,
) -> Result<[Vec<f64>; 3], SpectraError> {
    let window = n as f64 * STEP_SAMPLE_INTERVAL;
    let bins = n / 2 + 1;
    let zero = C64::new(0.0, 0.0);
    let mut spectra = [vec![zero; bins], vec![zero; bins], vec![zero; bins]];
    let h0 = outputs(steady);
    let jump = jumps(params, steady);
    let carrier = |k: usize, omega: f64| {
        let pole = C64::new(1.0 / JUMP_DECAY, omega);
        jump[k] * (1.0 / pole + 1.0 / (JUMP_DECAY * pole * pole))
    };
    // G(0) = dH/d(jω) at 0, read where its O(ω²) error is far below the window's.
    let probe = 2e-2 * PI / window;
    let slow = outputs(&car.lateral_response(probe)?);
    for k in 0..2 {
        let g0 = ((slow[k] - h0[k]) / C64::new(0.0, probe)).re;
        spectra[k][0] = (g0 * params.lateral_acceleration - carrier(k, 0.0)) / window;
    }
    spectra[2][0] = C64::new(h0[0].re * params.lateral_acceleration / window, 0.0);
    // The Nyquist bin stays zero: the responses there are far below rounding.
    for b in 1..bins - 1 {
        let omega = 2.0 * PI * b as f64 / window;
        let h = outputs(&car.lateral_response(omega)?);
        let a = step_rate_spectrum(params, omega);
        let jw = C64::new(0.0, omega);
        for k in 0..2 {
            spectra[k][b] = ((h[k] - h0[k]) / jw * a - carrier(k, omega)) / window;
        }
        spectra[2][b] = h[0] * a / window;
    }
    let [mut roll, mut load, mut rate] = spectra;
    let mut out = [
        real_ifft_unscaled(&mut roll, n)?,
        real_ifft_unscaled(&mut load, n)?,
        real_ifft_unscaled(&mut rate, n)?,
    ];
    for k in 0..2 {
        if jump[k] != 0.0 {
            for (i, x) in out[k].iter_mut().enumerate().skip(1) {
                let u = i as f64 * STEP_SAMPLE_INTERVAL / JUMP_DECAY;
                *x += jump[k] * (1.0 + u) * (-u).exp();
            }
        }
    }
    Ok(out)
}

/// Whether the transients `[roll, load]` have died out over the window's third quarter to
/// [`TAIL_TOLERANCE`] of the steady values `scale`. (The last samples of the window hold the
/// band limit's small acausal ripple before the step, not the transient's tail.)
fn died_out(transient: &[Vec<f64>; 3], scale: [f64; 2]) -> bool {
    (0..2).all(|k| {
        let x = &transient[k];
        let tail = &x[x.len() / 2..3 * x.len() / 4];
        tail.iter().all(|v| v.abs() <= TAIL_TOLERANCE * scale[k])
    })
}

/// The step steer of `car` under `params` (docs/model.md §11), sampled every
/// [`STEP_SAMPLE_INTERVAL`] over `params.duration`. An error when the car has no steady roll
/// (its roll stiffness does not hold the centre of gravity's weight), when a response is not
/// finite, or when the transient has not died out within a 70-minute window.
pub fn step_steer(car: &HalfCar, params: &CorneringParams) -> Result<StepSteer, SpectraError> {
    params.validate()?;
    let steady = car.lateral_response(0.0)?;
    let samples = (params.duration / STEP_SAMPLE_INTERVAL).round().max(1.0) as usize;
    let scale = outputs(&steady).map(|h| (h.re * params.lateral_acceleration).abs());
    let mut n = MIN_WINDOW.max((2 * samples).next_power_of_two());
    let transient = loop {
        if n > MAX_WINDOW {
            return Err(SpectraError::StepNotSettled {
                window: MAX_WINDOW as f64 * STEP_SAMPLE_INTERVAL,
            });
        }
        let t = transients(car, params, &steady, n)?;
        if died_out(&t, scale) {
            break t;
        }
        n *= 2;
    };
    let [roll_t, load_t, rate_t] = transient;
    let mut history = StepSteerHistory {
        interval: STEP_SAMPLE_INTERVAL,
        roll: Vec::with_capacity(samples),
        roll_rate: Vec::with_capacity(samples),
        load_transfer: Vec::with_capacity(samples),
    };
    let (roll_0, load_0) = (steady.roll.re, steady.load_transfer.re);
    for k in 0..samples {
        let t = k as f64 * STEP_SAMPLE_INTERVAL;
        let a = params.acceleration_at(t);
        history.roll.push(roll_0 * a + roll_t[k]);
        history.load_transfer.push(load_0 * a + load_t[k]);
        history.roll_rate.push(rate_t[k]);
    }
    let all = [&history.roll, &history.roll_rate, &history.load_transfer];
    if all.iter().any(|x| x.iter().any(|v| !v.is_finite())) {
        return Err(SpectraError::NonFinite { what: "step steer" });
    }
    let indices = StepSteerIndices::of(&history, params, inner_wheel_load(car));
    Ok(StepSteer { history, indices })
}

/// The roll gradient of `car` as an index, deg/g ([`HalfCar::roll_gradient`]): the largest
/// finite number (`f64::MAX`, like the pressure margin of a car without fluid) when the
/// car's roll stiffness does not hold its centre of gravity's weight, so that it serialises
/// and breaks any `roll_gradient<=VALUE` constraint; other failures are errors.
pub fn roll_gradient_index(car: &HalfCar) -> Result<f64, SpectraError> {
    match car.roll_gradient() {
        Ok(g) => Ok(g),
        Err(ModelError::InvalidParameter {
            name: "vehicle.cg_height_above_roll_axis",
            ..
        }) => Ok(f64::MAX),
        Err(e) => Err(e.into()),
    }
}

/// The static load of the inner (right) wheel, N: its share of the sprung mass by the lever
/// rule, `M b_l/(b_l + b_r)`, and its unsprung mass, times `g`; `(M/2 + m) g` on a symmetric
/// car. A load transfer ratio of 1 lifts it.
pub fn inner_wheel_load(car: &HalfCar) -> f64 {
    let v = car.vehicle();
    let (b_l, b_r) = (v.left.strut_distance, v.right.strut_distance);
    (v.sprung_mass * b_l / (b_l + b_r) + v.right.unsprung_mass) * STANDARD_GRAVITY
}

/// The frequency grid of a sine steer: `points` log-spaced frequencies over
/// `[f_min, f_max]` Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SineSteerGrid {
    /// Lowest frequency, Hz (default 0.1: a slow weave, near the steady state).
    pub f_min: f64,
    /// Highest frequency, Hz (default 5: beyond the roll resonance, about 2.6 Hz at the
    /// defaults, and any steering a driver gives).
    pub f_max: f64,
    /// Number of frequencies (default 200, at most 100 000).
    pub points: usize,
}

impl Default for SineSteerGrid {
    fn default() -> Self {
        SineSteerGrid {
            f_min: 0.1,
            f_max: 5.0,
            points: 200,
        }
    }
}

/// The sine steer: the roll angle per lateral acceleration over frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SineSteer {
    /// Frequencies, Hz.
    pub frequency: Vec<f64>,
    /// `|θ/a_y|`, deg/g.
    pub gain: Vec<f64>,
    /// The roll's phase against the lateral acceleration, deg (negative: the roll lags).
    pub phase: Vec<f64>,
    /// The largest gain, deg/g, refined between the grid's points (the gain at an end of
    /// the grid when its largest value lies there).
    pub peak_gain: f64,
    /// The frequency of [`SineSteer::peak_gain`], Hz.
    pub peak_frequency: f64,
}

/// The sine steer of `car` over `grid` (docs/model.md §11).
pub fn sine_steer(car: &HalfCar, grid: &SineSteerGrid) -> Result<SineSteer, SpectraError> {
    let ok = grid.f_min.is_finite()
        && grid.f_min > 0.0
        && grid.f_max.is_finite()
        && grid.f_max > grid.f_min
        && (2..=100_000).contains(&grid.points);
    if !ok {
        return Err(SpectraError::InvalidParameter {
            name: "sine steer grid",
            value: grid.f_min,
            expected: "0 < f_min < f_max (finite, Hz) and 2 to 100000 points",
        });
    }
    let gain_at = |f: f64| -> Result<C64, SpectraError> {
        let r = car.lateral_response(2.0 * PI * f)?;
        Ok(r.roll * (STANDARD_GRAVITY.to_degrees()))
    };
    let ratio = grid.f_max / grid.f_min;
    let last = (grid.points - 1) as f64;
    let frequency: Vec<f64> = (0..grid.points)
        .map(|k| grid.f_min * ratio.powf(k as f64 / last))
        .collect();
    let responses = frequency
        .iter()
        .map(|&f| gain_at(f))
        .collect::<Result<Vec<_>, _>>()?;
    let gain: Vec<f64> = responses.iter().map(|z| z.norm()).collect();
    let phase = responses.iter().map(|z| z.arg().to_degrees()).collect();
    let k = (0..gain.len()).fold(0, |m, i| if gain[i] > gain[m] { i } else { m });
    let (peak_frequency, peak_gain) = if k == 0 || k == gain.len() - 1 {
        (frequency[k], gain[k])
    } else {
        refine_peak(
            |f| gain_at(f).map(|z| z.norm()),
            frequency[k - 1],
            frequency[k + 1],
        )?
    };
    Ok(SineSteer {
        frequency,
        gain,
        phase,
        peak_gain,
        peak_frequency,
    })
}

/// The maximum of `gain` over `[lo, hi]` (Hz) by golden-section search in `ln f`, to 1e-9
/// of the frequency: `(frequency, gain)`.
fn refine_peak(
    gain: impl Fn(f64) -> Result<f64, SpectraError>,
    lo: f64,
    hi: f64,
) -> Result<(f64, f64), SpectraError> {
    let inv_phi = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (lo.ln(), hi.ln());
    let mut c = b - inv_phi * (b - a);
    let mut d = a + inv_phi * (b - a);
    let (mut gc, mut gd) = (gain(c.exp())?, gain(d.exp())?);
    while b - a > 1e-9 {
        if gc > gd {
            b = d;
            d = c;
            gd = gc;
            c = b - inv_phi * (b - a);
            gc = gain(c.exp())?;
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + inv_phi * (b - a);
            gd = gain(d.exp())?;
        }
    }
    let f = (0.5 * (a + b)).exp();
    Ok((f, gain(f)?))
}

#[cfg(test)]
mod tests;
