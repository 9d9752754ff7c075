use super::{crowding_distance, fast_non_dominated_sort};
use crate::Individual;

/// The survivors chosen by [`rank_and_crowding_survival`], with their rank and crowding
/// distance (as computed on their whole front of the merged population).
#[derive(Debug, Clone, PartialEq)]
pub struct RankedSelection {
    /// Indices of the survivors in the merged population, in order of preference.
    pub indices: Vec<usize>,
    /// Non-domination rank of each survivor (0 = best front).
    pub rank: Vec<usize>,
    /// Crowding distance of each survivor.
    pub crowding: Vec<f64>,
}

/// NSGA-II's elitist (μ+λ) survival (Deb et al. 2002, §III-C): sort the merged population into
/// fronts, take whole fronts while they fit, and fill the remaining places from the next front
/// in descending crowding distance (ties broken by index).
///
/// `count` larger than the population keeps everyone.
pub fn rank_and_crowding_survival(merged: &[Individual], count: usize) -> RankedSelection {
    let fronts = fast_non_dominated_sort(merged);
    let mut out = RankedSelection {
        indices: Vec::with_capacity(count),
        rank: Vec::with_capacity(count),
        crowding: Vec::with_capacity(count),
    };
    for (r, front) in fronts.iter().enumerate() {
        if out.indices.len() >= count {
            break;
        }
        let distance = crowding_distance(merged, front);
        let room = count - out.indices.len();
        let mut order: Vec<usize> = (0..front.len()).collect();
        if front.len() > room {
            order.sort_by(|&a, &b| distance[b].total_cmp(&distance[a]));
            order.truncate(room);
        }
        for k in order {
            out.indices.push(front[k]);
            out.rank.push(r);
            out.crowding.push(distance[k]);
        }
    }
    out
}
