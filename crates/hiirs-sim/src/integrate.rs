//! The stiff integrator of the time-domain model: diffsol's adaptive variable-order BDF
//! (orders 1–5, the NDF formulas of Shampine & Reichelt 1997 in the backward-difference
//! form of Byrne & Hindmarsh 1975, simplified Newton on a reused iteration matrix), driven
//! here on any [`Ode`].
//!
//! This module is only the adapter between the model and diffsol: the right-hand side, a
//! finite-difference Jacobian, the tolerances, a largest step, side quantities integrated
//! along (diffsol's output equations, outside the error control), the accepted steps handed to
//! the caller with diffsol's interpolant, diffsol's counters as [`Stats`] and its failures as
//! [`SimError`]. How it was chosen over the own TR-BDF2 it replaced: `docs/nonlinear.md`,
//! "diffsol".
//!
//! The Jacobian is taken by finite differences, over column groups when the system declares
//! which states each derivative reads ([`Ode::jacobian_pattern`], [`crate::jacobian`]: 10
//! right-hand sides for the HIIRS's 25 states), column by column otherwise (`n + 1`), with
//! dense nalgebra matrices and LU. (diffsol's own sparsity detection propagates NaNs through
//! the right-hand side, which the model's valve branches `if Δp > p_c` defeat.)

use std::cell::{Cell, RefCell};

use diffsol::{
    error::{DiffsolError, OdeSolverError},
    NalgebraLU, NalgebraMat, NalgebraVec, OdeBuilder, OdeEquations, OdeSolverMethod,
    OdeSolverStopReason, Op, Vector, VectorCommon,
};

use crate::jacobian::GroupedJacobian;
use crate::SimError;

/// A system `ẏ = f(t, y)`.
pub trait Ode {
    /// Number of states.
    fn dim(&self) -> usize;
    /// Writes `f(t, y)` into `dy`.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
    /// Which states each derivative reads (`pattern[i]`: the `j` with `∂f_i/∂y_j` possibly
    /// non-zero), if the system knows: its Jacobian is then taken by column groups
    /// ([`crate::jacobian`]) instead of column by column.
    fn jacobian_pattern(&self) -> Option<Vec<Vec<usize>>> {
        None
    }
}

/// Counters of the work done.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts (error-test failures and Newton failures).
    pub rejected: usize,
    /// Right-hand-side evaluations (including the finite-difference Jacobians').
    pub rhs_evaluations: usize,
    /// Jacobian matrices evaluated.
    pub jacobians: usize,
    /// LU factorisations (diffsol's linear-solver setups: each a new iteration matrix).
    pub factorisations: usize,
}

/// How closely and with which steps to integrate.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance of each state (`atol_j / rtol` is also the state's scale for the
    /// finite-difference increments).
    pub atol: Vec<f64>,
    /// First step tried, s.
    pub h0: f64,
    /// Largest step, s (`f64::INFINITY` for none).
    pub h_max: f64,
    /// Smallest step before giving up, s.
    pub h_min: f64,
}

/// A function `q(t, y)` written into its last argument.
pub type Integrand<'a> = &'a dyn Fn(f64, &[f64], &mut [f64]);

/// Side quantities `q(t, y)` of dimension `dim` integrated along the solution (the
/// integrals are outside the error control).
pub struct Quadrature<'a> {
    /// Number of integrated quantities.
    pub dim: usize,
    /// Writes `q(t, y)` into its last argument.
    pub integrand: Integrand<'a>,
}

/// An accepted step `[t_start, t]`, with the solver's interpolant over it.
pub struct StepView<'a> {
    /// Start of the step, s.
    pub t_start: f64,
    /// End of the step, s.
    pub t: f64,
    interpolant: &'a dyn Fn(f64, &mut [f64]),
}

impl StepView<'_> {
    /// The state at `tau` (clamped to the step) from the BDF interpolating polynomial, of
    /// the step's order, into `out`.
    pub fn interpolate(&self, tau: f64, out: &mut [f64]) {
        (self.interpolant)(tau.clamp(self.t_start, self.t), out);
    }
}

/// The end of an integration.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The state at the end time.
    pub y: Vec<f64>,
    /// The integrals of the [`Quadrature`] over the whole interval (empty without one).
    pub integrals: Vec<f64>,
    /// Work counters.
    pub stats: Stats,
}

/// Newton's convergence test, as a fraction of the error test's weights (diffsol's default
/// is 0.2). At 0.2 the energy balance scattered up to 1.3e-3 of the road work over the 5 cm,
/// 0.5 m bump and 9.3e-4 over 8 s of TS road between runs that differed only in the
/// Jacobian's rounding; at 0.05 at most 6.6e-4 and 3.1e-4, for 18 % more right-hand sides on
/// the HIIRS road (docs/nonlinear.md, Speed).
const NEWTON_TOLERANCE: f64 = 0.05;

type M = NalgebraMat<f64>;
type V = NalgebraVec<f64>;
type LS = NalgebraLU<f64>;

/// The right-hand side as diffsol calls it: counted, guarded against non-finite arguments
/// (which are answered with NaN without calling the model, so that a diverging trial step
/// is rejected rather than handed to the model), and its finite-difference Jacobian–vector
/// products with `f(x)` cached across the columns of one Jacobian.
struct Rhs<'a, O: Ode> {
    ode: &'a O,
    /// Scale of each state for the finite-difference increment.
    scales: Vec<f64>,
    evaluations: Cell<usize>,
    /// `(t, x, f(x), valid)` of the last Jacobian point.
    cache: RefCell<(f64, Vec<f64>, Vec<f64>, bool)>,
    /// Scratch `(x + δv, f(x + δv))`.
    perturbed: RefCell<(Vec<f64>, Vec<f64>)>,
    /// With a known pattern: the column groups and the Jacobian at the cached point
    /// (row-major), valid with the cache.
    grouped: Option<RefCell<(GroupedJacobian, Vec<f64>)>>,
}

impl<O: Ode> Rhs<'_, O> {
    fn eval(&self, t: f64, x: &[f64], dy: &mut [f64]) {
        if t.is_finite() && x.iter().all(|v| v.is_finite()) {
            self.ode.rhs(t, x, dy);
        } else {
            dy.fill(f64::NAN);
        }
        self.evaluations.set(self.evaluations.get() + 1);
    }

    /// `(f(x + δv) − f(x))/δ`, with `δ = 1e-7·max(|x_j|, scale_j)` for a unit vector `e_j`
    /// (the RMS of those over the non-zeros of `v` in general).
    fn jac_mul(&self, x: &[f64], t: f64, v: &[f64], out: &mut [f64]) {
        let mut cache = self.cache.borrow_mut();
        let (ct, cx, cf, valid) = &mut *cache;
        let fresh = !(*valid && *ct == t && cx.as_slice() == x);
        if fresh {
            self.eval(t, x, cf);
            cx.copy_from_slice(x);
            *ct = t;
            *valid = true;
        }
        if let Some(grouped) = &self.grouped {
            let (groups, jac) = &mut *grouped.borrow_mut();
            if fresh {
                self.grouped_jacobian(groups, t, x, cf, jac);
            }
            multiply(jac, v, out);
            return;
        }
        let (mut size, mut norm) = (0.0f64, 0.0f64);
        for j in 0..x.len() {
            if v[j] != 0.0 {
                size += x[j].abs().max(self.scales[j]).powi(2);
                norm += v[j] * v[j];
            }
        }
        if norm == 0.0 || !norm.is_finite() {
            out.fill(if norm == 0.0 { 0.0 } else { f64::NAN });
            return;
        }
        let delta = 1e-7 * (size / norm).sqrt().max(1e-12);
        let mut scratch = self.perturbed.borrow_mut();
        let (xp, fp) = &mut *scratch;
        for j in 0..x.len() {
            xp[j] = x[j] + delta * v[j];
        }
        self.eval(t, xp, fp);
        for i in 0..out.len() {
            out[i] = (fp[i] - cf[i]) / delta;
        }
    }
}

impl<O: Ode> Rhs<'_, O> {
    /// The Jacobian at `(t, x)` by column groups (`f0 = f(t, x)`); NaN where `x` is not
    /// finite, without calling the model.
    fn grouped_jacobian(
        &self,
        groups: &mut GroupedJacobian,
        t: f64,
        x: &[f64],
        f0: &[f64],
        jac: &mut [f64],
    ) {
        if t.is_finite() && x.iter().all(|v| v.is_finite()) {
            groups.compute(self.ode, t, x, f0, jac);
        } else {
            jac.fill(f64::NAN);
        }
        let n = self.evaluations.get() + groups.evaluations();
        self.evaluations.set(n);
    }
}

/// `out = J v` for the row-major square `J` (a unit vector, as diffsol asks when it builds
/// the matrix, reads one column).
fn multiply(jac: &[f64], v: &[f64], out: &mut [f64]) {
    let n = v.len();
    let mut nonzero = v.iter().enumerate().filter(|(_, x)| **x != 0.0);
    if let (Some((j, &vj)), None) = (nonzero.next(), nonzero.next()) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = jac[i * n + j] * vj;
        }
        return;
    }
    for (i, o) in out.iter_mut().enumerate() {
        *o = jac[i * n..(i + 1) * n]
            .iter()
            .zip(v)
            .map(|(a, b)| a * b)
            .sum();
    }
}

/// The failure of a diffsol call as a [`SimError`] at time `time` with the step `step`:
/// non-finite when the state (or the right-hand side) is, otherwise the step-size failure
/// or the solver's own reason.
fn failure(error: &DiffsolError, time: f64, step: f64, finite: bool) -> SimError {
    if !finite {
        return SimError::NonFinite { time };
    }
    match error {
        DiffsolError::OdeSolverError(OdeSolverError::StepSizeTooSmall { time }) => {
            SimError::StepTooSmall { time: *time, step }
        }
        DiffsolError::OdeSolverError(OdeSolverError::TooManyNonlinearSolverFailures {
            time,
            num_failures,
        }) => SimError::NoConvergence {
            time: *time,
            reason: format!("the implicit solve failed {num_failures} times in one step"),
        },
        DiffsolError::OdeSolverError(OdeSolverError::TooManyErrorTestFailures {
            time,
            num_failures,
        }) => SimError::NoConvergence {
            time: *time,
            reason: format!("{num_failures} steps in a row failed the error test"),
        },
        other => SimError::NoConvergence {
            time,
            reason: other.to_string(),
        },
    }
}

/// Integrates `ode` from `(t0, y0)` to exactly `t_end` with diffsol's BDF, calling `on_step`
/// after each accepted step with its interpolant (outputs need not be stepped onto), and
/// integrating the `quadrature` along. Never panics on a diverging or non-finite solution:
/// those are [`SimError::NonFinite`], [`SimError::StepTooSmall`] or
/// [`SimError::NoConvergence`]. (`y0` and `settings.atol` must have the system's dimension.)
pub fn integrate<O: Ode>(
    ode: &O,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    settings: &Settings,
    quadrature: Option<Quadrature<'_>>,
    mut on_step: impl FnMut(&StepView<'_>),
) -> Result<Outcome, SimError> {
    let n = ode.dim();
    assert!(
        y0.len() == n && settings.atol.len() == n,
        "a state and tolerances of the system's dimension"
    );
    if !y0.iter().all(|v| v.is_finite()) {
        return Err(SimError::NonFinite { time: t0 });
    }
    if t_end <= t0 {
        return Ok(Outcome {
            y: y0.to_vec(),
            integrals: quadrature.map_or_else(Vec::new, |q| vec![0.0; q.dim]),
            stats: Stats::default(),
        });
    }
    let scales: Vec<f64> = settings
        .atol
        .iter()
        .map(|a| a / settings.rtol.max(1e-12))
        .collect();
    let rhs = Rhs {
        ode,
        scales: scales.clone(),
        evaluations: Cell::new(0),
        cache: RefCell::new((f64::NAN, vec![0.0; n], vec![0.0; n], false)),
        perturbed: RefCell::new((vec![0.0; n], vec![0.0; n])),
        grouped: ode.jacobian_pattern().map(|pattern| {
            let groups = GroupedJacobian::new(&pattern, scales.clone());
            RefCell::new((groups, vec![0.0; n * n]))
        }),
    };
    // Without a quadrature, one zero integral (diffsol's problem type has output equations).
    let zero = |_t: f64, _y: &[f64], q: &mut [f64]| q.fill(0.0);
    let (nq, integrand): (usize, Integrand<'_>) = match &quadrature {
        Some(q) => (q.dim, q.integrand),
        None => (1, &zero),
    };
    let mut problem = OdeBuilder::<M>::new()
        .t0(t0)
        .h0(settings.h0.min(settings.h_max))
        .rtol(settings.rtol)
        .atol(settings.atol.clone())
        .use_coloring(false)
        .integrate_out(true)
        .rhs_implicit(
            |x, _p, t, y| rhs.eval(t, x, y),
            |x, _p, t, v, y| rhs.jac_mul(x, t, v, y),
        )
        .init(|_p, _t, y| y.copy_from_slice(y0), n)
        .out_implicit(
            |x, _p, t, q| {
                if t.is_finite() && x.iter().all(|v| v.is_finite()) {
                    integrand(t, x, q);
                } else {
                    q.fill(f64::NAN);
                }
            },
            |_x, _p, _t, _v, q| q.fill(0.0),
            nq,
        )
        .turn_off_output_error_control()
        .build()
        .map_err(|e| failure(&e, t0, settings.h0, true))?;
    problem.ode_options.max_number_timesteps = usize::MAX;
    problem.ode_options.min_timestep = settings.h_min.max(f64::EPSILON);
    problem.ode_options.nonlinear_solver_tolerance = NEWTON_TOLERANCE;
    let mut solver = problem
        .bdf::<LS>()
        .map_err(|e| failure(&e, t0, settings.h0, true))?;
    let (y, integrals, mut stats) = drive(&mut solver, t0, t_end, settings.h_max, &mut on_step)?;
    drop(solver);
    stats.rhs_evaluations = rhs.evaluations.get();
    stats.jacobians = problem.eqn.rhs().statistics().number_of_matrix_evals;
    Ok(Outcome {
        y,
        integrals: if quadrature.is_some() {
            integrals
        } else {
            Vec::new()
        },
        stats,
    })
}

fn slice(v: &V) -> &[f64] {
    v.inner().as_slice()
}

/// Steps `solver` from `t0` to `t_end` with steps of at most `h_max`, handing each accepted
/// step to `on_step`; returns the final state, the integrals and the step counters.
fn drive<'a, Eqn, S>(
    solver: &mut S,
    t0: f64,
    t_end: f64,
    h_max: f64,
    on_step: &mut impl FnMut(&StepView<'_>),
) -> Result<(Vec<f64>, Vec<f64>, Stats), SimError>
where
    Eqn: OdeEquations<T = f64, V = V> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    let end_slack = 1e-9 * h_max.min(1.0);
    // The stop time set in the solver: `t_end`, or a nearer one that caps the step at `h_max`
    // (diffsol has no largest step; a stop time shortens the step to land on it).
    let mut stop = None;
    let mut t_start = t0;
    let mut scratch = V::zeros(solver.state().y.len(), *solver.state().y.context());
    loop {
        let (t, h) = (solver.state().t, solver.state().h);
        let target = if h > h_max && t + h_max < t_end - end_slack {
            t + h_max
        } else {
            t_end
        };
        if stop != Some(target) {
            solver
                .set_stop_time(target)
                .map_err(|e| failure(&e, t, h, true))?;
            stop = Some(target);
        }
        let reason = solver.step();
        let state = solver.state();
        let finite = slice(state.y).iter().all(|v| v.is_finite());
        let reason = match reason {
            Ok(r) if finite => r,
            Ok(_) => return Err(SimError::NonFinite { time: state.t }),
            Err(e) => return Err(failure(&e, state.t, state.h, finite)),
        };
        let t = state.t;
        let cell = RefCell::new(&mut scratch);
        let interpolant = |tau: f64, out: &mut [f64]| {
            let mut v = cell.borrow_mut();
            if solver.interpolate_inplace(tau, &mut v).is_ok() {
                out.copy_from_slice(slice(&v));
            } else {
                out.fill(f64::NAN);
            }
        };
        on_step(&StepView {
            t_start,
            t,
            interpolant: &interpolant,
        });
        t_start = t;
        if matches!(reason, OdeSolverStopReason::TstopReached) {
            stop = None;
            if t >= t_end - end_slack {
                break;
            }
        }
    }
    let state = solver.state();
    let s = solver.get_statistics();
    Ok((
        slice(state.y).to_vec(),
        slice(state.g).to_vec(),
        Stats {
            steps: s.number_of_steps,
            rejected: s.number_of_error_test_failures + s.number_of_nonlinear_solver_fails,
            rhs_evaluations: 0,
            jacobians: 0,
            factorisations: s.number_of_linear_solver_setups,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Prothero–Robinson: `y' = −λ(y − sin t) + cos t`, solution `sin t`, very stiff.
    struct Prothero(f64);
    impl Ode for Prothero {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = -self.0 * (y[0] - t.sin()) + t.cos();
        }
    }

    /// Harmonic oscillator: energy nearly conserved, phase accurate.
    struct Oscillator;
    impl Ode for Oscillator {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -y[0];
        }
    }

    fn settings(rtol: f64, atol: f64, n: usize, h_max: f64) -> Settings {
        Settings {
            rtol,
            atol: vec![atol; n],
            h0: 1e-4,
            h_max,
            h_min: 1e-12,
        }
    }

    #[test]
    fn stiff_problem_is_solved_with_large_steps() {
        let out = integrate(
            &Prothero(1e6),
            0.0,
            &[0.0],
            10.0,
            &settings(1e-6, 1e-8, 1, f64::INFINITY),
            None,
            |_| {},
        )
        .unwrap();
        assert!((out.y[0] - 10f64.sin()).abs() < 1e-6, "{}", out.y[0]);
        // An explicit method would need ~λ·10 = 10⁷ steps.
        assert!(out.stats.steps < 2000, "{:?}", out.stats);
    }

    #[test]
    fn oscillator_meets_the_tolerance_and_integrates_a_quadrature() {
        // ∫ y0² dt over a period = π.
        let square = |_t: f64, y: &[f64], q: &mut [f64]| q[0] = y[0] * y[0];
        let out = integrate(
            &Oscillator,
            0.0,
            &[1.0, 0.0],
            2.0 * std::f64::consts::PI,
            &settings(1e-7, 1e-9, 2, 0.1),
            Some(Quadrature {
                dim: 1,
                integrand: &square,
            }),
            |_| {},
        )
        .unwrap();
        let y = &out.y;
        assert!((y[0] - 1.0).abs() < 1e-4 && y[1].abs() < 1e-4, "{y:?}");
        let quad = out.integrals[0];
        assert!((quad - std::f64::consts::PI).abs() < 1e-4, "{quad}");
    }

    /// The interpolant between steps is as accurate as the steps: the oscillator's
    /// interpolated states match `cos t` at points that are not step ends.
    #[test]
    fn interpolated_output_meets_the_tolerance_between_steps() {
        let mut worst: f64 = 0.0;
        let mut out = [0.0; 2];
        let mut inside = 0;
        integrate(
            &Oscillator,
            0.0,
            &[1.0, 0.0],
            6.0,
            &settings(1e-8, 1e-10, 2, 0.05),
            None,
            |s| {
                for k in 1..4 {
                    let tau = s.t_start + (s.t - s.t_start) * k as f64 / 4.0;
                    s.interpolate(tau, &mut out);
                    worst = worst.max((out[0] - tau.cos()).abs());
                    inside += 1;
                }
            },
        )
        .unwrap();
        assert!(inside > 30);
        assert!(worst < 1e-5, "{worst}");
    }

    /// No step is longer than `h_max`, and the end time is met exactly.
    #[test]
    fn steps_stay_below_the_largest_step() {
        let mut longest: f64 = 0.0;
        let mut last = 0.0;
        // Prothero at rest on its solution: the error control alone would take long steps.
        integrate(
            &Prothero(1e3),
            0.0,
            &[0.0],
            3.0,
            &settings(1e-3, 1e-3, 1, 0.01),
            None,
            |s| {
                longest = longest.max(s.t - s.t_start);
                last = s.t;
            },
        )
        .unwrap();
        assert!(longest <= 0.01 * (1.0 + 1e-9), "{longest}");
        assert_eq!(last, 3.0);
    }

    /// A right-hand side that turns non-finite is an error, not a panic or a hang.
    struct Blows;
    impl Ode for Blows {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&self, t: f64, _y: &[f64], dy: &mut [f64]) {
            dy[0] = if t < 0.5 { 1.0 } else { f64::NAN };
        }
    }

    #[test]
    fn a_non_finite_right_hand_side_is_an_error() {
        let r = integrate(
            &Blows,
            0.0,
            &[0.0],
            1.0,
            &settings(1e-6, 1e-8, 1, 0.01),
            None,
            |_| {},
        );
        assert!(
            matches!(
                r,
                Err(SimError::NonFinite { .. }
                    | SimError::StepTooSmall { .. }
                    | SimError::NoConvergence { .. })
            ),
            "{r:?}"
        );
    }

    /// A finite-time blow-up `y' = y²` from 1 (at t = 1): a step-size failure near 1.
    struct Riccati;
    impl Ode for Riccati {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[0] * y[0];
        }
    }

    #[test]
    fn a_blow_up_is_an_error_near_its_time() {
        let r = integrate(
            &Riccati,
            0.0,
            &[1.0],
            2.0,
            &settings(1e-6, 1e-8, 1, 0.1),
            None,
            |_| {},
        );
        match r {
            Err(
                SimError::NonFinite { time }
                | SimError::StepTooSmall { time, .. }
                | SimError::NoConvergence { time, .. },
            ) => assert!((time - 1.0).abs() < 0.05, "{time}"),
            other => panic!("{other:?}"),
        }
    }
}
