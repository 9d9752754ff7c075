//! Analysis overhead of the sensitivity methods on a cheap model (the library's own cost:
//! sampling, parallel evaluation machinery and analysis with a 1000-resample bootstrap).

use std::convert::Infallible;
use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use hiirs_sensitivity::morris::{self, MorrisOptions};
use hiirs_sensitivity::sobol::{self, SobolOptions};
use hiirs_sensitivity::{evaluate, BootstrapOptions, Parameter, ParameterSpace};

fn space() -> ParameterSpace {
    ParameterSpace::new(
        (0..9)
            .map(|i| {
                if i % 3 == 2 {
                    Parameter::log(format!("p{i}"), 1.0, 100.0)
                } else {
                    Parameter::uniform(format!("p{i}"), -1.0, 1.0 + i as f64)
                }
            })
            .collect(),
    )
    .unwrap()
}

fn cheap_model(x: &[f64]) -> Result<Vec<f64>, Infallible> {
    let sum: f64 = x
        .iter()
        .enumerate()
        .map(|(i, v)| (i as f64 + 1.0) * v.sin())
        .sum();
    Ok(vec![sum, x[0] * x[1] + x[2].ln(), sum.cos()])
}

fn benches(c: &mut Criterion) {
    let space = space();
    let bootstrap = BootstrapOptions::with_seed(1);
    c.bench_function(
        "morris r=100 k=9 (1000 points) sample+evaluate+analyze",
        |b| {
            b.iter(|| {
                let design = morris::sample(&space, &MorrisOptions::new(100, 3)).unwrap();
                let outputs = evaluate(design.points(), cheap_model, None).unwrap();
                black_box(morris::analyze(&design, &outputs, &bootstrap).unwrap())
            })
        },
    );
    c.bench_function(
        "morris r=100 from pool 500 k=9 sample+evaluate+analyze",
        |b| {
            let options = MorrisOptions {
                optimisation_pool: Some(500),
                ..MorrisOptions::new(100, 3)
            };
            b.iter(|| {
                let design = morris::sample(&space, &options).unwrap();
                let outputs = evaluate(design.points(), cheap_model, None).unwrap();
                black_box(morris::analyze(&design, &outputs, &bootstrap).unwrap())
            })
        },
    );
    c.bench_function(
        "sobol N=4096 d=9 (45056 points) sample+evaluate+analyze",
        |b| {
            b.iter(|| {
                let design = sobol::sample(&space, &SobolOptions::new(4096, 3)).unwrap();
                let outputs = evaluate(design.points(), cheap_model, None).unwrap();
                black_box(sobol::analyze(&design, &outputs, &bootstrap).unwrap())
            })
        },
    );
    let design = sobol::sample(&space, &SobolOptions::new(4096, 3)).unwrap();
    let outputs = evaluate(design.points(), cheap_model, None).unwrap();
    c.bench_function("sobol N=4096 d=9 sample only", |b| {
        b.iter(|| black_box(sobol::sample(&space, &SobolOptions::new(4096, 3)).unwrap()))
    });
    c.bench_function(
        "sobol N=4096 d=9 analyze only (3 outputs, 1000 resamples)",
        |b| b.iter(|| black_box(sobol::analyze(&design, &outputs, &bootstrap).unwrap())),
    );
    let design = morris::sample(&space, &MorrisOptions::new(100, 3)).unwrap();
    let outputs = evaluate(design.points(), cheap_model, None).unwrap();
    c.bench_function(
        "morris r=100 k=9 analyze only (3 outputs, 1000 resamples)",
        |b| b.iter(|| black_box(morris::analyze(&design, &outputs, &bootstrap).unwrap())),
    );
}

criterion_group! {
    name = sensitivity;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    targets = benches
}
criterion_main!(sensitivity);
