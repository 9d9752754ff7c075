//! The report's section "The passive limit": the best ride comfort any passive
//! strut network reaches at each road holding, per side and modal, against our optima and
//! front and the paper's HIIRS results.

use hiirs_study::passive_limit::{LimitPosition, PassiveLimit, PAPER_TABLE5_ROAD_HOLDING};
use hiirs_study::reproduce::claims::passive_claim;
use hiirs_study::reproduce::{paper_hiirs_points, EvaluatedDesign, Results};
use hiirs_study::StudyError;

use crate::bound::{distance_text, limit_chart, position_text, PointSet};
use crate::doc::{Block, Cell, Figure, Section, Table};
use crate::format::number;

/// The id of the section's figure.
pub const FIGURE_ID: &str = "passive-limit";

fn j1_j2(d: &EvaluatedDesign) -> (f64, f64) {
    (d.indices.ride_comfort, d.indices.road_holding)
}

/// The point sets of the figure, in the order of the chart's series after the two limits.
pub fn point_sets(r: &Results) -> Vec<PointSet> {
    vec![
        (
            "our TS optima (J1, J2)".into(),
            vec![j1_j2(&r.ride.ts), j1_j2(&r.road.ts)],
        ),
        (
            "our ARB optima (J1, J2)".into(),
            vec![j1_j2(&r.ride.arb), j1_j2(&r.road.arb)],
        ),
        (
            "our HIIRS optima (J1, J2)".into(),
            vec![j1_j2(&r.ride.hiirs), j1_j2(&r.road.hiirs)],
        ),
        (
            "our HIIRS front".into(),
            r.front
                .front
                .iter()
                .map(|d| (d.indices.ride_comfort, d.indices.road_holding))
                .collect(),
        ),
        (
            "the paper's HIIRS results".into(),
            paper_hiirs_points().iter().map(|p| (p.1, p.2)).collect(),
        ),
    ]
}

/// The limit's best J1 within the paper's Table 5 J2, as text.
fn best_at_table5(limit: &PassiveLimit) -> String {
    limit
        .ride_comfort_limit(PAPER_TABLE5_ROAD_HOLDING)
        .map(number)
        .unwrap_or_else(|| "none".into())
}

/// The table of the paper's results and ours against both limits.
fn placement_table(r: &Results) -> Table {
    let mut t = Table::new(
        "passive-limit-placement",
        "The paper's HIIRS results and our optima against the passive limits: the best J1 any passive strut network reaches at the same J2, and the distance to the modal limit",
        &[
            "design",
            "J1, m/s²",
            "J2, N",
            "per-side limit J1",
            "modal limit J1",
            "position (modal)",
            "distance (modal)",
        ],
    );
    let mut rows: Vec<(String, f64, f64, bool)> = paper_hiirs_points()
        .iter()
        .map(|(name, j1, j2)| (format!("paper: {name}"), *j1, *j2, true))
        .collect();
    for d in [
        &r.ride.ts,
        &r.ride.arb,
        &r.ride.hiirs,
        &r.road.ts,
        &r.road.arb,
        &r.road.hiirs,
    ] {
        let (j1, j2) = j1_j2(d);
        rows.push((format!("ours: {}", d.label), j1, j2, false));
    }
    let limit_text = |l: &PassiveLimit, j2: f64| {
        l.ride_comfort_limit(j2)
            .map(number)
            .unwrap_or_else(|| "out of reach".into())
    };
    for (name, j1, j2, _) in rows {
        let p = r.passive.modal.place(j1, j2);
        let verdict = position_text(p.position);
        t.rows.push(vec![
            Cell::new(name),
            Cell::new(number(j1)),
            Cell::new(number(j2)),
            Cell::new(limit_text(&r.passive.per_side, j2)),
            Cell::new(limit_text(&r.passive.modal, j2)),
            if p.position == LimitPosition::Within {
                Cell::new(verdict)
            } else {
                Cell::flagged(format!("{verdict} ⚠"))
            },
            Cell::new(distance_text(&p)),
        ]);
    }
    t
}

/// Whether all of our HIIRS designs (optima and front) lie within the modal limit.
fn ours_within(r: &Results) -> bool {
    let mut points = vec![j1_j2(&r.ride.hiirs), j1_j2(&r.road.hiirs)];
    points.extend(
        r.front
            .front
            .iter()
            .map(|d| (d.indices.ride_comfort, d.indices.road_holding)),
    );
    points
        .iter()
        .all(|&(j1, j2)| r.passive.modal.place(j1, j2).position == LimitPosition::Within)
}

/// The section.
pub fn section(r: &Results) -> Result<Section, StudyError> {
    let (side, modal) = (&r.passive.per_side, &r.passive.modal);
    let claim = passive_claim(r);
    let svg = limit_chart(
        "The passive limit in the J1–J2 plane",
        &[
            ("per-side passive limit", side),
            ("modal passive limit", modal),
        ],
        &point_sets(r),
    )?;
    let ours = if ours_within(r) {
        "Our HIIRS optima and front lie within the modal limit, as a passive symmetric interconnection must.".to_string()
    } else {
        format!(
            "⚠ Some of our HIIRS designs lie beyond the modal limit although a passive symmetric interconnection cannot: the limit's search has not converged{}.",
            if r.quick { " (the quick budget)" } else { "" }
        )
    };
    let beyond = paper_hiirs_points()
        .iter()
        .filter(|p| modal.place(p.1, p.2).position != LimitPosition::Within)
        .count();
    let caption = format!(
        "The best ride comfort J1 any passive strut network reaches at each road holding J2 (lines: the same network on both sides; bounce and roll networks apart with a roll spring), our optimised TS, ARB and HIIRS, our HIIRS front, and the paper's HIIRS results. {ours} {beyond} of the paper's {} HIIRS results lie beyond the modal limit or below the least J2 it reaches.",
        paper_hiirs_points().len(),
    );
    let blocks = vec![
        Block::Paragraph(format!(
            "What is the best ride comfort any passive linear strut could give this car at a given road holding? NSGA-II searched networks that are passive by construction — a damper in parallel with {} spring–damper (Maxwell) branches, an inerter, and an inerter in series with a damper — on the same car, road, spectra and indices as the TS, ARB and HIIRS: per side (the same network on both struts, {} networks on the front) and modal (a bounce network, a roll network and a roll spring, which covers any symmetric interconnection, the HIIRS included; {} networks). Best J1 within the paper's Table 5 J2 ≤ {} N: {} m/s² per side, {} m/s² modal; the least J2 any of them reaches: {} N per side, {} N modal.",
            modal.branches,
            side.front.len(),
            modal.front.len(),
            number(PAPER_TABLE5_ROAD_HOLDING),
            best_at_table5(side),
            best_at_table5(modal),
            number(side.least_road_holding),
            number(modal.least_road_holding),
        )),
        Block::Table(placement_table(r)),
        Block::Figure(Figure {
            id: FIGURE_ID.into(),
            caption,
            svg,
        }),
        Block::Paragraph(format!(
            "Verdict: the paper's HIIRS results lie {} what any passive strut can reach ({}).",
            if claim.agrees { "within" } else { "beyond" },
            super::evidence(&claim.ours),
        )),
    ];
    Ok(Section {
        id: "passive-limit".into(),
        title: "The passive limit".into(),
        blocks,
    })
}
