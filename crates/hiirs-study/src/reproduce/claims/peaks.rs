//! Peaks of a spectrum: the resonances the paper's figures point at.

/// Peaks `(frequency, value)` of a curve within `[lo, hi]`: local maxima standing at
/// least 5 % above the lower of the valleys that separate them from their neighbours, and
/// at least 1e-3 of the largest value in the band.
pub fn peaks(f: &[f64], y: &[f64], lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let n = f.len().min(y.len());
    let band: Vec<usize> = (0..n).filter(|&k| f[k] >= lo && f[k] <= hi).collect();
    let (Some(&first), Some(&last)) = (band.first(), band.last()) else {
        return Vec::new();
    };
    if band.len() < 3 {
        return Vec::new();
    }
    let top = band.iter().map(|&k| y[k]).fold(0.0f64, f64::max);
    let maxima: Vec<usize> = band
        .windows(3)
        .filter(|w| y[w[1]] > y[w[0]] && y[w[1]] >= y[w[2]])
        .map(|w| w[1])
        .collect();
    let min_between = |a: usize, b: usize| (a..=b).map(|k| y[k]).fold(f64::INFINITY, f64::min);
    maxima
        .iter()
        .enumerate()
        .filter(|&(i, &k)| {
            let left = min_between(if i == 0 { first } else { maxima[i - 1] }, k);
            let right_end = maxima.get(i + 1).copied().unwrap_or(last);
            let valley = left.max(min_between(k, right_end));
            y[k] >= 1e-3 * top && y[k] >= 1.05 * valley
        })
        .map(|(_, &k)| (f[k], y[k]))
        .collect()
}

/// The first peak of a curve within `[lo, hi]`, if any.
pub fn first_peak(f: &[f64], y: &[f64], lo: f64, hi: f64) -> Option<(f64, f64)> {
    peaks(f, y, lo, hi).first().copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lorentzian(x: f64, centre: f64, width: f64) -> f64 {
        1.0 / (1.0 + ((x - centre) / width).powi(2))
    }

    #[test]
    fn peaks_of_two_resonances() {
        let f: Vec<f64> = (1..2000).map(|k| k as f64 * 0.01).collect();
        let y: Vec<f64> = f
            .iter()
            .map(|&x| lorentzian(x, 1.2, 0.1) + 0.5 * lorentzian(x, 10.0, 0.5))
            .collect();
        let p = peaks(&f, &y, 0.5, 20.0);
        assert_eq!(p.len(), 2, "{p:?}");
        assert!((p[0].0 - 1.2).abs() < 0.02 && (p[1].0 - 10.0).abs() < 0.05);
    }

    #[test]
    fn a_ripple_of_less_than_five_percent_is_not_a_peak() {
        let f: Vec<f64> = (1..2000).map(|k| k as f64 * 0.01).collect();
        let y: Vec<f64> = f
            .iter()
            .map(|&x| lorentzian(x, 1.2, 0.1) + 0.2 + 0.002 * (40.0 * x).sin())
            .collect();
        let p = peaks(&f, &y, 0.5, 20.0);
        assert_eq!(p.len(), 1, "{p:?}");
        assert!((p[0].0 - 1.2).abs() < 0.05, "{p:?}");
    }

    #[test]
    fn a_monotone_curve_has_no_peak_and_the_band_limits_the_search() {
        let f: Vec<f64> = (1..500).map(|k| k as f64 * 0.05).collect();
        let falling: Vec<f64> = f.iter().map(|&x| 1.0 / x).collect();
        assert!(peaks(&f, &falling, 0.5, 20.0).is_empty());
        let y: Vec<f64> = f.iter().map(|&x| lorentzian(x, 3.6, 0.2)).collect();
        assert!(peaks(&f, &y, 5.0, 20.0).is_empty());
        let p = first_peak(&f, &y, 0.5, 20.0).expect("the resonance");
        assert!((p.0 - 3.6).abs() < 0.03, "{p:?}");
    }
}
