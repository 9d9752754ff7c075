//! `hiirs fmu`: the nonlinear HIIRS as FMI 2.0 co-simulation FMUs (`hiirs-struts.fmu`,
//! `hiirs-halfcar.fmu`), their start values the effective configuration's.

use hiirs_fmu::{find_binary, read_binary, Model, PackageError};
use hiirs_report::output::OutputDir;
use hiirs_study::StudyError;

use crate::cli::{FmuArgs, GlobalArgs};
use crate::stdout::Outcome;

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &FmuArgs) -> Outcome {
    let config = super::load_config(global)?;
    let beside = std::env::current_exe()
        .ok()
        .and_then(|exe| exe.parent().map(|d| d.to_path_buf()));
    let binary = find_binary(beside.as_deref())
        .and_then(|path| read_binary(&path))
        .map_err(study_error)?;
    let mut out = OutputDir::create(&args.out)?;
    for model in Model::ALL {
        let bytes = hiirs_fmu::package::fmu_bytes(model, &config, &binary).map_err(study_error)?;
        out.write(&format!("{}.fmu", model.name()), &bytes)?;
    }
    super::finish_and_list(&mut out, global.quiet)?;
    Ok(())
}

/// A missing binary is a failed install (exit 1), a bad path bad input (exit 2).
fn study_error(e: PackageError) -> StudyError {
    match e {
        PackageError::Input(text) => StudyError::Input(text),
        PackageError::MissingBinary(text) | PackageError::Io(text) => StudyError::Io(text),
    }
}
