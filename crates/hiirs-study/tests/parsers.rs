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
