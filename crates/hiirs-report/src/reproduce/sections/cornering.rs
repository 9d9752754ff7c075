//! The section "The optima in a corner": the ride-comfort optima of TS, ARB (both bar
//! geometries) and HIIRS in the ISO 7401 step steer by the linear and the nonlinear model,
//! and the HIIRS ride-comfort optimum held to the ARB's roll gradient (docs/model.md §11).

use hiirs_study::reproduce::cornering::{CorneringComparison, CorneringRow};
use hiirs_study::reproduce::Results;
use hiirs_study::simulate::CorneringSummary;

use crate::doc::{Block, Cell, Section, Table};
use crate::format::number as num;

use super::para;

/// The section, or `None` when the run did not compute it.
pub fn section(r: &Results) -> Option<Section> {
    let c = r.cornering.as_ref()?;
    let mut blocks = vec![para(intro(r)), Block::Table(linear_table(c))];
    if c.rows.iter().any(|row| row.nonlinear.is_some()) {
        blocks.push(Block::Table(nonlinear_table(c)));
    }
    blocks.push(para(verdict(c)));
    Some(Section {
        id: "cornering".into(),
        title: "The optima in a corner".into(),
        blocks,
    })
}

fn intro(r: &Results) -> String {
    let v = &r.config.vehicle;
    let k = &r.config.cornering;
    format!(
        "The road indices judge roll only by its acceleration. Here the ride-comfort optima meet a steady corner and a steering step (docs/model.md §11): the roll gradient, the steady roll angle per lateral acceleration, and the step steer of ISO 7401, a lateral acceleration of {} m/s² reached in {} s and held for {} s on a flat road. The sprung mass's centre of gravity sits {} m above the roll axis, which is {} m above the ground (both assumed). The linear model's figures come from its static solve and its frequency response; the nonlinear model's from a simulated step, its roll gradients from steps to 0.3 g and 0.6 g held until the roll settles. The last row is the HIIRS's ride-comfort optimum found again with its roll gradient held to the ARB optimum's (the paper's bar), by the same GA and polish.",
        num(k.lateral_acceleration),
        num(k.rise_time),
        num(k.duration),
        num(v.cg_height_above_roll_axis),
        num(v.roll_centre_height),
    )
}

fn linear_table(c: &CorneringComparison) -> Table {
    let mut t = Table::new(
        "cornering-linear",
        "The optima in the step steer, linear model: J1 on the road, the roll gradient, the step's steady and peak roll, its overshoot and 5 % settling time, the peak roll rate, the steady load transfer over the static wheel load, and the sine steer's largest roll gain",
        &[
            "design",
            "J1 (m/s²)",
            "roll gradient (deg/g)",
            "steady roll (deg)",
            "peak roll (deg)",
            "overshoot",
            "settling (s)",
            "peak roll rate (deg/s)",
            "load transfer ratio",
            "sine peak (deg/g at Hz)",
        ],
    );
    for row in &c.rows {
        let l = &row.linear;
        t.row(vec![
            row.label.clone(),
            num(row.ride_comfort),
            num(l.roll_gradient),
            num(l.step.steady_roll),
            num(l.step.peak_roll),
            crate::format::percent(l.step.overshoot),
            num(l.step.settling_time),
            num(l.step.peak_roll_rate),
            num(l.step.load_transfer_ratio),
            format!(
                "{} at {}",
                num(l.sine_peak_gain),
                num(l.sine_peak_frequency)
            ),
        ]);
    }
    t
}

fn nonlinear_table(c: &CorneringComparison) -> Table {
    let mut t = Table::new(
        "cornering-nonlinear",
        "The optima in the step steer, nonlinear model (check valves, accumulators' gas law, shared motor): the roll gradients at 0.3 g and 0.6 g (– where the roll did not settle), the step's steady and peak roll, overshoot and settling time",
        &[
            "design",
            "roll gradient 0.3 g (deg/g)",
            "roll gradient 0.6 g (deg/g)",
            "steady roll (deg)",
            "peak roll (deg)",
            "overshoot",
            "settling (s)",
        ],
    );
    for row in &c.rows {
        let mut cells = vec![Cell::new(row.label.clone())];
        match &row.nonlinear {
            Some(Ok(n)) => cells.extend(nonlinear_cells(n)),
            Some(Err(e)) => {
                cells.push(Cell::flagged(format!("failed: {e}")));
                cells.extend((0..5).map(|_| Cell::new("–")));
            }
            None => cells.extend((0..6).map(|_| Cell::new("–"))),
        }
        t.rows.push(cells);
    }
    t
}

fn nonlinear_cells(n: &CorneringSummary) -> Vec<Cell> {
    let gradient = |g: Option<f64>| Cell::new(g.map_or_else(|| "–".into(), num));
    let s = &n.step_steer.indices;
    let settling = if n.step_steer.settled {
        num(s.settling_time)
    } else {
        "not settled".into()
    };
    vec![
        gradient(n.roll_gradient_0_3g),
        gradient(n.roll_gradient_0_6g),
        Cell::new(num(s.steady_roll)),
        Cell::new(num(s.peak_roll)),
        Cell::new(crate::format::percent(s.overshoot)),
        Cell::new(settling),
    ]
}

fn verdict(c: &CorneringComparison) -> String {
    let find = |k: usize| c.rows.get(k);
    let (Some(free), Some(held)) = (find(3), find(4)) else {
        return String::new();
    };
    let cost = held.ride_comfort / free.ride_comfort - 1.0;
    let feasible = if c.held_feasible {
        format!("meets it at {} deg/g", num(held.linear.roll_gradient))
    } else {
        format!(
            "does not meet it: the least roll gradient the search found is {} deg/g",
            num(held.linear.roll_gradient)
        )
    };
    format!(
        "Held to the ARB optimum's roll gradient, {} deg/g, the HIIRS's ride-comfort optimum {feasible}, at a J1 of {} m/s² against {} m/s² free ({}). {}",
        num(c.bound),
        num(held.ride_comfort),
        num(free.ride_comfort),
        crate::format::percent(cost),
        hiirs_roll_note(free),
    )
}

/// What holds the HIIRS in roll, as the two models see it.
fn hiirs_roll_note(free: &CorneringRow) -> String {
    format!(
        "The HIIRS's free optimum rolls {} deg/g by the linear model: each side's circuit adds only the gas behind its rod volume to the springs' roll stiffness, and the interconnection through the shared manifolds holds no steady roll moment except what the check valves' cracking pressure keeps (docs/nonlinear.md, \"Cornering\"), so its roll in a corner is the springs' unless a bar or a stiffer spring is added.",
        num(free.linear.roll_gradient)
    )
}
