//! The paper's three-objective problem (Guo et al., Electronics 2023, 12, 891, §5.2): NSGA-II
//! over the HIIRS resistance R, cylinder bore D_c and motor displacement q_m, minimising J1
//! and J2 and maximising J3 — with a small budget — and the front's extremes X1–X3 (best
//! ride comfort, best road holding, most power).
//!
//! `cargo run -p hiirs-study --release --example front`

use hiirs_config::Config;
use hiirs_study::front::{self, Extreme, ParetoSettings};
use hiirs_study::{Index, Silent, StudyError};

fn main() -> Result<(), StudyError> {
    let settings = ParetoSettings {
        population: 16,
        generations: 8,
        ..ParetoSettings::default()
    };
    let report = front::run(&Config::default(), &settings, &Silent)?;
    println!(
        "{} designs on the front after {} evaluations (seed {})",
        report.front.len(),
        report.evaluations,
        settings.seed
    );
    for which in Extreme::ALL {
        let x = report.extreme(which);
        let design: Vec<String> = x
            .design
            .iter()
            .map(|(key, v)| format!("{key} = {v:.4e}"))
            .collect();
        let indices: Vec<String> = Index::PAPER
            .iter()
            .map(|i| format!("{} {:.4} {}", i.symbol(), i.value(&x.indices), i.unit()))
            .collect();
        println!(
            "{}: {}; {}",
            which.name(),
            design.join(", "),
            indices.join(", ")
        );
    }
    for c in &report.correlations {
        let rho = c
            .spearman
            .map(|r| format!("{r:+.3}"))
            .unwrap_or_else(|| "n/a".into());
        println!("Spearman ρ({}, {}) = {rho}", c.a.symbol(), c.b.symbol());
    }
    Ok(())
}
