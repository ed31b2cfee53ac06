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
