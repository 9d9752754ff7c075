//! One module per command; none imports another.

pub mod bound;
pub mod calibrate;
pub mod config;
pub mod control;
pub mod evaluate;
pub mod fmu;
pub mod optimize;
pub mod pareto;
pub mod reproduce;
pub mod response;
pub mod sensitivity;
pub mod serve;
pub mod simulate;

use hiirs_config::Config;
use hiirs_report::output::OutputDir;
use hiirs_study::{KeyRange, StudyError};

use crate::cli::{Cli, Command, GlobalArgs};
use crate::stdout::{note, Outcome};

/// Runs the parsed command.
pub fn dispatch(cli: &Cli) -> Outcome {
    let g = &cli.global;
    if !matches!(cli.command, Command::Serve(_)) {
        crate::interrupt::install();
    }
    match &cli.command {
        Command::Config => config::run(g),
        Command::Evaluate(args) => evaluate::run(g, args),
        Command::Response(args) => response::run(g, args),
        Command::Sensitivity(args) => sensitivity::run(g, args),
        Command::Optimize(args) => optimize::run(g, args),
        Command::Pareto(args) => pareto::run(g, args),
        Command::Simulate(args) => simulate::run(g, args),
        Command::Control(args) => control::run(g, args),
        Command::Reproduce(args) => reproduce::run(g, args),
        Command::Calibrate(args) => calibrate::run(g, args),
        Command::Serve(args) => serve::run(g, args),
        Command::Bound(args) => bound::run(g, args),
        Command::Fmu(args) => fmu::run(g, args),
    }
}

/// The configuration of a run: the file, if any, then each `--set` in order, validated
/// once all are applied.
pub fn load_config(global: &GlobalArgs) -> Result<Config, StudyError> {
    let mut config = match &global.config {
        Some(path) => Config::load(path)?,
        None => Config::default(),
    };
    config.apply_overrides(&global.overrides)?;
    if let Some(model) = &global.model {
        config.set("hiirs.model", model)?;
    }
    Ok(config)
}

/// Puts an output folder in place, then names the files it received, unless `--quiet`.
pub fn finish_and_list(out: &mut OutputDir, quiet: bool) -> Result<(), StudyError> {
    out.finish()?;
    list_written(out, quiet);
    Ok(())
}

/// Names the files an output folder received, unless `--quiet`.
pub fn list_written(out: &OutputDir, quiet: bool) {
    if !quiet {
        for name in out.written() {
            note(&format!("wrote {}", out.path().join(name).display()));
        }
    }
}

/// The ranges of `--bounds KEY=LO:HI` options (keys and order are checked by the study).
pub fn key_ranges(texts: &[String]) -> Result<Vec<KeyRange>, StudyError> {
    texts.iter().map(|text| key_range(text)).collect()
}

fn key_range(text: &str) -> Result<KeyRange, StudyError> {
    let bad = |why: &str| {
        StudyError::Input(format!(
            "--bounds {text}: {why} (expected KEY=LO:HI, e.g. hiirs.cylinder_bore=0.02:0.06)"
        ))
    };
    let (key, range) = text.split_once('=').ok_or_else(|| bad("no '='"))?;
    let (lower, upper) = range.split_once(':').ok_or_else(|| bad("no ':'"))?;
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(&format!("'{}' is not a finite number", s.trim())))
    };
    Ok(KeyRange::new(key.trim(), number(lower)?, number(upper)?))
}
