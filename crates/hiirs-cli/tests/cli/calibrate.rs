//! `hiirs calibrate` as a process: the outputs it writes and its input errors. The library
//! tests (recovery, identifiability, targets validation) are in hiirs-study's
//! tests/calibrate.rs.

use hiirs_config::Config;

use super::helpers::{hiirs, stderr, write};

#[test]
fn command_writes_a_loadable_config_and_json_with_the_seed() {
    let dir = tempfile::tempdir().unwrap();
    let targets = write(
        dir.path(),
        "t.toml",
        "[[case]]\nname = \"a\"\ndesign = { hiirs.external_resistance = 5 }\n\
         measured = { ride_comfort = 1.5, road_holding = 2600 }\n\
         [[case]]\nname = \"b\"\ndesign = { hiirs.external_resistance = 50 }\n\
         measured = { ride_comfort = 1.2, road_holding = 2900 }\n",
    );
    let out = dir.path().join("out");
    let o = hiirs(&[
        "calibrate",
        "--targets",
        &targets,
        "--parameters",
        "hiirs.check_valve_resistance,hiirs.accumulator_valve_resistance",
        "--generations",
        "3",
        "--seed",
        "11",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["seed"], 11);
    assert_eq!(v["parameters"].as_array().unwrap().len(), 2);
    assert_eq!(v["residuals"].as_array().unwrap().len(), 4);
    assert!(v["singular_directions"].is_array() && v["correlation"].is_array());
    let config = out.join("calibrated.toml");
    let text = std::fs::read_to_string(&config).unwrap();
    assert!(text.contains("seed 11"), "{text}");
    let saved: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("calibration.json")).unwrap())
            .unwrap();
    assert_eq!(saved["seed"], 11);
    let fitted = v["parameters"][0]["value"].as_f64().unwrap();
    let loaded = Config::load(&config).unwrap();
    assert_eq!(loaded.get("hiirs.check_valve_resistance").unwrap(), fitted);
    // The file works with --config.
    let o = hiirs(&[
        "evaluate",
        "--suspension",
        "hiirs",
        "--config",
        config.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Text output names the flagged status column and the residual table.
    let o = hiirs(&["calibrate", "--targets", &targets, "--generations", "0"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("seed 2023") && text.contains("error (fit)"),
        "{text}"
    );
}

#[test]
fn command_input_errors_exit_2_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let bad = write(
        dir.path(),
        "bad.toml",
        "[[case]]\nname = \"a\"\nmeasured = { roll_acc = 1 }\n",
    );
    let good = write(
        dir.path(),
        "good.toml",
        "[[case]]\nname = \"a\"\nmeasured = { roll_acceleration = 1 }\n",
    );
    for (args, needle) in [
        (
            vec!["calibrate", "--targets", "/nonexistent/t.toml"],
            "cannot read",
        ),
        (
            vec!["calibrate", "--targets", bad.as_str()],
            "unknown index 'roll_acc'",
        ),
        (
            vec![
                "calibrate",
                "--targets",
                good.as_str(),
                "--parameters",
                "hiirs.nope",
            ],
            "unknown key 'hiirs.nope'",
        ),
        (
            vec![
                "calibrate",
                "--targets",
                good.as_str(),
                "--bounds",
                "hiirs.pipe_length=3:1",
            ],
            "lower < upper",
        ),
        (
            vec![
                "calibrate",
                "--targets",
                good.as_str(),
                "--bounds",
                "hiirs.pipe_length",
            ],
            "KEY=LO:HI",
        ),
    ] {
        let o = hiirs(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    }
}
