//! Morris elementary-effects screening.
//!
//! References:
//! * M. D. Morris (1991), "Factorial sampling plans for preliminary computational
//!   experiments", *Technometrics* 33(2), 161–174 — trajectories on a `p`-level grid and
//!   elementary effects.
//! * F. Campolongo, J. Cariboni, A. Saltelli (2007), "An effective screening design for
//!   sensitivity analysis of large models", *Environmental Modelling & Software* 22,
//!   1509–1518 — μ*, groups of factors and the selection of well-spread trajectories.
//! * A. Saltelli et al. (2008), *Global Sensitivity Analysis: The Primer*, Wiley, ch. 3.
//! * M. V. Ruano, J. Ribes, A. Seco, J. Ferrer (2012), "An improved sampling strategy based
//!   on trajectory design for application of the Morris method to systems with many input
//!   factors", *Environmental Modelling & Software* 37, 103–109 — the local (non brute-force)
//!   trajectory optimisation also offered by SALib.
//!
//! # Design
//! Work is done in the unit hypercube on the grid `{0, 1/(p-1), …, 1}` with the step
//! `Δ = p / (2(p-1))` (`p` even, so `Δ` is `p/2` grid steps). A trajectory starts from a random
//! base point whose coordinates are grid levels in `[0, 1-Δ]` and moves one *factor* at a time
//! (a factor is a group of parameters, or a single ungrouped parameter), in a random order, by
//! `+Δ` or `-Δ` (the direction is drawn once per factor, so all members of a group move the same
//! way). With `G` factors a trajectory has `G + 1` points; `r` trajectories give `r (G + 1)`
//! model evaluations. (SALib instead draws one direction per parameter inside a group; with one
//! direction per group, `μ` of a group is the effect of raising all its members together.)
//!
//! # Trajectory optimisation
//! With [`MorrisOptions::optimisation_pool`] `= Some(M)`, `M` trajectories are generated and `r`
//! of them are kept so as to maximise Campolongo's spread `sqrt(Σ_{l<m} d_lm²)`, where
//! `d_lm = Σ_i Σ_j ‖X_i^(l) − X_j^(m)‖` sums the Euclidean distances between all points of the
//! two trajectories. The exact choice (`M choose r` subsets) is infeasible for realistic `M`, so,
//! like SALib's "local optimisation", a heuristic is used: greedy forward selection starting from
//! the most distant pair (each step adds the trajectory with the largest sum of squared
//! distances to those already chosen), followed by best-improvement exchanges of one chosen
//! trajectory against one unchosen until no exchange increases the spread (at most 100 passes).
//! The cost is `O(M² (G+1)² k)` for the distance matrix; `M` is limited to 5000.
//!
//! # Analysis
//! The elementary effect of factor `g` on a step of a trajectory is
//! `EE = s · (y(after) − y(before)) / Δ`, with `s = ±1` the direction of the move; effects are
//! in unit-cube units, so for `f = a·x` on `[lo, hi]`, `EE = a (hi − lo)` exactly. Per factor and
//! per output the analysis reports `μ` (mean EE), `μ*` (mean |EE|), `σ` (sample standard
//! deviation of EE, divisor `r − 1`) and a bootstrap confidence half-width of `μ*` obtained by
//! resampling trajectories with replacement (see [`BootstrapOptions`]).

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::space::Factor;
use crate::stats::{sample_std, validate_outputs};
use crate::{BootstrapOptions, ParameterSpace, SensitivityError};

/// Largest accepted trajectory pool for the optimisation.
pub const MAX_OPTIMISATION_POOL: usize = 5000;

/// Settings of the Morris sampling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct MorrisOptions {
    /// Number of trajectories `r` (at least 2).
    pub trajectories: usize,
    /// Number of grid levels `p` (even, at least 2; 4 is customary).
    pub num_levels: usize,
    /// If `Some(M)`, draw `M ≥ r` trajectories and keep the `r` most spread (Campolongo 2007).
    pub optimisation_pool: Option<usize>,
    /// Seed of every random draw of the sampling.
    pub seed: u64,
}

impl Default for MorrisOptions {
    /// 10 trajectories, 4 levels, no optimisation, seed 0.
    fn default() -> Self {
        Self {
            trajectories: 10,
            num_levels: 4,
            optimisation_pool: None,
            seed: 0,
        }
    }
}

impl MorrisOptions {
    /// `trajectories` trajectories on 4 levels, without optimisation.
    pub fn new(trajectories: usize, seed: u64) -> Self {
        Self {
            trajectories,
            seed,
            ..Self::default()
        }
    }

    /// The step `Δ = p / (2(p−1))` in unit-cube units.
    pub fn delta(&self) -> f64 {
        self.num_levels as f64 / (2.0 * (self.num_levels as f64 - 1.0))
    }

    fn validate(&self) -> Result<(), SensitivityError> {
        if self.trajectories < 2 {
            return Err(SensitivityError::InvalidSetting {
                setting: "trajectories",
                reason: format!("need at least 2 trajectories, got {}", self.trajectories),
            });
        }
        if self.num_levels < 2 || self.num_levels % 2 != 0 {
            return Err(SensitivityError::InvalidSetting {
                setting: "num_levels",
                reason: format!("must be even and at least 2, got {}", self.num_levels),
            });
        }
        if let Some(pool) = self.optimisation_pool {
            if pool < self.trajectories || pool > MAX_OPTIMISATION_POOL {
                return Err(SensitivityError::InvalidSetting {
                    setting: "optimisation_pool",
                    reason: format!(
                        "must lie between trajectories ({}) and {MAX_OPTIMISATION_POOL}, got {pool}",
                        self.trajectories
                    ),
                });
            }
        }
        Ok(())
    }
}

/// A Morris design: the points to evaluate, plus what the analysis needs.
///
/// Points are stored trajectory after trajectory (`trajectory_len()` points each).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MorrisSample {
    /// The parameter space sampled.
    pub space: ParameterSpace,
    /// The sampling settings.
    pub options: MorrisOptions,
    /// The step `Δ` in unit-cube units.
    pub delta: f64,
    /// The points in the unit hypercube (used by the analysis).
    pub unit_points: Vec<Vec<f64>>,
    /// The points in physical units (give these to the model).
    pub points: Vec<Vec<f64>>,
}

impl MorrisSample {
    /// Points in physical units, in evaluation order.
    pub fn points(&self) -> &[Vec<f64>] {
        &self.points
    }

    /// Number of points per trajectory (number of factors + 1).
    pub fn trajectory_len(&self) -> usize {
        self.space.factors().len() + 1
    }

    /// Number of trajectories.
    pub fn num_trajectories(&self) -> usize {
        self.unit_points.len() / self.trajectory_len()
    }

    /// Unit-cube points of trajectory `index` (empty if out of range).
    pub fn trajectory(&self, index: usize) -> &[Vec<f64>] {
        let len = self.trajectory_len();
        self.unit_points
            .get(index * len..(index + 1) * len)
            .unwrap_or(&[])
    }

    /// Campolongo's spread `sqrt(Σ_{l<m} d_lm²)` of the trajectories (unit-cube units).
    pub fn spread(&self) -> f64 {
        let trajectories: Vec<&[Vec<f64>]> = (0..self.num_trajectories())
            .map(|t| self.trajectory(t))
            .collect();
        let mut sum = 0.0;
        for (l, a) in trajectories.iter().enumerate() {
            for b in &trajectories[l + 1..] {
                sum += trajectory_distance(a, b).powi(2);
            }
        }
        sum.sqrt()
    }

    /// For each trajectory and step, the factor moved and the direction (`+1.0` or `-1.0`).
    /// Fails if the sample is not a set of valid one-factor-at-a-time trajectories.
    pub fn steps(&self) -> Result<Vec<Vec<(usize, f64)>>, SensitivityError> {
        let invalid = |reason: String| SensitivityError::InvalidSample { reason };
        let k = self.space.dimension();
        let factors = self.space.factors();
        let len = factors.len() + 1;
        let delta = self.options.delta();
        if (self.delta - delta).abs() > 1e-12 {
            return Err(invalid(format!(
                "delta {} does not match num_levels {}",
                self.delta, self.options.num_levels
            )));
        }
        if self.unit_points.len() != self.points.len() {
            return Err(invalid(format!(
                "{} unit points but {} points",
                self.unit_points.len(),
                self.points.len()
            )));
        }
        if self.unit_points.len() % len != 0 || self.unit_points.len() < 2 * len {
            return Err(invalid(format!(
                "{} points is not a whole number (at least 2) of trajectories of {len} points",
                self.unit_points.len()
            )));
        }
        if let Some(index) = self.unit_points.iter().position(|p| p.len() != k) {
            return Err(invalid(format!(
                "point {index} does not have {k} coordinates"
            )));
        }
        let mut factor_of = vec![0; k];
        for (f, factor) in factors.iter().enumerate() {
            for &member in &factor.members {
                factor_of[member] = f;
            }
        }
        const TOLERANCE: f64 = 1e-9;
        let mut all_steps = Vec::with_capacity(self.num_trajectories());
        for (t, trajectory) in self.unit_points.chunks(len).enumerate() {
            let mut moved = vec![false; factors.len()];
            let mut steps = Vec::with_capacity(len - 1);
            for (s, pair) in trajectory.windows(2).enumerate() {
                let point = t * len + s;
                let diff: Vec<f64> = pair[1].iter().zip(&pair[0]).map(|(b, a)| b - a).collect();
                let Some(first) = diff.iter().position(|d| d.abs() > TOLERANCE) else {
                    return Err(invalid(format!(
                        "points {point} and {} are equal",
                        point + 1
                    )));
                };
                let f = factor_of[first];
                let sign = diff[first].signum();
                for (i, d) in diff.iter().enumerate() {
                    let expected = if factor_of[i] == f { sign * delta } else { 0.0 };
                    if (d - expected).abs() > TOLERANCE {
                        return Err(invalid(format!(
                            "step from point {point} is not a move of one factor by ±delta"
                        )));
                    }
                }
                if moved[f] {
                    return Err(invalid(format!(
                        "factor `{}` moves twice in trajectory {t}",
                        factors[f].name
                    )));
                }
                moved[f] = true;
                steps.push((f, sign));
            }
            all_steps.push(steps);
        }
        Ok(all_steps)
    }
}

/// Campolongo's distance between two trajectories: the sum over all pairs of points
/// (one from each) of their Euclidean distance.
pub fn trajectory_distance(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .map(|x| {
            b.iter()
                .map(|y| {
                    x.iter()
                        .zip(y)
                        .map(|(u, v)| (u - v) * (u - v))
                        .sum::<f64>()
                        .sqrt()
                })
                .sum::<f64>()
        })
        .sum()
}

/// Draws a Morris design (see the module documentation).
pub fn sample(
    space: &ParameterSpace,
    options: &MorrisOptions,
) -> Result<MorrisSample, SensitivityError> {
    options.validate()?;
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let pool_size = options.optimisation_pool.unwrap_or(options.trajectories);
    let pool: Vec<Vec<Vec<f64>>> = (0..pool_size)
        .map(|_| random_trajectory(space, options.num_levels, &mut rng))
        .collect();
    let chosen: Vec<usize> = if pool_size > options.trajectories {
        select_spread(&pool, options.trajectories)
    } else {
        (0..pool_size).collect()
    };
    let unit_points: Vec<Vec<f64>> = chosen
        .iter()
        .flat_map(|&t| pool[t].iter().cloned())
        .collect();
    let points = unit_points
        .iter()
        .map(|u| space.to_physical_unchecked(u))
        .collect();
    Ok(MorrisSample {
        space: space.clone(),
        options: *options,
        delta: options.delta(),
        unit_points,
        points,
    })
}

fn random_trajectory(
    space: &ParameterSpace,
    num_levels: usize,
    rng: &mut ChaCha8Rng,
) -> Vec<Vec<f64>> {
    let half = num_levels / 2;
    let scale = (num_levels - 1) as f64;
    let factors: &[Factor] = space.factors();
    let mut levels: Vec<usize> = (0..space.dimension())
        .map(|_| rng.random_range(0..half))
        .collect();
    let upward: Vec<bool> = factors.iter().map(|_| rng.random_bool(0.5)).collect();
    for (factor, &up) in factors.iter().zip(&upward) {
        if !up {
            for &member in &factor.members {
                levels[member] += half;
            }
        }
    }
    let mut order: Vec<usize> = (0..factors.len()).collect();
    order.shuffle(rng);
    let to_unit = |levels: &[usize]| levels.iter().map(|&l| l as f64 / scale).collect();
    let mut trajectory = Vec::with_capacity(factors.len() + 1);
    trajectory.push(to_unit(&levels));
    for f in order {
        for &member in &factors[f].members {
            if upward[f] {
                levels[member] += half;
            } else {
                levels[member] -= half;
            }
        }
        trajectory.push(to_unit(&levels));
    }
    trajectory
}

/// Chooses `r` of the pool's trajectories with a large spread (greedy + exchanges, see the
/// module documentation). Returns pool indices in ascending order.
fn select_spread(pool: &[Vec<Vec<f64>>], r: usize) -> Vec<usize> {
    let m = pool.len();
    let squared: Vec<f64> = (0..m * m)
        .into_par_iter()
        .map(|ij| {
            let (i, j) = (ij / m, ij % m);
            if i < j {
                trajectory_distance(&pool[i], &pool[j]).powi(2)
            } else {
                0.0
            }
        })
        .collect();
    let d2 = |i: usize, j: usize| {
        if i < j {
            squared[i * m + j]
        } else {
            squared[j * m + i]
        }
    };
    let (mut best_pair, mut best) = ((0, 1), f64::NEG_INFINITY);
    for i in 0..m {
        for j in i + 1..m {
            if d2(i, j) > best {
                best = d2(i, j);
                best_pair = (i, j);
            }
        }
    }
    let mut chosen = vec![best_pair.0, best_pair.1];
    let mut selected = vec![false; m];
    selected[best_pair.0] = true;
    selected[best_pair.1] = true;
    // contribution[c] = Σ_{s chosen} d²(c, s)
    let mut contribution: Vec<f64> = (0..m)
        .map(|c| d2(c, best_pair.0) + d2(c, best_pair.1))
        .collect();
    while chosen.len() < r {
        let mut next: Option<usize> = None;
        for c in (0..m).filter(|&c| !selected[c]) {
            match next {
                Some(n) if contribution[c] <= contribution[n] => {}
                _ => next = Some(c),
            }
        }
        let Some(c) = next else { break };
        selected[c] = true;
        chosen.push(c);
        for (x, value) in contribution.iter_mut().enumerate() {
            *value += d2(x, c);
        }
    }
    for _ in 0..100 {
        let total: f64 = chosen.iter().map(|&s| contribution[s]).sum::<f64>() / 2.0;
        let mut best_swap = None;
        let mut best_gain = 1e-12 * total;
        for (position, &s) in chosen.iter().enumerate() {
            for c in (0..m).filter(|&c| !selected[c]) {
                let gain = contribution[c] - d2(c, s) - contribution[s];
                if gain > best_gain {
                    best_gain = gain;
                    best_swap = Some((position, c));
                }
            }
        }
        let Some((position, c)) = best_swap else {
            break;
        };
        let s = chosen[position];
        selected[s] = false;
        selected[c] = true;
        chosen[position] = c;
        for (x, value) in contribution.iter_mut().enumerate() {
            *value += d2(x, c) - d2(x, s);
        }
    }
    chosen.sort_unstable();
    chosen
}

/// Morris indices of one model output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MorrisIndices {
    /// Index of the output in the model's result vector.
    pub output: usize,
    /// Factor names (group names, or parameter names for ungrouped parameters).
    pub names: Vec<String>,
    /// Mean elementary effect per factor.
    pub mu: Vec<f64>,
    /// Mean absolute elementary effect per factor.
    pub mu_star: Vec<f64>,
    /// Sample standard deviation (divisor `r − 1`) of the elementary effects per factor.
    pub sigma: Vec<f64>,
    /// Bootstrap confidence half-width of `mu_star` per factor.
    pub mu_star_conf: Vec<f64>,
    /// The elementary effects, `[trajectory][factor]`.
    pub elementary_effects: Vec<Vec<f64>>,
}

/// One row of the μ*-share table (the "sensitivity" column of a screening report).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FactorShare {
    /// Factor name.
    pub name: String,
    /// Its μ*.
    pub mu_star: f64,
    /// `μ*_i / Σ_j μ*_j` (0 for every factor if all μ* are 0).
    pub share: f64,
    /// Rank by descending μ*, starting at 1 (ties keep the factor order).
    pub rank: usize,
    /// Sum of the shares of this factor and all higher-ranked ones.
    pub cumulative_share: f64,
}

impl MorrisIndices {
    /// Factors sorted by descending μ*, with their share of Σμ*, rank and cumulative share.
    pub fn ranking(&self) -> Vec<FactorShare> {
        let total: f64 = self.mu_star.iter().sum();
        let mut order: Vec<usize> = (0..self.mu_star.len()).collect();
        order.sort_by(|&a, &b| self.mu_star[b].total_cmp(&self.mu_star[a]));
        let mut cumulative = 0.0;
        order
            .into_iter()
            .enumerate()
            .map(|(position, f)| {
                let share = if total > 0.0 {
                    self.mu_star[f] / total
                } else {
                    0.0
                };
                cumulative += share;
                FactorShare {
                    name: self.names[f].clone(),
                    mu_star: self.mu_star[f],
                    share,
                    rank: position + 1,
                    cumulative_share: cumulative,
                }
            })
            .collect()
    }
}

/// Result of [`analyze`]: indices for every model output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MorrisAnalysis {
    /// Factor names.
    pub names: Vec<String>,
    /// Whether factors are groups of parameters.
    pub grouped: bool,
    /// Confidence level of `mu_star_conf`.
    pub confidence_level: f64,
    /// Indices per output, in output order.
    pub outputs: Vec<MorrisIndices>,
}

/// Computes μ, μ*, σ and the bootstrap confidence of μ* from the outputs of the sample's
/// points (`outputs[i]` = model result at `sample.points[i]`).
pub fn analyze(
    sample: &MorrisSample,
    outputs: &[Vec<f64>],
    bootstrap: &BootstrapOptions,
) -> Result<MorrisAnalysis, SensitivityError> {
    bootstrap.validate()?;
    let steps = sample.steps()?;
    let output_count = validate_outputs(outputs, sample.points.len())?;
    let names: Vec<String> = sample
        .space
        .factors()
        .iter()
        .map(|f| f.name.clone())
        .collect();
    let factor_count = names.len();
    let len = sample.trajectory_len();
    let r = steps.len();
    let delta = sample.delta;

    // effects[o][t][f]
    let mut effects = vec![vec![vec![0.0; factor_count]; r]; output_count];
    for (t, trajectory_steps) in steps.iter().enumerate() {
        for (s, &(f, sign)) in trajectory_steps.iter().enumerate() {
            let before = &outputs[t * len + s];
            let after = &outputs[t * len + s + 1];
            for o in 0..output_count {
                effects[o][t][f] = sign * (after[o] - before[o]) / delta;
            }
        }
    }

    let boot_mu_star: Vec<Vec<f64>> = (0..bootstrap.resamples)
        .into_par_iter()
        .map(|b| {
            let mut rng = bootstrap.rng(b);
            let picks: Vec<usize> = (0..r).map(|_| rng.random_range(0..r)).collect();
            let mut values = vec![0.0; output_count * factor_count];
            for (o, effects_o) in effects.iter().enumerate() {
                for f in 0..factor_count {
                    let sum: f64 = picks.iter().map(|&t| effects_o[t][f].abs()).sum();
                    values[o * factor_count + f] = sum / r as f64;
                }
            }
            values
        })
        .collect();
    let z = bootstrap.z();

    let results = effects
        .into_iter()
        .enumerate()
        .map(|(o, effects_o)| {
            let column = |f: usize| -> Vec<f64> { effects_o.iter().map(|row| row[f]).collect() };
            let mut mu = Vec::with_capacity(factor_count);
            let mut mu_star = Vec::with_capacity(factor_count);
            let mut sigma = Vec::with_capacity(factor_count);
            let mut mu_star_conf = Vec::with_capacity(factor_count);
            for f in 0..factor_count {
                let values = column(f);
                mu.push(values.iter().sum::<f64>() / r as f64);
                mu_star.push(values.iter().map(|v| v.abs()).sum::<f64>() / r as f64);
                sigma.push(sample_std(&values));
                let boot: Vec<f64> = boot_mu_star
                    .iter()
                    .map(|v| v[o * factor_count + f])
                    .collect();
                mu_star_conf.push(z * sample_std(&boot));
            }
            MorrisIndices {
                output: o,
                names: names.clone(),
                mu,
                mu_star,
                sigma,
                mu_star_conf,
                elementary_effects: effects_o,
            }
        })
        .collect();
    Ok(MorrisAnalysis {
        names,
        grouped: sample.space.is_grouped(),
        confidence_level: bootstrap.confidence_level,
        outputs: results,
    })
}
