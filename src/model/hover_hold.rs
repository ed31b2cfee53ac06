//! A small closed loop to exercise the sim core before the Control chapter builds its own: hold
//! an altitude and a heading on any airframe. Attitude PD and altitude PID, as accelerations,
//! turned into thrust and torques and allocated to rotor speeds by the airframe.
//!
//! ```text
//! a_z = kp_z e_z − kd_z ż + ki_z ∫e_z,   T = m̂ (g + a_z) / (cos φ cos θ)
//! τ_i = I_i (kp_att (Θ_ref,i − Θ_i) − kd_att ω_i),   Θ_ref = (0, 0, ψ_ref)
//! ```
//!
//! The benchmark of the Modelling chapter flies it (controller at 500 Hz), the sim core's tests
//! fly it on every bundled airframe, and the CasADi cross-check rebuilds it to re-simulate the
//! same closed loop independently.

use nalgebra::{SVector, Vector3};
use serde::Serialize;

use super::dynamics::{EulerState, RotorSpeeds};
use super::vehicle::Vehicle;
use crate::sim::Controller;

/// Gains of [`HoverHold`]: accelerations per metre (per second, per metre-second) and angular
/// accelerations per radian (per radian per second).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HoverGains {
    /// Altitude: vertical acceleration per metre of error [1/s²].
    pub kp_z: f64,
    /// Altitude: per m/s of vertical velocity [1/s].
    pub kd_z: f64,
    /// Altitude: per metre-second of the error's integral [1/s³].
    pub ki_z: f64,
    /// Attitude: angular acceleration per radian of error [1/s²].
    pub kp_attitude: f64,
    /// Attitude: per rad/s of angular rate [1/s].
    pub kd_attitude: f64,
}

impl HoverGains {
    /// Altitude: s³ + kd s² + kp s + ki = (s + 2)³, a triple pole at −2 s⁻¹ (it overshoots a
    /// step by about a quarter, since the integral and proportional terms act on the error;
    /// the Control chapter tunes properly). Attitude: 10 rad/s, damped at 0.7.
    pub const DEFAULT: HoverGains = HoverGains { kp_z: 12.0, kd_z: 6.0, ki_z: 8.0, kp_attitude: 100.0, kd_attitude: 14.0 };
}

/// Holds z and ψ at the reference (z_ref, ψ_ref) on the Euler form; keeps the altitude error's
/// integral as its state.
#[derive(Debug, Clone)]
pub struct HoverHold<'a> {
    /// The vehicle held.
    pub vehicle: &'a Vehicle,
    /// The gains.
    pub gains: HoverGains,
    /// m̂: the mass the controller believes (an error here is what the integral removes).
    pub mass_estimate: f64,
    /// ∫ e_z dt [m s]
    pub integral: f64,
}

impl<'a> HoverHold<'a> {
    /// A hover hold for `vehicle` with these gains, knowing its mass exactly, integral at 0.
    pub fn new(vehicle: &'a Vehicle, gains: HoverGains) -> Self {
        Self { vehicle, gains, mass_estimate: vehicle.mass, integral: 0.0 }
    }
}

// ANCHOR: hover_hold
impl Controller<12, 4, 2> for HoverHold<'_> {
    fn update(&mut self, _t: f64, x: &EulerState, r: &SVector<f64, 2>, dt: f64) -> RotorSpeeds {
        let (v, k) = (self.vehicle, self.gains);
        let error_z = r[0] - x[2];
        let a_z = k.kp_z * error_z - k.kd_z * x[5] + k.ki_z * self.integral;
        self.integral += error_z * dt;
        let thrust = self.mass_estimate * (v.gravity + a_z) / (x[6].cos() * x[7].cos());
        let wanted = [0.0, 0.0, r[1]];
        let torque = Vector3::from_fn(|i, _| v.inertia[i] * (k.kp_attitude * (wanted[i] - x[6 + i]) - k.kd_attitude * x[9 + i]));
        RotorSpeeds::from(v.allocate(thrust, &torque).rotor_speeds)
    }
    fn tracked(&self, x: &EulerState) -> SVector<f64, 2> {
        SVector::<f64, 2>::new(x[2], x[8])
    }
    fn tracked_names(&self) -> [&'static str; 2] {
        ["z", "ψ"]
    }
}
// ANCHOR_END: hover_hold
