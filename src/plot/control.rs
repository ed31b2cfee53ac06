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

/// One panel per loop: the step responses of every gain set flown on it, with the reference.
pub fn tuning_figure(study: &crate::control::TuningStudy) -> TimeSeriesFigure {
    let mut figure = TimeSeriesFigure::new("Ziegler–Nichols gain sets flown on their loop's step (linear model)", "t [s]");
    let mut panels: Vec<(String, Vec<Series>)> = Vec::new();
    let mut add = |title: String, label: String, run: &ClosedLoopRun, channel: &str| {
        let i = panels.iter().position(|(t, _)| *t == title).unwrap_or_else(|| {
            panels.push((title.clone(), reference_series(run, channel)));
            panels.len() - 1
        });
        let n = panels[i].1.len() - 1;
        panels[i].1.extend(channel_series(label, run, channel).into_iter().map(|s| s.coloured(n)));
    };
    for s in &study.searches {
        for fl in &s.flights {
            let c = &fl.metrics.channel;
            add(format!("{c} step [{}]", scale(c).1), format!("{} rule from the search", fl.rule), &fl.run, c);
        }
    }
    for r in &study.report {
        for fl in &r.flights {
            let c = &fl.metrics.channel;
            add(format!("{c} step [{}]", scale(c).1), format!("{}, {}", r.reported.source, fl.rule), &fl.run, c);
        }
    }
    for (title, series) in panels {
        figure = figure.panel(title, series);
    }
    figure
}
