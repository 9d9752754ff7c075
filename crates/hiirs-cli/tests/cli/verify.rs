//! `hiirs pareto --verify nonlinear`: the final front simulated by the nonlinear model on
//! seeded roads: every design verified, the intervals, the non-dominance under the
//! nonlinear means, the two hypervolumes, independence of the thread count, and the
//! refusals of bad counts.

use std::process::{Command, Output};

use super::helpers::{assert_input_error, json, stderr};

/// The smallest search `pareto` accepts, verified on two short roads.
const TINY: [&str; 10] = [
    "pareto",
    "--population",
    "4",
    "--generations",
    "1",
    "--verify",
    "nonlinear",
    "--seeds",
    "2",
    "-q",
];

/// Runs `hiirs [pre] TINY --duration 5 --json [extra]` with `threads` rayon threads.
fn tiny(pre: &[&str], extra: &[&str], threads: Option<&str>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hiirs"));
    c.args(pre)
        .args(TINY)
        .args(["--duration", "5", "--json"])
        .args(extra);
    if let Some(n) = threads {
        c.env("RAYON_NUM_THREADS", n);
    }
    c.output().expect("binary runs")
}

fn number(v: &serde_json::Value, what: &str) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{what}: {v}"))
}

/// Every front design verified with finite means and non-negative half-widths, the
/// non-dominance recomputed here from the means, and both hypervolumes finite and positive.
fn assert_verified(v: &serde_json::Value) {
    let front = v["front"].as_array().expect("front");
    let verification = &v["verification"];
    assert_eq!(verification["seeds"], 2);
    assert_eq!(verification["seed_first"], 2023);
    assert_eq!(verification["duration"], 5.0);
    assert!(number(&verification["warmup"], "warmup") >= 0.0);
    let designs = verification["designs"].as_array().expect("designs");
    assert_eq!(designs.len(), front.len());
    let mut means = Vec::new();
    for (d, f) in designs.iter().zip(front) {
        assert_eq!(d["design"], f["design"]);
        assert!(d.get("failure").is_none(), "{d}");
        for index in ["ride_comfort", "road_holding", "harvested_power"] {
            let mean = number(&d["nonlinear"]["mean"][index], index);
            let half = number(&d["nonlinear"]["half_width"][index], index);
            assert!(mean.is_finite() && mean > 0.0, "{index} {mean}");
            assert!(half.is_finite() && half >= 0.0, "{index} {half}");
            assert_eq!(d["model"][index], f["indices"][index], "{index}");
            // The mean of the two seeds lies between them.
            let seeds: Vec<f64> = (d["nonlinear"]["per_seed"].as_array().unwrap().iter())
                .map(|s| number(&s[index], index))
                .collect();
            assert_eq!(seeds.len(), 2);
            let (lo, hi) = (seeds[0].min(seeds[1]), seeds[0].max(seeds[1]));
            assert!(
                lo <= mean && mean <= hi,
                "{index}: {mean} outside {seeds:?}"
            );
        }
        let m = &d["nonlinear"]["mean"];
        means.push([
            number(&m["ride_comfort"], "J1"),
            number(&m["road_holding"], "J2"),
            -number(&m["harvested_power"], "J3"),
        ]);
    }
    let dominates =
        |a: &[f64; 3], b: &[f64; 3]| (0..3).all(|k| a[k] <= b[k]) && (0..3).any(|k| a[k] < b[k]);
    for (i, d) in designs.iter().enumerate() {
        let expected = !means.iter().any(|o| dominates(o, &means[i]));
        assert_eq!(d["non_dominated"], expected, "design {}", i + 1);
    }
    assert!(designs.iter().any(|d| d["non_dominated"] == true));
    let hv = &verification["hypervolume"];
    for which in ["model", "nonlinear"] {
        let h = number(&hv[which], which);
        assert!(h.is_finite() && h > 0.0 && h <= 1.0, "{which} {h}");
    }
    // The frequency-domain model's hypervolume is the front's own.
    let own = number(&v["hypervolume"], "hypervolume");
    assert!((number(&hv["model"], "model") - own).abs() <= 1e-12 * own);
}

#[test]
fn every_front_design_is_verified_whatever_the_thread_count() {
    let one = json(&tiny(&[], &[], Some("1")));
    assert_verified(&one);
    let two = json(&tiny(&[], &[], Some("2")));
    assert_eq!(one["verification"], two["verification"]);
}

#[test]
fn a_front_of_the_equivalent_model_is_verified_too() {
    let v = json(&tiny(&["--model", "equivalent"], &[], None));
    assert_verified(&v);
    // The model's figures are the equivalent model's, not the linear one's.
    let linear = json(&tiny(&["--model", "linear"], &[], None));
    let j1 =
        |v: &serde_json::Value| v["verification"]["designs"][0]["model"]["ride_comfort"].clone();
    assert_ne!(j1(&v), j1(&linear));
}

#[test]
fn the_text_and_the_files_carry_the_verification() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("front");
    let mut args = TINY.to_vec();
    args.extend(["--duration", "5", "--out", out.to_str().unwrap()]);
    let o = super::helpers::hiirs(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("the front as the nonlinear model sees it"),
        "{text}"
    );
    assert!(text.contains("nonlinear means (the same bounds)"), "{text}");
    let csv = std::fs::read_to_string(out.join("front.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for column in [
        "nonlinear_ride_comfort",
        "nonlinear_road_holding_half_width",
        "nonlinear_non_dominated",
    ] {
        assert!(header.contains(&column), "{column}: {header:?}");
    }
    for row in csv.lines().skip(1) {
        assert_eq!(row.split(',').count(), header.len(), "{row}");
    }
    let front: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("front.json")).unwrap()).unwrap();
    assert_eq!(front["verification"]["seeds"], 2);
}

/// A tiny `pareto` with `extra`.
fn with<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec!["pareto", "--population", "4", "--generations", "1"];
    a.extend(extra);
    a
}

#[test]
fn bad_counts_are_refused_naming_the_option() {
    assert_input_error(&with(&["--verify", "nonlinear", "--seeds", "0"]), "--seeds");
    assert_input_error(&with(&["--verify", "nonlinear", "--seeds", "1"]), "--seeds");
    assert_input_error(
        &with(&["--verify", "nonlinear", "--seeds", "1000000"]),
        "--seeds 1000000",
    );
    assert_input_error(
        &with(&["--verify", "nonlinear", "--duration", "1000000"]),
        "--duration 1000000",
    );
    assert_input_error(
        &with(&["--verify", "nonlinear", "--duration", "0"]),
        "--duration",
    );
    assert_input_error(&with(&["--seeds", "2"]), "--verify");
    assert_input_error(&with(&["--duration", "5"]), "--verify");
    assert_input_error(&with(&["--verify", "linear"]), "--verify");
}

/// With a checkpoint, the finished designs are kept beside it: a resumed run takes them
/// from there (the store is not rewritten, the verification is the same), other settings
/// simulate anew (the store grows), and a damaged store is refused naming it.
#[test]
fn a_checkpointed_verification_resumes_from_its_store() {
    let dir = tempfile::tempdir().unwrap();
    let checkpoint = dir.path().join("front.ckpt");
    let checkpoint = checkpoint.to_str().unwrap();
    let store = dir.path().join("front.ckpt.verify.json");
    let first = json(&tiny(&[], &["--checkpoint", checkpoint], None));
    let stored = std::fs::read(&store).expect("the store is written");
    let written = |p: &std::path::Path| std::fs::metadata(p).unwrap().modified().unwrap();
    let before = written(&store);
    let entries = |bytes: &[u8]| {
        let v: serde_json::Value = serde_json::from_slice(bytes).unwrap();
        v["designs"].as_object().unwrap().len()
    };
    let designs = first["verification"]["designs"].as_array().unwrap().len();
    assert_eq!(entries(&stored), designs);
    let resumed = json(&tiny(&[], &["--resume", checkpoint], None));
    assert_eq!(resumed["verification"], first["verification"]);
    // Every simulated design rewrites the store: the same time means none was simulated.
    assert_eq!(written(&store), before, "the store was rewritten on resume");
    // Three seeds are other settings: every design simulated again, and kept.
    let mut three = TINY.to_vec();
    three[8] = "3";
    three.extend(["--duration", "5", "--json", "--resume", checkpoint]);
    assert_eq!(
        json(&super::helpers::hiirs(&three))["verification"]["seeds"],
        3
    );
    assert_eq!(entries(&std::fs::read(&store).unwrap()), 2 * designs);
    // A damaged store.
    let text = String::from_utf8(std::fs::read(&store).unwrap()).unwrap();
    std::fs::write(&store, text.replacen("\"mean\":[", "\"mean\":[9", 1)).unwrap();
    let o = tiny(&[], &["--resume", checkpoint], None);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("front.ckpt.verify.json"),
        "{}",
        stderr(&o)
    );
}
