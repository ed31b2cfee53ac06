//! What the simulator integrates: a dynamics f(t, x, u) with the input as an argument, and the
//! reasons a run can stop before its horizon.

use nalgebra::SVector;
use serde::Serialize;

/// A state component beyond this magnitude ends a run as diverged (well before overflow).
pub const DIVERGENCE_BOUND: f64 = 1e15;

// ANCHOR: dynamics
/// ẋ = f(t, x, u) with N states and M inputs, plus the range of states the model is valid in.
///
/// The input is an argument (not a field) so that one model serves an open-loop run (u held, or
/// a function of time) and a closed loop (u from a controller between integration steps).
pub trait Dynamics<const N: usize, const M: usize> {
    /// ẋ at time `t`, state `x`, input `u`.
    fn derivative(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N>;

    /// `Err` when the state is outside the range the model is valid in. The default accepts
    /// every finite state within [`DIVERGENCE_BOUND`].
    fn check(&self, x: &SVector<f64, N>) -> Result<(), StopReason> {
        require_bounded(x)
    }

    /// Names of the state components, as the log's channels call them.
    fn state_names(&self) -> [&'static str; N];

    /// Names of the inputs, as the log's channels call them.
    fn input_names(&self) -> [&'static str; M];

    /// What the model is, for a printed run.
    fn name(&self) -> &'static str;
}
// ANCHOR_END: dynamics

/// The default validity check: every component finite and within [`DIVERGENCE_BOUND`].
pub fn require_bounded<const N: usize>(x: &SVector<f64, N>) -> Result<(), StopReason> {
    if x.iter().all(|v| v.is_finite() && v.abs() <= DIVERGENCE_BOUND) { Ok(()) } else { Err(StopReason::Diverged) }
}

/// Why a run ended before its horizon. Each is a result the book explains, never a panic.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum StopReason {
    /// A state component became NaN or infinite, or beyond [`DIVERGENCE_BOUND`].
    Diverged,
    /// The Euler form reached its pitch limit (θ near ±90°).
    GimbalLock,
    /// The integrator could not continue (step size underflow, too many steps, stiffness).
    IntegratorGaveUp(String),
    /// A watched channel left the bounds a run set for it.
    LeftBounds {
        /// The watched channel's name.
        channel: String,
        /// Its value when it left.
        value: f64,
        /// The lower bound.
        min: f64,
        /// The upper bound.
        max: f64,
    },
    /// The vehicle touched an obstacle (the simulation chapter's walls).
    Contact {
        /// The obstacle's name.
        obstacle: String,
        /// Where the vehicle was at contact (world frame) [m].
        position: [f64; 3],
    },
    /// The controller gave an output that is NaN or infinite.
    ControllerNotFinite {
        /// The input channel that is not finite.
        channel: String,
        /// Its value (NaN or ±∞).
        value: f64,
    },
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::fixed::fixed;
        match self {
            StopReason::Diverged => write!(f, "the state diverged (a component beyond 1e15 or not finite)"),
            StopReason::GimbalLock => {
                write!(f, "pitch reached 89°: the Euler angles are near gimbal lock (θ = ±90°)")
            }
            StopReason::IntegratorGaveUp(m) => write!(f, "the integrator gave up: {m}"),
            StopReason::LeftBounds { channel, value, min, max } => write!(
                f,
                "{channel} = {} left its bounds [{}, {}]",
                fixed(*value, 6),
                fixed(*min, 6),
                fixed(*max, 6)
            ),
            StopReason::Contact { obstacle, position } => write!(
                f,
                "contact with {obstacle} at [{}, {}, {}] m",
                fixed(position[0], 3),
                fixed(position[1], 3),
                fixed(position[2], 3)
            ),
            StopReason::ControllerNotFinite { channel, value } => {
                write!(f, "the controller's output {channel} is not finite ({value})")
            }
        }
    }
}
