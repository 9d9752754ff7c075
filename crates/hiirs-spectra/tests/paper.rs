//! The paper's traditional-suspension results (Tables 5 and 6) and docs/model.md §7's
//! reproduction targets.

mod reference;

use hiirs_model::{AntiRollBarParams, HalfCar, Suspension, TraditionalParams, VehicleParams};
use hiirs_spectra::{Band, Evaluator, Indices, RoadParams};

fn evaluate(s: Suspension) -> Indices {
    let e = Evaluator::new(RoadParams::default(), Band::default(), 1e-6).unwrap();
    e.evaluate(&HalfCar::new(VehicleParams::default(), s).unwrap())
        .unwrap()
}

fn ts(damping: f64) -> Indices {
    evaluate(Suspension::Traditional(TraditionalParams { damping }))
}

/// Golden-section search of a unimodal function on [lo, hi].
fn golden_min(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, tol: f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut fc, mut fd) = (f(c), f(d));
    while hi - lo > tol {
        if fc < fd {
            hi = d;
            d = c;
            fd = fc;
            c = hi - g * (hi - lo);
            fc = f(c);
        } else {
            lo = c;
            c = d;
            fc = fd;
            d = lo + g * (hi - lo);
            fd = f(d);
        }
    }
    0.5 * (lo + hi)
}

fn within(ours: f64, paper: f64, tolerance: f64) -> bool {
    ((ours - paper) / paper).abs() <= tolerance
}

#[test]
fn ts_ride_comfort_optimum_is_near_the_papers_2438() {
    let best = golden_min(|c| ts(c).ride_comfort, 1000.0, 10000.0, 0.5);
    assert!((2400.0..=2460.0).contains(&best), "J1-optimal C_e = {best}");
    // docs/model.md §7: 2428 N·s/m with J1 = 1.002.
    assert!((best - 2428.0).abs() < 10.0, "{best}");
    assert!((ts(best).ride_comfort - 1.002).abs() < 0.002);
}

#[test]
fn ts_road_holding_optimum_is_near_the_papers_8541() {
    let best = golden_min(|c| ts(c).road_holding, 1000.0, 10000.0, 1.0);
    // docs/model.md §7: minimal near 8320 (paper GA 8541); the minimum is flat.
    assert!((best - 8320.0).abs() < 150.0, "J2-optimal C_e = {best}");
}

#[test]
fn table_5_and_6_optimised_ts_and_arb_within_3_percent() {
    let t5 = ts(2438.0);
    assert!(
        within(t5.ride_comfort, 1.0254, 0.03),
        "TS J1 {}",
        t5.ride_comfort
    );
    assert!(
        within(t5.bounce_acceleration, 0.9567, 0.03),
        "TS bounce {}",
        t5.bounce_acceleration
    );
    assert!(
        within(t5.roll_acceleration, 0.5855, 0.03),
        "TS roll {}",
        t5.roll_acceleration
    );
    let t6 = ts(8541.0);
    assert!(
        within(t6.road_holding, 2696.9, 0.03),
        "TS J2 {}",
        t6.road_holding
    );
    assert!(
        (t6.road_holding - 2633.0).abs() < 2.0,
        "docs/model.md §7: 2633 N"
    );
    let arb = evaluate(Suspension::AntiRollBar(
        TraditionalParams { damping: 2282.3 },
        AntiRollBarParams {
            stiffness: 47441.0,
            mount_distance: 1.25,
            ..AntiRollBarParams::default()
        },
    ));
    assert!(
        within(arb.ride_comfort, 0.9781, 0.03),
        "ARB J1 {}",
        arb.ride_comfort
    );
    assert!(
        within(arb.bounce_acceleration, 0.9541, 0.03),
        "ARB bounce {}",
        arb.bounce_acceleration
    );
    // docs/model.md §1: with l_a = 1.25 m the roll RMS is 0.340 (paper 0.3416).
    assert!(
        (arb.roll_acceleration - 0.340).abs() < 0.001,
        "ARB roll {}",
        arb.roll_acceleration
    );
    // J1 itself, computed independently (the slow reference of `reference/mod.rs`: its own
    // 4×4 solve, road and weightings, trapezoid on a dense grid): the engine integrates to 1e-6.
    let band = Band::default();
    let r = reference::Reference::new(&RoadParams::default(), (band.f_min, band.f_max)).indices(
        &VehicleParams::default(),
        &Suspension::AntiRollBar(
            TraditionalParams { damping: 2282.3 },
            AntiRollBarParams {
                stiffness: 47441.0,
                mount_distance: 1.25,
                ..AntiRollBarParams::default()
            },
        ),
    );
    for (ours, independent) in [
        (arb.ride_comfort, r.ride_comfort),
        (arb.bounce_acceleration, r.bounce_acceleration),
        (arb.roll_acceleration, r.roll_acceleration),
    ] {
        assert!(within(ours, independent, 1e-5), "{ours} vs {independent}");
    }
}

/// docs/model.md §3: the tables' "bounce/roll acceleration RMS" are the weighted RMS values, so
/// each optimised column's total is `sqrt(b² + 0.63² r²)` of its two printed values — checked
/// on the paper's own numbers (Table 5), to their 4-decimal rounding. The "initial" column does
/// not follow (docs/model.md §7), which this reading must also show.
#[test]
fn table_5_totals_are_the_weighted_combination_of_the_printed_rms_values() {
    let total = |bounce: f64, roll: f64| (bounce * bounce + (0.63 * roll).powi(2)).sqrt();
    // (bounce, roll, printed total): HIIRS, TS, ARB optimised.
    for (b, r, j1) in [
        (0.7338, 0.4807, 0.7938),
        (0.9567, 0.5855, 1.0254),
        (0.9541, 0.3416, 0.9781),
    ] {
        assert!(
            (total(b, r) - j1).abs() < 1.5e-4,
            "{b}, {r}: {}",
            total(b, r)
        );
    }
    // Initial HIIRS column: 1.5155, 0.5762 would give 1.558, the paper prints 1.6628.
    assert!((total(1.5155, 0.5762) - 1.6628).abs() > 0.05);
}

/// docs/model.md §7: Table 5's "initial" TS column is inconsistent with the optimised ones; the
/// model gives J1 = 1.057 at 3800 N·s/m (the paper prints 1.6866).
#[test]
fn ts_initial_design_matches_model_md_not_the_printed_initial_column() {
    let i = ts(3800.0);
    assert!((i.ride_comfort - 1.057).abs() < 0.001, "{}", i.ride_comfort);
}
