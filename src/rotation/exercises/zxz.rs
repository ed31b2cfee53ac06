//! §1.1 The ZXZ matrix.

#![allow(unused_imports)]
use std::fmt::{self, Write as _};
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::*;
/// `examples/data/zxz_matrix.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZxzProblem {
    /// (ψ, θ, φ) in degrees, shown one by one.
    pub samples_deg: Vec<Vec<f64>>,
    /// How many random angle triples the entry-by-entry check uses.
    pub random_samples: usize,
    /// Seed of the random angle triples.
    pub seed: u64,
    #[serde(skip)]
    samples: Vec<[f64; 3]>,
}

impl ZxzProblem {
    /// Reads and checks a problem file; `Err` names the file and line of the first bad value.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let mut p: ZxzProblem = file.parse()?;
        for (i, a) in p.samples_deg.iter().enumerate() {
            p.samples.push(angles_field(&file, &format!("samples_deg[{i}]"), a)?);
        }
        crate::data::count(&file, "random_samples", p.random_samples, 1..=1_000_000, "random samples")?;
        Ok(p)
    }

    /// The §1.1 check on the file's samples and random triples.
    pub fn solve(&self) -> Result<ZxzCheck, RotationError> {
        zxz_check(&self.samples, self.random_samples, self.seed)
    }
}

/// One angle triple: the product, and the inverse back to angles.
#[derive(Debug, Clone, Serialize)]
pub struct ZxzSample {
    /// (ψ, θ, φ) in radians.
    pub angles: [f64; 3],
    /// Rz(ψ) Rx(θ) Rz(φ), row-major.
    pub product: Mat3<f64>,
    /// The report's eq. (3) at the same angles.
    pub eq3: Mat3<f64>,
    /// The ZXZ angles recovered from the product.
    pub recovered: EulerAngles,
    /// Angle of R(recovered)ᵀ R(angles): 0 if the inverse found the same orientation.
    pub round_trip_error: f64,
}

/// §1.1's answer.
#[derive(Debug, Clone, Serialize)]
pub struct ZxzCheck {
    /// How many random triples were checked.
    pub random_samples: usize,
    /// Their seed.
    pub seed: u64,
    /// max over the random triples of |eq.(3)_ij − (Rz Rx Rz)_ij|, per entry.
    pub eq3_max_error: Mat3<f64>,
    /// max |eq.(1a) − Rz(ψ)|, |eq.(1b) − Rx(θ)|, |eq.(1c) − Rz(φ)| over the same triples.
    pub eq1_max_error: [f64; 3],
    /// One entry per sample of the file.
    pub samples: Vec<ZxzSample>,
}

// ANCHOR: zxz_check
// ANCHOR: zxz_check_signature
/// §1.1: the report's eq. (1) and eq. (3) against the product Rz(ψ) Rx(θ) Rz(φ).
pub fn zxz_check(samples: &[[f64; 3]], random_samples: usize, seed: u64) -> Result<ZxzCheck, RotationError> {
    // ANCHOR_END: zxz_check_signature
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
            write_matrix(&mut s, "  ", &crate::rotation::to_matrix(&sample.product), 6);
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
