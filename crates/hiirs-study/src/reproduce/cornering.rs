//! The optima in a corner (docs/model.md §11): the ride-comfort optima of TS, ARB (the
//! paper's and the physical bar) and HIIRS side by side in the ISO 7401 step steer, by the
//! linear model and by the nonlinear one, and the HIIRS's ride-comfort optimum held to the
//! ARB optimum's roll gradient.

use hiirs_config::Config;
use hiirs_model::{BarGeometry, SuspensionKind};

use super::{optimise_constrained, Budget, EvaluatedDesign, Results};
use crate::constraint::{IndexConstraint, Relation};
use crate::cornering::{evaluate_cornering, CorneringIndices};
use crate::simulate::{self, cornering_summary, CorneringSummary, InputKind, SimulationRequest};
use crate::{DesignEvaluator, Index, Silent, StudyError};

/// One design in a corner.
#[derive(Debug, Clone)]
pub struct CorneringRow {
    /// The design's name.
    pub label: String,
    /// The suspension.
    pub kind: SuspensionKind,
    /// Its ride comfort `J1` on the road, m/s² (the study's model).
    pub ride_comfort: f64,
    /// The frequency-domain figures (the linear model; the HIIRS by the run's `hiirs.model`).
    pub linear: CorneringIndices,
    /// The nonlinear model's step steer and roll gradients (`None` when the budget skips the
    /// simulations; the error text when the simulation failed).
    pub nonlinear: Option<Result<CorneringSummary, String>>,
}

/// The optima in a corner.
#[derive(Debug, Clone)]
pub struct CorneringComparison {
    /// TS, ARB (paper's bar), ARB (physical bar), HIIRS: the ride-comfort optima; then the
    /// HIIRS ride-comfort optimum held to the ARB's roll gradient.
    pub rows: Vec<CorneringRow>,
    /// The bound of the held optimum: the ARB (paper's bar) optimum's roll gradient, deg/g.
    pub bound: f64,
    /// Whether the held HIIRS optimum meets the bound.
    pub held_feasible: bool,
}

/// The comparison for the results `r` of a run on `config`.
pub fn compute(
    config: &Config,
    budget: &Budget,
    r: &Results,
) -> Result<CorneringComparison, StudyError> {
    let arb = &r.ride.arb;
    let bound = evaluate_cornering(&arb.config, SuspensionKind::Arb)?.roll_gradient;
    let held = held_hiirs_optimum(config, budget, r.seed, bound)?;
    let held_feasible = held.indices.roll_gradient <= bound;
    let mut physical = arb.config.clone();
    physical.anti_roll_bar.geometry = BarGeometry::Physical;
    let bar_name = |g: BarGeometry| match g {
        BarGeometry::Paper => "paper's bar",
        BarGeometry::Physical => "physical bar",
    };
    let designs: Vec<(String, SuspensionKind, Config, f64)> = vec![
        named(&r.ride.ts),
        (
            format!(
                "{}, {}",
                arb.label,
                bar_name(arb.config.anti_roll_bar.geometry)
            ),
            SuspensionKind::Arb,
            arb.config.clone(),
            arb.indices.ride_comfort,
        ),
        (
            format!("{}, {}", arb.label, bar_name(BarGeometry::Physical)),
            SuspensionKind::Arb,
            physical.clone(),
            DesignEvaluator::new(&physical, &[])?
                .evaluate(&physical, SuspensionKind::Arb)?
                .ride_comfort,
        ),
        named(&r.ride.hiirs),
        named(&held),
    ];
    let rows = designs
        .into_iter()
        .map(|(label, kind, config, ride_comfort)| {
            Ok(CorneringRow {
                linear: evaluate_cornering(&config, kind)?,
                nonlinear: (budget.sim_seeds >= 2)
                    .then(|| nonlinear(&config, kind).map_err(|e| e.to_string())),
                label,
                kind,
                ride_comfort,
            })
        })
        .collect::<Result<Vec<_>, StudyError>>()?;
    Ok(CorneringComparison {
        rows,
        bound,
        held_feasible,
    })
}

fn named(d: &EvaluatedDesign) -> (String, SuspensionKind, Config, f64) {
    (
        d.label.clone(),
        d.kind,
        d.config.clone(),
        d.indices.ride_comfort,
    )
}

/// The HIIRS's ride-comfort optimum with `roll_gradient <= bound`, by the study's GA and
/// polish.
fn held_hiirs_optimum(
    config: &Config,
    budget: &Budget,
    seed: u64,
    bound: f64,
) -> Result<EvaluatedDesign, StudyError> {
    let designs = DesignEvaluator::new(config, &[])?;
    let constraint = IndexConstraint {
        index: Index::RollGradient,
        relation: Relation::AtMost,
        value: bound,
    };
    let (design, _) = optimise_constrained(
        &designs,
        SuspensionKind::Hiirs,
        Index::RideComfort,
        "HIIRS (J1, roll gradient ≤ the ARB's)",
        budget,
        seed,
        &[constraint],
    )?;
    Ok(design)
}

/// The nonlinear step steer of the cornering keys and the roll gradients at 0.3 g and 0.6 g.
fn nonlinear(config: &Config, kind: SuspensionKind) -> Result<CorneringSummary, StudyError> {
    let request = SimulationRequest {
        suspension: kind,
        input: InputKind::Cornering,
        ..SimulationRequest::default()
    };
    let scenario = simulate::scenario(config, &request)?;
    let run = simulate::run(&scenario, &Silent)?;
    cornering_summary(&scenario, &run)?
        .ok_or_else(|| StudyError::Numerical("the cornering run gave no step steer".into()))
}
