//! The fixed point's iterate and its Anderson acceleration (docs/model.md §10, "The fixed
//! point").

use hiirs_model::{EquivalentStrut, StrutStatistics};

/// An iterate of the fixed point: the strut velocity statistics and the suction chambers'
/// pressure RMS (`[piston, annulus]`, Pa; none in a pure liquid, which has no floor) the
/// struts are linearised for. Both move together: the suction RMS the struts imply depends
/// on the struts, so it is part of the fixed point's state rather than settled anew for
/// every iterate.
#[derive(Debug, Clone, Copy)]
pub(super) struct Iterate {
    pub(super) stats: StrutStatistics,
    pub(super) suction: Option<[f64; 2]>,
}

impl Iterate {
    /// What the map gives for this iterate: the statistics `stats` the car integrates to with
    /// its struts `strut`, and the suction RMS those struts imply.
    pub(super) fn mapped(&self, stats: StrutStatistics, strut: &EquivalentStrut) -> Iterate {
        self.with_implied(stats, strut.implied_suction_rms())
    }

    /// The iterate of the statistics `stats` and the suction RMS `implied`, where this one
    /// has one.
    pub(super) fn with_implied(&self, stats: StrutStatistics, implied: [f64; 2]) -> Iterate {
        Iterate {
            stats,
            suction: self.suction.map(|_| implied),
        }
    }

    /// Largest relative change between this iterate and `other` (absolute for the
    /// correlation).
    pub(super) fn change(&self, other: &Iterate) -> f64 {
        let suction = match (self.suction, other.suction) {
            (Some(a), Some(b)) => (0..2).fold(0.0_f64, |m, i| m.max(relative(a[i], b[i]))),
            _ => 0.0,
        };
        relative_change(&self.stats, &other.stats).max(suction)
    }

    /// The fixed point's coordinates, `[ln σ_v², ln σ_a², ρ, ln σ_1, ln σ_2]` (the last two 0
    /// without a floor).
    fn coordinates(&self) -> [f64; DIMENSIONS] {
        let s = &self.stats;
        let [r1, r2] = self.suction.map_or([0.0; 2], |r| r.map(f64::ln));
        [
            s.velocity_variance.ln(),
            s.acceleration_variance.ln(),
            s.correlation,
            r1,
            r2,
        ]
    }

    /// The iterate at coordinates `x`, with a suction RMS where this one has one.
    fn at_coordinates(&self, x: [f64; DIMENSIONS]) -> Iterate {
        Iterate {
            stats: StrutStatistics {
                velocity_variance: x[0].exp(),
                acceleration_variance: x[1].exp(),
                correlation: x[2].clamp(-1.0, 1.0),
            },
            suction: self.suction.map(|_| [x[3].exp(), x[4].exp()]),
        }
    }
}

/// Coordinates of an [`Iterate`].
const DIMENSIONS: usize = 5;

/// Largest relative change of the three statistics (absolute for the correlation).
pub(super) fn relative_change(a: &StrutStatistics, b: &StrutStatistics) -> f64 {
    relative(a.velocity_variance, b.velocity_variance)
        .max(relative(a.acceleration_variance, b.acceleration_variance))
        .max((a.correlation - b.correlation).abs())
}

/// `|x − y|` relative to the larger of the two.
pub(super) fn relative(x: f64, y: f64) -> f64 {
    (x - y).abs() / x.abs().max(y.abs()).max(f64::MIN_POSITIVE)
}

/// Anderson acceleration of the fixed point (Anderson 1965; Walker & Ni, "Anderson
/// acceleration for fixed-point iterations", SIAM J. Numer. Anal. 49, 2011) on the
/// coordinates of [`Iterate::coordinates`], with a relaxed plain step as its safeguard: the
/// next iterate combines the last few so that their residuals `F(x) − x` cancel in the
/// least-squares sense; where that combination is ill-conditioned or reaches beyond the
/// plain step, the plain step `x + w (F(x) − x)` is taken instead, its relaxation `w`
/// halved whenever the residual grows (a map as steep as a nearly locked strut's, whose
/// plain iteration cycles, then still contracts) and grown back while it shrinks.
#[derive(Debug)]
pub(super) struct Anderson {
    /// The last iterates and residuals, oldest first.
    history: Vec<([f64; DIMENSIONS], [f64; DIMENSIONS])>,
    /// Anderson's mixing parameter `β`: the combination is `x + βg − (ΔX + βΔG)γ`; also the
    /// largest relaxation of the plain step.
    mixing: f64,
    /// Relaxation of the plain step.
    relaxation: f64,
    /// Size of the last residual.
    last_residual: f64,
}

impl Default for Anderson {
    fn default() -> Self {
        Anderson {
            history: Vec::new(),
            mixing: 1.0,
            relaxation: 1.0,
            last_residual: f64::INFINITY,
        }
    }
}

/// Iterations after which the fixed point restarts with a damped combination.
pub(super) const DAMPED_AFTER: usize = 40;
/// The damped combination's mixing parameter.
pub(super) const DAMPED_MIXING: f64 = 0.05;

/// Iterates Anderson's combination keeps.
const ANDERSON_DEPTH: usize = 3;
/// Smallest relaxation of the plain step.
const MIN_RELAXATION: f64 = 1.0 / 1024.0;

impl Anderson {
    /// A combination with mixing parameter `mixing` that never relaxes further.
    pub(super) fn damped(mixing: f64) -> Self {
        Anderson {
            mixing,
            relaxation: mixing,
            ..Anderson::default()
        }
    }

    pub(super) fn next(&mut self, current: &Iterate, mapped: &Iterate) -> Iterate {
        let x = current.coordinates();
        let fx = mapped.coordinates();
        let g: [f64; DIMENSIONS] = std::array::from_fn(|d| fx[d] - x[d]);
        let size = g.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if size > self.last_residual {
            self.relaxation = (self.relaxation * 0.5).max(MIN_RELAXATION);
        } else {
            self.relaxation = (self.relaxation * 1.5).min(self.mixing);
        }
        self.last_residual = size;
        self.history.push((x, g));
        if self.history.len() > ANDERSON_DEPTH + 1 {
            self.history.remove(0);
        }
        // The combination is trusted only within twice the plain step's reach (and within
        // a factor e of the variances): beyond that it extrapolates a poor secant model.
        let reach = (2.0 * size).min(1.0);
        let trusted = |y: &[f64; DIMENSIONS]| {
            y.iter().all(|v| v.is_finite())
                && y[2].abs() < 1.0
                && (0..DIMENSIONS).all(|d| (y[d] - x[d]).abs() <= reach)
        };
        let w = self.relaxation;
        match self.combination() {
            Some(y) if trusted(&y) => current.at_coordinates(y),
            _ => current.at_coordinates(std::array::from_fn(|d| x[d] + w * g[d])),
        }
    }

    /// `x_k + β g_k − (ΔX + β ΔG) γ`, `γ` minimising `|g_k − ΔG γ|` (normal equations).
    fn combination(&self) -> Option<[f64; DIMENSIONS]> {
        let n = self.history.len();
        if n < 2 {
            return None;
        }
        let (xk, gk) = self.history[n - 1];
        type Coordinates = [f64; DIMENSIONS];
        let diffs: Vec<(Coordinates, Coordinates)> = self
            .history
            .windows(2)
            .map(|w| {
                let ((x0, g0), (x1, g1)) = (w[0], w[1]);
                (
                    std::array::from_fn(|d| x1[d] - x0[d]),
                    std::array::from_fn(|d| g1[d] - g0[d]),
                )
            })
            .collect();
        let m = diffs.len();
        let dot = |a: &Coordinates, b: &Coordinates| (0..DIMENSIONS).map(|d| a[d] * b[d]).sum();
        let a: Vec<Vec<f64>> = (0..m)
            .map(|i| (0..m).map(|j| dot(&diffs[i].1, &diffs[j].1)).collect())
            .collect();
        let b: Vec<f64> = diffs.iter().map(|d| dot(&d.1, &gk)).collect();
        let gamma = solve_small(a, b)?;
        let mut y = [0.0; DIMENSIONS];
        for d in 0..DIMENSIONS {
            y[d] = xk[d] + self.mixing * gk[d];
            for (i, (dx, dg)) in diffs.iter().enumerate() {
                y[d] -= gamma[i] * (dx[d] + self.mixing * dg[d]);
            }
        }
        Some(y)
    }
}

/// Gaussian elimination with partial pivoting of a small system; `None` when it is (nearly)
/// singular.
fn solve_small(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    let scale = a.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    if scale.is_nan() || scale <= 0.0 {
        return None;
    }
    for col in 0..n {
        let pivot = (col..n).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() <= 1e-12 * scale {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        for row in col + 1..n {
            let f = a[row][col] / a[col][col];
            for k in col..n {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let sum: f64 = (row + 1..n).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - sum) / a[row][row];
    }
    Some(x)
}
