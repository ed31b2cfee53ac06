//! Figures of the Hardware chapter, composed from the shared primitives: the thrust-to-PWM
//! data with its fits and mappings, the calibrated route in the cage, and the acceptance flights
//! with their tests' bounds.

use super::{LegendAt, Series, TimeSeriesFigure, XyFigure};
use crate::hardware::mocap::{MocapStudy, Pairs};
use crate::hardware::thrust_map::PWM_FULL;
use crate::hardware::{AcceptanceStudy, HoopsStudy, OnboardStudy, ThrustPwmStudy};

/// Samples of a curve pwm(T) over thrust 0 ..= `t_max`, kept inside the PWM range.
fn curve(label: &str, t_max: f64, pwm: impl Fn(f64) -> f64) -> Series {
    let points = (0..=200)
        .map(|k| t_max * k as f64 / 200.0)
        .map(|t| (t, pwm(t)))
        .filter(|(_, p)| (0.0..=PWM_FULL).contains(p))
        .collect();
    Series::line(label, points)
}

/// The log (dots), the linear and quadratic fits, Bitcraze's map and the report's two mappings,
/// as PWM over the total thrust, with the hover thrust marked.
pub fn thrust_pwm_figure(study: &ThrustPwmStudy) -> XyFigure {
    let p = &study.problem;
    let full = p.firmware.full_thrust();
    let samples = study.samples.thrust.iter().copied().zip(study.samples.pwm.iter().copied()).collect();
    let poly = |c: &[f64], t: f64| c.iter().rev().fold(0.0, |acc, ci| acc * t + ci);
    let (lin, quad) = (study.linear.coefficients.clone(), study.quadratic.coefficients.clone());
    let (r, w) = (p.report, study.hover_thrust);
    let series = vec![
        Series::dots("log (synthetic)", samples).coloured(4),
        curve("Bitcraze map, inverted", full, |t| p.firmware.pwm_for(t).unwrap_or(f64::NAN)).coloured(6),
        curve("fitted linear", full, |t| poly(&lin, t)).coloured(0),
        curve("fitted quadratic", full, |t| poly(&quad, t)).coloured(2),
        curve("report regression (u = T)", full, |t| r.regression.pwm(t)).coloured(1),
        curve("report hover-anchored (u = T - m g)", full, |t| r.hover_anchored.pwm(t - w)).coloured(3),
        Series::dots("hover thrust m g", (0..=40).map(|k| (w, PWM_FULL * k as f64 / 40.0)).collect())
            .coloured(4),
    ];
    let mut figure = XyFigure::new(
        "Thrust to PWM: log, fits and mappings (report §7.2)",
        "total thrust T [N]",
        "PWM",
        series,
    );
    figure.x_range = Some((0.0, full));
    figure.y_range = Some((0.0, PWM_FULL));
    figure.legend = LegendAt::Below;
    figure
}

/// Top view of the cage: the A* route in motion-capture coordinates and the first sample's
/// measured calibration points.
pub fn mocap_figure(study: &MocapStudy, pairs: &[Pairs]) -> XyFigure {
    let route: Vec<(f64, f64)> = study.route.iter().map(|w| (w.position[0], w.position[1])).collect();
    let mut series = vec![
        Series::line("A* route, calibrated (top view)", route.clone()).coloured(0),
        Series::dots("waypoints", route).coloured(0),
    ];
    for (i, (s, p)) in study.samples.iter().zip(pairs).enumerate() {
        series.push(
            Series::dots(
                format!("calibration points: {}", s.name),
                p.iter().map(|(_, w)| (w[0], w[1])).collect(),
            )
            .coloured(i + 1),
        );
    }
    let xs = series.iter().flat_map(|s| s.points.iter().map(|p| p.0)).collect::<Vec<_>>();
    let mut figure =
        XyFigure::new("The maze route in the motion-capture cage (report §7.1)", "x [m]", "y [m]", series);
    figure.x_range = Some(super::padded_range(xs, 0.05));
    figure.legend = LegendAt::Below;
    figure
}

/// The hover flight's errors with the ±radius band, and the step flight's x with the target and
/// the overshoot allowance.
pub fn acceptance_figure(study: &AcceptanceStudy) -> TimeSeriesFigure {
    let p = &study.problem;
    let band = |times: &[f64], level: f64, label: &str| {
        Series::dots(label, times.iter().step_by(25).map(|&t| (t, level)).collect()).coloured(6)
    };
    let hover = &study.hover_run;
    let mut errors: Vec<Series> = Vec::new();
    for (i, (axis, reference)) in [("x", 0.0), ("y", 0.0), ("z", p.hover.height)].into_iter().enumerate() {
        if let Some(points) = hover.log.series(axis) {
            errors.push(
                Series::line(
                    format!("{axis} error"),
                    points.into_iter().map(|(t, v)| (t, v - reference)).collect(),
                )
                .coloured(i),
            );
        }
    }
    errors.push(band(&hover.log.times, p.hover.radius, "+radius"));
    errors.push(band(&hover.log.times, -p.hover.radius, "-radius"));
    let step = &study.step_run;
    let mut x = Vec::new();
    if let Some(points) = step.log.series("x") {
        x.push(Series::line("x", points).coloured(0));
    }
    x.push(band(&step.log.times, p.step.x, "target"));
    x.push(band(&step.log.times, p.step.x + p.step.max_overshoot, "target + allowed overshoot").coloured(1));
    TimeSeriesFigure::new("Acceptance flights on the simulated Crazyflie (report §7.2)", "t [s]")
        .panel("hover: error [m]", errors)
        .panel("step: x [m]", x)
}

/// The hoops flight seen from above: each hoop as the segment its rim makes in the top view,
/// the corridors as boxes, the planned trajectory (dots) and both flights.
pub fn hoops_top_view(study: &HoopsStudy) -> XyFigure {
    let mut series = Vec::new();
    let plan = &study.trajectory;
    let (t0, t1) = plan.duration();
    let planned =
        (0..=300).map(|k| plan.point(0, t0 + (t1 - t0) * k as f64 / 300.0)).map(|p| (p[0], p[1])).collect();
    series.push(Series::dots("planned trajectory", planned).coloured(6));
    for (i, f) in study.flights.iter().enumerate() {
        let log = &f.flight.run.log;
        let (x, y) = (log.channel("x").unwrap_or_default(), log.channel("y").unwrap_or_default());
        let ending = if f.contact.is_some() { " (hit a rim)" } else { "" };
        let label = if f.feed_forward { "flown with feed-forward" } else { "flown as the report did" };
        series.push(Series::line(format!("{label}{ending}"), x.into_iter().zip(y).collect()).coloured(i));
    }
    for h in &study.hoops {
        // The rim seen from above: the horizontal direction in the hoop's plane.
        let n = h.unit_normal();
        let across = nalgebra::Vector3::new(-n.y, n.x, 0.0);
        let across = if across.norm() > 1e-9 { across.normalize() } else { nalgebra::Vector3::x() };
        let c = nalgebra::Vector3::from(h.centre);
        let (a, b) = (c + h.radius * across, c - h.radius * across);
        series.push(Series::line(h.name.clone(), vec![(a.x, a.y), (b.x, b.y)]).coloured(3));
    }
    let mut figure = XyFigure::new(
        "Four hoops from above (report §7.3): corridors, plan and flights",
        "x [m]",
        "y [m]",
        series,
    );
    figure.boxes = study
        .snap
        .corridors
        .iter()
        .enumerate()
        .map(|(i, c)| ((c.lower[0], c.lower[1]), (c.upper[0], c.upper[1]), format!("{}", i + 1)))
        .collect();
    figure.legend = LegendAt::Below;
    figure.size = (640, 720);
    figure
}

/// Height and distance from the trajectory over time for both flights, with the times the
/// plan passes each hoop.
pub fn hoops_over_time(study: &HoopsStudy) -> TimeSeriesFigure {
    let plan = &study.trajectory;
    let (t0, t1) = plan.duration();
    let mut heights = vec![
        Series::dots(
            "planned z",
            (0..=300).map(|k| t0 + (t1 - t0) * k as f64 / 300.0).map(|t| (t, plan.point(0, t)[2])).collect(),
        )
        .coloured(6),
    ];
    let mut errors = Vec::new();
    for (i, f) in study.flights.iter().enumerate() {
        let label = if f.feed_forward { "with feed-forward" } else { "as the report did" };
        if let Some(z) = f.flight.run.log.series("z") {
            heights.push(Series::line(format!("z {label}"), z).coloured(i));
        }
        let distance = f.flight.error_distances();
        errors.push(Series::line(format!("distance {label}"), distance).coloured(i));
    }
    let rims: Vec<(f64, f64)> = study
        .hoops
        .iter()
        .zip(&study.hoop_times)
        .flat_map(|(h, &t)| [(t, h.centre[2] - h.radius), (t, h.centre[2] + h.radius)])
        .collect();
    heights.push(Series::dots("hoop rims (bottom, top) at the planned pass", rims).coloured(3));
    TimeSeriesFigure::new("Through the hoops over time (report §7.3)", "t [s]")
        .panel("z [m]", heights)
        .panel("distance from the trajectory [m]", errors)
}

/// §7.1 seen from above and from the side, in the spirit of the report's figures 43–44: the
/// route's waypoints and both flights, (a) the onboard position controller, (b) our cascade.
pub fn onboard_views(study: &OnboardStudy) -> XyFigure {
    let mut series = Vec::new();
    let route: Vec<(f64, f64)> = study.waypoints.iter().map(|w| (w[0], w[1])).collect();
    series.push(Series::line("route (waypoints joined)", route.clone()).coloured(6));
    series.push(Series::dots("waypoints", route).coloured(6));
    for (i, run) in study.runs.iter().enumerate() {
        let log = &run.flight.run.log;
        let (x, y) = (log.channel("x").unwrap_or_default(), log.channel("y").unwrap_or_default());
        series.push(Series::line(run.name.clone(), x.into_iter().zip(y).collect()).coloured(i));
    }
    let mut figure = XyFigure::new(
        "Report §7.1 from above: the maze route in the cage, flown two ways",
        "x [m]",
        "y [m]",
        series,
    );
    figure.legend = LegendAt::Below;
    figure.size = (640, 720);
    figure
}

/// §7.1 over time: each flight's height against the plan's, and its distance from the waypoint
/// it is flying to.
pub fn onboard_over_time(study: &OnboardStudy) -> TimeSeriesFigure {
    let end = study.runs.iter().filter_map(|r| r.flight.run.log.times.last().copied()).fold(0.0, f64::max);
    let waypoint = |t: f64| {
        study.waypoints[((t / study.segment).floor().max(0.0) as usize).min(study.waypoints.len() - 1)]
    };
    let samples: Vec<f64> = (0..=600).map(|k| end * k as f64 / 600.0).collect();
    let hold_end = study.segment * study.waypoints.len() as f64;
    let planned: Vec<(f64, f64)> =
        samples.iter().filter(|&&t| t < hold_end).map(|&t| (t, waypoint(t)[2])).collect();
    let mut heights = vec![Series::line("waypoint z", planned).coloured(6)];
    let mut distances = Vec::new();
    for (i, run) in study.runs.iter().enumerate() {
        let log = &run.flight.run.log;
        let (x, y, z) = (
            log.channel("x").unwrap_or_default(),
            log.channel("y").unwrap_or_default(),
            log.channel("z").unwrap_or_default(),
        );
        heights.push(
            Series::line(run.name.clone(), log.times.iter().copied().zip(z.iter().copied()).collect())
                .coloured(i),
        );
        let d = log
            .times
            .iter()
            .enumerate()
            .filter(|&(_, &t)| t < hold_end)
            .map(|(j, &t)| {
                let w = waypoint(t);
                (t, ((x[j] - w[0]).powi(2) + (y[j] - w[1]).powi(2) + (z[j] - w[2]).powi(2)).sqrt())
            })
            .collect();
        distances.push(Series::line(run.name.clone(), d).coloured(i));
    }
    TimeSeriesFigure::new("Report §7.1 over time: height, and distance from the waypoint flown to", "t [s]")
        .panel("z [m]", heights)
        .panel("distance [m]", distances)
}
