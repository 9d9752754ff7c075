//! `hiirs evaluate`, `hiirs config` and `hiirs response`: outputs, exit codes and error
//! messages.

use std::path::Path;

use hiirs_report::chart::data_marks;

use super::helpers::{assert_input_error, hiirs, stderr};

#[test]
fn evaluate_json_has_the_documented_keys() {
    let o = hiirs(&["evaluate", "--suspension", "all", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let arr = v.as_array().unwrap();
    assert_eq!(arr.len(), 3);
    for (obj, name) in arr.iter().zip(["ts", "arb", "hiirs"]) {
        assert_eq!(obj["suspension"], name);
        for key in [
            "ride_comfort",
            "road_holding",
            "harvested_power",
            "harvested_power_separate",
            "bounce_acceleration",
            "roll_acceleration",
        ] {
            assert!(obj[key].as_f64().unwrap().is_finite(), "{name}.{key}");
        }
        assert_eq!(obj["parameters"]["hiirs.cylinder_bore"], 0.05);
    }
    assert_eq!(arr[0]["harvested_power"], 0.0);
    assert!(arr[2]["harvested_power"].as_f64().unwrap() > 0.0);
    let one = hiirs(&[
        "evaluate",
        "--suspension",
        "ts",
        "--json",
        "--set",
        "traditional.damping=2438",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&one.stdout).unwrap();
    assert!(v.is_object());
    // The command prints the library's value for the config with --set applied, and that
    // value is the paper's Table 5 TS optimum (1.0254 at C_e = 2438) within docs/model.md §7's
    // stated 3 % gap.
    let mut config = hiirs_config::Config::default();
    config.set("traditional.damping", "2438").unwrap();
    let library = hiirs_study::design::evaluate(&config, hiirs_study::SuspensionKind::Ts).unwrap();
    let printed = v["ride_comfort"].as_f64().unwrap();
    assert_eq!(printed, library.ride_comfort);
    let paper = hiirs_study::paper::T5_TS.j1[1];
    assert!(
        (printed - paper).abs() / paper < 0.03,
        "{printed} vs {paper}"
    );
    let default = hiirs(&["evaluate", "--suspension", "ts", "--json"]);
    let default: serde_json::Value = serde_json::from_slice(&default.stdout).unwrap();
    assert_ne!(
        default["ride_comfort"], v["ride_comfort"],
        "--set was applied"
    );
}

#[test]
fn bad_input_is_a_one_line_error_with_exit_code_2() {
    assert_input_error(
        &["evaluate", "--set", "vehicle.sprung_mass=0"],
        "vehicle.sprung_mass",
    );
    assert_input_error(
        &["evaluate", "--set", "hiirs.cylinder_bor=0.04"],
        "did you mean 'hiirs.cylinder_bore'",
    );
    assert_input_error(
        &["evaluate", "--set", "hiirs.rod_diameter_ratio=1.2"],
        "hiirs.rod_diameter_ratio",
    );
    assert_input_error(&["evaluate", "--set", "road.f_min=0"], "road.f_min");
    assert_input_error(&["evaluate", "--set", "road.f_min=100"], "road.f_max");
    assert_input_error(
        &["evaluate", "--set", "hiirs.bulk_modulus=NaN"],
        "hiirs.bulk_modulus",
    );
    assert_input_error(
        &["evaluate", "--set", "traditional.damping=lots"],
        "expected a number",
    );
    assert_input_error(
        &["evaluate", "--config", "/nonexistent/hiirs.toml"],
        "/nonexistent/hiirs.toml",
    );
    assert_input_error(&["evaluate", "--suspension", "bogus"], "bogus");
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[hiirs\ncylinder_bore = 0.04\n").unwrap();
    assert_input_error(&["evaluate", "--config", bad.to_str().unwrap()], "bad.toml");
    std::fs::write(&bad, "[vehicle]\nsprung_mass = -5\n").unwrap();
    assert_input_error(
        &["evaluate", "--config", bad.to_str().unwrap()],
        "vehicle.sprung_mass",
    );
}

/// `hiirs config` prints the effective configuration: the file and `--set` applied and
/// validated, so an unknown key or a bad value is an input error.
#[test]
fn config_prints_the_effective_configuration() {
    let o = hiirs(&["config", "--set", "traditional.damping=2438"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.lines().any(|l| l.starts_with("damping = 2438.0")),
        "{text}"
    );
    assert_input_error(&["config", "--set", "foo=1"], "unknown key 'foo'");
    assert_input_error(
        &["config", "--set", "vehicle.sprung_mass=0"],
        "vehicle.sprung_mass",
    );
}

/// A reader that closes the pipe early ends the command quietly with exit code 0.
#[test]
fn a_closed_stdout_pipe_exits_0_quietly() {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_hiirs"))
        .args(["config"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // close the read end before the command writes
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
}

#[test]
fn default_config_round_trips_through_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("default.toml");
    let printed = hiirs(&["config"]);
    assert!(printed.status.success());
    std::fs::write(&path, &printed.stdout).unwrap();
    let a = hiirs(&["evaluate", "--json", "--config", path.to_str().unwrap()]);
    let b = hiirs(&["evaluate", "--json"]);
    assert!(a.status.success(), "{}", stderr(&a));
    assert_eq!(a.stdout, b.stdout);
}

#[test]
fn batch_reports_bad_rows_and_writes_the_others() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("designs.csv");
    let out = dir.path().join("results.csv");
    std::fs::write(
        &input,
        "hiirs.external_resistance,hiirs.cylinder_bore,hiirs.motor_displacement\n\
         10,0.05,2e-5\n\
         203,0.036,7.3e-5\n\
         5,-0.04,2e-5\n\
         162,0.043,abc\n\
         4.52,0.039,1e-4\n",
    )
    .unwrap();
    let o = hiirs(&[
        "evaluate",
        "--suspension",
        "hiirs",
        "--batch",
        input.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("line 4") && err.contains("hiirs.cylinder_bore"),
        "{err}"
    );
    assert!(
        err.contains("line 5") && err.contains("hiirs.motor_displacement"),
        "{err}"
    );
    let mut reader = csv::Reader::from_path(&out).unwrap();
    let header = reader.headers().unwrap().clone();
    assert!(header.iter().any(|h| h == "ride_comfort") && header.iter().any(|h| h == "error"));
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 5);
    let j1 = header.iter().position(|h| h == "ride_comfort").unwrap();
    let single = hiirs(&["evaluate", "--suspension", "hiirs", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&single.stdout).unwrap();
    let first: f64 = rows[0][j1].parse().unwrap();
    assert_eq!(first, v["ride_comfort"].as_f64().unwrap());
    assert!(rows[2][j1].is_empty() && rows[3][j1].is_empty());
    assert!(!rows[4][j1].is_empty());
    // A column given twice is refused, naming it.
    std::fs::write(
        &input,
        "hiirs.cylinder_bore,hiirs.cylinder_bore\n0.04,0.05\n",
    )
    .unwrap();
    assert_input_error(
        &["evaluate", "--batch", input.to_str().unwrap()],
        "column 'hiirs.cylinder_bore' is given twice",
    );
    // An unknown column fails the whole file at once, with a suggestion.
    std::fs::write(&input, "hiirs.bore\n0.04\n").unwrap();
    assert_input_error(
        &["evaluate", "--batch", input.to_str().unwrap()],
        "hiirs.bore",
    );
    assert_input_error(
        &["evaluate", "--batch", "/nonexistent/designs.csv"],
        "/nonexistent/designs.csv",
    );
}

/// Whether the chart draws `points` points in each of the series colours `series` (the data,
/// not only the axes: [`data_marks`]).
fn draws_series(path: &Path, series: &[usize], points: usize) -> bool {
    let marks = data_marks(&std::fs::read_to_string(path).unwrap());
    series.iter().all(|&k| marks[k].line_points >= points)
}

#[test]
fn response_writes_csv_and_svg_for_every_suspension() {
    let dir = tempfile::tempdir().unwrap();
    let o = hiirs(&[
        "response",
        "--suspension",
        "all",
        "--out",
        dir.path().to_str().unwrap(),
        "--points",
        "200",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for name in ["ts", "arb", "hiirs"] {
        let psd = dir.path().join(format!("psd_{name}.csv"));
        let mut r = csv::Reader::from_path(&psd).unwrap();
        assert_eq!(r.records().count(), 200);
        assert!(dir.path().join(format!("frf_{name}.csv")).exists());
    }
    // One curve of 200 points per suspension; the motor flow of the HIIRS only (its colour
    // is the third).
    for (svg, series) in [
        ("bounce_acceleration_psd.svg", &[0, 1, 2][..]),
        ("roll_acceleration_psd.svg", &[0, 1, 2]),
        ("tire_load_psd.svg", &[0, 1, 2]),
        ("left_wheel_right_road.svg", &[0, 1, 2]),
        ("motor_flow_psd.svg", &[2]),
    ] {
        assert!(draws_series(&dir.path().join(svg), series, 200), "{svg}");
    }
}

/// The trapezoidal integral of column `name` of a PSD table over its frequencies.
fn band_integral(table: &csv::StringRecord, rows: &[csv::StringRecord], name: &str) -> f64 {
    let col = table
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    let value = |r: &csv::StringRecord, k: usize| r[k].parse::<f64>().unwrap();
    rows.windows(2)
        .map(|w| {
            0.5 * (value(&w[0], col) + value(&w[1], col)) * (value(&w[1], 0) - value(&w[0], 0))
        })
        .sum()
}

/// The linear model's chamber-pressure PSDs in `hiirs response` integrate over the band to
/// the squares of the RMS that `hiirs evaluate` reports; the TS and ARB have no chambers.
#[test]
fn response_chamber_pressure_psds_integrate_to_the_evaluated_rms() {
    let dir = tempfile::tempdir().unwrap();
    let o = hiirs(&[
        "response",
        "--out",
        dir.path().to_str().unwrap(),
        "--points",
        "4000",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = super::helpers::json(&hiirs(&["evaluate", "--suspension", "hiirs", "--json"]));
    let sigma: Vec<f64> = v["chamber_pressure_rms"]
        .as_array()
        .expect("chamber_pressure_rms")
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let mut r = csv::Reader::from_path(dir.path().join("psd_hiirs.csv")).unwrap();
    let header = r.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    for (k, chamber) in ["left_1", "left_2", "right_1", "right_2"]
        .iter()
        .enumerate()
    {
        let integral = band_integral(&header, &rows, &format!("chamber_pressure_{chamber}"));
        let expected = sigma[k] * sigma[k];
        assert!(expected > 0.0);
        assert!(
            (integral / expected - 1.0).abs() < 0.01,
            "chamber {chamber}: ∫PSD = {integral:.4e} Pa², σ² = {expected:.4e} Pa²"
        );
    }
    for name in ["ts", "arb"] {
        let mut r = csv::Reader::from_path(dir.path().join(format!("psd_{name}.csv"))).unwrap();
        assert!(
            !r.headers()
                .unwrap()
                .iter()
                .any(|h| h.starts_with("chamber")),
            "{name}"
        );
    }
    assert!(draws_series(
        &dir.path().join("chamber_pressure_psd.svg"),
        &[0, 1, 2, 3],
        3000
    ));
}
