//! `hiirs calibrate`: fit the model's unmeasured parameters (MODEL.md §6) to measured or
//! published indices and show how well the targets determine each parameter. The study is
//! [`hiirs_study::calibrate`]; the text report is [`hiirs_report::calibrate::render`].

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use hiirs_model::SuspensionKind;
use hiirs_study::calibrate::{
    calibrate, parameters_from_args, CalibrationSettings, Targets, DEFAULT_GENERATIONS,
};
use hiirs_study::{ProgressEvent, StudyError, DEFAULT_SEED};
use indicatif::ProgressBar;

use crate::cli::GlobalArgs;
use crate::output::{atomic_write, create_dir, progress_bar, CliError};

use super::load_config;

/// `hiirs calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Targets file (TOML): `[[case]]` tables with a `design` and `measured` indices
    /// (docs/calibration.md).
    #[arg(long, value_name = "FILE")]
    pub targets: PathBuf,
    /// Config keys to fit, comma-separated (default: the identifiable MODEL.md §6
    /// assumptions for the suspension).
    #[arg(long, value_delimiter = ',', value_name = "KEY,...")]
    pub parameters: Vec<String>,
    /// Search range of a fitted key, e.g. `--bounds hiirs.pipe_length=1:8` (repeatable).
    #[arg(long = "bounds", value_name = "KEY=LO:HI")]
    pub bounds: Vec<String>,
    /// Suspension whose model is fitted.
    #[arg(long, value_enum, default_value = "hiirs")]
    pub suspension: CalibrationSuspension,
    /// Seed of the global (GA) stage.
    #[arg(long, default_value_t = DEFAULT_SEED)]
    pub seed: u64,
    /// GA generations of the global stage (0: refine from the config's values only).
    #[arg(long, default_value_t = DEFAULT_GENERATIONS)]
    pub generations: usize,
    /// Directory for `calibrated.toml` (loadable with --config) and `calibration.json`.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
}

/// The suspension a calibration fits.
// NOTE(lead): replace by the CLI's one suspension argument type when there is one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CalibrationSuspension {
    /// Hydraulic integrated interconnected regenerative suspension.
    Hiirs,
    /// Traditional spring–damper suspension.
    Ts,
    /// Traditional suspension with an anti-roll bar.
    Arb,
}

impl CalibrationSuspension {
    /// The model kind.
    pub fn kind(self) -> SuspensionKind {
        match self {
            CalibrationSuspension::Hiirs => SuspensionKind::Hiirs,
            CalibrationSuspension::Ts => SuspensionKind::Ts,
            CalibrationSuspension::Arb => SuspensionKind::Arb,
        }
    }
}

/// Runs the command: args → settings → calibration → text or JSON, and the outputs.
pub fn run(global: &GlobalArgs, args: &CalibrateArgs) -> Result<(), CliError> {
    let base = load_config(global)?;
    let targets = Targets::load(&args.targets).map_err(cli_error)?;
    let kind = args.suspension.kind();
    let parameters =
        parameters_from_args(&base, kind, &args.parameters, &args.bounds).map_err(cli_error)?;
    let mut settings = CalibrationSettings::new(kind).with_parameters(parameters);
    settings.seed = args.seed;
    settings.generations = args.generations;
    if let Some(out) = &args.out {
        create_dir(out)?;
    }
    let bar = progress_bar(
        args.generations as u64,
        "calibrating (global GA)",
        global.quiet,
    );
    let report = calibrate(&base, &targets, &settings, &|e: ProgressEvent<'_>| {
        show(&bar, e)
    });
    bar.finish_and_clear();
    let report = report.map_err(cli_error)?;
    let json = serde_json::to_string_pretty(&report).expect("a report serialises");
    let mut written = Vec::new();
    if let Some(out) = &args.out {
        let config_path = out.join("calibrated.toml");
        atomic_write(&config_path, report.config_toml.as_bytes())?;
        let json_path = out.join("calibration.json");
        atomic_write(&json_path, format!("{json}\n").as_bytes())?;
        written = vec![config_path, json_path];
    }
    if args.json {
        println!("{json}");
    } else {
        print!("{}", hiirs_report::calibrate::render(&report));
        for path in &written {
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// Shows a study's progress on the bar.
// NOTE(lead): a local indicatif adapter; replace by the CLI's shared one.
fn show(bar: &ProgressBar, event: ProgressEvent<'_>) {
    match event {
        ProgressEvent::Stage { name, total } => {
            bar.set_length(total);
            bar.set_position(0);
            bar.set_message(name.to_string());
        }
        ProgressEvent::Advance(n) => bar.inc(n),
        ProgressEvent::Status(_) => {}
    }
}

/// A study's error as the command's: input errors exit with 2, the others with 1.
// NOTE(lead): drop when `CliError: From<StudyError>` (or the CLI returns `StudyError`).
fn cli_error(e: StudyError) -> CliError {
    if e.is_input() {
        CliError::Input(e.to_string())
    } else {
        CliError::Failure(e.to_string())
    }
}
