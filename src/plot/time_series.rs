//! The figure most chapters need: one or more quantities over time, in panels stacked above a
//! shared time axis, each panel with its own y label and unit.

use std::path::Path;

use plotters::prelude::*;

use super::{PlotError, colour, ensure_parent, padded_range};

/// One curve: a legend label and its (t, value) samples.
#[derive(Debug, Clone)]
pub struct Series {
    /// The legend label.
    pub label: String,
    /// (t, value) samples, in the order drawn.
    pub points: Vec<(f64, f64)>,
    /// Drawn dashed-looking (as dots) instead of a line: for reference curves and samples.
    pub dotted: bool,
    /// A palette index of its own, so that one subject keeps its colour in every panel; by
    /// default series are coloured in the order they are drawn.
    pub colour: Option<usize>,
}

impl Series {
    /// A solid line, coloured by drawing order.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self { label: label.into(), points, dotted: false, colour: None }
    }
    /// Dots, coloured by drawing order.
    pub fn dots(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self { label: label.into(), points, dotted: true, colour: None }
    }
    /// The same series in palette colour `i`.
    pub fn coloured(self, i: usize) -> Self {
        Self { colour: Some(i), ..self }
    }
}

/// One panel: a y-axis label with its unit, e.g. `"x [m]"`, and the curves drawn in it.
#[derive(Debug, Clone)]
pub struct Panel {
    /// The y-axis label with its unit, e.g. `"x [m]"`.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
}

/// Panels stacked over one time axis.
#[derive(Debug, Clone)]
pub struct TimeSeriesFigure {
    /// The figure's title.
    pub title: String,
    /// The shared x-axis label with its unit, e.g. `"t [s]"`.
    pub x_label: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Width in pixels.
    pub width: u32,
    /// Height of one panel in pixels.
    pub panel_height: u32,
}

impl TimeSeriesFigure {
    /// An empty figure 720 px wide, panels 220 px high.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            panels: Vec::new(),
            width: 720,
            panel_height: 220,
        }
    }

    /// Adds a panel below the others.
    pub fn panel(mut self, y_label: impl Into<String>, series: Vec<Series>) -> Self {
        self.panels.push(Panel { y_label: y_label.into(), series });
        self
    }

    /// Writes the figure as SVG, creating the folder if needed.
    pub fn write_svg(&self, path: &Path) -> Result<(), PlotError> {
        ensure_parent(path)?;
        let err = |e: &dyn std::fmt::Display| PlotError::new(path, e);
        let title_height = 40;
        let height = title_height + self.panel_height * self.panels.len().max(1) as u32;
        let root = SVGBackend::new(path, (self.width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let root = root.titled(&self.title, ("sans-serif", 20)).map_err(|e| err(&e))?;
        let areas = root.split_evenly((self.panels.len().max(1), 1));

        let (t0, t1) = padded_range(
            self.panels.iter().flat_map(|p| p.series.iter()).flat_map(|s| s.points.iter().map(|p| p.0)),
            0.0,
        );
        let (t0, t1) = super::drawable_range(path, "time", (t0, t1))?;
        let mut index = 0;
        for (panel, area) in self.panels.iter().zip(areas.iter()) {
            let (y0, y1) = padded_range(panel.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)), 0.08);
            let (y0, y1) = super::drawable_range(path, &panel.y_label, (y0, y1))?;
            let mut chart = ChartBuilder::on(area)
                .margin(8)
                .margin_right(20)
                .x_label_area_size(36)
                .y_label_area_size(64)
                .build_cartesian_2d(t0..t1, y0..y1)
                .map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&panel.y_label)
                .light_line_style(RGBColor(235, 235, 235))
                .label_style(("sans-serif", 13))
                .x_label_formatter(&|v| super::tick_label(*v, t0, t1))
                .y_label_formatter(&|v| super::tick_label(*v, y0, y1))
                .axis_desc_style(("sans-serif", 15))
                .draw()
                .map_err(|e| err(&e))?;
            for series in &panel.series {
                let c = colour(series.colour.unwrap_or(index));
                index += 1;
                let points = super::thin_time_series(&series.points);
                if series.dotted {
                    chart
                        .draw_series(points.iter().map(|&p| Circle::new(p, 2, c.filled())))
                        .map_err(|e| err(&e))?
                        .label(&series.label)
                        .legend(move |(x, y)| Circle::new((x + 10, y), 3, c.filled()));
                } else {
                    chart
                        .draw_series(LineSeries::new(points.iter().copied(), c.stroke_width(2)))
                        .map_err(|e| err(&e))?
                        .label(&series.label)
                        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.stroke_width(2)));
                }
            }
            // A lone curve is named by its panel's y label; a legend would only hide data.
            if panel.series.len() > 1 {
                chart
                    .configure_series_labels()
                    .position(emptiest_corner(panel, (t0, t1), (y0, y1)))
                    .label_font(("sans-serif", 14))
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(180, 180, 180))
                    .draw()
                    .map_err(|e| err(&e))?;
            }
        }
        root.present().map_err(|e| err(&e))?;
        Ok(())
    }
}

/// The corner of a panel where the legend hides the fewest samples: it takes roughly the outer
/// 40 % of the width and 30 % of the height.
fn emptiest_corner(panel: &Panel, (t0, t1): (f64, f64), (y0, y1): (f64, f64)) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let hidden = |right: bool, upper: bool| {
        let points = panel.series.iter().flat_map(|s| s.points.iter());
        points
            .filter(|&&(t, y)| {
                let u = (t - t0) / (t1 - t0);
                let v = (y - y0) / (y1 - y0);
                (if right { u > 0.6 } else { u < 0.4 }) && (if upper { v > 0.7 } else { v < 0.3 })
            })
            .count()
    };
    // Ties keep the earlier corner, so a figure whose data changes little keeps its layout.
    let mut best = (SeriesLabelPosition::UpperRight, usize::MAX);
    for (position, right, upper) in corners {
        let n = hidden(right, upper);
        if n < best.1 {
            best = (position, n);
        }
    }
    best.0
}
