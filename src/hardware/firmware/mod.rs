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
pub mod position;
pub mod position_flight;
pub mod step;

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
    /// `POSITION_RATE` [Hz].
    pub position: f32,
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
    /// The position PIDs (`pidX`, …).
    pub position_pid: position::PositionGains,
    /// The velocity PIDs (`pidVX`, …).
    pub velocity_pid: position::VelocityGains,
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
        let position = gains.rates.position as f64;
        require_finite(&file, "rates.position", position)?;
        if !(position > 0.0 && (rate / position).fract() == 0.0 && position <= rate) {
            return Err(file.error(
                "rates.position",
                format!("expected a rate that divides the attitude rate {rate} Hz, found {position}"),
            ));
        }
        let (p, v) = (gains.position_pid, gains.velocity_pid);
        let mut limits = vec![("position_pid.velocity_overhead", p.velocity_overhead)];
        limits.extend(p.velocity_max.iter().map(|&m| ("position_pid.velocity_max", m)));
        limits.extend([
            ("velocity_pid.roll_max", v.roll_max),
            ("velocity_pid.pitch_max", v.pitch_max),
            ("velocity_pid.tilt_overhead", v.tilt_overhead),
            ("velocity_pid.thrust_scale", v.thrust_scale),
        ]);
        for (field, value) in limits {
            require_finite(&file, field, value as f64)?;
            if !(value > 0.0 && value <= 1e5) {
                return Err(
                    file.error(field, format!("expected a value above 0 and at most 100000, found {value}"))
                );
            }
        }
        for (field, value) in
            [("velocity_pid.thrust_base", v.thrust_base), ("velocity_pid.thrust_min", v.thrust_min)]
        {
            require_finite(&file, field, value as f64)?;
            if !(0.0..=65535.0).contains(&value) {
                return Err(file.error(field, format!("expected a PWM from 0 to 65535, found {value}")));
            }
        }
        for (table, axes) in [
            ("rate_pid", gains.rate_pid),
            ("attitude_pid", gains.attitude_pid),
            ("position_pid", AxisGains { roll: p.x, pitch: p.y, yaw: p.z }),
            ("velocity_pid", AxisGains { roll: v.x, pitch: v.y, yaw: v.z }),
        ] {
            let names = if table.ends_with("rate_pid") || table == "attitude_pid" {
                ["roll", "pitch", "yaw"]
            } else {
                ["x", "y", "z"]
            };
            for (axis, g) in names.into_iter().zip([axes.roll, axes.pitch, axes.yaw]) {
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
        Self::load(crate::data::bundled_data("crazyflie_firmware.toml"))
    }
}
