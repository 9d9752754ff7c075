//! The equivalent-linear HIIRS on the road (docs/model.md §10): the fixed point between the
//! struts' velocity statistics and the equivalent struts linearised for them
//! ([`hiirs_model::EquivalentStrut`]).
//!
//! Start from the linear model's strut velocities; linearise the circuit for their variance,
//! their mean frequency and the left/right correlation; integrate the response of the car with
//! those struts; repeat until the statistics move by less than [`FIXED_POINT_TOLERANCE`]
//! relative, at most [`MAX_FIXED_POINT_ITERATIONS`] times. Most iterations integrate only the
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

/// Largest relative change of the strut statistics between two iterations at which the fixed
/// point has converged.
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
    /// integrations. Either ends where the full integration's statistics move by less than
    /// [`FIXED_POINT_TOLERANCE`]; the indices are that integration's (docs/model.md §10,
    /// "The fixed point").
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
        let (mut stats, mut spent) = rule.statistics(&linear)?;
        let mut iteration = 0;
        for (round, tolerance) in RULE_TOLERANCES.into_iter().enumerate() {
            let search = search_on_rule(vehicle, &struts, &rule, stats, tolerance)?;
            (stats, iteration, spent) = (
                search.next,
                iteration + search.iterations,
                spent + search.evaluations,
            );
            if !search.settled && round == 0 {
                // A map the undamped combination does not settle even near (a nearly locked
                // strut's): the plain iteration from the linear model's statistics.
                let start = self.full_integration(&linear)?;
                spent += start.evaluations;
                return self.plain_iteration(
                    vehicle,
                    &struts,
                    start.statistics,
                    &mut spent,
                    iteration,
                );
            }
            iteration += 1;
            let strut = struts.at(&stats)?;
            let car = HalfCar::with_equivalent(*vehicle, *h, strut.clone())?;
            let full = self.full_integration(&car)?;
            spent += full.evaluations;
            if relative_change(&stats, &full.statistics) <= FIXED_POINT_TOLERANCE {
                return equivalent_evaluation(strut, &full, stats, spent, iteration, h);
            }
            rule = StatisticsRule::refined(self, &full);
            stats = Anderson::default().next(&stats, &full.statistics);
        }
        match self.plain_iteration(vehicle, &struts, stats, &mut spent, iteration) {
            Err(SpectraError::FixedPointNotConverged { .. }) => {
                // A map that cycles from where the rule left it (a safeguard: a nearly locked
                // strut at the atmospheric system pressure is the kind that could; none of
                // Table 3's corners does): from the linear model's statistics, as for a first
                // search that does not settle.
                let start = self.full_integration(&linear)?;
                spent += start.evaluations;
                let done = iteration + MAX_PLAIN_ITERATIONS;
                self.plain_iteration(vehicle, &struts, start.statistics, &mut spent, done)
            }
            other => other,
        }
    }

    /// The plain fixed-point iteration of full integrations from `stats`, after `done`
    /// iterations; `spent` counts the model evaluations, those of a failed iteration too.
    fn plain_iteration(
        &self,
        vehicle: &VehicleParams,
        struts: &Struts,
        mut stats: StrutStatistics,
        spent: &mut usize,
        done: usize,
    ) -> Result<(EquivalentStrut, EquivalentEvaluation), SpectraError> {
        let mut change = f64::INFINITY;
        let mut mixer = Anderson::default();
        let h = struts.h;
        for iteration in done + 1..=done + MAX_PLAIN_ITERATIONS {
            let strut = struts.at(&stats)?;
            let car = HalfCar::with_equivalent(*vehicle, *h, strut.clone())?;
            let full = self.full_integration(&car)?;
            *spent += full.evaluations;
            change = relative_change(&stats, &full.statistics);
            if change <= FIXED_POINT_TOLERANCE {
                return equivalent_evaluation(strut, &full, stats, *spent, iteration, h);
            }
            if iteration == done + DAMPED_AFTER {
                // A map this steep (a nearly locked strut's) throws the undamped
                // combination about: start again from here with a small mixing parameter.
                mixer = Anderson::damped(DAMPED_MIXING);
            }
            stats = mixer.next(&stats, &full.statistics);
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

/// The equivalent struts of the fixed point's successive iterates, each built from the
/// suction chambers' pressure RMS the last one settled at (its passes then take a few
/// instead of a dozen, [`EquivalentStrut::near`]). One per evaluation: not shared.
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

    /// The struts for `stats`.
    fn at(&self, stats: &StrutStatistics) -> Result<EquivalentStrut, SpectraError> {
        let strut = EquivalentStrut::near(self.h, self.c, stats, self.last.borrow().as_ref())?;
        *self.last.borrow_mut() = Some(strut.clone());
        Ok(strut)
    }
}

/// How a search on a rule ended.
#[derive(Debug)]
struct RuleSearch {
    /// The iterate after the last one, at which the full integration is made.
    next: StrutStatistics,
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
    mut stats: StrutStatistics,
    tolerance: f64,
) -> Result<RuleSearch, SpectraError> {
    let mut mixer = Anderson::default();
    let mut evaluations = 0;
    for iteration in 1..=MAX_RULE_ITERATIONS {
        let strut = struts.at(&stats)?;
        let car = HalfCar::with_equivalent(*vehicle, *struts.h, strut)?;
        let (next, spent) = rule.statistics(&car)?;
        evaluations += spent;
        // A rule too coarse for this car (one that misses a sharp resonance) may give
        // statistics of no use: the full integration decides, and refines it.
        let usable = usable(&next);
        let change = relative_change(&stats, &next);
        if usable {
            // The full integration is made at the next iterate, nearer the fixed point
            // than this one.
            stats = mixer.next(&stats, &next);
        }
        if !usable || change <= tolerance {
            return Ok(RuleSearch {
                next: stats,
                settled: true,
                iterations: iteration,
                evaluations,
            });
        }
    }
    Ok(RuleSearch {
        next: stats,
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

/// Largest relative change of the three statistics.
fn relative_change(a: &StrutStatistics, b: &StrutStatistics) -> f64 {
    let rel = |x: f64, y: f64| (x - y).abs() / x.abs().max(y.abs()).max(f64::MIN_POSITIVE);
    rel(a.velocity_variance, b.velocity_variance)
        .max(rel(a.acceleration_variance, b.acceleration_variance))
        .max((a.correlation - b.correlation).abs())
}

/// Anderson acceleration of the fixed point (Anderson 1965; Walker & Ni, "Anderson
/// acceleration for fixed-point iterations", SIAM J. Numer. Anal. 49, 2011) on the
/// coordinates `x = [ln σ_v², ln σ_a², ρ]`, with a relaxed plain step as its safeguard: the
/// next iterate combines the last few so that their residuals `F(x) − x` cancel in the
/// least-squares sense; where that combination is ill-conditioned or reaches beyond the
/// plain step, the plain step `x + w (F(x) − x)` is taken instead, its relaxation `w`
/// halved whenever the residual grows (a map as steep as a nearly locked strut's, whose
/// plain iteration cycles, then still contracts) and grown back while it shrinks.
#[derive(Debug)]
struct Anderson {
    /// The last iterates and residuals, oldest first.
    history: Vec<([f64; 3], [f64; 3])>,
    /// Anderson's mixing parameter `β`: the combination is `x + βg − (ΔX + βΔG)γ`; also the
    /// largest relaxation of the plain step.
    mixing: f64,
    /// Relaxation of the plain step.
    relaxation: f64,
    /// Size of the last residual.
    last_residual: f64,
}

impl Default for Anderson {
    fn default() -> Self {
        Anderson {
            history: Vec::new(),
            mixing: 1.0,
            relaxation: 1.0,
            last_residual: f64::INFINITY,
        }
    }
}

/// Iterations after which the fixed point restarts with a damped combination.
const DAMPED_AFTER: usize = 40;
/// The damped combination's mixing parameter.
const DAMPED_MIXING: f64 = 0.05;

/// Iterates Anderson's combination keeps.
const ANDERSON_DEPTH: usize = 3;
/// Smallest relaxation of the plain step.
const MIN_RELAXATION: f64 = 1.0 / 1024.0;

impl Anderson {
    /// A combination with mixing parameter `mixing` that never relaxes further.
    fn damped(mixing: f64) -> Self {
        Anderson {
            mixing,
            relaxation: mixing,
            ..Anderson::default()
        }
    }

    fn next(&mut self, current: &StrutStatistics, mapped: &StrutStatistics) -> StrutStatistics {
        let x = coordinates(current);
        let fx = coordinates(mapped);
        let g = [fx[0] - x[0], fx[1] - x[1], fx[2] - x[2]];
        let size = g.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if size > self.last_residual {
            self.relaxation = (self.relaxation * 0.5).max(MIN_RELAXATION);
        } else {
            self.relaxation = (self.relaxation * 1.5).min(self.mixing);
        }
        self.last_residual = size;
        self.history.push((x, g));
        if self.history.len() > ANDERSON_DEPTH + 1 {
            self.history.remove(0);
        }
        // The combination is trusted only within twice the plain step's reach (and within
        // a factor e of the variances): beyond that it extrapolates a poor secant model.
        let reach = (2.0 * size).min(1.0);
        let trusted = |y: &[f64; 3]| {
            y.iter().all(|v| v.is_finite())
                && y[2].abs() < 1.0
                && (0..3).all(|d| (y[d] - x[d]).abs() <= reach)
        };
        let w = self.relaxation;
        match self.combination() {
            Some(y) if trusted(&y) => from_coordinates(y),
            _ => from_coordinates([x[0] + w * g[0], x[1] + w * g[1], x[2] + w * g[2]]),
        }
    }

    /// `x_k + β g_k − (ΔX + β ΔG) γ`, `γ` minimising `|g_k − ΔG γ|` (normal equations).
    fn combination(&self) -> Option<[f64; 3]> {
        let n = self.history.len();
        if n < 2 {
            return None;
        }
        let (xk, gk) = self.history[n - 1];
        let diffs: Vec<([f64; 3], [f64; 3])> = self
            .history
            .windows(2)
            .map(|w| {
                let ((x0, g0), (x1, g1)) = (w[0], w[1]);
                (
                    [x1[0] - x0[0], x1[1] - x0[1], x1[2] - x0[2]],
                    [g1[0] - g0[0], g1[1] - g0[1], g1[2] - g0[2]],
                )
            })
            .collect();
        let m = diffs.len();
        let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let a: Vec<Vec<f64>> = (0..m)
            .map(|i| (0..m).map(|j| dot(&diffs[i].1, &diffs[j].1)).collect())
            .collect();
        let b: Vec<f64> = diffs.iter().map(|d| dot(&d.1, &gk)).collect();
        let gamma = solve_small(a, b)?;
        let mut y = [0.0; 3];
        for d in 0..3 {
            y[d] = xk[d] + self.mixing * gk[d];
            for (i, (dx, dg)) in diffs.iter().enumerate() {
                y[d] -= gamma[i] * (dx[d] + self.mixing * dg[d]);
            }
        }
        Some(y)
    }
}

/// Gaussian elimination with partial pivoting of a small system; `None` when it is (nearly)
/// singular.
fn solve_small(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    let scale = a.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    if scale.is_nan() || scale <= 0.0 {
        return None;
    }
    for col in 0..n {
        let pivot = (col..n).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() <= 1e-12 * scale {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        for row in col + 1..n {
            let f = a[row][col] / a[col][col];
            for k in col..n {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let sum: f64 = (row + 1..n).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - sum) / a[row][row];
    }
    Some(x)
}

/// The fixed point's coordinates of `s`.
fn coordinates(s: &StrutStatistics) -> [f64; 3] {
    [
        s.velocity_variance.ln(),
        s.acceleration_variance.ln(),
        s.correlation,
    ]
}

/// The statistics at coordinates `x`.
fn from_coordinates(x: [f64; 3]) -> StrutStatistics {
    StrutStatistics {
        velocity_variance: x[0].exp(),
        acceleration_variance: x[1].exp(),
        correlation: x[2].clamp(-1.0, 1.0),
    }
}

#[cfg(test)]
mod tests {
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

    /// The search by the rule ends at the fixed point of the plain iteration of full
    /// integrations (the reference), within what the tolerance allows, on the default HIIRS
    /// and on designs of the Table 3 corners whose maps contract slowly (a 5 cm³ motor, a
    /// 0.5 Ω load, a 0.1 MPa system pressure) or quickly; and it spends fewer model
    /// evaluations.
    #[test]
    fn the_rule_search_ends_at_the_plain_iterations_fixed_point() {
        let e = evaluator();
        let (v, c) = (VehicleParams::default(), CircuitParams::default());
        let designs = [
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
        ];
        for h in designs {
            let (_, searched) = e.equivalent_strut(&v, &h, &c).unwrap();
            let linear = HalfCar::new(v, Suspension::Hiirs(h)).unwrap();
            let start = e.full_integration(&linear).unwrap();
            let mut spent = start.evaluations;
            let (_, plain) = e
                .plain_iteration(&v, &Struts::new(&h, &c), start.statistics, &mut spent, 0)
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
