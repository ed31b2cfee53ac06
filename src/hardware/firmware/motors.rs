//! From the controller's commands to the rotors: the firmware's legacy power distribution
//! (`power_distribution_quadrotor.c`, `powerDistributionLegacy` and `powerDistributionCap`),
//! then each motor's PWM through Bitcraze's thrust map to the rotor speed our model takes.
//! Battery compensation (stabilizer.c, `batteryCompensation`) is left out: the map is read as the
//! thrust of a compensated motor.

use nalgebra::SVector;

use super::FirmwareGains;
use super::controller::LegacyControl;
use crate::hardware::thrust_map::FirmwareMap;
use crate::model::Vehicle;

/// The stock Crazyflie 2.x's idle thrust (`powerDistributionGetIdleThrust`: 0 without arming).
pub const IDLE_THRUST: i32 = 0;

/// The four motors' PWM, M1 front right, M2 rear right, M3 rear left, M4 front left: the legacy
/// mix, then all lowered together if the highest is above 65535, none below the idle thrust.
pub fn legacy_motor_pwm(c: &LegacyControl) -> [u16; 4] {
    let r = (c.roll as f32 / 2.0) as i16 as f32;
    let p = (c.pitch as f32 / 2.0) as i16 as f32;
    let (t, y) = (c.thrust as f32, c.yaw as f32);
    let uncapped = [t - r + p + y, t - r - p - y, t + r - p + y, t + r + p - y].map(|m| m as i32);
    let highest = uncapped.iter().copied().fold(0, i32::max);
    let reduction = (highest - u16::MAX as i32).max(0);
    uncapped.map(|m| (m - reduction).max(IDLE_THRUST) as u16)
}

/// The rotor speeds [rad/s] those PWMs give on `vehicle`: each rotor's thrust from `map`, then
/// Ω = √(T / k).
pub fn rotor_speeds(pwm: &[u16; 4], map: &FirmwareMap, vehicle: &Vehicle) -> [f64; 4] {
    pwm.map(|p| (map.thrust(p as f64) / map.rotors as f64 / vehicle.thrust_coefficient).max(0.0).sqrt())
}

/// The share of the way to its command a motor goes in one attitude tick, 1 − e^(−dt/τ) (1 for
/// instant motors).
pub fn lag_step(firmware: &FirmwareGains) -> f64 {
    let tau = firmware.motors.time_constant as f64;
    if tau > 0.0 { 1.0 - (-1.0 / (firmware.rates.attitude as f64 * tau)).exp() } else { 1.0 }
}

/// The motors' speeds one tick on: each goes `step` of the way from where it was to `target`, a
/// first-order lag exact for a command held over the tick; at the first tick, at its command.
pub fn lagged(speeds: Option<[f64; 4]>, target: [f64; 4], step: f64) -> [f64; 4] {
    match speeds {
        Some(s) => [0, 1, 2, 3].map(|i| s[i] + step * (target[i] - s[i])),
        None => target,
    }
}

/// The simulated aircraft's four motors as the firmware drives them: the legacy mix and cap,
/// Bitcraze's thrust map, and the motors' lag, one attitude tick at a time.
#[derive(Debug, Clone)]
pub struct Motors<'a> {
    map: FirmwareMap,
    vehicle: &'a Vehicle,
    /// The rotor speeds reached [rad/s]; `None` before the first tick.
    speeds: Option<[f64; 4]>,
    step: f64,
}

impl<'a> Motors<'a> {
    /// The motors of `vehicle`, through `map`, with the lag and rate of `firmware`.
    pub fn new(map: FirmwareMap, vehicle: &'a Vehicle, firmware: &FirmwareGains) -> Self {
        Self { map, vehicle, speeds: None, step: lag_step(firmware) }
    }

    /// The rotor speeds [rad/s] after one tick of `control`.
    pub fn drive(&mut self, control: &LegacyControl) -> SVector<f64, 4> {
        let target = rotor_speeds(&legacy_motor_pwm(control), &self.map, self.vehicle);
        let speeds = lagged(self.speeds, target, self.step);
        self.speeds = Some(speeds);
        SVector::<f64, 4>::from(speeds)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn control(thrust: i32, roll: i16, pitch: i16, yaw: i16) -> LegacyControl {
        LegacyControl { thrust, roll, pitch, yaw }
    }

    #[test]
    fn roll_lifts_the_left_pitch_the_front_yaw_the_counter_clockwise_pair() {
        // Positive roll: right side down, so the left motors (M3, M4) push more.
        assert_eq!(legacy_motor_pwm(&control(30_000, 200, 0, 0)), [29_900, 29_900, 30_100, 30_100]);
        // Positive (legacy) pitch: nose up, so the front motors (M1, M4) push more.
        assert_eq!(legacy_motor_pwm(&control(30_000, 0, 200, 0)), [30_100, 29_900, 29_900, 30_100]);
        // Positive yaw command: M1 and M3 (counter-clockwise rotors) faster, whose drag turns the
        // body clockwise; the controller sends the rate PID's output negated for that reason.
        assert_eq!(legacy_motor_pwm(&control(30_000, 0, 0, 100)), [30_100, 29_900, 30_100, 29_900]);
        // r = roll / 2 is truncated to an integer first.
        assert_eq!(legacy_motor_pwm(&control(30_000, 3, 0, 0)), [29_999, 29_999, 30_001, 30_001]);
    }

    #[test]
    fn all_motors_are_lowered_together_above_full_and_none_goes_below_idle() {
        assert_eq!(legacy_motor_pwm(&control(65_000, 2_000, 0, 0)), [63_535, 63_535, 65_535, 65_535]);
        assert_eq!(legacy_motor_pwm(&control(500, 2_000, 0, 0)), [0, 0, 1_500, 1_500]);
    }
}
