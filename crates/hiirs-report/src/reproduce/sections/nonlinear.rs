//! The section "Linear versus nonlinear model": the linear indices of the initial designs
//! against the time-domain simulation (docs/model.md §5).

use hiirs_model::SuspensionKind;
use hiirs_study::reproduce::Results;

use super::{num, para};
use crate::doc::{Block, Cell, Section, Table};

/// The section.
pub(super) fn section(r: &Results) -> Section {
    let blocks = match &r.nonlinear {
        None => vec![para(
            "Skipped by this budget: the linear model's shared-motor simplification (docs/model.md §5) is not checked in this run.",
        )],
        Some(Err(e)) => vec![para(format!(
            "The time-domain simulation failed, so the linear model is not checked in this run: {e}"
        ))],
        Some(Ok(c)) => {
            let mut t = Table::new(
                "linear-vs-nonlinear",
                "The linear frequency-domain indices against the nonlinear time-domain model (initial designs), mean over the seeds with 95 % Student-t intervals",
                &["suspension", "index", "linear", "nonlinear mean ± 95 % CI", "relative gap", "linear within CI"],
            );
            let names = ["J1 ride comfort, m/s²", "J2 road holding, N", "J3 harvested power, W", "bounce acceleration RMS, m/s²", "roll acceleration RMS, rad/s²"];
            let mut gaps = Vec::new();
            for k in [&c.ts, &c.hiirs] {
                let arr = |f: &hiirs_sim::Figures| [f.ride_comfort, f.road_holding, f.harvested_power, f.bounce_acceleration, f.roll_acceleration];
                let (lin, nl, ci, gap) = (arr(&k.linear), arr(&k.nonlinear), arr(&k.ci), arr(&k.relative_gap));
                for j in 0..5 {
                    if k.suspension != SuspensionKind::Hiirs && j == 2 {
                        continue;
                    }
                    gaps.push((k.suspension.label(), names[j], gap[j], k.linear_within_ci[j]));
                    t.rows.push(vec![
                        Cell::new(k.suspension.label()),
                        Cell::new(names[j]),
                        Cell::new(num(lin[j])),
                        Cell::new(format!("{} ± {}", num(nl[j]), num(ci[j]))),
                        if gap[j].abs() > crate::doc::LARGE_DIFFERENCE {
                            Cell::flagged(format!("{} ⚠", crate::format::percent(gap[j])))
                        } else {
                            Cell::new(crate::format::percent(gap[j]))
                        },
                        Cell::new(if k.linear_within_ci[j] { "yes" } else { "no" }),
                    ]);
                }
            }
            let large: Vec<String> = gaps
                .iter()
                .filter(|g| g.2.abs() > crate::doc::LARGE_DIFFERENCE)
                .map(|g| format!("{} {} ({})", g.0, g.1, crate::format::percent(g.2)))
                .collect();
            vec![
                para(format!(
                    "The initial TS and HIIRS simulated in the time domain (crates/hiirs-sim: check-valve rectifiers, gas accumulators, one shared motor–generator) on {} seeded road realisations of {} s each (seeds {}–{}), against the linear model's indices. The linear model gives each side its own motor impedance (docs/model.md §5); the nonlinear model is the judge of that simplification. Worst energy-balance residual: TS {}, HIIRS {}.",
                    c.seeds.len(),
                    num(c.duration),
                    c.seeds.first().copied().unwrap_or(0),
                    c.seeds.last().copied().unwrap_or(0),
                    crate::format::percent(c.ts.worst_energy_residual),
                    crate::format::percent(c.hiirs.worst_energy_residual),
                )),
                Block::Table(t),
                para(if large.is_empty() {
                    "Every index of the linear model lies within 10 % of the nonlinear model's mean.".to_string()
                } else {
                    format!("Indices whose linear value differs from the nonlinear mean by more than 10 %: {}.", large.join("; "))
                }),
            ]
        }
    };
    Section {
        id: "nonlinear".into(),
        title: "Linear versus nonlinear model".into(),
        blocks,
    }
}
