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
