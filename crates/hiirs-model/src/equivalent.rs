//! The equivalent-linear HIIRS (docs/model.md §10): the rectified, shared-motor circuit of the
//! nonlinear model replaced by the linear strut pair that is equivalent in the mean-square
//! sense for the Gaussian strut velocities it sees (statistical linearisation: Caughey 1963;
//! Roberts & Spanos, *Random Vibration and Statistical Linearization*, 2003, ch. 5–6, with the
//! Gaussian expectations by Stein's lemma, Atalik & Utku 1976).
//!
//! The circuit is the nonlinear model's lumped network (docs/nonlinear.md, "HIIRS hydraulics"):
//! each chamber is a compliance, its pipe an inertance and a resistance, the rectifier node a
//! compliance and the open check valve `R_v1`; the bridges feed the high-pressure (HP) and
//! low-pressure (LP) manifolds, which carry the accumulators behind their valves and the motor
//! between them (one motor for both sides, or one per side). Writing the manifold pressures as
//! a common part `S = (π_H + π_L)/2` and a difference `D = π_H − π_L`, a strut's force is
//! `A_r S + A_s sgn(v) D` (`A_r = A1 − A2`, `A_s = (A1 + A2)/2`) and the manifolds receive the
//! rectified flow `A_s |v|` and the rod flow `A_r v/2`. The rectified part is linearised
//! (docs/model.md §10 has the derivation):
//!
//! * the mean of `D`, the motor's resistance times the mean rectified flow, and the check
//!   valves' cracking pressure act as Coulomb friction, gain `E[sgn v · v]/σ²`;
//! * the fluctuation of `D` reaches the strut through the sign correlation of the two struts'
//!   velocities (the arcsine law, `E[sgn a sgn b] = (2/π) asin ρ`), with the memory of the
//!   manifold network weighted by that correlation's decay;
//! * the accumulators sit at the mean manifold pressures the rectification pumps them to
//!   (their gas laws and the fluid volume conserved), their compliance weighted by the chance
//!   that they hold oil;
//! * a suction chamber whose pressure would fall below the vapour pressure stays there and
//!   draws no more oil than that floor allows, the rest of its stroke going into gas that the
//!   return stroke recompresses before it delivers: the mean rectified flow is that of the
//!   chambers' flows clipped at the floor (their suction pressures Gaussian), and the LP
//!   mean is where the oil balance, the LP manifold's released air included, closes with it.

use std::cell::Cell;
use std::f64::consts::{FRAC_2_PI, PI};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::{Deserialize, Serialize};

mod mean;
mod network;
mod params;
use crate::gaussian;
use crate::{HiirsParams, ModelError, C64};
use mean::{operating_point, Suction};
use network::{
    chamber_path, filling_compliance, lorentzian_mean_square, lorentzian_nodes, motor_constants,
    ChamberPath, LoadedPath, Manifolds, LORENTZIAN_STEP,
};
pub use params::CircuitParams;

/// Passes that settle the suction chambers' pressure fluctuation against the struts it
/// shapes ([`EquivalentStrut::new`]).
const SUCTION_PASSES: usize = 30;
/// Relative change of the suction chambers' pressure RMS at which those passes stop.
const SUCTION_TOLERANCE: f64 = 1e-6;

/// Which frequency-domain model evaluates the HIIRS (`hiirs.model`): the paper's linear
/// impedance chain (docs/model.md §4, the default) or the equivalent-linear model of the
/// rectified, shared-motor circuit (§10). TS and ARB are linear in both.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HiirsModel {
    /// The linear impedance chain of Table 2.
    #[default]
    Linear,
    /// The statistically linearised rectified circuit.
    Equivalent,
}

impl HiirsModel {
    /// The name as the config and `--model` write it.
    pub fn name(&self) -> &'static str {
        match self {
            HiirsModel::Linear => "linear",
            HiirsModel::Equivalent => "equivalent",
        }
    }

    /// Parses [`HiirsModel::name`].
    pub fn parse(text: &str) -> Option<Self> {
        match text {
            "linear" => Some(HiirsModel::Linear),
            "equivalent" => Some(HiirsModel::Equivalent),
            _ => None,
        }
    }
}

/// What the fixed point iterates on: the statistics of one strut's compression velocity on
/// the road (the car is left/right symmetric, so both struts share them).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StrutStatistics {
    /// Variance of the strut velocity, (m/s)².
    pub velocity_variance: f64,
    /// Variance of the strut acceleration (the velocity's derivative), (m/s²)².
    pub acceleration_variance: f64,
    /// Correlation coefficient of the left and right strut velocities, –.
    pub correlation: f64,
}

impl StrutStatistics {
    /// From the variances of the in-phase (bounce) and anti-phase (roll) parts of one strut's
    /// velocity and of its acceleration: `σ² = σ_b² + σ_r²`, `ρ = (σ_b² − σ_r²)/σ²`.
    pub fn from_modal(velocity: [f64; 2], acceleration: [f64; 2]) -> Self {
        let total = velocity[0] + velocity[1];
        let correlation = if total > 0.0 {
            ((velocity[0] - velocity[1]) / total).clamp(-1.0, 1.0)
        } else {
            0.0
        };
        StrutStatistics {
            velocity_variance: total,
            acceleration_variance: acceleration[0] + acceleration[1],
            correlation,
        }
    }

    /// RMS velocity `σ`, m/s.
    pub fn velocity_rms(&self) -> f64 {
        self.velocity_variance.max(0.0).sqrt()
    }

    /// Rice's mean angular frequency `ω₀ = σ_a/σ_v`, rad/s: the initial decay of the
    /// velocity's correlation, `ρ(u) ≈ 1 − ω₀² u²/2`.
    pub fn mean_frequency(&self) -> f64 {
        (self.acceleration_variance / self.velocity_variance).sqrt()
    }

    fn validate(&self) -> Result<(), ModelError> {
        let ok = self.velocity_variance > 0.0
            && self.acceleration_variance > 0.0
            && self.mean_frequency().is_finite()
            && self.correlation.is_finite();
        if ok {
            Ok(())
        } else {
            Err(ModelError::InvalidParameter {
                name: "strut velocity statistics",
                value: self.velocity_variance,
                expected: "positive, finite velocity and acceleration variances",
            })
        }
    }
}

/// The mean state the rectification pumps the manifolds to (docs/model.md §10).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OperatingPoint {
    /// Mean motor flow of each circuit, `A_s Σ E|v|`, m³/s.
    pub motor_flow: f64,
    /// Mean HP and LP manifold pressures, Pa absolute.
    pub manifold_pressure: [f64; 2],
    /// Gas compliance of the HP and LP accumulators of one circuit at those pressures, m³/Pa
    /// (0 for an empty accumulator).
    pub accumulator_compliance: [f64; 2],
    /// The share of the strokes' rectified flow `A_s Σ E|v|` that reaches the motor, in
    /// `[0, 1]`: below 1 the suction chambers reach the cavitation floor (or, with a pure
    /// liquid, the LP manifold cannot give up the oil the HP side asks for), and the rectified
    /// flow and its forces are cut in that proportion.
    pub saturation: f64,
}

/// The equivalent-linear strut pair for given velocity statistics: modal impedances at any
/// frequency, the chambers' pressure fluctuation and the harvested power.
#[derive(Debug, Clone)]
pub struct EquivalentStrut {
    piston_area: f64,
    annulus_area: f64,
    piston_path: ChamberPath,
    annulus_path: ChamberPath,
    manifolds: Manifolds,
    shared_motor: bool,
    /// Real gain of the Coulomb-like terms on each strut (mean `D`, cracking), N·s/m of the
    /// pressure-difference side (multiplied by the areas' filter).
    coulomb: f64,
    /// `1/τ_β`, the decay rate of the velocity signs' correlation, 1/s.
    sign_decay: f64,
    /// Sign correlation of the two struts, `(2/π) asin ρ` (0 with one motor per side).
    cross_sign: f64,
    statistics: StrutStatistics,
    operating_point: OperatingPoint,
    power_gain: f64,
    /// RMS of each manifold's pressure about its mean, `σ_D/2`, Pa.
    manifold_rms: f64,
    /// The suction chambers' pressure RMS the struts are linearised for, `[piston,
    /// annulus]`, Pa.
    suction_rms: [f64; 2],
    /// A pure liquid's circuit, whose chambers have no cavitation floor.
    floorless: bool,
    /// Distinguishes these struts from every other built in this process (a clone, equal in
    /// every field, shares it): the key of [`LAST_DELIVERED`].
    identity: u64,
}

/// The identity of the next struts built.
static NEXT_IDENTITY: AtomicU64 = AtomicU64::new(1);

thread_local! {
    /// The delivered shares of this thread's last [`EquivalentStrut::response`]: the struts'
    /// identity (0: none yet), the bits of `omega`, the shares.
    static LAST_DELIVERED: Cell<(u64, u64, [C64; 2])> =
        const { Cell::new((0, 0, [C64::new(0.0, 0.0); 2])) };
}

impl EquivalentStrut {
    /// The equivalent struts of the HIIRS `h` in the circuit `c` for the velocity statistics
    /// `stats` (docs/model.md §10). The suction chambers' pressure fluctuation, which sets how
    /// often they reach the cavitation floor, depends on the struts: a few passes settle it,
    /// starting from chambers that never reach it.
    pub fn new(
        h: &HiirsParams,
        c: &CircuitParams,
        stats: &StrutStatistics,
    ) -> Result<Self, ModelError> {
        Self::near(h, c, stats, None)
    }

    /// [`EquivalentStrut::new`] with the passes started from the suction pressure RMS of
    /// `previous` (the struts of a nearby iterate of the fixed point, where a few passes
    /// settle it) rather than from chambers that never reach the floor.
    pub fn near(
        h: &HiirsParams,
        c: &CircuitParams,
        stats: &StrutStatistics,
        previous: Option<&EquivalentStrut>,
    ) -> Result<Self, ModelError> {
        h.validate()?;
        c.validate()?;
        stats.validate()?;
        if c.air_fraction <= 0.0 {
            return Self::linearised(h, c, stats, [0.0; 2], previous);
        }
        let start = previous
            .map(|p| p.suction_rms)
            .filter(|r| r.iter().all(|x| x.is_finite() && *x > 0.0));
        let mut rms = match start {
            Some(r) => r,
            None => Self::linearised(h, c, stats, [0.0; 2], previous)?.suction_pressure_rms(),
        };
        let mut strut = Self::linearised(h, c, stats, rms, previous)?;
        // Each pass takes the geometric mean of the last two estimates (the plain
        // substitution can alternate between a soft strut and a stiff one), and every third
        // is Aitken's extrapolation of the two before it.
        let mut steps: Vec<[f64; 2]> = vec![rms.map(f64::ln)];
        for _ in 0..SUCTION_PASSES {
            let next = strut.suction_pressure_rms();
            let settled = (0..2).all(|i| (next[i] - rms[i]).abs() <= SUCTION_TOLERANCE * rms[i]);
            if settled {
                break;
            }
            steps.push(std::array::from_fn(|i| 0.5 * (rms[i] * next[i]).ln()));
            if steps.len() == 3 {
                let extrapolated = aitken(&steps);
                steps = vec![extrapolated];
            }
            rms = steps[steps.len() - 1].map(f64::exp);
            strut = Self::linearised(h, c, stats, rms, Some(&strut))?;
        }
        Ok(strut)
    }

    /// The equivalent struts for suction chambers whose pressure fluctuates with the RMS
    /// `suction_rms` given (`[piston, annulus]`, Pa; 0: they never reach the floor; ignored
    /// in a pure liquid, which has no floor), not settled against the struts: one
    /// linearisation, for a fixed point that carries the suction RMS in its own state and
    /// moves it by [`EquivalentStrut::implied_suction_rms`]. `near` (a nearby strut's) only
    /// starts the searches for the mean state and the manifolds' fluctuation.
    pub fn with_suction_rms(
        h: &HiirsParams,
        c: &CircuitParams,
        stats: &StrutStatistics,
        suction_rms: [f64; 2],
        near: Option<&EquivalentStrut>,
    ) -> Result<Self, ModelError> {
        h.validate()?;
        c.validate()?;
        stats.validate()?;
        if let Some(&bad) = suction_rms.iter().find(|r| !(r.is_finite() && **r >= 0.0)) {
            return Err(ModelError::InvalidParameter {
                name: "suction chambers' pressure RMS",
                value: bad,
                expected: "finite and >= 0",
            });
        }
        let rms = if c.air_fraction <= 0.0 {
            [0.0; 2]
        } else {
            suction_rms
        };
        Self::linearised(h, c, stats, rms, near)
    }

    /// The suction chambers' pressure RMS these struts imply, `[piston, annulus]`, Pa: the
    /// map whose fixed point [`EquivalentStrut::new`] settles (0 in a pure liquid, which has
    /// no floor).
    pub fn implied_suction_rms(&self) -> [f64; 2] {
        if self.floorless {
            [0.0; 2]
        } else {
            self.suction_pressure_rms()
        }
    }

    /// The suction chambers' pressure RMS these struts were linearised for, `[piston,
    /// annulus]`, Pa.
    pub fn suction_rms(&self) -> [f64; 2] {
        self.suction_rms
    }

    /// The equivalent struts for suction chambers whose pressure fluctuates with the RMS
    /// `suction_rms` (`[piston, annulus]`, Pa; 0: they never reach the floor). The mean state
    /// and the manifolds' fluctuation are sought from those of `near` (a nearby strut's): the
    /// same roots, to the same tolerances, in fewer evaluations.
    fn linearised(
        h: &HiirsParams,
        c: &CircuitParams,
        stats: &StrutStatistics,
        suction_rms: [f64; 2],
        near: Option<&EquivalentStrut>,
    ) -> Result<Self, ModelError> {
        let (a1, a2) = (h.piston_area(), h.annulus_area());
        let a_s = 0.5 * (a1 + a2);
        let sigma = stats.velocity_rms();
        let omega0 = stats.mean_frequency();
        let sides = if c.shared_motor { 2.0 } else { 1.0 };
        let motor = motor_constants(h);
        let suction = Suction {
            areas: [a1, a2],
            velocity_rms: sigma,
            pressure_rms: suction_rms,
            floor: c.vapour_pressure + c.cracking_pressure,
        };
        let near_mean = near.map(|n| n.operating_point.manifold_pressure[1]);
        let mean = operating_point(h, c, sides, &suction, motor.0, near_mean)?;
        let [p_hp, p_lp] = mean.pressure;
        let compressibility = 0.5
            * (c.compressibility(h.bulk_modulus, p_hp) + c.compressibility(h.bulk_modulus, p_lp));
        let mut manifolds = Manifolds {
            fluid_compliance: [
                c.manifold_volume * c.compressibility(h.bulk_modulus, p_hp),
                c.manifold_volume * c.compressibility(h.bulk_modulus, p_lp),
            ],
            accumulator_compliance: mean.gas_compliance,
            accumulator_valve: h.accumulator_valve_resistance / sides,
            motor_resistance: motor.0,
            motor_inertance: motor.1,
        };
        let fluctuation = rectified_fluctuation(stats, a_s, c.shared_motor);
        let (accumulator_compliance, manifold_rms) = filling_compliance(
            &mut manifolds,
            &mean,
            fluctuation,
            1.0 / omega0,
            near.map(|n| n.manifold_rms),
        );
        let op = OperatingPoint {
            motor_flow: mean.motor_flow,
            manifold_pressure: mean.pressure,
            accumulator_compliance,
            saturation: mean.saturation,
        };
        let path = |area: f64| chamber_path(h, area, compressibility);
        let rho = if c.shared_motor {
            stats.correlation.clamp(-1.0, 1.0)
        } else {
            0.0
        };
        let coulomb = mean.saturation * a_s * rectified_friction(&manifolds, omega0, rho, c)
            + 2.0 * c.cracking_pressure * gaussian::coulomb_gain(sigma);
        Ok(EquivalentStrut {
            piston_area: a1,
            annulus_area: a2,
            piston_path: path(a1),
            annulus_path: path(a2),
            manifolds,
            shared_motor: c.shared_motor,
            coulomb,
            sign_decay: 2.0 * omega0 / PI,
            cross_sign: if c.shared_motor {
                gaussian::sign_correlation(rho)
            } else {
                0.0
            },
            statistics: *stats,
            operating_point: op,
            power_gain: h.power_gain(),
            manifold_rms,
            suction_rms,
            floorless: c.air_fraction <= 0.0,
            identity: NEXT_IDENTITY.fetch_add(1, Ordering::Relaxed),
        })
    }

    /// RMS of each chamber's pressure about its manifold's mean while it draws from the LP
    /// manifold, `[piston, annulus]`, Pa: its drop across its path (both modes, over the
    /// Lorentzian spectrum of correlation time `1/ω₀`) and the LP manifold's own fluctuation
    /// (half that of `D`), taken independent.
    fn suction_pressure_rms(&self) -> [f64; 2] {
        let s = &self.statistics;
        let rho = s.correlation.clamp(-1.0, 1.0);
        let modal = [
            0.5 * s.velocity_variance * (1.0 + rho),
            0.5 * s.velocity_variance * (1.0 - rho),
        ];
        let tau = 1.0 / s.mean_frequency();
        // Both chambers' drops in both modes from one pass over the spectrum (the midpoint
        // rule of `lorentzian_mean_square`, inlined so that each frequency is solved once).
        let h = LORENTZIAN_STEP;
        let mut variance = [0.0; 2];
        for node in lorentzian_nodes() {
            let omega = node / tau;
            let across = self.across(omega);
            for (i, v) in variance.iter_mut().enumerate() {
                *v += FRAC_2_PI
                    * h
                    * (modal[0] * across[0][i].norm_sqr() + modal[1] * across[1][i].norm_sqr());
            }
        }
        variance.map(|v| (v + self.manifold_rms * self.manifold_rms).sqrt())
    }

    /// Whether both sides' rectifiers feed one motor.
    pub fn shared_motor(&self) -> bool {
        self.shared_motor
    }

    /// The statistics the struts were linearised for.
    pub fn statistics(&self) -> &StrutStatistics {
        &self.statistics
    }

    /// The mean manifold pressures and accumulator compliances.
    pub fn operating_point(&self) -> &OperatingPoint {
        &self.operating_point
    }

    /// Modal impedances `[z_b, z_r]` (bounce, roll: the force on each strut per unit of the
    /// in-phase and anti-phase compression velocity) and the chambers' pressure per unit
    /// strut velocity `[piston, annulus]` (their fluctuation about the manifold pressures).
    ///
    /// The shares [`EquivalentStrut::delivered`] gives at this `omega` come from the same
    /// solution of the chamber paths: a call of it for these struts at this `omega` that
    /// follows on the same thread returns them without solving the paths again.
    pub fn response(&self, omega: f64) -> ([C64; 2], [C64; 2]) {
        let (a1, a2) = (self.piston_area, self.annulus_area);
        let paths = self.paths(omega);
        let impedance = paths.map(|[p1, p2]| p1.pressure * (a1 * a1) + p2.pressure * (a2 * a2));
        let delivered = paths.map(|[p1, _]| p1.delivered);
        LAST_DELIVERED.set((self.identity, omega.to_bits(), delivered));
        (impedance, self.across_of(&paths)[0])
    }

    /// Each chamber's pressure less the pressure beyond its valve, per unit strut velocity,
    /// `[piston, annulus]` in the bounce and the roll mode.
    fn across(&self, omega: f64) -> [[C64; 2]; 2] {
        self.across_of(&self.paths(omega))
    }

    /// [`EquivalentStrut::across`] from the loaded paths of [`EquivalentStrut::paths`].
    fn across_of(&self, paths: &[[LoadedPath; 2]; 2]) -> [[C64; 2]; 2] {
        let (a1, a2) = (self.piston_area, self.annulus_area);
        paths.map(|[p1, p2]| [p1.across * a1, -(p2.across * a2)])
    }

    /// The flow through the piston chamber's valves per unit flow out of the chamber, in the
    /// bounce and the roll mode: the share of the stroke the rectifier passes on (the rest
    /// compresses the oil between chamber and valve). Taken from the last
    /// [`EquivalentStrut::response`] of these struts on this thread where that was at this
    /// `omega` (the quadrature asks for both at each frequency), else solved.
    pub fn delivered(&self, omega: f64) -> [C64; 2] {
        let (identity, bits, delivered) = LAST_DELIVERED.get();
        if identity == self.identity && bits == omega.to_bits() {
            return delivered;
        }
        self.solved_delivered(omega)
    }

    /// [`EquivalentStrut::delivered`] solved from the chamber paths.
    fn solved_delivered(&self, omega: f64) -> [C64; 2] {
        self.paths(omega).map(|[p1, _]| p1.delivered)
    }

    /// The piston and the annulus chamber's paths `[[piston, annulus]; mode]` at `omega`, in
    /// the bounce and the roll mode, each loaded by [`EquivalentStrut::loads`]: one transfer
    /// matrix a chamber, one set of loads, for every quantity at this frequency. Inlined, so
    /// that a caller that needs only some of the quantities is spared the others' divisions.
    #[inline(always)]
    fn paths(&self, omega: f64) -> [[LoadedPath; 2]; 2] {
        let s = C64::new(0.0, omega);
        let (t1, t2) = (self.piston_path.transfer(s), self.annulus_path.transfer(s));
        let [[bounce1, bounce2], [roll1, roll2]] = self.loads(omega);
        [
            [LoadedPath::new(&t1, bounce1), LoadedPath::new(&t2, bounce2)],
            [LoadedPath::new(&t1, roll1), LoadedPath::new(&t2, roll2)],
        ]
    }

    /// The pressures beyond the two chambers' valves per unit flow through them, `[chamber 1,
    /// chamber 2]` in the bounce and the roll mode: chamber 1 sees `S + D/2` and delivers
    /// `A1 v`, chamber 2 sees `S − D/2` and takes `A2 v` (docs/model.md §10).
    fn loads(&self, omega: f64) -> [[C64; 2]; 2] {
        let (a1, a2) = (self.piston_area, self.annulus_area);
        let a_s = 0.5 * (a1 + a2);
        // D's fluctuation per unit velocity through the manifolds' memory, weighted by the
        // decay of the velocity signs' correlation; S per unit velocity from the rod flow.
        let memory = self
            .manifolds
            .difference_per_flow(C64::new(self.sign_decay, omega))
            * (a_s * self.operating_point.saturation);
        let common = self.manifolds.common_per_flow(C64::new(0.0, omega)) * (0.5 * (a1 - a2));
        let modes = if self.shared_motor {
            [(1.0 + self.cross_sign, 2.0), (1.0 - self.cross_sign, 0.0)]
        } else {
            [(1.0, 1.0), (1.0, 1.0)]
        };
        modes.map(|(sign_share, rod_share)| {
            let difference = memory * sign_share + self.coulomb;
            let common = common * rod_share;
            [
                (difference * 0.5 + common) / a1,
                (difference * 0.5 - common) / a2,
            ]
        })
    }

    /// RMS flow `sqrt(E[Q_M²])` through each circuit's motor, m³/s (both sides' when the motor
    /// is shared): the mean flow and the part of the rectified flow's fluctuation that passes
    /// the motor.
    pub fn motor_flow_rms(&self) -> f64 {
        let circuits = if self.shared_motor { 1.0 } else { 2.0 };
        (self.harvested_power() / (circuits * self.power_gain)).sqrt()
    }

    /// Mean harvested power `k_P E[Q_M²]`, W, summed over the circuits: the mean motor flow
    /// squared plus the part of the rectified flow's fluctuation that passes the motor
    /// (docs/model.md §10).
    pub fn harvested_power(&self) -> f64 {
        let a_s = 0.5 * (self.piston_area + self.annulus_area);
        let circuits = if self.shared_motor { 1.0 } else { 2.0 };
        let saturation = self.operating_point.saturation;
        let fluctuation = rectified_fluctuation(&self.statistics, a_s, self.shared_motor)
            * (saturation * saturation);
        let mean = self.operating_point.motor_flow;
        let tau = 1.0 / self.statistics.mean_frequency();
        let share = lorentzian_mean_square(tau, |s| self.manifolds.motor_share(s).norm_sqr());
        circuits * self.power_gain * (mean * mean + fluctuation * share)
    }
}

/// The Coulomb-like gain of the mean pressure difference per unit rectified flow
/// (docs/model.md §10): Stein's α terms `Σ_k ∫ d(u) α_jk(u) du`, the correlations decaying at
/// `1/τ_α = ω₀`: `α_jj(u)` from 0 to 2/π, and with the shared motor `α_lr(u)` from
/// `(2/π)√(1 − ρ²)` to 2/π (equal RMS on both sides).
fn rectified_friction(manifolds: &Manifolds, omega0: f64, rho: f64, c: &CircuitParams) -> f64 {
    let d0 = manifolds.motor_resistance;
    let d_alpha = manifolds.difference_per_flow(C64::new(omega0, 0.0)).re;
    let mut alpha = FRAC_2_PI * (d0 - d_alpha);
    if c.shared_motor {
        let start = gaussian::signed_abs_gain(1.0, 1.0, rho);
        alpha += FRAC_2_PI * d0 - (FRAC_2_PI - start) * d_alpha;
    }
    alpha
}

/// Variance of the rectified flow `A_s Σ|v|` of one circuit, m⁶/s²: `Var|v| = σ²(1 − 2/π)`
/// per strut and, with both struts on one motor, `Cov(|v_l|, |v_r|) = (2σ²/π)(sqrt(1 − ρ²) +
/// ρ asin ρ − 1)` twice.
fn rectified_fluctuation(stats: &StrutStatistics, a_s: f64, shared_motor: bool) -> f64 {
    let sigma = stats.velocity_rms();
    let own = gaussian::var_abs(sigma);
    if shared_motor {
        let cov = gaussian::cov_abs(sigma, sigma, stats.correlation);
        a_s * a_s * 2.0 * (own + cov)
    } else {
        a_s * a_s * own
    }
}

/// Aitken's Δ² extrapolation of three successive iterates of a linearly converging
/// iteration, per component: `x₂ − (x₂ − x₁)²/(x₂ − 2x₁ + x₀)`, or `x₂` where the
/// differences do not shrink like a contraction's (then the extrapolation would run off).
fn aitken(x: &[[f64; 2]]) -> [f64; 2] {
    std::array::from_fn(|i| {
        let (d1, d2) = (x[1][i] - x[0][i], x[2][i] - x[1][i]);
        let curvature = d2 - d1;
        if d1 != 0.0 && (d2 / d1).abs() < 0.95 && curvature != 0.0 {
            x[2][i] - d2 * d2 / curvature
        } else {
            x[2][i]
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The suction RMS the settled struts were linearised for is the one they imply (the
    /// fixed point of [`EquivalentStrut::implied_suction_rms`]), and struts linearised once
    /// for it are those struts: on the default design, near the floor (a 0.5 MPa system
    /// pressure) and in a pure liquid, which has no floor. A negative RMS is refused.
    #[test]
    fn the_settled_suction_rms_is_the_one_the_struts_imply() {
        let stats = StrutStatistics {
            velocity_variance: 0.02,
            acceleration_variance: 8.0,
            correlation: 0.4,
        };
        let low = HiirsParams {
            system_pressure: 5e5,
            ..HiirsParams::default()
        };
        let liquid = CircuitParams {
            air_fraction: 0.0,
            ..CircuitParams::default()
        };
        let cases = [
            (HiirsParams::default(), CircuitParams::default()),
            (low, CircuitParams::default()),
            (HiirsParams::default(), liquid),
        ];
        for (h, c) in cases {
            let settled = EquivalentStrut::new(&h, &c, &stats).unwrap();
            let (own, implied) = (settled.suction_rms(), settled.implied_suction_rms());
            for i in 0..2 {
                assert!(
                    (own[i] - implied[i]).abs() <= 1e-6 * own[i],
                    "{h:?}: {own:?} vs {implied:?}"
                );
            }
            assert_eq!(
                own.iter().all(|r| *r > 0.0),
                c.air_fraction > 0.0,
                "{own:?}"
            );
            let once = EquivalentStrut::with_suction_rms(&h, &c, &stats, own, None).unwrap();
            let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
            assert!(rel(once.harvested_power(), settled.harvested_power()) < 1e-9);
            for f in [0.7, 3.1, 12.0] {
                let (z_once, _) = once.response(2.0 * PI * f);
                let (z_settled, _) = settled.response(2.0 * PI * f);
                for m in 0..2 {
                    assert!((z_once[m] - z_settled[m]).norm() <= 1e-9 * z_settled[m].norm());
                }
            }
        }
        let (h, c) = (HiirsParams::default(), CircuitParams::default());
        for bad in [[-1.0, 1e5], [1e5, f64::NAN]] {
            let refused = EquivalentStrut::with_suction_rms(&h, &c, &stats, bad, None);
            assert!(refused.is_err(), "{bad:?}");
        }
    }

    /// The delivered shares the response leaves for its frequency are bit for bit those solved
    /// afresh, on two struts linearised for different statistics and across the band; and
    /// they are the shares of the struts and the frequency asked for, not of the last
    /// response on the thread (a response of other struts, or at another frequency, in
    /// between).
    #[test]
    fn delivered_after_the_response_is_the_solved_share() {
        let (h, c) = (HiirsParams::default(), CircuitParams::default());
        let stats = |variance: f64, correlation: f64| StrutStatistics {
            velocity_variance: variance,
            acceleration_variance: 400.0 * variance,
            correlation,
        };
        let one = EquivalentStrut::new(&h, &c, &stats(0.01, 0.3)).unwrap();
        let other = EquivalentStrut::new(&h, &c, &stats(0.04, -0.5)).unwrap();
        for f in [0.1, 1.3, 9.7, 41.0, 220.0] {
            let omega = 2.0 * PI * f;
            let solved = [one.solved_delivered(omega), other.solved_delivered(omega)];
            assert_ne!(solved[0], solved[1], "{f} Hz");
            for (strut, own) in [(&one, solved[0]), (&other, solved[1])] {
                strut.response(omega);
                assert_eq!(strut.delivered(omega), own, "{f} Hz");
            }
            // The last response is `other`'s at `omega`.
            assert_eq!(one.delivered(omega), solved[0], "{f} Hz");
            assert_eq!(one.clone().delivered(omega), solved[0], "{f} Hz");
            let next = omega * 1.01;
            assert_eq!(
                other.delivered(next),
                other.solved_delivered(next),
                "{f} Hz"
            );
            // Another thread has no response of its own yet.
            let elsewhere = std::thread::scope(|t| t.spawn(|| other.delivered(omega)).join());
            assert_eq!(elsewhere.unwrap(), solved[1], "{f} Hz");
        }
    }
}
