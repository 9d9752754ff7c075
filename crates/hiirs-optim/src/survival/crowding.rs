use crate::Individual;

/// Crowding distance of the members of one front (Deb et al. 2002, §III-B).
///
/// For each objective the front is sorted by value; the two boundary solutions get an
/// infinite distance and every other one adds the normalised gap
/// `(f[next] - f[prev]) / (f_max - f_min)` between its neighbours. An objective whose values
/// are all equal adds nothing. Returns one distance per entry of `front`, in its order. Ties
/// in the sort are broken by position in `front`, so the result is deterministic.
pub fn crowding_distance(population: &[Individual], front: &[usize]) -> Vec<f64> {
    let l = front.len();
    let mut distance = vec![0.0; l];
    if l == 0 {
        return distance;
    }
    if l <= 2 {
        return vec![f64::INFINITY; l];
    }
    let m = population[front[0]].objectives.len();
    let mut order: Vec<usize> = (0..l).collect();
    for obj in 0..m {
        let value = |k: usize| population[front[k]].objectives[obj];
        order.sort_by(|&a, &b| value(a).total_cmp(&value(b)));
        let (first, last) = (order[0], order[l - 1]);
        distance[first] = f64::INFINITY;
        distance[last] = f64::INFINITY;
        let span = value(last) - value(first);
        if span <= 0.0 {
            continue;
        }
        for k in 1..l - 1 {
            let i = order[k];
            if distance[i].is_finite() {
                distance[i] += (value(order[k + 1]) - value(order[k - 1])) / span;
            }
        }
    }
    distance
}
