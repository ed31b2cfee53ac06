//! What the minimum-snap pages show about a solved trajectory: the cost, where it is at each
//! corridor time, where it leaves each corridor between those times (a corridor binds only at
//! its instant), the peak derivatives, and, for §7.3, the same problem at several degrees.

use std::fmt;

use nalgebra::DMatrix;
use serde::Serialize;

use super::corridors::MinSnapFile;
use super::min_snap::{
    AXES, Basis, KKT_CONDITION_MAX, MinSnapError, MinSnapProblem, PiecewiseTrajectory, SolveInfo,
    check_problem, cost_matrix, kkt_condition, min_snap,
};
use super::polynomial::derivative_symbol;
use crate::data::DataError;
use crate::fixed::fixed;

/// "Inside" allows this much [m]: a corridor that binds puts the path on its face, which an
/// interior-point solver meets to about 1e-8.
pub const INSIDE_TOL: f64 = 1e-6;
/// Time step of the dense scans [s]; crossings are then refined by bisection.
pub const SCAN_STEP: f64 = 1e-3;

/// Distance from p to the box [lower, upper] (0 inside).
///
/// **Task** `box_distance` (`scripts/task.sh start box_distance`). Return the Euclidean
/// distance [m] from the point `p` to the nearest point of the axis-aligned box whose corners
/// are `lower` and `upper` (lower[a] ≤ upper[a] on every axis a; a corridor of the QP): 0 when p
/// is inside the box or on its faces. Per axis, p is outside by how far it lies below `lower`
/// or above `upper`, and by nothing when it lies between them; the distance combines the three.
/// No errors: every input is finite. The reports of §6.4 and §7.3 judge every corridor with it
/// (the largest distance outside a corridor at its time, and the window in which the path is
/// inside each box), so your distance decides those lines. Checked by `tests/tasks/trajectory.rs`
/// and the pinned answers of §6.4 and §7.3.
pub fn outside(p: &[f64; 3], lower: &[f64; 3], upper: &[f64; 3]) -> f64 {
    (0..3).map(|a| (lower[a] - p[a]).max(p[a] - upper[a]).max(0.0).powi(2)).sum::<f64>().sqrt()
}

/// A corridor at its time, and the time window around it in which the path is inside its box.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorridorVisit {
    /// Which corridor (from 1).
    pub corridor: usize,
    /// Its time [s].
    pub time: f64,
    /// The path's position then [m].
    pub position: [f64; 3],
    /// Distance outside the box at its time (0: the constraint holds).
    pub violation: f64,
    /// The path is in the box from `inside_from` to `inside_to`, an interval around `time`.
    pub inside_from: f64,
    /// End of that interval [s].
    pub inside_to: f64,
}

/// The furthest the path gets from the smallest box holding two consecutive corridors.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Excursion {
    /// The first corridor of the pair (from 1).
    pub from: usize,
    /// The second corridor of the pair.
    pub to: usize,
    /// The largest distance outside their bounding box between their times [m].
    pub distance: f64,
    /// When it occurs [s].
    pub time: f64,
    /// The path's position then [m].
    pub position: [f64; 3],
}

/// max ‖x^(d)(t)‖ over a dense scan, and where.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Peak {
    /// The derivative order d (1 velocity … 4 snap).
    pub derivative: usize,
    /// max ‖x^(d)‖ [m/s^d].
    pub value: f64,
    /// When it occurs [s].
    pub time: f64,
}

/// Everything the §6.4 page prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MinSnapReport {
    /// The problem's title.
    pub title: String,
    /// The problem solved.
    pub problem: MinSnapProblem,
    /// The solved trajectory.
    pub trajectory: PiecewiseTrajectory,
    /// What the solver reported.
    pub info: SolveInfo,
    /// Σ ∫ ‖x^(k)‖² dt [m²/s^(2k−1)].
    pub cost: f64,
    /// Each corridor: met or not, and the window the path is inside it.
    pub visits: Vec<CorridorVisit>,
    /// Each pair of consecutive corridors: how far the path strays between them.
    pub excursions: Vec<Excursion>,
    /// Peaks of velocity, acceleration, jerk and snap.
    pub peaks: Vec<Peak>,
}

fn bisect(f: impl Fn(f64) -> bool, mut inside: f64, mut out: f64) -> f64 {
    for _ in 0..60 {
        let m = 0.5 * (inside + out);
        if f(m) { inside = m } else { out = m }
    }
    inside
}

/// Scans from the corridor's time outwards to where the path leaves its box.
fn visit(traj: &PiecewiseTrajectory, index: usize, c: &super::min_snap::Corridor) -> CorridorVisit {
    let (start, end) = traj.duration();
    let inside = |t: f64| outside(&traj.point(0, t), &c.lower, &c.upper) <= INSIDE_TOL;
    let mut window = [c.time, c.time];
    for (side, dir) in [(0usize, -1.0), (1, 1.0)] {
        let mut t = c.time;
        loop {
            let next = (t + dir * SCAN_STEP).clamp(start, end);
            if next == t {
                break;
            }
            if !inside(next) {
                t = bisect(inside, t, next);
                break;
            }
            t = next;
        }
        window[side] = t;
    }
    let position = traj.point(0, c.time);
    CorridorVisit {
        corridor: index + 1,
        time: c.time,
        violation: outside(&position, &c.lower, &c.upper),
        position,
        inside_from: window[0],
        inside_to: window[1],
    }
}

fn scan(t0: f64, t1: f64) -> impl Iterator<Item = f64> {
    let n = ((t1 - t0) / SCAN_STEP).ceil().max(1.0) as usize;
    (0..=n).map(move |i| t0 + (t1 - t0) * i as f64 / n as f64)
}

fn norm(v: [f64; 3]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The peaks of velocity, acceleration, jerk and snap.
pub fn peaks(traj: &PiecewiseTrajectory) -> Vec<Peak> {
    let (start, end) = traj.duration();
    (1..=4)
        .map(|d| {
            let mut best = Peak { derivative: d, value: -1.0, time: start };
            for t in scan(start, end) {
                let v = norm(traj.point(d, t));
                if v > best.value {
                    best = Peak { derivative: d, value: v, time: t };
                }
            }
            best
        })
        .collect()
}

// ANCHOR: report
/// Solves the file's problem with [`min_snap`] and checks the answer densely.
pub fn min_snap_report(file: &MinSnapFile) -> Result<MinSnapReport, DataError> {
    let (trajectory, info) = file.solve()?;
    let p = &file.problem;
    let visits = p.corridors.iter().enumerate().map(|(i, c)| visit(&trajectory, i, c)).collect();
    let excursions = p
        .corridors
        .windows(2)
        .enumerate()
        .map(|(i, pair)| {
            let lower = [0, 1, 2].map(|a| pair[0].lower[a].min(pair[1].lower[a]));
            let upper = [0, 1, 2].map(|a| pair[0].upper[a].max(pair[1].upper[a]));
            let mut worst =
                Excursion { from: i + 1, to: i + 2, distance: 0.0, time: pair[0].time, position: [0.0; 3] };
            for t in scan(pair[0].time, pair[1].time) {
                let position = trajectory.point(0, t);
                let d = outside(&position, &lower, &upper);
                if d > worst.distance {
                    worst = Excursion { distance: d, time: t, position, ..worst };
                }
            }
            worst.position = trajectory.point(0, worst.time);
            worst
        })
        .collect();
    Ok(MinSnapReport {
        title: file.title.clone(),
        cost: trajectory.cost(p.minimise),
        peaks: peaks(&trajectory),
        problem: p.clone(),
        trajectory,
        info,
        visits,
        excursions,
    })
}
// ANCHOR_END: report

/// λ_max / λ_min of the cost Hessian of one segment over the coefficients it weighs (i ≥ k):
/// in the scaled basis (τ in [0, 1]) and in raw time over a segment of `length` seconds.
/// `None` when λ_min is lost in rounding (below 1e-16 λ_max): the matrix is numerically singular.
///
/// **Task** `hessian_condition` (`scripts/task.sh start hessian_condition`). `degree` n is the
/// polynomial degree of a segment, `k` the derivative minimised (4: snap) and `length` T [s] the
/// segment's duration. The cost of one segment in scaled time is cᵀ H c with H =
/// [`cost_matrix`]`(n, k)`, whose rows and columns i < k are zero (those coefficients are not
/// weighed); take its block of the coefficients k ..= n, of size n + 1 − k. In raw time t = T τ
/// the coefficients are a_i = c_i / T^i, so the same cost is aᵀ H_raw a with H_raw[i][j] =
/// H[i][j] T^(i + j) / T^(2k − 1) (i, j the powers, from k to n). Return (the condition number
/// of the scaled block, that of the raw block): each λ_max / λ_min of the symmetric matrix's
/// eigenvalues (`symmetric_eigen`), or `None` when λ_min is not above 10⁻¹⁶ λ_max (lost in
/// rounding: the matrix is singular in double precision). When `degree < k` no coefficient is
/// weighed: `(None, None)`. No errors. Checked by `tests/tasks/trajectory.rs` and the condition
/// numbers of the degree study in the answer of §7.3, which say why the monomial basis cannot be
/// solved at degree 20 (the QP is solved in another basis since).
pub fn hessian_condition(degree: usize, k: usize, length: f64) -> (Option<f64>, Option<f64>) {
    if degree < k {
        return (None, None); // no coefficient is weighed: nothing to condition
    }
    let h = cost_matrix(degree, k);
    let size = degree + 1 - k;
    let cond = |m: DMatrix<f64>| {
        let e = m.symmetric_eigen().eigenvalues;
        let (lo, hi) = (e.min(), e.max());
        if lo > hi * 1e-16 { Some(hi / lo) } else { None }
    };
    let scaled = DMatrix::from_fn(size, size, |i, j| h[i + k][j + k]);
    // Raw time: c_i = a_i T^i, so H_raw = D H D / T^(2k−1) with D = diag(T^i).
    let raw = DMatrix::from_fn(size, size, |i, j| {
        h[i + k][j + k] * length.powi((i + j + 2 * k) as i32) / length.powi(2 * k as i32 - 1)
    });
    (cond(scaled), cond(raw))
}

/// A degree's cost is "flat to rounding" when it differs from the previous degree's by no more
/// than this, relative: the solved costs of the hoops agree with an independent CasADi solve to
/// 2e-12 relative at every degree 9 to 20 and with an exact rational solve of degree 9 to 4e-13
/// (tests/casadi/test_min_snap_degrees.py), so a change below 1e-9 cannot be told from rounding
/// and one above it is the problem's. The feasible sets are nested (a degree-n polynomial is one
/// of degree n + 1), so the exact optimum never rises with the degree: a rise beyond this says
/// the solve, not the problem, is off.
pub const FLAT_TOL: f64 = 1e-9;

/// One degree of the §7.3 comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DegreeRow {
    /// The polynomial degree of every segment.
    pub degree: usize,
    /// Coefficients per axis left free by the waypoints and continuity conditions.
    pub free_coefficients: i64,
    /// The solver's status, or why there is no solution at this degree.
    pub status: String,
    /// What the status means: "solved", "no trajectory" (clarabel proved that none meets the
    /// constraints at this degree) or "solver failure" (it stopped without an answer or a proof).
    pub outcome: String,
    /// λ_max/λ_min of the longest segment's cost Hessian, scaled basis (τ in [0, 1]); `None`: singular.
    pub condition_scaled: Option<f64>,
    /// The same in raw time; `None`: singular.
    pub condition_raw: Option<f64>,
    /// The equality KKT matrix's condition number in the old monomial basis
    /// ([`kkt_condition`]); `None`: singular in double precision.
    pub condition_kkt_monomial: Option<f64>,
    /// The same in the Legendre basis the QP is solved in.
    pub condition_kkt_solved: Option<f64>,
    /// The solution, if the solver found one.
    pub solution: Option<DegreeSolution>,
    /// Why the problem cannot take this degree at all (below the cost's derivative or the
    /// continuity, above the solver's bound): then nothing else of the row was computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refused: Option<String>,
}

/// What a solution at one degree looks like.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DegreeSolution {
    /// The solver's iterations.
    pub iterations: u32,
    /// Σ ∫ ‖x^(k)‖² dt in the basis solved ([`SolveInfo::objective`]).
    pub cost: f64,
    /// The same from the monomial coefficients handed back ([`PiecewiseTrajectory::cost`]):
    /// cᵀ H c with H Hilbert-like and c large at a high degree, so it loses digits there.
    pub cost_monomial: f64,
    /// The change of `cost` from the previous degree (degree − 1) of the study, if it solved.
    pub change: Option<f64>,
    /// "falls", "flat to rounding" (|change| ≤ [`FLAT_TOL`] cost) or "rises beyond rounding".
    pub trend: Option<String>,
    /// Largest distance outside a corridor at its own time [m].
    pub corridor_violation: f64,
    /// Largest jump of a derivative that should be continuous, at an inner knot.
    pub continuity_jump: f64,
    /// Peaks of velocity, acceleration, jerk and snap.
    pub peaks: Vec<Peak>,
}

/// §7.3: the same corridors at several degrees, and how far apart the paths are.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DegreeStudy {
    /// The problem's title.
    pub title: String,
    /// How many corridors.
    pub corridors: usize,
    /// The longest segment [s] (the conditions are of it).
    pub longest_segment: f64,
    /// One row per degree.
    pub rows: Vec<DegreeRow>,
    /// (degree a, degree b, max over a dense scan of ‖x_a(t) − x_b(t)‖) for consecutive solved
    /// degrees of the study.
    pub path_difference: Vec<(usize, usize, f64)>,
    /// The solved trajectories with their degrees.
    pub trajectories: Vec<(usize, PiecewiseTrajectory)>,
}

fn continuity_jump(p: &MinSnapProblem, t: &PiecewiseTrajectory) -> f64 {
    let mut worst: f64 = 0.0;
    for s in 1..p.knots.len() - 1 {
        let k = p.knots[s];
        let left = PiecewiseTrajectory {
            coefficients: vec![t.coefficients[s - 1].clone()],
            knots: vec![p.knots[s - 1], k],
            degree: t.degree,
        };
        for d in 0..=p.continuity {
            for a in 0..3 {
                worst = worst.max((left.eval(a, d, k) - t.eval(a, d, k)).abs());
            }
        }
    }
    worst
}

// ANCHOR: degree_study
/// Report §7.3: solves `file`'s problem at each of `degrees`. A degree without a solution
/// (infeasible, or the solver fails) is a row that says why, not an error.
pub fn degree_study(file: &MinSnapFile, degrees: &[usize]) -> DegreeStudy {
    let longest = file.problem.knots.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    let mut rows: Vec<DegreeRow> = Vec::new();
    let mut trajectories = Vec::new();
    for &degree in degrees {
        let p = MinSnapProblem { degree, ..file.problem.clone() };
        // A degree the problem cannot take (below the cost's derivative, above the solver's
        // bound) is a row that says why; its Hessian would have no rows to condition.
        let checked = check_problem(&p);
        let (condition_scaled, condition_raw) =
            if checked.is_ok() { hessian_condition(degree, p.minimise, longest) } else { (None, None) };
        let (condition_kkt_monomial, condition_kkt_solved) = if checked.is_ok() {
            (kkt_condition(&p, Basis::Monomial), kkt_condition(&p, Basis::Legendre))
        } else {
            (None, None)
        };
        let m = p.knots.len() as i64 - 1;
        let pinned: i64 = p.waypoints.iter().map(|w| w.fixed.iter().flatten().count() as i64).sum();
        let free_coefficients = (degree as i64 + 1) * m - pinned - (m - 1) * (p.continuity as i64 + 1);
        let mut row = DegreeRow {
            degree,
            free_coefficients,
            status: String::new(),
            outcome: String::new(),
            condition_scaled,
            condition_raw,
            condition_kkt_monomial,
            condition_kkt_solved,
            solution: None,
            refused: checked.as_ref().err().map(|e| e.to_string()),
        };
        match checked.and_then(|()| min_snap(&p)) {
            Ok((traj, info)) => {
                let violation = p
                    .corridors
                    .iter()
                    .map(|c| outside(&traj.point(0, c.time), &c.lower, &c.upper))
                    .fold(0.0, f64::max);
                let previous = rows
                    .iter()
                    .find(|r| r.degree + 1 == degree)
                    .and_then(|r| r.solution.as_ref())
                    .map(|s| s.cost);
                let change = previous.map(|c| info.objective - c);
                let trend = change.map(|d| {
                    if d.abs() <= FLAT_TOL * info.objective {
                        "flat to rounding".to_string()
                    } else if d < 0.0 {
                        "falls".to_string()
                    } else {
                        "rises beyond rounding".to_string()
                    }
                });
                row.status = info.status.clone();
                row.outcome = "solved".into();
                row.solution = Some(DegreeSolution {
                    iterations: info.iterations,
                    cost: info.objective,
                    cost_monomial: traj.cost(p.minimise),
                    change,
                    trend,
                    corridor_violation: violation,
                    continuity_jump: continuity_jump(&p, &traj),
                    peaks: peaks(&traj),
                });
                trajectories.push((degree, traj));
            }
            Err(e) => {
                row.outcome = match e {
                    MinSnapError::InfeasibleCorridor { .. } | MinSnapError::InfeasibleWaypoints { .. } => {
                        "no trajectory".into()
                    }
                    _ => "solver failure".into(),
                };
                row.status = format!("no solution: {e}");
            }
        }
        rows.push(row);
    }
    let mut path_difference = Vec::new();
    for pair in trajectories.windows(2) {
        let ((da, a), (db, b)) = (&pair[0], &pair[1]);
        let (start, end) = a.duration();
        let d = scan(start, end)
            .map(|t| {
                let (p, q) = (a.point(0, t), b.point(0, t));
                norm([p[0] - q[0], p[1] - q[1], p[2] - q[2]])
            })
            .fold(0.0, f64::max);
        path_difference.push((*da, *db, d));
    }
    DegreeStudy {
        title: file.title.clone(),
        corridors: file.problem.corridors.len(),
        longest_segment: longest,
        rows,
        path_difference,
        trajectories,
    }
}
// ANCHOR_END: degree_study

fn p3(p: &[f64; 3]) -> String {
    format!("({}, {}, {})", fixed(p[0], 4), fixed(p[1], 4), fixed(p[2], 4))
}

const DERIVATIVE_NAMES: [&str; 5] = ["position", "velocity", "acceleration", "jerk", "snap"];
const UNITS: [&str; 5] = ["m", "m/s", "m/s²", "m/s³", "m/s⁴"];

impl fmt::Display for MinSnapReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.problem;
        writeln!(f, "{}", self.title)?;
        writeln!(
            f,
            "degree {}, minimising ∫‖{}‖² dt, continuous up to derivative {}, {} segments",
            p.degree,
            derivative_symbol(p.minimise),
            p.continuity,
            p.knots.len() - 1
        )?;
        let knots: Vec<String> = p.knots.iter().map(|k| fixed(*k, 2).to_string()).collect();
        writeln!(f, "knots [{}] s", knots.join(", "))?;
        let i = &self.info;
        writeln!(
            f,
            "QP: {} unknowns, {} equalities, {} inequalities; clarabel: {} in {} iterations",
            i.variables, i.equalities, i.inequalities, i.status, i.iterations
        )?;
        writeln!(f)?;
        writeln!(f, "Coefficients c_i of x(t) = Σ c_i τ^i, τ = (t − t_s)/T_s [m]")?;
        write!(f, "{:>9}", "")?;
        for k in 0..=p.degree {
            write!(f, "{:>11}", format!("c{k}"))?;
        }
        writeln!(f)?;
        for (s, axes) in self.trajectory.coefficients.iter().enumerate() {
            for (a, c) in axes.iter().enumerate() {
                write!(f, "{:>9}", format!("s{} {}", s + 1, AXES[a]))?;
                for v in c {
                    write!(f, "{:>11}", fixed(*v, 5))?;
                }
                writeln!(f)?;
            }
        }
        writeln!(f)?;
        writeln!(f, "cost Σ∫‖{}‖² dt = {}", derivative_symbol(p.minimise), fixed(self.cost, 6))?;
        writeln!(f)?;
        writeln!(f, "At each corridor's time (the only instant it binds), and where the path is in its box")?;
        for v in &self.visits {
            writeln!(
                f,
                "  corridor {} at t = {} s: {} m, outside by {} m; inside from {} s to {} s",
                v.corridor,
                fixed(v.time, 2),
                p3(&v.position),
                fixed(v.violation, 6),
                fixed(v.inside_from, 4),
                fixed(v.inside_to, 4)
            )?;
        }
        writeln!(f)?;
        writeln!(f, "Between consecutive corridor times: furthest distance outside the box holding both")?;
        for e in &self.excursions {
            if e.distance <= INSIDE_TOL {
                writeln!(f, "  corridors {}–{}: stays inside", e.from, e.to)?;
                continue;
            }
            writeln!(
                f,
                "  corridors {}–{}: {} m at t = {} s, at {} m",
                e.from,
                e.to,
                fixed(e.distance, 4),
                fixed(e.time, 3),
                p3(&e.position)
            )?;
        }
        writeln!(f)?;
        writeln!(f, "Peaks (scan every {} ms)", fixed(SCAN_STEP * 1e3, 0))?;
        for pk in &self.peaks {
            write_peak(f, pk)?;
        }
        Ok(())
    }
}

/// One peak line, as both reports print it.
fn write_peak(f: &mut fmt::Formatter<'_>, pk: &Peak) -> fmt::Result {
    writeln!(
        f,
        "  max ‖{}‖ = {} {} at t = {} s",
        DERIVATIVE_NAMES[pk.derivative],
        fixed(pk.value, 4),
        UNITS[pk.derivative],
        fixed(pk.time, 3)
    )
}

/// A relative error as its power of ten ("1e-7"; "< 1e-15" below that): the digits of a
/// rounding error are themselves rounding, its size is not.
fn decade(e: f64) -> String {
    if !(e >= 1e-15) { "< 1e-15".into() } else { format!("1e{}", e.log10().round() as i32) }
}

fn cond_cell(c: Option<f64>) -> String {
    match c {
        None => "singular".into(),
        Some(v) if v.is_nan() => "too large".into(),
        Some(v) => format!("{v:.2e}"),
    }
}

impl fmt::Display for DegreeStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}", self.title)?;
        writeln!(
            f,
            "the same waypoints and corridors at each degree; longest segment {} s; {} corridors",
            fixed(self.longest_segment, 2),
            self.corridors
        )?;
        for row in self.rows.iter().filter(|r| r.refused.is_some()) {
            writeln!(f)?;
            writeln!(f, "degree {}", row.degree)?;
            writeln!(f, "  not a degree this problem takes: {}", row.refused.as_deref().unwrap_or(""))?;
        }
        let rows: Vec<&DegreeRow> = self.rows.iter().filter(|r| r.refused.is_none()).collect();
        if rows.is_empty() {
            return Ok(());
        }
        writeln!(f)?;
        writeln!(f, "Conditioning: λ_max/λ_min of one segment's cost block (coefficients k..n, monomial")?;
        writeln!(
            f,
            "basis, τ in [0, 1] and raw t in [0, {} s]), and σ_max/σ_min of the",
            fixed(self.longest_segment, 2)
        )?;
        writeln!(
            f,
            "equilibrated KKT matrix of the waypoints and continuity (axis x) in the monomial basis"
        )?;
        writeln!(f, "and in the Legendre basis solved (its cost block is the identity, condition 1).")?;
        writeln!(f, "\"singular\": below 1e-16, lost in double precision.")?;
        if rows.iter().any(|r| r.condition_kkt_solved.is_some_and(f64::is_nan)) {
            writeln!(f, "\"too large\": above {} unknowns per axis, not computed.", KKT_CONDITION_MAX / 2)?;
        }
        writeln!(
            f,
            "{:<10}{:>6}{:>12}{:>12}{:>14}{:>14}",
            "", "free", "block τ", "block t", "KKT monomial", "KKT Legendre"
        )?;
        for r in &rows {
            writeln!(
                f,
                "{:<10}{:>6}{:>12}{:>12}{:>14}{:>14}",
                format!("degree {}", r.degree),
                r.free_coefficients,
                cond_cell(r.condition_scaled),
                cond_cell(r.condition_raw),
                cond_cell(r.condition_kkt_monomial),
                cond_cell(r.condition_kkt_solved)
            )?;
        }
        writeln!(f)?;
        writeln!(
            f,
            "Solutions (clarabel, Legendre basis): cost Σ∫‖x⁽⁴⁾‖² dt as solved, its change from the"
        )?;
        writeln!(
            f,
            "degree below (flat: within {} of the cost), and how far the cost re-evaluated from the",
            format_args!("{FLAT_TOL:.0e}")
        )?;
        writeln!(f, "monomial coefficients handed back is from it, relative (its power of ten: rounding)")?;
        writeln!(
            f,
            "{:<10}{:>8}{:>5}{:>17}{:>13}  {:<17}{:>10}",
            "", "status", "it", "cost", "change", "trend", "monomial"
        )?;
        for r in &rows {
            let name = format!("degree {}", r.degree);
            let Some(s) = &r.solution else {
                writeln!(f, "{name:<10}  {}: {}", r.outcome, r.status.trim_start_matches("no solution: "))?;
                continue;
            };
            writeln!(
                f,
                "{:<10}{:>8}{:>5}{:>17}{:>13}  {:<17}{:>10}",
                name,
                r.status,
                s.iterations,
                fixed(s.cost, 6).to_string(),
                s.change.map_or("".into(), |c| fixed(c, 6).to_string()),
                s.trend.as_deref().unwrap_or(""),
                decade((s.cost_monomial - s.cost).abs() / s.cost)
            )?;
        }
        writeln!(f)?;
        writeln!(f, "Checks of each solution (from its monomial coefficients)")?;
        writeln!(
            f,
            "{:<10}{:>15}{:>15}{:>13}{:>11}{:>13}{:>11}",
            "", "corridor [m]", "knot jump", "max ‖v‖", "at [s]", "max ‖a‖", "at [s]"
        )?;
        for r in &rows {
            let Some(s) = &r.solution else { continue };
            writeln!(
                f,
                "{:<10}{:>15}{:>15}{:>13}{:>11}{:>13}{:>11}",
                format!("degree {}", r.degree),
                fixed(s.corridor_violation, 6).to_string(),
                fixed(s.continuity_jump, 5).to_string(),
                fixed(s.peaks[0].value, 4).to_string(),
                fixed(s.peaks[0].time, 3).to_string(),
                fixed(s.peaks[1].value, 4).to_string(),
                fixed(s.peaks[1].time, 3).to_string()
            )?;
        }
        if !self.path_difference.is_empty() {
            writeln!(f)?;
            writeln!(f, "Largest distance between the paths of consecutive solved degrees [m]")?;
        }
        for (a, b, d) in &self.path_difference {
            writeln!(f, "  degree {a} to degree {b}: {}", fixed(*d, 6))?;
        }
        Ok(())
    }
}
