//! Scatters of a front with its highlighted points: in 2-D ([`scatter2d`], Fig. 10) and
//! in 3-D ([`scatter3d`], Fig. 9).

use plotters::prelude::*;

use hiirs_study::StudyError;

use super::{
    draw_legend, format_tick, padded_range, plot_error, range, render_svg, SeriesLabelPosition,
    PALETTE,
};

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
