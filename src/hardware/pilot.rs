//! The pilot that flies a Crazyflie with our controllers: the cascade's position loop gives the
//! tilt, a z PID the thrust, and [`to_setpoint`] turns them into the setpoint the aircraft takes.
//! It is the same code whether the state comes from the simulator (the dry run, and the tests)
//! or from the aircraft's own estimate over the radio (`examples/crazyflie.rs`).

use nalgebra::SVector;
use serde::Serialize;

use super::acceptance::AcceptanceProblem;
use super::cascade::ReportCascade;
use super::flight_plan::{FlightPlan, Phase, PlanWatch};
use super::setpoint::{AttitudeCommand, CrazyflieSetpoint, SetpointLimits, to_setpoint};
use super::thrust_map::{FirmwareMap, PWM_FULL};
use super::wire::FIRMWARE_MIN_THRUST;
use crate::control::flight::TILT_BOUND;
use crate::control::pid::{Pid, PidGains, PidSettings};
use crate::control::position::PositionController;
use crate::fixed::fixed;
use crate::model::{EulerModel, EulerState, Vehicle};
use crate::sim::{Bounds, Outcome, SimulationError, StopReason, run_closed_loop};

/// Limits of every setpoint the pilot sends: the firmware's own position loop limits its tilt
/// to 20° (`rLimit`, `pLimit` in position_controller_pid.c).
pub const LIMITS: SetpointLimits = SetpointLimits { max_tilt: 20.0, max_yaw_rate: 200.0 };
/// The least thrust the pilot sends while flying. Below it the firmware's setpoint decoder stops
/// the motors (`MIN_THRUST`, crtp_commander_rpyt.c), which in the air drops the aircraft with no
/// attitude control; the stock Crazyflie 2.x idles at 0 above that (`IDLE_THRUST`,
/// platform_defaults_cf2.h), so this is the floor. Motors off is a separate command,
/// [`MOTORS_OFF`], sent only on the ground.
pub const AIRBORNE_MIN_THRUST: u16 = FIRMWARE_MIN_THRUST;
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

    /// The setpoint for state `x` and reference (x*, y*, z*, ψ*), `dt` after the last one, for
    /// an aircraft in the air: its thrust never below [`AIRBORNE_MIN_THRUST`] (but a thrust that
    /// is not a number, a failed controller, still gives 0).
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
        let mut s = to_setpoint(&command, &LIMITS, |t| {
            map.pwm_for(t).unwrap_or(if t > 0.0 { PWM_FULL } else { 0.0 })
        });
        if !thrust.is_nan() {
            s.thrust = s.thrust.max(AIRBORNE_MIN_THRUST);
        }
        s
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

/// One setpoint of a flight, when it is sent, and where the (simulated) aircraft was.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TimedSetpoint {
    /// [s] from the start.
    pub time: f64,
    /// What the plan is doing: the waypoint being flown to, the landing, or motors off.
    pub phase: Phase,
    /// The aircraft's position when the setpoint was computed [m].
    pub position: [f64; 3],
    /// The setpoint.
    pub setpoint: CrazyflieSetpoint,
}

/// The setpoint that cuts the motors, sent once the aircraft is on the ground.
pub const MOTORS_OFF: CrazyflieSetpoint =
    CrazyflieSetpoint { roll: 0.0, pitch: 0.0, yaw_rate: 0.0, thrust: 0 };

/// The dry run's answer: the stream of setpoints and when the aircraft touched down.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DryRun {
    /// Every setpoint, at the rate asked for; the last one cuts the motors on the ground (its
    /// position: where the aircraft touched down).
    pub setpoints: Vec<TimedSetpoint>,
    /// When the simulated aircraft touched down [s].
    pub touchdown: f64,
}

/// Why a dry run has no flight to show.
#[derive(Debug, thiserror::Error)]
pub enum DryRunError {
    /// The simulation could not start.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
    /// The simulated flight stopped before touchdown (a crash into the floor or the netting, a
    /// tilt out of bounds).
    #[error(
        "the dry run's flight stopped at t = {time} s: {reason}; a real flight of this plan would not end well, so nothing is sent"
    )]
    Stopped {
        /// [s]
        time: String,
        /// Why.
        reason: StopReason,
    },
    /// The aircraft was still in the air when the plan's time was up.
    #[error(
        "the dry run's aircraft had not touched down {allowance} s after the landing ramp reached the floor (at {height} m then): raise landing.allowance or lower the descent speed"
    )]
    NoTouchdown {
        /// [s]
        allowance: String,
        /// Its height at the end [m].
        height: String,
    },
}

// ANCHOR: dry_run
/// The dry run: flies `plan` on the simulated `vehicle` (nonlinear model, our cascade, the
/// acceptance file's gains) from the floor under its first waypoint, and returns the setpoints
/// the pilot would send at `rate` [Hz], computed from the simulated state, until touchdown;
/// then one that cuts the motors.
pub fn dry_run(
    vehicle: &Vehicle,
    problem: &AcceptanceProblem,
    map: FirmwareMap,
    plan: &FlightPlan,
    rate: f64,
) -> Result<DryRun, DryRunError> {
    let reference = |t: f64| plan.reference(t);
    let ReportCascade { x, y, attitude: inner, .. } =
        ReportCascade::new(vehicle, &problem.gains, &problem.attitude);
    let mut controller = PositionController::with_axes(
        vehicle,
        horizontal(x, vehicle.gravity),
        horizontal(y, vehicle.gravity),
        inner,
    );
    let mut x0 = EulerState::zeros();
    x0.fixed_rows_mut::<3>(0).copy_from_slice(&plan.take_off());
    x0[8] = plan.initial_yaw;
    let mut settings = problem.flight.settings();
    settings.horizon = plan.deadline();
    let mut watch = PlanWatch::new(plan);
    let tilt = |name: &str, index| Bounds { channel: name.into(), index, min: -TILT_BOUND, max: TILT_BOUND };
    let (mut roll, mut pitch) = (tilt("φ", 6), tilt("θ", 7));
    let run = run_closed_loop(
        &EulerModel { vehicle },
        &mut controller,
        &reference,
        x0,
        settings,
        &mut [&mut watch, &mut roll, &mut pitch],
    )?;
    let (touchdown, on_ground) = match (&run.outcome, watch.touchdown) {
        (Outcome::Stopped { .. }, Some(at)) => at,
        (Outcome::Stopped { t, reason }, None) => {
            return Err(DryRunError::Stopped { time: fixed(*t, 2).to_string(), reason: reason.clone() });
        }
        (Outcome::Completed, _) => {
            let z = run.log.channel("z").and_then(|z| z.last().copied()).unwrap_or(f64::NAN);
            return Err(DryRunError::NoTouchdown {
                allowance: fixed(plan.landing.allowance, 1).to_string(),
                height: fixed(z - plan.floor(), 3).to_string(),
            });
        }
    };
    let mut pilot = Pilot::new(vehicle, problem, map);
    let columns: Vec<usize> =
        crate::model::dynamics::EULER_STATE_NAMES.iter().filter_map(|n| run.log.index(n)).collect();
    let mut setpoints = Vec::new();
    let mut next = 0.0;
    for (i, &t) in run.log.times.iter().enumerate() {
        if t + 1e-9 < next || columns.len() != 12 {
            continue;
        }
        let row = run.log.row(i);
        let state = EulerState::from_iterator(columns.iter().map(|&c| row[c]));
        let setpoint = pilot.setpoint(&state, &reference(t), 1.0 / rate);
        let position = [state[0], state[1], state[2]];
        setpoints.push(TimedSetpoint { time: t, phase: plan.phase(t), position, setpoint });
        next += 1.0 / rate;
    }
    setpoints.push(TimedSetpoint {
        time: next,
        phase: Phase::Landed,
        position: on_ground,
        setpoint: MOTORS_OFF,
    });
    Ok(DryRun { setpoints, touchdown })
}
// ANCHOR_END: dry_run
