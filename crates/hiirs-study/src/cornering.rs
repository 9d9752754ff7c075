//! A design's cornering under its model (docs/model.md §11): the roll gradient, the step
//! steer of ISO 7401 under `[cornering]` and the sine steer's peak, for the car the config's
//! `hiirs.model` builds (the HIIRS by the linear chain, or by the equivalent struts at their
//! fixed point on the config's road).

use hiirs_config::Config;
use hiirs_model::{HalfCar, HiirsModel, ModelError, StepSteerIndices, SuspensionKind};
use hiirs_spectra::cornering::{sine_steer, step_steer, SineSteer, SineSteerGrid, StepSteer};
use hiirs_spectra::SpectraError;
use serde::{Deserialize, Serialize};

use crate::design::half_car_on;
use crate::StudyError;

/// The cornering figures of one design. Serialised flat: `roll_gradient`, the step steer's
/// `steady_roll` … `load_transfer_ratio`, `sine_peak_gain`, `sine_peak_frequency`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CorneringIndices {
    /// Steady roll angle per lateral acceleration, deg/g.
    pub roll_gradient: f64,
    /// The step steer's figures (angles in deg, rates in deg/s, loads in N, times in s).
    #[serde(flatten)]
    pub step: StepSteerIndices,
    /// The sine steer's largest roll per lateral acceleration over 0.1–5 Hz, deg/g.
    pub sine_peak_gain: f64,
    /// The frequency of that largest gain, Hz.
    pub sine_peak_frequency: f64,
}

/// A design's cornering with its records: the figures, the step steer's history and the
/// sine steer's curve (for plots and the Python package).
#[derive(Debug, Clone, PartialEq)]
pub struct CorneringRecord {
    /// The figures.
    pub indices: CorneringIndices,
    /// The step steer: roll (rad), roll rate (rad/s) and load transfer (N) over
    /// `cornering.duration`, with its figures.
    pub step: StepSteer,
    /// The sine steer over 0.1–5 Hz.
    pub sine: SineSteer,
}

/// The cornering of suspension `kind` of `config` (validated here). The road is built only
/// for the equivalent model, whose struts are linearised on it.
pub fn evaluate_cornering(
    config: &Config,
    kind: SuspensionKind,
) -> Result<CorneringIndices, StudyError> {
    Ok(cornering_record(config, kind)?.indices)
}

/// [`evaluate_cornering`] with the step steer's history and the sine steer's curve.
pub fn cornering_record(
    config: &Config,
    kind: SuspensionKind,
) -> Result<CorneringRecord, StudyError> {
    config.validate()?;
    let car = if kind == SuspensionKind::Hiirs && config.hiirs_model == HiirsModel::Equivalent {
        half_car_on(&config.evaluator()?, config, kind)?
    } else {
        config.half_car(kind)?
    };
    cornering_of(&car, config)
}

/// The cornering of `car` under the manoeuvre of `config`.
pub fn cornering_of(car: &HalfCar, config: &Config) -> Result<CorneringRecord, StudyError> {
    let roll_gradient = car.roll_gradient().map_err(model_error)?;
    let step = step_steer(car, &config.cornering).map_err(spectra_error)?;
    let sine = sine_steer(car, &SineSteerGrid::default()).map_err(spectra_error)?;
    Ok(CorneringRecord {
        indices: CorneringIndices {
            roll_gradient,
            step: step.indices,
            sine_peak_gain: sine.peak_gain,
            sine_peak_frequency: sine.peak_frequency,
        },
        step,
        sine,
    })
}

/// A car that cannot hold its weight in roll is bad input (it names the key); other model
/// failures are numerical.
fn model_error(e: ModelError) -> StudyError {
    match e {
        ModelError::InvalidParameter { .. } => StudyError::Input(e.to_string()),
        other => StudyError::Spectra(other.into()),
    }
}

fn spectra_error(e: SpectraError) -> StudyError {
    match e {
        SpectraError::Model(m) => model_error(m),
        other => StudyError::Spectra(other),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The figures agree with the model's own roll gradient and the step's final value.
    #[test]
    fn cornering_figures_of_the_three_suspensions() {
        let config = Config::default();
        for kind in SuspensionKind::ALL {
            let c = evaluate_cornering(&config, kind).unwrap();
            let gradient = config.half_car(kind).unwrap().roll_gradient().unwrap();
            assert_eq!(c.roll_gradient, gradient);
            let steady = gradient * config.cornering.lateral_acceleration / 9.80665;
            assert!((c.step.steady_roll / steady - 1.0).abs() < 0.01, "{kind:?}");
            assert!(c.sine_peak_gain >= 0.97 * gradient, "{kind:?}");
            let json = serde_json::to_value(c).unwrap();
            for key in [
                "roll_gradient",
                "steady_roll",
                "overshoot",
                "sine_peak_frequency",
            ] {
                assert!(json[key].is_number(), "{key}");
            }
        }
    }

    /// A centre of gravity too high for the roll stiffness is bad input naming its key; the
    /// road indices still evaluate, with the roll gradient at the largest finite number.
    #[test]
    fn a_car_that_cannot_hold_its_weight_is_bad_input() {
        let mut config = Config::default();
        config.vehicle.cg_height_above_roll_axis = 20.0;
        let e = evaluate_cornering(&config, SuspensionKind::Ts).unwrap_err();
        assert!(e.is_input(), "{e}");
        assert!(
            e.to_string().contains("vehicle.cg_height_above_roll_axis"),
            "{e}"
        );
        let i = crate::design::evaluate(&config, SuspensionKind::Ts).unwrap();
        assert_eq!(i.roll_gradient, f64::MAX);
    }
}
