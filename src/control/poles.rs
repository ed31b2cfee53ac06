//! The closed loop in continuous time, for its poles: the plant's 12 states and the PIDs'
//! integrals as one autonomous dynamics ẋ = f(x), linearized at hover by the sim core's
//! numerical Jacobian. Without the controller's sampling, output limits and derivative filter
//! (none is active at hover), this is the loop the sampled runs approximate.
//!
//! ```text
//! state: [p, ṗ, Θ, ω] (12), ∫e_φ, ∫e_θ, ∫e_ψ, ∫e_z, and with the position loop ∫e_x, ∫e_y
//! ```

use nalgebra::{DMatrix, SVector, Vector3};
use serde::Serialize;

use super::attitude::AttitudeSettings;
use super::flight::ModelKind;
use super::pid::PidSettings;
use crate::model::{EulerModel, LinearModel, RotorSpeeds, Vehicle, thrust_direction_and_euler_rates};
use crate::sim::linearize::{eigenvalue_disagreement, jacobian_scaled};
use crate::sim::{Dynamics, Eigenvalue, eigenvalues};

/// 12 plant states and 6 integrals.
const STATES: usize = 18;

/// The closed loop of §3.1 (attitude + altitude), or §3.3 with `horizontal` set, at reference 0.
/// Every derivative is taken on the measured rate: for the attitude loop alone that is also the
/// derivative on the error (its reference is constant); with the position loop, an attitude
/// derivative on the error would need the tilt reference's rate, which this loop leaves out.
#[derive(Debug, Clone)]
pub struct ContinuousLoop<'a> {
    /// The vehicle flown.
    pub vehicle: &'a Vehicle,
    /// The plant: linear or nonlinear model at hover.
    pub model: ModelKind,
    /// The attitude and altitude loops' settings.
    pub attitude: AttitudeSettings,
    /// The x and y loops' settings (§3.3); `None`: the attitude loop alone (§3.1).
    pub horizontal: Option<PidSettings>,
}

/// u = K_p e + K_i ∫e − K_d ẏ with e = −y (reference 0).
fn pid(s: &PidSettings, measured: f64, integral: f64, rate: f64) -> f64 {
    s.gains.kp * -measured + s.gains.ki * integral - s.gains.kd * rate
}

/// (φ*, θ*) of the position loop (as in [`PositionController`](super::PositionController)).
fn tilt_references(h: &PidSettings, x: &SVector<f64, STATES>, g: f64) -> (f64, f64) {
    let ax = pid(h, x[0], x[16], x[3]);
    let ay = pid(h, x[1], x[17], x[4]);
    let (s, c) = x[8].sin_cos();
    (-(-s * ax + c * ay) / g, (c * ax + s * ay) / g)
}

impl ContinuousLoop<'_> {
    fn rotor_speeds(&self, x: &SVector<f64, STATES>) -> RotorSpeeds {
        let v = self.vehicle;
        let a = &self.attitude;
        let (mut roll_ref, mut pitch_ref) = (0.0, 0.0);
        if let Some(h) = &self.horizontal {
            (roll_ref, pitch_ref) = tilt_references(h, x, v.gravity);
        }
        let euler = Vector3::new(x[6], x[7], x[8]);
        let (_, rates) = thrust_direction_and_euler_rates(&euler, &Vector3::new(x[9], x[10], x[11]));
        let accel = [
            pid(&a.roll, x[6] - roll_ref, x[12], rates[0]),
            pid(&a.pitch, x[7] - pitch_ref, x[13], rates[1]),
            pid(&a.yaw, x[8], x[14], rates[2]),
        ];
        let a_z = pid(&a.altitude, x[2], x[15], x[5]);
        let thrust = v.mass * (v.gravity + a_z) / (x[6].cos() * x[7].cos());
        let torque = Vector3::new(v.inertia[0] * accel[0], v.inertia[1] * accel[1], v.inertia[2] * accel[2]);
        RotorSpeeds::from(v.allocate(thrust, &torque).rotor_speeds)
    }

    fn errors(&self, x: &SVector<f64, STATES>) -> [f64; 6] {
        let (mut roll_ref, mut pitch_ref, mut ex, mut ey) = (0.0, 0.0, 0.0, 0.0);
        if let Some(h) = &self.horizontal {
            (roll_ref, pitch_ref) = tilt_references(h, x, self.vehicle.gravity);
            (ex, ey) = (-x[0], -x[1]);
        }
        [roll_ref - x[6], pitch_ref - x[7], -x[8], -x[2], ex, ey]
    }
}

impl Dynamics<STATES, 0> for ContinuousLoop<'_> {
    fn derivative(&self, t: f64, x: &SVector<f64, STATES>, _u: &SVector<f64, 0>) -> SVector<f64, STATES> {
        let plant = x.fixed_rows::<12>(0).into_owned();
        let speeds = self.rotor_speeds(x);
        let d = match self.model {
            ModelKind::Linear => LinearModel::new(self.vehicle).derivative(t, &plant, &speeds),
            ModelKind::Nonlinear => EulerModel { vehicle: self.vehicle }.derivative(t, &plant, &speeds),
        };
        let mut out = SVector::<f64, STATES>::zeros();
        out.fixed_rows_mut::<12>(0).copy_from(&d);
        for (i, e) in self.errors(x).into_iter().enumerate() {
            out[12 + i] = e;
        }
        out
    }
    fn state_names(&self) -> [&'static str; STATES] {
        [
            "x", "y", "z", "vx", "vy", "vz", "φ", "θ", "ψ", "ωx", "ωy", "ωz", "∫e_φ", "∫e_θ", "∫e_ψ", "∫e_z",
            "∫e_x", "∫e_y",
        ]
    }
    fn input_names(&self) -> [&'static str; 0] {
        []
    }
    fn name(&self) -> &'static str {
        "closed loop at hover (continuous time)"
    }
}

/// The poles of a closed loop at hover.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Poles {
    /// The plant the poles are of.
    pub model: ModelKind,
    /// Whether the x and y loops are closed too (§3.3).
    pub with_position_loop: bool,
    /// Sorted by real part, largest first.
    pub poles: Vec<Eigenvalue>,
    /// How far these poles move [1/s] when the Jacobian's difference steps are ten times longer
    /// (or, if that iteration does not converge, ten times shorter) ([`eigenvalue_disagreement`]):
    /// the poles' numerical resolution; infinite when no second set converged.
    #[serde(skip)]
    pub disagreement: f64,
}

/// The largest [`Poles::disagreement`] [1/s] with which the poles are printed: half a unit of
/// the table's fourth decimal. Beyond it (at K_p of about 1e7 and more) the differences, not the
/// loop, decide the digits (issue 30, class 4: at K_p = 1e12 poles of 4.8e5i were printed where
/// 1e6i is right).
pub const POLE_RESOLUTION: f64 = 5e-5;

// ANCHOR: closed_loop_poles
/// The poles of the continuous closed loop at hover: the eigenvalues of ∂f/∂x. Without the
/// position loop, the states it would close (x, y and their integrals) are left out.
pub fn closed_loop_poles(closed_loop: &ContinuousLoop) -> Poles {
    let with_position_loop = closed_loop.horizontal.is_some();
    let keep: Vec<usize> =
        (0..STATES).filter(|&i| with_position_loop || ![0, 1, 3, 4, 16, 17].contains(&i)).collect();
    let poles_at = |scale: f64| {
        let a = jacobian_scaled(
            |x| closed_loop.derivative(0.0, x, &SVector::<f64, 0>::zeros()),
            &SVector::zeros(),
            scale,
        );
        eigenvalues(&DMatrix::from_fn(keep.len(), keep.len(), |i, j| a[(keep[i], keep[j])]))
    };
    // The second Jacobian at ten times the step, or, where its iteration does not converge
    // (nalgebra's QR has no exceptional shifts), at a tenth of it. Poles whose iteration does not
    // converge at all are as unresolved as poles that move.
    let (poles, disagreement) = match poles_at(1.0) {
        Some(p) => {
            let d = [10.0, 0.1]
                .into_iter()
                .find_map(poles_at)
                .map_or(f64::INFINITY, |q| eigenvalue_disagreement(&p, &q));
            (p, d)
        }
        None => (Vec::new(), f64::INFINITY),
    };
    Poles { model: closed_loop.model, with_position_loop, poles, disagreement }
}
// ANCHOR_END: closed_loop_poles
