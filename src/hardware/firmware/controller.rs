//! The firmware's PID controller on the legacy setpoint (`controller_pid.c`,
//! `attitude_pid_controller.c`): roll and pitch as angles, yaw as a rate, thrust passed through,
//! the setpoint modes `crtp_commander_rpyt.c` sets by default. Each 1/500 s: the yaw setpoint
//! integrates the commanded rate; the attitude PIDs turn angle errors into rates; the rate PIDs
//! turn rate errors into the motor commands roll, pitch, yaw (int16), with yaw negated.
//!
//! All in the firmware's own convention: degrees, roll right side down, pitch **nose up** (legacy,
//! −θ of ours), yaw counter-clockwise; its pitch rate is −(body y rate), as controller_pid.c line
//! 142 passes `-sensors->gyro.y`.

use serde::{Deserialize, Serialize};

use super::pid::{FirmwarePid, FirmwarePidGains};
use crate::hardware::wire::FirmwareSetpoint;
use crate::model::EulerState;

/// Three PIDs, one per axis.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AxisGains {
    /// Roll.
    pub roll: FirmwarePidGains,
    /// Pitch.
    pub pitch: FirmwarePidGains,
    /// Yaw.
    pub yaw: FirmwarePidGains,
}

/// What the controller sees of the aircraft, as the firmware's estimator and gyro give it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirmwareState {
    /// `state->attitude` roll, pitch (legacy, nose up), yaw [deg].
    pub attitude: [f32; 3],
    /// `sensors->gyro` x, y, z: body rates [deg/s], right-handed.
    pub gyro: [f32; 3],
    /// `state->position` [m], the cage's frame.
    pub position: [f32; 3],
    /// `state->velocity` [m/s], the cage's frame.
    pub velocity: [f32; 3],
}

impl FirmwareState {
    /// Our state as the firmware would measure it (a perfect estimator): roll φ, pitch −θ, yaw ψ.
    pub fn from_ours(x: &EulerState) -> Self {
        let d = |v: f64| v.to_degrees() as f32;
        let f = |i: usize| x[i] as f32;
        Self {
            attitude: [d(x[6]), -d(x[7]), d(x[8])],
            gyro: [d(x[9]), d(x[10]), d(x[11])],
            position: [f(0), f(1), f(2)],
            velocity: [f(3), f(4), f(5)],
        }
    }
}

/// `control_t` in legacy mode: the thrust and the three motor commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LegacyControl {
    /// Thrust [PWM units].
    pub thrust: i32,
    /// Roll command.
    pub roll: i16,
    /// Pitch command.
    pub pitch: i16,
    /// Yaw command (already negated, as controller_pid.c line 149 does).
    pub yaw: i16,
}

/// `saturateSignedInt16` of attitude_pid_controller.c: ±32767, truncated toward zero.
fn saturate_i16(v: f32) -> i16 {
    if v > i16::MAX as f32 {
        i16::MAX
    } else if v < -(i16::MAX as f32) {
        -i16::MAX
    } else {
        v as i16
    }
}

/// `capAngle` of controller_pid.c: into [−180, 180].
fn cap_angle(mut a: f32) -> f32 {
    while a > 180.0 {
        a -= 360.0;
    }
    while a < -180.0 {
        a += 360.0;
    }
    a
}

/// The PID controller's state on the legacy setpoint.
#[derive(Debug, Clone)]
pub struct LegacyPidController {
    dt: f32,
    angle: [FirmwarePid; 3],
    rate: [FirmwarePid; 3],
    desired_yaw: f32,
    started: bool,
}

impl LegacyPidController {
    /// `controllerPidInit` with these gains, run at `rate` [Hz].
    pub fn new(attitude: &AxisGains, rate_pid: &AxisGains, rate: f32) -> Self {
        let dt = 1.0 / rate;
        let pids = |g: &AxisGains| [g.roll, g.pitch, g.yaw].map(|g| FirmwarePid::new(g, dt));
        Self { dt, angle: pids(attitude), rate: pids(rate_pid), desired_yaw: 0.0, started: false }
    }

    /// `controllerPidReinitialize` (the attitude part), and the yaw setpoint set to the current
    /// yaw as the zero-thrust branch of `controllerPid` does (controller_pid.c line 178).
    pub fn reinitialize(&mut self, state: &FirmwareState) {
        for (pid, &a) in self.angle.iter_mut().zip(&state.attitude) {
            pid.reset(a);
        }
        for pid in &mut self.rate {
            pid.reset(0.0);
        }
        self.desired_yaw = state.attitude[2];
    }

    /// One attitude tick (`controllerPid` with roll, pitch absolute, yaw velocity, x, y, z
    /// disabled) for `setpoint`, as decoded by `crtp_commander_rpyt.c`.
    pub fn update(&mut self, setpoint: &FirmwareSetpoint, state: &FirmwareState) -> LegacyControl {
        let demand = AttitudeDemand {
            roll: setpoint.roll,
            pitch: setpoint.pitch,
            yaw: YawSetpoint::Rate(setpoint.yaw_rate),
            thrust: setpoint.thrust,
        };
        self.attitude_tick(&demand, state)
    }

    /// One attitude tick of `controllerPid` for `demand`: the yaw setpoint (integrated from a
    /// rate or set), the attitude PIDs, the rate PIDs, the zero-thrust reset.
    pub fn attitude_tick(&mut self, demand: &AttitudeDemand, state: &FirmwareState) -> LegacyControl {
        if !self.started {
            // The first setpoint is a change of mode: reinitialised "to prevent control bump".
            // A radio flight sends the thrust unlock (thrust 0) first, whose zero-thrust branch
            // also sets the yaw setpoint to the current yaw: this first tick stands for both.
            self.reinitialize(state);
            self.started = true;
        }
        self.desired_yaw = match demand.yaw {
            YawSetpoint::Rate(rate) => cap_angle(self.desired_yaw + rate * self.dt),
            YawSetpoint::Angle(angle) => cap_angle(angle),
        };
        let desired = [demand.roll, demand.pitch, self.desired_yaw];
        let mut rate_desired = [0.0f32; 3];
        for axis in 0..3 {
            self.angle[axis].set_desired(desired[axis]);
            rate_desired[axis] = self.angle[axis].update(state.attitude[axis], axis == 2);
        }
        let gyro = [state.gyro[0], -state.gyro[1], state.gyro[2]];
        let mut out = [0i16; 3];
        for axis in 0..3 {
            self.rate[axis].set_desired(rate_desired[axis]);
            out[axis] = saturate_i16(self.rate[axis].update(gyro[axis], false));
        }
        let thrust = demand.thrust as i32;
        if thrust == 0 {
            self.reinitialize(state);
            return LegacyControl { thrust: 0, roll: 0, pitch: 0, yaw: 0 };
        }
        LegacyControl { thrust, roll: out[0], pitch: out[1], yaw: -out[2] }
    }
}

/// The yaw the attitude part is asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum YawSetpoint {
    /// A rate [deg/s] (`modeVelocity`: the legacy setpoint's).
    Rate(f32),
    /// An angle [deg] (`modeAbs`: a position setpoint's).
    Angle(f32),
}

/// What the attitude part is asked for on one tick: roll, legacy pitch [deg], yaw, thrust [PWM].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeDemand {
    /// [deg]
    pub roll: f32,
    /// [deg], nose up.
    pub pitch: f32,
    /// A rate or an angle.
    pub yaw: YawSetpoint,
    /// [PWM units]; 0 stops the motors.
    pub thrust: f32,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gains(kp: f32) -> AxisGains {
        let g = FirmwarePidGains { kp, ki: 0.0, kd: 0.0, integration_limit: 0.0 };
        AxisGains { roll: g, pitch: g, yaw: g }
    }
    fn level() -> FirmwareState {
        FirmwareState { attitude: [0.0; 3], gyro: [0.0; 3], position: [0.0; 3], velocity: [0.0; 3] }
    }
    fn setpoint(roll: f32, pitch: f32, yaw_rate: f32) -> FirmwareSetpoint {
        FirmwareSetpoint { roll, pitch, yaw_rate, thrust: 30_000.0 }
    }

    #[test]
    fn an_angle_error_becomes_a_rate_and_then_a_motor_command() {
        // Attitude K_p 2, rate K_p 10: 5° of roll asked → 10°/s → 100.
        let mut c = LegacyPidController::new(&gains(2.0), &gains(10.0), 500.0);
        let out = c.update(&setpoint(5.0, -3.0, 0.0), &level());
        assert_eq!((out.roll, out.pitch, out.yaw, out.thrust), (100, -60, 0, 30_000));
    }

    #[test]
    fn the_pitch_rate_is_the_negated_body_y_rate() {
        // A body y rate of +10°/s (nose going down) is a legacy pitch rate of −10°/s: the rate
        // PID pushes the nose back up, a positive pitch command.
        let mut c = LegacyPidController::new(&gains(0.0), &gains(1.0), 500.0);
        let state = FirmwareState { gyro: [0.0, 10.0, 0.0], ..level() };
        assert_eq!(c.update(&setpoint(0.0, 0.0, 0.0), &state).pitch, 10);
    }

    #[test]
    fn a_yaw_rate_moves_the_yaw_setpoint_and_the_command_is_negated() {
        let mut c = LegacyPidController::new(&gains(1.0), &gains(100.0), 500.0);
        // 50°/s for one tick of 2 ms: the yaw setpoint moves 0.1°, the rate asked is 0.1°/s,
        // the rate PID gives 10, sent negated.
        let out = c.update(&setpoint(0.0, 0.0, 50.0), &level());
        assert_eq!(out.yaw, -10);
    }

    #[test]
    fn zero_thrust_is_motors_off_and_resets() {
        let mut c = LegacyPidController::new(&gains(2.0), &gains(10.0), 500.0);
        let out = c.update(&FirmwareSetpoint { thrust: 0.0, ..setpoint(5.0, 5.0, 5.0) }, &level());
        assert_eq!(out, LegacyControl { thrust: 0, roll: 0, pitch: 0, yaw: 0 });
        assert_eq!(saturate_i16(40_000.0), 32_767);
        assert_eq!(saturate_i16(-40_000.0), -32_767);
        assert_eq!(saturate_i16(-1.9), -1);
        assert_eq!(cap_angle(190.0), -170.0);
    }
}
