//! Rotations (book chapter "Rotations", report Part I with §2.1.1, §2.1.2 and §2.2.1).
//!
//! Conventions (the book's Conventions page states the same):
//! - Rotation matrices are active and map body coordinates to world coordinates: v^I = R_B^I v^B.
//! - Euler sequences are named by their axis order and are intrinsic, composed body → world:
//!   ZYX is R = Rz(ψ) Ry(θ) Rx(φ); angles are listed in the order of the axes.
//! - Quaternions are scalar first `[w, x, y, z]` with the Hamilton product (ij = k); `p ⊗ q`
//!   applies q first, then p, like the matrix product R_p R_q.
//!
//! Parts:
//! - [`euler`]: Euler sequences by axis order, forward and inverse with gimbal-lock reporting,
//!   and the rate matrix W that maps Euler-angle rates to body rates.
//! - [`quaternion`]: unit quaternions, conversions to and from matrices (robust at trace −1),
//!   axis–angle both ways, the quaternion that turns one vector onto another.
//! - [`kernels`] and [`scalar`]: the arithmetic, written once over a number type so that the
//!   operation counts of §1.6 are measured on the real code.
//! - [`exercises`]: the report's exercises, each a function returning a printable result.

pub mod euler;
pub mod exercises;
pub mod kernels;
pub mod quaternion;
pub mod report;
pub mod scalar;

pub use euler::{Axis, EulerAngles, EulerSequence, GimbalLock};
pub use quaternion::{AxisAngle, AxisAngleCase, TraceFormula};

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// How far from orthonormal (max |RᵀR − I| entry) or from unit length an input may be and still
/// be taken as a rotation or a direction: loose enough for six typed decimals.
pub const INPUT_TOLERANCE: f64 = 1e-6;

/// Input that is not a rotation, a direction or an angle.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RotationError {
    /// An input is NaN or infinite.
    #[error("{what} is not a finite number ({value})")]
    NotFinite {
        /// Which input, as the message names it.
        what: String,
        /// Its value.
        value: f64,
    },
    /// A direction is not of unit length.
    #[error("{what} must be a unit vector, but its length is {length}")]
    NotUnit {
        /// Which input, as the message names it.
        what: String,
        /// Its length.
        length: f64,
    },
    /// A matrix is not orthonormal (beyond [`INPUT_TOLERANCE`]).
    #[error(
        "the matrix is not orthonormal: the largest entry of RᵀR − I is {deviation:e} (at most {INPUT_TOLERANCE:e} is accepted)"
    )]
    NotOrthonormal {
        /// The largest entry of |RᵀR − I|.
        deviation: f64,
    },
    /// An orthonormal matrix with determinant −1: a reflection.
    #[error("the matrix is a reflection, not a rotation: its determinant is {determinant}")]
    Reflection {
        /// det R (near −1 for a reflection).
        determinant: f64,
    },
    /// The name is not an Euler sequence (three of X, Y, Z, none twice in a row).
    #[error("an Euler sequence needs three axes with no axis twice in a row, got {0}")]
    BadSequence(String),
    /// A zero or non-finite quaternion, which has no direction to normalise to.
    #[error("the quaternion is zero (or not finite) and cannot be normalised")]
    ZeroQuaternion,
    /// W(φ, θ) cannot be inverted: θ = ±90°.
    #[error("W(φ, θ) is singular at cos θ = {cos_theta:e} (θ = ±90°): Euler-angle rates are undefined there")]
    SingularRates {
        /// cos θ, near 0.
        cos_theta: f64,
    },
}

/// A quaternion w + x i + y j + z k, scalar first. Over `f64` the public functions keep it unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quat<T = f64> {
    /// Scalar part.
    pub w: T,
    /// i component.
    pub x: T,
    /// j component.
    pub y: T,
    /// k component.
    pub z: T,
}

pub(crate) fn require_finite(what: &str, value: f64) -> Result<f64, RotationError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(RotationError::NotFinite { what: what.to_string(), value })
    }
}

/// Checks that `v` is a finite unit vector (within [`INPUT_TOLERANCE`]) and returns it normalised.
pub fn require_unit(what: &str, v: &Vector3<f64>) -> Result<Vector3<f64>, RotationError> {
    for &c in v.iter() {
        require_finite(what, c)?;
    }
    let length = v.norm();
    if (length - 1.0).abs() > INPUT_TOLERANCE {
        return Err(RotationError::NotUnit { what: what.to_string(), length });
    }
    Ok(v / length)
}

/// Checks that `m` is a rotation: finite, orthonormal within [`INPUT_TOLERANCE`], determinant +1.
pub fn require_rotation(m: &Matrix3<f64>) -> Result<(), RotationError> {
    for &c in m.iter() {
        require_finite("a matrix entry", c)?;
    }
    let deviation = (m.transpose() * m - Matrix3::identity()).abs().max();
    if deviation > INPUT_TOLERANCE {
        return Err(RotationError::NotOrthonormal { deviation });
    }
    let determinant = m.determinant();
    if determinant < 0.0 {
        return Err(RotationError::Reflection { determinant });
    }
    Ok(())
}

/// Row-major array ↔ nalgebra matrix.
pub fn to_matrix(a: &kernels::Mat3<f64>) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| a[i][j])
}
/// nalgebra matrix → row-major array (the inverse of [`to_matrix`]).
pub fn to_rows(m: &Matrix3<f64>) -> kernels::Mat3<f64> {
    [[m[(0, 0)], m[(0, 1)], m[(0, 2)]], [m[(1, 0)], m[(1, 1)], m[(1, 2)]], [m[(2, 0)], m[(2, 1)], m[(2, 2)]]]
}

/// The angle of the rotation that takes orientation `a` to `b` (0 when they are the same
/// orientation), from the matrices: robust near 0 and π. Used to compare orientations.
pub fn orientation_distance(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    quaternion::quat_from_matrix_unchecked(&(a.transpose() * b)).angle()
}

/// Wraps an angle into (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let r = a.rem_euclid(two_pi);
    if r > std::f64::consts::PI { r - two_pi } else { r }
}
