//! J3's rectified mean square `E[(|X| + |Y|)²]` of two zero-mean jointly Gaussian motor
//! flows (docs/model.md §5): closed forms at ρ = 0 and ρ = ±1, and Monte Carlo elsewhere.

use std::f64::consts::PI;

use hiirs_spectra::evaluate::rectified_mean_square;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

/// Independent flows: `E|X||Y| = E|X|·E|Y| = (σx√(2/π))(σy√(2/π)) = 2σxσy/π`.
#[test]
fn uncorrelated_flows_give_the_product_of_mean_absolute_values() {
    for (sx, sy) in [(1.0, 1.0), (2.5, 0.3), (1e-5, 4e-6)] {
        let expected = sx * sx + sy * sy + 2.0 * (2.0 * sx * sy / PI);
        let got = rectified_mean_square(sx, sy, 0.0);
        assert!(close(got, expected, 1e-14), "{got} vs {expected}");
    }
}

/// Fully (anti-)correlated flows: `Y = ±(σy/σx) X`, so `|X| + |Y| = (σx + σy)|Z|` and the mean
/// square is `(σx + σy)²` for ρ = +1 and ρ = −1 alike (the rectifiers undo the sign).
#[test]
fn fully_correlated_flows_add_their_rms_values() {
    for (sx, sy) in [(1.0, 1.0), (2.5, 0.3), (1e-5, 4e-6)] {
        let expected = (sx + sy) * (sx + sy);
        for rho in [1.0, -1.0] {
            let got = rectified_mean_square(sx, sy, rho);
            assert!(close(got, expected, 1e-14), "ρ {rho}: {got} vs {expected}");
        }
    }
}

/// Monte Carlo: 400,000 seeded draws of `(X, Y)` with `Y = σy(ρZ₁ + √(1−ρ²)Z₂)` per ρ; the
/// closed form must lie within 4.5 standard errors of the sample mean of `(|X| + |Y|)²`
/// (probability of a false failure over the eight cases < 1e-4). With these draws the
/// separate-motor figure `σx² + σy²` is over 100 standard errors away, and the
/// fully-correlated `(σx + σy)²` over 20 for |ρ| ≤ 0.8, so the test resolves the cross term.
#[test]
fn closed_form_agrees_with_monte_carlo_for_correlated_gaussians() {
    let (sx, sy) = (1.3, 0.4);
    let n = 400_000;
    let mut rng = ChaCha8Rng::seed_from_u64(2023);
    for rho in [-0.95f64, -0.6, -0.2, 0.0, 0.3, 0.5, 0.8, 0.99] {
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let z1: f64 = StandardNormal.sample(&mut rng);
            let z2: f64 = StandardNormal.sample(&mut rng);
            let x = sx * z1;
            let y = sy * (rho * z1 + (1.0 - rho * rho).sqrt() * z2);
            let m = (x.abs() + y.abs()).powi(2);
            sum += m;
            sum2 += m * m;
        }
        let mean = sum / n as f64;
        let se = ((sum2 / n as f64 - mean * mean) / (n as f64 - 1.0)).sqrt();
        let formula = rectified_mean_square(sx, sy, rho);
        eprintln!(
            "ρ {rho:+.2}: MC {mean:.5} ± {se:.5}, formula {formula:.5} ({:+.2} SE)",
            (formula - mean) / se
        );
        assert!(
            (formula - mean).abs() < 4.5 * se,
            "ρ {rho}: formula {formula} vs MC {mean} ± {se}"
        );
        assert!((mean - (sx * sx + sy * sy)) / se > 100.0);
        if rho.abs() <= 0.8 {
            assert!(((sx + sy).powi(2) - mean) / se > 20.0);
        }
    }
}

/// The rectified cross term depends on |ρ| only (flipping one flow's sign changes nothing
/// after the rectifier) and grows with |ρ|.
#[test]
fn rectified_mean_square_is_even_and_increasing_in_the_correlation() {
    let (sx, sy) = (0.7, 1.9);
    let mut last = 0.0;
    for k in 0..=20 {
        let rho = k as f64 / 20.0;
        let up = rectified_mean_square(sx, sy, rho);
        let down = rectified_mean_square(sx, sy, -rho);
        assert!(close(up, down, 1e-14), "ρ ±{rho}: {up} vs {down}");
        assert!(up > last);
        last = up;
    }
}
