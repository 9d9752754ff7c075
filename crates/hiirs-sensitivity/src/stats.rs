//! Small statistics helpers shared by the methods: bootstrap settings, the normal quantile,
//! the sample standard deviation and output validation.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::SensitivityError;

/// Settings of the bootstrap confidence intervals.
///
/// As in SALib, a confidence interval is reported as its half-width
/// `z_{(1+c)/2} · std(bootstrap estimates)` (normal approximation of the bootstrap
/// distribution), where `c` is [`BootstrapOptions::confidence_level`].
///
/// Resample `b` draws from `ChaCha8Rng::seed_from_u64(seed)` switched to stream `b`, so the
/// result does not depend on how resamples are spread over threads.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BootstrapOptions {
    /// Number of bootstrap resamples (at least 2).
    pub resamples: usize,
    /// Confidence level of the interval, in `(0, 1)` (e.g. 0.95).
    pub confidence_level: f64,
    /// Seed of the resampling.
    pub seed: u64,
}

impl Default for BootstrapOptions {
    /// 1000 resamples, 95 % confidence, seed 0.
    fn default() -> Self {
        Self {
            resamples: 1000,
            confidence_level: 0.95,
            seed: 0,
        }
    }
}

impl BootstrapOptions {
    /// 1000 resamples at 95 % confidence with the given seed.
    pub fn with_seed(seed: u64) -> Self {
        Self {
            seed,
            ..Self::default()
        }
    }

    pub(crate) fn validate(&self) -> Result<(), SensitivityError> {
        if self.resamples < 2 {
            return Err(SensitivityError::InvalidSetting {
                setting: "resamples",
                reason: format!(
                    "need at least 2 bootstrap resamples, got {}",
                    self.resamples
                ),
            });
        }
        if !(self.confidence_level > 0.0 && self.confidence_level < 1.0) {
            return Err(SensitivityError::InvalidSetting {
                setting: "confidence_level",
                reason: format!("must lie in (0, 1), got {}", self.confidence_level),
            });
        }
        Ok(())
    }

    /// The normal quantile `z_{(1+c)/2}` multiplying the bootstrap standard deviation.
    pub(crate) fn z(&self) -> f64 {
        normal_quantile(0.5 + self.confidence_level / 2.0)
    }

    /// The random number generator of resample `resample`.
    pub(crate) fn rng(&self, resample: usize) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(resample as u64);
        rng
    }
}

/// Quantile of the standard normal distribution (Acklam's rational approximation,
/// relative error below 1.2e-9), for `p` in `(0, 1)`.
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const P_LOW: f64 = 0.02425;
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p <= 0.0 {
        f64::NEG_INFINITY
    } else if p >= 1.0 {
        f64::INFINITY
    } else if p < P_LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p <= 1.0 - P_LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    }
}

/// Sample standard deviation (divisor `n - 1`); 0 for fewer than two values.
pub(crate) fn sample_std(values: &[f64]) -> f64 {
    let n = values.len();
    if n < 2 {
        return 0.0;
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    let sum_sq: f64 = values.iter().map(|v| (v - mean) * (v - mean)).sum();
    (sum_sq / (n - 1) as f64).sqrt()
}

/// Checks model outputs: one row per sample point, all rows of the same non-zero length,
/// all values finite. Returns the number of outputs per point.
pub fn validate_outputs(
    outputs: &[Vec<f64>],
    expected_points: usize,
) -> Result<usize, SensitivityError> {
    if outputs.len() != expected_points {
        return Err(SensitivityError::SampleCountMismatch {
            expected: expected_points,
            got: outputs.len(),
        });
    }
    let Some(first) = outputs.first() else {
        return Ok(0);
    };
    let count = first.len();
    for (index, row) in outputs.iter().enumerate() {
        if row.is_empty() {
            return Err(SensitivityError::NoOutputs { index });
        }
        if row.len() != count {
            return Err(SensitivityError::OutputLengthMismatch {
                index,
                expected: count,
                got: row.len(),
            });
        }
        check_finite(index, row)?;
    }
    Ok(count)
}

pub(crate) fn check_finite(index: usize, row: &[f64]) -> Result<(), SensitivityError> {
    match row.iter().position(|v| !v.is_finite()) {
        Some(output) => Err(SensitivityError::NonFiniteOutput {
            index,
            output,
            value: row[output],
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_quantile_matches_tables() {
        assert!((normal_quantile(0.975) - 1.959_963_984_540_054).abs() < 1e-8);
        assert!((normal_quantile(0.5)).abs() < 1e-12);
        assert!((normal_quantile(0.995) - 2.575_829_303_548_901).abs() < 1e-8);
        assert!((normal_quantile(0.01) + 2.326_347_874_040_841).abs() < 1e-8);
    }

    #[test]
    fn sample_std_uses_n_minus_one() {
        assert!((sample_std(&[1.0, 2.0, 3.0, 4.0]) - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
    }
}
