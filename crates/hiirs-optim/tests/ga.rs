//! The real-coded GA on functions with known optima.

use hiirs_optim::operators::{PolynomialMutation, SimulatedBinaryCrossover};
use hiirs_optim::test_problems::{ConstrainedSphere, Rastrigin, Rosenbrock};
use hiirs_optim::{
    minimize_scalar, Bounds, Evaluation, Executor, GaSettings, GeneticAlgorithm, Problem,
    Termination,
};
use std::convert::Infallible;

fn run_ga<P: Problem>(
    problem: &P,
    settings: GaSettings,
    generations: usize,
    seed: u64,
) -> (Vec<f64>, f64) {
    let ga = GeneticAlgorithm::new(settings).unwrap();
    let r = Executor::new(problem, ga, seed)
        .termination(Termination::MaxGenerations(generations))
        .run()
        .unwrap();
    (r.best[0].x.clone(), r.best[0].objectives[0])
}

/// Budget: population 100, 2 elites, 500 generations (50,100 evaluations), default operators
/// (SBX eta 20, PM eta 20, p_m = 1/d). Threshold: f < 1e-3 (f* = 0) for d = 2..5, 3 seeds each.
#[test]
fn ga_reaches_rastrigin_optimum_d2_to_d5() {
    for d in 2..=5 {
        for seed in 0..3 {
            let (x, f) = run_ga(&Rastrigin::new(d), GaSettings::default(), 500, seed);
            assert!(f < 1e-3, "Rastrigin d={d} seed={seed}: f={f:e} at {x:?}");
            assert!(x.iter().all(|v| v.abs() < 1e-2), "{x:?}");
        }
    }
}

/// Budget: population 100, 50 elites, 2000 generations (200,100 evaluations), SBX on every
/// variable (eta 20), PM eta 100. Thresholds (f* = 0 at (1,…,1), domain [-2.048, 2.048]^d):
/// d=2: f < 1e-6, d=3: f < 1e-2, d=4: f < 0.2 (the GA creeps slowly along the curved valley in
/// 4-D), 3 seeds each.
#[test]
fn ga_approaches_rosenbrock_optimum_d2_to_d4() {
    let settings = GaSettings {
        population_size: 100,
        elites: 50,
        crossover: SimulatedBinaryCrossover {
            variable_probability: 1.0,
            ..Default::default()
        },
        mutation: PolynomialMutation {
            distribution_index: 100.0,
            variable_probability: None,
        },
    };
    for (d, threshold) in [(2, 1e-6), (3, 1e-2), (4, 0.2)] {
        for seed in 0..3 {
            let (x, f) = run_ga(&Rosenbrock::new(d), settings.clone(), 2000, seed);
            assert!(
                f < threshold,
                "Rosenbrock d={d} seed={seed}: f={f:e} at {x:?}"
            );
        }
    }
}

/// A smooth, strictly convex 1-D function: f(x) = x⁴ − 3x + exp(−x) on [−2, 3].
struct Smooth1d;

fn smooth(x: f64) -> f64 {
    x.powi(4) - 3.0 * x + (-x).exp()
}

impl Problem for Smooth1d {
    type Error = Infallible;
    fn bounds(&self) -> Bounds {
        Bounds::new(vec![-2.0], vec![3.0]).unwrap()
    }
    fn num_objectives(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Infallible> {
        Ok(Evaluation::unconstrained(vec![smooth(x[0])]))
    }
}

/// Budget: population 40, 100 generations. The GA's minimiser matches Brent's to 0.5 %.
#[test]
fn ga_matches_brent_on_a_smooth_1d_function() {
    let brent = minimize_scalar(smooth, -2.0, 3.0, 1e-10).unwrap();
    assert!(brent.converged);
    let settings = GaSettings {
        population_size: 40,
        ..Default::default()
    };
    let (x, f) = run_ga(&Smooth1d, settings, 100, 11);
    let rel = (x[0] - brent.x).abs() / brent.x.abs();
    assert!(
        rel < 0.005,
        "GA x={} Brent x={} (rel {rel:e})",
        x[0],
        brent.x
    );
    assert!(f >= brent.fx - 1e-12, "GA f={f} below Brent's {}", brent.fx);
}

/// Deb's feasibility rules drive the GA to the constrained optimum of
/// min Σx² s.t. Σx ≥ 1 in 3-D: x = 1/3, f* = 1/3. Budget: population 60, 300 generations.
#[test]
fn ga_finds_constrained_optimum_on_the_boundary() {
    let (x, f) = run_ga(
        &ConstrainedSphere::new(3),
        GaSettings {
            population_size: 60,
            ..Default::default()
        },
        300,
        5,
    );
    let g = 1.0 - x.iter().sum::<f64>();
    assert!(g <= 0.0, "best is infeasible: g={g}");
    assert!((f - 1.0 / 3.0).abs() < 1e-3, "f={f} x={x:?}");
}

#[test]
fn ga_rejects_bad_settings_and_multiobjective_problems() {
    assert!(GeneticAlgorithm::new(GaSettings {
        population_size: 0,
        ..Default::default()
    })
    .is_err());
    assert!(GeneticAlgorithm::new(GaSettings {
        population_size: 1,
        ..Default::default()
    })
    .is_err());
    assert!(GeneticAlgorithm::new(GaSettings {
        elites: 200,
        ..Default::default()
    })
    .is_err());
    let bad_sbx = GaSettings {
        crossover: SimulatedBinaryCrossover {
            probability: 1.5,
            ..Default::default()
        },
        ..Default::default()
    };
    assert!(GeneticAlgorithm::new(bad_sbx).is_err());
    let bad_pm = GaSettings {
        mutation: PolynomialMutation {
            distribution_index: -1.0,
            variable_probability: None,
        },
        ..Default::default()
    };
    assert!(GeneticAlgorithm::new(bad_pm).is_err());
    let ga = GeneticAlgorithm::new(GaSettings::default()).unwrap();
    let err = Executor::new(&hiirs_optim::test_problems::Zdt1::new(5), ga, 0)
        .run()
        .unwrap_err();
    assert!(err.to_string().contains("one objective"), "{err}");
}

/// Odd population sizes work and keep their size.
#[test]
fn ga_odd_population() {
    let ga = GeneticAlgorithm::new(GaSettings {
        population_size: 7,
        elites: 1,
        ..Default::default()
    })
    .unwrap();
    let r = Executor::new(&Rastrigin::new(2), ga, 3)
        .termination(Termination::MaxGenerations(5))
        .run()
        .unwrap();
    assert_eq!(r.population.len(), 7);
    assert_eq!(r.evaluations, 7 * 6);
}
