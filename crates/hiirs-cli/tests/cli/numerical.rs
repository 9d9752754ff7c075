//! Exit code 1 for a numerical failure, for each command that can fail numerically. A road
//! of roughness 1e300 m³ is valid input (a positive number), but its response spectra
//! overflow f64: the model cannot produce a number, and no command may print one. The
//! equivalent-linear model's breakdown on a design beyond it is such a failure too.

use super::helpers::{assert_numerical_error, hiirs, stderr};

/// The `--set` that makes every evaluation overflow.
const OVERFLOW: [&str; 2] = ["--set", "road.roughness=1e300"];

fn with(args: &[&str]) -> Vec<String> {
    args.iter()
        .chain(OVERFLOW.iter())
        .map(|s| s.to_string())
        .collect()
}

fn check(args: &[&str], needle: &str) {
    let all = with(args);
    let refs: Vec<&str> = all.iter().map(String::as_str).collect();
    assert_numerical_error(&refs, needle);
}

#[test]
fn every_command_exits_1_when_the_model_fails_numerically() {
    let dir = tempfile::tempdir().unwrap();
    let out = |name: &str| dir.path().join(name).display().to_string();
    check(&["evaluate", "--suspension", "all"], "did not converge");
    // The initial design already fails: a numerical failure, not bad input.
    check(
        &[
            "optimize",
            "--suspension",
            "hiirs",
            "--objective",
            "ride_comfort",
            "--population",
            "4",
            "--generations",
            "1",
        ],
        "the initial design",
    );
    check(
        &["pareto", "--population", "4", "--generations", "1", "-q"],
        "evaluation failed at design",
    );
    check(&["sensitivity", "--trajectories", "2", "-q"], "design 0");
    check(
        &[
            "response",
            "--points",
            "20",
            "-q",
            "--out",
            &out("response"),
        ],
        "not finite",
    );
    // A random road's record is first checked against the linear model, which fails first.
    check(&["simulate", "--duration", "3", "-q"], "did not converge");
    // A deterministic input is not: a sine of 1 km drives the integrator below its step floor.
    check(
        &[
            "simulate",
            "--input",
            "sine",
            "--amplitude",
            "1e3",
            "--duration",
            "1",
            "-q",
        ],
        "integrator failed",
    );
    check(
        &[
            "simulate",
            "--compare",
            "--seeds",
            "2",
            "--duration",
            "3",
            "-q",
        ],
        "did not converge",
    );
    let targets = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/paper-targets.toml"
    );
    check(
        &[
            "calibrate",
            "--targets",
            targets,
            "--generations",
            "1",
            "-q",
        ],
        "case '",
    );
    check(
        &["reproduce", "--quick", "-q", "--out", &out("report")],
        "did not converge",
    );
    // Nothing was written by the failed response run.
    assert!(!dir.path().join("response").join("psd_hiirs.csv").exists());
    // And the same commands succeed on the default road (the failure is the road's).
    let o = hiirs(&["evaluate", "--suspension", "all"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// The equivalent-linear model's breakdown on a design beyond it (a motor of 1e300 m³/rev
/// passes no pressure, and its fixed point reaches a NaN suction RMS) is a numerical failure
/// that says so, not an "invalid parameter" the user never gave.
#[test]
fn the_equivalent_models_breakdown_is_a_numerical_failure_naming_the_model() {
    let args = [
        "evaluate",
        "--suspension",
        "hiirs",
        "--model",
        "equivalent",
        "--set",
        "hiirs.motor_displacement=1e300",
    ];
    assert_numerical_error(
        &args,
        "the equivalent-linear model cannot linearise this design",
    );
    assert!(!stderr(&hiirs(&args)).contains("parameter"));
}
