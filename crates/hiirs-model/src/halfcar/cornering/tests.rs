use std::f64::consts::PI;

use super::*;
use crate::params::{AntiRollBarParams, BarGeometry, HiirsParams, Suspension, TraditionalParams};
use crate::passive::{PassiveNetwork, PassiveStrut};
use crate::{CircuitParams, EquivalentStrut, StrutStatistics, VehicleParams};

const G: f64 = STANDARD_GRAVITY;

fn ts() -> Suspension {
    Suspension::Traditional(TraditionalParams::default())
}

fn arb(geometry: BarGeometry) -> Suspension {
    let bar = AntiRollBarParams {
        geometry,
        ..AntiRollBarParams::default()
    };
    Suspension::AntiRollBar(TraditionalParams::default(), bar)
}

/// Both accumulators pre-charged above the system pressure: empty and rigid (docs/model.md §4).
fn empty_accumulators() -> HiirsParams {
    let h = HiirsParams::default();
    HiirsParams {
        hp_precharge_pressure: 1.2 * h.system_pressure,
        lp_precharge_pressure: 1.2 * h.system_pressure,
        ..h
    }
}

fn suspensions() -> Vec<Suspension> {
    vec![
        ts(),
        arb(BarGeometry::Paper),
        arb(BarGeometry::Physical),
        Suspension::Hiirs(HiirsParams::default()),
        Suspension::Hiirs(empty_accumulators()),
    ]
}

/// Each side's spring and tire in series, `k_s k_t / (k_s + k_t)`.
fn series(k_s: f64, k_t: f64) -> f64 {
    k_s * k_t / (k_s + k_t)
}

/// `θ/a_y = M h / (K_φ − M g h)` in deg/g.
fn gradient(v: &VehicleParams, roll_stiffness: f64) -> f64 {
    let (m, h) = (v.sprung_mass, v.cg_height_above_roll_axis);
    (m * h / (roll_stiffness - m * G * h)).to_degrees() * G
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-300)
}

/// TS: the springs alone, `K_φ = Σ_j b_j² k_sj k_tj / (k_sj + k_tj)` (docs/model.md §11).
#[test]
fn ts_roll_gradient_is_the_hand_formula() {
    let v = VehicleParams::default();
    let car = HalfCar::new(v, ts()).unwrap();
    let (l, r) = (&v.left, &v.right);
    let k_phi = l.strut_distance.powi(2) * series(l.spring_stiffness, l.tire_stiffness)
        + r.strut_distance.powi(2) * series(r.spring_stiffness, r.tire_stiffness);
    let expected = gradient(&v, k_phi);
    let got = car.roll_gradient().unwrap();
    assert!(close(got, expected, 1e-12), "{got} vs {expected}");
    // The gravity term matters: without it the gradient is 4 % smaller.
    let no_gravity = (v.sprung_mass * v.cg_height_above_roll_axis / k_phi).to_degrees() * G;
    assert!(got > 1.03 * no_gravity, "{got} {no_gravity}");
}

/// ARB, the physical bar (twist `(x_l − x_r)/l_a`): in the roll mode `x_l = −x_r = x`, the
/// twist is `2x/l_a` and the bar's energy `½ k_a (2x/l_a)² = 2 k_a x²/l_a²`, that of a spring
/// `2 k_a/l_a²` added to each strut's `k_s`; each side's springs then sit in series with its
/// tire: `K_φ = 2 b² k_e k_t / (k_e + k_t)`, `k_e = k_s + 2 k_a / l_a²`.
///
/// ARB, the paper's bar (twist `(y_wl − y_wr)/l_a − θ`): in the roll coordinates
/// `y = [a, −a, 0, θ]` the energy is `k_s (a + b θ)² + k_t a² + ½ k_a (2a/l_a − θ)²`, whose
/// Hessian is `U_aa = 2k_s + 2k_t + 4k_a/l_a²`, `U_aθ = 2 k_s b − 2 k_a/l_a`,
/// `U_θθ = 2 k_s b² + k_a`; the wheels settle where `∂U/∂a = 0`, leaving
/// `K_φ = U_θθ − U_aθ²/U_aa`. The bar's `k_a` sits on `θ` with no tire in series (the printed
/// bar is partly a roll spring to the ground); the physical bar acts through the lever ratio
/// `(b_l + b_r)/l_a` squared, 1.74 here, in series with the tires.
#[test]
fn arb_roll_gradient_is_the_hand_formula_for_both_bar_geometries() {
    let v = VehicleParams::default();
    let bar = AntiRollBarParams::default();
    let (k_s, k_t, b) = (
        v.left.spring_stiffness,
        v.left.tire_stiffness,
        v.left.strut_distance,
    );
    let (k_a, l_a) = (bar.stiffness, bar.mount_distance);
    let k_e = k_s + 2.0 * k_a / (l_a * l_a);
    let physical = 2.0 * b * b * series(k_e, k_t);
    let u_aa = 2.0 * k_s + 2.0 * k_t + 4.0 * k_a / (l_a * l_a);
    let u_at = 2.0 * k_s * b - 2.0 * k_a / l_a;
    let u_tt = 2.0 * k_s * b * b + k_a;
    let paper = u_tt - u_at * u_at / u_aa;
    for (geometry, k_phi) in [
        (BarGeometry::Physical, physical),
        (BarGeometry::Paper, paper),
    ] {
        let got = HalfCar::new(v, arb(geometry))
            .unwrap()
            .roll_gradient()
            .unwrap();
        let expected = gradient(&v, k_phi);
        assert!(
            close(got, expected, 1e-12),
            "{geometry:?}: {got} vs {expected}"
        );
    }
    let ts = HalfCar::new(v, ts()).unwrap().roll_gradient().unwrap();
    assert!(gradient(&v, paper) < ts && gradient(&v, physical) < ts);
}

/// An asymmetric car (general path): the body may also heave, so the roll stiffness of the
/// two side stiffnesses `k_j` (spring and tire in series) is that of two springs `b_l + b_r`
/// apart, `(b_l + b_r)² k_l k_r / (k_l + k_r)` (which is `Σ b_j² k_j` when the sides match).
#[test]
fn asymmetric_car_roll_gradient_is_the_hand_formula() {
    let mut v = VehicleParams::default();
    v.right.strut_distance = 0.9;
    v.right.spring_stiffness = 140e3;
    let car = HalfCar::new(v, ts()).unwrap();
    assert_eq!(car.path(), SolverPath::General);
    let k_l = series(v.left.spring_stiffness, v.left.tire_stiffness);
    let k_r = series(v.right.spring_stiffness, v.right.tire_stiffness);
    let track = v.left.strut_distance + v.right.strut_distance;
    let expected = gradient(&v, track * track * k_l * k_r / (k_l + k_r));
    let got = car.roll_gradient().unwrap();
    assert!(close(got, expected, 1e-12), "{got} vs {expected}");
    steady_load_transfer_balances_the_moments(&car, 0.0);
}

/// The symmetric split (the roll moment drives only the roll sub-problem) and the general
/// 4×4 solve give the same lateral response, the steady state included.
#[test]
fn symmetric_split_equals_general_solve() {
    let v = VehicleParams::default();
    for susp in suspensions() {
        let split = HalfCar::with_path(v, susp, SolverPath::Symmetric).unwrap();
        let general = HalfCar::with_path(v, susp, SolverPath::General).unwrap();
        for f in [0.0, 1e-3, 0.5, 1.5, 4.0, 12.0] {
            let (a, b) = (
                split.lateral_response(2.0 * PI * f).unwrap(),
                general.lateral_response(2.0 * PI * f).unwrap(),
            );
            for (x, y) in a.displacement.iter().zip(&b.displacement) {
                assert!((x - y).norm() <= 1e-10 * b.roll.norm(), "{susp:?} {f}");
            }
            let load = (a.load_transfer - b.load_transfer).norm();
            assert!(load <= 1e-10 * b.load_transfer.norm(), "{susp:?} {f}");
        }
    }
}

/// The frequency response tends to the steady state as `ω → 0`: the struts' `jω z(jω)`
/// tends to their static stiffness, for springs, bars and the HIIRS's accumulators alike.
#[test]
fn lateral_response_at_low_frequency_tends_to_the_roll_gradient() {
    let v = VehicleParams::default();
    for susp in suspensions() {
        let car = HalfCar::new(v, susp).unwrap();
        let steady = car.roll_gradient().unwrap();
        let slow = car.lateral_response(2.0 * PI * 1e-4).unwrap();
        let gain = slow.roll.norm().to_degrees() * G;
        assert!(close(gain, steady, 1e-6), "{susp:?}: {gain} vs {steady}");
        assert!(slow.roll.arg().abs() < 1e-3, "{susp:?}");
    }
}

/// The HIIRS's static strut stiffness against the closed form of its chain at `ω → 0`: the
/// pressure is uniform, the piston pushes `A1 v` out, the motor passes `η_v` of what reaches
/// it (its flow after the chamber-1 line, the pipe and the high-pressure accumulator,
/// compliance `C_up`), the rod side takes `A2 v` after the low-pressure accumulator, the pipe
/// and the chamber-2 line (`C_down`): `s P (η_v C_up + C_down) = (η_v A1 − A2) v`, and the
/// force `(A1 − A2) P`, so `k = (A1 − A2)(η_v A1 − A2) / (η_v C_up + C_down)`.
#[test]
fn hiirs_static_stiffness_is_the_closed_form_of_its_chain() {
    // The slowest corner of the paper's ranges: a small motor on a small load resistance
    // (Z_M about 1e12 Pa·s/m³) across accumulators full at a low pressure.
    let slow = HiirsParams {
        external_resistance: 0.5,
        motor_displacement: 5e-6,
        system_pressure: 1e5,
        hp_precharge_pressure: 1e5,
        lp_precharge_pressure: 1e5,
        ..HiirsParams::default()
    };
    for h in [HiirsParams::default(), empty_accumulators(), slow] {
        let car = HalfCar::new(VehicleParams::default(), Suspension::Hiirs(h)).unwrap();
        let [k_b, k_r] = car.static_strut_stiffness().unwrap();
        let (a1, a2, a_p) = (h.piston_area(), h.annulus_area(), h.pipe_area());
        let beta = h.bulk_modulus;
        let gas = |p_p: f64, v_p: f64| {
            let p = h.system_pressure;
            if p_p > p {
                0.0
            } else {
                p_p * v_p / (h.polytropic_index * p * p)
            }
        };
        let pipe = a_p * h.pipe_length / beta;
        let up = a1 * h.chamber_length / beta
            + pipe
            + gas(h.hp_precharge_pressure, h.hp_precharge_volume);
        let down = a2 * h.chamber_length / beta
            + pipe
            + gas(h.lp_precharge_pressure, h.lp_precharge_volume);
        let eta = h.volumetric_efficiency;
        let expected = (a1 - a2) * (eta * a1 - a2) / (eta * up + down);
        assert!(close(k_b, expected, 1e-6), "{k_b} vs {expected}");
        assert_eq!(k_b, k_r, "the two sides' chains are independent");
    }
}

/// A modal passive network's static stiffness is its roll spring, on the roll mode only; the
/// TS damper has none.
#[test]
fn passive_roll_spring_is_the_static_stiffness_of_the_roll_mode() {
    let v = VehicleParams::default();
    let strut = PassiveStrut::modal(
        PassiveNetwork::damper(2000.0),
        PassiveNetwork::damper(3000.0),
        3e4,
    );
    let car = HalfCar::with_passive(v, strut).unwrap();
    let [k_b, k_r] = car.static_strut_stiffness().unwrap();
    assert!(k_b.abs() < 1e-6 && close(k_r, 3e4, 1e-9), "{k_b} {k_r}");
    let ts = HalfCar::new(v, ts()).unwrap();
    assert_eq!(ts.static_strut_stiffness().unwrap(), [0.0, 0.0]);
    assert!(car.roll_gradient().unwrap() < ts.roll_gradient().unwrap());
}

/// The equivalent-linear struts (docs/model.md §10) enter the steady state with their own
/// static stiffness, which the low-frequency response approaches.
#[test]
fn equivalent_struts_have_a_steady_roll() {
    let h = HiirsParams::default();
    let stats = StrutStatistics::from_modal([0.01, 0.004], [2.0, 1.0]);
    let strut = EquivalentStrut::new(&h, &CircuitParams::default(), &stats).unwrap();
    let car = HalfCar::with_equivalent(VehicleParams::default(), h, strut).unwrap();
    let steady = car.roll_gradient().unwrap();
    let slow = car.lateral_response(2.0 * PI * 1e-4).unwrap();
    assert!(close(slow.roll.norm().to_degrees() * G, steady, 1e-6));
    assert!(steady > 0.0 && steady.is_finite());
}

/// The moments about the ground at steady state (docs/model.md §11):
/// `(b_l + b_r) ΔN = M a_y (h_rc + h) + M g h θ` less what a bar carries straight to the
/// ground, `bar_moment` per unit `a_y`.
fn steady_load_transfer_balances_the_moments(car: &HalfCar, bar_moment: f64) {
    let v = car.vehicle();
    let steady = car.lateral_response(0.0).unwrap();
    let (m, h, h_rc) = (
        v.sprung_mass,
        v.cg_height_above_roll_axis,
        v.roll_centre_height,
    );
    let track = v.left.strut_distance + v.right.strut_distance;
    let expected = (m * (h_rc + h) + m * G * h * steady.roll.re - bar_moment) / track;
    let got = steady.load_transfer;
    assert!(
        close(got.re, expected, 1e-10) && got.im == 0.0,
        "{got} vs {expected}"
    );
    assert!(close(
        steady.geometric_load_transfer,
        m * h_rc / track,
        1e-15
    ));
}

/// TS, the physical bar and the HIIRS hold the whole moment on their tires. The paper's bar
/// is partly a roll spring to the ground: of a rigid rotation `e = [−b_l, b_r, 0, 1]` of the
/// car its twist `g_a` takes `g_a · e = −((b_l + b_r)/l_a + 1)`, so `eᵀ K y = eᵀ f` leaves the
/// tires `M h + M g h θ − k_a (g_a · e)(g_a · y)`: the bar carries `k_a (g_a · e)(g_a · y)` to
/// the ground (about half the moment at the defaults).
#[test]
fn steady_load_transfer_is_the_moment_balance() {
    let v = VehicleParams::default();
    for susp in [
        ts(),
        arb(BarGeometry::Physical),
        Suspension::Hiirs(HiirsParams::default()),
        Suspension::Hiirs(empty_accumulators()),
    ] {
        steady_load_transfer_balances_the_moments(&HalfCar::new(v, susp).unwrap(), 0.0);
    }
    let car = HalfCar::new(v, arb(BarGeometry::Paper)).unwrap();
    let bar = AntiRollBarParams::default();
    let (b_l, b_r) = (v.left.strut_distance, v.right.strut_distance);
    let g_a = bar.twist_vector(b_l, b_r);
    let y = car
        .lateral_response(0.0)
        .unwrap()
        .displacement
        .map(|z| z.re);
    let twist: f64 = g_a.iter().zip(&y).map(|(g, y)| g * y).sum();
    let g_e = -((b_l + b_r) / bar.mount_distance + 1.0);
    let bar_moment = bar.stiffness * g_e * twist;
    assert!(bar_moment.abs() > 10.0, "{bar_moment}");
    steady_load_transfer_balances_the_moments(&car, bar_moment);
}

/// A centre of gravity so high that its weight overturns the roll stiffness has no steady
/// roll: an input error naming the key.
#[test]
fn a_car_that_cannot_hold_its_weight_is_refused() {
    let v = VehicleParams {
        cg_height_above_roll_axis: 20.0,
        ..VehicleParams::default()
    };
    for path in [SolverPath::Symmetric, SolverPath::General] {
        let car = HalfCar::with_path(v, ts(), path).unwrap();
        let e = car.roll_gradient().unwrap_err().to_string();
        assert!(e.contains("vehicle.cg_height_above_roll_axis"), "{e}");
    }
    let car = HalfCar::new(VehicleParams::default(), ts()).unwrap();
    assert!(car.lateral_response(-1.0).is_err());
    assert!(car.lateral_response(f64::NAN).is_err());
}

/// The figures the report quotes, printed by `cargo test -- --nocapture`.
#[test]
fn roll_gradients_at_the_defaults() {
    let v = VehicleParams::default();
    for susp in suspensions() {
        let car = HalfCar::new(v, susp).unwrap();
        let g = car.roll_gradient().unwrap();
        let k = car.static_strut_stiffness().unwrap();
        println!(
            "{:?}: {g:.4} deg/g, static strut stiffness {k:?} N/m",
            susp.kind()
        );
        assert!(g > 0.0 && g < 10.0);
    }
}
