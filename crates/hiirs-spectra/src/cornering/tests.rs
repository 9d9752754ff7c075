use super::*;
use hiirs_model::{
    AntiRollBarParams, BarGeometry, HiirsParams, Suspension, TraditionalParams, VehicleParams,
};

fn cars() -> Vec<(&'static str, HalfCar)> {
    let v = VehicleParams::default();
    let bar = |geometry| AntiRollBarParams {
        geometry,
        ..AntiRollBarParams::default()
    };
    let h = HiirsParams::default();
    let empty = HiirsParams {
        hp_precharge_pressure: 2e6,
        lp_precharge_pressure: 2e6,
        ..h
    };
    let t = TraditionalParams::default();
    [
        ("TS", Suspension::Traditional(t)),
        (
            "ARB paper",
            Suspension::AntiRollBar(t, bar(BarGeometry::Paper)),
        ),
        (
            "ARB physical",
            Suspension::AntiRollBar(t, bar(BarGeometry::Physical)),
        ),
        ("HIIRS", Suspension::Hiirs(h)),
        ("HIIRS empty accumulators", Suspension::Hiirs(empty)),
    ]
    .into_iter()
    .map(|(name, s)| (name, HalfCar::new(v, s).unwrap()))
    .collect()
}

/// A step's final value is the steady state: the record's steady roll is the roll gradient
/// times the lateral acceleration, and its steady load transfer the static one. The record
/// is 20 s long: the HIIRS's accumulators, filling through their valves, still creep by 0.2 %
/// at the end of ISO 7401's 4 s (well inside the settling band).
#[test]
fn the_step_settles_at_the_steady_state() {
    let params = CorneringParams {
        duration: 20.0,
        ..CorneringParams::default()
    };
    for (name, car) in cars() {
        let step = step_steer(&car, &params).unwrap();
        let expected =
            car.roll_gradient().unwrap() * params.lateral_acceleration / STANDARD_GRAVITY;
        let ix = step.indices;
        assert!(
            (ix.steady_roll / expected - 1.0).abs() < 1e-6,
            "{name}: {} vs {expected}",
            ix.steady_roll
        );
        let last = step.history.roll.last().unwrap().to_degrees();
        assert!((last / expected - 1.0).abs() < 1e-6, "{name}: {last}");
        let load =
            car.lateral_response(0.0).unwrap().load_transfer.re * params.lateral_acceleration;
        let ratio = load / inner_wheel_load(&car);
        assert!(
            (ix.load_transfer_ratio / ratio - 1.0).abs() < 1e-6,
            "{name}"
        );
        assert!(ix.peak_roll >= ix.steady_roll && ix.settling_time > params.rise_time);
        assert!(ix.settling_time < params.duration, "{name}: {ix:?}");
        println!("{name}: {ix:?}");
    }
    let hiirs = &cars()[3].1;
    let iso = step_steer(hiirs, &CorneringParams::default())
        .unwrap()
        .indices;
    let expected = hiirs.roll_gradient().unwrap() * 4.0 / STANDARD_GRAVITY;
    let creep = 1.0 - iso.steady_roll / expected;
    assert!(creep > 1e-4 && creep < 0.05, "{creep}");
}

/// The TS car's equations of motion written out by hand, `M ÿ + C ẏ + K_c y = f(t)` with
/// `K_c` the stiffness less `M g h` on `θ` and `f = [0, 0, 0, M h a_y(t)]` (docs/model.md
/// §11), integrated by RK4 at 0.1 ms: the transform's record agrees with it to 1e-6 of each
/// output's largest value.
#[test]
fn ts_step_equals_a_direct_time_integration() {
    let v = VehicleParams::default();
    let c_e = TraditionalParams::default().damping;
    let car = HalfCar::new(
        v,
        Suspension::Traditional(TraditionalParams { damping: c_e }),
    )
    .unwrap();
    let params = CorneringParams::default();
    let step = step_steer(&car, &params).unwrap();

    let (s, b) = (v.left, v.left.strut_distance);
    let (m, h) = (v.sprung_mass, v.cg_height_above_roll_axis);
    let g_l = [1.0, 0.0, -1.0, b];
    let g_r = [0.0, 1.0, -1.0, -b];
    let mut k = [[0.0; 4]; 4];
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            let struts = g_l[i] * g_l[j] + g_r[i] * g_r[j];
            k[i][j] = s.spring_stiffness * struts;
            c[i][j] = c_e * struts;
        }
    }
    k[0][0] += s.tire_stiffness;
    k[1][1] += s.tire_stiffness;
    k[3][3] -= m * STANDARD_GRAVITY * h;
    c[0][0] += s.tire_damping;
    c[1][1] += s.tire_damping;
    let mass = [s.unsprung_mass, s.unsprung_mass, m, v.roll_inertia];
    let rate = |t: f64, x: &[f64; 8]| -> [f64; 8] {
        let mut dx = [0.0; 8];
        for i in 0..4 {
            dx[i] = x[4 + i];
            let mut force = if i == 3 {
                m * h * params.acceleration_at(t)
            } else {
                0.0
            };
            for j in 0..4 {
                force -= k[i][j] * x[j] + c[i][j] * x[4 + j];
            }
            dx[4 + i] = force / mass[i];
        }
        dx
    };
    let load = |t: f64, x: &[f64; 8]| {
        let n = |w: usize| -s.tire_stiffness * x[w] - s.tire_damping * x[4 + w];
        0.5 * (n(0) - n(1)) + m * params.acceleration_at(t) * v.roll_centre_height / (2.0 * b)
    };
    let dt = 1e-4;
    let per_sample = 10;
    let mut x = [0.0; 8];
    let mut t = 0.0;
    let hist = &step.history;
    let peak = |y: &[f64]| y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scale = [
        peak(&hist.roll),
        peak(&hist.roll_rate),
        peak(&hist.load_transfer),
    ];
    let mut worst = [0.0f64; 3];
    for sample in 0..hist.roll.len() {
        let direct = [x[3], x[7], load(t, &x)];
        let fft = [
            hist.roll[sample],
            hist.roll_rate[sample],
            hist.load_transfer[sample],
        ];
        for q in 0..3 {
            worst[q] = worst[q].max((direct[q] - fft[q]).abs() / scale[q]);
        }
        for _ in 0..per_sample {
            let add = |x: &[f64; 8], d: &[f64; 8], f: f64| std::array::from_fn(|i| x[i] + f * d[i]);
            let k1 = rate(t, &x);
            let k2 = rate(t + 0.5 * dt, &add(&x, &k1, 0.5 * dt));
            let k3 = rate(t + 0.5 * dt, &add(&x, &k2, 0.5 * dt));
            let k4 = rate(t + dt, &add(&x, &k3, dt));
            x = std::array::from_fn(|i| {
                x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
            t += dt;
        }
    }
    assert!(worst.iter().all(|w| *w < 1e-6), "{worst:?}");
}

/// A jump in the lateral acceleration (zero rise time) settles at the same steady state and
/// overshoots more than the ISO ramp.
#[test]
fn a_jump_overshoots_more_than_the_ramp() {
    let car = &cars()[0].1;
    let ramp = CorneringParams::default();
    let jump = CorneringParams {
        rise_time: 0.0,
        ..ramp
    };
    let jumped = step_steer(car, &jump).unwrap();
    let (a, b) = (step_steer(car, &ramp).unwrap().indices, jumped.indices);
    assert!((a.steady_roll / b.steady_roll - 1.0).abs() < 1e-6);
    // The roll starts from rest: no ringing of the jump before or after it.
    let start = jumped.history.roll[0].to_degrees();
    assert!(start.abs() < 1e-8 * b.steady_roll, "{start}");
    assert!(
        b.overshoot > a.overshoot && b.peak_roll_rate > a.peak_roll_rate,
        "{a:?} {b:?}"
    );
}

/// The sine steer starts near the steady gradient in phase with the input (the HIIRS's
/// accumulators, not yet filled at 0.1 Hz, stiffen it by 2 %). The springs' roll mode
/// (TS, ARB) peaks at its resonance and lags by more than 90° beyond it; the HIIRS's struts
/// damp the roll mode past its resonance (no overshoot in the step), so its gain is largest
/// at the grid's lowest frequency.
#[test]
fn sine_steer_peaks_at_the_roll_resonance() {
    for (name, car) in cars() {
        let sine = sine_steer(&car, &SineSteerGrid::default()).unwrap();
        let steady = car.roll_gradient().unwrap();
        assert!((sine.gain[0] / steady - 1.0).abs() < 0.03, "{name}");
        assert!(sine.phase[0].abs() < 8.0, "{name}: {}", sine.phase[0]);
        let grid_max = sine.gain.iter().fold(0.0f64, |m, g| m.max(*g));
        assert!(
            sine.peak_gain >= grid_max && sine.peak_gain < 1.001 * grid_max,
            "{name}"
        );
        if name.starts_with("HIIRS") {
            assert!(*sine.gain.last().unwrap() < 0.5 * sine.gain[0], "{name}");
            assert_eq!(sine.peak_frequency, 0.1, "{name}");
        } else {
            assert!(
                sine.peak_frequency > 1.5 && sine.peak_frequency < 3.5,
                "{name}"
            );
            assert!(*sine.phase.last().unwrap() < -90.0, "{name}");
        }
        println!(
            "{name}: peak {} deg/g at {} Hz",
            sine.peak_gain, sine.peak_frequency
        );
    }
    let bad = SineSteerGrid {
        points: 1,
        ..SineSteerGrid::default()
    };
    assert!(sine_steer(&cars()[0].1, &bad).is_err());
}
