//! Airframes as data: what a vehicle file says (mass, inertia, rotor layout, thrust and drag
//! coefficients, limits, air drag) and what follows from it once, when it is read: the mixing
//! matrix and its inverse, the allocation.
//!
//! Body frame x forward, y left, z up along the thrust. Rotor i sits at arm_length ·
//! (cos a_i, sin a_i, 0), a_i its arm angle from +x, counter-clockwise seen from above, and
//! spins clockwise or counter-clockwise seen from above. A rotor at speed Ω pushes with k Ω²
//! along body z and twists the body by −s_i · b Ω² about body z (the drag reaction; s_i = +1
//! for counter-clockwise). The torque equations of the report follow from the geometry (see
//! [`Vehicle::mixing_matrix`] and the tests).

use std::path::Path;

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use serde::{Deserialize, Serialize};

use crate::data::{DataError, DataFile, require_finite, shown};

/// Which way a rotor turns, seen from above.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Spin {
    /// Clockwise seen from above.
    Clockwise,
    /// Counter-clockwise seen from above.
    CounterClockwise,
}

impl Spin {
    /// +1 counter-clockwise (angular velocity along +z), −1 clockwise.
    pub fn sign(self) -> f64 {
        match self {
            Spin::Clockwise => -1.0,
            Spin::CounterClockwise => 1.0,
        }
    }
}

/// One rotor as the file gives it.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Rotor {
    /// Angle of the rotor's arm from body +x [°], counter-clockwise seen from above.
    pub arm_angle: f64,
    /// Which way it turns, seen from above (data file: "clockwise" or "counter-clockwise").
    pub spin: Spin,
}

/// Quadratic air drag F = −½ ρ C_d A |v| v (world frame), as the maze simulator of report
/// §8.2.2 models it.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct QuadraticDrag {
    /// ρ [kg/m³]
    pub air_density: f64,
    /// C_d [-]
    pub drag_coefficient: f64,
    /// A [m²]
    pub reference_area: f64,
}

impl QuadraticDrag {
    /// ½ ρ C_d A [kg/m]: the force is this times |v| v.
    pub fn coefficient(&self) -> f64 {
        0.5 * self.air_density * self.drag_coefficient * self.reference_area
    }
}

/// What a vehicle file holds (`examples/data/vehicle.toml` and the other bundled airframes).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct VehicleFile {
    name: String,
    mass: f64,
    gravity: f64,
    thrust_coefficient: f64,
    arm_length: f64,
    drag_torque_coefficient: f64,
    linear_drag: [f64; 3],
    inertia: [f64; 3],
    /// The course's vehicle breaks the inertia's triangle inequality (Modelling, "About these
    /// constants"); a file must say so to be flown, so that a typo in a new one is caught.
    #[serde(default)]
    accept_impossible_inertia: bool,
    max_rotor_speed: Option<f64>,
    quadratic_drag: Option<QuadraticDrag>,
    rotor: Vec<Rotor>,
}

/// A vehicle: its constants, and the matrices that follow from its geometry (computed once).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Vehicle {
    /// What the airframe is, as the file names it.
    pub name: String,
    /// m [kg]
    pub mass: f64,
    /// g [m/s²]
    pub gravity: f64,
    /// k [N s²]: thrust k Ω² per rotor
    pub thrust_coefficient: f64,
    /// L [m]: centre of mass to each rotor axis
    pub arm_length: f64,
    /// b [N m s²]: drag torque b Ω² per rotor
    pub drag_torque_coefficient: f64,
    /// diag(D) [N s/m]
    pub linear_drag: [f64; 3],
    /// diag(I) [kg m²]
    pub inertia: [f64; 3],
    /// The largest rotor speed [rad/s], where the airframe has one.
    pub max_rotor_speed: Option<f64>,
    /// Quadratic air drag, where the airframe has it; `None`: linear drag only.
    pub quadratic_drag: Option<QuadraticDrag>,
    /// The four rotors, in rotor-number order 1..4.
    pub rotors: [Rotor; 4],
    #[serde(skip)]
    positions: [Vector3<f64>; 4],
    #[serde(skip)]
    mixing: Matrix4<f64>,
    #[serde(skip)]
    allocation: Matrix4<f64>,
}

/// cos and sin of an angle in degrees, exact at multiples of 45° (so a plus layout has exact
/// zeros and an X layout exact symmetry).
fn unit_direction(degrees: f64) -> (f64, f64) {
    let eighths = degrees / 45.0;
    if eighths == eighths.round() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        const TABLE: [(f64, f64); 8] = [
            (1.0, 0.0),
            (0.0, 0.0),
            (0.0, 1.0),
            (0.0, 0.0),
            (-1.0, 0.0),
            (0.0, 0.0),
            (0.0, -1.0),
            (0.0, 0.0),
        ];
        let k = (eighths as i64).rem_euclid(8) as usize;
        if k % 2 == 1 {
            let (cx, cy) = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)][k / 2];
            return (cx * h, cy * h);
        }
        return TABLE[k];
    }
    let (s, c) = degrees.to_radians().sin_cos();
    (c, s)
}

/// Where an allocation could not give what was asked: rotor speeds clamped to [0, max].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Allocation {
    /// The rotor speeds to apply [rad/s], within the limits.
    pub rotor_speeds: [f64; 4],
    /// Ω² the wanted thrust and torques need, before clamping [rad²/s²].
    pub wanted_squares: [f64; 4],
    /// Which rotors were clamped (below zero or above the maximum).
    pub clamped: [bool; 4],
}

impl Vehicle {
    /// The bundled course vehicle (`examples/data/vehicle.toml`).
    pub fn course() -> Result<Self, DataError> {
        Self::load(crate::data::bundled_data("vehicle.toml"))
    }

    /// A bundled airframe by its file name in `examples/data/` (e.g. `crazyflie.toml`).
    pub fn bundled(file_name: &str) -> Result<Self, DataError> {
        Self::load(crate::data::bundled_data(file_name))
    }

    /// Reads and checks a vehicle file; every mistake is reported with its line.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        Self::from_file(&file)
    }

    /// Parses and checks a vehicle from a data file already read.
    pub fn from_file(file: &DataFile) -> Result<Self, DataError> {
        let raw: VehicleFile = file.parse()?;
        check(&raw, file)?;
        let rotors: [Rotor; 4] = raw.rotor.clone().try_into().expect("checked: four rotors");
        let positions = rotors.map(|r| {
            let (c, s) = unit_direction(r.arm_angle);
            Vector3::new(c, s, 0.0) * raw.arm_length
        });
        let mut vehicle = Vehicle {
            name: raw.name,
            mass: raw.mass,
            gravity: raw.gravity,
            thrust_coefficient: raw.thrust_coefficient,
            arm_length: raw.arm_length,
            drag_torque_coefficient: raw.drag_torque_coefficient,
            linear_drag: raw.linear_drag,
            inertia: raw.inertia,
            max_rotor_speed: raw.max_rotor_speed,
            quadratic_drag: raw.quadratic_drag,
            rotors,
            positions,
            mixing: Matrix4::zeros(),
            allocation: Matrix4::zeros(),
        };
        vehicle.mixing = vehicle.build_mixing();
        vehicle.allocation = invertible(&vehicle.mixing).ok_or_else(|| {
            file.error(
                "rotor",
                "expected a rotor layout whose thrust and three torques can be set independently \
                 (the mixing matrix is singular: check the arm angles and that two rotors spin each way)",
            )
        })?;
        Ok(vehicle)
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
        self.positions[i]
    }

    // ANCHOR: mixing
    /// The matrix M with [T, τx, τy, τz]ᵀ = M [Ω1², Ω2², Ω3², Ω4²]ᵀ, built from the geometry:
    /// column i is rotor i's thrust k, its moment r_i × (0, 0, k) and its drag reaction
    /// −spin_i · b about z.
    fn build_mixing(&self) -> Matrix4<f64> {
        let (k, b) = (self.thrust_coefficient, self.drag_torque_coefficient);
        let mut m = Matrix4::zeros();
        for i in 0..4 {
            m.set_column(i, &mixing_column(&self.rotor_position(i), self.rotors[i].spin, k, b));
        }
        m
    }
    // ANCHOR_END: mixing

    /// M (see `build_mixing`): thrust and torques from squared rotor speeds.
    pub fn mixing_matrix(&self) -> Matrix4<f64> {
        self.mixing
    }

    /// M⁻¹: squared rotor speeds from thrust and torques.
    pub fn allocation_matrix(&self) -> Matrix4<f64> {
        self.allocation
    }

    /// Total thrust T [N] (along body z) and body torque τ [N m] at rotor speeds Ω [rad/s].
    #[inline]
    pub fn thrust_and_torque(&self, omega: &[f64; 4]) -> (f64, Vector3<f64>) {
        let squares =
            Vector4::new(omega[0] * omega[0], omega[1] * omega[1], omega[2] * omega[2], omega[3] * omega[3]);
        let u = self.mixing * squares;
        (u[0], Vector3::new(u[1], u[2], u[3]))
    }

    // ANCHOR: allocate
    /// The rotor speeds that give thrust T and torque τ: Ω² = M⁻¹ [T, τ], each clamped to
    /// [0, max²] (a rotor cannot push down, nor spin faster than its limit); the clamp is
    /// reported, since the vehicle then gets less than it asked for.
    ///
    /// **Task** `rotor_allocation` (`scripts/task.sh start rotor_allocation`). Return the rotor
    /// speeds Ω_i [rad/s] that give the total thrust `thrust` T [N] and the body torque `torque`
    /// τ [N m]: the squares Ω² = M⁻¹ (T, τx, τy, τz), with M⁻¹ = `self.allocation_matrix()`
    /// (the inverse of the mixing matrix), in `wanted_squares` as they come [rad²/s²]. A rotor
    /// cannot push down, nor spin faster than `self.max_rotor_speed` (`None`: no limit), so clamp
    /// each square to [0, max²] before its square root, and set `clamped[i]` where the clamp
    /// changed it (the vehicle then gets less than it asked for). No errors: a demand no rotor
    /// speeds can meet is clamped, not refused. The hover hold of every airframe, and every
    /// controller of the control chapter, turns its demand into rotor speeds with it. Checked by
    /// `tests/tasks/model.rs` and the pinned answer of the airframes.
    pub fn allocate(&self, thrust: f64, torque: &Vector3<f64>) -> Allocation {
        let wanted = self.allocation * Vector4::new(thrust, torque.x, torque.y, torque.z);
        let max_square = self.max_rotor_speed.map_or(f64::INFINITY, |w| w * w);
        let mut out =
            Allocation { rotor_speeds: [0.0; 4], wanted_squares: wanted.into(), clamped: [false; 4] };
        for i in 0..4 {
            let square = wanted[i].clamp(0.0, max_square);
            out.clamped[i] = square != wanted[i];
            out.rotor_speeds[i] = square.sqrt();
        }
        out
    }
    // ANCHOR_END: allocate

    /// The rotor speed at which four equal rotors carry the weight: Ω0 = √(mg / 4k).
    pub fn hover_speed(&self) -> f64 {
        (self.mass * self.gravity / (4.0 * self.thrust_coefficient)).sqrt()
    }

    /// ½ ρ C_d A [kg/m], 0 without quadratic drag.
    pub fn quadratic_drag_coefficient(&self) -> f64 {
        self.quadratic_drag.map_or(0.0, |d| d.coefficient())
    }

    /// Whether I could be the inertia of a real rigid body: each principal moment is at most
    /// the sum of the other two (Ixx + Iyy ≥ Izz and its rotations).
    pub fn inertia_is_physical(&self) -> bool {
        let [a, b, c] = self.inertia;
        a + b >= c && b + c >= a && a + c >= b
    }
}

// ANCHOR: mixing_column
/// One rotor's column of the mixing matrix M: the thrust and the three torques it gives per
/// unit of Ω².
///
/// **Task** `mixing_column` (`scripts/task.sh start mixing_column`). Return [T, τx, τy, τz] per
/// Ω² ([N per (rad/s)²] and [N m per (rad/s)²]) of a rotor at `position` r [m] in the body frame
/// (x forward, y left, z up), turning `spin` (seen from above), with the thrust coefficient
/// `thrust_coefficient` k [N/(rad/s)²] and the drag torque coefficient
/// `drag_torque_coefficient` b [N m/(rad/s)²]. The rotor pushes with k along body +z, so its
/// moment is r × (0, 0, k); the air's drag on the blades twists the body the other way from
/// the spin, −s b about z, with s = `spin.sign()` (+1 counter-clockwise, −1 clockwise). No
/// errors. Every airframe's M is four of these columns (the vehicle file is read with it), so
/// your column reaches every run of the chapter. Checked by `tests/tasks/model.rs` and the pinned
/// answers of the
/// airframes page and of the model terms.
pub fn mixing_column(
    position: &Vector3<f64>,
    spin: Spin,
    thrust_coefficient: f64,
    drag_torque_coefficient: f64,
) -> Vector4<f64> {
    let moment = position.cross(&Vector3::new(0.0, 0.0, thrust_coefficient));
    Vector4::new(thrust_coefficient, moment.x, moment.y, moment.z - spin.sign() * drag_torque_coefficient)
}
// ANCHOR_END: mixing_column

/// M⁻¹ when the rows of M are independent. Its rows have very different scales (k, Lk, b), so
/// the test is on M with each row scaled to a largest entry of 1: rank-deficient layouts (all
/// rotors turning the same way, two rotors on one spot) have a smallest singular value at
/// rounding level there, a real airframe one of order 1.
fn invertible(m: &Matrix4<f64>) -> Option<Matrix4<f64>> {
    let mut scaled = *m;
    for mut row in scaled.row_iter_mut() {
        let max = row.amax();
        if max == 0.0 {
            return None;
        }
        row /= max;
    }
    let sv = scaled.singular_values();
    if sv.min() < 1e-9 * sv.max() {
        return None;
    }
    m.try_inverse()
}

/// The shortest arm a vehicle file may give [m]: a millimetre, below any airframe that flies.
pub const MIN_ARM_LENGTH: f64 = 1e-3;

fn check(v: &VehicleFile, file: &DataFile) -> Result<(), DataError> {
    let positive = |field: &str, x: f64, what: &str| -> Result<(), DataError> {
        require_finite(file, field, x)?;
        if x > 0.0 {
            Ok(())
        } else {
            Err(file.error(field, format!("expected {what} greater than 0, found {x}")))
        }
    };
    let non_negative = |field: &str, x: f64, what: &str| -> Result<(), DataError> {
        require_finite(file, field, x)?;
        if x >= 0.0 {
            Ok(())
        } else {
            Err(file.error(field, format!("expected {what} of at least 0, found {x}")))
        }
    };
    if v.name.trim().is_empty() {
        return Err(file.error("name", "expected a name for the airframe, found an empty string"));
    }
    positive("mass", v.mass, "a mass in kg")?;
    positive("gravity", v.gravity, "a gravitational acceleration in m/s²")?;
    positive("thrust_coefficient", v.thrust_coefficient, "a thrust coefficient k in N s²")?;
    positive("arm_length", v.arm_length, "an arm length in m")?;
    // The rotors' drag is a quadrotor's only yaw torque: with b = 0 the mixing matrix is singular,
    // which would be reported as a fault of the rotor layout.
    positive(
        "drag_torque_coefficient",
        v.drag_torque_coefficient,
        "a drag torque coefficient b in N m s² (the rotors' drag is the only yaw torque a quadrotor has)",
    )?;
    for (i, &d) in v.linear_drag.iter().enumerate() {
        non_negative(&format!("linear_drag[{i}]"), d, "a drag coefficient in N s/m")?;
    }
    for (i, &j) in v.inertia.iter().enumerate() {
        positive(&format!("inertia[{i}]"), j, "a moment of inertia in kg m²")?;
    }
    // Each principal moment is at most the sum of the other two: J_z = ∫(x² + y²) dm while
    // J_x + J_y = ∫(x² + y² + 2z²) dm, and the same about x and y.
    let [jx, jy, jz] = v.inertia;
    let axes = [
        ("J_x", jx, "J_y + J_z", jy + jz),
        ("J_y", jy, "J_x + J_z", jx + jz),
        ("J_z", jz, "J_x + J_y", jx + jy),
    ];
    if let Some((axis, j, others, sum)) = axes.into_iter().find(|&(_, j, _, sum)| j > sum * (1.0 + 1e-9)) {
        if !v.accept_impossible_inertia {
            return Err(file.error(
                "inertia",
                format!(
                    "{axis} = {} kg m² is more than {others} = {} kg m², and no rigid body has such an inertia \
                     (each principal moment is at most the sum of the other two); check the order [J_x, J_y, J_z] and \
                     the unit (kg m²), or, to fly it anyway as the course's vehicle does, set \
                     accept_impossible_inertia = true",
                    shown(j),
                    shown(sum)
                ),
            ));
        }
    }
    if v.arm_length < MIN_ARM_LENGTH {
        return Err(file.error(
            "arm_length",
            format!(
                "expected an arm length in m of at least {MIN_ARM_LENGTH} (centre of mass to a rotor's axis), found {}: \
                 is it in another unit?",
                shown(v.arm_length)
            ),
        ));
    }
    if let Some(w) = v.max_rotor_speed {
        positive("max_rotor_speed", w, "a rotor speed limit in rad/s")?;
        // Issue 30, class 4: a vehicle its rotors cannot hold up was flown and fell for kilometres
        // ("completed"); with four rotors at the limit it must at least hover.
        let (full, weight) = (4.0 * v.thrust_coefficient * w * w, v.mass * v.gravity);
        if full <= weight {
            return Err(file.error(
                "mass",
                format!(
                    "expected a vehicle its rotors can hold up: at max_rotor_speed = {} rad/s the four give {} N, \
                     no more than its weight m g = {} N; check the mass (kg), thrust_coefficient (N s²) and \
                     max_rotor_speed (rad/s)",
                    shown(w),
                    shown(full),
                    shown(weight)
                ),
            ));
        }
    }
    if let Some(d) = &v.quadratic_drag {
        non_negative("quadratic_drag.air_density", d.air_density, "an air density in kg/m³")?;
        non_negative("quadratic_drag.drag_coefficient", d.drag_coefficient, "a drag coefficient")?;
        non_negative("quadratic_drag.reference_area", d.reference_area, "a reference area in m²")?;
    }
    if v.rotor.len() != 4 {
        return Err(file.error(
            "rotor",
            format!("expected exactly four [[rotor]] entries (a quadrotor), found {}", v.rotor.len()),
        ));
    }
    for (i, r) in v.rotor.iter().enumerate() {
        require_finite(file, &format!("rotor[{i}].arm_angle"), r.arm_angle)?;
    }
    Ok(())
}
