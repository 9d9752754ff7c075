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

use crate::complex2::Mat2;

mod mean;
use crate::gaussian;
use crate::{HiirsParams, ModelError, C64};
use mean::{operating_point, MeanState, Suction};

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

/// The circuit's parameters beyond [`HiirsParams`]: the nonlinear model's `simulation.*` keys
/// that the equivalent model also uses (docs/nonlinear.md gives their sources).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CircuitParams {
    /// Check-valve cracking pressure `p_c`, Pa.
    pub cracking_pressure: f64,
    /// Fluid volume of each manifold, m³.
    pub manifold_volume: f64,
    /// One motor for both sides (`true`, the HIIRS) or one per side.
    pub shared_motor: bool,
    /// Free air per unit fluid volume at atmospheric pressure, –.
    pub air_fraction: f64,
    /// Vapour pressure, Pa absolute.
    pub vapour_pressure: f64,
    /// Atmospheric pressure, Pa absolute.
    pub atmospheric_pressure: f64,
    /// Polytropic index of the entrained air, –.
    pub air_polytropic_index: f64,
}

impl Default for CircuitParams {
    /// The nonlinear model's defaults (`hiirs_sim::NonlinearParams::default`).
    fn default() -> Self {
        CircuitParams {
            cracking_pressure: 3e4,
            manifold_volume: 5e-5,
            shared_motor: true,
            air_fraction: 0.005,
            vapour_pressure: 1e3,
            atmospheric_pressure: 101_325.0,
            air_polytropic_index: 1.0,
        }
    }
}

impl CircuitParams {
    /// Checks every value is finite and in range.
    pub fn validate(&self) -> Result<(), ModelError> {
        let check = |name: &'static str, v: f64, ok: bool, expected: &'static str| {
            if v.is_finite() && ok {
                Ok(())
            } else {
                Err(ModelError::InvalidParameter {
                    name,
                    value: v,
                    expected,
                })
            }
        };
        let c = self;
        check(
            "simulation.cracking_pressure",
            c.cracking_pressure,
            c.cracking_pressure >= 0.0,
            "a pressure >= 0, Pa",
        )?;
        check(
            "simulation.manifold_volume",
            c.manifold_volume,
            c.manifold_volume > 0.0,
            "a volume > 0, m³",
        )?;
        check(
            "simulation.air_fraction",
            c.air_fraction,
            (0.0..1.0).contains(&c.air_fraction),
            "a fraction in [0, 1)",
        )?;
        check(
            "simulation.vapour_pressure",
            c.vapour_pressure,
            c.vapour_pressure >= 0.0,
            "an absolute pressure >= 0, Pa",
        )?;
        check(
            "simulation.atmospheric_pressure",
            c.atmospheric_pressure,
            c.atmospheric_pressure > c.vapour_pressure,
            "an absolute pressure above simulation.vapour_pressure, Pa",
        )?;
        check(
            "simulation.air_polytropic_index",
            c.air_polytropic_index,
            (1.0..=1.67).contains(&c.air_polytropic_index),
            "an index in [1, 1.67]",
        )
    }

    /// Volume a unit volume of oil with its entrained air takes in going from the absolute
    /// pressure `from` to `to`, `∫ dp/β_e` (docs/nonlinear.md, "Cavitation and aeration"):
    /// `(to − from)/β + α a^{1/n} (q_from^{−1/n} − q_to^{−1/n})`, `q = p − p_v`; without bound
    /// as `to` approaches the vapour pressure (the released air pushes the oil out).
    pub fn volume_change(&self, bulk_modulus: f64, from: f64, to: f64) -> f64 {
        self.volume_change_from(bulk_modulus, from)(to)
    }

    /// [`CircuitParams::volume_change`] from `from` as a function of `to`, its terms in
    /// `from` computed once.
    pub(crate) fn volume_change_from(&self, bulk_modulus: f64, from: f64) -> impl Fn(f64) -> f64 {
        let m = 1.0 / self.air_polytropic_index;
        let a = self.atmospheric_pressure - self.vapour_pressure;
        let vapour = self.vapour_pressure;
        let gas = move |p: f64| (p - vapour).powf(-m);
        let (gas_from, air) = (gas(from), self.air_fraction * a.powf(m));
        move |to| (to - from) / bulk_modulus + air * (gas_from - gas(to))
    }

    /// Compressibility `1/β_e` of the oil with its entrained air at absolute pressure `p`,
    /// 1/Pa: `1/β + (α/n) a^{1/n} q^{−1−1/n}`, `q = p − p_v`, `a = p_atm − p_v`
    /// (docs/nonlinear.md, "Cavitation and aeration"), at `p` no lower than atmospheric: a
    /// mean pressure below it is a cavitating manifold, whose free gas the mean does not
    /// describe (the nonlinear model's floor at `p_v` is what bounds it), so the equivalent
    /// model takes the oil's compliance at the onset of cavitation there.
    pub fn compressibility(&self, bulk_modulus: f64, p: f64) -> f64 {
        let n = self.air_polytropic_index;
        let a = self.atmospheric_pressure - self.vapour_pressure;
        let q = p.max(self.atmospheric_pressure) - self.vapour_pressure;
        1.0 / bulk_modulus + self.air_fraction / n * a.powf(1.0 / n) * q.powf(-1.0 - 1.0 / n)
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

/// The per-chamber path from the chamber to its rectifier's valve: chamber compliance, pipe,
/// node compliance, open valve.
#[derive(Debug, Clone, Copy)]
struct ChamberPath {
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
    fn transfer(&self, s: C64) -> Mat2 {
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
struct LoadedPath {
    pressure: C64,
    across: C64,
    delivered: C64,
}

impl LoadedPath {
    #[inline(always)]
    fn new(t: &Mat2, load: C64) -> Self {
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
struct Manifolds {
    fluid_compliance: [f64; 2],
    accumulator_compliance: [f64; 2],
    accumulator_valve: f64,
    motor_resistance: f64,
    motor_inertance: f64,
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
    fn difference_per_flow(&self, s: C64) -> C64 {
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
    fn motor_share(&self, s: C64) -> C64 {
        self.motor_admittance(s) * self.difference_per_flow(s)
    }

    /// `S` per unit flow into both manifolds (the rod's volume):
    /// `(Y_H + Y_L + 4 Y_M) / (2 (Y_H Y_L + Y_M (Y_H + Y_L)))`.
    fn common_per_flow(&self, s: C64) -> C64 {
        let (yh, yl, ym) = (
            self.node_admittance(s, 0),
            self.node_admittance(s, 1),
            self.motor_admittance(s),
        );
        (yh + yl + 4.0 * ym) / (2.0 * (yh * yl + ym * (yh + yl)))
    }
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
            return Self::linearised(h, c, stats, [0.0; 2]);
        }
        let start = previous
            .map(|p| p.suction_rms)
            .filter(|r| r.iter().all(|x| x.is_finite() && *x > 0.0));
        let mut rms = match start {
            Some(r) => r,
            None => Self::linearised(h, c, stats, [0.0; 2])?.suction_pressure_rms(),
        };
        let mut strut = Self::linearised(h, c, stats, rms)?;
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
            strut = Self::linearised(h, c, stats, rms)?;
        }
        Ok(strut)
    }

    /// The equivalent struts for suction chambers whose pressure fluctuates with the RMS
    /// `suction_rms` (`[piston, annulus]`, Pa; 0: they never reach the floor).
    fn linearised(
        h: &HiirsParams,
        c: &CircuitParams,
        stats: &StrutStatistics,
        suction_rms: [f64; 2],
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
        let mean = operating_point(h, c, sides, &suction, motor.0)?;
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
        let (accumulator_compliance, manifold_rms) =
            filling_compliance(&mut manifolds, &mean, fluctuation, 1.0 / omega0);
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

/// `∫ g(jω) dΦ(ω)` over the one-sided Lorentzian spectrum of correlation time `tau`,
/// `dΦ = (2/π) τ dω/(1 + ω²τ²)`: with `ω = tan θ / τ`, `(2/π) ∫₀^{π/2} g dθ` by a 32-point
/// midpoint rule. The rectified flow's fluctuation is given this spectrum, its correlation
/// time that of the velocity, `1/ω₀` (docs/model.md §10).
fn lorentzian_mean_square(tau: f64, g: impl Fn(C64) -> f64) -> f64 {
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
const LORENTZIAN_STEP: f64 = 0.5 * PI / LORENTZIAN_POINTS as f64;

/// The rule's nodes `tan((i + ½)h)`, computed once: every strut evaluates them, and `tan`
/// is a twentieth of the equivalent model's cost.
fn lorentzian_nodes() -> &'static [f64; LORENTZIAN_POINTS] {
    static NODES: std::sync::OnceLock<[f64; LORENTZIAN_POINTS]> = std::sync::OnceLock::new();
    NODES.get_or_init(|| std::array::from_fn(|i| ((i as f64 + 0.5) * LORENTZIAN_STEP).tan()))
}

/// The accumulators' statistically linearised compliances: the gas law's compliance where
/// the manifold's pressure is above the pre-charge, none where the accumulator is empty,
/// weighted by the probability `Φ((p̄ − P_p)/σ_p)` that the pressure, Gaussian about its mean
/// with the standard deviation `σ_p = σ_D/2` of half the manifolds' pressure difference, is
/// above it (`E[dV/dp]`, the equivalent gain of the piecewise gas volume). `σ_D` depends on
/// the compliances; a short inner iteration settles both. Leaves them in `manifolds`; returns
/// them and `σ_p`.
fn filling_compliance(
    manifolds: &mut Manifolds,
    mean: &MeanState,
    fluctuation: f64,
    tau: f64,
) -> ([f64; 2], f64) {
    let mut compliance = mean.gas_compliance;
    let mut sigma = 0.0;
    // The rule's frequencies, the motor's admittance there, and each node's admittance for
    // the compliance it was last computed at (a compliance the passes leave as it was keeps
    // it): the passes change only the accumulators' compliances.
    let zero = C64::new(0.0, 0.0);
    let (mut nodes, mut motor) = ([zero; LORENTZIAN_POINTS], [zero; LORENTZIAN_POINTS]);
    for (i, node) in lorentzian_nodes().iter().enumerate() {
        nodes[i] = C64::new(0.0, node / tau);
        motor[i] = manifolds.motor_admittance(nodes[i]);
    }
    let mut admittance = [[zero; LORENTZIAN_POINTS]; 2];
    let mut admittance_at = [f64::NAN; 2];
    // At most 8 passes, fewer once σ_D no longer moves (an accumulator well above or below
    // its pre-charge has its compliance settled at the first).
    for _ in 0..8 {
        manifolds.accumulator_compliance = compliance;
        for k in 0..2 {
            if compliance[k].to_bits() != admittance_at[k].to_bits() {
                for (y, s) in admittance[k].iter_mut().zip(&nodes) {
                    *y = manifolds.node_admittance(*s, k);
                }
                admittance_at[k] = compliance[k];
            }
        }
        let d_var = fluctuation
            * lorentzian_sum((0..LORENTZIAN_POINTS).map(|i| {
                Manifolds::difference_from(admittance[0][i], admittance[1][i], motor[i]).norm_sqr()
            }));
        let last = sigma;
        sigma = 0.5 * d_var.sqrt();
        if (sigma - last).abs() <= 1e-10 * sigma {
            break;
        }
        for k in 0..2 {
            let z = (mean.pressure[k] - mean.precharge[k]) / sigma.max(1e-12);
            compliance[k] = mean.gas_compliance[k] * gaussian::normal_cdf(z);
        }
    }
    manifolds.accumulator_compliance = compliance;
    (compliance, sigma)
}

/// `(R_M, L_M)` of the motor–generator, `Z_M = R_M + s L_M` (docs/model.md §4).
fn motor_constants(h: &HiirsParams) -> (f64, f64) {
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
fn chamber_path(h: &HiirsParams, area: f64, compressibility: f64) -> ChamberPath {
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
    use super::mean::Suction;
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, StandardNormal};

    /// The mean flow of a strut whose suction chambers are clipped at the floor, against a
    /// seeded Monte Carlo of the mechanism it stands for: a Gaussian strut velocity `v`; the
    /// piston chamber draws `A1|v|` on extension, the annulus `A2 v` on compression, each at
    /// the pressure `p̄_L − k_i q_i` (`k_i = σ_i/(A_i σ_v)`, so that the drop has the RMS `σ_i`
    /// on the drawing half); below the floor the chamber draws no more than the floor
    /// allows, `(p̄_L − floor)/k_i`, and delivers on the return stroke what it drew. Within
    /// 5 standard errors (10⁶ draws), on both sides of the floor and far from it.
    #[test]
    fn clipped_suction_flow_against_monte_carlo() {
        let (a1, a2, sigma_v) = (1.2e-3, 0.9e-3, 0.15);
        let suction = Suction {
            areas: [a1, a2],
            velocity_rms: sigma_v,
            pressure_rms: [4e5, 3e5],
            floor: 3.1e4,
        };
        let mut rng = ChaCha8Rng::seed_from_u64(2027);
        let draws: Vec<f64> = (0..1_000_000)
            .map(|_| {
                let z: f64 = StandardNormal.sample(&mut rng);
                sigma_v * z
            })
            .collect();
        for p_l in [1.5e6, 5e5, 2e5, 4e4, 2e4] {
            let drawn = |v: f64| {
                let mut total = 0.0;
                for (i, q) in [(0, a1 * (-v).max(0.0)), (1, a2 * v.max(0.0))] {
                    let k = suction.pressure_rms[i] / (suction.areas[i] * sigma_v);
                    total += q.min(((p_l - suction.floor) / k).max(0.0));
                }
                total
            };
            let n = draws.len() as f64;
            let mean = draws.iter().map(|&v| drawn(v)).sum::<f64>() / n;
            let var = draws
                .iter()
                .map(|&v| (drawn(v) - mean).powi(2))
                .sum::<f64>()
                / (n - 1.0);
            let se = (var / n).sqrt();
            let model = suction.mean_flow(p_l);
            println!("p_L {p_l}: MC {mean:.4e} ± {se:.1e}, model {model:.4e}");
            assert!(
                (model - mean).abs() <= 5.0 * se,
                "p_L {p_l}: model {model} against the Monte Carlo {mean} ± {se}"
            );
            assert!(se < 2e-3 * (a1 + a2) * sigma_v);
        }
        // Far above the floor, the rectified flow of §10: A_s E|v|.
        let full = 0.5 * (a1 + a2) * gaussian::mean_abs(sigma_v);
        assert!((suction.mean_flow(f64::INFINITY) - full).abs() <= 1e-12 * full);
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

    /// The aerated oil's volume change is the integral of its compressibility (without the
    /// floor `compressibility` puts at atmospheric pressure): Simpson's rule on a fine grid,
    /// from the system pressure down to just above the vapour pressure and up to 5 MPa.
    #[test]
    fn volume_change_is_the_integral_of_the_compressibility() {
        for n in [1.0, 1.4] {
            let c = CircuitParams {
                air_polytropic_index: n,
                ..CircuitParams::default()
            };
            let beta = 1.5e9;
            let law = |p: f64| {
                let a = c.atmospheric_pressure - c.vapour_pressure;
                let q = p - c.vapour_pressure;
                1.0 / beta + c.air_fraction / n * a.powf(1.0 / n) * q.powf(-1.0 - 1.0 / n)
            };
            for to in [5e6, 1.2e6, 1e5, 3e3] {
                let from = 1.5e6;
                // Simpson on a logarithmic grid of q = p − p_v.
                let (qa, qb) = (from - c.vapour_pressure, to - c.vapour_pressure);
                let steps = 20_000;
                let h = (qb.ln() - qa.ln()) / steps as f64;
                let f = |k: usize| {
                    let q = (qa.ln() + h * k as f64).exp();
                    law(q + c.vapour_pressure) * q
                };
                let mut sum = f(0) + f(steps);
                for k in 1..steps {
                    sum += if k % 2 == 1 { 4.0 } else { 2.0 } * f(k);
                }
                let quadrature = sum * h / 3.0;
                let closed = c.volume_change(beta, from, to);
                assert!(
                    (closed - quadrature).abs() <= 1e-9 * quadrature.abs(),
                    "n {n}, to {to}: {closed} against {quadrature}"
                );
            }
        }
    }
}
