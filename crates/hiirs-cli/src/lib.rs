//! The `hiirs` command line: clap arguments and, per command, arguments → settings → study
//! → print or report. Every computation lives in `hiirs-study`, every rendering in
//! `hiirs-report`; this crate only parses, shows progress and maps errors to exit codes.
//!
//! Exit codes: 0 success (also when the reader of standard output goes away); 1 a numerical
//! or I/O failure during the run; 2 bad user input (config, key, value, file, CSV row), also
//! when some rows of a batch failed.

pub mod cli;
pub mod commands;
pub mod csv_in;
pub mod progress;
pub mod stdout;

use clap::Parser;

use crate::stdout::{note, Stop};

/// Parses `args` and runs the command; returns the process exit code.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match cli::Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) if e.use_stderr() => {
            note(&format!("hiirs: {}", one_line(&e.render().to_string())));
            return 2;
        }
        Err(e) => {
            // Help and version: printed to standard output, quietly if it is closed.
            return match stdout::print(&e.render().to_string()) {
                Ok(()) | Err(Stop::ClosedPipe) => 0,
                Err(Stop::Error(_)) => 1,
            };
        }
    };
    match commands::dispatch(&cli) {
        Ok(()) | Err(Stop::ClosedPipe) => 0,
        Err(Stop::Error(e)) => {
            note(&format!("hiirs: {}", shorten(&e.to_string())));
            e.exit_code()
        }
    }
}

/// clap's usage errors span several lines; keep to the one-line convention.
fn one_line(text: &str) -> String {
    let line = text
        .lines()
        .map(str::trim)
        .filter(|l| {
            !l.is_empty() && !l.starts_with("For more information") && !l.starts_with("Usage:")
        })
        .collect::<Vec<_>>()
        .join(" ");
    shorten(line.trim_start_matches("error: "))
}

/// An error line of at most about 400 characters (a value echoed whole could be megabytes).
fn shorten(text: &str) -> String {
    const MAX: usize = 400;
    if text.chars().count() <= MAX {
        return text.to_string();
    }
    let head: String = text.chars().take(MAX).collect();
    format!("{head}… ({} characters in all)", text.chars().count())
}
