//! Report §7.1 as the report flew it: the 3D maze route in the cage flown (a) by the Crazyflie's
//! onboard position controller given each waypoint as a position setpoint, and (b) by our
//! cascade sending attitude setpoints to the onboard attitude controller. Both on the simulated
//! report aircraft with the ported firmware ([`super::firmware`]), along the same flight plan.
//!
//! Inputs: the calibration and route (`mocap_calibration.toml`), the §7.2 gains
//! (`acceptance.toml`), the thrust map (`thrust_pwm.toml`), the aircraft
//! (`crazyflie-with-markers.toml`), the flight plan (`flight_plan.toml`) and the firmware's
//! defaults (`crazyflie_firmware.toml`).

use std::fmt;

use nalgebra::Vector3;
use serde::Serialize;

use super::acceptance::AcceptanceProblem;
use super::firmware::FirmwareGains;
use super::firmware::flight::{FirmwareFlight, REACHED, Tamper, firmware_in_the_loop};
use super::firmware::position_flight::onboard_position_flight;
use super::flight_plan::FlightPlan;
use super::mocap::{MocapStudy, per_axis};
use super::thrust_map::FirmwareMap;
use crate::fixed::fixed;
use crate::model::Vehicle;
use crate::search::Grid;
use crate::sim::{Outcome, SimulationError};
use crate::world::{Wall, distance_to_route};

/// One flight of the comparison, measured.
#[derive(Debug, Clone, Serialize)]
pub struct MazeRun {
    /// How it was flown.
    pub name: String,
    /// The flight.
    pub flight: FirmwareFlight,
    /// Per waypoint: how long after the switch to it the aircraft came within [`REACHED`] and
    /// stayed there until the hold ended [s]; `None`: it did not.
    pub settling: Vec<Option<f64>>,
    /// The largest distance from the route's straight legs before the landing [m], and when.
    pub largest_deviation: (f64, f64),
    /// The smallest distance from the aircraft's centre to a wall cell of the maze before the
    /// landing [m], when, and which cell.
    pub smallest_clearance: (f64, f64, String),
}

/// Exercise 7.1's comparison.
#[derive(Debug, Clone, Serialize)]
pub struct OnboardStudy {
    /// (a) the onboard position controller, (b) our cascade.
    pub runs: Vec<MazeRun>,
    /// The waypoints [m].
    pub waypoints: Vec<[f64; 3]>,
    /// [s] on each.
    pub segment: f64,
}

/// The maze's wall cells in the cage, as boxes: each cell spans half a scale step either side of
/// its calibrated centre.
pub fn maze_walls(grid: &Grid, mocap: &MocapStudy) -> Vec<Wall> {
    let calibration = per_axis(&mocap.samples[0]);
    (0..grid.walls.len())
        .filter(|&i| grid.walls[i])
        .map(|i| {
            let cell = grid.cell(i);
            let c = calibration.apply(cell.map(|v| v as f64));
            let h = calibration.scale.map(|s| s.abs() / 2.0);
            Wall {
                name: format!("wall cell ({}, {}, {})", cell[0], cell[1], cell[2]),
                min: [c[0] - h[0], c[1] - h[1], c[2] - h[2]],
                max: [c[0] + h[0], c[1] + h[1], c[2] + h[2]],
            }
        })
        .collect()
}

fn measure(name: &str, flight: FirmwareFlight, plan: &FlightPlan, walls: &[Wall]) -> MazeRun {
    let log = &flight.run.log;
    let channel = |n: &str| log.channel(n).unwrap_or_default();
    let (xs, ys, zs) = (channel("x"), channel("y"), channel("z"));
    let at = |i: usize| Vector3::new(xs[i], ys[i], zs[i]);
    let mut route = vec![plan.take_off()];
    route.extend(&plan.waypoints);
    let mut settling = Vec::new();
    for k in 0..flight.end_of_hold.len() {
        let (start, end) = (plan.segment * k as f64, plan.segment * (k + 1) as f64);
        let w = Vector3::from(plan.waypoints[k]);
        let hold: Vec<usize> =
            (0..log.times.len()).filter(|&i| log.times[i] >= start && log.times[i] < end).collect();
        let outside = hold.iter().rposition(|&i| (at(i) - w).norm() > REACHED);
        settling.push(match outside {
            None => Some(0.0),
            Some(j) if j + 1 < hold.len() => Some(log.times[hold[j + 1]] - start),
            Some(_) => None,
        });
    }
    let before_landing: Vec<usize> =
        (0..log.times.len()).filter(|&i| log.times[i] < plan.landing_start()).collect();
    let mut largest_deviation = (0.0, 0.0);
    let mut smallest_clearance = (f64::INFINITY, 0.0, String::new());
    for &i in &before_landing {
        let p = at(i);
        let d = distance_to_route(&p, &route);
        if d > largest_deviation.0 {
            largest_deviation = (d, log.times[i]);
        }
        for wall in walls {
            let c = wall.distance(&p);
            if c < smallest_clearance.0 {
                smallest_clearance = (c, log.times[i], wall.name.clone());
            }
        }
    }
    MazeRun { name: name.to_string(), flight, settling, largest_deviation, smallest_clearance }
}

// ANCHOR: onboard_vs_cascade
/// Exercise 7.1 as flown in the report: `plan` (the maze route, from the floor to the floor)
/// flown (a) by the ported firmware's position controller given the plan's reference as
/// position setpoints, (b) by our pilot (the §7.2 cascade of `gains`) sending attitude setpoints
/// at `rate` [Hz] through the wire to the firmware's attitude controller; each measured against
/// the route and the maze's walls (`grid` laid out by `mocap`'s calibration).
#[allow(clippy::too_many_arguments)]
pub fn onboard_vs_cascade(
    vehicle: &Vehicle,
    gains: &AcceptanceProblem,
    map: FirmwareMap,
    firmware: &FirmwareGains,
    plan: &FlightPlan,
    rate: f64,
    grid: &Grid,
    mocap: &MocapStudy,
) -> Result<OnboardStudy, SimulationError> {
    let walls = maze_walls(grid, mocap);
    let onboard = onboard_position_flight(vehicle, map, firmware, plan)?;
    let cascade = firmware_in_the_loop(vehicle, gains, map, firmware, plan, rate, Tamper::NONE)?;
    Ok(OnboardStudy {
        runs: vec![
            measure("(a) onboard position controller, position setpoints", onboard, plan, &walls),
            measure("(b) our cascade, attitude setpoints", cascade, plan, &walls),
        ],
        waypoints: plan.waypoints.clone(),
        segment: plan.segment,
    })
}
// ANCHOR_END: onboard_vs_cascade

impl fmt::Display for OnboardStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Report §7.1: the 3D maze route flown on the simulated Crazyflie with markers by the ported firmware (release {})",
            crate::hardware::wire::FIRMWARE_RELEASE
        )?;
        writeln!(
            f,
            "{} waypoints, {} s on each, then the landing ramp; settled: within {} m from then to the end of the hold",
            self.waypoints.len(),
            fixed(self.segment, 1),
            fixed(REACHED, 2)
        )?;
        writeln!(f)?;
        let names: Vec<&str> = self.runs.iter().map(|r| r.name.as_str()).collect();
        writeln!(f, "settling time [s] after each switch (– : not settled by the next):")?;
        writeln!(f, "waypoint  {:>6}  {:>6}", "(a)", "(b)")?;
        for k in 0..self.waypoints.len() {
            let cell = |r: &MazeRun| match r.settling.get(k) {
                Some(Some(t)) => fixed(*t, 2).to_string(),
                _ => "–".to_string(),
            };
            writeln!(f, "{k:>8}  {:>6}  {:>6}", cell(&self.runs[0]), cell(&self.runs[1]))?;
        }
        writeln!(f)?;
        for (run, name) in self.runs.iter().zip(names) {
            let settled: Vec<f64> = run.settling.iter().flatten().copied().collect();
            let worst = settled.iter().copied().fold(0.0f64, f64::max);
            let mean =
                if settled.is_empty() { 0.0 } else { settled.iter().sum::<f64>() / settled.len() as f64 };
            writeln!(f, "{name}:")?;
            writeln!(
                f,
                "  settled at {} of {} waypoints, in {} s on average, {} s at most; reached (within {} m at the end of the hold) {}",
                settled.len(),
                self.waypoints.len(),
                fixed(mean, 2),
                fixed(worst, 2),
                fixed(REACHED, 2),
                run.flight.reached(REACHED)
            )?;
            writeln!(
                f,
                "  largest distance from the route {} m at t = {} s; smallest distance to a wall cell {} m at t = {} s ({})",
                fixed(run.largest_deviation.0, 3),
                fixed(run.largest_deviation.1, 2),
                fixed(run.smallest_clearance.0, 3),
                fixed(run.smallest_clearance.1, 2),
                run.smallest_clearance.2
            )?;
            match run.flight.touchdown {
                Some(t) => writeln!(f, "  touchdown at t = {} s", fixed(t, 2))?,
                None => match &run.flight.run.outcome {
                    Outcome::Stopped { t, reason } => {
                        writeln!(f, "  no touchdown: the flight stopped at t = {} s: {reason}", fixed(*t, 2))?
                    }
                    Outcome::Completed => writeln!(f, "  no touchdown before the run's end")?,
                },
            }
        }
        Ok(())
    }
}
