//! The flight plan flown the way report §7.1 flew its maze: the Crazyflie's onboard position
//! controller given each position setpoint, here the ported firmware (position PIDs at 100 Hz,
//! attitude and rate PIDs at 500 Hz) flying the simulated aircraft.

use nalgebra::SVector;

use super::FirmwareGains;
use super::controller::FirmwareState;
use super::flight::{FirmwareFlight, fly_plan};
use super::motors::Motors;
use super::position::PositionMode;
use crate::hardware::flight_plan::FlightPlan;
use crate::hardware::thrust_map::FirmwareMap;
use crate::model::{EulerState, Vehicle};
use crate::sim::{Controller, SimulationError};

/// The firmware given position setpoints: the plan's reference, the motors off at touchdown.
struct OnboardPosition<'a> {
    firmware: PositionMode,
    motors: Motors<'a>,
    plan: &'a FlightPlan,
}

impl Controller<12, 4, 4> for OnboardPosition<'_> {
    fn update(&mut self, t: f64, x: &EulerState, reference: &SVector<f64, 4>, _dt: f64) -> SVector<f64, 4> {
        let target = [reference[0] as f32, reference[1] as f32, reference[2] as f32];
        let landed = self.plan.touched_down(t, x[2]);
        let control = self.firmware.tick(
            target,
            reference[3].to_degrees() as f32,
            landed,
            &FirmwareState::from_ours(x),
        );
        self.motors.drive(&control)
    }

    fn tracked(&self, x: &EulerState) -> SVector<f64, 4> {
        SVector::<f64, 4>::new(x[0], x[1], x[2], x[8])
    }

    fn tracked_names(&self) -> [&'static str; 4] {
        ["x", "y", "z", "ψ"]
    }
}

/// Flies `plan` on `vehicle` from the floor with the ported firmware's position controller
/// given the plan's reference as position setpoints (and yaw angle), at its own rates.
pub fn onboard_position_flight(
    vehicle: &Vehicle,
    map: FirmwareMap,
    firmware: &FirmwareGains,
    plan: &FlightPlan,
) -> Result<FirmwareFlight, SimulationError> {
    let mut controller = OnboardPosition {
        firmware: PositionMode::new(firmware),
        motors: Motors::new(map, vehicle, firmware),
        plan,
    };
    let (run, touchdown) = fly_plan(&mut controller, vehicle, firmware, plan)?;
    // The position setpoints are sent at the controller's own rate: no setpoint rate of ours.
    Ok(FirmwareFlight::record(run, touchdown, plan, firmware.rates.position as f64, firmware))
}
