//! Plain-text tables for a terminal: the commands' readable output. The report's tables
//! are [`crate::doc::Table`]s; [`text`] prints one the same way.

use crate::doc::Table;

/// A plain-text table: the first column left-aligned, the others right-aligned, columns two
/// spaces apart, one line per row. A row longer than the header gets columns of its own.
pub fn text_table(header: &[&str], rows: &[Vec<String>]) -> String {
    let columns = rows.iter().map(Vec::len).fold(header.len(), usize::max);
    let mut width = vec![0; columns];
    let cells = std::iter::once(header.to_vec())
        .chain(rows.iter().map(|r| r.iter().map(String::as_str).collect()));
    for row in cells {
        for (k, cell) in row.iter().enumerate() {
            width[k] = width[k].max(cell.chars().count());
        }
    }
    let line = |cells: &[&str]| {
        cells
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let pad = " ".repeat(width[k] - c.chars().count());
                if k == 0 {
                    format!("{c}{pad}")
                } else {
                    format!("{pad}{c}")
                }
            })
            .collect::<Vec<_>>()
            .join("  ")
    };
    let mut out = line(header);
    out.push('\n');
    for row in rows {
        out.push_str(&line(&row.iter().map(String::as_str).collect::<Vec<_>>()));
        out.push('\n');
    }
    out
}

/// A report table as plain text: its caption, then [`text_table`] of its cells (flagged
/// cells keep their text, e.g. the ⚠ of a large difference).
pub fn text(table: &Table) -> String {
    let header: Vec<&str> = table.header.iter().map(String::as_str).collect();
    let rows: Vec<Vec<String>> = table
        .rows
        .iter()
        .map(|r| r.iter().map(|c| c.text.clone()).collect())
        .collect();
    format!("{}\n{}", table.caption, text_table(&header, &rows))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_align_on_the_widest_cell() {
        let out = text_table(
            &["index", "value"],
            &[
                vec!["J1".into(), "1.025".into()],
                vec!["road holding".into(), "2697".into()],
            ],
        );
        assert_eq!(
            out,
            "index         value\nJ1            1.025\nroad holding   2697\n"
        );
        // Widths count characters, not bytes.
        let out = text_table(&["x", "unit"], &[vec!["a".into(), "m/s²".into()]]);
        assert_eq!(out, "x  unit\na  m/s²\n");
    }

    #[test]
    fn ragged_rows_do_not_panic() {
        let out = text_table(&["a"], &[vec!["1".into(), "extra".into()], vec![]]);
        assert_eq!(out, "a\n1  extra\n\n");
    }

    #[test]
    fn report_tables_print_with_their_caption() {
        let mut t = Table::new(
            "t1",
            "Table 1. Indices",
            &["index", "ours", "paper", "diff"],
        );
        t.compare(&["J1"], 1.2, Some(1.0));
        let out = text(&t);
        assert!(out.starts_with("Table 1. Indices\nindex"), "{out}");
        assert!(out.contains("+20.0 % ⚠"), "{out}");
    }
}
