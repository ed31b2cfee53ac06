//! Why the attitude steps creep to their reference (§3.1–3.2): each loop on paper (see
//! [`transfer`](super::transfer)) has a slow real pole right next to the PI zero −K_i/K_p, so the
//! pole's term in the step response is small. Its residue, not its time constant alone, says how
//! far short the response still is at the end of a run.

use std::fmt;

use nalgebra::Complex;
use serde::Serialize;

use super::pid::{DerivativeOf, PidGains};
use super::spec::PidSpec;
use super::transfer::TransferFunction;
use crate::fixed::fixed;
use crate::model::Vehicle;

/// The settling band of the chapter's step metrics, as a fraction of the step.
const BAND: f64 = 0.02;

/// The slow pole of one loop and what it leaves of a unit step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SlowTail {
    /// Which loops: "roll, pitch, yaw" or "altitude".
    pub name: String,
    /// The PI zero −K_i/K_p [1/s].
    pub zero: f64,
    /// The real pole nearest 0 [1/s].
    pub slow_pole: f64,
    /// Its residue in the step response: y(t) ∋ residue · e^(pole t), in units of the step.
    pub residue: f64,
    /// 1 / |slow pole| [s].
    pub time_constant: f64,
    /// From when the slow term alone stays inside the 2 % band [s] (0 if it always does).
    pub inside_band_after: f64,
    /// The run's horizon [s].
    pub horizon: f64,
    /// r − y at the horizon, every pole's term summed, in units of the step.
    pub error_at_horizon: f64,
}

impl SlowTail {
    /// The loop with `gains` (derivative on the measured rate) on ÿ = u − `drag` ẏ, over `horizon`.
    pub fn of(name: &str, gains: PidGains, drag: f64, horizon: f64) -> Self {
        let t = TransferFunction::pid_loop(gains, drag, DerivativeOf::Measurement);
        let poles = t.poles();
        // Sorted by real part, largest first: the first real pole is the slowest one.
        let slow =
            poles.iter().find(|p| p.im.abs() <= 1e-12 * p.re.abs().max(1.0)).copied().unwrap_or(poles[0]);
        let residue = t.step_residue(Complex::new(slow.re, slow.im)).re;
        let error_at_horizon = -poles
            .iter()
            .map(|p| {
                let p = Complex::new(p.re, p.im);
                (t.step_residue(p) * (p * horizon).exp()).re
            })
            .sum::<f64>()
            + (1.0 - t.at(Complex::new(0.0, 0.0)).re);
        Self {
            name: name.to_string(),
            zero: -gains.ki / gains.kp,
            slow_pole: slow.re,
            residue,
            time_constant: 1.0 / slow.re.abs(),
            inside_band_after: ((residue.abs() / BAND).ln() / slow.re.abs()).max(0.0),
            horizon,
            error_at_horizon,
        }
    }

    /// The angle loops and the altitude loop of the chapter's attitude controller.
    pub fn of_controller(vehicle: &Vehicle, angles: &PidSpec, altitude: &PidSpec, horizon: f64) -> Vec<Self> {
        let gains = |s: &PidSpec| PidGains::new(s.kp, s.ki, s.kd);
        vec![
            Self::of("roll, pitch, yaw", gains(angles), 0.0, horizon),
            Self::of("altitude", gains(altitude), vehicle.linear_drag[2] / vehicle.mass, horizon),
        ]
    }
}

/// What the slow tails predict for one step: r − y at the end of the run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TailPrediction {
    /// The step's name.
    pub step: String,
    /// The stepped channel ("φ", "θ", "ψ", "z").
    pub channel: String,
    /// r − y at the horizon by its loop on paper, in SI (rad or m).
    pub error: f64,
}

/// The table of the slow tails (the attitude steps' answer prints it).
pub fn write_slow_tails(f: &mut fmt::Formatter<'_>, tails: &[SlowTail]) -> fmt::Result {
    writeln!(
        f,
        "The slow tail, each loop on paper (continuous time): T(s) = (K_p s + K_i) / (s³ + K_d' s² + K_p s + K_i),"
    )?;
    writeln!(f, "K_d' = K_d (+ D/m for z); step response y(t) = 1 + Σ residue · e^(pole · t)")?;
    let end = tails.first().map_or(0.0, |t| t.horizon);
    writeln!(
        f,
        "loop              zero -K_i/K_p  slow pole  its residue  1/|pole|  slow term inside 2 %  r - y at {} s",
        fixed(end, 1)
    )?;
    writeln!(
        f,
        "                          [1/s]      [1/s]    [of step]       [s]          after [s]        [of step]"
    )?;
    for t in tails {
        writeln!(
            f,
            "{:<16} {:>15} {:>10} {:>12} {:>9} {:>20} {:>16}",
            t.name,
            fixed(t.zero, 4),
            fixed(t.slow_pole, 4),
            fixed(t.residue, 4),
            fixed(t.time_constant, 2),
            fixed(t.inside_band_after, 2),
            fixed(t.error_at_horizon, 5),
        )?;
    }
    Ok(())
}
