//! The engine's indices against the independent slow reference of `reference/mod.rs`
//! (docs/model.md §1–5 written again from the text: explicit 4×4 complex solve per frequency, its
//! own transfer-matrix chain, road and weightings, dense trapezoid on a fine log grid) over
//! random HIIRS designs across the paper's Table 3 ranges, the small-bore corner among them.

mod reference;

use hiirs_model::{
    AntiRollBarParams, HalfCar, HiirsParams, Suspension, TraditionalParams, VehicleParams,
};
use hiirs_spectra::{Band, Evaluator, Indices, RoadParams};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reference::{RefIndices, Reference};

/// Log-uniform draw from [lo, hi].
fn log_uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    (lo.ln() + rng.random::<f64>() * (hi.ln() - lo.ln())).exp()
}

/// Twenty designs drawn across Table 3 (pressures, volumes, R and q_m log-uniform, the two
/// diameters uniform), seed 17; every fourth one sits in the small-bore corner D_c = 10 mm.
fn random_designs() -> Vec<HiirsParams> {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    (0..20)
        .map(|k| {
            let bore = if k % 4 == 0 {
                0.01
            } else {
                rng.random_range(0.01..0.07)
            };
            HiirsParams {
                hp_precharge_pressure: log_uniform(&mut rng, 1e5, 3e6),
                hp_precharge_volume: log_uniform(&mut rng, 1e-4, 1e-3),
                lp_precharge_pressure: log_uniform(&mut rng, 1e5, 3e6),
                lp_precharge_volume: log_uniform(&mut rng, 1e-4, 1e-3),
                external_resistance: log_uniform(&mut rng, 0.5, 300.0),
                cylinder_bore: bore,
                motor_displacement: log_uniform(&mut rng, 5e-6, 1e-4),
                pipe_diameter: rng.random_range(0.01..0.03),
                system_pressure: log_uniform(&mut rng, 1e5, 3e6),
                ..HiirsParams::default()
            }
        })
        .collect()
}

fn relative(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// Each compared quantity with its name: engine, reference.
fn pairs(e: &Indices, r: &RefIndices) -> Vec<(&'static str, f64, f64)> {
    vec![
        ("J1", e.ride_comfort, r.ride_comfort),
        ("J2", e.road_holding, r.road_holding),
        ("J2 right", e.road_holding_right, r.road_holding_right),
        ("J3", e.harvested_power, r.harvested_power),
        (
            "J3 separate",
            e.harvested_power_separate,
            r.harvested_power_separate,
        ),
        ("bounce RMS", e.bounce_acceleration, r.bounce_acceleration),
        ("roll RMS", e.roll_acceleration, r.roll_acceleration),
        ("flow RMS left", e.motor_flow_rms[0], r.motor_flow_rms[0]),
        ("flow RMS right", e.motor_flow_rms[1], r.motor_flow_rms[1]),
        (
            "strut power",
            e.strut_dissipated_power,
            r.strut_dissipated_power,
        ),
    ]
}

/// Compares one car; returns the largest relative difference.
fn compare(
    reference: &Reference,
    evaluator: &Evaluator,
    vehicle: VehicleParams,
    s: Suspension,
    tolerance: f64,
) -> f64 {
    let r = reference.indices(&vehicle, &s);
    // Trapezoid steps: the sharpest resonances (the body modes of the small-bore corner,
    // where the strut damps only tens of N·s/m) have relative half-widths γ of order 1e-3 or
    // less, and the trapezoid error on a resonance falls like exp(−2πγ/h); the reference
    // halves its step until halving changes no integral by more than 1e-7, so its own O(h²)
    // error (a third of that change) is below ~4e-8.
    assert!(
        r.self_convergence < reference::SELF_CONVERGENCE,
        "reference not converged: {r:?}"
    );
    let e = evaluator
        .evaluate(&HalfCar::new(vehicle, s).unwrap())
        .unwrap();
    let mut worst = 0.0f64;
    for (name, x, y) in pairs(&e, &r) {
        let d = relative(x, y);
        worst = worst.max(d);
        assert!(
            d <= tolerance,
            "{name}: engine {x:.10e} vs reference {y:.10e} (rel. {d:.2e}) for {s:?}"
        );
    }
    eprintln!(
        "{:?}: step {:.2e}, worst rel. difference {worst:.2e}, J1 {:.4}",
        s.kind(),
        r.step,
        r.ride_comfort
    );
    // The correlation is compared absolutely (it may be near zero).
    assert!(
        (e.motor_flow_correlation - r.motor_flow_correlation).abs() <= tolerance,
        "ρ: {} vs {}",
        e.motor_flow_correlation,
        r.motor_flow_correlation
    );
    worst
}

fn default_band() -> (f64, f64) {
    let b = Band::default();
    (b.f_min, b.f_max)
}

/// The engine, integrated tightly (1e-9), agrees with the reference to 1e-6 relative on every
/// index of 20 random Table 3 designs. Why 1e-6: both sides are converged far below it (the
/// reference to < 4e-8 by its own step-halving check, the engine's estimated error to 1e-9),
/// so a difference above 1e-6 is a difference of model, not of quadrature; the margin above
/// the observed agreement (printed) is for the engine's tabulated road coherence, which it
/// interpolates between nodes.
#[test]
fn engine_matches_the_independent_reference_on_random_table_3_designs() {
    let road = RoadParams::default();
    let reference = Reference::new(&road, default_band());
    let tight = Evaluator::new(road, Band::default(), 1e-9).unwrap();
    let mut worst = 0.0f64;
    for h in random_designs() {
        let d = compare(
            &reference,
            &tight,
            VehicleParams::default(),
            Suspension::Hiirs(h),
            1e-6,
        );
        eprintln!("  D_c {:.4}", h.cylinder_bore);
        worst = worst.max(d);
    }
    eprintln!("worst over 20 designs: {worst:.2e}");
}

/// docs/model.md §3: at the default integration tolerance every index is within 1e-4 of the
/// converged value; the converged value here is the independent reference, not the engine.
#[test]
fn default_tolerance_is_within_1e_4_of_the_reference() {
    let road = RoadParams::default();
    let reference = Reference::new(&road, default_band());
    let default = Evaluator::new(
        road,
        Band::default(),
        hiirs_spectra::evaluate::DEFAULT_TOLERANCE,
    )
    .unwrap();
    for h in random_designs().into_iter().step_by(2) {
        compare(
            &reference,
            &default,
            VehicleParams::default(),
            Suspension::Hiirs(h),
            1e-4,
        );
    }
}

/// The general (asymmetric) solve path, TS and ARB, and a fractional-order road (w = 1.2,
/// where `K_w` is not an integer-order Bessel function).
#[test]
fn engine_matches_the_reference_off_the_default_car_and_road() {
    let mut asymmetric = VehicleParams::default();
    asymmetric.left.strut_distance = 0.78;
    asymmetric.right.unsprung_mass = 112.0;
    asymmetric.left.tire_stiffness = 1.1e6;
    let designs = random_designs();
    let cars = [
        (asymmetric, Suspension::Hiirs(designs[0])),
        (asymmetric, Suspension::Hiirs(designs[3])),
        (
            VehicleParams::default(),
            Suspension::Traditional(TraditionalParams { damping: 2438.0 }),
        ),
        (
            asymmetric,
            Suspension::AntiRollBar(
                TraditionalParams { damping: 2282.3 },
                AntiRollBarParams {
                    stiffness: 47441.0,
                    mount_distance: 1.25,
                    ..AntiRollBarParams::default()
                },
            ),
        ),
    ];
    let road = RoadParams::default();
    let reference = Reference::new(&road, default_band());
    let tight = Evaluator::new(road, Band::default(), 1e-9).unwrap();
    for (v, s) in cars {
        compare(&reference, &tight, v, s, 1e-6);
    }
    let wavy = RoadParams {
        waviness: 1.2,
        roughness: hiirs_spectra::RoadClass::C.roughness(1.2),
        speed_kmh: 60.0,
        ..RoadParams::default()
    };
    let band = Band {
        f_min: 0.7,
        f_max: 50.0,
    };
    let reference = Reference::new(&wavy, (band.f_min, band.f_max));
    let tight = Evaluator::new(wavy, band, 1e-9).unwrap();
    for h in [designs[1], designs[4]] {
        compare(
            &reference,
            &tight,
            VehicleParams::default(),
            Suspension::Hiirs(h),
            1e-6,
        );
    }
}

/// The reference's own Bessel function against Abramowitz & Stegun Table 9.8 (K_0, K_1 at
/// x = 0.5, 1, 2, 5 via `e^x K_ν(x)`) and the coherence limit `S_X → S_D` as `f → 0`.
#[test]
fn reference_road_is_right() {
    // A&S Table 9.8: e^x K_0(x), e^x K_1(x).
    let table = [
        (0.5, 1.524109386, 2.731009708),
        (1.0, 1.144463080, 1.636153486),
        (2.0, 0.841568215, 1.033476847),
        (5.0, 0.547807564, 0.600273859),
    ];
    for (x, k0, k1) in table {
        let e = f64::exp(x);
        assert!(
            relative(e * reference::bessel_k(0.0, x), k0) < 1e-8,
            "K0({x})"
        );
        assert!(
            relative(e * reference::bessel_k(1.0, x), k1) < 1e-8,
            "K1({x})"
        );
    }
    let road = RoadParams::default();
    let (sd, sx) = reference::road(&road, 1e-4);
    assert!(relative(sd, sx) < 1e-3, "{sd} vs {sx}");
}

/// One level down: the engine's strut impedance and motor-flow transfer (docs/model.md §4) against
/// the reference's own Table 2 chain, at 400 frequencies across the band for every design, to
/// 1e-11 relative (both are double-precision products of eleven 2×2 matrices; the engine's is
/// fused and reordered, so they differ by rounding only: measured 4e-14; 1e-11 leaves room for
/// the cancellation in `(Q12 − T22 Q1)/T21`). Localises a disagreement of the indices to the
/// hydraulics or to the car.
#[test]
fn strut_impedance_and_motor_flow_match_the_reference_chain() {
    let mut worst = 0.0f64;
    for h in random_designs() {
        let chain = hiirs_model::HydraulicChain::new(&h).unwrap();
        for f in hiirs_spectra::spectra::log_grid(0.5, 80.0, 400) {
            let w = 2.0 * std::f64::consts::PI * f;
            let engine = chain.strut(w).unwrap();
            let (z, q) = reference::strut(&h, num_complex::Complex64::new(0.0, w));
            let dz = (engine.impedance - z).norm() / z.norm();
            let dq = (engine.motor_flow - q).norm() / q.norm();
            worst = worst.max(dz).max(dq);
            assert!(
                dz < 1e-11 && dq < 1e-11,
                "{f} Hz: z {dz:.1e}, Q {dq:.1e} for {h:?}"
            );
        }
    }
    eprintln!("worst relative difference of the strut responses: {worst:.1e}");
}
