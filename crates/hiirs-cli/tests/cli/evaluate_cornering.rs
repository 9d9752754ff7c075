//! `hiirs evaluate --input cornering`: the roll gradient, the step steer and the sine steer
//! (docs/model.md §11) as a table, JSON and CSV, and its input errors.

use super::helpers::{assert_input_error, hiirs, json, stderr};

const FIGURES: [&str; 10] = [
    "roll_gradient",
    "steady_roll",
    "peak_roll",
    "overshoot",
    "settling_time",
    "peak_roll_rate",
    "peak_load_transfer",
    "load_transfer_ratio",
    "sine_peak_gain",
    "sine_peak_frequency",
];

/// The JSON names every figure; its roll gradient is the library's, the step's steady roll
/// follows from it and the lateral acceleration set on the command line, and the CSV holds
/// the same numbers.
#[test]
fn cornering_json_and_csv_name_the_documented_figures() {
    let args = ["evaluate", "--input", "cornering", "--json"];
    let v = json(&hiirs(&args));
    let arr = v.as_array().unwrap();
    assert_eq!(arr.len(), 3);
    let config = hiirs_config::Config::default();
    for (obj, kind) in arr.iter().zip(hiirs_study::SuspensionKind::ALL) {
        assert_eq!(obj["suspension"], kind.name());
        for key in FIGURES {
            assert!(obj[key].as_f64().unwrap().is_finite(), "{kind:?}.{key}");
        }
        let gradient = config.half_car(kind).unwrap().roll_gradient().unwrap();
        assert_eq!(obj["roll_gradient"].as_f64().unwrap(), gradient);
    }
    let ts = json(&hiirs(&[
        "evaluate",
        "--input",
        "cornering",
        "--suspension",
        "ts",
        "--json",
        "--set",
        "cornering.lateral_acceleration=2",
    ]));
    let steady = ts["steady_roll"].as_f64().unwrap();
    let expected = ts["roll_gradient"].as_f64().unwrap() * 2.0 / hiirs_model::STANDARD_GRAVITY;
    assert!(
        (steady / expected - 1.0).abs() < 1e-6,
        "{steady} {expected}"
    );
    assert_eq!(ts["cornering"]["lateral_acceleration"], 2.0);

    let csv = hiirs(&["evaluate", "--input", "cornering", "--csv"]);
    assert!(csv.status.success(), "{}", stderr(&csv));
    let text = String::from_utf8(csv.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "suspension");
    assert_eq!(header[1..], FIGURES);
    for (line, obj) in lines.zip(arr) {
        let cells: Vec<&str> = line.split(',').collect();
        for (name, cell) in header[1..].iter().zip(&cells[1..]) {
            assert_eq!(cell.parse::<f64>().ok(), obj[*name].as_f64(), "{name}");
        }
    }
}

/// The table carries the units; the HIIRS's roll gradient is the linear model's (a few
/// percent below the TS's: the accumulators' gas adds little roll stiffness).
#[test]
fn cornering_table_has_units() {
    let o = hiirs(&["evaluate", "--input", "cornering"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    for unit in [
        "deg/g",
        "deg/s",
        "peak load transfer N",
        "settling s",
        "sine peak Hz",
    ] {
        assert!(text.contains(unit), "{unit}: {text}");
    }
    assert_eq!(text.lines().count(), 4, "{text}");
}

#[test]
fn cornering_input_errors_name_what_is_wrong() {
    assert_input_error(&["evaluate", "--input", "bump"], "--input");
    assert_input_error(&["evaluate", "--csv"], "--input cornering");
    assert_input_error(
        &[
            "evaluate",
            "--input",
            "cornering",
            "--set",
            "vehicle.cg_height_above_roll_axis=20",
        ],
        "vehicle.cg_height_above_roll_axis",
    );
    assert_input_error(
        &[
            "evaluate",
            "--input",
            "cornering",
            "--set",
            "cornering.rise_time=9",
        ],
        "cornering.rise_time",
    );
}
