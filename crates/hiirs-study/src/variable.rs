//! The one design-variable type, and the checks of key lists and of the ranges users give
//! keys ([`KeyRange`]) that every front end shares. Every bad value is a one-line input error
//! ([`StudyError::is_input`]).
//!
//! **Log space, one rule.** A variable whose range is positive and spans more than a decade
//! (`lower > 0`, `upper / lower > 10`) may be searched in `ln x`
//! ([`DesignVariable::spans_decades`]). The calibration and the report's polish always do;
//! the GA does when asked (`--log-space`).

use hiirs_config::{key_spec, suggest, Config, ConfigError};
use serde::{Deserialize, Serialize};

use crate::StudyError;

/// How a command lists its design variables: the flag named in the errors, and whether the
/// keys of the road, the band and the integration are refused (they are set with `--set`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KeyRule {
    /// The flag that lists the keys, e.g. `--parameters`.
    pub flag: &'static str,
    /// Refuse `road.*`, `band.*` and `integration.*` keys.
    pub design_only: bool,
}

impl KeyRule {
    /// `--parameters` of `sensitivity` and `calibrate`: any numeric config key.
    pub const PARAMETERS: KeyRule = KeyRule {
        flag: "--parameters",
        design_only: false,
    };
    /// `--variables` of `optimize` and `pareto`: a numeric key of the design.
    pub const VARIABLES: KeyRule = KeyRule {
        flag: "--variables",
        design_only: true,
    };

    /// A numeric, known config key (else the config's suggestion).
    pub fn check_key(self, key: &str) -> Result<(), StudyError> {
        let flag = self.flag;
        if key.is_empty() {
            return Err(StudyError::Input(format!("{flag}: empty key")));
        }
        if key == "road.class" {
            return Err(StudyError::Input(format!(
                "{flag}: road.class is a text key; vary road.roughness instead"
            )));
        }
        if key_spec(key).is_none() {
            return Err(ConfigError::UnknownKey {
                key: key.into(),
                suggestion: suggest(key).map(String::from),
                origin: format!("{flag}: "),
            }
            .into());
        }
        if self.design_only
            && (key.starts_with("road.")
                || key.starts_with("band.")
                || key.starts_with("integration."))
        {
            return Err(StudyError::Input(format!(
                "{flag}: {key} changes the road or the band, not the design; set it with --set"
            )));
        }
        Ok(())
    }

    /// The keys of the flag (`given`, trimmed), or `defaults()` when none is given; each
    /// checked by [`KeyRule::check_key`] and given at most once.
    pub fn parse_key_list(
        self,
        given: &[String],
        defaults: impl FnOnce() -> Vec<String>,
    ) -> Result<Vec<String>, StudyError> {
        let keys: Vec<String> = if given.is_empty() {
            defaults()
        } else {
            given.iter().map(|k| k.trim().to_string()).collect()
        };
        for (i, key) in keys.iter().enumerate() {
            self.check_key(key)?;
            if keys[..i].contains(key) {
                return Err(StudyError::Input(format!(
                    "{}: {key} is given twice",
                    self.flag
                )));
            }
        }
        Ok(keys)
    }

    /// Checks a range a user gave: a key of this rule and finite bounds, in any order
    /// ([`check_range`] or [`KeyRule::check_bounds`] checks the order).
    pub fn check_bounds_any_order(self, range: &KeyRange) -> Result<(), StudyError> {
        self.check_key(&range.key)?;
        for bound in [range.lower, range.upper] {
            if !bound.is_finite() {
                return Err(StudyError::Input(format!(
                    "--bounds {range}: '{bound}' is not a finite number"
                )));
            }
        }
        Ok(())
    }

    /// Checks that no key has two of the ranges a user gave: a second `--bounds` for a key
    /// is a contradiction, not an update.
    ///
    /// ```
    /// use hiirs_study::{KeyRange, KeyRule};
    /// let twice = [
    ///     KeyRange::new("hiirs.cylinder_bore", 0.02, 0.03),
    ///     KeyRange::new("hiirs.cylinder_bore", 0.03, 0.04),
    /// ];
    /// let e = KeyRule::VARIABLES.check_one_range_a_key(&twice).unwrap_err();
    /// assert!(e.is_input() && e.to_string().contains("hiirs.cylinder_bore is given twice"));
    /// assert!(KeyRule::VARIABLES.check_one_range_a_key(&twice[..1]).is_ok());
    /// ```
    pub fn check_one_range_a_key(self, ranges: &[KeyRange]) -> Result<(), StudyError> {
        for (i, range) in ranges.iter().enumerate() {
            if let Some(first) = ranges[..i].iter().find(|r| r.key == range.key) {
                return Err(StudyError::Input(format!(
                    "--bounds {range}: {} is given twice (first as --bounds {first}); \
                     give one range a key",
                    range.key
                )));
            }
        }
        Ok(())
    }

    /// Checks a range a user gave ([`KeyRule::check_bounds_any_order`]) with `lower < upper`.
    pub fn check_bounds(self, range: &KeyRange) -> Result<(), StudyError> {
        self.check_bounds_any_order(range)?;
        let KeyRange { lower, upper, .. } = *range;
        if lower >= upper {
            return Err(StudyError::Input(format!(
                "--bounds {range}: the lower bound {} must be less than the upper bound {}",
                hiirs_config::echo_number(lower),
                hiirs_config::echo_number(upper)
            )));
        }
        Ok(())
    }
}

/// The range a user gives one config key: `--bounds KEY=LO:HI` on the command line (parsed
/// there), a `(lower, upper)` pair in Python, a slider's travel in the explorer.
///
/// ```
/// use hiirs_study::{KeyRange, KeyRule};
/// let bore = KeyRange::new("hiirs.cylinder_bore", 0.02, 0.06);
/// assert_eq!(bore.to_string(), "hiirs.cylinder_bore=0.02:0.06");
/// assert!(KeyRule::VARIABLES.check_bounds(&bore).is_ok());
/// let reversed = KeyRange::new("hiirs.cylinder_bore", 0.06, 0.02);
/// assert!(KeyRule::VARIABLES.check_bounds(&reversed).unwrap_err().is_input());
/// assert!(KeyRule::VARIABLES.check_bounds_any_order(&reversed).is_ok());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct KeyRange {
    /// The config key.
    pub key: String,
    /// The lower bound, in the key's unit.
    pub lower: f64,
    /// The upper bound, in the key's unit.
    pub upper: f64,
}

impl KeyRange {
    /// A range of `key`.
    pub fn new(key: impl Into<String>, lower: f64, upper: f64) -> Self {
        Self {
            key: key.into(),
            lower,
            upper,
        }
    }
}

/// `KEY=LO:HI`, the form of the command line's `--bounds` (shortest round-trip digits).
impl std::fmt::Display for KeyRange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}={}:{}",
            self.key,
            hiirs_config::echo_number(self.lower),
            hiirs_config::echo_number(self.upper)
        )
    }
}

/// Checks the range of a variable: finite bounds with `lower < upper`.
pub fn check_range(key: &str, lower: f64, upper: f64) -> Result<(), StudyError> {
    if !(lower.is_finite() && upper.is_finite() && lower < upper) {
        return Err(StudyError::Input(format!(
            "bounds of {key}: [{}, {}] must be finite with lower < upper",
            hiirs_config::echo_number(lower),
            hiirs_config::echo_number(upper)
        )));
    }
    Ok(())
}

/// Checks that a variable searched in log space (`what`, e.g. `--scale log`) has a positive
/// lower bound.
pub fn check_log_range(key: &str, lower: f64, what: &str) -> Result<(), StudyError> {
    if lower <= 0.0 {
        return Err(StudyError::Input(format!(
            "{key}: {what} needs a positive lower bound (got {})",
            hiirs_config::echo_number(lower)
        )));
    }
    Ok(())
}

/// One design variable: a numeric config key searched on `[lower, upper]`, linearly or in
/// `ln x`.
///
/// ```
/// use hiirs_study::DesignVariable;
/// let resistance = DesignVariable::scaled("hiirs.external_resistance", 0.5, 300.0);
/// assert!(resistance.log); // 600× range: searched in ln R
/// let (lo, hi) = resistance.search_bounds();
/// assert!((lo - 0.5f64.ln()).abs() < 1e-15 && (hi - 300f64.ln()).abs() < 1e-15);
/// assert!(!DesignVariable::scaled("hiirs.cylinder_bore", 0.01, 0.07).log);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignVariable {
    /// Config key, e.g. `hiirs.cylinder_bore`.
    pub key: String,
    /// Lower bound (the key's unit).
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Searched in `ln x` (needs `lower > 0`).
    #[serde(alias = "log_scale")]
    pub log: bool,
}

impl DesignVariable {
    /// A variable searched linearly.
    pub fn linear(key: impl Into<String>, lower: f64, upper: f64) -> Self {
        Self {
            key: key.into(),
            lower,
            upper,
            log: false,
        }
    }

    /// A variable searched in `ln x` exactly when its range [spans decades](Self::spans_decades).
    pub fn scaled(key: impl Into<String>, lower: f64, upper: f64) -> Self {
        let mut v = Self::linear(key, lower, upper);
        v.log = v.spans_decades();
        v
    }

    /// Whether the range is positive and spans more than a decade (`upper / lower > 10`): the
    /// one rule for searching in `ln x`.
    pub fn spans_decades(&self) -> bool {
        self.lower > 0.0 && self.upper / self.lower > 10.0
    }

    /// The search-space bounds (`ln` of the bounds in log space).
    pub fn search_bounds(&self) -> (f64, f64) {
        if self.log {
            (self.lower.ln(), self.upper.ln())
        } else {
            (self.lower, self.upper)
        }
    }

    /// The search coordinate of a value (`ln x` in log space).
    pub fn to_search(&self, value: f64) -> f64 {
        if self.log {
            value.ln()
        } else {
            value
        }
    }

    /// The config value of a search coordinate, clamped to the bounds.
    pub fn value(&self, s: f64) -> f64 {
        let v = if self.log { s.exp() } else { s };
        v.clamp(self.lower, self.upper)
    }

    /// The value at the unit coordinate `u ∈ [0, 1]` (clamped) of the search space.
    pub fn value_at_unit(&self, u: f64) -> f64 {
        let (lo, hi) = self.search_bounds();
        self.value(lo + u.clamp(0.0, 1.0) * (hi - lo))
    }

    /// The unit coordinate of a value (inverse of [`Self::value_at_unit`]).
    pub fn unit_of(&self, value: f64) -> f64 {
        let (lo, hi) = self.search_bounds();
        ((self.to_search(value) - lo) / (hi - lo)).clamp(0.0, 1.0)
    }

    /// The paper's symbol of the key, or the key itself.
    pub fn symbol(&self) -> &str {
        symbol(&self.key)
    }

    /// Checks the key (numeric, known, of the design under `rule`) and the range.
    pub fn check(&self, rule: KeyRule) -> Result<(), StudyError> {
        rule.check_key(&self.key)?;
        check_range(&self.key, self.lower, self.upper)?;
        if self.log {
            check_log_range(&self.key, self.lower, "a log-space search")?;
        }
        Ok(())
    }

    /// Checks that the base config stays valid at both ends of the range.
    pub fn check_ends(&self, base: &Config, advice: &str) -> Result<(), StudyError> {
        for end in [self.lower, self.upper] {
            let mut probe = base.clone();
            probe.set_value(&self.key, end)?;
            if let Err(e) = probe.validate() {
                return Err(StudyError::Input(format!(
                    "range [{}, {}] of {} is not valid at {}: {e}; {advice} {}=LO:HI",
                    hiirs_config::echo_number(self.lower),
                    hiirs_config::echo_number(self.upper),
                    self.key,
                    hiirs_config::echo_number(end),
                    self.key
                )));
            }
        }
        Ok(())
    }
}

/// Whether two variable lists have the same keys and bounds (in log space or not).
pub fn same_ranges(a: &[DesignVariable], b: &[DesignVariable]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.key == y.key && x.lower == y.lower && x.upper == y.upper)
}

/// The paper's symbol of a config key, or the key itself.
pub fn symbol(key: &str) -> &str {
    match key {
        "hiirs.external_resistance" => "R",
        "hiirs.cylinder_bore" => "D_c",
        "hiirs.motor_displacement" => "q_m",
        "traditional.damping" => "C_e",
        "anti_roll_bar.stiffness" => "k_a",
        other => other,
    }
}

/// Whether a config key acts on the linear model of a suspension: `hiirs.*` on the HIIRS
/// only, `anti_roll_bar.*` on the ARB only, `traditional.*` on TS and ARB, `simulation.*` on
/// none (it is the nonlinear model's), the vehicle, road, band and integration on all.
pub fn acts_on(key: &str, kind: hiirs_model::SuspensionKind) -> bool {
    use hiirs_model::SuspensionKind::*;
    let section = key.split('.').next().unwrap_or(key);
    match section {
        "hiirs" => kind == Hiirs,
        "anti_roll_bar" => kind == Arb,
        "traditional" => kind != Hiirs,
        "simulation" => false,
        _ => true,
    }
}

/// Refuses a varied key that does not act on the suspension (its indices would not change,
/// and a screening or an optimisation over it would silently return nothing).
pub fn check_acts_on(key: &str, kind: hiirs_model::SuspensionKind) -> Result<(), StudyError> {
    if acts_on(key, kind) {
        return Ok(());
    }
    Err(StudyError::Input(format!(
        "{key} does not act on the {} model; vary a key of that suspension or choose another \
         (--suspension)",
        kind.label()
    )))
}
