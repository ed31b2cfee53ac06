//! Checks of the Hardware chapter's tasks.

mod least_squares {
    use crate::close;
    use nalgebra::{DMatrix, DVector};
    use uas::hardware::stats::{FitError, least_squares};

    /// The design [1, x] of a straight line.
    fn line(x: &[f64]) -> DMatrix<f64> {
        DMatrix::from_fn(x.len(), 2, |i, j| if j == 0 { 1.0 } else { x[i] })
    }

    #[test]
    fn an_exact_line_is_found_with_no_residual() {
        let x = [0.0, 1.0, 2.0, 4.0];
        let y = DVector::from_iterator(4, x.iter().map(|x| 2.0 + 3.0 * x));
        let fit = least_squares(&line(&x), &y).expect("a fit");
        close(fit.coefficients[0], 2.0, 1e-9, "y = 2 + 3x exactly: the intercept β₀");
        close(fit.coefficients[1], 3.0, 1e-9, "y = 2 + 3x exactly: the slope β₁");
        close(fit.max_residual, 0.0, 1e-9, "an exact line: largest |residual|");
        close(fit.r_squared, 1.0, 1e-12, "an exact line: R²");
        assert_eq!(fit.dof, 2, "4 samples, 2 unknowns: n − k degrees of freedom");
    }

    #[test]
    fn a_noisy_line_has_the_hand_computed_statistics() {
        // x̄ = 1.5, ȳ = 2.75, Sxx = 5, Sxy = 5.5: β = (1.1, 1.1); residuals −0.1, 0.8, −1.3, 0.6.
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = DVector::from_vec(vec![1.0, 3.0, 2.0, 5.0]);
        let fit = least_squares(&line(&x), &y).expect("a fit");
        close(fit.coefficients[0], 1.1, 1e-9, "intercept β₀ = ȳ − β₁x̄");
        close(fit.coefficients[1], 1.1, 1e-9, "slope β₁ = Sxy / Sxx");
        for (got, want) in fit.residuals.iter().zip([-0.1, 0.8, -1.3, 0.6]) {
            close(*got, want, 1e-9, "residual y − Xβ, in row order");
        }
        close(
            fit.residual_std,
            1.35f64.sqrt(),
            1e-9,
            "residual standard deviation s = √(Σr² / (n − k)) = √(2.7 / 2)",
        );
        close(fit.standard_errors[1], 0.27f64.sqrt(), 1e-9, "standard error of the slope, √(s² / Sxx)");
        close(
            fit.standard_errors[0],
            0.945f64.sqrt(),
            1e-9,
            "standard error of the intercept, √(s² (1/n + x̄² / Sxx))",
        );
        close(fit.t_quantile, 4.302652729749464, 1e-6, "Student's t at 97.5 % with 2 degrees of freedom");
        close(
            fit.half_widths[1],
            4.302652729749464 * 0.27f64.sqrt(),
            1e-5,
            "half-width of the slope's 95 % interval: t · SE",
        );
        close(fit.r_squared, 1.0 - 2.7 / 8.75, 1e-9, "R² = 1 − Σr² / Σ(y − ȳ)²");
        close(fit.rms_residual, (2.7f64 / 4.0).sqrt(), 1e-9, "RMS residual √(Σr² / n)");
        close(fit.max_residual, 1.3, 1e-9, "largest |residual|");
    }

    #[test]
    fn a_constant_response_has_r_squared_one() {
        let y = DVector::from_vec(vec![4.0, 4.0, 4.0]);
        let fit = least_squares(&line(&[0.0, 1.0, 2.0]), &y).expect("a fit");
        close(fit.r_squared, 1.0, 0.0, "y constant (Σ(y − ȳ)² = 0): R² is defined as 1");
    }

    #[test]
    fn fits_that_cannot_be_made_get_their_error() {
        let y = DVector::from_vec(vec![1.0, 2.0]);
        assert_eq!(
            least_squares(&line(&[0.0, 1.0]), &y),
            Err(FitError::TooFewPoints { points: 2, unknowns: 2 }),
            "2 samples for 2 unknowns leave no residual: TooFewPoints"
        );
        let same = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, 2.0, 2.0, 3.0, 3.0]);
        assert_eq!(
            least_squares(&same, &DVector::from_vec(vec![1.0, 2.0, 3.0])),
            Err(FitError::RankDeficient),
            "two equal columns: RankDeficient"
        );
        assert_eq!(
            least_squares(&DMatrix::zeros(3, 1), &DVector::from_vec(vec![1.0, 2.0, 3.0])),
            Err(FitError::RankDeficient),
            "X all zero: RankDeficient"
        );
    }
}

mod judge_step {
    use crate::close;
    use uas::hardware::judge_step;

    fn times(n: usize) -> Vec<f64> {
        (0..n).map(|k| k as f64 * 0.1).collect()
    }
    /// A step from `start` to `target` that passes it by `peak` at 1 s and then settles.
    fn step(start: f64, target: f64, peak: f64) -> (Vec<f64>, Vec<f64>) {
        let t = times(101);
        let s = (target - start).signum();
        let v = t
            .iter()
            .map(|&t| {
                if t < 1.0 {
                    start + (target + s * peak - start) * t
                } else {
                    target + s * peak * (-(t - 1.0) * 3.0).exp()
                }
            })
            .collect();
        (t, v)
    }

    #[test]
    fn the_overshoot_is_the_peak_past_the_target_up_and_down() {
        let (t, v) = step(0.0, 1.0, 0.2);
        let verdict = judge_step(&t, &v, 1.0, 0.3);
        close(verdict.overshoot, 0.2, 1e-9, "a step 0 → 1 m that peaks at 1.2 m: overshoot [m]");
        close(verdict.peak_time, 1.0, 1e-9, "the peak at t = 1 s: peak_time [s]");
        assert!(verdict.passed, "0.2 m under the 0.3 m allowed, settled: the step must pass");
        let (t, v) = step(1.0, 0.0, 0.2);
        let verdict = judge_step(&t, &v, 0.0, 0.3);
        close(
            verdict.overshoot,
            0.2,
            1e-9,
            "a step 1 → 0 m that dips to −0.2 m: overshoot (along the step's direction) [m]",
        );
    }

    #[test]
    fn too_much_overshoot_fails() {
        let (t, v) = step(0.0, 1.0, 0.4);
        let verdict = judge_step(&t, &v, 1.0, 0.3);
        close(verdict.overshoot, 0.4, 1e-9, "peaks at 1.4 m: overshoot [m]");
        assert!(!verdict.passed, "0.4 m of overshoot where 0.3 m is allowed must fail");
    }

    #[test]
    fn a_response_that_never_arrives_fails_though_it_never_overshoots() {
        let t = times(101);
        let still = vec![0.0; t.len()];
        let verdict = judge_step(&t, &still, 1.0, 0.3);
        close(verdict.overshoot, 0.0, 0.0, "a response that never moves: overshoot [m]");
        assert!(!verdict.passed, "it never reached the target: the step must fail (no settling time)");
        let halfway: Vec<f64> = t.iter().map(|t| 0.5 * (1.0 - (-t).exp())).collect();
        assert!(!judge_step(&t, &halfway, 1.0, 0.3).passed, "it stops half way: the step must fail");
    }
}
