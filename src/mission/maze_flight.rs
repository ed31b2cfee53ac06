//! Exercise 6.1: fly a route through a maze with the cascade, advancing to the next waypoint
//! within a tolerance: the route of the report's §8.2.2 driver through the 2D maze, and the A*
//! route (its corners) through the 3D maze. What a flight reports: when each waypoint was
//! reached, the arrival, the largest deviation from the route, the smallest wall clearance and
//! where, and whether it touched a wall.

use std::fmt;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::cascade::CascadeSpec;
use super::flight::{MissionRun, fly_mission, hovering_at};
use super::route::{MAX_WAYPOINTS, Route, RouteProgress, RouteReference};
use crate::control::spec::LoopSpec;
use crate::data::{DataError, DataFile, coordinates, count, positive};
use crate::fixed::fixed;
use crate::model::Vehicle;
use crate::search::Grid;
use crate::search::maze::{Planner, corners, endpoints, run_planner};
use crate::sim::{Monitor, SimulationError};
use crate::world::{GridMap, WallModel, Walls, load_world};

/// Where a route comes from: waypoints in metres, or a planner on the maze.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RouteSpec {
    /// The vehicle moves on within this distance of a waypoint [m].
    pub tolerance: f64,
    /// Waypoints [m], the first the start.
    pub waypoints: Option<Vec<[f64; 3]>>,
    /// "astar": the corners of the A* path from the maze's S to its G, mapped to metres.
    pub plan: Option<String>,
}

/// A maze mission's data file (`examples/data/maze_flight.toml`, `maze_flight_3d.toml`).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MazeFlightProblem {
    /// What the flight is, for its printed summary.
    pub title: String,
    /// The maze file, relative to this data file's folder.
    pub maze: PathBuf,
    /// How cells map to metres.
    pub map: GridMap,
    /// The vehicle's radius for contact [m].
    pub vehicle_radius: f64,
    /// What a contact does.
    pub walls: WallModel,
    /// The route.
    pub route: RouteSpec,
    /// Horizon, controller period, integrator and log steps (data file key `loop`).
    #[serde(rename = "loop")]
    pub flight: LoopSpec,
}

/// A problem with the maze it flies in, read and checked.
#[derive(Debug, Clone)]
pub struct LoadedMazeFlight {
    /// The data file's content.
    pub problem: MazeFlightProblem,
    /// The maze, read from `problem.maze`.
    pub grid: Grid,
    /// The maze file's path as given (relative to the data file).
    pub maze_path: PathBuf,
    /// The route's waypoints [m].
    pub waypoints: Vec<[f64; 3]>,
}

impl MazeFlightProblem {
    /// Reads a mission file, its maze, and makes its route (planning it if asked).
    pub fn load(path: impl AsRef<Path>) -> Result<LoadedMazeFlight, DataError> {
        let file = DataFile::read(path.as_ref())?;
        let problem: Self = file.parse()?;
        problem.flight.check(&file)?;
        positive(&file, "route.tolerance", problem.route.tolerance)?;
        let grid = load_world(&file, &problem.maze, &problem.map, problem.vehicle_radius, &problem.walls)?;
        let waypoints = match (&problem.route.waypoints, problem.route.plan.as_deref()) {
            (Some(w), None) => {
                coordinates(&file, "route.waypoints", w)?;
                count(&file, "route.waypoints", w.len(), 2..=MAX_WAYPOINTS, "waypoints")?;
                w.clone()
            }
            (None, Some("astar")) => {
                let (s, g) =
                    endpoints(&grid, None, None).map_err(|e| file.error("route.plan", e.to_string()))?;
                let check =
                    |which, c| grid.check_cell(which, c).map_err(|e| file.error("route.plan", e.to_string()));
                let (s, g) = (check("start", s)?, check("goal", g)?);
                let run = run_planner(&grid, s, g, Planner::AStar);
                let path = run.path.ok_or_else(|| {
                    file.error(
                        "route.plan",
                        "the maze's goal cannot be reached from its start: no route to fly",
                    )
                })?;
                if path.len() < 2 {
                    return Err(file.error("route.plan", "the maze's start is its goal: no route to fly"));
                }
                corners(&grid, &path).iter().map(|&c| problem.map.centre(c)).collect()
            }
            (None, Some(other)) => {
                return Err(file.error("route.plan", format!("expected \"astar\", found {other:?}")));
            }
            _ => return Err(file.error("route", "expected either `waypoints` or `plan = \"astar\"`")),
        };
        super::route::check_tolerance(&file, "route.tolerance", problem.route.tolerance, &waypoints)?;
        let maze_path = problem.maze.clone();
        Ok(LoadedMazeFlight { problem, grid, maze_path, waypoints })
    }
}

/// A maze flight and what it found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MazeFlight {
    /// The problem as read.
    pub problem: MazeFlightProblem,
    /// The vehicle's name.
    pub vehicle: String,
    /// The controller's gains.
    pub cascade: CascadeSpec,
    /// Cells along x, y, z.
    pub dims: [usize; 3],
    /// The walls in metres.
    pub walls: Walls,
    /// The route, with when each waypoint was reached.
    pub route: Route,
    /// The flight.
    pub flight: MissionRun,
}

// ANCHOR: maze_flight
/// Exercise 6.1: flies `cascade` on `vehicle` along the route of `mission` through its maze,
/// from hover at the first waypoint.
pub fn maze_flight(
    vehicle: &Vehicle,
    cascade: &CascadeSpec,
    mission: &LoadedMazeFlight,
) -> Result<MazeFlight, SimulationError> {
    let p = &mission.problem;
    let walls = Walls::from_grid(&mission.grid, &p.map, p.vehicle_radius);
    let route = Route::new(mission.waypoints.clone(), p.route.tolerance);
    let mut progress = RouteProgress(&route);
    let mut extra: [&mut dyn Monitor<12>; 1] = [&mut progress];
    let x0 = hovering_at(route.waypoints[0]);
    let flight = fly_mission(
        vehicle,
        &mut cascade.controller(vehicle),
        Some((&walls, p.walls)),
        &RouteReference(&route),
        x0,
        p.flight.settings(),
        &mut extra,
    )?;
    Ok(MazeFlight {
        problem: p.clone(),
        vehicle: vehicle.name.clone(),
        cascade: cascade.clone(),
        dims: mission.grid.dims(),
        walls,
        route,
        flight,
    })
}
// ANCHOR_END: maze_flight

/// The numbers a maze flight is judged by (pinned as JSON for the cross-check), with the inputs
/// its printout echoes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissionSummary {
    /// The problem as read (map, radius, wall model, route settings, loop settings).
    pub problem: MazeFlightProblem,
    /// The controller's gains.
    pub cascade: CascadeSpec,
    /// Cells along x, y, z.
    pub dims: [usize; 3],
    /// The route's waypoints [m] (planned ones included).
    pub waypoints: Vec<[f64; 3]>,
    /// When each waypoint was reached [s] (the first at 0).
    pub reached: Vec<f64>,
    /// When the last one was reached [s], if it was.
    pub arrival: Option<f64>,
    /// The largest distance from the route's polyline [m] and when [s].
    pub largest_deviation: (f64, f64),
    /// The smallest gap to a wall [m], when [s] and where [m].
    pub smallest_clearance: Option<(f64, f64, [f64; 3])>,
    /// The first contact, if any.
    pub contact: Option<crate::world::Contact>,
    /// Whether the run flew its whole horizon.
    pub completed: bool,
}

impl MazeFlight {
    /// The flight's summary numbers.
    pub fn summary(&self) -> MissionSummary {
        MissionSummary {
            problem: self.problem.clone(),
            cascade: self.cascade.clone(),
            dims: self.dims,
            waypoints: self.route.waypoints.clone(),
            reached: self.route.reached(),
            arrival: self.route.arrival(),
            largest_deviation: self.largest_deviation(),
            smallest_clearance: self.flight.smallest_clearance,
            contact: self.flight.contact.clone(),
            completed: self.flight.run.completed(),
        }
    }

    /// The largest distance from the route's polyline [m] and when [s], over the logged
    /// instants (every `log_step`; the clearance is watched at every control instant).
    pub fn largest_deviation(&self) -> (f64, f64) {
        let log = &self.flight.run.log;
        let c: Vec<Vec<f64>> = ["x", "y", "z"].iter().map(|n| log.channel(n).unwrap_or_default()).collect();
        (0..log.len())
            .map(|i| (self.route.deviation(&Vector3::new(c[0][i], c[1][i], c[2][i])), log.times[i]))
            .fold((0.0, 0.0), |best, d| if d.0 > best.0 { d } else { best })
    }
}

fn point(p: &[f64; 3]) -> String {
    format!("({}, {}, {})", fixed(p[0], 3), fixed(p[1], 3), fixed(p[2], 3))
}

impl fmt::Display for MazeFlight {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.problem;
        writeln!(f, "{}", p.title)?;
        writeln!(f, "vehicle: {} (radius {} m for contact)", self.vehicle, fixed(p.vehicle_radius, 3))?;
        let [nx, ny, nz] = self.dims;
        let size = if nz == 1 {
            format!("{nx} × {ny} cells, walls {} m high", fixed(p.map.wall_height, 2))
        } else {
            format!("{nx} × {ny} × {nz} cells")
        };
        writeln!(
            f,
            "maze: {}, {size}, cell (0, 0, 0) centred at {} m, cells of {} m",
            p.maze.display(),
            point(&p.map.origin),
            fixed(p.map.cell_size, 3)
        )?;
        writeln!(f, "walls: {}", p.walls.label())?;
        write!(f, "{}", self.cascade)?;
        writeln!(
            f,
            "controller every {} s, RK4 step {} s, horizon {} s",
            fixed(p.flight.control_period, 3),
            fixed(p.flight.integrator_step, 3),
            fixed(p.flight.horizon, 1)
        )?;
        let from = if p.route.plan.is_some() {
            "the corners of the A* path from S to G"
        } else {
            "the data file's waypoints"
        };
        writeln!(
            f,
            "route: {} waypoints ({from}); next waypoint within {} m",
            self.route.waypoints.len(),
            fixed(p.route.tolerance, 3)
        )?;
        writeln!(f)?;
        writeln!(f, "waypoint      x [m]      y [m]      z [m]   reached at [s]")?;
        let reached = self.route.reached();
        for (i, w) in self.route.waypoints.iter().enumerate() {
            let at = reached.get(i).map_or("never".to_string(), |t| fixed(*t, 2).to_string());
            writeln!(
                f,
                "{i:>8} {:>10} {:>10} {:>10} {at:>16}",
                fixed(w[0], 3),
                fixed(w[1], 3),
                fixed(w[2], 3)
            )?;
        }
        writeln!(f)?;
        let horizon = fixed(p.flight.horizon, 1);
        match self.route.arrival() {
            Some(t) => writeln!(f, "arrival at the last waypoint: {} s", fixed(t, 2))?,
            None => writeln!(f, "arrival at the last waypoint: never (not within the {horizon} s flown)")?,
        }
        let (deviation, at) = self.largest_deviation();
        writeln!(f, "largest deviation from the route: {} m at t = {} s", fixed(deviation, 3), fixed(at, 2))?;
        if let Some((gap, t, position)) = self.flight.smallest_clearance {
            let wall = &self.walls.walls[self.walls.clearance(&Vector3::from(position)).wall].name;
            writeln!(
                f,
                "smallest wall clearance: {} m at t = {} s at {} m, nearest: {wall}",
                fixed(gap, 3),
                fixed(t, 2),
                point(&position)
            )?;
        }
        match &self.flight.contact {
            None => writeln!(f, "contact with a wall: none")?,
            Some(c) => writeln!(
                f,
                "contact with a wall: at t = {} s at {} m, {}",
                fixed(c.time, 2),
                point(&c.position),
                c.wall
            )?,
        }
        match &self.flight.run.outcome {
            crate::sim::Outcome::Completed => writeln!(f, "run: flew the whole {horizon} s"),
            crate::sim::Outcome::Stopped { t, reason } => {
                writeln!(f, "run: stopped after {} s: {reason}", fixed(*t, 2))
            }
        }
    }
}
