use crate::OptimError;

fn check(approximation: &[Vec<f64>], reference: &[Vec<f64>]) -> Result<(), OptimError> {
    if approximation.is_empty() || reference.is_empty() {
        return Err(OptimError::InvalidInput(
            "IGD needs a non-empty approximation and reference set".into(),
        ));
    }
    let d = reference[0].len();
    if approximation.iter().chain(reference).any(|p| p.len() != d) {
        return Err(OptimError::InvalidInput(
            "IGD points have different dimensions".into(),
        ));
    }
    Ok(())
}

/// Inverted generational distance (Coello Coello & Reyes Sierra 2004): the mean, over the
/// reference set `reference` (samples of the true front), of the Euclidean distance to the
/// nearest point of `approximation`. Zero when the approximation contains the reference set.
pub fn igd(approximation: &[Vec<f64>], reference: &[Vec<f64>]) -> Result<f64, OptimError> {
    check(approximation, reference)?;
    Ok(mean_min(approximation, reference, |a, z| {
        a.iter().zip(z).map(|(x, y)| (x - y) * (x - y)).sum::<f64>()
    }))
}

/// IGD+ (Ishibuchi, Masuda, Tanigaki & Nojima 2015): as [`igd`] but with the
/// dominance-compliant distance `sqrt(sum(max(a_i - z_i, 0)²))` from reference point `z` to
/// approximation point `a` (minimisation), weakly Pareto compliant.
pub fn igd_plus(approximation: &[Vec<f64>], reference: &[Vec<f64>]) -> Result<f64, OptimError> {
    check(approximation, reference)?;
    Ok(mean_min(approximation, reference, |a, z| {
        a.iter()
            .zip(z)
            .map(|(x, y)| (x - y).max(0.0).powi(2))
            .sum::<f64>()
    }))
}

fn mean_min(
    approximation: &[Vec<f64>],
    reference: &[Vec<f64>],
    squared_distance: impl Fn(&[f64], &[f64]) -> f64,
) -> f64 {
    let total: f64 = reference
        .iter()
        .map(|z| {
            approximation
                .iter()
                .map(|a| squared_distance(a, z))
                .fold(f64::INFINITY, f64::min)
                .sqrt()
        })
        .sum();
    total / reference.len() as f64
}
