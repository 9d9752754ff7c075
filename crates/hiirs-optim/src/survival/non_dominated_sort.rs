use std::cmp::Ordering;

use crate::dominance::{constrained_domination, domination_of};
use crate::Individual;

/// Fast non-dominated sort (Deb et al. 2002, §III-A), `O(M N²)`, under constrained
/// domination (Definition 1; plain Pareto dominance when there are no constraints).
///
/// Returns the fronts in order: `fronts[0]` holds the indices of the non-dominated
/// individuals, `fronts[1]` those dominated only by members of `fronts[0]`, and so on. Indices
/// inside a front are ascending.
pub fn fast_non_dominated_sort(population: &[Individual]) -> Vec<Vec<usize>> {
    let n = population.len();
    let m = population.first().map_or(0, |i| i.objectives.len());
    let general = || {
        sort_by(n, |p, q| {
            constrained_domination(&population[p], &population[q])
        })
    };
    if population.iter().any(|i| i.objectives.len() != m) {
        return general();
    }
    match m {
        2 => flat_sort::<2>(population),
        3 => flat_sort::<3>(population),
        4 => flat_sort::<4>(population),
        _ => general(),
    }
}

/// The sort of `M`-objective individuals, their objectives side by side in one array: the
/// N² comparisons read no scattered vectors, and each is unrolled over the objectives.
fn flat_sort<const M: usize>(population: &[Individual]) -> Vec<Vec<usize>> {
    let objectives: Vec<[f64; M]> = population
        .iter()
        .map(|i| std::array::from_fn(|k| i.objectives[k]))
        .collect();
    let violation: Vec<f64> = population.iter().map(|i| i.violation).collect();
    sort_by(population.len(), |p, q| {
        domination_of(
            (violation[p], &objectives[p]),
            (violation[q], &objectives[q]),
        )
    })
}

/// The fronts of `n` individuals under `domination(p, q)` (`Less`: `p` dominates `q`).
fn sort_by(n: usize, domination: impl Fn(usize, usize) -> Option<Ordering>) -> Vec<Vec<usize>> {
    let mut dominated_by: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut domination_count = vec![0usize; n];
    for p in 0..n {
        for q in (p + 1)..n {
            match domination(p, q) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Deb's procedure as printed: lists of the dominated, comparing the individuals.
    fn reference_sort(population: &[Individual]) -> Vec<Vec<usize>> {
        let n = population.len();
        let mut dominated_by: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut count = vec![0usize; n];
        for p in 0..n {
            for q in 0..n {
                if p != q && crate::dominance::constrained_dominates(&population[p], &population[q])
                {
                    dominated_by[p].push(q);
                    count[q] += 1;
                }
            }
        }
        let mut fronts = Vec::new();
        let mut current: Vec<usize> = (0..n).filter(|&i| count[i] == 0).collect();
        while !current.is_empty() {
            let mut next = Vec::new();
            for &p in &current {
                for &q in &dominated_by[p] {
                    count[q] -= 1;
                    if count[q] == 0 {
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

    /// The sort over the flat objective array gives the fronts of the sort comparing the
    /// individuals themselves, with ties, duplicates and infeasible members.
    #[test]
    fn flat_sort_equals_the_sort_over_individuals() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut deep = false;
        for case in 0..200 {
            let (n, m) = (1 + case % 150, 1 + case % 5);
            let population: Vec<Individual> = (0..n)
                .map(|_| {
                    let objectives = (0..m)
                        .map(|_| (rng.random::<f64>() * 5.0).floor())
                        .collect();
                    let g = if case % 2 == 0 {
                        vec![rng.random::<f64>() - 0.8]
                    } else {
                        Vec::new()
                    };
                    Individual::new(Vec::new(), objectives, g)
                })
                .collect();
            let direct = reference_sort(&population);
            deep |= direct.len() > 3;
            assert_eq!(fast_non_dominated_sort(&population), direct, "case {case}");
        }
        assert!(deep, "no case with more than three fronts");
    }
}
