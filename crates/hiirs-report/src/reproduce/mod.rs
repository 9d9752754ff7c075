//! `hiirs reproduce`: runs the paper's whole study — initial designs, Morris screening
//! (Table 4, Fig. 4), single-objective optima of TS, ARB and HIIRS for ride comfort and
//! road holding (Tables 5–7, Figs. 5–8), the roll-acceleration optima (§5.1.1), the
//! three-objective front (Table 8, Figs. 9–11) — and writes a self-contained report:
//! `index.html` (inline SVG and CSS), `report.md` with the same tables, and every CSV and
//! JSON behind them.
//!
//! The computation ([`compute`]) returns plain data ([`Results`]); [`build_document`] turns it
//! into a [`doc::Document`] with every comparison and caption computed from the results; the
//! renderers ([`html`], [`markdown`]) only format. The paper's numbers live in [`paper`].

pub mod doc;
pub mod html;
pub mod markdown;
pub use crate::paper;
pub mod search;
mod sections;

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_spectra::{Evaluator, Indices, ResponseSpectra};
use serde_json::{json, Value};

use crate::cli::GlobalArgs;
use crate::output::{atomic_write, create_dir, indices_only_json, progress_bar, CliError};

use super::evaluate::evaluate;
use super::load_config;
use super::optimize::{self, Objective};
use super::sensitivity::{self, SensitivityReport, SensitivitySettings};
use super::{pareto, simulate};
use hiirs_sim::Comparison;
use search::Var;

/// The default seed of every random draw.
pub const DEFAULT_SEED: u64 = 2023;

/// `hiirs reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Output directory (created if needed): index.html, report.md, CSV and JSON.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// A reduced budget (a few seconds): coarser grids, fewer Morris trajectories.
    #[arg(long)]
    pub quick: bool,
    /// Seed of every random draw (Morris trajectories and bootstrap).
    #[arg(long, default_value_t = DEFAULT_SEED)]
    pub seed: u64,
}

/// The computational budget of a run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Budget {
    /// Morris trajectories `r`.
    pub morris_trajectories: usize,
    /// GA population of the single-objective optimisations.
    pub population: usize,
    /// GA generations.
    pub generations: usize,
    /// First step of the compass-search polish, in unit coordinates.
    pub polish_step: f64,
    /// Final step of the compass-search polish, in unit coordinates.
    pub tolerance: f64,
    /// NSGA-II population of the front.
    pub nsga_population: usize,
    /// NSGA-II generations.
    pub nsga_generations: usize,
    /// Seeds of the linear-vs-nonlinear comparison (0: skipped).
    pub sim_seeds: usize,
    /// Record length per seed of the comparison, s.
    pub sim_duration: f64,
    /// Frequencies of the spectra in the figures.
    pub spectra_points: usize,
}

impl Budget {
    /// The default budget (well under a minute on two cores).
    pub fn full() -> Self {
        Budget {
            morris_trajectories: 100,
            population: optimize::DEFAULT_POPULATION,
            generations: optimize::DEFAULT_GENERATIONS,
            polish_step: 0.05,
            tolerance: 1e-4,
            nsga_population: pareto::DEFAULT_POPULATION,
            nsga_generations: pareto::DEFAULT_GENERATIONS,
            sim_seeds: 4,
            sim_duration: 30.0,
            spectra_points: 800,
        }
    }

    /// `--quick`: seconds.
    pub fn quick() -> Self {
        Budget {
            morris_trajectories: 16,
            population: 12,
            generations: 6,
            polish_step: 0.05,
            tolerance: 2e-3,
            nsga_population: 16,
            nsga_generations: 6,
            sim_seeds: 2,
            sim_duration: 3.0,
            spectra_points: 240,
        }
    }
}

/// One evaluated design.
#[derive(Debug, Clone)]
pub struct Design {
    /// Name in tables, figures and file names.
    pub label: String,
    /// The suspension.
    pub kind: SuspensionKind,
    /// Optimised config keys (empty for an initial design).
    pub keys: Vec<String>,
    /// Their values.
    pub values: Vec<f64>,
    /// The full config of the design.
    pub config: Config,
    /// Its indices.
    pub indices: Indices,
    /// Model evaluations spent finding it.
    pub evaluations: usize,
}

impl Design {
    /// The value of an optimised key, or the config's value.
    pub fn value(&self, key: &str) -> f64 {
        self.keys
            .iter()
            .position(|k| k == key)
            .map(|i| self.values[i])
            .unwrap_or_else(|| self.config.get(key).unwrap_or(f64::NAN))
    }
}

/// The three optimised suspensions of one objective.
#[derive(Debug, Clone)]
pub struct Optima {
    /// Traditional suspension.
    pub ts: Design,
    /// Anti-roll bar.
    pub arb: Design,
    /// HIIRS.
    pub hiirs: Design,
}

/// The three-objective NSGA-II front (J1, J2 minimised, J3 maximised) over (R, D_c, q_m).
#[derive(Debug, Clone)]
pub struct Front {
    /// Non-dominated designs: (R, D_c, q_m).
    pub params: Vec<[f64; 3]>,
    /// Their indices.
    pub indices: Vec<Indices>,
    /// Evaluations made by NSGA-II.
    pub evaluated: usize,
    /// Generations made.
    pub generations: usize,
    /// Normalised hypervolume of the front.
    pub hypervolume: f64,
    /// Positions in the front of X1 (best J1), X2 (best J2), X3 (most power).
    pub picks: [usize; 3],
}

impl Front {
    /// Design `X{k+1}` as (parameters, indices).
    pub fn pick(&self, k: usize) -> ([f64; 3], Indices) {
        let i = self.picks[k];
        (self.params[i], self.indices[i])
    }
}

/// Spectra of the designs in the figures.
#[derive(Debug, Clone)]
pub struct Spectra {
    /// Initial TS, ARB, HIIRS.
    pub initial: Vec<(String, ResponseSpectra)>,
    /// Ride-comfort optima TS, ARB, HIIRS (Fig. 6).
    pub ride: Vec<(String, ResponseSpectra)>,
    /// Road-holding optima TS, ARB, HIIRS (Figs. 7, 8).
    pub road: Vec<(String, ResponseSpectra)>,
    /// Optimised TS (ride comfort) and X1, X2, X3 (Fig. 11).
    pub front: Vec<(String, ResponseSpectra)>,
}

/// Everything a run computed.
#[derive(Debug, Clone)]
pub struct Results {
    /// The seed.
    pub seed: u64,
    /// Whether `--quick`.
    pub quick: bool,
    /// The budget.
    pub budget: Budget,
    /// The base configuration.
    pub config: Config,
    /// Initial TS, ARB, HIIRS (the config's values).
    pub initial: Vec<Design>,
    /// Morris screening of the nine Table 3 parameters.
    pub sensitivity: SensitivityReport,
    /// Ride-comfort (J1) optima.
    pub ride: Optima,
    /// Road-holding (J2) optima.
    pub road: Optima,
    /// Roll-acceleration optima: HIIRS, ARB.
    pub roll: [Design; 2],
    /// The front.
    pub front: Front,
    /// Spectra for the figures.
    pub spectra: Spectra,
    /// The linear-vs-nonlinear comparison of the initial TS and HIIRS (`None` when the
    /// budget skips it; the error text when the simulation failed).
    pub nonlinear: Option<Result<Comparison, String>>,
}

/// Keys of the ARB search (k_a, c_e).
pub const ARB_KEYS: [&str; 2] = ["anti_roll_bar.stiffness", "traditional.damping"];
/// Key of the TS search (c_e).
pub const TS_KEY: &str = "traditional.damping";

/// The config and indices of `base` with `keys` set to `x`.
fn design_at(
    base: &Config,
    evaluator: &Evaluator,
    kind: SuspensionKind,
    keys: &[String],
    x: &[f64],
) -> Result<(Config, Indices), CliError> {
    let mut config = base.clone();
    for (key, &value) in keys.iter().zip(x) {
        config.set_value(key, value)?;
    }
    config.validate()?;
    let indices = evaluate(&config, evaluator, kind)?;
    Ok((config, indices))
}

/// Minimises `objective` of `kind` over its paper's design variables (Tables 5 and 6): the
/// GA of [`optimize::optimize`] (seeded), then a compass-search polish of its best design.
fn optimise(
    base: &Config,
    evaluator: &Evaluator,
    kind: SuspensionKind,
    objective: optimize::Objective,
    label: &str,
    budget: &Budget,
    seed: u64,
) -> Result<Design, CliError> {
    let mut settings = optimize::OptimizeSettings::paper(kind, objective);
    for v in &mut settings.variables {
        v.log = v.spans_decades();
    }
    settings.population = budget.population;
    settings.generations = budget.generations;
    settings.seed = seed;
    let ga = optimize::optimize(base, &settings, None)?;
    let keys: Vec<String> = ga.best.design.iter().map(|(k, _)| k.clone()).collect();
    let x0: Vec<f64> = ga.best.design.iter().map(|(_, v)| *v).collect();
    let vars: Vec<Var> = settings
        .variables
        .iter()
        .map(|v| Var::new(&v.key, v.lower, v.upper))
        .collect();
    let polished = search::polish(
        &vars,
        |x| {
            design_at(base, evaluator, kind, &keys, x)
                .map(|(_, i)| objective.minimised(&i))
                .unwrap_or(f64::INFINITY)
        },
        &x0,
        budget.polish_step,
        budget.tolerance,
    );
    let x = if polished.value < objective.minimised(&ga.best.indices) {
        polished.x
    } else {
        x0
    };
    let (config, indices) = design_at(base, evaluator, kind, &keys, &x)?;
    Ok(Design {
        label: label.into(),
        kind,
        keys,
        values: x,
        config,
        indices,
        evaluations: ga.evaluations + polished.evaluations,
    })
}

fn optima(
    base: &Config,
    evaluator: &Evaluator,
    objective: optimize::Objective,
    what: &str,
    budget: &Budget,
    seed: u64,
) -> Result<Optima, CliError> {
    let one = |kind: SuspensionKind| {
        optimise(
            base,
            evaluator,
            kind,
            objective,
            &format!("{} ({what})", kind.label()),
            budget,
            seed,
        )
    };
    Ok(Optima {
        ts: one(SuspensionKind::Ts)?,
        arb: one(SuspensionKind::Arb)?,
        hiirs: one(SuspensionKind::Hiirs)?,
    })
}

/// The NSGA-II front of [`pareto::pareto`] (seeded; R searched in log space).
fn front(base: &Config, budget: &Budget, seed: u64) -> Result<Front, CliError> {
    let mut settings = pareto::ParetoSettings {
        population: budget.nsga_population,
        generations: budget.nsga_generations,
        seed,
        ..pareto::ParetoSettings::default()
    };
    for v in &mut settings.variables {
        v.log = v.spans_decades();
    }
    let report = pareto::pareto(base, &settings, None)?;
    let value = |d: &optimize::DesignPoint, key: &str| {
        d.design
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| *v)
            .unwrap_or(f64::NAN)
    };
    if report.front.is_empty() {
        return Err(CliError::Failure("NSGA-II returned an empty front".into()));
    }
    Ok(Front {
        params: report
            .front
            .iter()
            .map(|d| {
                [
                    value(d, paper::HIIRS_KEYS[0]),
                    value(d, paper::HIIRS_KEYS[1]),
                    value(d, paper::HIIRS_KEYS[2]),
                ]
            })
            .collect(),
        indices: report.front.iter().map(|d| d.indices).collect(),
        evaluated: report.evaluations,
        generations: report.generations,
        hypervolume: report.hypervolume,
        picks: report.extremes,
    })
}

fn hiirs_config(base: &Config, params: [f64; 3]) -> Result<Config, CliError> {
    let mut c = base.clone();
    for (k, v) in paper::HIIRS_KEYS.iter().zip(params) {
        c.set_value(k, v)?;
    }
    Ok(c)
}

/// Runs the whole study. `step` is called before each stage with its description.
pub fn compute(
    config: &Config,
    budget: &Budget,
    seed: u64,
    quick: bool,
    step: &dyn Fn(&str),
) -> Result<Results, CliError> {
    config.validate()?;
    let evaluator = config.evaluator()?;

    step("initial designs");
    let initial = SuspensionKind::ALL
        .iter()
        .map(|&kind| {
            Ok(Design {
                label: format!("{} (initial)", kind.label()),
                kind,
                keys: Vec::new(),
                values: Vec::new(),
                config: config.clone(),
                indices: evaluate(config, &evaluator, kind)?,
                evaluations: 1,
            })
        })
        .collect::<Result<Vec<_>, CliError>>()?;

    step("Morris screening");
    let settings = SensitivitySettings {
        trajectories: budget.morris_trajectories,
        seed,
        ..SensitivitySettings::default()
    };
    let sensitivity = sensitivity::screen(config, &settings, None)?;

    step("ride comfort optima");
    let ride = optima(
        config,
        &evaluator,
        Objective::RideComfort,
        "J1",
        budget,
        seed,
    )?;
    step("road holding optima");
    let road = optima(
        config,
        &evaluator,
        Objective::RoadHolding,
        "J2",
        budget,
        seed,
    )?;
    step("roll acceleration optima");
    let roll = [
        optimise(
            config,
            &evaluator,
            SuspensionKind::Hiirs,
            Objective::RollAcceleration,
            "HIIRS (roll)",
            budget,
            seed,
        )?,
        optimise(
            config,
            &evaluator,
            SuspensionKind::Arb,
            Objective::RollAcceleration,
            "ARB (roll)",
            budget,
            seed,
        )?,
    ];
    step("three-objective front");
    let front = front(config, budget, seed)?;

    step("linear vs nonlinear");
    let nonlinear = if budget.sim_seeds >= 2 {
        Some(
            simulate::compare_config(config, budget.sim_seeds, seed, budget.sim_duration, None)
                .map_err(|e| e.to_string()),
        )
    } else {
        None
    };

    step("spectra");
    let named = |d: &Design, name: &str| (name.to_string(), d.config.clone(), d.kind);
    let initial_spectra = super::response::compute(
        &initial
            .iter()
            .map(|d| named(d, d.kind.label()))
            .collect::<Vec<_>>(),
        budget.spectra_points,
    )?;
    let trio = |o: &Optima| {
        vec![
            named(&o.ts, "optimised TS"),
            named(&o.arb, "optimised ARB"),
            named(&o.hiirs, "optimised HIIRS"),
        ]
    };
    let ride_spectra = super::response::compute(&trio(&ride), budget.spectra_points)?;
    let road_spectra = super::response::compute(&trio(&road), budget.spectra_points)?;
    let mut front_designs = vec![named(&ride.ts, "optimised TS")];
    for k in 0..3 {
        front_designs.push((
            format!("X{}", k + 1),
            hiirs_config(config, front.pick(k).0)?,
            SuspensionKind::Hiirs,
        ));
    }
    let front_spectra = super::response::compute(&front_designs, budget.spectra_points)?;

    Ok(Results {
        seed,
        quick,
        budget: budget.clone(),
        config: config.clone(),
        initial,
        sensitivity,
        ride,
        road,
        roll,
        front,
        nonlinear,
        spectra: Spectra {
            initial: initial_spectra,
            ride: ride_spectra,
            road: road_spectra,
            front: front_spectra,
        },
    })
}

/// The report document of a run.
pub fn build_document(results: &Results) -> Result<doc::Document, CliError> {
    sections::document(results)
}

fn design_json(d: &Design) -> Value {
    json!({
        "label": d.label,
        "suspension": d.kind.name(),
        "optimised": d.keys.iter().zip(&d.values).map(|(k, v)| (k.clone(), json!(v))).collect::<serde_json::Map<_, _>>(),
        "indices": indices_only_json(&d.indices),
        "evaluations": d.evaluations,
    })
}

/// The machine-readable summary of a run (`results.json`); deterministic for a seed.
pub fn results_json(r: &Results) -> Value {
    let optima = |o: &Optima| {
        json!([
            design_json(&o.ts),
            design_json(&o.arb),
            design_json(&o.hiirs)
        ])
    };
    let f = &r.front;
    json!({
        "seed": r.seed,
        "quick": r.quick,
        "budget": r.budget,
        "optimiser": "GA (commands::optimize) + compass-search polish (single objective); NSGA-II (commands::pareto) for the front",
        "parameters": r.config.values(),
        "initial": r.initial.iter().map(design_json).collect::<Vec<_>>(),
        "sensitivity": sensitivity::report_json(&r.sensitivity),
        "ride_comfort_optima": optima(&r.ride),
        "road_holding_optima": optima(&r.road),
        "roll_optima": [design_json(&r.roll[0]), design_json(&r.roll[1])],
        "nonlinear": match &r.nonlinear {
            Some(Ok(c)) => json!({"ts": c.ts, "hiirs": c.hiirs, "seeds": c.seeds, "duration": c.duration, "confidence": c.confidence}),
            Some(Err(e)) => json!({"error": e}),
            None => Value::Null,
        },
        "front": {
            "evaluated": f.evaluated,
            "generations": f.generations,
            "hypervolume": f.hypervolume,
            "size": f.params.len(),
            "picks": (0..3).map(|k| {
                let (p, i) = f.pick(k);
                json!({"name": format!("X{}", k + 1), "parameters": {
                    paper::HIIRS_KEYS[0]: p[0], paper::HIIRS_KEYS[1]: p[1], paper::HIIRS_KEYS[2]: p[2],
                }, "indices": indices_only_json(&i)})
            }).collect::<Vec<_>>(),
        },
    })
}

fn csv_text(header: &[&str], rows: &[Vec<String>]) -> Result<String, CliError> {
    let fail = |e: csv::Error| CliError::Failure(format!("cannot format CSV: {e}"));
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).map_err(fail)?;
    for row in rows {
        w.write_record(row).map_err(fail)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| CliError::Failure(format!("cannot format CSV: {e}")))?;
    String::from_utf8(bytes).map_err(|e| CliError::Failure(e.to_string()))
}

/// Writes the report into `dir`; returns the files written (relative to `dir`).
pub fn write_report(
    dir: &Path,
    results: &Results,
    document: &doc::Document,
) -> Result<Vec<String>, CliError> {
    create_dir(dir)?;
    let mut files = Vec::new();
    let mut write = |name: String, bytes: &[u8]| -> Result<(), CliError> {
        atomic_write(&dir.join(&name), bytes)?;
        files.push(name);
        Ok(())
    };
    // Tables and figures of the document.
    for section in &document.sections {
        for block in &section.blocks {
            match block {
                doc::Block::Table(t) => {
                    write(format!("tables/{}.csv", t.id), t.to_csv().as_bytes())?
                }
                doc::Block::Figure(f) => write(format!("figures/{}.svg", f.id), f.svg.as_bytes())?,
                _ => {}
            }
        }
    }
    // Sensitivity raw data.
    sensitivity::write_outputs(&results.sensitivity, &dir.join("sensitivity"))?;
    // All designs.
    let mut rows = Vec::new();
    let mut designs: Vec<&Design> = results.initial.iter().collect();
    for o in [&results.ride, &results.road] {
        designs.extend([&o.ts, &o.arb, &o.hiirs]);
    }
    designs.extend(results.roll.iter());
    let keys = [
        TS_KEY,
        ARB_KEYS[0],
        paper::HIIRS_KEYS[0],
        paper::HIIRS_KEYS[1],
        paper::HIIRS_KEYS[2],
    ];
    for d in &designs {
        let mut row = vec![d.label.clone(), d.kind.name().to_string()];
        row.extend(keys.iter().map(|k| d.value(k).to_string()));
        row.extend(
            crate::output::index_values(&d.indices)
                .iter()
                .map(|v| v.to_string()),
        );
        row.push(d.evaluations.to_string());
        row.push(results.seed.to_string());
        rows.push(row);
    }
    let mut header = vec!["design", "suspension"];
    header.extend(keys);
    header.extend(crate::output::INDEX_COLUMNS);
    header.extend(["evaluations", "seed"]);
    write("designs.csv".into(), csv_text(&header, &rows)?.as_bytes())?;
    // The front.
    let rows: Vec<Vec<String>> = results
        .front
        .params
        .iter()
        .zip(&results.front.indices)
        .enumerate()
        .map(|(n, (p, i))| {
            let mut row = vec![n.to_string()];
            row.extend(p.iter().map(|v| v.to_string()));
            row.extend(crate::output::index_values(i).iter().map(|v| v.to_string()));
            row.push(
                results
                    .front
                    .picks
                    .iter()
                    .position(|&k| k == n)
                    .map(|k| format!("X{}", k + 1))
                    .unwrap_or_default(),
            );
            row
        })
        .collect();
    let mut header = vec!["point"];
    header.extend(paper::HIIRS_KEYS);
    header.extend(crate::output::INDEX_COLUMNS);
    header.push("pick");
    write(
        "pareto_front.csv".into(),
        csv_text(&header, &rows)?.as_bytes(),
    )?;
    // Spectra.
    let s = &results.spectra;
    for (group, list) in [
        ("initial", &s.initial),
        ("ride", &s.ride),
        ("road", &s.road),
        ("front", &s.front),
    ] {
        for (name, spectra) in list.iter() {
            let slug = super::response::slug(name);
            write(
                format!("spectra/{group}_{slug}_psd.csv"),
                super::response::psd_csv(spectra)?.as_bytes(),
            )?;
            write(
                format!("spectra/{group}_{slug}_frf.csv"),
                super::response::frf_csv(spectra)?.as_bytes(),
            )?;
        }
    }
    write(
        "results.json".into(),
        serde_json::to_string_pretty(&results_json(results))
            .expect("serialisable")
            .as_bytes(),
    )?;
    write("report.md".into(), markdown::render(document).as_bytes())?;
    write("index.html".into(), html::render(document).as_bytes())?;
    Ok(files)
}

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &ReproduceArgs) -> Result<(), CliError> {
    let started = Instant::now();
    let config = load_config(global)?;
    create_dir(&args.out)?;
    let budget = if args.quick {
        Budget::quick()
    } else {
        Budget::full()
    };
    if !global.quiet {
        eprintln!(
            "reproducing Guo et al. 2023 into {} ({} budget, seed {})",
            args.out.display(),
            if args.quick { "quick" } else { "full" },
            args.seed
        );
    }
    const STAGES: u64 = 10;
    let bar = progress_bar(STAGES, "starting", global.quiet);
    let step = |what: &str| {
        if bar.position() > 0 || bar.message() != "starting" {
            bar.inc(1);
        }
        bar.set_message(what.to_string());
    };
    let results = compute(&config, &budget, args.seed, args.quick, &step);
    let results = match results {
        Ok(r) => r,
        Err(e) => {
            bar.finish_and_clear();
            return Err(e);
        }
    };
    step("report");
    let document = build_document(&results)?;
    step("writing files");
    let files = write_report(&args.out, &results, &document)?;
    let seconds = started.elapsed().as_secs_f64();
    let run = json!({
        "seed": args.seed,
        "quick": args.quick,
        "wall_seconds": seconds,
        "files": files,
        "threads": rayon::current_num_threads(),
    });
    atomic_write(
        &args.out.join("run.json"),
        serde_json::to_string_pretty(&run)
            .expect("serialisable")
            .as_bytes(),
    )?;
    bar.finish_and_clear();
    if !global.quiet {
        eprintln!(
            "wrote {} ({} files, {seconds:.1} s, seed {})",
            args.out.join("index.html").display(),
            files.len() + 1,
            args.seed
        );
    }
    Ok(())
}
