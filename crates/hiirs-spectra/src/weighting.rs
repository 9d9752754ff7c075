//! Frequency weightings of ride comfort, as printed with Eq. 21 of the paper: `w_k` for the
//! vertical (bounce) acceleration and `w_e` for the roll acceleration, with the axis factors
//! `k_b = 1`, `k_r = 0.63` (docs/model.md §3).

/// Bounce weighting factor `k_b`.
pub const BOUNCE_FACTOR: f64 = 1.0;
/// Roll weighting factor `k_r`.
pub const ROLL_FACTOR: f64 = 0.63;

/// Frequencies (Hz) where the piecewise weightings have kinks; the quadrature puts panel
/// boundaries there.
pub const BREAKPOINTS: [f64; 4] = [1.0, 2.0, 4.0, 12.5];

/// The paper's piecewise `w_k(f)` (vertical). Below 0.5 Hz and above 80 Hz the end values
/// are continued.
pub fn bounce_weighting(f: f64) -> f64 {
    if f < 2.0 {
        0.5
    } else if f < 4.0 {
        f / 4.0
    } else if f < 12.5 {
        1.0
    } else {
        12.5 / f
    }
}

/// The paper's piecewise `w_e(f)` (rotational).
pub fn roll_weighting(f: f64) -> f64 {
    if f < 1.0 {
        1.0
    } else {
        1.0 / f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weightings_are_continuous_at_their_breakpoints() {
        for f in BREAKPOINTS {
            let e = 1e-9;
            assert!((bounce_weighting(f - e) - bounce_weighting(f + e)).abs() < 1e-8);
            assert!((roll_weighting(f - e) - roll_weighting(f + e)).abs() < 1e-8);
        }
        assert_eq!(bounce_weighting(0.7), 0.5);
        assert_eq!(bounce_weighting(8.0), 1.0);
        assert!((bounce_weighting(25.0) - 0.5).abs() < 1e-15);
        assert!((roll_weighting(4.0) - 0.25).abs() < 1e-15);
    }
}
