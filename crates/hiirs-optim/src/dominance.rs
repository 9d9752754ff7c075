//! Dominance relations: Pareto dominance, Deb's constrained domination (Deb et al. 2002,
//! §VI) and Deb's feasibility rules for single-objective comparison (Deb 2000).

use crate::Individual;
use std::cmp::Ordering;

/// Pareto dominance of two objective vectors (minimisation): `a` dominates `b` when it is no
/// worse in every objective and strictly better in at least one.
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    let mut strictly_better = false;
    for (&x, &y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        if x < y {
            strictly_better = true;
        }
    }
    strictly_better
}

/// Constrained domination (Deb, Pratap, Agarwal & Meyarivan 2002, Definition 1): `a`
/// constrained-dominates `b` when (1) `a` is feasible and `b` is not, or (2) both are
/// infeasible and `a` has the smaller total violation, or (3) both are feasible and `a`
/// Pareto-dominates `b`.
pub fn constrained_dominates(a: &Individual, b: &Individual) -> bool {
    match (a.is_feasible(), b.is_feasible()) {
        (true, false) => true,
        (false, true) => false,
        (false, false) => a.violation < b.violation,
        (true, true) => dominates(&a.objectives, &b.objectives),
    }
}

/// Which of `a`, `b` constrained-dominates the other, in one pass over the objectives:
/// `Less` when `a` dominates `b`, `Greater` when `b` dominates `a`, `None` when neither
/// (the same answers as [`constrained_dominates`] both ways).
pub fn constrained_domination(a: &Individual, b: &Individual) -> Option<Ordering> {
    domination_of((a.violation, &a.objectives), (b.violation, &b.objectives))
}

/// [`constrained_domination`] of two individuals given by their total violation and their
/// objectives (for callers that keep the objectives in one flat array).
#[inline]
pub(crate) fn domination_of(a: (f64, &[f64]), b: (f64, &[f64])) -> Option<Ordering> {
    // `Individual::is_feasible`.
    match (a.0 <= 0.0, b.0 <= 0.0) {
        (true, false) => Some(Ordering::Less),
        (false, true) => Some(Ordering::Greater),
        (false, false) => match a.0.partial_cmp(&b.0) {
            Some(Ordering::Equal) | None => None,
            o => o,
        },
        (true, true) => {
            let (mut a_better, mut b_better) = (false, false);
            for (&x, &y) in a.1.iter().zip(b.1) {
                a_better |= x < y;
                b_better |= y < x;
            }
            match (a_better, b_better) {
                (true, false) => Some(Ordering::Less),
                (false, true) => Some(Ordering::Greater),
                _ => None,
            }
        }
    }
}

/// Deb's (2000) feasibility rules for a single objective (the first one): a feasible solution
/// beats an infeasible one, of two infeasible ones the smaller violation wins, of two
/// feasible ones the smaller objective wins. `Ordering::Less` means `a` is better.
pub fn feasibility_order(a: &Individual, b: &Individual) -> Ordering {
    match (a.is_feasible(), b.is_feasible()) {
        (true, false) => Ordering::Less,
        (false, true) => Ordering::Greater,
        (false, false) => a.violation.total_cmp(&b.violation),
        (true, true) => a.objectives[0].total_cmp(&b.objectives[0]),
    }
}
