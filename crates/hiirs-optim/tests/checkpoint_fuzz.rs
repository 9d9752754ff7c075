//! A bounded, in-`cargo test` version of the checkpoint fuzzing (`fuzz/`, issue 15 "Also"):
//! arbitrary bytes and random edits of a valid checkpoint, resealed with a correct digest so
//! that the structural checks are reached, are resumed or refused, never a panic.

use hiirs_optim::test_problems::Zdt1;
use hiirs_optim::verify::{content_digest, DIGEST_FIELD};
use hiirs_optim::{Executor, Nsga2, Nsga2Settings, Termination};
use proptest::prelude::*;
use serde_json::Value;
use std::path::Path;
use std::sync::OnceLock;

fn algorithm() -> Nsga2 {
    Nsga2::new(Nsga2Settings {
        population_size: 4,
        ..Default::default()
    })
    .unwrap()
}

fn valid() -> &'static Value {
    static VALID: OnceLock<Value> = OnceLock::new();
    VALID.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("valid.json");
        Executor::new(&Zdt1::new(3), algorithm(), 1)
            .termination(Termination::MaxGenerations(2))
            .checkpoint(&path)
            .run()
            .unwrap();
        serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap()
    })
}

fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    out.push(at.clone());
    match v {
        Value::Object(m) => m
            .iter()
            .for_each(|(k, c)| pointers(c, format!("{at}/{k}"), out)),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, c)| pointers(c, format!("{at}/{i}"), out)),
        _ => {}
    }
}

fn replacement() -> impl Strategy<Value = Value> {
    prop_oneof![
        any::<f64>()
            .prop_filter("JSON numbers are finite", |x| x.is_finite())
            .prop_map(Value::from),
        any::<u64>().prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        prop_oneof![Just(1e300), Just(-1.0), Just(1e20), Just(0.5)].prop_map(Value::from),
        Just(Value::Null),
        Just(Value::Array(vec![])),
        ".{0,8}".prop_map(Value::String),
    ]
}

/// Resumes from `bytes`; if verification passes, runs one more generation.
fn resume(dir: &Path, bytes: &[u8]) {
    let path = dir.join("input.json");
    std::fs::write(&path, bytes).unwrap();
    let problem = Zdt1::new(3);
    if let Ok(executor) = Executor::resume(&problem, algorithm(), &path) {
        let _ = executor.termination(Termination::MaxGenerations(3)).run();
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn edited_checkpoints_never_panic(
        edits in proptest::collection::vec((any::<u16>(), replacement(), any::<bool>()), 1..4),
        reseal in any::<bool>(),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let mut v = valid().clone();
        for (which, new, delete) in edits {
            let mut all = Vec::new();
            pointers(&v, String::new(), &mut all);
            let at = all[usize::from(which) % all.len()].clone();
            let (parent, last) = at.rsplit_once('/').unwrap_or(("", ""));
            if delete {
                match v.pointer_mut(parent) {
                    Some(Value::Array(a)) => { if let Ok(i) = last.parse::<usize>() { if i < a.len() { a.remove(i); } } }
                    Some(Value::Object(m)) => { m.remove(last); }
                    _ => {}
                }
            } else if let Some(node) = v.pointer_mut(&at) {
                *node = new;
            }
        }
        if reseal && v.is_object() {
            let digest = content_digest(&v);
            v[DIGEST_FIELD] = Value::String(digest);
        }
        resume(dir.path(), &serde_json::to_vec(&v).unwrap());
    }

    #[test]
    fn edited_counters_never_panic(
        field in proptest::sample::select(vec!["generation", "evaluations", "elapsed_seconds", "seed", "version"]),
        new in replacement(),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let mut v = valid().clone();
        v[field] = new;
        let digest = content_digest(&v);
        v[DIGEST_FIELD] = Value::String(digest);
        resume(dir.path(), &serde_json::to_vec(&v).unwrap());
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let dir = tempfile::tempdir().unwrap();
        resume(dir.path(), &bytes);
    }
}
