//! Prints the linear and the equivalent-linear indices of a few HIIRS designs.
use hiirs_model::{CircuitParams, HalfCar, HiirsParams, Suspension, VehicleParams};
use hiirs_spectra::{Band, Evaluator, RoadParams};

fn main() {
    let ev = Evaluator::new(RoadParams::default(), Band::default(), 1e-4).unwrap();
    let v = VehicleParams::default();
    let h = HiirsParams::default();
    let lin = ev
        .evaluate(&HalfCar::new(v, Suspension::Hiirs(h)).unwrap())
        .unwrap();
    println!(
        "linear     J1 {:.4} J2 {:.1} J3 {:.1} b {:.4} r {:.4} evals {}",
        lin.ride_comfort,
        lin.road_holding,
        lin.harvested_power,
        lin.bounce_acceleration,
        lin.roll_acceleration,
        lin.evaluations
    );
    for shared in [true, false] {
        for pc in [3e4, 0.0] {
            let c = CircuitParams {
                shared_motor: shared,
                cracking_pressure: pc,
                ..CircuitParams::default()
            };
            let t = std::time::Instant::now();
            let e = ev.evaluate_equivalent(&v, &h, &c).unwrap();
            let i = e.indices;
            println!("equiv shared={shared} pc={pc}: J1 {:.4} J2 {:.1} J3 {:.1} b {:.4} r {:.4} it {} evals {} {:?} op {:?} stats {:?}", i.ride_comfort, i.road_holding, i.harvested_power, i.bounce_acceleration, i.roll_acceleration, e.iterations, i.evaluations, t.elapsed(), e.operating_point, e.statistics);
        }
    }
}
