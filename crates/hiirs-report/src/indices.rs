//! The indices as tables and CSV columns.

use hiirs_model::SuspensionKind;
use hiirs_spectra::{index_field, IndexField, Indices};

use crate::format::data_number;
use crate::table::text_table;

/// The index columns of the CSV outputs, in their order: rows of the one table of reported
/// quantities ([`hiirs_spectra::INDEX_FIELDS`]), the study's indices with the harvested power
/// of one motor per side (docs/model.md §5) beside the shared motor's.
pub const INDEX_COLUMNS: [&IndexField; 6] = [
    index_field("ride_comfort"),
    index_field("road_holding"),
    index_field("harvested_power"),
    index_field("harvested_power_separate"),
    index_field("bounce_acceleration"),
    index_field("roll_acceleration"),
];

/// The names of [`INDEX_COLUMNS`] (the header of the index columns).
pub fn index_column_names() -> [&'static str; 6] {
    INDEX_COLUMNS.map(|column| column.key)
}

/// The values of [`INDEX_COLUMNS`] of one design.
pub fn index_values(i: &Indices) -> [f64; 6] {
    INDEX_COLUMNS.map(|column| column.number(i))
}

/// The readable table of `hiirs evaluate`.
pub fn indices_table(results: &[(SuspensionKind, Indices)]) -> String {
    let header = [
        "suspension",
        "J1 ride comfort m/s²",
        "J2 road holding N",
        "J3 power W",
        "J3 separate W",
        "bounce m/s²",
        "roll rad/s²",
    ];
    let rows: Vec<Vec<String>> = results
        .iter()
        .map(|(kind, i)| {
            vec![
                kind.label().to_string(),
                format!("{:.4}", i.ride_comfort),
                format!("{:.1}", i.road_holding),
                format!("{:.2}", i.harvested_power),
                format!("{:.2}", i.harvested_power_separate),
                format!("{:.4}", i.bounce_acceleration),
                format!("{:.4}", i.roll_acceleration),
            ]
        })
        .collect();
    text_table(&header, &rows)
}

/// One evaluated design as `hiirs evaluate --json` prints it: the indices with the
/// documented names, the suspension and every config value.
#[derive(Debug, Clone, serde::Serialize)]
pub struct IndicesJson {
    /// The suspension's short name.
    pub suspension: SuspensionKind,
    /// Every config value of the design.
    pub parameters: std::collections::BTreeMap<String, hiirs_config::ParamValue>,
    /// The indices.
    #[serde(flatten, with = "hiirs_study::indices_json")]
    pub indices: Indices,
    /// The model that evaluated them: `linear`, or for the HIIRS `equivalent`
    /// (`hiirs.model`).
    pub model: &'static str,
    /// Fixed-point iterations of the equivalent-linear model (0 for the linear model).
    pub model_iterations: usize,
}

impl IndicesJson {
    /// The JSON object of one evaluated design.
    pub fn new(kind: SuspensionKind, indices: &Indices, config: &hiirs_config::Config) -> Self {
        let model = match kind {
            SuspensionKind::Hiirs => config.hiirs_model.name(),
            _ => hiirs_model::HiirsModel::Linear.name(),
        };
        Self {
            suspension: kind,
            parameters: config.values(),
            indices: *indices,
            model,
            model_iterations: indices.model_iterations,
        }
    }
}

/// The CSV of a batch: the input columns, `suspension`, the index columns and `error`; one
/// row per design and suspension, or one row with the message for a failed design.
pub fn batch_csv(
    header: &[String],
    rows: &[Vec<String>],
    results: &[hiirs_study::design::BatchRow],
    messages: &[Option<String>],
) -> Result<Vec<u8>, hiirs_study::StudyError> {
    let mut bytes = batch_csv_header(header)?;
    bytes.extend(batch_csv_rows(header, rows, results, messages)?);
    Ok(bytes)
}

/// The header line of [`batch_csv`].
pub fn batch_csv_header(header: &[String]) -> Result<Vec<u8>, hiirs_study::StudyError> {
    let mut columns = header.to_vec();
    columns.push("suspension".into());
    columns.extend(index_column_names().map(String::from));
    columns.push("error".into());
    Ok(crate::csv_out::csv_rows([columns])?.into_bytes())
}

/// The rows of [`batch_csv`] without its header line, for a batch written in chunks.
pub fn batch_csv_rows(
    header: &[String],
    rows: &[Vec<String>],
    results: &[hiirs_study::design::BatchRow],
    messages: &[Option<String>],
) -> Result<Vec<u8>, hiirs_study::StudyError> {
    let mut out = Vec::new();
    for ((values, result), message) in rows.iter().zip(results).zip(messages) {
        match (result, message) {
            (Ok(per_kind), _) => {
                for (kind, indices) in per_kind {
                    let mut record = values.clone();
                    record.push(kind.name().into());
                    record.extend(index_values(indices).map(data_number));
                    record.push(String::new());
                    out.push(record);
                }
            }
            (Err(e), message) => {
                let mut record = values.clone();
                record.resize(header.len(), String::new());
                record.push(String::new());
                record.extend(INDEX_COLUMNS.iter().map(|_| String::new()));
                record.push(message.clone().unwrap_or_else(|| e.to_string()));
                out.push(record);
            }
        }
    }
    Ok(crate::csv_out::csv_rows(&out)?.into_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_columns_name_the_values_beside_them() {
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
            chamber_pressure_rms: [0.0; 4],
            pressure_margin: 0.0,
            roll_gradient: 0.0,
            evaluations: 14,
            model_iterations: 0,
        };
        let json = serde_json::to_value(i).unwrap();
        for (name, value) in index_column_names().iter().zip(index_values(&i)) {
            assert_eq!(json[name].as_f64(), Some(value), "{name}");
        }
    }
}
