//! `hiirs._hiirs`: the native half of the Python package `hiirs`. A thin layer: every
//! computation is a call into `hiirs-study`; this crate turns Python values into its inputs
//! and its results into dicts of numpy arrays. The Python half (`python/hiirs`) reads
//! dicts and DataFrames into columns and holds the pymoo, SALib and Dask adapters.

mod control;
mod convert;
mod run;

use std::sync::{Arc, Mutex};

use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_study::batch::{self, NonlinearSettings};
use hiirs_study::design::changes_road;
use hiirs_study::front::{run as run_pareto, ParetoSettings};
use hiirs_study::optimize::{run as run_optimize, variables_from_lists, OptimizeSettings};
use hiirs_study::problem::DesignProblem;
use hiirs_study::sensitivity::{
    run as run_sensitivity, Analysis, Method, SensitivityRequest, SensitivitySettings,
};
use hiirs_study::simulate::{parse_weighting, scenario, SimulationRequest};
use hiirs_study::{DesignEvaluator, DesignVariable, Index, KeyRange, StudyError};
use numpy::{PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use convert::{
    config_from, index, input, matrix, record_dict, simulation_request, suspension, to_python,
};
use run::{run_long, run_short, to_py, NumericalError};

/// Every numeric config key as `(key, default, unit, meaning)`, in the order of the
/// config file.
#[pyfunction]
fn config_keys(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let defaults = Config::default();
    let rows: Vec<(String, f64, String, String)> = hiirs_config::keys()
        .iter()
        .map(|k| {
            (
                k.key.to_string(),
                (k.get)(&defaults),
                k.unit.to_string(),
                k.meaning.to_string(),
            )
        })
        .collect();
    PyList::new(py, rows)
}

/// Every reported quantity of the linear indices as `(key, unit, meaning)`, in the order of
/// the dicts of `evaluate` (and of `hiirs evaluate --json`).
#[pyfunction]
fn index_fields(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let rows: Vec<(&str, &str, &str)> = hiirs_spectra::INDEX_FIELDS
        .iter()
        .map(|f| (f.key, f.unit, f.meaning))
        .collect();
    PyList::new(py, rows)
}

/// Every index a study can optimise as `(key, symbol, maximised, paper)`, in the order of
/// the reports (the paper's J1, J2, J3 first).
#[pyfunction]
fn studied_indices(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let rows: Vec<(&str, &str, bool, bool)> = Index::ALL
        .iter()
        .map(|i| (i.key(), i.symbol(), i.maximised(), i.paper_row().is_some()))
        .collect();
    PyList::new(py, rows)
}

/// The default config as `{key: value}` (per-side keys only where the sides differ).
#[pyfunction]
fn default_config(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    to_python(py, &Config::default().values())
}

/// Columns of numbers from numpy arrays.
fn columns(arrays: Vec<PyReadonlyArray1<'_, f64>>) -> Vec<Vec<f64>> {
    arrays.iter().map(|a| a.as_array().to_vec()).collect()
}

/// The evaluator of the last base config (and whether its keys change the road), kept
/// between calls: building the road's tables costs more than evaluating one design.
static EVALUATOR: Mutex<Option<(Config, bool, Arc<DesignEvaluator>)>> = Mutex::new(None);

/// The evaluator of designs varying `keys` of `base`, from the cache when the base is the
/// last one.
fn design_evaluator(base: &Config, keys: &[String]) -> Result<Arc<DesignEvaluator>, StudyError> {
    let own_road = keys.iter().any(|k| changes_road(k));
    let mut slot = EVALUATOR.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((config, own, evaluator)) = slot.as_ref() {
        if config == base && *own == own_road {
            return Ok(evaluator.clone());
        }
    }
    let evaluator = Arc::new(DesignEvaluator::new(base, keys)?);
    *slot = Some((base.clone(), own_road, evaluator.clone()));
    Ok(evaluator)
}

/// The linear indices of many designs (`columns[k][row]` is `keys[k]` of design `row`).
#[pyfunction]
#[pyo3(signature = (keys, columns, suspension_name, config=None, extra=None))]
fn evaluate_columns<'py>(
    py: Python<'py>,
    keys: Vec<String>,
    columns: Vec<PyReadonlyArray1<'py, f64>>,
    suspension_name: &str,
    config: Option<&Bound<'py, PyAny>>,
    extra: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let base = config_from(config, extra)?;
    let kind = suspension(suspension_name)?;
    let columns = self::columns(columns);
    let rows = columns.first().map_or(1, Vec::len);
    let evaluator = design_evaluator(&base, &keys).map_err(to_py)?;
    let work = |p: &dyn hiirs_study::Progress| {
        batch::evaluate_columns_with(&evaluator, &keys, &columns, kind, p)
    };
    let indices = if rows <= 64 {
        run_short(py, work)?
    } else {
        run_long(py, None, work)?
    };
    convert::indices_columns(py, &indices)
}

/// The linear indices of one design given as numbers: floats (and `motor_flow_rms` as a
/// 2-array), without the arrays of [`evaluate_columns`].
#[pyfunction]
#[pyo3(signature = (keys, values, suspension_name, config=None, extra=None))]
fn evaluate_design<'py>(
    py: Python<'py>,
    keys: Vec<String>,
    values: Vec<f64>,
    suspension_name: &str,
    config: Option<&Bound<'py, PyAny>>,
    extra: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let base = config_from(config, extra)?;
    let kind = suspension(suspension_name)?;
    let columns: Vec<Vec<f64>> = values.into_iter().map(|v| vec![v]).collect();
    let evaluator = design_evaluator(&base, &keys).map_err(to_py)?;
    let mut indices = run_short(py, |p| {
        batch::evaluate_columns_with(&evaluator, &keys, &columns, kind, p)
    })?;
    let i = indices.pop().ok_or_else(|| input("no design".into()))?;
    convert::indices_dict(py, &i)
}

/// Seconds per call of the engine alone on one design of the default config (`repeats`
/// calls, the evaluator built once as for `evaluate`): the reference of the per-call
/// overhead measured by `scripts/bench-python.py`.
#[pyfunction]
fn _engine_seconds_per_design(py: Python<'_>, repeats: usize) -> PyResult<f64> {
    let base = Config::default();
    let keys = vec!["hiirs.cylinder_bore".to_string()];
    let columns = vec![vec![0.04]];
    let evaluator = design_evaluator(&base, &keys).map_err(to_py)?;
    run_short(py, |p| {
        let start = std::time::Instant::now();
        for _ in 0..repeats.max(1) {
            batch::evaluate_columns_with(&evaluator, &keys, &columns, SuspensionKind::Hiirs, p)?;
        }
        Ok(start.elapsed().as_secs_f64() / repeats.max(1) as f64)
    })
}

/// The nonlinear indices of many designs, each the mean over the seeded roads.
#[pyfunction]
#[pyo3(signature = (keys, columns, suspension_name, seeds, duration=None, weighting="paper", config=None, extra=None, threads=None))]
#[allow(clippy::too_many_arguments)]
fn simulate_columns<'py>(
    py: Python<'py>,
    keys: Vec<String>,
    columns: Vec<PyReadonlyArray1<'py, f64>>,
    suspension_name: &str,
    seeds: Vec<u64>,
    duration: Option<f64>,
    weighting: &str,
    config: Option<&Bound<'py, PyAny>>,
    extra: Option<&Bound<'py, PyDict>>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let base = config_from(config, extra)?;
    let kind = suspension(suspension_name)?;
    let settings = NonlinearSettings {
        seeds,
        duration,
        weighting: parse_weighting(weighting).map_err(input)?,
    };
    let columns = self::columns(columns);
    let indices = run_long(py, threads, |p| {
        batch::simulate_columns(&base, &keys, &columns, kind, &settings, p)
    })?;
    convert::sim_columns(py, &indices)
}

/// A design problem (variables, objectives, suspension, base config) built once, evaluated
/// for whole populations.
#[pyclass(module = "hiirs._hiirs", frozen)]
struct Problem {
    problem: DesignProblem,
}

#[pymethods]
impl Problem {
    /// `variables`: `(key, lower, upper, log)`; `objectives`: index names.
    #[new]
    #[pyo3(signature = (variables, objectives, suspension_name="hiirs", config=None, extra=None))]
    fn new(
        variables: Vec<(String, f64, f64, bool)>,
        objectives: Vec<String>,
        suspension_name: &str,
        config: Option<&Bound<'_, PyAny>>,
        extra: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let base = config_from(config, extra)?;
        let kind = suspension(suspension_name)?;
        let variables = variables
            .into_iter()
            .map(|(key, lower, upper, log)| DesignVariable {
                key,
                lower,
                upper,
                log,
            })
            .collect();
        let objectives = objectives
            .iter()
            .map(|o| index(o))
            .collect::<PyResult<Vec<Index>>>()?;
        let problem = DesignProblem::new(&base, kind, variables, objectives).map_err(to_py)?;
        Ok(Self { problem })
    }

    /// Lower and upper bounds of the search space (`ln` of the bounds for log variables).
    fn search_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.problem
            .variables()
            .iter()
            .map(|v| v.search_bounds())
            .unzip()
    }

    /// The config values of search-space points (`n × d`).
    fn values<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let x = x.as_array();
        let vars = self.problem.variables();
        let flat: Vec<f64> = x
            .rows()
            .into_iter()
            .flat_map(|r| {
                vars.iter()
                    .zip(r)
                    .map(|(v, &s)| v.value(s))
                    .collect::<Vec<_>>()
            })
            .collect();
        matrix(py, flat, x.nrows(), vars.len())
    }

    /// The minimised objectives (`n × m`; maximised indices negated) of search-space points
    /// (`n × d`), on all cores.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let points: Vec<Vec<f64>> = x
            .as_array()
            .rows()
            .into_iter()
            .map(|r| r.to_vec())
            .collect();
        let m = self.problem.objectives().len();
        let work =
            |p: &dyn hiirs_study::Progress| batch::evaluate_population(&self.problem, &points, p);
        let f = if points.len() <= 64 {
            run_short(py, work)?
        } else {
            run_long(py, None, work)?
        };
        matrix(py, f.concat(), points.len(), m)
    }
}

/// Response spectra of one design on its road.
#[pyfunction]
#[pyo3(signature = (suspension_name, points, config=None, extra=None))]
fn response<'py>(
    py: Python<'py>,
    suspension_name: &str,
    points: usize,
    config: Option<&Bound<'py, PyAny>>,
    extra: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let base = config_from(config, extra)?;
    let kind = suspension(suspension_name)?;
    let designs = vec![(kind.name().to_string(), base, kind)];
    let mut out = run_short(py, |_| hiirs_study::response::run(&designs, points))?;
    let (_, s) = out.pop().ok_or_else(|| input("no design".into()))?;
    let dict = PyDict::new(py);
    let series = [
        ("frequency", &s.frequency),
        ("bounce_acceleration", &s.bounce_acceleration),
        (
            "bounce_acceleration_weighted",
            &s.bounce_acceleration_weighted,
        ),
        ("roll_acceleration", &s.roll_acceleration),
        ("roll_acceleration_weighted", &s.roll_acceleration_weighted),
        ("tire_load_left", &s.tire_load_left),
        ("tire_load_right", &s.tire_load_right),
        ("motor_flow_left", &s.motor_flow_left),
        ("motor_flow_right", &s.motor_flow_right),
    ];
    for (name, values) in series {
        dict.set_item(name, numpy::PyArray1::from_slice(py, values))?;
    }
    let n = s.frequency.len();
    let flat: Vec<f64> = s.magnitude.iter().flatten().flatten().copied().collect();
    let magnitude = numpy::PyArray1::from_vec(py, flat).reshape([4, 2, n])?;
    dict.set_item("magnitude", magnitude)?;
    dict.set_item("dof_names", hiirs_spectra::spectra::DOF_NAMES.to_vec())?;
    dict.set_item("input_names", hiirs_spectra::spectra::INPUT_NAMES.to_vec())?;
    Ok(dict)
}

/// The cornering of one design (docs/model.md §11): its figures, the step steer's history
/// (deg, deg/s, N) and the sine steer's curve.
#[pyfunction]
#[pyo3(signature = (suspension_name, config=None, extra=None))]
fn cornering<'py>(
    py: Python<'py>,
    suspension_name: &str,
    config: Option<&Bound<'py, PyAny>>,
    extra: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let base = config_from(config, extra)?;
    let kind = suspension(suspension_name)?;
    let record = run_short(py, |_| {
        hiirs_study::cornering::cornering_record(&base, kind)
    })?;
    let dict = PyDict::new(py);
    let (c, step) = (&record.indices, &record.indices.step);
    let figures = [
        ("roll_gradient", c.roll_gradient),
        ("steady_roll", step.steady_roll),
        ("peak_roll", step.peak_roll),
        ("overshoot", step.overshoot),
        ("settling_time", step.settling_time),
        ("peak_roll_rate", step.peak_roll_rate),
        ("peak_load_transfer", step.peak_load_transfer),
        ("load_transfer_ratio", step.load_transfer_ratio),
        ("sine_peak_gain", c.sine_peak_gain),
        ("sine_peak_frequency", c.sine_peak_frequency),
    ];
    for (name, value) in figures {
        dict.set_item(name, value)?;
    }
    let h = &record.step.history;
    let degrees = |x: &[f64]| x.iter().map(|v| v.to_degrees()).collect::<Vec<f64>>();
    let time: Vec<f64> = (0..h.roll.len()).map(|k| k as f64 * h.interval).collect();
    let series = [
        ("time", time),
        ("roll", degrees(&h.roll)),
        ("roll_rate", degrees(&h.roll_rate)),
        ("load_transfer", h.load_transfer.clone()),
        ("sine_frequency", record.sine.frequency.clone()),
        ("sine_gain", record.sine.gain.clone()),
        ("sine_phase", record.sine.phase.clone()),
    ];
    for (name, values) in series {
        dict.set_item(name, numpy::PyArray1::from_vec(py, values))?;
    }
    Ok(dict)
}

/// One nonlinear simulation: time histories and indices.
#[pyfunction]
#[pyo3(signature = (suspension_name, input_kind, duration, seed, frequency, amplitude, height, length, tracks, weighting, config=None, extra=None))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    suspension_name: &str,
    input_kind: &str,
    duration: Option<f64>,
    seed: u64,
    frequency: f64,
    amplitude: f64,
    height: Option<f64>,
    length: f64,
    tracks: Option<&str>,
    weighting: &str,
    config: Option<&Bound<'py, PyAny>>,
    extra: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let base = config_from(config, extra)?;
    let request = SimulationRequest {
        suspension: suspension(suspension_name)?,
        ..simulation_request(
            input_kind, duration, seed, frequency, amplitude, height, length, tracks, weighting,
        )?
    };
    let scenario = scenario(&base, &request).map_err(to_py)?;
    let resolution = hiirs_study::simulate::record_resolution(&scenario, &base).map_err(to_py)?;
    let (result, cornering) = run_long(py, Some(1), |p| {
        let result = hiirs_study::simulate::run(&scenario, p)?;
        let cornering = hiirs_study::simulate::cornering_summary(&scenario, &result)?;
        Ok((result, cornering))
    })?;
    let dict = to_python(py, &result)?.downcast_into::<PyDict>()?;
    if let Some(c) = &cornering {
        dict.set_item("cornering", to_python(py, c)?)?;
    }
    if let Some(r) = &resolution {
        dict.set_item("record_resolution", to_python(py, r)?)?;
    }
    dict.set_item("record", record_dict(py, &result.record)?)?;
    Ok(dict)
}

/// Morris screening or Sobol' indices of the objectives over a box of config keys.
#[pyfunction]
#[pyo3(signature = (method, parameters, bounds, trajectories, samples, levels, pool, seed, scale, suspension_name, config=None, extra=None))]
#[allow(clippy::too_many_arguments)]
fn sensitivity<'py>(
    py: Python<'py>,
    method: &str,
    parameters: Vec<String>,
    bounds: Vec<(String, f64, f64)>,
    trajectories: Option<usize>,
    samples: Option<usize>,
    levels: Option<usize>,
    pool: Option<usize>,
    seed: u64,
    scale: &str,
    suspension_name: &str,
    config: Option<&Bound<'py, PyAny>>,
    extra: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let base = config_from(config, extra)?;
    let request = SensitivityRequest {
        method: method.parse::<Method>().map_err(input)?,
        parameters,
        bounds: key_ranges(&bounds),
        trajectories,
        samples,
        levels,
        pool,
        seed,
        scale: match scale {
            "uniform" => hiirs_sensitivity::Scale::Uniform,
            "log" => hiirs_sensitivity::Scale::Log,
            other => return Err(input(format!("scale '{other}': expected uniform or log"))),
        },
        suspension: suspension(suspension_name)?,
    };
    let settings = SensitivitySettings::from_request(&request).map_err(to_py)?;
    let report = run_long(py, None, |p| run_sensitivity(&base, &settings, p))?;
    let dict = PyDict::new(py);
    dict.set_item("method", settings.method.name())?;
    dict.set_item("suspension", settings.suspension.name())?;
    convert::name_model(&dict, &base, settings.suspension)?;
    dict.set_item("seed", settings.seed)?;
    dict.set_item("parameters", to_python(py, &settings.parameters)?)?;
    let names: Vec<&str> = report.objectives.iter().map(|o| o.key()).collect();
    dict.set_item("objectives", names)?;
    let k = settings.parameters.len();
    let points = report.points();
    dict.set_item("points", matrix(py, points.concat(), points.len(), k)?)?;
    let m = report.objectives.len();
    dict.set_item(
        "outputs",
        matrix(py, report.outputs.concat(), report.outputs.len(), m)?,
    )?;
    let indices = PyDict::new(py);
    for (o, objective) in report.objectives.iter().enumerate() {
        let table = PyDict::new(py);
        match &report.analysis {
            Analysis::Morris { .. } => {
                let rows = report.morris_rows(o).unwrap_or_default();
                let col = |f: fn(&hiirs_study::sensitivity::MorrisRow) -> f64| {
                    numpy::PyArray1::from_vec(py, rows.iter().map(f).collect())
                };
                table.set_item("mu", col(|r| r.mu))?;
                table.set_item("mu_star", col(|r| r.mu_star))?;
                table.set_item("sigma", col(|r| r.sigma))?;
                table.set_item("mu_star_conf", col(|r| r.mu_star_conf))?;
                table.set_item("share", col(|r| r.share))?;
                table.set_item("cumulative_share", col(|r| r.cumulative_share))?;
                table.set_item("rank", rows.iter().map(|r| r.rank).collect::<Vec<_>>())?;
                if let Some(paper) = report.paper_shares(o) {
                    table.set_item("paper_share", numpy::PyArray1::from_vec(py, paper))?;
                }
            }
            Analysis::Sobol { analysis, .. } => {
                let s = &analysis.outputs[o];
                table.set_item("variance", s.variance)?;
                for (name, v) in [
                    ("first_order", &s.first_order),
                    ("first_order_conf", &s.first_order_conf),
                    ("total_order", &s.total_order),
                    ("total_order_conf", &s.total_order_conf),
                ] {
                    table.set_item(name, numpy::PyArray1::from_slice(py, v))?;
                }
            }
        }
        indices.set_item(objective.key(), table)?;
    }
    dict.set_item("indices", indices)?;
    Ok(dict)
}

/// The ranges of Python's `{key: (lower, upper)}` (as `(key, lower, upper)` tuples).
fn key_ranges(bounds: &[(String, f64, f64)]) -> Vec<KeyRange> {
    bounds
        .iter()
        .map(|(key, lower, upper)| KeyRange::new(key.clone(), *lower, *upper))
        .collect()
}

/// The genetic algorithm on one objective of one suspension.
#[pyfunction]
#[pyo3(signature = (objective, suspension_name, variables, bounds, log_space, population, generations, seed, config=None, extra=None))]
#[allow(clippy::too_many_arguments)]
fn optimize<'py>(
    py: Python<'py>,
    objective: &str,
    suspension_name: &str,
    variables: Vec<String>,
    bounds: Vec<(String, f64, f64)>,
    log_space: bool,
    population: usize,
    generations: usize,
    seed: u64,
    config: Option<&Bound<'py, PyAny>>,
    extra: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let base = config_from(config, extra)?;
    let kind = suspension(suspension_name)?;
    let objective = index(objective)?;
    let settings = OptimizeSettings {
        variables: variables_from_lists(kind, &variables, &key_ranges(&bounds), log_space)
            .map_err(to_py)?,
        population,
        generations,
        seed,
        ..OptimizeSettings::paper(kind, objective)
    };
    let report = run_long(py, None, |p| run_optimize(&base, &settings, p))?;
    let dict = to_python(py, &report)?.downcast_into::<PyDict>()?;
    convert::name_model(&dict, &base, kind)?;
    let history = PyDict::new(py);
    let h = &report.history;
    let sign = if objective.maximised() { -1.0 } else { 1.0 };
    history.set_item(
        "generation",
        h.iter().map(|s| s.generation).collect::<Vec<_>>(),
    )?;
    history.set_item(
        "evaluations",
        h.iter().map(|s| s.evaluations).collect::<Vec<_>>(),
    )?;
    let best: Vec<f64> = h
        .iter()
        .map(|s| {
            s.best_objectives
                .as_ref()
                .and_then(|b| b.first())
                .map_or(f64::NAN, |v| sign * v)
        })
        .collect();
    history.set_item("best", numpy::PyArray1::from_vec(py, best))?;
    dict.set_item("history", history)?;
    Ok(dict)
}

/// Fits unmeasured parameters to measured indices (`hiirs calibrate`): `targets` is the text
/// of a targets TOML file (`origin` names it in errors).
#[pyfunction]
#[pyo3(signature = (targets, origin, suspension_name, parameters, bounds, seed, generations, config=None, extra=None))]
#[allow(clippy::too_many_arguments)]
fn calibrate<'py>(
    py: Python<'py>,
    targets: &str,
    origin: &str,
    suspension_name: &str,
    parameters: Vec<String>,
    bounds: Vec<(String, f64, f64)>,
    seed: u64,
    generations: usize,
    config: Option<&Bound<'py, PyAny>>,
    extra: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    use hiirs_study::calibrate::{self, parameters_from_args, CalibrationSettings, Targets};
    let base = config_from(config, extra)?;
    let kind = suspension(suspension_name)?;
    let targets = Targets::from_toml_str(targets, origin).map_err(to_py)?;
    let fitted =
        parameters_from_args(&base, kind, &parameters, &key_ranges(&bounds)).map_err(to_py)?;
    let mut settings = CalibrationSettings::new(kind).with_parameters(fitted);
    settings.seed = seed;
    settings.generations = generations;
    let report = run_long(py, None, |p| calibrate::run(&base, &targets, &settings, p))?;
    let dict = to_python(py, &report)?.downcast_into::<PyDict>()?;
    convert::name_model(&dict, &base, kind)?;
    Ok(dict.into_any())
}

/// NSGA-II on the HIIRS over J1, J2 (minimised) and J3 (maximised).
#[pyfunction]
#[pyo3(signature = (variables, bounds, log_space, population, generations, seed, config=None, extra=None))]
#[allow(clippy::too_many_arguments)]
fn pareto<'py>(
    py: Python<'py>,
    variables: Vec<String>,
    bounds: Vec<(String, f64, f64)>,
    log_space: bool,
    population: usize,
    generations: usize,
    seed: u64,
    config: Option<&Bound<'py, PyAny>>,
    extra: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let base = config_from(config, extra)?;
    let kind = SuspensionKind::Hiirs;
    let settings = ParetoSettings {
        variables: variables_from_lists(kind, &variables, &key_ranges(&bounds), log_space)
            .map_err(to_py)?,
        population,
        generations,
        seed,
        ..ParetoSettings::default()
    };
    let report = run_long(py, None, |p| run_pareto(&base, &settings, p))?;
    let dict = PyDict::new(py);
    dict.set_item("seed", report.settings.seed)?;
    convert::name_model(&dict, &base, kind)?;
    dict.set_item("population", population)?;
    dict.set_item("generations", report.generations)?;
    dict.set_item("evaluations", report.evaluations)?;
    dict.set_item("set_aside", report.set_aside)?;
    dict.set_item("variables", to_python(py, &report.settings.variables)?)?;
    let front = PyDict::new(py);
    for (k, v) in report.settings.variables.iter().enumerate() {
        let values: Vec<f64> = report.front.iter().map(|p| p.design[k].1).collect();
        front.set_item(&v.key, numpy::PyArray1::from_vec(py, values))?;
    }
    let indices: Vec<_> = report.front.iter().map(|p| p.indices).collect();
    for (name, values) in convert::indices_columns(py, &indices)?.iter() {
        front.set_item(name, values)?;
    }
    dict.set_item("front", front)?;
    dict.set_item("extremes", report.extremes.to_vec())?;
    dict.set_item("hypervolume", report.hypervolume)?;
    let hv = PyDict::new(py);
    let h = &report.hypervolume_history;
    hv.set_item(
        "generation",
        h.iter().map(|p| p.generation).collect::<Vec<_>>(),
    )?;
    hv.set_item(
        "evaluations",
        h.iter().map(|p| p.evaluations).collect::<Vec<_>>(),
    )?;
    let values: Vec<f64> = h.iter().map(|p| p.hypervolume).collect();
    hv.set_item("hypervolume", numpy::PyArray1::from_vec(py, values))?;
    dict.set_item("hypervolume_history", hv)?;
    dict.set_item("correlations", to_python(py, &report.correlations)?)?;
    dict.set_item("ts_optima", to_python(py, &report.ts_optima)?)?;
    dict.set_item("feasible", report.feasibility.feasible)?;
    dict.set_item("least_violation", report.feasibility.least_violation)?;
    Ok(dict)
}

/// The normalised hypervolume of minimised (J1, J2, −J3) points with the study's fixed
/// bounds (the `hypervolume` of `pareto`).
#[pyfunction]
fn normalised_hypervolume(points: PyReadonlyArray2<'_, f64>) -> PyResult<f64> {
    let points: Vec<Vec<f64>> = points
        .as_array()
        .rows()
        .into_iter()
        .map(|r| r.to_vec())
        .collect();
    if points.iter().any(|p| p.len() != 3) {
        return Err(input(
            "points: expected n × 3 objectives (J1, J2, −J3)".into(),
        ));
    }
    let bounds = hiirs_study::front::HYPERVOLUME_BOUNDS;
    let hv = hiirs_optim::indicators::hypervolume(&points, &bounds.reference())
        .map_err(|e| to_py(StudyError::from(e)))?;
    Ok(hv / bounds.volume())
}

/// The nine parameters of the paper's Table 3 as `(key, symbol, lower, upper, shares)`,
/// `shares` the Table 4 sensitivities for J1, J2, J3.
#[pyfunction]
fn paper_parameters() -> Vec<(&'static str, &'static str, f64, f64, [f64; 3])> {
    hiirs_study::sensitivity::PAPER_PARAMETERS
        .iter()
        .map(|p| (p.key, p.symbol, p.lower, p.upper, p.paper_share))
        .collect()
}

/// The paper's design variables of a suspension as `(key, lower, upper)` (Tables 5, 6).
#[pyfunction]
fn default_variables(suspension_name: &str) -> PyResult<Vec<(String, f64, f64)>> {
    Ok(
        hiirs_study::optimize::default_variables(suspension(suspension_name)?)
            .into_iter()
            .map(|v| (v.key, v.lower, v.upper))
            .collect(),
    )
}

/// Writes the FMU of `model_name` ("hiirs-struts" or "hiirs-halfcar") to `path` with
/// `binary` inside and the config's values as start values (`hiirs.fmu.export`).
#[pyfunction]
#[pyo3(signature = (path, model_name, binary, config=None, extra=None))]
fn fmu_export(
    path: std::path::PathBuf,
    model_name: &str,
    binary: std::path::PathBuf,
    config: Option<&Bound<'_, PyAny>>,
    extra: Option<&Bound<'_, PyDict>>,
) -> PyResult<()> {
    use hiirs_fmu::{Model, PackageError};
    use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyValueError};
    let config = config_from(config, extra)?;
    let model = Model::ALL
        .into_iter()
        .find(|m| m.name() == model_name)
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "model {model_name}: expected \"hiirs-struts\" or \"hiirs-halfcar\""
            ))
        })?;
    let error = |e: PackageError| match e {
        PackageError::Input(text) => PyValueError::new_err(text),
        PackageError::MissingBinary(text) => PyFileNotFoundError::new_err(text),
        PackageError::Io(text) => PyOSError::new_err(text),
    };
    let bytes = hiirs_fmu::read_binary(&binary).map_err(error)?;
    hiirs_fmu::write_fmu(&path, model, &config, &bytes).map_err(error)
}

/// The native module.
#[pymodule]
fn _hiirs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    run::install_panic_hook();
    m.add("NumericalError", m.py().get_type::<NumericalError>())?;
    m.add("DEFAULT_SEED", hiirs_study::DEFAULT_SEED)?;
    m.add_class::<Problem>()?;
    m.add_function(wrap_pyfunction!(config_keys, m)?)?;
    m.add_function(wrap_pyfunction!(fmu_export, m)?)?;
    m.add_function(wrap_pyfunction!(index_fields, m)?)?;
    m.add_function(wrap_pyfunction!(studied_indices, m)?)?;
    m.add_function(wrap_pyfunction!(default_config, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate_columns, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate_design, m)?)?;
    m.add_function(wrap_pyfunction!(_engine_seconds_per_design, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_columns, m)?)?;
    m.add_function(wrap_pyfunction!(response, m)?)?;
    m.add_function(wrap_pyfunction!(cornering, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(control::control, m)?)?;
    m.add_function(wrap_pyfunction!(control::controllers, m)?)?;
    m.add_function(wrap_pyfunction!(sensitivity, m)?)?;
    m.add_function(wrap_pyfunction!(optimize, m)?)?;
    m.add_function(wrap_pyfunction!(pareto, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(normalised_hypervolume, m)?)?;
    m.add_function(wrap_pyfunction!(paper_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(default_variables, m)?)?;
    Ok(())
}
