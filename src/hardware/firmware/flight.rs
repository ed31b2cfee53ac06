//! The firmware in the loop: the chapter's flight plan flown by our pilot, whose setpoints go
//! through the wire conventions ([`crate::hardware::wire`]) into the ported firmware controller,
//! which flies the simulated Crazyflie. What a real aircraft would do with the setpoints the dry
//! run prints, short of its estimator and motors.

use std::fmt;

use nalgebra::SVector;
use serde::Serialize;

use super::FirmwareGains;
use super::controller::{FirmwareState, LegacyPidController};
use super::motors::Motors;
use crate::control::flight::TILT_BOUND;
use crate::fixed::fixed;
use crate::hardware::acceptance::AcceptanceProblem;
use crate::hardware::flight_plan::{FlightPlan, PlanWatch};
use crate::hardware::pilot::{MOTORS_OFF, Pilot};
use crate::hardware::thrust_map::FirmwareMap;
use crate::hardware::wire::{CrazyflieSetpoint, FirmwareSetpoint, RpytPacket, firmware_decode};
use crate::model::{EulerModel, EulerState, Vehicle};
use crate::sim::{
    Bounds, ClosedLoopRun, Controller, Integrator, LoopSettings, Outcome, SimulationError, run_closed_loop,
};

/// A change on the way to the firmware, for the tests that show what a sign error does: applied
/// to `setpoint_rpyt`'s arguments (our side) and to the packet (the library's side).
#[derive(Debug, Clone, Copy)]
pub struct Tamper {
    /// Applied to the arguments our pilot passes.
    pub arguments: fn(CrazyflieSetpoint) -> CrazyflieSetpoint,
    /// Applied to the packet on the radio.
    pub packet: fn(RpytPacket) -> RpytPacket,
}

impl Tamper {
    /// No change: the chain as it is.
    pub const NONE: Tamper = Tamper { arguments: |s| s, packet: |p| p };
}

/// Our pilot at the setpoint rate, the firmware at its attitude rate.
struct FirmwareInTheLoop<'a> {
    pilot: Pilot<'a>,
    firmware: LegacyPidController,
    motors: Motors<'a>,
    period: f64,
    next: f64,
    current: FirmwareSetpoint,
    tamper: Tamper,
    plan: &'a FlightPlan,
}

impl Controller<12, 4, 4> for FirmwareInTheLoop<'_> {
    fn update(&mut self, t: f64, x: &EulerState, reference: &SVector<f64, 4>, _dt: f64) -> SVector<f64, 4> {
        if t + 1e-9 >= self.next {
            let args = if self.plan.touched_down(t, x[2]) {
                MOTORS_OFF
            } else {
                self.pilot.setpoint(x, reference, self.period)
            };
            let packet = (self.tamper.packet)(RpytPacket::from_library(&(self.tamper.arguments)(args)));
            self.current = firmware_decode(&packet, false);
            self.next += self.period;
        }
        let control = self.firmware.update(&self.current, &FirmwareState::from_ours(x));
        self.motors.drive(&control)
    }

    fn tracked(&self, x: &EulerState) -> SVector<f64, 4> {
        SVector::<f64, 4>::new(x[0], x[1], x[2], x[8])
    }

    fn tracked_names(&self) -> [&'static str; 4] {
        ["x", "y", "z", "ψ"]
    }
}

/// A flight of the plan with the firmware in the loop, and how well it went.
#[derive(Debug, Clone, Serialize)]
pub struct FirmwareFlight {
    /// The run; it ends at touchdown, or earlier with the reason.
    #[serde(serialize_with = "crate::sim::summarised")]
    pub run: ClosedLoopRun,
    /// When it touched down [s], if it did.
    pub touchdown: Option<f64>,
    /// Each waypoint's distance from the aircraft at the end of its hold [m] (as far as the
    /// flight got).
    pub end_of_hold: Vec<f64>,
    /// The largest |ψ| [deg] of the flight.
    pub largest_yaw: f64,
    /// ψ [deg] at the end of the flight.
    pub final_yaw: f64,
    /// ψ [deg] before take-off.
    pub initial_yaw: f64,
    /// The setpoints' rate [Hz].
    pub setpoint_rate: f64,
    /// The firmware's attitude rate [Hz].
    pub attitude_rate: f64,
    /// The motors' time constant [s].
    pub motor_time_constant: f64,
}

/// A waypoint counts as reached within this distance at the end of its hold [m]: the radius of
/// the report's hover test (§7.2).
pub const REACHED: f64 = 0.10;

impl fmt::Display for FirmwareFlight {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "The dry run's plan flown by the Crazyflie firmware's own PID controller (release {}, ported), our pilot's setpoints through the wire conventions",
            crate::hardware::wire::FIRMWARE_RELEASE
        )?;
        writeln!(
            f,
            "setpoints at {} Hz, firmware attitude loop at {} Hz, motors' lag {} s; yaw before take-off {}°",
            fixed(self.setpoint_rate, 0),
            fixed(self.attitude_rate, 0),
            fixed(self.motor_time_constant, 3),
            fixed(self.initial_yaw, 1)
        )?;
        writeln!(f, "waypoint  distance at the end of its hold [m]")?;
        for (k, d) in self.end_of_hold.iter().enumerate() {
            writeln!(f, "{k:>8}  {}", fixed(*d, 3))?;
        }
        let worst = self
            .end_of_hold
            .iter()
            .enumerate()
            .fold((0, 0.0f64), |w, (k, &d)| if d > w.1 { (k, d) } else { w });
        writeln!(
            f,
            "reached (within {} m at the end of the hold): {} of {}; largest {} m at waypoint {}",
            fixed(REACHED, 2),
            self.reached(REACHED),
            self.end_of_hold.len(),
            fixed(worst.1, 3),
            worst.0
        )?;
        match (self.touchdown, &self.run.outcome) {
            (Some(t), _) => writeln!(f, "touchdown at t = {} s", fixed(t, 2))?,
            (None, Outcome::Stopped { t, reason }) => {
                writeln!(f, "stopped at t = {} s: {reason}", fixed(*t, 2))?
            }
            (None, Outcome::Completed) => writeln!(f, "still in the air when the plan's time was up")?,
        }
        writeln!(f, "largest |ψ| {}°, ψ at the end {}°", fixed(self.largest_yaw, 2), fixed(self.final_yaw, 2))
    }
}

impl FirmwareFlight {
    /// The waypoints the aircraft was within `radius` [m] of at the end of their hold.
    pub fn reached(&self, radius: f64) -> usize {
        self.end_of_hold.iter().filter(|&&d| d <= radius).count()
    }
}

/// Flies `plan` on `vehicle` from the floor (yawed as the plan says), with our pilot sending
/// setpoints at `rate` [Hz] through the wire (changed by `tamper`) to the ported firmware
/// controller; the simulation steps at the firmware's attitude rate.
pub fn firmware_in_the_loop(
    vehicle: &Vehicle,
    problem: &AcceptanceProblem,
    map: FirmwareMap,
    firmware: &FirmwareGains,
    plan: &FlightPlan,
    rate: f64,
    tamper: Tamper,
) -> Result<FirmwareFlight, SimulationError> {
    let mut controller = FirmwareInTheLoop {
        pilot: Pilot::new(vehicle, problem, map),
        firmware: LegacyPidController::new(
            &firmware.attitude_pid,
            &firmware.rate_pid,
            firmware.rates.attitude,
        ),
        motors: Motors::new(map, vehicle, firmware),
        period: 1.0 / rate,
        next: 0.0,
        current: FirmwareSetpoint { roll: 0.0, pitch: 0.0, yaw_rate: 0.0, thrust: 0.0 },
        tamper,
        plan,
    };
    let (run, touchdown) = fly_plan(&mut controller, vehicle, firmware, plan)?;
    Ok(FirmwareFlight::record(run, touchdown, plan, rate, firmware))
}

/// Flies `plan` on `vehicle` with `controller` (one update per attitude tick of `firmware`): from
/// the floor under the first waypoint, yawed as the plan says, until touchdown (when, if it came)
/// or a stop, within the chapter's tilt bounds.
pub(crate) fn fly_plan<C: Controller<12, 4, 4>>(
    controller: &mut C,
    vehicle: &Vehicle,
    firmware: &FirmwareGains,
    plan: &FlightPlan,
) -> Result<(ClosedLoopRun, Option<f64>), SimulationError> {
    let period = 1.0 / firmware.rates.attitude as f64;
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
        controller,
        &reference,
        x0,
        settings,
        &mut [&mut watch, &mut roll, &mut pitch],
    )?;
    Ok((run, watch.touchdown.map(|(t, _)| t)))
}

impl FirmwareFlight {
    /// The record of a flight of `plan` that touched down at `touchdown`, if it did.
    pub(crate) fn record(
        run: ClosedLoopRun,
        touchdown: Option<f64>,
        plan: &FlightPlan,
        setpoint_rate: f64,
        firmware: &FirmwareGains,
    ) -> Self {
        let touchdown = match run.outcome {
            Outcome::Stopped { .. } => touchdown,
            Outcome::Completed => None,
        };
        let channel = |n: &str| run.log.channel(n).unwrap_or_default();
        let (xs, ys, zs, yaw) = (channel("x"), channel("y"), channel("z"), channel("ψ"));
        let last = run.log.times.last().copied().unwrap_or(0.0);
        let mut end_of_hold = Vec::new();
        for (k, w) in plan.waypoints.iter().enumerate() {
            // The last logged sample before the switch to the next waypoint, if the flight got there.
            let end = plan.segment * (k + 1) as f64;
            let Some(i) = run.log.times.iter().rposition(|&t| t < end - 1e-9).filter(|_| last >= end - 0.02)
            else {
                break;
            };
            end_of_hold
                .push(((xs[i] - w[0]).powi(2) + (ys[i] - w[1]).powi(2) + (zs[i] - w[2]).powi(2)).sqrt());
        }
        let largest_yaw = yaw.iter().fold(0.0f64, |m, v| m.max(v.abs())).to_degrees();
        let final_yaw = yaw.last().copied().unwrap_or(plan.initial_yaw).to_degrees();
        Self {
            run,
            touchdown,
            end_of_hold,
            largest_yaw,
            final_yaw,
            initial_yaw: plan.initial_yaw.to_degrees(),
            setpoint_rate,
            attitude_rate: firmware.rates.attitude as f64,
            motor_time_constant: firmware.motors.time_constant as f64,
        }
    }
}
