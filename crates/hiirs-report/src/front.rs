//! The rendering of a three-objective front (`hiirs pareto`): Table 8 beside the paper's,
//! the conflicts, and the files of `--out`.

use hiirs_spectra::{index_field, IndexField, ResponseSpectra};
use hiirs_study::constraint::{constraint_list, total_violation};
use hiirs_study::design::DesignPoint;
use hiirs_study::front::{is_paper_case, Extreme, ParetoReport, PAPER_TABLE8};
use hiirs_study::front_verify::{FrontVerification, VerifiedFront};
use hiirs_study::{paper, StudyError};

use crate::chart::{scatter3d, BarChart, Chart, Series, SeriesLabelPosition};
use crate::csv_out::csv_rows;
use crate::format::{correlation, data_number, table_value};
use crate::indices::{index_column_names, index_values};
use crate::output::OutputDir;
use crate::response;
use crate::table::text_table;

/// How every output states the rank correlations along a front.
pub const CONFLICT_CONVENTION: &str = "rank correlation along the front (Spearman ρ between the \
indices as reported, J3 as power; a conflict: improving one worsens the other):";

fn conflict_word(conflict: Option<bool>) -> &'static str {
    match conflict {
        Some(true) => "conflict",
        Some(false) => "no conflict",
        None => "undetermined",
    }
}

/// The index rows of Table 8, in the paper's order.
const TABLE_ROWS: [&IndexField; 6] = [
    index_field("bounce_acceleration"),
    index_field("roll_acceleration"),
    index_field("ride_comfort"),
    index_field("road_holding"),
    index_field("harvested_power"),
    index_field("harvested_power_separate"),
];

/// The paper's Table 8 value of a config key or index for one of X1, X2, X3.
fn paper_value(x: Extreme, key: &str) -> Option<f64> {
    PAPER_TABLE8[x as usize]
        .iter()
        .find(|(name, _)| *name == key)
        .map(|(_, v)| *v)
}

/// Table 8 with the paper's values beside ours: rows of the variables and indices, columns
/// X1, X2, X3 (and paper X1, X2, X3 for the paper's variables).
pub fn table8_rows(report: &ParetoReport) -> (Vec<String>, Vec<Vec<String>>) {
    let paper = is_paper_case(&report.settings);
    let mut header: Vec<String> = ["quantity", "X1 (best J1)", "X2 (best J2)", "X3 (best J3)"]
        .map(String::from)
        .to_vec();
    if paper {
        header.extend(["paper X1", "paper X2", "paper X3"].map(String::from));
    }
    let mut rows = Vec::new();
    let cell = |v: Option<f64>| v.map(table_value).unwrap_or_else(|| "—".into());
    for (i, v) in report.settings.variables.iter().enumerate() {
        let mut row = vec![format!("{} ({})", v.symbol(), v.key)];
        row.extend(Extreme::ALL.map(|x| table_value(report.extreme(x).design[i].1)));
        if paper {
            row.extend(Extreme::ALL.map(|x| cell(paper_value(x, &v.key))));
        }
        rows.push(row);
    }
    for column in TABLE_ROWS {
        let mut row = vec![column.key.to_string()];
        row.extend(Extreme::ALL.map(|x| table_value(column.number(&report.extreme(x).indices))));
        if paper {
            row.extend(Extreme::ALL.map(|x| cell(paper_value(x, column.key))));
        }
        rows.push(row);
    }
    (header, rows)
}

/// The readable report of `hiirs pareto`: Table 8, the conflicts, the hypervolume and the
/// comparison with the optimised TS.
pub fn render_table(report: &ParetoReport) -> String {
    let s = &report.settings;
    let mut out = format!(
        "HIIRS Pareto front (NSGA-II population {}, {} generations, {} evaluations, seed {}): \
         {} designs, normalised hypervolume {:.4}\n",
        s.population,
        report.generations,
        report.evaluations,
        s.seed,
        report.front.len(),
        report.hypervolume
    );
    if let Some(line) = shortfall_line(report) {
        out.push_str(&line);
    }
    if let Some(line) = crate::format::set_aside_line(report.set_aside, report.evaluations) {
        out.push_str(&line);
    }
    let (header, rows) = table8_rows(report);
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    out.push_str(&text_table(&header, &rows));
    out.push_str(CONFLICT_CONVENTION);
    out.push('\n');
    for c in &report.correlations {
        out.push_str(&format!(
            "  {} vs {}: ρ = {} ({}; paper: {})\n",
            c.a.key(),
            c.b.key(),
            correlation(c.spearman),
            conflict_word(c.conflict),
            conflict_word(paper::conflict(c.a, c.b)),
        ));
    }
    let [ride, road] = &report.ts_optima;
    let x3 = report.extreme(Extreme::MostPower);
    out.push_str(&format!(
        "X3 vs optimised TS (C_e {:.0} for J1, {:.0} for J2): J1 {:+.2} %, J2 {:+.2} % \
         (paper: J1 −{:.2} %, J2 −{:.2} %)\n",
        ride.design[0].1,
        road.design[0].1,
        100.0 * (x3.indices.ride_comfort / ride.indices.ride_comfort - 1.0),
        100.0 * (x3.indices.road_holding / road.indices.road_holding - 1.0),
        paper::PARETO_IMPROVEMENT[0],
        paper::PARETO_IMPROVEMENT[1],
    ));
    out
}

/// When the front's designs break a constraint: the line that says no design met them, the
/// least total violation and the design that has it.
fn shortfall_line(report: &ParetoReport) -> Option<String> {
    let f = &report.feasibility;
    (!f.feasible).then(|| {
        let design = report.front[f.least_violating]
            .design
            .iter()
            .map(|(key, v)| format!("{key} = {}", table_value(*v)))
            .collect::<Vec<_>>()
            .join(", ");
        format!(
            "no design met the constraints {}: the front holds the designs of least total \
             violation; the least, {:.4} (each violation relative to its bound), is front \
             design {} ({design})\n",
            constraint_list(&report.settings.constraints),
            f.least_violation,
            f.least_violating + 1
        )
    })
}

/// Writes the results into `dir` and returns the file names:
/// * `front.csv` (one row per front design: variables, indices, `violation` (its total
///   constraint violation, 0 when it meets them), `feasible` (`true`/`false`), seed) and
///   `front.json` (the report as JSON, with `feasible` and `least_violation`); with a
///   `verification`, `front.csv` gains its nonlinear columns
///   ([`crate::front_verify::csv_header`]) and `front.json` its `verification`;
/// * `extremes.csv`: Table 8 (X1, X2, X3 with the paper's values);
/// * `pareto_3d.svg` (Fig. 9), `pareto_j1_j2.svg`, `pareto_j1_j3.svg`, `pareto_j2_j3.svg`
///   (Fig. 10a–c);
/// * the PSDs of X1–X3 and the J1-optimal TS (Fig. 11a–c): `psd_*.csv`, `frf_*.csv`,
///   `bounce_acceleration_psd.svg`, `roll_acceleration_psd.svg`, `tire_load_psd.svg`, … (as
///   `hiirs response`);
/// * `power.csv`, `power.svg`: the harvested power of X1–X3, ours and the paper's (Fig. 11d);
/// * `hypervolume.csv`, `hypervolume.svg`: the normalised hypervolume per generation.
pub fn write_outputs(
    out: &mut OutputDir,
    report: &ParetoReport,
    spectra: &[(String, ResponseSpectra)],
    verification: Option<&FrontVerification>,
) -> Result<(), StudyError> {
    write_front(out, report, verification)?;
    write_projections(out, report)?;
    // Fig. 11a–c.
    response::write_all(out, spectra)?;
    write_power(out, report)?;
    write_hypervolume(out, report)
}

/// `front.csv`, `front.json`, `extremes.csv`.
fn write_front(
    out: &mut OutputDir,
    report: &ParetoReport,
    verification: Option<&FrontVerification>,
) -> Result<(), StudyError> {
    let seed = report.settings.seed.to_string();
    let mut write = |name: &str, bytes: &[u8]| out.write(name, bytes);
    let keys: Vec<String> = report
        .settings
        .variables
        .iter()
        .map(|v| v.key.clone())
        .collect();
    let mut rows = vec![{
        let mut h = keys.clone();
        h.extend(index_column_names().map(String::from));
        h.extend(["violation", "feasible", "seed"].map(String::from));
        if verification.is_some() {
            h.extend(crate::front_verify::csv_header());
        }
        h
    }];
    for (i, p) in report.front.iter().enumerate() {
        let mut row: Vec<String> = p.design.iter().map(|&(_, v)| data_number(v)).collect();
        row.extend(index_values(&p.indices).map(data_number));
        let violation = total_violation(&report.settings.constraints, &p.indices);
        row.push(data_number(violation));
        row.push((violation <= 0.0).to_string());
        row.push(seed.clone());
        if let Some(v) = verification {
            row.extend(crate::front_verify::csv_cells(&v.designs[i]));
        }
        rows.push(row);
    }
    write("front.csv", csv_rows(&rows)?.as_bytes())?;
    let json = match verification {
        Some(verification) => crate::json_text(&VerifiedFront {
            report,
            verification,
        })?,
        None => crate::json_text(report)?,
    };
    write("front.json", json.as_bytes())?;
    let (header, mut rows) = table8_rows(report);
    rows.insert(0, header);
    write("extremes.csv", csv_rows(&rows)?.as_bytes())?;

    Ok(())
}

/// Figs. 9 and 10: the front in 3-D and its three projections.
fn write_projections(out: &mut OutputDir, report: &ParetoReport) -> Result<(), StudyError> {
    let mut write = |name: &str, bytes: &[u8]| out.write(name, bytes);
    let labels = ["J1 ride comfort, m/s²", "J2 road holding, N", "J3 power, W"];
    let triple = |p: &DesignPoint| {
        [
            p.indices.ride_comfort,
            p.indices.road_holding,
            p.indices.harvested_power,
        ]
    };
    let points: Vec<[f64; 3]> = report.front.iter().map(triple).collect();
    let highlighted: Vec<(String, [f64; 3])> = Extreme::ALL
        .map(|x| (x.name().to_string(), triple(report.extreme(x))))
        .to_vec();
    write(
        "pareto_3d.svg",
        scatter3d(
            &format!(
                "HIIRS Pareto front (Fig. 9; seed {}, {} designs)",
                report.settings.seed,
                report.front.len()
            ),
            labels,
            &points,
            &highlighted,
        )?
        .as_bytes(),
    )?;
    for (file, a, b, fig) in [
        ("pareto_j1_j2.svg", 0, 1, "10a"),
        ("pareto_j1_j3.svg", 0, 2, "10b"),
        ("pareto_j2_j3.svg", 1, 2, "10c"),
    ] {
        let xs: Vec<f64> = points.iter().map(|p| p[a]).collect();
        let ys: Vec<f64> = points.iter().map(|p| p[b]).collect();
        let mut chart = Chart::lines(
            &format!("Pareto front projection (Fig. {fig})"),
            labels[a],
            labels[b],
        )
        .points()
        .with(Series::new("front", &xs, &ys));
        for (name, p) in &highlighted {
            chart = chart.with(Series::new(name.clone(), &[p[a]], &[p[b]]));
        }
        write(file, chart.to_svg()?.as_bytes())?;
    }

    Ok(())
}

/// Fig. 11d: `power.csv`, `power.svg`.
fn write_power(out: &mut OutputDir, report: &ParetoReport) -> Result<(), StudyError> {
    let seed = report.settings.seed.to_string();
    let mut write = |name: &str, bytes: &[u8]| out.write(name, bytes);
    let ours: Vec<f64> = Extreme::ALL
        .map(|x| report.extreme(x).indices.harvested_power)
        .to_vec();
    let theirs: Vec<f64> = Extreme::ALL
        .map(|x| paper_value(x, "harvested_power").expect("in Table 8"))
        .to_vec();
    let mut rows = vec![
        ["design", "harvested_power", "paper_harvested_power", "seed"]
            .map(String::from)
            .to_vec(),
    ];
    for k in 0..3 {
        rows.push(vec![
            format!("X{}", k + 1),
            data_number(ours[k]),
            data_number(theirs[k]),
            seed.clone(),
        ]);
    }
    write("power.csv", csv_rows(&rows)?.as_bytes())?;
    write(
        "power.svg",
        // The power rises from X1 to X3: the legend goes to the left.
        BarChart::new(
            "Harvested power of X1, X2, X3 (Fig. 11d)",
            &["X1".into(), "X2".into(), "X3".into()],
            "J3, W",
        )
        .bars("this model", &ours)
        .bars("paper (Table 8)", &theirs)
        .legend(SeriesLabelPosition::UpperLeft)
        .to_svg()?
        .as_bytes(),
    )?;

    Ok(())
}

/// `hypervolume.csv`, `hypervolume.svg`: the normalised hypervolume per generation.
fn write_hypervolume(out: &mut OutputDir, report: &ParetoReport) -> Result<(), StudyError> {
    let seed = report.settings.seed.to_string();
    let mut write = |name: &str, bytes: &[u8]| out.write(name, bytes);
    let mut rows = vec![["generation", "evaluations", "hypervolume", "seed"]
        .map(String::from)
        .to_vec()];
    for h in &report.hypervolume_history {
        rows.push(vec![
            h.generation.to_string(),
            h.evaluations.to_string(),
            data_number(h.hypervolume),
            seed.clone(),
        ]);
    }
    write("hypervolume.csv", csv_rows(&rows)?.as_bytes())?;
    let g: Vec<f64> = report
        .hypervolume_history
        .iter()
        .map(|h| h.generation as f64)
        .collect();
    let v: Vec<f64> = report
        .hypervolume_history
        .iter()
        .map(|h| h.hypervolume)
        .collect();
    write(
        "hypervolume.svg",
        Chart::lines(
            &format!(
                "Normalised hypervolume per generation (seed {})",
                report.settings.seed
            ),
            "generation",
            "hypervolume",
        )
        .with(Series::new("NSGA-II", &g, &v))
        .to_svg()?
        .as_bytes(),
    )?;
    Ok(())
}
