//! Ziegler–Nichols tuning, automated (report §3.1, §3.3): with K_i = K_d = 0 in the loop under
//! test, raise K_p by bisection until a step's oscillation neither grows nor decays (the
//! ultimate gain K_u), read the period T_u off the response, and turn the pair into gains.
//!
//! ```text
//! classic rule (parallel form):  K_p = 0.6 K_u,  K_i = 1.2 K_u / T_u,  K_d = 0.075 K_u T_u
//! the report's rule:             K_p = 0.6 K_c,  K_i = 2 / T_c,        K_d = T_c / 8
//! ```
//!
//! The report's K_i and K_d are the classic rule's time constants (T_i = T_u / 2, T_d = T_u / 8
//! of the standard form K_p (1 + 1/(T_i s) + T_d s)) used as gains without the factor K_p.

use serde::Serialize;

use super::attitude::{AttitudeController, AttitudeSettings};
use super::flight::{ModelKind, fly, step_reference};
use super::pid::{PidGains, PidSettings};
use super::position::PositionController;
use crate::model::{EulerState, Vehicle};
use crate::sim::{ClosedLoopRun, LoopSettings, SimulationError};
use nalgebra::SVector;

/// The loop a search tunes; the others keep the gains they are given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TunedLoop {
    /// Roll φ in the attitude loop.
    Roll,
    /// Altitude z.
    Altitude,
    /// Position x around the attitude loop (§3.3).
    X,
}

impl TunedLoop {
    /// The log channel the loop tracks.
    pub fn channel(self) -> &'static str {
        match self {
            TunedLoop::Roll => "φ",
            TunedLoop::Altitude => "z",
            TunedLoop::X => "x",
        }
    }

    /// The reference vector of a step of `size` (rad for roll, m otherwise) in this loop's
    /// controller: (φ*, θ*, ψ*, z*) for the attitude loop, (x*, y*, z*, ψ*) for position.
    fn reference(self, size: f64) -> SVector<f64, 4> {
        let mut r = SVector::<f64, 4>::zeros();
        match self {
            TunedLoop::Roll | TunedLoop::X => r[0] = size,
            TunedLoop::Altitude => r[3] = size,
        }
        r
    }
}

/// What a search needs besides the gain it varies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopUnderTest {
    /// The loop whose K_p is varied.
    pub tuned: TunedLoop,
    /// Step size: rad for roll, m for altitude and x.
    pub step: f64,
    /// The attitude and altitude loops' settings (the tuned one is replaced by the gains tried).
    pub attitude: AttitudeSettings,
    /// Horizon, control period, integrator and log step of each run.
    pub settings: LoopSettings,
}

// ANCHOR: fly_with
/// One step of the loop under test with `gains` in the tuned PID, on the linear model.
pub fn fly_with(
    vehicle: &Vehicle,
    test: &LoopUnderTest,
    gains: PidGains,
) -> Result<ClosedLoopRun, SimulationError> {
    let reference = step_reference(test.tuned.reference(test.step));
    let tuned = PidSettings::plain(gains);
    let mut attitude = test.attitude;
    match test.tuned {
        TunedLoop::Roll => attitude.roll = tuned,
        TunedLoop::Altitude => attitude.altitude = tuned,
        TunedLoop::X => {
            let mut controller = PositionController::new(vehicle, tuned, attitude);
            return fly(
                ModelKind::Linear,
                vehicle,
                &mut controller,
                &reference,
                EulerState::zeros(),
                test.settings,
            );
        }
    }
    let mut controller = AttitudeController::new(vehicle, attitude);
    fly(ModelKind::Linear, vehicle, &mut controller, &reference, EulerState::zeros(), test.settings)
}
// ANCHOR_END: fly_with

/// How a response oscillates about its reference: from the error's successive maxima.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Oscillation {
    /// Interior maxima of the error r − y found.
    pub peaks: usize,
    /// (last peak / first peak)^(1 / (peaks − 1)): above 1 grows, below 1 decays.
    pub ratio_per_cycle: f64,
    /// Mean time between successive maxima [s].
    pub period: f64,
}

/// Fewer maxima than this and the response is not read as an oscillation.
pub const MIN_PEAKS: usize = 3;

/// The oscillation of `channel` about its reference in `run`; `None` if it has fewer than three
/// maxima (it does not oscillate within the horizon).
pub fn oscillation(run: &ClosedLoopRun, channel: &str) -> Option<Oscillation> {
    error_oscillation(&run.log.times, &run.log.channel(&format!("error {channel}"))?)
}

/// How the error of one run oscillates, read from its successive maxima.
///
/// **Task** `error_oscillation` (`scripts/task.sh start error_oscillation`). `times` [s] and
/// `error` (r − y, in the loop's unit) are the samples of one step response, equally long.
/// A maximum is an interior sample above 0 that rises from the sample before it (strictly) and
/// does not fall to the sample after it (`e[i−1] < e[i] ≥ e[i+1]`, so a flat top counts once,
/// at its first sample). With fewer than [`MIN_PEAKS`] maxima return `None`: the response does
/// not oscillate within the log. Otherwise return an [`Oscillation`]: `peaks`, how many;
/// `ratio_per_cycle`, (last maximum / first maximum)^(1 / (peaks − 1)), above 1 when it grows;
/// `period`, the mean time between successive maxima, (t_last − t_first) / (peaks − 1).
/// Checked by `tests/tasks/control.rs` and the Ziegler–Nichols answer, whose searches read
/// every run through it.
pub fn error_oscillation(times: &[f64], error: &[f64]) -> Option<Oscillation> {
    let e = error;
    let peaks: Vec<usize> = (1..e.len().saturating_sub(1))
        .filter(|&i| e[i] > e[i - 1] && e[i] >= e[i + 1] && e[i] > 0.0)
        .collect();
    if peaks.len() < MIN_PEAKS {
        return None;
    }
    let (first, last) = (peaks[0], peaks[peaks.len() - 1]);
    let cycles = (peaks.len() - 1) as f64;
    Some(Oscillation {
        peaks: peaks.len(),
        ratio_per_cycle: (e[last] / e[first]).powf(1.0 / cycles),
        period: (times[last] - times[first]) / cycles,
    })
}

/// Whether the response at a gain grows (or left its bounds) rather than decays.
fn grows(run: &ClosedLoopRun, channel: &str) -> (bool, Option<Oscillation>) {
    if !run.completed() {
        return (true, oscillation(run, channel));
    }
    let o = oscillation(run, channel);
    (o.is_some_and(|o| o.ratio_per_cycle >= 1.0), o)
}

/// The fewest periods of T_u a search's horizon must hold for its K_u, T_u to be a result.
pub const MIN_PERIODS: f64 = 5.0;

/// Bisection steps on log K_p: the bracket shrinks to (hi/lo)^(1/2^16).
pub const BISECTION_STEPS: usize = 16;

/// What the search found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum UltimateGain {
    /// The oscillation neither grows nor decays at K_u (within the final bracket), period T_u.
    Found {
        /// K_u, the ultimate gain.
        gain: f64,
        /// T_u, the period of the oscillation at K_u [s].
        period: f64,
        /// The final bracket (low, high) on K_p that holds K_u.
        bracket: (f64, f64),
    },
    /// The response grows at the lowest gain tried already: no gain of the range is stable.
    GrowsAtEveryGain {
        /// The lowest gain tried.
        lowest: f64,
        /// The oscillation measured at it, if any.
        oscillation: Option<Oscillation>,
    },
    /// The bisection closed on a gain, but the horizon holds fewer than [`MIN_PERIODS`] periods
    /// of the oscillation there (or none was measured): too few to tell growth from decay, so the
    /// pair is not a result (issue 30, class 3: with short horizons T_u came out as horizon / 3).
    HorizonTooShort {
        /// Where the bisection closed [the loop's K_p unit].
        gain: f64,
        /// The period measured at the bracket's high end [s], if any.
        period: Option<f64>,
        /// The runs' horizon [s].
        horizon: f64,
    },
    /// The response decays at the highest gain tried: no gain of the range is marginal.
    DecaysAtEveryGain {
        /// The highest gain tried.
        highest: f64,
        /// The oscillation measured at it, if any.
        oscillation: Option<Oscillation>,
    },
}

// ANCHOR: ultimate_gain
/// Searches K_p in [`lowest`, `highest`] for the ultimate gain of the loop under test.
pub fn ultimate_gain(
    vehicle: &Vehicle,
    test: &LoopUnderTest,
    lowest: f64,
    highest: f64,
) -> Result<UltimateGain, SimulationError> {
    let channel = test.tuned.channel();
    let try_gain = |kp: f64| -> Result<(bool, Option<Oscillation>), SimulationError> {
        Ok(grows(&fly_with(vehicle, test, PidGains::proportional(kp))?, channel))
    };
    let (low_grows, low) = try_gain(lowest)?;
    if low_grows {
        return Ok(UltimateGain::GrowsAtEveryGain { lowest, oscillation: low });
    }
    let (high_grows, mut at_high) = try_gain(highest)?;
    if !high_grows {
        return Ok(UltimateGain::DecaysAtEveryGain { highest, oscillation: at_high });
    }
    let (mut lo, mut hi) = (lowest, highest);
    for _ in 0..BISECTION_STEPS {
        let mid = (lo * hi).sqrt();
        let (g, o) = try_gain(mid)?;
        if g {
            hi = mid;
            at_high = o;
        } else {
            lo = mid;
        }
    }
    let (gain, horizon) = ((lo * hi).sqrt(), test.settings.horizon);
    match at_high.map(|o| o.period) {
        Some(period) if horizon >= MIN_PERIODS * period => {
            Ok(UltimateGain::Found { gain, period, bracket: (lo, hi) })
        }
        period => Ok(UltimateGain::HorizonTooShort { gain, period, horizon }),
    }
}
// ANCHOR_END: ultimate_gain

// ANCHOR: rules
/// The classic Ziegler–Nichols PID rule in parallel form.
pub fn classic_rule(ku: f64, tu: f64) -> PidGains {
    PidGains::new(0.6 * ku, 1.2 * ku / tu, 0.075 * ku * tu)
}

/// The rule the report applies (§3.1, §3.3): the standard form's time constants as gains.
pub fn report_rule(kc: f64, tc: f64) -> PidGains {
    PidGains::new(0.6 * kc, 2.0 / tc, tc / 8.0)
}
// ANCHOR_END: rules
