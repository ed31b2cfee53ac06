//! Report §2.3: the hover linearization against the nonlinear model, on the report's runs and
//! on a small input near hover (`cargo run --example hover_linear`).

use std::fmt;

use nalgebra::Vector3;
use serde::Serialize;

use super::compare::{Difference, difference};
use super::dynamics::{EulerModel, Sample, rest_euler};
use super::linear::{HoverLinearization, LinearModel};
use super::open_loop::OpenLoopSpec;
use super::simulate::{Run, hold, simulate};
use super::vehicle::Vehicle;
use crate::fixed::{fixed, fixed_list};
use crate::sim::SimulationError;

/// Linear against nonlinear at the end of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearComparison {
    /// The run's name, as the data file gives it.
    pub name: String,
    /// Ω1..Ω4 [rad/s], held constant.
    pub rotor_speeds: [f64; 4],
    /// [s]
    pub horizon: f64,
    /// T [N] from the rotor speeds (nonlinear: k ΣΩi²).
    pub thrust: f64,
    /// T [N] of the linearization: 4kΩ0² + 2kΩ0 ΣδΩi.
    pub linear_thrust: f64,
    /// τz [N m] from the rotor speeds (nonlinear).
    pub yaw_torque: f64,
    /// τz [N m] of the linearization: 2bΩ0 (δΩ1 − δΩ2 + δΩ3 − δΩ4).
    pub linear_yaw_torque: f64,
    /// The nonlinear model's last sample.
    pub nonlinear_end: Sample,
    /// The linear model's sample at the same time (where the nonlinear run ended).
    pub linear_end: Sample,
    /// The first sample time at which ‖Δp‖ exceeds 1% of ‖p‖ (and 1 µm), if any.
    pub parts_at: Option<f64>,
    /// How far apart the two runs are.
    pub difference: Difference,
}

/// Linear model within its validity: small deviations from hover.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SmallInputResult {
    /// δΩ1..δΩ4 [rad/s] from the hover speed Ω0.
    pub delta_rotor_speeds: [f64; 4],
    /// Ω0 + δΩ [rad/s], held constant.
    pub rotor_speeds: [f64; 4],
    /// [s]
    pub horizon: f64,
    /// The nonlinear model's last sample.
    pub nonlinear_end: Sample,
    /// The linear model's last sample.
    pub linear_end: Sample,
    /// How far apart the two runs are.
    pub difference: Difference,
    /// max ‖Δp‖ / max ‖p‖ over the run.
    pub relative_position_error: f64,
}

/// §2.3: the hover linearization and how it compares with the nonlinear model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoverStudy {
    /// Ω0, A and B.
    pub linearization: HoverLinearization,
    /// One comparison per open-loop run of the data file.
    pub comparisons: Vec<LinearComparison>,
    /// The small-input case.
    pub small_input: SmallInputResult,
    /// (name, nonlinear run, linear run) for the figures; not in the printed answer.
    #[serde(skip)]
    pub runs: Vec<(String, Run, Run)>,
}

// ANCHOR: hover_study
// ANCHOR: hover_study_signature
impl HoverStudy {
    /// Runs every open-loop case and the small-input case on both models; `Err` when a run's settings
    /// are invalid.
    pub fn run(vehicle: &Vehicle, spec: &OpenLoopSpec) -> Result<Self, SimulationError> {
        // ANCHOR_END: hover_study_signature
        let linearization = HoverLinearization::of(vehicle);
        let w0 = linearization.hover_speed;
        let (k, b) = (vehicle.thrust_coefficient, vehicle.drag_torque_coefficient);
        let mut comparisons = Vec::new();
        let mut runs = Vec::new();
        for r in &spec.run {
            let input = hold(r.rotor_speeds);
            let nonlinear = simulate(
                &EulerModel { vehicle },
                &input,
                rest_euler(),
                r.horizon,
                r.sample_step,
                spec.dopri5(),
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
            let d: Vec<f64> = r.rotor_speeds.iter().map(|w| w - w0).collect();
            let parts_at = nonlinear.samples.iter().zip(&linear.samples).find_map(|(n, l)| {
                let dp = (Vector3::from(n.position) - Vector3::from(l.position)).norm();
                (dp > 0.01 * Vector3::from(n.position).norm() && dp > 1e-6).then_some(n.t)
            });
            comparisons.push(LinearComparison {
                name: r.name.clone(),
                rotor_speeds: r.rotor_speeds,
                horizon: r.horizon,
                thrust,
                linear_thrust: 4.0 * k * w0 * w0 + 2.0 * k * w0 * d.iter().sum::<f64>(),
                yaw_torque: torque.z,
                linear_yaw_torque: 2.0 * b * w0 * (d[0] - d[1] + d[2] - d[3]),
                nonlinear_end: nonlinear.last().clone(),
                // Compared where the nonlinear run ended (it may stop early, at gimbal lock).
                linear_end: linear.samples[(nonlinear.samples.len() - 1).min(linear.samples.len() - 1)]
                    .clone(),
                parts_at,
                difference: difference(&nonlinear, &linear),
            });
            runs.push((r.name.clone(), nonlinear, linear));
        }
        let s = &spec.small_input;
        let speeds: [f64; 4] = std::array::from_fn(|i| w0 + s.delta_rotor_speeds[i]);
        let input = hold(speeds);
        let nonlinear =
            simulate(&EulerModel { vehicle }, &input, rest_euler(), s.horizon, s.sample_step, spec.dopri5())?;
        let linear = simulate(
            &LinearModel::new(vehicle),
            &input,
            rest_euler(),
            s.horizon,
            s.sample_step,
            spec.dopri5(),
        )?;
        let difference = difference(&nonlinear, &linear);
        let small_input = SmallInputResult {
            delta_rotor_speeds: s.delta_rotor_speeds,
            rotor_speeds: speeds,
            horizon: s.horizon,
            nonlinear_end: nonlinear.last().clone(),
            linear_end: linear.last().clone(),
            relative_position_error: difference.position / difference.position_scale.max(1e-300),
            difference,
        };
        runs.push(("small input".to_string(), nonlinear, linear));
        Ok(Self { linearization, comparisons, small_input, runs })
    }
}
// ANCHOR_END: hover_study

const STATE_NAMES: [&str; 12] = ["x", "y", "z", "ẋ", "ẏ", "ż", "φ", "θ", "ψ", "ωx", "ωy", "ωz"];

fn write_matrix(
    f: &mut fmt::Formatter<'_>,
    rows: &[Vec<f64>],
    columns: &[&str],
    decimals: usize,
    width: usize,
) -> fmt::Result {
    write!(f, "{:<3}", "")?;
    for c in columns {
        write!(f, "{:>width$}", c.to_string())?;
    }
    writeln!(f)?;
    for (name, row) in STATE_NAMES.iter().zip(rows) {
        write!(f, "{:<3}", format!("d{name}"))?;
        for v in row {
            write!(f, "{:>width$}", fixed(*v, decimals))?;
        }
        writeln!(f)?;
    }
    Ok(())
}

fn end_line(f: &mut fmt::Formatter<'_>, label: &str, s: &Sample) -> fmt::Result {
    writeln!(
        f,
        "    {label:<10} p = [{}, {}, {}] m\n    {:<10} Θ = [{}, {}, {}] rad",
        fixed(s.position[0], 9),
        fixed(s.position[1], 9),
        fixed(s.position[2], 9),
        "",
        fixed(s.euler[0], 6),
        fixed(s.euler[1], 6),
        fixed(s.euler[2], 6)
    )
}

impl fmt::Display for HoverStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let l = &self.linearization;
        writeln!(f, "Hover linearization (report §2.3)")?;
        writeln!(f, "Hover rotor speed Ω0 = √(mg / 4k) = {} rad/s", fixed(l.hover_speed, 6))?;
        writeln!(f)?;
        writeln!(f, "A = ∂f/∂x at hover (state [p, ṗ, Θ, ω]; rows dx/dt, columns x):")?;
        let state_cols: Vec<&str> = STATE_NAMES.to_vec();
        write_matrix(f, &l.a, &state_cols, 3, 7)?;
        writeln!(f)?;
        writeln!(f, "B = ∂f/∂Ω at hover (columns δΩ1..δΩ4):")?;
        write_matrix(f, &l.b, &["δΩ1", "δΩ2", "δΩ3", "δΩ4"], 3, 11)?;
        for c in &self.comparisons {
            writeln!(f)?;
            writeln!(
                f,
                "Run \"{}\": Ω = {} rad/s for {} s",
                c.name,
                fixed_list(&c.rotor_speeds, 3),
                fixed(c.horizon, 9)
            )?;
            writeln!(
                f,
                "  thrust: nonlinear kΣΩ² = {} N, linear 4kΩ0² + 2kΩ0ΣδΩ = {} N",
                fixed(c.thrust, 3),
                fixed(c.linear_thrust, 3)
            )?;
            writeln!(
                f,
                "  yaw torque: nonlinear {} N m, linear {} N m",
                fixed(c.yaw_torque, 3),
                fixed(c.linear_yaw_torque, 3)
            )?;
            writeln!(f, "  at t = {} s:", fixed(c.nonlinear_end.t, 9))?;
            end_line(f, "nonlinear", &c.nonlinear_end)?;
            end_line(f, "linear", &c.linear_end)?;
            match c.parts_at {
                Some(t) => {
                    writeln!(f, "  the positions differ by more than 1% from t = {} s on", fixed(t, 9))?
                }
                None => writeln!(f, "  the positions stay within 1% of each other")?,
            }
        }
        let s = &self.small_input;
        writeln!(f)?;
        writeln!(
            f,
            "Small input: Ω = Ω0 + {} rad/s for {} s",
            fixed_list(&s.delta_rotor_speeds, 4),
            fixed(s.horizon, 3)
        )?;
        end_line(f, "nonlinear", &s.nonlinear_end)?;
        end_line(f, "linear", &s.linear_end)?;
        writeln!(
            f,
            "  over the run: max ‖Δp‖ = {} m of max ‖p‖ = {} m (relative {}),\n  max attitude difference = {} rad",
            fixed(s.difference.position, 9),
            fixed(s.difference.position_scale, 6),
            fixed(s.relative_position_error, 6),
            fixed(s.difference.attitude, 9)
        )?;
        Ok(())
    }
}
