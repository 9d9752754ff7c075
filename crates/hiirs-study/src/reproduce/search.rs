//! Helpers of the report's optimisations: a deterministic compass (pattern) search that
//! polishes the GA's best design (log-scaled where the range spans decades), and Spearman's
//! rank correlation for the trade-offs on the front. Evaluations run in parallel with rayon
//! and are collected in order, so results do not depend on the thread count.

use rayon::prelude::*;

/// One decision variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Var {
    /// Config key.
    pub key: String,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Log-spaced grid and steps.
    pub log: bool,
}

impl Var {
    /// A variable; log spacing when the range spans more than a decade.
    pub fn new(key: &str, lower: f64, upper: f64) -> Self {
        Var {
            key: key.into(),
            lower,
            upper,
            log: lower > 0.0 && upper / lower > 10.0,
        }
    }

    /// The physical value of the unit coordinate `u ∈ [0, 1]`.
    pub fn value(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        if self.log {
            (self.lower.ln() + u * (self.upper.ln() - self.lower.ln())).exp()
        } else {
            self.lower + u * (self.upper - self.lower)
        }
    }
}

/// The best point found.
#[derive(Debug, Clone, PartialEq)]
pub struct Minimum {
    /// Physical values, in variable order.
    pub x: Vec<f64>,
    /// Objective value.
    pub value: f64,
    /// Objective evaluations used.
    pub evaluations: usize,
}

fn physical(vars: &[Var], u: &[f64]) -> Vec<f64> {
    vars.iter().zip(u).map(|(v, &u)| v.value(u)).collect()
}

/// The unit coordinate of a physical value (inverse of [`Var::value`]).
fn unit(var: &Var, x: f64) -> f64 {
    let u = if var.log {
        (x.ln() - var.lower.ln()) / (var.upper.ln() - var.lower.ln())
    } else {
        (x - var.lower) / (var.upper - var.lower)
    };
    if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        0.5
    }
}

/// A compass search from the physical point `x0` with initial unit step `step`, down to
/// `tolerance`: polishes the result of another optimiser.
pub fn polish<F>(vars: &[Var], f: F, x0: &[f64], step: f64, tolerance: f64) -> Minimum
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    let score = |u: &[f64]| {
        let v = f(&physical(vars, u));
        if v.is_finite() {
            v
        } else {
            f64::INFINITY
        }
    };
    let u0: Vec<f64> = vars.iter().zip(x0).map(|(v, &x)| unit(v, x)).collect();
    let v0 = score(&u0);
    let (u, value, used) = compass(&score, u0, v0, step, tolerance);
    Minimum {
        x: physical(vars, &u),
        value,
        evaluations: used + 1,
    }
}

/// The compass search in unit coordinates: returns the point, its value and the
/// evaluations used.
fn compass(
    score: &(dyn Fn(&[f64]) -> f64 + Sync),
    mut u: Vec<f64>,
    mut value: f64,
    mut step: f64,
    tolerance: f64,
) -> (Vec<f64>, f64, usize) {
    let mut evaluations = 0;
    while step >= tolerance {
        let neighbours: Vec<Vec<f64>> = (0..u.len())
            .flat_map(|d| {
                [-1.0, 1.0].into_iter().map({
                    let u = &u;
                    move |sign| {
                        let mut n = u.clone();
                        n[d] = (n[d] + sign * step).clamp(0.0, 1.0);
                        n
                    }
                })
            })
            .collect();
        let scores: Vec<f64> = neighbours.par_iter().map(|n| score(n)).collect();
        evaluations += neighbours.len();
        let (k, &s) = scores
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1).then(a.0.cmp(&b.0)))
            .expect("neighbours");
        if s < value {
            value = s;
            u = neighbours[k].clone();
        } else {
            step /= 2.0;
        }
    }
    (u, value, evaluations)
}

/// Spearman's rank correlation of two samples (average ranks for ties); `None` when
/// either sample is constant or shorter than 3.
pub fn spearman(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.len() != b.len() || a.len() < 3 {
        return None;
    }
    let ranks = |v: &[f64]| {
        let mut order: Vec<usize> = (0..v.len()).collect();
        order.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        let mut r = vec![0.0; v.len()];
        let mut k = 0;
        while k < order.len() {
            let mut end = k;
            while end + 1 < order.len() && v[order[end + 1]] == v[order[k]] {
                end += 1;
            }
            let mean = (k + end) as f64 / 2.0;
            for &i in &order[k..=end] {
                r[i] = mean;
            }
            k = end + 1;
        }
        r
    };
    let (ra, rb) = (ranks(a), ranks(b));
    let n = a.len() as f64;
    let (ma, mb) = (ra.iter().sum::<f64>() / n, rb.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in ra.iter().zip(&rb) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    (saa > 0.0 && sbb > 0.0).then(|| sab / (saa * sbb).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polish_improves_a_start() {
        let vars = [Var::new("a", -1.0, 1.0)];
        let m = polish(&vars, |x| (x[0] - 0.25).powi(2), &[0.9], 0.1, 1e-7);
        assert!((m.x[0] - 0.25).abs() < 1e-5, "{m:?}");
    }

    #[test]
    fn rank_correlation() {
        let r = spearman(&[1.0, 2.0, 3.0, 4.0], &[4.0, 3.0, 2.0, 1.0]).unwrap();
        assert!((r + 1.0).abs() < 1e-12);
        assert!(spearman(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]).is_none());
    }
}
