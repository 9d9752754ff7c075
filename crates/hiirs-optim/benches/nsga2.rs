//! NSGA-II overhead: population 100 × 200 generations on ZDT1 (evaluation nearly free, so
//! this measures sorting, crowding, operators and bookkeeping), the same run on a problem that
//! costs ~75 µs per evaluation (like the project's model), and the main building blocks.

use criterion::{criterion_group, criterion_main, Criterion};
use hiirs_optim::indicators::hypervolume;
use hiirs_optim::survival::{crowding_distance, fast_non_dominated_sort};
use hiirs_optim::test_problems::{Dtlz2, Zdt1};
use hiirs_optim::{
    evaluate_designs, Bounds, Evaluation, Executor, Nsga2, Nsga2Settings, Problem, Termination,
};
use std::hint::black_box;
use std::time::{Duration, Instant};

fn run_nsga2<P: Problem>(problem: &P, generations: usize) -> usize {
    let algorithm = Nsga2::new(Nsga2Settings::default()).unwrap();
    let r = Executor::new(problem, algorithm, 1)
        .termination(Termination::MaxGenerations(generations))
        .run()
        .unwrap();
    r.best.len()
}

/// ZDT1 plus a busy wait of about 75 µs per evaluation.
struct Expensive(Zdt1);

impl Problem for Expensive {
    type Error = std::convert::Infallible;
    fn bounds(&self) -> Bounds {
        self.0.bounds()
    }
    fn num_objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Self::Error> {
        let start = Instant::now();
        while start.elapsed() < Duration::from_micros(75) {
            std::hint::spin_loop();
        }
        self.0.evaluate(x)
    }
}

fn benches(c: &mut Criterion) {
    let zdt1 = Zdt1::new(30);
    let mut g = c.benchmark_group("nsga2");
    g.sample_size(10);
    g.bench_function("zdt1_pop100_gen200", |b| {
        b.iter(|| black_box(run_nsga2(&zdt1, 200)))
    });
    let expensive = Expensive(Zdt1::new(30));
    g.measurement_time(Duration::from_secs(10));
    g.bench_function("zdt1_75us_eval_pop100_gen200", |b| {
        b.iter(|| black_box(run_nsga2(&expensive, 200)))
    });
    g.finish();

    let mut g = c.benchmark_group("blocks");
    g.sample_size(10);
    let designs: Vec<Vec<f64>> = (0..200)
        .map(|i| {
            (0..30)
                .map(|j| ((i * 31 + j * 17) % 101) as f64 / 100.0)
                .collect()
        })
        .collect();
    let merged = evaluate_designs(&zdt1, designs).unwrap();
    g.bench_function("non_dominated_sort_200x2", |b| {
        b.iter(|| black_box(fast_non_dominated_sort(&merged)))
    });
    let all: Vec<usize> = (0..merged.len()).collect();
    g.bench_function("crowding_200x2", |b| {
        b.iter(|| black_box(crowding_distance(&merged, &all)))
    });
    let front3 = Dtlz2::new(12, 3).pareto_front(100);
    g.bench_function("hypervolume_3d_105_points", |b| {
        b.iter(|| black_box(hypervolume(&front3, &[1.1, 1.1, 1.1]).unwrap()))
    });
    g.finish();
}

criterion_group!(nsga2_benches, benches);
criterion_main!(nsga2_benches);
