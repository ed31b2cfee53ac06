//! §2.1.1 / §2.1.2 ZYX and W(φ, θ).

#![allow(unused_imports)]
use std::fmt::{self, Write as _};
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::*;
/// Attitudes, body rate and pitch sweep, checked and in radians.
type ParsedRates = (Vec<[f64; 3]>, Vector3<f64>, Vec<f64>);

/// `examples/data/euler_rates.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EulerRatesProblem {
    /// (φ, θ, ψ) in degrees: roll, pitch, yaw, the model's order.
    pub attitudes_deg: Vec<Vec<f64>>,
    /// The body rate ω_B [rad/s] turned into Euler-angle rates at every pitch of the sweep.
    pub body_rate: Vec<f64>,
    /// Pitch angles [deg] of the sweep toward θ = 90°.
    pub pitch_sweep_deg: Vec<f64>,
    #[serde(skip)]
    parsed: Option<ParsedRates>,
}

impl EulerRatesProblem {
    /// Reads and checks a problem file; `Err` names the file and line of the first bad value.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let mut p: EulerRatesProblem = file.parse()?;
        let mut attitudes = Vec::new();
        for (i, a) in p.attitudes_deg.iter().enumerate() {
            attitudes.push(angles_field(&file, &format!("attitudes_deg[{i}]"), a)?);
        }
        let body = vector_field(&file, "body_rate", &p.body_rate)?;
        let mut sweep = Vec::new();
        for &t in &p.pitch_sweep_deg {
            sweep.push(rad(require_finite(&file, "pitch_sweep_deg", t)?));
        }
        p.parsed = Some((attitudes, body, sweep));
        Ok(p)
    }

    /// The answer at each attitude and along the pitch sweep; `Err` if an input is not finite.
    pub fn solve(&self) -> Result<EulerRatesReport, RotationError> {
        let (attitudes, body, sweep) = self.parsed.as_ref().expect("load() parses");
        euler_rates(attitudes, body, sweep)
    }
}

/// §2.1.1/§2.1.2 at one attitude.
#[derive(Debug, Clone, Serialize)]
pub struct RatesAtAttitude {
    /// (φ, θ, ψ)
    pub attitude: [f64; 3],
    /// R = Rz(ψ) Ry(θ) Rx(φ), row-major.
    pub matrix: Mat3<f64>,
    /// max |report §2.1.1 construction − Rz Ry Rx| and |report §1.3 closed form − Rz Ry Rx|
    pub report_construction_error: f64,
    /// max |report §1.3 closed form − Rz Ry Rx|.
    pub report_closed_form_error: f64,
    /// W(φ, θ): ω_B = W Θ̇.
    pub w: Mat3<f64>,
    /// max |the report's W − W|.
    pub report_w_error: f64,
    /// det W (cos θ: zero at θ = ±90°).
    pub det_w: f64,
    /// W⁻¹, or `None` where W is singular.
    pub w_inverse: Option<Mat3<f64>>,
    /// max |W W⁻¹ − I|
    pub inverse_check: Option<f64>,
    /// ω_B = W Θ̇ against a finite difference of R: max |ω × from Rᵀ Ṙ − W Θ̇|
    pub kinematics_check: f64,
}

/// One pitch of the sweep toward θ = 90°, at φ = 0.
#[derive(Debug, Clone, Serialize)]
pub struct RateSweepPoint {
    /// θ in radians.
    pub theta: f64,
    /// (φ̇, θ̇, ψ̇) for the body rate, or None at the singularity.
    pub euler_rates: Option<[f64; 3]>,
}

/// §2.1.1/§2.1.2's answer.
#[derive(Debug, Clone, Serialize)]
pub struct EulerRatesReport {
    /// One entry per attitude of the file.
    pub attitudes: Vec<RatesAtAttitude>,
    /// The body rate ω [rad/s] the sweep converts.
    pub body_rate: [f64; 3],
    /// The pitch sweep.
    pub sweep: Vec<RateSweepPoint>,
}

/// The body rate of a moving attitude, from the matrices alone: ω× = Rᵀ Ṙ by central differences.
fn body_rate_by_differences(attitude: [f64; 3], rates: [f64; 3]) -> Result<Vector3<f64>, RotationError> {
    let h = 1e-6;
    let at = |s: f64| {
        zyx_matrix(attitude[0] + s * rates[0], attitude[1] + s * rates[1], attitude[2] + s * rates[2])
    };
    let r = at(0.0)?;
    let r_dot = (at(h)? - at(-h)?) / (2.0 * h);
    let omega = r.transpose() * r_dot;
    Ok(Vector3::new(
        0.5 * (omega[(2, 1)] - omega[(1, 2)]),
        0.5 * (omega[(0, 2)] - omega[(2, 0)]),
        0.5 * (omega[(1, 0)] - omega[(0, 1)]),
    ))
}

// ANCHOR: euler_rates
// ANCHOR: euler_rates_signature
/// §2.1.1/§2.1.2: the ZYX matrix, W(φ, θ) and its inverse at each attitude, each checked, and the
/// Euler-angle rates a fixed body rate needs as the pitch nears 90°.
pub fn euler_rates(
    attitudes: &[[f64; 3]],
    body_rate: &Vector3<f64>,
    sweep: &[f64],
) -> Result<EulerRatesReport, RotationError> {
    // ANCHOR_END: euler_rates_signature
    let attitudes = attitudes
        .iter()
        .map(|&[phi, theta, psi]| {
            let m = zyx_matrix(phi, theta, psi)?;
            let w = euler_rate_matrix(phi, theta)?;
            let w_inverse = euler_rate_matrix_inverse(phi, theta).ok();
            let rates = [0.3, -0.2, 0.5];
            let by_w = w * Vector3::from(rates);
            let kinematics_check = (body_rate_by_differences([phi, theta, psi], rates)? - by_w).abs().max();
            Ok(RatesAtAttitude {
                attitude: [phi, theta, psi],
                matrix: to_rows(&m),
                report_construction_error: max_abs_diff(&report::zyx_2_1_1(phi, theta, psi), &m),
                report_closed_form_error: max_abs_diff(&report::zyx(psi, theta, phi), &m),
                w: to_rows(&w),
                report_w_error: max_abs_diff(&report::w(phi, theta), &w),
                det_w: w.determinant(),
                inverse_check: w_inverse.map(|wi| max_abs_diff(&(w * wi), &Matrix3::identity())),
                w_inverse: w_inverse.map(|wi| to_rows(&wi)),
                kinematics_check,
            })
        })
        .collect::<Result<_, RotationError>>()?;
    let sweep = sweep
        .iter()
        .map(|&theta| {
            let euler_rates = euler_rate_matrix_inverse(0.0, theta).ok().map(|wi| {
                let r = wi * body_rate;
                [r.x, r.y, r.z]
            });
            RateSweepPoint { theta, euler_rates }
        })
        .collect();
    Ok(EulerRatesReport { attitudes, body_rate: [body_rate.x, body_rate.y, body_rate.z], sweep })
}
// ANCHOR_END: euler_rates

impl fmt::Display for EulerRatesReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut s = String::new();
        for (k, a) in self.attitudes.iter().enumerate() {
            if k > 0 {
                let _ = writeln!(s);
            }
            let _ = writeln!(s, "(φ, θ, ψ) = {}", degs(&a.attitude));
            let _ = writeln!(s, "  R_B^I = Rz(ψ) Ry(θ) Rx(φ)");
            write_matrix(&mut s, "    ", &crate::rotation::to_matrix(&a.matrix), 6);
            let _ = writeln!(
                s,
                "  report §2.1.1 construction: max |difference| {}",
                fixed(a.report_construction_error, 12)
            );
            let _ = writeln!(
                s,
                "  report §1.3 closed form:    max |difference| {}",
                fixed(a.report_closed_form_error, 12)
            );
            let _ = writeln!(s, "  W(φ, θ), ω_B = W (φ̇, θ̇, ψ̇)");
            write_matrix(&mut s, "    ", &crate::rotation::to_matrix(&a.w), 6);
            let _ = writeln!(s, "  report §2.1.2 W: max |difference| {}", fixed(a.report_w_error, 12));
            let _ = writeln!(
                s,
                "  ω_B from Rᵀ Ṙ (differences) against W Θ̇: max |difference| {}",
                fixed(a.kinematics_check, 6)
            );
            let _ = writeln!(s, "  det W = {} (= cos θ)", fixed(a.det_w, 6));
            match (&a.w_inverse, a.inverse_check) {
                (Some(wi), Some(e)) => {
                    let _ = writeln!(s, "  W⁻¹");
                    write_matrix(&mut s, "    ", &crate::rotation::to_matrix(wi), 6);
                    let _ = writeln!(s, "  max |W W⁻¹ − I| = {}", fixed(e, 12));
                }
                _ => {
                    let _ = writeln!(s, "  W⁻¹: none, W is singular (cos θ = 0)");
                }
            }
        }
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "Euler-angle rates for ω_B = {} rad/s at φ = 0, as θ nears 90°",
            vec3(&self.body_rate, 3)
        );
        let _ = writeln!(s, "{:>10}{:>14}{:>14}{:>14}", "θ [°]", "φ̇ [rad/s]", "θ̇ [rad/s]", "ψ̇ [rad/s]");
        for p in &self.sweep {
            match &p.euler_rates {
                Some(r) => {
                    let _ = writeln!(
                        s,
                        "{:>10}{:>14}{:>14}{:>14}",
                        fixed(deg(p.theta), 3),
                        fixed(r[0], 6),
                        fixed(r[1], 6),
                        fixed(r[2], 6)
                    );
                }
                None => {
                    let _ = writeln!(s, "{:>10}   singular: W⁻¹ does not exist", fixed(deg(p.theta), 3));
                }
            }
        }
        f.write_str(&s)
    }
}
