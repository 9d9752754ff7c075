//! The equivalent-linear HIIRS on the road (docs/model.md §10): the fixed point between the
//! struts' velocity statistics and the equivalent struts linearised for them
//! ([`hiirs_model::EquivalentStrut`]).
//!
//! Start from the linear model's strut velocities; linearise the circuit for their variance,
//! their mean frequency and the left/right correlation; integrate the response of the car with
//! those struts; repeat until the statistics move by less than [`FIXED_POINT_TOLERANCE`]
//! relative, at most [`MAX_FIXED_POINT_ITERATIONS`] times.

use std::f64::consts::PI;

use hiirs_model::{
    CircuitParams, EquivalentStrut, HalfCar, HiirsParams, ModalResponse, OperatingPoint,
    SolverPath, StrutStatistics, Suspension, VehicleParams, C64,
};
use serde::{Deserialize, Serialize};

use crate::evaluate::{
    check_finite, indices_from_integrals, modal_densities, pressure_margin, COMPONENTS,
};
use crate::{Evaluator, Indices, SpectraError};

/// Largest relative change of the strut statistics between two iterations at which the fixed
/// point has converged.
pub const FIXED_POINT_TOLERANCE: f64 = 1e-5;
/// Iterations after which a fixed point that has not converged is an error.
pub const MAX_FIXED_POINT_ITERATIONS: usize = 100;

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
        if !vehicle.is_symmetric() {
            return Err(SpectraError::InvalidParameter {
                name: "vehicle",
                value: f64::NAN,
                expected: "a left/right symmetric car for the equivalent-linear model",
            });
        }
        c.validate()?;
        let linear = HalfCar::new(*vehicle, Suspension::Hiirs(*h))?;
        let (mut stats, _, mut spent) = self.strut_statistics(&linear)?;
        let mut change = f64::INFINITY;
        for iteration in 1..=MAX_FIXED_POINT_ITERATIONS {
            let strut = EquivalentStrut::new(h, c, &stats)?;
            let car = HalfCar::with_equivalent(*vehicle, *h, strut.clone())?;
            let (next, integrals, evaluations) = self.strut_statistics(&car)?;
            spent += evaluations;
            change = relative_change(&stats, &next);
            if change <= FIXED_POINT_TOLERANCE {
                let indices = equivalent_indices(&integrals, spent, &strut, h);
                check_finite(&indices)?;
                return Ok(EquivalentEvaluation {
                    indices,
                    iterations: iteration,
                    statistics: stats,
                    operating_point: *strut.operating_point(),
                });
            }
            stats = relax(&stats, &next, iteration);
        }
        Err(SpectraError::FixedPointNotConverged {
            iterations: MAX_FIXED_POINT_ITERATIONS,
            change,
        })
    }

    /// The strut statistics of `car` on this road, the extended integrals and the model
    /// evaluations spent.
    fn strut_statistics(
        &self,
        car: &HalfCar,
    ) -> Result<(StrutStatistics, [f64; EXTENDED], usize), SpectraError> {
        if car.path() != SolverPath::Symmetric {
            return Err(SpectraError::InvalidParameter {
                name: "vehicle",
                value: f64::NAN,
                expected: "a left/right symmetric car for the equivalent-linear model",
            });
        }
        let mut scale = [0; EXTENDED];
        for (i, s) in scale.iter_mut().enumerate() {
            *s = if i < COMPONENTS {
                crate::evaluate::SCALE_OF[i]
            } else {
                i
            };
        }
        let result = self.grid().integrate(
            self.tolerance(),
            self.max_evaluations(),
            &scale,
            |f, _node| {
                let (sd, sx) = self.road_at(f);
                let omega = 2.0 * PI * f;
                let r = car.modal_response_with(omega, None)?;
                let delivered = match car.equivalent() {
                    Some(e) => e.delivered(omega),
                    None => [C64::new(1.0, 0.0); 2],
                };
                Ok::<_, SpectraError>(extended_densities(&r, f, sd, sx, delivered))
            },
        )?;
        if !result.converged {
            return Err(SpectraError::NotConverged {
                tolerance: self.tolerance(),
                evaluations: result.evaluations,
            });
        }
        let v = result.values;
        let n = COMPONENTS;
        let stats = StrutStatistics::from_modal([v[n], v[n + 1]], [v[n + 2], v[n + 3]]);
        Ok((stats, v, result.evaluations))
    }
}

/// The fourteen densities and the four of the strut statistics at `f`: those of the velocity
/// the rectifier passes on, the strut velocity times the share `delivered` in each mode.
fn extended_densities(
    r: &ModalResponse,
    f: f64,
    sd: f64,
    sx: f64,
    delivered: [C64; 2],
) -> [f64; EXTENDED] {
    let base = modal_densities(r, f, sd, sx);
    let (plus, minus) = ((sd + sx) * 0.5, (sd - sx) * 0.5);
    let [v_b, v_r] = r.strut_velocity;
    let (v_b, v_r) = (v_b * delivered[0], v_r * delivered[1]);
    let (in_phase, anti_phase) = (plus * v_b.norm_sqr(), minus * v_r.norm_sqr());
    let w2 = r.omega * r.omega;
    let mut out = [0.0; EXTENDED];
    out[..COMPONENTS].copy_from_slice(&base);
    out[COMPONENTS..].copy_from_slice(&[in_phase, anti_phase, w2 * in_phase, w2 * anti_phase]);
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
    let power = strut.harvested_power();
    indices.harvested_power = power;
    indices.harvested_power_separate = power;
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

/// The next iterate: the new statistics, damped after the first iterations (an iteration that
/// overshoots alternates about the fixed point; averaging the variances in logarithm halves
/// the step).
fn relax(old: &StrutStatistics, new: &StrutStatistics, iteration: usize) -> StrutStatistics {
    let w = if iteration <= 2 { 1.0 } else { 0.5 };
    let mix = |x: f64, y: f64| (x.ln() * (1.0 - w) + y.ln() * w).exp();
    StrutStatistics {
        velocity_variance: mix(old.velocity_variance, new.velocity_variance),
        acceleration_variance: mix(old.acceleration_variance, new.acceleration_variance),
        correlation: old.correlation * (1.0 - w) + new.correlation * w,
    }
}
