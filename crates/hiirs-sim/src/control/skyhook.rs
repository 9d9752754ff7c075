//! Skyhook (Karnopp, Crosby & Harwood 1974): the strut asked for the force `−c_sky v_b`
//! of a damper between the body and the sky, which a semi-active strut can give only when
//! it dissipates, `F v_c ≥ 0` with `F` resisting compression and `v_c` the compression
//! velocity: the continuous law asks the damping `c = −c_sky v_b / v_c` there, the on–off
//! law the largest damping (its "on" load); elsewhere both open the circuit.

use super::{Controller, Generator, Measurement};

/// How the skyhook law is realised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// The wished damping `−c_sky v_b / v_c`, N·s/m gain `c_sky`, clipped to the limits.
    Continuous(f64),
    /// The "on" load, Ω, wherever the skyhook force dissipates; else the open circuit.
    OnOff(f64),
}

/// The skyhook controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Skyhook {
    /// The law.
    pub mode: Mode,
}

impl Skyhook {
    /// The continuous skyhook of gain `c_sky`, N·s/m.
    pub fn continuous(c_sky: f64) -> Self {
        Skyhook {
            mode: Mode::Continuous(c_sky),
        }
    }

    /// The on–off skyhook, `on_resistance` Ω when on.
    pub fn on_off(on_resistance: f64) -> Self {
        Skyhook {
            mode: Mode::OnOff(on_resistance),
        }
    }

    /// The damping wished at a strut whose body point moves at `v_b` (up positive) and which
    /// compresses at `v_c`, N·s/m (continuous law): `−c_sky v_b/v_c` where `v_b v_c < 0`,
    /// else 0.
    pub fn wished_damping(c_sky: f64, v_b: f64, v_c: f64) -> f64 {
        if v_b * v_c < 0.0 {
            -c_sky * v_b / v_c
        } else {
            0.0
        }
    }
}

impl Controller for Skyhook {
    fn name(&self) -> &'static str {
        match self.mode {
            Mode::Continuous(_) => "skyhook",
            Mode::OnOff(_) => "skyhook-on-off",
        }
    }

    fn command(&mut self, m: &Measurement, generator: &Generator) -> [f64; 2] {
        let (v_b, v_c) = (m.body_velocity, m.strut_velocity);
        match self.mode {
            Mode::Continuous(c_sky) => {
                generator.loads_for([0, 1].map(|j| Skyhook::wished_damping(c_sky, v_b[j], v_c[j])))
            }
            Mode::OnOff(on) => {
                let on_at = [0, 1].map(|j| v_b[j] * v_c[j] < 0.0);
                let load = |on_here: bool| if on_here { on } else { f64::INFINITY };
                if generator.motors == 2 {
                    on_at.map(load)
                } else {
                    // The shared motor is on when either strut asks for it.
                    [load(on_at[0] || on_at[1]); 2]
                }
            }
        }
    }
}
