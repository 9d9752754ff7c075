//! The chamber pressure fluctuations of the linear HIIRS and the pressure margin index.

use std::f64::consts::PI;

use hiirs_model::{HalfCar, HiirsParams, Suspension, TraditionalParams, VehicleParams};
use hiirs_spectra::spectra::log_grid;
use hiirs_spectra::{response_spectra, Band, Evaluator, RoadParams, RoadSpectrum};

fn hiirs_car() -> HalfCar {
    HalfCar::new(
        VehicleParams::default(),
        Suspension::Hiirs(HiirsParams::default()),
    )
    .unwrap()
}

/// The chamber pressures are the ones that make the strut force: `A1 p1 − A2 p2 = z v` on
/// each side, for each road input, at every frequency (docs/model.md §4: the strut force on the
/// body), so the four transfers are assigned to the right chambers and sides.
#[test]
fn chamber_pressures_make_the_strut_force() {
    let h = HiirsParams::default();
    let car = hiirs_car();
    for f in [0.7, 1.3, 4.0, 11.0, 35.0, 79.0] {
        let r = car.frequency_response(2.0 * PI * f).unwrap();
        for side in 0..2 {
            for input in 0..2 {
                let force = h.piston_area() * r.chamber_pressure[2 * side][input]
                    - h.annulus_area() * r.chamber_pressure[2 * side + 1][input];
                let want = r.strut_impedance[side] * r.strut_velocity[side][input];
                assert!((force - want).norm() <= 1e-9 * want.norm(), "{f} Hz");
            }
        }
    }
}

/// The index is `P − 3 max σ`; the symmetric car's two sides have the same `σ`; `σ` is
/// linear in the road amplitude, so four times the roughness coefficient doubles it exactly;
/// the adaptive quadrature's `σ` matches a trapezoid rule over the plotted PSD on a fine grid;
/// TS has no fluid and the largest finite margin.
#[test]
fn pressure_margin_follows_the_chamber_rms() {
    let road = RoadParams::default();
    let band = Band::default();
    let i = Evaluator::new(road, band, 1e-6)
        .unwrap()
        .evaluate(&hiirs_car())
        .unwrap();
    let sigma = i.chamber_pressure_rms;
    println!("σ {sigma:?}, margin {}", i.pressure_margin);
    let p = HiirsParams::default().system_pressure;
    let worst = sigma.iter().copied().fold(0.0, f64::max);
    assert_eq!(i.pressure_margin, p - 3.0 * worst);
    assert!(sigma.iter().all(|&s| s > 1e4));
    assert!((sigma[0] / sigma[2] - 1.0).abs() < 1e-9 && (sigma[1] / sigma[3] - 1.0).abs() < 1e-9);

    let rough = RoadParams {
        roughness: 4.0 * road.roughness,
        ..road
    };
    let i4 = Evaluator::new(rough, band, 1e-6)
        .unwrap()
        .evaluate(&hiirs_car())
        .unwrap();
    for (s4, s1) in i4.chamber_pressure_rms.iter().zip(&sigma) {
        assert!((s4 / s1 - 2.0).abs() < 1e-5);
    }

    let grid = log_grid(band.f_min, band.f_max, 40_000);
    let spectra = response_spectra(&hiirs_car(), &RoadSpectrum::new(road).unwrap(), &grid).unwrap();
    for (k, (g, s1)) in spectra.chamber_pressure.iter().zip(&sigma).enumerate() {
        let var: f64 = (1..grid.len())
            .map(|j| 0.5 * (g[j] + g[j - 1]) * (grid[j] - grid[j - 1]))
            .sum();
        assert!((var.sqrt() / s1 - 1.0).abs() < 1e-3, "chamber {k}");
    }

    let ts = HalfCar::new(
        VehicleParams::default(),
        Suspension::Traditional(TraditionalParams::default()),
    )
    .unwrap();
    let t = Evaluator::new(road, band, 1e-6)
        .unwrap()
        .evaluate(&ts)
        .unwrap();
    assert_eq!(t.pressure_margin, f64::MAX);
    assert_eq!(t.chamber_pressure_rms, [0.0; 4]);
}
