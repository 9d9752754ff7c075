//! The indices as tables and CSV columns.

use hiirs_model::SuspensionKind;
use hiirs_spectra::Indices;

use crate::table::text_table;

pub use crate::csv_out::{index_values, INDEX_COLUMNS};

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
}

impl IndicesJson {
    /// The JSON object of one evaluated design.
    pub fn new(kind: SuspensionKind, indices: &Indices, config: &hiirs_config::Config) -> Self {
        Self {
            suspension: kind,
            parameters: config.values(),
            indices: *indices,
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
    let mut columns = header.to_vec();
    columns.push("suspension".into());
    columns.extend(INDEX_COLUMNS.iter().map(|c| c.to_string()));
    columns.push("error".into());
    let mut out = vec![columns];
    for ((values, result), message) in rows.iter().zip(results).zip(messages) {
        match (result, message) {
            (Ok(per_kind), _) => {
                for (kind, indices) in per_kind {
                    let mut record = values.clone();
                    record.push(kind.name().into());
                    record.extend(index_values(indices).iter().map(|v| v.to_string()));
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
