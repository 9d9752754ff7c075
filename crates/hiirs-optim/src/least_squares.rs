//! Box-bounded nonlinear least squares by the Levenberg–Marquardt method.
//!
//! Minimises `F(x) = ½ Σ r_i(x)²` over a box, with the classic (geodesic-free) method of
//! Levenberg (1944) and Marquardt (1963): at each iterate the step `δ` solves
//! `(JᵀJ + λ D) δ = −Jᵀ r`, where `J` is a finite-difference Jacobian and `D` Marquardt's
//! scaling, the diagonal of `JᵀJ` (kept as a running maximum, as in Moré 1978, so that a column
//! that vanishes once keeps a sensible scale). The damping `λ` follows the gain ratio
//! `ρ = actual / predicted` reduction with Nielsen's (1999) update.
//!
//! Bounds are handled by projection: a trial point is clipped into the box, and a variable on
//! a bound whose gradient points out of the box is held fixed for that iteration (a simple
//! active set), so the method converges to points satisfying the projected first-order
//! conditions. Finite differences at a bound are taken into the box.
//!
//! ```
//! use hiirs_optim::least_squares::{levenberg_marquardt, LeastSquaresSettings};
//! // Fit y = a·x + b to three points on y = 2x + 1.
//! let data = [(0.0, 1.0), (1.0, 3.0), (2.0, 5.0)];
//! let residuals = |p: &[f64]| -> Result<Vec<f64>, std::convert::Infallible> {
//!     Ok(data.iter().map(|&(x, y)| p[0] * x + p[1] - y).collect())
//! };
//! let fit = levenberg_marquardt(residuals, &[0.0, 0.0], None, &LeastSquaresSettings::default()).unwrap();
//! assert!((fit.x[0] - 2.0).abs() < 1e-6 && (fit.x[1] - 1.0).abs() < 1e-6);
//! ```

// Dense linear algebra on small matrices reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;

use crate::{Bounds, OptimError};

/// Settings of [`levenberg_marquardt`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LeastSquaresSettings {
    /// Maximum number of iterations (Jacobian evaluations), at least 1.
    pub max_iterations: usize,
    /// Stop when the cosine of the angle between the residual vector and every (free)
    /// Jacobian column is at most this (MINPACK's `gtol`; scale-free).
    pub gradient_tolerance: f64,
    /// Stop when an accepted step satisfies `‖δ‖ ≤ step_tolerance · (‖x‖ + step_tolerance)`.
    pub step_tolerance: f64,
    /// Stop when an accepted step reduced the cost by a relative amount below this, and the
    /// linear model predicted no more.
    pub cost_tolerance: f64,
    /// Initial damping relative to the largest diagonal element of `JᵀJ`.
    pub initial_damping: f64,
    /// Relative finite-difference step: `h_j = fd_step · max(|x_j|, 1)`.
    pub fd_step: f64,
    /// Central differences (two evaluations per column, error `O(h²)`) instead of forward.
    pub central_differences: bool,
    /// Evaluate the Jacobian columns in parallel with rayon (results do not depend on it).
    pub parallel: bool,
}

impl Default for LeastSquaresSettings {
    fn default() -> Self {
        Self {
            max_iterations: 200,
            gradient_tolerance: 1e-10,
            step_tolerance: 1e-10,
            cost_tolerance: 1e-12,
            initial_damping: 1e-3,
            fd_step: f64::EPSILON.sqrt(),
            central_differences: false,
            parallel: true,
        }
    }
}

impl LeastSquaresSettings {
    fn validate(&self) -> Result<(), OptimError> {
        let positive = |name: &'static str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(OptimError::InvalidParameter {
                    name,
                    reason: format!("must be finite and non-negative, got {v}"),
                })
            }
        };
        positive("gradient_tolerance", self.gradient_tolerance)?;
        positive("step_tolerance", self.step_tolerance)?;
        positive("cost_tolerance", self.cost_tolerance)?;
        positive("initial_damping", self.initial_damping)?;
        if !(self.fd_step.is_finite() && self.fd_step > 0.0 && self.fd_step < 1.0) {
            return Err(OptimError::InvalidParameter {
                name: "fd_step",
                reason: format!("must lie in (0, 1), got {}", self.fd_step),
            });
        }
        if self.max_iterations == 0 {
            return Err(OptimError::InvalidParameter {
                name: "max_iterations",
                reason: "must be at least 1".into(),
            });
        }
        Ok(())
    }
}

/// Why [`levenberg_marquardt`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Convergence {
    /// The residuals are all (numerically) zero.
    ZeroResidual,
    /// The projected gradient test ([`LeastSquaresSettings::gradient_tolerance`]) held.
    Gradient,
    /// The step test ([`LeastSquaresSettings::step_tolerance`]) held.
    Step,
    /// The relative cost reduction test ([`LeastSquaresSettings::cost_tolerance`]) held.
    Cost,
    /// No step reduced the cost even with very large damping: a (local) minimum to within
    /// the precision of the residuals.
    NoProgress,
    /// The iteration limit was reached before any test held.
    MaxIterations,
}

impl Convergence {
    /// Whether this counts as converged (everything except [`Convergence::MaxIterations`]).
    pub fn converged(self) -> bool {
        self != Convergence::MaxIterations
    }

    /// A short description.
    pub fn describe(self) -> &'static str {
        match self {
            Convergence::ZeroResidual => "residuals are zero",
            Convergence::Gradient => "gradient tolerance reached",
            Convergence::Step => "step tolerance reached",
            Convergence::Cost => "relative cost reduction below tolerance",
            Convergence::NoProgress => "no further decrease possible",
            Convergence::MaxIterations => "iteration limit reached",
        }
    }
}

/// The result of [`levenberg_marquardt`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LeastSquaresResult {
    /// The solution.
    pub x: Vec<f64>,
    /// Residuals at the solution.
    pub residuals: Vec<f64>,
    /// Cost `½ Σ r_i²` at the solution.
    pub cost: f64,
    /// Cost at the starting point (after projection into the bounds).
    pub initial_cost: f64,
    /// Finite-difference Jacobian at the solution: `jacobian[i][j] = ∂r_i/∂x_j`.
    pub jacobian: Vec<Vec<f64>>,
    /// Iterations made (Jacobian evaluations before the final one).
    pub iterations: usize,
    /// Residual-vector evaluations made, including those of the Jacobians.
    pub evaluations: usize,
    /// Why the method stopped.
    pub reason: Convergence,
    /// Which variables end on a bound (`lower` or `upper`).
    pub at_bound: Vec<bool>,
}

/// Minimises `½ Σ r_i(x)²` from `x0` by Levenberg–Marquardt, optionally inside `bounds`
/// (see the [module docs](self)).
///
/// `residuals` must return the same number `m ≥ 1` of residuals at every point; it is called
/// from several threads when [`LeastSquaresSettings::parallel`] is set. An error from it, a
/// change in length, or a NaN or infinite residual stops the run with an error naming the
/// point.
pub fn levenberg_marquardt<F, E>(
    residuals: F,
    x0: &[f64],
    bounds: Option<&Bounds>,
    settings: &LeastSquaresSettings,
) -> Result<LeastSquaresResult, OptimError>
where
    F: Fn(&[f64]) -> Result<Vec<f64>, E> + Sync,
    E: std::error::Error + Send + Sync + 'static,
{
    settings.validate()?;
    let (lower, upper) = checked_box(x0, bounds)?;
    let n = x0.len();
    let problem = Problem {
        residuals: &residuals,
        lower,
        upper,
        settings,
        evaluations: AtomicUsize::new(0),
        m_expected: OnceLock::new(),
    };
    let mut x = x0.to_vec();
    problem.project(&mut x);
    let r = problem.eval(&x)?;
    let m = r.len();
    let cost = cost_of(&r);
    let initial_cost = cost;
    let mut it = Iterate { x, r, cost };
    let mut damping = Damping {
        lambda: 0.0,
        nu: 2.0,
        scale: vec![0.0f64; n],
    };
    let mut iterations = 0usize;
    let mut reason = Convergence::MaxIterations;
    let mut jac: Option<Vec<Vec<f64>>> = None;

    while iterations < settings.max_iterations {
        if it.cost == 0.0 || it.cost <= f64::MIN_POSITIVE {
            reason = Convergence::ZeroResidual;
            break;
        }
        let j = match jac.take() {
            Some(j) => j,
            None => problem.jacobian(&it.x, &it.r)?,
        };
        iterations += 1;
        let (jtj, g) = normal_equations(&j, &it.r, n);
        let free = problem.free_set(&it.x, &g);
        let cosine = gradient_cosine(&jtj, &g, &free, it.cost);
        if free.is_empty() || cosine <= settings.gradient_tolerance {
            reason = Convergence::Gradient;
            jac = Some(j);
            break;
        }
        damping.rescale(&jtj, settings.initial_damping);
        let (accepted, stop) = problem.damped_step(&mut it, &mut damping, &j, &jtj, &g, &free)?;
        if !accepted {
            jac = Some(j);
        }
        if let Some(s) = stop {
            reason = s;
            break;
        }
    }
    let Iterate { x, r, cost } = it;
    if cost == 0.0 {
        reason = Convergence::ZeroResidual;
    }
    let jacobian = match jac {
        Some(j) => j,
        None => problem.jacobian(&x, &r)?,
    };
    debug_assert_eq!(jacobian.len(), m);
    let at_bound = (0..n)
        .map(|a| x[a] <= problem.lower[a] || x[a] >= problem.upper[a])
        .collect();
    Ok(LeastSquaresResult {
        x,
        residuals: r,
        cost,
        initial_cost,
        jacobian,
        iterations,
        evaluations: problem.evaluations.into_inner(),
        reason,
        at_bound,
    })
}

/// Checks the starting point and the bounds and returns the box `(lower, upper)`, infinite
/// when there are no bounds.
fn checked_box(x0: &[f64], bounds: Option<&Bounds>) -> Result<(Vec<f64>, Vec<f64>), OptimError> {
    let n = x0.len();
    if n == 0 {
        return Err(OptimError::InvalidInput("no variables".into()));
    }
    if let Some(b) = bounds {
        if b.len() != n {
            return Err(OptimError::InvalidBounds(format!(
                "{} bounds for {n} variables",
                b.len()
            )));
        }
    }
    if x0.iter().any(|v| !v.is_finite()) {
        return Err(OptimError::InvalidInput(format!(
            "starting point {x0:?} is not finite"
        )));
    }
    Ok(match bounds {
        Some(b) => (b.lower().to_vec(), b.upper().to_vec()),
        None => (vec![f64::NEG_INFINITY; n], vec![f64::INFINITY; n]),
    })
}

/// The current point with its residuals and cost.
struct Iterate {
    x: Vec<f64>,
    r: Vec<f64>,
    cost: f64,
}

/// Marquardt's damping `λ`, Nielsen's growth factor `ν` and the running column scale `D`.
struct Damping {
    lambda: f64,
    nu: f64,
    scale: Vec<f64>,
}

impl Damping {
    /// Updates the running scale from the diagonal of `JᵀJ` (Moré 1978) and sets the first
    /// damping relative to its largest element.
    fn rescale(&mut self, jtj: &[Vec<f64>], initial_damping: f64) {
        let n = jtj.len();
        let max_diag = (0..n).map(|a| jtj[a][a]).fold(0.0f64, f64::max);
        for a in 0..n {
            self.scale[a] = self.scale[a].max(jtj[a][a]).max(1e-300);
        }
        if self.lambda == 0.0 {
            self.lambda = initial_damping * max_diag.max(1e-300)
                / self
                    .scale
                    .iter()
                    .cloned()
                    .fold(0.0f64, f64::max)
                    .max(1e-300);
            self.lambda = self.lambda.max(1e-300);
        }
    }

    /// Raises the damping after a rejected step (Nielsen); `false` once it has run away.
    fn raise(&mut self) -> bool {
        self.lambda *= self.nu;
        self.nu *= 2.0;
        self.lambda <= 1e300 && self.lambda.is_finite()
    }
}

/// The residual function with the box, the settings and the evaluation bookkeeping.
struct Problem<'a, F> {
    residuals: &'a F,
    lower: Vec<f64>,
    upper: Vec<f64>,
    settings: &'a LeastSquaresSettings,
    evaluations: AtomicUsize,
    m_expected: OnceLock<usize>,
}

impl<F> Problem<'_, F> {
    /// Clips `x` into the box.
    fn project(&self, x: &mut [f64]) {
        for j in 0..x.len() {
            x[j] = x[j].clamp(self.lower[j], self.upper[j]);
        }
    }

    /// The free set: every variable except those fixed by equal bounds and those on a bound
    /// with the descent direction `−g` pointing out of the box.
    fn free_set(&self, x: &[f64], g: &[f64]) -> Vec<usize> {
        (0..x.len())
            .filter(|&a| {
                let blocked_low = x[a] <= self.lower[a] && g[a] > 0.0;
                let blocked_up = x[a] >= self.upper[a] && g[a] < 0.0;
                let fixed = self.lower[a] == self.upper[a];
                !(blocked_low || blocked_up || fixed)
            })
            .collect()
    }

    /// Evaluates the residuals at `x`, checking their number and finiteness.
    fn eval<E>(&self, x: &[f64]) -> Result<Vec<f64>, OptimError>
    where
        F: Fn(&[f64]) -> Result<Vec<f64>, E>,
        E: std::error::Error + Send + Sync + 'static,
    {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let r = (self.residuals)(x).map_err(|e| OptimError::EvaluationFailed {
            design: x.to_vec(),
            source: Box::new(e),
        })?;
        let m = *self.m_expected.get_or_init(|| r.len());
        if r.is_empty() || r.len() != m {
            return Err(OptimError::InvalidEvaluation {
                design: x.to_vec(),
                reason: format!("returned {} residuals, expected {m} (at least 1)", r.len()),
            });
        }
        if let Some(i) = r.iter().position(|v| !v.is_finite()) {
            return Err(OptimError::InvalidEvaluation {
                design: x.to_vec(),
                reason: format!("residual {i} is {}", r[i]),
            });
        }
        Ok(r)
    }

    /// Finite-difference Jacobian at `x` (residuals `r`), rows = residuals.
    fn jacobian<E>(&self, x: &[f64], r: &[f64]) -> Result<Vec<Vec<f64>>, OptimError>
    where
        F: Fn(&[f64]) -> Result<Vec<f64>, E> + Sync,
        E: std::error::Error + Send + Sync + 'static,
    {
        let n = x.len();
        let column = |j: usize| self.column(x, r, j);
        let columns: Vec<Vec<f64>> = if self.settings.parallel {
            (0..n)
                .into_par_iter()
                .map(column)
                .collect::<Result<_, _>>()?
        } else {
            (0..n).map(column).collect::<Result<_, _>>()?
        };
        Ok((0..r.len())
            .map(|i| columns.iter().map(|c| c[i]).collect())
            .collect())
    }

    /// Column `j` of the finite-difference Jacobian: central when asked for and there is room
    /// on both sides, otherwise one-sided into the box (a fixed variable gets a zero column).
    fn column<E>(&self, x: &[f64], r: &[f64], j: usize) -> Result<Vec<f64>, OptimError>
    where
        F: Fn(&[f64]) -> Result<Vec<f64>, E>,
        E: std::error::Error + Send + Sync + 'static,
    {
        let h = self.settings.fd_step * x[j].abs().max(1.0);
        let room_up = self.upper[j] - x[j];
        let room_down = x[j] - self.lower[j];
        if self.settings.central_differences && room_up >= h && room_down >= h {
            let mut xp = x.to_vec();
            xp[j] = x[j] + h;
            let mut xm = x.to_vec();
            xm[j] = x[j] - h;
            let rp = self.eval(&xp)?;
            let rm = self.eval(&xm)?;
            return Ok(rp
                .iter()
                .zip(&rm)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect());
        }
        let step = if room_up >= h {
            h
        } else if room_down >= h {
            -h
        } else if room_up >= room_down {
            room_up
        } else {
            -room_down
        };
        if step == 0.0 {
            return Ok(vec![0.0; r.len()]);
        }
        let mut xs = x.to_vec();
        xs[j] = x[j] + step;
        let step = xs[j] - x[j];
        let rs = self.eval(&xs)?;
        Ok(rs.iter().zip(r).map(|(a, b)| (a - b) / step).collect())
    }

    /// The inner loop: raises the damping until a step lowers the cost, and moves `it` there.
    /// Returns whether a step was accepted and the stopping test that held, if any.
    fn damped_step<E>(
        &self,
        it: &mut Iterate,
        d: &mut Damping,
        j: &[Vec<f64>],
        jtj: &[Vec<f64>],
        g: &[f64],
        free: &[usize],
    ) -> Result<(bool, Option<Convergence>), OptimError>
    where
        F: Fn(&[f64]) -> Result<Vec<f64>, E>,
        E: std::error::Error + Send + Sync + 'static,
    {
        let tol = self.settings.step_tolerance;
        loop {
            let Some(delta_free) = solve_damped(jtj, g, free, d) else {
                if !d.raise() {
                    return Ok((false, Some(Convergence::NoProgress)));
                }
                continue;
            };
            let mut x_new = it.x.clone();
            for (p, &ap) in free.iter().enumerate() {
                x_new[ap] += delta_free[p];
            }
            self.project(&mut x_new);
            let delta: Vec<f64> = x_new.iter().zip(&it.x).map(|(a, b)| a - b).collect();
            let step_norm = norm(&delta);
            if step_norm <= tol * (norm(&it.x) + tol) {
                return Ok((false, Some(Convergence::Step)));
            }
            let predicted = it.cost - predicted_cost(j, &it.r, &delta);
            let r_new = self.eval(&x_new)?;
            let cost_new = cost_of(&r_new);
            let actual = it.cost - cost_new;
            let rho = if predicted > 0.0 {
                actual / predicted
            } else {
                -1.0
            };
            if actual > 0.0 && rho > 0.0 {
                let relative_actual = actual / it.cost;
                let relative_predicted = predicted / it.cost;
                *it = Iterate {
                    x: x_new,
                    r: r_new,
                    cost: cost_new,
                };
                d.lambda *= (1.0 / 3.0f64).max(1.0 - (2.0 * rho - 1.0).powi(3));
                d.nu = 2.0;
                let cost_tol = self.settings.cost_tolerance;
                let stop = if relative_actual <= cost_tol && relative_predicted <= cost_tol {
                    Some(Convergence::Cost)
                } else if step_norm <= tol * (norm(&it.x) + tol) {
                    Some(Convergence::Step)
                } else {
                    None
                };
                return Ok((true, stop));
            }
            if !d.raise() || d.nu > 1e300 {
                return Ok((false, Some(Convergence::NoProgress)));
            }
        }
    }
}

/// `½ Σ r_i²`.
fn cost_of(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|v| v * v).sum::<f64>()
}

/// The normal equations' matrix `JᵀJ` and the gradient `g = Jᵀr`.
fn normal_equations(j: &[Vec<f64>], r: &[f64], n: usize) -> (Vec<Vec<f64>>, Vec<f64>) {
    let mut jtj = vec![vec![0.0; n]; n];
    let mut g = vec![0.0; n];
    for (row, &ri) in j.iter().zip(r) {
        for a in 0..n {
            g[a] += row[a] * ri;
            for b in a..n {
                jtj[a][b] += row[a] * row[b];
            }
        }
    }
    for a in 0..n {
        for b in 0..a {
            jtj[a][b] = jtj[b][a];
        }
    }
    (jtj, g)
}

/// The gradient test's measure (MINPACK's scale-free cosine): the largest cosine between the
/// residual vector and a free Jacobian column.
fn gradient_cosine(jtj: &[Vec<f64>], g: &[f64], free: &[usize], cost: f64) -> f64 {
    let rnorm = (2.0 * cost).sqrt();
    free.iter()
        .map(|&a| {
            let cn = jtj[a][a].sqrt();
            if cn > 0.0 {
                g[a].abs() / (cn * rnorm)
            } else {
                0.0
            }
        })
        .fold(0.0f64, f64::max)
}

/// Solves the damped normal equations `(JᵀJ + λ D) δ = −g` on the free variables; `None` when
/// the matrix is not numerically positive definite.
fn solve_damped(jtj: &[Vec<f64>], g: &[f64], free: &[usize], d: &Damping) -> Option<Vec<f64>> {
    let k = free.len();
    let mut a_mat = vec![vec![0.0; k]; k];
    let mut rhs = vec![0.0; k];
    for (p, &ap) in free.iter().enumerate() {
        rhs[p] = -g[ap];
        for (q, &aq) in free.iter().enumerate() {
            a_mat[p][q] = jtj[ap][aq];
        }
        a_mat[p][p] += d.lambda * d.scale[ap];
    }
    cholesky_solve(&a_mat, &rhs)
}

/// Cost predicted by the linear model `r + J δ` at the (projected) step `δ`.
fn predicted_cost(j: &[Vec<f64>], r: &[f64], delta: &[f64]) -> f64 {
    0.5 * j
        .iter()
        .zip(r)
        .map(|(row, &ri)| {
            let v = ri + row.iter().zip(delta).map(|(a, b)| a * b).sum::<f64>();
            v * v
        })
        .sum::<f64>()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// Solves `A x = b` for a symmetric positive definite `A` by Cholesky (nalgebra); `None`
/// when `A` is not (numerically) positive definite.
fn cholesky_solve(a: &[Vec<f64>], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    let m = DMatrix::from_fn(n, n, |i, j| a[i][j]);
    let x = m.cholesky()?.solve(&DVector::from_column_slice(b));
    x.iter()
        .all(|v| v.is_finite())
        .then(|| x.as_slice().to_vec())
}

/// The eigen-decomposition of a symmetric matrix (nalgebra's symmetric QR): eigenvalues in
/// decreasing order and the matching unit eigenvectors (`vectors[k]` belongs to
/// `values[k]`). Used for singular values (`sqrt` of the eigenvalues of `JᵀJ`) and
/// pseudo-inverses in identifiability analyses.
pub fn symmetric_eigen(a: &[Vec<f64>]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = a.len();
    if n == 0 {
        return (Vec::new(), Vec::new());
    }
    let eig = DMatrix::from_fn(n, n, |i, j| a[i][j]).symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
    let values = order.iter().map(|&k| eig.eigenvalues[k]).collect();
    let vectors = order
        .iter()
        .map(|&k| eig.eigenvectors.column(k).iter().copied().collect())
        .collect();
    (values, vectors)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    fn settings() -> LeastSquaresSettings {
        LeastSquaresSettings::default()
    }

    #[test]
    fn rosenbrock_as_least_squares() {
        // r = (10 (y − x²), 1 − x): minimum 0 at (1, 1).
        let f = |p: &[f64]| -> Result<Vec<f64>, Infallible> {
            Ok(vec![10.0 * (p[1] - p[0] * p[0]), 1.0 - p[0]])
        };
        let fit = levenberg_marquardt(f, &[-1.2, 1.0], None, &settings()).unwrap();
        assert!((fit.x[0] - 1.0).abs() < 1e-6, "{:?}", fit);
        assert!((fit.x[1] - 1.0).abs() < 1e-6, "{:?}", fit);
        assert!(fit.cost < 1e-12);
        assert!(fit.reason.converged());
        assert!(fit.initial_cost > 1.0);
    }

    #[test]
    fn linear_least_squares_known_solution() {
        // Overdetermined: fit y = a + b t + c t² to noisy-free data plus a known
        // perpendicular residual; compare with the normal-equation solution.
        let t: Vec<f64> = (0..8).map(|i| i as f64 * 0.5).collect();
        let y: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(i, &t)| 1.5 - 0.7 * t + 0.2 * t * t + if i % 2 == 0 { 0.1 } else { -0.1 })
            .collect();
        let f = |p: &[f64]| -> Result<Vec<f64>, Infallible> {
            Ok(t.iter()
                .zip(&y)
                .map(|(&t, &y)| p[0] + p[1] * t + p[2] * t * t - y)
                .collect())
        };
        let fit = levenberg_marquardt(f, &[0.0, 0.0, 0.0], None, &settings()).unwrap();
        // Normal equations solved directly.
        let mut ata = vec![vec![0.0; 3]; 3];
        let mut aty = vec![0.0; 3];
        for (&t, &y) in t.iter().zip(&y) {
            let row = [1.0, t, t * t];
            for a in 0..3 {
                aty[a] += row[a] * y;
                for b in 0..3 {
                    ata[a][b] += row[a] * row[b];
                }
            }
        }
        let exact = cholesky_solve(&ata, &aty).unwrap();
        for k in 0..3 {
            assert!(
                (fit.x[k] - exact[k]).abs() < 1e-7,
                "{:?} vs {exact:?}",
                fit.x
            );
        }
        // The Jacobian of a linear model is exact even by finite differences.
        assert!((fit.jacobian[3][2] - t[3] * t[3]).abs() < 1e-5);
    }

    #[test]
    fn exponential_fit_recovers_parameters() {
        // y = A exp(−k t) + c.
        let (a, k, c) = (3.0, 0.8, 0.5);
        let t: Vec<f64> = (0..20).map(|i| i as f64 * 0.3).collect();
        let y: Vec<f64> = t.iter().map(|&t| a * (-k * t).exp() + c).collect();
        let f = |p: &[f64]| -> Result<Vec<f64>, Infallible> {
            Ok(t.iter()
                .zip(&y)
                .map(|(&t, &y)| p[0] * (-p[1] * t).exp() + p[2] - y)
                .collect())
        };
        for parallel in [true, false] {
            for central in [false, true] {
                let s = LeastSquaresSettings {
                    parallel,
                    central_differences: central,
                    ..settings()
                };
                let fit = levenberg_marquardt(f, &[1.0, 0.2, 0.0], None, &s).unwrap();
                assert!((fit.x[0] - a).abs() < 1e-6, "{:?}", fit.x);
                assert!((fit.x[1] - k).abs() < 1e-6, "{:?}", fit.x);
                assert!((fit.x[2] - c).abs() < 1e-6, "{:?}", fit.x);
            }
        }
    }

    #[test]
    fn bounds_active_at_the_solution() {
        // Unconstrained minimum at (2, −1); the box x ≤ 1, y ≥ 0 makes both bounds active.
        let f = |p: &[f64]| -> Result<Vec<f64>, Infallible> {
            Ok(vec![p[0] - 2.0, p[1] + 1.0, 0.1 * (p[0] + p[1])])
        };
        let bounds = Bounds::new(vec![-5.0, 0.0], vec![1.0, 5.0]).unwrap();
        let fit = levenberg_marquardt(f, &[0.0, 3.0], Some(&bounds), &settings()).unwrap();
        assert!((fit.x[0] - 1.0).abs() < 1e-12, "{:?}", fit);
        assert!(fit.x[1].abs() < 1e-12, "{:?}", fit);
        assert_eq!(fit.at_bound, vec![true, true]);
        assert!(fit.reason.converged());
        // One bound active, the other variable free at its constrained optimum.
        let g = |p: &[f64]| -> Result<Vec<f64>, Infallible> { Ok(vec![p[0] - 2.0, p[1] - p[0]]) };
        let fit = levenberg_marquardt(g, &[0.0, 0.0], Some(&bounds), &settings()).unwrap();
        assert!((fit.x[0] - 1.0).abs() < 1e-9 && (fit.x[1] - 1.0).abs() < 1e-6);
        assert_eq!(fit.at_bound, vec![true, false]);
    }

    #[test]
    fn nan_residual_is_an_error() {
        let f = |p: &[f64]| -> Result<Vec<f64>, Infallible> {
            Ok(vec![if p[0] > 0.5 { f64::NAN } else { p[0] - 1.0 }])
        };
        let err = levenberg_marquardt(f, &[1.0], None, &settings()).unwrap_err();
        assert!(err.to_string().contains("NaN"), "{err}");
    }

    #[test]
    fn invalid_settings_and_inputs_are_errors() {
        let f = |p: &[f64]| -> Result<Vec<f64>, Infallible> { Ok(vec![p[0]]) };
        let s = LeastSquaresSettings {
            fd_step: 0.0,
            ..settings()
        };
        assert!(levenberg_marquardt(f, &[1.0], None, &s).is_err());
        assert!(levenberg_marquardt(f, &[], None, &settings()).is_err());
        let b = Bounds::uniform(2, 0.0, 1.0).unwrap();
        assert!(levenberg_marquardt(f, &[0.5], Some(&b), &settings()).is_err());
    }

    #[test]
    fn eigen_decomposition_of_a_symmetric_matrix() {
        let a = vec![
            vec![4.0, 1.0, 0.5],
            vec![1.0, 3.0, 0.2],
            vec![0.5, 0.2, 1.0],
        ];
        let (values, vectors) = symmetric_eigen(&a);
        assert!(values[0] >= values[1] && values[1] >= values[2]);
        for (lam, v) in values.iter().zip(&vectors) {
            // Unit length: `A v = λ v` alone would also hold for v = 0.
            let len: f64 = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((len - 1.0).abs() < 1e-12, "|v| = {len}");
            for i in 0..3 {
                let av: f64 = (0..3).map(|k| a[i][k] * v[k]).sum();
                assert!((av - lam * v[i]).abs() < 1e-10);
            }
        }
        // Distinct eigenvalues: the eigenvectors are mutually orthogonal.
        for p in 0..3 {
            for q in p + 1..3 {
                let dot: f64 = (0..3).map(|i| vectors[p][i] * vectors[q][i]).sum();
                assert!(dot.abs() < 1e-12, "v{p}·v{q} = {dot}");
            }
        }
        // Invariants of the characteristic polynomial: trace and determinant.
        let trace: f64 = values.iter().sum();
        assert!((trace - 8.0).abs() < 1e-12);
        let det = 4.0 * (3.0 * 1.0 - 0.2 * 0.2) - 1.0 * (1.0 * 1.0 - 0.2 * 0.5)
            + 0.5 * (1.0 * 0.2 - 3.0 * 0.5);
        let product: f64 = values.iter().product();
        assert!((product - det).abs() < 1e-10, "{product} vs {det}");
    }
}
