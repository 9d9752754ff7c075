//! An adaptive, L-stable TR-BDF2 integrator for stiff systems (Hosea & Shampine 1996).
//!
//! One step of size `h` is a trapezoidal stage to `t + γh` and a BDF2 stage to `t + h`
//! (`γ = 2 − √2`), i.e. the stiffly accurate ESDIRK tableau
//! `c = [0, γ, 1]`, `A = [[0], [d, d], [w, w, d]]`, `d = γ/2`, `w = √2/4`, with the embedded
//! third-order weights `b̂ = [(1−w)/3, (3w+1)/3, d/3]`. Each implicit stage is solved by a
//! simplified Newton iteration on `(I − d h J)` with a finite-difference Jacobian `J`, reused
//! across steps while Newton converges fast (for at most 20 accepted steps). The Jacobian's
//! sparsity is learnt from the system itself (the union of the non-zeros of occasional dense
//! finite-difference Jacobians) and the other Jacobians are taken by column groups that share no row (Curtis,
//! Powell & Reid 1974): the integrator knows nothing of the model's structure, and a
//! coupling it has not yet seen only slows Newton down, which triggers a dense Jacobian that
//! adds it. The local error estimate
//! `(I − d h J)⁻¹ h Σ (b − b̂)_i k_i` (filtered as Shampine recommends for stiff problems)
//! drives the step size.

// Dense numerical kernels: explicit index loops read like the equations.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVectorViewMut, Dyn, LU};

/// A system `ẏ = f(t, y)`.
pub trait Ode {
    /// Number of states.
    fn dim(&self) -> usize;
    /// Writes `f(t, y)` into `dy`.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
}

const SQRT2: f64 = std::f64::consts::SQRT_2;
const GAMMA: f64 = 2.0 - SQRT2;
const D: f64 = GAMMA / 2.0;
const W: f64 = SQRT2 / 4.0;
/// Quadrature weights of the accepted step (`b`), for integrating side quantities.
pub const WEIGHTS: [f64; 3] = [W, W, D];
/// Stage abscissae `c`.
pub const NODES: [f64; 3] = [0.0, GAMMA, 1.0];
const BHAT: [f64; 3] = [(1.0 - W) / 3.0, (3.0 * W + 1.0) / 3.0, D / 3.0];

/// Step-size changes inside this band keep the step (and so the factorisation of
/// `I − d h J`): a slightly stale `h` only slows Newton, while a new LU costs as much as five
/// solves. (An accepted step never asks for less than 0.9.) Measured on the HIIRS road:
/// up to 2.0 rather than 1.3 (docs/nonlinear.md, Speed).
const KEEP_FACTORISATION: std::ops::RangeInclusive<f64> = 0.9..=2.0;

/// Accepted steps after which the Jacobian is retaken even though Newton converges fast.
/// Newton's first iteration is judged by the last contraction rate, so it rarely runs slowly,
/// and the slow-Newton refresh alone left the Jacobian hundreds of steps old: the error
/// estimate filtered through the stale `(I − d h J)⁻¹` then let the energy balance drift
/// (1.1e-2 of the road work over the 5 cm bump). Every 20 steps: 4.2e-4 (docs/nonlinear.md).
const JACOBIAN_EVERY: usize = 20;

/// Jacobians taken densely at the start, while the sparsity is learnt.
const LEARN: usize = 4;
/// One Jacobian in this many is taken densely to learn couplings not seen yet.
const DENSE_EVERY: usize = 64;

/// The learnt structural non-zeros of the Jacobian and the column groups (no two columns in
/// a group share a non-zero row), so that one right-hand side per group gives all columns.
#[derive(Debug, Clone)]
struct Sparsity {
    n: usize,
    nonzero: Vec<bool>,
    groups: Vec<Vec<usize>>,
    learnt: bool,
}

impl Sparsity {
    fn new(n: usize) -> Self {
        Sparsity {
            n,
            nonzero: vec![true; n * n],
            groups: (0..n).map(|j| vec![j]).collect(),
            learnt: false,
        }
    }

    /// Adds the non-zeros of a dense Jacobian (the union over every dense Jacobian so far,
    /// after the first) and regroups the columns greedily.
    fn learn(&mut self, jac: &[f64]) {
        let n = self.n;
        for (nz, v) in self.nonzero.iter_mut().zip(jac) {
            *nz = (self.learnt && *nz) || *v != 0.0;
        }
        self.learnt = true;
        self.groups.clear();
        let mut rows_used: Vec<Vec<bool>> = Vec::new();
        for j in 0..n {
            let rows: Vec<usize> = (0..n).filter(|&i| self.nonzero[i * n + j]).collect();
            let slot = rows_used
                .iter()
                .position(|used| rows.iter().all(|&i| !used[i]));
            let g = slot.unwrap_or_else(|| {
                rows_used.push(vec![false; n]);
                self.groups.push(Vec::new());
                rows_used.len() - 1
            });
            for &i in &rows {
                rows_used[g][i] = true;
            }
            self.groups[g].push(j);
        }
    }
}

/// Counters of the work done.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (error test or Newton failure).
    pub rejected: usize,
    /// Right-hand-side evaluations (including the Jacobians').
    pub rhs_evaluations: usize,
    /// Jacobian evaluations.
    pub jacobians: usize,
    /// LU factorisations.
    pub factorisations: usize,
}

/// The TR-BDF2 integrator with its workspace.
#[derive(Debug, Clone)]
pub struct TrBdf2 {
    n: usize,
    rtol: f64,
    atol: Vec<f64>,
    /// Largest step, s.
    pub h_max: f64,
    /// Smallest step before giving up, s.
    pub h_min: f64,
    /// Retake the Jacobian after an error-test failure too (off by default: the failure
    /// says nothing of the Jacobian; kept to measure the policy).
    pub refresh_on_error: bool,
    h: f64,
    jac: Vec<f64>,
    sparsity: Sparsity,
    jac_fresh: bool,
    jac_dense: bool,
    have_jac: bool,
    lu: Option<LU<f64, Dyn, Dyn>>,
    lu_h: f64,
    /// The last Newton contraction rate (judges the first iteration of the next solve).
    newton_rate: f64,
    /// Accepted steps since the Jacobian was taken (it is retaken after [`JACOBIAN_EVERY`]).
    steps_since_jacobian: usize,
    f0: Vec<f64>,
    z: Vec<f64>,
    y1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    tmp: Vec<f64>,
    res: Vec<f64>,
    weight: Vec<f64>,
    /// Work counters.
    pub stats: Stats,
}

/// An accepted step: its start time, size and the three stage states `[y_n, z, y_{n+1}]`.
pub struct StepView<'a> {
    /// Start time.
    pub t: f64,
    /// Step size.
    pub h: f64,
    /// Stage states at `t + c_i h`.
    pub stages: [&'a [f64]; 3],
    /// `f(t, y_n)` and the derivative at `t + h` from the last stage equation.
    pub derivatives: [&'a [f64]; 2],
}

impl StepView<'_> {
    /// The state at `tau ∈ [t, t + h]` from the cubic Hermite interpolant through the step's
    /// end values and derivatives (third order, one better than the step's local accuracy
    /// needs), so outputs need not be stepped onto.
    pub fn interpolate(&self, tau: f64, out: &mut [f64]) {
        let s = ((tau - self.t) / self.h).clamp(0.0, 1.0);
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = (s3 - 2.0 * s2 + s) * self.h;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = (s3 - s2) * self.h;
        let (y0, y1) = (self.stages[0], self.stages[2]);
        let (f0, f1) = (self.derivatives[0], self.derivatives[1]);
        for i in 0..out.len() {
            out[i] = h00 * y0[i] + h10 * f0[i] + h01 * y1[i] + h11 * f1[i];
        }
    }
}

impl TrBdf2 {
    /// A new integrator for `n` states with relative tolerance `rtol` and per-state absolute
    /// tolerances `atol`.
    pub fn new(n: usize, rtol: f64, atol: Vec<f64>, h_max: f64) -> Self {
        assert_eq!(atol.len(), n);
        TrBdf2 {
            n,
            rtol,
            atol,
            h_max,
            h_min: 1e-12,
            refresh_on_error: false,
            h: h_max.min(1e-4),
            jac: vec![0.0; n * n],
            sparsity: Sparsity::new(n),
            jac_fresh: false,
            jac_dense: false,
            have_jac: false,
            lu: None,
            lu_h: f64::NAN,
            newton_rate: 1.0,
            steps_since_jacobian: 0,
            f0: vec![0.0; n],
            z: vec![0.0; n],
            y1: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            tmp: vec![0.0; n],
            res: vec![0.0; n],
            weight: vec![0.0; n],
            stats: Stats::default(),
        }
    }

    /// Finite-difference increment of state `j`.
    fn delta(&self, j: usize, yj: f64) -> f64 {
        let scale = self.atol[j] / self.rtol.max(1e-12);
        1e-7 * yj.abs().max(scale).max(1e-12)
    }

    /// A finite-difference Jacobian at `(t, y)`: dense while the sparsity is being learnt
    /// (and every [`DENSE_EVERY`]-th time, or when `dense` is asked), by column groups
    /// otherwise.
    fn jacobian<O: Ode>(&mut self, ode: &O, t: f64, y: &[f64], f0: &[f64], dense: bool) {
        let n = self.n;
        let mut yp = y.to_vec();
        let mut fp = vec![0.0; n];
        let dense = dense || self.stats.jacobians % DENSE_EVERY < LEARN;
        if dense {
            for j in 0..n {
                let delta = self.delta(j, y[j]);
                yp[j] = y[j] + delta;
                ode.rhs(t, &yp, &mut fp);
                yp[j] = y[j];
                for i in 0..n {
                    self.jac[i * n + j] = (fp[i] - f0[i]) / delta;
                }
            }
            self.stats.rhs_evaluations += n;
            self.sparsity.learn(&self.jac);
        } else {
            for group in 0..self.sparsity.groups.len() {
                for &j in &self.sparsity.groups[group] {
                    yp[j] = y[j] + self.delta(j, y[j]);
                }
                ode.rhs(t, &yp, &mut fp);
                for &j in &self.sparsity.groups[group] {
                    let delta = self.delta(j, y[j]);
                    for i in 0..n {
                        self.jac[i * n + j] = if self.sparsity.nonzero[i * n + j] {
                            (fp[i] - f0[i]) / delta
                        } else {
                            0.0
                        };
                    }
                    yp[j] = y[j];
                }
            }
            self.stats.rhs_evaluations += self.sparsity.groups.len();
        }
        self.stats.jacobians += 1;
        self.steps_since_jacobian = 0;
        self.jac_fresh = true;
        self.jac_dense = dense;
        self.have_jac = true;
        self.lu_h = f64::NAN;
    }

    fn factorise(&mut self, h: f64) -> bool {
        let n = self.n;
        let dh = D * h;
        let m = DMatrix::from_fn(n, n, |i, j| {
            f64::from(u8::from(i == j)) - dh * self.jac[i * n + j]
        });
        self.stats.factorisations += 1;
        self.lu_h = h;
        let lu = m.lu();
        let ok = lu.is_invertible() && lu.u().diagonal().iter().all(|d| d.is_finite());
        self.lu = ok.then_some(lu);
        ok
    }

    /// Solves `(I − d h J) x = b` in place with the current factors.
    fn solve(&self, b: &mut [f64]) {
        let lu = self.lu.as_ref().expect("factorised before solving");
        let mut v = DVectorViewMut::from_slice(b, self.n);
        lu.solve_mut(&mut v);
    }

    /// After a Newton failure: a stale Jacobian is refreshed, a fresh grouped one is retaken
    /// densely (a coupling the sparsity has not seen yet), and only a fresh dense one cuts
    /// the step.
    fn newton_failed<O: Ode>(&mut self, ode: &O, t: f64, y: &[f64], f0: &[f64], h: &mut f64) {
        if !self.jac_fresh {
            self.jacobian(ode, t, y, f0, false);
        } else if !self.jac_dense {
            self.jacobian(ode, t, y, f0, true);
        } else {
            *h *= 0.25;
        }
    }

    fn wnorm(&self, v: &[f64]) -> f64 {
        let s: f64 = v
            .iter()
            .zip(&self.weight)
            .map(|(x, w)| (x / w) * (x / w))
            .sum();
        (s / self.n as f64).sqrt()
    }

    /// Solves `Y − d h f(t, Y) = rhs` in place (`y` holds the predictor on entry).
    /// Returns the number of iterations, or `None` if Newton did not converge.
    fn newton<O: Ode>(
        &mut self,
        ode: &O,
        t: f64,
        h: f64,
        rhs: &[f64],
        y: &mut [f64],
        f_out: &mut [f64],
    ) -> Option<usize> {
        let dh = D * h;
        let mut previous = f64::INFINITY;
        for iter in 1..=8 {
            ode.rhs(t, y, f_out);
            self.stats.rhs_evaluations += 1;
            for i in 0..self.n {
                self.res[i] = rhs[i] + dh * f_out[i] - y[i];
            }
            let mut res = std::mem::take(&mut self.res);
            self.solve(&mut res);
            self.res = res;
            let norm = self.wnorm(&self.res);
            if !norm.is_finite() {
                return None;
            }
            for i in 0..self.n {
                y[i] += self.res[i];
            }
            // The first iteration is judged by the last solve's contraction rate (Hairer &
            // Wanner, *Solving ODEs II*, §IV.8), the later ones by their own.
            let rate = if iter == 1 {
                self.newton_rate
            } else {
                norm / previous
            };
            if iter > 1 {
                self.newton_rate = rate;
            }
            // Converged. No final evaluation: the caller recovers the stage derivative from
            // the stage equation itself.
            if norm < 1e-3 || (rate < 0.9 && rate / (1.0 - rate) * norm < 0.03) {
                return Some(iter);
            }
            if iter > 2 && rate > 0.9 {
                return None;
            }
            previous = norm;
        }
        None
    }

    /// Advances `y` from `t` to exactly `t_end`, calling `on_step` for each accepted step.
    /// Returns an error message-free failure as `Err(t)` with the time reached.
    pub fn advance<O: Ode, F: FnMut(&StepView<'_>)>(
        &mut self,
        ode: &O,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        mut on_step: F,
    ) -> Result<(), (f64, f64)> {
        let mut w = Stages {
            f0: std::mem::take(&mut self.f0),
            z: std::mem::take(&mut self.z),
            y1: std::mem::take(&mut self.y1),
            k2: std::mem::take(&mut self.k2),
            k3: std::mem::take(&mut self.k3),
            tmp: std::mem::take(&mut self.tmp),
        };
        let mut result = Ok(());
        while result.is_ok() && *t < t_end {
            result = self.step(ode, t, y, t_end, &mut w, &mut on_step);
        }
        self.f0 = w.f0;
        self.z = w.z;
        self.y1 = w.y1;
        self.k2 = w.k2;
        self.k3 = w.k3;
        self.tmp = w.tmp;
        result
    }

    /// One accepted step from `t` towards `t_end`, retrying with smaller steps (and fresher
    /// Jacobians) until one passes Newton and the error test.
    fn step<O: Ode, F: FnMut(&StepView<'_>)>(
        &mut self,
        ode: &O,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        w: &mut Stages,
        on_step: &mut F,
    ) -> Result<(), (f64, f64)> {
        let remaining = t_end - *t;
        let mut h = self.h.min(self.h_max);
        let last = h >= remaining * (1.0 - 1e-9);
        if last {
            h = remaining;
        } else if h > 0.5 * remaining {
            h = 0.5 * remaining;
        }
        ode.rhs(*t, y, &mut w.f0);
        self.stats.rhs_evaluations += 1;
        for i in 0..self.n {
            self.weight[i] = self.atol[i] + self.rtol * y[i].abs();
        }
        if !self.have_jac {
            self.jacobian(ode, *t, y, &w.f0, false);
        }
        loop {
            if h < self.h_min {
                return Err((*t, h));
            }
            if self.lu_h != h && !self.factorise(h) {
                if !self.jac_fresh {
                    self.jacobian(ode, *t, y, &w.f0, false);
                }
                h *= 0.25;
                self.stats.rejected += 1;
                continue;
            }
            let Some(iterations) = self.stages(ode, *t, y, h, w) else {
                self.stats.rejected += 1;
                self.newton_failed(ode, *t, y, &w.f0, &mut h);
                continue;
            };
            let err = self.error_estimate(y, h, w);
            if !err.is_finite() {
                self.stats.rejected += 1;
                h *= 0.25;
                continue;
            }
            let factor = self.step_factor(err);
            if err > 1.0 {
                self.stats.rejected += 1;
                h *= factor.min(0.9);
                // An error-test failure says the step was too long, not that the
                // Jacobian is stale (Newton converged): keep it unless asked.
                if self.refresh_on_error && !self.jac_fresh {
                    self.jacobian(ode, *t, y, &w.f0, false);
                }
                continue;
            }
            // Accepted. (`h` may have been cut since `last` was decided.)
            let last = last && h >= remaining * (1.0 - 1e-9);
            on_step(&StepView {
                t: *t,
                h,
                stages: [y, &w.z, &w.y1],
                derivatives: [&w.f0, &w.k3],
            });
            y.copy_from_slice(&w.y1);
            *t = if last { t_end } else { *t + h };
            self.stats.steps += 1;
            // Slow Newton: refresh the Jacobian for the next step.
            self.jac_fresh = false;
            self.steps_since_jacobian += 1;
            if iterations > 6 || self.steps_since_jacobian >= JACOBIAN_EVERY {
                self.have_jac = false;
            }
            self.propose(h, factor, last);
            if !y.iter().all(|v| v.is_finite()) {
                return Err((*t, h));
            }
            return Ok(());
        }
    }

    /// The two implicit stages of a step of size `h` from `(t, y)` (with `f0 = f(t, y)`):
    /// the trapezoid to `t + γh` into `z`, `k2`, then BDF2 to `t + h` into `y1`, `k3`.
    /// Returns the Newton iterations of both, or `None` if either did not converge.
    fn stages<O: Ode>(
        &mut self,
        ode: &O,
        t: f64,
        y: &[f64],
        h: f64,
        w: &mut Stages,
    ) -> Option<usize> {
        let n = self.n;
        let dh = D * h;
        // Stage 2 (trapezoid to t + γh).
        for i in 0..n {
            w.tmp[i] = y[i] + dh * w.f0[i];
            w.z[i] = y[i] + GAMMA * h * w.f0[i];
        }
        let it2 = self.newton(ode, t + GAMMA * h, h, &w.tmp, &mut w.z, &mut w.k2)?;
        // Stage 3 (BDF2 to t + h); k2 = f(z) from the stage equation.
        for i in 0..n {
            w.k2[i] = (w.z[i] - w.tmp[i]) / dh;
            w.tmp[i] = y[i] + W * h * (w.f0[i] + w.k2[i]);
            w.y1[i] = y[i] + (w.z[i] - y[i]) / GAMMA;
        }
        let it3 = self.newton(ode, t + h, h, &w.tmp, &mut w.y1, &mut w.k3)?;
        // k3 = f(y1) from the stage equation.
        for i in 0..n {
            w.k3[i] = (w.y1[i] - w.tmp[i]) / dh;
        }
        Some(it2 + it3)
    }

    /// The weighted norm of the embedded error estimate `(I − d h J)⁻¹ h Σ (b_i − b̂_i) k_i`,
    /// with the weights of the larger of `y` and `y1`.
    fn error_estimate(&mut self, y: &[f64], h: f64, w: &Stages) -> f64 {
        for i in 0..self.n {
            self.res[i] = h
                * ((WEIGHTS[0] - BHAT[0]) * w.f0[i]
                    + (WEIGHTS[1] - BHAT[1]) * w.k2[i]
                    + (WEIGHTS[2] - BHAT[2]) * w.k3[i]);
        }
        let mut est = std::mem::take(&mut self.res);
        self.solve(&mut est);
        for i in 0..self.n {
            self.weight[i] = self.atol[i] + self.rtol * y[i].abs().max(w.y1[i].abs());
        }
        let err = self.wnorm(&est);
        self.res = est;
        err
    }

    /// The factor on the step size for a step of weighted error `err` (order-3 estimate):
    /// the elementary controller. (A PI controller, Söderlind's `β = (0.7, 0.4)/3`, was
    /// measured: a fifth of the rejections but 1.6–2× the steps on the HIIRS road.)
    fn step_factor(&self, err: f64) -> f64 {
        (0.9 * err.max(1e-10).powf(-1.0 / 3.0)).clamp(0.2, 4.0)
    }

    /// The next step size after an accepted step `h`: `h · factor`, unless the change is
    /// small enough to keep the factorisation.
    fn propose(&mut self, h: f64, factor: f64, last: bool) {
        let proposed = h * factor;
        if !(KEEP_FACTORISATION.contains(&(proposed / h)) || (last && proposed >= self.h)) {
            self.h = proposed;
        } else if !last {
            self.h = h;
        }
    }
}

/// The stage buffers of a step, taken out of the integrator while it runs.
struct Stages {
    f0: Vec<f64>,
    z: Vec<f64>,
    y1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    tmp: Vec<f64>,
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

    #[test]
    fn stiff_problem_is_solved_with_large_steps() {
        let ode = Prothero(1e6);
        let mut integ = TrBdf2::new(1, 1e-6, vec![1e-8], 0.5);
        let mut t = 0.0;
        let mut y = vec![0.0];
        integ.advance(&ode, &mut t, &mut y, 10.0, |_| {}).unwrap();
        assert!((y[0] - 10f64.sin()).abs() < 1e-6, "{}", y[0]);
        assert!(integ.stats.steps < 2000, "{:?}", integ.stats);
    }

    #[test]
    fn oscillator_meets_the_tolerance() {
        let mut integ = TrBdf2::new(2, 1e-7, vec![1e-9, 1e-9], 0.1);
        let mut t = 0.0;
        let mut y = vec![1.0, 0.0];
        let mut quad = 0.0;
        integ
            .advance(
                &Oscillator,
                &mut t,
                &mut y,
                2.0 * std::f64::consts::PI,
                |s| {
                    // ∫ y0² dt over a period = π.
                    for k in 0..3 {
                        quad += s.h * WEIGHTS[k] * s.stages[k][0] * s.stages[k][0];
                    }
                },
            )
            .unwrap();
        assert!((y[0] - 1.0).abs() < 1e-4 && y[1].abs() < 1e-4, "{y:?}");
        assert!((quad - std::f64::consts::PI).abs() < 1e-4, "{quad}");
    }

    /// A chain of `n` masses and springs (tridiagonal coupling) whose last spring only
    /// engages once the last mass has moved past 0.5: a coupling absent at the start.
    struct Chain(usize);
    impl Ode for Chain {
        fn dim(&self) -> usize {
            2 * self.0
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            let n = self.0;
            for i in 0..n {
                let left = if i > 0 { y[i - 1] } else { 0.0 };
                let right = if i + 1 < n { y[i + 1] } else { 0.0 };
                dy[i] = y[n + i];
                dy[n + i] = -100.0 * (2.0 * y[i] - left - right) - 0.5 * y[n + i];
            }
            let last = y[n - 1];
            if last > 0.5 {
                dy[2 * n - 1] -= 1e4 * (last - 0.5) * y[0];
            }
        }
    }

    /// The grouped Jacobian equals the dense one on the learnt pattern, costs one evaluation
    /// per group (far fewer than columns for a banded system) and a coupling that appears
    /// later is learnt from the next dense Jacobian.
    #[test]
    fn grouped_jacobian_matches_the_dense_one_with_fewer_evaluations() {
        let ode = Chain(10);
        let n = ode.dim();
        let mut integ = TrBdf2::new(n, 1e-6, vec![1e-8; n], 0.01);
        let y: Vec<f64> = (0..n).map(|i| 0.1 * (i as f64 + 1.0).sin()).collect();
        let mut f0 = vec![0.0; n];
        ode.rhs(0.0, &y, &mut f0);
        for _ in 0..LEARN {
            integ.jacobian(&ode, 0.0, &y, &f0, false);
        }
        let dense = integ.jac.clone();
        let before = integ.stats.rhs_evaluations;
        integ.jacobian(&ode, 0.0, &y, &f0, false);
        let used = integ.stats.rhs_evaluations - before;
        assert!(used <= 6, "{used} evaluations for {n} columns");
        for (a, b) in integ.jac.iter().zip(&dense) {
            assert!((a - b).abs() <= 1e-6 * (1.0 + b.abs()), "{a} vs {b}");
        }
        // Past 0.5 the last row depends on y[0]: a dense Jacobian adds it to the pattern.
        let mut y2 = y.clone();
        y2[n / 2 - 1] = 0.7;
        ode.rhs(0.0, &y2, &mut f0);
        integ.jacobian(&ode, 0.0, &y2, &f0, true);
        assert!(integ.sparsity.nonzero[(n - 1) * n]);
        integ.jacobian(&ode, 0.0, &y2, &f0, false);
        assert!(integ.jac[(n - 1) * n] < -1e3, "{}", integ.jac[(n - 1) * n]);
    }

    /// The dense output between steps is as accurate as the steps: the oscillator's
    /// interpolated states match `cos t` at points that are not step ends.
    #[test]
    fn interpolated_output_meets_the_tolerance_between_steps() {
        let mut integ = TrBdf2::new(2, 1e-8, vec![1e-10, 1e-10], 0.05);
        let mut t = 0.0;
        let mut y = vec![1.0, 0.0];
        let mut worst: f64 = 0.0;
        let mut out = [0.0; 2];
        let mut inside = 0;
        integ
            .advance(&Oscillator, &mut t, &mut y, 6.0, |s| {
                for k in 1..4 {
                    let tau = s.t + s.h * k as f64 / 4.0;
                    s.interpolate(tau, &mut out);
                    worst = worst.max((out[0] - tau.cos()).abs());
                    inside += 1;
                }
            })
            .unwrap();
        assert!(inside > 30);
        assert!(worst < 1e-5, "{worst}");
    }
}
