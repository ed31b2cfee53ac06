//! Exercise 7.1, motion-capture calibration: from pairs of map and motion-capture positions,
//! the per-axis offset and scale of the report's Table 1 (mocap = offset + scale · map on each
//! axis), and the full affine fit (mocap = A · map + t, A = rotation · stretch) that a cage turned
//! against the map needs; then the 3D maze's A* route in motion-capture coordinates.
//! Input: `examples/data/mocap_calibration.toml`.

use std::fmt;
use std::path::Path;

use nalgebra::{DVector, Matrix3};
use serde::{Deserialize, Serialize};

use super::log::LogTable;
use super::stats::{FitError, LeastSquares, least_squares};
use crate::data::{DataError, DataFile, check_names, count, require_finite};
use crate::fixed::fixed;
use crate::rng::SplitMix;
use crate::search::maze::corners;
use crate::search::{Grid, Planner, endpoints, run_planner};

/// The columns a calibration sample holds, in the order a row gives them.
pub const COLUMNS: [&str; 6] = ["map_x", "map_y", "map_z", "mocap_x", "mocap_y", "mocap_z"];

/// A per-axis calibration or the transform a synthetic sample was made with.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AxisCalibration {
    /// [m] added on each axis.
    pub offset: [f64; 3],
    /// [m per map unit] on each axis.
    pub scale: [f64; 3],
    /// [deg] the cage is turned about z against the map (0 for the report's model).
    #[serde(default)]
    pub yaw: f64,
}

impl AxisCalibration {
    /// The motion-capture position of map point `m`: R_z(yaw) (scale ⊙ m) + offset.
    pub fn apply(&self, m: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.yaw.to_radians().sin_cos();
        let v = [self.scale[0] * m[0], self.scale[1] * m[1], self.scale[2] * m[2]];
        [c * v[0] - s * v[1] + self.offset[0], s * v[0] + c * v[1] + self.offset[1], v[2] + self.offset[2]]
    }
}

/// `[synthetic]`: how the bundled samples' rows were made.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SyntheticPairs {
    /// Seed of [`SplitMix`].
    pub seed: u64,
    /// Pairs per sample.
    pub points: usize,
    /// Standard deviation [m] of the Gaussian noise on each motion-capture coordinate.
    pub noise: f64,
    /// The largest map coordinate on each axis (points are whole cells from 0).
    pub map_size: [u32; 3],
}

/// One `[[sample]]`: pairs of map and motion-capture positions.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationSample {
    /// The sample's name.
    pub name: String,
    /// The transform a synthetic sample was made with (absent for measured pairs).
    pub made_with: Option<AxisCalibration>,
    /// The pairs, columns [`COLUMNS`].
    pub log: LogTable,
}

/// `[route]`: the maze whose A* route is flown, and the report's changes to it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RouteSpec {
    /// The maze file in examples/data/.
    pub maze: String,
    /// [m] added to every z (the report's 20 cm hover height).
    pub hover: f64,
    /// [m] below the last point, for the landing point the report appends.
    pub landing: f64,
}

/// `examples/data/mocap_calibration.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MocapProblem {
    /// How the rows were made (absent for measured pairs).
    pub synthetic: Option<SyntheticPairs>,
    /// The samples; the route uses the first one's per-axis calibration.
    pub sample: Vec<CalibrationSample>,
    /// The route flown with the calibration.
    pub route: RouteSpec,
}

/// The pairs of one sample: map and motion-capture positions.
pub type Pairs = Vec<([f64; 3], [f64; 3])>;

impl MocapProblem {
    /// The bundled `examples/data/mocap_calibration.toml`.
    pub fn bundled() -> Result<(Self, Vec<Pairs>, Grid), DataError> {
        Self::load(crate::data::bundled_data("mocap_calibration.toml"))
    }

    /// Reads and checks a calibration file and the maze it names.
    pub fn load(path: impl AsRef<Path>) -> Result<(Self, Vec<Pairs>, Grid), DataError> {
        let file = DataFile::read(path.as_ref())?;
        let problem: Self = file.parse()?;
        if problem.sample.is_empty() {
            return Err(file.error("sample", "expected at least one [[sample]]"));
        }
        check_names(&file, "sample", problem.sample.iter().map(|s| s.name.as_str()))?;
        if let Some(s) = &problem.synthetic {
            count(&file, "synthetic.points", s.points, 1..=super::log::MAX_ROWS, "points")?;
            for n in s.map_size {
                count(&file, "synthetic.map_size", n, 1..=1000, "cells")?;
            }
        }
        let mut pairs = Vec::new();
        for (i, s) in problem.sample.iter().enumerate() {
            // The full fit has four coefficients per axis: five pairs leave a residual.
            let cols = s.log.columns(&file, &format!("sample[{i}].log"), &COLUMNS, 5)?;
            let sample: Pairs = (0..cols[0].len())
                .map(|r| ([cols[0][r], cols[1][r], cols[2][r]], [cols[3][r], cols[4][r], cols[5][r]]))
                .collect();
            // Issue 30, class 5: map points all in one plane reached the fit, whose error named no
            // file; the fit's own test of its design matrix [1, map] is made here, at the rows.
            let design =
                nalgebra::DMatrix::from_fn(
                    sample.len(),
                    4,
                    |r, j| if j == 0 { 1.0 } else { sample[r].0[j - 1] },
                );
            let sv = design.singular_values();
            if !(sv.min() > 1e-12 * sv.max()) {
                return Err(file.error(
                    &format!("sample[{i}].log.rows"),
                    "expected map points that do not all lie in one plane: the full fit (an offset and a 3 × 3 \
                     matrix) cannot tell its coefficients apart from points in a plane, on a line or at one place; \
                     add points off it",
                ));
            }
            pairs.push(sample);
        }
        for (field, v) in [("route.hover", problem.route.hover), ("route.landing", problem.route.landing)] {
            require_finite(&file, field, v)?;
            if !(0.0..=10.0).contains(&v) {
                return Err(file.error(field, format!("expected from 0 to 10 m, found {v}")));
            }
        }
        // Issue 30, class 6: the maze was read from examples/data/ whatever folder this file is in,
        // so a maze edited beside a copied file was silently ignored. It is named relative to this
        // file, as every other file a data file names.
        let name = &problem.route.maze;
        if name.trim().is_empty() {
            return Err(
                file.error("route.maze", "expected the maze file's name (relative to this file), found \"\"")
            );
        }
        let folder = path.as_ref().parent().unwrap_or(Path::new("."));
        let grid = Grid::load(folder.join(name)).map_err(|e| file.error("route.maze", e.to_string()))?;
        Ok((problem, pairs, grid))
    }
}

fn gaussian(rng: &mut SplitMix) -> f64 {
    let u1 = 1.0 - rng.uniform(0.0, 1.0);
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * rng.uniform(0.0, 1.0)).cos()
}

/// Synthetic pairs: whole map cells drawn uniformly, moved by `truth`, with Gaussian noise;
/// sample `index` draws from its own stream (seed + index), rounded to the millimetre.
pub fn synthetic_pairs(spec: &SyntheticPairs, truth: &AxisCalibration, index: u64) -> Pairs {
    let mut rng = SplitMix(spec.seed.wrapping_add(index));
    (0..spec.points)
        .map(|_| {
            let m = spec.map_size.map(|n| (rng.uniform(0.0, n as f64 + 1.0).floor()).min(n as f64));
            let w = truth.apply(m).map(|v| ((v + spec.noise * gaussian(&mut rng)) * 1000.0).round() / 1000.0);
            (m, w)
        })
        .collect()
}

/// One axis of the per-axis fit: mocap = offset + scale · map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisFit {
    /// "x", "y" or "z".
    pub axis: String,
    /// The fit, coefficients [offset, scale].
    pub fit: LeastSquares,
}

/// The affine fit mocap = A map + t, with A split into rotation · stretch (polar decomposition).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AffineFit {
    /// A, row-major.
    pub matrix: [[f64; 3]; 3],
    /// t [m].
    pub translation: [f64; 3],
    /// The rotation R of A = R S, row-major.
    pub rotation: [[f64; 3]; 3],
    /// Angle of R [deg].
    pub rotation_angle: f64,
    /// Heading of R's x axis, atan2(R₂₁, R₁₁) [deg].
    pub yaw: f64,
    /// The diagonal of the stretch S (the scale along each map axis).
    pub stretch: [f64; 3],
    /// Root-mean-square distance between fitted and measured positions [m].
    pub rms_residual: f64,
}

/// What one sample gives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleCalibration {
    /// The sample's name.
    pub name: String,
    /// Pairs used.
    pub points: usize,
    /// The transform a synthetic sample was made with.
    pub made_with: Option<AxisCalibration>,
    /// x, y and z: Table 1's offsets and scales.
    pub per_axis: Vec<AxisFit>,
    /// RMS distance [m] the per-axis fit leaves.
    pub per_axis_rms: f64,
    /// The full fit.
    pub affine: AffineFit,
    /// Whether the per-axis model is not enough: its rms over [`ROTATION_NEEDED_RATIO`] × the full fit's.
    pub rotation_needed: bool,
}

/// The per-axis model suffices while its residual stays within this factor of the full fit's
/// (both then sit at the noise; a turned cage puts a misfit far above it).
pub const ROTATION_NEEDED_RATIO: f64 = 1.5;

/// One waypoint of the route: the maze cell and where the aircraft is sent in the cage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Waypoint {
    /// The maze cell (the landing point repeats the last).
    pub cell: [usize; 3],
    /// Motion-capture position [m].
    pub position: [f64; 3],
}

/// Exercise 7.1's answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MocapStudy {
    /// Every sample's calibration.
    pub samples: Vec<SampleCalibration>,
    /// The A* route's corners in motion-capture coordinates, hover height added, then the landing point.
    pub route: Vec<Waypoint>,
    /// The data.
    pub problem: MocapProblem,
}

/// The rotation and the stretch of a linear map, A = R S.
///
/// **Task** `polar_decomposition` (`scripts/task.sh start polar_decomposition`). `a` is the 3 × 3
/// matrix of the full calibration fit (motion-capture metres per map unit). Return `(r, s)`
/// with `r · s = a`: `r` a rotation (orthonormal, det r = +1, never a reflection) and `s`
/// symmetric, the stretch along the map's axes. From the SVD a = U Σ Vᵀ: r = U Vᵀ and
/// s = V Σ Vᵀ, except that when det(U Vᵀ) = −1 (a map that mirrors) the last column of U and
/// the last singular value change sign, so that r stays a rotation (and s has one negative
/// eigenvalue); r · s is still `a`. A singular `a` (a flat calibration) still gives a rotation.
/// Checked by `tests/tasks/hardware.rs` and the calibration answer, whose turned cage is found
/// through it.
pub fn polar_decomposition(a: &Matrix3<f64>) -> (Matrix3<f64>, Matrix3<f64>) {
    let svd = a.svd(true, true);
    let (u, v_t) = (svd.u.expect("computed"), svd.v_t.expect("computed"));
    let mut d = Matrix3::identity();
    if (u * v_t).determinant() < 0.0 {
        d[(2, 2)] = -1.0;
    }
    let r = u * d * v_t;
    let s = v_t.transpose() * d * Matrix3::from_diagonal(&svd.singular_values) * v_t;
    (r, s)
}

/// The full calibration of one sample: mocap = A map + t by least squares, A split as R S.
///
/// **Task** `affine_calibration` (`scripts/task.sh start affine_calibration`). Each pair of
/// `pairs` is (map, mocap): where a point is on the maze map [map units] and where the motion
/// capture saw it [m]. Fit mocap ≈ A map + t one mocap axis k at a time: the design matrix has a
/// row [1, map_x, map_y, map_z] per pair, y holds the pairs' mocap coordinate k, and
/// [`least_squares`] gives (t_k, A_k0, A_k1, A_k2), so that row k of A holds axis k's three
/// slopes. Return an [`AffineFit`]: `matrix` A and `translation` t; `rotation` R and `stretch`
/// (the diagonal of S) from [`polar_decomposition`] of A; `rotation_angle`, the angle of R,
/// acos((tr R − 1) / 2) in degrees (the cosine held to [−1, 1] against rounding); `yaw`, the
/// heading of R's x axis, atan2(R₁₀, R₀₀) in degrees (0-based indices, row first); and
/// `rms_residual` [m], √(Σ r² / n) with the sum over the residuals r of all three axes' fits and
/// n the number of pairs (the root-mean-square distance between fitted and measured points).
/// Errors: the first `FitError` of `least_squares`, as it is (too few pairs, or map points that
/// cannot separate the coefficients, such as all in one plane). Checked by
/// `tests/tasks/hardware.rs` and each sample's "full fit" in the calibration answer, whose
/// "rotation needed" verdict compares your rms with the per-axis fit's.
pub fn affine_fit(pairs: &Pairs) -> Result<AffineFit, FitError> {
    let n = pairs.len();
    let design = nalgebra::DMatrix::from_fn(n, 4, |i, j| if j == 0 { 1.0 } else { pairs[i].0[j - 1] });
    let mut a = Matrix3::zeros();
    let mut t = [0.0; 3];
    let mut ss = 0.0;
    for axis in 0..3 {
        let y = DVector::from_iterator(n, pairs.iter().map(|p| p.1[axis]));
        let fit = least_squares(&design, &y)?;
        t[axis] = fit.coefficients[0];
        for j in 0..3 {
            a[(axis, j)] = fit.coefficients[j + 1];
        }
        ss += fit.residuals.iter().map(|r| r * r).sum::<f64>();
    }
    let (r, s) = polar_decomposition(&a);
    let rows = |m: &Matrix3<f64>| [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]]);
    let cos = ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
    Ok(AffineFit {
        matrix: rows(&a),
        translation: t,
        rotation: rows(&r),
        rotation_angle: cos.acos().to_degrees(),
        yaw: r[(1, 0)].atan2(r[(0, 0)]).to_degrees(),
        stretch: [s[(0, 0)], s[(1, 1)], s[(2, 2)]],
        rms_residual: (ss / n as f64).sqrt(),
    })
}

/// The per-axis calibration a sample gives.
pub fn per_axis(sample: &SampleCalibration) -> AxisCalibration {
    let c = |k: usize| [0, 1, 2].map(|a| sample.per_axis[a].fit.coefficients[k]);
    AxisCalibration { offset: c(0), scale: c(1), yaw: 0.0 }
}

// ANCHOR: mocap_calibration
/// Exercise 7.1: the per-axis and the full fit of every sample, and the route through the maze
/// in motion-capture coordinates with the first sample's per-axis calibration.
pub fn mocap_calibration(problem: &MocapProblem, pairs: &[Pairs], grid: &Grid) -> Result<MocapStudy, String> {
    let mut samples = Vec::new();
    for (spec, pairs) in problem.sample.iter().zip(pairs) {
        let n = pairs.len();
        let mut fits = Vec::new();
        let mut ss = 0.0;
        for (axis, name) in ["x", "y", "z"].iter().enumerate() {
            let design = nalgebra::DMatrix::from_fn(n, 2, |i, j| if j == 0 { 1.0 } else { pairs[i].0[axis] });
            let y = DVector::from_iterator(n, pairs.iter().map(|p| p.1[axis]));
            let fit = least_squares(&design, &y)
                .map_err(|e| format!("sample '{}', {name} axis: {e}", spec.name))?;
            ss += fit.residuals.iter().map(|r| r * r).sum::<f64>();
            fits.push(AxisFit { axis: name.to_string(), fit });
        }
        let affine = affine_fit(pairs).map_err(|e| format!("sample '{}', full fit: {e}", spec.name))?;
        let per_axis_rms = (ss / n as f64).sqrt();
        samples.push(SampleCalibration {
            name: spec.name.clone(),
            points: n,
            made_with: spec.made_with,
            rotation_needed: per_axis_rms > ROTATION_NEEDED_RATIO * affine.rms_residual,
            per_axis: fits,
            per_axis_rms,
            affine,
        });
    }
    let (start, goal) = endpoints(grid, None, None).map_err(|e| e.to_string())?;
    let (start, goal) = (
        grid.check_cell("start", start).map_err(|e| e.to_string())?,
        grid.check_cell("goal", goal).map_err(|e| e.to_string())?,
    );
    let path = run_planner(grid, start, goal, Planner::AStar)
        .path
        .ok_or("the maze has no route from start to goal")?;
    let calibration = per_axis(&samples[0]);
    let mut route: Vec<Waypoint> = corners(grid, &path)
        .into_iter()
        .map(|cell| {
            let mut p = calibration.apply(cell.map(|v| v as f64));
            p[2] += problem.route.hover;
            Waypoint { cell, position: p }
        })
        .collect();
    if let Some(last) = route.last().cloned() {
        let mut p = last.position;
        p[2] -= problem.route.landing;
        route.push(Waypoint { cell: last.cell, position: p });
    }
    Ok(MocapStudy { samples, route, problem: problem.clone() })
}
// ANCHOR_END: mocap_calibration

impl fmt::Display for MocapStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "Motion-capture calibration (report §7.1)")?;
        for (s, spec) in self.samples.iter().zip(&self.problem.sample) {
            writeln!(f)?;
            writeln!(f, "sample '{}': {} pairs; source: {}", s.name, s.points, spec.log.source)?;
            writeln!(f, "per axis, mocap = offset + scale · map (Table 1's form), 95 % intervals:")?;
            writeln!(f, "             fitted                made with")?;
            for (k, what) in ["offset", "scale"].iter().enumerate() {
                for a in &s.per_axis {
                    let truth = s
                        .made_with
                        .map(|m| {
                            fixed(if k == 0 { m.offset } else { m.scale }[axis_index(&a.axis)], 3).to_string()
                        })
                        .unwrap_or_else(|| "-".into());
                    writeln!(
                        f,
                        "{} {:<7} {:>8} ± {:<8} {:>8}",
                        a.axis,
                        what,
                        fixed(a.fit.coefficients[k], 4),
                        fixed(a.fit.half_widths[k], 4),
                        truth
                    )?;
                }
            }
            writeln!(f, "per-axis fit: rms distance {} m", fixed(s.per_axis_rms, 4))?;
            let af = &s.affine;
            writeln!(f, "full fit, mocap = A map + t, A = R S:")?;
            writeln!(
                f,
                "  t = ({}, {}, {}) m",
                fixed(af.translation[0], 4),
                fixed(af.translation[1], 4),
                fixed(af.translation[2], 4)
            )?;
            writeln!(
                f,
                "  stretch S diagonal = ({}, {}, {})",
                fixed(af.stretch[0], 4),
                fixed(af.stretch[1], 4),
                fixed(af.stretch[2], 4)
            )?;
            let made = s.made_with.map(|m| format!(" (made with {})", fixed(m.yaw, 2))).unwrap_or_default();
            writeln!(
                f,
                "  rotation R: {} deg about its axis, heading {} deg{made}",
                fixed(af.rotation_angle, 3),
                fixed(af.yaw, 3)
            )?;
            writeln!(f, "  rms distance {} m", fixed(af.rms_residual, 4))?;
            let verdict = if s.rotation_needed {
                "needed: the per-axis model leaves a misfit far above the noise"
            } else {
                "not needed: the per-axis model fits to the noise"
            };
            writeln!(
                f,
                "rotation {verdict} ({} m against {} m, threshold ×{})",
                fixed(s.per_axis_rms, 4),
                fixed(af.rms_residual, 4),
                fixed(ROTATION_NEEDED_RATIO, 1)
            )?;
        }
        writeln!(f)?;
        writeln!(
            f,
            "A* route through {} in motion-capture coordinates (per-axis calibration of '{}', +{} m in z, landing {} m below the end):",
            self.problem.route.maze,
            self.samples.first().map_or("-", |s| s.name.as_str()),
            fixed(self.problem.route.hover, 2),
            fixed(self.problem.route.landing, 2)
        )?;
        writeln!(f, "cell         x [m]    y [m]    z [m]")?;
        for w in &self.route {
            let c = format!("({},{},{})", w.cell[0], w.cell[1], w.cell[2]);
            writeln!(
                f,
                "{c:<10} {:>8} {:>8} {:>8}",
                fixed(w.position[0], 3),
                fixed(w.position[1], 3),
                fixed(w.position[2], 3)
            )?;
        }
        Ok(())
    }
}

fn axis_index(axis: &str) -> usize {
    match axis {
        "x" => 0,
        "y" => 1,
        _ => 2,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apply_turns_then_shifts() {
        let c = AxisCalibration { offset: [1.0, 2.0, 3.0], scale: [2.0, 1.0, 1.0], yaw: 90.0 };
        let p = c.apply([1.0, 0.0, 0.0]);
        assert!(
            (p[0] - 1.0).abs() < 1e-12 && (p[1] - 4.0).abs() < 1e-12 && (p[2] - 3.0).abs() < 1e-12,
            "{p:?}"
        );
    }
}
