//! Long time histories made readable: a short window of the signals (their shape) beside the
//! distribution of each signal over the whole record (how often each level occurs), on one
//! shared value axis, with the chart's reference lines drawn across both panels.

use plotters::prelude::*;

use hiirs_study::StudyError;

use super::{
    format_tick, plot_error, range, render_svg, Chart, Series, PALETTE, REFERENCE_COLOURS,
};

/// Bins of each distribution.
pub const BINS: usize = 40;

/// At most this many points per curve in the window.
const WINDOW_POINTS: usize = 4000;

/// The share (per cent of the finite values) of `values` in each of `bins` equal bins over
/// `[lo, hi]`; the top edge belongs to the last bin, values outside the span count in no bin.
pub fn histogram(values: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<f64> {
    let bins = bins.max(1);
    let mut counts = vec![0usize; bins];
    let mut finite = 0usize;
    let width = (hi - lo) / bins as f64;
    for &v in values.iter().filter(|v| v.is_finite()) {
        finite += 1;
        if width > 0.0 && v >= lo && v <= hi {
            let k = (((v - lo) / width) as usize).min(bins - 1);
            counts[k] += 1;
        }
    }
    let total = finite.max(1) as f64;
    counts.iter().map(|&c| 100.0 * c as f64 / total).collect()
}

/// The step outline of a histogram over `[lo, hi]` as `(share, level)` points, from share 0
/// at `lo` up each bin's edges to share 0 at `hi`.
fn outline(shares: &[f64], lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let width = (hi - lo) / shares.len().max(1) as f64;
    let mut points = vec![(0.0, lo)];
    for (k, &s) in shares.iter().enumerate() {
        let bottom = lo + k as f64 * width;
        points.push((s, bottom));
        points.push((s, bottom + width));
    }
    points.push((0.0, hi));
    points
}

/// The points of `s` with `x` in `[t0, t1]`, thinned to at most [`WINDOW_POINTS`].
fn in_window(s: &Series, (t0, t1): (f64, f64)) -> Series {
    let inside: Vec<(f64, f64)> = s
        .points
        .iter()
        .copied()
        .filter(|p| p.0 >= t0 && p.0 <= t1 && p.1.is_finite())
        .collect();
    let step = inside.len().div_ceil(WINDOW_POINTS).max(1);
    Series {
        name: s.name.clone(),
        points: inside.into_iter().step_by(step).collect(),
    }
}

/// Renders `chart` (time on x, linear axes) as two panels: its series between `window.0` and
/// `window.1`, and beside it the distribution of every series' values over the whole record
/// ([`histogram`] of [`BINS`] bins, drawn as step outlines in the series' colours), the value
/// axis shared and spanning all values and reference lines.
pub fn window_and_distribution(chart: &Chart, window: (f64, f64)) -> Result<String, StudyError> {
    let (y0, y1) = range(
        chart
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .filter(|y| y.is_finite())
            .chain(chart.drawable_references().map(|r| r.y)),
        false,
    );
    let windowed: Vec<Series> = chart.series.iter().map(|s| in_window(s, window)).collect();
    let shares: Vec<Vec<f64>> = chart
        .series
        .iter()
        .map(|s| {
            let values: Vec<f64> = s.points.iter().map(|p| p.1).collect();
            histogram(&values, y0, y1, BINS)
        })
        .collect();
    let left = Chart {
        title: format!("first {} s", format_tick(window.1 - window.0)),
        log_x: false,
        log_y: false,
        series: windowed.clone(),
        ..chart.clone()
    };
    render_svg((1120, 540), |root| {
        let root = root
            .titled(&chart.title, ("sans-serif", 22))
            .map_err(plot_error)?;
        let (time, distribution) = root.split_horizontally(770);
        left.draw(&time, (window.0..window.1, y0..y1), &windowed, window)?;
        draw_distribution(chart, &distribution, &shares, (y0, y1))
    })
}

/// The right panel: one step outline per series, the reference lines across it.
fn draw_distribution(
    chart: &Chart,
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    shares: &[Vec<f64>],
    (y0, y1): (f64, f64),
) -> Result<(), StudyError> {
    let top = shares
        .iter()
        .flatten()
        .copied()
        .fold(0.0, f64::max)
        .max(1e-9)
        * 1.1;
    let mut panel = ChartBuilder::on(area)
        .caption("distribution, whole record", ("sans-serif", 16))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..top, y0..y1)
        .map_err(plot_error)?;
    panel
        .configure_mesh()
        .x_desc("share of samples, %")
        .x_labels(4)
        .label_style(("sans-serif", 14))
        .x_label_formatter(&|v| format_tick(*v))
        .y_label_formatter(&|v| format_tick(*v))
        .draw()
        .map_err(plot_error)?;
    for (k, s) in shares.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        panel
            .draw_series(LineSeries::new(outline(s, y0, y1), color.stroke_width(2)))
            .map_err(plot_error)?;
    }
    for (k, r) in chart.drawable_references().enumerate() {
        let color = REFERENCE_COLOURS[k % REFERENCE_COLOURS.len()];
        panel
            .draw_series(DashedLineSeries::new(
                [(0.0, r.y), (top, r.y)],
                9,
                6,
                color.stroke_width(2),
            ))
            .map_err(plot_error)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::{check_draws_data, data_marks};

    #[test]
    fn histogram_shares_sum_to_the_values_inside() {
        let values = [0.0, 0.1, 0.5, 0.99, 1.0, 2.0, f64::NAN];
        let h = histogram(&values, 0.0, 1.0, 2);
        // Six finite values: four in [0, 0.5), the top edge in the last bin, 2.0 in none.
        assert_eq!(h.len(), 2);
        assert!((h[0] - 100.0 * 2.0 / 6.0).abs() < 1e-12, "{h:?}");
        assert!((h[1] - 100.0 * 3.0 / 6.0).abs() < 1e-12, "{h:?}");
        let o = outline(&h, 0.0, 1.0);
        assert_eq!(o.len(), 6);
        assert_eq!((o[1], o[4]), ((h[0], 0.0), (h[1], 1.0)));
    }

    #[test]
    fn the_window_and_the_distribution_draw_every_series() {
        let t: Vec<f64> = (0..6000).map(|k| k as f64 / 100.0).collect();
        let a: Vec<f64> = t.iter().map(|x| x.sin()).collect();
        let b: Vec<f64> = t.iter().map(|x| 0.5 * (3.0 * x).cos()).collect();
        let chart = Chart::lines("signals", "time, s", "value")
            .with(Series::new("a", &t, &a))
            .with(Series::new("b", &t, &b))
            .reference("limit", -2.0)
            .reference("static", 0.25);
        let svg = window_and_distribution(&chart, (0.0, 4.0)).unwrap();
        let m = data_marks(&svg);
        // 401 window points and the outline of 2·40 + 2 points per series.
        assert_eq!(m[0].line_points, 401 + 2 * BINS + 2);
        assert_eq!(m[1].line_points, 401 + 2 * BINS + 2);
        assert!(check_draws_data(&svg, 2, 400).is_ok());
        let texts: Vec<&str> = svg
            .split("<text")
            .skip(1)
            .filter_map(|t| Some(t[t.find('>')? + 1..t.find("</text>")?].trim()))
            .collect();
        for text in ["limit", "static", "first 4 s", "distribution, whole record"] {
            assert!(texts.contains(&text), "{text} missing: {texts:?}");
        }
        // The value axis reaches the lowest reference line.
        assert!(
            texts.contains(&"-2"),
            "no tick at the reference level: {texts:?}"
        );
    }
}
