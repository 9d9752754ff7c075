use std::cmp::Ordering;

use crate::dominance::constrained_domination;
use crate::Individual;

/// Fast non-dominated sort (Deb et al. 2002, §III-A), `O(M N²)`, under constrained
/// domination (Definition 1; plain Pareto dominance when there are no constraints).
///
/// Returns the fronts in order: `fronts[0]` holds the indices of the non-dominated
/// individuals, `fronts[1]` those dominated only by members of `fronts[0]`, and so on. Indices
/// inside a front are ascending.
pub fn fast_non_dominated_sort(population: &[Individual]) -> Vec<Vec<usize>> {
    let n = population.len();
    let mut dominated_by: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut domination_count = vec![0usize; n];
    for p in 0..n {
        for q in (p + 1)..n {
            match constrained_domination(&population[p], &population[q]) {
                Some(Ordering::Less) => {
                    dominated_by[p].push(q);
                    domination_count[q] += 1;
                }
                Some(Ordering::Greater) => {
                    dominated_by[q].push(p);
                    domination_count[p] += 1;
                }
                _ => {}
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| domination_count[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &p in &current {
            for &q in &dominated_by[p] {
                domination_count[q] -= 1;
                if domination_count[q] == 0 {
                    next.push(q);
                }
            }
        }
        next.sort_unstable();
        fronts.push(current);
        current = next;
    }
    fronts
}

/// The rank (0 = first front) of each of `n` individuals from the fronts.
pub fn ranks_from_fronts(fronts: &[Vec<usize>], n: usize) -> Vec<usize> {
    let mut rank = vec![usize::MAX; n];
    for (r, front) in fronts.iter().enumerate() {
        for &i in front {
            rank[i] = r;
        }
    }
    rank
}
