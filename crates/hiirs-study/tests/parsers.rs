//! Issue 15: the parsers of files users write — the targets TOML and the batch of designs —
//! never panic on arbitrary input and answer bad input with a one-line input error (the
//! config TOML and the checkpoint JSON are fuzzed with cargo-fuzz, `scripts/fuzz-short.sh`).

use hiirs_config::Config;
use hiirs_study::calibrate::Targets;
use hiirs_study::design::{check_columns, evaluate_batch};
use hiirs_study::{Silent, SuspensionKind};
use proptest::prelude::*;

fn one_line(e: &hiirs_study::StudyError) -> bool {
    !e.to_string().contains('\n') || e.to_string().lines().count() == 1
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_targets_text_never_panics(text in "\\PC{0,400}") {
        if let Err(e) = Targets::from_toml_str(&text, "t.toml") {
            prop_assert!(e.is_input(), "{e}");
            prop_assert!(one_line(&e), "{e}");
        }
    }

    #[test]
    fn targets_shaped_text_never_panics(
        index in "[a-z_]{0,20}",
        value in prop_oneof![Just("1.0".to_string()), Just("-1".to_string()), Just("nan".to_string()), "[0-9.e+-]{1,12}"],
        key in "[a-z_.]{0,30}",
    ) {
        let text = format!("[[case]]\ndesign = {{ \"{key}\" = {value} }}\nmeasured = {{ {index} = {value} }}\n");
        if let Err(e) = Targets::from_toml_str(&text, "t.toml") {
            prop_assert!(e.is_input(), "{e}");
        }
    }

    #[test]
    fn arbitrary_batch_rows_never_panic(
        header in proptest::collection::vec(prop_oneof![
            Just("hiirs.cylinder_bore".to_string()), Just("road.class".to_string()),
            Just("road.roughness".to_string()), Just("traditional.damping".to_string()),
            "[a-z_.]{0,16}"], 0..4),
        cells in proptest::collection::vec("\\PC{0,12}", 0..6),
    ) {
        let base = Config::default();
        match check_columns(&base, &header) {
            Err(e) => prop_assert!(e.is_input(), "{e}"),
            Ok(()) => {
                let rows = vec![cells.clone()];
                let out = evaluate_batch(&base, &header, &rows, &[SuspensionKind::Ts], &Silent);
                // Checked columns always give a batch, one result per row; a row of the
                // wrong width is that row's input error.
                prop_assert!(out.is_ok(), "{:?}", out.err());
                let results = out.unwrap();
                prop_assert_eq!(results.len(), 1);
                if cells.len() != header.len() {
                    let e = results[0].as_ref().unwrap_err();
                    prop_assert!(e.is_input() && e.to_string().contains("fields"), "{e}");
                }
            }
        }
    }
}

#[test]
fn road_class_and_roughness_in_one_batch_are_refused() {
    let keys = ["road.class".to_string(), "road.roughness".to_string()];
    let e = check_columns(&Config::default(), &keys).unwrap_err();
    assert!(
        e.is_input() && e.to_string().contains("alternatives"),
        "{e}"
    );
}

#[test]
fn duplicate_batch_columns_are_refused() {
    let keys = [
        "hiirs.cylinder_bore".to_string(),
        "hiirs.cylinder_bore".to_string(),
    ];
    let e = check_columns(&Config::default(), &keys).unwrap_err();
    assert!(e.to_string().contains("twice"), "{e}");
}

/// User text a targets error echoes (a case name, a quoted key, a value) keeps the message
/// on one short line, however many lines or characters it holds.
#[test]
fn targets_errors_echo_user_text_on_one_short_line() {
    let long = "x".repeat(5000);
    let texts = [
        "[[case]]\nname = '''two\nlines'''\nmeasured = { ride_comfort = 1 }\n".to_string(),
        format!("[[case]]\nname = \"{long}\"\nmeasured = {{ ride_comfort = 1 }}\n"),
        "[[case]]\nname = \"a\"\n\"bad\\nkey\" = 1\nmeasured = { ride_comfort = 1 }\n".to_string(),
        format!("[[case]]\nname = \"a\"\nmeasured = {{ \"{long}\" = 1 }}\n"),
        format!("[[case]]\nname = \"a\"\nmeasured = {{ ride_comfort = \"{long}\\n\" }}\n"),
        format!("[[case]]\nname = \"a\"\ndesign = {{ \"k\\n{long}\" = 1 }}\nmeasured = {{ ride_comfort = 1 }}\n"),
        format!("\"top\\n{long}\" = 1\n"),
    ];
    for text in &texts {
        let e = Targets::from_toml_str(text, "t.toml").expect_err(&text[..40.min(text.len())]);
        let message = e.to_string();
        assert!(e.is_input(), "{message}");
        assert!(!message.contains('\n'), "multi-line error: {message}");
        assert!(message.len() < 400, "long error of {} bytes", message.len());
    }
}
