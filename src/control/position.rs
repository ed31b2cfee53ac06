//! The cascaded position loop (report §3.3): x and y errors through PIDs whose outputs are
//! horizontal accelerations, rotated by the yaw into the body frame and turned into tilt
//! references by the hover relation, feeding the attitude loop.
//!
//! ```text
//! (a_x, a_y) = PID(p* − p; ṗ)                         world frame [m/s²]
//! a_b = R_z(ψ)ᵀ (a_x, a_y)                            the same demand in the body frame
//! θ* = a_b,x / g,   φ* = −a_b,y / g                    at hover ẍ = g θ and ÿ = −g φ
//! ```
//!
//! The signs are the report's relation matrix [0 −1 0; 1 0 0] of §8.2.1. Its listing shows no
//! 1/g; the chapter explains why the report's gains only make sense as accelerations.

use nalgebra::SVector;
use serde::Serialize;

use super::attitude::{AttitudeController, AttitudeReference, AttitudeSettings};
use super::pid::{Pid, PidSettings};
use crate::model::{EulerState, RotorSpeeds, Vehicle};
use crate::sim::Controller;

/// Which rotation turns the world-frame demand into the heading frame. The report's §6.2 argues
/// for the transpose: R_z(ψ) maps heading to world, so R_z(ψ)ᵀ maps world to heading. The other
/// is there so the Simulation chapter can show what happens without it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub enum HeadingRotation {
    /// a_b = R_z(ψ)ᵀ a: world to heading frame (right).
    #[default]
    Transposed,
    /// a_b = R_z(ψ) a: the matrix as given, body to world (wrong unless ψ = 0).
    AsGiven,
}

/// The reference of the position loop: x*, y*, z* [m] and ψ* [rad].
pub type PositionReference = SVector<f64, 4>;

// ANCHOR: position_controller
/// The position loop around the attitude loop, with both loops' state.
#[derive(Debug, Clone)]
pub struct PositionController<'a> {
    /// The inner attitude + altitude loop, which receives the tilt references.
    pub attitude: AttitudeController<'a>,
    /// How the demand is rotated into the heading frame (the transpose, unless a study asks).
    pub heading: HeadingRotation,
    pids: [Pid; 2],
}

impl<'a> PositionController<'a> {
    /// `horizontal` is the x and y loops' PID (output: an acceleration in m/s² per metre).
    pub fn new(vehicle: &'a Vehicle, horizontal: PidSettings, attitude: AttitudeSettings) -> Self {
        Self::with_axes(vehicle, horizontal, horizontal, attitude)
    }

    /// As [`PositionController::new`], with an x and a y PID of their own (the report's §7.2
    /// gains differ per axis).
    pub fn with_axes(
        vehicle: &'a Vehicle,
        x: PidSettings,
        y: PidSettings,
        attitude: AttitudeSettings,
    ) -> Self {
        Self {
            attitude: AttitudeController::new(vehicle, attitude),
            heading: HeadingRotation::Transposed,
            pids: [Pid::new(x), Pid::new(y)],
        }
    }

    /// This controller with both loops' PIDs running at rest before the first update
    /// ([`Pid::running_at_rest`]): the other start rule.
    pub fn running_at_rest(mut self) -> Self {
        self.attitude = self.attitude.running_at_rest();
        self.pids = self.pids.map(Pid::running_at_rest);
        self
    }

    /// The attitude reference (φ*, θ*, ψ*, z*) for position reference `r` in state `x`.
    pub fn attitude_reference(
        &mut self,
        x: &EulerState,
        r: &PositionReference,
        dt: f64,
    ) -> AttitudeReference {
        let ax = self.pids[0].update(r[0] - x[0], x[3], dt);
        let ay = self.pids[1].update(r[1] - x[1], x[4], dt);
        let g = self.attitude.vehicle.gravity;
        let (roll, pitch) = tilt_references(ax, ay, x[8], g, self.heading);
        AttitudeReference::new(roll, pitch, r[3], r[2])
    }
}
// ANCHOR_END: position_controller

/// The world-frame horizontal demand (a_x, a_y) in the heading frame: (forward, left).
pub fn to_heading_frame(ax: f64, ay: f64, psi: f64, rotation: HeadingRotation) -> (f64, f64) {
    let (mut s, c) = psi.sin_cos();
    if rotation == HeadingRotation::AsGiven {
        s = -s;
    }
    (c * ax + s * ay, -s * ax + c * ay)
}

/// (φ*, θ*) [rad] for the world-frame horizontal demand (a_x, a_y) [m/s²] at heading ψ: the
/// demand in the heading frame, by the hover relation ẍ = g θ, ÿ = −g φ.
///
/// **Task** `tilt_references` (`scripts/task.sh start tilt_references`). Return the roll and
/// pitch references (φ*, θ*) [rad] for the horizontal acceleration the position PIDs ask for,
/// (`ax`, `ay`) [m/s²] in the world frame, at the vehicle's yaw `psi` ψ [rad], under gravity
/// `g` [m/s²]. First turn the demand into the heading frame, (forward, left), with
/// [`to_heading_frame`]`(ax, ay, psi, rotation)` (pass `rotation` on as it is: it says which way
/// the controller turns it). Then invert the hover relations of the small-angle model: a pitch θ
/// tilts the thrust forward, ẍ_forward = g θ, and a roll φ tilts it to the right,
/// ÿ_left = −g φ. No errors: every input is finite and g > 0. The position controller calls it
/// at every step, so your references fly every position step of §3.3. Checked by
/// `tests/tasks/control.rs` and the pinned answer of §3.3.
pub fn tilt_references(ax: f64, ay: f64, psi: f64, g: f64, rotation: HeadingRotation) -> (f64, f64) {
    let (forward, left) = to_heading_frame(ax, ay, psi, rotation);
    (-left / g, forward / g)
}

impl Controller<12, 4, 4> for PositionController<'_> {
    fn update(&mut self, _t: f64, x: &EulerState, r: &PositionReference, dt: f64) -> RotorSpeeds {
        let attitude_reference = self.attitude_reference(x, r, dt);
        self.attitude.rotor_speeds(x, &attitude_reference, dt)
    }
    fn tracked(&self, x: &EulerState) -> SVector<f64, 4> {
        SVector::<f64, 4>::new(x[0], x[1], x[2], x[8])
    }
    fn tracked_names(&self) -> [&'static str; 4] {
        ["x", "y", "z", "ψ"]
    }
}
