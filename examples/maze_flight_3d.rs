//! Exercise 6.1 in 3D: the cascade flies the corners of the A* path through the 3D maze, advancing to the next
//! waypoint within a tolerance; prints when each waypoint was reached, the arrival, the largest
//! deviation from the route, the smallest wall clearance and any contact. Draws x, y, z against
//! their references and the top view of every layer with its walls.
//!
//! ```text
//! cargo run --example maze_flight_3d                                  # the bundled mission
//! cargo run --example maze_flight_3d -- --data my_mission.toml        # yours
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::mission::{CascadeSpec, MazeFlightProblem, maze_flight};
use uas::model::Vehicle;

/// Fly a route through a maze with the cascaded controller (report §6.1).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The mission: maze, map, walls, route, loop settings.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("maze_flight_3d.toml"))]
    data: PathBuf,
    #[command(flatten)]
    mission: cli::MissionArgs,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let vehicle = Vehicle::load(&args.mission.vehicle)?;
        let cascade = CascadeSpec::load(&args.mission.controller)?;
        let mission = MazeFlightProblem::load(&args.data)?;
        let flight = maze_flight(&vehicle, &cascade, &mission)?;
        cli::print_answer(&flight)?;
        // ANCHOR_END: main
        for path in uas::plot::simulation::write_maze_flight_figures(&flight, &args.output, "maze_flight_3d")? {
            cli::report_figure(&path);
        }
        Ok(())
    })
}
