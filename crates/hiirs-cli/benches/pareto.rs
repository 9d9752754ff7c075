//! NSGA-II on the HIIRS problem (J1, J2, J3 over R, D_c, q_m): population 100 × 200
//! generations (20 100 model evaluations), the target being ≤ 5 s wall on two cores.
//!
//! `cargo bench -p hiirs --bench pareto`

use criterion::{criterion_group, criterion_main, Criterion};
use hiirs_config::Config;
use hiirs_study::front::{self, ParetoSettings};
use hiirs_study::Silent;

fn nsga2_hiirs(c: &mut Criterion) {
    let config = Config::default();
    let mut group = c.benchmark_group("pareto");
    group.sample_size(10);
    group.bench_function("nsga2_hiirs_pop100_gen200", |b| {
        b.iter(|| {
            let settings = ParetoSettings {
                population: 100,
                generations: 200,
                ..ParetoSettings::default()
            };
            let report = front::run(&config, &settings, &Silent).expect("runs");
            assert_eq!(report.evaluations, 100 * 201);
            report.hypervolume
        })
    });
    group.finish();
}

criterion_group!(benches, nsga2_hiirs);
criterion_main!(benches);
