//! Variation and selection operators, each a small named piece as in pymoo
//! (`operators/crossover/sbx`, `operators/mutation/pm`, `operators/selection/tournament`).

mod polynomial_mutation;
mod sbx;
mod tournament;

pub use polynomial_mutation::PolynomialMutation;
pub use sbx::SimulatedBinaryCrossover;
pub use tournament::binary_tournament;

use crate::{Bounds, OptimRng};
use rand::Rng;

/// Designs drawn uniformly inside the bounds (the initial population).
pub fn random_designs(bounds: &Bounds, count: usize, rng: &mut OptimRng) -> Vec<Vec<f64>> {
    (0..count)
        .map(|_| {
            bounds
                .lower()
                .iter()
                .zip(bounds.upper())
                .map(|(&lo, &hi)| lo + rng.random::<f64>() * (hi - lo))
                .collect()
        })
        .collect()
}
