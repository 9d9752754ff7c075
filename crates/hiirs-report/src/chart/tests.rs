//! The charts' tests: each kind of chart draws its data, as [`super::data_marks`] counts it.

use plotters::prelude::RGBColor;

use super::marks::attribute;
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
    let bars = grouped_bars("g", &["a".into()], &[("one".into(), vec![f64::NAN])], "v").unwrap();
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
