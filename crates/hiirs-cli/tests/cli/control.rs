//! End-to-end tests of `hiirs control`.

use super::helpers::{assert_input_error, hiirs, json, stderr};

#[test]
fn bad_control_input_is_a_one_line_exit_2() {
    assert_input_error(&["control", "--controller", "skyhok"], "--controller");
    assert_input_error(
        &["control", "--set", "control.converter_efficiency=2"],
        "control.converter_efficiency",
    );
    assert_input_error(
        &["control", "--set", "control.skyhook_dampng=1"],
        "control.skyhook_damping",
    );
    assert_input_error(&["control", "--duration", "0"], "--duration");
}

/// The constant controller gives `simulate`'s indices and energy balance to the last bit;
/// a switching controller adds its budget: net power = efficiency × J3 − consumption, and
/// the self-powered flag says whether that is ≥ 0; text output names the controller.
#[test]
fn control_json_has_simulate_indices_and_the_net_power() {
    let run = |args: &[&str]| {
        let mut all = args.to_vec();
        all.extend_from_slice(&["--duration", "2", "--seed", "5"]);
        all.extend_from_slice(&["--set", "simulation.warmup=0.5"]);
        let o = hiirs(&all);
        assert!(o.status.success(), "{}", stderr(&o));
        o
    };
    let reference = json(&run(&["simulate", "--json"]));
    let constant = json(&run(&["control", "--controller", "constant", "--json"]));
    assert_eq!(constant["indices"], reference["indices"]);
    assert_eq!(constant["energy"], reference["energy"]);
    let sky = json(&run(&[
        "control",
        "--controller",
        "skyhook",
        "--set",
        "control.skyhook_damping=4000",
        "--json",
    ]));
    let j3 = sky["indices"]["harvested_power"].as_f64().unwrap();
    let net = sky["net_power"].as_f64().unwrap();
    assert!((net - (0.9 * j3 - 2.0)).abs() < 1e-9, "{net} {j3}");
    assert_eq!(sky["self_powered"].as_bool().unwrap(), net >= 0.0);
    assert_eq!(sky["control"]["controller"], "skyhook");
    assert_eq!(sky["parameters"]["control.skyhook_damping"], 4000.0);
    assert!(sky["control"]["open_circuit_share"].as_f64().unwrap() > 0.0);
    assert!(sky["energy"]["relative_residual"].as_f64().unwrap().abs() < 1e-3);
    for key in ["ride_comfort", "road_holding", "harvested_power"] {
        assert!(sky["indices"][key].is_number(), "{key}");
    }
    let text =
        String::from_utf8(run(&["control", "--controller", "groundhook", "-q"]).stdout).unwrap();
    assert!(
        text.contains("controller groundhook") && text.contains("net electrical power"),
        "{text}"
    );
}
