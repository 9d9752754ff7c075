//! Runs what `hiirs simulate --suspension hiirs|ts --duration 60` runs (class C road, 36 km/h,
//! 6 s warm-up, seed 2023) and prints the work counters, time, indices and energy residual.
//! `cargo run --release -p hiirs-sim --example road60 -- hiirs [seed] [key=value ...]`
//! (keys `rtol`, `eps`, `out`, `warmup`, `duration`, `bulk` (the HIIRS fluid's bulk modulus,
//! Pa), and `bump=<height, m>`: instead of the road, the criterion benchmark's single-side
//! bump of 1 m length over 2 s.)

use hiirs_model::{HiirsParams, Suspension, TraditionalParams, VehicleParams};
use hiirs_sim::{simulate, InputSpec, Scenario};
use hiirs_spectra::synthesis::Tracks;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let kind = args.first().map(String::as_str).unwrap_or("hiirs");
    let seed = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2023);
    let suspension = match kind {
        "ts" => Suspension::Traditional(TraditionalParams::default()),
        _ => Suspension::Hiirs(HiirsParams::default()),
    };
    let mut s = Scenario::new(VehicleParams::default(), suspension, InputSpec::Road);
    s.seed = seed;
    s.duration = 60.0;
    for kv in args.iter().skip(2) {
        let (k, v) = kv.split_once('=').expect("key=value");
        let v: f64 = v.parse().expect("number");
        match k {
            "rtol" => s.nonlinear.relative_tolerance = v,
            "eps" => s.nonlinear.valve_transition = v,
            "out" => s.nonlinear.output_rate = v,
            "warmup" => s.nonlinear.warmup = v,
            "duration" => s.duration = v,
            "bulk" => {
                if let Suspension::Hiirs(h) = &mut s.suspension {
                    h.bulk_modulus = v;
                }
            }
            "bump" => {
                s.input = InputSpec::Bump {
                    height: v,
                    length: 1.0,
                    tracks: Tracks::Left,
                };
                s.duration = 2.0;
            }
            _ => panic!("unknown key {k}"),
        }
    }
    let t0 = std::time::Instant::now();
    let r = simulate(&s, None).unwrap();
    let el = t0.elapsed().as_secs_f64();
    let i = r.indices;
    println!(
        "{kind} seed {seed}: {el:.3} s  {:?}\n  J1 {:.5} J2 {:.3} J3 {:.4} bounce {:.5} roll {:.5} energy {:.2e}",
        r.stats,
        i.ride_comfort,
        i.road_holding,
        i.harvested_power,
        i.bounce_acceleration,
        i.roll_acceleration,
        r.energy.relative_residual
    );
    // Every digit, to tell a bit-identical run from one whose last bits moved.
    println!(
        "  exact: J1 {:?} J2 {:?} J3 {:?} energy {:?}",
        i.ride_comfort, i.road_holding, i.harvested_power, r.energy.relative_residual
    );
}
