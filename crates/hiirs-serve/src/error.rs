//! The one error of the API: a status and a one-line JSON body `{"error": …, "key": …}`
//! naming the culprit (a config key, a field of the request, a route).

use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use hiirs_config::ConfigError;
use hiirs_study::{ErrorKind, StudyError};
use serde::Serialize;

/// An API failure: 4xx for bad requests, 5xx only for failures of the server itself or of
/// the model on valid input (a numerical failure is reported as such, never as a number).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ApiError {
    /// HTTP status.
    #[serde(skip)]
    pub status: u16,
    /// One line saying what is wrong and what was expected.
    pub error: String,
    /// The culprit: a config key or request field, when there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub key: Option<String>,
}

impl ApiError {
    /// A 400 Bad Request naming `key`.
    pub fn bad(key: impl Into<Option<String>>, message: impl Into<String>) -> Self {
        Self::with(400, key, message)
    }

    /// An error of any status.
    pub fn with(status: u16, key: impl Into<Option<String>>, message: impl Into<String>) -> Self {
        let one_line = message.into().lines().collect::<Vec<_>>().join("; ");
        Self {
            status,
            error: one_line,
            key: key.into(),
        }
    }

    /// A 404 for something that does not exist.
    pub fn not_found(what: impl Into<String>) -> Self {
        Self::with(404, None, what)
    }

    /// A config error as 422, naming its key.
    pub fn config(e: &ConfigError) -> Self {
        let key = match e {
            ConfigError::UnknownKey { key, .. } | ConfigError::InvalidValue { key, .. } => {
                Some(key.clone())
            }
            _ => None,
        };
        Self::with(422, key, e.to_string())
    }

    /// A study error: bad input is 422 (naming the key the message starts with, if any), a
    /// numerical failure 500 with its message, an I/O failure 500.
    pub fn study(e: &StudyError) -> Self {
        let m = e.to_string();
        match e.kind() {
            ErrorKind::Input => Self::with(422, key_in(&m), m),
            ErrorKind::Numerical => Self::with(500, None, format!("numerical failure: {m}")),
            ErrorKind::Io => Self::with(500, None, m),
        }
    }
}

/// The config key a message names first (`hiirs.cylinder_bore = …`), if any.
fn key_in(message: &str) -> Option<String> {
    message
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '_'))
        .find(|w| hiirs_config::key_spec(w).is_some() || *w == "road.class")
        .map(String::from)
}

impl From<ConfigError> for ApiError {
    fn from(e: ConfigError) -> Self {
        Self::config(&e)
    }
}

impl From<StudyError> for ApiError {
    fn from(e: StudyError) -> Self {
        Self::study(&e)
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let status = StatusCode::from_u16(self.status).unwrap_or(StatusCode::BAD_REQUEST);
        let body = serde_json::to_string(&self)
            .unwrap_or_else(|_| "{\"error\":\"unprintable error\"}".into());
        (
            status,
            [(axum::http::header::CONTENT_TYPE, "application/json")],
            body,
        )
            .into_response()
    }
}
