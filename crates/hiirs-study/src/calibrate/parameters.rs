//! The unknowns of a calibration: the fitted config keys with their search ranges (the
//! defaults of each suspension, or those of a command line) and the settings of the fit.

use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_optim::LeastSquaresSettings;
use serde::{Deserialize, Serialize};

use crate::variable::{DesignVariable, KeyRange, KeyRule};
use crate::StudyError;

/// Default GA generations of the global stage.
pub const DEFAULT_GENERATIONS: usize = 30;

/// The default fitted parameters of a suspension with their bounds (docs/calibration.md).
///
/// HIIRS: the §6 assumptions that act on the indices strongly enough to be fitted —
/// `check_valve_resistance` and `accumulator_valve_resistance` on `[1e8, 1e11]` Pa·s/m³,
/// `pipe_length` on `[0.5, 10]` m, `bulk_modulus` on `[5e7, 1.5e9]` Pa and
/// `rod_diameter_ratio` on `[0.2, 0.7]`. TS: `traditional.damping` on `[500, 20000]`
/// N·s/m; ARB: that and `anti_roll_bar.stiffness` on `[1e3, 2e5]` N·m/rad. Every range but
/// the rod ratio's spans more than a decade and is searched in log space.
pub fn default_parameters(kind: SuspensionKind) -> Vec<DesignVariable> {
    let list: &[(&str, f64, f64)] = match kind {
        SuspensionKind::Hiirs => &[
            ("hiirs.check_valve_resistance", 1e8, 1e11),
            ("hiirs.accumulator_valve_resistance", 1e8, 1e11),
            ("hiirs.pipe_length", 0.5, 10.0),
            ("hiirs.bulk_modulus", 5e7, 1.5e9),
            ("hiirs.rod_diameter_ratio", 0.2, 0.7),
        ],
        SuspensionKind::Ts => &[("traditional.damping", 500.0, 20000.0)],
        SuspensionKind::Arb => &[
            ("traditional.damping", 500.0, 20000.0),
            ("anti_roll_bar.stiffness", 1e3, 2e5),
        ],
    };
    list.iter()
        .map(|&(k, lo, hi)| DesignVariable::scaled(k, lo, hi))
        .collect()
}

/// The fitted parameters of a command line: `keys` (`--parameters`; the defaults of `kind`
/// when empty), each on its `bounds` (`--bounds KEY=LO:HI`) range, else its default range of
/// any suspension, else `[v/10, 10 v]` around its value `v` in `base` (which must be
/// positive). Every range must give a valid `base` at both ends.
pub fn parameters_from_args(
    base: &Config,
    kind: SuspensionKind,
    keys: &[String],
    bounds: &[KeyRange],
) -> Result<Vec<DesignVariable>, StudyError> {
    let mut params = if keys.is_empty() {
        default_parameters(kind)
    } else {
        listed_parameters(base, keys)?
    };
    let rule = KeyRule::PARAMETERS;
    rule.check_one_range_a_key(bounds)?;
    let mut explicit = vec![false; params.len()];
    for range in bounds {
        rule.check_bounds_any_order(range)?;
        let KeyRange {
            key,
            lower: lo,
            upper: hi,
        } = range.clone();
        let Some(k) = params.iter().position(|p| p.key == key) else {
            return Err(StudyError::Input(format!(
                "--bounds {key}: the key is not fitted (add it to --parameters)"
            )));
        };
        params[k] = DesignVariable::scaled(key, lo, hi);
        params[k].check(rule)?;
        explicit[k] = true;
    }
    for (p, explicit) in params.iter().zip(explicit) {
        let advice = if explicit {
            "narrow --bounds"
        } else {
            "give --bounds"
        };
        crate::variable::check_acts_on(&p.key, kind)?;
        p.check_ends(base, advice)?;
    }
    Ok(params)
}

/// The parameters of a `--parameters` list (empty entries skipped) on their default ranges.
fn listed_parameters(base: &Config, keys: &[String]) -> Result<Vec<DesignVariable>, StudyError> {
    let given: Vec<String> = keys
        .iter()
        .map(|k| k.trim().to_string())
        .filter(|k| !k.is_empty())
        .collect();
    if given.is_empty() {
        return Err(StudyError::Input("--parameters is empty".into()));
    }
    let all_defaults: Vec<DesignVariable> = SuspensionKind::ALL
        .iter()
        .flat_map(|&k| default_parameters(k))
        .collect();
    let rule = KeyRule::PARAMETERS;
    let mut out = Vec::new();
    for key in rule.parse_key_list(&given, Vec::new)? {
        if let Some(p) = all_defaults.iter().find(|p| p.key == key) {
            out.push(p.clone());
            continue;
        }
        let v = base.get(&key)?;
        if v.is_nan() || v <= 0.0 {
            return Err(StudyError::Input(format!(
                "{key} = {} has no default range: give --bounds {key}=LO:HI",
                hiirs_config::echo_number(v)
            )));
        }
        let p = DesignVariable::scaled(key, v / 10.0, v * 10.0);
        p.check(rule)?;
        out.push(p);
    }
    Ok(out)
}

/// Settings of [`run`](super::run()).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibrationSettings {
    /// The suspension model fitted.
    pub suspension: SuspensionKind,
    /// The fitted parameters.
    pub parameters: Vec<DesignVariable>,
    /// Seed of the global stage.
    pub seed: u64,
    /// GA population size of the global stage.
    pub population: usize,
    /// GA generations (0 skips the global stage: refinement from the base config only).
    pub generations: usize,
    /// The Levenberg–Marquardt settings of the refinement.
    pub least_squares: LeastSquaresSettings,
}

impl CalibrationSettings {
    /// The defaults for a suspension: its [`default_parameters`], seed
    /// [`crate::DEFAULT_SEED`], a GA of `max(20, 8 n)` individuals over 30 generations, and
    /// LM with central differences (step 1e-5 in the search coordinates) to a gradient cosine
    /// of 1e-8.
    pub fn new(suspension: SuspensionKind) -> CalibrationSettings {
        CalibrationSettings {
            suspension,
            parameters: Vec::new(),
            seed: crate::DEFAULT_SEED,
            population: 0,
            generations: DEFAULT_GENERATIONS,
            least_squares: LeastSquaresSettings {
                max_iterations: 100,
                gradient_tolerance: 1e-8,
                step_tolerance: 1e-9,
                cost_tolerance: 1e-12,
                fd_step: 1e-5,
                central_differences: true,
                ..LeastSquaresSettings::default()
            },
        }
        .with_parameters(default_parameters(suspension))
    }

    /// These settings fitting `parameters`, with the population sized for them
    /// (`max(20, 8 n)`).
    pub fn with_parameters(mut self, parameters: Vec<DesignVariable>) -> CalibrationSettings {
        self.population = (8 * parameters.len()).max(20);
        self.parameters = parameters;
        self
    }
}

/// Checks the fitted parameters: at least one, each a known numeric key with a valid range,
/// each once.
pub(super) fn check_parameters(params: &[DesignVariable]) -> Result<(), StudyError> {
    if params.is_empty() {
        return Err(StudyError::Input("no parameters to fit".into()));
    }
    for (i, p) in params.iter().enumerate() {
        p.check(KeyRule::PARAMETERS)?;
        if params[..i].iter().any(|q| q.key == p.key) {
            return Err(StudyError::Input(format!("{} is fitted twice", p.key)));
        }
    }
    Ok(())
}
