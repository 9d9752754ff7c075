use hiirs_model::{CircuitParams, HiirsParams, VehicleParams};
use hiirs_spectra::{Band, Evaluator, RoadParams};
fn main() {
    let ev = Evaluator::new(RoadParams::default(), Band::default(), 1e-4).unwrap();
    let h = HiirsParams {
        hp_precharge_pressure: 1e5,
        hp_precharge_volume: 1e-4,
        lp_precharge_pressure: 1e5,
        lp_precharge_volume: 1e-4,
        external_resistance: 300.0,
        cylinder_bore: 0.01,
        motor_displacement: 5e-6,
        pipe_diameter: 0.03,
        system_pressure: 1e5,
        ..HiirsParams::default()
    };
    println!(
        "{:?}",
        ev.evaluate_equivalent(&VehicleParams::default(), &h, &CircuitParams::default())
            .map(|e| e.indices.ride_comfort)
    );
}
