//! The passive-limit front of issue 16: modal family, two Maxwell branches, NSGA-II with a
//! population of 100 over 200 generations (target ≤ 20 s on 2 cores): one run alone, and the
//! default computation (four merged runs and the polishing searches).

use criterion::{criterion_group, criterion_main, Criterion};
use hiirs_config::Config;
use hiirs_model::PassiveFamily;
use hiirs_study::passive_limit::{self, PassiveLimitSettings};

fn bench(c: &mut Criterion) {
    let config = Config::default();
    let default = PassiveLimitSettings {
        family: PassiveFamily::Modal,
        branches: 2,
        population: 100,
        generations: 200,
        ..PassiveLimitSettings::default()
    };
    let single = PassiveLimitSettings {
        restarts: 1,
        polish_evaluations: 0,
        ..default.clone()
    };
    let mut group = c.benchmark_group("passive_limit");
    group.sample_size(10);
    group.measurement_time(std::time::Duration::from_secs(30));
    for (name, settings) in [
        ("modal_2_one_run_100x200", single),
        ("modal_2_default", default),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| passive_limit::run(&config, &settings, &hiirs_study::Silent).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
