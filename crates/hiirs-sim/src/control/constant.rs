//! The constant load: the passive HIIRS with `hiirs.external_resistance`, the reference
//! every other controller is measured against.

use super::{Controller, Generator, Measurement};

/// The load held at `hiirs.external_resistance`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Constant;

impl Controller for Constant {
    fn name(&self) -> &'static str {
        "constant"
    }

    fn command(&mut self, _measurement: &Measurement, generator: &Generator) -> [f64; 2] {
        [generator.external_resistance; 2]
    }

    fn fixed_load(&self, generator: &Generator) -> Option<[f64; 2]> {
        Some([generator.external_resistance; 2])
    }
}
