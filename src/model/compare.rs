//! How far apart two runs are, sample by sample: positions, attitudes, body rates (the
//! open-loop and hover pages compare forms, integrators and the linear model with it).

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

use super::dynamics::Sample;
use super::simulate::Run;
use crate::rotation::{Quat, orientation_distance};

/// Largest differences between two runs over their common samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Difference {
    /// max ‖Δp‖ [m]
    pub position: f64,
    /// max angle between the two attitudes [rad]
    pub attitude: f64,
    /// max ‖Δω‖ [rad/s]
    pub body_rate: f64,
    /// The largest ‖p‖, ‖ω‖ over the first run: the scale the differences compare to.
    pub position_scale: f64,
    /// The largest ‖ω‖ over the first run [rad/s].
    pub body_rate_scale: f64,
    /// How many sample pairs were compared (the shorter run's length).
    pub samples_compared: usize,
}

/// The attitude of a sample as a rotation matrix.
pub fn rotation(s: &Sample) -> Matrix3<f64> {
    let [w, x, y, z] = s.quaternion;
    Quat { w, x, y, z }.to_matrix()
}

/// Compares two runs sample by sample (up to the shorter one).
pub fn difference(a: &Run, b: &Run) -> Difference {
    let mut d = Difference {
        position: 0.0,
        attitude: 0.0,
        body_rate: 0.0,
        position_scale: 0.0,
        body_rate_scale: 0.0,
        samples_compared: 0,
    };
    for (x, y) in a.samples.iter().zip(&b.samples) {
        d.position = d.position.max((Vector3::from(x.position) - Vector3::from(y.position)).norm());
        d.attitude = d.attitude.max(orientation_distance(&rotation(x), &rotation(y)));
        d.body_rate = d.body_rate.max((Vector3::from(x.body_rate) - Vector3::from(y.body_rate)).norm());
        d.position_scale = d.position_scale.max(Vector3::from(x.position).norm());
        d.body_rate_scale = d.body_rate_scale.max(Vector3::from(x.body_rate).norm());
        d.samples_compared += 1;
    }
    d
}
