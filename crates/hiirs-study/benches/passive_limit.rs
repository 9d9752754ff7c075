//! The passive-limit front of issue 16: modal family, two Maxwell branches, NSGA-II with a
//! population of 100 over 200 generations (target ≤ 20 s on 2 cores).

use criterion::{criterion_group, criterion_main, Criterion};
use hiirs_config::Config;
use hiirs_model::PassiveFamily;
use hiirs_study::passive_limit::{passive_limit, PassiveLimitSettings};

fn bench(c: &mut Criterion) {
    let config = Config::default();
    let settings = PassiveLimitSettings {
        family: PassiveFamily::Modal,
        branches: 2,
        population: 100,
        generations: 200,
        ..PassiveLimitSettings::default()
    };
    let mut group = c.benchmark_group("passive_limit");
    group.sample_size(10);
    group.bench_function("modal_2_branches_100x200", |b| {
        b.iter(|| passive_limit(&config, &settings).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
