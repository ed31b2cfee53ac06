//! Exercise 3.3: the cascaded position loop steps x and y to 2 m (together and alone), on the
//! linear and the nonlinear model, from hover and from a drop (the rotors stopped for a moment
//! first: the report's "non-actuated system being dropped"). Runs, gains and loop settings come
//! from `examples/data/position_step.toml`.

use std::fmt;
use std::path::Path;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::attitude::AttitudeSettings;
use super::flight::{ModelKind, fly, step_reference};
use super::inner_loop::{InnerLoop, inner_loops, write_inner_loops};
use super::metrics::step_metrics;
use super::metrics_table::{ChannelMetrics, METRICS_HEADER, write_metrics_row, write_outcome};
use super::pid::DerivativeOf;
use super::position::PositionController;
use super::spec::{LoopSpec, PidSpec, attitude_settings, resolvable_step};
use crate::data::{DataError, DataFile, check_names, require_finite};
use crate::fixed::fixed;
use crate::model::{EulerState, RotorSpeeds, Vehicle};
use crate::sim::{ClosedLoopRun, Controller, SimulationError};

/// One step: x*, y* [m] (missing ones are 0).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PositionStepSpec {
    /// The step's name, as the tables and figures show it.
    pub name: String,
    /// x* [m].
    #[serde(default)]
    pub x: f64,
    /// y* [m].
    #[serde(default)]
    pub y: f64,
}

/// How a run starts: hovering, or dropped with the rotors stopped for `free_fall` seconds.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StartSpec {
    /// [s] with the rotors stopped before the controller takes over; 0: from hover.
    pub free_fall: f64,
}

/// `examples/data/position_step.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PositionStepProblem {
    /// Horizon, control period, integrator step and log step (data file key `loop`).
    #[serde(rename = "loop")]
    pub flight: LoopSpec,
    /// The x and y loops (output: a horizontal acceleration in m/s², per metre of error).
    pub position: PidSpec,
    /// The roll, pitch and yaw PIDs.
    pub attitude: PidSpec,
    /// The altitude PID.
    pub altitude: PidSpec,
    /// The dropped start: how long the rotors stay stopped.
    pub dropped: StartSpec,
    /// The steps, one per `[[step]]` table.
    pub step: Vec<PositionStepSpec>,
}

/// The largest position step: 100 m.
const MAX_POSITION_STEP: f64 = 100.0;

impl PositionStepProblem {
    /// The bundled `examples/data/position_step.toml`, read and checked.
    pub fn bundled() -> Result<Self, DataError> {
        Self::load(crate::data::bundled_data("position_step.toml"))
    }

    /// Reads and checks a step file; `Err` names the file and line of the first bad value.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let problem: Self = file.parse()?;
        problem.check(&file)?;
        Ok(problem)
    }

    fn check(&self, file: &DataFile) -> Result<(), DataError> {
        self.flight.check(file)?;
        self.position.check(file, "position")?;
        self.attitude.check(file, "attitude")?;
        self.altitude.check(file, "altitude")?;
        let fall = require_finite(file, "dropped.free_fall", self.dropped.free_fall)?;
        if !(0.0..self.flight.horizon).contains(&fall) {
            return Err(file.error(
                "dropped.free_fall",
                format!(
                    "expected a time from 0 s to below the horizon {} s, found {fall}",
                    self.flight.horizon
                ),
            ));
        }
        if self.step.is_empty() {
            return Err(file.error("step", "expected at least one [[step]]"));
        }
        check_names(file, "step", self.step.iter().map(|s| s.name.as_str()))?;
        for (i, s) in self.step.iter().enumerate() {
            for (name, value) in [("x", s.x), ("y", s.y)] {
                let field = format!("step[{i}].{name}");
                require_finite(file, &field, value)?;
                if value.abs() > MAX_POSITION_STEP {
                    return Err(file.error(
                        &field,
                        format!("expected a reference within ±{MAX_POSITION_STEP} m, found {value}"),
                    ));
                }
                resolvable_step(file, &field, value, "m")?;
            }
            if s.x == 0.0 && s.y == 0.0 {
                return Err(file.error(&format!("step[{i}]"), "expected a step: x or y not 0"));
            }
        }
        Ok(())
    }

    /// The inner loops' settings: the attitude PID for roll, pitch and yaw, and the altitude PID.
    pub fn attitude_settings(&self) -> AttitudeSettings {
        attitude_settings(&self.attitude, &self.altitude)
    }
}

/// A controller that leaves the rotors stopped until `until`, then hands over: a drop.
struct Dropped<C> {
    inner: C,
    until: f64,
}

impl<C: Controller<12, 4, 4>> Controller<12, 4, 4> for Dropped<C> {
    fn update(&mut self, t: f64, x: &EulerState, r: &SVector<f64, 4>, dt: f64) -> RotorSpeeds {
        if t < self.until { RotorSpeeds::zeros() } else { self.inner.update(t, x, r, dt) }
    }
    fn tracked(&self, x: &EulerState) -> SVector<f64, 4> {
        self.inner.tracked(x)
    }
    fn tracked_names(&self) -> [&'static str; 4] {
        self.inner.tracked_names()
    }
}

/// How a run started.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Start {
    /// From hover.
    Hover,
    /// Dropped: rotors stopped for `dropped.free_fall` seconds first.
    Dropped,
    /// From hover, every PID running at rest before the step (the other start rule).
    HoverRunning,
}

impl fmt::Display for Start {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(match self {
            Start::Hover => "hover",
            Start::Dropped => "dropped",
            Start::HoverRunning => "running",
        })
    }
}

/// One step on one model from one start.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PositionStepRun {
    /// The step as the data file gave it.
    pub step: PositionStepSpec,
    /// The model flown.
    pub model: ModelKind,
    /// How the run started.
    pub start: Start,
    /// The closed-loop run.
    pub run: ClosedLoopRun,
    /// The metrics of each stepped channel.
    pub metrics: Vec<ChannelMetrics>,
}

impl PositionStepRun {
    fn z(&self) -> Vec<f64> {
        self.run.log.channel("z").unwrap_or_default()
    }
    /// The lowest altitude of the run [m]: the dip.
    pub fn lowest_z(&self) -> f64 {
        self.z().iter().copied().fold(f64::INFINITY, f64::min)
    }
    /// The highest altitude of the run [m].
    pub fn highest_z(&self) -> f64 {
        self.z().iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Every step, model and start.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PositionStepStudy {
    /// The vehicle's name.
    pub vehicle: String,
    /// The data the study ran.
    pub problem: PositionStepProblem,
    /// Every step on each model from hover and dropped, each PID new at the step.
    pub runs: Vec<PositionStepRun>,
    /// Every step from hover on each model with the PIDs already running (empty when no PID
    /// differentiates the error: then the start rule changes nothing).
    pub running_start: Vec<PositionStepRun>,
    /// The attitude loop on paper with its derivative on the measured rate and on the error.
    pub inner_loops: Vec<InnerLoop>,
}

// ANCHOR: position_steps
/// Exercise 3.3: every step of `problem` on both models of `vehicle`, from hover and dropped, with
/// the cascaded position controller; the metrics of x and y where they are stepped. Then the
/// hover runs again with the controller already running before the step, and the inner loop on
/// paper.
pub fn position_steps(
    vehicle: &Vehicle,
    problem: &PositionStepProblem,
) -> Result<PositionStepStudy, SimulationError> {
    let mut runs = Vec::new();
    for step in &problem.step {
        for start in [Start::Hover, Start::Dropped] {
            for model in ModelKind::BOTH {
                runs.push(position_step(vehicle, problem, step, model, start)?);
            }
        }
    }
    let mut running_start = Vec::new();
    let pids = [&problem.position, &problem.attitude, &problem.altitude];
    if pids.iter().any(|p| p.derivative_of == DerivativeOf::Error) {
        for step in &problem.step {
            for model in ModelKind::BOTH {
                running_start.push(position_step(vehicle, problem, step, model, Start::HoverRunning)?);
            }
        }
    }
    let inner_loops = inner_loops(&problem.attitude);
    Ok(PositionStepStudy {
        vehicle: vehicle.name.clone(),
        problem: problem.clone(),
        runs,
        running_start,
        inner_loops,
    })
}
// ANCHOR_END: position_steps

/// One step on one model from one start, with the metrics of x and y where they are stepped.
fn position_step(
    vehicle: &Vehicle,
    problem: &PositionStepProblem,
    step: &PositionStepSpec,
    model: ModelKind,
    start: Start,
) -> Result<PositionStepRun, SimulationError> {
    let reference = SVector::<f64, 4>::new(step.x, step.y, 0.0, 0.0);
    let mut controller =
        PositionController::new(vehicle, problem.position.settings(), problem.attitude_settings());
    if start == Start::HoverRunning {
        controller = controller.running_at_rest();
    }
    let until = if start == Start::Dropped { problem.dropped.free_fall } else { 0.0 };
    let mut controller = Dropped { inner: controller, until };
    let run = fly(
        model,
        vehicle,
        &mut controller,
        &step_reference(reference),
        EulerState::zeros(),
        problem.flight.settings(),
    )?;
    let metrics = [("x", step.x), ("y", step.y)]
        .into_iter()
        .filter(|(_, r)| *r != 0.0)
        .map(|(channel, r)| ChannelMetrics {
            channel: channel.to_string(),
            reference: r,
            metrics: step_metrics(&run.log.times, &run.log.channel(channel).unwrap_or_default(), r).ok(),
        })
        .collect();
    Ok(PositionStepRun { step: step.clone(), model, start, run, metrics })
}

impl fmt::Display for PositionStepStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.problem;
        writeln!(f, "Position steps with the cascaded controller (report §3.3)")?;
        writeln!(f, "vehicle: {}", self.vehicle)?;
        writeln!(f, "x, y PIDs (m/s² per metre): {}", p.position)?;
        writeln!(f, "roll, pitch, yaw PIDs:       {}", p.attitude)?;
        writeln!(f, "altitude PID:                {}", p.altitude)?;
        writeln!(
            f,
            "controller every {} s, RK4 step {} s, {} s per run; 'dropped': rotors stopped for the first {} s",
            fixed(p.flight.control_period, 3),
            fixed(p.flight.integrator_step, 3),
            fixed(p.flight.horizon, 1),
            fixed(p.dropped.free_fall, 2)
        )?;
        writeln!(f)?;
        writeln!(f, "{METRICS_HEADER}")?;
        for r in &self.runs {
            for c in &r.metrics {
                write_metrics_row(f, &format!("{} ({})", r.step.name, r.start), r.model, c)?;
            }
        }
        writeln!(f)?;
        writeln!(f, "Altitude during each run [m] (the reference is 0):")?;
        writeln!(f, "step                     model        lowest z   highest z   z at the end")?;
        for r in &self.runs {
            let end = r.z().last().copied().unwrap_or(f64::NAN);
            writeln!(
                f,
                "{:<24} {:<9} {:>11} {:>11} {:>14}",
                format!("{} ({})", r.step.name, r.start),
                r.model,
                fixed(r.lowest_z(), 4),
                fixed(r.highest_z(), 4),
                fixed(end, 4)
            )?;
        }
        for r in &self.runs {
            write_outcome(f, &format!("{} ({})", r.step.name, r.start), r.model, &r.run)?;
        }
        writeln!(f)?;
        writeln!(
            f,
            "The start rule (conventions page): above, every PID is new at the step, so a derivative on the error"
        )?;
        writeln!(
            f,
            "has no previous error at its first update and never sees the step. 'hover, running': the same steps"
        )?;
        writeln!(
            f,
            "with every PID already running at rest before it (as in a continuous loop), which it then sees."
        )?;
        if self.running_start.is_empty() {
            writeln!(f, "(No PID of this file differentiates the error: the start rule changes nothing.)")?;
        } else {
            writeln!(f, "{METRICS_HEADER}")?;
            for r in &self.running_start {
                for c in &r.metrics {
                    write_metrics_row(f, &format!("{} ({})", r.step.name, r.start), r.model, c)?;
                }
            }
            for r in &self.running_start {
                write_outcome(f, &format!("{} ({})", r.step.name, r.start), r.model, &r.run)?;
            }
        }
        writeln!(f)?;
        write_inner_loops(f, &self.inner_loops)
    }
}
