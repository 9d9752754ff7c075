//! The per-design cost of a batch against one evaluation: 10,000 copies of the default HIIRS
//! design through the text batch of `hiirs evaluate --batch` ([`design::evaluate_batch`]) and
//! through the numeric columns of the Python package ([`batch::evaluate_columns`]), on all
//! cores, beside one evaluation of the same design (config applied and validated, evaluated
//! on the shared road) on one thread.
//!
//! `cargo bench -p hiirs-study --bench batch`

use criterion::{criterion_group, criterion_main, Criterion};
use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_study::{batch, design, Silent};

const ROWS: usize = 10_000;

fn batch_of_defaults(c: &mut Criterion) {
    let base = Config::default();
    let keys: Vec<String> = hiirs_study::paper::HIIRS_KEYS
        .iter()
        .map(|k| k.to_string())
        .collect();
    let values: Vec<f64> = keys.iter().map(|k| base.get(k).unwrap()).collect();
    let kind = SuspensionKind::Hiirs;
    let evaluator = design::DesignEvaluator::new(&base, &keys).unwrap();
    let one: design::Design = keys.iter().cloned().zip(values.iter().copied()).collect();
    let mut group = c.benchmark_group("batch");
    group.bench_function("one_default_design", |b| {
        b.iter(|| evaluator.evaluate_design(kind, &one).unwrap().ride_comfort)
    });
    group.sample_size(10);
    let text: Vec<Vec<String>> = vec![values.iter().map(f64::to_string).collect(); ROWS];
    group.bench_function("text_10000_default_designs", |b| {
        b.iter(|| {
            let rows = design::evaluate_batch(&base, &keys, &text, &[kind], &Silent).unwrap();
            assert_eq!(rows.len(), ROWS);
            rows
        })
    });
    let columns: Vec<Vec<f64>> = values.iter().map(|&v| vec![v; ROWS]).collect();
    group.bench_function("columns_10000_default_designs", |b| {
        b.iter(|| batch::evaluate_columns(&base, &keys, &columns, kind, &Silent).unwrap())
    });
    group.finish();
}

criterion_group!(benches, batch_of_defaults);
criterion_main!(benches);
