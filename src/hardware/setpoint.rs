//! The commands a Crazyflie takes: the legacy roll-pitch-yawrate-thrust setpoint of Bitcraze's
//! commander (crazyflie-lib `Commander::setpoint_rpyt(roll, pitch, yawrate, thrust: u16)`), made
//! from what our controllers ask for.
//!
//! ```text
//! roll    [deg]    = φ*                 right-handed about the body x axis (forward)
//! pitch   [deg]    = θ*                 the library negates it into the firmware's nose-up pitch
//! yawrate [deg/s]  = −ψ̇*               the firmware negates it back ("legacy rate input is inverted")
//! thrust  [0..=60000] = PWM(T*)         an integer; the firmware caps it at 60000
//! ```
//!
//! Why each sign, with the library's and the firmware's lines: [`super::wire`]. The library's
//! u16 would take up to 65535; the firmware would cap anything above 60000, so the conversion
//! caps there itself and the command printed is the command flown.

use serde::Serialize;

pub use super::wire::CrazyflieSetpoint;
use super::wire::library_arguments;

/// The largest thrust the firmware takes from this setpoint (`MAX_THRUST`).
pub const THRUST_MAX: u16 = super::wire::FIRMWARE_MAX_THRUST;
/// Below this thrust the firmware keeps the motors off (`MIN_THRUST`).
pub const THRUST_MIN: u16 = super::wire::FIRMWARE_MIN_THRUST;

/// What our controllers ask of the aircraft, in SI units and our conventions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AttitudeCommand {
    /// φ* [rad], right-handed about body x.
    pub roll: f64,
    /// θ* [rad], right-handed about body y (positive accelerates +x at hover).
    pub pitch: f64,
    /// ψ̇* [rad/s], counter-clockwise from above.
    pub yaw_rate: f64,
    /// T* [N], the total thrust.
    pub thrust: f64,
}

/// Limits applied before a command is sent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SetpointLimits {
    /// Largest |roll| and |pitch| [deg] sent.
    pub max_tilt: f64,
    /// Largest |yaw rate| [deg/s] sent.
    pub max_yaw_rate: f64,
}

// ANCHOR: to_setpoint
/// Converts a command to the arguments of `setpoint_rpyt`: degrees, angles clamped to `limits`,
/// the signs of [`super::wire`] (pitch as it is, the yaw rate negated), thrust through `pwm_for`
/// (thrust [N] → PWM), rounded and clamped to 0 ..= [`THRUST_MAX`]. A value that is not a number becomes 0 (level, no rotation, motors off):
/// the only safe command when the controller has failed.
pub fn to_setpoint(
    command: &AttitudeCommand,
    limits: &SetpointLimits,
    pwm_for: impl Fn(f64) -> f64,
) -> CrazyflieSetpoint {
    let angle = |rad: f64, limit: f64| if rad.is_nan() { 0.0 } else { rad.to_degrees().clamp(-limit, limit) };
    let pwm = pwm_for(command.thrust);
    let thrust = if pwm.is_nan() { 0 } else { pwm.round().clamp(0.0, THRUST_MAX as f64) as u16 };
    library_arguments(
        angle(command.roll, limits.max_tilt),
        angle(command.pitch, limits.max_tilt),
        angle(command.yaw_rate, limits.max_yaw_rate),
        thrust,
    )
}
// ANCHOR_END: to_setpoint

#[cfg(test)]
mod tests {
    use super::*;

    const LIMITS: SetpointLimits = SetpointLimits { max_tilt: 20.0, max_yaw_rate: 200.0 };
    fn level(thrust: f64) -> AttitudeCommand {
        AttitudeCommand { roll: 0.0, pitch: 0.0, yaw_rate: 0.0, thrust }
    }
    fn identity(t: f64) -> f64 {
        t
    }

    #[test]
    fn thrust_is_clamped_at_both_ends() {
        assert_eq!(to_setpoint(&level(-5.0), &LIMITS, identity).thrust, 0);
        assert_eq!(to_setpoint(&level(0.4), &LIMITS, identity).thrust, 0);
        assert_eq!(to_setpoint(&level(0.5), &LIMITS, identity).thrust, 1, "rounds half away from zero");
        assert_eq!(to_setpoint(&level(59_999.6), &LIMITS, identity).thrust, THRUST_MAX);
        assert_eq!(to_setpoint(&level(60_000.0), &LIMITS, identity).thrust, THRUST_MAX);
        assert_eq!(to_setpoint(&level(65_535.0), &LIMITS, identity).thrust, THRUST_MAX);
        assert_eq!(to_setpoint(&level(1e30), &LIMITS, identity).thrust, THRUST_MAX);
        assert_eq!(to_setpoint(&level(f64::NAN), &LIMITS, identity).thrust, 0);
        assert_eq!(to_setpoint(&level(f64::INFINITY), &LIMITS, identity).thrust, THRUST_MAX);
    }

    #[test]
    fn forward_is_positive_pitch_left_negative_roll_counter_clockwise_negative_yaw_rate() {
        // The arguments of setpoint_rpyt; what the firmware makes of them: wire.rs's tests.
        let forward = to_setpoint(&AttitudeCommand { pitch: 0.1, ..level(0.0) }, &LIMITS, identity);
        assert!((forward.pitch - 0.1f64.to_degrees() as f32).abs() < 1e-5, "{}", forward.pitch);
        let left = to_setpoint(&AttitudeCommand { roll: -0.1, ..level(0.0) }, &LIMITS, identity);
        assert!((left.roll + 0.1f64.to_degrees() as f32).abs() < 1e-5, "{}", left.roll);
        let ccw = to_setpoint(&AttitudeCommand { yaw_rate: 1.0, ..level(0.0) }, &LIMITS, identity);
        assert!((ccw.yaw_rate + 1f64.to_degrees() as f32).abs() < 1e-4, "{}", ccw.yaw_rate);
    }

    #[test]
    fn angles_are_clamped_to_the_limits() {
        let wild = AttitudeCommand { roll: 2.0, pitch: -2.0, yaw_rate: -100.0, thrust: 0.0 };
        let s = to_setpoint(&wild, &LIMITS, identity);
        assert_eq!((s.roll, s.pitch, s.yaw_rate), (20.0, -20.0, 200.0));
        let nan = AttitudeCommand { roll: f64::NAN, pitch: f64::NAN, yaw_rate: f64::NAN, thrust: 0.0 };
        let s = to_setpoint(&nan, &LIMITS, identity);
        assert_eq!((s.roll, s.pitch, s.yaw_rate, s.thrust), (0.0, 0.0, 0.0, 0));
    }
}
