//! Groundhook (Valášek et al. 1997): the strut asked for the force `−c_gnd v_w` on the
//! wheel of a damper between the wheel and the ground, for the tire's load. The strut
//! pushes the wheel down by its force `F` (resisting compression), so the wish is
//! `F = c_gnd v_w`, which dissipates where `v_w v_c > 0`: there the damping
//! `c = c_gnd v_w / v_c`, clipped to the limits; elsewhere the open circuit.

use super::{Controller, Generator, Measurement};

/// The continuous groundhook controller of gain `c_gnd`, N·s/m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Groundhook {
    /// The gain `c_gnd`, N·s/m.
    pub damping: f64,
}

impl Groundhook {
    /// The groundhook of gain `c_gnd`, N·s/m.
    pub fn new(c_gnd: f64) -> Self {
        Groundhook { damping: c_gnd }
    }

    /// The damping wished at a strut whose wheel moves at `v_w` (up positive) and which
    /// compresses at `v_c`, N·s/m: `c_gnd v_w / v_c` where `v_w v_c > 0`, else 0.
    pub fn wished_damping(c_gnd: f64, v_w: f64, v_c: f64) -> f64 {
        if v_w * v_c > 0.0 {
            c_gnd * v_w / v_c
        } else {
            0.0
        }
    }
}

impl Controller for Groundhook {
    fn name(&self) -> &'static str {
        "groundhook"
    }

    fn command(&mut self, m: &Measurement, generator: &Generator) -> [f64; 2] {
        let (v_w, v_c) = (m.wheel_velocity, m.strut_velocity);
        generator
            .loads_for([0, 1].map(|j| Groundhook::wished_damping(self.damping, v_w[j], v_c[j])))
    }
}
