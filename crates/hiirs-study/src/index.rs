//! The one index type: every performance index a design is judged by, with its symbol, unit
//! and direction.

use std::fmt;
use std::str::FromStr;
use std::sync::OnceLock;

use hiirs_model::SuspensionKind;
use hiirs_spectra::{index_field, IndexField, Indices};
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
    /// Roll gradient, the steady roll angle per lateral acceleration (docs/model.md §11),
    /// deg/g; minimised (a static solve beside the road's integrals).
    RollGradient,
}

impl Index {
    /// Every index, in the order of the reports.
    pub const ALL: [Index; 7] = [
        Index::RideComfort,
        Index::RoadHolding,
        Index::HarvestedPower,
        Index::RollAcceleration,
        Index::BounceAcceleration,
        Index::PressureMargin,
        Index::RollGradient,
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

    /// What the study says of the index, beside its [`IndexField`].
    fn studied(self) -> &'static Studied {
        &STUDIED[self as usize]
    }

    /// The row of the table of reported quantities.
    pub fn field(self) -> &'static IndexField {
        self.studied().field
    }

    /// The name in every output (the field of [`Indices`]).
    pub fn key(self) -> &'static str {
        self.field().key
    }

    /// The paper's symbol (`J1`…`J3`), or the key for the others.
    pub fn symbol(self) -> &'static str {
        self.studied().symbol.unwrap_or(self.key())
    }

    /// The unit.
    pub fn unit(self) -> &'static str {
        self.field().unit
    }

    /// The readable name, e.g. "ride comfort".
    pub fn name(self) -> &'static str {
        self.studied().name
    }

    /// Symbol, name and unit, e.g. "J1 ride comfort m/s²" (table headers).
    pub fn label(self) -> &'static str {
        static LABELS: OnceLock<Vec<String>> = OnceLock::new();
        let labels = LABELS.get_or_init(|| {
            Index::ALL
                .iter()
                .map(|i| {
                    let words = [i.studied().symbol, Some(i.name()), Some(i.unit())];
                    words.into_iter().flatten().collect::<Vec<_>>().join(" ")
                })
                .collect()
        });
        &labels[self as usize]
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
        self.studied().maximised
    }

    /// Whether the index has a meaning for the HIIRS only (TS and ARB have no motor and no
    /// chambers).
    pub fn hiirs_only(self) -> bool {
        self.studied().hiirs_only
    }

    /// The index's value in a set of indices (positive for the harvested power).
    pub fn value(self, i: &Indices) -> f64 {
        self.field().number(i)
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

/// What a study says of one index; its key, unit and value are those of its [`IndexField`].
struct Studied {
    field: &'static IndexField,
    /// The paper's symbol, for J1…J3.
    symbol: Option<&'static str>,
    /// The readable name.
    name: &'static str,
    maximised: bool,
    hiirs_only: bool,
}

/// Each index's [`Studied`], in the order of [`Index::ALL`] (the enum's order).
#[rustfmt::skip]
static STUDIED: [Studied; 7] = [
    studied("ride_comfort", Some("J1"), "ride comfort", MINIMISED, ALL_SUSPENSIONS),
    studied("road_holding", Some("J2"), "road holding", MINIMISED, ALL_SUSPENSIONS),
    studied("harvested_power", Some("J3"), "harvested power", MAXIMISED, HIIRS_ONLY),
    studied("roll_acceleration", None, "roll acceleration", MINIMISED, ALL_SUSPENSIONS),
    studied("bounce_acceleration", None, "bounce acceleration", MINIMISED, ALL_SUSPENSIONS),
    studied("pressure_margin", None, "pressure margin", MAXIMISED, HIIRS_ONLY),
    studied("roll_gradient", None, "roll gradient", MINIMISED, ALL_SUSPENSIONS),
];

const MAXIMISED: bool = true;
const MINIMISED: bool = false;
const HIIRS_ONLY: bool = true;
const ALL_SUSPENSIONS: bool = false;

const fn studied(
    key: &str,
    symbol: Option<&'static str>,
    name: &'static str,
    maximised: bool,
    hiirs_only: bool,
) -> Studied {
    Studied {
        field: index_field(key),
        symbol,
        name,
        maximised,
        hiirs_only,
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The table of studied indices is in the order of [`Index::ALL`], and the labels and
    /// values read as the reports print them.
    #[test]
    fn each_index_reads_its_own_row() {
        for (k, index) in Index::ALL.into_iter().enumerate() {
            assert_eq!(index as usize, k);
            assert_eq!(index.to_string().parse::<Index>(), Ok(index));
        }
        let labels: Vec<&str> = Index::ALL.iter().map(|i| i.label()).collect();
        assert_eq!(
            labels,
            [
                "J1 ride comfort m/s²",
                "J2 road holding N",
                "J3 harvested power W",
                "roll acceleration rad/s²",
                "bounce acceleration m/s²",
                "pressure margin Pa",
                "roll gradient deg/g",
            ]
        );
        let symbols: Vec<&str> = Index::ALL.iter().map(|i| i.symbol()).collect();
        assert_eq!(
            symbols,
            [
                "J1",
                "J2",
                "J3",
                "roll_acceleration",
                "bounce_acceleration",
                "pressure_margin",
                "roll_gradient"
            ]
        );
    }
}
