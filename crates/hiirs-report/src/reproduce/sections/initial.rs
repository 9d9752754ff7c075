//! The section "Initial designs": the three suspensions at the config's values against the
//! "Initial" columns of Tables 5 and 6.

use hiirs_model::SuspensionKind;
use hiirs_study::paper;
use hiirs_study::reproduce::Results;

use super::optimum::{paper_ride, paper_road_holding};
use super::para;
use crate::doc::{Block, Section, Table};

/// The section.
pub(super) fn section(r: &Results) -> Section {
    let [p_r, p_dc, p_qm] = paper::INITIAL_HIIRS_PARAMS;
    let mut t = Table::new(
        "initial-designs",
        format!(
            "Initial designs (Table 5 and Table 6 \"Initial\" columns): TS and ARB at c_e = {} N·s/m, k_a = {:e} N·m/rad; HIIRS at R = {p_r} Ω, D_c = {p_dc} m, q_m = {p_qm:e} m³/rev",
            paper::INITIAL_DAMPING,
            paper::INITIAL_ARB_STIFFNESS,
        ),
        &["suspension", "quantity", "ours", "paper", "difference"],
    );
    for d in &r.initial {
        let (ride, j2) = (paper_ride(d.kind), paper_road_holding(d.kind));
        let k = d.kind.label();
        let i = &d.indices;
        t.compare(
            &[k, "bounce acceleration RMS, m/s²"],
            i.bounce_acceleration,
            Some(ride.bounce[0]),
        );
        t.compare(
            &[k, "roll acceleration RMS, rad/s²"],
            i.roll_acceleration,
            Some(ride.roll[0]),
        );
        t.compare(
            &[k, "J1 total weighted acceleration RMS, m/s²"],
            i.ride_comfort,
            Some(ride.j1[0]),
        );
        t.compare(
            &[k, "J2 tire dynamic load RMS, N"],
            i.road_holding,
            Some(j2[0]),
        );
        if d.kind == SuspensionKind::Hiirs {
            t.compare(&[k, "J3 harvested power, W"], i.harvested_power, None);
            t.compare(
                &[k, "J3 with separate motors, W"],
                i.harvested_power_separate,
                None,
            );
        }
    }
    Section {
        id: "initial".into(),
        title: "Initial designs".into(),
        blocks: vec![
            para("The three suspensions at the config's values. docs/model.md §7: Table 5's \"Initial\" column is inconsistent with its optimised columns (TS at 3800 N·s/m gives J1 ≈ 1.06, the paper prints 1.6866), so large differences in the J1 rows are expected."),
            Block::Table(t),
        ],
    }
}
