//! The pilot that flies a Crazyflie with our controllers: the cascade's position loop gives the
//! tilt, a z PID the thrust, and [`to_setpoint`] turns them into the setpoint the aircraft takes.
//! It is the same code whether the state comes from the simulator (the dry run, and the tests)
//! or from the aircraft's own estimate over the radio (`examples/crazyflie.rs`).

use nalgebra::SVector;
use serde::Serialize;

use super::acceptance::{AcceptanceProblem, ReportCascade};
use super::mocap::Waypoint;
use super::setpoint::{AttitudeCommand, CrazyflieSetpoint, SetpointLimits, to_setpoint};
use super::thrust_map::{FirmwareMap, PWM_FULL};
use crate::control::flight::{ModelKind, fly};
use crate::control::pid::{Pid, PidGains, PidSettings};
use crate::control::position::PositionController;
use crate::model::{EulerState, Vehicle};
use crate::sim::SimulationError;

/// Limits of every setpoint the pilot sends: the firmware's own position loop limits its tilt
/// to 20° (`rLimit`, `pLimit` in position_controller_pid.c).
pub const LIMITS: SetpointLimits = SetpointLimits { max_tilt: 20.0, max_yaw_rate: 200.0 };
/// Yaw-rate command per radian of yaw error [1/s]: the setpoint takes a rate, our references an angle.
pub const YAW_GAIN: f64 = 2.0;

fn pid(g: PidGains) -> PidSettings {
    PidSettings { gains: g, derivative_of: Default::default(), output_limit: None, derivative_filter: 0.0 }
}

/// The x and y loops with their output limited to the acceleration of the largest tilt sent, so
/// that the simulated flight and the setpoints agree (the setpoint's own clamp never acts).
fn horizontal(g: PidGains, gravity: f64) -> PidSettings {
    PidSettings { output_limit: Some(gravity * LIMITS.max_tilt.to_radians()), ..pid(g) }
}

/// The position loops with their state, and the thrust map they send through.
pub struct Pilot<'a> {
    position: PositionController<'a>,
    z: Pid,
    vehicle: &'a Vehicle,
    map: FirmwareMap,
}

impl<'a> Pilot<'a> {
    /// A pilot with the acceptance file's gains (read as there: tilt per metre for x, y;
    /// thrust per metre for z), sending thrust through Bitcraze's map `map`.
    pub fn new(vehicle: &'a Vehicle, problem: &AcceptanceProblem, map: FirmwareMap) -> Self {
        let ReportCascade { x, y, z, attitude: inner } =
            ReportCascade::new(vehicle, &problem.gains, &problem.attitude);
        let g = vehicle.gravity;
        Self {
            position: PositionController::with_axes(vehicle, horizontal(x, g), horizontal(y, g), inner),
            z: Pid::new(pid(z)),
            vehicle,
            map,
        }
    }

    /// The setpoint for state `x` and reference (x*, y*, z*, ψ*), `dt` after the last one.
    pub fn setpoint(&mut self, x: &EulerState, reference: &SVector<f64, 4>, dt: f64) -> CrazyflieSetpoint {
        let attitude = self.position.attitude_reference(x, reference, dt);
        let a_z = self.z.update(reference[2] - x[2], x[5], dt);
        let v = self.vehicle;
        let tilt = (x[6].cos() * x[7].cos()).max(0.1);
        let thrust = v.mass * (v.gravity + a_z) / tilt;
        let yaw_error = (reference[3] - x[8] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        let command =
            AttitudeCommand { roll: attitude[0], pitch: attitude[1], yaw_rate: YAW_GAIN * yaw_error, thrust };
        let map = self.map;
        to_setpoint(&command, &LIMITS, |t| map.pwm_for(t).unwrap_or(if t > 0.0 { PWM_FULL } else { 0.0 }))
    }
}

/// Our state from the Crazyflie's estimate (`stateEstimate.*`: metres, m/s, degrees). Its
/// `pitch` is logged in the legacy convention, nose up positive (as the setpoint's): θ = −pitch.
pub fn state_from_estimate(
    position: [f64; 3],
    velocity: [f64; 3],
    roll: f64,
    pitch: f64,
    yaw: f64,
) -> EulerState {
    let mut x = EulerState::zeros();
    for a in 0..3 {
        x[a] = position[a];
        x[3 + a] = velocity[a];
    }
    x[6] = roll.to_radians();
    x[7] = -pitch.to_radians();
    x[8] = yaw.to_radians();
    x
}

/// One setpoint of a flight, and when it is sent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TimedSetpoint {
    /// [s] from the start.
    pub time: f64,
    /// The waypoint being flown to.
    pub waypoint: usize,
    /// The setpoint.
    pub setpoint: CrazyflieSetpoint,
}

/// The reference of a route flown waypoint by waypoint, each held for `segment` seconds.
pub fn route_reference(route: &[Waypoint], segment: f64) -> impl Fn(f64) -> SVector<f64, 4> + '_ {
    move |t| {
        let k = ((t / segment).floor().max(0.0) as usize).min(route.len().saturating_sub(1));
        let p = route[k].position;
        SVector::<f64, 4>::new(p[0], p[1], p[2], 0.0)
    }
}

// ANCHOR: dry_run
/// The dry run: flies `route` on the simulated `vehicle` (nonlinear model, our cascade, the
/// acceptance file's gains) from its first waypoint's ground, and returns the setpoints the pilot
/// would send at `rate` [Hz], computed from the simulated state.
pub fn dry_run(
    vehicle: &Vehicle,
    problem: &AcceptanceProblem,
    map: FirmwareMap,
    route: &[Waypoint],
    segment: f64,
    rate: f64,
) -> Result<Vec<TimedSetpoint>, SimulationError> {
    let reference = route_reference(route, segment);
    let ReportCascade { x, y, attitude: inner, .. } =
        ReportCascade::new(vehicle, &problem.gains, &problem.attitude);
    let mut controller = PositionController::with_axes(
        vehicle,
        horizontal(x, vehicle.gravity),
        horizontal(y, vehicle.gravity),
        inner,
    );
    let mut x0 = EulerState::zeros();
    if let Some(first) = route.first() {
        x0[0] = first.position[0];
        x0[1] = first.position[1];
    }
    let mut settings = problem.flight.settings();
    settings.horizon = segment * route.len() as f64;
    let run = fly(ModelKind::Nonlinear, vehicle, &mut controller, &reference, x0, settings)?;
    let mut pilot = Pilot::new(vehicle, problem, map);
    let columns: Vec<usize> =
        crate::model::dynamics::EULER_STATE_NAMES.iter().filter_map(|n| run.log.index(n)).collect();
    let mut out = Vec::new();
    let mut next = 0.0;
    for (i, &t) in run.log.times.iter().enumerate() {
        if t + 1e-9 < next || columns.len() != 12 {
            continue;
        }
        let row = run.log.row(i);
        let state = EulerState::from_iterator(columns.iter().map(|&c| row[c]));
        let r = reference(t);
        let waypoint = ((t / segment).floor() as usize).min(route.len().saturating_sub(1));
        out.push(TimedSetpoint { time: t, waypoint, setpoint: pilot.setpoint(&state, &r, 1.0 / rate) });
        next += 1.0 / rate;
    }
    Ok(out)
}
// ANCHOR_END: dry_run
