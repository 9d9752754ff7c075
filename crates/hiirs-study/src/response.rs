//! Response spectra of named designs (the data behind the paper's Figs. 6, 7, 8, 11a–c).

use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_spectra::spectra::log_grid;
use hiirs_spectra::{response_spectra, ResponseSpectra};
use rayon::prelude::*;

use crate::StudyError;

/// A design to draw: its name in legends and file names, its config and suspension.
pub type NamedDesign = (String, Config, SuspensionKind);

/// The spectra of several named designs on their config's road over `points` log-spaced
/// frequencies of the band, in parallel, in the order given.
///
/// ```
/// use hiirs_study::{response, SuspensionKind};
/// let config = hiirs_config::Config::default();
/// let designs = [
///     ("TS".to_string(), config.clone(), SuspensionKind::Ts),
///     ("HIIRS".to_string(), config, SuspensionKind::Hiirs),
/// ];
/// let spectra = response::run(&designs, 16).unwrap();
/// assert_eq!(spectra[1].0, "HIIRS");
/// assert_eq!(spectra[1].1.frequency.len(), 16);
/// assert!(response::run(&designs, 1).unwrap_err().is_input());
/// ```
pub fn run(
    designs: &[NamedDesign],
    points: usize,
) -> Result<Vec<(String, ResponseSpectra)>, StudyError> {
    if !(2..=100_000).contains(&points) {
        return Err(StudyError::Input(format!(
            "points {points}: expected 2 to 100000 frequencies"
        )));
    }
    designs
        .par_iter()
        .map(|(name, config, kind)| {
            config.validate()?;
            let evaluator = config.evaluator()?;
            let car = crate::design::half_car_on(&evaluator, config, *kind)?;
            let grid = log_grid(config.band.f_min, config.band.f_max, points);
            let spectra = response_spectra(&car, evaluator.road(), &grid)?;
            check_finite(name, &spectra)?;
            Ok((name.clone(), spectra))
        })
        .collect()
}

/// A spectrum that overflowed is a numerical failure, never a silent `inf` in a table.
fn check_finite(name: &str, s: &ResponseSpectra) -> Result<(), StudyError> {
    let series = [
        &s.bounce_acceleration,
        &s.bounce_acceleration_weighted,
        &s.roll_acceleration,
        &s.roll_acceleration_weighted,
        &s.tire_load_left,
        &s.tire_load_right,
        &s.motor_flow_left,
        &s.motor_flow_right,
    ];
    let magnitudes = s.magnitude.iter().flatten().chain(&s.chamber_pressure);
    let bad = series
        .into_iter()
        .chain(magnitudes)
        .flat_map(|v| v.iter().zip(&s.frequency))
        .find(|(v, _)| !v.is_finite());
    match bad {
        Some((_, f)) => Err(StudyError::Numerical(format!(
            "{name}: the response is not finite at {} Hz",
            hiirs_model::approximate(*f)
        ))),
        None => Ok(()),
    }
}
