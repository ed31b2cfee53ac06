//! The step-metrics table the Control chapter's answers share (attitude and position steps, the
//! Ziegler–Nichols flights) and the Simulation chapter's cascade steps: one row per stepped
//! channel, and a line for a run that stopped early.

use std::fmt;

use serde::Serialize;

use super::flight::ModelKind;
use super::metrics::StepMetrics;
use crate::fixed::fixed;
use crate::sim::{ClosedLoopRun, Outcome};

/// The metrics of one stepped channel of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelMetrics {
    /// Log channel ("φ", "θ", "ψ", "z").
    pub channel: String,
    /// The step's reference (SI: rad for angles, m for z).
    pub reference: f64,
    /// `None` when the run stopped before it had two samples.
    pub metrics: Option<StepMetrics>,
}

/// Shows a channel's value in its table unit (degrees for angles).
pub(crate) fn scale_of(channel: &str) -> (f64, &'static str) {
    if matches!(channel, "φ" | "θ" | "ψ") { (180.0 / std::f64::consts::PI, "°") } else { (1.0, "m") }
}

fn optional(value: Option<f64>, decimals: usize) -> String {
    value.map(|v| fixed(v, decimals).to_string()).unwrap_or_else(|| "never".to_string())
}

/// One row of the metrics table.
pub fn write_metrics_row(
    f: &mut fmt::Formatter<'_>,
    label: &str,
    model: ModelKind,
    c: &ChannelMetrics,
) -> fmt::Result {
    let (scale, unit) = scale_of(&c.channel);
    let channel = format!("{} [{unit}]", c.channel);
    match &c.metrics {
        Some(m) => writeln!(
            f,
            "{label:<24} {model:<9} {channel:<7} {:>8} {:>9} {:>9} {:>8} {:>9} {:>10}",
            optional(m.rise_time, 2),
            fixed(m.overshoot, 1),
            fixed(m.peak * scale, 3),
            fixed(m.peak_time, 2),
            optional(m.settling_time, 2),
            fixed(m.steady_state_error * scale, 4),
        ),
        None => writeln!(f, "{label:<24} {model:<9} {channel:<7} (no samples)"),
    }
}

/// The header of the step-metrics table the control chapter's answers share.
pub const METRICS_HEADER: &str = "step                     model     channel  rise [s] overshoot      peak  peak at  settling   ss error\n                                                              [%]              [s]       [s]";

/// Writes one line when `run` stopped early (when and why); nothing when it completed.
pub fn write_outcome(
    f: &mut fmt::Formatter<'_>,
    label: &str,
    model: ModelKind,
    run: &ClosedLoopRun,
) -> fmt::Result {
    if let Outcome::Stopped { t, reason } = &run.outcome {
        writeln!(f, "  {label} ({model}): stopped at t = {} s: {reason}", fixed(*t, 2))?;
    }
    Ok(())
}
