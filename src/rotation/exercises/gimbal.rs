//! §1.2 / §1.3 Gimbal lock.

#![allow(unused_imports)]
use std::fmt::{self, Write as _};
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::*;
/// One case as the data file gives it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GimbalCaseInput {
    /// The Euler sequence's name, e.g. "ZXZ".
    pub sequence: String,
    /// (ψ, θ, φ) in degrees.
    pub angles_deg: Vec<f64>,
}

/// `examples/data/gimbal_lock.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GimbalProblem {
    /// The cases, one per `[[case]]` table.
    pub case: Vec<GimbalCaseInput>,
    #[serde(skip)]
    cases: Vec<(EulerSequence, [f64; 3])>,
}

impl GimbalProblem {
    /// Reads and checks a problem file; `Err` names the file and line of the first bad value.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let mut p: GimbalProblem = file.parse()?;
        if p.case.is_empty() {
            return Err(file.error("case", "expected at least one [[case]]"));
        }
        for (i, c) in p.case.iter().enumerate() {
            let seq = match c.sequence.as_str() {
                "ZXZ" => EulerSequence::ZXZ,
                "ZYX" => EulerSequence::ZYX,
                other => {
                    return Err(file.error(
                        &format!("case[{i}].sequence"),
                        format!("expected \"ZXZ\" or \"ZYX\", found \"{other}\""),
                    ));
                }
            };
            p.cases.push((seq, angles_field(&file, &format!("case[{i}].angles_deg"), &c.angles_deg)?));
        }
        Ok(p)
    }

    /// Every case's answer; `Err` if a case's angles make no rotation.
    pub fn solve(&self) -> Result<GimbalReport, RotationError> {
        let cases = self.cases.iter().map(|(seq, a)| gimbal_case(*seq, *a)).collect::<Result<_, _>>()?;
        Ok(GimbalReport { cases })
    }

    /// The cases as parsed: sequence and angles in radians.
    pub fn cases(&self) -> &[(EulerSequence, [f64; 3])] {
        &self.cases
    }
}

/// Everything §1.2/§1.3 asks about one locked (or unlocked) attitude.
#[derive(Debug, Clone, Serialize)]
pub struct GimbalCase {
    /// The Euler sequence's name.
    pub sequence: String,
    /// The angles in radians, in the sequence's order.
    pub angles: [f64; 3],
    /// The matrix of the angles, row-major.
    pub matrix: Mat3<f64>,
    /// R_a(α + σγ) R_b(β): the collapsed form; max |difference| from the product.
    pub collapsed_error: Option<f64>,
    /// The report's own collapsed matrix (eq. 4, 5, or the two of §1.3), and max |difference|.
    pub report_form: Option<String>,
    /// max |report form − product|, where the report gives one.
    pub report_error: Option<f64>,
    /// The angles the inverse recovers, and what gimbal lock lost.
    pub inverse: EulerAngles,
    /// Angle between the orientations of the recovered and the given angles in radians.
    pub round_trip_error: f64,
    /// Another (ψ, φ) with the same combination: the same matrix, max |difference|.
    pub other_angles: [f64; 3],
    /// max |R(other angles) − R|.
    pub other_error: f64,
    /// The matrix's angle and axis, through the quaternion.
    pub axis_angle: AxisAngle,
    /// The report's trace formula for angle and axis at the same matrix.
    pub trace_formula: TraceFormula,
    /// §1.2 only: the argument of cos⁻¹ in the report's angle formula as printed (no division by 2).
    pub report_argument_as_written: Option<f64>,
}

// ANCHOR: gimbal_case
/// §1.2/§1.3: at a locked attitude, the matrix, what it collapses to, what the inverse recovers,
/// and both axis–angle inverses (robust, and the report's trace formula).
pub fn gimbal_case(seq: EulerSequence, angles: [f64; 3]) -> Result<GimbalCase, RotationError> {
    let m = seq.matrix(angles)?;
    let inverse = seq.angles(&m)?;
    let round_trip_error = orientation_distance(&m, &seq.matrix(inverse.angles)?);
    let [psi, theta, phi] = angles;
    let (collapsed_error, other_angles) = match &inverse.lock {
        Some(lock) => {
            let collapsed =
                elementary(seq.axes[0], psi + lock.sign * phi) * elementary(seq.axes[1], inverse.angles[1]);
            // Shift ψ by 30° and φ by ∓30°: the combination, and so the matrix, stays the same.
            let shift = rad(30.0);
            (Some(max_abs_diff(&collapsed, &m)), [psi + shift, theta, phi - lock.sign * shift])
        }
        None => (None, [psi + rad(30.0), theta, phi - rad(30.0)]),
    };
    let other_error = max_abs_diff(&seq.matrix(other_angles)?, &m);
    let (ct, st) = (theta.cos(), theta.sin());
    let (report_form, report_matrix) = match (seq.name().as_str(), inverse.lock.is_some()) {
        ("ZXZ", true) if ct > 0.0 => (Some("eq. (4)"), Some(report::eq4(psi, phi))),
        ("ZXZ", true) => (Some("eq. (5)"), Some(report::eq5(psi, phi))),
        ("ZYX", true) if st > 0.0 => (Some("§1.3, θ = +90°"), Some(report::zyx_up(psi, phi))),
        ("ZYX", true) => (Some("§1.3, θ = −90°"), Some(report::zyx_down(psi, phi))),
        _ => (None, None),
    };
    let report_argument_as_written = (seq == EulerSequence::ZXZ && inverse.lock.is_some() && ct > 0.0)
        .then(|| report::eq_1_2_argument_as_written(psi, phi));
    Ok(GimbalCase {
        sequence: seq.name(),
        angles,
        matrix: to_rows(&m),
        collapsed_error,
        report_form: report_form.map(String::from),
        report_error: report_matrix.map(|r| max_abs_diff(&r, &m)),
        inverse,
        round_trip_error,
        other_angles,
        other_error,
        axis_angle: AxisAngle::from_matrix(&m)?,
        trace_formula: TraceFormula::of(&m)?,
        report_argument_as_written,
    })
}
// ANCHOR_END: gimbal_case

/// §1.2/§1.3's answer.
#[derive(Debug, Clone, Serialize)]
pub struct GimbalReport {
    /// One entry per case of the file.
    pub cases: Vec<GimbalCase>,
}

impl fmt::Display for GimbalReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut s = String::new();
        for (k, c) in self.cases.iter().enumerate() {
            if k > 0 {
                let _ = writeln!(s);
            }
            let _ = writeln!(s, "{} with (ψ, θ, φ) = {}", c.sequence, degs(&c.angles));
            write_matrix(&mut s, "  ", &crate::rotation::to_matrix(&c.matrix), 6);
            match (&c.inverse.lock, c.collapsed_error) {
                (Some(lock), Some(e)) => {
                    let a = c.sequence.chars().next().unwrap_or('?');
                    let b = c.sequence.chars().nth(1).unwrap_or('?');
                    let _ = writeln!(
                        s,
                        "  gimbal lock: R = R{}({}) R{}({}°), max |difference| {}",
                        a.to_ascii_lowercase(),
                        lock.name,
                        b.to_ascii_lowercase(),
                        fixed(deg(c.inverse.angles[1]), 0),
                        fixed(e, 12)
                    );
                    let _ = writeln!(
                        s,
                        "  only {} = {}° can be recovered",
                        lock.name,
                        fixed(deg(lock.combination), 3)
                    );
                }
                _ => {
                    let _ = writeln!(s, "  not at gimbal lock");
                }
            }
            if let (Some(form), Some(e)) = (&c.report_form, c.report_error) {
                let verdict = if e < 1e-12 { "agrees" } else { "WRONG" };
                let _ = writeln!(s, "  report's {form}: max |difference| {} ({verdict})", fixed(e, 6));
            }
            let _ = writeln!(s, "  inverse returns {}", degs(&c.inverse.angles));
            let _ =
                writeln!(s, "  orientation error of the round trip: {}°", fixed(deg(c.round_trip_error), 9));
            let _ = writeln!(
                s,
                "  same matrix from {}: max |difference| {}",
                degs(&c.other_angles),
                fixed(c.other_error, 12)
            );
            let _ = writeln!(s, "  axis–angle (robust): {}", axis_angle_text(&c.axis_angle));
            let t = &c.trace_formula;
            let _ = writeln!(
                s,
                "  trace formula: tr R = {}, cos a = (tr R − 1)/2 = {}, a = {}°",
                fixed(t.trace, 6),
                fixed(t.cos_angle, 6),
                fixed(deg(t.angle), 3)
            );
            let _ = match &t.axis {
                Some(n) => writeln!(s, "                 axis {}", vec3(n, 6)),
                None => {
                    writeln!(s, "                 axis: none, 2 sin a = 0 and the formula divides by zero")
                }
            };
            if let Some(a) = c.report_argument_as_written {
                let angle = if a.abs() <= 1.0 + 1e-12 {
                    format!("{}°", fixed(deg(a.clamp(-1.0, 1.0).acos()), 3))
                } else {
                    "undefined (outside [−1, 1])".to_string()
                };
                let _ = writeln!(
                    s,
                    "  report's §1.2 formula as printed (no /2): cos⁻¹({}) = {angle}",
                    fixed(a, 3)
                );
            }
        }
        f.write_str(&s)
    }
}

/// For the figure: the (ψ, φ) pairs on a grid of `step` degrees whose matrix equals that of
/// `angles` (θ kept) to 1e-9.
pub fn same_matrix_pairs(
    seq: EulerSequence,
    angles: [f64; 3],
    step_deg: f64,
) -> Result<Vec<(f64, f64)>, RotationError> {
    let target = seq.matrix(angles)?;
    let n = (360.0 / step_deg).round() as i64;
    let mut pairs = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            let (psi, phi) = (-180.0 + i as f64 * step_deg, -180.0 + j as f64 * step_deg);
            if max_abs_diff(&seq.matrix([rad(psi), angles[1], rad(phi)])?, &target) < 1e-9 {
                pairs.push((psi, phi));
            }
        }
    }
    Ok(pairs)
}
