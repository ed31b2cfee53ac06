//! The log–log chart primitive: panels side by side with logarithmic axes (the search
//! chapter's scaling study uses it).

use std::path::Path;

use plotters::prelude::*;

use super::{PlotError, colour, ensure_parent};

/// One panel of a log–log figure: a y label and its labelled curves of (x, y) points.
pub type LogPanel = (String, Vec<(String, Vec<(f64, f64)>)>);

/// Panels side by side with logarithmic axes (for the scaling study).
pub fn draw_loglog(title: &str, x_label: &str, panels: &[LogPanel], path: &Path) -> Result<(), PlotError> {
    ensure_parent(path)?;
    let e = |x: &dyn std::fmt::Display| PlotError::new(path, x);
    let root = SVGBackend::new(path, (460 * panels.len().max(1) as u32, 460)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(|x| e(&x))?;
    let areas = root.split_evenly((1, panels.len().max(1)));
    for ((y_label, curves), area) in panels.iter().zip(areas.iter()) {
        let xs = curves.iter().flat_map(|c| c.1.iter().map(|p| p.0));
        let ys = curves.iter().flat_map(|c| c.1.iter().map(|p| p.1));
        let (x0, x1) = xs.fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        let (y0, y1) =
            ys.filter(|v| *v > 0.0).fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        let (x0, x1) = super::drawable_range(path, x_label, (x0 * 0.8, x1 * 1.25))?;
        let (y0, y1) = super::drawable_range(path, y_label, (y0 * 0.5, y1 * 2.0))?;
        if x0 <= 0.0 || y0 <= 0.0 {
            return Err(PlotError::new(path, format!("a log axis needs values above 0 ({x_label}, {y_label})")));
        }
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .light_line_style(RGBColor(235, 235, 235))
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .map_err(|x| e(&x))?;
        // Colours restart in each panel: the same planner has the same colour everywhere.
        for (index, (label, points)) in curves.iter().enumerate() {
            let c = colour(index);
            chart
                .draw_series(LineSeries::new(points.iter().copied(), c.stroke_width(2)))
                .map_err(|x| e(&x))?
                .label(label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.stroke_width(2)));
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, c.filled()))).map_err(|x| e(&x))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .draw()
            .map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}
