//! Calibrates the HIIRS model's unmeasured parameters (docs/model.md §6) to the results Guo et al.
//! (Electronics 2023, 12, 891) publish for their optimised designs
//! (`examples/paper-targets.toml`) and prints the fitted parameters.
//!
//! `cargo run -p hiirs-study --release --example calibrate`

use std::path::Path;

use hiirs_config::Config;
use hiirs_study::calibrate::{self, CalibrationSettings, Targets};
use hiirs_study::{StudyError, SuspensionKind};

fn main() -> Result<(), StudyError> {
    let targets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/paper-targets.toml");
    let targets = Targets::load(&targets)?;
    // The default parameters, ranges, seed and stages of `hiirs calibrate`.
    let settings = CalibrationSettings::new(SuspensionKind::Hiirs);
    let report = calibrate::run(
        &Config::default(),
        &targets,
        &settings,
        &hiirs_study::Silent,
    )?;
    println!(
        "{} cases, {} values: RMS log error {:.4} -> {:.4} ({})",
        report.cases,
        report.measurements,
        report.rms_log_error_start,
        report.rms_log_error,
        report.convergence
    );
    for p in &report.parameters {
        let se = p
            .relative_standard_error
            .map_or("undetermined".to_string(), |s| {
                format!("±{:.0} %", 100.0 * s)
            });
        let status = if p.identifiable() {
            "determined".to_string()
        } else {
            format!("not determined: {}", p.flags.join("; "))
        };
        println!(
            "{:36} {:>12.4e} {:8} (start {:.4e}, {se}) {status}",
            p.key, p.value, p.unit, p.start
        );
    }
    Ok(())
}
