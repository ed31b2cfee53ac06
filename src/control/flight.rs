//! One closed-loop flight of the Control chapter on either model of the course quadrotor: the
//! hover linearization (§3.1, §3.3 linearized) or the nonlinear Euler form (§3.2, §3.3), from
//! hover, inside bounds that turn an unstable loop into a result with the time it left them.

use std::fmt;

use nalgebra::SVector;
use serde::Serialize;

use crate::model::{EulerModel, EulerState, LinearModel, Vehicle};
use crate::sim::{
    Bounds, ClosedLoopRun, Controller, LoopSettings, Monitor, Reference, SimulationError, run_closed_loop,
};

/// Which model a run flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ModelKind {
    /// δẋ = A δx + B δΩ at hover (report §2.3).
    Linear,
    /// The Newton–Euler model, Euler form (report §2.1).
    Nonlinear,
}

impl ModelKind {
    /// Both models, linear first.
    pub const BOTH: [ModelKind; 2] = [ModelKind::Linear, ModelKind::Nonlinear];
}

impl fmt::Display for ModelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(match self {
            ModelKind::Linear => "linear",
            ModelKind::Nonlinear => "nonlinear",
        })
    }
}

// ANCHOR: bounds
/// A run stops when a position leaves ±this [m] (far beyond the drift of a held 10° tilt over
/// the longest run, 200 s) ...
pub const POSITION_BOUND: f64 = 1e6;
/// ... or roll or pitch leave ±this [rad] (60°: far outside every step of the chapter).
pub const TILT_BOUND: f64 = std::f64::consts::FRAC_PI_3;
// ANCHOR_END: bounds

fn flight_bounds() -> Vec<Bounds> {
    let bound = |channel: &str, index: usize, limit: f64| Bounds {
        channel: channel.to_string(),
        index,
        min: -limit,
        max: limit,
    };
    vec![
        bound("x", 0, POSITION_BOUND),
        bound("y", 1, POSITION_BOUND),
        bound("z", 2, POSITION_BOUND),
        bound("φ", 6, TILT_BOUND),
        bound("θ", 7, TILT_BOUND),
    ]
}

// ANCHOR: fly
/// Flies `controller` on the `model` of `vehicle` from `x0`, within the chapter's bounds.
pub fn fly<C, R>(
    model: ModelKind,
    vehicle: &Vehicle,
    controller: &mut C,
    reference: &R,
    x0: EulerState,
    settings: LoopSettings,
) -> Result<ClosedLoopRun, SimulationError>
where
    C: Controller<12, 4, 4>,
    R: Reference<4>,
{
    let mut bounds = flight_bounds();
    let mut monitors: Vec<&mut dyn Monitor<12>> =
        bounds.iter_mut().map(|b| b as &mut dyn Monitor<12>).collect();
    match model {
        ModelKind::Linear => {
            run_closed_loop(&LinearModel::new(vehicle), controller, reference, x0, settings, &mut monitors)
        }
        ModelKind::Nonlinear => {
            run_closed_loop(&EulerModel { vehicle }, controller, reference, x0, settings, &mut monitors)
        }
    }
}
// ANCHOR_END: fly

/// A constant reference from t = 0: the step.
pub fn step_reference(value: SVector<f64, 4>) -> impl Fn(f64) -> SVector<f64, 4> {
    move |_t| value
}
