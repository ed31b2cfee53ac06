//! Hover linearization (report §2.3): the state and input deviations from hover,
//! δẋ = A δx + B δΩ, derived analytically.
//!
//! Hover: p, ṗ, Θ, ω all zero (yaw ψ0 = 0) and every rotor at Ω0 = √(mg / 4k), so that the
//! total thrust 4kΩ0² equals the weight. State order [p, ṗ, Θ, ω] as in the Euler form.

use nalgebra::{SMatrix, SVector};
use serde::Serialize;

use super::dynamics::{EULER_STATE_NAMES, EulerState, Model, ROTOR_NAMES, RotorSpeeds, Sample};
use super::vehicle::Vehicle;
use crate::rotation::quaternion::zyx_quaternion;
use crate::sim::Dynamics;

/// A of the linear model: 12 × 12, state order [p, ṗ, Θ, ω].
pub type StateMatrix = SMatrix<f64, 12, 12>;
/// B of the linear model: 12 × 4, input the rotor speeds' deviation δΩ [rad/s].
pub type InputMatrix = SMatrix<f64, 12, 4>;

/// The linear model at hover.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoverLinearization {
    /// Ω0 [rad/s]
    pub hover_speed: f64,
    /// A, 12 × 12, rows of the matrix.
    pub a: Vec<Vec<f64>>,
    /// B, 12 × 4, rows of the matrix.
    pub b: Vec<Vec<f64>>,
}

// ANCHOR: hover_ab
/// A and B at hover, from the derivatives of the Euler form by hand:
/// - ṗ = v: ∂ṗ/∂v = I.
/// - v̇ = −g e3 + R(Θ) e3 T/m − D v/m: ∂/∂v = −D/m; at Θ = 0, ∂(R e3)/∂θ = e1 and
///   ∂(R e3)/∂φ = −e2 (ψ does not tilt the thrust), times T0/m = 4kΩ0²/m = g;
///   ∂T/∂Ωi = 2kΩ0 along e3.
/// - Θ̇ = W(Θ)⁻¹ ω: W(0) = I, and the terms in ∂W⁻¹/∂Θ multiply ω = 0: ∂Θ̇/∂ω = I.
/// - ω̇ = I⁻¹(τ − ω × Iω): the gyroscopic term is quadratic in ω, so its Jacobian vanishes
///   at ω = 0; ∂τ/∂Ωi = 2Ω0 times column i of the torque rows of the mixing matrix.
pub fn hover_matrices(v: &Vehicle) -> (f64, StateMatrix, InputMatrix) {
    let w0 = v.hover_speed();
    let a = hover_state_matrix(v, w0);
    let mut b = InputMatrix::zeros();
    for j in 0..4 {
        b.set_column(j, &hover_input_column(v, w0, j));
    }
    (w0, a, b)
}

/// A at hover: what a small deviation of each state does to the 12 state derivatives.
///
/// **Task** `hover_a_matrix` (`scripts/task.sh start hover_a_matrix`). Return the 12 × 12
/// matrix A = ∂ẋ/∂x of the Euler-form model at hover, the state in the order (x, y, z, vx, vy,
/// vz, φ, θ, ψ, p, q, r), every rotor at the hover speed `hover_speed` Ω0 [rad/s] (the total
/// thrust T0 = 4 k Ω0², k = `v.thrust_coefficient`, equal to the weight). Row i is the
/// derivative of the i-th state's rate, column j the state it is taken with respect to. The
/// position's rate is the velocity (an identity block), and the angles' rate is the body rate
/// (W = I at zero angles, and the terms of W⁻¹'s derivative multiply ω = 0). The velocity's
/// rate feels the linear drag, −D/m with D = diag(`v.linear_drag`) [kg/s] and m = `v.mass`
/// [kg], and the tilt of the thrust: a pitch θ tips it towards +x, a roll φ towards −y, each by
/// T0/m per radian (ψ tips nothing). The body rates' rate has no state terms at hover (the
/// gyroscopic term is quadratic in ω). Every other entry is 0. No errors. The A matrix of §2.3
/// and the linear model's runs are made with it. Checked by `tests/tasks/model.rs` and the
/// pinned answers of §2.3.
pub fn hover_state_matrix(v: &Vehicle, hover_speed: f64) -> StateMatrix {
    let hover_thrust = 4.0 * v.thrust_coefficient * hover_speed * hover_speed;
    let mut a = StateMatrix::zeros();
    for i in 0..3 {
        a[(i, 3 + i)] = 1.0;
        a[(3 + i, 3 + i)] = -v.linear_drag[i] / v.mass;
        a[(6 + i, 9 + i)] = 1.0;
    }
    a[(3, 7)] = hover_thrust / v.mass; // ẍ from pitch θ
    a[(4, 6)] = -hover_thrust / v.mass; // ÿ from roll φ
    a
}

/// Column `rotor` of B at hover: what a small change of that rotor's speed does to the 12
/// state derivatives.
///
/// **Task** `hover_b_column` (`scripts/task.sh start hover_b_column`). Return ∂ẋ/∂Ω_i at hover
/// for rotor i = `rotor` (0-based, 0 to 3), the state in the order (x, y, z, vx, vy, vz, φ, θ, ψ,
/// p, q, r) and Ω_i [rad/s] around the hover speed `hover_speed` Ω0 [rad/s]. Rotor i adds
/// M₀ᵢ Ω_i² of thrust and M₁ᵢ Ω_i², M₂ᵢ Ω_i², M₃ᵢ Ω_i² of torque about body x, y, z, with M =
/// `v.mixing_matrix()` (rows T, τx, τy, τz; columns the rotors); the derivative of Ω² at Ω0 is
/// 2Ω0. At hover the thrust is vertical, so it moves only v̇z (divide by the mass `v.mass`
/// [kg]), and each torque only its own ṗ, q̇ or ṙ (divide by that axis's moment of inertia
/// `v.inertia` [kg m²]). Every other entry is 0: a rotor changes no position, velocity or angle
/// at once. Units: [m/s² per rad/s] and [rad/s² per rad/s]. The B matrix of §2.3 is these four
/// columns. Checked by `tests/tasks/model.rs` and the pinned answers of §2.3.
pub fn hover_input_column(v: &Vehicle, hover_speed: f64, rotor: usize) -> SVector<f64, 12> {
    let mixing = v.mixing_matrix();
    let mut column = SVector::<f64, 12>::zeros();
    column[5] = 2.0 * hover_speed * mixing[(0, rotor)] / v.mass;
    for axis in 0..3 {
        column[9 + axis] = 2.0 * hover_speed * mixing[(1 + axis, rotor)] / v.inertia[axis];
    }
    column
}
// ANCHOR_END: hover_ab

impl HoverLinearization {
    /// A, B and Ω0 of this vehicle at hover.
    pub fn of(v: &Vehicle) -> Self {
        let (hover_speed, a, b) = hover_matrices(v);
        Self {
            hover_speed,
            a: a.row_iter().map(|r| r.iter().copied().collect()).collect(),
            b: b.row_iter().map(|r| r.iter().copied().collect()).collect(),
        }
    }
}

/// The linear model at hover, driven by the rotor speeds Ω: δẋ = A δx + B (Ω − Ω0).
#[derive(Debug, Clone)]
pub struct LinearModel {
    /// A, 12 × 12.
    pub a: StateMatrix,
    /// B, 12 × 4, per rad/s of rotor speed deviation.
    pub b: InputMatrix,
    /// Ω0 [rad/s]: the rotor speed at hover, the point the model is linear about.
    pub hover_speed: f64,
}

impl LinearModel {
    /// The linear model of this vehicle at hover.
    pub fn new(v: &Vehicle) -> Self {
        let (hover_speed, a, b) = hover_matrices(v);
        Self { a, b, hover_speed }
    }
}

impl Dynamics<12, 4> for LinearModel {
    fn derivative(&self, _t: f64, x: &EulerState, u: &RotorSpeeds) -> EulerState {
        self.a * x + self.b * u.add_scalar(-self.hover_speed)
    }

    fn state_names(&self) -> [&'static str; 12] {
        EULER_STATE_NAMES
    }

    fn input_names(&self) -> [&'static str; 4] {
        ROTOR_NAMES
    }

    fn name(&self) -> &'static str {
        "linear at hover (12 states)"
    }
}

impl Model<12> for LinearModel {
    fn sample(&self, t: f64, x: &EulerState) -> Sample {
        let at = |i: usize| [x[i], x[i + 1], x[i + 2]];
        let [phi, theta, psi] = at(6);
        Sample {
            t,
            position: at(0),
            velocity: at(3),
            euler: at(6),
            quaternion: zyx_quaternion(phi, theta, psi)
                .map(|q| q.components())
                .unwrap_or([1.0, 0.0, 0.0, 0.0]),
            body_rate: at(9),
        }
    }
}
