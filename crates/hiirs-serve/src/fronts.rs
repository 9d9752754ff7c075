//! The fronts named on the command line (`front.json` written by `hiirs pareto --out`, or
//! the output of `hiirs pareto --json`), read once at start-up: requests name a front by its
//! number, never by a path, so no request reaches the file system.

use std::path::{Path, PathBuf};

use hiirs_study::{DesignPoint, StudyError};
use serde::{Deserialize, Serialize};

/// Largest front file read (a front of thousands of designs is far smaller).
pub const MAX_FRONT_BYTES: u64 = 64 << 20;

/// A front loaded from a file.
#[derive(Debug, Clone, Serialize)]
pub struct Front {
    /// The file's name as given on the command line.
    pub name: String,
    /// Its designs with their indices (the study's [`DesignPoint`]).
    pub front: Vec<DesignPoint>,
    /// Whether its designs met the search's constraints (`feasible` of the file; a file
    /// without it is a search without constraints).
    pub feasible: bool,
}

#[derive(Deserialize)]
struct FrontFile {
    front: Vec<DesignPoint>,
    #[serde(default = "feasible_without_constraints")]
    feasible: bool,
}

/// A front file without `feasible` came from a search without constraints.
fn feasible_without_constraints() -> bool {
    true
}

/// Reads every front file; the first bad one is an input error naming it.
pub fn load_all(paths: &[PathBuf]) -> Result<Vec<Front>, StudyError> {
    paths.iter().map(|p| load(p)).collect()
}

/// Reads one front file: a JSON object whose `front` is a non-empty list of designs over
/// config keys with finite indices.
pub fn load(path: &Path) -> Result<Front, StudyError> {
    let name = path.display().to_string();
    let input = |m: String| StudyError::Input(format!("front file {name}: {m}"));
    let meta = std::fs::metadata(path)
        .map_err(|e| StudyError::Input(format!("cannot read front file {name}: {e}")))?;
    if !meta.is_file() {
        return Err(input("not a regular file".into()));
    }
    if meta.len() > MAX_FRONT_BYTES {
        return Err(input(format!(
            "{} bytes: expected at most {MAX_FRONT_BYTES}",
            meta.len()
        )));
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| StudyError::Input(format!("cannot read front file {name}: {e}")))?;
    let file: FrontFile = serde_json::from_str(&text).map_err(|e| {
        input(format!(
            "expected the JSON of `hiirs pareto --out` (front.json): {e}"
        ))
    })?;
    if file.front.is_empty() {
        return Err(input("the front is empty".into()));
    }
    for (i, point) in file.front.iter().enumerate() {
        for (key, value) in &point.design {
            if hiirs_config::key_spec(key).is_none() {
                return Err(input(format!("design {i}: unknown key '{key}'")));
            }
            if !value.is_finite() {
                return Err(input(format!(
                    "design {i}: {key} = {}: expected a finite number",
                    hiirs_config::echo_number(*value)
                )));
            }
        }
        let i3 = &point.indices;
        if ![i3.ride_comfort, i3.road_holding, i3.harvested_power]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err(input(format!("design {i}: indices are not finite")));
        }
    }
    Ok(Front {
        name,
        front: file.front,
        feasible: file.feasible,
    })
}
