//! What `hiirs pareto --population 100 --generations 200` runs: NSGA-II on the default HIIRS
//! (the paper's three design variables and ranges, seed 2023), on all cores
//! (`RAYON_NUM_THREADS` sets how many).
//!
//! `cargo bench -p hiirs-study --bench pareto`

use criterion::{criterion_group, criterion_main, Criterion};
use hiirs_config::Config;
use hiirs_study::front::{self, ParetoSettings};
use hiirs_study::Silent;
use std::time::Duration;

fn pareto_100_by_200(c: &mut Criterion) {
    let config = Config::default();
    let settings = ParetoSettings {
        population: 100,
        generations: 200,
        ..ParetoSettings::default()
    };
    let mut group = c.benchmark_group("pareto");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(15));
    group.bench_function("hiirs_population_100_generations_200", |b| {
        b.iter(|| front::run(&config, &settings, &Silent).unwrap().front.len())
    });
    group.finish();
}

criterion_group!(benches, pareto_100_by_200);
criterion_main!(benches);
