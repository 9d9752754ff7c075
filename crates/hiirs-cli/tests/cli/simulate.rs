//! End-to-end tests of `hiirs simulate`.

use super::helpers::{assert_input_error, hiirs, stderr};

#[test]
fn bad_simulate_input_is_a_one_line_exit_2() {
    assert_input_error(&["simulate", "--duration", "0"], "--duration");
    assert_input_error(&["simulate", "--duration", "NaN"], "--duration");
    assert_input_error(
        &["simulate", "--input", "sine", "--frequency", "nan"],
        "--frequency",
    );
    assert_input_error(
        &["simulate", "--set", "simulation.cracking_pressure=-1"],
        "simulation.cracking_pressure",
    );
    // A record shorter than 1/f_min cannot carry the road band.
    assert_input_error(&["simulate", "--duration", "1"], "duration");
}

#[test]
fn simulate_writes_time_histories_plots_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = hiirs(&[
        "simulate",
        "--suspension",
        "hiirs",
        "--duration",
        "3",
        "--seed",
        "7",
        "--set",
        "simulation.warmup=0.5",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["seed"], 7);
    assert_eq!(v["suspension"], "hiirs");
    for key in [
        "ride_comfort",
        "road_holding",
        "harvested_power",
        "motor_speed_mean",
    ] {
        assert!(v["indices"][key].is_number(), "{key}");
    }
    assert!(v["energy"]["relative_residual"].as_f64().unwrap().abs() < 0.01);
    for f in [
        "timeseries.csv",
        "summary.json",
        "acceleration.svg",
        "pressures.svg",
        "motor.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(csv.starts_with("# seed = 7\n"));
    assert!(csv.lines().nth(1).unwrap().contains("p_hp_Pa"));
}

#[test]
fn compare_json_has_linear_nonlinear_and_ci() {
    let o = hiirs(&[
        "simulate",
        "--compare",
        "--seeds",
        "2",
        "--duration",
        "4",
        "--set",
        "simulation.warmup=1",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for kind in ["ts", "hiirs"] {
        for part in ["linear", "nonlinear", "ci"] {
            assert!(v[kind][part]["ride_comfort"].is_number(), "{kind} {part}");
        }
    }
}

/// The indices of one `hiirs simulate --json` run.
fn simulate_json(args: &[&str]) -> serde_json::Value {
    let o = hiirs(&[&["simulate", "--json", "-q"][..], args].concat());
    super::helpers::json(&o)
}

fn index(v: &serde_json::Value, key: &str) -> f64 {
    v["indices"][key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key}"))
}

/// A sine on both tracks through the TS, which is linear: after the transient, the bounce
/// acceleration is a sine of amplitude (2πf)²·|H_b,l + H_b,r|·A = (2πf)²·2|H_b,l|·A (the two
/// tracks excite the bounce alike by symmetry), with H the frequency response of the
/// frequency-domain model: the time integrator against the linear model, independently.
/// A deterministic record starts at rest, so its mean square is the steady one plus the
/// start-up transient's fixed energy over the duration T: two whole-period durations
/// (20 s, 40 s) give the steady value as 2·ms(40) − ms(20).
/// In phase the roll is exactly zero; in anti-phase (HIIRS) the bounce nearly is.
#[test]
fn a_sine_input_matches_the_linear_frequency_response() {
    let (f, a) = (1.0, 0.007);
    let sine = |duration: &str| {
        simulate_json(&[
            "--suspension",
            "ts",
            "--input",
            "sine",
            "--frequency",
            "1",
            "--amplitude",
            "0.007",
            "--duration",
            duration,
        ])
    };
    let (v, long) = (sine("20"), sine("40"));
    assert_eq!(v["input"]["kind"], "sine");
    let config = hiirs_config::Config::default();
    let car = config.half_car(hiirs_model::SuspensionKind::Ts).unwrap();
    let evaluator = config.evaluator().unwrap();
    let h = hiirs_spectra::response_spectra(&car, evaluator.road(), &[f]).unwrap();
    let bounce_left = h.magnitude[2][0][0];
    let w2 = (2.0 * std::f64::consts::PI * f).powi(2);
    let expected_rms = w2 * 2.0 * bounce_left * a / std::f64::consts::SQRT_2;
    let ms = |v: &serde_json::Value| index(v, "bounce_acceleration_rms").powi(2);
    let rms = (2.0 * ms(&long) - ms(&v)).sqrt();
    eprintln!("TS sine 1 Hz: steady bounce RMS {rms:.5} (time domain) vs {expected_rms:.5} (FRF)");
    assert!(
        (rms - expected_rms).abs() / expected_rms < 0.003,
        "{rms} vs {expected_rms}"
    );
    assert_eq!(index(&v, "roll_acceleration_rms"), 0.0, "in phase: no roll");
    assert!(v["energy"]["relative_residual"].as_f64().unwrap().abs() < 1e-3);

    let anti = simulate_json(&[
        "--suspension",
        "hiirs",
        "--input",
        "sine",
        "--frequency",
        "1",
        "--tracks",
        "anti-phase",
        "--duration",
        "5",
        "--set",
        "simulation.warmup=1",
    ]);
    assert_eq!(anti["input"]["tracks"], "antiphase");
    let bounce = index(&anti, "bounce_acceleration_rms");
    let roll_linear = index(&anti, "roll_acceleration_rms") * 0.5 * 1.65;
    assert!(
        roll_linear > 0.05,
        "anti-phase excites the roll: {roll_linear}"
    );
    assert!(
        bounce < 0.01 * roll_linear,
        "bounce {bounce} vs roll·L/2 {roll_linear}"
    );
    assert!(index(&anti, "harvested_power") > 0.0);
}

/// A bump under the left wheel: the left tire load varies more than the right, the energy
/// balances, and the harvested energy is a part of what the road put in.
#[test]
fn a_bump_on_the_left_track_loads_the_left_wheel() {
    let v = simulate_json(&[
        "--suspension",
        "hiirs",
        "--input",
        "bump",
        "--duration",
        "3",
    ]);
    assert_eq!(v["input"]["kind"], "bump");
    assert_eq!(v["input"]["tracks"], "left");
    assert!(index(&v, "road_holding") > 2.0 * index(&v, "road_holding_right"));
    let e = &v["energy"];
    assert!(e["relative_residual"].as_f64().unwrap().abs() < 1e-3);
    let (harvested, input) = (
        e["harvested"].as_f64().unwrap(),
        e["input"].as_f64().unwrap(),
    );
    assert!(
        harvested > 0.0 && harvested < input,
        "{harvested} of {input}"
    );
}

/// `--weighting iso` (the exact ISO 2631-1 filters) changes J1 only: on the same road the
/// unweighted RMS values are identical, and J1 stays near the paper weighting's, which
/// approximates the same filters piecewise.
#[test]
fn iso_weighting_changes_only_the_weighted_index() {
    let args = [
        "--duration",
        "3",
        "--set",
        "simulation.warmup=0.5",
        "--seed",
        "3",
    ];
    let paper = simulate_json(&args);
    let iso = simulate_json(&[&args[..], &["--weighting", "iso"]].concat());
    for key in [
        "bounce_acceleration_rms",
        "roll_acceleration_rms",
        "road_holding",
    ] {
        assert_eq!(index(&paper, key), index(&iso, key), "{key}");
    }
    let (a, b) = (index(&paper, "ride_comfort"), index(&iso, "ride_comfort"));
    eprintln!("J1: paper weighting {a:.4}, ISO filters {b:.4}");
    assert_ne!(a, b);
    assert!((a - b).abs() / a < 0.2, "{a} vs {b}");
}

#[test]
fn a_bad_plot_window_is_a_one_line_exit_2() {
    for bad in [
        "--window=0",
        "--window=-1",
        "--window=nan",
        "--window=inf",
        "--window=100",
        "--window=x",
    ] {
        assert_input_error(&["simulate", "--duration", "20", bad], "--window");
    }
}

/// The plots show a window of the record beside the distributions: every series draws its
/// curve and its histogram, the pressure plot has the vapour and static pressure lines.
#[test]
fn simulate_plots_a_window_beside_the_distributions() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = hiirs(&[
        "simulate",
        "--duration",
        "3",
        "--window",
        "1.5",
        "--set",
        "simulation.warmup=0.5",
        "-q",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let read = |f: &str| std::fs::read_to_string(out.join(f)).unwrap();
    let pressures = read("pressures.svg");
    // 1.5 s at the output rate (512 Hz) is about 770 points, plus the 82 of the outline.
    hiirs_report::chart::check_draws_data(&pressures, 6, 700).unwrap();
    for label in [
        "vapour pressure 1 kPa",
        "static pressure 1.5 MPa",
        "first 1.5 s",
        "distribution, whole record",
    ] {
        assert!(pressures.contains(&format!("\n{label}\n")), "{label}");
    }
    for (f, series) in [
        ("acceleration.svg", 2),
        ("tire_load.svg", 2),
        ("motor.svg", 2),
    ] {
        hiirs_report::chart::check_draws_data(&read(f), series, 700)
            .unwrap_or_else(|e| panic!("{f}: {e}"));
    }
}

#[test]
fn bad_cornering_values_are_a_one_line_exit_2_naming_the_key() {
    for (set, key) in [
        (
            "cornering.lateral_acceleration=-1",
            "cornering.lateral_acceleration",
        ),
        (
            "cornering.lateral_acceleration=nan",
            "cornering.lateral_acceleration",
        ),
        ("cornering.rise_time=9", "cornering.rise_time"),
        ("cornering.settling_band=1.5", "cornering.settling_band"),
        ("cornering.duration=0", "cornering.duration"),
        (
            "vehicle.cg_height_above_roll_axis=-0.1",
            "vehicle.cg_height_above_roll_axis",
        ),
    ] {
        assert_input_error(&["simulate", "--input", "cornering", "--set", set], key);
    }
    // A record shorter than the lateral acceleration's rise, or beyond the step's longest.
    assert_input_error(
        &["simulate", "--input", "cornering", "--duration", "0.1"],
        "--duration",
    );
    assert_input_error(
        &["simulate", "--input", "cornering", "--duration", "700"],
        "--duration",
    );
}

/// The TS's step steer: the JSON's figures under their names, the steady roll and both
/// roll gradients the hand formula's `M h / (K_φ − M g h)` (docs/model.md §11), and the
/// outputs of a simulation with the roll and load-transfer plots and columns.
#[test]
fn simulate_cornering_gives_the_step_steer_and_the_roll_gradients() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("corner");
    let o = hiirs(&[
        "simulate",
        "--input",
        "cornering",
        "--suspension",
        "ts",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let c = &v["cornering"];
    for key in [
        "steady_roll",
        "peak_roll",
        "overshoot",
        "settling_time",
        "peak_roll_rate",
        "peak_load_transfer",
        "load_transfer_ratio",
        "roll_gradient_0_3g",
        "roll_gradient_0_6g",
    ] {
        assert!(c[key].is_number(), "{key}: {c}");
    }
    assert_eq!(c["settled"], true);
    // Table 1's car: K_φ = 2 b² k_s k_t/(k_s + k_t), M h = 1400 × 0.45.
    let (ks, kt, b): (f64, f64, f64) = (112e3, 1200e3, 0.825);
    let k_phi = 2.0 * b * b * ks * kt / (ks + kt);
    let mh: f64 = 1400.0 * 0.45;
    let per_g = (mh * 9.80665 / (k_phi - mh * 9.80665)).to_degrees();
    let steady = c["steady_roll"].as_f64().unwrap();
    assert!((steady / (per_g * 4.0 / 9.80665) - 1.0).abs() < 1e-3, "{c}");
    for key in ["roll_gradient_0_3g", "roll_gradient_0_6g"] {
        let g = c[key].as_f64().unwrap();
        assert!((g / per_g - 1.0).abs() < 1e-3, "{key} {g} vs {per_g}");
    }
    assert_eq!(v["input"]["kind"], "cornering");
    for f in [
        "timeseries.csv",
        "summary.json",
        "roll.svg",
        "load_transfer.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(csv.lines().nth(1).unwrap().contains("load_transfer_N"));
    // The text output names the figures.
    let o = hiirs(&["simulate", "--input", "cornering", "--suspension", "ts"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("steady roll") && text.contains("roll gradient at 0.6 g"),
        "{text}"
    );
}

/// A record too short for a lightly damped car says so, with the record that would resolve
/// it, in the table and the JSON; a well-damped car's record says nothing.
#[test]
fn a_record_too_short_for_its_car_says_so() {
    let loose = ["--suspension", "ts", "--set", "traditional.damping=30"];
    let o = hiirs(&[&["simulate", "-q", "--duration", "60"][..], &loose].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("note: a 60 s record is too short"), "{text}");
    assert!(text.contains("--duration 240"), "{text}");
    let v = simulate_json(&[&["--duration", "60"][..], &loose].concat());
    let r = &v["record_resolution"];
    assert!(r["bounce_acceleration"].as_f64().unwrap() < -0.2, "{r}");
    assert_eq!(r["resolving_period"].as_f64(), Some(240.0), "{r}");
    let o = hiirs(&["simulate", "-q", "--suspension", "ts", "--duration", "60"]);
    assert!(!String::from_utf8_lossy(&o.stdout).contains("too short"));
    let v = simulate_json(&["--suspension", "ts", "--duration", "60"]);
    assert!(v["record_resolution"]["resolving_period"].is_null());
}
