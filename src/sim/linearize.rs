//! Numerical linearization of any dynamics (or closed loop written as one) at a point:
//! Jacobians by central differences, and the eigenvalues of the state matrix.
//!
//! A = ∂f/∂x and B = ∂f/∂u at (t, x0, u0), column j from [f(x0 + h e_j) − f(x0 − h e_j)] / 2h
//! with h = 1e-6 · max(1, |x0_j|): truncation error O(h²) ≈ 1e-12 against rounding
//! O(ε/h) ≈ 1e-10 relative to the size of f.

use nalgebra::{DMatrix, SVector};
use serde::Serialize;

use super::dynamics::Dynamics;

/// δẋ = A δx + B δu about a point.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// State matrix A = ∂f/∂x (N × N).
    pub a: DMatrix<f64>,
    /// Input matrix B = ∂f/∂u (N × M).
    pub b: DMatrix<f64>,
}

/// One eigenvalue λ = re + i·im of a state matrix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Eigenvalue {
    /// Real part [1/s].
    pub re: f64,
    /// Imaginary part [rad/s].
    pub im: f64,
}

fn step(v: f64) -> f64 {
    1e-6 * v.abs().max(1.0)
}

/// The Jacobian of any map g: ℝⁿ → ℝᵐ at `x0`, by central differences.
pub fn jacobian<const N: usize, const P: usize>(
    g: impl Fn(&SVector<f64, N>) -> SVector<f64, P>,
    x0: &SVector<f64, N>,
) -> DMatrix<f64> {
    jacobian_scaled(g, x0, 1.0)
}

/// As [`jacobian`], with every difference step `scale` times the usual one: two Jacobians at two
/// step sizes tell how far the differences can be trusted (see [`eigenvalue_disagreement`]).
pub fn jacobian_scaled<const N: usize, const P: usize>(
    g: impl Fn(&SVector<f64, N>) -> SVector<f64, P>,
    x0: &SVector<f64, N>,
    scale: f64,
) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(P, N);
    for col in 0..N {
        let h = scale * step(x0[col]);
        let (mut plus, mut minus) = (*x0, *x0);
        plus[col] += h;
        minus[col] -= h;
        let d = (g(&plus) - g(&minus)) / (2.0 * h);
        j.column_mut(col).copy_from(&d);
    }
    j
}

// ANCHOR: linearize
/// A and B of `dynamics` at (t, x0, u0).
pub fn linearize<D: Dynamics<N, M>, const N: usize, const M: usize>(
    dynamics: &D,
    t: f64,
    x0: &SVector<f64, N>,
    u0: &SVector<f64, M>,
) -> Linearization {
    Linearization {
        a: jacobian(|x| dynamics.derivative(t, x, u0), x0),
        b: jacobian(|u| dynamics.derivative(t, x0, u), u0),
    }
}
// ANCHOR_END: linearize

/// How far two lists of eigenvalues of the same system (say from Jacobians at two difference
/// steps) disagree: each of `a` is matched to the nearest unused one of `b`, and the largest
/// distance in the complex plane is returned (infinite if the lists differ in length).
pub fn eigenvalue_disagreement(a: &[Eigenvalue], b: &[Eigenvalue]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    let mut used = vec![false; b.len()];
    let mut worst: f64 = 0.0;
    for p in a {
        let distance = |q: &Eigenvalue| (p.re - q.re).hypot(p.im - q.im);
        let nearest =
            (0..b.len()).filter(|&j| !used[j]).min_by(|&i, &j| distance(&b[i]).total_cmp(&distance(&b[j])));
        let Some(j) = nearest else { return f64::INFINITY };
        used[j] = true;
        worst = worst.max(distance(&b[j]));
    }
    worst
}

/// The most QR sweeps per row the eigenvalue iteration takes (LAPACK allows 30): nalgebra's own
/// `complex_eigenvalues` iterates without end, and did on a badly scaled closed loop (issue 30,
/// class 2: attitude_step with an inertia of [3e-3, 3e-3, 1e-2] never finished).
pub const MAX_SWEEPS_PER_ROW: usize = 100;

/// The eigenvalues of a square matrix (real Schur form), sorted by real part, largest first,
/// then by imaginary part: the first one decides stability. `None` when the QR iteration does
/// not converge within [`MAX_SWEEPS_PER_ROW`] sweeps per row.
pub fn eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Eigenvalue>> {
    let schur = nalgebra::Schur::try_new(a.clone(), f64::EPSILON, MAX_SWEEPS_PER_ROW * a.nrows().max(1))?;
    let mut values: Vec<Eigenvalue> =
        schur.complex_eigenvalues().iter().map(|c| Eigenvalue { re: c.re, im: c.im }).collect();
    values.sort_by(|p, q| q.re.total_cmp(&p.re).then(q.im.total_cmp(&p.im)));
    Some(values)
}
