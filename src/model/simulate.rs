//! Integrating a model over a horizon: adaptive Dormand–Prince 5(4) or fixed-step RK4, both
//! from `ode_solvers`, sampled at a fixed output step. A run that diverges or leaves the
//! model's valid range stops there and says why; it never hands NaNs on.

use std::cell::Cell;
use std::f64::consts::PI;
use std::fmt;

use nalgebra::SVector;
use ode_solvers::{Dopri5, Rk4, System};
use serde::{Deserialize, Serialize};

use super::dynamics::{Model, Sample, StopReason};

/// Which integrator, with its settings.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum Integrator {
    /// Adaptive Dormand–Prince 5(4) with relative and absolute tolerances; dense output.
    Dopri5 { rtol: f64, atol: f64 },
    /// Classical RK4 with a fixed step [s]; the sample step must be a whole number of steps.
    Rk4 { step: f64 },
}

impl fmt::Display for Integrator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Integrator::Dopri5 { rtol, atol } => write!(f, "Dopri5 (rtol {rtol:e}, atol {atol:e})"),
            Integrator::Rk4 { step } => write!(f, "RK4 (step {step:e} s)"),
        }
    }
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Outcome {
    /// Reached the horizon.
    Completed,
    /// Stopped early: the last good sample is at `t`.
    Stopped { t: f64, reason: StopReason },
}

/// A run: its samples (only valid ones), how it ended and what it cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    pub model: String,
    pub integrator: Integrator,
    pub samples: Vec<Sample>,
    pub outcome: Outcome,
    pub accepted_steps: u32,
    pub rejected_steps: u32,
    pub evaluations: u32,
    /// The largest |‖q‖ − 1| over the samples (0 for the Euler form).
    pub max_constraint_error: f64,
}

impl Run {
    pub fn last(&self) -> &Sample {
        self.samples.last().expect("a run has at least its initial sample")
    }
    pub fn completed(&self) -> bool {
        self.outcome == Outcome::Completed
    }
}

/// Why a run could not even start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    #[error("the horizon must be finite and greater than 0 s, got {0}")]
    BadHorizon(f64),
    #[error("the sample step must be finite, greater than 0 and at most the horizon, got {0}")]
    BadSampleStep(f64),
    #[error("tolerances must be finite and greater than 0, got rtol {rtol} and atol {atol}")]
    BadTolerance { rtol: f64, atol: f64 },
    #[error(
        "the RK4 step {step} s must be greater than 0 and divide the sample step {sample_step} s a whole number of times"
    )]
    BadStep { step: f64, sample_step: f64 },
    #[error("the initial state is outside the model's valid range: {0}")]
    BadInitialState(StopReason),
}

/// The bridge to `ode_solvers`: the model, and where a run first went wrong.
struct Bridge<'m, M, const N: usize> {
    model: &'m M,
    stop: &'m Cell<bool>,
}

impl<M: Model<N>, const N: usize> System<f64, SVector<f64, N>> for Bridge<'_, M, N> {
    fn system(&self, _t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>) {
        *dy = self.model.derivative(y);
    }
    fn solout(&mut self, _t: f64, y: &SVector<f64, N>, _dy: &SVector<f64, N>) -> bool {
        if self.model.check(y).is_err() {
            self.stop.set(true);
        }
        self.stop.get()
    }
}

// ANCHOR: simulate
/// Integrates `model` from `x0` over [0, horizon], sampling every `sample_step` seconds.
pub fn simulate<M: Model<N>, const N: usize>(
    model: &M,
    x0: SVector<f64, N>,
    horizon: f64,
    sample_step: f64,
    integrator: Integrator,
) -> Result<Run, SimulationError> {
    if !(horizon.is_finite() && horizon > 0.0) {
        return Err(SimulationError::BadHorizon(horizon));
    }
    if !(sample_step.is_finite() && sample_step > 0.0 && sample_step <= horizon * (1.0 + 1e-12)) {
        return Err(SimulationError::BadSampleStep(sample_step));
    }
    model.check(&x0).map_err(SimulationError::BadInitialState)?;
    let stop = Cell::new(false);
    let bridge = Bridge { model, stop: &stop };
    let (times, states, stats, failure) = match integrator {
        Integrator::Dopri5 { rtol, atol } => {
            if !(rtol.is_finite() && atol.is_finite() && rtol > 0.0 && atol > 0.0) {
                return Err(SimulationError::BadTolerance { rtol, atol });
            }
            // The first step is at most one sample long: from rest every rate is zero, and an
            // automatic first step could jump over a spin that has not started yet. After it
            // the error control alone sets the step. The run goes half a sample past the
            // horizon, so that the sample at the horizon is interpolated inside a step like
            // every other one (ode_solvers' extra end-point sample is less accurate).
            let end = horizon + 0.5 * sample_step;
            let mut solver = Dopri5::from_param(
                bridge,
                0.0,
                end,
                sample_step,
                x0,
                rtol,
                atol,
                0.9,
                0.04,
                0.2,
                10.0,
                end,
                sample_step,
                1_000_000,
                1000,
                ode_solvers::OutputType::Dense,
            );
            let result = solver.integrate();
            let (t, y) = solver.results().get();
            let keep = t.iter().take_while(|&&t| t <= horizon + 1e-6 * sample_step).count();
            let failure = result.as_ref().err().map(|e| e.to_string());
            (t[..keep].to_vec(), y[..keep].to_vec(), result.ok(), failure)
        }
        Integrator::Rk4 { step } => {
            let per_sample = (sample_step / step).round();
            if !(step > 0.0
                && per_sample >= 1.0
                && (per_sample * step - sample_step).abs() <= 1e-9 * sample_step)
            {
                return Err(SimulationError::BadStep { step, sample_step });
            }
            let mut solver = Rk4::new(bridge, 0.0, x0, horizon, step);
            let result = solver.integrate();
            let (t, y) = solver.results().get();
            let every = per_sample as usize;
            let (t, y): (Vec<f64>, Vec<SVector<f64, N>>) = t
                .iter()
                .zip(y)
                .enumerate()
                .filter(|(i, _)| i % every == 0)
                .map(|(_, (t, y))| (*t, *y))
                .unzip();
            let failure = result.as_ref().err().map(|e| e.to_string());
            (t, y, result.ok(), failure)
        }
    };
    let mut samples = Vec::with_capacity(times.len());
    let mut outcome = Outcome::Completed;
    let mut max_constraint_error: f64 = 0.0;
    for (t, x) in times.iter().zip(&states) {
        if let Err(reason) = model.check(x) {
            outcome = Outcome::Stopped { t: samples.last().map(|s: &Sample| s.t).unwrap_or(0.0), reason };
            break;
        }
        max_constraint_error = max_constraint_error.max(model.constraint_error(x));
        samples.push(model.sample(*t, x));
    }
    if outcome == Outcome::Completed {
        if let Some(message) = failure {
            let t = samples.last().map(|s| s.t).unwrap_or(0.0);
            outcome = Outcome::Stopped { t, reason: StopReason::IntegratorGaveUp(message) };
        } else if samples.last().is_none_or(|s| s.t < horizon * (1.0 - 1e-9)) {
            let t = samples.last().map(|s| s.t).unwrap_or(0.0);
            outcome = Outcome::Stopped {
                t,
                reason: StopReason::IntegratorGaveUp("stopped before the horizon".into()),
            };
        }
    }
    if model.angles_are_wrapped() {
        unwrap_angles(&mut samples);
    }
    let (accepted_steps, rejected_steps, evaluations) =
        stats.map(|s| (s.accepted_steps, s.rejected_steps, s.num_eval)).unwrap_or((0, 0, 0));
    Ok(Run {
        model: model.name().to_string(),
        integrator,
        samples,
        outcome,
        accepted_steps,
        rejected_steps,
        evaluations,
        max_constraint_error,
    })
}
// ANCHOR_END: simulate

/// Makes roll and yaw continuous along the samples (adds whole turns where one sample to the
/// next jumps by more than π). Needs samples closer than half a turn apart.
fn unwrap_angles(samples: &mut [Sample]) {
    for axis in [0, 2] {
        let mut offset = 0.0;
        for i in 1..samples.len() {
            let previous = samples[i - 1].euler[axis];
            let mut value = samples[i].euler[axis] + offset;
            while value - previous > PI {
                value -= 2.0 * PI;
                offset -= 2.0 * PI;
            }
            while value - previous < -PI {
                value += 2.0 * PI;
                offset += 2.0 * PI;
            }
            samples[i].euler[axis] = value;
        }
    }
}
