//! The open-loop runs as the CasADi cross-check reads them (`snapshots/open_loop.json.snap`): a
//! few states of each run, and everything the text answer shows besides, from the same
//! [`OpenLoopStudy`].

use serde::Serialize;

use super::dynamics::Sample;
use super::open_loop::{ClosedForm, OpenLoopStudy, table_rows};
use super::vehicle::Vehicle;
use crate::sim::Outcome;

/// What the CasADi cross-check reads: for each run, the states of both forms at a few sample
/// times (about 20, evenly spread), as plain state vectors; and what the text shows besides
/// (the vehicle, each run's thrust, torque, closed form and the rows of its tables).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OpenLoopCheck {
    /// Relative tolerance of the runs.
    pub rtol: f64,
    /// Absolute tolerance of the runs.
    pub atol: f64,
    /// The vehicle flown.
    pub vehicle: Vehicle,
    /// Its hover speed Ω0 [rad/s].
    pub hover_speed: f64,
    /// One entry per run.
    pub runs: Vec<RunCheck>,
}

/// One run's states as the CasADi cross-check reads them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunCheck {
    /// The run's name.
    pub name: String,
    /// Ω1..Ω4 [rad/s], held constant.
    pub rotor_speeds: [f64; 4],
    /// [s]
    pub horizon: f64,
    /// Where the Euler form stopped early (gimbal lock), if it did.
    pub euler_stopped_at: Option<f64>,
    /// [t, x, y, z, ẋ, ẏ, ż, φ, θ, ψ, ωx, ωy, ωz]
    pub euler: Vec<Vec<f64>>,
    /// [t, x, y, z, ẋ, ẏ, ż, qw, qx, qy, qz, ωx, ωy, ωz]
    pub quaternion: Vec<Vec<f64>>,
    /// The linear model: [t, δx (12)]
    pub linear: Vec<Vec<f64>>,
    /// T [N] from the rotor speeds.
    pub thrust: f64,
    /// T over the weight m g.
    pub thrust_to_weight: f64,
    /// τ [N m], body frame.
    pub torque: [f64; 3],
    /// The exact z and ψ where the thrust stays vertical; `None` otherwise.
    pub closed_form: Option<ClosedForm>,
    /// The rows the text's tables show ([`table_rows`]): [t, x, y, z, φ, θ, ψ], the Euler form's.
    pub euler_table: Vec<[f64; 7]>,
    /// The same rows of the quaternion form (its attitude as Euler angles).
    pub quaternion_table: Vec<[f64; 7]>,
}

/// A table row as the text shows it: [t, x, y, z, φ, θ, ψ].
fn shown_rows(samples: &[Sample]) -> Vec<[f64; 7]> {
    table_rows(samples)
        .into_iter()
        .map(|s| [s.t, s.position[0], s.position[1], s.position[2], s.euler[0], s.euler[1], s.euler[2]])
        .collect()
}

fn thinned(samples: &[Sample], row: impl Fn(&Sample) -> Vec<f64>) -> Vec<Vec<f64>> {
    let every = (samples.len() / 20).max(1);
    let mut rows: Vec<Vec<f64>> = samples.iter().step_by(every).map(&row).collect();
    if (samples.len() - 1) % every != 0 {
        rows.push(row(samples.last().expect("a run has samples")));
    }
    rows
}

impl OpenLoopStudy {
    /// The states the CasADi cross-check recomputes (see [`OpenLoopCheck`]).
    pub fn check_points(&self) -> OpenLoopCheck {
        let euler_row = |s: &Sample| {
            let mut v = vec![s.t];
            v.extend(s.position.iter().chain(&s.velocity).chain(&s.euler).chain(&s.body_rate));
            v
        };
        let quaternion_row = |s: &Sample| {
            let mut v = vec![s.t];
            v.extend(s.position.iter().chain(&s.velocity).chain(&s.quaternion).chain(&s.body_rate));
            v
        };
        OpenLoopCheck {
            rtol: self.tolerances.rtol,
            atol: self.tolerances.atol,
            vehicle: self.vehicle.clone(),
            hover_speed: self.vehicle.hover_speed(),
            runs: self
                .runs
                .iter()
                .map(|r| RunCheck {
                    name: r.spec.name.clone(),
                    rotor_speeds: r.spec.rotor_speeds,
                    horizon: r.spec.horizon,
                    euler_stopped_at: match &r.euler.outcome {
                        Outcome::Completed => None,
                        Outcome::Stopped { t, .. } => Some(*t),
                    },
                    euler: thinned(&r.euler.samples, euler_row),
                    quaternion: thinned(&r.quaternion.samples, quaternion_row),
                    linear: thinned(&r.linear.samples, euler_row),
                    thrust: r.thrust,
                    thrust_to_weight: r.thrust_to_weight,
                    torque: r.torque,
                    closed_form: r.closed_form.clone(),
                    euler_table: shown_rows(&r.euler.samples),
                    quaternion_table: shown_rows(&r.quaternion.samples),
                })
                .collect(),
        }
    }
}
