//! NSGA-II on ZDT3 (30 variables): prints the final front as CSV (objectives, then
//! variables) on stdout and IGD / hypervolume on stderr.
//!
//! `cargo run -p hiirs-optim --release --example zdt3 -- [generations] [seed] [population]`

mod common;

use hiirs_optim::test_problems::Zdt3;

fn main() {
    let problem = Zdt3::new(30);
    let front = problem.pareto_front(10_001);
    common::run("ZDT3", &problem, front, vec![1.1, 1.1], 300);
}
