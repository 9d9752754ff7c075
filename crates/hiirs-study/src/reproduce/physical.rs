//! The study's designs judged against physics (issue 13): the chambers' pressure margin of
//! every HIIRS design (ours and the paper's), the three-objective front constrained to a
//! positive margin beside the unconstrained one, and the optima simulated by the nonlinear
//! model, with the paper's ranking TS / ARB / HIIRS checked on them; and the anti-roll bar's
//! optima with the paper's bar (Eq. 14 as printed) beside those of a physical bar
//! (`anti_roll_bar.geometry = "physical"`, docs/nonlinear.md).

use hiirs_config::Config;
use hiirs_model::{BarGeometry, SuspensionKind};
use hiirs_sim::{compare_one, CompareOptions, KindComparison};
use serde::Serialize;

use super::{front_params, Budget, EvaluatedDesign, Results};
use crate::constraint::{IndexConstraint, Relation};
use crate::design::DesignEvaluator;
use crate::front::{self, Extreme, ParetoSettings};
use crate::progress::Silent;
use crate::{paper, Index, StudyError};

/// A HIIRS design's linear pressure margin (system pressure − 3 σ of the worst chamber).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Margin {
    /// The design's name.
    pub label: String,
    /// Its parameters R, D_c, q_m.
    pub parameters: [f64; 3],
    /// The margin, Pa (positive: the chambers keep 3 σ above zero gauge pressure).
    pub margin: f64,
}

/// One optimum simulated by the nonlinear model over seeded roads.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Judged {
    /// The design's name.
    pub label: String,
    /// Linear and nonlinear indices with 95 % intervals.
    pub comparison: KindComparison,
}

/// Everything the physical checks found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhysicalChecks {
    /// The margin of every HIIRS design of the study and of the paper.
    pub margins: Vec<Margin>,
    /// The bound of the constrained front, Pa.
    pub margin_bound: f64,
    /// Normalised hypervolume of the unconstrained front (the study's).
    pub hypervolume: f64,
    /// Normalised hypervolume of the front constrained to `margin >= margin_bound`.
    pub constrained_hypervolume: f64,
    /// Size of the constrained front, and how many of its designs keep the bound.
    pub constrained_size: usize,
    /// Designs of the constrained front that keep the bound.
    pub constrained_feasible: usize,
    /// X1, X2, X3 of the constrained front: (R, D_c, q_m) and J1, J2, J3, margin.
    pub constrained_extremes: Vec<([f64; 3], [f64; 4])>,
    /// The ride-comfort optima TS, ARB, HIIRS, the road-holding optima, and X1–X3, each
    /// simulated nonlinearly (empty when the budget skips the simulations).
    pub nonlinear: Vec<Judged>,
    /// The anti-roll bar's optima with the paper's and with a physical bar.
    pub anti_roll_bar: BarGeometries,
}

/// One optimum of the ARB car's `C_e` and `k_a`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BarOptimum {
    /// The design's name.
    pub label: String,
    /// The bar's geometry: the paper's (Eq. 14 as printed) or physical.
    pub geometry: BarGeometry,
    /// The index minimised.
    pub objective: Index,
    /// Damping `C_e`, N·s/m.
    pub damping: f64,
    /// Bar stiffness `k_a`, N·m/rad.
    pub stiffness: f64,
    /// `J1`, m/s².
    pub ride_comfort: f64,
    /// Weighted roll acceleration RMS, rad/s².
    pub roll_acceleration: f64,
    /// Model evaluations spent finding it.
    pub evaluations: usize,
}

impl BarOptimum {
    fn of(d: &EvaluatedDesign, geometry: BarGeometry, objective: Index) -> Self {
        BarOptimum {
            label: d.label.clone(),
            geometry,
            objective,
            damping: d.value(super::ARB_KEYS[1]),
            stiffness: d.value(super::ARB_KEYS[0]),
            ride_comfort: d.indices.ride_comfort,
            roll_acceleration: d.indices.roll_acceleration,
            evaluations: d.evaluations,
        }
    }
}

/// The ARB's ride-comfort and roll-acceleration optima with the paper's bar (the study's)
/// and with a physical bar (the same GA and polish, budget and seed), and the TS's
/// ride-comfort optimum for reference.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BarGeometries {
    /// J1 optima: the paper's bar, the physical bar.
    pub ride_comfort: [BarOptimum; 2],
    /// Roll-acceleration optima: the paper's bar, the physical bar.
    pub roll_acceleration: [BarOptimum; 2],
    /// `J1` of the TS's J1 optimum, m/s².
    pub ts_ride_comfort: f64,
    /// Damping `C_e` of the TS's J1 optimum, N·s/m.
    pub ts_damping: f64,
    /// Weighted roll acceleration RMS of the TS's J1 optimum, rad/s².
    pub ts_roll_acceleration: f64,
}

/// The ARB's optima with a physical bar on `config`, beside the study's with the paper's.
fn bar_geometries(
    config: &Config,
    budget: &Budget,
    r: &Results,
) -> Result<BarGeometries, StudyError> {
    let mut physical = config.clone();
    physical.anti_roll_bar.geometry = BarGeometry::Physical;
    let designs = DesignEvaluator::new(&physical, &[])?;
    let optimum = |objective: Index, what: &str| {
        super::optimise(
            &designs,
            SuspensionKind::Arb,
            objective,
            &format!("ARB, physical bar ({what})"),
            budget,
            r.seed,
        )
        .map(|d| BarOptimum::of(&d, BarGeometry::Physical, objective))
    };
    let paper = |d: &EvaluatedDesign, objective| {
        BarOptimum::of(d, config.anti_roll_bar.geometry, objective)
    };
    let ts = &r.ride.ts;
    Ok(BarGeometries {
        ride_comfort: [
            paper(&r.ride.arb, Index::RideComfort),
            optimum(Index::RideComfort, "J1")?,
        ],
        roll_acceleration: [
            paper(&r.roll[1], Index::RollAcceleration),
            optimum(Index::RollAcceleration, "roll")?,
        ],
        ts_ride_comfort: ts.indices.ride_comfort,
        ts_damping: ts.value(super::TS_KEY),
        ts_roll_acceleration: ts.indices.roll_acceleration,
    })
}

/// The margin bound of the constrained front: a positive margin (docs/nonlinear.md: every
/// design with a positive margin cavitated less than 1 % of the time).
pub const MARGIN_BOUND: f64 = 0.0;

/// Runs the physical checks on the study's results.
pub fn compute(
    config: &Config,
    budget: &Budget,
    r: &Results,
) -> Result<PhysicalChecks, StudyError> {
    let (front, extremes) = constrained_front(config, budget, r.seed)?;
    let feasible = front
        .front
        .iter()
        .filter(|p| p.indices.pressure_margin >= MARGIN_BOUND)
        .count();
    Ok(PhysicalChecks {
        margins: margins(config, r)?,
        margin_bound: MARGIN_BOUND,
        hypervolume: r.front.hypervolume,
        constrained_hypervolume: front.hypervolume,
        constrained_size: front.front.len(),
        constrained_feasible: feasible,
        constrained_extremes: extremes,
        nonlinear: judged(config, budget, r)?,
        anti_roll_bar: bar_geometries(config, budget, r)?,
    })
}

fn hiirs_params(d: &EvaluatedDesign) -> [f64; 3] {
    paper::HIIRS_KEYS.map(|k| d.value(k))
}

fn margins(config: &Config, r: &Results) -> Result<Vec<Margin>, StudyError> {
    let mut out = Vec::new();
    let ours = [&r.initial[2], &r.ride.hiirs, &r.road.hiirs, &r.roll[0]];
    for d in ours {
        out.push(Margin {
            label: d.label.clone(),
            parameters: hiirs_params(d),
            margin: d.indices.pressure_margin,
        });
    }
    for x in Extreme::ALL {
        let d = r.front.extreme(x);
        out.push(Margin {
            label: format!("{} (front)", x.name()),
            parameters: front_params(d),
            margin: d.indices.pressure_margin,
        });
    }
    let designs = DesignEvaluator::new(config, &[])?;
    let papers = [
        ("paper: Table 5 HIIRS", paper::T5_HIIRS_PARAMS),
        ("paper: Table 6 HIIRS", paper::T6_HIIRS_PARAMS),
        ("paper: Table 8 X1", paper::TABLE8[0].params),
        ("paper: Table 8 X2", paper::TABLE8[1].params),
        ("paper: Table 8 X3", paper::TABLE8[2].params),
    ];
    for (label, p) in papers {
        let design: Vec<(String, f64)> = paper::HIIRS_KEYS
            .iter()
            .map(|k| k.to_string())
            .zip(p)
            .collect();
        let indices = designs.evaluate_design(SuspensionKind::Hiirs, &design)?;
        out.push(Margin {
            label: label.into(),
            parameters: p,
            margin: indices.pressure_margin,
        });
    }
    Ok(out)
}

type Extremes = Vec<([f64; 3], [f64; 4])>;

fn constrained_front(
    config: &Config,
    budget: &Budget,
    seed: u64,
) -> Result<(front::ParetoReport, Extremes), StudyError> {
    let mut settings = ParetoSettings {
        population: budget.nsga_population,
        generations: budget.nsga_generations,
        seed,
        constraints: vec![IndexConstraint {
            index: Index::PressureMargin,
            relation: Relation::AtLeast,
            value: MARGIN_BOUND,
        }],
        ..ParetoSettings::default()
    };
    for v in &mut settings.variables {
        v.log = v.spans_decades();
    }
    let report = front::run(config, &settings, &Silent)?;
    let extremes = Extreme::ALL
        .into_iter()
        .map(|x| {
            let p = report.extreme(x);
            let params = front_params(p);
            let i = &p.indices;
            (
                params,
                [
                    i.ride_comfort,
                    i.road_holding,
                    i.harvested_power,
                    i.pressure_margin,
                ],
            )
        })
        .collect();
    Ok((report, extremes))
}

fn judged(config: &Config, budget: &Budget, r: &Results) -> Result<Vec<Judged>, StudyError> {
    if budget.sim_seeds < 2 {
        return Ok(Vec::new());
    }
    let options = CompareOptions {
        seeds: budget.sim_seeds,
        first_seed: r.seed,
        duration: budget.sim_duration,
        tolerance: config.tolerance,
    };
    let mut designs: Vec<(String, Config, SuspensionKind)> = Vec::new();
    for o in [&r.ride, &r.road] {
        for d in [&o.ts, &o.arb, &o.hiirs] {
            designs.push((d.label.clone(), d.config.clone(), d.kind));
        }
    }
    for x in Extreme::ALL {
        let mut c = config.clone();
        for (key, v) in paper::HIIRS_KEYS
            .iter()
            .zip(front_params(r.front.extreme(x)))
        {
            c.set_value(key, v)?;
        }
        designs.push((x.name().to_string(), c, SuspensionKind::Hiirs));
    }
    use rayon::prelude::*;
    designs
        .par_iter()
        .map(|(label, c, kind)| {
            let comparison = compare_one(
                &c.vehicle,
                &c.suspension(*kind),
                &c.road,
                &c.band,
                &c.simulation,
                &options,
                None,
            )?;
            Ok(Judged {
                label: label.clone(),
                comparison,
            })
        })
        .collect()
}
