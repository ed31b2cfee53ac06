//! §1.4 Vector onto vector.

#![allow(unused_imports)]
use std::fmt::{self, Write as _};
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::*;
/// One pair as the data file gives it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VectorPairInput {
    /// v, a unit vector.
    pub v: Vec<f64>,
    /// w, a unit vector.
    pub w: Vec<f64>,
}

/// `examples/data/vector_to_vector.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VectorPairProblem {
    /// The pairs, one per `[[pair]]` table.
    pub pair: Vec<VectorPairInput>,
    #[serde(skip)]
    pairs: Vec<(Vector3<f64>, Vector3<f64>)>,
}

impl VectorPairProblem {
    /// Reads and checks a problem file; `Err` names the file and line of the first bad value.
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
                crate::rotation::require_unit(name, &x)
                    .map_err(|e| file.error(&field, format!("expected a unit vector: {e}")))?;
                two.push(x);
            }
            p.pairs.push((two[0], two[1]));
        }
        Ok(p)
    }

    /// Every pair's answer.
    pub fn solve(&self) -> Result<VectorPairReport, RotationError> {
        let pairs = self.pairs.iter().map(|(v, w)| vector_pair(v, w)).collect::<Result<_, _>>()?;
        Ok(VectorPairReport { pairs })
    }
}

/// §1.4 for one pair.
#[derive(Debug, Clone, Serialize)]
pub struct VectorPair {
    /// v.
    pub v: [f64; 3],
    /// w.
    pub w: [f64; 3],
    /// v · w.
    pub dot: f64,
    /// Parallel, antiparallel or general.
    pub case: VectorPairCase,
    /// The shortest-arc unit quaternion turning v onto w.
    pub q: Quat<f64>,
    /// |R(q) v − w|
    pub residual: f64,
    /// Its rotation angle in radians.
    pub angle: f64,
    /// The report's (cos θ/2, (v × w) sin θ/2), not normalised.
    pub report_q: Quat<f64>,
    /// ‖report_q‖.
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

/// §1.4's answer.
#[derive(Debug, Clone, Serialize)]
pub struct VectorPairReport {
    /// One entry per pair of the file.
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
