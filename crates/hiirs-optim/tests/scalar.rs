//! Brent's bounded scalar minimiser.

use hiirs_optim::minimize_scalar;

#[test]
fn brent_finds_known_minima() {
    let r = minimize_scalar(|x| (x - 1.234).powi(2) + 0.5, -10.0, 10.0, 1e-10).unwrap();
    assert!(r.converged);
    assert!((r.x - 1.234).abs() < 1e-8, "{r:?}");
    assert!((r.fx - 0.5).abs() < 1e-15);
    // cos has its minimum at pi on [2, 4].
    let r = minimize_scalar(f64::cos, 2.0, 4.0, 1e-10).unwrap();
    assert!((r.x - std::f64::consts::PI).abs() < 1e-7, "{r:?}");
    assert!(r.evaluations < 50, "{r:?}");
}

#[test]
fn brent_handles_a_minimum_at_the_bound() {
    let r = minimize_scalar(|x| x, 0.0, 1.0, 1e-9).unwrap();
    assert!(r.x < 1e-6, "{r:?}");
}

#[test]
fn brent_rejects_bad_input() {
    assert!(minimize_scalar(|x| x * x, 1.0, 1.0, 1e-6).is_err());
    assert!(minimize_scalar(|x| x * x, 2.0, 1.0, 1e-6).is_err());
    assert!(minimize_scalar(|x| x * x, f64::NEG_INFINITY, 1.0, 1e-6).is_err());
    assert!(minimize_scalar(|x| x * x, 0.0, 1.0, 0.0).is_err());
    let err = minimize_scalar(|_| f64::NAN, 0.0, 1.0, 1e-6).unwrap_err();
    assert!(err.to_string().contains("NaN"), "{err}");
}
