//! CSV text of every output (the csv crate's quoting): a header and rows of cells, or of
//! numbers written with every digit ([`data_number`]: shortest round-trip form, so a CSV
//! reads back as the same `f64`), never with the rounding of the readable formatters.

use hiirs_study::StudyError;

use crate::format::data_number;

fn failure(e: impl std::fmt::Display) -> StudyError {
    StudyError::Io(format!("cannot format CSV: {e}"))
}

/// CSV text of `header` then `rows`, each row as many cells as the header (else an error:
/// a row that does not fit its columns is never written).
pub fn csv_text<H, R, C>(
    header: &[H],
    rows: impl IntoIterator<Item = R>,
) -> Result<String, StudyError>
where
    H: AsRef<[u8]>,
    R: IntoIterator<Item = C>,
    C: AsRef<[u8]>,
{
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).map_err(failure)?;
    for row in rows {
        w.write_record(row).map_err(failure)?;
    }
    finish(w)
}

/// CSV text of rows only, the first row being the header (a table built as strings).
pub fn csv_rows<R, C>(rows: impl IntoIterator<Item = R>) -> Result<String, StudyError>
where
    R: IntoIterator<Item = C>,
    C: AsRef<[u8]>,
{
    let mut w = csv::Writer::from_writer(Vec::new());
    for row in rows {
        w.write_record(row).map_err(failure)?;
    }
    finish(w)
}

/// CSV text of `header` then rows of numbers, each written exactly
/// ([`data_number`]).
pub fn numeric_csv<H, R>(
    header: &[H],
    rows: impl IntoIterator<Item = R>,
) -> Result<String, StudyError>
where
    H: AsRef<[u8]>,
    R: IntoIterator<Item = f64>,
{
    csv_text(
        header,
        rows.into_iter()
            .map(|row| row.into_iter().map(data_number).collect::<Vec<_>>()),
    )
}

fn finish(w: csv::Writer<Vec<u8>>) -> Result<String, StudyError> {
    let bytes = w.into_inner().map_err(failure)?;
    String::from_utf8(bytes).map_err(failure)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_are_quoted_and_read_back() {
        let text = csv_text(&["name", "value"], [["a, b", "1"], ["say \"hi\"", "2"]]).unwrap();
        assert_eq!(text, "name,value\n\"a, b\",1\n\"say \"\"hi\"\"\",2\n");
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
        assert_eq!(&rows[0][0], "a, b");
        assert_eq!(&rows[1][0], "say \"hi\"");
    }

    #[test]
    fn a_row_that_does_not_fit_the_header_is_an_error() {
        let e = csv_text(&["a", "b"], [vec!["1", "2"], vec!["3"]]).unwrap_err();
        assert!(matches!(e, StudyError::Io(_)), "{e}");
        assert!(e.to_string().contains("CSV"), "{e}");
        assert!(csv_rows([vec!["a", "b"], vec!["1", "2", "3"]]).is_err());
    }

    #[test]
    fn numbers_read_back_exactly() {
        let values = [0.1 + 0.2, 1.0 / 3.0, 7.3e-5, 47441.0, -2.5e-300, f64::MAX];
        let text = numeric_csv(&["x"], values.iter().map(|&v| [v])).unwrap();
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let back: Vec<f64> = r
            .records()
            .map(|rec| rec.unwrap()[0].parse().unwrap())
            .collect();
        assert_eq!(back, values);
    }
}
