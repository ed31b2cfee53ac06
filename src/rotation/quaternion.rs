//! Unit quaternions (scalar first, Hamilton product), their matrices and axis–angle.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use serde::Serialize;

use super::kernels::{self, Vec3};
use super::{Quat, RotationError, require_finite, require_rotation, require_unit, to_matrix};

/// Below this, sin(angle/2) or cos(angle/2) counts as zero: the rotation is the identity, or a
/// half turn. Far below any angle the book shows, far above rounding.
pub const HALF_ANGLE_EPS: f64 = 1e-12;

impl Quat<f64> {
    /// The identity rotation 1 + 0i + 0j + 0k.
    pub const IDENTITY: Quat<f64> = Quat { w: 1.0, x: 0.0, y: 0.0, z: 0.0 };

    /// A quaternion from its four components, normalised; zero or non-finite is an error.
    pub fn new_normalised(w: f64, x: f64, y: f64, z: f64) -> Result<Self, RotationError> {
        let q = Quat { w, x, y, z };
        let n = q.norm();
        if !(n.is_finite() && n > 1e-300) {
            return Err(RotationError::ZeroQuaternion);
        }
        Ok(kernels::normalise(&q))
    }

    /// cos(a/2) + n sin(a/2): the rotation by `angle` about the unit vector `axis`.
    ///
    /// **Task** `axis_angle_quaternion` (`scripts/task.sh start axis_angle_quaternion`). Return
    /// the unit quaternion of the rotation by `angle` a [rad] about the unit vector `axis` n
    /// (counter-clockwise seen from its tip, any a, negative turning the other way): w = cos(a/2)
    /// and (x, y, z) = n sin(a/2), the half angle, since the quaternion acts twice in q ⊗ (0, v)
    /// ⊗ q*. So a full turn, a = 2π, gives −1: the same rotation as the identity, the other sign.
    /// Edge cases: an axis that is not of unit length within `INPUT_TOLERANCE` is
    /// `Err(RotationError::NotUnit)` (`require_unit("the rotation axis", axis)?`, which returns
    /// it normalised: use that one), and a non-finite angle is `Err(RotationError::NotFinite)`
    /// (`require_finite("the rotation angle", angle)?`). Every Euler-angle quaternion of §2.2.1
    /// is a product of three of these, so your quaternion shows in that pinned answer. Checked
    /// by `tests/tasks/rotation.rs` and that pinned answer.
    pub fn from_axis_angle(axis: &Vector3<f64>, angle: f64) -> Result<Self, RotationError> {
        let n = require_unit("the rotation axis", axis)?;
        let angle = require_finite("the rotation angle", angle)?;
        let (s, c) = (0.5 * angle).sin_cos();
        Ok(Quat { w: c, x: n.x * s, y: n.y * s, z: n.z * s })
    }

    /// The rotation matrix.
    pub fn to_matrix(&self) -> Matrix3<f64> {
        to_matrix(&kernels::quat_to_matrix(self))
    }

    /// A rotation matrix as a quaternion: checked to be a rotation first, then converted by
    /// [`quat_from_matrix_unchecked`] (robust for every rotation, trace −1 included).
    pub fn from_matrix(m: &Matrix3<f64>) -> Result<Self, RotationError> {
        require_rotation(m)?;
        Ok(quat_from_matrix_unchecked(m))
    }

    /// ‖q‖ (1 for a unit quaternion).
    pub fn norm(&self) -> f64 {
        (self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z).sqrt()
    }

    /// The Hamilton product self ⊗ q: q first, then self.
    pub fn mul(&self, q: &Quat<f64>) -> Quat<f64> {
        kernels::hamilton(self, q)
    }

    /// q*: the inverse rotation of a unit quaternion.
    pub fn conjugate(&self) -> Quat<f64> {
        kernels::conjugate(self)
    }

    /// v rotated by this quaternion: q ⊗ (0, v) ⊗ q*.
    pub fn rotate(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let r = kernels::rotate_two_cross(self, &[v.x, v.y, v.z]);
        Vector3::new(r[0], r[1], r[2])
    }

    /// The rotation angle in [0, π] (q and −q give the same).
    pub fn angle(&self) -> f64 {
        let s = (self.x * self.x + self.y * self.y + self.z * self.z).sqrt();
        2.0 * s.atan2(self.w.abs())
    }

    /// Angle in [0, 2π] and axis read straight off this quaternion, sign as it stands:
    /// w = cos(a/2), (x, y, z) = n sin(a/2) with sin(a/2) ≥ 0.
    ///
    /// **Task** `quaternion_axis_angle` (`scripts/task.sh start quaternion_axis_angle`). Return
    /// the angle [rad] and unit axis of this unit quaternion w + (x, y, z), read as it stands
    /// (q and −q are one orientation, but here −q reads as the turn the other way round): with
    /// s = |(x, y, z)| = sin(angle/2) ≥ 0 and w = cos(angle/2), the angle is in [0, 2π] and
    /// the axis is (x, y, z) / s. Use atan2, not acos of w: it is accurate at every angle. Edge
    /// cases: when s < `HALF_ANGLE_EPS` the quaternion is the identity, every axis is an answer,
    /// so return `axis: None` and `AxisAngleCase::Identity`; when |w| < `HALF_ANGLE_EPS` it is
    /// a half turn (`AxisAngleCase::HalfTurn`, axis known up to its sign); otherwise
    /// `AxisAngleCase::General`. No errors. The axis–angle lines of §1.3 and §1.5 are made with
    /// it. Checked by `tests/tasks/rotation.rs` and those pinned answers.
    pub fn axis_angle(&self) -> AxisAngle {
        let s = (self.x * self.x + self.y * self.y + self.z * self.z).sqrt();
        let angle = 2.0 * s.atan2(self.w);
        if s < HALF_ANGLE_EPS {
            return AxisAngle { angle, axis: None, case: AxisAngleCase::Identity };
        }
        let axis = Some([self.x / s, self.y / s, self.z / s]);
        let case =
            if self.w.abs() < HALF_ANGLE_EPS { AxisAngleCase::HalfTurn } else { AxisAngleCase::General };
        AxisAngle { angle, axis, case }
    }

    /// The same orientation with w ≥ 0 (and, at w = 0, the first non-zero component positive).
    pub fn canonical(&self) -> Quat<f64> {
        let flip = if self.w.abs() > HALF_ANGLE_EPS {
            self.w < 0.0
        } else {
            [self.x, self.y, self.z].into_iter().find(|c| c.abs() > HALF_ANGLE_EPS).is_some_and(|c| c < 0.0)
        };
        if flip { Quat { w: -self.w, x: -self.x, y: -self.y, z: -self.z } } else { *self }
    }

    /// As an nalgebra unit quaternion (normalised).
    pub fn to_nalgebra(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::new_normalize(Quaternion::new(self.w, self.x, self.y, self.z))
    }

    /// From an nalgebra unit quaternion.
    pub fn from_nalgebra(q: &UnitQuaternion<f64>) -> Self {
        Quat { w: q.w, x: q.i, y: q.j, z: q.k }
    }

    /// [w, x, y, z].
    pub fn components(&self) -> [f64; 4] {
        [self.w, self.x, self.y, self.z]
    }
}

// ANCHOR: from_matrix
/// Matrix → quaternion by Shepperd's method: of w², x², y², z² (all four read off the diagonal)
/// take the largest, which is at least 1/4, and get the other three from off-diagonal sums and
/// differences divided by it. Never divides by a small number, so trace −1 (half turns) is fine.
/// The result is canonical (w ≥ 0).
///
/// **Task** `matrix_to_quaternion` (`scripts/task.sh start matrix_to_quaternion`). Return the
/// unit quaternion q = w + x i + y j + z k whose matrix (`Quat::to_matrix`) is the rotation
/// matrix `m` (taken to be a rotation: no check, no errors), with w ≥ 0 (q and −q are one
/// rotation; `canonical()` picks it). The diagonal gives the four squares, 4w² = 1 + tr R,
/// 4x² = 1 + R11 − R22 − R33, 4y² = 1 − R11 + R22 − R33, 4z² = 1 − R11 − R22 + R33, and the
/// off-diagonal entries their products: 4wx = R32 − R23, 4wy = R13 − R31, 4wz = R21 − R12,
/// 4xy = R21 + R12, 4xz = R13 + R31, 4yz = R32 + R23 (rows and columns counted from 1; `m[(2,
/// 1)]` is R32). Take the square root of the largest square, which is at least 1/4, and divide
/// the three products by it. Edge case: at a half turn (tr R = −1) w = 0, and the route through
/// w alone divides by zero; the largest square never does. Normalise before `canonical()`, so
/// that rounding leaves a unit quaternion. The quaternions of §1.5 and the robust axis–angle
/// lines of §1.3 are made with it. Checked by `tests/tasks/rotation.rs` and those pinned answers.
pub fn quat_from_matrix_unchecked(m: &Matrix3<f64>) -> Quat<f64> {
    let r = |i: usize, j: usize| m[(i, j)];
    let trace = r(0, 0) + r(1, 1) + r(2, 2);
    let q = if trace >= r(0, 0) && trace >= r(1, 1) && trace >= r(2, 2) {
        let w = 0.5 * (1.0 + trace).sqrt();
        let k = 0.25 / w;
        Quat { w, x: (r(2, 1) - r(1, 2)) * k, y: (r(0, 2) - r(2, 0)) * k, z: (r(1, 0) - r(0, 1)) * k }
    } else if r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2) {
        let x = 0.5 * (1.0 + r(0, 0) - r(1, 1) - r(2, 2)).sqrt();
        let k = 0.25 / x;
        Quat { w: (r(2, 1) - r(1, 2)) * k, x, y: (r(0, 1) + r(1, 0)) * k, z: (r(0, 2) + r(2, 0)) * k }
    } else if r(1, 1) >= r(2, 2) {
        let y = 0.5 * (1.0 - r(0, 0) + r(1, 1) - r(2, 2)).sqrt();
        let k = 0.25 / y;
        Quat { w: (r(0, 2) - r(2, 0)) * k, x: (r(0, 1) + r(1, 0)) * k, y, z: (r(1, 2) + r(2, 1)) * k }
    } else {
        let z = 0.5 * (1.0 - r(0, 0) - r(1, 1) + r(2, 2)).sqrt();
        let k = 0.25 / z;
        Quat { w: (r(1, 0) - r(0, 1)) * k, x: (r(0, 2) + r(2, 0)) * k, y: (r(1, 2) + r(2, 1)) * k, z }
    };
    kernels::normalise(&q).canonical()
}
// ANCHOR_END: from_matrix

/// Which kind of rotation an axis–angle answer describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum AxisAngleCase {
    /// Angle 0: every axis is an answer; none is returned.
    Identity,
    /// Angle π: the axis is known up to its sign (n and −n give the same half turn).
    HalfTurn,
    /// Any other angle: the axis is unique.
    General,
}

/// A rotation by `angle` about `axis` (right-hand rule).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisAngle {
    /// [rad]
    pub angle: f64,
    /// The unit axis; `None` for the identity.
    pub axis: Option<Vec3<f64>>,
    /// Which kind of rotation this is.
    pub case: AxisAngleCase,
}

impl AxisAngle {
    /// Axis–angle of a rotation matrix, through the robust quaternion: angle in [0, π].
    pub fn from_matrix(m: &Matrix3<f64>) -> Result<Self, RotationError> {
        Ok(Quat::from_matrix(m)?.axis_angle())
    }
}

// ANCHOR: trace_formula
/// The textbook inverse the report uses: angle = acos((tr R − 1)/2) and
/// axis = (R32 − R23, R13 − R31, R21 − R12) / (2 sin angle). The axis is `None` where
/// 2 sin(angle) < 1e-6 and the formula divides by (nearly) zero: at angle 0 *and* at angle π.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TraceFormula {
    /// tr R.
    pub trace: f64,
    /// (tr R − 1)/2, clamped to [−1, 1].
    pub cos_angle: f64,
    /// acos of `cos_angle` [rad], in [0, π].
    pub angle: f64,
    /// The unit axis; `None` where 2 sin(angle) < 1e-6.
    pub axis: Option<Vec3<f64>>,
}

impl TraceFormula {
    /// The formula applied to `m`; `Err` when `m` is not a rotation.
    ///
    /// **Task** `trace_formula` (`scripts/task.sh start trace_formula`). Apply the report's
    /// textbook inverse to the rotation matrix `m` and return its four quantities: the trace
    /// tr R; cos a = (tr R − 1)/2, clamped to [−1, 1] (rounding can push it just outside, and
    /// acos of that is NaN); the angle a = acos(cos a) [rad], in [0, π]; and the unit axis
    /// (R32 − R23, R13 − R31, R21 − R12) / (2 sin a) (row, column counted from 1). Edge case:
    /// where |2 sin a| ≤ 1e-6, at a = 0 and at a = π alike, the formula divides by (nearly) zero,
    /// so return `axis: None` rather than a quotient of rounding errors. A matrix that is not a
    /// rotation is an error: `require_rotation(m)?` first (`RotationError::NotOrthonormal`,
    /// `RotationError::Reflection`, `RotationError::NotFinite`). The trace-formula lines of §1.2
    /// and §1.3 are made with it. Checked by `tests/tasks/rotation.rs` and that pinned answer.
    pub fn of(m: &Matrix3<f64>) -> Result<Self, RotationError> {
        require_rotation(m)?;
        let trace = m.trace();
        let cos_angle = ((trace - 1.0) / 2.0).clamp(-1.0, 1.0);
        let angle = cos_angle.acos();
        let s = 2.0 * angle.sin();
        let axis = (s.abs() > 1e-6)
            .then(|| [(m[(2, 1)] - m[(1, 2)]) / s, (m[(0, 2)] - m[(2, 0)]) / s, (m[(1, 0)] - m[(0, 1)]) / s]);
        Ok(TraceFormula { trace, cos_angle, angle, axis })
    }
}
// ANCHOR_END: trace_formula

/// How the turn from v onto w was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum VectorPairCase {
    /// v = w: the identity (any rotation about v also works).
    Parallel,
    /// v = −w: v × w = 0, so the formula has no axis; any axis ⟂ v with a half turn works.
    Antiparallel,
    /// Any other pair: the axis is v × w normalised.
    General,
}

// ANCHOR: between
/// The shortest-arc unit quaternion that turns the unit vector v onto the unit vector w.
///
/// q ∝ (1 + v·w, v × w): its scalar is 2cos²(θ/2) and its vector 2 sin(θ/2)cos(θ/2) n, so after
/// normalising it is (cos θ/2, n sin θ/2) with no arccos and no division by sin θ. It breaks down
/// only when v × w = 0: parallel (identity) or antiparallel, where any axis ⟂ v is an answer and
/// we take the one from v × e, e the coordinate axis least aligned with v.
///
/// **Task** `shortest_arc` (`scripts/task.sh start shortest_arc`). Return the unit quaternion
/// of the smallest rotation that turns the unit vector `v` onto the unit vector `w` (its axis
/// is ⟂ to both, its angle the angle between them, in [0, π]), and which case it was:
/// `VectorPairCase::Parallel` when v × w is shorter than `HALF_ANGLE_EPS` and v · w > 0 (return
/// the identity), `VectorPairCase::Antiparallel` when it is that short and v · w < 0 (a half
/// turn, w = 0, about the unit axis v × e normalised, with e the coordinate axis of v's
/// smallest component in size, `v.iamin()`), and `VectorPairCase::General` otherwise. An input
/// that is not a unit vector is `Err(RotationError::NotUnit)` (`require_unit` checks it; name
/// the vectors "v" and "w"). Checked by `tests/tasks/rotation.rs` and the pinned answer of §1.4.
pub fn quaternion_between(
    v: &Vector3<f64>,
    w: &Vector3<f64>,
) -> Result<(Quat<f64>, VectorPairCase), RotationError> {
    let v = require_unit("v", v)?;
    let w = require_unit("w", w)?;
    let c = v.cross(&w);
    let d = v.dot(&w);
    if c.norm() < HALF_ANGLE_EPS {
        if d > 0.0 {
            return Ok((Quat::IDENTITY, VectorPairCase::Parallel));
        }
        let n = perpendicular_axis(&v);
        return Ok((Quat { w: 0.0, x: n.x, y: n.y, z: n.z }, VectorPairCase::Antiparallel));
    }
    Ok((Quat::new_normalised(1.0 + d, c.x, c.y, c.z)?, VectorPairCase::General))
}

/// A unit axis ⟂ v, for the half turn of an antiparallel pair: v × e normalised, with e the
/// coordinate axis least aligned with v, so |v × e| ≥ √(2/3) |v| and never small.
///
/// **Task** `antiparallel_axis` (`scripts/task.sh start antiparallel_axis`). `v` is a nonzero
/// direction (any length; [`quaternion_between`] passes a unit vector). Return the unit vector
/// v × e / |v × e|, where e is the coordinate axis (e_x, e_y or e_z) of v's smallest component
/// in size, |v_i|, not in value: a negative component is not small for being negative. On a
/// tie take the first of them (x before y before z), as `v.iamin()` does: for v = +x that is
/// e_y, and the axis is +z. No errors (v = 0 has no perpendicular of its own: a NaN vector).
/// Checked by `tests/tasks/rotation.rs` and the pinned answer of §1.4, whose antiparallel
/// pair turns about it.
pub fn perpendicular_axis(v: &Vector3<f64>) -> Vector3<f64> {
    let least = v.iamin();
    let e = Vector3::from_fn(|i, _| if i == least { 1.0 } else { 0.0 });
    v.cross(&e).normalize()
}
// ANCHOR_END: between

// ANCHOR: euler_to_quaternion
/// Euler angles (φ, θ, ψ) → quaternion of R = Rz(ψ) Ry(θ) Rx(φ): q = q_ψ ⊗ q_θ ⊗ q_φ, the
/// Hamilton product of the three axis quaternions in the order of the matrices.
///
/// **Task** `euler_to_quaternion` (`scripts/task.sh start euler_to_quaternion`). Return the unit
/// quaternion of the attitude with roll `phi` φ, pitch `theta` θ and yaw `psi` ψ [rad], the same
/// rotation as the matrix R = Rz(ψ) Ry(θ) Rx(φ) (`zyx_matrix(phi, theta, psi)`): one
/// quaternion per axis (`Quat::from_axis_angle`), multiplied in the order the matrices are.
/// A non-finite angle is `Err(RotationError::NotFinite)`. The attitudes of §2.2.1 are made
/// with it. Checked by `tests/tasks/rotation.rs` and that pinned answer.
pub fn zyx_quaternion(phi: f64, theta: f64, psi: f64) -> Result<Quat<f64>, RotationError> {
    let q_phi = Quat::from_axis_angle(&Vector3::x(), phi)?;
    let q_theta = Quat::from_axis_angle(&Vector3::y(), theta)?;
    let q_psi = Quat::from_axis_angle(&Vector3::z(), psi)?;
    Ok(q_psi.mul(&q_theta).mul(&q_phi))
}
// ANCHOR_END: euler_to_quaternion
