//! SVG charts (plotters), the one chart module of the commands and the report: line and
//! point charts ([`Chart`], e.g. spectra), grouped bars with optional lines on a secondary
//! axis ([`BarChart`], e.g. sensitivity shares, power), 2-D and 3-D scatters of fronts with
//! highlighted points ([`scatter2d`], [`scatter3d`]), and a short window of time histories
//! beside their distribution over the whole record ([`distribution`]). Line charts take
//! dashed horizontal reference lines ([`Chart::reference`], e.g. limit pressures). Every
//! chart is rendered to a string, then written atomically.

pub mod distribution;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use hiirs_study::StudyError;

/// Where a chart's legend goes ([`BarChart::legend`]).
pub use plotters::chart::SeriesLabelPosition;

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
    /// The first `n` series as lines (e.g. limits), the others as markers (e.g. designs).
    LinesThenPoints(usize),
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
    /// Horizontal reference lines, dashed, each with its legend entry.
    pub references: Vec<Reference>,
}

/// A horizontal reference line of a [`Chart`]: a level such as a limit or a static value.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Legend text.
    pub name: String,
    /// The level, in the units of the y axis.
    pub y: f64,
}

/// Colours of the reference lines (none of them a [`PALETTE`] colour, so that
/// [`data_marks`] does not count them as data,
/// and none black like the axes).
pub const REFERENCE_COLOURS: [RGBColor; 3] = [
    RGBColor(64, 64, 64),
    RGBColor(188, 189, 34),
    RGBColor(127, 127, 127),
];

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

fn plot_error<E: std::fmt::Display>(e: E) -> StudyError {
    StudyError::Numerical(format!("cannot draw chart: {e}"))
}

fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    padded_range(values, log, 0.05)
}

/// The span of `values` (NaN ignored; with an infinite value, or none, a default range),
/// widened on a linear axis by `pad` of its width on either side (a single value by ±5 % of
/// its magnitude, at least ±0.05), on a log axis by 5 % at the top.
fn padded_range(values: impl Iterator<Item = f64>, log: bool, pad: f64) -> (f64, f64) {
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
            references: Vec::new(),
        }
    }

    /// Adds a dashed horizontal reference line at `y` (non-finite levels are not drawn).
    pub fn reference(mut self, name: impl Into<String>, y: f64) -> Self {
        self.references.push(Reference {
            name: name.into(),
            y,
        });
        self
    }

    /// The levels of the reference lines that can be drawn (finite, and > 0 on a log y axis).
    fn drawable_references(&self) -> impl Iterator<Item = &Reference> {
        self.references
            .iter()
            .filter(move |r| r.y.is_finite() && (!self.log_y || r.y > 0.0))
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
    pub fn to_svg(&self) -> Result<String, StudyError> {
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
            series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .chain(self.drawable_references().map(|r| r.y)),
            self.log_y,
        );
        if self.log_y && y1 / y0 > 1e14 {
            y0 = y1 * 1e-14;
            for s in &mut series {
                s.points.retain(|p| p.1 >= y0);
            }
        }
        render_svg((820, 520), |root| {
            match (self.log_x, self.log_y) {
                (false, false) => self.draw(root, (x0..x1, y0..y1), &series, (x0, x1))?,
                (true, false) => {
                    self.draw(root, ((x0..x1).log_scale(), y0..y1), &series, (x0, x1))?
                }
                (false, true) => {
                    self.draw(root, (x0..x1, (y0..y1).log_scale()), &series, (x0, x1))?
                }
                (true, true) => self.draw(
                    root,
                    ((x0..x1).log_scale(), (y0..y1).log_scale()),
                    &series,
                    (x0, x1),
                )?,
            }
            Ok(())
        })
    }

    /// Draws the axes, `series` and the reference lines (across `x_span`) on `root`.
    fn draw<X, Y>(
        &self,
        root: &DrawingArea<SVGBackend, Shift>,
        (x, y): (X, Y),
        series: &[Series],
        x_span: (f64, f64),
    ) -> Result<(), StudyError>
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
            let drawn =
                match self.style {
                    Style::Lines => chart.draw_series(LineSeries::new(
                        s.points.iter().copied(),
                        color.stroke_width(2),
                    )),
                    Style::LinesThenPoints(n) if k < n => chart.draw_series(LineSeries::new(
                        s.points.iter().copied(),
                        color.stroke_width(2),
                    )),
                    Style::Points => chart
                        .draw_series(s.points.iter().map(|&p| Circle::new(p, 3, color.filled()))),
                    Style::LinesThenPoints(_) => chart
                        .draw_series(s.points.iter().map(|&p| Circle::new(p, 5, color.filled()))),
                }
                .map_err(plot_error)?
                .label(s.name.clone());
            // Designs drawn among lines get a marker swatch, so that they read as points.
            if matches!(self.style, Style::LinesThenPoints(n) if k >= n) {
                drawn.legend(move |(x, y)| Circle::new((x + 9, y), 5, color.filled()));
            } else {
                drawn.legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(3))
                });
            }
        }
        for (k, r) in self.drawable_references().enumerate() {
            let color = REFERENCE_COLOURS[k % REFERENCE_COLOURS.len()];
            chart
                .draw_series(DashedLineSeries::new(
                    [(x_span.0, r.y), (x_span.1, r.y)],
                    9,
                    6,
                    color.stroke_width(2),
                ))
                .map_err(plot_error)?
                .label(r.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
        }
        if series.iter().any(|s| !s.name.is_empty()) || !self.references.is_empty() {
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 14)?;
        }
        Ok(())
    }
}

/// Compact tick labels: plain for moderate magnitudes, exponent form otherwise
/// ([`crate::format::tick`]).
pub use crate::format::tick as format_tick;

/// Renders `draw` on a white SVG canvas of `size` pixels and returns the document.
fn render_svg(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> Result<(), StudyError>,
) -> Result<String, StudyError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        draw(&root)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// Draws the legend of the series labelled so far, on a translucent white box, in
/// `font_size` (14 for the 2-D charts, 12 for the denser 3-D scatter).
fn draw_legend<'a, 'b: 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, SVGBackend<'b>, CT>,
    position: SeriesLabelPosition,
    font_size: u32,
) -> Result<(), StudyError> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", font_size))
        .position(position)
        .draw()
        .map_err(plot_error)
}

/// A bar chart over categories: per category a group of side-by-side bars, one per bar
/// series, each series in its own [`PALETTE`] colour; optionally lines with markers (one
/// point per category, at the group's centre) on a secondary y axis from 0 to 1.05, e.g.
/// cumulative shares ([`cumulative_shares`]). Non-finite values are left out; the y axis
/// starts at 0, or lower when a value is negative.
#[derive(Debug, Clone)]
pub struct BarChart {
    /// Title.
    pub title: String,
    /// One label per group of bars, left to right.
    pub categories: Vec<String>,
    /// Y-axis label with unit.
    pub y_label: String,
    /// Bar series: legend text and one value per category.
    pub bars: Vec<(String, Vec<f64>)>,
    /// Lines on the secondary axis: legend text and one value per category. Their colours
    /// follow those of the bars.
    pub lines: Vec<(String, Vec<f64>)>,
    /// Secondary y-axis label (drawn only with lines).
    pub secondary_label: String,
    /// Where the legend goes.
    pub legend: SeriesLabelPosition,
}

impl BarChart {
    /// An empty bar chart with the legend at the upper right.
    pub fn new(title: &str, categories: &[String], y_label: &str) -> Self {
        BarChart {
            title: title.into(),
            categories: categories.to_vec(),
            y_label: y_label.into(),
            bars: Vec::new(),
            lines: Vec::new(),
            secondary_label: String::new(),
            legend: SeriesLabelPosition::UpperRight,
        }
    }

    /// Adds a bar series.
    pub fn bars(mut self, name: impl Into<String>, values: &[f64]) -> Self {
        self.bars.push((name.into(), values.to_vec()));
        self
    }

    /// Adds a line with markers on the secondary axis labelled `axis_label`.
    pub fn line(mut self, name: impl Into<String>, values: &[f64], axis_label: &str) -> Self {
        self.lines.push((name.into(), values.to_vec()));
        self.secondary_label = axis_label.into();
        self
    }

    /// Moves the legend.
    pub fn legend(mut self, position: SeriesLabelPosition) -> Self {
        self.legend = position;
        self
    }

    /// Renders to an SVG document.
    pub fn to_svg(&self) -> Result<String, StudyError> {
        let n = self.categories.len().max(1) as f64;
        let finite = || {
            self.bars
                .iter()
                .flat_map(|(_, v)| v.iter().copied())
                .filter(|v| v.is_finite())
        };
        let top = finite().fold(0.0f64, f64::max).max(1e-12) * 1.15;
        let bottom = finite().fold(0.0f64, f64::min);
        render_svg((820, 520), |root| {
            let mut builder = ChartBuilder::on(root);
            builder
                .caption(&self.title, ("sans-serif", 22))
                .margin(14)
                .x_label_area_size(48)
                .y_label_area_size(78);
            if self.lines.is_empty() {
                let mut chart = builder
                    .build_cartesian_2d(0f64..n, bottom..top)
                    .map_err(plot_error)?;
                self.draw_bars(&mut chart)?;
                draw_legend(&mut chart, self.legend.clone(), 14)?;
            } else {
                let mut chart = builder
                    .right_y_label_area_size(60)
                    .build_cartesian_2d(0f64..n, bottom..top)
                    .map_err(plot_error)?
                    .set_secondary_coord(0f64..n, 0f64..1.05f64);
                self.draw_bars(&mut chart)?;
                chart
                    .configure_secondary_axes()
                    .y_desc(&self.secondary_label)
                    .label_style(("sans-serif", 14))
                    .draw()
                    .map_err(plot_error)?;
                for (j, (name, values)) in self.lines.iter().enumerate() {
                    let color = PALETTE[(self.bars.len() + j) % PALETTE.len()];
                    let points = || {
                        values
                            .iter()
                            .enumerate()
                            .filter(|(_, v)| v.is_finite())
                            .map(|(k, &v)| (k as f64 + 0.5, v))
                    };
                    chart
                        .draw_secondary_series(LineSeries::new(points(), color.stroke_width(2)))
                        .map_err(plot_error)?
                        .label(name.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(3))
                        });
                    chart
                        .draw_secondary_series(points().map(|p| Circle::new(p, 3, color.filled())))
                        .map_err(plot_error)?;
                }
                draw_legend(&mut chart, self.legend.clone(), 14)?;
            }
            Ok(())
        })
    }

    /// The axes, the category labels under the groups' centres, and the bars.
    fn draw_bars(
        &self,
        chart: &mut ChartContext<'_, SVGBackend<'_>, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    ) -> Result<(), StudyError> {
        let n = self.categories.len().max(1);
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(2 * n + 1)
            .x_label_formatter(&|x| {
                let k = x.floor() as usize;
                if (x - x.floor() - 0.5).abs() < 0.01 {
                    self.categories.get(k).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_label_formatter(&|v| format_tick(*v))
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(plot_error)?;
        let width = 0.8 / self.bars.len().max(1) as f64;
        for (s, (name, values)) in self.bars.iter().enumerate() {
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
                .map_err(plot_error)?
                .label(name.clone())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 14, y + 5)], color.filled())
                });
        }
        Ok(())
    }
}

/// Grouped bars (Figs. 5 and 11d): one group per category, one bar per series, legend at
/// the upper right. See [`BarChart`].
pub fn grouped_bars(
    title: &str,
    categories: &[String],
    series: &[(String, Vec<f64>)],
    y_label: &str,
) -> Result<String, StudyError> {
    series
        .iter()
        .fold(
            BarChart::new(title, categories, y_label),
            |chart, (name, v)| chart.bars(name.as_str(), v),
        )
        .to_svg()
}

/// The running sums of `values` divided by the sum of their finite values: the cumulative
/// shares of values in the order given.
pub fn cumulative_shares(values: &[f64]) -> Vec<f64> {
    let total: f64 = values
        .iter()
        .filter(|x| x.is_finite())
        .sum::<f64>()
        .max(1e-300);
    values
        .iter()
        .scan(0.0, |acc, x| {
            *acc += x / total;
            Some(*acc)
        })
        .collect()
}

/// A bar chart of shares per category with their cumulative share as a line on a second
/// axis (Morris, Fig. 4). See [`BarChart`].
pub fn bar_with_cumulative(
    title: &str,
    categories: &[String],
    values: &[f64],
    cumulative: &[f64],
    y_label: &str,
) -> Result<String, StudyError> {
    BarChart::new(title, categories, y_label)
        .bars("share μ*/Σμ*", values)
        .line("cumulative", cumulative, "cumulative share")
        .legend(SeriesLabelPosition::MiddleRight)
        .to_svg()
}

/// A 2-D scatter of points `(x, y)` (a projection of the Pareto front, Fig. 10), highlighted
/// points drawn larger with their labels next to them; the legend goes into the corner with
/// the fewest points. Non-finite points are left out.
pub fn scatter2d(
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[(f64, f64)],
    highlighted: &[(String, (f64, f64))],
) -> Result<String, StudyError> {
    let all = || {
        points
            .iter()
            .chain(highlighted.iter().map(|h| &h.1))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
    };
    let (x0, x1) = padded_range(all().map(|p| p.0), false, 0.06);
    let (y0, y1) = padded_range(all().map(|p| p.1), false, 0.06);
    let corner = |right: bool, top: bool| {
        all()
            .filter(|p| {
                let (u, v) = ((p.0 - x0) / (x1 - x0), (p.1 - y0) / (y1 - y0));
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
    render_svg((820, 520), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(78)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_label_formatter(&|v| format_tick(*v))
            .y_label_formatter(&|v| format_tick(*v))
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(plot_error)?;
        chart
            .draw_series(
                points
                    .iter()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .map(|&p| Circle::new(p, 3, PALETTE[0].filled())),
            )
            .map_err(plot_error)?
            .label("front")
            .legend(|(x, y)| Circle::new((x + 8, y), 3, PALETTE[0].filled()));
        for (k, (name, p)) in highlighted.iter().enumerate() {
            let color = PALETTE[(k + 1) % PALETTE.len()];
            chart
                .draw_series(std::iter::once(Circle::new(*p, 7, color.filled())))
                .map_err(plot_error)?
                .label(name.clone())
                .legend(move |(x, y)| Circle::new((x + 8, y), 6, color.filled()));
            chart
                .draw_series(std::iter::once(Text::new(
                    name.clone(),
                    *p,
                    ("sans-serif", 15).into_font(),
                )))
                .map_err(plot_error)?;
        }
        draw_legend(&mut chart, position, 14)?;
        Ok(())
    })
}

/// A 3-D scatter of points `(x, y, z)` (the Pareto front of Fig. 9), highlighted points
/// drawn larger with their labels.
pub fn scatter3d(
    title: &str,
    labels: [&str; 3],
    points: &[[f64; 3]],
    highlighted: &[(String, [f64; 3])],
) -> Result<String, StudyError> {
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
    render_svg((820, 640), |root| {
        let mut chart = ChartBuilder::on(root)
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
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, 12)?;
        Ok(())
    })
}

/// What an SVG chart draws in one series colour (a [`PALETTE`] entry): the data, as
/// opposed to axes, grid, ticks and labels, which are black or grey.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DataMarks {
    /// Points on lines of three points or more (a legend swatch is a two-point line and
    /// does not count; neither does a data line of two points).
    pub line_points: usize,
    /// Circles: point markers, including the legend marker of each scatter series.
    pub markers: usize,
    /// Rectangles: bars, including one legend swatch per bar series.
    pub bars: usize,
}

impl DataMarks {
    /// All marks.
    pub fn total(&self) -> usize {
        self.line_points + self.markers + self.bars
    }
}

/// The marks of an SVG chart per series colour, in [`PALETTE`] order: what tells a chart
/// that draws its data from one with axes and legend only.
pub fn data_marks(svg: &str) -> [DataMarks; PALETTE.len()] {
    let hex: Vec<String> = PALETTE
        .iter()
        .map(|c| format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2))
        .collect();
    let mut marks = [DataMarks::default(); PALETTE.len()];
    for element in svg.split('<').skip(1) {
        let (tag, colour_attribute) = if element.starts_with("polyline ") {
            ("polyline", "stroke")
        } else if element.starts_with("circle ") {
            ("circle", "fill")
        } else if element.starts_with("rect ") {
            ("rect", "fill")
        } else {
            continue;
        };
        let Some(k) =
            attribute(element, colour_attribute).and_then(|c| hex.iter().position(|h| h == c))
        else {
            continue;
        };
        match tag {
            "polyline" => {
                let n = attribute(element, "points").map_or(0, |p| p.split_whitespace().count());
                if n >= 3 {
                    marks[k].line_points += n;
                }
            }
            "circle" => marks[k].markers += 1,
            _ => marks[k].bars += 1,
        }
    }
    marks
}

/// The value of `name="…"` in an element's text.
fn attribute<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let start = element.find(&format!(" {name}=\""))? + name.len() + 3;
    let len = element[start..].find('"')?;
    Some(&element[start..start + len])
}

/// Checks that each of the first `series` colours of a chart draws at least `min_marks`
/// marks ([`data_marks`]); the error names the first that does not.
pub fn check_draws_data(svg: &str, series: usize, min_marks: usize) -> Result<(), String> {
    let marks = data_marks(svg);
    for (k, m) in marks.iter().enumerate().take(series) {
        if m.total() < min_marks {
            return Err(format!(
                "series {} draws {} marks ({m:?}), expected at least {min_marks}",
                k + 1,
                m.total()
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The contents of the SVG's text elements.
    fn texts(svg: &str) -> Vec<&str> {
        svg.split("<text")
            .skip(1)
            .filter_map(|t| Some(t[t.find('>')? + 1..t.find("</text>")?].trim()))
            .collect()
    }

    fn curve() -> (Vec<f64>, Vec<f64>) {
        let x: Vec<f64> = (1..50).map(|k| k as f64 * 0.5).collect();
        let y: Vec<f64> = x.iter().map(|v| 1.0 / (1.0 + v * v)).collect();
        (x, y)
    }

    #[test]
    fn line_charts_draw_every_drawable_point() {
        let (x, y) = curve();
        let svg = Chart::lines("t", "f, Hz", "PSD")
            .log(true, true)
            .with(Series::new("a", &x, &y))
            .with(Series::new("b", &x, &[0.0; 49]))
            .to_svg()
            .unwrap();
        let marks = data_marks(&svg);
        assert_eq!(marks[0].line_points, 49);
        // Zeros cannot be drawn on a log axis: the second series has its legend only,
        // which the check tells from data.
        assert_eq!(marks[1].line_points, 0);
        assert!(
            texts(&svg).contains(&"b"),
            "the legend names the empty series"
        );
        assert!(check_draws_data(&svg, 1, 40).is_ok());
        let e = check_draws_data(&svg, 2, 1).unwrap_err();
        assert!(e.starts_with("series 2 draws 0"), "{e}");
        let points = Chart::lines("t", "x", "y")
            .points()
            .with(Series::new("a", &x, &y))
            .to_svg()
            .unwrap();
        // 49 markers; the legend's swatch is a short line.
        assert_eq!(data_marks(&points)[0].markers, 49);
    }

    /// The pixel `y` of every segment of the polylines stroked in `colour`.
    fn polyline_levels(svg: &str, colour: RGBColor) -> Vec<Vec<String>> {
        let hex = format!("#{:02X}{:02X}{:02X}", colour.0, colour.1, colour.2);
        svg.split("<polyline")
            .skip(1)
            .filter(|e| attribute(e, "stroke") == Some(hex.as_str()))
            .map(|e| {
                attribute(e, "points")
                    .unwrap_or("")
                    .split_whitespace()
                    .map(|p| p.split(',').nth(1).unwrap_or("").to_string())
                    .collect()
            })
            .collect()
    }

    #[test]
    fn reference_lines_are_dashed_at_their_level_and_widen_the_axis() {
        let x: Vec<f64> = (0..20).map(f64::from).collect();
        let level = vec![0.75; 20];
        let svg = Chart::lines("t", "time, s", "p")
            .with(Series::new("flat", &x, &level))
            .reference("static pressure", 0.75)
            .reference("vapour pressure", -3.0)
            .reference("never", f64::NAN)
            .to_svg()
            .unwrap();
        // The data line is horizontal at one pixel row; the first reference's dashes lie on
        // the same row, each dash a two-point line that does not count as data.
        let data = polyline_levels(&svg, PALETTE[0]);
        let row = data.iter().find(|p| p.len() == 20).expect("data line")[0].clone();
        let dashes = polyline_levels(&svg, REFERENCE_COLOURS[0]);
        assert!(dashes.len() > 10, "{} dashes", dashes.len());
        let on_row = dashes
            .iter()
            .filter(|d| d.iter().all(|y| *y == row))
            .count();
        // All dashes but the legend swatch.
        assert_eq!(on_row, dashes.len() - 1, "dashes off the line's row");
        assert_eq!(data_marks(&svg)[0].line_points, 20);
        // The second reference widens the axis below the data and is drawn too.
        let low = polyline_levels(&svg, REFERENCE_COLOURS[1]);
        assert!(low.len() > 10);
        assert!(low.iter().all(|d| d.iter().all(|y| *y != row)));
        assert!(texts(&svg).contains(&"-3"), "{:?}", texts(&svg));
        for name in ["static pressure", "vapour pressure"] {
            assert!(texts(&svg).contains(&name), "legend lacks {name}");
        }
        assert!(!texts(&svg).contains(&"never"));
    }

    #[test]
    fn a_chart_with_axes_and_no_data_fails_the_check() {
        let svg = Chart::lines("t", "x", "y")
            .with(Series::new("a", &[], &[]))
            .with(Series::new("b", &[1.0, 2.0], &[f64::NAN, f64::INFINITY]))
            .to_svg()
            .unwrap();
        assert!(svg.contains("<svg") && svg.contains("<text"));
        assert_eq!(data_marks(&svg)[0].total() + data_marks(&svg)[1].total(), 0);
        assert!(check_draws_data(&svg, 1, 1).is_err());
        let bars =
            grouped_bars("g", &["a".into()], &[("one".into(), vec![f64::NAN])], "v").unwrap();
        // The legend swatch only.
        assert_eq!(data_marks(&bars)[0].bars, 1);
        assert!(check_draws_data(&bars, 1, 2).is_err());
    }

    #[test]
    fn scatters_draw_the_front_and_the_highlighted_points() {
        let front: Vec<[f64; 3]> = (0..30)
            .map(|k| {
                let t = k as f64 / 29.0;
                [t, 1.0 - t, t * t]
            })
            .collect();
        let s3 = scatter3d("p", ["a", "b", "c"], &front, &[("X1".into(), front[0])]).unwrap();
        let m = data_marks(&s3);
        assert_eq!(m[0].markers, 31, "30 front points and the legend's");
        assert_eq!(m[1].markers, 2, "X1 and its legend marker");
        let flat: Vec<(f64, f64)> = front.iter().map(|p| (p[0], p[1])).collect();
        let mut with_nan = flat.clone();
        with_nan.push((f64::NAN, 1.0));
        let s2 = scatter2d("p", "a", "b", &with_nan, &[("X1".into(), flat[0])]).unwrap();
        let m = data_marks(&s2);
        assert_eq!(m[0].markers, 31, "the NaN point is left out");
        assert_eq!(m[1].markers, 2);
        assert!(s2.contains("X1"));
    }

    #[test]
    fn bar_charts_draw_bars_lines_and_negative_values() {
        let cats: Vec<String> = ["a", "b", "c"].map(String::from).to_vec();
        let svg = grouped_bars(
            "g",
            &cats,
            &[
                ("one".into(), vec![1.0, f64::NAN, 3.0]),
                ("two".into(), vec![-0.5, 2.0, 1.0]),
            ],
            "v",
        )
        .unwrap();
        let m = data_marks(&svg);
        // Finite bars and one legend swatch each.
        assert_eq!((m[0].bars, m[1].bars), (3, 4));
        assert!(svg.contains("one") && svg.contains("two"));
        let shares = [0.5, 0.3, 0.2];
        let c = cumulative_shares(&shares);
        assert!((c[2] - 1.0).abs() < 1e-12 && (c[0] - 0.5).abs() < 1e-12);
        let svg = bar_with_cumulative("s", &cats, &shares, &c, "share").unwrap();
        let m = data_marks(&svg);
        assert_eq!(m[0].bars, 4);
        assert_eq!(m[1].line_points, 3);
        assert_eq!(m[1].markers, 3);
        assert!(svg.contains("cumulative share"));
    }
}
