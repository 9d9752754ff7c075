//! Evaluates one HIIRS design of Guo et al. (Electronics 2023, 12, 891) — Table 5's
//! ride-comfort optimum (R, D_c, q_m) on the default vehicle and road — and prints its
//! indices next to those of the initial design.
//!
//! `cargo run -p hiirs-study --release --example evaluate`

use hiirs_config::Config;
use hiirs_study::{design, paper, Index, StudyError, SuspensionKind};

fn main() -> Result<(), StudyError> {
    let initial = Config::default();
    let mut optimum = initial.clone();
    for (key, value) in paper::HIIRS_KEYS.iter().zip(paper::T5_HIIRS_PARAMS) {
        optimum.set_value(key, value)?;
    }
    let before = design::evaluate(&initial, SuspensionKind::Hiirs)?;
    let after = design::evaluate(&optimum, SuspensionKind::Hiirs)?;
    println!(
        "{:<32} {:>12} {:>12}",
        "HIIRS index", "initial", "Table 5 J1"
    );
    for index in Index::ALL {
        println!(
            "{:<32} {:>12.4} {:>12.4}",
            index.name_with_unit(),
            index.value(&before),
            index.value(&after)
        );
    }
    Ok(())
}
