//! One loop of the chapter on paper: the closed loop T(s) = N(s) / D(s) of a PID on a double
//! integrator, as every angle loop (and, with the drag, the altitude loop) is at hover, and what
//! the pages read from it: poles, zeros, the residues of the step response, the bandwidth.
//!
//! ```text
//! ÿ = K_p e + K_i ∫e − K_d (rate) − c ẏ          (c: the drag D/m of the altitude loop, else 0)
//! D(s) = s³ + (K_d + c) s² + K_p s + K_i
//! derivative on the measured rate:  N(s) = K_p s + K_i          (one zero, −K_i/K_p)
//! derivative on the error:          N(s) = K_d s² + K_p s + K_i (the reference's rate passes)
//! step response y(t) = T(0) + Σ r_i e^(p_i t),   r_i = N(p_i) / (p_i D'(p_i))   (simple poles)
//! ```
//!
//! A pole next to a zero has a small residue: it is slow but moves little. That is the attitude
//! steps' tail: K_i/K_p almost equals the slow pole.

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use super::pid::{DerivativeOf, PidGains};
use crate::sim::{Eigenvalue, eigenvalues};

/// T(s) = N(s) / D(s), real coefficients, highest power first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferFunction {
    /// N(s), highest power first.
    pub numerator: Vec<f64>,
    /// D(s), highest power first.
    pub denominator: Vec<f64>,
}

/// |T(jω)| falls to this fraction of |T(0)| at the bandwidth: half the power, −3.01 dB.
pub const BANDWIDTH_FRACTION: f64 = std::f64::consts::FRAC_1_SQRT_2;

impl TransferFunction {
    /// The reference-to-output loop of a PID with `gains` on ÿ = u − `drag` ẏ, its derivative on
    /// `derivative_of` (at hover: every angle loop with drag 0, the altitude loop with D/m).
    ///
    /// **Task** `pid_loop` (`scripts/task.sh start pid_loop`). Return the closed loop T(s) =
    /// Y(s)/R(s) from the reference r to the output y of the plant ÿ = u − c ẏ (`drag` c [1/s]),
    /// controlled by the PID with `gains` (K_p, K_i, K_d) on the error e = r − y: u = K_p e +
    /// K_i ∫e + K_d ė when `derivative_of` is `DerivativeOf::Error`, and u = K_p e + K_i ∫e −
    /// K_d ẏ when it is `DerivativeOf::Measurement` (the rate measured, the reference's rate
    /// unseen). Take Laplace transforms from rest, multiply through by s to clear the integral
    /// and solve for Y/R. Return the coefficients highest power first, every one kept even when
    /// it is 0 (K_i = 0 included): the denominator D(s) a cubic with leading coefficient 1 (four
    /// numbers), the numerator N(s) two numbers (measured rate) or three (error). No errors:
    /// every gain and the drag are finite. The poles, zeros and bandwidths of the inner loop on
    /// paper in §3.3, and the slow tail of the attitude steps, are read from it. Checked by
    /// `tests/tasks/control.rs` and those pinned answers.
    pub fn pid_loop(gains: PidGains, drag: f64, derivative_of: DerivativeOf) -> Self {
        let PidGains { kp, ki, kd } = gains;
        let numerator = match derivative_of {
            DerivativeOf::Measurement => vec![kp, ki],
            DerivativeOf::Error => vec![kd, kp, ki],
        };
        Self { numerator, denominator: vec![1.0, kd + drag, kp, ki] }
    }

    /// The roots of D, sorted by real part, largest first.
    pub fn poles(&self) -> Vec<Eigenvalue> {
        roots(&self.denominator)
    }

    /// The roots of N, sorted by real part, largest first.
    pub fn zeros(&self) -> Vec<Eigenvalue> {
        roots(&self.numerator)
    }

    /// T(s) at a complex s.
    pub fn at(&self, s: Complex<f64>) -> Complex<f64> {
        evaluate(&self.numerator, s) / evaluate(&self.denominator, s)
    }

    /// The residue of the step response Y(s) = T(s)/s at the simple pole `pole`: the amplitude
    /// of its term r e^(p t) in y(t), in units of the step.
    pub fn step_residue(&self, pole: Complex<f64>) -> Complex<f64> {
        let derivative: Vec<f64> = {
            let n = self.denominator.len() - 1;
            self.denominator[..n].iter().enumerate().map(|(i, c)| c * (n - i) as f64).collect()
        };
        evaluate(&self.numerator, pole) / (pole * evaluate(&derivative, pole))
    }

    /// The lowest ω [rad/s] at which |T(jω)| falls below [`BANDWIDTH_FRACTION`] of |T(0)|: a log
    /// scan from 1e-4 to 1e4 rad/s, then bisection. `None` if it never does there.
    pub fn bandwidth(&self) -> Option<f64> {
        let dc = self.at(Complex::new(0.0, 0.0)).norm();
        let below = |w: f64| self.at(Complex::new(0.0, w)).norm() < BANDWIDTH_FRACTION * dc;
        let mut lo = 1e-4;
        if below(lo) {
            return Some(lo);
        }
        while lo < 1e4 {
            let hi = lo * 1.01;
            if below(hi) {
                let (mut a, mut b) = (lo, hi);
                for _ in 0..60 {
                    let mid = 0.5 * (a + b);
                    if below(mid) { b = mid } else { a = mid }
                }
                return Some(0.5 * (a + b));
            }
            lo = hi;
        }
        None
    }
}

/// c_0 s^n + … + c_n at s (Horner).
fn evaluate(coefficients: &[f64], s: Complex<f64>) -> Complex<f64> {
    coefficients.iter().fold(Complex::new(0.0, 0.0), |acc, &c| acc * s + c)
}

/// The roots of c_0 s^n + … + c_n (c_0 ≠ 0), as the eigenvalues of its companion matrix.
fn roots(coefficients: &[f64]) -> Vec<Eigenvalue> {
    let n = coefficients.len() - 1;
    if n == 0 {
        return Vec::new();
    }
    let lead = coefficients[0];
    let companion = DMatrix::from_fn(n, n, |i, j| {
        if i == 0 {
            -coefficients[j + 1] / lead
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    // A companion matrix of a low-degree polynomial converges in a few sweeps.
    eigenvalues(&companion).expect("the QR iteration converges on a companion matrix of degree ≤ 4")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_first_order_loop_has_its_textbook_residue_and_bandwidth() {
        // T = 1/(s + 2): y = 1/2 (1 − e^(−2t)), residue −1/2 at −2; |T(jω)| = |T(0)|/√2 at ω = 2.
        let t = TransferFunction { numerator: vec![1.0], denominator: vec![1.0, 2.0] };
        let poles = t.poles();
        assert!(poles.len() == 1 && (poles[0].re + 2.0).abs() < 1e-15 && poles[0].im == 0.0, "{poles:?}");
        let r = t.step_residue(Complex::new(-2.0, 0.0));
        assert!((r.re + 0.5).abs() < 1e-15 && r.im == 0.0);
        assert!((t.bandwidth().unwrap() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn the_residues_and_the_final_value_make_the_step_start_at_zero() {
        // y(0) = T(0) + Σ r_i = 0 for a strictly proper T.
        for of in [DerivativeOf::Measurement, DerivativeOf::Error] {
            let t = TransferFunction::pid_loop(PidGains::new(1.5, 0.1, 0.8), 0.02, of);
            let sum: Complex<f64> = t.poles().iter().map(|p| t.step_residue(Complex::new(p.re, p.im))).sum();
            assert!(
                (sum.re + t.at(Complex::new(0.0, 0.0)).re).abs() < 1e-12 && sum.im.abs() < 1e-12,
                "{of:?}: {sum}"
            );
        }
    }

    #[test]
    fn the_zero_of_the_measured_rate_loop_is_minus_ki_over_kp() {
        let t = TransferFunction::pid_loop(PidGains::new(1.5, 0.1, 0.8), 0.0, DerivativeOf::Measurement);
        assert_eq!(t.zeros().len(), 1);
        assert!((t.zeros()[0].re + 0.1 / 1.5).abs() < 1e-15);
    }
}
