//! Shared helpers: run the binary, read its streams, parse its JSON, check its input errors.

use std::path::Path;
use std::process::{Command, Output};

/// Runs `hiirs` with these arguments.
pub fn hiirs(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hiirs"))
        .args(args)
        .output()
        .expect("binary runs")
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The JSON on standard output of a successful run.
pub fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

/// Bad input: exit code 2 and a single line naming what is wrong.
pub fn assert_input_error(args: &[&str], needle: &str) {
    let o = hiirs(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: '{err}' lacks '{needle}'");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: not one line: {err}"
    );
}

/// A numerical failure: exit code 1 and a single line containing `needle`.
pub fn assert_numerical_error(args: &[&str], needle: &str) {
    let o = hiirs(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: '{err}' lacks '{needle}'");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}
