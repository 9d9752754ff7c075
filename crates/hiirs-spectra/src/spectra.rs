//! Response spectra on a frequency grid, for plots and CSV output (the paper's Figs. 6–8, 11).

use std::f64::consts::PI;

use hiirs_model::HalfCar;
use serde::Serialize;

use crate::evaluate::output_psd;
use crate::road::RoadSpectrum;
use crate::weighting::{bounce_weighting, roll_weighting};
use crate::SpectraError;

/// Names of the degrees of freedom, in the model's order.
pub const DOF_NAMES: [&str; 4] = ["left_wheel", "right_wheel", "bounce", "roll"];
/// Names of the two road inputs.
pub const INPUT_NAMES: [&str; 2] = ["left_road", "right_road"];

/// PSDs and frequency responses of one design on a grid.
#[derive(Debug, Clone, Serialize)]
pub struct ResponseSpectra {
    /// Frequencies, Hz.
    pub frequency: Vec<f64>,
    /// Bounce acceleration PSD, (m/s²)²/Hz.
    pub bounce_acceleration: Vec<f64>,
    /// Weighted (`w_k²`) bounce acceleration PSD.
    pub bounce_acceleration_weighted: Vec<f64>,
    /// Roll acceleration PSD, (rad/s²)²/Hz.
    pub roll_acceleration: Vec<f64>,
    /// Weighted (`w_e²`) roll acceleration PSD.
    pub roll_acceleration_weighted: Vec<f64>,
    /// Left tire dynamic-load PSD, N²/Hz.
    pub tire_load_left: Vec<f64>,
    /// Right tire dynamic-load PSD, N²/Hz.
    pub tire_load_right: Vec<f64>,
    /// Left chain motor-flow PSD, (m³/s)²/Hz.
    pub motor_flow_left: Vec<f64>,
    /// Right chain motor-flow PSD, (m³/s)²/Hz.
    pub motor_flow_right: Vec<f64>,
    /// Chamber pressure PSDs `[left 1, left 2, right 1, right 2]` (piston side 1, rod side
    /// 2), Pa²/Hz (zero for TS and ARB).
    pub chamber_pressure: [Vec<f64>; 4],
    /// `|H|` of each DOF (`DOF_NAMES`) to each road input (`INPUT_NAMES`), `[dof][input][k]`
    /// (m/m for the wheels and bounce, rad/m for roll).
    pub magnitude: [[Vec<f64>; 2]; 4],
}

/// A logarithmically spaced grid of `points` frequencies over `[f_min, f_max]`.
pub fn log_grid(f_min: f64, f_max: f64, points: usize) -> Vec<f64> {
    let points = points.max(2);
    let (a, b) = (f_min.ln(), f_max.ln());
    (0..points)
        .map(|k| (a + (b - a) * k as f64 / (points - 1) as f64).exp())
        .collect()
}

/// Computes every spectrum of `car` on `road` at the frequencies `grid`.
pub fn response_spectra(
    car: &HalfCar,
    road: &RoadSpectrum,
    grid: &[f64],
) -> Result<ResponseSpectra, SpectraError> {
    let n = grid.len();
    let mut out = ResponseSpectra {
        frequency: grid.to_vec(),
        bounce_acceleration: Vec::with_capacity(n),
        bounce_acceleration_weighted: Vec::with_capacity(n),
        roll_acceleration: Vec::with_capacity(n),
        roll_acceleration_weighted: Vec::with_capacity(n),
        tire_load_left: Vec::with_capacity(n),
        tire_load_right: Vec::with_capacity(n),
        motor_flow_left: Vec::with_capacity(n),
        motor_flow_right: Vec::with_capacity(n),
        chamber_pressure: Default::default(),
        magnitude: Default::default(),
    };
    for &f in grid {
        let r = car.frequency_response(2.0 * PI * f)?;
        let (sd, sx) = road.psd(f);
        let w4 = r.omega.powi(4);
        let bounce = output_psd(r.displacement[2], sd, sx) * w4;
        let roll = output_psd(r.displacement[3], sd, sx) * w4;
        out.bounce_acceleration.push(bounce);
        out.bounce_acceleration_weighted
            .push(bounce * bounce_weighting(f).powi(2));
        out.roll_acceleration.push(roll);
        out.roll_acceleration_weighted
            .push(roll * roll_weighting(f).powi(2));
        out.tire_load_left.push(output_psd(r.tire_load[0], sd, sx));
        out.tire_load_right.push(output_psd(r.tire_load[1], sd, sx));
        out.motor_flow_left
            .push(output_psd(r.motor_flow[0], sd, sx));
        out.motor_flow_right
            .push(output_psd(r.motor_flow[1], sd, sx));
        for (psd, h) in out.chamber_pressure.iter_mut().zip(&r.chamber_pressure) {
            psd.push(output_psd(*h, sd, sx));
        }
        for dof in 0..4 {
            for input in 0..2 {
                out.magnitude[dof][input].push(r.displacement[dof][input].norm());
            }
        }
    }
    Ok(out)
}
