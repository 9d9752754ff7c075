//! NSGA-II against analytic Pareto fronts (budgets and thresholds stated per test).

use hiirs_optim::indicators::{hypervolume, igd};
use hiirs_optim::test_problems::{Bnh, Dtlz2, Zdt1, Zdt2, Zdt3};
use hiirs_optim::{Executor, Nsga2, Nsga2Settings, Problem, RunResult, Termination};

fn run_nsga2<P: Problem>(
    problem: &P,
    population: usize,
    generations: usize,
    seed: u64,
) -> RunResult {
    let algorithm = Nsga2::new(Nsga2Settings {
        population_size: population,
        ..Default::default()
    })
    .unwrap();
    Executor::new(problem, algorithm, seed)
        .termination(Termination::MaxGenerations(generations))
        .run()
        .unwrap()
}

fn objectives(r: &RunResult) -> Vec<Vec<f64>> {
    r.best.iter().map(|i| i.objectives.clone()).collect()
}

/// Checks IGD and the hypervolume ratio against the dense analytic front (10,001 samples),
/// with the reference point (1.1, 1.1).
fn check_zdt(
    name: &str,
    front: Vec<Vec<f64>>,
    true_front: &[Vec<f64>],
    max_igd: f64,
    min_hv_ratio: f64,
) {
    let reference = [1.1, 1.1];
    let hv = hypervolume(&front, &reference).unwrap();
    let hv_true = hypervolume(true_front, &reference).unwrap();
    let igd_value = igd(&front, true_front).unwrap();
    eprintln!(
        "{name}: IGD {igd_value:.5}, HV {hv:.5} / {hv_true:.5} = {:.5}",
        hv / hv_true
    );
    assert!(igd_value < max_igd, "{name}: IGD {igd_value} >= {max_igd}");
    assert!(
        hv / hv_true > min_hv_ratio,
        "{name}: HV ratio {} <= {min_hv_ratio}",
        hv / hv_true
    );
}

#[test]
fn dense_zdt_fronts_match_closed_form_hypervolume() {
    // ZDT1 with reference (1,1): ∫ √f1 = 2/3; ZDT2: ∫ f1² = 1/3.
    let hv1 = hypervolume(&Zdt1::new(30).pareto_front(100_001), &[1.0, 1.0]).unwrap();
    assert!((hv1 - 2.0 / 3.0).abs() < 1e-4, "{hv1}");
    let hv2 = hypervolume(&Zdt2::new(30).pareto_front(100_001), &[1.0, 1.0]).unwrap();
    assert!((hv2 - 1.0 / 3.0).abs() < 1e-4, "{hv2}");
}

/// ZDT1, 30 variables. Budget: population 100, 300 generations (30,100 evaluations), seeds 1–2.
/// Thresholds: IGD < 0.01, HV(ref 1.1,1.1) within 1 % of the analytic front's.
#[test]
fn nsga2_zdt1() {
    let p = Zdt1::new(30);
    let true_front = p.pareto_front(10_001);
    for seed in 1..=2 {
        let r = run_nsga2(&p, 100, 300, seed);
        assert_eq!(r.best.len(), 100);
        check_zdt("ZDT1", objectives(&r), &true_front, 0.01, 0.99);
    }
}

/// ZDT2, 30 variables. Budget: population 200, 300 generations (60,200 evaluations), seeds 1–2.
/// With 100 points even an ideal spread loses about 1 % of the HV on this concave front, so
/// the population is 200. Thresholds: IGD < 0.01, HV within 1 % of the analytic front's.
#[test]
fn nsga2_zdt2() {
    let p = Zdt2::new(30);
    let true_front = p.pareto_front(10_001);
    for seed in 1..=2 {
        let r = run_nsga2(&p, 200, 300, seed);
        check_zdt("ZDT2", objectives(&r), &true_front, 0.01, 0.99);
    }
}

/// ZDT3, 30 variables (disconnected front). Budget: population 100, 300 generations, seeds
/// 1–2. Thresholds: IGD < 0.01, HV within 1 % of the analytic front's.
#[test]
fn nsga2_zdt3() {
    let p = Zdt3::new(30);
    let true_front = p.pareto_front(10_001);
    for seed in 1..=2 {
        let r = run_nsga2(&p, 100, 300, seed);
        check_zdt("ZDT3", objectives(&r), &true_front, 0.01, 0.99);
    }
}

/// DTLZ2, 3 objectives, 12 variables. Budget: population 100, 300 generations, seed 1.
/// Thresholds: median distance of the points from the unit sphere below 0.01 and maximum
/// below 0.1 (convergence: with 100 points in 3-D few points dominate each other, so
/// NSGA-II's pressure towards the front is weak and it levels off near 0.005); IGD < 0.09 against a
/// 5,050-point lattice of the front; HV(ref 1.1³) ≥ 86 % of the analytic 1.331 − π/6. With
/// only 100 points in 3-D the HV gap is a discretisation loss, not a convergence failure: a
/// uniform 105-point lattice of the exact front itself reaches only about 90 %, and NSGA-II's
/// crowding spreads points less evenly than a lattice in 3-D.
#[test]
fn nsga2_dtlz2() {
    let p = Dtlz2::new(12, 3);
    let r = run_nsga2(&p, 100, 300, 1);
    let front = objectives(&r);
    let mut off: Vec<f64> = front
        .iter()
        .map(|f| (f.iter().map(|v| v * v).sum::<f64>().sqrt() - 1.0).abs())
        .collect();
    off.sort_by(f64::total_cmp);
    let within_1pct = off.iter().filter(|&&d| d < 0.01).count();
    eprintln!(
        "DTLZ2: |norm-1| median {:.2e}, max {:.2e}, {within_1pct} of {} within 1 %",
        off[off.len() / 2],
        off[off.len() - 1],
        off.len()
    );
    assert!(
        off[off.len() / 2] < 0.01,
        "median distance {}",
        off[off.len() / 2]
    );
    assert!(
        off[off.len() - 1] < 0.1,
        "max distance {}",
        off[off.len() - 1]
    );
    let reference = [1.1, 1.1, 1.1];
    let analytic = p.analytic_hypervolume(&reference).unwrap();
    let hv = hypervolume(&front, &reference).unwrap();
    let lattice_hv = hypervolume(&p.pareto_front(100), &reference).unwrap();
    let igd_value = igd(&front, &p.pareto_front(5_000)).unwrap();
    eprintln!(
        "DTLZ2: IGD {igd_value:.5}, HV {hv:.5}, analytic {analytic:.5} (ratio {:.4}), 105-point lattice {lattice_hv:.5}",
        hv / analytic
    );
    assert!(igd_value < 0.09, "IGD {igd_value}");
    assert!(hv / analytic > 0.86, "HV ratio {}", hv / analytic);
}

/// BNH (two constraints). Budget: population 100, 150 generations. Every final point is
/// feasible and the front is close to the analytic one (x1 = x2 ∈ [0,3], then x2 = 3,
/// x1 ∈ [3,5]): IGD < 1.0 on objectives of range about 140 × 50.
#[test]
fn nsga2_bnh_constrained() {
    let p = Bnh::new();
    let r = run_nsga2(&p, 100, 150, 4);
    // The checks below quantify over the result: it must not be empty.
    assert_eq!(r.population.len(), 100);
    assert!(r.best.len() >= 50, "{} points on the front", r.best.len());
    assert!(r.best.iter().all(|i| i.is_feasible()));
    assert!(r.population.iter().all(|i| i.is_feasible()));
    let mut true_front = Vec::new();
    for k in 0..=300 {
        let t = 3.0 * k as f64 / 300.0;
        true_front.push(vec![8.0 * t * t, 2.0 * (t - 5.0).powi(2)]);
        let x1 = 3.0 + 2.0 * k as f64 / 300.0;
        true_front.push(vec![4.0 * x1 * x1 + 36.0, (x1 - 5.0).powi(2) + 4.0]);
    }
    let v = igd(&objectives(&r), &true_front).unwrap();
    eprintln!("BNH: IGD {v:.4}");
    assert!(v < 1.0, "IGD {v}");
}

/// A problem whose feasible region is a small corner: the initial population is almost all
/// infeasible, and constrained domination must drive the search into the feasible region.
struct NarrowFeasible;

impl Problem for NarrowFeasible {
    type Error = std::convert::Infallible;
    fn bounds(&self) -> hiirs_optim::Bounds {
        hiirs_optim::Bounds::uniform(2, 0.0, 1.0).unwrap()
    }
    fn num_objectives(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64]) -> Result<hiirs_optim::Evaluation, Self::Error> {
        // Feasible only when x0 + x1 >= 1.9; objectives reward small x.
        Ok(hiirs_optim::Evaluation::constrained(
            vec![x[0], x[1]],
            vec![1.9 - x[0] - x[1]],
        ))
    }
}

#[test]
fn nsga2_constrained_domination_reaches_feasibility() {
    let r = run_nsga2(&NarrowFeasible, 40, 60, 2);
    let first = &r.history[0];
    assert!(
        first.feasible_count < 5,
        "{} feasible at start",
        first.feasible_count
    );
    // The front is non-empty (the checks below quantify over it) and spread: the feasible
    // triangle's Pareto set is the whole segment x0 + x1 = 1.9, x0 ∈ [0.9, 1].
    assert!(r.best.len() >= 10, "{} points on the front", r.best.len());
    let (lo, hi) = r
        .best
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| {
            (lo.min(i.x[0]), hi.max(i.x[0]))
        });
    assert!(hi - lo > 0.05, "front spans x0 ∈ [{lo}, {hi}]");
    assert!(r.best.iter().all(|i| i.is_feasible()));
    // The front lies on the constraint boundary x0 + x1 = 1.9.
    for i in &r.best {
        assert!((i.x[0] + i.x[1] - 1.9).abs() < 0.02, "{:?}", i.x);
    }
    // The infeasible part of the history decreases its violation monotonically (elitism).
    let v: Vec<f64> = r.history.iter().map(|h| h.min_violation).collect();
    assert!(v.windows(2).all(|w| w[1] <= w[0]));
}

#[test]
fn nsga2_rejects_bad_settings() {
    assert!(Nsga2::new(Nsga2Settings {
        population_size: 0,
        ..Default::default()
    })
    .is_err());
    assert!(Nsga2::new(Nsga2Settings {
        hypervolume_reference: Some(vec![]),
        ..Default::default()
    })
    .is_err());
    let wrong_ref = Nsga2::new(Nsga2Settings {
        hypervolume_reference: Some(vec![1.0, 1.0, 1.0]),
        ..Default::default()
    })
    .unwrap();
    assert!(Executor::new(&Zdt1::new(5), wrong_ref, 1).run().is_err());
}

/// Odd population sizes keep their size.
#[test]
fn nsga2_odd_population() {
    let r = run_nsga2(&Zdt1::new(5), 11, 4, 9);
    assert_eq!(r.population.len(), 11);
    assert_eq!(r.evaluations, 11 * 5);
}
