//! The flight plan flown the way report §7.1 flew its maze: the Crazyflie's onboard position
//! controller given each position setpoint, here the ported firmware (position PIDs at 100 Hz,
//! attitude and rate PIDs at 500 Hz) flying the simulated aircraft.

use nalgebra::SVector;

use super::FirmwareGains;
use super::controller::{AttitudeDemand, FirmwareState, LegacyPidController, YawSetpoint};
use super::flight::{FirmwareFlight, lag_step, lagged};
use super::motors::{legacy_motor_pwm, rotor_speeds};
use super::position::{PositionOutput, PositionPidController};
use crate::control::flight::TILT_BOUND;
use crate::hardware::flight_plan::{FlightPlan, PlanWatch};
use crate::hardware::thrust_map::FirmwareMap;
use crate::model::{EulerModel, EulerState, Vehicle};
use crate::sim::{Bounds, Controller, Integrator, LoopSettings, SimulationError, run_closed_loop};

/// The firmware given position setpoints: the plan's reference, the motors off at touchdown.
struct OnboardPosition<'a> {
    attitude: LegacyPidController,
    position: PositionPidController,
    /// Attitude ticks per position tick.
    every: u64,
    ticks: u64,
    output: PositionOutput,
    plan: &'a FlightPlan,
    vehicle: &'a Vehicle,
    map: FirmwareMap,
    speeds: Option<[f64; 4]>,
    lag_step: f64,
}

impl Controller<12, 4, 4> for OnboardPosition<'_> {
    fn update(&mut self, t: f64, x: &EulerState, reference: &SVector<f64, 4>, _dt: f64) -> SVector<f64, 4> {
        let state = FirmwareState::from_ours(x);
        let landed = self.plan.touched_down(t, x[2]);
        if self.ticks == 0 || landed {
            // controllerPidReinitialize resets the position PIDs too (the first tick's mode
            // change, and every zero-thrust tick).
            self.position.reset(&state);
        }
        if self.ticks % self.every == 0 {
            let target = [reference[0] as f32, reference[1] as f32, reference[2] as f32];
            self.output = self.position.update(target, &state);
        }
        self.ticks += 1;
        let demand = AttitudeDemand {
            roll: self.output.roll,
            pitch: self.output.pitch,
            yaw: YawSetpoint::Angle(reference[3].to_degrees() as f32),
            thrust: if landed { 0.0 } else { self.output.thrust },
        };
        let control = self.attitude.attitude_tick(&demand, &state);
        let target = rotor_speeds(&legacy_motor_pwm(&control), &self.map, self.vehicle);
        let speeds = lagged(self.speeds, target, self.lag_step);
        self.speeds = Some(speeds);
        SVector::<f64, 4>::from(speeds)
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
    let period = 1.0 / firmware.rates.attitude as f64;
    let mut controller = OnboardPosition {
        attitude: LegacyPidController::new(
            &firmware.attitude_pid,
            &firmware.rate_pid,
            firmware.rates.attitude,
        ),
        position: PositionPidController::new(
            firmware.position_pid,
            firmware.velocity_pid,
            firmware.rates.position,
        ),
        every: (firmware.rates.attitude / firmware.rates.position).round() as u64,
        ticks: 0,
        output: PositionOutput { roll: 0.0, pitch: 0.0, thrust: 0.0 },
        plan,
        vehicle,
        map,
        speeds: None,
        lag_step: lag_step(firmware),
    };
    let mut x0 = EulerState::zeros();
    x0.fixed_rows_mut::<3>(0).copy_from_slice(&plan.take_off());
    x0[8] = plan.initial_yaw;
    let settings = LoopSettings {
        horizon: plan.deadline(),
        control_period: period,
        integrator: Integrator::Rk4 { step: period },
        log_every: 5,
    };
    let mut watch = PlanWatch::new(plan);
    let tilt = |name: &str, index| Bounds { channel: name.into(), index, min: -TILT_BOUND, max: TILT_BOUND };
    let (mut roll, mut pitch) = (tilt("φ", 6), tilt("θ", 7));
    let reference = |t: f64| plan.reference(t);
    let run = run_closed_loop(
        &EulerModel { vehicle },
        &mut controller,
        &reference,
        x0,
        settings,
        &mut [&mut watch, &mut roll, &mut pitch],
    )?;
    // The position setpoints are sent at the controller's own rate: no setpoint rate of ours.
    Ok(FirmwareFlight::record(
        run,
        watch.touchdown.map(|(t, _)| t),
        plan,
        firmware.rates.position as f64,
        firmware,
    ))
}
