//! The configuration's TOML parser and `--set` overrides: any input is a configuration or a
//! one-line error, never a panic, and the error never echoes a long input.
#![no_main]

use hiirs_config::Config;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Config::from_toml_str(text, "fuzz.toml") {
        Ok(config) => {
            config.validate().expect("a parsed configuration validates");
        }
        Err(e) => {
            let message = e.to_string();
            assert!(!message.contains('\n'), "multi-line error: {message}");
            assert!(message.len() < 1200, "long error of {} bytes", message.len());
        }
    }
    // Each line as a `--set key=value` override on the defaults.
    let mut config = Config::default();
    for line in text.lines().take(8) {
        if let Err(e) = config.apply_override(line) {
            let message = e.to_string();
            assert!(!message.contains('\n') && message.len() < 600, "{message}");
            config = Config::default();
        }
    }
});
