//! The whole study of Guo et al. (Electronics 2023, 12, 891) from Rust, without any HTML:
//! runs the reproduction with the quick budget and prints its results and every claim of the
//! paper checked against them, as one JSON document.
//!
//! `cargo run -p hiirs-study --release --example study > study.json`

use hiirs_config::Config;
use hiirs_study::reproduce::claims::Claims;
use hiirs_study::reproduce::{self, Budget};
use hiirs_study::{Silent, StudyError, DEFAULT_SEED};

fn main() -> Result<(), StudyError> {
    let results = reproduce::run(
        &Config::default(),
        &Budget::quick(),
        DEFAULT_SEED,
        true,
        &Silent,
    )?;
    let claims = Claims::of(&results)?;
    let agreeing = claims.conclusions.iter().filter(|c| c.agrees).count();
    eprintln!(
        "{agreeing} of {} conclusions of the paper confirmed",
        claims.conclusions.len()
    );
    let json = serde_json::json!({ "results": results, "claims": claims });
    let text = serde_json::to_string_pretty(&json)
        .map_err(|e| StudyError::Numerical(format!("cannot serialise the results: {e}")))?;
    println!("{text}");
    Ok(())
}
