//! `hiirs sensitivity` end to end through the library function `screen` (sampling, parallel
//! evaluation of the HIIRS half-car, analysis with 1000 bootstrap resamples).
//!
//! * Morris, the paper's screening: r = 100 trajectories over the nine Table 3 parameters
//!   (1,000 evaluations); target ≤ 1 s.
//! * Sobol': N = 512 base samples (5,632 evaluations). The target for N = 4096
//!   (45,056 evaluations) is ≤ 10 s; the cost is linear in N, so multiply by 8.

use criterion::{criterion_group, criterion_main, Criterion};
use hiirs_config::Config;
use hiirs_study::sensitivity::{self, Method, SensitivitySettings};
use hiirs_study::Silent;

fn bench(c: &mut Criterion) {
    let config = Config::default();
    let mut group = c.benchmark_group("sensitivity");
    group.sample_size(10);

    let morris = SensitivitySettings::default();
    group.bench_function("morris_r100_k9", |b| {
        b.iter(|| sensitivity::run(&config, &morris, &Silent).expect("screening"))
    });

    let sobol = SensitivitySettings {
        method: Method::Sobol,
        samples: 512,
        ..SensitivitySettings::default()
    };
    group.bench_function("sobol_n512_k9", |b| {
        b.iter(|| sensitivity::run(&config, &sobol, &Silent).expect("sobol"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
