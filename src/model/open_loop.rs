//! The open-loop exercises (report §2.1.4, §2.2.3, §2.3): from rest at the origin, hold the
//! rotor speeds constant, integrate both forms and the linear model, compare.
//!
//! The runs come from `examples/data/open_loop.toml` (rotor speeds, horizon, sample step,
//! tolerances); the vehicle from `examples/data/vehicle.toml`.

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::compare::{Difference, difference};
use super::dynamics::{EulerModel, QuaternionModel, Sample, rest_euler};
use super::linear::LinearModel;
use super::simulate::{Run, hold, simulate};
use super::vehicle::Vehicle;
use crate::data::{DataError, DataFile, check_names, require_finite};
use crate::fixed::{bound, fixed, fixed_list};
use crate::sim::{Integrator, Outcome, SimulationError};

/// Dormand–Prince tolerances shared by every run.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (in the states' units).
    pub atol: f64,
}

/// One open-loop run as the data file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// The run's name, as the tables and figures show it.
    pub name: String,
    /// Ω1..Ω4 [rad/s], held constant.
    pub rotor_speeds: [f64; 4],
    /// [s]
    pub horizon: f64,
    /// [s] between samples (figures, comparisons).
    pub sample_step: f64,
    /// [s] the fixed step of the RK4 run.
    pub rk4_step: f64,
}

/// The small-input case: rotor speeds Ω0 + δΩ.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SmallInputSpec {
    /// δΩ1..δΩ4 [rad/s] added to the hover speed Ω0.
    pub delta_rotor_speeds: [f64; 4],
    /// [s]
    pub horizon: f64,
    /// [s] between samples.
    pub sample_step: f64,
}

/// `examples/data/open_loop.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OpenLoopSpec {
    /// The tolerances of every Dormand–Prince run.
    pub dopri5: Tolerances,
    /// The runs, one per `[[run]]` table.
    pub run: Vec<RunSpec>,
    /// The small-input case of §2.3.
    pub small_input: SmallInputSpec,
}

impl OpenLoopSpec {
    /// The bundled `examples/data/open_loop.toml`, read and checked.
    pub fn bundled() -> Result<Self, DataError> {
        Self::load(crate::data::bundled_data("open_loop.toml"))
    }

    /// Reads and checks a run file; every mistake is reported with its line.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let spec: OpenLoopSpec = file.parse()?;
        spec.check(&file)?;
        Ok(spec)
    }

    /// Reads and checks a run file for `vehicle`: as [`load`](Self::load), and the small
    /// input's rotor speeds Ω0 + δΩ (Ω0 the vehicle's hover speed) are at least 0, as every
    /// `[[run]]`'s must be.
    pub fn load_for(path: impl AsRef<Path>, vehicle: &Vehicle) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let spec: OpenLoopSpec = file.parse()?;
        spec.check(&file)?;
        let hover = vehicle.hover_speed();
        for (j, &d) in spec.small_input.delta_rotor_speeds.iter().enumerate() {
            if hover + d < 0.0 {
                return Err(file.error(
                    &format!("small_input.delta_rotor_speeds[{j}]"),
                    format!(
                        "expected a rotor speed Ω0 + δΩ of at least 0 rad/s; Ω0 = {} rad/s for {}, found δΩ = {d}",
                        fixed(hover, 3),
                        vehicle.name
                    ),
                ));
            }
        }
        Ok(spec)
    }

    fn check(&self, file: &DataFile) -> Result<(), DataError> {
        let positive = |field: &str, v: f64, what: &str| -> Result<(), DataError> {
            require_finite(file, field, v)?;
            if v > 0.0 {
                Ok(())
            } else {
                Err(file.error(field, format!("expected {what} greater than 0, found {v}")))
            }
        };
        positive("dopri5.rtol", self.dopri5.rtol, "a relative tolerance")?;
        positive("dopri5.atol", self.dopri5.atol, "an absolute tolerance")?;
        if self.run.is_empty() {
            return Err(file.error("run", "expected at least one [[run]]"));
        }
        check_names(file, "run", self.run.iter().map(|r| r.name.as_str()))?;
        for (i, r) in self.run.iter().enumerate() {
            for (j, &w) in r.rotor_speeds.iter().enumerate() {
                let field = format!("run[{i}].rotor_speeds[{j}]");
                require_finite(file, &field, w)?;
                if w < 0.0 {
                    return Err(
                        file.error(&field, format!("expected a rotor speed of at least 0 rad/s, found {w}"))
                    );
                }
            }
            positive(&format!("run[{i}].horizon"), r.horizon, "a horizon in s")?;
            positive(&format!("run[{i}].sample_step"), r.sample_step, "a sample step in s")?;
            if r.sample_step > r.horizon {
                return Err(file.error(
                    &format!("run[{i}].sample_step"),
                    format!(
                        "expected a sample step of at most the horizon {} s, found {}",
                        r.horizon, r.sample_step
                    ),
                ));
            }
            at_most_samples(file, &format!("run[{i}].sample_step"), r.horizon, r.sample_step)?;
            positive(&format!("run[{i}].rk4_step"), r.rk4_step, "an RK4 step in s")?;
            let per = (r.sample_step / r.rk4_step).round();
            if per < 1.0 || (per * r.rk4_step - r.sample_step).abs() > 1e-9 * r.sample_step {
                return Err(file.error(
                    &format!("run[{i}].rk4_step"),
                    format!(
                        "expected a step that divides the sample step {} s a whole number of times, found {}",
                        r.sample_step, r.rk4_step
                    ),
                ));
            }
            if r.horizon / r.rk4_step > 1e6 {
                return Err(file.error(
                    &format!("run[{i}].rk4_step"),
                    "expected at most 1e6 RK4 steps per run; make the step larger",
                ));
            }
        }
        let s = &self.small_input;
        for (j, &w) in s.delta_rotor_speeds.iter().enumerate() {
            require_finite(file, &format!("small_input.delta_rotor_speeds[{j}]"), w)?;
        }
        positive("small_input.horizon", s.horizon, "a horizon in s")?;
        positive("small_input.sample_step", s.sample_step, "a sample step in s")?;
        if s.sample_step > s.horizon {
            return Err(
                file.error("small_input.sample_step", "expected a sample step of at most the horizon")
            );
        }
        at_most_samples(file, "small_input.sample_step", s.horizon, s.sample_step)
    }

    /// The Dormand–Prince integrator with the file's tolerances.
    pub fn dopri5(&self) -> Integrator {
        Integrator::Dopri5 { rtol: self.dopri5.rtol, atol: self.dopri5.atol }
    }
}

/// The most samples one run of the file may log.
const MAX_SAMPLES: f64 = 100_000.0;

/// A run of `horizon` sampled every `sample_step` logs at most [`MAX_SAMPLES`] samples: every
/// sampled run of the file, `[[run]]` and `[small_input]` alike, is bounded where it is read.
fn at_most_samples(file: &DataFile, field: &str, horizon: f64, sample_step: f64) -> Result<(), DataError> {
    if horizon / sample_step > MAX_SAMPLES {
        return Err(file.error(
            field,
            format!("expected at most {MAX_SAMPLES} samples per run (horizon / sample_step), found {:.1e}; make the sample step larger", horizon / sample_step),
        ));
    }
    Ok(())
}

/// z(t) and ψ(t) from rest when the thrust stays vertical (τx = τy = 0):
/// z = v∞ (t − τ (1 − e^(−t/τ))) with τ = m / D_z and v∞ = (T/m − g) τ; ψ = ½ (τz / Izz) t².
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosedForm {
    /// z [m] at time t.
    pub z: f64,
    /// ż [m/s] at time t.
    pub vz: f64,
    /// ψ [rad] at time t.
    pub psi: f64,
    /// ψ̇ [rad/s] at time t.
    pub yaw_rate: f64,
    /// v∞ [m/s] (infinite without drag: then the last two are ±inf and not shown).
    pub terminal_velocity: f64,
    /// τ = m / D_z [s]
    pub time_constant: f64,
}

// ANCHOR: closed_form
/// The exact solution of the vertical, yawing motion at time t (None when the thrust tilts).
///
/// **Task** `vertical_closed_form` (`scripts/task.sh start vertical_closed_form`). A vehicle
/// `v` starts at rest, level, at the origin, and holds the rotor speeds `rotor_speeds` Ω [rad/s];
/// return its height z [m], climb rate ż [m/s], heading ψ [rad] and yaw rate ψ̇ [rad/s] at time
/// `t` [s], with v∞ [m/s] and τ [s] below. Read the thrust T and torque τ from
/// `v.thrust_and_torque`. When τx or τy is not exactly 0 the thrust tilts and there is no
/// closed form: return `None`. Otherwise z̈ = a0 − (D_z/m) ż with a0 = T/m − g (m = `v.mass`,
/// g = `v.gravity`, D_z = `v.linear_drag[2]`) and ψ̈ = τz/Izz (Izz = `v.inertia[2]`), constant.
/// Without drag (D_z = 0): z = a0 t²/2, ż = a0 t, τ = +∞ and v∞ = ±∞ with the sign of a0. With
/// drag: τ = m/D_z, v∞ = a0 τ, ż = v∞ (1 − e^(−t/τ)), z = v∞ τ (x − (1 − e^(−x))) with x = t/τ;
/// that difference cancels for small x, so there sum its series x²/2 − x³/6 + x⁴/24 − … (below
/// x = 0.1) and use `f64::exp_m1` above. No errors. The closed-form lines of the open-loop runs
/// are made with it. Checked by `tests/tasks/model.rs` and that pinned answer.
pub fn closed_form(v: &Vehicle, rotor_speeds: &[f64; 4], t: f64) -> Option<ClosedForm> {
    let (thrust, torque) = v.thrust_and_torque(rotor_speeds);
    if torque.x != 0.0 || torque.y != 0.0 {
        return None;
    }
    let a0 = thrust / v.mass - v.gravity;
    let yaw_acc = torque.z / v.inertia[2];
    let d = v.linear_drag[2];
    let (z, vz, tau, v_inf) = if d == 0.0 {
        (0.5 * a0 * t * t, a0 * t, f64::INFINITY, f64::INFINITY * a0.signum())
    } else {
        let tau = v.mass / d;
        let x = t / tau;
        // x − (1 − e^(−x)) without cancellation for small x: x²/2 − x³/6 + x⁴/24 − …
        let g = if x < 0.1 {
            let mut term = x * x / 2.0;
            let mut sum = 0.0;
            for n in 2..30 {
                sum += term;
                term *= -x / (n as f64 + 1.0);
            }
            sum
        } else {
            x + (-x).exp_m1()
        };
        (a0 * tau * tau * g, -a0 * tau * (-x).exp_m1(), tau, a0 * tau)
    };
    Some(ClosedForm {
        z,
        vz,
        psi: 0.5 * yaw_acc * t * t,
        yaw_rate: yaw_acc * t,
        terminal_velocity: v_inf,
        time_constant: tau,
    })
}
// ANCHOR_END: closed_form

/// Everything one open-loop run produced.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    /// The run as the data file gave it.
    pub spec: RunSpec,
    /// T [N] from the rotor speeds.
    pub thrust: f64,
    /// T over the weight m g.
    pub thrust_to_weight: f64,
    /// τ [N m], body frame, from the rotor speeds.
    pub torque: [f64; 3],
    /// The Euler form, Dormand–Prince.
    pub euler: Run,
    /// The quaternion form, Dormand–Prince.
    pub quaternion: Run,
    /// The quaternion form, fixed-step RK4.
    pub quaternion_rk4: Run,
    /// The linear model at hover, Dormand–Prince.
    pub linear: Run,
    /// The exact z and ψ where the thrust stays vertical, at the Euler run's last time; `None` otherwise.
    pub closed_form: Option<ClosedForm>,
    /// Euler form against quaternion form.
    pub euler_vs_quaternion: Difference,
    /// Quaternion form: Dormand–Prince against RK4.
    pub dopri5_vs_rk4: Difference,
}

/// The three report runs (and any others in the file), with the vehicle they flew.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OpenLoopStudy {
    /// The vehicle flown.
    pub vehicle: Vehicle,
    /// The Dormand–Prince tolerances used.
    pub tolerances: Tolerances,
    /// One result per run of the data file.
    pub runs: Vec<RunResult>,
}

// ANCHOR: study
impl OpenLoopStudy {
    /// Runs every open-loop case on each form; `Err` when a run's settings are invalid.
    pub fn run(vehicle: &Vehicle, spec: &OpenLoopSpec) -> Result<Self, SimulationError> {
        let mut runs = Vec::new();
        for r in &spec.run {
            let (euler_model, quaternion_model) = (EulerModel { vehicle }, QuaternionModel { vehicle });
            let input = hold(r.rotor_speeds);
            let x0q = QuaternionModel::state_from([0.0; 3], [0.0; 3]);
            let euler =
                simulate(&euler_model, &input, rest_euler(), r.horizon, r.sample_step, spec.dopri5())?;
            let quaternion =
                simulate(&quaternion_model, &input, x0q, r.horizon, r.sample_step, spec.dopri5())?;
            let quaternion_rk4 = simulate(
                &quaternion_model,
                &input,
                x0q,
                r.horizon,
                r.sample_step,
                Integrator::Rk4 { step: r.rk4_step },
            )?;
            let linear = simulate(
                &LinearModel::new(vehicle),
                &input,
                rest_euler(),
                r.horizon,
                r.sample_step,
                spec.dopri5(),
            )?;
            let (thrust, torque) = vehicle.thrust_and_torque(&r.rotor_speeds);
            runs.push(RunResult {
                spec: r.clone(),
                thrust,
                thrust_to_weight: thrust / (vehicle.mass * vehicle.gravity),
                torque: torque.into(),
                closed_form: closed_form(vehicle, &r.rotor_speeds, euler.last().t),
                euler_vs_quaternion: difference(&euler, &quaternion),
                dopri5_vs_rk4: difference(&quaternion, &quaternion_rk4),
                euler,
                quaternion,
                quaternion_rk4,
                linear,
            });
        }
        Ok(Self { vehicle: vehicle.clone(), tolerances: spec.dopri5, runs })
    }
}
// ANCHOR_END: study

fn outcome_text(run: &Run) -> String {
    match &run.outcome {
        Outcome::Completed => {
            format!("reached the horizon ({} steps, {} rejected)", run.accepted_steps, run.rejected_steps)
        }
        Outcome::Stopped { t, reason } => format!("STOPPED after t = {} s:\n    {reason}", fixed(*t, 9)),
    }
}

/// The sample rows a table shows: about five, evenly spread, always the last one.
pub fn table_rows(samples: &[Sample]) -> Vec<&Sample> {
    let n = samples.len();
    if n == 0 {
        return Vec::new();
    }
    let mut idx: Vec<usize> = (0..=4).map(|k| k * (n - 1) / 4).collect();
    idx.dedup();
    idx.into_iter().map(|i| &samples[i]).collect()
}

fn write_table(f: &mut fmt::Formatter<'_>, samples: &[Sample]) -> fmt::Result {
    writeln!(
        f,
        "  {:>11} {:>13} {:>13} {:>13} {:>9} {:>9} {:>11}",
        "t [s]", "x [m]", "y [m]", "z [m]", "φ [rad]", "θ [rad]", "ψ [rad]"
    )?;
    for s in table_rows(samples) {
        writeln!(
            f,
            "  {:>11} {:>13} {:>13} {:>13} {:>9} {:>9} {:>11}",
            fixed(s.t, 9),
            fixed(s.position[0], 9),
            fixed(s.position[1], 9),
            fixed(s.position[2], 9),
            fixed(s.euler[0], 6),
            fixed(s.euler[1], 6),
            fixed(s.euler[2], 6)
        )?;
    }
    Ok(())
}

impl fmt::Display for OpenLoopStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = &self.vehicle;
        writeln!(f, "Open-loop runs from rest at the origin (report §2.1.4, §2.2.3)")?;
        writeln!(
            f,
            "Vehicle: m = {} kg, k = {} N s², L = {} m, b = {} N m s²\nHover speed Ω0 = {} rad/s",
            fixed(v.mass, 3),
            fixed(v.thrust_coefficient, 3),
            fixed(v.arm_length, 3),
            fixed(v.drag_torque_coefficient, 3),
            fixed(v.hover_speed(), 6)
        )?;
        writeln!(f, "Dopri5 tolerances: rtol {:e}, atol {:e}", self.tolerances.rtol, self.tolerances.atol)?;
        for r in &self.runs {
            writeln!(f)?;
            writeln!(
                f,
                "Run \"{}\": Ω = {} rad/s for {} s",
                r.spec.name,
                fixed_list(&r.spec.rotor_speeds, 3),
                fixed(r.spec.horizon, 9)
            )?;
            writeln!(
                f,
                "  thrust T = {} N ({} × weight)\n  torque τ = [{}, {}, {}] N m",
                fixed(r.thrust, 3),
                fixed(r.thrust_to_weight, 3),
                fixed(r.torque[0], 3),
                fixed(r.torque[1], 3),
                fixed(r.torque[2], 3)
            )?;
            writeln!(f, "  Euler form, Dopri5: {}", outcome_text(&r.euler))?;
            write_table(f, &r.euler.samples)?;
            writeln!(f, "  Quaternion form, Dopri5: {}", outcome_text(&r.quaternion))?;
            write_table(f, &r.quaternion.samples)?;
            writeln!(f, "    max |‖q‖ − 1| over the samples: {}", bound(r.quaternion.max_constraint_error))?;
            if let Some(c) = &r.closed_form {
                let last = r.euler.last();
                writeln!(
                    f,
                    "  Closed form at t = {} s: z = {} m, ż = {} m/s,\n    ψ = {} rad, dψ/dt = {} rad/s",
                    fixed(last.t, 9),
                    fixed(c.z, 9),
                    fixed(c.vz, 6),
                    fixed(c.psi, 6),
                    fixed(c.yaw_rate, 3)
                )?;
                if c.time_constant.is_finite() {
                    writeln!(
                        f,
                        "    (drag time constant m/D = {} s, terminal speed {} m/s)",
                        fixed(c.time_constant, 3),
                        fixed(c.terminal_velocity, 3)
                    )?;
                }
                let scale_z = c.z.abs().max(1e-300);
                writeln!(
                    f,
                    "    Euler form vs closed form: |Δz|/|z| {}, |Δψ| {} rad",
                    bound((last.position[2] - c.z).abs() / scale_z),
                    bound((last.euler[2] - c.psi).abs())
                )?;
            }
            let d = &r.euler_vs_quaternion;
            writeln!(
                f,
                "  Euler vs quaternion form ({} samples): max ‖Δp‖ {} m,\n    max attitude difference {} rad, max ‖Δω‖ {} rad/s",
                d.samples_compared,
                bound(d.position),
                bound(d.attitude),
                bound(d.body_rate)
            )?;
            let d = &r.dopri5_vs_rk4;
            writeln!(
                f,
                "  Quaternion form, Dopri5 vs RK4 (step {:e} s, {}):\n    max ‖Δp‖ {} m, max attitude difference {} rad",
                r.spec.rk4_step,
                if r.quaternion_rk4.completed() {
                    "completed".to_string()
                } else {
                    outcome_text(&r.quaternion_rk4)
                },
                bound(d.position),
                bound(d.attitude)
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bundled run file with `small_input.sample_step` set to `step`, checked.
    fn with_small_input_step(step: f64) -> Result<OpenLoopSpec, DataError> {
        let path = crate::data::bundled_data("open_loop.toml");
        let mut table: toml::Table = std::fs::read_to_string(&path).unwrap().parse().unwrap();
        let small = table.get_mut("small_input").and_then(|t| t.as_table_mut()).unwrap();
        small.insert("sample_step".into(), toml::Value::Float(step));
        let file = DataFile::from_text("open_loop.toml", toml::to_string(&table).unwrap());
        let spec: OpenLoopSpec = file.parse()?;
        spec.check(&file).map(|_| spec)
    }

    /// Issue 16, defect 5: a negative rotor speed through `[small_input]` (Ω0 + δΩ < 0) was
    /// flown silently; it is refused with its field, as in a `[[run]]`.
    #[test]
    fn small_input_rotor_speeds_are_not_negative() {
        let vehicle = Vehicle::bundled("vehicle.toml").unwrap();
        let path = crate::data::bundled_data("open_loop.toml");
        let mut table: toml::Table = std::fs::read_to_string(&path).unwrap().parse().unwrap();
        let small = table.get_mut("small_input").and_then(|t| t.as_table_mut()).unwrap();
        let too_slow = -2.0 * vehicle.hover_speed();
        small.insert("delta_rotor_speeds".into(), toml::Value::try_from([0.0, too_slow, 0.0, 0.0]).unwrap());
        let dir = crate::data::Scratch::new("small-input-negative");
        let file = dir.join("open_loop.toml");
        std::fs::write(&file, toml::to_string(&table).unwrap()).unwrap();
        let e = OpenLoopSpec::load_for(&file, &vehicle).unwrap_err().to_string();
        assert!(e.contains("small_input.delta_rotor_speeds[1]") && e.contains("of at least 0 rad/s"), "{e}");
        assert!(OpenLoopSpec::load_for(&path, &vehicle).is_ok());
    }

    /// Issue 16, defect 3: `[small_input]` with a tiny sample step ate gigabytes; now it is
    /// refused where it is read, like a `[[run]]`, with its field and line.
    #[test]
    fn small_input_samples_are_bounded_where_they_are_read() {
        let e = with_small_input_step(1e-9).unwrap_err().to_string();
        assert!(
            e.starts_with("open_loop.toml:")
                && e.contains("small_input.sample_step")
                && e.contains("expected at most 100000 samples"),
            "{e}"
        );
        assert!(with_small_input_step(0.01).is_ok());
    }
}
