//! The section "Three-objective front": Table 8, the claims about the front, the
//! trade-offs and Figs. 9–11.

use hiirs_model::SuspensionKind;
use hiirs_study::front::Extreme;
use hiirs_study::paper;
use hiirs_study::reproduce::claims::{Claims, Part};
use hiirs_study::reproduce::{front_params, Results};
use hiirs_study::{Index, StudyError};

use super::optimum::{optimum_table, IndexRow, Layout, Optimum};
use super::{caption, claim_figure, claim_row, evidence, figure, num, overlay, para};
use crate::chart::{grouped_bars, scatter2d, scatter3d};
use crate::doc::{Block, Cell, Section, Table};

/// The section.
pub(super) fn section(r: &Results, claims: &Claims) -> Result<Section, StudyError> {
    let f = &r.front;
    let mut front_claims = Table::new(
        "claims-front",
        "Claims of §5.2 about the front",
        &["claim", "ours", "paper", "difference"],
    );
    for id in [
        "front-maximum-power",
        "x3-ride-comfort-vs-ts",
        "x3-road-holding-vs-ts",
    ] {
        claim_row(&mut front_claims, claims, id)?;
    }
    let points = front_points(r);
    let highlighted = picks(r);
    let fig9 = scatter3d(
        "Pareto front in the objective space",
        ["J1, m/s²", "J2, N", "J3, W"],
        &points,
        &highlighted,
    )?;
    let mut blocks = vec![
        para(format!(
            "The three objectives (J1, J2 minimised, J3 maximised) over R, D_c, q_m on their Table 5 ranges, solved as in the paper by NSGA-II (`hiirs pareto`: population {}, {} generations, seed {}, R searched in log space): {} evaluations, {} distinct designs on the first front, normalised hypervolume {}. X1, X2, X3 are the front's best J1, best J2 and largest J3.",
            r.budget.nsga_population,
            f.generations,
            r.seed,
            f.evaluations,
            f.front.len(),
            num(f.hypervolume),
        )),
        Block::Table(table_8(r)),
        Block::Table(front_claims),
        Block::Table(conflicts_table(claims)?),
        claim_figure(claims, "fig-9", "Fig. 9", fig9)?,
    ];
    blocks.extend(fig_10(r, claims)?);
    blocks.extend(fig_11(r, claims)?);
    Ok(Section {
        id: "pareto".into(),
        title: "Three-objective front (Table 8, Figs. 9–11)".into(),
        blocks,
    })
}

/// Table 8: X1, X2, X3 against the paper's.
fn table_8(r: &Results) -> Table {
    let optima = paper::TABLE8
        .iter()
        .zip(Extreme::ALL)
        .map(|(pp, x)| {
            let design = r.front.extreme(x);
            Optimum {
                label: x.name().to_string(),
                kind: SuspensionKind::Hiirs,
                values: front_params(design).to_vec(),
                indices: design.indices,
                paper_values: pp.params.to_vec(),
                paper_indices: vec![pp.bounce, pp.roll, pp.j1, pp.j2, pp.j3],
            }
        })
        .collect::<Vec<_>>();
    const ROWS: [IndexRow; 5] = [
        ("Bounce acceleration RMS, m/s²", Index::BounceAcceleration),
        ("Roll acceleration RMS, rad/s²", Index::RollAcceleration),
        ("Total acceleration RMS J1, m/s²", Index::RideComfort),
        ("Tire dynamic load RMS J2, N", Index::RoadHolding),
        ("Energy-harvesting power J3, W", Index::HarvestedPower),
    ];
    optimum_table(
        r,
        (
            "table-8",
            "Table 8: the front's best ride comfort (X1), best road holding (X2) and most power (X3)",
        ),
        Layout::PerDesign {
            column: "point",
            variables: [
                "Resistance R, Ω",
                "Inner diameter of hydraulic cylinder D_c, m",
                "Displacement of hydraulic motor q_m, m³/rev",
            ]
            .map(String::from)
            .to_vec(),
        },
        &optima,
        &ROWS,
    )
}

/// The conflicts table: Spearman's ρ of each pair on the front, our verdict and the paper's.
fn conflicts_table(claims: &Claims) -> Result<Table, StudyError> {
    let mut conflicts = Table::new(
        "conflicts",
        "Trade-offs on the front (Fig. 10): Spearman's rank correlation between the objectives over the non-dominated designs",
        &["pair", "Spearman ρ", "ours", "paper", "agrees"],
    );
    let text = |c: bool| if c { "conflict" } else { "no conflict" };
    for c in &claims.correlations {
        let Some(paper_conflict) = paper::conflict(c.a, c.b) else {
            continue;
        };
        let (a, b) = (c.a.symbol(), c.b.symbol());
        let claim = claims.get(&format!(
            "{}-{}-conflict",
            a.to_lowercase(),
            b.to_lowercase()
        ))?;
        conflicts.rows.push(vec![
            Cell::new(format!("{a}–{b}")),
            Cell::new(evidence(&[Part::Signed(c.spearman)])),
            Cell::new(c.conflict.map(text).unwrap_or("n/a")),
            Cell::new(text(paper_conflict)),
            if claim.agrees {
                Cell::new("yes")
            } else {
                Cell::flagged("no ⚠")
            },
        ]);
    }
    Ok(conflicts)
}

/// The front's designs as (J1, J2, J3).
fn front_points(r: &Results) -> Vec<[f64; 3]> {
    r.front
        .front
        .iter()
        .map(|d| &d.indices)
        .map(|i| [i.ride_comfort, i.road_holding, i.harvested_power])
        .collect()
}

/// X1, X2, X3 as named (J1, J2, J3).
fn picks(r: &Results) -> Vec<(String, [f64; 3])> {
    let points = front_points(r);
    Extreme::ALL
        .map(|x| (x.name().to_string(), points[r.front.extremes[x as usize]]))
        .to_vec()
}

/// Fig. 10a–c: the front projected on J1–J2, J1–J3 and J2–J3.
fn fig_10(r: &Results, claims: &Claims) -> Result<Vec<Block>, StudyError> {
    let points = front_points(r);
    let highlighted = picks(r);
    let symbols = ["J1", "J2", "J3"];
    let labels = ["J1, m/s²", "J2, N", "J3, W"];
    let mut blocks = Vec::new();
    for (letter, (a, b)) in ['a', 'b', 'c']
        .into_iter()
        .zip([(0usize, 1usize), (0, 2), (1, 2)])
    {
        let svg = scatter2d(
            &format!("Front projection: {} vs {}", symbols[b], symbols[a]),
            labels[a],
            labels[b],
            &points.iter().map(|p| (p[a], p[b])).collect::<Vec<_>>(),
            &highlighted
                .iter()
                .map(|(name, p)| (name.clone(), (p[a], p[b])))
                .collect::<Vec<_>>(),
        )?;
        let id = format!("fig-10{letter}");
        blocks.push(claim_figure(claims, &id, &format!("Fig. 10{letter}"), svg)?);
    }
    Ok(blocks)
}

/// Fig. 11a–d: the spectra of the optimised TS and X1–X3, and their harvested power.
fn fig_11(r: &Results, claims: &Claims) -> Result<Vec<Block>, StudyError> {
    let s = &r.spectra.front;
    let fig11a = overlay(
        "Bounce acceleration PSD: optimised TS and X1–X3",
        "PSD, (m/s²)²/Hz",
        s,
        |x| &x.bounce_acceleration,
        true,
    )?;
    let fig11b = overlay(
        "Roll acceleration PSD: optimised TS and X1–X3",
        "PSD, (rad/s²)²/Hz",
        s,
        |x| &x.roll_acceleration,
        true,
    )?;
    let fig11c = overlay(
        "Left tire dynamic load PSD: optimised TS and X1–X3",
        "PSD, N²/Hz",
        s,
        |x| &x.tire_load_left,
        false,
    )?;
    let fig11d = grouped_bars(
        "Harvested power J3 of X1, X2, X3",
        &["X1".to_string(), "X2".to_string(), "X3".to_string()],
        &[
            (
                "ours".into(),
                Extreme::ALL
                    .map(|x| r.front.extreme(x).indices.harvested_power)
                    .to_vec(),
            ),
            ("paper".into(), paper::TABLE8.iter().map(|p| p.j3).collect()),
        ],
        "J3, W",
    )?;
    let lead = "Ours, first bounce peak from largest:";
    Ok(vec![
        figure(
            "fig-11a",
            caption("Fig. 11a", lead, claims.get("fig-11a")?, ""),
            fig11a,
        ),
        claim_figure(claims, "fig-11b", "Fig. 11b", fig11b)?,
        claim_figure(claims, "fig-11c", "Fig. 11c", fig11c)?,
        figure(
            "fig-11d",
            caption("Fig. 11d", "Ours:", claims.get("fig-11d")?, "the order "),
            fig11d,
        ),
    ])
}
