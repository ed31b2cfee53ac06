//! The simulation core every chapter that flies the vehicle stands on (modelling, control,
//! simulation, hardware).
//!
//! - [`dynamics`]: the [`Dynamics`] trait, ẋ = f(t, x, u) with the input as an argument, and
//!   the [`StopReason`]s a run can end with.
//! - [`stepper`]: fixed-step RK4 and adaptive Dormand–Prince 5(4), advanced one interval at a
//!   time with the input held (no allocation per step).
//! - [`horizon`]: whole-horizon open-loop runs with the input a function of time, sampled at a
//!   fixed step (the modelling chapter's runs).
//! - [`closed_loop`]: a [`Controller`] at its own rate (zero-order hold), a [`Reference`] of
//!   time, [`Monitor`]s (bounds, contact), and a [`Log`] of named channels.
//! - [`linearize`]: Jacobians A, B at a point by central differences, and eigenvalues.

pub mod closed_loop;
pub mod dynamics;
pub mod horizon;
pub mod linearize;
pub mod log;
pub mod stepper;

pub use closed_loop::{
    Bounds, ClosedLoopRun, Controller, LoopSettings, Monitor, Outcome, Reference, RunSummary, check_settings,
    run_closed_loop, summarised,
};
pub use dynamics::{DIVERGENCE_BOUND, Dynamics, StopReason, require_bounded};
pub use horizon::{Integrated, SimulationError, integrate};
pub use linearize::{Eigenvalue, Linearization, eigenvalues, jacobian, linearize};
pub use log::Log;
pub use stepper::{Dopri5, Integrator, Rk4, StepStats, Stepper, rk4_step};
