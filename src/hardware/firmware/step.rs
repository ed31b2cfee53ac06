//! Steps of the ported firmware controller, for the independent cross-check
//! (`tests/casadi/test_firmware.py`): the report aircraft at rest in the air, given one legacy
//! setpoint, or one position setpoint, held from t = 0.

use nalgebra::SVector;
use serde::Serialize;

use super::FirmwareGains;
use super::controller::{FirmwareState, LegacyPidController};
use super::motors::Motors;
use super::position::PositionMode;
use crate::hardware::thrust_map::FirmwareMap;
use crate::hardware::wire::FirmwareSetpoint;
use crate::model::{EulerModel, EulerState, Vehicle};
use crate::sim::{ClosedLoopRun, Controller, Integrator, LoopSettings, SimulationError, run_closed_loop};

/// What the firmware is held to.
enum Held {
    /// A legacy setpoint.
    Attitude(Box<LegacyPidController>, FirmwareSetpoint),
    /// A position setpoint [m], yaw 0.
    Position(Box<PositionMode>, [f32; 3]),
}

/// The firmware holding one setpoint, with the motors' lag.
struct HeldSetpoint<'a> {
    held: Held,
    motors: Motors<'a>,
}

impl Controller<12, 4, 4> for HeldSetpoint<'_> {
    fn update(&mut self, _t: f64, x: &EulerState, _r: &SVector<f64, 4>, _dt: f64) -> SVector<f64, 4> {
        let state = FirmwareState::from_ours(x);
        let control = match &mut self.held {
            Held::Attitude(firmware, setpoint) => firmware.update(setpoint, &state),
            Held::Position(firmware, target) => firmware.tick(*target, 0.0, false, &state),
        };
        self.motors.drive(&control)
    }

    fn tracked(&self, x: &EulerState) -> SVector<f64, 4> {
        SVector::<f64, 4>::new(x[0], x[1], x[2], x[8])
    }

    fn tracked_names(&self) -> [&'static str; 4] {
        ["x", "y", "z", "ψ"]
    }
}

/// Flies `controller` from rest at `start` for `duration` seconds, stepping at the firmware's
/// attitude rate and logging every 10 ms.
fn hold(
    controller: &mut HeldSetpoint,
    vehicle: &Vehicle,
    gains: &FirmwareGains,
    start: [f64; 3],
    duration: f64,
) -> Result<ClosedLoopRun, SimulationError> {
    let period = 1.0 / gains.rates.attitude as f64;
    let mut x0 = EulerState::zeros();
    x0.fixed_rows_mut::<3>(0).copy_from_slice(&start);
    let settings = LoopSettings {
        horizon: duration,
        control_period: period,
        integrator: Integrator::Rk4 { step: period },
        log_every: (0.01 / period).round() as usize,
    };
    run_closed_loop(
        &EulerModel { vehicle },
        controller,
        &|_t: f64| SVector::<f64, 4>::zeros(),
        x0,
        settings,
        &mut [],
    )
}

/// The step the cross-check re-simulates: its setpoint and the flight.
#[derive(Debug, Clone, Serialize)]
pub struct FirmwareStep {
    /// The setpoint held, as the firmware's controller holds it after `crtp_commander_rpyt.c`'s
    /// decode: degrees, legacy pitch (nose up), `attitudeRate.yaw` (counter-clockwise, already
    /// inverted from the packet's), PWM thrust.
    pub setpoint: FirmwareSetpoint,
    /// [s]
    pub duration: f64,
    /// Where the aircraft starts [m] (at rest, level, yaw 0).
    pub start: [f64; 3],
    /// The flight, logged every 10 ms.
    #[serde(skip)]
    pub run: ClosedLoopRun,
}

/// Flies `setpoint` from rest at `start` for `duration` seconds, the simulation stepping at the
/// firmware's attitude rate.
pub fn firmware_step(
    vehicle: &Vehicle,
    map: FirmwareMap,
    gains: &FirmwareGains,
    setpoint: FirmwareSetpoint,
    start: [f64; 3],
    duration: f64,
) -> Result<FirmwareStep, SimulationError> {
    let firmware = LegacyPidController::new(&gains.attitude_pid, &gains.rate_pid, gains.rates.attitude);
    let mut controller = HeldSetpoint {
        held: Held::Attitude(Box::new(firmware), setpoint),
        motors: Motors::new(map, vehicle, gains),
    };
    let run = hold(&mut controller, vehicle, gains, start, duration)?;
    Ok(FirmwareStep { setpoint, duration, start, run })
}

/// Flies a position setpoint `target` [m] (yaw 0) from rest at `start` for `duration` seconds
/// with the firmware's position controller at its rate and the attitude part at its own.
pub fn firmware_position_step(
    vehicle: &Vehicle,
    map: FirmwareMap,
    gains: &FirmwareGains,
    target: [f64; 3],
    start: [f64; 3],
    duration: f64,
) -> Result<ClosedLoopRun, SimulationError> {
    let held = Held::Position(Box::new(PositionMode::new(gains)), target.map(|v| v as f32));
    let mut controller = HeldSetpoint { held, motors: Motors::new(map, vehicle, gains) };
    hold(&mut controller, vehicle, gains, start, duration)
}
