//! `hiirs config`: the effective configuration (defaults, file, `--set`), read and validated.

use crate::cli::GlobalArgs;
use crate::stdout::{print, Outcome};

/// Prints the configuration as commented TOML.
pub fn run(global: &GlobalArgs) -> Outcome {
    let config = super::load_config(global)?;
    print(&hiirs_config::config_toml(&config))
}
