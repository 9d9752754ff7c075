//! The generator's load as an input of the model (`crate::control`): how many motors carry
//! one, and setting it between two integrations (the load is a parameter of the right-hand
//! side, held constant over each integration).

use super::System;
use crate::SimError;

impl System {
    /// Number of motor–generators, each with its own load: 1 with the shared motor, 2 with
    /// `simulation.shared_motor = 0`, 0 without the HIIRS.
    pub fn motors(&self) -> usize {
        self.hyd.map_or(0, |h| h.circuits)
    }

    /// Sets motor `motor`'s generator load to `resistance`, Ω, in `[0, ∞]`: 0 is the short
    /// circuit (the largest damping, nothing harvested), `f64::INFINITY` the open circuit
    /// (no current: the residual hydraulic damping only).
    pub fn set_generator_load(&mut self, motor: usize, resistance: f64) -> Result<(), SimError> {
        if motor >= self.motors() {
            return Err(SimError::InvalidParameter {
                name: "motor",
                value: motor as f64,
                expected: "a motor of the HIIRS (0, or 0 and 1 with one motor per side)",
            });
        }
        if resistance.is_nan() || resistance < 0.0 {
            return Err(SimError::InvalidParameter {
                name: "load resistance",
                value: resistance,
                expected: "a load resistance in [0, ∞] Ω",
            });
        }
        if let Some(h) = &mut self.hyd {
            h.set_load(motor, resistance);
        }
        Ok(())
    }
}
