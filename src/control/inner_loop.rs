//! The attitude loop as the position loop sees it (§3.3): per tilt axis, the closed loop from the
//! tilt reference to the tilt at hover, on paper ([`TransferFunction::pid_loop`]), for both places
//! the derivative can be taken. Same poles; the derivative on the error adds the zeros of
//! K_d s² + K_p s + K_i, which pass the reference's rate and widen the loop's bandwidth, at the
//! price of a kick when the reference steps.

use std::fmt;

use serde::Serialize;

use super::pid::{DerivativeOf, PidGains};
use super::spec::PidSpec;
use super::transfer::TransferFunction;
use crate::fixed::fixed;
use crate::sim::Eigenvalue;

/// One variant of the inner loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InnerLoop {
    /// Where its derivative is taken.
    pub derivative_of: DerivativeOf,
    /// Whether this is the variant the data file flies.
    pub flown: bool,
    /// The zeros of θ*→θ [1/s].
    pub zeros: Vec<Eigenvalue>,
    /// Its poles [1/s] (the same for both variants).
    pub poles: Vec<Eigenvalue>,
    /// Where |T(jω)| falls to 1/√2 of |T(0)| [rad/s]; `None` if below 1e4 rad/s it never does.
    pub bandwidth: Option<f64>,
}

/// Both variants for the attitude PID `attitude` (no drag on the rotation), measured rate first.
pub fn inner_loops(attitude: &PidSpec) -> Vec<InnerLoop> {
    let gains = PidGains::new(attitude.kp, attitude.ki, attitude.kd);
    [DerivativeOf::Measurement, DerivativeOf::Error]
        .into_iter()
        .map(|of| {
            let t = TransferFunction::pid_loop(gains, 0.0, of);
            InnerLoop {
                derivative_of: of,
                flown: of == attitude.derivative_of,
                zeros: t.zeros(),
                poles: t.poles(),
                bandwidth: t.bandwidth(),
            }
        })
        .collect()
}

fn complex(e: &Eigenvalue) -> String {
    if e.im == 0.0 {
        fixed(e.re, 4).to_string()
    } else {
        format!("{} {} {}i", fixed(e.re, 4), if e.im < 0.0 { "-" } else { "+" }, fixed(e.im.abs(), 4))
    }
}

/// The table of both variants.
pub fn write_inner_loops(f: &mut fmt::Formatter<'_>, loops: &[InnerLoop]) -> fmt::Result {
    writeln!(
        f,
        "The attitude loop as the position loop sees it: θ* → θ per tilt axis at hover, continuous time,"
    )?;
    writeln!(
        f,
        "T(s) = N(s) / (s³ + K_d s² + K_p s + K_i), N = K_p s + K_i (derivative on the measurement) or K_d s² + K_p s + K_i (on the error)"
    )?;
    writeln!(
        f,
        "derivative on          zeros [1/s]          poles [1/s]                                       bandwidth [rad/s]"
    )?;
    for l in loops {
        let name = match l.derivative_of {
            DerivativeOf::Measurement => "measured rate",
            DerivativeOf::Error => "error",
        };
        let name = if l.flown { format!("{name} (flown)") } else { name.to_string() };
        let zeros: Vec<String> = l.zeros.iter().map(complex).collect();
        let poles: Vec<String> = l.poles.iter().map(complex).collect();
        let bandwidth = l.bandwidth.map_or("none".to_string(), |b| fixed(b, 4).to_string());
        writeln!(f, "{name:<22} {:<20} {:<48} {bandwidth:>10}", zeros.join(", "), poles.join(", "))?;
    }
    Ok(())
}
