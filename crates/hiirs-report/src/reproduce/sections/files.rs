//! The section "Files": what the report folder holds.

use crate::doc::{Block, Section};

/// The section.
pub(super) fn section() -> Section {
    Section {
        id: "files".into(),
        title: "Files".into(),
        blocks: vec![Block::List(vec![
            "report.md — this report in Markdown, with the same tables; figures/<id>.svg — every figure.".into(),
            "tables/<id>.csv — every table of the report.".into(),
            "designs.csv — every initial and optimised design with its indices; pareto_front.csv — the front, X1–X3 marked.".into(),
            "sensitivity/ — Morris design points and outputs (samples.csv, design.json), indices (morris.csv, morris.json), charts.".into(),
            "spectra/ — PSD and |H| tables of every design in the figures.".into(),
            "results.json — the results in one file (the HIIRS under both models, with every simulation's seeds and per-seed figures, under models); claims.json — every claim and its verdict (the equivalent model's under models); run.json — seed, wall time and the list of files.".into(),
        ])],
    }
}
