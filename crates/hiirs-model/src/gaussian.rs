//! The Gaussian expectations of rectified and signed variables the equivalent-linear HIIRS
//! rests on (docs/model.md §10), for zero-mean jointly Gaussian `X, Y` of RMS `σx, σy` and
//! correlation `ρ`. Each is checked against a seeded Monte Carlo in
//! `tests/equivalent_expectations.rs`.

use std::f64::consts::{FRAC_2_PI, PI};

/// `E|X| = σ√(2/π)`.
pub fn mean_abs(sigma: f64) -> f64 {
    sigma * (2.0 / PI).sqrt()
}

/// `Var|X| = σ²(1 − 2/π)`.
pub fn var_abs(sigma: f64) -> f64 {
    sigma * sigma * (1.0 - FRAC_2_PI)
}

/// The arcsine law (Van Vleck): `E[sgn X sgn Y] = (2/π) asin ρ`.
pub fn sign_correlation(rho: f64) -> f64 {
    FRAC_2_PI * rho.clamp(-1.0, 1.0).asin()
}

/// `E|X||Y| = (2σxσy/π)(√(1 − ρ²) + ρ asin ρ)`.
pub fn mean_abs_product(sigma_x: f64, sigma_y: f64, rho: f64) -> f64 {
    let rho = rho.clamp(-1.0, 1.0);
    FRAC_2_PI * sigma_x * sigma_y * ((1.0 - rho * rho).sqrt() + rho * rho.asin())
}

/// `Cov(|X|, |Y|) = (2σxσy/π)(√(1 − ρ²) + ρ asin ρ − 1)`.
pub fn cov_abs(sigma_x: f64, sigma_y: f64, rho: f64) -> f64 {
    mean_abs_product(sigma_x, sigma_y, rho) - mean_abs(sigma_x) * mean_abs(sigma_y)
}

/// Coulomb friction's equivalent gain, `E[sgn(V) V]/E[V²] = √(2/π)/σ`.
pub fn coulomb_gain(sigma: f64) -> f64 {
    (2.0 / PI).sqrt() / sigma
}

/// The first term of Stein's lemma for `sgn(a)|b|`: `2 f_a(0) E[|b| | a = 0] =
/// (2/π)(σ_b/σ_a)√(1 − ρ_ab²)`, so that `E[sgn(a)|b| c] = Cov(a, c) ·` this `+ Cov(b, c) ·`
/// [`sign_correlation`]`(ρ_ab)`.
pub fn signed_abs_gain(sigma_a: f64, sigma_b: f64, rho: f64) -> f64 {
    let rho = rho.clamp(-1.0, 1.0);
    FRAC_2_PI * sigma_b / sigma_a * (1.0 - rho * rho).sqrt()
}

/// The standard normal distribution function `Φ(z) = P(Z ≤ z)`, by the complementary error
/// function (musl's, through the `libm` crate: rational approximations and one exponential,
/// within an ulp; the equivalent model's oil balance evaluates it at every step of its root).
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// The standard normal density `φ(z)`.
pub fn normal_pdf(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * PI).sqrt()
}

/// The shortfall beyond `z` of a standard normal `Z`, `E[(Z − z)⁺] = φ(z) − z(1 − Φ(z))`
/// (the unit normal loss function): the mean flow a suction chamber cannot draw when its
/// pressure is clipped at a floor `z` standard deviations below its mean (docs/model.md §10).
pub fn shortfall(z: f64) -> f64 {
    (normal_pdf(z) - z * normal_cdf(-z)).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Φ` against an independent implementation of the complementary error function
    /// (puruspe's Chebyshev expansion) from the far lower tail to the upper, within 1e-13
    /// relative: the tails are where the shortfall and the accumulators' filling share are
    /// read. At `z = 0` it is exactly 1/2, and `Φ(z) + Φ(−z) = 1`.
    #[test]
    fn the_normal_distribution_function_agrees_with_an_independent_erfc() {
        for k in -300..=300 {
            let z = f64::from(k) * 0.05;
            let reference = 0.5 * puruspe::erfc(-z / std::f64::consts::SQRT_2);
            let ours = normal_cdf(z);
            assert!(
                (ours - reference).abs() <= 1e-13 * reference,
                "Phi({z}) = {ours}, reference {reference}"
            );
            assert!((ours + normal_cdf(-z) - 1.0).abs() <= 2e-16, "z = {z}");
        }
        assert_eq!(normal_cdf(0.0), 0.5);
    }
}
