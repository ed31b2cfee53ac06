//! Attitude from the flat outputs (report §5.3): the body axes a quadrotor must have to produce
//! an acceleration a with yaw ψ, its thrust, and the Z-X-Y Euler angles of that attitude.
//!
//! The thrust acts along body z, so z_B ∥ a + g e₃ (world z up). The yaw fixes the heading
//! x_C = (cos ψ, sin ψ, 0); then y_B = z_B × x_C / ‖·‖ and x_B = y_B × z_B, R_B = [x_B y_B z_B].
//! Every rotation formula comes from [`crate::rotation`]: the angles are
//! `EulerSequence::ZXY.angles`, the rebuilds `EulerSequence::matrix`.

use std::fmt;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::data::{DataError, DataFile, require_finite};
use crate::fixed::fixed;
use crate::rotation::{EulerAngles, EulerSequence, RotationError, orientation_distance};

/// Below this, a + g e₃ (in m/s²) or ‖z_B × x_C‖ counts as zero.
pub const FLAT_EPS: f64 = 1e-9;

/// Flat outputs that fix no attitude.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlatnessError {
    /// a + g e₃ is (nearly) zero: its norm [m/s²].
    #[error("a + g e3 = 0 (free fall, |a + g e3| = {0:e} m/s²): no thrust, so no direction for z_B")]
    FreeFall(f64),
    /// z_B is (nearly) parallel to x_C: |z_B × x_C|.
    #[error("z_B is parallel to x_C (|z_B × x_C| = {0:e}): the yaw heading fixes no y_B")]
    HeadingParallel(f64),
    /// The Z-X-Y inverse failed (should not happen for a matrix built here).
    #[error("{0}")]
    Rotation(#[from] RotationError),
}

/// One index of the report's r_ij notation checked against the column it names.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IndexCheck {
    /// e.g. `r21`.
    pub entry: String,
    /// What the report says it is, e.g. `y_B2`.
    pub report_says: String,
    /// The entry of R_B at that index.
    pub matrix_value: f64,
    /// The component the report names.
    pub named_value: f64,
}

/// Everything §5.3 computes for one acceleration and yaw.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlatAttitude {
    /// a [m/s²], world frame.
    pub acceleration: [f64; 3],
    /// ψ [rad].
    pub yaw: f64,
    /// T = m ‖a + g e₃‖ [N].
    pub thrust: f64,
    /// x_C = (cos ψ, sin ψ, 0): the heading.
    pub x_c: [f64; 3],
    /// x_B = y_B × z_B.
    pub x_b: [f64; 3],
    /// y_B = z_B × x_C, normalised.
    pub y_b: [f64; 3],
    /// z_B = (a + g e₃)/‖a + g e₃‖: the thrust direction.
    pub z_b: [f64; 3],
    /// R_B = [x_B y_B z_B], rows.
    pub rotation: [[f64; 3]; 3],
    /// Z-X-Y angles (ψ, φ, θ), with the lock if cos φ = 0.
    pub zxy: EulerAngles,
    /// Angle between R_B and Rz(ψ) Rx(φ) Ry(θ): the round trip, 0 up to rounding.
    pub zxy_round_trip: f64,
    /// The report's last step: Rz(ψ) Ry(θ) Rx(φ) with the same three numbers.
    pub zyx_rebuild: [[f64; 3]; 3],
    /// Angle between R_B and the report's rebuild [rad].
    pub zyx_rebuild_error: f64,
    /// The report's r_ij names checked against R_B.
    pub index_checks: Vec<IndexCheck>,
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]])
}

/// The specific thrust ‖a + g e₃‖ [m/s²] and the body axes R_B = [x_B y_B z_B] (columns) that
/// give acceleration `a` with yaw ψ.
///
/// **Task** `flat_body_axes` (`scripts/task.sh start flat_body_axes`). Return
/// (‖a + g e₃‖, R_B) for the world acceleration `a` [m/s²] (world z up), the yaw `yaw` ψ [rad]
/// and gravity `gravity` g [m/s²] (pulling along −z). The thrust acts along body z, so z_B is the
/// unit vector along a + g e₃; the heading is x_C = (cos ψ, sin ψ, 0); y_B = z_B × x_C
/// normalised, and x_B = y_B × z_B. R_B's columns are x_B, y_B and z_B, in that order. Errors:
/// `FlatnessError::FreeFall(‖a + g e₃‖)` when that norm is not above [`FLAT_EPS`] (no thrust,
/// no direction for z_B), and `FlatnessError::HeadingParallel(‖z_B × x_C‖)` when that norm is
/// not above [`FLAT_EPS`] (the heading fixes no y_B). Every case of §5.3 starts from it: the
/// thrust, the axes, the matrix and the Euler angles of the answer are yours. Checked by
/// `tests/tasks/trajectory.rs` and the pinned answer of §5.3.
pub fn body_axes(a: [f64; 3], yaw: f64, gravity: f64) -> Result<(f64, Matrix3<f64>), FlatnessError> {
    let force = Vector3::from(a) + Vector3::new(0.0, 0.0, gravity);
    let norm = force.norm();
    if !(norm > FLAT_EPS) {
        return Err(FlatnessError::FreeFall(norm));
    }
    let z_b = force / norm;
    let x_c = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
    let cross = z_b.cross(&x_c);
    if !(cross.norm() > FLAT_EPS) {
        return Err(FlatnessError::HeadingParallel(cross.norm()));
    }
    let y_b = cross / cross.norm();
    let x_b = y_b.cross(&z_b);
    Ok((norm, Matrix3::from_columns(&[x_b, y_b, z_b])))
}

/// The Z-X-Y angles put back together twice: the round trip and the report's last step.
#[derive(Debug, Clone, PartialEq)]
pub struct Rebuilds {
    /// Angle [rad] between R_B and Rz(ψ) Rx(φ) Ry(θ): 0 up to rounding when the angles are R_B's.
    pub round_trip: f64,
    /// The report's rebuild Rz(ψ) Ry(θ) Rx(φ), the same three numbers in the Z-Y-X product.
    pub zyx: Matrix3<f64>,
    /// Angle [rad] between R_B and that rebuild.
    pub zyx_error: f64,
}

/// The two rebuilds of R_B from its Z-X-Y angles (ψ, φ, θ), and how far each is from R_B.
///
/// **Task** `zyx_rebuild` (`scripts/task.sh start zyx_rebuild`). Given the body axes `r` = R_B
/// and the Z-X-Y angles `zxy` = [ψ, φ, θ] [rad] (yaw about z, roll about x, pitch about y, in the
/// order `EulerSequence::ZXY.angles` returns them), return `Rebuilds`: `round_trip`, the angle
/// [rad] between R_B and Rz(ψ) Rx(φ) Ry(θ); `zyx`, the report's rebuild Rz(ψ) Ry(θ) Rx(φ) with
/// the same three numbers; and `zyx_error`, the angle [rad] between R_B and `zyx`. An angle
/// between two orientations is `crate::rotation::orientation_distance`; a product of elementary
/// rotations is `EulerSequence::matrix`, whose angles go in the order of its axes. The two
/// products agree only when φ or θ is 0 (Rx and Ry do not commute), which is the erratum of
/// §5.3. Errors: the `RotationError` of a non-finite angle. Every case of §5.3 with an attitude
/// prints your three results. Checked by `tests/tasks/trajectory.rs` and the pinned answer of §5.3.
pub fn rebuilds(r: &Matrix3<f64>, zxy: [f64; 3]) -> Result<Rebuilds, RotationError> {
    let [psi, phi, theta] = zxy;
    let round_trip = EulerSequence::ZXY.matrix([psi, phi, theta])?;
    // ZYX takes its angles in its axes' order: ψ about z, θ about y, φ about x.
    let zyx = EulerSequence::ZYX.matrix([psi, theta, phi])?;
    Ok(Rebuilds {
        round_trip: orientation_distance(r, &round_trip),
        zyx_error: orientation_distance(r, &zyx),
        zyx,
    })
}

// ANCHOR: entry
/// Report §5.3: the attitude, thrust and Z-X-Y angles for acceleration `a` [m/s²] and yaw ψ
/// [rad], for a vehicle of `mass` [kg] under `gravity` [m/s²].
pub fn flat_attitude(a: [f64; 3], yaw: f64, mass: f64, gravity: f64) -> Result<FlatAttitude, FlatnessError> {
    // The axes (z_B along a + g e₃, y_B = z_B × x_C normalised, x_B = y_B × z_B): body_axes.
    let (norm, r) = body_axes(a, yaw, gravity)?;
    let (x_b, y_b, z_b): (Vector3<f64>, Vector3<f64>, Vector3<f64>) =
        (r.column(0).into(), r.column(1).into(), r.column(2).into());
    let x_c = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
    let zxy = EulerSequence::ZXY.angles(&r)?;
    // The round trip and the report's Z-Y-X rebuild of the same angles: rebuilds.
    let rebuilt = rebuilds(&r, zxy.angles)?;
    // The report: r21 = y_B2, r01 = y_B0, r20 = x_B2, "etc." (r11 = y_B1, r22 = z_B2 for ψ, θ).
    let named = [
        ("r21", "y_B2", y_b.z),
        ("r01", "y_B0", y_b.x),
        ("r11", "y_B1", y_b.y),
        ("r20", "x_B2", x_b.z),
        ("r22", "z_B2", z_b.z),
    ];
    let index_checks = named
        .iter()
        .map(|(entry, says, value)| {
            let bytes = entry.as_bytes();
            let (i, j) = ((bytes[1] - b'0') as usize, (bytes[2] - b'0') as usize);
            IndexCheck {
                entry: entry.to_string(),
                report_says: says.to_string(),
                matrix_value: r[(i, j)],
                named_value: *value,
            }
        })
        .collect();
    Ok(FlatAttitude {
        acceleration: a,
        yaw,
        thrust: mass * norm,
        x_c: arr(&x_c),
        x_b: arr(&x_b),
        y_b: arr(&y_b),
        z_b: arr(&z_b),
        rotation: rows(&r),
        zxy_round_trip: rebuilt.round_trip,
        zyx_rebuild: rows(&rebuilt.zyx),
        zyx_rebuild_error: rebuilt.zyx_error,
        zxy,
        index_checks,
    })
}
// ANCHOR_END: entry

/// One case of `examples/data/flat_attitude.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FlatCase {
    /// The case's name, as the answer shows it.
    pub name: String,
    /// World acceleration [m/s²].
    pub acceleration: [f64; 3],
    /// ψ [°].
    pub yaw_deg: f64,
}

/// The exercise file: the vehicle's mass and gravity, and the cases.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FlatProblem {
    /// m [kg].
    pub mass: f64,
    /// g [m/s²].
    pub gravity: f64,
    /// The cases, one per `[[case]]` table.
    pub case: Vec<FlatCase>,
}

impl FlatProblem {
    /// Reads and checks a problem file; `Err` names the file and line of the first bad value.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let problem: FlatProblem = file.parse()?;
        for (name, v) in [("mass", problem.mass), ("gravity", problem.gravity)] {
            require_finite(&file, name, v)?;
            if v <= 0.0 {
                return Err(file.error(name, format!("expected a number greater than 0, found {v}")));
            }
        }
        if problem.case.is_empty() {
            return Err(file.error("case", "expected at least one [[case]]"));
        }
        for (i, c) in problem.case.iter().enumerate() {
            for (k, v) in c.acceleration.iter().enumerate() {
                require_finite(&file, &format!("case[{i}].acceleration"), *v)
                    .map_err(|e| DataError { message: format!("component {k}: {}", e.message), ..e })?;
            }
            require_finite(&file, &format!("case[{i}].yaw_deg"), c.yaw_deg)?;
        }
        Ok(problem)
    }

    /// Every case: its attitude, or why it has none (a singular case is an answer, not a crash).
    pub fn solve(&self) -> FlatReport {
        let cases = self
            .case
            .iter()
            .map(|c| FlatOutcome {
                name: c.name.clone(),
                result: flat_attitude(c.acceleration, c.yaw_deg.to_radians(), self.mass, self.gravity)
                    .map_err(|e| e.to_string()),
            })
            .collect();
        FlatReport { mass: self.mass, gravity: self.gravity, cases }
    }
}

/// One case's answer: its attitude, or why it has none.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlatOutcome {
    /// The case's name.
    pub name: String,
    /// The attitude, or the error's message (a singular case is an answer).
    pub result: Result<FlatAttitude, String>,
}

/// §5.3's answer: every case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlatReport {
    /// m [kg].
    pub mass: f64,
    /// g [m/s²].
    pub gravity: f64,
    /// One outcome per case, in the file's order.
    pub cases: Vec<FlatOutcome>,
}

fn v3(v: &[f64; 3]) -> String {
    format!("({:>9}, {:>9}, {:>9})", fixed(v[0], 6), fixed(v[1], 6), fixed(v[2], 6))
}

fn matrix(f: &mut fmt::Formatter<'_>, m: &[[f64; 3]; 3]) -> fmt::Result {
    for row in m {
        writeln!(f, "    [{:>10} {:>10} {:>10} ]", fixed(row[0], 6), fixed(row[1], 6), fixed(row[2], 6))?;
    }
    Ok(())
}

impl fmt::Display for FlatAttitude {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "  a = {} m/s², ψ = {}°", v3(&self.acceleration), fixed(self.yaw.to_degrees(), 3))?;
        writeln!(f, "  thrust m|a + g e3| = {} N", fixed(self.thrust, 6))?;
        writeln!(f, "  z_B = {}", v3(&self.z_b))?;
        writeln!(f, "  x_C = {}", v3(&self.x_c))?;
        writeln!(f, "  y_B = {}", v3(&self.y_b))?;
        writeln!(f, "  x_B = {}", v3(&self.x_b))?;
        writeln!(f, "  R_B = [x_B y_B z_B]")?;
        matrix(f, &self.rotation)?;
        let [psi, phi, theta] = self.zxy.angles;
        writeln!(
            f,
            "  Z-X-Y angles: ψ = {}°, φ = {}°, θ = {}°",
            fixed(psi.to_degrees(), 6),
            fixed(phi.to_degrees(), 6),
            fixed(theta.to_degrees(), 6)
        )?;
        if let Some(lock) = &self.zxy.lock {
            writeln!(
                f,
                "  gimbal lock (cos φ = 0): only {} = {}° is in the matrix; θ set to 0",
                lock.name,
                fixed(lock.combination.to_degrees(), 6)
            )?;
        }
        writeln!(
            f,
            "  round trip Rz(ψ) Rx(φ) Ry(θ) vs R_B: {}°",
            fixed(self.zxy_round_trip.to_degrees(), 9)
        )?;
        writeln!(f, "  report's index notation (R_B = [x_B y_B z_B], r_ij = row i, column j):")?;
        for c in &self.index_checks {
            writeln!(
                f,
                "    {} = {:>10}   {} = {:>10}",
                c.entry,
                fixed(c.matrix_value, 6),
                c.report_says,
                fixed(c.named_value, 6)
            )?;
        }
        writeln!(f, "  report's rebuild Rz(ψ) Ry(θ) Rx(φ) with the same angles:")?;
        matrix(f, &self.zyx_rebuild)?;
        writeln!(f, "  angle between it and R_B: {}°", fixed(self.zyx_rebuild_error.to_degrees(), 6))
    }
}

impl fmt::Display for FlatReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Attitude from flat outputs, m = {} kg, g = {} m/s²",
            fixed(self.mass, 3),
            fixed(self.gravity, 5)
        )?;
        for case in &self.cases {
            writeln!(f)?;
            writeln!(f, "{}", case.name)?;
            match &case.result {
                Ok(a) => write!(f, "{a}")?,
                Err(e) => writeln!(f, "  no attitude: {e}")?,
            }
        }
        Ok(())
    }
}
