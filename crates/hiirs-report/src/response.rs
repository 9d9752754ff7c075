//! Response spectra as CSV and SVG (the paper's Figs. 6, 7, 8 and 11a–c), one design or
//! several overlaid.

use hiirs_spectra::spectra::{DOF_NAMES, INPUT_NAMES};
use hiirs_spectra::ResponseSpectra;
use hiirs_study::StudyError;

use crate::chart::{Chart, Series};
use crate::format::data_number;
use crate::output::OutputDir;

/// File-name-safe form of a design name.
pub fn slug(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect()
}

/// Writes per-design CSVs (`psd_*.csv`, `frf_*.csv`) and the overlaid SVG plots.
pub fn write_all(
    out: &mut OutputDir,
    spectra: &[(String, ResponseSpectra)],
) -> Result<(), StudyError> {
    for (name, s) in spectra {
        out.write(&format!("psd_{}.csv", slug(name)), psd_csv(s)?.as_bytes())?;
        out.write(&format!("frf_{}.csv", slug(name)), frf_csv(s)?.as_bytes())?;
    }
    for (file, svg) in charts(spectra)? {
        out.write(&file, svg.as_bytes())?;
    }
    Ok(())
}

/// The SVG charts, by file name.
pub fn charts(spectra: &[(String, ResponseSpectra)]) -> Result<Vec<(String, String)>, StudyError> {
    let overlay = |title: &str, y_label: &str, pick: &dyn Fn(&ResponseSpectra) -> &Vec<f64>| {
        spectra.iter().fold(
            Chart::lines(title, "frequency, Hz", y_label).log(true, true),
            |chart, (name, s)| chart.with(Series::new(name.clone(), &s.frequency, pick(s))),
        )
    };
    let mut out = vec![
        (
            "bounce_acceleration_psd.svg".to_string(),
            overlay(
                "Body bounce acceleration PSD (Figs. 6a, 11a)",
                "PSD, (m/s²)²/Hz",
                &|s| &s.bounce_acceleration,
            )
            .to_svg()?,
        ),
        (
            "roll_acceleration_psd.svg".to_string(),
            overlay(
                "Body roll acceleration PSD (Figs. 6b, 11b)",
                "PSD, (rad/s²)²/Hz",
                &|s| &s.roll_acceleration,
            )
            .to_svg()?,
        ),
        (
            "tire_load_psd.svg".to_string(),
            overlay(
                "Left tire dynamic load PSD (Figs. 7, 11c)",
                "PSD, N²/Hz",
                &|s| &s.tire_load_left,
            )
            .to_svg()?,
        ),
        (
            "left_wheel_right_road.svg".to_string(),
            overlay(
                "Left wheel displacement per right road input (Fig. 8)",
                "|H|, m/m",
                &|s| &s.magnitude[0][1],
            )
            .to_svg()?,
        ),
    ];
    if spectra
        .iter()
        .any(|(_, s)| s.motor_flow_left.iter().any(|&v| v > 0.0))
    {
        out.push((
            "motor_flow_psd.svg".to_string(),
            overlay(
                "Motor inlet flow PSD, left chain",
                "PSD, (m³/s)²/Hz",
                &|s| &s.motor_flow_left,
            )
            .to_svg()?,
        ));
    }
    for (file, chart) in chamber_pressure_charts(spectra) {
        out.push((file, chart.to_svg()?));
    }
    Ok(out)
}

/// Names of the four chambers, in [`ResponseSpectra::chamber_pressure`]'s order.
pub const CHAMBER_NAMES: [&str; 4] = ["left 1", "left 2", "right 1", "right 2"];

/// Whether a design has a fluid circuit (the HIIRS): its chamber pressures respond.
fn has_chambers(s: &ResponseSpectra) -> bool {
    s.chamber_pressure.iter().flatten().any(|&v| v > 0.0)
}

/// The four chamber-pressure PSDs (piston side 1, rod side 2) of each design with a fluid
/// circuit, by file name: `chamber_pressure_psd.svg` for a single one, else one file per
/// design named by its slug; none without a fluid circuit.
fn chamber_pressure_charts(spectra: &[(String, ResponseSpectra)]) -> Vec<(String, Chart)> {
    let hiirs: Vec<&(String, ResponseSpectra)> =
        spectra.iter().filter(|(_, s)| has_chambers(s)).collect();
    hiirs
        .iter()
        .map(|(name, s)| {
            let file = if hiirs.len() == 1 {
                "chamber_pressure_psd.svg".to_string()
            } else {
                format!("chamber_pressure_psd_{}.svg", slug(name))
            };
            let chart = CHAMBER_NAMES.iter().zip(&s.chamber_pressure).fold(
                Chart::lines(
                    &format!("{name}: chamber pressure PSD (linear model; 1 piston, 2 rod side)"),
                    "frequency, Hz",
                    "PSD, Pa²/Hz",
                )
                .log(true, true),
                |c, (chamber, psd)| {
                    c.with(Series::new(format!("chamber {chamber}"), &s.frequency, psd))
                },
            );
            (file, chart)
        })
        .collect()
}

fn csv_failure(e: impl std::fmt::Display) -> StudyError {
    StudyError::Numerical(format!("cannot write CSV: {e}"))
}

/// The PSD table of one design; a design with a fluid circuit (the HIIRS) has the four
/// chamber pressures' PSDs too (`chamber_pressure_left_1` … `_right_2`, Pa²/Hz).
pub fn psd_csv(s: &ResponseSpectra) -> Result<String, StudyError> {
    let chambers = has_chambers(s);
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "frequency_hz",
        "bounce_acceleration",
        "bounce_acceleration_weighted",
        "roll_acceleration",
        "roll_acceleration_weighted",
        "tire_load_left",
        "tire_load_right",
        "motor_flow_left",
        "motor_flow_right",
    ]
    .map(String::from)
    .to_vec();
    if chambers {
        header.extend(CHAMBER_NAMES.map(|c| format!("chamber_pressure_{}", c.replace(' ', "_"))));
    }
    w.write_record(&header).map_err(csv_failure)?;
    for k in 0..s.frequency.len() {
        let mut row = vec![
            s.frequency[k],
            s.bounce_acceleration[k],
            s.bounce_acceleration_weighted[k],
            s.roll_acceleration[k],
            s.roll_acceleration_weighted[k],
            s.tire_load_left[k],
            s.tire_load_right[k],
            s.motor_flow_left[k],
            s.motor_flow_right[k],
        ];
        if chambers {
            row.extend(s.chamber_pressure.iter().map(|p| p[k]));
        }
        w.write_record(row.iter().map(|v| v.to_string()))
            .map_err(csv_failure)?;
    }
    String::from_utf8(w.into_inner().map_err(csv_failure)?).map_err(csv_failure)
}

/// The `|H|` table of one design: each DOF to each road input.
pub fn frf_csv(s: &ResponseSpectra) -> Result<String, StudyError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["frequency_hz".to_string()];
    for dof in DOF_NAMES {
        for input in INPUT_NAMES {
            header.push(format!("{dof}/{input}"));
        }
    }
    w.write_record(&header).map_err(csv_failure)?;
    for k in 0..s.frequency.len() {
        let mut row = vec![data_number(s.frequency[k])];
        for dof in 0..4 {
            for input in 0..2 {
                row.push(data_number(s.magnitude[dof][input][k]));
            }
        }
        w.write_record(&row).map_err(csv_failure)?;
    }
    String::from_utf8(w.into_inner().map_err(csv_failure)?).map_err(csv_failure)
}
