//! Figures of the Control chapter: step responses of both models with their reference, and
//! what else moved.

use super::{Series, TimeSeriesFigure};
use crate::control::attitude_step::{AttitudeStepRun, AttitudeStepStudy};
use crate::control::flight::ModelKind;
use crate::sim::ClosedLoopRun;

const DEGREES: f64 = 180.0 / std::f64::consts::PI;

/// The unit a channel is drawn in: degrees for angles, metres for positions.
fn scale(channel: &str) -> (f64, &'static str) {
    if matches!(channel, "φ" | "θ" | "ψ") { (DEGREES, "°") } else { (1.0, "m") }
}

/// One channel of a run as a curve in its drawing unit.
pub fn channel_series(label: impl Into<String>, run: &ClosedLoopRun, channel: &str) -> Vec<Series> {
    let (k, _) = scale(channel);
    run.log
        .series(channel)
        .map(|points| vec![Series::line(label, points.into_iter().map(|(t, v)| (t, v * k)).collect())])
        .unwrap_or_default()
}

/// The reference of a channel (the log's `reference …` channel), drawn dotted.
pub fn reference_series(run: &ClosedLoopRun, channel: &str) -> Vec<Series> {
    let (k, _) = scale(channel);
    run.log
        .series(&format!("reference {channel}"))
        .map(|points| vec![Series::dots("reference", points.into_iter().step_by(25).map(|(t, v)| (t, v * k)).collect()).coloured(6)])
        .unwrap_or_default()
}

fn model_colour(model: ModelKind) -> usize {
    match model {
        ModelKind::Linear => 0,
        ModelKind::Nonlinear => 1,
    }
}

/// One panel per step: the stepped channel on both models, with its reference; then the drift
/// of the steps that tilt the thrust.
pub fn attitude_step_figure(study: &AttitudeStepStudy) -> TimeSeriesFigure {
    let mut figure = TimeSeriesFigure::new("Steps from hover, attitude + altitude controller (report §3.1, §3.2)", "t [s]");
    for step in &study.problem.step {
        let runs: Vec<&AttitudeStepRun> = study.runs.iter().filter(|r| r.step.name == step.name).collect();
        let Some(channel) = runs.first().and_then(|r| r.metrics.first()).map(|m| m.channel.clone()) else { continue };
        let (_, unit) = scale(&channel);
        let mut series = Vec::new();
        for r in &runs {
            series.extend(channel_series(format!("{} model", r.model), &r.run, &channel).into_iter().map(|s| s.coloured(model_colour(r.model))));
        }
        if let Some(r) = runs.first() {
            series.extend(reference_series(&r.run, &channel));
        }
        figure = figure.panel(format!("{}: {channel} [{unit}]", step.name), series);
    }
    let mut drift = Vec::new();
    for r in study.runs.iter().filter(|r| r.model == ModelKind::Nonlinear) {
        for (channel, moved) in [("x", r.step.pitch != 0.0), ("y", r.step.roll != 0.0)] {
            if moved {
                let colour = if channel == "x" { 2 } else { 3 };
                drift.extend(channel_series(format!("{channel} under {} (nonlinear)", r.step.name), &r.run, channel).into_iter().map(|s| s.coloured(colour)));
            }
        }
    }
    if !drift.is_empty() {
        figure = figure.panel("uncontrolled drift [m]", drift);
    }
    figure
}

/// The Ziegler–Nichols figures, each with its own time axis: one per search that found K_u (both
/// rules' gains flown), `ziegler_nichols_<search>.svg`, and one of the report's values,
/// `ziegler_nichols_report.svg` (one panel per loop). Returned as (file name, figure).
pub fn tuning_figures(study: &crate::control::TuningStudy) -> Vec<(String, TimeSeriesFigure)> {
    let mut figures = Vec::new();
    for s in study.searches.iter().filter(|s| !s.flights.is_empty()) {
        let c = &s.flights[0].metrics.channel;
        let mut series = reference_series(&s.flights[0].run, c);
        for (i, fl) in s.flights.iter().enumerate() {
            series.extend(channel_series(format!("{} rule", fl.rule), &fl.run, c).into_iter().map(|x| x.coloured(i)));
        }
        let title = format!("Ziegler–Nichols on the {} loop: both rules' gains from the search (linear model)", s.spec.name);
        let figure = TimeSeriesFigure::new(title, "t [s]").panel(format!("{c} [{}]", scale(c).1), series);
        figures.push((format!("ziegler_nichols_{}.svg", super::slug(&s.spec.name)), figure));
    }
    let mut report = TimeSeriesFigure::new("The report's K_c and T_c flown: as stated, and by the classic rule (linear model)", "t [s]");
    let mut channels: Vec<&str> = study.report.iter().filter_map(|r| r.flights.first()).map(|f| f.metrics.channel.as_str()).collect();
    channels.dedup();
    for c in channels {
        let mut series = Vec::new();
        for r in study.report.iter().filter(|r| r.flights.first().is_some_and(|f| f.metrics.channel == c)) {
            if series.is_empty() {
                series.extend(reference_series(&r.flights[0].run, c));
            }
            for fl in &r.flights {
                let n = series.len() - 1;
                series.extend(channel_series(format!("{}, {}", r.reported.source, fl.rule), &fl.run, c).into_iter().map(|x| x.coloured(n)));
            }
        }
        report = report.panel(format!("{c} [{}]", scale(c).1), series);
    }
    if !study.report.is_empty() {
        figures.push(("ziegler_nichols_report.svg".to_string(), report));
    }
    figures
}

/// x, y and z of every step on both models from hover, with their references; then z of the
/// dropped runs, where the dip is.
pub fn position_step_figure(study: &crate::control::PositionStepStudy) -> TimeSeriesFigure {
    use crate::control::position_step::Start;
    let mut figure = TimeSeriesFigure::new("Position steps, cascaded controller (report §3.3)", "t [s]");
    for step in &study.problem.step {
        let mut series = Vec::new();
        for r in study.runs.iter().filter(|r| r.step.name == step.name && r.start == Start::Hover) {
            for (k, c) in ["x", "y"].iter().enumerate() {
                let label = format!("{c}, {} model", r.model);
                series.extend(channel_series(label, &r.run, c).into_iter().map(|s| s.coloured(2 * k + model_colour(r.model))));
            }
        }
        if let Some(r) = study.runs.iter().find(|r| r.step.name == step.name) {
            series.extend(reference_series(&r.run, if step.x != 0.0 { "x" } else { "y" }));
        }
        figure = figure.panel(format!("{} from hover: x, y [m]", step.name), series);
    }
    let mut z = Vec::new();
    for (i, r) in study.runs.iter().filter(|r| r.model == ModelKind::Nonlinear).enumerate() {
        z.extend(channel_series(format!("{} ({})", r.step.name, r.start), &r.run, "z").into_iter().map(|s| s.coloured(i)));
    }
    figure.panel("z, nonlinear model [m]", z)
}
