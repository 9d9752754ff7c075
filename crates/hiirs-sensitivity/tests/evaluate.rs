//! Parallel evaluation: order, determinism across thread counts, progress and errors.

mod common;

use std::sync::atomic::{AtomicUsize, Ordering};

use hiirs_sensitivity::morris::{self, MorrisOptions};
use hiirs_sensitivity::sobol::{self, SobolOptions};
use hiirs_sensitivity::{evaluate, BootstrapOptions, EvaluationError, SensitivityError};

fn with_threads<T: Send>(threads: usize, job: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(job)
}

fn full_run() -> (String, String) {
    let space = common::ishigami_space();
    let options = MorrisOptions {
        optimisation_pool: Some(40),
        ..MorrisOptions::new(12, 17)
    };
    let design = morris::sample(&space, &options).unwrap();
    let outputs = evaluate(design.points(), common::ishigami, None).unwrap();
    let screening = morris::analyze(&design, &outputs, &BootstrapOptions::with_seed(4)).unwrap();

    let design_s = sobol::sample(&space, &SobolOptions::new(1024, 17)).unwrap();
    let outputs_s = evaluate(design_s.points(), common::ishigami, None).unwrap();
    let indices = sobol::analyze(&design_s, &outputs_s, &BootstrapOptions::with_seed(4)).unwrap();
    (
        serde_json::to_string(&(&design, &outputs, &screening)).unwrap(),
        serde_json::to_string(&(&design_s, &outputs_s, &indices)).unwrap(),
    )
}

#[test]
fn results_are_bit_identical_with_one_and_two_threads() {
    let one = with_threads(1, full_run);
    let two = with_threads(2, full_run);
    let again = with_threads(2, full_run);
    // JSON prints every f64 with its shortest round-trip form: equal strings, equal bits.
    assert!(one.0 == two.0, "Morris differs between 1 and 2 threads");
    assert!(one.1 == two.1, "Sobol differs between 1 and 2 threads");
    assert!(two == again);
}

#[test]
fn evaluation_preserves_order_and_reports_progress() {
    let points: Vec<Vec<f64>> = (0..500).map(|i| vec![i as f64, 2.0 * i as f64]).collect();
    let calls = AtomicUsize::new(0);
    let highest = AtomicUsize::new(0);
    let progress = |done: usize| {
        calls.fetch_add(1, Ordering::Relaxed);
        highest.fetch_max(done, Ordering::Relaxed);
    };
    let outputs = with_threads(2, || {
        evaluate(
            &points,
            |x| Ok::<_, String>(vec![x[0] + x[1], x[0]]),
            Some(&progress),
        )
    })
    .unwrap();
    for (i, row) in outputs.iter().enumerate() {
        assert_eq!(row, &vec![3.0 * i as f64, i as f64]);
    }
    assert_eq!(calls.load(Ordering::Relaxed), 500);
    assert_eq!(highest.load(Ordering::Relaxed), 500);
}

#[test]
fn model_error_reports_the_lowest_failing_index() {
    let points: Vec<Vec<f64>> = (0..400).map(|i| vec![i as f64]).collect();
    for threads in [1, 2] {
        let result = with_threads(threads, || {
            evaluate(
                &points,
                |x| {
                    if x[0] == 123.0 || x[0] == 321.0 || x[0] == 399.0 {
                        Err(format!("diverged at {}", x[0]))
                    } else {
                        Ok(vec![x[0]])
                    }
                },
                None,
            )
        });
        match result {
            Err(EvaluationError::Model { index, error }) => {
                assert_eq!(index, 123);
                assert_eq!(error, "diverged at 123");
            }
            other => panic!("unexpected {other:?}"),
        }
    }
    let message = evaluate(&points, |_| Err::<Vec<f64>, _>("boom"), None)
        .unwrap_err()
        .to_string();
    assert_eq!(message, "model evaluation failed at sample 0: boom");
}

#[test]
fn non_finite_and_wrong_length_outputs_are_errors() {
    let points: Vec<Vec<f64>> = (0..50).map(|i| vec![i as f64]).collect();
    let nan = evaluate(
        &points,
        |x| Ok::<_, String>(vec![1.0, if x[0] == 7.0 { f64::NAN } else { 0.0 }]),
        None,
    );
    match nan {
        Err(EvaluationError::Output(SensitivityError::NonFiniteOutput {
            index, output, ..
        })) => {
            assert_eq!((index, output), (7, 1));
        }
        other => panic!("unexpected {other:?}"),
    }
    let short = evaluate(
        &points,
        |x| {
            Ok::<_, String>(if x[0] == 9.0 {
                vec![1.0]
            } else {
                vec![1.0, 2.0]
            })
        },
        None,
    );
    match short {
        Err(EvaluationError::Output(SensitivityError::OutputLengthMismatch {
            index,
            expected,
            got,
        })) => assert_eq!((index, expected, got), (9, 2, 1)),
        other => panic!("unexpected {other:?}"),
    }
    let empty = evaluate(&points, |_| Ok::<_, String>(vec![]), None);
    assert!(matches!(
        empty,
        Err(EvaluationError::Output(SensitivityError::NoOutputs {
            index: 0
        }))
    ));
    let message = evaluate(&points, |_| Ok::<_, String>(vec![f64::INFINITY]), None)
        .unwrap_err()
        .to_string();
    assert_eq!(message, "sample 0: output 0 is not finite (inf)");
}
