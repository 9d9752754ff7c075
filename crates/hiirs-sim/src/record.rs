//! The recorded time histories of a simulation and the indices computed from them
//! (docs/model.md §3 weighting applied to the spectra of the simulated accelerations).

use std::f64::consts::PI;

use hiirs_spectra::synthesis::periodogram;
use hiirs_spectra::weighting::{bounce_weighting, roll_weighting, BOUNCE_FACTOR, ROLL_FACTOR};
use hiirs_spectra::Band;
use serde::Serialize;

use crate::model::System;

/// Frequency weighting of the accelerations for `J1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Weighting {
    /// The paper's piecewise `w_k`, `w_e` (docs/model.md §3), as the linear indices use.
    #[default]
    Paper,
    /// The exact ISO 2631-1 `W_k` and `W_e` filters (band limiting, a–v transition and, for
    /// `W_k`, upward step), evaluated as magnitudes on the spectrum.
    Iso,
}

/// Magnitude of the ISO 2631-1 weighting filter with the given corner frequencies.
fn iso_magnitude(f: f64, f3: f64, f4: f64, q4: f64, step: Option<(f64, f64, f64, f64)>) -> f64 {
    use num_complex::Complex64 as C;
    let s = C::new(0.0, 2.0 * PI * f);
    let w = |fc: f64| 2.0 * PI * fc;
    let (w1, w2, w3, w4) = (w(0.4), w(100.0), w(f3), w(f4));
    let high = 1.0 / (1.0 + std::f64::consts::SQRT_2 * w1 / s + (w1 / s) * (w1 / s));
    let low = 1.0 / (1.0 + std::f64::consts::SQRT_2 * s / w2 + (s / w2) * (s / w2));
    let transition = (1.0 + s / w3) / (1.0 + s / (q4 * w4) + (s / w4) * (s / w4));
    let mut h = high * low * transition;
    if let Some((f5, q5, f6, q6)) = step {
        let (w5, w6) = (w(f5), w(f6));
        h *= (1.0 + s / (q5 * w5) + (s / w5) * (s / w5))
            / (1.0 + s / (q6 * w6) + (s / w6) * (s / w6))
            * (w5 / w6).powi(2);
    }
    h.norm()
}

/// ISO 2631-1 `W_k` (vertical) magnitude at `f` Hz.
pub fn iso_wk(f: f64) -> f64 {
    iso_magnitude(f, 12.5, 12.5, 0.63, Some((2.37, 0.91, 3.35, 0.91)))
}

/// ISO 2631-1 `W_e` (rotational) magnitude at `f` Hz.
pub fn iso_we(f: f64) -> f64 {
    iso_magnitude(f, 1.0, 1.0, 0.63, None)
}

/// Time histories at the output rate over the analysed record (pressures absolute, Pa).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Record {
    /// Time, s.
    pub time: Vec<f64>,
    /// Road under the left and right tire, m.
    pub road: [Vec<f64>; 2],
    /// Body bounce displacement, m.
    pub bounce: Vec<f64>,
    /// Body roll angle, rad.
    pub roll: Vec<f64>,
    /// Body roll rate, rad/s.
    pub roll_rate: Vec<f64>,
    /// Body bounce acceleration, m/s².
    pub bounce_acceleration: Vec<f64>,
    /// Body roll acceleration, rad/s².
    pub roll_acceleration: Vec<f64>,
    /// Dynamic tire loads, N (Eq. 22's sign, positive unloading the tire; in a corner less
    /// the geometric load transfer, [`crate::model::Aux::tire_load`]).
    pub tire_load: [Vec<f64>; 2],
    /// Lateral acceleration, m/s² (cornering only; empty otherwise).
    pub lateral_acceleration: Vec<f64>,
    /// Lateral load transfer `(N_l − N_r)/2`, N (cornering only; empty otherwise).
    pub load_transfer: Vec<f64>,
    /// Strut compressions, m.
    pub compression: [Vec<f64>; 2],
    /// Strut forces, N.
    pub strut_force: [Vec<f64>; 2],
    /// Chamber pressures `[left 1, left 2, right 1, right 2]`, Pa (HIIRS).
    pub chamber_pressure: [Vec<f64>; 4],
    /// HP and LP manifold pressures, Pa (HIIRS).
    pub manifold_pressure: [Vec<f64>; 2],
    /// Rotor speed, rad/s (HIIRS).
    pub motor_speed: Vec<f64>,
    /// Harvested electrical power `I²R`, W (HIIRS).
    pub harvested_power: Vec<f64>,
}

/// Indices of a simulated record.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct SimIndices {
    /// `J1 = sqrt(k_b² a_b,w² + k_r² a_r,w²)` from the weighted spectra, m/s².
    pub ride_comfort: f64,
    /// Weighted bounce acceleration RMS over the band, m/s².
    pub bounce_acceleration: f64,
    /// Weighted roll acceleration RMS over the band, rad/s².
    pub roll_acceleration: f64,
    /// Unweighted bounce acceleration RMS of the record, m/s².
    pub bounce_acceleration_rms: f64,
    /// Unweighted roll acceleration RMS of the record, rad/s².
    pub roll_acceleration_rms: f64,
    /// `J2`: RMS dynamic load of the left tire over the band, N.
    pub road_holding: f64,
    /// Same for the right tire, N.
    pub road_holding_right: f64,
    /// RMS left dynamic tire load of the whole record (all frequencies), N.
    pub road_holding_rms: f64,
    /// `J3`: mean harvested power `⟨I²R⟩`, W.
    pub harvested_power: f64,
    /// Mean rotor speed, rad/s.
    pub motor_speed_mean: f64,
    /// RMS rotor speed, rad/s.
    pub motor_speed_rms: f64,
    /// Lowest absolute pressure anywhere recorded, Pa (0 for TS/ARB).
    pub min_pressure: f64,
    /// Highest absolute pressure recorded, Pa.
    pub max_pressure: f64,
    /// Lowest absolute pressure of each chamber `[left 1, left 2, right 1, right 2]`, Pa
    /// (0 for TS/ARB).
    pub chamber_min_pressure: [f64; 4],
    /// Share of the record each chamber spends cavitating — below the atmospheric pressure,
    /// where air saturated at atmosphere comes out of solution and the free gas grows beyond
    /// its atmospheric volume (`docs/nonlinear.md`) — in `[0, 1]` (0 for TS/ARB).
    pub cavitation_share: [f64; 4],
    /// The pressure below which a chamber counts as cavitating, Pa absolute.
    pub cavitation_threshold: f64,
}

fn band_rms(x: &[f64], fs: f64, band: &Band, weight: impl Fn(f64) -> f64) -> f64 {
    let (freq, psd) = periodogram(x, fs);
    let df = fs / x.len() as f64;
    let mut acc = 0.0;
    for (f, g) in freq.iter().zip(&psd) {
        if *f >= band.f_min * (1.0 - 1e-9) && *f <= band.f_max * (1.0 + 1e-9) {
            let w = weight(*f);
            acc += w * w * g * df;
        }
    }
    acc.sqrt()
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt()
}

impl Record {
    /// Appends the outputs of `system` at state `y`, time `t`.
    pub fn push(&mut self, system: &System, t: f64, y: &[f64]) {
        let a = system.aux(t, y);
        self.time.push(t);
        for j in 0..2 {
            self.road[j].push(a.road[j]);
            self.tire_load[j].push(a.tire_load[j]);
            self.compression[j].push(a.compression[j]);
            self.strut_force[j].push(a.strut_force[j]);
        }
        self.bounce.push(y[2]);
        self.roll.push(y[3]);
        self.roll_rate.push(y[7]);
        if system.lateral().is_some() {
            self.lateral_acceleration.push(a.lateral_acceleration);
            self.load_transfer.push(a.load_transfer);
        }
        self.bounce_acceleration.push(a.acceleration[2]);
        self.roll_acceleration.push(a.acceleration[3]);
        if let Some(pressure) = system.system_pressure() {
            for j in 0..4 {
                self.chamber_pressure[j].push(a.chamber_pressure[j] + pressure);
            }
            for j in 0..2 {
                self.manifold_pressure[j].push(a.manifold_pressure[j] + pressure);
            }
            self.motor_speed.push(a.motor_speed);
            self.harvested_power.push(a.harvested_power);
        }
    }
}

/// The indices of a record sampled at `fs` (docs/model.md §3 with the chosen weighting).
pub fn indices_of(rec: &Record, fs: f64, band: &Band, weighting: Weighting) -> SimIndices {
    type Weight = fn(f64) -> f64;
    let (wb, wr): (Weight, Weight) = match weighting {
        Weighting::Paper => (bounce_weighting, roll_weighting),
        Weighting::Iso => (iso_wk, iso_we),
    };
    let bounce = band_rms(&rec.bounce_acceleration, fs, band, wb);
    let roll = band_rms(&rec.roll_acceleration, fs, band, wr);
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len().max(1) as f64 + 0.0;
    let pressures = rec
        .chamber_pressure
        .iter()
        .chain(rec.manifold_pressure.iter());
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in pressures.flatten() {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if !lo.is_finite() {
        lo = 0.0;
        hi = 0.0;
    }
    let mut chamber_min = [0.0; 4];
    for (m, p) in chamber_min.iter_mut().zip(&rec.chamber_pressure) {
        if !p.is_empty() {
            *m = p.iter().copied().fold(f64::INFINITY, f64::min);
        }
    }
    SimIndices {
        ride_comfort: ((BOUNCE_FACTOR * bounce).powi(2) + (ROLL_FACTOR * roll).powi(2)).sqrt(),
        bounce_acceleration: bounce,
        roll_acceleration: roll,
        bounce_acceleration_rms: rms(&rec.bounce_acceleration),
        roll_acceleration_rms: rms(&rec.roll_acceleration),
        road_holding: band_rms(&rec.tire_load[0], fs, band, |_| 1.0),
        road_holding_right: band_rms(&rec.tire_load[1], fs, band, |_| 1.0),
        road_holding_rms: rms(&rec.tire_load[0]),
        harvested_power: mean(&rec.harvested_power),
        motor_speed_mean: mean(&rec.motor_speed),
        motor_speed_rms: rms(&rec.motor_speed),
        min_pressure: lo,
        max_pressure: hi,
        chamber_min_pressure: chamber_min,
        cavitation_share: [0.0; 4],
        cavitation_threshold: 0.0,
    }
}

/// Share of the samples of each chamber's absolute pressure below `threshold` (0 without
/// chamber records).
pub fn cavitation_share(rec: &Record, threshold: f64) -> [f64; 4] {
    let mut share = [0.0; 4];
    for (s, p) in share.iter_mut().zip(&rec.chamber_pressure) {
        if !p.is_empty() {
            *s = p.iter().filter(|&&x| x < threshold).count() as f64 / p.len() as f64;
        }
    }
    share
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ISO 2631-1 Table 3 values: W_k(1 Hz) = 0.482, W_k(16 Hz) = 0.768, W_k peaks near 1.04
    /// between 4 and 8 Hz; W_e(0.5 Hz) = 0.86 (band-limiting high-pass at 0.4 Hz) and falls as 1/f above 1 Hz.
    #[test]
    fn iso_weightings_match_the_standard_table() {
        assert!((iso_wk(1.0) - 0.482).abs() < 0.01, "{}", iso_wk(1.0));
        assert!((iso_wk(16.0) - 0.768).abs() < 0.02, "{}", iso_wk(16.0));
        let peak = (40..80)
            .map(|k| iso_wk(k as f64 / 10.0))
            .fold(0.0, f64::max);
        assert!((peak - 1.04).abs() < 0.03, "{peak}");
        assert!((iso_we(0.5) - 0.86).abs() < 0.02, "{}", iso_we(0.5));
        assert!((iso_we(8.0) * 8.0 - 1.0).abs() < 0.1, "{}", iso_we(8.0));
    }
}
