//! docs/model.md §4 checks, symmetry, the two solver paths and the integration's convergence.

use std::f64::consts::PI;

use hiirs_model::{
    AntiRollBarParams, HalfCar, HiirsParams, SolverPath, Suspension, TraditionalParams,
    VehicleParams,
};
use hiirs_spectra::{Band, Evaluator, Indices, RoadParams};

fn evaluator(tolerance: f64) -> Evaluator {
    Evaluator::new(RoadParams::default(), Band::default(), tolerance).unwrap()
}

fn hiirs(r: f64, bore: f64, q: f64) -> HiirsParams {
    HiirsParams {
        external_resistance: r,
        cylinder_bore: bore,
        motor_displacement: q,
        ..HiirsParams::default()
    }
}

/// Designs spanning the paper's ranges: nominal, the optimised columns, and corners.
fn designs() -> Vec<Suspension> {
    let mut out = vec![
        Suspension::Traditional(TraditionalParams::default()),
        Suspension::Traditional(TraditionalParams { damping: 1000.0 }),
        Suspension::Traditional(TraditionalParams { damping: 10000.0 }),
        Suspension::AntiRollBar(TraditionalParams::default(), AntiRollBarParams::default()),
        Suspension::AntiRollBar(
            TraditionalParams { damping: 2282.3 },
            AntiRollBarParams {
                stiffness: 47441.0,
                mount_distance: 1.25,
                ..AntiRollBarParams::default()
            },
        ),
        Suspension::Hiirs(HiirsParams::default()),
        Suspension::Hiirs(hiirs(203.0, 0.036, 7.3e-5)),
        Suspension::Hiirs(hiirs(162.0, 0.043, 9.2e-6)),
        Suspension::Hiirs(hiirs(5.1703, 0.0388, 2.73e-5)),
    ];
    for bore in [0.01, 0.07] {
        for (r, q) in [(0.5, 5e-6), (300.0, 1e-4)] {
            out.push(Suspension::Hiirs(HiirsParams {
                system_pressure: 3e6,
                hp_precharge_pressure: 1e5,
                pipe_diameter: 0.01,
                ..hiirs(r, bore, q)
            }));
        }
    }
    out
}

fn relative(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / b.abs().max(a.abs())
    }
}

fn all_indices(i: &Indices) -> [f64; 7] {
    [
        i.ride_comfort,
        i.road_holding,
        i.road_holding_right,
        i.harvested_power,
        i.harvested_power_separate,
        i.bounce_acceleration,
        i.roll_acceleration,
    ]
}

/// docs/model.md §3: the default integration gives every index within 1e-4 of its converged value.
#[test]
fn default_integration_is_within_1e_4_of_the_converged_value() {
    let default = evaluator(hiirs_spectra::evaluate::DEFAULT_TOLERANCE);
    let converged = evaluator(1e-11);
    for s in designs() {
        let car = HalfCar::new(VehicleParams::default(), s).unwrap();
        let a = default.evaluate(&car).unwrap();
        let b = converged.evaluate(&car).unwrap();
        for (x, y) in all_indices(&a).iter().zip(all_indices(&b)) {
            assert!(relative(*x, y) < 1e-4, "{s:?}: {x} vs converged {y}");
        }
        // Tightening further changes nothing that matters: the reference itself has converged.
        let c = evaluator(1e-13).evaluate(&car).unwrap();
        assert!(relative(b.ride_comfort, c.ride_comfort) < 1e-9);
    }
}

/// docs/model.md §4 check (b): in the damper limit the HIIRS car is the TS car with
/// `C_e = A1² (2 R_v1 + Z_M)`.
#[test]
fn damper_limit_of_the_hiirs_is_the_traditional_suspension() {
    for (r, bore, q) in [(10.0, 0.05, 2e-5), (100.0, 0.03, 5e-5), (2.0, 0.06, 8e-5)] {
        let h = HiirsParams {
            rod_diameter_ratio: 0.0,
            bulk_modulus: 1e16,
            chamber_length: 0.0,
            pipe_length: 0.0,
            hp_precharge_volume: 1e-12,
            lp_precharge_volume: 1e-12,
            volumetric_efficiency: 1.0,
            mechanical_efficiency: 1.0,
            rotor_inertia: 0.0,
            ..hiirs(r, bore, q)
        };
        let area = h.piston_area();
        let motor = 4.0 * PI * PI * h.emf_constant * h.torque_constant
            / ((h.external_resistance + h.internal_resistance) * q * q);
        let damping = area * area * (2.0 * h.check_valve_resistance + motor);
        let e = evaluator(1e-7);
        let v = VehicleParams::default();
        let a = e
            .evaluate(&HalfCar::new(v, Suspension::Hiirs(h)).unwrap())
            .unwrap();
        let b = e
            .evaluate(
                &HalfCar::new(v, Suspension::Traditional(TraditionalParams { damping })).unwrap(),
            )
            .unwrap();
        assert!(
            relative(a.ride_comfort, b.ride_comfort) < 1e-4,
            "C_e {damping}: {} vs {}",
            a.ride_comfort,
            b.ride_comfort
        );
        assert!(relative(a.road_holding, b.road_holding) < 1e-4);
        // And the mechanical power into the struts is the TS damper's.
        assert!(relative(a.strut_dissipated_power, b.strut_dissipated_power) < 1e-4);
        // The motor flow is then A1·v, so the separate-motor power is the generator load's
        // share of the strut power: k_P / (2 R_v1 + Z_M) (Eq. 25 over docs/model.md §4's damper),
        // from the parameters alone; the engine gets it from two different integrals (motor
        // flow variances and Re z·velocity spectra).
        let rin = h.internal_resistance;
        let gain = 4.0 * PI * PI * h.emf_constant.powi(2) * r / ((r + rin).powi(2) * q * q);
        let share = gain / (2.0 * h.check_valve_resistance + motor);
        let measured = a.harvested_power_separate / a.strut_dissipated_power;
        assert!(
            relative(measured, share) < 1e-4,
            "harvested share {measured} vs {share}"
        );
    }
}

/// docs/model.md §4 check (c): harvested power (shared motor, and separate motors) is below the
/// mechanical power dissipated in the struts.
#[test]
fn harvested_power_is_below_strut_dissipation() {
    let e = evaluator(1e-5);
    for s in designs() {
        let Suspension::Hiirs(_) = s else { continue };
        for v in [VehicleParams::default(), asymmetric()] {
            let i = e.evaluate(&HalfCar::new(v, s).unwrap()).unwrap();
            assert!(i.harvested_power > 0.0);
            assert!(
                i.harvested_power < i.strut_dissipated_power,
                "{s:?}: harvested {} W, dissipated {} W",
                i.harvested_power,
                i.strut_dissipated_power
            );
        }
    }
}

fn asymmetric() -> VehicleParams {
    let mut v = VehicleParams::default();
    v.left.strut_distance = 0.78;
    v.right.strut_distance = 0.87;
    v.right.unsprung_mass = 112.0;
    v.left.tire_stiffness = 1.1e6;
    v
}

fn mirrored(v: VehicleParams) -> VehicleParams {
    VehicleParams {
        left: v.right,
        right: v.left,
        ..v
    }
}

#[test]
fn symmetric_car_loads_both_tires_alike_and_both_paths_agree() {
    let e = evaluator(1e-6);
    for s in designs() {
        let v = VehicleParams::default();
        let split = e
            .evaluate(&HalfCar::with_path(v, s, SolverPath::Symmetric).unwrap())
            .unwrap();
        let general = e
            .evaluate(&HalfCar::with_path(v, s, SolverPath::General).unwrap())
            .unwrap();
        assert!(relative(split.road_holding, split.road_holding_right) < 1e-12);
        assert!(relative(split.motor_flow_rms[0], split.motor_flow_rms[1]) < 1e-12);
        for (x, y) in all_indices(&split).iter().zip(all_indices(&general)) {
            assert!(relative(*x, y) < 1e-9, "{s:?}: {x} vs {y}");
        }
    }
}

/// An asymmetric car goes through the general path; mirrored left/right it gives the same
/// indices with the tires swapped (the road is statistically symmetric), and it is passive.
#[test]
fn asymmetric_cars_mirror_and_stay_passive() {
    let e = evaluator(1e-6);
    for s in designs() {
        let car = HalfCar::new(asymmetric(), s).unwrap();
        assert_eq!(car.path(), SolverPath::General);
        let a = e.evaluate(&car).unwrap();
        let b = e
            .evaluate(&HalfCar::new(mirrored(asymmetric()), s).unwrap())
            .unwrap();
        assert!(relative(a.road_holding, b.road_holding_right) < 1e-9);
        assert!(relative(a.road_holding_right, b.road_holding) < 1e-9);
        assert!(relative(a.ride_comfort, b.ride_comfort) < 1e-9);
        assert!(relative(a.harvested_power, b.harvested_power) < 1e-9);
        assert!(a.road_holding != a.road_holding_right);
        assert!(a.strut_dissipated_power > 0.0);
        for f in [0.7, 3.3, 15.0, 60.0] {
            let r = car.frequency_response(2.0 * PI * f).unwrap();
            assert!(r.strut_impedance.iter().all(|z| z.re > 0.0));
        }
    }
}

/// Rougher road, same car: every RMS index scales with sqrt(roughness), power with roughness.
#[test]
fn indices_scale_with_road_roughness() {
    let smooth = evaluator(1e-8);
    let rough = Evaluator::new(
        RoadParams {
            roughness: 4.0 * RoadParams::default().roughness,
            ..RoadParams::default()
        },
        Band::default(),
        1e-8,
    )
    .unwrap();
    let car = HalfCar::new(
        VehicleParams::default(),
        Suspension::Hiirs(HiirsParams::default()),
    )
    .unwrap();
    let (a, b) = (
        smooth.evaluate(&car).unwrap(),
        rough.evaluate(&car).unwrap(),
    );
    assert!(relative(2.0 * a.ride_comfort, b.ride_comfort) < 1e-8);
    assert!(relative(2.0 * a.road_holding, b.road_holding) < 1e-8);
    assert!(relative(4.0 * a.harvested_power, b.harvested_power) < 1e-8);
}
