//! NSGA-II on DTLZ2 (3 objectives, 12 variables): prints the final front as CSV (objectives,
//! then variables) on stdout and IGD / hypervolume on stderr.
//!
//! `cargo run -p hiirs-optim --release --example dtlz2 -- [generations] [seed] [population]`

mod common;

use hiirs_optim::test_problems::Dtlz2;

fn main() {
    let problem = Dtlz2::new(12, 3);
    let front = problem.pareto_front(5_000);
    common::run("DTLZ2", &problem, front, vec![1.1, 1.1, 1.1], 300);
}
