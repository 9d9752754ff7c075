use crate::OptimRng;
use rand::seq::SliceRandom;
use rand::Rng;
use std::cmp::Ordering;

/// Binary tournament selection (Goldberg & Deb 1991), drawn as in Deb's NSGA-II C code:
/// candidates come from successive random permutations of the pool, so every member enters
/// the same number of tournaments (±1); each consecutive pair competes once.
///
/// `compare(a, b)` returns `Ordering::Less` when `a` is better; a tie is decided by a fair
/// coin. Returns `count` winners (indices into the pool). Returns an empty vector for an empty
/// pool; a pool of one always returns that member.
pub fn binary_tournament<F>(
    pool_size: usize,
    count: usize,
    rng: &mut OptimRng,
    mut compare: F,
) -> Vec<usize>
where
    F: FnMut(usize, usize) -> Ordering,
{
    if pool_size == 0 {
        return Vec::new();
    }
    if pool_size == 1 {
        return vec![0; count];
    }
    let mut candidates = Vec::with_capacity(2 * count + pool_size);
    while candidates.len() < 2 * count {
        let mut perm: Vec<usize> = (0..pool_size).collect();
        perm.shuffle(rng);
        candidates.extend(perm);
    }
    let mut winners = Vec::with_capacity(count);
    for k in 0..count {
        let (a, b) = (candidates[2 * k], candidates[2 * k + 1]);
        let w = match compare(a, b) {
            Ordering::Less => a,
            Ordering::Greater => b,
            Ordering::Equal => {
                if rng.random::<f64>() <= 0.5 {
                    a
                } else {
                    b
                }
            }
        };
        winners.push(w);
    }
    winners
}
