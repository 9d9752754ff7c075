//! Many designs at once, given as columns of numbers (one column per config key, one row per
//! design), as a notebook holds them: the linear indices of every row
//! ([`evaluate_columns`]), the objectives of a population of a [`DesignProblem`]
//! ([`evaluate_population`]), and the nonlinear indices of every row averaged over seeded
//! roads ([`simulate_columns`]). Rows run in parallel; results come back in row order, and
//! the first failing row (in row order, so the same for every thread count) is the error,
//! naming the row and its design.
//!
//! **Stopping.** Besides one `advance(1)` per finished row, every row reports
//! `advance(0)` before it starts (and a simulation during its integration), so a front end
//! whose progress hook unwinds (the Python package on Ctrl-C) stops the run within one
//! step instead of after the rows already queued.

use hiirs_config::{key_spec, suggest, Config, ConfigError};
use hiirs_model::SuspensionKind;
use hiirs_optim::Problem;
use hiirs_sim::{SimIndices, Weighting};
use hiirs_spectra::Indices;
use rayon::prelude::*;

use crate::design::{design_text, Design, DesignEvaluator};
use crate::problem::DesignProblem;
use crate::progress::Progress;
use crate::simulate::{scenario, InputKind, SimulationRequest};
use crate::{Index, StudyError};

/// Checks the columns of a batch: known numeric keys, each once, all of the same length.
/// Returns the number of rows: the columns' length, or 1 (the base config itself) when there
/// are no columns.
pub fn check_columns(keys: &[String], columns: &[Vec<f64>]) -> Result<usize, StudyError> {
    if keys.len() != columns.len() {
        return Err(StudyError::Input(format!(
            "{} keys for {} columns of values",
            keys.len(),
            columns.len()
        )));
    }
    for (i, key) in keys.iter().enumerate() {
        if keys[..i].contains(key) {
            return Err(StudyError::Input(format!("{key} is given twice")));
        }
        if key == "road.class" {
            return Err(StudyError::Input(
                "road.class is a letter, not a number: give one class for all designs, \
                 or vary road.roughness"
                    .into(),
            ));
        }
        if key_spec(key).is_none() {
            return Err(ConfigError::UnknownKey {
                key: key.clone(),
                suggestion: suggest(key).map(String::from),
                origin: String::new(),
            }
            .into());
        }
    }
    let rows = columns.first().map_or(1, Vec::len);
    if let Some(k) = columns.iter().position(|c| c.len() != rows) {
        return Err(StudyError::Input(format!(
            "{} has {} values but {} has {rows}: every key needs one value per design",
            keys[k],
            columns[k].len(),
            keys[0]
        )));
    }
    Ok(rows)
}

/// The design of row `row`.
fn design_of(keys: &[String], columns: &[Vec<f64>], row: usize) -> Design {
    keys.iter()
        .zip(columns)
        .map(|(k, c)| (k.clone(), c[row]))
        .collect()
}

/// The first error in row order, or every value.
fn first_error<T>(results: Vec<Result<T, StudyError>>) -> Result<Vec<T>, StudyError> {
    results.into_iter().collect()
}

/// The base config with row `row` applied and validated; a bad value is an input error
/// naming the row (the config's message names the key).
fn row_config(
    evaluator: &DesignEvaluator,
    design: &Design,
    row: usize,
) -> Result<Config, StudyError> {
    evaluator
        .config_of(design)
        .map_err(|e| StudyError::Input(format!("design {row}: {e}")))
}

/// A failure of row `row` during the run, naming the row and its design.
fn row_failure(kind: SuspensionKind, design: &Design, row: usize, e: StudyError) -> StudyError {
    e.context(&format!(
        "design {row} ({} {})",
        kind.label(),
        design_text(design)
    ))
}

/// The linear indices of suspension `kind` of every row: `columns[k][row]` is the value of
/// `keys[k]` in design `row`, applied to `base`. `progress` advances once per row. A bad
/// value is an input error, a failed evaluation a numerical one; both name the row.
pub fn evaluate_columns(
    base: &Config,
    keys: &[String],
    columns: &[Vec<f64>],
    kind: SuspensionKind,
    progress: &dyn Progress,
) -> Result<Vec<Indices>, StudyError> {
    check_columns(keys, columns)?;
    let evaluator = DesignEvaluator::new(base, keys)?;
    evaluate_columns_with(&evaluator, keys, columns, kind, progress)
}

/// [`evaluate_columns`] on an evaluator built before, by `DesignEvaluator::new(base, keys)`
/// for these keys or for keys that change the road exactly when these do
/// ([`crate::design::changes_road`]): a front end that evaluates designs on the same base
/// again and again builds the road's tables once.
pub fn evaluate_columns_with(
    evaluator: &DesignEvaluator,
    keys: &[String],
    columns: &[Vec<f64>],
    kind: SuspensionKind,
    progress: &dyn Progress,
) -> Result<Vec<Indices>, StudyError> {
    let rows = check_columns(keys, columns)?;
    progress.stage("evaluating designs", rows as u64);
    let one = |row: usize| {
        progress.advance(0);
        let design = design_of(keys, columns, row);
        let config = row_config(evaluator, &design, row)?;
        let indices = evaluator
            .evaluate(&config, kind)
            .map_err(|e| row_failure(kind, &design, row, e))?;
        progress.advance(1);
        Ok(indices)
    };
    if rows == 1 {
        // One design: no thread pool round trip (the per-call cost of a single design).
        return Ok(vec![one(0)?]);
    }
    first_error((0..rows).into_par_iter().map(one).collect())
}

/// The minimised objectives ([`Index::minimised`]) of every point of a population in the
/// search space of `problem` (`points[row]` has one coordinate per variable), in parallel.
pub fn evaluate_population(
    problem: &DesignProblem,
    points: &[Vec<f64>],
    progress: &dyn Progress,
) -> Result<Vec<Vec<f64>>, StudyError> {
    let n = problem.variables().len();
    if let Some(row) = points.iter().position(|p| p.len() != n) {
        return Err(StudyError::Input(format!(
            "design {row} has {} coordinates, the problem has {n} variables",
            points[row].len()
        )));
    }
    if let Some((row, _)) = points
        .iter()
        .enumerate()
        .find(|(_, p)| p.iter().any(|v| !v.is_finite()))
    {
        return Err(StudyError::Input(format!(
            "design {row}: every coordinate must be a finite number, got {:?}",
            points[row]
        )));
    }
    progress.stage("evaluating designs", points.len() as u64);
    first_error(
        points
            .par_iter()
            .enumerate()
            .map(|(row, x)| {
                progress.advance(0);
                let evaluation = problem
                    .evaluate(x)
                    .map_err(|e| e.context(&format!("design {row}")))?;
                progress.advance(1);
                Ok(evaluation.objectives)
            })
            .collect(),
    )
}

/// The roads of a nonlinear evaluation: each design is simulated on the seeded random road of
/// every seed, and its indices are the mean over the seeds.
///
/// ```
/// use hiirs_study::batch::NonlinearSettings;
/// let settings = NonlinearSettings::seeds(7, 3);
/// assert_eq!(settings.seeds, [7, 8, 9]);
/// assert_eq!(settings.duration, None); // the config's simulation.duration
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearSettings {
    /// Seeds of the roads (at least one); the same seeds give the same numbers on any
    /// machine and in any order.
    pub seeds: Vec<u64>,
    /// Analysed duration per road, s (default: the config's `simulation.duration`).
    pub duration: Option<f64>,
    /// Acceleration weighting of J1.
    pub weighting: Weighting,
}

impl NonlinearSettings {
    /// `count` seeds from `first` on, the config's duration, the paper's weighting.
    pub fn seeds(first: u64, count: usize) -> Self {
        Self {
            seeds: (0..count as u64).map(|k| first + k).collect(),
            duration: None,
            weighting: Weighting::Paper,
        }
    }
}

/// The value of an index in nonlinear indices; `None` for the roll gradient, which a road's
/// record does not hold (the nonlinear model reads it from a step steer, docs/model.md §11).
pub fn sim_value(index: Index, i: &SimIndices) -> Option<f64> {
    Some(match index {
        Index::RideComfort => i.ride_comfort,
        Index::RoadHolding => i.road_holding,
        Index::HarvestedPower => i.harvested_power,
        Index::RollAcceleration => i.roll_acceleration,
        Index::BounceAcceleration => i.bounce_acceleration,
        // The nonlinear model's own margin: the lowest absolute chamber pressure.
        Index::PressureMargin => i
            .chamber_min_pressure
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min),
        Index::RollGradient => return None,
    })
}

/// The mean of nonlinear indices over roads: every field averaged, except the pressure
/// extremes, which are the extremes over all roads.
pub fn mean_indices(all: &[SimIndices]) -> SimIndices {
    let n = all.len().max(1) as f64;
    let mean = |f: fn(&SimIndices) -> f64| all.iter().map(f).sum::<f64>() / n;
    SimIndices {
        ride_comfort: mean(|i| i.ride_comfort),
        bounce_acceleration: mean(|i| i.bounce_acceleration),
        roll_acceleration: mean(|i| i.roll_acceleration),
        bounce_acceleration_rms: mean(|i| i.bounce_acceleration_rms),
        roll_acceleration_rms: mean(|i| i.roll_acceleration_rms),
        road_holding: mean(|i| i.road_holding),
        road_holding_right: mean(|i| i.road_holding_right),
        road_holding_rms: mean(|i| i.road_holding_rms),
        harvested_power: mean(|i| i.harvested_power),
        motor_speed_mean: mean(|i| i.motor_speed_mean),
        motor_speed_rms: mean(|i| i.motor_speed_rms),
        min_pressure: all
            .iter()
            .map(|i| i.min_pressure)
            .fold(f64::INFINITY, f64::min),
        max_pressure: all
            .iter()
            .map(|i| i.max_pressure)
            .fold(f64::NEG_INFINITY, f64::max),
        chamber_min_pressure: std::array::from_fn(|k| {
            all.iter()
                .map(|i| i.chamber_min_pressure[k])
                .fold(f64::INFINITY, f64::min)
        }),
        cavitation_share: std::array::from_fn(|k| {
            all.iter().map(|i| i.cavitation_share[k]).sum::<f64>() / n
        }),
        cavitation_threshold: all.first().map(|i| i.cavitation_threshold).unwrap_or(0.0),
    }
}

/// The nonlinear indices of suspension `kind` of every row (see [`evaluate_columns`] for
/// the columns), each the mean over the roads of `settings` ([`mean_indices`]). Every
/// (design, road) pair is one parallel task; `progress` advances once per pair. Errors name
/// the row (and the seed for a failed simulation).
pub fn simulate_columns(
    base: &Config,
    keys: &[String],
    columns: &[Vec<f64>],
    kind: SuspensionKind,
    settings: &NonlinearSettings,
    progress: &dyn Progress,
) -> Result<Vec<SimIndices>, StudyError> {
    let rows = check_columns(keys, columns)?;
    if settings.seeds.is_empty() {
        return Err(StudyError::Input(
            "seeds: need at least one road seed".into(),
        ));
    }
    let evaluator = DesignEvaluator::new(base, keys)?;
    let configs: Vec<(Design, Config)> = first_error(
        (0..rows)
            .map(|row| {
                let design = design_of(keys, columns, row);
                let config = row_config(&evaluator, &design, row)?;
                Ok((design, config))
            })
            .collect(),
    )?;
    let seeds = &settings.seeds;
    progress.stage("simulating designs", (rows * seeds.len()) as u64);
    let runs: Vec<SimIndices> = first_error(
        (0..rows * seeds.len())
            .into_par_iter()
            .map(|task| {
                let (row, seed) = (task / seeds.len(), seeds[task % seeds.len()]);
                let (design, config) = &configs[row];
                let request = SimulationRequest {
                    suspension: kind,
                    input: InputKind::Road,
                    duration: settings.duration,
                    seed,
                    weighting: settings.weighting,
                    ..SimulationRequest::default()
                };
                progress.advance(0);
                let during = |_: f64| progress.advance(0);
                let result = scenario(config, &request)
                    .and_then(|s| Ok(hiirs_sim::simulate(&s, Some(&during))?))
                    .map_err(|e| {
                        row_failure(kind, design, row, e.context(&format!("seed {seed}")))
                    })?;
                progress.advance(1);
                Ok(result.indices)
            })
            .collect(),
    )?;
    Ok(runs.chunks(seeds.len()).map(mean_indices).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design;
    use crate::optimize::default_variables;
    use crate::progress::Silent;

    fn keys(k: &[&str]) -> Vec<String> {
        k.iter().map(|s| s.to_string()).collect()
    }

    /// Each row of a batch equals the single-design evaluation of the same config, and the
    /// rows come back in order (a reversed batch gives the reversed results).
    #[test]
    fn columns_equal_single_evaluations_in_order() {
        let base = Config::default();
        let k = keys(&["hiirs.cylinder_bore", "hiirs.external_resistance"]);
        let columns = vec![vec![0.03, 0.04, 0.05], vec![5.0, 20.0, 80.0]];
        let batch = evaluate_columns(&base, &k, &columns, SuspensionKind::Hiirs, &Silent).unwrap();
        for (row, got) in batch.iter().enumerate() {
            let mut config = base.clone();
            config.set_value(&k[0], columns[0][row]).unwrap();
            config.set_value(&k[1], columns[1][row]).unwrap();
            let want = design::evaluate(&config, SuspensionKind::Hiirs).unwrap();
            assert_eq!(got.ride_comfort.to_bits(), want.ride_comfort.to_bits());
            assert_eq!(
                got.harvested_power.to_bits(),
                want.harvested_power.to_bits()
            );
        }
        // A larger bore stiffens the hydraulic coupling: the designs differ.
        assert_ne!(batch[0].ride_comfort, batch[2].ride_comfort);
        let reversed: Vec<Vec<f64>> = columns
            .iter()
            .map(|c| c.iter().rev().copied().collect())
            .collect();
        let back = evaluate_columns(&base, &k, &reversed, SuspensionKind::Hiirs, &Silent).unwrap();
        assert_eq!(back[0], batch[2]);
        assert_eq!(back[2], batch[0]);
    }

    /// Bad input is an input error naming the key, and for a bad value the row.
    #[test]
    fn bad_columns_name_the_key_and_row() {
        let base = Config::default();
        let kind = SuspensionKind::Hiirs;
        let err = |k: &[&str], c: Vec<Vec<f64>>| {
            evaluate_columns(&base, &keys(k), &c, kind, &Silent).unwrap_err()
        };
        let e = err(&["hiirs.cylinder_bor"], vec![vec![0.04]]);
        assert!(
            e.is_input() && e.to_string().contains("hiirs.cylinder_bore"),
            "{e}"
        );
        let e = err(
            &["hiirs.cylinder_bore", "hiirs.external_resistance"],
            vec![vec![0.04, 0.05], vec![10.0]],
        );
        assert!(
            e.is_input() && e.to_string().contains("hiirs.external_resistance"),
            "{e}"
        );
        let e = err(&["hiirs.cylinder_bore"], vec![vec![0.04, f64::NAN, 0.05]]);
        let text = e.to_string();
        assert!(
            e.is_input() && text.contains("design 1") && text.contains("hiirs.cylinder_bore"),
            "{text}"
        );
        let e = err(&["hiirs.cylinder_bore"], vec![vec![0.04, 0.05, -1.0]]);
        assert!(e.is_input() && e.to_string().contains("design 2"), "{e}");
        let base_only = evaluate_columns(&base, &[], &[], kind, &Silent).unwrap();
        let prebuilt = DesignEvaluator::new(&base, &[]).unwrap();
        let again = evaluate_columns_with(&prebuilt, &[], &[], kind, &Silent).unwrap();
        assert_eq!(again, base_only);
        assert_eq!(base_only, vec![design::evaluate(&base, kind).unwrap()]);
        let e = err(&["road.class"], vec![vec![3.0]]);
        assert!(e.is_input() && e.to_string().contains("road.class"), "{e}");
    }

    /// The population's objectives are the problem's own, J3 negated (minimised).
    #[test]
    fn population_objectives_are_the_problems() {
        let problem = DesignProblem::new(
            &Config::default(),
            SuspensionKind::Hiirs,
            default_variables(SuspensionKind::Hiirs),
            crate::front::OBJECTIVES.to_vec(),
        )
        .unwrap();
        let points = vec![vec![10.0, 0.04, 5e-5], vec![100.0, 0.02, 2e-5]];
        let f = evaluate_population(&problem, &points, &Silent).unwrap();
        for (x, fx) in points.iter().zip(&f) {
            let indices = problem.indices(&problem.design(x)).unwrap();
            assert_eq!(fx[0], indices.ride_comfort);
            assert_eq!(fx[2], -indices.harvested_power);
            assert!(indices.harvested_power > 0.0);
        }
        let e = evaluate_population(&problem, &[vec![1.0, 0.04]], &Silent).unwrap_err();
        assert!(e.is_input(), "{e}");
    }

    /// Every row reports before it starts (so a hook that unwinds stops the run within one
    /// row) and once when it is done.
    #[test]
    fn rows_report_before_they_start() {
        use crate::ProgressEvent;
        use std::sync::atomic::{AtomicU64, Ordering};
        let (starts, done) = (AtomicU64::new(0), AtomicU64::new(0));
        let progress = |e: ProgressEvent<'_>| match e {
            ProgressEvent::Advance(0) => {
                starts.fetch_add(1, Ordering::Relaxed);
            }
            ProgressEvent::Advance(n) => {
                done.fetch_add(n, Ordering::Relaxed);
            }
            _ => {}
        };
        let k = keys(&["hiirs.cylinder_bore"]);
        let columns = vec![vec![0.03, 0.04, 0.05, 0.06]];
        evaluate_columns(
            &Config::default(),
            &k,
            &columns,
            SuspensionKind::Hiirs,
            &progress,
        )
        .unwrap();
        assert_eq!(starts.load(Ordering::Relaxed), 4);
        assert_eq!(done.load(Ordering::Relaxed), 4);
        // A hook that unwinds at the first report stops the batch before any row finishes.
        let stop = |e: ProgressEvent<'_>| {
            if e == ProgressEvent::Advance(0) {
                panic!("stop");
            }
        };
        let stopped = std::panic::catch_unwind(|| {
            evaluate_columns(
                &Config::default(),
                &k,
                &columns,
                SuspensionKind::Hiirs,
                &stop,
            )
        });
        assert!(stopped.is_err());
    }

    /// The nonlinear mean over seeds is the mean of the single-seed runs, and it does not
    /// depend on how the (design, seed) tasks are ordered: one design with seeds [a, b]
    /// averages the runs of [a] and [b].
    #[test]
    fn nonlinear_mean_over_seeds() {
        let mut base = Config::default();
        base.simulation.duration = 2.0;
        let k = keys(&["hiirs.external_resistance"]);
        let c = vec![vec![20.0]];
        let run = |seeds: Vec<u64>| {
            let settings = NonlinearSettings {
                seeds,
                duration: Some(2.0),
                weighting: Weighting::Paper,
            };
            simulate_columns(&base, &k, &c, SuspensionKind::Hiirs, &settings, &Silent).unwrap()[0]
        };
        let (a, b, both) = (run(vec![7]), run(vec![8]), run(vec![7, 8]));
        assert!(
            a.ride_comfort != b.ride_comfort,
            "different roads give different records"
        );
        let mean = 0.5 * (a.ride_comfort + b.ride_comfort);
        assert!((both.ride_comfort - mean).abs() <= 1e-15 * mean);
        assert_eq!(both.min_pressure, a.min_pressure.min(b.min_pressure));
        assert!(both.harvested_power > 0.0);
    }
}
