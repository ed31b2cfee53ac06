//! §1.6 Operation counts.

#![allow(unused_imports)]
use std::fmt::{self, Write as _};
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::*;
/// One operation of §1.6's table.
#[derive(Debug, Clone, Serialize)]
pub struct OpCountRow {
    /// What the operation is, as the table shows it.
    pub operation: String,
    /// The operations the code ran.
    pub measured: OpCount,
    /// What the report claims, where it gives a count: (multiplications, additions).
    pub report: Option<(u64, u64)>,
}

/// §1.6's answer: one row per operation.
#[derive(Debug, Clone, Serialize)]
pub struct OpCountTable {
    /// The rows, in the report's order.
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
