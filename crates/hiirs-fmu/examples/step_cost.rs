//! The step cost of the hiirs-halfcar FMU against `hiirs simulate` on the same road, and the
//! largest difference of their records (docs/fmu.md): the default car on the default 60 s
//! road (seed 2023), from rest at t = 0 (`simulation.warmup = 0`) with the road sampled at the
//! output rate (`simulation.road_rate = 512`), the FMU's instance driven as a host would drive
//! it, with the road and its rate at each communication point, `sub` points per record
//! interval.
//!
//! `cargo run --release -p hiirs-fmu --example step_cost [-- SECONDS [RTOL [SUB...]]]`
//! (defaults: 60 s, `simulation.relative_tolerance` = 1e-4, 1, 4 and 16 points)

use std::time::Instant;

use hiirs_config::Config;
use hiirs_fmu::slave::Slave;
use hiirs_fmu::variables::Variable;
use hiirs_fmu::Model;
use hiirs_model::SuspensionKind;
use hiirs_sim::{simulate, Excitation, InputSpec, Scenario};

fn var(name: &str) -> &'static Variable {
    let vars = Model::HalfCar.variables();
    vars.iter().find(|v| v.name == name).expect("a variable")
}

fn main() {
    let mut args = std::env::args().skip(1);
    let seconds: f64 = args.next().map_or(60.0, |s| s.parse().expect("seconds"));
    let rtol: f64 = args
        .next()
        .map_or(1e-4, |s| s.parse().expect("relative tolerance"));
    let subs: Vec<usize> = args
        .map(|s| s.parse().expect("points per interval"))
        .collect();
    let subs = if subs.is_empty() {
        vec![1, 4, 16]
    } else {
        subs
    };
    let mut config = Config::default();
    config.simulation.warmup = 0.0;
    config.simulation.road_rate = 512.0;
    config.simulation.relative_tolerance = rtol;
    let mut s = Scenario::new(
        config.vehicle,
        config.suspension(SuspensionKind::Hiirs),
        InputSpec::Road,
    );
    s.nonlinear = config.simulation;
    s.duration = seconds;
    s.seed = 2023; // the default seed of `hiirs simulate`
    let start = Instant::now();
    let reference = simulate(&s, None).expect("simulate");
    let simulate_time = start.elapsed().as_secs_f64();
    let samples = reference.record.time.len();
    println!(
        "hiirs simulate: {seconds} s road, rtol {rtol:e}, {samples} records, {simulate_time:.3} s, {:.2} µs per record interval",
        1e6 * simulate_time / samples as f64
    );
    let setup = hiirs_sim::setup(&s).expect("setup");
    let Excitation::Road(road) = setup.system.excitation().clone() else {
        unreachable!("the road")
    };
    let names = [
        "road_left",
        "road_right",
        "road_velocity_left",
        "road_velocity_right",
    ];
    let inputs: Vec<&Variable> = names.iter().map(|n| var(n)).collect();
    let outputs = [
        "bounce",
        "roll",
        "tire_load_left",
        "strut_force_left",
        "p_hp",
        "motor_speed",
    ];
    for sub in subs {
        let mut slave = Slave::new(Model::HalfCar, config.clone());
        slave.setup(0.0, None).expect("setup");
        slave.initialize().expect("initialise");
        let h = reference.dt / sub as f64;
        let mut worst = vec![0.0f64; outputs.len()];
        let mut squares = vec![0.0f64; outputs.len()];
        let start = Instant::now();
        let set_road = |slave: &mut Slave, t: f64| {
            let (p, v) = road.sample(t);
            for (var, value) in inputs.iter().zip([p[0], p[1], v[0], v[1]]) {
                slave.set(var, value).expect("input");
            }
        };
        set_road(&mut slave, 0.0);
        for k in 0..samples {
            for (o, name) in outputs.iter().enumerate() {
                let got = slave.get(var(name)).expect("output");
                let rec = &reference.record;
                let want = match *name {
                    "bounce" => rec.bounce[k],
                    "roll" => rec.roll[k],
                    "tire_load_left" => rec.tire_load[0][k],
                    "strut_force_left" => rec.strut_force[0][k],
                    "p_hp" => rec.manifold_pressure[0][k],
                    _ => rec.motor_speed[k],
                };
                worst[o] = worst[o].max((got - want).abs());
                squares[o] += got * got;
            }
            if k + 1 == samples {
                break;
            }
            for i in 0..sub {
                let t = k as f64 * reference.dt + i as f64 * h;
                if i > 0 {
                    set_road(&mut slave, t);
                }
                slave.step(t, h).expect("step");
            }
            set_road(&mut slave, (k + 1) as f64 * reference.dt);
        }
        let fmu_time = start.elapsed().as_secs_f64();
        println!(
            "FMU, {sub} step(s) per record interval: {fmu_time:.3} s, {:.2} µs per step ({:.2}× hiirs simulate)",
            1e6 * fmu_time / ((samples - 1) * sub) as f64,
            fmu_time / simulate_time
        );
        for (o, name) in outputs.iter().enumerate() {
            let rec = &reference.record;
            let series: &[f64] = match *name {
                "bounce" => &rec.bounce,
                "roll" => &rec.roll,
                "tire_load_left" => &rec.tire_load[0],
                "strut_force_left" => &rec.strut_force[0],
                "p_hp" => &rec.manifold_pressure[0],
                _ => &rec.motor_speed,
            };
            let rms = (series.iter().map(|x| x * x).sum::<f64>() / series.len() as f64).sqrt();
            let fmu_rms = (squares[o] / series.len() as f64).sqrt();
            println!(
                "  {name}: largest difference {:.4e} ({:.3} % of its RMS {:.4e}); the FMU's RMS {:+.3} % off",
                worst[o],
                100.0 * worst[o] / rms,
                rms,
                100.0 * (fmu_rms / rms - 1.0)
            );
        }
    }
}
