//! Parameter spaces: named parameters with bounds, a scale and an optional group.
//!
//! All methods sample in the unit hypercube `[0, 1]^k`; [`Parameter::from_unit`] maps a unit
//! coordinate `u` to the physical value: `lower + u (upper - lower)` for [`Scale::Uniform`], and
//! `exp(ln lower + u (ln upper - ln lower))` for [`Scale::Log`] (the unit interval is mapped to
//! `ln x`).

use serde::{Deserialize, Serialize};

use crate::SensitivityError;

/// How the unit interval is mapped onto a parameter's range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// Linear map: `x = lower + u (upper - lower)`.
    #[default]
    Uniform,
    /// Logarithmic map: `ln x = ln lower + u (ln upper - ln lower)`; needs `lower > 0`.
    Log,
}

/// One input of the model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// Unique name, used in reports.
    pub name: String,
    /// Lower bound (physical units).
    pub lower: f64,
    /// Upper bound (physical units).
    pub upper: f64,
    /// Mapping of the unit interval onto `[lower, upper]`.
    #[serde(default)]
    pub scale: Scale,
    /// Optional Morris group: parameters of one group move together and get one index.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub group: Option<String>,
}

impl Parameter {
    /// A parameter sampled uniformly on `[lower, upper]`.
    pub fn uniform(name: impl Into<String>, lower: f64, upper: f64) -> Self {
        Self {
            name: name.into(),
            lower,
            upper,
            scale: Scale::Uniform,
            group: None,
        }
    }

    /// A parameter sampled uniformly in `ln x` on `[lower, upper]` (`lower > 0`).
    pub fn log(name: impl Into<String>, lower: f64, upper: f64) -> Self {
        Self {
            scale: Scale::Log,
            ..Self::uniform(name, lower, upper)
        }
    }

    /// The same parameter, placed in the Morris group `group`.
    pub fn in_group(mut self, group: impl Into<String>) -> Self {
        self.group = Some(group.into());
        self
    }

    /// Physical value of the unit coordinate `unit` (clamped to `[lower, upper]`).
    pub fn from_unit(&self, unit: f64) -> f64 {
        let value = match self.scale {
            Scale::Uniform => self.lower + unit * (self.upper - self.lower),
            Scale::Log => {
                let (ln_lower, ln_upper) = (self.lower.ln(), self.upper.ln());
                (ln_lower + unit * (ln_upper - ln_lower)).exp()
            }
        };
        value.clamp(self.lower, self.upper)
    }

    /// Unit coordinate of the physical value `value` (inverse of [`Parameter::from_unit`]).
    pub fn to_unit(&self, value: f64) -> f64 {
        match self.scale {
            Scale::Uniform => (value - self.lower) / (self.upper - self.lower),
            Scale::Log => (value.ln() - self.lower.ln()) / (self.upper.ln() - self.lower.ln()),
        }
    }

    fn validate(&self, index: usize) -> Result<(), SensitivityError> {
        let name = self.name.clone();
        if self.name.is_empty() {
            return Err(SensitivityError::EmptyName { index });
        }
        if !self.lower.is_finite() || !self.upper.is_finite() {
            return Err(SensitivityError::NonFiniteBounds {
                name,
                lower: self.lower,
                upper: self.upper,
            });
        }
        if self.lower >= self.upper {
            return Err(SensitivityError::InvertedBounds {
                name,
                lower: self.lower,
                upper: self.upper,
            });
        }
        if self.scale == Scale::Log && self.lower <= 0.0 {
            return Err(SensitivityError::NonPositiveLogBound {
                name,
                lower: self.lower,
            });
        }
        if matches!(&self.group, Some(g) if g.is_empty()) {
            return Err(SensitivityError::EmptyGroupName { name });
        }
        Ok(())
    }
}

/// A factor of a Morris analysis: a named group of parameters that move together.
///
/// A parameter without a group forms a factor of its own, named after the parameter.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Factor {
    /// Group name (or parameter name for an ungrouped parameter).
    pub name: String,
    /// Indices of the member parameters in the space, ascending.
    pub members: Vec<usize>,
}

/// A validated list of parameters.
///
/// Serialises as `{"parameters": [...]}`; deserialisation validates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawSpace", into = "RawSpace")]
pub struct ParameterSpace {
    parameters: Vec<Parameter>,
    factors: Vec<Factor>,
    grouped: bool,
}

#[derive(Serialize, Deserialize)]
struct RawSpace {
    parameters: Vec<Parameter>,
}

impl TryFrom<RawSpace> for ParameterSpace {
    type Error = SensitivityError;
    fn try_from(raw: RawSpace) -> Result<Self, Self::Error> {
        Self::new(raw.parameters)
    }
}

impl From<ParameterSpace> for RawSpace {
    fn from(space: ParameterSpace) -> Self {
        RawSpace {
            parameters: space.parameters,
        }
    }
}

impl ParameterSpace {
    /// Validates the parameters: at least one, unique non-empty names, finite bounds with
    /// `lower < upper`, `lower > 0` for log scales, and group names distinct from ungrouped
    /// parameter names.
    pub fn new(parameters: Vec<Parameter>) -> Result<Self, SensitivityError> {
        if parameters.is_empty() {
            return Err(SensitivityError::NoParameters);
        }
        for (index, parameter) in parameters.iter().enumerate() {
            parameter.validate(index)?;
            if parameters[..index].iter().any(|p| p.name == parameter.name) {
                return Err(SensitivityError::DuplicateParameter {
                    name: parameter.name.clone(),
                });
            }
        }
        let mut factors: Vec<Factor> = Vec::new();
        for (index, parameter) in parameters.iter().enumerate() {
            match &parameter.group {
                Some(group) => {
                    if parameters
                        .iter()
                        .any(|p| p.group.is_none() && &p.name == group)
                    {
                        return Err(SensitivityError::GroupNameClash {
                            group: group.clone(),
                        });
                    }
                    match factors.iter_mut().find(|f| &f.name == group) {
                        Some(factor) => factor.members.push(index),
                        None => factors.push(Factor {
                            name: group.clone(),
                            members: vec![index],
                        }),
                    }
                }
                None => factors.push(Factor {
                    name: parameter.name.clone(),
                    members: vec![index],
                }),
            }
        }
        let grouped = parameters.iter().any(|p| p.group.is_some());
        Ok(Self {
            parameters,
            factors,
            grouped,
        })
    }

    /// The parameters, in order.
    pub fn parameters(&self) -> &[Parameter] {
        &self.parameters
    }

    /// Number of parameters `k`.
    pub fn dimension(&self) -> usize {
        self.parameters.len()
    }

    /// Parameter names, in order.
    pub fn names(&self) -> Vec<String> {
        self.parameters.iter().map(|p| p.name.clone()).collect()
    }

    /// Morris factors (groups, in order of first appearance; ungrouped parameters are their
    /// own factor).
    pub fn factors(&self) -> &[Factor] {
        &self.factors
    }

    /// Whether any parameter belongs to a group.
    pub fn is_grouped(&self) -> bool {
        self.grouped
    }

    /// Maps a point of the unit hypercube to physical values.
    pub fn to_physical(&self, unit: &[f64]) -> Result<Vec<f64>, SensitivityError> {
        if unit.len() != self.dimension() {
            return Err(SensitivityError::PointDimensionMismatch {
                expected: self.dimension(),
                got: unit.len(),
            });
        }
        Ok(self.to_physical_unchecked(unit))
    }

    pub(crate) fn to_physical_unchecked(&self, unit: &[f64]) -> Vec<f64> {
        self.parameters
            .iter()
            .zip(unit)
            .map(|(p, &u)| p.from_unit(u))
            .collect()
    }
}
