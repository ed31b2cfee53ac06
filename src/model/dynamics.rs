//! The Newton–Euler model of the quadrotor in two forms with the same physics.
//!
//! Translational (world frame, z up):  m p̈ = −m g e3 + R_B^I (0, 0, T) − D ṗ
//! Rotational (body frame):            I ω̇ = τ − ω × (I ω)
//! Attitude kinematics:
//! - Euler form (12 states [p, ṗ, Θ, ω]):     Θ̇ = W(Θ)⁻¹ ω (singular at θ = ±90°)
//! - Quaternion form (13 states [p, ṗ, q, ω]): q̇ = ½ q ⊗ (0, ω) + λ (1 − |q|²) q, λ = 0.01 |ω|
//!
//! The last term of the quaternion kinematics is zero on the unit sphere and pulls the norm
//! back to 1 where integration error moves it off, at a rate proportional to how fast the
//! attitude turns; the rotation matrix and every sample use q / |q|, and each run reports the
//! largest |‖q‖ − 1| it saw.

use nalgebra::{SVector, Vector3, Vector4};
use serde::Serialize;

use super::vehicle::Vehicle;
use crate::rotation::Quat;
use crate::rotation::euler::zyx_angles;
use crate::rotation::quaternion::zyx_quaternion;
use crate::sim::{Dynamics, StopReason, require_bounded};

/// The Euler form's state, 12 components [p, ṗ, Θ, ω]: m, m/s, rad (ZYX φ, θ, ψ), rad/s.
pub type EulerState = SVector<f64, 12>;

/// From rest at the origin, level: the Euler-form state the open-loop and hover runs start from.
pub fn rest_euler() -> EulerState {
    EulerState::zeros()
}
/// The quaternion form's state, 13 components [p, ṗ, q, ω]: m, m/s, scalar-first q, rad/s.
pub type QuaternionState = SVector<f64, 13>;
/// The input of both forms: the four rotor speeds Ω1..Ω4 [rad/s].
pub type RotorSpeeds = SVector<f64, 4>;

/// The largest |pitch| [rad] the Euler form accepts: 89°. Beyond it W(Θ)⁻¹ grows as 1/cos θ
/// and the run stops with [`StopReason::GimbalLock`].
pub const EULER_PITCH_LIMIT: f64 = 89.0 * std::f64::consts::PI / 180.0;

/// λ / |ω| in the quaternion kinematics: the norm error decays by e every 1/(2·0.01) = 50
/// radians turned. Gentle on purpose: a stiffer pull (λ = |ω|) makes Dopri5's steps less
/// accurate than the drift it corrects.
pub const NORM_GAIN: f64 = 0.01;

/// Names of the rotor-speed inputs in a log.
pub const ROTOR_NAMES: [&str; 4] = ["Ω1", "Ω2", "Ω3", "Ω4"];

/// State names of the 12-state forms (Euler and linear), as log channels.
pub const EULER_STATE_NAMES: [&str; 12] = ["x", "y", "z", "vx", "vy", "vz", "φ", "θ", "ψ", "ωx", "ωy", "ωz"];
/// State names of the quaternion form.
pub const QUATERNION_STATE_NAMES: [&str; 13] =
    ["x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "ωx", "ωy", "ωz"];

/// One sample of a run, whatever the form: position, velocity, ZYX angles, the attitude as a
/// quaternion, and the body angular velocity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sample {
    /// Time [s].
    pub t: f64,
    /// p [m], world frame.
    pub position: [f64; 3],
    /// ṗ [m/s], world frame.
    pub velocity: [f64; 3],
    /// (φ, θ, ψ) [rad]; continuous along a run (the quaternion form's are unwrapped), so ψ can
    /// exceed 2π.
    pub euler: [f64; 3],
    /// Scalar-first unit quaternion.
    pub quaternion: [f64; 4],
    /// ω [rad/s], body frame.
    pub body_rate: [f64; 3],
}

/// A form of the quadrotor model the sim core integrates (u = rotor speeds), with the
/// quadrotor's view of its state: a [`Sample`], how far it is off its constraint.
pub trait Model<const N: usize>: Dynamics<N, 4> {
    /// The state `x` at time `t` as a [`Sample`].
    fn sample(&self, t: f64, x: &SVector<f64, N>) -> Sample;
    /// How far the state is off its constraint (|‖q‖ − 1| for quaternions; 0 otherwise).
    fn constraint_error(&self, _x: &SVector<f64, N>) -> f64 {
        0.0
    }
    /// Whether the sample's roll and yaw are read back from a rotation (atan2, in (−π, π]) and
    /// must be unwrapped along a run; false when they are states of the model, continuous already.
    fn angles_are_wrapped(&self) -> bool {
        false
    }
}

fn vec3<const N: usize>(x: &SVector<f64, N>, at: usize) -> Vector3<f64> {
    Vector3::new(x[at], x[at + 1], x[at + 2])
}

// ANCHOR: newton_euler
/// The translational acceleration v̇ = −g e3 + R e3 T/m − D v/m − c |v| v/m of the model.
///
/// **Task** `translational_acceleration` (`scripts/task.sh start translational_acceleration`).
/// Return v̇ [m/s²] in the world frame (z up) for the thrust direction `thrust_direction` = R e3
/// (a unit vector, world frame), the total thrust `thrust` T [N] along it and the velocity
/// `velocity` v [m/s] (world frame), with the vehicle's mass m = `v.mass` [kg], gravity g =
/// `v.gravity` [m/s²] (pulling along −z), linear drag D = diag(`v.linear_drag`) [kg/s] (one
/// coefficient per world axis, opposing each component of v) and the quadratic drag coefficient
/// c = `v.quadratic_drag_coefficient()` [kg/m] (a force c |v| v against the velocity; c = 0 for
/// an airframe without it, and then no such term). No errors: every input is finite. Both forms
/// of the model call it, so your function flies every open-loop run and every airframe. Checked
/// by `tests/tasks/model.rs` and the pinned answers of §2.1 to §2.3.
pub fn translational_acceleration(
    v: &Vehicle,
    thrust_direction: &Vector3<f64>,
    thrust: f64,
    velocity: &Vector3<f64>,
) -> Vector3<f64> {
    let gravity = Vector3::new(0.0, 0.0, -v.gravity);
    // D is diagonal: component-wise products, the same numbers as the matrix product.
    let drag = velocity.component_mul(&Vector3::from(v.linear_drag));
    let mut linear = gravity + thrust_direction * (thrust / v.mass) - drag / v.mass;
    let quadratic = v.quadratic_drag_coefficient();
    if quadratic != 0.0 {
        linear -= velocity * (quadratic * velocity.norm() / v.mass);
    }
    linear
}

/// Shared by both forms: the translational acceleration for a thrust direction R e3 and
/// the body angular acceleration.
fn accelerations(
    v: &Vehicle,
    rotation_e3: &Vector3<f64>,
    velocity: &Vector3<f64>,
    rate: &Vector3<f64>,
    omega: &[f64; 4],
) -> (Vector3<f64>, Vector3<f64>) {
    let (thrust, torque) = v.thrust_and_torque(omega);
    let linear = translational_acceleration(v, rotation_e3, thrust, velocity);
    (linear, rotational_acceleration(v, &torque, rate))
}

/// The body angular acceleration ω̇ = I⁻¹(τ − ω × Iω) of the model (Euler's equation).
///
/// **Task** `rotational_acceleration` (`scripts/task.sh start rotational_acceleration`). Return
/// ω̇ [rad/s²] in the body frame for the body torque `torque` τ [N m] (from the rotors) and the
/// body angular velocity `rate` ω = (p, q, r) [rad/s], with the vehicle's principal moments of
/// inertia I = diag(`v.inertia`) [kg m²] (Ixx, Iyy, Izz). The torque accelerates each axis
/// over its own moment of inertia; the gyroscopic term −ω × Iω couples the axes when the body
/// spins about more than one of them, and vanishes when ω is along one principal axis or zero.
/// Mind the order of the cross product: it is ω × (Iω), not (Iω) × ω. No errors: every input is
/// finite and every moment positive. Both forms of the model call it, so your function turns
/// every open-loop run and every airframe. Checked by `tests/tasks/model.rs` and the pinned
/// answers of §2.1 to §2.3.
pub fn rotational_acceleration(v: &Vehicle, torque: &Vector3<f64>, rate: &Vector3<f64>) -> Vector3<f64> {
    // I is diagonal: component-wise products, the same numbers as the matrix products.
    let gyroscopic = rate.cross(&rate.component_mul(&Vector3::from(v.inertia)));
    Vector3::new(
        (torque.x - gyroscopic.x) / v.inertia[0],
        (torque.y - gyroscopic.y) / v.inertia[1],
        (torque.z - gyroscopic.z) / v.inertia[2],
    )
}
// ANCHOR_END: newton_euler

/// R(Θ) e3 (the thrust direction) and Θ̇ = W(Θ)⁻¹ ω, sharing one set of sines and cosines.
/// The same expressions as [`zyx_matrix`](crate::rotation::euler::zyx_matrix) (third column)
/// and [`euler_rate_matrix_inverse`](crate::rotation::euler::euler_rate_matrix_inverse), fused
/// so one evaluation takes one set of sines and cosines (a test checks them against those).
pub fn thrust_direction_and_euler_rates(
    euler: &Vector3<f64>,
    rate: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let (sf, cf) = euler.x.sin_cos();
    let (st, ct) = euler.y.sin_cos();
    let (sp, cp) = euler.z.sin_cos();
    let direction = Vector3::new(cp * st * cf + sp * sf, sp * st * cf - cp * sf, ct * cf);
    let tt = st / ct;
    let euler_rate = Vector3::new(
        rate.x + sf * tt * rate.y + cf * tt * rate.z,
        cf * rate.y - sf * rate.z,
        sf / ct * rate.y + cf / ct * rate.z,
    );
    (direction, euler_rate)
}

fn speeds(u: &RotorSpeeds) -> [f64; 4] {
    [u[0], u[1], u[2], u[3]]
}

/// The Euler-angle form: 12 states [p, ṗ, Θ, ω], input the rotor speeds.
#[derive(Debug, Clone, Copy)]
pub struct EulerModel<'a> {
    /// The vehicle's parameters.
    pub vehicle: &'a Vehicle,
}

// ANCHOR: euler_model
impl Dynamics<12, 4> for EulerModel<'_> {
    fn derivative(&self, _t: f64, x: &EulerState, u: &RotorSpeeds) -> EulerState {
        let (velocity, euler, rate) = (vec3(x, 3), vec3(x, 6), vec3(x, 9));
        let (thrust_direction, euler_rate) = thrust_direction_and_euler_rates(&euler, &rate);
        let (accel, angular) = accelerations(self.vehicle, &thrust_direction, &velocity, &rate, &speeds(u));
        let mut dx = EulerState::zeros();
        dx.fixed_rows_mut::<3>(0).copy_from(&velocity);
        dx.fixed_rows_mut::<3>(3).copy_from(&accel);
        dx.fixed_rows_mut::<3>(6).copy_from(&euler_rate);
        dx.fixed_rows_mut::<3>(9).copy_from(&angular);
        dx
    }
    // ANCHOR_END: euler_model

    fn check(&self, x: &EulerState) -> Result<(), StopReason> {
        require_bounded(x)?;
        if x[7].abs() > EULER_PITCH_LIMIT {
            return Err(StopReason::GimbalLock);
        }
        Ok(())
    }

    fn state_names(&self) -> [&'static str; 12] {
        EULER_STATE_NAMES
    }

    fn input_names(&self) -> [&'static str; 4] {
        ROTOR_NAMES
    }

    fn name(&self) -> &'static str {
        "Euler (12 states)"
    }
}

impl Model<12> for EulerModel<'_> {
    fn sample(&self, t: f64, x: &EulerState) -> Sample {
        let euler = vec3(x, 6);
        Sample {
            t,
            position: vec3(x, 0).into(),
            velocity: vec3(x, 3).into(),
            euler: euler.into(),
            quaternion: zyx_quaternion_unchecked(&euler).components(),
            body_rate: vec3(x, 9).into(),
        }
    }
}

/// The quaternion of ZYX angles the state holds (finite: the state check comes first).
fn zyx_quaternion_unchecked(euler: &Vector3<f64>) -> Quat<f64> {
    zyx_quaternion(euler.x, euler.y, euler.z).unwrap_or(Quat::IDENTITY)
}

fn quat_of(v: &Vector4<f64>) -> Quat<f64> {
    Quat { w: v[0], x: v[1], y: v[2], z: v[3] }
}

/// The quaternion form: 13 states [p, ṗ, q, ω], input the rotor speeds.
#[derive(Debug, Clone, Copy)]
pub struct QuaternionModel<'a> {
    /// The vehicle's parameters.
    pub vehicle: &'a Vehicle,
}

impl QuaternionModel<'_> {
    /// The 13-state vector of an attitude given as ZYX angles, at rest at `position`.
    pub fn state_from(position: [f64; 3], euler: [f64; 3]) -> QuaternionState {
        let mut x = QuaternionState::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&Vector3::from(position));
        let q = zyx_quaternion_unchecked(&Vector3::from(euler));
        x.fixed_rows_mut::<4>(6).copy_from(&Vector4::from(q.components()));
        x
    }
}

// ANCHOR: quaternion_model
impl Dynamics<13, 4> for QuaternionModel<'_> {
    fn derivative(&self, _t: f64, x: &QuaternionState, u: &RotorSpeeds) -> QuaternionState {
        let (velocity, rate) = (vec3(x, 3), vec3(x, 10));
        let q = Vector4::new(x[6], x[7], x[8], x[9]);
        let unit = q / q.norm();
        let thrust_direction = quat_of(&unit).to_matrix().column(2).into_owned();
        let (accel, angular) = accelerations(self.vehicle, &thrust_direction, &velocity, &rate, &speeds(u));
        let pure = Quat { w: 0.0, x: rate.x, y: rate.y, z: rate.z };
        let q_dot = 0.5 * Vector4::from(quat_of(&q).mul(&pure).components())
            + NORM_GAIN * rate.norm() * (1.0 - q.norm_squared()) * q;
        let mut dx = QuaternionState::zeros();
        dx.fixed_rows_mut::<3>(0).copy_from(&velocity);
        dx.fixed_rows_mut::<3>(3).copy_from(&accel);
        dx.fixed_rows_mut::<4>(6).copy_from(&q_dot);
        dx.fixed_rows_mut::<3>(10).copy_from(&angular);
        dx
    }
    // ANCHOR_END: quaternion_model

    fn state_names(&self) -> [&'static str; 13] {
        QUATERNION_STATE_NAMES
    }

    fn input_names(&self) -> [&'static str; 4] {
        ROTOR_NAMES
    }

    fn name(&self) -> &'static str {
        "quaternion (13 states)"
    }
}

impl Model<13> for QuaternionModel<'_> {
    fn sample(&self, t: f64, x: &QuaternionState) -> Sample {
        let q = Vector4::new(x[6], x[7], x[8], x[9]);
        let unit = q / q.norm();
        let euler = zyx_angles(&quat_of(&unit).to_matrix());
        Sample {
            t,
            position: vec3(x, 0).into(),
            velocity: vec3(x, 3).into(),
            euler,
            quaternion: unit.into(),
            body_rate: vec3(x, 10).into(),
        }
    }

    fn constraint_error(&self, x: &QuaternionState) -> f64 {
        (Vector4::new(x[6], x[7], x[8], x[9]).norm() - 1.0).abs()
    }

    fn angles_are_wrapped(&self) -> bool {
        true
    }
}

/// The report's expanded angular dynamics (§2.1.3), exactly as printed, for comparison: the
/// gyroscopic terms carry the opposite sign and the yaw row divides by Ixx.
pub fn report_angular_acceleration(v: &Vehicle, rate: &Vector3<f64>, omega: &[f64; 4]) -> Vector3<f64> {
    let (_, torque) = v.thrust_and_torque(omega);
    let [ixx, iyy, izz] = v.inertia;
    let (wx, wy, wz) = (rate.x, rate.y, rate.z);
    Vector3::new(
        torque.x / ixx - (iyy - izz) / ixx * wy * wz,
        torque.y / iyy - (izz - ixx) / iyy * wx * wz,
        torque.z / izz - (ixx - iyy) / ixx * wx * wy,
    )
}

/// The body angular acceleration of the model, I⁻¹(τ − ω × Iω), component by component.
pub fn angular_acceleration(v: &Vehicle, rate: &Vector3<f64>, omega: &[f64; 4]) -> Vector3<f64> {
    accelerations(v, &Vector3::z(), &Vector3::zeros(), rate, omega).1
}
