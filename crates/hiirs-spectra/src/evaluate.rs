//! The performance indices of a half-car on the random road (Eqs. 18–27, docs/model.md §3, §5),
//! integrated by the adaptive quadrature of [`crate::quadrature`].

use std::collections::HashMap;
use std::f64::consts::PI;
use std::sync::{Arc, OnceLock, PoisonError, RwLock};

use hiirs_model::{
    FrequencyResponse, HalfCar, HydraulicChain, ModalResponse, PassiveStrut, SharedElements,
    SolverPath, Suspension, VehicleParams, C64,
};
use serde::{Deserialize, Serialize};

use crate::error::finite_in_range;
use crate::index_fields::INDEX_FIELDS;
use crate::quadrature::{LogGrid, Node, PanelId, NODES_PER_PANEL};
use crate::road::{Band, CoherenceTable, RoadParams, RoadSpectrum};
use crate::weighting::{bounce_weighting, roll_weighting, BOUNCE_FACTOR, BREAKPOINTS, ROLL_FACTOR};
use crate::SpectraError;

/// The indices of one design on one road (the default: every quantity 0).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Indices {
    /// `J1`, ISO 2631 weighted ride comfort (Eq. 21), m/s².
    pub ride_comfort: f64,
    /// `J2`, RMS dynamic load of the left tire (Eq. 24), N.
    pub road_holding: f64,
    /// RMS dynamic load of the right tire, N (equal to `road_holding` for a symmetric car).
    pub road_holding_right: f64,
    /// `J3`, mean harvested electrical power with the shared motor fed by the rectified flows
    /// `|Q_l| + |Q_r|` (docs/model.md §5), W; 0 for TS and ARB.
    pub harvested_power: f64,
    /// Harvested power if each side had its own motor, `k_P (σ_l² + σ_r²)`, W.
    pub harvested_power_separate: f64,
    /// Weighted RMS bounce acceleration `sqrt(∫ w_k² G_b df)`, m/s² (the tables' "bounce RMS").
    pub bounce_acceleration: f64,
    /// Weighted RMS roll acceleration `sqrt(∫ w_e² G_r df)`, rad/s² (the tables' "roll RMS").
    pub roll_acceleration: f64,
    /// Unweighted RMS bounce acceleration, m/s².
    pub bounce_acceleration_unweighted: f64,
    /// Unweighted RMS roll acceleration, rad/s².
    pub roll_acceleration_unweighted: f64,
    /// RMS motor inlet flow of the left and right chains, m³/s (0 for TS and ARB).
    pub motor_flow_rms: [f64; 2],
    /// Correlation coefficient of the two motor inlet flows.
    pub motor_flow_correlation: f64,
    /// Mean mechanical power dissipated in the two struts, `Σ ∫ Re z G_v df`, W.
    pub strut_dissipated_power: f64,
    /// RMS gauge pressure fluctuation `σ` of the chambers `[left 1, left 2, right 1,
    /// right 2]` (piston side 1, rod side 2) over the band, Pa (0 for TS and ARB).
    #[serde(default)]
    pub chamber_pressure_rms: [f64; 4],
    /// Pressure margin `P − 3σ` of the chamber with the largest `σ`, Pa absolute: how far
    /// the chamber pressure's 3σ trough stays above vacuum (negative: the linear model
    /// predicts the suction side to cavitate for more than ~0.1 % of the time). TS and ARB
    /// have no fluid circuit: their margin is `f64::MAX` (finite, so it serialises and
    /// satisfies any `pressure_margin >= x` constraint).
    #[serde(default)]
    pub pressure_margin: f64,
    /// Roll gradient, the steady roll angle per lateral acceleration with the gravity term
    /// (docs/model.md §11), deg/g: a static solve beside the road's integrals
    /// ([`crate::cornering::roll_gradient_index`]); the largest finite number (`f64::MAX`) for
    /// a car whose roll stiffness does not hold its weight. The equivalent model's road
    /// evaluation ([`Evaluator::evaluate_equivalent`]) leaves it 0: its struts are known only
    /// at the end, where the study evaluates it.
    #[serde(default)]
    pub roll_gradient: f64,
    /// Model evaluations the quadrature spent.
    pub evaluations: usize,
    /// Fixed-point iterations of the equivalent-linear model (docs/model.md §10); 0 for the
    /// linear model.
    #[serde(default)]
    pub model_iterations: usize,
}

/// Number of integrated spectral densities.
pub(crate) const COMPONENTS: usize = 14;
/// Component `i`'s tolerance also scales with component `SCALE_OF[i]` (the motor-flow
/// cross-spectrum may cancel to zero; it is judged against the left flow's variance).
pub(crate) const SCALE_OF: [usize; COMPONENTS] = [0, 1, 2, 3, 4, 5, 6, 7, 6, 9, 10, 11, 12, 13];

/// Default relative tolerance of the frequency integration (each integral's estimated error
/// is below this fraction of it; docs/model.md §3 asks 1e-4 on the indices).
pub const DEFAULT_TOLERANCE: f64 = 1e-4;

/// Evaluates designs on one road and band. Built once, shared by threads (it is `Sync`):
/// the road PSD at the quadrature's initial nodes is precomputed.
#[derive(Debug, Clone)]
pub struct Evaluator {
    road: RoadSpectrum,
    band: Band,
    tolerance: f64,
    max_evaluations: usize,
    grid: LogGrid,
    cached_road: Vec<(f64, f64)>,
    coherence: CoherenceTable,
    /// The pipe and accumulators of the first HIIRS car evaluated, at the initial nodes:
    /// the cars that share them (all the designs of a search over bore, motor and load)
    /// do not recompute them there.
    shared: OnceLock<SharedAtNodes>,
    /// The same for the refined panels, filled as the integrations first reach them.
    refined: RefinedPanels,
}

/// At most this many refined panels are kept (about 1.7 kB each); the panels reached after
/// that are computed without the cache.
const MAX_REFINED_PANELS: usize = 8192;

/// The design-independent values at the nodes of the quadrature's refined panels: the road
/// densities, and the pipe and accumulators of the [`SharedAtNodes`] chain. The same panel
/// has the same nodes in every integration ([`LogGrid::panel_frequencies`]), and the designs
/// of a search mostly refine the same panels (near their resonances), so each is computed
/// once, not once per design. A clone starts empty.
#[derive(Default)]
struct RefinedPanels {
    panels: RwLock<HashMap<PanelId, Arc<RefinedPanel>>>,
}

impl Clone for RefinedPanels {
    fn clone(&self) -> Self {
        RefinedPanels::default()
    }
}

impl std::fmt::Debug for RefinedPanels {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.panels.read().map_or(0, |p| p.len());
        write!(f, "RefinedPanels({n} panels)")
    }
}

/// One refined panel's nodes (Hz), the road `(S_D, S_X)` there and, once a sharing car
/// asks, the [`SharedAtNodes`] chain's elements there.
pub(crate) struct RefinedPanel {
    frequencies: [f64; NODES_PER_PANEL],
    road: [(f64, f64); NODES_PER_PANEL],
    elements: OnceLock<Box<[SharedElements; NODES_PER_PANEL]>>,
}

impl RefinedPanel {
    fn elements(&self, chain: &HydraulicChain) -> &[SharedElements; NODES_PER_PANEL] {
        self.elements.get_or_init(|| {
            // The same ω as the integrand's at these nodes.
            Box::new(
                self.frequencies
                    .map(|f| chain.shared_elements(2.0 * PI * f)),
            )
        })
    }
}

/// A chain's [`SharedElements`] at the quadrature's initial nodes.
#[derive(Debug, Clone)]
struct SharedAtNodes {
    chain: HydraulicChain,
    elements: Vec<SharedElements>,
}

impl SharedAtNodes {
    fn new(chain: &HydraulicChain, nodes: &[f64]) -> Self {
        SharedAtNodes {
            chain: chain.clone(),
            // The same ω as the integrand's at these nodes.
            elements: nodes
                .iter()
                .map(|&f| chain.shared_elements(2.0 * PI * f))
                .collect(),
        }
    }
}

impl Evaluator {
    /// An evaluator with a relative tolerance (e.g. [`DEFAULT_TOLERANCE`]), on a band that
    /// ends below the road's tyre envelope limit ([`Band::validate_on`]).
    pub fn new(road: RoadParams, band: Band, tolerance: f64) -> Result<Self, SpectraError> {
        band.validate_on(&road)?;
        finite_in_range(
            "integration.tolerance",
            tolerance,
            tolerance > 0.0 && tolerance < 1.0,
            "a relative tolerance in (0, 1)",
        )?;
        let road = RoadSpectrum::new(road)?;
        // Panels at most 1.2 wide in ln f (≈ 3.3× in f): the smooth parts of the integrands are
        // then resolved by the initial grid, and adaptivity goes to the resonances.
        let grid = LogGrid::new(band.f_min, band.f_max, &BREAKPOINTS, 1.2);
        let coherence = CoherenceTable::new(&road, band.f_min, band.f_max);
        let cached_road = grid.initial_nodes().iter().map(|&f| road.psd(f)).collect();
        Ok(Evaluator {
            road,
            band,
            tolerance,
            max_evaluations: 200_000,
            grid,
            cached_road,
            coherence,
            shared: OnceLock::new(),
            refined: RefinedPanels::default(),
        })
    }

    /// The road density and coherence at `f` off the initial nodes.
    pub(crate) fn road_at(&self, f: f64) -> (f64, f64) {
        let sd = self.road.auto_psd(f);
        (sd, sd * self.coherence.coherence(f))
    }

    /// The cached values of a refined panel, computed on first use; `None` when the panel is
    /// untracked or the cache is full.
    fn refined_panel(&self, id: PanelId) -> Option<Arc<RefinedPanel>> {
        {
            let panels = self
                .refined
                .panels
                .read()
                .unwrap_or_else(PoisonError::into_inner);
            if let Some(panel) = panels.get(&id) {
                return Some(panel.clone());
            }
            // Full: the caller computes the nodes itself (building the panel would be wasted).
            if panels.len() >= MAX_REFINED_PANELS {
                return None;
            }
        }
        let frequencies = self.grid.panel_frequencies(id)?;
        let panel = Arc::new(RefinedPanel {
            frequencies,
            road: frequencies.map(|f| self.road_at(f)),
            elements: OnceLock::new(),
        });
        let mut panels = self
            .refined
            .panels
            .write()
            .unwrap_or_else(PoisonError::into_inner);
        if panels.len() >= MAX_REFINED_PANELS {
            return None;
        }
        Some(panels.entry(id).or_insert(panel).clone())
    }

    /// The road `(S_D, S_X)` at the quadrature's `node` at `f`, from the caches where they
    /// hold it: `panel` keeps the refined panel last reached (`None` to start).
    pub(crate) fn road_at_node(
        &self,
        f: f64,
        node: Node,
        panel: &mut Option<(PanelId, Arc<RefinedPanel>)>,
    ) -> (f64, f64) {
        if let Some(k) = node.initial_index() {
            return self.cached_road[k];
        }
        if panel.as_ref().map(|p| p.0) != Some(node.panel) {
            *panel = self.refined_panel(node.panel).map(|p| (node.panel, p));
        }
        match panel {
            Some((_, p)) => p.road[node.index],
            None => self.road_at(f),
        }
    }

    /// The road spectrum.
    pub fn road(&self) -> &RoadSpectrum {
        &self.road
    }

    /// The integration band.
    pub fn band(&self) -> &Band {
        &self.band
    }

    /// The relative tolerance.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The quadrature's grid.
    pub(crate) fn grid(&self) -> &LogGrid {
        &self.grid
    }

    /// The quadrature's budget of model evaluations.
    pub(crate) fn max_evaluations(&self) -> usize {
        self.max_evaluations
    }

    /// The indices of a car whose struts are the passive network `design` (issue 16): the
    /// same road, spectra and quadrature as [`Evaluator::evaluate`]; nothing is harvested
    /// (`J3 = 0`), and `strut_dissipated_power` is the power the network absorbs.
    pub fn evaluate_passive(
        &self,
        vehicle: &VehicleParams,
        design: &PassiveStrut,
    ) -> Result<Indices, SpectraError> {
        let car = HalfCar::with_passive(*vehicle, design.clone())?;
        self.evaluate(&car)
    }

    /// The quadrature of `car`'s densities; with `cached`, the design-independent values at
    /// the nodes come from the evaluator's caches (bit for bit the same integrals).
    fn integrate(
        &self,
        car: &HalfCar,
        cached: bool,
    ) -> Result<crate::quadrature::Quadrature<COMPONENTS>, SpectraError> {
        // A symmetric car's densities come from its two modes ([`modal_densities`]).
        let mirrored = car.path() == SolverPath::Symmetric;
        let shared = car.chain().filter(|_| cached).and_then(|chain| {
            let cache = self
                .shared
                .get_or_init(|| SharedAtNodes::new(chain, &self.grid.initial_nodes()));
            cache.chain.shares_elements_with(chain).then_some(cache)
        });
        // The refined panel whose nodes are being evaluated.
        let mut refined: Option<(PanelId, Arc<RefinedPanel>)> = None;
        self.grid.integrate(
            self.tolerance,
            self.max_evaluations,
            &SCALE_OF,
            |f, node| {
                let ((sd, sx), at_node) = match node.initial_index() {
                    Some(k) => (self.cached_road[k], shared.map(|s| &s.elements[k])),
                    None if !cached => (self.road_at(f), None),
                    None => {
                        if refined.as_ref().map(|r| r.0) != Some(node.panel) {
                            refined = self.refined_panel(node.panel).map(|p| (node.panel, p));
                        }
                        match &refined {
                            Some((_, panel)) => (
                                panel.road[node.index],
                                shared.map(|s| &panel.elements(&s.chain)[node.index]),
                            ),
                            None => (self.road_at(f), None),
                        }
                    }
                };
                let omega = 2.0 * PI * f;
                if mirrored {
                    let r = car.modal_response_with(omega, at_node)?;
                    return Ok(modal_densities(&r, f, sd, sx));
                }
                let r = car.frequency_response_with(omega, at_node)?;
                Ok::<_, SpectraError>(densities(&r, f, sd, sx, false))
            },
        )
    }

    /// The indices of `car` on this road.
    pub fn evaluate(&self, car: &HalfCar) -> Result<Indices, SpectraError> {
        let result = self.integrate(car, true)?;
        if !result.converged {
            return Err(SpectraError::NotConverged {
                tolerance: self.tolerance,
                evaluations: result.evaluations,
            });
        }
        let (power_gain, system_pressure) = match car.suspension() {
            Suspension::Hiirs(h) => (h.power_gain(), Some(h.system_pressure)),
            _ => (0.0, None),
        };
        let mut indices = indices_from_integrals(
            &result.values,
            result.evaluations,
            power_gain,
            system_pressure,
        );
        indices.roll_gradient = crate::cornering::roll_gradient_index(car)?;
        check_finite(&indices)?;
        Ok(indices)
    }
}

/// The indices from the fourteen integrals of a car's densities: `power_gain` `k_P` turns the
/// motor flows into power, `system_pressure` (`None` without a fluid circuit) sets the margin.
pub(crate) fn indices_from_integrals(
    v: &[f64; COMPONENTS],
    evaluations: usize,
    power_gain: f64,
    system_pressure: Option<f64>,
) -> Indices {
    let chamber_pressure_rms = [v[10], v[11], v[12], v[13]].map(|x| x.max(0.0).sqrt());
    let pressure_margin = pressure_margin(system_pressure, &chamber_pressure_rms);
    let (var_l, var_r) = (v[6].max(0.0), v[7].max(0.0));
    let (sigma_l, sigma_r) = (var_l.sqrt(), var_r.sqrt());
    let correlation = if sigma_l > 0.0 && sigma_r > 0.0 {
        (v[8] / (sigma_l * sigma_r)).clamp(-1.0, 1.0)
    } else {
        0.0
    };
    Indices {
        ride_comfort: (BOUNCE_FACTOR.powi(2) * v[0] + ROLL_FACTOR.powi(2) * v[1]).sqrt(),
        road_holding: v[4].sqrt(),
        road_holding_right: v[5].sqrt(),
        harvested_power: power_gain * rectified_mean_square(sigma_l, sigma_r, correlation),
        harvested_power_separate: power_gain * (var_l + var_r),
        bounce_acceleration: v[0].sqrt(),
        roll_acceleration: v[1].sqrt(),
        bounce_acceleration_unweighted: v[2].sqrt(),
        roll_acceleration_unweighted: v[3].sqrt(),
        motor_flow_rms: [sigma_l, sigma_r],
        motor_flow_correlation: correlation,
        strut_dissipated_power: v[9],
        chamber_pressure_rms,
        pressure_margin,
        roll_gradient: 0.0,
        evaluations,
        model_iterations: 0,
    }
}

/// Number of standard deviations of the pressure margin.
pub const MARGIN_SIGMAS: f64 = 3.0;

/// `P − 3 max σ` (Pa) for a HIIRS of system pressure `P`; `f64::MAX` without a fluid circuit.
pub fn pressure_margin(system_pressure: Option<f64>, chamber_pressure_rms: &[f64; 4]) -> f64 {
    match system_pressure {
        Some(p) => {
            let worst = chamber_pressure_rms.iter().copied().fold(0.0, f64::max);
            p - MARGIN_SIGMAS * worst
        }
        None => f64::MAX,
    }
}

/// `E[(|X| + |Y|)²]` for zero-mean jointly Gaussian `X, Y`:
/// `σx² + σy² + 2E|X||Y|`, `E|X||Y| = (2σxσy/π)(sqrt(1 − ρ²) + ρ asin ρ)` (docs/model.md §5).
pub fn rectified_mean_square(sigma_x: f64, sigma_y: f64, rho: f64) -> f64 {
    let abs_product = hiirs_model::gaussian::mean_abs_product(sigma_x, sigma_y, rho);
    sigma_x * sigma_x + sigma_y * sigma_y + 2.0 * abs_product
}

/// Checks that every reported quantity ([`INDEX_FIELDS`]) is finite; the error names the
/// first that is not. (Converged integrals are finite, so only the sums and products formed
/// from them — the ride comfort, the powers, the pressure margin — can overflow.)
pub(crate) fn check_finite(i: &Indices) -> Result<(), SpectraError> {
    match INDEX_FIELDS
        .iter()
        .find(|field| !(field.values)(i).iter().all(|v| v.is_finite()))
    {
        Some(field) => Err(SpectraError::NonFinite { what: field.key }),
        None => Ok(()),
    }
}

/// PSD `hᴴ S h` of an output with responses `h = (h_l, h_r)` to the two tracks (Eq. 18).
#[inline]
pub fn output_psd(h: [C64; 2], sd: f64, sx: f64) -> f64 {
    sd * (h[0].norm_sqr() + h[1].norm_sqr()) + 2.0 * sx * (h[0].conj() * h[1]).re
}

/// Real part of the cross-PSD `aᴴ S b` of two outputs.
#[inline]
pub fn cross_psd_re(a: [C64; 2], b: [C64; 2], sd: f64, sx: f64) -> f64 {
    (sd * (a[0].conj() * b[0] + a[1].conj() * b[1])
        + sx * (a[0].conj() * b[1] + a[1].conj() * b[0]))
        .re
}

/// The integrated spectral densities at `f`. With `mirrored`, the right side's responses
/// are the left side's with the inputs swapped, and their densities are not recomputed.
#[inline]
pub(crate) fn densities(
    r: &FrequencyResponse,
    f: f64,
    sd: f64,
    sx: f64,
    mirrored: bool,
) -> [f64; COMPONENTS] {
    let w2 = r.omega * r.omega;
    let bounce = output_psd(r.displacement[2], sd, sx) * w2 * w2;
    let roll = output_psd(r.displacement[3], sd, sx) * w2 * w2;
    let wk = bounce_weighting(f);
    let we = roll_weighting(f);
    // Mean power into the strut pair, Re(vᴴ Z v): with the struts coupled only through the
    // bounce and roll modes it is 2 Re z_b |v_b|² + 2 Re z_r |v_a|² (= Σ Re z |v_j|² uncoupled).
    let [v_l, v_r] = r.strut_velocity;
    let in_phase = [(v_l[0] + v_r[0]) * 0.5, (v_l[1] + v_r[1]) * 0.5];
    let anti_phase = [(v_l[0] - v_r[0]) * 0.5, (v_l[1] - v_r[1]) * 0.5];
    let [z_b, z_r] = r.modal_strut_impedance;
    let dissipated =
        2.0 * (z_b.re * output_psd(in_phase, sd, sx) + z_r.re * output_psd(anti_phase, sd, sx));
    let tire_left = output_psd(r.tire_load[0], sd, sx);
    let flow_left = output_psd(r.motor_flow[0], sd, sx);
    let piston_left = output_psd(r.chamber_pressure[0], sd, sx);
    let annulus_left = output_psd(r.chamber_pressure[1], sd, sx);
    let [tire_right, flow_right, piston_right, annulus_right] = if mirrored {
        [tire_left, flow_left, piston_left, annulus_left]
    } else {
        [
            output_psd(r.tire_load[1], sd, sx),
            output_psd(r.motor_flow[1], sd, sx),
            output_psd(r.chamber_pressure[2], sd, sx),
            output_psd(r.chamber_pressure[3], sd, sx),
        ]
    };
    [
        wk * wk * bounce,
        we * we * roll,
        bounce,
        roll,
        tire_left,
        tire_right,
        flow_left,
        flow_right,
        cross_psd_re(r.motor_flow[0], r.motor_flow[1], sd, sx),
        dissipated,
        piston_left,
        annulus_left,
        piston_right,
        annulus_right,
    ]
}

/// [`densities`] of a symmetric car from its [`ModalResponse`]: with `S₊ = (S_D + S_X)/2`
/// and `S₋ = (S_D − S_X)/2`, a left output of modal values `m, n` has the PSD
/// `S₊|m|² + S₋|n|²` (the right one the same), and outputs proportional to the strut
/// velocity (motor flow, chamber pressures) have `|q|²` times its PSD; the two motor flows'
/// cross-PSD is `|q|² (S₊|m_v|² − S₋|n_v|²)`, the in-phase strut velocity's PSD `S₊|m_v|²`,
/// the anti-phase one's `S₋|n_v|²` (Eq. 18, docs/model.md §2). The same densities to rounding,
/// without forming the single-track responses.
#[inline]
pub(crate) fn modal_densities(r: &ModalResponse, f: f64, sd: f64, sx: f64) -> [f64; COMPONENTS] {
    let (plus, minus) = ((sd + sx) * 0.5, (sd - sx) * 0.5);
    let w2 = r.omega * r.omega;
    let ([w, yb], [a, th]) = (r.bounce, r.roll);
    let bounce = plus * yb.norm_sqr() * (w2 * w2);
    let roll = minus * th.norm_sqr() * (w2 * w2);
    let (wk, we) = (bounce_weighting(f), roll_weighting(f));
    let one = C64::new(1.0, 0.0);
    let tire = r.tire.norm_sqr() * (plus * (w - one).norm_sqr() + minus * (a - one).norm_sqr());
    let [v_b, v_r] = r.strut_velocity;
    let (in_phase, anti_phase) = (plus * v_b.norm_sqr(), minus * v_r.norm_sqr());
    let velocity = in_phase + anti_phase;
    let [z_b, z_r] = r.modal_strut_impedance;
    let dissipated = 2.0 * (z_b.re * in_phase + z_r.re * anti_phase);
    let q_sq = r.motor_flow_per_velocity.norm_sqr();
    let flow = q_sq * velocity;
    let [p_piston, p_annulus] = r.chamber_pressure_per_velocity;
    let piston = p_piston.norm_sqr() * velocity;
    let annulus = p_annulus.norm_sqr() * velocity;
    [
        wk * wk * bounce,
        we * we * roll,
        bounce,
        roll,
        tire,
        tire,
        flow,
        flow,
        q_sq * (in_phase - anti_phase),
        dissipated,
        piston,
        annulus,
        piston,
        annulus,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use hiirs_model::{HiirsParams, PassiveNetwork, TraditionalParams};

    /// An evaluator that has cached the first chain's pipe and accumulators gives every
    /// later car — sharing them or not — bit for bit the indices of a fresh evaluator.
    #[test]
    fn shared_chain_elements_change_no_index() {
        use crate::{Band, RoadParams};
        let fresh = || Evaluator::new(RoadParams::default(), Band::default(), 1e-4).unwrap();
        let v = VehicleParams::default();
        let designs = [
            HiirsParams::default(),
            HiirsParams {
                cylinder_bore: 0.02,
                external_resistance: 40.0,
                motor_displacement: 3e-5,
                ..HiirsParams::default()
            },
            HiirsParams {
                pipe_length: 2.0,
                ..HiirsParams::default()
            },
            HiirsParams {
                lp_precharge_volume: 2.0 * HiirsParams::default().lp_precharge_volume,
                ..HiirsParams::default()
            },
        ];
        let reused = fresh();
        for h in designs {
            let car = HalfCar::new(v, Suspension::Hiirs(h)).unwrap();
            assert_eq!(
                reused.evaluate(&car).unwrap(),
                fresh().evaluate(&car).unwrap()
            );
        }
        // Cached (a fresh evaluator caches its first car's chain) against computed at every
        // node (an evaluator that cached another pipe first).
        let primed = fresh();
        let other = HalfCar::new(v, Suspension::Hiirs(designs[2])).unwrap();
        primed.evaluate(&other).unwrap();
        for h in &designs[..2] {
            let car = HalfCar::new(v, Suspension::Hiirs(*h)).unwrap();
            assert_eq!(
                primed.evaluate(&car).unwrap(),
                fresh().evaluate(&car).unwrap()
            );
        }
        let first = reused.shared.get().unwrap();
        let other_pipe = HydraulicChain::new(&designs[2]).unwrap();
        assert!(first
            .chain
            .shares_elements_with(&HydraulicChain::new(&designs[1]).unwrap()));
        assert!(!first.chain.shares_elements_with(&other_pipe));
        assert!(!first
            .chain
            .shares_elements_with(&HydraulicChain::new(&designs[3]).unwrap()));
        // The check valves enter the shared products too.
        let other_valve = HiirsParams {
            check_valve_resistance: 2.0 * HiirsParams::default().check_valve_resistance,
            ..HiirsParams::default()
        };
        assert!(!first
            .chain
            .shares_elements_with(&HydraulicChain::new(&other_valve).unwrap()));
    }

    /// The refined panels' cached road and chain elements change no integral: small bores
    /// (which refine deep), a car with another pipe and a TS, on an evaluator whose caches
    /// earlier cars filled, integrate bit for bit as when every node is computed.
    #[test]
    fn refined_panel_cache_changes_no_integral() {
        use crate::{Band, RoadParams};
        let e = Evaluator::new(RoadParams::default(), Band::default(), 1e-4).unwrap();
        let v = VehicleParams::default();
        let hiirs = |cylinder_bore, pipe_length| {
            let h = HiirsParams {
                cylinder_bore,
                pipe_length,
                ..HiirsParams::default()
            };
            HalfCar::new(v, Suspension::Hiirs(h)).unwrap()
        };
        let pipe = HiirsParams::default().pipe_length;
        let cars = [
            hiirs(0.01, pipe),
            hiirs(0.012, pipe),
            hiirs(0.01, 2.0 * pipe),
            hiirs(0.02, pipe),
            HalfCar::new(v, Suspension::Traditional(TraditionalParams::default())).unwrap(),
        ];
        for round in 0..2 {
            for car in &cars {
                let computed = e.integrate(car, false).unwrap();
                assert!(computed.evaluations > e.grid.initial_nodes().len());
                assert_eq!(e.integrate(car, true).unwrap(), computed, "round {round}");
            }
        }
        let panels = e.refined.panels.read().unwrap();
        assert!(!panels.is_empty());
        assert!(panels.values().any(|p| p.elements.get().is_some()));
    }

    /// The modal densities of a symmetric car equal the single-track ones (the formulas they
    /// replace) to rounding, each against its own magnitude (the motor flows' cross-PSD, which
    /// may cancel, against the flow's): the HIIRS at three bores, the TS, the ARB and a
    /// passive modal strut, 0.5–200 Hz. (Below the band the tire load `tire · (w − 1)`
    /// cancels: at 0.3 Hz the two forms differ by 1e-13.)
    #[test]
    fn modal_densities_equal_the_single_track_ones() {
        use hiirs_model::AntiRollBarParams;
        let v = VehicleParams::default();
        let hiirs = |cylinder_bore| {
            let h = HiirsParams {
                cylinder_bore,
                ..HiirsParams::default()
            };
            HalfCar::new(v, Suspension::Hiirs(h)).unwrap()
        };
        let cars = [
            hiirs(0.05),
            hiirs(0.012),
            hiirs(0.07),
            HalfCar::new(v, Suspension::Traditional(TraditionalParams::default())).unwrap(),
            HalfCar::new(
                v,
                Suspension::AntiRollBar(TraditionalParams::default(), AntiRollBarParams::default()),
            )
            .unwrap(),
            HalfCar::with_passive(
                v,
                PassiveStrut::modal(
                    PassiveNetwork::damper(1500.0),
                    PassiveNetwork::damper(4000.0),
                    2e4,
                ),
            )
            .unwrap(),
        ];
        let mut worst = 0.0f64;
        for car in &cars {
            let mut f = 0.5;
            while f < 200.0 {
                let omega = 2.0 * PI * f;
                let (sd, sx) = (1e-4 / f, 0.7e-4 / (1.0 + f));
                let modal =
                    modal_densities(&car.modal_response_with(omega, None).unwrap(), f, sd, sx);
                let direct = densities(&car.frequency_response(omega).unwrap(), f, sd, sx, false);
                for i in 0..COMPONENTS {
                    let scale = direct[i].abs().max(direct[SCALE_OF[i]].abs());
                    let error = (modal[i] - direct[i]).abs();
                    assert!(
                        error <= 1e-13 * scale,
                        "{f} Hz, density {i}: {} vs {}",
                        modal[i],
                        direct[i]
                    );
                    if scale > 0.0 {
                        worst = worst.max(error / scale);
                    }
                }
                f *= 1.11;
            }
        }
        assert!(worst > 0.0, "the two forms round differently somewhere");
        // The general path has no modal response.
        let asymmetric = VehicleParams {
            right: hiirs_model::SideParams {
                unsprung_mass: 1.1 * v.right.unsprung_mass,
                ..v.right
            },
            ..v
        };
        let car = HalfCar::new(asymmetric, Suspension::Hiirs(HiirsParams::default())).unwrap();
        assert!(car.modal_response_with(10.0, None).is_err());
    }

    /// The mirrored densities of a symmetric car are bit for bit the computed ones, for the
    /// HIIRS, a passive modal strut and the TS.
    #[test]
    fn mirrored_densities_are_the_computed_ones() {
        let v = VehicleParams::default();
        let cars = [
            HalfCar::new(v, Suspension::Hiirs(HiirsParams::default())).unwrap(),
            HalfCar::new(
                v,
                Suspension::Hiirs(HiirsParams {
                    cylinder_bore: 0.012,
                    ..HiirsParams::default()
                }),
            )
            .unwrap(),
            HalfCar::new(v, Suspension::Traditional(TraditionalParams::default())).unwrap(),
            HalfCar::with_passive(
                v,
                PassiveStrut::modal(
                    PassiveNetwork::damper(1500.0),
                    PassiveNetwork::damper(4000.0),
                    2e4,
                ),
            )
            .unwrap(),
        ];
        for car in &cars {
            assert_eq!(car.path(), SolverPath::Symmetric);
            let mut f = 0.5;
            while f < 80.0 {
                let r = car.frequency_response(2.0 * PI * f).unwrap();
                let (sd, sx) = (1e-4 / f, 0.3e-4 / f);
                let direct = densities(&r, f, sd, sx, false);
                assert_eq!(densities(&r, f, sd, sx, true), direct, "{f} Hz");
                assert!(direct[5] > 0.0);
                f *= 1.37;
            }
        }
    }
}
