//! The default HIIRS with its nonlinearities switched off one at a time: the nonlinear mean
//! over seeded roads against the linear and the equivalent-linear model.
//!
//! `cargo run --release -p hiirs-sim --example equivalent_variants -- [seeds] [seconds]`

use hiirs_model::{HalfCar, HiirsParams, Suspension, VehicleParams};
use hiirs_sim::{simulate, InputSpec, NonlinearParams, Scenario};
use hiirs_spectra::{Band, Evaluator, RoadParams};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seeds: u64 = args.first().map_or(4, |a| a.parse().unwrap());
    let seconds: f64 = args.get(1).map_or(30.0, |a| a.parse().unwrap());
    let ev = Evaluator::new(RoadParams::default(), Band::default(), 1e-4).unwrap();
    let v = VehicleParams::default();
    let base = HiirsParams::default();
    let high = HiirsParams {
        system_pressure: 1e7,
        hp_precharge_pressure: 6.7e6,
        lp_precharge_pressure: 6.7e6,
        ..base
    };
    let nl = NonlinearParams::default();
    let variants = [
        ("full", base, nl),
        (
            "no cracking",
            base,
            NonlinearParams {
                cracking_pressure: 0.0,
                ..nl
            },
        ),
        (
            "separate",
            base,
            NonlinearParams {
                shared_motor: 0.0,
                ..nl
            },
        ),
        (
            "separate, no cracking",
            base,
            NonlinearParams {
                shared_motor: 0.0,
                cracking_pressure: 0.0,
                ..nl
            },
        ),
        (
            "separate, no cracking, P 10 MPa",
            high,
            NonlinearParams {
                shared_motor: 0.0,
                cracking_pressure: 0.0,
                ..nl
            },
        ),
        (
            "shared, no cracking, P 10 MPa",
            high,
            NonlinearParams {
                cracking_pressure: 0.0,
                ..nl
            },
        ),
    ];
    println!("| variant | J1 nl / lin / eq | J2 nl / lin / eq | J3 nl / lin / eq | roll nl / lin / eq | it |");
    println!("|---|---|---|---|---|---|");
    for (name, h, nl) in variants {
        let mut sums = [0.0; 4];
        for seed in 0..seeds {
            let mut s = Scenario::new(v, Suspension::Hiirs(h), InputSpec::Road);
            s.seed = 2023 + seed;
            s.duration = seconds;
            s.nonlinear = nl;
            s.nonlinear.warmup = 4.0;
            let r = simulate(&s, None).unwrap().indices;
            for (acc, x) in sums.iter_mut().zip([
                r.ride_comfort,
                r.road_holding,
                r.harvested_power,
                r.roll_acceleration,
            ]) {
                *acc += x / seeds as f64;
            }
        }
        let lin = ev
            .evaluate(&HalfCar::new(v, Suspension::Hiirs(h)).unwrap())
            .unwrap();
        let e = ev.evaluate_equivalent(&v, &h, &nl.circuit()).unwrap();
        let q = e.indices;
        println!(
            "| {name} | {:.3} / {:.3} / {:.3} | {:.0} / {:.0} / {:.0} | {:.1} / {:.1} / {:.1} | {:.3} / {:.3} / {:.3} | {} |",
            sums[0], lin.ride_comfort, q.ride_comfort, sums[1], lin.road_holding, q.road_holding,
            sums[2], lin.harvested_power, q.harvested_power, sums[3], lin.roll_acceleration, q.roll_acceleration, e.iterations
        );
    }
}
