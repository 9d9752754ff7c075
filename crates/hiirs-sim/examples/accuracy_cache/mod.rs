//! The cache of `equivalent_accuracy`'s nonlinear runs: one CSV row per design and seed
//! under the workspace's `target/equivalent-accuracy/`, its parameters checked on reading so
//! that a changed sample or design simulates again.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hiirs_model::HiirsParams;

use super::{table3_values, Options, SeedRun, FIRST_ROAD_SEED, MAX_CACHE_BYTES};

pub fn cache_path(options: &Options) -> PathBuf {
    // The workspace's target folder: two levels above this crate's manifest.
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).ancestors().nth(2);
    workspace
        .unwrap_or(Path::new("."))
        .join("target/equivalent-accuracy")
        .join(format!(
            "{}-designs{}-seeds{}-duration{}-warmup{}.csv",
            options.sample.name,
            options.sample.designs,
            options.seeds,
            options.duration,
            options.warmup
        ))
}

const CACHE_HEADER: &str = "design,seed,hp_precharge_pressure,hp_precharge_volume,\
lp_precharge_pressure,lp_precharge_volume,external_resistance,cylinder_bore,\
motor_displacement,pipe_diameter,system_pressure,ride_comfort,road_holding,harvested_power,\
bounce_acceleration,roll_acceleration,cavitation_share_worst_chamber,seconds,failure";

/// The cached runs of the designs whose parameters and seeds match (any other row is
/// simulated again).
pub fn read_cache(
    path: &Path,
    designs: &[HiirsParams],
    options: &Options,
) -> BTreeMap<usize, Vec<SeedRun>> {
    let mut cache: BTreeMap<usize, Vec<SeedRun>> = BTreeMap::new();
    let text = match hiirs_files::read_bounded(path, MAX_CACHE_BYTES, "cache") {
        Ok(t) => t,
        Err(_) if !path.exists() => return cache,
        Err(e) => {
            eprintln!("warning: {e}; simulating every design");
            return cache;
        }
    };
    let mut refused = BTreeMap::new();
    for line in text.lines().skip(1) {
        match parse_row(line, designs) {
            Some((k, run)) => cache.entry(k).or_default().push(run),
            None => {
                eprintln!(
                    "warning: {}: row {line:?} does not match its design; simulating it again",
                    path.display()
                );
                if let Some(k) = line.split(',').next().and_then(|k| k.parse::<usize>().ok()) {
                    refused.insert(k.saturating_sub(1), ());
                }
            }
        }
    }
    let expected: Vec<u64> = (0..options.seeds as u64)
        .map(|i| FIRST_ROAD_SEED + i)
        .collect();
    cache.retain(|k, runs| {
        runs.sort_by_key(|r| r.seed);
        !refused.contains_key(k) && runs.iter().map(|r| r.seed).eq(expected.iter().copied())
    });
    cache
}

fn parse_row(line: &str, designs: &[HiirsParams]) -> Option<(usize, SeedRun)> {
    let cells: Vec<&str> = line.split(',').collect();
    if cells.len() != 19 {
        return None;
    }
    let k = cells[0].parse::<usize>().ok()?.checked_sub(1)?;
    let h = designs.get(k)?;
    let number = |i: usize| cells[i].parse::<f64>().ok();
    for (d, v) in table3_values(h).iter().enumerate() {
        if number(2 + d)?.to_bits() != v.to_bits() {
            return None;
        }
    }
    let outcome = if cells[18].is_empty() {
        let figures: [f64; 5] = [
            number(11)?,
            number(12)?,
            number(13)?,
            number(14)?,
            number(15)?,
        ];
        Ok((figures, number(16)?))
    } else {
        Err(cells[18].to_string())
    };
    let run = SeedRun {
        seed: cells[1].parse().ok()?,
        outcome,
        seconds: number(17)?,
    };
    Some((k, run))
}

pub fn write_cache(
    path: &Path,
    designs: &[HiirsParams],
    cache: &BTreeMap<usize, Vec<SeedRun>>,
) -> Result<(), String> {
    let mut text = format!("{CACHE_HEADER}\n");
    for (k, runs) in cache {
        let values: Vec<String> = table3_values(&designs[*k])
            .iter()
            .map(|v| format!("{v:?}"))
            .collect();
        for r in runs {
            let (figures, failure) = match &r.outcome {
                Ok((f, cavitation)) => {
                    let cells: Vec<String> = f
                        .iter()
                        .chain([cavitation])
                        .map(|v| format!("{v:?}"))
                        .collect();
                    (cells.join(","), String::new())
                }
                Err(e) => ([""; 6].join(","), e.clone()),
            };
            text.push_str(&format!(
                "{},{},{},{figures},{:.3},{failure}\n",
                k + 1,
                r.seed,
                values.join(","),
                r.seconds
            ));
        }
    }
    hiirs_files::atomic_write(path, text.as_bytes()).map_err(|e| e.to_string())
}
