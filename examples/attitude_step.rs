//! Exercises 3.1 and 3.2: roll, pitch, yaw and altitude steps from hover with the report's
//! attitude + altitude controller, on the linear and the nonlinear model; the step metrics of
//! each, and what else moved. Draws every response with its reference.
//!
//! ```text
//! cargo run --example attitude_step                                # the bundled steps and gains
//! cargo run --example attitude_step -- --data my_steps.toml        # yours
//! cargo run --example attitude_step -- --responses runs.json       # and the sampled responses
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::control::{AttitudeStepProblem, attitude_steps};
use uas::model::Vehicle;

/// Attitude and altitude steps from hover (report §3.1, §3.2).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// Steps, gains and loop settings.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("attitude_step.toml"))]
    data: PathBuf,
    /// The vehicle.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("vehicle.toml"))]
    vehicle: PathBuf,
    /// Also write every run's sampled response of its stepped channel, with its metrics, as JSON
    /// (what the python-control cross-check measures again).
    #[arg(long, value_name = "FILE", value_parser = cli::output_file)]
    responses: Option<PathBuf>,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let vehicle = Vehicle::load(&args.vehicle)?;
        let problem = AttitudeStepProblem::load(&args.data)?;
        let study = attitude_steps(&vehicle, &problem)?;
        cli::print_answer(&study)?;
        // ANCHOR_END: main
        if let Some(path) = &args.responses {
            std::fs::write(path, serde_json::to_string(&study.responses())?)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        }
        let path = args.output.path("attitude_step.svg");
        uas::plot::control::attitude_step_figure(&study).write_svg(&path)?;
        cli::report_figure(&path);
        Ok(())
    })
}
