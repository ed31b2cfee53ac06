//! Minimum-snap trajectories through waypoints and timed corridors (report §6.4, §7.3), solved
//! as one quadratic programme with clarabel.
//!
//! Segment s runs over [t_s, t_{s+1}], length T_s, with x(t) = Σ c_i τ^i and τ = (t − t_s)/T_s
//! in [0, 1] (time scaling: every unknown is a position in metres, whatever T_s). The cost is
//! Σ_s ∫ ‖x^(k)(t)‖² dt = Σ_s T_s^(1−2k) ∫₀¹ ‖d^k x/dτ^k‖² dτ, k = 4 for snap. Time scaling alone
//! leaves the monomial cost block Hilbert-like (singular in double precision from degree 15), so
//! the QP's unknowns are not the c_i but the coefficients of the basis of
//! [`min_snap_basis`](super::min_snap_basis), in which each segment's cost block is the identity;
//! the answer is converted back to the c_i ([`Basis`], [`kkt_condition`]). Constraints: waypoint values (position and any derivatives) at knots,
//! continuity of derivatives 0..=`continuity` at inner knots, and for each corridor
//! lower ≤ x(t_c) ≤ upper per axis, at its time t_c only.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use serde::Serialize;

use super::min_snap_basis::{basis_row, cost_diagonal, to_monomial};

/// Three axes, x y z.
pub const AXES: [&str; 3] = ["x", "y", "z"];

/// The highest polynomial degree a data file may ask for: the report's 20 solves in the Legendre
/// basis (the hoops page shows 7 to 20), the monomial coefficients handed back lose the cost
/// beyond it (ibid.), and a degree of 100000 ran with no end.
pub const MAX_DEGREE: usize = 30;
/// The most segments (knots less one) a data file may ask for.
pub const MAX_SEGMENTS: usize = 100;
/// The longest plan a data file may give, first knot to last [s]: the lab's flights last seconds
/// to minutes, and every scan of the answer and every figure samples the whole plan finely (the
/// peaks every [`SCAN_STEP`](super::min_snap_report::SCAN_STEP)), so the work grows with it.
pub const MAX_DURATION: f64 = 600.0;
/// The most corridors a data file may list.
pub const MAX_CORRIDORS: usize = 1000;

/// A box the trajectory must be in at one instant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Corridor {
    /// t [s].
    pub time: f64,
    /// The box's lower corner (x, y, z) [m].
    pub lower: [f64; 3],
    /// The box's upper corner (x, y, z) [m].
    pub upper: [f64; 3],
}

/// Values the trajectory must take at a knot: each derivative order given or free.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Waypoint {
    /// t [s]: one of the knots.
    pub time: f64,
    /// `fixed[d]` is the d-th derivative (0 position, 1 velocity, …) if it is pinned.
    pub fixed: Vec<Option<[f64; 3]>>,
}

/// A minimum-snap problem: polynomial degree, the derivative whose square is integrated, how
/// many derivatives are continuous at the knots, and the constraints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MinSnapProblem {
    /// The polynomial degree of each segment.
    pub degree: usize,
    /// k: the cost is ∫ ‖x^(k)‖² dt (4 = snap).
    pub minimise: usize,
    /// Derivatives 0..=continuity are continuous at every inner knot.
    pub continuity: usize,
    /// Segment ends t_0 < t_1 < … [s].
    pub knots: Vec<f64>,
    /// Values pinned at knots.
    pub waypoints: Vec<Waypoint>,
    /// Boxes the position must be in at given instants.
    pub corridors: Vec<Corridor>,
}

/// Why a problem has no trajectory. Corridors and waypoints are numbered from 1, as a person
/// counts them in the data file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MinSnapError {
    /// Fewer than two knots (the number given).
    #[error("need at least two knots (one segment), got {0}")]
    TooFewKnots(usize),
    /// A knot is not after the one before it.
    #[error(
        "knot {index} (t = {value} s) is not after the previous one (t = {previous} s): times must increase"
    )]
    KnotsNotIncreasing {
        /// Which knot.
        index: usize,
        /// Its time [s].
        value: f64,
        /// The previous knot's time [s].
        previous: f64,
    },
    /// A number is NaN or infinite (which one, in words).
    #[error("a number is not finite: {0}")]
    NotFinite(String),
    /// The degree is above what the solver takes ([`MAX_DEGREE`]).
    #[error("degree {degree} is more than the {max} this solver takes")]
    DegreeTooHigh {
        /// The degree given.
        degree: usize,
        /// [`MAX_DEGREE`].
        max: usize,
    },
    /// The degree is below the continuity or the cost's derivative.
    #[error(
        "degree {degree} cannot carry continuity up to derivative {continuity} and a cost on derivative {minimise}: need degree ≥ both"
    )]
    DegreeTooLow {
        /// The degree given.
        degree: usize,
        /// The highest continuous derivative asked for.
        continuity: usize,
        /// The derivative in the cost.
        minimise: usize,
    },
    /// A corridor's time is not after the previous corridor's.
    #[error(
        "corridor {corridor} (t = {time} s) is not after corridor {previous}: corridor times must increase"
    )]
    CorridorTimesNotIncreasing {
        /// Which corridor (from 1).
        corridor: usize,
        /// The corridor before it (from 1).
        previous: usize,
        /// Its time [s].
        time: f64,
    },
    /// A corridor lies outside the trajectory's time.
    #[error("corridor {corridor} is at t = {time} s, outside the trajectory's time [{start}, {end}] s")]
    CorridorOutsideTime {
        /// Which corridor (from 1).
        corridor: usize,
        /// Its time [s].
        time: f64,
        /// The first knot [s].
        start: f64,
        /// The last knot [s].
        end: f64,
    },
    /// A corridor box with a lower bound above its upper bound.
    #[error(
        "corridor {corridor} (t = {time} s) is an empty box: {axis}_lower = {lower} is above {axis}_upper = {upper}"
    )]
    EmptyBox {
        /// Which corridor (from 1).
        corridor: usize,
        /// Its time [s].
        time: f64,
        /// The axis whose bounds cross ("x", "y" or "z").
        axis: &'static str,
        /// The lower bound [m].
        lower: f64,
        /// The upper bound [m].
        upper: f64,
    },
    /// A waypoint's time is not a knot.
    #[error("waypoint {waypoint} is at t = {time} s, which is not one of the knots")]
    WaypointNotAtKnot {
        /// Which waypoint (from 1).
        waypoint: usize,
        /// Its time [s].
        time: f64,
    },
    /// A corridor that cannot be met with the waypoints and earlier corridors.
    #[error(
        "corridor {corridor} (t = {time} s) cannot be met together with the waypoints and the corridors before it"
    )]
    InfeasibleCorridor {
        /// Which corridor (from 1).
        corridor: usize,
        /// Its time [s].
        time: f64,
    },
    /// The waypoints and continuity conditions contradict each other.
    #[error(
        "the waypoints and continuity conditions contradict each other at degree {degree} (no corridor involved)"
    )]
    InfeasibleWaypoints {
        /// The degree tried.
        degree: usize,
    },
    /// The QP solver failed (its status).
    #[error("the QP solver stopped with status {0}")]
    Solver(String),
}

/// i (i−1) … (i−r+1): d^r/dτ^r τ^i = falling(i, r) τ^(i−r).
pub fn falling(i: usize, r: usize) -> f64 {
    if r > i { 0.0 } else { (0..r).map(|j| (i - j) as f64).product() }
}

/// Row of d^r/dτ^r [1, τ, …, τ^n] at τ.
fn derivative_row(n: usize, r: usize, tau: f64) -> Vec<f64> {
    (0..=n).map(|i| if i < r { 0.0 } else { falling(i, r) * tau.powi((i - r) as i32) }).collect()
}

// ANCHOR: cost_matrix
/// ∫₀¹ (d^k/dτ^k Σ c_i τ^i)² dτ = cᵀ H c, H_ij = falling(i,k) falling(j,k) / (i + j − 2k + 1).
///
/// **Task** `snap_cost_matrix` (`scripts/task.sh start snap_cost_matrix`). Return the
/// (n + 1) × (n + 1) matrix H (rows of `Vec`s, H[i][j]) of one segment's cost for a polynomial
/// of degree n = `degree` in normalised time τ ∈ [0, 1] and the derivative order k = `k`
/// (k = 4: snap): the cost ∫₀¹ (p⁽ᵏ⁾(τ))² dτ of p(τ) = Σ c_i τ^i equals cᵀ H c. The k-th
/// derivative of τ^i is falling(i, k) τ^(i − k) (and 0 for i < k), so H is symmetric, its rows
/// and columns below k are 0, and every other entry is an integral of a power of τ. Use
/// [`falling`]. No errors: k ≤ n is checked by the caller. Every cost the answers of §6.4 and
/// §7.3 compute from monomial coefficients is cᵀ H c with it (one block per segment and axis,
/// scaled by the segment's duration), and §7.3's condition numbers of the monomial formulation
/// are those of your matrix (the QP itself is solved in a basis whose cost block is the
/// identity). Checked by `tests/tasks/trajectory.rs` and the pinned answers of §6.4 and §7.3.
pub fn cost_matrix(degree: usize, k: usize) -> Vec<Vec<f64>> {
    (0..=degree)
        .map(|i| {
            (0..=degree)
                .map(|j| {
                    if i < k || j < k {
                        0.0
                    } else {
                        falling(i, k) * falling(j, k) / (i + j + 1 - 2 * k) as f64
                    }
                })
                .collect()
        })
        .collect()
}
// ANCHOR_END: cost_matrix

/// The solved trajectory: `coefficients[s][axis][i]` multiplies τ^i on segment s.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PiecewiseTrajectory {
    /// Segment ends [s].
    pub knots: Vec<f64>,
    /// The polynomial degree of each segment.
    pub degree: usize,
    /// `coefficients[s][axis][i]`: the coefficient of τ^i of `axis` on segment `s`.
    pub coefficients: Vec<[Vec<f64>; 3]>,
}

impl PiecewiseTrajectory {
    /// The segment holding t (the last one holds its right end) and τ there.
    ///
    /// **Task** `segment_lookup` (`scripts/task.sh start segment_lookup`). `self.knots` are the
    /// segment ends t_0 < t_1 < … < t_m [s] (at least two; segment s runs from t_s to t_(s+1)), and
    /// `t` [s] a time. Return `(s, τ)`: the segment that holds t, the last s with t_s ≤ t, and the
    /// normalised time τ = (t − t_s) / (t_(s+1) − t_s) on it, 0 at its start and 1 at its end. A
    /// knot inside the range starts the next segment (t = t_1 is segment 1 at τ = 0, not segment 0
    /// at τ = 1), but the last segment also holds its right end: t = t_m is segment m − 1 at
    /// τ = 1, there is no segment m. Outside the range the nearest end segment is stretched: before
    /// t_0 it is segment 0 with τ < 0, after t_m segment m − 1 with τ > 1. No errors. Every point
    /// the trajectory gives goes through it, and so does each corridor of the problem (the QP puts
    /// the corridor's box on the segment and τ you return). Checked by `tests/tasks/trajectory.rs`
    /// and the pinned answers of §6.4 and §7.3.
    pub fn locate(&self, t: f64) -> (usize, f64) {
        let m = self.knots.len() - 1;
        let s = (0..m).rev().find(|&s| t >= self.knots[s]).unwrap_or(0);
        let length = self.knots[s + 1] - self.knots[s];
        (s, (t - self.knots[s]) / length)
    }

    /// The `order`-th time derivative of one axis at t.
    pub fn eval(&self, axis: usize, order: usize, t: f64) -> f64 {
        // Without a segment (a student's replacement may return no knots or no coefficients)
        // the trajectory is 0 everywhere, so that printing it shows the answer is wrong.
        if self.knots.len() < 2 || self.coefficients.len() + 1 < self.knots.len() {
            return 0.0;
        }
        let (s, tau) = self.locate(t);
        let length = self.knots[s + 1] - self.knots[s];
        let c = &self.coefficients[s][axis];
        // The terms of derivative_row · c in the same order and arithmetic, without its Vec: the
        // degree study evaluates every solution every millisecond (issue 24's 15 s per task).
        let mut sum = -0.0;
        for (i, &ci) in c.iter().enumerate().take(self.degree + 1) {
            let r = if i < order { 0.0 } else { falling(i, order) * tau.powi((i - order) as i32) };
            sum += r * ci;
        }
        sum / length.powi(order as i32)
    }

    /// The `order`-th derivative at `t` [s] on all three axes (0: position [m]).
    pub fn point(&self, order: usize, t: f64) -> [f64; 3] {
        [0, 1, 2].map(|a| self.eval(a, order, t))
    }

    /// The scale of the rounding a position of this trajectory carries [m]: (n + 1) ε times the
    /// largest Σ_m |c_m| of a segment and axis. The sum Σ c_m τ^m cancels terms of that size,
    /// and so did the conversion that made the c_m (min_snap_basis), so neither is finer than
    /// this; measured on the §7.3 hoops, a point differs from the basis it was solved in by up to
    /// 1.7e-12 m at degree 9 (scale 6e-11) and 4.1e-8 m at degree 20 (scale 3e-6). Whether a
    /// planned point lies on a plane is known only to this (the hoop watch's resolution).
    pub fn rounding(&self) -> f64 {
        let largest = self.coefficients.iter().flatten().map(|c| c.iter().map(|x| x.abs()).sum::<f64>());
        (self.degree as f64 + 1.0) * f64::EPSILON * largest.fold(0.0, f64::max)
    }

    /// (first knot, last knot) [s].
    pub fn duration(&self) -> (f64, f64) {
        // first/last: a student's replacement may return no knots; the printing still runs.
        (self.knots.first().copied().unwrap_or(0.0), self.knots.last().copied().unwrap_or(0.0))
    }

    /// Σ_s ∫ ‖x^(k)‖² dt, from the coefficients.
    pub fn cost(&self, k: usize) -> f64 {
        let h = cost_matrix(self.degree, k);
        let mut total = 0.0;
        for (s, axes) in self.coefficients.iter().enumerate() {
            let length = self.knots[s + 1] - self.knots[s];
            for c in axes {
                let q: f64 = (0..=self.degree)
                    .map(|i| (0..=self.degree).map(|j| c[i] * h[i][j] * c[j]).sum::<f64>())
                    .sum();
                total += q * length.powi(1 - 2 * k as i32);
            }
        }
        total
    }
}

/// What the solver reported.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolveInfo {
    /// The solver's final status.
    pub status: String,
    /// Its iterations.
    pub iterations: u32,
    /// Unknowns of the QP (all coefficients).
    pub variables: usize,
    /// Equality constraints (waypoints, continuity).
    pub equalities: usize,
    /// Inequality constraints (corridor bounds).
    pub inequalities: usize,
    /// Σ_s ∫ ‖x^(k)‖² dt of the solution, in the basis it was solved in (Σ T_s^(1−2k) Σ u_i²):
    /// at a high degree more accurate than [`PiecewiseTrajectory::cost`] of its monomial
    /// coefficients (the degree study prints both).
    pub objective: f64,
}

/// Checks a problem's data before any solve; errors name the knot, corridor or waypoint.
pub fn check_problem(p: &MinSnapProblem) -> Result<(), MinSnapError> {
    if p.knots.len() < 2 {
        return Err(MinSnapError::TooFewKnots(p.knots.len()));
    }
    let mut numbers: Vec<(String, f64)> =
        p.knots.iter().enumerate().map(|(i, v)| (format!("knot {}", i + 1), *v)).collect();
    for (i, c) in p.corridors.iter().enumerate() {
        numbers.push((format!("corridor {} time", i + 1), c.time));
        numbers.extend(c.lower.iter().chain(&c.upper).map(|v| (format!("corridor {} bound", i + 1), *v)));
    }
    for (i, w) in p.waypoints.iter().enumerate() {
        numbers.push((format!("waypoint {} time", i + 1), w.time));
        numbers.extend(w.fixed.iter().flatten().flatten().map(|v| (format!("waypoint {} value", i + 1), *v)));
    }
    if let Some((what, v)) = numbers.iter().find(|(_, v)| !v.is_finite()) {
        return Err(MinSnapError::NotFinite(format!("{what} = {v}")));
    }
    for i in 1..p.knots.len() {
        if p.knots[i] <= p.knots[i - 1] {
            return Err(MinSnapError::KnotsNotIncreasing {
                index: i + 1,
                value: p.knots[i],
                previous: p.knots[i - 1],
            });
        }
    }
    if p.degree > MAX_DEGREE {
        return Err(MinSnapError::DegreeTooHigh { degree: p.degree, max: MAX_DEGREE });
    }
    if p.degree < p.continuity || p.degree < p.minimise {
        return Err(MinSnapError::DegreeTooLow {
            degree: p.degree,
            continuity: p.continuity,
            minimise: p.minimise,
        });
    }
    let (start, end) = (p.knots[0], p.knots[p.knots.len() - 1]);
    for (i, c) in p.corridors.iter().enumerate() {
        if i > 0 && c.time <= p.corridors[i - 1].time {
            return Err(MinSnapError::CorridorTimesNotIncreasing {
                corridor: i + 1,
                previous: i,
                time: c.time,
            });
        }
        if c.time < start || c.time > end {
            return Err(MinSnapError::CorridorOutsideTime { corridor: i + 1, time: c.time, start, end });
        }
        for a in 0..3 {
            if c.lower[a] > c.upper[a] {
                return Err(MinSnapError::EmptyBox {
                    corridor: i + 1,
                    time: c.time,
                    axis: AXES[a],
                    lower: c.lower[a],
                    upper: c.upper[a],
                });
            }
        }
    }
    for (i, w) in p.waypoints.iter().enumerate() {
        if !p.knots.iter().any(|k| (k - w.time).abs() <= 1e-9 * (1.0 + k.abs())) {
            return Err(MinSnapError::WaypointNotAtKnot { waypoint: i + 1, time: w.time });
        }
    }
    Ok(())
}

/// Sparse matrix from (row, col, value) triplets; duplicates are summed.
fn csc(rows: usize, cols: usize, mut triplets: Vec<(usize, usize, f64)>) -> CscMatrix<f64> {
    triplets.retain(|t| t.2 != 0.0);
    triplets.sort_by(|a, b| (a.1, a.0).cmp(&(b.1, b.0)));
    let mut colptr = vec![0usize; cols + 1];
    let (mut rowval, mut nzval): (Vec<usize>, Vec<f64>) = (Vec::new(), Vec::new());
    let mut last: Option<(usize, usize)> = None;
    for (r, c, v) in triplets {
        if last == Some((r, c)) {
            *nzval.last_mut().expect("a previous entry") += v;
            continue;
        }
        rowval.push(r);
        nzval.push(v);
        colptr[c + 1] += 1;
        last = Some((r, c));
    }
    for c in 0..cols {
        colptr[c + 1] += colptr[c];
    }
    CscMatrix::new(rows, cols, colptr, rowval, nzval)
}

/// The QP in clarabel's form: min ½ xᵀPx s.t. A x + s = b, s in {0}^eq × R₊^ineq.
struct Qp {
    p: CscMatrix<f64>,
    a: CscMatrix<f64>,
    b: Vec<f64>,
    equalities: usize,
    inequalities: usize,
    variables: usize,
}

/// The polynomial basis of each segment's unknowns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Basis {
    /// x(τ) = Σ c_i τ^i: the coefficients [`PiecewiseTrajectory`] keeps. Its cost block is
    /// Hilbert-like ([`cost_matrix`]): singular in double precision by degree 20.
    Monomial,
    /// The basis of [`min_snap_basis`](super::min_snap_basis): the k-th derivative in orthonormal
    /// shifted Legendre polynomials, so each segment's cost block is the identity. What
    /// [`min_snap`] solves.
    Legendre,
}

impl Basis {
    /// d^r/dτ^r of the basis functions of degree n at τ.
    fn row(self, n: usize, k: usize, r: usize, tau: f64) -> Vec<f64> {
        match self {
            Basis::Monomial => derivative_row(n, r, tau),
            Basis::Legendre => basis_row(n, k, r, tau),
        }
    }

    /// One segment's cost block in scaled time.
    fn cost(self, n: usize, k: usize) -> Vec<Vec<f64>> {
        match self {
            Basis::Monomial => cost_matrix(n, k),
            Basis::Legendre => {
                let d = cost_diagonal(n, k);
                (0..=n).map(|i| (0..=n).map(|j| if i == j { d[i] } else { 0.0 }).collect()).collect()
            }
        }
    }
}

// ANCHOR: build
fn build_qp(p: &MinSnapProblem, corridors: &[Corridor], basis: Basis) -> Qp {
    let n = p.degree;
    let k = p.minimise;
    let m = p.knots.len() - 1;
    let width = n + 1;
    let var = |axis: usize, s: usize, i: usize| (axis * m + s) * width + i;
    let length = |s: usize| p.knots[s + 1] - p.knots[s];
    let h = basis.cost(n, k);
    let mut pt = Vec::new();
    for axis in 0..3 {
        for s in 0..m {
            let w = 2.0 * length(s).powi(1 - 2 * p.minimise as i32);
            for i in 0..width {
                for j in i..width {
                    // h[i][j] = 0 drops out in csc (the Legendre block is diagonal).
                    pt.push((var(axis, s, i), var(axis, s, j), w * h[i][j]));
                }
            }
        }
    }
    let (mut eq, mut ineq): (Vec<(Vec<(usize, f64)>, f64)>, Vec<(Vec<(usize, f64)>, f64)>) =
        (Vec::new(), Vec::new());
    // Waypoints: derivative d at a knot, scaled by T^d so every row is in metres.
    for w in &p.waypoints {
        let knot = p.knots.iter().position(|k| (k - w.time).abs() <= 1e-9 * (1.0 + k.abs())).unwrap_or(0);
        let (s, tau) = if knot == m { (m - 1, 1.0) } else { (knot, 0.0) };
        for (d, value) in w.fixed.iter().enumerate() {
            let Some(value) = value else { continue };
            let row = basis.row(n, k, d, tau);
            for axis in 0..3 {
                let entries = (0..width).map(|i| (var(axis, s, i), row[i])).collect();
                eq.push((entries, value[axis] * length(s).powi(d as i32)));
            }
        }
    }
    // Continuity: T_s^d x^(d) of segment s−1 at τ = 1 equals that of segment s at τ = 0, scaled
    // by T_{s−1}^d so the rows stay O(1).
    for s in 1..m {
        for d in 0..=p.continuity {
            let ratio = (length(s - 1) / length(s)).powi(d as i32);
            let (end, start) = (basis.row(n, k, d, 1.0), basis.row(n, k, d, 0.0));
            for axis in 0..3 {
                let mut entries: Vec<(usize, f64)> =
                    (0..width).map(|i| (var(axis, s - 1, i), end[i])).collect();
                entries.extend((0..width).map(|i| (var(axis, s, i), -ratio * start[i])));
                eq.push((entries, 0.0));
            }
        }
    }
    // Corridors: lower ≤ x(t_c) ≤ upper, as x ≤ upper and −x ≤ −lower; a flat side is an equality.
    let traj = PiecewiseTrajectory { knots: p.knots.clone(), degree: n, coefficients: Vec::new() };
    for c in corridors {
        let (s, tau) = traj.locate(c.time);
        let row = basis.row(n, k, 0, tau);
        for axis in 0..3 {
            let entries: Vec<(usize, f64)> = (0..width).map(|i| (var(axis, s, i), row[i])).collect();
            if c.lower[axis] == c.upper[axis] {
                eq.push((entries, c.upper[axis]));
            } else {
                ineq.push((entries.clone(), c.upper[axis]));
                ineq.push((entries.iter().map(|&(j, v)| (j, -v)).collect(), -c.lower[axis]));
            }
        }
    }
    let variables = 3 * m * width;
    let (equalities, inequalities) = (eq.len(), ineq.len());
    let mut at = Vec::new();
    let mut b = Vec::new();
    for (r, (entries, rhs)) in eq.into_iter().chain(ineq).enumerate() {
        at.extend(entries.into_iter().map(|(j, v)| (r, j, v)));
        b.push(rhs);
    }
    Qp {
        p: csc(variables, variables, pt),
        a: csc(equalities + inequalities, variables, at),
        b,
        equalities,
        inequalities,
        variables,
    }
}
// ANCHOR_END: build

/// clarabel's duality-gap (absolute and relative) and feasibility tolerances. Its default, 1e-8,
/// left the cost of the §7.3 hoops at degree 9 4e-5 above the exact optimum (a rational KKT
/// solve: 23525.285582112); the Legendre basis is conditioned well enough for 1e-12, which
/// meets it to 1e-8 in two or three more iterations.
pub const SOLVER_TOL: f64 = 1e-12;

fn run(p: &MinSnapProblem, corridors: &[Corridor]) -> (SolverStatus, Vec<f64>, SolveInfo) {
    let qp = build_qp(p, corridors, Basis::Legendre);
    let q = vec![0.0; qp.variables];
    let cones = [SupportedConeT::ZeroConeT(qp.equalities), SupportedConeT::NonnegativeConeT(qp.inequalities)];
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: SOLVER_TOL,
        tol_gap_rel: SOLVER_TOL,
        tol_feas: SOLVER_TOL,
        ..DefaultSettings::default()
    };
    let info = |status: SolverStatus, iterations, objective| SolveInfo {
        status: format!("{status:?}"),
        iterations,
        variables: qp.variables,
        equalities: qp.equalities,
        inequalities: qp.inequalities,
        objective,
    };
    match DefaultSolver::new(&qp.p, &q, &qp.a, &qp.b, &cones, settings) {
        Ok(mut solver) => {
            solver.solve();
            let status = solver.solution.status;
            let x = solver.solution.x.clone();
            // ½ uᵀ P u with P = 2 H: the cost itself, recomputed from u (not the solver's obj_val).
            let objective = objective(&qp.p, &x);
            (status, x, info(status, solver.solution.iterations, objective))
        }
        Err(e) => {
            let mut i = info(SolverStatus::Unsolved, 0, f64::NAN);
            i.status = format!("setup failed ({e})");
            (SolverStatus::Unsolved, Vec::new(), i)
        }
    }
}

/// ½ xᵀ P x for P given by its upper triangle.
fn objective(p: &CscMatrix<f64>, x: &[f64]) -> f64 {
    let mut total = 0.0;
    for c in 0..p.n {
        for e in p.colptr[c]..p.colptr[c + 1] {
            let r = p.rowval[e];
            let w = if r == c { 0.5 } else { 1.0 };
            total += w * p.nzval[e] * x[r] * x[c];
        }
    }
    total
}

fn infeasible(status: SolverStatus) -> bool {
    matches!(status, SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible)
}

// ANCHOR: entry
/// Solves a minimum-snap problem: the coefficients of every segment and what the solver said.
/// An infeasible problem is traced to the first corridor (in time) that cannot be added.
pub fn min_snap(p: &MinSnapProblem) -> Result<(PiecewiseTrajectory, SolveInfo), MinSnapError> {
    check_problem(p)?;
    let (status, x, info) = run(p, &p.corridors);
    if infeasible(status) {
        for j in 0..=p.corridors.len() {
            if infeasible(run(p, &p.corridors[..j]).0) {
                return Err(match j {
                    0 => MinSnapError::InfeasibleWaypoints { degree: p.degree },
                    _ => MinSnapError::InfeasibleCorridor { corridor: j, time: p.corridors[j - 1].time },
                });
            }
        }
    }
    if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Err(MinSnapError::Solver(info.status));
    }
    let m = p.knots.len() - 1;
    let width = p.degree + 1;
    // Back to the monomial coefficients c = M u (min_snap_basis: the conversion costs a few
    // 1e-12 m of position at degree 9, 4e-8 m at degree 20; a unit test below measures it).
    let convert = to_monomial(p.degree, p.minimise);
    let coefficients = (0..m)
        .map(|s| {
            [0, 1, 2].map(|axis| {
                let u = &x[(axis * m + s) * width..(axis * m + s + 1) * width];
                convert.iter().map(|row| row.iter().zip(u).map(|(a, b)| a * b).sum()).collect()
            })
        })
        .collect();
    Ok((PiecewiseTrajectory { knots: p.knots.clone(), degree: p.degree, coefficients }, info))
}
// ANCHOR_END: entry

/// [`kkt_condition`] takes problems of at most half this many unknowns per axis (its KKT matrix
/// has fewer rows than twice the unknowns): the §7.3 hoops at degree 20 have 126, in 172 rows.
pub const KKT_CONDITION_MAX: usize = 600;

/// The condition number of what a solver factorises for the equality part of the QP (waypoints
/// and continuity, no corridor), in `basis`: the KKT matrix [P Aᵀ; A 0] of one axis (x),
/// after the symmetric diagonal equilibration an interior-point solver applies first (Ruiz:
/// every row and column scaled to largest entry 1), as σ_max / σ_min of its singular values.
/// `None` when σ_min is below 1e-16 σ_max: singular in double precision (the SVD cannot tell a
/// larger condition number from an infinite one). Requires a problem that passes
/// [`check_problem`]. NaN (not computed) when an axis has more than half
/// [`KKT_CONDITION_MAX`] unknowns: the dense SVD grows with the cube of the size.
pub fn kkt_condition(p: &MinSnapProblem, basis: Basis) -> Option<f64> {
    use nalgebra::DMatrix;
    let size = (p.knots.len() - 1) * (p.degree + 1); // axis x: the first block of unknowns
    if 2 * size > KKT_CONDITION_MAX {
        return Some(f64::NAN);
    }
    let qp = build_qp(p, &[], basis);
    let dense = |a: &CscMatrix<f64>| {
        let mut d = DMatrix::zeros(a.m, a.n);
        for c in 0..a.n {
            for e in a.colptr[c]..a.colptr[c + 1] {
                d[(a.rowval[e], c)] += a.nzval[e];
            }
        }
        d
    };
    let (pd, ad) = (dense(&qp.p), dense(&qp.a));
    let rows: Vec<usize> = (0..qp.equalities).filter(|&r| (0..size).any(|c| ad[(r, c)] != 0.0)).collect();
    let total = size + rows.len();
    let mut kkt = DMatrix::zeros(total, total);
    for i in 0..size {
        for j in 0..size {
            // P holds the upper triangle.
            kkt[(i, j)] = if i <= j { pd[(i, j)] } else { pd[(j, i)] };
        }
    }
    for (r, &row) in rows.iter().enumerate() {
        for c in 0..size {
            kkt[(size + r, c)] = ad[(row, c)];
            kkt[(c, size + r)] = ad[(row, c)];
        }
    }
    for _ in 0..40 {
        let scale: Vec<f64> = (0..total)
            .map(|i| {
                let big = kkt.row(i).iter().fold(0.0f64, |m: f64, v: &f64| m.max(v.abs()));
                if big > 0.0 { 1.0 / big.sqrt() } else { 1.0 }
            })
            .collect();
        for i in 0..total {
            for j in 0..total {
                kkt[(i, j)] *= scale[i] * scale[j];
            }
        }
    }
    let s = kkt.singular_values();
    let (lo, hi) = (s.min(), s.max());
    if lo > hi * 1e-16 { Some(hi / lo) } else { None }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hoops() -> MinSnapProblem {
        crate::trajectory::MinSnapFile::load(crate::data::bundled_data("min_snap_hoops.toml"))
            .unwrap()
            .problem
    }

    /// What handing the answer back in monomial coefficients costs: the largest difference between
    /// the Legendre form the QP solved and the monomial form [`min_snap`] returns, per derivative
    /// order (in t, over every segment, 201 points each), on the hoops at degrees 9 and 20; and
    /// the cost cᵀHc of the monomial coefficients against the solved one.
    #[test]
    fn monomial_conversion_is_accurate_to_degree_20() {
        for (degree, limits, cost_rel) in [(9, [1e-9, 1e-8, 1e-8], 1e-9), (20, [1e-6, 1e-6, 1e-5], 1.0)] {
            let p = MinSnapProblem { degree, ..hoops() };
            let (status, u, info) = run(&p, &p.corridors);
            assert_eq!(status, SolverStatus::Solved);
            let (traj, _) = min_snap(&p).unwrap();
            let (m, w) = (p.knots.len() - 1, degree + 1);
            let mut worst = [0.0f64; 3];
            for s in 0..m {
                let length = p.knots[s + 1] - p.knots[s];
                for axis in 0..3 {
                    let u = &u[(axis * m + s) * w..(axis * m + s + 1) * w];
                    for (r, worst) in worst.iter_mut().enumerate() {
                        for step in 0..=200 {
                            let tau = step as f64 / 200.0;
                            let native: f64 =
                                basis_row(degree, p.minimise, r, tau).iter().zip(u).map(|(a, b)| a * b).sum();
                            let t = p.knots[s] + tau * length;
                            // eval at a knot takes the next segment: compare inside this one.
                            let t = t.clamp(p.knots[s], p.knots[s + 1] - 1e-12 * length);
                            let mono = traj.eval(axis, r, t) * length.powi(r as i32);
                            *worst = worst.max((native - mono).abs() / length.powi(r as i32));
                        }
                    }
                }
            }
            for r in 0..3 {
                assert!(worst[r] < limits[r], "degree {degree}, derivative {r}: {:e}", worst[r]);
            }
            // The rounding scale the hoop watch takes as its resolution covers what was measured.
            assert!(
                worst[0] < traj.rounding(),
                "degree {degree}: {:e} against {:e}",
                worst[0],
                traj.rounding()
            );
            let monomial = traj.cost(p.minimise);
            println!(
                "degree {degree}: position, velocity, acceleration {:.1e} {:.1e} {:.1e}; cost {monomial} against {}",
                worst[0], worst[1], worst[2], info.objective
            );
            assert!(
                ((monomial - info.objective) / info.objective).abs() < cost_rel,
                "degree {degree}: {monomial} against {}",
                info.objective
            );
        }
    }
}
