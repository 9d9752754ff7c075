//! The nonlinear model's cornering figures at the defaults (docs/nonlinear.md, Cornering): the
//! ISO 7401 step steer and the roll gradients at 0.3 g and 0.6 g of TS, ARB (both bar
//! geometries) and HIIRS with one shared motor and with one motor per side.
//!
//! `cargo run --release -p hiirs-sim --example cornering_figures`

use hiirs_model::{
    AntiRollBarParams, BarGeometry, CorneringParams, HiirsParams, Suspension, TraditionalParams,
    VehicleParams,
};
use hiirs_sim::cornering::roll_gradients;
use hiirs_sim::{simulate, InputSpec, Scenario};

fn main() {
    let step = CorneringParams::default();
    let bar = |geometry| {
        Suspension::AntiRollBar(
            TraditionalParams::default(),
            AntiRollBarParams {
                geometry,
                ..AntiRollBarParams::default()
            },
        )
    };
    let cases = [
        (
            "TS",
            Suspension::Traditional(TraditionalParams::default()),
            1.0,
        ),
        ("ARB (paper bar)", bar(BarGeometry::Paper), 1.0),
        ("ARB (physical bar)", bar(BarGeometry::Physical), 1.0),
        (
            "HIIRS, shared motor",
            Suspension::Hiirs(HiirsParams::default()),
            1.0,
        ),
        (
            "HIIRS, motor per side",
            Suspension::Hiirs(HiirsParams::default()),
            0.0,
        ),
    ];
    println!("| suspension | steady roll, deg | peak roll, deg | overshoot | settling, s | peak roll rate, deg/s | peak ΔN, N | ΔN ratio | 0.3 g, deg/g | 0.6 g, deg/g |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (name, suspension, shared) in cases {
        let mut s = Scenario::new(
            VehicleParams::default(),
            suspension,
            InputSpec::Cornering(step),
        );
        s.duration = step.duration;
        s.nonlinear.shared_motor = shared;
        let t = std::time::Instant::now();
        let r = simulate(&s, None).expect("the step steer");
        let ix = r.step_steer.expect("step-steer figures").indices;
        let g = roll_gradients(&s, &step).expect("the roll gradients");
        let grad = |k: usize| {
            let flag = if g[k].settled { "" } else { " (unsettled)" };
            format!("{:.3}{flag}", g[k].gradient)
        };
        println!(
            "| {name} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2} | {:.0} | {:.3} | {} | {} |",
            ix.steady_roll,
            ix.peak_roll,
            ix.overshoot,
            ix.settling_time,
            ix.peak_roll_rate,
            ix.peak_load_transfer,
            ix.load_transfer_ratio,
            grad(0),
            grad(1),
        );
        eprintln!(
            "{name}: energy residual {:.1e}; gradients {g:?}; {:.1} s",
            r.energy.relative_residual,
            t.elapsed().as_secs_f64()
        );
    }
}
