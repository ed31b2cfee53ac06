//! Exercise 6.4: aggressive flight through the 2D maze. Tracks each minimum-snap trajectory of
//! the data file (the report's corridors, and corridors placed in the bundled maze) and flies a
//! plain waypoint route beside them; prints for each whether it touched a wall, the smallest
//! clearance and where, the arrival and the largest tracking error. Draws them from above.
//!
//! ```text
//! cargo run --example aggressive_maze
//! cargo run --example aggressive_maze -- --data my_flights.toml
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::mission::{AggressiveProblem, CascadeSpec, aggressive_maze};
use uas::model::Vehicle;

/// Aggressive flight through timed corridors, next to a plain route (report §6.4).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The flights: maze, trajectories, route, loop settings.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("aggressive_maze.toml"))]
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
        let mission = AggressiveProblem::load(&args.data)?;
        let study = aggressive_maze(&vehicle, &cascade, &mission)?;
        cli::print_answer(&study)?;
        // ANCHOR_END: main
        let path = args.output.path("aggressive_maze.svg");
        uas::plot::simulation::aggressive_figure(&study).write_svg(&path)?;
        cli::report_figure(&path);
        Ok(())
    })
}
