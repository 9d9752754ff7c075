//! One full evaluation (all indices, default accuracy) of each suspension, single-threaded,
//! the default HIIRS by the linear and the equivalent-linear model (docs/model.md §10) side by
//! side, and a parallel batch of 10,000 HIIRS designs.

use criterion::{criterion_group, criterion_main, Criterion};
use hiirs_model::{
    AntiRollBarParams, CircuitParams, HalfCar, HiirsParams, Suspension, TraditionalParams,
    VehicleParams,
};
use hiirs_spectra::{evaluate::DEFAULT_TOLERANCE, Band, Evaluator, RoadParams};
use rayon::prelude::*;

fn bench(c: &mut Criterion) {
    let e = Evaluator::new(RoadParams::default(), Band::default(), DEFAULT_TOLERANCE).unwrap();
    let v = VehicleParams::default();
    let cases = [
        ("ts", Suspension::Traditional(TraditionalParams::default())),
        (
            "arb",
            Suspension::AntiRollBar(TraditionalParams::default(), AntiRollBarParams::default()),
        ),
        ("hiirs", Suspension::Hiirs(HiirsParams::default())),
    ];
    let mut group = c.benchmark_group("evaluate");
    for (name, s) in cases {
        group.bench_function(name, |b| {
            b.iter(|| {
                let car = HalfCar::new(v, s).unwrap();
                e.evaluate(&car).unwrap()
            })
        });
    }
    group.finish();
    // The cost of the equivalent model's fixed point over the linear model's one evaluation.
    let h = HiirsParams::default();
    let circuit = CircuitParams::default();
    let mut group = c.benchmark_group("equivalent_vs_linear");
    group.bench_function("linear/default_hiirs", |b| {
        b.iter(|| {
            let car = HalfCar::new(v, Suspension::Hiirs(h)).unwrap();
            e.evaluate(&car).unwrap()
        })
    });
    group.bench_function("equivalent/default_hiirs", |b| {
        b.iter(|| e.evaluate_equivalent(&v, &h, &circuit).unwrap())
    });
    group.finish();
    // 10,000 HIIRS designs over the optimisation ranges (R, D_c, q_m), on all cores.
    let designs: Vec<HiirsParams> = (0..10_000)
        .map(|k| {
            let u = |m: u64| ((k as u64 * m) % 1000) as f64 / 1000.0;
            HiirsParams {
                external_resistance: 0.5 + 299.5 * u(7919),
                cylinder_bore: 0.01 + 0.06 * u(104729),
                motor_displacement: 5e-6 + 9.5e-5 * u(1299709),
                ..HiirsParams::default()
            }
        })
        .collect();
    let mut group = c.benchmark_group("batch");
    group.sample_size(10);
    group.bench_function("hiirs_10000_parallel", |b| {
        b.iter(|| {
            designs
                .par_iter()
                .map(|h| {
                    e.evaluate(&HalfCar::new(v, Suspension::Hiirs(*h)).unwrap())
                        .unwrap()
                        .ride_comfort
                })
                .sum::<f64>()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
