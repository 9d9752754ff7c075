//! Tests of the nonlinear time-domain model against the linear one and against physics.

use hiirs_model::{HiirsParams, HydraulicChain, Suspension, TraditionalParams, VehicleParams};
use hiirs_sim::{
    compare_one, rig_impedance, simulate, CompareOptions, InputSpec, NonlinearParams, Scenario,
};
use hiirs_spectra::synthesis::Tracks;
use hiirs_spectra::{Band, RoadParams};

fn ts() -> Suspension {
    Suspension::Traditional(TraditionalParams::default())
}

fn hiirs() -> Suspension {
    Suspension::Hiirs(HiirsParams::default())
}

/// Road work = dissipated + harvested + Δ(stored) within 1 % — asserted at 0.1 % (kinetic, springs, tires,
/// fluid compressibility, gas, pipe and rotor inertia all counted), for TS and HIIRS on the
/// random road (the HIIRS also with one motor per side) and the HIIRS over a single-side bump.
#[test]
fn energy_balance_closes_within_one_percent() {
    let cases = [
        (ts(), InputSpec::Road, 8.0),
        (hiirs(), InputSpec::Road, 8.0),
        (hiirs(), InputSpec::Road, 4.0),
        (
            hiirs(),
            InputSpec::Bump {
                height: 0.05,
                length: 0.5,
                tracks: Tracks::Left,
            },
            1.5,
        ),
    ];
    for (k, (suspension, input, duration)) in cases.into_iter().enumerate() {
        let mut s = Scenario::new(VehicleParams::default(), suspension, input);
        s.duration = duration;
        s.nonlinear.warmup = 1.0;
        // The HIIRS road case once more with one motor per side.
        if k == 2 {
            s.nonlinear.shared_motor = 0.0;
        }
        let r = simulate(&s, None).unwrap();
        let e = r.energy;
        println!("{:?} {:?}: {e:?}", r.suspension, input);
        // Harvested energy stays below the work the struts take from the car (docs/model.md §4
        // check (c), here for the nonlinear model), both from the recorded histories.
        let (strut, harvested) = strut_work_and_harvested_energy(&r.record);
        println!("strut work {strut:.3} J, harvested {harvested:.3} J");
        assert!(strut > 0.0);
        if k == 0 {
            assert_eq!(harvested, 0.0);
        } else {
            assert!(
                harvested > 0.0 && harvested < strut,
                "harvested {harvested} J, strut work {strut} J"
            );
        }
        assert!(e.input > 0.0);
        assert!(e.relative_residual.abs() < 1e-3, "{e:?}");
    }
}

/// A bump shorter than the steps the integrator would take on its own (10 cm at 36 km/h:
/// 10 ms; from rest the steps grow to 8 ms before it) is not stepped over: the largest step
/// (the output interval) makes the car feel it. Without the limit the TS body stays at rest.
#[test]
fn a_short_bump_is_not_stepped_over() {
    for suspension in [ts(), hiirs()] {
        let input = InputSpec::Bump {
            height: 0.05,
            length: 0.1,
            tracks: Tracks::Left,
        };
        let mut s = Scenario::new(VehicleParams::default(), suspension, input);
        s.duration = 1.0;
        let r = simulate(&s, None).unwrap();
        let peak = r.record.bounce.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        println!("{:?}: bounce {peak:.2e} m", r.suspension);
        // (The tire-load record alone would not show it: it is computed from the road at
        // the output times, bump or not under the integrator's steps.)
        assert!(peak > 5e-4, "{peak}");
    }
}

/// Work done on the two struts, `Σ_j ∫ F_j dx_j` (trapezoid in the compression, so no
/// differentiated velocity is needed), and the harvested energy `∫ I²R dt` of a record.
fn strut_work_and_harvested_energy(rec: &hiirs_sim::Record) -> (f64, f64) {
    let mut work = 0.0;
    for j in 0..2 {
        let (f, x) = (&rec.strut_force[j], &rec.compression[j]);
        for k in 1..x.len() {
            work += 0.5 * (f[k] + f[k - 1]) * (x[k] - x[k - 1]);
        }
    }
    let p = &rec.harvested_power;
    let t = &rec.time;
    let harvested = (1..p.len())
        .map(|k| 0.5 * (p[k] + p[k - 1]) * (t[k] - t[k - 1]))
        .sum();
    (work, harvested)
}

/// At rest on a flat road the HIIRS stays in its static equilibrium: every pressure at P,
/// the rotor at rest.
#[test]
fn hiirs_static_equilibrium_is_kept() {
    let mut s = Scenario::new(
        VehicleParams::default(),
        hiirs(),
        InputSpec::Sine {
            frequency: 1.0,
            amplitude: 0.0,
            tracks: Tracks::InPhase,
        },
    );
    s.duration = 2.0;
    let r = simulate(&s, None).unwrap();
    // The checks below quantify over the record: it must hold the whole run.
    assert!(r.record.time.len() > 500);
    assert_eq!(r.record.motor_speed.len(), r.record.time.len());
    assert_eq!(r.record.chamber_pressure[0].len(), r.record.time.len());
    let p = HiirsParams::default().system_pressure;
    let worst = r
        .record
        .chamber_pressure
        .iter()
        .chain(r.record.manifold_pressure.iter())
        .flatten()
        .map(|x| (x - p).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "pressure moved by {worst} Pa");
    assert!(r.record.motor_speed.iter().all(|w| w.abs() < 1e-9));
    assert!(r.record.bounce.iter().all(|y| y.abs() < 1e-12));
}

/// The TS time-domain model is linear: its indices from synthesised roads must agree with the
/// frequency-domain ones within the 95 % confidence interval over seeds. This checks the road
/// synthesis, the integration and the spectral weighting together.
#[test]
fn ts_nonlinear_agrees_with_linear_within_confidence() {
    let options = CompareOptions {
        seeds: 6,
        first_seed: 100,
        duration: 20.0,
        tolerance: 1e-5,
    };
    let nl = NonlinearParams {
        warmup: 3.0,
        ..NonlinearParams::default()
    };
    let c = compare_one(
        &VehicleParams::default(),
        &ts(),
        &RoadParams::default(),
        &Band::default(),
        &nl,
        &options,
        None,
    )
    .unwrap();
    println!("{c:#?}");
    assert!(c.linear_within_ci[0], "J1");
    assert!(c.linear_within_ci[1], "J2");
    assert!(c.linear_within_ci[3], "bounce");
    assert!(c.linear_within_ci[4], "roll");
    // And the intervals are informative (a few per cent).
    assert!(c.ci.ride_comfort / c.linear.ride_comfort < 0.08);
    assert!(c.worst_energy_residual < 0.01);
}

/// Rig: one strut stroked harmonically (2 mm), valves' cracking pressure removed; the
/// first-harmonic impedance's real part (effective damping) against the linear strut impedance
/// of docs/model.md §4 at 1, 3 and 8 Hz.
fn damping_ratios(h: &HiirsParams, nl: &NonlinearParams) -> Vec<f64> {
    let chain = HydraulicChain::new(h).unwrap();
    [1.0f64, 3.0, 8.0]
        .iter()
        .map(|&f| {
            // The manifolds' mean pressures settle in ~10 s.
            let settle = (12.0 * f).ceil() as usize;
            let (z, e) = rig_impedance(h, nl, f, 0.002, [1.0, 0.0], settle, 4).unwrap();
            let lin = chain
                .strut(2.0 * std::f64::consts::PI * f)
                .unwrap()
                .impedance;
            println!(
                "{f} Hz: nonlinear z = {:.0} {:+.0}i, linear z = {:.0} {:+.0}i, energy residual {:.2e}",
                z[0][0], z[0][1], lin.re, lin.im, e.relative_residual
            );
            assert!(z[0][0] > 0.0);
            assert!(e.relative_residual.abs() < 0.01);
            z[0][0] / lin.re
        })
        .collect()
}

/// The mechanism behind the gap between the nonlinear strut's damping and the linear one
/// (`docs/nonlinear.md`): behind the rectifier the accumulators and manifolds only smooth the
/// rectified flow, so the motor's mean pressure drop reaches the strut as a force switching
/// with the sign of the velocity, whereas in the linear chain the accumulator shunts bypass
/// part of the fundamental flow around the motor. Without that storage (gas volumes cut to
/// 1e-7 m³ and 4.1e-8 m³, manifolds to 1e-6 m³) the rectifier is transparent — the motor's
/// pressure drop is a linear operator on |Q|, and the sign switch undoes the rectification —
/// so the two models must agree: within 5 % (measured +1.7 %, −2.5 %, −1.0 % at 1, 3, 8 Hz; the
/// rest is the nonlinear model's lumped pipes and chambers against the linear model's
/// distributed lines: the valve transition and the rotor inertia move it by < 0.7 %). With
/// the default storage the nonlinear damping is clearly higher (measured +25 %, +20 %, +8 %):
/// asserted > 5 % at 1 and 3 Hz, and larger with storage than without at every frequency.
#[test]
fn hiirs_damping_gap_to_the_linear_model_is_the_storage_behind_the_rectifier() {
    // The linear chain is a pure liquid: the rig's fluid carries no entrained air either
    // (with the default 0.5 % air the chambers' compliance lowers the 8 Hz ratio to 0.94).
    let nl = NonlinearParams {
        cracking_pressure: 0.0,
        valve_transition: 1e3,
        air_fraction: 0.0,
        ..NonlinearParams::default()
    };
    let stored = damping_ratios(&HiirsParams::default(), &nl);
    let bare_hiirs = HiirsParams {
        hp_precharge_volume: 1e-7,
        lp_precharge_volume: 1e-7 * 3.6 / 8.7,
        ..HiirsParams::default()
    };
    let bare_nl = NonlinearParams {
        manifold_volume: 1e-6,
        ..nl
    };
    let bare = damping_ratios(&bare_hiirs, &bare_nl);
    println!("nonlinear/linear damping: with storage {stored:.3?}, without {bare:.3?}");
    for (k, (s, b)) in stored.iter().zip(&bare).enumerate() {
        assert!((b - 1.0).abs() < 0.05, "without storage, ratio {b}");
        assert!(s > b, "storage raises the nonlinear damping: {s} vs {b}");
        if k < 2 {
            assert!(*s > 1.05, "with storage, ratio {s}");
        }
    }
}

#[test]
fn bad_inputs_are_errors() {
    for d in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut s = Scenario::new(VehicleParams::default(), ts(), InputSpec::Road);
        s.duration = d;
        assert!(simulate(&s, None).is_err(), "duration {d}");
    }
    let mut s = Scenario::new(VehicleParams::default(), hiirs(), InputSpec::Road);
    s.nonlinear.cracking_pressure = f64::NAN;
    assert!(simulate(&s, None).is_err());
    let s = Scenario::new(
        VehicleParams::default(),
        ts(),
        InputSpec::Sine {
            frequency: f64::NAN,
            amplitude: 0.01,
            tracks: Tracks::Left,
        },
    );
    assert!(simulate(&s, None).is_err());
}

fn road_scenario(hiirs: HiirsParams, air_fraction: f64, duration: f64) -> Scenario {
    let mut s = Scenario::new(
        VehicleParams::default(),
        Suspension::Hiirs(hiirs),
        InputSpec::Road,
    );
    s.seed = 2023;
    s.duration = duration;
    s.nonlinear.warmup = 1.0;
    s.nonlinear.air_fraction = air_fraction;
    s
}

fn lowest_pressure(r: &hiirs_sim::SimResult) -> f64 {
    r.record
        .chamber_pressure
        .iter()
        .chain(r.record.manifold_pressure.iter())
        .flatten()
        .copied()
        .fold(f64::INFINITY, f64::min)
}

/// On the default road the default design's suction chambers are pulled hard enough that the
/// pure liquid (no air) goes to negative absolute pressure; with entrained air no recorded
/// absolute pressure falls below the vapour pressure, the chambers do cavitate (below
/// atmospheric for part of the record), and the energy balance still closes (to 1.5e-4 of the
/// road work) with the gas energy counted.
#[test]
fn cavitation_floors_the_pressure_and_keeps_the_energy_balance() {
    let liquid = simulate(&road_scenario(HiirsParams::default(), 0.0, 8.0), None).unwrap();
    assert!(
        lowest_pressure(&liquid) < 0.0,
        "{}",
        lowest_pressure(&liquid)
    );
    let s = road_scenario(HiirsParams::default(), 0.005, 8.0);
    let r = simulate(&s, None).unwrap();
    let i = r.indices;
    println!("{i:?}\n{:?}", r.energy);
    assert!(lowest_pressure(&r) >= s.nonlinear.vapour_pressure);
    for j in 0..4 {
        assert!(i.chamber_min_pressure[j] >= s.nonlinear.vapour_pressure);
        assert!((0.0..=1.0).contains(&i.cavitation_share[j]));
    }
    assert!(i.cavitation_share.iter().any(|&c| c > 0.0));
    assert!(i
        .chamber_min_pressure
        .iter()
        .any(|&p| p < i.cavitation_threshold));
    // Dropping the carried compression energy from the balance (crate::fluid) gives a
    // residual beyond this bound, which is tighter than the 1e-3 of the other cases.
    assert!(r.energy.relative_residual.abs() < 1.5e-4, "{:?}", r.energy);
}

/// With a system pressure high enough that no chamber comes near the atmospheric pressure
/// (10 MPa), entrained air is compressed to a negligible volume: the indices equal those of
/// the pure liquid (the model without the gas term) to 1e-3.
#[test]
fn high_system_pressure_equals_the_pure_liquid() {
    let h = HiirsParams {
        system_pressure: 1e7,
        ..HiirsParams::default()
    };
    let air = simulate(&road_scenario(h, 0.005, 6.0), None)
        .unwrap()
        .indices;
    let liquid = simulate(&road_scenario(h, 0.0, 6.0), None).unwrap().indices;
    assert_eq!(air.cavitation_share, [0.0; 4]);
    for (name, a, b) in [
        ("J1", air.ride_comfort, liquid.ride_comfort),
        ("J2", air.road_holding, liquid.road_holding),
        ("J3", air.harvested_power, liquid.harvested_power),
        ("min pressure", air.min_pressure, liquid.min_pressure),
    ] {
        assert!((a / b - 1.0).abs() < 1e-3, "{name}: {a} vs {b}");
    }
}

/// Issue 15 item 4: scenarios that cannot fit or would run for days are refused before
/// anything is allocated, naming the key; research-sized ones are not.
mod resource_bounds {
    use hiirs_model::{HiirsParams, Suspension, TraditionalParams, VehicleParams};
    use hiirs_sim::budget::{check, estimate, MAX_MEMORY_BYTES, MAX_STEPS};
    use hiirs_sim::{simulate, InputSpec, Scenario, SimError};

    fn hiirs(input: InputSpec) -> Scenario {
        Scenario::new(
            VehicleParams::default(),
            Suspension::Hiirs(HiirsParams::default()),
            input,
        )
    }

    fn refused_key(s: &Scenario) -> String {
        match simulate(s, None) {
            Err(SimError::TooLarge { name, .. }) => name.to_string(),
            Err(e) => panic!("expected a resource refusal, got {e}"),
            Ok(_) => panic!("an absurd scenario ran"),
        }
    }

    #[test]
    fn absurd_scenarios_are_refused_naming_the_key() {
        let mut s = hiirs(InputSpec::Road);
        s.duration = 1e9;
        assert_eq!(refused_key(&s), "duration");
        let mut s = hiirs(InputSpec::Road);
        s.nonlinear.road_rate = 1e9;
        assert_eq!(refused_key(&s), "simulation.road_rate");
        let mut s = hiirs(InputSpec::Road);
        s.nonlinear.output_rate = 1e9;
        assert_eq!(refused_key(&s), "simulation.output_rate");
        let mut s = hiirs(InputSpec::Road);
        s.nonlinear.warmup = 1e9;
        assert_eq!(refused_key(&s), "simulation.warmup");
        let sine = InputSpec::Sine {
            frequency: 1e6,
            amplitude: 0.01,
            tracks: hiirs_spectra::synthesis::Tracks::InPhase,
        };
        // Above the records' Nyquist frequency, before any step is counted.
        let e = simulate(&hiirs(sine), None).unwrap_err().to_string();
        assert!(e.contains("frequency") && e.contains("Nyquist"), "{e}");
        // A fluid some 3·10⁸ times stiffer than oil (1e15 Pa still integrates, in 10⁶ steps).
        match simulate(&stiff_hiirs(1e17), None) {
            Err(e) => {
                let e = e.to_string();
                assert!(e.contains("hiirs.bulk_modulus") && !e.contains('\n'), "{e}");
            }
            Ok(_) => panic!("an absurdly stiff fluid ran"),
        }
    }

    #[test]
    fn research_sized_scenarios_fit() {
        // The paper's 60 s record and an hour at the default 512 Hz output rate.
        for duration in [60.0, 3600.0] {
            let mut s = hiirs(InputSpec::Road);
            s.duration = duration;
            let e = check(&s, 1, 2).unwrap();
            assert!(e.bytes < MAX_MEMORY_BYTES && e.steps < MAX_STEPS, "{e:?}");
        }
        // Eight seeds of 60 s for --compare, and a stiff but real oil (2 GPa).
        let mut s = hiirs(InputSpec::Road);
        if let Suspension::Hiirs(h) = &mut s.suspension {
            h.bulk_modulus = 2e9;
        }
        check(&s, 8, 2).unwrap();
        let ts = Scenario::new(
            VehicleParams::default(),
            Suspension::Traditional(TraditionalParams::default()),
            InputSpec::Road,
        );
        assert!(estimate(&ts).steps <= estimate(&hiirs(InputSpec::Road)).steps);
    }

    /// `hiirs pareto --verify nonlinear` at its defaults: the default front (at most NSGA-II's
    /// default population, 100 designs) on 8 roads of 60 s fits the step budget; ten times
    /// the roads do not, and the refusal names the record's length.
    #[test]
    fn the_default_front_verification_fits_and_ten_times_it_does_not() {
        let mut s = hiirs(InputSpec::Road);
        s.duration = 60.0;
        s.nonlinear.warmup = 6.0;
        let e = check(&s, 100 * 8, 2).unwrap();
        assert!(e.steps * 800.0 < MAX_STEPS, "{e:?}");
        match check(&s, 100 * 80, 2) {
            Err(SimError::TooLarge { name, .. }) => assert_eq!(name, "duration"),
            other => panic!("a tenfold verification was not refused: {other:?}"),
        }
    }

    #[test]
    fn the_step_estimate_bounds_the_measured_steps() {
        // An upper bound of the work, within a factor of a few (not a timing test: steps are
        // counted by the integrator), where the records set the step (the default fluid, the
        // TS) and where the fluid does (a stiff oil, whose mode the estimate takes alone).
        let ts = Scenario::new(
            VehicleParams::default(),
            Suspension::Traditional(TraditionalParams::default()),
            InputSpec::Road,
        );
        for (s, within) in [
            (hiirs(InputSpec::Road), 5.0),
            (ts, 2.5),
            (stiff_hiirs(3e10), 5.0),
            (stiff_hiirs(1e12), 15.0),
        ] {
            let mut s = s;
            s.duration = 2.0;
            s.nonlinear.warmup = 0.5;
            let r = simulate(&s, None).unwrap();
            let e = estimate(&s);
            let steps = (r.stats.steps + r.stats.rejected) as f64;
            assert!(
                e.steps >= steps && e.steps < within * steps,
                "{:?}: {} vs {steps}",
                s.suspension,
                e.steps
            );
        }
    }

    fn stiff_hiirs(bulk_modulus: f64) -> Scenario {
        let mut s = hiirs(InputSpec::Road);
        if let Suspension::Hiirs(h) = &mut s.suspension {
            h.bulk_modulus = bulk_modulus;
        }
        s
    }
}

/// The Jacobian pattern the model declares holds every coupling a dense finite-difference
/// Jacobian finds, at states with valves open and shut, for every suspension and both
/// motor topologies and on the rig; the grouped Jacobian equals the dense one there, for
/// fewer right-hand sides.
#[test]
fn declared_jacobian_pattern_holds_every_coupling() {
    use hiirs_model::AntiRollBarParams;
    use hiirs_sim::integrate::Ode;
    use hiirs_sim::jacobian::GroupedJacobian;
    use hiirs_sim::Excitation;
    use rand::{Rng, SeedableRng};
    let arb = Suspension::AntiRollBar(TraditionalParams::default(), AntiRollBarParams::default());
    let rig = Excitation::Rig {
        frequency: 3.0,
        amplitude: 0.01,
        sides: [1.0, -1.0],
    };
    let mut systems = Vec::new();
    for (suspension, shared) in [(ts(), 1.0), (arb, 1.0), (hiirs(), 1.0), (hiirs(), 0.0)] {
        let mut s = Scenario::new(VehicleParams::default(), suspension, InputSpec::Road);
        s.duration = 2.0;
        s.nonlinear.warmup = 0.5;
        s.nonlinear.shared_motor = shared;
        systems.push(hiirs_sim::setup(&s).unwrap().system);
    }
    let nl = NonlinearParams::default();
    systems.push(hiirs_sim::System::new(&VehicleParams::default(), &hiirs(), &nl, rig).unwrap());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for system in &systems {
        let n = system.dim();
        let pattern = system.jacobian_pattern().unwrap();
        let scales = system.scales();
        let mut grouped = GroupedJacobian::new(&pattern, scales.clone());
        println!("{n} states: {} groups", grouped.evaluations());
        if system.system_pressure().is_some() {
            assert!(grouped.evaluations() <= 10, "{}", grouped.evaluations());
        }
        for trial in 0..40 {
            // Up to ±5 scales off equilibrium (chamber and node pressures ±0.5 MPa: valves
            // open and shut), at a time on the road.
            let y: Vec<f64> = system
                .equilibrium()
                .iter()
                .zip(&scales)
                .map(|(y0, s)| y0 + s * rng.random_range(-5.0..5.0))
                .collect();
            let t = 0.37 * trial as f64;
            let mut f0 = vec![0.0; n];
            system.rhs(t, &y, &mut f0);
            let mut dense = vec![0.0; n * n];
            let mut yp = y.clone();
            let mut fp = vec![0.0; n];
            for j in 0..n {
                let delta = 1e-7 * y[j].abs().max(scales[j]);
                yp[j] = y[j] + delta;
                system.rhs(t, &yp, &mut fp);
                yp[j] = y[j];
                for i in 0..n {
                    dense[i * n + j] = (fp[i] - f0[i]) / (y[j] + delta - y[j]);
                    if dense[i * n + j] != 0.0 {
                        assert!(pattern[i].contains(&j), "∂f{i}/∂y{j} not declared");
                    }
                }
            }
            let mut jac = vec![0.0; n * n];
            grouped.compute(system, t, &y, &f0, &mut jac);
            for (g, d) in jac.iter().zip(&dense) {
                assert!((g - d).abs() <= 1e-9 * d.abs().max(1e-300), "{g} vs {d}");
            }
        }
    }
}

/// The circuit is sealed, so its oil stays in it: over four minutes of road the mean
/// manifold pressures, which the accumulators' oil sets, hold still minute by minute — the
/// high-pressure one within 1 % of the first minute's, the low-pressure one, which the road's
/// minutes scatter by about 1.5 %, within 3 % — for the aerated oil and the pure liquid.
/// Measured: −0.5 % and −1.7 % at most; the integrator's tolerance accounts for the first
/// (−0.15 % at 1e-5). A chamber law that loses oil on every stroke, the
/// stored-energy-exact `−πV̇/(2V)` of the pure liquid, empties the high-pressure accumulator
/// by 7 % and the low-pressure manifold by 20 % a minute.
#[test]
fn the_sealed_circuit_keeps_its_oil() {
    for air_fraction in [0.005, 0.0] {
        let mut s = road_scenario(HiirsParams::default(), air_fraction, 240.0);
        s.nonlinear.warmup = 6.0;
        let r = simulate(&s, None).unwrap();
        let rec = &r.record;
        let minute = |k: usize, side: usize| {
            let window: Vec<f64> = rec
                .time
                .iter()
                .zip(&rec.manifold_pressure[side])
                .filter(|(t, _)| (**t / 60.0).floor() as usize == k)
                .map(|(_, p)| *p)
                .collect();
            window.iter().sum::<f64>() / window.len() as f64
        };
        for (side, bound) in [(0, 1e-2), (1, 3e-2)] {
            let first = minute(0, side);
            for k in 1..4 {
                let drift = (minute(k, side) - first) / first;
                println!("air {air_fraction} manifold {side} minute {k}: {drift:+.4}");
                assert!(
                    drift.abs() < bound,
                    "air {air_fraction}, manifold {side}, minute {k}: {drift}"
                );
            }
        }
    }
}
