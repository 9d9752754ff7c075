//! One module per command, and [`variables`], the design-variable parsing they share.

pub mod calibrate;
pub mod config;
pub mod evaluate;
pub mod optimize;
pub mod pareto;
pub mod reproduce;
pub mod response;
pub mod sensitivity;
pub mod simulate;
pub mod variables;

use hiirs_config::Config;

use crate::cli::{Cli, Command, GlobalArgs};
use crate::CliError;

/// Runs the parsed command.
pub fn dispatch(cli: &Cli) -> Result<(), CliError> {
    match &cli.command {
        Command::Config => config::run(),
        Command::Evaluate(args) => evaluate::run(&cli.global, args),
        Command::Response(args) => response::run(&cli.global, args),
        Command::Sensitivity(args) => sensitivity::run(&cli.global, args),
        Command::Optimize(args) => optimize::run(&cli.global, args),
        Command::Pareto(args) => pareto::run(&cli.global, args),
        Command::Simulate(args) => simulate::run(&cli.global, args),
        Command::Reproduce(args) => reproduce::run(&cli.global, args),
        Command::Calibrate(args) => calibrate::run(&cli.global, args),
    }
}

/// The configuration of a run: the file, if any, then each `--set` in order.
pub fn load_config(global: &GlobalArgs) -> Result<Config, CliError> {
    let mut config = match &global.config {
        Some(path) => Config::load(path)?,
        None => Config::default(),
    };
    for assignment in &global.overrides {
        config.apply_override(assignment)?;
    }
    Ok(config)
}
