//! Thrust and PWM: Bitcraze's published per-rotor map and the report's linear mappings.
//!
//! ```text
//! firmware (per rotor):  T_rotor [N] = a p² + b p,   p = PWM / 65535
//! report:                PWM = c0 + c1 u
//! ```
//!
//! The firmware map is from Bitcraze's crazyflie-firmware release 2025.02,
//! `src/modules/src/power_distribution_quadrotor.c` (a = 0.091492681, b = 0.067673604). Commit
//! 3893c67f removed it; from release 2025.09 the firmware models a motor's thrust from its
//! voltage instead (`VMOTOR2THRUST*` in `platform_defaults_cf2.h`).

use serde::{Deserialize, Serialize};

/// The largest PWM command a motor takes (16 bits).
pub const PWM_FULL: f64 = 65535.0;

/// Bitcraze's per-rotor thrust map, for an aircraft whose rotors all get the same PWM.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FirmwareMap {
    /// Coefficient of p² [N].
    pub a: f64,
    /// Coefficient of p [N].
    pub b: f64,
    /// How many rotors share the thrust.
    pub rotors: u32,
}

impl FirmwareMap {
    /// Total thrust [N] of all rotors at `pwm` (same on every motor).
    pub fn thrust(&self, pwm: f64) -> f64 {
        let p = pwm / PWM_FULL;
        self.rotors as f64 * (self.a * p * p + self.b * p)
    }

    /// The thrust at full PWM [N].
    pub fn full_thrust(&self) -> f64 {
        self.thrust(PWM_FULL)
    }

    /// The PWM that gives a total `thrust` [N]: the positive root of a p² + b p = T / rotors;
    /// `None` outside 0 ..= full thrust.
    pub fn pwm_for(&self, thrust: f64) -> Option<f64> {
        if !(0.0..=self.full_thrust()).contains(&thrust) {
            return None;
        }
        let per_rotor = thrust / self.rotors as f64;
        // The rationalised root b'/(…) avoids cancellation for small thrust.
        let root = 2.0 * per_rotor / (self.b + (self.b * self.b + 4.0 * self.a * per_rotor).sqrt());
        Some(root * PWM_FULL)
    }
}

/// A mapping as the report writes it: PWM = c0 + c1 u.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LinearMapping {
    /// PWM at u = 0.
    pub c0: f64,
    /// PWM per newton of u.
    pub c1: f64,
}

impl LinearMapping {
    /// The PWM for input `u` [N], unclamped.
    pub fn pwm(&self, u: f64) -> f64 {
        self.c0 + self.c1 * u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BITCRAZE: FirmwareMap = FirmwareMap { a: 0.091492681, b: 0.067673604, rotors: 4 };

    #[test]
    fn the_inverse_round_trips() {
        for pwm in [0.0, 1000.0, 30000.0, 44150.0, 65535.0] {
            let back = BITCRAZE.pwm_for(BITCRAZE.thrust(pwm)).unwrap();
            assert!((back - pwm).abs() < 1e-6, "{pwm} -> {back}");
        }
        assert_eq!(BITCRAZE.pwm_for(-0.1), None);
        assert_eq!(BITCRAZE.pwm_for(BITCRAZE.full_thrust() * 1.01), None);
    }
}
