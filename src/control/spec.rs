//! What the Control chapter's data files share: a PID's gains and limits, and how a loop is
//! run (horizon, controller period, integrator step, log step). Read with serde, then checked
//! with the file and line of any value that makes no sense.

use serde::{Deserialize, Serialize};

use super::attitude::AttitudeSettings;
use super::pid::{DerivativeOf, PidGains, PidSettings};
use crate::data::{DataError, DataFile, require_finite, shown};
use crate::sim::horizon::MAX_SAMPLES;
use crate::sim::{Integrator, LoopSettings, SimulationError, check_settings};

// ANCHOR: pid_spec
/// A PID as a data file gives it: `kp`, `ki`, `kd`, and optionally `derivative_of`
/// ("measurement", the default, or "error"), `output_limit` and `derivative_filter` [s].
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PidSpec {
    /// K_p: output per unit error.
    pub kp: f64,
    /// K_i: output per unit error and second.
    pub ki: f64,
    /// K_d: output per unit rate.
    pub kd: f64,
    /// What the D term differentiates: "measurement" (the default) or "error".
    #[serde(default)]
    pub derivative_of: DerivativeOf,
    /// The output is clamped to [−limit, limit]; missing: no limit.
    pub output_limit: Option<f64>,
    /// T_f [s] of the rate filter; missing: unfiltered.
    pub derivative_filter: Option<f64>,
}
// ANCHOR_END: pid_spec

/// `K_p = 1.500, K_i = 0.100, K_d = 0.800`: how every table of the chapter states a PID's gains.
impl std::fmt::Display for PidSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::fixed::fixed;
        write!(f, "K_p = {}, K_i = {}, K_d = {}", fixed(self.kp, 3), fixed(self.ki, 3), fixed(self.kd, 3))
    }
}

/// The attitude loop as the chapter's data files give it: one `[attitude]` PID for roll, pitch
/// and yaw (the report's one PID block for the angles) and one `[altitude]`.
pub fn attitude_settings(angles: &PidSpec, altitude: &PidSpec) -> AttitudeSettings {
    let angles = angles.settings();
    AttitudeSettings { roll: angles, pitch: angles, yaw: angles, altitude: altitude.settings() }
}

impl PidSpec {
    /// The settings a [`Pid`](super::pid::Pid) runs with.
    pub fn settings(&self) -> PidSettings {
        PidSettings {
            gains: PidGains::new(self.kp, self.ki, self.kd),
            derivative_of: self.derivative_of,
            output_limit: self.output_limit,
            derivative_filter: self.derivative_filter.unwrap_or(0.0),
        }
    }

    /// Gains finite and at least 0, a limit above 0, a filter time constant at least 0.
    pub fn check(&self, file: &DataFile, table: &str) -> Result<(), DataError> {
        for (name, value) in [("kp", self.kp), ("ki", self.ki), ("kd", self.kd)] {
            at_least_zero(file, &format!("{table}.{name}"), value, "a gain")?;
        }
        if let Some(limit) = self.output_limit {
            let field = format!("{table}.output_limit");
            require_finite(file, &field, limit)?;
            if limit <= 0.0 {
                return Err(
                    file.error(&field, format!("expected an output limit greater than 0, found {limit}"))
                );
            }
        }
        if let Some(filter) = self.derivative_filter {
            at_least_zero(
                file,
                &format!("{table}.derivative_filter"),
                filter,
                "a filter time constant in s",
            )?;
        }
        Ok(())
    }
}

/// The smallest step a study flies, in the step's own unit (m, or ° for an angle): below it the
/// simulation's rounding, not the step, decides the metrics (issue 30, class 4: a step of 1e-15 m
/// measured an overshoot of 19.5 %, and a Ziegler–Nichols verdict flipped with the step's size).
pub const MIN_STEP: f64 = 1e-6;

/// A step of a reference is 0 (that channel is not stepped) or at least [`MIN_STEP`] in size.
pub fn resolvable_step(file: &DataFile, field: &str, value: f64, unit: &str) -> Result<(), DataError> {
    if value != 0.0 && value.abs() < MIN_STEP {
        return Err(file.error(
            field,
            format!(
                "expected 0 or a step whose size is at least {} {unit}, found {}: a smaller step is below what \
                 the simulation resolves, so its rounding, not the step, would decide the metrics",
                crate::data::shown(MIN_STEP),
                crate::data::shown(value)
            ),
        ));
    }
    Ok(())
}

fn at_least_zero(file: &DataFile, field: &str, value: f64, what: &str) -> Result<f64, DataError> {
    require_finite(file, field, value)?;
    if value < 0.0 {
        return Err(file.error(field, format!("expected {what} of at least 0, found {value}")));
    }
    Ok(value)
}

/// The most logged samples a run may ask for (the sim core's own cap is larger).
const MAX_LOGGED: f64 = 100_000.0;
/// The most controller updates a run may ask for (200 s at 1 kHz): a run of the chapter takes
/// well under a second at this size; a file asking for more is a slip, not an exercise.
pub const MAX_UPDATES: f64 = 200_000.0;

// ANCHOR: loop_spec
/// How every run of a file is flown: `[loop]`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LoopSpec {
    /// [s] of each run.
    pub horizon: f64,
    /// [s] between controller updates (its output is held in between).
    pub control_period: f64,
    /// [s] of the RK4 step; at most the control period.
    pub integrator_step: f64,
    /// [s] between logged samples; a whole number of control periods.
    pub log_step: f64,
}
// ANCHOR_END: loop_spec

impl LoopSpec {
    /// The settings of the closed-loop runner: RK4 at `integrator_step`, logging every `log_step`.
    pub fn settings(&self) -> LoopSettings {
        LoopSettings {
            horizon: self.horizon,
            control_period: self.control_period,
            integrator: Integrator::Rk4 { step: self.integrator_step },
            log_every: (self.log_step / self.control_period).round() as usize,
        }
    }

    /// Every duration positive, steps that fit in one another, and a run of bounded size.
    pub fn check(&self, file: &DataFile) -> Result<(), DataError> {
        let positive = |field: &str, value: f64, what: &str| -> Result<(), DataError> {
            require_finite(file, field, value)?;
            if value > 0.0 {
                Ok(())
            } else {
                Err(file.error(field, format!("expected {what} greater than 0 s, found {value}")))
            }
        };
        positive("loop.horizon", self.horizon, "a horizon")?;
        positive("loop.control_period", self.control_period, "a control period")?;
        positive("loop.integrator_step", self.integrator_step, "an integrator step")?;
        positive("loop.log_step", self.log_step, "a log step")?;
        if self.control_period > self.horizon {
            return Err(file.error(
                "loop.control_period",
                format!(
                    "expected a control period of at most the horizon {} s, found {}",
                    self.horizon, self.control_period
                ),
            ));
        }
        if self.horizon / self.control_period > MAX_UPDATES {
            return Err(file.error(
                "loop.control_period",
                format!("expected at most {MAX_UPDATES} controller updates per run (horizon / control period); make the period longer or the horizon shorter"),
            ));
        }
        if self.integrator_step > self.control_period {
            return Err(file.error(
                "loop.integrator_step",
                format!(
                    "expected an integrator step of at most the control period {} s, found {}",
                    self.control_period, self.integrator_step
                ),
            ));
        }
        let per = self.log_step / self.control_period;
        if per.round() < 1.0 || (per - per.round()).abs() > 1e-9 * per {
            return Err(file.error(
                "loop.log_step",
                format!(
                    "expected a whole number of control periods ({} s), found {}",
                    self.control_period, self.log_step
                ),
            ));
        }
        if self.horizon / self.log_step > MAX_LOGGED {
            return Err(file.error(
                "loop.log_step",
                format!("expected at most {MAX_LOGGED:e} logged samples per run; make the log step larger"),
            ));
        }
        self.check_with_runner(file, "loop.horizon", self.horizon)
    }

    /// A planned trajectory from `knots[0]` to its last knot [s] must end within the horizon, or
    /// the flight is judged before the plan is over (issue 30, class 6: such a plan hovered and
    /// reported "arrival: never", or flew no hoop). `what` names the plan in the message.
    pub fn check_plan_fits(&self, file: &DataFile, what: &str, knots: &[f64]) -> Result<(), DataError> {
        let (start, end) = (knots.first().copied().unwrap_or(0.0), knots.last().copied().unwrap_or(0.0));
        if end > self.horizon {
            return Err(file.error(
                "loop.horizon",
                format!(
                    "expected a horizon that holds every trajectory, found {} s while {what} runs from {} s to {} s; \
                     make loop.horizon longer or the plan's knots earlier",
                    shown(self.horizon),
                    shown(start),
                    shown(end)
                ),
            ));
        }
        Ok(())
    }

    /// What the closed-loop runner itself would refuse, refused here with the field it is about
    /// (issue 30, class 5: the runner's messages named no file or line). `horizon` is the run's
    /// horizon, `horizon_field` where it is set (a study may fly a horizon of its own).
    pub fn check_with_runner(
        &self,
        file: &DataFile,
        horizon_field: &str,
        horizon: f64,
    ) -> Result<(), DataError> {
        let settings = LoopSettings { horizon, ..self.settings() };
        check_settings(&settings).map(|_| ()).map_err(|e| {
            let field = match e {
                SimulationError::BadHorizon(_) => horizon_field,
                SimulationError::BadControlPeriod { .. } => "loop.control_period",
                SimulationError::BadSampleStep(_) => "loop.log_step",
                SimulationError::TooManySteps { limit, .. } if limit == MAX_SAMPLES => "loop.log_step",
                _ => "loop.integrator_step",
            };
            file.error(
                field,
                format!(
                    "expected settings the simulator can run with a horizon of {} s; {e}",
                    shown(horizon)
                ),
            )
        })
    }
}
