//! The model-predictive law with road preview (`hiirs_sim::control::mpc`).

use hiirs_model::{HiirsParams, Suspension, VehicleParams};
use hiirs_sim::control::mpc::{damping_levels, CarState, Mpc};
use hiirs_sim::control::{
    controller, ControlParams, Controller, Generator, Measurement, RoadPreview,
};
use hiirs_sim::{simulate_controlled, InputSpec, Scenario, SimError};
use nalgebra::{SMatrix, Vector2};

/// A smooth two-track road, m, and its velocity, m/s, at time `t`.
fn road_at(t: f64) -> ([f64; 2], [f64; 2]) {
    let w = [7.0, 19.0, 41.0];
    let a = [4e-3, 1.5e-3, 5e-4];
    let mut h = [0.0; 2];
    let mut v = [0.0; 2];
    for (side, phase) in [0.0, 1.1].into_iter().enumerate() {
        for k in 0..3 {
            h[side] += a[k] * (w[k] * t + phase * (k + 1) as f64).sin();
            v[side] += a[k] * w[k] * (w[k] * t + phase * (k + 1) as f64).cos();
        }
    }
    (h, v)
}

/// The previewed road at the law's nodes from `t0`.
fn preview_of(mpc: &Mpc, t0: f64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    (0..=mpc.nodes)
        .map(|k| road_at(t0 + k as f64 * mpc.step))
        .unzip()
}

/// A car in motion: deflections, strokes and velocities of the order a road gives.
fn moving_car() -> Measurement {
    Measurement {
        tire_deflection: [1.2e-3, -4e-4],
        strut_compression: [8e-3, -3e-3],
        wheel_velocity: [0.15, -0.22],
        body_velocity: [0.06, -0.03],
        strut_velocity: [0.09, -0.19],
        ..Measurement::default()
    }
}

fn params_with_horizon(horizon: f64) -> ControlParams {
    ControlParams {
        mpc_horizon: horizon,
        ..ControlParams::default()
    }
}

/// The discretised closed loop of a candidate (matrix exponential with the road velocity held
/// over each step) against a fine RK4 of `ẋ = (A + B_u diag(c) C_v) x + B_r ξ̇` with the same
/// held road velocity: every predicted state over a 0.1 s horizon to 1e-6 of the
/// trajectory's size, for symmetric and asymmetric dampings.
#[test]
fn the_prediction_is_the_closed_loop_integrated() {
    let mut mpc = Mpc::design(&VehicleParams::default(), &params_with_horizon(0.1)).unwrap();
    assert_eq!(mpc.nodes, 20);
    let g = Generator::of(&HiirsParams::default(), 2);
    let (height, velocity) = preview_of(&mpc, 0.3);
    let road = RoadPreview {
        time: 0.3,
        spacing: mpc.step,
        height: &height,
        velocity: &velocity,
    };
    let x0 = CarState::from([1.2e-3, -4e-4, 8e-3, -3e-3, 0.15, -0.22, 0.02, 0.05]);
    let plant = mpc.plant.clone();
    let levels = mpc.levels;
    let candidates = mpc.candidates(&g).to_vec();
    // Dampings 0, 500, 1670 and 5580 N·s/m, alone and in asymmetric pairs.
    let chosen = [0, 1, 2 * levels + 3, 3 * levels + 1];
    for &i in &chosen {
        let cand = &candidates[i];
        let c = SMatrix::<f64, 2, 2>::from_diagonal(&Vector2::from(cand.damping));
        let a = plant.a + plant.b_force * c * plant.strut_velocity;
        let predicted = mpc.predict(cand, &x0, &road);
        assert_eq!(predicted.len(), mpc.nodes);
        let substeps = 2000;
        let h = mpc.step / substeps as f64;
        let mut x = x0;
        let scale = predicted.iter().map(|x| x.amax()).fold(x0.amax(), f64::max);
        for (k, p) in predicted.iter().enumerate() {
            let held = Vector2::new(
                height[k + 1][0] - height[k][0],
                height[k + 1][1] - height[k][1],
            ) / mpc.step;
            let f = |x: &CarState| a * x + plant.b_road * held;
            for _ in 0..substeps {
                let k1 = f(&x);
                let k2 = f(&(x + k1 * (h / 2.0)));
                let k3 = f(&(x + k2 * (h / 2.0)));
                let k4 = f(&(x + k3 * h));
                x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            }
            let error = (p - x).amax();
            assert!(
                error < 1e-6 * scale,
                "candidate {:?}, node {}: {error:e} of {scale:e}",
                cand.damping,
                k + 1
            );
        }
    }
}

/// The predicted cost by hand from the predicted states (the accelerations with J1's axis
/// factors 1 and 0.63, the tire loads at the weight `q`, summed at the nodes times the step),
/// and the command is the load of the cheapest candidate, by brute force over all of them:
/// with one motor per side (64 pairs) and with the shared motor (8 levels).
#[test]
fn the_command_is_the_cheapest_candidate() {
    for motors in [2, 1] {
        let params = ControlParams {
            lq_road_holding_weight: 2e-7,
            ..params_with_horizon(0.06)
        };
        let mut mpc = Mpc::design(&VehicleParams::default(), &params).unwrap();
        let g = Generator::of(&HiirsParams::default(), motors);
        let (height, velocity) = preview_of(&mpc, 1.7);
        let road = RoadPreview {
            time: 1.7,
            spacing: mpc.step,
            height: &height,
            velocity: &velocity,
        };
        let m = moving_car();
        let x0 = CarState::from(hiirs_sim::control::lq::car_state(&m, [0.825, 0.825]));
        let candidates = mpc.candidates(&g).to_vec();
        assert_eq!(candidates.len(), if motors == 2 { 64 } else { 8 });
        let p = mpc.plant.clone();
        let mut by_hand = Vec::new();
        for cand in &candidates {
            let c = SMatrix::<f64, 2, 2>::from_diagonal(&Vector2::from(cand.damping));
            let mut total = 0.0;
            for (k, x) in mpc.predict(cand, &x0, &road).iter().enumerate() {
                let u = c * p.strut_velocity * x;
                let acc = p.acceleration.0 * x + p.acceleration.1 * u;
                let tire = p.tire_load.0 * x + p.tire_load.1 * Vector2::from(velocity[k + 1]);
                total += acc[0].powi(2)
                    + (0.63 * acc[1]).powi(2)
                    + params.lq_road_holding_weight / 2.0 * tire.norm_squared();
            }
            by_hand.push(total * mpc.step);
        }
        let costs = mpc.predicted_costs(&m, &g, &road).to_vec();
        for (a, b) in costs.iter().zip(&by_hand) {
            assert!((a - b).abs() <= 1e-12 * b.abs(), "{a} {b}");
        }
        let best = (0..by_hand.len())
            .min_by(|&i, &j| by_hand[i].total_cmp(&by_hand[j]))
            .unwrap();
        let loads = mpc.command_with_preview(&m, &g, &road);
        assert_eq!(loads, candidates[best].loads, "{motors} motor(s)");
        // Not a trivial choice: the costs differ and the cheapest is neither limit alone.
        println!("{motors} motor(s): best {:?}", candidates[best].damping);
        assert!(by_hand.iter().any(|&c| c > 1.01 * by_hand[best]));
        if motors == 1 {
            // The shared motor's candidates are the levels on both struts, one load each.
            for cand in &candidates {
                assert_eq!(cand.damping[0], cand.damping[1]);
                assert_eq!(cand.loads[0], cand.loads[1]);
            }
        }
    }
}

/// Hand-checked choices on a road at rest. (a) The car at rest: every candidate costs 0 and
/// the law opens the circuit (the documented tie: the first candidate). (b) The body moving
/// up at 0.1 m/s with the springs at rest and the wheels still, the tire load unpriced: at
/// the start the only force on the body is the damper's `c v_c`, so over a horizon short
/// against the body's period (20 ms against 0.52 s) the acceleration grows with `c` and the
/// open circuit is cheapest. (c) The same over 1 s: undamped, the body keeps its energy and
/// swings through the whole horizon; locked (the short circuit, `c_s` = 6.9e5 N·s/m), it
/// bounces on the stiffer tires, faster and so with larger accelerations for the same
/// energy; a damping in between drains the energy and is cheapest.
#[test]
fn hand_checked_choices_on_a_road_at_rest() {
    let g = Generator::of(&HiirsParams::default(), 1);
    let rest = Measurement::default();
    let moving = Measurement {
        body_velocity: [0.1, 0.1],
        strut_velocity: [-0.1, -0.1],
        ..Measurement::default()
    };
    let levels = ControlParams::default().mpc_levels as usize;
    for (horizon, m, q, expected) in [
        (0.02, rest, 5e-8, Some(0)),
        (0.02, moving, 0.0, Some(0)),
        (1.0, moving, 0.0, None),
    ] {
        let params = ControlParams {
            lq_road_holding_weight: q,
            ..params_with_horizon(horizon)
        };
        let mut mpc = Mpc::design(&VehicleParams::default(), &params).unwrap();
        let loads = mpc.command(&m, &g);
        let flat = vec![[0.0; 2]; mpc.nodes + 1];
        let road = RoadPreview {
            time: 0.0,
            spacing: mpc.step,
            height: &flat,
            velocity: &flat,
        };
        let costs = mpc.predicted_costs(&m, &g, &road).to_vec();
        let best = mpc.choose(&m, &g, &road);
        println!("horizon {horizon}: costs {costs:?}, best {best}");
        assert_eq!(loads, mpc.candidates(&g)[best].loads);
        match expected {
            Some(i) => assert_eq!(best, i),
            None => assert!(best > 0 && best < levels - 1, "{best}"),
        }
        if m == rest {
            assert!(costs.iter().all(|&c| c == 0.0));
            assert_eq!(loads, [f64::INFINITY; 2]);
        } else if expected == Some(0) {
            // The costs rise with the damping.
            assert!(costs.windows(2).all(|w| w[0] < w[1]), "{costs:?}");
        }
    }
}

/// The levels: the open circuit, then geometric from the lowest to the short circuit.
#[test]
fn the_levels_run_from_the_open_to_the_short_circuit() {
    let l = damping_levels(5, 100.0, 1e5);
    assert_eq!(l.len(), 5);
    assert_eq!((l[0], l[1], l[4]), (0.0, 100.0, 1e5));
    assert!(
        (l[2] - 1e3).abs() < 1e-9 && (l[3] - 1e4).abs() < 1e-8,
        "{l:?}"
    );
    assert_eq!(damping_levels(2, 100.0, 1e5), vec![0.0, 1e5]);
    let g = Generator::of(&HiirsParams::default(), 1);
    let mut mpc = Mpc::design(&VehicleParams::default(), &ControlParams::default()).unwrap();
    let c = mpc.candidates(&g);
    assert_eq!(c[0].loads, [f64::INFINITY; 2]);
    assert_eq!(c[c.len() - 1].loads, [0.0; 2]);
}

/// Controlled runs on the road under the MPC (one motor per side, then the shared one):
/// the loads stay within their limits, the law uses the open circuit and loads in between,
/// and the energy balance closes as tightly as the passive run's (0.1 %).
#[test]
fn a_predictive_run_closes_its_energy_balance() {
    let params = ControlParams::default();
    for shared in [false, true] {
        let mut s = Scenario::new(
            VehicleParams::default(),
            Suspension::Hiirs(HiirsParams::default()),
            InputSpec::Road,
        );
        s.duration = 2.0;
        s.nonlinear.warmup = 0.5;
        s.seed = 7;
        if !shared {
            s.nonlinear.shared_motor = 0.0;
        }
        let mut c = controller("mpc", &params).unwrap();
        assert_eq!(c.name(), "mpc");
        let r = simulate_controlled(&s, &params, c.as_mut(), None).unwrap();
        let (e, k) = (r.simulation.energy, &r.control);
        println!("shared={shared}: {k:?}\n{e:?}");
        assert!(k.open_circuit_share > 0.0 && k.open_circuit_share < 1.0);
        assert!(k.load_range[0] >= 0.0);
        assert!(e.harvested > 0.0);
        assert!(e.relative_residual.abs() < 1e-3, "{e:?}");
    }
}

/// The law with its preview hidden: it assumes the road ahead at rest.
struct Blind(Mpc);

impl Controller for Blind {
    fn name(&self) -> &'static str {
        "mpc"
    }
    fn prepare(&mut self, v: &VehicleParams, p: &ControlParams) -> Result<(), SimError> {
        self.0.prepare(v, p)
    }
    fn command(&mut self, m: &Measurement, g: &Generator) -> [f64; 2] {
        self.0.command(m, g)
    }
}

/// On a seeded road (seed 2023, 10 s, held out from the sweep the defaults were chosen on,
/// seed 1) at the defaults: the MPC against the continuous skyhook at four gains, the
/// constant load, and itself without the preview. Measured: J1 1.5737 m/s² against the
/// skyhook sweep's best 1.5731 (`c_sky` = 500) with J2 2657 N for both, so that no skyhook
/// point here is better in both; the MPC is level with the best skyhook (within 0.1 %),
/// beats itself without the preview and the default constant load (damped far beyond its
/// optimum).
#[test]
fn on_a_seeded_road_the_preview_is_worth_something() {
    let mut s = Scenario::new(
        VehicleParams::default(),
        Suspension::Hiirs(HiirsParams::default()),
        InputSpec::Road,
    );
    s.duration = 10.0;
    s.seed = 2023;
    let run = |c: &mut dyn Controller, params: &ControlParams| {
        let r = simulate_controlled(&s, params, c, None).unwrap();
        assert!(r.simulation.energy.relative_residual.abs() < 1e-3);
        let i = r.simulation.indices;
        (i.ride_comfort, i.road_holding)
    };
    let defaults = ControlParams::default();
    let law = |name: &str, params: &ControlParams| {
        run(controller(name, params).unwrap().as_mut(), params)
    };
    let mpc = law("mpc", &defaults);
    let constant = law("constant", &defaults);
    let mut best_sky = f64::INFINITY;
    for c_sky in [500.0, 1000.0, 2000.0, 3000.0] {
        let params = ControlParams {
            skyhook_damping: c_sky,
            ..defaults
        };
        let sky = law("skyhook", &params);
        println!("skyhook {c_sky}: {sky:?}");
        assert!(
            !(sky.0 < mpc.0 && sky.1 < mpc.1),
            "{c_sky}: {sky:?} {mpc:?}"
        );
        best_sky = best_sky.min(sky.0);
    }
    assert!(mpc.0 <= 1.001 * best_sky, "{mpc:?} {best_sky}");
    let mut blind = Blind(Mpc::design(&VehicleParams::default(), &defaults).unwrap());
    let without = run(&mut blind, &defaults);
    println!("mpc {mpc:?}, without preview {without:?}, constant {constant:?}");
    assert!(mpc.0 < constant.0 && mpc.1 < constant.1);
    assert!(mpc.0 < without.0, "{mpc:?} {without:?}");
}

/// Bad keys of the law are errors naming them, and the work per command is bounded before
/// the law is built.
#[test]
fn bad_mpc_keys_are_named() {
    let cases = [
        (
            ControlParams {
                mpc_levels: 1.0,
                ..ControlParams::default()
            },
            "control.mpc_levels",
        ),
        (
            ControlParams {
                mpc_step: 0.5,
                ..ControlParams::default()
            },
            "control.mpc_step",
        ),
        (
            ControlParams {
                mpc_levels: 64.0,
                mpc_horizon: 2.0,
                ..ControlParams::default()
            },
            "control.mpc_horizon",
        ),
        (
            ControlParams {
                mpc_lowest_damping: f64::NAN,
                ..ControlParams::default()
            },
            "control.mpc_lowest_damping",
        ),
    ];
    for (params, key) in cases {
        match controller("mpc", &params).err() {
            Some(SimError::InvalidParameter { name, .. }) => assert_eq!(name, key),
            other => panic!("{key}: {other:?}"),
        }
    }
}
