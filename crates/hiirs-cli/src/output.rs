//! Errors, atomic file output, progress bars and the serialised form of results.

use std::io::{IsTerminal, Write};
use std::path::Path;

use hiirs_config::{Config, ConfigError};
use hiirs_model::SuspensionKind;
use hiirs_spectra::{Indices, SpectraError};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::{json, Value};

/// A command's failure. Renders as one line.
#[derive(Debug)]
pub enum CliError {
    /// Bad user input: exit code 2.
    Input(String),
    /// A numerical or I/O failure: exit code 1.
    Failure(String),
}

impl CliError {
    /// The process exit code.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Input(_) => 2,
            CliError::Failure(_) => 1,
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::Input(m) | CliError::Failure(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for CliError {}

impl From<ConfigError> for CliError {
    fn from(e: ConfigError) -> Self {
        CliError::Input(e.to_string())
    }
}

impl From<SpectraError> for CliError {
    fn from(e: SpectraError) -> Self {
        match e {
            SpectraError::InvalidParameter { .. } => CliError::Input(e.to_string()),
            other => CliError::Failure(other.to_string()),
        }
    }
}

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, flushed and
/// synced, then renamed over the target, so a reader never sees a half-written file.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let fail = |what: &str, e: std::io::Error| {
        CliError::Failure(format!("cannot {what} {}: {e}", path.display()))
    };
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    if let Some(dir) = dir {
        std::fs::create_dir_all(dir).map_err(|e| fail("create the directory of", e))?;
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail("write", e));
    }
    Ok(())
}

/// Creates an output directory, as a user-facing error when that is impossible.
pub fn create_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::Input(format!(
            "cannot create output directory {}: {e}",
            dir.display()
        ))
    })
}

/// A progress bar on standard error, hidden when `quiet` or when standard error is not a
/// terminal (piped, CI).
pub fn progress_bar(len: u64, message: &str, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{msg:28} [{bar:40}] {pos}/{len} {elapsed_precise} eta {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message(message.to_string());
    bar
}

/// The JSON object of one evaluated design (`hiirs evaluate --json`).
pub fn indices_json(kind: SuspensionKind, indices: &Indices, config: &Config) -> Value {
    let mut v = indices_only_json(indices);
    let obj = v.as_object_mut().expect("object");
    obj.insert("suspension".into(), json!(kind.name()));
    obj.insert("parameters".into(), json!(config.values()));
    v
}

/// The indices alone, as a JSON object with the documented names.
pub fn indices_only_json(i: &Indices) -> Value {
    json!({
        "ride_comfort": i.ride_comfort,
        "road_holding": i.road_holding,
        "road_holding_right": i.road_holding_right,
        "harvested_power": i.harvested_power,
        "harvested_power_separate": i.harvested_power_separate,
        "bounce_acceleration": i.bounce_acceleration,
        "roll_acceleration": i.roll_acceleration,
        "bounce_acceleration_unweighted": i.bounce_acceleration_unweighted,
        "roll_acceleration_unweighted": i.roll_acceleration_unweighted,
        "motor_flow_rms": i.motor_flow_rms,
        "motor_flow_correlation": i.motor_flow_correlation,
        "strut_dissipated_power": i.strut_dissipated_power,
        "chamber_pressure_rms": i.chamber_pressure_rms,
        "pressure_margin": i.pressure_margin,
    })
}

/// Names of the index columns in CSV outputs, in order, with [`index_values`].
pub const INDEX_COLUMNS: [&str; 6] = [
    "ride_comfort",
    "road_holding",
    "harvested_power",
    "harvested_power_separate",
    "bounce_acceleration",
    "roll_acceleration",
];

/// The values of [`INDEX_COLUMNS`].
pub fn index_values(i: &Indices) -> [f64; 6] {
    [
        i.ride_comfort,
        i.road_holding,
        i.harvested_power,
        i.harvested_power_separate,
        i.bounce_acceleration,
        i.roll_acceleration,
    ]
}

/// A plain-text table with right-aligned columns.
pub fn text_table(header: &[&str], rows: &[Vec<String>]) -> String {
    let n = header.len();
    let mut width: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (k, cell) in row.iter().enumerate().take(n) {
            width[k] = width[k].max(cell.chars().count());
        }
    }
    let line = |cells: Vec<&str>| {
        cells
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let pad = width[k] - c.chars().count();
                if k == 0 {
                    format!("{c}{}", " ".repeat(pad))
                } else {
                    format!("{}{c}", " ".repeat(pad))
                }
            })
            .collect::<Vec<_>>()
            .join("  ")
    };
    let mut out = line(header.to_vec());
    out.push('\n');
    for row in rows {
        out.push_str(&line(row.iter().map(String::as_str).collect()));
        out.push('\n');
    }
    out
}
