//! Charts of the report that the shared [`crate::plot`] module does not provide: grouped
//! bars (Figs. 5 and 11d).

use plotters::prelude::*;

use crate::plot::{format_tick, PALETTE};
use crate::CliError;

fn chart_error<E: std::fmt::Display>(e: E) -> CliError {
    CliError::Failure(format!("cannot draw chart: {e}"))
}

/// Grouped bars: one group per category, one bar per series (non-finite values are drawn
/// as missing bars).
pub fn grouped_bars(
    title: &str,
    categories: &[String],
    series: &[(String, Vec<f64>)],
    y_label: &str,
) -> Result<String, CliError> {
    let n = categories.len().max(1);
    let m = series.len().max(1);
    let top = series
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max)
        .max(1e-12)
        * 1.15;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(chart_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(78)
            .build_cartesian_2d(0f64..n as f64, 0f64..top)
            .map_err(chart_error)?;
        let names = categories.to_vec();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(2 * n + 1)
            .x_label_formatter(&|x| {
                let k = x.floor() as usize;
                if (x - x.floor() - 0.5).abs() < 0.01 {
                    names.get(k).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_label_formatter(&|v| format_tick(*v))
            .y_desc(y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(chart_error)?;
        let width = 0.8 / m as f64;
        for (s, (name, values)) in series.iter().enumerate() {
            let color = PALETTE[s % PALETTE.len()];
            chart
                .draw_series(
                    values
                        .iter()
                        .enumerate()
                        .filter(|(_, v)| v.is_finite())
                        .map(|(k, &v)| {
                            let x0 = k as f64 + 0.1 + s as f64 * width;
                            Rectangle::new([(x0, 0.0), (x0 + width * 0.9, v)], color.filled())
                        }),
                )
                .map_err(chart_error)?
                .label(name.clone())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 14, y + 5)], color.filled())
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(chart_error)?;
        root.present().map_err(chart_error)?;
    }
    Ok(svg)
}

/// Fig. 4: our and the paper's sensitivity shares per parameter (bars), with both
/// cumulative shares (lines, right axis), parameters in our rank order.
pub fn shares_with_cumulative(
    title: &str,
    categories: &[String],
    ours: &[f64],
    paper: &[f64],
) -> Result<String, CliError> {
    let n = categories.len().max(1);
    let cumulative = |v: &[f64]| {
        let total: f64 = v.iter().filter(|x| x.is_finite()).sum::<f64>().max(1e-300);
        v.iter()
            .scan(0.0, |acc, x| {
                *acc += x / total;
                Some(*acc)
            })
            .collect::<Vec<f64>>()
    };
    let top = ours
        .iter()
        .chain(paper)
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max)
        .max(1e-12)
        * 1.1;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(chart_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(70)
            .right_y_label_area_size(60)
            .build_cartesian_2d(0f64..n as f64, 0f64..top)
            .map_err(chart_error)?
            .set_secondary_coord(0f64..n as f64, 0f64..1.05f64);
        let names = categories.to_vec();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(2 * n + 1)
            .x_label_formatter(&|x| {
                let k = x.floor() as usize;
                if (x - x.floor() - 0.5).abs() < 0.01 {
                    names.get(k).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_desc("sensitivity μ*/Σμ*")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(chart_error)?;
        chart
            .configure_secondary_axes()
            .y_desc("cumulative share")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(chart_error)?;
        for (s, (name, values, offset)) in [("ours", ours, 0.12), ("paper", paper, 0.5)]
            .into_iter()
            .enumerate()
        {
            let color = PALETTE[s];
            chart
                .draw_series(
                    values
                        .iter()
                        .enumerate()
                        .filter(|(_, v)| v.is_finite())
                        .map(|(k, &v)| {
                            let x0 = k as f64 + offset;
                            Rectangle::new([(x0, 0.0), (x0 + 0.36, v)], color.filled())
                        }),
                )
                .map_err(chart_error)?
                .label(format!("share ({name})"))
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 14, y + 5)], color.filled())
                });
        }
        for (s, (name, values)) in [("ours", ours), ("paper", paper)].into_iter().enumerate() {
            let color = PALETTE[s + 2];
            let c = cumulative(values);
            chart
                .draw_secondary_series(LineSeries::new(
                    c.iter().enumerate().map(|(k, &v)| (k as f64 + 0.5, v)),
                    color.stroke_width(2),
                ))
                .map_err(chart_error)?
                .label(format!("cumulative ({name})"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(3))
                });
            chart
                .draw_secondary_series(
                    c.iter()
                        .enumerate()
                        .map(|(k, &v)| Circle::new((k as f64 + 0.5, v), 3, color.filled())),
                )
                .map_err(chart_error)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::MiddleRight)
            .draw()
            .map_err(chart_error)?;
        root.present().map_err(chart_error)?;
    }
    Ok(svg)
}

/// A 2-D scatter of the front with highlighted, labelled points drawn larger (Fig. 10).
pub fn scatter2d(
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[(f64, f64)],
    highlighted: &[(String, (f64, f64))],
) -> Result<String, CliError> {
    let all = || points.iter().chain(highlighted.iter().map(|h| &h.1));
    let span = |v: Vec<f64>| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !(lo.is_finite() && hi.is_finite()) {
            return 0.0..1.0;
        }
        let pad = if hi > lo {
            (hi - lo) * 0.06
        } else {
            lo.abs().max(1.0) * 0.05
        };
        (lo - pad)..(hi + pad)
    };
    let xs = span(all().map(|p| p.0).filter(|v| v.is_finite()).collect());
    let ys = span(all().map(|p| p.1).filter(|v| v.is_finite()).collect());
    // The legend goes into the corner with the fewest points.
    let corner = |right: bool, top: bool| {
        let fx = |x: f64| (x - xs.start) / (xs.end - xs.start);
        let fy = |y: f64| (y - ys.start) / (ys.end - ys.start);
        all()
            .filter(|p| {
                let (u, v) = (fx(p.0), fy(p.1));
                (if right { u > 0.7 } else { u < 0.3 }) && (if top { v > 0.72 } else { v < 0.28 })
            })
            .count()
    };
    let position = [
        (SeriesLabelPosition::UpperRight, corner(true, true)),
        (SeriesLabelPosition::LowerRight, corner(true, false)),
        (SeriesLabelPosition::UpperLeft, corner(false, true)),
        (SeriesLabelPosition::LowerLeft, corner(false, false)),
    ]
    .into_iter()
    .min_by_key(|(_, n)| *n)
    .map(|(p, _)| p)
    .unwrap_or(SeriesLabelPosition::UpperRight);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(chart_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(78)
            .build_cartesian_2d(xs, ys)
            .map_err(chart_error)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_label_formatter(&|v| format_tick(*v))
            .y_label_formatter(&|v| format_tick(*v))
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(chart_error)?;
        chart
            .draw_series(
                points
                    .iter()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .map(|&p| Circle::new(p, 3, PALETTE[0].filled())),
            )
            .map_err(chart_error)?
            .label("front")
            .legend(|(x, y)| Circle::new((x + 8, y), 3, PALETTE[0].filled()));
        for (k, (name, p)) in highlighted.iter().enumerate() {
            let color = PALETTE[(k + 1) % PALETTE.len()];
            chart
                .draw_series(std::iter::once(Circle::new(*p, 7, color.filled())))
                .map_err(chart_error)?
                .label(name.clone())
                .legend(move |(x, y)| Circle::new((x + 8, y), 6, color.filled()));
            chart
                .draw_series(std::iter::once(Text::new(
                    name.clone(),
                    (p.0, p.1),
                    ("sans-serif", 15).into_font(),
                )))
                .map_err(chart_error)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 14))
            .position(position)
            .draw()
            .map_err(chart_error)?;
        root.present().map_err(chart_error)?;
    }
    Ok(svg)
}
