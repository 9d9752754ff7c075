//! What a periodic road's record measures of a car's stationary indices
//! (`hiirs_spectra::record`): the sums over the record's lines against the integrals.

use hiirs_model::{HalfCar, HiirsParams, Suspension, TraditionalParams, VehicleParams};
use hiirs_spectra::{Band, Evaluator, RoadParams};

fn evaluator() -> Evaluator {
    Evaluator::new(RoadParams::default(), Band::default(), 1e-6).unwrap()
}

fn traditional(damping: f64) -> HalfCar {
    let s = Suspension::Traditional(TraditionalParams { damping });
    HalfCar::new(VehicleParams::default(), s).unwrap()
}

/// The lines `k/T` inside the band: a 60 s record of the default band holds 4770.
#[test]
fn a_record_counts_the_lines_inside_the_band() {
    let r = evaluator()
        .record_resolution(&traditional(3800.0), 60.0)
        .unwrap();
    assert_eq!(r.lines, 80 * 60 - 30 + 1);
    assert_eq!(r.period, 60.0);
}

/// Well-damped cars (the paper's TS and HIIRS) are resolved by a minute of road.
#[test]
fn well_damped_cars_are_resolved_by_a_minute() {
    let e = evaluator();
    let hiirs = HalfCar::new(
        VehicleParams::default(),
        Suspension::Hiirs(HiirsParams::default()),
    );
    for car in [traditional(3800.0), hiirs.unwrap()] {
        let r = e.record_resolution(&car, 60.0).unwrap();
        assert!(r.worst() < 5e-3, "{r:?}");
    }
}

/// A nearly undamped body bounce (30 N·s/m): its peak, narrower than the lines' spacing, is
/// missed by a 60 s record and hit by a 66 s one; the sums converge to the integral as the
/// period grows, as a Riemann sum must.
#[test]
fn a_lightly_damped_mode_needs_a_long_record() {
    let (e, car) = (evaluator(), traditional(30.0));
    let at = |t: f64| e.record_resolution(&car, t).unwrap();
    assert!(at(60.0).bounce_acceleration < -0.2, "{:?}", at(60.0));
    assert!(at(66.0).bounce_acceleration > 0.2, "{:?}", at(66.0));
    let long = at(960.0);
    assert!(long.worst() < 2e-3, "{long:?}");
    // The roll and the tire loads are damped by the tire and the bar-free geometry alike:
    // the bounce is what the record misses.
    assert!(at(60.0).roll_acceleration.abs() < at(60.0).bounce_acceleration.abs());
}

/// A record too long to sum, or not a record, is refused by name before any work.
#[test]
fn impossible_records_are_refused() {
    let (e, car) = (evaluator(), traditional(3800.0));
    for t in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e9] {
        let err = e.record_resolution(&car, t).unwrap_err().to_string();
        assert!(err.contains("simulation.duration"), "{err}");
    }
}

/// A record that does not resolve its car names the shortest doubling that does; one that
/// does names none.
#[test]
fn an_unresolved_record_names_a_record_that_resolves() {
    let e = evaluator();
    let loose = e.record_resolution(&traditional(30.0), 60.0).unwrap();
    assert!(!loose.resolved());
    let t = loose.resolving_period.expect("a doubling resolves it");
    assert!(e
        .record_resolution(&traditional(30.0), t)
        .unwrap()
        .resolved());
    assert!(!e
        .record_resolution(&traditional(30.0), t / 2.0)
        .unwrap()
        .resolved());
    let damped = e.record_resolution(&traditional(3800.0), 60.0).unwrap();
    assert!(damped.resolved() && damped.resolving_period.is_none());
}
