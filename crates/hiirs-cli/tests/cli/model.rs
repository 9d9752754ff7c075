//! The HIIRS's frequency-domain model (`hiirs.model`, `--model linear|equivalent`,
//! docs/model.md §10) through every command that evaluates designs: what the JSON says,
//! that the three ways of choosing the model agree, that the choice concerns the HIIRS only,
//! that the equivalent model is the harder circuit docs/nonlinear.md describes, and that bad
//! values are one-line input errors.

use std::collections::BTreeSet;

use serde_json::Value;

use super::helpers::{assert_input_error, hiirs, json, stderr, write};

/// `hiirs evaluate --json` of one suspension with extra arguments.
fn evaluate(suspension: &str, extra: &[&str]) -> Value {
    json(&hiirs(
        &[&["evaluate", "--suspension", suspension, "--json"], extra].concat(),
    ))
}

/// The keys of a JSON object.
fn keys(v: &Value) -> BTreeSet<String> {
    v.as_object().unwrap().keys().cloned().collect()
}

#[test]
fn evaluate_json_names_the_model_and_keeps_its_keys() {
    let linear = evaluate("hiirs", &["--model", "linear"]);
    let equivalent = evaluate("hiirs", &["--model", "equivalent"]);
    assert_eq!(keys(&linear), keys(&equivalent));
    assert_eq!(keys(&linear["parameters"]), keys(&equivalent["parameters"]));
    assert_eq!(linear["model"], "linear");
    assert_eq!(linear["model_iterations"], 0);
    assert_eq!(linear["parameters"]["hiirs.model"], "linear");
    assert_eq!(equivalent["model"], "equivalent");
    assert!(equivalent["model_iterations"].as_u64().unwrap() >= 1);
    assert_eq!(equivalent["parameters"]["hiirs.model"], "equivalent");
    // The default is the linear model.
    assert_eq!(evaluate("hiirs", &[]), linear);
    // The two models give different indices of the same design.
    assert_ne!(linear["ride_comfort"], equivalent["ride_comfort"]);
    for key in ["ride_comfort", "road_holding", "harvested_power"] {
        assert!(equivalent[key].as_f64().unwrap() > 0.0, "{key}");
    }
}

#[test]
fn the_model_concerns_the_hiirs_only() {
    let linear = evaluate("ts", &["--model", "linear"]);
    let equivalent = evaluate("ts", &["--model", "equivalent"]);
    assert_eq!(equivalent["model"], "linear");
    assert_eq!(equivalent["model_iterations"], 0);
    for key in keys(&linear) {
        if key != "parameters" {
            assert_eq!(linear[&key], equivalent[&key], "{key}");
        }
    }
    // The parameters differ in the model's key alone.
    let mut parameters = linear["parameters"].clone();
    parameters["hiirs.model"] = "equivalent".into();
    assert_eq!(parameters, equivalent["parameters"]);
    let all = json(&hiirs(&[
        "evaluate",
        "--suspension",
        "all",
        "--model",
        "equivalent",
        "--json",
    ]));
    let models: Vec<&str> = all
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["model"].as_str().unwrap())
        .collect();
    assert_eq!(models, ["linear", "linear", "equivalent"]);
}

#[test]
fn set_config_file_and_option_choose_the_same_model() {
    let option = evaluate("hiirs", &["--model", "equivalent"]);
    let set = evaluate("hiirs", &["--set", "hiirs.model=equivalent"]);
    assert_eq!(option, set);
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "eq.toml", "[hiirs]\nmodel = \"equivalent\"\n");
    let from_file = evaluate("hiirs", &["--config", &file]);
    assert_eq!(option, from_file);
    // The option overrides the file.
    let back = evaluate("hiirs", &["--config", &file, "--model", "linear"]);
    assert_eq!(back["model"], "linear");
}

#[test]
fn a_bad_model_is_a_one_line_input_error() {
    let o = hiirs(&["evaluate", "--model", "foo"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("model") && err.contains("linear") && err.contains("equivalent"),
        "{err}"
    );
    assert!(
        err.contains("hiirs.model") || err.contains("--model"),
        "{err}"
    );
    assert_input_error(&["evaluate", "--set", "hiirs.model=foo"], "hiirs.model");
    let o = hiirs(&["evaluate", "--set", "hiirs.model=foo"]);
    assert!(stderr(&o).contains("equivalent"), "{}", stderr(&o));
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "bad.toml", "[hiirs]\nmodel = 3\n");
    assert_input_error(&["evaluate", "--config", &file], "hiirs.model");
    let o = hiirs(&["evaluate", "--config", &file]);
    assert!(stderr(&o).contains("equivalent"), "{}", stderr(&o));
}

/// The rectified circuit with the shared motor is harder than the paper's linear chain
/// (docs/nonlinear.md, "HIIRS: the gap and why"): the nonlinear model's J1 of the default
/// HIIRS is 2.430 ± 0.057 m/s² (8 seeds × 60 s), the linear model's about 1.98.
#[test]
fn the_equivalent_default_hiirs_is_harder_than_the_linear_one() {
    let linear = evaluate("hiirs", &[])["ride_comfort"].as_f64().unwrap();
    let equivalent = evaluate("hiirs", &["--model", "equivalent"])["ride_comfort"]
        .as_f64()
        .unwrap();
    assert!(equivalent > linear, "{equivalent} vs {linear}");
    assert!((2.2..=2.9).contains(&equivalent), "{equivalent}");
}

#[test]
fn batch_rows_equal_single_evaluations_of_the_equivalent_model() {
    let dir = tempfile::tempdir().unwrap();
    let bores = ["0.03", "0.04", "0.05"];
    let input = write(
        dir.path(),
        "designs.csv",
        &format!("hiirs.cylinder_bore\n{}\n", bores.join("\n")),
    );
    let out = dir.path().join("results.csv");
    let o = hiirs(&[
        "evaluate",
        "--suspension",
        "hiirs",
        "--model",
        "equivalent",
        "--batch",
        &input,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut reader = csv::Reader::from_path(&out).unwrap();
    let header = reader.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 3);
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let linear_first = evaluate("hiirs", &["--set", "hiirs.cylinder_bore=0.03"]);
    for (row, bore) in rows.iter().zip(bores) {
        assert!(row[column("error")].is_empty(), "{row:?}");
        let single = evaluate(
            "hiirs",
            &[
                "--model",
                "equivalent",
                "--set",
                &format!("hiirs.cylinder_bore={bore}"),
            ],
        );
        for key in ["ride_comfort", "road_holding", "harvested_power"] {
            let batch: f64 = row[column(key)].parse().unwrap();
            assert_eq!(batch, single[key].as_f64().unwrap(), "{bore} {key}");
        }
    }
    let first: f64 = rows[0][column("ride_comfort")].parse().unwrap();
    assert_ne!(first, linear_first["ride_comfort"].as_f64().unwrap());
}

/// A batch may choose the model row by row: the column is a text key, whose header is
/// checked without a number to read (the short fuzzing run found that read panicking).
#[test]
fn a_batch_column_chooses_the_model_per_row() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(
        dir.path(),
        "designs.csv",
        "hiirs.model\nlinear\nequivalent\n",
    );
    let out = dir.path().join("results.csv");
    let o = hiirs(&[
        "evaluate",
        "--suspension",
        "hiirs",
        "--batch",
        &input,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut reader = csv::Reader::from_path(&out).unwrap();
    let header = reader.headers().unwrap().clone();
    let column = header.iter().position(|h| h == "ride_comfort").unwrap();
    let rows: Vec<f64> = reader
        .records()
        .map(|r| r.unwrap()[column].parse().unwrap())
        .collect();
    for (row, model) in rows.iter().zip(["linear", "equivalent"]) {
        let single = evaluate("hiirs", &["--model", model]);
        assert_eq!(*row, single["ride_comfort"].as_f64().unwrap(), "{model}");
    }
}

/// The `model = ...` assignment of the `[hiirs]` table of `hiirs config`, its comment cut.
fn hiirs_table_model_line(args: &[&str]) -> String {
    let o = hiirs(args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let table: Vec<&str> = text
        .lines()
        .skip_while(|l| l.trim() != "[hiirs]")
        .skip(1)
        .take_while(|l| !l.trim_start().starts_with('['))
        .collect();
    let lines: Vec<&&str> = table
        .iter()
        .filter(|l| l.trim_start().starts_with("model ") || l.trim_start().starts_with("model="))
        .collect();
    assert_eq!(lines.len(), 1, "{text}");
    lines[0].split('#').next().unwrap().trim().to_string()
}

#[test]
fn config_prints_the_model() {
    assert_eq!(hiirs_table_model_line(&["config"]), "model = \"linear\"");
    assert_eq!(
        hiirs_table_model_line(&["config", "--model", "equivalent"]),
        "model = \"equivalent\""
    );
}

/// The HIIRS's PSD table of `hiirs response` by one model.
fn response_psd(model: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let o = hiirs(&[
        "response",
        "--suspension",
        "hiirs",
        "--model",
        model,
        "--out",
        dir.path().to_str().unwrap(),
        "--points",
        "50",
        "-q",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let psd = dir.path().join("psd_hiirs.csv");
    assert_eq!(csv::Reader::from_path(&psd).unwrap().records().count(), 50);
    std::fs::read_to_string(psd).unwrap()
}

#[test]
fn response_runs_with_the_equivalent_model() {
    assert_ne!(response_psd("equivalent"), response_psd("linear"));
}

/// `hiirs evaluate --model equivalent --json` of the HIIRS with these config values.
fn equivalent_at(design: &[(String, String)]) -> Value {
    let sets: Vec<String> = design.iter().map(|(k, v)| format!("{k}={v}")).collect();
    let mut args = vec!["--model", "equivalent"];
    for s in &sets {
        args.extend(["--set", s]);
    }
    evaluate("hiirs", &args)
}

/// The design of a JSON `{"design": {key: value}}` as `--set` pairs.
fn design_of(point: &Value) -> Vec<(String, String)> {
    point["design"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(k, v)| (k.clone(), v.to_string()))
        .collect()
}

// `sensitivity`, `optimize` and `pareto` name the model in their JSON (stdout and the files
// of --out); that they evaluated with it is shown by their designs' indices, which equal
// `evaluate --model equivalent` of the same design and differ from the linear model's.

/// The JSON of a file written by a command.
fn json_file(path: &std::path::Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn sensitivity_evaluates_with_the_equivalent_model() {
    let dir = tempfile::tempdir().unwrap();
    let run = |model: &str| {
        let o = hiirs(&[
            "sensitivity",
            "--trajectories",
            "2",
            "-q",
            "--json",
            "--model",
            model,
            "--out",
            dir.path().to_str().unwrap(),
        ]);
        let v = json(&o);
        assert_eq!(json_file(&dir.path().join("morris.json"))["model"], model);
        let mut reader = csv::Reader::from_path(dir.path().join("samples.csv")).unwrap();
        let header = reader.headers().unwrap().clone();
        let first = reader.records().next().unwrap().unwrap();
        (v, header, first)
    };
    let (linear, _, linear_sample) = run("linear");
    let (equivalent, header, sample) = run("equivalent");
    assert_eq!(linear["model"], "linear");
    assert_eq!(equivalent["model"], "equivalent");
    assert_eq!(equivalent["evaluations"], 20);
    assert_ne!(linear["results"], equivalent["results"]);
    let design: Vec<(String, String)> = header
        .iter()
        .zip(sample.iter())
        .filter(|(k, _)| k.starts_with("hiirs."))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    assert_eq!(design.len(), 9);
    let single = equivalent_at(&design);
    for key in ["ride_comfort", "road_holding", "harvested_power"] {
        let column = header.iter().position(|h| h == key).unwrap();
        let printed: f64 = sample[column].parse().unwrap();
        let linear_printed: f64 = linear_sample[column].parse().unwrap();
        assert_eq!(printed, single[key].as_f64().unwrap(), "{key}");
        assert_ne!(printed, linear_printed, "{key}");
    }
}

#[test]
fn optimize_evaluates_with_the_equivalent_model() {
    let run = |model: &str| {
        json(&hiirs(&[
            "optimize",
            "--suspension",
            "hiirs",
            "--objective",
            "ride_comfort",
            "--population",
            "8",
            "--generations",
            "3",
            "--json",
            "--model",
            model,
        ]))
    };
    let linear = run("linear");
    let equivalent = run("equivalent");
    assert_eq!(linear["model"], "linear");
    assert_eq!(equivalent["model"], "equivalent");
    assert_eq!(equivalent["evaluations"], 8 * 4);
    for part in ["initial", "best"] {
        let single = equivalent_at(&design_of(&equivalent[part]));
        for key in ["ride_comfort", "road_holding", "harvested_power"] {
            assert_eq!(
                equivalent[part]["indices"][key], single[key],
                "{part}.{key}"
            );
        }
    }
    assert_ne!(
        linear["initial"]["indices"]["ride_comfort"],
        equivalent["initial"]["indices"]["ride_comfort"]
    );
}

#[test]
fn pareto_evaluates_with_the_equivalent_model() {
    let dir = tempfile::tempdir().unwrap();
    let run = |model: &str| {
        let v = json(&hiirs(&[
            "pareto",
            "--population",
            "8",
            "--generations",
            "2",
            "--json",
            "--quiet",
            "--model",
            model,
            "--out",
            dir.path().to_str().unwrap(),
        ]));
        assert_eq!(json_file(&dir.path().join("front.json"))["model"], model);
        v
    };
    let linear = run("linear");
    let equivalent = run("equivalent");
    assert_eq!(linear["model"], "linear");
    assert_eq!(equivalent["model"], "equivalent");
    let front = equivalent["front"].as_array().unwrap();
    assert!(!front.is_empty());
    for point in front {
        let single = equivalent_at(&design_of(point));
        for key in ["ride_comfort", "road_holding", "harvested_power"] {
            assert_eq!(point["indices"][key], single[key], "{key}");
        }
    }
    assert_ne!(linear["front"], equivalent["front"]);
}

/// The equivalent model needs a symmetric car: an asymmetric one is refused in one line that
/// says so and names the way out, while the linear model evaluates it.
#[test]
fn an_asymmetric_car_is_refused_by_the_equivalent_model_only() {
    let asymmetric = "vehicle.left.spring_stiffness=30000";
    assert_input_error(
        &[
            "evaluate",
            "--suspension",
            "hiirs",
            "--model",
            "equivalent",
            "--set",
            asymmetric,
        ],
        "vehicle.left.* and vehicle.right.* values differ",
    );
    let o = hiirs(&["evaluate", "--suspension", "hiirs", "--set", asymmetric]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A design the equivalent model cannot evaluate (here: every car whose left spring differs
/// from the right, which it refuses) is set aside as infeasible and counted, and the search
/// goes on; when it finds no design the model can evaluate, it says so in one line (exit 1),
/// while the linear model evaluates them all.
#[test]
fn optimize_sets_aside_the_designs_the_equivalent_model_cannot_evaluate() {
    let run = |model: &str| {
        hiirs(&[
            "optimize",
            "--suspension",
            "hiirs",
            "--objective",
            "ride_comfort",
            "--variables",
            "vehicle.left.spring_stiffness",
            "--bounds",
            "vehicle.left.spring_stiffness=112001:224000",
            "--population",
            "8",
            "--generations",
            "2",
            "--json",
            "--model",
            model,
        ])
    };
    let o = run("equivalent");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("could evaluate none of the 24 designs")
            && err.contains("24 set aside as infeasible"),
        "{err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    let linear = json(&run("linear"));
    assert!(linear.get("set_aside").is_none(), "{linear}");
}
