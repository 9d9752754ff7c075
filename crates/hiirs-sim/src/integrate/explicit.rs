//! The explicit Bogacki–Shampine 3(2) steps on plain slices.
//!
//! The same formulas as diffsol's explicit Runge–Kutta solver run with this tableau: stages,
//! error norm (the mean square of the weighted error), PI controller and its bounds, the stop
//! at the end time, cubic Hermite dense output, and output equations integrated with the
//! solution's weights; a test holds the two to the same steps. diffsol's generic (batched)
//! vectors and stage matrices cost about 1.6 µs a step on the HIIRS's 25 states, half as much
//! as the step's three right-hand sides (`docs/nonlinear.md`, Speed); here a step's vector
//! work is a few loops over the states.

use super::EXPLICIT_PI;
use super::{Integrand, Ode, Quadrature, Rhs, Segment, Settings, Stats, StepView, Stiffness};
use crate::SimError;

/// Nodes `c` of the Bogacki–Shampine pair (Appl. Math. Lett. 2(4), 1989; MATLAB's `ode23`).
pub(super) const C: [f64; 4] = [0.0, 0.5, 0.75, 1.0];
/// Its coefficients `a_ij` (`j < i`), first same as last: the last row is [`B`].
pub(super) const A: [[f64; 4]; 4] = [
    [0.0, 0.0, 0.0, 0.0],
    [0.5, 0.0, 0.0, 0.0],
    [0.0, 0.75, 0.0, 0.0],
    [2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0],
];
/// Its third-order weights.
pub(super) const B: [f64; 4] = [2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0];
/// Its embedded second-order weights, for the error estimate.
pub(super) const EMBEDDED: [f64; 4] = [7.0 / 24.0, 0.25, 1.0 / 3.0, 0.125];
/// What the controller's gains are divided by: diffsol's `order + 1`.
const CONTROLLER_ORDER: f64 = 4.0;
/// Rejections of one step before the method gives up (diffsol's default).
const MAX_REJECTIONS: usize = 40;
/// Bounds of the step's factor from one step to the next (diffsol's for explicit methods).
const FACTOR_RANGE: (f64, f64) = (0.5, 2.0);

/// A step's states, stages `k_i = f(t + c_i h, ·)` and integrands `q_i` there.
struct Work {
    y: Vec<f64>,
    y_new: Vec<f64>,
    stage: Vec<f64>,
    k: [Vec<f64>; 4],
    q: [Vec<f64>; 4],
    integrals: Vec<f64>,
}

/// One explicit segment of a run.
pub(super) struct Explicit<'j, 'q, O: Ode> {
    rhs: &'j Rhs<'q, O>,
    integrand: Option<(Integrand<'q>, bool)>,
    settings: &'j Settings,
    nq: usize,
}

impl<'j, 'q, O: Ode> Explicit<'j, 'q, O> {
    /// Steps `rhs` at `settings`, integrating `quadrature` along.
    pub fn new(
        rhs: &'j Rhs<'q, O>,
        quadrature: Option<&'j Quadrature<'q>>,
        settings: &'j Settings,
    ) -> Self {
        Explicit {
            rhs,
            integrand: quadrature.map(|q| (q.integrand, q.with_derivatives)),
            settings,
            nq: quadrature.map_or(0, |q| q.dim),
        }
    }

    /// Steps from `(t0, y0)` to `t_end` with steps of at most `settings.h_max` and those
    /// `stiffness` allows, handing each accepted step to `on_step`; stops early (`stiff_at`)
    /// where `stiffness` finds the problem stiff or the method cannot step on.
    pub fn run(
        &self,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        mut stiffness: Stiffness<'_>,
        on_step: &mut impl FnMut(&StepView<'_>),
    ) -> Result<Segment, SimError> {
        let s = self.settings;
        let mut w = self.work(t0, y0);
        let (mut t, mut h, mut previous) = (t0, s.h0.min(s.h_max), None);
        let mut stats = Stats::default();
        let end_slack = 1e-9 * s.h_max.min(1.0);
        while t < t_end - end_slack {
            let cap = s.h_max.min(stiffness.stable_step(t, &w.y, &w.k[0]));
            let mut step = if h > cap && t + cap < t_end - end_slack {
                cap
            } else {
                h
            };
            if t + step > t_end + roundoff(t, step) {
                step = t_end - t;
            }
            let Some((step, error, factor)) = self.try_step(t, step, previous, &mut w, &mut stats)
            else {
                return Ok(segment(w, stats, Some(t)));
            };
            previous = Some(error);
            let t_new = if (t + step - t_end).abs() <= roundoff(t + step, step) {
                t_end
            } else {
                t + step
            };
            accept(&mut w, step);
            stats.steps += 1;
            let interpolant = |tau: f64, out: &mut [f64]| hermite(&w, t, t_new, step, tau, out);
            on_step(&StepView {
                t_start: t,
                t: t_new,
                interpolant: &interpolant,
            });
            std::mem::swap(&mut w.y, &mut w.y_new);
            w.k.swap(0, 3);
            w.q.swap(0, 3);
            (t, h) = (t_new, step * factor);
            if stiffness.is_stiff_after(t) {
                return Ok(segment(w, stats, Some(t)));
            }
        }
        Ok(segment(w, stats, None))
    }

    /// The buffers, with the first stage evaluated at `(t0, y0)` (later steps take theirs from
    /// the last stage of the step before: first same as last).
    fn work(&self, t0: f64, y0: &[f64]) -> Work {
        let zeros = |m: usize| [0; 4].map(|_| vec![0.0; m]);
        let mut w = Work {
            y: y0.to_vec(),
            y_new: vec![0.0; y0.len()],
            stage: vec![0.0; y0.len()],
            k: zeros(y0.len()),
            q: zeros(self.nq),
            integrals: vec![0.0; self.nq],
        };
        let [k0, ..] = &mut w.k;
        let [q0, ..] = &mut w.q;
        self.evaluate(t0, &w.y, k0, q0);
        w
    }

    /// Tries `step` from `(t, w.y)`, shrinking it after each rejection (and forgetting the
    /// error before, as diffsol does); the accepted step, its error norm and the factor to
    /// the next step, or `None` where the method cannot step on (too many rejections, or a
    /// step below the smallest).
    fn try_step(
        &self,
        t: f64,
        mut step: f64,
        previous: Option<f64>,
        w: &mut Work,
        stats: &mut Stats,
    ) -> Option<(f64, f64, f64)> {
        let h_min = self.settings.h_min.max(f64::EPSILON);
        let mut previous = previous;
        for _ in 0..MAX_REJECTIONS {
            let error = self.attempt(t, step, w);
            let factor = controller(error, previous);
            if error < 1.0 {
                return Some((step, error, factor));
            }
            step *= factor;
            previous = None;
            stats.rejected += 1;
            if step.abs() < h_min {
                return None;
            }
        }
        None
    }

    /// The stages of one step of `h` from `(t, w.y)`, the new state into `w.y_new`; the
    /// error norm (NaN where anything is not finite).
    fn attempt(&self, t: f64, h: f64, w: &mut Work) -> f64 {
        let Work {
            y,
            y_new,
            stage,
            k,
            q,
            ..
        } = w;
        for i in 1..4 {
            let x = if i == 3 { &mut *y_new } else { &mut *stage };
            combine(x, y, h, &A[i][..i], k);
            self.evaluate(t + C[i] * h, x, &mut k[i], &mut q[i]);
        }
        // The error estimate h Σ (b_j − b̂_j) k_j in the weighted mean square; `0 · y_new`
        // makes it NaN where the new state is not finite.
        let d = [0, 1, 2, 3].map(|j| h * (B[j] - EMBEDDED[j]));
        let rtol = self.settings.rtol;
        let [k0, k1, k2, k3] = k;
        let sum: f64 = (y.iter().zip(y_new.iter()).zip(&self.settings.atol))
            .zip(k0.iter().zip(&*k1).zip(k2.iter().zip(&*k3)))
            .map(|(((y, y_new), atol), ((k0, k1), (k2, k3)))| {
                let e = d[0] * k0 + d[1] * k1 + d[2] * k2 + d[3] * k3;
                let term = e / (y.abs() * rtol + atol);
                term * term + 0.0 * y_new
            })
            .sum();
        sum / y.len() as f64
    }

    /// `k = f(t, x)` and, with a quadrature, `q = q(t, x)`: one evaluation where the integrand
    /// gives both.
    fn evaluate(&self, t: f64, x: &[f64], k: &mut [f64], q: &mut [f64]) {
        match self.integrand {
            None => self.rhs.eval(t, x, k),
            Some((integrand, joint)) => self.rhs.eval_with(integrand, joint, t, x, k, q),
        }
    }
}

/// `out = y + h Σ_j a_j k_j`, term by term so that each is one pass over the states.
fn combine(out: &mut [f64], y: &[f64], h: f64, a: &[f64], k: &[Vec<f64>; 4]) {
    out.copy_from_slice(y);
    for (&a, k) in a.iter().zip(k).filter(|(a, _)| **a != 0.0) {
        let c = h * a;
        for (o, k) in out.iter_mut().zip(k) {
            *o += c * k;
        }
    }
}

/// Adds the step's integrals: `Σ b_i h q_i`.
fn accept(w: &mut Work, h: f64) {
    for (r, g) in w.integrals.iter_mut().enumerate() {
        *g += (0..4).map(|i| B[i] * (h * w.q[i][r])).sum::<f64>();
    }
}

/// diffsol's step factor after an error norm `error` (its PI controller with the gains
/// [`EXPLICIT_PI`], the safety factor 0.9 and the bounds [`FACTOR_RANGE`]; NaN shrinks).
fn controller(error: f64, previous: Option<f64>) -> f64 {
    let (ki, kp) = (
        EXPLICIT_PI.0 / CONTROLLER_ORDER,
        EXPLICIT_PI.1 / CONTROLLER_ORDER,
    );
    let raw = match previous {
        Some(p) => error.powf(-(ki + kp)) * p.powf(kp),
        None => error.powf(-ki),
    };
    let factor = 0.9 * raw;
    if factor.is_nan() {
        return FACTOR_RANGE.0;
    }
    factor.clamp(FACTOR_RANGE.0, FACTOR_RANGE.1)
}

/// The rounding allowance of a stop time near `t` with steps of `h` (diffsol's).
fn roundoff(t: f64, h: f64) -> f64 {
    100.0 * f64::EPSILON * (t.abs() + h.abs())
}

/// The cubic Hermite interpolant of the step `[t0, t1]` of `h` at `tau` (diffsol's, from the
/// two ends' states and derivatives; before the step's buffers are swapped).
fn hermite(w: &Work, t0: f64, t1: f64, h: f64, tau: f64, out: &mut [f64]) {
    let theta = if t1 == t0 {
        1.0
    } else {
        (tau - t0) / (t1 - t0)
    };
    let (u0, u1, f0, f1) = (&w.y, &w.y_new, &w.k[0], &w.k[3]);
    for m in 0..out.len() {
        let q =
            (u1[m] - u0[m]) * (1.0 - 2.0 * theta) + h * (theta - 1.0) * f0[m] + h * theta * f1[m];
        out[m] = q * (theta * (theta - 1.0)) + (1.0 - theta) * u0[m] + theta * u1[m];
    }
}

/// Where the segment stands.
fn segment(w: Work, stats: Stats, stiff_at: Option<f64>) -> Segment {
    Segment {
        y: w.y,
        integrals: w.integrals,
        stats,
        stiff_at,
    }
}
