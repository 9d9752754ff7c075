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
