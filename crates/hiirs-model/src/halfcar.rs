//! The four-degree-of-freedom roll-plane half-car (Eqs. 6–14, docs/model.md §1).
//!
//! DOFs `y = [y_wl, y_wr, y_b, θ]`. The body point above the left strut is `y_b − b_l θ`,
//! above the right one `y_b + b_r θ`, so the strut compressions are `g_j · y` with
//! `g_l = [1, 0, −1, b_l]`, `g_r = [0, 1, −1, −b_r]`. Stiffness and damping are assembled
//! from that geometry (`Σ k g gᵀ`), not copied from the printed matrices (docs/model.md §1: the
//! printed `K[2,2]` has a typo). A strut of mechanical impedance `z(s)` adds `s z g gᵀ` to
//! the dynamic stiffness `B(s) = s²M + sC̃(s) + K` of Eq. 8. A pair of struts coupled by a
//! symmetric two-port (a [`PassiveStrut`]) has the impedance matrix
//! `Z = [[d, o], [o, d]]`, `d = (z_b + z_r)/2`, `o = (z_b − z_r)/2`, and adds
//! `s Σ_ij Z_ij g_i g_jᵀ`; the bounce sub-problem of the symmetric split then sees `z_b` and
//! the roll one `z_r`.

use std::f64::consts::PI;

use crate::complex2::{solve2_first, solve_dense};
use crate::equivalent::EquivalentStrut;
use crate::hydraulic::{HydraulicChain, SharedElements};
use crate::params::{HiirsParams, SideParams, Suspension, TraditionalParams, VehicleParams};
use crate::passive::PassiveStrut;
use crate::{ModelError, C64};

mod cornering;
pub use cornering::LateralResponse;

/// Which linear-algebra path solves the equations of motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverPath {
    /// Exact split of a left/right-symmetric car into a bounce and a roll 2×2 sub-problem
    /// driven by the in-phase and anti-phase road inputs.
    Symmetric,
    /// The general 4×4 solve, for any car.
    General,
}

impl SolverPath {
    /// The split path for a symmetric car, the general one otherwise.
    fn for_vehicle(vehicle: &VehicleParams) -> Self {
        if vehicle.is_symmetric() {
            SolverPath::Symmetric
        } else {
            SolverPath::General
        }
    }
}

/// Response of the half-car at one angular frequency to unit road inputs on each track.
/// Index `[..][j]` is the response to `ξ_j = 1` (j = 0 left, 1 right) with the other zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyResponse {
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// `H_y = B⁻¹ F̄` (Eq. 10): displacement of `[y_wl, y_wr, y_b, θ]` per unit road input.
    pub displacement: [[C64; 2]; 4],
    /// `H_Ft = F̄ (H_y − I)` (Eq. 23): dynamic load of the left and right tire, N/m.
    pub tire_load: [[C64; 2]; 2],
    /// Compression velocity of the left and right strut, (m/s)/m.
    pub strut_velocity: [[C64; 2]; 2],
    /// Mechanical impedance of the left and right strut, N·s/m (the damper `C_e` for TS/ARB);
    /// for coupled struts (a modal [`PassiveStrut`]) the direct term `(z_b + z_r)/2`.
    pub strut_impedance: [C64; 2],
    /// Impedance `[z_b, z_r]` met by the in-phase `(v_l + v_r)/2` and anti-phase
    /// `(v_l − v_r)/2` strut velocities; both equal `strut_impedance` for uncoupled struts.
    pub modal_strut_impedance: [C64; 2],
    /// Motor inlet flow of the left and right HIIRS chain, (m³/s)/m; zero for TS and ARB.
    pub motor_flow: [[C64; 2]; 2],
    /// Gauge pressure fluctuation of the chambers `[left 1, left 2, right 1, right 2]`
    /// (piston side 1, rod side 2), Pa/m: the chain's pressure per unit compression velocity
    /// (docs/model.md §4) times the strut velocity; zero for TS and ARB.
    pub chamber_pressure: [[C64; 2]; 4],
}

/// Response of a symmetric half-car (the [`SolverPath::Symmetric`] split) at one angular
/// frequency to the in-phase road input `ξ = (1, 1)` (bounce) and the anti-phase input
/// `ξ = (1, −1)` (roll): `Y_s = [w, w, y_b, 0]` and `Y_a = [a, −a, 0, θ]`. The responses to
/// the single tracks are `(Y_s ± Y_a) / 2` ([`FrequencyResponse`]); an output `y` of the
/// left side has `h = [(m + n)/2, (m − n)/2]` with `m = y(Y_s)`, `n = y(Y_a)`, so its PSD
/// `hᴴ S h` (Eq. 18, docs/model.md §2) is `(S_D + S_X)/2 |m|² + (S_D − S_X)/2 |n|²`, and the
/// right side's is the same.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalResponse {
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// `[w, y_b]`: wheel and body displacement per unit in-phase input.
    pub bounce: [C64; 2],
    /// `[a, θ]`: left wheel displacement and roll angle per unit anti-phase input.
    pub roll: [C64; 2],
    /// Tire dynamic stiffness `k_t + jω c_t`, N/m: the left tire's load is
    /// `tire · (y_wl − ξ_l)`, `tire · (w − 1)` and `tire · (a − 1)` in the two modes.
    pub tire: C64,
    /// Left strut compression velocity in the two modes, `[jω (w − y_b), jω (a + b_l θ)]`
    /// (the right strut's is `[jω (w − y_b), −jω (a + b_l θ)]`), (m/s)/m.
    pub strut_velocity: [C64; 2],
    /// Impedance `[z_b, z_r]` met by the in-phase and anti-phase strut velocities, N·s/m.
    pub modal_strut_impedance: [C64; 2],
    /// Motor inlet flow per unit strut compression velocity, m² (zero for TS and ARB).
    pub motor_flow_per_velocity: C64,
    /// Gauge pressure of the piston-side and rod-side chambers per unit strut compression
    /// velocity, Pa·s/m (zero for TS and ARB).
    pub chamber_pressure_per_velocity: [C64; 2],
}

/// A half-car with one suspension, ready to be evaluated at any frequency.
#[derive(Debug, Clone)]
pub struct HalfCar {
    vehicle: VehicleParams,
    suspension: Suspension,
    chain: Option<HydraulicChain>,
    passive: Option<PassiveStrut>,
    equivalent: Option<EquivalentStrut>,
    path: SolverPath,
    mass: [[f64; 4]; 4],
    stiffness: [[f64; 4]; 4],
    tire_damping: [[f64; 4]; 4],
    geometry: [[f64; 4]; 2],
    /// Reduced matrices of the symmetric split: `[bounce, roll]`.
    reduced: [Reduced; 2],
}

/// `Pᵀ X P` of the symmetric split for one sub-problem.
#[derive(Debug, Clone, Copy, Default)]
struct Reduced {
    mass: [[f64; 2]; 2],
    stiffness: [[f64; 2]; 2],
    tire_damping: [[f64; 2]; 2],
    /// `Pᵀ (g_l g_lᵀ + g_r g_rᵀ) P`: multiplies the common strut impedance.
    strut: [[f64; 2]; 2],
}

/// `s² m + s c + k` at `s = jω` for real `m, k` and complex damping `c`: the complex
/// products with the purely imaginary `s` written out (bit for bit the same values as the
/// complex arithmetic, up to the sign of zero).
#[inline]
fn dynamic_stiffness(omega: f64, m: f64, c: C64, k: f64) -> C64 {
    C64::new((-(omega * omega) * m - omega * c.im) + k, omega * c.re)
}

/// The error of a singular dynamic stiffness at `omega`.
fn singular(omega: f64) -> ModelError {
    ModelError::Singular {
        frequency_hz: omega / (2.0 * PI),
    }
}

/// `jω x`, written out.
#[inline]
fn times_jw(omega: f64, x: C64) -> C64 {
    C64::new(-(omega * x.im), omega * x.re)
}

/// Adds `k g gᵀ` to `m`: the stiffness matrix of a spring `k` across the compression `g · y`
/// of the degrees of freedom `y = [y_wl, y_wr, y_b, θ]` (a strut's `g_l` or `g_r`, or the
/// anti-roll bar's twist `g_a` of Eq. 14; docs/model.md §1), or with `k = 1` the strut's
/// geometry `g gᵀ` that its impedance multiplies.
pub fn outer_add(m: &mut [[f64; 4]; 4], g: &[f64; 4], k: f64) {
    for i in 0..4 {
        for j in 0..4 {
            m[i][j] += k * g[i] * g[j];
        }
    }
}

fn project(m: &[[f64; 4]; 4], p: &[[f64; 4]; 2]) -> [[f64; 2]; 2] {
    let mut out = [[0.0; 2]; 2];
    for (a, pa) in p.iter().enumerate() {
        for (b, pb) in p.iter().enumerate() {
            let mut acc = 0.0;
            for i in 0..4 {
                for j in 0..4 {
                    acc += pa[i] * m[i][j] * pb[j];
                }
            }
            out[a][b] = acc;
        }
    }
    out
}

impl HalfCar {
    /// Builds the car, validating every parameter. A symmetric car takes the split path.
    pub fn new(vehicle: VehicleParams, suspension: Suspension) -> Result<Self, ModelError> {
        let path = SolverPath::for_vehicle(&vehicle);
        Self::with_path(vehicle, suspension, path)
    }

    /// Builds the car with a chosen solver path. `Symmetric` is refused for an asymmetric car.
    pub fn with_path(
        vehicle: VehicleParams,
        suspension: Suspension,
        path: SolverPath,
    ) -> Result<Self, ModelError> {
        Self::build(vehicle, suspension, None, path)
    }

    /// A car whose struts are a general passive network (in parallel with the car's own
    /// springs). Its [`HalfCar::suspension`] is the bare springs (a TS with no damper); the
    /// network is [`HalfCar::passive`]. A symmetric car takes the split path.
    pub fn with_passive(vehicle: VehicleParams, strut: PassiveStrut) -> Result<Self, ModelError> {
        let path = SolverPath::for_vehicle(&vehicle);
        Self::with_passive_path(vehicle, strut, path)
    }

    /// [`HalfCar::with_passive`] with a chosen solver path.
    pub fn with_passive_path(
        vehicle: VehicleParams,
        strut: PassiveStrut,
        path: SolverPath,
    ) -> Result<Self, ModelError> {
        strut.validate()?;
        let springs_only = Suspension::Traditional(TraditionalParams { damping: 0.0 });
        Self::build(vehicle, springs_only, Some(strut), path)
    }

    /// A HIIRS car whose struts are the equivalent-linear pair `strut` of the HIIRS `h`
    /// (docs/model.md §10) instead of the impedance chain: its [`HalfCar::suspension`] is the
    /// HIIRS, [`HalfCar::chain`] is `None` and [`HalfCar::equivalent`] the pair.
    pub fn with_equivalent(
        vehicle: VehicleParams,
        h: HiirsParams,
        strut: EquivalentStrut,
    ) -> Result<Self, ModelError> {
        let path = SolverPath::for_vehicle(&vehicle);
        let mut car = Self::build(
            vehicle,
            Suspension::Traditional(TraditionalParams { damping: 0.0 }),
            None,
            path,
        )?;
        h.validate()?;
        car.suspension = Suspension::Hiirs(h);
        car.equivalent = Some(strut);
        Ok(car)
    }

    /// The equivalent-linear HIIRS struts, if this car has them.
    pub fn equivalent(&self) -> Option<&EquivalentStrut> {
        self.equivalent.as_ref()
    }

    fn build(
        vehicle: VehicleParams,
        suspension: Suspension,
        passive: Option<PassiveStrut>,
        path: SolverPath,
    ) -> Result<Self, ModelError> {
        vehicle.validate()?;
        suspension.validate()?;
        if path == SolverPath::Symmetric && !vehicle.is_symmetric() {
            return Err(ModelError::InvalidParameter {
                name: "vehicle",
                value: f64::NAN,
                expected: "a left/right symmetric car for the symmetric solver path",
            });
        }
        let (l, r): (&SideParams, &SideParams) = (&vehicle.left, &vehicle.right);
        let g_l = [1.0, 0.0, -1.0, l.strut_distance];
        let g_r = [0.0, 1.0, -1.0, -r.strut_distance];
        let mut mass = [[0.0; 4]; 4];
        mass[0][0] = l.unsprung_mass;
        mass[1][1] = r.unsprung_mass;
        mass[2][2] = vehicle.sprung_mass;
        mass[3][3] = vehicle.roll_inertia;
        let mut stiffness = [[0.0; 4]; 4];
        stiffness[0][0] = l.tire_stiffness;
        stiffness[1][1] = r.tire_stiffness;
        outer_add(&mut stiffness, &g_l, l.spring_stiffness);
        outer_add(&mut stiffness, &g_r, r.spring_stiffness);
        if let Suspension::AntiRollBar(_, bar) = &suspension {
            // Eq. 14 (docs/model.md §1): K_a = k_a g_a g_aᵀ, g_a as printed or the physical bar's.
            let g_a = bar.twist_vector(l.strut_distance, r.strut_distance);
            outer_add(&mut stiffness, &g_a, bar.stiffness);
        }
        let mut tire_damping = [[0.0; 4]; 4];
        tire_damping[0][0] = l.tire_damping;
        tire_damping[1][1] = r.tire_damping;
        let chain = match &suspension {
            Suspension::Hiirs(h) => Some(HydraulicChain::new(h)?),
            _ => None,
        };
        let mut reduced = [Reduced::default(); 2];
        let bounce = [[1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
        let roll = [[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
        let mut struts = [[0.0; 4]; 4];
        outer_add(&mut struts, &g_l, 1.0);
        outer_add(&mut struts, &g_r, 1.0);
        for (k, p) in [bounce, roll].iter().enumerate() {
            reduced[k] = Reduced {
                mass: project(&mass, p),
                stiffness: project(&stiffness, p),
                tire_damping: project(&tire_damping, p),
                strut: project(&struts, p),
            };
        }
        Ok(HalfCar {
            vehicle,
            suspension,
            chain,
            passive,
            equivalent: None,
            path,
            mass,
            stiffness,
            tire_damping,
            geometry: [g_l, g_r],
            reduced,
        })
    }

    /// The vehicle parameters.
    pub fn vehicle(&self) -> &VehicleParams {
        &self.vehicle
    }

    /// The suspension and its parameters.
    pub fn suspension(&self) -> &Suspension {
        &self.suspension
    }

    /// The solver path in use.
    pub fn path(&self) -> SolverPath {
        self.path
    }

    /// The general passive strut network, if this car has one.
    pub fn passive(&self) -> Option<&PassiveStrut> {
        self.passive.as_ref()
    }

    /// The HIIRS hydraulic chain, if this car has one.
    pub fn chain(&self) -> Option<&HydraulicChain> {
        self.chain.as_ref()
    }

    /// Modal strut impedances `[z_b, z_r]`, motor flow and the two chamber pressures per
    /// unit velocity at `ω` (the flow and pressures are identical on both sides).
    fn strut(
        &self,
        omega: f64,
        shared: Option<&SharedElements>,
    ) -> Result<([C64; 2], C64, [C64; 2]), ModelError> {
        let zero = C64::new(0.0, 0.0);
        if let Some(p) = &self.passive {
            let z = p.modal_impedance(omega);
            if z.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                return Err(ModelError::NonFinite {
                    what: "passive strut impedance",
                    frequency_hz: omega / (2.0 * PI),
                });
            }
            return Ok((z, zero, [zero; 2]));
        }
        if let Some(e) = &self.equivalent {
            let (z, pressure) = e.response(omega);
            if z.iter()
                .chain(&pressure)
                .any(|z| !(z.re.is_finite() && z.im.is_finite()))
            {
                return Err(ModelError::NonFinite {
                    what: "equivalent strut impedance",
                    frequency_hz: omega / (2.0 * PI),
                });
            }
            return Ok((z, zero, pressure));
        }
        match (&self.suspension, &self.chain) {
            (Suspension::Hiirs(_), Some(chain)) => {
                let s = chain.strut_with(omega, shared)?;
                Ok((
                    [s.impedance; 2],
                    s.motor_flow,
                    [s.piston_pressure, s.annulus_pressure],
                ))
            }
            (Suspension::Traditional(t), _) | (Suspension::AntiRollBar(t, _), _) => {
                Ok(([C64::new(t.damping, 0.0); 2], zero, [zero; 2]))
            }
            (Suspension::Hiirs(_), None) => unreachable!("a HIIRS car always has its chain"),
        }
    }

    /// The full response at angular frequency `omega` (rad/s, > 0). Inlined across crates so
    /// the quadrature's integrand builds the (large) response in place instead of copying it.
    #[inline]
    pub fn frequency_response(&self, omega: f64) -> Result<FrequencyResponse, ModelError> {
        self.frequency_response_with(omega, None)
    }

    /// [`HalfCar::frequency_response`] with the HIIRS chain's [`SharedElements`] at `omega`
    /// given (bit for bit the same response; ignored by other suspensions). They must come
    /// from a chain that [`HydraulicChain::shares_elements_with`] this car's, at this `omega`.
    #[inline]
    pub fn frequency_response_with(
        &self,
        omega: f64,
        shared: Option<&SharedElements>,
    ) -> Result<FrequencyResponse, ModelError> {
        let (z, q, pressure) = self.strut(omega, shared)?;
        let tire = [
            C64::new(
                self.vehicle.left.tire_stiffness,
                omega * self.vehicle.left.tire_damping,
            ),
            C64::new(
                self.vehicle.right.tire_stiffness,
                omega * self.vehicle.right.tire_damping,
            ),
        ];
        let displacement = match self.path {
            SolverPath::Symmetric => self.solve_symmetric(omega, z, tire[0])?,
            SolverPath::General => self.solve_general(omega, z, tire)?,
        };
        let mut tire_load = [[C64::new(0.0, 0.0); 2]; 2];
        let mut strut_velocity = [[C64::new(0.0, 0.0); 2]; 2];
        let mut motor_flow = [[C64::new(0.0, 0.0); 2]; 2];
        let mut chamber_pressure = [[C64::new(0.0, 0.0); 2]; 4];
        let (b_l, b_r) = (self.geometry[0][3], -self.geometry[1][3]);
        for input in 0..2 {
            let h = |dof: usize| displacement[dof][input];
            tire_load[0][input] = tire[0] * (h(0) - if input == 0 { 1.0 } else { 0.0 });
            tire_load[1][input] = tire[1] * (h(1) - if input == 1 { 1.0 } else { 0.0 });
            // Compression g·y: g_l = [1, 0, −1, b_l], g_r = [0, 1, −1, −b_r].
            strut_velocity[0][input] = times_jw(omega, h(0) - h(2) + b_l * h(3));
            strut_velocity[1][input] = times_jw(omega, h(1) - h(2) - b_r * h(3));
            if q != C64::new(0.0, 0.0) || pressure != [C64::new(0.0, 0.0); 2] {
                motor_flow[0][input] = q * strut_velocity[0][input];
                motor_flow[1][input] = q * strut_velocity[1][input];
                for side in 0..2 {
                    for chamber in 0..2 {
                        chamber_pressure[2 * side + chamber][input] =
                            pressure[chamber] * strut_velocity[side][input];
                    }
                }
            }
        }
        finite_displacements(displacement.iter().flatten(), omega)?;
        Ok(FrequencyResponse {
            omega,
            displacement,
            tire_load,
            strut_velocity,
            strut_impedance: [(z[0] + z[1]) * 0.5; 2],
            modal_strut_impedance: z,
            motor_flow,
            chamber_pressure,
        })
    }

    /// The split's modal responses at `omega`, [`ModalResponse`]: the same values as
    /// [`HalfCar::frequency_response_with`] builds its response from, bit for bit. Refused
    /// (an error) for a car on the general path.
    #[inline]
    pub fn modal_response_with(
        &self,
        omega: f64,
        shared: Option<&SharedElements>,
    ) -> Result<ModalResponse, ModelError> {
        if self.path != SolverPath::Symmetric {
            return Err(ModelError::InvalidParameter {
                name: "vehicle",
                value: f64::NAN,
                expected: "a car on the symmetric solver path for the modal response",
            });
        }
        let (z, q, pressure) = self.strut(omega, shared)?;
        let tire = C64::new(
            self.vehicle.left.tire_stiffness,
            omega * self.vehicle.left.tire_damping,
        );
        let [bounce, roll] = self.solve_modes(omega, z, tire)?;
        // The single-track displacements (Y_s ± Y_a)/2 are finite when these are (short of
        // their sums overflowing).
        finite_displacements([bounce, roll].iter().flatten(), omega)?;
        let b_l = self.geometry[0][3];
        Ok(ModalResponse {
            omega,
            bounce,
            roll,
            tire,
            strut_velocity: [
                times_jw(omega, bounce[0] - bounce[1]),
                times_jw(omega, roll[0] + b_l * roll[1]),
            ],
            modal_strut_impedance: z,
            motor_flow_per_velocity: q,
            chamber_pressure_per_velocity: pressure,
        })
    }

    /// `[[w, y_b], [a, θ]]` of the split (the bounce and the roll sub-problem).
    #[inline]
    fn solve_modes(&self, omega: f64, z: [C64; 2], tire: C64) -> Result<[[C64; 2]; 2], ModelError> {
        let mut modal = [[C64::new(0.0, 0.0); 2]; 2];
        for (k, red) in self.reduced.iter().enumerate() {
            let z = z[k];
            let mut b = [[C64::new(0.0, 0.0); 2]; 2];
            for i in 0..2 {
                for j in 0..2 {
                    let damping = red.tire_damping[i][j] + z * red.strut[i][j];
                    b[i][j] =
                        dynamic_stiffness(omega, red.mass[i][j], damping, red.stiffness[i][j]);
                }
            }
            // Pᵀ F̄ ξ for ξ = (1, ±1): twice the tire force on the wheel coordinate.
            modal[k] = solve2_first(&b, 2.0 * tire).ok_or_else(|| singular(omega))?;
        }
        Ok(modal)
    }

    fn solve_symmetric(
        &self,
        omega: f64,
        z: [C64; 2],
        tire: C64,
    ) -> Result<[[C64; 2]; 4], ModelError> {
        let modal = self.solve_modes(omega, z, tire)?;
        let [w, yb] = modal[0];
        let [a, th] = modal[1];
        // Y_s = [w, w, y_b, 0], Y_a = [a, −a, 0, θ]; left input = (Y_s + Y_a)/2, right = (Y_s − Y_a)/2.
        let half = 0.5;
        Ok([
            [(w + a) * half, (w - a) * half],
            [(w - a) * half, (w + a) * half],
            [yb * half, yb * half],
            [th * half, -th * half],
        ])
    }

    fn solve_general(
        &self,
        omega: f64,
        z: [C64; 2],
        tire: [C64; 2],
    ) -> Result<[[C64; 2]; 4], ModelError> {
        let (direct, cross) = ((z[0] + z[1]) * 0.5, (z[0] - z[1]) * 0.5);
        let g = &self.geometry;
        let mut b = [[C64::new(0.0, 0.0); 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                let struts = g[0][i] * g[0][j] + g[1][i] * g[1][j];
                let coupled = g[0][i] * g[1][j] + g[1][i] * g[0][j];
                let damping = self.tire_damping[i][j] + direct * struts + cross * coupled;
                b[i][j] = dynamic_stiffness(omega, self.mass[i][j], damping, self.stiffness[i][j]);
            }
        }
        let mut rhs = [[C64::new(0.0, 0.0); 2]; 4];
        rhs[0][0] = tire[0];
        rhs[1][1] = tire[1];
        solve_dense(b, rhs).ok_or_else(|| singular(omega))
    }
}

/// `Ok` where every displacement of a response at `omega` is finite, else the model's error.
fn finite_displacements<'a>(
    mut displacements: impl Iterator<Item = &'a C64>,
    omega: f64,
) -> Result<(), ModelError> {
    if displacements.all(|z| z.re.is_finite() && z.im.is_finite()) {
        return Ok(());
    }
    Err(ModelError::NonFinite {
        what: "displacement response",
        frequency_hz: omega / (2.0 * PI),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{AntiRollBarParams, HiirsParams, TraditionalParams};

    /// A rigid roll of the whole car by `φ` — body rolled about its centre, both wheels and
    /// the road under them moving with it, `y = [−b_l φ, b_r φ, 0, φ]` — deflects no
    /// spring, strut or tire, so a physical anti-roll bar must give no force; the bar as
    /// printed in Eq. 14 does (`k_a (b_l + b_r)/l_a + k_a` per radian, about 7.1e4 N·m here).
    #[test]
    fn rigid_roll_twists_only_the_paper_bar() {
        use crate::params::BarGeometry;
        let vehicle = VehicleParams::default();
        let (b_l, b_r) = (vehicle.left.strut_distance, vehicle.right.strut_distance);
        let phi = 0.01;
        let y = [-b_l * phi, b_r * phi, 0.0, phi];
        let residual = |geometry| {
            let bar = AntiRollBarParams {
                geometry,
                ..AntiRollBarParams::default()
            };
            let car = HalfCar::new(
                vehicle,
                Suspension::AntiRollBar(TraditionalParams::default(), bar),
            )
            .unwrap();
            // Static force K y without the tires (the road rotates with the car).
            let mut f = [0.0f64; 4];
            for i in 0..4 {
                for j in 0..4 {
                    let tire = if i == j && i < 2 {
                        [vehicle.left.tire_stiffness, vehicle.right.tire_stiffness][i]
                    } else {
                        0.0
                    };
                    f[i] += (car.stiffness[i][j] - tire) * y[j];
                }
            }
            f.iter().map(|x| x.abs()).fold(0.0, f64::max)
        };
        let physical = residual(BarGeometry::Physical);
        let paper = residual(BarGeometry::Paper);
        assert!(physical < 1e-9, "{physical}");
        assert!(paper > 100.0, "{paper}");
    }

    fn suspensions() -> Vec<Suspension> {
        vec![
            Suspension::Traditional(TraditionalParams::default()),
            Suspension::AntiRollBar(TraditionalParams::default(), AntiRollBarParams::default()),
            Suspension::Hiirs(HiirsParams::default()),
        ]
    }

    #[test]
    fn symmetric_split_equals_general_solve() {
        for susp in suspensions() {
            let v = VehicleParams::default();
            let split = HalfCar::with_path(v, susp, SolverPath::Symmetric).unwrap();
            let general = HalfCar::with_path(v, susp, SolverPath::General).unwrap();
            for f in [0.5, 1.2, 3.6, 11.0, 17.0, 45.0, 80.0] {
                let w = 2.0 * PI * f;
                let a = split.frequency_response(w).unwrap();
                let b = general.frequency_response(w).unwrap();
                for i in 0..4 {
                    for j in 0..2 {
                        let (x, y) = (a.displacement[i][j], b.displacement[i][j]);
                        assert!(
                            (x - y).norm() <= 1e-10 * (1.0 + y.norm()),
                            "{susp:?} {f} {i}{j}"
                        );
                    }
                }
            }
        }
    }

    /// The modal response is what the single-track response is built from: its
    /// displacements are `(Y_s ± Y_a)/2` bit for bit, its strut velocities, motor flows and
    /// chamber pressures the modal ones combined, to rounding.
    #[test]
    fn modal_response_builds_the_single_track_one() {
        let v = VehicleParams::default();
        for susp in suspensions() {
            let car = HalfCar::new(v, susp).unwrap();
            for f in [0.5, 1.2, 3.6, 11.0, 17.0, 45.0, 80.0] {
                let omega = 2.0 * PI * f;
                let m = car.modal_response_with(omega, None).unwrap();
                let r = car.frequency_response(omega).unwrap();
                let ([w, yb], [a, th]) = (m.bounce, m.roll);
                assert_eq!(r.displacement[0], [(w + a) * 0.5, (w - a) * 0.5]);
                assert_eq!(r.displacement[2], [yb * 0.5, yb * 0.5]);
                assert_eq!(r.displacement[3], [th * 0.5, -th * 0.5]);
                assert_eq!(r.modal_strut_impedance, m.modal_strut_impedance);
                let [v_b, v_r] = m.strut_velocity;
                // Against the modal velocities' size (a single track's may cancel).
                let size = v_b.norm() + v_r.norm();
                let one = C64::new(1.0, 0.0);
                let close =
                    |x: C64, y: C64, gain: C64| (x - y).norm() <= 1e-14 * size * gain.norm();
                let left = [(v_b + v_r) * 0.5, (v_b - v_r) * 0.5];
                let right = [left[1], left[0]];
                let q = m.motor_flow_per_velocity;
                let [p1, p2] = m.chamber_pressure_per_velocity;
                for input in 0..2 {
                    assert!(close(left[input], r.strut_velocity[0][input], one), "{f}");
                    assert!(close(right[input], r.strut_velocity[1][input], one), "{f}");
                    assert!(close(q * left[input], r.motor_flow[0][input], q), "{f}");
                    assert!(
                        close(p1 * left[input], r.chamber_pressure[0][input], p1),
                        "{f}"
                    );
                    assert!(
                        close(p2 * right[input], r.chamber_pressure[3][input], p2),
                        "{f}"
                    );
                    let xi = if input == 0 { 1.0 } else { 0.0 };
                    let load = m.tire * (r.displacement[0][input] - xi);
                    assert_eq!(load, r.tire_load[0][input]);
                }
            }
        }
    }

    /// A rigid lift of the whole car (wheels, body together) compresses no strut; at zero
    /// frequency the car follows a uniform road lift exactly: `H → [1,1,1,0]` per unit
    /// in-phase input, and a rigid roll does the same for the anti-phase input for TS.
    #[test]
    fn static_limit_follows_the_road() {
        let car = HalfCar::new(
            VehicleParams::default(),
            Suspension::Traditional(TraditionalParams::default()),
        )
        .unwrap();
        let r = car.frequency_response(1e-4).unwrap();
        let b = 0.825;
        // ξ_l = 1: wheels (1, 0) by the tires' static deflection ≈ rigid roll about the right wheel.
        let bounce = r.displacement[2][0] + r.displacement[2][1];
        assert!((bounce - 1.0).norm() < 1e-6);
        let roll = r.displacement[3][0] - r.displacement[3][1];
        // Rigid roll: θ = (ξ_r − ξ_l)/(b_l + b_r) per unit anti-phase (1, −1) input: −2/(2b).
        assert!((roll + 1.0 / b).norm() < 1e-6, "{roll}");
    }

    fn modal_strut() -> PassiveStrut {
        use crate::passive::{InerterDamper, MaxwellBranch, PassiveNetwork};
        let bounce = PassiveNetwork {
            damping: 1800.0,
            maxwell: vec![MaxwellBranch {
                stiffness: 4e4,
                damping: 2500.0,
            }],
            inertance: 30.0,
            series: InerterDamper {
                inertance: 80.0,
                damping: 1500.0,
            },
        };
        PassiveStrut::modal(bounce, PassiveNetwork::damper(4200.0), 3e4)
    }

    /// The coupled strut pair splits exactly into bounce and roll, like the HIIRS.
    #[test]
    fn passive_modal_strut_split_equals_general_solve() {
        let v = VehicleParams::default();
        let split = HalfCar::with_passive_path(v, modal_strut(), SolverPath::Symmetric).unwrap();
        let general = HalfCar::with_passive_path(v, modal_strut(), SolverPath::General).unwrap();
        for f in [0.5, 1.2, 3.6, 11.0, 45.0] {
            let w = 2.0 * PI * f;
            let (a, b) = (
                split.frequency_response(w).unwrap(),
                general.frequency_response(w).unwrap(),
            );
            for i in 0..4 {
                for j in 0..2 {
                    let (x, y) = (a.displacement[i][j], b.displacement[i][j]);
                    assert!((x - y).norm() <= 1e-10 * (1.0 + y.norm()), "{f} {i}{j}");
                }
            }
        }
    }

    /// A per-side network reduced to a damper is the TS, bit for bit; a pure roll spring
    /// on the anti-phase compression loads roll like the ARB's `2 b² k` and leaves bounce.
    #[test]
    fn passive_damper_is_the_traditional_suspension() {
        use crate::passive::PassiveNetwork;
        let v = VehicleParams::default();
        let ts = HalfCar::new(
            v,
            Suspension::Traditional(TraditionalParams { damping: 2500.0 }),
        )
        .unwrap();
        let net = HalfCar::with_passive(v, PassiveStrut::per_side(PassiveNetwork::damper(2500.0)))
            .unwrap();
        for f in [0.5, 1.2, 9.0] {
            let w = 2.0 * PI * f;
            let (a, b) = (
                ts.frequency_response(w).unwrap(),
                net.frequency_response(w).unwrap(),
            );
            assert_eq!(a.displacement, b.displacement);
        }
        let spring = PassiveStrut::modal(
            PassiveNetwork::damper(2500.0),
            PassiveNetwork::damper(2500.0),
            5e4,
        );
        let rolled = HalfCar::with_passive(v, spring).unwrap();
        let w = 2.0 * PI * 1e-4;
        let (a, b) = (
            ts.frequency_response(w).unwrap(),
            rolled.frequency_response(w).unwrap(),
        );
        // Same static bounce: the roll spring takes no part in the in-phase mode.
        assert!((a.displacement[2][0] - b.displacement[2][0]).norm() < 1e-9);
        let w = 2.0 * PI * 1.5;
        let (a, b) = (
            ts.frequency_response(w).unwrap(),
            rolled.frequency_response(w).unwrap(),
        );
        let bounce = |r: &FrequencyResponse| r.displacement[2][0] + r.displacement[2][1];
        let roll = |r: &FrequencyResponse| r.displacement[3][0] - r.displacement[3][1];
        assert!((bounce(&a) - bounce(&b)).norm() < 1e-12);
        assert!((roll(&a) - roll(&b)).norm() > 1e-3 * roll(&a).norm());
    }

    #[test]
    fn asymmetric_car_takes_the_general_path() {
        let mut v = VehicleParams::default();
        v.right.strut_distance = 0.9;
        let car = HalfCar::new(v, Suspension::Traditional(TraditionalParams::default())).unwrap();
        assert_eq!(car.path(), SolverPath::General);
        assert!(HalfCar::with_path(
            v,
            Suspension::Traditional(TraditionalParams::default()),
            SolverPath::Symmetric
        )
        .is_err());
    }

    #[test]
    fn bad_parameters_are_errors() {
        let v = VehicleParams {
            sprung_mass: 0.0,
            ..VehicleParams::default()
        };
        assert!(HalfCar::new(v, Suspension::Traditional(TraditionalParams::default())).is_err());
        let h = HiirsParams {
            rod_diameter_ratio: 1.0,
            ..HiirsParams::default()
        };
        assert!(HalfCar::new(VehicleParams::default(), Suspension::Hiirs(h)).is_err());
        let h = HiirsParams {
            bulk_modulus: f64::NAN,
            ..HiirsParams::default()
        };
        assert!(HalfCar::new(VehicleParams::default(), Suspension::Hiirs(h)).is_err());
    }
}
