//! `hiirs optimize`: single-objective GA optimisation (Tables 5–7).

use hiirs_study::constraint::parse_constraints;
use hiirs_study::optimize::{self, variables_from_lists, OptimizeSettings};
use hiirs_study::problem::Failures;

use crate::cli::{GlobalArgs, OptimizeArgs};
use crate::progress::Bar;
use crate::stdout::{print, print_json, Outcome};

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &OptimizeArgs) -> Outcome {
    let config = super::load_config(global)?;
    let s = &args.search;
    let settings = OptimizeSettings {
        suspension: args.suspension,
        objective: args.objective,
        variables: variables_from_lists(
            args.suspension,
            &s.variables,
            &super::key_ranges(&s.bounds)?,
            s.log_space,
        )?,
        population: args.population,
        generations: args.generations,
        seed: s.seed,
        checkpoint: s.checkpoint.clone(),
        resume: s.resume.clone(),
        constraints: parse_constraints(&s.constraints)?,
        failures: Failures::ByModel,
    };
    settings.check()?;
    let report = {
        let bar = Bar::new(global.quiet);
        optimize::run(&config, &settings, &bar)?
    };
    if s.json {
        print_json(&report)?;
    } else {
        print(&hiirs_report::optimize::render_table(&report))?;
    }
    match report.feasibility.shortfall(&settings.constraints) {
        Some(e) => Err(e.into()),
        None => Ok(()),
    }
}
