//! Nonsense physics refused with the rule it breaks, and messages that stay one line: the
//! road band under the tyre's envelope limit, the paper's waviness, a sine below the
//! records' Nyquist frequency, a record long enough for its input, one range a key, control
//! characters in echoed text escaped, numbers echoed so that they read back, and a full
//! standard output said on standard error.

use std::fs::OpenOptions;
use std::os::unix::fs::FileTypeExt;
use std::process::{Command, Output, Stdio};

use crate::helpers::{assert_input_error, hiirs, stderr, write};

/// `hiirs ARGS > /dev/full`.
fn to_full_device(args: &[&str]) -> Output {
    let full = OpenOptions::new().write(true).open("/dev/full").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_hiirs"))
        .args(args)
        .stdout(Stdio::from(full))
        .output()
        .expect("binary runs");
    let kind = std::fs::metadata("/dev/full").unwrap().file_type();
    assert!(kind.is_char_device(), "/dev/full is still a device");
    o
}

#[test]
fn a_band_above_the_tyre_envelope_is_refused_naming_the_limit_and_the_speed() {
    assert_input_error(&["evaluate", "--set", "road.f_max=1e9"], "road.f_max");
    assert_input_error(&["evaluate", "--set", "road.f_max=101"], "100 Hz");
    assert_input_error(
        &[
            "evaluate",
            "--set",
            "road.speed=20",
            "--set",
            "road.f_max=80",
        ],
        "road.speed",
    );
    // The paper's band at its speed, and the limit itself, stay valid.
    for args in [
        &["evaluate"][..],
        &["evaluate", "--set", "road.f_max=100"],
        &[
            "evaluate",
            "--set",
            "road.speed=20",
            "--set",
            "road.f_max=55",
        ],
    ] {
        let o = hiirs(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn waviness_outside_the_papers_range_is_refused_with_the_iso_equivalent() {
    assert_input_error(&["evaluate", "--set", "road.waviness=2"], "road.waviness");
    assert_input_error(&["evaluate", "--set", "road.waviness=0.9"], "[1, 1.25]");
    let o = hiirs(&["evaluate", "--set", "road.waviness=2"]);
    assert!(stderr(&o).contains("ISO 8608"), "{}", stderr(&o));
    let o = hiirs(&["evaluate", "--set", "road.waviness=1.25"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = hiirs(&["config"]);
    let text = String::from_utf8_lossy(&o.stdout);
    let line = text.lines().find(|l| l.starts_with("waviness")).unwrap();
    assert!(line.contains("[1, 1.25]"), "{line}");
}

#[test]
fn a_sine_at_or_above_the_records_nyquist_frequency_is_refused() {
    let sine = ["simulate", "--suspension", "ts", "--input", "sine"];
    for frequency in ["1e6", "256"] {
        let args = [&sine[..], &["--frequency", frequency]].concat();
        assert_input_error(&args, "--frequency");
        assert_input_error(&args, "256 Hz");
        assert_input_error(&args, "simulation.output_rate = 512 Hz");
    }
    let args = [
        &sine[..],
        &["--frequency", "300", "--set", "simulation.output_rate=1024"],
    ]
    .concat();
    let o = hiirs(&[&args[..], &["--duration", "0.1"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_record_shorter_than_its_input_is_refused() {
    let ts = ["simulate", "--suspension", "ts", "--duration", "1e-9"];
    for input in ["sine", "step", "bump", "road"] {
        let args = [&ts[..], &["--input", input]].concat();
        assert_input_error(&args, "--duration");
        assert_input_error(&args, "at least");
    }
    // One period of the 3 Hz sine.
    let sine = [
        "simulate",
        "--suspension",
        "ts",
        "--input",
        "sine",
        "--duration",
    ];
    assert_input_error(&[&sine[..], &["0.3"]].concat(), "0.333");
    let o = hiirs(&[&sine[..], &["0.34"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    // The step (at 0.1 s, rising over 10 ms) must lie inside the record.
    let step = ["simulate", "--suspension", "ts", "--input", "step"];
    assert_input_error(&[&step[..], &["--duration", "0.1"]].concat(), "0.11");
    assert_input_error(
        &[
            "simulate",
            "--compare",
            "--seeds",
            "2",
            "--duration",
            "1e-9",
        ],
        "--duration",
    );
}

#[test]
fn a_key_given_two_ranges_is_refused_naming_it() {
    let twice = [
        "--bounds",
        "hiirs.cylinder_bore=0.02:0.03",
        "--bounds",
        "hiirs.cylinder_bore=0.03:0.04",
    ];
    let sensitivity = [
        "sensitivity",
        "--parameters",
        "hiirs.cylinder_bore",
        "--trajectories",
        "2",
    ];
    assert_input_error(&[&sensitivity[..], &twice].concat(), "hiirs.cylinder_bore");
    assert_input_error(&[&sensitivity[..], &twice].concat(), "twice");
    let optimize = [
        "optimize",
        "--suspension",
        "hiirs",
        "--objective",
        "ride_comfort",
        "--generations",
        "1",
        "--population",
        "4",
    ];
    assert_input_error(&[&optimize[..], &twice].concat(), "twice");
    let dir = tempfile::tempdir().unwrap();
    let targets = write(
        dir.path(),
        "t.toml",
        "[[case]]\nname = \"a\"\ndesign = { hiirs.external_resistance = 5 }\n\
         measured = { ride_comfort = 1.5 }\n",
    );
    let calibrate = [
        "calibrate",
        "--targets",
        &targets,
        "--parameters",
        "hiirs.cylinder_bore",
    ];
    assert_input_error(&[&calibrate[..], &twice].concat(), "twice");
}

/// A message echoing `text` with a control character stays on one line, the character
/// shown escaped.
fn assert_escaped(args: &[&str], escaped: &str) {
    let o = hiirs(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(escaped), "{args:?}: '{err}' lacks '{escaped}'");
}

#[test]
fn newlines_and_control_characters_in_echoed_text_are_escaped() {
    assert_escaped(&["evaluate", "--set", "x\ny=1"], r"x\ny");
    assert_escaped(&["evaluate", "--set", "hiirs.cylinder_bore=1\n2"], r"1\n2");
    assert_escaped(
        &["evaluate", "--set", "hiirs.cylinder_bore=\u{1b}[31m"],
        r"\u{1b}[31m",
    );
    assert_escaped(&["--config", "a\nb", "evaluate"], r"a\nb");
    assert_escaped(&["evaluate", "--suspension", "ts\rx"], r"ts\rx");
    let dir = tempfile::tempdir().unwrap();
    let cell = write(dir.path(), "cell.csv", "hiirs.cylinder_bore\n\"0.0\n4\"\n");
    // A design file holds one row a line: a quoted line break leaves a cell open on each
    // of its two lines, and each is refused on a line of its own.
    let o = hiirs(&["evaluate", "--batch", &cell]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let lines: Vec<&str> = err.trim_end().lines().collect();
    assert_eq!(lines.len(), 3, "{err}"); // two rows, then the summary
    assert!(lines.iter().all(|l| l.starts_with("hiirs: ")), "{err}");
    for n in ["line 2", "line 3"] {
        assert!(
            err.contains(&format!("{n}: a quoted cell is not closed")),
            "{err}"
        );
    }
    let column = write(dir.path(), "head.csv", "\"hiirs.cylinder\nbore\"\n0.04\n");
    assert_input_error(
        &["evaluate", "--batch", &column],
        "a quoted cell is not closed",
    );
}

#[test]
fn numbers_are_echoed_so_that_they_read_back() {
    // An extreme value in plain decimal is hundreds of digits, cut to an ellipsis that no
    // longer says what was given; ordinary values stay as written.
    for (args, echoed) in [
        (
            &["evaluate", "--set", "simulation.output_rate=1e-300"][..],
            "simulation.output_rate = 1e-300: ",
        ),
        (
            &["evaluate", "--set", "road.f_max=2.5e300"],
            "road.f_max = 2.5e300: ",
        ),
        (
            &["evaluate", "--set", "road.f_max=101"],
            "road.f_max = 101: ",
        ),
        (
            &["simulate", "--suspension", "ts", "--duration", "1e-300"],
            "--duration 1e-300: ",
        ),
        (
            &[
                "optimize",
                "--suspension",
                "hiirs",
                "--objective",
                "ride_comfort",
                "--variables",
                "hiirs.cylinder_bore",
                "--bounds",
                "hiirs.cylinder_bore=1e300:1e-300",
            ],
            "the lower bound 1e300 must be less than the upper bound 1e-300",
        ),
    ] {
        assert_input_error(args, echoed);
        let err = stderr(&hiirs(args));
        assert!(err.len() < 300, "{args:?}: {} characters: {err}", err.len());
    }
}

#[test]
fn a_full_standard_output_is_said_on_standard_error() {
    for args in [
        &["--help"][..],
        &["--version"],
        &["evaluate", "--help"],
        &["config"],
        &["evaluate", "--json"],
    ] {
        let o = to_full_device(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("hiirs: cannot write"), "{args:?}: {err}");
        assert!(err.contains("standard output"), "{args:?}: {err}");
        assert!(err.contains("No space left on device"), "{args:?}: {err}");
    }
}
