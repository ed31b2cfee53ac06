//! The report's rotation exercises, one function (or problem type) each, returning results that
//! print as the book shows them and serialise for the CasADi cross-checks.

mod zxz;
mod gimbal;
mod vector_pair;
mod compose;
mod op_counts;
mod euler_rates;
mod euler_quaternion;

pub use zxz::*;
pub use gimbal::*;
pub use vector_pair::*;
pub use compose::*;
pub use op_counts::*;
pub use euler_rates::*;
pub use euler_quaternion::*;

use std::fmt::Write as _;

use nalgebra::{Matrix3, Vector3};

use super::euler::{
    Axis, EulerAngles, EulerSequence, elementary, euler_rate_matrix, euler_rate_matrix_inverse, zyx_matrix,
};
use super::kernels::{self, Mat3};
use super::quaternion::{AxisAngle, AxisAngleCase, TraceFormula, VectorPairCase, quaternion_between};
use super::scalar::{Counted, OpCount, count_ops};
use super::{Quat, RotationError, orientation_distance, report, to_rows};
use crate::data::{DataError, DataFile, require_finite};
use crate::fixed::fixed;

// ---------- printing helpers ----------

pub(super) fn deg(a: f64) -> f64 {
    a.to_degrees()
}

pub(super) fn rad(a: f64) -> f64 {
    a.to_radians()
}

/// A matrix, one row per line, each entry `width` wide with `decimals` decimals.
pub(super) fn write_matrix(out: &mut String, indent: &str, m: &Matrix3<f64>, decimals: usize) {
    for i in 0..3 {
        let _ = writeln!(
            out,
            "{indent}[{:>w$} {:>w$} {:>w$} ]",
            fixed(m[(i, 0)], decimals),
            fixed(m[(i, 1)], decimals),
            fixed(m[(i, 2)], decimals),
            w = decimals + 4
        );
    }
}

pub(super) fn vec3(v: &[f64; 3], decimals: usize) -> String {
    format!("({}, {}, {})", fixed(v[0], decimals), fixed(v[1], decimals), fixed(v[2], decimals))
}

pub(super) fn quat(q: &Quat<f64>, decimals: usize) -> String {
    format!(
        "[{}, {}, {}, {}]",
        fixed(q.w, decimals),
        fixed(q.x, decimals),
        fixed(q.y, decimals),
        fixed(q.z, decimals)
    )
}

pub(super) fn degs(a: &[f64; 3]) -> String {
    format!("({}°, {}°, {}°)", fixed(deg(a[0]), 3), fixed(deg(a[1]), 3), fixed(deg(a[2]), 3))
}

pub(super) fn max_abs_diff(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).abs().max()
}

pub(super) fn axis_angle_text(aa: &AxisAngle) -> String {
    match (aa.case, &aa.axis) {
        (AxisAngleCase::Identity, _) => format!("{}° (the identity: no axis)", fixed(deg(aa.angle), 3)),
        (AxisAngleCase::HalfTurn, Some(n)) => {
            format!("{}° about ±{}, half turn", fixed(deg(aa.angle), 3), vec3(n, 6))
        }
        (_, Some(n)) => format!("{}° about {}", fixed(deg(aa.angle), 3), vec3(n, 6)),
        (_, None) => format!("{}°", fixed(deg(aa.angle), 3)),
    }
}

pub use crate::rng::SplitMix;

pub(super) fn angles_field(file: &DataFile, field: &str, a: &[f64]) -> Result<[f64; 3], DataError> {
    if a.len() != 3 {
        return Err(file.error(
            field,
            format!("expected three angles in degrees [first, second, third], found {}", a.len()),
        ));
    }
    for &v in a {
        require_finite(file, field, v)?;
    }
    Ok([rad(a[0]), rad(a[1]), rad(a[2])])
}

pub(super) fn vector_field(file: &DataFile, field: &str, a: &[f64]) -> Result<Vector3<f64>, DataError> {
    if a.len() != 3 {
        return Err(file.error(field, format!("expected a vector of three numbers, found {}", a.len())));
    }
    for &v in a {
        require_finite(file, field, v)?;
    }
    Ok(Vector3::new(a[0], a[1], a[2]))
}
