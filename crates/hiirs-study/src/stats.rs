//! Rank statistics of a front: Spearman's ρ and the conflict between two indices.

use hiirs_spectra::Indices;
use serde::{Deserialize, Serialize};

use crate::Index;

/// Spearman's rank correlation of two samples (average ranks for ties); `None` when the
/// samples differ in length, either is constant, or they have fewer than 3 points.
pub fn spearman(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.len() != b.len() || a.len() < 3 {
        return None;
    }
    let (ra, rb) = (ranks(a), ranks(b));
    let n = a.len() as f64;
    let (ma, mb) = (ra.iter().sum::<f64>() / n, rb.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in ra.iter().zip(&rb) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    (saa > 0.0 && sbb > 0.0).then(|| sab / (saa * sbb).sqrt())
}

/// Ranks from 0 with ties given their average rank.
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
    let mut r = vec![0.0; v.len()];
    let mut k = 0;
    while k < order.len() {
        let mut end = k;
        while end + 1 < order.len() && v[order[end + 1]] == v[order[k]] {
            end += 1;
        }
        let mean = (k + end) as f64 / 2.0;
        for &i in &order[k..=end] {
            r[i] = mean;
        }
        k = end + 1;
    }
    r
}

/// The rank correlation of two indices along a front, in the one convention of every
/// output: ρ is between the indices **as reported** (J3 as harvested power, not negated), and
/// the two conflict when improving one goes with worsening the other (ρ < 0 for two
/// minimised indices or two maximised ones, ρ > 0 for one of each).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Correlation {
    /// First index.
    pub a: Index,
    /// Second index.
    pub b: Index,
    /// Spearman's ρ between the two indices as reported (`None`: fewer than 3 distinct
    /// designs, or a constant index).
    pub spearman: Option<f64>,
    /// Whether improving one goes with worsening the other.
    pub conflict: Option<bool>,
}

impl Correlation {
    /// The correlation of `a` and `b` over a front.
    pub fn along(front: &[Indices], a: Index, b: Index) -> Self {
        let xa: Vec<f64> = front.iter().map(|i| a.value(i)).collect();
        let xb: Vec<f64> = front.iter().map(|i| b.value(i)).collect();
        let rho = spearman(&xa, &xb);
        let opposite = a.maximised() != b.maximised();
        Correlation {
            a,
            b,
            spearman: rho,
            conflict: rho.map(|r| if opposite { r > 0.0 } else { r < 0.0 }),
        }
    }

    /// J1–J2, J1–J3, J2–J3 over a front.
    pub fn paper_pairs(front: &[Indices]) -> [Correlation; 3] {
        let [j1, j2, j3] = Index::PAPER;
        [
            Correlation::along(front, j1, j2),
            Correlation::along(front, j1, j3),
            Correlation::along(front, j2, j3),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rank_correlation() {
        let r = spearman(&[1.0, 2.0, 3.0, 4.0], &[4.0, 3.0, 2.0, 1.0]).unwrap();
        assert!((r + 1.0).abs() < 1e-12);
        assert!(spearman(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]).is_none());
    }
}
