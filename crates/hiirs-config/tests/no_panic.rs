//! Arbitrary `--set` strings and config text never panic the parser: they parse or give a
//! one-line error.

use hiirs_config::{keys, Config};
use proptest::prelude::*;

fn key_strategy() -> impl Strategy<Value = String> {
    let known: Vec<String> = keys()
        .iter()
        .map(|k| k.key.to_string())
        .chain(["road.class".to_string()])
        .collect();
    prop_oneof![
        proptest::sample::select(known),
        "[a-z_.]{0,30}",
        any::<String>(),
    ]
}

fn value_strategy() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| v.to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("1e400".to_string()),
        "[A-Ha-z]{0,3}",
        any::<String>(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn set_never_panics(key in key_strategy(), value in value_strategy(), sep in prop_oneof![Just("="), Just(""), Just("==")]) {
        let mut c = Config::default();
        if let Err(e) = c.apply_override(&format!("{key}{sep}{value}")) {
            prop_assert!(!e.to_string().contains('\n'));
        }
        // Whatever happened, a config that validates can build every model.
        if c.validate().is_ok() {
            for kind in hiirs_model::SuspensionKind::ALL {
                prop_assert!(c.half_car(kind).is_ok());
            }
        }
    }

    #[test]
    fn toml_text_never_panics(text in any::<String>()) {
        if let Err(e) = Config::from_toml_str(&text, "fuzz.toml") {
            prop_assert!(!e.to_string().contains('\n'), "{}", e);
            prop_assert!(e.to_string().len() < 1200, "{} bytes", e.to_string().len());
        }
    }

    #[test]
    fn structured_toml_never_panics(
        section in prop_oneof![Just("vehicle"), Just("hiirs"), Just("road"), Just("vehicle.left"), Just("x")],
        key in "[a-z_]{1,25}",
        value in prop_oneof![
            any::<f64>().prop_map(|v| format!("{v:?}")),
            any::<i64>().prop_map(|v| v.to_string()),
            Just("\"C\"".to_string()),
            Just("true".to_string()),
            Just("[1, 2]".to_string()),
            Just("{ a = 1 }".to_string()),
            Just("nan".to_string()),
            Just("inf".to_string()),
        ],
    ) {
        let text = format!("[{section}]\n{key} = {value}\n");
        if let Err(e) = Config::from_toml_str(&text, "fuzz.toml") {
            prop_assert!(!e.to_string().contains('\n'), "{}", e);
        }
    }
}

/// Every key, text keys too, answers a request for its number with a number or a one-line
/// error naming it (a batch's header is checked this way), never a panic.
#[test]
fn every_key_answers_a_numeric_read() {
    let config = Config::default();
    for key in [
        hiirs_config::ROAD_CLASS_KEY,
        hiirs_config::ARB_GEOMETRY_KEY,
        hiirs_config::MODEL_KEY,
    ] {
        let e = config.get(key).unwrap_err().to_string();
        assert!(e.contains(key) && !e.contains('\n'), "{e}");
    }
    for spec in hiirs_config::keys() {
        assert!(config.get(spec.key).unwrap().is_finite(), "{}", spec.key);
    }
}
