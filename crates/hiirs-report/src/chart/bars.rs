//! Bar charts ([`BarChart`]): grouped bars over categories, optionally with lines on a
//! secondary axis (e.g. sensitivity shares with their cumulative share, Fig. 4).

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use hiirs_study::StudyError;

use super::{draw_legend, format_tick, plot_error, render_svg, SeriesLabelPosition, PALETTE};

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
