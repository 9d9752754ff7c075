//! SVG charts (plotters), the one chart module of the commands and the report: line and
//! point charts ([`Chart`], e.g. spectra), grouped bars with optional lines on a secondary
//! axis ([`BarChart`], e.g. sensitivity shares, power), 2-D and 3-D scatters of fronts with
//! highlighted points ([`scatter2d`], [`scatter3d`]), and a short window of time histories
//! beside their distribution over the whole record ([`distribution`]). Line charts take
//! dashed horizontal reference lines ([`Chart::reference`], e.g. limit pressures). Every
//! chart is rendered to a string, then written atomically.
//!
//! This file holds what every chart shares: the colours, the SVG canvas, the legend box and
//! the tick labels; the scales are in `axes`, each kind of chart in its own file, and the
//! inspection of a drawn chart ([`data_marks`]) in `marks`.

pub mod distribution;

mod axes;
mod bars;
mod lines;
mod marks;
mod scatter;
#[cfg(test)]
mod tests;

use plotters::coord::Shift;
use plotters::prelude::*;

use hiirs_study::StudyError;

pub use bars::{bar_with_cumulative, cumulative_shares, grouped_bars, BarChart};
pub use lines::{Chart, Reference, Series, Style};
pub use marks::{check_draws_data, data_marks, DataMarks};
pub use scatter::{scatter2d, scatter3d};

use axes::{padded_range, range};

/// Where a chart's legend goes ([`BarChart::legend`]).
pub use plotters::chart::SeriesLabelPosition;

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
