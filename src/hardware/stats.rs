//! Least squares with the statistics a fit is judged by: residuals, standard errors and
//! confidence intervals. Solved through nalgebra's SVD, which stays accurate when the columns
//! differ by orders of magnitude (PWM in tens of thousands against thrust in tenths of a newton).

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// Confidence level of every interval the chapter prints.
pub const CONFIDENCE: f64 = 0.95;

/// Relative singular-value cutoff: below it a column is taken as a combination of the others.
const RANK_TOLERANCE: f64 = 1e-12;

/// A linear least-squares fit y ≈ X β.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeastSquares {
    /// β, one per column of X.
    pub coefficients: Vec<f64>,
    /// Standard error of each coefficient, √(s² (XᵀX)⁻¹)ᵢᵢ.
    pub standard_errors: Vec<f64>,
    /// Half-width of each coefficient's [`CONFIDENCE`] interval: t · standard error.
    pub half_widths: Vec<f64>,
    /// Residuals y − X β, in row order. Not serialised: an answer's JSON holds the numbers a fit
    /// is judged by, not one residual per row of the log.
    #[serde(skip)]
    pub residuals: Vec<f64>,
    /// Root-mean-square residual.
    pub rms_residual: f64,
    /// Largest |residual|.
    pub max_residual: f64,
    /// s = √(Σ r² / (n − k)): the residual standard deviation.
    pub residual_std: f64,
    /// Coefficient of determination R² (about the mean of y).
    pub r_squared: f64,
    /// Degrees of freedom n − k.
    pub dof: usize,
    /// The Student-t quantile the intervals use.
    pub t_quantile: f64,
}

/// Why a fit could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Fewer rows than unknowns plus one: no residual is left to judge the fit by.
    #[error("a fit of {unknowns} coefficients needs at least {} points, found {points}", unknowns + 1)]
    TooFewPoints {
        /// Rows given.
        points: usize,
        /// Coefficients asked for.
        unknowns: usize,
    },
    /// The columns are dependent (e.g. every sample at the same thrust).
    #[error("the data cannot separate the coefficients (the samples do not vary enough)")]
    RankDeficient,
}

/// Fits y ≈ X β by least squares (SVD), with [`CONFIDENCE`] intervals from Student's t.
///
/// **Task** `least_squares` (`scripts/task.sh start least_squares`). X has n rows (samples) and
/// k columns (unknowns). Return every field of [`LeastSquares`]: β minimising |y − Xβ|; the
/// residuals r = y − Xβ; s² = Σr²/(n − k) and `residual_std` s; the standard errors √(s² (XᵀX)⁻¹ᵢᵢ),
/// computed without forming XᵀX (it squares the conditioning); the half-widths t · SE with
/// t = [`student_t_quantile`]`(0.5 + CONFIDENCE / 2, n − k)`; the RMS and the largest |residual|;
/// R² = 1 − Σr²/Σ(y − ȳ)² (1 when y is constant); the degrees of freedom n − k.
///
/// Errors: n ≤ k: `TooFewPoints`; a singular value at most 1e-12 of the largest (dependent
/// columns, or X all zero): `RankDeficient`. Checked by `tests/tasks/hardware.rs` and the
/// thrust-to-PWM and motion-capture pages' pinned answers.
pub fn least_squares(x: &DMatrix<f64>, y: &DVector<f64>) -> Result<LeastSquares, FitError> {
    let (n, k) = x.shape();
    if n <= k {
        return Err(FitError::TooFewPoints { points: n, unknowns: k });
    }
    let svd = x.clone().svd(true, true);
    let largest = svd.singular_values.max();
    if !(largest > 0.0) || svd.singular_values.iter().any(|&s| s <= RANK_TOLERANCE * largest) {
        return Err(FitError::RankDeficient);
    }
    let beta = svd.solve(y, RANK_TOLERANCE * largest).map_err(|_| FitError::RankDeficient)?;
    let residuals = y - x * &beta;
    let ss_res = residuals.norm_squared();
    let dof = n - k;
    let s2 = ss_res / dof as f64;
    // (XᵀX)⁻¹ = V Σ⁻² Vᵀ: its diagonal without forming XᵀX (which squares the conditioning).
    let v_t = svd.v_t.as_ref().expect("computed with v_t");
    let standard_errors: Vec<f64> = (0..k)
        .map(|i| {
            let var: f64 = (0..k).map(|j| (v_t[(j, i)] / svd.singular_values[j]).powi(2)).sum();
            (s2 * var).sqrt()
        })
        .collect();
    let t = student_t_quantile(0.5 + CONFIDENCE / 2.0, dof as f64);
    let mean = y.mean();
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    Ok(LeastSquares {
        coefficients: beta.iter().copied().collect(),
        half_widths: standard_errors.iter().map(|s| t * s).collect(),
        standard_errors,
        rms_residual: (ss_res / n as f64).sqrt(),
        max_residual: residuals.iter().fold(0.0, |m: f64, r| m.max(r.abs())),
        residuals: residuals.iter().copied().collect(),
        residual_std: s2.sqrt(),
        r_squared: if ss_tot > 0.0 { 1.0 - ss_res / ss_tot } else { 1.0 },
        dof,
        t_quantile: t,
    })
}

/// The design matrix of a polynomial through the given powers of `x`: column j is xᵢ^powers[j].
pub fn polynomial_design(x: &[f64], powers: &[i32]) -> DMatrix<f64> {
    DMatrix::from_fn(x.len(), powers.len(), |i, j| x[i].powi(powers[j]))
}

/// The `p`-quantile of Student's t with `dof` degrees of freedom (p in (0, 1)), by bisection on
/// the distribution function to 1e-13.
pub fn student_t_quantile(p: f64, dof: f64) -> f64 {
    if p == 0.5 {
        return 0.0;
    }
    if p < 0.5 {
        return -student_t_quantile(1.0 - p, dof);
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    while student_t_cdf(hi, dof) < p && hi < 1e8 {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if student_t_cdf(mid, dof) < p {
            lo = mid
        } else {
            hi = mid
        }
        if hi - lo < 1e-13 * hi.max(1.0) {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// P(T ≤ t) for Student's t with `dof` degrees of freedom.
pub fn student_t_cdf(t: f64, dof: f64) -> f64 {
    let tail = 0.5 * incomplete_beta(dof / (dof + t * t), dof / 2.0, 0.5);
    if t >= 0.0 { 1.0 - tail } else { tail }
}

/// The regularised incomplete beta function I_x(a, b), by its continued fraction (Lentz).
fn incomplete_beta(x: f64, a: f64, b: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front = (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    // The fraction converges fast for x below (a + 1)/(a + b + 2); above, use the symmetry.
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_fraction(x, a, b) / a
    } else {
        1.0 - front * beta_fraction(1.0 - x, b, a) / b
    }
}

fn beta_fraction(x: f64, a: f64, b: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut c = 1.0;
    let mut d = 1.0 - (a + b) * x / (a + 1.0);
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..500 {
        let m = m as f64;
        for numerator in [
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m)),
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 + numerator * d;
            if d.abs() < TINY {
                d = TINY;
            }
            c = 1.0 + numerator / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            h *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-16 {
            break;
        }
    }
    h
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, nine terms: about 15 digits).
fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let sum: f64 = G[0] + G.iter().enumerate().skip(1).map(|(i, g)| g / (x + i as f64)).sum::<f64>();
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_the_tables() {
        // Two-sided 95 % values of any statistics table.
        for (dof, t) in
            [(1.0, 12.706_204_736), (5.0, 2.570_581_836), (30.0, 2.042_272_456), (1000.0, 1.962_339_081)]
        {
            assert!(
                (student_t_quantile(0.975, dof) - t).abs() < 1e-8,
                "dof {dof}: {}",
                student_t_quantile(0.975, dof)
            );
        }
    }

    #[test]
    fn an_exact_line_has_no_residual() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = DVector::from_iterator(4, x.iter().map(|v| 2.0 + 3.0 * v));
        let fit = least_squares(&polynomial_design(&x, &[0, 1]), &y).unwrap();
        assert!((fit.coefficients[0] - 2.0).abs() < 1e-12 && (fit.coefficients[1] - 3.0).abs() < 1e-12);
        assert!(fit.max_residual < 1e-12);
    }

    #[test]
    fn too_few_or_dependent_points_are_refused() {
        let y = DVector::from_vec(vec![1.0, 2.0]);
        assert!(matches!(
            least_squares(&polynomial_design(&[1.0, 2.0], &[0, 1]), &y),
            Err(FitError::TooFewPoints { .. })
        ));
        let y = DVector::from_vec(vec![1.0, 2.0, 3.0]);
        assert_eq!(
            least_squares(&polynomial_design(&[1.0, 1.0, 1.0], &[0, 1]), &y),
            Err(FitError::RankDeficient)
        );
    }
}
