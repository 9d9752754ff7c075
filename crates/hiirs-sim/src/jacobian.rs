//! The Jacobian of a system by finite differences over column groups (Curtis, Powell & Reid,
//! *J. Inst. Math. Appl.* 13, 1974): columns that share no non-zero row are perturbed
//! together, so one right-hand side gives a whole group. The pattern comes from the system
//! ([`crate::integrate::Ode::jacobian_pattern`]); a dense Jacobian costs `n` right-hand sides, the
//! HIIRS's 25 (or 30) states need 10.

use crate::integrate::Ode;

/// The column groups of a sparsity pattern and a workspace for taking the Jacobian.
#[derive(Debug, Clone)]
pub struct GroupedJacobian {
    n: usize,
    /// `rows[j]`: the rows in which column `j` may be non-zero.
    rows: Vec<Vec<usize>>,
    groups: Vec<Vec<usize>>,
    scales: Vec<f64>,
    perturbed: Vec<f64>,
    derivative: Vec<f64>,
}

impl GroupedJacobian {
    /// The groups of `pattern` (`pattern[i]`: the columns row `i` reads), coloured greedily;
    /// `scales[j]` is the size below which state `j` is perturbed as if it were that large.
    pub fn new(pattern: &[Vec<usize>], scales: Vec<f64>) -> Self {
        let n = pattern.len();
        let mut rows = vec![Vec::new(); n];
        for (i, columns) in pattern.iter().enumerate() {
            for &j in columns {
                rows[j].push(i);
            }
        }
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut used: Vec<Vec<bool>> = Vec::new();
        for (j, column) in rows.iter().enumerate() {
            let free = used.iter().position(|u| column.iter().all(|&i| !u[i]));
            let g = free.unwrap_or_else(|| {
                used.push(vec![false; n]);
                groups.push(Vec::new());
                groups.len() - 1
            });
            column.iter().for_each(|&i| used[g][i] = true);
            groups[g].push(j);
        }
        GroupedJacobian {
            n,
            rows,
            groups,
            scales,
            perturbed: vec![0.0; n],
            derivative: vec![0.0; n],
        }
    }

    /// Right-hand sides one Jacobian costs.
    pub fn evaluations(&self) -> usize {
        self.groups.len()
    }

    /// The increment of state `j` at value `yj`.
    fn delta(&self, j: usize, yj: f64) -> f64 {
        1e-7 * yj.abs().max(self.scales[j]).max(1e-12)
    }

    /// Writes `∂f/∂y` at `(t, y)` (given `f0 = f(t, y)`) into `jac`, row-major `n × n`.
    pub fn compute<O: Ode + ?Sized>(
        &mut self,
        ode: &O,
        t: f64,
        y: &[f64],
        f0: &[f64],
        jac: &mut [f64],
    ) {
        let n = self.n;
        jac[..n * n].iter_mut().for_each(|v| *v = 0.0);
        self.perturbed.copy_from_slice(y);
        for g in 0..self.groups.len() {
            for &j in &self.groups[g] {
                self.perturbed[j] = y[j] + self.delta(j, y[j]);
            }
            ode.rhs(t, &self.perturbed, &mut self.derivative);
            for &j in &self.groups[g] {
                let delta = self.perturbed[j] - y[j];
                for &i in &self.rows[j] {
                    jac[i * n + j] = (self.derivative[i] - f0[i]) / delta;
                }
                self.perturbed[j] = y[j];
            }
        }
    }
}
