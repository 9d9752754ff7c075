//! `hiirs optimize` and `hiirs pareto` as processes: resume, the JSON structure and the exit
//! codes. The optimisations themselves are tested in hiirs-study's tests/optimize.rs.

use std::path::Path;

use super::helpers::{assert_input_error, hiirs, json, stderr};

#[test]
fn a_resumed_pareto_run_ends_bit_identically_to_an_uninterrupted_one() {
    let dir = tempfile::tempdir().unwrap();
    let cp = dir.path().join("nsga2.json");
    let cp = cp.to_str().unwrap();
    let small = ["pareto", "--population", "8", "--json", "--quiet"];
    let whole = json(&hiirs(&[&small[..], &["--generations", "6"]].concat()));
    let part = json(&hiirs(
        &[&small[..], &["--generations", "3", "--checkpoint", cp]].concat(),
    ));
    assert_eq!(part["evaluations"], 8 * 4);
    let resumed = json(&hiirs(
        &[&small[..], &["--generations", "6", "--resume", cp]].concat(),
    ));
    assert_eq!(resumed["front"], whole["front"]);
    assert_eq!(resumed["hypervolume_history"], whole["hypervolume_history"]);
    assert_eq!(resumed["evaluations"], whole["evaluations"]);
}

#[test]
fn json_outputs_have_the_documented_structure() {
    let v = json(&hiirs(&[
        "optimize",
        "--suspension",
        "arb",
        "--objective",
        "ride_comfort",
        "--population",
        "8",
        "--generations",
        "3",
        "--json",
    ]));
    assert_eq!(v["suspension"], "arb");
    assert_eq!(v["objective"], "ride_comfort");
    assert_eq!(v["seed"], 2023);
    assert_eq!(v["evaluations"], 8 * 4);
    for part in ["initial", "best"] {
        let design = v[part]["design"].as_object().unwrap();
        assert_eq!(design.len(), 2);
        assert!(design["traditional.damping"].is_f64());
        assert!(design["anti_roll_bar.stiffness"].is_f64());
        for key in ["ride_comfort", "road_holding", "roll_acceleration"] {
            assert!(
                v[part]["indices"][key].as_f64().unwrap() > 0.0,
                "{part}.{key}"
            );
        }
    }
    assert_eq!(v["initial"]["design"]["traditional.damping"], 3800.0);
    assert_eq!(v["paper"]["design"]["anti_roll_bar.stiffness"], 47441.0);

    // Harvested power is maximised, reported positive.
    let v = json(&hiirs(&[
        "optimize",
        "--suspension",
        "hiirs",
        "--objective",
        "harvested_power",
        "--population",
        "8",
        "--generations",
        "2",
        "--json",
        "--log-space",
    ]));
    let best = v["best"]["indices"]["harvested_power"].as_f64().unwrap();
    assert!(best >= v["initial"]["indices"]["harvested_power"].as_f64().unwrap());
    assert_eq!(v["variables"][0]["log"], true, "R spans 2.8 decades");
    assert_eq!(v["variables"][1]["log"], false, "D_c spans a factor 7");
    // The one log-space rule is upper/lower > 10: q_m (5e-6 to 1e-4, a factor 20) too.
    assert_eq!(v["variables"][2]["log"], true, "q_m spans a factor 20");

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("front");
    let v = json(&hiirs(&[
        "pareto",
        "--population",
        "8",
        "--generations",
        "2",
        "--seed",
        "5",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert_eq!(v["seed"], 5);
    assert_eq!(v["evaluations"], 8 * 3);
    let front = v["front"].as_array().unwrap();
    assert!(!front.is_empty());
    assert!(front[0]["design"]["hiirs.cylinder_bore"].is_f64());
    assert!(front[0]["indices"]["harvested_power"].as_f64().unwrap() > 0.0);
    for key in ["ride_comfort", "road_holding", "harvested_power"] {
        assert!(v["extremes"][key]["design"]["hiirs.motor_displacement"].is_f64());
    }
    // The normalised hypervolume is a share of the box, and it is the last of its history.
    let hv = v["hypervolume"].as_f64().unwrap();
    assert!(hv > 0.0 && hv <= 1.0, "{hv}");
    let history = v["hypervolume_history"].as_array().unwrap();
    assert_eq!(history.len(), 3, "generations 0, 1, 2");
    assert_eq!(history.last().unwrap()["hypervolume"].as_f64().unwrap(), hv);
    for file in [
        "front.csv",
        "front.json",
        "extremes.csv",
        "pareto_3d.svg",
        "pareto_j1_j2.svg",
        "pareto_j1_j3.svg",
        "pareto_j2_j3.svg",
        "bounce_acceleration_psd.svg",
        "roll_acceleration_psd.svg",
        "tire_load_psd.svg",
        "power.csv",
        "power.svg",
        "hypervolume.csv",
        "hypervolume.svg",
    ] {
        assert!(Path::new(&out.join(file)).is_file(), "{file}");
    }
    let csv = std::fs::read_to_string(out.join("front.csv")).unwrap();
    assert!(csv.starts_with("hiirs.external_resistance,"), "{csv}");
    assert!(csv.lines().nth(1).unwrap().ends_with(",5"), "seed column");
}

#[test]
fn bad_input_exits_with_code_2_and_one_line() {
    fn with<'a>(extra: &[&'a str]) -> Vec<&'a str> {
        let opt = [
            "optimize",
            "--suspension",
            "ts",
            "--objective",
            "ride_comfort",
        ];
        [&opt[..], extra].concat()
    }
    assert_input_error(
        &["optimize", "--suspension", "ts", "--objective", "comfort"],
        "comfort",
    );
    assert_input_error(
        &with(&["--variables", "traditional.dampin"]),
        "traditional.damping",
    );
    assert_input_error(
        &with(&["--bounds", "traditional.damping=5000:1000"]),
        "lower bound",
    );
    assert_input_error(
        &with(&["--bounds", "hiirs.cylinder_bore=0.01:0.02"]),
        "not among the design variables",
    );
    assert_input_error(&with(&["--population", "3"]), "--population 3");
    assert_input_error(&with(&["--generations", "0"]), "--generations 0");
    assert_input_error(
        &[
            "optimize",
            "--suspension",
            "ts",
            "--objective",
            "harvested_power",
        ],
        "harvested_power",
    );
    assert_input_error(
        &with(&["--variables", "hiirs.pipe_diameter"]),
        "no default range",
    );
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.json");
    assert_input_error(
        &with(&["--resume", missing.to_str().unwrap()]),
        "no such file",
    );
    let corrupt = dir.path().join("corrupt.json");
    std::fs::write(&corrupt, "{ not json").unwrap();
    assert_input_error(
        &with(&["--resume", corrupt.to_str().unwrap()]),
        "corrupt.json",
    );
    // A checkpoint of one case refused by another: same shape, other objective; other shape.
    let cp = dir.path().join("ts.json");
    let cp = cp.to_str().unwrap();
    let o = hiirs(&with(&[
        "--population",
        "6",
        "--generations",
        "2",
        "--checkpoint",
        cp,
    ]));
    assert!(o.status.success(), "{}", stderr(&o));
    assert_input_error(
        &[
            "optimize",
            "--suspension",
            "ts",
            "--objective",
            "road_holding",
            "--population",
            "6",
            "--resume",
            cp,
        ],
        "another objective",
    );
    assert_input_error(
        &[
            "optimize",
            "--suspension",
            "hiirs",
            "--objective",
            "ride_comfort",
            "--population",
            "6",
            "--resume",
            cp,
        ],
        "checkpoint",
    );
    assert_input_error(
        &with(&["--population", "8", "--resume", cp]),
        "settings differ",
    );
    assert_input_error(&["pareto", "--population", "2"], "--population 2");
    assert_input_error(&["pareto", "--resume", cp], "checkpoint");
}

/// Issue 15 item 6: one rule for bounds in every command, checked before the search starts
/// (unchecked, a range reaching below zero would start the search and then fail with exit 1
/// at the first negative bore).
#[test]
fn bounds_the_config_refuses_are_refused_up_front() {
    let o = hiirs(&[
        "optimize",
        "--suspension",
        "hiirs",
        "--objective",
        "ride_comfort",
        "--bounds",
        "hiirs.cylinder_bore=-0.05:0.05",
        "--population",
        "6",
        "--generations",
        "1",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("hiirs.cylinder_bore") && err.contains("-0.05"),
        "{err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
}

/// `hiirs optimize --checkpoint` then `--resume` ends bit-identically to one uninterrupted
/// run (the JSON printed is the same byte for byte, but for nothing), and resuming a
/// checkpoint that already reached the target generation returns its result without
/// evaluating again.
#[test]
fn a_resumed_optimize_run_ends_bit_identically_and_a_finished_one_is_returned() {
    let dir = tempfile::tempdir().unwrap();
    let cp = dir.path().join("ga.json");
    let cp = cp.to_str().unwrap();
    let small = [
        "optimize",
        "--suspension",
        "hiirs",
        "--objective",
        "ride_comfort",
        "--population",
        "6",
        "--json",
        "-q",
    ];
    let run = |extra: &[&str]| hiirs(&[&small[..], extra].concat());
    let whole = run(&["--generations", "6"]);
    assert!(whole.status.success(), "{}", stderr(&whole));
    let part = json(&run(&["--generations", "3", "--checkpoint", cp]));
    assert_eq!(part["generations"], 3);
    let resumed = run(&["--generations", "6", "--resume", cp, "--seed", "99"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert_eq!(
        String::from_utf8_lossy(&resumed.stdout),
        String::from_utf8_lossy(&whole.stdout),
        "resumed and uninterrupted runs differ"
    );
    // A checkpoint at generation 6 resumed to 6: the same result, no new evaluation.
    let cp6 = dir.path().join("ga6.json");
    let cp6 = cp6.to_str().unwrap();
    let done = json(&run(&["--generations", "6", "--checkpoint", cp6]));
    let again = json(&run(&["--generations", "6", "--resume", cp6]));
    assert_eq!(again, done);
    assert_eq!(again["evaluations"], done["evaluations"]);
    assert_eq!(again["generations"], 6);
}
