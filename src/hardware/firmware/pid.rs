//! The firmware's PID object (`src/utils/src/pid.c`, `pidUpdate`), in its own arithmetic (f32):
//! the derivative of the measurement, not of the error; the integral advanced before it is
//! used; the integral clamped to its limit. The derivative filter is left out: the Crazyflie
//! 2.x's defaults disable it (`ATTITUDE_LPF_ENABLE`, `ATTITUDE_RATE_LPF_ENABLE` false in
//! platform_defaults.h).

use serde::{Deserialize, Serialize};

/// One PID's gains as the firmware's defaults give them.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FirmwarePidGains {
    /// K_p.
    pub kp: f32,
    /// K_i.
    pub ki: f32,
    /// K_d.
    pub kd: f32,
    /// `iLimit`: the integral's bound (0: none).
    pub integration_limit: f32,
}

/// The state of one `PidObject`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirmwarePid {
    gains: FirmwarePidGains,
    dt: f32,
    desired: f32,
    prev_measured: f32,
    integ: f32,
    output_limit: f32,
}

impl FirmwarePid {
    /// `pidInit` with these gains, run every `dt` seconds.
    pub fn new(gains: FirmwarePidGains, dt: f32) -> Self {
        Self { gains, dt, desired: 0.0, prev_measured: 0.0, integ: 0.0, output_limit: 0.0 }
    }

    /// `pid->outputLimit`: the output's bound (0: none, the default).
    pub fn set_output_limit(&mut self, limit: f32) {
        self.output_limit = limit;
    }

    /// `pidSetDesired`.
    pub fn set_desired(&mut self, desired: f32) {
        self.desired = desired;
    }

    /// `pidReset`: the integral cleared, the previous measurement set to `actual`.
    pub fn reset(&mut self, actual: f32) {
        self.prev_measured = actual;
        self.integ = 0.0;
    }

    /// `pidUpdate(pid, measured, isYawAngle)`: the output for `measured`; a yaw angle's error and
    /// change are wrapped into ±180°.
    ///
    /// **Task** `firmware_pid` (`scripts/task.sh start firmware_pid`). One sample of the
    /// firmware's PID object, as `pid.c` computes it in f32: `measured` is the measurement (in
    /// the loop's unit: m, m/s, deg or deg/s), `self.desired` the setpoint, `self.dt` [s] the
    /// period, `self.gains` the gains. The error is desired − measured; the derivative is of the
    /// measurement, not of the error, −(measured − previous measurement) / dt, and counts 0 when it
    /// is NaN; the integral advances by error · dt *before* it is used, and is then held to
    /// ±`integration_limit` unless that is 0 (no limit). The output is K_p · error + K_d ·
    /// derivative + K_i · integral, added in that order, then held to ±`output_limit` unless that
    /// is 0. With `is_yaw_angle` the error and −(measured − previous) are each wrapped into
    /// [−180°, 180°] (by ±360° once) before use. Store `measured` as the previous measurement for
    /// the next sample. No errors. Every PID of the ported firmware (its position, velocity,
    /// attitude and rate loops) is this one, so both flights of the onboard comparison are yours.
    /// Checked by `tests/tasks/hardware.rs` and the onboard comparison's answer.
    pub fn update(&mut self, measured: f32, is_yaw_angle: bool) -> f32 {
        let wrap = |v: f32| {
            if !is_yaw_angle {
                v
            } else if v > 180.0 {
                v - 360.0
            } else if v < -180.0 {
                v + 360.0
            } else {
                v
            }
        };
        let g = self.gains;
        let error = wrap(self.desired - measured);
        let mut output = g.kp * error;
        let mut deriv = wrap(-(measured - self.prev_measured)) / self.dt;
        if deriv.is_nan() {
            deriv = 0.0;
        }
        output += g.kd * deriv;
        self.integ += error * self.dt;
        if g.integration_limit != 0.0 {
            self.integ = self.integ.clamp(-g.integration_limit, g.integration_limit);
        }
        output += g.ki * self.integ;
        // kff is 0 in every default of the stack.
        if self.output_limit != 0.0 {
            output = output.clamp(-self.output_limit, self.output_limit);
        }
        self.prev_measured = measured;
        output
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pid(kp: f32, ki: f32, kd: f32, limit: f32) -> FirmwarePid {
        FirmwarePid::new(FirmwarePidGains { kp, ki, kd, integration_limit: limit }, 0.5)
    }

    #[test]
    fn the_integral_counts_this_error_and_is_clamped() {
        let mut p = pid(0.0, 1.0, 0.0, 0.8);
        p.set_desired(1.0);
        assert_eq!(p.update(0.0, false), 0.5, "integral e dt = 0.5 already in the first output");
        assert_eq!(p.update(0.0, false), 0.8, "1.0 clamped to the limit 0.8");
    }

    #[test]
    fn the_derivative_is_of_the_measurement() {
        let mut p = pid(2.0, 0.0, 1.0, 0.0);
        p.reset(1.0);
        p.set_desired(5.0);
        // Error 3 → 6; the measurement rose by 1 in 0.5 s → −2.
        assert_eq!(p.update(2.0, false), 4.0);
        p.set_desired(100.0);
        // A jump of the desired value gives no derivative kick: measurement unchanged.
        assert_eq!(p.update(2.0, false), 196.0);
    }

    #[test]
    fn the_output_is_clamped_to_its_limit() {
        let mut p = pid(10.0, 0.0, 0.0, 0.0);
        p.set_output_limit(3.0);
        p.set_desired(1.0);
        assert_eq!(p.update(0.0, false), 3.0);
        assert_eq!(p.update(2.0, false), -3.0);
    }

    #[test]
    fn a_yaw_angle_wraps_its_error_and_its_change() {
        let mut p = pid(1.0, 0.0, 0.5, 0.0);
        p.reset(179.0);
        p.set_desired(-179.0);
        // The measurement moved from 179° to −178°: +3° across ±180°, so −6°/s; the error is −1°.
        assert_eq!(p.update(-178.0, true), -1.0 - 0.5 * 3.0 / 0.5);
    }
}
