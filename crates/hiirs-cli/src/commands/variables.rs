//! The design variables of a command, parsed and checked in one place: the key list of
//! `--parameters` (`sensitivity`, `calibrate`) or `--variables` (`optimize`, `pareto`) and
//! the ranges of `--bounds KEY=LO:HI`. Every bad value is a one-line [`CliError::Input`].

use hiirs_config::{key_spec, suggest, ConfigError};

use crate::CliError;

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
    pub fn check_key(self, key: &str) -> Result<(), CliError> {
        let flag = self.flag;
        if key.is_empty() {
            return Err(CliError::Input(format!("{flag}: empty key")));
        }
        if key == "road.class" {
            return Err(CliError::Input(format!(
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
            return Err(CliError::Input(format!(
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
    ) -> Result<Vec<String>, CliError> {
        let keys: Vec<String> = if given.is_empty() {
            defaults()
        } else {
            given.iter().map(|k| k.trim().to_string()).collect()
        };
        for (i, key) in keys.iter().enumerate() {
            self.check_key(key)?;
            if keys[..i].contains(key) {
                return Err(CliError::Input(format!(
                    "{}: {key} is given twice",
                    self.flag
                )));
            }
        }
        Ok(keys)
    }

    /// Parses `KEY=LO:HI` with the key checked and both bounds finite numbers, in any
    /// order ([`check_range`] or [`KeyRule::parse_bounds`] checks it).
    pub fn split_bounds(self, text: &str) -> Result<(String, f64, f64), CliError> {
        let bad = |why: &str| {
            CliError::Input(format!(
                "--bounds {text}: {why} (expected KEY=LO:HI, e.g. hiirs.cylinder_bore=0.02:0.06)"
            ))
        };
        let (key, range) = text.split_once('=').ok_or_else(|| bad("no '='"))?;
        let key = key.trim();
        self.check_key(key)?;
        let (lo, hi) = range.split_once(':').ok_or_else(|| bad("no ':'"))?;
        let number = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(&format!("'{}' is not a finite number", s.trim())))
        };
        Ok((key.to_string(), number(lo)?, number(hi)?))
    }

    /// Parses `KEY=LO:HI` ([`KeyRule::split_bounds`]) with `LO < HI`.
    pub fn parse_bounds(self, text: &str) -> Result<(String, f64, f64), CliError> {
        let (key, lower, upper) = self.split_bounds(text)?;
        if lower >= upper {
            return Err(CliError::Input(format!(
                "--bounds {text}: the lower bound {lower} must be less than the upper bound {upper}"
            )));
        }
        Ok((key, lower, upper))
    }
}

/// Checks the range of a variable: finite bounds with `lower < upper`.
pub fn check_range(key: &str, lower: f64, upper: f64) -> Result<(), CliError> {
    if !(lower.is_finite() && upper.is_finite() && lower < upper) {
        return Err(CliError::Input(format!(
            "bounds of {key}: [{lower}, {upper}] must be finite with lower < upper"
        )));
    }
    Ok(())
}

/// Checks that a variable searched in log space (`what`, e.g. `--scale log`) has a positive
/// lower bound.
pub fn check_log_range(key: &str, lower: f64, what: &str) -> Result<(), CliError> {
    if lower <= 0.0 {
        return Err(CliError::Input(format!(
            "{key}: {what} needs a positive lower bound (got {lower})"
        )));
    }
    Ok(())
}
