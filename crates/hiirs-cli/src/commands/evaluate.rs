//! `hiirs evaluate`: the indices of one design, or of a CSV batch of designs on all cores.

use std::path::Path;

use hiirs_config::Config;
use hiirs_report::cornering::{cornering_csv, cornering_table, CorneringJson};
use hiirs_report::indices::{batch_csv_header, batch_csv_rows, indices_table, IndicesJson};
use hiirs_study::{cornering, design, Progress, StudyError, SuspensionKind};

use crate::cli::{EvaluateArgs, EvaluateInput, GlobalArgs};
use crate::csv_in::{DesignRows, Row};
use crate::progress::Bar;
use crate::stdout::{note, print, print_bytes, print_json, Outcome};

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &EvaluateArgs) -> Outcome {
    let config = super::load_config(global)?;
    let kinds = &args.suspension.0;
    if args.input == EvaluateInput::Cornering {
        return run_cornering(&config, kinds, args);
    }
    if args.csv {
        return Err(StudyError::Input(
            "--csv prints the cornering figures: give it with --input cornering (a batch \
             writes CSV already)"
                .into(),
        )
        .into());
    }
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

/// `--input cornering`: the cornering figures of each suspension (docs/model.md §11) as a
/// table, JSON or CSV.
fn run_cornering(config: &Config, kinds: &[SuspensionKind], args: &EvaluateArgs) -> Outcome {
    if args.batch.is_some() {
        return Err(StudyError::Input(
            "--input cornering evaluates the one design of the config; --batch evaluates the \
             road indices of many"
                .into(),
        )
        .into());
    }
    let mut results = Vec::new();
    for &kind in kinds {
        results.push((kind, cornering::evaluate_cornering(config, kind)?));
    }
    if args.csv {
        return print_bytes(&cornering_csv(&results)?);
    }
    if !args.json {
        return print(&cornering_table(&results));
    }
    let objects: Vec<CorneringJson> = results
        .iter()
        .map(|(k, c)| CorneringJson::new(*k, *c, config))
        .collect();
    match objects.as_slice() {
        [one] => print_json(one),
        many => print_json(&many),
    }
}

/// Rows read, evaluated (in parallel) and written at a time: some 0.1–0.3 s of work on two
/// cores and a few MB, whatever the number of rows in the file.
const CHUNK_ROWS: usize = 1024;

/// A batch: the header names config keys, one design per row, read, evaluated and written
/// in chunks of [`CHUNK_ROWS`] rows, in the file's order. Standard output receives each
/// chunk as it is done, and so does `--out`'s temporary file, which replaces the target at
/// the end.
fn run_batch(
    base: &Config,
    kinds: &[SuspensionKind],
    path: &Path,
    out: Option<&Path>,
    quiet: bool,
) -> Outcome {
    let file = path.display().to_string();
    let mut reader = DesignRows::open(path)?;
    let header = reader.header().to_vec();
    design::check_columns(base, &header).map_err(|e| e.context(&file))?;
    let evaluator = design::DesignEvaluator::new(base, &header)?;
    let mut sink = Sink::new(out)?;
    sink.write(&batch_csv_header(&header)?)?;
    let (mut rows, mut failures) = (0, 0);
    let bar = Bar::new(quiet);
    loop {
        let chunk = reader.next_chunk(CHUNK_ROWS)?;
        if chunk.is_empty() {
            break;
        }
        rows += chunk.len();
        let (bytes, failed) = evaluate_chunk(&evaluator, &header, kinds, &file, chunk, &bar)?;
        failures += failed;
        sink.write(&bytes)?;
    }
    drop(bar);
    sink.finish()?;
    if failures > 0 {
        return Err(StudyError::Input(format!(
            "{failures} of {rows} rows of {file} failed (the others were evaluated and written)"
        ))
        .into());
    }
    Ok(())
}

/// Evaluates one chunk of rows: the CSV of its results and the number of rows that failed,
/// each reported on standard error by its line (a row that could not be read is reported
/// and left out of the results).
fn evaluate_chunk(
    evaluator: &design::DesignEvaluator,
    header: &[String],
    kinds: &[SuspensionKind],
    file: &str,
    chunk: Vec<Row>,
    bar: &Bar,
) -> Result<(Vec<u8>, usize), StudyError> {
    let (mut lines, mut values) = (Vec::new(), Vec::new());
    let mut unreadable = Vec::new();
    for (line, row) in chunk {
        match row {
            Ok(v) => {
                lines.push(line);
                values.push(v);
            }
            Err(e) => unreadable.push((line, e)),
        }
    }
    bar.stage("evaluating designs", values.len() as u64);
    let results = design::evaluate_batch_with(evaluator, header, &values, kinds, bar);
    let mut messages = Vec::with_capacity(results.len());
    let mut unread = unreadable.into_iter().peekable();
    for (line, result) in lines.iter().zip(&results) {
        while let Some((at, e)) = unread.next_if(|(at, _)| at < line) {
            note(&format!("hiirs: {file}: line {at}: {e}"));
        }
        messages.push(result.as_ref().err().map(|e| {
            let message = format!("{file}: line {line}: {e}");
            note(&format!("hiirs: {message}"));
            message
        }));
    }
    let failed = messages.iter().flatten().count() + unread.len();
    for (at, e) in unread {
        note(&format!("hiirs: {file}: line {at}: {e}"));
    }
    let bytes = batch_csv_rows(header, &values, &results, &messages)?;
    Ok((bytes, failed))
}

/// Where the results of a batch go: standard output or a file written atomically
/// ([`hiirs_files::AtomicFile`]), chunk by chunk either way; the file replaces its target
/// once every chunk is written.
enum Sink {
    Stdout,
    File(Box<hiirs_files::AtomicFile>),
}

impl Sink {
    /// Standard output, or the file `out`, checked and opened before any row is read.
    fn new(out: Option<&Path>) -> Result<Self, StudyError> {
        Ok(match out {
            Some(path) => Sink::File(Box::new(hiirs_files::AtomicFile::create(path)?)),
            None => Sink::Stdout,
        })
    }

    fn write(&mut self, bytes: &[u8]) -> Outcome {
        match self {
            Sink::Stdout => print_bytes(bytes),
            Sink::File(file) => Ok(file.write_all(bytes).map_err(StudyError::from)?),
        }
    }

    fn finish(self) -> Outcome {
        match self {
            Sink::Stdout => Ok(()),
            Sink::File(file) => Ok(file.commit().map_err(StudyError::from)?),
        }
    }
}
