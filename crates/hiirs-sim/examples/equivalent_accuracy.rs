//! The accuracy of the linear and the equivalent-linear HIIRS (docs/model.md §10) against the
//! nonlinear model, on designs drawn at random over the paper's Table 3 ranges rather than the
//! designs the models were developed on.
//!
//! Each design of a Latin hypercube (uniform in the pressures, log-uniform in the other
//! ranges, accumulator pre-charges capped at 0.9 P, as `margin_study`) is simulated by the
//! nonlinear model on `S` seeded class C roads (seeds 2023, 2024, …) of `T` s after the
//! warm-up, with the default `NonlinearParams`, and evaluated by the linear model
//! (`Evaluator::evaluate`) and the equivalent-linear one (`Evaluator::evaluate_equivalent`
//! in the nonlinear model's circuit). Two fixed samples: `development` (40 designs, seed
//! 2023) and `held-out` (20 designs, seed 8891).
//!
//! The nonlinear runs are cached per design in
//! `target/equivalent-accuracy/<sample>-designs<N>-seeds<S>-duration<T>-warmup<W>.csv`, so a
//! re-run after a change of the linear or equivalent model simulates nothing.
//!
//! `cargo run --release -p hiirs-sim --example equivalent_accuracy -- [--sample
//! development|held-out] [--designs N] [--seeds S] [--duration T] [--warmup W]`
//! prints a per-design table, the error summary and the go/no-go table of the pressure
//! margin (Markdown).

use std::time::Instant;

use hiirs_model::{HalfCar, HiirsParams, Suspension, VehicleParams};
use hiirs_sim::compare::student_t975;
use hiirs_sim::{simulate, InputSpec, NonlinearParams, Scenario};
use hiirs_spectra::{Band, Evaluator, Indices, RoadParams};
use rayon::prelude::*;

#[path = "accuracy_cache/mod.rs"]
mod accuracy_cache;
#[path = "table3/mod.rs"]
mod table3;
use accuracy_cache::{cache_path, read_cache, write_cache};
use table3::{design, unit_points};

/// The first road seed (that of `hiirs simulate`).
const FIRST_ROAD_SEED: u64 = 2023;
/// Largest number of designs or seeds accepted (sizes are checked before memory is taken).
const MAX_COUNT: usize = 10_000;
/// Largest cache file read, bytes.
const MAX_CACHE_BYTES: u64 = 64 << 20;
/// A design whose seeds together take longer than this (s) is reported as slow.
const SLOW_DESIGN_SECONDS: f64 = 300.0;
/// Names of the five compared indices.
const INDEX_NAMES: [&str; 5] = ["J1", "J2", "J3", "bounce", "roll"];

/// A fixed Latin-hypercube sample.
#[derive(Debug, Clone, Copy)]
struct Sample {
    name: &'static str,
    designs: usize,
    seed: u64,
}

const SAMPLES: [Sample; 2] = [
    Sample {
        name: "development",
        designs: 40,
        seed: 2023,
    },
    Sample {
        name: "held-out",
        designs: 20,
        seed: 8891,
    },
];

/// The command line.
#[derive(Debug, Clone, Copy)]
struct Options {
    sample: Sample,
    seeds: usize,
    duration: f64,
    warmup: f64,
}

/// One seed's nonlinear run: the five indices and the worst chamber's cavitating share, or
/// the failure.
#[derive(Debug, Clone)]
struct SeedRun {
    seed: u64,
    outcome: Result<([f64; 5], f64), String>,
    seconds: f64,
}

fn main() {
    let options = match parse_options(std::env::args().skip(1)) {
        Ok(o) => o,
        Err(message) => {
            eprintln!("error: {message}");
            std::process::exit(2);
        }
    };
    if let Err((code, message)) = run(&options) {
        eprintln!("error: {message}");
        std::process::exit(code);
    }
}

fn usage() -> &'static str {
    "usage: equivalent_accuracy [--sample development|held-out] [--designs N] [--seeds S] \
     [--duration T] [--warmup W]"
}

fn parse_options(mut args: impl Iterator<Item = String>) -> Result<Options, String> {
    let mut sample = SAMPLES[0];
    let (mut designs, mut seeds) = (None, 8);
    let mut duration = 60.0;
    let mut warmup = NonlinearParams::default().warmup;
    while let Some(flag) = args.next() {
        if flag == "--help" || flag == "-h" {
            println!("{}", usage());
            std::process::exit(0);
        }
        let value = args
            .next()
            .ok_or_else(|| format!("{flag} needs a value ({})", usage()))?;
        match flag.as_str() {
            "--sample" => {
                sample = *SAMPLES.iter().find(|s| s.name == value).ok_or_else(|| {
                    format!("--sample: expected development or held-out, got {value:?}")
                })?
            }
            "--designs" => designs = Some(count(&flag, &value, 1)?),
            "--seeds" => seeds = count(&flag, &value, 2)?,
            "--duration" => duration = seconds(&flag, &value, f64::MIN_POSITIVE)?,
            "--warmup" => warmup = seconds(&flag, &value, 0.0)?,
            _ => return Err(format!("unknown option {flag:?} ({})", usage())),
        }
    }
    sample.designs = designs.unwrap_or(sample.designs);
    Ok(Options {
        sample,
        seeds,
        duration,
        warmup,
    })
}

fn count(flag: &str, value: &str, least: usize) -> Result<usize, String> {
    match value.parse::<usize>() {
        Ok(n) if (least..=MAX_COUNT).contains(&n) => Ok(n),
        _ => Err(format!(
            "{flag}: expected a whole number from {least} to {MAX_COUNT}, got {value:?}"
        )),
    }
}

fn seconds(flag: &str, value: &str, least: f64) -> Result<f64, String> {
    match value.parse::<f64>() {
        Ok(t) if t.is_finite() && t >= least => Ok(t),
        _ => Err(format!(
            "{flag}: expected a finite time in seconds, at least {least}, got {value:?}"
        )),
    }
}

/// The designs of a sample.
fn designs(sample: &Sample) -> Vec<HiirsParams> {
    unit_points(sample.designs, sample.seed)
        .iter()
        .map(design)
        .collect()
}

/// The nine Table 3 values of a design, in Table 3 order.
fn table3_values(h: &HiirsParams) -> [f64; 9] {
    [
        h.hp_precharge_pressure,
        h.hp_precharge_volume,
        h.lp_precharge_pressure,
        h.lp_precharge_volume,
        h.external_resistance,
        h.cylinder_bore,
        h.motor_displacement,
        h.pipe_diameter,
        h.system_pressure,
    ]
}

fn scenario(options: &Options, h: &HiirsParams, seed: u64) -> Scenario {
    let mut s = Scenario::new(
        VehicleParams::default(),
        Suspension::Hiirs(*h),
        InputSpec::Road,
    );
    s.seed = seed;
    s.duration = options.duration;
    s.nonlinear.warmup = options.warmup;
    s
}

fn run(options: &Options) -> Result<(), (i32, String)> {
    let started = Instant::now();
    let designs = designs(&options.sample);
    for h in &designs {
        let s = scenario(options, h, FIRST_ROAD_SEED);
        hiirs_sim::budget::check(&s, options.seeds, rayon::current_num_threads())
            .map_err(|e| (2, e.to_string()))?;
    }
    let path = cache_path(options);
    let mut cache = read_cache(&path, &designs, options);
    let cached = cache.len();
    for (k, h) in designs.iter().enumerate() {
        if cache.contains_key(&k) {
            continue;
        }
        let runs = simulate_design(options, h);
        let total: f64 = runs.iter().map(|r| r.seconds).sum();
        eprintln!(
            "design {} of {}: {} seeds simulated in {total:.1} s{}",
            k + 1,
            designs.len(),
            runs.len(),
            if total > SLOW_DESIGN_SECONDS {
                " (slow)"
            } else {
                ""
            }
        );
        cache.insert(k, runs);
        write_cache(&path, &designs, &cache).map_err(|e| (1, e))?;
    }
    let evaluator = Evaluator::new(RoadParams::default(), Band::default(), 1e-4)
        .map_err(|e| (1, e.to_string()))?;
    let circuit = NonlinearParams::default().circuit();
    let period = hiirs_sim::road_period(options.duration, &NonlinearParams::default());
    let rows: Vec<DesignRow> = designs
        .par_iter()
        .enumerate()
        .map(|(k, h)| DesignRow::new(k, h, &cache[&k], &evaluator, &circuit, period))
        .collect();
    print_report(options, &rows);
    println!(
        "\nNonlinear runs: {cached} of {} designs from the cache {}; wall time {:.1} s.",
        designs.len(),
        path.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The design's nonlinear runs, seeds in parallel.
fn simulate_design(options: &Options, h: &HiirsParams) -> Vec<SeedRun> {
    (0..options.seeds as u64)
        .into_par_iter()
        .map(|i| {
            let seed = FIRST_ROAD_SEED + i;
            let t = Instant::now();
            let outcome = simulate(&scenario(options, h, seed), None)
                .map(|r| {
                    let i = r.indices;
                    let figures = [
                        i.ride_comfort,
                        i.road_holding,
                        i.harvested_power,
                        i.bounce_acceleration,
                        i.roll_acceleration,
                    ];
                    (
                        figures,
                        i.cavitation_share.iter().copied().fold(0.0, f64::max),
                    )
                })
                .map_err(|e| one_line(&e.to_string()));
            SeedRun {
                seed,
                outcome,
                seconds: t.elapsed().as_secs_f64(),
            }
        })
        .collect()
}

/// Text on one line without the CSV separator.
fn one_line(text: &str) -> String {
    text.replace(['\n', '\r'], " ").replace(',', ";")
}

// ---- Comparison -----------------------------------------------------------------------

/// The nonlinear mean over the seeds and its confidence interval.
#[derive(Debug, Clone, Copy)]
struct NonlinearMean {
    mean: [f64; 5],
    /// Half-width of the 95 % Student-t interval of the mean (S − 1 degrees of freedom).
    half_width: [f64; 5],
    /// Worst chamber's cavitating share, largest over the seeds.
    cavitation: f64,
}

impl NonlinearMean {
    fn of(runs: &[SeedRun]) -> Result<Self, String> {
        let mut values = Vec::with_capacity(runs.len());
        let mut cavitation: f64 = 0.0;
        for r in runs {
            let (f, c) = r
                .outcome
                .as_ref()
                .map_err(|e| format!("seed {}: {e}", r.seed))?;
            values.push(*f);
            cavitation = cavitation.max(*c);
        }
        let n = values.len() as f64;
        let mean: [f64; 5] = std::array::from_fn(|k| values.iter().map(|v| v[k]).sum::<f64>() / n);
        let t = student_t975(values.len() - 1);
        let half_width = std::array::from_fn(|k| {
            let var = values.iter().map(|v| (v[k] - mean[k]).powi(2)).sum::<f64>() / (n - 1.0);
            t * (var / n).sqrt()
        });
        Ok(NonlinearMean {
            mean,
            half_width,
            cavitation,
        })
    }
}

/// A model's figures of one design.
#[derive(Debug, Clone, Copy)]
struct ModelFigures {
    figures: [f64; 5],
    margin: f64,
}

impl ModelFigures {
    fn of(i: &Indices) -> Self {
        ModelFigures {
            figures: [
                i.ride_comfort,
                i.road_holding,
                i.harvested_power,
                i.bounce_acceleration,
                i.roll_acceleration,
            ],
            margin: i.pressure_margin,
        }
    }

    /// `(model − nonlinear) / nonlinear` per index.
    fn relative_error(&self, nonlinear: &NonlinearMean) -> [f64; 5] {
        std::array::from_fn(|k| (self.figures[k] - nonlinear.mean[k]) / nonlinear.mean[k])
    }
}

/// One design's three models.
struct DesignRow {
    number: usize,
    design: HiirsParams,
    nonlinear: Result<NonlinearMean, String>,
    simulated_seconds: f64,
    linear: Result<ModelFigures, String>,
    equivalent: Result<(ModelFigures, usize), String>,
    /// The equivalent model's figures as the simulated records measure them in expectation:
    /// J1, J2 and the accelerations summed over the road's lines (`hiirs_spectra::record`),
    /// J3 and the margin as the model's.
    equivalent_on_record: Result<ModelFigures, String>,
}

impl DesignRow {
    fn new(
        k: usize,
        h: &HiirsParams,
        runs: &[SeedRun],
        evaluator: &Evaluator,
        circuit: &hiirs_model::CircuitParams,
        period: f64,
    ) -> Self {
        let vehicle = VehicleParams::default();
        let linear = HalfCar::new(vehicle, Suspension::Hiirs(*h))
            .map_err(|e| e.to_string())
            .and_then(|car| evaluator.evaluate(&car).map_err(|e| e.to_string()))
            .map(|i| ModelFigures::of(&i));
        let solved = evaluator
            .equivalent_strut(&vehicle, h, circuit)
            .map_err(|e| one_line(&e.to_string()));
        let equivalent = solved
            .as_ref()
            .map(|(_, e)| (ModelFigures::of(&e.indices), e.iterations))
            .map_err(Clone::clone);
        let equivalent_on_record = solved.and_then(|(strut, e)| {
            let car = HalfCar::with_equivalent(vehicle, *h, strut).map_err(|e| e.to_string())?;
            let r = evaluator
                .record_resolution_of(&car, period, &e.indices)
                .map_err(|e| e.to_string())?;
            let mut m = ModelFigures::of(&e.indices);
            let scale = [
                r.ride_comfort,
                r.road_holding,
                0.0,
                r.bounce_acceleration,
                r.roll_acceleration,
            ];
            for (f, s) in m.figures.iter_mut().zip(scale) {
                *f *= 1.0 + s;
            }
            Ok(m)
        });
        DesignRow {
            number: k + 1,
            design: *h,
            nonlinear: NonlinearMean::of(runs),
            simulated_seconds: runs.iter().map(|r| r.seconds).sum(),
            linear,
            equivalent,
            equivalent_on_record,
        }
    }

    /// The nonlinear mean and both models' figures, when all three succeeded.
    fn compared(&self) -> Option<(&NonlinearMean, &ModelFigures, &ModelFigures)> {
        match (&self.nonlinear, &self.linear, &self.equivalent) {
            (Ok(n), Ok(l), Ok((e, _))) => Some((n, l, e)),
            _ => None,
        }
    }
}

// ---- Report -----------------------------------------------------------------------------

fn print_report(options: &Options, rows: &[DesignRow]) {
    println!(
        "## Sample {} ({} designs, Latin-hypercube seed {}): {} seeds × {} s after {} s warm-up\n",
        options.sample.name,
        options.sample.designs,
        options.sample.seed,
        options.seeds,
        options.duration,
        options.warmup
    );
    print_design_table(rows);
    print_failures(rows);
    println!();
    print_summary(rows);
    println!();
    print_record_summary(rows);
    println!();
    print_go_no_go(rows);
}

fn print_design_table(rows: &[DesignRow]) {
    println!(
        "Relative errors `(model − nonlinear mean) / nonlinear mean`, %, linear / equivalent; \
         \"sim., s\": the seeds' simulation times added up.\n"
    );
    println!("| # | P, MPa | D_c, mm | q_m, cm³ | R, Ω | d_p, mm | P_ph / P_pl, MPa | J1 nonlin. ± 95 % | J1 err. | J2 nonlin. ± 95 % | J2 err. | J3 nonlin. ± 95 % | J3 err. | bounce err. | roll err. | cavitating (worst), % | margin lin. / eq., MPa | eq. iter. | sim., s |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let h = &r.design;
        print!(
            "| {} | {:.3} | {:.1} | {:.2} | {:.1} | {:.1} | {:.2} / {:.2} |",
            r.number,
            h.system_pressure / 1e6,
            h.cylinder_bore * 1e3,
            h.motor_displacement * 1e6,
            h.external_resistance,
            h.pipe_diameter * 1e3,
            h.hp_precharge_pressure / 1e6,
            h.lp_precharge_pressure / 1e6
        );
        println!("{} {:.0} |", design_cells(r), r.simulated_seconds);
    }
}

fn design_cells(r: &DesignRow) -> String {
    let Ok(n) = &r.nonlinear else {
        return " nonlinear failed | | | | | | | | | | |".to_string();
    };
    let err = |m: &Result<ModelFigures, String>| m.as_ref().ok().map(|m| m.relative_error(n));
    let lin = err(&r.linear);
    let eq = err(&r.equivalent.as_ref().map(|e| e.0).map_err(Clone::clone));
    let pct = |e: Option<[f64; 5]>, k: usize| {
        e.map_or("failed".into(), |e| format!("{:+.1}", 100.0 * e[k]))
    };
    let pair = |k: usize| format!("{} / {}", pct(lin, k), pct(eq, k));
    let mut cells = String::new();
    for k in 0..5 {
        if k < 3 {
            cells.push_str(&format!(" {:.4} ± {:.4} |", n.mean[k], n.half_width[k]));
        }
        cells.push_str(&format!(" {} |", pair(k)));
    }
    let margin = |m: Option<f64>| m.map_or("failed".into(), |m| format!("{:+.3}", m / 1e6));
    let iterations = r
        .equivalent
        .as_ref()
        .map_or("failed".into(), |e| e.1.to_string());
    cells.push_str(&format!(
        " {:.2} | {} / {} | {iterations} |",
        100.0 * n.cavitation,
        margin(r.linear.as_ref().ok().map(|m| m.margin)),
        margin(r.equivalent.as_ref().ok().map(|e| e.0.margin))
    ));
    cells
}

fn print_failures(rows: &[DesignRow]) {
    for r in rows {
        for (model, failure) in [
            ("nonlinear", r.nonlinear.as_ref().err()),
            ("linear", r.linear.as_ref().err()),
            ("equivalent", r.equivalent.as_ref().err()),
        ] {
            if let Some(e) = failure {
                println!("\nDesign {}: the {model} model failed: {e}", r.number);
            }
        }
    }
}

/// Signed mean, mean of absolute values, and the signed worst with its design number.
fn error_statistics(errors: &[(usize, f64)]) -> (f64, f64, f64, usize) {
    let n = errors.len() as f64;
    let mean = errors.iter().map(|e| e.1).sum::<f64>() / n;
    let mean_abs = errors.iter().map(|e| e.1.abs()).sum::<f64>() / n;
    let worst =
        errors.iter().copied().fold(
            (0, 0.0_f64),
            |w, e| if e.1.abs() > w.1.abs() { e } else { w },
        );
    (mean, mean_abs, worst.1, worst.0)
}

/// A design's nonlinear mean and one model's figures.
type Pair<'a> = (usize, &'a NonlinearMean, &'a ModelFigures);

fn print_summary(rows: &[DesignRow]) {
    let compared: Vec<_> = rows
        .iter()
        .filter_map(|r| r.compared().map(|c| (r.number, c)))
        .collect();
    let failed = |f: fn(&DesignRow) -> bool| -> Vec<String> {
        rows.iter()
            .filter(|r| f(r))
            .map(|r| r.number.to_string())
            .collect()
    };
    println!(
        "Over the {} of {} designs all three models evaluated (nonlinear failed: [{}]; linear \
         failed: [{}]; equivalent failed: [{}]). Errors relative to the nonlinear mean over the \
         seeds, %: mean signed, mean absolute, worst signed (design). CI: half-width of the 95 % \
         Student-t interval (S − 1 degrees of freedom) of the nonlinear mean, relative, mean and \
         largest over the designs; \"in CI\": designs whose model value lies inside it.\n",
        compared.len(),
        rows.len(),
        failed(|r| r.nonlinear.is_err()).join(", "),
        failed(|r| r.nonlinear.is_ok() && r.linear.is_err()).join(", "),
        failed(|r| r.nonlinear.is_ok() && r.equivalent.is_err()).join(", "),
    );
    if compared.is_empty() {
        println!("No design to compare.");
        return;
    }
    let linear: Vec<Pair> = compared.iter().map(|(d, (n, l, _))| (*d, *n, *l)).collect();
    let equivalent: Vec<Pair> = compared.iter().map(|(d, (n, _, e))| (*d, *n, *e)).collect();
    println!("| index | linear: mean | linear: mean abs. | linear: worst (#) | linear: in CI | equivalent: mean | equivalent: mean abs. | equivalent: worst (#) | equivalent: in CI | nonlinear CI: mean / max |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (k, name) in INDEX_NAMES.iter().enumerate() {
        println!(
            "| {name} |{}{}{}",
            model_cells(&linear, k),
            model_cells(&equivalent, k),
            ci_cell(&linear, k)
        );
    }
    // The same over the designs that keep their chambers above atmospheric pressure (worst
    // chamber below 1 % of the time), where the equivalent model claims to hold.
    let sound: Vec<usize> = compared
        .iter()
        .filter(|(_, (n, _, _))| n.cavitation < 0.01)
        .map(|(d, _)| *d)
        .collect();
    let (linear_sound, equivalent_sound) = (
        keep_designs(&linear, &sound),
        keep_designs(&equivalent, &sound),
    );
    println!(
        "\nThe {} designs that do not cavitate (worst chamber below atmospheric pressure less than \
         1 % of the time):\n",
        sound.len()
    );
    println!("| index | linear: mean | linear: mean abs. | linear: worst (#) | linear: in CI | equivalent: mean | equivalent: mean abs. | equivalent: worst (#) | equivalent: in CI | nonlinear CI: mean / max |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (k, name) in INDEX_NAMES.iter().enumerate() {
        println!(
            "| {name} |{}{}{}",
            model_cells(&linear_sound, k),
            model_cells(&equivalent_sound, k),
            ci_cell(&linear_sound, k)
        );
    }
    let every: Vec<Pair> = rows
        .iter()
        .filter_map(|r| match (&r.nonlinear, &r.linear) {
            (Ok(n), Ok(l)) => Some((r.number, n, l)),
            _ => None,
        })
        .collect();
    println!(
        "\nThe linear model over the {} designs the nonlinear and linear models evaluated (the \
         equivalent model's failures included):\n",
        every.len()
    );
    println!("| index | linear: mean | linear: mean abs. | linear: worst (#) | linear: in CI | nonlinear CI: mean / max |");
    println!("|---|---|---|---|---|---|");
    for (k, name) in INDEX_NAMES.iter().enumerate() {
        println!("| {name} |{}{}", model_cells(&every, k), ci_cell(&every, k));
    }
}

/// The equivalent model against the nonlinear mean as the model's stationary indices and as
/// the records measure them (the sums over the road's lines), over all designs and the ones
/// that do not cavitate: where the two differ, the records are too short for the design.
fn print_record_summary(rows: &[DesignRow]) {
    let pairs: Vec<(usize, &NonlinearMean, &ModelFigures, &ModelFigures)> = rows
        .iter()
        .filter_map(
            |r| match (&r.nonlinear, &r.equivalent, &r.equivalent_on_record) {
                (Ok(n), Ok((e, _)), Ok(o)) => Some((r.number, n, e, o)),
                _ => None,
            },
        )
        .collect();
    let sound: Vec<_> = pairs
        .iter()
        .filter(|p| p.1.cavitation < 0.01)
        .copied()
        .collect();
    println!(
        "The equivalent model's stationary indices and the same on the records' road lines \
         (J1, J2, bounce and roll summed over the lines 1/T apart; J3 the model's), against the \
         nonlinear mean: {} designs, of which {} do not cavitate.\n",
        pairs.len(),
        sound.len()
    );
    println!("| designs | index | stationary: mean | stationary: mean abs. | stationary: worst (#) | stationary: in CI | on the lines: mean | on the lines: mean abs. | on the lines: worst (#) | on the lines: in CI |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (label, set) in [("all", &pairs), ("not cavitating", &sound)] {
        if set.is_empty() {
            continue;
        }
        let stationary: Vec<Pair> = set.iter().map(|(d, n, e, _)| (*d, *n, *e)).collect();
        let lines: Vec<Pair> = set.iter().map(|(d, n, _, o)| (*d, *n, *o)).collect();
        for (k, name) in INDEX_NAMES.iter().enumerate().filter(|(k, _)| *k != 2) {
            println!(
                "| {label} | {name} |{}{}",
                model_cells(&stationary, k),
                model_cells(&lines, k)
            );
        }
    }
}

/// The pairs of the designs numbered in `designs`.
fn keep_designs<'a>(pairs: &[Pair<'a>], designs: &[usize]) -> Vec<Pair<'a>> {
    pairs
        .iter()
        .filter(|(d, _, _)| designs.contains(d))
        .copied()
        .collect()
}

/// The error statistics of one model for index `k`.
fn model_cells(pairs: &[Pair], k: usize) -> String {
    let errors: Vec<(usize, f64)> = pairs
        .iter()
        .map(|(d, n, m)| (*d, m.relative_error(n)[k]))
        .collect();
    let inside = pairs
        .iter()
        .filter(|(_, n, m)| (m.figures[k] - n.mean[k]).abs() <= n.half_width[k])
        .count();
    let (mean, mean_abs, worst, at) = error_statistics(&errors);
    format!(
        " {:+.1} | {:.1} | {:+.1} (#{at}) | {inside}/{} |",
        100.0 * mean,
        100.0 * mean_abs,
        100.0 * worst,
        pairs.len()
    )
}

/// The nonlinear mean's relative CI half-width for index `k`, mean and largest.
fn ci_cell(pairs: &[Pair], k: usize) -> String {
    let ci: Vec<f64> = pairs
        .iter()
        .map(|(_, n, _)| n.half_width[k] / n.mean[k].abs())
        .collect();
    let mean = ci.iter().sum::<f64>() / ci.len() as f64;
    let max = ci.iter().copied().fold(0.0, f64::max);
    format!(" {:.1} / {:.1} |", 100.0 * mean, 100.0 * max)
}

fn print_go_no_go(rows: &[DesignRow]) {
    println!("The pressure margin `P − 3 max σ` against the nonlinear model's cavitation: the worst chamber's share of the record below atmospheric pressure, largest over the seeds.\n");
    println!("| model | margin | designs | cavitating 0 % | (0, 1) % | ≥ 1 % | largest share, % | designs (#) |");
    println!("|---|---|---|---|---|---|---|---|");
    for (model, pick) in [("linear", 0), ("equivalent", 1)] {
        // The margin's sign, or "failed".
        let class = |r: &DesignRow| {
            let margin = match pick {
                0 => r.linear.as_ref().ok().map(|m| m.margin),
                _ => r.equivalent.as_ref().ok().map(|e| e.0.margin),
            };
            margin.map_or("failed", |m| if m >= 0.0 { "≥ 0" } else { "< 0" })
        };
        for label in ["≥ 0", "< 0", "failed"] {
            let members: Vec<(usize, f64)> = rows
                .iter()
                .filter(|r| class(r) == label)
                .filter_map(|r| r.nonlinear.as_ref().ok().map(|n| (r.number, n.cavitation)))
                .collect();
            if !members.is_empty() || label != "failed" {
                print_go_no_go_row(model, label, &members);
            }
        }
    }
}

fn print_go_no_go_row(model: &str, label: &str, members: &[(usize, f64)]) {
    let none = members.iter().filter(|m| m.1 == 0.0).count();
    let small = members.iter().filter(|m| m.1 > 0.0 && m.1 < 0.01).count();
    let large = members.iter().filter(|m| m.1 >= 0.01).count();
    let largest = members.iter().map(|m| m.1).fold(0.0, f64::max);
    let numbers: Vec<String> = members.iter().map(|m| m.0.to_string()).collect();
    println!(
        "| {model} | {label} | {} | {none} | {small} | {large} | {:.2} | {} |",
        members.len(),
        100.0 * largest,
        numbers.join(", ")
    );
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::table3::TABLE3;
    use super::*;

    fn options(designs: usize) -> Options {
        Options {
            sample: Sample {
                name: "test",
                designs,
                seed: 5,
            },
            seeds: 2,
            duration: 1.0,
            warmup: 0.0,
        }
    }

    #[test]
    fn every_stratum_of_every_range_holds_one_design() {
        let sample = options(17).sample;
        let points = unit_points(sample.designs, sample.seed);
        for d in 0..9 {
            let mut strata: Vec<usize> = points.iter().map(|u| (u[d] * 17.0) as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..17).collect::<Vec<_>>(), "range {}", TABLE3[d].0);
        }
        for h in designs(&sample) {
            for ((key, lo, hi), v) in TABLE3.iter().zip(table3_values(&h)) {
                assert!((*lo..=*hi).contains(&v), "{key} = {v}");
            }
            assert!(h.hp_precharge_pressure < h.system_pressure);
            assert!(h.lp_precharge_pressure < h.system_pressure);
        }
    }

    #[test]
    fn the_cache_returns_its_runs_and_refuses_another_design() {
        let options = options(3);
        let mut designs = designs(&options.sample);
        let run = |seed, outcome| SeedRun {
            seed,
            outcome,
            seconds: 0.25,
        };
        let mut cache = BTreeMap::new();
        cache.insert(
            0,
            vec![
                run(2023, Ok(([1.0 / 3.0, 2e3, 5e-7, 0.1, 0.2], 0.125))),
                run(2024, Err("the integrator; failed".to_string())),
            ],
        );
        cache.insert(2, vec![run(2023, Ok(([1.0; 5], 0.0)))]);
        let path = std::env::temp_dir()
            .join(format!("equivalent-accuracy-{}", std::process::id()))
            .join("cache.csv");
        write_cache(&path, &designs, &cache).unwrap();
        let read = read_cache(&path, &designs, &options);
        // Design 3 has one of its two seeds: simulated again.
        assert_eq!(read.keys().copied().collect::<Vec<_>>(), [0]);
        let runs = &read[&0];
        assert_eq!(runs[0].outcome, cache[&0][0].outcome);
        assert_eq!(runs[1].outcome, cache[&0][1].outcome);
        designs[0].cylinder_bore *= 1.0 + 1e-15;
        assert!(read_cache(&path, &designs, &options).is_empty());
        std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
    }
}
