//! Figures of the Trajectories chapter, composed from the shared charts: B-spline basis
//! functions, a curve with its control polygon, a minimum-snap path with its corridors drawn as
//! boxes, and the derivatives of a path against time.

use super::{LegendAt, XyFigure};
use super::{Series, TimeSeriesFigure};
use crate::trajectory::bspline::{BSpline, basis};
use crate::trajectory::min_snap::{MinSnapProblem, PiecewiseTrajectory};

/// The most samples a curve of these figures takes, whatever the plan's duration: the figure
/// stays a few MB (a 600 s plan at the sampling steps below would be 300 000 points).
const MAX_POINTS: usize = 20_000;

/// Samples across [lo, hi].
fn grid(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..=n).map(move |i| lo + (hi - lo) * i as f64 / n as f64)
}

/// Every basis function N_{k,p} over the whole knot range, one panel.
pub fn basis_figure(title: &str, knots: &[f64], degree: usize, count: usize) -> TimeSeriesFigure {
    let (lo, hi) = (knots[0], knots[knots.len() - 1]);
    let series = (0..count)
        .map(|k| {
            let points = grid(lo, hi, 600).map(|u| (u, basis(knots, k, degree, u))).collect();
            Series::line(format!("N_{k},{degree}"), points)
        })
        .collect();
    TimeSeriesFigure::new(title, "u").panel(format!("N_k,{degree}(u)"), series)
}

/// The curve over its valid range, its control polygon and control points.
pub fn curve_figure(title: &str, spline: &BSpline) -> XyFigure {
    let (a, b) = spline.valid_range();
    let curve = grid(a, b, 400).map(|u| spline.eval(u)).map(|p| (p[0], p[1])).collect();
    let polygon: Vec<(f64, f64)> = spline.control_points.iter().map(|p| (p[0], p[1])).collect();
    let series = vec![
        Series::line("P(u) on its valid range", curve),
        Series::line("control polygon", polygon.clone()),
        Series::dots("control points", polygon),
    ];
    XyFigure { legend: LegendAt::Below, ..XyFigure::new(title, "x", "y", series) }
}

/// The x–y path of one or more trajectories over the corridors (boxes) and fixed waypoints.
pub fn path_figure(
    title: &str,
    problem: &MinSnapProblem,
    paths: &[(String, &PiecewiseTrajectory)],
) -> XyFigure {
    let mut series: Vec<Series> = paths
        .iter()
        .map(|(label, t)| {
            let (t0, t1) = t.duration();
            let n = (((t1 - t0) / 0.005).ceil() as usize).min(MAX_POINTS);
            Series::line(
                label.clone(),
                grid(t0, t1, n).map(|s| t.point(0, s)).map(|p| (p[0], p[1])).collect(),
            )
        })
        .collect();
    let fixed: Vec<(f64, f64)> = problem
        .waypoints
        .iter()
        .filter_map(|w| w.fixed.first().copied().flatten())
        .map(|p| (p[0], p[1]))
        .collect();
    if !fixed.is_empty() {
        series.push(Series::dots("waypoints", fixed));
    }
    let boxes = problem
        .corridors
        .iter()
        .enumerate()
        .map(|(i, c)| {
            ((c.lower[0], c.lower[1]), (c.upper[0], c.upper[1]), format!("{}: {:.2} s", i + 1, c.time))
        })
        .collect();
    XyFigure {
        legend: LegendAt::Below,
        boxes,
        size: (720, 640),
        ..XyFigure::new(title, "x [m]", "y [m]", series)
    }
}

/// Velocity, acceleration, jerk and snap of each axis against time.
pub fn derivatives_figure(title: &str, t: &PiecewiseTrajectory) -> TimeSeriesFigure {
    let (t0, t1) = t.duration();
    let n = (((t1 - t0) / 0.002).ceil() as usize).min(MAX_POINTS);
    let names = ["velocity [m/s]", "acceleration [m/s²]", "jerk [m/s³]", "snap [m/s⁴]"];
    let symbols = ["v", "a", "j", "s"];
    let mut figure = TimeSeriesFigure::new(title, "t [s]");
    for (d, (name, sym)) in names.iter().zip(symbols).enumerate() {
        let series = ["x", "y", "z"]
            .iter()
            .enumerate()
            .map(|(axis, a)| {
                Series::line(
                    format!("{sym}_{a}"),
                    grid(t0, t1, n).map(|s| (s, t.eval(axis, d + 1, s))).collect(),
                )
            })
            .collect();
        figure = figure.panel(*name, series);
    }
    figure
}
