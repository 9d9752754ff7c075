//! `hiirs evaluate`: the indices of one design, or of a CSV batch of designs on all cores.

use std::path::Path;

use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_spectra::{Evaluator, Indices};
use rayon::prelude::*;
use serde_json::Value;

use crate::cli::{EvaluateArgs, GlobalArgs};
use crate::output::{
    atomic_write, index_values, indices_json, progress_bar, text_table, CliError, INDEX_COLUMNS,
};

use super::load_config;

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &EvaluateArgs) -> Result<(), CliError> {
    let config = load_config(global)?;
    if let Some(batch) = &args.batch {
        return run_batch(
            &config,
            args.suspension.kinds(),
            batch,
            args.out.as_deref(),
            global.quiet,
        );
    }
    let evaluator = config.evaluator()?;
    let mut results = Vec::new();
    for kind in args.suspension.kinds() {
        results.push((kind, evaluate(&config, &evaluator, kind)?));
    }
    if args.json {
        let objects: Vec<Value> = results
            .iter()
            .map(|(k, i)| indices_json(*k, i, &config))
            .collect();
        let value = if objects.len() == 1 {
            objects.into_iter().next().expect("one")
        } else {
            Value::Array(objects)
        };
        println!(
            "{}",
            serde_json::to_string_pretty(&value).expect("serialisable")
        );
    } else {
        print!("{}", indices_table(&results));
    }
    Ok(())
}

/// Evaluates one suspension of a config.
pub fn evaluate(
    config: &Config,
    evaluator: &Evaluator,
    kind: SuspensionKind,
) -> Result<Indices, CliError> {
    let car = config.half_car(kind)?;
    Ok(evaluator.evaluate(&car)?)
}

/// The readable table of `hiirs evaluate`.
pub fn indices_table(results: &[(SuspensionKind, Indices)]) -> String {
    let header = [
        "suspension",
        "J1 ride comfort m/s²",
        "J2 road holding N",
        "J3 power W",
        "J3 separate W",
        "bounce m/s²",
        "roll rad/s²",
    ];
    let rows: Vec<Vec<String>> = results
        .iter()
        .map(|(kind, i)| {
            vec![
                kind.label().to_string(),
                format!("{:.4}", i.ride_comfort),
                format!("{:.1}", i.road_holding),
                format!("{:.2}", i.harvested_power),
                format!("{:.2}", i.harvested_power_separate),
                format!("{:.4}", i.bounce_acceleration),
                format!("{:.4}", i.roll_acceleration),
            ]
        })
        .collect();
    text_table(&header, &rows)
}

/// One row of the batch: its line number in the file, and its key/value pairs.
struct Row {
    line: u64,
    values: Vec<String>,
}

fn run_batch(
    base: &Config,
    kinds: Vec<SuspensionKind>,
    path: &Path,
    out: Option<&Path>,
    quiet: bool,
) -> Result<(), CliError> {
    let unreadable =
        |e: csv::Error| CliError::Input(format!("cannot read {}: {e}", path.display()));
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(unreadable)?;
    let header: Vec<String> = reader
        .headers()
        .map_err(unreadable)?
        .iter()
        .map(String::from)
        .collect();
    if header.is_empty() || header.iter().all(|h| h.is_empty()) {
        return Err(CliError::Input(format!(
            "{}: the header row must name config keys",
            path.display()
        )));
    }
    // Unknown columns are an error for the whole file: every row would fail the same way.
    let mut probe = base.clone();
    for key in &header {
        if let Err(e) = probe.set(key, &probe_value(base, key)) {
            return Err(CliError::Input(format!(
                "{}: column '{key}': {e}",
                path.display()
            )));
        }
    }
    let mut rows = Vec::new();
    let mut read_errors = Vec::new();
    for record in reader.records() {
        match record {
            Ok(r) => rows.push(Row {
                line: r.position().map(|p| p.line()).unwrap_or(0),
                values: r.iter().map(String::from).collect(),
            }),
            Err(e) => read_errors.push(format!("{}: {e}", path.display())),
        }
    }
    let road_keys = header
        .iter()
        .any(|k| k.starts_with("road.") || k.starts_with("integration."));
    let shared = base.evaluator()?;
    let bar = progress_bar(rows.len() as u64, "evaluating designs", quiet);
    let results: Vec<Result<Vec<(SuspensionKind, Indices)>, String>> = rows
        .par_iter()
        .map(|row| {
            let r = evaluate_row(base, &header, row, &kinds, &shared, road_keys)
                .map_err(|e| format!("{}: line {}: {e}", path.display(), row.line));
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let mut writer = csv::Writer::from_writer(Vec::new());
    let mut columns = header.clone();
    columns.push("suspension".into());
    columns.extend(INDEX_COLUMNS.iter().map(|c| c.to_string()));
    columns.push("error".into());
    writer
        .write_record(&columns)
        .map_err(|e| CliError::Failure(e.to_string()))?;
    let mut failures = read_errors.len();
    for e in &read_errors {
        eprintln!("hiirs: {e}");
    }
    for (row, result) in rows.iter().zip(&results) {
        match result {
            Ok(per_kind) => {
                for (kind, indices) in per_kind {
                    let mut record = row.values.clone();
                    record.push(kind.name().into());
                    record.extend(index_values(indices).iter().map(|v| v.to_string()));
                    record.push(String::new());
                    writer
                        .write_record(&record)
                        .map_err(|e| CliError::Failure(e.to_string()))?;
                }
            }
            Err(message) => {
                failures += 1;
                eprintln!("hiirs: {message}");
                let mut record = row.values.clone();
                record.resize(header.len(), String::new());
                record.push(String::new());
                record.extend(INDEX_COLUMNS.iter().map(|_| String::new()));
                record.push(message.clone());
                writer
                    .write_record(&record)
                    .map_err(|e| CliError::Failure(e.to_string()))?;
            }
        }
    }
    let bytes = writer
        .into_inner()
        .map_err(|e| CliError::Failure(e.to_string()))?;
    match out {
        Some(p) => atomic_write(p, &bytes)?,
        None => {
            use std::io::Write;
            std::io::stdout()
                .write_all(&bytes)
                .map_err(|e| CliError::Failure(e.to_string()))?;
        }
    }
    if failures > 0 {
        return Err(CliError::Input(format!(
            "{failures} of {} rows of {} failed (the others were evaluated and written)",
            rows.len() + read_errors.len(),
            path.display()
        )));
    }
    Ok(())
}

/// A valid value for a column's key, used to check the header before reading rows.
fn probe_value(base: &Config, key: &str) -> String {
    if key == "road.class" {
        "C".into()
    } else {
        base.get(key)
            .map(|v| v.to_string())
            .unwrap_or_else(|_| "0".into())
    }
}

fn evaluate_row(
    base: &Config,
    header: &[String],
    row: &Row,
    kinds: &[SuspensionKind],
    shared: &Evaluator,
    road_keys: bool,
) -> Result<Vec<(SuspensionKind, Indices)>, CliError> {
    if row.values.len() != header.len() {
        return Err(CliError::Input(format!(
            "expected {} fields, found {}",
            header.len(),
            row.values.len()
        )));
    }
    let mut config = base.clone();
    for (key, value) in header.iter().zip(&row.values) {
        config.set(key, value)?;
    }
    config.validate()?;
    let own;
    let evaluator = if road_keys {
        own = config.evaluator()?;
        &own
    } else {
        shared
    };
    kinds
        .iter()
        .map(|&kind| Ok((kind, evaluate(&config, evaluator, kind)?)))
        .collect()
}
