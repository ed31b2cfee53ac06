//! Exercise 6.4: aggressive flight through the 2D maze in under 5 s. Each `[[trajectory]]` is a
//! minimum-snap problem of the Trajectories chapter (its own file: waypoints and timed
//! corridors), solved, then tracked with the trajectory's velocity and acceleration fed forward;
//! a plain waypoint route is flown beside them with the cascade. Each flight reports whether it
//! touched a wall, its smallest clearance and where, its arrival and its largest tracking error.

use std::fmt;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::cascade::CascadeSpec;
use super::flight::{MissionRun, fly_mission, hovering_at};
use super::route::{MAX_WAYPOINTS, Route, RouteProgress, RouteReference, check_tolerance};
use super::tracking::Tracker;
use crate::control::spec::LoopSpec;
use crate::data::{DataError, DataFile, MAX_RUNS, check_names, coordinates, count, positive};
use crate::fixed::fixed;
use crate::model::Vehicle;
use crate::search::Grid;
use crate::sim::{Monitor, Outcome, SimulationError};
use crate::trajectory::{MinSnapFile, PiecewiseTrajectory};
use crate::world::{GridMap, WallModel, Walls, load_world};

/// One trajectory to track: a minimum-snap file of the Trajectories chapter.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// How the tables name the flight.
    pub name: String,
    /// The minimum-snap problem, relative to this data file's folder.
    pub file: PathBuf,
}

/// The plain waypoint route flown beside the trajectories.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlainRouteSpec {
    /// How the tables name the flight.
    pub name: String,
    /// The route moves on within this of a waypoint [m].
    pub tolerance: f64,
    /// Waypoints [m], the first the start.
    pub waypoints: Vec<[f64; 3]>,
}

/// `examples/data/aggressive_maze.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AggressiveProblem {
    /// What the flights are, for the summary.
    pub title: String,
    /// The maze file, relative to this data file's folder.
    pub maze: PathBuf,
    /// How cells map to metres.
    pub map: GridMap,
    /// The vehicle's radius for contact [m].
    pub vehicle_radius: f64,
    /// What a contact does.
    pub walls: WallModel,
    /// A flight has arrived when it is within this of its last point [m].
    pub arrival_tolerance: f64,
    /// The trajectories to track.
    pub trajectory: Vec<TrajectorySpec>,
    /// The plain waypoint route.
    pub route: PlainRouteSpec,
    /// Horizon, controller period, integrator and log steps (data file key `loop`).
    #[serde(rename = "loop")]
    pub flight: LoopSpec,
}

/// A problem with its maze and its solved trajectories.
#[derive(Debug, Clone)]
pub struct LoadedAggressive {
    /// The data file's content.
    pub problem: AggressiveProblem,
    /// The maze.
    pub grid: Grid,
    /// Each trajectory's title and solution, in file order.
    pub trajectories: Vec<(String, PiecewiseTrajectory)>,
}

impl AggressiveProblem {
    /// Reads the file, its maze and its trajectory files, and solves the trajectories.
    pub fn load(path: impl AsRef<Path>) -> Result<LoadedAggressive, DataError> {
        let file = DataFile::read(path.as_ref())?;
        let problem: Self = file.parse()?;
        problem.flight.check(&file)?;
        positive(&file, "arrival_tolerance", problem.arrival_tolerance)?;
        positive(&file, "route.tolerance", problem.route.tolerance)?;
        coordinates(&file, "route.waypoints", &problem.route.waypoints)?;
        count(&file, "route.waypoints", problem.route.waypoints.len(), 2..=MAX_WAYPOINTS, "waypoints")?;
        check_tolerance(&file, "route.tolerance", problem.route.tolerance, &problem.route.waypoints)?;
        let route_ends = [problem.route.waypoints[0], *problem.route.waypoints.last().expect("two or more")];
        check_tolerance(&file, "arrival_tolerance", problem.arrival_tolerance, &route_ends)?;
        count(&file, "trajectory", problem.trajectory.len(), 1..=MAX_RUNS, "[[trajectory]] tables")?;
        check_names(&file, "trajectory", problem.trajectory.iter().map(|t| t.name.as_str()))?;
        let grid = load_world(&file, &problem.maze, &problem.map, problem.vehicle_radius, &problem.walls)?;
        let mut trajectories = Vec::new();
        for (i, t) in problem.trajectory.iter().enumerate() {
            let snap = file.load_named(&format!("trajectory[{i}].file"), &t.file, MinSnapFile::load)?;
            let (trajectory, _) = snap.solve()?;
            let what = format!("'{}' ({})", t.name, t.file.display());
            problem.flight.check_plan_fits(&file, &what, &trajectory.knots)?;
            let (t0, t1) = trajectory.duration();
            let ends = [trajectory.point(0, t0), trajectory.point(0, t1)];
            check_tolerance(&file, "arrival_tolerance", problem.arrival_tolerance, &ends)?;
            trajectories.push((snap.title.clone(), trajectory));
        }
        Ok(LoadedAggressive { problem, grid, trajectories })
    }
}

/// One flight of the exercise and what it found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AggressiveFlight {
    /// The flight's name.
    pub name: String,
    /// The trajectory tracked (`None`: the waypoint route).
    pub trajectory: Option<PiecewiseTrajectory>,
    /// The planned path's own smallest clearance [m] and when [s] (trajectories only).
    pub planned_clearance: Option<(f64, f64)>,
    /// When the flight came within the arrival tolerance of its last point [s].
    pub arrival: Option<f64>,
    /// The largest tracking error [m] and when [s]: from the trajectory's point at that time,
    /// or for the route from its polyline.
    pub largest_error: (f64, f64),
    /// The flight.
    pub flight: MissionRun,
}

/// Every flight of the exercise.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AggressiveStudy {
    /// The problem as read.
    pub problem: AggressiveProblem,
    /// The walls in metres.
    pub walls: Walls,
    /// Cells along x, y, z.
    pub dims: [usize; 3],
    /// The trajectories' flights in file order, then the route's.
    pub flights: Vec<AggressiveFlight>,
}

fn positions(run: &MissionRun) -> Vec<(f64, Vector3<f64>)> {
    let log = &run.run.log;
    let c: Vec<Vec<f64>> = ["x", "y", "z"].iter().map(|n| log.channel(n).unwrap_or_default()).collect();
    (0..log.len()).map(|i| (log.times[i], Vector3::new(c[0][i], c[1][i], c[2][i]))).collect()
}

fn arrival(run: &MissionRun, end: [f64; 3], tolerance: f64) -> Option<f64> {
    positions(run).into_iter().find(|(_, p)| (p - Vector3::from(end)).norm() <= tolerance).map(|(t, _)| t)
}

fn largest(values: impl Iterator<Item = (f64, f64)>) -> (f64, f64) {
    values.fold((0.0, 0.0), |best, (t, e)| if e > best.0 { (e, t) } else { best })
}

/// The planned path's own smallest clearance from the walls, sampled every millisecond.
///
/// **Task** `sampled_clearance` (`scripts/task.sh start sampled_clearance`). `trajectory` is
/// the planned path (its position at t [s] is `trajectory.point(0, t)` [m], over
/// `trajectory.duration()`, (t0, t1) [s]); `walls` the maze, whose `walls.clearance(&p).gap`
/// [m] is the gap from a vehicle centred at p to the nearest wall (the vehicle's radius taken
/// off: below 0 it touches). Sample the path at every whole millisecond inside [t0, t1]: t = k /
/// 1000 s for every whole k from ⌈1000 t0⌉ to ⌊1000 t1⌋, both included (k counted as a whole
/// number, t computed from it: adding 0.001 again and again drifts). Return `Some((gap, t))`:
/// the smallest gap [m] and the first sample [s] where it occurs (a later sample wins only with
/// a strictly smaller gap); `None` when no whole millisecond lies in [t0, t1]. No errors. Checked
/// by `tests/tasks/simulation.rs` and each trajectory's "its own smallest clearance" in the
/// answer of §6.4.
pub fn planned_clearance(walls: &Walls, trajectory: &PiecewiseTrajectory) -> Option<(f64, f64)> {
    let (t0, t1) = trajectory.duration();
    let planned = ((t0 * 1000.0).ceil() as i64..=(t1 * 1000.0).floor() as i64).map(|ms| {
        let t = ms as f64 / 1000.0;
        (walls.clearance(&Vector3::from(trajectory.point(0, t))).gap, t)
    });
    planned
        .fold(None, |best: Option<(f64, f64)>, c| if best.is_none_or(|b| c.0 < b.0) { Some(c) } else { best })
}

// ANCHOR: aggressive_maze
/// Exercise 6.4: tracks each trajectory of `mission` and flies its plain route, in its maze.
pub fn aggressive_maze(
    vehicle: &Vehicle,
    cascade: &CascadeSpec,
    mission: &LoadedAggressive,
) -> Result<AggressiveStudy, SimulationError> {
    let p = &mission.problem;
    let walls = Walls::from_grid(&mission.grid, &p.map, p.vehicle_radius);
    let world = Some((&walls, p.walls));
    let settings = p.flight.settings();
    let mut flights = Vec::new();
    for (spec, (_, trajectory)) in p.trajectory.iter().zip(&mission.trajectories) {
        let tracker = Tracker::new(vehicle, cascade, trajectory);
        let reference = |t: f64| {
            let [x, y, z] = tracker.reference(t)[0];
            nalgebra::SVector::<f64, 4>::new(x, y, z, 0.0)
        };
        let start = tracker.reference(0.0)[0];
        let flight = fly_mission(
            vehicle,
            &mut tracker.clone(),
            world,
            &reference,
            hovering_at(start),
            settings,
            &mut [],
        )?;
        let (_, t1) = trajectory.duration();
        let planned_clearance = planned_clearance(&walls, trajectory);
        let error = largest(
            positions(&flight)
                .into_iter()
                .map(|(t, q)| (t, (q - Vector3::from(tracker.reference(t)[0])).norm())),
        );
        let arrival = arrival(&flight, trajectory.point(0, t1), p.arrival_tolerance);
        flights.push(AggressiveFlight {
            name: spec.name.clone(),
            trajectory: Some(trajectory.clone()),
            planned_clearance,
            arrival,
            largest_error: error,
            flight,
        });
    }
    let route = Route::new(p.route.waypoints.clone(), p.route.tolerance);
    let mut progress = RouteProgress(&route);
    let mut extra: [&mut dyn Monitor<12>; 1] = [&mut progress];
    let flight = fly_mission(
        vehicle,
        &mut cascade.controller(vehicle),
        world,
        &RouteReference(&route),
        hovering_at(route.waypoints[0]),
        settings,
        &mut extra,
    )?;
    let end = *route.waypoints.last().expect("a route has two waypoints or more");
    let error = largest(positions(&flight).into_iter().map(|(t, q)| (t, route.deviation(&q))));
    let arrival = arrival(&flight, end, p.arrival_tolerance);
    flights.push(AggressiveFlight {
        name: p.route.name.clone(),
        trajectory: None,
        planned_clearance: None,
        arrival,
        largest_error: error,
        flight,
    });
    Ok(AggressiveStudy { problem: p.clone(), walls, dims: mission.grid.dims(), flights })
}
// ANCHOR_END: aggressive_maze

fn point(p: &[f64; 3]) -> String {
    format!("({}, {}, {})", fixed(p[0], 3), fixed(p[1], 3), fixed(p[2], 3))
}

impl fmt::Display for AggressiveStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.problem;
        writeln!(f, "{}", p.title)?;
        writeln!(
            f,
            "maze: {}, cells of {} m, vehicle radius {} m; walls: {}",
            p.maze.display(),
            fixed(p.map.cell_size, 3),
            fixed(p.vehicle_radius, 3),
            p.walls.label()
        )?;
        writeln!(
            f,
            "controller every {} s, RK4 step {} s, {} s per flight; arrived: within {} m of the last point",
            fixed(p.flight.control_period, 3),
            fixed(p.flight.integrator_step, 3),
            fixed(p.flight.horizon, 1),
            fixed(p.arrival_tolerance, 3)
        )?;
        for (i, (flight, spec)) in
            self.flights.iter().zip(p.trajectory.iter().map(Some).chain([None])).enumerate()
        {
            writeln!(f)?;
            let what = match spec {
                Some(s) => {
                    format!("minimum-snap trajectory of {}, tracked with feed-forward", s.file.display())
                }
                None => format!(
                    "waypoint route, {} waypoints, next within {} m, the cascade alone",
                    p.route.waypoints.len(),
                    fixed(p.route.tolerance, 3)
                ),
            };
            writeln!(f, "{}. {}: {what}", i + 1, flight.name)?;
            if let (Some(t), Some((gap, at))) = (&flight.trajectory, flight.planned_clearance) {
                let (_, end) = t.duration();
                writeln!(
                    f,
                    "   planned: ends at t = {} s; its own smallest clearance {} m at t = {} s",
                    fixed(end, 2),
                    fixed(gap, 3),
                    fixed(at, 3)
                )?;
            }
            match flight.arrival {
                Some(t) => writeln!(f, "   arrival: {} s", fixed(t, 2))?,
                None => writeln!(f, "   arrival: never")?,
            }
            let kind =
                if flight.trajectory.is_some() { "from the trajectory's point" } else { "from the route" };
            writeln!(
                f,
                "   largest tracking error ({kind}): {} m at t = {} s",
                fixed(flight.largest_error.0, 3),
                fixed(flight.largest_error.1, 2)
            )?;
            if let Some((gap, t, position)) = flight.flight.smallest_clearance {
                let wall = &self.walls.walls[self.walls.clearance(&Vector3::from(position)).wall].name;
                writeln!(
                    f,
                    "   smallest wall clearance: {} m at t = {} s at {} m, nearest: {wall}",
                    fixed(gap, 3),
                    fixed(t, 2),
                    point(&position)
                )?;
            }
            match &flight.flight.contact {
                None => writeln!(f, "   contact with a wall: none")?,
                Some(c) => writeln!(
                    f,
                    "   contact with a wall: at t = {} s at {} m, {}",
                    fixed(c.time, 2),
                    point(&c.position),
                    c.wall
                )?,
            }
            if let Outcome::Stopped { t, reason } = &flight.flight.run.outcome {
                writeln!(f, "   run: stopped after {} s: {reason}", fixed(*t, 2))?;
            }
        }
        Ok(())
    }
}
