//! The quadrotor model (book chapter "Modelling", report Part II).
//!
//! - [`vehicle`]: the course vehicle's constants (`examples/data/vehicle.toml`), rotor
//!   geometry, thrust and torques, hover speed.
//! - [`dynamics`]: the Newton–Euler model in Euler-angle form (12 states) and quaternion form
//!   (13 states), with the same physics.
//! - [`simulate`]: Dormand–Prince and RK4 runs that stop with a reason when a run diverges or
//!   leaves the model's valid range.
//! - [`linear`]: the hover point and the analytic A, B.
//! - [`open_loop`]: the report's open-loop runs and the linear-vs-nonlinear comparison.
//! - [`attitude`]: the small ZYX and quaternion pieces the model needs.

pub mod attitude;
pub mod dynamics;
pub mod linear;
pub mod open_loop;
pub mod simulate;
pub mod vehicle;

pub use dynamics::{EulerModel, EulerState, Model, QuaternionModel, QuaternionState, Sample, StopReason};
pub use linear::{HoverLinearization, LinearModel, hover_matrices};
pub use open_loop::{HoverStudy, OpenLoopSpec, OpenLoopStudy, closed_form};
pub use simulate::{Integrator, Outcome, Run, SimulationError, simulate};
pub use vehicle::Vehicle;
