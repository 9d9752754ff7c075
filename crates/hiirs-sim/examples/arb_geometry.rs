//! The anti-roll bar's J1-optimal design (Table 5 ranges: `c_e` in [1e3, 1e4] N·s/m, `k_a`
//! in [1e4, 5e4] N·m/rad) with the paper's Eq. 14 and with the physical bar, by a grid
//! search refined twice around the best point.
//!
//! `cargo run --release -p hiirs-sim --example arb_geometry`

use hiirs_model::{
    AntiRollBarParams, BarGeometry, HalfCar, Suspension, TraditionalParams, VehicleParams,
};
use hiirs_spectra::{Band, Evaluator, Indices, RoadParams};

fn indices(e: &Evaluator, geometry: BarGeometry, damping: f64, stiffness: f64) -> Indices {
    let bar = AntiRollBarParams {
        stiffness,
        geometry,
        ..AntiRollBarParams::default()
    };
    let car = HalfCar::new(
        VehicleParams::default(),
        Suspension::AntiRollBar(TraditionalParams { damping }, bar),
    )
    .unwrap();
    e.evaluate(&car).unwrap()
}

fn main() {
    let e = Evaluator::new(RoadParams::default(), Band::default(), 1e-5).unwrap();
    for geometry in [BarGeometry::Paper, BarGeometry::Physical] {
        let (mut c_lo, mut c_hi, mut k_lo, mut k_hi) = (1e3f64, 1e4f64, 1e4f64, 5e4f64);
        let mut best = (f64::INFINITY, 0.0, 0.0);
        for _ in 0..3 {
            for i in 0..=12 {
                for j in 0..=12 {
                    let c = c_lo + (c_hi - c_lo) * i as f64 / 12.0;
                    let k = k_lo + (k_hi - k_lo) * j as f64 / 12.0;
                    let j1 = indices(&e, geometry, c, k).ride_comfort;
                    if j1 < best.0 {
                        best = (j1, c, k);
                    }
                }
            }
            let (dc, dk) = ((c_hi - c_lo) / 6.0, (k_hi - k_lo) / 6.0);
            c_lo = (best.1 - dc).max(1e3);
            c_hi = (best.1 + dc).min(1e4);
            k_lo = (best.2 - dk).max(1e4);
            k_hi = (best.2 + dk).min(5e4);
        }
        let i = indices(&e, geometry, best.1, best.2);
        let d = indices(&e, geometry, 3800.0, 35e3);
        println!(
            "{}: J1-optimal c_e {:.0} N·s/m, k_a {:.0} N·m/rad: J1 {:.4}, roll {:.4}, bounce {:.4}, J2 {:.1} | at the defaults (3800, 35000): J1 {:.4}, roll {:.4}",
            geometry.name(), best.1, best.2, i.ride_comfort, i.roll_acceleration,
            i.bounce_acceleration, i.road_holding, d.ride_comfort, d.roll_acceleration
        );
    }
}
