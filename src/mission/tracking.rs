//! Tracking a trajectory (report §6.4): the cascade's position loop with the trajectory's own
//! velocity and acceleration fed forward, so that the feedback corrects the error only:
//!
//! ```text
//! a = p̈_r + sat(K_p (p_r − p) + K_d (ṗ_r − ṗ))     per axis, world frame [m/s²]
//! ```
//!
//! then the same heading rotation, attitude PD and allocation as the cascade, with the tilt
//! references from the exact thrust direction ([`exact_tilts`]) rather than the hover relation.
//! Without the feed-forward a PD on the position lags a moving reference by K_d v / K_p
//! (1.25 s of flight with the tuned gains): through a maze at several m/s, into a wall. The
//! saturation limits the feedback, not the trajectory's own acceleration.

use nalgebra::SVector;

use super::cascade::CascadeSpec;
use crate::control::position::to_heading_frame;
use crate::control::{AttitudeController, AttitudeSettings, DerivativeOf, HeadingRotation, Pid, PidSettings};
use crate::model::{EulerState, RotorSpeeds, Vehicle};
use crate::sim::Controller;
use crate::trajectory::PiecewiseTrajectory;

/// The tracking controller with its PIDs' state.
#[derive(Debug, Clone)]
pub struct Tracker<'a> {
    /// The trajectory tracked; after its end its last point is held.
    pub trajectory: &'a PiecewiseTrajectory,
    attitude: AttitudeController<'a>,
    pids: [Pid; 3],
}

impl<'a> Tracker<'a> {
    /// A tracker with the cascade's gains and limits.
    pub fn new(vehicle: &'a Vehicle, cascade: &CascadeSpec, trajectory: &'a PiecewiseTrajectory) -> Self {
        let (h, v) = (cascade.horizontal.settings(), cascade.vertical.settings());
        Self::with_settings(vehicle, [h, h, v], cascade.attitude_settings(), trajectory)
    }

    /// A tracker with its own position PIDs (x, y, z; outputs in m/s²) and inner attitude loop
    /// (the Hardware chapter's §7.2 gains); the altitude PID of `attitude` is not used.
    pub fn with_settings(
        vehicle: &'a Vehicle,
        position: [PidSettings; 3],
        mut attitude: AttitudeSettings,
        trajectory: &'a PiecewiseTrajectory,
    ) -> Self {
        // The tilt references move all the time: with the derivative on the error the tilt PD
        // follows their rate too (on the measured rate it lags by K_d / K_p, as the Control
        // chapter's §3.3 cascade showed).
        for loop_ in [&mut attitude.roll, &mut attitude.pitch] {
            loop_.derivative_of = DerivativeOf::Error;
        }
        Self {
            trajectory,
            attitude: AttitudeController::new(vehicle, attitude),
            pids: position.map(Pid::new),
        }
    }

    /// Position, velocity and acceleration of the trajectory at `t` (held after its end).
    pub fn reference(&self, t: f64) -> [[f64; 3]; 3] {
        let (start, end) = self.trajectory.duration();
        let t = t.clamp(start, end);
        let moving = t < end;
        [0, 1, 2].map(|order| if order == 0 || moving { self.trajectory.point(order, t) } else { [0.0; 3] })
    }
}

/// (φ*, θ*) [rad] that point the thrust along the demand plus gravity: with the thrust
/// direction (cos φ sin θ, −sin φ, cos φ cos θ) in the heading frame, θ = atan2(a_fwd, g + a_z)
/// and φ = asin(−a_left / n). The cascade's hover relation θ* = a/g is its small-angle form;
/// with the thrust compensated for the tilt it gives g tan(a/g), 60 % too much at a = 10 m/s²,
/// which a trajectory's feed-forward asks for.
///
/// **Task** `exact_tilts` (`scripts/task.sh start exact_tilts`). Return the roll and pitch
/// references (φ*, θ*) [rad] for the acceleration `demand` = (a_x, a_y, a_z) [m/s²] (world
/// frame, z up: the trajectory's own acceleration plus the feedback's) at the yaw `psi` ψ [rad],
/// under gravity `g` [m/s²]. Turn (a_x, a_y) into the heading frame, (forward, left), with
/// [`to_heading_frame`] and `HeadingRotation::Transposed`; the thrust must point along
/// (forward, left, up) with up = g + a_z, but never less than a tenth of g (a demand that falls
/// faster than that still keeps that much thrust up, so the vehicle never turns over). With
/// n the norm of (forward, left, up), the thrust direction (cos φ sin θ, −sin φ, cos φ cos θ)
/// gives θ* = atan2(forward, up) and φ* = asin(−left / n). No errors: every input is finite and
/// g > 0. The tracker calls it at every control instant, so your tilts fly every aggressive
/// flight of §6.4. Checked by `tests/tasks/simulation.rs` and the pinned answer of §6.4.
pub fn exact_tilts(demand: [f64; 3], psi: f64, g: f64) -> (f64, f64) {
    let (forward, left) = to_heading_frame(demand[0], demand[1], psi, HeadingRotation::Transposed);
    let up = (g + demand[2]).max(0.1 * g);
    let n = (forward * forward + left * left + up * up).sqrt();
    ((-left / n).asin(), forward.atan2(up))
}

impl Controller<12, 4, 4> for Tracker<'_> {
    fn update(&mut self, t: f64, x: &EulerState, _r: &SVector<f64, 4>, dt: f64) -> RotorSpeeds {
        let [p, v, a] = self.reference(t);
        // The D term acts on the measured rate relative to the reference's: K_d (ṗ_r − ṗ).
        let demand: [f64; 3] =
            std::array::from_fn(|i| a[i] + self.pids[i].update(p[i] - x[i], x[3 + i] - v[i], dt));
        let (roll, pitch) = exact_tilts(demand, x[8], self.attitude.vehicle.gravity);
        let [roll, pitch, yaw] = self.attitude.angular_accelerations(x, [roll, pitch, 0.0], dt);
        self.attitude.allocate(x, [roll, pitch, yaw, demand[2]])
    }
    fn tracked(&self, x: &EulerState) -> SVector<f64, 4> {
        SVector::<f64, 4>::new(x[0], x[1], x[2], x[8])
    }
    fn tracked_names(&self) -> [&'static str; 4] {
        ["x", "y", "z", "ψ"]
    }
}
