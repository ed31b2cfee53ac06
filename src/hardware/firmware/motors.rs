//! From the controller's commands to the rotors: the firmware's legacy power distribution
//! (`power_distribution_quadrotor.c`, `powerDistributionLegacy` and `powerDistributionCap`),
//! then each motor's PWM through Bitcraze's thrust map to the rotor speed our model takes.
//! Battery compensation (stabilizer.c, `batteryCompensation`) is left out: the map is read as the
//! thrust of a compensated motor.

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
