//! The simulation chapter (report Part VI): planner → trajectory → controller → vehicle, in the
//! maze of the [`crate::world`].
//!
//! - [`cascade`]: the report's §6.2–6.3 cascaded controller as a data file gives it (position
//!   PIDs on x, y and z with saturation, the attitude PD, the airframe's motor limits).
//! - [`route`]: a route of waypoints, followed by advancing to the next within a tolerance.
//! - [`flight`]: one mission flight in a maze, watched for clearance and contact.
//! - [`maze_flight`]: §6.1, the 2D maze route of §8.2.2 and the 3D maze route of A*.
//! - [`tracking`]: a trajectory tracked with its velocity and acceleration fed forward.
//! - [`aggressive`]: §6.4, minimum-snap trajectories through timed corridors, and a plain route.
//! - [`cascade_steps`]: §6.2–6.3, the tuning steps and the saturation study.

pub mod aggressive;
pub mod cascade;
pub mod cascade_steps;
pub mod flight;
pub mod maze_flight;
pub mod route;
pub mod tracking;

pub use aggressive::{AggressiveProblem, AggressiveStudy, aggressive_maze};
pub use cascade::CascadeSpec;
pub use cascade_steps::{CascadeStepProblem, CascadeStepStudy, cascade_steps};
pub use flight::{MissionRun, fly_mission};
pub use maze_flight::{MazeFlight, MazeFlightProblem, MissionSummary, maze_flight};
pub use route::Route;
