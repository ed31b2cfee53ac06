//! Exercise 7.2's acceptance tests: functions that judge a flight log (hover within 10 cm of the
//! reference for 10 s; a 1 m step in x with under 30 cm of overshoot), run here on simulated
//! Crazyflie flights with the report's §7.2 gains through the Control chapter's cascade.
//! Input: `examples/data/acceptance.toml` and the report's airframe `examples/data/crazyflie-with-markers.toml`.

use std::fmt;
use std::path::Path;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::cascade::{ReportCascade, ReportGains};
use crate::control::flight::{ModelKind, fly, step_reference};
use crate::control::pid::PidGains;
use crate::control::spec::{LoopSpec, PidSpec};
use crate::control::{StepMetrics, step_metrics};
use crate::data::{DataError, DataFile, require_finite};
use crate::fixed::{echo, fixed};
use crate::model::{EulerState, Vehicle};
use crate::sim::{ClosedLoopRun, Outcome, SimulationError};

/// `[hover]`: the first test.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HoverSpec {
    /// [m] above the start.
    pub height: f64,
    /// [m] every axis must stay within.
    pub radius: f64,
    /// [s] it must stay there.
    pub hold: f64,
}

/// `[step]`: the second test, from hover at the hover height.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StepSpec {
    /// [m] of the step in x.
    pub x: f64,
    /// [m] of overshoot allowed.
    pub max_overshoot: f64,
}

/// `examples/data/acceptance.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AcceptanceProblem {
    /// How each flight is run.
    #[serde(rename = "loop")]
    pub flight: LoopSpec,
    /// The report's position gains.
    pub gains: ReportGains,
    /// The inner attitude loop (the onboard controller, modelled).
    pub attitude: PidSpec,
    /// The hover test.
    pub hover: HoverSpec,
    /// The step test.
    pub step: StepSpec,
}

impl AcceptanceProblem {
    /// Reads and checks an acceptance file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let problem: Self = file.parse()?;
        problem.flight.check(&file)?;
        problem.attitude.check(&file, "attitude")?;
        for (name, values) in [("kp", problem.gains.kp), ("kd", problem.gains.kd), ("ki", problem.gains.ki)] {
            for v in values {
                let field = format!("gains.{name}");
                require_finite(&file, &field, v)?;
                if !(0.0..=1e3).contains(&v) {
                    return Err(file.error(&field, format!("expected gains from 0 to 1000, found {v}")));
                }
            }
        }
        let h = problem.hover;
        for (field, v, hi) in [
            ("hover.height", h.height, 100.0),
            ("hover.radius", h.radius, 10.0),
            ("hover.hold", h.hold, problem.flight.horizon),
        ] {
            require_finite(&file, field, v)?;
            if !(v > 0.0 && v <= hi) {
                return Err(
                    file.error(field, format!("expected a value above 0 and at most {hi}, found {v}"))
                );
            }
        }
        // Issue 30, class 3: a hover 1e-15 m up passed with the aircraft still on the floor.
        if h.height <= h.radius {
            return Err(file.error(
                "hover.height",
                format!(
                    "expected a hover height above the window's radius {} m, so that an aircraft that never \
                     leaves the floor cannot pass, found {} m",
                    crate::data::shown(h.radius),
                    crate::data::shown(h.height)
                ),
            ));
        }
        // Issue 30, class 3: with log_step = 10 s both tests passed ("rise time 0.00 s"): a judge
        // needs samples. A hundred in the hover's hold, and as many over the flight.
        let log_step = problem.flight.log_step;
        let coarsest = (h.hold / 100.0).min(problem.flight.horizon / 100.0);
        if log_step > coarsest * (1.0 + 1e-9) {
            return Err(file.error(
                "loop.log_step",
                format!(
                    "expected a log step of at most {} s (a hundredth of the hover's hold and of the horizon), \
                     found {} s: the judges read the logged samples, and a coarse log hides an overshoot",
                    crate::data::shown(coarsest),
                    crate::data::shown(log_step)
                ),
            ));
        }
        for (field, v) in [("step.x", problem.step.x), ("step.max_overshoot", problem.step.max_overshoot)] {
            require_finite(&file, field, v)?;
            if !(v > 0.0 && v <= 100.0) {
                return Err(
                    file.error(field, format!("expected a value above 0 and at most 100 m, found {v}"))
                );
            }
        }
        // A step no larger than the overshoot allowed cannot fail (x = 1e-9 m passed).
        if problem.step.x <= problem.step.max_overshoot {
            return Err(file.error(
                "step.x",
                format!(
                    "expected a step larger than the overshoot it may have ({} m), found {} m: a smaller one \
                     passes whatever the aircraft does",
                    crate::data::shown(problem.step.max_overshoot),
                    crate::data::shown(problem.step.x)
                ),
            ));
        }
        Ok(problem)
    }
}

/// The verdict on a hover: the first window of `hold` seconds with every axis within `radius`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoverVerdict {
    /// When the first such window starts [s]; `None`: there is none.
    pub entered: Option<f64>,
    /// Largest |error| on any axis inside that window [m] (over the whole log without one).
    pub worst_axis_error: f64,
    /// Largest Euclidean error in the window [m].
    pub worst_distance: f64,
    /// Share of the window's samples whose Euclidean error is above the radius.
    pub share_outside: f64,
    /// Whether the test passes.
    pub passed: bool,
}

// ANCHOR: judge_hover
/// Judges a hover: is there a stretch of `hold` seconds in which x, y and z all stay within
/// `radius` of `reference`? The numbers behind the verdict come with it.
///
/// **Task** `hover_window` (`scripts/task.sh start hover_window`). `times` [s] are the log's
/// sample times (increasing, at least one), `position` [m] its x, y and z columns (as long as
/// `times`), `reference` [m] where the aircraft should hover, `radius` [m] the band and `hold`
/// [s] how long it must stay inside. A sample is inside when its error on every axis,
/// |position[a][i] − reference[a]|, is at most `radius` (each axis on its own: a box, not a
/// sphere). The window is the first run of consecutive inside samples, from s to i, that covers
/// `hold`: times[i] − times[s] ≥ hold − 10⁻⁹ (the 10⁻⁹ forgives the rounding of sample times);
/// a sample outside ends a run, and the next inside sample starts a new one. Return a
/// [`HoverVerdict`]: `entered`, times[s] (`None` without a window); over the window's samples s
/// to i, both included (over the whole log without a window): `worst_axis_error`, the largest
/// error on any axis [m], `worst_distance`, the largest Euclidean distance |position − reference|
/// [m], and `share_outside`, the share (0 to 1) of those samples whose Euclidean distance is
/// above `radius`, which can be above 0 in a window that passes, since only the axes are judged;
/// `passed`, whether there is a window. Checked by `tests/tasks/hardware.rs` and the acceptance
/// answer's hover verdict.
pub fn judge_hover(
    times: &[f64],
    position: [&[f64]; 3],
    reference: [f64; 3],
    radius: f64,
    hold: f64,
) -> HoverVerdict {
    let error = |i: usize| [0, 1, 2].map(|a| position[a][i] - reference[a]);
    let axis_error = |i: usize| error(i).iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let mut run_start: Option<usize> = None;
    let mut window = None;
    for i in 0..times.len() {
        if axis_error(i) <= radius {
            let s = *run_start.get_or_insert(i);
            if times[i] - times[s] >= hold - 1e-9 {
                window = Some((s, i));
                break;
            }
        } else {
            run_start = None;
        }
    }
    let (lo, hi) = window.unwrap_or((0, times.len().saturating_sub(1)));
    let range = lo..=hi.min(times.len().saturating_sub(1));
    let distance = |i: usize| error(i).iter().map(|e| e * e).sum::<f64>().sqrt();
    let n = range.clone().count().max(1) as f64;
    HoverVerdict {
        entered: window.map(|(s, _)| times[s]),
        worst_axis_error: range.clone().map(axis_error).fold(0.0, f64::max),
        worst_distance: range.clone().map(distance).fold(0.0, f64::max),
        share_outside: range.filter(|&i| distance(i) > radius).count() as f64 / n,
        passed: window.is_some(),
    }
}
// ANCHOR_END: judge_hover

/// The verdict on a step: its overshoot past the target, against the allowance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepVerdict {
    /// [m] past the target in the step's direction (0 when it never passes it).
    pub overshoot: f64,
    /// When the response is furthest past the target [s].
    pub peak_time: f64,
    /// The step metrics of the Control chapter (rise, settling, final error).
    pub metrics: Option<StepMetrics>,
    /// Whether the test passes.
    pub passed: bool,
}

// ANCHOR: judge_step
/// Judges a step of `values` from their first sample to `target`: overshoot under `allowed` [m],
/// and it gets there: settled in the Control chapter's 2 % band before the log ends. A response
/// that never moves, or still swings at the end, does not pass however small its overshoot.
///
/// **Task** `judge_step` (`scripts/task.sh start judge_step`). `times` [s] and `values` [m] are
/// the log of one axis, `target` [m] where the step goes, `allowed` [m] the overshoot the test
/// allows. Return a [`StepVerdict`]: `overshoot`, how far the response gets past the target in
/// the step's direction (from `values[0]` towards `target`; 0 when it never passes it), and
/// `peak_time`, when it is farthest past (or nearest below, if it never passes); `metrics`, the
/// Control chapter's [`step_metrics`] of the log (`None` when they cannot be had); `passed`,
/// true only when the overshoot is below `allowed` and the metrics have a settling time. Works
/// for steps down as well as up. Checked by `tests/tasks/hardware.rs` and the acceptance answer.
pub fn judge_step(times: &[f64], values: &[f64], target: f64, allowed: f64) -> StepVerdict {
    let direction = (target - values.first().copied().unwrap_or(target)).signum();
    let (peak_index, past) = values
        .iter()
        .map(|v| direction * (v - target))
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |best, (i, d)| if d > best.1 { (i, d) } else { best });
    let overshoot = past.max(0.0);
    let metrics = step_metrics(times, values, target).ok();
    let settled = metrics.as_ref().is_some_and(|m| m.settling_time.is_some());
    StepVerdict {
        overshoot,
        peak_time: times.get(peak_index).copied().unwrap_or(0.0),
        metrics,
        passed: overshoot < allowed && settled,
    }
}
// ANCHOR_END: judge_step

/// Both tests on the simulated Crazyflie.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AcceptanceStudy {
    /// The vehicle's name and mass.
    pub vehicle: String,
    /// [kg].
    pub mass: f64,
    /// The data.
    pub problem: AcceptanceProblem,
    /// The position PIDs as our cascade runs them: accelerations [m/s²] per m, per (m/s), per (m s).
    pub x_gains: PidGains,
    /// y.
    pub y_gains: PidGains,
    /// z.
    pub z_gains: PidGains,
    /// The hover flight (from rest on the ground).
    pub hover_run: ClosedLoopRun,
    /// Its verdict.
    pub hover: HoverVerdict,
    /// The step flight (from hover at the hover height).
    pub step_run: ClosedLoopRun,
    /// Its verdict.
    pub step: StepVerdict,
}

// ANCHOR: acceptance_tests
/// Exercise 7.2's two tests, flown on the nonlinear model of `vehicle` with the report's gains
/// ([`ReportCascade`]).
pub fn acceptance_tests(
    vehicle: &Vehicle,
    problem: &AcceptanceProblem,
) -> Result<AcceptanceStudy, SimulationError> {
    let cascade = ReportCascade::new(vehicle, &problem.gains, &problem.attitude);
    let m = vehicle.mass;
    let (x_gains, y_gains, z_gains) = (cascade.x, cascade.y, cascade.z);
    let h = problem.hover.height;
    let fly_to = |x0: EulerState, target: SVector<f64, 4>| {
        let mut c = cascade.controller(vehicle);
        fly(ModelKind::Nonlinear, vehicle, &mut c, &step_reference(target), x0, problem.flight.settings())
    };
    let hover_run = fly_to(EulerState::zeros(), SVector::<f64, 4>::new(0.0, 0.0, h, 0.0))?;
    let mut at_height = EulerState::zeros();
    at_height[2] = h;
    let step_run = fly_to(at_height, SVector::<f64, 4>::new(problem.step.x, 0.0, h, 0.0))?;
    let channel = |run: &ClosedLoopRun, c: &str| run.log.channel(c).unwrap_or_default();
    let (hx, hy, hz) = (channel(&hover_run, "x"), channel(&hover_run, "y"), channel(&hover_run, "z"));
    let hover = judge_hover(
        &hover_run.log.times,
        [&hx, &hy, &hz],
        [0.0, 0.0, h],
        problem.hover.radius,
        problem.hover.hold,
    );
    let mut step =
        judge_step(&step_run.log.times, &channel(&step_run, "x"), problem.step.x, problem.step.max_overshoot);
    // A flight that stopped early (left its bounds, gimbal lock, a diverging state) passes nothing,
    // whatever its log looked like until then.
    let mut hover = hover;
    hover.passed &= hover_run.completed();
    // The step is "from hover": flown from an exact hover state, it says nothing of an aircraft
    // that cannot hold one (issue 30: it passed beside a failed hover).
    step.passed &= step_run.completed() && hover.passed;
    Ok(AcceptanceStudy {
        vehicle: vehicle.name.clone(),
        mass: m,
        problem: problem.clone(),
        x_gains,
        y_gains,
        z_gains,
        hover_run,
        hover,
        step_run,
        step,
    })
}
// ANCHOR_END: acceptance_tests

fn verdict(passed: bool) -> &'static str {
    if passed { "PASS" } else { "FAIL" }
}

impl fmt::Display for AcceptanceStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.problem;
        writeln!(f, "Acceptance tests on the simulated {} (report §7.2)", self.vehicle)?;
        writeln!(
            f,
            "report gains (12a)-(12c): K_p = diag({}, {}, {}), K_d = diag({}, {}, {}), K_i = diag({}, {}, {})",
            fixed(p.gains.kp[0], 3),
            fixed(p.gains.kp[1], 3),
            fixed(p.gains.kp[2], 3),
            fixed(p.gains.kd[0], 3),
            fixed(p.gains.kd[1], 3),
            fixed(p.gains.kd[2], 3),
            fixed(p.gains.ki[0], 3),
            fixed(p.gains.ki[1], 3),
            fixed(p.gains.ki[2], 3)
        )?;
        writeln!(
            f,
            "as our cascade runs them (accelerations; x, y times g, z over m = {} kg):",
            fixed(self.mass, 4)
        )?;
        for (name, gains) in [("x", self.x_gains), ("y", self.y_gains), ("z", self.z_gains)] {
            writeln!(
                f,
                "  {name}: K_p = {}, K_i = {}, K_d = {}",
                fixed(gains.kp, 4),
                fixed(gains.ki, 4),
                fixed(gains.kd, 4)
            )?;
        }
        writeln!(
            f,
            "inner attitude loop: {}; controller every {} s, {} s per flight",
            p.attitude,
            fixed(p.flight.control_period, 3),
            fixed(p.flight.horizon, 1)
        )?;
        writeln!(f)?;
        let h = &self.hover;
        writeln!(
            f,
            "hover {} m above the start, every axis within {} m for {} s: {}",
            echo(p.hover.height, 2),
            echo(p.hover.radius, 2),
            echo(p.hover.hold, 1),
            verdict(h.passed)
        )?;
        if let Outcome::Stopped { t, reason } = &self.hover_run.outcome {
            writeln!(f, "  the flight stopped at t = {} s: {reason}", fixed(*t, 2))?;
        }
        match h.entered {
            Some(t) => writeln!(
                f,
                "  inside from t = {} s; in the window: largest axis error {} m, largest distance {} m, {} % of samples farther than {} m",
                fixed(t, 2),
                fixed(h.worst_axis_error, 4),
                fixed(h.worst_distance, 4),
                fixed(100.0 * h.share_outside, 1),
                echo(p.hover.radius, 2)
            )?,
            None => writeln!(
                f,
                "  never inside long enough; largest axis error {} m",
                fixed(h.worst_axis_error, 4)
            )?,
        }
        let s = &self.step;
        writeln!(
            f,
            "step of {} m in x from hover, overshoot under {} m: {}",
            echo(p.step.x, 2),
            echo(p.step.max_overshoot, 2),
            verdict(s.passed)
        )?;
        if !h.passed {
            writeln!(
                f,
                "  flown from an exact hover, but a step from hover cannot pass while the hover test fails"
            )?;
        }
        if let Outcome::Stopped { t, reason } = &self.step_run.outcome {
            writeln!(f, "  the flight stopped at t = {} s: {reason}", fixed(*t, 2))?;
        }
        writeln!(f, "  overshoot {} m at t = {} s", fixed(s.overshoot, 4), fixed(s.peak_time, 2))?;
        if let Some(m) = &s.metrics {
            let opt = |v: Option<f64>| {
                v.map(|t| format!("{} s", fixed(t, 2))).unwrap_or_else(|| "not within the run".into())
            };
            writeln!(
                f,
                "  rise time {}, settling time (2 %) {}, final error {} m",
                opt(m.rise_time),
                opt(m.settling_time),
                fixed(m.steady_state_error, 4)
            )?;
        }
        let outcome = |r: &ClosedLoopRun| match &r.outcome {
            Outcome::Completed => "completed".to_string(),
            Outcome::Stopped { t, .. } => format!("stopped at t = {} s (why: above)", fixed(*t, 2)),
        };
        writeln!(f, "flights: hover {}, step {}", outcome(&self.hover_run), outcome(&self.step_run))
    }
}
