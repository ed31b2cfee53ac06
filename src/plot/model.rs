//! Figures of the Modelling chapter: open-loop runs (both model forms) and linear vs nonlinear.

use nalgebra::Vector3;

use super::{Series, TimeSeriesFigure};
use crate::model::compare::rotation;
use crate::model::open_loop::RunResult;
use crate::rotation::orientation_distance;
use crate::model::{Run, Sample};

/// The time unit a horizon reads best in: (label, factor).
fn time_unit(horizon: f64) -> (&'static str, f64) {
    if horizon < 1e-3 {
        ("t [µs]", 1e6)
    } else if horizon < 1.0 {
        ("t [ms]", 1e3)
    } else {
        ("t [s]", 1.0)
    }
}

fn series(run: &Run, scale: f64, f: impl Fn(&Sample) -> f64) -> Vec<(f64, f64)> {
    run.samples.iter().map(|s| (s.t * scale, f(s))).collect()
}

const POSITION: [&str; 3] = ["x", "y", "z"];
const ANGLES: [&str; 3] = ["φ", "θ", "ψ"];

/// p(t) and Θ(t) of both forms, and how far apart the two forms are.
pub fn open_loop_figure(r: &RunResult) -> TimeSeriesFigure {
    let (x_label, k) = time_unit(r.spec.horizon);
    let w = r.spec.rotor_speeds;
    let title = format!("Open loop, Ω = [{}, {}, {}, {}] rad/s", w[0], w[1], w[2], w[3]);
    let mut positions = Vec::new();
    for (i, name) in POSITION.iter().enumerate() {
        positions.push(Series::line(format!("{name} (Euler form)"), series(&r.euler, k, |s| s.position[i])));
    }
    positions.push(Series::dots("z (quaternion form)", thin(series(&r.quaternion, k, |s| s.position[2]))));
    let mut angles = Vec::new();
    for (i, name) in ANGLES.iter().enumerate() {
        angles.push(Series::line(format!("{name} (Euler form)"), series(&r.euler, k, |s| s.euler[i])));
    }
    let big = if r.quaternion.samples.iter().any(|s| s.euler[1].abs() > 1e-9) { 1 } else { 2 };
    angles.push(Series::dots(
        format!("{} (quaternion form)", ANGLES[big]),
        thin(series(&r.quaternion, k, move |s| s.euler[big])),
    ));
    let pairs: Vec<(&Sample, &Sample)> = r.euler.samples.iter().zip(&r.quaternion.samples).collect();
    let dp: Vec<(f64, f64)> = pairs
        .iter()
        .map(|(a, b)| (a.t * k, (Vector3::from(a.position) - Vector3::from(b.position)).norm()))
        .collect();
    let da: Vec<(f64, f64)> = pairs
        .iter()
        .map(|(a, b)| (a.t * k, orientation_distance(&rotation(a), &rotation(b))))
        .collect();
    let (dp, dp_unit) = scaled(dp, "m");
    let (da, da_unit) = scaled(da, "rad");
    let (position_label, positions) = panel_scaled(positions, "position", "m");
    let (angle_label, angles) = panel_scaled(angles, "ZYX angles", "rad");
    let mut figure =
        TimeSeriesFigure::new(title, x_label).panel(position_label, positions).panel(angle_label, angles);
    if !r.euler.completed() {
        // The Euler form stopped early: the quaternion form's pitch over the whole run, as a lone
        // curve (no legend over the part only the quaternion form reaches).
        figure = figure.panel(
            "θ, quaternion form [rad]",
            vec![Series::line("θ (quaternion form)", series(&r.quaternion, k, |s| s.euler[1]))],
        );
    }
    figure.panel(format!("Euler − quaternion ‖Δp‖ [{dp_unit}]"), vec![Series::line("‖Δp‖", dp)]).panel(
        format!("attitude difference [{da_unit}]"),
        vec![Series::line("angle between the two attitudes", da)],
    )
}

/// Values in a unit with an SI prefix that keeps the axis labels readable (m, µ, n, p).
fn scaled(points: Vec<(f64, f64)>, unit: &str) -> (Vec<(f64, f64)>, String) {
    let (factor, prefix) = prefix_for(points.iter().map(|p| p.1.abs()).fold(0.0, f64::max));
    (points.into_iter().map(|(t, v)| (t, v * factor)).collect(), format!("{prefix}{unit}"))
}

/// A panel's curves in one prefixed unit: `label` is the quantity, e.g. "position".
fn panel_scaled(mut series: Vec<Series>, label: &str, unit: &str) -> (String, Vec<Series>) {
    let top = series.iter().flat_map(|s| s.points.iter().map(|p| p.1.abs())).fold(0.0, f64::max);
    let (factor, prefix) = prefix_for(top);
    for s in &mut series {
        for p in &mut s.points {
            p.1 *= factor;
        }
    }
    (format!("{label} [{prefix}{unit}]"), series)
}

fn prefix_for(top: f64) -> (f64, &'static str) {
    match top {
        t if t == 0.0 || t >= 1.0 => (1.0, ""),
        t if t >= 1e-3 => (1e3, "m"),
        t if t >= 1e-6 => (1e6, "µ"),
        t if t >= 1e-9 => (1e9, "n"),
        t if t >= 1e-12 => (1e12, "p"),
        _ => (1e15, "f"),
    }
}

/// Every n-th point, so that dots stay readable (about 40 per curve), and always the last one,
/// so that the time axis reaches the end of the run.
fn thin(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let every = (points.len() / 40).max(1);
    let last = points.len().saturating_sub(1);
    points.into_iter().enumerate().filter(|(i, _)| i % every == 0 || *i == last).map(|(_, p)| p).collect()
}

type Getter = Box<dyn Fn(&Sample) -> f64>;

/// Nonlinear against linear: one panel per position or angle that moves.
pub fn linear_figure(name: &str, nonlinear: &Run, linear: &Run) -> TimeSeriesFigure {
    let horizon = nonlinear.last().t;
    let (x_label, k) = time_unit(horizon);
    let mut figure = TimeSeriesFigure::new(format!("Nonlinear vs linear at hover: {name}"), x_label);
    for i in 0..6 {
        let (label, unit, get): (&str, &str, Getter) = if i < 3 {
            (POSITION[i], "m", Box::new(move |s: &Sample| s.position[i]))
        } else {
            (ANGLES[i - 3], "rad", Box::new(move |s: &Sample| s.euler[i - 3]))
        };
        let moves = |run: &Run| run.samples.iter().any(|s| get(s).abs() > 1e-9);
        if !(moves(nonlinear) || moves(linear)) {
            continue;
        }
        let (y_label, curves) = panel_scaled(
            vec![
                Series::line(format!("{label} nonlinear"), series(nonlinear, k, &get)),
                Series::line(format!("{label} linear"), series(linear, k, &get)),
            ],
            label,
            unit,
        );
        figure = figure.panel(y_label, curves);
    }
    let dp: Vec<(f64, f64)> = nonlinear
        .samples
        .iter()
        .zip(&linear.samples)
        .map(|(a, b)| (a.t * k, (Vector3::from(a.position) - Vector3::from(b.position)).norm()))
        .collect();
    let (dp, unit) = scaled(dp, "m");
    figure.panel(format!("nonlinear − linear ‖Δp‖ [{unit}]"), vec![Series::line("‖Δp‖", dp)])
}
