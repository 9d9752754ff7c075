//! The scales of the charts: the span of an axis from its data.

/// The span of `values` padded by 5 % ([`padded_range`]): the axes of most charts.
pub(super) fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    padded_range(values, log, 0.05)
}

/// The span of `values` (NaN ignored; with an infinite value, or none, a default range),
/// widened on a linear axis by `pad` of its width on either side (a single value by ±5 % of
/// its magnitude, at least ±0.05), on a log axis by 5 % at the top.
pub(super) fn padded_range(values: impl Iterator<Item = f64>, log: bool, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return if log { (1e-3, 1.0) } else { (0.0, 1.0) };
    }
    if log {
        if hi <= lo {
            return (lo / 2.0, hi * 2.0);
        }
        (lo, hi * 1.05)
    } else {
        if hi <= lo {
            let pad = lo.abs().max(1.0) * 0.05;
            return (lo - pad, hi + pad);
        }
        let pad = (hi - lo) * pad;
        (lo - pad, hi + pad)
    }
}
