//! `hiirs pareto`: the NSGA-II front of the HIIRS (Table 8, Figs. 9–11); `--verify
//! nonlinear` simulates the final front with the nonlinear model.

use hiirs_report::output::OutputDir;
use hiirs_study::constraint::parse_constraints;
use hiirs_study::front::{self, extreme_spectra, ParetoSettings};
use hiirs_study::front_verify::{self, VerifiedFront, VerifySettings};
use hiirs_study::front_verify_store::store_path;
use hiirs_study::optimize::{check_sizes, variables_from_lists};
use hiirs_study::problem::Failures;
use hiirs_study::SuspensionKind;

use crate::cli::{GlobalArgs, ParetoArgs};
use crate::progress::Bar;
use crate::stdout::{print, print_json, Outcome};

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &ParetoArgs) -> Outcome {
    let config = super::load_config(global)?;
    let s = &args.search;
    check_sizes(args.population, args.generations)?;
    let settings = ParetoSettings {
        variables: variables_from_lists(
            SuspensionKind::Hiirs,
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
    let verify = verify_settings(args, &settings);
    if let Some(v) = &verify {
        // The settings alone, before the search (the front's size is not known yet).
        front_verify::check(&config, v, 1)?;
    }
    let mut out = args.out.as_deref().map(OutputDir::create).transpose()?;
    let (report, verification) = {
        let bar = Bar::new(global.quiet);
        let report = front::run(&config, &settings, &bar)?;
        let verification = verify
            .as_ref()
            .map(|v| front_verify::verify(&config, &report, v, &bar))
            .transpose()?;
        (report, verification)
    };
    if let Some(out) = &mut out {
        let spectra = extreme_spectra(&config, &report, 400)?;
        hiirs_report::front::write_outputs(out, &report, &spectra, verification.as_ref())?;
        super::finish_and_list(out, global.quiet)?;
    }
    match (&verification, s.json) {
        (Some(verification), true) => print_json(&VerifiedFront {
            report: &report,
            verification,
        })?,
        (None, true) => print_json(&report)?,
        (v, false) => {
            let mut text = hiirs_report::front::render_table(&report);
            if let Some(v) = v {
                text.push_str(&hiirs_report::front_verify::render_verification(v));
            }
            print(&text)?
        }
    }
    if let Some(e) = verification.as_ref().and_then(|v| v.failure()) {
        return Err(e.into());
    }
    match report.feasibility.shortfall(&settings.constraints) {
        Some(e) => Err(e.into()),
        None => Ok(()),
    }
}

/// The verification asked for, with the defaults of what was not given; with a checkpoint,
/// its finished designs are kept beside it (`FILE.verify.json`).
fn verify_settings(args: &ParetoArgs, search: &ParetoSettings) -> Option<VerifySettings> {
    args.verify.as_ref()?;
    let defaults = VerifySettings::default();
    Some(VerifySettings {
        seeds: args.seeds.unwrap_or(defaults.seeds),
        first_seed: defaults.first_seed,
        duration: args.duration.unwrap_or(defaults.duration),
        store: (search.checkpoint.as_ref())
            .or(search.resume.as_ref())
            .map(|p| store_path(p)),
    })
}
