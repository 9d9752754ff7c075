//! Constraints on indices in a design search, e.g. `pressure_margin>=2e5` (the chambers keep
//! three RMS fluctuations of margin above zero gauge pressure) or `road_holding<=3000`.

use std::fmt;
use std::str::FromStr;

use hiirs_spectra::Indices;
use serde::{Deserialize, Serialize};

use crate::{Index, StudyError};

/// Which side of the bound is allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Relation {
    /// `index >= value`.
    AtLeast,
    /// `index <= value`.
    AtMost,
}

/// `index >= value` or `index <= value`.
///
/// ```
/// use hiirs_study::constraint::{IndexConstraint, Relation};
/// let c: IndexConstraint = "pressure_margin>=2e5".parse().unwrap();
/// assert_eq!(c.relation, Relation::AtLeast);
/// assert_eq!(c.to_string(), "pressure_margin>=200000");
/// assert!("pressure_margin=2e5".parse::<IndexConstraint>().unwrap_err().is_input());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IndexConstraint {
    /// The constrained index.
    pub index: Index,
    /// Which side is allowed.
    pub relation: Relation,
    /// The bound, in the index's unit.
    pub value: f64,
}

impl IndexConstraint {
    /// The violation `g` of a design (`g <= 0` is satisfied), scaled by the bound's size so
    /// that constraints of different units weigh alike in the optimisers' feasibility rules.
    pub fn violation(&self, indices: &Indices) -> f64 {
        let x = self.index.value(indices);
        let scale = self.value.abs().max(1e-12);
        match self.relation {
            Relation::AtLeast => (self.value - x) / scale,
            Relation::AtMost => (x - self.value) / scale,
        }
    }

    /// Whether a design satisfies the constraint.
    pub fn holds(&self, indices: &Indices) -> bool {
        self.violation(indices) <= 0.0
    }
}

impl fmt::Display for IndexConstraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let op = match self.relation {
            Relation::AtLeast => ">=",
            Relation::AtMost => "<=",
        };
        write!(f, "{}{op}{}", self.index.key(), self.value)
    }
}

impl FromStr for IndexConstraint {
    type Err = StudyError;

    /// Parses `INDEX>=VALUE` or `INDEX<=VALUE`.
    fn from_str(text: &str) -> Result<Self, StudyError> {
        let bad = |why: String| {
            StudyError::Input(format!(
                "--constraint {text}: {why} (expected INDEX>=VALUE or INDEX<=VALUE, e.g. \
                 pressure_margin>=2e5)"
            ))
        };
        let (name, relation, value) = if let Some((a, b)) = text.split_once(">=") {
            (a, Relation::AtLeast, b)
        } else if let Some((a, b)) = text.split_once("<=") {
            (a, Relation::AtMost, b)
        } else {
            return Err(bad("no '>=' or '<='".into()));
        };
        let index: Index = name.parse().map_err(bad)?;
        let value = value
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("'{}' is not a finite number", value.trim())))?;
        Ok(IndexConstraint {
            index,
            relation,
            value,
        })
    }
}

/// Parses each `--constraint` text.
pub fn parse_constraints(texts: &[String]) -> Result<Vec<IndexConstraint>, StudyError> {
    texts.iter().map(|t| t.parse()).collect()
}
