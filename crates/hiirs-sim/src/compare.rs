//! The linear frequency-domain indices beside the nonlinear time-domain ones over several
//! seeds, with Student-t confidence intervals (docs/model.md §3–§5 against the model of
//! `docs/nonlinear.md`).

use hiirs_model::{HalfCar, Suspension, SuspensionKind, VehicleParams};
use hiirs_spectra::{Band, Evaluator, RecordResolution, RoadParams};
use rayon::prelude::*;
use serde::Serialize;

use crate::simulate::{simulate, InputSpec, Scenario, SimIndices, Weighting};
use crate::{NonlinearParams, SimError};

/// The indices compared.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Figures {
    /// `J1`, m/s².
    pub ride_comfort: f64,
    /// `J2` (left tire), N.
    pub road_holding: f64,
    /// `J3`, W.
    pub harvested_power: f64,
    /// Weighted bounce acceleration RMS, m/s².
    pub bounce_acceleration: f64,
    /// Weighted roll acceleration RMS, rad/s².
    pub roll_acceleration: f64,
}

impl Figures {
    fn of(s: &SimIndices) -> Self {
        Figures {
            ride_comfort: s.ride_comfort,
            road_holding: s.road_holding,
            harvested_power: s.harvested_power,
            bounce_acceleration: s.bounce_acceleration,
            roll_acceleration: s.roll_acceleration,
        }
    }

    /// The five figures `[J1, J2, J3, bounce, roll]`.
    pub fn to_array(self) -> [f64; 5] {
        [
            self.ride_comfort,
            self.road_holding,
            self.harvested_power,
            self.bounce_acceleration,
            self.roll_acceleration,
        ]
    }

    /// The figures of `[J1, J2, J3, bounce, roll]`.
    pub fn from_array(a: [f64; 5]) -> Self {
        Figures {
            ride_comfort: a[0],
            road_holding: a[1],
            harvested_power: a[2],
            bounce_acceleration: a[3],
            roll_acceleration: a[4],
        }
    }
}

/// One suspension's comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KindComparison {
    /// The suspension.
    pub suspension: SuspensionKind,
    /// Linear frequency-domain indices (the `Evaluator`; `J3` with the shared-motor
    /// rectified mean square of docs/model.md §5).
    pub linear: Figures,
    /// Mean of the nonlinear time-domain indices over the seeds.
    pub nonlinear: Figures,
    /// Half-width of the 95 % Student-t confidence interval of that mean.
    pub ci: Figures,
    /// `(nonlinear − linear) / linear` (0 where the linear value is 0).
    pub relative_gap: Figures,
    /// Per-index: is the linear value inside the confidence interval?
    pub linear_within_ci: [bool; 5],
    /// The per-seed values.
    pub per_seed: Vec<Figures>,
    /// Worst relative energy-balance residual over the seeds.
    pub worst_energy_residual: f64,
    /// How far each record can measure the linear model's stationary indices
    /// (`hiirs_spectra::record`): where it does not, the gap is partly the record's.
    pub record_resolution: RecordResolution,
}

/// The comparison of TS and HIIRS.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Traditional suspension.
    pub ts: KindComparison,
    /// HIIRS.
    pub hiirs: KindComparison,
    /// Seeds used (`first_seed ..`).
    pub seeds: Vec<u64>,
    /// Record length per seed, s.
    pub duration: f64,
    /// Confidence level of the intervals.
    pub confidence: f64,
}

/// Two-sided 97.5 % quantile of Student's t with `df` degrees of freedom: the published
/// 3-decimal table up to 30, above it the Cornish–Fisher expansion in `1/df` about the normal
/// quantile (Abramowitz & Stegun 26.7.5, three terms: error about 1e-6 for df > 30, where the
/// first correction alone, `1.96 + 2.37/df`, is 0.002 low at df = 40).
pub fn student_t975(df: usize) -> f64 {
    const T: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::INFINITY,
        1..=30 => T[df - 1],
        _ => {
            let z = 1.959_963_984_540_054_f64;
            let nu = df as f64;
            let g1 = (z.powi(3) + z) / 4.0;
            let g2 = (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / 96.0;
            let g3 = (3.0 * z.powi(7) + 19.0 * z.powi(5) + 17.0 * z.powi(3) - 15.0 * z) / 384.0;
            z + g1 / nu + g2 / (nu * nu) + g3 / (nu * nu * nu)
        }
    }
}

/// Settings of a comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompareOptions {
    /// Number of seeds (≥ 2).
    pub seeds: usize,
    /// First seed.
    pub first_seed: u64,
    /// Record length per seed, s.
    pub duration: f64,
    /// Relative tolerance of the linear frequency integration.
    pub tolerance: f64,
}

/// Compares one suspension: linear indices and nonlinear ones over the seeds.
#[allow(clippy::too_many_arguments)]
pub fn compare_one(
    vehicle: &VehicleParams,
    suspension: &Suspension,
    road: &RoadParams,
    band: &Band,
    nonlinear: &NonlinearParams,
    options: &CompareOptions,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<KindComparison, SimError> {
    if options.seeds < 2 {
        return Err(SimError::InvalidParameter {
            name: "seeds",
            value: options.seeds as f64,
            expected: "at least 2 seeds for a confidence interval",
        });
    }
    let scenario = |seed: u64| Scenario {
        vehicle: *vehicle,
        suspension: *suspension,
        road: *road,
        band: *band,
        nonlinear: *nonlinear,
        input: InputSpec::Road,
        seed,
        duration: options.duration,
        weighting: Weighting::Paper,
    };
    // All seeds' work together, and the memory of the runs made at once, before any runs.
    nonlinear.validate()?;
    crate::budget::check(
        &scenario(options.first_seed),
        options.seeds,
        rayon::current_num_threads(),
    )?;
    let evaluator = Evaluator::new(*road, *band, options.tolerance)?;
    let car = HalfCar::new(*vehicle, *suspension)?;
    let lin = evaluator.evaluate(&car)?;
    let record_resolution =
        evaluator.record_resolution_of(&car, road_period(options.duration, nonlinear), &lin)?;
    let linear = Figures {
        ride_comfort: lin.ride_comfort,
        road_holding: lin.road_holding,
        harvested_power: lin.harvested_power,
        bounce_acceleration: lin.bounce_acceleration,
        roll_acceleration: lin.roll_acceleration,
    };
    let runs: Result<Vec<_>, SimError> = (0..options.seeds)
        .into_par_iter()
        .map(|i| {
            let r = simulate(&scenario(options.first_seed + i as u64), None)?;
            if let Some(p) = progress {
                p(1);
            }
            Ok((Figures::of(&r.indices), r.energy.relative_residual))
        })
        .collect();
    let runs = runs?;
    let n = runs.len() as f64;
    let mut mean = [0.0; 5];
    for (f, _) in &runs {
        for (m, v) in mean.iter_mut().zip(f.to_array()) {
            *m += v / n;
        }
    }
    let mut var = [0.0; 5];
    for (f, _) in &runs {
        for (k, v) in f.to_array().iter().enumerate() {
            var[k] += (v - mean[k]).powi(2) / (n - 1.0);
        }
    }
    let t = student_t975(runs.len() - 1);
    let half: [f64; 5] = std::array::from_fn(|k| t * (var[k] / n).sqrt());
    let lin_a = linear.to_array();
    let gap: [f64; 5] = std::array::from_fn(|k| {
        if lin_a[k] != 0.0 {
            (mean[k] - lin_a[k]) / lin_a[k]
        } else {
            0.0
        }
    });
    let within: [bool; 5] = std::array::from_fn(|k| (mean[k] - lin_a[k]).abs() <= half[k]);
    Ok(KindComparison {
        suspension: suspension.kind(),
        linear,
        nonlinear: Figures::from_array(mean),
        ci: Figures::from_array(half),
        relative_gap: Figures::from_array(gap),
        linear_within_ci: within,
        per_seed: runs.iter().map(|(f, _)| *f).collect(),
        worst_energy_residual: runs.iter().map(|(_, e)| e.abs()).fold(0.0, f64::max),
        record_resolution,
    })
}

/// The period of the road a random-road record of `duration` s synthesises: the duration in
/// whole road samples (`simulation.road_rate`), s. Its lines `k/period` carry the road's power.
pub fn road_period(duration: f64, nonlinear: &NonlinearParams) -> f64 {
    (duration * nonlinear.road_rate).round() / nonlinear.road_rate
}

/// How far the random-road record of `s` can measure its car's stationary indices, by the
/// linear frequency-domain model of the car (`hiirs_spectra::record`); `None` for the other
/// inputs. Quadrature to `tolerance`.
pub fn record_resolution(
    s: &Scenario,
    tolerance: f64,
) -> Result<Option<RecordResolution>, SimError> {
    if s.input != InputSpec::Road {
        return Ok(None);
    }
    let evaluator = Evaluator::new(s.road, s.band, tolerance)?;
    let car = HalfCar::new(s.vehicle, s.suspension)?;
    Ok(Some(evaluator.record_resolution(
        &car,
        road_period(s.duration, &s.nonlinear),
    )?))
}

/// Compares TS and HIIRS (the `hiirs simulate --compare` report, callable without the CLI).
#[allow(clippy::too_many_arguments)]
pub fn compare(
    vehicle: &VehicleParams,
    traditional: &Suspension,
    hiirs: &Suspension,
    road: &RoadParams,
    band: &Band,
    nonlinear: &NonlinearParams,
    options: &CompareOptions,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<Comparison, SimError> {
    let ts = compare_one(
        vehicle,
        traditional,
        road,
        band,
        nonlinear,
        options,
        progress,
    )?;
    let hi = compare_one(vehicle, hiirs, road, band, nonlinear, options, progress)?;
    Ok(Comparison {
        ts,
        hiirs: hi,
        seeds: (0..options.seeds as u64)
            .map(|i| options.first_seed + i)
            .collect(),
        duration: options.duration,
        confidence: 0.95,
    })
}
