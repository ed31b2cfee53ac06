//! Euler sequences named by their axis order, in one implementation: the matrix of three angles,
//! the angles of a matrix (reporting gimbal lock and what can still be recovered there), and the
//! matrix W that maps Euler-angle rates to body rates.
//!
//! A sequence `abc` with angles (α, β, γ) is the intrinsic, body → world product
//! R = R_a(α) R_b(β) R_c(γ). Consecutive axes differ; a = c gives a *proper* Euler sequence
//! (ZXZ), three different axes a *Tait–Bryan* sequence (ZYX, ZXY).

use std::fmt;

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

use super::kernels::mat_mul;
use super::{RotationError, require_finite, require_rotation, to_matrix, to_rows, wrap_angle};

/// Below this, |sin β| (proper) or |cos β| (Tait–Bryan) counts as zero: gimbal lock.
pub const GIMBAL_EPS: f64 = 1e-9;

/// A coordinate axis: x, y or z.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Axis {
    /// The x axis.
    X,
    /// The y axis.
    Y,
    /// The z axis.
    Z,
}

impl Axis {
    /// 0, 1, 2 for x, y, z.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
    /// The unit vector along the axis.
    pub fn unit(self) -> Vector3<f64> {
        let mut e = Vector3::zeros();
        e[self.index()] = 1.0;
        e
    }
    /// 'X', 'Y' or 'Z'.
    pub fn name(self) -> char {
        ['X', 'Y', 'Z'][self.index()]
    }
}

// ANCHOR: elementary
/// The active rotation by `angle` about a coordinate axis (counter-clockwise seen from its tip).
///
/// **Task** `elementary_rotation` (`scripts/task.sh start elementary_rotation`). Return the
/// 3 × 3 matrix that turns a vector by `angle` [rad] about the coordinate axis `axis` (`Axis::X`,
/// `Axis::Y` or `Axis::Z`), counter-clockwise seen from the axis's tip (the right-hand rule): it
/// leaves the axis itself where it is and, about z, takes +x towards +y; a negative angle turns
/// the other way. `Matrix3::new` takes the nine entries row by row. No errors. Every Euler
/// matrix of the chapter is a product of three of these, so your matrix shows in the pinned
/// answers of §1.1 to §1.3 and of §2.1.1; checked first by `tests/tasks/rotation.rs`.
pub fn elementary(axis: Axis, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    match axis {
        Axis::X => Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
        Axis::Y => Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        Axis::Z => Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
    }
}
// ANCHOR_END: elementary

/// An Euler sequence by its axis order, e.g. [`EulerSequence::ZXZ`]. The chapter's entry points
/// are [`EulerSequence::matrix`], angles to matrix, and [`EulerSequence::angles`], back:
///
/// ```
/// use uas::rotation::EulerSequence;
/// use uas::rotation::euler::{Axis, elementary};
///
/// let (psi, theta, phi) = (0.5, 0.8, -1.2);
/// let r = EulerSequence::ZXZ.matrix([psi, theta, phi])?;
/// // R_B^I = Rz(ψ) Rx(θ) Rz(φ), intrinsic, body to world
/// let product = elementary(Axis::Z, psi) * elementary(Axis::X, theta) * elementary(Axis::Z, phi);
/// assert!((r - product).abs().max() < 1e-15);
/// // the report's eq. (3), entry (3, 3): cos θ
/// assert!((r[(2, 2)] - theta.cos()).abs() < 1e-15);
///
/// // back to the angles: the same triple, and no gimbal lock at θ = 0.8 rad
/// let back = EulerSequence::ZXZ.angles(&r)?;
/// assert!(back.lock.is_none());
/// for (a, b) in back.angles.iter().zip([psi, theta, phi]) {
///     assert!((a - b).abs() < 1e-12);
/// }
///
/// // at θ = 0 only ψ + φ is in the matrix, and the inverse says so
/// let locked = EulerSequence::ZXZ.angles(&EulerSequence::ZXZ.matrix([0.3, 0.0, 0.4])?)?;
/// assert!(locked.lock.is_some());
/// assert!((locked.angles[0] - 0.7).abs() < 1e-12);
/// # Ok::<(), uas::rotation::RotationError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct EulerSequence {
    /// The three axes, first rotation first (intrinsic: R = R_a1 R_a2 R_a3, body → world).
    pub axes: [Axis; 3],
}

/// Euler angles of a matrix, in the order of the sequence's axes, with what was lost if the
/// matrix is at gimbal lock.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EulerAngles {
    /// The sequence's name, e.g. "ZXZ".
    pub sequence: String,
    /// The angles [rad], in the order of the sequence's axes.
    pub angles: [f64; 3],
    /// What was lost when the matrix is at gimbal lock; `None` otherwise.
    pub lock: Option<GimbalLock>,
}

/// At gimbal lock the middle rotation turns the third axis onto ±(first axis), so the first and
/// third rotations act about the same line: R = R_a(α + σγ) R_b(β), and only α + σγ is in the
/// matrix. The inverse then returns γ = 0 and α = α + σγ.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GimbalLock {
    /// σ = +1: only the sum α + γ is recoverable; σ = −1: only the difference α − γ.
    pub sign: f64,
    /// The recoverable combination α + σγ, wrapped to (−π, π].
    pub combination: f64,
    /// How the combination reads with this sequence's angle names, e.g. `ψ − φ`.
    pub name: String,
}

impl EulerSequence {
    /// Z, then X, then Z (proper Euler angles, report §1.1).
    pub const ZXZ: EulerSequence = EulerSequence { axes: [Axis::Z, Axis::X, Axis::Z] };
    /// Z, then Y, then X (yaw, pitch, roll: the model's attitude).
    pub const ZYX: EulerSequence = EulerSequence { axes: [Axis::Z, Axis::Y, Axis::X] };
    /// Z, then X, then Y.
    pub const ZXY: EulerSequence = EulerSequence { axes: [Axis::Z, Axis::X, Axis::Y] };

    /// A sequence from its name (`"ZXZ"`, `"zyx"`); no axis twice in a row.
    pub fn parse(name: &str) -> Result<Self, RotationError> {
        let axes: Vec<Axis> = name
            .chars()
            .map(|c| match c.to_ascii_uppercase() {
                'X' => Ok(Axis::X),
                'Y' => Ok(Axis::Y),
                'Z' => Ok(Axis::Z),
                _ => Err(RotationError::BadSequence(name.to_string())),
            })
            .collect::<Result<_, _>>()?;
        if axes.len() != 3 || axes[0] == axes[1] || axes[1] == axes[2] {
            return Err(RotationError::BadSequence(name.to_string()));
        }
        Ok(EulerSequence { axes: [axes[0], axes[1], axes[2]] })
    }

    /// The sequence's name, e.g. "ZXZ".
    pub fn name(&self) -> String {
        self.axes.iter().map(|a| a.name()).collect()
    }

    /// First and last axis the same (ZXZ).
    pub fn is_proper(&self) -> bool {
        self.axes[0] == self.axes[2]
    }

    /// The names the book gives the angles, in axis order: ZXZ and ZYX (ψ, θ, φ); ZXY (ψ, φ, θ),
    /// as in report §5.3; any other sequence (α, β, γ).
    pub fn angle_names(&self) -> [&'static str; 3] {
        match self.name().as_str() {
            "ZXZ" | "ZYX" => ["ψ", "θ", "φ"],
            "ZXY" => ["ψ", "φ", "θ"],
            _ => ["α", "β", "γ"],
        }
    }

    // ANCHOR: matrix
    /// R = R_a(α) R_b(β) R_c(γ), the product of the three elementary rotations.
    pub fn matrix(&self, angles: [f64; 3]) -> Result<Matrix3<f64>, RotationError> {
        let names = self.angle_names();
        for (name, a) in names.iter().zip(angles) {
            require_finite(&format!("the Euler angle {name}"), a)?;
        }
        let [a, b, c] = self.axes;
        let r = |axis, angle| to_rows(&elementary(axis, angle));
        Ok(to_matrix(&mat_mul(&mat_mul(&r(a, angles[0]), &r(b, angles[1])), &r(c, angles[2]))))
    }
    // ANCHOR_END: matrix

    /// σ of the text of [`GimbalLock`]: e_a · R_b(β) e_c at the locked β.
    fn lock_sign(&self, beta: f64) -> f64 {
        let [a, b, c] = self.axes;
        a.unit().dot(&(elementary(b, beta) * c.unit())).round()
    }

    // ANCHOR: angles
    /// The angles of a rotation matrix: β in [0, π] (proper) or [−π/2, π/2] (Tait–Bryan),
    /// α and γ in (−π, π]. At gimbal lock γ = 0 and `lock` says which combination α survives as.
    ///
    /// One derivation for every sequence. With u = R e_c, since R_c(γ) leaves e_c alone,
    /// u = R_a(α) R_b(β) e_c; and since R_a(α) leaves e_a alone, e_a·u = e_a·R_b(β) e_c, which is
    /// cos β (proper) or ±sin β (Tait–Bryan). The part of u perpendicular to e_a has length
    /// |sin β| or |cos β|, taken ≥ 0 (the branch choice). Then α is the angle about e_a from
    /// R_b(β) e_c to u, and γ the angle about e_c from Rᵀ e_a to R_b(β)ᵀ e_a.
    pub fn angles(&self, m: &Matrix3<f64>) -> Result<EulerAngles, RotationError> {
        require_rotation(m)?;
        let [a, b, c] = self.axes;
        let (ea, eb, ec) = (a.unit(), b.unit(), c.unit());
        let u = m * ec;
        let along = ea.dot(&u);
        let across = (u - ea * along).norm();
        let beta = if self.is_proper() {
            across.atan2(along)
        } else {
            // R_b(β) e_c = cos β e_c + sin β (e_b × e_c); t = e_a·(e_b × e_c) = ±1.
            let t = ea.dot(&eb.cross(&ec));
            (t * along).atan2(across)
        };
        let rb = elementary(b, beta);
        let names = self.angle_names();
        if across < GIMBAL_EPS {
            let sign = self.lock_sign(beta);
            // R R_b(β)ᵀ = R_a(α + σγ): read its angle about e_a.
            let locked = m * rb.transpose();
            let combination = wrap_angle(angle_about(&ea, &perpendicular(a), &(locked * perpendicular(a))));
            let name = format!("{} {} {}", names[0], if sign > 0.0 { "+" } else { "−" }, names[2]);
            let lock = GimbalLock { sign, combination, name };
            return Ok(EulerAngles {
                sequence: self.name(),
                angles: [combination, beta, 0.0],
                lock: Some(lock),
            });
        }
        let alpha = angle_about(&ea, &(rb * ec), &u);
        let gamma = angle_about(&ec, &(m.transpose() * ea), &(rb.transpose() * ea));
        Ok(EulerAngles {
            sequence: self.name(),
            angles: [wrap_angle(alpha), beta, wrap_angle(gamma)],
            lock: None,
        })
    }
    // ANCHOR_END: angles

    // ANCHOR: body_rates
    /// The matrix that maps the angle rates (α̇, β̇, γ̇) to the body angular velocity ω_B:
    /// ω_B = R_c(γ)ᵀ R_b(β)ᵀ e_a α̇ + R_c(γ)ᵀ e_b β̇ + e_c γ̇ (each rate about its own axis, seen
    /// from the body). Its determinant is ±sin β (proper) or ±cos β (Tait–Bryan).
    pub fn body_rate_matrix(&self, angles: [f64; 3]) -> Result<Matrix3<f64>, RotationError> {
        self.matrix(angles)?;
        let [a, b, c] = self.axes;
        let rc_t = elementary(c, angles[2]).transpose();
        let col_a = rc_t * elementary(b, angles[1]).transpose() * a.unit();
        let col_b = rc_t * b.unit();
        Ok(Matrix3::from_columns(&[col_a, col_b, c.unit()]))
    }
    // ANCHOR_END: body_rates
}

impl fmt::Display for EulerSequence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// A unit vector perpendicular to the axis.
fn perpendicular(a: Axis) -> Vector3<f64> {
    Axis::unit([Axis::Y, Axis::Z, Axis::X][a.index()])
}

/// The angle about the unit `axis` that turns `from` towards `to` (both projected on the plane
/// perpendicular to it), in (−π, π].
///
/// **Task** `angle_about_axis` (`scripts/task.sh start angle_about_axis`). Return the signed
/// angle [rad] of the turn about the unit vector `axis` that takes the direction of `from`
/// onto that of `to`, counter-clockwise seen from the axis's tip positive (the right-hand
/// rule), in [−π, π]. Only the parts of `from` and `to` perpendicular to the axis count: take
/// them off first (f = from − (axis · from) axis, the same for `to`), since a component along
/// the axis does not turn. Then the sine of the angle is along the axis in f × t and its cosine
/// in f · t, both times |f| |t|: atan2 of the two gives the angle at every size, with no
/// division and no acos. No errors: for a zero projection the angle is 0. The inverse of every
/// Euler sequence reads α and γ with it, so your function shows in the recovered angles of §1.1
/// to §1.3. Checked by `tests/tasks/rotation.rs` and those pinned answers.
pub fn angle_about(axis: &Vector3<f64>, from: &Vector3<f64>, to: &Vector3<f64>) -> f64 {
    let f = from - axis * axis.dot(from);
    let t = to - axis * axis.dot(to);
    axis.dot(&f.cross(&t)).atan2(f.dot(&t))
}

// ANCHOR: zyx
/// R_B^I = Rz(ψ) Ry(θ) Rx(φ) of report §2.1.1, with the arguments in the model's order.
pub fn zyx_matrix(phi: f64, theta: f64, psi: f64) -> Result<Matrix3<f64>, RotationError> {
    EulerSequence::ZYX.matrix([psi, theta, phi])
}

/// W(φ, θ) of report §2.1.2: ω_B = W (φ̇, θ̇, ψ̇). The ZYX body-rate matrix, columns reordered.
///
/// **Task** `euler_rate_matrix` (`scripts/task.sh start euler_rate_matrix`). Return the matrix W
/// that takes the rates of the ZYX angles (φ̇, θ̇, ψ̇) [rad/s] (roll, pitch, yaw of R = Rz(ψ)
/// Ry(θ) Rx(φ)) to the body angular velocity ω_B = (p, q, r) [rad/s], at roll `phi` φ and pitch
/// `theta` θ [rad] (ψ does not enter). Each rate turns about its own axis, seen from the body:
/// φ̇ about body x itself; θ̇ about the y axis before the roll, Rx(φ)ᵀ e_y; ψ̇ about the world
/// z axis, Rx(φ)ᵀ Ry(θ)ᵀ e_z. Those three vectors are W's columns, in that order. W exists at
/// every attitude (at cos θ = 0 it is singular, and that is part of the answer, not an error);
/// a non-finite angle is `Err(RotationError::NotFinite)`. Checked by `tests/tasks/rotation.rs`
/// and the pinned answer of §2.1.2.
pub fn euler_rate_matrix(phi: f64, theta: f64) -> Result<Matrix3<f64>, RotationError> {
    let m = EulerSequence::ZYX.body_rate_matrix([0.0, theta, phi])?;
    Ok(Matrix3::from_fn(|i, j| m[(i, 2 - j)]))
}

/// W(φ, θ)⁻¹ in closed form: (φ̇, θ̇, ψ̇) = W⁻¹ ω_B. Undefined where cos θ = 0.
///
/// **Task** `euler_rate_inverse` (`scripts/task.sh start euler_rate_inverse`). Return the matrix
/// W⁻¹ that takes the body angular velocity ω_B = (p, q, r) [rad/s] back to the rates of the ZYX
/// angles (φ̇, θ̇, ψ̇) [rad/s], at roll `phi` φ and pitch `theta` θ [rad] (ψ does not enter), in
/// closed form: write ω_B = W (φ̇, θ̇, ψ̇) row by row with the columns of [`euler_rate_matrix`],
/// solve the second and third rows for θ̇ and ψ̇ (ψ̇ carries a 1/cos θ), then the first for φ̇
/// (it carries tan θ). W is not a rotation, so its inverse is not its transpose. Edge cases:
/// where |cos θ| < `GIMBAL_EPS` (θ = ±90°) the rates are undefined, return
/// `Err(RotationError::SingularRates { cos_theta })`; a non-finite angle is
/// `Err(RotationError::NotFinite)` (`require_finite`, naming "the Euler angle φ" or "the Euler
/// angle θ"). The Euler rates of §2.1.2 are made with it. Checked by `tests/tasks/rotation.rs`
/// and the pinned answer of §2.1.2.
pub fn euler_rate_matrix_inverse(phi: f64, theta: f64) -> Result<Matrix3<f64>, RotationError> {
    require_finite("the Euler angle φ", phi)?;
    require_finite("the Euler angle θ", theta)?;
    let (sp, cp) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    if ct.abs() < GIMBAL_EPS {
        return Err(RotationError::SingularRates { cos_theta: ct });
    }
    let tt = st / ct;
    Ok(Matrix3::new(1.0, sp * tt, cp * tt, 0.0, cp, -sp, 0.0, sp / ct, cp / ct))
}
// ANCHOR_END: zyx

/// The ZYX angles [φ, θ, ψ] of a rotation matrix in closed form (θ in [−90°, 90°], φ and ψ in
/// (−180°, 180°]): θ = −asin r31, φ = atan2(r32, r33), ψ = atan2(r21, r11). What the
/// simulator reads off every quaternion sample; it agrees with [`EulerSequence::angles`] away
/// from gimbal lock (a test checks), and unlike it needs no check that `m` is a rotation.
pub fn zyx_angles(m: &Matrix3<f64>) -> [f64; 3] {
    let theta = (-m[(2, 0)]).clamp(-1.0, 1.0).asin();
    let phi = m[(2, 1)].atan2(m[(2, 2)]);
    let psi = m[(1, 0)].atan2(m[(0, 0)]);
    [phi, theta, psi]
}
