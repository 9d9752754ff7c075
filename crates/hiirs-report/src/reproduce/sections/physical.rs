//! The section "Physical validity": the chambers' pressure margin of the HIIRS designs (ours
//! and the paper's), the front constrained to a positive margin, and the optima judged by the
//! nonlinear model, and the anti-roll bar's optima with the paper's and a physical bar.

use hiirs_model::BarGeometry;
use hiirs_study::reproduce::claims::physical_claims;
use hiirs_study::reproduce::physical::{BarGeometries, BarOptimum, Judged, PhysicalChecks};
use hiirs_study::reproduce::Results;
use hiirs_study::{Index, StudyError};

use crate::chart::grouped_bars;
use crate::doc::{Block, Cell, Figure, Section, Table};
use crate::format::number as num;

use super::verdict_row;

/// The section, or `None` when the run has no physical checks.
pub fn section(r: &Results) -> Result<Option<Section>, StudyError> {
    let Some(p) = &r.physical else {
        return Ok(None);
    };
    let mut blocks = vec![Block::Paragraph(
        "The linear pressure margin of a design is its system pressure less three RMS pressure fluctuations of its worst chamber (docs/nonlinear.md: every design with a positive margin cavitated less than 1 % of the time in the nonlinear model). The optima are then simulated by the nonlinear model on seeded roads.".into(),
    )];
    blocks.push(Block::Table(margin_table(p)));
    blocks.push(Block::Paragraph(front_text(p)));
    if !p.nonlinear.is_empty() {
        blocks.push(Block::Table(nonlinear_table(&p.nonlinear)));
        blocks.push(Block::Figure(nonlinear_figure(&p.nonlinear)?));
    }
    blocks.push(Block::Paragraph(BAR_TEXT.into()));
    blocks.push(Block::Table(bar_table(&p.anti_roll_bar)));
    blocks.push(Block::Table(claims_table(r)));
    Ok(Some(Section {
        id: "physical".into(),
        title: "Physical validity: pressure margin and the nonlinear judge".into(),
        blocks,
    }))
}

fn margin_table(p: &PhysicalChecks) -> Table {
    let mut t = Table::new(
        "pressure-margins",
        "Pressure margin of the HIIRS designs (system pressure − 3σ of the worst chamber); ⚠: below the bound of the constrained front",
        &["design", "R (Ω)", "D_c (m)", "q_m (m³/rev)", "margin (MPa)"],
    );
    for m in &p.margins {
        let value = num(m.margin / 1e6);
        let margin = if m.margin >= p.margin_bound {
            Cell::new(value)
        } else {
            Cell::flagged(format!("{value} ⚠"))
        };
        let mut row: Vec<Cell> = vec![Cell::new(m.label.clone())];
        row.extend(m.parameters.iter().map(|v| Cell::new(num(*v))));
        row.push(margin);
        t.rows.push(row);
    }
    t
}

fn front_text(p: &PhysicalChecks) -> String {
    let mut text = format!(
        "Constrained to a pressure margin ≥ {} MPa, NSGA-II (same budget and seed) finds {} designs ({} keep the bound), normalised hypervolume {} against {} unconstrained.",
        num(p.margin_bound / 1e6),
        p.constrained_size,
        p.constrained_feasible,
        num(p.constrained_hypervolume),
        num(p.hypervolume)
    );
    for (k, (params, v)) in p.constrained_extremes.iter().enumerate() {
        text.push_str(&format!(
            " X{}: R {}, D_c {}, q_m {} → J1 {}, J2 {} N, J3 {} W, margin {} MPa.",
            k + 1,
            num(params[0]),
            num(params[1]),
            num(params[2]),
            num(v[0]),
            num(v[1]),
            num(v[2]),
            num(v[3] / 1e6)
        ));
    }
    text
}

fn nonlinear_table(judged: &[Judged]) -> Table {
    let mut t = Table::new(
        "nonlinear-optima",
        "The optima simulated by the nonlinear model (mean ± 95 % interval over the seeds) beside the linear model",
        &["design", "J1 linear", "J1 nonlinear", "J2 linear (N)", "J2 nonlinear (N)", "J3 linear (W)", "J3 nonlinear (W)"],
    );
    for j in judged {
        let c = &j.comparison;
        let pm = |m: f64, ci: f64| format!("{} ± {}", num(m), num(ci));
        t.rows.push(vec![
            Cell::new(j.label.clone()),
            Cell::new(num(c.linear.ride_comfort)),
            Cell::new(pm(c.nonlinear.ride_comfort, c.ci.ride_comfort)),
            Cell::new(num(c.linear.road_holding)),
            Cell::new(pm(c.nonlinear.road_holding, c.ci.road_holding)),
            Cell::new(num(c.linear.harvested_power)),
            Cell::new(pm(c.nonlinear.harvested_power, c.ci.harvested_power)),
        ]);
    }
    t
}

fn nonlinear_figure(judged: &[Judged]) -> Result<Figure, StudyError> {
    let names: Vec<String> = judged.iter().map(|j| j.label.clone()).collect();
    let linear: Vec<f64> = judged
        .iter()
        .map(|j| j.comparison.linear.ride_comfort)
        .collect();
    let nonlinear: Vec<f64> = judged
        .iter()
        .map(|j| j.comparison.nonlinear.ride_comfort)
        .collect();
    let svg = grouped_bars(
        "Ride comfort J1 of the optima: linear and nonlinear model",
        &names,
        &[("linear".into(), linear), ("nonlinear".into(), nonlinear)],
        "J1, m/s²",
    )?;
    Ok(Figure {
        id: "fig-nonlinear-optima".into(),
        caption: "J1 of every optimum by the linear (frequency-domain) and the nonlinear (time-domain) model.".into(),
        svg,
    })
}

/// What the bar table compares (docs/nonlinear.md, "The anti-roll bar's geometry").
const BAR_TEXT: &str = "Eq. 14 as printed twists the anti-roll bar by (y_wl − y_wr)/l_a − θ, so a rigid roll of the whole car, which deflects no spring, twists it: the printed bar acts partly as a roll spring to the ground. A physical bar, mounted on the body, twists by the difference of the two strut deflections (anti_roll_bar.geometry = \"physical\"). Below, the ARB's optima with each bar, found by the same GA and polish with the same budget and seed, beside the TS's ride-comfort optimum.";

fn bar_table(b: &BarGeometries) -> Table {
    let mut t = Table::new(
        "arb-geometry",
        "ARB: the paper's bar and a physical bar (optima of C_e and k_a; the TS's ride-comfort optimum for reference)",
        &["design", "bar", "minimised", "C_e (N·s/m)", "k_a (N·m/rad)", "J1 (m/s²)", "roll RMS (rad/s²)"],
    );
    for o in b.ride_comfort.iter().chain(&b.roll_acceleration) {
        t.rows.push(bar_row(o));
    }
    t.row(vec![
        "TS (J1)".into(),
        "none".into(),
        "J1".into(),
        num(b.ts_damping),
        "–".into(),
        num(b.ts_ride_comfort),
        num(b.ts_roll_acceleration),
    ]);
    t
}

fn bar_row(o: &BarOptimum) -> Vec<Cell> {
    let bar = match o.geometry {
        BarGeometry::Paper => "paper's (Eq. 14)",
        BarGeometry::Physical => "physical",
    };
    [
        o.label.clone(),
        bar.into(),
        match o.objective {
            Index::RideComfort => "J1".into(),
            _ => "roll acceleration".into(),
        },
        num(o.damping),
        num(o.stiffness),
        num(o.ride_comfort),
        num(o.roll_acceleration),
    ]
    .into_iter()
    .map(Cell::new)
    .collect()
}

fn claims_table(r: &Results) -> Table {
    let mut t = Table::new(
        "claims-physical",
        "The paper's ranking and our recommendations, judged against physics",
        &["claim", "ours", "verdict"],
    );
    for c in physical_claims(r) {
        t.rows.push(verdict_row(&c));
    }
    t
}
