//! The HIIRS's lumped hydraulic network (docs/model.md §4 and §6): the two struts' chambers,
//! pipes and rectifier bridges, and each motor circuit's manifolds, accumulators and
//! motor–generator, as derivatives of their states (the layout: [`super`]) and, as asked, the
//! powers and the stored energy of the energy balance.
//!
//! Each strut has two chambers, each connected by a lumped pipe (inertance `ρl/A_p`,
//! Poiseuille resistance `8ρνl/(πr⁴)`, half its volume at each end) to a rectifier bridge of
//! four check valves: node 1 → HP, LP → node 1, node 2 → HP, LP → node 2. Valve flow is
//! zero below the cracking pressure and has the small-signal resistance `R_v1` above it. The
//! motor takes `Q_M = q_m ω/(2π η_v)` from HP and returns it to LP (the leakage
//! `(1 − η_v) Q_M` is internal); its shaft torque is `η_m q_m Δp/(2π)`; the generator gives
//! the current `I = k_e ω/(R + R_in)` and the torque `k_t I`. The accumulators follow
//! `p V^γ = P_p V_p^γ` behind their valve resistances, their gas volume never above the
//! pre-charge volume `V_p`: an empty accumulator (separator on its stop) passes no flow out,
//! so one pre-charged above the system pressure starts empty and is rigid until its
//! manifold's pressure reaches the pre-charge (docs/model.md §4, §8).
//!
//! Every fluid node (chambers, rectifier nodes, manifolds) is liquid with entrained air whose
//! bulk modulus falls with pressure and vanishes at the vapour pressure ([`crate::fluid`]):
//! compliance of a node of volume `V` (chambers: changing with stroke) in its
//! oil-conserving form `π̇ = [ΣQ − V̇(1 + C(π))] β_e/V`, `C(π) = ∫₀^π ds/β_e`, under which the
//! circuit's oil is conserved; the compression energy the volume flows carry,
//! `V̇ (π C − e)`, is booked with the dissipation ([`crate::fluid`]).

use std::f64::consts::PI;

use hiirs_model::HiirsParams;

use super::{circuit_offset, side_offset, Aux, Detail, Kinematics, GAS_HP, GAS_LP, HP, LP, OMEGA};
use crate::fluid::Fluid;
use crate::gas::GasLaw;
use crate::{NonlinearParams, SimError};

/// A gas accumulator behind its valve (on a shared circuit: both sides' in parallel).
#[derive(Debug, Clone, Copy)]
pub(super) struct Accumulator {
    law: GasLaw,
    /// `1/R`, m³/(s·Pa).
    valve_conductance: f64,
    /// Gas volume at the static pressure: `V_p (P_p/P)^{1/γ}`, at most `V_p`, m³.
    pub(super) equilibrium_volume: f64,
    /// Gas volume of the empty accumulator, its separator on its stop: `V_p`, m³.
    empty_volume: f64,
    /// Gas pressure at the static state: `max(P, P_p)`, Pa absolute.
    static_pressure: f64,
}

impl Accumulator {
    /// The pre-charged gas (`P_p`, `V_p`, `γ`) at the static pressure `P`: compressed to
    /// `V_p (P_p/P)^{1/γ}` when `P_p ≤ P`, else empty at `V_p`.
    fn new(pp: f64, vp: f64, gamma: f64, p: f64, valve_conductance: f64) -> Self {
        let equilibrium_volume = if pp < p {
            vp * (pp / p).powf(1.0 / gamma)
        } else {
            vp
        };
        Accumulator {
            law: GasLaw::new(pp, vp, gamma, equilibrium_volume),
            valve_conductance,
            equilibrium_volume,
            empty_volume: vp,
            static_pressure: p.max(pp),
        }
    }

    /// Gas pressure at `volume`, Pa absolute.
    #[inline]
    fn gas_pressure(&self, volume: f64) -> f64 {
        self.law.pressure(volume)
    }

    /// Flow into the accumulator, m³/s, from a manifold at `pressure` (Pa absolute), its gas
    /// at `volume` and `gas_pressure`: through the valve, `(p − p_gas)/R`, but none out
    /// of an empty one (gas volume at `V_p` or above): the separator on its stop holds the
    /// gas, whatever the oil's pressure below the pre-charge. The flow switches off where the
    /// accumulator empties; the integrator's error control steps through that switch as
    /// through the check valves' (docs/model.md §8).
    #[inline]
    fn inflow(&self, pressure: f64, volume: f64, gas_pressure: f64) -> f64 {
        let q = (pressure - gas_pressure) * self.valve_conductance;
        if q < 0.0 && volume >= self.empty_volume {
            0.0
        } else {
            q
        }
    }
}

/// The network's parameters, in the forms its equations use.
#[derive(Debug, Clone, Copy)]
pub(super) struct Hydraulics {
    a1: f64,
    a2: f64,
    v1: f64,
    v2: f64,
    node_volume: f64,
    manifold_volume: f64,
    pub(super) fluid: Fluid,
    pipe_inertance: f64,
    /// `1/L` of a pipe.
    inv_pipe_inertance: f64,
    pipe_resistance: f64,
    /// `1/R_v1`, and `1/(2 ε R_v1)` of the valve's quadratic opening.
    valve_conductance: f64,
    valve_quadratic: f64,
    cracking: f64,
    transition: f64,
    pub(super) system_pressure: f64,
    gamma: f64,
    pub(super) hp: Accumulator,
    pub(super) lp: Accumulator,
    inertia: f64,
    kt: f64,
    /// Each circuit's generator load `R`, Ω (`f64::INFINITY`: the open circuit), as set by
    /// [`Hydraulics::set_load`] (`crate::control`); `hiirs.external_resistance` unless set.
    load: [f64; 2],
    emf: f64,
    internal_resistance: f64,
    /// Products and quotients of the parameters the circuit's equations use, precomputed:
    /// `q_m/(2π η_v)` (motor flow per rotor speed), `k_e/(R + R_in)` (current per speed),
    /// `η_m q_m/(2π)` (shaft torque per pressure difference), `1/J`; the current per speed
    /// of each circuit.
    flow_per_speed: f64,
    current_per_speed: [f64; 2],
    torque_per_pressure: f64,
    inv_inertia: f64,
    pub(super) circuits: usize,
}

impl Hydraulics {
    pub(super) fn new(h: &HiirsParams, nl: &NonlinearParams) -> Result<Self, SimError> {
        h.validate()?;
        nl.validate()?;
        let require = |name: &'static str, v: f64| {
            if v > 0.0 {
                Ok(())
            } else {
                Err(SimError::InvalidParameter {
                    name,
                    value: v,
                    expected: "a value > 0 for the nonlinear model",
                })
            }
        };
        require("hiirs.chamber_length", h.chamber_length)?;
        require("hiirs.pipe_length", h.pipe_length)?;
        require("hiirs.rotor_inertia", h.rotor_inertia)?;
        require("hiirs.check_valve_resistance", h.check_valve_resistance)?;
        require(
            "hiirs.accumulator_valve_resistance",
            h.accumulator_valve_resistance,
        )?;
        require("hiirs.hp_precharge_volume", h.hp_precharge_volume)?;
        require("hiirs.lp_precharge_volume", h.lp_precharge_volume)?;
        let a1 = h.piston_area();
        let a2 = h.annulus_area();
        let ap = h.pipe_area();
        let r = h.pipe_diameter / 2.0;
        let pipe_volume = ap * h.pipe_length;
        let gamma = h.polytropic_index;
        let p = h.system_pressure;
        if p <= nl.vapour_pressure {
            return Err(SimError::InvalidParameter {
                name: "simulation.vapour_pressure",
                value: nl.vapour_pressure,
                expected: "an absolute pressure below hiirs.system_pressure, Pa",
            });
        }
        let circuits = if nl.shared_motor >= 0.5 { 1 } else { 2 };
        // A shared circuit carries both sides' accumulators in parallel.
        let m = (3 - circuits) as f64;
        let acc = |pp: f64, vp: f64| {
            Accumulator::new(pp, m * vp, gamma, p, m / h.accumulator_valve_resistance)
        };
        Ok(Hydraulics {
            a1,
            a2,
            v1: a1 * h.chamber_length + pipe_volume / 2.0,
            v2: a2 * h.chamber_length + pipe_volume / 2.0,
            node_volume: pipe_volume / 2.0,
            manifold_volume: nl.manifold_volume,
            fluid: Fluid::new(h.bulk_modulus, p, &nl.fluid()),
            pipe_inertance: h.fluid_density * h.pipe_length / ap,
            inv_pipe_inertance: ap / (h.fluid_density * h.pipe_length),
            pipe_resistance: 8.0 * h.fluid_density * h.kinematic_viscosity * h.pipe_length
                / (PI * r.powi(4)),
            valve_conductance: 1.0 / h.check_valve_resistance,
            valve_quadratic: 1.0 / (2.0 * nl.valve_transition * h.check_valve_resistance),
            cracking: nl.cracking_pressure,
            transition: nl.valve_transition,
            system_pressure: p,
            gamma,
            hp: acc(h.hp_precharge_pressure, h.hp_precharge_volume),
            lp: acc(h.lp_precharge_pressure, h.lp_precharge_volume),
            inertia: h.rotor_inertia,
            kt: h.torque_constant,
            load: [h.external_resistance; 2],
            emf: h.emf_constant,
            internal_resistance: h.internal_resistance,
            flow_per_speed: h.motor_displacement / (2.0 * PI * h.volumetric_efficiency),
            current_per_speed: [h.emf_constant / (h.external_resistance + h.internal_resistance);
                2],
            torque_per_pressure: h.mechanical_efficiency * h.motor_displacement / (2.0 * PI),
            inv_inertia: 1.0 / h.rotor_inertia,
            circuits,
        })
    }

    /// Sets circuit `c`'s generator load to `resistance` Ω, in `[0, ∞]` (0: the short
    /// circuit, `I = k_e ω/R_in`; `f64::INFINITY`: the open circuit, no current): the current
    /// per speed `k_e/(R + R_in)` as [`Hydraulics::new`] computes it from
    /// `hiirs.external_resistance`, so that setting that value changes nothing.
    pub(super) fn set_load(&mut self, c: usize, resistance: f64) {
        self.load[c] = resistance;
        self.current_per_speed[c] = self.emf / (resistance + self.internal_resistance);
    }

    /// Gas energy relative to the static state, `pV/(γ−1) + P V` (up to a constant).
    fn gas_energy(&self, acc: &Accumulator, volume: f64) -> f64 {
        let e = |p: f64, v: f64| p * v / (self.gamma - 1.0) + self.system_pressure * v;
        e(acc.gas_pressure(volume), volume) - e(acc.static_pressure, acc.equilibrium_volume)
    }

    /// Check-valve flow for a pressure difference `dp` across it (upstream − downstream).
    fn valve(&self, dp: f64) -> f64 {
        let x = dp - self.cracking;
        if x <= 0.0 {
            0.0
        } else if x < self.transition {
            x * x * self.valve_quadratic
        } else {
            (x - 0.5 * self.transition) * self.valve_conductance
        }
    }

    /// The two struts' chambers, nodes and pipes: their derivatives, the strut forces
    /// `A1π1 − A2π2`, and the check-valve flows into the HP and out of the LP manifold of each
    /// circuit (with, as `detail` asks, their dissipation and storage). The four chambers and
    /// the four rectifier nodes go through the fluid's law side by side. Inlined into the
    /// system's evaluation (another module), where `detail` is known at each call.
    #[inline]
    pub(super) fn sides(
        &self,
        y: &[f64],
        dy: &mut [f64],
        k: &Kinematics,
        detail: Detail,
        a: &mut Aux,
    ) -> ([f64; 2], [f64; 2], [f64; 2]) {
        // The sides' twelve states and derivatives as slices of known length: indexed by
        // constants below, without bounds checks.
        let (ys, dys) = (
            &y[side_offset(0)..side_offset(2)],
            &mut dy[side_offset(0)..side_offset(2)],
        );
        let (o, fl) = ([0, side_offset(1) - side_offset(0)], &self.fluid);
        let circuit = |j: usize| if self.circuits == 1 { 0 } else { j };
        let state = |j: usize, i: usize| ys[o[j] + i];
        let manifolds = |c: usize| {
            let yc = &y[circuit_offset(c)..circuit_offset(c) + 5];
            [yc[HP], yc[LP]]
        };
        // Chamber volumes with stroke: V1 = V1₀ − A1 x, V2 = V2₀ + A2 x.
        let mut chamber = [[0.0; 4]; 4];
        for j in 0..2 {
            for (c, (volume, rate)) in [
                (self.v1 - self.a1 * k.comp[j], -self.a1 * k.comp_v[j]),
                (self.v2 + self.a2 * k.comp[j], self.a2 * k.comp_v[j]),
            ]
            .into_iter()
            .enumerate()
            {
                let i = 2 * j + c;
                chamber[0][i] = state(j, c);
                (chamber[1][i], chamber[2][i]) = (volume, rate);
                chamber[3][i] = -state(j, 4 + c);
            }
        }
        let rates = fl.pressure_rates(chamber[0], chamber[1], chamber[2], chamber[3]);
        if detail >= Detail::Powers {
            // The compression energy the volume flows carry out of the chambers, booked with
            // the dissipation so that the energy balance closes (crate::fluid).
            for i in 0..4 {
                a.dissipated_power += chamber[2][i] * fl.carried_energy(chamber[0][i]);
            }
        }
        // Valves of node c of side j: into HP, out of LP.
        let mut valves = [[0.0; 2]; 4];
        let mut node = [[0.0; 4]; 2];
        for j in 0..2 {
            let pm = manifolds(circuit(j));
            for c in 0..2 {
                let n = state(j, 2 + c);
                let i = 2 * j + c;
                valves[i] = [self.valve(n - pm[0]), self.valve(pm[1] - n)];
                node[0][i] = n;
                node[1][i] = state(j, 4 + c) - valves[i][0] + valves[i][1];
            }
        }
        let node_rates = fl.fixed_volume_rates(node[0], self.node_volume, node[1]);
        let mut strut = [0.0; 2];
        let mut into_hp = [0.0; 2];
        let mut out_of_lp = [0.0; 2];
        for j in 0..2 {
            let (p1, p2, n1, n2, q1, q2) = (
                state(j, 0),
                state(j, 1),
                state(j, 2),
                state(j, 3),
                state(j, 4),
                state(j, 5),
            );
            let [[f1h, fl1], [f2h, fl2]] = [valves[2 * j], valves[2 * j + 1]];
            let oj = o[j];
            dys[oj] = rates[2 * j];
            dys[oj + 1] = rates[2 * j + 1];
            dys[oj + 2] = node_rates[2 * j];
            dys[oj + 3] = node_rates[2 * j + 1];
            dys[oj + 4] = (p1 - n1 - self.pipe_resistance * q1) * self.inv_pipe_inertance;
            dys[oj + 5] = (p2 - n2 - self.pipe_resistance * q2) * self.inv_pipe_inertance;
            let c = circuit(j);
            into_hp[c] += f1h + f2h;
            out_of_lp[c] += fl1 + fl2;
            strut[j] = self.a1 * p1 - self.a2 * p2;
            if detail >= Detail::Powers {
                let pm = manifolds(c);
                a.dissipated_power += self.pipe_resistance * (q1 * q1 + q2 * q2)
                    + f1h * (n1 - pm[0])
                    + fl1 * (pm[1] - n1)
                    + f2h * (n2 - pm[0])
                    + fl2 * (pm[1] - n2);
            }
            if detail == Detail::All {
                a.chamber_pressure[2 * j] = p1;
                a.chamber_pressure[2 * j + 1] = p2;
                let (vol1, vol2) = (chamber[1][2 * j], chamber[1][2 * j + 1]);
                a.stored_energy += vol1 * fl.energy_density(p1)
                    + vol2 * fl.energy_density(p2)
                    + self.node_volume * (fl.energy_density(n1) + fl.energy_density(n2))
                    + 0.5 * self.pipe_inertance * (q1 * q1 + q2 * q2);
            }
        }
        (strut, into_hp, out_of_lp)
    }

    /// Each circuit's manifolds, accumulators and motor–generator: their derivatives and, when
    /// `detail` asks, the harvested power, dissipation and storage. Inlined as [`Self::sides`].
    #[inline]
    pub(super) fn circuits(
        &self,
        y: &[f64],
        dy: &mut [f64],
        into_hp: [f64; 2],
        out_of_lp: [f64; 2],
        detail: Detail,
        a: &mut Aux,
    ) {
        let h = self;
        for c in 0..h.circuits {
            let k = circuit_offset(c);
            // The circuit's five states and derivatives, indexed without bounds checks.
            let (y, dy) = (&y[k..k + 5], &mut dy[k..k + 5]);
            let pm = [y[HP], y[LP]];
            let omega = y[OMEGA];
            let motor_flow = h.flow_per_speed * omega;
            let pg_h = h.hp.gas_pressure(y[GAS_HP]);
            let pg_l = h.lp.gas_pressure(y[GAS_LP]);
            let q_ah = h.hp.inflow(pm[0] + h.system_pressure, y[GAS_HP], pg_h);
            let q_al = h.lp.inflow(pm[1] + h.system_pressure, y[GAS_LP], pg_l);
            let (fl, vm) = (&h.fluid, h.manifold_volume);
            let inflow = [
                into_hp[c] - motor_flow - q_ah,
                motor_flow - out_of_lp[c] - q_al,
            ];
            [dy[HP], dy[LP]] = fl.fixed_volume_rates(pm, vm, inflow);
            dy[GAS_HP] = -q_ah;
            dy[GAS_LP] = -q_al;
            let dp = pm[0] - pm[1];
            let current = h.current_per_speed[c] * omega;
            let shaft = h.torque_per_pressure * dp;
            dy[OMEGA] = (shaft - h.kt * current) * h.inv_inertia;
            if detail == Detail::All && c == 0 {
                a.manifold_pressure = pm;
                a.motor_flow = motor_flow;
                a.motor_speed = omega;
                a.current = current;
            }
            if detail >= Detail::Powers {
                // No current, nothing harvested (also in the open circuit, where `R` is
                // infinite).
                let harvested = if current == 0.0 {
                    0.0
                } else {
                    current * current * h.load[c]
                };
                a.harvested_power += harvested;
                a.dissipated_power += q_ah * (pm[0] + h.system_pressure - pg_h)
                    + q_al * (pm[1] + h.system_pressure - pg_l)
                    + (dp * motor_flow - shaft * omega)
                    + (h.kt * current * omega - harvested);
            }
            if detail == Detail::All {
                a.stored_energy += vm * (fl.energy_density(pm[0]) + fl.energy_density(pm[1]))
                    + h.gas_energy(&h.hp, y[GAS_HP])
                    + h.gas_energy(&h.lp, y[GAS_LP])
                    + 0.5 * h.inertia * omega * omega;
            }
        }
    }
}
