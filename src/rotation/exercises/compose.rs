//! §1.5 Half turns from matrices, composed.

#![allow(unused_imports)]
use std::fmt::{self, Write as _};
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::*;
/// `examples/data/quaternion_compose.toml`: two rotation matrices, rows listed top to bottom.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComposeProblem {
    /// R1, three rows of three.
    pub q1_matrix: Vec<Vec<f64>>,
    /// R2, three rows of three.
    pub q2_matrix: Vec<Vec<f64>>,
    #[serde(skip)]
    matrices: Vec<Matrix3<f64>>,
}

impl ComposeProblem {
    /// Reads and checks a problem file; `Err` names the file and line of the first bad value.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let mut p: ComposeProblem = file.parse()?;
        for (name, rows) in [("q1_matrix", &p.q1_matrix), ("q2_matrix", &p.q2_matrix)] {
            if rows.len() != 3 || rows.iter().any(|r| r.len() != 3) {
                return Err(file.error(name, "expected a 3 × 3 matrix: three rows of three numbers"));
            }
            for r in rows {
                for &v in r {
                    require_finite(&file, name, v)?;
                }
            }
            let m = Matrix3::from_fn(|i, j| rows[i][j]);
            crate::rotation::require_rotation(&m)
                .map_err(|e| file.error(name, format!("expected a rotation matrix: {e}")))?;
            p.matrices.push(m);
        }
        Ok(p)
    }

    /// Both matrices as quaternions and their products; `Err` only if a matrix is not a rotation.
    pub fn solve(&self) -> Result<ComposeReport, RotationError> {
        compose(&self.matrices[0], &self.matrices[1])
    }
}

/// One matrix as a quaternion, both ways (§1.5).
#[derive(Debug, Clone, Serialize)]
pub struct FromMatrix {
    /// The matrix, row-major.
    pub matrix: Mat3<f64>,
    /// tr R.
    pub trace: f64,
    /// |w|, |x|, |y|, |z| from the diagonal (the report's eq. 6).
    pub magnitudes: [f64; 4],
    /// The textbook w = √(1 + tr)/2 route: None when w = 0 and (R32 − R23)/(4w) divides by zero.
    pub trace_route: Option<Quat<f64>>,
    /// The quaternion by Shepperd's method (canonical, w ≥ 0).
    pub q: Quat<f64>,
}

/// §1.5: two matrices as quaternions, composed both ways.
#[derive(Debug, Clone, Serialize)]
pub struct ComposeReport {
    /// R1 as a quaternion.
    pub q1: FromMatrix,
    /// R2 as a quaternion.
    pub q2: FromMatrix,
    /// q1 ⊗ q2: R1 R2, rotation q2 first.
    pub product: Quat<f64>,
    /// The product's angle and axis.
    pub axis_angle: AxisAngle,
    /// max |R(q1 ⊗ q2) − R1 R2|
    pub matrix_check: f64,
    /// q2 ⊗ q1: the other order.
    pub reversed: Quat<f64>,
    /// Its angle and axis.
    pub reversed_axis_angle: AxisAngle,
    /// Angle between the orientations of q1 ⊗ q2 and q2 ⊗ q1.
    pub orders_differ_by: f64,
}

fn from_matrix(m: &Matrix3<f64>) -> Result<FromMatrix, RotationError> {
    let q = Quat::from_matrix(m)?;
    let r = |i: usize, j: usize| m[(i, j)];
    let trace = m.trace();
    let mag = |d: f64| (0.25 * d).max(0.0).sqrt();
    let magnitudes = [
        mag(1.0 + trace),
        mag(1.0 + r(0, 0) - r(1, 1) - r(2, 2)),
        mag(1.0 - r(0, 0) + r(1, 1) - r(2, 2)),
        mag(1.0 - r(0, 0) - r(1, 1) + r(2, 2)),
    ];
    let w = magnitudes[0];
    let trace_route = (w > 1e-9).then(|| Quat {
        w,
        x: (r(2, 1) - r(1, 2)) / (4.0 * w),
        y: (r(0, 2) - r(2, 0)) / (4.0 * w),
        z: (r(1, 0) - r(0, 1)) / (4.0 * w),
    });
    Ok(FromMatrix { matrix: to_rows(m), trace, magnitudes, trace_route, q })
}

// ANCHOR: compose
/// §1.5: both matrices as quaternions (Shepperd), their Hamilton product, its angle and axis.
pub fn compose(r1: &Matrix3<f64>, r2: &Matrix3<f64>) -> Result<ComposeReport, RotationError> {
    let q1 = from_matrix(r1)?;
    let q2 = from_matrix(r2)?;
    let product = q1.q.mul(&q2.q);
    let reversed = q2.q.mul(&q1.q);
    Ok(ComposeReport {
        matrix_check: max_abs_diff(&product.to_matrix(), &(r1 * r2)),
        axis_angle: product.axis_angle(),
        reversed_axis_angle: reversed.axis_angle(),
        orders_differ_by: orientation_distance(&product.to_matrix(), &reversed.to_matrix()),
        q1,
        q2,
        product,
        reversed,
    })
}
// ANCHOR_END: compose

impl fmt::Display for ComposeReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut s = String::new();
        for (name, fm) in [("q1", &self.q1), ("q2", &self.q2)] {
            let _ = writeln!(s, "{name} from the matrix");
            write_matrix(&mut s, "  ", &crate::rotation::to_matrix(&fm.matrix), 3);
            let m = &fm.magnitudes;
            let _ = writeln!(s, "  trace = {}", fixed(fm.trace, 6));
            let _ = writeln!(
                s,
                "  from the diagonal: |w| = {}, |x| = {}, |y| = {}, |z| = {}",
                fixed(m[0], 6),
                fixed(m[1], 6),
                fixed(m[2], 6),
                fixed(m[3], 6)
            );
            let route = match &fm.trace_route {
                Some(q) => quat(q, 6),
                None => "w = 0, so (R32 − R23)/(4w) divides by zero".to_string(),
            };
            let _ = writeln!(s, "  trace route (w first): {route}");
            let _ = writeln!(s, "  Shepperd (largest first): {name} = {}", quat(&fm.q, 6));
        }
        let _ = writeln!(s);
        let _ = writeln!(s, "q = q1 ⊗ q2 = {}", quat(&self.product, 6));
        let _ = writeln!(s, "  angle and axis: {}", axis_angle_text(&self.axis_angle));
        let _ = writeln!(s, "  check max |R(q) − R1 R2| = {}", fixed(self.matrix_check, 12));
        let _ = writeln!(s, "q2 ⊗ q1 = {}", quat(&self.reversed, 6));
        let _ = writeln!(s, "  angle and axis: {}", axis_angle_text(&self.reversed_axis_angle));
        let _ =
            writeln!(s, "  the two orders differ by a rotation of {}°", fixed(deg(self.orders_differ_by), 6));
        f.write_str(&s)
    }
}
