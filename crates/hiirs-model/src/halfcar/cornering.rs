//! The roll plane driven by a lateral acceleration on a flat road (docs/model.md §11): the
//! roll moment `M h a_y` on the `θ` equation, gravity's `−M g h` on `K[θ, θ]` (in cornering
//! only), the tire loads with the geometric load transfer through the roll axis, and the
//! struts' static stiffness `lim_{ω→0} jω z(jω)` for the steady state.
//!
//! Per unit lateral acceleration (m/s²) the dynamic stiffness is `B_c(s) = B(s) − M g h e_θ e_θᵀ`
//! and the load `M h e_θ`. On a symmetric car the load lies in the anti-phase subspace
//! `y = [a, −a, 0, θ]`, so only the roll sub-problem of the split (docs/model.md §1) is solved.

use super::{dynamic_stiffness, singular, HalfCar, SolverPath};
use crate::complex2::{solve2, solve_dense};
use crate::cornering::STANDARD_GRAVITY;
use crate::{ModelError, C64};

/// The frequency at which the struts' static stiffness is first read, Hz, and the factor
/// by which it is lowered until the reading settles.
const STATIC_LIMIT_START_HZ: f64 = 1e-2;
const STATIC_LIMIT_STEP: f64 = 10.0;
/// Lowest frequency tried, Hz: far below the slowest hydraulic time constant of any design
/// in the paper's ranges (a motor resistance of 1e12 Pa·s/m³ across an accumulator of
/// 1e-8 m³/Pa, 1e4 s); a limit that has not settled by then is not a limit.
const STATIC_LIMIT_FLOOR_HZ: f64 = 1e-12;
/// Change between two extrapolated readings (against the car's spring stiffness) at which
/// the limit has settled.
const STATIC_LIMIT_TOLERANCE: f64 = 1e-10;

/// Response of the half-car at one angular frequency to a unit lateral acceleration
/// (1 m/s², `a_y > 0` towards the right, docs/model.md §11) on a flat road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralResponse {
    /// Angular frequency, rad/s (0: the steady state).
    pub omega: f64,
    /// `[y_wl, y_wr, y_b, θ]` per unit `a_y`: m/(m/s²) and rad/(m/s²).
    pub displacement: [C64; 4],
    /// The roll angle `θ` per unit `a_y`, rad/(m/s²) (positive towards the outside of the
    /// turn, the left).
    pub roll: C64,
    /// Lateral load transfer `ΔN = (N_l − N_r)/2` per unit `a_y`, N/(m/s²): the tires'
    /// deflection part plus the geometric part through the roll axis.
    pub load_transfer: C64,
    /// The geometric part of the load transfer, `M h_rc / (b_l + b_r)`, N/(m/s²).
    pub geometric_load_transfer: f64,
}

impl HalfCar {
    /// The struts' static stiffness `[k_b, k_r]`, N/m per strut, met by the in-phase and the
    /// anti-phase strut compressions: `lim_{ω→0} jω z(jω)` of each modal impedance
    /// (docs/model.md §11). Zero for the TS and ARB dampers; for a passive network its roll
    /// spring (every other branch has a damper or an inerter in series); for the HIIRS chain
    /// (the accumulators' gas and the oil seen through the rod volumes) and the equivalent
    /// struts the limit is read at frequencies lowered tenfold from 0.01 Hz: the impedances
    /// are analytic in `s`, so `Re jω z = k₀ + k₂ ω² + O(ω⁴)` and each pair of readings is
    /// extrapolated to `ω = 0` (Richardson); the limit is the first extrapolation that agrees
    /// with the one before to 1e-10 of the car's spring stiffness, an error if none does
    /// above 1e-12 Hz.
    pub fn static_strut_stiffness(&self) -> Result<[f64; 2], ModelError> {
        if let Some(p) = &self.passive {
            return Ok([0.0, p.roll_stiffness]);
        }
        if self.chain.is_none() && self.equivalent.is_none() {
            return Ok([0.0; 2]);
        }
        let scale = self.vehicle.left.spring_stiffness + self.vehicle.right.spring_stiffness;
        let ratio = STATIC_LIMIT_STEP * STATIC_LIMIT_STEP;
        let mut f = STATIC_LIMIT_START_HZ;
        let mut reading = self.strut_stiffness_at(2.0 * std::f64::consts::PI * f)?;
        let mut estimate: Option<[f64; 2]> = None;
        while f > STATIC_LIMIT_FLOOR_HZ {
            f /= STATIC_LIMIT_STEP;
            let next = self.strut_stiffness_at(2.0 * std::f64::consts::PI * f)?;
            let extrapolated: [f64; 2] =
                std::array::from_fn(|m| next[m] + (next[m] - reading[m]) / (ratio - 1.0));
            if let Some(before) = estimate {
                let settled = extrapolated
                    .iter()
                    .zip(&before)
                    .all(|(a, b)| (a - b).abs() <= STATIC_LIMIT_TOLERANCE * scale);
                if settled {
                    return Ok(extrapolated);
                }
            }
            reading = next;
            estimate = Some(extrapolated);
        }
        Err(ModelError::NonFinite {
            what: "static strut stiffness (its low-frequency limit does not settle)",
            frequency_hz: f,
        })
    }

    /// `Re(jω z(jω)) = −ω Im z` of both modal impedances at `omega`.
    fn strut_stiffness_at(&self, omega: f64) -> Result<[f64; 2], ModelError> {
        let (z, _, _) = self.strut(omega, None)?;
        Ok(z.map(|z| -omega * z.im))
    }

    /// The response to a unit lateral acceleration at `omega` (rad/s, ≥ 0): the roll
    /// moment `M h` on `θ` against the dynamic stiffness with the gravity term, the struts
    /// entering as `jω z(jω)`; at `omega = 0` the steady state, the struts entering with
    /// [`HalfCar::static_strut_stiffness`]. The steady state is refused when the roll
    /// stiffness does not hold the centre of gravity's weight (`M g h` at or above it).
    pub fn lateral_response(&self, omega: f64) -> Result<LateralResponse, ModelError> {
        if !(omega.is_finite() && omega >= 0.0) {
            return Err(ModelError::InvalidParameter {
                name: "omega",
                value: omega,
                expected: "an angular frequency >= 0 rad/s",
            });
        }
        let strut = if omega == 0.0 {
            self.static_strut_stiffness()?.map(|k| C64::new(k, 0.0))
        } else {
            let (z, _, _) = self.strut(omega, None)?;
            z.map(|z| C64::new(0.0, omega) * z)
        };
        let displacement = match self.path {
            SolverPath::Symmetric => self.lateral_symmetric(omega, strut[1])?,
            SolverPath::General => self.lateral_general(omega, strut)?,
        };
        if displacement
            .iter()
            .any(|z| !(z.re.is_finite() && z.im.is_finite()))
        {
            return Err(ModelError::NonFinite {
                what: "lateral-acceleration response",
                frequency_hz: omega / (2.0 * std::f64::consts::PI),
            });
        }
        Ok(self.with_loads(omega, displacement))
    }

    /// The steady roll angle per lateral acceleration, deg/g (`g` = [`STANDARD_GRAVITY`]):
    /// the static solve of the stiffness with the gravity term (docs/model.md §11).
    pub fn roll_gradient(&self) -> Result<f64, ModelError> {
        let steady = self.lateral_response(0.0)?;
        Ok(steady.roll.re.to_degrees() * STANDARD_GRAVITY)
    }

    /// `M g h`, the gravity term's negative roll stiffness, N·m/rad.
    fn gravity_roll_stiffness(&self) -> f64 {
        self.vehicle.sprung_mass * STANDARD_GRAVITY * self.vehicle.cg_height_above_roll_axis
    }

    /// `M h`, the roll moment per unit lateral acceleration, N·m/(m/s²).
    fn roll_moment(&self) -> f64 {
        self.vehicle.sprung_mass * self.vehicle.cg_height_above_roll_axis
    }

    /// The roll sub-problem `[a, θ]` of the split, `y = [a, −a, 0, θ]`, with `strut` the
    /// anti-phase strut term (`jω z_r`, or the static `k_r`).
    fn lateral_symmetric(&self, omega: f64, strut: C64) -> Result<[C64; 4], ModelError> {
        let red = &self.reduced[1];
        let mut b = [[C64::new(0.0, 0.0); 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                b[i][j] = dynamic_stiffness(
                    omega,
                    red.mass[i][j],
                    C64::new(red.tire_damping[i][j], 0.0),
                    red.stiffness[i][j],
                ) + strut * red.strut[i][j];
            }
        }
        b[1][1] -= self.gravity_roll_stiffness();
        if omega == 0.0 {
            self.check_holds_its_weight(&b)?;
        }
        let zero = C64::new(0.0, 0.0);
        let [a, theta] =
            solve2(&b, [zero, C64::new(self.roll_moment(), 0.0)]).ok_or_else(|| singular(omega))?;
        Ok([a, -a, zero, theta])
    }

    /// The general 4×4 solve with the modal strut terms `[bounce, roll]`.
    fn lateral_general(&self, omega: f64, strut: [C64; 2]) -> Result<[C64; 4], ModelError> {
        let (direct, cross) = ((strut[0] + strut[1]) * 0.5, (strut[0] - strut[1]) * 0.5);
        let g = &self.geometry;
        let mut b = [[C64::new(0.0, 0.0); 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                let struts = g[0][i] * g[0][j] + g[1][i] * g[1][j];
                let coupled = g[0][i] * g[1][j] + g[1][i] * g[0][j];
                b[i][j] = dynamic_stiffness(
                    omega,
                    self.mass[i][j],
                    C64::new(self.tire_damping[i][j], 0.0),
                    self.stiffness[i][j],
                ) + direct * struts
                    + cross * coupled;
            }
        }
        b[3][3] -= self.gravity_roll_stiffness();
        if omega == 0.0 {
            self.check_holds_its_weight(&b)?;
        }
        let mut rhs = [[C64::new(0.0, 0.0); 1]; 4];
        rhs[3][0] = C64::new(self.roll_moment(), 0.0);
        let y = solve_dense(b, rhs).ok_or_else(|| singular(omega))?;
        Ok(y.map(|row| row[0]))
    }

    /// `Ok` when the static stiffness with the gravity term is positive definite (its real
    /// part: the static one is real), so the car has a steady roll; otherwise the centre of
    /// gravity's height is too large for the roll stiffness, an input error naming it.
    fn check_holds_its_weight<const N: usize>(&self, b: &[[C64; N]; N]) -> Result<(), ModelError> {
        if positive_definite(b.map(|row| row.map(|z| z.re))) {
            return Ok(());
        }
        Err(ModelError::InvalidParameter {
            name: "vehicle.cg_height_above_roll_axis",
            value: self.vehicle.cg_height_above_roll_axis,
            expected: "a centre of gravity low enough that the roll stiffness holds its weight \
                       (M g h below the car's roll stiffness, docs/model.md §11)",
        })
    }

    /// The tire loads of the displacements: `N_j = −(k_tj + jω c_tj) y_wj` on the flat road,
    /// plus `± M h_rc / (b_l + b_r)` through the roll axis (+ on the left, the outside).
    fn with_loads(&self, omega: f64, displacement: [C64; 4]) -> LateralResponse {
        let (l, r) = (&self.vehicle.left, &self.vehicle.right);
        let tire_l = C64::new(l.tire_stiffness, omega * l.tire_damping);
        let tire_r = C64::new(r.tire_stiffness, omega * r.tire_damping);
        let (n_l, n_r) = (-(tire_l * displacement[0]), -(tire_r * displacement[1]));
        let geometric = self.vehicle.sprung_mass * self.vehicle.roll_centre_height
            / (l.strut_distance + r.strut_distance);
        LateralResponse {
            omega,
            displacement,
            roll: displacement[3],
            load_transfer: (n_l - n_r) * 0.5 + geometric,
            geometric_load_transfer: geometric,
        }
    }
}

/// Whether the real symmetric matrix `m` is positive definite: every pivot of its Cholesky
/// factorisation positive.
fn positive_definite<const N: usize>(mut m: [[f64; N]; N]) -> bool {
    for k in 0..N {
        let pivot = m[k][k];
        if !(pivot > 0.0 && pivot.is_finite()) {
            return false;
        }
        for i in k + 1..N {
            let factor = m[i][k] / pivot;
            for j in k + 1..N {
                m[i][j] -= factor * m[k][j];
            }
        }
    }
    true
}

#[cfg(test)]
mod tests;
