//! `hiirs config`: the complete default configuration.

use crate::CliError;

/// Prints the default TOML.
pub fn run() -> Result<(), CliError> {
    print!("{}", hiirs_config::default_toml());
    Ok(())
}
