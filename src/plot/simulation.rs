//! Figures of the Simulation chapter: a maze flight seen from above with the walls, its x, y, z
//! against the references, and the cascade's tuning steps.

use super::control::{channel_series, reference_series};
use super::{LegendAt, Series, TimeSeriesFigure, XyFigure};
use crate::mission::{CascadeStepStudy, MazeFlight};

/// The flight from above: walls (grey; in 3D every layer's, so darker where layers stack), the
/// route's waypoints and the path flown.
pub fn maze_flight_top_view(flight: &MazeFlight) -> XyFigure {
    let log = &flight.flight.run.log;
    let (x, y) = (log.channel("x").unwrap_or_default(), log.channel("y").unwrap_or_default());
    let flown = Series::line("path flown", x.into_iter().zip(y).collect());
    let route = Series::dots("waypoints", flight.route.waypoints.iter().map(|w| (w[0], w[1])).collect());
    let mut figure = XyFigure::new(format!("{}: from above", flight.problem.title), "x [m]", "y [m]", vec![flown, route]);
    figure.boxes = flight.walls.cells().map(|w| ((w.min[0], w.min[1]), (w.max[0], w.max[1]), String::new())).collect();
    let m = &flight.problem.map;
    let h = m.cell_size / 2.0;
    let [nx, ny, _] = flight.dims;
    let span = |a: usize, n: usize| (m.origin[a] - h, m.origin[a] - h + m.cell_size * n as f64);
    figure.x_range = Some(span(0, nx));
    figure.y_range = Some(span(1, ny));
    figure.legend = LegendAt::Below;
    figure.size = (640, 640);
    figure
}

/// x, y and z of the flight against the reference the route gave at each instant.
pub fn maze_flight_positions(flight: &MazeFlight) -> TimeSeriesFigure {
    let run = &flight.flight.run;
    let mut figure = TimeSeriesFigure::new(format!("{}: position and reference", flight.problem.title), "t [s]");
    for channel in ["x", "y", "z"] {
        let mut series = channel_series("flown", run, channel);
        series.extend(reference_series(run, channel));
        figure = figure.panel(format!("{channel} [m]"), series);
    }
    figure
}

/// The inner loop's roll step, then the outer loop's x, y and z steps.
pub fn cascade_steps_figure(study: &CascadeStepStudy) -> TimeSeriesFigure {
    let mut figure = TimeSeriesFigure::new("The tuned cascade (report §6.2–6.3): inner loop first, then the outer", "t [s]");
    for (i, s) in study.steps.iter().enumerate() {
        let channel = s.metrics.channel.as_str();
        let unit = if channel == "φ" { "°" } else { "m" };
        let mut series: Vec<Series> = channel_series(channel, &s.run, channel).into_iter().map(|c| c.coloured(i)).collect();
        series.extend(reference_series(&s.run, channel));
        figure = figure.panel(format!("{}: {channel} [{unit}]", s.name), series);
    }
    figure
}

/// The x step that the unsaturated cascade fails, with and without saturation: x and pitch.
pub fn saturation_figure(study: &CascadeStepStudy) -> TimeSeriesFigure {
    let title = "The smallest x step the cascade fails without saturation (report §6.2)";
    let mut figure = TimeSeriesFigure::new(title, "t [s]");
    for (channel, unit) in [("x", "m"), ("θ", "°")] {
        let mut series = Vec::new();
        for (i, s) in study.comparison.iter().enumerate() {
            series.extend(channel_series(s.name.clone(), &s.run, channel).into_iter().map(|c| c.coloured(i)));
        }
        if channel == "x" {
            if let Some(s) = study.comparison.first() {
                series.extend(reference_series(&s.run, channel));
            }
        }
        figure = figure.panel(format!("{channel} [{unit}]"), series);
    }
    figure
}

/// Writes a maze flight's two figures, `<name>.svg` (from above) and `<name>_xyz.svg`, into
/// the figures folder; returns their paths.
pub fn write_maze_flight_figures(flight: &MazeFlight, output: &crate::cli::FigureArgs, name: &str) -> Result<Vec<std::path::PathBuf>, super::PlotError> {
    let top = output.path(&format!("{name}.svg"));
    maze_flight_top_view(flight).write_svg(&top)?;
    let xyz = output.path(&format!("{name}_xyz.svg"));
    maze_flight_positions(flight).write_svg(&xyz)?;
    Ok(vec![top, xyz])
}

/// The aggressive flights from above: walls, each flight's path (solid) and each trajectory's
/// plan (dots), and a cross where a flight touched a wall.
pub fn aggressive_figure(study: &crate::mission::AggressiveStudy) -> XyFigure {
    let mut series = Vec::new();
    for (i, f) in study.flights.iter().enumerate() {
        let log = &f.flight.run.log;
        let (x, y) = (log.channel("x").unwrap_or_default(), log.channel("y").unwrap_or_default());
        let ending = if f.flight.contact.is_some() { " (crashed)" } else { "" };
        series.push(Series::line(format!("{}: flown{ending}", f.name), x.into_iter().zip(y).collect()).coloured(i));
        if let Some(t) = &f.trajectory {
            let (t0, t1) = t.duration();
            let plan = (0..=100).map(|k| t.point(0, t0 + (t1 - t0) * k as f64 / 100.0)).map(|p| (p[0], p[1])).collect();
            series.push(Series::dots(format!("{}: planned", f.name), plan).coloured(i));
        }
    }
    let mut figure = XyFigure::new(study.problem.title.clone(), "x [m]", "y [m]", series);
    figure.boxes = study.walls.cells().map(|w| ((w.min[0], w.min[1]), (w.max[0], w.max[1]), String::new())).collect();
    let m = &study.problem.map;
    let h = m.cell_size / 2.0;
    let span = |a: usize, n: usize| (m.origin[a] - h, m.origin[a] - h + m.cell_size * n as f64);
    figure.x_range = Some(span(0, study.dims[0]));
    figure.y_range = Some(span(1, study.dims[1]));
    figure.legend = LegendAt::Below;
    figure.size = (640, 640);
    figure
}
