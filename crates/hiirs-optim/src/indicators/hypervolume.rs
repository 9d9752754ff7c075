use std::cmp::Ordering;

use crate::OptimError;

/// Exact hypervolume (Zitzler & Thiele 1998, "S-metric") of a point set under minimisation:
/// the Lebesgue measure of the region dominated by the points and bounded by `reference`.
///
/// Points that do not strictly dominate the reference in every objective contribute nothing
/// and are ignored; dominated points and duplicates are allowed and change nothing. The result
/// does not depend on the order of the points.
///
/// Algorithm: 2-D sweep in `O(n log n)`; in higher dimension a dimension-sweep over the last
/// objective ("hypervolume by slicing objectives", While, Hingston, Barone & Huband 2006), each
/// slab measured by the (d−1)-dimensional routine — `O(n² log n)` for three objectives, fine
/// for a few hundred points, but exponential in the number of objectives.
///
/// Errors on an empty or non-finite reference or a point of another dimension.
pub fn hypervolume(points: &[Vec<f64>], reference: &[f64]) -> Result<f64, OptimError> {
    let d = reference.len();
    if d == 0 {
        return Err(OptimError::InvalidInput(
            "hypervolume reference point is empty".into(),
        ));
    }
    if reference.iter().any(|r| !r.is_finite()) {
        return Err(OptimError::InvalidInput(format!(
            "hypervolume reference point {reference:?} is not finite"
        )));
    }
    let mut inside: Vec<&[f64]> = Vec::with_capacity(points.len());
    for p in points {
        if p.len() != d {
            return Err(OptimError::InvalidInput(format!(
                "point of dimension {} with a reference of dimension {d}",
                p.len()
            )));
        }
        if p.iter().any(|v| v.is_nan()) {
            return Err(OptimError::InvalidInput(format!("point {p:?} holds NaN")));
        }
        if p.iter().zip(reference).all(|(v, r)| v < r) {
            inside.push(p);
        }
    }
    Ok(hv_recursive(&mut inside, reference, d))
}

fn hv_recursive(points: &mut [&[f64]], reference: &[f64], d: usize) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    match d {
        1 => {
            let best = points.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
            reference[0] - best
        }
        2 => hv_2d(points, reference),
        3 => hv_3d(points, reference),
        _ => hv_slices(points, reference, d),
    }
}

/// The dimension sweep over the last objective, each slab measured by [`hv_recursive`].
fn hv_slices(points: &mut [&[f64]], reference: &[f64], d: usize) -> f64 {
    let last = d - 1;
    points.sort_by(|a, b| a[last].total_cmp(&b[last]));
    let mut volume = 0.0;
    let mut slab: Vec<&[f64]> = Vec::with_capacity(points.len());
    for i in 0..points.len() {
        slab.push(&points[i][..last]);
        let top = if i + 1 < points.len() {
            points[i + 1][last]
        } else {
            reference[last]
        };
        let height = top - points[i][last];
        if height > 0.0 {
            let mut s = slab.clone();
            volume += height * hv_recursive(&mut s, &reference[..last], last);
        }
    }
    volume
}

/// The order of [`hv_2d`]'s sweep: by the first objective, then the second.
fn order_2d(a: &[f64], b: &[f64]) -> Ordering {
    a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1]))
}

fn hv_2d(points: &mut [&[f64]], reference: &[f64]) -> f64 {
    points.sort_by(|a, b| order_2d(a, b));
    sweep_2d(points, reference)
}

/// The area dominated by `points`, sorted by [`order_2d`], within `reference`.
fn sweep_2d(points: &[&[f64]], reference: &[f64]) -> f64 {
    let mut area = 0.0;
    let mut best_y = reference[1];
    for p in points.iter() {
        if p[1] < best_y {
            area += (reference[0] - p[0]) * (best_y - p[1]);
            best_y = p[1];
        }
    }
    area
}

/// The slicing of the general case for three objectives, with the slab kept in the sweep's
/// order as its points arrive instead of sorted anew for every slice: `O(n²)`, and bit for
/// bit the same volume (points the order cannot tell apart are equal bit for bit, so
/// their order changes no sum).
fn hv_3d(points: &mut [&[f64]], reference: &[f64]) -> f64 {
    points.sort_by(|a, b| a[2].total_cmp(&b[2]));
    let mut volume = 0.0;
    let mut slab: Vec<&[f64]> = Vec::with_capacity(points.len());
    for i in 0..points.len() {
        let p = &points[i][..2];
        let at = slab.partition_point(|q| order_2d(q, p) != Ordering::Greater);
        slab.insert(at, p);
        let top = if i + 1 < points.len() {
            points[i + 1][2]
        } else {
            reference[2]
        };
        let height = top - points[i][2];
        if height > 0.0 {
            volume += height * sweep_2d(&slab, &reference[..2]);
        }
    }
    volume
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The three-objective sweep gives bit for bit the volume of the general slicing, on
    /// random sets with repeated coordinates and duplicate points (ties in every order).
    #[test]
    fn three_objective_sweep_equals_the_general_slicing() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for case in 0..300 {
            let n = 1 + case % 60;
            let coarse = case % 3 == 0;
            let mut points: Vec<Vec<f64>> = (0..n)
                .map(|_| {
                    (0..3)
                        .map(|_| {
                            let v: f64 = rng.random();
                            if coarse {
                                (v * 4.0).floor() / 4.0
                            } else {
                                v
                            }
                        })
                        .collect()
                })
                .collect();
            if n > 2 {
                points[n - 1] = points[0].clone();
            }
            let reference = [1.1, 1.2, 1.05];
            let mut a: Vec<&[f64]> = points.iter().map(|p| p.as_slice()).collect();
            let mut b = a.clone();
            let (fast, general) = (hv_3d(&mut a, &reference), hv_slices(&mut b, &reference, 3));
            assert_eq!(
                fast.to_bits(),
                general.to_bits(),
                "case {case}: {fast} vs {general}"
            );
        }
    }
}
