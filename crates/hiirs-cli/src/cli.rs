//! Command-line definitions (clap).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use hiirs_model::SuspensionKind;

/// Design hydraulically interconnected regenerative suspensions: evaluate, analyse and
/// optimise a roll-plane half-car with TS, ARB or HIIRS on a two-track random road.
#[derive(Debug, Parser)]
#[command(name = "hiirs", version, about, max_term_width = 100)]
pub struct Cli {
    /// Options shared by every command.
    #[command(flatten)]
    pub global: GlobalArgs,
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// Options shared by every command.
#[derive(Debug, Args, Clone)]
pub struct GlobalArgs {
    /// TOML configuration file (every key optional; see `hiirs config`).
    #[arg(long, global = true, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Override one config key, e.g. `--set hiirs.cylinder_bore=0.04` (repeatable).
    #[arg(long = "set", global = true, value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
    /// No progress output.
    #[arg(long, short, global = true)]
    pub quiet: bool,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the complete default configuration, each key with its unit and meaning.
    Config,
    /// Evaluate the indices J1, J2, J3 of one design, or of a batch of designs from CSV.
    Evaluate(EvaluateArgs),
    /// Write the PSDs and frequency responses of designs as CSV and SVG plots.
    Response(ResponseArgs),
    /// Morris screening or Sobol' indices of J1, J2, J3 over config keys (Table 4, Fig. 4).
    Sensitivity(crate::commands::sensitivity::SensitivityArgs),
    /// Single-objective GA optimisation of TS, ARB or HIIRS parameters (Tables 5–7).
    Optimize(crate::commands::optimize::OptimizeArgs),
    /// NSGA-II Pareto front of the HIIRS over J1, J2 (min) and J3 (max) (Table 8, Figs. 9–11).
    Pareto(crate::commands::pareto::ParetoArgs),
    /// Nonlinear time-domain simulation (check valves, accumulators, shared motor) on a
    /// random road or a deterministic input; `--compare` against the linear indices.
    Simulate(crate::commands::simulate::SimulateArgs),
    /// Run the paper's whole study and write a self-contained HTML/Markdown report.
    Reproduce(crate::commands::reproduce::ReproduceArgs),
    /// Fit the model's unmeasured parameters to measured indices; flag what the targets cannot determine.
    Calibrate(crate::commands::calibrate::CalibrateArgs),
}

/// Which suspensions a command treats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SuspensionChoice {
    /// Traditional spring–damper suspension.
    Ts,
    /// Traditional suspension with an anti-roll bar.
    Arb,
    /// Hydraulic integrated interconnected regenerative suspension.
    Hiirs,
    /// All three.
    All,
}

impl SuspensionChoice {
    /// The kinds chosen.
    pub fn kinds(self) -> Vec<SuspensionKind> {
        match self {
            SuspensionChoice::Ts => vec![SuspensionKind::Ts],
            SuspensionChoice::Arb => vec![SuspensionKind::Arb],
            SuspensionChoice::Hiirs => vec![SuspensionKind::Hiirs],
            SuspensionChoice::All => SuspensionKind::ALL.to_vec(),
        }
    }
}

/// `hiirs evaluate`.
#[derive(Debug, Args)]
pub struct EvaluateArgs {
    /// Suspension(s) to evaluate.
    #[arg(long, value_enum, default_value = "all")]
    pub suspension: SuspensionChoice,
    /// Print JSON: one object per suspension (an array for `all`).
    #[arg(long)]
    pub json: bool,
    /// CSV of designs, one per row; the header names config keys.
    #[arg(long, value_name = "CSV")]
    pub batch: Option<PathBuf>,
    /// Where to write the batch results (CSV; default standard output).
    #[arg(long, value_name = "CSV", requires = "batch")]
    pub out: Option<PathBuf>,
}

/// `hiirs response`.
#[derive(Debug, Args)]
pub struct ResponseArgs {
    /// Suspension(s) to plot, overlaid.
    #[arg(long, value_enum, default_value = "all")]
    pub suspension: SuspensionChoice,
    /// Output directory (created if needed).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Number of log-spaced frequencies over the band.
    #[arg(long, default_value_t = 600, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub points: u32,
}
