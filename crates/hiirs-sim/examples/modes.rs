//! The modes of the time-domain HIIRS model linearised at rest and at instants of the 60 s
//! class C road (seed 2023): what sets the integrator's steps (docs/nonlinear.md, Speed).
//! `cargo run --release -p hiirs-sim --example modes -- [time, s ...]` (default 10 20 30 40).
//!
//! For each state: the oscillatory modes above 2 Hz (natural frequency, damping ratio) and the
//! fastest real one, from the eigenvalues of the grouped finite-difference Jacobian.

use hiirs_model::{HiirsParams, Suspension, VehicleParams};
use hiirs_sim::integrate::{integrate, Ode, Settings};
use hiirs_sim::jacobian::GroupedJacobian;
use hiirs_sim::simulate::setup;
use hiirs_sim::{InputSpec, Scenario, System};

fn modes(system: &System, t: f64, y: &[f64]) -> Vec<(f64, f64)> {
    let n = system.dim();
    let mut f0 = vec![0.0; n];
    system.rhs(t, y, &mut f0);
    let pattern = system
        .jacobian_pattern()
        .expect("the model declares its pattern");
    let mut jacobian = vec![0.0; n * n];
    GroupedJacobian::new(&pattern, system.scales()).compute(system, t, y, &f0, &mut jacobian);
    let eigenvalues = nalgebra::DMatrix::from_row_slice(n, n, &jacobian).complex_eigenvalues();
    let mut out: Vec<(f64, f64)> = eigenvalues
        .iter()
        .filter(|e| e.im >= 0.0 && e.norm() > 2.0 * std::f64::consts::TAU)
        .map(|e| (e.norm() / std::f64::consts::TAU, -e.re / e.norm()))
        .collect();
    out.sort_by(|a, b| b.0.total_cmp(&a.0));
    out
}

fn print(label: &str, modes: &[(f64, f64)]) {
    let list: Vec<String> = modes
        .iter()
        .map(|(f, zeta)| format!("{f:.1} Hz ζ {zeta:.3}"))
        .collect();
    println!("{label}: {}", list.join(", "));
}

fn main() {
    let mut times: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    if times.is_empty() {
        times = vec![10.0, 20.0, 30.0, 40.0];
    }
    let mut scenario = Scenario::new(
        VehicleParams::default(),
        Suspension::Hiirs(HiirsParams::default()),
        InputSpec::Road,
    );
    scenario.seed = 2023;
    let setup = setup(&scenario).expect("the default scenario is valid");
    let system = &setup.system;
    let y0 = system.equilibrium();
    print("at rest", &modes(system, setup.t0, &y0));
    let rtol = scenario.nonlinear.relative_tolerance;
    let settings = Settings {
        rtol,
        atol: system.scales().iter().map(|s| s * rtol).collect(),
        h0: 1e-4,
        h_max: setup.dt,
        h_min: setup.dt * 1e-9,
        explicit_step_floor: hiirs_sim::simulate::EXPLICIT_STEP_FLOOR,
    };
    let end = times.iter().copied().fold(0.0, f64::max);
    let mut pending = times.clone();
    let mut y = vec![0.0; system.dim()];
    integrate(system, setup.t0, &y0, end, &settings, None, |step| {
        while let Some(&t) = pending.first().filter(|&&t| t <= step.t) {
            step.interpolate(t, &mut y);
            print(&format!("t = {t} s"), &modes(system, t, &y));
            pending.remove(0);
        }
    })
    .expect("the road run integrates");
}
