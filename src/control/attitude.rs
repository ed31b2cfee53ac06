//! The report's attitude and altitude controller (§3.1, drivers §8.2.1): the errors of roll,
//! pitch, yaw and altitude through four PIDs whose outputs are accelerations, turned into the
//! thrust and torques that give them, and allocated to rotor speeds by the airframe.
//!
//! ```text
//! a_φ, a_θ, a_ψ = PID(Θ* − Θ; Θ̇),   a_z = PID(z* − z; ż)
//! T = m (g + a_z) / (cos φ cos θ)     the weight, and the tilt that takes thrust off z
//! τ = diag(I) (a_φ, a_θ, a_ψ)         the report's I_tf: torque per angular acceleration
//! Ω = allocate(T, τ)                  Ω² through the inverse mixing matrix, clamped at 0 (and Ω_max)
//! ```

use nalgebra::{SVector, Vector3};
use serde::Serialize;

use super::pid::{Pid, PidSettings};
use crate::model::{EulerState, RotorSpeeds, Vehicle, thrust_direction_and_euler_rates};
use crate::sim::Controller;

/// The reference of the attitude loop: (φ*, θ*, ψ*) [rad] and z* [m].
pub type AttitudeReference = SVector<f64, 4>;

/// Below this |cos φ cos θ| the tilt compensation is held at it: the thrust asked for stays
/// finite (about 84° of tilt).
const MIN_TILT_COSINE: f64 = 0.1;

/// The four loops' settings: roll, pitch and yaw (angles in rad, outputs in rad/s²) and
/// altitude (m, m/s²).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AttitudeSettings {
    /// Roll φ loop: error in rad, output an angular acceleration in rad/s².
    pub roll: PidSettings,
    /// Pitch θ loop: error in rad, output in rad/s².
    pub pitch: PidSettings,
    /// Yaw ψ loop: error in rad, output in rad/s².
    pub yaw: PidSettings,
    /// Altitude z loop: error in m, output a vertical acceleration in m/s².
    pub altitude: PidSettings,
}

// ANCHOR: attitude_controller
/// The attitude + altitude controller with its four PIDs' state.
#[derive(Debug, Clone)]
pub struct AttitudeController<'a> {
    /// The vehicle whose rotor speeds the controller allocates.
    pub vehicle: &'a Vehicle,
    pids: [Pid; 4],
    /// Whether the last allocation clamped a rotor (at 0 or at the airframe's maximum).
    pub clamped: bool,
}

impl<'a> AttitudeController<'a> {
    /// A controller for `vehicle` with the four loops' settings, its state at zero.
    pub fn new(vehicle: &'a Vehicle, settings: AttitudeSettings) -> Self {
        let pids = [settings.roll, settings.pitch, settings.yaw, settings.altitude].map(Pid::new);
        Self { vehicle, pids, clamped: false }
    }

    /// This controller with every PID running at rest before its first update
    /// ([`Pid::running_at_rest`]): the other start rule.
    pub fn running_at_rest(mut self) -> Self {
        self.pids = self.pids.map(Pid::running_at_rest);
        self
    }

    /// The rotor speeds for reference `r` = (φ*, θ*, ψ*, z*) in state `x`, held for `dt`.
    pub fn rotor_speeds(&mut self, x: &EulerState, r: &AttitudeReference, dt: f64) -> RotorSpeeds {
        let [roll, pitch, yaw] = self.angular_accelerations(x, [r[0], r[1], r[2]], dt);
        let vertical = self.pids[3].update(r[3] - x[2], x[5], dt);
        self.allocate(x, [roll, pitch, yaw, vertical])
    }

    /// The roll, pitch and yaw PIDs' outputs [rad/s²] for the angle references `angles` [rad].
    pub fn angular_accelerations(&mut self, x: &EulerState, angles: [f64; 3], dt: f64) -> [f64; 3] {
        let euler = Vector3::new(x[6], x[7], x[8]);
        let (_, euler_rates) = thrust_direction_and_euler_rates(&euler, &Vector3::new(x[9], x[10], x[11]));
        std::array::from_fn(|i| self.pids[i].update(angles[i] - euler[i], euler_rates[i], dt))
    }

    /// The rotor speeds that give angular accelerations `accel[0..3]` [rad/s²] and vertical
    /// acceleration `accel[3]` [m/s²] in state `x`: what the four PIDs' outputs become. A
    /// tracking controller that computes its own vertical acceleration calls it directly.
    pub fn allocate(&mut self, x: &EulerState, accel: [f64; 4]) -> RotorSpeeds {
        let v = self.vehicle;
        let tilt = (x[6].cos() * x[7].cos()).max(MIN_TILT_COSINE);
        let thrust = v.mass * (v.gravity + accel[3]) / tilt;
        let torque = Vector3::new(v.inertia[0] * accel[0], v.inertia[1] * accel[1], v.inertia[2] * accel[2]);
        let allocation = v.allocate(thrust, &torque);
        self.clamped = allocation.clamped.iter().any(|&c| c);
        RotorSpeeds::from(allocation.rotor_speeds)
    }
}
// ANCHOR_END: attitude_controller

impl Controller<12, 4, 4> for AttitudeController<'_> {
    fn update(&mut self, _t: f64, x: &EulerState, r: &AttitudeReference, dt: f64) -> RotorSpeeds {
        self.rotor_speeds(x, r, dt)
    }
    fn tracked(&self, x: &EulerState) -> SVector<f64, 4> {
        SVector::<f64, 4>::new(x[6], x[7], x[8], x[2])
    }
    fn tracked_names(&self) -> [&'static str; 4] {
        ["φ", "θ", "ψ", "z"]
    }
}
