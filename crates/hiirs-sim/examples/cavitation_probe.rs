//! The default HIIRS on the default road (seed 2023) with a given entrained-air fraction,
//! record length and system pressure: indices, per-chamber minimum pressure and cavitation
//! share, energy residual and integrator work (the table of the pure liquid against the
//! liquid with air in `docs/nonlinear.md`, "Cavitation and aeration").
//!
//! `cargo run --release -p hiirs-sim --example cavitation_probe -- AIR_FRACTION SECONDS [P]`
use hiirs_model::{HiirsParams, Suspension, VehicleParams};
use hiirs_sim::{simulate, InputSpec, Scenario};

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let (alpha, dur, pressure) = (args[0], args[1], *args.get(2).unwrap_or(&1.5e6));
    let h = HiirsParams {
        system_pressure: pressure,
        ..HiirsParams::default()
    };
    let mut s = Scenario::new(
        VehicleParams::default(),
        Suspension::Hiirs(h),
        InputSpec::Road,
    );
    s.seed = 2023;
    s.duration = dur;
    s.nonlinear.air_fraction = alpha;
    let t = std::time::Instant::now();
    let r = simulate(&s, None).unwrap();
    let i = r.indices;
    println!(
        "alpha {alpha} P {pressure}: J1 {:.4} J2 {:.1} J3 {:.2} min {:.0} chamber_min {:?} cav {:?} resid {:.2e} steps {} rhs {} time {:.2}s",
        i.ride_comfort, i.road_holding, i.harvested_power, i.min_pressure,
        i.chamber_min_pressure.map(|p| p.round()), i.cavitation_share, r.energy.relative_residual,
        r.stats.steps, r.stats.rhs_evaluations, t.elapsed().as_secs_f64()
    );
}
