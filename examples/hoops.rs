//! Exercise 7.3: a minimum-snap trajectory through four hoops, with the report's waypoints,
//! knots and corridors, flown on the simulated Crazyflie with the §7.2 gains: as the report flew
//! it (the trajectory's position as the reference) and with feed-forward. Prints each hoop's
//! pass and smallest rim gap; draws the flights from above and over time.
//!
//! ```text
//! cargo run --example hoops                                  # the bundled hoops
//! cargo run --example hoops -- --data my_hoops.toml          # yours (positions from your cage)
//! cargo run --example hoops -- --vehicle my_airframe.toml    # another aircraft
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::hardware::{HoopsProblem, hoops_flight};
use uas::model::Vehicle;

/// Through four hoops on the simulated Crazyflie (report §7.3).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// Hoops, waypoints, corridors and loop settings.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("hoops.toml"))]
    data: PathBuf,
    /// The aircraft.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("crazyflie-with-markers.toml"))]
    vehicle: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let vehicle = Vehicle::load(&args.vehicle)?;
        let mission = HoopsProblem::load(&args.data)?;
        let study = hoops_flight(&vehicle, &mission)?;
        cli::print_answer(&study)?;
        // ANCHOR_END: main
        let top = args.output.path("hoops.svg");
        uas::plot::hardware::hoops_top_view(&study).write_svg(&top)?;
        cli::report_figure(&top);
        let over_time = args.output.path("hoops_time.svg");
        uas::plot::hardware::hoops_over_time(&study).write_svg(&over_time)?;
        cli::report_figure(&over_time);
        Ok(())
    })
}
