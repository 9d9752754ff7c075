//! The one index type: every performance index a design is judged by, with its symbol, unit
//! and direction.

use std::fmt;
use std::str::FromStr;

use hiirs_model::SuspensionKind;
use hiirs_spectra::Indices;
use serde::{Deserialize, Serialize};

/// A performance index of a design (the fields of [`Indices`] that studies use).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Index {
    /// J1, ISO 2631 weighted ride comfort (Eq. 21), m/s²; minimised.
    RideComfort,
    /// J2, RMS dynamic tire load (Eq. 24), N; minimised.
    RoadHolding,
    /// J3, harvested power (Eq. 27, docs/model.md §5), W; maximised (HIIRS only).
    HarvestedPower,
    /// Weighted RMS roll acceleration, rad/s²; minimised.
    RollAcceleration,
    /// Weighted RMS bounce acceleration, m/s²; minimised.
    BounceAcceleration,
    /// The smallest chamber's system pressure less three RMS pressure fluctuations (the
    /// linear model's guard against cavitation), Pa; maximised (HIIRS only).
    PressureMargin,
}

impl Index {
    /// Every index, in the order of the reports.
    pub const ALL: [Index; 6] = [
        Index::RideComfort,
        Index::RoadHolding,
        Index::HarvestedPower,
        Index::RollAcceleration,
        Index::BounceAcceleration,
        Index::PressureMargin,
    ];

    /// The paper's three objectives J1, J2, J3.
    pub const PAPER: [Index; 3] = [
        Index::RideComfort,
        Index::RoadHolding,
        Index::HarvestedPower,
    ];

    /// The indices a suspension has: J1, J2, and J3 for the HIIRS only (0 for TS and ARB).
    pub fn of(kind: SuspensionKind) -> Vec<Index> {
        match kind {
            SuspensionKind::Hiirs => Index::PAPER.to_vec(),
            _ => vec![Index::RideComfort, Index::RoadHolding],
        }
    }

    /// The name in every output (the field of [`Indices`]).
    pub fn key(self) -> &'static str {
        match self {
            Index::RideComfort => "ride_comfort",
            Index::RoadHolding => "road_holding",
            Index::HarvestedPower => "harvested_power",
            Index::RollAcceleration => "roll_acceleration",
            Index::BounceAcceleration => "bounce_acceleration",
            Index::PressureMargin => "pressure_margin",
        }
    }

    /// The paper's symbol (`J1`…`J3`), or the key for the others.
    pub fn symbol(self) -> &'static str {
        match self {
            Index::RideComfort => "J1",
            Index::RoadHolding => "J2",
            Index::HarvestedPower => "J3",
            other => other.key(),
        }
    }

    /// The unit.
    pub fn unit(self) -> &'static str {
        match self {
            Index::RideComfort | Index::BounceAcceleration => "m/s²",
            Index::RoadHolding => "N",
            Index::HarvestedPower => "W",
            Index::RollAcceleration => "rad/s²",
            Index::PressureMargin => "Pa",
        }
    }

    /// The readable name, e.g. "ride comfort".
    pub fn name(self) -> &'static str {
        match self {
            Index::RideComfort => "ride comfort",
            Index::RoadHolding => "road holding",
            Index::HarvestedPower => "harvested power",
            Index::RollAcceleration => "roll acceleration",
            Index::BounceAcceleration => "bounce acceleration",
            Index::PressureMargin => "pressure margin",
        }
    }

    /// Symbol, name and unit, e.g. "J1 ride comfort m/s²" (table headers).
    pub fn label(self) -> &'static str {
        match self {
            Index::RideComfort => "J1 ride comfort m/s²",
            Index::RoadHolding => "J2 road holding N",
            Index::HarvestedPower => "J3 harvested power W",
            Index::RollAcceleration => "roll acceleration rad/s²",
            Index::BounceAcceleration => "bounce acceleration m/s²",
            Index::PressureMargin => "pressure margin Pa",
        }
    }

    /// Name with the unit in parentheses, e.g. "ride comfort (m/s²)" (chart axes).
    pub fn name_with_unit(self) -> String {
        format!("{} ({})", self.name(), self.unit())
    }

    /// Position among the paper's J1, J2, J3 (the rows of Table 4), if one of them.
    pub fn paper_row(self) -> Option<usize> {
        Index::PAPER.iter().position(|&i| i == self)
    }

    /// Whether a better design has a larger value.
    pub fn maximised(self) -> bool {
        matches!(self, Index::HarvestedPower | Index::PressureMargin)
    }

    /// Whether the index has a meaning for the HIIRS only (TS and ARB have no motor and no
    /// chambers).
    pub fn hiirs_only(self) -> bool {
        matches!(self, Index::HarvestedPower | Index::PressureMargin)
    }

    /// The index's value in a set of indices (positive for the harvested power).
    pub fn value(self, i: &Indices) -> f64 {
        match self {
            Index::RideComfort => i.ride_comfort,
            Index::RoadHolding => i.road_holding,
            Index::HarvestedPower => i.harvested_power,
            Index::RollAcceleration => i.roll_acceleration,
            Index::BounceAcceleration => i.bounce_acceleration,
            Index::PressureMargin => i.pressure_margin,
        }
    }

    /// The value an optimiser minimises: the index, negated when maximised.
    pub fn minimised(self, i: &Indices) -> f64 {
        if self.maximised() {
            -self.value(i)
        } else {
            self.value(i)
        }
    }
}

impl fmt::Display for Index {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.key())
    }
}

impl FromStr for Index {
    type Err = String;

    /// Parses a key (`ride_comfort`, …) or a paper symbol (`J1`, `J2`, `J3`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let s = s.trim();
        Index::ALL
            .into_iter()
            .find(|i| i.key() == s || i.symbol().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                let names: Vec<&str> = Index::ALL.iter().map(|i| i.key()).collect();
                format!("unknown index '{s}' (expected one of {})", names.join(", "))
            })
    }
}
