//! The section "Which conclusions our model confirms": every conclusion of the paper with
//! our evidence and its verdict.

use hiirs_study::reproduce::claims::Claims;

use super::{para, verdict_row};
use crate::doc::{Block, Section, Table};

/// The section.
pub(super) fn section(claims: &Claims) -> Section {
    let mut t = Table::new(
        "conclusions",
        "The paper's conclusions, checked against this run",
        &["conclusion of the paper", "ours", "verdict"],
    );
    let mut confirmed = Vec::new();
    let mut refuted = Vec::new();
    for c in &claims.conclusions {
        t.rows.push(verdict_row(c));
        if c.agrees {
            confirmed.push(c.statement.clone());
        } else {
            refuted.push(c.statement.clone());
        }
    }
    let blocks = vec![
        para("Each conclusion of the paper (sections 4–6) tested on this run's results."),
        Block::Table(t),
        Block::List(vec![
            format!(
                "Confirmed by our model ({}): {}",
                confirmed.len(),
                if confirmed.is_empty() {
                    "none".into()
                } else {
                    confirmed.join(" ")
                }
            ),
            format!(
                "Not confirmed ({}): {}",
                refuted.len(),
                if refuted.is_empty() {
                    "none".into()
                } else {
                    refuted.join(" ")
                }
            ),
        ]),
    ];
    Section {
        id: "conclusions".into(),
        title: "Which conclusions our model confirms".into(),
        blocks,
    }
}
