//! The firmware's position controller (`position_controller_pid.c`), run at 100 Hz when the
//! setpoint is a position: position PIDs give a velocity, velocity PIDs give the attitude
//! (in the frame turned by the yaw) and the thrust. In the firmware's arithmetic (f32).

use serde::{Deserialize, Serialize};

use super::FirmwareGains;
use super::controller::{AttitudeDemand, FirmwareState, LegacyControl, LegacyPidController, YawSetpoint};
use super::pid::{FirmwarePid, FirmwarePidGains};

/// The position PIDs and their limits.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PositionGains {
    /// x.
    pub x: FirmwarePidGains,
    /// y.
    pub y: FirmwarePidGains,
    /// z.
    pub z: FirmwarePidGains,
    /// `xVelMax`, `yVelMax`, `zVelMax` [m/s].
    pub velocity_max: [f32; 3],
    /// `velMaxOverhead`.
    pub velocity_overhead: f32,
}

/// The velocity PIDs and their limits.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VelocityGains {
    /// x (body, yaw-turned).
    pub x: FirmwarePidGains,
    /// y (body, yaw-turned).
    pub y: FirmwarePidGains,
    /// z.
    pub z: FirmwarePidGains,
    /// `rLimit` [deg].
    pub roll_max: f32,
    /// `pLimit` [deg].
    pub pitch_max: f32,
    /// `rpLimitOverhead`.
    pub tilt_overhead: f32,
    /// `thrustBase` [PWM].
    pub thrust_base: f32,
    /// `thrustMin` [PWM].
    pub thrust_min: f32,
    /// `thrustScale`.
    pub thrust_scale: f32,
}

/// What the position controller gives the attitude part: roll, legacy pitch [deg], thrust [PWM].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionOutput {
    /// `attitudeDesired.roll` [deg].
    pub roll: f32,
    /// `attitudeDesired.pitch` [deg], nose up.
    pub pitch: f32,
    /// `actuatorThrust` [PWM].
    pub thrust: f32,
}

/// The six PIDs of the position controller.
#[derive(Debug, Clone)]
pub struct PositionPidController {
    position: PositionGains,
    velocity: VelocityGains,
    pos: [FirmwarePid; 3],
    vel: [FirmwarePid; 3],
}

impl PositionPidController {
    /// `positionControllerInit`, run at `rate` [Hz].
    pub fn new(position: PositionGains, velocity: VelocityGains, rate: f32) -> Self {
        let dt = 1.0 / rate;
        Self {
            position,
            velocity,
            pos: [position.x, position.y, position.z].map(|g| FirmwarePid::new(g, dt)),
            vel: [velocity.x, velocity.y, velocity.z].map(|g| FirmwarePid::new(g, dt)),
        }
    }

    /// `positionControllerResetAllPID`: the position PIDs at the current position, the velocity
    /// PIDs at 0.
    pub fn reset(&mut self, state: &FirmwareState) {
        for (pid, &p) in self.pos.iter_mut().zip(&state.position) {
            pid.reset(p);
        }
        for pid in &mut self.vel {
            pid.reset(0.0);
        }
    }

    /// `positionController` for a position setpoint (x, y, z absolute) [m]: the attitude and
    /// thrust the attitude part is then asked for.
    pub fn update(&mut self, target: [f32; 3], state: &FirmwareState) -> PositionOutput {
        let (p, v) = (self.position, self.velocity);
        let overhead = p.velocity_overhead;
        self.pos[0].set_output_limit(p.velocity_max[0] * overhead);
        self.pos[1].set_output_limit(p.velocity_max[1] * overhead);
        // "The ROS landing detector will prematurely trip if this value is below 0.5".
        self.pos[2].set_output_limit(p.velocity_max[2].max(0.5) * overhead);
        let yaw = state.attitude[2] * std::f32::consts::PI / 180.0;
        let (cos, sin) = (yaw.cos(), yaw.sin());
        let body = |v: [f32; 3]| (v[0] * cos + v[1] * sin, -v[0] * sin + v[1] * cos);
        let (target_x, target_y) = body(target);
        let (state_x, state_y) = body(state.position);
        let mut velocity = [0.0f32; 3];
        for (axis, (setpoint, measured)) in
            [(target_x, state_x), (target_y, state_y), (target[2], state.position[2])].into_iter().enumerate()
        {
            self.pos[axis].set_desired(setpoint);
            velocity[axis] = self.pos[axis].update(measured, false);
        }
        // velocityController
        self.vel[0].set_output_limit(v.pitch_max * v.tilt_overhead);
        self.vel[1].set_output_limit(v.roll_max * v.tilt_overhead);
        // UINT16_MAX / 2 is an integer division in C.
        self.vel[2].set_output_limit((u16::MAX / 2) as f32 / v.thrust_scale);
        let (state_vx, state_vy) = body(state.velocity);
        self.vel[0].set_desired(velocity[0]);
        let pitch = (-self.vel[0].update(state_vx, false)).clamp(-v.pitch_max, v.pitch_max);
        self.vel[1].set_desired(velocity[1]);
        let roll = (-self.vel[1].update(state_vy, false)).clamp(-v.roll_max, v.roll_max);
        self.vel[2].set_desired(velocity[2]);
        let raw = self.vel[2].update(state.velocity[2], false);
        let thrust = (raw * v.thrust_scale + v.thrust_base).max(v.thrust_min).clamp(0.0, u16::MAX as f32);
        PositionOutput { roll, pitch, thrust }
    }
}

/// `controllerPid` given position setpoints: the position controller at its rate (on the first
/// attitude tick and every `attitude / position` ticks after, before that tick's attitude
/// update, as controller_pid.c orders them), the attitude part on every tick with the yaw as an
/// angle.
#[derive(Debug, Clone)]
pub struct PositionMode {
    attitude: LegacyPidController,
    position: PositionPidController,
    every: u64,
    ticks: u64,
    output: PositionOutput,
}

impl PositionMode {
    /// The controller with the defaults of `firmware`.
    pub fn new(firmware: &FirmwareGains) -> Self {
        Self {
            attitude: LegacyPidController::new(
                &firmware.attitude_pid,
                &firmware.rate_pid,
                firmware.rates.attitude,
            ),
            position: PositionPidController::new(
                firmware.position_pid,
                firmware.velocity_pid,
                firmware.rates.position,
            ),
            every: (firmware.rates.attitude / firmware.rates.position).round() as u64,
            ticks: 0,
            output: PositionOutput { roll: 0.0, pitch: 0.0, thrust: 0.0 },
        }
    }

    /// One attitude tick towards `target` [m] at yaw `yaw` [deg]; `motors_off` sends thrust 0
    /// (and, as the firmware does on a zero thrust, reinitialises the position PIDs).
    pub fn tick(
        &mut self,
        target: [f32; 3],
        yaw: f32,
        motors_off: bool,
        state: &FirmwareState,
    ) -> LegacyControl {
        if self.ticks == 0 || motors_off {
            // controllerPidReinitialize resets the position PIDs too (the first tick's mode
            // change, and every zero-thrust tick).
            self.position.reset(state);
        }
        if self.ticks % self.every == 0 {
            self.output = self.position.update(target, state);
        }
        self.ticks += 1;
        let demand = AttitudeDemand {
            roll: self.output.roll,
            pitch: self.output.pitch,
            yaw: YawSetpoint::Angle(yaw),
            thrust: if motors_off { 0.0 } else { self.output.thrust },
        };
        self.attitude.attitude_tick(&demand, state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn controller() -> PositionPidController {
        let g = |kp: f32| FirmwarePidGains { kp, ki: 0.0, kd: 0.0, integration_limit: 5000.0 };
        PositionPidController::new(
            PositionGains { x: g(2.0), y: g(2.0), z: g(2.0), velocity_max: [1.0; 3], velocity_overhead: 1.1 },
            VelocityGains {
                x: g(25.0),
                y: g(25.0),
                z: g(25.0),
                roll_max: 20.0,
                pitch_max: 20.0,
                tilt_overhead: 1.1,
                thrust_base: 36_000.0,
                thrust_min: 20_000.0,
                thrust_scale: 1000.0,
            },
            100.0,
        )
    }
    fn at(position: [f32; 3], yaw: f32) -> FirmwareState {
        FirmwareState { attitude: [0.0, 0.0, yaw], gyro: [0.0; 3], position, velocity: [0.0; 3] }
    }

    #[test]
    fn forward_is_nose_down_left_is_roll_left_up_is_more_thrust() {
        let mut c = controller();
        // 0.1 m ahead: velocity 0.2 m/s, then pitch −25 · 0.2 = −5° (nose down), thrust base.
        let out = c.update([0.1, 0.0, 0.0], &at([0.0; 3], 0.0));
        assert!((out.pitch + 5.0).abs() < 1e-4 && out.roll == 0.0 && out.thrust == 36_000.0, "{out:?}");
        // 0.1 m to the left: roll −5° (left side down).
        let out = c.update([0.0, 0.1, 0.0], &at([0.0; 3], 0.0));
        assert!((out.roll + 5.0).abs() < 1e-4, "{out:?}");
        // 0.1 m up: 0.2 m/s → 25 · 0.2 · 1000 above the base.
        let out = c.update([0.0, 0.0, 0.1], &at([0.0; 3], 0.0));
        assert!((out.thrust - 41_000.0).abs() < 1.0, "{out:?}");
    }

    #[test]
    fn the_errors_are_turned_by_the_yaw_and_every_output_limited() {
        let mut c = controller();
        // Yawed 90° left, a target 0.1 m along world +x is 0.1 m to the body's right: roll right.
        let out = c.update([0.1, 0.0, 0.0], &at([0.0; 3], 90.0));
        assert!((out.roll - 5.0).abs() < 1e-3 && out.pitch.abs() < 1e-3, "{out:?}");
        // Far ahead: velocity limited to 1.1 m/s, tilt to 20°; far below: thrust at its minimum.
        let out = c.update([50.0, 0.0, -50.0], &at([0.0; 3], 0.0));
        assert_eq!((out.pitch, out.thrust), (-20.0, 20_000.0));
    }
}
