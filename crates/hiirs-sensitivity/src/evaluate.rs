//! Parallel, order-preserving evaluation of a model on sample points.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::stats::check_finite;
use crate::{EvaluationError, SensitivityError};

/// Evaluates `model` at every point with rayon and returns the outputs in point order.
///
/// * The result depends only on the points and the model, never on the number of threads
///   (each point is evaluated exactly once, independently).
/// * `progress`, if given, is called (from worker threads) with the number of points
///   completed so far, once per completed point.
/// * On failure the error of the *lowest* failing point index is returned — a model error,
///   a non-finite output ([`SensitivityError::NonFiniteOutput`]), no outputs, or a number of
///   outputs different from point 0 ([`SensitivityError::OutputLengthMismatch`]). Points after
///   a known failure are skipped, points before it are still evaluated so the reported index
///   is deterministic.
///
/// For an infallible model wrap the result: `|x| Ok::<_, std::convert::Infallible>(f(x))`.
pub fn evaluate<F, E>(
    points: &[Vec<f64>],
    model: F,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<Vec<Vec<f64>>, EvaluationError<E>>
where
    F: Fn(&[f64]) -> Result<Vec<f64>, E> + Sync,
    E: Send,
{
    let first_failure = AtomicUsize::new(usize::MAX);
    let completed = AtomicUsize::new(0);
    let results: Vec<Option<Result<Vec<f64>, EvaluationError<E>>>> = points
        .par_iter()
        .enumerate()
        .map(|(index, point)| {
            if index > first_failure.load(Ordering::Relaxed) {
                return None;
            }
            let result = match model(point) {
                Ok(row) => check_finite(index, &row)
                    .map(|()| row)
                    .map_err(EvaluationError::Output),
                Err(error) => Err(EvaluationError::Model { index, error }),
            };
            if result.is_err() {
                first_failure.fetch_min(index, Ordering::Relaxed);
            }
            if let Some(callback) = progress {
                callback(completed.fetch_add(1, Ordering::Relaxed) + 1);
            }
            Some(result)
        })
        .collect();

    let mut outputs = Vec::with_capacity(points.len());
    for (index, result) in results.into_iter().enumerate() {
        // A skipped point always follows a failure, which is returned first.
        let Some(result) = result else {
            return Err(SensitivityError::InvalidSample {
                reason: format!("sample {index} was skipped without a reported failure"),
            }
            .into());
        };
        let row = result?;
        if row.is_empty() {
            return Err(SensitivityError::NoOutputs { index }.into());
        }
        if let Some(first) = outputs.first() {
            let expected = Vec::len(first);
            if row.len() != expected {
                return Err(SensitivityError::OutputLengthMismatch {
                    index,
                    expected,
                    got: row.len(),
                }
                .into());
            }
        }
        outputs.push(row);
    }
    Ok(outputs)
}
