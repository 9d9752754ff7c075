//! `hiirs reproduce`: the paper's whole study into one report folder.

use std::time::Instant;

use hiirs_report::output::OutputDir;
use hiirs_report::reproduce::{build_document, write_report};
use hiirs_study::reproduce::{self, Budget};

use crate::cli::{GlobalArgs, ReproduceArgs};
use crate::progress::Bar;
use crate::stdout::{note, Outcome};

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &ReproduceArgs) -> Outcome {
    let started = Instant::now();
    let config = super::load_config(global)?;
    let mut out = OutputDir::create(&args.out)?;
    let budget = if args.quick {
        Budget::quick()
    } else {
        Budget::full()
    };
    let kind = if args.quick { "quick" } else { "full" };
    if !global.quiet {
        note(&format!(
            "reproducing Guo et al. 2023 into {} ({kind} budget, seed {})",
            args.out.display(),
            args.seed
        ));
    }
    let results = {
        let bar = Bar::new(global.quiet);
        reproduce::run(&config, &budget, args.seed, args.quick, &bar)?
    };
    if let (Some(m), false) = (&results.models, global.quiet) {
        note(&models_note(m));
    }
    let document = build_document(&results)?;
    write_report(&mut out, &results, &document)?;
    let seconds = started.elapsed().as_secs_f64();
    let run = serde_json::json!({
        "seed": args.seed,
        "quick": args.quick,
        "wall_seconds": seconds,
        "files": out.written(),
        "threads": rayon::current_num_threads(),
    });
    out.write("run.json", hiirs_report::json_text(&run)?.as_bytes())?;
    out.finish()?;
    if !global.quiet {
        note(&format!(
            "wrote {} ({} files, {seconds:.1} s, seed {})",
            args.out.join("index.html").display(),
            out.written().len(),
            args.seed
        ));
    }
    Ok(())
}

/// The roads the HIIRS of both models were simulated on, as the report states them.
fn models_note(m: &reproduce::models::ModelComparison) -> String {
    let seeds = |first: u64, n: usize| format!("{}–{}", first, first + n.max(1) as u64 - 1);
    let v = m.fronts.first().map(|f| &f.verification);
    let fronts = v
        .map(|v| {
            format!(
                "; the fronts' designs on seeds {} of {} s",
                seeds(v.seed_first, v.seeds),
                v.duration
            )
        })
        .unwrap_or_default();
    format!(
        "equivalent model: the HIIRS optima simulated nonlinearly on seeds {} of {} s{fronts}",
        seeds(m.seeds.first().copied().unwrap_or(0), m.seeds.len()),
        m.duration
    )
}
