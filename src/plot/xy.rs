//! The x–y chart primitive (the Rotations chapter's figures use it): one chart of several series (lines or dots), with
//! fixed axis ranges or ranges fitted to the data, and the legend where the example puts it
//! ([`LegendAt`]: a corner the curves leave free, or a band below the chart).

use std::path::Path;

use plotters::prelude::*;

use super::{PlotError, Series, colour, ensure_parent, padded_range};

/// Where the legend goes.
#[derive(Debug, Clone, Copy)]
pub enum LegendAt {
    /// Inside the chart, upper left.
    UpperLeft,
    /// Inside the chart, upper right (the default).
    UpperRight,
    /// Inside the chart, lower right.
    LowerRight,
    /// In a band below the chart, one entry per line.
    Below,
}

/// One chart of several series over a shared x axis.
#[derive(Debug, Clone)]
pub struct XyFigure {
    /// The figure's title.
    pub title: String,
    /// The x-axis label with its unit.
    pub x_label: String,
    /// The y-axis label with its unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Fixed ranges; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
    /// Where the legend goes.
    pub legend: LegendAt,
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// Rectangles drawn under the series, ((x0, y0), (x1, y1)), each with a label at its corner
    /// (the trajectories chapter draws corridors this way).
    pub boxes: Vec<((f64, f64), (f64, f64), String)>,
}

impl XyFigure {
    /// A figure with no series, fitted ranges, legend upper right, 720 × 480 px.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            x_range: None,
            y_range: None,
            legend: LegendAt::UpperRight,
            size: (720, 480),
            boxes: Vec::new(),
        }
    }

    /// Writes the figure as SVG, creating the folder if needed.
    pub fn write_svg(&self, path: &Path) -> Result<(), PlotError> {
        ensure_parent(path)?;
        let err = |e: &dyn std::fmt::Display| PlotError::new(path, e);
        let below = matches!(self.legend, LegendAt::Below);
        let legend_band = if below { 24 * self.series.len() as u32 + 16 } else { 0 };
        let root = SVGBackend::new(path, (self.size.0, self.size.1 + legend_band)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let root = root.titled(&self.title, ("sans-serif", 20)).map_err(|e| err(&e))?;
        let (chart_area, legend_area) = root.split_vertically(self.size.1 - 40);
        let corners = self.boxes.iter().flat_map(|b| [b.0, b.1]);
        let xs =
            self.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)).chain(corners.clone().map(|p| p.0));
        let ys = self.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)).chain(corners.map(|p| p.1));
        let (x0, x1) = self.x_range.unwrap_or_else(|| padded_range(xs, 0.0));
        let (y0, y1) = self.y_range.unwrap_or_else(|| padded_range(ys, 0.08));
        let (x0, x1) = super::drawable_range(path, &self.x_label, (x0, x1))?;
        let (y0, y1) = super::drawable_range(path, &self.y_label, (y0, y1))?;
        let mut chart = ChartBuilder::on(&chart_area)
            .margin(10)
            .margin_right(24)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| err(&e))?;
        for (a, b, label) in &self.boxes {
            let grey = RGBColor(150, 150, 150);
            chart.draw_series([Rectangle::new([*a, *b], grey.mix(0.25).filled())]).map_err(|e| err(&e))?;
            chart.draw_series([Rectangle::new([*a, *b], grey.stroke_width(1))]).map_err(|e| err(&e))?;
            let at = (a.0.min(b.0), a.1.max(b.1));
            chart
                .draw_series([Text::new(label.clone(), at, ("sans-serif", 12).into_font().color(&BLACK))])
                .map_err(|e| err(&e))?;
        }
        for (i, series) in self.series.iter().enumerate() {
            let c = colour(series.colour.unwrap_or(i));
            let points = super::thin_path(&series.points);
            let inside = points.iter().copied().filter(|&(x, y)| x >= x0 && x <= x1 && y >= y0 && y <= y1);
            if series.dotted {
                chart
                    .draw_series(inside.map(|p| Circle::new(p, 3, c.filled())))
                    .map_err(|e| err(&e))?
                    .label(&series.label)
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, c.filled()));
            } else {
                chart
                    .draw_series(LineSeries::new(inside, c.stroke_width(2)))
                    .map_err(|e| err(&e))?
                    .label(&series.label)
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.stroke_width(2)));
            }
        }
        if below {
            for (i, series) in self.series.iter().enumerate() {
                let c = colour(series.colour.unwrap_or(i));
                let y = 14 + 24 * i as i32;
                if series.dotted {
                    legend_area.draw(&Circle::new((84, y), 4, c.filled())).map_err(|e| err(&e))?;
                } else {
                    legend_area
                        .draw(&PathElement::new([(74, y), (94, y)], c.stroke_width(2)))
                        .map_err(|e| err(&e))?;
                }
                legend_area
                    .draw(&Text::new(series.label.clone(), (104, y - 7), ("sans-serif", 14)))
                    .map_err(|e| err(&e))?;
            }
        } else {
            let position = match self.legend {
                LegendAt::UpperLeft => SeriesLabelPosition::UpperLeft,
                LegendAt::LowerRight => SeriesLabelPosition::LowerRight,
                _ => SeriesLabelPosition::UpperRight,
            };
            chart
                .configure_series_labels()
                .position(position)
                .background_style(WHITE.mix(0.9))
                .border_style(RGBColor(180, 180, 180))
                .draw()
                .map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
        Ok(())
    }
}
