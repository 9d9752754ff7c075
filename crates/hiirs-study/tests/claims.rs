//! The verdicts on the paper's claims, on cases with known answers: a `--quick` run's
//! [`Results`] with the indices that decide each claim set by hand on either side of the
//! paper's statement, so that each verdict must come out one way and then the other.

use std::sync::OnceLock;

use hiirs_config::Config;
use hiirs_spectra::Indices;
use hiirs_study::reproduce::claims::{conclusions, Claim};
use hiirs_study::reproduce::{self, Budget, Results};
use hiirs_study::{DesignPoint, Silent};

/// One `--quick` run, shared: the cases below only change its indices.
fn base() -> &'static Results {
    static RUN: OnceLock<Results> = OnceLock::new();
    RUN.get_or_init(|| {
        reproduce::run(&Config::default(), &Budget::quick(), 2023, true, &Silent).unwrap()
    })
}

fn verdict(r: &Results, id: &str) -> bool {
    let all: Vec<Claim> = conclusions(r);
    all.iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| {
            panic!(
                "no claim {id} among {:?}",
                all.iter().map(|c| &c.id).collect::<Vec<_>>()
            )
        })
        .agrees
}

#[test]
fn the_optimum_claims_follow_the_optimised_indices() {
    let mut r = base().clone();
    let best_other = r
        .ride
        .ts
        .indices
        .ride_comfort
        .min(r.ride.arb.indices.ride_comfort);
    r.ride.hiirs.indices.ride_comfort = 0.9 * best_other;
    assert!(verdict(&r, "hiirs-best-ride-comfort"));
    r.ride.hiirs.indices.ride_comfort = best_other; // a tie is not "better"
    assert!(!verdict(&r, "hiirs-best-ride-comfort"));

    let best_other = r
        .road
        .ts
        .indices
        .road_holding
        .min(r.road.arb.indices.road_holding);
    r.road.hiirs.indices.road_holding = 0.9 * best_other;
    assert!(verdict(&r, "hiirs-best-road-holding"));
    // Better than the TS but not than the ARB.
    r.road.arb.indices.road_holding = 0.8 * r.road.ts.indices.road_holding;
    r.road.hiirs.indices.road_holding = 0.9 * r.road.ts.indices.road_holding;
    assert!(!verdict(&r, "hiirs-best-road-holding"));

    r.roll[0].indices.roll_acceleration = 0.5 * r.roll[1].indices.roll_acceleration;
    assert!(verdict(&r, "hiirs-roll-below-arb"));
    r.roll[0].indices.roll_acceleration = 2.0 * r.roll[1].indices.roll_acceleration;
    assert!(!verdict(&r, "hiirs-roll-below-arb"));
}

/// Damping below the initial c_e for comfort and above it for road holding confirms the
/// trade-off; one optimum on the wrong side refutes it.
#[test]
fn the_damping_trade_off_follows_the_optimised_dampings() {
    let mut r = base().clone();
    let c0 = 3800.0;
    assert_eq!(r.initial[0].value("traditional.damping"), c0);
    let set = |d: &mut hiirs_study::reproduce::EvaluatedDesign, c: f64| {
        let i = d
            .keys
            .iter()
            .position(|k| k == "traditional.damping")
            .unwrap();
        d.values[i] = c;
    };
    set(&mut r.ride.ts, 2400.0);
    set(&mut r.ride.arb, 2300.0);
    set(&mut r.road.ts, 8500.0);
    set(&mut r.road.arb, 9300.0);
    assert!(verdict(&r, "damping-trade-off"));
    set(&mut r.road.arb, 3000.0);
    assert!(!verdict(&r, "damping-trade-off"));
}

/// A front of five designs with chosen monotone relations: J1 up, J2 down (they conflict,
/// as in the paper); J3 (power) up with J1 (better comfort costs power: conflict, as in the
/// paper) and so down with J2 (better road holding with more power: no conflict, as in the
/// paper). Reversing J3 turns both J3 verdicts.
#[test]
fn the_front_claims_follow_the_rank_correlations() {
    let mut r = base().clone();
    let template = r.front.front[0].clone();
    let design = |j1: f64, j2: f64, j3: f64| DesignPoint {
        design: vec![
            ("hiirs.external_resistance".into(), 10.0),
            ("hiirs.cylinder_bore".into(), 0.04),
            ("hiirs.motor_displacement".into(), 2e-5),
        ],
        indices: Indices {
            ride_comfort: j1,
            road_holding: j2,
            harvested_power: j3,
            ..template.indices
        },
    };
    let ts_j1 = r.ride.ts.indices.ride_comfort;
    let ts_j2 = r.road.ts.indices.road_holding;
    let front = |power: [f64; 5]| -> Vec<DesignPoint> {
        (0..5)
            .map(|k| {
                let k = k as f64;
                design(
                    ts_j1 * (1.1 + 0.1 * k),
                    ts_j2 * (1.3 - 0.05 * k),
                    power[k as usize],
                )
            })
            .collect()
    };
    r.front.front = front([100.0, 150.0, 200.0, 250.0, 300.0]);
    r.front.extremes = [0, 4, 4];
    assert!(verdict(&r, "j1-j2-conflict"));
    assert!(verdict(&r, "j1-j3-conflict"));
    assert!(verdict(&r, "j2-j3-conflict"));
    // X1 → X2 → X3 must rise strictly: X2 = X3 does not.
    assert!(!verdict(&r, "power-rises-x1-x3"));
    r.front.extremes = [0, 2, 4];
    assert!(verdict(&r, "power-rises-x1-x3"));
    // No design beats the optimised TS in both J1 and J2 ...
    assert!(!verdict(&r, "front-beats-ts"));
    // ... until one does (and harvests energy).
    r.front.front[2].indices.ride_comfort = 0.99 * ts_j1;
    r.front.front[2].indices.road_holding = 0.99 * ts_j2;
    assert!(verdict(&r, "front-beats-ts"));
    r.front.front[2].indices.harvested_power = 0.0;
    assert!(!verdict(&r, "front-beats-ts"));

    r.front.front = front([300.0, 250.0, 200.0, 150.0, 100.0]);
    assert!(verdict(&r, "j1-j2-conflict"));
    assert!(!verdict(&r, "j1-j3-conflict"));
    assert!(!verdict(&r, "j2-j3-conflict"));
    assert!(!verdict(&r, "power-rises-x1-x3"));
    // J1 and J2 rising together do not conflict: the paper's claim is refuted.
    for (k, d) in r.front.front.iter_mut().enumerate() {
        d.indices.road_holding = ts_j2 * (1.0 + 0.1 * k as f64);
    }
    assert!(!verdict(&r, "j1-j2-conflict"));
}

/// The optima in a corner: the TS optimum's roll gradient is the hand formula's (each
/// side's spring and tire in series, `θ/a_y = M h/(K_φ − M g h)`, its damper irrelevant at
/// steady state), the nonlinear TS settles where the linear one does, and the held HIIRS
/// optimum's verdict follows its roll gradient against the bound.
#[test]
fn the_cornering_comparison_follows_the_roll_stiffness() {
    let r = base();
    let c = r.cornering.as_ref().expect("computed");
    assert_eq!(c.rows.len(), 5);
    let v = &r.config.vehicle;
    let side = |s: &hiirs_model::SideParams| {
        s.strut_distance.powi(2) * s.spring_stiffness * s.tire_stiffness
            / (s.spring_stiffness + s.tire_stiffness)
    };
    let k_phi = side(&v.left) + side(&v.right);
    let (m, h, g) = (v.sprung_mass, v.cg_height_above_roll_axis, 9.80665);
    let hand = (m * h / (k_phi - m * g * h) * g).to_degrees();
    let ts = &c.rows[0];
    assert!(
        (ts.linear.roll_gradient / hand - 1.0).abs() < 1e-9,
        "{ts:?}"
    );
    let nonlinear = ts.nonlinear.as_ref().expect("simulated").as_ref().unwrap();
    let steady = nonlinear.step_steer.indices.steady_roll;
    assert!(
        (steady / ts.linear.step.steady_roll - 1.0).abs() < 0.01,
        "{nonlinear:?}"
    );
    // The bars stiffen the roll: both ARB rows lie below the TS.
    assert!(c.rows[1].linear.roll_gradient < hand && c.rows[2].linear.roll_gradient < hand);
    assert_eq!(c.bound, c.rows[1].linear.roll_gradient);
    let held = &c.rows[4];
    assert_eq!(c.held_feasible, held.linear.roll_gradient <= c.bound);
}
