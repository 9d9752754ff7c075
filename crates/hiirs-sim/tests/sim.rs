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
        assert!(e.input > 0.0);
        assert!(e.relative_residual.abs() < 1e-3, "{e:?}");
        // Harvested power stays below what the struts take from the car.
        assert!(e.harvested <= e.dissipated + e.harvested);
    }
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

/// With the valves' cracking pressure removed, a small harmonic stroke (2 mm) of one strut
/// gives a first-harmonic impedance whose real part (the effective damping) is within 35 %
/// of the linear model's strut impedance (MODEL.md §4) over 1–8 Hz; measured: +25 % at
/// 1 Hz, +20 % at 3 Hz, +8 % at 8 Hz. The gap is not an integration error (it is the same at
/// rtol 1e-5 and 1e-7 once the manifolds' mean pressures have settled, which takes ~10 s):
/// behind the rectifier the accumulators only smooth the rectified flow, so the motor's mean
/// pressure drop reaches the strut as a force switching with the sign of the velocity
/// (Coulomb-like), whereas in the linear chain the accumulator shunts bypass part of the
/// fundamental flow around the motor. See `docs/nonlinear.md`.
#[test]
fn hiirs_small_amplitude_impedance_is_close_to_the_linear_one() {
    let h = HiirsParams::default();
    let nl = NonlinearParams {
        cracking_pressure: 0.0,
        valve_transition: 1e3,
        ..NonlinearParams::default()
    };
    let chain = HydraulicChain::new(&h).unwrap();
    for f in [1.0f64, 3.0, 8.0] {
        let settle = (12.0 * f).ceil() as usize;
        let (z, e) = rig_impedance(&h, &nl, f, 0.002, [1.0, 0.0], settle, 4).unwrap();
        let lin = chain
            .strut(2.0 * std::f64::consts::PI * f)
            .unwrap()
            .impedance;
        println!(
            "{f} Hz: nonlinear z = {:.0} {:+.0}i, linear z = {:.0} {:+.0}i, energy residual {:.2e}",
            z[0][0], z[0][1], lin.re, lin.im, e.relative_residual
        );
        assert!((z[0][0] / lin.re - 1.0).abs() < 0.35, "{f} Hz");
        assert!(z[0][0] > 0.0);
        assert!(e.relative_residual.abs() < 0.01);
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
        let e = simulate(&hiirs(sine), None).unwrap_err().to_string();
        assert!(e.contains("frequency") && e.contains("steps"), "{e}");
        let mut s = hiirs(InputSpec::Road);
        if let Suspension::Hiirs(h) = &mut s.suspension {
            h.bulk_modulus = 1e15;
        }
        let e = simulate(&s, None).unwrap_err().to_string();
        assert!(e.contains("hiirs.bulk_modulus") && !e.contains('\n'), "{e}");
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

    #[test]
    fn the_step_estimate_bounds_the_measured_steps() {
        // An upper bound of the work, within a factor of a few (not a timing test: steps are
        // counted by the integrator).
        let mut s = hiirs(InputSpec::Road);
        s.duration = 2.0;
        s.nonlinear.warmup = 0.5;
        let r = simulate(&s, None).unwrap();
        let e = estimate(&s);
        let steps = (r.stats.steps + r.stats.rejected) as f64;
        assert!(
            e.steps >= steps && e.steps < 5.0 * steps,
            "{} vs {steps}",
            e.steps
        );
    }
}
