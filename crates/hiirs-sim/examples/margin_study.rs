//! The linear pressure margin against the nonlinear model's cavitation, over designs spread
//! across the paper's Table 3 ranges (a Latin hypercube, uniform in the
//! pressures, log-uniform in the other ranges): for each
//! design the linear `σ` of the chamber pressures and the margin `P − 3σ`, and the share of
//! a simulated record (seeded class C road) each chamber spends below atmospheric pressure.
//!
//! `cargo run --release -p hiirs-sim --example margin_study -- [designs] [seconds] [seed]`
//! prints a Markdown table (used in `docs/nonlinear.md`).

use hiirs_model::{HalfCar, Suspension, VehicleParams};
use hiirs_sim::{simulate, InputSpec, Scenario};
use hiirs_spectra::{Band, Evaluator, RoadParams};

#[path = "table3/mod.rs"]
mod table3;
use table3::{design, unit_points};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().map_or(15, |a| a.parse().unwrap());
    let seconds: f64 = args.get(1).map_or(20.0, |a| a.parse().unwrap());
    let seed: u64 = args.get(2).map_or(13, |a| a.parse().unwrap());
    let points = unit_points(n, seed);
    let evaluator = Evaluator::new(RoadParams::default(), Band::default(), 1e-4).unwrap();
    println!("| # | P, MPa | D_c, mm | q_m, cm³ | R, Ω | d_p, mm | P_ph / P_pl, MPa | σ max (lin.), MPa | margin, MPa | cavitating (nonlin., worst chamber), % | min p (nonlin.), kPa | J1 lin / nonlin |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (k, u) in points.iter().enumerate() {
        let h = design(u);
        let car = HalfCar::new(VehicleParams::default(), Suspension::Hiirs(h)).unwrap();
        let lin = evaluator.evaluate(&car).unwrap();
        let sigma = lin.chamber_pressure_rms.iter().copied().fold(0.0, f64::max);
        let mut s = Scenario::new(
            VehicleParams::default(),
            Suspension::Hiirs(h),
            InputSpec::Road,
        );
        s.seed = 2023;
        s.duration = seconds;
        s.nonlinear.warmup = 4.0;
        let t = std::time::Instant::now();
        let cell = match simulate(&s, None) {
            Ok(r) => format!(
                "{:.2} | {:.1} | {:.3} / {:.3}",
                100.0
                    * r.indices
                        .cavitation_share
                        .iter()
                        .copied()
                        .fold(0.0, f64::max),
                r.indices
                    .chamber_min_pressure
                    .iter()
                    .copied()
                    .fold(f64::INFINITY, f64::min)
                    / 1e3,
                lin.ride_comfort,
                r.indices.ride_comfort
            ),
            Err(e) => format!("failed: {e} | – | {:.3} / –", lin.ride_comfort),
        };
        println!(
            "| {} | {:.3} | {:.1} | {:.2} | {:.1} | {:.1} | {:.2} / {:.2} | {:.3} | {:+.3} | {cell} |",
            k + 1,
            h.system_pressure / 1e6,
            h.cylinder_bore * 1e3,
            h.motor_displacement * 1e6,
            h.external_resistance,
            h.pipe_diameter * 1e3,
            h.hp_precharge_pressure / 1e6,
            h.lp_precharge_pressure / 1e6,
            sigma / 1e6,
            lin.pressure_margin / 1e6,
        );
        eprintln!(
            "design {} simulated in {:.1} s",
            k + 1,
            t.elapsed().as_secs_f64()
        );
    }
}
