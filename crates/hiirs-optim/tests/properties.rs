//! Property tests of the sorting and indicator routines on random point sets.

use hiirs_optim::dominance::{constrained_dominates, constrained_domination, dominates};
use hiirs_optim::indicators::hypervolume;
use hiirs_optim::survival::{crowding_distance, fast_non_dominated_sort};
use hiirs_optim::Individual;
use proptest::prelude::*;
use std::cmp::Ordering;

fn points(dim: usize) -> impl Strategy<Value = Vec<Vec<f64>>> {
    prop::collection::vec(prop::collection::vec(0.0f64..1.0, dim), 1..40)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Fronts partition the set; nobody is dominated by a member of its own or a later
    /// front, and every member of front k > 0 is dominated by someone in front k − 1.
    #[test]
    fn non_dominated_sort_is_consistent(pts in points(3)) {
        let pop: Vec<Individual> = pts.iter().cloned().map(Individual::from_objectives).collect();
        let fronts = fast_non_dominated_sort(&pop);
        let mut all: Vec<usize> = fronts.iter().flatten().copied().collect();
        all.sort();
        prop_assert_eq!(all, (0..pts.len()).collect::<Vec<_>>());
        for (k, front) in fronts.iter().enumerate() {
            for &i in front {
                for later in &fronts[k..] {
                    for &j in later {
                        prop_assert!(!dominates(&pts[j], &pts[i]));
                    }
                }
                if k > 0 {
                    prop_assert!(fronts[k - 1].iter().any(|&j| dominates(&pts[j], &pts[i])));
                }
            }
            let d = crowding_distance(&pop, front);
            prop_assert!(d.iter().all(|v| *v >= 0.0));
            prop_assert!(d.iter().filter(|v| v.is_infinite()).count() >= front.len().min(2));
        }
    }

    /// The one-pass comparison gives constrained domination both ways, on coarse (tied)
    /// objectives, NaN, feasible and infeasible individuals.
    #[test]
    fn one_pass_domination_is_both_directions(
        a in prop::collection::vec(0u8..4, 3),
        b in prop::collection::vec(0u8..4, 3),
        ga in -1i8..3,
        gb in -1i8..3,
    ) {
        let value = |k: u8| if k == 3 { f64::NAN } else { f64::from(k) };
        let make = |o: &[u8], g: i8| {
            Individual::new(vec![], o.iter().map(|&k| value(k)).collect(), vec![f64::from(g)])
        };
        let (a, b) = (make(&a, ga), make(&b, gb));
        let expected = match (constrained_dominates(&a, &b), constrained_dominates(&b, &a)) {
            (true, false) => Some(Ordering::Less),
            (false, true) => Some(Ordering::Greater),
            (false, false) => None,
            (true, true) => unreachable!("domination is asymmetric"),
        };
        prop_assert_eq!(constrained_domination(&a, &b), expected);
    }

    /// The hypervolume does not change when the points are reversed or when dominated
    /// points are added, and it never exceeds the reference box.
    #[test]
    fn hypervolume_invariances(pts in points(3), dim in 2usize..=3) {
        let pts: Vec<Vec<f64>> = pts.into_iter().map(|p| p[..dim].to_vec()).collect();
        let r = vec![1.0; dim];
        let hv = hypervolume(&pts, &r).unwrap();
        prop_assert!((0.0..=1.0).contains(&hv));
        let mut rev = pts.clone();
        rev.reverse();
        prop_assert!((hypervolume(&rev, &r).unwrap() - hv).abs() < 1e-12);
        let mut more = pts.clone();
        for p in &pts {
            more.push(p.iter().map(|v| (v + 0.5 * (1.0 - v)).min(1.0)).collect());
        }
        prop_assert!((hypervolume(&more, &r).unwrap() - hv).abs() < 1e-12);
        // Monte-Carlo-free lower bound: the largest single box.
        let best_box = pts
            .iter()
            .map(|p| p.iter().map(|v| 1.0 - v).product::<f64>())
            .fold(0.0, f64::max);
        prop_assert!(hv >= best_box - 1e-12);
    }

    /// On points of a 0.1 grid the exact hypervolume equals a count of dominated grid cells.
    #[test]
    fn hypervolume_matches_cell_count_on_a_grid(
        cells in prop::collection::vec(prop::collection::vec(0u8..10, 3), 1..25)
    ) {
        let pts: Vec<Vec<f64>> = cells
            .iter()
            .map(|c| c.iter().map(|&v| f64::from(v) / 10.0).collect())
            .collect();
        let hv3 = hypervolume(&pts, &[1.0, 1.0, 1.0]).unwrap();
        let mut count3 = 0usize;
        let mut count2 = 0usize;
        for i in 0..10u8 {
            for j in 0..10u8 {
                if cells.iter().any(|c| c[0] <= i && c[1] <= j) {
                    count2 += 1;
                }
                for k in 0..10u8 {
                    if cells.iter().any(|c| c[0] <= i && c[1] <= j && c[2] <= k) {
                        count3 += 1;
                    }
                }
            }
        }
        prop_assert!((hv3 - count3 as f64 * 1e-3).abs() < 1e-9, "{} vs {}", hv3, count3);
        let pts2: Vec<Vec<f64>> = pts.iter().map(|p| p[..2].to_vec()).collect();
        let hv2 = hypervolume(&pts2, &[1.0, 1.0]).unwrap();
        prop_assert!((hv2 - count2 as f64 * 1e-2).abs() < 1e-9, "{} vs {}", hv2, count2);
    }
}
