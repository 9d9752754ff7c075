//! Designs spread over the paper's Table 3 ranges, shared by the examples that compare the
//! models across them (`margin_study`, `equivalent_accuracy`): a Latin hypercube, uniform in
//! the pressures and log-uniform in the other ranges, the pre-charges capped at 0.9 P.

use hiirs_model::HiirsParams;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};

/// Table 3 of the paper: key, lower, upper (SI units). A copy of
/// `hiirs_study::paper::TABLE3` (crates/hiirs-study/src/paper.rs), which hiirs-sim cannot
/// depend on (hiirs-study depends on it).
pub const TABLE3: [(&str, f64, f64); 9] = [
    ("hp_precharge_pressure", 1e5, 3e6),
    ("hp_precharge_volume", 1e-4, 1e-3),
    ("lp_precharge_pressure", 1e5, 3e6),
    ("lp_precharge_volume", 1e-4, 1e-3),
    ("external_resistance", 0.5, 300.0),
    ("cylinder_bore", 0.01, 0.07),
    ("motor_displacement", 5e-6, 1e-4),
    ("pipe_diameter", 0.01, 0.03),
    ("system_pressure", 1e5, 3e6),
];

/// `n` points of a Latin hypercube in the unit cube of Table 3 (ChaCha8 from `seed`): in
/// each dimension every one of the `n` strata holds one point.
pub fn unit_points(n: usize, seed: u64) -> Vec<[f64; 9]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut strata: Vec<Vec<usize>> = (0..9).map(|_| (0..n).collect()).collect();
    for s in &mut strata {
        s.shuffle(&mut rng);
    }
    (0..n)
        .map(|k| std::array::from_fn(|d| (strata[d][k] as f64 + rng.random::<f64>()) / n as f64))
        .collect()
}

/// The design at the unit-cube point `u`: pressures uniform, the other ranges log-uniform.
pub fn design(u: &[f64; 9]) -> HiirsParams {
    let x: [f64; 9] = std::array::from_fn(|d| {
        let (key, lo, hi) = TABLE3[d];
        if key.ends_with("pressure") {
            lo + u[d] * (hi - lo)
        } else {
            (lo.ln() + u[d] * (hi.ln() - lo.ln())).exp()
        }
    });
    HiirsParams {
        // A gas accumulator is pre-charged below the pressure it works at.
        hp_precharge_pressure: x[0].min(0.9 * x[8]),
        hp_precharge_volume: x[1],
        lp_precharge_pressure: x[2].min(0.9 * x[8]),
        lp_precharge_volume: x[3],
        external_resistance: x[4],
        cylinder_bore: x[5],
        motor_displacement: x[6],
        pipe_diameter: x[7],
        system_pressure: x[8],
        ..HiirsParams::default()
    }
}
