//! The report's rotation exercises, one function (or problem type) each, returning results that
//! print as the book shows them and serialise for the CasADi cross-checks.

use std::fmt::{self, Write as _};
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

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

fn deg(a: f64) -> f64 {
    a.to_degrees()
}

fn rad(a: f64) -> f64 {
    a.to_radians()
}

/// A matrix, one row per line, each entry `width` wide with `decimals` decimals.
fn write_matrix(out: &mut String, indent: &str, m: &Matrix3<f64>, decimals: usize) {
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

fn vec3(v: &[f64; 3], decimals: usize) -> String {
    format!("({}, {}, {})", fixed(v[0], decimals), fixed(v[1], decimals), fixed(v[2], decimals))
}

fn quat(q: &Quat<f64>, decimals: usize) -> String {
    format!(
        "[{}, {}, {}, {}]",
        fixed(q.w, decimals),
        fixed(q.x, decimals),
        fixed(q.y, decimals),
        fixed(q.z, decimals)
    )
}

fn degs(a: &[f64; 3]) -> String {
    format!("({}°, {}°, {}°)", fixed(deg(a[0]), 3), fixed(deg(a[1]), 3), fixed(deg(a[2]), 3))
}

fn max_abs_diff(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).abs().max()
}

fn axis_angle_text(aa: &AxisAngle) -> String {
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

fn angles_field(file: &DataFile, field: &str, a: &[f64]) -> Result<[f64; 3], DataError> {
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

fn vector_field(file: &DataFile, field: &str, a: &[f64]) -> Result<Vector3<f64>, DataError> {
    if a.len() != 3 {
        return Err(file.error(field, format!("expected a vector of three numbers, found {}", a.len())));
    }
    for &v in a {
        require_finite(file, field, v)?;
    }
    Ok(Vector3::new(a[0], a[1], a[2]))
}

// ====================================================================================
// §1.1 The ZXZ matrix
// ====================================================================================

/// `examples/data/zxz_matrix.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZxzProblem {
    /// (ψ, θ, φ) in degrees, shown one by one.
    pub samples_deg: Vec<Vec<f64>>,
    /// How many random angle triples the entry-by-entry check uses.
    pub random_samples: usize,
    pub seed: u64,
    #[serde(skip)]
    samples: Vec<[f64; 3]>,
}

impl ZxzProblem {
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let mut p: ZxzProblem = file.parse()?;
        for (i, a) in p.samples_deg.iter().enumerate() {
            p.samples.push(angles_field(&file, &format!("samples_deg[{i}]"), a)?);
        }
        if !(1..=1_000_000).contains(&p.random_samples) {
            return Err(file.error(
                "random_samples",
                format!("expected between 1 and 1000000, found {}", p.random_samples),
            ));
        }
        Ok(p)
    }

    pub fn solve(&self) -> Result<ZxzCheck, RotationError> {
        zxz_check(&self.samples, self.random_samples, self.seed)
    }
}

/// One angle triple: the product, and the inverse back to angles.
#[derive(Debug, Clone, Serialize)]
pub struct ZxzSample {
    pub angles: [f64; 3],
    pub product: Mat3<f64>,
    pub eq3: Mat3<f64>,
    pub recovered: EulerAngles,
    /// Angle of R(recovered)ᵀ R(angles): 0 if the inverse found the same orientation.
    pub round_trip_error: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct ZxzCheck {
    pub random_samples: usize,
    pub seed: u64,
    /// max over the random triples of |eq.(3)_ij − (Rz Rx Rz)_ij|, per entry.
    pub eq3_max_error: Mat3<f64>,
    /// max |eq.(1a) − Rz(ψ)|, |eq.(1b) − Rx(θ)|, |eq.(1c) − Rz(φ)| over the same triples.
    pub eq1_max_error: [f64; 3],
    pub samples: Vec<ZxzSample>,
}

// ANCHOR: zxz_check
/// §1.1: the report's eq. (1) and eq. (3) against the product Rz(ψ) Rx(θ) Rz(φ).
pub fn zxz_check(samples: &[[f64; 3]], random_samples: usize, seed: u64) -> Result<ZxzCheck, RotationError> {
    let zxz = EulerSequence::ZXZ;
    let mut rng = SplitMix(seed);
    let mut eq3_max_error = [[0.0; 3]; 3];
    let mut eq1_max_error = [0.0; 3];
    for _ in 0..random_samples {
        let [psi, theta, phi] = rng.angles();
        let product = zxz.matrix([psi, theta, phi])?;
        let d = (report::eq3(psi, theta, phi) - product).abs();
        for (i, row) in eq3_max_error.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = f64::max(*e, d[(i, j)]);
            }
        }
        let eq1 = [
            max_abs_diff(&report::eq1_z(psi), &elementary(Axis::Z, psi)),
            max_abs_diff(&report::eq1_x(theta), &elementary(Axis::X, theta)),
            max_abs_diff(&report::eq1_z(phi), &elementary(Axis::Z, phi)),
        ];
        for (m, e) in eq1_max_error.iter_mut().zip(eq1) {
            *m = f64::max(*m, e);
        }
    }
    let samples = samples
        .iter()
        .map(|&angles| {
            let product = zxz.matrix(angles)?;
            let recovered = zxz.angles(&product)?;
            let round_trip_error = orientation_distance(&product, &zxz.matrix(recovered.angles)?);
            let eq3 = to_rows(&report::eq3(angles[0], angles[1], angles[2]));
            Ok(ZxzSample { angles, product: to_rows(&product), eq3, recovered, round_trip_error })
        })
        .collect::<Result<_, RotationError>>()?;
    Ok(ZxzCheck { random_samples, seed, eq3_max_error, eq1_max_error, samples })
}
// ANCHOR_END: zxz_check

impl fmt::Display for ZxzCheck {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut s = String::new();
        let _ = writeln!(s, "ZXZ: R_B^I(ψ, θ, φ) = Rz(ψ) Rx(θ) Rz(φ)");
        let _ = writeln!(s);
        let _ = writeln!(s, "Report eq. (3) against the product, entry by entry: max |eq.3 − product|");
        let _ =
            writeln!(s, "over {} random triples in [−180°, 180°)³ (seed {})", self.random_samples, self.seed);
        let _ = writeln!(s, "{:>8}{:>18}{:>18}{:>18}", "", "column 1", "column 2", "column 3");
        for (i, row) in self.eq3_max_error.iter().enumerate() {
            let _ = writeln!(
                s,
                "{:>8}{:>18}{:>18}{:>18}",
                format!("row {}", i + 1),
                fixed(row[0], 12),
                fixed(row[1], 12),
                fixed(row[2], 12)
            );
        }
        let worst = self.eq3_max_error.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
        let _ = writeln!(
            s,
            "verdict: {}",
            if worst < 1e-12 {
                "all nine entries of eq. (3) are correct"
            } else {
                "eq. (3) has wrong entries"
            }
        );
        let _ = writeln!(s);
        let _ =
            writeln!(s, "Report eq. (1a), (1b), (1c) (passive form at −angle) against Rz(ψ), Rx(θ), Rz(φ):");
        let _ = writeln!(
            s,
            "  max |difference| = {}, {}, {}",
            fixed(self.eq1_max_error[0], 12),
            fixed(self.eq1_max_error[1], 12),
            fixed(self.eq1_max_error[2], 12)
        );
        for sample in &self.samples {
            let _ = writeln!(s);
            let _ = writeln!(s, "(ψ, θ, φ) = {}", degs(&sample.angles));
            write_matrix(&mut s, "  ", &super::to_matrix(&sample.product), 6);
            let _ = writeln!(s, "  back to angles: {}", degs(&sample.recovered.angles));
            if let Some(l) = &sample.recovered.lock {
                let _ = writeln!(
                    s,
                    "  gimbal lock: only {} = {}° is in the matrix",
                    l.name,
                    fixed(deg(l.combination), 3)
                );
            }
            let _ = writeln!(
                s,
                "  orientation error of the round trip: {}°",
                fixed(deg(sample.round_trip_error), 9)
            );
        }
        f.write_str(&s)
    }
}

// ====================================================================================
// §1.2 / §1.3 Gimbal lock
// ====================================================================================

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GimbalCaseInput {
    pub sequence: String,
    /// (ψ, θ, φ) in degrees.
    pub angles_deg: Vec<f64>,
}

/// `examples/data/gimbal_lock.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GimbalProblem {
    pub case: Vec<GimbalCaseInput>,
    #[serde(skip)]
    cases: Vec<(EulerSequence, [f64; 3])>,
}

impl GimbalProblem {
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

    pub fn solve(&self) -> Result<GimbalReport, RotationError> {
        let cases = self.cases.iter().map(|(seq, a)| gimbal_case(*seq, *a)).collect::<Result<_, _>>()?;
        Ok(GimbalReport { cases })
    }

    pub fn cases(&self) -> &[(EulerSequence, [f64; 3])] {
        &self.cases
    }
}

/// Everything §1.2/§1.3 asks about one locked (or unlocked) attitude.
#[derive(Debug, Clone, Serialize)]
pub struct GimbalCase {
    pub sequence: String,
    pub angles: [f64; 3],
    pub matrix: Mat3<f64>,
    /// R_a(α + σγ) R_b(β): the collapsed form; max |difference| from the product.
    pub collapsed_error: Option<f64>,
    /// The report's own collapsed matrix (eq. 4, 5, or the two of §1.3), and max |difference|.
    pub report_form: Option<String>,
    pub report_error: Option<f64>,
    pub inverse: EulerAngles,
    pub round_trip_error: f64,
    /// Another (ψ, φ) with the same combination: the same matrix, max |difference|.
    pub other_angles: [f64; 3],
    pub other_error: f64,
    pub axis_angle: AxisAngle,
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

#[derive(Debug, Clone, Serialize)]
pub struct GimbalReport {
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
            write_matrix(&mut s, "  ", &super::to_matrix(&c.matrix), 6);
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

// ====================================================================================
// §1.4 Vector onto vector
// ====================================================================================

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VectorPairInput {
    pub v: Vec<f64>,
    pub w: Vec<f64>,
}

/// `examples/data/vector_to_vector.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VectorPairProblem {
    pub pair: Vec<VectorPairInput>,
    #[serde(skip)]
    pairs: Vec<(Vector3<f64>, Vector3<f64>)>,
}

impl VectorPairProblem {
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let mut p: VectorPairProblem = file.parse()?;
        if p.pair.is_empty() {
            return Err(file.error("pair", "expected at least one [[pair]] with unit vectors v and w"));
        }
        for (i, pair) in p.pair.iter().enumerate() {
            let mut two = Vec::new();
            for (name, a) in [("v", &pair.v), ("w", &pair.w)] {
                let field = format!("pair[{i}].{name}");
                let x = vector_field(&file, &field, a)?;
                super::require_unit(name, &x)
                    .map_err(|e| file.error(&field, format!("expected a unit vector: {e}")))?;
                two.push(x);
            }
            p.pairs.push((two[0], two[1]));
        }
        Ok(p)
    }

    pub fn solve(&self) -> Result<VectorPairReport, RotationError> {
        let pairs = self.pairs.iter().map(|(v, w)| vector_pair(v, w)).collect::<Result<_, _>>()?;
        Ok(VectorPairReport { pairs })
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct VectorPair {
    pub v: [f64; 3],
    pub w: [f64; 3],
    pub dot: f64,
    pub case: VectorPairCase,
    pub q: Quat<f64>,
    /// |R(q) v − w|
    pub residual: f64,
    pub angle: f64,
    /// The report's (cos θ/2, (v × w) sin θ/2), not normalised.
    pub report_q: Quat<f64>,
    pub report_norm: f64,
    /// Angle between w and the report's quaternion (normalised) applied to v; None if it is zero.
    pub report_miss: Option<f64>,
}

// ANCHOR: vector_pair
/// §1.4: the quaternion that turns v onto w, checked, next to the report's formula.
pub fn vector_pair(v: &Vector3<f64>, w: &Vector3<f64>) -> Result<VectorPair, RotationError> {
    let (q, case) = quaternion_between(v, w)?;
    let residual = (q.rotate(v) - w).norm();
    let report_q = report::vector_pair_quaternion(v, w);
    let report_norm = report_q.norm();
    // At w = −v the report's quaternion is zero in exact arithmetic; in floating point its scalar
    // is cos(π/2) ≈ 6e-17, which normalises to the identity. Count that as the zero it is.
    let report_miss = (report_norm > 1e-12)
        .then(|| Quat::new_normalised(report_q.w, report_q.x, report_q.y, report_q.z).ok())
        .flatten()
        .map(|r| r.rotate(v).angle(w));
    Ok(VectorPair {
        v: [v.x, v.y, v.z],
        w: [w.x, w.y, w.z],
        dot: v.dot(w),
        case,
        q,
        residual,
        angle: q.angle(),
        report_q,
        report_norm,
        report_miss,
    })
}
// ANCHOR_END: vector_pair

#[derive(Debug, Clone, Serialize)]
pub struct VectorPairReport {
    pub pairs: Vec<VectorPair>,
}

impl fmt::Display for VectorPairReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut s = String::new();
        for (k, p) in self.pairs.iter().enumerate() {
            if k > 0 {
                let _ = writeln!(s);
            }
            let _ = writeln!(s, "v = {}  w = {}  v·w = {}", vec3(&p.v, 3), vec3(&p.w, 3), fixed(p.dot, 6));
            let case = match p.case {
                VectorPairCase::General => "general",
                VectorPairCase::Parallel => "parallel: the identity",
                VectorPairCase::Antiparallel => "antiparallel: v × w = 0, a half turn about an axis ⟂ v",
            };
            let _ = writeln!(s, "  case: {case}");
            let _ = writeln!(s, "  q = {}  (angle {}°)", quat(&p.q, 6), fixed(deg(p.angle), 3));
            let _ = writeln!(s, "  check |R(q) v − w| = {}", fixed(p.residual, 12));
            let miss = match p.report_miss {
                Some(a) => format!("; normalised, R v misses w by {}°", fixed(deg(a), 3)),
                None => ": the zero quaternion, which has no normalised form and is no rotation".to_string(),
            };
            let _ = writeln!(s, "  report's formula: {}", quat(&p.report_q, 6));
            let _ = writeln!(s, "    |q| = {}{miss}", fixed(p.report_norm, 6));
        }
        f.write_str(&s)
    }
}

// ====================================================================================
// §1.5 Half turns from matrices, composed
// ====================================================================================

/// `examples/data/quaternion_compose.toml`: two rotation matrices, rows listed top to bottom.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComposeProblem {
    pub q1_matrix: Vec<Vec<f64>>,
    pub q2_matrix: Vec<Vec<f64>>,
    #[serde(skip)]
    matrices: Vec<Matrix3<f64>>,
}

impl ComposeProblem {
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
            super::require_rotation(&m)
                .map_err(|e| file.error(name, format!("expected a rotation matrix: {e}")))?;
            p.matrices.push(m);
        }
        Ok(p)
    }

    pub fn solve(&self) -> Result<ComposeReport, RotationError> {
        compose(&self.matrices[0], &self.matrices[1])
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct FromMatrix {
    pub matrix: Mat3<f64>,
    pub trace: f64,
    /// |w|, |x|, |y|, |z| from the diagonal (the report's eq. 6).
    pub magnitudes: [f64; 4],
    /// The textbook w = √(1 + tr)/2 route: None when w = 0 and (R32 − R23)/(4w) divides by zero.
    pub trace_route: Option<Quat<f64>>,
    pub q: Quat<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct ComposeReport {
    pub q1: FromMatrix,
    pub q2: FromMatrix,
    pub product: Quat<f64>,
    pub axis_angle: AxisAngle,
    /// max |R(q1 ⊗ q2) − R1 R2|
    pub matrix_check: f64,
    pub reversed: Quat<f64>,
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
            write_matrix(&mut s, "  ", &super::to_matrix(&fm.matrix), 3);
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

// ====================================================================================
// §1.6 Operation counts
// ====================================================================================

#[derive(Debug, Clone, Serialize)]
pub struct OpCountRow {
    pub operation: String,
    pub measured: OpCount,
    /// What the report claims, where it gives a count: (multiplications, additions).
    pub report: Option<(u64, u64)>,
}

#[derive(Debug, Clone, Serialize)]
pub struct OpCountTable {
    pub rows: Vec<OpCountRow>,
}

// ANCHOR: op_counts
/// §1.6: each operation run once on [`Counted`] numbers; the counts are what the code did.
pub fn op_counts() -> OpCountTable {
    let c = |v: f64| Counted(v);
    let m: Mat3<Counted> =
        [[c(0.36), c(0.48), c(-0.8)], [c(-0.8), c(0.6), c(0.0)], [c(0.48), c(0.64), c(0.6)]];
    let q = Quat { w: c(0.5), x: c(0.5), y: c(-0.5), z: c(0.5) };
    let v = [c(1.0), c(2.0), c(3.0)];
    let row = |operation: &str, measured: OpCount, report: Option<(u64, u64)>| OpCountRow {
        operation: operation.to_string(),
        measured,
        report,
    };
    OpCountTable {
        rows: vec![
            row("compose two matrices  A B", count_ops(|| kernels::mat_mul(&m, &m)).1, Some((27, 18))),
            row("compose two quaternions  p ⊗ q", count_ops(|| kernels::hamilton(&q, &q)).1, Some((16, 12))),
            row("rotate v by a matrix  R v", count_ops(|| kernels::mat_vec(&m, &v)).1, Some((9, 6))),
            row(
                "rotate v: q v q*, two full products",
                count_ops(|| kernels::rotate_sandwich(&q, &v)).1,
                Some((39, 21)),
            ),
            row(
                "rotate v: q v q*, zeros skipped",
                count_ops(|| kernels::rotate_sandwich_sparse(&q, &v)).1,
                None,
            ),
            row("rotate v: v + w t + u × t", count_ops(|| kernels::rotate_two_cross(&q, &v)).1, None),
            row("normalise  q / |q|", count_ops(|| kernels::normalise(&q)).1, None),
            row("quaternion → matrix", count_ops(|| kernels::quat_to_matrix(&q)).1, None),
        ],
    }
}
// ANCHOR_END: op_counts

impl fmt::Display for OpCountTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{:<37}{:>5}{:>5}{:>5}{:>5}{:>6}   report",
            "operation (measured)", "mul", "add", "neg", "div", "sqrt"
        )?;
        for r in &self.rows {
            let m = &r.measured;
            let claim = match r.report {
                Some((mu, ad)) => format!("{mu}M + {ad}A"),
                None => "—".to_string(),
            };
            writeln!(
                f,
                "{:<37}{:>5}{:>5}{:>5}{:>5}{:>6}   {claim}",
                r.operation, m.multiplications, m.additions, m.negations, m.divisions, m.square_roots
            )?;
        }
        writeln!(f)?;
        writeln!(f, "add counts subtractions too; neg counts sign flips (nearly free in hardware).")
    }
}

// ====================================================================================
// §2.1.1 / §2.1.2 ZYX and W(φ, θ)
// ====================================================================================

/// Attitudes, body rate and pitch sweep, checked and in radians.
type ParsedRates = (Vec<[f64; 3]>, Vector3<f64>, Vec<f64>);

/// `examples/data/euler_rates.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EulerRatesProblem {
    /// (φ, θ, ψ) in degrees: roll, pitch, yaw, the model's order.
    pub attitudes_deg: Vec<Vec<f64>>,
    /// The body rate ω_B [rad/s] turned into Euler-angle rates at every pitch of the sweep.
    pub body_rate: Vec<f64>,
    /// Pitch angles [deg] of the sweep toward θ = 90°.
    pub pitch_sweep_deg: Vec<f64>,
    #[serde(skip)]
    parsed: Option<ParsedRates>,
}

impl EulerRatesProblem {
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let mut p: EulerRatesProblem = file.parse()?;
        let mut attitudes = Vec::new();
        for (i, a) in p.attitudes_deg.iter().enumerate() {
            attitudes.push(angles_field(&file, &format!("attitudes_deg[{i}]"), a)?);
        }
        let body = vector_field(&file, "body_rate", &p.body_rate)?;
        let mut sweep = Vec::new();
        for &t in &p.pitch_sweep_deg {
            sweep.push(rad(require_finite(&file, "pitch_sweep_deg", t)?));
        }
        p.parsed = Some((attitudes, body, sweep));
        Ok(p)
    }

    pub fn solve(&self) -> Result<EulerRatesReport, RotationError> {
        let (attitudes, body, sweep) = self.parsed.as_ref().expect("load() parses");
        euler_rates(attitudes, body, sweep)
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct RatesAtAttitude {
    /// (φ, θ, ψ)
    pub attitude: [f64; 3],
    pub matrix: Mat3<f64>,
    /// max |report §2.1.1 construction − Rz Ry Rx| and |report §1.3 closed form − Rz Ry Rx|
    pub report_construction_error: f64,
    pub report_closed_form_error: f64,
    pub w: Mat3<f64>,
    pub report_w_error: f64,
    pub det_w: f64,
    pub w_inverse: Option<Mat3<f64>>,
    /// max |W W⁻¹ − I|
    pub inverse_check: Option<f64>,
    /// ω_B = W Θ̇ against a finite difference of R: max |ω × from Rᵀ Ṙ − W Θ̇|
    pub kinematics_check: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct RateSweepPoint {
    pub theta: f64,
    /// (φ̇, θ̇, ψ̇) for the body rate, or None at the singularity.
    pub euler_rates: Option<[f64; 3]>,
}

#[derive(Debug, Clone, Serialize)]
pub struct EulerRatesReport {
    pub attitudes: Vec<RatesAtAttitude>,
    pub body_rate: [f64; 3],
    pub sweep: Vec<RateSweepPoint>,
}

/// The body rate of a moving attitude, from the matrices alone: ω× = Rᵀ Ṙ by central differences.
fn body_rate_by_differences(attitude: [f64; 3], rates: [f64; 3]) -> Result<Vector3<f64>, RotationError> {
    let h = 1e-6;
    let at = |s: f64| {
        zyx_matrix(attitude[0] + s * rates[0], attitude[1] + s * rates[1], attitude[2] + s * rates[2])
    };
    let r = at(0.0)?;
    let r_dot = (at(h)? - at(-h)?) / (2.0 * h);
    let omega = r.transpose() * r_dot;
    Ok(Vector3::new(
        0.5 * (omega[(2, 1)] - omega[(1, 2)]),
        0.5 * (omega[(0, 2)] - omega[(2, 0)]),
        0.5 * (omega[(1, 0)] - omega[(0, 1)]),
    ))
}

// ANCHOR: euler_rates
/// §2.1.1/§2.1.2: the ZYX matrix, W(φ, θ) and its inverse at each attitude, each checked, and the
/// Euler-angle rates a fixed body rate needs as the pitch nears 90°.
pub fn euler_rates(
    attitudes: &[[f64; 3]],
    body_rate: &Vector3<f64>,
    sweep: &[f64],
) -> Result<EulerRatesReport, RotationError> {
    let attitudes = attitudes
        .iter()
        .map(|&[phi, theta, psi]| {
            let m = zyx_matrix(phi, theta, psi)?;
            let w = euler_rate_matrix(phi, theta)?;
            let w_inverse = euler_rate_matrix_inverse(phi, theta).ok();
            let rates = [0.3, -0.2, 0.5];
            let by_w = w * Vector3::from(rates);
            let kinematics_check = (body_rate_by_differences([phi, theta, psi], rates)? - by_w).abs().max();
            Ok(RatesAtAttitude {
                attitude: [phi, theta, psi],
                matrix: to_rows(&m),
                report_construction_error: max_abs_diff(&report::zyx_2_1_1(phi, theta, psi), &m),
                report_closed_form_error: max_abs_diff(&report::zyx(psi, theta, phi), &m),
                w: to_rows(&w),
                report_w_error: max_abs_diff(&report::w(phi, theta), &w),
                det_w: w.determinant(),
                inverse_check: w_inverse.map(|wi| max_abs_diff(&(w * wi), &Matrix3::identity())),
                w_inverse: w_inverse.map(|wi| to_rows(&wi)),
                kinematics_check,
            })
        })
        .collect::<Result<_, RotationError>>()?;
    let sweep = sweep
        .iter()
        .map(|&theta| {
            let euler_rates = euler_rate_matrix_inverse(0.0, theta).ok().map(|wi| {
                let r = wi * body_rate;
                [r.x, r.y, r.z]
            });
            RateSweepPoint { theta, euler_rates }
        })
        .collect();
    Ok(EulerRatesReport { attitudes, body_rate: [body_rate.x, body_rate.y, body_rate.z], sweep })
}
// ANCHOR_END: euler_rates

impl fmt::Display for EulerRatesReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut s = String::new();
        for (k, a) in self.attitudes.iter().enumerate() {
            if k > 0 {
                let _ = writeln!(s);
            }
            let _ = writeln!(s, "(φ, θ, ψ) = {}", degs(&a.attitude));
            let _ = writeln!(s, "  R_B^I = Rz(ψ) Ry(θ) Rx(φ)");
            write_matrix(&mut s, "    ", &super::to_matrix(&a.matrix), 6);
            let _ = writeln!(
                s,
                "  report §2.1.1 construction: max |difference| {}",
                fixed(a.report_construction_error, 12)
            );
            let _ = writeln!(
                s,
                "  report §1.3 closed form:    max |difference| {}",
                fixed(a.report_closed_form_error, 12)
            );
            let _ = writeln!(s, "  W(φ, θ), ω_B = W (φ̇, θ̇, ψ̇)");
            write_matrix(&mut s, "    ", &super::to_matrix(&a.w), 6);
            let _ = writeln!(s, "  report §2.1.2 W: max |difference| {}", fixed(a.report_w_error, 12));
            let _ = writeln!(
                s,
                "  ω_B from Rᵀ Ṙ (differences) against W Θ̇: max |difference| {}",
                fixed(a.kinematics_check, 6)
            );
            let _ = writeln!(s, "  det W = {} (= cos θ)", fixed(a.det_w, 6));
            match (&a.w_inverse, a.inverse_check) {
                (Some(wi), Some(e)) => {
                    let _ = writeln!(s, "  W⁻¹");
                    write_matrix(&mut s, "    ", &super::to_matrix(wi), 6);
                    let _ = writeln!(s, "  max |W W⁻¹ − I| = {}", fixed(e, 12));
                }
                _ => {
                    let _ = writeln!(s, "  W⁻¹: none, W is singular (cos θ = 0)");
                }
            }
        }
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "Euler-angle rates for ω_B = {} rad/s at φ = 0, as θ nears 90°",
            vec3(&self.body_rate, 3)
        );
        let _ = writeln!(s, "{:>10}{:>14}{:>14}{:>14}", "θ [°]", "φ̇ [rad/s]", "θ̇ [rad/s]", "ψ̇ [rad/s]");
        for p in &self.sweep {
            match &p.euler_rates {
                Some(r) => {
                    let _ = writeln!(
                        s,
                        "{:>10}{:>14}{:>14}{:>14}",
                        fixed(deg(p.theta), 3),
                        fixed(r[0], 6),
                        fixed(r[1], 6),
                        fixed(r[2], 6)
                    );
                }
                None => {
                    let _ = writeln!(s, "{:>10}   singular: W⁻¹ does not exist", fixed(deg(p.theta), 3));
                }
            }
        }
        f.write_str(&s)
    }
}

// ====================================================================================
// §2.2.1 Euler angles → quaternion
// ====================================================================================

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

    pub fn sweep(&self) -> Vec<f64> {
        let [from, to, step] = [self.sweep_deg[0], self.sweep_deg[1], self.sweep_deg[2]];
        let n = ((to - from) / step + 1e-9).floor() as usize;
        (0..=n).map(|i| rad(from + i as f64 * step)).collect()
    }

    pub fn solve(&self) -> Result<EulerQuaternionReport, RotationError> {
        let attitudes = self.attitudes.iter().map(|&a| euler_quaternion(a)).collect::<Result<_, _>>()?;
        let sweeps = summed_error_sweeps(&self.sweep())?;
        Ok(EulerQuaternionReport { attitudes, sweeps })
    }
}

pub use super::quaternion::zyx_quaternion;

#[derive(Debug, Clone, Serialize)]
pub struct EulerQuaternion {
    pub attitude: [f64; 3],
    pub q: Quat<f64>,
    /// Angle between R(q) and Rz Ry Rx.
    pub matrix_check: f64,
    pub summed: Quat<f64>,
    /// Angle between the summed quaternion's rotation and the true one.
    pub summed_error: f64,
    /// The product in the wrong order, q_φ ⊗ q_θ ⊗ q_ψ, and its error.
    pub wrong_order_error: f64,
}

pub fn euler_quaternion(attitude: [f64; 3]) -> Result<EulerQuaternion, RotationError> {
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
    pub label: String,
    /// (a, error), both in radians.
    pub points: Vec<(f64, f64)>,
    pub max_error: f64,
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

#[derive(Debug, Clone, Serialize)]
pub struct EulerQuaternionReport {
    pub attitudes: Vec<EulerQuaternion>,
    #[serde(skip)]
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
