//! The report's verdicts on a case with known answers: a `--quick` run's results with the
//! deciding indices set by hand, so that "confirmed" / "not confirmed" and the ⚠ of a large
//! difference must fall on given rows, and move when the numbers move.

use std::sync::OnceLock;

use hiirs_config::Config;
use hiirs_report::doc::{Block, Cell, Document, Table};
use hiirs_report::reproduce::build_document;
use hiirs_study::paper;
use hiirs_study::reproduce::{self, Budget, Results};
use hiirs_study::Silent;

fn base() -> &'static Results {
    static RUN: OnceLock<Results> = OnceLock::new();
    RUN.get_or_init(|| {
        reproduce::run(&Config::default(), &Budget::quick(), 2023, true, &Silent).unwrap()
    })
}

fn table<'a>(doc: &'a Document, id: &str) -> &'a Table {
    doc.sections
        .iter()
        .flat_map(|s| &s.blocks)
        .find_map(|b| match b {
            Block::Table(t) if t.id == id => Some(t),
            _ => None,
        })
        .unwrap_or_else(|| panic!("table {id}"))
}

/// The row of a table whose first cell is `label`.
fn row<'a>(t: &'a Table, label: &str) -> &'a [Cell] {
    t.rows
        .iter()
        .find(|r| r[0].text == label)
        .unwrap_or_else(|| panic!("{}: no row {label}", t.id))
}

/// The verdict cell of a conclusion: its text and whether it is flagged.
fn verdict(doc: &Document, statement: &str) -> (String, bool) {
    let cell = row(table(doc, "conclusions"), statement).last().unwrap();
    (cell.text.clone(), cell.flagged)
}

const RIDE: &str = "The optimised HIIRS has better ride comfort than the optimised TS and ARB.";
const ROLL: &str = "Optimised for roll, the HIIRS has a lower roll acceleration than the ARB.";

#[test]
fn verdicts_are_confirmed_or_flagged_where_the_numbers_say() {
    let mut r = base().clone();
    let best_other = r
        .ride
        .ts
        .indices
        .ride_comfort
        .min(r.ride.arb.indices.ride_comfort);
    r.ride.hiirs.indices.ride_comfort = 0.9 * best_other;
    r.roll[0].indices.roll_acceleration = 2.0 * r.roll[1].indices.roll_acceleration;
    let doc = build_document(&r).unwrap();
    assert_eq!(verdict(&doc, RIDE), ("confirmed".into(), false));
    assert_eq!(verdict(&doc, ROLL), ("not confirmed".into(), true));

    r.ride.hiirs.indices.ride_comfort = 1.1 * best_other;
    r.roll[0].indices.roll_acceleration = 0.5 * r.roll[1].indices.roll_acceleration;
    let doc = build_document(&r).unwrap();
    assert_eq!(verdict(&doc, RIDE), ("not confirmed".into(), true));
    assert_eq!(verdict(&doc, ROLL), ("confirmed".into(), false));
    // Every row of the scorecard is one or the other, flagged exactly when not confirmed.
    for cells in &table(&doc, "conclusions").rows {
        let v = cells.last().unwrap();
        assert!(
            v.text == "confirmed" || v.text == "not confirmed",
            "{}",
            v.text
        );
        assert_eq!(v.flagged, v.text == "not confirmed", "{}", cells[0].text);
    }
}

/// The ⚠ of Table 5's J1 row of the HIIRS: off at 5 % from the paper, on at 20 %, on both
/// sides, with the difference printed.
#[test]
fn a_large_difference_from_the_paper_is_flagged_and_a_small_one_is_not() {
    let label = "Total weighted acceleration RMS of HIIRS";
    let paper_j1 = paper::T5_HIIRS.j1[1];
    let mut r = base().clone();
    for (factor, flagged, text) in [
        (1.05, false, "+5.0 %"),
        (0.95, false, "-5.0 %"),
        (1.2, true, "+20.0 % ⚠"),
        (0.8, true, "-20.0 % ⚠"),
    ] {
        r.ride.hiirs.indices.ride_comfort = factor * paper_j1;
        let doc = build_document(&r).unwrap();
        let cells = row(table(&doc, "table-5"), label);
        let diff = cells.last().unwrap();
        assert_eq!(diff.flagged, flagged, "×{factor}: {}", diff.text);
        assert_eq!(diff.text, text, "×{factor}");
        assert_eq!(cells[cells.len() - 2].text, "0.7938");
    }
}
