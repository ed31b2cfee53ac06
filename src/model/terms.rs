//! Report §2.1.3 and §2.2.2 as numbers a student can check: every term of the Newton–Euler
//! equations, in both forms, at a few stated states (`examples/data/model_terms.toml`).
//! Whoever writes the model equations by hand can compare term by term.

use std::fmt;
use std::path::Path;

use nalgebra::{Vector3, Vector4};
use serde::{Deserialize, Serialize};

use super::dynamics::{EulerModel, EulerState, QuaternionModel, RotorSpeeds};
use super::vehicle::Vehicle;
use crate::data::{DataError, DataFile, require_finite};
use crate::fixed::fixed;
use crate::rotation::euler::{euler_rate_matrix_inverse, zyx_matrix};
use crate::rotation::quaternion::zyx_quaternion;
use crate::sim::Dynamics;

/// One stated state, as the data file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StatedState {
    /// The state's name, as the answer shows it.
    pub name: String,
    /// (φ, θ, ψ) [°]
    pub attitude_deg: [f64; 3],
    /// ṗ [m/s], world frame
    pub velocity: [f64; 3],
    /// ω [rad/s], body frame
    pub body_rate: [f64; 3],
    /// Ω1..Ω4 [rad/s]
    pub rotor_speeds: [f64; 4],
}

/// `examples/data/model_terms.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TermsProblem {
    /// The states, one per `[[state]]` table.
    pub state: Vec<StatedState>,
}

impl TermsProblem {
    /// Reads and checks the states; every mistake is reported with its line.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let p: TermsProblem = file.parse()?;
        if p.state.is_empty() {
            return Err(file.error("state", "expected at least one [[state]]"));
        }
        for (i, s) in p.state.iter().enumerate() {
            if s.name.trim().is_empty() {
                return Err(file.error(&format!("state[{i}].name"), "expected a name, found an empty string"));
            }
            let fields: [(&str, &[f64]); 4] = [
                ("attitude_deg", &s.attitude_deg),
                ("velocity", &s.velocity),
                ("body_rate", &s.body_rate),
                ("rotor_speeds", &s.rotor_speeds),
            ];
            for (field, values) in fields {
                for (j, &v) in values.iter().enumerate() {
                    require_finite(&file, &format!("state[{i}].{field}[{j}]"), v)?;
                }
            }
            if s.attitude_deg[1].abs() >= 89.0 {
                return Err(file.error(
                    &format!("state[{i}].attitude_deg[1]"),
                    format!("expected a pitch within ±89° (W(Θ)⁻¹ is singular at ±90°), found {}", s.attitude_deg[1]),
                ));
            }
            if let Some(j) = s.rotor_speeds.iter().position(|w| *w < 0.0) {
                return Err(file.error(
                    &format!("state[{i}].rotor_speeds[{j}]"),
                    format!("expected a rotor speed of at least 0 rad/s, found {}", s.rotor_speeds[j]),
                ));
            }
        }
        Ok(p)
    }
}

/// Every term at one state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateTerms {
    /// The state as the data file gave it.
    pub state: StatedState,
    /// T [N] and τ [N m] from the rotor speeds.
    pub thrust: f64,
    /// τ [N m], body frame.
    pub torque: [f64; 3],
    /// R e3 T / m, −g e3, −D ṗ / m, −c|ṗ|ṗ/m (quadratic drag) [m/s²], and their sum p̈.
    pub thrust_acceleration: [f64; 3],
    /// −g e3 [m/s²].
    pub gravity: [f64; 3],
    /// Drag, linear and quadratic [m/s²].
    pub drag: [f64; 3],
    /// p̈ [m/s²], the sum of the three.
    pub acceleration: [f64; 3],
    /// I⁻¹ τ and −I⁻¹ (ω × Iω) [rad/s²], and their sum ω̇.
    pub torque_term: [f64; 3],
    /// −I⁻¹ (ω × Iω) [rad/s²].
    pub gyroscopic_term: [f64; 3],
    /// ω̇ [rad/s²], the sum of the two.
    pub angular_acceleration: [f64; 3],
    /// Θ̇ = W(Θ)⁻¹ ω [rad/s] (Euler form).
    pub euler_rates: [f64; 3],
    /// q of the attitude and q̇ = ½ q ⊗ (0, ω) (quaternion form).
    pub quaternion: [f64; 4],
    /// q̇ [1/s].
    pub quaternion_rate: [f64; 4],
    /// The full derivative of each form, as the simulator integrates it.
    pub euler_derivative: Vec<f64>,
    /// The quaternion form's full derivative (13 components).
    pub quaternion_derivative: Vec<f64>,
}

/// The terms at every state of the problem.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelTerms {
    /// The vehicle's name.
    pub vehicle: String,
    /// The terms, one per stated state.
    pub states: Vec<StateTerms>,
}

fn arr(v: Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

// ANCHOR: model_terms
/// Each term of the equations of §2.1.3 (and the kinematics of §2.2.2) at each stated state,
/// written out one by one; the test checks that they sum to the derivative the model returns.
pub fn model_terms(vehicle: &Vehicle, problem: &TermsProblem) -> ModelTerms {
    let v = vehicle;
    let states = problem
        .state
        .iter()
        .map(|s| {
            let [phi, theta, psi] = s.attitude_deg.map(f64::to_radians);
            let rate = Vector3::from(s.body_rate);
            let velocity = Vector3::from(s.velocity);
            let (thrust, torque) = v.thrust_and_torque(&s.rotor_speeds);
            // Finite by the file's checks; pitch within ±89°, so W⁻¹ exists.
            let r = zyx_matrix(phi, theta, psi).expect("finite angles");
            let thrust_acceleration = r.column(2) * (thrust / v.mass);
            let gravity = Vector3::new(0.0, 0.0, -v.gravity);
            let drag = -(velocity.component_mul(&Vector3::from(v.linear_drag))
                + velocity * (v.quadratic_drag_coefficient() * velocity.norm()))
                / v.mass;
            let inertia = Vector3::from(v.inertia);
            let torque_term = torque.component_div(&inertia);
            let gyroscopic_term = -rate.cross(&rate.component_mul(&inertia)).component_div(&inertia);
            let euler_rates = euler_rate_matrix_inverse(phi, theta).expect("pitch within ±89°") * rate;
            let q = zyx_quaternion(phi, theta, psi).expect("finite angles");
            let pure = crate::rotation::Quat { w: 0.0, x: rate.x, y: rate.y, z: rate.z };
            let q_dot = Vector4::from(q.mul(&pure).components()) * 0.5;
            let mut xe = EulerState::zeros();
            xe.fixed_rows_mut::<3>(3).copy_from(&velocity);
            xe.fixed_rows_mut::<3>(6).copy_from(&Vector3::new(phi, theta, psi));
            xe.fixed_rows_mut::<3>(9).copy_from(&rate);
            let mut xq = QuaternionModel::state_from([0.0; 3], [phi, theta, psi]);
            xq.fixed_rows_mut::<3>(3).copy_from(&velocity);
            xq.fixed_rows_mut::<3>(10).copy_from(&rate);
            let u = RotorSpeeds::from(s.rotor_speeds);
            StateTerms {
                state: s.clone(),
                thrust,
                torque: arr(torque),
                thrust_acceleration: arr(thrust_acceleration.into_owned()),
                gravity: arr(gravity),
                drag: arr(drag),
                acceleration: arr(thrust_acceleration + gravity + drag),
                torque_term: arr(torque_term),
                gyroscopic_term: arr(gyroscopic_term),
                angular_acceleration: arr(torque_term + gyroscopic_term),
                euler_rates: arr(euler_rates),
                quaternion: q.components(),
                quaternion_rate: q_dot.into(),
                euler_derivative: EulerModel { vehicle: v }.derivative(0.0, &xe, &u).iter().copied().collect(),
                quaternion_derivative: QuaternionModel { vehicle: v }.derivative(0.0, &xq, &u).iter().copied().collect(),
            }
        })
        .collect();
    ModelTerms { vehicle: v.name.clone(), states }
}
// ANCHOR_END: model_terms

fn v3(v: &[f64; 3], d: usize) -> String {
    format!("[{}, {}, {}]", fixed(v[0], d), fixed(v[1], d), fixed(v[2], d))
}

impl fmt::Display for ModelTerms {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "Terms of the model equations (report §2.1.3, §2.2.2), {}", self.vehicle)?;
        for t in &self.states {
            let s = &t.state;
            writeln!(f)?;
            writeln!(f, "State \"{}\"", s.name)?;
            writeln!(
                f,
                "  Θ = {} °, ṗ = {} m/s,\n  ω = {} rad/s, Ω = [{}, {}, {}, {}] rad/s",
                v3(&s.attitude_deg, 1),
                v3(&s.velocity, 3),
                v3(&s.body_rate, 3),
                fixed(s.rotor_speeds[0], 3),
                fixed(s.rotor_speeds[1], 3),
                fixed(s.rotor_speeds[2], 3),
                fixed(s.rotor_speeds[3], 3)
            )?;
            writeln!(f, "  T = {} N, τ = {} N m", fixed(t.thrust, 6), v3(&t.torque, 6))?;
            writeln!(f, "  translation, m p̈ = R (0, 0, T) − m g e3 − D ṗ  [m/s²]:")?;
            writeln!(f, "    R e3 T/m    {}", v3(&t.thrust_acceleration, 6))?;
            writeln!(f, "    −g e3       {}", v3(&t.gravity, 6))?;
            writeln!(f, "    −D ṗ/m      {}", v3(&t.drag, 6))?;
            writeln!(f, "    p̈           {}", v3(&t.acceleration, 6))?;
            writeln!(f, "  rotation, I ω̇ = τ − ω × Iω  [rad/s²]:")?;
            writeln!(f, "    I⁻¹ τ       {}", v3(&t.torque_term, 3))?;
            writeln!(f, "    −I⁻¹(ω×Iω)  {}", v3(&t.gyroscopic_term, 3))?;
            writeln!(f, "    ω̇           {}", v3(&t.angular_acceleration, 3))?;
            writeln!(f, "  Euler form, Θ̇ = W(Θ)⁻¹ ω: {} rad/s", v3(&t.euler_rates, 6))?;
            let q = &t.quaternion;
            let qd = &t.quaternion_rate;
            writeln!(
                f,
                "  quaternion form, q = [{}, {}, {}, {}],\n    q̇ = ½ q ⊗ (0, ω) = [{}, {}, {}, {}] 1/s",
                fixed(q[0], 6),
                fixed(q[1], 6),
                fixed(q[2], 6),
                fixed(q[3], 6),
                fixed(qd[0], 6),
                fixed(qd[1], 6),
                fixed(qd[2], 6),
                fixed(qd[3], 6)
            )?;
        }
        Ok(())
    }
}
