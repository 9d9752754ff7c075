//! Non-dominated sorting, crowding distance and constrained domination on hand-made sets.

use hiirs_optim::dominance::{constrained_dominates, dominates, feasibility_order};
use hiirs_optim::survival::{
    crowding_distance, fast_non_dominated_sort, rank_and_crowding_survival, ranks_from_fronts,
};
use hiirs_optim::Individual;
use std::cmp::Ordering;

fn pop(points: &[[f64; 2]]) -> Vec<Individual> {
    points
        .iter()
        .map(|p| Individual::from_objectives(p.to_vec()))
        .collect()
}

#[test]
fn pareto_dominance() {
    assert!(dominates(&[1.0, 2.0], &[2.0, 2.0]));
    assert!(!dominates(&[1.0, 2.0], &[1.0, 2.0]));
    assert!(!dominates(&[1.0, 3.0], &[2.0, 2.0]));
}

#[test]
fn non_dominated_sort_small_example() {
    // Front 0: (1,4), (2,2), (4,1); front 1: (3,3), (2,5), (5,2); front 2: (4,4); front 3: (5,5)
    let p = pop(&[
        [3.0, 3.0],
        [1.0, 4.0],
        [5.0, 5.0],
        [2.0, 2.0],
        [4.0, 4.0],
        [4.0, 1.0],
        [2.0, 5.0],
        [5.0, 2.0],
    ]);
    let fronts = fast_non_dominated_sort(&p);
    assert_eq!(fronts, vec![vec![1, 3, 5], vec![0, 6, 7], vec![4], vec![2]]);
    assert_eq!(ranks_from_fronts(&fronts, 8), vec![1, 0, 3, 0, 2, 0, 1, 1]);
}

#[test]
fn duplicates_share_a_front() {
    let p = pop(&[[1.0, 1.0], [1.0, 1.0], [2.0, 2.0]]);
    assert_eq!(fast_non_dominated_sort(&p), vec![vec![0, 1], vec![2]]);
}

#[test]
fn crowding_distance_small_example() {
    // Front sorted by f1: (0,4), (1,2), (2,1), (4,0); ranges 4 and 4.
    let p = pop(&[[2.0, 1.0], [0.0, 4.0], [4.0, 0.0], [1.0, 2.0]]);
    let d = crowding_distance(&p, &[0, 1, 2, 3]);
    assert!(d[1].is_infinite() && d[2].is_infinite());
    // (1,2): (2-0)/4 + (4-1)/4 = 1.25; (2,1): (4-1)/4 + (2-0)/4 = 1.25
    assert!((d[3] - 1.25).abs() < 1e-15, "{d:?}");
    assert!((d[0] - 1.25).abs() < 1e-15, "{d:?}");
    // Two or fewer members are all boundary points.
    assert!(crowding_distance(&p, &[0, 1])
        .iter()
        .all(|v| v.is_infinite()));
    assert!(crowding_distance(&p, &[]).is_empty());
}

#[test]
fn survival_fills_last_front_by_crowding() {
    // Front 0: (0,0) alone; front 1: four points; keep 3 -> the two boundary points of
    // front 1 and its least crowded interior point.
    let p = pop(&[[0.0, 0.0], [1.0, 5.0], [2.0, 3.0], [2.5, 2.5], [5.0, 1.0]]);
    let s = rank_and_crowding_survival(&p, 4);
    assert_eq!(s.rank, vec![0, 1, 1, 1]);
    assert_eq!(&s.indices[..1], &[0]);
    let mut rest = s.indices[1..].to_vec();
    rest.sort();
    // Interior: (2,3): (2.5-1)/4 + (5-2.5)/4 = 1.0; (2.5,2.5): (5-2)/4 + (3-1)/4 = 1.25.
    assert_eq!(rest, vec![1, 3, 4]);
    assert!(s.crowding[0].is_infinite());
}

#[test]
fn constrained_domination_rules() {
    let feasible_bad = Individual::new(vec![], vec![10.0, 10.0], vec![-1.0]);
    let infeasible_good = Individual::new(vec![], vec![0.0, 0.0], vec![0.5]);
    let infeasible_worse = Individual::new(vec![], vec![0.0, 0.0], vec![2.0]);
    // A feasible solution beats an infeasible one whatever the objectives.
    assert!(constrained_dominates(&feasible_bad, &infeasible_good));
    assert!(!constrained_dominates(&infeasible_good, &feasible_bad));
    // Among infeasible ones, less violation wins.
    assert!(constrained_dominates(&infeasible_good, &infeasible_worse));
    assert!(!constrained_dominates(&infeasible_worse, &infeasible_good));
    // Feasibility rules for a single objective.
    assert_eq!(
        feasibility_order(&feasible_bad, &infeasible_good),
        Ordering::Less
    );
    assert_eq!(
        feasibility_order(&infeasible_worse, &infeasible_good),
        Ordering::Greater
    );
    let p = vec![
        infeasible_worse.clone(),
        infeasible_good.clone(),
        feasible_bad.clone(),
    ];
    assert_eq!(fast_non_dominated_sort(&p), vec![vec![2], vec![1], vec![0]]);
}
