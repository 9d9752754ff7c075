//! The rendering of the passive limit (`hiirs bound`): the limit's summary and the designs'
//! distances as text, the front as CSV and JSON, and the chart of limits and designs in the
//! J1–J2 plane (also the report's figure).

use hiirs_model::PassiveNetwork;
use hiirs_study::passive_limit::{BoundReport, LimitPosition, PassiveLimit, Placement};
use hiirs_study::StudyError;

use crate::chart::{Chart, Series, Style};
use crate::csv_out::csv_text;
use crate::format::{data_number, fixed, number, percent};
use crate::output::OutputDir;
use crate::table::text_table;

/// The verdict of a placement in words.
pub fn position_text(position: LimitPosition) -> &'static str {
    match position {
        LimitPosition::Within => "within",
        LimitPosition::Beyond => "beyond",
        LimitPosition::OutOfReach => "out of reach",
    }
}

/// How far a design is from the limit, in words: "J1 3.2 % above the limit's" within it,
/// "12.0 % better than any passive strut" beyond it, "J2 8.1 % below the least reached"
/// out of its reach.
pub fn distance_text(p: &Placement) -> String {
    match p.position {
        LimitPosition::Within => format!(
            "J1 {} above the limit's",
            percent(p.distance.unwrap_or(f64::NAN)).trim_start_matches('+')
        ),
        LimitPosition::Beyond => format!(
            "J1 {} better than any passive strut",
            percent(p.beyond_by.unwrap_or(f64::NAN)).trim_start_matches('+')
        ),
        LimitPosition::OutOfReach => format!(
            "J2 {} below the least any passive strut reaches",
            percent(p.road_holding_beyond_by).trim_start_matches('+')
        ),
    }
}

/// `hiirs bound`'s text: the limit's reach, its best ride comfort at each cap and the
/// designs placed against it.
pub fn render_text(report: &BoundReport) -> String {
    let limit = &report.limit;
    let mut out = format!(
        "Passive limit ({} networks, {} Maxwell branches each): {} networks on the front; the least J2 any of them reaches is {} N.\n\n",
        limit.family.name(),
        limit.branches,
        limit.front.len(),
        number(limit.least_road_holding),
    );
    let mut caps = limit.best_ride_comfort_at.clone();
    caps.sort_by(|a, b| a.road_holding_max.total_cmp(&b.road_holding_max));
    let caps: Vec<Vec<String>> = caps
        .iter()
        .map(|c| {
            vec![
                fixed(c.road_holding_max, 1),
                c.ride_comfort.map(number).unwrap_or_else(|| "—".into()),
            ]
        })
        .collect();
    out.push_str("Best ride comfort within a road-holding cap:\n");
    out.push_str(&text_table(&["J2 ≤ (N)", "best J1 (m/s²)"], &caps));
    if !report.designs.is_empty() {
        let rows: Vec<Vec<String>> = report
            .designs
            .iter()
            .map(|d| {
                let p = &d.placement;
                vec![
                    d.row.to_string(),
                    d.suspension.label().to_string(),
                    number(p.ride_comfort),
                    number(p.road_holding),
                    p.limit_ride_comfort
                        .map(number)
                        .unwrap_or_else(|| "—".into()),
                    position_text(p.position).to_string(),
                    distance_text(p),
                ]
            })
            .collect();
        out.push_str("\nDesigns against the limit:\n");
        out.push_str(&text_table(
            &[
                "row",
                "suspension",
                "J1 (m/s²)",
                "J2 (N)",
                "limit J1 at its J2",
                "position",
                "distance",
            ],
            &rows,
        ));
    }
    out
}

/// The column names of one network's parameters, prefixed (`bounce.` …).
fn network_header(prefix: &str, branches: usize) -> Vec<String> {
    let mut names = vec![format!("{prefix}damping")];
    for k in 1..=branches {
        names.push(format!("{prefix}maxwell{k}.stiffness"));
        names.push(format!("{prefix}maxwell{k}.damping"));
    }
    names.extend([
        format!("{prefix}inertance"),
        format!("{prefix}series.inertance"),
        format!("{prefix}series.damping"),
    ]);
    names
}

fn network_values(n: &PassiveNetwork, branches: usize) -> Vec<f64> {
    let mut values = vec![n.damping];
    for k in 0..branches {
        let m = n.maxwell.get(k);
        values.push(m.map_or(0.0, |m| m.stiffness));
        values.push(m.map_or(0.0, |m| m.damping));
    }
    values.extend([n.inertance, n.series.inertance, n.series.damping]);
    values
}

/// The front as CSV: each network's indices and parameters (SI units), by increasing J2.
pub fn front_csv(limit: &PassiveLimit) -> Result<String, StudyError> {
    let b = limit.branches;
    let mut header: Vec<String> = [
        "point",
        "ride_comfort",
        "road_holding",
        "bounce_acceleration",
        "roll_acceleration",
        "strut_dissipated_power",
    ]
    .map(String::from)
    .to_vec();
    header.extend(network_header("bounce.", b));
    header.extend(network_header("roll.", b));
    header.push("roll_stiffness".into());
    let rows = limit.front.iter().enumerate().map(|(n, p)| {
        let i = &p.indices;
        let mut row = vec![n.to_string()];
        let mut values = vec![
            i.ride_comfort,
            i.road_holding,
            i.bounce_acceleration,
            i.roll_acceleration,
            i.strut_dissipated_power,
        ];
        values.extend(network_values(&p.network.bounce, b));
        values.extend(network_values(&p.network.roll, b));
        values.push(p.network.roll_stiffness);
        row.extend(values.into_iter().map(data_number));
        row
    });
    csv_text(&header, rows)
}

/// The designs' placements as CSV (one row per design).
pub fn designs_csv(report: &BoundReport) -> Result<String, StudyError> {
    let header = [
        "row",
        "suspension",
        "parameters",
        "ride_comfort",
        "road_holding",
        "limit_ride_comfort",
        "distance",
        "beyond_by",
        "road_holding_beyond_by",
        "position",
    ];
    let opt = |v: Option<f64>| v.map(data_number).unwrap_or_default();
    let rows = report.designs.iter().map(|d| {
        let p = &d.placement;
        let parameters: Vec<String> = d
            .parameters
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        vec![
            d.row.to_string(),
            d.suspension.name().to_string(),
            parameters.join(" "),
            data_number(p.ride_comfort),
            data_number(p.road_holding),
            opt(p.limit_ride_comfort),
            opt(p.distance),
            opt(p.beyond_by),
            data_number(p.road_holding_beyond_by),
            position_text(p.position).to_string(),
        ]
    });
    csv_text(&header, rows)
}

/// A named set of designs `(J1, J2)` drawn as points on the limit chart.
pub type PointSet = (String, Vec<(f64, f64)>);

/// The chart of limit fronts (lines) and designs (points) in the J1–J2 plane.
pub fn limit_chart(
    title: &str,
    limits: &[(&str, &PassiveLimit)],
    designs: &[PointSet],
) -> Result<String, StudyError> {
    let mut chart = Chart::lines(
        title,
        "J2 tire dynamic load RMS, N",
        "J1 ride comfort, m/s²",
    );
    chart.style = Style::LinesThenPoints(limits.len());
    for (name, limit) in limits {
        let (x, y): (Vec<f64>, Vec<f64>) = limit
            .front
            .iter()
            .map(|p| (p.indices.road_holding, p.indices.ride_comfort))
            .unzip();
        chart = chart.with(Series::new(*name, &x, &y));
    }
    for (name, points) in designs {
        chart = chart.with(Series {
            name: name.clone(),
            points: points.iter().map(|&(j1, j2)| (j2, j1)).collect(),
        });
    }
    chart.to_svg()
}

/// The files of `--out`: `passive_limit_front.csv`, `passive_limit.json` (the command's
/// JSON), `passive_limit.svg` and, with designs, `designs_placement.csv`.
pub fn write_outputs(out: &mut OutputDir, report: &BoundReport) -> Result<(), StudyError> {
    let limit = &report.limit;
    out.write("passive_limit_front.csv", front_csv(limit)?.as_bytes())?;
    out.write("passive_limit.json", crate::json_text(report)?.as_bytes())?;
    // One point set per suspension, so that any number of designs fits the palette.
    let designs: Vec<PointSet> = hiirs_study::SuspensionKind::ALL
        .iter()
        .map(|&kind| {
            let points: Vec<(f64, f64)> = report
                .designs
                .iter()
                .filter(|d| d.suspension == kind)
                .map(|d| (d.placement.ride_comfort, d.placement.road_holding))
                .collect();
            (format!("{} designs", kind.label()), points)
        })
        .filter(|(_, points)| !points.is_empty())
        .collect();
    let title = format!("Passive limit ({} networks)", limit.family.name());
    let name = format!("{} limit", limit.family.name());
    out.write(
        "passive_limit.svg",
        limit_chart(&title, &[(&name, limit)], &designs)?.as_bytes(),
    )?;
    if !report.designs.is_empty() {
        out.write("designs_placement.csv", designs_csv(report)?.as_bytes())?;
    }
    Ok(())
}
