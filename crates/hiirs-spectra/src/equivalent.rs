//! The equivalent-linear HIIRS on the road (docs/model.md §10): the fixed point between the
//! struts' velocity statistics and the equivalent struts linearised for them
//! ([`hiirs_model::EquivalentStrut`]).
//!
//! Start from the linear model's strut velocities; linearise the circuit for their variance,
//! their mean frequency and the left/right correlation, and for the suction chambers'
//! pressure RMS; integrate the response of the car with those struts, and take the suction RMS
//! they imply; repeat until both move by less than [`FIXED_POINT_TOLERANCE`] relative, at most
//! [`MAX_FIXED_POINT_ITERATIONS`] times. Most iterations integrate only the
//! four densities of the statistics on a fixed rule, corrected to the full adaptive
//! integration, which confirms the fixed point ([`Evaluator::equivalent_strut`]).

use std::collections::HashSet;
use std::f64::consts::PI;

use hiirs_model::{
    gaussian, CircuitParams, EquivalentStrut, HalfCar, HiirsParams, ModalResponse, OperatingPoint,
    SolverPath, StrutStatistics, Suspension, VehicleParams, C64,
};
use serde::{Deserialize, Serialize};

use crate::evaluate::{
    check_finite, indices_from_integrals, modal_densities, pressure_margin, COMPONENTS,
};
use crate::quadrature::{Node, PanelId, NODES_PER_PANEL};
use crate::{Evaluator, Indices, SpectraError};

mod iterate;
use iterate::{Anderson, Iterate, DAMPED_AFTER, DAMPED_MIXING};

/// Largest relative change of the strut statistics and the suction chambers' pressure RMS
/// between two iterations at which the fixed point has converged.
pub const FIXED_POINT_TOLERANCE: f64 = 1e-5;
/// Iterations after which a fixed point that has not converged is an error: those of the
/// searches on a rule, and [`MAX_PLAIN_ITERATIONS`] of the plain iteration from where they
/// end and as many again from the linear model's statistics.
pub const MAX_FIXED_POINT_ITERATIONS: usize =
    RULE_TOLERANCES.len() * (MAX_RULE_ITERATIONS + 1) + 2 * MAX_PLAIN_ITERATIONS;
/// Full integrations of the plain iteration after which it is given up.
pub const MAX_PLAIN_ITERATIONS: usize = 100;

/// Components: the fourteen of [`Evaluator::evaluate`], then the variances of the in-phase
/// and anti-phase strut velocity and of their derivatives.
const EXTENDED: usize = COMPONENTS + 4;

/// The indices of the equivalent-linear HIIRS and how its fixed point ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EquivalentEvaluation {
    /// The indices, with the index names of [`Evaluator::evaluate`].
    pub indices: Indices,
    /// Fixed-point iterations spent (each one integration of the car's response).
    pub iterations: usize,
    /// The strut velocity statistics at the fixed point.
    pub statistics: StrutStatistics,
    /// The mean manifold pressures and accumulator compliances at the fixed point.
    pub operating_point: OperatingPoint,
}

impl Evaluator {
    /// The indices of the HIIRS `h` in the circuit `c` on this road by the equivalent-linear
    /// model (docs/model.md §10). The car must be left/right symmetric. A fixed point that
    /// does not converge within [`MAX_FIXED_POINT_ITERATIONS`] is
    /// [`SpectraError::FixedPointNotConverged`], never a number.
    pub fn evaluate_equivalent(
        &self,
        vehicle: &VehicleParams,
        h: &HiirsParams,
        c: &CircuitParams,
    ) -> Result<EquivalentEvaluation, SpectraError> {
        Ok(self.equivalent_strut(vehicle, h, c)?.1)
    }

    /// [`Evaluator::evaluate_equivalent`] with the equivalent struts it ends with (for the
    /// response of the car with them, [`HalfCar::with_equivalent`]).
    ///
    /// The fixed point is sought on a fixed rule first (the Gauss points of the quadrature's
    /// initial panels) and confirmed by the full adaptive integration; where the two differ,
    /// the rule moves to the Gauss points of the panels the full integration ended with,
    /// corrected by the difference there (a defect correction), and the search goes on once
    /// more. A car the rule does not settle for goes on by the plain iteration of full
    /// integrations. Either ends where the full integration's statistics and the suction RMS the
    /// struts imply move by less than [`FIXED_POINT_TOLERANCE`]; the indices are that
    /// integration's (docs/model.md §10, "The fixed point").
    pub fn equivalent_strut(
        &self,
        vehicle: &VehicleParams,
        h: &HiirsParams,
        c: &CircuitParams,
    ) -> Result<(EquivalentStrut, EquivalentEvaluation), SpectraError> {
        if !vehicle.is_symmetric() {
            return Err(SpectraError::AsymmetricCar);
        }
        c.validate()?;
        let struts = Struts::new(h, c);
        let linear = HalfCar::new(*vehicle, Suspension::Hiirs(*h))?;
        let mut rule = StatisticsRule::initial(self);
        let (stats, mut spent) = rule.statistics(&linear)?;
        let mut iterate = struts.start(stats)?;
        let mut iteration = 0;
        for (round, tolerance) in RULE_TOLERANCES.into_iter().enumerate() {
            let search = search_on_rule(vehicle, &struts, &rule, iterate, tolerance)?;
            (iterate, iteration, spent) = (
                search.next,
                iteration + search.iterations,
                spent + search.evaluations,
            );
            if !search.settled && round == 0 {
                // A map the undamped combination does not settle even near (a nearly locked
                // strut's): the plain iteration from the linear model's statistics.
                let start = self.full_integration(&linear)?;
                spent += start.evaluations;
                let start = struts.start(start.statistics)?;
                return self.plain_iteration(vehicle, &struts, start, &mut spent, iteration);
            }
            iteration += 1;
            let strut = struts.at(&iterate)?;
            let car = HalfCar::with_equivalent(*vehicle, *h, strut.clone())?;
            let full = self.full_integration(&car)?;
            spent += full.evaluations;
            let mapped = iterate.mapped(full.statistics, &strut);
            if iterate.change(&mapped) <= FIXED_POINT_TOLERANCE {
                return equivalent_evaluation(strut, &full, iterate.stats, spent, iteration, h);
            }
            rule = StatisticsRule::refined(self, &full);
            iterate = Anderson::default().next(&iterate, &mapped);
        }
        match self.plain_iteration(vehicle, &struts, iterate, &mut spent, iteration) {
            Err(SpectraError::FixedPointNotConverged { .. }) => {
                // A map that cycles from where the rule left it (a safeguard: a nearly locked
                // strut at the atmospheric system pressure is the kind that could; none of
                // Table 3's corners does): from the linear model's statistics, as for a first
                // search that does not settle.
                let start = self.full_integration(&linear)?;
                spent += start.evaluations;
                let start = struts.start(start.statistics)?;
                let done = iteration + MAX_PLAIN_ITERATIONS;
                self.plain_iteration(vehicle, &struts, start, &mut spent, done)
            }
            other => other,
        }
    }

    /// The plain fixed-point iteration of full integrations from `iterate`, after `done`
    /// iterations; `spent` counts the model evaluations, those of a failed iteration too.
    fn plain_iteration(
        &self,
        vehicle: &VehicleParams,
        struts: &Struts,
        mut iterate: Iterate,
        spent: &mut usize,
        done: usize,
    ) -> Result<(EquivalentStrut, EquivalentEvaluation), SpectraError> {
        let mut change = f64::INFINITY;
        let mut mixer = Anderson::default();
        let h = struts.h;
        for iteration in done + 1..=done + MAX_PLAIN_ITERATIONS {
            // The robust path: each iterate's suction RMS settled against its struts.
            let strut = struts.settled(&iterate.stats)?;
            iterate = iterate.with_implied(iterate.stats, strut.suction_rms());
            let car = HalfCar::with_equivalent(*vehicle, *h, strut.clone())?;
            let full = self.full_integration(&car)?;
            *spent += full.evaluations;
            let mapped = iterate.mapped(full.statistics, &strut);
            change = iterate.change(&mapped);
            if change <= FIXED_POINT_TOLERANCE {
                return equivalent_evaluation(strut, &full, iterate.stats, *spent, iteration, h);
            }
            if iteration == done + DAMPED_AFTER {
                // A map this steep (a nearly locked strut's) throws the undamped
                // combination about: start again from here with a small mixing parameter.
                mixer = Anderson::damped(DAMPED_MIXING);
            }
            iterate = mixer.next(&iterate, &mapped);
        }
        Err(SpectraError::FixedPointNotConverged {
            iterations: done + MAX_PLAIN_ITERATIONS,
            change,
        })
    }

    /// The full adaptive integration of the extended densities of `car` (symmetric) on this
    /// road, with the strut statistics' densities at every node it visited.
    fn full_integration(&self, car: &HalfCar) -> Result<FullIntegration, SpectraError> {
        if car.path() != SolverPath::Symmetric {
            return Err(SpectraError::AsymmetricCar);
        }
        let mut scale = [0; EXTENDED];
        for (i, s) in scale.iter_mut().enumerate() {
            *s = if i < COMPONENTS {
                crate::evaluate::SCALE_OF[i]
            } else {
                i
            };
        }
        let mut nodes = Vec::with_capacity(4 * self.grid().initial_nodes().len());
        let mut panel = None;
        let result = self.grid().integrate(
            self.tolerance(),
            self.max_evaluations(),
            &scale,
            |f, node| {
                let road = self.road_at_node(f, node, &mut panel);
                let d = extended_densities(&response_at(car, f)?, f, road.0, road.1);
                let mut statistics = [0.0; STATISTICS];
                statistics.copy_from_slice(&d[COMPONENTS..]);
                nodes.push(VisitedNode {
                    node,
                    road,
                    statistics,
                });
                Ok::<_, SpectraError>(d)
            },
        )?;
        if !result.converged {
            return Err(SpectraError::NotConverged {
                tolerance: self.tolerance(),
                evaluations: result.evaluations,
            });
        }
        let v = result.values;
        Ok(FullIntegration {
            statistics: statistics_of(&v[COMPONENTS..]),
            integrals: v,
            evaluations: result.evaluations,
            nodes,
        })
    }
}

/// The equivalent struts of the fixed point's successive iterates, each linearised once for
/// the iterate's suction chambers' pressure RMS, its mean state and the manifolds'
/// fluctuation sought from the last one's ([`EquivalentStrut::with_suction_rms`]). One per
/// evaluation: not shared.
struct Struts<'a> {
    h: &'a HiirsParams,
    c: &'a CircuitParams,
    last: std::cell::RefCell<Option<EquivalentStrut>>,
}

impl<'a> Struts<'a> {
    fn new(h: &'a HiirsParams, c: &'a CircuitParams) -> Self {
        Self {
            h,
            c,
            last: std::cell::RefCell::new(None),
        }
    }

    /// The struts of `iterate`.
    fn at(&self, iterate: &Iterate) -> Result<EquivalentStrut, SpectraError> {
        let suction = iterate.suction.unwrap_or([0.0; 2]);
        let (h, c, stats) = (self.h, self.c, &iterate.stats);
        linearisable(stats, suction)?;
        let last = self.last.borrow();
        let strut = EquivalentStrut::with_suction_rms(h, c, stats, suction, last.as_ref())?;
        drop(last);
        *self.last.borrow_mut() = Some(strut.clone());
        Ok(strut)
    }

    /// The struts for `stats` with the suction pressure RMS settled against them
    /// ([`EquivalentStrut::near`], started from the last struts').
    fn settled(&self, stats: &StrutStatistics) -> Result<EquivalentStrut, SpectraError> {
        linearisable(stats, [0.0; 2])?;
        let strut = EquivalentStrut::near(self.h, self.c, stats, self.last.borrow().as_ref())?;
        *self.last.borrow_mut() = Some(strut.clone());
        Ok(strut)
    }

    /// The iterate of the statistics `stats` with the suction pressure RMS that struts whose
    /// chambers never reach the floor imply (none in a pure liquid).
    fn start(&self, stats: StrutStatistics) -> Result<Iterate, SpectraError> {
        linearisable(&stats, [0.0; 2])?;
        let strut = EquivalentStrut::with_suction_rms(self.h, self.c, &stats, [0.0; 2], None)?;
        let suction = (self.c.air_fraction > 0.0).then(|| strut.implied_suction_rms());
        Ok(Iterate { stats, suction })
    }
}

/// Checks an iterate's statistics and suction chambers' pressure RMS before the struts are
/// linearised for them. Values the linearisation cannot take come from the fixed point itself
/// (the parameters were checked before it started), so they are the model's breakdown on
/// this design, [`SpectraError::NotLinearisable`], not the invalid parameters the struts'
/// constructor would call them.
fn linearisable(stats: &StrutStatistics, suction: [f64; 2]) -> Result<(), SpectraError> {
    let positive = |x: f64| x.is_finite() && x > 0.0;
    let bad = if !positive(stats.velocity_variance) {
        Some(("strut velocity variance", stats.velocity_variance))
    } else if !positive(stats.acceleration_variance) || !stats.mean_frequency().is_finite() {
        Some(("strut acceleration variance", stats.acceleration_variance))
    } else if !stats.correlation.is_finite() {
        Some(("left/right strut velocity correlation", stats.correlation))
    } else {
        let bad_suction = suction.into_iter().find(|r| !(r.is_finite() && *r >= 0.0));
        bad_suction.map(|r| ("suction chambers' pressure RMS", r))
    };
    match bad {
        Some((quantity, value)) => Err(SpectraError::NotLinearisable { quantity, value }),
        None => Ok(()),
    }
}

/// How a search on a rule ended.
#[derive(Debug)]
struct RuleSearch {
    /// The iterate after the last one, at which the full integration is made.
    next: Iterate,
    /// Whether the rule's statistics moved by less than the tolerance, or were of no use
    /// (then `next` is the last iterate), before [`MAX_RULE_ITERATIONS`].
    settled: bool,
    iterations: usize,
    evaluations: usize,
}

/// The fixed point of the HIIRS of `struts` sought on `rule` from `stats`, until
/// the statistics move by less than `tolerance`, at most [`MAX_RULE_ITERATIONS`] times.
fn search_on_rule(
    vehicle: &VehicleParams,
    struts: &Struts,
    rule: &StatisticsRule,
    mut iterate: Iterate,
    tolerance: f64,
) -> Result<RuleSearch, SpectraError> {
    let mut mixer = Anderson::default();
    let mut evaluations = 0;
    for iteration in 1..=MAX_RULE_ITERATIONS {
        let strut = struts.at(&iterate)?;
        let implied = strut.implied_suction_rms();
        let car = HalfCar::with_equivalent(*vehicle, *struts.h, strut)?;
        let (next, spent) = rule.statistics(&car)?;
        evaluations += spent;
        // A rule too coarse for this car (one that misses a sharp resonance) may give
        // statistics of no use: the full integration decides, and refines it.
        let usable = usable(&next);
        let mapped = iterate.with_implied(next, implied);
        let change = iterate.change(&mapped);
        if usable {
            // The full integration is made at the next iterate, nearer the fixed point
            // than this one.
            iterate = mixer.next(&iterate, &mapped);
        }
        if !usable || change <= tolerance {
            return Ok(RuleSearch {
                next: iterate,
                settled: true,
                iterations: iteration,
                evaluations,
            });
        }
    }
    Ok(RuleSearch {
        next: iterate,
        settled: false,
        iterations: MAX_RULE_ITERATIONS,
        evaluations,
    })
}

/// The evaluation at the fixed point `stats`, whose full integration is `full`.
fn equivalent_evaluation(
    strut: EquivalentStrut,
    full: &FullIntegration,
    stats: StrutStatistics,
    spent: usize,
    iterations: usize,
    h: &HiirsParams,
) -> Result<(EquivalentStrut, EquivalentEvaluation), SpectraError> {
    let mut indices = equivalent_indices(&full.integrals, spent, &strut, h);
    indices.model_iterations = iterations;
    check_finite(&indices)?;
    let evaluation = EquivalentEvaluation {
        indices,
        iterations,
        statistics: stats,
        operating_point: *strut.operating_point(),
    };
    Ok((strut, evaluation))
}

/// The number of integrals the strut statistics come from ([`extended_densities`]).
const STATISTICS: usize = EXTENDED - COMPONENTS;

/// The rule tolerances of the searches, the first on the initial panels' Gauss points, the
/// others on the corrected rule of the last full integration's panels: a search stops where
/// its rule's statistics move by less than its tolerance. The first rule's statistics are a
/// few per cent off the full integration's, so it only brings the iterate near; a corrected
/// rule's step is as good as the full integration's to far below its tolerance, and the full
/// integration is made after that step.
const RULE_TOLERANCES: [f64; 3] = [1e-1, 1e-4, 1e-4];

/// Iterations on one rule after which the full integration is consulted whether or not the
/// rule's fixed point has been reached.
const MAX_RULE_ITERATIONS: usize = 8;

/// Whether a rule's statistics can be linearised for: finite, positive variances and a
/// correlation in `[-1, 1]`.
fn usable(s: &StrutStatistics) -> bool {
    s.velocity_variance > 0.0
        && s.acceleration_variance > 0.0
        && s.velocity_variance.is_finite()
        && s.acceleration_variance.is_finite()
        && s.correlation.abs() <= 1.0
}

/// The statistics from the four integrals of [`extended_densities`]' last components.
fn statistics_of(v: &[f64]) -> StrutStatistics {
    StrutStatistics::from_modal([v[0], v[1]], [v[2], v[3]])
}

/// The modal response of `car` at `f` and the share of the strut velocity its rectifiers
/// pass on (1 without equivalent struts).
fn response_at(car: &HalfCar, f: f64) -> Result<(ModalResponse, [C64; 2]), SpectraError> {
    let omega = 2.0 * PI * f;
    let r = car.modal_response_with(omega, None)?;
    let delivered = match car.equivalent() {
        Some(e) => e.delivered(omega),
        None => [C64::new(1.0, 0.0); 2],
    };
    Ok((r, delivered))
}

/// A node the full integration visited: where, the road there, the statistics' densities.
#[derive(Debug, Clone, Copy)]
struct VisitedNode {
    node: Node,
    road: (f64, f64),
    statistics: [f64; STATISTICS],
}

/// One full adaptive integration of the extended densities.
#[derive(Debug)]
struct FullIntegration {
    statistics: StrutStatistics,
    integrals: [f64; EXTENDED],
    evaluations: usize,
    nodes: Vec<VisitedNode>,
}

/// A fixed quadrature rule for the strut statistics' integrals: nodes with their road and
/// weights, and a correction added to its sums.
#[derive(Debug)]
struct StatisticsRule {
    /// Frequency (Hz), `S₊`, `S₋` and weight of each node.
    nodes: Vec<(f64, f64, f64, f64)>,
    correction: [f64; STATISTICS],
}

impl StatisticsRule {
    /// The Gauss points of the initial panels, uncorrected.
    fn initial(e: &Evaluator) -> Self {
        let mut nodes = Vec::new();
        for p in 0..e.grid().panels() {
            let id = PanelId::initial(p);
            let w = e.grid().panel_weights(id).expect("an initial panel");
            for k in (0..NODES_PER_PANEL).filter(|&k| w.gauss[k] != 0.0) {
                let node = Node {
                    panel: id,
                    index: k,
                };
                let mut cursor = None;
                let (sd, sx) = e.road_at_node(w.frequencies[k], node, &mut cursor);
                nodes.push(modal_node(w.frequencies[k], sd, sx, w.gauss[k]));
            }
        }
        StatisticsRule {
            nodes,
            correction: [0.0; STATISTICS],
        }
    }

    /// The Gauss points of the panels `full` ended with, corrected by the difference of its
    /// integrals and theirs (at the iterate `full` integrated).
    fn refined(e: &Evaluator, full: &FullIntegration) -> Self {
        // The quadrature evaluates a panel's nodes one after the other, in order.
        let panels = full.nodes.chunks(NODES_PER_PANEL);
        let visited: HashSet<PanelId> = panels.clone().map(|p| p[0].node.panel).collect();
        let mut nodes = Vec::new();
        let mut correction = [0.0; STATISTICS];
        correction.copy_from_slice(&full.integrals[COMPONENTS..]);
        for panel in panels {
            let id = panel[0].node.panel;
            // Bisected panels are not among the ones it ended with.
            if visited.contains(&id.half(false)) {
                continue;
            }
            let Some(w) = e.grid().panel_weights(id) else {
                continue;
            };
            for n in panel.iter().filter(|n| w.gauss[n.node.index] != 0.0) {
                let (weight, f) = (w.gauss[n.node.index], w.frequencies[n.node.index]);
                for i in 0..STATISTICS {
                    correction[i] -= weight * n.statistics[i];
                }
                nodes.push(modal_node(f, n.road.0, n.road.1, weight));
            }
        }
        StatisticsRule { nodes, correction }
    }

    /// The strut statistics of `car` by this rule, and the model evaluations spent.
    fn statistics(&self, car: &HalfCar) -> Result<(StrutStatistics, usize), SpectraError> {
        if car.path() != SolverPath::Symmetric {
            return Err(SpectraError::AsymmetricCar);
        }
        let mut v = self.correction;
        for &(f, plus, minus, weight) in &self.nodes {
            let d = statistics_densities(&response_at(car, f)?, plus, minus);
            for i in 0..STATISTICS {
                v[i] += weight * d[i];
            }
        }
        Ok((statistics_of(&v), self.nodes.len()))
    }
}

/// A rule's node at `f` of road `(S_D, S_X)` and weight `weight`: `(f, S₊, S₋, weight)`.
fn modal_node(f: f64, sd: f64, sx: f64, weight: f64) -> (f64, f64, f64, f64) {
    (f, (sd + sx) * 0.5, (sd - sx) * 0.5, weight)
}

/// The densities of the strut statistics at a node of modal road densities `S₊`, `S₋`: the
/// in-phase and anti-phase delivered velocity's and their derivatives'.
fn statistics_densities(
    (r, delivered): &(ModalResponse, [C64; 2]),
    plus: f64,
    minus: f64,
) -> [f64; STATISTICS] {
    let [v_b, v_r] = r.strut_velocity;
    let (v_b, v_r) = (v_b * delivered[0], v_r * delivered[1]);
    let (in_phase, anti_phase) = (plus * v_b.norm_sqr(), minus * v_r.norm_sqr());
    let w2 = r.omega * r.omega;
    [in_phase, anti_phase, w2 * in_phase, w2 * anti_phase]
}

/// The fourteen densities and the four of the strut statistics at `f`: those of the velocity
/// the rectifier passes on, the strut velocity times the share `delivered` in each mode.
fn extended_densities(
    response: &(ModalResponse, [C64; 2]),
    f: f64,
    sd: f64,
    sx: f64,
) -> [f64; EXTENDED] {
    let base = modal_densities(&response.0, f, sd, sx);
    let (plus, minus) = ((sd + sx) * 0.5, (sd - sx) * 0.5);
    let mut out = [0.0; EXTENDED];
    out[..COMPONENTS].copy_from_slice(&base);
    out[COMPONENTS..].copy_from_slice(&statistics_densities(response, plus, minus));
    out
}

/// The indices from the extended integrals: the response indices as the linear model's, the
/// harvested power from the equivalent circuit's mean and rectified motor flow, the margin
/// from the mean LP pressure (the suction side's) less three chamber fluctuations.
fn equivalent_indices(
    v: &[f64; EXTENDED],
    evaluations: usize,
    strut: &EquivalentStrut,
    h: &HiirsParams,
) -> Indices {
    let mut base = [0.0; COMPONENTS];
    base.copy_from_slice(&v[..COMPONENTS]);
    let mut indices = indices_from_integrals(&base, evaluations, h.power_gain(), Some(0.0));
    // The circuit modelled is the one the indices describe: with the shared motor both
    // sides' flow is the one motor's (correlation 1), with a motor per side the two rectified
    // flows' correlation; the power "with a motor per side" is that of the circuit as
    // configured.
    let power = strut.harvested_power();
    indices.harvested_power = power;
    indices.harvested_power_separate = power;
    let rms = strut.motor_flow_rms();
    indices.motor_flow_rms = [rms, rms];
    indices.motor_flow_correlation = if strut.shared_motor() {
        1.0
    } else {
        let s = strut.statistics();
        let sigma = s.velocity_rms();
        gaussian::cov_abs(sigma, sigma, s.correlation) / gaussian::var_abs(sigma)
    };
    let suction = strut.operating_point().manifold_pressure[1];
    indices.pressure_margin = pressure_margin(Some(suction), &indices.chamber_pressure_rms);
    indices
}

#[cfg(test)]
mod tests {
    use super::iterate::{relative, relative_change};
    use super::*;
    use crate::{Band, RoadParams};

    fn evaluator() -> Evaluator {
        Evaluator::new(RoadParams::default(), Band::default(), 1e-4).unwrap()
    }

    /// The corrected rule on a full integration's panels gives, at the iterate that
    /// integration was made at, that integration's statistics (to rounding), with the Gauss
    /// points of those panels alone (fewer nodes than the integration spent); uncorrected it
    /// would not.
    #[test]
    fn the_refined_rule_reproduces_its_full_integration() {
        let e = evaluator();
        let (v, h, c) = (
            VehicleParams::default(),
            HiirsParams::default(),
            CircuitParams::default(),
        );
        let (strut, _) = e.equivalent_strut(&v, &h, &c).unwrap();
        let car = HalfCar::with_equivalent(v, h, strut).unwrap();
        let full = e.full_integration(&car).unwrap();
        let rule = StatisticsRule::refined(&e, &full);
        let (ruled, nodes) = rule.statistics(&car).unwrap();
        assert!(
            nodes < full.evaluations / 2,
            "{nodes} of {}",
            full.evaluations
        );
        assert!(relative_change(&ruled, &full.statistics) < 1e-12);
        let uncorrected = StatisticsRule {
            correction: [0.0; STATISTICS],
            ..rule
        };
        let (plain, _) = uncorrected.statistics(&car).unwrap();
        assert!(relative_change(&plain, &full.statistics) > 1e-8);
    }

    /// The fixed point settles the suction chambers' pressure RMS with the statistics: the
    /// struts it ends with imply the suction RMS they were linearised for, to the fixed
    /// point's tolerance, on the designs of the search test below.
    #[test]
    fn the_fixed_point_settles_the_suction_rms_with_the_statistics() {
        let e = evaluator();
        let (v, c) = (VehicleParams::default(), CircuitParams::default());
        for h in rule_search_designs() {
            let (strut, _) = e.equivalent_strut(&v, &h, &c).unwrap();
            let (own, implied) = (strut.suction_rms(), strut.implied_suction_rms());
            for i in 0..2 {
                let change = relative(own[i], implied[i]);
                assert!(
                    own[i] > 0.0 && change <= FIXED_POINT_TOLERANCE,
                    "{h:?}: {own:?} vs {implied:?}"
                );
            }
        }
    }

    /// Designs of the Table 3 corners whose maps contract slowly (a 5 cm³ motor, a 0.5 Ω
    /// load, a 0.1 MPa system pressure) or quickly, and the default.
    fn rule_search_designs() -> [HiirsParams; 4] {
        [
            HiirsParams::default(),
            HiirsParams {
                motor_displacement: 5e-6,
                external_resistance: 0.5,
                ..HiirsParams::default()
            },
            HiirsParams {
                system_pressure: 1e5,
                cylinder_bore: 0.07,
                ..HiirsParams::default()
            },
            HiirsParams {
                cylinder_bore: 0.01,
                pipe_diameter: 0.03,
                ..HiirsParams::default()
            },
        ]
    }

    /// A design whose fixed point reaches values the struts cannot be linearised for is the
    /// model's numerical breakdown, named as such, never an "invalid parameter" (the values
    /// are the model's own, not the user's) and never a number. A motor of 1e300 m³/rev
    /// gives a NaN suction RMS; a road without roughness, zero variances.
    #[test]
    fn a_design_beyond_the_linearisation_is_a_breakdown_not_bad_input() {
        let (v, c) = (VehicleParams::default(), CircuitParams::default());
        let huge_motor = HiirsParams {
            motor_displacement: 1e300,
            ..HiirsParams::default()
        };
        let smooth = RoadParams {
            roughness: 1e-300,
            ..RoadParams::default()
        };
        let smooth = Evaluator::new(smooth, Band::default(), 1e-4).unwrap();
        for (e, h, quantity) in [
            (evaluator(), huge_motor, "suction chambers' pressure RMS"),
            (smooth, HiirsParams::default(), "strut velocity variance"),
        ] {
            match e.evaluate_equivalent(&v, &h, &c) {
                Err(err @ SpectraError::NotLinearisable { .. }) => {
                    let text = err.to_string();
                    assert!(text.contains(quantity), "{text}");
                    assert!(!text.contains("parameter"), "{text}");
                }
                other => panic!("{quantity}: {other:?}"),
            }
        }
    }

    /// The search by the rule ends at the fixed point of the plain iteration of full
    /// integrations (the reference), within what the tolerance allows, on the default HIIRS
    /// and on designs of the Table 3 corners whose maps contract slowly (a 5 cm³ motor, a
    /// 0.5 Ω load, a 0.1 MPa system pressure) or quickly; and it spends fewer model
    /// evaluations.
    #[test]
    fn the_rule_search_ends_at_the_plain_iterations_fixed_point() {
        let e = evaluator();
        let (v, c) = (VehicleParams::default(), CircuitParams::default());
        let designs = rule_search_designs();
        for h in designs {
            let (_, searched) = e.equivalent_strut(&v, &h, &c).unwrap();
            let linear = HalfCar::new(v, Suspension::Hiirs(h)).unwrap();
            let start = e.full_integration(&linear).unwrap();
            let mut spent = start.evaluations;
            let struts = Struts::new(&h, &c);
            let start = struts.start(start.statistics).unwrap();
            let (_, plain) = e
                .plain_iteration(&v, &struts, start, &mut spent, 0)
                .unwrap();
            let (a, b) = (searched.indices, plain.indices);
            for (name, x, y) in [
                ("J1", a.ride_comfort, b.ride_comfort),
                ("J2", a.road_holding, b.road_holding),
                ("J3", a.harvested_power, b.harvested_power),
                ("roll", a.roll_acceleration, b.roll_acceleration),
            ] {
                assert!((x - y).abs() <= 1e-4 * y.abs(), "{h:?}: {name} {x} vs {y}");
            }
            assert!(a.evaluations < b.evaluations, "{h:?}: {a:?} vs {b:?}");
        }
    }
}
