//! The report's §7.2 position gains and the cascade that flies them: the acceptance tests (§7.2),
//! the flight through the hoops (§7.3) and the pilot of the dry run and the onboard comparison
//! share it.

use serde::{Deserialize, Serialize};

use crate::control::AttitudeSettings;
use crate::control::pid::{PidGains, PidSettings};
use crate::control::position::PositionController;
use crate::control::spec::{PidSpec, attitude_settings};
use crate::mission::tracking::Tracker;
use crate::model::Vehicle;
use crate::trajectory::PiecewiseTrajectory;

/// `[gains]`: the report's (12a)–(12c), diagonal entries for x, y, z.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReportGains {
    /// K_p diagonal: x, y [rad of tilt per m], z [N per m].
    pub kp: [f64; 3],
    /// K_d diagonal: x, y [rad per m/s], z [N per m/s].
    pub kd: [f64; 3],
    /// K_i diagonal: x, y [rad per m s], z [N per m s].
    pub ki: [f64; 3],
}

fn settings(g: PidGains) -> PidSettings {
    PidSettings { gains: g, derivative_of: Default::default(), output_limit: None, derivative_filter: 0.0 }
}

/// The report's §7.2 position gains as our cascade runs them, with the inner attitude loop:
/// tilt gains (x, y) times g, and thrust gains (z) over m, since our cascade's PIDs output
/// accelerations. The acceptance tests and the hoops flight (§7.3) both fly with it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReportCascade {
    /// x: accelerations [m/s²] per m, per (m/s), per (m s).
    pub x: PidGains,
    /// y.
    pub y: PidGains,
    /// z.
    pub z: PidGains,
    /// The inner attitude loop, with the z PID as its altitude loop.
    pub attitude: AttitudeSettings,
}

impl ReportCascade {
    /// The gains of `gains` and the inner loop `attitude` for `vehicle`.
    pub fn new(vehicle: &Vehicle, gains: &ReportGains, attitude: &PidSpec) -> Self {
        let (g, m) = (vehicle.gravity, vehicle.mass);
        let axis = |a: usize, factor: f64| {
            PidGains::new(gains.kp[a] * factor, gains.ki[a] * factor, gains.kd[a] * factor)
        };
        let (x, y, z) = (axis(0, g), axis(1, g), axis(2, 1.0 / m));
        let altitude = PidSpec {
            kp: z.kp,
            ki: z.ki,
            kd: z.kd,
            derivative_of: Default::default(),
            output_limit: None,
            derivative_filter: None,
        };
        Self { x, y, z, attitude: attitude_settings(attitude, &altitude) }
    }

    /// The cascade that flies to a position reference (the report's Simulink model).
    pub fn controller<'a>(&self, vehicle: &'a Vehicle) -> PositionController<'a> {
        PositionController::with_axes(vehicle, settings(self.x), settings(self.y), self.attitude)
    }

    /// The same gains tracking `trajectory` with its velocity and acceleration fed forward.
    pub fn tracker<'a>(&self, vehicle: &'a Vehicle, trajectory: &'a PiecewiseTrajectory) -> Tracker<'a> {
        Tracker::with_settings(vehicle, [self.x, self.y, self.z].map(settings), self.attitude, trajectory)
    }
}
