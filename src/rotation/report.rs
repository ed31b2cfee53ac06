//! The report's formulas exactly as it wrote them, so that each one can be checked against the
//! product of elementary rotations. Nothing else in the library uses them.

use nalgebra::Matrix3;

use super::Quat;

/// Eq. (1a)/(1c): the report's z rotation, written passively and evaluated at −angle.
pub fn eq1_z(angle: f64) -> Matrix3<f64> {
    let a = -angle;
    Matrix3::new(a.cos(), a.sin(), 0.0, -a.sin(), a.cos(), 0.0, 0.0, 0.0, 1.0)
}

/// Eq. (1b): the report's x rotation at −angle.
pub fn eq1_x(angle: f64) -> Matrix3<f64> {
    let a = -angle;
    Matrix3::new(1.0, 0.0, 0.0, 0.0, a.cos(), a.sin(), 0.0, -a.sin(), a.cos())
}

// ANCHOR: eq3
/// Eq. (3): the report's closed form of the ZXZ matrix R_B^I(ψ, θ, φ).
pub fn eq3(psi: f64, theta: f64, phi: f64) -> Matrix3<f64> {
    let (sp, cp) = psi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sf, cf) = phi.sin_cos();
    Matrix3::new(
        cp * cf - sf * ct * sp,
        -cp * sf - sp * ct * cf,
        sp * st,
        sp * cf + cp * ct * sf,
        -sp * sf + cp * ct * cf,
        -cp * st,
        st * sf,
        st * cf,
        ct,
    )
}
// ANCHOR_END: eq3

/// Eq. (4), last form: ZXZ at cos θ = 1.
pub fn eq4(psi: f64, phi: f64) -> Matrix3<f64> {
    let (s, c) = (psi + phi).sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Eq. (5), last form: ZXZ at cos θ = −1, as the report wrote it.
pub fn eq5(psi: f64, phi: f64) -> Matrix3<f64> {
    let (s, c) = (psi - phi).sin_cos();
    Matrix3::new(-c, -s, 0.0, -s, c, 0.0, 0.0, 0.0, -1.0)
}

/// §1.3: the ZYX matrix as the report wrote it, R = Rz(ψ) Ry(θ) Rx(φ).
pub fn zyx(psi: f64, theta: f64, phi: f64) -> Matrix3<f64> {
    let (sp, cp) = psi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sf, cf) = phi.sin_cos();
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

/// §1.3: the ZYX matrix at θ = +90° as the report wrote it (only ψ − φ left).
pub fn zyx_up(psi: f64, phi: f64) -> Matrix3<f64> {
    let (s, c) = (psi - phi).sin_cos();
    Matrix3::new(0.0, -s, c, 0.0, c, s, -1.0, 0.0, 0.0)
}

/// §1.3: the ZYX matrix at θ = −90° as the report wrote it (only ψ + φ left).
pub fn zyx_down(psi: f64, phi: f64) -> Matrix3<f64> {
    let (s, c) = (psi + phi).sin_cos();
    Matrix3::new(0.0, -s, -c, 0.0, c, -s, 1.0, 0.0, 0.0)
}

/// §1.2, first case, as written: the argument of cos⁻¹(cos(ψ+φ) + cos(ψ+φ) + 1 − 1), with no
/// division by 2. It leaves [−1, 1], where cos⁻¹ is undefined, for |cos(ψ+φ)| > 1/2.
pub fn eq_1_2_argument_as_written(psi: f64, phi: f64) -> f64 {
    let c = (psi + phi).cos();
    c + c + 1.0 - 1.0
}

/// §2.1.1: the report's passive elementary matrices, R_I^{v1}(ψ), R_{v1}^{v2}(θ), R_{v2}^B(φ).
pub fn passive_z(a: f64) -> Matrix3<f64> {
    Matrix3::new(a.cos(), a.sin(), 0.0, -a.sin(), a.cos(), 0.0, 0.0, 0.0, 1.0)
}
/// §2.1.1: R_{v1}^{v2}(θ), the report's passive elementary matrix about y.
pub fn passive_y(a: f64) -> Matrix3<f64> {
    Matrix3::new(a.cos(), 0.0, -a.sin(), 0.0, 1.0, 0.0, a.sin(), 0.0, a.cos())
}
/// §2.1.1: R_{v2}^B(φ), the report's passive elementary matrix about x.
pub fn passive_x(a: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, a.cos(), a.sin(), 0.0, -a.sin(), a.cos())
}

/// §2.1.1: R_B^I(φ, θ, ψ) = R_I^{v1}(−ψ) R_{v1}^{v2}(−θ) R_{v2}^B(−φ).
pub fn zyx_2_1_1(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    passive_z(-psi) * passive_y(-theta) * passive_x(-phi)
}

/// §2.1.2: the report's W, ω = W (φ̇, θ̇, ψ̇).
pub fn w(phi: f64, theta: f64) -> Matrix3<f64> {
    let (sp, cp) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    Matrix3::new(1.0, 0.0, -st, 0.0, cp, ct * sp, 0.0, -sp, ct * cp)
}

// ANCHOR: summed
/// §2.2.1: the report's quaternion, the three axis quaternions *added*: scalar
/// cos(φ/2) + cos(θ/2) + cos(ψ/2) (the report prints cos(φ/2) twice, a typo: we take ψ), vector
/// (sin(φ/2), sin(θ/2), sin(ψ/2)), then normalised as the report asks.
pub fn summed_quaternion(phi: f64, theta: f64, psi: f64) -> Quat<f64> {
    let (h, t, p) = (0.5 * phi, 0.5 * theta, 0.5 * psi);
    // The scalar is a sum of cosines of half angles in [−π/2, π/2]: never all three zero
    // together with the sines, so the norm is never zero.
    super::kernels::normalise(&Quat { w: h.cos() + t.cos() + p.cos(), x: h.sin(), y: t.sin(), z: p.sin() })
}
// ANCHOR_END: summed

/// §1.4: the report's quaternion (cos θ/2, (v × w) sin θ/2) with θ = cos⁻¹(v·w), not normalised.
pub fn vector_pair_quaternion(v: &nalgebra::Vector3<f64>, w: &nalgebra::Vector3<f64>) -> Quat<f64> {
    let theta = v.dot(w).clamp(-1.0, 1.0).acos();
    let r = v.cross(w);
    let (s, c) = (0.5 * theta).sin_cos();
    Quat { w: c, x: r.x * s, y: r.y * s, z: r.z * s }
}
