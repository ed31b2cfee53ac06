//! Boundary-value polynomials: find x(t) = a0 + a1 t + … + an t^n with prescribed position,
//! velocity, acceleration (and, if wanted, jerk) at t = 0 and t = T.
//!
//! With k conditions at each end there are 2k linear equations C a = b in 2k coefficients, so
//! the degree is 2k − 1: k = 2 gives a cubic, k = 3 the quintic of report §5.1, k = 4 a septic.
//! Row j of the top half of C is the j-th derivative of [1, t, …, t^n] at 0; the bottom half the
//! same at T.

use std::fmt;
use std::path::Path;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::data::{DataError, DataFile, require_finite};
use crate::fixed::{fixed, readable};

/// Why a boundary-value problem has no polynomial answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// The duration T [s] given: not finite or not positive.
    #[error("the duration must be finite and greater than 0 s, got {0}")]
    NonPositiveDuration(f64),
    /// The two ends give different numbers of conditions.
    #[error("both ends need the same number of conditions, got {start} at the start and {end} at the end")]
    MismatchedConditions {
        /// Conditions given at t = 0.
        start: usize,
        /// Conditions given at t = T.
        end: usize,
    },
    /// No condition at an end.
    #[error("at least one condition (the position) is needed at each end")]
    NoConditions,
    /// A boundary condition is NaN or infinite (its value).
    #[error("a boundary condition is not finite: {0}")]
    NotFinite(f64),
    /// C is singular (numerically) for this T [s].
    #[error("the constraint matrix is singular for T = {0} s (the problem is too badly scaled to solve)")]
    Singular(f64),
}

/// A polynomial in t with coefficients in ascending powers: `coefficients[i]` multiplies t^i.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Polynomial {
    /// `coefficients[i]` multiplies t^i.
    pub coefficients: Vec<f64>,
}

impl Polynomial {
    /// The highest power (0 for a constant or an empty polynomial).
    pub fn degree(&self) -> usize {
        self.coefficients.len().saturating_sub(1)
    }

    /// The value at `t` (Horner's rule).
    pub fn eval(&self, t: f64) -> f64 {
        self.coefficients.iter().rev().fold(0.0, |acc, &a| acc * t + a)
    }

    /// The `order`-th derivative as a polynomial of its own.
    pub fn derivative(&self, order: usize) -> Polynomial {
        let coefficients = self
            .coefficients
            .iter()
            .enumerate()
            .skip(order)
            .map(|(i, &a)| a * falling_factorial(i, order))
            .collect();
        Polynomial { coefficients }
    }

    /// The largest |value| on [t0, t1] and where it is reached (the first place, on ties).
    /// Candidates are the two ends and every root of the derivative inside the interval.
    ///
    /// **Task** `quintic_peak` (`scripts/task.sh start quintic_peak`). `self` is a polynomial in
    /// t [s] (one derivative of the trajectory: a velocity, an acceleration, a jerk), `t0 ≤ t1`
    /// [s] the interval. Return `(t, value)`: the place t in [t0, t1] where |p(t)| is largest and
    /// the signed value p(t) there (a peak below zero stays negative). A smooth p is largest in
    /// magnitude either at an end of the interval or where its slope p′ is zero: the candidates
    /// are t0, t1 and the roots of `self.derivative(1)` in [t0, t1] (`roots_on` finds them).
    /// Compare the candidates from the earliest on and keep the first of equal magnitudes: a later
    /// one wins only when |p| there is larger by more than 10⁻¹² (the jerk of a rest-to-rest
    /// quintic is as large at t = T as at t = 0, and the answer is t = 0). A constant (or an
    /// empty polynomial, which is 0) peaks at t0. Checked by `tests/tasks/trajectory.rs` and the
    /// answer's "Peaks over [0, T]".
    pub fn max_abs_on(&self, t0: f64, t1: f64) -> (f64, f64) {
        let slope = self.derivative(1);
        let mut candidates = vec![t0, t1];
        candidates.extend(roots_on(&slope, t0, t1));
        candidates.sort_by(f64::total_cmp);
        let mut best = (t0, self.eval(t0));
        for t in candidates {
            let v = self.eval(t);
            if v.abs() > best.1.abs() + 1e-12 {
                best = (t, v);
            }
        }
        best
    }
}

/// i · (i−1) · … · (i−k+1): the factor d^k/dt^k t^i = i!/(i−k)! t^(i−k) brings down.
fn falling_factorial(i: usize, k: usize) -> f64 {
    (0..k).map(|j| (i - j) as f64).product()
}

/// Roots of `p` in [t0, t1]: sign changes on a fine grid, each refined by bisection to
/// machine precision. Enough for the low-degree polynomials of this chapter.
fn roots_on(p: &Polynomial, t0: f64, t1: f64) -> Vec<f64> {
    const STEPS: usize = 4096;
    let mut roots = Vec::new();
    let at = |i: usize| t0 + (t1 - t0) * i as f64 / STEPS as f64;
    for i in 0..STEPS {
        let (mut a, mut b) = (at(i), at(i + 1));
        let (fa, fb) = (p.eval(a), p.eval(b));
        if fa == 0.0 {
            roots.push(a);
            continue;
        }
        if fa.signum() == fb.signum() {
            continue;
        }
        let mut fa = fa;
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            let fm = p.eval(m);
            if fm == 0.0 {
                a = m;
                b = m;
                break;
            }
            if fm.signum() == fa.signum() {
                a = m;
                fa = fm;
            } else {
                b = m;
            }
        }
        roots.push(0.5 * (a + b));
    }
    roots
}

// ANCHOR: constraint_matrix
/// The 2k × 2k matrix C of the linear system C a = b, for k conditions at each end of [0, T].
///
/// **Task** `quintic_constraints` (`scripts/task.sh start quintic_constraints`). Return C for
/// `conditions_per_end` = k conditions at each end (position, velocity, acceleration, … : the
/// derivatives of order 0 to k − 1) and the duration `duration` T [s], for the polynomial
/// x(t) = a₀ + a₁ t + … + a₂ₖ₋₁ t^(2k−1). Row j < k says x⁽ʲ⁾(0) = start[j]; row k + j says
/// x⁽ʲ⁾(T) = end[j]. Column i holds what a_i contributes: the j-th derivative of t^i is
/// i (i − 1) … (i − j + 1) t^(i − j), and 0 when j > i (then t^i has no such term; in particular
/// 0⁰ = 1, so at t = 0 only the entry i = j is non-zero). No errors: k ≥ 1 and T > 0 are
/// checked by the caller. The quintic (k = 3) solves C a = b with it, so your matrix is the one
/// the answer prints and its coefficients come from it. Checked by `tests/tasks/trajectory.rs`
/// and the pinned answer of §5.1.
pub fn constraint_matrix(conditions_per_end: usize, duration: f64) -> DMatrix<f64> {
    let n = 2 * conditions_per_end;
    DMatrix::from_fn(n, n, |row, col| {
        let (order, t) =
            if row < conditions_per_end { (row, 0.0) } else { (row - conditions_per_end, duration) };
        if col < order { 0.0 } else { falling_factorial(col, order) * t.powi((col - order) as i32) }
    })
}
// ANCHOR_END: constraint_matrix

// ANCHOR: boundary_value_polynomial_signature
/// The polynomial with `start[j]` and `end[j]` as its j-th derivative at t = 0 and t = T.
/// `start` and `end` list position first, then velocity, acceleration, … .
///
/// ```
/// use uas::trajectory::boundary_value_polynomial;
///
/// // report §5.1: rest to rest, from 0 to 1 in T = 1 s: x(t) = 10t³ − 15t⁴ + 6t⁵
/// let x = boundary_value_polynomial(&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], 1.0)?;
/// for (a, want) in x.coefficients.iter().zip([0.0, 0.0, 0.0, 10.0, -15.0, 6.0]) {
///     assert!((a - want).abs() < 1e-9);
/// }
/// assert!((x.eval(0.5) - 0.5).abs() < 1e-12);
/// assert!(x.derivative(1).eval(1.0).abs() < 1e-9);
/// # Ok::<(), uas::trajectory::TrajectoryError>(())
/// ```
pub fn boundary_value_polynomial(
    start: &[f64],
    end: &[f64],
    duration: f64,
) -> Result<Polynomial, TrajectoryError> {
    // ANCHOR_END: boundary_value_polynomial_signature
    linear_system(start, end, duration)?;
    // Solved in normalised time τ = t/T: the j-th derivative in τ is T^j times the one in t, the
    // matrix is C at T = 1 (small whole numbers), and a_i = ã_i / T^i. An exact answer then comes
    // out exact: C at T = 2 left a1 = 2.7e-15 of round-off where the answer is 0. At T = 1 this is
    // C a = b itself.
    let in_tau = |values: &[f64]| -> Vec<f64> {
        values.iter().enumerate().map(|(j, v)| v * duration.powi(j as i32)).collect()
    };
    let (start_tau, end_tau) = (in_tau(start), in_tau(end));
    if start_tau.iter().chain(&end_tau).any(|v| !v.is_finite()) {
        return Err(TrajectoryError::Singular(duration));
    }
    let (c, b) = linear_system(&start_tau, &end_tau, 1.0)?;
    let a = c.lu().solve(&b).ok_or(TrajectoryError::Singular(duration))?;
    let coefficients: Vec<f64> = a.iter().enumerate().map(|(i, a)| a / duration.powi(i as i32)).collect();
    if coefficients.iter().any(|v| !v.is_finite()) {
        return Err(TrajectoryError::Singular(duration));
    }
    Ok(Polynomial { coefficients })
}

/// The checked conditions as the linear system C a = b that [`boundary_value_polynomial`] solves.
fn linear_system(
    start: &[f64],
    end: &[f64],
    duration: f64,
) -> Result<(DMatrix<f64>, DVector<f64>), TrajectoryError> {
    if !(duration.is_finite() && duration > 0.0) {
        return Err(TrajectoryError::NonPositiveDuration(duration));
    }
    if start.len() != end.len() {
        return Err(TrajectoryError::MismatchedConditions { start: start.len(), end: end.len() });
    }
    if start.is_empty() {
        return Err(TrajectoryError::NoConditions);
    }
    if let Some(&bad) = start.iter().chain(end).find(|v| !v.is_finite()) {
        return Err(TrajectoryError::NotFinite(bad));
    }
    let c = constraint_matrix(start.len(), duration);
    let b = DVector::from_iterator(2 * start.len(), start.iter().chain(end).copied());
    Ok((c, b))
}

/// Position and derivatives at one end of the interval, as an exercise file gives them.
/// Omitted derivatives are not constrained; both ends must give the same ones.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EndState {
    /// x [m].
    pub position: f64,
    /// ẋ [m/s]; `None`: free.
    pub velocity: Option<f64>,
    /// ẍ [m/s²]; `None`: free.
    pub acceleration: Option<f64>,
    /// x⁽³⁾ [m/s³]; `None`: free.
    pub jerk: Option<f64>,
}

const DERIVATIVE_NAMES: [&str; 4] = ["position", "velocity", "acceleration", "jerk"];

impl EndState {
    /// All four conditions in order [x, ẋ, ẍ, x⃛], `None` where one is not given (the check of
    /// [`PolynomialProblem::load`] refuses a condition given above a missing one).
    fn conditions(&self) -> Vec<Option<f64>> {
        vec![Some(self.position), self.velocity, self.acceleration, self.jerk]
    }
}

/// A boundary-value problem as `examples/data/quintic.toml` states it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PolynomialProblem {
    /// T in seconds.
    pub duration: f64,
    /// The conditions at t = 0.
    pub start: EndState,
    /// The conditions at t = T.
    pub end: EndState,
}

impl PolynomialProblem {
    /// Reads and checks a problem file; every mistake is reported with its line.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let problem: PolynomialProblem = file.parse()?;
        problem.check(&file)?;
        Ok(problem)
    }

    fn check(&self, file: &DataFile) -> Result<(), DataError> {
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(file.error(
                "duration",
                format!("expected a duration in seconds greater than 0, found {}", self.duration),
            ));
        }
        for (end_name, end) in [("start", &self.start), ("end", &self.end)] {
            let mut gap: Option<&str> = None;
            for (name, value) in DERIVATIVE_NAMES.iter().zip(end.conditions()) {
                match (value, gap) {
                    (None, None) => gap = Some(name),
                    (Some(_), Some(missing)) => {
                        return Err(file.error(
                            &format!("{end_name}.{name}"),
                            format!("`{name}` is given but `{missing}` is not; give every derivative below the highest one"),
                        ))
                    }
                    (Some(v), None) => {
                        require_finite(file, &format!("{end_name}.{name}"), v)?;
                    }
                    (None, Some(_)) => {}
                }
            }
        }
        let (s, e) = (self.start_conditions().len(), self.end_conditions().len());
        if s != e {
            let name = DERIVATIVE_NAMES[s.min(e)];
            let (longer, shorter) = if s > e { ("start", "end") } else { ("end", "start") };
            return Err(file.error(
                &format!("{longer}.{name}"),
                format!(
                    "`{longer}` gives {name} but `{shorter}` does not; both ends need the same conditions"
                ),
            ));
        }
        Ok(())
    }

    /// The start's conditions in order [x, ẋ, ẍ, …], stopping at the first one not given.
    pub fn start_conditions(&self) -> Vec<f64> {
        self.start.conditions().into_iter().map_while(|v| v).collect()
    }

    /// The end's conditions in order [x, ẋ, ẍ, …], stopping at the first one not given.
    pub fn end_conditions(&self) -> Vec<f64> {
        self.end.conditions().into_iter().map_while(|v| v).collect()
    }

    /// Solves the problem through [`boundary_value_polynomial`] (the function the book names, so
    /// a student's own version of it is what the answer key checks) and checks the answer
    /// against every condition.
    pub fn solve(&self) -> Result<BoundaryValueSolution, TrajectoryError> {
        let (start, end) = (self.start_conditions(), self.end_conditions());
        let (c, b) = linear_system(&start, &end, self.duration)?;
        let polynomial = boundary_value_polynomial(&start, &end, self.duration)?;
        let k = start.len();
        let boundary_check = (0..2 * k)
            .map(|row| {
                let (order, t) = if row < k { (row, 0.0) } else { (row - k, self.duration) };
                let achieved = polynomial.derivative(order).eval(t);
                BoundaryCheck {
                    derivative: order,
                    at_end: row >= k,
                    wanted: b[row],
                    achieved,
                    error: achieved - b[row],
                }
            })
            .collect();
        let peaks = (1..k.min(3) + 1)
            .filter(|&order| order < polynomial.coefficients.len())
            .map(|order| {
                let (t, value) = polynomial.derivative(order).max_abs_on(0.0, self.duration);
                Peak { derivative: order, t, value }
            })
            .collect();
        Ok(BoundaryValueSolution {
            duration: self.duration,
            constraint_matrix: c.row_iter().map(|r| r.iter().copied().collect()).collect(),
            rhs: b.iter().copied().collect(),
            polynomial,
            boundary_check,
            peaks,
        })
    }
}

/// One condition of the problem, re-evaluated on the solved polynomial.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundaryCheck {
    /// The order k of the derivative (0: position).
    pub derivative: usize,
    /// false: at t = 0; true: at t = T.
    pub at_end: bool,
    /// The value the problem asks for.
    pub wanted: f64,
    /// The solved polynomial's value.
    pub achieved: f64,
    /// achieved − wanted.
    pub error: f64,
}

/// The largest |d^k x/dt^k| over [0, T] and where it occurs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Peak {
    /// The order k of the derivative (0: position).
    pub derivative: usize,
    /// Where it occurs [s].
    pub t: f64,
    /// d^k x/dt^k there (signed).
    pub value: f64,
}

/// Everything the §5.1 page shows: the system C a = b, its solution and the checks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundaryValueSolution {
    /// T [s].
    pub duration: f64,
    /// C, one row per condition.
    pub constraint_matrix: Vec<Vec<f64>>,
    /// b, the conditions' values.
    pub rhs: Vec<f64>,
    /// The solution a of C a = b.
    pub polynomial: Polynomial,
    /// Every condition re-evaluated on the polynomial.
    pub boundary_check: Vec<BoundaryCheck>,
    /// The peak of each derivative over [0, T].
    pub peaks: Vec<Peak>,
}

/// `x`, `ẋ`, `ẍ`, then `x⁽³⁾`, … : how the page names the derivatives.
pub fn derivative_symbol(order: usize) -> String {
    match order {
        0 => "x".into(),
        1 => "ẋ".into(),
        2 => "ẍ".into(),
        n => format!("x⁽{}⁾", superscript(n)),
    }
}

impl BoundaryValueSolution {
    fn condition_name(&self, derivative: usize, at_end: bool) -> String {
        let t = if at_end { "T".to_string() } else { "0".to_string() };
        format!("{}({t})", derivative_symbol(derivative))
    }
}

impl fmt::Display for BoundaryValueSolution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.rhs.len();
        writeln!(f, "Polynomial of degree {} over T = {} s", n - 1, readable(self.duration, 6))?;
        writeln!(f)?;
        writeln!(f, "Constraint system C a = b")?;
        write!(f, "{:>8}", "row")?;
        for i in 0..n {
            write!(f, "{:>10}", format!("a{i}"))?;
        }
        writeln!(f, " | {:>10}", "b")?;
        for (row, (c_row, b)) in self.constraint_matrix.iter().zip(&self.rhs).enumerate() {
            let check = &self.boundary_check[row];
            write!(f, "{:>8}", self.condition_name(check.derivative, check.at_end))?;
            for v in c_row {
                write!(f, " {:>9}", readable(*v, 3))?;
            }
            writeln!(f, " | {:>10}", readable(*b, 3))?;
        }
        writeln!(f)?;
        writeln!(f, "Coefficients a = C⁻¹ b")?;
        for (i, a) in self.polynomial.coefficients.iter().enumerate() {
            writeln!(f, "  a{i} = {:>12}", readable(*a, 6))?;
        }
        writeln!(f)?;
        writeln!(f, "Boundary check (the polynomial evaluated at both ends)")?;
        writeln!(f, "{:>8} {:>12} {:>12} {:>12}", "", "wanted", "achieved", "error")?;
        for c in &self.boundary_check {
            writeln!(
                f,
                "{:>8} {:>12} {:>12} {:>12}",
                self.condition_name(c.derivative, c.at_end),
                fixed(c.wanted, 6),
                fixed(c.achieved, 6),
                fixed(c.error, 9)
            )?;
        }
        if !self.peaks.is_empty() {
            writeln!(f)?;
            writeln!(f, "Peaks over [0, T]")?;
            for p in &self.peaks {
                writeln!(
                    f,
                    "  max |{}| = {} at t = {} s",
                    derivative_symbol(p.derivative),
                    fixed(p.value.abs(), 6),
                    fixed(p.t, 6)
                )?;
            }
        }
        Ok(())
    }
}

/// `12` → `¹²`, for derivative orders in printed names.
fn superscript(n: usize) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    n.to_string().chars().map(|c| DIGITS[c.to_digit(10).unwrap_or(0) as usize]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_of_cubic() {
        let p = Polynomial { coefficients: vec![1.0, 2.0, 3.0, 4.0] };
        assert_eq!(p.derivative(1).coefficients, vec![2.0, 6.0, 12.0]);
        assert_eq!(p.derivative(2).coefficients, vec![6.0, 24.0]);
        assert_eq!(p.derivative(4).coefficients, Vec::<f64>::new());
        assert_eq!(p.eval(2.0), 1.0 + 4.0 + 12.0 + 32.0);
    }

    #[test]
    fn matrix_matches_report_layout_at_t1() {
        let c = constraint_matrix(3, 1.0);
        let rows: Vec<Vec<f64>> = c.row_iter().map(|r| r.iter().copied().collect()).collect();
        assert_eq!(rows[2], vec![0.0, 0.0, 2.0, 0.0, 0.0, 0.0]);
        assert_eq!(rows[5], vec![0.0, 0.0, 2.0, 6.0, 12.0, 20.0]);
    }

    /// Solved in normalised time, the coefficients that are 0 come out 0 for any T (solved with
    /// C(2) directly, a1 came out 2.7e-15 here).
    #[test]
    fn rest_to_rest_over_two_seconds_has_exact_zeros() {
        let p = boundary_value_polynomial(&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], 2.0).unwrap();
        assert_eq!(p.coefficients[..3], [0.0, 0.0, 0.0]);
        for (a, want) in p.coefficients[3..].iter().zip([10.0 / 8.0, -15.0 / 16.0, 6.0 / 32.0]) {
            assert!((a - want).abs() < 1e-12, "a = {a}, want {want}");
        }
    }

    #[test]
    fn rejects_bad_problems() {
        assert_eq!(
            boundary_value_polynomial(&[0.0], &[1.0], 0.0),
            Err(TrajectoryError::NonPositiveDuration(0.0))
        );
        assert!(matches!(
            boundary_value_polynomial(&[0.0, 0.0], &[1.0], 1.0),
            Err(TrajectoryError::MismatchedConditions { start: 2, end: 1 })
        ));
        assert_eq!(boundary_value_polynomial(&[], &[], 1.0), Err(TrajectoryError::NoConditions));
        assert!(matches!(
            boundary_value_polynomial(&[f64::NAN], &[1.0], 1.0),
            Err(TrajectoryError::NotFinite(_))
        ));
    }
}
