//! The Crazyflie firmware's own PID controller, ported to run in our simulator: what a real
//! Crazyflie does with the legacy setpoints the Hardware chapter sends. The chain is the one of
//! [`super::wire`]: our pilot's command → `setpoint_rpyt`'s arguments → the radio packet → the
//! firmware's decode → [`controller`] (attitude and rate PIDs at 500 Hz) → [`motors`] (the
//! legacy mix, the cap, Bitcraze's thrust map) → the simulated airframe's rotors.
//!
//! The gains, limits and rate are the firmware's defaults, in `examples/data/crazyflie_firmware.toml`,
//! each cited by file and line of release 2026.08. Added: the motors' lag (the firmware's gains
//! need it; see [`flight`]). Left out, and said where: the estimator (the controller sees the
//! true state), the derivative filters (off by default), battery compensation.

pub mod controller;
pub mod flight;
pub mod motors;
pub mod pid;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::data::{DataError, DataFile, require_finite};
pub use controller::{AxisGains, FirmwareState, LegacyControl, LegacyPidController};
pub use flight::{FirmwareFlight, firmware_in_the_loop};

/// The firmware's loop rates.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FirmwareRates {
    /// `ATTITUDE_RATE` [Hz].
    pub attitude: f32,
}

/// The simulated aircraft's motors, as the firmware in the loop flies them.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MotorLag {
    /// τ [s] of a motor's first-order response to its command (0: instant).
    pub time_constant: f32,
}

/// The firmware's PID defaults, as `examples/data/crazyflie_firmware.toml` gives them, and the
/// motors' lag the simulation adds.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FirmwareGains {
    /// Loop rates.
    pub rates: FirmwareRates,
    /// The rate PIDs (`pidRollRate`, …).
    pub rate_pid: AxisGains,
    /// The attitude PIDs (`pidRoll`, …).
    pub attitude_pid: AxisGains,
    /// The motors' lag.
    pub motors: MotorLag,
}

impl FirmwareGains {
    /// Reads and checks a firmware gains file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let gains: Self = file.parse()?;
        let rate = gains.rates.attitude as f64;
        require_finite(&file, "rates.attitude", rate)?;
        if !(50.0..=2000.0).contains(&rate) {
            return Err(file.error("rates.attitude", format!("expected 50 to 2000 Hz, found {rate}")));
        }
        let tau = gains.motors.time_constant as f64;
        require_finite(&file, "motors.time_constant", tau)?;
        if !(0.0..=0.5).contains(&tau) {
            return Err(file.error("motors.time_constant", format!("expected 0 to 0.5 s, found {tau}")));
        }
        for (table, axes) in [("rate_pid", gains.rate_pid), ("attitude_pid", gains.attitude_pid)] {
            for (axis, g) in [("roll", axes.roll), ("pitch", axes.pitch), ("yaw", axes.yaw)] {
                for (name, v) in
                    [("kp", g.kp), ("ki", g.ki), ("kd", g.kd), ("integration_limit", g.integration_limit)]
                {
                    let field = format!("{table}.{axis}.{name}");
                    require_finite(&file, &field, v as f64)?;
                    if !(0.0..=1e5).contains(&v) {
                        return Err(file.error(&field, format!("expected 0 to 100000, found {v}")));
                    }
                }
            }
        }
        Ok(gains)
    }

    /// The bundled `examples/data/crazyflie_firmware.toml`.
    pub fn bundled() -> Result<Self, DataError> {
        Self::load(crate::cli::bundled_data("crazyflie_firmware.toml"))
    }
}
