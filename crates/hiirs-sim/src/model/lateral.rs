//! The lateral acceleration `a_y(t)` on the roll plane (docs/model.md §11): the sprung mass's
//! inertial roll moment about the roll axis, gravity once the body has rolled, and the part
//! of the lateral load transfer the links carry straight to the ground through the roll axis.
//!
//! Sign convention (docs/model.md §11): `a_y > 0` accelerates the car towards the right, the
//! left side is the outside of the turn and the body rolls towards it, `θ > 0`.

use hiirs_model::{CorneringParams, VehicleParams, STANDARD_GRAVITY};

/// How the lateral acceleration goes in time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LateralAcceleration {
    /// The step steer of `step` (a raised-cosine rise to its steady value, then held)
    /// beginning at `start`, s.
    Step {
        /// The step's level, rise time and record.
        step: CorneringParams,
        /// Time the step begins, s.
        start: f64,
    },
    /// A constant lateral acceleration, m/s² (set from outside, as a co-simulation's input).
    Held(f64),
}

/// The lateral acceleration acting on one car: its time course and the car's arms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralLoad {
    /// The time course of `a_y`.
    pub acceleration: LateralAcceleration,
    /// `M h`, kg·m: the roll moment per unit lateral acceleration.
    moment_arm: f64,
    /// `M g h`, N·m/rad: gravity's roll moment per unit roll (a negative roll stiffness).
    gravity_stiffness: f64,
    /// `M h_rc / (b_l + b_r)`, kg: the geometric load transfer per unit lateral acceleration.
    geometric_arm: f64,
}

impl LateralLoad {
    /// The lateral load of `vehicle` under `acceleration` (docs/model.md §11).
    pub fn new(vehicle: &VehicleParams, acceleration: LateralAcceleration) -> Self {
        let m = vehicle.sprung_mass;
        let h = vehicle.cg_height_above_roll_axis;
        let track = vehicle.left.strut_distance + vehicle.right.strut_distance;
        LateralLoad {
            acceleration,
            moment_arm: m * h,
            gravity_stiffness: m * STANDARD_GRAVITY * h,
            geometric_arm: m * vehicle.roll_centre_height / track,
        }
    }

    /// The lateral acceleration at `t`, m/s².
    pub fn at(&self, t: f64) -> f64 {
        match self.acceleration {
            LateralAcceleration::Step { step, start } => step.acceleration_at(t - start),
            LateralAcceleration::Held(a) => a,
        }
    }

    /// The roll moment on the body at lateral acceleration `a_y` and roll `θ`, N·m: the
    /// inertial `M h a_y` and gravity's `M g h sin θ` (docs/model.md §11).
    pub fn roll_moment(&self, a_y: f64, roll: f64) -> f64 {
        self.moment_arm * a_y + self.gravity_stiffness * roll.sin()
    }

    /// The power the lateral force puts into the roll, `M h a_y θ̇`, W (gravity's share is
    /// stored, [`Self::potential_energy`]).
    pub fn input_power(&self, a_y: f64, roll_rate: f64) -> f64 {
        self.moment_arm * a_y * roll_rate
    }

    /// Gravity's potential energy of the rolled body relative to upright,
    /// `M g h (cos θ − 1)`, J: its derivative is minus gravity's roll moment.
    pub fn potential_energy(&self, roll: f64) -> f64 {
        self.gravity_stiffness * (roll.cos() - 1.0)
    }

    /// The geometric load transfer through the roll axis, `M a_y h_rc / (b_l + b_r)`, N: added
    /// to the outside (left) tire's load and taken from the inside (right) one.
    pub fn geometric_transfer(&self, a_y: f64) -> f64 {
        self.geometric_arm * a_y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gravity's moment is minus the potential's derivative (so the energy balance holds),
    /// and the arms are the hand values of the default car.
    #[test]
    fn gravity_is_conservative_and_the_arms_are_the_cars() {
        let v = VehicleParams::default();
        let l = LateralLoad::new(&v, LateralAcceleration::Held(4.0));
        for roll in [-0.1, 0.02, 0.3] {
            let d = 1e-6;
            let slope = (l.potential_energy(roll + d) - l.potential_energy(roll - d)) / (2.0 * d);
            assert!((l.roll_moment(0.0, roll) + slope).abs() < 1e-4, "{roll}");
        }
        assert!((l.roll_moment(1.0, 0.0) - 1400.0 * 0.45).abs() < 1e-9);
        assert!((l.geometric_transfer(1.0) - 1400.0 * 0.1 / 1.65).abs() < 1e-9);
        assert_eq!(l.at(123.0), 4.0);
    }
}
