//! SVG charts (plotters): line charts of spectra, scatter plots of fronts, bar charts of
//! sensitivity shares. Every chart is rendered to a string, then written atomically.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::CliError;

/// One named curve or point set.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// `(x, y)` points.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A series from parallel x and y slices.
    pub fn new(name: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        Series {
            name: name.into(),
            points: x.iter().copied().zip(y.iter().copied()).collect(),
        }
    }
}

/// How a chart draws its series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Lines.
    Lines,
    /// Markers.
    Points,
}

/// A 2-D chart.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Title.
    pub title: String,
    /// X-axis label with unit.
    pub x_label: String,
    /// Y-axis label with unit.
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// Lines or points.
    pub style: Style,
    /// The data.
    pub series: Vec<Series>,
}

/// Distinct colours for up to eight series.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn plot_error<E: std::fmt::Display>(e: E) -> CliError {
    CliError::Failure(format!("cannot draw chart: {e}"))
}

fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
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
        let pad = (hi - lo) * 0.05;
        (lo - pad, hi + pad)
    }
}

impl Chart {
    /// A line chart.
    pub fn lines(title: &str, x_label: &str, y_label: &str) -> Self {
        Chart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            style: Style::Lines,
            series: Vec::new(),
        }
    }

    /// Sets logarithmic axes.
    pub fn log(mut self, x: bool, y: bool) -> Self {
        self.log_x = x;
        self.log_y = y;
        self
    }

    /// Draws points instead of lines.
    pub fn points(mut self) -> Self {
        self.style = Style::Points;
        self
    }

    /// Adds a series.
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Renders to an SVG document. Points that cannot be drawn (non-finite, or ≤ 0 on a log
    /// axis) are skipped; log axes whose data span more than 14 decades are clipped to the
    /// top 14 so a near-zero tail does not flatten the curves.
    pub fn to_svg(&self) -> Result<String, CliError> {
        let ok = |&(x, y): &(f64, f64)| {
            x.is_finite() && y.is_finite() && (!self.log_x || x > 0.0) && (!self.log_y || y > 0.0)
        };
        let mut series: Vec<Series> = self
            .series
            .iter()
            .map(|s| Series {
                name: s.name.clone(),
                points: s.points.iter().copied().filter(ok).collect(),
            })
            .collect();
        let (x0, x1) = range(
            series.iter().flat_map(|s| s.points.iter().map(|p| p.0)),
            self.log_x,
        );
        let (mut y0, y1) = range(
            series.iter().flat_map(|s| s.points.iter().map(|p| p.1)),
            self.log_y,
        );
        if self.log_y && y1 / y0 > 1e14 {
            y0 = y1 * 1e-14;
            for s in &mut series {
                s.points.retain(|p| p.1 >= y0);
            }
        }
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (820, 520)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_error)?;
            match (self.log_x, self.log_y) {
                (false, false) => self.draw(&root, (x0..x1, y0..y1), &series)?,
                (true, false) => self.draw(&root, ((x0..x1).log_scale(), y0..y1), &series)?,
                (false, true) => self.draw(&root, (x0..x1, (y0..y1).log_scale()), &series)?,
                (true, true) => {
                    self.draw(&root, ((x0..x1).log_scale(), (y0..y1).log_scale()), &series)?
                }
            }
            root.present().map_err(plot_error)?;
        }
        Ok(svg)
    }

    fn draw<X, Y>(
        &self,
        root: &DrawingArea<SVGBackend, Shift>,
        (x, y): (X, Y),
        series: &[Series],
    ) -> Result<(), CliError>
    where
        X: plotters::coord::ranged1d::AsRangedCoord<Value = f64>,
        Y: plotters::coord::ranged1d::AsRangedCoord<Value = f64>,
        X::CoordDescType: plotters::coord::ranged1d::ValueFormatter<f64>,
        Y::CoordDescType: plotters::coord::ranged1d::ValueFormatter<f64>,
    {
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(78)
            .build_cartesian_2d(x, y)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 14))
            .y_label_formatter(&|v| format_tick(*v))
            .x_label_formatter(&|v| format_tick(*v))
            .draw()
            .map_err(plot_error)?;
        for (k, s) in series.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let drawn = match self.style {
                Style::Lines => chart
                    .draw_series(LineSeries::new(
                        s.points.iter().copied(),
                        color.stroke_width(2),
                    ))
                    .map_err(plot_error)?,
                Style::Points => chart
                    .draw_series(s.points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                    .map_err(plot_error)?,
            };
            drawn.label(s.name.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(3))
            });
        }
        if series.iter().any(|s| !s.name.is_empty()) {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.4))
                .label_font(("sans-serif", 14))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(plot_error)?;
        }
        Ok(())
    }
}

/// Compact tick labels: plain for moderate magnitudes, exponent form otherwise.
pub fn format_tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-2..1e5).contains(&a) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.1e}")
    }
}

/// A bar chart of values per category with a cumulative line on a second axis (Fig. 4).
pub fn bar_with_cumulative(
    title: &str,
    categories: &[String],
    values: &[f64],
    cumulative: &[f64],
    y_label: &str,
) -> Result<String, CliError> {
    let n = categories.len().max(1);
    let top = values.iter().copied().fold(0.0f64, f64::max).max(1e-12) * 1.1;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(70)
            .right_y_label_area_size(60)
            .build_cartesian_2d(0f64..n as f64, 0f64..top)
            .map_err(plot_error)?
            .set_secondary_coord(0f64..n as f64, 0f64..1.05f64);
        let names = categories.to_vec();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n + 1)
            .x_label_formatter(&|x| {
                let k = x.floor() as usize;
                if (x - x.floor() - 0.5).abs() < 0.26 || x.fract() == 0.0 {
                    names.get(k).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_desc(y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(plot_error)?;
        chart
            .configure_secondary_axes()
            .y_desc("cumulative share")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(plot_error)?;
        chart
            .draw_series(values.iter().enumerate().map(|(k, &v)| {
                Rectangle::new(
                    [(k as f64 + 0.15, 0.0), (k as f64 + 0.85, v)],
                    PALETTE[0].filled(),
                )
            }))
            .map_err(plot_error)?
            .label("share μ*/Σμ*")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], PALETTE[0].filled()));
        chart
            .draw_secondary_series(LineSeries::new(
                cumulative
                    .iter()
                    .enumerate()
                    .map(|(k, &c)| (k as f64 + 0.5, c)),
                PALETTE[1].stroke_width(2),
            ))
            .map_err(plot_error)?
            .label("cumulative")
            .legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], PALETTE[1].stroke_width(3))
            });
        chart
            .draw_secondary_series(
                cumulative
                    .iter()
                    .enumerate()
                    .map(|(k, &c)| Circle::new((k as f64 + 0.5, c), 4, PALETTE[1].filled())),
            )
            .map_err(plot_error)?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .position(SeriesLabelPosition::MiddleRight)
            .draw()
            .map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// A 3-D scatter of points `(x, y, z)` (the Pareto front of Fig. 9), highlighted points
/// drawn larger with their labels.
pub fn scatter3d(
    title: &str,
    labels: [&str; 3],
    points: &[[f64; 3]],
    highlighted: &[(String, [f64; 3])],
) -> Result<String, CliError> {
    let axis = |k: usize| {
        let (lo, hi) = range(
            points
                .iter()
                .chain(highlighted.iter().map(|h| &h.1))
                .map(|p| p[k]),
            false,
        );
        lo..hi
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 640)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(20)
            .build_cartesian_3d(axis(0), axis(2), axis(1))
            .map_err(plot_error)?;
        chart.with_projection(|mut p| {
            p.pitch = 0.35;
            p.yaw = 0.7;
            p.scale = 0.8;
            p.into_matrix()
        });
        chart
            .configure_axes()
            .label_style(("sans-serif", 12))
            .x_formatter(&|v| format_tick(*v))
            .y_formatter(&|v| format_tick(*v))
            .z_formatter(&|v| format_tick(*v))
            .draw()
            .map_err(plot_error)?;
        chart
            .draw_series(
                points
                    .iter()
                    .map(|p| Circle::new((p[0], p[2], p[1]), 3, PALETTE[0].filled())),
            )
            .map_err(plot_error)?
            .label(format!(
                "front: x {} · y {} · z {}",
                labels[0], labels[2], labels[1]
            ))
            .legend(|(x, y)| Circle::new((x + 8, y), 4, PALETTE[0].filled()));
        for (k, (name, p)) in highlighted.iter().enumerate() {
            let color = PALETTE[(k + 1) % PALETTE.len()];
            chart
                .draw_series(std::iter::once(Circle::new(
                    (p[0], p[2], p[1]),
                    7,
                    color.filled(),
                )))
                .map_err(plot_error)?
                .label(name.clone())
                .legend(move |(x, y)| Circle::new((x + 8, y), 5, color.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn charts_render_their_series() {
        let x: Vec<f64> = (1..50).map(|k| k as f64 * 0.5).collect();
        let y: Vec<f64> = x.iter().map(|v| 1.0 / (1.0 + v * v)).collect();
        let svg = Chart::lines("t", "f, Hz", "PSD")
            .log(true, true)
            .with(Series::new("a", &x, &y))
            .with(Series::new("b", &x, &[0.0; 49]))
            .to_svg()
            .unwrap();
        assert!(svg.contains("<svg") && svg.contains("polyline"));
        let bars = bar_with_cumulative(
            "s",
            &["a".into(), "b".into()],
            &[0.7, 0.3],
            &[0.7, 1.0],
            "share",
        )
        .unwrap();
        assert!(bars.contains("<rect"));
        let s3 = scatter3d(
            "p",
            ["a", "b", "c"],
            &[[1.0, 2.0, 3.0], [2.0, 1.0, 0.5]],
            &[("X1".into(), [1.0, 2.0, 3.0])],
        )
        .unwrap();
        assert!(s3.contains("<circle"));
    }
}
