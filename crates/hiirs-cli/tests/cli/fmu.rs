//! `hiirs fmu`: the two .fmu files with the binary named by HIIRS_FMU_BINARY and the
//! configuration's start values; a binary that is not a file is bad input (exit 2), one that
//! cannot be found beside the executable an install failure (exit 1); a bad key exit 2.

use std::process::Command;

use super::helpers::stderr;

fn fmu(binary: Option<&std::path::Path>, args: &[&str]) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hiirs"));
    c.arg("fmu").args(args);
    match binary {
        Some(path) => c.env("HIIRS_FMU_BINARY", path),
        None => c.env_remove("HIIRS_FMU_BINARY"),
    };
    c.output().expect("binary runs")
}

#[test]
fn fmu_writes_both_archives_with_the_named_binary() {
    let dir = tempfile::tempdir().unwrap();
    let binary = dir.path().join("stand-in.so");
    std::fs::write(&binary, b"\x7fELF stand-in").unwrap();
    let out = dir.path().join("out");
    let o = fmu(
        Some(&binary),
        &[
            "--out",
            out.to_str().unwrap(),
            "--set",
            "hiirs.cylinder_bore=0.0437",
            "-q",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for name in ["hiirs-struts.fmu", "hiirs-halfcar.fmu"] {
        let bytes = std::fs::read(out.join(name)).unwrap();
        assert_eq!(&bytes[..2], b"PK", "{name} is a zip");
    }
    let o = fmu(
        Some(&dir.path().join("missing.so")),
        &["--out", out.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("HIIRS_FMU_BINARY"), "{}", stderr(&o));
    assert_eq!(stderr(&o).trim_end().lines().count(), 1);
    let o = fmu(
        Some(&binary),
        &[
            "--out",
            out.to_str().unwrap(),
            "--set",
            "hiirs.cylinder_bore=-1",
        ],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("hiirs.cylinder_bore"));
}

#[test]
fn fmu_beside_the_executable_is_found_or_named() {
    let dir = tempfile::tempdir().unwrap();
    // A copy of the executable in a folder without the FMU binary.
    let exe = dir.path().join("hiirs");
    std::fs::copy(env!("CARGO_BIN_EXE_hiirs"), &exe).unwrap();
    let run = || {
        Command::new(&exe)
            .args(["fmu", "--out", dir.path().join("out").to_str().unwrap()])
            .env_remove("HIIRS_FMU_BINARY")
            .output()
    };
    // Another test thread's fork may still hold the copy open for writing for a moment
    // (ETXTBSY): the executable is run once that descriptor is gone.
    let mut o = run();
    for _ in 0..50 {
        match &o {
            Err(e) if e.kind() == std::io::ErrorKind::ExecutableFileBusy => {
                std::thread::sleep(std::time::Duration::from_millis(100));
                o = run();
            }
            _ => break,
        }
    }
    let o = o.unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("libhiirs_fmu.so") && err.contains("cargo build"),
        "{err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
}
