//! The targets file (docs/calibration.md): `[[case]]` tables of a design and its measured
//! indices, with `[defaults]` for the uncertainty and weight, parsed and validated into
//! [`Targets`] with one-line errors that name the file, the case and the key.

use std::path::Path;

use hiirs_config::{escape_controls, flatten_toml, nearest, one_line, shorten, Config};
use serde::{Deserialize, Serialize};

use crate::{Index, StudyError};

/// Relative uncertainty `σ` of a measured value when the targets file gives none (5 %).
pub const DEFAULT_UNCERTAINTY: f64 = 0.05;

/// The indices a targets file may measure, in the order of a case's measurements (and so of
/// the residual vector of the fit and of the residual table).
///
/// Not [`Index::ALL`]: that order lists roll before bounce, and the order of the residuals
/// is part of the fit (the floating-point sums of the cost and of `JᵀJ`) and of every
/// calibration output (`calibration.json`'s `residuals`, the report's residual table). The
/// pressure margin is left out: it is the linear model's guard against cavitation, not a
/// measured index, and it may be negative, where a log error is undefined.
pub const MEASUREMENT_ORDER: [Index; 5] = [
    Index::RideComfort,
    Index::RoadHolding,
    Index::HarvestedPower,
    Index::BounceAcceleration,
    Index::RollAcceleration,
];

/// One measured index of a case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// The index.
    pub index: Index,
    /// The measured (or published) value, positive.
    pub value: f64,
    /// Relative uncertainty `σ` (the residual is divided by it; [`DEFAULT_UNCERTAINTY`] when
    /// not given).
    pub uncertainty: f64,
    /// Weight `w` (the residual is multiplied by `√w`).
    pub weight: f64,
}

impl Measurement {
    /// The factor `√w / σ` applied to `ln(model / measured)`.
    pub fn scale(&self) -> f64 {
        self.weight.sqrt() / self.uncertainty
    }
}

/// One case: a design (config overrides) and what was measured on it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetCase {
    /// Unique name.
    pub name: String,
    /// Config overrides `(key, value as text)`, applied on top of the base config.
    pub design: Vec<(String, String)>,
    /// Measured indices, in [`MEASUREMENT_ORDER`] when parsed.
    pub measured: Vec<Measurement>,
}

/// A validated targets file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Targets {
    /// Where it came from (the path), for messages.
    pub origin: String,
    /// Optional description.
    pub description: Option<String>,
    /// The cases, in file order.
    pub cases: Vec<TargetCase>,
}

/// Largest targets file read, bytes (1 MiB): some 3000 cases of a design and five measured
/// indices; a larger file is not a targets file.
pub const MAX_TARGETS_BYTES: u64 = 1 << 20;

/// The top-level keys of a targets file.
const TOP_KEYS: [&str; 3] = ["case", "defaults", "description"];
/// The keys of a `[[case]]`.
const CASE_KEYS: [&str; 5] = ["name", "design", "measured", "uncertainty", "weight"];

impl Targets {
    /// Reads and validates a targets file of at most [`MAX_TARGETS_BYTES`]; errors are one
    /// line naming the file (a missing, forbidden or too large file is an input error, a
    /// failure while reading an I/O error).
    pub fn load(path: &Path) -> Result<Targets, StudyError> {
        let text = hiirs_files::read_bounded(path, MAX_TARGETS_BYTES, "the targets file")?;
        Targets::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates targets from TOML text (`origin` names it in errors).
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Targets, StudyError> {
        Self::parse(text, origin)
            .map_err(|m| StudyError::Input(format!("{}: {m}", escape_controls(origin))))
    }

    fn parse(text: &str, origin: &str) -> Result<Targets, String> {
        let table: toml::Table = toml::from_str(text)
            .map_err(|e| format!("malformed TOML: {}", one_line(&e.to_string())))?;
        for key in table.keys() {
            if !TOP_KEYS.contains(&key.as_str()) {
                return Err(format!(
                    "unknown top-level key '{}'{} (expected [[case]], [defaults] or description)",
                    shorten(key),
                    hint(key, &TOP_KEYS)
                ));
            }
        }
        let description = match table.get("description") {
            None => None,
            Some(toml::Value::String(s)) => Some(s.clone()),
            Some(other) => return Err(format!("description = {}: expected a string", echo(other))),
        };
        let defaults = parse_defaults(table.get("defaults"))?;
        let cases = match table.get("case") {
            None => return Err("no cases: add at least one [[case]]".into()),
            Some(toml::Value::Array(a)) if a.is_empty() => {
                return Err("no cases: add at least one [[case]]".into())
            }
            Some(toml::Value::Array(a)) => a,
            Some(_) => return Err("'case' must be an array of tables: write [[case]]".into()),
        };
        let mut out: Vec<TargetCase> = Vec::new();
        for (k, case) in cases.iter().enumerate() {
            let case = parse_case(k, case, defaults)?;
            if out.iter().any(|c| c.name == case.name) {
                return Err(format!(
                    "case '{}' appears twice: names must be unique",
                    case.name
                ));
            }
            out.push(case);
        }
        Ok(Targets {
            origin: origin.to_string(),
            description,
            cases: out,
        })
    }

    /// Number of measured values over all cases.
    pub fn num_measurements(&self) -> usize {
        self.cases.iter().map(|c| c.measured.len()).sum()
    }
}

/// `[defaults]`: the uncertainty and weight of every value not given its own.
fn parse_defaults(defaults: Option<&toml::Value>) -> Result<(f64, f64), String> {
    let (mut sigma, mut weight) = (DEFAULT_UNCERTAINTY, 1.0);
    let Some(defaults) = defaults else {
        return Ok((sigma, weight));
    };
    let t = defaults.as_table().ok_or("defaults must be a table")?;
    for (k, v) in t {
        match k.as_str() {
            "uncertainty" => sigma = positive_number(v, "defaults.uncertainty")?,
            "weight" => weight = positive_number(v, "defaults.weight")?,
            other => {
                return Err(format!(
                    "unknown key 'defaults.{}'{} (expected uncertainty or weight)",
                    shorten(other),
                    hint(other, &["uncertainty", "weight"])
                ))
            }
        }
    }
    Ok((sigma, weight))
}

/// The `k`-th `[[case]]` (0-based), with `defaults` = (uncertainty, weight).
fn parse_case(k: usize, case: &toml::Value, defaults: (f64, f64)) -> Result<TargetCase, String> {
    let t = case
        .as_table()
        .ok_or_else(|| format!("case {}: expected a table", k + 1))?;
    let name = match t.get("name") {
        Some(toml::Value::String(s)) if is_case_name(s.trim()) => s.trim().to_string(),
        Some(_) => {
            return Err(format!(
                "case {}: name must be one line of 1 to {MAX_NAME_CHARS} characters",
                k + 1
            ))
        }
        None => return Err(format!("case {}: missing name", k + 1)),
    };
    let at = |m: String| format!("case '{name}': {m}");
    for key in t.keys() {
        if !CASE_KEYS.contains(&key.as_str()) {
            return Err(at(format!(
                "unknown key '{}'{} (expected {})",
                shorten(key),
                hint(key, &CASE_KEYS),
                CASE_KEYS.join(", ")
            )));
        }
    }
    let design = match t.get("design") {
        Some(d) => parse_design(d).map_err(at)?,
        None => Vec::new(),
    };
    let mut measured = parse_measured(t.get("measured"), defaults).map_err(at)?;
    for field in ["uncertainty", "weight"] {
        if let Some(value) = t.get(field) {
            assign_per_index(&mut measured, field, value).map_err(at)?;
        }
    }
    measured.sort_by_key(|m| MEASUREMENT_ORDER.iter().position(|i| *i == m.index));
    Ok(TargetCase {
        name,
        design,
        measured,
    })
}

/// Longest case name, characters: a name labels the case in tables and messages.
const MAX_NAME_CHARS: usize = 80;

/// A case name is one line, with no control character, of 1 to [`MAX_NAME_CHARS`] characters.
fn is_case_name(name: &str) -> bool {
    let chars = name.chars().count();
    (1..=MAX_NAME_CHARS).contains(&chars) && !name.chars().any(char::is_control)
}

/// A TOML value as an error echoes it: one line, cut short ([`shorten`]).
fn echo(value: &toml::Value) -> String {
    shorten(&value.to_string())
}

/// A case's design: nested or dotted keys, flattened, each checked on the default config.
fn parse_design(d: &toml::Value) -> Result<Vec<(String, String)>, String> {
    let d = d.as_table().ok_or("design must be a table")?;
    let mut flat = Vec::new();
    flatten_toml("", d, &mut flat);
    let mut probe = Config::default();
    let mut design = Vec::new();
    for (key, value) in flat {
        let text = match &value {
            toml::Value::Integer(i) => format!("{i}"),
            toml::Value::Float(x) => format!("{x:?}"),
            toml::Value::String(s) if key == "road.class" => s.clone(),
            other => {
                return Err(format!(
                    "design {} = {}: expected a number",
                    shorten(&key),
                    echo(other)
                ))
            }
        };
        probe.set(&key, &text).map_err(|e| format!("design: {e}"))?;
        design.push((key, text));
    }
    let has = |k: &str| design.iter().any(|(key, _)| key == k);
    if has("road.class") && has("road.roughness") {
        return Err("design: road.class and road.roughness are alternatives: give one".into());
    }
    Ok(design)
}

/// A case's `measured` table of `index = value`, with the default uncertainty and weight.
fn parse_measured(
    measured: Option<&toml::Value>,
    (sigma, weight): (f64, f64),
) -> Result<Vec<Measurement>, String> {
    let table = match measured {
        Some(toml::Value::Table(m)) => m,
        Some(_) => return Err("measured must be a table of index = value".into()),
        None => return Err("missing measured table".into()),
    };
    if table.is_empty() {
        return Err("measured is empty: give at least one index".into());
    }
    table
        .iter()
        .map(|(key, value)| {
            Ok(Measurement {
                index: parse_index(key).map_err(|m| format!("measured: {m}"))?,
                value: positive_number(value, &format!("measured.{}", shorten(key)))?,
                uncertainty: sigma,
                weight,
            })
        })
        .collect()
}

/// A case's `uncertainty` or `weight` (`field`): one number for every value, or a table per
/// index.
fn assign_per_index(
    measured: &mut [Measurement],
    field: &str,
    value: &toml::Value,
) -> Result<(), String> {
    let assign = |m: &mut Measurement, v: f64| {
        if field == "uncertainty" {
            m.uncertainty = v;
        } else {
            m.weight = v;
        }
    };
    match value {
        toml::Value::Table(per) => {
            for (key, v) in per {
                let index = parse_index(key).map_err(|m| format!("{field}: {m}"))?;
                let key = shorten(key);
                let v = positive_number(v, &format!("{field}.{key}"))?;
                let m = measured
                    .iter_mut()
                    .find(|m| m.index == index)
                    .ok_or_else(|| format!("{field}.{key}: the case does not measure {key}"))?;
                assign(m, v);
            }
        }
        other => {
            let v = positive_number(other, field)?;
            measured.iter_mut().for_each(|m| assign(m, v));
        }
    }
    Ok(())
}

fn positive_number(v: &toml::Value, what: &str) -> Result<f64, String> {
    let x = match v {
        toml::Value::Integer(i) => *i as f64,
        toml::Value::Float(x) => *x,
        other => {
            return Err(format!(
                "{what} = {}: expected a positive number",
                echo(other)
            ))
        }
    };
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!(
            "{what} = {}: expected a positive number",
            hiirs_config::echo_number(x)
        ))
    }
}

/// An index by its key (targets files name indices by key only).
fn parse_index(name: &str) -> Result<Index, String> {
    MEASUREMENT_ORDER
        .into_iter()
        .find(|i| i.key() == name)
        .ok_or_else(|| {
            let names: Vec<&str> = MEASUREMENT_ORDER.iter().map(|i| i.key()).collect();
            format!(
                "unknown index '{}'{} (valid: {})",
                shorten(name),
                hint(name, &names),
                names.join(", ")
            )
        })
}

/// ` (did you mean 'x'?)` for a close candidate, else empty.
fn hint(word: &str, candidates: &[&str]) -> String {
    nearest(word, candidates)
        .map(|c| format!(" (did you mean '{c}'?)"))
        .unwrap_or_default()
}
