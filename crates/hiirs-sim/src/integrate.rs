//! The integrator of the time-domain model, driven here on any [`Ode`]: the explicit
//! Bogacki–Shampine 3(2) pair, stepped as diffsol's explicit Runge–Kutta solver steps it but
//! on plain slices (`explicit`: a test holds the two to the same steps), SSPRK(4,3) where
//! those steps are held by stability and four stages cost less (`Stiffness`), and diffsol's
//! adaptive variable-order BDF (orders 1–5, the NDF formulas of Shampine & Reichelt 1997 in
//! the backward-difference form of Byrne & Hindmarsh 1975, simplified Newton on a reused
//! iteration matrix) where the explicit method proves stiff.
//!
//! The explicit method's steps are held inside its stability region by the eigenvalues of the
//! Jacobian (re-estimated every [`STABLE_STEP_EVERY`] steps), so that a state at rest stays at
//! rest; once they average less than [`Settings::explicit_step_floor`] over
//! [`STIFFNESS_WINDOW`] steps, or the explicit method cannot step on, the run goes on with the
//! BDF from the last accepted step. (On the HIIRS road the explicit steps are held by the
//! stability of the fast node pressures, 0.2 ms, about what the BDF's error control asks there,
//! and cost a third as much: `docs/nonlinear.md`, Speed.)
//!
//! Besides the explicit steps, this module is the adapter between the model and diffsol's
//! BDF: the right-hand side, a finite-difference Jacobian, the tolerances, a largest step,
//! side quantities integrated along (diffsol's output equations, outside the error control),
//! the accepted steps handed to the caller with diffsol's interpolant, diffsol's counters as
//! [`Stats`] and its failures as [`SimError`]. How the BDF was chosen over the own TR-BDF2 it
//! replaced: `docs/nonlinear.md`, "diffsol".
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
use explicit::{Explicit, Pair, BOGACKI_SHAMPINE, SSPRK43};
use num_complex::Complex64;

mod explicit;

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
    /// Accepted steps of the implicit BDF (the rest are the explicit method's; all of them when
    /// the explicit method proved stiff at once or was not used).
    pub implicit_steps: usize,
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
    /// The run begins on the explicit method and goes on with the BDF once the explicit
    /// steps average less than this over [`STIFFNESS_WINDOW`] accepted steps, s
    /// (`f64::INFINITY`: the BDF from the start; 0: explicit unless it cannot step on).
    pub explicit_step_floor: f64,
}

/// A function `q(t, y)` written into its last argument; the third is scratch of the system's
/// dimension, where a [`Quadrature::with_derivatives`] integrand leaves `f(t, y)`.
pub type Integrand<'a> = &'a dyn Fn(f64, &[f64], &mut [f64], &mut [f64]);

/// Side quantities `q(t, y)` of dimension `dim` integrated along the solution (the
/// integrals are outside the error control).
pub struct Quadrature<'a> {
    /// Number of integrated quantities.
    pub dim: usize,
    /// Writes `q(t, y)` into its last argument.
    pub integrand: Integrand<'a>,
    /// The integrand also leaves the right-hand side `f(t, y)`, bit for bit [`Ode::rhs`], in
    /// its third argument, so the two are evaluated at once (an explicit method asks for both
    /// at every stage).
    pub with_derivatives: bool,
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
    /// The state at `tau` (clamped to the step) into `out`, from the method's interpolant:
    /// the explicit steps' cubic Hermite, or the BDF's polynomial of the step's order.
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

/// The explicit method's step-size controller, diffsol's `(integral, proportional)` gains
/// over the order + 1: Gustafsson's PI controller (ACM TOMS 17, 1991), made for explicit
/// methods whose steps sit at their stability limit, where the plain controller oscillates
/// (on the HIIRS road it halves the rejected steps, 44,189 to 24,138; `docs/nonlinear.md`).
const EXPLICIT_PI: (f64, f64) = (0.3, 0.4);

/// Accepted steps over which the explicit method's mean step is judged against
/// [`Settings::explicit_step_floor`].
pub const STIFFNESS_WINDOW: usize = 1000;

/// The share of the stability region's radius the explicit steps are held to.
const STABILITY_MARGIN: f64 = 0.9;

/// Accepted explicit steps between two estimates of the stable step (each a Jacobian, about
/// 10 right-hand sides for the HIIRS, and the eigenvalues of a 25 × 25 matrix). Between two,
/// a mode that stiffens (a valve opening) is met by the error control as before. On the
/// HIIRS road every 50 steps cost 1.8× the time of every 200; 200, 500 and 1000 take the same
/// steps (345k–349k), and 1000 runs 4 % fewer instructions than 500 (the eigenvalues were 7 %
/// of the time at 500).
pub const STABLE_STEP_EVERY: usize = 1000;

/// Relative tolerance of the eigenvalues' QR iteration: the step needs them to about 1 %.
const EIGENVALUE_TOLERANCE: f64 = 1e-6;

/// The stability region's radius at angle `theta` (radians, from the positive real axis) in
/// the left half-plane, from `radii` (θ = 90°, 95°, …, 180°): the smaller of the two
/// tabulated neighbours.
fn stability_radius(radii: &[f64; 19], theta: f64) -> f64 {
    let k = ((theta.to_degrees() - 90.0) / 5.0).clamp(0.0, 18.0);
    radii[k.floor() as usize].min(radii[k.ceil() as usize])
}

/// The longest step of `pair` that keeps each of the decaying `modes` inside its stability
/// region, with a margin ([`STABILITY_MARGIN`]).
fn stable_step(pair: &Pair, modes: &[Complex64]) -> f64 {
    modes
        .iter()
        .map(|l| {
            STABILITY_MARGIN * stability_radius(&pair.radii, l.im.abs().atan2(l.re)) / l.norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The decaying modes of the system linearised at `(t, y)`, given `f(t, y)`.
type Modes<'r> = &'r dyn Fn(f64, &[f64], &[f64]) -> Vec<Complex64>;

/// The last window's mean step at least this share of the three-stage pair's stable step:
/// its steps are held by its stability, and the four-stage pair is tried for a window.
const STABILITY_HELD: f64 = 0.8;

/// Windows of [`STABLE_STEP_EVERY`] steps after which a pair's measured cost is stale and
/// the other pair is tried again.
const TRIAL_EVERY: usize = 16;

/// What a pair cost in its last window: right-hand sides per unit of time, and the window it
/// was measured in.
#[derive(Clone, Copy)]
struct Cost {
    rate: f64,
    window: usize,
}

/// Watches an explicit method's accepted steps: holds them inside its stability region by
/// the Jacobian's eigenvalues (so that the error control does not find the limit by overshooting
/// it, which leaves noise at the tolerance's size in the stiff states), picks the pair for
/// the next window of steps, and finds it stiff for the problem once the last
/// [`STIFFNESS_WINDOW`] steps average less than `floor` (its steps are then held by its
/// stability, not by the accuracy asked, and the BDF does the same work for less).
///
/// The pair: Bogacki–Shampine, unless its steps are held by its stability; then SSPRK(4,3),
/// whose stability interval on the negative real axis is twice as long for four right-hand
/// sides a step instead of three, is tried for a window, and the run goes on with whichever
/// cost fewer right-hand sides per unit of time in its last window, trying the other again
/// after [`TRIAL_EVERY`] windows (on the HIIRS road the four stages pay, on a forced fast mode
/// they do not: their error estimate holds them below their stability limit).
struct Stiffness<'r> {
    floor: f64,
    ends: std::collections::VecDeque<f64>,
    modes: Modes<'r>,
    pair: &'static Pair,
    cap: f64,
    since: usize,
    /// Windows so far, and where the current one began: time and evaluations.
    window: usize,
    start: (f64, usize),
    /// The last measured cost of the three- and the four-stage pair.
    costs: [Option<Cost>; 2],
}

impl<'r> Stiffness<'r> {
    /// Watches steps from `t0` on, held by the stability of the decaying `modes`.
    fn new(floor: f64, t0: f64, modes: Modes<'r>) -> Self {
        let mut ends = std::collections::VecDeque::with_capacity(STIFFNESS_WINDOW + 1);
        ends.push_back(t0);
        Stiffness {
            floor,
            ends,
            modes,
            pair: &BOGACKI_SHAMPINE,
            cap: f64::INFINITY,
            since: 0,
            window: 0,
            start: (t0, 0),
            costs: [None, None],
        }
    }

    /// The pair to step with from `(t, y)` (`dy = f(t, y)`, `evaluations` right-hand sides
    /// so far) and its longest stable step, both re-estimated every [`STABLE_STEP_EVERY`]
    /// steps.
    fn stable_step(
        &mut self,
        t: f64,
        y: &[f64],
        dy: &[f64],
        evaluations: usize,
    ) -> (&'static Pair, f64) {
        if self.since == 0 {
            let modes = (self.modes)(t, y, dy);
            self.pair = self.next_pair(t, evaluations, &modes);
            self.cap = stable_step(self.pair, &modes);
        }
        self.since = (self.since + 1) % STABLE_STEP_EVERY;
        (self.pair, self.cap)
    }

    /// The pair for the next window, from the one that ends at `t` after `evaluations`.
    fn next_pair(&mut self, t: f64, evaluations: usize, modes: &[Complex64]) -> &'static Pair {
        let (t0, e0) = std::mem::replace(&mut self.start, (t, evaluations));
        if t <= t0 {
            return self.pair;
        }
        let four = usize::from(std::ptr::eq(self.pair, &SSPRK43));
        let rate = (evaluations - e0) as f64 / (t - t0);
        self.costs[four] = Some(Cost {
            rate,
            window: self.window,
        });
        self.window += 1;
        let other = match self.costs[1 - four] {
            Some(c) if self.window - c.window <= TRIAL_EVERY => Some(c.rate),
            _ => None,
        };
        let try_other = match other {
            Some(r) => r < rate,
            // Four stages are worth a trial only where three are held by stability.
            None if four == 1 => true,
            None => {
                let mean = (t - t0) / STABLE_STEP_EVERY as f64;
                mean >= STABILITY_HELD * stable_step(&BOGACKI_SHAMPINE, modes)
            }
        };
        match (try_other, four) {
            (true, 1) | (false, 0) => &BOGACKI_SHAMPINE,
            _ => &SSPRK43,
        }
    }

    /// Records the step ending at `t`; whether the window's mean step is below the floor.
    fn is_stiff_after(&mut self, t: f64) -> bool {
        self.ends.push_back(t);
        if self.ends.len() <= STIFFNESS_WINDOW {
            return false;
        }
        let first = self.ends.pop_front().unwrap_or(t);
        (t - first) / (STIFFNESS_WINDOW as f64) < self.floor
    }
}

type M = NalgebraMat<f64>;
type V = NalgebraVec<f64>;
type LS = NalgebraLU<f64>;

/// A function's last value `(t, y, q, valid)`.
type LastValue = (f64, Vec<f64>, Vec<f64>, bool);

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
    /// The integrand that also gives the derivatives, and its last value.
    joint: Option<(Integrand<'a>, RefCell<LastValue>)>,
}

impl<O: Ode> Rhs<'_, O> {
    fn eval(&self, t: f64, x: &[f64], dy: &mut [f64]) {
        if t.is_finite() && all_finite(x) {
            match &self.joint {
                Some((integrand, last)) => {
                    let (lt, lx, lq, valid) = &mut *last.borrow_mut();
                    integrand(t, x, dy, lq);
                    (*lt, *valid) = (t, true);
                    lx.copy_from_slice(x);
                }
                None => self.ode.rhs(t, x, dy),
            }
        } else {
            dy.fill(f64::NAN);
        }
        self.evaluations.set(self.evaluations.get() + 1);
    }

    /// `f(t, x)` into `dy` and `q(t, x)` into `q` (`joint`: the integrand gives both), guarded
    /// and counted as [`Rhs::eval`].
    fn eval_with(
        &self,
        integrand: Integrand<'_>,
        joint: bool,
        t: f64,
        x: &[f64],
        dy: &mut [f64],
        q: &mut [f64],
    ) {
        if !(t.is_finite() && all_finite(x)) {
            dy.fill(f64::NAN);
            q.fill(f64::NAN);
        } else if joint {
            integrand(t, x, dy, q);
        } else {
            self.ode.rhs(t, x, dy);
            self.integrand_at(integrand, t, x, q);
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
    /// The finite-difference Jacobian at `(t, x)` (`f0 = f(t, x)`) in the states' scales,
    /// `D⁻¹ J D` (the same eigenvalues, far better balanced).
    fn scaled_jacobian(&self, t: f64, x: &[f64], f0: &[f64]) -> nalgebra::DMatrix<f64> {
        let n = x.len();
        let mut jac = vec![0.0; n * n];
        match &self.grouped {
            Some(grouped) => {
                let (groups, _) = &mut *grouped.borrow_mut();
                self.grouped_jacobian(groups, t, x, f0, &mut jac);
            }
            // Column by column, by the products diffsol asks for.
            None => {
                let (mut unit, mut column) = (vec![0.0; n], vec![0.0; n]);
                for j in 0..n {
                    unit[j] = 1.0;
                    self.jac_mul(x, t, &unit, &mut column);
                    unit[j] = 0.0;
                    for i in 0..n {
                        jac[i * n + j] = column[i];
                    }
                }
            }
        }
        let s = &self.scales;
        nalgebra::DMatrix::from_fn(n, n, |i, j| jac[i * n + j] * s[j] / s[i])
    }

    /// The decaying modes at `(t, x)`: the eigenvalues of the Jacobian with a negative real
    /// part, or, should they not converge, its Gershgorin bound as a point on the imaginary
    /// axis (where the stability regions are narrowest); none where the Jacobian is not finite.
    fn modes(&self, t: f64, x: &[f64], f0: &[f64]) -> Vec<Complex64> {
        let jac = self.scaled_jacobian(t, x, f0);
        if !jac.iter().all(|v| v.is_finite()) {
            return Vec::new();
        }
        match nalgebra::Schur::try_new(jac.clone(), EIGENVALUE_TOLERANCE, 1000) {
            Some(schur) => schur
                .complex_eigenvalues()
                .iter()
                .filter(|l| l.re < 0.0)
                .copied()
                .collect(),
            None => {
                let rows = jac
                    .row_iter()
                    .map(|r| r.iter().map(|v| v.abs()).sum::<f64>());
                let bound = rows.fold(0.0, f64::max);
                (bound > 0.0)
                    .then(|| Complex64::new(0.0, bound))
                    .into_iter()
                    .collect()
            }
        }
    }

    /// `q(t, y)`: the joint evaluation's if it was at this `(t, y)`, else a new one.
    fn integrand_at(&self, integrand: Integrand<'_>, t: f64, x: &[f64], q: &mut [f64]) {
        if let Some((_, last)) = &self.joint {
            let (lt, lx, lq, valid) = &*last.borrow();
            if *valid && *lt == t && lx.as_slice() == x {
                q.copy_from_slice(lq);
                return;
            }
        }
        let mut scratch = self.perturbed.borrow_mut();
        integrand(t, x, &mut scratch.1, q);
    }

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
        if t.is_finite() && all_finite(x) {
            groups.compute(self.ode, t, x, f0, jac);
        } else {
            jac.fill(f64::NAN);
        }
        let n = self.evaluations.get() + groups.evaluations();
        self.evaluations.set(n);
    }
}

/// Whether every element of `x` is finite (counting those that are not, which unlike a
/// search for the first runs in vector registers: it is done at every evaluation).
fn all_finite(x: &[f64]) -> bool {
    x.iter().filter(|v| !v.is_finite()).count() == 0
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

/// Integrates `ode` from `(t0, y0)` to exactly `t_end`, calling `on_step` after each accepted
/// step with its interpolant (outputs need not be stepped onto), and integrating the
/// `quadrature` along. The run starts on the explicit Bogacki–Shampine 3(2) (SSPRK(4,3) for
/// the windows of steps where that costs less) and goes on with diffsol's BDF from the first
/// point where it proves stiff (the module's documentation).
/// Never panics on a diverging or non-finite solution: those are [`SimError::NonFinite`],
/// [`SimError::StepTooSmall`] or [`SimError::NoConvergence`]. (`y0` and `settings.atol` must
/// have the system's dimension.)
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
    let rhs = Rhs::new(ode, settings, quadrature.as_ref());
    let job = Job {
        rhs: &rhs,
        settings,
        quadrature: quadrature.as_ref(),
        t_end,
    };
    let first = if settings.explicit_step_floor == f64::INFINITY {
        Method::Implicit
    } else {
        Method::Explicit
    };
    let mut end = job.run(first, t0, y0, &mut on_step)?;
    if let Some(t) = end.stiff_at {
        let implicit = job.run(Method::Implicit, t, &end.y.clone(), &mut on_step)?;
        end = Segment {
            integrals: end
                .integrals
                .iter()
                .zip(&implicit.integrals)
                .map(|(a, b)| a + b)
                .collect(),
            stats: Stats {
                steps: end.stats.steps + implicit.stats.steps,
                rejected: end.stats.rejected + implicit.stats.rejected,
                jacobians: implicit.stats.jacobians,
                factorisations: implicit.stats.factorisations,
                implicit_steps: implicit.stats.steps,
                rhs_evaluations: 0,
            },
            ..implicit
        };
    }
    end.stats.rhs_evaluations = rhs.evaluations.get();
    Ok(Outcome {
        y: end.y,
        integrals: if quadrature.is_some() {
            end.integrals
        } else {
            Vec::new()
        },
        stats: end.stats,
    })
}

/// The two methods of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Method {
    /// Bogacki–Shampine 3(2) or SSPRK(4,3), watched for stiffness.
    Explicit,
    /// diffsol's BDF.
    Implicit,
}

/// What one method integrated: to `t_end`, or to `stiff_at` where the explicit method stopped.
struct Segment {
    y: Vec<f64>,
    integrals: Vec<f64>,
    stats: Stats,
    stiff_at: Option<f64>,
}

/// One integration's fixed parts, shared by its explicit and implicit segments.
struct Job<'j, 'q, O: Ode> {
    rhs: &'j Rhs<'q, O>,
    settings: &'j Settings,
    quadrature: Option<&'j Quadrature<'q>>,
    t_end: f64,
}

impl<O: Ode> Job<'_, '_, O> {
    /// Integrates from `(t0, y0)` with `method` until `t_end` (or, explicitly, until stiff).
    fn run(
        &self,
        method: Method,
        t0: f64,
        y0: &[f64],
        on_step: &mut impl FnMut(&StepView<'_>),
    ) -> Result<Segment, SimError> {
        let (settings, rhs) = (self.settings, self.rhs);
        match method {
            Method::Explicit => {
                let modes = |t: f64, y: &[f64], f0: &[f64]| rhs.modes(t, y, f0);
                let stiffness = Stiffness::new(settings.explicit_step_floor, t0, &modes);
                Explicit::new(rhs, self.quadrature, settings)
                    .run(t0, y0, self.t_end, stiffness, on_step)
            }
            Method::Implicit => self.implicit(t0, y0, on_step),
        }
    }

    /// Integrates from `(t0, y0)` with diffsol's BDF until `t_end`.
    fn implicit(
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

impl<'a, O: Ode> Rhs<'a, O> {
    /// The adapter of `ode` at these tolerances (their `atol/rtol` are the states' scales).
    fn new(ode: &'a O, settings: &Settings, quadrature: Option<&Quadrature<'a>>) -> Self {
        let n = ode.dim();
        let scales: Vec<f64> = settings
            .atol
            .iter()
            .map(|a| a / settings.rtol.max(1e-12))
            .collect();
        Rhs {
            ode,
            scales: scales.clone(),
            evaluations: Cell::new(0),
            cache: RefCell::new((f64::NAN, vec![0.0; n], vec![0.0; n], false)),
            perturbed: RefCell::new((vec![0.0; n], vec![0.0; n])),
            grouped: ode.jacobian_pattern().map(|pattern| {
                let groups = GroupedJacobian::new(&pattern, scales);
                RefCell::new((groups, vec![0.0; n * n]))
            }),
            joint: quadrature.filter(|q| q.with_derivatives).map(|q| {
                let last = (f64::NAN, vec![0.0; n], vec![0.0; q.dim], false);
                (q.integrand, RefCell::new(last))
            }),
        }
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use diffsol::Tableau;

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

    /// Settings of the tests: the explicit method first, the BDF once the steps average
    /// below 1 ms (the test problems' time scale is 1 s).
    fn settings(rtol: f64, atol: f64, n: usize, h_max: f64) -> Settings {
        Settings {
            rtol,
            atol: vec![atol; n],
            h0: 1e-4,
            h_max,
            h_min: 1e-12,
            explicit_step_floor: 1e-3,
        }
    }

    /// The same settings on one method: the explicit throughout, or the BDF throughout.
    fn on(method: Method, s: Settings) -> Settings {
        let floor = match method {
            Method::Explicit => 0.0,
            Method::Implicit => f64::INFINITY,
        };
        Settings {
            explicit_step_floor: floor,
            ..s
        }
    }

    /// `R(z) = 1 + z Σ b_i Y_i` and the error estimate `E(z) = z Σ (b_i − b̂_i) Y_i` of `pair`
    /// on `y' = λy` (`z = hλ`), from its stages `Y_i = 1 + z Σ_j a_ij Y_j`.
    fn test_equation(pair: &Pair, z: Complex64) -> (Complex64, Complex64) {
        let n = pair.stages;
        let mut y = [Complex64::new(0.0, 0.0); explicit::MAX_STAGES];
        for i in 0..n {
            y[i] = 1.0 + z * (0..i).map(|j| pair.a[i][j] * y[j]).sum::<Complex64>();
        }
        let r = 1.0 + z * (0..n).map(|i| pair.b[i] * y[i]).sum::<Complex64>();
        let e = z
            * (0..n)
                .map(|i| (pair.b[i] - pair.embedded[i]) * y[i])
                .sum::<Complex64>();
        (r, e)
    }

    /// Both pairs are consistent, first same as last, third order (the four conditions), their
    /// embedded weights second order and not third, and their stability polynomials are
    /// `1 + z + z²/2 + z³/6` (three stages) and `… + z⁴/48` (SSPRK(4,3)).
    #[test]
    fn the_explicit_pairs_are_third_order_with_a_second_order_estimate() {
        for (pair, quartic) in [(&BOGACKI_SHAMPINE, 0.0), (&SSPRK43, 1.0 / 48.0)] {
            let (n, a, b, c) = (pair.stages, &pair.a, &pair.b, &pair.c);
            let dot = |u: &dyn Fn(usize) -> f64, v: &dyn Fn(usize) -> f64| -> f64 {
                (0..n).map(|i| u(i) * v(i)).sum()
            };
            let ac = |i: usize| (0..n).map(|j| a[i][j] * c[j]).sum::<f64>();
            let close = |x: f64, y: f64| (x - y).abs() < 1e-15;
            for i in 0..n {
                assert!(close(a[i].iter().sum(), c[i]), "row {i}");
                assert!(close(a[n - 1][i], b[i]), "first same as last");
            }
            assert!(close(dot(&|i| b[i], &|_| 1.0), 1.0));
            assert!(close(dot(&|i| b[i], &|i| c[i]), 0.5));
            assert!(close(dot(&|i| b[i], &|i| c[i] * c[i]), 1.0 / 3.0));
            assert!(close(dot(&|i| b[i], &ac), 1.0 / 6.0));
            let embedded = |i: usize| pair.embedded[i];
            assert!(close(dot(&embedded, &|_| 1.0), 1.0));
            assert!(close(dot(&embedded, &|i| c[i]), 0.5));
            let third = (dot(&embedded, &|i| c[i] * c[i]) - 1.0 / 3.0).abs()
                + (dot(&embedded, &ac) - 1.0 / 6.0).abs();
            assert!(third > 1e-3, "the estimate is not of second order");
            // R(z) = Σ z^k b·A^{k−1}·1.
            let mut v = vec![1.0; n];
            for want in [1.0, 0.5, 1.0 / 6.0, quartic, 0.0] {
                assert!(close(dot(&|i| b[i], &|i| v[i]), want), "{want}");
                v = (0..n)
                    .map(|i| (0..n).map(|j| a[i][j] * v[j]).sum())
                    .collect();
            }
        }
    }

    /// SSPRK(4,3)'s error estimate is `z³/24 · (1 − z/z₁)(1 − z/z₂)` with `z₁ = −3`,
    /// `z₂ = −4.6`: the plain `b̂ = 1/4`'s leading term, and zeros where its fast modes lie.
    #[test]
    fn the_four_stage_estimate_vanishes_at_the_fast_modes() {
        let e = |x: f64| test_equation(&SSPRK43, Complex64::new(x, 0.0)).1.re;
        for x in [-3.0, -4.6] {
            assert!(e(x).abs() < 1e-13, "E({x}) = {}", e(x));
        }
        for x in [-0.01f64, -1.0, -2.0, -4.0, -5.0] {
            let want = x.powi(3) / 24.0 * (1.0 - x / -3.0) * (1.0 - x / -4.6);
            assert!((e(x) - want).abs() < 1e-13 * (1.0 + want.abs()), "E({x})");
        }
        let plain = |x: f64| x.powi(3) / 24.0 * (1.0 + x / 4.0);
        let worst = |f: &dyn Fn(f64) -> f64| {
            (0..=100)
                .map(|i| f(-2.0 - 2.7 * i as f64 / 100.0).abs())
                .fold(0.0, f64::max)
        };
        assert!(
            worst(&e) < 0.25 * worst(&plain),
            "{} {}",
            worst(&e),
            worst(&plain)
        );
    }

    /// diffsol's tableau of the Bogacki–Shampine pair, from the stepper's coefficients.
    fn bogacki_shampine() -> Tableau<f64> {
        use diffsol::{TableauMat, TableauVec};
        let p = &BOGACKI_SHAMPINE;
        let n = p.stages;
        // diffsol takes `a` column-major.
        let a: Vec<f64> = (0..n)
            .flat_map(|k| p.a[..n].iter().map(move |row| row[k]))
            .collect();
        let d: Vec<f64> = (0..n).map(|i| p.b[i] - p.embedded[i]).collect();
        Tableau::new(
            TableauMat::from_slice(n, n, &a),
            TableauVec::from_slice(&p.b[..n]),
            TableauVec::from_slice(&p.c[..n]),
            TableauVec::from_slice(&d),
            3,
            None,
        )
    }

    /// Van der Pol's oscillator, whose relaxation makes the error control reject steps.
    struct VanDerPol(f64);
    impl Ode for VanDerPol {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = self.0 * (1.0 - y[0] * y[0]) * y[1] - y[0];
        }
    }

    /// The explicit steps are those of diffsol's explicit Runge–Kutta solver with the same
    /// tableau and controller: the same steps, rejections and end (here without the
    /// stability watch, which diffsol does not have).
    #[test]
    fn the_explicit_steps_are_diffsol_s() {
        use diffsol::OdeSolverState;
        let (ode, y0, t_end) = (VanDerPol(10.0), [2.0, 0.0], 30.0);
        let s = settings(1e-6, 1e-8, 2, f64::INFINITY);
        let rhs = Rhs::new(&ode, &s, None);
        let unbounded = |_t: f64, _y: &[f64], _f: &[f64]| Vec::new();
        let watch = Stiffness::new(0.0, 0.0, &unbounded);
        let own = Explicit::new(&rhs, None, &s)
            .run(0.0, &y0, t_end, watch, &mut |_| {})
            .unwrap();
        let mut problem = OdeBuilder::<M>::new()
            .h0(s.h0)
            .rtol(s.rtol)
            .atol(s.atol.clone())
            .rhs_implicit(
                |x, _p, t, y| ode.rhs(t, x, y),
                |_x, _p, _t, _v, y| y.fill(0.0),
            )
            .init(|_p, _t, y| y.copy_from_slice(&y0), 2)
            .build()
            .unwrap();
        (
            problem.ode_options.pi_control_integral,
            problem.ode_options.pi_control_proportional,
        ) = EXPLICIT_PI;
        problem.ode_options.max_number_timesteps = usize::MAX;
        let tableau = bogacki_shampine();
        let mut state = problem.rk_state(&tableau).unwrap();
        // diffsol picks its own first step; the stepper tries `h0`.
        *state.as_mut().h = s.h0;
        let mut solver = problem.explicit_rk_solver::<M>(state, tableau).unwrap();
        solver.set_stop_time(t_end).unwrap();
        while solver.step().unwrap() != OdeSolverStopReason::TstopReached {}
        let stats = solver.get_statistics();
        assert!(own.stats.rejected > 10, "{:?} {stats:?}", own.stats);
        assert_eq!(
            (own.stats.steps, own.stats.rejected),
            (stats.number_of_steps, stats.number_of_error_test_failures)
        );
        for (a, b) in own.y.iter().zip(slice(solver.state().y)) {
            assert!((a - b).abs() < 1e-9, "{:?} against {b}", own.y);
        }
    }

    /// Each tabulated radius of each pair's stability region is its first crossing along its
    /// ray, rounded down to 0.001: `|R| ≤ 1` from 0 up to it, `|R| > 1` 0.001 beyond.
    #[test]
    fn the_tabulated_stability_radii_are_the_region_s() {
        for pair in [&BOGACKI_SHAMPINE, &SSPRK43] {
            let r = |z: Complex64| test_equation(pair, z).0.norm();
            for (k, &radius) in pair.radii.iter().enumerate() {
                let angle = 90 + 5 * k;
                let ray = Complex64::from_polar(1.0, (angle as f64).to_radians());
                for i in 0..=1000 {
                    let z = ray * (radius * i as f64 / 1000.0);
                    assert!(r(z) <= 1.0 + 1e-12, "{angle}°: |R| > 1 at {}", z.norm());
                }
                assert!(
                    r(ray * (radius + 1e-3)) > 1.0,
                    "{angle}°: {radius} too small"
                );
            }
        }
    }

    /// A slow solution with one fast decaying mode, `y₁' = λ(y₁ − sin t) + cos t`,
    /// `y₂' = −y₁`: `y₁ = sin t`, `y₂ = cos t − 1`.
    struct FastMode(f64);
    impl Ode for FastMode {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = self.0 * (y[0] - t.sin()) + t.cos();
            dy[1] = -y[0];
        }
    }

    /// Where the three-stage steps are held by the stability of a fast mode, the four-stage
    /// pair is tried (four right-hand sides a step); on this forced mode its error estimate
    /// holds it below its stability limit, so the run goes back to three stages and costs
    /// about what they cost alone, as accurately. Where accuracy holds the steps, no trial.
    #[test]
    fn steps_held_by_stability_try_four_stages_and_keep_the_cheaper() {
        let run = |lambda: f64| {
            let s = on(Method::Explicit, settings(1e-6, 1e-9, 2, f64::INFINITY));
            integrate(&FastMode(lambda), 0.0, &[0.0, 0.0], 20.0, &s, None, |_| {}).unwrap()
        };
        let fast = run(-1000.0);
        let per_step = fast.stats.rhs_evaluations as f64 / fast.stats.steps as f64;
        assert!(per_step > 3.05, "no four-stage trial: {:?}", fast.stats);
        // Bogacki–Shampine alone takes its stability-held steps, 0.9 · 2.512 / 1000.
        let three_stage = 3.0 * 20.0 / (0.9 * 2.512 / 1000.0);
        assert!(
            (fast.stats.rhs_evaluations as f64) < 1.1 * three_stage,
            "{:?}",
            fast.stats
        );
        assert!((fast.y[0] - 20f64.sin()).abs() < 1e-5, "{:?}", fast.y);
        assert!(
            (fast.y[1] - (20f64.cos() - 1.0)).abs() < 1e-5,
            "{:?}",
            fast.y
        );
        let slow = run(-2.0);
        let per_step = slow.stats.rhs_evaluations as f64 / slow.stats.steps as f64;
        assert!(per_step < 3.1, "{:?}", slow.stats);
    }

    /// A problem stiff for the explicit method goes on with the BDF after one window of
    /// short steps, and is solved as accurately as by the BDF alone.
    #[test]
    fn a_stiff_problem_goes_on_with_the_bdf() {
        let run =
            |s: Settings| integrate(&Prothero(1e6), 0.0, &[0.0], 10.0, &s, None, |_| {}).unwrap();
        let both = run(settings(1e-6, 1e-8, 1, f64::INFINITY));
        let bdf = run(on(Method::Implicit, settings(1e-6, 1e-8, 1, f64::INFINITY)));
        for out in [&both, &bdf] {
            assert!((out.y[0] - 10f64.sin()).abs() < 1e-6, "{}", out.y[0]);
        }
        assert!(both.stats.implicit_steps > 0, "{:?}", both.stats);
        let explicit = both.stats.steps - both.stats.implicit_steps;
        assert_eq!(explicit, STIFFNESS_WINDOW, "{:?}", both.stats);
        assert_eq!(bdf.stats.implicit_steps, bdf.stats.steps);
    }

    /// The integrand evaluated with the right-hand side is reused only at the same `(t, y)`:
    /// elsewhere it is evaluated anew.
    #[test]
    fn the_joint_integrand_is_reused_only_where_it_was_evaluated() {
        let calls = Cell::new(0);
        let joint = |t: f64, y: &[f64], dy: &mut [f64], q: &mut [f64]| {
            calls.set(calls.get() + 1);
            Oscillator.rhs(t, y, dy);
            q[0] = y[0];
        };
        let quadrature = Quadrature {
            dim: 1,
            integrand: &joint,
            with_derivatives: true,
        };
        let s = settings(1e-6, 1e-8, 2, 1.0);
        let rhs = Rhs::new(&Oscillator, &s, Some(&quadrature));
        let (mut dy, mut q) = ([0.0; 2], [0.0]);
        rhs.eval(0.0, &[1.0, 0.0], &mut dy);
        assert_eq!((dy, calls.get()), ([0.0, -1.0], 1));
        rhs.integrand_at(&joint, 0.0, &[1.0, 0.0], &mut q);
        assert_eq!((q[0], calls.get()), (1.0, 1));
        rhs.integrand_at(&joint, 0.0, &[2.0, 0.0], &mut q);
        assert_eq!((q[0], calls.get()), (2.0, 2));
        rhs.integrand_at(&joint, 0.5, &[1.0, 0.0], &mut q);
        assert_eq!((q[0], calls.get()), (1.0, 3));
    }

    /// A problem the explicit method steps through at the floor's pace never leaves it.
    #[test]
    fn a_non_stiff_problem_stays_explicit() {
        let out = integrate(
            &Oscillator,
            0.0,
            &[1.0, 0.0],
            20.0,
            &settings(1e-6, 1e-8, 2, f64::INFINITY),
            None,
            |_| {},
        )
        .unwrap();
        assert_eq!(out.stats.implicit_steps, 0, "{:?}", out.stats);
        assert_eq!(out.stats.factorisations, 0, "{:?}", out.stats);
        assert!((out.y[0] - 20f64.cos()).abs() < 1e-4, "{:?}", out.y);
    }

    #[test]
    fn stiff_problem_is_solved_with_large_steps() {
        let out = integrate(
            &Prothero(1e6),
            0.0,
            &[0.0],
            10.0,
            &on(Method::Implicit, settings(1e-6, 1e-8, 1, f64::INFINITY)),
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
        // ∫ y0² dt over a period = π; the joint integrand also gives the derivatives.
        let square = |_t: f64, y: &[f64], _dy: &mut [f64], q: &mut [f64]| q[0] = y[0] * y[0];
        let joint = |t: f64, y: &[f64], dy: &mut [f64], q: &mut [f64]| {
            Oscillator.rhs(t, y, dy);
            q[0] = y[0] * y[0];
        };
        for method in [Method::Explicit, Method::Implicit] {
            for with_derivatives in [false, true] {
                let integrand: Integrand<'_> = if with_derivatives { &joint } else { &square };
                let out = integrate(
                    &Oscillator,
                    0.0,
                    &[1.0, 0.0],
                    2.0 * std::f64::consts::PI,
                    &on(method, settings(1e-7, 1e-9, 2, 0.1)),
                    Some(Quadrature {
                        dim: 1,
                        integrand,
                        with_derivatives,
                    }),
                    |_| {},
                )
                .unwrap();
                let y = &out.y;
                assert!((y[0] - 1.0).abs() < 1e-4 && y[1].abs() < 1e-4, "{y:?}");
                let quad = out.integrals[0];
                assert!(
                    (quad - std::f64::consts::PI).abs() < 1e-4,
                    "{method:?} {quad}"
                );
            }
        }
    }

    /// The interpolant between steps is as accurate as the steps: the oscillator's
    /// interpolated states match `cos t` at points that are not step ends.
    #[test]
    fn interpolated_output_meets_the_tolerance_between_steps() {
        for method in [Method::Explicit, Method::Implicit] {
            let mut worst: f64 = 0.0;
            let mut out = [0.0; 2];
            let mut inside = 0;
            integrate(
                &Oscillator,
                0.0,
                &[1.0, 0.0],
                6.0,
                &on(method, settings(1e-8, 1e-10, 2, 0.05)),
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
            assert!(worst < 1e-5, "{method:?} {worst}");
        }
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
