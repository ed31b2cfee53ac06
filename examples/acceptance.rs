//! Exercise 7.2's acceptance tests: hover within 10 cm for 10 s, and a 1 m step in x with under
//! 30 cm of overshoot, judged on simulated Crazyflie flights with the report's gains. Draws both
//! flights with the tests' bounds.
//!
//! ```text
//! cargo run --example acceptance                                  # the bundled tests
//! cargo run --example acceptance -- --data my_tests.toml          # yours
//! cargo run --example acceptance -- --vehicle my_airframe.toml    # another aircraft
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::hardware::{AcceptanceProblem, acceptance_tests};
use uas::model::Vehicle;

/// Acceptance tests on the simulated Crazyflie (report §7.2).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// Gains, tests and loop settings.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("acceptance.toml"))]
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
        let problem = AcceptanceProblem::load(&args.data)?;
        let study = acceptance_tests(&vehicle, &problem)?;
        cli::print_answer(&study)?;
        // ANCHOR_END: main
        let path = args.output.path("acceptance.svg");
        uas::plot::hardware::acceptance_figure(&study).write_svg(&path)?;
        cli::report_figure(&path);
        Ok(())
    })
}
