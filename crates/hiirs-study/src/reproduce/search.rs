//! A deterministic compass (pattern) search that polishes the GA's best design, in the unit
//! coordinates of the design variables (log-scaled where the range spans decades).
//! Evaluations run in parallel with rayon and are collected in order, so results do not
//! depend on the thread count.

use rayon::prelude::*;

use crate::DesignVariable;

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

fn physical(vars: &[DesignVariable], u: &[f64]) -> Vec<f64> {
    vars.iter()
        .zip(u)
        .map(|(v, &u)| v.value_at_unit(u))
        .collect()
}

/// The unit coordinate of a physical value (0.5 when it has none).
fn unit(var: &DesignVariable, x: f64) -> f64 {
    let u = var.unit_of(x);
    if u.is_finite() {
        u
    } else {
        0.5
    }
}

/// A compass search from the physical point `x0` with initial unit step `step`, down to
/// `tolerance`: polishes the result of another optimiser.
pub fn polish<F>(vars: &[DesignVariable], f: F, x0: &[f64], step: f64, tolerance: f64) -> Minimum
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polish_improves_a_start() {
        let vars = [DesignVariable::scaled("a", -1.0, 1.0)];
        let m = polish(&vars, |x| (x[0] - 0.25).powi(2), &[0.9], 0.1, 1e-7);
        assert!((m.x[0] - 0.25).abs() < 1e-5, "{m:?}");
    }
}
