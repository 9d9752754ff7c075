//! Shared driver of the NSGA-II examples: runs, prints the final front as CSV on stdout and
//! the indicators on stderr.
//!
//! Optional arguments: `[generations] [seed] [population]`.

use hiirs_optim::indicators::{hypervolume, igd};
use hiirs_optim::{Executor, Nsga2, Nsga2Settings, Problem, Termination};

pub fn run<P: Problem>(
    name: &str,
    problem: &P,
    true_front: Vec<Vec<f64>>,
    reference: Vec<f64>,
    default_generations: usize,
) {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: u64| -> u64 {
        args.get(i)
            .map(|s| {
                s.parse()
                    .expect("arguments: [generations] [seed] [population]")
            })
            .unwrap_or(default)
    };
    let generations = arg(0, default_generations as u64) as usize;
    let seed = arg(1, 1);
    let population = arg(2, 100) as usize;
    let algorithm = Nsga2::new(Nsga2Settings {
        population_size: population,
        hypervolume_reference: Some(reference.clone()),
        ..Default::default()
    })
    .expect("valid settings");
    let start = std::time::Instant::now();
    let result = Executor::new(problem, algorithm, seed)
        .termination(Termination::MaxGenerations(generations))
        .run()
        .expect("run");
    let elapsed = start.elapsed();
    let front: Vec<Vec<f64>> = result.best.iter().map(|i| i.objectives.clone()).collect();
    let n_obj = problem.num_objectives();
    let n_var = problem.bounds().len();
    let header: Vec<String> = (1..=n_obj)
        .map(|j| format!("f{j}"))
        .chain((1..=n_var).map(|j| format!("x{j}")))
        .collect();
    println!("{}", header.join(","));
    for ind in &result.best {
        let row: Vec<String> = ind
            .objectives
            .iter()
            .chain(&ind.x)
            .map(|v| format!("{v}"))
            .collect();
        println!("{}", row.join(","));
    }
    let hv = hypervolume(&front, &reference).expect("hypervolume");
    let hv_true = hypervolume(&true_front, &reference).expect("hypervolume");
    let igd_value = igd(&front, &true_front).expect("igd");
    eprintln!(
        "{name}: population {population}, {generations} generations, seed {seed}, {} evaluations in {:.2?}",
        result.evaluations, elapsed
    );
    eprintln!(
        "{name}: front size {}, IGD {igd_value:.6}, HV {hv:.6} (true front {hv_true:.6}, ratio {:.5}), reference {reference:?}",
        front.len(),
        hv / hv_true
    );
}
