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
    ///
    /// **Task** `pwm_for_thrust` (`scripts/task.sh start pwm_for_thrust`). `thrust` [N] is the
    /// total the aircraft needs, shared equally by its `self.rotors` rotors, each of which gives
    /// `self.a` p² + `self.b` p [N] at the duty p = PWM / [`PWM_FULL`] (a ≥ 0, b > 0: the map rises
    /// from 0 at p = 0 to [`FirmwareMap::full_thrust`] at p = 1). Return `Some(PWM)`, the PWM in
    /// 0 ..= `PWM_FULL` that gives that thrust: the root p ≥ 0 of a p² + b p = thrust / rotors,
    /// times `PWM_FULL`; and `None` when the thrust is below 0 or above full thrust (no PWM gives
    /// it). Write the root as p = 2 T / (b + √(b² + 4 a T)), with T the thrust per rotor: the
    /// same number as the school formula (−b + √(b² + 4 a T)) / (2 a), but without subtracting two
    /// nearly equal numbers when T is small (the school form keeps only about half the digits
    /// there), and without dividing by a = 0 (a map without the p² term is then T / b). Checked by
    /// `tests/tasks/hardware.rs` and the PWM of "Bitcraze map, inverted" in the answer of §7.2.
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
