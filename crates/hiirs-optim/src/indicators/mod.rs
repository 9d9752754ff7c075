//! Quality indicators of a Pareto-front approximation, kept apart from the algorithms.

mod hypervolume;
mod igd;

pub use hypervolume::hypervolume;
pub use igd::{igd, igd_plus};
