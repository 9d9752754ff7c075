//! Sobol' variance-based sensitivity indices with Saltelli sampling.
//!
//! References:
//! * I. M. Sobol' (1993/2001), "Global sensitivity indices for nonlinear mathematical models
//!   and their Monte Carlo estimates", *Mathematics and Computers in Simulation* 55, 271–280.
//! * A. Saltelli (2002), "Making best use of model evaluations to compute sensitivity
//!   indices", *Computer Physics Communications* 145, 280–297 — the `A`, `B`, `AB_i` design.
//! * A. Saltelli, P. Annoni, I. Azzini, F. Campolongo, M. Ratto, S. Tarantola (2010),
//!   "Variance based sensitivity analysis of model output. Design and estimator for the total
//!   sensitivity index", *Computer Physics Communications* 181, 259–270 — the first-order
//!   estimator used here, and (their Table 2, after M. J. W. Jansen 1999) the total-order one.
//! * B. Burley (2020), "Practical Hash-based Owen Scrambling", *JCGT* 9(4) — the scrambled
//!   Sobol' sequence (crate `sobol_burley`).
//!
//! # Design
//! Two independent `N × d` matrices `A` and `B` are the first and last `d` dimensions of an
//! Owen-scrambled Sobol' sequence in `2d` dimensions (seeded; for `2d > 256` the dimensions are
//! padded by re-seeding every 256 dimensions). `AB_i` is `A` with column `i` taken from `B`.
//! The sample holds `N (d + 2)` points, grouped per base row as in SALib:
//! `A_n, AB_1_n, …, AB_d_n, B_n` for `n = 0 … N−1`. `N` must lie in `2 ..= 65536`; powers of
//! two keep the balance properties of the Sobol' net. The sequence has 24-bit resolution
//! (values `k·2^-24 + 2^-25`, inside the open unit interval). Groups of the parameter space are
//! ignored: indices are per parameter.
//!
//! # Estimators (as SALib's `sobol.analyze` without second order)
//! With outputs centred by their overall mean and `V = Var([f(A); f(B)])` (divisor `2N`):
//! * first order (Saltelli 2010): `S1_i = mean(f(B) (f(AB_i) − f(A))) / V`;
//! * total order (Jansen): `ST_i = mean((f(A) − f(AB_i))²) / (2V)`.
//!
//! Confidence half-widths come from bootstrap resampling of the `N` base rows (see
//! [`BootstrapOptions`]). An output with zero variance gets all indices 0.

use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::stats::{sample_std, validate_outputs};
use crate::{BootstrapOptions, ParameterSpace, SensitivityError};

/// Largest base sample count `N` (the length limit of `sobol_burley`).
pub const MAX_BASE_SAMPLES: usize = 1 << 16;

/// Settings of the Saltelli sampling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SobolOptions {
    /// Base sample count `N` (rows of `A` and `B`), in `2 ..= 65536`, ideally a power of two.
    pub base_samples: usize,
    /// Seed of the Owen scrambling.
    pub seed: u64,
}

impl SobolOptions {
    /// `base_samples` base rows with the given seed.
    pub fn new(base_samples: usize, seed: u64) -> Self {
        Self { base_samples, seed }
    }

    fn validate(&self) -> Result<(), SensitivityError> {
        if !(2..=MAX_BASE_SAMPLES).contains(&self.base_samples) {
            return Err(SensitivityError::InvalidSetting {
                setting: "base_samples",
                reason: format!(
                    "must lie in 2..={MAX_BASE_SAMPLES}, got {}",
                    self.base_samples
                ),
            });
        }
        Ok(())
    }
}

/// A Saltelli design: `N (d + 2)` points (see the module documentation for the order).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SobolSample {
    /// The parameter space sampled.
    pub space: ParameterSpace,
    /// The sampling settings.
    pub options: SobolOptions,
    /// The points in physical units (give these to the model).
    pub points: Vec<Vec<f64>>,
}

impl SobolSample {
    /// Points in physical units, in evaluation order.
    pub fn points(&self) -> &[Vec<f64>] {
        &self.points
    }

    /// Points per base row: `d + 2`.
    pub fn block_len(&self) -> usize {
        self.space.dimension() + 2
    }
}

/// Draws a Saltelli design on a scrambled Sobol' sequence.
pub fn sample(
    space: &ParameterSpace,
    options: &SobolOptions,
) -> Result<SobolSample, SensitivityError> {
    options.validate()?;
    let d = space.dimension();
    let seed = ChaCha8Rng::seed_from_u64(options.seed).next_u32();
    let dims = sobol_burley::NUM_DIMENSIONS as usize;
    let unit = |row: usize, dimension: usize| -> f64 {
        let block_seed = seed.wrapping_add((dimension / dims) as u32 * 0x9E37_79B9);
        f64::from(sobol_burley::sample(
            row as u32,
            (dimension % dims) as u32,
            block_seed,
        )) + 0.5f64.powi(25)
    };
    let blocks: Vec<Vec<Vec<f64>>> = (0..options.base_samples)
        .into_par_iter()
        .map(|row| {
            let a: Vec<f64> = (0..d).map(|j| unit(row, j)).collect();
            let b: Vec<f64> = (0..d).map(|j| unit(row, d + j)).collect();
            let mut block = Vec::with_capacity(d + 2);
            block.push(space.to_physical_unchecked(&a));
            for i in 0..d {
                let mut ab = a.clone();
                ab[i] = b[i];
                block.push(space.to_physical_unchecked(&ab));
            }
            block.push(space.to_physical_unchecked(&b));
            block
        })
        .collect();
    Ok(SobolSample {
        space: space.clone(),
        options: *options,
        points: blocks.into_iter().flatten().collect(),
    })
}

/// Sobol' indices of one model output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SobolIndices {
    /// Index of the output in the model's result vector.
    pub output: usize,
    /// Parameter names.
    pub names: Vec<String>,
    /// Estimated output variance `Var([f(A); f(B)])`.
    pub variance: f64,
    /// First-order indices `S1_i`.
    pub first_order: Vec<f64>,
    /// Bootstrap confidence half-widths of `first_order`.
    pub first_order_conf: Vec<f64>,
    /// Total-order indices `ST_i`.
    pub total_order: Vec<f64>,
    /// Bootstrap confidence half-widths of `total_order`.
    pub total_order_conf: Vec<f64>,
}

/// Result of [`analyze`]: indices for every model output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SobolAnalysis {
    /// Parameter names.
    pub names: Vec<String>,
    /// Confidence level of the `*_conf` half-widths.
    pub confidence_level: f64,
    /// Indices per output, in output order.
    pub outputs: Vec<SobolIndices>,
}

/// Centred outputs of one model output, split into the design's matrices.
struct Columns {
    a: Vec<f64>,
    b: Vec<f64>,
    ab: Vec<Vec<f64>>,
}

/// Estimates `(variance, S1, ST)` with row weights: `weights[r]` is how many times base row
/// `r` is counted (all 1 for the point estimate, bootstrap multiplicities otherwise). Sums run
/// over the rows in order, so the result does not depend on the thread count.
fn estimate(columns: &Columns, weights: &[f64]) -> (f64, Vec<f64>, Vec<f64>) {
    let n: f64 = weights.iter().sum();
    let mean = weights
        .iter()
        .zip(columns.a.iter().zip(&columns.b))
        .map(|(w, (a, b))| w * (a + b))
        .sum::<f64>()
        / (2.0 * n);
    let variance = weights
        .iter()
        .zip(columns.a.iter().zip(&columns.b))
        .map(|(w, (a, b))| w * ((a - mean).powi(2) + (b - mean).powi(2)))
        .sum::<f64>()
        / (2.0 * n);
    let d = columns.ab.len();
    if variance <= 0.0 {
        return (0.0, vec![0.0; d], vec![0.0; d]);
    }
    let mut first = Vec::with_capacity(d);
    let mut total = Vec::with_capacity(d);
    for ab in &columns.ab {
        let (s1, st) = weighted_sums(weights, &columns.a, &columns.b, ab);
        first.push(s1 / n / variance);
        total.push(0.5 * st / n / variance);
    }
    (variance, first, total)
}

/// `(Σ w b (x − a), Σ w (a − x)²)`, accumulated in 4 lanes (in a fixed order) so that the
/// compiler can vectorise the loop.
fn weighted_sums(weights: &[f64], a: &[f64], b: &[f64], x: &[f64]) -> (f64, f64) {
    const LANES: usize = 4;
    let (mut s1, mut st) = ([0.0; LANES], [0.0; LANES]);
    let chunks = weights.len() / LANES * LANES;
    for start in (0..chunks).step_by(LANES) {
        let w = &weights[start..start + LANES];
        let a = &a[start..start + LANES];
        let b = &b[start..start + LANES];
        let x = &x[start..start + LANES];
        for lane in 0..LANES {
            let change = x[lane] - a[lane];
            s1[lane] += w[lane] * b[lane] * change;
            st[lane] += w[lane] * change * change;
        }
    }
    let (mut s1_sum, mut st_sum) = (
        (s1[0] + s1[1]) + (s1[2] + s1[3]),
        (st[0] + st[1]) + (st[2] + st[3]),
    );
    for r in chunks..weights.len() {
        let change = x[r] - a[r];
        s1_sum += weights[r] * b[r] * change;
        st_sum += weights[r] * change * change;
    }
    (s1_sum, st_sum)
}

/// Computes first- and total-order indices with bootstrap confidence half-widths from the
/// outputs of the sample's points (`outputs[i]` = model result at `sample.points[i]`).
pub fn analyze(
    sample: &SobolSample,
    outputs: &[Vec<f64>],
    bootstrap: &BootstrapOptions,
) -> Result<SobolAnalysis, SensitivityError> {
    bootstrap.validate()?;
    sample.options.validate()?;
    let n = sample.options.base_samples;
    let d = sample.space.dimension();
    let block = d + 2;
    if sample.points.len() != n * block {
        return Err(SensitivityError::InvalidSample {
            reason: format!(
                "{} points, expected base_samples × (d + 2) = {}",
                sample.points.len(),
                n * block
            ),
        });
    }
    let output_count = validate_outputs(outputs, n * block)?;
    let columns: Vec<Columns> = (0..output_count)
        .map(|o| {
            let mean = outputs.iter().map(|y| y[o]).sum::<f64>() / outputs.len() as f64;
            let value = |row: usize, offset: usize| outputs[row * block + offset][o] - mean;
            Columns {
                a: (0..n).map(|r| value(r, 0)).collect(),
                b: (0..n).map(|r| value(r, d + 1)).collect(),
                ab: (0..d)
                    .map(|i| (0..n).map(|r| value(r, i + 1)).collect())
                    .collect(),
            }
        })
        .collect();
    let unit_weights = vec![1.0; n];
    // boot[b][o] = (S1, ST)
    let boot: Vec<Vec<(Vec<f64>, Vec<f64>)>> = (0..bootstrap.resamples)
        .into_par_iter()
        .map(|b| {
            let mut rng = bootstrap.rng(b);
            let mut weights = vec![0.0; n];
            for _ in 0..n {
                weights[rng.random_range(0..n)] += 1.0;
            }
            columns
                .iter()
                .map(|c| {
                    let (_, first, total) = estimate(c, &weights);
                    (first, total)
                })
                .collect()
        })
        .collect();
    let z = bootstrap.z();
    let names = sample.space.names();
    let results = columns
        .iter()
        .enumerate()
        .map(|(o, c)| {
            let (variance, first_order, total_order) = estimate(c, &unit_weights);
            let conf = |total: bool, i: usize| -> f64 {
                let values: Vec<f64> = boot
                    .iter()
                    .map(|per_output| {
                        let (first, total_order) = &per_output[o];
                        if total {
                            total_order[i]
                        } else {
                            first[i]
                        }
                    })
                    .collect();
                z * sample_std(&values)
            };
            let first_order_conf = (0..d).map(|i| conf(false, i)).collect();
            let total_order_conf = (0..d).map(|i| conf(true, i)).collect();
            SobolIndices {
                output: o,
                names: names.clone(),
                variance,
                first_order,
                first_order_conf,
                total_order,
                total_order_conf,
            }
        })
        .collect();
    Ok(SobolAnalysis {
        names,
        confidence_level: bootstrap.confidence_level,
        outputs: results,
    })
}
