//! The rendering of a single-objective optimisation (`hiirs optimize`): the paper's Tables
//! 5 and 6 layout, ours beside the paper's.

use hiirs_model::SuspensionKind;
use hiirs_study::constraint::constraint_list;
use hiirs_study::optimize::OptimizeReport;
use hiirs_study::Index;

use crate::format::{bound as fmt_bound, table_value};
use crate::table::text_table;

/// The readable report of `hiirs optimize`: the initial and the optimised design with their
/// indices, as in the paper's Tables 5 and 6, with the paper's values beside ours when the
/// run is one of its cases.
pub fn render_table(report: &OptimizeReport) -> String {
    let s = &report.settings;
    let mut out = format!(
        "{} minimising {}{} — GA population {}, {} generations, {} evaluations, seed {}\n",
        s.suspension.label(),
        if s.objective.maximised() { "−" } else { "" },
        s.objective.label(),
        s.population,
        report.generations,
        report.evaluations,
        s.seed
    );
    let paper = report.paper.as_ref();
    let mut header = vec!["quantity", "range", "initial", "optimised"];
    if paper.is_some() {
        header.extend(["paper initial", "paper optimised"]);
    }
    let cell = |v: Option<f64>| v.map(table_value).unwrap_or_else(|| "—".into());
    let mut rows: Vec<Vec<String>> = Vec::new();
    for (k, v) in s.variables.iter().enumerate() {
        let mut row = vec![
            format!("{} ({})", v.symbol(), v.key),
            format!(
                "[{}, {}]{}",
                fmt_bound(v.lower),
                fmt_bound(v.upper),
                if v.log { " log" } else { "" }
            ),
            table_value(report.initial.design[k].1),
            table_value(report.best.design[k].1),
        ];
        if let Some(p) = paper {
            row.push(cell(p.initial_value(&v.key)));
            row.push(cell(p.best_value(&v.key)));
        }
        rows.push(row);
    }
    let shown: Vec<Index> = Index::ALL
        .into_iter()
        .filter(|o| s.suspension == SuspensionKind::Hiirs || !o.hiirs_only())
        .collect();
    for o in shown {
        let mut row = vec![
            format!("{}{}", o.label(), if o == s.objective { " *" } else { "" }),
            String::new(),
            table_value(o.value(&report.initial.indices)),
            table_value(o.value(&report.best.indices)),
        ];
        if let Some(p) = paper {
            row.push(cell(p.initial_value(o.key())));
            row.push(cell(p.best_value(o.key())));
        }
        rows.push(row);
    }
    out.push_str(&text_table(&header, &rows));
    if let Some(line) = shortfall_line(report) {
        out.push_str(&line);
    }
    if let Some(line) = crate::format::set_aside_line(report.set_aside, report.evaluations) {
        out.push_str(&line);
    }
    if let Some(p) = paper {
        out.push_str(&format!(
            "paper: Guo et al. 2023, {}; docs/model.md §7 lists the expected gaps (the paper's \
             initial column is not reproducible)\n",
            p.source
        ));
    }
    out
}

/// When the best design breaks a constraint: the line that says no design met them, the
/// least total violation and that it is the design shown.
fn shortfall_line(report: &OptimizeReport) -> Option<String> {
    let f = &report.feasibility;
    (!f.feasible).then(|| {
        format!(
            "no design met the constraints {}: the optimised column is the design of least \
             total violation found, {:.4} (each violation relative to its bound)\n",
            constraint_list(&report.settings.constraints),
            f.least_violation
        )
    })
}
