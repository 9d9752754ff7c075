//! Executor: checkpoint/resume bit-identity, thread-count determinism, mismatch refusal,
//! error reporting, observers and terminations.

use hiirs_optim::test_problems::{Rastrigin, Zdt1};
use hiirs_optim::{
    Bounds, Evaluation, Executor, GaSettings, GenerationSummary, GeneticAlgorithm, HistoryRecorder,
    Individual, Nsga2, Nsga2Settings, OptimError, Problem, RunResult, Termination,
    TerminationReason,
};
use std::time::Duration;

fn nsga2(population: usize) -> Nsga2 {
    Nsga2::new(Nsga2Settings {
        population_size: population,
        ..Default::default()
    })
    .unwrap()
}

fn ga() -> GeneticAlgorithm {
    GeneticAlgorithm::new(GaSettings {
        population_size: 30,
        elites: 3,
        ..Default::default()
    })
    .unwrap()
}

fn bits(pop: &[Individual]) -> Vec<Vec<u64>> {
    pop.iter()
        .map(|i| {
            i.x.iter()
                .chain(&i.objectives)
                .chain(&i.constraints)
                .map(|v| v.to_bits())
                .collect()
        })
        .collect()
}

fn assert_bit_identical(a: &RunResult, b: &RunResult) {
    assert_eq!(bits(&a.population), bits(&b.population));
    assert_eq!(bits(&a.best), bits(&b.best));
    assert_eq!(a.generations, b.generations);
    assert_eq!(a.evaluations, b.evaluations);
    assert_eq!(a.history, b.history);
}

#[test]
fn nsga2_resume_is_bit_identical_to_an_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let problem = Zdt1::new(30);
    let full = Executor::new(&problem, nsga2(40), 123)
        .termination(Termination::MaxGenerations(60))
        .checkpoint(dir.path().join("full.json"))
        .run()
        .unwrap();
    let path = dir.path().join("part.json");
    let part = Executor::new(&problem, nsga2(40), 123)
        .termination(Termination::MaxGenerations(23))
        .checkpoint(&path)
        .run()
        .unwrap();
    assert_eq!(part.generations, 23);
    let resumed = Executor::resume(&problem, nsga2(40), &path)
        .unwrap()
        .termination(Termination::MaxGenerations(60))
        .run()
        .unwrap();
    assert_bit_identical(&full, &resumed);
    // The final checkpoints agree too (apart from wall time).
    let a: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("full.json")).unwrap())
            .unwrap();
    let b: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for key in [
        "state",
        "rng",
        "generation",
        "evaluations",
        "history",
        "seed",
    ] {
        assert_eq!(a[key], b[key], "checkpoint field {key} differs");
    }
    // No temporary file is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn ga_resume_twice_is_bit_identical() {
    let dir = tempfile::tempdir().unwrap();
    let problem = Rastrigin::new(4);
    let full = Executor::new(&problem, ga(), 9)
        .termination(Termination::MaxGenerations(40))
        .run()
        .unwrap();
    let path = dir.path().join("ga.json");
    Executor::new(&problem, ga(), 9)
        .termination(Termination::MaxGenerations(10))
        .checkpoint(&path)
        .run()
        .unwrap();
    Executor::resume(&problem, ga(), &path)
        .unwrap()
        .termination(Termination::MaxGenerations(25))
        .run()
        .unwrap();
    let resumed = Executor::resume(&problem, ga(), &path)
        .unwrap()
        .termination(Termination::MaxGenerations(40))
        .run()
        .unwrap();
    assert_bit_identical(&full, &resumed);
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let problem = Zdt1::new(30);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                Executor::new(&problem, nsga2(50), 77)
                    .termination(Termination::MaxGenerations(40))
                    .run()
                    .unwrap()
            })
    };
    let one = run(1);
    let two = run(2);
    assert_bit_identical(&one, &two);
    let ga_run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                Executor::new(&Rastrigin::new(3), ga(), 5)
                    .termination(Termination::MaxGenerations(30))
                    .run()
                    .unwrap()
            })
    };
    assert_bit_identical(&ga_run(1), &ga_run(2));
    // A different seed gives a different run.
    let other = Executor::new(&problem, nsga2(50), 78)
        .termination(Termination::MaxGenerations(40))
        .run()
        .unwrap();
    assert_ne!(bits(&one.population), bits(&other.population));
}

#[test]
fn resume_refuses_mismatched_problem_or_settings() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cp.json");
    let problem = Zdt1::new(10);
    Executor::new(&problem, nsga2(20), 1)
        .termination(Termination::MaxGenerations(2))
        .checkpoint(&path)
        .run()
        .unwrap();
    fn mismatch<P: Problem>(r: Result<Executor<'_, P, Nsga2>, OptimError>) -> String {
        match r {
            Err(OptimError::CheckpointMismatch(msg)) => msg,
            Err(e) => panic!("wrong error {e}"),
            Ok(_) => panic!("mismatch accepted"),
        }
    }
    let msg = mismatch(Executor::resume(&Zdt1::new(12), nsga2(20), &path));
    assert!(msg.contains("number of variables"), "{msg}");
    let msg = mismatch(Executor::resume(&problem, nsga2(22), &path));
    assert!(msg.contains("settings"), "{msg}");
    let msg = match Executor::resume(&Rastrigin::new(10), ga(), &path) {
        Err(OptimError::CheckpointMismatch(m)) => m,
        _ => panic!("GA accepted an NSGA-II checkpoint"),
    };
    assert!(msg.contains("algorithm"), "{msg}");
    // Bounds are compared too.
    struct Shifted;
    impl Problem for Shifted {
        type Error = std::convert::Infallible;
        fn bounds(&self) -> Bounds {
            let mut upper = vec![1.0; 10];
            upper[3] = 2.0;
            Bounds::new(vec![0.0; 10], upper).unwrap()
        }
        fn num_objectives(&self) -> usize {
            2
        }
        fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Self::Error> {
            Ok(Evaluation::unconstrained(vec![x[0], x[1]]))
        }
    }
    let msg = mismatch(Executor::resume(&Shifted, nsga2(20), &path));
    assert!(msg.contains("upper bound of variable 3"), "{msg}");
    // Missing and corrupt files are errors, not panics.
    assert!(matches!(
        Executor::resume(&problem, nsga2(20), dir.path().join("missing.json")),
        Err(OptimError::CheckpointIo { .. })
    ));
    std::fs::write(dir.path().join("bad.json"), "{ not json").unwrap();
    assert!(matches!(
        Executor::resume(&problem, nsga2(20), dir.path().join("bad.json")),
        Err(OptimError::CheckpointFormat { .. })
    ));
}

#[derive(Debug)]
struct Failure;
impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "solver diverged")
    }
}
impl std::error::Error for Failure {}

/// Fails for x0 > 0.95; returns NaN for x1 > 0.999 when `nan` is set.
struct Fragile {
    nan: bool,
}
impl Problem for Fragile {
    type Error = Failure;
    fn bounds(&self) -> Bounds {
        Bounds::uniform(2, 0.0, 1.0).unwrap()
    }
    fn num_objectives(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Failure> {
        if self.nan {
            return Ok(Evaluation::unconstrained(vec![if x[1] > 0.5 {
                f64::NAN
            } else {
                0.0
            }]));
        }
        if x[0] > 0.95 {
            return Err(Failure);
        }
        Ok(Evaluation::unconstrained(vec![-x[0]]))
    }
}

#[test]
fn a_failed_evaluation_is_reported_with_its_design() {
    let err = Executor::new(&Fragile { nan: false }, ga(), 3)
        .termination(Termination::MaxGenerations(200))
        .run()
        .unwrap_err();
    match &err {
        OptimError::EvaluationFailed { design, source } => {
            assert!(design[0] > 0.95, "{design:?}");
            assert_eq!(source.to_string(), "solver diverged");
        }
        e => panic!("wrong error {e}"),
    }
    assert!(err.to_string().contains("solver diverged"));
    let err = Executor::new(&Fragile { nan: true }, ga(), 3)
        .run()
        .unwrap_err();
    match err {
        OptimError::InvalidEvaluation { design, reason } => {
            assert!(design[1] > 0.5);
            assert!(reason.contains("non-finite"), "{reason}");
        }
        e => panic!("wrong error {e}"),
    }
}

#[test]
fn observers_see_every_generation() {
    let problem = Zdt1::new(10);
    let mut recorder = HistoryRecorder::new();
    let mut seen = Vec::new();
    let mut closure = |s: &GenerationSummary, pop: &[Individual]| {
        assert_eq!(pop.len(), 20);
        seen.push((s.generation, s.evaluations));
    };
    let r = Executor::new(&problem, nsga2(20), 4)
        .termination(Termination::MaxGenerations(5))
        .observer(&mut recorder)
        .observer(&mut closure)
        .run()
        .unwrap();
    assert_eq!(seen, (0..=5).map(|g| (g, 20 * (g + 1))).collect::<Vec<_>>());
    assert_eq!(recorder.history, r.history);
    // NSGA-II reports a non-decreasing hypervolume of its elitist front (fixed reference).
    let hv: Vec<f64> = r.history.iter().map(|h| h.hypervolume.unwrap()).collect();
    assert!(hv.windows(2).all(|w| w[1] >= w[0] - 1e-12), "{hv:?}");
}

#[test]
fn terminations() {
    let problem = Rastrigin::new(2);
    let r = Executor::new(&problem, ga(), 1)
        .termination(Termination::MaxEvaluations(100))
        .run()
        .unwrap();
    assert_eq!(r.reason, TerminationReason::MaxEvaluations);
    assert_eq!(r.evaluations, 120); // 30 initial + 3 generations of 30
    let r = Executor::new(&problem, ga(), 1)
        .termination(Termination::WallTime(Duration::ZERO))
        .run()
        .unwrap();
    assert_eq!((r.reason, r.generations), (TerminationReason::WallTime, 0));
    let r = Executor::new(&problem, ga(), 1)
        .termination(Termination::MaxGenerations(100_000).or(Termination::Stall {
            generations: 20,
            tolerance: 1e-9,
        }))
        .run()
        .unwrap();
    assert_eq!(r.reason, TerminationReason::Stall);
    assert!(r.generations < 100_000);
    let h = &r.history;
    let best_before = h[..h.len() - 20]
        .iter()
        .filter_map(|s| s.progress)
        .fold(f64::INFINITY, f64::min);
    assert!(h[h.len() - 20..]
        .iter()
        .all(|s| s.progress.unwrap() >= best_before - 1e-9));
    assert!(Executor::new(&problem, ga(), 1)
        .termination(Termination::Stall {
            generations: 0,
            tolerance: 0.0
        })
        .run()
        .is_err());
}

#[test]
fn bad_bounds_are_errors() {
    assert!(Bounds::new(vec![], vec![]).is_err());
    assert!(Bounds::new(vec![0.0], vec![1.0, 2.0]).is_err());
    assert!(Bounds::new(vec![1.0], vec![0.0]).is_err());
    assert!(Bounds::new(vec![f64::NEG_INFINITY], vec![0.0]).is_err());
    let fixed = Bounds::new(vec![0.5, 0.0], vec![0.5, 1.0]).unwrap();
    assert!(fixed.contains(&[0.5, 0.3]));
}

/// Operators keep designs inside the bounds, including fixed variables.
#[test]
fn operators_respect_bounds() {
    use hiirs_optim::operators::{PolynomialMutation, SimulatedBinaryCrossover};
    use rand::SeedableRng;
    let bounds = Bounds::new(vec![0.0, -1.0, 2.0], vec![1.0, 1.0, 2.0]).unwrap();
    let mut rng = hiirs_optim::OptimRng::seed_from_u64(0);
    let sbx = SimulatedBinaryCrossover {
        probability: 1.0,
        distribution_index: 2.0,
        variable_probability: 1.0,
    };
    let pm = PolynomialMutation {
        distribution_index: 1.0,
        variable_probability: Some(1.0),
    };
    for _ in 0..10_000 {
        let (mut a, mut b) = sbx.cross(&[0.0, 0.9, 2.0], &[1.0, -1.0, 2.0], &bounds, &mut rng);
        pm.mutate(&mut a, &bounds, &mut rng);
        pm.mutate(&mut b, &bounds, &mut rng);
        assert!(bounds.contains(&a) && bounds.contains(&b), "{a:?} {b:?}");
    }
    // Identical parents give identical children under crossover alone.
    let (a, b) = sbx.cross(&[0.3, 0.2, 2.0], &[0.3, 0.2, 2.0], &bounds, &mut rng);
    assert_eq!(a, vec![0.3, 0.2, 2.0]);
    assert_eq!(b, a);
}
