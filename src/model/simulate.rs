//! The modelling chapter's runs on the sim core: integrate one form of the model with its
//! rotor speeds a function of time ([`crate::sim::integrate`]), and read every sample as the
//! quadrotor's position, velocity and attitude. A run that diverges or leaves the model's
//! valid range stops there and says why; it never hands NaNs on.

use std::f64::consts::PI;

use nalgebra::SVector;
use serde::Serialize;

use super::dynamics::{Model, RotorSpeeds, Sample};
use crate::sim::{Integrator, Outcome, SimulationError, StopReason, integrate};

/// A run: its samples (only valid ones), how it ended and what it cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    /// The form integrated (Euler or quaternion), as its `name()` says.
    pub model: String,
    /// The integrator and its settings.
    pub integrator: Integrator,
    /// The samples, from t = 0, up to the last valid one.
    pub samples: Vec<Sample>,
    /// Whether the run reached its horizon or why it stopped.
    pub outcome: Outcome,
    /// Steps that met the tolerance.
    pub accepted_steps: u32,
    /// Steps rejected by the error control.
    pub rejected_steps: u32,
    /// Evaluations of the derivative.
    pub evaluations: u32,
    /// The largest |‖q‖ − 1| over the samples (0 for the Euler form).
    pub max_constraint_error: f64,
}

impl Run {
    /// The last valid sample (a run always has its initial one: the initial state is checked
    /// before a run starts).
    pub fn last(&self) -> &Sample {
        &self.samples[self.samples.len() - 1]
    }
    /// `true` when the run reached its horizon.
    pub fn completed(&self) -> bool {
        self.outcome == Outcome::Completed
    }
}

/// Rotor speeds held constant: the input of every open-loop run.
pub fn hold(rotor_speeds: [f64; 4]) -> impl Fn(f64) -> RotorSpeeds {
    let u = RotorSpeeds::from(rotor_speeds);
    move |_| u
}

// ANCHOR: simulate
/// Integrates `model` from `x0` over [0, horizon] with rotor speeds `input(t)`, sampling every
/// `sample_step` seconds.
pub fn simulate<M: Model<N>, const N: usize>(
    model: &M,
    input: &impl Fn(f64) -> RotorSpeeds,
    x0: SVector<f64, N>,
    horizon: f64,
    sample_step: f64,
    integrator: Integrator,
) -> Result<Run, SimulationError> {
    let run = integrate(model, input, x0, horizon, sample_step, integrator)?;
    let mut samples = Vec::with_capacity(run.times.len());
    let mut outcome = Outcome::Completed;
    let mut max_constraint_error: f64 = 0.0;
    for (t, x) in run.times.iter().zip(&run.states) {
        if let Err(reason) = model.check(x) {
            outcome = Outcome::Stopped { t: samples.last().map(|s: &Sample| s.t).unwrap_or(0.0), reason };
            break;
        }
        max_constraint_error = max_constraint_error.max(model.constraint_error(x));
        samples.push(model.sample(*t, x));
    }
    if samples.is_empty() {
        // The integrator failed before its first output; x0 itself was checked valid.
        samples.push(model.sample(0.0, &x0));
    }
    if outcome == Outcome::Completed {
        let t = samples.last().map(|s| s.t).unwrap_or(0.0);
        if let Some(message) = run.failure {
            outcome = Outcome::Stopped { t, reason: StopReason::IntegratorGaveUp(message) };
        } else if samples.last().is_none_or(|s| s.t < horizon * (1.0 - 1e-9)) {
            outcome = Outcome::Stopped {
                t,
                reason: StopReason::IntegratorGaveUp("stopped before the horizon".into()),
            };
        }
    }
    if model.angles_are_wrapped() {
        for axis in [0, 2] {
            let raw: Vec<f64> = samples.iter().map(|s| s.euler[axis]).collect();
            for (s, angle) in samples.iter_mut().zip(unwrap_angles(&raw)) {
                s.euler[axis] = angle;
            }
        }
    }
    Ok(Run {
        model: model.name().to_string(),
        integrator,
        samples,
        outcome,
        accepted_steps: run.stats.accepted_steps,
        rejected_steps: run.stats.rejected_steps,
        evaluations: run.stats.evaluations,
        max_constraint_error,
    })
}
// ANCHOR_END: simulate

/// One angle along a run made continuous: whole turns added where one sample to the next jumps
/// by more than π. Needs samples closer than half a turn apart (the data file's sample steps).
///
/// **Task** `unwrap_angles` (`scripts/task.sh start unwrap_angles`). `angles` [rad] is one
/// angle (roll or yaw) at successive samples, as read back from a rotation with atan2: each in
/// (−π, π], so a steady spin jumps by about −2π each time it passes π. Return the angles made
/// continuous, as many as given: the first as it is, and each next one moved by the whole
/// number of turns 2πk (k may be any integer, negative too) that brings it within π of the
/// value returned just before it; a step of exactly ±π stays as it is. So a spin of 16 turns
/// reads 100 rad at its end, not the last turn's remainder. An empty list gives an empty list;
/// no errors. Checked by `tests/tasks/model.rs` and the open-loop answer, whose quaternion-form
/// roll and yaw columns are made continuous with it.
pub fn unwrap_angles(angles: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(angles.len());
    // The turns added so far: the next raw angle is most likely as many turns on.
    let mut offset = 0.0;
    for &raw in angles {
        let Some(&previous) = out.last() else {
            out.push(raw);
            continue;
        };
        let mut value = raw + offset;
        while value - previous > PI {
            value -= 2.0 * PI;
            offset -= 2.0 * PI;
        }
        while value - previous < -PI {
            value += 2.0 * PI;
            offset += 2.0 * PI;
        }
        out.push(value);
    }
    out
}
