//! The section "Ride comfort optimisation": Table 5, Figs. 5–6 and the roll optima of
//! §5.1.1.

use hiirs_model::SuspensionKind;
use hiirs_study::paper;
use hiirs_study::reproduce::claims::figures::parameter_ratios;
use hiirs_study::reproduce::claims::Claims;
use hiirs_study::reproduce::{Results, ARB_KEYS};
use hiirs_study::{Index, StudyError};

use super::optimum::{initial_of, optimum_table, paper_ride, IndexRow, Layout, Optimum};
use super::{claim_figure, claim_row, evidence, figure, num, overlay, para};
use crate::chart::grouped_bars;
use crate::doc::{Block, Section, Table};

/// The section.
pub(super) fn section(r: &Results, claims: &Claims) -> Result<Section, StudyError> {
    let s = &r.spectra.ride;
    let fig6a = overlay(
        "Body bounce acceleration PSD, ride-comfort optima",
        "PSD, (m/s²)²/Hz",
        s,
        |x| &x.bounce_acceleration,
        true,
    )?;
    let fig6b = overlay(
        "Body roll acceleration PSD, ride-comfort optima",
        "PSD, (rad/s²)²/Hz",
        s,
        |x| &x.roll_acceleration,
        true,
    )?;
    let (h, a) = (&r.roll[0], &r.roll[1]);
    let roll_text = format!(
        "Roll optima: HIIRS at R = {} Ω, D_c = {} m, q_m = {} m³/rev; ARB at k_a = {} N·m/rad, c_e = {} N·s/m (both within the Table 5 ranges).",
        num(h.value(paper::HIIRS_KEYS[0])), num(h.value(paper::HIIRS_KEYS[1])), num(h.value(paper::HIIRS_KEYS[2])),
        num(a.value(ARB_KEYS[0])), num(a.value(ARB_KEYS[1])),
    );
    let fig5b = claims.get("fig-5b")?;
    Ok(Section {
        id: "ride".into(),
        title: "Ride comfort optimisation (Table 5, Figs. 5–6, §5.1.1)".into(),
        blocks: vec![
            para(format!(
                "Each suspension's J1 minimised over its Table 5 variables (TS: c_e; ARB: k_a, c_e; HIIRS: R, D_c, q_m) by the genetic algorithm of `hiirs optimize` (population {}, {} generations, seed {}; R searched in log space), its best design then polished by a compass search down to a unit step of {}.",
                r.budget.population, r.budget.generations, r.seed, num(r.budget.tolerance)
            )),
            Block::Table(table_5(r)),
            claim_figure(claims, "fig-5a", "Fig. 5a", fig_5a(r)?)?,
            figure(
                "fig-5b",
                format!("Fig. 5b. {} Ours (optimised/initial): {}.", fig5b.statement, evidence(&fig5b.ours)),
                fig_5b(r)?,
            ),
            claim_figure(claims, "fig-6a", "Fig. 6a", fig6a)?,
            claim_figure(claims, "fig-6b", "Fig. 6b", fig6b)?,
            Block::Table(roll_table(r, claims)?),
            para(roll_text),
        ],
    })
}

/// Table 5: the ride-comfort optima against the paper's.
fn table_5(r: &Results) -> Table {
    let o = &r.ride;
    let optima = [
        (&o.hiirs, &paper::T5_HIIRS_PARAMS[..]),
        (&o.ts, &[paper::T5_TS_DAMPING][..]),
        (&o.arb, &paper::T5_ARB_PARAMS[..]),
    ]
    .map(|(d, values)| {
        let p = paper_ride(d.kind);
        Optimum::of(
            d.kind.label(),
            d,
            values,
            vec![p.bounce[1], p.roll[1], p.j1[1]],
        )
    });
    const ROWS: [IndexRow; 3] = [
        ("Bounce acceleration RMS", Index::BounceAcceleration),
        ("Roll acceleration RMS", Index::RollAcceleration),
        ("Total weighted acceleration RMS", Index::RideComfort),
    ];
    optimum_table(
        r,
        ("table-5", "Table 5: ride comfort (J1) optimisation"),
        Layout::RangeAndInitial,
        &optima,
        &ROWS,
    )
}

const KINDS: [SuspensionKind; 3] = [
    SuspensionKind::Ts,
    SuspensionKind::Arb,
    SuspensionKind::Hiirs,
];

/// Fig. 5a: J1 of the three suspensions, initial and optimised, ours and the paper's.
fn fig_5a(r: &Results) -> Result<String, StudyError> {
    let o = &r.ride;
    let opt = |k: SuspensionKind| match k {
        SuspensionKind::Ts => &o.ts,
        SuspensionKind::Arb => &o.arb,
        SuspensionKind::Hiirs => &o.hiirs,
    };
    let series = |f: &dyn Fn(SuspensionKind) -> f64| KINDS.iter().map(|&k| f(k)).collect();
    grouped_bars(
        "J1 before and after ride-comfort optimisation",
        &KINDS
            .iter()
            .map(|k| k.label().to_string())
            .collect::<Vec<_>>(),
        &[
            (
                "initial (ours)".into(),
                series(&|k| initial_of(r, k).indices.ride_comfort),
            ),
            (
                "optimised (ours)".into(),
                series(&|k| opt(k).indices.ride_comfort),
            ),
            ("initial (paper)".into(), series(&|k| paper_ride(k).j1[0])),
            ("optimised (paper)".into(), series(&|k| paper_ride(k).j1[1])),
        ],
        "J1, m/s²",
    )
}

/// Fig. 5b: the optimised parameters relative to their initial values.
fn fig_5b(r: &Results) -> Result<String, StudyError> {
    let (names, ours, theirs) = parameter_ratios(r);
    grouped_bars(
        "Optimised parameters relative to their initial values",
        &names.iter().map(|n| n.to_string()).collect::<Vec<_>>(),
        &[
            ("ours".into(), ours.to_vec()),
            ("paper".into(), theirs.to_vec()),
        ],
        "optimised / initial",
    )
}

/// §5.1.1: the roll-acceleration optima of the HIIRS and the ARB.
fn roll_table(r: &Results, claims: &Claims) -> Result<Table, StudyError> {
    let [h, a] = &r.roll;
    let mut roll = Table::new(
        "roll-optimum",
        "Section 5.1.1: roll acceleration RMS of the HIIRS and the ARB optimised for roll acceleration",
        &["quantity", "ours", "paper", "difference"],
    );
    roll.compare(
        &["HIIRS roll acceleration RMS, rad/s²"],
        h.indices.roll_acceleration,
        Some(paper::ROLL_OPTIMUM[0]),
    );
    roll.compare(
        &["ARB roll acceleration RMS, rad/s²"],
        a.indices.roll_acceleration,
        Some(paper::ROLL_OPTIMUM[1]),
    );
    claim_row(&mut roll, claims, "hiirs-roll-advantage")?;
    Ok(roll)
}
