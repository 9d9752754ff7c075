//! The active limit (issue 26, docs/model.md §12): the J1–J2 curve of the H2-optimal
//! full-state feedback of an ideal force in each strut, in parallel with the car's springs,
//! on the linear half-car and the paper's road (as shaped white noise per mode), traced by
//! sweeping the weight on road holding, with the mean power each point's actuators need.
//! No causal controller with the full state (the road model's included) does better on this
//! model; a passive strut or a controlled generator load is one such controller.
//!
//! ```no_run
//! use hiirs_study::active_limit::{self, ActiveLimitSettings};
//! let config = hiirs_config::Config::default();
//! let limit = active_limit::run(&config, &ActiveLimitSettings::default(), &hiirs_study::Silent).unwrap();
//! for p in &limit.points {
//!     println!("{} {} {}", p.indices.ride_comfort, p.indices.road_holding, p.actuators.mean_absolute_power);
//! }
//! ```

use hiirs_config::Config;
use hiirs_model::{HalfCar, Suspension, TraditionalParams};
use hiirs_spectra::active::{
    ActiveFits, ActiveIndices, ActiveModel, ActiveWeights, ActuatorFigures, DEFAULT_FORCE_WEIGHT,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::passive_limit::{CapPoint, PAPER_TABLE5_ROAD_HOLDING};
use crate::progress::Progress;
use crate::StudyError;

/// Most points of a sweep (each a Riccati solve and a band integration, some 0.4 s).
pub const MAX_POINTS: usize = 200;

/// How the curve is traced.
///
/// ```
/// use hiirs_study::active_limit::ActiveLimitSettings;
/// assert!(ActiveLimitSettings::default().validate().is_ok());
/// let e = ActiveLimitSettings { points: 1, ..Default::default() }.validate().unwrap_err();
/// assert_eq!(e.to_string(), "active limit: --points = 1 is invalid: expected 2 to 200 points");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ActiveLimitSettings {
    /// Points of the sweep, spread uniformly in `log q`.
    pub points: usize,
    /// The least and the largest weight on road holding `q`, 1/kg² (default 1e-9 to
    /// 10^-5.5: `J2` from about 6900 N down to 800 N on the default car and road).
    pub road_holding_weights: [f64; 2],
    /// The price `r` of the strut forces, 1/kg² ([`DEFAULT_FORCE_WEIGHT`]).
    pub force_weight: f64,
    /// The TS damper, N·s/m, on which the rational road is checked against the evaluator
    /// (default 3800, the paper's Table 1).
    pub check_damping: f64,
}

impl Default for ActiveLimitSettings {
    fn default() -> Self {
        ActiveLimitSettings {
            points: 15,
            road_holding_weights: [1e-9, 10f64.powf(-5.5)],
            force_weight: DEFAULT_FORCE_WEIGHT,
            check_damping: TraditionalParams::default().damping,
        }
    }
}

fn invalid(name: &str, value: &str, expected: &str) -> StudyError {
    StudyError::Input(format!(
        "active limit: {name} = {value} is invalid: expected {expected}"
    ))
}

impl ActiveLimitSettings {
    /// Checks every setting; the error names it.
    pub fn validate(&self) -> Result<(), StudyError> {
        if !(2..=MAX_POINTS).contains(&self.points) {
            return Err(invalid(
                "--points",
                &self.points.to_string(),
                &format!("2 to {MAX_POINTS} points"),
            ));
        }
        let [lo, hi] = self.road_holding_weights;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
            return Err(invalid(
                "road_holding_weights",
                &format!(
                    "[{}, {}]",
                    hiirs_config::echo_number(lo),
                    hiirs_config::echo_number(hi)
                ),
                "two finite weights 0 < low < high per kg²",
            ));
        }
        if !(self.force_weight.is_finite() && self.force_weight > 0.0) {
            return Err(invalid(
                "force_weight",
                &hiirs_config::echo_number(self.force_weight),
                "a finite weight > 0 per kg²",
            ));
        }
        if !(self.check_damping.is_finite() && self.check_damping > 0.0) {
            return Err(invalid(
                "check_damping",
                &hiirs_config::echo_number(self.check_damping),
                "a finite damping > 0 N·s/m",
            ));
        }
        Ok(())
    }
}

/// One point of the curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ActiveLimitPoint {
    /// Its weight on road holding `q`, 1/kg².
    pub road_holding_weight: f64,
    /// Its indices over the band with the paper's weightings (comparable with every other
    /// index of the study).
    pub indices: ActiveIndices,
    /// Its indices by the stationary covariance of the design model (the weighting
    /// filters, every frequency).
    pub covariance: ActiveIndices,
    /// What its actuators do (by the covariance).
    pub actuators: ActuatorFigures,
    /// The Riccati solution's relative residual.
    pub riccati_residual: f64,
}

/// The rational road checked on a passive design: the TS damper on the augmented plant
/// against the evaluator's exact indices.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RoadFitCheck {
    /// The damper, N·s/m.
    pub damping: f64,
    /// Its `J1`, `J2` by the evaluator (the paper's road, exactly).
    pub evaluator: [f64; 2],
    /// Its `J1`, `J2` on the rational road, over the band.
    pub rational_road: [f64; 2],
    /// Its `J1`, `J2` by the stationary covariance (the weighting filters, every frequency).
    pub covariance: [f64; 2],
}

/// The active limit of one car and road.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ActiveLimit {
    /// The fits of the road and the weightings.
    pub fits: ActiveFits,
    /// States of the augmented plant.
    pub states: usize,
    /// The force price `r`, 1/kg².
    pub force_weight: f64,
    /// The points, by increasing `J2`.
    pub points: Vec<ActiveLimitPoint>,
    /// The best ride comfort within the paper's Table 5 road holding (interpolated along the
    /// curve); `None` when the curve does not reach it.
    pub best_ride_comfort_at: CapPoint,
    /// The rational road checked on the TS.
    pub road_fit_check: RoadFitCheck,
}

impl ActiveLimit {
    /// The curve's `J1` at `J2 = road_holding`, linear between its points; `None` outside it.
    pub fn ride_comfort_at(&self, road_holding: f64) -> Option<f64> {
        self.points.windows(2).find_map(|w| {
            let (a, b) = (&w[0].indices, &w[1].indices);
            (a.road_holding <= road_holding && road_holding <= b.road_holding).then(|| {
                let t = (road_holding - a.road_holding) / (b.road_holding - a.road_holding);
                a.ride_comfort + t * (b.ride_comfort - a.ride_comfort)
            })
        })
    }
}

/// The active limit for the vehicle and road of `config`; `progress` gets one stage with a
/// step per point.
pub fn run(
    config: &Config,
    settings: &ActiveLimitSettings,
    progress: &dyn Progress,
) -> Result<ActiveLimit, StudyError> {
    settings.validate()?;
    config.validate()?;
    let model = ActiveModel::new(&config.vehicle, &config.road, &config.band)?;
    let [lo, hi] = settings.road_holding_weights.map(f64::log10);
    progress.stage("tracing the active limit", settings.points as u64);
    let mut points = (0..settings.points)
        .into_par_iter()
        .map(|k| {
            let q = 10f64.powf(lo + (hi - lo) * k as f64 / (settings.points - 1) as f64);
            let point = design_point(&model, q, settings.force_weight);
            progress.advance(1);
            point
        })
        .collect::<Result<Vec<_>, StudyError>>()?;
    points.sort_by(|a, b| a.indices.road_holding.total_cmp(&b.indices.road_holding));
    let road_fit_check = check_road_fit(config, &model, settings.check_damping)?;
    let mut limit = ActiveLimit {
        fits: *model.fits(),
        states: model.layout().states,
        force_weight: settings.force_weight,
        points,
        best_ride_comfort_at: CapPoint {
            road_holding_max: PAPER_TABLE5_ROAD_HOLDING,
            ride_comfort: None,
        },
        road_fit_check,
    };
    limit.best_ride_comfort_at.ride_comfort = limit.ride_comfort_at(PAPER_TABLE5_ROAD_HOLDING);
    Ok(limit)
}

fn design_point(model: &ActiveModel, q: f64, r: f64) -> Result<ActiveLimitPoint, StudyError> {
    let point = model.design(ActiveWeights {
        road_holding: q,
        force: r,
    })?;
    let indices = model.band_indices(&point.solution.gain)?;
    Ok(ActiveLimitPoint {
        road_holding_weight: q,
        indices,
        covariance: point.indices,
        actuators: point.actuators,
        riccati_residual: point.solution.residual,
    })
}

fn check_road_fit(
    config: &Config,
    model: &ActiveModel,
    damping: f64,
) -> Result<RoadFitCheck, StudyError> {
    let gain = model.damper_gain(damping);
    let band = model.band_indices(&gain)?;
    let (cov, _) = model.covariance_indices(&gain)?;
    let car = HalfCar::new(
        config.vehicle,
        Suspension::Traditional(TraditionalParams { damping }),
    )
    .map_err(hiirs_spectra::SpectraError::from)?;
    let exact = config.evaluator()?.evaluate(&car)?;
    Ok(RoadFitCheck {
        damping,
        evaluator: [exact.ride_comfort, exact.road_holding],
        rational_road: [band.ride_comfort, band.road_holding],
        covariance: [cov.ride_comfort, cov.road_holding],
    })
}
