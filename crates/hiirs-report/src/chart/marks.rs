//! What an SVG chart draws as data ([`data_marks`]), for the checks that a chart shows its
//! data and not axes only ([`check_draws_data`]).

use super::PALETTE;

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
pub(super) fn attribute<'a>(element: &'a str, name: &str) -> Option<&'a str> {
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
