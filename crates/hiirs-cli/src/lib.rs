//! The `hiirs` command line and its reports, as a library so that the report generator and
//! the tests can call the commands' building blocks directly.
//!
//! Exit codes: 0 success; 1 a numerical or I/O failure during the run; 2 bad user input
//! (config, key, value, file, CSV row), also when some rows of a batch failed.

pub mod cli;
pub mod commands;
pub mod output;
pub mod paper;
pub mod plot;

use clap::Parser;

pub use output::CliError;

/// Parses `args` and runs the command; returns the process exit code.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match cli::Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) if e.use_stderr() => {
            // clap's usage errors span several lines; keep to the one-line convention.
            let text = e.render().to_string();
            let line = text
                .lines()
                .map(str::trim)
                .filter(|l| {
                    !l.is_empty()
                        && !l.starts_with("For more information")
                        && !l.starts_with("Usage:")
                })
                .collect::<Vec<_>>()
                .join(" ");
            eprintln!("hiirs: {}", line.trim_start_matches("error: "));
            return 2;
        }
        Err(e) => {
            let _ = e.print();
            return 0;
        }
    };
    match commands::dispatch(&cli) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("hiirs: {e}");
            e.exit_code()
        }
    }
}
