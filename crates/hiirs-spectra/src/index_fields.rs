//! The table of the quantities an [`Indices`] reports: per field its output name, unit, meaning
//! and how to read and write it. Every output that lists the indices (the JSON of
//! `hiirs evaluate --json` and of the study results, the Python package's dicts, the
//! explorer) and the finiteness check of [`crate::Evaluator::evaluate`] go through it, in
//! its order.

use crate::Indices;

/// How many numbers a quantity has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldShape {
    /// One number.
    Number,
    /// A fixed-length array (one number per side, or per chamber).
    Array {
        /// Its length.
        len: usize,
    },
}

/// One reported quantity of [`Indices`].
#[derive(Debug, Clone, Copy)]
pub struct IndexField {
    /// The name in every output (the field of [`Indices`]).
    pub key: &'static str,
    /// Unit (SI; `–` for a pure number).
    pub unit: &'static str,
    /// One-line meaning, with the paper's symbol and equation where it has them.
    pub meaning: &'static str,
    /// One number, or an array.
    pub shape: FieldShape,
    /// Whether an output may omit it (it then reads as 0).
    pub optional: bool,
    /// The value: one number, or the elements of the array.
    pub values: fn(&Indices) -> &[f64],
    /// The value, to write.
    pub values_mut: fn(&mut Indices) -> &mut [f64],
}

impl IndexField {
    /// The value of a [`FieldShape::Number`] (the first element of an array).
    pub fn number(&self, indices: &Indices) -> f64 {
        (self.values)(indices)[0]
    }
}

macro_rules! number {
    ($field:ident, $unit:literal, $meaning:literal $(, $optional:ident)?) => {
        IndexField {
            key: stringify!($field),
            unit: $unit,
            meaning: $meaning,
            shape: FieldShape::Number,
            optional: optional!($($optional)?),
            values: |i| std::slice::from_ref(&i.$field),
            values_mut: |i| std::slice::from_mut(&mut i.$field),
        }
    };
}

macro_rules! array {
    ($field:ident, $unit:literal, $meaning:literal $(, $optional:ident)?) => {
        IndexField {
            key: stringify!($field),
            unit: $unit,
            meaning: $meaning,
            shape: FieldShape::Array {
                len: array_len(|i| &i.$field),
            },
            optional: optional!($($optional)?),
            values: |i| &i.$field,
            values_mut: |i| &mut i.$field,
        }
    };
}

/// The length of the array an accessor reads.
const fn array_len<const N: usize>(_: fn(&Indices) -> &[f64; N]) -> usize {
    N
}

macro_rules! optional {
    () => {
        false
    };
    (optional) => {
        true
    };
}

/// Every reported quantity, in the order of the outputs. (The quadrature's bookkeeping,
/// [`Indices::evaluations`], is no reported quantity.)
pub const INDEX_FIELDS: &[IndexField] = &[
    number!(ride_comfort, "m/s²", "J1, ISO 2631 weighted ride comfort (Eq. 21)"),
    number!(road_holding, "N", "J2, RMS dynamic load of the left tire (Eq. 24)"),
    number!(road_holding_right, "N", "RMS dynamic load of the right tire"),
    number!(
        harvested_power,
        "W",
        "J3, mean harvested power of the shared motor fed by the rectified flows (Eq. 27, docs/model.md §5); 0 for TS and ARB"
    ),
    number!(
        harvested_power_separate,
        "W",
        "harvested power if each side had its own motor"
    ),
    number!(bounce_acceleration, "m/s²", "weighted RMS bounce acceleration"),
    number!(roll_acceleration, "rad/s²", "weighted RMS roll acceleration"),
    number!(
        bounce_acceleration_unweighted,
        "m/s²",
        "unweighted RMS bounce acceleration"
    ),
    number!(
        roll_acceleration_unweighted,
        "rad/s²",
        "unweighted RMS roll acceleration"
    ),
    array!(
        motor_flow_rms,
        "m³/s",
        "RMS motor inlet flow of the left and right chains; 0 for TS and ARB"
    ),
    number!(
        motor_flow_correlation,
        "–",
        "correlation coefficient of the two motor inlet flows"
    ),
    number!(
        strut_dissipated_power,
        "W",
        "mean mechanical power dissipated in the two struts"
    ),
    array!(
        chamber_pressure_rms,
        "Pa",
        "RMS gauge pressure fluctuation of the chambers [left 1, left 2, right 1, right 2] (piston side 1, rod side 2); 0 for TS and ARB",
        optional
    ),
    number!(
        pressure_margin,
        "Pa",
        "system pressure less three RMS fluctuations of the worst chamber, absolute; the largest f64 for TS and ARB",
        optional
    ),
    number!(
        roll_gradient,
        "deg/g",
        "steady roll angle per lateral acceleration, with the gravity term (docs/model.md §11); the largest f64 for a car whose roll stiffness does not hold its weight",
        optional
    ),
];

/// The quantity named `key`; a `const fn`, so a table built on a misspelt key fails to
/// compile.
pub const fn index_field(key: &str) -> &'static IndexField {
    let mut k = 0;
    while k < INDEX_FIELDS.len() {
        if same(INDEX_FIELDS[k].key, key) {
            return &INDEX_FIELDS[k];
        }
        k += 1;
    }
    panic!("no such field of Indices")
}

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut k = 0;
    while k < a.len() {
        if a[k] != b[k] {
            return false;
        }
        k += 1;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every field of [`Indices`] but the evaluation count is in the table once, and reads
    /// and writes that field.
    #[test]
    fn the_table_covers_every_reported_field_once() {
        let i = Indices {
            ride_comfort: 1.0,
            road_holding: 2.0,
            road_holding_right: 3.0,
            harvested_power: 4.0,
            harvested_power_separate: 5.0,
            bounce_acceleration: 6.0,
            roll_acceleration: 7.0,
            bounce_acceleration_unweighted: 8.0,
            roll_acceleration_unweighted: 9.0,
            motor_flow_rms: [10.0, 11.0],
            motor_flow_correlation: 12.0,
            strut_dissipated_power: 13.0,
            chamber_pressure_rms: [14.0, 15.0, 16.0, 17.0],
            pressure_margin: 18.0,
            roll_gradient: 19.0,
            evaluations: 99,
            model_iterations: 0,
        };
        let read: Vec<f64> = INDEX_FIELDS
            .iter()
            .flat_map(|f| (f.values)(&i).to_vec())
            .collect();
        assert_eq!(read, (1..=19).map(f64::from).collect::<Vec<_>>());
        let mut written = i;
        for field in INDEX_FIELDS {
            let len = (field.values)(&i).len();
            match field.shape {
                FieldShape::Number => assert_eq!(len, 1),
                FieldShape::Array { len: n } => assert!(n == len && n > 1),
            }
            assert_eq!(index_field(field.key).meaning, field.meaning);
            for v in (field.values_mut)(&mut written) {
                *v = -*v;
            }
        }
        let read_back: Vec<f64> = INDEX_FIELDS
            .iter()
            .flat_map(|f| (f.values)(&written).to_vec())
            .collect();
        assert_eq!(read_back, read.iter().map(|v| -v).collect::<Vec<_>>());
        assert_eq!(written.evaluations, 99);
    }
}
