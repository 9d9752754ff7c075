//! The time-domain model measures what the record's lines predict (`hiirs_spectra::record`),
//! not the stationary integral, for a lightly damped car: a Monte Carlo over seeded roads.

use hiirs_model::{HalfCar, Suspension, TraditionalParams, VehicleParams};
use hiirs_sim::{compare_one, CompareOptions, NonlinearParams};
use hiirs_spectra::{Band, Evaluator, RoadParams};

/// A traditional car with 30 N·s/m dampers: its body bounce's half-power bandwidth is well
/// under the 1/60 Hz spacing of a minute's road lines, and the lines miss its peak. Over 32
/// seeds the time-domain mean square of the weighted bounce lies within three standard errors
/// of the lines' prediction and many standard errors from the stationary integral.
#[test]
fn a_minute_of_road_measures_the_lines_not_the_integral() {
    let suspension = Suspension::Traditional(TraditionalParams { damping: 30.0 });
    let (vehicle, road, band) = (
        VehicleParams::default(),
        RoadParams::default(),
        Band::default(),
    );
    let duration = 60.0;
    // The bounce's energy decays in about 12 s: a minute's warm-up leaves < 1 % of the start.
    let nonlinear = NonlinearParams {
        warmup: 60.0,
        ..NonlinearParams::default()
    };
    let options = CompareOptions {
        seeds: 32,
        first_seed: 500,
        duration,
        tolerance: 1e-6,
    };
    let c = compare_one(
        &vehicle,
        &suspension,
        &road,
        &band,
        &nonlinear,
        &options,
        None,
    )
    .unwrap();
    let evaluator = Evaluator::new(road, band, 1e-6).unwrap();
    let car = HalfCar::new(vehicle, suspension).unwrap();
    let resolution = evaluator.record_resolution(&car, duration).unwrap();
    let stationary = c.linear.bounce_acceleration.powi(2);
    let on_lines = stationary * (1.0 + resolution.bounce_acceleration).powi(2);
    let squares: Vec<f64> = c
        .per_seed
        .iter()
        .map(|f| f.bounce_acceleration.powi(2))
        .collect();
    let n = squares.len() as f64;
    let mean = squares.iter().sum::<f64>() / n;
    let se = (squares.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt();
    println!("mean square {mean:.3} ± {se:.3}: lines {on_lines:.3}, integral {stationary:.3}");
    assert!((mean - on_lines).abs() < 3.0 * se, "the lines' prediction");
    assert!(
        (mean - stationary).abs() > 4.0 * se,
        "the stationary integral"
    );
}
