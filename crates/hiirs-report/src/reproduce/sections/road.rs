//! The section "Road holding optimisation": Tables 6 and 7, the claims of §5.1 and
//! Figs. 7–8.

use hiirs_study::paper;
use hiirs_study::reproduce::claims::Claims;
use hiirs_study::reproduce::Results;
use hiirs_study::sensitivity::short_name;
use hiirs_study::{Index, StudyError};

use super::optimum::{optimum_table, paper_road_holding, IndexRow, Layout, Optimum};
use super::{claim_figure, claim_row, overlay, para};
use crate::doc::{Block, Section, Table};

/// The section.
pub(super) fn section(r: &Results, claims: &Claims) -> Result<Section, StudyError> {
    let s = &r.spectra.road;
    let fig7 = overlay(
        "Left tire dynamic load PSD, road-holding optima",
        "PSD, N²/Hz",
        s,
        |x| &x.tire_load_left,
        false,
    )?;
    let fig8 = overlay(
        "|H| left wheel displacement / right road input, road-holding optima",
        "|H|, m/m",
        s,
        |x| &x.magnitude[0][1],
        true,
    )?;
    let mut single = Table::new(
        "claims-single",
        "Claims of §5.1: improvements of the optimised suspensions, %",
        &["claim", "ours", "paper", "difference"],
    );
    for id in [
        "ride-comfort-hiirs-vs-ts",
        "ride-comfort-hiirs-vs-arb",
        "road-holding-hiirs-vs-ts",
        "road-holding-hiirs-vs-arb",
        "ts-road-holding-decrease",
        "arb-road-holding-decrease",
    ] {
        claim_row(&mut single, claims, id)?;
    }
    Ok(Section {
        id: "road".into(),
        title: "Road holding optimisation (Tables 6–7, Figs. 7–8)".into(),
        blocks: vec![
            para(format!(
                "Each suspension's J2 minimised over its Table 6 variables, as for J1. The paper's ARB optimum k_a = {:e} lies outside its own range; ours is kept within [{:e}, {:e}], so a large difference in that row is expected.",
                paper::T6_ARB_PARAMS[0],
                paper::ARB_STIFFNESS_RANGE.0,
                paper::ARB_STIFFNESS_RANGE.1,
            )),
            Block::Table(table_6(r)),
            Block::Table(table_7(r)),
            Block::Table(single),
            claim_figure(claims, "fig-7", "Fig. 7", fig7)?,
            claim_figure(claims, "fig-8", "Fig. 8", fig8)?,
        ],
    })
}

/// Table 6: the road-holding optima against the paper's.
fn table_6(r: &Results) -> Table {
    let o = &r.road;
    let optima = [
        (&o.hiirs, &paper::T6_HIIRS_PARAMS[..]),
        (&o.ts, &[paper::T6_TS_DAMPING][..]),
        (&o.arb, &paper::T6_ARB_PARAMS[..]),
    ]
    .map(|(d, values)| {
        let j2 = paper_road_holding(d.kind);
        Optimum::of(d.kind.label(), d, values, vec![j2[1]])
    });
    const ROWS: [IndexRow; 1] = [("Tire dynamic load RMS", Index::RoadHolding)];
    optimum_table(
        r,
        ("table-6", "Table 6: road holding (J2) optimisation"),
        Layout::RangeAndInitial,
        &optima,
        &ROWS,
    )
}

/// Table 7: the HIIRS optimised for ride comfort and for road holding.
fn table_7(r: &Results) -> Table {
    let optima = [
        ("ride comfort", &r.ride.hiirs, paper::T5_HIIRS_PARAMS),
        ("road holding", &r.road.hiirs, paper::T6_HIIRS_PARAMS),
    ]
    .into_iter()
    .enumerate()
    .map(|(k, (label, d, values))| {
        Optimum::of(label, d, &values, vec![paper::T7_J1[k], paper::T7_J2[k]])
    })
    .collect::<Vec<_>>();
    const ROWS: [IndexRow; 2] = [
        ("ride comfort J1", Index::RideComfort),
        ("road holding J2", Index::RoadHolding),
    ];
    optimum_table(
        r,
        ("table-7", "Table 7: the two optimised HIIRS"),
        Layout::PerDesign {
            column: "optimisation objective",
            variables: paper::HIIRS_KEYS.map(short_name).to_vec(),
        },
        &optima,
        &ROWS,
    )
}
