//! Exercise 3.3: the cascaded position loop steps x and y to 2 m (together and alone), on the
//! linear and the nonlinear model, from hover and dropped; the step metrics of x and y and the
//! altitude's dip. Draws x, y and z of every run against the references.
//!
//! ```text
//! cargo run --example position_step                              # the bundled steps and gains
//! cargo run --example position_step -- --data my_steps.toml      # yours
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::control::{PositionStepProblem, position_steps};
use uas::model::Vehicle;

/// Position steps with the cascaded controller (report §3.3).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// Steps, gains, starts and loop settings.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("position_step.toml"))]
    data: PathBuf,
    /// The vehicle.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("vehicle.toml"))]
    vehicle: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let vehicle = Vehicle::load(&args.vehicle)?;
        let problem = PositionStepProblem::load(&args.data)?;
        let study = position_steps(&vehicle, &problem)?;
        cli::print_answer(&study)?;
        // ANCHOR_END: main
        let path = args.output.path("position_step.svg");
        uas::plot::control::position_step_figure(&study).write_svg(&path)?;
        cli::report_figure(&path);
        Ok(())
    })
}
