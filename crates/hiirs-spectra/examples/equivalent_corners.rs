//! The cost of the equivalent-linear HIIRS (docs/model.md §10) on the 512 corners of the
//! paper's Table 3 ranges, one thread: the wall time of each pass over all corners (several
//! passes, their minimum and median, with the load average), and every corner's indices to
//! full precision on standard output, one `corner field value` line each, so that two
//! builds' outputs can be compared number by number (docs/performance.md, "The
//! equivalent-linear model").
//!
//! `cargo run -p hiirs-spectra --release --example equivalent_corners -- [passes] [default]`:
//! with `default`, each pass evaluates the default HIIRS alone (for a profile of one
//! evaluation, e.g. under callgrind).

use std::time::Instant;

use hiirs_model::{CircuitParams, HiirsParams, VehicleParams};
use hiirs_spectra::{Band, Evaluator, RoadParams, INDEX_FIELDS};

/// The Table 3 ranges (lower, upper) in the table's order and the field each sets, as in the
/// tests of `tests/equivalent.rs`.
#[allow(clippy::type_complexity)]
const TABLE3: [(f64, f64, fn(&mut HiirsParams, f64)); 9] = [
    (1e5, 3e6, |h, x| h.hp_precharge_pressure = x),
    (1e-4, 1e-3, |h, x| h.hp_precharge_volume = x),
    (1e5, 3e6, |h, x| h.lp_precharge_pressure = x),
    (1e-4, 1e-3, |h, x| h.lp_precharge_volume = x),
    (0.5, 300.0, |h, x| h.external_resistance = x),
    (0.01, 0.07, |h, x| h.cylinder_bore = x),
    (5e-6, 1e-4, |h, x| h.motor_displacement = x),
    (0.01, 0.03, |h, x| h.pipe_diameter = x),
    (1e5, 3e6, |h, x| h.system_pressure = x),
];

/// The HIIRS at corner `k`: bit `i` of `k` puts parameter `i` at its upper bound.
fn corner(k: usize) -> HiirsParams {
    let mut h = HiirsParams::default();
    for (i, &(lower, upper, set)) in TABLE3.iter().enumerate() {
        set(&mut h, if k >> i & 1 == 1 { upper } else { lower });
    }
    h
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

fn main() {
    let only_default = std::env::args().nth(2).as_deref() == Some("default");
    let passes: usize = match std::env::args().nth(1).map(|a| a.parse()) {
        None => 3,
        Some(Ok(n)) if n > 0 => n,
        Some(_) => {
            eprintln!("passes: expected a whole number > 0");
            std::process::exit(2);
        }
    };
    let e = Evaluator::new(RoadParams::default(), Band::default(), 1e-4).unwrap();
    let (v, c) = (VehicleParams::default(), CircuitParams::default());
    let designs: Vec<HiirsParams> = if only_default {
        vec![HiirsParams::default()]
    } else {
        (0..1 << TABLE3.len()).map(corner).collect()
    };
    let corners = designs.len();
    let mut times = Vec::new();
    let mut outcomes = Vec::new();
    for _ in 0..passes {
        let start = Instant::now();
        outcomes = designs
            .iter()
            .map(|h| e.evaluate_equivalent(&v, h, &c))
            .collect();
        times.push(start.elapsed().as_secs_f64());
        eprintln!(
            "pass: {:.4} s (load {})",
            times[times.len() - 1],
            load_average()
        );
    }
    times.sort_by(f64::total_cmp);
    let per_design = |t: f64| 1e3 * t / corners as f64;
    eprintln!(
        "{corners} designs, {passes} passes: a design {:.3} ms at the fastest pass, {:.3} ms at \
         the median ({:.3} s, {:.3} s a pass), load {}",
        per_design(times[0]),
        per_design(times[times.len() / 2]),
        times[0],
        times[times.len() / 2],
        load_average()
    );
    for (k, outcome) in outcomes.iter().enumerate() {
        match outcome {
            Ok(ev) => {
                println!("{k} iterations {}", ev.iterations);
                for field in INDEX_FIELDS {
                    for (i, x) in (field.values)(&ev.indices).iter().enumerate() {
                        println!("{k} {}[{i}] {x:e}", field.key);
                    }
                }
            }
            Err(err) => println!("{k} error {err}"),
        }
    }
}
