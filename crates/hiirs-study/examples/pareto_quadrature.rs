//! What the frequency quadrature costs and how accurate it is on the designs `hiirs pareto`
//! evaluates (issue 14): runs the default NSGA-II (population 100, 200 generations, seed
//! 2023, the paper's R, D_c, q_m) counting the quadrature's model evaluations per design, then
//! compares the indices at the default tolerance with a tight (1e-10) integration on a sample
//! of those designs and on random designs across Table 3 (every fourth one a small bore).
//!
//! `cargo run -p hiirs-study --release --example pareto_quadrature [-- <generations>]`

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use hiirs_config::Config;
use hiirs_model::{HalfCar, HiirsParams, Suspension, SuspensionKind};
use hiirs_optim::{Evaluation, Executor, Nsga2, Problem, Termination};
use hiirs_spectra::{Evaluator, Indices};
use hiirs_study::front::{ParetoSettings, OBJECTIVES};
use hiirs_study::paper::TABLE3;
use hiirs_study::problem::DesignProblem;
use hiirs_study::StudyError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The pareto problem, counting the quadrature's evaluations and keeping the designs.
struct Counting {
    inner: DesignProblem,
    evaluations: AtomicUsize,
    designs: Mutex<Vec<Vec<f64>>>,
}

impl Problem for Counting {
    type Error = StudyError;
    fn bounds(&self) -> hiirs_optim::Bounds {
        self.inner.bounds()
    }
    fn num_objectives(&self) -> usize {
        self.inner.num_objectives()
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, StudyError> {
        let indices = self.inner.indices(&self.inner.design(x))?;
        self.evaluations
            .fetch_add(indices.evaluations, Ordering::Relaxed);
        self.designs.lock().unwrap().push(x.to_vec());
        let objectives = OBJECTIVES.iter().map(|o| o.minimised(&indices)).collect();
        Ok(Evaluation::unconstrained(objectives))
    }
}

fn log_uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    (lo.ln() + rng.random::<f64>() * (hi.ln() - lo.ln())).exp()
}

/// Random designs across Table 3 ([`TABLE3`]), every fourth one at D_c 0.01–0.02: the bore
/// drawn first, then the other parameters in the table's order, log-uniform over ranges of a
/// decade or more, uniform otherwise.
fn table3_designs(n: usize) -> Vec<HiirsParams> {
    const BORE: &str = "hiirs.cylinder_bore";
    let (_, bore_lower, bore_upper) = TABLE3
        .into_iter()
        .find(|entry| entry.0 == BORE)
        .expect("Table 3 lists the bore");
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    (0..n)
        .map(|k| {
            let upper = if k % 4 == 0 { 0.02 } else { bore_upper };
            let bore = rng.random_range(bore_lower..upper);
            let mut config = Config::default();
            for (key, lower, upper) in TABLE3 {
                let value = match key {
                    BORE => bore,
                    _ if upper / lower >= 10.0 => log_uniform(&mut rng, lower, upper),
                    _ => rng.random_range(lower..upper),
                };
                config.set_value(key, value).expect("a Table 3 key");
            }
            config.hiirs
        })
        .collect()
}

fn relative(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// The compared indices.
fn values(i: &Indices) -> [(&'static str, f64); 13] {
    [
        ("J1", i.ride_comfort),
        ("J2", i.road_holding),
        ("J3", i.harvested_power),
        ("J3 separate", i.harvested_power_separate),
        ("bounce", i.bounce_acceleration),
        ("roll", i.roll_acceleration),
        ("bounce unw.", i.bounce_acceleration_unweighted),
        ("roll unw.", i.roll_acceleration_unweighted),
        ("flow RMS", i.motor_flow_rms[0]),
        ("strut power", i.strut_dissipated_power),
        ("p piston", i.chamber_pressure_rms[0]),
        ("p annulus", i.chamber_pressure_rms[1]),
        ("flow corr. (abs)", i.motor_flow_correlation),
    ]
}

/// Worst relative error of each index of `cars` at `coarse` against `tight`, and the mean
/// number of evaluations at `coarse`.
fn accuracy(label: &str, cars: &[HalfCar], coarse: &Evaluator, tight: &Evaluator) {
    let mut worst = [0.0f64; 13];
    let mut evaluations = 0;
    for car in cars {
        let c = coarse.evaluate(car).unwrap();
        let t = tight.evaluate(car).unwrap();
        evaluations += c.evaluations;
        for (k, ((_, x), (_, y))) in values(&c).iter().zip(values(&t)).enumerate() {
            let d = if k == 12 {
                (x - y).abs()
            } else {
                relative(*x, y)
            };
            worst[k] = worst[k].max(d);
        }
    }
    println!(
        "{label}: {} designs, {:.1} evaluations a design at tolerance {:e}",
        cars.len(),
        evaluations as f64 / cars.len() as f64,
        coarse.tolerance()
    );
    let names = values(&Indices {
        evaluations: 0,
        ..coarse.evaluate(&cars[0]).unwrap()
    });
    let all = worst[..12].iter().copied().fold(0.0, f64::max);
    for ((name, _), w) in names.iter().zip(worst) {
        print!("{name} {w:.1e}; ");
    }
    println!("\n  worst relative error (all but the correlation): {all:.2e}");
}

fn main() -> Result<(), StudyError> {
    let generations: usize = std::env::args()
        .nth(1)
        .map(|g| g.parse().expect("generations"))
        .unwrap_or(200);
    let config = Config::default();
    let settings = ParetoSettings {
        population: 100,
        generations,
        ..ParetoSettings::default()
    };
    let problem = Counting {
        inner: DesignProblem::new(
            &config,
            SuspensionKind::Hiirs,
            settings.variables.clone(),
            OBJECTIVES.to_vec(),
        )?,
        evaluations: AtomicUsize::new(0),
        designs: Mutex::new(Vec::new()),
    };
    let nsga2 = Nsga2::new(settings.nsga2_settings())?;
    let result = Executor::new(&problem, nsga2, settings.seed)
        .termination(Termination::MaxGenerations(generations))
        .run()?;
    let total = problem.evaluations.load(Ordering::Relaxed);
    println!(
        "NSGA-II {} × {generations}: {} designs, {total} model evaluations, {:.1} a design; front {}",
        settings.population,
        result.evaluations,
        total as f64 / result.evaluations as f64,
        result.best.len()
    );
    let designs = problem.designs.into_inner().unwrap();
    let coarse = problem.inner.evaluator();
    let tight = Evaluator::new(*coarse.road().params(), *coarse.band(), 1e-10)?;
    // Every 50th design NSGA-II evaluated, in lexicographic order (rayon permutes the
    // evaluation order).
    let mut designs = designs;
    designs.sort_by(|a, b| {
        a.iter()
            .zip(b)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let sample: Vec<Vec<f64>> = designs.iter().step_by(50).cloned().collect();
    let cars: Vec<HalfCar> = sample
        .iter()
        .map(|x| {
            let c = problem.inner.config_of(&problem.inner.design(x)).unwrap();
            c.half_car(SuspensionKind::Hiirs).unwrap()
        })
        .collect();
    accuracy("NSGA-II designs", &cars, coarse, &tight);
    let vehicle = config.vehicle;
    let cars: Vec<HalfCar> = table3_designs(300)
        .into_iter()
        .map(|h| HalfCar::new(vehicle, Suspension::Hiirs(h)).unwrap())
        .collect();
    accuracy("Table 3 designs", &cars, coarse, &tight);
    Ok(())
}
