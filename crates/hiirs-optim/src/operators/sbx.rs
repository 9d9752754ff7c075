use crate::{Bounds, OptimError, OptimRng};
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Simulated binary crossover (SBX; Deb & Agrawal 1995, "Simulated binary crossover for
/// continuous search space", Complex Systems 9), in the bounded form of Deb's NSGA-II C code
/// (revision 1.1.6) and pymoo: the spread factor's distribution is truncated so that children
/// stay inside the bounds.
///
/// Per pair, crossover happens with probability `probability`; then each variable is crossed
/// with probability `variable_probability` (0.5 in Deb's code) when the parents differ by more
/// than 1e-14, and the two children's values are swapped with probability 0.5.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulatedBinaryCrossover {
    /// Probability that a pair of parents is crossed at all (`p_c`, 0.9 in Deb et al. 2002).
    pub probability: f64,
    /// Distribution index `eta_c` (20 in Deb et al. 2002): larger keeps children nearer.
    pub distribution_index: f64,
    /// Probability that each variable is crossed (0.5).
    pub variable_probability: f64,
}

impl Default for SimulatedBinaryCrossover {
    fn default() -> Self {
        Self {
            probability: 0.9,
            distribution_index: 20.0,
            variable_probability: 0.5,
        }
    }
}

const EPS: f64 = 1.0e-14;

impl SimulatedBinaryCrossover {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), OptimError> {
        check_probability("crossover.probability", self.probability)?;
        check_probability("crossover.variable_probability", self.variable_probability)?;
        if !(self.distribution_index >= 0.0 && self.distribution_index.is_finite()) {
            return Err(OptimError::InvalidParameter {
                name: "crossover.distribution_index",
                reason: format!("must be finite and >= 0, got {}", self.distribution_index),
            });
        }
        Ok(())
    }

    /// Crosses two parents and returns two children inside `bounds`.
    pub fn cross(
        &self,
        parent1: &[f64],
        parent2: &[f64],
        bounds: &Bounds,
        rng: &mut OptimRng,
    ) -> (Vec<f64>, Vec<f64>) {
        let mut c1 = parent1.to_vec();
        let mut c2 = parent2.to_vec();
        if rng.random::<f64>() > self.probability {
            return (c1, c2);
        }
        let eta = self.distribution_index;
        for i in 0..parent1.len() {
            if rng.random::<f64>() > self.variable_probability {
                continue;
            }
            let (p1, p2) = (parent1[i], parent2[i]);
            if (p1 - p2).abs() <= EPS {
                continue;
            }
            let (yl, yu) = (bounds.lower()[i], bounds.upper()[i]);
            let (y1, y2) = if p1 < p2 { (p1, p2) } else { (p2, p1) };
            let rand: f64 = rng.random();
            let spread = y2 - y1;
            let betaq = |beta: f64| -> f64 {
                let alpha = 2.0 - beta.powf(-(eta + 1.0));
                if rand <= 1.0 / alpha {
                    (rand * alpha).powf(1.0 / (eta + 1.0))
                } else {
                    (1.0 / (2.0 - rand * alpha)).powf(1.0 / (eta + 1.0))
                }
            };
            let b1 = betaq(1.0 + 2.0 * (y1 - yl) / spread);
            let v1 = (0.5 * ((y1 + y2) - b1 * spread)).clamp(yl, yu);
            let b2 = betaq(1.0 + 2.0 * (yu - y2) / spread);
            let v2 = (0.5 * ((y1 + y2) + b2 * spread)).clamp(yl, yu);
            if rng.random::<f64>() <= 0.5 {
                c1[i] = v2;
                c2[i] = v1;
            } else {
                c1[i] = v1;
                c2[i] = v2;
            }
        }
        (c1, c2)
    }
}

pub(crate) fn check_probability(name: &'static str, p: f64) -> Result<(), OptimError> {
    if (0.0..=1.0).contains(&p) {
        Ok(())
    } else {
        Err(OptimError::InvalidParameter {
            name,
            reason: format!("must be a probability in [0, 1], got {p}"),
        })
    }
}
