//! The basis the minimum-snap QP is solved in: one in which every segment's cost is the sum of
//! squares of its unknowns (Hessian block = identity, condition number 1 at every degree).
//!
//! On a segment, in scaled time τ ∈ [0, 1] and with k the derivative minimised, the unknowns of
//! one axis are u_0 … u_n and
//!
//! x(τ) = Σ_{i<k} u_i τ^i / i!  +  Σ_{i≥k} u_i φ_i(τ),  φ_i^(k) = ℓ_{i−k},  φ_i^(r)(0) = 0 (r < k),
//!
//! with ℓ_j(τ) = √(2j+1) P_j(2τ − 1) the shifted Legendre polynomials, orthonormal on [0, 1].
//! So u_0 … u_{k−1} are x, dx/dτ, … at τ = 0, the k-th derivative is Σ u_i ℓ_{i−k}, and
//! ∫₀¹ (d^k x/dτ^k)² dτ = Σ_{i≥k} u_i² exactly. Every φ_i and its derivatives are kept as
//! Legendre series in x = 2τ − 1 (integration and differentiation of a Legendre series are exact
//! three-term formulas) and evaluated by the Legendre recurrence, which is stable on [−1, 1]: no
//! monomial, and no cancellation of large coefficients, enters the QP.
//!
//! The answer is handed back in the monomial coefficients of τ ([`to_monomial`]). That step is
//! where monomials come back: the monomial coefficients of P_j(2τ − 1) are integers as large as
//! C(j, m) C(j + m, m) (5.7e10 for j = 16, the top of degree 20), so a coefficient c_m carries
//! an absolute rounding error of about 1e-16 Σ_i |M_mi u_i|, and x(τ) = Σ c_m τ^m then loses what
//! the cancellation among the c_m (up to 1e8 m at degree 20) costs. Measured on the §7.3 hoops
//! (`monomial_conversion_is_accurate_to_degree_20` in min_snap.rs): the monomial form differs
//! from the Legendre form by at most 1.7e-12 m, 2.3e-12 m/s and 6.8e-11 m/s² at degree 9, and
//! by 4.1e-8 m, 1.0e-7 m/s and 4.4e-7 m/s² at degree 20: harmless for a path, its figures and a
//! flight. What the monomial form cannot carry at a high degree is the cost cᵀHc: its terms are
//! many orders of magnitude above the sum they cancel to, so at degree 20 it comes out 16 % high. The
//! [`PiecewiseTrajectory`](super::min_snap::PiecewiseTrajectory) stays monomial (its layout is
//! public, and built by hand in tests); the cost of a high degree is taken in the basis solved
//! ([`SolveInfo::objective`](super::min_snap::SolveInfo::objective)).

/// Legendre series a (Σ a_j P_j(x)) → its integral from x = −1, as a series in x, times ½
/// (the integral in τ = (x + 1)/2). ∫ P_0 = P_1 + P_0, ∫ P_j = (P_{j+1} − P_{j−1}) / (2j + 1).
fn integrate(a: &[f64]) -> Vec<f64> {
    let mut b = vec![0.0; a.len() + 1];
    for (j, &v) in a.iter().enumerate() {
        if j == 0 {
            b[0] += 0.5 * v;
            b[1] += 0.5 * v;
        } else {
            let w = 0.5 * v / (2 * j + 1) as f64;
            b[j + 1] += w;
            b[j - 1] -= w;
        }
    }
    b
}

/// Legendre series a → its derivative in τ (twice its derivative in x):
/// d/dx Σ a_p P_p = Σ_j (2j + 1) (Σ_{p > j, p − j odd} a_p) P_j.
fn differentiate(a: &[f64]) -> Vec<f64> {
    (0..a.len())
        .map(|j| {
            let sum: f64 = (j + 1..a.len()).step_by(2).map(|p| a[p]).sum();
            2.0 * (2 * j + 1) as f64 * sum
        })
        .collect()
}

/// Σ a_j P_j(x), by the three-term recurrence (j + 1) P_{j+1} = (2j + 1) x P_j − j P_{j−1}.
fn evaluate(a: &[f64], x: f64) -> f64 {
    let (mut previous, mut current) = (0.0, 1.0);
    let mut total = 0.0;
    for (j, &v) in a.iter().enumerate() {
        total += v * current;
        let next = ((2 * j + 1) as f64 * x * current - j as f64 * previous) / (j + 1) as f64;
        previous = current;
        current = next;
    }
    total
}

fn factorial(i: usize) -> f64 {
    (1..=i).map(|v| v as f64).product()
}

/// The r-th τ-derivative of φ_i (i ≥ k) as a Legendre series in x = 2τ − 1.
fn series(k: usize, i: usize, r: usize) -> Vec<f64> {
    let j = i - k;
    let mut a = vec![0.0; j + 1];
    a[j] = ((2 * j + 1) as f64).sqrt();
    if r < k {
        for _ in r..k {
            a = integrate(&a);
        }
    } else {
        for _ in k..r {
            a = differentiate(&a);
        }
    }
    a
}

/// d^r/dτ^r of the n + 1 basis functions of degree n (k: the derivative minimised) at τ.
pub fn basis_row(n: usize, k: usize, r: usize, tau: f64) -> Vec<f64> {
    (0..=n)
        .map(|i| {
            if i < k {
                if i < r { 0.0 } else { tau.powi((i - r) as i32) / factorial(i - r) }
            } else {
                evaluate(&series(k, i, r), 2.0 * tau - 1.0)
            }
        })
        .collect()
}

/// The cost of one segment in this basis: ∫₀¹ (d^k x/dτ^k)² dτ = uᵀ H u with H = diag(0 … 0, 1 … 1)
/// (k zeros): the diagonal of H.
pub fn cost_diagonal(n: usize, k: usize) -> Vec<f64> {
    (0..=n).map(|i| if i < k { 0.0 } else { 1.0 }).collect()
}

/// M with c = M u: the monomial coefficients c_m (of τ^m) of the basis coefficients u,
/// `m[row m][column i]`. The monomial coefficients of P_j(2τ − 1) are
/// (−1)^(j+m) C(j, m) C(j + m, m), integers, exact in double precision up to j = 25 (and to a
/// relative 1e-16 above); each integration in τ from 0 maps τ^m to τ^(m+1) / (m + 1).
pub fn to_monomial(n: usize, k: usize) -> Vec<Vec<f64>> {
    let mut m = vec![vec![0.0; n + 1]; n + 1];
    for i in 0..=n {
        if i < k {
            m[i][i] = 1.0 / factorial(i);
            continue;
        }
        let j = i - k;
        let scale = ((2 * j + 1) as f64).sqrt();
        let choose = |a: usize, b: usize| (0..b).fold(1.0, |acc, t| acc * (a - t) as f64 / (t + 1) as f64);
        for p in 0..=j {
            let sign = if (j + p) % 2 == 0 { 1.0 } else { -1.0 };
            let value = sign * choose(j, p).round() * choose(j + p, p).round() * scale;
            // k integrations: τ^p → τ^(p+k) p! / (p + k)!
            let shrink: f64 = (p + 1..=p + k).map(|v| v as f64).product();
            m[p + k][i] = value / shrink;
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The k-th derivative is ℓ_{i−k}, the lower ones vanish at τ = 0, and the ℓ are orthonormal.
    #[test]
    fn basis_is_orthonormal_in_its_kth_derivative() {
        let (n, k) = (20, 4);
        // Gauss-free check: Simpson on a fine grid of the k-th derivative rows.
        let steps = 4000;
        let mut gram = vec![vec![0.0; n + 1]; n + 1];
        for s in 0..=steps {
            let tau = s as f64 / steps as f64;
            let w = if s == 0 || s == steps {
                1.0
            } else if s % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let row = basis_row(n, k, k, tau);
            for a in 0..=n {
                for b in 0..=n {
                    gram[a][b] += w * row[a] * row[b] / (3.0 * steps as f64);
                }
            }
        }
        for a in 0..=n {
            for b in 0..=n {
                let expect = if a == b && a >= k { 1.0 } else { 0.0 };
                assert!((gram[a][b] - expect).abs() < 1e-6, "{a} {b}: {}", gram[a][b]);
            }
        }
        for r in 0..k {
            let row = basis_row(n, k, r, 0.0);
            for i in k..=n {
                assert!(row[i].abs() < 1e-14, "φ_{i}^({r})(0) = {}", row[i]);
            }
        }
    }

    /// The monomial form of every basis function agrees with its Legendre form, value and
    /// derivatives, at degree 20, to the rounding its cancellation allows (1e-14 of the sum of the
    /// magnitudes of its terms; those sums reach 1e12 at degree 20, which is why the QP is not
    /// solved in monomials).
    #[test]
    fn monomial_form_matches() {
        let (n, k) = (20, 4);
        let m = to_monomial(n, k);
        for r in 0..=6 {
            for step in 0..=50 {
                let tau = step as f64 / 50.0;
                let row = basis_row(n, k, r, tau);
                for i in 0..=n {
                    let terms: Vec<f64> = (r..=n)
                        .map(|p| m[p][i] * super::super::min_snap::falling(p, r) * tau.powi((p - r) as i32))
                        .collect();
                    let mono: f64 = terms.iter().sum();
                    let size: f64 = terms.iter().map(|v| v.abs()).sum();
                    assert!((mono - row[i]).abs() <= 1e-14 * size + 1e-12, "i {i} r {r} τ {tau}");
                }
            }
        }
    }
}
