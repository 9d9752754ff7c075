//! `hiirs optimize` and `hiirs pareto`: the GA against a 1-D search, bit-identical resume,
//! the paper's comparisons (printed, with only robust properties asserted), the JSON
//! structure and the exit codes.

use std::path::Path;
use std::process::{Command, Output};

use hiirs::commands::optimize::{
    optimize, paper_case, DesignProblem, Objective, OptimizeReport, OptimizeSettings,
};
use hiirs::commands::pareto::{pareto, ParetoSettings, PAPER_TABLE8};
use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_optim::minimize_scalar;

fn hiirs(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hiirs"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

/// Bad input: exit code 2 and one line naming what is wrong.
fn assert_input_error(args: &[&str], needle: &str) {
    let o = hiirs(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: '{err}' lacks '{needle}'");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
}

fn run(kind: SuspensionKind, objective: Objective) -> OptimizeReport {
    optimize(
        &Config::default(),
        &OptimizeSettings::paper(kind, objective),
        None,
    )
    .unwrap()
}

#[test]
fn ga_finds_the_ts_ride_optimum_of_a_bounded_1d_search() {
    let config = Config::default();
    let problem = DesignProblem::new(
        &config,
        SuspensionKind::Ts,
        hiirs::commands::optimize::default_variables(SuspensionKind::Ts),
        vec![Objective::RideComfort],
    )
    .unwrap();
    let brent = minimize_scalar(
        |c| {
            problem
                .indices(&vec![("traditional.damping".into(), c)])
                .unwrap()
                .ride_comfort
        },
        1000.0,
        10000.0,
        1e-3,
    )
    .unwrap();
    let report = run(SuspensionKind::Ts, Objective::RideComfort);
    let ga = report.best.design[0].1;
    eprintln!(
        "TS J1 optimum: GA C_e {ga:.1} (J1 {:.5}), Brent C_e {:.1} (J1 {:.5}); MODEL.md §7 2428, paper 2438",
        report.best.indices.ride_comfort, brent.x, brent.fx
    );
    assert!(
        ((ga - brent.x) / brent.x).abs() < 0.005,
        "{ga} vs {}",
        brent.x
    );
    assert!(report.best.indices.ride_comfort <= brent.fx * (1.0 + 1e-6));
    assert!((brent.x - 2428.0).abs() / 2428.0 < 0.01, "{}", brent.x);
}

#[test]
fn a_resumed_run_ends_bit_identically_to_an_uninterrupted_one() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ga.json");
    let config = Config::default();
    let base = OptimizeSettings {
        population: 8,
        ..OptimizeSettings::paper(SuspensionKind::Hiirs, Objective::RideComfort)
    };
    let whole = optimize(
        &config,
        &OptimizeSettings {
            generations: 10,
            ..base.clone()
        },
        None,
    )
    .unwrap();
    let first = optimize(
        &config,
        &OptimizeSettings {
            generations: 5,
            checkpoint: Some(path.clone()),
            ..base.clone()
        },
        None,
    )
    .unwrap();
    assert_eq!(first.generations, 5);
    let resumed = optimize(
        &config,
        &OptimizeSettings {
            generations: 10,
            seed: 999, // ignored: the checkpoint's seed is used
            resume: Some(path.clone()),
            ..base.clone()
        },
        None,
    )
    .unwrap();
    assert_eq!(resumed.settings.seed, whole.settings.seed);
    assert_eq!(resumed.generations, 10);
    assert_eq!(resumed.evaluations, whole.evaluations);
    assert_eq!(resumed.history, whole.history);
    for ((k1, a), (k2, b)) in resumed.best.design.iter().zip(&whole.best.design) {
        assert_eq!(k1, k2);
        assert_eq!(a.to_bits(), b.to_bits(), "{k1}");
    }
    assert_eq!(resumed.best.indices, whole.best.indices);

    // The same through the command line, for the Pareto front.
    let cp = dir.path().join("nsga2.json");
    let cp = cp.to_str().unwrap();
    let small = ["pareto", "--population", "8", "--json", "--quiet"];
    let whole = json(&hiirs(&[&small[..], &["--generations", "6"]].concat()));
    let part = json(&hiirs(
        &[&small[..], &["--generations", "3", "--checkpoint", cp]].concat(),
    ));
    assert_eq!(part["evaluations"], 8 * 4);
    let resumed = json(&hiirs(
        &[&small[..], &["--generations", "6", "--resume", cp]].concat(),
    ));
    assert_eq!(resumed["front"], whole["front"]);
    assert_eq!(resumed["hypervolume_history"], whole["hypervolume_history"]);
    assert_eq!(resumed["evaluations"], whole["evaluations"]);
}

fn pct(ours: f64, theirs: f64) -> f64 {
    100.0 * (1.0 - ours / theirs)
}

#[test]
fn the_paper_comparison_of_optimised_suspensions() {
    let kinds = [
        SuspensionKind::Ts,
        SuspensionKind::Arb,
        SuspensionKind::Hiirs,
    ];
    let mut best = Vec::new();
    eprintln!("case                  ours         paper");
    for objective in [
        Objective::RideComfort,
        Objective::RoadHolding,
        Objective::RollAcceleration,
    ] {
        let mut row = Vec::new();
        for kind in kinds {
            let r = run(kind, objective);
            let ours = objective.value(&r.best.indices);
            // Robust: the GA never ends worse than the initial design, and stays in bounds.
            assert!(
                ours <= objective.value(&r.initial.indices) * (1.0 + 1e-9),
                "{kind:?} {objective:?}"
            );
            for (v, (_, x)) in r.settings.variables.iter().zip(&r.best.design) {
                assert!((v.lower..=v.upper).contains(x), "{} = {x}", v.key);
            }
            let paper = paper_case(kind, objective).and_then(|p| p.best_value(objective.key()));
            eprintln!(
                "{:5} {:18} {:>10.4}   {:>10}   design {:?}",
                kind.label(),
                objective.key(),
                ours,
                paper.map(|p| format!("{p:.4}")).unwrap_or("—".into()),
                r.best.design
            );
            row.push(ours);
        }
        best.push(row);
    }
    let [ts, arb, hiirs] = [0, 1, 2];
    for (o, name, paper_ts, paper_arb) in [
        (0, "ride comfort J1", 22.58, 18.41),
        (1, "road holding J2", 19.46, 17.91),
    ] {
        eprintln!(
            "optimised HIIRS better than optimised TS / ARB in {name}: {:+.1} % / {:+.1} % (paper {paper_ts} % / {paper_arb} %)",
            pct(best[o][hiirs], best[o][ts]),
            pct(best[o][hiirs], best[o][arb]),
        );
    }
    eprintln!(
        "roll-optimised HIIRS vs ARB: {:.4} vs {:.4} rad/s², {:+.1} % (paper 0.168 vs 0.1705, +1.47 %)",
        best[2][hiirs],
        best[2][arb],
        pct(best[2][hiirs], best[2][arb])
    );
    // Robust: the anti-roll bar (at the top of its range) lowers the roll of the TS.
    assert!(best[2][arb] < best[2][ts]);
}

#[test]
fn the_pareto_front_is_non_dominated_and_its_extremes_are_the_best() {
    let settings = ParetoSettings {
        population: 40,
        generations: 40,
        ..ParetoSettings::default()
    };
    let report = pareto(&Config::default(), &settings, None).unwrap();
    let objectives = |i: &hiirs_spectra::Indices| {
        [
            i.ride_comfort,
            i.road_holding,
            -i.harvested_power, // maximised
        ]
    };
    let f: Vec<[f64; 3]> = report
        .front
        .iter()
        .map(|p| objectives(&p.indices))
        .collect();
    for (i, a) in f.iter().enumerate() {
        for (j, b) in f.iter().enumerate() {
            let dominates = (0..3).all(|k| a[k] <= b[k]) && (0..3).any(|k| a[k] < b[k]);
            assert!(!(i != j && dominates), "{i} dominates {j}: {a:?} {b:?}");
        }
    }
    for k in 0..3 {
        let x = f[report.extremes[k]][k];
        assert!(f.iter().all(|p| p[k] >= x), "extreme {k}");
    }
    assert!(report.hypervolume > 0.0 && report.hypervolume <= 1.0);
    assert_eq!(
        report.hypervolume_history.len(),
        settings.generations + 1,
        "one value per generation"
    );
    assert!(
        report.hypervolume_history.last().unwrap().hypervolume
            > report.hypervolume_history[0].hypervolume
    );
    eprintln!(
        "front: {} designs, normalised hypervolume {:.4}",
        report.front.len(),
        report.hypervolume
    );
    let names = ["X1 (best J1)", "X2 (best J2)", "X3 (best J3)"];
    for k in 0..3 {
        let p = report.extreme(k);
        let paper = &PAPER_TABLE8[k];
        eprintln!(
            "{}: {:?} J1 {:.4} (paper {}) J2 {:.1} (paper {}) J3 {:.2} (paper {})",
            names[k],
            p.design,
            p.indices.ride_comfort,
            paper[5].1,
            p.indices.road_holding,
            paper[6].1,
            p.indices.harvested_power,
            paper[7].1
        );
    }
    for c in &report.correlations {
        eprintln!(
            "{} vs {}: Spearman ρ {:+.3} → {} (paper: {})",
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
        );
    }
    // Robust on any front of these objectives: better comfort costs power.
    assert!(report.correlations[1].conflict);
    let [ride, road] = &report.ts_optima;
    let x3 = report.extreme(2);
    eprintln!(
        "X3 improvement over the optimised TS: J1 {:+.1} %, J2 {:+.1} % (paper +7.35 %, +11.25 %)",
        pct(x3.indices.ride_comfort, ride.indices.ride_comfort),
        pct(x3.indices.road_holding, road.indices.road_holding)
    );
}

#[test]
fn json_outputs_have_the_documented_structure() {
    let v = json(&hiirs(&[
        "optimize",
        "--suspension",
        "arb",
        "--objective",
        "ride_comfort",
        "--population",
        "8",
        "--generations",
        "3",
        "--json",
    ]));
    assert_eq!(v["suspension"], "arb");
    assert_eq!(v["objective"], "ride_comfort");
    assert_eq!(v["seed"], 2023);
    assert_eq!(v["evaluations"], 8 * 4);
    for part in ["initial", "best"] {
        let design = v[part]["design"].as_object().unwrap();
        assert_eq!(design.len(), 2);
        assert!(design["traditional.damping"].is_f64());
        assert!(design["anti_roll_bar.stiffness"].is_f64());
        for key in ["ride_comfort", "road_holding", "roll_acceleration"] {
            assert!(
                v[part]["indices"][key].as_f64().unwrap() > 0.0,
                "{part}.{key}"
            );
        }
    }
    assert_eq!(v["initial"]["design"]["traditional.damping"], 3800.0);
    assert_eq!(v["paper"]["design"]["anti_roll_bar.stiffness"], 47441.0);

    // Harvested power is maximised, reported positive.
    let v = json(&hiirs(&[
        "optimize",
        "--suspension",
        "hiirs",
        "--objective",
        "harvested_power",
        "--population",
        "8",
        "--generations",
        "2",
        "--json",
        "--log-space",
    ]));
    let best = v["best"]["indices"]["harvested_power"].as_f64().unwrap();
    assert!(best >= v["initial"]["indices"]["harvested_power"].as_f64().unwrap());
    assert_eq!(v["variables"][0]["log"], true, "R spans 2.8 decades");
    assert_eq!(v["variables"][1]["log"], false);

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("front");
    let v = json(&hiirs(&[
        "pareto",
        "--population",
        "8",
        "--generations",
        "2",
        "--seed",
        "5",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert_eq!(v["seed"], 5);
    assert_eq!(v["evaluations"], 8 * 3);
    let front = v["front"].as_array().unwrap();
    assert!(!front.is_empty());
    assert!(front[0]["design"]["hiirs.cylinder_bore"].is_f64());
    assert!(front[0]["indices"]["harvested_power"].as_f64().unwrap() > 0.0);
    for key in ["ride_comfort", "road_holding", "harvested_power"] {
        assert!(v["extremes"][key]["design"]["hiirs.motor_displacement"].is_f64());
    }
    assert!(v["hypervolume"].as_f64().unwrap() >= 0.0);
    for file in [
        "front.csv",
        "front.json",
        "extremes.csv",
        "pareto_3d.svg",
        "pareto_j1_j2.svg",
        "pareto_j1_j3.svg",
        "pareto_j2_j3.svg",
        "bounce_acceleration_psd.svg",
        "roll_acceleration_psd.svg",
        "tire_load_psd.svg",
        "power.csv",
        "power.svg",
        "hypervolume.csv",
        "hypervolume.svg",
    ] {
        assert!(Path::new(&out.join(file)).is_file(), "{file}");
    }
    let csv = std::fs::read_to_string(out.join("front.csv")).unwrap();
    assert!(csv.starts_with("hiirs.external_resistance,"), "{csv}");
    assert!(csv.lines().nth(1).unwrap().ends_with(",5"), "seed column");
}

#[test]
fn bad_input_exits_with_code_2_and_one_line() {
    fn with<'a>(extra: &[&'a str]) -> Vec<&'a str> {
        let opt = [
            "optimize",
            "--suspension",
            "ts",
            "--objective",
            "ride_comfort",
        ];
        [&opt[..], extra].concat()
    }
    assert_input_error(
        &["optimize", "--suspension", "ts", "--objective", "comfort"],
        "comfort",
    );
    assert_input_error(
        &with(&["--variables", "traditional.dampin"]),
        "traditional.damping",
    );
    assert_input_error(
        &with(&["--bounds", "traditional.damping=5000:1000"]),
        "lower bound",
    );
    assert_input_error(
        &with(&["--bounds", "hiirs.cylinder_bore=0.01:0.02"]),
        "not among the design variables",
    );
    assert_input_error(&with(&["--population", "3"]), "--population 3");
    assert_input_error(&with(&["--generations", "0"]), "--generations 0");
    assert_input_error(
        &[
            "optimize",
            "--suspension",
            "ts",
            "--objective",
            "harvested_power",
        ],
        "harvested_power",
    );
    assert_input_error(
        &with(&["--variables", "hiirs.pipe_diameter"]),
        "no default range",
    );
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.json");
    assert_input_error(
        &with(&["--resume", missing.to_str().unwrap()]),
        "no such file",
    );
    let corrupt = dir.path().join("corrupt.json");
    std::fs::write(&corrupt, "{ not json").unwrap();
    assert_input_error(
        &with(&["--resume", corrupt.to_str().unwrap()]),
        "corrupt.json",
    );
    // A checkpoint of one case refused by another: same shape, other objective; other shape.
    let cp = dir.path().join("ts.json");
    let cp = cp.to_str().unwrap();
    let o = hiirs(&with(&[
        "--population",
        "6",
        "--generations",
        "2",
        "--checkpoint",
        cp,
    ]));
    assert!(o.status.success(), "{}", stderr(&o));
    assert_input_error(
        &[
            "optimize",
            "--suspension",
            "ts",
            "--objective",
            "road_holding",
            "--population",
            "6",
            "--resume",
            cp,
        ],
        "another objective",
    );
    assert_input_error(
        &[
            "optimize",
            "--suspension",
            "hiirs",
            "--objective",
            "ride_comfort",
            "--population",
            "6",
            "--resume",
            cp,
        ],
        "checkpoint",
    );
    assert_input_error(
        &with(&["--population", "8", "--resume", cp]),
        "settings differ",
    );
    assert_input_error(&["pareto", "--population", "2"], "--population 2");
    assert_input_error(&["pareto", "--resume", cp], "checkpoint");
}

#[test]
fn a_failed_evaluation_names_the_design() {
    let o = hiirs(&[
        "optimize",
        "--suspension",
        "hiirs",
        "--objective",
        "ride_comfort",
        "--bounds",
        "hiirs.cylinder_bore=-0.05:0.05",
        "--population",
        "6",
        "--generations",
        "1",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("hiirs.cylinder_bore=-"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
}
