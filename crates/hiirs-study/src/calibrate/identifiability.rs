//! What the targets cannot determine: standard errors, near-zero singular directions and
//! correlations of the estimates, from the Jacobian of the weighted residuals at the fit.

use hiirs_optim::least_squares::symmetric_eigen;
use serde::{Deserialize, Serialize};

/// Singular values below this fraction of the largest mark a near-zero direction.
pub const WEAK_DIRECTION: f64 = 1e-3;

/// A parameter whose squared loading on a near-zero direction is at least this is flagged.
const WEAK_LOADING_SQUARED: f64 = 0.25;

/// How well the targets determine the parameters, from the Jacobian at the fit (search
/// coordinates).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Identifiability {
    /// Standard error of each search coordinate (`None`: undetermined).
    pub standard_errors: Vec<Option<f64>>,
    /// Whether each parameter loads on a near-zero singular direction
    /// (below [`WEAK_DIRECTION`] of the largest).
    pub weak: Vec<bool>,
    /// `2·cost / (m − n)` (`None` when `m ≤ n`).
    pub residual_variance: Option<f64>,
    /// The right singular vectors, largest singular value first.
    pub directions: Vec<SingularDirection>,
    /// Correlations of the estimates (`None` where undefined).
    pub correlation: Vec<Vec<Option<f64>>>,
}

/// A right singular vector of the Jacobian (in search coordinates).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SingularDirection {
    /// Singular value.
    pub value: f64,
    /// Singular value over the largest one.
    pub relative: f64,
    /// Components on the parameters, in parameter order (unit vector).
    pub loadings: Vec<f64>,
}

/// Standard errors from `max(s², 1) (JᵀJ)⁺` (the residual variance, floored at the stated
/// uncertainties), singular directions and correlations, for a `m × n` Jacobian of the
/// weighted residuals at a fit of cost `cost`. Directions with singular value below `1e-7`
/// of the largest are treated as undetermined (excluded from the pseudo-inverse; their
/// parameters get no standard error).
pub fn identifiability(jacobian: &[Vec<f64>], cost: f64, m: usize, n: usize) -> Identifiability {
    let mut jtj = vec![vec![0.0; n]; n];
    for row in jacobian {
        for a in 0..n {
            for b in 0..n {
                jtj[a][b] += row[a] * row[b];
            }
        }
    }
    let (eigen, vectors) = symmetric_eigen(&jtj);
    let singular: Vec<f64> = eigen.iter().map(|l| l.max(0.0).sqrt()).collect();
    let largest = singular.first().copied().unwrap_or(0.0);
    let residual_variance = (m > n).then(|| 2.0 * cost / (m - n) as f64);
    // Never below the stated uncertainties: a perfect fit does not make a parameter precise.
    let s2 = residual_variance.unwrap_or(1.0).max(1.0);
    let relative = |s: f64| if largest > 0.0 { s / largest } else { 0.0 };
    let mut covariance = vec![vec![0.0; n]; n];
    let mut undetermined = vec![false; n];
    let mut weak = vec![false; n];
    for (k, v) in vectors.iter().enumerate() {
        let rel = relative(singular[k]);
        if rel < WEAK_DIRECTION {
            for j in 0..n {
                weak[j] |= v[j] * v[j] >= WEAK_LOADING_SQUARED;
            }
        }
        if rel <= 1e-7 || eigen[k] <= 0.0 {
            for j in 0..n {
                undetermined[j] |= v[j] * v[j] >= 1e-6;
            }
            continue;
        }
        for a in 0..n {
            for b in 0..n {
                covariance[a][b] += s2 * v[a] * v[b] / eigen[k];
            }
        }
    }
    let standard_errors = (0..n)
        .map(|j| (!undetermined[j]).then(|| covariance[j][j].max(0.0).sqrt()))
        .collect();
    let correlation = correlation(&covariance, &undetermined);
    let directions = singular
        .iter()
        .zip(&vectors)
        .map(|(&value, v)| SingularDirection {
            value,
            relative: relative(value),
            loadings: largest_positive(v),
        })
        .collect();
    Identifiability {
        standard_errors,
        weak,
        residual_variance,
        directions,
        correlation,
    }
}

/// The correlation matrix of a covariance, undefined where a parameter is undetermined.
fn correlation(covariance: &[Vec<f64>], undetermined: &[bool]) -> Vec<Vec<Option<f64>>> {
    let n = covariance.len();
    (0..n)
        .map(|a| {
            (0..n)
                .map(|b| {
                    let d = (covariance[a][a] * covariance[b][b]).sqrt();
                    (!undetermined[a] && !undetermined[b] && d > 0.0)
                        .then(|| (covariance[a][b] / d).clamp(-1.0, 1.0))
                })
                .collect()
        })
        .collect()
}

/// A singular vector with the sign convention of the reports: its largest loading positive.
fn largest_positive(v: &[f64]) -> Vec<f64> {
    let big = v
        .iter()
        .copied()
        .fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
    let sign = if big < 0.0 { -1.0 } else { 1.0 };
    v.iter().map(|x| x * sign).collect()
}
