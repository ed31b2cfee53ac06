//! Exercises 3.1 and 3.2: steps of roll, pitch, yaw (10°) and altitude (1 m) from hover, with
//! the attitude + altitude controller, on the linear model (§3.1) and the nonlinear one (§3.2).
//! Runs, gains and loop settings come from `examples/data/attitude_step.toml`.

use std::fmt;
use std::path::Path;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::attitude::{AttitudeController, AttitudeSettings};
use super::flight::{ModelKind, fly, step_reference};
use super::metrics::{StepMetrics, step_metrics};
use super::metrics_table::{ChannelMetrics, METRICS_HEADER, scale_of, write_metrics_row, write_outcome};
use super::poles::{ContinuousLoop, POLE_RESOLUTION, Poles, closed_loop_poles};
use super::slow_tail::{SlowTail, TailPrediction, write_slow_tails};
use super::spec::{LoopSpec, PidSpec, attitude_settings, resolvable_step};
use crate::data::{DataError, DataFile, check_names, require_finite};
use crate::fixed::{bound, fixed};
use crate::model::{EulerState, Vehicle};
use crate::sim::{ClosedLoopRun, Eigenvalue, SimulationError};

/// One step as the data file gives it: the references, angles in degrees; missing ones are 0.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AttitudeStepSpec {
    /// The step's name, as the tables and figures show it.
    pub name: String,
    /// φ* [°].
    #[serde(default)]
    pub roll: f64,
    /// θ* [°].
    #[serde(default)]
    pub pitch: f64,
    /// ψ* [°].
    #[serde(default)]
    pub yaw: f64,
    /// z* [m].
    #[serde(default)]
    pub z: f64,
}

impl AttitudeStepSpec {
    /// (φ*, θ*, ψ*, z*) in rad and m.
    pub fn reference(&self) -> SVector<f64, 4> {
        SVector::<f64, 4>::new(self.roll.to_radians(), self.pitch.to_radians(), self.yaw.to_radians(), self.z)
    }
}

/// `examples/data/attitude_step.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AttitudeStepProblem {
    /// Horizon, control period, integrator step and log step (data file key `loop`).
    #[serde(rename = "loop")]
    pub flight: LoopSpec,
    /// Roll, pitch and yaw share these gains (the report's one PID block for the angles).
    pub attitude: PidSpec,
    /// The altitude PID.
    pub altitude: PidSpec,
    /// The steps, one per `[[step]]` table.
    pub step: Vec<AttitudeStepSpec>,
}

/// The largest reference a step may ask for: 45° of tilt or heading, 100 m of altitude.
const MAX_ANGLE_STEP: f64 = 45.0;
const MAX_ALTITUDE_STEP: f64 = 100.0;

impl AttitudeStepProblem {
    /// The bundled `examples/data/attitude_step.toml`, read and checked.
    pub fn bundled() -> Result<Self, DataError> {
        Self::load(crate::data::bundled_data("attitude_step.toml"))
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
        self.attitude.check(file, "attitude")?;
        self.altitude.check(file, "altitude")?;
        if self.step.is_empty() {
            return Err(file.error("step", "expected at least one [[step]]"));
        }
        check_names(file, "step", self.step.iter().map(|s| s.name.as_str()))?;
        for (i, s) in self.step.iter().enumerate() {
            for (name, value, limit) in [
                ("roll", s.roll, MAX_ANGLE_STEP),
                ("pitch", s.pitch, MAX_ANGLE_STEP),
                ("yaw", s.yaw, MAX_ANGLE_STEP),
                ("z", s.z, MAX_ALTITUDE_STEP),
            ] {
                let field = format!("step[{i}].{name}");
                require_finite(file, &field, value)?;
                if value.abs() > limit {
                    return Err(
                        file.error(&field, format!("expected a reference within ±{limit}, found {value}"))
                    );
                }
                resolvable_step(file, &field, value, if name == "z" { "m" } else { "°" })?;
            }
            if s.reference() == SVector::<f64, 4>::zeros() {
                return Err(file.error(
                    &format!("step[{i}]"),
                    "expected a step: at least one of roll, pitch, yaw, z not 0",
                ));
            }
        }
        Ok(())
    }

    /// The four loops' settings: the attitude PID for roll, pitch and yaw, and the altitude PID.
    pub fn settings(&self) -> AttitudeSettings {
        attitude_settings(&self.attitude, &self.altitude)
    }
}

/// The channels of the attitude reference, their log names and how a table shows them.
const CHANNELS: [(&str, &str, f64); 4] = [
    ("roll φ", "φ", 180.0 / std::f64::consts::PI),
    ("pitch θ", "θ", 180.0 / std::f64::consts::PI),
    ("yaw ψ", "ψ", 180.0 / std::f64::consts::PI),
    ("altitude z", "z", 1.0),
];

/// One step on one model. Serialises without the run's log (its [`RunSummary`](crate::sim::RunSummary)):
/// the answer the tables show; [`AttitudeStepStudy::responses`] has the samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttitudeStepRun {
    /// The step as the data file gave it.
    pub step: AttitudeStepSpec,
    /// The model flown.
    pub model: ModelKind,
    /// The closed-loop run.
    #[serde(serialize_with = "crate::sim::summarised")]
    pub run: ClosedLoopRun,
    /// The metrics of each stepped channel.
    pub metrics: Vec<ChannelMetrics>,
    /// x, y, z at the end of the run [m].
    pub end_position: [f64; 3],
    /// The largest |φ|, |θ|, |ψ| over the run [rad].
    pub largest_angle: [f64; 3],
}

impl AttitudeStepRun {
    /// The last logged value of a channel.
    pub fn last(&self, channel: &str) -> f64 {
        self.run.log.channel(channel).and_then(|v| v.last().copied()).unwrap_or(f64::NAN)
    }

    /// The largest |value| of a channel over the run.
    pub fn largest(&self, channel: &str) -> f64 {
        self.run
            .log
            .channel(channel)
            .map(|v| v.iter().fold(0.0, |m, x| f64::max(m, x.abs())))
            .unwrap_or(f64::NAN)
    }
}

/// Every step on both models.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttitudeStepStudy {
    /// The vehicle's name.
    pub vehicle: String,
    /// The data the study ran.
    pub problem: AttitudeStepProblem,
    /// Every step on both models, linear first.
    pub runs: Vec<AttitudeStepRun>,
    /// The continuous closed loop's poles at hover, on each model.
    pub poles: Vec<Poles>,
    /// The angle loops' and the altitude loop's slow pole, on paper: why the steps creep.
    pub tails: Vec<SlowTail>,
    /// What those predict for each step's channel at the end of its run.
    pub tail_predictions: Vec<TailPrediction>,
}

/// One run's stepped channel as sampled, with the metrics computed from it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampledResponse {
    /// The step's name.
    pub step: String,
    /// The model flown.
    pub model: ModelKind,
    /// Log channel ("φ", "θ", "ψ", "z").
    pub channel: String,
    /// The step's reference (rad for angles, m for z).
    pub reference: f64,
    /// Sample times [s].
    pub times: Vec<f64>,
    /// The channel's values at those times (rad or m).
    pub values: Vec<f64>,
    /// The step metrics of these samples; `None` when there are too few.
    pub metrics: Option<StepMetrics>,
}

impl AttitudeStepStudy {
    /// Every run's stepped channels, sampled: what an independent tool can measure again.
    pub fn responses(&self) -> Vec<SampledResponse> {
        self.runs
            .iter()
            .flat_map(|r| {
                r.metrics.iter().map(move |c| SampledResponse {
                    step: r.step.name.clone(),
                    model: r.model,
                    channel: c.channel.clone(),
                    reference: c.reference,
                    times: r.run.log.times.clone(),
                    values: r.run.log.channel(&c.channel).unwrap_or_default(),
                    metrics: c.metrics,
                })
            })
            .collect()
    }
}

/// The metrics of every channel a step asks to move.
pub fn stepped_metrics(run: &ClosedLoopRun, reference: &SVector<f64, 4>) -> Vec<ChannelMetrics> {
    CHANNELS
        .iter()
        .enumerate()
        .filter(|(i, _)| reference[*i] != 0.0)
        .map(|(i, (_, channel, _))| {
            let values = run.log.channel(channel).unwrap_or_default();
            ChannelMetrics {
                channel: channel.to_string(),
                reference: reference[i],
                metrics: step_metrics(&run.log.times, &values, reference[i]).ok(),
            }
        })
        .collect()
}

// ANCHOR: attitude_steps
/// Exercises 3.1 and 3.2: every step of `problem`, from hover, on the linear and the nonlinear
/// model of `vehicle`, with the attitude + altitude controller; the metrics of each stepped channel.
pub fn attitude_steps(
    vehicle: &Vehicle,
    problem: &AttitudeStepProblem,
) -> Result<AttitudeStepStudy, SimulationError> {
    let mut runs = Vec::new();
    for step in &problem.step {
        for model in ModelKind::BOTH {
            let reference = step.reference();
            let mut controller = AttitudeController::new(vehicle, problem.settings());
            let run = fly(
                model,
                vehicle,
                &mut controller,
                &step_reference(reference),
                EulerState::zeros(),
                problem.flight.settings(),
            )?;
            let metrics = stepped_metrics(&run, &reference);
            let mut r = AttitudeStepRun {
                step: step.clone(),
                model,
                run,
                metrics,
                end_position: [0.0; 3],
                largest_angle: [0.0; 3],
            };
            r.end_position = ["x", "y", "z"].map(|c| r.last(c));
            r.largest_angle = ["φ", "θ", "ψ"].map(|c| r.largest(c));
            runs.push(r);
        }
    }
    let poles = ModelKind::BOTH
        .map(|model| {
            closed_loop_poles(&ContinuousLoop {
                vehicle,
                model,
                attitude: problem.settings(),
                horizontal: None,
            })
        })
        .to_vec();
    let tails =
        SlowTail::of_controller(vehicle, &problem.attitude, &problem.altitude, problem.flight.horizon);
    let tail_predictions = tail_predictions(problem, &tails);
    Ok(AttitudeStepStudy {
        vehicle: vehicle.name.clone(),
        problem: problem.clone(),
        runs,
        poles,
        tails,
        tail_predictions,
    })
}
// ANCHOR_END: attitude_steps

/// Each stepped channel's r − y at the horizon, by its loop's tail (angles: `tails[0]`, z: `tails[1]`).
fn tail_predictions(problem: &AttitudeStepProblem, tails: &[SlowTail]) -> Vec<TailPrediction> {
    problem
        .step
        .iter()
        .flat_map(|step| {
            let reference = step.reference();
            CHANNELS.iter().enumerate().filter(move |(i, _)| reference[*i] != 0.0).map(
                move |(i, (_, channel, _))| TailPrediction {
                    step: step.name.clone(),
                    channel: channel.to_string(),
                    error: reference[i] * tails[usize::from(i == 3)].error_at_horizon,
                },
            )
        })
        .collect()
}

impl fmt::Display for AttitudeStepStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.problem;
        writeln!(f, "Attitude and altitude steps from hover (report §3.1 linear model, §3.2 nonlinear)")?;
        writeln!(f, "vehicle: {}", self.vehicle)?;
        writeln!(f, "roll, pitch, yaw PIDs: {}", p.attitude)?;
        writeln!(f, "altitude PID:          {}", p.altitude)?;
        writeln!(
            f,
            "controller every {} s (held in between), RK4 step {} s, logged every {} s, {} s per run",
            fixed(p.flight.control_period, 3),
            fixed(p.flight.integrator_step, 3),
            fixed(p.flight.log_step, 3),
            fixed(p.flight.horizon, 1)
        )?;
        writeln!(f)?;
        writeln!(f, "{METRICS_HEADER}")?;
        for r in &self.runs {
            for c in &r.metrics {
                write_metrics_row(f, &r.step.name, r.model, c)?;
            }
        }
        writeln!(f)?;
        writeln!(
            f,
            "What else moved: x, y, z at the end of each run [m], the largest |angle| [°] (for ψ where"
        )?;
        writeln!(f, "it was not stepped: in rad, as a power of ten above it)")?;
        writeln!(
            f,
            "step             model           x          y          z    max|φ|    max|θ|    max|ψ|"
        )?;
        let deg = CHANNELS[0].2;
        for r in &self.runs {
            let ([x, y, z], [roll, pitch, yaw]) = (r.end_position, r.largest_angle);
            writeln!(
                f,
                "{:<16} {:<9} {:>10} {:>10} {:>10} {:>9} {:>9} {:>9}",
                r.step.name,
                r.model,
                fixed(x, 3),
                fixed(y, 3),
                fixed(z, 4),
                fixed(roll * deg, 3),
                fixed(pitch * deg, 3),
                if r.step.yaw == 0.0 { bound(yaw) } else { fixed(yaw * deg, 3).to_string() },
            )?;
        }
        for r in &self.runs {
            write_outcome(f, &r.step.name, r.model, &r.run)?;
        }
        writeln!(f)?;
        write_poles(f, &self.poles)?;
        writeln!(f)?;
        write_slow_tails(f, &self.tails)?;
        writeln!(f, "step             channel   r - y at the end, as the tail predicts")?;
        for p in &self.tail_predictions {
            let (scale, unit) = scale_of(&p.channel);
            writeln!(f, "{:<16} {:<7} {:>15} {unit}", p.step, p.channel, fixed(p.error * scale, 4))?;
        }
        Ok(())
    }
}

/// The poles of each model's closed loop side by side, one per line; poles the finite
/// differences do not resolve to the table's last digit are said to be so, not printed.
pub fn write_poles(f: &mut fmt::Formatter<'_>, poles: &[Poles]) -> fmt::Result {
    writeln!(f, "Poles of the closed loop at hover (continuous time: no sampling), 1/s:")?;
    let unresolved: Vec<&Poles> = poles.iter().filter(|p| !(p.disagreement <= POLE_RESOLUTION)).collect();
    if !unresolved.is_empty() {
        for p in unresolved {
            if !p.disagreement.is_finite() {
                writeln!(
                    f,
                    "  {} model: not resolved at these gains. The eigenvalue iteration on the Jacobian did not \
                     converge, or did only at one difference step of three.",
                    p.model
                )?;
                continue;
            }
            let largest = p.poles.iter().map(|e| e.re.hypot(e.im)).fold(0.0, f64::max);
            writeln!(
                f,
                "  {} model: not resolved at these gains. The poles move by {} 1/s when the Jacobian's \
                 difference steps change tenfold, more than the {} 1/s the table's last digit needs; \
                 the largest |λ| is {} 1/s.",
                p.model,
                crate::data::shown(p.disagreement),
                crate::data::shown(POLE_RESOLUTION),
                crate::data::shown(largest)
            )?;
        }
        return Ok(());
    }
    let cell = |e: &Eigenvalue| {
        format!("{} {} {}i", fixed(e.re, 4), if e.im < 0.0 { "-" } else { "+" }, fixed(e.im.abs(), 4))
    };
    // 22 columns, or more where a pole needs them, so that two columns never run together.
    let width =
        poles.iter().flat_map(|p| p.poles.iter().map(|e| cell(e).chars().count() + 2)).fold(22, usize::max);
    let header: Vec<String> =
        poles.iter().map(|p| format!("{:>width$}", format!("{} model", p.model))).collect();
    writeln!(f, "{}", header.join(""))?;
    let rows = poles.iter().map(|p| p.poles.len()).max().unwrap_or(0);
    for i in 0..rows {
        let cells: Vec<String> = poles
            .iter()
            .map(|p| format!("{:>width$}", p.poles.get(i).map(cell).unwrap_or_default()))
            .collect();
        writeln!(f, "{}", cells.join(""))?;
    }
    Ok(())
}
