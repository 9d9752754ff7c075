//! The equivalent-linear HIIRS (docs/model.md §10) against the nonlinear time-domain model,
//! the agreement issue 25 asks for: "agree as closely as TS does today".
//!
//! With the effects that only the nonlinear model can show switched off in both models —
//! separate motors (`simulation.shared_motor = 0`), no check-valve cracking pressure, and a
//! system pressure of 10 MPa over both pre-charges of 6.7 MPa so that no chamber approaches
//! cavitation — the two models describe the same linear circuit, and their indices may
//! differ only by the nonlinear mean's sampling error over finite seeded records. The same
//! records of the TS (a linear car in both domains) give the reference gap: that of today's
//! TS linear model against its simulation. With every effect on (the defaults), the
//! equivalent model must still be nearer the nonlinear mean than the linear HIIRS model.

use hiirs_model::{HalfCar, HiirsParams, Suspension, TraditionalParams, VehicleParams};
use hiirs_sim::compare::student_t975;
use hiirs_sim::{simulate, InputSpec, NonlinearParams, Scenario};
use hiirs_spectra::{Band, Evaluator, Indices, RoadParams};
use rayon::prelude::*;

/// The seeded roads: seeds 2023..2027, records of 30 s after a 4 s warm-up.
const SEEDS: std::ops::Range<u64> = 2023..2027;
const DURATION: f64 = 30.0;
const WARMUP: f64 = 4.0;
/// Relative tolerance of the frequency integration.
const TOLERANCE: f64 = 1e-4;
/// The compared indices: J1, J2, J3, weighted bounce and roll acceleration.
const NAMES: [&str; 5] = ["J1", "J2", "J3", "bounce", "roll"];

/// The compared indices of a frequency-domain evaluation.
fn of_spectra(i: &Indices) -> [f64; 5] {
    [
        i.ride_comfort,
        i.road_holding,
        i.harvested_power,
        i.bounce_acceleration,
        i.roll_acceleration,
    ]
}

/// Mean and 95 % half-width (Student's t) of each compared index of the nonlinear model
/// over the seeded roads.
fn nonlinear_mean(suspension: Suspension, nl: NonlinearParams) -> ([f64; 5], [f64; 5]) {
    let runs: Vec<[f64; 5]> = SEEDS
        .into_par_iter()
        .map(|seed| {
            let mut s = Scenario::new(VehicleParams::default(), suspension, InputSpec::Road);
            s.seed = seed;
            s.duration = DURATION;
            s.nonlinear = nl;
            s.nonlinear.warmup = WARMUP;
            let r = simulate(&s, None).expect("simulation runs").indices;
            [
                r.ride_comfort,
                r.road_holding,
                r.harvested_power,
                r.bounce_acceleration,
                r.roll_acceleration,
            ]
        })
        .collect();
    let n = runs.len() as f64;
    let mut mean = [0.0; 5];
    let mut half = [0.0; 5];
    for k in 0..5 {
        mean[k] = runs.iter().map(|r| r[k]).sum::<f64>() / n;
        let var = runs.iter().map(|r| (r[k] - mean[k]).powi(2)).sum::<f64>() / (n - 1.0);
        half[k] = student_t975(runs.len() - 1) * (var / n).sqrt();
    }
    (mean, half)
}

/// Relative gap of `model` to the nonlinear `mean`, per index (0 where both vanish).
fn gaps(model: &[f64; 5], mean: &[f64; 5]) -> [f64; 5] {
    std::array::from_fn(|k| {
        if mean[k] == 0.0 && model[k] == 0.0 {
            0.0
        } else {
            (model[k] - mean[k]).abs() / mean[k].abs()
        }
    })
}

fn print_row(label: &str, nl: &[f64; 5], half: &[f64; 5], model: &[f64; 5]) {
    for k in 0..5 {
        println!(
            "{label} {:>6}: nonlinear {:.4} ± {:.4}, model {:.4} (gap {:.2} %)",
            NAMES[k],
            nl[k],
            half[k],
            model[k],
            100.0 * gaps(model, nl)[k]
        );
    }
}

#[test]
fn equivalent_agrees_with_the_nonlinear_model_as_closely_as_ts_does() {
    let ev = Evaluator::new(RoadParams::default(), Band::default(), TOLERANCE).unwrap();
    let v = VehicleParams::default();
    let defaults = NonlinearParams::default();
    let linear_circuit = NonlinearParams {
        shared_motor: 0.0,
        cracking_pressure: 0.0,
        ..defaults
    };
    let high = HiirsParams {
        system_pressure: 1e7,
        hp_precharge_pressure: 6.7e6,
        lp_precharge_pressure: 6.7e6,
        ..HiirsParams::default()
    };
    let base = HiirsParams::default();
    let ts = Suspension::Traditional(TraditionalParams::default());

    let ((ts_nl, ts_half), ((hi_nl, hi_half), (full_nl, full_half))) = rayon::join(
        || nonlinear_mean(ts, defaults),
        || {
            rayon::join(
                || nonlinear_mean(Suspension::Hiirs(high), linear_circuit),
                || nonlinear_mean(Suspension::Hiirs(base), defaults),
            )
        },
    );

    // The TS: linear against its simulation, the reference gap.
    let ts_lin = of_spectra(&ev.evaluate(&HalfCar::new(v, ts).unwrap()).unwrap());
    print_row("TS linear", &ts_nl, &ts_half, &ts_lin);
    // J3 is zero for the TS in both domains; the worst gap is over the other four.
    let ts_worst = gaps(&ts_lin, &ts_nl).into_iter().fold(0.0_f64, f64::max);

    // The HIIRS with the nonlinear effects off in both models.
    let eq = ev
        .evaluate_equivalent(&v, &high, &linear_circuit.circuit())
        .unwrap();
    let eq_idx = of_spectra(&eq.indices);
    print_row("HIIRS equivalent (effects off)", &hi_nl, &hi_half, &eq_idx);
    let eq_gaps = gaps(&eq_idx, &hi_nl);
    for k in 0..5 {
        let allowed = hi_half[k] + 0.01 * hi_nl[k].abs();
        assert!(
            (eq_idx[k] - hi_nl[k]).abs() <= allowed,
            "{}: equivalent {} vs nonlinear {} ± {} (+1 %)",
            NAMES[k],
            eq_idx[k],
            hi_nl[k],
            hi_half[k]
        );
    }
    let eq_worst = eq_gaps.into_iter().fold(0.0_f64, f64::max);
    println!(
        "worst relative gap: equivalent {:.2} %, TS {:.2} % ({} fixed-point iterations)",
        100.0 * eq_worst,
        100.0 * ts_worst,
        eq.iterations
    );
    assert!(
        eq_worst <= (1.5 * ts_worst).max(0.01),
        "equivalent's worst gap {eq_worst} exceeds max(1.5 × TS's {ts_worst}, 1 %)"
    );

    // Every effect on: the equivalent J1 is nearer the nonlinear mean than the linear J1.
    let lin_full = ev
        .evaluate(&HalfCar::new(v, Suspension::Hiirs(base)).unwrap())
        .unwrap()
        .ride_comfort;
    let eq_full = ev
        .evaluate_equivalent(&v, &base, &defaults.circuit())
        .unwrap()
        .indices
        .ride_comfort;
    println!(
        "default HIIRS J1: nonlinear {:.4} ± {:.4}, linear {lin_full:.4}, equivalent {eq_full:.4}",
        full_nl[0], full_half[0]
    );
    assert!(
        (eq_full - full_nl[0]).abs() < (lin_full - full_nl[0]).abs(),
        "equivalent J1 {eq_full} is not nearer the nonlinear {} than linear {lin_full}",
        full_nl[0]
    );
}
