//! The hand-over to diffsol's BDF: the problem built from the adapter (right-hand side,
//! Jacobian–vector products, tolerances, the side quantities as output equations outside the
//! error control), Newton's tolerance, a largest step by stop times, the accepted steps handed
//! to the caller with diffsol's interpolant, diffsol's counters as [`Stats`] and its failures
//! as [`SimError`].

use std::cell::RefCell;

use diffsol::{
    error::{DiffsolError, OdeSolverError},
    NalgebraLU, NalgebraMat, NalgebraVec, OdeBuilder, OdeEquations, OdeSolverMethod,
    OdeSolverStopReason, Op, Vector, VectorCommon,
};

use super::rhs::all_finite;
use super::{Integrand, Job, Ode, Segment, Stats, StepView};
use crate::SimError;

pub(super) type M = NalgebraMat<f64>;
pub(super) type V = NalgebraVec<f64>;
type LS = NalgebraLU<f64>;

/// Newton's convergence test, as a fraction of the error test's weights (diffsol's default
/// is 0.2). At 0.2 the energy balance scatters up to 1.3e-3 of the road work over the 5 cm,
/// 0.5 m bump and 9.3e-4 over 8 s of TS road between runs that differ only in the Jacobian's
/// rounding; at 0.05 at most 6.6e-4 and 3.1e-4, for 18 % more right-hand sides on the HIIRS
/// road (docs/nonlinear.md, Speed).
const NEWTON_TOLERANCE: f64 = 0.05;

impl<O: Ode> Job<'_, '_, O> {
    /// Integrates from `(t0, y0)` with diffsol's BDF until `t_end`.
    pub(super) fn implicit(
        &self,
        t0: f64,
        y0: &[f64],
        on_step: &mut impl FnMut(&StepView<'_>),
    ) -> Result<Segment, SimError> {
        let (settings, rhs) = (self.settings, self.rhs);
        // Without a quadrature, one zero integral (diffsol's problem type has output equations).
        let zero = |_t: f64, _y: &[f64], _dy: &mut [f64], q: &mut [f64]| q.fill(0.0);
        let (nq, integrand): (usize, Integrand<'_>) = match self.quadrature {
            Some(q) => (q.dim, q.integrand),
            None => (1, &zero),
        };
        let fail = |e: DiffsolError| failure(&e, t0, settings.h0, true);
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
            .init(|_p, _t, y| y.copy_from_slice(y0), y0.len())
            .out_implicit(
                |x, _p, t, q| {
                    if t.is_finite() && all_finite(x) {
                        rhs.integrand_at(integrand, t, x, q);
                    } else {
                        q.fill(f64::NAN);
                    }
                },
                |_x, _p, _t, _v, q| q.fill(0.0),
                nq,
            )
            .turn_off_output_error_control()
            .build()
            .map_err(fail)?;
        problem.ode_options.max_number_timesteps = usize::MAX;
        problem.ode_options.min_timestep = settings.h_min.max(f64::EPSILON);
        problem.ode_options.nonlinear_solver_tolerance = NEWTON_TOLERANCE;
        let mut solver = problem.bdf::<LS>().map_err(fail)?;
        let mut segment = drive(&mut solver, t0, self.t_end, settings.h_max, on_step)?;
        segment.stats.implicit_steps = segment.stats.steps;
        segment.stats.jacobians = problem.eqn.rhs().statistics().number_of_matrix_evals;
        Ok(segment)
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

pub(super) fn slice(v: &V) -> &[f64] {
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
) -> Result<Segment, SimError>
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
    Ok(segment(solver))
}

/// Where `solver` stands at the end: its state, integrals and counters.
fn segment<'a, Eqn, S>(solver: &S) -> Segment
where
    Eqn: OdeEquations<T = f64, V = V> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    let state = solver.state();
    let s = solver.get_statistics();
    Segment {
        y: slice(state.y).to_vec(),
        integrals: slice(state.g).to_vec(),
        stats: Stats {
            steps: s.number_of_steps,
            rejected: s.number_of_error_test_failures + s.number_of_nonlinear_solver_fails,
            rhs_evaluations: 0,
            jacobians: 0,
            factorisations: s.number_of_linear_solver_setups,
            implicit_steps: 0,
        },
        stiff_at: None,
    }
}
