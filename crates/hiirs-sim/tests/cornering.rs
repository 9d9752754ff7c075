//! The nonlinear model in a corner (docs/model.md §11) against hand formulas and physics: the
//! steady roll of springs (and bar) in series with the tires, the load transfer's moment
//! balance, the step's final value, linearity in the lateral acceleration, the energy
//! balance with the lateral force's work and gravity's potential.

use hiirs_model::{
    AntiRollBarParams, BarGeometry, CorneringParams, HiirsParams, Suspension, TraditionalParams,
    VehicleParams, STANDARD_GRAVITY,
};
use hiirs_sim::cornering::{roll_gradient, SETTLED_DRIFT};
use hiirs_sim::{simulate, InputSpec, Scenario, SimResult};

fn ts() -> Suspension {
    Suspension::Traditional(TraditionalParams::default())
}

fn arb(geometry: BarGeometry) -> Suspension {
    Suspension::AntiRollBar(
        TraditionalParams::default(),
        AntiRollBarParams {
            geometry,
            ..AntiRollBarParams::default()
        },
    )
}

fn cornering(suspension: Suspension, lateral_acceleration: f64) -> Scenario {
    let step = CorneringParams {
        lateral_acceleration,
        ..CorneringParams::default()
    };
    let mut s = Scenario::new(
        VehicleParams::default(),
        suspension,
        InputSpec::Cornering(step),
    );
    s.duration = step.duration;
    s
}

fn run(suspension: Suspension, lateral_acceleration: f64) -> SimResult {
    simulate(&cornering(suspension, lateral_acceleration), None).unwrap()
}

/// The roll stiffness `K_φ` of the symmetric default car's springs and tires in series, with
/// the bar (docs/model.md §11). Antisymmetric wheel travel `w` (`y_wl = −y_wr = w`) and roll
/// `θ` store `k_s (w + bθ)² + k_t w² + ½ k_a τ²` with the bar's twist `τ`: the paper's
/// `2w/l − θ`, the physical bar's `2(w + bθ)/l`. Minimising over `w` at fixed `θ`:
/// * the paper's bar: `K_φ = 2k_s b² + k_a − 2(k_s b − k_a/l)² / (k_s + k_t + 2k_a/l²)`;
/// * the physical bar: the springs stiffened to `k' = k_s + 2k_a/l²`, `K_φ = 2b² k' k_t/(k' + k_t)`;
/// * no bar (`k_a = 0`): `K_φ = Σ_j b_j² k_s k_t/(k_s + k_t)`.
fn roll_stiffness(bar: Option<&AntiRollBarParams>) -> f64 {
    let side = VehicleParams::default().left;
    let (ks, kt, b) = (
        side.spring_stiffness,
        side.tire_stiffness,
        side.strut_distance,
    );
    match bar {
        None => 2.0 * b * b * ks * kt / (ks + kt),
        Some(a) => {
            let (ka, l) = (a.stiffness, a.mount_distance);
            match a.geometry {
                BarGeometry::Paper => {
                    2.0 * ks * b * b + ka
                        - 2.0 * (ks * b - ka / l).powi(2) / (ks + kt + 2.0 * ka / (l * l))
                }
                BarGeometry::Physical => {
                    let k = ks + 2.0 * ka / (l * l);
                    2.0 * b * b * k * kt / (k + kt)
                }
            }
        }
    }
}

/// The hand formula `θ/a_y = M h / (K_φ − M g h)`, rad per m/s².
fn hand_roll_per_acceleration(bar: Option<&AntiRollBarParams>) -> f64 {
    let v = VehicleParams::default();
    let mh = v.sprung_mass * v.cg_height_above_roll_axis;
    mh / (roll_stiffness(bar) - mh * STANDARD_GRAVITY)
}

/// TS and ARB (both bar geometries): the steady roll after the ISO 7401 step equals the hand
/// formula within the integrator's tolerance; the step's final value (the record's last
/// sample) equals its steady state; the load transfer is the moments' `(M a_y (h_rc + h) +
/// M g h θ)/(b_l + b_r)` for the TS, whose forces all reach the ground through the tires.
#[test]
fn the_steady_roll_is_the_hand_formula() {
    let a_y = CorneringParams::default().lateral_acceleration;
    let cases = [
        (ts(), None),
        (arb(BarGeometry::Paper), Some(AntiRollBarParams::default())),
        (
            arb(BarGeometry::Physical),
            Some(AntiRollBarParams {
                geometry: BarGeometry::Physical,
                ..AntiRollBarParams::default()
            }),
        ),
    ];
    for (suspension, bar) in cases {
        let r = run(suspension, a_y);
        let ix = r.step_steer.unwrap().indices;
        let hand = (hand_roll_per_acceleration(bar.as_ref()) * a_y).to_degrees();
        let last = r.record.roll.last().unwrap().to_degrees();
        println!(
            "{:?} {:?}: steady {:.6}° hand {hand:.6}° last {last:.6}° {ix:?}",
            r.suspension,
            bar.map(|b| b.geometry),
            ix.steady_roll
        );
        assert!(
            (ix.steady_roll / hand - 1.0).abs() < 2e-4,
            "{ix:?} vs {hand}"
        );
        assert!(r.step_steer.unwrap().settled, "{:?}", r.step_steer);
        assert!(
            (last / ix.steady_roll - 1.0).abs() < 1e-4,
            "{last} vs {ix:?}"
        );
        assert!(ix.settling_time > 0.0 && ix.settling_time < 0.5 * r.duration);
        assert!(ix.peak_roll >= ix.steady_roll && ix.peak_roll_rate > 0.0);
        if bar.is_none() {
            let v = VehicleParams::default();
            let theta = ix.steady_roll.to_radians();
            let m = v.sprung_mass;
            let h = v.cg_height_above_roll_axis;
            let moments = (m * a_y * (v.roll_centre_height + h) + m * STANDARD_GRAVITY * h * theta)
                / (v.left.strut_distance + v.right.strut_distance);
            let transfer = r.record.load_transfer.last().unwrap();
            assert!(
                (transfer / moments - 1.0).abs() < 1e-4,
                "{transfer} vs {moments}"
            );
        }
    }
}

/// The TS is linear in the lateral acceleration: twice the step, twice the roll at every
/// sample (to the integrator's tolerance; gravity's `sin θ` departs from `θ` by `θ²/6`, below
/// 10⁻⁴ of the roll here), and the same overshoot and settling.
#[test]
fn the_ts_roll_is_linear_in_the_lateral_acceleration() {
    let one = run(ts(), 2.0);
    let two = run(ts(), 4.0);
    let peak = one.record.roll.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = one
        .record
        .roll
        .iter()
        .zip(&two.record.roll)
        .map(|(a, b)| (2.0 * a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-3 * peak, "{worst} against a peak of {peak}");
    let (a, b) = (
        one.step_steer.unwrap().indices,
        two.step_steer.unwrap().indices,
    );
    assert!(
        (b.steady_roll / a.steady_roll - 2.0).abs() < 2e-4,
        "{a:?} {b:?}"
    );
    assert!((b.overshoot - a.overshoot).abs() < 1e-3, "{a:?} {b:?}");
    assert!((b.settling_time - a.settling_time).abs() <= 2.0 * one.dt);
}

/// The work of the lateral force `∫ M h a_y θ̇ dt` goes into the dampers, the tires, the
/// springs and gravity's potential `M g h (cos θ − 1)`: the energy balance closes for every
/// suspension under the cornering input, the HIIRS with either motor layout.
#[test]
fn the_energy_balance_closes_in_a_corner() {
    let with_motors = |shared: f64| {
        let mut s = cornering(Suspension::Hiirs(HiirsParams::default()), 4.0);
        s.duration = 2.0;
        s.nonlinear.shared_motor = shared;
        s
    };
    let mut ts = cornering(ts(), 4.0);
    ts.duration = 2.0;
    let mut arb = cornering(arb(BarGeometry::Paper), 4.0);
    arb.duration = 2.0;
    for s in [ts, arb, with_motors(1.0), with_motors(0.0)] {
        let r = simulate(&s, None).unwrap();
        let e = r.energy;
        println!(
            "{:?} shared {}: {e:?}",
            r.suspension, s.nonlinear.shared_motor
        );
        // The body rolled: the lateral force did work, some of it still stored at the end.
        assert!(
            e.input > 1.0 && e.stored_change > 0.0 && e.dissipated > 0.0,
            "{e:?}"
        );
        assert!(e.relative_residual.abs() < 1e-3, "{e:?}");
    }
}

/// The roll gradient of the TS from a held step: settled, and the hand formula's at both
/// levels (the TS is linear); an absurdly short hold of a slow roll is reported unsettled,
/// never as a settled number.
#[test]
fn the_ts_roll_gradient_is_the_hand_formulas_and_an_unsettled_roll_says_so() {
    let base = cornering(ts(), 4.0);
    let step = CorneringParams::default();
    let hand = (hand_roll_per_acceleration(None) * STANDARD_GRAVITY).to_degrees();
    for level in [0.3, 0.6] {
        let g = roll_gradient(&base, &step, level).unwrap();
        println!("{g:?} hand {hand}");
        assert!(g.settled && g.drift <= SETTLED_DRIFT && g.hold == base.duration);
        assert!((g.gradient / hand - 1.0).abs() < 2e-4, "{g:?} vs {hand}");
    }
    // A car with almost no damping rings for longer than any hold.
    let mut ringing = cornering(
        Suspension::Traditional(TraditionalParams { damping: 1.0 }),
        4.0,
    );
    ringing.duration = 0.5;
    let g = roll_gradient(&ringing, &step, 0.3).unwrap();
    println!("{g:?}");
    assert!(!g.settled && g.drift > SETTLED_DRIFT, "{g:?}");
    assert_eq!(g.hold, 0.5 * 16.0);
}

/// The HIIRS holds no static roll moment across its motor (a motor at rest passes no
/// pressure difference, and the rod volumes' gas is some 500 times softer than the springs),
/// but its check valves stay shut until the pressure across them reaches the cracking
/// pressure `p_c`: each strut keeps up to about `p_c (A1 + A2)` of force after the roll has
/// stopped, a constant resisting moment `M_c`, not a stiffness. So, with either motor
/// layout, the gradient is the springs' hand formula less `M_c / (M h a_y)`: the two levels
/// give the same `M_c`, close to `2 b p_c (A1 + A2)`, and without a cracking pressure the
/// gradient is the hand formula's.
#[test]
fn the_hiirs_roll_is_the_springs_less_the_valves_cracking_band() {
    let v = VehicleParams::default();
    let h = HiirsParams::default();
    let hand = (hand_roll_per_acceleration(None) * STANDARD_GRAVITY).to_degrees();
    let mh = v.sprung_mass * v.cg_height_above_roll_axis;
    let step = CorneringParams::default();
    for shared in [1.0, 0.0] {
        let mut base = cornering(Suspension::Hiirs(h), 4.0);
        base.nonlinear.shared_motor = shared;
        let held = |level: f64| {
            let g = roll_gradient(&base, &step, level).unwrap();
            println!("shared {shared}: {g:?} hand {hand}");
            assert!(g.settled, "{g:?}");
            // The moment the valves hold: M h a_y (1 − gradient/hand).
            mh * level * STANDARD_GRAVITY * (1.0 - g.gradient / hand)
        };
        let (low, high) = (held(0.3), held(0.6));
        let band = 2.0
            * v.left.strut_distance
            * base.nonlinear.cracking_pressure
            * (h.piston_area() + h.annulus_area());
        println!("held moment {low:.1} / {high:.1} N·m, 2 b p_c (A1 + A2) = {band:.1} N·m");
        // (One motor per side: 2.4 % apart, the rod volumes' gas and a slower creep.)
        assert!((high / low - 1.0).abs() < 0.04, "{low} vs {high}");
        assert!(low > 0.8 * band && low < band, "{low} vs {band}");
        let mut free = base.clone();
        free.nonlinear.cracking_pressure = 0.0;
        let g = roll_gradient(&free, &step, 0.3).unwrap();
        println!("no cracking pressure: {g:?}");
        assert!(
            g.settled && (g.gradient / hand - 1.0).abs() < 0.01,
            "{g:?} vs {hand}"
        );
    }
}

/// A bad step is an invalid parameter naming its key (bad input, not a numerical failure),
/// and a long hold is not doubled beyond the longest record the step admits.
#[test]
fn bad_steps_name_their_key_and_holds_stay_admissible() {
    use hiirs_sim::SimError;
    let mut s = cornering(ts(), 4.0);
    s.input = InputSpec::Cornering(CorneringParams {
        settling_band: 2.0,
        ..CorneringParams::default()
    });
    match simulate(&s, None) {
        Err(SimError::InvalidParameter { name, .. }) => assert_eq!(name, "cornering.settling_band"),
        other => panic!("{other:?}"),
    }
    let mut ringing = cornering(
        Suspension::Traditional(TraditionalParams { damping: 1.0 }),
        4.0,
    );
    ringing.duration = 400.0;
    ringing.nonlinear.output_rate = 64.0;
    let g = roll_gradient(&ringing, &CorneringParams::default(), 0.3).unwrap();
    assert_eq!(g.hold, 400.0, "{g:?}");
}
