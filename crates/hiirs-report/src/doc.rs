//! The report as plain data (sections of paragraphs, tables and figures), rendered to HTML by
//! [`super::html`] and to Markdown by [`super::markdown`], so both carry the same tables.

/// Relative differences above this are marked in every comparison table.
pub const LARGE_DIFFERENCE: f64 = 0.10;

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

    /// The table as CSV text (plain cell texts).
    pub fn to_csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        let _ = w.write_record(&self.header);
        for row in &self.rows {
            let _ = w.write_record(row.iter().map(|c| c.text.as_str()));
        }
        String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
    }
}

/// Ours, the paper's and the difference as three cells.
pub fn comparison_cells(ours: f64, paper: Option<f64>) -> Vec<Cell> {
    let mut cells = vec![Cell::new(num(ours))];
    match paper {
        Some(p) => {
            cells.push(Cell::new(paper_num(p)));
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

/// A number with four significant digits, in exponent form outside `[1e-3, 1e5)`;
/// never `NaN` or `inf` in text ("n/a" instead).
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    let a = v.abs();
    if a == 0.0 {
        return "0".into();
    }
    // Trailing zeros are dropped only when the shorter text is the exact value
    // (7.300e-5 → 7.3e-5, 0.05000 → 0.05, but 1.0004 stays 1.000).
    let exact = |short: String, full: String| {
        if short.parse::<f64>().ok() == Some(v) {
            short
        } else {
            full
        }
    };
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.3e}");
        if let Some((mantissa, exp)) = s.split_once('e') {
            let m = mantissa.trim_end_matches('0').trim_end_matches('.');
            return exact(format!("{m}e{exp}"), s.clone());
        }
        return s;
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        exact(
            s.trim_end_matches('0').trim_end_matches('.').to_string(),
            s.clone(),
        )
    } else {
        s
    }
}

/// A paper value exactly as printed (shortest round-trip form, exponent form below 1e-3).
pub fn paper_num(v: f64) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A signed percentage with one decimal, from a fraction.
pub fn percent(fraction: f64) -> String {
    if !fraction.is_finite() {
        return "n/a".into();
    }
    format!("{:+.1} %", 100.0 * fraction)
}

/// A percentage with two decimals, from a value already in percent.
pub fn pct(value: f64) -> String {
    if !value.is_finite() {
        return "n/a".into();
    }
    format!("{value:.2} %")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(num(1.0254), "1.025");
        assert_eq!(num(2696.9), "2697");
        assert_eq!(num(0.7938), "0.7938");
        assert_eq!(num(7.3e-5), "7.3e-5");
        assert_eq!(num(47441.0), "47441");
        assert_eq!(num(f64::NAN), "n/a");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(1.0004), "1.000");
        assert_eq!(num(0.05), "0.05");
        assert_eq!(num(255.1), "255.1");
        assert_eq!(paper_num(1.0254), "1.0254");
        assert_eq!(paper_num(2696.9), "2696.9");
        assert_eq!(paper_num(7.3e-5), "7.3e-5");
        assert_eq!(paper_num(47441.0), "47441");
    }

    #[test]
    fn large_differences_are_flagged() {
        let c = comparison_cells(1.2, Some(1.0));
        assert!(c[2].flagged);
        let c = comparison_cells(1.05, Some(1.0));
        assert!(!c[2].flagged);
    }
}
