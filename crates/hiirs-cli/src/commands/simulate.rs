//! `hiirs simulate`: the nonlinear time-domain model; `--compare` against the linear indices.

use hiirs_config::Config;
use hiirs_report::output::OutputDir;
use hiirs_study::simulate::{
    self, compare_config, cornering_summary, scenario, ComparisonSummary, SimulationRequest,
    SimulationSummary,
};

use crate::cli::{GlobalArgs, SimulateArgs};
use crate::progress::Bar;
use crate::stdout::{print, print_json, Outcome};

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &SimulateArgs) -> Outcome {
    let config = super::load_config(global)?;
    if args.compare {
        return run_compare(&config, global, args);
    }
    let scenario = scenario(&config, &request(args))?;
    let window = hiirs_report::simulate::plot_window(args.window, scenario.duration)?;
    let mut out = args.out.as_deref().map(OutputDir::create).transpose()?;
    // Before the simulation: the frequency-domain check is cheap and fails fast.
    let resolution = simulate::record_resolution(&scenario, &config)?;
    let result = {
        let bar = Bar::new(global.quiet);
        simulate::run(&scenario, &bar)?
    };
    let cornering = cornering_summary(&scenario, &result)?;
    let mut summary = SimulationSummary::new(&result, &scenario, &config);
    summary.cornering = cornering.as_ref();
    summary.record_resolution = resolution;
    if let Some(out) = &mut out {
        hiirs_report::simulate::write_outputs(out, &result, &summary, &scenario, window)?;
        out.finish()?;
    }
    if args.json {
        print_json(&summary)
    } else {
        let mut text = hiirs_report::simulate::summary_text(&result);
        if let Some(c) = &cornering {
            text.push_str(&hiirs_report::simulate::cornering_text(c));
        }
        if let Some(note) = summary
            .record_resolution
            .and_then(|r| hiirs_report::simulate::record_resolution_note(&r))
        {
            text.push_str(&note);
        }
        print(&text)
    }
}

fn request(args: &SimulateArgs) -> SimulationRequest {
    SimulationRequest {
        suspension: args.suspension,
        input: args.input,
        duration: args.duration,
        seed: args.seed,
        frequency: args.frequency,
        amplitude: args.amplitude,
        height: args.height,
        length: args.length,
        tracks: args.tracks,
        weighting: args.weighting,
    }
}

fn run_compare(config: &Config, global: &GlobalArgs, args: &SimulateArgs) -> Outcome {
    let duration = args.duration.unwrap_or(config.simulation.duration);
    let c = {
        let bar = Bar::new(global.quiet);
        compare_config(config, args.seeds as usize, args.seed, duration, &bar)?
    };
    let summary = ComparisonSummary::new(&c, config);
    if let Some(dir) = &args.out {
        let mut out = OutputDir::create(dir)?;
        out.write(
            "compare.json",
            hiirs_report::json_text(&summary)?.as_bytes(),
        )?;
        out.finish()?;
    }
    if args.json {
        print_json(&summary)
    } else {
        print(&hiirs_report::simulate::comparison_table(&c))
    }
}
