//! §2.2.1 Euler angles → quaternion.

#![allow(unused_imports)]
use std::fmt::{self, Write as _};
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::*;
/// `examples/data/euler_quaternion.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EulerQuaternionProblem {
    /// (φ, θ, ψ) in degrees.
    pub attitudes_deg: Vec<Vec<f64>>,
    /// Sweep of a [deg] for the error figure: from, to, step.
    pub sweep_deg: Vec<f64>,
    #[serde(skip)]
    attitudes: Vec<[f64; 3]>,
}

impl EulerQuaternionProblem {
    /// Reads and checks a problem file; `Err` names the file and line of the first bad value.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let mut p: EulerQuaternionProblem = file.parse()?;
        for (i, a) in p.attitudes_deg.iter().enumerate() {
            p.attitudes.push(angles_field(&file, &format!("attitudes_deg[{i}]"), a)?);
        }
        if p.sweep_deg.len() != 3
            || p.sweep_deg.iter().any(|v| !v.is_finite())
            || p.sweep_deg[2] <= 0.0
            || p.sweep_deg[1] <= p.sweep_deg[0]
        {
            return Err(
                file.error("sweep_deg", "expected [from, to, step] in degrees with from < to and step > 0")
            );
        }
        if (p.sweep_deg[1] - p.sweep_deg[0]) / p.sweep_deg[2] > 100_000.0 {
            return Err(file.error("sweep_deg", "expected at most 100000 steps"));
        }
        Ok(p)
    }

    /// The swept values of a in radians, from the file's `sweep_deg` (from, to, step in degrees).
    pub fn sweep(&self) -> Vec<f64> {
        let [from, to, step] = [self.sweep_deg[0], self.sweep_deg[1], self.sweep_deg[2]];
        let n = ((to - from) / step + 1e-9).floor() as usize;
        (0..=n).map(|i| rad(from + i as f64 * step)).collect()
    }

    /// Each attitude's quaternion and the summed-quaternion error sweeps; `Err` if an attitude is not finite.
    pub fn solve(&self) -> Result<EulerQuaternionReport, RotationError> {
        let attitudes = self.attitudes.iter().map(|&a| euler_quaternion(a)).collect::<Result<_, _>>()?;
        let sweeps = summed_error_sweeps(&self.sweep())?;
        Ok(EulerQuaternionReport { attitudes, sweeps })
    }
}

pub use crate::rotation::quaternion::zyx_quaternion;

/// §2.2.1: one attitude's quaternion, the right way and the report's summed way.
#[derive(Debug, Clone, Serialize)]
pub struct EulerQuaternion {
    /// (φ, θ, ψ) in radians.
    pub attitude: [f64; 3],
    /// q = q_ψ ⊗ q_θ ⊗ q_φ (ZYX).
    pub q: Quat<f64>,
    /// Angle between R(q) and Rz Ry Rx.
    pub matrix_check: f64,
    /// The report's summed quaternion, not a product.
    pub summed: Quat<f64>,
    /// Angle between the summed quaternion's rotation and the true one.
    pub summed_error: f64,
    /// The product in the wrong order, q_φ ⊗ q_θ ⊗ q_ψ, and its error.
    pub wrong_order_error: f64,
}

// ANCHOR: euler_quaternion_signature
/// §2.2.1 at one attitude (φ, θ, ψ) in radians: the quaternion, checked against Rz Ry Rx, and the
/// report's summed and wrong-order quaternions with their errors.
pub fn euler_quaternion(attitude: [f64; 3]) -> Result<EulerQuaternion, RotationError> {
    // ANCHOR_END: euler_quaternion_signature
    let [phi, theta, psi] = attitude;
    let q = zyx_quaternion(phi, theta, psi)?;
    let m = zyx_matrix(phi, theta, psi)?;
    let summed = report::summed_quaternion(phi, theta, psi);
    let wrong = Quat::from_axis_angle(&Vector3::x(), phi)?
        .mul(&Quat::from_axis_angle(&Vector3::y(), theta)?)
        .mul(&Quat::from_axis_angle(&Vector3::z(), psi)?);
    Ok(EulerQuaternion {
        attitude,
        q,
        matrix_check: orientation_distance(&q.to_matrix(), &m),
        summed,
        summed_error: orientation_distance(&summed.to_matrix(), &m),
        wrong_order_error: orientation_distance(&wrong.to_matrix(), &m),
    })
}

/// One curve of the figure: the summed quaternion's error along a line of attitudes.
#[derive(Debug, Clone, Serialize)]
pub struct ErrorSweep {
    /// The line of attitudes, as the figure's legend shows it.
    pub label: String,
    /// (a, error), both in radians: the figure's curve (not in the JSON answer, which holds
    /// the largest error and where, as the text prints them).
    #[serde(skip)]
    pub points: Vec<(f64, f64)>,
    /// The largest error along the line in radians.
    pub max_error: f64,
    /// The a (in radians) where it is largest.
    pub at: f64,
}

/// A line of attitudes: its label and a ↦ (φ, θ, ψ).
pub type AttitudeLine = (&'static str, fn(f64) -> [f64; 3]);

/// The lines of attitudes the figure follows.
pub fn sweep_lines() -> Vec<AttitudeLine> {
    vec![
        ("roll only: (a, 0, 0)", |a| [a, 0.0, 0.0]),
        ("all equal: (a, a, a)", |a| [a, a, a]),
        ("pitch a, roll and yaw 30°: (30°, a, 30°)", |a| [rad(30.0), a, rad(30.0)]),
    ]
}

/// The summed quaternion's error along each of [`sweep_lines`] at the angles `sweep` in radians.
pub fn summed_error_sweeps(sweep: &[f64]) -> Result<Vec<ErrorSweep>, RotationError> {
    sweep_lines()
        .into_iter()
        .map(|(label, line)| {
            let points = sweep
                .iter()
                .map(|&a| Ok((a, euler_quaternion(line(a))?.summed_error)))
                .collect::<Result<Vec<_>, RotationError>>()?;
            let (at, max_error) =
                points.iter().copied().fold((0.0, -1.0), |b, p| if p.1 > b.1 + 1e-12 { p } else { b });
            Ok(ErrorSweep { label: label.to_string(), points, max_error, at })
        })
        .collect()
}

/// §2.2.1's answer: each attitude, and the error sweeps for the figure.
#[derive(Debug, Clone, Serialize)]
pub struct EulerQuaternionReport {
    /// One entry per attitude of the file.
    pub attitudes: Vec<EulerQuaternion>,
    /// The error curves of the figure; the text prints each one's largest error.
    pub sweeps: Vec<ErrorSweep>,
}

impl fmt::Display for EulerQuaternionReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut s = String::new();
        for a in &self.attitudes {
            let _ = writeln!(s, "(φ, θ, ψ) = {}", degs(&a.attitude));
            let _ = writeln!(s, "  q = q_ψ ⊗ q_θ ⊗ q_φ = {}", quat(&a.q, 6));
            let _ = writeln!(s, "  R(q) against Rz(ψ) Ry(θ) Rx(φ): {}° apart", fixed(deg(a.matrix_check), 9));
            let _ = writeln!(
                s,
                "  report's sum = {}: {}° off",
                quat(&a.summed, 6),
                fixed(deg(a.summed_error), 3)
            );
            let _ = writeln!(
                s,
                "  product in the wrong order q_φ ⊗ q_θ ⊗ q_ψ: {}° off",
                fixed(deg(a.wrong_order_error), 3)
            );
        }
        let _ = writeln!(s);
        let _ = writeln!(s, "Largest error of the summed quaternion along each line of the figure");
        for sw in &self.sweeps {
            let _ = writeln!(
                s,
                "  {:<44} {}° at a = {}°",
                sw.label,
                fixed(deg(sw.max_error), 3),
                fixed(deg(sw.at), 1)
            );
        }
        f.write_str(&s)
    }
}
