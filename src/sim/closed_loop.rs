//! The closed-loop runner: a controller sampled at its own rate drives a dynamics through a
//! zero-order hold, while the state is integrated with a stepper in between; a reference is a
//! function of time; the log carries state, input, reference and error as named channels.
//!
//! ```text
//!   t_k = k·T_c:  r = reference(t_k),  u = controller(t_k, x(t_k), r)   (held until t_k+1)
//!   [t_k, t_k+1]: ẋ = f(t, x, u), integrated by the stepper, checked after every step
//! ```

use nalgebra::SVector;
use serde::Serialize;

use super::dynamics::{Dynamics, StopReason};
use super::horizon::{MAX_SAMPLES, MAX_STEPS, SimulationError, check_horizon};
use super::log::Log;
use super::stepper::{Dopri5, Integrator, Rk4, StepStats, Stepper};
use crate::progress::Progress;

// ANCHOR: controller
/// A discrete-time controller with state (a PID integrator, a filter): called once per control
/// period with the measured state and the reference; its output is held until the next call.
///
/// `R` is the number of tracked outputs: [`Controller::tracked`] says which quantities of the
/// state the reference is compared with, so the log can show error = reference − tracked.
pub trait Controller<const N: usize, const M: usize, const R: usize> {
    /// The input to apply from time `t` for `dt` seconds.
    fn update(&mut self, t: f64, x: &SVector<f64, N>, reference: &SVector<f64, R>, dt: f64) -> SVector<f64, M>;
    /// The quantities of the state the reference asks for (e.g. z and ψ).
    fn tracked(&self, x: &SVector<f64, N>) -> SVector<f64, R>;
    /// Names of the tracked quantities, for the log's `reference …` and `error …` channels.
    fn tracked_names(&self) -> [&'static str; R];
}
// ANCHOR_END: controller

/// A reference: what the tracked quantities should be at time t.
pub trait Reference<const R: usize> {
    /// The reference at time `t` [s].
    fn at(&self, t: f64) -> SVector<f64, R>;
}

impl<F: Fn(f64) -> SVector<f64, R>, const R: usize> Reference<R> for F {
    fn at(&self, t: f64) -> SVector<f64, R> {
        self(t)
    }
}

/// A check run at every control instant (before the reference is read and the controller
/// called), besides the model's own: a bound on a state, contact with an obstacle, a route's
/// progress. Returning a reason stops the run there.
pub trait Monitor<const N: usize> {
    /// `Some(reason)` to stop the run at time `t` [s] with state `x`; `None` to go on.
    fn check(&mut self, t: f64, x: &SVector<f64, N>) -> Option<StopReason>;
}

/// Stops a run when state component `index` leaves [min, max].
#[derive(Debug, Clone)]
pub struct Bounds {
    /// The name the stop reason reports (as the log calls the state component).
    pub channel: String,
    /// The index of the watched state component.
    pub index: usize,
    /// The lower bound (same unit as the state component).
    pub min: f64,
    /// The upper bound (same unit as the state component).
    pub max: f64,
}

impl<const N: usize> Monitor<N> for Bounds {
    fn check(&mut self, _t: f64, x: &SVector<f64, N>) -> Option<StopReason> {
        let value = x[self.index];
        (!(self.min..=self.max).contains(&value)).then(|| StopReason::LeftBounds {
            channel: self.channel.clone(),
            value,
            min: self.min,
            max: self.max,
        })
    }
}

/// How a closed loop runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopSettings {
    /// [s]
    pub horizon: f64,
    /// The controller's sample period T_c [s]; the input is held over it.
    pub control_period: f64,
    /// The integrator between control instants (an RK4 step is cut to fit the period).
    pub integrator: Integrator,
    /// Log every this many control periods (1: every one).
    pub log_every: usize,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Outcome {
    /// Reached the horizon.
    Completed,
    /// Stopped early: the last good logged instant is at `t`.
    Stopped {
        /// The time of the last good logged instant [s].
        t: f64,
        /// Why the run stopped.
        reason: StopReason,
    },
}

/// A closed-loop run: its log (valid rows only), how it ended and what it cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosedLoopRun {
    /// The logged channels, valid rows only.
    pub log: Log,
    /// Whether the run reached its horizon or why it stopped.
    pub outcome: Outcome,
    /// The integrator's cost over the whole run.
    pub stats: StepStats,
    /// How many times the controller was called.
    pub control_updates: u64,
}

impl ClosedLoopRun {
    /// `true` when the run reached its horizon.
    pub fn completed(&self) -> bool {
        self.outcome == Outcome::Completed
    }

    /// The run without its log: how it ended, how long and what it cost.
    pub fn summary(&self) -> RunSummary<'_> {
        RunSummary {
            outcome: &self.outcome,
            end_time: self.log.times.last().copied(),
            samples: self.log.times.len(),
            stats: self.stats,
            control_updates: self.control_updates,
        }
    }
}

/// A closed-loop run without its log: what a study's JSON answer shows of each run (the samples
/// themselves are written by the examples' `--responses`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary<'a> {
    /// Whether the run reached its horizon or why it stopped.
    pub outcome: &'a Outcome,
    /// The time of the last logged row [s] (`None`: no row).
    pub end_time: Option<f64>,
    /// How many rows the log holds.
    pub samples: usize,
    /// The integrator's cost over the whole run.
    pub stats: StepStats,
    /// How many times the controller was called.
    pub control_updates: u64,
}

/// `#[serde(serialize_with = "crate::sim::summarised")]`: a run field of a study serialises as
/// its [`RunSummary`], so the study's JSON is its answer, not its thousands of samples.
pub fn summarised<S: serde::Serializer>(run: &ClosedLoopRun, s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&run.summary(), s)
}

fn channel_names<const N: usize, const M: usize, const R: usize>(
    dynamics: &impl Dynamics<N, M>,
    controller: &impl Controller<N, M, R>,
) -> Vec<String> {
    let mut names: Vec<String> = dynamics.state_names().iter().map(|s| s.to_string()).collect();
    names.extend(dynamics.input_names().iter().map(|s| s.to_string()));
    names.extend(controller.tracked_names().iter().map(|s| format!("reference {s}")));
    names.extend(controller.tracked_names().iter().map(|s| format!("error {s}")));
    names
}

// ANCHOR: run_closed_loop
/// Runs `controller` on `dynamics` from `x0` for the horizon of `settings`.
pub fn run_closed_loop<D, C, Ref, const N: usize, const M: usize, const R: usize>(
    dynamics: &D,
    controller: &mut C,
    reference: &Ref,
    x0: SVector<f64, N>,
    settings: LoopSettings,
    monitors: &mut [&mut dyn Monitor<N>],
) -> Result<ClosedLoopRun, SimulationError>
where
    D: Dynamics<N, M>,
    C: Controller<N, M, R>,
    Ref: Reference<R>,
{
    let updates = check_settings(&settings)?;
    dynamics.check(&x0).map_err(SimulationError::BadInitialState)?;
    match settings.integrator {
        Integrator::Rk4 { step } => {
            let mut stepper = Rk4::new(step);
            Ok(drive(dynamics, controller, reference, x0, settings, updates, &mut stepper, monitors))
        }
        Integrator::Dopri5 { rtol, atol } => {
            let mut stepper = Dopri5::new(rtol, atol);
            Ok(drive(dynamics, controller, reference, x0, settings, updates, &mut stepper, monitors))
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn drive<D, C, Ref, S, const N: usize, const M: usize, const R: usize>(
    dynamics: &D,
    controller: &mut C,
    reference: &Ref,
    x0: SVector<f64, N>,
    settings: LoopSettings,
    updates: u64,
    stepper: &mut S,
    monitors: &mut [&mut dyn Monitor<N>],
) -> ClosedLoopRun
where
    D: Dynamics<N, M>,
    C: Controller<N, M, R>,
    Ref: Reference<R>,
    S: Stepper<N, M>,
{
    let LoopSettings { horizon, control_period, log_every, .. } = settings;
    let log_every = log_every.max(1) as u64;
    let mut log = Log::new(channel_names(dynamics, controller));
    let rows = (updates / log_every + 2).min(MAX_SAMPLES as u64) as usize;
    log.reserve(rows);
    let mut x = x0;
    let mut outcome = Outcome::Completed;
    let mut last_good = 0.0;
    let mut u = SVector::<f64, M>::zeros();
    let mut k = 0;
    let stopped = |t: f64, reason| Outcome::Stopped { t, reason };
    let mut progress = Progress::new("flying", "s");
    loop {
        // Times counted from 0 (not accumulated), so the horizon is met exactly.
        let t = (k as f64 * control_period).min(horizon);
        progress.at(t, horizon);
        if let Some(reason) = monitors.iter_mut().find_map(|m| m.check(t, &x)) {
            outcome = stopped(last_good, reason);
            break;
        }
        let r = reference.at(t);
        let at_end = k == updates;
        if !at_end {
            let dt = ((k + 1) as f64 * control_period).min(horizon) - t;
            u = controller.update(t, &x, &r, dt);
            if let Some(i) = u.iter().position(|v| !v.is_finite()) {
                let reason = StopReason::ControllerNotFinite {
                    channel: dynamics.input_names()[i].to_string(),
                    value: u[i],
                };
                outcome = stopped(last_good, reason);
                break;
            }
        }
        if k % log_every == 0 || at_end {
            let y = controller.tracked(&x);
            log.push(t, x.iter().chain(u.iter()).chain(r.iter()).copied().chain((r - y).iter().copied()));
        }
        last_good = t;
        if at_end {
            break;
        }
        let t1 = ((k + 1) as f64 * control_period).min(horizon);
        if let Err(reason) = stepper.advance(dynamics, t, t1, &mut x, &u) {
            outcome = stopped(last_good, reason);
            break;
        }
        k += 1;
    }
    ClosedLoopRun { log, outcome, stats: stepper.stats(), control_updates: k }
}
// ANCHOR_END: run_closed_loop

/// Checks `settings` as [`run_closed_loop`] needs them, and returns the number of controller
/// updates the run takes. Data readers call it too, so that a setting the runner would refuse is
/// refused where it is read, with its file and line.
pub fn check_settings(settings: &LoopSettings) -> Result<u64, SimulationError> {
    let LoopSettings { horizon, control_period, integrator, log_every } = *settings;
    if !(horizon.is_finite() && horizon > 0.0) {
        return Err(SimulationError::BadHorizon(horizon));
    }
    if !(control_period.is_finite() && control_period > 0.0 && control_period <= horizon * (1.0 + 1e-12)) {
        return Err(SimulationError::BadControlPeriod { period: control_period, horizon });
    }
    check_horizon(horizon, control_period * log_every.max(1) as f64)?;
    let updates = (horizon / control_period * (1.0 - 1e-12)).ceil();
    if updates > MAX_STEPS {
        return Err(SimulationError::TooManySteps { steps: updates, limit: MAX_STEPS });
    }
    match integrator {
        Integrator::Rk4 { step } => {
            if !(step.is_finite() && step > 0.0) {
                return Err(SimulationError::BadStep { step, sample_step: control_period });
            }
            if (control_period / step).ceil() * updates > MAX_STEPS {
                return Err(SimulationError::TooManySteps { steps: horizon / step, limit: MAX_STEPS });
            }
        }
        Integrator::Dopri5 { rtol, atol } => {
            if !(rtol.is_finite() && atol.is_finite() && rtol > 0.0 && atol > 0.0) {
                return Err(SimulationError::BadTolerance { rtol, atol });
            }
        }
    }
    Ok(updates as u64)
}
