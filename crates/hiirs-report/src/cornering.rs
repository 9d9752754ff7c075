//! The cornering figures of `hiirs evaluate --input cornering` (docs/model.md §11) as a
//! table, JSON objects and CSV.

use hiirs_config::{Config, ParamValue};
use hiirs_model::{CorneringParams, SuspensionKind};
use hiirs_study::cornering::CorneringIndices;
use hiirs_study::StudyError;

use crate::format::data_number;
use crate::table::text_table;

/// The columns: the JSON and CSV name, the table's header with its unit, and the value.
type Column = (&'static str, &'static str, fn(&CorneringIndices) -> f64);

/// Every figure, in the order of the outputs.
const COLUMNS: [Column; 10] = [
    ("roll_gradient", "roll gradient deg/g", |c| c.roll_gradient),
    ("steady_roll", "steady roll deg", |c| c.step.steady_roll),
    ("peak_roll", "peak roll deg", |c| c.step.peak_roll),
    ("overshoot", "overshoot –", |c| c.step.overshoot),
    ("settling_time", "settling s", |c| c.step.settling_time),
    ("peak_roll_rate", "peak roll rate deg/s", |c| {
        c.step.peak_roll_rate
    }),
    ("peak_load_transfer", "peak load transfer N", |c| {
        c.step.peak_load_transfer
    }),
    ("load_transfer_ratio", "load transfer ratio –", |c| {
        c.step.load_transfer_ratio
    }),
    ("sine_peak_gain", "sine peak deg/g", |c| c.sine_peak_gain),
    ("sine_peak_frequency", "sine peak Hz", |c| {
        c.sine_peak_frequency
    }),
];

/// The readable table: one row per suspension, the units in the header.
pub fn cornering_table(results: &[(SuspensionKind, CorneringIndices)]) -> String {
    let mut header = vec!["suspension"];
    header.extend(COLUMNS.iter().map(|c| c.1));
    let rows: Vec<Vec<String>> = results
        .iter()
        .map(|(kind, c)| {
            let mut row = vec![kind.label().to_string()];
            row.extend(COLUMNS.iter().map(|col| crate::format::number(col.2(c))));
            row
        })
        .collect();
    text_table(&header, &rows)
}

/// The CSV: a header line (`suspension`, then the JSON names), one row per suspension, each
/// number written exactly.
pub fn cornering_csv(
    results: &[(SuspensionKind, CorneringIndices)],
) -> Result<Vec<u8>, StudyError> {
    let mut header = vec!["suspension".to_string()];
    header.extend(COLUMNS.iter().map(|c| c.0.to_string()));
    let rows = results.iter().map(|(kind, c)| {
        let mut row = vec![kind.name().to_string()];
        row.extend(COLUMNS.iter().map(|col| data_number(col.2(c))));
        row
    });
    Ok(crate::csv_out::csv_rows(std::iter::once(header).chain(rows))?.into_bytes())
}

/// One suspension's cornering as `hiirs evaluate --input cornering --json` prints it: the
/// figures by their names (degrees, seconds, newtons, Hz), the manoeuvre, the suspension,
/// the model and every config value.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CorneringJson {
    /// The suspension's short name.
    pub suspension: SuspensionKind,
    /// The model of the car: `linear`, or for the HIIRS `equivalent` (`hiirs.model`).
    pub model: &'static str,
    /// The figures.
    #[serde(flatten)]
    pub figures: CorneringIndices,
    /// The step steer's input (`cornering.*`).
    pub cornering: CorneringParams,
    /// Every config value of the design.
    pub parameters: std::collections::BTreeMap<String, ParamValue>,
}

impl CorneringJson {
    /// The JSON object of one suspension's cornering.
    pub fn new(kind: SuspensionKind, figures: CorneringIndices, config: &Config) -> Self {
        let model = match kind {
            SuspensionKind::Hiirs => config.hiirs_model.name(),
            _ => hiirs_model::HiirsModel::Linear.name(),
        };
        Self {
            suspension: kind,
            model,
            figures,
            cornering: config.cornering,
            parameters: config.values(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table, the CSV and the JSON name the same figures, with the same values.
    #[test]
    fn every_output_names_the_same_figures() {
        let config = Config::default();
        let c = hiirs_study::cornering::evaluate_cornering(&config, SuspensionKind::Ts).unwrap();
        let results = [(SuspensionKind::Ts, c)];
        let json =
            serde_json::to_value(CorneringJson::new(SuspensionKind::Ts, c, &config)).unwrap();
        let csv = String::from_utf8(cornering_csv(&results).unwrap()).unwrap();
        let mut lines = csv.lines();
        let names: Vec<&str> = lines.next().unwrap().split(',').collect();
        let values: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(names[0], "suspension");
        assert_eq!(values[0], "ts");
        for (name, value) in names[1..].iter().zip(&values[1..]) {
            assert_eq!(json[*name].as_f64(), value.parse::<f64>().ok(), "{name}");
        }
        let table = cornering_table(&results);
        assert!(
            table.contains("roll gradient deg/g") && table.contains("TS"),
            "{table}"
        );
    }
}
