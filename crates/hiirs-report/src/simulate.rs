//! The rendering of a nonlinear simulation and of the linear-vs-nonlinear comparison.

use hiirs_model::{Suspension, SuspensionKind};
use hiirs_sim::control::{ControlledResult, Generator};
use hiirs_sim::{Comparison, Scenario, SimResult};
use hiirs_study::control::ControlRunSummary;
use hiirs_study::simulate::{CorneringSummary, SimulationSummary};
use hiirs_study::StudyError;

use crate::chart::distribution::window_and_distribution;
use crate::chart::{format_tick, Chart, Series};
use crate::output::OutputDir;
use crate::table::text_table;

/// The readable summary of one simulation (in a corner, where the road's indices mean
/// nothing, its pressures and energy balance; [`cornering_text`] has the step steer).
pub fn summary_text(r: &SimResult) -> String {
    let i = &r.indices;
    let mut rows = road_rows(r);
    hiirs_rows(r, &mut rows);
    let e = &r.energy;
    rows.push(vec![
        "energy in / dissipated / harvested / Δstored".into(),
        format!(
            "{:.1} / {:.1} / {:.1} / {:.1}",
            e.input, e.dissipated, e.harvested, e.stored_change
        ),
        "J".into(),
    ]);
    rows.push(vec![
        "energy balance residual".into(),
        format!("{:.2e}", e.relative_residual),
        "of input".into(),
    ]);
    let what = if r.step_steer.is_some() {
        "step steer".to_string()
    } else {
        format!("simulation, seed {}", r.seed)
    };
    let mut out = format!(
        "{} nonlinear {what}, {:.1} s analysed after {:.1} s warm-up, dt {:.4} s, {} steps\n",
        r.suspension.label(),
        r.duration,
        r.warmup,
        r.dt,
        r.stats.steps
    );
    out.push_str(&text_table(&["quantity", "value", "unit"], &rows));
    if r.suspension == SuspensionKind::Hiirs && i.min_pressure < 0.0 {
        out.push_str("note: absolute pressure below zero: with no entrained air (simulation.air_fraction = 0) the model has no cavitation floor\n");
    }
    out
}

/// The rows of the road's indices (none in a corner).
fn road_rows(r: &SimResult) -> Vec<Vec<String>> {
    let i = &r.indices;
    if r.step_steer.is_some() {
        return Vec::new();
    }
    let mut rows = vec![
        vec![
            "J1 ride comfort".into(),
            format!("{:.4}", i.ride_comfort),
            "m/s²".into(),
        ],
        vec![
            "bounce acceleration (weighted)".into(),
            format!("{:.4}", i.bounce_acceleration),
            "m/s²".into(),
        ],
        vec![
            "roll acceleration (weighted)".into(),
            format!("{:.4}", i.roll_acceleration),
            "rad/s²".into(),
        ],
        vec![
            "J2 road holding (left, band)".into(),
            format!("{:.1}", i.road_holding),
            "N".into(),
        ],
        vec![
            "tire load RMS (left, all f)".into(),
            format!("{:.1}", i.road_holding_rms),
            "N".into(),
        ],
    ];
    if r.suspension == SuspensionKind::Hiirs {
        rows.push(vec![
            "J3 harvested power".into(),
            format!("{:.2}", i.harvested_power),
            "W".into(),
        ]);
    }
    rows
}

/// The HIIRS's motor, pressure and cavitation rows.
fn hiirs_rows(r: &SimResult, rows: &mut Vec<Vec<String>>) {
    let i = &r.indices;
    if r.suspension == SuspensionKind::Hiirs {
        rows.push(vec![
            "motor speed mean / RMS".into(),
            format!("{:.1} / {:.1}", i.motor_speed_mean, i.motor_speed_rms),
            "rad/s".into(),
        ]);
        rows.push(vec![
            "pressure min / max".into(),
            format!("{:.3} / {:.3}", i.min_pressure / 1e6, i.max_pressure / 1e6),
            "MPa".into(),
        ]);
        let mpa = i.chamber_min_pressure.map(|p| format!("{:.3}", p / 1e6));
        rows.push(vec![
            "chamber minimum (left 1, 2 / right 1, 2)".into(),
            format!("{} {} / {} {}", mpa[0], mpa[1], mpa[2], mpa[3]),
            "MPa".into(),
        ]);
        let pct = i.cavitation_share.map(|c| format!("{:.2}", 100.0 * c));
        rows.push(vec![
            format!(
                "time cavitating, below {:.3} MPa (left 1, 2 / right 1, 2)",
                i.cavitation_threshold / 1e6
            ),
            format!("{} {} / {} {}", pct[0], pct[1], pct[2], pct[3]),
            "%".into(),
        ]);
    }
}

/// The step steer's figures and the roll gradients of a cornering run (docs/model.md §11).
pub fn cornering_text(c: &CorneringSummary) -> String {
    let i = &c.step_steer.indices;
    let row = |name: &str, value: String, unit: &str| vec![name.to_string(), value, unit.into()];
    let mut rows = vec![
        row("steady roll", format!("{:.3}", i.steady_roll), "deg"),
        row("peak roll", format!("{:.3}", i.peak_roll), "deg"),
        row("overshoot", format!("{:.1}", 100.0 * i.overshoot), "%"),
        row("settling time", format!("{:.3}", i.settling_time), "s"),
        row(
            "peak roll rate",
            format!("{:.2}", i.peak_roll_rate),
            "deg/s",
        ),
        row(
            "peak load transfer",
            format!("{:.0}", i.peak_load_transfer),
            "N",
        ),
        row(
            "load transfer ratio",
            format!("{:.3}", i.load_transfer_ratio),
            "of the wheel load",
        ),
        row(
            "roll settled in the record",
            settled_text(c.step_steer.settled, c.step_steer.drift),
            "",
        ),
    ];
    for g in &c.roll_gradients {
        let value = if g.settled {
            format!("{:.3}", g.gradient)
        } else {
            format!(
                "{:.3}, not settled after {:.0} s ({})",
                g.gradient,
                g.hold,
                settled_text(false, g.drift)
            )
        };
        rows.push(row(
            &format!("roll gradient at {} g", g.level),
            value,
            "deg/g",
        ));
    }
    let mut out = "step steer (docs/model.md §11)\n".to_string();
    out.push_str(&text_table(&["quantity", "value", "unit"], &rows));
    out
}

fn settled_text(settled: bool, drift: f64) -> String {
    let verdict = if settled { "yes" } else { "no" };
    format!("{verdict}, drift {:.1e} of the steady roll", drift)
}

/// Writes `timeseries.csv`, `summary.json` and the plots of one simulation of `scenario`
/// (each a `window`-second start of the record beside the distributions over all of it;
/// [`plot_window`] checks the window).
pub fn write_outputs(
    out: &mut OutputDir,
    r: &SimResult,
    summary: &SimulationSummary,
    scenario: &Scenario,
    window: f64,
) -> Result<(), StudyError> {
    out.write("timeseries.csv", timeseries_csv(r, &[]).as_bytes())?;
    out.write("summary.json", crate::json_text(summary)?.as_bytes())?;
    write_plots(out, r, &pressure_references(scenario), window, Vec::new())
}

/// Writes the outputs of [`write_outputs`] for a controlled run of `scenario` (its summary
/// that of `hiirs control --json`), with each motor's commanded load as columns of
/// `timeseries.csv` (Ω; `inf` is the open circuit) and `load.svg`: the strut damping each
/// load gives by the controller's model of the generator (`hiirs_sim::control::Generator`).
pub fn write_controlled_outputs(
    out: &mut OutputDir,
    r: &ControlledResult,
    summary: &ControlRunSummary,
    scenario: &Scenario,
    window: f64,
) -> Result<(), StudyError> {
    let names = load_names(r.load.len());
    let columns: Vec<(String, &[f64])> = names
        .iter()
        .zip(&r.load)
        .map(|(name, load)| (format!("generator_load_{name}ohm"), load.as_slice()))
        .collect();
    let sim = &r.simulation;
    out.write("timeseries.csv", timeseries_csv(sim, &columns).as_bytes())?;
    out.write("summary.json", crate::json_text(summary)?.as_bytes())?;
    let mut chart = Chart::lines(
        &format!(
            "{} generator load ({}), seed {}",
            sim.suspension.label(),
            r.control.controller,
            sim.seed
        ),
        "time, s",
        "strut damping the load gives, N·s/m",
    );
    if let Suspension::Hiirs(h) = &scenario.suspension {
        let generator = Generator::of(h, r.load.len());
        let damping = |load: f64| {
            generator.short_circuit_damping * generator.internal_resistance
                / (load + generator.internal_resistance)
        };
        for (name, load) in names.iter().zip(&r.load) {
            let c: Vec<f64> = load.iter().map(|&x| damping(x)).collect();
            let legend = if name.is_empty() {
                "shared motor".to_string()
            } else {
                format!("{} motor", name.trim_end_matches('_'))
            };
            chart = chart.with(Series::new(&legend, &sim.record.time, &c));
        }
    }
    let extra = vec![("load.svg", chart)];
    write_plots(out, sim, &pressure_references(scenario), window, extra)
}

/// The column infixes of each motor's load: none for the shared motor, the side for one
/// motor per side.
fn load_names(motors: usize) -> Vec<&'static str> {
    if motors == 2 {
        vec!["left_", "right_"]
    } else {
        vec![""; motors]
    }
}

/// The levels drawn on the pressure plot, as (legend, absolute pressure in Pa): the vapour
/// pressure, below which no chamber can fall (`simulation.vapour_pressure`), and the static
/// pressure of the circuit at rest (`hiirs.system_pressure`); none without a fluid circuit.
pub fn pressure_references(scenario: &Scenario) -> Vec<(String, f64)> {
    match &scenario.suspension {
        Suspension::Hiirs(h) => vec![
            (
                format!(
                    "vapour pressure {} kPa",
                    format_tick(scenario.nonlinear.vapour_pressure / 1e3)
                ),
                scenario.nonlinear.vapour_pressure,
            ),
            (
                format!(
                    "static pressure {} MPa",
                    format_tick(h.system_pressure / 1e6)
                ),
                h.system_pressure,
            ),
        ],
        _ => Vec::new(),
    }
}

/// `timeseries.csv`: every recorded signal, one row per time step (the HIIRS's pressures,
/// motor speed and power when it has them), then the `extra` columns (name, one value per
/// recorded time).
fn timeseries_csv(r: &SimResult, extra: &[(String, &[f64])]) -> String {
    let rec = &r.record;
    let hiirs = !rec.motor_speed.is_empty();
    let mut header: Vec<&str> = vec![
        "time_s",
        "road_left_m",
        "road_right_m",
        "bounce_m",
        "roll_rad",
        "bounce_acceleration_m_s2",
        "roll_acceleration_rad_s2",
        "tire_load_left_N",
        "tire_load_right_N",
        "compression_left_m",
        "compression_right_m",
        "strut_force_left_N",
        "strut_force_right_N",
    ];
    let cornering = !rec.load_transfer.is_empty();
    if cornering {
        header.extend([
            "roll_rate_rad_s",
            "lateral_acceleration_m_s2",
            "load_transfer_N",
        ]);
    }
    if hiirs {
        header.extend([
            "p_chamber1_left_Pa",
            "p_chamber2_left_Pa",
            "p_chamber1_right_Pa",
            "p_chamber2_right_Pa",
            "p_hp_Pa",
            "p_lp_Pa",
            "motor_speed_rad_s",
            "harvested_power_W",
        ]);
    }
    header.extend(extra.iter().map(|(name, _)| name.as_str()));
    let mut text = format!("# seed = {}\n", r.seed);
    text.push_str(&header.join(","));
    text.push('\n');
    for k in 0..rec.time.len() {
        let mut row = vec![
            rec.time[k],
            rec.road[0][k],
            rec.road[1][k],
            rec.bounce[k],
            rec.roll[k],
            rec.bounce_acceleration[k],
            rec.roll_acceleration[k],
            rec.tire_load[0][k],
            rec.tire_load[1][k],
            rec.compression[0][k],
            rec.compression[1][k],
            rec.strut_force[0][k],
            rec.strut_force[1][k],
        ];
        if cornering {
            row.push(rec.roll_rate[k]);
            row.push(rec.lateral_acceleration[k]);
            row.push(rec.load_transfer[k]);
        }
        if hiirs {
            for p in &rec.chamber_pressure {
                row.push(p[k]);
            }
            row.push(rec.manifold_pressure[0][k]);
            row.push(rec.manifold_pressure[1][k]);
            row.push(rec.motor_speed[k]);
            row.push(rec.harvested_power[k]);
        }
        row.extend(extra.iter().map(|(_, values)| values[k]));
        let cells: Vec<String> = row.iter().map(|v| format!("{v:.6e}")).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    text
}

/// The plots of one simulation: each chart's first `window` seconds beside the
/// distribution of its signals over the whole record; the pressures with `references` (Pa);
/// the `extra` charts after the others.
fn write_plots(
    out: &mut OutputDir,
    r: &SimResult,
    references: &[(String, f64)],
    window: f64,
    extra: Vec<(&'static str, Chart)>,
) -> Result<(), StudyError> {
    let rec = &r.record;
    let t = &rec.time;
    let start = t.first().copied().unwrap_or(0.0);
    let span = (start, start + window);
    let label = r.suspension.label();
    let title = |what: &str| format!("{label} {what}, seed {}", r.seed);
    let mut charts = vec![
        (
            "acceleration.svg",
            Chart::lines(
                &title("body accelerations"),
                "time, s",
                "acceleration, m/s² or rad/s²",
            )
            .with(Series::new("bounce", t, &rec.bounce_acceleration))
            .with(Series::new("roll", t, &rec.roll_acceleration)),
        ),
        (
            "tire_load.svg",
            Chart::lines(&title("dynamic tire loads"), "time, s", "load, N")
                .with(Series::new("left", t, &rec.tire_load[0]))
                .with(Series::new("right", t, &rec.tire_load[1])),
        ),
    ];
    if rec.load_transfer.is_empty() {
        charts.push((
            "road.svg",
            Chart::lines(&title("road input"), "time, s", "elevation, m")
                .with(Series::new("left", t, &rec.road[0]))
                .with(Series::new("right", t, &rec.road[1])),
        ));
    } else {
        charts.extend(cornering_charts(r));
    }
    if !rec.motor_speed.is_empty() {
        charts.push((
            "pressures.svg",
            pressure_chart(r, &title("pressures"), references),
        ));
        charts.push((
            "motor.svg",
            Chart::lines(&title("motor"), "time, s", "speed, rad/s; power, W")
                .with(Series::new("motor speed", t, &rec.motor_speed))
                .with(Series::new("harvested power", t, &rec.harvested_power)),
        ));
    }
    charts.extend(extra);
    for (name, chart) in charts {
        out.write(name, window_and_distribution(&chart, span)?.as_bytes())?;
    }
    Ok(())
}

/// The step steer's roll and its lateral acceleration and load transfer.
fn cornering_charts(r: &SimResult) -> [(&'static str, Chart); 2] {
    let rec = &r.record;
    let t = &rec.time;
    let label = r.suspension.label();
    let degrees: Vec<f64> = rec.roll.iter().map(|x| x.to_degrees()).collect();
    let g: Vec<f64> = rec
        .lateral_acceleration
        .iter()
        .map(|a| a / hiirs_model::STANDARD_GRAVITY)
        .collect();
    [
        (
            "roll.svg",
            Chart::lines(
                &format!("{label} step steer: body roll"),
                "time, s",
                "roll, deg; lateral acceleration, g",
            )
            .with(Series::new("roll", t, &degrees))
            .with(Series::new("lateral acceleration", t, &g)),
        ),
        (
            "load_transfer.svg",
            Chart::lines(
                &format!("{label} step steer: lateral load transfer"),
                "time, s",
                "load transfer (N_l − N_r)/2, N",
            )
            .with(Series::new("load transfer", t, &rec.load_transfer)),
        ),
    ]
}

/// The chamber and manifold pressures in MPa, with the reference levels.
fn pressure_chart(r: &SimResult, title: &str, references: &[(String, f64)]) -> Chart {
    let rec = &r.record;
    let mpa = |x: &[f64]| x.iter().map(|p| p / 1e6).collect::<Vec<_>>();
    let names = [
        "chamber 1 left",
        "chamber 2 left",
        "chamber 1 right",
        "chamber 2 right",
    ];
    let mut chart = Chart::lines(title, "time, s", "absolute pressure, MPa");
    for (name, p) in names.iter().zip(&rec.chamber_pressure) {
        chart = chart.with(Series::new(*name, &rec.time, &mpa(p)));
    }
    for (name, p) in ["HP manifold", "LP manifold"]
        .iter()
        .zip(&rec.manifold_pressure)
    {
        chart = chart.with(Series::new(*name, &rec.time, &mpa(p)));
    }
    references
        .iter()
        .fold(chart, |c, (name, p)| c.reference(name.clone(), p / 1e6))
}

/// A readable table of a comparison.
pub fn comparison_table(c: &Comparison) -> String {
    let mut rows = Vec::new();
    for k in [&c.ts, &c.hiirs] {
        let names = ["J1 m/s²", "J2 N", "J3 W", "bounce m/s²", "roll rad/s²"];
        let lin = [
            k.linear.ride_comfort,
            k.linear.road_holding,
            k.linear.harvested_power,
            k.linear.bounce_acceleration,
            k.linear.roll_acceleration,
        ];
        let nl = [
            k.nonlinear.ride_comfort,
            k.nonlinear.road_holding,
            k.nonlinear.harvested_power,
            k.nonlinear.bounce_acceleration,
            k.nonlinear.roll_acceleration,
        ];
        let ci = [
            k.ci.ride_comfort,
            k.ci.road_holding,
            k.ci.harvested_power,
            k.ci.bounce_acceleration,
            k.ci.roll_acceleration,
        ];
        let gap = [
            k.relative_gap.ride_comfort,
            k.relative_gap.road_holding,
            k.relative_gap.harvested_power,
            k.relative_gap.bounce_acceleration,
            k.relative_gap.roll_acceleration,
        ];
        for j in 0..5 {
            if k.suspension != SuspensionKind::Hiirs && j == 2 {
                continue;
            }
            rows.push(vec![
                k.suspension.label().to_string(),
                names[j].to_string(),
                format!("{:.4}", lin[j]),
                format!("{:.4} ± {:.4}", nl[j], ci[j]),
                format!("{:+.1} %", 100.0 * gap[j]),
                if k.linear_within_ci[j] {
                    "yes".into()
                } else {
                    "no".into()
                },
            ]);
        }
    }
    let mut out = format!(
        "linear (frequency domain) vs nonlinear (time domain), {} seeds from {} of {:.0} s, 95 % t-intervals\n",
        c.seeds.len(),
        c.seeds.first().copied().unwrap_or(0),
        c.duration
    );
    out.push_str(&text_table(
        &[
            "suspension",
            "index",
            "linear",
            "nonlinear mean ± CI",
            "gap",
            "linear in CI",
        ],
        &rows,
    ));
    for k in [&c.ts, &c.hiirs] {
        if let Some(note) = record_resolution_note(&k.record_resolution) {
            out.push_str(&format!("{}: {note}", k.suspension.label()));
        }
    }
    out
}

/// A note, when a random road's record is too short to measure its car's stationary indices
/// (`hiirs_spectra::record`): how far off the record is expected to read, and the record
/// that would resolve the car. `None` when the record resolves it.
pub fn record_resolution_note(r: &hiirs_spectra::RecordResolution) -> Option<String> {
    if r.resolved() {
        return None;
    }
    let pct = |x: f64| format!("{:+.0} %", 100.0 * x);
    let longer = match r.resolving_period {
        Some(t) => format!(
            "a record of {t:.0} s (--duration {t:.0}) is within {:.0} %",
            100.0 * hiirs_spectra::record::RESOLVED_WITHIN
        ),
        None => "no record up to 64 times as long resolves it".to_string(),
    };
    Some(format!(
        "note: a {:.0} s record is too short for this car's lightly damped modes: its road's lines, \
         {:.3} Hz apart, miss or hit their peaks, so in expectation over the seeds the record reads \
         J1 {}, J2 {}, bounce {}, roll {} against the stationary values of the linear model; {longer}\n",
        r.period,
        1.0 / r.period,
        pct(r.ride_comfort),
        pct(r.road_holding),
        pct(r.bounce_acceleration),
        pct(r.roll_acceleration),
    ))
}

/// The plotted window of a record by default, s: long enough for a few body periods
/// (1–1.5 Hz) and short enough to show the 512 Hz signals as curves, not a band.
pub const DEFAULT_PLOT_WINDOW: f64 = 4.0;

/// The length of the plotted start of a record of `duration` seconds: `window` (`--window`)
/// when given, which must be positive and no longer than the record; otherwise
/// [`DEFAULT_PLOT_WINDOW`] or the whole record when shorter.
pub fn plot_window(window: Option<f64>, duration: f64) -> Result<f64, StudyError> {
    match window {
        None => Ok(DEFAULT_PLOT_WINDOW.min(duration)),
        Some(w) if w.is_finite() && w > 0.0 && w <= duration => Ok(w),
        Some(w) => Err(StudyError::Input(format!(
            "--window {}: expected a window > 0 s and at most the record's {} s",
            hiirs_config::echo_number(w),
            hiirs_config::echo_number(duration)
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hiirs_model::{HiirsParams, TraditionalParams, VehicleParams};
    use hiirs_sim::InputSpec;

    #[test]
    fn the_pressure_plot_marks_the_vapour_and_the_static_pressure() {
        let hiirs = HiirsParams {
            system_pressure: 2.5e6,
            ..HiirsParams::default()
        };
        let mut s = Scenario::new(
            VehicleParams::default(),
            Suspension::Hiirs(hiirs),
            InputSpec::Road,
        );
        s.nonlinear.vapour_pressure = 3e3;
        let lines = pressure_references(&s);
        assert_eq!(
            lines,
            vec![
                ("vapour pressure 3 kPa".to_string(), 3e3),
                ("static pressure 2.5 MPa".to_string(), 2.5e6),
            ]
        );
        s.suspension = Suspension::Traditional(TraditionalParams::default());
        assert!(pressure_references(&s).is_empty());
    }
}
