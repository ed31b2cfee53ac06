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

use super::attitude::{quat_from_zyx, quat_matrix, quat_mul};
use super::vehicle::Vehicle;

pub type EulerState = SVector<f64, 12>;
pub type QuaternionState = SVector<f64, 13>;

/// The largest |pitch| [rad] the Euler form accepts: 89°. Beyond it W(Θ)⁻¹ grows as 1/cos θ
/// and the run stops with [`StopReason::GimbalLock`].
pub const EULER_PITCH_LIMIT: f64 = 89.0 * std::f64::consts::PI / 180.0;

/// λ / |ω| in the quaternion kinematics: the norm error decays by e every 1/(2·0.01) = 50
/// radians turned. Gentle on purpose: a stiffer pull (λ = |ω|) makes Dopri5's steps less
/// accurate than the drift it corrects.
pub const NORM_GAIN: f64 = 0.01;

/// A state component beyond this magnitude ends a run as diverged (well before overflow).
pub const DIVERGENCE_BOUND: f64 = 1e15;

/// Why a run ended before its horizon.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum StopReason {
    /// A state component became NaN or infinite, or beyond [`DIVERGENCE_BOUND`].
    Diverged,
    /// The Euler form reached |θ| > [`EULER_PITCH_LIMIT`].
    GimbalLock,
    /// The integrator could not continue (step size underflow, too many steps, stiffness).
    IntegratorGaveUp(String),
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StopReason::Diverged => write!(f, "the state diverged (a component beyond 1e15 or not finite)"),
            StopReason::GimbalLock => {
                write!(f, "pitch reached 89°: the Euler angles are near gimbal lock (θ = ±90°)")
            }
            StopReason::IntegratorGaveUp(m) => write!(f, "the integrator gave up: {m}"),
        }
    }
}

/// One sample of a run, whatever the form: position, velocity, ZYX angles, the attitude as a
/// quaternion, and the body angular velocity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sample {
    pub t: f64,
    pub position: [f64; 3],
    pub velocity: [f64; 3],
    /// (φ, θ, ψ) [rad]; continuous along a run (the quaternion form's are unwrapped), so ψ can
    /// exceed 2π.
    pub euler: [f64; 3],
    /// Scalar-first unit quaternion.
    pub quaternion: [f64; 4],
    pub body_rate: [f64; 3],
}

/// A model a run can integrate: N states, a derivative, a validity check and a sample view.
pub trait Model<const N: usize> {
    fn derivative(&self, x: &SVector<f64, N>) -> SVector<f64, N>;
    /// `Err` when the state is outside the range the model is valid in.
    fn check(&self, x: &SVector<f64, N>) -> Result<(), StopReason> {
        if x.iter().all(|v| v.is_finite() && v.abs() <= DIVERGENCE_BOUND) {
            Ok(())
        } else {
            Err(StopReason::Diverged)
        }
    }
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
    fn name(&self) -> &'static str;
}

fn vec3<const N: usize>(x: &SVector<f64, N>, at: usize) -> Vector3<f64> {
    Vector3::new(x[at], x[at + 1], x[at + 2])
}

/// Shared by both forms: the translational acceleration for a thrust direction R e3 and
/// the body angular acceleration.
// ANCHOR: newton_euler
fn accelerations(
    v: &Vehicle,
    rotation_e3: &Vector3<f64>,
    velocity: &Vector3<f64>,
    rate: &Vector3<f64>,
    omega: &[f64; 4],
) -> (Vector3<f64>, Vector3<f64>) {
    let (thrust, torque) = v.thrust_and_torque(omega);
    let gravity = Vector3::new(0.0, 0.0, -v.gravity);
    let drag = v.drag_matrix() * velocity;
    let linear = gravity + rotation_e3 * (thrust / v.mass) - drag / v.mass;
    let i = v.inertia_matrix();
    let gyroscopic = rate.cross(&(i * rate));
    let angular = Vector3::new(
        (torque.x - gyroscopic.x) / v.inertia[0],
        (torque.y - gyroscopic.y) / v.inertia[1],
        (torque.z - gyroscopic.z) / v.inertia[2],
    );
    (linear, angular)
}
// ANCHOR_END: newton_euler

/// R(Θ) e3 (the thrust direction) and Θ̇ = W(Θ)⁻¹ ω, sharing one set of sines and cosines.
/// The same expressions as [`zyx_matrix`](super::attitude::zyx_matrix) (third column) and
/// [`euler_rate_matrix_inverse`](super::attitude::euler_rate_matrix_inverse)
/// (a test checks them against those).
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

/// The Euler-angle form, rotor speeds held constant.
#[derive(Debug, Clone)]
pub struct EulerModel<'a> {
    pub vehicle: &'a Vehicle,
    pub rotor_speeds: [f64; 4],
}

// ANCHOR: euler_model
impl Model<12> for EulerModel<'_> {
    fn derivative(&self, x: &EulerState) -> EulerState {
        let (velocity, euler, rate) = (vec3(x, 3), vec3(x, 6), vec3(x, 9));
        let (thrust_direction, euler_rate) = thrust_direction_and_euler_rates(&euler, &rate);
        let (accel, angular) =
            accelerations(self.vehicle, &thrust_direction, &velocity, &rate, &self.rotor_speeds);
        let mut dx = EulerState::zeros();
        dx.fixed_rows_mut::<3>(0).copy_from(&velocity);
        dx.fixed_rows_mut::<3>(3).copy_from(&accel);
        dx.fixed_rows_mut::<3>(6).copy_from(&euler_rate);
        dx.fixed_rows_mut::<3>(9).copy_from(&angular);
        dx
    }
    // ANCHOR_END: euler_model

    fn check(&self, x: &EulerState) -> Result<(), StopReason> {
        if !x.iter().all(|v| v.is_finite() && v.abs() <= DIVERGENCE_BOUND) {
            return Err(StopReason::Diverged);
        }
        if x[7].abs() > EULER_PITCH_LIMIT {
            return Err(StopReason::GimbalLock);
        }
        Ok(())
    }

    fn sample(&self, t: f64, x: &EulerState) -> Sample {
        let euler = vec3(x, 6);
        let q = quat_from_zyx(&euler);
        Sample {
            t,
            position: vec3(x, 0).into(),
            velocity: vec3(x, 3).into(),
            euler: euler.into(),
            quaternion: q.into(),
            body_rate: vec3(x, 9).into(),
        }
    }

    fn name(&self) -> &'static str {
        "Euler (12 states)"
    }
}

/// The quaternion form, rotor speeds held constant.
#[derive(Debug, Clone)]
pub struct QuaternionModel<'a> {
    pub vehicle: &'a Vehicle,
    pub rotor_speeds: [f64; 4],
}

impl QuaternionModel<'_> {
    /// The 13-state vector of an attitude given as ZYX angles, at rest at the origin.
    pub fn state_from(position: [f64; 3], euler: [f64; 3]) -> QuaternionState {
        let mut x = QuaternionState::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&Vector3::from(position));
        x.fixed_rows_mut::<4>(6).copy_from(&quat_from_zyx(&Vector3::from(euler)));
        x
    }
}

// ANCHOR: quaternion_model
impl Model<13> for QuaternionModel<'_> {
    fn derivative(&self, x: &QuaternionState) -> QuaternionState {
        let (velocity, rate) = (vec3(x, 3), vec3(x, 10));
        let q = Vector4::new(x[6], x[7], x[8], x[9]);
        let unit = q / q.norm();
        let thrust_direction = quat_matrix(&unit).column(2).into_owned();
        let (accel, angular) =
            accelerations(self.vehicle, &thrust_direction, &velocity, &rate, &self.rotor_speeds);
        let pure = Vector4::new(0.0, rate.x, rate.y, rate.z);
        let q_dot = 0.5 * quat_mul(&q, &pure) + NORM_GAIN * rate.norm() * (1.0 - q.norm_squared()) * q;
        let mut dx = QuaternionState::zeros();
        dx.fixed_rows_mut::<3>(0).copy_from(&velocity);
        dx.fixed_rows_mut::<3>(3).copy_from(&accel);
        dx.fixed_rows_mut::<4>(6).copy_from(&q_dot);
        dx.fixed_rows_mut::<3>(10).copy_from(&angular);
        dx
    }
    // ANCHOR_END: quaternion_model

    fn sample(&self, t: f64, x: &QuaternionState) -> Sample {
        let q = Vector4::new(x[6], x[7], x[8], x[9]);
        let unit = q / q.norm();
        let euler = super::attitude::zyx_from_matrix(&quat_matrix(&unit));
        Sample {
            t,
            position: vec3(x, 0).into(),
            velocity: vec3(x, 3).into(),
            euler: euler.into(),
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

    fn name(&self) -> &'static str {
        "quaternion (13 states)"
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
