//! One FMU instance's simulation, free of the C API: parameters as a [`Config`] checked by
//! its own validation, the inputs, the state of the nonlinear model of hiirs-sim and the
//! communication step, integrated by hiirs-sim's integrator with the settings `hiirs simulate`
//! uses.
//!
//! Between two communication points each input `u` is extrapolated from the point `t`:
//! `u(τ) = u + u̇ (τ − t)`, with `u̇` the derivative the host set
//! (`fmi2SetRealInputDerivatives`, `canInterpolateInputs`); a position whose derivative the
//! host did not set moves with the velocity input instead (so a host that sends positions and
//! velocities alone gets a consistent first-order hold), a velocity without one is held.
//!
//! How the host's motions enter the model of hiirs-sim without a change to it:
//! * **struts**: the model's mechanical states are overwritten, at every evaluation, with the
//!   wheel displacement and velocity that give each strut the host's compression (the
//!   geometry `g_j·y` of docs/model.md §1 with the body at rest); the mechanical derivatives
//!   are zeroed. The hydraulics read the struts' strokes only.
//! * **half-car**: the model is built on a flat road and the host's road is added where the road
//!   enters the equations, the tire force `k_t(y_w − ξ) + c_t(ẏ_w − ξ̇)` (Eq. 22, linear in
//!   `ξ`, `ξ̇`): `+(k_t ξ + c_t ξ̇)/m_w` on each wheel's acceleration, `−(k_t ξ + c_t ξ̇)` on
//!   the tire load. A lateral acceleration (`lateral_acceleration`) acts through hiirs-sim's
//!   own cornering model (`hiirs_sim::LateralLoad`: the roll moment, gravity on the rolled
//!   body and the geometric load transfer, docs/model.md §11), held over each communication
//!   step; the car corners, gravity's roll moment included, from the first step at which the
//!   input is not zero (before it, the road model of the paper, without gravity's term).

use hiirs_config::{Config, ConfigError};
use hiirs_model::Suspension;
use hiirs_sim::integrate::{integrate_on, Continuation, Ode, Settings, Stats};
use hiirs_sim::model::{Aux, HIIRS_STATES, MECHANICAL_STATES};
use hiirs_sim::simulate::EXPLICIT_STEP_FLOOR;
use hiirs_sim::{Excitation, System};
use hiirs_spectra::synthesis::{RoadInput, Tracks};

use crate::variables::{Causality, Input, Model, Output, Role, Variable};

/// Number of inputs (the half-car has no load input, the struts no lateral acceleration;
/// their slots stay unused).
pub const INPUTS: usize = 6;

/// Largest number of states (one motor per side).
const MAX_STATES: usize = HIIRS_STATES + 5;

/// One instance's model and values.
#[derive(Debug, Clone)]
pub struct Slave {
    model: Model,
    config: Config,
    inputs: [f64; INPUTS],
    /// The inputs' derivatives, where the host set them.
    slopes: [Option<f64>; INPUTS],
    /// The host's relative tolerance (`fmi2SetupExperiment`), if it gave one.
    tolerance: Option<f64>,
    time: f64,
    /// The communication point the inputs hold at (they are extrapolated from it).
    inputs_time: f64,
    running: Option<Running>,
}

/// The model once initialised.
#[derive(Clone)]
struct Running {
    system: System,
    /// The load the system was built with (struts).
    load: f64,
    state: Vec<f64>,
    settings: Settings,
    /// The integrator's run carried from one communication point to the next (its next step,
    /// error-controller memory, stability watch and Jacobian groups), so that a step costs
    /// what its length needs rather than a fresh start. Fresh at each initialisation (a reset
    /// drops the whole `Running`); parameters cannot change while the model runs.
    continuation: Continuation,
    /// The integrator's work since the initialisation.
    work: Stats,
}

impl std::fmt::Debug for Running {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Running")
            .field("system", &self.system)
            .field("load", &self.load)
            .field("state", &self.state)
            .field("settings", &self.settings)
            .field("work", &self.work)
            .finish_non_exhaustive()
    }
}

/// The host's motions over one step, as the model reads them.
#[derive(Debug, Clone, Copy)]
struct Drive {
    model: Model,
    t0: f64,
    position: [f64; 2],
    position_rate: [f64; 2],
    velocity: [f64; 2],
    velocity_rate: [f64; 2],
    /// Tire stiffness, damping and `1/m_w` of each side (half-car).
    tire: [[f64; 3]; 2],
}

impl Drive {
    /// Position and velocity of both sides at `t`.
    fn at(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let dt = t - self.t0;
        let mut p = [0.0; 2];
        let mut v = [0.0; 2];
        for j in 0..2 {
            p[j] = self.position[j] + self.position_rate[j] * dt;
            v[j] = self.velocity[j] + self.velocity_rate[j] * dt;
        }
        (p, v)
    }

    /// The struts' model state: `y` with the wheels at the strokes, the body at rest.
    fn strut_state(&self, t: f64, y: &[f64], z: &mut [f64]) {
        let (p, v) = self.at(t);
        z.copy_from_slice(y);
        z[..MECHANICAL_STATES].copy_from_slice(&[p[0], p[1], 0.0, 0.0, v[0], v[1], 0.0, 0.0]);
    }

    /// The tire forces of the road at `t` beyond those of the flat road, N (upwards on the
    /// wheels).
    fn road_forces(&self, t: f64) -> [f64; 2] {
        let (p, v) = self.at(t);
        [0, 1].map(|j| self.tire[j][0] * p[j] + self.tire[j][1] * v[j])
    }
}

/// The system driven by the host's motions.
struct Driven<'a> {
    system: &'a System,
    drive: Drive,
}

impl Ode for Driven<'_> {
    fn dim(&self) -> usize {
        self.system.dim()
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        match self.drive.model {
            Model::Struts => {
                let mut z = [0.0; MAX_STATES];
                let z = &mut z[..y.len()];
                self.drive.strut_state(t, y, z);
                self.system.rhs(t, z, dy);
                dy[..MECHANICAL_STATES].fill(0.0);
            }
            Model::HalfCar => {
                self.system.rhs(t, y, dy);
                let f = self.drive.road_forces(t);
                for j in 0..2 {
                    dy[4 + j] += f[j] * self.drive.tire[j][2];
                }
            }
        }
    }

    fn jacobian_pattern(&self) -> Option<Vec<Vec<usize>>> {
        self.system.jacobian_pattern()
    }
}

/// The relative-tolerance range hiirs-sim accepts (`simulation.relative_tolerance`).
const TOLERANCE_RANGE: (f64, f64) = (1e-10, 1e-1);

impl Slave {
    /// An instance of `model` with the parameters of `config` and the inputs at their starts.
    pub fn new(model: Model, config: Config) -> Self {
        let mut inputs = [0.0; INPUTS];
        inputs[Input::LoadResistance.index()] = config.hiirs.external_resistance;
        Slave {
            model,
            config,
            inputs,
            slopes: [None; INPUTS],
            tolerance: None,
            time: 0.0,
            inputs_time: 0.0,
            running: None,
        }
    }

    /// The model.
    pub fn model(&self) -> Model {
        self.model
    }

    /// The current parameters.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// The communication time reached, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Whether the model is initialised (built and at its initial state).
    pub fn is_running(&self) -> bool {
        self.running.is_some()
    }

    /// Start time and the host's relative tolerance (`fmi2SetupExperiment`).
    pub fn setup(&mut self, start: f64, tolerance: Option<f64>) -> Result<(), String> {
        if !start.is_finite() {
            return Err(format!(
                "start time {} is not a finite number of seconds",
                hiirs_config::echo_number(start)
            ));
        }
        if let Some(tol) = tolerance {
            let (lo, hi) = TOLERANCE_RANGE;
            if !(lo..=hi).contains(&tol) {
                return Err(format!(
                    "tolerance {}: expected a relative tolerance in [{lo:e}, {hi}] \
                     (it takes the place of simulation.relative_tolerance)",
                    hiirs_config::echo_number(tol)
                ));
            }
        }
        self.time = start;
        self.inputs_time = start;
        self.tolerance = tolerance;
        Ok(())
    }

    /// Sets a parameter or an input. A parameter is checked by the configuration's
    /// validation at once when the error is its own (a cross-key condition waits for
    /// [`Slave::initialize`], so that keys can be set in any order).
    pub fn set(&mut self, var: &Variable, value: f64) -> Result<(), String> {
        match var.role {
            Role::Key(spec) => {
                if self.running.is_some() {
                    return Err(format!(
                        "{} is a fixed parameter: set it before the initialisation ends",
                        var.name
                    ));
                }
                let mut probe = self.config.clone();
                probe
                    .set_value(spec.key, value)
                    .map_err(|e| e.to_string())?;
                match probe.validate() {
                    Err(ConfigError::InvalidValue { key, .. }) if key == spec.key => {
                        return Err(probe.validate().unwrap_err().to_string());
                    }
                    _ => {}
                }
                self.config = probe;
                Ok(())
            }
            Role::Input(which) => {
                if !value.is_finite() {
                    return Err(format!(
                        "input {} = {}: expected a finite number",
                        var.name,
                        hiirs_config::echo_number(value)
                    ));
                }
                if which == Input::LoadResistance && value <= 0.0 {
                    return Err(format!(
                        "input {} = {}: expected a load resistance > 0 Ω",
                        var.name,
                        hiirs_config::echo_number(value)
                    ));
                }
                self.inputs[which.index()] = value;
                self.slopes[which.index()] = None;
                self.inputs_time = self.time;
                Ok(())
            }
            Role::Output(_) => Err(format!("{} is an output: it cannot be set", var.name)),
        }
    }

    /// Sets the first derivative of an input (`fmi2SetRealInputDerivatives`).
    pub fn set_derivative(&mut self, var: &Variable, value: f64) -> Result<(), String> {
        match var.role {
            Role::Input(which) if value.is_finite() => {
                self.slopes[which.index()] = Some(value);
                self.inputs_time = self.time;
                Ok(())
            }
            Role::Input(_) => Err(format!(
                "derivative of input {} = {}: expected a finite number",
                var.name,
                hiirs_config::echo_number(value)
            )),
            _ => Err(format!(
                "{} is not an input: it has no input derivative",
                var.name
            )),
        }
    }

    /// Builds the model from the parameters (all validated) at the static equilibrium
    /// (`fmi2ExitInitializationMode`).
    pub fn initialize(&mut self) -> Result<(), String> {
        self.config.validate().map_err(|e| e.to_string())?;
        let load = self.load();
        let system = self.build(load)?;
        let mut nonlinear = self.config.simulation;
        if let Some(tol) = self.tolerance {
            nonlinear.relative_tolerance = tol;
        }
        let rtol = nonlinear.relative_tolerance;
        let h_max = 1.0 / nonlinear.output_rate;
        // As `hiirs simulate` integrates (hiirs_sim::simulate::integrate_system).
        let settings = Settings {
            rtol,
            atol: system.scales().iter().map(|s| s * rtol).collect(),
            h0: 1e-4,
            h_max,
            h_min: h_max * 1e-9,
            explicit_step_floor: EXPLICIT_STEP_FLOOR,
        };
        let state = system.equilibrium();
        self.running = Some(Running {
            system,
            load,
            state,
            settings,
            continuation: Continuation::default(),
            work: Stats::default(),
        });
        Ok(())
    }

    /// The generator's load: the input (struts) or the parameter (half-car), Ω.
    fn load(&self) -> f64 {
        match self.model {
            Model::Struts => self.inputs[Input::LoadResistance.index()],
            Model::HalfCar => self.config.hiirs.external_resistance,
        }
    }

    /// The model of hiirs-sim for these parameters and `load` (a flat road under the
    /// half-car: the host's road is added by [`Driven`]).
    fn build(&self, load: f64) -> Result<System, String> {
        let mut hiirs = self.config.hiirs;
        hiirs.external_resistance = load;
        let flat = Excitation::Road(RoadInput::Harmonic {
            frequency: 1.0,
            amplitude: 0.0,
            tracks: Tracks::InPhase,
        });
        System::new(
            &self.config.vehicle,
            &Suspension::Hiirs(hiirs),
            &self.config.simulation,
            flat,
        )
        .map_err(|e| match (self.model, e.to_string()) {
            (Model::Struts, text) if text.contains("external_resistance") => {
                format!("input load_resistance = {load}: {text}")
            }
            (_, text) => text,
        })
    }

    /// The host's motions from the communication point the inputs hold at, with the tires
    /// of the car.
    fn drive(&self) -> Drive {
        let (u, s) = (&self.inputs, &self.slopes);
        let v = &self.config.vehicle;
        let tire = |side: &hiirs_model::SideParams| {
            [
                side.tire_stiffness,
                side.tire_damping,
                1.0 / side.unsprung_mass,
            ]
        };
        Drive {
            model: self.model,
            t0: self.inputs_time,
            position: [u[0], u[1]],
            position_rate: [s[0].unwrap_or(u[2]), s[1].unwrap_or(u[3])],
            velocity: [u[2], u[3]],
            velocity_rate: [s[2].unwrap_or(0.0), s[3].unwrap_or(0.0)],
            tire: [tire(&v.left), tire(&v.right)],
        }
    }

    /// Integrates from the communication point `t` over `h` (`fmi2DoStep`).
    pub fn step(&mut self, t: f64, h: f64) -> Result<(), String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "communication step {h}: expected a finite step > 0 s"
            ));
        }
        let tol = 1e-9 * self.time.abs().max(h).max(1.0);
        if !t.is_finite() || (t - self.time).abs() > tol {
            return Err(format!(
                "communication point {t} s: the instance is at {} s",
                self.time
            ));
        }
        // The host's time from here on, so that rounding does not pile up over many steps.
        self.time = t;
        self.inputs_time = t;
        let load = self.load();
        let drive = self.drive();
        let rebuilt = match &self.running {
            Some(r) if r.load != load => Some(self.build(load)?),
            Some(_) => None,
            None => return Err("the model is not initialised".into()),
        };
        let lateral = self.inputs[Input::LateralAcceleration.index()];
        let running = self.running.as_mut().expect("checked");
        if let Some(system) = rebuilt {
            // A lower load raises the circuit's conductance 1/(R + R_in) and with it the
            // motor's electrical damping, which can make the motor's mode faster than the
            // stable step the run carries: estimate it afresh. A higher load only slows that
            // mode, so the carried estimate stays safe (the watch re-estimates as it goes).
            if load < running.load {
                running.continuation.system_changed();
            }
            running.system = system;
            running.load = load;
        }
        if self.model == Model::HalfCar && (lateral != 0.0 || running.system.lateral().is_some()) {
            // Switching the cornering model on adds terms to the equations (the roll moment,
            // gravity on the rolled body, the load transfer): estimate the stable step afresh
            // once. A new held value afterwards changes forces, not the modes' speeds.
            if running.system.lateral().is_none() {
                running.continuation.system_changed();
            }
            running
                .system
                .set_lateral_acceleration(&self.config.vehicle, lateral);
        }
        // The road and the struts' motions are forcing: they leave the system's modes alone.
        let ode = Driven {
            system: &running.system,
            drive,
        };
        let mut settings = running.settings.clone();
        settings.h0 = settings.h0.min(h);
        let (t0, t1) = (self.time, self.time + h);
        let attempt = |c: &mut Continuation| {
            integrate_on(&ode, t0, &running.state, t1, &settings, None, |_| {}, c)
        };
        // A carried run that fails on this step (a BDF piece that will not start where the
        // explicit method proved stiff) is tried once more from a fresh start, as if the
        // integrator had not been carried: the failure is the model's only if that fails too.
        let outcome = match attempt(&mut running.continuation) {
            Ok(outcome) => outcome,
            Err(_) => {
                let mut fresh = Continuation::default();
                let outcome = attempt(&mut fresh);
                running.continuation = fresh;
                outcome.map_err(|e| format!("step from {t0} s over {h} s: {e}"))?
            }
        };
        running.work += &outcome.stats;
        if running.continuation.is_implicit() {
            // A carried run that went over to the BDF would restart the BDF at every later
            // point (a Jacobian and a factorisation per communication step, however short)
            // and never come back to the explicit method; the next step starts afresh instead,
            // on the explicit method, which goes over to the BDF again only if still stiff.
            running.continuation = Continuation::default();
        }
        running.state = outcome.y;
        self.time += h;
        Ok(())
    }

    /// The integrator's work since the initialisation (zero before it).
    pub fn work(&self) -> Stats {
        self.running
            .as_ref()
            .map_or_else(Stats::default, |r| r.work)
    }

    /// The value of a variable: a parameter, an input, or an output of the current state
    /// (which needs the model initialised: [`Slave::initialize`]).
    pub fn get(&self, var: &Variable) -> Result<f64, String> {
        match var.role {
            Role::Key(spec) => Ok((spec.get)(&self.config)),
            Role::Input(which) => Ok(self.inputs[which.index()]),
            Role::Output(which) => {
                let running = self.running.as_ref().ok_or_else(|| {
                    format!(
                        "output {} is computed once the initialisation ends",
                        var.name
                    )
                })?;
                Ok(self.observe(running, which))
            }
        }
    }

    /// The outputs of every variable of the model, in its order (parameters and inputs too).
    pub fn values(&self) -> Result<Vec<f64>, String> {
        self.model.variables().iter().map(|v| self.get(v)).collect()
    }

    fn observe(&self, running: &Running, which: Output) -> f64 {
        let drive = self.drive();
        let t = self.time;
        let y = &running.state;
        let system = &running.system;
        let (aux, road) = match self.model {
            Model::Struts => {
                let mut z = vec![0.0; y.len()];
                drive.strut_state(t, y, &mut z);
                (system.aux(t, &z), [0.0; 2])
            }
            Model::HalfCar => (system.aux(t, y), drive.road_forces(t)),
        };
        let pressure = system.system_pressure().unwrap_or(0.0);
        observed(&aux, y, road, pressure, which)
    }

    /// The instance's causality check for a set at this stage: parameters only before the
    /// model runs.
    pub fn settable(&self, var: &Variable) -> bool {
        match var.causality {
            Causality::Parameter => self.running.is_none(),
            Causality::Input => true,
            Causality::Output => false,
        }
    }
}

/// An output read off the model's derived quantities (`road`: the road's extra tire forces).
fn observed(a: &Aux, y: &[f64], road: [f64; 2], pressure: f64, which: Output) -> f64 {
    match which {
        Output::StrutForce(j) => a.strut_force[j],
        Output::Compression(j) => a.compression[j],
        Output::ChamberPressure(k) => a.chamber_pressure[k] + pressure,
        Output::ManifoldPressure(k) => a.manifold_pressure[k] + pressure,
        Output::MotorSpeed => a.motor_speed,
        Output::Current => a.current,
        Output::HarvestedPower => a.harvested_power,
        Output::Bounce => y[2],
        Output::Roll => y[3],
        Output::BounceVelocity => y[6],
        Output::RollVelocity => y[7],
        Output::BounceAcceleration => a.acceleration[2],
        Output::RollAcceleration => a.acceleration[3],
        Output::Wheel(j) => y[j],
        Output::WheelVelocity(j) => y[4 + j],
        Output::TireLoad(j) => a.tire_load[j] - road[j],
    }
}

#[cfg(test)]
mod tests;
