//! The quadrotor model (book chapter "Modelling", report Part II).
//!
//! - [`vehicle`]: airframes as data (`examples/data/vehicle.toml`, `maze-vehicle.toml`,
//!   `crazyflie.toml`): constants, rotor layout, limits, air drag; the mixing matrix and the
//!   allocation of thrust and torques to rotor speeds.
//! - [`dynamics`]: the Newton–Euler model in Euler-angle form (12 states) and quaternion form
//!   (13 states), with the same physics.
//! - [`simulate`]: the model's runs on the sim core ([`crate::sim`]), read as samples of
//!   position, velocity and attitude; they stop with a reason when a run diverges or leaves
//!   the model's valid range.
//! - [`linear`]: the hover point and the analytic A, B.
//! - [`airframes`]: the bundled airframes side by side, each flying the hover hold.
//! - [`hover_hold`]: a small altitude-and-heading hold, the first closed loop on the sim core.
//! - [`open_loop`]: the report's open-loop runs (§2.1.4, §2.2.3); [`open_loop_check`] their JSON
//!   view for the cross-check.
//! - [`hover_study`]: the linear model against the nonlinear one (§2.3).
//! - [`compare`]: how far apart two runs are.
//! - [`terms`]: every term of the equations at stated states (§2.1.3, §2.2.2).

pub mod airframes;
pub mod compare;
pub mod dynamics;
pub mod hover_hold;
pub mod hover_study;
pub mod linear;
pub mod open_loop;
pub mod open_loop_check;
pub mod simulate;
pub mod terms;
pub mod vehicle;

pub use crate::sim::{Integrator, Outcome, SimulationError, StopReason};
pub use dynamics::{EulerModel, EulerState, Model, QuaternionModel, QuaternionState, RotorSpeeds, Sample, thrust_direction_and_euler_rates};
pub use airframes::{AirframeReport, fly_airframes};
pub use hover_hold::{HoverGains, HoverHold};
pub use linear::{HoverLinearization, LinearModel, hover_matrices};
pub use hover_study::HoverStudy;
pub use open_loop::{OpenLoopSpec, OpenLoopStudy, closed_form};
pub use simulate::{Run, hold, simulate};
pub use terms::{ModelTerms, TermsProblem, model_terms};
pub use vehicle::{Allocation, Rotor, Spin, Vehicle};
