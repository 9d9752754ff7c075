//! The nonlinear time-domain half-car (docs/model.md §1 mechanics; the HIIRS hydraulics of §4
//! and §6 as a lumped network instead of the linear impedance chain).
//!
//! States (all relative to static equilibrium):
//! * `0..4` displacements `y = [y_wl, y_wr, y_b, θ]`, `4..8` their velocities;
//! * HIIRS only, per side `j` (offset `8 + 6j`): gauge pressures of chamber 1 and chamber 2
//!   (`π = p − P`), of the rectifier nodes at the far end of the two pipes, and the two pipe
//!   flows (out of the chambers);
//! * `20, 21` gauge pressures of the shared high- and low-pressure manifolds, `22, 23` the
//!   gas volumes of the HP and LP accumulators (both sides' accumulators lumped on the shared
//!   manifold: gas volume `2V_p` at pre-charge, valve resistance `R_v2/2`), `24` the rotor
//!   speed `ω` of the single motor–generator. With `simulation.shared_motor = 0` (the
//!   linear model's topology, for comparison) each side has its own circuit of these five
//!   states (`20..25` left, `25..30` right) with one accumulator of each kind.
//!
//! The hydraulic network and its equations are the `hydraulics` submodule; here: the mechanical car (masses,
//! springs, tires, the damper or the struts' forces) and the joint right-hand side of all the
//! states.

// Dense numerical kernels: explicit index loops read like the equations.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

use hiirs_model::halfcar::outer_add;
use hiirs_model::{Suspension, SuspensionKind, VehicleParams};
use hiirs_spectra::synthesis::RoadInput;

use crate::integrate::Ode;
use crate::{NonlinearParams, SimError};

use hydraulics::Hydraulics;
pub use lateral::{LateralAcceleration, LateralLoad};

mod hydraulics;
mod lateral;
mod load;

/// Number of mechanical states.
pub const MECHANICAL_STATES: usize = 8;
/// Number of states of the HIIRS model with the shared motor (30 with one motor per side).
pub const HIIRS_STATES: usize = 25;
/// Offsets within a motor circuit's five states.
const HP: usize = 0;
const LP: usize = 1;
const GAS_HP: usize = 2;
const GAS_LP: usize = 3;
const OMEGA: usize = 4;

/// First state of motor circuit `c` (one circuit when the motor is shared, else one per side).
fn circuit_offset(c: usize) -> usize {
    MECHANICAL_STATES + 12 + 5 * c
}

/// First state of side `side`'s chambers, rectifier nodes and pipes.
fn side_offset(side: usize) -> usize {
    MECHANICAL_STATES + 6 * side
}

/// What moves the model.
#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    /// The car on a road.
    Road(RoadInput),
    /// The hydraulic network alone, with the strut compressions prescribed:
    /// `x_j = s_j a sin(2π f t)` (the mechanical states stay at zero).
    Rig {
        /// Frequency, Hz.
        frequency: f64,
        /// Amplitude, m.
        amplitude: f64,
        /// Factors `s_j` of the two struts.
        sides: [f64; 2],
    },
}

/// How much of [`Aux`] an evaluation fills: the right-hand side alone is what the integrator
/// asks for most; the powers are integrated at every step; the stored energy (one gas law per
/// node) is needed only where the energy balance starts and ends, and for the records.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Detail {
    Derivatives,
    Powers,
    All,
}

/// The road under the tires and the strut compressions, with their velocities.
#[derive(Debug, Clone, Copy, Default)]
struct Kinematics {
    road: [f64; 2],
    road_v: [f64; 2],
    comp: [f64; 2],
    comp_v: [f64; 2],
}

/// Everything the model computes at one instant besides the derivatives.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Aux {
    /// Road elevation under the left and right tire, m.
    pub road: [f64; 2],
    /// Road velocity, m/s.
    pub road_velocity: [f64; 2],
    /// Dynamic tire load `k_t(y_w − ξ) + c_t(ẏ_w − ξ̇)` (Eq. 22), N, less the geometric load
    /// transfer through the roll axis in a corner (docs/model.md §11): positive unloads the
    /// tire.
    pub tire_load: [f64; 2],
    /// Lateral load transfer `ΔN = (N_l − N_r)/2`, N, with `N_j` minus [`Aux::tire_load`]
    /// (docs/model.md §11; zero on a straight road when the two tires load alike).
    pub load_transfer: f64,
    /// Lateral acceleration `a_y`, m/s² (docs/model.md §11; zero without one).
    pub lateral_acceleration: f64,
    /// Strut compression `g·y` (or the prescribed one on the rig), m.
    pub compression: [f64; 2],
    /// Strut compression velocity, m/s.
    pub compression_velocity: [f64; 2],
    /// Strut force resisting compression (damper force, or `A1π1 − A2π2`), N.
    pub strut_force: [f64; 2],
    /// Accelerations `ÿ`.
    pub acceleration: [f64; 4],
    /// Chamber gauge pressures `[left π1, left π2, right π1, right π2]`, Pa.
    pub chamber_pressure: [f64; 4],
    /// HP and LP manifold gauge pressures, Pa.
    pub manifold_pressure: [f64; 2],
    /// Motor inlet flow, m³/s.
    pub motor_flow: f64,
    /// Rotor speed, rad/s.
    pub motor_speed: f64,
    /// Generator current, A.
    pub current: f64,
    /// Power delivered to the external load `I² R`, W (the harvested power).
    pub harvested_power: f64,
    /// Power put in by the road (or by the rig's pistons), W.
    pub input_power: f64,
    /// Power dissipated everywhere else, W.
    pub dissipated_power: f64,
    /// Energy stored (kinetic, springs, tires, fluid, gas), J, relative to equilibrium.
    pub stored_energy: f64,
}

/// The nonlinear half-car with one suspension and one excitation.
#[derive(Debug, Clone)]
pub struct System {
    kind: SuspensionKind,
    mass: [f64; 4],
    /// `1/m` of each mechanical degree of freedom.
    inv_mass: [f64; 4],
    stiffness: [[f64; 4]; 4],
    damper: f64,
    tire_k: [f64; 2],
    tire_c: [f64; 2],
    geometry: [[f64; 4]; 2],
    hyd: Option<Hydraulics>,
    excitation: Excitation,
    lateral: Option<LateralLoad>,
}

impl System {
    /// Builds the model of `vehicle` with `suspension` (docs/model.md §1), driven by `excitation`.
    pub fn new(
        vehicle: &VehicleParams,
        suspension: &Suspension,
        nonlinear: &NonlinearParams,
        excitation: Excitation,
    ) -> Result<Self, SimError> {
        vehicle.validate()?;
        suspension.validate()?;
        nonlinear.validate()?;
        let (l, r) = (&vehicle.left, &vehicle.right);
        let geometry = [
            [1.0, 0.0, -1.0, l.strut_distance],
            [0.0, 1.0, -1.0, -r.strut_distance],
        ];
        let mut stiffness = [[0.0; 4]; 4];
        outer_add(&mut stiffness, &geometry[0], l.spring_stiffness);
        outer_add(&mut stiffness, &geometry[1], r.spring_stiffness);
        let mut damper = 0.0;
        let mut hyd = None;
        match suspension {
            Suspension::Traditional(t) => damper = t.damping,
            Suspension::AntiRollBar(t, bar) => {
                damper = t.damping;
                let g_a = bar.twist_vector(l.strut_distance, r.strut_distance);
                outer_add(&mut stiffness, &g_a, bar.stiffness);
            }
            Suspension::Hiirs(h) => hyd = Some(Hydraulics::new(h, nonlinear)?),
        }
        if let Excitation::Rig {
            frequency,
            amplitude,
            sides,
        } = &excitation
        {
            if hyd.is_none() {
                return Err(SimError::InvalidParameter {
                    name: "excitation",
                    value: f64::NAN,
                    expected: "the rig excitation for the HIIRS only",
                });
            }
            for v in [*frequency, *amplitude, sides[0], sides[1]] {
                if !v.is_finite() {
                    return Err(SimError::InvalidParameter {
                        name: "rig",
                        value: v,
                        expected: "finite rig parameters",
                    });
                }
            }
        }
        let mass = [
            l.unsprung_mass,
            r.unsprung_mass,
            vehicle.sprung_mass,
            vehicle.roll_inertia,
        ];
        Ok(System {
            kind: suspension.kind(),
            mass,
            inv_mass: mass.map(|m| 1.0 / m),
            stiffness,
            damper,
            tire_k: [l.tire_stiffness, r.tire_stiffness],
            tire_c: [l.tire_damping, r.tire_damping],
            geometry,
            hyd,
            excitation,
            lateral: None,
        })
    }

    /// The same car cornering: `lateral` acts on the body's roll and on the tire loads
    /// (docs/model.md §11). Not on the rig, whose mechanics are prescribed.
    pub fn with_lateral(mut self, lateral: LateralLoad) -> Self {
        self.lateral = Some(lateral);
        self
    }

    /// The lateral load, when cornering.
    pub fn lateral(&self) -> Option<&LateralLoad> {
        self.lateral.as_ref()
    }

    /// Sets a held lateral acceleration, m/s² (a co-simulation's input; the car corners
    /// from then on).
    pub fn set_lateral_acceleration(&mut self, vehicle: &VehicleParams, a_y: f64) {
        let held = LateralAcceleration::Held(a_y);
        match &mut self.lateral {
            Some(l) => l.acceleration = held,
            None => self.lateral = Some(LateralLoad::new(vehicle, held)),
        }
    }

    /// Which suspension.
    pub fn kind(&self) -> SuspensionKind {
        self.kind
    }

    /// The excitation.
    pub fn excitation(&self) -> &Excitation {
        &self.excitation
    }

    /// The static equilibrium state: everything at rest, chambers and manifolds at the system
    /// pressure `P` (gauge 0), accumulator gas at `V_p (P_p/P)^{1/γ}` — at `V_p`, the
    /// accumulator empty, when pre-charged at or above `P` (docs/model.md §8).
    pub fn equilibrium(&self) -> Vec<f64> {
        let mut y = vec![0.0; self.dim()];
        if let Some(h) = &self.hyd {
            for c in 0..h.circuits {
                y[circuit_offset(c) + GAS_HP] = h.hp.equilibrium_volume;
                y[circuit_offset(c) + GAS_LP] = h.lp.equilibrium_volume;
            }
        }
        y
    }

    /// Typical magnitudes of each state, for the integrator's absolute tolerances.
    pub fn scales(&self) -> Vec<f64> {
        let mut s = vec![1e-3, 1e-3, 1e-3, 1e-3, 1e-2, 1e-2, 1e-2, 1e-2];
        if let Some(h) = &self.hyd {
            for _ in 0..2 {
                s.extend_from_slice(&[1e5, 1e5, 1e5, 1e5, 1e-4, 1e-4]);
            }
            for _ in 0..h.circuits {
                s.extend_from_slice(&[1e5, 1e5, h.hp.equilibrium_volume * 1e-2]);
                s.push(h.lp.equilibrium_volume * 1e-2);
                s.push(10.0);
            }
        }
        s
    }

    /// Which states each derivative reads (for [`Ode::jacobian_pattern`]), read off the
    /// equations: a superset where a coupling may vanish (a shut valve, the rig's prescribed
    /// strokes).
    fn pattern(&self) -> Vec<Vec<usize>> {
        let n = self.dim();
        let mut rows: Vec<Vec<usize>> = vec![Vec::new(); n];
        // The displacements and velocities a strut's stroke `g_j · y` reads.
        let stroke = |j: usize| -> Vec<usize> {
            let g = &self.geometry[j];
            (0..4)
                .filter(|&k| g[k] != 0.0)
                .flat_map(|k| [k, 4 + k])
                .collect()
        };
        for i in 0..4 {
            rows[i].push(4 + i);
            rows[4 + i].extend((0..4).filter(|&k| self.stiffness[i][k] != 0.0));
            if i < 2 {
                rows[4 + i].extend([i, 4 + i]); // the tire
            }
            for j in (0..2).filter(|&j| self.geometry[j][i] != 0.0) {
                // The strut's force: the damper's (its stroke velocity), or A1π1 − A2π2.
                match &self.hyd {
                    None => rows[4 + i].extend(stroke(j)),
                    Some(_) => rows[4 + i].extend([side_offset(j), side_offset(j) + 1]),
                }
            }
        }
        if let Some(h) = &self.hyd {
            for j in 0..2 {
                let o = side_offset(j);
                let c = circuit_offset(if h.circuits == 1 { 0 } else { j });
                // Chambers: own pressure, pipe flow, stroke and stroke velocity.
                rows[o].extend(stroke(j).iter().chain(&[o, o + 4]));
                rows[o + 1].extend(stroke(j).iter().chain(&[o + 1, o + 5]));
                // Rectifier nodes: own pressure, pipe flow, the two manifolds (valves).
                rows[o + 2].extend([o + 2, o + 4, c + HP, c + LP]);
                rows[o + 3].extend([o + 3, o + 5, c + HP, c + LP]);
                // Pipes: the pressures at their two ends and their own flow.
                rows[o + 4].extend([o, o + 2, o + 4]);
                rows[o + 5].extend([o + 1, o + 3, o + 5]);
                // Manifolds: the valves of this side's nodes.
                rows[c + HP].extend([o + 2, o + 3]);
                rows[c + LP].extend([o + 2, o + 3]);
            }
            for c in (0..h.circuits).map(circuit_offset) {
                rows[c + HP].extend([c + HP, c + GAS_HP, c + OMEGA]);
                rows[c + LP].extend([c + LP, c + GAS_LP, c + OMEGA]);
                rows[c + GAS_HP].extend([c + HP, c + GAS_HP]);
                rows[c + GAS_LP].extend([c + LP, c + GAS_LP]);
                rows[c + OMEGA].extend([c + HP, c + LP, c + OMEGA]);
            }
        }
        for row in &mut rows {
            row.sort_unstable();
            row.dedup();
        }
        rows
    }

    /// Vapour pressure of the fluid (HIIRS), Pa absolute.
    pub fn vapour_pressure(&self) -> Option<f64> {
        self.hyd.map(|h| h.fluid.vapour_pressure())
    }

    /// System pressure `P` (HIIRS), Pa.
    pub fn system_pressure(&self) -> Option<f64> {
        self.hyd.map(|h| h.system_pressure)
    }

    /// Derivatives and, when `aux` is given, every derived quantity of the state.
    pub fn eval(&self, t: f64, y: &[f64], dy: &mut [f64], aux: Option<&mut Aux>) {
        match aux {
            Some(out) => {
                *out = Aux::default();
                self.evaluate(t, y, dy, Detail::All, out);
            }
            None => self.evaluate(t, y, dy, Detail::Derivatives, &mut Aux::default()),
        }
    }

    /// Derivatives and the three powers of the energy balance at `(t, y)`: road input,
    /// dissipated, harvested, W (what [`System::eval`] gives without the stored energy, which
    /// the balance needs only at its two ends).
    pub fn powers(&self, t: f64, y: &[f64], dy: &mut [f64]) -> [f64; 3] {
        let mut a = Aux::default();
        self.evaluate(t, y, dy, Detail::Powers, &mut a);
        [a.input_power, a.dissipated_power, a.harvested_power]
    }

    /// Fills `dy` and, as `detail` asks, `a` (which starts zeroed).
    fn evaluate(&self, t: f64, y: &[f64], dy: &mut [f64], detail: Detail, a: &mut Aux) {
        let k = self.kinematics(t, y);
        let strut = if let Some(h) = &self.hyd {
            let (strut, into_hp, out_of_lp) = h.sides(y, dy, &k, detail, a);
            h.circuits(y, dy, into_hp, out_of_lp, detail, a);
            strut
        } else {
            let comp_v = k.comp_v;
            if detail >= Detail::Powers {
                a.dissipated_power += self.damper * (comp_v[0] * comp_v[0] + comp_v[1] * comp_v[1]);
            }
            [self.damper * comp_v[0], self.damper * comp_v[1]]
        };
        let a_y = self.lateral.map_or(0.0, |l| l.at(t));
        let tire = self.mechanics(y, &k, strut, a_y, dy, detail, a);
        if detail == Detail::All {
            a.road = k.road;
            a.road_velocity = k.road_v;
            let geometric = self.lateral.map_or(0.0, |l| l.geometric_transfer(a_y));
            a.tire_load = [tire[0] - geometric, tire[1] + geometric];
            a.load_transfer = -0.5 * (a.tire_load[0] - a.tire_load[1]);
            a.lateral_acceleration = a_y;
            a.compression = k.comp;
            a.compression_velocity = k.comp_v;
            a.strut_force = strut;
            a.acceleration = [dy[4], dy[5], dy[6], dy[7]];
        }
    }

    /// The road under the tires and the strut compressions (prescribed on the rig, `g·y` on
    /// the road), with their velocities.
    fn kinematics(&self, t: f64, y: &[f64]) -> Kinematics {
        let (x, v) = (&y[0..4], &y[4..8]);
        let mut k = Kinematics::default();
        match &self.excitation {
            Excitation::Rig {
                frequency,
                amplitude,
                sides,
            } => {
                let w = 2.0 * PI * frequency;
                let (s, c) = (w * t).sin_cos();
                for j in 0..2 {
                    k.comp[j] = sides[j] * amplitude * s;
                    k.comp_v[j] = sides[j] * amplitude * w * c;
                }
            }
            Excitation::Road(input) => {
                (k.road, k.road_v) = input.sample(t);
                for j in 0..2 {
                    let g = &self.geometry[j];
                    k.comp[j] = (0..4).map(|i| g[i] * x[i]).sum();
                    k.comp_v[j] = (0..4).map(|i| g[i] * v[i]).sum();
                }
            }
        }
        k
    }

    /// The mechanical derivatives (zero on the rig) from the strut forces, the tire loads and
    /// the lateral acceleration `a_y`, and (as `detail` asks) the power put in and the
    /// mechanical dissipation and storage.
    #[allow(clippy::too_many_arguments)]
    fn mechanics(
        &self,
        y: &[f64],
        k: &Kinematics,
        strut: [f64; 2],
        a_y: f64,
        dy: &mut [f64],
        detail: Detail,
        a: &mut Aux,
    ) -> [f64; 2] {
        let (x, v) = (&y[0..4], &y[4..8]);
        let (road, road_v) = (k.road, k.road_v);
        let mut tire = [0.0; 2];
        for j in 0..2 {
            tire[j] = self.tire_k[j] * (x[j] - road[j]) + self.tire_c[j] * (v[j] - road_v[j]);
        }
        if matches!(self.excitation, Excitation::Rig { .. }) {
            for i in 0..8 {
                dy[i] = 0.0;
            }
            a.input_power = strut[0] * k.comp_v[0] + strut[1] * k.comp_v[1];
            return tire;
        }
        let dy = &mut dy[..MECHANICAL_STATES];
        for i in 0..4 {
            let mut f = 0.0;
            for k in 0..4 {
                f -= self.stiffness[i][k] * x[k];
            }
            for (j, g) in self.geometry.iter().enumerate() {
                f -= g[i] * strut[j];
            }
            if i < 2 {
                f -= tire[i];
            }
            if let (3, Some(l)) = (i, &self.lateral) {
                f += l.roll_moment(a_y, x[3]);
            }
            dy[i] = v[i];
            dy[4 + i] = f * self.inv_mass[i];
        }
        if detail >= Detail::Powers {
            for j in 0..2 {
                // The road pushes the tire up with force −tire (tire load is compressive
                // when positive deflection y_w − ξ < 0).
                a.input_power += -tire[j] * road_v[j];
                let slip = v[j] - road_v[j];
                a.dissipated_power += self.tire_c[j] * slip * slip;
            }
            if let Some(l) = &self.lateral {
                a.input_power += l.input_power(a_y, v[3]);
            }
        }
        if detail == Detail::All {
            for j in 0..2 {
                a.stored_energy += 0.5 * self.tire_k[j] * (x[j] - road[j]).powi(2);
            }
            for i in 0..4 {
                a.stored_energy += 0.5 * self.mass[i] * v[i] * v[i];
                for k in 0..4 {
                    a.stored_energy += 0.5 * x[i] * self.stiffness[i][k] * x[k];
                }
            }
            if let Some(l) = &self.lateral {
                a.stored_energy += l.potential_energy(x[3]);
            }
        }
        tire
    }

    /// The derived quantities at `(t, y)`.
    pub fn aux(&self, t: f64, y: &[f64]) -> Aux {
        let mut dy = vec![0.0; self.dim()];
        let mut a = Aux::default();
        self.eval(t, y, &mut dy, Some(&mut a));
        a
    }
}

impl Ode for System {
    fn dim(&self) -> usize {
        if let Some(h) = &self.hyd {
            circuit_offset(h.circuits)
        } else {
            MECHANICAL_STATES
        }
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.eval(t, y, dy, None);
    }

    fn jacobian_pattern(&self) -> Option<Vec<Vec<usize>>> {
        Some(self.pattern())
    }
}
