//! `hiirs sensitivity` as a process: determinism, the JSON schema, output files and input
//! errors. The paper's screening itself is tested in hiirs-study's tests/sensitivity.rs.

use hiirs_study::sensitivity::PAPER_PARAMETERS;
use serde_json::Value;

use super::helpers::hiirs;

fn json_of(args: &[&str]) -> (Value, Vec<u8>) {
    let out = hiirs(args);
    assert!(
        out.status.success(),
        "hiirs {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (
        serde_json::from_slice(&out.stdout).expect("valid JSON"),
        out.stdout,
    )
}

#[test]
fn json_is_bit_identical_for_the_same_seed() {
    let args = ["sensitivity", "--json", "--trajectories", "12", "-q"];
    let (_, first) = json_of(&args);
    let (_, second) = json_of(&args);
    assert_eq!(first, second);
    let (_, other) = json_of(&[
        "sensitivity",
        "--json",
        "--trajectories",
        "12",
        "-q",
        "--seed",
        "7",
    ]);
    assert_ne!(first, other);
}

#[test]
fn morris_json_has_the_documented_keys() {
    let (v, _) = json_of(&[
        "sensitivity",
        "--json",
        "--trajectories",
        "6",
        "--seed",
        "5",
    ]);
    assert_eq!(v["method"], "morris");
    assert_eq!(v["seed"], 5);
    assert_eq!(v["trajectories"], 6);
    assert_eq!(v["levels"], 4);
    assert_eq!(v["scale"], "uniform");
    assert_eq!(v["evaluations"], 60);
    let parameters: Vec<&str> = v["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_str().unwrap())
        .collect();
    assert_eq!(
        parameters,
        PAPER_PARAMETERS.iter().map(|p| p.key).collect::<Vec<_>>()
    );
    let results = v["results"].as_object().unwrap();
    assert_eq!(
        results.keys().collect::<Vec<_>>(),
        ["harvested_power", "ride_comfort", "road_holding"]
    );
    for r in results.values() {
        for key in ["mu_star", "sigma", "share", "mu", "mu_star_conf", "rank"] {
            assert_eq!(r[key].as_array().unwrap().len(), 9, "{key}");
        }
        let total: f64 = r["share"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_f64().unwrap())
            .sum();
        assert!((total - 1.0).abs() < 1e-12);
    }
}

#[test]
fn sobol_json_has_the_documented_keys() {
    let (v, _) = json_of(&[
        "sensitivity",
        "--method",
        "sobol",
        "--samples",
        "32",
        "--parameters",
        "hiirs.cylinder_bore,hiirs.external_resistance,hiirs.motor_displacement",
        "--json",
    ]);
    assert_eq!(v["method"], "sobol");
    assert_eq!(v["seed"], 2023);
    assert_eq!(v["samples"], 32);
    assert_eq!(v["evaluations"], 32 * 5);
    for r in v["results"].as_object().unwrap().values() {
        for key in ["s1", "s1_conf", "st", "st_conf"] {
            assert_eq!(r[key].as_array().unwrap().len(), 3, "{key}");
        }
        assert!(r.get("mu_star").is_none());
    }
}

#[test]
fn traditional_suspension_skips_harvested_power() {
    let (v, _) = json_of(&[
        "sensitivity",
        "--suspension",
        "ts",
        "--parameters",
        "traditional.damping,vehicle.spring_stiffness",
        "--bounds",
        "traditional.damping=1000:8000",
        "--bounds",
        "vehicle.spring_stiffness=1e4:4e4",
        "--scale",
        "log",
        "--trajectories",
        "5",
        "--json",
    ]);
    let results = v["results"].as_object().unwrap();
    assert_eq!(
        results.keys().collect::<Vec<_>>(),
        ["ride_comfort", "road_holding"]
    );
    assert_eq!(v["scale"], "log");
    assert_eq!(v["suspension"], "ts");
    // No paper comparison outside the default nine.
    assert!(results["ride_comfort"].get("paper_share").is_none());
}

#[test]
fn out_dir_holds_tables_samples_and_charts() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sens");
    let out_str = out.to_str().unwrap();
    let result = hiirs(&[
        "sensitivity",
        "--trajectories",
        "4",
        "--pool",
        "12",
        "--out",
        out_str,
        "--json",
        "-q",
    ]);
    assert!(result.status.success());
    let written = std::fs::read(out.join("morris.json")).unwrap();
    assert_eq!(
        String::from_utf8(written).unwrap().trim(),
        String::from_utf8(result.stdout).unwrap().trim()
    );
    let samples = std::fs::read_to_string(out.join("samples.csv")).unwrap();
    let mut lines = samples.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("sample,trajectory,seed,hiirs.hp_precharge_pressure"));
    assert!(header.ends_with("ride_comfort,road_holding,harvested_power"));
    assert_eq!(lines.count(), 40);
    let table = std::fs::read_to_string(out.join("morris.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 27);
    assert!(table.lines().next().unwrap().contains("paper_share"));
    let design: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("design.json")).unwrap()).unwrap();
    assert_eq!(design["options"]["optimisation_pool"], 12);
    for objective in ["ride_comfort", "road_holding", "harvested_power"] {
        let svg = std::fs::read_to_string(out.join(format!("morris_{objective}.svg"))).unwrap();
        assert!(svg.contains("<svg") && svg.contains("seed 2023"));
    }
}

#[test]
fn sobol_writes_its_charts() {
    let dir = tempfile::tempdir().unwrap();
    let out_str = dir.path().to_str().unwrap();
    let result = hiirs(&[
        "sensitivity",
        "--method",
        "sobol",
        "--samples",
        "16",
        "--parameters",
        "hiirs.cylinder_bore,hiirs.external_resistance",
        "--out",
        out_str,
        "-q",
    ]);
    assert!(result.status.success());
    let stdout = String::from_utf8(result.stdout).unwrap();
    assert!(stdout.contains("seed 2023") && stdout.contains("ST"));
    for name in [
        "sobol.csv",
        "sobol.json",
        "samples.csv",
        "design.json",
        "sobol_ride_comfort.svg",
        "sobol_road_holding.svg",
        "sobol_harvested_power.svg",
    ] {
        assert!(dir.path().join(name).exists(), "{name}");
    }
}

#[test]
fn table_names_defaults_and_the_paper() {
    let result = hiirs(&["sensitivity", "--trajectories", "4"]);
    assert!(result.status.success());
    let stdout = String::from_utf8(result.stdout).unwrap();
    assert!(stdout.contains("seed 2023"));
    assert!(stdout.contains("paper share"));
    assert!(stdout.contains("D_c"));
    // Standard error is not a terminal here: the summary line, no progress bar.
    let stderr = String::from_utf8(result.stderr).unwrap();
    assert!(stderr.contains("seed 2023 (default)"), "{stderr}");
}

#[test]
fn bad_input_is_one_line_and_exit_code_2() {
    let cases: [(&[&str], &str); 10] = [
        (&["--levels", "3"], "--levels 3"),
        (&["--trajectories", "1"], "--trajectories 1"),
        (
            &["--parameters", "hiirs.cylinder_bor"],
            "did you mean 'hiirs.cylinder_bore'",
        ),
        (
            &["--bounds", "hiirs.cylinder_bore=0.07:0.01"],
            "must be less than",
        ),
        (
            &["--parameters", "hiirs.rod_diameter_ratio"],
            "hiirs.rod_diameter_ratio",
        ),
        (&["--bounds", "hiirs.cylinder_bore"], "KEY=LO:HI"),
        (&["--samples", "64"], "--samples"),
        (&["--pool", "5", "--trajectories", "10"], "--pool 5"),
        (&["--method", "sobol", "--samples", "1"], "--samples 1"),
        (
            &[
                "--parameters",
                "hiirs.cylinder_bore",
                "--bounds",
                "hiirs.cylinder_bore=-1:0.05",
            ],
            "hiirs.cylinder_bore",
        ),
    ];
    for (extra, expected) in cases {
        let mut args = vec!["sensitivity", "--json"];
        args.extend_from_slice(extra);
        let out = hiirs(&args);
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.starts_with("hiirs: "), "{stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn a_failing_design_is_named() {
    // Each bound is valid on its own, but f_min > f_max in some designs of the box.
    let out = hiirs(&[
        "sensitivity",
        "--parameters",
        "road.f_min,road.f_max",
        "--bounds",
        "road.f_min=1:60",
        "--bounds",
        "road.f_max=5:70",
        "--trajectories",
        "10",
        "-q",
    ]);
    let stderr = String::from_utf8(out.stderr).unwrap();
    // The failing design has f_max below f_min: the input is at fault, exit code 2.
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("design "), "{stderr}");
    assert!(stderr.contains("road.f_min=") && stderr.contains("road.f_max="));
}
