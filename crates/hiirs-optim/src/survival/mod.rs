//! Survival procedures of NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002): fast
//! non-dominated sorting, crowding distance and (μ+λ) survival by rank and crowding.

mod crowding;
mod non_dominated_sort;
mod rank_and_crowding;

pub use crowding::crowding_distance;
pub use non_dominated_sort::{fast_non_dominated_sort, ranks_from_fronts};
pub use rank_and_crowding::{rank_and_crowding_survival, RankedSelection};
