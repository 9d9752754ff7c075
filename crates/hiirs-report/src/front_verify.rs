//! The rendering of a front verified nonlinearly (`hiirs pareto --verify nonlinear`): the
//! front as the nonlinear model sees it beside the frequency-domain model, the two
//! hypervolumes, and the nonlinear columns of `front.csv`.

use hiirs_sim::compare::Figures;
use hiirs_study::front_verify::{FrontVerification, VerifiedDesign};

use crate::format::{data_number, table_value};
use crate::table::text_table;

/// The figures of the table and of `front.csv`: (column name, value).
fn named(f: &Figures) -> [(&'static str, f64); 5] {
    [
        ("ride_comfort", f.ride_comfort),
        ("road_holding", f.road_holding),
        ("harvested_power", f.harvested_power),
        ("bounce_acceleration", f.bounce_acceleration),
        ("roll_acceleration", f.roll_acceleration),
    ]
}

fn yes_no(d: &VerifiedDesign) -> String {
    match (&d.nonlinear, d.non_dominated) {
        (None, _) => "failed".into(),
        (Some(_), true) => "yes".into(),
        (Some(_), false) => "no".into(),
    }
}

/// The text of `hiirs pareto --verify nonlinear`: per front design, J1, J2, J3 of the
/// frequency-domain model beside the nonlinear mean ± the half-width of its 95 % interval,
/// whether it stays non-dominated under the nonlinear means, and the two hypervolumes.
pub fn render_verification(v: &FrontVerification) -> String {
    let mut out = format!(
        "the front as the nonlinear model sees it ({} seeded roads from seed {}, {} s each \
         after {} s of warm-up; mean ± half-width of the {:.0} % interval):\n",
        v.seeds,
        v.seed_first,
        data_number(v.duration),
        data_number(v.warmup),
        100.0 * v.confidence
    );
    let header = [
        "design",
        "J1 model",
        "J1 nonlinear",
        "J2 model",
        "J2 nonlinear",
        "J3 model",
        "J3 nonlinear",
        "non-dominated",
    ];
    let rows: Vec<Vec<String>> = (v.designs.iter().enumerate())
        .map(|(i, d)| {
            let mut row = vec![(i + 1).to_string()];
            for k in 0..3 {
                row.push(table_value(named(&d.model)[k].1));
                row.push(match &d.nonlinear {
                    Some(n) => format!(
                        "{} ± {}",
                        table_value(named(&n.mean)[k].1),
                        table_value(named(&n.half_width)[k].1)
                    ),
                    None => "failed".into(),
                });
            }
            row.push(yes_no(d));
            row
        })
        .collect();
    out.push_str(&text_table(&header, &rows));
    let kept = v.designs.iter().filter(|d| d.non_dominated).count();
    out.push_str(&format!(
        "non-dominated under the nonlinear means: {kept} of {} designs\n\
         normalised hypervolume: {:.4} frequency-domain model, {:.4} nonlinear means (the same \
         bounds)\n",
        v.designs.len(),
        v.hypervolume.model,
        v.hypervolume.nonlinear
    ));
    for (i, d) in v.designs.iter().enumerate() {
        if let Some(reason) = &d.failure {
            out.push_str(&format!(
                "design {}: the nonlinear simulation failed: {reason}\n",
                i + 1
            ));
        }
    }
    out
}

/// The nonlinear columns `front.csv` gains when the front is verified:
/// `nonlinear_<index>` and `nonlinear_<index>_half_width` for J1, J2, J3, bounce and roll,
/// and `nonlinear_non_dominated` (`true`, `false`, or `failed`, its numbers then empty).
pub fn csv_header() -> Vec<String> {
    let mut h = Vec::new();
    for (name, _) in named(&Figures::default()) {
        h.push(format!("nonlinear_{name}"));
        h.push(format!("nonlinear_{name}_half_width"));
    }
    h.push("nonlinear_non_dominated".into());
    h
}

/// The cells of [`csv_header`] for one design.
pub fn csv_cells(d: &VerifiedDesign) -> Vec<String> {
    let mut cells = Vec::new();
    match &d.nonlinear {
        Some(n) => {
            for ((_, mean), (_, half)) in named(&n.mean).into_iter().zip(named(&n.half_width)) {
                cells.push(data_number(mean));
                cells.push(data_number(half));
            }
            cells.push(d.non_dominated.to_string());
        }
        None => {
            cells.extend(std::iter::repeat_n(String::new(), 10));
            cells.push("failed".into());
        }
    }
    cells
}
