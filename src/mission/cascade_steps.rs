//! Exercises 6.2–6.3: the cascade's tuning steps and the saturation study, in open space on the
//! nonlinear model of the maze simulator's vehicle.
//!
//! - Inner loop first (§6.3): a tilt step with the attitude PD alone (the altitude held by the
//!   z PID), then the outer loop: steps of magnitude 5 in x, y and z through the whole cascade,
//!   with the Control chapter's step metrics.
//! - Saturation (§6.2): the largest step in x and in z that the cascade survives with and without
//!   the position loop's saturation, found by bisection. A step is survived when the run flies
//!   its whole horizon and ends settled within 2 % of the step.

use std::fmt;
use std::path::Path;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::cascade::CascadeSpec;
use super::flight::{fly_mission, hovering_at};
use crate::control::flight::{ModelKind, fly, step_reference};
use crate::control::metrics::{SETTLING_BAND, step_metrics};
use crate::control::metrics_table::{ChannelMetrics, METRICS_HEADER, write_metrics_row, write_outcome};
use crate::control::spec::{LoopSpec, resolvable_step};
use crate::control::{AttitudeController, HeadingRotation};
use crate::data::{DataError, DataFile, require_finite};
use crate::fixed::fixed;
use crate::model::Vehicle;
use crate::sim::{ClosedLoopRun, LoopSettings, SimulationError};

/// The saturation study's search.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SaturationSpec {
    /// The largest step tried [m]: a version that survives it is reported as surviving it.
    pub largest_step: f64,
    /// The smallest step tried [m].
    pub smallest_step: f64,
    /// Bisection steps between them (each halves the bracket in log scale).
    pub bisections: u32,
    /// [s] of each trial run.
    pub horizon: f64,
}

/// `examples/data/cascade_steps.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CascadeStepProblem {
    /// Horizon, control period, integrator and log steps of the tuning steps (data file key `loop`).
    #[serde(rename = "loop")]
    pub flight: LoopSpec,
    /// The inner loop's tilt step [°] (roll).
    pub tilt_step_deg: f64,
    /// The outer loop's step in each of x, y, z [m] (§6.3: "a step response of magnitude 5").
    pub position_step: f64,
    /// The saturation study.
    pub saturation: SaturationSpec,
    /// The heading check: the heading held [°] ...
    pub heading_deg: f64,
    /// ... while x steps by this [m], with the transposed rotation and without.
    pub heading_step: f64,
}

impl CascadeStepProblem {
    /// Reads and checks a steps file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let p: Self = file.parse()?;
        p.flight.check(&file)?;
        let within = |field: &str, v: f64, lo: f64, hi: f64, unit: &str| -> Result<(), DataError> {
            require_finite(&file, field, v)?;
            if v > lo && v <= hi {
                Ok(())
            } else {
                Err(file
                    .error(field, format!("expected a value above {lo} and at most {hi} {unit}, found {v}")))
            }
        };
        within("tilt_step_deg", p.tilt_step_deg, 0.0, 45.0, "°")?;
        resolvable_step(&file, "tilt_step_deg", p.tilt_step_deg, "°")?;
        within("heading_step", p.heading_step, 0.0, 100.0, "m")?;
        resolvable_step(&file, "heading_step", p.heading_step, "m")?;
        require_finite(&file, "heading_deg", p.heading_deg)?;
        if p.heading_deg.abs() > 180.0 {
            return Err(file
                .error("heading_deg", format!("expected a heading within ±180°, found {}", p.heading_deg)));
        }
        within("position_step", p.position_step, 0.0, 100.0, "m")?;
        resolvable_step(&file, "position_step", p.position_step, "m")?;
        let s = &p.saturation;
        within("saturation.largest_step", s.largest_step, 0.0, 1000.0, "m")?;
        within("saturation.smallest_step", s.smallest_step, 0.0, s.largest_step, "m")?;
        resolvable_step(&file, "saturation.smallest_step", s.smallest_step, "m")?;
        within("saturation.horizon", s.horizon, p.flight.control_period, 600.0, "s")?;
        p.flight.check_with_runner(&file, "saturation.horizon", s.horizon)?;
        crate::data::count(&file, "saturation.bisections", s.bisections, 1..=30, "bisection steps")?;
        Ok(p)
    }
}

/// One tuning step and its metrics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuningStep {
    /// What was stepped ("roll 10° (attitude PD alone)", "x by 5 m").
    pub name: String,
    /// The run.
    pub run: ClosedLoopRun,
    /// The stepped channel's metrics.
    pub metrics: ChannelMetrics,
}

/// One version's largest survived step along one axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurvivedStep {
    /// "x" or "z".
    pub axis: String,
    /// With the position loop's saturation?
    pub saturated: bool,
    /// The largest step survived [m] (`None`: not even the smallest).
    pub survived: Option<f64>,
    /// The smallest step that failed [m] (`None`: survived the largest tried).
    pub failed: Option<f64>,
    /// How the smallest failing step's run ended.
    pub failure: Option<String>,
}

/// The tuning steps and the saturation study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CascadeStepStudy {
    /// The vehicle's name.
    pub vehicle: String,
    /// The gains.
    pub cascade: CascadeSpec,
    /// The data the study ran.
    pub problem: CascadeStepProblem,
    /// Inner loop first, then x, y, z.
    pub steps: Vec<TuningStep>,
    /// x and z, with and without saturation.
    pub saturation: Vec<SurvivedStep>,
    /// The heading check: the x step at the held heading, transposed rotation first.
    pub heading: Vec<(HeadingRotation, ClosedLoopRun)>,
    /// The smallest x step the unsaturated cascade fails, flown by both versions (the figure's
    /// comparison); empty when it fails none.
    pub comparison: Vec<TuningStep>,
}

const START: [f64; 3] = [0.0, 0.0, 1.0];

fn position_step(
    vehicle: &Vehicle,
    cascade: &CascadeSpec,
    axis: usize,
    size: f64,
    settings: LoopSettings,
) -> Result<ClosedLoopRun, SimulationError> {
    heading_step(vehicle, cascade, HeadingRotation::Transposed, 0.0, axis, size, settings)
}

/// A step from hover at heading ψ (held), with the demand rotated by `rotation`.
fn heading_step(
    vehicle: &Vehicle,
    cascade: &CascadeSpec,
    rotation: HeadingRotation,
    psi: f64,
    axis: usize,
    size: f64,
    settings: LoopSettings,
) -> Result<ClosedLoopRun, SimulationError> {
    let mut target = SVector::<f64, 4>::new(START[0], START[1], START[2], psi);
    target[axis] += size;
    let mut controller = cascade.controller(vehicle);
    controller.heading = rotation;
    let mut x0 = hovering_at(START);
    x0[8] = psi;
    Ok(fly_mission(vehicle, &mut controller, None, &step_reference(target), x0, settings, &mut [])?.run)
}

/// Why a step was not survived, or `None` when it was.
///
/// **Task** `step_survived` (`scripts/task.sh start step_survived`). Judge one position step
/// of the cascade: `run` is the flight (its `outcome`, and its `log`, whose rows are the logged
/// states, position x, y, z [m] first), `axis` the stepped axis (0, 1, 2 for x, y, z), `target`
/// the position asked on it [m] and `size` the step's size [m]. A run that stopped
/// (`Outcome::Stopped { t, reason }`: a wall, the ground, a limit) failed: return
/// `Some(format!("stopped at t = {} s: {reason}", fixed(t, 2)))`. A run that finished failed when
/// its last logged position on the axis is farther from the target than [`SETTLING_BAND`] times
/// the step's size: return `Some(format!("not settled: {} m at the end, {} m asked",
/// fixed(end, 3), fixed(target, 3)))`. Else the step was survived: `None`. No errors. The
/// search for the largest step survived bisects on it, so your verdict decides the steps and
/// the failures §6.2–6.3 prints. Checked by `tests/tasks/simulation.rs` and the pinned answer of
/// §6.2–6.3.
pub fn failure(run: &ClosedLoopRun, axis: usize, target: f64, size: f64) -> Option<String> {
    if let crate::sim::Outcome::Stopped { t, reason } = &run.outcome {
        return Some(format!("stopped at t = {} s: {reason}", fixed(*t, 2)));
    }
    let end = run.log.row(run.log.len() - 1)[axis];
    ((end - target).abs() > SETTLING_BAND * size)
        .then(|| format!("not settled: {} m at the end, {} m asked", fixed(end, 3), fixed(target, 3)))
}

fn largest_survived(
    vehicle: &Vehicle,
    cascade: &CascadeSpec,
    axis: usize,
    p: &CascadeStepProblem,
) -> Result<SurvivedStep, SimulationError> {
    let s = p.saturation;
    let settings = LoopSettings { horizon: s.horizon, ..p.flight.settings() };
    let trial = |size: f64| -> Result<Option<String>, SimulationError> {
        let run = position_step(vehicle, cascade, axis, size, settings)?;
        Ok(failure(&run, axis, START[axis] + size, size))
    };
    let name = ["x", "y", "z"][axis].to_string();
    let result = |survived, failed, failure| SurvivedStep {
        axis: name.clone(),
        saturated: cascade.saturated(),
        survived,
        failed,
        failure,
    };
    let (survived, failed, failure) = bisect_steps(s.smallest_step, s.largest_step, s.bisections, trial)?;
    Ok(result(survived, failed, failure))
}

/// The largest step survived, bracketed by bisection in log scale.
///
/// **Task** `step_bisection` (`scripts/task.sh start step_bisection`). `trial(size)` flies one
/// step of `size` [m] and returns its verdict: `Ok(None)` survived, `Ok(Some(why))` failed
/// (why: how its run ended), `Err` the simulator could not fly it (return that error at once,
/// with `?`). Sizes run from `smallest` to `largest` [m] (0 < smallest ≤ largest). Return
/// `(survived, failed, failure)`: fly `largest` first, and if it survives return
/// `(Some(largest), None, None)`; then `smallest`, and if it fails return `(None,
/// Some(smallest), its why)`. Else the answer lies between: keep lo (survived) = smallest and
/// hi (failed) = largest, and `bisections` times fly the middle in log scale, mid = √(lo · hi)
/// (the sizes may span decades: the arithmetic middle would spend every trial near the top),
/// setting lo = mid when it survives and hi = mid when it fails. Return `(Some(lo), Some(hi),
/// the why of the flight that failed at hi)`. A flight takes seconds: fly each size once, and no
/// more than 2 + `bisections` flights. Checked by `tests/tasks/simulation.rs` and the "largest
/// survived" and "smallest failed" columns of the answer's saturation study (§6.2).
pub fn bisect_steps<E>(
    smallest: f64,
    largest: f64,
    bisections: u32,
    mut trial: impl FnMut(f64) -> Result<Option<String>, E>,
) -> Result<(Option<f64>, Option<f64>, Option<String>), E> {
    let mut failure = trial(largest)?;
    if failure.is_none() {
        return Ok((Some(largest), None, None));
    }
    if let Some(why) = trial(smallest)? {
        return Ok((None, Some(smallest), Some(why)));
    }
    let (mut lo, mut hi) = (smallest, largest);
    for _ in 0..bisections {
        let mid = (lo * hi).sqrt();
        match trial(mid)? {
            None => lo = mid,
            Some(why) => {
                hi = mid;
                failure = Some(why);
            }
        }
    }
    Ok((Some(lo), Some(hi), failure))
}

// ANCHOR: cascade_steps
/// Exercises 6.2–6.3: the tilt step of the inner loop, the steps of the whole cascade in x, y
/// and z, and the largest x and z steps survived with and without saturation.
pub fn cascade_steps(
    vehicle: &Vehicle,
    cascade: &CascadeSpec,
    problem: &CascadeStepProblem,
) -> Result<CascadeStepStudy, SimulationError> {
    let settings = problem.flight.settings();
    let mut steps = Vec::new();
    let tilt = problem.tilt_step_deg.to_radians();
    let mut inner = AttitudeController::new(vehicle, cascade.attitude_settings());
    let reference = SVector::<f64, 4>::new(tilt, 0.0, 0.0, START[2]);
    let run = fly(
        ModelKind::Nonlinear,
        vehicle,
        &mut inner,
        &step_reference(reference),
        hovering_at(START),
        settings,
    )?;
    let metrics = ChannelMetrics {
        channel: "φ".into(),
        reference: tilt,
        metrics: step_metrics(&run.log.times, &run.log.channel("φ").unwrap_or_default(), tilt).ok(),
    };
    steps.push(TuningStep {
        name: format!("roll {}° (inner loop)", fixed(problem.tilt_step_deg, 0)),
        run,
        metrics,
    });
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        let size = problem.position_step;
        let run = position_step(vehicle, cascade, axis, size, settings)?;
        let values: Vec<f64> =
            run.log.channel(name).unwrap_or_default().iter().map(|v| v - START[axis]).collect();
        let metrics = ChannelMetrics {
            channel: name.to_string(),
            reference: size,
            metrics: step_metrics(&run.log.times, &values, size).ok(),
        };
        steps.push(TuningStep { name: format!("{name} by {} m", fixed(size, 0)), run, metrics });
    }
    let mut saturation = Vec::new();
    for axis in [0, 2] {
        for version in [cascade.clone(), cascade.without_saturation()] {
            saturation.push(largest_survived(vehicle, &version, axis, problem)?);
        }
    }
    let mut comparison = Vec::new();
    if let Some(size) = saturation.iter().find(|s| s.axis == "x" && !s.saturated).and_then(|s| s.failed) {
        let settings = LoopSettings { horizon: problem.flight.horizon, ..settings };
        for version in [cascade.clone(), cascade.without_saturation()] {
            let run = position_step(vehicle, &version, 0, size, settings)?;
            let values: Vec<f64> = run.log.channel("x").unwrap_or_default();
            let metrics = ChannelMetrics {
                channel: "x".into(),
                reference: size,
                metrics: step_metrics(&run.log.times, &values, size).ok(),
            };
            let name = format!(
                "x by {} m, {}",
                fixed(size, 3),
                if version.saturated() { "saturated" } else { "not saturated" }
            );
            comparison.push(TuningStep { name, run, metrics });
        }
    }
    let psi = problem.heading_deg.to_radians();
    let mut heading = Vec::new();
    for rotation in [HeadingRotation::Transposed, HeadingRotation::AsGiven] {
        heading.push((
            rotation,
            heading_step(vehicle, cascade, rotation, psi, 0, problem.heading_step, settings)?,
        ));
    }
    Ok(CascadeStepStudy {
        vehicle: vehicle.name.clone(),
        cascade: cascade.clone(),
        problem: problem.clone(),
        steps,
        saturation,
        heading,
        comparison,
    })
}
// ANCHOR_END: cascade_steps

impl fmt::Display for CascadeStepStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.problem;
        writeln!(
            f,
            "The cascade of report §6.2–6.3, tuned: steps from hover at (0, 0, 1) m, nonlinear model"
        )?;
        writeln!(f, "vehicle: {}", self.vehicle)?;
        write!(f, "{}", self.cascade)?;
        writeln!(
            f,
            "controller every {} s, RK4 step {} s, {} s per step",
            fixed(p.flight.control_period, 3),
            fixed(p.flight.integrator_step, 3),
            fixed(p.flight.horizon, 1)
        )?;
        writeln!(f)?;
        writeln!(f, "{METRICS_HEADER}")?;
        for s in &self.steps {
            write_metrics_row(f, &s.name, ModelKind::Nonlinear, &s.metrics)?;
        }
        for s in &self.steps {
            write_outcome(f, &s.name, ModelKind::Nonlinear, &s.run)?;
        }
        writeln!(f)?;
        let sp = &p.saturation;
        writeln!(
            f,
            "Saturation (§6.2): the largest step survived, from {} m to {} m by {} bisections in log scale;",
            fixed(sp.smallest_step, 2),
            fixed(sp.largest_step, 1),
            sp.bisections
        )?;
        writeln!(f, "survived = flies the whole {} s and ends within 2 % of the step", fixed(sp.horizon, 1))?;
        writeln!(
            f,
            "axis  position loop       largest survived [m]  smallest failed [m]  how the failed one ended"
        )?;
        for s in &self.saturation {
            let version = if s.saturated { "saturated" } else { "not saturated" };
            let survived = s.survived.map_or("none".to_string(), |v| fixed(v, 3).to_string());
            let failed = s.failed.map_or("none tried".to_string(), |v| fixed(v, 3).to_string());
            writeln!(
                f,
                "{:<5} {version:<19} {survived:>20} {failed:>20}  {}",
                s.axis,
                s.failure.as_deref().unwrap_or("-")
            )?;
        }
        writeln!(f)?;
        writeln!(
            f,
            "The transposed rotation (§6.2): x steps by {} m while the heading is held at ψ = {}°",
            fixed(p.heading_step, 2),
            fixed(p.heading_deg, 1)
        )?;
        writeln!(f, "demand rotated by          x at the end [m]  y at the end [m]  largest |y| [m]  run")?;
        for (rotation, run) in &self.heading {
            let label = match rotation {
                HeadingRotation::Transposed => "R_z(ψ)ᵀ (world → heading)",
                HeadingRotation::AsGiven => "R_z(ψ) (as given)",
            };
            let last = run.log.row(run.log.len() - 1);
            let y = run.log.channel("y").unwrap_or_default();
            let largest = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let outcome = match &run.outcome {
                crate::sim::Outcome::Completed => "completed".to_string(),
                crate::sim::Outcome::Stopped { t, reason } => {
                    format!("stopped at t = {} s: {reason}", fixed(*t, 2))
                }
            };
            writeln!(
                f,
                "{label:<26} {:>16} {:>17} {:>16}  {outcome}",
                fixed(last[0], 3),
                fixed(last[1], 3),
                fixed(largest, 3)
            )?;
        }
        Ok(())
    }
}
