//! The course vehicle: its constants (report §8.2.1) and what its four rotors do.
//!
//! Plus configuration, body frame x forward, y left, z up along the thrust. Rotor i sits at
//! `ROTOR_POSITIONS[i]` (times the arm length L) and spins with `ROTOR_SPIN[i]` (+1: counter-
//! clockwise seen from above, its angular velocity along +z). A rotor at speed Ω pushes with
//! k Ω² along body z and twists the body by −spin · b Ω² about body z (the drag reaction).
//! The geometry is the source: the torque equations of the report follow from it (see
//! [`Vehicle::mixing_matrix`] and the tests).

use std::path::Path;

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use serde::{Deserialize, Serialize};

use crate::data::{DataError, DataFile, require_finite};

/// Unit position of each rotor in the body frame (multiplied by the arm length L).
/// Rotor 1 on +y, 2 on −x, 3 on −y, 4 on +x: τx = Lk(Ω1² − Ω3²), τy = Lk(Ω2² − Ω4²).
pub const ROTOR_POSITIONS: [[f64; 3]; 4] =
    [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]];

/// Spin direction of each rotor seen from above: −1 clockwise (1 and 3), +1 counter-clockwise
/// (2 and 4). The body feels the opposite of each rotor's spin: τz = b(Ω1² − Ω2² + Ω3² − Ω4²).
pub const ROTOR_SPIN: [f64; 4] = [-1.0, 1.0, -1.0, 1.0];

/// The vehicle constants, as `examples/data/vehicle.toml` gives them.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// m [kg]
    pub mass: f64,
    /// g [m/s²]
    pub gravity: f64,
    /// k [N s²]: thrust k Ω² per rotor
    pub thrust_coefficient: f64,
    /// L [m]
    pub arm_length: f64,
    /// b [N m s²]: drag torque b Ω² per rotor
    pub drag_torque_coefficient: f64,
    /// diag(D) [N s/m]
    pub linear_drag: [f64; 3],
    /// diag(I) [kg m²]
    pub inertia: [f64; 3],
}

impl Vehicle {
    /// The bundled course vehicle (`examples/data/vehicle.toml`).
    pub fn course() -> Result<Self, DataError> {
        Self::load(crate::cli::bundled_data("vehicle.toml"))
    }

    /// Reads and checks a vehicle file; every mistake is reported with its line.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        Self::from_file(&file)
    }

    /// Parses and checks a vehicle from a data file already read.
    pub fn from_file(file: &DataFile) -> Result<Self, DataError> {
        let vehicle: Vehicle = file.parse()?;
        vehicle.check(file)?;
        Ok(vehicle)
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
        let non_negative = |field: &str, v: f64, what: &str| -> Result<(), DataError> {
            require_finite(file, field, v)?;
            if v >= 0.0 {
                Ok(())
            } else {
                Err(file.error(field, format!("expected {what} of at least 0, found {v}")))
            }
        };
        positive("mass", self.mass, "a mass in kg")?;
        positive("gravity", self.gravity, "a gravitational acceleration in m/s²")?;
        positive("thrust_coefficient", self.thrust_coefficient, "a thrust coefficient k in N s²")?;
        positive("arm_length", self.arm_length, "an arm length in m")?;
        non_negative(
            "drag_torque_coefficient",
            self.drag_torque_coefficient,
            "a drag torque coefficient b in N m s²",
        )?;
        for (i, &d) in self.linear_drag.iter().enumerate() {
            non_negative(&format!("linear_drag[{i}]"), d, "a drag coefficient in N s/m")?;
        }
        for (i, &j) in self.inertia.iter().enumerate() {
            positive(&format!("inertia[{i}]"), j, "a moment of inertia in kg m²")?;
        }
        Ok(())
    }

    /// I as a matrix.
    pub fn inertia_matrix(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&Vector3::from(self.inertia))
    }

    /// D as a matrix.
    pub fn drag_matrix(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&Vector3::from(self.linear_drag))
    }

    /// Position of rotor `i` (0-based) in the body frame [m].
    pub fn rotor_position(&self, i: usize) -> Vector3<f64> {
        Vector3::from(ROTOR_POSITIONS[i]) * self.arm_length
    }

    // ANCHOR: mixing
    /// The matrix M with [T, τx, τy, τz]ᵀ = M [Ω1², Ω2², Ω3², Ω4²]ᵀ, built from the geometry:
    /// column i is rotor i's thrust k, its moment r_i × (0, 0, k) and its drag reaction
    /// −spin_i · b about z.
    pub fn mixing_matrix(&self) -> Matrix4<f64> {
        let (k, b) = (self.thrust_coefficient, self.drag_torque_coefficient);
        let mut m = Matrix4::zeros();
        for i in 0..4 {
            let moment = self.rotor_position(i).cross(&Vector3::new(0.0, 0.0, k));
            m[(0, i)] = k;
            m[(1, i)] = moment.x;
            m[(2, i)] = moment.y;
            m[(3, i)] = moment.z - ROTOR_SPIN[i] * b;
        }
        m
    }
    // ANCHOR_END: mixing

    /// Total thrust T [N] (along body z) and body torque τ [N m] at rotor speeds Ω [rad/s].
    pub fn thrust_and_torque(&self, omega: &[f64; 4]) -> (f64, Vector3<f64>) {
        let squares = Vector4::from_iterator(omega.iter().map(|w| w * w));
        let u = self.mixing_matrix() * squares;
        (u[0], Vector3::new(u[1], u[2], u[3]))
    }

    /// The rotor speed at which four equal rotors carry the weight: Ω0 = √(mg / 4k).
    pub fn hover_speed(&self) -> f64 {
        (self.mass * self.gravity / (4.0 * self.thrust_coefficient)).sqrt()
    }

    /// Whether I could be the inertia of a real rigid body: each principal moment is at most
    /// the sum of the other two (Ixx + Iyy ≥ Izz and its rotations).
    pub fn inertia_is_physical(&self) -> bool {
        let [a, b, c] = self.inertia;
        a + b >= c && b + c >= a && a + c >= b
    }
}
