//! B-splines (report §5.2): the Cox–de Boor recursion for any degree and knot vector, curves
//! and their derivatives, and the recursion tree of one basis function printed step by step.
//!
//! Degree p is what the code counts; the report (after its reference) counts the *order*
//! d = p + 1, so its B_{k,1} is our degree-0 box function. With knots u_0 ≤ … ≤ u_m and n + 1
//! control points, m = n + p + 1, and the curve is defined on [u_p, u_{n+1}].
//!
//! Two rules make the recursion total: a term whose denominator is 0 (repeated knots) counts
//! as 0, and the degree-0 functions are half-open [u_k, u_{k+1}) except the last non-empty
//! interval, which is closed, so that the basis sums to 1 at the right end of the range too.

use std::fmt;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::data::{DataError, DataFile};
use crate::fixed::fixed;

/// A knot vector or control polygon that cannot define a B-spline.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BSplineError {
    /// A knot is NaN or infinite.
    #[error("knot {index} is {value}, which is not a finite number")]
    NotFinite {
        /// Which knot.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A knot is smaller than the one before it.
    #[error("the knots must not decrease, but knot {index} = {value} follows {previous}")]
    Decreasing {
        /// Which knot.
        index: usize,
        /// Its value.
        value: f64,
        /// The knot before it.
        previous: f64,
    },
    /// No control point at all (the knots cannot be the problem then).
    #[error("a B-spline needs at least one control point, got none")]
    NoControlPoints,
    /// The number of knots does not fit the degree and the control points.
    #[error("degree {degree} with {points} control points needs {needed} knots, got {knots}")]
    KnotCount {
        /// The degree p.
        degree: usize,
        /// The number of control points n + 1.
        points: usize,
        /// The knots they need: n + p + 2.
        needed: usize,
        /// The knots given.
        knots: usize,
    },
    /// Control points of different dimensions.
    #[error(
        "control points must all have the same dimension, point {index} has {found}, expected {expected}"
    )]
    Dimension {
        /// Which control point.
        index: usize,
        /// Its dimension.
        found: usize,
        /// The first point's dimension.
        expected: usize,
    },
    /// A control point has a coordinate that is NaN or infinite.
    #[error("control point {index} has a coordinate that is not a finite number ({value})")]
    PointNotFinite {
        /// Which control point.
        index: usize,
        /// The coordinate that is not finite.
        value: f64,
    },
    /// The valid range [u_p, u_(n+1)] (its two ends) is empty.
    #[error("the valid range [u_p, u_(n+1)] = [{0}, {1}] is empty: too many repeated knots")]
    EmptyRange(f64, f64),
}

fn check_knots(knots: &[f64]) -> Result<(), BSplineError> {
    for (index, &value) in knots.iter().enumerate() {
        if !value.is_finite() {
            return Err(BSplineError::NotFinite { index, value });
        }
        if index > 0 && value < knots[index - 1] {
            return Err(BSplineError::Decreasing { index, value, previous: knots[index - 1] });
        }
    }
    Ok(())
}

/// a / b with 0/0 (and any x/0, which only ever multiplies a zero basis function) taken as 0.
fn ratio(a: f64, b: f64) -> f64 {
    if b == 0.0 { 0.0 } else { a / b }
}

// ANCHOR: basis
/// N_{k,p}(u): the k-th B-spline basis function of degree p on `knots` (Cox–de Boor).
///
/// **Task** `bspline_basis` (`scripts/task.sh start bspline_basis`). Return
/// - for degree 0: 1 when u_k ≤ u < u_(k+1), else 0; the last non-empty knot interval is closed,
///   so that u = u_max belongs to it;
/// - for degree p > 0: (u − u_k)/(u_(k+p) − u_k) · N_(k,p−1)(u)
///   + (u_(k+p+1) − u)/(u_(k+p+1) − u_(k+1)) · N_(k+1,p−1)(u), where a ratio whose denominator is
///   0 (repeated knots) counts as 0;
/// - 0 when no such function exists on these knots (k + p + 1 ≥ the number of knots).
///
/// The knots are finite and non-decreasing (the callers check). Checked by
/// `tests/tasks/trajectory.rs` and the B-spline page's pinned answer.
pub fn basis(knots: &[f64], k: usize, degree: usize, u: f64) -> f64 {
    if k + degree + 1 >= knots.len() {
        return 0.0;
    }
    if degree == 0 {
        let (a, b) = (knots[k], knots[k + 1]);
        // The last non-empty interval is closed: u = u_max belongs to it.
        let last = knots.iter().rposition(|&v| v < knots[knots.len() - 1]) == Some(k);
        return if (a <= u && u < b) || (last && u == b) { 1.0 } else { 0.0 };
    }
    let left = ratio(u - knots[k], knots[k + degree] - knots[k]);
    let right = ratio(knots[k + degree + 1] - u, knots[k + degree + 1] - knots[k + 1]);
    left * basis(knots, k, degree - 1, u) + right * basis(knots, k + 1, degree - 1, u)
}
// ANCHOR_END: basis

/// d/du N_{k,p}(u) = p/(u_{k+p} − u_k) N_{k,p−1} − p/(u_{k+p+1} − u_{k+1}) N_{k+1,p−1}, and the
/// `order`-th derivative by applying the same rule again.
pub fn basis_derivative(knots: &[f64], k: usize, degree: usize, order: usize, u: f64) -> f64 {
    if order == 0 {
        return basis(knots, k, degree, u);
    }
    if degree == 0 || k + degree + 1 >= knots.len() {
        return 0.0;
    }
    let p = degree as f64;
    let left = ratio(p, knots[k + degree] - knots[k]);
    let right = ratio(p, knots[k + degree + 1] - knots[k + 1]);
    left * basis_derivative(knots, k, degree - 1, order - 1, u)
        - right * basis_derivative(knots, k + 1, degree - 1, order - 1, u)
}

/// A B-spline curve P(u) = Σ p_k N_{k,p}(u) with control points of any dimension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BSpline {
    /// The degree p (the report's order d is p + 1).
    pub degree: usize,
    /// The knots u_0 ≤ u_1 ≤ …, n + p + 2 of them.
    pub knots: Vec<f64>,
    /// The control points p_k, all of one dimension.
    pub control_points: Vec<Vec<f64>>,
}

impl BSpline {
    /// Checks that knots and control points fit together (m + 1 = n + p + 2 knots, no decrease).
    pub fn new(degree: usize, knots: Vec<f64>, control_points: Vec<Vec<f64>>) -> Result<Self, BSplineError> {
        check_knots(&knots)?;
        if control_points.is_empty() {
            return Err(BSplineError::NoControlPoints);
        }
        let needed = control_points.len() + degree + 1;
        if knots.len() != needed {
            return Err(BSplineError::KnotCount {
                degree,
                points: control_points.len(),
                needed,
                knots: knots.len(),
            });
        }
        let expected = control_points[0].len();
        for (index, p) in control_points.iter().enumerate() {
            if p.len() != expected {
                return Err(BSplineError::Dimension { index, found: p.len(), expected });
            }
            if let Some(&value) = p.iter().find(|v| !v.is_finite()) {
                return Err(BSplineError::PointNotFinite { index, value });
            }
        }
        let spline = Self { degree, knots, control_points };
        let (a, b) = spline.valid_range();
        if a >= b {
            return Err(BSplineError::EmptyRange(a, b));
        }
        Ok(spline)
    }

    /// [u_p, u_{n+1}]: where the basis functions sum to 1 and the curve is defined.
    pub fn valid_range(&self) -> (f64, f64) {
        (self.knots[self.degree], self.knots[self.control_points.len()])
    }

    /// The `order`-th derivative of P at u (order 0: the point itself).
    ///
    /// **Task** `bspline_point` (`scripts/task.sh start bspline_point`). The curve is the weighted
    /// sum P(u) = Σ_k N_{k,p}(u) p_k of its control points `self.control_points` (p_0 … p_n, all
    /// of one dimension, at least one), the weights the basis functions of degree p =
    /// `self.degree` on `self.knots`; its `order`-th derivative is the same sum with the basis
    /// functions' derivatives, [`basis_derivative`]`(knots, k, p, order, u)` (order 0: [`basis`]
    /// itself). Return that sum, a vector of the control points' dimension: component i is
    /// Σ_k N⁽ᵒʳᵈᵉʳ⁾_{k,p}(u) · p_k[i]. Every control point takes part, those whose basis function is
    /// 0 at u included (they add nothing); u outside the valid range is not refused (the sum is
    /// then no longer a weighted mean). No errors. Checked by `tests/tasks/trajectory.rs` and the
    /// P(u) column of the answer of §5.2.
    pub fn eval_derivative(&self, order: usize, u: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.control_points[0].len()];
        for (k, p) in self.control_points.iter().enumerate() {
            let b = basis_derivative(&self.knots, k, self.degree, order, u);
            for (o, c) in out.iter_mut().zip(p) {
                *o += b * c;
            }
        }
        out
    }

    /// P(u).
    pub fn eval(&self, u: f64) -> Vec<f64> {
        self.eval_derivative(0, u)
    }
}

/// One factor on an edge of the recursion tree: (u − a)/(b − a) (`rising`) or (b − u)/(b − c).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Weight {
    /// true: (u − offset)/denominator; false: (offset − u)/denominator.
    pub rising: bool,
    /// The knot in the numerator: u − offset or offset − u.
    pub offset: f64,
    /// 0 means the term is dropped (0/0 := 0).
    pub denominator: f64,
}

impl fmt::Display for Weight {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.denominator == 0.0 {
            return write!(f, "0 (0/0 := 0)");
        }
        let a = fixed(self.offset, 2);
        let d = fixed(self.denominator, 2);
        if self.rising { write!(f, "(u − {a})/{d}") } else { write!(f, "({a} − u)/{d}") }
    }
}

/// B_{k,d} in the report's notation (d = order = degree + 1) and how it splits.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecursionNode {
    /// k in B_{k,d}.
    pub index: usize,
    /// The report's order d; the degree is d − 1.
    pub order: usize,
    /// Where this function is non-zero: [u_k, u_{k+d}).
    pub support: [f64; 2],
    /// Empty for order 1 (the box function); otherwise the two weighted children.
    pub children: Vec<(Weight, RecursionNode)>,
}

impl RecursionNode {
    /// "B_{k,d}", as the tree prints it.
    pub fn name(&self) -> String {
        format!("B_{{{},{}}}", self.index, self.order)
    }
}

/// The Cox–de Boor expansion of B_{k,d} (report notation, d = order) down to the box functions.
pub fn recursion_tree(knots: &[f64], index: usize, order: usize) -> RecursionNode {
    let support = [knots[index], knots[(index + order).min(knots.len() - 1)]];
    let mut children = Vec::new();
    if order > 1 {
        let (d, k) = (order, index);
        let left = Weight { rising: true, offset: knots[k], denominator: knots[k + d - 1] - knots[k] };
        let right = Weight { rising: false, offset: knots[k + d], denominator: knots[k + d] - knots[k + 1] };
        children.push((left, recursion_tree(knots, k, d - 1)));
        children.push((right, recursion_tree(knots, k + 1, d - 1)));
    }
    RecursionNode { index, order, support, children }
}

/// One printed row of a recursion tree: the text as the answer prints it, and which function
/// B_{k,d} the row stands for, `depth` levels below the root.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TreeRow {
    /// The row as printed, branch characters and weight included.
    pub text: String,
    /// k of the row's B_{k,d}.
    pub index: usize,
    /// d of the row's B_{k,d}.
    pub order: usize,
    /// 0 for the root.
    pub depth: usize,
    /// Where B_{k,d} is non-zero: [u_k, u_{k+d}).
    pub support: [f64; 2],
}

/// The rows of a recursion tree, root first, depth first: what the answer prints, and what the
/// book's B-spline explorer steps through.
pub fn tree_rows(root: &RecursionNode) -> Vec<TreeRow> {
    let mut rows = vec![TreeRow {
        text: format!("{}(u)", root.name()),
        index: root.index,
        order: root.order,
        depth: 0,
        support: root.support,
    }];
    push_rows(&mut rows, root, "", 1);
    rows
}

fn push_rows(rows: &mut Vec<TreeRow>, node: &RecursionNode, prefix: &str, depth: usize) {
    for (i, (weight, child)) in node.children.iter().enumerate() {
        let last = i + 1 == node.children.len();
        let (branch, more) = if last { ("╰─ ", "   ") } else { ("├─ ", "│  ") };
        let what = if child.order == 1 {
            format!(
                "{}(u) = 1 on [{}, {})",
                child.name(),
                fixed(child.support[0], 2),
                fixed(child.support[1], 2)
            )
        } else {
            format!("{}(u)", child.name())
        };
        let text = format!("{prefix}{branch}{weight} · {what}");
        rows.push(TreeRow { text, index: child.index, order: child.order, depth, support: child.support });
        push_rows(rows, child, &format!("{prefix}{more}"), depth + 1);
    }
}

/// One row of the table of P(u) over the valid range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveSample {
    /// The parameter u.
    pub u: f64,
    /// N_{k,p}(u) for every k.
    pub basis: Vec<f64>,
    /// P(u).
    pub point: Vec<f64>,
}

/// Everything the §5.2 page shows for the report's example.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BSplineExample {
    /// The report's spline.
    pub spline: BSpline,
    /// [u_p, u_(n+1)]: where the basis sums to 1.
    pub valid_range: [f64; 2],
    /// The expansion of every basis function the curve uses.
    pub trees: Vec<RecursionNode>,
    /// The rows of the P(u) table.
    pub samples: Vec<CurveSample>,
    /// P at the left end of the range if the box functions were closed on both sides, as the
    /// report writes them (the sum of the basis there, and the point it gives).
    pub closed_interval_sum: f64,
    /// The point those closed box functions give.
    pub closed_interval_point: Vec<f64>,
}

/// The box function the report writes: 1 on the closed interval [u_k, u_{k+1}].
fn closed_basis(knots: &[f64], k: usize, degree: usize, u: f64) -> f64 {
    if degree == 0 {
        return if knots[k] <= u && u <= knots[k + 1] && knots[k] < knots[k + 1] { 1.0 } else { 0.0 };
    }
    let left = ratio(u - knots[k], knots[k + degree] - knots[k]);
    let right = ratio(knots[k + degree + 1] - u, knots[k + degree + 1] - knots[k + 1]);
    left * closed_basis(knots, k, degree - 1, u) + right * closed_basis(knots, k + 1, degree - 1, u)
}

// ANCHOR: entry
/// Report §5.2: the curve with control points `points`, degree `degree` and `knots`, its
/// recursion trees, P(u) at `samples` + 1 evenly spaced u over the valid range, and what the
/// report's closed box functions would give at the start of that range.
pub fn bspline_example(
    degree: usize,
    knots: Vec<f64>,
    points: Vec<Vec<f64>>,
    samples: usize,
) -> Result<BSplineExample, BSplineError> {
    let spline = BSpline::new(degree, knots, points)?;
    let (a, b) = spline.valid_range();
    let n = spline.control_points.len();
    let trees = (0..n).map(|k| recursion_tree(&spline.knots, k, degree + 1)).collect();
    let samples = (0..=samples.max(1))
        .map(|i| {
            let u = a + (b - a) * i as f64 / samples.max(1) as f64;
            let basis = (0..n).map(|k| basis(&spline.knots, k, degree, u)).collect();
            CurveSample { u, basis, point: spline.eval(u) }
        })
        .collect();
    let closed: Vec<f64> = (0..n).map(|k| closed_basis(&spline.knots, k, degree, a)).collect();
    let mut closed_point = vec![0.0; spline.control_points[0].len()];
    for (w, p) in closed.iter().zip(&spline.control_points) {
        for (o, c) in closed_point.iter_mut().zip(p) {
            *o += w * c;
        }
    }
    Ok(BSplineExample {
        valid_range: [a, b],
        trees,
        samples,
        closed_interval_sum: closed.iter().sum(),
        closed_interval_point: closed_point,
        spline,
    })
}
// ANCHOR_END: entry

fn point_text(p: &[f64]) -> String {
    let parts: Vec<String> = p.iter().map(|v| fixed(*v, 4).to_string()).collect();
    format!("({})", parts.join(", "))
}

impl fmt::Display for BSplineExample {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = &self.spline;
        let knots: Vec<String> = s.knots.iter().map(|k| fixed(*k, 2).to_string()).collect();
        writeln!(
            f,
            "B-spline of degree {} (order {}), {} control points",
            s.degree,
            s.degree + 1,
            s.control_points.len()
        )?;
        writeln!(f, "knots [{}]", knots.join(", "))?;
        for (k, p) in s.control_points.iter().enumerate() {
            writeln!(f, "  p{k} = {}", point_text(p))?;
        }
        writeln!(
            f,
            "valid range u in [{}, {}]",
            fixed(self.valid_range[0], 2),
            fixed(self.valid_range[1], 2)
        )?;
        writeln!(f)?;
        writeln!(f, "Cox–de Boor recursion (report notation B_{{k,d}}, d = order = degree + 1)")?;
        for row in self.trees.iter().flat_map(tree_rows) {
            writeln!(f, "{}", row.text)?;
        }
        writeln!(f)?;
        write!(f, "{:>8}", "u")?;
        for k in 0..s.control_points.len() {
            write!(f, "{:>10}", format!("B_{{{k},{}}}", s.degree + 1))?;
        }
        writeln!(f, "{:>10}  P(u)", "sum")?;
        for row in &self.samples {
            write!(f, "{:>8}", fixed(row.u, 4))?;
            for b in &row.basis {
                write!(f, "{:>10}", fixed(*b, 4))?;
            }
            writeln!(f, "{:>10}  {}", fixed(row.basis.iter().sum(), 4), point_text(&row.point))?;
        }
        writeln!(f)?;
        writeln!(
            f,
            "With box functions closed on both ends (as the report writes B_{{k,1}}), at u = {}:",
            fixed(self.valid_range[0], 2)
        )?;
        writeln!(
            f,
            "  sum of the basis = {}, P = {}",
            fixed(self.closed_interval_sum, 4),
            point_text(&self.closed_interval_point)
        )?;
        Ok(())
    }
}

/// One spline as a data file gives it: degree (not order), knots, 2D control points.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SplineData {
    /// The degree p (not the report's order d = p + 1).
    pub degree: usize,
    /// The knots, non-decreasing.
    pub knots: Vec<f64>,
    /// The control points (x, y).
    pub control_points: Vec<[f64; 2]>,
}

/// `examples/data/bspline.toml`: the report's example, how many rows of P(u) to print, and a
/// second spline for the figures.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BSplineFile {
    /// How many rows of P(u) the answer prints.
    pub samples: usize,
    /// The report's example spline.
    pub example: SplineData,
    /// A second spline, for the figures.
    pub illustration: SplineData,
}

/// The highest degree a data file may give: the page prints the recursion tree of each basis
/// function, which doubles with every degree (16 printed 2.2 million lines in 43 s).
pub const MAX_BSPLINE_DEGREE: usize = 10;
/// The most control points a data file may give (the figures draw each with its label).
pub const MAX_CONTROL_POINTS: usize = 200;

impl SplineData {
    fn check(&self, file: &DataFile, table: &str) -> Result<BSpline, DataError> {
        let degree = format!("{table}.degree");
        crate::data::count(file, &degree, self.degree, 0..=MAX_BSPLINE_DEGREE, "(the polynomial degree p)")?;
        let points = format!("{table}.control_points");
        crate::data::count(
            file,
            &points,
            self.control_points.len(),
            1..=MAX_CONTROL_POINTS,
            "control points",
        )?;
        let points = self.control_points.iter().map(|p| p.to_vec()).collect();
        BSpline::new(self.degree, self.knots.clone(), points).map_err(|e| {
            let field = match e {
                BSplineError::KnotCount { .. } | BSplineError::EmptyRange(..) => "knots",
                BSplineError::Dimension { .. }
                | BSplineError::PointNotFinite { .. }
                | BSplineError::NoControlPoints => "control_points",
                _ => "knots",
            };
            file.error(&format!("{table}.{field}"), format!("expected a valid B-spline: {e}"))
        })
    }
}

impl BSplineFile {
    /// Reads and checks the file; returns it with the example and illustration splines built.
    /// `Err` names the file and line of the first bad value.
    pub fn load(path: impl AsRef<Path>) -> Result<(Self, BSpline, BSpline), DataError> {
        let file = DataFile::read(path)?;
        let data: BSplineFile = file.parse()?;
        crate::data::count(&file, "samples", data.samples, 1..=10_000, "intervals for the table of P(u)")?;
        let example = data.example.check(&file, "example")?;
        let illustration = data.illustration.check(&file, "illustration")?;
        Ok((data, example, illustration))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degree_zero_is_half_open_but_last_closed() {
        let k = [0.0, 1.0, 2.0];
        assert_eq!(basis(&k, 0, 0, 1.0), 0.0);
        assert_eq!(basis(&k, 1, 0, 1.0), 1.0);
        assert_eq!(basis(&k, 1, 0, 2.0), 1.0);
    }

    #[test]
    fn repeated_knots_take_zero_over_zero_as_zero() {
        let k = [0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
        // Clamped quadratic: Bernstein polynomials.
        let u: f64 = 0.3;
        assert!((basis(&k, 0, 2, u) - (1.0 - u).powi(2)).abs() < 1e-15);
        assert!((basis(&k, 1, 2, u) - 2.0 * u * (1.0 - u)).abs() < 1e-15);
        assert!((basis(&k, 2, 2, u) - u * u).abs() < 1e-15);
        assert!((basis(&k, 2, 2, 1.0) - 1.0).abs() < 1e-15);
    }
}
