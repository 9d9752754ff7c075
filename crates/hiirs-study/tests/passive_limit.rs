//! The passive limit of issue 16: the TS as its one-damper case, passivity and energy bounds
//! of the front, convergence in the number of Maxwell branches, the HIIRS inside the modal
//! limit, and the paper's HIIRS points against it.

use std::sync::OnceLock;

use hiirs_config::Config;
use hiirs_model::{PassiveFamily, PassiveNetwork, PassiveStrut, Suspension, SuspensionKind};
use hiirs_spectra::Indices;
use hiirs_study::passive_limit::{
    self, CapPoint, FrontPoint, LimitPosition, PassiveLimit, PassiveLimitSettings,
    PAPER_TABLE5_ROAD_HOLDING,
};
use hiirs_study::{Silent, StudyError};
use rand::{Rng, SeedableRng};

/// The limits are costly: each (family, branches) is computed once per test binary.
fn limit(family: PassiveFamily, branches: usize) -> &'static PassiveLimit {
    static CACHE: [[OnceLock<PassiveLimit>; 3]; 2] = [
        [OnceLock::new(), OnceLock::new(), OnceLock::new()],
        [OnceLock::new(), OnceLock::new(), OnceLock::new()],
    ];
    let f = usize::from(family == PassiveFamily::Modal);
    CACHE[f][branches - 1].get_or_init(|| {
        let settings = PassiveLimitSettings {
            family,
            branches,
            ..PassiveLimitSettings::default()
        };
        passive_limit::run(&Config::default(), &settings, &Silent).unwrap()
    })
}

fn best_at_table5(limit: &PassiveLimit) -> f64 {
    limit.ride_comfort_limit(PAPER_TABLE5_ROAD_HOLDING).unwrap()
}

fn ts(config: &Config, damping: f64) -> Indices {
    let mut c = config.clone();
    c.traditional.damping = damping;
    c.evaluator()
        .unwrap()
        .evaluate(&c.half_car(SuspensionKind::Ts).unwrap())
        .unwrap()
}

/// TS is the special case "one damper": at every TS's road holding the per-side limit is at
/// least as good, and a network reduced to the damper evaluates as the TS to 1e-9.
#[test]
fn the_traditional_suspension_is_the_one_damper_case() {
    let config = Config::default();
    let evaluator = config.evaluator().unwrap();
    let limit = limit(PassiveFamily::PerSide, 2);
    let mut damping = 500.0;
    while damping <= 20_000.0 {
        let t = ts(&config, damping);
        let network = PassiveStrut::per_side(PassiveNetwork::damper(damping));
        let p = evaluator
            .evaluate_passive(&config.vehicle, &network)
            .unwrap();
        assert!((p.ride_comfort - t.ride_comfort).abs() <= 1e-9 * t.ride_comfort);
        assert!((p.road_holding - t.road_holding).abs() <= 1e-9 * t.road_holding);
        let bound = limit.ride_comfort_limit(t.road_holding).unwrap_or_else(|| {
            panic!(
                "C_e {damping}: J2 {} below the limit's reach",
                t.road_holding
            )
        });
        assert!(
            bound <= t.ride_comfort,
            "C_e {damping}: limit J1 {bound} above the TS's {} at J2 {}",
            t.ride_comfort,
            t.road_holding
        );
        damping *= 1.25;
    }
}

/// Every network on the front is passive over the band, nothing is harvested, the struts
/// dissipate a positive power, and re-evaluating a network gives its recorded indices.
#[test]
fn every_front_network_is_passive_and_obeys_the_energy_bounds() {
    let config = Config::default();
    let evaluator = config.evaluator().unwrap();
    for limit in [
        limit(PassiveFamily::PerSide, 2),
        limit(PassiveFamily::Modal, 2),
    ] {
        assert!(limit.front.len() >= 50, "{} networks", limit.front.len());
        for w in limit.front.windows(2) {
            assert!(w[0].indices.road_holding < w[1].indices.road_holding);
            assert!(w[0].indices.ride_comfort > w[1].indices.ride_comfort);
        }
        for p in &limit.front {
            assert_eq!(p.network.family, limit.family);
            assert!(p.network.check_passive(0.01, 1000.0, 2000).unwrap() >= 0.0);
            let i = &p.indices;
            assert_eq!(i.harvested_power, 0.0);
            assert!(i.harvested_power < i.strut_dissipated_power);
            let again = evaluator
                .evaluate_passive(&config.vehicle, &p.network)
                .unwrap();
            assert_eq!(&again, i);
        }
    }
}

/// Going from 1 to 2 to 3 Maxwell branches changes the best J1 at J2 ≤ 2935.3 N by < 1 %
/// between 2 and 3 (the measurement: ≈ 1.08 per side, ≈ 1.00 modal; least J2 ≈ 2433 N).
#[test]
fn the_limit_converges_in_the_number_of_maxwell_branches() {
    for family in [PassiveFamily::PerSide, PassiveFamily::Modal] {
        let best: Vec<f64> = (1..=3).map(|n| best_at_table5(limit(family, n))).collect();
        let least: Vec<f64> = (1..=3)
            .map(|n| limit(family, n).least_road_holding)
            .collect();
        eprintln!(
            "{}: best J1 at J2 <= {PAPER_TABLE5_ROAD_HOLDING} N for 1, 2, 3 branches: {best:?}; \
             least J2: {least:?}",
            family.name()
        );
        let change = (best[2] - best[1]).abs() / best[1];
        assert!(change < 0.01, "{}: {change}", family.name());
        for l in &least {
            assert!((l - least[1]).abs() / least[1] < 0.01);
        }
    }
    // Any symmetric interconnection contains the per-side struts.
    let per_side = best_at_table5(limit(PassiveFamily::PerSide, 2));
    let modal = best_at_table5(limit(PassiveFamily::Modal, 2));
    assert!(modal <= per_side, "modal {modal} vs per side {per_side}");
}

fn hiirs(config: &Config, r: f64, bore: f64, q: f64) -> Indices {
    let mut c = config.clone();
    c.hiirs.external_resistance = r;
    c.hiirs.cylinder_bore = bore;
    c.hiirs.motor_displacement = q;
    let car = c.half_car(SuspensionKind::Hiirs).unwrap();
    assert!(matches!(car.suspension(), Suspension::Hiirs(_)));
    c.evaluator().unwrap().evaluate(&car).unwrap()
}

/// The HIIRS is a passive symmetric interconnection: its designs (defaults, the paper's
/// optimised parameters run through our model, and random designs over the Table 3 ranges)
/// lie inside the modal limit.
#[test]
fn hiirs_designs_lie_inside_the_modal_limit() {
    let config = Config::default();
    let limit = limit(PassiveFamily::Modal, 2);
    let mut designs = vec![
        (10.0, 0.05, 2e-5),
        (203.0, 0.036, 7.3e-5),
        (162.0, 0.043, 9.2e-6),
        (4.5208, 0.039, 1e-4),
        (3.86, 0.0412, 1e-4),
        (5.1703, 0.0388, 2.73e-5),
    ];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(16);
    for _ in 0..8 {
        designs.push((
            0.5 * 600f64.powf(rng.random::<f64>()),
            rng.random_range(0.01..0.07),
            5e-6 * 20f64.powf(rng.random::<f64>()),
        ));
    }
    for (r, bore, q) in designs {
        let i = hiirs(&config, r, bore, q);
        let place = limit.place(i.ride_comfort, i.road_holding);
        eprintln!(
            "HIIRS R {r:.4} D_c {bore:.4} q_m {q:.3e}: J1 {:.4} J2 {:.1} limit {:?} distance {:?}",
            i.ride_comfort, i.road_holding, place.limit_ride_comfort, place.distance
        );
        assert_eq!(place.position, LimitPosition::Within, "{place:?}");
        assert!(place.distance.unwrap() >= 0.0);
    }
}

/// The paper's HIIRS points (Table 5 J1 0.7938 at J2 2935.3; Table 6 J2 2172.2; Table 8
/// X1–X3) against the limits: the ride-comfort optimum lies beyond both, the road-holding
/// optimum and X2 below the least J2 any network reaches.
#[test]
fn the_papers_hiirs_points_against_the_limit() {
    let points = [
        ("Table 5", 0.7938, 2935.3),
        ("Table 6", 1.2236, 2172.2),
        ("Table 8 X1", 0.8294, 2600.0),
        ("Table 8 X2", 0.95, 2353.7),
        ("Table 8 X3", 0.9494, 2393.6),
    ];
    for family in [PassiveFamily::PerSide, PassiveFamily::Modal] {
        let limit = limit(family, 2);
        for (name, j1, j2) in points {
            let p = limit.place(j1, j2);
            eprintln!(
                "{} limit, {name} (J1 {j1}, J2 {j2}): limit J1 {:?}, distance {:?}, beyond by \
                 {:?}, J2 beyond reach by {:.4}, {:?}",
                family.name(),
                p.limit_ride_comfort,
                p.distance,
                p.beyond_by,
                p.road_holding_beyond_by,
                p.position
            );
        }
        assert_eq!(limit.place(0.7938, 2935.3).position, LimitPosition::Beyond);
        let t6 = limit.place(1.2236, 2172.2);
        assert_eq!(t6.position, LimitPosition::OutOfReach);
        assert!(t6.road_holding_beyond_by > 0.0);
        assert_eq!(
            limit.place(0.95, 2353.7).position,
            LimitPosition::OutOfReach
        );
    }
}

fn point(j1: f64, j2: f64) -> FrontPoint {
    let mut indices = Config::default()
        .evaluator()
        .unwrap()
        .evaluate_passive(
            &Config::default().vehicle,
            &PassiveStrut::per_side(PassiveNetwork::damper(3000.0)),
        )
        .unwrap();
    indices.ride_comfort = j1;
    indices.road_holding = j2;
    FrontPoint {
        network: PassiveStrut::per_side(PassiveNetwork::damper(3000.0)),
        indices,
    }
}

/// The placement on a hand-made front: linear between networks, flat past the last, out of
/// reach below the first; the signs of the distances.
#[test]
fn placement_interpolates_the_front() {
    let limit = PassiveLimit {
        family: PassiveFamily::PerSide,
        branches: 1,
        front: vec![point(1.2, 2500.0), point(1.0, 3000.0), point(0.9, 4000.0)],
        best_ride_comfort_at: vec![CapPoint {
            road_holding_max: 3000.0,
            ride_comfort: Some(1.0),
        }],
        least_road_holding: 2500.0,
    };
    assert_eq!(limit.ride_comfort_limit(2400.0), None);
    assert!((limit.ride_comfort_limit(2750.0).unwrap() - 1.1).abs() < 1e-12);
    assert_eq!(limit.ride_comfort_limit(9000.0), Some(0.9));
    let inside = limit.place(1.21, 2750.0);
    assert_eq!(inside.position, LimitPosition::Within);
    assert!((inside.distance.unwrap() - 0.1).abs() < 1e-12);
    assert_eq!(inside.beyond_by, Some(0.0));
    let beyond = limit.place(0.8, 3000.0);
    assert_eq!(beyond.position, LimitPosition::Beyond);
    assert!((beyond.beyond_by.unwrap() - 0.25).abs() < 1e-12);
    let out = limit.place(1.0, 2000.0);
    assert_eq!(out.position, LimitPosition::OutOfReach);
    assert!((out.road_holding_beyond_by - 0.25).abs() < 1e-12);
}

/// The result serialises with the keys and reads back unchanged.
#[test]
fn the_limit_round_trips_through_json() {
    let limit = limit(PassiveFamily::Modal, 2);
    let text = serde_json::to_string(limit).unwrap();
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    for key in [
        "family",
        "branches",
        "front",
        "best_ride_comfort_at",
        "least_road_holding",
    ] {
        assert!(value.get(key).is_some(), "{key}");
    }
    assert_eq!(value["family"], "modal");
    let back: PassiveLimit = serde_json::from_str(&text).unwrap();
    assert_eq!(&back, limit);
    assert!(limit
        .best_ride_comfort_at
        .iter()
        .any(|c| c.road_holding_max == PAPER_TABLE5_ROAD_HOLDING));
}

#[test]
fn bad_settings_are_one_line_errors() {
    let config = Config::default();
    for (settings, key) in [
        (
            PassiveLimitSettings {
                branches: 0,
                ..PassiveLimitSettings::default()
            },
            "branches",
        ),
        (
            PassiveLimitSettings {
                branches: 4,
                ..PassiveLimitSettings::default()
            },
            "branches",
        ),
        (
            PassiveLimitSettings {
                population: 1,
                ..PassiveLimitSettings::default()
            },
            "population",
        ),
        (
            PassiveLimitSettings {
                road_holding_caps: Some(vec![f64::NAN]),
                ..PassiveLimitSettings::default()
            },
            "road_holding_caps",
        ),
    ] {
        let e = passive_limit::run(&config, &settings, &Silent).unwrap_err();
        assert!(matches!(e, StudyError::Input(_)), "{e}");
        assert!(e.is_input(), "{e}");
        let text = e.to_string();
        assert!(text.contains(key) && !text.contains('\n'), "{text}");
    }
}
