//! `hiirs evaluate`: the indices of one design, or of a CSV batch of designs on all cores.

use std::path::Path;

use hiirs_config::Config;
use hiirs_report::indices::{batch_csv, indices_table, IndicesJson};
use hiirs_study::{design, StudyError, SuspensionKind};

use crate::cli::{EvaluateArgs, GlobalArgs};
use crate::csv_in::read_csv;
use crate::progress::Bar;
use crate::stdout::{note, print, print_bytes, print_json, Outcome};

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &EvaluateArgs) -> Outcome {
    let config = super::load_config(global)?;
    let kinds = &args.suspension.0;
    if let Some(batch) = &args.batch {
        return run_batch(&config, kinds, batch, args.out.as_deref(), global.quiet);
    }
    let evaluator = design::DesignEvaluator::new(&config, &[])?;
    let mut results = Vec::new();
    for &kind in kinds {
        results.push((kind, evaluator.evaluate(&config, kind)?));
    }
    if !args.json {
        return print(&indices_table(&results));
    }
    let objects: Vec<IndicesJson> = results
        .iter()
        .map(|(k, i)| IndicesJson::new(*k, i, &config))
        .collect();
    match objects.as_slice() {
        [one] => print_json(one),
        many => print_json(&many),
    }
}

/// A batch: the header names config keys, one design per row.
fn run_batch(
    base: &Config,
    kinds: &[SuspensionKind],
    path: &Path,
    out: Option<&Path>,
    quiet: bool,
) -> Outcome {
    let file = path.display();
    let (header, rows, read_errors) = read_csv(path)?;
    design::check_columns(base, &header).map_err(|e| e.context(&file.to_string()))?;
    let values: Vec<Vec<String>> = rows.iter().map(|(_, v)| v.clone()).collect();
    let results = {
        let bar = Bar::new(quiet);
        design::evaluate_batch(base, &header, &values, kinds, &bar)?
    };
    for e in &read_errors {
        note(&format!("hiirs: {file}: {e}"));
    }
    let mut messages = Vec::new();
    for ((line, _), result) in rows.iter().zip(&results) {
        if let Err(e) = result {
            let message = format!("{file}: line {line}: {e}");
            note(&format!("hiirs: {message}"));
            messages.push(Some(message));
        } else {
            messages.push(None);
        }
    }
    let bytes = batch_csv(&header, &values, &results, &messages)?;
    match out {
        Some(p) => hiirs_report::output::atomic_write(p, &bytes)?,
        None => print_bytes(&bytes)?,
    }
    let failures = read_errors.len() + messages.iter().flatten().count();
    if failures > 0 {
        return Err(StudyError::Input(format!(
            "{failures} of {} rows of {file} failed (the others were evaluated and written)",
            rows.len() + read_errors.len()
        ))
        .into());
    }
    Ok(())
}
