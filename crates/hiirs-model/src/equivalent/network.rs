//! The lumped hydraulic network of one circuit (docs/nonlinear.md, "HIIRS hydraulics";
//! docs/model.md §10): each chamber's path to its rectifier's valve, the HP and LP manifolds
//! with their accumulators and the motor between them, the accumulators' statistically
//! linearised compliances, and the midpoint rule over the Lorentzian spectrum that the
//! rectified flow's fluctuation is given.

use std::f64::consts::{FRAC_2_PI, PI};

use super::mean::{bracket_outwards, root_within, Bracket, MeanState};
use crate::complex2::Mat2;
use crate::gaussian;
use crate::{HiirsParams, C64};

/// The per-chamber path from the chamber to its rectifier's valve: chamber compliance, pipe,
/// node compliance, open valve.
#[derive(Debug, Clone, Copy)]
pub(super) struct ChamberPath {
    chamber_compliance: f64,
    node_compliance: f64,
    pipe_resistance: f64,
    pipe_inertance: f64,
    valve_resistance: f64,
}

impl ChamberPath {
    /// The path's transfer matrix from the valve's far side to the chamber, state
    /// `[pressure; flow towards the valve]`: the product `chamber · pipe · node · valve` of
    /// `[[1, 0], [s C_c, 1]]`, `[[1, R_p + s L_p], [0, 1]]`, `[[1, 0], [s C_n, 1]]` and
    /// `[[1, R_v], [0, 1]]`, multiplied out (the products by their ones and zeros are exact,
    /// so this is the full product's value).
    #[inline]
    pub(super) fn transfer(&self, s: C64) -> Mat2 {
        let node = s * self.node_compliance;
        let chamber = s * self.chamber_compliance;
        let pipe = self.pipe_resistance + s * self.pipe_inertance;
        let rv = self.valve_resistance;
        // node · valve = [[1, R_v], [s C_n, s C_n R_v + 1]]; pipe · that:
        let outlet = node * rv + 1.0;
        let a = 1.0 + pipe * node;
        let b = rv + pipe * outlet;
        Mat2::new(a, b, chamber * a + node, chamber * b + outlet)
    }
}

/// A chamber path at one frequency with its valve's far side loaded by `Z` (pressure per
/// unit flow), from the path's transfer matrix `T`: the chamber's pressure per unit flow out
/// of it, `(T11 Z + T12)/(T21 Z + T22)`; its part across the path (the chamber's pressure
/// less the pressure beyond the valve), `((T11 − 1) Z + T12)/(T21 Z + T22)`; and the flow
/// through the valve per unit flow out of the chamber, `1/(T21 Z + T22)`.
#[derive(Debug, Clone, Copy)]
pub(super) struct LoadedPath {
    pub(super) pressure: C64,
    pub(super) across: C64,
    pub(super) delivered: C64,
}

impl LoadedPath {
    #[inline(always)]
    pub(super) fn new(t: &Mat2, load: C64) -> Self {
        let den = t.c * load + t.d;
        LoadedPath {
            pressure: (t.a * load + t.b) / den,
            across: ((t.a - 1.0) * load + t.b) / den,
            delivered: 1.0 / den,
        }
    }
}

/// The manifold network of one circuit: HP and LP nodes (fluid and accumulator), the motor
/// between them.
#[derive(Debug, Clone, Copy)]
pub(super) struct Manifolds {
    pub(super) fluid_compliance: [f64; 2],
    pub(super) accumulator_compliance: [f64; 2],
    pub(super) accumulator_valve: f64,
    pub(super) motor_resistance: f64,
    pub(super) motor_inertance: f64,
}

impl Manifolds {
    fn node_admittance(&self, s: C64, node: usize) -> C64 {
        let sc = s * self.accumulator_compliance[node];
        s * self.fluid_compliance[node] + sc / (1.0 + sc * self.accumulator_valve)
    }

    fn motor_admittance(&self, s: C64) -> C64 {
        1.0 / (self.motor_resistance + s * self.motor_inertance)
    }

    /// `D` per unit flow pumped from LP to HP (the rectified flow):
    /// `1/(Y_M + Y_H Y_L/(Y_H + Y_L))`; the motor's resistance at `s = 0`.
    pub(super) fn difference_per_flow(&self, s: C64) -> C64 {
        // Exact zero tests on the parts, not `norm()`: its `hypot` is a tenth of the cost.
        if s.re == 0.0 && s.im == 0.0 {
            return C64::new(self.motor_resistance, 0.0);
        }
        let (yh, yl) = (self.node_admittance(s, 0), self.node_admittance(s, 1));
        Self::difference_from(yh, yl, self.motor_admittance(s))
    }

    /// [`Manifolds::difference_per_flow`] at an `s ≠ 0` from the HP and LP nodes' and the
    /// motor's admittances there.
    #[inline]
    fn difference_from(yh: C64, yl: C64, ym: C64) -> C64 {
        let sum = yh + yl;
        let series = if sum.re == 0.0 && sum.im == 0.0 {
            C64::new(0.0, 0.0)
        } else {
            yh * yl / sum
        };
        1.0 / (ym + series)
    }

    /// Fraction of the pumped flow's fluctuation that passes the motor, `Y_M D`.
    pub(super) fn motor_share(&self, s: C64) -> C64 {
        self.motor_admittance(s) * self.difference_per_flow(s)
    }

    /// `S` per unit flow into both manifolds (the rod's volume):
    /// `(Y_H + Y_L + 4 Y_M) / (2 (Y_H Y_L + Y_M (Y_H + Y_L)))`.
    pub(super) fn common_per_flow(&self, s: C64) -> C64 {
        let (yh, yl, ym) = (
            self.node_admittance(s, 0),
            self.node_admittance(s, 1),
            self.motor_admittance(s),
        );
        (yh + yl + 4.0 * ym) / (2.0 * (yh * yl + ym * (yh + yl)))
    }
}

/// `∫ g(jω) dΦ(ω)` over the one-sided Lorentzian spectrum of correlation time `tau`,
/// `dΦ = (2/π) τ dω/(1 + ω²τ²)`: with `ω = tan θ / τ`, `(2/π) ∫₀^{π/2} g dθ` by a 32-point
/// midpoint rule. The rectified flow's fluctuation is given this spectrum, its correlation
/// time that of the velocity, `1/ω₀` (docs/model.md §10).
pub(super) fn lorentzian_mean_square(tau: f64, g: impl Fn(C64) -> f64) -> f64 {
    lorentzian_sum(
        lorentzian_nodes()
            .iter()
            .map(|node| g(C64::new(0.0, node / tau))),
    )
}

/// The midpoint rule of [`lorentzian_mean_square`] from the values at its nodes, in order.
fn lorentzian_sum(values: impl Iterator<Item = f64>) -> f64 {
    let sum: f64 = values.sum();
    FRAC_2_PI * sum * LORENTZIAN_STEP
}

/// Points of the midpoint rule over `θ ∈ [0, π/2]` of the Lorentzian averages.
const LORENTZIAN_POINTS: usize = 32;
/// Its step, `π/(2·LORENTZIAN_POINTS)`.
pub(super) const LORENTZIAN_STEP: f64 = 0.5 * PI / LORENTZIAN_POINTS as f64;

/// The rule's nodes `tan((i + ½)h)`, computed once: every strut evaluates them, and `tan`
/// is a twentieth of the equivalent model's cost.
pub(super) fn lorentzian_nodes() -> &'static [f64; LORENTZIAN_POINTS] {
    static NODES: std::sync::OnceLock<[f64; LORENTZIAN_POINTS]> = std::sync::OnceLock::new();
    NODES.get_or_init(|| std::array::from_fn(|i| ((i as f64 + 0.5) * LORENTZIAN_STEP).tan()))
}

/// The accumulators' statistically linearised compliances: the gas law's compliance where
/// the manifold's pressure is above the pre-charge, none where the accumulator is empty,
/// weighted by the probability `Φ((p̄ − P_p)/σ_p)` that the pressure, Gaussian about its mean
/// with the standard deviation `σ_p = σ_D/2` of half the manifolds' pressure difference, is
/// above it (`E[dV/dp]`, the equivalent gain of the piecewise gas volume). `σ_D` depends on
/// the compliances: `σ_p` is the fixed point of [`FillingRule::sigma_after`], the root of
/// `ln σ − ln G(σ)`, bracketed outwards from `near` (the `σ_p` of a nearby strut) or else from
/// the accumulators always holding oil, and closed to [`FILLING_TOLERANCE`] by the Illinois
/// method. (The plain iteration contracts by only about 0.6 a pass at the defaults, and where
/// an accumulator is empty its map is steep enough to cycle for ever between a stiff and a
/// soft circuit.) Leaves the compliances in `manifolds`; returns them and `σ_p`.
pub(super) fn filling_compliance(
    manifolds: &mut Manifolds,
    mean: &MeanState,
    fluctuation: f64,
    tau: f64,
    near: Option<f64>,
) -> ([f64; 2], f64) {
    let mut rule = FillingRule::new(manifolds, mean, fluctuation, tau);
    let start = match near.filter(|s| s.is_finite() && *s > 0.0) {
        Some(s) => s,
        None => rule.sigma_at(manifolds, mean.gas_compliance),
    };
    if !(start.is_finite() && start > 0.0) {
        // No fluctuation: the accumulators take what they hold at their mean pressures.
        manifolds.accumulator_compliance = mean.gas_compliance;
        return (mean.gas_compliance, 0.0);
    }
    let mut residual = |u: f64| u - rule.sigma_after(manifolds, u.exp()).ln();
    let u0 = start.ln();
    let (lo, hi) = (u0 - FILLING_RANGE, u0 + FILLING_RANGE);
    // The plain step's length sets the first: where `G` falls or rises gently the root lies
    // within one and a half of it.
    let r0 = residual(u0);
    let step = (1.5 * r0.abs()).max(FILLING_TOLERANCE);
    let u = match bracket_outwards(&mut residual, lo, hi, (u0, r0), step) {
        Bracket::Root(a, b) => root_within(&mut residual, a, b, FILLING_TOLERANCE),
        Bracket::AboveLower => lo,
        Bracket::AtUpper => hi,
    };
    let sigma = u.exp();
    let compliance = rule.compliance(sigma);
    manifolds.accumulator_compliance = compliance;
    (compliance, sigma)
}

/// Tolerance of `ln σ_p` at which the accumulators' filling compliances are settled.
const FILLING_TOLERANCE: f64 = 1e-10;
/// The search for `σ_p` spans this many e-folds either side of its start.
const FILLING_RANGE: f64 = 30.0;

/// `σ_D` over the Lorentzian rule for given accumulator compliances: the rule's frequencies,
/// the motor's admittance there, and each node's admittance for the compliance it was last
/// computed at (only the accumulators' compliances change between evaluations).
struct FillingRule {
    nodes: [C64; LORENTZIAN_POINTS],
    motor: [C64; LORENTZIAN_POINTS],
    admittance: [[C64; LORENTZIAN_POINTS]; 2],
    admittance_at: [f64; 2],
    fluctuation: f64,
    gas_compliance: [f64; 2],
    distance: [f64; 2],
}

impl FillingRule {
    fn new(manifolds: &Manifolds, mean: &MeanState, fluctuation: f64, tau: f64) -> Self {
        let zero = C64::new(0.0, 0.0);
        let (mut nodes, mut motor) = ([zero; LORENTZIAN_POINTS], [zero; LORENTZIAN_POINTS]);
        for (i, node) in lorentzian_nodes().iter().enumerate() {
            nodes[i] = C64::new(0.0, node / tau);
            motor[i] = manifolds.motor_admittance(nodes[i]);
        }
        FillingRule {
            nodes,
            motor,
            admittance: [[zero; LORENTZIAN_POINTS]; 2],
            admittance_at: [f64::NAN; 2],
            fluctuation,
            gas_compliance: mean.gas_compliance,
            distance: [0, 1].map(|k| mean.pressure[k] - mean.precharge[k]),
        }
    }

    /// The compliances `gas · Φ((p̄ − P_p)/σ_p)` for `σ_p = sigma`.
    fn compliance(&self, sigma: f64) -> [f64; 2] {
        [0, 1].map(|k| {
            self.gas_compliance[k] * gaussian::normal_cdf(self.distance[k] / sigma.max(1e-12))
        })
    }

    /// `σ_p` that the compliances for `σ_p = sigma` give.
    fn sigma_after(&mut self, manifolds: &mut Manifolds, sigma: f64) -> f64 {
        self.sigma_at(manifolds, self.compliance(sigma))
    }

    /// `σ_p = σ_D/2` with the accumulators' compliances `compliance`.
    fn sigma_at(&mut self, manifolds: &mut Manifolds, compliance: [f64; 2]) -> f64 {
        manifolds.accumulator_compliance = compliance;
        for k in 0..2 {
            if compliance[k].to_bits() != self.admittance_at[k].to_bits() {
                for (y, s) in self.admittance[k].iter_mut().zip(&self.nodes) {
                    *y = manifolds.node_admittance(*s, k);
                }
                self.admittance_at[k] = compliance[k];
            }
        }
        let (a, m) = (&self.admittance, &self.motor);
        let d_var = self.fluctuation
            * lorentzian_sum(
                (0..LORENTZIAN_POINTS)
                    .map(|i| Manifolds::difference_from(a[0][i], a[1][i], m[i]).norm_sqr()),
            );
        0.5 * d_var.sqrt()
    }
}

/// `(R_M, L_M)` of the motor–generator, `Z_M = R_M + s L_M` (docs/model.md §4).
pub(super) fn motor_constants(h: &HiirsParams) -> (f64, f64) {
    let two_pi_sq = 4.0 * PI * PI;
    let gain = h.volumetric_efficiency / (h.motor_displacement.powi(2) * h.mechanical_efficiency);
    (
        two_pi_sq * h.emf_constant * h.torque_constant * gain
            / (h.external_resistance + h.internal_resistance),
        two_pi_sq * h.rotor_inertia * gain,
    )
}

/// The nonlinear model's lumped path of a chamber of piston area `area`: the chamber with half
/// the pipe's volume, the pipe's inertance and Poiseuille resistance, the other half of the
/// pipe's volume at the rectifier node, the open check valve.
pub(super) fn chamber_path(h: &HiirsParams, area: f64, compressibility: f64) -> ChamberPath {
    let ap = h.pipe_area();
    let half_pipe = 0.5 * ap * h.pipe_length;
    let r = 0.5 * h.pipe_diameter;
    ChamberPath {
        chamber_compliance: (area * h.chamber_length + half_pipe) * compressibility,
        node_compliance: half_pipe * compressibility,
        pipe_resistance: 8.0 * h.fluid_density * h.kinematic_viscosity * h.pipe_length
            / (PI * r.powi(4)),
        pipe_inertance: h.fluid_density * h.pipe_length / ap,
        valve_resistance: h.check_valve_resistance,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The accumulators' filling fixed point: `σ_p = G(σ_p)` within 1e-9, the same from the
    /// start without a hint and from hints a factor 100 either side, in an atmospheric circuit
    /// whose HP accumulator is empty (pre-charge 3 MPa, mean 0.43 MPa) and whose LP one sits
    /// half a pre-charge below it, where the plain iteration cycles for ever between a stiff
    /// and a soft circuit (asserted), and with both accumulators above their pre-charges.
    #[test]
    fn the_filling_compliance_is_the_fixed_point_from_any_start() {
        let manifolds = Manifolds {
            fluid_compliance: [3.06e-13, 2.66e-12],
            accumulator_compliance: [0.0; 2],
            accumulator_valve: 1.7e9,
            motor_resistance: 1.02e12,
            motor_inertance: 3.95e7,
        };
        let empty = MeanState {
            pressure: [4.25e5, 5.18e4],
            precharge: [3e6, 1e5],
            gas_compliance: [4.76e-10, 1.43e-8],
            motor_flow: 0.0,
            saturation: 1.0,
        };
        let holding = MeanState {
            precharge: [3e5, 1e4],
            ..empty
        };
        let (fluctuation, tau) = (9.19e-8, 1.0 / 60.0);
        for (case, mean) in [("empty", empty), ("holding", holding)] {
            let mut m = manifolds;
            let (_, sigma) = filling_compliance(&mut m, &mean, fluctuation, tau, None);
            let mut rule = FillingRule::new(&m, &mean, fluctuation, tau);
            let again = rule.sigma_after(&mut m, sigma);
            assert!(
                (again - sigma).abs() <= 1e-9 * sigma,
                "{case}: {sigma} -> {again}"
            );
            for hint in [0.01 * sigma, 100.0 * sigma] {
                let (_, from) = filling_compliance(&mut m, &mean, fluctuation, tau, Some(hint));
                assert!(
                    (from - sigma).abs() <= 1e-9 * sigma,
                    "{case}: {from} against {sigma}"
                );
            }
            let mut plain = rule.sigma_at(&mut m, mean.gas_compliance);
            for _ in 0..40 {
                plain = rule.sigma_after(&mut m, plain);
            }
            let step = (rule.sigma_after(&mut m, plain) - plain).abs() / plain;
            if case == "empty" {
                assert!(step > 0.5, "the plain iteration settles after all: {step}");
            }
        }
    }

    /// The chamber path's transfer matrix multiplied out is the product of its four
    /// elements' matrices, to the last bit, across the band and on the chamber paths of
    /// small and large bores and pipes.
    #[test]
    fn the_transfer_matrix_is_the_product_of_the_elements() {
        for (bore, pipe) in [(0.05, 0.02), (0.01, 0.03), (0.07, 0.01)] {
            let h = HiirsParams {
                cylinder_bore: bore,
                pipe_diameter: pipe,
                ..HiirsParams::default()
            };
            let path = chamber_path(&h, h.piston_area(), 1.0 / h.bulk_modulus);
            for f in [0.05, 0.7, 3.0, 11.0, 40.0, 95.0, 1e3] {
                let s = C64::new(0.0, 2.0 * PI * f);
                let (one, zero) = (C64::new(1.0, 0.0), C64::new(0.0, 0.0));
                let valve = Mat2::new(one, C64::new(path.valve_resistance, 0.0), zero, one);
                let node = Mat2::new(one, zero, s * path.node_compliance, one);
                let pipe = path.pipe_resistance + s * path.pipe_inertance;
                let pipe = Mat2::new(one, pipe, zero, one);
                let chamber = Mat2::new(one, zero, s * path.chamber_compliance, one);
                let product = chamber.mul(&pipe.mul(&node.mul(&valve)));
                assert_eq!(
                    path.transfer(s),
                    product,
                    "bore {bore}, pipe {pipe:?}, {f} Hz"
                );
            }
        }
    }
}
