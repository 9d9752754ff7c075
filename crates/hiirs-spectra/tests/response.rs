//! The response spectra (`response_spectra`, behind the `response` command's CSV and plots)
//! integrate over the band to the evaluator's variance of every output.

use hiirs_model::{HalfCar, HiirsParams, Suspension, TraditionalParams, VehicleParams};
use hiirs_spectra::{response_spectra, Band, Evaluator, RoadParams, RoadSpectrum};

/// Trapezoid rule in `ln f` over `(f, psd)` pairs on a log grid.
fn integrate(f: &[f64], psd: &[f64]) -> f64 {
    f.windows(2)
        .zip(psd.windows(2))
        .map(|(x, y)| 0.5 * (x[1] / x[0]).ln() * (x[0] * y[0] + x[1] * y[1]))
        .sum()
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

/// Pieces of the log grid between the weighting kinks (1, 2, 4, 12.5 Hz), so the trapezoid
/// rule sees only smooth integrands; 40,000 points per piece.
fn band_pieces(band: &Band) -> Vec<Vec<f64>> {
    let mut edges = vec![band.f_min, 1.0, 2.0, 4.0, 12.5, band.f_max];
    edges.retain(|&e| e >= band.f_min && e <= band.f_max);
    edges
        .windows(2)
        .map(|w| hiirs_spectra::spectra::log_grid(w[0], w[1], 40_000))
        .collect()
}

/// For a symmetric and an asymmetric car, TS and HIIRS: ∫ PSD df of bounce and roll (weighted
/// and not), both tire loads and both motor flows equals the square of the evaluator's RMS
/// value, to 1e-6 relative. Why 1e-6: the evaluator is integrated to 1e-9, and the trapezoid
/// rule with steps of at most 5e-5 in ln f on smooth pieces (resonance half-widths ≥ 1e-2 here) errs
/// by ~1e-9; 1e-6 leaves room for the evaluator's interpolated road coherence.
#[test]
fn psd_integrals_equal_the_evaluators_variances() {
    let road = RoadParams::default();
    let band = Band::default();
    let spectrum = RoadSpectrum::new(road).unwrap();
    let evaluator = Evaluator::new(road, band, 1e-9).unwrap();
    let mut asymmetric = VehicleParams::default();
    asymmetric.left.strut_distance = 0.78;
    asymmetric.right.unsprung_mass = 112.0;
    asymmetric.left.tire_stiffness = 1.1e6;
    let hiirs = Suspension::Hiirs(HiirsParams {
        cylinder_bore: 0.036,
        external_resistance: 203.0,
        motor_displacement: 7.3e-5,
        ..HiirsParams::default()
    });
    let cars = [
        (
            VehicleParams::default(),
            Suspension::Hiirs(HiirsParams::default()),
        ),
        (asymmetric, hiirs),
        (
            asymmetric,
            Suspension::Traditional(TraditionalParams::default()),
        ),
    ];
    for (v, s) in cars {
        let car = HalfCar::new(v, s).unwrap();
        let i = evaluator.evaluate(&car).unwrap();
        let mut sums = [0.0f64; 8];
        for grid in band_pieces(&band) {
            let r = response_spectra(&car, &spectrum, &grid).unwrap();
            let series = [
                &r.bounce_acceleration_weighted,
                &r.roll_acceleration_weighted,
                &r.bounce_acceleration,
                &r.roll_acceleration,
                &r.tire_load_left,
                &r.tire_load_right,
                &r.motor_flow_left,
                &r.motor_flow_right,
            ];
            for (sum, psd) in sums.iter_mut().zip(series) {
                *sum += integrate(&r.frequency, psd);
            }
        }
        let expected = [
            ("weighted bounce", i.bounce_acceleration),
            ("weighted roll", i.roll_acceleration),
            ("bounce", i.bounce_acceleration_unweighted),
            ("roll", i.roll_acceleration_unweighted),
            ("left tire", i.road_holding),
            ("right tire", i.road_holding_right),
            ("left motor flow", i.motor_flow_rms[0]),
            ("right motor flow", i.motor_flow_rms[1]),
        ];
        for (sum, (name, rms)) in sums.iter().zip(expected) {
            if rms == 0.0 {
                assert_eq!(*sum, 0.0, "{name} of {s:?}");
                continue;
            }
            let d = relative(*sum, rms * rms);
            eprintln!("{:?} {name}: rel. difference {d:.2e}", s.kind());
            assert!(
                d < 1e-6,
                "{name} of {s:?}: ∫PSD {sum} vs RMS² {}",
                rms * rms
            );
        }
    }
}
