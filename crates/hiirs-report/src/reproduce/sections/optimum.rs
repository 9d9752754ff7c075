//! The optimum tables, Tables 5–8: optimised designs beside the paper's, their parameters
//! and their indices. One builder ([`optimum_table`]) makes all four; each table gives its
//! layout, its designs with the paper's values, and its index rows.

use hiirs_model::SuspensionKind;
use hiirs_spectra::Indices;
use hiirs_study::reproduce::{EvaluatedDesign, Results, ARB_KEYS, TS_KEY};
use hiirs_study::{paper, Index};

use super::num;
use crate::doc::Table;
use crate::format::paper_number;

/// How an optimum table lays out its rows.
pub(super) enum Layout {
    /// Tables 5 and 6: the variables of every design with their range and initial value,
    /// then the indices of every design with their initial value; each row names its
    /// suspension.
    RangeAndInitial,
    /// Tables 7 and 8: per design, named in the first column (headed `column`), its
    /// variables (named `variables`, in the order of [`variables`]) and its indices.
    PerDesign {
        /// The header of the first column.
        column: &'static str,
        /// The names of the variables.
        variables: Vec<String>,
    },
}

/// One optimised design beside the paper's.
pub(super) struct Optimum {
    /// Its name in a [`Layout::PerDesign`] table: an objective or a point of the front.
    pub label: String,
    /// The suspension.
    pub kind: SuspensionKind,
    /// The values of the suspension's [`variables`].
    pub values: Vec<f64>,
    /// Its indices.
    pub indices: Indices,
    /// The paper's values of the variables.
    pub paper_values: Vec<f64>,
    /// The paper's values of the table's index rows, in their order.
    pub paper_indices: Vec<f64>,
}

impl Optimum {
    /// An optimised design of the study, labelled `label`, with the paper's values.
    pub fn of(
        label: &str,
        design: &EvaluatedDesign,
        paper_values: &[f64],
        paper_indices: Vec<f64>,
    ) -> Self {
        Optimum {
            label: label.into(),
            kind: design.kind,
            values: variables(design.kind)
                .iter()
                .map(|(key, ..)| design.value(key))
                .collect(),
            indices: design.indices,
            paper_values: paper_values.to_vec(),
            paper_indices,
        }
    }
}

/// An index row of an optimum table: its name and the index it shows.
pub(super) type IndexRow = (&'static str, Index);

/// The variables a suspension is optimised over in Tables 5 and 6: config key, name with
/// unit, the paper's range.
fn variables(kind: SuspensionKind) -> Vec<(&'static str, &'static str, (f64, f64))> {
    match kind {
        SuspensionKind::Hiirs => paper::HIIRS_KEYS
            .into_iter()
            .zip([
                "resistance R, Ω",
                "cylinder bore D_c, m",
                "motor displacement q_m, m³/rev",
            ])
            .zip(paper::HIIRS_RANGES)
            .map(|((key, name), range)| (key, name, range))
            .collect(),
        SuspensionKind::Ts => vec![(TS_KEY, "damping c_e, N·s/m", paper::DAMPING_RANGE)],
        SuspensionKind::Arb => vec![
            (
                ARB_KEYS[0],
                "stiffness k_a, N·m/rad",
                paper::ARB_STIFFNESS_RANGE,
            ),
            (ARB_KEYS[1], "damping c_e, N·s/m", paper::DAMPING_RANGE),
        ],
    }
}

/// An optimum table: `optima` with `index_rows`, laid out by `layout`, each value of ours
/// beside the paper's and their difference.
pub(super) fn optimum_table(
    r: &Results,
    (id, title): (&str, &str),
    layout: Layout,
    optima: &[Optimum],
    index_rows: &[IndexRow],
) -> Table {
    match layout {
        Layout::RangeAndInitial => {
            let mut t = Table::new(
                id,
                title,
                &[
                    "quantity",
                    "range",
                    "initial (ours)",
                    "optimised (ours)",
                    "optimised (paper)",
                    "difference",
                ],
            );
            for o in optima {
                let initial = initial_of(r, o.kind);
                let compared = o.values.iter().zip(&o.paper_values);
                for ((key, name, (lo, hi)), (&ours, &theirs)) in
                    variables(o.kind).iter().zip(compared)
                {
                    t.compare(
                        &[
                            &format!("{} {name}", o.kind.label()),
                            &range_text(*lo, *hi),
                            &num(initial.value(key)),
                        ],
                        ours,
                        Some(theirs),
                    );
                }
            }
            for o in optima {
                let initial = &initial_of(r, o.kind).indices;
                for ((name, index), &theirs) in index_rows.iter().zip(&o.paper_indices) {
                    t.compare(
                        &[
                            &format!("{name} of {}", o.kind.label()),
                            "",
                            &num(index.value(initial)),
                        ],
                        index.value(&o.indices),
                        Some(theirs),
                    );
                }
            }
            t
        }
        Layout::PerDesign { column, variables } => {
            let mut t = Table::new(
                id,
                title,
                &[column, "quantity", "ours", "paper", "difference"],
            );
            for o in optima {
                for ((name, &ours), &theirs) in variables.iter().zip(&o.values).zip(&o.paper_values)
                {
                    t.compare(&[&o.label, name], ours, Some(theirs));
                }
                for ((name, index), &theirs) in index_rows.iter().zip(&o.paper_indices) {
                    t.compare(&[&o.label, name], index.value(&o.indices), Some(theirs));
                }
            }
            t
        }
    }
}

/// A range as the paper prints it: `[lo, hi]`.
fn range_text(lo: f64, hi: f64) -> String {
    format!("[{}, {}]", paper_number(lo), paper_number(hi))
}

/// The initial design of a suspension.
pub(super) fn initial_of(r: &Results, kind: SuspensionKind) -> &EvaluatedDesign {
    r.initial
        .iter()
        .find(|d| d.kind == kind)
        .expect("initial design")
}

/// The paper's Table 5 rows of a suspension.
pub(super) fn paper_ride(kind: SuspensionKind) -> paper::RideRow {
    match kind {
        SuspensionKind::Ts => paper::T5_TS,
        SuspensionKind::Arb => paper::T5_ARB,
        SuspensionKind::Hiirs => paper::T5_HIIRS,
    }
}

/// The paper's Table 6 tire dynamic load RMS of a suspension (initial, optimised), N.
pub(super) fn paper_road_holding(kind: SuspensionKind) -> [f64; 2] {
    match kind {
        SuspensionKind::Ts => paper::T6_TS_J2,
        SuspensionKind::Arb => paper::T6_ARB_J2,
        SuspensionKind::Hiirs => paper::T6_HIIRS_J2,
    }
}
