//! Checks of the Trajectories chapter's tasks.

mod bspline_basis {
    use crate::close;
    use uas::trajectory::bspline::basis;

    #[test]
    fn degree_zero_is_the_indicator_of_one_interval() {
        let knots = [0.0, 1.0, 2.0, 3.0];
        close(basis(&knots, 1, 0, 1.5), 1.0, 0.0, "N_(1,0)(1.5) on knots 0, 1, 2, 3: u lies in [u_1, u_2)");
        close(
            basis(&knots, 1, 0, 2.0),
            0.0,
            0.0,
            "N_(1,0)(2) on knots 0, 1, 2, 3: the interval [1, 2) is open at 2",
        );
        close(
            basis(&knots, 2, 0, 3.0),
            1.0,
            0.0,
            "N_(2,0)(3): the last non-empty interval is closed, u = u_max belongs to it",
        );
    }

    #[test]
    fn the_uniform_quadratic_has_its_textbook_values() {
        let knots = [0.0, 1.0, 2.0, 3.0];
        close(basis(&knots, 0, 2, 0.5), 0.125, 1e-12, "uniform quadratic N_(0,2)(0.5) = 0.5²/2");
        close(basis(&knots, 0, 2, 1.5), 0.75, 1e-12, "uniform quadratic N_(0,2)(1.5), its peak");
        close(basis(&knots, 0, 2, 2.5), 0.125, 1e-12, "uniform quadratic N_(0,2)(2.5), by symmetry");
    }

    #[test]
    fn repeated_knots_give_the_bernstein_polynomials() {
        // Clamped quadratic on [0, 1]: the ratios with a zero denominator count as 0.
        let knots = [0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
        let u = 0.25;
        close(
            basis(&knots, 0, 2, u),
            (1.0 - u) * (1.0 - u),
            1e-12,
            "clamped quadratic N_(0,2)(0.25) = (1 − u)² (a 0/0 ratio must count as 0, not NaN)",
        );
        close(
            basis(&knots, 1, 2, u),
            2.0 * u * (1.0 - u),
            1e-12,
            "clamped quadratic N_(1,2)(0.25) = 2u(1 − u)",
        );
        close(basis(&knots, 2, 2, u), u * u, 1e-12, "clamped quadratic N_(2,2)(0.25) = u²");
        close(
            basis(&knots, 2, 2, 1.0),
            1.0,
            1e-12,
            "clamped quadratic N_(2,2)(1): u = u_max belongs to the last interval",
        );
    }

    #[test]
    fn the_functions_sum_to_one_on_the_valid_range() {
        let knots = [0.0, 0.0, 0.0, 0.5, 1.5, 3.0, 3.0, 3.0];
        for u in [0.0, 0.2, 0.5, 1.0, 2.2, 3.0] {
            let sum: f64 = (0..5).map(|k| basis(&knots, k, 2, u)).sum();
            close(
                sum,
                1.0,
                1e-12,
                &format!("Σ_k N_(k,2)({u}) on a clamped knot vector (partition of unity)"),
            );
        }
    }

    #[test]
    fn a_function_beyond_the_knots_is_zero() {
        let knots = [0.0, 1.0, 2.0, 3.0];
        close(
            basis(&knots, 1, 2, 1.5),
            0.0,
            0.0,
            "N_(1,2) needs knots u_1 … u_4, and there are only 4 knots: 0",
        );
        close(basis(&knots, 7, 0, 1.5), 0.0, 0.0, "N_(7,0) on 4 knots: 0");
    }
}

mod bspline_point {
    use crate::close;
    use uas::trajectory::BSpline;

    fn spline(degree: usize, knots: &[f64], points: &[&[f64]]) -> BSpline {
        BSpline { degree, knots: knots.to_vec(), control_points: points.iter().map(|p| p.to_vec()).collect() }
    }

    #[track_caller]
    fn is(got: Vec<f64>, want: &[f64], what: &str) {
        assert_eq!(
            got.len(),
            want.len(),
            "{what}: expected a point of {} components (the control points'), got {got:?}",
            want.len()
        );
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            close(*g, *w, 1e-12, &format!("{what}: component {i}"));
        }
    }

    #[test]
    fn the_point_is_the_weighted_sum_of_the_control_points() {
        let line = spline(1, &[0.0, 1.0, 2.0, 3.0], &[&[1.0, 1.0], &[2.0, 2.0]]);
        is(
            line.eval_derivative(0, 1.25),
            &[1.25, 1.25],
            "degree 1, knots 0 1 2 3, p0 = (1, 1), p1 = (2, 2): P(1.25) = 0.75 p0 + 0.25 p1",
        );
        let boxes = spline(0, &[0.0, 1.0, 2.0], &[&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]]);
        is(
            boxes.eval_derivative(0, 1.5),
            &[4.0, 5.0, 6.0],
            "degree 0, knots 0 1 2: P(1.5) is p1 = (4, 5, 6), all three components",
        );
    }

    #[test]
    fn the_clamped_quadratic_is_its_bernstein_form() {
        let arch = spline(2, &[0.0, 0.0, 0.0, 1.0, 1.0, 1.0], &[&[0.0], &[1.0], &[0.0]]);
        is(
            arch.eval_derivative(0, 0.5),
            &[0.5],
            "clamped quadratic, control points 0, 1, 0: P(0.5) = 2u(1 − u)",
        );
        is(arch.eval_derivative(0, 1.0), &[0.0], "the same at u = 1, the end of the valid range: P(1) = p2");
    }

    #[test]
    fn a_derivative_sums_the_derivatives_of_the_basis() {
        let ramp = spline(1, &[0.0, 1.0, 2.0, 3.0], &[&[1.0], &[3.0]]);
        is(
            ramp.eval_derivative(1, 1.25),
            &[2.0],
            "degree 1 from 1 to 3 over u in [1, 2]: P′(1.25) = 2, not P(1.25) = 1.5 (order 1: basis_derivative)",
        );
        let arch = spline(2, &[0.0, 0.0, 0.0, 1.0, 1.0, 1.0], &[&[0.0], &[1.0], &[0.0]]);
        is(arch.eval_derivative(1, 0.25), &[1.0], "clamped quadratic 0, 1, 0: P′(0.25) = 2 − 4u");
        is(arch.eval_derivative(2, 0.25), &[-4.0], "clamped quadratic 0, 1, 0: P″ = −4");
    }
}

mod quintic_constraints {
    use crate::close;
    use uas::trajectory::polynomial::constraint_matrix;

    #[track_caller]
    fn rows_are(k: usize, t: f64, want: &[&[f64]], what: &str) {
        let c = constraint_matrix(k, t);
        assert_eq!(
            (c.nrows(), c.ncols()),
            (2 * k, 2 * k),
            "C for {k} conditions per end: expected a {}×{} matrix (one row per condition, one column per coefficient)",
            2 * k,
            2 * k
        );
        for (r, row) in want.iter().enumerate() {
            for (i, &v) in row.iter().enumerate() {
                let end = if r < k { "t = 0".to_string() } else { format!("t = T = {t}") };
                let order = r % k;
                close(
                    c[(r, i)],
                    v,
                    1e-12,
                    &format!(
                        "{what}: C[{r}][{i}], what a_{i} (of t^{i}) adds to derivative {order} at {end}"
                    ),
                );
            }
        }
    }

    #[test]
    fn one_condition_per_end_is_the_straight_line() {
        rows_are(1, 2.0, &[&[1.0, 0.0], &[1.0, 2.0]], "k = 1, T = 2: x(0) = a0, x(T) = a0 + a1 T");
    }

    #[test]
    fn the_quintic_at_one_second_has_the_reports_layout() {
        rows_are(
            3,
            1.0,
            &[
                &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                &[0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
                &[0.0, 0.0, 2.0, 0.0, 0.0, 0.0],
                &[1.0, 1.0, 1.0, 1.0, 1.0, 1.0],
                &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
                &[0.0, 0.0, 2.0, 6.0, 12.0, 20.0],
            ],
            "k = 3, T = 1 (report §5.1)",
        );
    }

    #[test]
    fn the_end_rows_carry_the_powers_of_the_duration() {
        rows_are(
            3,
            2.0,
            &[
                &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                &[0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
                &[0.0, 0.0, 2.0, 0.0, 0.0, 0.0],
                &[1.0, 2.0, 4.0, 8.0, 16.0, 32.0],
                &[0.0, 1.0, 4.0, 12.0, 32.0, 80.0],
                &[0.0, 0.0, 2.0, 12.0, 48.0, 160.0],
            ],
            "k = 3, T = 2: the j-th derivative of t^i is i (i − 1) … (i − j + 1) t^(i − j)",
        );
    }
}

mod quintic_peak {
    use crate::close;
    use uas::trajectory::polynomial::Polynomial;

    /// The polynomial a0 + a1 t + a2 t² + …
    fn poly(a: &[f64]) -> Polynomial {
        Polynomial { coefficients: a.to_vec() }
    }

    #[track_caller]
    fn peak_is(p: &Polynomial, (t0, t1): (f64, f64), (t, value): (f64, f64), what: &str) {
        let (got_t, got_value) = p.max_abs_on(t0, t1);
        close(got_value, value, 1e-9, &format!("{what}: the value p(t) at the peak"));
        close(got_t, t, 1e-9, &format!("{what}: where the peak is, t [s]"));
    }

    #[test]
    fn a_peak_inside_is_where_the_slope_is_zero() {
        peak_is(
            &poly(&[0.0, 1.0, -1.0]),
            (0.0, 1.0),
            (0.5, 0.25),
            "p = t − t² on [0, 1] (0 at both ends, its slope 1 − 2t zero at t = 0.5)",
        );
        peak_is(
            &poly(&[0.0, 0.0, 30.0, -60.0, 30.0]),
            (0.0, 1.0),
            (0.5, 1.875),
            "the velocity 30t² − 60t³ + 30t⁴ of the rest-to-rest quintic over T = 1 s",
        );
    }

    #[test]
    fn a_peak_below_zero_counts_by_its_magnitude_and_keeps_its_sign() {
        peak_is(
            &poly(&[0.0, -1.0, 1.0]),
            (0.0, 1.0),
            (0.5, -0.25),
            "p = t² − t on [0, 1]: |p| is largest at t = 0.5, where p = −0.25 (the largest |p|, not the largest p)",
        );
    }

    #[test]
    fn an_end_wins_when_the_slope_is_not_zero_inside() {
        peak_is(
            &poly(&[0.0, 1.0]),
            (-1.0, 2.0),
            (2.0, 2.0),
            "p = t on [−1, 2]: no slope root, the end t = 2",
        );
        peak_is(
            &poly(&[0.0, 1.0, -1.0]),
            (0.0, 0.25),
            (0.25, 0.1875),
            "p = t − t² on [0, 0.25]: its slope root t = 0.5 is outside, so the end t = 0.25 wins",
        );
    }

    #[test]
    fn on_a_tie_the_first_place_wins() {
        peak_is(
            &poly(&[60.0, -360.0, 360.0]),
            (0.0, 1.0),
            (0.0, 60.0),
            "the jerk 60 − 360t + 360t² of the rest-to-rest quintic: 60 at both ends, −30 at t = 0.5; the first of the two ends",
        );
        peak_is(&poly(&[2.0]), (1.0, 3.0), (1.0, 2.0), "the constant 2 on [1, 3]: the peak at t0");
        peak_is(&poly(&[]), (1.0, 3.0), (1.0, 0.0), "the empty polynomial (0) on [1, 3]: 0 at t0");
    }
}

mod snap_cost_matrix {
    use crate::close;
    use uas::trajectory::min_snap::cost_matrix;

    #[test]
    fn the_snap_entries_of_a_quintic_by_hand() {
        let h = cost_matrix(5, 4);
        assert_eq!(h.len(), 6, "H for degree 5: expected 6 rows (one per coefficient c0 … c5)");
        for (i, row) in h.iter().enumerate() {
            assert_eq!(row.len(), 6, "H for degree 5: row {i} must have 6 entries");
        }
        close(h[4][4], 576.0, 1e-9, "degree 5, snap: H[4][4] = ∫ (24)² dτ");
        close(h[4][5], 1440.0, 1e-9, "degree 5, snap: H[4][5] = ∫ 24 · 120 τ dτ");
        close(h[5][5], 4800.0, 1e-9, "degree 5, snap: H[5][5] = ∫ (120 τ)² dτ");
        for i in 0..4 {
            for j in 0..6 {
                close(
                    h[i][j],
                    0.0,
                    0.0,
                    &format!("degree 5, snap: H[{i}][{j}] (τ^{i} has no fourth derivative)"),
                );
            }
        }
    }

    #[test]
    fn order_zero_is_the_hilbert_matrix() {
        let h = cost_matrix(3, 0);
        for i in 0..4 {
            for j in 0..4 {
                close(
                    h[i][j],
                    1.0 / (i + j + 1) as f64,
                    1e-15,
                    &format!("k = 0: H[{i}][{j}] = ∫ τ^{i} τ^{j} dτ"),
                );
            }
        }
    }

    #[test]
    fn it_is_symmetric() {
        let h = cost_matrix(9, 4);
        for i in 0..10 {
            for j in 0..10 {
                close(h[i][j], h[j][i], 0.0, &format!("degree 9, snap: H[{i}][{j}] must equal H[{j}][{i}]"));
            }
        }
    }

    #[test]
    fn the_quadratic_form_is_the_integral_of_the_squared_snap() {
        // p(τ) = Σ c_i τ^i of degree 7; its snap squared, integrated by Simpson's rule.
        let c = [0.3, -1.0, 2.0, 0.5, -0.7, 1.1, -0.4, 0.9];
        let snap = |tau: f64| -> f64 {
            (4..8).map(|i| c[i] * (i * (i - 1) * (i - 2) * (i - 3)) as f64 * tau.powi(i as i32 - 4)).sum()
        };
        let n = 2000;
        let h = 1.0 / n as f64;
        let integral: f64 = (0..=n)
            .map(|m| {
                let w = if m == 0 || m == n {
                    1.0
                } else if m % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * snap(m as f64 * h).powi(2)
            })
            .sum::<f64>()
            * h
            / 3.0;
        let q = cost_matrix(7, 4);
        let form: f64 =
            (0..8).flat_map(|i| (0..8).map(move |j| (i, j))).map(|(i, j)| c[i] * q[i][j] * c[j]).sum();
        close(form, integral, 1e-9 * integral, "cᵀ H c for a degree-7 polynomial must be ∫₀¹ (p⁗(τ))² dτ");
    }
}

mod flat_body_axes {
    use crate::close;
    use uas::trajectory::flatness::{FlatnessError, body_axes};

    const G: f64 = 9.81;

    #[track_caller]
    fn axes_are(a: [f64; 3], yaw: f64, norm: f64, x: [f64; 3], y: [f64; 3], z: [f64; 3], what: &str) {
        let (got_norm, r) =
            body_axes(a, yaw, G).unwrap_or_else(|e| panic!("{what}: expected axes, got the error {e}"));
        close(got_norm, norm, 1e-12, &format!("{what}: ‖a + g e₃‖ [m/s²]"));
        for (col, (name, want)) in [("x_B", x), ("y_B", y), ("z_B", z)].into_iter().enumerate() {
            for i in 0..3 {
                close(
                    r[(i, col)],
                    want[i],
                    1e-12,
                    &format!("{what}: component {i} of {name}, column {col} of R_B"),
                );
            }
        }
    }

    #[test]
    fn hovering_gives_the_heading_rotation() {
        axes_are([0.0, 0.0, 0.0], 0.0, G, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], "hover, ψ = 0");
        let q = std::f64::consts::FRAC_PI_2;
        axes_are([0.0, 0.0, 0.0], q, G, [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], "hover, ψ = 90°");
    }

    #[test]
    fn accelerating_forward_pitches_the_thrust_forward() {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        axes_are(
            [G, 0.0, 0.0],
            0.0,
            G * std::f64::consts::SQRT_2,
            [s, 0.0, -s],
            [0.0, 1.0, 0.0],
            [s, 0.0, s],
            "a = (g, 0, 0), ψ = 0 (z_B along a + g e₃, y_B = z_B × x_C normalised, x_B = y_B × z_B)",
        );
    }

    #[test]
    fn a_tilted_heading_keeps_the_axes_orthonormal() {
        let (_, r) = body_axes([1.5, -2.0, 3.0], 0.7, G).expect("a = (1.5, −2, 3), ψ = 0.7: expected axes");
        let rtr = r.transpose() * r;
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { 1.0 } else { 0.0 };
                close(
                    rtr[(i, j)],
                    want,
                    1e-12,
                    &format!("a = (1.5, −2, 3), ψ = 0.7: (R_Bᵀ R_B)[{i}][{j}] (unit, orthogonal axes)"),
                );
            }
        }
        close(r.determinant(), 1.0, 1e-12, "a = (1.5, −2, 3), ψ = 0.7: det R_B (x_B, y_B, z_B right-handed)");
    }

    #[test]
    fn free_fall_and_a_vertical_heading_are_errors() {
        match body_axes([0.0, 0.0, -G], 0.0, G) {
            Err(FlatnessError::FreeFall(n)) => {
                close(n, 0.0, 1e-12, "a = −g e₃: the FreeFall error carries ‖a + g e₃‖")
            }
            other => panic!("a = −g e₃ (free fall): expected FlatnessError::FreeFall, got {other:?}"),
        }
        match body_axes([G, 0.0, -G], 0.0, G) {
            Err(FlatnessError::HeadingParallel(n)) => {
                close(n, 0.0, 1e-12, "z_B = x_C: the HeadingParallel error carries ‖z_B × x_C‖")
            }
            other => panic!(
                "a + g e₃ = (g, 0, 0), ψ = 0 (z_B along x_C): expected FlatnessError::HeadingParallel, got {other:?}"
            ),
        }
    }
}

mod zyx_rebuild {
    use crate::close;
    use nalgebra::Matrix3;
    use uas::trajectory::flatness::{Rebuilds, rebuilds};

    #[track_caller]
    fn rebuilt(r: &Matrix3<f64>, zxy: [f64; 3], what: &str) -> Rebuilds {
        rebuilds(r, zxy).unwrap_or_else(|e| panic!("{what}: expected the rebuilds, got the error {e}"))
    }

    #[track_caller]
    fn zyx_is(got: &Rebuilds, want: [[f64; 3]; 3], what: &str) {
        for (i, row) in want.iter().enumerate() {
            for (j, w) in row.iter().enumerate() {
                close(
                    got.zyx[(i, j)],
                    *w,
                    1e-12,
                    &format!("{what}: entry ({i}, {j}) of the rebuild Rz(ψ) Ry(θ) Rx(φ)"),
                );
            }
        }
    }

    #[test]
    fn a_yaw_alone_comes_back_unchanged() {
        let (c, s) = (3f64.sqrt() / 2.0, 0.5);
        let rz = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        let r = Matrix3::from_fn(|i, j| rz[i][j]);
        let got = rebuilt(&r, [std::f64::consts::FRAC_PI_6, 0.0, 0.0], "R_B = Rz(30°), angles (30°, 0, 0)");
        zyx_is(&got, rz, "R_B = Rz(30°), angles (30°, 0, 0)");
        close(
            got.round_trip,
            0.0,
            1e-9,
            "R_B = Rz(30°): round trip angle [rad] between R_B and Rz(ψ) Rx(φ) Ry(θ)",
        );
        close(got.zyx_error, 0.0, 1e-9, "R_B = Rz(30°): angle [rad] between R_B and the Z-Y-X rebuild");
    }

    #[test]
    fn a_roll_alone_turns_about_x_and_a_pitch_alone_about_y() {
        let (c, s) = (0.4f64.cos(), 0.4f64.sin());
        let rx = [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]];
        let got =
            rebuilt(&Matrix3::from_fn(|i, j| rx[i][j]), [0.0, 0.4, 0.0], "angles (ψ, φ, θ) = (0, 0.4, 0)");
        zyx_is(&got, rx, "angles (ψ, φ, θ) = (0, 0.4, 0): the roll φ turns about x");
        close(
            got.zyx_error,
            0.0,
            1e-9,
            "roll alone: angle [rad] between R_B = Rx(0.4) and the Z-Y-X rebuild",
        );
        let ry = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]];
        let got =
            rebuilt(&Matrix3::from_fn(|i, j| ry[i][j]), [0.0, 0.0, 0.4], "angles (ψ, φ, θ) = (0, 0, 0.4)");
        zyx_is(&got, ry, "angles (ψ, φ, θ) = (0, 0, 0.4): the pitch θ turns about y");
        close(
            got.zyx_error,
            0.0,
            1e-9,
            "pitch alone: angle [rad] between R_B = Ry(0.4) and the Z-Y-X rebuild",
        );
    }

    #[test]
    fn a_roll_and_a_pitch_together_do_not_commute() {
        // φ = θ = 90°: Rx Ry takes x to y, y to z, z to x; Ry Rx takes x to −z, y to x, z to −y.
        let r = Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        let q = std::f64::consts::FRAC_PI_2;
        let what = "R_B = Rx(90°) Ry(90°), angles (0, 90°, 90°)";
        let got = rebuilt(&r, [0.0, q, q], what);
        close(
            got.round_trip,
            0.0,
            1e-9,
            &format!("{what}: round trip angle [rad] (R_B is the Z-X-Y product)"),
        );
        zyx_is(&got, [[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]], what);
        close(
            got.zyx_error,
            2.0 * std::f64::consts::FRAC_PI_3,
            1e-9,
            &format!("{what}: angle [rad] between R_B and Ry(90°) Rx(90°), tr = 0 so 120°"),
        );
    }

    #[test]
    fn both_angles_are_measured_from_r_b() {
        // Angles that are not R_B's: each rebuild is Rz(0.3), 0.3 rad from R_B = I.
        let got = rebuilt(&Matrix3::identity(), [0.3, 0.0, 0.0], "R_B = I, angles (0.3, 0, 0)");
        close(
            got.round_trip,
            0.3,
            1e-9,
            "R_B = I, angles (0.3, 0, 0): round trip angle [rad] between R_B and Rz(0.3)",
        );
        close(
            got.zyx_error,
            0.3,
            1e-9,
            "R_B = I, angles (0.3, 0, 0): angle [rad] between R_B and the rebuild Rz(0.3)",
        );
    }

    #[test]
    fn a_non_finite_angle_is_an_error() {
        assert!(
            rebuilds(&Matrix3::identity(), [0.0, f64::NAN, 0.0]).is_err(),
            "angles (0, NaN, 0): expected the RotationError of a non-finite Euler angle, got rebuilds"
        );
    }
}

mod segment_lookup {
    use crate::close;
    use uas::trajectory::PiecewiseTrajectory;

    /// A trajectory with these segment ends (its coefficients play no part).
    fn knots(k: &[f64]) -> PiecewiseTrajectory {
        PiecewiseTrajectory { knots: k.to_vec(), degree: 1, coefficients: Vec::new() }
    }

    #[track_caller]
    fn at(k: &[f64], t: f64, segment: usize, tau: f64, what: &str) {
        let (s, got_tau) = knots(k).locate(t);
        assert_eq!(s, segment, "{what}: knots {k:?}, t = {t} s: expected segment {segment}, got {s}");
        close(got_tau, tau, 1e-12, &format!("{what}: knots {k:?}, t = {t} s, segment {segment}: τ"));
    }

    #[test]
    fn inside_a_segment_tau_is_the_share_of_it_gone_by() {
        at(&[0.0, 1.0, 3.0], 0.5, 0, 0.5, "halfway through the first segment");
        at(&[0.0, 1.0, 3.0], 2.0, 1, 0.5, "halfway through the second segment, 2 s long");
        at(&[2.0, 2.5, 4.5, 5.0], 3.5, 1, 0.5, "τ counts from the segment's own start, over its own length");
        at(&[2.0, 2.5, 4.5, 5.0], 4.75, 2, 0.5, "the third of three segments");
    }

    #[test]
    fn a_knot_starts_the_next_segment_but_the_last_end_stays_in_the_last() {
        at(&[0.0, 1.0, 3.0], 0.0, 0, 0.0, "the start");
        at(
            &[0.0, 1.0, 3.0],
            1.0,
            1,
            0.0,
            "the knot between the segments starts the second (τ = 0), not the first at τ = 1",
        );
        at(&[0.0, 1.0, 3.0], 3.0, 1, 1.0, "the very end: the last segment at τ = 1 (there is no segment 2)");
    }

    #[test]
    fn outside_the_range_the_end_segments_are_stretched() {
        at(&[0.0, 1.0, 3.0], -1.0, 0, -1.0, "1 s before the start: segment 0, τ below 0");
        at(&[0.0, 1.0, 3.0], 4.0, 1, 1.5, "1 s after the end: the last segment, τ above 1");
    }
}

mod hessian_condition {
    use crate::close;
    use uas::trajectory::hessian_condition;

    #[track_caller]
    fn some(c: Option<f64>, what: &str) -> f64 {
        c.unwrap_or_else(|| {
            panic!("{what}: a well-conditioned matrix, expected Some(λ_max / λ_min), got None")
        })
    }

    #[test]
    fn one_coefficient_weighed_is_perfectly_conditioned() {
        let (scaled, raw) = hessian_condition(4, 4, 6.0);
        close(
            some(scaled, "degree 4, k = 4"),
            1.0,
            1e-12,
            "degree 4, snap: only a₄ is weighed, a 1 × 1 block: condition number (scaled)",
        );
        close(
            some(raw, "degree 4, k = 4, raw"),
            1.0,
            1e-12,
            "the same in raw time: a 1 × 1 block has condition number 1",
        );
    }

    #[test]
    fn the_block_of_the_weighed_coefficients() {
        // Velocity cost of a quadratic: the block for i, j in {1, 2} is [[1, 1], [1, 4/3]].
        let (scaled, _) = hessian_condition(2, 1, 1.0);
        let want = (7.0 + 37f64.sqrt()) / (7.0 - 37f64.sqrt());
        close(
            some(scaled, "degree 2, k = 1"),
            want,
            1e-9,
            "degree 2, k = 1: the block [[1, 1], [1, 4/3]] of the coefficients 1 and 2, eigenvalues (7 ± √37) / 6: λ_max / λ_min",
        );
    }

    #[test]
    fn raw_time_scales_each_coefficient_by_its_power_of_t() {
        // Over T = 2 s: H_raw[i][j] = H[i][j] 2^(i + j) / 2 = [[2, 4], [4, 32/3]].
        let (scaled, raw) = hessian_condition(2, 1, 2.0);
        let want = (38.0 + 1252f64.sqrt()) / (38.0 - 1252f64.sqrt());
        close(
            some(raw, "degree 2, k = 1, T = 2 s, raw"),
            want,
            1e-9,
            "degree 2, k = 1 over T = 2 s: raw block [[2, 4], [4, 32/3]], eigenvalues (38 ± √1252) / 6: λ_max / λ_min",
        );
        let unscaled = (7.0 + 37f64.sqrt()) / (7.0 - 37f64.sqrt());
        close(
            some(scaled, "degree 2, k = 1, T = 2 s"),
            unscaled,
            1e-9,
            "the scaled block does not depend on T",
        );
    }

    #[test]
    fn singular_and_empty_blocks_are_none() {
        assert_eq!(
            hessian_condition(20, 4, 6.0),
            (None, None),
            "degree 20, snap, over 6 s: λ_min below 1e-16 λ_max in both bases, expected (None, None)"
        );
        assert_eq!(
            hessian_condition(3, 4, 1.0),
            (None, None),
            "degree 3 < k = 4: nothing is weighed, expected (None, None)"
        );
    }
}

mod box_distance {
    use crate::close;
    use uas::trajectory::min_snap_report::outside;

    const LOWER: [f64; 3] = [0.0, 0.0, 0.0];
    const UPPER: [f64; 3] = [2.0, 1.0, 3.0];

    #[track_caller]
    fn distance_is(p: [f64; 3], want: f64, what: &str) {
        close(
            outside(&p, &LOWER, &UPPER),
            want,
            1e-12,
            &format!("the box (0, 0, 0)–(2, 1, 3), {what}: the distance outside it [m]"),
        );
    }

    #[test]
    fn inside_and_on_the_faces_is_zero() {
        distance_is([1.0, 0.5, 1.5], 0.0, "p = (1, 0.5, 1.5), its centre");
        distance_is(
            [1.9, 0.1, 2.9],
            0.0,
            "p = (1.9, 0.1, 2.9), inside near a corner (not the distance to a face)",
        );
        distance_is([2.0, 0.5, 0.0], 0.0, "p = (2, 0.5, 0), on two faces");
    }

    #[test]
    fn beside_a_face_only_one_axis_counts() {
        distance_is(
            [3.5, 0.5, 1.5],
            1.5,
            "p = (3.5, 0.5, 1.5), beyond the face x = 2 (y and z inside count 0)",
        );
        distance_is([1.0, -0.25, 1.0], 0.25, "p = (1, −0.25, 1), below the face y = 0");
    }

    #[test]
    fn beyond_a_corner_the_axes_combine() {
        distance_is([5.0, 5.0, 3.0], 5.0, "p = (5, 5, 3), off the edge x = 2, y = 1 by (3, 4): √(3² + 4²)");
        distance_is([-1.0, 3.0, 5.0], 3.0, "p = (−1, 3, 5), off the corner (0, 1, 3) by (1, 2, 2)");
    }
}
