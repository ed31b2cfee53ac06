//! The bundled airframes side by side, and the first closed loop flown on each through the sim
//! core: what the vehicle files say, what follows from them (mixing matrix, hover speed, thrust
//! margin), and the hover hold from rest to z = 1 m, ψ = 0.2 rad.

use std::fmt;

use nalgebra::SVector;
use serde::Serialize;

use super::dynamics::{EulerModel, EulerState};
use super::hover_hold::{HoverGains, HoverHold};
use super::vehicle::Vehicle;
use crate::fixed::fixed;
use crate::sim::{ClosedLoopRun, Integrator, LoopSettings, Outcome, SimulationError, run_closed_loop};

/// The hover hold's reference: z = 1 m, ψ = 0.2 rad, from rest at the origin.
pub const HOVER_REFERENCE: [f64; 2] = [1.0, 0.2];

/// How the hover hold is flown on every airframe: 10 s, controller at 500 Hz, RK4 at 1 ms,
/// logged every 10 ms.
pub const HOVER_SETTINGS: LoopSettings = LoopSettings {
    horizon: 10.0,
    control_period: 0.002,
    integrator: Integrator::Rk4 { step: 0.001 },
    log_every: 5,
};

/// One airframe and its flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AirframeFlight {
    /// The airframe, as its file gives it.
    pub vehicle: Vehicle,
    /// Its hover-hold flight.
    pub run: ClosedLoopRun,
}

/// Every airframe given, with its hover-hold flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AirframeReport {
    /// The hover-hold gains every airframe is flown with.
    pub gains: HoverGains,
    /// How every flight runs ([`HOVER_SETTINGS`]).
    pub settings: LoopSettings,
    /// One flight per airframe, in the order given.
    pub flights: Vec<AirframeFlight>,
}

// ANCHOR: fly_airframes
// ANCHOR: fly_airframes_signature
/// Flies the hover hold (default gains) on each vehicle through the closed-loop runner.
pub fn fly_airframes(vehicles: &[Vehicle]) -> Result<AirframeReport, SimulationError> {
    // ANCHOR_END: fly_airframes_signature
    let reference = |_t: f64| SVector::<f64, 2>::from(HOVER_REFERENCE);
    let mut flights = Vec::new();
    for vehicle in vehicles {
        let mut controller = HoverHold::new(vehicle, HoverGains::DEFAULT);
        let run = run_closed_loop(
            &EulerModel { vehicle },
            &mut controller,
            &reference,
            EulerState::zeros(),
            HOVER_SETTINGS,
            &mut [],
        )?;
        flights.push(AirframeFlight { vehicle: vehicle.clone(), run });
    }
    Ok(AirframeReport { gains: HoverGains::DEFAULT, settings: HOVER_SETTINGS, flights })
}
// ANCHOR_END: fly_airframes

/// The first time after which |z − z_ref| stays within 2 % of the step.
fn settling_time(run: &ClosedLoopRun) -> Option<f64> {
    let errors = run.log.channel("error z")?;
    let band = 0.02 * HOVER_REFERENCE[0];
    let last_out = errors.iter().rposition(|e| e.abs() > band);
    match last_out {
        None => Some(0.0),
        Some(i) if i + 1 < errors.len() => Some(run.log.times[i + 1]),
        Some(_) => None,
    }
}

fn largest(run: &ClosedLoopRun, channels: &[&str]) -> f64 {
    channels.iter().filter_map(|c| run.log.channel(c)).flatten().fold(0.0, f64::max)
}

impl fmt::Display for AirframeReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let g = &self.gains;
        writeln!(f, "Bundled airframes, and the hover hold flown on each")?;
        writeln!(
            f,
            "Hover hold: kp_z {}, kd_z {}, ki_z {}, attitude kp {}, kd {}; controller every {} s,\nRK4 step {} s; from rest to z = {} m, ψ = {} rad",
            fixed(g.kp_z, 1),
            fixed(g.kd_z, 1),
            fixed(g.ki_z, 1),
            fixed(g.kp_attitude, 1),
            fixed(g.kd_attitude, 1),
            fixed(self.settings.control_period, 3),
            match self.settings.integrator {
                Integrator::Rk4 { step } => fixed(step, 3).to_string(),
                other => other.to_string(),
            },
            fixed(HOVER_REFERENCE[0], 1),
            fixed(HOVER_REFERENCE[1], 1),
        )?;
        for flight in &self.flights {
            let v = &flight.vehicle;
            writeln!(f)?;
            writeln!(f, "{}", v.name)?;
            writeln!(
                f,
                "  m = {} kg, I = [{}, {}, {}] kg m², L = {} m",
                fixed(v.mass, 3),
                sci(v.inertia[0]),
                sci(v.inertia[1]),
                sci(v.inertia[2]),
                fixed(v.arm_length, 3)
            )?;
            writeln!(
                f,
                "  k = {} N s², b = {} N m s²",
                sci(v.thrust_coefficient),
                sci(v.drag_torque_coefficient)
            )?;
            write!(f, "  rotors:")?;
            for (i, r) in v.rotors.iter().enumerate() {
                let p = v.rotor_position(i);
                let spin = if r.spin.sign() > 0.0 { "ccw" } else { "cw" };
                write!(f, " {}({}, {}) {spin}", i + 1, fixed(p.x, 4), fixed(p.y, 4))?;
            }
            writeln!(f, " [m]")?;
            writeln!(f, "  mixing matrix M ([T, τx, τy, τz] = M [Ω1², …, Ω4²]):")?;
            let m = v.mixing_matrix();
            for row in 0..4 {
                let cells: Vec<String> = (0..4).map(|c| format!("{:>12}", sci(m[(row, c)]))).collect();
                writeln!(f, "    {}", cells.join(""))?;
            }
            write!(f, "  hover speed Ω0 = {} rad/s", fixed(v.hover_speed(), 3))?;
            match v.max_rotor_speed {
                Some(max) => {
                    let margin = 4.0 * v.thrust_coefficient * max * max / (v.mass * v.gravity);
                    writeln!(
                        f,
                        "; limit {} rad/s: thrust up to {} × weight",
                        fixed(max, 1),
                        fixed(margin, 3)
                    )?
                }
                None => writeln!(f, "; no rotor speed limit")?,
            }
            if v.quadratic_drag.is_some() {
                writeln!(f, "  quadratic air drag ½ρC_dA = {} kg/m", sci(v.quadratic_drag_coefficient()))?;
            }
            let run = &flight.run;
            match &run.outcome {
                Outcome::Completed if settling_time(run).is_none() => {
                    // Issue 30, class 4: a hold that never held printed z = 51222342194.273949 m
                    // as a result, "within 2 % of the step from t = (never) s".
                    let last = run.log.len() - 1;
                    let z = run.log.row(last)[run.log.index("z").expect("logged channel")];
                    writeln!(
                        f,
                        "  hover hold FAILED: z = {} m at t = {} s, {} m asked; it never stayed within 2 % of the step",
                        crate::data::shown(z),
                        fixed(run.log.times[last], 1),
                        crate::data::shown(HOVER_REFERENCE[0])
                    )?;
                }
                Outcome::Completed => {
                    let last = run.log.len() - 1;
                    let at = |c: &str| run.log.row(last)[run.log.index(c).expect("logged channel")];
                    writeln!(
                        f,
                        "  hover hold: z = {} m, ψ = {} rad at t = {} s; within 2 % of the step from t = {} s",
                        fixed(at("z"), 6),
                        fixed(at("ψ"), 6),
                        fixed(run.log.times[last], 1),
                        settling_time(run).map_or("(never)".to_string(), |t| fixed(t, 2).to_string())
                    )?;
                    writeln!(
                        f,
                        "    largest rotor speed {} rad/s ({} control updates)",
                        fixed(largest(run, &["Ω1", "Ω2", "Ω3", "Ω4"]), 3),
                        run.control_updates
                    )?;
                }
                Outcome::Stopped { t, reason } => {
                    writeln!(f, "  hover hold STOPPED at t = {} s: {reason}", fixed(*t, 3))?
                }
            }
        }
        Ok(())
    }
}

/// A value in scientific notation with four significant digits (these constants span ten
/// orders of magnitude), never `-0`.
fn sci(v: f64) -> String {
    if v == 0.0 { "0".to_string() } else { format!("{v:.3e}") }
}
