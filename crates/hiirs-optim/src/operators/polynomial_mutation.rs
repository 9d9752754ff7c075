use super::sbx::check_probability;
use crate::{Bounds, OptimError, OptimRng};
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Polynomial mutation (Deb & Goyal 1996, "A combined genetic adaptive search (GeneAS) for
/// engineering design", Computer Science and Informatics 26), bounded form from Deb's NSGA-II
/// C code (revision 1.1.6) and pymoo: the perturbation distribution is scaled so that the
/// mutated value stays inside the bounds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PolynomialMutation {
    /// Distribution index `eta_m` (20 in Deb et al. 2002): larger keeps mutants nearer.
    pub distribution_index: f64,
    /// Probability that each variable mutates; `None` means `1 / n_variables` (Deb et al. 2002).
    pub variable_probability: Option<f64>,
}

impl Default for PolynomialMutation {
    fn default() -> Self {
        Self {
            distribution_index: 20.0,
            variable_probability: None,
        }
    }
}

impl PolynomialMutation {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), OptimError> {
        if let Some(p) = self.variable_probability {
            check_probability("mutation.variable_probability", p)?;
        }
        if !(self.distribution_index >= 0.0 && self.distribution_index.is_finite()) {
            return Err(OptimError::InvalidParameter {
                name: "mutation.distribution_index",
                reason: format!("must be finite and >= 0, got {}", self.distribution_index),
            });
        }
        Ok(())
    }

    /// Mutates `x` in place, keeping it inside `bounds`.
    pub fn mutate(&self, x: &mut [f64], bounds: &Bounds, rng: &mut OptimRng) {
        let n = x.len();
        let pm = self.variable_probability.unwrap_or(1.0 / n as f64);
        let eta = self.distribution_index;
        let mut_pow = 1.0 / (eta + 1.0);
        for (i, xi) in x.iter_mut().enumerate() {
            if rng.random::<f64>() > pm {
                continue;
            }
            let (yl, yu) = (bounds.lower()[i], bounds.upper()[i]);
            let range = yu - yl;
            if range <= 0.0 {
                continue;
            }
            let y = *xi;
            let delta1 = (y - yl) / range;
            let delta2 = (yu - y) / range;
            let rnd: f64 = rng.random();
            let deltaq = if rnd <= 0.5 {
                let xy = 1.0 - delta1;
                let val = 2.0 * rnd + (1.0 - 2.0 * rnd) * xy.powf(eta + 1.0);
                val.powf(mut_pow) - 1.0
            } else {
                let xy = 1.0 - delta2;
                let val = 2.0 * (1.0 - rnd) + 2.0 * (rnd - 0.5) * xy.powf(eta + 1.0);
                1.0 - val.powf(mut_pow)
            };
            *xi = (y + deltaq * range).clamp(yl, yu);
        }
    }
}
