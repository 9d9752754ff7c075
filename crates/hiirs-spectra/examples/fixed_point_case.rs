//! The equivalent model's fixed point on held-out design 2 of the accuracy study (a nearly
//! locked motor of 5.8 cm³ on 0.6 Ω) and over small motors and loads of the Table 3 ranges.
//!
//! `cargo run --release -p hiirs-spectra --example fixed_point_case`
use hiirs_model::{CircuitParams, HiirsParams, VehicleParams};
use hiirs_spectra::{Band, Evaluator, RoadParams};

fn main() {
    let ev = Evaluator::new(RoadParams::default(), Band::default(), 1e-4).unwrap();
    let v = VehicleParams::default();
    let c = CircuitParams::default();
    let held_out_2 = HiirsParams {
        hp_precharge_pressure: 2392126.978623907,
        hp_precharge_volume: 0.00020596588833573297,
        lp_precharge_pressure: 1194310.191920298,
        lp_precharge_volume: 0.00010526196590680107,
        external_resistance: 0.5819784974833421,
        cylinder_bore: 0.016684744326747786,
        motor_displacement: 5.782770628661551e-6,
        pipe_diameter: 0.017407282633998118,
        system_pressure: 2879042.4709542575,
        ..HiirsParams::default()
    };
    let r = ev.evaluate_equivalent(&v, &held_out_2, &c);
    println!(
        "held-out 2: {:?}",
        r.map(|e| (e.indices.ride_comfort, e.iterations))
    );
    let (mut fails, mut worst) = (0, 0);
    for i in 0..200 {
        let u = i as f64 / 199.0;
        for r in [0.5, 2.0, 10.0, 50.0, 300.0] {
            let h = HiirsParams {
                motor_displacement: 5e-6 * 20f64.powf(u),
                external_resistance: r,
                ..HiirsParams::default()
            };
            match ev.evaluate_equivalent(&v, &h, &c) {
                Ok(e) => worst = worst.max(e.iterations),
                Err(_) => fails += 1,
            }
        }
    }
    println!(
        "q_m 5e-6 to 1e-4 m³/rev × R 0.5 to 300 Ω: {fails} of 1000 fail; most iterations {worst}"
    );
}
