//! The PID every loop of the Control chapter is built from: parallel form, the derivative taken
//! on the measurement (so a step in the reference gives no derivative kick) or, as Simulink's PID
//! block does, on the error; optionally low-pass filtered; with output limits and an integrator
//! that stops winding up while the output is saturated.
//!
//! ```text
//! on the measurement:  u = K_p e + K_i ∫e dt − K_d ẏ_f      e = r − y, ẏ the measured rate
//! on the error:        u = K_p e + K_i ∫e dt + K_d ė_f      ė = (e_k − e_k−1) / dt
//! ```
//!
//! (_f: through a first-order filter T_f.) The measured rate ẏ is passed in (on a quadrotor it
//! comes from the gyroscope and the velocity estimate), so no difference quotient is needed; the
//! error's derivative is one, and it passes on the rate of a moving reference, which a cascade's
//! inner loop may need to keep up.

use serde::{Deserialize, Serialize};

// ANCHOR: gains
/// The three gains of a PID in parallel form.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PidGains {
    /// K_p: output per unit error.
    pub kp: f64,
    /// K_i: output per unit error and second.
    pub ki: f64,
    /// K_d: output per unit rate of the measurement.
    pub kd: f64,
}
// ANCHOR_END: gains

impl PidGains {
    /// The gains K_p, K_i, K_d.
    pub const fn new(kp: f64, ki: f64, kd: f64) -> Self {
        Self { kp, ki, kd }
    }

    /// A proportional controller alone (K_i = K_d = 0), as Ziegler–Nichols starts.
    pub const fn proportional(kp: f64) -> Self {
        Self { kp, ki: 0.0, kd: 0.0 }
    }
}

/// What the derivative term differentiates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DerivativeOf {
    /// −K_d ẏ: no kick when the reference steps; blind to the reference's own rate.
    #[default]
    Measurement,
    /// K_d ė: follows a moving reference; a step in it gives a one-sample kick.
    Error,
}

/// Everything about a PID but its state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PidSettings {
    /// K_p, K_i, K_d.
    pub gains: PidGains,
    /// Whether the D term acts on the measured rate (the default) or on the error's rate.
    pub derivative_of: DerivativeOf,
    /// The output is clamped to [−limit, limit]; `None`: no limit.
    pub output_limit: Option<f64>,
    /// T_f [s] of the first-order filter on the measured rate; 0: unfiltered.
    pub derivative_filter: f64,
}

impl PidSettings {
    /// These gains alone: derivative on the measurement, no output limit, no filter.
    pub const fn plain(gains: PidGains) -> Self {
        Self { gains, derivative_of: DerivativeOf::Measurement, output_limit: None, derivative_filter: 0.0 }
    }
}

// ANCHOR: pid
/// A PID with its state: the error's integral and the filtered rate.
#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    /// The gains and options this PID runs with.
    pub settings: PidSettings,
    integral: f64,
    filtered_rate: Option<f64>,
    previous_error: Option<f64>,
    saturated: bool,
}

impl Pid {
    /// A PID with these settings and a zero state (no integral, no previous sample).
    pub fn new(settings: PidSettings) -> Self {
        Self { settings, integral: 0.0, filtered_rate: None, previous_error: None, saturated: false }
    }

    /// One update: the output for error `error = r − y` and measured rate `rate = ẏ` (units of y
    /// per second), to be held for `dt` [s]; the integral then advances by `error · dt` unless the
    /// output is saturated and the error would drive it further out (conditional integration).
    ///
    /// **Task** `pid_update` (`scripts/task.sh start pid_update`). Return
    /// u = K_p e + K_i I − K_d ẏ_f, where I is the integral of the error *before* this sample, and
    /// - the rate of the D term is `rate` when `derivative_of` is `Measurement`, and −(e − e_prev)/dt
    ///   when it is `Error` (0 on the first update: there is no previous error yet);
    /// - with `derivative_filter` T_f > 0 that rate is filtered, ẏ_f ← ẏ_f + dt/(T_f + dt)·(ẏ − ẏ_f),
    ///   the first sample taken as it is;
    /// - with an `output_limit` the output is clamped to ±limit, and `saturated` records whether
    ///   the clamp acted;
    /// - then I ← I + e·dt, except when saturated with e of the sign of the unclamped output.
    ///
    /// Keep `previous_error` and `filtered_rate` for the next call. Checked by
    /// `tests/tasks/control.rs` and the attitude and position steps' pinned answers.
    pub fn update(&mut self, error: f64, rate: f64, dt: f64) -> f64 {
        let PidSettings { gains, derivative_of, output_limit, derivative_filter } = self.settings;
        // The rate the derivative term opposes: ẏ, or −ė (so both read "− K_d · rate").
        let rate = match derivative_of {
            DerivativeOf::Measurement => rate,
            DerivativeOf::Error => -self.previous_error.map_or(0.0, |previous| (error - previous) / dt),
        };
        self.previous_error = Some(error);
        // Backward Euler of T_f ẏ_f + ẏ_f = ẏ; the first sample starts the filter at ẏ.
        let rate = match self.filtered_rate {
            Some(previous) if derivative_filter > 0.0 => {
                let alpha = dt / (derivative_filter + dt);
                previous + alpha * (rate - previous)
            }
            _ => rate,
        };
        self.filtered_rate = Some(rate);
        let unlimited = gains.kp * error + gains.ki * self.integral - gains.kd * rate;
        let output = match output_limit {
            Some(limit) => unlimited.clamp(-limit, limit),
            None => unlimited,
        };
        self.saturated = output != unlimited;
        let winding_up = self.saturated && error * unlimited > 0.0;
        if !winding_up {
            self.integral += error * dt;
        }
        output
    }
    // ANCHOR_END: pid

    /// This PID as if it had been running at rest, with zero error and zero rate, before its
    /// first update: the other start rule (the conventions page). The chapter's runs start a new
    /// PID at the step, whose first update has no previous error, so a derivative on the error
    /// never sees the step; Simulink's continuous loop has no first sample, and with this start
    /// the derivative on the error sees the step at the first update, as (e − 0)/dt.
    pub fn running_at_rest(mut self) -> Self {
        self.previous_error = Some(0.0);
        self.filtered_rate = Some(0.0);
        self
    }

    /// ∫e dt so far.
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// Whether the last output was clamped at the limit.
    pub fn saturated(&self) -> bool {
        self.saturated
    }

    /// Back to the state of a new controller.
    pub fn reset(&mut self) {
        *self = Self::new(self.settings);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pid(kp: f64, ki: f64, kd: f64) -> Pid {
        Pid::new(PidSettings::plain(PidGains::new(kp, ki, kd)))
    }

    #[test]
    fn the_three_terms_add() {
        let mut c = pid(2.0, 3.0, 5.0);
        // First update: no integral yet; derivative acts on the measured rate with a minus sign.
        assert_eq!(c.update(1.0, 0.5, 0.1), 2.0 * 1.0 + 0.0 - 5.0 * 0.5);
        assert!((c.integral() - 0.1).abs() < 1e-15);
        assert_eq!(c.update(1.0, 0.0, 0.1), 2.0 + 3.0 * 0.1);
    }

    #[test]
    fn a_reference_step_gives_no_derivative_kick() {
        // The derivative reads the measurement's rate only: a jump in the error changes only
        // the proportional term.
        let mut c = pid(1.0, 0.0, 10.0);
        assert_eq!(c.update(0.0, 0.0, 0.01), 0.0);
        assert_eq!(c.update(1.0, 0.0, 0.01), 1.0);
    }

    #[test]
    fn the_output_is_clamped_and_the_integral_does_not_wind_up() {
        let mut c = Pid::new(PidSettings {
            output_limit: Some(1.0),
            ..PidSettings::plain(PidGains::new(10.0, 1.0, 0.0))
        });
        for _ in 0..100 {
            assert_eq!(c.update(1.0, 0.0, 0.1), 1.0);
        }
        assert!(c.saturated());
        assert_eq!(c.integral(), 0.0, "no integration while saturated in the error's direction");
        // An error of the other sign integrates at once.
        c.update(-0.01, 0.0, 0.1);
        assert!(c.integral() < 0.0);
    }

    #[test]
    fn on_the_error_the_derivative_follows_the_reference() {
        let mut c = Pid::new(PidSettings {
            derivative_of: DerivativeOf::Error,
            ..PidSettings::plain(PidGains::new(0.0, 0.0, 2.0))
        });
        assert_eq!(c.update(0.0, 123.0, 0.1), 0.0, "the measured rate is not used");
        // The error ramps by 0.5 per 0.1 s: ė = 5, u = K_d ė = 10.
        assert!((c.update(0.5, 0.0, 0.1) - 10.0).abs() < 1e-12);
        assert!((c.update(1.0, 0.0, 0.1) - 10.0).abs() < 1e-12);
    }

    #[test]
    fn running_at_rest_the_derivative_on_the_error_sees_the_first_step() {
        let settings = PidSettings {
            derivative_of: DerivativeOf::Error,
            ..PidSettings::plain(PidGains::new(0.0, 0.0, 2.0))
        };
        // A new PID: no previous error, no kick. Running at rest: ė = (0.5 − 0) / 0.1 = 5.
        assert_eq!(Pid::new(settings).update(0.5, 0.0, 0.1), 0.0);
        assert!((Pid::new(settings).running_at_rest().update(0.5, 0.0, 0.1) - 10.0).abs() < 1e-12);
        // On the measurement the start rule changes nothing.
        let measured = PidSettings::plain(PidGains::new(1.0, 0.0, 2.0));
        assert_eq!(
            Pid::new(measured).update(0.5, 0.25, 0.1),
            Pid::new(measured).running_at_rest().update(0.5, 0.25, 0.1)
        );
    }

    #[test]
    fn the_filter_lags_the_rate() {
        let mut c = Pid::new(PidSettings {
            derivative_filter: 0.09,
            ..PidSettings::plain(PidGains::new(0.0, 0.0, 1.0))
        });
        assert_eq!(c.update(0.0, 0.0, 0.01), 0.0);
        // α = 0.01 / (0.09 + 0.01) = 0.1 of the way to the new rate.
        assert!((c.update(0.0, 1.0, 0.01) + 0.1).abs() < 1e-15);
        assert!((c.update(0.0, 1.0, 0.01) + 0.19).abs() < 1e-15);
    }
}
