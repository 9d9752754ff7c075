//! The checkpoint loader and the whole-checkpoint verification of `Executor::resume`: any file
//! is resumed or refused with an error, never a panic. The first byte chooses how the rest
//! is used: as the raw file; as JSON resealed with a correct digest (to get past the
//! digest and exercise the structural checks); or as edits of a valid checkpoint, resealed.
#![no_main]

use hiirs_optim::test_problems::Zdt1;
use hiirs_optim::verify::{content_digest, DIGEST_FIELD};
use hiirs_optim::{Executor, Nsga2, Nsga2Settings, Termination};
use libfuzzer_sys::fuzz_target;
use serde_json::Value;
use std::path::PathBuf;
use std::sync::OnceLock;

fn algorithm() -> Nsga2 {
    Nsga2::new(Nsga2Settings {
        population_size: 4,
        ..Default::default()
    })
    .unwrap()
}

fn dir() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("hiirs-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    })
}

/// A valid checkpoint (3 variables, population 4, 2 generations) to edit.
fn valid() -> &'static Value {
    static VALID: OnceLock<Value> = OnceLock::new();
    VALID.get_or_init(|| {
        let path = dir().join("valid.json");
        Executor::new(&Zdt1::new(3), algorithm(), 1)
            .termination(Termination::MaxGenerations(2))
            .checkpoint(&path)
            .run()
            .unwrap();
        serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap()
    })
}

fn reseal(mut v: Value) -> Vec<u8> {
    if v.is_object() {
        let digest = content_digest(&v);
        v[DIGEST_FIELD] = Value::String(digest);
    }
    serde_json::to_vec(&v).unwrap()
}

/// Every leaf and container of a value, as JSON pointers.
fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    out.push(at.clone());
    match v {
        Value::Object(m) => m.iter().for_each(|(k, c)| pointers(c, format!("{at}/{k}"), out)),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, c)| pointers(c, format!("{at}/{i}"), out)),
        _ => {}
    }
}

/// Applies edits, 4 bytes each: which node (2 bytes), what to do (1), a value byte (1).
fn edit(data: &[u8]) -> Value {
    let mut v = valid().clone();
    for e in data.chunks_exact(4).take(16) {
        let mut all = Vec::new();
        pointers(&v, String::new(), &mut all);
        let at = &all[usize::from(u16::from_le_bytes([e[0], e[1]])) % all.len()];
        let Some(node) = v.pointer_mut(at) else {
            continue;
        };
        let b = e[3];
        *node = match e[2] % 8 {
            0 => Value::from(f64::from(b) - 128.0),
            1 => Value::from(u64::from(b) * 1_000_003),
            2 => Value::from(-(i64::from(b))),
            3 => Value::Null,
            4 => Value::String(format!("{b}")),
            5 => match node.take() {
                Value::Array(mut a) if !a.is_empty() => {
                    a.remove(usize::from(b) % a.len());
                    Value::Array(a)
                }
                other => other,
            },
            6 => match node.take() {
                Value::Array(mut a) if !a.is_empty() => {
                    let x = a[usize::from(b) % a.len()].clone();
                    a.push(x);
                    Value::Array(a)
                }
                other => other,
            },
            _ => match node.as_f64() {
                Some(x) => Value::from(x * (1.0 + f64::from(b) * 1e-3)),
                None => node.take(),
            },
        };
    }
    v
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let bytes = match mode % 3 {
        0 => rest.to_vec(),
        1 => match serde_json::from_slice::<Value>(rest) {
            Ok(v) => reseal(v),
            Err(_) => return,
        },
        _ => reseal(edit(rest)),
    };
    let path = dir().join("input.json");
    std::fs::write(&path, bytes).unwrap();
    let problem = Zdt1::new(3);
    if let Ok(executor) = Executor::resume(&problem, algorithm(), &path) {
        // A checkpoint that passed verification must continue without panic.
        let _ = executor
            .termination(Termination::MaxGenerations(3))
            .run();
    }
});
