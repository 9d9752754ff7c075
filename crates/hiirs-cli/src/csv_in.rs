//! Reading CSV files of designs (`evaluate --batch`, `bound --designs`): a header of
//! column names, then one design per row; rows that cannot be read are reported, not fatal.

use std::path::Path;

use hiirs_study::StudyError;

/// Rows of a CSV file of designs: its trimmed header, each row with its line number, and the rows
/// that could not be read.
pub type CsvRows = (Vec<String>, Vec<(u64, Vec<String>)>, Vec<String>);

/// Reads a CSV file of designs; an unreadable file or an empty header is an input error
/// naming the file.
pub fn read_csv(path: &Path) -> Result<CsvRows, StudyError> {
    let unreadable =
        |e: csv::Error| StudyError::Input(format!("cannot read {}: {e}", path.display()));
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(unreadable)?;
    let header: Vec<String> = reader
        .headers()
        .map_err(unreadable)?
        .iter()
        .map(String::from)
        .collect();
    if header.is_empty() || header.iter().all(|h| h.is_empty()) {
        return Err(StudyError::Input(format!(
            "{}: the header row must name config keys",
            path.display()
        )));
    }
    let mut rows = Vec::new();
    let mut errors = Vec::new();
    for record in reader.records() {
        match record {
            Ok(r) => rows.push((
                r.position().map(|p| p.line()).unwrap_or(0),
                r.iter().map(String::from).collect(),
            )),
            Err(e) => errors.push(e.to_string()),
        }
    }
    Ok((header, rows, errors))
}
