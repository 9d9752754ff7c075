//! The equivalent-linear HIIRS's fixed point (docs/model.md §10, `Evaluator::evaluate_equivalent`)
//! on the 512 corners of the paper's Table 3 ranges: it converges within the iteration cap,
//! the equivalent struts it ends with are passive across the band, and its indices are finite
//! with a ride comfort near the linear model's.

use std::sync::OnceLock;

use hiirs_model::{
    CircuitParams, EquivalentStrut, HalfCar, HiirsParams, Suspension, VehicleParams,
};
use hiirs_spectra::equivalent::MAX_FIXED_POINT_ITERATIONS;
use hiirs_spectra::{Band, EquivalentEvaluation, Evaluator, Indices, RoadParams, INDEX_FIELDS};

/// The paper's Table 3: the nine screened HIIRS parameters and their ranges (lower, upper, SI
/// units), in the table's order. A copy of `hiirs_study::paper::TABLE3` (hiirs-spectra sits
/// below hiirs-study and cannot depend on it); the setter writes the value into its field.
#[allow(clippy::type_complexity)]
const TABLE3: [(&str, f64, f64, fn(&mut HiirsParams, f64)); 9] = [
    ("hiirs.hp_precharge_pressure", 1e5, 3e6, |h, x| {
        h.hp_precharge_pressure = x
    }),
    ("hiirs.hp_precharge_volume", 1e-4, 1e-3, |h, x| {
        h.hp_precharge_volume = x
    }),
    ("hiirs.lp_precharge_pressure", 1e5, 3e6, |h, x| {
        h.lp_precharge_pressure = x
    }),
    ("hiirs.lp_precharge_volume", 1e-4, 1e-3, |h, x| {
        h.lp_precharge_volume = x
    }),
    ("hiirs.external_resistance", 0.5, 300.0, |h, x| {
        h.external_resistance = x
    }),
    ("hiirs.cylinder_bore", 0.01, 0.07, |h, x| {
        h.cylinder_bore = x
    }),
    ("hiirs.motor_displacement", 5e-6, 1e-4, |h, x| {
        h.motor_displacement = x
    }),
    ("hiirs.pipe_diameter", 0.01, 0.03, |h, x| {
        h.pipe_diameter = x
    }),
    ("hiirs.system_pressure", 1e5, 3e6, |h, x| {
        h.system_pressure = x
    }),
];

/// Corners of the nine ranges.
const CORNERS: usize = 1 << TABLE3.len();

/// The integration tolerance of the study's evaluations (docs/model.md §3).
const TOLERANCE: f64 = 1e-4;

/// Frequencies at which each equivalent strut must be passive.
const PASSIVITY_FREQUENCIES: usize = 200;

/// The HIIRS at corner `k`: bit `i` of `k` puts parameter `i` at its upper bound.
fn corner(k: usize) -> HiirsParams {
    let mut h = HiirsParams::default();
    for (i, &(_, lower, upper, set)) in TABLE3.iter().enumerate() {
        set(&mut h, if k >> i & 1 == 1 { upper } else { lower });
    }
    h
}

/// The corner in words: `key=value` of the nine parameters.
fn describe(k: usize) -> String {
    TABLE3
        .iter()
        .enumerate()
        .map(|(i, &(key, lower, upper, _))| {
            let x = if k >> i & 1 == 1 { upper } else { lower };
            format!("{}={x:e}", key.trim_start_matches("hiirs."))
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// One corner's outcome: the equivalent model's and the linear model's.
struct Outcome {
    equivalent: Result<EquivalentEvaluation, String>,
    linear: Result<Indices, String>,
}

/// The evaluation of every corner with the nonlinear model's circuit defaults, computed once
/// for the tests of this file.
fn outcomes() -> &'static [Outcome] {
    static OUTCOMES: OnceLock<Vec<Outcome>> = OnceLock::new();
    OUTCOMES.get_or_init(|| {
        let ev = Evaluator::new(RoadParams::default(), Band::default(), TOLERANCE).unwrap();
        let v = VehicleParams::default();
        let c = CircuitParams::default();
        (0..CORNERS)
            .map(|k| {
                let h = corner(k);
                Outcome {
                    equivalent: ev
                        .evaluate_equivalent(&v, &h, &c)
                        .map_err(|e| e.to_string()),
                    linear: HalfCar::new(v, Suspension::Hiirs(h))
                        .map_err(|e| e.to_string())
                        .and_then(|car| ev.evaluate(&car).map_err(|e| e.to_string())),
                }
            })
            .collect()
    })
}

/// The converged corners: index, evaluation.
fn converged() -> impl Iterator<Item = (usize, &'static EquivalentEvaluation)> {
    outcomes()
        .iter()
        .enumerate()
        .filter_map(|(k, o)| o.equivalent.as_ref().ok().map(|e| (k, e)))
}

/// (a) Every corner's fixed point converges within the cap; a corner that does not is named
/// with its error.
#[test]
fn the_fixed_point_converges_on_every_table3_corner() {
    let failures: Vec<String> = outcomes()
        .iter()
        .enumerate()
        .filter_map(|(k, o)| {
            o.equivalent
                .as_ref()
                .err()
                .map(|e| format!("corner {k} ({}): {e}", describe(k)))
        })
        .collect();
    let (slowest, most) = converged()
        .map(|(k, e)| (k, e.iterations))
        .max_by_key(|&(_, n)| n)
        .unwrap_or((0, 0));
    let mut histogram = [0usize; 11];
    for (_, e) in converged() {
        histogram[(e.iterations / 10).min(10)] += 1;
    }
    let failed: Vec<usize> = (0..CORNERS)
        .filter(|&k| outcomes()[k].equivalent.is_err())
        .collect();
    println!("corners that do not converge: {failed:?}");
    println!(
        "converged {} of {CORNERS}; iterations at most {most} (corner {slowest}: {}); \
         by tens {histogram:?}",
        CORNERS - failures.len(),
        describe(slowest)
    );
    for (k, e) in converged() {
        assert!(
            (1..=MAX_FIXED_POINT_ITERATIONS).contains(&e.iterations),
            "corner {k}: {} iterations",
            e.iterations
        );
    }
    assert!(
        failures.is_empty(),
        "{} corners fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// (b) The equivalent struts of every converged corner are passive: the real parts of the
/// bounce and roll impedances are >= 0 at 200 log-spaced frequencies across the band.
#[test]
fn the_equivalent_struts_are_passive_across_the_band() {
    let band = Band::default();
    let c = CircuitParams::default();
    let omegas: Vec<f64> = (0..PASSIVITY_FREQUENCIES)
        .map(|i| {
            let t = i as f64 / (PASSIVITY_FREQUENCIES - 1) as f64;
            2.0 * std::f64::consts::PI * band.f_min * (band.f_max / band.f_min).powf(t)
        })
        .collect();
    let mut active = Vec::new();
    let mut least = (f64::INFINITY, 0, 0.0, "");
    for (k, e) in converged() {
        let strut = EquivalentStrut::new(&corner(k), &c, &e.statistics).unwrap();
        for &omega in &omegas {
            let (z, _) = strut.response(omega);
            for (mode, zm) in ["bounce", "roll"].iter().zip(z) {
                if zm.re < least.0 {
                    least = (zm.re, k, omega, mode);
                }
                if zm.re.is_nan() || zm.re < 0.0 {
                    active.push(format!(
                        "corner {k} ({}): {mode} Re z = {:e} at {:.3} Hz",
                        describe(k),
                        zm.re,
                        omega / (2.0 * std::f64::consts::PI)
                    ));
                }
            }
        }
    }
    println!(
        "least Re z over the corners and the band: {:e} N·s/m ({} at {:.3} Hz, corner {}: {})",
        least.0,
        least.3,
        least.2 / (2.0 * std::f64::consts::PI),
        least.1,
        describe(least.1)
    );
    assert!(
        active.is_empty(),
        "{} active impedances:\n{}",
        active.len(),
        active.join("\n")
    );
}

/// (c) Every converged corner's indices are finite, and its ride comfort lies within a factor
/// 20 of the linear model's: a gross bound, as the two differ by a factor 4–10 at the corners
/// where they should (a motor of 5 cm³ that nearly locks the rectified circuit, a system
/// pressure of 0.1 MPa whose suction side the linear model lets fall below vacuum).
#[test]
fn the_equivalent_indices_are_finite_and_near_the_linear_ride_comfort() {
    let mut bad = Vec::new();
    let mut ratios = Vec::new();
    for (k, e) in converged() {
        for field in INDEX_FIELDS.iter() {
            if !(field.values)(&e.indices).iter().all(|x| x.is_finite()) {
                bad.push(format!("corner {k}: {} not finite", field.key));
            }
        }
        match &outcomes()[k].linear {
            Ok(linear) => {
                let ratio = e.indices.ride_comfort / linear.ride_comfort;
                ratios.push((ratio, k));
                if !(0.05..=20.0).contains(&ratio) {
                    bad.push(format!(
                        "corner {k} ({}): J1 {:.4} vs linear {:.4} (ratio {ratio:.3})",
                        describe(k),
                        e.indices.ride_comfort,
                        linear.ride_comfort
                    ));
                }
            }
            Err(err) => bad.push(format!("corner {k}: linear model fails: {err}")),
        }
    }
    ratios.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let (Some(lo), Some(hi)) = (ratios.first(), ratios.last()) {
        println!(
            "J1 equivalent/linear: min {:.4} (corner {}: {}), max {:.4} (corner {}: {})",
            lo.0,
            lo.1,
            describe(lo.1),
            hi.0,
            hi.1,
            describe(hi.1)
        );
    }
    assert!(
        bad.is_empty(),
        "{} findings:\n{}",
        bad.len(),
        bad.join("\n")
    );
}
