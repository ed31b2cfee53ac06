//! One step of the ported firmware controller, for the independent cross-check
//! (`tests/casadi/test_firmware.py`): the report aircraft hovering in the air, given one legacy
//! setpoint held from t = 0, flown by the firmware's attitude and rate PIDs alone.

use nalgebra::SVector;
use serde::Serialize;

use super::FirmwareGains;
use super::controller::{FirmwareState, LegacyPidController};
use super::motors::{legacy_motor_pwm, rotor_speeds};
use crate::hardware::thrust_map::FirmwareMap;
use crate::hardware::wire::FirmwareSetpoint;
use crate::model::{EulerModel, EulerState, Vehicle};
use crate::sim::{ClosedLoopRun, Controller, Integrator, LoopSettings, SimulationError, run_closed_loop};

/// The firmware holding one setpoint, with the motors' lag.
pub struct HeldSetpoint<'a> {
    firmware: LegacyPidController,
    setpoint: FirmwareSetpoint,
    map: FirmwareMap,
    vehicle: &'a Vehicle,
    speeds: Option<[f64; 4]>,
    lag_step: f64,
}

impl<'a> HeldSetpoint<'a> {
    /// The firmware of `gains` holding `setpoint` on `vehicle`, its rotors through `map`.
    pub fn new(
        gains: &FirmwareGains,
        setpoint: FirmwareSetpoint,
        map: FirmwareMap,
        vehicle: &'a Vehicle,
    ) -> Self {
        Self {
            firmware: LegacyPidController::new(&gains.attitude_pid, &gains.rate_pid, gains.rates.attitude),
            setpoint,
            map,
            vehicle,
            speeds: None,
            lag_step: super::flight::lag_step(gains),
        }
    }
}

impl Controller<12, 4, 4> for HeldSetpoint<'_> {
    fn update(&mut self, _t: f64, x: &EulerState, _r: &SVector<f64, 4>, _dt: f64) -> SVector<f64, 4> {
        let control = self.firmware.update(&self.setpoint, &FirmwareState::from_ours(x));
        let target = rotor_speeds(&legacy_motor_pwm(&control), &self.map, self.vehicle);
        let speeds = super::flight::lagged(self.speeds, target, self.lag_step);
        self.speeds = Some(speeds);
        SVector::<f64, 4>::from(speeds)
    }

    fn tracked(&self, x: &EulerState) -> SVector<f64, 4> {
        SVector::<f64, 4>::new(x[6], x[7], x[8], x[2])
    }

    fn tracked_names(&self) -> [&'static str; 4] {
        ["φ", "θ", "ψ", "z"]
    }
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
    let period = 1.0 / gains.rates.attitude as f64;
    let mut controller = HeldSetpoint::new(gains, setpoint, map, vehicle);
    let mut x0 = EulerState::zeros();
    x0.fixed_rows_mut::<3>(0).copy_from_slice(&start);
    let settings = LoopSettings {
        horizon: duration,
        control_period: period,
        integrator: Integrator::Rk4 { step: period },
        log_every: (0.01 / period).round() as usize,
    };
    let run = run_closed_loop(
        &EulerModel { vehicle },
        &mut controller,
        &|_t: f64| SVector::<f64, 4>::zeros(),
        x0,
        settings,
        &mut [],
    )?;
    Ok(FirmwareStep { setpoint, duration, start, run })
}

/// The firmware given one position setpoint (x, y, z [m], yaw 0), with the motors' lag.
struct HeldPosition<'a> {
    attitude: LegacyPidController,
    position: super::position::PositionPidController,
    every: u64,
    ticks: u64,
    output: super::position::PositionOutput,
    target: [f32; 3],
    map: FirmwareMap,
    vehicle: &'a Vehicle,
    speeds: Option<[f64; 4]>,
    lag_step: f64,
}

impl Controller<12, 4, 4> for HeldPosition<'_> {
    fn update(&mut self, _t: f64, x: &EulerState, _r: &SVector<f64, 4>, _dt: f64) -> SVector<f64, 4> {
        use super::controller::{AttitudeDemand, YawSetpoint};
        let state = FirmwareState::from_ours(x);
        if self.ticks == 0 {
            self.position.reset(&state);
        }
        if self.ticks % self.every == 0 {
            self.output = self.position.update(self.target, &state);
        }
        self.ticks += 1;
        let demand = AttitudeDemand {
            roll: self.output.roll,
            pitch: self.output.pitch,
            yaw: YawSetpoint::Angle(0.0),
            thrust: self.output.thrust,
        };
        let control = self.attitude.attitude_tick(&demand, &state);
        let target = rotor_speeds(&legacy_motor_pwm(&control), &self.map, self.vehicle);
        let speeds = super::flight::lagged(self.speeds, target, self.lag_step);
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
    let period = 1.0 / gains.rates.attitude as f64;
    let mut controller = HeldPosition {
        attitude: LegacyPidController::new(&gains.attitude_pid, &gains.rate_pid, gains.rates.attitude),
        position: super::position::PositionPidController::new(
            gains.position_pid,
            gains.velocity_pid,
            gains.rates.position,
        ),
        every: (gains.rates.attitude / gains.rates.position).round() as u64,
        ticks: 0,
        output: super::position::PositionOutput { roll: 0.0, pitch: 0.0, thrust: 0.0 },
        target: target.map(|v| v as f32),
        map,
        vehicle,
        speeds: None,
        lag_step: super::flight::lag_step(gains),
    };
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
        &mut controller,
        &|_t: f64| SVector::<f64, 4>::zeros(),
        x0,
        settings,
        &mut [],
    )
}
