//! Steppers you can advance one interval at a time, the input held over it (a controller runs
//! between intervals): classical RK4 with a fixed step, and adaptive Dormand–Prince 5(4).
//! Both work on the stack: no allocation per step.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::dynamics::{Dynamics, StopReason};

/// Which integrator, with its settings.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum Integrator {
    /// Adaptive Dormand–Prince 5(4) with relative and absolute tolerances.
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (in the states' units).
        atol: f64,
    },
    /// Classical RK4 with a fixed step [s].
    Rk4 {
        /// The step [s].
        step: f64,
    },
}

impl std::fmt::Display for Integrator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Integrator::Dopri5 { rtol, atol } => write!(f, "Dopri5 (rtol {rtol:e}, atol {atol:e})"),
            Integrator::Rk4 { step } => write!(f, "RK4 (step {step:e} s)"),
        }
    }
}

/// What integrating cost: accepted and rejected steps, derivative evaluations.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StepStats {
    /// Steps that met the tolerance (every RK4 step).
    pub accepted_steps: u32,
    /// Steps rejected by the error control (always 0 for RK4).
    pub rejected_steps: u32,
    /// Evaluations of the derivative f.
    pub evaluations: u32,
}

/// One classical RK4 step of length `h` from (t, x), input `u` held.
#[inline]
pub fn rk4_step<D: Dynamics<N, M>, const N: usize, const M: usize>(
    dynamics: &D,
    t: f64,
    x: &SVector<f64, N>,
    u: &SVector<f64, M>,
    h: f64,
) -> SVector<f64, N> {
    let k1 = dynamics.derivative(t, x, u);
    let k2 = dynamics.derivative(t + 0.5 * h, &(x + k1 * (0.5 * h)), u);
    let k3 = dynamics.derivative(t + 0.5 * h, &(x + k2 * (0.5 * h)), u);
    let k4 = dynamics.derivative(t + h, &(x + k3 * h), u);
    x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}

/// A stepper: advances the state from t0 to t1 with the input held, checking the model's
/// validity after every step.
pub trait Stepper<const N: usize, const M: usize> {
    /// Advances `x` from `t0` to `t1` [s] with input `u` held; `Err` when the model's check fails
    /// or the integrator gives up (then `x` is the last state reached).
    fn advance<D: Dynamics<N, M>>(
        &mut self,
        dynamics: &D,
        t0: f64,
        t1: f64,
        x: &mut SVector<f64, N>,
        u: &SVector<f64, M>,
    ) -> Result<(), StopReason>;
    /// What the stepper has cost so far.
    fn stats(&self) -> StepStats;
}

/// Fixed-step RK4. An interval that is not a whole number of steps ends with one shorter step.
#[derive(Debug, Clone)]
pub struct Rk4 {
    /// The step [s].
    pub step: f64,
    stats: StepStats,
}

impl Rk4 {
    /// An RK4 stepper with this step [s].
    pub fn new(step: f64) -> Self {
        Self { step, stats: StepStats::default() }
    }
}

impl<const N: usize, const M: usize> Stepper<N, M> for Rk4 {
    fn advance<D: Dynamics<N, M>>(
        &mut self,
        dynamics: &D,
        t0: f64,
        t1: f64,
        x: &mut SVector<f64, N>,
        u: &SVector<f64, M>,
    ) -> Result<(), StopReason> {
        // Steps counted from t0 (not accumulated) so that t1 is met exactly.
        let n = ((t1 - t0) / self.step * (1.0 - 1e-12)).ceil().max(1.0) as u64;
        let h = (t1 - t0) / n as f64;
        for i in 0..n {
            *x = rk4_step(dynamics, t0 + i as f64 * h, x, u, h);
            self.stats.accepted_steps += 1;
            self.stats.evaluations += 4;
            dynamics.check(x)?;
        }
        Ok(())
    }
    fn stats(&self) -> StepStats {
        self.stats
    }
}

/// Adaptive Dormand–Prince 5(4) (the tableau of Hairer, Nørsett and Wanner, "Solving ODEs I",
/// II.5), restarted at each interval because the held input may jump there. The step size is
/// carried from one interval to the next.
#[derive(Debug, Clone)]
pub struct Dopri5 {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (in the states' units).
    pub atol: f64,
    /// The most steps one interval may take before the run stops as given up.
    pub max_steps_per_interval: u32,
    h: Option<f64>,
    stats: StepStats,
}

impl Dopri5 {
    /// A stepper with these tolerances, at most 100 000 steps per interval.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self { rtol, atol, max_steps_per_interval: 100_000, h: None, stats: StepStats::default() }
    }
}

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A2: [f64; 1] = [1.0 / 5.0];
const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
const A5: [f64; 4] = [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0];
const A6: [f64; 5] = [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0];
/// Fifth-order weights (also the last stage's row: first same as last).
const B5: [f64; 6] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0];
/// Fifth minus fourth order weights: the error estimate.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

impl<const N: usize, const M: usize> Stepper<N, M> for Dopri5 {
    fn advance<D: Dynamics<N, M>>(
        &mut self,
        dynamics: &D,
        t0: f64,
        t1: f64,
        x: &mut SVector<f64, N>,
        u: &SVector<f64, M>,
    ) -> Result<(), StopReason> {
        let span = t1 - t0;
        let mut t = t0;
        let mut h = self.h.unwrap_or(span).min(span);
        let mut k1 = dynamics.derivative(t, x, u);
        self.stats.evaluations += 1;
        let mut steps = 0;
        while t < t1 - 1e-12 * span {
            if steps >= self.max_steps_per_interval {
                return Err(StopReason::IntegratorGaveUp(format!(
                    "more than {} steps in one interval at t = {t:e} s",
                    self.max_steps_per_interval
                )));
            }
            steps += 1;
            let last = t + h >= t1 - 1e-12 * span;
            if last {
                h = t1 - t;
            }
            let f = |c: f64, y: SVector<f64, N>| dynamics.derivative(t + c * h, &y, u);
            let k2 = f(C[1], *x + k1 * (h * A2[0]));
            let k3 = f(C[2], *x + (k1 * A3[0] + k2 * A3[1]) * h);
            let k4 = f(C[3], *x + (k1 * A4[0] + k2 * A4[1] + k3 * A4[2]) * h);
            let k5 = f(C[4], *x + (k1 * A5[0] + k2 * A5[1] + k3 * A5[2] + k4 * A5[3]) * h);
            let k6 = f(C[5], *x + (k1 * A6[0] + k2 * A6[1] + k3 * A6[2] + k4 * A6[3] + k5 * A6[4]) * h);
            let y = *x + (k1 * B5[0] + k3 * B5[2] + k4 * B5[3] + k5 * B5[4] + k6 * B5[5]) * h;
            let k7 = f(C[6], y);
            self.stats.evaluations += 6;
            let err = (k1 * E[0] + k3 * E[2] + k4 * E[3] + k5 * E[4] + k6 * E[5] + k7 * E[6]) * h;
            let mut sum = 0.0;
            for i in 0..N {
                let scale = self.atol + self.rtol * x[i].abs().max(y[i].abs());
                sum += (err[i] / scale).powi(2);
            }
            let norm = (sum / N as f64).sqrt();
            if !norm.is_finite() {
                // The trial step left the finite numbers: try a much smaller one.
                self.stats.rejected_steps += 1;
                h *= 0.1;
                if h <= 1e-14 * t.abs().max(span) {
                    return Err(StopReason::Diverged);
                }
                continue;
            }
            let factor = (0.9 * norm.powf(-0.2)).clamp(0.2, 10.0);
            if norm <= 1.0 {
                t = if last { t1 } else { t + h };
                *x = y;
                k1 = k7;
                self.stats.accepted_steps += 1;
                dynamics.check(x)?;
                if !last {
                    self.h = Some(h * factor);
                }
                h *= factor;
            } else {
                self.stats.rejected_steps += 1;
                h *= factor.min(1.0);
            }
            if h <= 1e-14 * t.abs().max(span) {
                return Err(StopReason::IntegratorGaveUp(format!("step size underflow at t = {t:e} s")));
            }
        }
        Ok(())
    }
    fn stats(&self) -> StepStats {
        self.stats
    }
}
