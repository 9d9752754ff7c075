//! Parameters of the nonlinear model and its integration that the linear model does not
//! have (config section `[simulation]`). See `docs/nonlinear.md` for their meaning.

use serde::{Deserialize, Serialize};

use crate::fluid::FluidParams;
use crate::SimError;

/// Nonlinear-model and integration parameters (config keys `simulation.*`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct NonlinearParams {
    /// Check-valve cracking pressure `p_c`, Pa: no flow below it (default 3e4).
    pub cracking_pressure: f64,
    /// Width `ε` of the check valve's quadratic opening above cracking, Pa: flow
    /// `x²/(2εR_v1)` for `0 < x < ε`, `(x − ε/2)/R_v1` above (`x = Δp − p_c`), so that the
    /// open valve's small-signal resistance is `hiirs.check_valve_resistance` (default 5e3).
    pub valve_transition: f64,
    /// Fluid volume of each of the shared high- and low-pressure manifolds, m³ (default 5e-5).
    pub manifold_volume: f64,
    /// Relative tolerance of the adaptive BDF integrator (diffsol; default 1e-4: the indices
    /// move by less than 1e-4 relative against 1e-5, far inside their seed-to-seed
    /// intervals; see docs/nonlinear.md).
    pub relative_tolerance: f64,
    /// Output (recording) sample rate, Hz (default 512); also the largest step.
    pub output_rate: f64,
    /// Sample rate of the synthesised road profile, Hz (default 1024).
    pub road_rate: f64,
    /// Warm-up before the analysed record on the random road, s (default 6).
    pub warmup: f64,
    /// Length of the analysed random-road record, s (default 60).
    pub duration: f64,
    /// 1: one motor–generator shared by both rectifiers (the HIIRS, default); 0: one motor
    /// circuit per side, as the linear model assumes (docs/model.md §5), for comparison.
    pub shared_motor: f64,
    /// Free (entrained) air per unit fluid volume at atmospheric pressure, `α` (default
    /// 0.005, the default of Simscape's isothermal-liquid domain). 0: the pure liquid of
    /// constant bulk modulus, with no cavitation floor.
    pub air_fraction: f64,
    /// Vapour pressure of the fluid `p_v`, Pa absolute: the floor the chamber pressures
    /// approach when pulled (default 1e3, assumed; see `docs/nonlinear.md`).
    pub vapour_pressure: f64,
    /// Atmospheric pressure `p_atm`, Pa absolute, at which `α` is given; also the threshold
    /// below which a chamber counts as cavitating (default 101325, ISO 2533).
    pub atmospheric_pressure: f64,
    /// Polytropic index `n` of the entrained air (default 1: isothermal bubbles, Simscape's
    /// default).
    pub air_polytropic_index: f64,
}

impl Default for NonlinearParams {
    fn default() -> Self {
        NonlinearParams {
            cracking_pressure: 3e4,
            valve_transition: 5e3,
            manifold_volume: 5e-5,
            relative_tolerance: 1e-4,
            output_rate: 512.0,
            road_rate: 1024.0,
            warmup: 6.0,
            duration: 60.0,
            shared_motor: 1.0,
            air_fraction: 0.005,
            vapour_pressure: 1e3,
            atmospheric_pressure: 101_325.0,
            air_polytropic_index: 1.0,
        }
    }
}

impl NonlinearParams {
    /// The fluid's parameters.
    pub fn fluid(&self) -> FluidParams {
        FluidParams {
            air_fraction: self.air_fraction,
            vapour_pressure: self.vapour_pressure,
            atmospheric_pressure: self.atmospheric_pressure,
            polytropic_index: self.air_polytropic_index,
        }
    }

    /// The circuit parameters the equivalent-linear model shares with this model
    /// (docs/model.md §10).
    pub fn circuit(&self) -> hiirs_model::CircuitParams {
        hiirs_model::CircuitParams {
            cracking_pressure: self.cracking_pressure,
            manifold_volume: self.manifold_volume,
            shared_motor: self.shared_motor >= 0.5,
            air_fraction: self.air_fraction,
            vapour_pressure: self.vapour_pressure,
            atmospheric_pressure: self.atmospheric_pressure,
            air_polytropic_index: self.air_polytropic_index,
        }
    }

    /// Checks every value.
    pub fn validate(&self) -> Result<(), SimError> {
        let check = |name: &'static str, v: f64, ok: bool, expected: &'static str| {
            if v.is_finite() && ok {
                Ok(())
            } else {
                Err(SimError::InvalidParameter {
                    name,
                    value: v,
                    expected,
                })
            }
        };
        check(
            "simulation.cracking_pressure",
            self.cracking_pressure,
            self.cracking_pressure >= 0.0,
            "a finite pressure >= 0 Pa",
        )?;
        check(
            "simulation.valve_transition",
            self.valve_transition,
            self.valve_transition >= 0.0,
            "a finite pressure >= 0 Pa",
        )?;
        check(
            "simulation.manifold_volume",
            self.manifold_volume,
            self.manifold_volume > 0.0,
            "a finite volume > 0 m³",
        )?;
        check(
            "simulation.relative_tolerance",
            self.relative_tolerance,
            self.relative_tolerance >= 1e-10 && self.relative_tolerance <= 1e-1,
            "a tolerance in [1e-10, 0.1]",
        )?;
        check(
            "simulation.output_rate",
            self.output_rate,
            self.output_rate >= 2.0,
            "a finite rate >= 2 Hz",
        )?;
        check(
            "simulation.road_rate",
            self.road_rate,
            self.road_rate >= 2.0,
            "a finite rate >= 2 Hz",
        )?;
        check(
            "simulation.warmup",
            self.warmup,
            self.warmup >= 0.0,
            "a finite time >= 0 s",
        )?;
        check(
            "simulation.duration",
            self.duration,
            self.duration > 0.0,
            "a finite duration > 0 s",
        )?;
        check(
            "simulation.shared_motor",
            self.shared_motor,
            self.shared_motor == 0.0 || self.shared_motor == 1.0,
            "0 (one motor per side) or 1 (one shared motor)",
        )?;
        check(
            "simulation.air_fraction",
            self.air_fraction,
            (0.0..0.5).contains(&self.air_fraction),
            "a volume fraction in [0, 0.5)",
        )?;
        check(
            "simulation.vapour_pressure",
            self.vapour_pressure,
            self.vapour_pressure >= 0.0,
            "a finite absolute pressure >= 0 Pa",
        )?;
        check(
            "simulation.atmospheric_pressure",
            self.atmospheric_pressure,
            self.atmospheric_pressure > self.vapour_pressure,
            "a finite absolute pressure above simulation.vapour_pressure, Pa",
        )?;
        check(
            "simulation.air_polytropic_index",
            self.air_polytropic_index,
            (1.0..=1.67).contains(&self.air_polytropic_index),
            "a polytropic index in [1, 1.67]",
        )?;
        Ok(())
    }
}
