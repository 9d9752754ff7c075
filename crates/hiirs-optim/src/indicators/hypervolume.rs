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
        _ => {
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
    }
}

fn hv_2d(points: &mut [&[f64]], reference: &[f64]) -> f64 {
    points.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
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
