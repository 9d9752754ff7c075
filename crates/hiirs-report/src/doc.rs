//! The report as plain data (sections of paragraphs, tables and figures), rendered to HTML by
//! [`crate::html`] and to Markdown by [`crate::markdown`], so both carry the same tables.

use hiirs_study::StudyError;

use crate::format::{number, paper_number, percent};

/// Relative differences above this are marked in every comparison table.
pub const LARGE_DIFFERENCE: f64 = hiirs_study::reproduce::claims::TOLERANCE;

/// The whole report.
#[derive(Debug, Clone, Default)]
pub struct Document {
    /// Title.
    pub title: String,
    /// Paragraphs before the first section.
    pub intro: Vec<String>,
    /// The sections, in order.
    pub sections: Vec<Section>,
}

/// One section.
#[derive(Debug, Clone)]
pub struct Section {
    /// Anchor id (letters, digits, `-`).
    pub id: String,
    /// Heading.
    pub title: String,
    /// Content.
    pub blocks: Vec<Block>,
}

/// A content block.
#[derive(Debug, Clone)]
pub enum Block {
    /// A paragraph of plain text.
    Paragraph(String),
    /// A bulleted list of plain-text items.
    List(Vec<String>),
    /// A table.
    Table(Table),
    /// A figure.
    Figure(Figure),
}

/// A table cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// The text shown.
    pub text: String,
    /// Highlighted (a large difference, or a claim not confirmed).
    pub flagged: bool,
}

impl Cell {
    /// A plain cell.
    pub fn new(text: impl Into<String>) -> Self {
        Cell {
            text: text.into(),
            flagged: false,
        }
    }

    /// A highlighted cell.
    pub fn flagged(text: impl Into<String>) -> Self {
        Cell {
            text: text.into(),
            flagged: true,
        }
    }
}

/// A table with a numbered caption.
#[derive(Debug, Clone)]
pub struct Table {
    /// Anchor id, also the name of the CSV beside the report.
    pub id: String,
    /// Caption.
    pub caption: String,
    /// Column headings.
    pub header: Vec<String>,
    /// Rows.
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    /// An empty table.
    pub fn new(id: &str, caption: impl Into<String>, header: &[&str]) -> Self {
        Table {
            id: id.into(),
            caption: caption.into(),
            header: header.iter().map(|h| h.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row of plain cells.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells.into_iter().map(Cell::new).collect());
    }

    /// Appends a comparison row: label cells, then ours, the paper's and the relative
    /// difference (flagged above [`LARGE_DIFFERENCE`]).
    pub fn compare(&mut self, labels: &[&str], ours: f64, paper: Option<f64>) {
        let mut cells: Vec<Cell> = labels.iter().map(|l| Cell::new(*l)).collect();
        cells.extend(comparison_cells(ours, paper));
        self.rows.push(cells);
    }

    /// The table as CSV text (plain cell texts); an error when a row's length differs
    /// from the header's.
    pub fn to_csv(&self) -> Result<String, StudyError> {
        crate::csv_out::csv_text(
            &self.header,
            self.rows
                .iter()
                .map(|row| row.iter().map(|c| c.text.as_str())),
        )
    }
}

/// Ours, the paper's and the difference as three cells.
pub fn comparison_cells(ours: f64, paper: Option<f64>) -> Vec<Cell> {
    let mut cells = vec![Cell::new(number(ours))];
    match paper {
        Some(p) => {
            cells.push(Cell::new(paper_number(p)));
            match relative_difference(ours, p) {
                Some(d) if d.abs() > LARGE_DIFFERENCE => {
                    cells.push(Cell::flagged(format!("{} ⚠", percent(d))))
                }
                Some(d) => cells.push(Cell::new(percent(d))),
                None => cells.push(Cell::new("–")),
            }
        }
        None => {
            cells.push(Cell::new("–"));
            cells.push(Cell::new("–"));
        }
    }
    cells
}

/// `(ours − paper) / |paper|`, when defined.
pub fn relative_difference(ours: f64, paper: f64) -> Option<f64> {
    (paper != 0.0 && ours.is_finite() && paper.is_finite()).then(|| (ours - paper) / paper.abs())
}

/// A figure: an inline SVG chart with a caption.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Anchor id, also the SVG file name (`figures/<id>.svg`).
    pub id: String,
    /// Caption: what the paper's figure shows and whether ours agrees.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_differences_are_flagged() {
        let c = comparison_cells(1.2, Some(1.0));
        assert!(c[2].flagged);
        let c = comparison_cells(1.05, Some(1.0));
        assert!(!c[2].flagged);
    }
}
