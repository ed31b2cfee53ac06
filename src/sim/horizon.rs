//! Whole-horizon runs with an input given as a function of time (open loop): adaptive
//! Dormand–Prince 5(4) with dense output from `ode_solvers`, or fixed-step RK4, sampled at a
//! fixed output step. A run that leaves the model's valid range stops there; the states after
//! it are never handed on.

use std::cell::Cell;

use nalgebra::SVector;
use ode_solvers::{Dopri5, System};

use super::dynamics::{Dynamics, StopReason};
use super::stepper::{Integrator, StepStats, rk4_step};
use crate::progress::Progress;

/// Why a run could not even start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// The horizon [s] is not finite or not positive.
    #[error("the horizon must be finite and greater than 0 s, got {0}")]
    BadHorizon(f64),
    /// The sample step [s] is not finite, not positive or longer than the horizon.
    #[error("the sample step must be finite, greater than 0 and at most the horizon, got {0}")]
    BadSampleStep(f64),
    /// A Dormand–Prince tolerance is not finite or not positive.
    #[error("tolerances must be finite and greater than 0, got rtol {rtol} and atol {atol}")]
    BadTolerance {
        /// Relative tolerance given.
        rtol: f64,
        /// Absolute tolerance given.
        atol: f64,
    },
    /// The RK4 step is not positive or does not divide the sample step.
    #[error(
        "the RK4 step {step} s must be greater than 0 and divide the sample step {sample_step} s a whole number of times"
    )]
    BadStep {
        /// The RK4 step [s].
        step: f64,
        /// The sample step it must divide [s].
        sample_step: f64,
    },
    /// The control period is not finite, not positive or longer than the horizon.
    #[error("the control period {period} s must be finite, greater than 0 and at most the horizon {horizon} s")]
    BadControlPeriod {
        /// The control period given [s].
        period: f64,
        /// The run's horizon [s].
        horizon: f64,
    },
    /// The run would take more steps or samples than this simulator allows.
    #[error("a run of {steps:e} steps or samples is more than the {limit:e} this simulator takes; make the step larger or the horizon shorter")]
    TooManySteps {
        /// Steps or samples the run would take.
        steps: f64,
        /// The most this simulator takes ([`MAX_SAMPLES`] or [`MAX_STEPS`]).
        limit: f64,
    },
    /// The initial state is outside the model's valid range, with the reason.
    #[error("the initial state is outside the model's valid range: {0}")]
    BadInitialState(StopReason),
}

/// The most output samples one run keeps, and the most fixed steps it takes: a bound on the
/// memory and time of any run, whatever a data file asks for.
pub const MAX_SAMPLES: f64 = 1e6;
/// The most fixed (RK4) steps one run takes.
pub const MAX_STEPS: f64 = 1e8;

/// The states of a run at its sample times, up to where it stopped.
#[derive(Debug, Clone)]
pub struct Integrated<const N: usize> {
    /// The sample times [s], from 0.
    pub times: Vec<f64>,
    /// The state at each sample time.
    pub states: Vec<SVector<f64, N>>,
    /// The integrator's cost.
    pub stats: StepStats,
    /// The integrator's own message when it gave up.
    pub failure: Option<String>,
}

/// Checks a horizon and a sample step as every run needs them.
pub fn check_horizon(horizon: f64, sample_step: f64) -> Result<(), SimulationError> {
    if !(horizon.is_finite() && horizon > 0.0) {
        return Err(SimulationError::BadHorizon(horizon));
    }
    if !(sample_step.is_finite() && sample_step > 0.0 && sample_step <= horizon * (1.0 + 1e-12)) {
        return Err(SimulationError::BadSampleStep(sample_step));
    }
    let samples = horizon / sample_step;
    if samples > MAX_SAMPLES {
        return Err(SimulationError::TooManySteps { steps: samples, limit: MAX_SAMPLES });
    }
    Ok(())
}

/// The bridge to `ode_solvers`: the model, its input, and whether a state went invalid.
struct Bridge<'m, D, U, const N: usize, const M: usize> {
    dynamics: &'m D,
    input: &'m U,
    stop: &'m Cell<bool>,
    progress: Progress,
    horizon: f64,
}

impl<D, U, const N: usize, const M: usize> System<f64, SVector<f64, N>> for Bridge<'_, D, U, N, M>
where
    D: Dynamics<N, M>,
    U: Fn(f64) -> SVector<f64, M>,
{
    fn system(&self, t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>) {
        *dy = self.dynamics.derivative(t, y, &(self.input)(t));
    }
    fn solout(&mut self, t: f64, y: &SVector<f64, N>, _dy: &SVector<f64, N>) -> bool {
        self.progress.at(t, self.horizon);
        if self.dynamics.check(y).is_err() {
            self.stop.set(true);
        }
        self.stop.get()
    }
}

// ANCHOR: integrate
/// Integrates ẋ = f(t, x, u(t)) from `x0` over [0, horizon], keeping the state every
/// `sample_step` seconds (the first sample is x0 at t = 0).
pub fn integrate<D, U, const N: usize, const M: usize>(
    dynamics: &D,
    input: &U,
    x0: SVector<f64, N>,
    horizon: f64,
    sample_step: f64,
    integrator: Integrator,
) -> Result<Integrated<N>, SimulationError>
where
    D: Dynamics<N, M>,
    U: Fn(f64) -> SVector<f64, M>,
{
    check_horizon(horizon, sample_step)?;
    dynamics.check(&x0).map_err(SimulationError::BadInitialState)?;
    match integrator {
        Integrator::Dopri5 { rtol, atol } => {
            if !(rtol.is_finite() && atol.is_finite() && rtol > 0.0 && atol > 0.0) {
                return Err(SimulationError::BadTolerance { rtol, atol });
            }
            let stop = Cell::new(false);
            let progress = Progress::new("integrating", "s");
            let bridge = Bridge { dynamics, input, stop: &stop, progress, horizon };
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
            let stats = result.as_ref().ok().map(|s| StepStats {
                accepted_steps: s.accepted_steps,
                rejected_steps: s.rejected_steps,
                evaluations: s.num_eval,
            });
            Ok(Integrated {
                times: t[..keep].to_vec(),
                states: y[..keep].to_vec(),
                stats: stats.unwrap_or_default(),
                failure: result.err().map(|e| e.to_string()),
            })
        }
        Integrator::Rk4 { step } => {
            let per_sample = (sample_step / step).round();
            if !(step > 0.0
                && per_sample >= 1.0
                && (per_sample * step - sample_step).abs() <= 1e-9 * sample_step)
            {
                return Err(SimulationError::BadStep { step, sample_step });
            }
            let total = (horizon / step).round();
            if total > MAX_STEPS {
                return Err(SimulationError::TooManySteps { steps: total, limit: MAX_STEPS });
            }
            let (total, every) = (total as u64, per_sample as u64);
            let mut times = Vec::with_capacity((total / every + 1) as usize);
            let mut states = Vec::with_capacity(times.capacity());
            let mut x = x0;
            times.push(0.0);
            states.push(x);
            let mut stats = StepStats::default();
            let mut progress = Progress::new("integrating", "s");
            for i in 0..total {
                // Times counted from 0 (not accumulated), so the last sample is at the horizon.
                let t = i as f64 * step;
                progress.at(t, horizon);
                x = rk4_step(dynamics, t, &x, &input(t), step);
                stats.accepted_steps += 1;
                stats.evaluations += 4;
                let invalid = dynamics.check(&x).is_err();
                if (i + 1) % every == 0 || invalid {
                    times.push((i + 1) as f64 * step);
                    states.push(x);
                    if invalid {
                        break;
                    }
                }
            }
            Ok(Integrated { times, states, stats, failure: None })
        }
    }
}
// ANCHOR_END: integrate
