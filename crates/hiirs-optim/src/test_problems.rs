//! Standard test problems with known optima and analytic Pareto fronts.
//!
//! * ZDT1–ZDT3: Zitzler, Deb & Thiele (2000), "Comparison of multiobjective evolutionary
//!   algorithms: empirical results", Evolutionary Computation 8(2).
//! * DTLZ2: Deb, Thiele, Laumanns & Zitzler (2002), "Scalable multi-objective optimization
//!   test problems", CEC 2002.
//! * BNH: Binh & Korn (1997), constrained, two objectives.
//! * Rastrigin (Rastrigin 1974; Mühlenbein et al. 1991) and Rosenbrock (1960).

use crate::dominance::dominates;
use crate::{Bounds, Evaluation, Problem};
use std::convert::Infallible;
use std::f64::consts::PI;

fn zdt_g(x: &[f64]) -> f64 {
    1.0 + 9.0 * x[1..].iter().sum::<f64>() / (x.len() - 1) as f64
}

/// The non-dominated subset of points (order kept).
pub fn non_dominated(points: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    if points.first().map(Vec::len) == Some(2) {
        // O(n log n) for two objectives.
        let mut idx: Vec<usize> = (0..points.len()).collect();
        idx.sort_by(|&a, &b| {
            points[a][0]
                .total_cmp(&points[b][0])
                .then(points[a][1].total_cmp(&points[b][1]))
        });
        let mut keep = vec![false; points.len()];
        let mut best = f64::INFINITY;
        for i in idx {
            if points[i][1] < best {
                keep[i] = true;
                best = points[i][1];
            }
        }
        return points
            .into_iter()
            .zip(keep)
            .filter(|(_, k)| *k)
            .map(|(p, _)| p)
            .collect();
    }
    let keep: Vec<bool> = (0..points.len())
        .map(|i| !points.iter().any(|q| dominates(q, &points[i])))
        .collect();
    points
        .into_iter()
        .zip(keep)
        .filter(|(_, k)| *k)
        .map(|(p, _)| p)
        .collect()
}

fn zdt_front(n_points: usize, f2: impl Fn(f64) -> f64) -> Vec<Vec<f64>> {
    let n = n_points.max(2);
    let pts = (0..n)
        .map(|i| {
            let f1 = i as f64 / (n - 1) as f64;
            vec![f1, f2(f1)]
        })
        .collect();
    non_dominated(pts)
}

macro_rules! zdt {
    ($name:ident, $doc:literal, $h:expr, $front_doc:literal) => {
        #[doc = $doc]
        #[derive(Debug, Clone)]
        pub struct $name {
            bounds: Bounds,
        }

        impl $name {
            /// The problem with `n_variables` variables in `[0, 1]` (30 in the paper; at
            /// least 2, smaller values are raised to 2).
            pub fn new(n_variables: usize) -> Self {
                Self {
                    bounds: Bounds::uniform(n_variables.max(2), 0.0, 1.0).expect("valid bounds"),
                }
            }

            #[doc = $front_doc]
            pub fn pareto_front(&self, n_points: usize) -> Vec<Vec<f64>> {
                zdt_front(n_points, |f1| {
                    let h: fn(f64, f64) -> f64 = $h;
                    h(f1, 1.0)
                })
            }
        }

        impl Problem for $name {
            type Error = Infallible;
            fn bounds(&self) -> Bounds {
                self.bounds.clone()
            }
            fn num_objectives(&self) -> usize {
                2
            }
            fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Infallible> {
                let f1 = x[0];
                let g = zdt_g(x);
                let h: fn(f64, f64) -> f64 = $h;
                Ok(Evaluation::unconstrained(vec![f1, g * h(f1, g)]))
            }
        }
    };
}

zdt!(
    Zdt1,
    "ZDT1: convex front `f2 = 1 − √f1`, `f1 ∈ [0, 1]` (Zitzler, Deb & Thiele 2000).",
    |f1, g| 1.0 - (f1 / g).sqrt(),
    "`n_points` points of the analytic front `f2 = 1 − √f1` (uniform in `f1`)."
);
zdt!(
    Zdt2,
    "ZDT2: non-convex front `f2 = 1 − f1²`, `f1 ∈ [0, 1]` (Zitzler, Deb & Thiele 2000).",
    |f1, g| 1.0 - (f1 / g).powi(2),
    "`n_points` points of the analytic front `f2 = 1 − f1²` (uniform in `f1`)."
);
zdt!(
    Zdt3,
    "ZDT3: disconnected front, the non-dominated part of \
     `f2 = 1 − √f1 − f1·sin(10π f1)` (Zitzler, Deb & Thiele 2000).",
    |f1, g| 1.0 - (f1 / g).sqrt() - (f1 / g) * (10.0 * PI * f1).sin(),
    "The non-dominated subset of `n_points` points of `f2 = 1 − √f1 − f1·sin(10π f1)`, \
     `f1` uniform in `[0, 1]`: the five disconnected pieces of the front."
);

/// DTLZ2 (Deb, Thiele, Laumanns & Zitzler 2002): `M` objectives, front the positive
/// orthant of the unit sphere `Σ f_i² = 1`, reached when the last `n − M + 1` variables are 0.5.
#[derive(Debug, Clone)]
pub struct Dtlz2 {
    bounds: Bounds,
    n_objectives: usize,
}

impl Dtlz2 {
    /// DTLZ2 with `n_variables` variables in `[0, 1]` and `n_objectives` objectives (the
    /// paper uses `n = M + 9`). Objectives are raised to at least 2, variables to at least `M`.
    pub fn new(n_variables: usize, n_objectives: usize) -> Self {
        let m = n_objectives.max(2);
        Self {
            bounds: Bounds::uniform(n_variables.max(m), 0.0, 1.0).expect("valid bounds"),
            n_objectives: m,
        }
    }

    /// At least `n_points` points on the analytic front: a Das–Dennis simplex lattice
    /// (weights summing to 1) projected radially onto the unit sphere.
    pub fn pareto_front(&self, n_points: usize) -> Vec<Vec<f64>> {
        let m = self.n_objectives;
        let lattice = simplex_lattice(m, n_points);
        lattice
            .into_iter()
            .map(|w| {
                let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt();
                w.iter().map(|v| v / norm).collect()
            })
            .collect()
    }

    /// Exact hypervolume of the analytic front for a reference point with every coordinate
    /// at least 1: the box volume minus the orthant of the unit ball,
    /// `Π r_i − π^{M/2} / (Γ(M/2 + 1) 2^M)`; implemented for `M = 2` and `M = 3`.
    pub fn analytic_hypervolume(&self, reference: &[f64]) -> Option<f64> {
        if reference.len() != self.n_objectives || reference.iter().any(|&r| r < 1.0) {
            return None;
        }
        let box_volume: f64 = reference.iter().product();
        match self.n_objectives {
            2 => Some(box_volume - PI / 4.0),
            3 => Some(box_volume - PI / 6.0),
            _ => None,
        }
    }
}

/// Das–Dennis simplex lattice with the smallest number of divisions giving at least
/// `n_points` points (weights summing to 1).
fn simplex_lattice(m: usize, n_points: usize) -> Vec<Vec<f64>> {
    let mut h = 1;
    while binomial(h + m - 1, m - 1) < n_points.max(1) {
        h += 1;
    }
    let mut out = Vec::new();
    let mut current = vec![0usize; m];
    fn rec(
        k: usize,
        left: usize,
        m: usize,
        h: usize,
        cur: &mut Vec<usize>,
        out: &mut Vec<Vec<f64>>,
    ) {
        if k == m - 1 {
            cur[k] = left;
            out.push(cur.iter().map(|&c| c as f64 / h as f64).collect());
            return;
        }
        for c in 0..=left {
            cur[k] = c;
            rec(k + 1, left - c, m, h, cur, out);
        }
    }
    rec(0, h, m, h, &mut current, &mut out);
    out
}

fn binomial(n: usize, k: usize) -> usize {
    let mut r = 1usize;
    for i in 0..k {
        r = r * (n - i) / (i + 1);
    }
    r
}

impl Problem for Dtlz2 {
    type Error = Infallible;
    fn bounds(&self) -> Bounds {
        self.bounds.clone()
    }
    fn num_objectives(&self) -> usize {
        self.n_objectives
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Infallible> {
        let m = self.n_objectives;
        let g: f64 = x[m - 1..].iter().map(|v| (v - 0.5) * (v - 0.5)).sum();
        let mut f = vec![1.0 + g; m];
        for (i, fi) in f.iter_mut().enumerate() {
            for xj in &x[..m - 1 - i] {
                *fi *= (xj * PI / 2.0).cos();
            }
            if i > 0 {
                *fi *= (x[m - 1 - i] * PI / 2.0).sin();
            }
        }
        Ok(Evaluation::unconstrained(f))
    }
}

/// Rastrigin's function `10 d + Σ (x_i² − 10 cos 2π x_i)` on `[−5.12, 5.12]^d`; global
/// minimum 0 at the origin, about `10^d` local minima.
#[derive(Debug, Clone)]
pub struct Rastrigin {
    bounds: Bounds,
}

impl Rastrigin {
    /// Rastrigin in `dimension` variables (at least 1).
    pub fn new(dimension: usize) -> Self {
        Self {
            bounds: Bounds::uniform(dimension.max(1), -5.12, 5.12).expect("valid bounds"),
        }
    }
}

impl Problem for Rastrigin {
    type Error = Infallible;
    fn bounds(&self) -> Bounds {
        self.bounds.clone()
    }
    fn num_objectives(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Infallible> {
        let f = 10.0 * x.len() as f64
            + x.iter()
                .map(|v| v * v - 10.0 * (2.0 * PI * v).cos())
                .sum::<f64>();
        Ok(Evaluation::unconstrained(vec![f]))
    }
}

/// Rosenbrock's function `Σ 100 (x_{i+1} − x_i²)² + (1 − x_i)²` on `[−2.048, 2.048]^d`; global
/// minimum 0 at `(1, …, 1)`. The domain `[−2.048, 2.048]^d` is De Jong's (1975) F2 domain.
#[derive(Debug, Clone)]
pub struct Rosenbrock {
    bounds: Bounds,
}

impl Rosenbrock {
    /// Rosenbrock in `dimension` variables (at least 2).
    pub fn new(dimension: usize) -> Self {
        Self {
            bounds: Bounds::uniform(dimension.max(2), -2.048, 2.048).expect("valid bounds"),
        }
    }
}

impl Problem for Rosenbrock {
    type Error = Infallible;
    fn bounds(&self) -> Bounds {
        self.bounds.clone()
    }
    fn num_objectives(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Infallible> {
        let f = x
            .windows(2)
            .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
            .sum();
        Ok(Evaluation::unconstrained(vec![f]))
    }
}

/// BNH (Binh & Korn 1997): two objectives `4x1² + 4x2²` and `(x1−5)² + (x2−5)²` on
/// `[0, 5] × [0, 3]`, with `(x1−5)² + x2² ≤ 25` and `(x1−8)² + (x2+3)² ≥ 7.7`, written as
/// `g ≤ 0`.
#[derive(Debug, Clone)]
pub struct Bnh {
    bounds: Bounds,
}

impl Default for Bnh {
    fn default() -> Self {
        Self::new()
    }
}

impl Bnh {
    /// The BNH problem.
    pub fn new() -> Self {
        Self {
            bounds: Bounds::new(vec![0.0, 0.0], vec![5.0, 3.0]).expect("valid bounds"),
        }
    }
}

impl Problem for Bnh {
    type Error = Infallible;
    fn bounds(&self) -> Bounds {
        self.bounds.clone()
    }
    fn num_objectives(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Infallible> {
        let (a, b) = (x[0], x[1]);
        Ok(Evaluation::constrained(
            vec![
                4.0 * a * a + 4.0 * b * b,
                (a - 5.0).powi(2) + (b - 5.0).powi(2),
            ],
            vec![
                (a - 5.0).powi(2) + b * b - 25.0,
                7.7 - (a - 8.0).powi(2) - (b + 3.0).powi(2),
            ],
        ))
    }
}

/// A constrained sphere: minimise `Σ x_i²` on `[−2, 2]^d` subject to `Σ x_i ≥ 1`
/// (`g = 1 − Σ x_i ≤ 0`). The optimum is `x_i = 1/d`, `f* = 1/d`, on the constraint boundary.
#[derive(Debug, Clone)]
pub struct ConstrainedSphere {
    bounds: Bounds,
}

impl ConstrainedSphere {
    /// The problem in `dimension` variables (at least 1).
    pub fn new(dimension: usize) -> Self {
        Self {
            bounds: Bounds::uniform(dimension.max(1), -2.0, 2.0).expect("valid bounds"),
        }
    }
}

impl Problem for ConstrainedSphere {
    type Error = Infallible;
    fn bounds(&self) -> Bounds {
        self.bounds.clone()
    }
    fn num_objectives(&self) -> usize {
        1
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Infallible> {
        Ok(Evaluation::constrained(
            vec![x.iter().map(|v| v * v).sum()],
            vec![1.0 - x.iter().sum::<f64>()],
        ))
    }
}
