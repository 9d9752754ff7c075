//! What a finite simulated record can measure of a car's stationary indices.
//!
//! The time-domain model's random road is periodic (docs/nonlinear.md, "Road"): its power sits
//! on the lines `f_k = k/T` of the record's period `T`, and the indices of a record analysed
//! over exactly one period are sums over those lines. In expectation over the seeds a linear
//! car's record therefore measures the Riemann sum `Σ_k G(f_k)/T` of its response densities,
//! not their integral. Where a mode is damped so lightly that its half-power bandwidth `2ζf`
//! is narrower than the line spacing `1/T`, the lines miss or hit its peak: a 60 s record of a
//! nearly undamped body bounce can read 30–45 % below or 30–75 % above the stationary RMS,
//! the same for every seed. [`Evaluator::record_resolution`] measures that error with a
//! frequency-domain car, so that a simulation can say when its record is too short.

use std::f64::consts::PI;

use hiirs_model::{HalfCar, SolverPath};
use serde::Serialize;

use crate::evaluate::{densities, modal_densities, COMPONENTS};
use crate::{Evaluator, Indices, SpectraError};

/// Most lines a record's sum may take (a 10⁵ s record on the default band); sizes are
/// checked before any work.
pub const MAX_RECORD_LINES: f64 = 1e7;

/// Largest error of a record that resolves its car (`RecordResolution::worst`).
pub const RESOLVED_WITHIN: f64 = 0.02;

/// Doublings of a record tried for one that resolves its car: up to 64 times as long.
const MAX_DOUBLINGS: u32 = 6;

/// Relative error of the indices a record of one period measures in expectation against the
/// stationary ones, `(on the lines − stationary)/stationary`, for a frequency-domain car.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RecordResolution {
    /// The record's period, s.
    pub period: f64,
    /// Lines of the road inside the band.
    pub lines: usize,
    /// J1, ride comfort.
    pub ride_comfort: f64,
    /// J2, the left tire's dynamic load.
    pub road_holding: f64,
    /// Weighted bounce acceleration.
    pub bounce_acceleration: f64,
    /// Weighted roll acceleration.
    pub roll_acceleration: f64,
    /// Where the record does not resolve the car (an error above [`RESOLVED_WITHIN`]): the
    /// shortest of twice, four times, … up to 64 times its period that does, s, if any.
    pub resolving_period: Option<f64>,
}

impl RecordResolution {
    /// Does the record measure its car within [`RESOLVED_WITHIN`]?
    pub fn resolved(&self) -> bool {
        self.worst() <= RESOLVED_WITHIN
    }

    /// The largest of the four errors in magnitude.
    pub fn worst(&self) -> f64 {
        [
            self.ride_comfort,
            self.road_holding,
            self.bounce_acceleration,
            self.roll_acceleration,
        ]
        .into_iter()
        .fold(0.0, |w, e| w.max(e.abs()))
    }
}

impl Evaluator {
    /// The sums over the road's lines `k/period` inside the band of `car`'s fourteen
    /// densities (those of [`Evaluator::evaluate`]'s integrals), each line weighted `1/period`.
    fn line_sums(
        &self,
        car: &HalfCar,
        period: f64,
    ) -> Result<([f64; COMPONENTS], usize), SpectraError> {
        let band = self.band();
        let lines = period * (band.f_max - band.f_min);
        if !(period.is_finite() && period > 0.0 && lines <= MAX_RECORD_LINES) {
            return Err(SpectraError::InvalidParameter {
                name: "simulation.duration",
                value: period,
                expected: "a positive record of at most 1e7 road lines in the band",
            });
        }
        let first = (band.f_min * period).ceil() as usize;
        let last = (band.f_max * period).floor() as usize;
        let mirrored = car.path() == SolverPath::Symmetric;
        let mut sums = [0.0; COMPONENTS];
        for k in first.max(1)..=last {
            let f = k as f64 / period;
            let (sd, sx) = self.road().psd(f);
            let omega = 2.0 * PI * f;
            let d = if mirrored {
                modal_densities(&car.modal_response_with(omega, None)?, f, sd, sx)
            } else {
                densities(&car.frequency_response(omega)?, f, sd, sx, false)
            };
            for (s, v) in sums.iter_mut().zip(d) {
                *s += v / period;
            }
        }
        Ok((sums, (last + 1).saturating_sub(first.max(1))))
    }

    /// How far a record of period `period` (s) measures `car`'s J1, J2 and weighted
    /// accelerations from their stationary values, in expectation over the road's seeds
    /// (module docs). `car` may be linear or equivalent-linear.
    ///
    /// ```
    /// use hiirs_model::{HalfCar, Suspension, TraditionalParams, VehicleParams};
    /// use hiirs_spectra::{Band, Evaluator, RoadParams};
    /// let evaluator = Evaluator::new(RoadParams::default(), Band::default(), 1e-5).unwrap();
    /// let damped = Suspension::Traditional(TraditionalParams::default());
    /// let car = HalfCar::new(VehicleParams::default(), damped).unwrap();
    /// // A well-damped car: a minute resolves it.
    /// assert!(evaluator.record_resolution(&car, 60.0).unwrap().worst() < 5e-3);
    /// let loose = Suspension::Traditional(TraditionalParams { damping: 30.0 });
    /// let car = HalfCar::new(VehicleParams::default(), loose).unwrap();
    /// // A nearly undamped body bounce: a minute misses its peak.
    /// assert!(evaluator.record_resolution(&car, 60.0).unwrap().bounce_acceleration < -0.2);
    /// ```
    pub fn record_resolution(
        &self,
        car: &HalfCar,
        period: f64,
    ) -> Result<RecordResolution, SpectraError> {
        self.record_resolution_of(car, period, &self.evaluate(car)?)
    }

    /// [`Evaluator::record_resolution`] against `car`'s `stationary` indices, as
    /// [`Evaluator::evaluate`] gave them (or the equivalent-linear evaluation, for that car).
    pub fn record_resolution_of(
        &self,
        car: &HalfCar,
        period: f64,
        stationary: &Indices,
    ) -> Result<RecordResolution, SpectraError> {
        let mut resolution = self.resolution_against(car, period, stationary)?;
        if !resolution.resolved() {
            for k in 1..=MAX_DOUBLINGS {
                let longer = period * f64::from(1u32 << k);
                if longer * (self.band().f_max - self.band().f_min) > MAX_RECORD_LINES {
                    break;
                }
                if self.resolution_against(car, longer, stationary)?.resolved() {
                    resolution.resolving_period = Some(longer);
                    break;
                }
            }
        }
        Ok(resolution)
    }

    /// The record's errors against the `stationary` indices of `car`.
    fn resolution_against(
        &self,
        car: &HalfCar,
        period: f64,
        stationary: &Indices,
    ) -> Result<RecordResolution, SpectraError> {
        let (sums, lines) = self.line_sums(car, period)?;
        let on_lines = crate::evaluate::indices_from_integrals(&sums, lines, 0.0, None);
        let error = |a: f64, b: f64| if b > 0.0 { a / b - 1.0 } else { 0.0 };
        Ok(RecordResolution {
            period,
            lines,
            ride_comfort: error(on_lines.ride_comfort, stationary.ride_comfort),
            road_holding: error(on_lines.road_holding, stationary.road_holding),
            bounce_acceleration: error(
                on_lines.bounce_acceleration,
                stationary.bounce_acceleration,
            ),
            roll_acceleration: error(on_lines.roll_acceleration, stationary.roll_acceleration),
            resolving_period: None,
        })
    }
}
