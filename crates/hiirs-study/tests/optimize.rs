//! The GA (`optimize`) and NSGA-II (`pareto`) of the study: the GA against independent
//! searches (Brent in 1-D, a grid plus a compass polish in 2-D and 3-D), bit-identical resume,
//! docs/model.md §7's TS/ARB numbers, the paper's comparisons and the front's invariants.

use hiirs_config::Config;
use hiirs_optim::minimize_scalar;
use hiirs_study::front::{self, Extreme, ParetoSettings, PAPER_TABLE8};
use hiirs_study::optimize::{
    self, default_variables, paper_case, OptimizeReport, OptimizeSettings,
};
use hiirs_study::problem::DesignProblem;
use hiirs_study::reproduce::search::polish;
use hiirs_study::{Index, Silent, SuspensionKind};

fn run(kind: SuspensionKind, objective: Index) -> OptimizeReport {
    optimize::run(
        &Config::default(),
        &OptimizeSettings::paper(kind, objective),
        &Silent,
    )
    .unwrap()
}

/// The problem of one suspension and objective on the paper's variables.
fn problem(kind: SuspensionKind, objective: Index) -> DesignProblem {
    DesignProblem::new(
        &Config::default(),
        kind,
        default_variables(kind),
        vec![objective],
    )
    .unwrap()
}

/// The objective (minimised form) of a design given as values in variable order.
fn objective_at(p: &DesignProblem, objective: Index, x: &[f64]) -> f64 {
    let design: Vec<(String, f64)> = p
        .variables()
        .iter()
        .zip(x)
        .map(|(v, &x)| (v.key.clone(), x))
        .collect();
    match p.indices(&design) {
        Ok(i) => objective.minimised(&i),
        Err(_) => f64::INFINITY,
    }
}

/// A second, independent optimiser: Brent on one variable; on more, the best point of a
/// uniform grid (`n` per axis, in unit coordinates) polished by a compass search.
fn second_method(kind: SuspensionKind, objective: Index, n: usize) -> f64 {
    let p = problem(kind, objective);
    let vars = p.variables().to_vec();
    if vars.len() == 1 {
        let v = &vars[0];
        return minimize_scalar(
            |x| objective_at(&p, objective, &[x]),
            v.lower,
            v.upper,
            1e-4,
        )
        .unwrap()
        .fx;
    }
    let mut best = (f64::INFINITY, Vec::new());
    let total = n.pow(vars.len() as u32);
    for i in 0..total {
        let x: Vec<f64> = vars
            .iter()
            .enumerate()
            .map(|(d, v)| {
                let k = (i / n.pow(d as u32)) % n;
                v.value_at_unit((k as f64 + 0.5) / n as f64)
            })
            .collect();
        let f = objective_at(&p, objective, &x);
        if f < best.0 {
            best = (f, x);
        }
    }
    polish(
        &vars,
        |x| objective_at(&p, objective, x),
        &best.1,
        0.5 / n as f64,
        1e-4,
    )
    .value
}

#[test]
fn ga_finds_the_ts_ride_optimum_of_a_bounded_1d_search() {
    let problem = problem(SuspensionKind::Ts, Index::RideComfort);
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
    let report = run(SuspensionKind::Ts, Index::RideComfort);
    let ga = report.best.design[0].1;
    eprintln!(
        "TS J1 optimum: GA C_e {ga:.1} (J1 {:.5}), Brent C_e {:.1} (J1 {:.5}); docs/model.md §7 2428, paper 2438",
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
        ..OptimizeSettings::paper(SuspensionKind::Hiirs, Index::RideComfort)
    };
    let whole = optimize::run(
        &config,
        &OptimizeSettings {
            generations: 10,
            ..base.clone()
        },
        &Silent,
    )
    .unwrap();
    let first = optimize::run(
        &config,
        &OptimizeSettings {
            generations: 5,
            checkpoint: Some(path.clone()),
            ..base.clone()
        },
        &Silent,
    )
    .unwrap();
    assert_eq!(first.generations, 5);
    let resumed = optimize::run(
        &config,
        &OptimizeSettings {
            generations: 10,
            seed: 999, // ignored: the checkpoint's seed is used
            resume: Some(path.clone()),
            ..base.clone()
        },
        &Silent,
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
}

fn pct(ours: f64, theirs: f64) -> f64 {
    100.0 * (1.0 - ours / theirs)
}

/// The nine single-objective optimisations of §5.1. Asserted: the GA stays in bounds, ends no
/// worse than the initial design and reaches the optimum of an independent search (Brent for
/// the TS; a grid and a compass polish for ARB and HIIRS) to within 1 %; the TS/ARB optima are
/// within docs/model.md §7's stated 3 % of the paper; and the direction of each of the paper's
/// comparisons (HIIRS vs TS/ARB in J1, J2; HIIRS vs ARB in roll) is the same for the GA's
/// optima as for the independent search's.
#[test]
fn the_paper_comparison_of_optimised_suspensions() {
    let kinds = [
        SuspensionKind::Ts,
        SuspensionKind::Arb,
        SuspensionKind::Hiirs,
    ];
    let objectives = [
        Index::RideComfort,
        Index::RoadHolding,
        Index::RollAcceleration,
    ];
    let mut best = Vec::new();
    let mut reference = Vec::new();
    eprintln!("case                  ours      second    paper");
    for objective in objectives {
        let mut row = Vec::new();
        let mut ref_row = Vec::new();
        for kind in kinds {
            let r = run(kind, objective);
            let ours = objective.value(&r.best.indices);
            assert!(
                ours <= objective.value(&r.initial.indices) * (1.0 + 1e-9),
                "{kind:?} {objective:?}"
            );
            for (v, (_, x)) in r.settings.variables.iter().zip(&r.best.design) {
                assert!((v.lower..=v.upper).contains(x), "{} = {x}", v.key);
            }
            let second = second_method(kind, objective, 7);
            let paper = paper_case(kind, objective).and_then(|p| p.best_value(objective.key()));
            eprintln!(
                "{:5} {:18} {:>9.4} {:>9.4}   {:>9}   design {:?}",
                kind.label(),
                objective.key(),
                ours,
                second,
                paper.map(|p| format!("{p:.4}")).unwrap_or("—".into()),
                r.best.design
            );
            // The GA reaches the independent optimum (it may beat it: the polish is local).
            assert!(
                ours <= second * 1.01,
                "{kind:?} {objective:?}: GA {ours} vs second method {second}"
            );
            // docs/model.md §7: TS and ARB reproduce the paper to 2–3 % (its ARB road-holding
            // optimum lies outside its own k_a range, and roll is not tabulated).
            if kind != SuspensionKind::Hiirs && objective != Index::RollAcceleration {
                let skip = kind == SuspensionKind::Arb && objective == Index::RoadHolding;
                if let (Some(p), false) = (paper, skip) {
                    assert!(
                        (ours - p).abs() / p < 0.03,
                        "{kind:?} {objective:?}: {ours} vs paper {p}"
                    );
                }
            }
            row.push(ours);
            ref_row.push(second);
        }
        best.push(row);
        reference.push(ref_row);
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
        for other in [ts, arb] {
            assert_eq!(
                best[o][hiirs] < best[o][other],
                reference[o][hiirs] < reference[o][other],
                "{name}: direction of HIIRS vs {other} differs between the GA and the second method"
            );
        }
    }
    eprintln!(
        "roll-optimised HIIRS vs ARB: {:.4} vs {:.4} rad/s², {:+.1} % (paper 0.168 vs 0.1705, +1.47 %)",
        best[2][hiirs],
        best[2][arb],
        pct(best[2][hiirs], best[2][arb])
    );
    assert_eq!(
        best[2][hiirs] < best[2][arb],
        reference[2][hiirs] < reference[2][arb]
    );
    // The anti-roll bar (at the top of its range) lowers the roll of the TS.
    assert!(best[2][arb] < best[2][ts]);
}

#[test]
fn the_pareto_front_is_non_dominated_and_its_extremes_are_the_best() {
    let settings = ParetoSettings {
        population: 40,
        generations: 40,
        ..ParetoSettings::default()
    };
    let report = front::run(&Config::default(), &settings, &Silent).unwrap();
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
    for (k, which) in Extreme::ALL.into_iter().enumerate() {
        let p = report.extreme(which);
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
            "{} vs {}: Spearman ρ {:?} → {:?} (paper: {})",
            c.a.key(),
            c.b.key(),
            c.spearman,
            c.conflict,
            if c.a == Index::RoadHolding {
                "no conflict"
            } else {
                "conflict"
            }
        );
    }
    // Robust on any front of these objectives: better comfort costs power. In the one
    // convention (J3 as power, both as reported) that is ρ(J1, J3) > 0: lower J1, lower power.
    assert_eq!(report.correlations[1].conflict, Some(true));
    assert!(report.correlations[1].spearman.unwrap() > 0.0);
    let [ride, road] = &report.ts_optima;
    let x3 = report.extreme(Extreme::MostPower);
    eprintln!(
        "X3 improvement over the optimised TS: J1 {:+.1} %, J2 {:+.1} % (paper +7.35 %, +11.25 %)",
        pct(x3.indices.ride_comfort, ride.indices.ride_comfort),
        pct(x3.indices.road_holding, road.indices.road_holding)
    );
}
