//! The text report of a calibration (`hiirs calibrate` without `--json`): the fit, the
//! fitted parameters with their status, the residual table and the identifiability tables.

use hiirs_study::calibrate::{CalibrationReport, WEAK_DIRECTION};

use crate::format::{calibration_value as num, percent};
use crate::table::text_table;

/// The readable report of a calibration: the fit, the parameters, the residuals and the
/// identifiability of the parameters.
pub fn render(r: &CalibrationReport) -> String {
    let mut out = summary(r);
    out.push_str(&parameter_table(r));
    out.push('\n');
    out.push_str(&residual_table(r));
    out.push('\n');
    out.push_str(&singular_table(r));
    out.push('\n');
    out.push_str(&correlation_table(r));
    out
}

/// What was fitted to what, and how far the cost fell.
fn summary(r: &CalibrationReport) -> String {
    let mut out = String::new();
    out.push_str(&format!(
        "Calibration of the {} model to {}: {} case(s), {} measured values, {} parameter(s), seed {}\n",
        r.suspension.to_uppercase(),
        r.targets,
        r.cases,
        r.measurements,
        r.parameters.len(),
        r.seed
    ));
    out.push_str(&format!(
        "cost {} -> {}{} (refined from the {} start: {} after {} iterations; {} evaluations)\n",
        num(r.start_cost),
        num(r.cost),
        r.global_cost
            .map(|g| format!(" (global stage {})", num(g)))
            .unwrap_or_default(),
        r.refined_from,
        r.convergence,
        r.iterations,
        r.evaluations
    ));
    out.push_str(&format!(
        "RMS relative (log) error {:.2} % -> {:.2} %\n\n",
        100.0 * r.rms_log_error_start,
        100.0 * r.rms_log_error
    ));
    out
}

/// The fitted parameters with their status, and why the flagged ones are flagged.
fn parameter_table(r: &CalibrationReport) -> String {
    let mut out = String::new();
    let header = [
        "parameter",
        "unit",
        "start",
        "fitted",
        "lower",
        "upper",
        "scale",
        "rel. SE",
        "status",
    ];
    let rows: Vec<Vec<String>> = r
        .parameters
        .iter()
        .map(|p| {
            vec![
                p.key.clone(),
                p.unit.clone(),
                num(p.start),
                num(p.value),
                num(p.lower),
                num(p.upper),
                if p.log { "log" } else { "linear" }.into(),
                p.relative_standard_error
                    .map(|s| format!("{:.1} %", 100.0 * s))
                    .unwrap_or_else(|| "undetermined".into()),
                if p.identifiable() {
                    "ok".into()
                } else {
                    "FLAGGED".into()
                },
            ]
        })
        .collect();
    out.push_str(&text_table(&header, &rows));
    for p in r.parameters.iter().filter(|p| !p.identifiable()) {
        out.push_str(&format!(
            "  FLAGGED {}: {} — the targets do not determine it; treat the value as an assumption\n",
            p.key,
            p.flags.join("; ")
        ));
    }
    out
}

/// Every measured value against the model at the start and at the fit.
fn residual_table(r: &CalibrationReport) -> String {
    let mut out = String::new();
    let header = [
        "case",
        "index",
        "measured",
        "model (start)",
        "error (start)",
        "model (fit)",
        "error (fit)",
    ];
    let rows: Vec<Vec<String>> = r
        .residuals
        .iter()
        .map(|c| {
            vec![
                c.case.clone(),
                c.index.key().into(),
                num(c.measured),
                num(c.model_start),
                percent(c.relative_error_start),
                num(c.model),
                percent(c.relative_error),
            ]
        })
        .collect();
    out.push_str(&text_table(&header, &rows));
    out
}

/// The singular directions of the Jacobian, the weak ones marked.
fn singular_table(r: &CalibrationReport) -> String {
    let mut out = String::new();
    out.push_str(&format!(
        "Identifiability (Jacobian in search coordinates; residual variance s² {}, {} degrees of \
         freedom; standard errors from max(s², 1)·(JᵀJ)⁻¹)\n",
        r.residual_variance
            .map(num)
            .unwrap_or_else(|| "n/a (m ≤ n)".into()),
        r.degrees_of_freedom
    ));
    let mut header: Vec<String> = vec!["singular value".into(), "relative".into()];
    header.extend(r.parameters.iter().map(|p| short(&p.key)));
    let rows: Vec<Vec<String>> = r
        .singular_directions
        .iter()
        .map(|d| {
            let mut row = vec![
                num(d.value),
                format!(
                    "{:.2e}{}",
                    d.relative,
                    if d.relative < WEAK_DIRECTION {
                        " WEAK"
                    } else {
                        ""
                    }
                ),
            ];
            row.extend(d.loadings.iter().map(|l| format!("{l:+.2}")));
            row
        })
        .collect();
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    out.push_str(&text_table(&header_refs, &rows));
    out
}

/// The correlations of the estimates.
fn correlation_table(r: &CalibrationReport) -> String {
    let mut out = String::new();
    let mut header: Vec<String> = vec!["correlation".into()];
    header.extend(r.parameters.iter().map(|p| short(&p.key)));
    let rows: Vec<Vec<String>> = r
        .parameters
        .iter()
        .zip(&r.correlation)
        .map(|(p, row)| {
            let mut cells = vec![short(&p.key)];
            cells.extend(row.iter().map(|c| match c {
                Some(v) => format!("{v:+.2}"),
                None => "–".into(),
            }));
            cells
        })
        .collect();
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    out.push_str(&text_table(&header_refs, &rows));
    out
}

/// The last part of a config key (table headers).
fn short(key: &str) -> String {
    key.rsplit('.').next().unwrap_or(key).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use hiirs_study::calibrate::{CaseResidual, FittedParameter, SingularDirection};
    use hiirs_study::Index;

    fn parameter(key: &str, flags: &[&str], rse: Option<f64>) -> FittedParameter {
        FittedParameter {
            key: key.into(),
            unit: "m".into(),
            start: 1.0,
            value: 2.0,
            lower: 0.5,
            upper: 10.0,
            log: true,
            standard_error: rse.map(|r| 2.0 * r),
            relative_standard_error: rse,
            at_bound: false,
            flags: flags.iter().map(|f| f.to_string()).collect(),
        }
    }

    /// A report of two parameters, the second undetermined, built by hand (no fit).
    fn report() -> CalibrationReport {
        CalibrationReport {
            targets: "t.toml".into(),
            suspension: "hiirs".into(),
            seed: 7,
            cases: 1,
            measurements: 1,
            parameters: vec![
                parameter("hiirs.pipe_length", &[], Some(0.1)),
                parameter("hiirs.bulk_modulus", &["at a bound of its range"], None),
            ],
            residuals: vec![CaseResidual {
                case: "a".into(),
                index: Index::RollAcceleration,
                measured: 2.0,
                model_start: 3.0,
                model: 2.2,
                relative_error: 0.1,
                relative_error_start: 0.5,
                residual: 1.9,
            }],
            start_cost: 4.0,
            global_cost: None,
            cost: 1.8,
            rms_log_error_start: 0.4,
            rms_log_error: 0.1,
            degrees_of_freedom: -1,
            residual_variance: None,
            singular_directions: vec![
                SingularDirection {
                    value: 3.0,
                    relative: 1.0,
                    loadings: vec![1.0, 0.0],
                },
                SingularDirection {
                    value: 0.0,
                    relative: 0.0,
                    loadings: vec![0.0, 1.0],
                },
            ],
            correlation: vec![vec![Some(1.0), None], vec![None, None]],
            refined_from: "config".into(),
            convergence: "converged".into(),
            converged: true,
            iterations: 3,
            evaluations: 10,
            config_toml: String::new(),
            config: Default::default(),
        }
    }

    #[test]
    fn flags_what_the_targets_do_not_determine() {
        let text = render(&report());
        assert!(text.contains("seed 7"), "{text}");
        assert!(!text.contains("global stage"), "{text}");
        let flagged: Vec<&str> = text.lines().filter(|l| l.contains("FLAGGED ")).collect();
        assert_eq!(flagged.len(), 1, "{text}");
        assert!(flagged[0].contains("hiirs.bulk_modulus: at a bound of its range"));
        let row = |key: &str| text.lines().find(|l| l.starts_with(key)).unwrap();
        let ok = row("hiirs.pipe_length");
        assert!(ok.contains("10.0 %") && ok.ends_with(" ok"), "{text}");
        assert!(row("hiirs.bulk_modulus").contains("undetermined"), "{text}");
        assert!(text.contains("roll_acceleration") && text.contains("+10.0 %"));
        assert!(text.contains("n/a (m ≤ n)"), "{text}");
        assert_eq!(text.matches(" WEAK").count(), 1, "{text}");
        assert_eq!(text.matches('–').count(), 3, "{text}");
    }

    #[test]
    fn tables_align_their_columns() {
        let rows = vec![
            vec!["a".to_string(), "1".to_string()],
            vec!["long name".to_string(), "12345".to_string()],
        ];
        let table = text_table(&["key", "v"], &rows);
        let widths: Vec<usize> = table.lines().map(|l| l.chars().count()).collect();
        assert_eq!(widths, vec![16, 16, 16], "{table}");
        assert!(table.lines().all(|l| !l.ends_with(' ')), "{table}");
    }

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(num(0.0), "0");
        assert_eq!(num(2935.3), "2935");
        assert_eq!(num(12345.6), "12346");
        assert_eq!(num(0.7338), "0.7338");
        assert_eq!(num(1.1e9), "1.100e9");
        assert_eq!(num(-2.5e-4), "-2.500e-4");
    }
}
