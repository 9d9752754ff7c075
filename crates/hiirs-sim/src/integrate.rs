//! An adaptive, L-stable TR-BDF2 integrator for stiff systems (Hosea & Shampine 1996).
//!
//! One step of size `h` is a trapezoidal stage to `t + γh` and a BDF2 stage to `t + h`
//! (`γ = 2 − √2`), i.e. the stiffly accurate ESDIRK tableau
//! `c = [0, γ, 1]`, `A = [[0], [d, d], [w, w, d]]`, `d = γ/2`, `w = √2/4`, with the embedded
//! third-order weights `b̂ = [(1−w)/3, (3w+1)/3, d/3]`. Each implicit stage is solved by a
//! simplified Newton iteration on `(I − d h J)` with a finite-difference Jacobian `J`, reused
//! across steps while Newton converges fast. The local error estimate
//! `(I − d h J)⁻¹ h Σ (b − b̂)_i k_i` (filtered as Shampine recommends for stiff problems)
//! drives the step size.

// Dense numerical kernels: explicit index loops read like the equations.
#![allow(clippy::needless_range_loop)]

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
    h: f64,
    jac: Vec<f64>,
    jac_fresh: bool,
    have_jac: bool,
    lu: Vec<f64>,
    piv: Vec<usize>,
    lu_h: f64,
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
            h: h_max.min(1e-4),
            jac: vec![0.0; n * n],
            jac_fresh: false,
            have_jac: false,
            lu: vec![0.0; n * n],
            piv: vec![0; n],
            lu_h: f64::NAN,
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

    fn jacobian<O: Ode>(&mut self, ode: &O, t: f64, y: &[f64], f0: &[f64]) {
        let n = self.n;
        let mut yp = y.to_vec();
        let mut fp = vec![0.0; n];
        for j in 0..n {
            let scale = self.atol[j] / self.rtol.max(1e-12);
            let delta = 1e-7 * y[j].abs().max(scale).max(1e-12);
            yp[j] = y[j] + delta;
            ode.rhs(t, &yp, &mut fp);
            yp[j] = y[j];
            for i in 0..n {
                self.jac[i * n + j] = (fp[i] - f0[i]) / delta;
            }
        }
        self.stats.rhs_evaluations += n;
        self.stats.jacobians += 1;
        self.jac_fresh = true;
        self.have_jac = true;
        self.lu_h = f64::NAN;
    }

    fn factorise(&mut self, h: f64) -> bool {
        let n = self.n;
        let dh = D * h;
        for i in 0..n {
            for j in 0..n {
                self.lu[i * n + j] = -dh * self.jac[i * n + j];
            }
            self.lu[i * n + i] += 1.0;
        }
        self.stats.factorisations += 1;
        self.lu_h = h;
        lu_factor(&mut self.lu, &mut self.piv, n)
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
            lu_solve(&self.lu, &self.piv, self.n, &mut self.res);
            let norm = self.wnorm(&self.res);
            if !norm.is_finite() {
                return None;
            }
            for i in 0..self.n {
                y[i] += self.res[i];
            }
            let rate = norm / previous;
            if norm < 1e-3 || (iter > 1 && rate < 0.9 && rate / (1.0 - rate) * norm < 0.03) {
                ode.rhs(t, y, f_out);
                self.stats.rhs_evaluations += 1;
                return Some(iter);
            }
            if iter > 2 && rate > 0.9 {
                return None;
            }
            previous = norm;
        }
        None
    }

    /// A failed Newton iteration: a fresh Jacobian, or a quarter of the step when it was
    /// fresh already.
    fn newton_failed<O: Ode>(&mut self, ode: &O, t: f64, y: &[f64], f0: &[f64], h: &mut f64) {
        self.stats.rejected += 1;
        if self.jac_fresh {
            *h *= 0.25;
        } else {
            self.jacobian(ode, t, y, f0);
        }
    }

    /// The weighted norm of the embedded error estimate of a step of size `h` from `y` to
    /// `y1` with stage derivatives `k` (filtered through the iteration matrix).
    fn error_norm(&mut self, h: f64, y: &[f64], y1: &[f64], k: [&[f64]; 3]) -> f64 {
        let n = self.n;
        for i in 0..n {
            self.res[i] = h
                * ((WEIGHTS[0] - BHAT[0]) * k[0][i]
                    + (WEIGHTS[1] - BHAT[1]) * k[1][i]
                    + (WEIGHTS[2] - BHAT[2]) * k[2][i]);
        }
        let mut est = std::mem::take(&mut self.res);
        lu_solve(&self.lu, &self.piv, n, &mut est);
        for i in 0..n {
            self.weight[i] = self.atol[i] + self.rtol * y[i].abs().max(y1[i].abs());
        }
        let err = self.wnorm(&est);
        self.res = est;
        err
    }

    /// The next step size after an accepted step of size `h` (`factor` from its error);
    /// `slow`: the Newton iterations were slow, so the Jacobian is refreshed.
    fn adapt_step(&mut self, h: f64, factor: f64, last: bool, slow: bool) {
        self.jac_fresh = false;
        if slow {
            self.have_jac = false;
        }
        let proposed = h * factor;
        // Keep the factorisation when the change would be small.
        if !((0.9..=1.3).contains(&(proposed / h)) || (last && proposed >= self.h)) {
            self.h = proposed;
        } else if !last {
            self.h = h;
        }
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
        let n = self.n;
        let mut f0 = std::mem::take(&mut self.f0);
        let mut z = std::mem::take(&mut self.z);
        let mut y1 = std::mem::take(&mut self.y1);
        let mut k2 = std::mem::take(&mut self.k2);
        let mut k3 = std::mem::take(&mut self.k3);
        let mut tmp = std::mem::take(&mut self.tmp);
        let result = (|| {
            while *t < t_end {
                let remaining = t_end - *t;
                let mut h = self.h.min(self.h_max);
                let last = h >= remaining * (1.0 - 1e-9);
                if last {
                    h = remaining;
                } else if h > 0.5 * remaining {
                    h = 0.5 * remaining;
                }
                ode.rhs(*t, y, &mut f0);
                self.stats.rhs_evaluations += 1;
                for i in 0..n {
                    self.weight[i] = self.atol[i] + self.rtol * y[i].abs();
                }
                if !self.have_jac {
                    self.jacobian(ode, *t, y, &f0);
                }
                loop {
                    if h < self.h_min {
                        return Err((*t, h));
                    }
                    if self.lu_h != h && !self.factorise(h) {
                        if !self.jac_fresh {
                            self.jacobian(ode, *t, y, &f0);
                        }
                        h *= 0.25;
                        self.stats.rejected += 1;
                        continue;
                    }
                    let dh = D * h;
                    // Stage 2 (trapezoid to t + γh).
                    for i in 0..n {
                        tmp[i] = y[i] + dh * f0[i];
                        z[i] = y[i] + GAMMA * h * f0[i];
                    }
                    let it2 = self.newton(ode, *t + GAMMA * h, h, &tmp, &mut z, &mut k2);
                    let Some(it2) = it2 else {
                        self.newton_failed(ode, *t, y, &f0, &mut h);
                        continue;
                    };
                    // Stage 3 (BDF2 to t + h); k2 = f(z) from the stage equation.
                    for i in 0..n {
                        k2[i] = (z[i] - tmp[i]) / dh;
                        tmp[i] = y[i] + W * h * (f0[i] + k2[i]);
                        y1[i] = y[i] + (z[i] - y[i]) / GAMMA;
                    }
                    let it3 = self.newton(ode, *t + h, h, &tmp, &mut y1, &mut k3);
                    let Some(it3) = it3 else {
                        self.newton_failed(ode, *t, y, &f0, &mut h);
                        continue;
                    };
                    for i in 0..n {
                        k3[i] = (y1[i] - tmp[i]) / dh;
                    }
                    let err = self.error_norm(h, y, &y1, [&f0, &k2, &k3]);
                    if !err.is_finite() {
                        self.stats.rejected += 1;
                        h *= 0.25;
                        continue;
                    }
                    let factor = (0.9 * err.max(1e-10).powf(-1.0 / 3.0)).clamp(0.2, 4.0);
                    if err > 1.0 {
                        self.stats.rejected += 1;
                        h *= factor.min(0.9);
                        if !self.jac_fresh {
                            self.jacobian(ode, *t, y, &f0);
                        }
                        continue;
                    }
                    // Accepted. (`h` may have been cut since `last` was decided.)
                    let last = last && h >= remaining * (1.0 - 1e-9);
                    on_step(&StepView {
                        t: *t,
                        h,
                        stages: [y, &z, &y1],
                    });
                    y.copy_from_slice(&y1);
                    *t = if last { t_end } else { *t + h };
                    self.stats.steps += 1;
                    self.adapt_step(h, factor, last, it2 + it3 > 6);
                    if !y.iter().all(|v| v.is_finite()) {
                        return Err((*t, h));
                    }
                    break;
                }
            }
            Ok(())
        })();
        self.f0 = f0;
        self.z = z;
        self.y1 = y1;
        self.k2 = k2;
        self.k3 = k3;
        self.tmp = tmp;
        result
    }
}

/// In-place LU factorisation with partial pivoting of the row-major `n × n` matrix `a`.
/// Returns false if it is singular.
pub fn lu_factor(a: &mut [f64], piv: &mut [usize], n: usize) -> bool {
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        piv[k] = p;
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
        }
        let pivot = a[k * n + k];
        for i in k + 1..n {
            let m = a[i * n + k] / pivot;
            a[i * n + k] = m;
            if m != 0.0 {
                for j in k + 1..n {
                    a[i * n + j] -= m * a[k * n + j];
                }
            }
        }
    }
    true
}

/// Solves `A x = b` in place with the factors of [`lu_factor`].
pub fn lu_solve(lu: &[f64], piv: &[usize], n: usize, b: &mut [f64]) {
    for k in 0..n {
        b.swap(k, piv[k]);
    }
    for i in 0..n {
        let mut s = b[i];
        for j in 0..i {
            s -= lu[i * n + j] * b[j];
        }
        b[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for j in i + 1..n {
            s -= lu[i * n + j] * b[j];
        }
        b[i] = s / lu[i * n + i];
    }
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
}
