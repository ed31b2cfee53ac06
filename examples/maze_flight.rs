//! Exercise 6.1: the cascade flies the §8.2.2 route through the 2D maze, advancing to the next
//! waypoint within a tolerance; prints when each waypoint was reached, the arrival, the largest
//! deviation from the route, the smallest wall clearance and any contact. Draws x, y, z against
//! their references and the top view with the walls.
//!
//! ```text
//! cargo run --example maze_flight                                  # the bundled mission
//! cargo run --example maze_flight -- --data my_mission.toml        # yours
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
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("maze_flight.toml"))]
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
        for path in uas::plot::simulation::write_maze_flight_figures(&flight, &args.output, "maze_flight")? {
            cli::report_figure(&path);
        }
        Ok(())
    })
}
