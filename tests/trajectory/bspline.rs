//! §5.2 B-splines: the pinned report example, and properties any knot vector must have.

use crate::common::{self, pin_json, pin_text};

use approx::assert_abs_diff_eq;
use proptest::prelude::*;
use uas::trajectory::bspline::{
    BSpline, BSplineFile, basis, basis_derivative, bspline_example, recursion_tree,
};

fn report_example() -> uas::trajectory::BSplineExample {
    let (data, example, _) = BSplineFile::load(uas::cli::bundled_data("bspline.toml")).expect("bundled data");
    bspline_example(example.degree, example.knots, example.control_points, data.samples).unwrap()
}

#[test]
fn bspline_answer_is_pinned() {
    let answer = report_example();
    pin_text!("bspline", answer.to_string());
    pin_json!("bspline", answer);
}

/// The report's result: P(u) = (2 − u)(1, 1) + (u − 1)(2, 2) on 1 ≤ u ≤ 2.
#[test]
fn report_example_is_the_segment_between_the_points() {
    let answer = report_example();
    assert_eq!(answer.valid_range, [1.0, 2.0]);
    for row in &answer.samples {
        let u = row.u;
        assert_abs_diff_eq!(row.point[0], (2.0 - u) + 2.0 * (u - 1.0), epsilon = 1e-12);
        assert_abs_diff_eq!(row.point[1], (2.0 - u) + 2.0 * (u - 1.0), epsilon = 1e-12);
        assert_abs_diff_eq!(row.basis.iter().sum::<f64>(), 1.0, epsilon = 1e-12);
    }
    // B_{1,2} = (u − 1) B_{1,1} + (3 − u) B_{2,1}, as the report writes.
    let tree = recursion_tree(&[0.0, 1.0, 2.0, 3.0], 1, 2);
    let (w0, w1) = (&tree.children[0].0, &tree.children[1].0);
    assert_eq!((w0.rising, w0.offset, w0.denominator), (true, 1.0, 1.0));
    assert_eq!((w1.rising, w1.offset, w1.denominator), (false, 3.0, 1.0));
    // Closed box functions double-count u = 1: the basis sums to 2 there.
    assert_abs_diff_eq!(answer.closed_interval_sum, 2.0, epsilon = 1e-12);
    assert_eq!(answer.closed_interval_point, vec![2.0, 2.0]);
}

#[test]
fn clamped_cubic_ends_on_its_end_points() {
    let knots = vec![0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 2.0, 2.0, 2.0];
    let points: Vec<Vec<f64>> = (0..5).map(|i| vec![i as f64, (i * i) as f64]).collect();
    let s = BSpline::new(3, knots, points).unwrap();
    assert_eq!(s.eval(0.0), vec![0.0, 0.0]);
    assert_eq!(s.eval(2.0), vec![4.0, 16.0]);
}

#[test]
fn bad_knots_are_rejected() {
    assert!(BSpline::new(1, vec![0.0, 2.0, 1.0, 3.0], vec![vec![0.0], vec![1.0]]).is_err());
    assert!(BSpline::new(2, vec![0.0, 1.0, 2.0, 3.0], vec![vec![0.0], vec![1.0]]).is_err());
    assert!(BSpline::new(1, vec![0.0, 1.0, 1.0, 3.0], vec![vec![0.0], vec![1.0]]).is_err());
}

/// Sorted knots with some repeats, enough for `points` control points of `degree`.
fn knot_vector(degree: usize, points: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(prop_oneof![Just(0.0), 0.1f64..2.0], points + degree + 1).prop_map(|steps| {
        let mut t = 0.0;
        steps
            .iter()
            .map(|s| {
                t += s;
                t
            })
            .collect::<Vec<f64>>()
    })
}

proptest! {
    #![proptest_config(common::property_config(256))]
    #[test]
    fn basis_is_a_partition_of_unity_and_non_negative(
        (degree, knots, f) in (0usize..5).prop_flat_map(|d| (Just(d), knot_vector(d, 6), 0.0f64..=1.0)),
    ) {
        let n = 6;
        let (a, b) = (knots[degree], knots[n]);
        prop_assume!(b > a);
        let u = a + (b - a) * f;
        let values: Vec<f64> = (0..n).map(|k| basis(&knots, k, degree, u)).collect();
        prop_assert!(values.iter().all(|v| *v >= -1e-14), "{values:?}");
        let sum: f64 = values.iter().sum();
        // At a knot of full multiplicity inside the range the left limit may differ, so check
        // the sum where it is defined: everywhere on [u_p, u_{n+1}].
        prop_assert!((sum - 1.0).abs() < 1e-12, "sum {sum} at u = {u}, knots {knots:?}");
    }

    #[test]
    fn basis_has_local_support(
        (degree, knots, k, u) in (0usize..5).prop_flat_map(|d| (Just(d), knot_vector(d, 6), 0usize..6, -1.0f64..20.0)),
    ) {
        let outside = u < knots[k] || u > knots[k + degree + 1];
        if outside {
            prop_assert_eq!(basis(&knots, k, degree, u), 0.0);
        }
    }

    #[test]
    fn derivative_matches_finite_differences(
        (degree, knots, k, f) in (1usize..5).prop_flat_map(|d| (Just(d), knot_vector(d, 6), 0usize..6, 0.0f64..1.0)),
    ) {
        let (lo, hi) = (knots[k], knots[k + degree + 1]);
        prop_assume!(hi - lo > 1e-3);
        let u = lo + (hi - lo) * f;
        // Away from knots (where the derivative may jump), a central difference.
        let h = 1e-6;
        prop_assume!(knots.iter().all(|t| (t - u).abs() > 10.0 * h));
        let numeric = (basis(&knots, k, degree, u + h) - basis(&knots, k, degree, u - h)) / (2.0 * h);
        let exact = basis_derivative(&knots, k, degree, 1, u);
        let scale = 1.0 + exact.abs();
        prop_assert!((numeric - exact).abs() < 1e-5 * scale, "{numeric} vs {exact}");
    }
}

#[test]
fn bspline_rejects_bad_data() {
    let good = std::fs::read_to_string(uas::cli::bundled_data("bspline.toml")).unwrap();
    let line = good.lines().position(|l| l.starts_with("knots = [0.0, 1.0")).unwrap() + 1;
    common::assert_bad_input(
        "bspline",
        "knots.toml",
        &good.replace("knots = [0.0, 1.0, 2.0, 3.0]", "knots = [0.0, 1.0, 2.0]"),
        &[&format!("knots.toml:{line}: field `example.knots`"), "needs 4 knots"],
    );
    common::assert_bad_input(
        "bspline",
        "decreasing.toml",
        &good.replace("knots = [0.0, 1.0, 2.0, 3.0]", "knots = [0.0, 2.0, 1.0, 3.0]"),
        &[&format!("decreasing.toml:{line}: field `example.knots`"), "must not decrease"],
    );
    common::assert_bad_input(
        "bspline",
        "nan.toml",
        &good.replace("[2.0, 2.0]]", "[nan, 2.0]]"),
        &["nan.toml:"],
    );
}

#[derive(serde::Serialize)]
struct BasisTable {
    degree: usize,
    knots: Vec<f64>,
    u: Vec<f64>,
    /// values[i][k] = N_{k,p}(u[i]); derivatives[i][k] its first derivative.
    values: Vec<Vec<f64>>,
    derivatives: Vec<Vec<f64>>,
}

/// Basis tables of the figure's clamped cubic and a uniform quadratic, pinned for the CasADi
/// check that evaluates the recursion symbolically.
#[test]
fn basis_tables_are_pinned() {
    let (_, _, illustration) = BSplineFile::load(uas::cli::bundled_data("bspline.toml")).unwrap();
    let uniform = (2usize, (0..8).map(|i| i as f64).collect::<Vec<f64>>());
    let tables: Vec<BasisTable> = [(illustration.degree, illustration.knots.clone()), uniform]
        .into_iter()
        .map(|(degree, knots)| {
            let count = knots.len() - degree - 1;
            let (lo, hi) = (knots[0], knots[knots.len() - 1]);
            let u: Vec<f64> = (0..=24).map(|i| lo + (hi - lo) * i as f64 / 24.0).collect();
            let values =
                u.iter().map(|&x| (0..count).map(|k| basis(&knots, k, degree, x)).collect()).collect();
            let derivatives = u
                .iter()
                .map(|&x| (0..count).map(|k| basis_derivative(&knots, k, degree, 1, x)).collect())
                .collect();
            BasisTable { degree, knots, u, values, derivatives }
        })
        .collect();
    pin_json!("bspline_basis", tables);
}

/// Issue 30, class 2: the degree and the number of control points are bounded when read (degree
/// 16 printed 2.2 million lines of recursion trees in 43 s and 4.4 GB).
#[test]
fn bspline_degree_and_control_points_are_bounded() {
    let original = std::fs::read_to_string(uas::cli::bundled_data("bspline.toml")).unwrap();
    let high = original.replacen("degree = 3 ", "degree = 16 ", 1);
    assert_ne!(high, original);
    common::assert_bad_input(
        "bspline",
        "degree16.toml",
        &high,
        &["field `illustration.degree`", "expected 0 to 10 (the polynomial degree p), found 16"],
    );
    let many: Vec<String> = (0..201).map(|i| format!("[{i}.0, 0.0]")).collect();
    let knots: Vec<String> = (0..205).map(|i| format!("{i}.0")).collect();
    let text = format!(
        "samples = 4\n[example]\ndegree = 1\nknots = [0.0, 1.0, 2.0, 3.0]\ncontrol_points = [[1.0, 1.0], [2.0, 2.0]]\n\
         [illustration]\ndegree = 3\nknots = [{}]\ncontrol_points = [{}]\n",
        knots.join(", "),
        many.join(", ")
    );
    common::assert_bad_input(
        "bspline",
        "many.toml",
        &text,
        &["field `illustration.control_points`", "expected 1 to 200 control points, found 201"],
    );
}

/// Issue 30, class 5: no control point is said as such ("degree 1 with 0 control points needs 2
/// knots, got 2" blamed the knots).
#[test]
fn a_spline_without_control_points_says_so() {
    let e = uas::trajectory::BSpline::new(1, vec![0.0, 1.0], vec![]).unwrap_err();
    assert_eq!(e.to_string(), "a B-spline needs at least one control point, got none");
}
