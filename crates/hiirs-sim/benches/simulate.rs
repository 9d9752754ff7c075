//! 60 s of simulated driving on a class C road at 36 km/h (MODEL.md §2 defaults), HIIRS and TS.

use criterion::{criterion_group, criterion_main, Criterion};
use hiirs_model::{HiirsParams, Suspension, TraditionalParams, VehicleParams};
use hiirs_sim::{simulate, InputSpec, Scenario};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulate_60s_class_c_36kmh");
    group.sample_size(10);
    for (name, suspension) in [
        ("hiirs", Suspension::Hiirs(HiirsParams::default())),
        ("ts", Suspension::Traditional(TraditionalParams::default())),
    ] {
        let mut s = Scenario::new(VehicleParams::default(), suspension, InputSpec::Road);
        s.duration = 60.0;
        s.nonlinear.warmup = 0.0;
        group.bench_function(name, |b| b.iter(|| simulate(&s, None).unwrap()));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
