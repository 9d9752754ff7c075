//! The general passive strut (issue 16) on the road: the TS as its one-damper case, the
//! power balance of a coupled strut pair, and the energy bounds of the indices.

use std::f64::consts::PI;

use hiirs_model::{
    HalfCar, InerterDamper, MaxwellBranch, PassiveNetwork, PassiveStrut, Suspension,
    TraditionalParams, VehicleParams, C64,
};
use hiirs_spectra::{Band, Evaluator, RoadParams};

fn evaluator() -> Evaluator {
    Evaluator::new(RoadParams::default(), Band::default(), 1e-5).unwrap()
}

fn rich(damping: f64) -> PassiveNetwork {
    PassiveNetwork {
        damping,
        maxwell: vec![
            MaxwellBranch {
                stiffness: 3e4,
                damping: 2000.0,
            },
            MaxwellBranch {
                stiffness: 4e5,
                damping: 600.0,
            },
        ],
        inertance: 25.0,
        series: InerterDamper {
            inertance: 90.0,
            damping: 1200.0,
        },
    }
}

fn designs() -> Vec<PassiveStrut> {
    vec![
        PassiveStrut::per_side(rich(1500.0)),
        PassiveStrut::modal(rich(2000.0), PassiveNetwork::damper(3500.0), 2e4),
        PassiveStrut::modal(PassiveNetwork::damper(900.0), rich(400.0), 0.0),
    ]
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// A network reduced to one damper is the TS of Eq. 11: every index agrees to 1e-9.
#[test]
fn a_damper_network_evaluates_as_the_traditional_suspension() {
    let e = evaluator();
    let v = VehicleParams::default();
    for damping in [800.0, 2438.0, 3800.0, 8541.0] {
        let ts = e
            .evaluate(
                &HalfCar::new(v, Suspension::Traditional(TraditionalParams { damping })).unwrap(),
            )
            .unwrap();
        for strut in [
            PassiveStrut::per_side(PassiveNetwork::damper(damping)),
            PassiveStrut::modal(
                PassiveNetwork::damper(damping),
                PassiveNetwork::damper(damping),
                0.0,
            ),
        ] {
            let p = e.evaluate_passive(&v, &strut).unwrap();
            for (a, b) in [
                (p.ride_comfort, ts.ride_comfort),
                (p.road_holding, ts.road_holding),
                (p.road_holding_right, ts.road_holding_right),
                (p.strut_dissipated_power, ts.strut_dissipated_power),
            ] {
                assert!(relative(a, b) < 1e-9, "C_e {damping}: {a} vs {b}");
            }
        }
    }
}

/// At every frequency, for a unit harmonic input on either track, the mean power the road
/// puts into the tires equals what the tire dampers and the strut pair dissipate: the
/// modal impedances enter the equations of motion and the dissipated power consistently.
#[test]
fn road_power_equals_tire_and_strut_dissipation() {
    for v in [VehicleParams::default(), asymmetric()] {
        for strut in designs() {
            let car = HalfCar::with_passive(v, strut).unwrap();
            for f in [0.3, 1.1, 2.9, 7.5, 13.0, 40.0] {
                let w = 2.0 * PI * f;
                let r = car.frequency_response(w).unwrap();
                let s = C64::new(0.0, w);
                let ct = [v.left.tire_damping, v.right.tire_damping];
                for input in 0..2 {
                    let mut into_car = 0.0;
                    let mut tires = 0.0;
                    for (tire, c_t) in ct.iter().enumerate() {
                        let xi = if tire == input { 1.0 } else { 0.0 };
                        // tire_load = k_t(y_w − ξ) + c_t s (y_w − ξ) is minus the road's push.
                        into_car += (-(r.tire_load[tire][input]) * (s * xi).conj()).re;
                        let slip = s * (r.displacement[tire][input] - xi);
                        tires += c_t * slip.norm_sqr();
                    }
                    let (vl, vr) = (r.strut_velocity[0][input], r.strut_velocity[1][input]);
                    let (vb, va) = ((vl + vr) * 0.5, (vl - vr) * 0.5);
                    let [zb, zr] = r.modal_strut_impedance;
                    let struts = 2.0 * (zb.re * vb.norm_sqr() + zr.re * va.norm_sqr());
                    assert!(struts >= 0.0);
                    assert!(
                        relative(into_car, tires + struts) < 1e-9,
                        "{f} Hz input {input}: {into_car} vs {tires} + {struts}"
                    );
                }
            }
        }
    }
}

/// The energy bounds of the HIIRS hold (harvested below dissipated): nothing is harvested,
/// the struts dissipate a positive power, and the network is passive over the band.
#[test]
fn passive_indices_obey_the_energy_bounds() {
    let e = evaluator();
    for v in [VehicleParams::default(), asymmetric()] {
        for strut in designs() {
            strut.check_passive(0.5, 80.0, 200).unwrap();
            let i = e.evaluate_passive(&v, &strut).unwrap();
            assert_eq!(i.harvested_power, 0.0);
            assert_eq!(i.harvested_power_separate, 0.0);
            assert!(i.strut_dissipated_power > 0.0);
            assert!(i.harvested_power < i.strut_dissipated_power);
            assert!(i.ride_comfort.is_finite() && i.road_holding > 0.0);
        }
    }
}

/// A symmetric car's modal strut gives equal tire loads, and both solver paths agree.
#[test]
fn modal_struts_keep_the_symmetric_car_symmetric() {
    use hiirs_model::SolverPath;
    let e = evaluator();
    let v = VehicleParams::default();
    for strut in designs() {
        let a = e
            .evaluate(&HalfCar::with_passive_path(v, strut.clone(), SolverPath::Symmetric).unwrap())
            .unwrap();
        let b = e
            .evaluate(&HalfCar::with_passive_path(v, strut, SolverPath::General).unwrap())
            .unwrap();
        assert!(relative(a.road_holding, a.road_holding_right) < 1e-12);
        for (x, y) in [
            (a.ride_comfort, b.ride_comfort),
            (a.road_holding, b.road_holding),
            (a.strut_dissipated_power, b.strut_dissipated_power),
        ] {
            assert!(relative(x, y) < 1e-9, "{x} vs {y}");
        }
    }
}

fn asymmetric() -> VehicleParams {
    let mut v = VehicleParams::default();
    v.left.strut_distance = 0.78;
    v.right.strut_distance = 0.87;
    v.right.unsprung_mass = 112.0;
    v
}
