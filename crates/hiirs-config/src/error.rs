//! Configuration errors: each renders as one line.

use thiserror::Error;

/// Why a configuration could not be read or is not valid.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ConfigError {
    /// A key that does not exist.
    #[error("{origin}unknown key '{key}'{}", suggestion.as_ref().map(|s| format!(" (did you mean '{s}'?)")).unwrap_or_default())]
    UnknownKey {
        /// The key given.
        key: String,
        /// The nearest valid key, if one is close.
        suggestion: Option<String>,
        /// Where it came from (`"file.toml: "`, or empty).
        origin: String,
    },
    /// A value of the wrong type or outside its range.
    #[error("{origin}{key} = {value}: expected {expected}")]
    InvalidValue {
        /// The key.
        key: String,
        /// The value given, as text.
        value: String,
        /// What a valid value is.
        expected: String,
        /// Where it came from (`"file.toml: "`, or empty).
        origin: String,
    },
    /// A file that cannot be read.
    #[error("cannot read {path}: {reason}")]
    Unreadable {
        /// The path.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// Malformed TOML.
    #[error("{path}: malformed TOML: {reason}")]
    Malformed {
        /// The path.
        path: String,
        /// The parser's message, folded to one line.
        reason: String,
    },
    /// Anything else that is wrong with the input, said in one line.
    #[error("{0}")]
    Other(String),
}

/// Folds a multi-line message (such as the TOML parser's) to one line.
pub(crate) fn one_line(text: &str) -> String {
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.chars().all(|c| c == '|' || c == '^' || c == ' '))
        .collect::<Vec<_>>()
        .join("; ")
}
