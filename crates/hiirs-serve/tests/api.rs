//! The explorer's HTTP contract, against a server started on an ephemeral loopback port:
//! what the page reads and the study computes, and every bad input answered with a 4xx
//! one-line JSON error naming the culprit, the server still up afterwards.

mod common;

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use common::request;
use hiirs_config::Config;
use hiirs_serve::{spawn, Running, ServeOptions};
use hiirs_study::{design, SuspensionKind};
use serde_json::{json, Value};

fn server() -> Running {
    server_with(ServeOptions {
        port: 0,
        ..ServeOptions::default()
    })
}

fn server_with(options: ServeOptions) -> Running {
    spawn(options).expect("the server starts")
}

fn post(addr: SocketAddr, path: &str, body: &Value) -> common::Answer {
    request(addr, "POST", path, &body.to_string())
}

fn evaluate(addr: SocketAddr, body: &Value) -> common::Answer {
    post(addr, "/api/evaluate", body)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
}

#[test]
fn the_page_and_its_assets_are_served_with_no_external_url() {
    let s = server();
    for (path, kind) in [
        ("/", "text/html"),
        ("/app.js", "text/javascript"),
        ("/app.css", "text/css"),
    ] {
        let a = request(s.addr(), "GET", path, "");
        assert_eq!(a.status, 200, "{path}");
        assert!(
            a.content_type.starts_with(kind),
            "{path}: {}",
            a.content_type
        );
        // Works offline: nothing is fetched from another host.
        for external in ["http://", "https://", "//cdn", "@import"] {
            let hits: Vec<_> = a.body.match_indices(external).collect();
            let allowed = a.body.matches("http://www.w3.org/2000/svg").count();
            assert!(
                hits.len() <= allowed,
                "{path} names an external URL ({external})"
            );
        }
    }
}

#[test]
fn setup_gives_every_slider_a_config_key_unit_and_a_travel_holding_the_base_value() {
    let s = server();
    let a = request(s.addr(), "GET", "/api/setup", "");
    assert_eq!(a.status, 200);
    let setup = a.json();
    let fields = setup["fields"].as_array().unwrap();
    assert!(fields.len() >= 17, "{} fields", fields.len());
    for f in fields {
        let key = f["key"].as_str().unwrap();
        let spec =
            hiirs_config::key_spec(key).unwrap_or_else(|| panic!("{key} is not a config key"));
        assert_eq!(f["unit"], spec.unit, "{key}");
        let (lo, hi, v) = (
            f["lower"].as_f64().unwrap(),
            f["upper"].as_f64().unwrap(),
            f["value"].as_f64().unwrap(),
        );
        assert!(lo < hi && lo <= v && v <= hi, "{key}: {lo} {v} {hi}");
        assert_eq!(v, (spec.get)(&Config::default()), "{key}");
    }
    let bore = fields
        .iter()
        .find(|f| f["key"] == "hiirs.cylinder_bore")
        .unwrap();
    // Table 3's range of D_c.
    assert_eq!(
        (bore["lower"].as_f64(), bore["upper"].as_f64()),
        (Some(0.01), Some(0.07))
    );
    assert_eq!(setup["suspensions"].as_array().unwrap().len(), 3);
    // The page's rows of indices are indices the setup describes.
    let described: Vec<&str> = setup["indices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["key"].as_str().unwrap())
        .collect();
    let rows = setup["index_rows"].as_array().unwrap();
    assert_eq!(rows[0], "ride_comfort");
    assert!(rows
        .iter()
        .all(|r| described.contains(&r.as_str().unwrap())));
}

#[test]
fn an_evaluation_is_the_studys_and_the_strut_is_passive() {
    let s = server();
    let body = json!({"current": {"suspension": "hiirs", "values": {"hiirs.cylinder_bore": 0.05, "road.class": "D"}},
                      "pinned": {"suspension": "ts", "values": {"traditional.damping": "2500"}},
                      "points": 64});
    let a = evaluate(s.addr(), &body);
    assert_eq!(a.status, 200, "{}", a.body);
    let r = a.json();
    let mut config = Config::default();
    config.set("hiirs.cylinder_bore", "0.05").unwrap();
    config.set("road.class", "D").unwrap();
    for kind in SuspensionKind::ALL {
        let direct = design::evaluate(&config, kind).unwrap();
        let served = &r["current"]["indices"][kind.name()];
        assert!(
            close(
                served["ride_comfort"].as_f64().unwrap(),
                direct.ride_comfort
            ),
            "{kind:?}"
        );
        assert!(
            close(
                served["road_holding"].as_f64().unwrap(),
                direct.road_holding
            ),
            "{kind:?}"
        );
        assert!(
            close(
                served["harvested_power"].as_f64().unwrap(),
                direct.harvested_power
            ),
            "{kind:?}"
        );
    }
    let current = &r["current"];
    assert_eq!(
        current["spectra"]["frequency"].as_array().unwrap().len(),
        64
    );
    assert_eq!(
        current["spectra"]["bounce_acceleration"]
            .as_array()
            .unwrap()
            .len(),
        64
    );
    // docs/model.md §4: the strut is a passive one-port, its effective damping Re z ≥ 0.
    for d in current["impedance"]["damping"].as_array().unwrap() {
        assert!(d.as_f64().unwrap() >= 0.0, "Re z = {d}");
    }
    // The pinned TS: its own damper, a frequency-independent impedance C_e.
    let pinned = &r["pinned"];
    assert_eq!(pinned["suspension"], "ts");
    for z in pinned["impedance"]["magnitude"].as_array().unwrap() {
        assert_eq!(z.as_f64(), Some(2500.0));
    }
    let mut ts = Config::default();
    ts.set("traditional.damping", "2500").unwrap();
    let direct = design::evaluate(&ts, SuspensionKind::Ts).unwrap();
    assert!(close(
        pinned["indices"]["ts"]["ride_comfort"].as_f64().unwrap(),
        direct.ride_comfort
    ));
}

#[test]
fn a_larger_bore_changes_j1_on_the_base_road_and_the_road_class_counts() {
    let s = server();
    let j1 = |values: Value| {
        let a = evaluate(
            s.addr(),
            &json!({"current": {"values": values}, "points": 8}),
        );
        assert_eq!(a.status, 200, "{}", a.body);
        a.json()["current"]["indices"]["hiirs"]["ride_comfort"]
            .as_f64()
            .unwrap()
    };
    let base = j1(json!({}));
    assert_ne!(j1(json!({"hiirs.cylinder_bore": 0.06})), base);
    // J1 is an rms over a linear model: proportional to the square root of the roughness,
    // ISO 8608 classes D and C differ by a factor 4 in G_d(n0), so J1 doubles.
    let c = j1(json!({"road.class": "C"}));
    let d = j1(json!({"road.class": "D"}));
    assert!((d / c - 2.0).abs() < 1e-6, "{d} / {c}");
}

/// The indices of one suspension in an evaluation's answer.
fn served(r: &Value, role: &str, kind: &str, index: &str) -> f64 {
    r[role]["indices"][kind][index].as_f64().unwrap()
}

#[test]
fn the_hiirs_model_is_chosen_per_design_and_named_in_its_result() {
    let s = server();
    let setup = request(s.addr(), "GET", "/api/setup", "").json();
    assert_eq!(setup["base"]["model"], "linear");
    let names: Vec<&str> = setup["models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["linear", "equivalent"]);
    // The equivalent design against the pinned linear one.
    let body = json!({"current": {"values": {"hiirs.model": "equivalent"}},
                      "pinned": {"values": {"hiirs.model": "linear"}}, "points": 32});
    let a = evaluate(s.addr(), &body);
    assert_eq!(a.status, 200, "{}", a.body);
    let r = a.json();
    assert_eq!(r["current"]["model"], "equivalent");
    assert!(r["current"]["model_iterations"].as_u64().unwrap() >= 1);
    assert_eq!(r["pinned"]["model"], "linear");
    assert_eq!(r["pinned"]["model_iterations"], 0);
    let mut config = Config::default();
    config.set("hiirs.model", "equivalent").unwrap();
    let direct = design::evaluate(&config, SuspensionKind::Hiirs).unwrap();
    let (equivalent, linear) = (
        served(&r, "current", "hiirs", "ride_comfort"),
        served(&r, "pinned", "hiirs", "ride_comfort"),
    );
    assert!(close(equivalent, direct.ride_comfort));
    assert_eq!(
        r["current"]["model_iterations"].as_u64(),
        Some(direct.model_iterations as u64)
    );
    // docs/model.md §8, §10: the rectified circuit with its shared motor rides harder than
    // the linear chain (the nonlinear model's J1 2.39 against the linear 1.98 at the default
    // HIIRS), and the equivalent model stands for that circuit.
    assert!(equivalent > linear, "J1 {equivalent} ≤ linear {linear}");
    // The equivalent struts are passive in both modes (Re z ≥ 0) and, sharing the motor,
    // differ between bounce and roll.
    let z = &r["current"]["impedance"];
    let (bounce, roll) = (
        z["damping"].as_array().unwrap(),
        z["roll_damping"].as_array().unwrap(),
    );
    assert_eq!(roll.len(), 32);
    for d in bounce.iter().chain(roll) {
        assert!(d.as_f64().unwrap() >= 0.0, "Re z = {d}");
    }
    assert_ne!(bounce, roll);
    assert!(r["pinned"]["impedance"].get("roll_damping").is_none());
    // TS and ARB are linear whatever the HIIRS's model.
    for kind in ["ts", "arb"] {
        assert_eq!(
            served(&r, "current", kind, "ride_comfort"),
            served(&r, "pinned", kind, "ride_comfort"),
            "{kind}"
        );
    }
    let ts = |model: &str| {
        let a = evaluate(
            s.addr(),
            &json!({"current": {"suspension": "ts", "values": {"hiirs.model": model}}, "points": 8}),
        );
        assert_eq!(a.status, 200, "{}", a.body);
        a.json()["current"].clone()
    };
    let (ts_linear, ts_equivalent) = (ts("linear"), ts("equivalent"));
    assert_eq!(ts_equivalent["model"], "linear");
    assert_eq!(ts_equivalent["model_iterations"], 0);
    assert_eq!(ts_equivalent["indices"]["ts"], ts_linear["indices"]["ts"]);
    assert_eq!(ts_equivalent["spectra"], ts_linear["spectra"]);
    assert_eq!(ts_equivalent["impedance"], ts_linear["impedance"]);
}

#[test]
fn a_front_job_uses_the_model_of_its_design() {
    let s = server();
    let front = |model: &str| {
        let body = json!({"design": {"values": {"hiirs.model": model}}, "population": 8, "generations": 2});
        let j = wait_job(
            s.addr(),
            start_job(s.addr(), "front", body),
            Duration::from_secs(120),
        );
        assert_eq!(j["state"], "done", "{j}");
        j["result"]["front"].as_array().unwrap().clone()
    };
    let equivalent = front("equivalent");
    // Each design of the equivalent front has the equivalent model's indices.
    for p in &equivalent {
        let mut config = Config::default();
        config.set("hiirs.model", "equivalent").unwrap();
        for (key, value) in p["design"].as_object().unwrap() {
            config.set_value(key, value.as_f64().unwrap()).unwrap();
        }
        let direct = design::evaluate(&config, SuspensionKind::Hiirs).unwrap();
        let j1 = p["indices"]["ride_comfort"].as_f64().unwrap();
        assert!((j1 - direct.ride_comfort).abs() <= 1e-9 * j1, "{p}");
    }
    assert_ne!(equivalent, front("linear"));
}

#[test]
fn bad_inputs_get_a_4xx_naming_the_culprit_and_the_server_stays_up() {
    let s = server();
    let addr = s.addr();
    let design = |values: Value| json!({"current": {"values": values}});
    let cases: Vec<(&str, &str, String, u16, &str)> = vec![
        (
            "unknown key",
            "/api/evaluate",
            design(json!({"hiirs.cylinder_bor": 0.04})).to_string(),
            422,
            "hiirs.cylinder_bor",
        ),
        (
            "out of range",
            "/api/evaluate",
            design(json!({"hiirs.cylinder_bore": -0.01})).to_string(),
            422,
            "hiirs.cylinder_bore",
        ),
        (
            "not a number",
            "/api/evaluate",
            design(json!({"hiirs.cylinder_bore": "abc"})).to_string(),
            422,
            "hiirs.cylinder_bore",
        ),
        (
            "NaN",
            "/api/evaluate",
            design(json!({"hiirs.cylinder_bore": "NaN"})).to_string(),
            422,
            "hiirs.cylinder_bore",
        ),
        (
            "infinite",
            "/api/evaluate",
            design(json!({"vehicle.sprung_mass": "inf"})).to_string(),
            422,
            "vehicle.sprung_mass",
        ),
        (
            "huge",
            "/api/evaluate",
            r#"{"current": {"values": {"vehicle.sprung_mass": 1e400}}}"#.to_string(),
            400,
            "body",
        ),
        (
            "wrong type",
            "/api/evaluate",
            design(json!({"road.speed": true})).to_string(),
            422,
            "road.speed",
        ),
        (
            "bad class",
            "/api/evaluate",
            design(json!({"road.class": "Z"})).to_string(),
            422,
            "road.class",
        ),
        (
            "bad model",
            "/api/evaluate",
            design(json!({"hiirs.model": "quadratic"})).to_string(),
            422,
            "hiirs.model",
        ),
        (
            "bad pinned model",
            "/api/evaluate",
            json!({"current": {}, "pinned": {"values": {"hiirs.model": 1}}}).to_string(),
            422,
            "hiirs.model",
        ),
        (
            "bad suspension",
            "/api/evaluate",
            json!({"current": {"suspension": "mcpherson"}}).to_string(),
            422,
            "suspension",
        ),
        (
            "too few points",
            "/api/evaluate",
            json!({"current": {}, "points": 1}).to_string(),
            422,
            "points",
        ),
        (
            "too many points",
            "/api/evaluate",
            json!({"current": {}, "points": 1_000_000}).to_string(),
            422,
            "points",
        ),
        (
            "bad pinned",
            "/api/evaluate",
            json!({"current": {}, "pinned": {"values": {"hiirs.pipe_diameter": 0}}}).to_string(),
            422,
            "hiirs.pipe_diameter",
        ),
        (
            "malformed",
            "/api/evaluate",
            "{\"current\": ".to_string(),
            400,
            "body",
        ),
        (
            "unknown field",
            "/api/evaluate",
            json!({"current": {}, "extra": 1}).to_string(),
            400,
            "body",
        ),
        (
            "oversized",
            "/api/evaluate",
            format!(
                "{{\"current\": {{}}, \"pad\": \"{}\"}}",
                "x".repeat(100_000)
            ),
            413,
            "body",
        ),
        (
            "bad export",
            "/api/export",
            json!({"values": {"road.waviness": -3}}).to_string(),
            422,
            "road.waviness",
        ),
        (
            "big population",
            "/api/jobs/front",
            json!({"population": 100_000}).to_string(),
            422,
            "population",
        ),
        (
            "few trajectories",
            "/api/jobs/morris",
            json!({"trajectories": 1}).to_string(),
            422,
            "trajectories",
        ),
    ];
    for (what, path, body, status, key) in cases {
        let a = request(addr, "POST", path, &body);
        assert_eq!(a.status, status, "{what}: {}", a.body);
        assert!(a.content_type.starts_with("application/json"), "{what}");
        assert!(!a.body.contains('\n'), "{what}: not one line");
        let e = a.json();
        assert_eq!(e["key"], key, "{what}: {}", a.body);
        assert!(!e["error"].as_str().unwrap().is_empty(), "{what}");
    }
    let routes = [
        ("GET", "/nothing", 404, "route"),
        ("GET", "/../../etc/passwd", 404, "route"),
        ("GET", "/app.js/../../Cargo.toml", 404, "route"),
        ("GET", "/api/fronts/0", 404, ""),
        ("GET", "/api/fronts/..%2F..%2Fetc%2Fpasswd", 400, "id"),
        ("GET", "/api/jobs/99", 404, ""),
        ("DELETE", "/api/jobs/abc", 400, "id"),
        ("PUT", "/api/evaluate", 405, "method"),
        ("GET", "/api/evaluate", 405, "method"),
    ];
    for (method, path, status, key) in routes {
        let a = request(addr, method, path, "");
        assert_eq!(a.status, status, "{method} {path}: {}", a.body);
        let e = a.json();
        if !key.is_empty() {
            assert_eq!(e["key"], key, "{method} {path}");
        }
    }
    assert_eq!(
        request(addr, "GET", "/api/setup", "").status,
        200,
        "the server is still up"
    );
}

#[test]
fn the_export_loads_back_as_the_same_design() {
    let s = server();
    let a = post(
        s.addr(),
        "/api/export",
        &json!({"suspension": "arb", "values": {"anti_roll_bar.stiffness": 42000, "road.speed": 72}}),
    );
    assert_eq!(a.status, 200, "{}", a.body);
    let config = Config::from_toml_str(&a.body, "export").unwrap();
    assert_eq!(config.get("anti_roll_bar.stiffness").unwrap(), 42000.0);
    assert_eq!(config.get("road.speed").unwrap(), 72.0);
    assert_eq!(
        config.get("hiirs.cylinder_bore").unwrap(),
        Config::default().get("hiirs.cylinder_bore").unwrap()
    );
}

fn wait_job(addr: SocketAddr, id: u64, timeout: Duration) -> Value {
    let start = Instant::now();
    loop {
        let a = request(addr, "GET", &format!("/api/jobs/{id}"), "");
        assert_eq!(a.status, 200, "{}", a.body);
        let j = a.json();
        if j["state"] != "running" || start.elapsed() > timeout {
            return j;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn start_job(addr: SocketAddr, kind: &str, body: Value) -> u64 {
    let a = post(addr, &format!("/api/jobs/{kind}"), &body);
    assert_eq!(a.status, 202, "{}", a.body);
    a.json()["id"].as_u64().unwrap()
}

#[test]
fn morris_shares_sum_to_one_and_the_front_is_non_dominated() {
    let s = server();
    let id = start_job(
        s.addr(),
        "morris",
        json!({"design": {"suspension": "hiirs"}, "trajectories": 10}),
    );
    let j = wait_job(s.addr(), id, Duration::from_secs(60));
    assert_eq!(j["state"], "done", "{j}");
    assert_eq!(j["done"], j["total"]);
    for (o, r) in j["result"]["results"].as_object().unwrap() {
        let sum: f64 = r["share"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .sum();
        assert!((sum - 1.0).abs() < 1e-9, "{o}: shares sum to {sum}");
    }
    let id = start_job(
        s.addr(),
        "front",
        json!({"population": 12, "generations": 4}),
    );
    let j = wait_job(s.addr(), id, Duration::from_secs(120));
    assert_eq!(j["state"], "done", "{j}");
    let objectives = |p: &Value| {
        let i = &p["indices"];
        [
            i["ride_comfort"].as_f64().unwrap(),
            i["road_holding"].as_f64().unwrap(),
            -i["harvested_power"].as_f64().unwrap(),
        ]
    };
    let front: Vec<[f64; 3]> = j["result"]["front"]
        .as_array()
        .unwrap()
        .iter()
        .map(objectives)
        .collect();
    assert!(!front.is_empty());
    for a in &front {
        for b in &front {
            let dominates = (0..3).all(|k| b[k] <= a[k]) && (0..3).any(|k| b[k] < a[k]);
            assert!(!dominates, "{b:?} dominates {a:?}");
        }
    }
}

#[test]
fn jobs_are_bounded_and_cancelled_jobs_stop() {
    let s = server();
    let big = json!({"population": 200, "generations": 200});
    let first = start_job(s.addr(), "front", big.clone());
    let second = start_job(s.addr(), "front", big.clone());
    let third = post(s.addr(), "/api/jobs/front", &big);
    assert_eq!(third.status, 429, "{}", third.body);
    assert_eq!(third.json()["key"], "jobs");
    for id in [first, second] {
        let a = request(s.addr(), "DELETE", &format!("/api/jobs/{id}"), "");
        assert_eq!(a.status, 200);
    }
    for id in [first, second] {
        let j = wait_job(s.addr(), id, Duration::from_secs(30));
        assert_eq!(j["state"], "cancelled", "{j}");
    }
    // Room again.
    let again = start_job(s.addr(), "morris", json!({"trajectories": 4}));
    assert_eq!(
        wait_job(s.addr(), again, Duration::from_secs(60))["state"],
        "done"
    );
}

#[test]
fn a_front_file_named_on_the_command_line_is_served_and_a_bad_one_refused() {
    let dir = std::env::temp_dir().join(format!("hiirs-serve-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = Config::default();
    let point = |r: f64| {
        let mut c = config.clone();
        c.set_value("hiirs.external_resistance", r).unwrap();
        let indices = design::evaluate(&c, SuspensionKind::Hiirs).unwrap();
        hiirs_study::DesignPoint {
            design: vec![("hiirs.external_resistance".into(), r)],
            indices,
        }
    };
    let good = dir.join("front.json");
    std::fs::write(
        &good,
        serde_json::to_string(&json!({"front": [point(5.0), point(50.0)], "seed": 1})).unwrap(),
    )
    .unwrap();
    let s = server_with(ServeOptions {
        port: 0,
        fronts: vec![good.clone()],
        ..ServeOptions::default()
    });
    let setup = request(s.addr(), "GET", "/api/setup", "").json();
    assert_eq!(setup["fronts"][0]["points"], 2);
    let f = request(s.addr(), "GET", "/api/fronts/0", "").json();
    assert_eq!(f["front"][1]["design"]["hiirs.external_resistance"], 50.0);
    assert_eq!(request(s.addr(), "GET", "/api/fronts/1", "").status, 404);
    drop(s);

    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        r#"{"front": [{"design": {"hiirs.nope": 1.0}, "indices": {}}]}"#,
    )
    .unwrap();
    let e = spawn(ServeOptions {
        port: 0,
        fronts: vec![bad.clone()],
        ..ServeOptions::default()
    })
    .err()
    .expect("refused");
    assert!(e.is_input() && e.to_string().contains("bad.json"), "{e}");
    let missing = spawn(ServeOptions {
        port: 0,
        fronts: vec![dir.join("missing.json")],
        ..ServeOptions::default()
    })
    .err()
    .expect("refused");
    assert!(
        missing.is_input() && missing.to_string().contains("missing.json"),
        "{missing}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn loopback_is_the_default() {
    let s = server();
    assert!(s.addr().ip().is_loopback());
    assert!(hiirs_serve::is_loopback(ServeOptions::default().host));
}

#[test]
fn the_passive_limit_is_a_non_dominated_front_of_networks_harvesting_nothing() {
    let s = server();
    let id = start_job(
        s.addr(),
        "passive",
        json!({"population": 12, "generations": 5}),
    );
    let j = wait_job(s.addr(), id, Duration::from_secs(120));
    assert_eq!(j["state"], "done", "{j}");
    let front = j["result"]["front"].as_array().unwrap();
    assert!(!front.is_empty());
    let point = |p: &Value| {
        [
            p["indices"]["ride_comfort"].as_f64().unwrap(),
            p["indices"]["road_holding"].as_f64().unwrap(),
        ]
    };
    for p in front {
        // A passive network has no generator: nothing is harvested.
        assert_eq!(p["indices"]["harvested_power"].as_f64(), Some(0.0));
        let a = point(p);
        for q in front {
            let b = point(q);
            assert!(
                !(b[0] <= a[0] && b[1] <= a[1] && b != a),
                "{b:?} dominates {a:?}"
            );
        }
    }
    let bad = post(s.addr(), "/api/jobs/passive", &json!({"generations": 1000}));
    assert_eq!(
        (bad.status, bad.json()["key"].clone()),
        (422, json!("generations"))
    );
}

/// The cornering panel's figures are the study's: the roll gradient equals the indices'
/// (TS: springs and tires alone, so the step's final roll is the gradient times 4 m/s²), and
/// the step's roll settles at the steady roll.
#[test]
fn evaluate_gives_the_cornering_panel_the_study_figures() {
    let s = server();
    let a = evaluate(
        s.addr(),
        &json!({"current": {"suspension": "ts", "values": {}}, "points": 8}),
    );
    assert_eq!(a.status, 200, "{}", a.body);
    let v = &a.json()["current"];
    let c = &v["cornering"];
    let gradient = c["figures"]["roll_gradient"].as_f64().unwrap();
    assert!(close(
        gradient,
        v["indices"]["ts"]["roll_gradient"].as_f64().unwrap()
    ));
    let roll = c["roll"].as_array().unwrap();
    assert!(roll.len() <= 400 && roll.len() == c["time"].as_array().unwrap().len());
    let last = roll.last().unwrap().as_f64().unwrap();
    let steady = gradient * 4.0 / 9.80665;
    assert!((last / steady - 1.0).abs() < 0.01, "{last} vs {steady}");
    assert_eq!(
        c["frequency"].as_array().unwrap().len(),
        c["gain"].as_array().unwrap().len()
    );
}
