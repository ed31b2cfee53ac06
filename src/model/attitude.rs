//! The few attitude pieces the model needs: the ZYX rotation matrix, the Euler-rate relation and
//! scalar-first Hamilton quaternions. Kept small and local to the model on purpose (the
//! Rotations chapter has the full treatment; the two will be unified).
//!
//! Θ = (φ, θ, ψ) = (roll, pitch, yaw), R_B^I = Rz(ψ) Ry(θ) Rx(φ), body → world.

use nalgebra::{Matrix3, Vector3, Vector4};

// ANCHOR: zyx
/// R_B^I = Rz(ψ) Ry(θ) Rx(φ): maps body coordinates to world coordinates.
pub fn zyx_matrix(euler: &Vector3<f64>) -> Matrix3<f64> {
    let (sf, cf) = euler.x.sin_cos();
    let (st, ct) = euler.y.sin_cos();
    let (sp, cp) = euler.z.sin_cos();
    Matrix3::new(
        cp * ct,
        cp * st * sf - sp * cf,
        cp * st * cf + sp * sf,
        sp * ct,
        sp * st * sf + cp * cf,
        sp * st * cf - cp * sf,
        -st,
        ct * sf,
        ct * cf,
    )
}

/// W(Θ) with ω = W Θ̇ (ω the body angular velocity), report §2.1.2.
pub fn euler_rate_matrix(euler: &Vector3<f64>) -> Matrix3<f64> {
    let (sf, cf) = euler.x.sin_cos();
    let (st, ct) = euler.y.sin_cos();
    Matrix3::new(1.0, 0.0, -st, 0.0, cf, ct * sf, 0.0, -sf, ct * cf)
}

/// W(Θ)⁻¹ with Θ̇ = W⁻¹ ω; singular at θ = ±90° (gimbal lock), where cos θ = 0.
pub fn euler_rate_matrix_inverse(euler: &Vector3<f64>) -> Matrix3<f64> {
    let (sf, cf) = euler.x.sin_cos();
    let (st, ct) = euler.y.sin_cos();
    let tt = st / ct;
    Matrix3::new(1.0, sf * tt, cf * tt, 0.0, cf, -sf, 0.0, sf / ct, cf / ct)
}
// ANCHOR_END: zyx

/// Hamilton product p ⊗ q of scalar-first quaternions [w, x, y, z].
pub fn quat_mul(p: &Vector4<f64>, q: &Vector4<f64>) -> Vector4<f64> {
    Vector4::new(
        p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3],
        p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2],
        p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1],
        p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0],
    )
}

/// The rotation matrix of a unit quaternion (v' = q v q*), body → world.
pub fn quat_matrix(q: &Vector4<f64>) -> Matrix3<f64> {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// The quaternion of R = Rz(ψ) Ry(θ) Rx(φ): the product q_ψ ⊗ q_θ ⊗ q_φ of the three axis
/// quaternions (not their sum).
pub fn quat_from_zyx(euler: &Vector3<f64>) -> Vector4<f64> {
    let axis = |i: usize, angle: f64| {
        let mut q = Vector4::new((angle / 2.0).cos(), 0.0, 0.0, 0.0);
        q[i] = (angle / 2.0).sin();
        q
    };
    quat_mul(&quat_mul(&axis(3, euler.z), &axis(2, euler.y)), &axis(1, euler.x))
}

/// ZYX angles (φ, θ, ψ) of a rotation matrix, θ in [−90°, 90°], φ and ψ in (−180°, 180°].
pub fn zyx_from_matrix(r: &Matrix3<f64>) -> Vector3<f64> {
    let theta = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
    let phi = r[(2, 1)].atan2(r[(2, 2)]);
    let psi = r[(1, 0)].atan2(r[(0, 0)]);
    Vector3::new(phi, theta, psi)
}

/// The angle [rad] of the rotation taking `a` to `b`: how far apart two attitudes are.
pub fn angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let c = ((a.transpose() * b).trace() - 1.0) / 2.0;
    // acos loses precision near 0; use the skew part as well.
    let m = a.transpose() * b;
    let s = 0.5 * Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]).norm();
    s.atan2(c.clamp(-1.0, 1.0))
}
