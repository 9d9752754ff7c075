//! `hiirs simulate`: the nonlinear time-domain model (`docs/nonlinear.md`) on a seeded
//! random road (MODEL.md §2) or a deterministic input, with time histories, indices and
//! plots; `--compare` puts the linear frequency-domain indices beside the time-domain ones
//! over several seeds with 95 % confidence intervals.

use std::path::Path;

use clap::{Args, ValueEnum};
use hiirs_config::Config;
use hiirs_model::SuspensionKind;
use hiirs_sim::{
    compare, CompareOptions, Comparison, InputSpec, Scenario, SimError, SimResult, Weighting,
};
use hiirs_spectra::synthesis::Tracks;
use serde_json::json;

use crate::cli::GlobalArgs;
use crate::output::{atomic_write, create_dir, progress_bar, text_table, CliError};
use crate::plot::{Chart, Series};

use super::load_config;

/// Which suspension to simulate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SimSuspension {
    /// Traditional spring–damper suspension.
    Ts,
    /// Traditional suspension with an anti-roll bar.
    Arb,
    /// Hydraulic integrated interconnected regenerative suspension.
    Hiirs,
}

impl SimSuspension {
    fn kind(self) -> SuspensionKind {
        match self {
            SimSuspension::Ts => SuspensionKind::Ts,
            SimSuspension::Arb => SuspensionKind::Arb,
            SimSuspension::Hiirs => SuspensionKind::Hiirs,
        }
    }
}

/// The input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum InputChoice {
    /// Seeded random two-track road of the config's class and speed.
    Road,
    /// Harmonic input (`--frequency`, `--amplitude`, `--tracks`).
    Sine,
    /// Smoothed step (`--height`, `--tracks`).
    Step,
    /// Half-cosine bump (`--height`, `--length`, `--tracks`; default left side only).
    Bump,
}

/// Which tracks a deterministic input excites.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TracksChoice {
    /// Both, in phase.
    InPhase,
    /// Both, in anti-phase.
    AntiPhase,
    /// Left only.
    Left,
}

/// Acceleration weighting of J1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum WeightingChoice {
    /// The paper's piecewise w_k, w_e (as the linear indices).
    Paper,
    /// The exact ISO 2631-1 W_k, W_e filters.
    Iso,
}

/// `hiirs simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Suspension to simulate.
    #[arg(long, value_enum, default_value = "hiirs")]
    pub suspension: SimSuspension,
    /// Input.
    #[arg(long, value_enum, default_value = "road")]
    pub input: InputChoice,
    /// Analysed duration, s (default: simulation.duration for the road, 5 s otherwise).
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    /// Seed of the road synthesis (the first seed with --compare); 2023 like every command.
    #[arg(long, default_value_t = 2023)]
    pub seed: u64,
    /// Output directory for time histories (CSV), summary (JSON) and plots (SVG).
    #[arg(long, value_name = "DIR")]
    pub out: Option<std::path::PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Frequency of the sine input, Hz.
    #[arg(long, default_value_t = 3.0)]
    pub frequency: f64,
    /// Amplitude of the sine input, m.
    #[arg(long, default_value_t = 0.007)]
    pub amplitude: f64,
    /// Height of the step or bump, m (default 0.02 step, 0.05 bump).
    #[arg(long)]
    pub height: Option<f64>,
    /// Length of the bump along the road, m.
    #[arg(long, default_value_t = 0.5)]
    pub length: f64,
    /// Tracks excited by a deterministic input (default in-phase; left for the bump).
    #[arg(long, value_enum)]
    pub tracks: Option<TracksChoice>,
    /// Acceleration weighting of J1.
    #[arg(long, value_enum, default_value = "paper")]
    pub weighting: WeightingChoice,
    /// Compare the linear frequency-domain and the nonlinear time-domain indices of TS and
    /// HIIRS over several seeds.
    #[arg(long)]
    pub compare: bool,
    /// Number of seeds for --compare.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(2..=1000))]
    pub seeds: u32,
}

/// A simulation error as a CLI error: bad parameters are user input (exit 2).
pub fn sim_error(e: SimError) -> CliError {
    match e {
        SimError::InvalidParameter { .. }
        | SimError::Spectra(hiirs_spectra::SpectraError::InvalidParameter { .. })
        | SimError::Model(hiirs_model::ModelError::InvalidParameter { .. }) => {
            CliError::Input(e.to_string())
        }
        other => CliError::Failure(other.to_string()),
    }
}

fn check_finite(name: &str, v: f64, positive: bool) -> Result<(), CliError> {
    if !v.is_finite() || (positive && v <= 0.0) {
        let what = if positive {
            "a finite value > 0"
        } else {
            "a finite value"
        };
        return Err(CliError::Input(format!("--{name} {v}: expected {what}")));
    }
    Ok(())
}

/// The scenario of the arguments on a config.
pub fn scenario(config: &Config, args: &SimulateArgs) -> Result<Scenario, CliError> {
    let tracks = |default: Tracks| match args.tracks {
        None => default,
        Some(TracksChoice::InPhase) => Tracks::InPhase,
        Some(TracksChoice::AntiPhase) => Tracks::AntiPhase,
        Some(TracksChoice::Left) => Tracks::Left,
    };
    check_finite("frequency", args.frequency, true)?;
    check_finite("amplitude", args.amplitude, false)?;
    check_finite("length", args.length, true)?;
    if let Some(h) = args.height {
        check_finite("height", h, false)?;
    }
    let input = match args.input {
        InputChoice::Road => InputSpec::Road,
        InputChoice::Sine => InputSpec::Sine {
            frequency: args.frequency,
            amplitude: args.amplitude,
            tracks: tracks(Tracks::InPhase),
        },
        InputChoice::Step => InputSpec::Step {
            height: args.height.unwrap_or(0.02),
            tracks: tracks(Tracks::InPhase),
        },
        InputChoice::Bump => InputSpec::Bump {
            height: args.height.unwrap_or(0.05),
            length: args.length,
            tracks: tracks(Tracks::Left),
        },
    };
    let duration = match (args.duration, args.input) {
        (Some(d), _) => d,
        (None, InputChoice::Road) => config.simulation.duration,
        (None, _) => 5.0,
    };
    if !(duration.is_finite() && duration > 0.0) {
        return Err(CliError::Input(format!(
            "--duration {duration}: expected a finite duration > 0 s"
        )));
    }
    Ok(Scenario {
        vehicle: config.vehicle,
        suspension: config.suspension(args.suspension.kind()),
        road: config.road,
        band: config.band,
        nonlinear: config.simulation,
        input,
        seed: args.seed,
        duration,
        weighting: match args.weighting {
            WeightingChoice::Paper => Weighting::Paper,
            WeightingChoice::Iso => Weighting::Iso,
        },
    })
}

/// Runs the command.
pub fn run(global: &GlobalArgs, args: &SimulateArgs) -> Result<(), CliError> {
    let config = load_config(global)?;
    if args.compare {
        return run_compare(&config, global, args);
    }
    let scenario = scenario(&config, args)?;
    if let Some(dir) = &args.out {
        create_dir(dir)?;
    }
    let bar = progress_bar(1000, "simulating", global.quiet);
    let report = |fraction: f64| bar.set_position((fraction * 1000.0) as u64);
    let result = hiirs_sim::simulate(&scenario, Some(&report)).map_err(sim_error)?;
    bar.finish_and_clear();
    let summary = summary_json(&result, &scenario, &config);
    if let Some(dir) = &args.out {
        write_outputs(dir, &result, &summary)?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&summary).expect("serialisable")
        );
    } else {
        print!("{}", summary_text(&result));
    }
    Ok(())
}

fn summary_json(r: &SimResult, s: &Scenario, config: &Config) -> serde_json::Value {
    json!({
        "suspension": r.suspension.name(),
        "seed": r.seed,
        "input": s.input,
        "weighting": s.weighting,
        "duration": r.duration,
        "warmup": r.warmup,
        "dt": r.dt,
        "indices": r.indices,
        "energy": r.energy,
        "stats": r.stats,
        "parameters": config.values(),
    })
}

fn summary_text(r: &SimResult) -> String {
    let i = &r.indices;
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
    let mut out = format!(
        "{} nonlinear simulation, seed {}, {:.1} s analysed after {:.1} s warm-up, dt {:.4} s, {} steps\n",
        r.suspension.label(),
        r.seed,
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

fn write_outputs(dir: &Path, r: &SimResult, summary: &serde_json::Value) -> Result<(), CliError> {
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
        if hiirs {
            for p in &rec.chamber_pressure {
                row.push(p[k]);
            }
            row.push(rec.manifold_pressure[0][k]);
            row.push(rec.manifold_pressure[1][k]);
            row.push(rec.motor_speed[k]);
            row.push(rec.harvested_power[k]);
        }
        let cells: Vec<String> = row.iter().map(|v| format!("{v:.6e}")).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    atomic_write(&dir.join("timeseries.csv"), text.as_bytes())?;
    atomic_write(
        &dir.join("summary.json"),
        serde_json::to_string_pretty(summary)
            .expect("serialisable")
            .as_bytes(),
    )?;
    // Plots, decimated to at most ~4000 points per curve.
    let step = (rec.time.len() / 4000).max(1);
    let pick = |x: &[f64]| x.iter().step_by(step).copied().collect::<Vec<_>>();
    let t = pick(&rec.time);
    let label = r.suspension.label();
    let title = |what: &str| format!("{label} {what}, seed {}", r.seed);
    let charts = [
        (
            "acceleration.svg",
            Chart::lines(
                &title("body accelerations"),
                "time, s",
                "acceleration, m/s² or rad/s²",
            )
            .with(Series::new("bounce", &t, &pick(&rec.bounce_acceleration)))
            .with(Series::new("roll", &t, &pick(&rec.roll_acceleration))),
        ),
        (
            "tire_load.svg",
            Chart::lines(&title("dynamic tire loads"), "time, s", "load, N")
                .with(Series::new("left", &t, &pick(&rec.tire_load[0])))
                .with(Series::new("right", &t, &pick(&rec.tire_load[1]))),
        ),
        (
            "road.svg",
            Chart::lines(&title("road input"), "time, s", "elevation, m")
                .with(Series::new("left", &t, &pick(&rec.road[0])))
                .with(Series::new("right", &t, &pick(&rec.road[1]))),
        ),
    ];
    for (name, chart) in charts {
        atomic_write(&dir.join(name), chart.to_svg()?.as_bytes())?;
    }
    if hiirs {
        let mpa = |x: &[f64]| pick(x).iter().map(|p| p / 1e6).collect::<Vec<_>>();
        let pressures = Chart::lines(&title("pressures"), "time, s", "absolute pressure, MPa")
            .with(Series::new(
                "chamber 1 left",
                &t,
                &mpa(&rec.chamber_pressure[0]),
            ))
            .with(Series::new(
                "chamber 2 left",
                &t,
                &mpa(&rec.chamber_pressure[1]),
            ))
            .with(Series::new(
                "HP manifold",
                &t,
                &mpa(&rec.manifold_pressure[0]),
            ))
            .with(Series::new(
                "LP manifold",
                &t,
                &mpa(&rec.manifold_pressure[1]),
            ));
        atomic_write(&dir.join("pressures.svg"), pressures.to_svg()?.as_bytes())?;
        let motor = Chart::lines(&title("motor"), "time, s", "speed, rad/s; power, W")
            .with(Series::new("motor speed", &t, &pick(&rec.motor_speed)))
            .with(Series::new(
                "harvested power",
                &t,
                &pick(&rec.harvested_power),
            ));
        atomic_write(&dir.join("motor.svg"), motor.to_svg()?.as_bytes())?;
    }
    Ok(())
}

/// The linear-vs-nonlinear comparison of TS and HIIRS for a config (for `reproduce` too).
pub fn compare_config(
    config: &Config,
    seeds: usize,
    first_seed: u64,
    duration: f64,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<Comparison, CliError> {
    if !(duration.is_finite() && duration > 0.0) {
        return Err(CliError::Input(format!(
            "--duration {duration}: expected a finite duration > 0 s"
        )));
    }
    compare(
        &config.vehicle,
        &config.suspension(SuspensionKind::Ts),
        &config.suspension(SuspensionKind::Hiirs),
        &config.road,
        &config.band,
        &config.simulation,
        &CompareOptions {
            seeds,
            first_seed,
            duration,
            tolerance: config.tolerance,
        },
        progress,
    )
    .map_err(sim_error)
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
    out
}

fn run_compare(config: &Config, global: &GlobalArgs, args: &SimulateArgs) -> Result<(), CliError> {
    let duration = args.duration.unwrap_or(config.simulation.duration);
    let seeds = args.seeds as usize;
    let bar = progress_bar(2 * seeds as u64, "simulating seeds", global.quiet);
    let report = |n: usize| bar.inc(n as u64);
    let c = compare_config(config, seeds, args.seed, duration, Some(&report))?;
    bar.finish_and_clear();
    let value = json!({
        "ts": c.ts,
        "hiirs": c.hiirs,
        "seeds": c.seeds,
        "duration": c.duration,
        "confidence": c.confidence,
        "parameters": config.values(),
    });
    if let Some(dir) = &args.out {
        create_dir(dir)?;
        atomic_write(
            &dir.join("compare.json"),
            serde_json::to_string_pretty(&value)
                .expect("serialisable")
                .as_bytes(),
        )?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&value).expect("serialisable")
        );
    } else {
        print!("{}", comparison_table(&c));
    }
    Ok(())
}
