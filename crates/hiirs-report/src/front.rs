//! `hiirs pareto`: the NSGA-II Pareto front of the HIIRS over ride comfort J1 (minimised),
//! road holding J2 (minimised) and harvested power J3 (maximised), the paper's §5.2
//! (Table 8, Figs. 9–11).
//!
//! [`pareto`] computes and returns plain data ([`ParetoReport`]); [`render_table`],
//! [`report_json`] and [`write_outputs`] render it.
//!
//! **Hypervolume.** Reported normalised with the fixed bounds [`HYPERVOLUME_BOUNDS`]
//! (J1 ∈ [0.5, 3] m/s², J2 ∈ [1500, 4500] N, J3 ∈ [0, 400] W): each objective is mapped to
//! `(J − best)/(worst − best)` ∈ [0, 1] (J3 reversed) and the reference point is (1, 1, 1),
//! so values are comparable across runs and seeds (1 would be a single design at the best
//! corner). Points outside the box toward the worst side contribute nothing.

use std::path::{Path, PathBuf};

use clap::Args;
use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_optim::indicators::hypervolume;
use hiirs_optim::{minimize_scalar, Executor, Nsga2, Nsga2Settings, Observer, Termination};
use serde_json::{json, Value};

use crate::cli::GlobalArgs;
use crate::output::{atomic_write, create_dir, index_values, text_table, CliError, INDEX_COLUMNS};
use crate::paper;
use crate::plot::{scatter3d, BarChart, Chart, Series, SeriesLabelPosition};

use super::load_config;
use super::optimize::{
    check_resume, check_sizes, default_variables, fmt_value, optim_error, same_ranges,
    variables_from_args, DesignPoint, DesignProblem, Objective, ProgressObserver, Variable,
    DEFAULT_SEED,
};
use super::response;

/// Default NSGA-II population size.
pub const DEFAULT_POPULATION: usize = 100;
/// Default number of NSGA-II generations.
pub const DEFAULT_GENERATIONS: usize = 100;

/// The three objectives, in order: J1, J2 (minimised), J3 (maximised).
pub const OBJECTIVES: [Objective; 3] = [
    Objective::RideComfort,
    Objective::RoadHolding,
    Objective::HarvestedPower,
];

/// Fixed normalisation bounds of the hypervolume.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HypervolumeBounds {
    /// Best (ideal side) value of J1, J2, J3.
    pub best: [f64; 3],
    /// Worst (reference side) value of J1, J2, J3.
    pub worst: [f64; 3],
}

/// J1 ∈ [0.5, 3] m/s², J2 ∈ [1500, 4500] N, J3 ∈ [400, 0] W (best → worst): they hold
/// the paper's Table 8 and this model's whole default front.
pub const HYPERVOLUME_BOUNDS: HypervolumeBounds = HypervolumeBounds {
    best: [0.5, 1500.0, 400.0],
    worst: [3.0, 4500.0, 0.0],
};

impl HypervolumeBounds {
    /// The reference point in the optimiser's minimised objectives (J1, J2, −J3).
    pub fn reference(&self) -> Vec<f64> {
        vec![self.worst[0], self.worst[1], -self.worst[2]]
    }

    /// The volume of the normalisation box (raw hypervolume / this = normalised).
    pub fn volume(&self) -> f64 {
        (0..3)
            .map(|k| (self.worst[k] - self.best[k]).abs())
            .product()
    }
}

/// Everything that defines a Pareto run besides the base config.
#[derive(Debug, Clone, PartialEq)]
pub struct ParetoSettings {
    /// HIIRS design variables (default: R, D_c, q_m on the paper's ranges).
    pub variables: Vec<Variable>,
    /// NSGA-II population size (≥ 4).
    pub population: usize,
    /// Generations after the initial population (≥ 1); with `resume`, the total.
    pub generations: usize,
    /// Seed (ignored when resuming).
    pub seed: u64,
    /// Save a checkpoint here after every generation.
    pub checkpoint: Option<PathBuf>,
    /// Continue the run saved here.
    pub resume: Option<PathBuf>,
}

impl Default for ParetoSettings {
    /// The paper's variables and ranges, default population, generations and seed.
    fn default() -> Self {
        Self {
            variables: default_variables(SuspensionKind::Hiirs),
            population: DEFAULT_POPULATION,
            generations: DEFAULT_GENERATIONS,
            seed: DEFAULT_SEED,
            checkpoint: None,
            resume: None,
        }
    }
}

impl ParetoSettings {
    /// The NSGA-II settings: Deb et al.'s operators (SBX p_c 0.9, polynomial mutation
    /// p_m 1/n) and the fixed hypervolume reference of [`HYPERVOLUME_BOUNDS`].
    pub fn nsga2_settings(&self) -> Nsga2Settings {
        Nsga2Settings {
            population_size: self.population,
            hypervolume_reference: Some(HYPERVOLUME_BOUNDS.reference()),
            ..Nsga2Settings::default()
        }
    }
}

/// The hypervolume after one generation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HypervolumePoint {
    /// Generation (0 = initial population).
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: usize,
    /// Normalised hypervolume of the first front.
    pub hypervolume: f64,
}

/// Rank correlation of two objectives along the front.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correlation {
    /// First objective.
    pub a: Objective,
    /// Second objective.
    pub b: Objective,
    /// Spearman's ρ of the two *minimised* objectives (J1, J2, −J3) along the front.
    pub spearman: f64,
    /// `spearman < 0`: improving one goes with worsening the other.
    pub conflict: bool,
}

/// The result of [`pareto`].
#[derive(Debug, Clone)]
pub struct ParetoReport {
    /// Settings (with the seed actually used).
    pub settings: ParetoSettings,
    /// The first front, distinct designs, sorted by ascending J1.
    pub front: Vec<DesignPoint>,
    /// Indices into `front` of X1 (best J1), X2 (best J2), X3 (best J3).
    pub extremes: [usize; 3],
    /// Normalised hypervolume of the front (see [`HYPERVOLUME_BOUNDS`]).
    pub hypervolume: f64,
    /// Normalised hypervolume per generation.
    pub hypervolume_history: Vec<HypervolumePoint>,
    /// Rank correlations J1–J2, J1–J3, J2–J3.
    pub correlations: [Correlation; 3],
    /// Generations made.
    pub generations: usize,
    /// Evaluations made by NSGA-II.
    pub evaluations: usize,
    /// The J1-optimal and the J2-optimal TS (`traditional.damping` ∈ [1000, 10000], Brent),
    /// the paper's "optimised TS" of Fig. 11 and §5.2's percentages.
    pub ts_optima: [DesignPoint; 2],
}

impl ParetoReport {
    /// X1, X2, X3.
    pub fn extreme(&self, k: usize) -> &DesignPoint {
        &self.front[self.extremes[k]]
    }
}

/// The paper's Table 8 ([`paper::TABLE8`]) as named values: R, D_c, q_m, bounce, roll, J1,
/// J2, J3 of X1, X2, X3.
pub const PAPER_TABLE8: [[(&str, f64); 8]; 3] = [
    table8_column(paper::TABLE8[0]),
    table8_column(paper::TABLE8[1]),
    table8_column(paper::TABLE8[2]),
];

/// One solution of Table 8 as (config key or index, value) pairs.
const fn table8_column(p: paper::ParetoPoint) -> [(&'static str, f64); 8] {
    let k = paper::HIIRS_KEYS;
    [
        (k[0], p.params[0]),
        (k[1], p.params[1]),
        (k[2], p.params[2]),
        ("bounce_acceleration", p.bounce),
        ("roll_acceleration", p.roll),
        ("ride_comfort", p.j1),
        ("road_holding", p.j2),
        ("harvested_power", p.j3),
    ]
}

/// The J1- and J2-optimal `traditional.damping` of the TS on `[1000, 10000]` by Brent's
/// method, with their indices.
pub fn ts_optima(config: &Config) -> Result<[DesignPoint; 2], CliError> {
    let problem = DesignProblem::new(
        config,
        SuspensionKind::Ts,
        default_variables(SuspensionKind::Ts),
        vec![Objective::RideComfort],
    )?;
    let mut out = Vec::new();
    for objective in [Objective::RideComfort, Objective::RoadHolding] {
        let mut failure = None;
        let min = minimize_scalar(
            |c| {
                let design = vec![("traditional.damping".to_string(), c)];
                match problem.indices(&design) {
                    Ok(i) => objective.value(&i),
                    Err(e) => {
                        failure.get_or_insert(e);
                        f64::NAN
                    }
                }
            },
            paper::DAMPING_RANGE.0,
            paper::DAMPING_RANGE.1,
            1e-3,
        );
        if let Some(e) = failure {
            return Err(CliError::Failure(e.to_string()));
        }
        let min = min.map_err(optim_error)?;
        let design = vec![("traditional.damping".to_string(), min.x)];
        let indices = problem
            .indices(&design)
            .map_err(|e| CliError::Failure(e.to_string()))?;
        out.push(DesignPoint { design, indices });
    }
    let road = out.pop().expect("two");
    let ride = out.pop().expect("two");
    Ok([ride, road])
}

/// Spearman's rank correlation (ties get average ranks); 0 for fewer than 2 points or a
/// constant series.
pub fn spearman(a: &[f64], b: &[f64]) -> f64 {
    fn ranks(v: &[f64]) -> Vec<f64> {
        let mut order: Vec<usize> = (0..v.len()).collect();
        order.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        let mut r = vec![0.0; v.len()];
        let mut i = 0;
        while i < order.len() {
            let mut j = i;
            while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
                j += 1;
            }
            let average = (i + j) as f64 / 2.0 + 1.0;
            for &k in &order[i..=j] {
                r[k] = average;
            }
            i = j + 1;
        }
        r
    }
    let n = a.len().min(b.len());
    if n < 2 {
        return 0.0;
    }
    let (ra, rb) = (ranks(&a[..n]), ranks(&b[..n]));
    let mean = (n as f64 + 1.0) / 2.0;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let (x, y) = (ra[k] - mean, rb[k] - mean);
        sab += x * y;
        saa += x * x;
        sbb += y * y;
    }
    if saa == 0.0 || sbb == 0.0 {
        0.0
    } else {
        sab / (saa * sbb).sqrt()
    }
}

/// Runs NSGA-II on the HIIRS (J1, J2 minimised, J3 maximised); `observer` is called after
/// every generation. Checkpoints after every generation when `settings.checkpoint` is set;
/// continues `settings.resume` when set.
pub fn pareto(
    config: &Config,
    settings: &ParetoSettings,
    observer: Option<&mut dyn Observer>,
) -> Result<ParetoReport, CliError> {
    check_sizes(settings.population, settings.generations)?;
    let problem = DesignProblem::new(
        config,
        SuspensionKind::Hiirs,
        settings.variables.clone(),
        OBJECTIVES.to_vec(),
    )?;
    let nsga2 = Nsga2::new(settings.nsga2_settings()).map_err(optim_error)?;
    let mut executor = match &settings.resume {
        Some(path) => {
            check_resume(&problem, path)?;
            Executor::resume(&problem, nsga2, path).map_err(optim_error)?
        }
        None => Executor::new(&problem, nsga2, settings.seed),
    };
    if let Some(path) = &settings.checkpoint {
        executor = executor.checkpoint(path);
    }
    executor = executor.termination(Termination::MaxGenerations(settings.generations));
    if let Some(o) = observer {
        executor = executor.observer(o);
    }
    let result = executor.run().map_err(optim_error)?;

    // Distinct designs of the first front, by ascending J1 (then J2, J3).
    let mut best = result.best;
    best.sort_by(|a, b| {
        a.objectives
            .iter()
            .zip(&b.objectives)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    best.dedup_by(|a, b| a.x == b.x);
    if best.is_empty() {
        return Err(CliError::Failure("NSGA-II returned an empty front".into()));
    }
    let front: Vec<DesignPoint> = best
        .iter()
        .map(|ind| {
            let design = problem.design(&ind.x);
            let indices = problem
                .indices(&design)
                .map_err(|e| CliError::Failure(e.to_string()))?;
            Ok(DesignPoint { design, indices })
        })
        .collect::<Result<_, CliError>>()?;
    let argbest = |o: Objective| {
        (0..front.len())
            .min_by(|&i, &j| {
                o.minimised(&front[i].indices)
                    .total_cmp(&o.minimised(&front[j].indices))
            })
            .expect("non-empty")
    };
    let extremes = [
        argbest(Objective::RideComfort),
        argbest(Objective::RoadHolding),
        argbest(Objective::HarvestedPower),
    ];
    let volume = HYPERVOLUME_BOUNDS.volume();
    let points: Vec<Vec<f64>> = best.iter().map(|i| i.objectives.clone()).collect();
    let hv = hypervolume(&points, &HYPERVOLUME_BOUNDS.reference()).map_err(optim_error)? / volume;
    let hypervolume_history = result
        .history
        .iter()
        .map(|s| HypervolumePoint {
            generation: s.generation,
            evaluations: s.evaluations,
            hypervolume: s.hypervolume.unwrap_or(0.0) / volume,
        })
        .collect();
    let column =
        |o: Objective| -> Vec<f64> { front.iter().map(|p| o.minimised(&p.indices)).collect() };
    let correlation = |a: Objective, b: Objective| {
        let spearman = spearman(&column(a), &column(b));
        Correlation {
            a,
            b,
            spearman,
            conflict: spearman < 0.0,
        }
    };
    let correlations = [
        correlation(Objective::RideComfort, Objective::RoadHolding),
        correlation(Objective::RideComfort, Objective::HarvestedPower),
        correlation(Objective::RoadHolding, Objective::HarvestedPower),
    ];
    let mut used = settings.clone();
    used.seed = result.seed;
    Ok(ParetoReport {
        settings: used,
        front,
        extremes,
        hypervolume: hv,
        hypervolume_history,
        correlations,
        generations: result.generations,
        evaluations: result.evaluations,
        ts_optima: ts_optima(config)?,
    })
}

/// Whether the variables are the paper's (so Table 8 is a meaningful comparison).
fn is_paper_case(settings: &ParetoSettings) -> bool {
    same_ranges(
        &settings.variables,
        &default_variables(SuspensionKind::Hiirs),
    )
}

const TABLE_ROWS: [&str; 6] = [
    "bounce_acceleration",
    "roll_acceleration",
    "ride_comfort",
    "road_holding",
    "harvested_power",
    "harvested_power_separate",
];

fn index_value(p: &DesignPoint, key: &str) -> f64 {
    let values = index_values(&p.indices);
    INDEX_COLUMNS
        .iter()
        .position(|c| *c == key)
        .map(|k| values[k])
        .expect("known index")
}

fn paper_value(k: usize, key: &str) -> Option<f64> {
    PAPER_TABLE8[k]
        .iter()
        .find(|(name, _)| *name == key)
        .map(|(_, v)| *v)
}

/// Table 8 with the paper's values beside ours: rows of the variables and indices, columns
/// X1, X2, X3 (and paper X1, X2, X3 for the paper's variables).
pub fn table8_rows(report: &ParetoReport) -> (Vec<String>, Vec<Vec<String>>) {
    let paper = is_paper_case(&report.settings);
    let mut header: Vec<String> = ["quantity", "X1 (best J1)", "X2 (best J2)", "X3 (best J3)"]
        .map(String::from)
        .to_vec();
    if paper {
        header.extend(["paper X1", "paper X2", "paper X3"].map(String::from));
    }
    let mut rows = Vec::new();
    let cell = |v: Option<f64>| v.map(fmt_value).unwrap_or_else(|| "—".into());
    for (i, v) in report.settings.variables.iter().enumerate() {
        let mut row = vec![format!("{} ({})", v.symbol(), v.key)];
        row.extend((0..3).map(|k| fmt_value(report.extreme(k).design[i].1)));
        if paper {
            row.extend((0..3).map(|k| cell(paper_value(k, &v.key))));
        }
        rows.push(row);
    }
    for key in TABLE_ROWS {
        let mut row = vec![key.to_string()];
        row.extend((0..3).map(|k| fmt_value(index_value(report.extreme(k), key))));
        if paper {
            row.extend((0..3).map(|k| cell(paper_value(k, key))));
        }
        rows.push(row);
    }
    (header, rows)
}

/// The readable report of `hiirs pareto`: Table 8, the conflicts, the hypervolume and the
/// comparison with the optimised TS.
pub fn render_table(report: &ParetoReport) -> String {
    let s = &report.settings;
    let mut out = format!(
        "HIIRS Pareto front (NSGA-II population {}, {} generations, {} evaluations, seed {}): \
         {} designs, normalised hypervolume {:.4}\n",
        s.population,
        report.generations,
        report.evaluations,
        s.seed,
        report.front.len(),
        report.hypervolume
    );
    let (header, rows) = table8_rows(report);
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    out.push_str(&text_table(&header, &rows));
    out.push_str("rank correlation along the front (minimised J1, J2, −J3; < 0 = conflict):\n");
    for c in &report.correlations {
        out.push_str(&format!(
            "  {} vs {}: ρ = {:+.3} ({}; paper: {})\n",
            c.a.key(),
            c.b.key(),
            c.spearman,
            if c.conflict {
                "conflict"
            } else {
                "no conflict"
            },
            if c.a == Objective::RoadHolding {
                "no conflict"
            } else {
                "conflict"
            }
        ));
    }
    let [ride, road] = &report.ts_optima;
    let x3 = report.extreme(2);
    out.push_str(&format!(
        "X3 vs optimised TS (C_e {:.0} for J1, {:.0} for J2): J1 {:+.2} %, J2 {:+.2} % \
         (paper: J1 −7.35 %, J2 −11.25 %)\n",
        ride.design[0].1,
        road.design[0].1,
        100.0 * (x3.indices.ride_comfort / ride.indices.ride_comfort - 1.0),
        100.0 * (x3.indices.road_holding / road.indices.road_holding - 1.0),
    ));
    out
}

/// The JSON of `hiirs pareto --json` (also `front.json`): `seed`, `evaluations`,
/// `generations`, `population`, `front` (`[{"design", "indices"}…]` by ascending J1),
/// `extremes` (`ride_comfort`, `road_holding`, `harvested_power`: X1, X2, X3),
/// `hypervolume` (normalised), `hypervolume_bounds` (`best`, `worst` of J1, J2, J3),
/// `hypervolume_history` (`[{generation, evaluations, hypervolume}]`), `correlations`
/// (`[{a, b, spearman, conflict}]`) and `ts_optima` (`ride_comfort`, `road_holding`).
pub fn report_json(report: &ParetoReport) -> Value {
    let s = &report.settings;
    json!({
        "seed": s.seed,
        "evaluations": report.evaluations,
        "generations": report.generations,
        "population": s.population,
        "variables": s.variables.iter().map(|v| json!({
            "key": v.key, "lower": v.lower, "upper": v.upper, "log": v.log,
        })).collect::<Vec<_>>(),
        "front": report.front.iter().map(DesignPoint::to_json).collect::<Vec<_>>(),
        "extremes": {
            "ride_comfort": report.extreme(0).to_json(),
            "road_holding": report.extreme(1).to_json(),
            "harvested_power": report.extreme(2).to_json(),
        },
        "hypervolume": report.hypervolume,
        "hypervolume_bounds": {
            "objectives": OBJECTIVES.map(Objective::key),
            "best": HYPERVOLUME_BOUNDS.best,
            "worst": HYPERVOLUME_BOUNDS.worst,
        },
        "hypervolume_history": report.hypervolume_history.iter().map(|h| json!({
            "generation": h.generation,
            "evaluations": h.evaluations,
            "hypervolume": h.hypervolume,
        })).collect::<Vec<_>>(),
        "correlations": report.correlations.iter().map(|c| json!({
            "a": c.a.key(), "b": c.b.key(), "spearman": c.spearman, "conflict": c.conflict,
        })).collect::<Vec<_>>(),
        "ts_optima": {
            "ride_comfort": report.ts_optima[0].to_json(),
            "road_holding": report.ts_optima[1].to_json(),
        },
    })
}

fn csv_text(rows: &[Vec<String>]) -> Result<Vec<u8>, CliError> {
    let fail = |e: &dyn std::fmt::Display| CliError::Failure(format!("cannot format CSV: {e}"));
    let mut w = csv::Writer::from_writer(Vec::new());
    for row in rows {
        w.write_record(row).map_err(|e| fail(&e))?;
    }
    w.into_inner().map_err(|e| fail(&e))
}

/// Writes the results into `dir` and returns the file names:
/// * `front.csv` (one row per front design: variables, indices, seed) and `front.json`
///   ([`report_json`]);
/// * `extremes.csv`: Table 8 (X1, X2, X3 with the paper's values);
/// * `pareto_3d.svg` (Fig. 9), `pareto_j1_j2.svg`, `pareto_j1_j3.svg`, `pareto_j2_j3.svg`
///   (Fig. 10a–c);
/// * the PSDs of X1–X3 and the J1-optimal TS (Fig. 11a–c): `psd_*.csv`, `frf_*.csv`,
///   `bounce_acceleration_psd.svg`, `roll_acceleration_psd.svg`, `tire_load_psd.svg`, … (as
///   `hiirs response`);
/// * `power.csv`, `power.svg`: the harvested power of X1–X3, ours and the paper's (Fig. 11d);
/// * `hypervolume.csv`, `hypervolume.svg`: the normalised hypervolume per generation.
pub fn write_outputs(
    config: &Config,
    report: &ParetoReport,
    dir: &Path,
) -> Result<Vec<String>, CliError> {
    create_dir(dir)?;
    let seed = report.settings.seed.to_string();
    let mut written = Vec::new();
    let mut write = |name: &str, bytes: &[u8]| -> Result<(), CliError> {
        atomic_write(&dir.join(name), bytes)?;
        written.push(name.to_string());
        Ok(())
    };
    let keys: Vec<String> = report
        .settings
        .variables
        .iter()
        .map(|v| v.key.clone())
        .collect();

    // The front.
    let mut rows = vec![{
        let mut h = keys.clone();
        h.extend(INDEX_COLUMNS.iter().map(|c| c.to_string()));
        h.push("seed".into());
        h
    }];
    for p in &report.front {
        let mut row: Vec<String> = p.design.iter().map(|(_, v)| v.to_string()).collect();
        row.extend(index_values(&p.indices).iter().map(|v| v.to_string()));
        row.push(seed.clone());
        rows.push(row);
    }
    write("front.csv", &csv_text(&rows)?)?;
    write(
        "front.json",
        serde_json::to_string_pretty(&report_json(report))
            .expect("serialisable")
            .as_bytes(),
    )?;
    let (header, mut rows) = table8_rows(report);
    rows.insert(0, header);
    write("extremes.csv", &csv_text(&rows)?)?;

    // Figs. 9 and 10.
    let labels = ["J1 ride comfort, m/s²", "J2 road holding, N", "J3 power, W"];
    let triple = |p: &DesignPoint| {
        [
            p.indices.ride_comfort,
            p.indices.road_holding,
            p.indices.harvested_power,
        ]
    };
    let points: Vec<[f64; 3]> = report.front.iter().map(triple).collect();
    let highlighted: Vec<(String, [f64; 3])> = (0..3)
        .map(|k| (format!("X{}", k + 1), triple(report.extreme(k))))
        .collect();
    write(
        "pareto_3d.svg",
        scatter3d(
            &format!(
                "HIIRS Pareto front (Fig. 9; seed {}, {} designs)",
                report.settings.seed,
                report.front.len()
            ),
            labels,
            &points,
            &highlighted,
        )?
        .as_bytes(),
    )?;
    for (file, a, b, fig) in [
        ("pareto_j1_j2.svg", 0, 1, "10a"),
        ("pareto_j1_j3.svg", 0, 2, "10b"),
        ("pareto_j2_j3.svg", 1, 2, "10c"),
    ] {
        let xs: Vec<f64> = points.iter().map(|p| p[a]).collect();
        let ys: Vec<f64> = points.iter().map(|p| p[b]).collect();
        let mut chart = Chart::lines(
            &format!("Pareto front projection (Fig. {fig})"),
            labels[a],
            labels[b],
        )
        .points()
        .with(Series::new("front", &xs, &ys));
        for (name, p) in &highlighted {
            chart = chart.with(Series::new(name.clone(), &[p[a]], &[p[b]]));
        }
        write(file, chart.to_svg()?.as_bytes())?;
    }

    // Fig. 11a–c.
    let problem = DesignProblem::new(
        config,
        SuspensionKind::Hiirs,
        report.settings.variables.clone(),
        OBJECTIVES.to_vec(),
    )?;
    let ts = DesignProblem::new(
        config,
        SuspensionKind::Ts,
        default_variables(SuspensionKind::Ts),
        vec![Objective::RideComfort],
    )?;
    let mut designs = Vec::new();
    for k in 0..3 {
        let c = problem
            .config_of(&report.extreme(k).design)
            .map_err(|e| CliError::Failure(e.to_string()))?;
        designs.push((format!("X{}", k + 1), c, SuspensionKind::Hiirs));
    }
    let c = ts
        .config_of(&report.ts_optima[0].design)
        .map_err(|e| CliError::Failure(e.to_string()))?;
    designs.push(("optimised TS".to_string(), c, SuspensionKind::Ts));
    let spectra = response::compute(&designs, 400)?;
    for file in response::write_all(dir, &spectra)? {
        written.push(file);
    }

    // Fig. 11d.
    let mut write = |name: &str, bytes: &[u8]| -> Result<(), CliError> {
        atomic_write(&dir.join(name), bytes)?;
        written.push(name.to_string());
        Ok(())
    };
    let ours: Vec<f64> = (0..3)
        .map(|k| report.extreme(k).indices.harvested_power)
        .collect();
    let theirs: Vec<f64> = (0..3)
        .map(|k| paper_value(k, "harvested_power").expect("in Table 8"))
        .collect();
    let mut rows = vec![
        ["design", "harvested_power", "paper_harvested_power", "seed"]
            .map(String::from)
            .to_vec(),
    ];
    for k in 0..3 {
        rows.push(vec![
            format!("X{}", k + 1),
            ours[k].to_string(),
            theirs[k].to_string(),
            seed.clone(),
        ]);
    }
    write("power.csv", &csv_text(&rows)?)?;
    write(
        "power.svg",
        // The power rises from X1 to X3: the legend goes to the left.
        BarChart::new(
            "Harvested power of X1, X2, X3 (Fig. 11d)",
            &["X1".into(), "X2".into(), "X3".into()],
            "J3, W",
        )
        .bars("this model", &ours)
        .bars("paper (Table 8)", &theirs)
        .legend(SeriesLabelPosition::UpperLeft)
        .to_svg()?
        .as_bytes(),
    )?;

    // Hypervolume per generation.
    let mut rows = vec![["generation", "evaluations", "hypervolume", "seed"]
        .map(String::from)
        .to_vec()];
    for h in &report.hypervolume_history {
        rows.push(vec![
            h.generation.to_string(),
            h.evaluations.to_string(),
            h.hypervolume.to_string(),
            seed.clone(),
        ]);
    }
    write("hypervolume.csv", &csv_text(&rows)?)?;
    let g: Vec<f64> = report
        .hypervolume_history
        .iter()
        .map(|h| h.generation as f64)
        .collect();
    let v: Vec<f64> = report
        .hypervolume_history
        .iter()
        .map(|h| h.hypervolume)
        .collect();
    write(
        "hypervolume.svg",
        Chart::lines(
            &format!(
                "Normalised hypervolume per generation (seed {})",
                report.settings.seed
            ),
            "generation",
            "hypervolume",
        )
        .with(Series::new("NSGA-II", &g, &v))
        .to_svg()?
        .as_bytes(),
    )?;
    Ok(written)
}

/// `hiirs pareto`.
#[derive(Debug, Args)]
pub struct ParetoArgs {
    /// HIIRS design variables, comma-separated config keys [default: hiirs.external_resistance,
    /// hiirs.cylinder_bore, hiirs.motor_displacement].
    #[arg(long, value_delimiter = ',', value_name = "KEY,KEY,...")]
    pub variables: Vec<String>,
    /// Range of a variable, `KEY=LO:HI` (repeatable) [default: the paper's ranges].
    #[arg(long = "bounds", value_name = "KEY=LO:HI")]
    pub bounds: Vec<String>,
    /// Search variables whose range spans ≥ 2 decades in ln x (off, as in the paper).
    #[arg(long)]
    pub log_space: bool,
    /// NSGA-II population size (≥ 4). The defaults (100 × 100 = 10 100 evaluations) take
    /// about 1–2 s on two cores.
    #[arg(long, default_value_t = DEFAULT_POPULATION, value_name = "N")]
    pub population: usize,
    /// Generations after the initial population (≥ 1); with --resume, the total to reach.
    #[arg(long, default_value_t = DEFAULT_GENERATIONS, value_name = "G")]
    pub generations: usize,
    /// Seed of NSGA-II (printed and written in outputs).
    #[arg(long, default_value_t = DEFAULT_SEED, value_name = "S")]
    pub seed: u64,
    /// Continue the run checkpointed in FILE (its seed is used).
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Save a checkpoint to FILE after every generation (atomically).
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Directory for the front, Table 8, the figures and the hypervolume (created if needed).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

impl ParetoSettings {
    /// Settings from the command line.
    pub fn from_args(args: &ParetoArgs) -> Result<Self, CliError> {
        check_sizes(args.population, args.generations)?;
        Ok(Self {
            variables: variables_from_args(
                SuspensionKind::Hiirs,
                &args.variables,
                &args.bounds,
                args.log_space,
            )?,
            population: args.population,
            generations: args.generations,
            seed: args.seed,
            checkpoint: args.checkpoint.clone(),
            resume: args.resume.clone(),
        })
    }
}

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &ParetoArgs) -> Result<(), CliError> {
    let config = load_config(global)?;
    let settings = ParetoSettings::from_args(args)?;
    if let Some(dir) = &args.out {
        create_dir(dir)?;
    }
    let volume = HYPERVOLUME_BOUNDS.volume();
    let mut progress = ProgressObserver::new(
        settings.generations,
        global.quiet,
        Box::new(move |s| {
            format!(
                "gen {} · {} evals · HV {}",
                s.generation,
                s.evaluations,
                s.hypervolume
                    .map(|h| format!("{:.4}", h / volume))
                    .unwrap_or_else(|| "—".into())
            )
        }),
    );
    let report = pareto(&config, &settings, Some(&mut progress));
    progress.finish();
    let report = report?;
    if let Some(dir) = &args.out {
        let written = write_outputs(&config, &report, dir)?;
        if !global.quiet {
            for file in written {
                eprintln!("wrote {}", dir.join(file).display());
            }
        }
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report_json(&report)).expect("serialisable")
        );
    } else {
        print!("{}", render_table(&report));
    }
    Ok(())
}
