//! diffsol (BDF, TR-BDF2 and ESDIRK34) driven directly on the HIIRS and TS road problems
//! (class C, 36 km/h, seed 2023) beside `hiirs_sim::simulate` (`own`: its explicit method
//! and, where that proves stiff, diffsol's BDF through hiirs-sim's adapter, with steps of at
//! most the output interval): work counters, wall time, the indices and the energy residual,
//! each run's error measured against `simulate` at a tight tolerance (`docs/nonlinear.md`,
//! section diffsol).
//!
//! ```sh
//! cargo run --release --manifest-path bench/diffsol-compare/Cargo.toml -- \
//!     [hiirs|ts|both] [duration=20] [warmup=6] [seed=2023] [reference=1e-7] \
//!     [own=1e-3,1e-4,1e-5] [bdf=1e-4,1e-5,1e-6] [trbdf2=1e-4,1e-5] [esdirk34=1e-4,1e-5]
//! ```
//!
//! Every diffsol run uses dense nalgebra matrices and LU, and a finite-difference Jacobian
//! column by column (`n + 1` right-hand sides per Jacobian): diffsol's NaN-propagating
//! sparsity detection is defeated by the model's valve branches, so no colouring.

use std::cell::{Cell, RefCell};
use std::time::Instant;

use diffsol::{
    NalgebraLU, NalgebraMat, OdeBuilder, OdeEquations, OdeSolverMethod, OdeSolverStopReason, Op,
    Vector,
};
use hiirs_model::{HiirsParams, Suspension, TraditionalParams, VehicleParams};
use hiirs_sim::integrate::Ode;
use hiirs_sim::model::Aux;
use hiirs_sim::{indices_of, setup, simulate, InputSpec, Record, Scenario, Setup, SimIndices};

type M = NalgebraMat<f64>;
type LS = NalgebraLU<f64>;

/// The integrators compared.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Method {
    Own,
    Bdf,
    TrBdf2,
    Esdirk34,
}

impl Method {
    fn name(self) -> &'static str {
        match self {
            Method::Own => "hiirs-sim (BDF)",
            Method::Bdf => "diffsol BDF",
            Method::TrBdf2 => "diffsol TR-BDF2",
            Method::Esdirk34 => "diffsol ESDIRK34",
        }
    }
}

/// One run's work and results.
struct Run {
    method: Method,
    rtol: f64,
    steps: usize,
    rejected: usize,
    rhs: usize,
    jacobians: usize,
    lu: usize,
    wall: f64,
    cpu: f64,
    indices: SimIndices,
    energy: f64,
    record: Record,
}

/// CPU time of this process (user + system), s, from `/proc/self/stat` (Linux; 0 elsewhere).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // After the command name (in parentheses) come the state (field 3), …, utime (14) and
    // stime (15), in clock ticks (100 per second).
    let rest = stat.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

fn scenario(kind: &str, seed: u64, duration: f64, warmup: f64, rtol: f64) -> Scenario {
    let suspension = match kind {
        "ts" => Suspension::Traditional(TraditionalParams::default()),
        _ => Suspension::Hiirs(HiirsParams::default()),
    };
    let mut s = Scenario::new(VehicleParams::default(), suspension, InputSpec::Road);
    s.seed = seed;
    s.duration = duration;
    s.nonlinear.warmup = warmup;
    s.nonlinear.relative_tolerance = rtol;
    s
}

fn own(s: &Scenario) -> Run {
    let (start, cpu0) = (Instant::now(), cpu_seconds());
    let r = simulate(s, None).expect("hiirs-sim integrator");
    let wall = start.elapsed().as_secs_f64();
    let cpu = cpu_seconds() - cpu0;
    Run {
        method: Method::Own,
        rtol: s.nonlinear.relative_tolerance,
        steps: r.stats.steps,
        rejected: r.stats.rejected,
        rhs: r.stats.rhs_evaluations,
        jacobians: r.stats.jacobians,
        lu: r.stats.factorisations,
        wall,
        cpu,
        indices: r.indices,
        energy: r.energy.relative_residual,
        record: r.record,
    }
}

/// The finite-difference Jacobian–vector product `(f(x + δv) − f(x))/δ`, with `f(x)` cached
/// for the columns of one Jacobian and `δ` as hiirs-sim's adapter's (`1e-7 max(|x_j|, scale_j)`
/// for a unit vector `e_j`).
struct FdJacobian<'a> {
    system: &'a hiirs_sim::System,
    scales: Vec<f64>,
    rhs_count: &'a Cell<usize>,
    cache: RefCell<(f64, Vec<f64>, Vec<f64>, bool)>,
    xp: RefCell<(Vec<f64>, Vec<f64>)>,
}

impl FdJacobian<'_> {
    fn apply(&self, x: &[f64], t: f64, v: &[f64], y: &mut [f64]) {
        let mut c = self.cache.borrow_mut();
        let (ct, cx, cf, valid) = &mut *c;
        if !(*valid && *ct == t && cx.as_slice() == x) {
            self.system.rhs(t, x, cf);
            self.rhs_count.set(self.rhs_count.get() + 1);
            cx.copy_from_slice(x);
            *ct = t;
            *valid = true;
        }
        let (mut size, mut norm) = (0.0f64, 0.0f64);
        for j in 0..x.len() {
            if v[j] != 0.0 {
                size += x[j].abs().max(self.scales[j]).powi(2);
                norm += v[j] * v[j];
            }
        }
        if norm == 0.0 {
            y.iter_mut().for_each(|yi| *yi = 0.0);
            return;
        }
        let delta = 1e-7 * (size / norm).sqrt().max(1e-12);
        let mut w = self.xp.borrow_mut();
        let (xp, fp) = &mut *w;
        for j in 0..x.len() {
            xp[j] = x[j] + delta * v[j];
        }
        self.system.rhs(t, xp, fp);
        self.rhs_count.set(self.rhs_count.get() + 1);
        for i in 0..y.len() {
            y[i] = (fp[i] - cf[i]) / delta;
        }
    }
}

fn diffsol_run(s: &Scenario, method: Method) -> Result<Run, String> {
    // Timed like the own run: road synthesis, integration, records and indices.
    let (start, cpu0) = (Instant::now(), cpu_seconds());
    let Setup {
        system,
        t0,
        dt,
        warm_steps,
        samples,
        ..
    } = setup(s).map_err(|e| e.to_string())?;
    let n = system.dim();
    let rtol = s.nonlinear.relative_tolerance;
    let scales = system.scales();
    let atol: Vec<f64> = scales.iter().map(|x| x * rtol).collect();
    let y0 = system.equilibrium();
    let rhs_count = Cell::new(0usize);
    let fd = FdJacobian {
        system: &system,
        scales: scales.clone(),
        rhs_count: &rhs_count,
        cache: RefCell::new((f64::NAN, vec![0.0; n], vec![0.0; n], false)),
        xp: RefCell::new((vec![0.0; n], vec![0.0; n])),
    };
    let aux = RefCell::new((Aux::default(), vec![0.0; n]));
    let mut problem = OdeBuilder::<M>::new()
        .t0(t0)
        .h0(1e-4)
        .rtol(rtol)
        .atol(atol)
        .use_coloring(false)
        .integrate_out(true)
        .rhs_implicit(
            |x, _p, t, y| {
                system.rhs(t, x, y);
                rhs_count.set(rhs_count.get() + 1);
            },
            |x, _p, t, v, y| fd.apply(x, t, v, y),
        )
        .init(|_p, _t, y| y.copy_from_slice(&y0), n)
        .out_implicit(
            // The powers (road input, dissipated, harvested), integrated by the solver.
            |x, _p, t, y| {
                let mut a = aux.borrow_mut();
                let (aux, dy) = &mut *a;
                system.eval(t, x, dy, Some(aux));
                y[0] = aux.input_power;
                y[1] = aux.dissipated_power;
                y[2] = aux.harvested_power;
            },
            |_x, _p, _t, _v, y| y.iter_mut().for_each(|yi| *yi = 0.0),
            3,
        )
        .turn_off_output_error_control()
        .build()
        .map_err(|e| e.to_string())?;
    problem.ode_options.max_number_timesteps = usize::MAX;
    problem.ode_options.min_timestep = dt * 1e-9;
    let total = warm_steps + samples;
    let t_end = t0 + total as f64 * dt;
    let mut record = Record::default();
    // Steps the solver to `t_end`, recording the outputs from its own interpolation; gives
    // its statistics, the integrated powers and the final state.
    macro_rules! drive {
        ($solver:expr) => {{
            let mut solver = $solver.map_err(|e| e.to_string())?;
            solver.set_stop_time(t_end).map_err(|e| e.to_string())?;
            let mut next = warm_steps;
            if next == 0 {
                record.push(&system, t0, &y0);
                next = 1;
            }
            loop {
                let reason = solver.step().map_err(|e| e.to_string())?;
                let t = solver.state().t;
                while next < total {
                    let tau = t0 + next as f64 * dt;
                    if tau > t + 1e-9 * dt {
                        break;
                    }
                    let y = solver.interpolate(tau).map_err(|e| e.to_string())?;
                    record.push(&system, tau, &y.clone_as_vec());
                    next += 1;
                }
                if matches!(reason, OdeSolverStopReason::TstopReached) {
                    break;
                }
            }
            let state = solver.state();
            (
                solver.get_statistics().clone(),
                state.g.clone_as_vec(),
                state.y.clone_as_vec(),
            )
        }};
    }
    let (stats, g, y_end) = match method {
        Method::Bdf => drive!(problem.bdf::<LS>()),
        Method::TrBdf2 => drive!(problem.tr_bdf2::<LS>()),
        Method::Esdirk34 => drive!(problem.esdirk34::<LS>()),
        Method::Own => unreachable!(),
    };
    let stored = system.aux(t_end, &y_end).stored_energy - system.aux(t0, &y0).stored_energy;
    let residual = g[0] - g[1] - g[2] - stored;
    let indices = indices_of(&record, 1.0 / dt, &s.band, s.weighting);
    let wall = start.elapsed().as_secs_f64();
    let cpu = cpu_seconds() - cpu0;
    let jacobians = problem.eqn.rhs().statistics().number_of_matrix_evals;
    Ok(Run {
        method,
        rtol,
        steps: stats.number_of_steps,
        rejected: stats.number_of_error_test_failures + stats.number_of_nonlinear_solver_fails,
        rhs: rhs_count.get(),
        jacobians,
        lu: stats.number_of_linear_solver_setups,
        wall,
        cpu,
        indices,
        energy: residual / g[0],
        record,
    })
}

/// `rms(a − b) / rms(b)`.
fn relative_rms(a: &[f64], b: &[f64]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        num += (x - y) * (x - y);
        den += y * y;
    }
    (num / den.max(f64::MIN_POSITIVE)).sqrt()
}

fn rel(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        0.0
    } else {
        (a - b) / b
    }
}

fn print_header() {
    println!(
        "| solver | rtol | steps | rejected | RHS | Jacobians | LU | wall, s | CPU, s | J1 | J2 | J3 | \
         ΔJ1 | ΔJ2 | ΔJ3 | record error | energy residual |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
}

fn print_row(r: &Run, reference: &Run) {
    let i = &r.indices;
    let q = &reference.indices;
    // Trajectory error: the bounce acceleration and the left tire load of the record.
    let rec = relative_rms(
        &r.record.bounce_acceleration,
        &reference.record.bounce_acceleration,
    )
    .max(relative_rms(
        &r.record.tire_load[0],
        &reference.record.tire_load[0],
    ));
    println!(
        "| {} | {:.0e} | {} | {} | {} | {} | {} | {:.2} | {:.2} | {:.5} | {:.2} | {:.3} | {:+.1e} | {:+.1e} | {:+.1e} | {:.1e} | {:+.1e} |",
        r.method.name(),
        r.rtol,
        r.steps,
        r.rejected,
        r.rhs,
        r.jacobians,
        r.lu,
        r.wall,
        r.cpu,
        i.ride_comfort,
        i.road_holding,
        i.harvested_power,
        rel(i.ride_comfort, q.ride_comfort),
        rel(i.road_holding, q.road_holding),
        rel(i.harvested_power, q.harvested_power),
        rec,
        r.energy,
    );
}

fn tolerances(v: &str) -> Vec<f64> {
    if v.is_empty() || v == "none" {
        return Vec::new();
    }
    v.split(',')
        .map(|x| {
            x.parse()
                .unwrap_or_else(|_| fail(&format!("bad tolerance {x:?}")))
        })
        .collect()
}

fn fail(msg: &str) -> ! {
    eprintln!("diffsol-compare: {msg}");
    std::process::exit(2)
}

fn main() {
    let mut kinds = vec!["hiirs", "ts"];
    let (mut duration, mut warmup, mut seed, mut reference) = (20.0, 6.0, 2023u64, 1e-7);
    let mut lists: Vec<(Method, Vec<f64>)> = vec![
        (Method::Own, vec![1e-3, 1e-4, 1e-5]),
        (Method::Bdf, vec![1e-4, 1e-5, 1e-6]),
        (Method::TrBdf2, vec![1e-4, 1e-5]),
        (Method::Esdirk34, vec![1e-4, 1e-5]),
    ];
    for arg in std::env::args().skip(1) {
        match arg.split_once('=') {
            None if arg == "hiirs" || arg == "ts" => {
                kinds = vec![if arg == "ts" { "ts" } else { "hiirs" }]
            }
            None if arg == "both" => kinds = vec!["hiirs", "ts"],
            Some((k, v)) => {
                let num = || {
                    v.parse::<f64>()
                        .unwrap_or_else(|_| fail(&format!("bad {k}={v}")))
                };
                match k {
                    "duration" => duration = num(),
                    "warmup" => warmup = num(),
                    "seed" => seed = num() as u64,
                    "reference" => reference = num(),
                    "own" => lists[0].1 = tolerances(v),
                    "bdf" => lists[1].1 = tolerances(v),
                    "trbdf2" => lists[2].1 = tolerances(v),
                    "esdirk34" => lists[3].1 = tolerances(v),
                    _ => fail(&format!("unknown key {k}")),
                }
            }
            None => fail(&format!("unknown argument {arg}")),
        }
    }
    for kind in kinds {
        println!(
            "\n{} — class C, 36 km/h, seed {seed}, {warmup} s warm-up + {duration} s record; \
             reference: hiirs-sim at rtol {reference:.0e}\n",
            kind.to_uppercase()
        );
        let r = own(&scenario(kind, seed, duration, warmup, reference));
        print_header();
        print_row(&r, &r);
        for (method, tols) in &lists {
            for &rtol in tols {
                let s = scenario(kind, seed, duration, warmup, rtol);
                let run = if *method == Method::Own {
                    Ok(own(&s))
                } else {
                    diffsol_run(&s, *method)
                };
                match run {
                    Ok(run) => print_row(&run, &r),
                    Err(e) => println!("| {} | {rtol:.0e} | failed: {e} |", method.name()),
                }
            }
        }
    }
}
