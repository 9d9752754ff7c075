//! The report of the paper's whole study (`hiirs reproduce`): the document built from the
//! study's results and claims ([`build_document`]), and every file of the report folder
//! ([`write_report`]), among them `claims.json`, every claim of the report as data.

mod sections;

pub use hiirs_study::reproduce::claims::peaks;
pub use sections::{evidence, DECISIONS, MODEL_DEFAULTS};

use hiirs_study::front::Extreme;
use hiirs_study::paper;
use hiirs_study::reproduce::claims::Claims;
use hiirs_study::reproduce::{front_params, EvaluatedDesign, Results, ARB_KEYS, TS_KEY};
use hiirs_study::StudyError;

use crate::csv_out::csv_text;
use crate::doc::{self, Document};
use crate::format::data_number;
use crate::indices::{index_column_names, index_values};
use crate::output::OutputDir;
use crate::{html, markdown, response, sensitivity};

/// The report document of a run: every comparison and caption computed from the results.
pub fn build_document(results: &Results) -> Result<Document, StudyError> {
    sections::document(results)
}

/// Writes the report into the folder: the tables and figures of the document, the raw
/// sensitivity data, every design, the front, the spectra, `results.json`, `claims.json`,
/// `report.md` and `index.html`.
pub fn write_report(
    out: &mut OutputDir,
    results: &Results,
    document: &Document,
) -> Result<(), StudyError> {
    // Tables and figures of the document.
    for section in &document.sections {
        for block in &section.blocks {
            match block {
                doc::Block::Table(t) => {
                    out.write(&format!("tables/{}.csv", t.id), t.to_csv()?.as_bytes())?;
                }
                doc::Block::Figure(f) => {
                    out.write(&format!("figures/{}.svg", f.id), f.svg.as_bytes())?;
                }
                _ => {}
            }
        }
    }
    // Sensitivity raw data.
    sensitivity::write_outputs(out, "sensitivity/", &results.sensitivity)?;
    // All designs.
    let mut rows = Vec::new();
    let mut designs: Vec<&EvaluatedDesign> = results.initial.iter().collect();
    for o in [&results.ride, &results.road] {
        designs.extend([&o.ts, &o.arb, &o.hiirs]);
    }
    designs.extend(results.roll.iter());
    let keys = [
        TS_KEY,
        ARB_KEYS[0],
        paper::HIIRS_KEYS[0],
        paper::HIIRS_KEYS[1],
        paper::HIIRS_KEYS[2],
    ];
    for d in &designs {
        let mut row = vec![d.label.clone(), d.kind.name().to_string()];
        row.extend(keys.iter().map(|k| data_number(d.value(k))));
        row.extend(index_values(&d.indices).map(data_number));
        row.push(d.evaluations.to_string());
        row.push(results.seed.to_string());
        rows.push(row);
    }
    let mut header = vec!["design", "suspension"];
    header.extend(keys);
    header.extend(index_column_names());
    header.extend(["evaluations", "seed"]);
    out.write("designs.csv", csv_text(&header, &rows)?.as_bytes())?;
    // The front.
    let rows: Vec<Vec<String>> = results
        .front
        .front
        .iter()
        .enumerate()
        .map(|(n, d)| {
            let mut row = vec![n.to_string()];
            row.extend(front_params(d).map(data_number));
            row.extend(index_values(&d.indices).map(data_number));
            row.push(
                Extreme::ALL
                    .into_iter()
                    .find(|&x| results.front.extremes[x as usize] == n)
                    .map(|x| x.name().to_string())
                    .unwrap_or_default(),
            );
            row
        })
        .collect();
    let mut header = vec!["point"];
    header.extend(paper::HIIRS_KEYS);
    header.extend(index_column_names());
    header.push("pick");
    out.write("pareto_front.csv", csv_text(&header, &rows)?.as_bytes())?;
    // Spectra.
    let s = &results.spectra;
    for (group, list) in [
        ("initial", &s.initial),
        ("ride", &s.ride),
        ("road", &s.road),
        ("front", &s.front),
    ] {
        for (name, spectra) in list.iter() {
            let slug = response::slug(name);
            out.write(
                &format!("spectra/{group}_{slug}_psd.csv"),
                response::psd_csv(spectra)?.as_bytes(),
            )?;
            out.write(
                &format!("spectra/{group}_{slug}_frf.csv"),
                response::frf_csv(spectra)?.as_bytes(),
            )?;
        }
    }
    // The passive-limit fronts.
    for (family, limit) in [
        ("per_side", &results.passive.per_side),
        ("modal", &results.passive.modal),
    ] {
        let csv = crate::bound::front_csv(limit)?;
        out.write(&format!("passive_limit_{family}.csv"), csv.as_bytes())?;
    }
    out.write("results.json", crate::json_text(results)?.as_bytes())?;
    out.write(
        "claims.json",
        crate::json_text(&Claims::of(results)?)?.as_bytes(),
    )?;
    out.write("report.md", markdown::render(document).as_bytes())?;
    out.write("index.html", html::render(document).as_bytes())?;
    Ok(())
}
